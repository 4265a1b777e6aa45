//! The switched controller itself: [`Controller`] and what it reads and reports each period (the module
//! documentation of [`crate::control`] says what one period does).

#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::ComplexField;
use nalgebra::{Matrix3, SVector, Vector3};

use super::config::ControllerConfig;
use super::error::ConfigError;
use super::force::{ForceLoop, Reading, STIFFNESS_MIN_FORCE_FRACTION};
use nalgebra::SMatrix;

use super::functions::{
    ControlFunctions, DynamicsView, NavField, ParamLayout, TrackingField, matrix, pose_parts,
};
use super::laws::{Dissipation, dissipative_force, saddle_set_p1};
use super::loop_state::LoopState;
use super::pacing::ReferenceClock;
use super::shaping;
use super::trajectory::Trajectory;
use super::types::ReferenceSample;
use super::types::{
    Convergence, JointMatrix, JointVector, Pose, Sensors, angle_between, bad_regions,
};
use super::{FaultSet, LoggedMode, Mode, PerMode};
use crate::surface::Ellipsoid;

/// A mode's generated navigation function at one state: modes Φ and B, or tracking.
enum ModeField<const NQ: usize> {
    Field(NavField<NQ>),
    Tracking(TrackingField<NQ>),
}

impl<const NQ: usize> ModeField<NQ> {
    /// The belt distance h at the state.
    fn h(&self) -> f64 {
        match self {
            ModeField::Field(o) => o.h,
            ModeField::Tracking(o) => o.h,
        }
    }
}

/// What the controller reads at the start of a control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const NQ: usize> {
    /// Time, s.
    pub t: f64,
    /// Joint angles, rad.
    pub q: JointVector<NQ>,
    /// Joint rates, rad/s.
    pub qd: JointVector<NQ>,
    /// The wrench F of eq. (1) the end effector exerts on the environment, [force; moment] (N, N·m, base
    /// frame), as the force sensor reads it.
    pub wrench: SVector<f64, 6>,
}

/// Joint torques for one control period, N·m: finite and within the robot file's `tau_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torque<const NQ: usize>(pub JointVector<NQ>);

/// What the controller did in its last period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Status {
    /// The mode of the period, or [`LoggedMode::Fault`] when the safe torque was applied.
    pub mode: LoggedMode,
    /// The navigation mode the controller is in (also during a fault).
    pub nav_mode: Mode,
    /// Whether this period is the first of its navigation mode (V jumps at a switch).
    pub switched: bool,
    /// V = φ + ½‖q̇ − f‖² of the current mode (NaN during a fault).
    pub lyapunov: f64,
    /// φ of the current mode (NaN during a fault).
    pub phi: f64,
    /// h, m.
    pub h: f64,
    /// End-effector position, m (base frame).
    pub position: Vector3<f64>,
    /// End-effector orientation (base frame).
    pub rotation: Matrix3<f64>,
    /// The position steered to: p_d1, p_d2 or p_d(t), m (base frame).
    pub reference: Vector3<f64>,
    /// Whether the tracking reference is inside a bad region (false outside tracking).
    pub reference_in_bad_region: bool,
    /// Distance from the tracking reference to the nearest bad region's ball, m (∞ outside tracking or
    /// without bad regions; negative inside one).
    pub reference_bad_region_distance: f64,
    /// F^d at this time, N.
    pub desired_force: f64,
    /// Whether F_T was nonzero (the end effector in I′).
    pub dissipating: bool,
    /// Whether the force loop moved ε⊥ this period (φ, and V with it, changed with its target).
    pub adapted: bool,
    /// Whether some joint's torque was clipped at `tau_max`.
    pub saturated: bool,
    /// Whether the torque-rate limit shortened the change of some joint's torque.
    pub rate_limited: bool,
    /// What was wrong with the measurement or the law this period (module documentation, "Faults").
    pub faults: FaultSet,
}

