//! The Lyapunov check (module documentation of [`crate::simulation`]): counts the periods of modes Φ and B
//! in which V rose by more than [`LYAPUNOV_TOLERANCE`]·max(1, V).

use super::LYAPUNOV_TOLERANCE;
use crate::control::Status;
use crate::navigation::Mode;
use crate::simulation::log::LoggedMode;

/// The previous period V is compared with, and the increases counted so far.
#[derive(Debug, Default)]
pub(super) struct LyapunovCheck {
    /// The previous period's navigation mode, V and whether F_T was on; None when it is not to be compared
    /// with (a fault, or a torque that was not the law's).
    previous: Option<(Mode, f64, bool)>,
    increases: u64,
}

impl LyapunovCheck {
    /// The periods counted as an increase so far.
    pub(super) fn increases(&self) -> u64 {
        self.increases
    }

    /// Compares this period's V (`status`) with the previous period's and counts a rise; `in_fault`: the
    /// period had a fault.
    pub(super) fn check(&mut self, status: &Status, in_fault: bool) {
        // V must not rise within mode Φ or B (the first period of a mode starts a new V).
        let v = status.lyapunov;
        if status.mode == LoggedMode::Fault {
            self.previous = None;
        } else {
            // F_T switching on or off (the end effector crossing into or out of I′) changes the field, and
            // V with it, as a mode switch does: the paper's F_T is discontinuous there.
            if let Some((mode, v_before, dissipating)) = self.previous
                && mode == status.nav_mode
                && mode != Mode::Tracking
                && !status.switched
                && dissipating == status.dissipating
                && v - v_before > LYAPUNOV_TOLERANCE * v_before.max(1.0)
            {
                self.increases += 1;
            }
            self.previous = Some((status.nav_mode, v, status.dissipating));
        }
        if in_fault || status.saturated || status.rate_limited || status.adapted {
            // This period's torque was not the law's on a valid measurement, or was the law's shortened to
            // tau_max (V̇ ≤ 0 holds only while it is not): V may rise over it. The summary counts those
            // periods (`saturated_periods`). With force feedback, ε⊥ moved: V is another function now
            // (V̇ ≤ 0 holds for a frozen ε⊥). A torque the rate limit shortened is not the law's either.
            self.previous = None;
        }
    }
}
