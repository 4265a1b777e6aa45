//! Property tests (proptest) of the paper's scenario:
//! 1. at random states (q uniform within the robot file's joint limits, q̇ within ±qd_max, a dissipative f_t
//!    no larger than F_T), every output of every generated function is finite and equals the hand-written
//!    one: kinematics and dynamics anywhere in the joint box, the navigation functions where they are
//!    defined (every factor family of β positive, and β₀ > 0 for mode Φ, β⊥ > 0 for modes B and tracking);
//! 2. `Controller::step` returns a finite torque within `tau_max` in every mode, whatever it measures: states
//!    in collision, inside obstacles or outside the joint limits, huge q̇, random wrenches, NaN and infinite
//!    components;
//! 3. scenario and robot parsing never panic: arbitrary text and bytes, and random mutations of
//!    scenarios/paper.toml and codegen/robots/puma560.toml, give a scenario (robot) or a one-line error.
//!
//! Every runner starts from the fixed seed [`SEED`] and failure persistence is off: the same cases run on
//! every machine and nothing is written into the tree. A failure prints its minimal input, which then
//! belongs in a named regression test. `PROPTEST_CASES=… PROPTEST_RNG_SEED=…` search further.

mod common;

use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::fmt::Debug;
use std::sync::LazyLock;

use common::NQ;
use nalgebra::{SVector, Vector3};
use proptest::array::{uniform3, uniform6};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseResult, TestRunner};
use surfnav::navigation::params::NP;
use surfnav::navigation::{Mode, NavOutput, Navigator};
use surfnav::plant::GeneratedArm;
use surfnav::plant::{Plant, PlantConfig};
use surfnav::robot::arm::SerialArm;
use surfnav::robot::generated::{Controller, Generated, Measurement};
use surfnav::robot::ik::{self, Pose};
use surfnav::robot::{JointLimits, Robot};
use surfnav::scenario::{PAPER_TOML, Scenario, ScenarioError};
use surfnav::simulation::log::LoggedMode;
use surfnav_generated as generated;

type Vec6 = SVector<f64, NQ>;

/// The seed of every runner.
const SEED: u64 = 0x0006_0005;

/// Generated vs hand-written, relative to max(1, ‖hand-written‖∞), as tests/generated_vs_handwritten.rs and
/// tests/navigation_generated.rs: the same algebra in a different order of operations (and, for the
/// navigation functions, differentiated two ways).
const TOL: f64 = 1e-10;

/// Belt states: q moved by Newton steps along ∇_q h onto h = level (as codegen/build.py draws its golden
/// vectors), with ∇_q h by central differences of step `PROJECTION_STEP` (rad).
const PROJECTION_STEPS: usize = 30;
const PROJECTION_STEP: f64 = 1e-7;
/// |h − level| at which the projection stops, m: the level only has to be inside the belt.
const PROJECTION_TOLERANCE: f64 = 1e-9;

/// The runner's configuration: `cases` cases from [`SEED`], no failure persistence. `PROPTEST_CASES` and
/// `PROPTEST_RNG_SEED`, when set, override the two (to search further by hand).
fn config(cases: u32) -> Config {
    let from_env = Config::default();
    let set = |name: &str| std::env::var_os(name).is_some();
    let cases = if set("PROPTEST_CASES") {
        from_env.cases
    } else {
        cases
    };
    Config {
        cases,
        // Navigation states are filtered to free space and to the belt: room for the draws that miss.
        max_global_rejects: 100 * cases,
        rng_seed: if set("PROPTEST_RNG_SEED") {
            from_env.rng_seed
        } else {
            RngSeed::Fixed(SEED)
        },
        failure_persistence: None,
        ..from_env
    }
}

/// Runs `test` over `cases` draws of `strategy`; a failure panics with proptest's minimal failing input.
fn check<S: Strategy>(cases: u32, strategy: S, test: impl Fn(S::Value) -> TestCaseResult)
where
    S::Value: Debug,
{
    if let Err(error) = TestRunner::new(config(cases)).run(&strategy, test) {
        panic!("{error}");
    }
}

/// The paper's scenario, its hand-written navigation functions, and the parameter vector of the generated
/// ones.
struct Paper {
    scenario: Scenario,
    navigator: Navigator,
    params: [f64; NP],
    limits: JointLimits<NQ>,
}

static PAPER: LazyLock<Paper> = LazyLock::new(|| {
    let scenario = Scenario::paper().expect("the embedded paper scenario");
    let navigator =
        Navigator::new(&scenario.robot, &scenario.scene).expect("the paper's navigation scene");
    Paper {
        params: scenario.params.0,
        limits: *scenario.arm.limits(),
        navigator,
        scenario,
    }
});

/// The names of the outputs of `nav_approach` and `nav_surface` [`Worst::close_mode`] compares.
const APPROACH_OUTPUTS: [&str; 4] = [
    "nav_approach.phi, h",
    "nav_approach.grad",
    "nav_approach.f",
    "nav_approach.df_dq_qd",
];
const SURFACE_OUTPUTS: [&str; 4] = [
    "nav_surface.phi, h",
    "nav_surface.grad",
    "nav_surface.f",
    "nav_surface.df_dq_qd",
];

