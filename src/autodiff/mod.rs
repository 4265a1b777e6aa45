//! Forward-mode automatic differentiation for the hand-written functions: the [`Scalar`] trait they are
//! written over (`f64`, or a dual number), and fixed-size dual numbers on plain arrays ([`dual`]: no heap,
//! no branch per operation), so that each formula is written once and its derivatives come from the same
//! expressions as its value. num-dual's dual numbers, the independent reference, implement [`Scalar`] in
//! the tests.
//!
//! Architecture invariant: pure arithmetic; knows no robot, scene or file.

pub mod dual;
pub mod scalar;

pub use scalar::{Scalar, Vec3};
