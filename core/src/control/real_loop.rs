//! The controller's side of a real arm's loop (docs/navigation.md, "The real loop"): the loop's delay it is
//! told (`control.delay_s`), over which it predicts the state it measured with the model's own dynamics;
//! readings that do not arrive; and the torque-rate limit a torque-controlled arm enforces (libfranka stops
//! a controller whose torque changes faster than 1000 N·m/s on a joint), so that no switch of mode and no
//! fault steps the torque.

#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::ComplexField;
use nalgebra::{SMatrix, SVector, Vector3};

use super::FaultSet;
use super::controller::{Controller, Measurement, Torque};
use super::force::STIFFNESS_MIN_FORCE_FRACTION;
use super::functions::{ControlFunctions, DynamicsView, pose_parts};
use super::loop_state::{LoopState, MAX_DELAY_PERIODS, MomentumObserver, Sample};
use super::types::JointVector;

/// The ramp of the field of law (8) under a torque-rate limit, s: from rest the law asks at once for
/// c·B·f (tens of N·m on the shipped arms), a step the limit would stretch into a lag the loop answers
/// with a growing oscillation; the field is raised from 0 over this time instead (docs/navigation.md,
/// "The real loop").
pub const START_RAMP_S: f64 = 0.5;

impl<F: ControlFunctions<NQ, NP>, const NQ: usize, const NP: usize> Controller<F, NQ, NP> {
    /// The ramp r(t) of the field of law (8) and ṙ (1/s): the smoothstep r = 3s² − 2s³, s = (t − t₀)/T,
    /// T = [`START_RAMP_S`], from the first period the law runs (and again after a fault), so that f = r f̄
    /// and ḟ = r ḟ̄ + ṙ f̄ start at zero and the torque at the holding torque; (1, 0) without a rate limit
    /// (the paper's law).
    pub(super) fn field_ramp(&mut self, t: f64) -> (f64, f64) {
        if !self.real_loop.config.torque_rate_limit.is_finite() {
            return (1.0, 0.0);
        }
        let start = *self.real_loop.ramp_start.get_or_insert(t);
        let s = (t - start) / START_RAMP_S;
        if s >= 1.0 || s.is_nan() {
            return (1.0, 0.0);
        }
        let s = s.max(0.0);
        (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s) / START_RAMP_S)
    }

    /// One control period on a reading that arrived: the state predicted over the loop's delay from it
    /// ([`Self::predict`]), the law's torque there, rate-limited.
    pub(super) fn step_real(&mut self, m: &Measurement<NQ>, wrench_sampled: bool) -> Torque<NQ> {
        if self.real_loop.hold.is_none()
            && self.real_loop.config.torque_rate_limit.is_finite()
            && m.q.iter().all(|x| x.is_finite())
        {
            let at = self.functions.dynamics_set(&m.q.into(), &[0.0; NQ]);
            self.real_loop.hold = Some(JointVector::from(*at.g()));
        }
        self.real_loop.last = Some(sample(m));
        self.real_loop.stale = 0;
        if self.real_loop.config.observer_gain > 0.0 {
            self.observe_momentum(m);
        }
        let estimate = self.estimate(m);
        let predicted = self.predict(&estimate, self.real_loop.config.delay_periods);
        let tau = self.step_sensed(&predicted, wrench_sampled);
        self.rate_limited(tau)
    }

    /// One control period whose reading did not arrive (lost on the bus), at time `t` (s): the last
    /// reading that did, predicted over the periods since and the loop's delay, its wrench held (the force
    /// loop and the convergence test wait). Before any reading, the safe torque of the start. Allocates
    /// nothing.
    pub fn step_lost(&mut self, t: f64) -> Torque<NQ> {
        self.real_loop.stale += 1;
        let m = match self.real_loop.last.map(measurement) {
            Some(last) => {
                let ahead = self.real_loop.stale + self.real_loop.config.delay_periods;
                Measurement {
                    t,
                    ..self.predict(&last, ahead)
                }
            }
            None => Measurement {
                t,
                q: self.last_good_q,
                qd: JointVector::zeros(),
                wrench: SVector::zeros(),
            },
        };
        let tau = self.step_sensed(&m, false);
        // The wrench is held as in a dropout, but the controller was told the reading is lost: no fault.
        self.status.faults = self.status.faults.without(FaultSet::WRENCH_DROPOUT);
        self.rate_limited(tau)
    }

    /// The state estimate at the reading `m`: the model's step from the last estimate under the command that
    /// acted over the period (and the observed unexplained torque), corrected towards `m` by α; `m` itself
    /// with α = 1 or before a first estimate.
    fn estimate(&mut self, m: &Measurement<NQ>) -> Measurement<NQ> {
        let alpha = self.real_loop.config.estimate_gain;
        if alpha >= 1.0 {
            return *m;
        }
        let delay = self.real_loop.config.delay_periods;
        let next = match self.real_loop.estimate.map(measurement) {
            Some(last) if self.real_loop.command(delay + 1).is_some() => {
                let before = self.real_loop.clone_shifted(delay + 1);
                let ahead = Measurement {
                    wrench: m.wrench,
                    ..last
                };
                let stepped = self.predict_with(&ahead, 1, &before);
                Measurement {
                    t: m.t,
                    q: stepped.q + alpha * (m.q - stepped.q),
                    qd: stepped.qd + alpha * (m.qd - stepped.qd),
                    wrench: m.wrench,
                }
            }
            _ => *m,
        };
        let next = if next.q.iter().chain(next.qd.iter()).all(|x| x.is_finite()) {
            next
        } else {
            *m
        };
        self.real_loop.estimate = Some(sample(&next));
        next
    }

    /// One step of the momentum observer on the reading `m` (the command that acted since the last reading
    /// is the one of `delay + 1` periods ago).
    fn observe_momentum(&mut self, m: &Measurement<NQ>) {
        let k_o = self.real_loop.config.observer_gain;
        let dt = self.period;
        let at = self.functions.dynamics_set(&m.q.into(), &m.qd.into());
        let b = SMatrix::<f64, NQ, NQ>::from_column_slice(at.b());
        let j = SMatrix::<f64, 6, NQ>::from_column_slice(at.j());
        let known = -JointVector::from(*at.c()) - JointVector::from(*at.g()) - j.tr_mul(&m.wrench);
        let p = b * m.qd;
        let acted = self
            .real_loop
            .command(self.real_loop.config.delay_periods + 1)
            .copied();
        let next = match (self.real_loop.observer, acted) {
            (Some(o), Some(tau)) => {
                // Ḃq̇ over the interval from the change of B between the readings.
                let b_dot_qd = (b - o.b) * o.qd / dt;
                let integral = o.integral + dt * (tau + o.known + b_dot_qd + o.residual);
                let residual = k_o * (p - integral);
                if integral
                    .iter()
                    .chain(residual.iter())
                    .all(|x| x.is_finite())
                {
                    MomentumObserver {
                        integral,
                        residual,
                        b,
                        qd: m.qd,
                        known,
                    }
                } else {
                    o
                }
            }
            _ => MomentumObserver {
                integral: p,
                residual: JointVector::zeros(),
                b,
                qd: m.qd,
                known,
            },
        };
        self.real_loop.observer = Some(next);
    }

    /// `tau` less the observed unexplained torque, within the torque-rate limit of the last command and
    /// tau_max; the status says when the rate limit shortened it.
    fn rate_limited(&mut self, tau: Torque<NQ>) -> Torque<NQ> {
        let mut tau = tau.0;
        if let Some(o) = &self.real_loop.observer {
            for i in 0..NQ {
                tau[i] = (tau[i] - o.residual[i]).clamp(-self.tau_max[i], self.tau_max[i]);
            }
        }
        let (tau, limited) = self.real_loop.limit(tau, self.period);
        self.status.rate_limited = limited;
        Torque(tau)
    }

    /// The reading `m` carried `ahead` control periods forward: eq. (1) integrated by semi-implicit Euler
    /// under the commands of those periods, B(q)q̈ = τ − C − g − JᵀF̂, with the contact force F̂ moved along
    /// the surface normal by K̂ times the predicted change of penetration (linearised through the
    /// Jacobian at the reading). `m` itself without delay or before enough commands.
    pub(super) fn predict(&mut self, m: &Measurement<NQ>, ahead: usize) -> Measurement<NQ> {
        let history = self.real_loop;
        self.predict_with(m, ahead, &history)
    }

    /// [`Self::predict`] under the commands of `history`.
    fn predict_with(
        &mut self,
        m: &Measurement<NQ>,
        ahead: usize,
        history: &LoopState<NQ>,
    ) -> Measurement<NQ> {
        let ahead = ahead.min(MAX_DELAY_PERIODS);
        if ahead == 0 || history.command(ahead).is_none() {
            return *m;
        }
        let dt = self.period;
        let dynamics = self.functions.dynamics_set(&m.q.into(), &m.qd.into());
        let (p0, _) = pose_parts(dynamics.t_ee());
        let jv0 = SMatrix::<f64, 6, NQ>::from_column_slice(dynamics.j())
            .fixed_rows::<3>(0)
            .into_owned();
        let force0 = Vector3::new(m.wrench[0], m.wrench[1], m.wrench[2]);
        let normal = self.surface.normal_at(&p0);
        let stiffness = self.force_loop.stiffness(self.stiffness);
        // A contact only above a fraction of F^d: the noise of a sensor in the air moved by K̂·Δπ would be
        // a stiff surface's force out of nothing.
        let in_contact = STIFFNESS_MIN_FORCE_FRACTION * self.status.desired_force;
        // F̂ at the joint angles q: the reading's force, its normal part moved by K̂·Δπ (Δπ = −N·Δp), never
        // pulling; the reading's force off the surface.
        let force_at = |q: &JointVector<NQ>| -> Vector3<f64> {
            match normal {
                Some(n) if -n.dot(&force0) > in_contact => {
                    let dp = jv0 * (q - m.q);
                    let f_n = -n.dot(&force0);
                    let f_n_new = (f_n - stiffness * n.dot(&dp)).max(0.0);
                    force0 - n * (f_n_new - f_n)
                }
                _ => force0,
            }
        };
        // The observed unexplained torque acts over the prediction too.
        let unexplained = self
            .real_loop
            .observer
            .map_or(JointVector::zeros(), |o| o.residual);
        let (mut q, mut qd) = (m.q, m.qd);
        for k in (1..=ahead).rev() {
            let Some(&tau) = history.command(k) else {
                break;
            };
            let at = self.functions.dynamics_set(&q.into(), &qd.into());
            let b = SMatrix::<f64, NQ, NQ>::from_column_slice(at.b());
            let jv = SMatrix::<f64, 6, NQ>::from_column_slice(at.j())
                .fixed_rows::<3>(0)
                .into_owned();
            let rhs = tau + unexplained
                - JointVector::from(*at.c())
                - JointVector::from(*at.g())
                - jv.tr_mul(&force_at(&q));
            let Some(qdd) = b.cholesky().map(|c| c.solve(&rhs)) else {
                return *m;
            };
            qd += dt * qdd;
            q += dt * qd;
        }
        if !(q.iter().chain(qd.iter()).all(|x| x.is_finite())) {
            return *m;
        }
        let force = force_at(&q);
        let mut wrench = m.wrench;
        wrench[0] = force[0];
        wrench[1] = force[1];
        wrench[2] = force[2];
        Measurement {
            t: m.t,
            q,
            qd,
            wrench,
        }
    }
}

/// `m` as the loop keeps it.
fn sample<const NQ: usize>(m: &Measurement<NQ>) -> Sample<NQ> {
    Sample {
        t: m.t,
        q: m.q,
        qd: m.qd,
        wrench: m.wrench,
    }
}

/// The measurement of a kept reading.
fn measurement<const NQ: usize>(s: Sample<NQ>) -> Measurement<NQ> {
    Measurement {
        t: s.t,
        q: s.q,
        qd: s.qd,
        wrench: s.wrench,
    }
}
