//! What became of a start: its singularity cell, its [`Outcome`] and the [`Cause`] of a failure.

use super::*;
use crate::robot::model::NQ;
use crate::scenario::Scenario;
use crate::simulation::Run;
use crate::simulation::log::{FaultSet, LogRecord};

use serde::Serialize;
use std::fmt;

/// How a start ended: first the three ways a start is recorded without running (not failures of the
/// controller, and not counted in the completion rates), then the runs' in the order a run gets through its
/// task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// No q(0) was accepted within [`MAX_START_DRAWS`] draws.
    StartRefused,
    /// No p_d2 was accepted within [`MAX_TARGET_DRAWS`] draws (random targets).
    TargetRefused,
    /// q(0) was drawn, but p_d2 has no usable solution in its singularity cell ([`refusal`]): refused
    /// before it moves.
    Refused,
    /// The simulation stopped with an error (the plant diverged): no figures beyond that point.
    Error,
    /// Some physics step had a negative clearance (whatever the task did).
    Collision,
    /// Mode Φ never reached the belt within its phase limit.
    NoContact,
    /// Mode B started but did not converge within its phase limit.
    NotConverged,
    /// Mode B converged, but the task did not run to its end (tracking not started or not finished).
    Incomplete,
    /// The task ran to its end: tracking over and settled, or (without tracking) mode B converged for its
    /// hold time.
    Completed,
}

impl Outcome {
    /// Every outcome: the starts not run, then the runs worst first.
    pub const ALL: [Outcome; 9] = [
        Outcome::StartRefused,
        Outcome::TargetRefused,
        Outcome::Refused,
        Outcome::Error,
        Outcome::Collision,
        Outcome::NoContact,
        Outcome::NotConverged,
        Outcome::Incomplete,
        Outcome::Completed,
    ];

    /// The name in tables and in `sweep.csv`.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::StartRefused => "start-refused",
            Outcome::TargetRefused => "target-refused",
            Outcome::Refused => "refused",
            Outcome::Error => "error",
            Outcome::Collision => "collision",
            Outcome::NoContact => "no-contact",
            Outcome::NotConverged => "not-converged",
            Outcome::Incomplete => "incomplete",
            Outcome::Completed => "completed",
        }
    }

    /// Whether the start ran (every outcome but the three refusals): the runnable starts, the
    /// denominator of the completion rates.
    pub fn ran(self) -> bool {
        !matches!(
            self,
            Outcome::StartRefused | Outcome::TargetRefused | Outcome::Refused
        )
    }

    /// The outcome of `run` of `scenario`. "Completed" is the test the simulation's loop ends on
    /// ([`crate::control::Controller::done`]) applied to the run's events and end time.
    pub fn of(scenario: &Scenario, run: &Run) -> Outcome {
        let events = &run.events;
        let completed = match (&scenario.tracking, events.tracking_start) {
            (Some(tr), Some(start)) => {
                run.summary.sim_time_s - start >= tr.trajectory.duration() + tr.settle
            }
            (None, _) => events.surface_done.is_some(),
            (Some(_), None) => false,
        };
        if run.summary.collisions > 0 {
            Outcome::Collision
        } else if completed {
            Outcome::Completed
        } else if events.surface_converged.is_some() {
            Outcome::Incomplete
        } else if events.first_switch.is_some() {
            Outcome::NotConverged
        } else {
            Outcome::NoContact
        }
    }
}