/// The largest generated-vs-hand-written difference of each output over a property's cases.
#[derive(Default)]
struct Worst(RefCell<BTreeMap<&'static str, f64>>);

impl Worst {
    /// Both finite, and |generated − hand-written| ≤ TOL·max(1, ‖hand-written‖∞) elementwise.
    fn close(&self, what: &'static str, generated: &[f64], hand: &[f64]) -> TestCaseResult {
        prop_assert_eq!(generated.len(), hand.len(), "{}: lengths", what);
        prop_assert!(
            generated.iter().all(|x| x.is_finite()),
            "{what}: generated output not finite: {generated:?}"
        );
        prop_assert!(
            hand.iter().all(|x| x.is_finite()),
            "{what}: hand-written output not finite: {hand:?}"
        );
        let scale = hand.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
        let diff = generated
            .iter()
            .zip(hand)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / scale;
        let mut worst = self.0.borrow_mut();
        let entry = worst.entry(what).or_insert(0.0);
        *entry = entry.max(diff);
        prop_assert!(
            diff <= TOL,
            "{what}: generated {generated:?} vs hand-written {hand:?}: relative difference {diff:e}"
        );
        Ok(())
    }

    /// φ and h, ∇φ, f and (∂f/∂q)q̇ of mode Φ or B against the hand-written [`NavOutput`].
    fn close_mode(
        &self,
        names: [&'static str; 4],
        phi_h: [f64; 2],
        vectors: [&[f64; NQ]; 3],
        hand: &NavOutput,
    ) -> TestCaseResult {
        self.close(names[0], &phi_h, &[hand.phi, hand.h])?;
        self.close(names[1], vectors[0], hand.grad.as_slice())?;
        self.close(names[2], vectors[1], hand.f.as_slice())?;
        self.close(names[3], vectors[2], hand.df_dq_qd.as_slice())
    }

    fn report(&self, property: &str) {
        let worst = self.0.borrow();
        let overall = worst.values().copied().fold(0.0, f64::max);
        println!("{property}: largest relative difference {overall:e}; per output: {worst:?}");
    }
}

/// q from unit draws u ∈ [0, 1]⁶ over the joint limits (u outside [0, 1] lands outside them).
fn in_limits(u: &[f64; NQ], limits: &JointLimits<NQ>) -> [f64; NQ] {
    std::array::from_fn(|i| limits.q_min[i] + u[i] * (limits.q_max[i] - limits.q_min[i]))
}

fn within_limits(q: &[f64; NQ], limits: &JointLimits<NQ>) -> bool {
    (0..NQ).all(|i| limits.q_min[i] < q[i] && q[i] < limits.q_max[i])
}

#[test]
fn kinematics_and_dynamics_equal_the_hand_written_version() {
    let paper = &*PAPER;
    let arm = &paper.scenario.arm;
    let worst = Worst::default();
    let strategy = (
        uniform6(0.0..1.0),
        uniform6(-1.0..1.0),
        uniform6(-10.0..10.0),
    );
    check(128, strategy, |(u, v, qdd)| {
        let q = in_limits(&u, &paper.limits);
        let qd: [f64; NQ] = std::array::from_fn(|i| v[i] * paper.limits.qd_max[i]);
        let (qv, qdv, qddv) = (Vec6::from(q), Vec6::from(qd), Vec6::from(qdd));
        let (pose, jac) = arm.fk_jacobian(&qv);
        let pose = pose.to_homogeneous();
        let (b, c, g) = (arm.crba(&qv), arm.coriolis(&qv, &qdv), arm.gravity(&qv));
        worst.close("fk", &generated::puma560_fk(&q), pose.as_slice())?;
        worst.close("jacobian", &generated::puma560_jacobian(&q), jac.as_slice())?;
        worst.close("inertia", &generated::puma560_inertia(&q), b.as_slice())?;
        worst.close(
            "coriolis",
            &generated::puma560_coriolis(&q, &qd),
            c.as_slice(),
        )?;
        worst.close("gravity", &generated::puma560_gravity(&q), g.as_slice())?;
        worst.close(
            "inverse_dynamics",
            &generated::puma560_inverse_dynamics(&q, &qd, &qdd),
            arm.rnea(&qv, &qdv, &qddv).as_slice(),
        )?;
        let set = generated::puma560_dynamics_set(&q, &qd);
        worst.close("dynamics_set.b", &set.b, b.as_slice())?;
        worst.close("dynamics_set.c", &set.c, c.as_slice())?;
        worst.close("dynamics_set.g", &set.g, g.as_slice())?;
        worst.close("dynamics_set.t_ee", &set.t_ee, pose.as_slice())?;
        worst.close("dynamics_set.j", &set.j, jac.as_slice())?;
        let frames = arm.frames(&qv);
        let f = generated::puma560_frames(&q);
        for (name, t, i) in [
            ("frames.t1", &f.t1, 0),
            ("frames.t2", &f.t2, 1),
            ("frames.t3", &f.t3, 2),
            ("frames.t4", &f.t4, 3),
            ("frames.t5", &f.t5, 4),
            ("frames.t6", &f.t6, 5),
        ] {
            worst.close(name, t, frames[i].to_homogeneous().as_slice())?;
        }
        worst.close("frames.t_ee", &f.t_ee, pose.as_slice())
    });
    worst.report("kinematics and dynamics");
}

/// q moved onto h = `level` by Newton steps along ∇_q h; None if it fails or ends outside the joint limits.
fn onto_level(mut q: [f64; NQ], level: f64, paper: &Paper) -> Option<[f64; NQ]> {
    let h = |q: &[f64; NQ]| generated::puma560_belt_distance(q, &paper.params).h[0];
    for _ in 0..PROJECTION_STEPS {
        let error = h(&q) - level;
        if !error.is_finite() {
            return None;
        }
        if error.abs() < PROJECTION_TOLERANCE {
            return within_limits(&q, &paper.limits).then_some(q);
        }
        let grad: [f64; NQ] = std::array::from_fn(|i| {
            let (mut plus, mut minus) = (q, q);
            plus[i] += PROJECTION_STEP;
            minus[i] -= PROJECTION_STEP;
            (h(&plus) - h(&minus)) / (2.0 * PROJECTION_STEP)
        });
        let norm2: f64 = grad.iter().map(|g| g * g).sum();
        if norm2.is_nan() || norm2 <= 0.0 {
            return None;
        }
        for i in 0..NQ {
            q[i] -= error * grad[i] / norm2;
        }
    }
    None
}

/// `x` moved radially onto the surface g, then ε⊥ along the inward normal: a point of g′ (the tracking
/// reference lies there).
fn on_g_prime(x: &Vector3<f64>, paper: &Paper) -> Vector3<f64> {
    let surface = &paper.scenario.surface;
    let a = surface.semi_axes();
    let local = surface.to_local(x);
    let on_g = local / local.component_div(&a).norm();
    let normal = on_g.component_div(&a.component_mul(&a)).normalize();
    surface.centre() + surface.rotation() * (on_g - normal * paper.scenario.belt.eps_perp())
}

#[test]
fn navigation_functions_equal_the_hand_written_version_in_free_space() {
    let paper = &*PAPER;
    let nav = &paper.navigator;
    let p = &paper.params;
    let delta = paper.scenario.belt.delta();
    let worst = Worst::default();
    let drawn = [Cell::new(0_u32), Cell::new(0_u32)];
    // (q in the limits, q̇ / qd_max, λ of f_t = λ·F_T, a belt state?, its level h/2δ, p_d's offset from the
    // end effector (m), ṗ_d (m/s), p̈_d (m/s²)), as codegen/build.py draws the golden vectors.
    let strategy = (
        uniform6(0.0..1.0),
        uniform6(-1.0..1.0),
        0.0..1.0,
        any::<bool>(),
        0.05..0.95,
        uniform3(-0.03..0.03),
        uniform3(-0.1..0.1),
        uniform3(-0.5..0.5),
    );
    check(
        128,
        strategy,
        |(u, v, lambda, belt, level, offset, v_d, a_d)| {
            let mut q = in_limits(&u, &paper.limits);
            if belt {
                let projected = onto_level(q, 2.0 * delta * level, paper);
                prop_assume!(projected.is_some(), "the projection onto the belt failed");
                q = projected.unwrap_or(q);
            }
            let factors = generated::puma560_nav_factors(&q, p);
            let families = [
                factors.beta_obstacles[0],
                factors.beta_surface[0],
                factors.beta_bad_regions[0],
                factors.beta_singular[0],
                factors.beta_joint_limits[0],
            ];
            prop_assume!(families.iter().all(|b| *b > 0.0), "β has a factor ≤ 0");
            let (approach, on_surface) = (factors.beta_0[0] > 0.0, factors.beta_perp[0] > 0.0);
            prop_assume!(approach || on_surface, "no navigation function is defined");
            drawn[usize::from(on_surface)].set(drawn[usize::from(on_surface)].get() + 1);

            let qd: [f64; NQ] = std::array::from_fn(|i| v[i] * paper.limits.qd_max[i]);
            let (qv, qdv) = (Vec6::from(q), Vec6::from(qd));
            let speed = qdv.norm();
            let f_t = if speed > 0.0 {
                -qdv * (lambda * speed.tanh() / speed)
            } else {
                Vec6::zeros()
            };
            let f_t_array: [f64; NQ] = f_t.into();

            let h = nav.factors(&qv);
            worst.close(
                "nav_factors",
                &[
                    factors.beta_obstacles[0],
                    factors.beta_surface[0],
                    factors.beta_bad_regions[0],
                    factors.beta_singular[0],
                    factors.beta_joint_limits[0],
                    factors.beta_0[0],
                    factors.beta_perp[0],
                    factors.h[0],
                ],
                &[
                    h.obstacles,
                    h.surface,
                    h.bad_regions,
                    h.singularities,
                    h.joint_limits,
                    h.beta_0,
                    h.beta_perp,
                    h.h,
                ],
            )?;
            let belt_distance = generated::puma560_belt_distance(&q, p);
            let hand = nav.belt_distance(&qv);
            worst.close("belt_distance.h", &belt_distance.h, &[hand.h])?;
            worst.close("belt_distance.p", &belt_distance.p, hand.p.as_slice())?;
            let p_d = on_g_prime(&(hand.p + Vector3::from(offset)), paper);
            let (v_d, a_d) = (Vector3::from(v_d), Vector3::from(a_d));

            if approach {
                let o = generated::puma560_nav_approach(&q, &qd, &f_t_array, p);
                worst.close_mode(
                    APPROACH_OUTPUTS,
                    [o.phi[0], o.h[0]],
                    [&o.grad, &o.f, &o.df_dq_qd],
                    &nav.approach(&qv, &qdv, &f_t),
                )?;
                worst.close(
                    "nav_approach_hessian",
                    &generated::puma560_nav_approach_hessian(&q, p),
                    nav.hessian(Mode::Approach, &qv, &p_d).as_slice(),
                )?;
            }
            if on_surface {
                let o = generated::puma560_nav_surface(&q, &qd, &f_t_array, p);
                worst.close_mode(
                    SURFACE_OUTPUTS,
                    [o.phi[0], o.h[0]],
                    [&o.grad, &o.f, &o.df_dq_qd],
                    &nav.surface(&qv, &qdv, &f_t),
                )?;
                worst.close(
                    "nav_surface_hessian",
                    &generated::puma560_nav_surface_hessian(&q, p),
                    nav.hessian(Mode::Surface, &qv, &p_d).as_slice(),
                )?;

                let p_d_array: [f64; 3] = p_d.into();
                let o = generated::puma560_nav_tracking(
                    &q,
                    &qd,
                    &f_t_array,
                    p,
                    &p_d_array,
                    &v_d.into(),
                    &a_d.into(),
                );
                let hand = nav.tracking(&qv, &qdv, &f_t, &p_d, &v_d, &a_d);
                worst.close(
                    "nav_tracking.phi, phi_t, h",
                    &[o.phi[0], o.phi_t[0], o.h[0]],
                    &[hand.phi, hand.phi_t, hand.h],
                )?;
                worst.close("nav_tracking.grad", &o.grad, hand.grad.as_slice())?;
                worst.close("nav_tracking.f", &o.f, hand.f.as_slice())?;
                worst.close(
                    "nav_tracking.df_dq_qd",
                    &o.df_dq_qd,
                    hand.df_dq_qd.as_slice(),
                )?;
                worst.close("nav_tracking.df_dt", &o.df_dt, hand.df_dt.as_slice())?;
                worst.close(
                    "nav_tracking_hessian",
                    &generated::puma560_nav_tracking_hessian(&q, p, &p_d_array),
                    nav.hessian(Mode::Tracking, &qv, &p_d).as_slice(),
                )?;
            }
            Ok(())
        },
    );
    let (free, belt) = (drawn[0].get(), drawn[1].get());
    worst.report(&format!(
        "navigation functions ({free} states outside the belt, {belt} in it)"
    ));
    // Both kinds of state were drawn, so every function was compared.
    assert!(free >= 16 && belt >= 16, "free {free}, belt {belt}");
}

/// The controller of the paper's scenario in one navigation mode, taken from a closed-loop run, and the
/// measurement it was about to act on.
struct Snapshot {
    mode: Mode,
    controller: Controller,
    measurement: Measurement,
}

/// Snapshots of modes Φ (0.5 s into the approach), B (0.5 s after the switch) and tracking (2 s in), from
/// the closed loop of the paper's scenario on the generated plant.
static SNAPSHOTS: LazyLock<Vec<Snapshot>> = LazyLock::new(|| {
    let scenario = &PAPER.scenario;
    let dt = 1.0 / scenario.control.rate_hz;
    let config = PlantConfig {
        substeps: scenario.control.substeps,
        surface: Some(scenario.surface),
        contact_damping: 0.0,
        contact_friction: 0.0,
    };
    let mut plant =
        Plant::new(GeneratedArm::new(), scenario.q0.q, SVector::zeros(), config).expect("plant");
    let mut controller = scenario.controller(Generated::default());
    let mut wrench = plant.measured_wrench();
    let horizon = scenario.control.approach_max + scenario.control.surface_max + 2.0;
    let settled = |mode| match mode {
        Mode::Approach | Mode::Surface => 0.5,
        Mode::Tracking => 2.0,
    };
    let mut snapshots: Vec<Snapshot> = Vec::with_capacity(3);
    while snapshots.len() < 3 {
        assert!(
            plant.t() < horizon,
            "the paper's scenario did not reach every mode in {horizon} s"
        );
        let m = Measurement {
            t: plant.t(),
            q: *plant.q(),
            qd: *plant.qd(),
            wrench,
        };
        let mode = controller.mode();
        if controller.time_in_mode(m.t) >= settled(mode) && snapshots.iter().all(|s| s.mode != mode)
        {
            snapshots.push(Snapshot {
                mode,
                controller: controller.clone(),
                measurement: m,
            });
        }
        let tau = controller.step(&m);
        wrench = plant.step(&tau.0, dt).expect("plant step");
    }
    snapshots
});

/// Where the measured q comes from.
#[derive(Debug, Clone)]
enum JointDraw {
    /// The snapshot's q plus this (rad): near the closed loop's state, on the surface in modes B and tracking.
    Near([f64; NQ]),
    /// Unit draws over the joint limits: u ∈ [0, 1] anywhere inside them (collisions with the surface and
    /// the obstacles, singularities), u ∈ [−0.3, 1.3] up to 30 % of each range beyond them.
    Box([f64; NQ]),
    /// Anywhere in ±10 rad.
    Anywhere([f64; NQ]),
}

/// One measurement of a sequence: q, q̇ (unit draws times qd_max times a scale), the wrench (unit draws times
/// a scale, N and N·m), and at most one component (index into t, q, q̇, wrench) replaced by a bad value.
/// Most draws are valid readings of states the controller must survive (in collision, fast, pressing); the
/// rest are beyond any sensor's range (q̇ up to 10³⁰⁰ qd_max, a wrench up to 10³⁰⁰) or not finite.
#[derive(Debug, Clone)]
struct MeasurementDraw {
    q: JointDraw,
    qd: ([f64; NQ], f64),
    wrench: ([f64; 6], f64),
    corrupt: Option<(usize, f64)>,
}

fn measurement_draw() -> impl Strategy<Value = MeasurementDraw> {
    let q = prop_oneof![
        5 => uniform6(-0.05..0.05).prop_map(JointDraw::Near),
        3 => uniform6(0.0..1.0).prop_map(JointDraw::Box),
        1 => uniform6(-0.3..1.3).prop_map(JointDraw::Box),
        1 => uniform6(-10.0..10.0).prop_map(JointDraw::Anywhere),
    ];
    let qd_scale = prop_oneof![
        6 => Just(1.0),
        2 => Just(2.0),
        1 => (1..7_i32).prop_map(|e| 10_f64.powi(e)),
        1 => Just(1e300),
    ];
    let wrench_scale = prop_oneof![
        3 => Just(0.0),
        6 => Just(5.0),
        1 => Just(50.0),
        1 => Just(1e4),
        1 => Just(1e300),
    ];
    let bad = prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(f64::MAX),
        Just(-f64::MAX),
    ];
    (
        q,
        (uniform6(-1.0..1.0), qd_scale),
        (uniform6(-1.0..1.0), wrench_scale),
        prop::option::weighted(0.1, (0..1 + 3 * NQ, bad)),
    )
        .prop_map(|(q, qd, wrench, corrupt)| MeasurementDraw {
            q,
            qd,
            wrench,
            corrupt,
        })
}

impl MeasurementDraw {
    /// The measurement at time `t`, around the snapshot's `m`.
    fn measurement(&self, m: &Measurement, t: f64, limits: &JointLimits<NQ>) -> Measurement {
        let q = match &self.q {
            JointDraw::Near(dq) => m.q + Vec6::from(*dq),
            JointDraw::Box(u) => Vec6::from(in_limits(u, limits)),
            JointDraw::Anywhere(q) => Vec6::from(*q),
        };
        let (v, scale) = self.qd;
        let qd = Vec6::from_fn(|i, _| v[i] * limits.qd_max[i] * scale);
        let (w, scale) = self.wrench;
        let mut out = Measurement {
            t,
            q,
            qd,
            wrench: SVector::<f64, 6>::from(w) * scale,
        };
        if let Some((k, bad)) = self.corrupt {
            match k {
                0 => out.t = bad,
                k if k <= NQ => out.q[k - 1] = bad,
                k if k <= 2 * NQ => out.qd[k - 1 - NQ] = bad,
                k => out.wrench[k - 1 - 2 * NQ] = bad,
            }
        }
        out
    }
}

#[test]
fn the_control_law_gives_a_finite_torque_within_the_limits_for_any_measurement() {
    let paper = &*PAPER;
    let snapshots = &*SNAPSHOTS;
    let limits = &paper.limits;
    let dt = 1.0 / paper.scenario.control.rate_hz;
    // Periods per logged mode (Φ, B, tracking, fault), in collision (some factor family of β ≤ 0 at the
    // measured q), saturated.
    let modes = RefCell::new([0_u32; 4]);
    let (in_collision, saturated) = (Cell::new(0_u32), Cell::new(0_u32));
    let strategy = (0..snapshots.len(), vec(measurement_draw(), 1..6));
    check(256, strategy, |(k, draws)| {
        let snapshot = &snapshots[k];
        let mut controller = snapshot.controller.clone();
        for (period, draw) in draws.iter().enumerate() {
            let t = snapshot.measurement.t + period as f64 * dt;
            let m = draw.measurement(&snapshot.measurement, t, limits);
            let tau = controller.step(&m);
            let status = controller.status();
            for i in 0..NQ {
                prop_assert!(
                    tau.0[i].is_finite() && tau.0[i].abs() <= limits.tau_max[i],
                    "period {period} from mode {:?}: τ = {:?} for {m:?} (status {status:?})",
                    snapshot.mode,
                    tau.0.as_slice()
                );
            }
            let finite = m.t.is_finite()
                && m.q
                    .iter()
                    .chain(&m.qd)
                    .chain(&m.wrench)
                    .all(|x| x.is_finite());
            if !finite {
                prop_assert_eq!(
                    status.mode,
                    LoggedMode::Fault,
                    "a non-finite measurement must give the safe torque: {:?}",
                    m
                );
            }
            modes.borrow_mut()[match status.mode {
                LoggedMode::Approach => 0,
                LoggedMode::Surface => 1,
                LoggedMode::Tracking => 2,
                LoggedMode::Fault => 3,
            }] += 1;
            saturated.set(saturated.get() + u32::from(status.saturated));
            if m.q.iter().all(|x| x.is_finite()) {
                let f = generated::puma560_nav_factors(&m.q.into(), &paper.params);
                let touching = [
                    f.beta_obstacles[0],
                    f.beta_surface[0],
                    f.beta_bad_regions[0],
                    f.beta_singular[0],
                    f.beta_joint_limits[0],
                ]
                .iter()
                .any(|b| b.is_nan() || *b <= 0.0);
                in_collision.set(in_collision.get() + u32::from(touching));
            }
        }
        Ok(())
    });
    let modes = modes.into_inner();
    println!(
        "control periods per mode (Φ, B, tracking, fault): {modes:?}; in collision or past a joint \
         limit: {}; saturated: {}",
        in_collision.get(),
        saturated.get()
    );
    // The draws reached every mode, the fault path, and states the free space excludes.
    assert!(modes.iter().all(|&n| n > 0), "{modes:?}");
    assert!(in_collision.get() > 0 && saturated.get() > 0);
}

/// The robot file the generated code is built from.
const PUMA560_TOML: &str = include_str!("../codegen/robots/puma560.toml");

/// One edit of a TOML file. Indices are taken modulo the number of lines (numbers, `key = value` lines) of
/// the text at the time the edit is applied.
#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    /// The line without its first `#`: a commented-out key (`# file = …`, `# profile = …`) comes alive,
    /// a comment becomes junk.
    Uncomment(usize),
    InsertLine(usize, String),
    /// The k-th number token replaced by a value.
    ReplaceNumber(usize, String),
    /// The values of two `key = value` lines swapped.
    SwapValues(usize, usize),
    /// The text cut after this many lines plus half a line.
    Truncate(usize),
}

