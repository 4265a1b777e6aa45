//! What makes a run less than ideal, from the scenario's optional sections: the sensors' valid ranges
//! (`[sensors]`), and the `[disturbances]`: Gaussian measurement noise, a plant whose link masses and
//! inertias differ from the controller's model, and faults injected at run time; the real loop's delays,
//! joint friction, ripple and lost readings are read in `real_loop.rs`. A scenario without them
//! runs exactly as before (the nominal plant, exact measurements, no fault).
//!
//! ```toml
//! [sensors]                  # optional; these are the defaults
//! q_margin_rad = 0.05        # a measured q_i beyond its joint limit by more than this is invalid
//! qd_factor = 2.0            # a measured |q̇_i| above qd_factor·qd_max_i is invalid
//! force_range_n = 100.0      # a measured |f| above the force sensor's range is invalid
//! moment_range_nm = 10.0     # a measured |m| above its moment range is invalid
//! convergence_filter_s = 0.0 # time constant of the low-pass on mode B's convergence test (0: none)
//!
//! [disturbances.noise]       # zero-mean Gaussian, independent per component and control period
//! seed = 1
//! q_rad = 1e-3               # standard deviations
//! qd_rad_s = 1e-2
//! force_n = 0.2
//! moment_nm = 0.0
//!
//! [disturbances.model_error] # the plant's link i has (1 + f_i)·mass and (1 + f_i)·inertia, same centre
//! mass_fraction = [0.1, -0.1, 0.1, -0.1, 0.1, -0.1]   # of mass; the controller keeps the robot file's
//! armature_fraction = [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]  # the plant's motor armature is (1 + g_i)·G²Jm
//!
//! [disturbances.contact]     # the plant's contact; the controller keeps the spring of [surface]
//! stiffness_scale = 2.0      # the plant's K_e over the scenario's (default 1)
//! damping = 50.0             # N·s/m along the normal (default 0)
//! friction = 0.3             # Coulomb coefficient along the surface, smoothed below 1 mm/s (default 0)
//!
//! [[disturbances.faults]]
//! kind = "non-finite"        # non-finite | out-of-range | wrench-dropout | torque-limit
//! start_s = 3.0
//! duration_s = 0.05
//! signal = "qd"              # q | qd | wrench (non-finite and out-of-range)
//! joint = 2                  # 1-based: q, qd and torque-limit
//! # component = 3            # 1-based: wrench (1–3 force x, y, z; 4–6 moment), base frame
//! value = nan                # the reading that replaces the true one
//! # tau_max_nm = 40.0        # torque-limit: the actuator's limit while the fault lasts
//! ```
//!
//! - The sensors' ranges are the one source of truth of what the controller takes for a valid measurement
//!   (`crate::control`, "Faults"): the joint limits and speeds of the robot file, widened by the margin
//!   and the factor, and the force sensor's range. Their defaults: the joint-limit factors of β keep q
//!   inside the limits, so 0.05 rad (3°) past one is no true reading; the paper's scenario moves at most
//!   0.55·qd_max, so 2·qd_max is a glitch; its contact force stays below 6 N (5.1 N nominal, 6.0 N under
//!   the noise and model errors of `tests/suite/noise_model_error.rs`) and is a pure force, so 100 N and 10 N·m
//!   are the range of a small wrist force-torque sensor, far above any true reading.
//! - `convergence_filter_s` smooths what mode B's convergence test reads (the end-effector pose and the
//!   contact force), not what the law reads. Under noise the raw test never holds for its hold time: the
//!   noise of `tests/scenarios/noise/noise.toml` moves the measured p by 0.95 mm RMS at p_d2, against a
//!   1 mm bound. 0 (the default) keeps the paper's test.
//! - Model error: the plant is then the hand-written model ([`crate::robot::arm::SerialArm`]) of the scaled robot,
//!   even at fractions of 0 (the test `zero_model_error_plant_equals_the_generated_plant` compares the two).
//!   Scaling a link's mass, first moment and inertia tensor about its centre of mass by one factor is a
//!   heavier or lighter link of the same shape and material, so its inertia stays physical; the motor
//!   armature G²Jm is the motor's, not the link's, and is not scaled by it: `armature_fraction` (per joint,
//!   default 0) scales it on its own.
//! - Noise and faults change only what the controller measures (and, for a torque limit, what the plant
//!   applies): the log and the summary keep the plant's true state, so the acceptance numbers are those of
//!   the arm, not of its sensors.

