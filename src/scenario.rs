//! Scenarios: the robot, its base placement, the surface, obstacles, bad regions, force, targets, tracking
//! trajectory, gains and rates of one closed-loop run, read from a TOML file (`scenarios/*.toml`), checked,
//! and expressed once in the robot's base frame.
//!
//! The file is in the WORLD frame (the paper's, centred on its ellipsoid). [`Scenario::from_toml_str`]
//! parses it and transforms everything to the robot's base frame once: the [`NavScene`] and parameter vector
//! of the navigation functions, the plant's surface [`Ellipsoid`], the collision monitor's obstacles and
//! bad regions, the targets and the tracking [`Trajectory`]. It solves the inverse kinematics of the start
//! pose p(0) (choosing the branch together with the one at p_d2, [`crate::ik::choose_start`]).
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

mod component;
mod disturbance;
mod orientation;

pub use crate::control::{
    DIFFERENCE_STEP, ForceProfile, ParameterCurve, ReferenceSample, Trajectory, surface_parameters,
};
pub use disturbance::{
    ContactError, Disturbances, Fault, FaultKind, ModelError, Noise, Sensors, Signal,
};
pub use orientation::{Orientation, OrientationFile, angle_between, rpy_of};

use std::path::{Path, PathBuf};

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};
use serde::Deserialize;

use crate::arm::SerialArm;
use crate::ik::{self, BranchCriteria, Pose, Solution};
use crate::log::{DrawnEllipsoid, WorldGeometry};
use crate::model::{NQ, has_generated_code};
use crate::monitor::{BadRegion, CollisionMonitor, Part, Target};
use crate::navigation::params::NavParams;
use crate::navigation::{
    Ball, EllipsoidShape, FactorScales, JointTerm, KAPPA_MIN, KAPPA_MIN_REASON, NavScene,
    Navigator, PerMode, ProximityArgument,
};
use crate::robot::{Robot, RobotError};
use crate::surface::{BeltZone, Ellipsoid, SurfaceError};
use crate::sweep::SingularityCell;
use crate::validate::{
    self, FieldError, TomlError, at_least, finite_all, non_negative, positive, positive_all,
};
use surfnav_generated::puma560_params as layout;

/// The paper's scenario (§VI), `scenarios/paper.toml`, embedded so that the binary runs it with no file.
pub const PAPER_TOML: &str = include_str!("../scenarios/paper.toml");

/// Samples of the tracking path checked for reachability.
const PATH_CHECKS: usize = 60;

