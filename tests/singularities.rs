//! The singularity measures of a robot file's `[singularities]` table (docs/singularities.md), hand-written:
//!
//! - on `tests/data/puma560_joints.toml` (the PUMA as general joints, with the PUMA's table) and on the DH file
//!   (no table: the anthropomorphic default) they equal the PUMA's closed forms of docs/navigation.md on
//!   seeded random q, and the generated PUMA's β_s (CasADi's closed forms in link frames) at its golden
//!   inputs;
//! - det J = L · s_s · s_e · s̃_w for the UR5 (L = a₂ = 0.425 m) and for both PUMA files (L = 0.4318 m);
//! - the cell of `Navigator::singularity_cell` is the sweep's `SingularityCell` on the PUMA;
//! - a bad table is refused with one line naming its key.

mod common;

use common::golden;

use nalgebra::{SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use surfnav::navigation::params::NavParams;
use surfnav::navigation::{NavScene, Navigator};
use surfnav::robot::Robot;
use surfnav::robot::arm::SerialArm;
use surfnav::robot::cell::SingularityCell;
use surfnav_generated as generated;

type Vec6 = SVector<f64, 6>;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn load(path: &str) -> Robot {
    Robot::load(format!("{ROOT}/{path}")).expect(path)
}

/// The golden vectors' scene (the paper's, in the base frame): its scales are all the measures need.
fn scene() -> NavScene {
    let params = &golden("puma560_nav_factors")[0].inputs[1];
    NavParams(params.as_slice().try_into().expect("NP values")).to_scene()
}

fn random_q(robot: &Robot, rng: &mut Pcg64) -> Vec6 {
    Vec6::from_fn(|i, _| {
        let [lo, hi] = robot.links[i].q_limits;
        rng.random_range(lo..hi)
    })
}

/// [s_w², s̃_w, s_e, s_s] of docs/navigation.md's closed forms on the DH PUMA's frames.
fn closed_forms(arm: &SerialArm<6>, q: &Vec6) -> [f64; 4] {
    let frames = arm.frames(q);
    let o = |i: usize| frames[i - 1].translation.vector;
    let z = |i: usize| {
        if i == 0 {
            Vector3::z()
        } else {
            frames[i - 1].rotation.matrix().column(2).into_owned()
        }
    };
    let w = z(3).cross(&z(5));
    let upper_arm = o(2) - o(1);
    [
        w.norm_squared(),
        w.dot(&z(4)),
        upper_arm.cross(&(o(4) - o(2))).dot(&z(1)) / upper_arm.norm(),
        z(0).cross(&z(1)).dot(&o(4)),
    ]
}

#[test]
fn the_generic_measures_are_the_pumas_closed_forms() {
    let dh = common::puma_robot();
    let joints = load("tests/data/puma560_joints.toml");
    assert!(dh.singularities.is_none() && joints.singularities.is_some());
    let arm = SerialArm::<6>::new(&dh).unwrap();
    let scene = scene();
    let navigators = [&dh, &joints].map(|r| Navigator::new(r, &scene).expect("navigates"));
    let mut rng = Pcg64::seed_from_u64(0x5146);
    let mut worst = 0.0_f64;
    for _ in 0..1000 {
        let q = random_q(&dh, &mut rng);
        let expected = closed_forms(&arm, &q);
        for navigator in &navigators {
            let m = navigator.singularity_measures(&q);
            for (a, b) in [m.wrist_squared, m.wrist, m.elbow, m.shoulder]
                .iter()
                .zip(expected)
            {
                assert!((a - b).abs() < 1e-12, "{a} vs {b} at {q}");
                worst = worst.max((a - b).abs());
            }
        }
        assert_eq!(
            navigators[1].singularity_cell(&q),
            SingularityCell::of(&arm, &q).0,
            "cell at {q}"
        );
    }
    eprintln!(
        "generic (DH default, general joints' table) vs closed forms: {worst:.1e} over 1000 q"
    );
}

#[test]
fn the_generic_measures_give_the_generated_pumas_singularity_factor() {
    // CasADi's closed forms in link frames, rendered: β_s = tanh(s_w²/s_w)·tanh(s_e²/s_e)·tanh(s_s²/s_s).
    let joints = load("tests/data/puma560_joints.toml");
    let mut worst = 0.0_f64;
    for g in golden("puma560_nav_factors") {
        let (q, p): ([f64; 6], [f64; generated::PUMA560_NP]) = (
            g.inputs[0].as_slice().try_into().unwrap(),
            g.inputs[1].as_slice().try_into().unwrap(),
        );
        let navigator = Navigator::new(&joints, &NavParams(p).to_scene()).unwrap();
        let ours = navigator.factors(&Vec6::from(q)).singularities;
        let rendered = generated::puma560_nav_factors(&q, &p).beta_singular[0];
        for reference in [rendered, g.outputs[3][0]] {
            assert!((ours - reference).abs() < 1e-12, "{ours} vs {reference}");
            worst = worst.max((ours - reference).abs());
        }
    }
    eprintln!("β_s of the general-joint PUMA's table vs the generated closed forms: {worst:.1e}");
}

#[test]
fn det_j_is_l_times_the_three_measures() {
    let scene = scene();
    let mut rng = Pcg64::seed_from_u64(0x0DE7);
    for (file, length) in [
        ("codegen/robots/ur5.toml", 0.425),
        ("codegen/robots/puma560.toml", 0.4318),
        ("tests/data/puma560_joints.toml", 0.4318),
    ] {
        let robot = load(file);
        let arm = SerialArm::<6>::new(&robot).unwrap();
        let navigator = Navigator::new(&robot, &scene).unwrap();
        let mut worst = 0.0_f64;
        for _ in 0..200 {
            let q = random_q(&robot, &mut rng);
            let m = navigator.singularity_measures(&q);
            let det = arm.jacobian(&q).determinant();
            let product = length * m.shoulder * m.elbow * m.wrist;
            worst = worst.max((det - product).abs());
            assert!((det - product).abs() < 1e-12, "{file}: {det} vs {product}");
            assert!((m.wrist * m.wrist - m.wrist_squared).abs() < 1e-15);
        }
        eprintln!("{file}: |det J − L·s_s·s_e·s̃_w| ≤ {worst:.1e} over 200 q");
    }
}

#[test]
fn the_ur5_measures_are_its_literature_factors() {
    // det J = ±a₂a₃·s₃·s₅·(a₂c₂ + a₃c₂₃ − d₅s₂₃₄) in the URDF's joint angles: s̃_w = ±s₅, s_e = ±a₃s₃ and
    // s_s = ±(a₂c₂ + a₃c₂₃ − d₅s₂₃₄), each factor on its own. To 1e-10: the URDF writes π/2 as 1.57079632679,
    // 5e-12 rad off, which the closed forms leave out.
    let robot = load("codegen/robots/ur5.toml");
    let navigator = Navigator::new(&robot, &scene()).unwrap();
    let (a2, a3, d5) = (0.425, 0.39225, 0.09465);
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..200 {
        let q = random_q(&robot, &mut rng);
        let m = navigator.singularity_measures(&q);
        let shoulder = a2 * q[1].cos() + a3 * (q[1] + q[2]).cos() - d5 * (q[1] + q[2] + q[3]).sin();
        for (measure, factor) in [
            (m.wrist, q[4].sin()),
            (m.elbow, a3 * q[2].sin()),
            (m.shoulder, shoulder),
        ] {
            assert!(
                (measure.abs() - factor.abs()).abs() < 1e-10,
                "{measure} vs {factor} at {q}"
            );
        }
    }
}

fn error_of(text: &str) -> String {
    Robot::from_toml_str(text).expect_err("refused").to_string()
}

#[test]
fn a_bad_table_is_refused_naming_its_key() {
    let ur5 = std::fs::read_to_string(format!("{ROOT}/codegen/robots/ur5.toml")).unwrap();
    let good = "wrist = { axes = [4, 6], sign_axis = 5 }";
    assert!(ur5.contains(good));
    for (bad, needles) in [
        (
            "wrist = { axes = [4, 4], sign_axis = 5 }",
            &[
                "singularities.wrist.axes",
                "2 different joint numbers 1 … 6",
            ][..],
        ),
        (
            "wrist = { axes = [4, 7], sign_axis = 5 }",
            &["singularities.wrist.axes", "[4, 7]"],
        ),
        (
            "wrist = { axes = [4, 6], sign_axis = 6 }",
            &["singularities.wrist.sign_axis", "another joint"],
        ),
        ("wrist = { axes = [4, 6] }", &["sign_axis"]),
        (
            "wrist = { axes = [4, 6], sign_axis = 5, extra = 1 }",
            &["extra"],
        ),
    ] {
        let message = error_of(&ur5.replace(good, bad));
        assert!(!message.contains('\n'), "not one line: {message:?}");
        for needle in needles {
            assert!(message.contains(needle), "{needle:?} not in {message:?}");
        }
    }
    let message = error_of(&ur5.replace(
        "shoulder = { axes = [1, 2], point = 6 }",
        "shoulder = { axes = [1, 2], point = 1 }",
    ));
    assert!(
        message.contains("singularities.shoulder.point"),
        "{message}"
    );
    // Without a table a general-joint robot has no navigation functions, and says where to add one.
    let start = ur5
        .find("\n# The singularities")
        .expect("the table's comment");
    let robot = Robot::from_toml_str(&ur5[..start]).unwrap();
    let message = Navigator::new(&robot, &scene())
        .expect_err("no table")
        .to_string();
    assert!(message.contains("[singularities]"), "{message}");
    // Points of the elbow on its axis: L = 0.
    let robot = Robot::from_toml_str(&ur5.replace(
        "elbow = { points = [2, 3, 4], axis = 2 }",
        "elbow = { points = [5, 6, 4], axis = 5 }",
    ))
    .unwrap();
    let message = Navigator::new(&robot, &scene())
        .expect_err("L = 0")
        .to_string();
    assert!(message.contains("singularities.elbow"), "{message}");
}