/// Times of the controller's events.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Events {
    /// First switch Φ → B, s.
    pub first_switch: Option<f64>,
    /// Number of switches Φ → B.
    pub switches: u32,
    /// When mode B converged (the start of the hold that led to tracking, or that completed), s.
    pub surface_converged: Option<f64>,
    /// When the convergence of mode B had held for the hold time, s.
    pub surface_done: Option<f64>,
    /// When tracking started, s.
    pub tracking_start: Option<f64>,
    /// Periods spent waiting in B after convergence because the state was in P₁.
    pub p1_waits: u64,
    /// ε₁ of the saddle test at the start of tracking.
    pub eps_1: Option<f64>,
}

/// The switched controller of one scenario (module documentation) for a robot of `NQ` joints, on the
/// functions `F`: a generated robot's (its unit type in `surfnav-generated`), or any other
/// [`ControlFunctions`] of the same dimensions (the hand-written reference, CasADi's C).
#[derive(Debug, Clone)]
pub struct Controller<F, const NQ: usize, const NP: usize> {
    pub(super) functions: F,
    pub(super) params: [f64; NP],
    pub(super) delta: f64,
    pub(super) eps_e: f64,
    pub(super) stiffness: f64,
    /// The surface, for the normal along which the force is measured and g′ moves.
    pub(super) surface: Ellipsoid,
    /// The force loop, its gain per mode (`force.feedback_gain`, 1/s) and the control period it integrates
    /// over, s.
    pub(super) force_loop: ForceLoop,
    pub(super) force_gain: PerMode<f64>,
    pub(super) period: f64,
    /// The outward normal at p_d2, along which the force loop moves it.
    pub(super) normal_d2: Vector3<f64>,
    pub(super) c: PerMode<f64>,
    pub(super) gain: PerMode<f64>,
    pub(super) speed_limit: PerMode<f64>,
    pub(super) barrier: bool,
    pub(super) potential_weight: f64,
    pub(super) tau_max: [f64; NQ],
    pub(super) approach_target: Pose,
    pub(super) surface_target: Pose,
    pub(super) tracking: Option<Trajectory>,
    /// F^d of modes Φ and B, N.
    pub(super) force: f64,
    pub(super) convergence: Convergence,
    pub(super) mode: Mode,
    pub(super) mode_start: f64,
    pub(super) fresh: bool,
    pub(super) converged_since: Option<f64>,
    pub(super) sensors: Sensors<NQ>,
    pub(super) last_good_q: JointVector<NQ>,
    /// The last period's measured (t, q).
    pub(super) previous_q: Option<(f64, JointVector<NQ>)>,
    /// The last valid wrench, held through a dropout or an invalid reading.
    pub(super) last_good_wrench: SVector<f64, 6>,
    /// Time spent in the safe torque, s, up to the start of the current fault ...
    pub(super) fault_time: f64,
    /// ... which started at this time, s.
    pub(super) fault_since: Option<f64>,
    /// `fault_time` when the current mode started, and when tracking started.
    pub(super) fault_time_at_mode_start: f64,
    pub(super) fault_time_at_tracking_start: f64,
    /// The tracking reference's clock, paced near bad regions (`tracking.slow_near_bad_regions`).
    pub(super) clock: ReferenceClock,
    /// α of the convergence filter (0: none), and its state: p, R and the contact force.
    pub(super) smoothing: f64,
    pub(super) smoothed: Option<(Vector3<f64>, Matrix3<f64>, Vector3<f64>)>,
    pub(super) events: Events,
    pub(super) status: Status,
    /// The real loop: its delay, the last commands and reading, the torque-rate limit.
    pub(super) real_loop: LoopState<NQ>,
}

