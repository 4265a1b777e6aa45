//! One row of a sweep: the [`StartResult`] of a start, run or not.

use super::*;
use crate::robot::model::NQ;
use crate::scenario::{Scenario, rpy_of};
use crate::simulation;
use nalgebra::Vector3;
use std::time::Instant;

/// What one start of a sweep gave. Values a start did not get (one not run, a phase that never happened)
/// are NaN here and empty in `sweep.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct StartResult {
    /// The start.
    pub id: StartId,
    /// Draws of q(0) until one was accepted.
    pub start_draws: u32,
    /// Draws of p_d2 until one was accepted (0 without random targets).
    pub target_draws: u32,
    /// q(0), rad.
    pub q0: [f64; NQ],
    /// p(0), m (world frame).
    pub start_position: [f64; 3],
    /// p_d2, m (world frame).
    pub surface_target: [f64; 3],
    /// R_d2 as roll, pitch, yaw, rad (world frame).
    pub surface_target_rpy: [f64; 3],
    /// The singularity cell of q(0) (`None` without a q(0)).
    pub cell: Option<SingularityCell>,
    /// The singularity cell of the branch at p_d2 the scenario chose (`None` without a p_d2).
    pub target_cell: Option<SingularityCell>,
    /// How it ended.
    pub outcome: Outcome,
    /// Why it did not complete ([`Cause::of`]); `None` if it did.
    pub cause: Option<Cause>,
    /// The first switch Φ → B, s.
    pub t_switch_s: Option<f64>,
    /// When mode B converged, s: the time to converge.
    pub t_converged_s: Option<f64>,
    /// When tracking started, s.
    pub t_tracking_start_s: Option<f64>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Switches Φ → B.
    pub switches: u32,
    /// ‖p − p_d2‖ at the end of mode B, m.
    pub final_position_error_m: f64,
    /// Rotation angle to R_d2 at the end of mode B, rad.
    pub final_orientation_error_rad: f64,
    /// Normal force at the end of mode B, N.
    pub final_normal_force_n: f64,
    /// The largest tracking error outside the bad regions' margins, m (NaN without tracking periods).
    pub tracking_max_error_m: f64,
    /// The smallest clearance of any monitored pair over the run, m.
    pub min_clearance_m: f64,
    /// The pair that had it.
    pub min_clearance_pair: String,
    /// Signed distance of the end effector to the surface g at the end of the run, m (negative: pressed
    /// in): how far a start that never reached the belt got.
    pub end_surface_distance_m: f64,
    /// The largest joint speed |q̇ᵢ| at the end of the run, rad/s: about 0 for a run that ended at rest (an
    /// equilibrium, or a joint held at its limit), larger for one that was still on its way.
    pub end_joint_speed_rad_s: f64,
    /// The joint closest to one of its limits at the end of the run (1-based; 0 without a run) and its
    /// distance to it, rad: a run held at rest with a margin near 0 is held by that joint's limit factor.
    pub end_limit_joint: usize,
    /// See [`end_limit_joint`](Self::end_limit_joint).
    pub end_limit_margin_rad: f64,
    /// Physics steps with a negative clearance.
    pub collisions: u64,
    /// Control periods of modes Φ and B where V rose beyond the simulation's tolerance.
    pub lyapunov_increases: u64,
    /// Control periods with saturated torque ([`saturated`]).
    pub saturated_periods: u64,
    /// The share of the periods of the last [`SATURATION_WINDOW_S`] with saturated torque.
    pub end_saturated_share: f64,
    /// Control periods mode B waited after converging because the state was in the saddle test's P₁.
    pub p1_waits: u64,
    /// The simulation's error ([`Outcome::Error`]), or why a start was not run.
    pub error: Option<String>,
    /// Wall time of the run, s (not in `sweep.csv`, which is the same on every machine).
    pub wall_time_s: f64,
}

impl StartResult {
    /// Whether the start ran and failed the task (every outcome but [`Outcome::Completed`] and the
    /// three refusals, which are no failure of the controller).
    pub fn failed(&self) -> bool {
        self.outcome.ran() && self.outcome != Outcome::Completed
    }

    /// A start with nothing recorded yet: no q(0), no run (outcome `outcome`).
    pub(super) fn blank(id: StartId, outcome: Outcome) -> StartResult {
        StartResult {
            id,
            start_draws: 0,
            target_draws: 0,
            q0: [f64::NAN; NQ],
            start_position: [f64::NAN; 3],
            surface_target: [f64::NAN; 3],
            surface_target_rpy: [f64::NAN; 3],
            cell: None,
            target_cell: None,
            outcome,
            cause: None,
            t_switch_s: None,
            t_converged_s: None,
            t_tracking_start_s: None,
            sim_time_s: 0.0,
            switches: 0,
            final_position_error_m: f64::NAN,
            final_orientation_error_rad: f64::NAN,
            final_normal_force_n: f64::NAN,
            tracking_max_error_m: f64::NAN,
            min_clearance_m: f64::NAN,
            min_clearance_pair: String::new(),
            end_surface_distance_m: f64::NAN,
            end_joint_speed_rad_s: f64::NAN,
            end_limit_joint: 0,
            end_limit_margin_rad: f64::NAN,
            collisions: 0,
            lyapunov_increases: 0,
            saturated_periods: 0,
            end_saturated_share: f64::NAN,
            p1_waits: 0,
            error: None,
            wall_time_s: 0.0,
        }
    }

