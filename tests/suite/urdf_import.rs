//! `codegen/urdf_import.py` (`make robot`): a URDF's chain → a robot file of general joints.
//!
//! `tests/data/puma560.urdf` is the PUMA-560 of `tests/data/puma560_joints.toml` as URDF, with fixed joints
//! to merge: a base mount (folded into joint 1's origin), a fixed child link carrying part of link 3's mass
//! (folded into link 3 by the parallel-axis theorem), turned <inertial> frames, and two fixed joints after
//! joint 6 (the tool). Imported with `tests/data/urdf/puma560_side.toml` (motors, armature, spheres), it
//! must give the joints file's parameters and the same pose, Jacobian, B, C(q, q̇)q̇, g and τ on 50 seeded
//! states, to 1e-12 relative (both are double precision; the import's rotations and sums reorder operations). Then the
//! refusals: a prismatic joint, a continuous joint without limits in the side file (and with them, accepted).
//!
//! The script runs with the project's venv (`.venv/bin/python`, made by `make codegen`, always there within
//! `make test`); without it, or without the URDF parser in it, each test prints why and passes.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::venv::ROOT;
use common::{States, rel_diff};
use nalgebra::{IsometryMatrix3, Rotation3, Translation3, Vector3};
use surfnav::robot::{Robot, arm::SerialArm};

const TOLERANCE: f64 = 1e-12;

/// The venv's python if it can import the URDF parser, else None (after saying why).
fn python() -> Option<PathBuf> {
    common::venv::python_with("urdf_parser_py.urdf")
}

fn import(python: &Path, urdf: &Path, side: Option<&Path>, out: &Path) -> Output {
    let mut command = Command::new(python);
    command
        .arg(Path::new(ROOT).join("codegen/urdf_import.py"))
        .arg(urdf)
        .args(["--base", "world", "--tip", "tcp", "--out"])
        .arg(out);
    if let Some(side) = side {
        command.arg("--side").arg(side);
    }
    command.output().expect("run codegen/urdf_import.py")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr)
        .trim_end()
        .to_owned()
}

/// The imported PUMA-560 and the joints file with the URDF's tool (the flange, then the TCP).
fn imported_and_reference() -> Option<(Robot, Robot)> {
    let python = python()?;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("puma560_urdf.toml");
    let data = Path::new(ROOT).join("tests/data");
    let output = import(
        &python,
        &data.join("puma560.urdf"),
        Some(&data.join("urdf/puma560_side.toml")),
        &out,
    );
    assert!(
        output.status.success(),
        "import failed: {}",
        stderr(&output)
    );
    let imported = Robot::load(&out).unwrap();
    // The command line reads it too (the same loader, through `surfnav model`).
    let model = Command::new(env!("CARGO_BIN_EXE_surfnav"))
        .args(["model", "--robot"])
        .arg(&out)
        .args(["--q", "0.1,0.2,0.3,0.4,0.5,0.6"])
        .output()
        .unwrap();
    assert!(model.status.success(), "surfnav model: {}", stderr(&model));

    let mut reference = Robot::load(data.join("puma560_joints.toml")).unwrap();
    let tool = IsometryMatrix3::from_parts(
        Translation3::new(0.0, 0.0, 0.05),
        Rotation3::from_axis_angle(&Vector3::z_axis(), 0.4),
    ) * IsometryMatrix3::from_parts(
        Translation3::new(0.01, 0.0, 0.1),
        Rotation3::from_axis_angle(&Vector3::y_axis(), 0.2),
    );
    let (roll, pitch, yaw) = tool.rotation.euler_angles();
    reference.tool.translation = tool.translation.vector.into();
    reference.tool.rpy = [roll, pitch, yaw];
    Some((imported, reference))
}

fn close(what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (x, y) in a.iter().zip(b) {
        assert!(
            (x - y).abs() <= TOLERANCE * y.abs().max(1.0),
            "{what}: {a:?} vs {b:?}"
        );
    }
}

