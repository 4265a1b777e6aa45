//! `surfnav model` end to end: the binary's JSON against the hand-written library, and its errors.

use crate::common;

use std::process::{Command, Output};

use common::{NQ, puma_arm};
use nalgebra::SVector;

const QN: &str = "0,0.785398,-3.141593,0,0.785398,0";

fn surfnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_surfnav"))
        .args(args)
        .output()
        .expect("run surfnav")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = surfnav(args);
    assert!(
        out.status.success(),
        "surfnav {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn vector(value: &serde_json::Value) -> SVector<f64, NQ> {
    let v: Vec<f64> = serde_json::from_value(value.clone()).expect("a vector");
    SVector::from_column_slice(&v)
}

fn qn() -> SVector<f64, NQ> {
    SVector::from_column_slice(
        &QN.split(',')
            .map(|s| s.parse().unwrap())
            .collect::<Vec<f64>>(),
    )
}

#[test]
fn json_output_matches_the_hand_written_model() {
    let value = json(&[
        "model",
        "--q",
        QN,
        "--qd",
        "0.1,-0.2,0.3,0.4,-0.5,0.6",
        "--qdd",
        "1,2,3,4,5,6",
        "--json",
    ]);
    assert_eq!(value["implementation"], "generated");
    assert_eq!(value["armature"], true);
    let arm = puma_arm();
    let (q, qd, qdd) = (qn(), vector(&value["qd"]), vector(&value["qdd"]));
    let g = vector(&value["gravity"]);
    assert!((g - arm.gravity(&q)).amax() < 1e-10, "gravity {g}");
    // The shoulder and elbow carry the arm's weight at qn; the wrist roll carries none.
    assert!(
        g[1].abs() > 1.0 && g[2].abs() > 0.1 && g[5].abs() < 1e-12,
        "implausible gravity torque {g}"
    );
    assert!((vector(&value["tau"]) - arm.rnea(&q, &qd, &qdd)).amax() < 1e-10);
    assert!((vector(&value["coriolis"]) - arm.coriolis(&q, &qd)).amax() < 1e-10);
    let pose: Vec<Vec<f64>> = serde_json::from_value(value["pose"].clone()).unwrap();
    let hand = arm.end_effector(&q).to_homogeneous();
    for (r, row) in pose.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            assert!((v - hand[(r, c)]).abs() < 1e-12, "pose[{r}][{c}]");
        }
    }
}

#[test]
fn rigid_leaves_the_armature_out() {
    let with = json(&["model", "--q", QN, "--qdd", "1,1,1,1,1,1", "--json"]);
    let without = json(&[
        "model",
        "--q",
        QN,
        "--qdd",
        "1,1,1,1,1,1",
        "--json",
        "--rigid",
    ]);
    assert_eq!(without["armature"], false);
    let arm = puma_arm();
    let d_tau = vector(&with["tau"]) - vector(&without["tau"]);
    assert!(
        (d_tau - arm.armature_inertia()).amax() < 1e-10,
        "τ difference {d_tau} is not G²Jm·q̈"
    );
    let rigid = arm.with_armature(false);
    assert!(
        (vector(&without["tau"]) - rigid.rnea(&qn(), &SVector::zeros(), &SVector::repeat(1.0)))
            .amax()
            < 1e-10
    );
}

#[test]
fn another_robot_file_is_evaluated_by_the_hand_written_version() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("heavy_puma.toml");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/puma560.toml"
    ))
    .unwrap();
    std::fs::write(&path, text.replacen("mass = 17.4", "mass = 20.0", 1)).unwrap();
    let value = json(&[
        "model",
        "--q",
        QN,
        "--json",
        "--robot",
        path.to_str().unwrap(),
    ]);
    assert_eq!(value["implementation"], "hand-written");
    let g_heavy = vector(&value["gravity"]);
    let g = puma_arm().gravity(&qn());
    assert!(
        (g_heavy[1] - g[1]).abs() > 0.1,
        "a heavier upper arm must change the shoulder's gravity torque"
    );
}

#[test]
fn bad_input_is_a_one_line_error_with_exit_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let broken = dir.path().join("broken.toml");
    std::fs::write(&broken, "name = \"x\"\nlinks = 3\n").unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["model", "--q", "0,0,0,0,0"], "expected 6"),
        (&["model", "--q", "0,0,abc,0,0,0"], "`abc` is not a number"),
        (&["model", "--q", "0,0,0,0,0,inf"], "not a finite number"),
        (&["model", "--q", QN, "--qd", "1,2"], "--qd"),
        (
            &["model", "--q", QN, "--robot", "/nonexistent/robot.toml"],
            "/nonexistent/robot.toml",
        ),
        (
            &["model", "--q", QN, "--robot", broken.to_str().unwrap()],
            "broken.toml",
        ),
    ];
    for (args, needle) in cases {
        let out = surfnav(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: exit code, stderr {stderr}"
        );
        assert!(out.stdout.is_empty(), "{args:?}: wrote to stdout");
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{args:?}: not one line: {stderr}"
        );
        assert!(
            stderr.contains(needle),
            "{args:?}: `{stderr}` does not mention `{needle}`"
        );
        assert!(!stderr.contains("panicked"), "{args:?}: panicked");
    }
}
