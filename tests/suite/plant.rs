//! The plant (RK4 on eq. (1) with the §IV-A contact spring) and the collision monitor, each checked against
//! an independent computation: energy from the frames and the hand-written B(q), the exact foot point of
//! Eberly's method, a static force balance built by hand, the other implementation of the dynamics,
//! brute-force distances, and RK4's order of convergence.
//!
//! Run with `--nocapture` to see the measured numbers; `--ignored plant_speed` prints the cost per step.

use crate::common;

use std::f64::consts::{FRAC_PI_2, PI};
use std::time::Instant;

use common::{NQ, States, puma_arm, puma_robot};
use nalgebra::{Cholesky, IsometryMatrix3, Point3, SVector, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use surfnav::plant::GeneratedArm;
use surfnav::plant::monitor::{
    BadRegion, CollisionMonitor, DEFAULT_EXACT_BELOW, Pair, Part, Target,
};
use surfnav::plant::{
    PhysicsObserver, PhysicsSample, Plant, PlantConfig, PlantDynamics, PlantError, penetration,
};
use surfnav::robot::arm::SerialArm;
use surfnav::robot::{Robot, Sphere};
use surfnav::surface::{Ellipsoid, exact_distance};

type V6 = SVector<f64, NQ>;

const DT: f64 = 1e-3;
/// The paper's stiffness (§VI).
const K_E: f64 = 1e3;
const SEMI_AXES: [f64; 3] = [0.5, 0.3, 0.2];

fn generated() -> GeneratedArm {
    GeneratedArm::for_robot(&puma_robot()).expect("the robot file has generated code")
}

fn v6(values: [f64; NQ]) -> V6 {
    V6::from(values)
}

/// Potential energy U(q) = −Σ mᵢ·gravityᵀ·(Rᵢ·comᵢ + pᵢ), from the link masses and centres of mass placed by
/// the hand-written frames: no use of g(q).
fn potential_energy(robot: &Robot, arm: &SerialArm<NQ>, q: &V6) -> f64 {
    let gravity = Vector3::from(robot.gravity);
    arm.frames(q)
        .iter()
        .zip(&robot.links)
        .map(|(frame, link)| -link.mass * gravity.dot(&(frame * Point3::from(link.com)).coords))
        .sum()
}

/// Kinetic energy ½q̇ᵀB(q)q̇ with the hand-written CRBA (armature included).
fn kinetic_energy(arm: &SerialArm<NQ>, q: &V6, qd: &V6) -> f64 {
    0.5 * qd.dot(&(arm.crba(q) * qd))
}

/// The spring's energy ½K_e·π², with π from Eberly's exact foot point (not from the plant's Newton).
fn spring_energy(surface: &Ellipsoid, p: &Vector3<f64>) -> f64 {
    let depth = (-surface.foot_point(p).signed_distance).max(0.0);
    0.5 * surface.stiffness() * depth * depth
}

/// An axis-aligned ellipsoid of the paper's shape whose surface point with outward normal `normal` is at
/// `point`.
fn surface_touching(point: &Vector3<f64>, normal: &Vector3<f64>, stiffness: f64) -> Ellipsoid {
    let a = Vector3::from(SEMI_AXES);
    let n = normal.normalize();
    // On Σ(yᵢ/aᵢ)² = 1 the normal is along y/a², so y = a²∘n / ‖a∘n‖.
    let y = a.component_mul(&a).component_mul(&n) / a.component_mul(&n).norm();
    Ellipsoid::new(point - y, a, Vector3::zeros(), stiffness).unwrap()
}

/// A rotated ellipsoid of the paper's shape placed so that `p` is at depth `depth` under its surface point
/// g(s₁, s₂); returns the surface and the outward normal there.
fn surface_with_depth(
    p: &Vector3<f64>,
    s: (f64, f64),
    depth: f64,
    rpy: Vector3<f64>,
) -> (Ellipsoid, Vector3<f64>) {
    let a = Vector3::from(SEMI_AXES);
    let at_origin = Ellipsoid::new(Vector3::zeros(), a, rpy, K_E).unwrap();
    let offset = at_origin.offset_point(s.0, s.1, -depth);
    let surface = Ellipsoid::new(p - offset, a, rpy, K_E).unwrap();
    (surface, surface.normal(s.0, s.1))
}

/// Joint PD about a moving target with gravity compensation from the hand-written model, the controller the
/// plant tests close the loop with: τ = g(q) + Kp(q_d(t) − q) − Kd·q̇, q_d(t) = q_c + A·sin(ωt).
struct JointPd {
    arm: SerialArm<NQ>,
    centre: V6,
    amplitude: V6,
    omega: f64,
}

impl JointPd {
    const KP: [f64; NQ] = [400.0, 400.0, 200.0, 20.0, 20.0, 10.0];
    const KD: [f64; NQ] = [40.0, 40.0, 20.0, 2.0, 2.0, 1.0];

    fn torque(&self, t: f64, q: &V6, qd: &V6) -> V6 {
        let target = self.centre + self.amplitude * (self.omega * t).sin();
        self.arm.gravity(q) + v6(Self::KP).component_mul(&(target - q))
            - v6(Self::KD).component_mul(qd)
    }
}

/// Runs `plant` under `controller` for `periods` control periods of `dt`, calling `each` after every period.
fn run<D: PlantDynamics<NQ>, O: PhysicsObserver<NQ>>(
    plant: &mut Plant<D, NQ>,
    controller: &JointPd,
    periods: usize,
    dt: f64,
    observer: &mut O,
    mut each: impl FnMut(&Plant<D, NQ>),
) {
    for _ in 0..periods {
        let tau = controller.torque(plant.t(), plant.q(), plant.qd());
        plant.step_observed(&tau, dt, observer).unwrap();
        each(plant);
    }
}

/// The contact scenario of several tests: the PD above pushes the end effector into a rotated surface placed
/// so that at q_c the end effector is 5 mm inside, while q_d(t) sweeps it along the surface.
fn contact_scenario() -> (JointPd, Ellipsoid, V6) {
    scenario(0.005, v6([0.08, 0.05, 0.06, 0.3, 0.2, 0.4]))
}

/// The PD's target q_c puts the end effector `depth` under the surface, and q_d(t) sweeps `amplitude` about
/// it; the run starts 2 cm off q_c.
fn scenario(depth: f64, amplitude: V6) -> (JointPd, Ellipsoid, V6) {
    let arm = puma_arm();
    let centre = v6([0.2, 0.5, -2.4, 0.3, 0.9, 0.2]);
    let p = arm.end_effector(&centre).translation.vector;
    let (surface, _) = surface_with_depth(&p, (0.4, 0.9), depth, Vector3::new(0.2, -0.3, 0.5));
    let controller = JointPd {
        arm,
        centre,
        amplitude,
        omega: 2.0,
    };
    // Start 2 cm off the target, out of contact, so that the run makes and breaks contact.
    let q0 = centre + v6([0.0, -0.02, 0.01, 0.0, 0.0, 0.0]);
    (controller, surface, q0)
}

/// An observer that keeps the smallest and largest penetration seen at the physics steps.
#[derive(Default)]
struct PenetrationRange {
    steps: usize,
    in_contact: usize,
    max: f64,
    min: f64,
}

impl PhysicsObserver<NQ> for PenetrationRange {
    fn observe<D: PlantDynamics<NQ>>(&mut self, sample: &PhysicsSample<'_, D, NQ>) {
        let depth = sample.contact.penetration;
        if self.steps == 0 {
            self.min = depth;
        }
        self.steps += 1;
        self.in_contact += usize::from(sample.contact.in_contact());
        self.max = self.max.max(depth);
        self.min = self.min.min(depth);
    }
}

#[test]
fn exact_distance_equals_eberly() {
    // The plant's Newton foot point (with its Eberly fallback) against Eberly's bisection alone, from a
    // nanometre to deep inside and to a metre outside, on a rotated and translated ellipsoid and on a
    // near-sphere: the contact's penetration and the monitor's distances.
    let surfaces = [
        Ellipsoid::new(
            Vector3::new(0.1, -0.2, 0.3),
            Vector3::from(SEMI_AXES),
            Vector3::new(0.3, -0.5, 1.2),
            K_E,
        )
        .unwrap(),
        Ellipsoid::new(
            Vector3::zeros(),
            Vector3::new(0.3, 0.3, 0.29),
            Vector3::zeros(),
            K_E,
        )
        .unwrap(),
    ];
    let mut rng = Pcg64::seed_from_u64(11);
    let (mut worst_depth, mut worst_normal) = (0.0_f64, 0.0_f64);
    let (mut worst_outside, mut worst_outside_normal) = (0.0_f64, 0.0_f64);
    for surface in &surfaces {
        for _ in 0..20_000 {
            let (s1, s2) = (
                rng.random_range(-PI..PI),
                rng.random_range(-FRAC_PI_2..FRAC_PI_2),
            );
            // Depths log-uniform from 1e-9 m to 0.15 m (0.75·a_min: past the Newton's first-step pole).
            let depth = 10f64.powf(rng.random_range(-9.0..-0.83));
            let p = surface.point(s1, s2) - depth * surface.normal(s1, s2);
            let foot = surface.foot_point(&p);
            let exact_normal = surface.normal_at(&foot.point).unwrap();
            let got = penetration(surface, &p).expect("inside");
            worst_depth = worst_depth.max((got.depth + foot.signed_distance).abs());
            worst_normal = worst_normal.max((got.normal - exact_normal).norm());
            let d = exact_distance(surface, &p);
            assert_eq!((-d.signed_distance, d.normal), (got.depth, got.normal));
            // Outside, from a nanometre to a metre: no contact, and the distance the monitor uses.
            let height = 10f64.powf(rng.random_range(-9.0..0.0));
            let outside = surface.point(s1, s2) + height * surface.normal(s1, s2);
            assert!(penetration(surface, &outside).is_none());
            let foot = surface.foot_point(&outside);
            let d = exact_distance(surface, &outside);
            worst_outside = worst_outside.max((d.signed_distance - foot.signed_distance).abs());
            let normal = surface.normal_at(&foot.point).unwrap();
            worst_outside_normal = worst_outside_normal.max((d.normal - normal).norm());
        }
        assert!(penetration(surface, &surface.centre()).is_some_and(|p| p.depth > 0.0));
    }
    println!(
        "vs Eberly: inside depth {worst_depth:.2e} m, normal {worst_normal:.2e}; outside distance \
         {worst_outside:.2e} m, normal {worst_outside_normal:.2e}"
    );
    assert!(worst_depth < 1e-14, "depth error {worst_depth:e}");
    assert!(worst_normal < 1e-11, "normal error {worst_normal:e}");
    assert!(worst_outside < 1e-14, "distance error {worst_outside:e}");
    assert!(
        worst_outside_normal < 1e-11,
        "normal error {worst_outside_normal:e}"
    );
}

/// Energy along a run at τ held constant: E = ½q̇ᵀBq̇ + U(q) + ½K_eπ² − τᵀq (a constant τ is the gradient of
/// τᵀq, so its work is τᵀΔq). Returns the largest |E − E₀| relative to the largest kinetic energy, that
/// kinetic energy, and the penetration range seen at the physics steps.
fn energy_drift(
    q0: V6,
    tau: V6,
    surface: Option<Ellipsoid>,
    substeps: usize,
    seconds: f64,
) -> (f64, f64, PenetrationRange) {
    let (robot, arm) = (puma_robot(), puma_arm());
    let config = PlantConfig {
        substeps,
        surface,
        ..PlantConfig::default()
    };
    let mut plant = Plant::new(generated(), q0, V6::zeros(), config).unwrap();
    let energy = |plant: &Plant<GeneratedArm, NQ>| {
        let (q, qd) = (plant.q(), plant.qd());
        let spring = surface.map_or(0.0, |s| {
            spring_energy(&s, &arm.end_effector(q).translation.vector)
        });
        kinetic_energy(&arm, q, qd) + potential_energy(&robot, &arm, q) + spring - tau.dot(q)
    };
    let e0 = energy(&plant);
    let (mut drift, mut kinetic) = (0.0_f64, 0.0_f64);
    let mut range = PenetrationRange::default();
    for _ in 0..(seconds / DT).round() as usize {
        plant.step_observed(&tau, DT, &mut range).unwrap();
        drift = drift.max((energy(&plant) - e0).abs());
        kinetic = kinetic.max(kinetic_energy(&arm, plant.q(), plant.qd()));
    }
    (drift / kinetic, kinetic, range)
}

#[test]
fn unactuated_arm_conserves_energy() {
    // (a) τ = 0, no contact: the arm falls and swings under gravity for 2 s at a 0.25 ms physics step.
    let q0 = v6([0.2, 0.3, -2.0, 0.4, 0.9, 0.2]);
    let (drift, kinetic, _) = energy_drift(q0, V6::zeros(), None, 4, 2.0);
    println!("free fall, 2 s at 0.25 ms: |ΔE|/max KE = {drift:.2e} (max KE {kinetic:.1} J)");
    assert!(kinetic > 10.0, "the arm should swing, max KE {kinetic}");
    assert!(drift < 1e-11, "energy drift {drift:e}");
}

#[test]
fn falling_onto_the_surface_conserves_energy_with_the_spring() {
    // (b) The surface is placed 1 cm from the end effector along its initial acceleration under gravity,
    // facing it, so the end effector falls onto it, penetrates and bounces. Energy includes ½K_eπ² (π from
    // Eberly's exact distance): conserved only if the contact force is K_e·π·N with the right sign and enters
    // eq. (1) through Jᵀ. Two runs: τ = 0 (the arm's whole weight sinks it deep, through the Eberly
    // fallback), and τ held at 0.9·g(q₀) (a tenth of the weight; centimetres of penetration).
    let arm = puma_arm();
    let q0 = v6([0.2, 0.3, -2.0, 0.4, 0.9, 0.2]);
    let g0 = arm.gravity(&q0);
    let direction = arm.jacobian(&q0).fixed_rows::<3>(0)
        * arm
            .forward_dynamics(&q0, &V6::zeros(), &V6::zeros())
            .unwrap();
    let p0 = arm.end_effector(&q0).translation.vector;
    let contact = p0 + 0.01 * direction.normalize();
    let surface = surface_touching(&contact, &-direction, K_E);
    for (tau, label) in [(V6::zeros(), "τ = 0"), (0.9 * g0, "τ = 0.9 g(q0)")] {
        for substeps in [4, 1] {
            let (drift, kinetic, range) = energy_drift(q0, tau, Some(surface), substeps, 1.5);
            println!(
                "{label}, {:.2} ms: |ΔE|/max KE = {drift:.2e} (max KE {kinetic:.2} J), max penetration \
                 {:.1} mm, in contact {} of {} steps",
                1e3 * DT / substeps as f64,
                1e3 * range.max,
                range.in_contact,
                range.steps
            );
            assert!(range.max > 0.005, "the end effector should penetrate");
            assert!(range.in_contact > 100 && range.in_contact < range.steps);
            let tolerance = if substeps == 4 { 1e-7 } else { 2e-6 };
            assert!(drift < tolerance, "energy drift {drift:e}");
        }
    }
}

#[test]
fn contact_force_holds_the_arm_in_static_equilibrium() {
    // (c) At a configuration whose end effector is at depth π_d under a surface point with normal N (placed
    // by hand), τ = g(q) + Jᵀ·F_d with F_d = [−K_e·π_d·N; 0] must hold the arm still: the plant measures F_d
    // and its q̈ is zero, with either model. The opposite sign of the contact term must not.
    let arm = puma_arm();
    let q = v6([-0.4, 0.7, -2.2, 0.6, 1.1, -0.3]);
    let p = arm.end_effector(&q).translation.vector;
    let depth = 0.004;
    let (surface, normal) =
        surface_with_depth(&p, (2.1, -0.4), depth, Vector3::new(0.4, 0.1, -0.7));
    let force = -K_E * depth * normal;
    let wrench = SVector::<f64, 6>::new(force.x, force.y, force.z, 0.0, 0.0, 0.0);
    let tau = arm.gravity(&q) + arm.jacobian(&q).transpose() * wrench;
    let config = PlantConfig {
        surface: Some(surface),
        ..PlantConfig::default()
    };
    let check = |plant_q: &V6, plant_qd: &V6, measured: &SVector<f64, 6>, qdd: &V6| {
        assert!((measured - wrench).norm() < 1e-12, "measured {measured}");
        assert!(qdd.norm() < 1e-9, "q̈ = {qdd}");
        assert!((plant_q - q).norm() < 1e-11 && plant_qd.norm() < 1e-10);
    };
    let mut plant = Plant::new(generated(), q, V6::zeros(), config).unwrap();
    assert!((plant.contact().penetration - depth).abs() < 1e-15);
    for _ in 0..100 {
        plant.step(&tau, DT).unwrap();
    }
    let qdd = plant
        .terms()
        .acceleration(&tau, &plant.measured_wrench())
        .unwrap();
    check(plant.q(), plant.qd(), &plant.measured_wrench(), &qdd);
    let mut hand = Plant::new(arm, q, V6::zeros(), config).unwrap();
    hand.step(&tau, DT).unwrap();
    let qdd =
        PlantDynamics::forward_dynamics(&arm, hand.q(), hand.qd(), &tau, &hand.measured_wrench())
            .unwrap();
    check(hand.q(), hand.qd(), &hand.measured_wrench(), &qdd);
    // The wrong sign: τ = g − JᵀF_d accelerates the arm.
    let wrong = arm.gravity(&q) - arm.jacobian(&q).transpose() * wrench;
    let plant = Plant::new(generated(), q, V6::zeros(), config).unwrap();
    let qdd = plant
        .terms()
        .acceleration(&wrong, &plant.measured_wrench())
        .unwrap();
    assert!(qdd.norm() > 0.1, "q̈ = {qdd}");
}

#[test]
fn generated_and_hand_written_plants_agree() {
    // (d) The same closed loop on both models for 2 s, making and breaking contact.
    let (controller, surface, q0) = contact_scenario();
    let config = PlantConfig {
        surface: Some(surface),
        ..PlantConfig::default()
    };
    let mut fast = Plant::new(generated(), q0, V6::zeros(), config).unwrap();
    let mut hand = Plant::new(puma_arm(), q0, V6::zeros(), config).unwrap();
    let (mut dq, mut dqd, mut df) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut range = PenetrationRange::default();
    for _ in 0..2000 {
        let tau = controller.torque(fast.t(), fast.q(), fast.qd());
        let f_fast = fast.step_observed(&tau, DT, &mut range).unwrap();
        let tau = controller.torque(hand.t(), hand.q(), hand.qd());
        let f_hand = hand.step(&tau, DT).unwrap();
        dq = dq.max((fast.q() - hand.q()).amax());
        dqd = dqd.max((fast.qd() - hand.qd()).amax());
        df = df.max((f_fast - f_hand).amax());
        // The frames the monitor gets from either model.
        let (a, b) = (
            fast.dynamics().frames(fast.q()),
            puma_arm().frames(fast.q()),
        );
        for (x, y) in a.links.iter().zip(&b) {
            assert!((x.to_homogeneous() - y.to_homogeneous()).amax() < 1e-13);
        }
        assert!((a.end_effector.translation.vector - fast.terms().ee_position).norm() < 1e-14);
    }
    println!(
        "generated vs hand-written over 2 s: |Δq| {dq:.1e} rad, |Δq̇| {dqd:.1e} rad/s, |ΔF| {df:.1e} N; \
         max penetration {:.2} mm, contact {} of {} steps",
        1e3 * range.max,
        range.in_contact,
        range.steps
    );
    assert!(range.in_contact > 100 && range.in_contact < range.steps);
    assert!(dq < 1e-10 && dqd < 1e-9 && df < 1e-7);
}

#[test]
fn rk4_converges_at_fourth_order() {
    // (f) Control period 8 ms (so the zero-order hold is the same input sequence for every physics step), 1,
    // 2, 4, 8 substeps: each halving of h must shrink the change of the final state about 16-fold. Once in
    // free space, once pressing on the surface throughout (no contact transitions, where the force's
    // derivative jumps and RK4 drops to low order). Pressing: the target is 2 cm deep and q_d(t) moves the
    // end effector by about a centimetre, from the state the PD settles to at q_c, so the end effector never
    // leaves the surface.
    let (mut controller, surface, _) = scenario(0.02, V6::zeros());
    let config = PlantConfig {
        substeps: 8,
        surface: Some(surface),
        ..PlantConfig::default()
    };
    let mut settling = Plant::new(generated(), controller.centre, V6::zeros(), config).unwrap();
    run(&mut settling, &controller, 3000, DT, &mut (), |_| ());
    let pressing = *settling.q();
    controller.amplitude = v6([0.02, 0.01, 0.01, 0.2, 0.2, 0.3]);
    let free = v6([0.1, 0.4, -2.3, 0.2, 0.8, 0.0]);
    for (label, surface, q0) in [
        ("free space", None, free),
        ("in contact", Some(surface), pressing),
    ] {
        let finals: Vec<(V6, V6, PenetrationRange)> = [1, 2, 4, 8]
            .iter()
            .map(|&substeps| {
                let config = PlantConfig {
                    substeps,
                    surface,
                    ..PlantConfig::default()
                };
                let mut plant = Plant::new(generated(), q0, V6::zeros(), config).unwrap();
                let mut range = PenetrationRange::default();
                run(&mut plant, &controller, 125, 8e-3, &mut range, |_| ());
                if surface.is_some() {
                    println!(
                        "  {substeps} substep(s): penetration {:.1}–{:.1} mm",
                        1e3 * range.min,
                        1e3 * range.max
                    );
                }
                (*plant.q(), *plant.qd(), range)
            })
            .collect();
        let change = |k: usize| {
            (finals[k].0 - finals[k + 1].0).norm() + (finals[k].1 - finals[k + 1].1).norm()
        };
        let ratios = [change(0) / change(1), change(1) / change(2)];
        println!(
            "{label}: changes {:.2e}, {:.2e}, {:.2e}; ratios {:.1}, {:.1}",
            change(0),
            change(1),
            change(2),
            ratios[0],
            ratios[1]
        );
        if surface.is_some() {
            for (_, _, range) in &finals {
                assert_eq!(
                    range.in_contact, range.steps,
                    "contact must hold throughout"
                );
            }
        }
        for ratio in ratios {
            assert!((12.0..20.0).contains(&ratio), "ratio {ratio}");
        }
    }
}

#[test]
fn one_substep_accuracy() {
    // The measurement behind DEFAULT_SUBSTEPS: the contact scenario at 1 kHz, K_e = 10³ N/m, armature on,
    // with 1, 2 and 8 substeps against a 64-substep reference; largest errors over 2 s in q, end-effector
    // position and measured force.
    let (controller, surface, q0) = contact_scenario();
    let arm = puma_arm();
    let trajectory = |substeps: usize| {
        let config = PlantConfig {
            substeps,
            surface: Some(surface),
            ..PlantConfig::default()
        };
        let mut plant = Plant::new(generated(), q0, V6::zeros(), config).unwrap();
        let mut out = Vec::new();
        run(&mut plant, &controller, 2000, DT, &mut (), |plant| {
            out.push((*plant.q(), plant.measured_wrench()));
        });
        out
    };
    let reference = trajectory(64);
    let peak_force = reference.iter().map(|(_, f)| f.norm()).fold(0.0, f64::max);
    let mut errors = Vec::new();
    for substeps in [1, 2, 8] {
        let (mut eq, mut ep, mut ef) = (0.0_f64, 0.0_f64, 0.0_f64);
        for ((q, f), (q_ref, f_ref)) in trajectory(substeps).iter().zip(&reference) {
            eq = eq.max((q - q_ref).amax());
            let p = arm.end_effector(q).translation.vector;
            let p_ref = arm.end_effector(q_ref).translation.vector;
            ep = ep.max((p - p_ref).norm());
            ef = ef.max((f - f_ref).norm());
        }
        println!(
            "{substeps} substep(s) ({:.3} ms): |Δq| {eq:.2e} rad, |Δp| {ep:.2e} m, |ΔF| {ef:.2e} N \
             (peak force {peak_force:.1} N)",
            1e3 * DT / substeps as f64
        );
        errors.push((eq, ep, ef));
    }
    assert!(peak_force > 5.0);
    // One millisecond is already accurate to a micrometre and a millinewton; the default halves the step for
    // a 16-fold margin.
    assert!(errors[0].1 < 1e-6 && errors[0].2 < 1e-3, "{:?}", errors[0]);
    assert!(errors[1].1 < errors[0].1 / 4.0 && errors[2].1 < errors[1].1 / 4.0);
}

#[test]
fn invalid_input_is_refused_and_leaves_the_state_alone() {
    let q0 = v6([0.2, 0.3, -2.0, 0.4, 0.9, 0.2]);
    let mut plant = Plant::new(generated(), q0, V6::zeros(), PlantConfig::default()).unwrap();
    plant.step(&V6::zeros(), DT).unwrap();
    let (t, q, qd) = (plant.t(), *plant.q(), *plant.qd());
    let mut tau = V6::zeros();
    tau[3] = f64::NAN;
    assert!(matches!(
        plant.step(&tau, DT),
        Err(PlantError::Torque { joint: 4, .. })
    ));
    tau[3] = f64::INFINITY;
    assert!(plant.step(&tau, DT).is_err());
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            plant.step(&V6::zeros(), dt),
            Err(PlantError::Period(_))
        ));
    }
    assert_eq!((plant.t(), *plant.q(), *plant.qd()), (t, q, qd));
    assert!(
        plant
            .q()
            .iter()
            .chain(plant.qd().iter())
            .all(|x| x.is_finite())
    );
    // Bad configurations and states.
    let bad = |config: PlantConfig| Plant::new(generated(), q0, V6::zeros(), config).unwrap_err();
    assert_eq!(
        bad(PlantConfig {
            substeps: 0,
            ..PlantConfig::default()
        }),
        PlantError::Substeps
    );
    assert!(matches!(
        bad(PlantConfig {
            contact_damping: -1.0,
            contact_friction: 0.0,
            ..PlantConfig::default()
        }),
        PlantError::Damping(_)
    ));
    let mut q_nan = q0;
    q_nan[0] = f64::NAN;
    assert!(matches!(
        Plant::new(generated(), q_nan, V6::zeros(), PlantConfig::default()),
        Err(PlantError::State { .. })
    ));
    assert!(plant.set_state(0.0, q_nan, V6::zeros()).is_err());
    assert_eq!((plant.t(), *plant.q(), *plant.qd()), (t, q, qd));
}

