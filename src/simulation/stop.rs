//! When a run ends (module documentation of [`crate::simulation`]): the task done, a phase over its limit
//! without progress or over [`PROGRESS_CAP`] times it, or the horizon passed.

use super::{PROGRESS_CAP, PROGRESS_FALL, PROGRESS_WINDOW};
use crate::control::{ControlFunctions, Controller, Status};
use crate::navigation::Mode;
use crate::robot::generated::{NP, NQ};
use crate::scenario::Scenario;

/// Whether a mode still makes progress: V, sampled every [`PROGRESS_WINDOW`] of the mode's time, fell by
/// more than [`PROGRESS_FALL`]·max(1, V) over the last window (V is the mode's Lyapunov function, so it
/// falls while the arm moves towards the target and stays put at an equilibrium).
#[derive(Debug, Clone, Copy, Default)]
struct Progress {
    /// The mode's time and V at the start of the current window, and the fall over the last one.
    sample: Option<(f64, f64)>,
    fell: Option<f64>,
}

impl Progress {
    /// Takes V at the mode's time `in_mode` and says whether the mode still makes progress (it does until
    /// a first window is over, and while V is not finite).
    fn progressing(&mut self, in_mode: f64, v: f64) -> bool {
        if !v.is_finite() {
            return true;
        }
        match self.sample {
            None => self.sample = Some((in_mode, v)),
            Some((t0, v0)) if in_mode - t0 >= PROGRESS_WINDOW => {
                self.fell = Some((v0 - v) / v0.abs().max(1.0));
                self.sample = Some((in_mode, v));
            }
            Some(_) => {}
        }
        self.fell.is_none_or(|fell| fell > PROGRESS_FALL)
    }
}

/// The stop rule of one scenario and the progress of the current mode.
#[derive(Debug)]
pub(super) struct StopRule {
    progress: Progress,
    /// The tracking's settle time, s (0 without tracking).
    settle: f64,
    /// The run's horizon ([`Scenario::horizon`]), s.
    horizon: f64,
    /// The phase limits of modes Φ and B, s.
    approach_max: f64,
    surface_max: f64,
}

impl StopRule {
    /// The stop rule of `scenario`.
    pub(super) fn new(scenario: &Scenario) -> Self {
        StopRule {
            progress: Progress::default(),
            settle: scenario.tracking.as_ref().map_or(0.0, |t| t.settle),
            horizon: scenario.horizon(),
            approach_max: scenario.control.approach_max,
            surface_max: scenario.control.surface_max,
        }
    }

    /// The longest run the rule allows, s.
    pub(super) fn horizon(&self) -> f64 {
        self.horizon
    }

    /// Whether the run ends at time `t`, after a period whose status was `status`.
    pub(super) fn stops<F: ControlFunctions<NQ, NP>>(
        &mut self,
        controller: &Controller<F, NQ, NP>,
        t: f64,
        status: &Status,
    ) -> bool {
        let in_mode = controller.time_in_mode(t);
        if status.switched {
            self.progress = Progress::default();
        }
        let progressing = self.progress.progressing(in_mode, status.lyapunov);
        let limit = match controller.mode() {
            Mode::Approach => Some(self.approach_max),
            Mode::Surface => Some(self.surface_max),
            Mode::Tracking => None,
        };
        // A phase ends at its limit only once it has stopped making progress, and at PROGRESS_CAP times
        // the limit whatever it does.
        let timed_out = limit.is_some_and(|limit| {
            in_mode > PROGRESS_CAP * limit || (in_mode > limit && !progressing)
        });
        controller.done(t, self.settle) || timed_out || t > self.horizon
    }
}
