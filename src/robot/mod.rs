//! The robot layer: everything about the arm that is not the scene. The robot file ([`Robot`]: joints,
//! inertial parameters, limits, collision spheres, singularity table), the hand-written model on it
//! ([`arm::SerialArm`], [`kinematics`], [`dynamics`], [`model`]: the reference the generated code is checked
//! against), the inverse kinematics of the anthropomorphic arm ([`ik`]), and the generated robots: the one
//! the std layers are written at ([`generated`]) and every one a scenario can run on ([`registry`]).
//!
//! Architecture invariant: nothing here knows a scene, a scenario or a run; the layers above ask the robot.

pub mod arm;
#[cfg(feature = "casadi-c")]
pub mod casadi;
pub mod cell;
pub mod chain;
pub mod dynamics;
mod error;
mod file;
pub mod generated;
pub mod ik;
pub mod kinematics;
mod link;
pub mod measures;
pub mod model;
pub mod registry;
mod singularities;

pub use error::RobotError;
pub use file::{
    AXIS_NORM_TOLERANCE, CodegenConfig, Joint, JointLimits, Link, Robot, Sphere, Tool, fnv1a64,
};
pub use singularities::{
    ElbowSingularity, ShoulderSingularity, SingularityTable, WristSingularity,
};
