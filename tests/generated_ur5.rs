//! The UR5's generated functions (codegen/robots/ur5.toml, imported from its URDF, general joints) against
//! the hand-written model of the same file. With tests/pinocchio/test_ur5.py (the hand-written model
//! against Pinocchio on the URDF) this ties the generated UR5 to an independent peer.

mod common;

use common::rel_diff;
use nalgebra::{Matrix4, SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use surfnav::robot::Robot;
use surfnav::robot::arm::SerialArm;
use surfnav_generated as generated;

/// Two implementations of the same algebra in another order of operations.
const TOL: f64 = 1e-10;

#[test]
fn the_generated_ur5_equals_the_hand_written_model_of_its_file() {
    let robot = Robot::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/ur5.toml"
    ))
    .expect("the imported UR5");
    assert_eq!(
        robot.file_fnv1a64,
        generated::UR5_ROBOT_FILE_FNV1A64,
        "run `make codegen`"
    );
    let arm = SerialArm::<6>::new(&robot).expect("6 joints");
    let mut rng = Pcg64::seed_from_u64(3);
    let mut worst = [0.0_f64; 6];
    for _ in 0..100 {
        let v =
            |rng: &mut Pcg64, h: f64| SVector::<f64, 6>::from_fn(|_, _| rng.random_range(-h..h));
        let (q, qd, qdd) = (v(&mut rng, 3.0), v(&mut rng, 2.0), v(&mut rng, 5.0));
        let (qa, qda, qdda): ([f64; 6], [f64; 6], [f64; 6]) = (q.into(), qd.into(), qdd.into());
        let (pose, jacobian) = arm.fk_jacobian(&q);
        let diffs = [
            rel_diff(
                &Matrix4::from_column_slice(&generated::ur5_fk(&qa)),
                &pose.to_homogeneous(),
            ),
            rel_diff(
                &SMatrix::<f64, 6, 6>::from_column_slice(&generated::ur5_jacobian(&qa)),
                &jacobian,
            ),
            rel_diff(
                &SMatrix::<f64, 6, 6>::from_column_slice(&generated::ur5_inertia(&qa)),
                &arm.crba(&q),
            ),
            rel_diff(
                &SVector::from(generated::ur5_coriolis(&qa, &qda)),
                &arm.coriolis(&q, &qd),
            ),
            rel_diff(
                &SVector::from(generated::ur5_gravity(&qa)),
                &arm.gravity(&q),
            ),
            rel_diff(
                &SVector::from(generated::ur5_inverse_dynamics(&qa, &qda, &qdda)),
                &arm.rnea(&q, &qd, &qdd),
            ),
        ];
        for (w, d) in worst.iter_mut().zip(diffs) {
            *w = w.max(d);
        }
    }
    eprintln!("largest relative differences (fk, J, B, C q̇, g, τ): {worst:?}");
    assert!(worst.iter().all(|&d| d < TOL), "{worst:?}");
}
