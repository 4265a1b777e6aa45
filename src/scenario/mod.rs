//! Scenarios: the robot, its base placement, the surface, obstacles, bad regions, force, targets, tracking
//! trajectory, gains and rates of one closed-loop run, read from a TOML file (`scenarios/*.toml`), checked,
//! and expressed once in the robot's base frame.
//!
//! The file is in the WORLD frame (the paper's, centred on its ellipsoid). [`Scenario::from_toml_str`]
//! parses it and transforms everything to the robot's base frame once: the [`NavScene`] and parameter vector
//! of the navigation functions, the plant's surface [`Ellipsoid`], the collision monitor's obstacles and
//! bad regions, the targets and the tracking [`Trajectory`]. It solves the inverse kinematics of the start
//! pose p(0) (choosing the branch together with the one at p_d2, [`crate::robot::ik::choose_start`]).
//! [`Scenario::world`] keeps the world-frame geometry the figures draw.
//!
//! Nothing runs on a scenario that fails a check; each failure is one line that names the TOML path of the
//! field first (`navigation.kappa.surface: ...`), then the rule and the value found
//! (`tests/scenarios/invalid/` has a file for each):
//! - keys and types: unknown, missing or duplicate keys, wrong types, arrays of the wrong length (with the
//!   line and column, [`crate::validate::TomlError`]);
//! - values: every number finite (TOML writes `nan` and `inf`), sizes, stiffness, rates, gains, durations
//!   and limits > 0, forces and margins ≥ 0, force-profile times increasing; the name a plain folder name;
//! - the belt (§IV-A): 0 ≤ ε⊥ < δ for F^d and every profile value, 0 < 2δ < ρ_m (the message gives ρ_m),
//!   0 < ε_E ≤ 1 − ε⊥/δ; κ ≥ 2 ([`crate::navigation::KAPPA_MIN`]);
//! - geometry: bad regions on the surface; p(0) in W_ext and in the workspace sphere, p_d1 inside the
//!   surface, p_d2 on g′ (within `convergence.position_m`); no target inside an obstacle, p_d2 in no bad
//!   region; `tracking.to`/`via` on the surface, the reference never inside an obstacle and not ending in
//!   a bad region (it may cross one, as the paper's does);
//! - the tracking path held to margins along its whole length (src/scenario/path_margins.rs): σ_min(J) at
//!   least p_d2's, no singularity crossed, every joint 0.1 rad from its limits;
//! - the arm: p(0), p_d2 and every sampled reference point reachable within the joint limits; the robot's
//!   spheres clear of the obstacles and the surface (exact clearances, as the collision monitor counts
//!   them) at q(0), at p_d2 and along the path, and q(0) in the free space of mode Φ;
//! - the generated code: no more obstacles or bad regions than its capacities (the message says how to
//!   regenerate); the robot file readable, valid and the one the code was generated from;
//! - the run: at most [`MAX_PHYSICS_STEPS`] physics steps, a guard against a mistyped rate.
//!
//! The paper's scenario (§VI) is `scenarios/paper.toml`, embedded in the binary ([`PAPER_TOML`],
//! [`Scenario::paper`]): every value the paper gives, and every value it leaves out marked as ours, with the
//! reason, in its comments.
//!
//! The submodules are the steps of the pass `build.rs` makes over the file, in its order: `file.rs` (the
//! TOML as serde reads it), `placement.rs` (the robot and its base), `geometry.rs` (surface, obstacles, bad
//! regions), `force.rs` (force and belt), `nav_scene.rs` (`[navigation]`, the navigation scene and its
//! parameter vector), `targets.rs`, `tracking.rs`, `rates.rs` (control, phases, convergence), then
//! `branch.rs` (inverse kinematics and branch selection) with `start.rs` (the checks of a start, shared
//! with [`Scenario::with_start`]), `contacts.rs` (the arm against the scene) and `component.rs`;
//! `orientation.rs` and `disturbance.rs` read their own tables.