impl<F: ControlFunctions<NQ, NP>, const NQ: usize, const NP: usize> Controller<F, NQ, NP> {
    /// The controller of `config` on `functions`, starting in mode Φ at t = 0 with the arm at
    /// `config.q0`; the configuration's first invalid value as the error.
    ///
    /// The three calls of a user's own loop: this, [`Controller::step`] every period, and
    /// [`Controller::done`] (`examples/embed.rs` runs one against the plant; docs/embedding.md).
    pub fn new(config: &ControllerConfig<NQ, NP>, functions: F) -> Result<Self, ConfigError> {
        config.validate::<F::Robot>()?;
        Ok(Controller::from_config(config, functions))
    }

    /// The controller of a configuration that [`ControllerConfig::validate`] accepts (a checked scenario's,
    /// which the std crate's scenario layer makes), without checking it again; [`Controller::new`] checks.
    pub fn from_config(config: &ControllerConfig<NQ, NP>, functions: F) -> Self {
        let delta = config.delta::<F::Robot>();
        Controller {
            functions,
            params: config.params,
            delta,
            eps_e: config.eps_e,
            stiffness: config.surface.stiffness(),
            surface: config.surface,
            // −δ/4 ≤ ε⊥ ≤ 3δ/4 keeps g within the belt with a margin (docs/navigation.md, "Force feedback").
            clock: ReferenceClock::new(),
            force_loop: ForceLoop::new(-0.25 * delta, 0.75 * delta),
            force_gain: config.force_feedback_gain,
            period: 1.0 / config.rate_hz,
            normal_d2: config
                .surface
                .normal_at(&config.surface_target.position)
                .unwrap_or_else(Vector3::zeros),
            c: config.c,
            gain: config.gain::<F::Robot>(),
            speed_limit: config.speed_limit,
            barrier: config.barrier,
            potential_weight: config.potential_weight,
            tau_max: config.tau_max,
            approach_target: config.approach_target,
            surface_target: config.surface_target,
            tracking: config.tracking,
            force: config.force,
            convergence: config.convergence,
            mode: Mode::Approach,
            mode_start: 0.0,
            fresh: true,
            converged_since: None,
            sensors: config.sensors,
            last_good_q: config.q0.into(),
            previous_q: None,
            last_good_wrench: SVector::zeros(),
            fault_time: 0.0,
            fault_since: None,
            fault_time_at_mode_start: 0.0,
            fault_time_at_tracking_start: 0.0,
            smoothing: if config.sensors.convergence_filter > 0.0 {
                1.0 - (-1.0 / (config.rate_hz * config.sensors.convergence_filter)).exp()
            } else {
                0.0
            },
            smoothed: None,
            events: Events::default(),
            status: Status {
                mode: LoggedMode::Approach,
                nav_mode: Mode::Approach,
                switched: true,
                lyapunov: f64::NAN,
                phi: f64::NAN,
                h: f64::NAN,
                position: Vector3::zeros(),
                rotation: Matrix3::identity(),
                reference: config.approach_target.position,
                reference_in_bad_region: false,
                reference_bad_region_distance: f64::INFINITY,
                desired_force: config.force,
                dissipating: false,
                adapted: false,
                saturated: false,
                rate_limited: false,
                faults: FaultSet::NONE,
            },
            real_loop: LoopState::new(config.real_loop),
        }
    }

    /// What the last period did.
    pub fn status(&self) -> &Status {
        &self.status
    }

    /// The events so far.
    pub fn events(&self) -> &Events {
        &self.events
    }

    /// The navigation mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Whether the task is complete: tracking over (with its settle time `settle`, s) or, without tracking,
    /// mode B converged for its hold time.
    pub fn done(&self, t: f64, settle: f64) -> bool {
        match (&self.tracking, self.events.tracking_start) {
            (Some(tr), Some(start)) => {
                self.clock
                    .time(t - start - self.fault_time_since(self.fault_time_at_tracking_start, t))
                    >= tr.duration() + settle
            }
            (None, _) => self.events.surface_done.is_some(),
            (Some(_), None) => false,
        }
    }

    /// Time spent in the current mode at time `t`, s, less the time in the safe torque (module
    /// documentation, "Faults").
    pub fn time_in_mode(&self, t: f64) -> f64 {
        t - self.mode_start - self.fault_time_since(self.fault_time_at_mode_start, t)
    }