#[test]
fn contact_damping_dissipates_and_never_pulls() {
    // With c > 0 the falling arm loses energy in contact and the normal force stays ≥ 0.
    let arm = puma_arm();
    let q0 = v6([0.2, 0.3, -2.0, 0.4, 0.9, 0.2]);
    let direction = arm.jacobian(&q0).fixed_rows::<3>(0)
        * arm
            .forward_dynamics(&q0, &V6::zeros(), &V6::zeros())
            .unwrap();
    let p0 = arm.end_effector(&q0).translation.vector;
    let surface = surface_touching(&(p0 + 0.01 * direction.normalize()), &-direction, K_E);
    let tau = 0.9 * arm.gravity(&q0);
    struct Forces(f64, usize);
    impl PhysicsObserver<NQ> for Forces {
        fn observe<D: PlantDynamics<NQ>>(&mut self, sample: &PhysicsSample<'_, D, NQ>) {
            self.0 = self.0.min(sample.contact.normal_force);
            self.1 +=
                usize::from(sample.contact.in_contact() && sample.contact.normal_force == 0.0);
        }
    }
    let config = PlantConfig {
        surface: Some(surface),
        contact_damping: 2000.0,
        contact_friction: 0.0,
        ..PlantConfig::default()
    };
    let mut plant = Plant::new(generated(), q0, V6::zeros(), config).unwrap();
    let mut forces = Forces(0.0, 0);
    let robot = puma_robot();
    let energy = |plant: &Plant<GeneratedArm, NQ>| {
        let (q, qd) = (plant.q(), plant.qd());
        kinetic_energy(&arm, q, qd)
            + potential_energy(&robot, &arm, q)
            + spring_energy(&surface, &arm.end_effector(q).translation.vector)
            - tau.dot(q)
    };
    let e0 = energy(&plant);
    for _ in 0..1500 {
        plant.step_observed(&tau, DT, &mut forces).unwrap();
    }
    let lost = e0 - energy(&plant);
    println!(
        "damped contact: {lost:.3} J dissipated in 1.5 s, {} steps inside the surface at zero force (the \
         clamp)",
        forces.1
    );
    assert!(forces.0 >= 0.0);
    // The undamped run conserves this energy to 1e-7 (the test above); damping must lose far more.
    assert!(lost > 0.01, "energy lost {lost}");
}

