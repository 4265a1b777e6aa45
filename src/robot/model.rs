//! The terms of the robot model, eq. (1) `B(q)q̈ + C(q, q̇)q̇ + g(q) + Jᵀ(q)F = τ`, at one state: evaluated
//! by the generated code when the robot has some, by the hand-written version otherwise.
//!
//! This is what `surfnav model` prints, and the one place that knows which robot files have generated code.

use nalgebra::{Matrix4, SMatrix, SVector};
use serde::Serialize;

use surfnav_generated::{GeneratedDynamics, GeneratedRobot};

use crate::control::matrix;
use crate::robot::Robot;
use crate::robot::arm::SerialArm;
use crate::robot::generated::NP;
use crate::robot::registry::{Visit, Which};

/// Number of joints of the arms surfnav is built for (the generated PUMA-560's).
pub use crate::robot::generated::NQ;

/// Which implementation computed a [`ModelTerms`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Implementation {
    /// The flat functions of `surfnav-generated`.
    Generated,
    /// The nalgebra version in [`crate::robot::kinematics`] and [`crate::robot::dynamics`].
    HandWritten,
}

/// Every term of eq. (1) at one state `(q, q̇, q̈)`, in the robot's own base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelTerms {
    /// Who computed the terms.
    pub implementation: Implementation,
    /// End-effector pose, homogeneous 4×4.
    pub pose: Matrix4<f64>,
    /// Geometric Jacobian of the end effector, rows [v; ω].
    pub jacobian: SMatrix<f64, 6, NQ>,
    /// Inertia matrix B(q).
    pub inertia: SMatrix<f64, NQ, NQ>,
    /// Coriolis and centrifugal torques C(q, q̇)q̇.
    pub coriolis: SVector<f64, NQ>,
    /// Gravity torques g(q).
    pub gravity: SVector<f64, NQ>,
    /// Inverse dynamics τ = B(q)q̈ + C(q, q̇)q̇ + g(q).
    pub tau: SVector<f64, NQ>,
}

impl ModelTerms {
    /// Evaluates the terms with the generated code if `robot` has some, else with the hand-written version.
    ///
    /// `rigid` leaves the motor armature G²Jm out of B and τ, whatever the robot file says. The generated
    /// code bakes in the file's choice, so the armature is subtracted from its B and τ: the difference is
    /// exact, since armature only adds the constant diagonal diag(G²Jm) to B.
    pub fn evaluate(
        robot: &Robot,
        arm: &SerialArm<NQ>,
        state: &JointState,
        rigid: bool,
    ) -> ModelTerms {
        if let Some(mut terms) = generated_model_terms(robot, state) {
            if rigid && robot.armature {
                let armature = arm.armature_inertia();
                for i in 0..NQ {
                    terms.inertia[(i, i)] -= armature[i];
                    terms.tau[i] -= armature[i] * state.qdd[i];
                }
            }
            terms
        } else {
            Self::hand_written(&arm.with_armature(robot.armature && !rigid), state)
        }
    }

    /// The terms from the generated functions of `R` (armature as its robot file says).
    pub fn generated<R: GeneratedDynamics<NQ>>(state: &JointState) -> ModelTerms {
        let (q, qd, qdd) = (state.q.into(), state.qd.into(), state.qdd.into());
        ModelTerms {
            implementation: Implementation::Generated,
            pose: matrix(R::fk(&q)),
            jacobian: matrix(R::jacobian(&q)),
            inertia: matrix(R::inertia(&q)),
            coriolis: SVector::from(R::coriolis(&q, &qd)),
            gravity: SVector::from(R::gravity(&q)),
            tau: SVector::from(R::inverse_dynamics(&q, &qd, &qdd)),
        }
    }

    /// The terms from the hand-written nalgebra version.
    pub fn hand_written(arm: &SerialArm<NQ>, state: &JointState) -> ModelTerms {
        let (pose, jacobian) = arm.fk_jacobian(&state.q);
        ModelTerms {
            implementation: Implementation::HandWritten,
            pose: pose.to_homogeneous(),
            jacobian,
            inertia: arm.crba(&state.q),
            coriolis: arm.coriolis(&state.q, &state.qd),
            gravity: arm.gravity(&state.q),
            tau: arm.rnea(&state.q, &state.qd, &state.qdd),
        }
    }
}

/// A joint state (q, q̇, q̈) in rad, rad/s, rad/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState {
    /// Joint angles, rad.
    pub q: SVector<f64, NQ>,
    /// Joint rates, rad/s.
    pub qd: SVector<f64, NQ>,
    /// Joint accelerations, rad/s².
    pub qdd: SVector<f64, NQ>,
}

/// The terms of eq. (1) from the generated code of whichever generated robot `robot` is ([`Which::of`]: every
/// robot of the generated crate); `None` for a robot file with no generated code, or changed since
/// `make codegen`.
pub fn generated_model_terms(robot: &Robot, state: &JointState) -> Option<ModelTerms> {
    struct Terms<'a>(&'a JointState);
    impl Visit for Terms<'_> {
        type Output = ModelTerms;
        fn visit<R: GeneratedRobot<NQ, NP, Robot = R>>(self) -> ModelTerms {
            ModelTerms::generated::<R>(self.0)
        }
    }
    Which::of(robot).map(|which| which.visit(Terms(state)))
}
