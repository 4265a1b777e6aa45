//! The controller's measurement checks and its safe torque (module documentation of [`crate::control`],
//! "Faults").

use super::controller::{Controller, Measurement, Torque};
use nalgebra::SMatrix;

use super::functions::{ControlFunctions, DynamicsView};
use super::{FaultSet, JointVector, LoggedMode};

impl<F: ControlFunctions<NQ, NP>, const NQ: usize, const NP: usize> Controller<F, NQ, NP> {
    /// Checks `m` against the sensors' ranges (module documentation, "Faults"): the faults found, the
    /// safe torque's joint rates, and whether the law may run. Keeps the last valid angles (dead-reckoned)
    /// and wrench.
    pub(super) fn check_measurement(
        &mut self,
        m: &Measurement<NQ>,
        wrench_sampled: bool,
    ) -> (FaultSet, JointVector<NQ>, bool) {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let (q_finite, qd_finite) = (finite(m.q.as_slice()), finite(m.qd.as_slice()));
        let wrench_finite = !wrench_sampled || finite(m.wrench.as_slice());
        let q_valid = self.sensors.q_valid(&m.q);
        let qd_valid = self.sensors.qd_valid(&m.qd);
        let wrench_valid = wrench_sampled && self.sensors.wrench_valid(&m.wrench);
        let mut faults = FaultSet::NONE;
        if !(m.t.is_finite() && q_finite && qd_finite && wrench_finite) {
            faults |= FaultSet::NON_FINITE;
        }
        if (q_finite && !q_valid)
            || (qd_finite && !qd_valid)
            || (wrench_finite && wrench_sampled && !wrench_valid)
        {
            faults |= FaultSet::OUT_OF_RANGE;
        }
        if !wrench_sampled {
            faults |= FaultSet::WRENCH_DROPOUT;
        }
        // The safe torque's readings, joint by joint (module documentation, "Faults").
        let previous = self.previous_q.replace((m.t, m.q));
        let sensors = self.sensors;
        let mut qd_safe = JointVector::<NQ>::zeros();
        for i in 0..NQ {
            let angle_valid = sensors.q_joint_valid(i, m.q[i]);
            let rate_valid = sensors.qd_joint_valid(i, m.qd[i]);
            if angle_valid {
                self.last_good_q[i] = m.q[i];
            } else if let Some((t, _)) = previous
                && rate_valid
                && m.t > t
            {
                self.last_good_q[i] += m.qd[i] * (m.t - t);
            }
            qd_safe[i] = if rate_valid {
                m.qd[i]
            } else {
                match previous {
                    // A joint faster than the range is damped at the range's rate, not left undamped:
                    // two valid angles are evidence the rate sensor lacks.
                    Some((t, q)) if angle_valid && sensors.q_joint_valid(i, q[i]) && m.t > t => {
                        let limit = sensors.qd_max[i];
                        Some((m.q[i] - q[i]) / (m.t - t))
                            .filter(|rate| rate.is_finite())
                            .map_or(0.0, |rate| rate.clamp(-limit, limit))
                    }
                    _ => 0.0,
                }
            };
        }
        if wrench_valid {
            self.last_good_wrench = m.wrench;
        }
        let valid = m.t.is_finite() && q_valid && qd_valid && (wrench_valid || !wrench_sampled);
        (faults, qd_safe, valid)
    }

    /// Each joint's torque clipped to ±tau_max; whether any was.
    pub(super) fn saturate(&self, tau: JointVector<NQ>) -> (JointVector<NQ>, bool) {
        let mut saturated = false;
        let clipped = JointVector::<NQ>::from_fn(|i, _| {
            let limit = self.tau_max[i];
            if tau[i].abs() > limit {
                saturated = true;
            }
            tau[i].clamp(-limit, limit)
        });
        (clipped, saturated)
    }

    /// Gravity compensation and damping (module documentation, "Faults"), at the last valid q and wrench
    /// (the caller has kept them) and at the joint rates `qd`; reports `faults`.
    pub(super) fn safe_torque(
        &mut self,
        m: &Measurement<NQ>,
        faults: FaultSet,
        qd: &JointVector<NQ>,
    ) -> Torque<NQ> {
        if m.t.is_finite() {
            self.fault_since.get_or_insert(m.t);
        }
        self.converged_since = None;
        self.smoothed = None;
        self.real_loop.ramp_start = None;
        let (q, qd) = (self.last_good_q, *qd);
        let dynamics = self.functions.dynamics_set(&q.into(), &qd.into());
        let b = SMatrix::<f64, NQ, NQ>::from_column_slice(dynamics.b());
        let j = SMatrix::<f64, 6, NQ>::from_column_slice(dynamics.j());
        let target = self.safe_target(faults, &q, &dynamics);
        let mut tau = b * (-self.c.get(self.mode) * (qd - target.qd))
            + JointVector::<NQ>::from(*dynamics.c())
            + JointVector::<NQ>::from(*dynamics.g())
            + j.tr_mul(&target.wrench);
        if !tau.iter().all(|x| x.is_finite()) {
            // Only reachable if the model itself fails at a finite state: hold still, torque-free.
            tau = JointVector::<NQ>::zeros();
        }
        let (tau, saturated) = self.saturate(tau);
        self.status.mode = LoggedMode::Fault;
        self.status.nav_mode = self.mode;
        self.status.lyapunov = f64::NAN;
        self.status.phi = f64::NAN;
        self.status.saturated = saturated;
        self.status.faults = faults;
        Torque(tau)
    }
}