/// A random rigid transform.
fn random_frame(rng: &mut Pcg64) -> IsometryMatrix3<f64> {
    let axis = Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    let rotation = UnitQuaternion::from_scaled_axis(axis * 2.0).to_rotation_matrix();
    let translation = Translation3::new(
        rng.random_range(-0.5..0.5),
        rng.random_range(-0.5..0.5),
        rng.random_range(-0.5..0.5),
    );
    IsometryMatrix3::from_parts(translation, rotation)
}

/// Brute-force signed distance of `p` to an ellipsoid: the nearest of a dense parametric grid of surface
/// points (2000 × 1000), then of a 400 × 400 grid spanning ±2 cells around it; negative inside.
fn brute_force_signed_distance(e: &Ellipsoid, p: &Vector3<f64>) -> f64 {
    let nearest = |s1: (f64, f64, usize), s2: (f64, f64, usize)| {
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for i in 0..=s1.2 {
            let u = s1.0 + (s1.1 - s1.0) * i as f64 / s1.2 as f64;
            for j in 0..=s2.2 {
                let v =
                    (s2.0 + (s2.1 - s2.0) * j as f64 / s2.2 as f64).clamp(-FRAC_PI_2, FRAC_PI_2);
                let d = (e.point(u, v) - p).norm_squared();
                if d < best.0 {
                    best = (d, u, v);
                }
            }
        }
        best
    };
    let (n1, n2) = (2000, 1000);
    let (h1, h2) = (2.0 * PI / n1 as f64, PI / n2 as f64);
    let (_, u, v) = nearest((-PI, PI, n1), (-FRAC_PI_2, FRAC_PI_2, n2));
    let (d2, _, _) = nearest(
        (u - 2.0 * h1, u + 2.0 * h1, 400),
        (v - 2.0 * h2, v + 2.0 * h2, 400),
    );
    d2.sqrt().copysign(e.implicit(p))
}

