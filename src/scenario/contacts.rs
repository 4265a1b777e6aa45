//! The arm against the scene at a configuration: the collision monitor's overlaps ([`Contacts`]) and the
//! navigation functions' factor families ([`touched_factor`]), for the checks of q(0), p_d2 and the path.

use nalgebra::SVector;

use super::{ScenarioError, invalid};
use crate::robot::arm::SerialArm;

use crate::navigation::params::NavParams;
use crate::plant::monitor::{BadRegion, CollisionMonitor, Part, Target};
use crate::robot::Robot;
use crate::robot::model::NQ;
use crate::robot::registry::Which;
use crate::surface::Ellipsoid;

/// The robot's volume against the scene at configurations, by the collision monitor's exact clearances
/// (the check the run itself counts collisions with).
pub(super) struct Contacts<'a> {
    /// The arm whose configurations are checked.
    pub arm: &'a SerialArm<NQ>,
    monitor: CollisionMonitor<NQ>,
    /// The generated robot whose navigation functions judge the factors.
    robot: Which,
}

impl<'a> Contacts<'a> {
    /// The monitor of `robot`'s spheres and `arm`'s end effector against the scene, every clearance exact.
    pub(super) fn new(
        arm: &'a SerialArm<NQ>,
        robot: &Robot,
        obstacles: &[Ellipsoid],
        surface: &Ellipsoid,
        bad_regions: &[BadRegion],
    ) -> Result<Self, ScenarioError> {
        let monitor = CollisionMonitor::<NQ>::new(&robot.spheres, obstacles, surface, bad_regions)
            .and_then(|m| m.with_exact_below(f64::INFINITY))
            .map_err(|error| invalid("robot.file", error.to_string()))?;
        let robot = Which::of(robot).ok_or_else(|| {
            invalid(
                "robot.file",
                format!(
                    "robot `{}` has no generated navigation functions",
                    robot.name
                ),
            )
        })?;
        Ok(Contacts {
            arm,
            monitor,
            robot,
        })
    }

    /// The first overlapping (part, target) pair at `q` among the targets `counted`, as "what touches what,
    /// by how much".
    pub(super) fn first(
        &self,
        q: &SVector<f64, NQ>,
        counted: impl Fn(Target) -> bool,
    ) -> Option<String> {
        let links = self.arm.frames(q);
        let end_effector = self.arm.end_effector(q).translation.vector;
        let mut monitor = self.monitor.clone();
        monitor.record(0.0, &links, &end_effector);
        monitor.pairs().iter().find_map(|record| {
            let clearance = record.minimum?.clearance;
            (clearance < 0.0 && counted(record.pair.target)).then(|| {
                let part = match record.pair.part {
                    Part::Sphere { index, link } => {
                        format!("the robot's spheres[{index}] (link {link})")
                    }
                    Part::EndEffector => "the end effector".to_owned(),
                };
                format!(
                    "{part} overlaps {} by {:.1} mm",
                    target_name(record.pair.target),
                    -clearance * 1e3
                )
            })
        })
    }
}

/// The TOML name of what a robot part touches.
fn target_name(target: Target) -> String {
    match target {
        Target::Obstacle(k) => format!("obstacles[{k}]"),
        Target::Surface => "the surface".to_owned(),
        Target::BadRegion(k) => format!("bad_regions[{k}]"),
    }
}

/// The first factor family of β (and β₀) that is not positive at q, with its value: `None` where q is in
/// the free space of the navigation functions. `bad_regions`: whether the bad regions' family counts (the
/// tracking reference may cross a bad region).
pub(super) fn touched_factor(
    contacts: &Contacts<'_>,
    params: &NavParams,
    q: &SVector<f64, NQ>,
    bad_regions: bool,
) -> Option<(&'static str, f64)> {
    let f = contacts.robot.nav_factors(&(*q).into(), &params.0);
    [
        ("obstacles", f.beta_obstacles),
        ("surface", f.beta_surface),
        ("bad regions", f.beta_bad_regions),
        ("singularities", f.beta_singular),
        ("joint limits", f.beta_joint_limits),
        ("workspace sphere", f.beta_0),
    ]
    .into_iter()
    .filter(|(name, _)| bad_regions || *name != "bad regions")
    .find(|(_, value)| value.is_nan() || *value <= 0.0)
}

/// Joint angles for a message, rad.
pub(super) fn joints(q: &SVector<f64, NQ>) -> String {
    let angles: Vec<String> = q.iter().map(|x| format!("{x:.3}")).collect();
    format!("[{}]", angles.join(", "))
}

impl Contacts<'_> {
    /// The smallest exact clearance at `q` between the robot's spheres and the obstacles and the surface, m
    /// (negative in contact): the collision monitor's, as the run counts collisions (the bad regions are not
    /// obstacles).
    pub(super) fn clearance(&self, q: &SVector<f64, NQ>) -> f64 {
        let links = self.arm.frames(q);
        let end_effector = self.arm.end_effector(q).translation.vector;
        let mut monitor = self.monitor.clone();
        monitor.record(0.0, &links, &end_effector);
        monitor
            .pairs()
            .iter()
            .filter(|r| {
                matches!(r.pair.part, Part::Sphere { .. })
                    && !matches!(r.pair.target, Target::BadRegion(_))
            })
            .filter_map(|r| r.minimum.map(|m| m.clearance))
            .fold(f64::INFINITY, f64::min)
    }
}
