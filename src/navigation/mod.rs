//! The hand-written navigation functions of the three modes (paper §III-C, §IV-B, §V; docs/navigation.md is
//! the contract for every formula): φ, ∇φ, the vector fields and the derivatives the control laws (8) and (10)
//! need, the Hessian for the saddle-point set P₁, and the factors of β for monitoring.
//!
//! They are what a careful engineer writes without a code generator: each formula once, over a
//! [`Scalar`](crate::autodiff::Scalar) that is `f64` or a fixed-size forward-mode dual number
//! ([`crate::autodiff`]: plain arrays, no heap), so the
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
//! - [`HandWritten`]: all of it behind the control core's `ControlFunctions`, run by the same controller.
//!
//! The forward kinematics over any scalar they are built on is the robot layer's
//! ([`crate::robot::chain`]), as are the singularity measures ([`crate::robot::measures`]).

mod handwritten;
mod navigator;
#[cfg(test)]
pub(crate) use navigator::reference;
mod pairs;
pub mod params;
mod scene;
pub mod transit;

pub use crate::control::{SaddleTest, dissipative_force, dissipative_jacobian, saddle_set_p1};
pub use handwritten::HandWritten;
pub use navigator::{
    BeltDistance, Factors, NQ, NavOutput, Navigator, ProximityArgument, SingularityMeasures,
    TrackingOutput,
};
pub use pairs::{Pair, Part, Target};
pub use scene::{
    Ball, EllipsoidShape, FactorScales, JointTerm, KAPPA_MIN, KAPPA_MIN_REASON, Mode, NavScene,
    NavigationError, PerMode,
};
