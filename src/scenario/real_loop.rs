//! The real arm's loop, from `[disturbances]`: the delays of its measurements and of its torques, friction
//! and torque ripple in its drives, and measurements that do not arrive. Absent keys are the paper's ideal
//! loop (docs/scenarios.md documents the keys).
//!
//! ```toml
//! [disturbances]
//! measurement_delay_s = 0.001      # q, q̇ and the wrench the controller reads are this old (whole periods)
//! actuation_delay_s = 0.0          # the torque commanded now reaches the drives this much later
//!
//! [disturbances.friction]          # per joint; the controller's model has none
//! viscous_nm_s_rad = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
//! coulomb_tau_max_fraction = 0.02  # c_i = 0.02·tau_max_i; or coulomb_nm = [...], not both
//!
//! [disturbances.torque_ripple]     # τ_i·(1 + a_i·sin(n·q_i)) reaches the link
//! fraction = [0.02, 0.02, 0.02, 0.02, 0.02, 0.02]
//! cycles_per_rad = 20.0
//!
//! [disturbances.lost_measurements] # each period a burst of lost readings starts with this probability
//! seed = 3
//! probability = 0.002
//! burst = 3                        # periods per burst (default 1)
//! ```

use serde::Deserialize;

use crate::plant::JointLosses;
use crate::robot::JointLimits;
use crate::robot::model::NQ;
use crate::validate::{FieldError, non_negative};

/// The longest delay a scenario may give, in periods: the controller's history of torques is a fixed
/// array of this length (no allocator), and 50 periods (50 ms at 1 kHz) is far beyond any torque loop.
pub const MAX_DELAY_PERIODS: usize = crate::control::MAX_DELAY_PERIODS;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FrictionFile {
    viscous_nm_s_rad: Option<Vec<f64>>,
    coulomb_nm: Option<Vec<f64>>,
    coulomb_tau_max_fraction: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RippleFile {
    fraction: Vec<f64>,
    cycles_per_rad: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct LostFile {
    seed: u64,
    probability: f64,
    burst: Option<usize>,
}

/// The keys of `[disturbances]` this module reads, as written.
#[derive(Debug, Default)]
pub(crate) struct RealLoopFile<'a> {
    pub(crate) measurement_delay_s: Option<f64>,
    pub(crate) actuation_delay_s: Option<f64>,
    pub(crate) friction: Option<&'a FrictionFile>,
    pub(crate) torque_ripple: Option<&'a RippleFile>,
    pub(crate) lost_measurements: Option<&'a LostFile>,
}

/// Readings that do not arrive (`[disturbances.lost_measurements]`): each period not already lost starts a
/// burst of `burst` lost periods with probability `probability`, from a PCG-64 seeded with `seed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LostMeasurements {
    /// Seed of the generator.
    pub seed: u64,
    /// Chance per period that a burst starts (0 ≤ p ≤ 1).
    pub probability: f64,
    /// Periods per burst (≥ 1).
    pub burst: usize,
}

/// The real loop's imperfections; the default is the ideal loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealLoop {
    /// Periods by which the controller's reading lags the plant.
    pub measurement_delay: usize,
    /// Periods by which the plant's torque lags the command.
    pub actuation_delay: usize,
    /// The drives' friction and ripple.
    pub joints: JointLosses<NQ>,
    /// Lost readings.
    pub lost: Option<LostMeasurements>,
}

impl Default for RealLoop {
    fn default() -> Self {
        RealLoop {
            measurement_delay: 0,
            actuation_delay: 0,
            joints: JointLosses::NONE,
            lost: None,
        }
    }
}

impl RealLoop {
    /// Whether the loop is the ideal one.
    pub fn is_none(&self) -> bool {
        self.measurement_delay == 0
            && self.actuation_delay == 0
            && self.joints.is_none()
            && self.lost.is_none()
    }
}