use serde::Deserialize;

use super::real_loop::{FrictionFile, LostFile, RealLoop, RealLoopFile, RippleFile, real_loop};
use crate::robot::model::NQ;
use crate::robot::{JointLimits, Robot};
use crate::validate::{FieldError, non_negative, positive};

// ---------------------------------------------------------------------------------------------------------
// The sections, as serde reads them.

/// `[sensors]`, as written; every key optional.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SensorsFile {
    q_margin_rad: Option<f64>,
    qd_factor: Option<f64>,
    force_range_n: Option<f64>,
    moment_range_nm: Option<f64>,
    convergence_filter_s: Option<f64>,
}

/// `[disturbances]`, as written.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DisturbancesFile {
    noise: Option<NoiseFile>,
    model_error: Option<ModelErrorFile>,
    contact: Option<ContactFile>,
    #[serde(default)]
    faults: Vec<FaultFile>,
    measurement_delay_s: Option<f64>,
    actuation_delay_s: Option<f64>,
    friction: Option<FrictionFile>,
    torque_ripple: Option<RippleFile>,
    lost_measurements: Option<LostFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct NoiseFile {
    seed: u64,
    q_rad: f64,
    qd_rad_s: f64,
    force_n: f64,
    moment_nm: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ContactFile {
    stiffness_scale: Option<f64>,
    damping: Option<f64>,
    friction: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelErrorFile {
    mass_fraction: Option<[f64; NQ]>,
    armature_fraction: Option<[f64; NQ]>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum FaultKindFile {
    NonFinite,
    OutOfRange,
    WrenchDropout,
    TorqueLimit,
}

impl FaultKindFile {
    fn name(self) -> &'static str {
        match self {
            FaultKindFile::NonFinite => "non-finite",
            FaultKindFile::OutOfRange => "out-of-range",
            FaultKindFile::WrenchDropout => "wrench-dropout",
            FaultKindFile::TorqueLimit => "torque-limit",
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FaultFile {
    kind: FaultKindFile,
    start_s: f64,
    duration_s: f64,
    signal: Option<Signal>,
    joint: Option<usize>,
    component: Option<usize>,
    value: Option<f64>,
    tau_max_nm: Option<f64>,
}

// ---------------------------------------------------------------------------------------------------------
// The checked values.

pub use crate::control::Sensors;

/// Zero-mean Gaussian noise on the measurement, independent per component and control period
/// (`[disturbances.noise]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Seed of the generator (PCG-64).
    pub seed: u64,
    /// Standard deviation on each joint angle, rad.
    pub q: f64,
    /// Standard deviation on each joint rate, rad/s.
    pub qd: f64,
    /// Standard deviation on each force component, N.
    pub force: f64,
    /// Standard deviation on each moment component, N·m.
    pub moment: f64,
}

/// A contact that differs from the controller's spring (`[disturbances.contact]`): the controller keeps
/// believing the scenario's K_e and knows nothing of damping or friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactError {
    /// The plant's stiffness over the scenario's K_e (> 0; default 1).
    pub stiffness_scale: f64,
    /// Viscous damping along the normal, N·s/m (≥ 0; default 0).
    pub damping: f64,
    /// Coulomb friction coefficient along the surface (≥ 0; default 0), smoothed at low speed
    /// ([`crate::plant::FRICTION_SMOOTHING_SPEED`]).
    pub friction: f64,
}

/// A plant whose links are heavier or lighter than the controller's model (`[disturbances.model_error]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelError {
    /// f_i of each link: the plant's link i has (1 + f_i) times the robot file's mass, first moment and
    /// inertia tensor about the centre of mass (> −1; default 0).
    pub mass_fraction: [f64; NQ],
    /// g_i of each joint: the plant's motor armature G²Jm is (1 + g_i) times the robot file's (> −1;
    /// default 0), as a motor's rotor inertia is known to a few tens of percent.
    pub armature_fraction: [f64; NQ],
}

impl ModelError {
    /// The plant's robot: `robot` with each link scaled by 1 + f_i, and no file hash (it is no file, so
    /// nothing takes it for the one the generated code was built from).
    pub fn plant_robot(&self, robot: &Robot) -> Robot {
        let mut plant = robot.clone();
        for ((link, f), g) in plant
            .links
            .iter_mut()
            .zip(self.mass_fraction)
            .zip(self.armature_fraction)
        {
            let scale = 1.0 + f;
            link.mass *= scale;
            link.inertia = link.inertia.map(|i| i * scale);
            link.motor_inertia *= 1.0 + g;
        }
        plant.file_fnv1a64 = 0;
        plant
    }
}

/// A measured signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Signal {
    /// Joint angles.
    Q,
    /// Joint rates.
    Qd,
    /// The wrench [force; moment].
    Wrench,
}

/// What a fault does while it lasts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// One component of a measured signal reads `value` instead of the truth: NaN or ±∞ (kind
    /// `non-finite`) or a finite value outside the sensor's valid range (`out-of-range`).
    Reading {
        /// The signal.
        signal: Signal,
        /// 0-based component (joint, or wrench component).
        index: usize,
        /// The reading.
        value: f64,
    },
    /// The force sensor gives no sample (`wrench-dropout`).
    WrenchDropout,
    /// Joint `joint`'s actuator delivers at most `limit` (N·m), below the robot file's `tau_max`; the plant
    /// clips the torque (`torque-limit`).
    TorqueLimit {
        /// 0-based joint.
        joint: usize,
        /// The actuator's limit, N·m.
        limit: f64,
    },
}