mod branch;
mod build;
mod component;
mod contacts;
mod controller;
mod disturbance;
mod file;
mod force;
mod geometry;
#[cfg(test)]
mod keys;
mod nav_scene;
#[cfg(test)]
mod navigator_reference;
mod orientation;
mod path_margins;
mod placement;
mod rates;
mod reach;
mod real_loop;
mod start;
mod targets;
mod tracking;
mod transit;
pub use transit::{TRANSIT_LIMIT_MARGIN, TRANSIT_MARGIN, TRANSIT_SAMPLES};

pub use crate::control::{
    DIFFERENCE_STEP, ForceProfile, ParameterCurve, ReferenceSample, Trajectory, surface_parameters,
};
pub use disturbance::{
    ContactError, Disturbances, Fault, FaultKind, ModelError, Noise, Sensors, Signal,
};
pub use geometry::{DrawnEllipsoid, WorldGeometry};
pub use orientation::{Orientation, OrientationFile, angle_between, rpy_of};
pub use placement::EMBEDDED_ROBOT;
pub use reach::{PointStatus, Reach, ReachPoint, reach};
pub use real_loop::{LostMeasurements, MAX_DELAY_PERIODS, RealLoop};

use std::path::{Path, PathBuf};

use nalgebra::{IsometryMatrix3, Matrix3, Vector3};

use crate::navigation::params::NavParams;
use crate::navigation::{NavScene, PerMode};
use crate::plant::monitor::BadRegion;
use crate::robot::arm::SerialArm;
use crate::robot::generated::layout;
use crate::robot::ik::{self, Pose, Solution};
use crate::robot::model::NQ;
use crate::robot::{Robot, RobotError};
use crate::surface::{BeltZone, Ellipsoid};
use crate::validate::{self, FieldError, TomlError};
use contacts::Contacts;
use start::StartScene;

/// The paper's scenario (§VI), `scenarios/paper.toml`, embedded so that the binary runs it with no file.
pub const PAPER_TOML: &str = include_str!("../../scenarios/paper.toml");

/// Most physics steps a run may take (its longest horizon × control rate × substeps): a guard against a
/// mistyped rate or phase limit, which would otherwise run for hours. The paper's run takes 7·10⁴.
pub const MAX_PHYSICS_STEPS: f64 = 1e8;

/// A phase may run past its limit (`phases.*_max_s`) while it makes progress, up to this many times the
/// limit: a start is not cut off while it still moves towards its target, and a run still ends.
pub const PROGRESS_CAP: f64 = 4.0;

/// The longest a run lasts, s: each phase up to [`PROGRESS_CAP`] times its limit, the tracking reference
/// (all of it at its slowest pace, `tracking.slow_near_bad_regions`) and its settle time, and
/// `fault_time` s in the safe torque (which no phase counts, `crate::control`, "Faults").
pub(crate) fn run_horizon(control: &Control, tracking: Option<&Tracking>, fault_time: f64) -> f64 {
    let reference =
        |t: &Tracking| t.trajectory.duration() / t.trajectory.slowdown().map_or(1.0, |s| s.speed);
    PROGRESS_CAP * (control.approach_max + control.surface_max)
        + tracking.map_or(0.0, |t| reference(t) + t.settle)
        + fault_time
}

/// A scenario that could not be read, parsed or accepted; its message is one line naming the field.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        error: std::io::Error,
    },
    /// The text is not TOML or does not have the scenario's keys and types (an unknown, missing or duplicate
    /// key, a wrong type, an array of the wrong length), with the key's TOML path and position.
    #[error(transparent)]
    Parse(#[from] TomlError),
    /// A value is out of its range, or the scene it makes is not usable.
    #[error("{field}: {message}")]
    Invalid {
        /// The TOML field (`navigation.kappa.approach`).
        field: String,
        /// What is wrong, with the value found.
        message: String,
    },
    /// The robot file could not be used.
    #[error("robot.file: {0}")]
    Robot(#[from] RobotError),
    /// The start cannot finish its task: p_d2 has no usable inverse-kinematics solution in the singularity
    /// cell of q(0) (no run leaves its cell, so the run is refused before it moves).
    #[error(
        "targets.start: q(0) is in singularity cell {cell}, where p_d2 has no usable solution: {reason}"
    )]
    Unreachable {
        /// The cell of q(0), as the sweep writes it (`+-+`: shoulder, elbow, wrist signs).
        cell: String,
        /// Why no solution in that cell is usable (none exists, joint limits, collision, clearance).
        reason: String,
    },
    /// An error in a scenario file, with the file's path.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// The error.
        error: Box<ScenarioError>,
    },
}

