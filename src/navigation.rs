//! The hand-written navigation functions of the three modes (paper §III-C, §IV-B, §V; docs/navigation.md is
//! the contract for every formula): φ, ∇φ, the vector fields and the derivatives the control laws (8) and (10)
//! need, the Hessian for the saddle-point set P₁, and the factors of β for monitoring.
//!
//! They are what a careful engineer writes without a code generator: each formula once, over a [`Scalar`]
//! that is `f64` or a fixed-size forward-mode dual number ([`dual`]: plain arrays, no heap), so the
//! derivatives come from the same expressions as the values; num-dual's dual numbers, the independent
//! reference, evaluate the same formulas in the tests. They are the reference the generated
//! `surfnav-generated` functions must equal and the baseline they must beat.
//!
//! - [`NavScene`]: the scene in the robot's base frame; [`Mode`].
//! - [`Navigator`]: the functions of one robot in one scene ([`NavOutput`], [`TrackingOutput`], [`Factors`],
//!   [`BeltDistance`]).
//! - [`Pair`] ([`Part`], [`Target`]): the (robot part, scene object) pairs of the proximity factors, which the
//!   collision monitor reports the same way.
//! - [`dissipative_force`] (F_T of eq. (6)), its Jacobian [`dissipative_jacobian`], and [`saddle_set_p1`] (§V-B).
//! - [`Frame`], [`Poses`] and [`SerialArm::poses`](crate::arm::SerialArm::poses): forward kinematics over any
//!   scalar.

mod chain;
pub mod dual;
mod navigator;
mod pairs;
pub mod params;
mod scalar;
mod scene;
mod singularities;
pub(crate) use singularities::Singularities;

pub use crate::control::{SaddleTest, dissipative_force, dissipative_jacobian, saddle_set_p1};
pub use chain::{Frame, Poses};
pub use navigator::{
    BeltDistance, Factors, NQ, NavOutput, Navigator, ProximityArgument, SingularityMeasures,
    TrackingOutput,
};
pub use pairs::{Pair, Part, Target};
pub use scalar::{Scalar, Vec3};
pub use scene::{
    Ball, EllipsoidShape, FactorScales, JointTerm, KAPPA_MIN, KAPPA_MIN_REASON, Mode, NavScene,
    NavigationError, PerMode,
};
