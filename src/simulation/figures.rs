//! The running figures of a run, period by period, and the [`Summary`] assembled from them at its end.

use nalgebra::Matrix3;

use super::LYAPUNOV_TOLERANCE;
use super::period::Period;
use crate::control::Events;
use crate::plant::monitor::CollisionMonitor;
use crate::robot::model::NQ;
use crate::scenario::{Scenario, angle_between};
use crate::simulation::log::{
    ApproachSummary, FaultSet, FaultSummary, LoggedMode, LoopSummary, RobotRun, Summary,
    SurfaceSummary, TrackingSummary,
};

/// Running figures of the tracking phase.
#[derive(Debug)]
struct TrackingFigures {
    periods: u64,
    squared_error: f64,
    squared_force_error: f64,
    /// Periods and the sum of squared force errors where the position error is judged too.
    periods_judged: u64,
    squared_force_error_judged: f64,
    max_error_judged: f64,
    min_region_clearance: f64,
    /// The last time the reference was within the exclusion margin of a bad region.
    last_near_region: Option<f64>,
}

impl TrackingFigures {
    /// No tracking period yet.
    fn new() -> Self {
        TrackingFigures {
            periods: 0,
            squared_error: 0.0,
            squared_force_error: 0.0,
            periods_judged: 0,
            squared_force_error_judged: 0.0,
            max_error_judged: 0.0,
            min_region_clearance: f64::INFINITY,
            last_near_region: None,
        }
    }

    /// Adds the tracking period `p` of `scenario`.
    fn add(&mut self, scenario: &Scenario, p: &Period) {
        let tracking = scenario.tracking.as_ref();
        let error = (p.position - p.reference).norm();
        self.periods += 1;
        self.squared_error += error * error;
        let force_error = p.normal_force - p.status.desired_force;
        self.squared_force_error += force_error * force_error;
        let margin = tracking.map_or(0.0, |tr| tr.exclusion_margin);
        if p.status.reference_bad_region_distance < margin {
            self.last_near_region = Some(p.t);
        }
        // The error is judged only once the reference has been out of every bad region's margin for the rejoin
        // time: near one the arm leaves the reference on purpose.
        let rejoin = tracking.map_or(0.0, |tr| tr.rejoin);
        if self.last_near_region.is_none_or(|last| p.t - last > rejoin) {
            self.max_error_judged = self.max_error_judged.max(error);
            self.periods_judged += 1;
            self.squared_force_error_judged += force_error * force_error;
        }
        let clearance = scenario
            .bad_regions
            .iter()
            .map(|b| b.distance(&p.position_base))
            .fold(f64::INFINITY, f64::min);
        self.min_region_clearance = self.min_region_clearance.min(clearance);
    }

    /// The tracking phase's summary, the phase having started at `t_start_s`.
    fn summary(&self, t_start_s: Option<f64>) -> TrackingSummary {
        // Without tracking periods every tracking figure is NaN (no value), not 0.
        let tracked = |value: f64| if self.periods > 0 { value } else { f64::NAN };
        let per_period = |sum: f64| tracked((sum / self.periods as f64).sqrt());
        TrackingSummary {
            t_start_s,
            max_error_outside_bad_regions_m: tracked(self.max_error_judged),
            rms_error_m: per_period(self.squared_error),
            normal_force_rms_error_n: per_period(self.squared_force_error),
            normal_force_rms_error_outside_bad_regions_n: if self.periods_judged > 0 {
                (self.squared_force_error_judged / self.periods_judged as f64).sqrt()
            } else {
                f64::NAN
            },
            min_bad_region_clearance_m: tracked(self.min_region_clearance),
        }
    }
}

/// The running figures of the real loop: what the drives saw and how close the tool came to a bad region.
#[derive(Debug, Default)]
struct LoopFigures {
    saturated_periods: u64,
    rate_limited_periods: u64,
    /// The last period's applied torque and the largest |Δτ_i|/Δt so far.
    last_torque: Option<nalgebra::SVector<f64, NQ>>,
    max_torque_rate: f64,
    /// Periods that started with the end effector inside a bad region, and the runs of them.
    bad_region_periods: u64,
    bad_region_entries: u64,
    inside: bool,
}

impl LoopFigures {
    fn add(&mut self, scenario: &Scenario, p: &Period) {
        self.saturated_periods += u64::from(p.status.saturated);
        self.rate_limited_periods += u64::from(p.status.rate_limited);
        if let Some(last) = self.last_torque {
            let rate = (p.applied - last).amax() * scenario.control.rate_hz;
            self.max_torque_rate = self.max_torque_rate.max(rate);
        }
        self.last_torque = Some(p.applied);
        let inside = scenario
            .bad_regions
            .iter()
            .any(|b| b.distance(&p.position_base) < 0.0);
        if inside {
            self.bad_region_periods += 1;
            self.bad_region_entries += u64::from(!self.inside);
        }
        self.inside = inside;
    }