/// The checked keys at control rate `rate_hz`, for a robot with limits `limits`.
pub(crate) fn real_loop(
    file: &RealLoopFile<'_>,
    rate_hz: f64,
    limits: &JointLimits<NQ>,
) -> Result<RealLoop, FieldError> {
    let mut joints = JointLosses::NONE;
    if let Some(f) = file.friction {
        if let Some(v) = &f.viscous_nm_s_rad {
            joints.viscous = per_joint("disturbances.friction.viscous_nm_s_rad", v)?.into();
        }
        joints.coulomb = match (&f.coulomb_nm, f.coulomb_tau_max_fraction) {
            (Some(_), Some(_)) => {
                return Err(FieldError::new(
                    "disturbances.friction",
                    "give coulomb_nm or coulomb_tau_max_fraction, not both",
                ));
            }
            (Some(c), None) => per_joint("disturbances.friction.coulomb_nm", c)?.into(),
            (None, Some(fraction)) => {
                let fraction =
                    non_negative("disturbances.friction.coulomb_tau_max_fraction", fraction)?;
                limits.tau_max.map(|t| fraction * t).into()
            }
            (None, None) => joints.coulomb,
        };
    }
    if let Some(r) = file.torque_ripple {
        let fraction = per_joint("disturbances.torque_ripple.fraction", &r.fraction)?;
        if let Some((k, a)) = fraction.iter().enumerate().find(|(_, a)| **a >= 1.0) {
            return Err(FieldError::new(
                format!("disturbances.torque_ripple.fraction[{k}]"),
                format!("must be below 1 (the drive would reverse the torque), got {a}"),
            ));
        }
        joints.ripple = fraction.into();
        joints.ripple_cycles_per_rad = non_negative(
            "disturbances.torque_ripple.cycles_per_rad",
            r.cycles_per_rad,
        )?;
    }
    let lost = match file.lost_measurements {
        None => None,
        Some(l) => {
            let probability =
                non_negative("disturbances.lost_measurements.probability", l.probability)?;
            if probability > 1.0 {
                return Err(FieldError::new(
                    "disturbances.lost_measurements.probability",
                    format!("is a probability, at most 1, got {probability}"),
                ));
            }
            let burst = l.burst.unwrap_or(1);
            if burst == 0 {
                return Err(FieldError::new(
                    "disturbances.lost_measurements.burst",
                    "must be at least 1 period, got 0",
                ));
            }
            Some(LostMeasurements {
                seed: l.seed,
                probability,
                burst,
            })
        }
    };
    Ok(RealLoop {
        measurement_delay: periods(
            "disturbances.measurement_delay_s",
            file.measurement_delay_s,
            rate_hz,
        )?,
        actuation_delay: periods(
            "disturbances.actuation_delay_s",
            file.actuation_delay_s,
            rate_hz,
        )?,
        joints,
        lost,
    })
}

/// A delay of `seconds` as a whole number of periods at `rate_hz` (≥ 0, at most [`MAX_DELAY_PERIODS`]).
pub(crate) fn periods(
    field: &str,
    seconds: Option<f64>,
    rate_hz: f64,
) -> Result<usize, FieldError> {
    let Some(seconds) = seconds else {
        return Ok(0);
    };
    let seconds = non_negative(field, seconds)?;
    let periods = seconds * rate_hz;
    let whole = periods.round();
    if (periods - whole).abs() > 1e-6 {
        return Err(FieldError::new(
            field,
            format!(
                "must be a whole number of control periods (1/control.rate_hz = {} s), got {seconds} s = {periods} periods",
                1.0 / rate_hz
            ),
        ));
    }
    if whole > MAX_DELAY_PERIODS as f64 {
        return Err(FieldError::new(
            field,
            format!("must be at most {MAX_DELAY_PERIODS} control periods, got {whole}"),
        ));
    }
    Ok(whole as usize)
}

/// One finite value ≥ 0 per joint.
fn per_joint(field: &str, values: &[f64]) -> Result<[f64; NQ], FieldError> {
    let array: [f64; NQ] = values.try_into().map_err(|_| {
        FieldError::new(
            field,
            format!("must have one value per joint ({NQ}), got {}", values.len()),
        )
    })?;
    for (k, &v) in array.iter().enumerate() {
        non_negative(&format!("{field}[{k}]"), v)?;
    }
    Ok(array)
}