/// A fault injected from `start` (s) for `duration` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    /// What it does.
    pub kind: FaultKind,
    /// When it starts, s.
    pub start: f64,
    /// How long it lasts, s.
    pub duration: f64,
}

impl Fault {
    /// Whether the fault is on at time `t` (s): start ≤ t < start + duration.
    pub fn active(&self, t: f64) -> bool {
        t >= self.start && t < self.start + self.duration
    }
}

/// Everything of `[disturbances]`; the default is none.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Disturbances {
    /// Measurement noise.
    pub noise: Option<Noise>,
    /// The plant's model error.
    pub model_error: Option<ModelError>,
    /// The plant's contact, where it differs from the controller's spring.
    pub contact: Option<ContactError>,
    /// Faults, in the file's order.
    pub faults: Vec<Fault>,
    /// The real loop's delays, joint friction, ripple and lost readings.
    pub real_loop: RealLoop,
}

impl Disturbances {
    /// Whether the run is the nominal one: no noise, no model error, no contact error, no fault.
    pub fn is_none(&self) -> bool {
        self.noise.is_none()
            && self.model_error.is_none()
            && self.contact.is_none()
            && self.faults.is_empty()
            && self.real_loop.is_none()
    }
}

// ---------------------------------------------------------------------------------------------------------
// Checks.

/// The checked `[sensors]` of a robot with joint limits `limits`.
pub(crate) fn sensors(
    file: &SensorsFile,
    limits: &JointLimits<NQ>,
) -> Result<Sensors<NQ>, FieldError> {
    let margin = non_negative("sensors.q_margin_rad", file.q_margin_rad.unwrap_or(0.05))?;
    let factor = file.qd_factor.unwrap_or(2.0);
    if !(factor.is_finite() && factor >= 1.0) {
        return Err(FieldError::new(
            "sensors.qd_factor",
            format!("must be finite and >= 1 (qd_max is a speed the arm may reach), got {factor}"),
        ));
    }
    Ok(Sensors {
        q_min: limits.q_min.map(|q| q - margin),
        q_max: limits.q_max.map(|q| q + margin),
        qd_max: limits.qd_max.map(|qd| factor * qd),
        force_range: positive("sensors.force_range_n", file.force_range_n.unwrap_or(100.0))?,
        moment_range: positive(
            "sensors.moment_range_nm",
            file.moment_range_nm.unwrap_or(10.0),
        )?,
        convergence_filter: non_negative(
            "sensors.convergence_filter_s",
            file.convergence_filter_s.unwrap_or(0.0),
        )?,
    })
}