/// Values a number can be replaced with: out of range, non-finite (TOML has nan and inf), of the wrong type,
/// or any other number.
fn replacement() -> impl Strategy<Value = String> {
    let special = prop::sample::select(vec![
        "nan",
        "-nan",
        "inf",
        "-inf",
        "0",
        "-0.0",
        "-1",
        "1e308",
        "-1e308",
        "1e-308",
        "5e-324",
        "1e999",
        "99999999999999999999",
        "-9223372036854775808",
        "18446744073709551615",
    ]);
    let wrong_type = prop::sample::select(vec!["\"text\"", "true", "[]", "[1.0, 2.0]", "{}"]);
    prop_oneof![
        4 => special.prop_map(str::to_owned),
        1 => wrong_type.prop_map(str::to_owned),
        3 => (-1e3..1e3_f64).prop_map(|x| format!("{x:e}")),
        2 => (-1000..1000_i64).prop_map(|n| n.to_string()),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let line = prop::sample::select(vec![
        "[extra]",
        "x = 1",
        "[[obstacles]]",
        "[[bad_regions]]",
        "[[links]]",
        "[[spheres]]",
        "center = [0.0, 0.0, 0.0]",
        "radius = 0.05",
        "link = 7",
        "profile = [[0.0, 5.0], [1.0, 30.0]]",
        "via = [0.0, 0.0, 0.0]",
        "file = \"/nonexistent/robot.toml\"",
        "= 3",
        "[",
        "\"unterminated",
    ])
    .prop_map(str::to_owned);
    prop_oneof![
        2 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => any::<usize>().prop_map(Mutation::Uncomment),
        1 => (any::<usize>(), line).prop_map(|(k, l)| Mutation::InsertLine(k, l)),
        5 => (any::<usize>(), replacement()).prop_map(|(k, v)| Mutation::ReplaceNumber(k, v)),
        2 => (any::<usize>(), any::<usize>()).prop_map(|(i, j)| Mutation::SwapValues(i, j)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

/// Byte ranges of the number tokens of `text` outside comments: a digit (or a sign or point before one) not
/// preceded by a letter, digit or `_`, then every character a TOML number may contain.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut line_start = 0;
    for line in text.split_inclusive('\n') {
        let code = &line[..line.find('#').unwrap_or(line.len())];
        let bytes = code.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let starts = bytes[i].is_ascii_digit()
                || (matches!(bytes[i], b'-' | b'+' | b'.')
                    && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
            let joined = i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
            if starts && !joined {
                let end = (i + 1..bytes.len())
                    .find(|&j| {
                        !(bytes[j].is_ascii_digit()
                            || matches!(bytes[j], b'.' | b'e' | b'E' | b'+' | b'-' | b'_'))
                    })
                    .unwrap_or(bytes.len());
                spans.push((line_start + i, line_start + end));
                i = end;
            } else {
                i += 1;
            }
        }
        line_start += line.len();
    }
    spans
}

/// `text` with `mutations` applied in order.
fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut text = text.to_owned();
    for mutation in mutations {
        let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
        if lines.is_empty() {
            lines.push(String::new());
        }
        let n = lines.len();
        match mutation {
            Mutation::DeleteLine(k) => {
                lines.remove(k % n);
            }
            Mutation::DuplicateLine(k) => {
                let line = lines[k % n].clone();
                lines.insert(k % n, line);
            }
            Mutation::Uncomment(k) => {
                let line = &mut lines[k % n];
                if let Some(at) = line.find('#') {
                    line.remove(at);
                }
            }
            Mutation::InsertLine(k, line) => lines.insert(k % (n + 1), line.clone()),
            Mutation::ReplaceNumber(k, value) => {
                let spans = number_spans(&text);
                if !spans.is_empty() {
                    let (start, end) = spans[k % spans.len()];
                    text.replace_range(start..end, value);
                }
                continue;
            }
            Mutation::SwapValues(i, j) => {
                let keyed: Vec<usize> = (0..n)
                    .filter(|&k| !lines[k].trim_start().starts_with('#') && lines[k].contains('='))
                    .collect();
                if !keyed.is_empty() {
                    let (a, b) = (keyed[i % keyed.len()], keyed[j % keyed.len()]);
                    let split = |line: &str| {
                        let at = line.find('=').unwrap_or(0);
                        (line[..at].to_owned(), line[at..].to_owned())
                    };
                    let ((key_a, value_a), (key_b, value_b)) = (split(&lines[a]), split(&lines[b]));
                    lines[a] = key_a + &value_b;
                    lines[b] = key_b + &value_a;
                }
            }
            Mutation::Truncate(k) => {
                let k = k % n;
                let half: String = lines[k]
                    .chars()
                    .take(lines[k].chars().count() / 2)
                    .collect();
                lines.truncate(k);
                lines.push(half);
            }
        }
        text = lines.join("\n") + "\n";
    }
    text
}

/// An error message must be one line, and say something.
fn one_line(what: &str, message: &str, text: &str) -> TestCaseResult {
    prop_assert!(
        !message.trim().is_empty() && !message.contains('\n'),
        "{what}: the error is not one line: {message:?}\nfor the text:\n{text}"
    );
    Ok(())
}

/// What parsing a scenario gave: accepted (and then every number the runtime uses is finite), refused by the
/// TOML reader, or refused by a check.
#[derive(Default)]
struct Outcomes {
    accepted: Cell<u32>,
    parse: Cell<u32>,
    invalid: Cell<u32>,
}

impl Outcomes {
    fn record(&self, result: Result<Scenario, ScenarioError>, text: &str) -> TestCaseResult {
        let count = |c: &Cell<u32>| c.set(c.get() + 1);
        match result {
            Ok(s) => {
                count(&self.accepted);
                prop_assert!(
                    s.params.0.iter().all(|x| x.is_finite())
                        && s.q0.q.iter().all(|x| x.is_finite()),
                    "an accepted scenario with non-finite parameters or q(0):\n{text}"
                );
            }
            Err(error) => {
                count(match error {
                    ScenarioError::Parse { .. } => &self.parse,
                    _ => &self.invalid,
                });
                one_line("scenario", &error.to_string(), text)?;
            }
        }
        Ok(())
    }

    fn report(&self, what: &str) -> (u32, u32, u32) {
        let counts = (self.accepted.get(), self.parse.get(), self.invalid.get());
        println!(
            "{what}: {} accepted, {} refused by the TOML reader, {} by a check",
            counts.0, counts.1, counts.2
        );
        counts
    }
}

#[test]
fn scenario_parsing_never_panics_on_arbitrary_text() {
    let outcomes = Outcomes::default();
    let strategy = prop_oneof![
        // Any printable text.
        "\\PC{0,400}",
        // Text of TOML's own characters, so that the reader gets past the first byte.
        "[a-z_\\[\\]\\{\\}=,.\"'# 0-9+\\-\n]{0,400}",
        // Arbitrary bytes, read as UTF-8 with replacement characters.
        vec(any::<u8>(), 0..400).prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
    ];
    check(256, strategy, |text| {
        outcomes.record(Scenario::from_toml_str(&text, None), &text)
    });
    outcomes.report("arbitrary text");
}

#[test]
fn scenario_parsing_never_panics_on_mutations_of_the_paper_scenario() {
    let outcomes = Outcomes::default();
    check(256, vec(mutation(), 1..5), |mutations| {
        let text = mutate(PAPER_TOML, &mutations);
        outcomes.record(Scenario::from_toml_str(&text, None), &text)
    });
    let (accepted, parse, invalid) = outcomes.report("mutations of scenarios/paper.toml");
    // The mutations reach both the TOML reader's errors and the checks behind it, and some leave a valid
    // scenario (a comment line deleted, a value swapped with an equal one).
    assert!(accepted > 0 && parse > 0 && invalid > 0);
}

#[test]
fn robot_parsing_never_panics_on_mutations_of_the_puma_file() {
    let paper = &*PAPER;
    let dir = tempfile::tempdir().expect("a temporary folder");
    let robot_path = dir.path().join("robot.toml");
    // The paper's scenario with its robot from the file beside it.
    let commented = "# file = \"../codegen/robots/puma560.toml\"";
    assert!(PAPER_TOML.contains(commented), "paper.toml changed");
    let scenario_text = PAPER_TOML.replacen(commented, "file = \"robot.toml\"", 1);
    std::fs::write(&robot_path, PUMA560_TOML).expect("write the robot file");
    if let Err(error) = Scenario::from_toml_str(&scenario_text, Some(dir.path())) {
        panic!("the paper's scenario with the unchanged robot file beside it: {error}");
    }
    let (accepted, refused) = (Cell::new(0_u32), Cell::new(0_u32));
    let outcomes = Outcomes::default();
    check(256, vec(mutation(), 1..5), |mutations| {
        let text = mutate(PUMA560_TOML, &mutations);
        match Robot::from_toml_str(&text) {
            Ok(robot) => {
                accepted.set(accepted.get() + 1);
                // What the runtime builds from a robot: none may panic, errors are one line.
                match SerialArm::<NQ>::new(&robot) {
                    Ok(arm) => {
                        let _ = arm.fk_jacobian(&Vec6::zeros());
                        let _ = arm.rnea(&Vec6::zeros(), &Vec6::zeros(), &Vec6::zeros());
                    }
                    Err(error) => one_line("SerialArm::new", &error.to_string(), &text)?,
                }
                if let Err(error) = Navigator::new(&robot, &paper.scenario.scene) {
                    one_line("Navigator::new", &error.to_string(), &text)?;
                }
            }
            Err(error) => {
                refused.set(refused.get() + 1);
                one_line("robot", &error.to_string(), &text)?;
            }
        }
        // The same file as a scenario's robot file: refused in one line unless it is still the file the
        // generated code was built from.
        std::fs::write(&robot_path, &text).expect("write the robot file");
        outcomes.record(
            Scenario::from_toml_str(&scenario_text, Some(dir.path())),
            &text,
        )
    });
    println!(
        "mutations of codegen/robots/puma560.toml: {} robots accepted, {} refused",
        accepted.get(),
        refused.get()
    );
    outcomes.report("scenarios with those robot files");
    assert!(accepted.get() > 0 && refused.get() > 0);
}

#[test]
fn file_loading_never_panics_on_arbitrary_bytes() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let path = dir.path().join("file.toml");
    check(128, vec(any::<u8>(), 0..600), |bytes| {
        std::fs::write(&path, &bytes).expect("write the file");
        let shown = String::from_utf8_lossy(&bytes);
        if let Err(error) = Robot::load(&path) {
            one_line("Robot::load", &error.to_string(), &shown)?;
        }
        if let Err(error) = Scenario::load(&path) {
            one_line("Scenario::load", &error.to_string(), &shown)?;
        }
        Ok(())
    });
}

/// Found by the mutation property: `tracking.to = [1e308, …]` puts NaN in the tracking path, and the
/// inverse kinematics of the path check looped forever in `Rotation3::from_matrix` on a NaN matrix. Now the
/// damped least squares gives up on a residual that is not finite, and the scenario is refused.
#[test]
fn inverse_kinematics_of_a_non_finite_or_huge_target_ends() {
    let scenario = &PAPER.scenario;
    for x in [f64::NAN, f64::INFINITY, 1e308] {
        let target = Pose {
            position: Vector3::new(x, 0.1, 0.2),
            rotation: scenario.surface_target.rotation,
        };
        assert!(
            ik::solve_from(&scenario.arm, &target, &scenario.q0.q).is_none(),
            "a solution at x = {x}"
        );
    }
    let text = PAPER_TOML.replacen("to = [-0.328,", "to = [1e308,", 1);
    assert_ne!(text, PAPER_TOML, "paper.toml changed");
    let message = Scenario::from_toml_str(&text, None)
        .expect_err("a tracking target at 1e308 m")
        .to_string();
    assert!(
        message.starts_with("tracking") && !message.contains('\n'),
        "{message}"
    );
}
