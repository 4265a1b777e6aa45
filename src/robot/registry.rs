//! Every generated robot the std layers can run, named once: [`Which`], one variant per robot of the
//! generated crate's `with_navigating_robots!` list (so `make codegen` of a new robot file adds one), with its
//! robot file embedded. Every place that picks a robot reads it: a scenario's `robot.file` and the
//! simulation, the model terms of `surfnav model` ([`super::model`]) and Python's `robot=`. The dimensions
//! the std layers are written at are [`super::generated`]'s.

use surfnav_generated::traits::NavFactors;
use surfnav_generated::{GeneratedDynamics, GeneratedRobot, ParamLayout};

use super::file::Robot;
use super::generated::{NP, NQ};

/// Whether `robot` is the robot file `R` was generated from (same name and same bytes).
pub fn is_generated<R: GeneratedDynamics<N>, const N: usize>(robot: &Robot) -> bool {
    robot.name == R::NAME && robot.file_fnv1a64 == R::ROBOT_FILE_FNV1A64
}

/// What to do with one generated robot's type, for [`Which::visit`]: a closure generic over the robot.
pub trait Visit {
    /// The result.
    type Output;
    /// Calls the visitor with the robot `R` (a unit type of the generated crate, so `'static`: a visitor
    /// may box a controller on it as a trait object).
    fn visit<R: GeneratedRobot<NQ, NP, Robot = R> + 'static>(self) -> Self::Output;
}

/// [`Which`] over the robots `surfnav_generated::with_navigating_robots!` lists: every generated robot
/// with navigation functions, each checked at compile time to share [`Generated`]'s parameter layout
/// length (the std layers fill one [`crate::navigation::params::NavParams`] for each; its offsets are
/// checked by `tests/suite/navigation_ur5.rs`).
macro_rules! which {
    ($($robot:ident = $file:literal),+) => {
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

            /// The robot file this robot's code was generated from (relative to the workspace root), and its
            /// text, embedded.
            pub fn file(self) -> (&'static str, &'static str) {
                match self {
                    $(Which::$robot => (
                        $file,
                        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/", $file)),
                    ),)+
                }
            }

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

    /// The generated robot whose robot file's `name` is `name`.
    pub fn named(name: &str) -> Option<Which> {
        Which::ALL.iter().copied().find(|w| w.name() == name)
    }

    /// This robot's file, embedded: the one its code was generated from.
    pub fn robot(self) -> Result<Robot, crate::robot::RobotError> {
        Robot::from_toml_str(self.file().1)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_generated_robot_is_found_by_its_name_and_by_its_embedded_file() {
        let names: Vec<&str> = Which::ALL.iter().map(|w| w.name()).collect();
        for name in ["puma560", "ur3", "ur5", "ur10"] {
            assert!(names.contains(&name), "{name} not in {names:?}");
        }
        for &which in Which::ALL {
            let robot = which.robot().unwrap();
            assert_eq!(robot.name, which.name());
            assert_eq!(Which::named(which.name()), Some(which));
            assert_eq!(Which::of(&robot), Some(which));
            let (file, text) = which.file();
            assert_eq!(file, format!("codegen/robots/{}.toml", which.name()));
            let on_disk = std::fs::read_to_string(
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file),
            )
            .unwrap();
            assert_eq!(text, on_disk);
        }
        assert_eq!(Which::named("panda"), None);
    }
}