/// The checked `[disturbances]`, for a robot with limits `limits` read through `sensors`, controlled at
/// `rate_hz`.
pub(crate) fn disturbances(
    file: &DisturbancesFile,
    limits: &JointLimits<NQ>,
    sensors: &Sensors<NQ>,
    rate_hz: f64,
) -> Result<Disturbances, FieldError> {
    let noise = match &file.noise {
        None => None,
        Some(n) => Some(Noise {
            seed: n.seed,
            q: non_negative("disturbances.noise.q_rad", n.q_rad)?,
            qd: non_negative("disturbances.noise.qd_rad_s", n.qd_rad_s)?,
            force: non_negative("disturbances.noise.force_n", n.force_n)?,
            moment: non_negative("disturbances.noise.moment_nm", n.moment_nm)?,
        }),
    };
    let model_error = match &file.model_error {
        None => None,
        Some(m) => {
            let mass_fraction = m.mass_fraction.unwrap_or([0.0; NQ]);
            let armature_fraction = m.armature_fraction.unwrap_or([0.0; NQ]);
            for (name, fractions, what) in [
                ("mass_fraction", &mass_fraction, "link's mass"),
                ("armature_fraction", &armature_fraction, "motor's inertia"),
            ] {
                for (k, &f) in fractions.iter().enumerate() {
                    if !(f.is_finite() && f > -1.0) {
                        return Err(FieldError::new(
                            format!("disturbances.model_error.{name}[{k}]"),
                            format!("must be finite and > -1 (the {what} stays positive), got {f}"),
                        ));
                    }
                }
            }
            Some(ModelError {
                mass_fraction,
                armature_fraction,
            })
        }
    };
    let faults = file
        .faults
        .iter()
        .enumerate()
        .map(|(k, f)| fault(&format!("disturbances.faults[{k}]"), f, limits, sensors))
        .collect::<Result<_, _>>()?;
    let contact = match &file.contact {
        None => None,
        Some(c) => Some(ContactError {
            stiffness_scale: positive(
                "disturbances.contact.stiffness_scale",
                c.stiffness_scale.unwrap_or(1.0),
            )?,
            damping: non_negative("disturbances.contact.damping", c.damping.unwrap_or(0.0))?,
            friction: non_negative("disturbances.contact.friction", c.friction.unwrap_or(0.0))?,
        }),
    };
    let real_loop = real_loop(
        &RealLoopFile {
            measurement_delay_s: file.measurement_delay_s,
            actuation_delay_s: file.actuation_delay_s,
            friction: file.friction.as_ref(),
            torque_ripple: file.torque_ripple.as_ref(),
            lost_measurements: file.lost_measurements.as_ref(),
        },
        rate_hz,
        limits,
    )?;
    Ok(Disturbances {
        noise,
        model_error,
        contact,
        faults,
        real_loop,
    })
}

/// One checked fault; `field` is its TOML path. Every key the kind reads must be there, and no other (a
/// typo in the kind must not silently drop a fault).
fn fault(
    field: &str,
    f: &FaultFile,
    limits: &JointLimits<NQ>,
    sensors: &Sensors<NQ>,
) -> Result<Fault, FieldError> {
    let keys = FaultKeys { field, file: f };
    let start = non_negative(&keys.at("start_s"), f.start_s)?;
    let duration = positive(&keys.at("duration_s"), f.duration_s)?;
    let kind = match f.kind {
        FaultKindFile::NonFinite | FaultKindFile::OutOfRange => reading(&keys, limits, sensors)?,
        FaultKindFile::WrenchDropout => {
            for (key, present) in [
                ("signal", f.signal.is_some()),
                ("joint", f.joint.is_some()),
                ("component", f.component.is_some()),
                ("value", f.value.is_some()),
                ("tau_max_nm", f.tau_max_nm.is_some()),
            ] {
                keys.unused(key, present)?;
            }
            FaultKind::WrenchDropout
        }
        FaultKindFile::TorqueLimit => torque_limit(&keys, limits)?,
    };
    Ok(Fault {
        kind,
        start,
        duration,
    })
}

/// The keys of one fault, for the messages about them.
struct FaultKeys<'a> {
    /// The fault's TOML path.
    field: &'a str,
    /// The fault as written.
    file: &'a FaultFile,
}