fn invalid(field: &str, message: impl Into<String>) -> ScenarioError {
    ScenarioError::Invalid {
        field: field.to_owned(),
        message: message.into(),
    }
}

impl From<FieldError> for ScenarioError {
    fn from(error: FieldError) -> Self {
        ScenarioError::Invalid {
            field: error.field,
            message: error.message,
        }
    }
}

// ---------------------------------------------------------------------------------------------------------
// The checked scenario.

/// The tracking task, in the base frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking {
    /// The reference p_d(t) and F^d(t).
    pub trajectory: Trajectory,
    /// R_tr, the orientation held while tracking (base frame).
    pub rotation: Matrix3<f64>,
    /// The tracking tolerance ε of §V-B, m.
    pub tolerance: f64,
    /// The reference counts as near a bad region within this distance of its ball, m (acceptance).
    pub exclusion_margin: f64,
    /// Time after the reference leaves a bad region's margin before the error is judged again, s.
    pub rejoin: f64,
    /// Time the run continues after the reference has stopped, s.
    pub settle: f64,
}

/// The controller's rates, the c of the laws and the phases' limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Control {
    /// c of laws (8) and (10), per mode, 1/s.
    pub c: PerMode<f64>,
    /// Control rate, Hz.
    pub rate_hz: f64,
    /// RK4 steps per control period.
    pub substeps: usize,
    /// Longest mode Φ may last before the run is stopped, s.
    pub approach_max: f64,
    /// Longest mode B may last (to convergence and, with tracking, the start of it), s.
    pub surface_max: f64,
    /// v of the speed-bounded field f = −K·k·g of modes Φ and B (core/src/control/shaping.rs), rad/s; ∞
    /// (no `control.speed_limit`) is the paper's f = −K·g. Tracking is never bounded.
    pub speed_limit: PerMode<f64>,
    /// Whether modes Φ and B steer on the barrier P = −ln(1 − φ) instead of φ (core/src/control/shaping.rs;
    /// `control.barrier`, default false: the paper's φ).
    pub barrier: bool,
    /// λ of V = λP + ½‖q̇ − f‖² in modes Φ and B, and of the −λg term of law (8) that goes with it
    /// (`control.potential_weight`, > 0, default 1: the paper's V).
    pub potential_weight: f64,
    /// The loop's delay the controller is told and predicts over (`control.delay_s`, whole periods,
    /// default 0), and the torque-rate limit it commands within (`control.torque_rate_limit_nm_s`, N·m/s
    /// per joint, default [`DEFAULT_TORQUE_RATE_LIMIT`]).
    pub real_loop: crate::control::LoopConfig,
}

/// The torque-rate limit of a scenario that gives none: none (∞), the paper's controller. A real arm's
/// scenario gives libfranka's 1000 N·m/s ([`FRANKA_TORQUE_RATE_LIMIT`]). With 1000 as the default, the
/// torque-limit fault of `tests/faults.rs` recovers with a tracking force RMS of 0.42 N instead of ≤ 0.25 N.
pub const DEFAULT_TORQUE_RATE_LIMIT: f64 = f64::INFINITY;

/// Libfranka's torque-rate limit (`rate_limiting.h`, kMaxTorqueRate), N·m/s per joint: the interface
/// stops a controller whose torque changes faster.
pub const FRANKA_TORQUE_RATE_LIMIT: f64 = 1000.0;

pub use crate::control::Convergence;

