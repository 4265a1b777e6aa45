//! The hand-written kinematics and dynamics against the Robotics Toolbox for Python's `Puma560()`
//! (`tests/data/rtb_puma560.json`, made by `codegen/reference/rtb_puma560.py`, which says what each value is
//! and which conventions it checked).
//!
//! Tolerance: every entry must agree within 1e-12 × the largest magnitude of its quantity (a pose, a
//! Jacobian, a matrix or a torque vector). The two implementations evaluate the same model in double
//! precision by different sequences of operations and agree to a few 1e-15 (largest seen: 3.3e-15, in
//! C(q, q̇)q̇); the toolbox's d₁ is 1 ulp from the file's. 1e-12 leaves a factor of 300 for another
//! platform's libm or another summation order, while any modelling mistake (a wrong digit in the robot
//! file, a sign, the armature, friction, a frame convention) shows at 1e-6 or more. Relative to the
//! quantity's scale, not entry by entry: structural zeros come out as 1e-17…1e-21 on either side, from
//! cos(π/2) ≠ 0.

use nalgebra::{DMatrix, SMatrix, SVector};
use serde::Deserialize;
use surfnav::robot::{Robot, arm::SerialArm};

const TOLERANCE: f64 = 1e-12;

#[derive(Deserialize)]
struct Reference {
    format: String,
    roboticstoolbox_version: String,
    states: Vec<State>,
}

#[derive(Deserialize)]
struct State {
    label: String,
    q: [f64; 6],
    qd: [f64; 6],
    qdd: [f64; 6],
    fkine: Vec<Vec<f64>>,
    jacob0: Vec<Vec<f64>>,
    inertia: Vec<Vec<f64>>,
    coriolis_qd: [f64; 6],
    gravload: [f64; 6],
    rne: [f64; 6],
}

fn reference() -> Reference {
    let text = include_str!("data/rtb_puma560.json");
    let reference: Reference = serde_json::from_str(text).expect("tests/data/rtb_puma560.json");
    assert_eq!(reference.format, "surfnav-rtb-reference-1");
    assert_eq!(reference.roboticstoolbox_version, "1.5.0");
    assert_eq!(reference.states.len(), 12);
    reference
}

fn puma() -> SerialArm<6> {
    let robot = Robot::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/puma560.toml"
    ))
    .unwrap();
    SerialArm::new(&robot).unwrap()
}

fn matrix(rows: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), rows[0].len(), |r, c| rows[r][c])
}

/// Largest deviation of `ours` from `theirs`, relative to the largest magnitude in `theirs`.
fn deviation(ours: &DMatrix<f64>, theirs: &DMatrix<f64>) -> f64 {
    assert_eq!(ours.shape(), theirs.shape());
    (ours - theirs).amax() / theirs.amax().max(f64::MIN_POSITIVE)
}

fn dyn_matrix<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

fn vector(v: &[f64; 6]) -> DMatrix<f64> {
    DMatrix::from_column_slice(6, 1, v)
}

#[test]
fn handwritten_kinematics_and_dynamics_equal_the_robotics_toolbox() {
    let arm = puma();
    assert!(
        arm.armature(),
        "the toolbox's inertia and rne include the armature"
    );
    let mut worst: Vec<(&str, f64, String)> = Vec::new();
    let reference = reference();
    for state in &reference.states {
        let q = SVector::from(state.q);
        let qd = SVector::from(state.qd);
        let qdd = SVector::from(state.qdd);
        let checks = [
            (
                "fkine",
                dyn_matrix(&arm.end_effector(&q).to_homogeneous()),
                matrix(&state.fkine),
            ),
            (
                "fkine (frames)",
                dyn_matrix(&arm.frames(&q)[5].to_homogeneous()),
                matrix(&state.fkine),
            ),
            (
                "jacob0",
                dyn_matrix(&arm.jacobian(&q)),
                matrix(&state.jacob0),
            ),
            (
                "jacob0 (fk_jacobian)",
                dyn_matrix(&arm.fk_jacobian(&q).1),
                matrix(&state.jacob0),
            ),
            ("inertia", dyn_matrix(&arm.crba(&q)), matrix(&state.inertia)),
            (
                "coriolis",
                dyn_matrix(&arm.coriolis(&q, &qd)),
                vector(&state.coriolis_qd),
            ),
            (
                "gravload",
                dyn_matrix(&arm.gravity(&q)),
                vector(&state.gravload),
            ),
            (
                "rne",
                dyn_matrix(&arm.rnea(&q, &qd, &qdd)),
                vector(&state.rne),
            ),
        ];
        for (name, ours, theirs) in checks {
            let d = deviation(&ours, &theirs);
            assert!(
                d <= TOLERANCE,
                "{name} at {}: relative deviation {d:.3e} > {TOLERANCE:e}\nours {ours}\ntoolbox {theirs}",
                state.label
            );
            match worst.iter_mut().find(|(n, _, _)| *n == name) {
                Some(entry) if entry.1 < d => *entry = (name, d, state.label.clone()),
                Some(_) => {}
                None => worst.push((name, d, state.label.clone())),
            }
        }
    }
    for (name, d, label) in worst {
        eprintln!("{name:>22}: max relative deviation {d:.2e} (at {label})");
    }
}

#[test]
fn rigid_arm_differs_from_the_toolbox_by_the_armature_alone() {
    // With the armature off, B(q) + diag(G²·Jm) must give back the toolbox's inertia.
    let arm = puma();
    let rigid = arm.with_armature(false);
    for state in &reference().states {
        let q = SVector::from(state.q);
        let b = rigid.crba(&q) + SMatrix::<f64, 6, 6>::from_diagonal(arm.armature_inertia());
        let d = deviation(&dyn_matrix(&b), &matrix(&state.inertia));
        assert!(
            d <= TOLERANCE,
            "inertia at {}: relative deviation {d:.3e}",
            state.label
        );
    }
}
