//! What a closed-loop run records: one [`LogRecord`] per control period, the [`Summary`] of the run, and
//! the [`WorldGeometry`] the figures draw. Everything here is in the WORLD frame (the scenario's frame, the
//! paper's ellipsoid frame), not the robot's base frame: it is what a person reads and compares with the
//! paper's figures.

use serde::Serialize;

pub use crate::control::{FaultSet, LoggedMode};
pub use crate::scenario::{DrawnEllipsoid, WorldGeometry};

/// One control period of a run, at its start (the state the plant was in and the controller measured) with
/// the torque it chose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogRecord {
    /// Time, s.
    pub t: f64,
    /// The mode the controller was in.
    pub mode: LoggedMode,
    /// Joint angles, rad: the plant's (the controller measured them with the scenario's noise or faults).
    pub q: [f64; 6],
    /// Joint rates, rad/s: the plant's.
    pub qd: [f64; 6],
    /// Joint torques the plant applied, N·m: the controller's (saturated at `tau_max`), clipped again by an
    /// actuator limit of a torque-limit fault.
    pub tau: [f64; 6],
    /// The faults of this period (empty in a run without faults).
    pub faults: FaultSet,
    /// End-effector position, m (world frame): the plant's, not the one the controller measured.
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
    /// The robot that ran and the code that computed it.
    pub robot: RobotRun,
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
    /// Control periods in mode Φ or B where V rose by more than the tolerance below (periods with a fault
    /// that changed the torque, the safe torque or an actuator limit, are not judged).
    pub lyapunov_increases: u64,
    /// The tolerance on a rise of V over one control period, and why it is that.
    pub lyapunov_tolerance: f64,
    /// The faults of the run.
    pub faults: FaultSummary,
    /// What the drives saw and the bad regions' entries.
    pub real_loop: LoopSummary,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the simulation loop, s.
    pub wall_time_s: f64,
    /// `sim_time_s / wall_time_s`.
    pub real_time_factor: f64,
}

/// The robot of a run: its name, its file and which code computed the controller's and the plant's terms.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RobotRun {
    /// The robot file's `name`.
    pub name: String,
    /// The robot file as the scenario read it (`robot.file` resolved against the scenario's folder, or the
    /// embedded PUMA-560's).
    pub file: String,
    /// The 64-bit FNV-1a hash of that file (hex), the one the generated code was built from.
    pub file_fnv1a64: String,
    /// The controller's functions, by their Rust type (`Ur5`: the generated `ur5_*` functions).
    pub controller: String,
    /// The plant's model, by its Rust type (`GeneratedModel<Ur5, 6, 172>`: the generated `ur5_*` dynamics;
    /// `SerialArm<6>`: the hand-written model of a scenario's `model_error`).
    pub plant: String,
}

impl RobotRun {
    /// The run of `robot` (read from `file`) with the control functions `F` on the plant model `D`.
    pub fn of<F, D>(robot: &crate::robot::Robot, file: &str) -> RobotRun {
        RobotRun {
            name: robot.name.clone(),
            file: file.to_owned(),
            file_fnv1a64: format!("{:016x}", robot.file_fnv1a64),
            controller: short_type_name(std::any::type_name::<F>()),
            plant: short_type_name(std::any::type_name::<D>()),
        }
    }
}

/// A type's name without its module paths: `a::B<c::D, 6>` → `B<D, 6>`.
fn short_type_name(full: &str) -> String {
    let mut out = String::with_capacity(full.len());
    let mut word = String::new();
    for c in full.chars() {
        if c.is_alphanumeric() || c == '_' || c == ':' {
            word.push(c);
        } else {
            out.push_str(word.rsplit("::").next().unwrap_or(""));
            word.clear();
            out.push(c);
        }
    }
    out.push_str(word.rsplit("::").next().unwrap_or(""));
    out
}

/// What the drives of a run saw, and whether the tool entered a bad region (checked at every period's
/// start; the monitor's collisions count every physics step).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct LoopSummary {
    /// Control periods whose torque the law shortened to tau_max.
    pub saturated_periods: u64,
    /// Control periods whose torque change the torque-rate limit shortened.
    pub rate_limited_periods: u64,
    /// The largest |τ_i(k+1) − τ_i(k)|·rate of the applied torque over the joints and periods, N·m/s.
    pub max_torque_rate_nm_s: f64,
    /// Periods that started with the end effector inside a bad region.
    pub bad_region_periods: u64,
    /// Runs of such periods: how often the tool entered one.
    pub bad_region_entries: u64,
}

/// What the faults of a run did (`crate::control`, "Faults").
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct FaultSummary {
    /// Control periods with any fault.
    pub periods: u64,
    /// Of those, periods in which the controller applied the safe torque ([`LoggedMode::Fault`]).
    pub safe_torque_periods: u64,
    /// Runs of consecutive periods with a fault.
    pub episodes: u64,
    /// Every kind seen.
    pub kinds: FaultSet,
    /// The start of the first fault, s (None without faults).
    pub first_s: Option<f64>,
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
    /// The RMS of (normal force − F^d) over the periods where the position error is judged too (the
    /// reference outside every bad region, after the margin and the rejoin time), N.
    pub normal_force_rms_error_outside_bad_regions_n: f64,
    /// The smallest distance from the end effector to a bad region while tracking, m (> 0: it stayed out).
    pub min_bad_region_clearance_m: f64,
}

#[cfg(test)]
mod tests {
    use super::short_type_name;

    #[test]
    fn a_type_name_loses_its_module_paths_and_keeps_its_arguments() {
        assert_eq!(
            short_type_name("surfnav::plant::GeneratedModel<surfnav_generated::Ur5, 6, 172>"),
            "GeneratedModel<Ur5, 6, 172>"
        );
        assert_eq!(short_type_name("surfnav_generated::Ur10"), "Ur10");
        assert_eq!(short_type_name("Plain"), "Plain");
    }
}