fn obstacles() -> Vec<Ellipsoid> {
    vec![
        Ellipsoid::new(
            Vector3::new(0.3, -0.2, 0.4),
            Vector3::new(0.12, 0.08, 0.2),
            Vector3::new(0.4, -0.2, 0.9),
            1.0,
        )
        .unwrap(),
        Ellipsoid::new(
            Vector3::new(-0.25, 0.3, 0.1),
            Vector3::new(0.1, 0.15, 0.1),
            Vector3::new(-0.3, 0.7, 0.1),
            1.0,
        )
        .unwrap(),
    ]
}

#[test]
fn monitor_clearances_equal_brute_force_distances() {
    // (e) Random spheres on random frames against two rotated obstacles, a rotated surface and bad regions:
    // every clearance of the exact monitor equals the brute-force one; the default monitor's minima are the
    // same below 5 cm and lower bounds above it.
    let mut rng = Pcg64::seed_from_u64(5);
    let obstacles = obstacles();
    let surface = Ellipsoid::new(
        Vector3::new(0.05, -0.1, -0.1),
        Vector3::from(SEMI_AXES),
        Vector3::new(0.2, 0.1, -0.4),
        K_E,
    )
    .unwrap();
    let bad_regions = [
        BadRegion {
            centre: Vector3::new(0.1, 0.2, 0.1),
            radius: 0.05,
        },
        BadRegion {
            centre: Vector3::new(-0.2, 0.0, 0.3),
            radius: 0.0,
        },
    ];
    let mut worst = 0.0_f64;
    let mut exact_below_threshold = 0;
    for _ in 0..6 {
        let links: [IsometryMatrix3<f64>; NQ] = std::array::from_fn(|_| random_frame(&mut rng));
        let spheres: Vec<Sphere> = (0..4)
            .map(|_| Sphere {
                link: rng.random_range(1..=NQ),
                center: [
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                ],
                radius: rng.random_range(0.01..0.1),
            })
            .collect();
        let ee = Vector3::new(
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
            rng.random_range(-0.5..0.5),
        );
        let mut exact = CollisionMonitor::<NQ>::new(&spheres, &obstacles, &surface, &bad_regions)
            .unwrap()
            .with_exact_below(f64::INFINITY)
            .unwrap();
        let mut default =
            CollisionMonitor::<NQ>::new(&spheres, &obstacles, &surface, &bad_regions).unwrap();
        let collided = exact.record(0.25, &links, &ee);
        assert_eq!(default.record(0.25, &links, &ee), collided);
        let mut any_negative = false;
        for (record, bounded) in exact.pairs().iter().zip(default.pairs()) {
            let (centre, radius) = match record.pair.part {
                Part::Sphere { index, link } => {
                    let s = &spheres[index];
                    assert_eq!(s.link, link);
                    ((links[link - 1] * Point3::from(s.center)).coords, s.radius)
                }
                Part::EndEffector => (ee, 0.0),
            };
            let expected = match record.pair.target {
                Target::Obstacle(i) => brute_force_signed_distance(&obstacles[i], &centre) - radius,
                Target::Surface => brute_force_signed_distance(&surface, &centre) - radius,
                Target::BadRegion(i) => {
                    (centre - bad_regions[i].centre).norm() - bad_regions[i].radius
                }
            };
            let m = record.minimum.unwrap();
            assert!(m.exact && m.time == 0.25);
            worst = worst.max((m.clearance - expected).abs());
            any_negative |= m.clearance < 0.0;
            let b = bounded.minimum.unwrap();
            assert_eq!(bounded.pair, record.pair);
            assert!(b.clearance <= m.clearance);
            if m.clearance < DEFAULT_EXACT_BELOW {
                assert!(b.exact && b.clearance == m.clearance, "{}", record.pair);
                exact_below_threshold += 1;
            } else {
                assert!(b.clearance >= DEFAULT_EXACT_BELOW || b.exact);
            }
        }
        assert_eq!(collided, any_negative);
        assert_eq!(exact.collisions(), u64::from(any_negative));
        let (pair, m) = exact.global_minimum().unwrap();
        assert!(
            exact
                .pairs()
                .iter()
                .all(|r| r.minimum.unwrap().clearance >= m.clearance)
        );
        assert!(exact.pairs().iter().any(|r| r.pair == pair));
    }
    println!(
        "monitor vs brute force: worst {worst:.1e} m; {exact_below_threshold} pairs below 5 cm"
    );
    assert!(worst < 1e-8, "worst {worst:e}");
    assert!(exact_below_threshold > 0);
}

