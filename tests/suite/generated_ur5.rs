//! The generated functions of the arms imported from their URDFs (codegen/robots/ur3.toml, ur5.toml, ur10.toml,
//! general joints) against the hand-written model of the same file. With tests/pinocchio/test_urdf_arms.py
//! (the generated functions against Pinocchio on the URDF) this ties each generated arm to an independent peer.

use crate::common;

use common::rel_diff;
use nalgebra::{Matrix4, SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use surfnav::robot::Robot;
use surfnav::robot::arm::SerialArm;
use surfnav_generated::{self as generated, GeneratedDynamics};

/// Two implementations of the same algebra in another order of operations.
const TOL: f64 = 1e-10;

/// `R`'s generated fk, J, B, C q̇, g and τ against the hand-written model of its robot file `file`.
fn check<R: GeneratedDynamics<6>>(file: &str) {
    let robot = Robot::load(format!(
        "{}/codegen/robots/{file}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("the imported arm");
    assert_eq!(robot.name, R::NAME);
    assert_eq!(
        robot.file_fnv1a64,
        R::ROBOT_FILE_FNV1A64,
        "run `make codegen`"
    );
    let arm = SerialArm::<6>::new(&robot).expect("6 joints");
    let mut rng = Pcg64::seed_from_u64(3);
    let mut worst = [0.0_f64; 6];
    let flat = |m: &[[f64; 6]; 6]| SMatrix::<f64, 6, 6>::from_column_slice(m.as_flattened());
    for _ in 0..100 {
        let v =
            |rng: &mut Pcg64, h: f64| SVector::<f64, 6>::from_fn(|_, _| rng.random_range(-h..h));
        let (q, qd, qdd) = (v(&mut rng, 3.0), v(&mut rng, 2.0), v(&mut rng, 5.0));
        let (qa, qda, qdda): ([f64; 6], [f64; 6], [f64; 6]) = (q.into(), qd.into(), qdd.into());
        let (pose, jacobian) = arm.fk_jacobian(&q);
        let diffs = [
            rel_diff(
                &Matrix4::from_column_slice(R::fk(&qa).as_flattened()),
                &pose.to_homogeneous(),
            ),
            rel_diff(&flat(&R::jacobian(&qa)), &jacobian),
            rel_diff(&flat(&R::inertia(&qa)), &arm.crba(&q)),
            rel_diff(
                &SVector::from(R::coriolis(&qa, &qda)),
                &arm.coriolis(&q, &qd),
            ),
            rel_diff(&SVector::from(R::gravity(&qa)), &arm.gravity(&q)),
            rel_diff(
                &SVector::from(R::inverse_dynamics(&qa, &qda, &qdda)),
                &arm.rnea(&q, &qd, &qdd),
            ),
        ];
        for (w, d) in worst.iter_mut().zip(diffs) {
            *w = w.max(d);
        }
    }
    eprintln!("{file}: largest relative differences (fk, J, B, C q̇, g, τ): {worst:?}");
    assert!(worst.iter().all(|&d| d < TOL), "{file}: {worst:?}");
}

#[test]
fn the_generated_ur5_equals_the_hand_written_model_of_its_file() {
    check::<generated::Ur5>("ur5.toml");
    // The flat functions are the trait's.
    let q = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6];
    assert_eq!(
        &generated::ur5_fk(&q)[..],
        <generated::Ur5 as GeneratedDynamics<6>>::fk(&q).as_flattened()
    );
}

#[test]
fn the_generated_ur3_equals_the_hand_written_model_of_its_file() {
    check::<generated::Ur3>("ur3.toml");
}

#[test]
fn the_generated_ur10_equals_the_hand_written_model_of_its_file() {
    check::<generated::Ur10>("ur10.toml");
}