    /// The row of a start not run, of the sweep of `scenario` (module documentation): q(0), p(0) and its
    /// cell if it had one, the scenario's p_d2 unless the targets were random (none was accepted then).
    pub fn unrun(scenario: &Scenario, start: &UnrunStart, random_targets: bool) -> StartResult {
        let mut result = StartResult::blank(start.id, start.outcome);
        result.start_draws = start.start_draws;
        result.target_draws = start.target_draws;
        if let Some(q) = &start.q0 {
            result.q0 = (*q).into();
            let p = scenario.arm.end_effector(q).translation.vector;
            result.start_position = scenario.point_to_world(&p).into();
            result.cell = Some(SingularityCell::of(&scenario.arm, q));
        }
        if !random_targets {
            let s = scenario;
            result.surface_target = s.point_to_world(&s.surface_target.position).into();
            result.surface_target_rpy = rpy_of(&s.rotation_to_world(&s.surface_target.rotation));
            result.target_cell = Some(SingularityCell::of(&s.arm, &s.q_surface_target.q));
        }
        result.cause = Cause::of(&result);
        result.error = Some(start.message.clone());
        result
    }

    /// Runs the drawn start and records what it gave.
    pub fn of(drawn: &DrawnStart) -> StartResult {
        let started = Instant::now();
        let run = simulation::run(&drawn.scenario).map_err(|error| error.to_string());
        StartResult::of_run(drawn, run, started.elapsed().as_secs_f64())
    }

    /// The row of the drawn start from `run`, its run on some plant (the library's own, or an outside
    /// one's through [`simulation::ExternalLoop`]) or why it could not be made, which took `wall_time_s`.
    pub fn of_run(
        drawn: &DrawnStart,
        run: Result<simulation::Run, String>,
        wall_time_s: f64,
    ) -> StartResult {
        let s = &drawn.scenario;
        let world = |p: &Vector3<f64>| -> [f64; 3] { s.point_to_world(p).into() };
        let mut result = StartResult::blank(drawn.id, Outcome::Error);
        result.start_draws = drawn.start_draws;
        result.target_draws = drawn.target_draws;
        result.q0 = s.q0.q.into();
        result.start_position = world(&s.start.position);
        result.surface_target = world(&s.surface_target.position);
        result.surface_target_rpy = rpy_of(&s.rotation_to_world(&s.surface_target.rotation));
        result.cell = Some(SingularityCell::of(&s.arm, &s.q0.q));
        result.target_cell = Some(SingularityCell::of(&s.arm, &s.q_surface_target.q));
        match run {
            Ok(run) => {
                let m = &run.summary;
                result.outcome = Outcome::of(s, &run);
                result.t_switch_s = run.events.first_switch;
                result.t_converged_s = run.events.surface_converged;
                result.t_tracking_start_s = run.events.tracking_start;
                result.sim_time_s = m.sim_time_s;
                result.switches = m.approach.switches;
                result.final_position_error_m = m.surface.final_position_error_m;
                result.final_orientation_error_rad = m.surface.final_orientation_error_rad;
                result.final_normal_force_n = m.surface.final_normal_force_n;
                result.tracking_max_error_m = m.tracking.max_error_outside_bad_regions_m;
                result.min_clearance_m = m.min_clearance_m;
                result.min_clearance_pair.clone_from(&m.min_clearance_pair);
                result.collisions = m.collisions;
                result.lyapunov_increases = m.lyapunov_increases;
                result.p1_waits = run.events.p1_waits;
                let limits = s.arm.limits();
                (result.saturated_periods, result.end_saturated_share) =
                    saturation(&run.records, &limits.tau_max, SATURATION_WINDOW_S);
                if let Some(last) = run.records.last() {
                    let p = s.point_to_base(&Vector3::from(last.position));
                    result.end_surface_distance_m = s.surface.foot_point(&p).signed_distance;
                    result.end_joint_speed_rad_s = last.qd.iter().fold(0.0, |m, v| m.max(v.abs()));
                    let margin =
                        |i: usize| (last.q[i] - limits.q_min[i]).min(limits.q_max[i] - last.q[i]);
                    if let Some(i) = (0..NQ).min_by(|&a, &b| margin(a).total_cmp(&margin(b))) {
                        result.end_limit_joint = i + 1;
                        result.end_limit_margin_rad = margin(i);
                    }
                }
            }
            Err(error) => result.error = Some(error),
        }
        result.cause = Cause::of(&result);
        result.wall_time_s = wall_time_s;
        result
    }
}
