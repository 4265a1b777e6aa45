//! The switched integrator-backstepping controller of the paper's §V on the generated functions: modes Φ,
//! B and tracking, their switching, the laws (8) and (10), and the inverse-dynamics torque with force
//! measurement.
//!
//! One control period ([`Controller::step`]), for a measurement (t, q, q̇, F):
//! 1. `dynamics_set` (the robot's `<robot>_dynamics_set`): B(q), C(q, q̇)q̇, g(q), the end-effector pose and J(q).
//! 2. While tracking, the reference p_d(t), ṗ_d, p̈_d and F^d(t) ([`Trajectory::sample`]); ε⊥ = F^d/K_e is
//!    written into the parameter vector, so that h, g′ and the belt follow the force profile.
//! 3. The mode's generated navigation function, given F_T/K as its input `f_t` (see "Dissipation"): φ,
//!    ∇φ, the field f (f_tr for tracking) and (∂f/∂q)q̇ (and ∂f_tr/∂t), and the belt distance h, which
//!    picks the region and the mode ("Switching" below). F_T of eq. (6) ([`dissipative_force`]),
//!    −q̇·tanh(‖q̇‖)/‖q̇‖ in I′ and 0 elsewhere, depends on h: the function is evaluated with the region of
//!    last period's h, and again, with this period's mode and F_T, only when they differ from that guess.
//!    Its h equals `belt_distance`'s to the bit (one formula of q and the parameters), so the control is
//!    that of evaluating h first, without the cost of a second forward kinematics.
//! 4. The mode transitions with h; F_T/K of the mode after them.
//! 5. The navigation function's outputs of the mode after the transitions.
//! 6. The law, as docs/navigation.md writes it, with g = ∇φ − F_T/K (in modes Φ and B on the barrier P and
//!    the speed-bounded field when the scenario sets them, [`shaping`]):
//!    u = M⁻¹((∂f/∂q)q̇ − λg) − c(q̇ − f), M = I − k ∂F_T/∂q̇ (law (8) with ḟ's term through F_T(q̇),
//!    modes Φ and B; M = I outside I′),
//!    u = −c(q̇ − f) + (∂f/∂q)q̇ + ∂f/∂t − g (law (10), tracking).
//! 7. τ = α B(q)u + C(q, q̇)q̇ + g(q) + Jᵀ(q)F with F the measured wrench (§V-A) and the largest α ∈ [0, 1]
//!    that keeps every joint within the robot file's `tau_max`.
//!
//! It records V = λP + ½‖q̇ − f‖² of the current mode each period ([`Status::lyapunov`]).
//!
//! # Switching (§V)
//! - Φ → B when the end effector enters E ∪ I outside δE: 0 ≤ h ≤ (2 − ε_E)δ. (The kinematic study found
//!   that handing over at the outer edge h = 2δ stalls, since β⊥ ≈ 0 there; at 1.5δ it works.)
//! - B is kept while the end effector is in the belt, 0 ≤ h ≤ 2δ (its boundaries repel); should it leave,
//!   the controller returns to Φ (and the run's summary counts a second switch).
//! - B → tracking once B has converged (‖p − p_d2‖, the rotation angle to R_d2 and the measured normal
//!   force's distance to F^d within the scenario's bounds for its hold time; read through the low-pass of
//!   `sensors.convergence_filter_s` if the scenario sets one, which measurement noise needs) and the state
//!   is outside P₁
//!   (§V-B): λ_min < 0 < λ_max of ∇²φ_tr and |v̂_min · ∇φ_tr| ≤ ε₁, with ε₁ = ½·min(ε₀, ‖∇φ_tr(q₀, t₀)‖)
//!   (Remark 1: ε₁ below ‖∇φ_tr‖ at the start, so the start is not in the set P where LaSalle's argument
//!   ends).
//!
//! # Dissipation
//! The generated fields are f = −K(∇φ − f_t) for their input f_t (docs/navigation.md). Fed with the paper's
//! F_T they would scale the dissipative term by the field gain too, and in I′ (where the end effector
//! presses on the surface, always, once in mode B) F_T ≈ −q̇ makes the fixed point q̇ = f of the field
//! q̇ = −K∇φ/(1 + K), below ‖∇φ‖ whatever the gain. Measured on the paper's scenario with its gains, mode B
//! then takes 29.5 s instead of 3.5 s, and the tracking error reaches 14 cm instead of 7 mm. The
//! controller therefore passes f_t = F_T/K: the field is the paper's eq. (6), f = −(∇φ − F_T), with the
//! gain on the navigation gradient only, f = −K∇φ + F_T (for tracking, −K∇φ + F_T plus the paper's
//! feed-forward term along ∇φ − F_T/K). F_T/K is still dissipative, q̇·F_T/K ≤ 0, so the Lyapunov argument is the paper's:
//! V̇ = −c‖q̇ − f‖² − K‖∇φ − F_T/K‖² + q̇·F_T/K ≤ 0 in modes Φ and B. In I′ the field's fixed point is then
//! q̇ ≈ −(K/2)∇φ, and while tracking the dissipation caps the joint speed near K‖∇φ‖, which is what sets the
//! tracking gain of the scenarios.
//!
//! # Faults
//! Each period the controller checks its measurement against the scenario's [`Sensors`] (the one
//! definition of a valid reading: the joint limits widened by a margin, a multiple of qd_max, the force
//! sensor's range) and reports what it found in [`Status::faults`]:
//! - A non-finite t, q, q̇ or wrench ([`FaultSet::NON_FINITE`]), a q, q̇ or wrench outside its valid range
//!   ([`FaultSet::OUT_OF_RANGE`]), or a navigation function or law that is not finite at a valid
//!   measurement (the state has left φ's domain, β < 0: [`FaultSet::NAVIGATION`]) give the safe torque,
//!   gravity compensation and damping, τ = B(q)(−c q̇) + C + g + JᵀF. Each reading that is not valid is
//!   replaced, joint by joint: an angle by its last valid value moved on by the joint's valid rate (dead
//!   reckoning: compensating gravity at a stale angle lets the arm sag in a long fault); a rate by the
//!   difference of the joint's last two consecutive valid angles (as an encoder's rate is measured),
//!   clamped to the valid range (a joint genuinely too fast is damped, not let run), or by 0 without them
//!   (a wild q̇ would make the damping wild); the wrench by the last valid one, its force capped at F^d
//!   (which keeps the contact where it was: without JᵀF the spring would push the end effector off the
//!   surface; held above F^d, an impact's peak would keep pressing the reading out of range). A
//!   navigation fault is the exception (`retreat.rs`): the state has left φ's domain, at a bad region or
//!   an obstacle, and holding still would hold it there, so its safe torque damps q̇ about a retreat q̇_r,
//!   τ = B(q)(−c(q̇ − q̇_r)) + C + g, until the law is finite again: up the gradient of the violated
//!   factors at [`RETREAT_JOINT_SPEED`] for a link in an obstacle or the surface, a joint limit, a
//!   singular wall or the workspace; else (a bad region, the belt) the contact let go and the end
//!   effector moved along the surface's outward normal at [`RETREAT_SPEED`].
//!   [`Status::mode`] is then [`LoggedMode::Fault`]; the law resumes with the first valid measurement. A
//!   joint with neither a valid angle nor a valid rate is compensated at its last angle and may sag: the
//!   safe torque bridges a fault, it cannot hold a blind joint for long.
//! - A force-sensor dropout ([`Controller::step_without_wrench`]: no sample, [`FaultSet::WRENCH_DROPOUT`])
//!   keeps the law, with the last valid wrench held in JᵀF. The law regulates the force through the
//!   position, by pressing to g′ at ε⊥ = F^d/K_e (§IV-B): the measured wrench enters τ only to cancel the
//!   contact's reaction, so a held one errs by how much the contact force changed since the last sample,
//!   little while the end effector presses on the surface (the paper's run with dropouts of 0.5 s in mode B
//!   and 1 s while tracking tracks as well as without them, `tests/suite/faults.rs`). The safe torque would lose
//!   more: gravity compensation without the contact's reaction lets the spring push the end effector out of
//!   the belt, back to mode Φ. Only mode B's convergence test needs a fresh force: it does not pass without
//!   one, so a dropout delays tracking rather than starting it on a stale force.
//! - Time spent in the safe torque does not count, neither towards a mode's time limit
//!   ([`Controller::time_in_mode`]) nor along the tracking reference, which waits where it was: a fault is
//!   not mistaken for a stalled mode, and the end effector is not left behind by the reference. Mode B's
//!   convergence hold restarts after a fault.
//! - An actuator's torque limit is the plant's (the std crate's `Plant::set_actuator_limits`): the
//!   controller does not see it and keeps its law.
//!
//! No torque is ever non-finite.
//!
//! [`Controller::step`] allocates nothing: every quantity is a fixed-size array or nalgebra static matrix
//! (checked with a counting global allocator over a whole run of the paper's scenario, every mode and a
//! fault included: 0 allocations in 26 578 periods).
//!
//! # Without `std`
//! This module, with [`crate::surface`], is the control core, the crate `surfnav-core`: `no_std`, no
//! allocator, on `surfnav-generated`, nalgebra and libm alone (its `std` feature only picks the platform's
//! math functions). Its capacities (bad regions, force-profile points) are the generated crate's constants.
//! A [`ControllerConfig`] holds everything the controller reads; the std crate makes it from a checked
//! scenario (`surfnav::scenario::FromScenario`), or a user fills it in by hand.

