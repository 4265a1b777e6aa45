//! The controller of a checked scenario: the control core knows nothing of scenario files, so the
//! scenario fills in the core's [`ControllerConfig`] (everything the controller reads, in the robot's base
//! frame) and makes the [`Controller`] on it.

use super::Scenario;
use crate::control::ControlFunctions;
use crate::robot::generated::{Controller, ControllerConfig, NP, NQ};

impl Scenario {
    /// The configuration of the controller: the parameter vector, surface, gains, limits, targets, tracking
    /// reference, force, convergence test and sensors.
    pub fn controller_config(&self) -> ControllerConfig {
        ControllerConfig {
            params: self.params.0,
            surface: self.surface,
            eps_e: self.belt.eps_e(),
            rate_hz: self.control.rate_hz,
            c: self.control.c,
            speed_limit: self.control.speed_limit,
            barrier: self.control.barrier,
            potential_weight: self.control.potential_weight,
            tau_max: self.arm.limits().tau_max,
            approach_target: self.approach_target,
            surface_target: self.surface_target,
            tracking: self.tracking.as_ref().map(|t| t.trajectory),
            force: self.force.desired(),
            force_feedback_gain: self.force_feedback_gain,
            convergence: self.convergence,
            sensors: self.sensors,
            q0: self.q0.q.into(),
            real_loop: self.control.real_loop,
        }
    }

    /// The controller of this scenario on `functions` (its robot's generated ones, or the hand-written
    /// [`crate::navigation::HandWritten`]), at t = 0 in mode Φ. The scenario's checks are the
    /// configuration's (`ControllerConfig::validate` accepts every checked scenario's).
    ///
    /// ```
    /// use surfnav::control::Measurement;
    /// use surfnav::robot::generated::Generated;
    /// let scenario = surfnav::scenario::Scenario::paper().unwrap();
    /// let mut controller = scenario.controller(Generated::default());
    /// // Every period: the measured time, joint angles and rates and the wrench in, the torques out.
    /// let m = Measurement {
    ///     t: 0.0,
    ///     q: scenario.q0.q,
    ///     qd: nalgebra::SVector::zeros(),
    ///     wrench: nalgebra::SVector::zeros(),
    /// };
    /// let tau = controller.step(&m);
    /// assert!(tau.0.iter().all(|t| t.is_finite()));
    /// // Done once mode B has converged and the tracking reference has run through.
    /// assert!(!controller.done(m.t, 1.0));
    /// ```
    pub fn controller<F: ControlFunctions<NQ, NP>>(&self, functions: F) -> Controller<F> {
        Controller::from_config(&self.controller_config(), functions)
    }
}
