//! The simulated robot: the paper's eq. (1), B(q)q̈ + C(q, q̇) + g(q) + Jᵀ(q)F = τ, integrated by classical
//! RK4, with the surface g as the spring of §IV-A.
//!
//! - The controller runs at a fixed rate; [`Plant::step`] holds its torque τ constant over one control period
//!   (zero-order hold) and integrates [`PlantConfig::substeps`] equal RK4 steps across it (the physics step).
//!   τ is applied as given: saturation at the joint limits is the torque law's job, not the plant's. An
//!   actuator limit below them ([`Plant::set_actuator_limits`], a drive's current limit: the scenario's
//!   torque-limit fault) clips it, and the plant says so ([`Plant::clipped`]).
//! - Contact ([`ContactModel`], [`penetration`]): with d the exact signed distance of the end effector p to g
//!   (positive outside) and N the outward normal at its foot point, the penetration is π = max(0, −d) and the
//!   surface pushes the end effector with K_e·π·N. Eq. (1)'s F is the wrench the end effector exerts on the
//!   environment, so F = [−K_e·π·N; 0]: the force sensor's reading, [`Plant::measured_wrench`]. An optional
//!   viscous term ([`PlantConfig::contact_damping`], default 0, the paper's pure spring) makes the contact
//!   lossy, and Coulomb friction ([`PlantConfig::contact_friction`], default 0) opposes sliding, smoothed at
//!   low speed ([`FRICTION_SMOOTHING_SPEED`]).
//! - A [`PhysicsObserver`] (the [`CollisionMonitor`]) sees the state after every physics step, not only every
//!   control period.
//!
//! - Joint friction and torque ripple ([`JointLosses`], [`Plant::set_joint_losses`], none by default) act
//!   between the drive and the link at every RK4 stage.
//!
//! Everything is in the robot's base frame. The model has no joint stops.
//!
//! Cost: per physics step, four evaluations of the model ([`PlantDynamics::terms`]) and four 6×6 Cholesky
//! solves. The terms at the end state of a step are kept: they are the next step's first RK4 stage (they do
//! not depend on τ) and give the measured wrench, so a step costs no more than the four stages. Nothing
//! allocates.

mod contact;
mod dynamics;
mod joint;
pub mod monitor;

pub use contact::{ContactModel, ContactState, FRICTION_SMOOTHING_SPEED, Penetration, penetration};
pub use dynamics::{DynamicsTerms, Frames, GeneratedModel, PlantDynamics};
pub use joint::{JOINT_FRICTION_SMOOTHING_SPEED, JointLosses};

/// The std layers' generated robot ([`crate::robot::generated::Generated`]) as the plant's model.
pub type GeneratedArm = GeneratedModel<
    crate::robot::generated::Generated,
    { crate::robot::generated::NQ },
    { crate::robot::generated::NP },
>;

use nalgebra::SVector;

use crate::plant::monitor::CollisionMonitor;
use crate::surface::Ellipsoid;

/// The default number of RK4 steps per control period: 2, a 0.5 ms physics step at the default 1 kHz control
/// rate (the test `one_substep_accuracy` measures what 1 and 8 substeps give).
pub const DEFAULT_SUBSTEPS: usize = 2;

/// How the plant integrates and what it touches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantConfig {
    /// Equal RK4 steps per control period (≥ 1).
    pub substeps: usize,
    /// The surface the end effector presses on, with its stiffness K_e; `None` for free space.
    pub surface: Option<Ellipsoid>,
    /// Viscous damping of the contact, N·s/m (≥ 0; 0 is the paper's pure spring).
    pub contact_damping: f64,
    /// Coulomb friction coefficient along the surface (≥ 0; 0 is the paper's frictionless contact).
    pub contact_friction: f64,
}

impl Default for PlantConfig {
    fn default() -> Self {
        PlantConfig {
            substeps: DEFAULT_SUBSTEPS,
            surface: None,
            contact_damping: 0.0,
            contact_friction: 0.0,
        }
    }
}

