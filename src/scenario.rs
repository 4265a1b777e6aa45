//! Scenarios: the robot, its base placement, the surface, obstacles, bad regions, force, targets, tracking
//! trajectory, gains and rates of one closed-loop run, read from a TOML file (`scenarios/*.toml`), checked,
//! and expressed once in the robot's base frame.
//!
//! The file is in the WORLD frame (the paper's, centred on its ellipsoid). [`Scenario::from_toml_str`]
//! parses it (unknown keys are refused), checks every value's range (errors are one line naming the TOML
//! field), and transforms everything to the robot's base frame once: the [`NavScene`] and parameter vector
//! of the navigation functions, the plant's surface [`Ellipsoid`], the collision monitor's obstacles and
//! bad regions, the targets and the tracking [`Trajectory`]. It solves the inverse kinematics of the start
//! pose p(0) (choosing the branch together with the one at p_d2, [`crate::ik::choose_start`]) and checks that
//! p_d2 and the whole tracking path are reachable within the joint limits, that p(0) is in W_ext and in free
//! space and that p_d1 is inside the surface. [`Scenario::world`] keeps the world-frame geometry the figures
//! draw.
//!
//! The paper's scenario (§VI) is `scenarios/paper.toml`, embedded in the binary ([`PAPER_TOML`],
//! [`Scenario::paper`]): every value the paper gives, and every value it leaves out marked as ours, with the
//! reason, in its comments.

mod orientation;
mod trajectory;

pub use orientation::{Orientation, OrientationFile, angle_between, rpy_of};
pub use trajectory::{
    DIFFERENCE_STEP, ForceProfile, ParameterCurve, ReferenceSample, Trajectory, surface_parameters,
};

use std::path::{Path, PathBuf};

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};
use serde::Deserialize;

use crate::arm::SerialArm;
use crate::ik::{self, BranchCriteria, Pose, Solution};
use crate::log::{DrawnEllipsoid, WorldGeometry};
use crate::model::{NQ, has_generated_code};
use crate::monitor::BadRegion;
use crate::navigation::params::NavParams;
use crate::navigation::{Ball, EllipsoidShape, FactorScales, NavScene, PerMode};
use crate::robot::{Robot, RobotError};
use crate::surface::{BeltZone, Ellipsoid, SurfaceError};

/// The paper's scenario (§VI), `scenarios/paper.toml`, embedded so that the binary runs it with no file.
pub const PAPER_TOML: &str = include_str!("../scenarios/paper.toml");

/// The robot file the generated code is built from, the default robot of a scenario.
const PUMA560_TOML: &str = include_str!("../codegen/robots/puma560.toml");

/// Samples of the tracking path checked for reachability.
const PATH_CHECKS: usize = 60;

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
    /// The text is not TOML or does not have the scenario's keys and types (an unknown key included).
    #[error("line {line}, column {column}: {message}")]
    Parse {
        /// 1-based line (0 when the parser gave no position).
        line: usize,
        /// 1-based column, in characters.
        column: usize,
        /// The parser's message.
        message: String,
    },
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
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ControlSection {
    c: PerModeFile,
    rate_hz: f64,
    substeps: usize,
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
}

/// When mode B has converged, and the saddle-point test's ε₀ (Remark 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// ‖p − p_d2‖ bound, m.
    pub position: f64,
    /// Rotation angle between R and R_d2 bound, rad.
    pub orientation: f64,
    /// |measured normal force − F^d| bound, N.
    pub force: f64,
    /// How long both must hold, s.
    pub hold: f64,
    /// ε₀ of Remark 1: ε₁ = ½·min(ε₀, ‖∇φ_tr(q₀, t₀)‖).
    pub saddle_eps0: f64,
}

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
    /// The start pose p(0).
    pub start: Pose,
    /// q(0), the chosen branch of p(0).
    pub q0: Solution,
    /// The branch at p_d2 that q(0) was chosen with.
    pub q_surface_target: Solution,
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
        let file: ScenarioFile = toml::from_str(text).map_err(|e| parse_error(text, &e))?;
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

fn parse_error(text: &str, error: &toml::de::Error) -> ScenarioError {
    let (line, column) = crate::robot::toml_error_position(text, error);
    ScenarioError::Parse {
        line,
        column,
        message: error.message().trim().replace('\n', " "),
    }
}

fn finite3(field: &str, v: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::from(v))
    } else {
        Err(invalid(field, format!("must be finite, got {v:?}")))
    }
}

fn positive(field: &str, v: f64) -> Result<f64, ScenarioError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(field, format!("must be finite and > 0, got {v}")))
    }
}

fn non_negative(field: &str, v: f64) -> Result<f64, ScenarioError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(invalid(field, format!("must be finite and >= 0, got {v}")))
    }
}

