//! The generated PUMA-560 kinematics and dynamics against the hand-written nalgebra version, and both
//! against the physics they must obey (Pinocchio-style cross-checks of independent computations).

use crate::common;

use common::{NQ, States, puma_arm, rel_diff};
use nalgebra::{Matrix4, SMatrix, SVector, Vector3};
use surfnav_generated as generated;

const STATES: usize = 50;
/// Generated vs hand-written: two implementations of the same algebra in a different order of operations.
const TOL: f64 = 1e-10;

type Vec6 = SVector<f64, NQ>;
type Mat6 = SMatrix<f64, NQ, NQ>;

fn arr(v: &Vec6) -> [f64; NQ] {
    (*v).into()
}

#[test]
fn every_function_equals_the_hand_written_version() {
    let arm = puma_arm();
    let mut states = States::new(2);
    let mut worst = 0.0_f64;
    for k in 0..STATES {
        let (q, qd, qdd) = (states.q(), states.uniform(2.0), states.uniform(5.0));
        let (qa, qda, qdda) = (arr(&q), arr(&qd), arr(&qdd));
        let (pose, jac) = arm.fk_jacobian(&q);
        let frames = arm.frames(&q);
        let checks: Vec<(&str, f64)> = vec![
            (
                "fk",
                rel_diff(
                    &Matrix4::from_column_slice(&generated::puma560_fk(&qa)),
                    &pose.to_homogeneous(),
                ),
            ),
            (
                "jacobian",
                rel_diff(
                    &SMatrix::<f64, 6, NQ>::from_column_slice(&generated::puma560_jacobian(&qa)),
                    &jac,
                ),
            ),
            (
                "inertia",
                rel_diff(
                    &Mat6::from_column_slice(&generated::puma560_inertia(&qa)),
                    &arm.crba(&q),
                ),
            ),
            (
                "coriolis",
                rel_diff(
                    &Vec6::from(generated::puma560_coriolis(&qa, &qda)),
                    &arm.coriolis(&q, &qd),
                ),
            ),
            (
                "gravity",
                rel_diff(
                    &Vec6::from(generated::puma560_gravity(&qa)),
                    &arm.gravity(&q),
                ),
            ),
            (
                "inverse_dynamics",
                rel_diff(
                    &Vec6::from(generated::puma560_inverse_dynamics(&qa, &qda, &qdda)),
                    &arm.rnea(&q, &qd, &qdd),
                ),
            ),
        ];
        let set = generated::puma560_dynamics_set(&qa, &qda);
        let set_checks = [
            (
                "dynamics_set.b",
                rel_diff(&Mat6::from_column_slice(&set.b), &arm.crba(&q)),
            ),
            (
                "dynamics_set.c",
                rel_diff(&Vec6::from(set.c), &arm.coriolis(&q, &qd)),
            ),
            (
                "dynamics_set.g",
                rel_diff(&Vec6::from(set.g), &arm.gravity(&q)),
            ),
            (
                "dynamics_set.t_ee",
                rel_diff(
                    &Matrix4::from_column_slice(&set.t_ee),
                    &pose.to_homogeneous(),
                ),
            ),
            (
                "dynamics_set.j",
                rel_diff(&SMatrix::<f64, 6, NQ>::from_column_slice(&set.j), &jac),
            ),
        ];
        let gen_frames = generated::puma560_frames(&qa);
        let frame_checks = [
            ("frames.t1", &gen_frames.t1, 0),
            ("frames.t2", &gen_frames.t2, 1),
            ("frames.t3", &gen_frames.t3, 2),
            ("frames.t4", &gen_frames.t4, 3),
            ("frames.t5", &gen_frames.t5, 4),
            ("frames.t6", &gen_frames.t6, 5),
        ]
        .map(|(name, t, i)| {
            (
                name,
                rel_diff(&Matrix4::from_column_slice(t), &frames[i].to_homogeneous()),
            )
        });
        let ee = (
            "frames.t_ee",
            rel_diff(
                &Matrix4::from_column_slice(&gen_frames.t_ee),
                &pose.to_homogeneous(),
            ),
        );
        for (name, diff) in checks
            .into_iter()
            .chain(set_checks)
            .chain(frame_checks)
            .chain([ee])
        {
            assert!(
                diff <= TOL,
                "state {k}: {name} differs from the hand-written version by {diff:e}"
            );
            worst = worst.max(diff);
        }
    }
    println!(
        "largest generated-vs-hand-written relative difference over {STATES} states: {worst:e}"
    );
}

#[test]
fn inertia_is_symmetric_positive_definite_and_equals_the_rnea_columns() {
    let mut states = States::new(3);
    for k in 0..STATES {
        let q = arr(&states.q());
        let b = Mat6::from_column_slice(&generated::puma560_inertia(&q));
        assert!(
            rel_diff(&b, &b.transpose()) <= 1e-14,
            "state {k}: B is not symmetric"
        );
        let eig = b.symmetric_eigenvalues();
        assert!(
            eig.min() > 0.0,
            "state {k}: B is not positive definite, eigenvalues {eig}"
        );
        // Column i of B is τ(q, 0, eᵢ) − g(q): the inverse dynamics (RNEA in the model script) and the
        // inertia matrix (built independently there) must agree.
        let g = Vec6::from(generated::puma560_gravity(&q));
        let b_from_rnea = Mat6::from_fn(|r, c| {
            let mut e = [0.0; NQ];
            e[c] = 1.0;
            generated::puma560_inverse_dynamics(&q, &[0.0; NQ], &e)[r] - g[r]
        });
        let diff = rel_diff(&b_from_rnea, &b);
        assert!(
            diff <= 1e-12,
            "state {k}: B and the RNEA columns differ by {diff:e}"
        );
    }
}