mod config;
mod controller;
mod error;
mod faults;
mod force;
mod functions;
mod laws;
mod loop_state;
mod mode;
mod pacing;
mod real_loop;
mod retreat;
mod shaping;
mod status;
mod trajectory;
mod types;

pub use config::ControllerConfig;
pub use controller::{Controller, Events, Measurement, Status, Torque};
pub use error::ConfigError;
pub use functions::{
    BeltDistance, ControlFunctions, DynamicsSet, DynamicsView, Frames, GeneratedDynamics,
    GeneratedRobot, NavFactors, NavField, ParamLayout, Slots, TrackingField, matrix,
    matrix_columns, pose_parts,
};
pub use laws::{
    Dissipation, SaddleTest, dissipative_force, dissipative_jacobian, saddle_set_p1,
    symmetric_eigen,
};
pub use loop_state::{LoopConfig, MAX_DELAY_PERIODS};
pub use mode::{Mode, PerMode};
pub use pacing::Slowdown;
pub use real_loop::START_RAMP_S;
pub use retreat::{RETREAT_JOINT_SPEED, RETREAT_SPEED};
pub use status::{FaultSet, LoggedMode};
pub use trajectory::{
    DIFFERENCE_STEP, FORCE_PROFILE_CAPACITY, ForceProfile, ParameterCurve, Trajectory,
    surface_parameters,
};
pub use types::{
    BadRegion, Convergence, JointMatrix, JointVector, Pose, ReferenceSample, Sensors,
    angle_between, bad_regions,
};