/// A checked scenario, everything but [`Scenario::world`] in the robot's base frame.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Short name.
    pub name: String,
    /// One line for people.
    pub description: String,
    /// The robot file.
    pub robot: Robot,
    /// Where it was read from: `robot.file` resolved against the scenario's folder, or
    /// [`EMBEDDED_ROBOT`].
    pub robot_file: String,
    /// The hand-written arm of the robot file (inverse kinematics).
    pub arm: SerialArm<NQ>,
    /// The robot's base in the world frame (world ← base).
    pub base: IsometryMatrix3<f64>,
    /// The world-frame geometry, for figures.
    pub world: WorldGeometry,
    /// The surface of interest with its stiffness K_e (plant and geometry).
    pub surface: Ellipsoid,
    /// The belt at the force of mode B.
    pub belt: BeltZone,
    /// The navigation functions' scene.
    pub scene: NavScene,
    /// The generated functions' parameter vector of the scene.
    pub params: NavParams,
    /// Workspace obstacles (the monitor's; their stiffness is unused).
    pub obstacles: Vec<Ellipsoid>,
    /// Bad regions (the monitor's).
    pub bad_regions: Vec<BadRegion>,
    /// F^d over time.
    pub force: ForceProfile,
    /// k_F of the force loop in modes B and tracking, 1/s (`force.feedback_gain = { surface, tracking }`;
    /// absent: zeros, off, the paper's ε⊥ = F^d/K_e). Mode Φ never adapts ε⊥.
    pub force_feedback_gain: PerMode<f64>,
    /// The start pose p(0).
    pub start: Pose,
    /// q(0), the chosen branch of p(0).
    pub q0: Solution,
    /// The branch at p_d2 that q(0) was chosen with: q* of the navigation functions' joint term, always in
    /// q(0)'s singularity cell ([`Scenario::branch_in_cell`]).
    pub q_surface_target: Solution,
    /// Every inverse-kinematics solution of p_d2 within the joint limits (the candidates for
    /// `q_surface_target` when the start changes).
    pub surface_target_solutions: Vec<Solution>,
    /// p_d1 and R_d1.
    pub approach_target: Pose,
    /// p_d2 and R_d2.
    pub surface_target: Pose,
    /// The tracking task, if any.
    pub tracking: Option<Tracking>,
    /// Rates, c and phase limits.
    pub control: Control,
    /// Convergence of mode B.
    pub convergence: Convergence,
    /// What the controller takes for a valid measurement (`[sensors]`).
    pub sensors: Sensors<NQ>,
    /// Noise, model error and faults of the run (`[disturbances]`; none by default).
    pub disturbances: Disturbances,
}

impl Scenario {
    /// The longest a run of this scenario lasts, s ([`run_horizon`], with its faults' durations): what
    /// `simulation::run` runs to at most.
    pub fn horizon(&self) -> f64 {
        let fault_time = self.disturbances.faults.iter().map(|f| f.duration).sum();
        run_horizon(&self.control, self.tracking.as_ref(), fault_time)
    }

    /// The paper's scenario (§VI), embedded.
    pub fn paper() -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_str(PAPER_TOML, None)
    }

    /// Reads, parses and checks a scenario file; a relative robot file is taken from the file's folder.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, ScenarioError> {
        let path = path.as_ref();
        let in_file = |error| ScenarioError::InFile {
            path: path.to_owned(),
            error: Box::new(error),
        };
        let text = std::fs::read_to_string(path).map_err(|error| ScenarioError::Io {
            path: path.to_owned(),
            error,
        })?;
        Scenario::from_toml_str(&text, path.parent()).map_err(in_file)
    }

    /// Parses and checks a scenario's text; a relative robot file is taken from `dir` (the current folder
    /// when `None`).
    pub fn from_toml_str(text: &str, dir: Option<&Path>) -> Result<Scenario, ScenarioError> {
        let file: file::ScenarioFile = validate::from_toml(text)?;
        build::build(file, dir)
    }

    /// World → base for a point.
    pub fn point_to_base(&self, p: &Vector3<f64>) -> Vector3<f64> {
        placement::point_to_base(&self.base, p)
    }

    /// Base → world for a point.
    pub fn point_to_world(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.base.rotation * p + self.base.translation.vector
    }

    /// The arm's chain at `q` in the world frame: the base, every joint frame's origin and the end effector
    /// (what the scene figure draws of the arm).
    pub fn chain_in_world(&self, q: &nalgebra::SVector<f64, NQ>) -> Vec<Vector3<f64>> {
        std::iter::once(Vector3::zeros())
            .chain(self.arm.frames(q).iter().map(|f| f.translation.vector))
            .chain(std::iter::once(self.arm.end_effector(q).translation.vector))
            .map(|p| self.point_to_world(&p))
            .collect()
    }

    /// Base → world for a rotation.
    pub fn rotation_to_world(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        self.base.rotation.matrix() * r
    }
}

