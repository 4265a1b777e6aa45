//! What a closed-loop run records: one [`LogRecord`] per control period, the [`Summary`] of the run, and
//! the [`WorldGeometry`] the figures draw. Everything here is in the WORLD frame (the scenario's frame, the
//! paper's ellipsoid frame), not the robot's base frame: it is what a person reads and compares with the
//! paper's figures.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// The controller's mode during one control period (paper §V).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoggedMode {
    /// Mode Φ: approach the surface.
    Approach,
    /// Mode B: on the surface, towards p_d2.
    Surface,
    /// Tracking the reference on the surface.
    Tracking,
    /// A safe fallback (gravity compensation and damping) after an invalid measurement.
    Fault,
}

impl LoggedMode {
    /// A short name for tables, CSV files and legends.
    pub fn name(self) -> &'static str {
        match self {
            LoggedMode::Approach => "approach",
            LoggedMode::Surface => "surface",
            LoggedMode::Tracking => "tracking",
            LoggedMode::Fault => "fault",
        }
    }
}

/// One control period of a run, at its start (the state the controller measured) with the torque it chose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogRecord {
    /// Time, s.
    pub t: f64,
    /// The mode the controller was in.
    pub mode: LoggedMode,
    /// Joint angles, rad.
    pub q: [f64; 6],
    /// Joint rates, rad/s.
    pub qd: [f64; 6],
    /// Applied joint torques (after saturation), N·m.
    pub tau: [f64; 6],
    /// End-effector position, m (world frame).
    pub position: [f64; 3],
    /// End-effector orientation as roll, pitch, yaw, rad (world frame; R = Rz(yaw)·Ry(pitch)·Rx(roll)).
    pub rpy: [f64; 3],
    /// The position the controller steers to: p_d1, p_d2 or the tracking reference p_d(t), m (world frame).
    pub reference: [f64; 3],
    /// Whether the tracking reference is inside a bad region at this time (only meaningful while tracking).
    pub reference_in_bad_region: bool,
    /// Normal contact force the surface exerts on the end effector, N (≥ 0; 0 out of contact).
    pub normal_force: f64,
    /// The desired normal force F^d at this time, N.
    pub desired_force: f64,
    /// The Lyapunov function V = φ + ½‖q̇ − f‖² of the current mode.
    pub lyapunov: f64,
    /// The smallest clearance of any monitored pair over the physics steps of this period, m.
    pub min_clearance: f64,
}

/// The figures of merit of a run (written as `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Mode Φ.
    pub approach: ApproachSummary,
    /// Mode B.
    pub surface: SurfaceSummary,
    /// Tracking.
    pub tracking: TrackingSummary,
    /// The smallest clearance over every monitored pair and every physics step, m.
    pub min_clearance_m: f64,
    /// The pair that had it ("sphere 2 (link 3) – obstacle 1").
    pub min_clearance_pair: String,
    /// Physics steps with a negative clearance.
    pub collisions: u64,
    /// Control periods in mode Φ or B where V rose by more than the tolerance below.
    pub lyapunov_increases: u64,
    /// The tolerance on a rise of V over one control period, and why it is that.
    pub lyapunov_tolerance: f64,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the simulation loop, s.
    pub wall_time_s: f64,
    /// `sim_time_s / wall_time_s`.
    pub real_time_factor: f64,
}

/// Mode Φ's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ApproachSummary {
    /// When the controller switched from Φ to B, s (None if it never did).
    pub t_switch_s: Option<f64>,
    /// How many times it switched from Φ to B (the paper's scheme switches once).
    pub switches: u32,
}

/// Mode B's figures, at the end of the phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SurfaceSummary {
    /// When the B task converged (position and orientation within tolerance), s.
    pub t_converged_s: Option<f64>,
    /// ‖p − p_d2‖ at the end of the phase, m.
    pub final_position_error_m: f64,
    /// The rotation angle between R and R_d2 at the end of the phase, rad.
    pub final_orientation_error_rad: f64,
    /// The normal force at the end of the phase, N.
    pub final_normal_force_n: f64,
}

/// The tracking phase's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackingSummary {
    /// When tracking started, s (None if it never did).
    pub t_start_s: Option<f64>,
    /// The largest ‖p − p_d(t)‖ while the reference is outside every bad region (after the margin), m.
    pub max_error_outside_bad_regions_m: f64,
    /// The RMS of ‖p − p_d(t)‖ over the whole tracking phase, m.
    pub rms_error_m: f64,
    /// The RMS of (normal force − F^d) while tracking, N.
    pub normal_force_rms_error_n: f64,
    /// The smallest distance from the end effector to a bad region while tracking, m (> 0: it stayed out).
    pub min_bad_region_clearance_m: f64,
}

/// An ellipsoid to draw: centre, semi-axes, orientation (local → world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawnEllipsoid {
    /// Centre, m.
    pub center: Vector3<f64>,
    /// Semi-axes, m.
    pub axes: Vector3<f64>,
    /// Orientation, local → world.
    pub rotation: Matrix3<f64>,
}

/// The scene as the figures draw it, in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldGeometry {
    /// The surface of interest.
    pub surface: DrawnEllipsoid,
    /// Workspace obstacles.
    pub obstacles: Vec<DrawnEllipsoid>,
    /// Bad regions: centre and radius, m.
    pub bad_regions: Vec<(Vector3<f64>, f64)>,
    /// The tracking tolerance ε, m (the band of the tracking-error figure).
    pub epsilon: f64,
}