#[test]
fn inertia_derivative_minus_twice_coriolis_is_skew_symmetric() {
    // Along q̇, q̇ᵀ(Ḃ − 2C)q̇ = 0 with Ḃ = dB/dt = Σ ∂B/∂qᵢ q̇ᵢ by central differences along q̇.
    let mut states = States::new(4);
    let alpha = 1e-6;
    for k in 0..STATES {
        let (q, qd) = (states.q(), states.uniform(2.0));
        let b_at =
            |s: f64| Mat6::from_column_slice(&generated::puma560_inertia(&arr(&(q + qd * s))));
        let b_dot = (b_at(alpha) - b_at(-alpha)) / (2.0 * alpha);
        let c = Vec6::from(generated::puma560_coriolis(&arr(&q), &arr(&qd)));
        let lhs = qd.dot(&(b_dot * qd));
        let rhs = 2.0 * qd.dot(&c);
        let scale = lhs.abs().max(rhs.abs()).max(1.0);
        assert!(
            (lhs - rhs).abs() <= 1e-6 * scale,
            "state {k}: q̇ᵀḂq̇ = {lhs}, 2q̇ᵀCq̇ = {rhs}"
        );
    }
}

#[test]
fn jacobian_equals_finite_differences_of_the_pose() {
    let mut states = States::new(5);
    let alpha = 1e-7;
    for k in 0..STATES {
        let q = states.q();
        let j = SMatrix::<f64, 6, NQ>::from_column_slice(&generated::puma560_jacobian(&arr(&q)));
        let t = |q: &Vec6| Matrix4::from_column_slice(&generated::puma560_fk(&arr(q)));
        let r0 = t(&q).fixed_view::<3, 3>(0, 0).into_owned();
        for i in 0..NQ {
            let mut dq = Vec6::zeros();
            dq[i] = alpha;
            let (tp, tm) = (t(&(q + dq)), t(&(q - dq)));
            let v: Vector3<f64> =
                (tp.fixed_view::<3, 1>(0, 3) - tm.fixed_view::<3, 1>(0, 3)) / (2.0 * alpha);
            // ω from Ṙ Rᵀ = [ω]×.
            let r_dot = (tp.fixed_view::<3, 3>(0, 0) - tm.fixed_view::<3, 3>(0, 0)) / (2.0 * alpha);
            let w = r_dot * r0.transpose();
            let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let column = j.column(i);
            let err = (column.fixed_rows::<3>(0) - v)
                .amax()
                .max((column.fixed_rows::<3>(3) - omega).amax());
            assert!(
                err <= alpha.sqrt(),
                "state {k}, joint {i}: Jacobian column off by {err:e}"
            );
        }
    }
}

#[test]
fn unactuated_arm_without_gravity_conserves_kinetic_energy() {
    // q̈ = −B⁻¹ C(q, q̇)q̇ (no torque, no gravity: C from the generated Coriolis function, which has none),
    // RK4 at 0.1 ms over 1 s; T = ½ q̇ᵀ B q̇ must stay constant.
    let mut states = States::new(6);
    let (dt, steps) = (1e-4, 10_000);
    let accel = |q: &Vec6, qd: &Vec6| -> Vec6 {
        let b = Mat6::from_column_slice(&generated::puma560_inertia(&arr(q)));
        let c = Vec6::from(generated::puma560_coriolis(&arr(q), &arr(qd)));
        b.cholesky().expect("B positive definite").solve(&(-c))
    };
    let energy = |q: &Vec6, qd: &Vec6| {
        0.5 * qd.dot(&(Mat6::from_column_slice(&generated::puma560_inertia(&arr(q))) * qd))
    };
    for k in 0..3 {
        let (mut q, mut qd) = (states.q(), states.uniform(1.5));
        let e0 = energy(&q, &qd);
        for _ in 0..steps {
            let (k1q, k1v) = (qd, accel(&q, &qd));
            let (k2q, k2v) = (
                qd + k1v * (dt / 2.0),
                accel(&(q + k1q * (dt / 2.0)), &(qd + k1v * (dt / 2.0))),
            );
            let (k3q, k3v) = (
                qd + k2v * (dt / 2.0),
                accel(&(q + k2q * (dt / 2.0)), &(qd + k2v * (dt / 2.0))),
            );
            let (k4q, k4v) = (qd + k3v * dt, accel(&(q + k3q * dt), &(qd + k3v * dt)));
            q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
            qd += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
        }
        let drift = (energy(&q, &qd) - e0).abs() / e0;
        assert!(
            drift < 1e-6,
            "run {k}: kinetic energy drifted by {drift:e} (relative) over 1 s"
        );
    }
}