/// Why the plant refused a configuration, a state or a step. The state is never left non-finite.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// `substeps` is 0.
    #[error("plant substeps must be at least 1, got 0")]
    Substeps,
    /// The contact damping is negative or not finite.
    #[error("plant contact_damping must be finite and >= 0, got {0} N*s/m")]
    Damping(f64),
    /// The friction coefficient was negative or not finite.
    #[error("plant contact_friction must be finite and >= 0, got {0}")]
    Friction(f64),
    /// A state had a non-finite entry.
    #[error("plant state must be finite, got q = {q:?}, qd = {qd:?}")]
    State {
        /// Joint angles given, rad.
        q: Vec<f64>,
        /// Joint rates given, rad/s.
        qd: Vec<f64>,
    },
    /// An actuator limit is negative or NaN.
    #[error("actuator limit of joint {joint} must be >= 0, got {value} N*m")]
    ActuatorLimit {
        /// 1-based joint number.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// Joint friction or ripple that is no physical one.
    #[error("plant joint losses: {0}")]
    JointLosses(String),
    /// A time given to [`Plant::set_state`] is not finite.
    #[error("plant time must be finite, got {0} s")]
    Time(f64),
    /// The control period is not positive and finite.
    #[error("control period must be positive and finite, got {0} s")]
    Period(f64),
    /// The torque had a non-finite entry; the step was not taken.
    #[error("torque of joint {joint} is {value} at t = {t} s: step refused, state unchanged")]
    Torque {
        /// 1-based joint number.
        joint: usize,
        /// The offending value.
        value: f64,
        /// Plant time, s.
        t: f64,
    },
    /// The integration left the finite numbers (or B(q) lost positive definiteness) in the physics step
    /// starting at `t`; the state stays at the last good physics step, `t`.
    #[error(
        "plant diverged in the physics step from t = {t} s (non-finite state or singular B(q))"
    )]
    Diverged {
        /// Time of the last good state, s.
        t: f64,
    },
}

/// The state after one physics step, as a [`PhysicsObserver`] sees it.
#[derive(Debug)]
pub struct PhysicsSample<'a, D, const N: usize> {
    /// Time, s.
    pub t: f64,
    /// Joint angles, rad.
    pub q: &'a SVector<f64, N>,
    /// Joint rates, rad/s.
    pub qd: &'a SVector<f64, N>,
    /// The contact at this state.
    pub contact: &'a ContactState,
    /// The plant's model, for kinematics the observer needs.
    pub dynamics: &'a D,
}

impl<D: PlantDynamics<N>, const N: usize> PhysicsSample<'_, D, N> {
    /// Poses of the DH frames and of the end effector at this state.
    pub fn frames(&self) -> Frames<N> {
        self.dynamics.frames(self.q)
    }
}

