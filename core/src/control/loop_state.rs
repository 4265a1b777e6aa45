//! The state of a real arm's loop the controller keeps (docs/navigation.md, "The real loop"): what it is
//! told of the loop, its last commands, its last reading, the momentum observer and the state estimate.
//! `real_loop.rs` is what the controller does with them.

use nalgebra::{SMatrix, SVector};

use super::types::JointVector;

/// A reading as the loop keeps it: the fields of a `Measurement`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Sample<const NQ: usize> {
    pub(super) t: f64,
    pub(super) q: JointVector<NQ>,
    pub(super) qd: JointVector<NQ>,
    pub(super) wrench: SVector<f64, 6>,
}

/// The longest loop delay the controller predicts over, in control periods: its history of torques is a
/// fixed array of this length (no allocator). 50 periods is 50 ms at 1 kHz, far beyond any torque loop.
pub const MAX_DELAY_PERIODS: usize = 50;

/// What the controller knows of its loop ([`super::ControllerConfig::real_loop`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopConfig {
    /// The delay between the plant's state and the reading that reaches the controller, plus the delay
    /// from the command to the drives, in control periods (≤ [`MAX_DELAY_PERIODS`]; 0: none).
    pub delay_periods: usize,
    /// The largest |Δτ_i|/Δt the controller commands, N·m/s per joint (> 0; ∞: no limit).
    pub torque_rate_limit: f64,
    /// K_O of the momentum observer of the torque the model does not explain (joint friction, the
    /// armature's error), 1/s (≥ 0; 0: no observer, the paper's control).
    pub observer_gain: f64,
    /// α of the state estimate's correction per period, in (0, 1]: x̂ = x̂⁻ + α(x_measured − x̂⁻), x̂⁻ the
    /// model's step from the last estimate under the command that acted (1: the measurement as it is).
    pub estimate_gain: f64,
    /// Whether the law's Jᵀ F takes F^d for the measured normal force while in contact, so that the force
    /// sensor's noise does not act on the surface through the torque (docs/navigation.md, "The real
    /// loop"); false: the measured wrench, as the paper's laws (8) and (10).
    pub desired_force_feedforward: bool,
}

impl Default for LoopConfig {
    /// The paper's ideal loop: no delay, no rate limit.
    fn default() -> Self {
        LoopConfig {
            delay_periods: 0,
            torque_rate_limit: f64::INFINITY,
            observer_gain: 0.0,
            estimate_gain: 1.0,
            desired_force_feedforward: false,
        }
    }
}

/// The loop's state in the controller: the torques of the last periods, the last reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LoopState<const NQ: usize> {
    pub(super) config: LoopConfig,
    /// The last `MAX_DELAY_PERIODS` commands, a ring: `torques[head]` is the latest.
    torques: [JointVector<NQ>; MAX_DELAY_PERIODS],
    head: usize,
    /// Commands so far (up to MAX_DELAY_PERIODS).
    count: usize,
    /// The last reading that arrived, and how many periods have passed since.
    pub(super) last: Option<Sample<NQ>>,
    pub(super) stale: usize,
    pub(super) observer: Option<MomentumObserver<NQ>>,
    /// The state estimate at the last reading's time.
    pub(super) estimate: Option<Sample<NQ>>,
    /// The torque the rate limit starts from before any command: gravity at the first reading, what an
    /// arm holding still commands when the controller takes over (without it the first command is free,
    /// and a law's large first torque is then braked at only the limit's rate).
    pub(super) hold: Option<JointVector<NQ>>,
    /// When the law's field started its ramp ([`super::real_loop::START_RAMP_S`]): the first period the
    /// law ran, again after each fault; `None` until then.
    pub(super) ramp_start: Option<f64>,
}

/// The generalised-momentum observer (De Luca and Mattone, 2003) of the torque d the model does not
/// explain: with p = B(q)q̇, ṗ = τ + d − C(q, q̇)q̇ − g − JᵀF + Ḃq̇, and
/// r = K_O(p − ∫(τ − Cq̇ − g − JᵀF + Ḃq̇ + r)), ṙ = K_O(d − r): r follows d through a first-order lag of
/// time constant 1/K_O, from q and q̇ alone (no acceleration).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct MomentumObserver<const NQ: usize> {
    /// ∫(…) dt + p(0).
    pub(super) integral: JointVector<NQ>,
    /// r, N·m.
    pub(super) residual: JointVector<NQ>,
    /// At the last reading: B, q̇, and τ − Cq̇ − g − JᵀF without the command.
    pub(super) b: SMatrix<f64, NQ, NQ>,
    pub(super) qd: JointVector<NQ>,
    pub(super) known: JointVector<NQ>,
}

impl<const NQ: usize> LoopState<NQ> {
    /// No command yet, no reading.
    pub(super) fn new(config: LoopConfig) -> Self {
        LoopState {
            config,
            torques: [JointVector::zeros(); MAX_DELAY_PERIODS],
            head: 0,
            count: 0,
            last: None,
            stale: 0,
            observer: None,
            estimate: None,
            hold: None,
            ramp_start: None,
        }
    }

    /// The same history as it was `k` periods ago (its command 1 is this one's command k + 1 − 1 = k).
    pub(super) fn clone_shifted(&self, k: usize) -> Self {
        let mut shifted = *self;
        let back = k - 1;
        shifted.head =
            (self.head + MAX_DELAY_PERIODS - back % MAX_DELAY_PERIODS) % MAX_DELAY_PERIODS;
        shifted.count = self.count.saturating_sub(back);
        shifted
    }

    /// The command of `k` periods ago (k = 1: the last one); `None` before it.
    pub(super) fn command(&self, k: usize) -> Option<&JointVector<NQ>> {
        (k >= 1 && k <= self.count)
            .then(|| &self.torques[(self.head + MAX_DELAY_PERIODS - (k - 1)) % MAX_DELAY_PERIODS])
    }

    /// `tau` limited to the rate limit from the last command over `dt` (s), and kept as the last command;
    /// whether the limit shortened it.
    pub(super) fn limit(&mut self, tau: JointVector<NQ>, dt: f64) -> (JointVector<NQ>, bool) {
        let step = self.config.torque_rate_limit * dt;
        let (out, limited) = match self.command(1).or(self.hold.as_ref()) {
            Some(last) if step.is_finite() => {
                let out = JointVector::from_fn(|i, _| tau[i].clamp(last[i] - step, last[i] + step));
                (out, out != tau)
            }
            _ => (tau, false),
        };
        self.head = (self.head + 1) % MAX_DELAY_PERIODS;
        self.torques[self.head] = out;
        self.count = (self.count + 1).min(MAX_DELAY_PERIODS);
        (out, limited)
    }
}