// ---------------------------------------------------------------------------------------------------------
// Other starts and targets of the same scene (`surfnav sweep`, `surfnav run --start-from-sweep`): a new
// start is checked by the function that checks the file's (src/scenario/start.rs), a new p_d2 as the file's.

impl Scenario {
    /// The branch of p_d2 a run from `q0` can converge to (src/scenario/branch.rs, against this scenario's
    /// obstacles and surface).
    pub fn branch_in_cell(
        &self,
        q0: &nalgebra::SVector<f64, NQ>,
    ) -> Result<Solution, ScenarioError> {
        branch::branch_in_cell(
            &self.arm,
            &self.contacts()?,
            &self.params,
            &self.surface_target_solutions,
            q0,
        )
    }

    /// The collision checks of this scenario's arm against its obstacles, surface and bad regions.
    fn contacts(&self) -> Result<Contacts<'_>, ScenarioError> {
        Contacts::new(
            &self.arm,
            &self.robot,
            &self.obstacles,
            &self.surface,
            &self.bad_regions,
        )
    }

    /// The scene a start is checked against ([`start::check_start`]), with `contacts` of [`Self::contacts`].
    fn start_scene<'a>(&'a self, contacts: &'a Contacts<'a>) -> StartScene<'a> {
        StartScene {
            contacts,
            robot: &self.robot,
            surface: &self.surface,
            belt: &self.belt,
            obstacles: &self.obstacles,
            scene: &self.scene,
            params: &self.params,
        }
    }

    /// Makes `branch` the target's branch q*, the joint term's target in the parameter vector.
    ///
    /// With a joint term in γ_Φ, mode Φ's Cartesian target is the program's instead of the file's p_d1
    /// (docs/navigation.md, "The joint term"): p_d2 moved δ along the inward normal, onto β, with R_d2.
    /// The file's p_d1 (the ellipsoid's centre in the paper) pulls across the whole surface against the
    /// joint term, and their compromise can lie outside the belt (on `scenarios/other_target.toml` the
    /// approach stopped 2.6 cm short of it); p_d2 itself leaves no margin (a 10 % mass error stopped the
    /// arm 1.9 cm below it, above the switching level). Between q* on g′ and a point δ beyond it, the
    /// minimum of γ_Φ is inside the belt.
    fn set_surface_branch(&mut self, branch: Solution) {
        self.q_surface_target = branch;
        self.scene.joint.target = branch.q.into();
        self.params.0[layout::JOINT_TARGET].copy_from_slice(branch.q.as_slice());
        if self.scene.joint.approach.iter().any(|&w| w > 0.0) {
            let p = self.surface_target.position;
            let inward = -self.surface.normal_at(&p).unwrap_or_else(Vector3::zeros);
            self.approach_target = Pose {
                position: p + inward * self.belt.delta(),
                rotation: self.surface_target.rotation,
            };
            self.scene.target_approach_position = self.approach_target.position;
            self.scene.target_approach_rotation = self.surface_target.rotation;
            self.params.0[layout::TARGET_APPROACH_POSITION]
                .copy_from_slice(self.approach_target.position.as_slice());
            self.params.0[layout::TARGET_APPROACH_ROTATION]
                .copy_from_slice(self.surface_target.rotation.as_slice());
        }
    }

    /// The scenario started from the joint angles `q0` (rad) instead of the file's p(0) (which becomes the
    /// pose at `q0`).
    ///
    /// `q0` must be finite and within the joint limits, then is checked as the file's start is, by the same
    /// function (src/scenario/start.rs), each failure naming `targets.start`, `targets.start.position` or
    /// `workspace.radius`: p(0) in no obstacle, in W_ext (outside the surface, beyond the belt's handover)
    /// and inside the workspace sphere of β₀; every link sphere clear of the obstacles and the surface, by
    /// the collision monitor's exact clearances, so that a run from here starts with no collision counted;
    /// and the arm in the free space of mode Φ (every factor family, and every proximity factor, positive).
    /// Then p_d2's branch in q(0)'s cell ([`Scenario::branch_in_cell`]), or [`ScenarioError::Unreachable`].
    pub fn with_start(&self, q0: nalgebra::SVector<f64, NQ>) -> Result<Scenario, ScenarioError> {
        let mut scenario = self.with_start_before_target(q0)?;
        let branch = scenario.branch_in_cell(&scenario.q0.q)?;
        scenario.set_surface_branch(branch);
        Ok(scenario)
    }

    /// [`Scenario::with_start`] without its last check, p_d2's branch in q(0)'s cell: for a caller that
    /// gives the scenario its own p_d2 next ([`Scenario::with_surface_target`], which picks the branch
    /// then). Until then the scenario's branch is the file's, which may not be in q(0)'s cell.
    pub fn with_start_before_target(
        &self,
        q0: nalgebra::SVector<f64, NQ>,
    ) -> Result<Scenario, ScenarioError> {
        start::check_joint_limits(&self.arm, &q0)?;
        let start = start::pose_at(&self.arm, &q0);
        let contacts = self.contacts()?;
        start::check_start(&self.start_scene(&contacts), &start, &q0)?;
        Ok(Scenario {
            start,
            q0: ik::assess(&self.arm, q0),
            ..self.clone()
        })
    }

    /// The scenario with another surface target p_d2 (`target`, base frame) instead of the file's.
    ///
    /// Checked as the file's p_d2 is, each failure naming `targets.surface`: in the belt (0 < h < 2δ),
    /// outside every bad region, and reachable from q(0): the branch at it is
    /// [`Scenario::branch_in_cell`]'s, in q(0)'s singularity cell. The tracking path, if any, is rebuilt to start at the new p_d2 (its
    /// `via` and `to` kept) and checked for reachability; if the file held p_d2's orientation while
    /// tracking (no `tracking.rpy`/`zyz`), the new p_d2's orientation is held.
    pub fn with_surface_target(&self, target: Pose) -> Result<Scenario, ScenarioError> {
        const FIELD: &str = "targets.surface";
        if !(target.position.iter().all(|x| x.is_finite())
            && target.rotation.iter().all(|x| x.is_finite()))
        {
            return Err(invalid(FIELD, "p_d2 and R_d2 must be finite"));
        }
        let h = self.belt.h_exact(&self.surface, &target.position);
        if !(h > 0.0 && h < 2.0 * self.belt.delta()) {
            return Err(invalid(
                FIELD,
                format!(
                    "p_d2 must be in the belt, 0 < h < 2*delta = {} m, got h = {h:.4} m",
                    2.0 * self.belt.delta()
                ),
            ));
        }
        if let Some((k, b)) = self
            .bad_regions
            .iter()
            .enumerate()
            .find(|(_, b)| (target.position - b.centre).norm() <= b.radius)
        {
            return Err(invalid(
                FIELD,
                format!(
                    "p_d2 is inside bad region {k} ({:.4} m from its centre, radius {} m)",
                    (target.position - b.centre).norm(),
                    b.radius
                ),
            ));
        }
        let solutions = ik::solutions(&self.arm, &target);
        if solutions.is_empty() {
            return Err(invalid(
                FIELD,
                "p_d2 has no inverse-kinematics solution within the joint limits",
            ));
        }
        let mut scenario = self.clone();
        scenario.surface_target_solutions = solutions;
        // One set of collision checks for the branch and the path (the geometry is this scenario's).
        let contacts = self.contacts()?;
        let branch = branch::branch_in_cell(
            &self.arm,
            &contacts,
            &self.params,
            &scenario.surface_target_solutions,
            &self.q0.q,
        )?;
        if let Some(tr) = &mut scenario.tracking {
            tracking::retarget(tr, &self.surface, &self.surface_target, &target);
            scenario.scene.tracking_rotation = tr.rotation;
            let samples = tracking::check_path(&self.arm, tr, &branch, &self.base)?;
            tracking::check_path_clear(&contacts, &self.params, &samples)?;
        }
        scenario.scene.target_surface_position = target.position;
        scenario.scene.target_surface_rotation = target.rotation;
        scenario.params = NavParams::from_scene(&scenario.scene)
            .map_err(|error| invalid(FIELD, error.to_string()))?;
        scenario.surface_target = target;
        scenario.set_surface_branch(branch);
        Ok(scenario)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_of(text: &str) -> String {
        let message = Scenario::from_toml_str(text, None)
            .expect_err("the scenario should be refused")
            .to_string();
        assert!(!message.contains('\n'), "not one line: {message:?}");
        message
    }

    fn paper_with(from: &str, to: &str) -> String {
        assert!(
            PAPER_TOML.contains(from),
            "fixture: {from:?} not in paper.toml"
        );
        PAPER_TOML.replacen(from, to, 1)
    }

    #[test]
    fn paper_scenario_loads() {
        let s = Scenario::paper().unwrap();
        assert_eq!(s.obstacles.len(), 2);
        assert_eq!(s.bad_regions.len(), 3);
        assert!((s.belt.eps_perp() - 5e-3).abs() < 1e-15);
        // q(0) reaches p(0).
        let p = s.arm.end_effector(&s.q0.q);
        assert!((p.translation.vector - s.start.position).norm() < 1e-9);
        // World ↔ base round trip.
        let w = Vector3::new(0.1, -0.2, 0.3);
        assert!((s.point_to_world(&s.point_to_base(&w)) - w).norm() < 1e-15);
    }

    #[test]
    fn bad_values_name_their_field() {
        assert!(
            error_of(&paper_with("stiffness = 1000.0", "stiffness = -1.0"))
                .contains("surface.stiffness")
        );
        assert!(error_of(&paper_with("[belt]", "[belt]\nbogus = 1")).contains("bogus"));
        assert!(error_of(&paper_with("delta = 0.02", "delta = 0.05")).contains("belt.delta"));
        assert!(error_of(&paper_with("desired = 5.0", "desired = 30.0")).contains("force"));
        assert!(
            error_of(&paper_with("rate_hz = 1000.0", "rate_hz = 0.0")).contains("control.rate_hz")
        );
        assert!(
            error_of(&paper_with("duration_s = ", "duration_s = -"))
                .contains("tracking.duration_s")
        );
        for (key, field) in [
            ("delay_s = 0.0005", "control.delay_s"),
            (
                "torque_rate_limit_nm_s = 0.0",
                "control.torque_rate_limit_nm_s",
            ),
            ("observer_gain = -1.0", "control.observer_gain"),
            ("estimate_gain = 1.5", "control.estimate_gain"),
        ] {
            let message = error_of(&paper_with("[control]", &format!("[control]\n{key}")));
            assert!(
                message.contains(field) && !message.contains('\n'),
                "{message}"
            );
        }
        let told =
            Scenario::from_toml_str(&paper_with("[control]", "[control]\ndelay_s = 0.002"), None)
                .unwrap();
        assert_eq!(told.control.real_loop.delay_periods, 2);
        assert_eq!(
            told.control.real_loop.torque_rate_limit,
            DEFAULT_TORQUE_RATE_LIMIT
        );
    }
}