#[test]
fn imported_urdf_has_the_joints_files_parameters() {
    let Some((imported, reference)) = imported_and_reference() else {
        return;
    };
    assert_eq!(imported.armature, reference.armature);
    assert_eq!(imported.codegen, reference.codegen);
    close("gravity", &imported.gravity, &reference.gravity);
    close(
        "tool.translation",
        &imported.tool.translation,
        &reference.tool.translation,
    );
    close("tool.rpy", &imported.tool.rpy, &reference.tool.rpy);
    assert_eq!(imported.links.len(), reference.links.len());
    for (k, (a, b)) in imported.links.iter().zip(&reference.links).enumerate() {
        let w = |f: &str| format!("links[{k}].{f}");
        close(
            &w("origin_xyz"),
            &a.origin_xyz.unwrap(),
            &b.origin_xyz.unwrap(),
        );
        close(
            &w("origin_rpy"),
            &a.origin_rpy.unwrap(),
            &b.origin_rpy.unwrap(),
        );
        close(&w("axis"), &a.axis.unwrap(), &b.axis.unwrap());
        close(&w("mass"), &[a.mass], &[b.mass]);
        close(&w("com"), &a.com, &b.com);
        close(&w("inertia"), &a.inertia, &b.inertia);
        assert_eq!(
            (
                a.motor_inertia,
                a.gear_ratio,
                a.q_limits,
                a.qd_max,
                a.tau_max
            ),
            (
                b.motor_inertia,
                b.gear_ratio,
                b.q_limits,
                b.qd_max,
                b.tau_max
            ),
            "{}",
            w("motor, limits")
        );
    }
    // The side file's table by joint name, written by number (docs/singularities.md).
    assert_eq!(imported.singularities, reference.singularities);
    assert!(imported.singularities.is_some());
    assert_eq!(imported.spheres.len(), reference.spheres.len());
    for (a, b) in imported.spheres.iter().zip(&reference.spheres) {
        assert_eq!((a.link, a.radius), (b.link, b.radius));
        close("sphere center", &a.center, &b.center);
    }
}

#[test]
fn imported_urdf_has_the_joints_files_kinematics_and_dynamics() {
    let Some((imported, reference)) = imported_and_reference() else {
        return;
    };
    let (a, b) = (
        SerialArm::<6>::new(&imported).unwrap(),
        SerialArm::<6>::new(&reference).unwrap(),
    );
    let mut states = States::new(0x5552_4446);
    let mut worst = [0.0_f64; 6];
    for _ in 0..50 {
        let (q, qd, qdd) = (states.q(), states.uniform(2.0), states.uniform(5.0));
        let d = [
            rel_diff(
                &a.end_effector(&q).to_homogeneous(),
                &b.end_effector(&q).to_homogeneous(),
            ),
            rel_diff(&a.jacobian(&q), &b.jacobian(&q)),
            rel_diff(&a.crba(&q), &b.crba(&q)),
            rel_diff(&a.coriolis(&q, &qd), &b.coriolis(&q, &qd)),
            rel_diff(&a.gravity(&q), &b.gravity(&q)),
            rel_diff(&a.rnea(&q, &qd, &qdd), &b.rnea(&q, &qd, &qdd)),
        ];
        for (w, d) in worst.iter_mut().zip(d) {
            *w = w.max(d);
        }
    }
    let shown: Vec<String> = worst.iter().map(|d| format!("{d:.1e}")).collect();
    eprintln!("largest relative differences over 50 states (fk, J, B, C, g, tau): {shown:?}");
    assert!(worst.iter().all(|&d| d <= TOLERANCE), "{shown:?}");
}