    fn summary(&self) -> LoopSummary {
        LoopSummary {
            saturated_periods: self.saturated_periods,
            rate_limited_periods: self.rate_limited_periods,
            max_torque_rate_nm_s: self.max_torque_rate,
            bad_region_periods: self.bad_region_periods,
            bad_region_entries: self.bad_region_entries,
        }
    }
}

/// The running figures of the whole run.
#[derive(Debug)]
pub(super) struct Figures {
    /// R_d2 in the world frame.
    r_d2_world: Matrix3<f64>,
    /// The last period of mode B: its position error, m, orientation error, rad, and normal force, N (NaN
    /// without one).
    end_of_surface: (f64, f64, f64),
    tracking: TrackingFigures,
    faults: FaultSummary,
    /// Whether the last period had a fault (an episode goes on while periods with faults follow).
    in_fault: bool,
    real_loop: LoopFigures,
}

impl Figures {
    /// No period yet of a run of `scenario`.
    pub(super) fn new(scenario: &Scenario) -> Self {
        Figures {
            r_d2_world: scenario.rotation_to_world(&scenario.surface_target.rotation),
            end_of_surface: (f64::NAN, f64::NAN, f64::NAN),
            tracking: TrackingFigures::new(),
            faults: FaultSummary::default(),
            in_fault: false,
            real_loop: LoopFigures::default(),
        }
    }

    /// Whether the last period counted had a fault.
    pub(super) fn in_fault(&self) -> bool {
        self.in_fault
    }

    /// Counts the faults `period_faults` of the period starting at `t`, in which the controller's mode was
    /// `mode`.
    pub(super) fn count_faults(&mut self, t: f64, period_faults: FaultSet, mode: LoggedMode) {
        let faults = &mut self.faults;
        if !period_faults.is_empty() {
            faults.periods += 1;
            faults.kinds |= period_faults;
            faults.first_s.get_or_insert(t);
            if !self.in_fault {
                faults.episodes += 1;
            }
            if mode == LoggedMode::Fault {
                faults.safe_torque_periods += 1;
            }
        }
        self.in_fault = !period_faults.is_empty();
    }

    /// Adds the period `p` of `scenario` to the figures of its mode.
    pub(super) fn add(&mut self, scenario: &Scenario, p: &Period) {
        self.real_loop.add(scenario, p);
        match p.status.mode {
            LoggedMode::Surface => {
                // p_d2 as the controller steered to it: the file's, moved along N by the force loop.
                self.end_of_surface = (
                    (p.position - p.reference).norm(),
                    angle_between(&p.rotation, &self.r_d2_world),
                    p.normal_force,
                );
            }
            LoggedMode::Tracking => self.tracking.add(scenario, p),
            LoggedMode::Approach | LoggedMode::Fault => {}
        }
    }

    /// The run's summary: these figures with the controller's `events`, the `monitor`'s minima and
    /// collisions, the Lyapunov check's count, the simulated time and the loop's wall time, s.
    pub(super) fn summary(
        self,
        robot: RobotRun,
        events: &Events,
        monitor: &CollisionMonitor<NQ>,
        lyapunov_increases: u64,
        sim_time_s: f64,
        wall_time_s: f64,
    ) -> Summary {
        let (min_clearance_pair, min_clearance_m) = monitor
            .global_minimum()
            .map_or((String::from("none"), f64::INFINITY), |(pair, m)| {
                (pair.to_string(), m.clearance)
            });
        Summary {
            robot,
            approach: ApproachSummary {
                t_switch_s: events.first_switch,
                switches: events.switches,
            },
            surface: SurfaceSummary {
                t_converged_s: events.surface_converged,
                final_position_error_m: self.end_of_surface.0,
                final_orientation_error_rad: self.end_of_surface.1,
                final_normal_force_n: self.end_of_surface.2,
            },
            tracking: self.tracking.summary(events.tracking_start),
            min_clearance_m,
            min_clearance_pair,
            collisions: monitor.collisions(),
            lyapunov_increases,
            lyapunov_tolerance: LYAPUNOV_TOLERANCE,
            faults: self.faults,
            real_loop: self.real_loop.summary(),
            sim_time_s,
            wall_time_s,
            real_time_factor: sim_time_s / wall_time_s,
        }
    }
}
