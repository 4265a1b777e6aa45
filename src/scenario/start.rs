//! The checks of a start: the file's p(0) and q(0) (`build`) and any other q(0) of the same scene
//! ([`super::Scenario::with_start`], the sweep's draws), made by one function so that every start is held
//! to the same rules, with the same messages.

use nalgebra::SVector;

use super::contacts::{Contacts, joints, touched_factor};
use super::geometry::obstacle_containing;
use super::targets::check_in_workspace;
use super::{ScenarioError, invalid};
use crate::navigation::params::NavParams;
use crate::navigation::{NavScene, Navigator, ProximityArgument};
use crate::plant::monitor::Target;
use crate::robot::Robot;
use crate::robot::arm::SerialArm;
use crate::robot::ik::Pose;
use crate::robot::model::NQ;
use crate::surface::{BeltZone, Ellipsoid};

/// The scene a start is checked against, in the base frame.
pub(super) struct StartScene<'a> {
    /// The arm against the obstacles, the surface and the bad regions.
    pub contacts: &'a Contacts<'a>,
    /// The robot file (its spheres, for the navigation functions' factors).
    pub robot: &'a Robot,
    /// The surface of interest.
    pub surface: &'a Ellipsoid,
    /// The belt at the force of mode B.
    pub belt: &'a BeltZone,
    /// The workspace obstacles.
    pub obstacles: &'a [Ellipsoid],
    /// The navigation functions' scene (its workspace sphere).
    pub scene: &'a NavScene,
    /// Its parameter vector.
    pub params: &'a NavParams,
}

/// A start p(0) = `start` at q(0) = `q0`, within the joint limits (an inverse-kinematics solution, or
/// [`check_joint_limits`]), must be a start of mode Φ: p(0) in no obstacle, in W_ext (outside the surface,
/// beyond the belt's handover) and inside the workspace sphere of β₀; the robot's spheres clear of the
/// obstacles and the surface, by the collision monitor's exact clearances, so that a run from here starts
/// with no collision counted; q(0) in the free space of mode Φ, every factor family and every proximity
/// factor on its own positive. Each failure names `targets.start` (the arm), `targets.start.position` (the
/// point) or `workspace.radius` (the sphere).
pub(super) fn check_start(
    s: &StartScene<'_>,
    start: &Pose,
    q0: &SVector<f64, NQ>,
) -> Result<(), ScenarioError> {
    const FIELD: &str = "targets.start.position";
    let p = &start.position;
    if let Some(k) = obstacle_containing(s.obstacles, p) {
        return Err(invalid(FIELD, format!("p(0) is inside obstacles[{k}]")));
    }
    let h = s.belt.h_exact(s.surface, p);
    if !s.belt.in_w_ext(h) {
        return Err(invalid(
            FIELD,
            format!(
                "p(0) must be in W_ext, farther than (2 - eps_e)*delta = {:.4} m from beta, got h = {h:.4} m",
                (2.0 - s.belt.eps_e()) * s.belt.delta()
            ),
        ));
    }
    check_in_workspace(
        "p(0)",
        p,
        &s.scene.workspace_center,
        s.scene.workspace_radius,
    )?;
    if let Some(what) = s.contacts.first(q0, |_| true) {
        return Err(invalid(
            "targets.start",
            format!("the arm at q(0) = {} is in collision: {what}", joints(q0)),
        ));
    }
    check_free_space(s.contacts, s.params, q0)?;
    check_each_factor(s.robot, s.scene, q0)
}

/// The end effector's pose at joint angles `q`: the p(0) and R(0) of a start given as joint angles.
pub(super) fn pose_at(arm: &SerialArm<NQ>, q: &SVector<f64, NQ>) -> Pose {
    let pose = arm.end_effector(q);
    Pose {
        position: pose.translation.vector,
        rotation: *pose.rotation.matrix(),
    }
}

/// Joint angles given for q(0) (not solved for) must be finite and within the arm's joint limits.
pub(super) fn check_joint_limits(
    arm: &SerialArm<NQ>,
    q0: &SVector<f64, NQ>,
) -> Result<(), ScenarioError> {
    let limits = arm.limits();
    match (0..NQ)
        .find(|&i| !(q0[i].is_finite() && q0[i] >= limits.q_min[i] && q0[i] <= limits.q_max[i]))
    {
        Some(i) => Err(invalid(
            "targets.start",
            format!(
                "q{} = {} is not within its joint limits [{}, {}]",
                i + 1,
                q0[i],
                limits.q_min[i],
                limits.q_max[i]
            ),
        )),
        None => Ok(()),
    }
}

/// q(0) must be in the free space of mode Φ: every factor family positive and β₀ > 0.
fn check_free_space(
    contacts: &Contacts<'_>,
    params: &NavParams,
    q0: &SVector<f64, NQ>,
) -> Result<(), ScenarioError> {
    match touched_factor(contacts, params, q0, true) {
        Some((name, value)) => Err(invalid(
            "targets.start",
            format!(
                "the arm at q(0) = {:?} touches the {name} (beta = {value:.3e})",
                q0.as_slice()
            ),
        )),
        None => Ok(()),
    }
}

/// Every proximity factor of β at a start on its own, not only each family's product: two factors of a
/// family below zero make a positive product (two link spheres inside the surface read as free space),
/// and the flow from there does not keep the arm out. The factors' arguments u of docs/navigation.md
/// ("Proximity factors", [`Navigator::proximity_arguments`]), each of which must be positive: every link
/// sphere against every obstacle and the surface, the end effector against every obstacle and bad
/// region. (Joint limits are a product of one factor per joint, within the limits by then; the
/// singularity factors are squares.)
fn check_each_factor(
    robot: &Robot,
    scene: &NavScene,
    q0: &SVector<f64, NQ>,
) -> Result<(), ScenarioError> {
    // The robot and the scene passed their checks when the scenario was read.
    let navigator =
        Navigator::new(robot, scene).map_err(|error| invalid("robot.file", error.to_string()))?;
    for ProximityArgument { pair, u } in navigator.proximity_arguments(q0) {
        if u.is_nan() || u <= 0.0 {
            let message = match pair.target {
                Target::BadRegion(k) => {
                    format!("the end effector at q(0) is inside bad region {k} (u = {u:.3e})")
                }
                _ => format!(
                    "the arm at q(0) = {:?} is outside the free space: {}'s factor against {} \
                     has u = {u:.3e} <= 0",
                    q0.as_slice(),
                    pair.part,
                    pair.target
                ),
            };
            return Err(invalid("targets.start", message));
        }
    }
    Ok(())
}
