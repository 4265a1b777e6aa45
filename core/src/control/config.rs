//! [`ControllerConfig`]: exactly what the switched controller reads, in the robot's base frame, with fixed
//! capacities so that it needs no allocator. The std crate makes it from a checked scenario
//! (`surfnav::scenario::FromScenario`); by hand, [`ControllerConfig::validate`] applies the scenario's
//! rules to it, with one-line errors naming the field.

use super::PerMode;
use super::error::ConfigError;
use super::functions::ParamLayout;
use super::loop_state::{LoopConfig, MAX_DELAY_PERIODS};
use super::trajectory::Trajectory;
use super::types::{Convergence, Pose, Sensors};
use crate::surface::Ellipsoid;

/// Everything the switched controller reads (module documentation of [`crate::control`]), in the robot's
/// base frame, for a robot of `NQ` joints whose navigation functions take `NP` parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig<const NQ: usize, const NP: usize> {
    /// The navigation functions' parameter vector (the robot's [`ParamLayout`]): the scene, the targets
    /// of φ, δ, κ and each field's gain K, and the bad regions, which the controller reads from here.
    pub params: [f64; NP],
    /// The surface of interest; its stiffness is the K_e the controller believes.
    pub surface: Ellipsoid,
    /// ε_E: mode Φ hands over to B at h ≤ (2 − ε_E)δ (0 < ε_E ≤ 1).
    pub eps_e: f64,
    /// Control rate, Hz.
    pub rate_hz: f64,
    /// c of laws (8) and (10), 1/s.
    pub c: PerMode<f64>,
    /// The bound on the field's joint speed of modes Φ and B (rad/s; ∞: none; tracking's is not used).
    pub speed_limit: PerMode<f64>,
    /// Whether modes Φ and B steer on P = −ln(1 − φ) (docs/navigation.md, "Barrier").
    pub barrier: bool,
    /// λ of V = λP + ½‖q̇ − f‖² (> 0).
    pub potential_weight: f64,
    /// Each joint's torque limit, N·m.
    pub tau_max: [f64; NQ],
    /// p_d1, R_d1 of mode Φ.
    pub approach_target: Pose,
    /// p_d2, R_d2 of mode B, on g′.
    pub surface_target: Pose,
    /// The tracking reference, if the task has one.
    pub tracking: Option<Trajectory>,
    /// F^d of modes Φ and B, N.
    pub force: f64,
    /// k_F of the force loop per mode, 1/s (0: the paper's control; mode Φ's is not used).
    pub force_feedback_gain: PerMode<f64>,
    /// When mode B has converged.
    pub convergence: Convergence,
    /// What counts as a valid measurement.
    pub sensors: Sensors<NQ>,
    /// The joint angles at the start, rad: the safe torque's angles until a valid one is read.
    pub q0: [f64; NQ],
    /// The loop's delay and the torque-rate limit ([`LoopConfig::default`]: the paper's ideal loop).
    pub real_loop: LoopConfig,
}