/// Most physics steps a run may take (its longest horizon × control rate × substeps): a guard against a
/// mistyped rate or phase limit, which would otherwise run for hours. The paper's run takes 7·10⁴.
pub const MAX_PHYSICS_STEPS: f64 = 1e8;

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
// The file, as serde reads it.

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    description: String,
    robot: RobotSection,
    surface: SurfaceSection,
    #[serde(default)]
    obstacles: Vec<ObstacleSection>,
    #[serde(default)]
    bad_regions: Vec<BadRegionSection>,
    force: ForceSection,
    belt: BeltSection,
    workspace: WorkspaceSection,
    navigation: NavigationSection,
    control: ControlSection,
    targets: TargetsSection,
    tracking: Option<TrackingSection>,
    phases: PhasesSection,
    convergence: ConvergenceSection,
    #[serde(default)]
    sensors: disturbance::SensorsFile,
    #[serde(default)]
    disturbances: disturbance::DisturbancesFile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotSection {
    /// Robot file, relative to the scenario file; the embedded PUMA-560 when absent.
    file: Option<PathBuf>,
    base_position: [f64; 3],
    base_rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SurfaceSection {
    center: [f64; 3],
    semi_axes: [f64; 3],
    rpy: [f64; 3],
    stiffness: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleSection {
    center: [f64; 3],
    semi_axes: [f64; 3],
    rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BadRegionSection {
    center: [f64; 3],
    radius: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ForceSection {
    desired: f64,
    #[serde(default)]
    profile: Vec<[f64; 2]>,
    feedback_gain: Option<ForceGainFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ForceGainFile {
    surface: f64,
    tracking: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BeltSection {
    delta: f64,
    eps_e: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WorkspaceSection {
    center: [f64; 3],
    radius: f64,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
struct PerModeFile {
    approach: f64,
    surface: f64,
    tracking: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScalesSection {
    obstacle: f64,
    surface: f64,
    bad_region: f64,
    joint_limit: f64,
    wrist: f64,
    elbow: f64,
    shoulder: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NavigationSection {
    kappa: PerModeFile,
    gain: PerModeFile,
    weight_orientation: f64,
    weight_normal: f64,
    epsilon: f64,
    scales: ScalesSection,
    joint_weight: Option<JointWeightSection>,
}

/// `navigation.joint_weight`: w_q,i of the joint term of γ_Φ and γ_B, one per joint (absent: zeros, the
/// paper's γ).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointWeightSection {
    approach: Vec<f64>,
    surface: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ControlSection {
    c: PerModeFile,
    rate_hz: f64,
    substeps: usize,
    speed_limit: Option<SpeedLimitFile>,
    barrier: Option<bool>,
    potential_weight: Option<f64>,
}

/// `control.speed_limit`: v of the speed-bounded fields of modes Φ and B, rad/s.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpeedLimitFile {
    approach: f64,
    surface: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseSection {
    position: [f64; 3],
    rpy: Option<[f64; 3]>,
    zyz: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetsSection {
    start: PoseSection,
    approach: PoseSection,
    surface: PoseSection,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrackingSection {
    to: [f64; 3],
    via: Option<[f64; 3]>,
    duration_s: f64,
    rpy: Option<[f64; 3]>,
    zyz: Option<[f64; 3]>,
    tolerance_m: f64,
    exclusion_margin_m: f64,
    rejoin_s: f64,
    settle_s: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PhasesSection {
    approach_max_s: f64,
    surface_max_s: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConvergenceSection {
    position_m: f64,
    orientation_rad: f64,
    force_n: f64,
    hold_s: f64,
    saddle_eps0: f64,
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
    /// v of the speed-bounded field f = −K·k·g of modes Φ and B (src/control/shaping.rs), rad/s; ∞
    /// (no `control.speed_limit`) is the paper's f = −K·g. Tracking is never bounded.
    pub speed_limit: PerMode<f64>,
    /// Whether modes Φ and B steer on the barrier P = −ln(1 − φ) instead of φ (src/control/shaping.rs;
    /// `control.barrier`, default false: the paper's φ).
    pub barrier: bool,
    /// λ of V = λP + ½‖q̇ − f‖² in modes Φ and B, and of the −λg term of law (8) that goes with it
    /// (`control.potential_weight`, > 0, default 1: the paper's V).
    pub potential_weight: f64,
}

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
    pub sensors: Sensors,
    /// Noise, model error and faults of the run (`[disturbances]`; none by default).
    pub disturbances: Disturbances,
}

impl Scenario {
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
        let file: ScenarioFile = validate::from_toml(text)?;
        build(file, dir)
    }

    /// World → base for a point.
    pub fn point_to_base(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.base
            .inverse_transform_vector(&(p - self.base.translation.vector))
    }

    /// Base → world for a point.
    pub fn point_to_world(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.base.rotation * p + self.base.translation.vector
    }

    /// Base → world for a rotation.
    pub fn rotation_to_world(&self, r: &Matrix3<f64>) -> Matrix3<f64> {
        self.base.rotation.matrix() * r
    }
}

fn finite3(field: &str, v: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    finite_all(field, &v)?;
    Ok(Vector3::from(v))
}

/// One value per mode, each checked by `check` under its own TOML path (`navigation.gain.surface`).
fn per_mode(
    field: &str,
    v: PerModeFile,
    check: impl Fn(&str, f64) -> Result<f64, FieldError>,
) -> Result<PerMode<f64>, ScenarioError> {
    Ok(PerMode {
        approach: check(&format!("{field}.approach"), v.approach)?,
        surface: check(&format!("{field}.surface"), v.surface)?,
        tracking: check(&format!("{field}.tracking"), v.tracking)?,
    })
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

/// The first obstacle whose ellipsoid contains `p` (base frame).
fn obstacle_containing(obstacles: &[Ellipsoid], p: &Vector3<f64>) -> Option<usize> {
    obstacles.iter().position(|o| o.implicit(p) <= 0.0)
}

/// The first bad region whose ball contains `p` (base frame), with the distance to its centre.
fn bad_region_containing(regions: &[BadRegion], p: &Vector3<f64>) -> Option<(usize, f64)> {
    regions
        .iter()
        .map(|b| (p - b.centre).norm())
        .enumerate()
        .find(|&(k, d)| d <= regions[k].radius)
}

/// The TOML name of what a robot part touches.
fn target_name(target: Target) -> String {
    match target {
        Target::Obstacle(k) => format!("obstacles[{k}]"),
        Target::Surface => "the surface".to_owned(),
        Target::BadRegion(k) => format!("bad_regions[{k}]"),
    }
}

/// The robot's volume against the scene at configurations, by the collision monitor's exact clearances
/// (the check the run itself counts collisions with).
struct Contacts<'a> {
    arm: &'a SerialArm<NQ>,
    monitor: CollisionMonitor<NQ>,
}

impl<'a> Contacts<'a> {
    fn new(
        arm: &'a SerialArm<NQ>,
        robot: &Robot,
        obstacles: &[Ellipsoid],
        surface: &Ellipsoid,
        bad_regions: &[BadRegion],
    ) -> Result<Self, ScenarioError> {
        let monitor = CollisionMonitor::<NQ>::new(&robot.spheres, obstacles, surface, bad_regions)
            .and_then(|m| m.with_exact_below(f64::INFINITY))
            .map_err(|error| invalid("robot.file", error.to_string()))?;
        Ok(Contacts { arm, monitor })
    }

    /// The first overlapping (part, target) pair at `q` among the targets `counted`, as "what touches what,
    /// by how much".
    fn first(
        &self,
        q: &nalgebra::SVector<f64, NQ>,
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

fn orientation(
    field: &str,
    rpy: Option<[f64; 3]>,
    zyz: Option<[f64; 3]>,
) -> Result<Matrix3<f64>, ScenarioError> {
    Orientation::from_file(&OrientationFile { rpy, zyz }, field)
        .map(|o| o.rotation())
        .map_err(|message| ScenarioError::Invalid {
            field: field.to_owned(),
            message: message
                .strip_prefix(&format!("{field}: "))
                .unwrap_or(&message)
                .to_owned(),
        })
}

/// The TOML field a belt error is about.
fn belt_error(error: SurfaceError) -> ScenarioError {
    let field = match error {
        SurfaceError::EpsPerp { .. } | SurfaceError::Force(_) => "force",
        SurfaceError::EpsE { .. } => "belt.eps_e",
        _ => "belt.delta",
    };
    invalid(field, error.to_string())
}

/// The world-frame ellipsoid (centre, axes, rpy) in the base frame, with stiffness `stiffness`.
fn ellipsoid_in_base(
    field: &str,
    base: &IsometryMatrix3<f64>,
    center: Vector3<f64>,
    axes: [f64; 3],
    rpy: [f64; 3],
    stiffness: f64,
) -> Result<(Ellipsoid, DrawnEllipsoid), ScenarioError> {
    let rpy = finite3(&format!("{field}.rpy"), rpy)?;
    positive_all(&format!("{field}.semi_axes"), &axes)?;
    let axes = Vector3::from(axes);
    let world_rotation = *Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z).matrix();
    let base_rotation = base.rotation.matrix().transpose() * world_rotation;
    let center_base = base.inverse_transform_vector(&(center - base.translation.vector));
    let e = Ellipsoid::new(
        center_base,
        axes,
        Vector3::from(rpy_of(&base_rotation)),
        stiffness,
    )
    .map_err(|error| invalid(field, error.to_string()))?;
    Ok((
        e,
        DrawnEllipsoid {
            center,
            axes,
            rotation: world_rotation,
        },
    ))
}

fn shape(e: &Ellipsoid) -> EllipsoidShape {
    EllipsoidShape {
        center: e.centre(),
        axes: e.semi_axes(),
        rotation: e.rotation(),
    }
}

/// One straight pass over the file's sections, in order: check, transform to the base frame, solve the
/// inverse kinematics.
fn build(file: ScenarioFile, dir: Option<&Path>) -> Result<Scenario, ScenarioError> {
    check_name(&file.name)?;
    // The robot and its base.
    let robot = match &file.robot.file {
        None => Robot::puma560()?,
        Some(path) => {
            let full = dir.map_or_else(|| path.clone(), |d| d.join(path));
            Robot::load(&full)?
        }
    };
    if !has_generated_code(&robot) {
        return Err(invalid(
            "robot.file",
            format!(
                "robot `{}` is not the file the generated code was built from \
                 (codegen/robots/puma560.toml); run `make codegen` for it",
                robot.name
            ),
        ));
    }
    let arm = SerialArm::<NQ>::new(&robot)?;
    let sensors = disturbance::sensors(&file.sensors, arm.limits())?;
    let disturbances = disturbance::disturbances(&file.disturbances, arm.limits(), &sensors)?;
    let base_position = finite3("robot.base_position", file.robot.base_position)?;
    let base_rpy = finite3("robot.base_rpy", file.robot.base_rpy)?;
    let base = IsometryMatrix3::from_parts(
        Translation3::from(base_position),
        Rotation3::from_euler_angles(base_rpy.x, base_rpy.y, base_rpy.z),
    );
    let to_base = |p: Vector3<f64>| base.inverse_transform_vector(&(p - base.translation.vector));
    let rotation_to_base = |r: Matrix3<f64>| base.rotation.matrix().transpose() * r;

    // Geometry.
    let s = &file.surface;
    let stiffness = positive("surface.stiffness", s.stiffness)?;
    let (surface, drawn_surface) = ellipsoid_in_base(
        "surface",
        &base,
        finite3("surface.center", s.center)?,
        s.semi_axes,
        s.rpy,
        stiffness,
    )?;
    let mut obstacles = Vec::with_capacity(file.obstacles.len());
    let mut drawn_obstacles = Vec::with_capacity(file.obstacles.len());
    for (k, o) in file.obstacles.iter().enumerate() {
        let field = format!("obstacles[{k}]");
        // An obstacle is rigid: the monitor reads only its shape, so its "stiffness" is a placeholder.
        let (e, drawn) = ellipsoid_in_base(
            &field,
            &base,
            finite3(&format!("{field}.center"), o.center)?,
            o.semi_axes,
            o.rpy,
            1.0,
        )?;
        obstacles.push(e);
        drawn_obstacles.push(drawn);
    }
    let mut bad_regions = Vec::with_capacity(file.bad_regions.len());
    let mut drawn_regions = Vec::with_capacity(file.bad_regions.len());
    for (k, b) in file.bad_regions.iter().enumerate() {
        let center = finite3(&format!("bad_regions[{k}].center"), b.center)?;
        let radius = positive(&format!("bad_regions[{k}].radius"), b.radius)?;
        // §IV-B: a bad region is a patch of the surface; a ball that misses it (a sign typed wrong) would
        // silently guard nothing.
        let distance = surface.foot_point(&to_base(center)).signed_distance;
        if distance.abs() > radius {
            return Err(invalid(
                &format!("bad_regions[{k}].center"),
                format!(
                    "a bad region must lie on the surface: its centre is {:.4} m {} it, more than its radius {radius} m",
                    distance.abs(),
                    if distance > 0.0 { "outside" } else { "inside" }
                ),
            ));
        }
        bad_regions.push(BadRegion {
            centre: to_base(center),
            radius,
        });
        drawn_regions.push((center, radius));
    }

    // Force and belt.
    let desired = non_negative("force.desired", file.force.desired)?;
    let mut last_time = -1.0;
    let mut points = Vec::with_capacity(file.force.profile.len());
    for (k, &[t, f]) in file.force.profile.iter().enumerate() {
        let field = format!("force.profile[{k}]");
        if !(t.is_finite() && t >= 0.0 && t > last_time) {
            return Err(invalid(
                &field,
                format!("times must be finite, >= 0 s and strictly increasing, got {t}"),
            ));
        }
        points.push((t, non_negative(&field, f)?));
        last_time = t;
    }
    let force = if points.is_empty() {
        ForceProfile::constant(desired)
    } else {
        ForceProfile::piecewise(desired, &points)
            .map_err(|e| invalid("force.profile", e.to_string()))?
    };
    let force_feedback_gain = match &file.force.feedback_gain {
        None => PerMode::all(0.0),
        Some(g) => PerMode {
            approach: 0.0,
            surface: non_negative("force.feedback_gain.surface", g.surface)?,
            tracking: non_negative("force.feedback_gain.tracking", g.tracking)?,
        },
    };
    let delta = positive("belt.delta", file.belt.delta)?;
    let eps_e = positive("belt.eps_e", file.belt.eps_e)?;
    // §IV-A: 0 ≤ ε⊥ < δ for every force the run asks for (ε⊥ = F/K_e), and 0 < 2δ < ρ_m.
    let forces = std::iter::once(("force.desired".to_owned(), desired)).chain(
        points
            .iter()
            .enumerate()
            .map(|(k, &(_, f))| (format!("force.profile[{k}]"), f)),
    );
    for (field, f) in forces {
        let eps_perp = f / stiffness;
        if eps_perp >= delta {
            return Err(invalid(
                &field,
                format!(
                    "0 <= eps_perp < delta violated (§IV-A): eps_perp = F/K_e = {f} N / {stiffness} N/m = \
                     {eps_perp:.4} m, not below belt.delta = {delta} m"
                ),
            ));
        }
    }
    let rho_m = surface.rho_m();
    if 2.0 * delta >= rho_m {
        return Err(invalid(
            "belt.delta",
            format!(
                "0 < 2*delta < rho_m violated (§IV-A): 2*delta = {} m, rho_m = {rho_m:.4} m (the smallest \
                 principal radius of curvature of surface.semi_axes, a_min^2/a_max)",
                2.0 * delta
            ),
        ));
    }
    // The deepest ε⊥ of the profile must make a valid belt too (ε⊥ < δ, ε_E ≤ 1 − ε⊥/δ, accurate h).
    BeltZone::new(&surface, delta, force.max() / stiffness, eps_e).map_err(belt_error)?;
    let belt = BeltZone::new(&surface, delta, desired / stiffness, eps_e).map_err(belt_error)?;

    // Navigation.
    let n = &file.navigation;
    let kappa = per_mode("navigation.kappa", n.kappa, |field, k| {
        at_least(field, k, KAPPA_MIN, KAPPA_MIN_REASON)
    })?;
    let gain = per_mode("navigation.gain", n.gain, positive)?;
    let sc = &n.scales;
    let scales = FactorScales {
        obstacle: positive("navigation.scales.obstacle", sc.obstacle)?,
        surface: positive("navigation.scales.surface", sc.surface)?,
        bad_region: positive("navigation.scales.bad_region", sc.bad_region)?,
        joint_limit: positive("navigation.scales.joint_limit", sc.joint_limit)?,
        wrist: positive("navigation.scales.wrist", sc.wrist)?,
        elbow: positive("navigation.scales.elbow", sc.elbow)?,
        shoulder: positive("navigation.scales.shoulder", sc.shoulder)?,
    };

    // Targets.
    let t = &file.targets;
    let pose = |field: &str, p: &PoseSection| -> Result<(Pose, Vector3<f64>), ScenarioError> {
        let position = finite3(&format!("{field}.position"), p.position)?;
        let rotation = orientation(field, p.rpy, p.zyz)?;
        Ok((
            Pose {
                position: to_base(position),
                rotation: rotation_to_base(rotation),
            },
            position,
        ))
    };
    let (start, start_world) = pose("targets.start", &t.start)?;
    let (approach_target, approach_world) = pose("targets.approach", &t.approach)?;
    let (surface_target, _) = pose("targets.surface", &t.surface)?;
    for (field, name, p) in [
        ("targets.start.position", "p(0)", &start.position),
        (
            "targets.approach.position",
            "p_d1",
            &approach_target.position,
        ),
        ("targets.surface.position", "p_d2", &surface_target.position),
    ] {
        if let Some(k) = obstacle_containing(&obstacles, p) {
            return Err(invalid(field, format!("{name} is inside obstacles[{k}]")));
        }
    }
    if surface.implicit(&approach_target.position) >= 0.0 {
        return Err(invalid(
            "targets.approach.position",
            "p_d1 must be inside the surface (§III-C: the approach aims through it)",
        ));
    }
    let h_start = belt.h_exact(&surface, &start.position);
    if !belt.in_w_ext(h_start) {
        return Err(invalid(
            "targets.start.position",
            format!(
                "p(0) must be in W_ext, farther than (2 - eps_e)*delta = {:.4} m from beta, got h = {h_start:.4} m",
                (2.0 - eps_e) * delta
            ),
        ));
    }
    let h_target = belt.h_exact(&surface, &surface_target.position);
    if !(h_target > 0.0 && h_target < 2.0 * delta) {
        return Err(invalid(
            "targets.surface.position",
            format!(
                "p_d2 must be in the belt, 0 < h < 2*delta = {} m, got h = {h_target:.4} m",
                2.0 * delta
            ),
        ));
    }
    // Mode B converges to p_d2 within convergence.position_m while pressing with F^d, that is on g′.
    let on_g_prime = positive("convergence.position_m", file.convergence.position_m)?;
    let off_g_prime = h_target - delta;
    if off_g_prime.abs() > on_g_prime {
        return Err(invalid(
            "targets.surface.position",
            format!(
                "p_d2 must be on g' (§IV-B: eps_perp = {:.4} m inside the surface, where the force is F^d) \
                 within convergence.position_m = {on_g_prime} m, but it is {:.2} mm {} g'",
                belt.eps_perp(),
                off_g_prime.abs() * 1e3,
                if off_g_prime > 0.0 {
                    "outside"
                } else {
                    "inside"
                }
            ),
        ));
    }
    if let Some((k, d)) = bad_region_containing(&bad_regions, &surface_target.position) {
        return Err(invalid(
            "targets.surface.position",
            format!(
                "p_d2 is inside bad_regions[{k}], {d:.4} m from its centre (radius {} m)",
                bad_regions[k].radius
            ),
        ));
    }

    let workspace_center = finite3("workspace.center", file.workspace.center)?;
    let workspace_radius = positive("workspace.radius", file.workspace.radius)?;
    for (name, p) in [("p(0)", start_world), ("p_d1", approach_world)] {
        let distance = (p - workspace_center).norm();
        if distance >= workspace_radius {
            return Err(invalid(
                "workspace.radius",
                format!(
                    "the workspace sphere of beta_0 (§III-C) must contain {name}, which is {distance:.4} m \
                     from workspace.center"
                ),
            ));
        }
    }
    let weight_orientation = positive("navigation.weight_orientation", n.weight_orientation)?;
    let weight_normal = positive("navigation.weight_normal", n.weight_normal)?;
    let epsilon = positive("navigation.epsilon", n.epsilon)?;
    let joint_weights = |field: &str, w: Option<&Vec<f64>>| -> Result<[f64; NQ], ScenarioError> {
        let Some(w) = w else {
            return Ok([0.0; NQ]);
        };
        if w.len() != NQ {
            return Err(invalid(
                field,
                format!("expected {NQ} weights, one per joint, got {}", w.len()),
            ));
        }
        let mut out = [0.0; NQ];
        for (i, x) in w.iter().enumerate() {
            out[i] = non_negative(&format!("{field}[{i}]"), *x)?;
        }
        Ok(out)
    };
    let joint = JointTerm {
        target: [0.0; NQ],
        approach: joint_weights(
            "navigation.joint_weight.approach",
            n.joint_weight.as_ref().map(|j| &j.approach),
        )?,
        surface: joint_weights(
            "navigation.joint_weight.surface",
            n.joint_weight.as_ref().map(|j| &j.surface),
        )?,
    };

    // Tracking.
    let tracking = match &file.tracking {
        None => None,
        Some(tr) => {
            let duration = positive("tracking.duration_s", tr.duration_s)?;
            let rotation = match (tr.rpy, tr.zyz) {
                (None, None) => surface_target.rotation,
                (rpy, zyz) => rotation_to_base(orientation("tracking", rpy, zyz)?),
            };
            let start_s = surface_parameters(&surface, &surface_target.position, 0.0);
            // The path runs on g′ through the foot points of `via` and `to`: a point far from the surface
            // is a typo, not a path.
            let on_surface = |field: &str, v: [f64; 3]| -> Result<Vector3<f64>, ScenarioError> {
                let p = finite3(field, v)?;
                let distance = surface.foot_point(&to_base(p)).signed_distance;
                if distance.abs() > delta {
                    return Err(invalid(
                        field,
                        format!(
                            "the trajectory would leave the surface: this point is {:.4} m {} it, more than \
                             belt.delta = {delta} m (the path runs on g' through its foot point)",
                            distance.abs(),
                            if distance > 0.0 { "outside" } else { "inside" }
                        ),
                    ));
                }
                Ok(p)
            };
            let via = tr
                .via
                .map(|v| on_surface("tracking.via", v))
                .transpose()?
                .map(|v| surface_parameters(&surface, &to_base(v), start_s[0]));
            let to = on_surface("tracking.to", tr.to)?;
            let end = surface_parameters(&surface, &to_base(to), via.unwrap_or(start_s)[0]);
            let curve = ParameterCurve {
                start: start_s,
                via,
                end,
            };
            Some(Tracking {
                trajectory: Trajectory::new(surface, curve, duration, force),
                rotation,
                tolerance: positive("tracking.tolerance_m", tr.tolerance_m)?,
                exclusion_margin: non_negative(
                    "tracking.exclusion_margin_m",
                    tr.exclusion_margin_m,
                )?,
                rejoin: non_negative("tracking.rejoin_s", tr.rejoin_s)?,
                settle: non_negative("tracking.settle_s", tr.settle_s)?,
            })
        }
    };

    if let Some(tr) = &tracking {
        check_reference(tr, &obstacles, &bad_regions, &base)?;
    }

    let scene = NavScene {
        surface: shape(&surface),
        delta,
        eps_perp: belt.eps_perp(),
        workspace_center: to_base(workspace_center),
        workspace_radius,
        obstacles: obstacles.iter().map(shape).collect(),
        bad_regions: bad_regions
            .iter()
            .map(|b| Ball {
                center: b.centre,
                radius: b.radius,
            })
            .collect(),
        scales,
        target_approach_position: approach_target.position,
        target_approach_rotation: approach_target.rotation,
        target_surface_position: surface_target.position,
        target_surface_rotation: surface_target.rotation,
        tracking_rotation: tracking
            .as_ref()
            .map_or(surface_target.rotation, |tr| tr.rotation),
        weight_orientation,
        weight_normal,
        kappa,
        gain,
        epsilon_tracking: epsilon,
        joint,
    };
    scene
        .validate()
        .map_err(|error| invalid("navigation", error.to_string()))?;
    let params = NavParams::from_scene(&scene).map_err(|error| {
        invalid(
            if error.what == "obstacles" {
                "obstacles"
            } else {
                "bad_regions"
            },
            error.to_string(),
        )
    })?;

    // Rates and phases.
    let c = &file.control;
    let control = Control {
        c: per_mode("control.c", c.c, positive)?,
        rate_hz: positive("control.rate_hz", c.rate_hz)?,
        substeps: if c.substeps >= 1 {
            c.substeps
        } else {
            return Err(invalid("control.substeps", "must be at least 1, got 0"));
        },
        approach_max: positive("phases.approach_max_s", file.phases.approach_max_s)?,
        surface_max: positive("phases.surface_max_s", file.phases.surface_max_s)?,
        speed_limit: match &c.speed_limit {
            None => PerMode::all(f64::INFINITY),
            Some(v) => PerMode {
                approach: positive("control.speed_limit.approach", v.approach)?,
                surface: positive("control.speed_limit.surface", v.surface)?,
                tracking: f64::INFINITY,
            },
        },
        barrier: c.barrier.unwrap_or(false),
        potential_weight: positive(
            "control.potential_weight",
            c.potential_weight.unwrap_or(1.0),
        )?,
    };
    let cv = &file.convergence;
    let convergence = Convergence {
        position: positive("convergence.position_m", cv.position_m)?,
        orientation: positive("convergence.orientation_rad", cv.orientation_rad)?,
        force: positive("convergence.force_n", cv.force_n)?,
        hold: non_negative("convergence.hold_s", cv.hold_s)?,
        saddle_eps0: positive("convergence.saddle_eps0", cv.saddle_eps0)?,
    };
    if convergence.hold >= control.surface_max {
        return Err(invalid(
            "convergence.hold_s",
            format!(
                "must be shorter than phases.surface_max_s = {} s, or mode B can never converge, got {} s",
                control.surface_max, convergence.hold
            ),
        ));
    }
    // The horizon the simulation runs to at most (`simulation::run`).
    let horizon = control.approach_max
        + control.surface_max
        + tracking
            .as_ref()
            .map_or(0.0, |tr| tr.trajectory.duration() + tr.settle);
    let physics_steps = horizon * control.rate_hz * control.substeps as f64;
    if physics_steps > MAX_PHYSICS_STEPS {
        return Err(invalid(
            "control.rate_hz",
            format!(
                "{} Hz x control.substeps = {} over the longest run ({horizon} s: phases.approach_max_s + \
                 phases.surface_max_s + tracking.duration_s + tracking.settle_s) is {physics_steps:.2e} \
                 physics steps, more than {MAX_PHYSICS_STEPS:.0e}: is one of them mistyped?",
                control.rate_hz, control.substeps
            ),
        ));
    }

    // Inverse kinematics: q(0), reachability of p_d2 and of the tracking path; the arm clear of everything
    // at q(0), at p_d2 and along the path (bad regions excepted there: the path may cross one).
    let surface_target_solutions = ik::solutions(&arm, &surface_target);
    let (q0, nearest_target) = ik::choose_start(
        &arm,
        &start,
        &surface_target_solutions,
        &BranchCriteria::default(),
    )
    .ok_or_else(|| {
        let (field, name, pose) = if ik::solutions(&arm, &start).is_empty() {
            ("targets.start", "p(0)", &start)
        } else {
            ("targets.surface", "p_d2", &surface_target)
        };
        invalid(
            field,
            format!(
                "the arm cannot reach {name}: no inverse-kinematics solution within the joint \
                         limits for this position and orientation ({:.3} m from the robot's base)",
                pose.position.norm()
            ),
        )
    })?;
    let contacts = Contacts::new(&arm, &robot, &obstacles, &surface, &bad_regions)?;
    if let Some(what) = contacts.first(&q0.q, |_| true) {
        return Err(invalid(
            "targets.start",
            format!(
                "the arm at q(0) = {} is in collision: {what}",
                joints(&q0.q)
            ),
        ));
    }
    check_free_space(&params, &q0)?;
    if let Some(what) = contacts.first(&nearest_target.q, |_| true) {
        return Err(invalid(
            "targets.surface",
            format!(
                "the arm at p_d2 (q = {}) is in collision: {what}",
                joints(&nearest_target.q)
            ),
        ));
    }
    // The branch the run steers to, which the path is checked from.
    let q_surface_target =
        branch_in_cell(&arm, &contacts, &params, &surface_target_solutions, &q0.q)?;
    if let Some(tr) = &tracking {
        let samples = check_path(&arm, tr, &q_surface_target, &base)?;
        check_path_clear(&contacts, &params, &samples)?;
    }

    let world = WorldGeometry {
        surface: drawn_surface,
        obstacles: drawn_obstacles,
        bad_regions: drawn_regions,
        epsilon: tracking.as_ref().map_or(epsilon, |tr| tr.tolerance),
    };
    let mut scenario = Scenario {
        name: file.name,
        description: file.description,
        robot,
        arm,
        base,
        world,
        surface,
        belt,
        scene,
        params,
        obstacles,
        bad_regions,
        force,
        force_feedback_gain,
        start,
        q0,
        q_surface_target,
        surface_target_solutions,
        approach_target,
        surface_target,
        tracking,
        control,
        convergence,
        sensors,
        disturbances,
    };
    // Each proximity factor on its own at q(0), as for a sweep's starts: a family's product can be positive
    // with two of its factors negative.
    scenario.check_each_factor(&scenario.q0)?;
    scenario.set_surface_branch(q_surface_target);
    Ok(scenario)
}

/// The branch of p_d2, among its `solutions`, that a run from `q0` can converge to: no run leaves its
/// singularity cell (the singularity factors vanish on the cell's boundary), so among the solutions in the
/// connected part of q0's cell that holds q0 (src/scenario/component.rs), those keeping
/// [`BranchCriteria::default`], clear of every obstacle and the surface, and with every factor family of β
/// positive, the closest to q0 in joint space. [`ScenarioError::Unreachable`] (the cell and why) if there is none.
fn branch_in_cell(
    arm: &SerialArm<NQ>,
    contacts: &Contacts<'_>,
    params: &NavParams,
    solutions: &[Solution],
    q0: &nalgebra::SVector<f64, NQ>,
) -> Result<Solution, ScenarioError> {
    let cell = SingularityCell::of(arm, q0);
    let unreachable = |reason: String| ScenarioError::Unreachable {
        cell: cell.to_string(),
        reason,
    };
    let in_cell: Vec<&Solution> = solutions
        .iter()
        .filter(|s| SingularityCell::of(arm, &s.q) == cell)
        .collect();
    if in_cell.is_empty() {
        return Err(unreachable(format!(
            "none of its {} solutions within the joint limits is in this cell",
            solutions.len()
        )));
    }
    let connected: Vec<&Solution> = in_cell
        .into_iter()
        .filter(|s| component::connected(arm, q0, &s.q))
        .collect();
    let Some(&first) = connected.first() else {
        return Err(unreachable(String::from(
            "q(0) is in a part of the cell that the shoulder and elbow singularities separate from \
             p_d2's solutions there (q2, q3 of one part cannot reach the other's)",
        )));
    };
    let criteria = BranchCriteria::default();
    let good: Vec<&Solution> = connected
        .into_iter()
        .filter(|s| s.limit_margin >= criteria.limit_margin && s.sigma_min >= criteria.sigma_min)
        .collect();
    if good.is_empty() {
        return Err(unreachable(format!(
            "its solution there, q = {}, is {:.3} rad from a joint limit (at least {} needed) or has a \
             smallest singular value of {:.3} (at least {} needed)",
            joints(&first.q),
            first.limit_margin,
            criteria.limit_margin,
            first.sigma_min,
            criteria.sigma_min
        )));
    }
    let mut last = String::new();
    let mut best: Option<&Solution> = None;
    for s in good {
        if let Some(what) = contacts.first(&s.q, |_| true) {
            last = format!("the arm there is in collision: {what}");
            continue;
        }
        // φ must be defined at its own minimum: a link sphere inside the surface's conservative bound
        // makes a factor negative at q*, and the flow stops short of it (random targets on the PUMA's far
        // side, where the forearm lies along the ellipsoid, stalled 15–35 mm off the surface).
        if let Some((name, value)) = touched_factor(params, &s.q, true) {
            last = format!(
                "the navigation function's {name} factor is not positive at its solution there, q = {} \
                 (beta = {value:.3e})",
                joints(&s.q)
            );
            continue;
        }
        if best.is_none_or(|b| (s.q - q0).norm() < (b.q - q0).norm()) {
            best = Some(s);
        }
    }
    best.copied().ok_or_else(|| unreachable(last))
}

/// The first factor family of β (and β₀) that is not positive at q, with its value: `None` where q is in
/// the free space of the navigation functions. `bad_regions`: whether the bad regions' family counts (the
/// tracking reference may cross a bad region).
fn touched_factor(
    params: &NavParams,
    q: &nalgebra::SVector<f64, NQ>,
    bad_regions: bool,
) -> Option<(&'static str, f64)> {
    let f = surfnav_generated::puma560_nav_factors(&(*q).into(), &params.0);
    [
        ("obstacles", f.beta_obstacles[0]),
        ("surface", f.beta_surface[0]),
        ("bad regions", f.beta_bad_regions[0]),
        ("singularities", f.beta_singular[0]),
        ("joint limits", f.beta_joint_limits[0]),
        ("workspace sphere", f.beta_0[0]),
    ]
    .into_iter()
    .filter(|(name, _)| bad_regions || *name != "bad regions")
    .find(|(_, value)| value.is_nan() || *value <= 0.0)
}

/// q(0) must be in the free space of mode Φ: every factor family positive and β₀ > 0.
fn check_free_space(params: &NavParams, q0: &Solution) -> Result<(), ScenarioError> {
    match touched_factor(params, &q0.q, true) {
        Some((name, value)) => Err(invalid(
            "targets.start",
            format!(
                "the arm at q(0) = {:?} touches the {name} (beta = {value:.3e})",
                q0.q.as_slice()
            ),
        )),
        None => Ok(()),
    }
}

/// The arm along the tracking path's samples ([`check_path`]) must be clear of the obstacles and the surface,
/// and every factor family of β but the bad regions' positive (φ_tr is not defined where one is not).
fn check_path_clear(
    contacts: &Contacts<'_>,
    params: &NavParams,
    samples: &[(f64, nalgebra::SVector<f64, NQ>)],
) -> Result<(), ScenarioError> {
    for (t, q) in samples {
        if let Some(what) = contacts.first(q, |target| !matches!(target, Target::BadRegion(_))) {
            return Err(invalid(
                "tracking.to",
                format!(
                    "the arm following the reference at t = {t:.2} s is in collision: {what} \
                     (crossing a bad region is allowed, touching an obstacle or the surface is not)"
                ),
            ));
        }
        if let Some((name, value)) = touched_factor(params, q, false) {
            return Err(invalid(
                "tracking.to",
                format!(
                    "the arm following the reference at t = {t:.2} s leaves the navigation function's \
                     free space: its {name} factor is {value:.3e}"
                ),
            ));
        }
    }
    Ok(())
}

/// Every sampled reference point of the tracking path must be reachable with R_tr within the joint limits,
/// by continuation from the branch at p_d2; the samples' times and configurations.
fn check_path(
    arm: &SerialArm<NQ>,
    tracking: &Tracking,
    from: &Solution,
    base: &IsometryMatrix3<f64>,
) -> Result<Vec<(f64, nalgebra::SVector<f64, NQ>)>, ScenarioError> {
    let trajectory = &tracking.trajectory;
    let mut q = from.q;
    let mut samples = Vec::with_capacity(PATH_CHECKS + 1);
    for k in 0..=PATH_CHECKS {
        let t = trajectory.duration() * k as f64 / PATH_CHECKS as f64;
        let target = Pose {
            position: trajectory.position(t),
            rotation: tracking.rotation,
        };
        match ik::solve_from(arm, &target, &q) {
            Some(s) => {
                q = s.q;
                samples.push((t, q));
            }
            None => {
                let world = base * nalgebra::Point3::from(target.position);
                return Err(invalid(
                    "tracking.to",
                    format!(
                        "the reference at t = {t:.2} s, world ({:.3}, {:.3}, {:.3}) m, is out of the arm's reach \
                         within its joint limits",
                        world.x, world.y, world.z
                    ),
                ));
            }
        }
    }
    Ok(samples)
}

/// The reference p_d(t) must stay out of every obstacle, and must not end inside a bad region: the end
/// effector goes round one the path crosses (as the paper's does), but could never reach an end inside one.
fn check_reference(
    tracking: &Tracking,
    obstacles: &[Ellipsoid],
    bad_regions: &[BadRegion],
    base: &IsometryMatrix3<f64>,
) -> Result<(), ScenarioError> {
    let trajectory = &tracking.trajectory;
    for k in 0..=PATH_CHECKS {
        let t = trajectory.duration() * k as f64 / PATH_CHECKS as f64;
        let p = trajectory.position(t);
        if let Some(j) = obstacle_containing(obstacles, &p) {
            let world = base * nalgebra::Point3::from(p);
            return Err(invalid(
                "tracking.to",
                format!(
                    "the reference at t = {t:.2} s, world ({:.3}, {:.3}, {:.3}) m, is inside obstacles[{j}]",
                    world.x, world.y, world.z
                ),
            ));
        }
    }
    let end = trajectory.position(trajectory.duration());
    if let Some((j, d)) = bad_region_containing(bad_regions, &end) {
        return Err(invalid(
            "tracking.to",
            format!(
                "the trajectory ends inside bad_regions[{j}], {d:.4} m from its centre (radius {} m): it may \
                 cross a bad region, not stop in one",
                bad_regions[j].radius
            ),
        ));
    }
    Ok(())
}

/// Joint angles for a message, rad.
fn joints(q: &nalgebra::SVector<f64, NQ>) -> String {
    let angles: Vec<String> = q.iter().map(|x| format!("{x:.3}")).collect();
    format!("[{}]", angles.join(", "))
}

// ---------------------------------------------------------------------------------------------------------
// Other starts and targets of the same scene (`surfnav sweep`, `surfnav run --start-from-sweep`): the checks
// `build` makes of the file's p(0) and p_d2, made again of the new ones.

impl Scenario {
    /// The branch of p_d2 a run from `q0` can converge to ([`branch_in_cell`], against this scenario's
    /// obstacles and surface).
    pub fn branch_in_cell(
        &self,
        q0: &nalgebra::SVector<f64, NQ>,
    ) -> Result<Solution, ScenarioError> {
        branch_in_cell(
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
    /// Checked as the file's start is, each failure naming `targets.start`: `q0` finite and within the
    /// joint limits; p(0) in W_ext (outside the surface, beyond the belt's handover) and inside the
    /// workspace sphere of β₀; the arm in the free space of mode Φ (every factor family positive); and
    /// every link sphere clear of the obstacles and the surface, by the collision monitor's exact
    /// clearances, so that a run from here starts with no collision counted.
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
        use crate::plant::PlantDynamics;

        const FIELD: &str = "targets.start";
        let limits = self.arm.limits();
        if let Some(i) = (0..NQ)
            .find(|&i| !(q0[i].is_finite() && q0[i] >= limits.q_min[i] && q0[i] <= limits.q_max[i]))
        {
            return Err(invalid(
                FIELD,
                format!(
                    "q{} = {} is not within its joint limits [{}, {}]",
                    i + 1,
                    q0[i],
                    limits.q_min[i],
                    limits.q_max[i]
                ),
            ));
        }
        let pose = self.arm.end_effector(&q0);
        let start = Pose {
            position: pose.translation.vector,
            rotation: *pose.rotation.matrix(),
        };
        let h = self.belt.h_exact(&self.surface, &start.position);
        if !self.belt.in_w_ext(h) {
            return Err(invalid(
                FIELD,
                format!(
                    "p(0) must be in W_ext, farther than (2 - eps_e)*delta = {:.4} m from beta, got h = {h:.4} m",
                    (2.0 - self.belt.eps_e()) * self.belt.delta()
                ),
            ));
        }
        let from_centre = (start.position - self.scene.workspace_center).norm();
        if from_centre >= self.scene.workspace_radius {
            return Err(invalid(
                FIELD,
                format!(
                    "p(0) is {from_centre:.4} m from the workspace centre, outside the sphere of beta_0 (radius {} m)",
                    self.scene.workspace_radius
                ),
            ));
        }
        let q0 = ik::assess(&self.arm, q0);
        check_free_space(&self.params, &q0)?;
        let mut monitor = crate::monitor::CollisionMonitor::<NQ>::new(
            &self.robot.spheres,
            &self.obstacles,
            &self.surface,
            &self.bad_regions,
        )
        .map_err(|error| invalid("robot.file", error.to_string()))?;
        self.check_each_factor(&q0)?;
        let frames = crate::plant::GeneratedPuma560.frames(&q0.q);
        monitor.record(0.0, &frames.links, &frames.end_effector.translation.vector);
        if let Some((pair, m)) = monitor.global_minimum().filter(|(_, m)| m.clearance < 0.0) {
            return Err(invalid(
                FIELD,
                format!(
                    "the arm at q(0) = {:?} is in collision: {pair} clearance {:.4} m",
                    q0.q.as_slice(),
                    m.clearance
                ),
            ));
        }
        Ok(Scenario {
            start,
            q0,
            ..self.clone()
        })
    }

    /// Every proximity factor of β at a start on its own, not only each family's product: two factors of a
    /// family below zero make a positive product (two link spheres inside the surface read as free space),
    /// and the flow from there does not keep the arm out. The factors' arguments u of docs/navigation.md
    /// ("Proximity factors", [`Navigator::proximity_arguments`]), each of which must be positive: every link
    /// sphere against every obstacle and the surface, the end effector against every obstacle and bad
    /// region. (Joint limits are a product of one factor per joint, within the limits by then; the
    /// singularity factors are squares.)
    fn check_each_factor(&self, q0: &Solution) -> Result<(), ScenarioError> {
        // The robot and the scene passed these checks when the scenario was read.
        let navigator = Navigator::new(&self.robot, &self.scene)
            .map_err(|error| invalid("robot.file", error.to_string()))?;
        for ProximityArgument { pair, u } in navigator.proximity_arguments(&q0.q) {
            if u.is_nan() || u <= 0.0 {
                let message = match pair.target {
                    Target::BadRegion(k) => {
                        format!("the end effector at q(0) is inside bad region {k} (u = {u:.3e})")
                    }
                    _ => format!(
                        "the arm at q(0) = {:?} is outside the free space: {}'s factor against {} \
                         has u = {u:.3e} <= 0",
                        q0.q.as_slice(),
                        pair.part,
                        pair.target
                    ),
                };
                return Err(invalid("targets.start", message));
            }
        }
        Ok(())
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
        let branch = branch_in_cell(
            &self.arm,
            &contacts,
            &self.params,
            &scenario.surface_target_solutions,
            &self.q0.q,
        )?;
        if let Some(tracking) = &mut scenario.tracking {
            if tracking.rotation == self.surface_target.rotation {
                tracking.rotation = target.rotation;
            }
            let old = *tracking.trajectory.curve();
            let start = surface_parameters(&self.surface, &target.position, old.start[0]);
            // Each node's longitude within π of the one before, as `build` takes them.
            let near = |s: [f64; 2], before: [f64; 2]| {
                let turns = ((s[0] - before[0]) / std::f64::consts::TAU).round();
                [s[0] - turns * std::f64::consts::TAU, s[1]]
            };
            let via = old.via.map(|v| near(v, start));
            let end = near(old.end, via.unwrap_or(start));
            tracking.trajectory = Trajectory::new(
                self.surface,
                ParameterCurve { start, via, end },
                tracking.trajectory.duration(),
                *tracking.trajectory.force(),
            );
            scenario.scene.tracking_rotation = tracking.rotation;
            let samples = check_path(&self.arm, tracking, &branch, &self.base)?;
            check_path_clear(&contacts, &self.params, &samples)?;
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
    }
}