/// A six-joint URDF: `world` → (joint `first`, of type `kind`) → `a` → (revolute `second`) → `b` → … →
/// (revolute `sixth`) → `tcp`; surfnav runs 6-joint arms, and `make robot` refuses other chains.
fn six_joint_urdf(kind: &str) -> String {
    let inertial = r#"<inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
    let more: String = ["third", "fourth", "fifth", "sixth"]
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let (parent, child) = (["b", "c", "d", "e"][k], ["c", "d", "e", "tcp"][k]);
            let axis = if k % 2 == 0 { "0 0 1" } else { "0 1 0" };
            format!(
                r#"  <joint name="{name}" type="revolute">
    <parent link="{parent}"/><child link="{child}"/><origin xyz="0 0 0.1"/><axis xyz="{axis}"/>
    <limit lower="-2" upper="2" velocity="2" effort="10"/>
  </joint>
  <link name="{child}">{inertial}</link>
"#
            )
        })
        .collect();
    format!(
        r#"<?xml version="1.0"?>
<robot name="two">
  <link name="world"/>
  <joint name="first" type="{kind}">
    <parent link="world"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="10"/>
  </joint>
  <link name="a">{inertial}</link>
  <joint name="second" type="revolute">
    <parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="2" effort="10"/>
  </joint>
  <link name="b">{inertial}</link>
{more}</robot>
"#
    )
}

/// Runs the import of `six_joint_urdf(kind)` (with `side`, if any) into an empty folder.
fn import_six(kind: &str, side: Option<&str>) -> Option<(Output, tempfile::TempDir, PathBuf)> {
    let python = python()?;
    let dir = tempfile::tempdir().unwrap();
    let inputs = tempfile::tempdir().unwrap();
    let urdf = inputs.path().join("two.urdf");
    std::fs::write(&urdf, six_joint_urdf(kind)).unwrap();
    let side_path = inputs.path().join("side.toml");
    if let Some(side) = side {
        std::fs::write(&side_path, side).unwrap();
    }
    let out = dir.path().join("two.toml");
    let output = import(&python, &urdf, side.map(|_| side_path.as_path()), &out);
    Some((output, dir, out))
}

/// Exit 2, one error line naming the joint (after the import's notes, if any), nothing left in the output
/// folder.
fn assert_refused(output: &Output, dir: &Path, needles: &[&str]) {
    let all = stderr(output);
    assert_eq!(output.status.code(), Some(2), "{all}");
    let errors: Vec<&str> = all
        .lines()
        .filter(|l| !l.starts_with("urdf_import: note: "))
        .collect();
    assert_eq!(errors.len(), 1, "not one error line: {all:?}");
    let message = errors[0];
    for needle in needles {
        assert!(message.contains(needle), "{needle:?} not in {message:?}");
    }
    let left: Vec<_> = std::fs::read_dir(dir).unwrap().collect();
    assert!(left.is_empty(), "the output folder is not empty: {left:?}");
}

#[test]
fn a_prismatic_joint_is_refused_by_name() {
    let Some((output, dir, _)) = import_six("prismatic", None) else {
        return;
    };
    assert_refused(&output, dir.path(), &["'first'", "prismatic"]);
}

#[test]
fn a_continuous_joint_needs_limits_from_the_side_file() {
    let Some((output, dir, _)) = import_six("continuous", None) else {
        return;
    };
    assert_refused(&output, dir.path(), &["'first'", "continuous", "q_limits"]);

    let side = "[joints.first]\nq_limits = [-3.0, 3.0]\n";
    let Some((output, _dir, out)) = import_six("continuous", Some(side)) else {
        return;
    };
    assert!(output.status.success(), "{}", stderr(&output));
    let robot = Robot::load(&out).unwrap();
    assert_eq!(robot.links[0].q_limits, [-3.0, 3.0]);
    assert_eq!(robot.links[1].q_limits, [-2.0, 2.0]);
    // The defaults without a side file's motors and spheres: no armature, one sphere per link.
    assert!(!robot.armature);
    assert!(
        robot
            .links
            .iter()
            .all(|l| l.motor_inertia == 0.0 && l.gear_ratio == 1.0)
    );
    assert_eq!(robot.spheres.len(), 6);
    assert_eq!(robot.links[1].origin_xyz, Some([0.0, 0.0, 0.3]));
    assert_eq!(robot.links[1].axis, Some([0.0, 1.0, 0.0]));
}