impl FaultKeys<'_> {
    /// The TOML path of `key`.
    fn at(&self, key: &str) -> String {
        format!("{}.{key}", self.field)
    }

    /// A key the kind does not read must be absent.
    fn unused(&self, key: &str, present: bool) -> Result<(), FieldError> {
        if present {
            Err(FieldError::new(
                self.at(key),
                format!(
                    "is not used by a fault of kind \"{}\"",
                    self.file.kind.name()
                ),
            ))
        } else {
            Ok(())
        }
    }

    /// A key the kind reads is missing.
    fn required(&self, key: &str) -> FieldError {
        FieldError::new(
            self.field,
            format!("a \"{}\" fault needs `{key}`", self.file.kind.name()),
        )
    }

    /// A one-based index `value` of `key` must be 1 to `n`; the zero-based index.
    fn one_based(&self, key: &str, value: usize, n: usize) -> Result<usize, FieldError> {
        if (1..=n).contains(&value) {
            Ok(value - 1)
        } else {
            Err(FieldError::new(
                self.at(key),
                format!("must be 1 to {n}, got {value}"),
            ))
        }
    }
}

/// A "non-finite" or "out-of-range" reading: a signal, its joint (q, qd) or wrench component, and a value
/// that is not finite, or finite and out of the valid range ([`check_out_of_range`]).
fn reading(
    keys: &FaultKeys<'_>,
    limits: &JointLimits<NQ>,
    sensors: &Sensors<NQ>,
) -> Result<FaultKind, FieldError> {
    let f = keys.file;
    keys.unused("tau_max_nm", f.tau_max_nm.is_some())?;
    let signal = f.signal.ok_or_else(|| keys.required("signal"))?;
    let index = match signal {
        Signal::Q | Signal::Qd => {
            keys.unused("component", f.component.is_some())?;
            keys.one_based("joint", f.joint.ok_or_else(|| keys.required("joint"))?, NQ)?
        }
        Signal::Wrench => {
            keys.unused("joint", f.joint.is_some())?;
            keys.one_based(
                "component",
                f.component.ok_or_else(|| keys.required("component"))?,
                6,
            )?
        }
    };
    let value = f.value.ok_or_else(|| keys.required("value"))?;
    if f.kind == FaultKindFile::NonFinite {
        if value.is_finite() {
            return Err(FieldError::new(
                keys.at("value"),
                format!("a \"non-finite\" fault reads nan, inf or -inf, got {value}"),
            ));
        }
    } else {
        check_out_of_range(&keys.at("value"), signal, index, value, limits, sensors)?;
    }
    Ok(FaultKind::Reading {
        signal,
        index,
        value,
    })
}

/// A "torque-limit" fault: a joint and a limit ≥ 0 below the joint's tau_max (where the torque law
/// saturates anyway).
fn torque_limit(keys: &FaultKeys<'_>, limits: &JointLimits<NQ>) -> Result<FaultKind, FieldError> {
    let f = keys.file;
    for (key, present) in [
        ("signal", f.signal.is_some()),
        ("component", f.component.is_some()),
        ("value", f.value.is_some()),
    ] {
        keys.unused(key, present)?;
    }
    let joint = keys.one_based("joint", f.joint.ok_or_else(|| keys.required("joint"))?, NQ)?;
    let limit = non_negative(
        &keys.at("tau_max_nm"),
        f.tau_max_nm.ok_or_else(|| keys.required("tau_max_nm"))?,
    )?;
    if limit >= limits.tau_max[joint] {
        return Err(FieldError::new(
            keys.at("tau_max_nm"),
            format!(
                "must be below joint {}'s tau_max = {} N*m (the torque law saturates there), got {limit}",
                joint + 1,
                limits.tau_max[joint]
            ),
        ));
    }
    Ok(FaultKind::TorqueLimit { joint, limit })
}