    /// Time in the safe torque at time `t` since the total was `mark`, s, the current fault included.
    fn fault_time_since(&self, mark: f64, t: f64) -> f64 {
        let ongoing = self.fault_since.map_or(0.0, |since| t - since);
        self.fault_time + ongoing - mark
    }

    fn switch_to(&mut self, mode: Mode, t: f64) {
        self.smoothed = None;
        if mode == Mode::Surface && self.mode == Mode::Approach {
            self.events.switches += 1;
            self.events.first_switch.get_or_insert(t);
        }
        self.mode = mode;
        self.mode_start = t;
        self.fault_time_at_mode_start = self.fault_time;
        self.fresh = true;
        self.converged_since = None;
    }

    /// One control period: the torque for the measurement `m` (module documentation). Allocates nothing.
    pub fn step(&mut self, m: &Measurement<NQ>) -> Torque<NQ> {
        self.step_real(m, true)
    }

    /// One control period in which the force sensor gave no sample: `m.wrench` is not read, the last valid
    /// wrench is held (module documentation, "Faults"). Allocates nothing.
    pub fn step_without_wrench(&mut self, m: &Measurement<NQ>) -> Torque<NQ> {
        self.step_real(m, false)
    }

    pub(super) fn step_sensed(&mut self, m: &Measurement<NQ>, wrench_sampled: bool) -> Torque<NQ> {
        let (faults, qd_safe, valid) = self.check_measurement(m, wrench_sampled);
        if !valid {
            return self.safe_torque(m, faults, &qd_safe);
        }
        if let Some(since) = self.fault_since.take() {
            // The first valid period after the safe torque: the fault's time is paused time.
            self.fault_time += m.t - since;
        }
        let wrench = self.last_good_wrench;
        let q: [f64; NQ] = m.q.into();
        let qd: [f64; NQ] = m.qd.into();
        let dynamics = self.functions.dynamics_set(&q, &qd);
        let (position, rotation) = pose_parts(dynamics.t_ee());

        let (reference, eps_perp, adapted, reading) =
            self.reference_and_depth(m.t, &position, wrench_sampled);
        // The mode's navigation function first, with F_T as if h were last period's: its h is what
        // `belt_distance` gives (the same formula of q and the parameters, equal to the bit), which picks
        // the mode and F_T. Only a period whose mode or F_T differ from the guess evaluates it again.
        let f_t_guess = self.field_input(&m.qd, self.status.h, eps_perp);
        let (guess_mode, guess) = (self.mode, self.field(m, &f_t_guess, &reference));
        let h = guess.h();
        // K̂'s reading while the loop is on: f_n at the penetration d = δ + ε⊥ − h (h = d(p) + δ + ε⊥
        // inside g, "Force feedback" in docs/navigation.md).
        if let Reading::Contact(f_n) = reading
            && self.mode == Mode::Surface
            && self.force_gain.get(self.mode) > 0.0
        {
            self.force_loop
                .observe(f_n, self.delta + eps_perp - h, reference.force, self.period);
        }
        let fresh_force = wrench_sampled.then(|| wrench.fixed_rows::<3>(0).into_owned());
        self.switching(m, h, fresh_force, &position, &rotation);

        let f_t = self.field_input(&m.qd, h, eps_perp);
        let same = |a: &JointVector<NQ>, b: &JointVector<NQ>| {
            a.iter()
                .zip(b.iter())
                .all(|(x, y)| x.to_bits() == y.to_bits())
        };
        let field = if self.mode == guess_mode && same(&f_t, &f_t_guess) {
            guess
        } else {
            self.field(m, &f_t, &reference)
        };
        let (phi, potential, f, u) = match field {
            ModeField::Field(o) => {
                let ramp = self.field_ramp(m.t);
                self.law_8(m, h, eps_perp, &f_t, &o, ramp)
            }
            ModeField::Tracking(o) => self.law_10(m, &f_t, &o),
        };
        let switched = core::mem::replace(&mut self.fresh, false);
        let (in_region, region_distance) = self.bad_region_distance(&reference.position);
        self.status = Status {
            mode: logged(self.mode),
            nav_mode: self.mode,
            switched,
            lyapunov: potential + 0.5 * (m.qd - f).norm_squared(),
            phi,
            h,
            position,
            rotation,
            reference: reference.position,
            reference_in_bad_region: in_region,
            reference_bad_region_distance: region_distance,
            desired_force: reference.force,
            dissipating: f_t != JointVector::<NQ>::zeros(),
            adapted,
            saturated: false,
            rate_limited: false,
            faults,
        };
        if !(phi.is_finite() && u.iter().all(|x| x.is_finite())) {
            return self.safe_torque(m, faults | FaultSet::NAVIGATION, &m.qd);
        }
        // τ = B u + C q̇ + g + Jᵀ F.
        let b = SMatrix::<f64, NQ, NQ>::from_column_slice(dynamics.b());
        let j = SMatrix::<f64, 6, NQ>::from_column_slice(dynamics.j());
        let bu = b * u;
        let wrench = self.feedforward_wrench(wrench, reading, &position, reference.force);
        let rest =
            JointVector::from(*dynamics.c()) + JointVector::from(*dynamics.g()) + j.tr_mul(&wrench);
        if !(bu + rest).iter().all(|x| x.is_finite()) {
            // Finite terms can still sum to ∞ − ∞ (q̇ near f64::MAX passes no range check of its own
            // when the sensor limits are set that wide): never clip a NaN into the actuators.
            return self.safe_torque(m, faults | FaultSet::NAVIGATION, &m.qd);
        }
        // Within tau_max by shortening B u as a whole (module documentation, "Torque limits").
        let (tau, saturated) = shaping::scale_to_limits(&bu, &rest, &self.tau_max);
        self.status.saturated = saturated;
        Torque(tau)
    }