#[test]
fn a_bad_singularity_table_in_the_side_file_is_refused_by_key() {
    let table = |wrist: &str| {
        format!(
            "[[spheres]]\nlink = \"a\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.05\n\
             [singularities]\nwrist = {wrist}\nelbow = {{ points = [\"first\", \"second\", \"first\"], axis = \"first\" }}\n\
             shoulder = {{ axes = [\"first\", \"second\"], point = \"second\" }}\n"
        )
    };
    // A joint name the chain does not have: the importer's own error.
    let side = table("{ axes = [\"first\", \"seventh\"], sign_axis = \"second\" }");
    let Some((output, dir, _)) = import_six("revolute", Some(&side)) else {
        return;
    };
    assert_refused(
        &output,
        dir.path(),
        &[
            "singularities.wrist.axes",
            "'seventh'",
            "not a movable joint",
        ],
    );
    // Names that exist, but the elbow's three points name a joint twice: refused by
    // codegen/model/robot.py's check of the written file, naming the key.
    let side = table("{ axes = [\"first\", \"second\"], sign_axis = \"second\" }");
    let Some((output, dir, _)) = import_six("revolute", Some(&side)) else {
        return;
    };
    assert_refused(
        &output,
        dir.path(),
        &[
            "singularities.elbow.points",
            "3 different joint numbers 1 … 6",
        ],
    );
}

#[test]
fn a_seven_joint_arm_is_refused_with_its_count() {
    // The Franka Panda of example-robot-data (tests/data/urdf/panda.urdf): 7 revolute joints to its hand.
    let Some(python) = python() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("panda.toml");
    let output = Command::new(&python)
        .arg(Path::new(ROOT).join("codegen/urdf_import.py"))
        .arg(Path::new(ROOT).join("tests/data/urdf/panda.urdf"))
        .args(["--base", "panda_link0", "--tip", "panda_hand", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_refused(
        &output,
        dir.path(),
        &["'panda_link0' → 'panda_hand'", "7 revolute joints", "6"],
    );
}

#[test]
fn a_singularity_entry_with_the_wrong_count_is_refused_by_key() {
    let side = "[singularities]\n\
                wrist = { axes = [\"fourth\", \"fifth\", \"sixth\"], sign_axis = \"fifth\" }\n\
                elbow = { points = [\"second\", \"third\", \"fourth\"], axis = \"second\" }\n\
                shoulder = { axes = [\"first\", \"second\"], point = \"sixth\" }\n";
    let Some((output, dir, _)) = import_six("revolute", Some(side)) else {
        return;
    };
    assert_refused(
        &output,
        dir.path(),
        &["side file", "singularities.wrist.axes", "2 joint names"],
    );
}

#[test]
fn an_elbow_that_make_codegen_would_refuse_is_not_written() {
    // The points of joints 2 and 3 of the test chain are 0.1 m apart along joint 1's axis at q = 0: L = 0,
    // which `make codegen` would refuse; the import refuses it first, naming the side file's key.
    let side = "[singularities]\n\
                wrist = { axes = [\"fourth\", \"sixth\"], sign_axis = \"fifth\" }\n\
                elbow = { points = [\"second\", \"third\", \"fourth\"], axis = \"first\" }\n\
                shoulder = { axes = [\"first\", \"second\"], point = \"sixth\" }\n";
    let Some((output, dir, _)) = import_six("revolute", Some(side)) else {
        return;
    };
    assert_refused(
        &output,
        dir.path(),
        &["side file", "singularities.elbow", "L = "],
    );
}