/// An "out-of-range" reading must be finite and outside the valid range, or the controller could not tell
/// it from a true one.
fn check_out_of_range(
    field: &str,
    signal: Signal,
    index: usize,
    value: f64,
    limits: &JointLimits<NQ>,
    sensors: &Sensors<NQ>,
) -> Result<(), FieldError> {
    if !value.is_finite() {
        return Err(FieldError::new(
            field,
            format!("an \"out-of-range\" reading is finite (use kind \"non-finite\"), got {value}"),
        ));
    }
    let (valid, range) = match signal {
        Signal::Q => (
            (sensors.q_min[index]..=sensors.q_max[index]).contains(&value),
            format!(
                "q{}'s joint limits [{}, {}] rad widened by sensors.q_margin_rad: [{}, {}] rad",
                index + 1,
                limits.q_min[index],
                limits.q_max[index],
                sensors.q_min[index],
                sensors.q_max[index]
            ),
        ),
        Signal::Qd => (
            value.abs() <= sensors.qd_max[index],
            format!(
                "|qd{}| <= sensors.qd_factor * qd_max = {} rad/s",
                index + 1,
                sensors.qd_max[index]
            ),
        ),
        Signal::Wrench if index < 3 => (
            value.abs() <= sensors.force_range,
            format!("sensors.force_range_n = {} N", sensors.force_range),
        ),
        Signal::Wrench => (
            value.abs() <= sensors.moment_range,
            format!("sensors.moment_range_nm = {} N*m", sensors.moment_range),
        ),
    };
    if valid {
        Err(FieldError::new(
            field,
            format!(
                "{value} is within the valid range ({range}): the controller would take it for a true reading"
            ),
        ))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    fn limits() -> JointLimits<NQ> {
        JointLimits {
            q_min: [-1.0; NQ],
            q_max: [1.0; NQ],
            qd_max: [3.0; NQ],
            tau_max: [50.0; NQ],
        }
    }

    fn parse(text: &str) -> Result<(Sensors<NQ>, Disturbances), String> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct File {
            #[serde(default)]
            sensors: SensorsFile,
            #[serde(default)]
            disturbances: DisturbancesFile,
        }
        let file: File = toml::from_str(text).map_err(|e| e.message().to_owned())?;
        let sensors = sensors(&file.sensors, &limits()).map_err(|e| e.to_string())?;
        let d = disturbances(&file.disturbances, &limits(), &sensors, 1000.0)
            .map_err(|e| e.to_string())?;
        Ok((sensors, d))
    }

    #[test]
    fn absent_sections_are_the_nominal_run_and_the_default_ranges() {
        let (s, d) = parse("").unwrap();
        assert!(d.is_none());
        assert_eq!(s.q_max, [1.05; NQ]);
        assert_eq!(s.qd_max, [6.0; NQ]);
        assert_eq!((s.force_range, s.moment_range), (100.0, 10.0));
        assert!(s.q_valid(&SVector::from([1.04; NQ])));
        assert!(!s.q_valid(&SVector::from([1.06, 0.0, 0.0, 0.0, 0.0, 0.0])));
        assert!(!s.q_valid(&SVector::from([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0])));
        assert!(!s.qd_valid(&SVector::from([0.0, -6.1, 0.0, 0.0, 0.0, 0.0])));
        let mut w = SVector::<f64, 6>::zeros();
        w[0] = 80.0;
        w[1] = 70.0;
        assert!(!s.wrench_valid(&w), "|f| = 106 N");
        w[1] = 0.0;
        w[4] = 9.0;
        assert!(s.wrench_valid(&w));
        w[5] = f64::INFINITY;
        assert!(!s.wrench_valid(&w));
    }

    #[test]
    fn every_kind_parses() {
        let (_, d) = parse(
            r#"
            [disturbances.noise]
            seed = 7
            q_rad = 1e-3
            qd_rad_s = 1e-2
            force_n = 0.2
            moment_nm = 0.0
            [disturbances.model_error]
            mass_fraction = [0.1, -0.1, 0.0, 0.2, -0.5, 1.0]
            [[disturbances.faults]]
            kind = "non-finite"
            start_s = 1.0
            duration_s = 0.5
            signal = "q"
            joint = 6
            value = -inf
            [[disturbances.faults]]
            kind = "out-of-range"
            start_s = 0.0
            duration_s = 1.0
            signal = "wrench"
            component = 4
            value = 11.0
            [[disturbances.faults]]
            kind = "wrench-dropout"
            start_s = 2.0
            duration_s = 1.0
            [[disturbances.faults]]
            kind = "torque-limit"
            start_s = 2.0
            duration_s = 1.0
            joint = 2
            tau_max_nm = 10.0
            "#,
        )
        .unwrap();
        assert_eq!(d.noise.unwrap().seed, 7);
        assert_eq!(d.model_error.unwrap().mass_fraction[5], 1.0);
        let kinds: Vec<FaultKind> = d.faults.iter().map(|f| f.kind).collect();
        assert!(matches!(
            kinds[0],
            FaultKind::Reading { signal: Signal::Q, index: 5, value } if value == f64::NEG_INFINITY
        ));
        assert_eq!(
            kinds[1],
            FaultKind::Reading {
                signal: Signal::Wrench,
                index: 3,
                value: 11.0
            }
        );
        assert_eq!(kinds[2], FaultKind::WrenchDropout);
        assert_eq!(
            kinds[3],
            FaultKind::TorqueLimit {
                joint: 1,
                limit: 10.0
            }
        );
        assert!(d.faults[0].active(1.0) && d.faults[0].active(1.4999));
        assert!(!d.faults[0].active(1.5) && !d.faults[0].active(0.999));
    }

    #[test]
    fn bad_values_name_their_field() {
        let fault = |body: &str| {
            parse(&format!(
                "[[disturbances.faults]]\nstart_s = 1.0\nduration_s = 0.1\n{body}"
            ))
            .expect_err("refused")
        };
        for (body, field) in [
            (
                "kind = \"non-finite\"\nsignal = \"q\"\njoint = 1\nvalue = 1.0",
                "disturbances.faults[0].value",
            ),
            (
                "kind = \"out-of-range\"\nsignal = \"q\"\njoint = 1\nvalue = 1.02",
                "disturbances.faults[0].value",
            ),
            (
                "kind = \"out-of-range\"\nsignal = \"qd\"\njoint = 7\nvalue = 9.0",
                "disturbances.faults[0].joint",
            ),
            (
                "kind = \"out-of-range\"\nsignal = \"wrench\"\njoint = 1\nvalue = 900.0",
                "disturbances.faults[0].joint",
            ),
            (
                "kind = \"non-finite\"\nsignal = \"qd\"\nvalue = nan",
                "disturbances.faults[0]",
            ),
            (
                "kind = \"wrench-dropout\"\nvalue = 1.0",
                "disturbances.faults[0].value",
            ),
            (
                "kind = \"torque-limit\"\njoint = 2\ntau_max_nm = 50.0",
                "disturbances.faults[0].tau_max_nm",
            ),
        ] {
            let message = fault(body);
            assert!(
                message.starts_with(&format!("{field}: ")),
                "{body:?}: {message}"
            );
            assert!(!message.contains('\n'), "{message}");
        }
        let message =
            parse("[[disturbances.faults]]\nkind = \"dropout\"\nstart_s = 1.0\nduration_s = 1.0")
                .expect_err("unknown kind");
        assert!(message.contains("unknown variant"), "{message}");
        let message = parse(
            "[[disturbances.faults]]\nkind = \"wrench-dropout\"\nstart_s = 1.0\nduration_s = 0.0",
        )
        .expect_err("zero duration");
        assert!(
            message.starts_with("disturbances.faults[0].duration_s: "),
            "{message}"
        );
        let message =
            parse("[disturbances.model_error]\nmass_fraction = [0.1, 0.1, -1.0, 0.1, 0.1, 0.1]")
                .expect_err("massless link");
        assert!(
            message.starts_with("disturbances.model_error.mass_fraction[2]: "),
            "{message}"
        );
        let message = parse("[sensors]\nqd_factor = 0.5").expect_err("factor below 1");
        assert!(message.starts_with("sensors.qd_factor: "), "{message}");
        let message = parse(
            "[disturbances.noise]\nseed = 1\nq_rad = -1e-3\nqd_rad_s = 0.0\nforce_n = 0.0\nmoment_nm = 0.0",
        )
        .expect_err("negative deviation");
        assert!(
            message.starts_with("disturbances.noise.q_rad: "),
            "{message}"
        );
    }

    #[test]
    fn the_real_loop_parses_and_refuses_bad_values_in_one_line() {
        let (_, d) = parse(
            "[disturbances]\nmeasurement_delay_s = 0.002\nactuation_delay_s = 0.001\n\
             [disturbances.friction]\nviscous_nm_s_rad = [0.1, 0.1, 0.1, 0.1, 0.1, 0.2]\n\
             coulomb_tau_max_fraction = 0.02\n\
             [disturbances.torque_ripple]\nfraction = [0.01, 0.0, 0.0, 0.0, 0.0, 0.05]\ncycles_per_rad = 6.0\n\
             [disturbances.lost_measurements]\nseed = 2\nprobability = 0.01\nburst = 3\n",
        )
        .unwrap();
        let r = d.real_loop;
        assert_eq!((r.measurement_delay, r.actuation_delay), (2, 1));
        // 2 % of tau_max = 50 N·m.
        assert!((r.joints.coulomb[0] - 1.0).abs() < 1e-12 && r.joints.viscous[5] == 0.2);
        assert_eq!(r.joints.ripple[5], 0.05);
        assert_eq!(r.lost.unwrap().burst, 3);
        assert!(!d.is_none());
        for (text, field) in [
            (
                "[disturbances]\nmeasurement_delay_s = -0.001",
                "disturbances.measurement_delay_s",
            ),
            (
                "[disturbances]\nmeasurement_delay_s = 0.0015",
                "disturbances.measurement_delay_s",
            ),
            (
                "[disturbances]\nactuation_delay_s = 0.06",
                "disturbances.actuation_delay_s",
            ),
            (
                "[disturbances.friction]\nviscous_nm_s_rad = [0.1, 0.1]",
                "disturbances.friction.viscous_nm_s_rad",
            ),
            (
                "[disturbances.friction]\ncoulomb_nm = [1.0, 1.0, -1.0, 1.0, 1.0, 1.0]",
                "disturbances.friction.coulomb_nm[2]",
            ),
            (
                "[disturbances.friction]\ncoulomb_nm = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\ncoulomb_tau_max_fraction = 0.1",
                "disturbances.friction",
            ),
            (
                "[disturbances.torque_ripple]\nfraction = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]\ncycles_per_rad = 1.0",
                "disturbances.torque_ripple.fraction[0]",
            ),
            (
                "[disturbances.lost_measurements]\nseed = 1\nprobability = 1.5",
                "disturbances.lost_measurements.probability",
            ),
            (
                "[disturbances.lost_measurements]\nseed = 1\nprobability = 0.1\nburst = 0",
                "disturbances.lost_measurements.burst",
            ),
            (
                "[disturbances.model_error]\narmature_fraction = [0.0, -1.0, 0.0, 0.0, 0.0, 0.0]",
                "disturbances.model_error.armature_fraction[1]",
            ),
        ] {
            let message = parse(text).expect_err(text);
            assert!(
                message.starts_with(&format!("{field}: ")),
                "{text:?}: {message}"
            );
            assert!(!message.contains('\n'), "{message}");
        }
    }

    #[test]
    fn the_plant_robot_scales_mass_and_inertia_and_keeps_the_centre_of_mass() {
        let robot = Robot::from_toml_str(crate::robot::generated::ROBOT_TOML).unwrap();
        let error = ModelError {
            mass_fraction: [0.1, -0.1, 0.2, 0.0, 0.5, -0.5],
            armature_fraction: [0.2, 0.0, -0.2, 0.0, 0.0, 0.5],
        };
        let plant = error.plant_robot(&robot);
        for ((a, b), f) in robot
            .links
            .iter()
            .zip(&plant.links)
            .zip(error.mass_fraction)
        {
            assert!((b.mass - (1.0 + f) * a.mass).abs() <= 1e-15 * a.mass.max(1.0));
            assert_eq!(a.com, b.com);
            for k in 0..6 {
                assert!((b.inertia[k] - (1.0 + f) * a.inertia[k]).abs() <= 1e-15);
            }
        }
        for ((a, b), g) in robot
            .links
            .iter()
            .zip(&plant.links)
            .zip(error.armature_fraction)
        {
            assert!((b.armature_inertia() - (1.0 + g) * a.armature_inertia()).abs() <= 1e-15);
        }
        assert!(plant.validate().is_ok());
        assert_eq!(crate::robot::registry::Which::of(&plant), None);
    }
}