    /// The wrench of the law's Jᵀ F: `wrench` as read, or with `control.desired_force_feedforward` and a
    /// contact reading f_n its normal part −f_n N replaced by −F^d N (`desired`, N): the sensor's noise
    /// then stays out of the torque, and f_n − F^d acts as the contact's own spring about the depth of F^d,
    /// which the force loop puts at ε⊥ (docs/navigation.md, "The real loop").
    fn feedforward_wrench(
        &self,
        wrench: SVector<f64, 6>,
        reading: Reading,
        position: &Vector3<f64>,
        desired: f64,
    ) -> SVector<f64, 6> {
        let normal = self.surface.normal_at(position);
        match (reading, normal) {
            (Reading::Contact(f_n), Some(n)) if self.real_loop.config.desired_force_feedforward => {
                let mut out = wrench;
                let force = wrench.fixed_rows::<3>(0) + n * (f_n - desired);
                out.fixed_rows_mut::<3>(0).copy_from(&force);
                out
            }
            _ => wrench,
        }
    }

    /// The reference of this period and ε⊥ after one step of the force loop (the force profile moves g′
    /// during tracking, and the force loop with it: "Force feedback" in docs/navigation.md), written into
    /// the parameter vector; whether the loop moved ε⊥; and what it read.
    fn reference_and_depth(
        &mut self,
        t: f64,
        position: &Vector3<f64>,
        wrench_sampled: bool,
    ) -> (ReferenceSample, f64, bool, Reading) {
        let mut reference = self.reference(t);
        let wrench = self.last_good_wrench;
        // The normal only when the loop reads the force (not in mode Φ, not in a dropout).
        let reading = if !wrench_sampled || self.mode == Mode::Approach {
            Reading::Hold
        } else {
            // In contact by the kinematics (I′) or by the force itself: a tool of some size, or a
            // surface a little off its model, touches before the tool point reaches g, and a loop that
            // took that for no contact would sink g′ in while the force rose.
            match self.surface.normal_at(position) {
                Some(n) => {
                    let f_n = -n.dot(&wrench.fixed_rows::<3>(0));
                    if self.status.dissipating
                        || f_n > STIFFNESS_MIN_FORCE_FRACTION * reference.force
                    {
                        Reading::Contact(f_n)
                    } else {
                        Reading::Free
                    }
                }
                None => Reading::Free,
            }
        };
        let (eps_perp, adapted) = self.force_loop.depth(
            reference.force,
            self.stiffness,
            reading,
            self.force_gain.get(self.mode),
            self.period,
        );
        self.params[<F::Robot as ParamLayout>::EPS_PERP.start] = eps_perp;
        if self.force_gain.surface > 0.0 || self.force_gain.tracking > 0.0 {
            let offset = self.force_loop.shift();
            let p_d2 = self.surface_target_position();
            self.params[<F::Robot as ParamLayout>::TARGET_SURFACE_POSITION]
                .copy_from_slice(p_d2.as_slice());
            match self.mode {
                Mode::Surface => reference.position = p_d2,
                Mode::Tracking => {
                    if let Some(n) = self.surface.normal_at(&reference.position) {
                        reference.position -= n * offset;
                    }
                }
                Mode::Approach => {}
            }
        }
        (reference, eps_perp, adapted, reading)
    }

