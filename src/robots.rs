//! The robot the std layers (scenario files, the simulator, the sweep and the CLI) run, named once: the
//! PUMA-560's glue. The control core ([`crate::control`]) is generic over the robot
//! (`surfnav_generated::GeneratedRobot`); what reads a scenario file fixes it here, so that a second robot
//! is a second set of these names, not an edit across `src/` (docs/design.md, "Layers of `src/`").

use surfnav_generated::traits::NavFactors;
use surfnav_generated::{GeneratedDynamics, GeneratedRobot, ParamLayout};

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
    terms::<Generated>(robot, state)
        .or_else(|| terms::<surfnav_generated::Ur5>(robot, state))
        .or_else(|| terms::<surfnav_generated::Ur3>(robot, state))
        .or_else(|| terms::<surfnav_generated::Ur10>(robot, state))
}

/// The switched controller for [`Generated`]'s dimensions, on the functions `F` (the generated ones by
/// default).
pub type Controller<F = Generated> = crate::control::Controller<F, NQ, NP>;

/// A measurement of [`Generated`]'s joints.
pub type Measurement = crate::control::Measurement<NQ>;

/// A configuration of the controller for [`Generated`].
pub type ControllerConfig = crate::control::ControllerConfig<NQ, NP>;

/// What to do with one generated robot's type, for [`Which::visit`]: a closure generic over the robot.
pub trait Visit {
    /// The result.
    type Output;
    /// Calls the visitor with the robot `R`.
    fn visit<R: GeneratedRobot<NQ, NP, Robot = R>>(self) -> Self::Output;
}

/// [`Which`] over the robots `surfnav_generated::with_navigating_robots!` lists: every generated robot
/// with navigation functions, each checked at compile time to share [`Generated`]'s parameter layout
/// length (the std layers fill one [`crate::navigation::params::NavParams`] for each; its offsets are
/// checked by `tests/navigation_ur5.rs`).
macro_rules! which {
    ($($robot:ident),+) => {
        /// A generated robot a scenario can run on: one with every navigation function (the variants are
        /// the generated crate's unit types, so `make codegen` of a new robot file adds one).
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Which {
            $(
                #[doc = concat!("`surfnav_generated::", stringify!($robot), "`.")]
                $robot,
            )+
        }

        $(const _: () = assert!(<surfnav_generated::$robot as ParamLayout>::LEN == NP);)+

        impl Which {
            /// Every robot a scenario can run on.
            pub const ALL: &[Which] = &[$(Which::$robot),+];

            /// `visitor` on this robot's type.
            pub fn visit<V: Visit>(self, visitor: V) -> V::Output {
                match self {
                    $(Which::$robot => visitor.visit::<surfnav_generated::$robot>(),)+
                }
            }
        }
    };
}

surfnav_generated::with_navigating_robots!(which);

impl Which {
    /// The generated robot `robot` is (same name, same file bytes), if any.
    pub fn of(robot: &Robot) -> Option<Which> {
        struct Matches<'a>(&'a Robot);
        impl Visit for Matches<'_> {
            type Output = bool;
            fn visit<R: GeneratedRobot<NQ, NP, Robot = R>>(self) -> bool {
                is_generated::<R, NQ>(self.0)
            }
        }
        Which::ALL.iter().copied().find(|w| w.visit(Matches(robot)))
    }

    /// The robot file's `name`.
    pub fn name(self) -> &'static str {
        struct Name;
        impl Visit for Name {
            type Output = &'static str;
            fn visit<R: GeneratedRobot<NQ, NP, Robot = R>>(self) -> &'static str {
                <R as GeneratedDynamics<NQ>>::NAME
            }
        }
        self.visit(Name)
    }

    /// The β factors at `q` from this robot's generated `nav_factors`.
    pub fn nav_factors(self, q: &[f64; NQ], params: &[f64; NP]) -> NavFactors {
        struct Factors<'a>(&'a [f64; NQ], &'a [f64; NP]);
        impl Visit for Factors<'_> {
            type Output = NavFactors;
            fn visit<R: GeneratedRobot<NQ, NP, Robot = R>>(self) -> NavFactors {
                R::nav_factors(self.0, self.1)
            }
        }
        self.visit(Factors(q, params))
    }
}
