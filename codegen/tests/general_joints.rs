//! The CasADi model of a robot file written with general joints (URDF's convention: a fixed origin, then the
//! rotation about `axis`) against the DH model of the same arm: the PUMA-560 as `tests/data/puma560_joints.toml`
//! and as `codegen/robots/puma560.toml`. The tapes of the first (`codegen/tests/general_joints/`, written by
//! `codegen/build.py --robots tests/data`; `make codegen-check` fails if they are stale) run through the tape
//! interpreter at the committed DH tapes' golden inputs must give the DH tapes' golden outputs: the same pose,
//! B(q), g(q) and τ from a different chain of frames, inertias and algorithms, and the same β factors from the
//! generic singularity measures of a `[singularities]` table as from the DH closed forms.
//!
//! Tolerance 1e-12 × the output's largest magnitude (at least 1): both sides are double precision with
//! different operation orders and agree to about 1e-15 (printed with `--nocapture`), while a wrong frame,
//! axis or inertia shows at 1e-6 or more.

use std::path::{Path, PathBuf};

use surfnav_codegen::interp;
use surfnav_codegen::tape::Tape;

const TOLERANCE: f64 = 1e-12;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn tape(path: PathBuf) -> Tape {
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Tape::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The largest entry difference over all outputs relative to each output's largest magnitude (at least 1).
fn difference(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            assert_eq!(x.len(), y.len());
            let scale = x.iter().chain(y).fold(1.0_f64, |m, v| m.max(v.abs()));
            x.iter()
                .zip(y)
                .fold(0.0_f64, |m, (u, v)| m.max((u - v).abs()))
                / scale
        })
        .fold(0.0, f64::max)
}

#[test]
fn general_joint_tapes_equal_the_dh_tapes_at_their_golden_inputs() {
    // nav_factors: the general-joint PUMA's singularity factors come from its `[singularities]` table
    // (docs/singularities.md), the DH PUMA's from the closed forms; the spheres are the same ones.
    for function in [
        "fk",
        "inertia",
        "gravity",
        "inverse_dynamics",
        "nav_factors",
    ] {
        let general = tape(root().join(format!(
            "codegen/tests/general_joints/puma560_joints_{function}.json"
        )));
        let dh = tape(root().join(format!("codegen/tapes/puma560_{function}.json")));
        assert_eq!(general.robot, "puma560_joints");
        assert!(!dh.golden.is_empty() && !general.golden.is_empty());
        let mut worst = 0.0_f64;
        for golden in &dh.golden {
            let d = difference(&interp::run(&general, &golden.inputs), &golden.outputs);
            assert!(
                d <= TOLERANCE,
                "{function}: general joints differ from DH by {d:e}"
            );
            worst = worst.max(d);
        }
        // And the fixture's own golden vectors (CasADi's values) against the interpreter.
        for golden in &general.golden {
            let d = difference(&interp::run(&general, &golden.inputs), &golden.outputs);
            assert!(
                d <= TOLERANCE,
                "{function}: interpreter differs from CasADi by {d:e}"
            );
        }
        eprintln!(
            "{function}: largest relative difference from DH over {} states: {worst:e}",
            dh.golden.len()
        );
    }
}