/// Something that runs after every physics step (the collision monitor, a logger).
pub trait PhysicsObserver<const N: usize> {
    /// Called with the state just reached.
    fn observe<D: PlantDynamics<N>>(&mut self, sample: &PhysicsSample<'_, D, N>);
}

/// No observer.
impl<const N: usize> PhysicsObserver<N> for () {
    fn observe<D: PlantDynamics<N>>(&mut self, _sample: &PhysicsSample<'_, D, N>) {}
}

impl<const N: usize, O: PhysicsObserver<N>> PhysicsObserver<N> for &mut O {
    fn observe<D: PlantDynamics<N>>(&mut self, sample: &PhysicsSample<'_, D, N>) {
        (**self).observe(sample);
    }
}

/// Two observers, in order.
impl<const N: usize, A: PhysicsObserver<N>, B: PhysicsObserver<N>> PhysicsObserver<N> for (A, B) {
    fn observe<D: PlantDynamics<N>>(&mut self, sample: &PhysicsSample<'_, D, N>) {
        self.0.observe(sample);
        self.1.observe(sample);
    }
}

/// The collision monitor records the clearances at every physics step, from the model's frames.
impl<const N: usize> PhysicsObserver<N> for CollisionMonitor<N> {
    fn observe<D: PlantDynamics<N>>(&mut self, sample: &PhysicsSample<'_, D, N>) {
        let frames = sample.frames();
        self.record(
            sample.t,
            &frames.links,
            &frames.end_effector.translation.vector,
        );
    }
}

/// The simulated robot: state (t, q, q̇), its model, the contact, and the RK4 integrator.
#[derive(Debug, Clone)]
pub struct Plant<D, const N: usize> {
    dynamics: D,
    contact: Option<ContactModel>,
    substeps: usize,
    t: f64,
    q: SVector<f64, N>,
    qd: SVector<f64, N>,
    /// The model's terms at (q, q̇), kept for the next step's first stage.
    terms: DynamicsTerms<N>,
    /// The contact at (q, q̇).
    contact_state: ContactState,
    physics_steps: u64,
    /// |τ_i| the actuators deliver at most, N·m; `None`: τ as given.
    actuator_limits: Option<SVector<f64, N>>,
    /// The torque of the last step, after the actuator limits.
    applied: SVector<f64, N>,
    /// Whether an actuator limit clipped it.
    clipped: bool,
    /// The drives' friction and ripple.
    joints: JointLosses<N>,
}

impl<D: PlantDynamics<N>, const N: usize> Plant<D, N> {
    /// A plant at t = 0 in state (`q`, `qd`) (rad, rad/s).
    pub fn new(
        dynamics: D,
        q: SVector<f64, N>,
        qd: SVector<f64, N>,
        config: PlantConfig,
    ) -> Result<Self, PlantError> {
        if config.substeps == 0 {
            return Err(PlantError::Substeps);
        }
        let damping = config.contact_damping;
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(PlantError::Damping(damping));
        }
        let friction = config.contact_friction;
        if !(friction.is_finite() && friction >= 0.0) {
            return Err(PlantError::Friction(friction));
        }
        check_state(&q, &qd)?;
        let terms = dynamics.terms(&q, &qd);
        let contact = config
            .surface
            .map(|surface| ContactModel::new(surface, damping, friction));
        let contact_state = contact_at(contact.as_ref(), &terms, &qd);
        Ok(Plant {
            dynamics,
            contact,
            substeps: config.substeps,
            t: 0.0,
            q,
            qd,
            terms,
            contact_state,
            physics_steps: 0,
            actuator_limits: None,
            applied: SVector::zeros(),
            clipped: false,
            joints: JointLosses::NONE,
        })
    }

    /// Limits the torque each actuator delivers to |τ_i| ≤ `limits[i]` (N·m, ≥ 0; ∞ for none) from the next
    /// step on, or lifts every limit (`None`).
    pub fn set_actuator_limits(
        &mut self,
        limits: Option<SVector<f64, N>>,
    ) -> Result<(), PlantError> {
        if let Some(l) = &limits
            && let Some((i, &value)) = l.iter().enumerate().find(|(_, v)| v.is_nan() || **v < 0.0)
        {
            return Err(PlantError::ActuatorLimit {
                joint: i + 1,
                value,
            });
        }
        self.actuator_limits = limits;
        Ok(())
    }

    /// Sets the drives' friction and ripple from the next step on.
    pub fn set_joint_losses(&mut self, losses: JointLosses<N>) -> Result<(), PlantError> {
        losses.check().map_err(PlantError::JointLosses)?;
        self.joints = losses;
        Ok(())
    }

    /// The drives' friction and ripple.
    pub fn joint_losses(&self) -> &JointLosses<N> {
        &self.joints
    }

    /// The torque the last step applied (N·m): the one given, clipped at the actuator limits.
    pub fn applied_torque(&self) -> &SVector<f64, N> {
        &self.applied
    }

    /// Whether an actuator limit clipped the torque of the last step.
    pub fn clipped(&self) -> bool {
        self.clipped
    }