    /// The generated fields' input f_t = F_T/K of the current mode at belt distance `h`: the field is then
    /// f = −K∇φ + F_T, the paper's eq. (6) with the gain on the navigation gradient only (module
    /// documentation, "Dissipation").
    fn field_input(&self, qd: &JointVector<NQ>, h: f64, eps_perp: f64) -> JointVector<NQ> {
        dissipative_force(qd, h, self.delta, eps_perp) / self.gain.get(self.mode)
    }

    /// The current mode's generated navigation function at the measurement, with input `f_t` (tracking at
    /// `reference`).
    fn field(
        &mut self,
        m: &Measurement<NQ>,
        f_t: &JointVector<NQ>,
        reference: &ReferenceSample,
    ) -> ModeField<NQ> {
        let (q, qd, f_t): ([f64; NQ], [f64; NQ], [f64; NQ]) =
            (m.q.into(), m.qd.into(), (*f_t).into());
        match self.mode {
            Mode::Approach => {
                ModeField::Field(self.functions.nav_approach(&q, &qd, &f_t, &self.params))
            }
            Mode::Surface => {
                ModeField::Field(self.functions.nav_surface(&q, &qd, &f_t, &self.params))
            }
            Mode::Tracking => ModeField::Tracking(self.functions.nav_tracking(
                &q,
                &qd,
                &f_t,
                &self.params,
                &reference.position.into(),
                &reference.velocity.into(),
                &reference.acceleration.into(),
            )),
        }
    }

    /// Law (8) of modes Φ and B for V = λP + ½‖q̇ − f‖², with ḟ's term through F_T(q̇) (docs/navigation.md,
    /// "The potential's weight" and "ḟ and F_T"), on the barrier and the speed-bounded field when set, from
    /// the mode's navigation function `o`: φ (P with the barrier), λφ, the field f and u.
    fn law_8(
        &self,
        m: &Measurement<NQ>,
        h: f64,
        eps_perp: f64,
        f_t: &JointVector<NQ>,
        o: &NavField<NQ>,
        ramp: (f64, f64),
    ) -> (f64, f64, JointVector<NQ>, JointVector<NQ>) {
        let gain = self.gain.get(self.mode);
        let (mut phi, mut grad) = (o.phi, JointVector::from(o.grad));
        let (mut f0, mut df0) = (JointVector::from(o.f), JointVector::from(o.df_dq_qd));
        if self.barrier {
            // φ ≥ 1 leaves NaN, which the caller turns into a navigation fault.
            (phi, grad, f0, df0) = shaping::log_barrier(phi, &grad, &df0, &m.qd, f_t, gain)
                .unwrap_or((f64::NAN, grad, f0, df0));
        }
        let (f, df, k) =
            shaping::speed_bounded(&grad, &f0, &df0, gain, self.speed_limit.get(self.mode));
        // Raised from rest under a rate limit: f = r f̄, ḟ = r ḟ̄ + ṙ f̄ keep V̇ ≤ 0 for any r ≥ 0.
        let (r, r_dot) = ramp;
        let (f, df, k) = (f * r, df * r + f * r_dot, k * r);
        let g = grad - f_t;
        let lambda = self.potential_weight;
        let dissipation = Dissipation::at(&m.qd, h, self.delta, eps_perp);
        let u = shaping::law_through_dissipation(
            &df,
            &g,
            &(m.qd - f),
            k,
            dissipation.as_ref(),
            lambda,
            self.c.get(self.mode),
        );
        (phi, lambda * phi, f, u)
    }

