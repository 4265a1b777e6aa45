//! The generated robot the std layers (scenario files, the simulator, the sweep and the CLI) are written at:
//! the PUMA-560's type, its dimensions and its robot file. Every robot they run has these dimensions (6
//! joints, the PUMA's parameter layout: checked at compile time in [`super::registry`]); the control core is
//! generic over the robot and needs none of this (docs/design.md, "Layers").

use surfnav_generated::GeneratedDynamics;

/// The generated robot: its unit type implements the generic traits on its generated functions.
pub type Generated = surfnav_generated::Puma560;

/// Joints of [`Generated`].
pub const NQ: usize = surfnav_generated::PUMA560_NQ;

/// Length of [`Generated`]'s parameter vector.
pub const NP: usize = <Generated as surfnav_generated::ParamLayout>::LEN;

/// The named layout of [`Generated`]'s parameter vector, as a module (`layout::EPS_PERP`, ...).
pub use surfnav_generated::puma560_params as layout;

/// The robot file [`Generated`] was built from, embedded.
pub const ROBOT_TOML: &str = include_str!("../../codegen/robots/puma560.toml");

/// The name of [`Generated`]'s robot file (`name` in it).
pub const NAME: &str = <Generated as GeneratedDynamics<NQ>>::NAME;

/// The switched controller for [`Generated`]'s dimensions, on the functions `F` (the generated ones by
/// default).
pub type Controller<F = Generated> = crate::control::Controller<F, NQ, NP>;

/// A measurement of [`Generated`]'s joints.
pub type Measurement = crate::control::Measurement<NQ>;

/// A configuration of the controller for [`Generated`].
pub type ControllerConfig = crate::control::ControllerConfig<NQ, NP>;