    /// Moves the plant to state (`t`, `q`, `qd`) (s, rad, rad/s).
    pub fn set_state(
        &mut self,
        t: f64,
        q: SVector<f64, N>,
        qd: SVector<f64, N>,
    ) -> Result<(), PlantError> {
        check_state(&q, &qd)?;
        if !t.is_finite() {
            return Err(PlantError::Time(t));
        }
        self.t = t;
        self.q = q;
        self.qd = qd;
        self.terms = self.dynamics.terms(&q, &qd);
        self.contact_state = contact_at(self.contact.as_ref(), &self.terms, &qd);
        Ok(())
    }

    /// One control period of length `dt` (s) under the torque `tau` (N·m) held constant (zero-order hold):
    /// [`substeps`](Self::substeps) RK4 steps of dt/substeps. Returns the wrench F measured at the end of the
    /// period ([`measured_wrench`](Self::measured_wrench)).
    pub fn step(&mut self, tau: &SVector<f64, N>, dt: f64) -> Result<SVector<f64, 6>, PlantError> {
        self.step_observed(tau, dt, &mut ())
    }

    /// [`step`](Self::step), calling `observer` after every physics step.
    ///
    /// A non-finite τ is refused before anything moves ([`PlantError::Torque`]). If the integration diverges,
    /// the state stays at the last good physics step, the one the observer saw last
    /// ([`PlantError::Diverged`]).
    pub fn step_observed<O: PhysicsObserver<N>>(
        &mut self,
        tau: &SVector<f64, N>,
        dt: f64,
        observer: &mut O,
    ) -> Result<SVector<f64, 6>, PlantError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlantError::Period(dt));
        }
        if let Some((i, &value)) = tau.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(PlantError::Torque {
                joint: i + 1,
                value,
                t: self.t,
            });
        }
        let (tau, clipped) = match &self.actuator_limits {
            None => (*tau, false),
            Some(limits) => {
                let clipped = tau.iter().zip(limits.iter()).any(|(t, l)| t.abs() > *l);
                (tau.zip_map(limits, |t, l| t.clamp(-l, l)), clipped)
            }
        };
        self.applied = tau;
        self.clipped = clipped;
        let tau = &tau;
        let h = dt / self.substeps as f64;
        let t0 = self.t;
        for k in 1..=self.substeps {
            self.rk4(tau, h).ok_or(PlantError::Diverged { t: self.t })?;
            // From the period's start, so that rounding does not accumulate over the substeps.
            self.t = t0 + dt * (k as f64 / self.substeps as f64);
            self.physics_steps += 1;
            observer.observe(&PhysicsSample {
                t: self.t,
                q: &self.q,
                qd: &self.qd,
                contact: &self.contact_state,
                dynamics: &self.dynamics,
            });
        }
        Ok(self.measured_wrench())
    }

    /// Calls `observer` on the current state (for the initial state, before the first step).
    pub fn observe<O: PhysicsObserver<N>>(&self, observer: &mut O) {
        observer.observe(&PhysicsSample {
            t: self.t,
            q: &self.q,
            qd: &self.qd,
            contact: &self.contact_state,
            dynamics: &self.dynamics,
        });
    }

    /// One classical RK4 step of length `h` on y = (q, q̇), ẏ = (q̇, q̈(q, q̇, τ)); `None` (state unchanged)
    /// if a stage or the result is not finite.
    fn rk4(&mut self, tau: &SVector<f64, N>, h: f64) -> Option<()> {
        let (q0, v0) = (self.q, self.qd);
        // The first stage is the current state, whose terms and contact are kept from the last step.
        let a1 = acceleration(
            &self.terms,
            &self.contact_state,
            &self.link_torque(tau, &q0, &v0),
        )?;
        let v2 = v0 + (0.5 * h) * a1;
        let a2 = self.stage(&(q0 + (0.5 * h) * v0), &v2, tau)?;
        let v3 = v0 + (0.5 * h) * a2;
        let a3 = self.stage(&(q0 + (0.5 * h) * v2), &v3, tau)?;
        let v4 = v0 + h * a3;
        let a4 = self.stage(&(q0 + h * v3), &v4, tau)?;
        let q = q0 + (h / 6.0) * (v0 + 2.0 * (v2 + v3) + v4);
        let qd = v0 + (h / 6.0) * (a1 + 2.0 * (a2 + a3) + a4);
        if !(q.iter().all(|x| x.is_finite()) && qd.iter().all(|x| x.is_finite())) {
            return None;
        }
        self.terms = self.dynamics.terms(&q, &qd);
        self.contact_state = contact_at(self.contact.as_ref(), &self.terms, &qd);
        self.q = q;
        self.qd = qd;
        Some(())
    }

    /// q̈ at an intermediate RK4 stage (q, q̇), with the contact there.
    fn stage(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> Option<SVector<f64, N>> {
        let terms = self.dynamics.terms(q, qd);
        acceleration(
            &terms,
            &contact_at(self.contact.as_ref(), &terms, qd),
            &self.link_torque(tau, q, qd),
        )
    }

    /// The torque reaching the links under the commanded `tau` at (q, q̇): `tau` itself without losses.
    fn link_torque(
        &self,
        tau: &SVector<f64, N>,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        if self.joints.is_none() {
            *tau
        } else {
            self.joints.link_torque(tau, q, qd)
        }
    }

    /// Time, s.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Joint angles, rad.
    pub fn q(&self) -> &SVector<f64, N> {
        &self.q
    }

    /// Joint rates, rad/s.
    pub fn qd(&self) -> &SVector<f64, N> {
        &self.qd
    }

    /// The model's terms of eq. (1) at the current state.
    pub fn terms(&self) -> &DynamicsTerms<N> {
        &self.terms
    }

    /// The contact at the current state.
    pub fn contact(&self) -> &ContactState {
        &self.contact_state
    }

    /// The wrench F of eq. (1) at the current state, as a force sensor reads it: [−f_n·N; 0], the force the
    /// end effector exerts on the surface (zero out of contact).
    pub fn measured_wrench(&self) -> SVector<f64, 6> {
        self.contact_state.wrench()
    }

    /// The contact model, if the plant has a surface.
    pub fn contact_model(&self) -> Option<&ContactModel> {
        self.contact.as_ref()
    }

    /// The plant's robot model.
    pub fn dynamics(&self) -> &D {
        &self.dynamics
    }

    /// RK4 steps per control period.
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    /// Physics steps taken since the plant was built.
    pub fn physics_steps(&self) -> u64 {
        self.physics_steps
    }
}

/// q̈ = B⁻¹(τ − C − g − Jᵀ F) with F = [−f_n·N; 0] the contact's wrench; `None` if not finite.
fn acceleration<const N: usize>(
    terms: &DynamicsTerms<N>,
    contact: &ContactState,
    tau: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    terms
        .acceleration_under_force(tau, &contact.force())
        .filter(|a| a.iter().all(|x| x.is_finite()))
}

/// The contact at a state whose terms are `terms` (the end-effector velocity J_v·q̇ matters only with
/// damping or friction).
fn contact_at<const N: usize>(
    contact: Option<&ContactModel>,
    terms: &DynamicsTerms<N>,
    qd: &SVector<f64, N>,
) -> ContactState {
    match contact {
        None => ContactState::NONE,
        Some(model) => {
            let velocity = if model.needs_velocity() {
                terms.jacobian.fixed_rows::<3>(0) * qd
            } else {
                nalgebra::Vector3::zeros()
            };
            model.evaluate(&terms.ee_position, &velocity)
        }
    }
}

fn check_state<const N: usize>(
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Result<(), PlantError> {
    if q.iter().chain(qd.iter()).all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(PlantError::State {
            q: q.iter().copied().collect(),
            qd: qd.iter().copied().collect(),
        })
    }
}
