//! The scenario file as serde reads it (every key and type, no value checked yet), and the readers of its
//! common value shapes.

use std::path::PathBuf;

use nalgebra::Vector3;
use serde::Deserialize;

use super::{ScenarioError, disturbance};
use crate::navigation::PerMode;
use crate::robot::model::NQ;
use crate::validate::{FieldError, finite_all};

/// A whole scenario file; a section absent from it is empty or has its defaults where `serde(default)`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScenarioFile {
    pub(super) name: String,
    pub(super) description: String,
    pub(super) robot: RobotSection,
    pub(super) surface: SurfaceSection,
    #[serde(default)]
    pub(super) obstacles: Vec<ObstacleSection>,
    #[serde(default)]
    pub(super) bad_regions: Vec<BadRegionSection>,
    pub(super) force: ForceSection,
    pub(super) belt: BeltSection,
    pub(super) workspace: WorkspaceSection,
    pub(super) navigation: NavigationSection,
    pub(super) control: ControlSection,
    pub(super) targets: TargetsSection,
    pub(super) tracking: Option<TrackingSection>,
    pub(super) phases: PhasesSection,
    pub(super) convergence: ConvergenceSection,
    #[serde(default)]
    pub(super) sensors: disturbance::SensorsFile,
    #[serde(default)]
    pub(super) disturbances: disturbance::DisturbancesFile,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RobotSection {
    /// Robot file, relative to the scenario file; the embedded PUMA-560 when absent.
    pub(super) file: Option<PathBuf>,
    pub(super) base_position: [f64; 3],
    pub(super) base_rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SurfaceSection {
    pub(super) center: [f64; 3],
    pub(super) semi_axes: [f64; 3],
    pub(super) rpy: [f64; 3],
    pub(super) stiffness: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObstacleSection {
    pub(super) center: [f64; 3],
    pub(super) semi_axes: [f64; 3],
    pub(super) rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BadRegionSection {
    pub(super) center: [f64; 3],
    pub(super) radius: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ForceSection {
    pub(super) desired: f64,
    #[serde(default)]
    pub(super) profile: Vec<[f64; 2]>,
    pub(super) feedback_gain: Option<ForceGainFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ForceGainFile {
    pub(super) surface: f64,
    pub(super) tracking: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BeltSection {
    pub(super) delta: f64,
    pub(super) eps_e: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct WorkspaceSection {
    pub(super) center: [f64; 3],
    pub(super) radius: f64,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PerModeFile {
    pub(super) approach: f64,
    pub(super) surface: f64,
    pub(super) tracking: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ScalesSection {
    pub(super) obstacle: f64,
    pub(super) surface: f64,
    pub(super) bad_region: f64,
    pub(super) joint_limit: f64,
    pub(super) wrist: f64,
    pub(super) elbow: f64,
    pub(super) shoulder: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct NavigationSection {
    pub(super) kappa: PerModeFile,
    pub(super) gain: PerModeFile,
    pub(super) weight_orientation: f64,
    pub(super) weight_normal: f64,
    pub(super) epsilon: f64,
    pub(super) scales: ScalesSection,
    pub(super) joint_weight: Option<JointWeightSection>,
    pub(super) bad_region_margin_m: Option<f64>,
}

/// `navigation.joint_weight`: w_q,i of the joint term of γ_Φ and γ_B, one per joint (absent: zeros, the
/// paper's γ).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct JointWeightSection {
    pub(super) approach: Vec<f64>,
    pub(super) surface: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ControlSection {
    pub(super) c: PerModeFile,
    pub(super) rate_hz: f64,
    pub(super) substeps: usize,
    pub(super) speed_limit: Option<SpeedLimitFile>,
    pub(super) barrier: Option<bool>,
    pub(super) potential_weight: Option<f64>,
    pub(super) delay_s: Option<f64>,
    pub(super) torque_rate_limit_nm_s: Option<f64>,
    pub(super) observer_gain: Option<f64>,
    pub(super) estimate_gain: Option<f64>,
    pub(super) desired_force_feedforward: Option<bool>,
}

/// `control.speed_limit`: v of the speed-bounded fields of modes Φ and B, rad/s.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SpeedLimitFile {
    pub(super) approach: f64,
    pub(super) surface: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PoseSection {
    pub(super) position: [f64; 3],
    pub(super) rpy: Option<[f64; 3]>,
    pub(super) zyz: Option<[f64; 3]>,
}

/// `targets.start`: a pose p(0) (`position` with `rpy` or `zyz`), or the joint angles q(0) (`q`), not both.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StartSection {
    pub(super) position: Option<[f64; 3]>,
    pub(super) rpy: Option<[f64; 3]>,
    pub(super) zyz: Option<[f64; 3]>,
    pub(super) q: Option<[f64; NQ]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TargetsSection {
    pub(super) start: StartSection,
    pub(super) approach: PoseSection,
    pub(super) surface: PoseSection,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TrackingSection {
    pub(super) to: [f64; 3],
    pub(super) via: Option<[f64; 3]>,
    pub(super) duration_s: f64,
    pub(super) rpy: Option<[f64; 3]>,
    pub(super) zyz: Option<[f64; 3]>,
    pub(super) tolerance_m: f64,
    pub(super) exclusion_margin_m: f64,
    pub(super) rejoin_s: f64,
    pub(super) settle_s: f64,
    pub(super) slow_near_bad_regions: Option<SlowdownSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SlowdownSection {
    pub(super) speed: f64,
    pub(super) within_m: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PhasesSection {
    pub(super) approach_max_s: f64,
    pub(super) surface_max_s: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ConvergenceSection {
    pub(super) position_m: f64,
    pub(super) orientation_rad: f64,
    pub(super) force_n: f64,
    pub(super) hold_s: f64,
    pub(super) saddle_eps0: f64,
}

/// A point or vector of the file, every component finite.
pub(super) fn finite3(field: &str, v: [f64; 3]) -> Result<Vector3<f64>, ScenarioError> {
    finite_all(field, &v)?;
    Ok(Vector3::from(v))
}

/// One value per mode, each checked by `check` under its own TOML path (`navigation.gain.surface`).
pub(super) fn per_mode(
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
