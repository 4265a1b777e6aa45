//! [`build`]: one straight pass over the file's sections, in order: check each and transform it to the base
//! frame ([`read`]), then solve the inverse kinematics of the start and p_d2 and check the arm there
//! ([`Read::branches`]).

use std::path::Path;

use nalgebra::IsometryMatrix3;

use super::branch::{self, Branches};
use super::contacts::Contacts;
use super::file::ScenarioFile;
use super::force::ForceAndBelt;
use super::geometry::Geometry;
use super::nav_scene::{self, NavigationValues};
use super::start::StartScene;
use super::targets::Targets;
use super::{
    Control, Convergence, Disturbances, Scenario, ScenarioError, Sensors, Tracking, disturbance,
    invalid, placement, rates, tracking,
};
use crate::navigation::NavScene;
use crate::navigation::params::NavParams;
use crate::robot::Robot;
use crate::robot::arm::SerialArm;
use crate::robot::model::NQ;

/// The checked scenario of `file`; a relative robot file is taken from `dir`.
pub(super) fn build(file: ScenarioFile, dir: Option<&Path>) -> Result<Scenario, ScenarioError> {
    let read = read(&file, dir)?;
    let branches = read.branches()?;
    Ok(read.into_scenario(file, branches))
}

/// Everything of the scenario but the arm's configurations: the file's sections, checked, in the base
/// frame.
pub(super) struct Read {
    pub(super) robot: Robot,
    robot_file: String,
    pub(super) arm: SerialArm<NQ>,
    sensors: Sensors<NQ>,
    disturbances: Disturbances,
    pub(super) base: IsometryMatrix3<f64>,
    pub(super) geometry: Geometry,
    pub(super) force: ForceAndBelt,
    navigation: NavigationValues,
    pub(super) targets: Targets,
    tracking: Option<Tracking>,
    scene: NavScene,
    params: NavParams,
    control: Control,
    convergence: Convergence,
}

/// The file's sections in order, each checked and transformed to the base frame.
pub(super) fn read(file: &ScenarioFile, dir: Option<&Path>) -> Result<Read, ScenarioError> {
    check_name(&file.name)?;
    let (robot, arm, robot_file) = placement::robot(&file.robot, dir)?;
    let sensors = disturbance::sensors(&file.sensors, arm.limits())?;
    let base = placement::base(&file.robot)?;
    let geometry = Geometry::read(file, &base)?;
    let force = ForceAndBelt::read(&file.force, &file.belt, &geometry.surface)?;
    let navigation = NavigationValues::read(&file.navigation)?;
    let targets = Targets::read(file, &base, &geometry, &force.belt)?;
    let tracking = match &file.tracking {
        None => None,
        Some(section) => Some(tracking::read(
            section,
            &base,
            &geometry,
            &force.belt,
            &targets.surface,
            force.force,
        )?),
    };
    let (scene, params) = nav_scene::scene(
        &navigation,
        &geometry,
        &force.belt,
        &targets,
        tracking.as_ref(),
    )?;
    let (control, convergence) = rates::read(
        &file.control,
        &file.phases,
        &file.convergence,
        tracking.as_ref(),
    )?;
    let disturbances =
        disturbance::disturbances(&file.disturbances, arm.limits(), &sensors, control.rate_hz)?;
    Ok(Read {
        robot,
        robot_file,
        arm,
        sensors,
        disturbances,
        base,
        geometry,
        force,
        navigation,
        targets,
        tracking,
        scene,
        params,
        control,
        convergence,
    })
}

impl Read {
    /// q(0), p_d2's branch and solutions, with the arm checked at them and along the path
    /// ([`branch::solve`]).
    fn branches(&self) -> Result<Branches, ScenarioError> {
        let g = &self.geometry;
        let contacts = Contacts::new(
            &self.arm,
            &self.robot,
            &g.obstacles,
            &g.surface,
            &g.bad_regions,
        )?;
        let start_scene = StartScene {
            contacts: &contacts,
            robot: &self.robot,
            surface: &g.surface,
            belt: &self.force.belt,
            obstacles: &g.obstacles,
            scene: &self.scene,
            params: &self.params,
        };
        branch::solve(
            &start_scene,
            &self.targets,
            self.tracking.as_ref(),
            &self.base,
        )
    }

    /// The scenario of `file` with the arm's `branches`, p_d2's branch made the joint term's target.
    fn into_scenario(self, file: ScenarioFile, branches: Branches) -> Scenario {
        let epsilon = self
            .tracking
            .as_ref()
            .map_or(self.navigation.epsilon, |tr| tr.tolerance);
        let mut scenario = Scenario {
            name: file.name,
            description: file.description,
            robot: self.robot,
            robot_file: self.robot_file,
            arm: self.arm,
            base: self.base,
            world: self.geometry.world(epsilon),
            surface: self.geometry.surface,
            belt: self.force.belt,
            scene: self.scene,
            params: self.params,
            obstacles: self.geometry.obstacles,
            bad_regions: self.geometry.bad_regions,
            force: self.force.force,
            force_feedback_gain: self.force.feedback_gain,
            start: branches.start,
            q0: branches.q0,
            q_surface_target: branches.q_surface_target,
            surface_target_solutions: branches.surface_target_solutions,
            approach_target: self.targets.approach,
            surface_target: self.targets.surface,
            tracking: self.tracking,
            control: self.control,
            convergence: self.convergence,
            sensors: self.sensors,
            disturbances: self.disturbances,
        };
        scenario.set_surface_branch(branches.q_surface_target);
        scenario
    }
}

/// The name is the report's folder (`out/<name>`): one plain path component, so that a typo cannot write
/// elsewhere.
fn check_name(name: &str) -> Result<(), ScenarioError> {
    let plain = name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    if name.is_empty() || !plain || name.starts_with('.') {
        return Err(invalid(
            "name",
            format!(
                "must be letters, digits, `_`, `-` and `.`, not starting with `.` (the report goes to \
                 out/<name>), got {name:?}"
            ),
        ));
    }
    Ok(())
}
