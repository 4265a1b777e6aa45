//! `[control]`, `[phases]` and `[convergence]`: the controller's rates, c and speed limits, the phases'
//! time limits, and when mode B has converged.

use super::file::{ControlSection, ConvergenceSection, PhasesSection, per_mode};
use super::{
    Control, Convergence, DEFAULT_TORQUE_RATE_LIMIT, MAX_PHYSICS_STEPS, PROGRESS_CAP,
    ScenarioError, Tracking, invalid, run_horizon,
};
use crate::control::LoopConfig;
use crate::navigation::PerMode;
use crate::validate::{non_negative, positive};

/// The checked `[control]`, `[phases]` and `[convergence]` of a run with `tracking`.
pub(super) fn read(
    c: &ControlSection,
    phases: &PhasesSection,
    cv: &ConvergenceSection,
    tracking: Option<&Tracking>,
) -> Result<(Control, Convergence), ScenarioError> {
    let control = control(c, phases)?;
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
    check_physics_steps(&control, tracking)?;
    Ok((control, convergence))
}

/// `[control]` and `[phases]`: rates, c, limits and λ > 0, at least one substep; no speed limit is ∞.
fn control(c: &ControlSection, phases: &PhasesSection) -> Result<Control, ScenarioError> {
    let rate_hz = positive("control.rate_hz", c.rate_hz)?;
    Ok(Control {
        real_loop: LoopConfig {
            estimate_gain: match c.estimate_gain {
                None => 1.0,
                Some(a) if a > 0.0 && a <= 1.0 => a,
                Some(a) => {
                    return Err(invalid(
                        "control.estimate_gain",
                        format!("must be in (0, 1] (1: the measurement as it is), got {a}"),
                    ));
                }
            },
            desired_force_feedforward: c.desired_force_feedforward.unwrap_or(false),
            observer_gain: non_negative("control.observer_gain", c.observer_gain.unwrap_or(0.0))?,
            delay_periods: super::real_loop::periods("control.delay_s", c.delay_s, rate_hz)?,
            torque_rate_limit: match c.torque_rate_limit_nm_s {
                None => DEFAULT_TORQUE_RATE_LIMIT,
                Some(limit) if limit > 0.0 => limit,
                Some(limit) => {
                    return Err(invalid(
                        "control.torque_rate_limit_nm_s",
                        format!("must be > 0 (inf: no limit), got {limit}"),
                    ));
                }
            },
        },
        c: per_mode("control.c", c.c, positive)?,
        rate_hz,
        substeps: if c.substeps >= 1 {
            c.substeps
        } else {
            return Err(invalid("control.substeps", "must be at least 1, got 0"));
        },
        approach_max: positive("phases.approach_max_s", phases.approach_max_s)?,
        surface_max: positive("phases.surface_max_s", phases.surface_max_s)?,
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
    })
}

/// At most [`MAX_PHYSICS_STEPS`] physics steps over the longest run (the horizon `simulation::run` runs to
/// at most): a mistyped rate or limit would otherwise run for hours.
fn check_physics_steps(
    control: &Control,
    tracking: Option<&Tracking>,
) -> Result<(), ScenarioError> {
    let horizon = run_horizon(control, tracking, 0.0);
    let physics_steps = horizon * control.rate_hz * control.substeps as f64;
    if physics_steps > MAX_PHYSICS_STEPS {
        return Err(invalid(
            "control.rate_hz",
            format!(
                "{} Hz x control.substeps = {} over the longest run ({horizon} s: {PROGRESS_CAP} x \
                 (phases.approach_max_s + phases.surface_max_s) + tracking.duration_s (over the slowest pace) + tracking.settle_s) is {physics_steps:.2e} \
                 physics steps, more than {MAX_PHYSICS_STEPS:.0e}: is one of them mistyped?",
                control.rate_hz, control.substeps
            ),
        ));
    }
    Ok(())
}