#[test]
fn overlapping_sphere_counts_as_a_collision() {
    // A sphere whose centre is 2 cm outside obstacle 0 with radius 5 cm overlaps it by 3 cm.
    let obstacles = obstacles();
    let o = &obstacles[0];
    let (s1, s2) = (0.7, 0.3);
    let surface_point = o.point(s1, s2);
    let centre = surface_point + 0.02 * o.normal(s1, s2);
    let links = [IsometryMatrix3::identity(); NQ];
    let spheres = [Sphere {
        link: 3,
        center: centre.into(),
        radius: 0.05,
    }];
    let surface = Ellipsoid::new(
        Vector3::new(5.0, 5.0, 5.0),
        Vector3::from(SEMI_AXES),
        Vector3::zeros(),
        K_E,
    )
    .unwrap();
    let mut monitor = CollisionMonitor::<NQ>::new(&spheres, &obstacles, &surface, &[]).unwrap();
    let far = Vector3::new(3.0, 0.0, 0.0);
    assert!(monitor.record(0.0, &links, &far));
    let pair = Pair {
        part: Part::Sphere { index: 0, link: 3 },
        target: Target::Obstacle(0),
    };
    let m = monitor.pair(pair).unwrap().minimum.unwrap();
    assert!((m.clearance + 0.03).abs() < 1e-12, "{}", m.clearance);
    assert_eq!(monitor.collisions(), 1);
    assert_eq!(monitor.first_collision(), Some((0.0, pair)));
    // Moving the arm away: no new collision, the minimum and its time stay.
    let away = [IsometryMatrix3::translation(2.0, 0.0, 0.0); NQ];
    assert!(!monitor.record(0.001, &away, &far));
    assert_eq!(monitor.collisions(), 1);
    assert_eq!(monitor.steps(), 2);
    assert_eq!(monitor.pair(pair).unwrap().minimum.unwrap(), m);
    assert_eq!(monitor.global_minimum().unwrap().0, pair);
    // The end effector inside obstacle 1 collides too.
    assert!(monitor.record(0.002, &away, &obstacles[1].centre()));
    assert_eq!(monitor.collisions(), 2);
    let summary = monitor.to_string();
    println!("{summary}");
    assert!(summary.contains("sphere 0 (link 3) – obstacle 0: -0.0300 m at t = 0.0000 s"));
    assert!(summary.contains("2 with a negative clearance"));
    // A sphere on a frame the arm does not have is refused.
    let bad = [Sphere {
        link: 7,
        center: [0.0; 3],
        radius: 0.1,
    }];
    assert!(CollisionMonitor::<NQ>::new(&bad, &obstacles, &surface, &[]).is_err());
}