/// Why `run` of `scenario` failed, in one line, or `None` for a run that completed its task
/// ([`Outcome::Completed`]) without a collision and ended with no fault in force: what `surfnav run`'s exit
/// status 1 reports. A collision comes first, then a fault still in force at the end (one that never cleared:
/// the controller ended on the safe torque or a held reading), then the task's [`Outcome`].
pub fn failure(scenario: &Scenario, run: &Run) -> Option<String> {
    let summary = &run.summary;
    if summary.collisions > 0 {
        return Some(format!(
            "{} physics steps collided (smallest clearance {:.2} mm, {})",
            summary.collisions,
            summary.min_clearance_m * 1e3,
            summary.min_clearance_pair
        ));
    }
    if let Some(last) = run.records.last().filter(|r| !r.faults.is_empty()) {
        let kinds: Vec<&str> = last.faults.names().collect();
        let began = summary
            .faults
            .first_s
            .map_or_else(String::new, |t| format!(", the first began at {t:.3} s"));
        return Some(format!(
            "a fault ({}) was still in force at the end, t = {:.3} s ({} periods on the safe torque{began})",
            kinds.join(", "),
            last.t,
            summary.faults.safe_torque_periods
        ));
    }
    match Outcome::of(scenario, run) {
        Outcome::Completed => None,
        Outcome::NoContact => Some("mode Φ never reached the belt within its phase limit".into()),
        Outcome::NotConverged => Some("mode B did not converge within its phase limit".into()),
        Outcome::Incomplete => Some(match (&scenario.tracking, run.events.tracking_start) {
            (Some(_), None) => "mode B converged but tracking never started".into(),
            _ => "the task did not run to its end (tracking not finished and settled)".into(),
        }),
        other => Some(format!("the run ended as {other}")),
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The share of the periods of a run's last [`SATURATION_WINDOW_S`] with saturated torque from which a
/// failure counts as [`Cause::TorqueSaturation`]: a fifth of the time, far more than the isolated periods
/// of a hard start, and the law's guarantees assume unbounded torque.
pub const SATURATION_SHARE: f64 = 0.2;

/// The end of a run over which [`SATURATION_SHARE`] is judged, s.
pub const SATURATION_WINDOW_S: f64 = 1.0;

/// How close to a joint limit (rad) a run that ended at rest must be for [`Cause::JointLimitEquilibrium`]:
/// about 6°, where the limit factor of φ (scale 0.5 in the paper's scenario) is well below 1.
pub const LIMIT_MARGIN: f64 = 0.1;

/// Why a start did not complete, from what its run recorded ([`Cause::of`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Cause {
    /// Not run: no acceptable q(0) ([`Outcome::StartRefused`]).
    StartRefused,
    /// Not run: no acceptable p_d2 ([`Outcome::TargetRefused`]).
    TargetRefused,
    /// Not run: p_d2 unreachable in q(0)'s cell ([`Outcome::Refused`]).
    Refused,
    /// The simulation stopped with an error.
    Error,
    /// A physics step had a negative clearance.
    Collision,
    /// Mode B converged but tracking never started: the state stayed in the saddle test's P₁.
    Saddle,
    /// The torque was saturated for at least [`SATURATION_SHARE`] of the last [`SATURATION_WINDOW_S`].
    TorqueSaturation,
    /// Ended at rest with a joint within [`LIMIT_MARGIN`] of its limit: held by the limit factor.
    JointLimitEquilibrium,
    /// Ended at rest away from every joint limit: a spurious equilibrium of φ.
    NoProgress,
    /// The phase limit stopped the run while the joints still moved.
    StillMoving,
}

impl Cause {
    /// Every cause: those of the starts not run, then those of the runs.
    pub const ALL: [Cause; 10] = [
        Cause::StartRefused,
        Cause::TargetRefused,
        Cause::Refused,
        Cause::Error,
        Cause::Collision,
        Cause::Saddle,
        Cause::TorqueSaturation,
        Cause::JointLimitEquilibrium,
        Cause::NoProgress,
        Cause::StillMoving,
    ];

    /// The name in tables, `sweep.csv` and `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Cause::StartRefused => "start-refused",
            Cause::TargetRefused => "target-refused",
            Cause::Refused => "refused",
            Cause::Error => "error",
            Cause::Collision => "collision",
            Cause::Saddle => "saddle",
            Cause::TorqueSaturation => "torque-saturation",
            Cause::JointLimitEquilibrium => "joint-limit-equilibrium",
            Cause::NoProgress => "no-progress",
            Cause::StillMoving => "still-moving",
        }
    }

    /// Why `start` did not complete; `None` if it did. The first rule that holds:
    /// 1. a start not run: its outcome (`start-refused`, `target-refused`, `refused`);
    /// 2. a simulation error: `error`; a collision: `collision` (whatever else happened);
    /// 3. mode B converged, tracking never started and the controller waited in P₁
    ///    ([`StartResult::p1_waits`] > 0): `saddle`;
    /// 4. saturated torque in at least [`SATURATION_SHARE`] of the periods of the last
    ///    [`SATURATION_WINDOW_S`] ([`StartResult::end_saturated_share`]): `torque-saturation`;
    /// 5. at rest at the end (every |q̇ᵢ| < [`AT_REST`]): `joint-limit-equilibrium` if a joint is within
    ///    [`LIMIT_MARGIN`] of a limit, else `no-progress`;
    /// 6. otherwise `still-moving`.
    pub fn of(start: &StartResult) -> Option<Cause> {
        Some(match start.outcome {
            Outcome::Completed => return None,
            Outcome::StartRefused => Cause::StartRefused,
            Outcome::TargetRefused => Cause::TargetRefused,
            Outcome::Refused => Cause::Refused,
            Outcome::Error => Cause::Error,
            Outcome::Collision => Cause::Collision,
            Outcome::Incomplete if start.t_tracking_start_s.is_none() && start.p1_waits > 0 => {
                Cause::Saddle
            }
            _ if start.end_saturated_share >= SATURATION_SHARE => Cause::TorqueSaturation,
            _ if start.end_joint_speed_rad_s < AT_REST => {
                if start.end_limit_margin_rad < LIMIT_MARGIN {
                    Cause::JointLimitEquilibrium
                } else {
                    Cause::NoProgress
                }
            }
            _ => Cause::StillMoving,
        })
    }
}

impl fmt::Display for Cause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Whether the torque of `record` was saturated: some joint at its `tau_max` (the controller clips there,
/// so the logged torque is exactly ±tau_max), or clipped below it by an actuator's torque-limit fault.
pub fn saturated(record: &LogRecord, tau_max: &[f64; NQ]) -> bool {
    record.faults.contains(FaultSet::TORQUE_LIMIT)
        || record.tau.iter().zip(tau_max).any(|(t, m)| t.abs() >= *m)
}

/// The periods of `records` with saturated torque ([`saturated`]), and their share of the periods in the
/// last `window` s of the run (NaN without records).
pub fn saturation(records: &[LogRecord], tau_max: &[f64; NQ], window: f64) -> (u64, f64) {
    let total = records.iter().filter(|r| saturated(r, tau_max)).count() as u64;
    let Some(last) = records.last() else {
        return (0, f64::NAN);
    };
    let end: Vec<&LogRecord> = records.iter().filter(|r| r.t >= last.t - window).collect();
    let share =
        end.iter().filter(|r| saturated(r, tau_max)).count() as f64 / end.len().max(1) as f64;
    (total, share)
}
