//! The scenario's `[disturbances]` as the loop applies them (module documentation of
//! [`crate::simulation`], "Disturbances"): the plant's contact, the measurement noise and the faults.

use nalgebra::SVector;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;

use super::SimulationError;
use crate::control::Measurement;
use crate::plant::PlantConfig;
use crate::robot::model::NQ;
use crate::scenario::{Disturbances, FaultKind, Noise, Scenario, Signal};

/// The plant's configuration: the scenario's substeps and its surface's spring, or the spring, damping and
/// friction of `[disturbances.contact]` (the controller keeps K_e).
pub(super) fn plant_config(scenario: &Scenario) -> Result<PlantConfig, SimulationError> {
    let contact = scenario.disturbances.contact;
    let surface = match contact {
        Some(c) => scenario
            .surface
            .with_stiffness(c.stiffness_scale * scenario.surface.stiffness())
            .map_err(|error| SimulationError::Contact(error.to_string()))?,
        None => scenario.surface,
    };
    Ok(PlantConfig {
        substeps: scenario.control.substeps,
        surface: Some(surface),
        contact_damping: contact.map_or(0.0, |c| c.damping),
        contact_friction: contact.map_or(0.0, |c| c.friction),
    })
}

/// Gaussian measurement noise ([`crate::simulation`], "Disturbances").
#[derive(Debug)]
pub(super) struct NoiseSource {
    noise: Noise,
    rng: Pcg64,
}

impl NoiseSource {
    /// The noise of `noise`, its generator seeded with the scenario's seed.
    pub(super) fn new(noise: Noise) -> Self {
        NoiseSource {
            noise,
            rng: Pcg64::seed_from_u64(noise.seed),
        }
    }

    /// One standard normal draw.
    fn draw(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    /// Adds one period's noise to `m`.
    pub(super) fn apply(&mut self, m: &mut Measurement<NQ>) {
        let n = self.noise;
        for i in 0..NQ {
            m.q[i] += n.q * self.draw();
        }
        for i in 0..NQ {
            m.qd[i] += n.qd * self.draw();
        }
        for k in 0..6 {
            m.wrench[k] += if k < 3 { n.force } else { n.moment } * self.draw();
        }
    }
}

/// What the faults active at time `t` do to the measurement `m`: whether the wrench is withheld, and the
/// actuator limits (None: no limit).
pub(super) fn inject_faults(
    disturbances: &Disturbances,
    t: f64,
    m: &mut Measurement<NQ>,
) -> (bool, Option<SVector<f64, NQ>>) {
    let mut dropout = false;
    let mut limits: Option<SVector<f64, NQ>> = None;
    for fault in disturbances.faults.iter().filter(|f| f.active(t)) {
        match fault.kind {
            FaultKind::Reading {
                signal,
                index,
                value,
            } => match signal {
                Signal::Q => m.q[index] = value,
                Signal::Qd => m.qd[index] = value,
                Signal::Wrench => m.wrench[index] = value,
            },
            FaultKind::WrenchDropout => dropout = true,
            FaultKind::TorqueLimit { joint, limit } => {
                let l = limits.get_or_insert_with(|| SVector::repeat(f64::INFINITY));
                l[joint] = l[joint].min(limit);
            }
        }
    }
    (dropout, limits)
}