#[test]
fn monitor_runs_at_every_physics_step() {
    // The monitor hooked to the plant sees every physics step, with the robot file's spheres: its step count
    // is the plant's, and its minima occur at physics-step times, including between control periods.
    let robot = puma_robot();
    let (controller, surface, q0) = contact_scenario();
    let config = PlantConfig {
        substeps: 4,
        surface: Some(surface),
        ..PlantConfig::default()
    };
    let mut plant = Plant::new(generated(), q0, V6::zeros(), config).unwrap();
    let obstacles = obstacles();
    let p0 = plant.terms().ee_position;
    let bad = [BadRegion {
        centre: p0 + Vector3::new(0.0, 0.03, 0.0),
        radius: 0.01,
    }];
    let mut monitor =
        CollisionMonitor::<NQ>::new(&robot.spheres, &obstacles, &surface, &bad).unwrap();
    // An independent observer of the same steps: the end effector's bad-region clearance from its own frames.
    struct BadRegionClearance(BadRegion, Vec<(f64, f64)>);
    impl PhysicsObserver<NQ> for BadRegionClearance {
        fn observe<D: PlantDynamics<NQ>>(&mut self, sample: &PhysicsSample<'_, D, NQ>) {
            let p = sample.frames().end_effector.translation.vector;
            self.1
                .push((sample.t, (p - self.0.centre).norm() - self.0.radius));
        }
    }
    let mut independent = BadRegionClearance(bad[0], Vec::new());
    let mut both = (&mut monitor, &mut independent);
    plant.observe(&mut both);
    run(&mut plant, &controller, 500, DT, &mut both, |_| ());
    assert_eq!(monitor.steps(), plant.physics_steps() + 1);
    assert_eq!(independent.1.len() as u64, monitor.steps());
    assert_eq!(monitor.pairs().len(), 5 * obstacles.len() + 4 + 1);
    for (k, (t, _)) in independent.1.iter().enumerate() {
        assert!(
            (t - k as f64 * DT / 4.0).abs() < 1e-12,
            "step {k} at t = {t}"
        );
    }
    println!("{monitor}");
    println!(
        "exact evaluations: {} in {} steps",
        monitor.exact_evaluations(),
        monitor.steps()
    );
    let (t_min, c_min) = independent
        .1
        .iter()
        .copied()
        .fold((0.0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    let pair = Pair {
        part: Part::EndEffector,
        target: Target::BadRegion(0),
    };
    let m = monitor.pair(pair).unwrap().minimum.unwrap();
    assert_eq!((m.time, m.clearance), (t_min, c_min));
    // Every pair's minimum occurred at a physics step.
    for record in monitor.pairs() {
        let k = record.minimum.unwrap().time / (DT / 4.0);
        assert!((k - k.round()).abs() < 1e-6, "{}", record.pair);
    }
    // The end effector is exempt from the surface: it must touch it.
    let ee_surface = Pair {
        part: Part::EndEffector,
        target: Target::Surface,
    };
    assert!(monitor.pair(ee_surface).is_none());
}

#[test]
#[ignore = "timing: run with --ignored --nocapture in the test-opt profile"]
fn plant_speed() {
    // ns per physics step of both models, in and out of contact, and the cost of the pieces.
    // A closed loop that costs next to nothing itself: PD about q_c with its gravity torque held constant.
    let (controller, surface, q0) = contact_scenario();
    let g_c = controller.arm.gravity(&controller.centre);
    let (kp, kd) = (v6(JointPd::KP), v6(JointPd::KD));
    let tau =
        |q: &V6, qd: &V6| g_c + kp.component_mul(&(controller.centre - q)) - kd.component_mul(qd);
    let periods = 100_000;
    for (label, surface) in [("free", None), ("contact", Some(surface))] {
        for substeps in [1, 2] {
            let config = PlantConfig {
                substeps,
                surface,
                ..PlantConfig::default()
            };
            let mut fast = Plant::new(generated(), q0, V6::zeros(), config).unwrap();
            let start = Instant::now();
            for _ in 0..periods {
                fast.step(&tau(fast.q(), fast.qd()), DT).unwrap();
            }
            let fast_ns = start.elapsed().as_nanos() as f64 / (periods * substeps) as f64;
            let mut hand = Plant::new(puma_arm(), q0, V6::zeros(), config).unwrap();
            let start = Instant::now();
            for _ in 0..periods / 10 {
                hand.step(&tau(hand.q(), hand.qd()), DT).unwrap();
            }
            let hand_ns = start.elapsed().as_nanos() as f64 / (periods / 10 * substeps) as f64;
            println!(
                "{label} (in contact at the end: {}), {substeps} substep(s): generated {fast_ns:.0} ns, \
                 hand-written {hand_ns:.0} ns per physics step; generated plant alone {:.0}× real time",
                fast.contact().in_contact(),
                1e9 * DT / (fast_ns * substeps as f64)
            );
        }
    }
    // Pieces.
    let mut states = States::new(9);
    let qs: Vec<V6> = (0..1000).map(|_| states.q()).collect();
    // The fastest of five rounds: the machine may be busy.
    let time = |label: &str, reps: usize, f: &mut dyn FnMut(usize) -> f64| {
        let mut best = f64::INFINITY;
        let mut sink = 0.0;
        for _ in 0..5 {
            let start = Instant::now();
            for k in 0..reps {
                sink += f(k);
            }
            best = best.min(start.elapsed().as_nanos() as f64 / reps as f64);
        }
        println!("{label}: {best:.0} ns ({sink:.3e})");
    };
    let g = generated();
    time("generated terms", 1_000_000, &mut |k| {
        g.terms(&qs[k % 1000], &qs[(k + 1) % 1000]).bias[0]
    });
    let arm = puma_arm();
    time("hand-written terms", 200_000, &mut |k| {
        PlantDynamics::terms(&arm, &qs[k % 1000], &qs[(k + 1) % 1000]).bias[0]
    });
    let terms: Vec<_> = qs.iter().map(|q| g.terms(q, q)).collect();
    let wrench = SVector::<f64, 6>::zeros();
    time("q̈ from the terms (L·D·Lᵀ)", 1_000_000, &mut |k| {
        terms[k % 1000]
            .acceleration(&qs[(k + 7) % 1000], &wrench)
            .unwrap()[0]
    });
    time("same with nalgebra's Cholesky", 1_000_000, &mut |k| {
        let t = &terms[k % 1000];
        let generalised = qs[(k + 7) % 1000] - t.bias - t.jacobian.tr_mul(&wrench);
        Cholesky::new(t.inertia).unwrap().solve(&generalised)[0]
    });
    let mut rng = Pcg64::seed_from_u64(1);
    let points: Vec<Vector3<f64>> = (0..1000)
        .map(|_| {
            let (s1, s2) = (rng.random_range(-PI..PI), rng.random_range(-1.5..1.5));
            surface.point(s1, s2) - rng.random_range(1e-4..0.02) * surface.normal(s1, s2)
        })
        .collect();
    time("penetration (Newton), 0.1–20 mm", 1_000_000, &mut |k| {
        penetration(&surface, &points[k % 1000]).unwrap().depth
    });
    time("Eberly foot point, same points", 200_000, &mut |k| {
        surface.foot_point(&points[k % 1000]).signed_distance
    });
    let outside: Vec<Vector3<f64>> = (0..1000)
        .map(|_| {
            let (s1, s2) = (rng.random_range(-PI..PI), rng.random_range(-1.5..1.5));
            surface.point(s1, s2) + rng.random_range(1e-3..0.05) * surface.normal(s1, s2)
        })
        .collect();
    time(
        "exact distance (Newton), 1–50 mm outside",
        1_000_000,
        &mut |k| exact_distance(&surface, &outside[k % 1000]).signed_distance,
    );
    let robot = puma_robot();
    let obstacles = obstacles();
    let bad = [BadRegion {
        centre: Vector3::new(0.3, 0.0, 0.2),
        radius: 0.03,
    }; 3];
    let mut monitor =
        CollisionMonitor::<NQ>::new(&robot.spheres, &obstacles, &surface, &bad).unwrap();
    let frames: Vec<_> = qs.iter().map(|q| g.frames(q)).collect();
    time("generated frames", 1_000_000, &mut |k| {
        g.frames(&qs[k % 1000]).end_effector.translation.x
    });
    time("monitor record (random q)", 200_000, &mut |k| {
        let f = &frames[k % 1000];
        f64::from(u8::from(monitor.record(
            k as f64,
            &f.links,
            &f.end_effector.translation.vector,
        )))
    });
    println!(
        "monitor: {} exact evaluations in {} steps",
        monitor.exact_evaluations(),
        monitor.steps()
    );
    // Along a smooth path (the PD target of the contact scenario, 0.5 ms apart), as in a simulation.
    let path: Vec<_> = (0..20_000)
        .map(|k| {
            let t = k as f64 * 5e-4;
            g.frames(&(controller.centre + controller.amplitude * (controller.omega * t).sin()))
        })
        .collect();
    let mut monitor =
        CollisionMonitor::<NQ>::new(&robot.spheres, &obstacles, &surface, &bad).unwrap();
    time("monitor record (smooth path)", 20_000, &mut |k| {
        let f = &path[k];
        f64::from(u8::from(monitor.record(
            k as f64,
            &f.links,
            &f.end_effector.translation.vector,
        )))
    });
    println!(
        "monitor: {} exact evaluations in {} steps",
        monitor.exact_evaluations(),
        monitor.steps()
    );
}

#[test]
fn joint_friction_dissipates_what_it_takes() {
    // τ = 0, no contact, viscous and Coulomb friction in every joint: the arm's energy ½q̇ᵀBq̇ + U (from the
    // frames and the hand-written B) never rises from one period to the next, and what it loses over the
    // run is the friction's work ∫q̇ᵀτ_f dt (trapezoid over the 0.25 ms physics steps, to 1 %).
    use surfnav::plant::JointLosses;
    let (robot, arm) = (puma_robot(), puma_arm());
    let config = PlantConfig {
        substeps: 4,
        ..PlantConfig::default()
    };
    let q0 = v6([0.2, 0.3, -2.0, 0.4, 0.9, 0.2]);
    let mut plant = Plant::new(generated(), q0, V6::zeros(), config).unwrap();
    let losses = JointLosses {
        viscous: V6::repeat(0.1),
        coulomb: V6::from([2.0, 3.0, 1.0, 0.2, 0.2, 0.2]),
        ..JointLosses::NONE
    };
    plant.set_joint_losses(losses).unwrap();
    struct Work<'a> {
        losses: &'a JointLosses<NQ>,
        power: f64,
        work: f64,
        last_t: f64,
    }
    impl PhysicsObserver<NQ> for Work<'_> {
        fn observe<D: PlantDynamics<NQ>>(&mut self, s: &PhysicsSample<'_, D, NQ>) {
            let power = s.qd.dot(&self.losses.friction(s.qd));
            self.work += 0.5 * (power + self.power) * (s.t - self.last_t);
            (self.power, self.last_t) = (power, s.t);
        }
    }
    let mut work = Work {
        losses: &losses,
        power: 0.0,
        work: 0.0,
        last_t: 0.0,
    };
    let energy = |p: &Plant<GeneratedArm, NQ>| {
        kinetic_energy(&arm, p.q(), p.qd()) + potential_energy(&robot, &arm, p.q())
    };
    let e0 = energy(&plant);
    let mut last = e0;
    for _ in 0..1000 {
        plant.step_observed(&V6::zeros(), DT, &mut work).unwrap();
        let e = energy(&plant);
        assert!(e <= last + 1e-9, "energy rose from {last} to {e} J");
        last = e;
    }
    let lost = e0 - last;
    println!(
        "friction over 1 s: lost {lost:.4} J, friction's work {:.4} J",
        work.work
    );
    assert!(
        lost > 1.0,
        "the friction takes a fair share of the swing: {lost} J"
    );
    assert!(
        (lost - work.work).abs() <= 0.01 * work.work,
        "{lost} J vs {} J",
        work.work
    );
}