/// A check of one value.
fn check(ok: bool, field: &'static str, rule: &'static str, value: f64) -> Result<(), ConfigError> {
    if ok {
        Ok(())
    } else {
        Err(ConfigError::Invalid { field, rule, value })
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), ConfigError> {
    check(
        value.is_finite() && value > 0.0,
        field,
        "finite and > 0",
        value,
    )
}

fn non_negative(field: &'static str, value: f64) -> Result<(), ConfigError> {
    check(
        value.is_finite() && value >= 0.0,
        field,
        "finite and >= 0",
        value,
    )
}

/// `tau_max[i]`, as a field name.
const TAU: [&str; 12] = [
    "tau_max[0]",
    "tau_max[1]",
    "tau_max[2]",
    "tau_max[3]",
    "tau_max[4]",
    "tau_max[5]",
    "tau_max[6]",
    "tau_max[7]",
    "tau_max[8]",
    "tau_max[9]",
    "tau_max[10]",
    "tau_max[11]",
];

impl<const NQ: usize, const NP: usize> ControllerConfig<NQ, NP> {
    /// δ, the belt's half-width, m (from `params`, of layout `L`).
    pub fn delta<L: ParamLayout>(&self) -> f64 {
        self.params[L::DELTA.start]
    }

    /// K of each mode's field, 1/s (from `params`, of layout `L`).
    pub fn gain<L: ParamLayout>(&self) -> PerMode<f64> {
        PerMode {
            approach: self.params[L::GAIN_APPROACH.start],
            surface: self.params[L::GAIN_SURFACE.start],
            tracking: self.params[L::GAIN_TRACKING.start],
        }
    }

    /// Checks every value the controller reads against the rules a scenario file is held to (the
    /// parameter vector finite, δ, K, c, the rate, λ, the torque limits and the convergence bounds > 0,
    /// forces and gains ≥ 0, 0 < ε_E ≤ 1), reading `params` with layout `L` (the robot's: `NP` must be
    /// `L::LEN`); the first failure, naming its field.
    pub fn validate<L: ParamLayout>(&self) -> Result<(), ConfigError> {
        check(NP == L::LEN, "params", "of the robot's length", NP as f64)?;
        if let Some(&bad) = self.params.iter().find(|x| !x.is_finite()) {
            return Err(ConfigError::Invalid {
                field: "params",
                rule: "finite",
                value: bad,
            });
        }
        positive("params.delta", self.delta::<L>())?;
        let gain = self.gain::<L>();
        positive("params.gain_approach", gain.approach)?;
        positive("params.gain_surface", gain.surface)?;
        positive("params.gain_tracking", gain.tracking)?;
        check(
            self.eps_e > 0.0 && self.eps_e <= 1.0,
            "eps_e",
            "in (0, 1]",
            self.eps_e,
        )?;
        positive("rate_hz", self.rate_hz)?;
        positive("c.approach", self.c.approach)?;
        positive("c.surface", self.c.surface)?;
        positive("c.tracking", self.c.tracking)?;
        for (field, v) in [
            ("speed_limit.approach", self.speed_limit.approach),
            ("speed_limit.surface", self.speed_limit.surface),
        ] {
            check(v > 0.0, field, "> 0 (infinity: no bound)", v)?;
        }
        positive("potential_weight", self.potential_weight)?;
        for (i, &v) in self.tau_max.iter().enumerate() {
            positive(TAU.get(i).copied().unwrap_or("tau_max"), v)?;
        }
        non_negative("force", self.force)?;
        non_negative(
            "force_feedback_gain.surface",
            self.force_feedback_gain.surface,
        )?;
        non_negative(
            "force_feedback_gain.tracking",
            self.force_feedback_gain.tracking,
        )?;
        positive("convergence.position", self.convergence.position)?;
        positive("convergence.orientation", self.convergence.orientation)?;
        positive("convergence.force", self.convergence.force)?;
        non_negative("convergence.hold", self.convergence.hold)?;
        positive("convergence.saddle_eps0", self.convergence.saddle_eps0)?;
        non_negative(
            "sensors.convergence_filter",
            self.sensors.convergence_filter,
        )?;
        check(
            self.real_loop.delay_periods <= MAX_DELAY_PERIODS,
            "real_loop.delay_periods",
            "at most MAX_DELAY_PERIODS (50)",
            self.real_loop.delay_periods as f64,
        )?;
        check(
            self.real_loop.torque_rate_limit > 0.0,
            "real_loop.torque_rate_limit",
            "> 0 (infinity: no limit)",
            self.real_loop.torque_rate_limit,
        )?;
        non_negative("real_loop.observer_gain", self.real_loop.observer_gain)?;
        check(
            self.real_loop.estimate_gain > 0.0 && self.real_loop.estimate_gain <= 1.0,
            "real_loop.estimate_gain",
            "in (0, 1]",
            self.real_loop.estimate_gain,
        )?;
        if let Some(tr) = &self.tracking {
            positive("tracking.duration", tr.duration())?;
            if let Some(s) = tr.slowdown() {
                check(
                    s.speed > 0.0 && s.speed <= 1.0,
                    "tracking.slowdown.speed",
                    "in (0, 1]",
                    s.speed,
                )?;
                positive("tracking.slowdown.within", s.within)?;
            }
        }
        Ok(())
    }
}