    /// Law (10) of tracking, u = −c(q̇ − f) + (∂f/∂q)q̇ + ∂f/∂t − g, from φ_tr's function `o` at the
    /// period's reference: φ_tr (twice: it is V's potential part), the field f_tr and u.
    fn law_10(
        &self,
        m: &Measurement<NQ>,
        f_t: &JointVector<NQ>,
        o: &TrackingField<NQ>,
    ) -> (f64, f64, JointVector<NQ>, JointVector<NQ>) {
        let (f, g) = (JointVector::from(o.f), JointVector::from(o.grad) - f_t);
        let u = -self.c.tracking * (m.qd - f)
            + JointVector::from(o.df_dq_qd)
            + JointVector::from(o.df_dt)
            - g;
        (o.phi, o.phi, f, u)
    }

    /// The mode transitions of this period (module documentation); `force` is the measured contact force,
    /// `None` in a dropout.
    fn switching(
        &mut self,
        m: &Measurement<NQ>,
        h: f64,
        force: Option<Vector3<f64>>,
        p: &Vector3<f64>,
        r: &Matrix3<f64>,
    ) {
        let delta = self.delta;
        let in_belt = (0.0..=2.0 * delta).contains(&h);
        match self.mode {
            Mode::Approach => {
                if (0.0..=(2.0 - self.eps_e) * delta).contains(&h) {
                    self.switch_to(Mode::Surface, m.t);
                }
            }
            Mode::Surface | Mode::Tracking if !in_belt => self.switch_to(Mode::Approach, m.t),
            Mode::Surface => {
                let Some(force) = force else {
                    self.converged_since = None;
                    self.smoothed = None;
                    return;
                };
                let (p, r, force) = self.smooth(p, r, &force);
                let target = &self.surface_target;
                let converged = (p - self.surface_target_position()).norm()
                    <= self.convergence.position
                    && angle_between(&r, &target.rotation) <= self.convergence.orientation
                    && (force.norm() - self.force).abs() <= self.convergence.force;
                if !converged {
                    self.converged_since = None;
                    return;
                }
                let since = *self.converged_since.get_or_insert(m.t);
                if m.t - since < self.convergence.hold {
                    return;
                }
                self.events.surface_converged.get_or_insert(since);
                self.events.surface_done.get_or_insert(m.t);
                if self.tracking.is_some() {
                    if self.in_p1(m, h) {
                        self.events.p1_waits += 1;
                    } else {
                        self.switch_to(Mode::Tracking, m.t);
                        self.events.tracking_start = Some(m.t);
                        self.clock = ReferenceClock::new();
                        self.fault_time_at_tracking_start = self.fault_time;
                    }
                }
            }
            Mode::Tracking => {}
        }
    }

