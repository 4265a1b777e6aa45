//! Helpers shared by the integration tests: the PUMA-560 robot file, seeded random states, tolerances, the
//! golden vectors of the committed tapes and a finite-difference comparison; `navigation` holds the
//! navigation tests every robot runs; `venv` the project's Python for the code generator's scripts.
#![allow(dead_code, unreachable_pub)]

pub mod navigation;
pub mod venv;

use nalgebra::{Dim, Matrix, SVector, Storage};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use surfnav::robot::Robot;
use surfnav::robot::arm::SerialArm;

pub const NQ: usize = 6;

pub fn puma_robot() -> Robot {
    Robot::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/puma560.toml"
    ))
    .expect("robot file")
}

pub fn puma_arm() -> SerialArm<NQ> {
    SerialArm::new(&puma_robot()).expect("6 joints")
}

/// Seeded random states: q inside the joint limits, q̇ in [−2, 2] rad/s, q̈ in [−5, 5] rad/s².
pub struct States {
    rng: Pcg64,
    q_min: [f64; NQ],
    q_max: [f64; NQ],
}

impl States {
    pub fn new(seed: u64) -> Self {
        let limits = puma_robot().joint_limits::<NQ>().expect("limits");
        States {
            rng: Pcg64::seed_from_u64(seed),
            q_min: limits.q_min,
            q_max: limits.q_max,
        }
    }

    pub fn q(&mut self) -> SVector<f64, NQ> {
        SVector::from_fn(|i, _| self.rng.random_range(self.q_min[i]..self.q_max[i]))
    }

    pub fn uniform(&mut self, half_width: f64) -> SVector<f64, NQ> {
        SVector::from_fn(|_, _| self.rng.random_range(-half_width..half_width))
    }
}

/// Largest entry-wise difference relative to the reference's largest magnitude (at least 1): structural
/// zeros come out as 1e-17 on one side and exactly 0 on the other, so a per-entry relative error is
/// meaningless for them.
pub fn rel_diff<R: Dim, C: Dim, S1: Storage<f64, R, C>, S2: Storage<f64, R, C>>(
    a: &Matrix<f64, R, C, S1>,
    reference: &Matrix<f64, R, C, S2>,
) -> f64 {
    assert_eq!(a.shape(), reference.shape());
    let scale = reference.amax().max(1.0);
    a.iter()
        .zip(reference.iter())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// One golden vector of a tape: the inputs CasADi evaluated the function at and its outputs.
#[derive(serde::Deserialize)]
pub struct Golden {
    pub inputs: Vec<Vec<f64>>,
    pub outputs: Vec<Vec<f64>>,
}

/// The golden vectors of `codegen/tapes/<name>.json` (at least 50).
pub fn golden(name: &str) -> Vec<Golden> {
    #[derive(serde::Deserialize)]
    struct Tape {
        golden: Vec<Golden>,
    }
    let path = format!("{}/codegen/tapes/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let tape: Tape =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("tape")).expect("tape JSON");
    assert!(
        tape.golden.len() >= 50,
        "{name}: only {} golden vectors",
        tape.golden.len()
    );
    tape.golden
}

pub fn a6(v: &[f64]) -> [f64; 6] {
    v.try_into().expect("6 values")
}

pub fn a3(v: &[f64]) -> [f64; 3] {
    v.try_into().expect("3 values")
}

/// `analytic` against `numeric` (finite differences) within 1e-6 of the larger magnitude (at least 1e-3).
pub fn fd_close(what: &str, analytic: &[f64], numeric: &[f64]) {
    let scale = analytic
        .iter()
        .chain(numeric)
        .fold(1e-3_f64, |m, x| m.max(x.abs()));
    for (i, (a, n)) in analytic.iter().zip(numeric).enumerate() {
        assert!(
            (a - n).abs() <= 1e-6 * scale,
            "{what}[{i}]: analytic {a} vs finite differences {n} (scale {scale})"
        );
    }
}
