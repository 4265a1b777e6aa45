//! [`ControllerConfig`]: exactly what the switched controller reads, in the robot's base frame, with fixed
//! capacities so that it needs no allocator. With `std` it is made from a checked scenario
//! ([`ControllerConfig::from_scenario`]); by hand, [`ControllerConfig::validate`] applies the scenario's
//! rules to it, with one-line errors naming the field.

use core::fmt;

use nalgebra::Vector3;
use surfnav_generated::puma560_params as layout;

use super::trajectory::Trajectory;
use super::types::{BadRegion, Convergence, Pose, Sensors};
use super::{NP, NQ, PerMode};
use crate::surface::Ellipsoid;

/// Bad regions a configuration holds at most: the generated crate's slots (robot file
/// `codegen.bad_region_capacity`).
pub const BAD_REGION_CAPACITY: usize = surfnav_generated::PUMA560_BAD_REGION_CAPACITY;

/// Why a configuration cannot be used: one line, naming the field or the capacity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConfigError {
    /// More of something than the generated code's fixed capacity.
    Capacity {
        /// What overflowed (`bad regions`, `force-profile points`).
        what: &'static str,
        /// The robot file's key that sets the capacity.
        key: &'static str,
        /// How many were given.
        found: usize,
        /// How many the generated code holds.
        capacity: usize,
    },
    /// A value outside its range.
    Invalid {
        /// The field, as `ControllerConfig`'s (`c.surface`, `tau_max[2]`).
        field: &'static str,
        /// The rule it breaks.
        rule: &'static str,
        /// The value found.
        value: f64,
    },
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::Capacity {
                what,
                key,
                found,
                capacity,
            } => write!(
                f,
                "{found} {what}, but the generated puma560 controller holds {capacity}: raise \
                 `codegen.{key}` in codegen/robots/puma560.toml and run `make codegen`"
            ),
            ConfigError::Invalid { field, rule, value } => {
                write!(f, "{field}: must be {rule}, got {value}")
            }
        }
    }
}

impl core::error::Error for ConfigError {}

/// The bad regions of a configuration, in a fixed array of [`BAD_REGION_CAPACITY`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BadRegions {
    regions: [BadRegion; BAD_REGION_CAPACITY],
    len: usize,
}

impl BadRegions {
    /// No bad region.
    pub const NONE: BadRegions = BadRegions {
        regions: [BadRegion {
            centre: Vector3::new(0.0, 0.0, 0.0),
            radius: 0.0,
        }; BAD_REGION_CAPACITY],
        len: 0,
    };

    /// `regions`, or the capacity error if there are more than [`BAD_REGION_CAPACITY`].
    pub fn new(regions: &[BadRegion]) -> Result<Self, ConfigError> {
        if regions.len() > BAD_REGION_CAPACITY {
            return Err(ConfigError::Capacity {
                what: "bad regions",
                key: "bad_region_capacity",
                found: regions.len(),
                capacity: BAD_REGION_CAPACITY,
            });
        }
        let mut held = BadRegions::NONE;
        held.regions[..regions.len()].copy_from_slice(regions);
        held.len = regions.len();
        Ok(held)
    }

    /// The regions.
    pub fn as_slice(&self) -> &[BadRegion] {
        &self.regions[..self.len]
    }
}

/// Everything the switched controller reads (module documentation of [`crate::control`]), in the robot's
/// base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerConfig {
    /// The navigation functions' parameter vector (layout `surfnav_generated::puma560_params`): the scene,
    /// the targets of φ, δ, κ and each field's gain K, which the controller reads from here.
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
    /// The bad regions (for the status; the navigation functions read them from `params`).
    pub bad_regions: BadRegions,
    /// What counts as a valid measurement.
    pub sensors: Sensors,
    /// The joint angles at the start, rad: the safe torque's angles until a valid one is read.
    pub q0: [f64; NQ],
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

impl ControllerConfig {
    /// δ, the belt's half-width, m (from `params`).
    pub fn delta(&self) -> f64 {
        self.params[layout::DELTA.start]
    }

    /// K of each mode's field, 1/s (from `params`).
    pub fn gain(&self) -> PerMode<f64> {
        PerMode {
            approach: self.params[layout::GAIN_APPROACH.start],
            surface: self.params[layout::GAIN_SURFACE.start],
            tracking: self.params[layout::GAIN_TRACKING.start],
        }
    }

    /// Checks every value the controller reads against the rules a scenario file is held to (the
    /// parameter vector finite, δ, K, c, the rate, λ, the torque limits and the convergence bounds > 0,
    /// forces and gains ≥ 0, 0 < ε_E ≤ 1); the first failure, naming its field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if let Some(&bad) = self.params.iter().find(|x| !x.is_finite()) {
            return Err(ConfigError::Invalid {
                field: "params",
                rule: "finite",
                value: bad,
            });
        }
        positive("params.delta", self.delta())?;
        let gain = self.gain();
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
        const TAU: [&str; 6] = [
            "tau_max[0]",
            "tau_max[1]",
            "tau_max[2]",
            "tau_max[3]",
            "tau_max[4]",
            "tau_max[5]",
        ];
        for (field, &v) in TAU.iter().zip(&self.tau_max) {
            positive(field, v)?;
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
        if let Some(tr) = &self.tracking {
            positive("tracking.duration", tr.duration())?;
        }
        Ok(())
    }
}

#[cfg(feature = "std")]
impl ControllerConfig {
    /// The configuration of a checked scenario: its parameter vector, surface, gains, limits, targets,
    /// tracking reference, force, convergence test, bad regions and sensors.
    pub fn from_scenario(scenario: &crate::scenario::Scenario) -> Self {
        ControllerConfig {
            params: scenario.params.0,
            surface: scenario.surface,
            eps_e: scenario.belt.eps_e(),
            rate_hz: scenario.control.rate_hz,
            c: scenario.control.c,
            speed_limit: scenario.control.speed_limit,
            barrier: scenario.control.barrier,
            potential_weight: scenario.control.potential_weight,
            tau_max: scenario.arm.limits().tau_max,
            approach_target: scenario.approach_target,
            surface_target: scenario.surface_target,
            tracking: scenario.tracking.as_ref().map(|t| t.trajectory),
            force: scenario.force.desired(),
            force_feedback_gain: scenario.force_feedback_gain,
            convergence: scenario.convergence,
            bad_regions: BadRegions::new(&scenario.bad_regions).expect(
                "a checked scenario has no more bad regions than the generated code has slots",
            ),
            sensors: scenario.sensors,
            q0: scenario.q0.q.into(),
        }
    }
}