    /// The end-effector position, orientation and contact force through the convergence filter of
    /// [`Sensors::convergence_filter`], x ← x + α(x_measured − x) with α = 1 − exp(−dt/τ), started at the
    /// first measurement of mode B (and again after a fault or a dropout); the measured values without it.
    fn smooth(
        &mut self,
        p: &Vector3<f64>,
        r: &Matrix3<f64>,
        force: &Vector3<f64>,
    ) -> (Vector3<f64>, Matrix3<f64>, Vector3<f64>) {
        if self.smoothing == 0.0 {
            return (*p, *r, *force);
        }
        let a = self.smoothing;
        let next = match self.smoothed {
            None => (*p, *r, *force),
            Some((sp, sr, sf)) => (sp + a * (p - sp), sr + a * (r - sr), sf + a * (force - sf)),
        };
        self.smoothed = Some(next);
        next
    }

    /// Whether the state is in P₁ of φ_tr at the start of tracking (§V-B, Remark 1); sets ε₁.
    // Once per switch B → tracking: inlined into the period, its eigen-sweeps cost every period a few per
    // cent of the control step (measured with examples/latency).
    #[inline(never)]
    fn in_p1(&mut self, m: &Measurement<NQ>, h: f64) -> bool {
        let Some(trajectory) = &self.tracking else {
            return false;
        };
        let r = trajectory.sample(0.0);
        let q: [f64; NQ] = m.q.into();
        let f_t: [f64; NQ] = (dissipative_force(
            &m.qd,
            h,
            self.delta,
            self.params[<F::Robot as ParamLayout>::EPS_PERP.start],
        ) / self.gain.tracking)
            .into();
        let o = self.functions.nav_tracking(
            &q,
            &m.qd.into(),
            &f_t,
            &self.params,
            &r.position.into(),
            &r.velocity.into(),
            &r.acceleration.into(),
        );
        let grad = JointVector::from(o.grad);
        let eps_1 = 0.5 * self.convergence.saddle_eps0.min(grad.norm());
        let hessian: JointMatrix<NQ> = matrix(self.functions.nav_tracking_hessian(
            &q,
            &self.params,
            &r.position.into(),
        ));
        self.events.eps_1 = Some(eps_1);
        saddle_set_p1(&hessian, &grad, eps_1).in_p1
    }

    /// The position reference of the current mode, its derivatives and F^d.
    fn reference(&mut self, t: f64) -> ReferenceSample {
        let fixed = |position: Vector3<f64>, force: f64| ReferenceSample {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
            force,
        };
        let force = self.force;
        match (self.mode, &self.tracking, self.events.tracking_start) {
            (Mode::Tracking, Some(tr), Some(start)) => {
                let elapsed =
                    t - start - self.fault_time_since(self.fault_time_at_tracking_start, t);
                let sample = tr.sample(self.clock.advance(elapsed));
                match tr.slowdown() {
                    Some(slowdown) => {
                        self.clock
                            .pace(slowdown, sample, bad_regions::<F::Robot>(&self.params))
                    }
                    None => sample,
                }
            }
            (Mode::Approach, ..) => fixed(self.approach_target.position, force),
            _ => fixed(self.surface_target.position, force),
        }
    }

    /// p_d2 as mode B steers to it: the scenario's, moved along N by the force loop's Δε.
    fn surface_target_position(&self) -> Vector3<f64> {
        self.surface_target.position - self.normal_d2 * self.force_loop.shift()
    }

    /// Whether `p` is inside a bad region, and its distance to the nearest one's ball (m).
    fn bad_region_distance(&self, p: &Vector3<f64>) -> (bool, f64) {
        if self.mode != Mode::Tracking {
            return (false, f64::INFINITY);
        }
        let d = bad_regions::<F::Robot>(&self.params)
            .map(|b| b.distance(p))
            .fold(f64::INFINITY, f64::min);
        (d < 0.0, d)
    }
}

fn logged(mode: Mode) -> LoggedMode {
    match mode {
        Mode::Approach => LoggedMode::Approach,
        Mode::Surface => LoggedMode::Surface,
        Mode::Tracking => LoggedMode::Tracking,
    }
}
