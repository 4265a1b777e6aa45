//! The robot the std layers (scenario files, the simulator, the sweep and the CLI) run, named once: the
//! PUMA-560's glue. The control core ([`crate::control`]) is generic over the robot
//! (`surfnav_generated::GeneratedRobot`); what reads a scenario file fixes it here, so that a second robot
//! is a second set of these names, not an edit across `src/` (docs/design.md, "Layers of `src/`").

use surfnav_generated::GeneratedDynamics;

use crate::model::{JointState, ModelTerms, is_generated};
use crate::robot::Robot;

#[cfg(feature = "casadi-c")]
pub mod casadi;

/// The generated robot: its unit type implements the generic traits on its generated functions.
pub type Generated = surfnav_generated::Puma560;

/// [`Generated`] as the plant's model.
pub type GeneratedArm = crate::plant::GeneratedModel<Generated, NQ, NP>;

/// Joints of [`Generated`].
pub const NQ: usize = surfnav_generated::PUMA560_NQ;

/// Length of [`Generated`]'s parameter vector.
pub const NP: usize = <Generated as surfnav_generated::ParamLayout>::LEN;

/// The named layout of [`Generated`]'s parameter vector, as a module (`layout::EPS_PERP`, ...).
pub use surfnav_generated::puma560_params as layout;

/// The robot file [`Generated`] was built from, embedded.
pub const ROBOT_TOML: &str = include_str!("../codegen/robots/puma560.toml");

/// The name of [`Generated`]'s robot file (`name` in it).
pub const NAME: &str = <Generated as GeneratedDynamics<NQ>>::NAME;

/// The terms of eq. (1) from the generated code of whichever generated robot `robot` is (the std layers'
/// robot, or one with kinematics and dynamics only, such as the UR5 imported from its URDF); `None` for a
/// robot file with no generated code, or changed since `make codegen`.
pub fn generated_model_terms(robot: &Robot, state: &JointState) -> Option<ModelTerms> {
    fn terms<R: GeneratedDynamics<NQ>>(robot: &Robot, state: &JointState) -> Option<ModelTerms> {
        is_generated::<R, NQ>(robot).then(|| ModelTerms::generated::<R>(state))
    }
    terms::<Generated>(robot, state).or_else(|| terms::<surfnav_generated::Ur5>(robot, state))
}

/// The switched controller for [`Generated`]'s dimensions, on the functions `F` (the generated ones by
/// default).
pub type Controller<F = Generated> = crate::control::Controller<F, NQ, NP>;

/// A measurement of [`Generated`]'s joints.
pub type Measurement = crate::control::Measurement<NQ>;

/// A configuration of the controller for [`Generated`].
pub type ControllerConfig = crate::control::ControllerConfig<NQ, NP>;