fn per_mode(field: &str, v: PerModeFile) -> Result<PerMode<f64>, ScenarioError> {
    Ok(PerMode {
        approach: positive(&format!("{field}.approach"), v.approach)?,
        surface: positive(&format!("{field}.surface"), v.surface)?,
        tracking: positive(&format!("{field}.tracking"), v.tracking)?,
    })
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
    let axes = Vector3::from(axes);
    if !axes.iter().all(|a| a.is_finite() && *a > 0.0) {
        return Err(invalid(
            &format!("{field}.semi_axes"),
            format!("must be finite and > 0, got {:?}", <[f64; 3]>::from(axes)),
        ));
    }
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
    // The robot and its base.
    let robot = match &file.robot.file {
        None => Robot::from_toml_str(PUMA560_TOML)?,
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
    };
    let delta = positive("belt.delta", file.belt.delta)?;
    let eps_e = positive("belt.eps_e", file.belt.eps_e)?;
    // The deepest ε⊥ of the profile must make a valid belt too (ε⊥ < δ, ε_E ≤ 1 − ε⊥/δ, accurate h).
    BeltZone::new(&surface, delta, force.max() / stiffness, eps_e).map_err(belt_error)?;
    let belt = BeltZone::new(&surface, delta, desired / stiffness, eps_e).map_err(belt_error)?;

    // Navigation.
    let n = &file.navigation;
    let kappa = per_mode("navigation.kappa", n.kappa)?;
    let gain = per_mode("navigation.gain", n.gain)?;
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
    let (approach_target, _) = pose("targets.approach", &t.approach)?;
    let (surface_target, _) = pose("targets.surface", &t.surface)?;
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

    let workspace_center = finite3("workspace.center", file.workspace.center)?;
    let workspace_radius = positive("workspace.radius", file.workspace.radius)?;
    if (start_world - workspace_center).norm() >= workspace_radius {
        return Err(invalid(
            "workspace.radius",
            "the workspace sphere of beta_0 must contain p(0)",
        ));
    }
    let weight_orientation = positive("navigation.weight_orientation", n.weight_orientation)?;
    let weight_normal = positive("navigation.weight_normal", n.weight_normal)?;
    let epsilon = positive("navigation.epsilon", n.epsilon)?;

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
            let via = tr
                .via
                .map(|v| finite3("tracking.via", v))
                .transpose()?
                .map(|v| surface_parameters(&surface, &to_base(v), start_s[0]));
            let to = finite3("tracking.to", tr.to)?;
            let end = surface_parameters(&surface, &to_base(to), via.unwrap_or(start_s)[0]);
            let curve = ParameterCurve {
                start: start_s,
                via,
                end,
            };
            Some(Tracking {
                trajectory: Trajectory::new(surface, curve, duration, force.clone()),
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
        c: per_mode("control.c", c.c)?,
        rate_hz: positive("control.rate_hz", c.rate_hz)?,
        substeps: if c.substeps >= 1 {
            c.substeps
        } else {
            return Err(invalid("control.substeps", "must be at least 1, got 0"));
        },
        approach_max: positive("phases.approach_max_s", file.phases.approach_max_s)?,
        surface_max: positive("phases.surface_max_s", file.phases.surface_max_s)?,
    };
    let cv = &file.convergence;
    let convergence = Convergence {
        position: positive("convergence.position_m", cv.position_m)?,
        orientation: positive("convergence.orientation_rad", cv.orientation_rad)?,
        force: positive("convergence.force_n", cv.force_n)?,
        hold: non_negative("convergence.hold_s", cv.hold_s)?,
        saddle_eps0: positive("convergence.saddle_eps0", cv.saddle_eps0)?,
    };

    // Inverse kinematics: q(0), reachability of p_d2 and of the tracking path.
    let (q0, q_surface_target) =
        ik::choose_start(&arm, &start, &surface_target, &BranchCriteria::default()).ok_or_else(
            || {
                invalid(
                    "targets",
                    "p(0) or p_d2 has no inverse-kinematics solution within the joint limits",
                )
            },
        )?;
    check_free_space(&params, &q0)?;
    if let Some(tr) = &tracking {
        check_path(&arm, tr, &q_surface_target, &base)?;
    }

    let world = WorldGeometry {
        surface: drawn_surface,
        obstacles: drawn_obstacles,
        bad_regions: drawn_regions,
        epsilon: tracking.as_ref().map_or(epsilon, |tr| tr.tolerance),
    };
    Ok(Scenario {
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
        start,
        q0,
        q_surface_target,
        approach_target,
        surface_target,
        tracking,
        control,
        convergence,
    })
}

/// q(0) must be in the free space of mode Φ: every factor family positive and β₀ > 0.
fn check_free_space(params: &NavParams, q0: &Solution) -> Result<(), ScenarioError> {
    let f = surfnav_generated::puma560_nav_factors(&q0.q.into(), &params.0);
    for (name, value) in [
        ("obstacles", f.beta_obstacles[0]),
        ("surface", f.beta_surface[0]),
        ("bad regions", f.beta_bad_regions[0]),
        ("singularities", f.beta_singular[0]),
        ("joint limits", f.beta_joint_limits[0]),
        ("workspace sphere", f.beta_0[0]),
    ] {
        if value.is_nan() || value <= 0.0 {
            return Err(invalid(
                "targets.start",
                format!(
                    "the arm at q(0) = {:?} touches the {name} (beta = {value:.3e})",
                    q0.q.as_slice()
                ),
            ));
        }
    }
    Ok(())
}

/// Every sampled reference point of the tracking path must be reachable with R_tr within the joint limits,
/// by continuation from the branch at p_d2.
fn check_path(
    arm: &SerialArm<NQ>,
    tracking: &Tracking,
    from: &Solution,
    base: &IsometryMatrix3<f64>,
) -> Result<(), ScenarioError> {
    let trajectory = &tracking.trajectory;
    let mut q = from.q;
    for k in 0..=PATH_CHECKS {
        let t = trajectory.duration() * k as f64 / PATH_CHECKS as f64;
        let target = Pose {
            position: trajectory.position(t),
            rotation: tracking.rotation,
        };
        match ik::solve_from(arm, &target, &q) {
            Some(s) => q = s.q,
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
    Ok(())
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
