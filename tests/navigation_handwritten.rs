//! The hand-written navigation functions (`surfnav::navigation`) against independent computations: central
//! finite differences of their own values for every derivative, a plain nalgebra transcription of
//! docs/navigation.md for φ and the factors, the surface module's h, and the navigation-function properties
//! (0 ≤ φ < 1 in free space, φ → 1 on contact, φ = 0 and ∇φ = 0 at the target, det J factorised).
//!
//! The scene is the paper's (§VI) in the PUMA's base frame, as `codegen/build.py`'s `SCENARIO` (its golden
//! vectors' scene): base at (−0.049, 0.361, −1.004) with yaw −1.363 rad in the ellipsoid's frame, so a world
//! point x is Rz(yaw)ᵀ(x − b) in the base frame. States are drawn as there too: q uniform within the joint
//! limits (moved onto a level h ∈ 2δ·(0.05, 0.95) for modes B and tracking), kept only if every factor family
//! is positive and β_ws > 0 (and h > 2δ in mode Φ).
//!
//! Finite differences: central, step α = 10⁻⁶ (a step of length α along a direction v); truncation O(α²) ≈
//! 10⁻¹² and rounding O(ε/α) ≈ 10⁻¹⁰, so a tolerance of 10⁻⁶ relative to the larger of the quantity's largest
//! entry and `FD_FLOOR` leaves a wide margin (the largest errors seen are 2·10⁻⁷, printed by each test) while
//! any wrong term (a missing chain-rule factor, a sign) shows at 10⁻³ or more.

mod common;

use nalgebra::{Matrix3, Point3, Rotation3, SMatrix, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use surfnav::navigation::{
    Ball, EllipsoidShape, FactorScales, JointTerm, Mode, NQ, NavScene, Navigator, PerMode,
    dissipative_force,
};
use surfnav::robot::Robot;
use surfnav::robot::arm::SerialArm;
use surfnav::surface::{BeltZone, Ellipsoid};

type Vector6 = SVector<f64, NQ>;

const BASE: [f64; 3] = [-0.049, 0.361, -1.004];
const BASE_YAW: f64 = -1.363;
const DELTA: f64 = 0.02;
const EPS_PERP: f64 = 5e-3;
const ALPHA: f64 = 1e-6;
const FD_TOLERANCE: f64 = 1e-6;
/// Derivatives are compared relative to at least this (in their own units: 1/rad, 1/s, rad/s²). φ is close to
/// 1 in most of the free space and rounds at 10⁻¹⁶, so a central difference of φ cannot resolve a derivative
/// much smaller than 10⁻¹⁶/α = 10⁻¹⁰ (φ_t is as small as 10⁻⁷ in the belt); 10⁻³ keeps that noise at 10⁻⁷.
const FD_FLOOR: f64 = 1e-3;
const STATES: usize = 50;

fn rz(angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::z_axis(), angle).matrix()
}

fn ry(angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&Vector3::y_axis(), angle).matrix()
}

/// A world point in the base frame.
fn point(x: [f64; 3]) -> Vector3<f64> {
    rz(BASE_YAW).transpose() * (Vector3::from(x) - Vector3::from(BASE))
}

/// A world rotation in the base frame.
fn rotation(r: Matrix3<f64>) -> Matrix3<f64> {
    rz(BASE_YAW).transpose() * r
}

fn rpy(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    *Rotation3::from_euler_angles(roll, pitch, yaw).matrix()
}

/// The paper's scene in the base frame, with `codegen/build.py`'s choices for what the paper leaves out.
fn paper_scene(kappa: f64) -> NavScene {
    let surface_target =
        rotation(rz(std::f64::consts::PI - 1.03) * ry(0.50) * rz(-(std::f64::consts::PI - 1.03)));
    NavScene {
        surface: EllipsoidShape {
            center: point([0.0; 3]),
            axes: Vector3::new(0.5, 0.3, 0.2),
            rotation: rotation(Matrix3::identity()),
        },
        delta: DELTA,
        eps_perp: EPS_PERP,
        workspace_center: point([0.0; 3]),
        workspace_radius: 1.0,
        obstacles: vec![
            EllipsoidShape {
                center: point([-0.2, -0.5, 0.0]),
                axes: Vector3::new(0.06, 0.04, 0.05),
                rotation: rotation(rpy(0.3, 0.0, 0.5)),
            },
            EllipsoidShape {
                center: point([0.2, -0.4, -0.5]),
                axes: Vector3::new(0.08, 0.06, 0.05),
                rotation: rotation(rpy(0.0, 0.4, -0.2)),
            },
        ],
        bad_regions: [
            [-0.25, 0.15, 0.14],
            [0.25, 0.15, 0.14],
            [-0.25, -0.15, -0.14],
        ]
        .map(|c| Ball {
            center: point(c),
            radius: 0.05,
        })
        .to_vec(),
        scales: FactorScales {
            obstacle: 1.0,
            surface: 1.0,
            bad_region: 1.0,
            joint_limit: 0.5,
            wrist: 0.1,
            elbow: 0.01,
            shoulder: 0.01,
        },
        target_approach_position: point([0.0; 3]),
        target_approach_rotation: rotation(Matrix3::identity()),
        target_surface_position: point([0.2475, -0.1475, -0.1375]),
        target_surface_rotation: surface_target,
        tracking_rotation: surface_target,
        weight_orientation: 0.3,
        weight_normal: 1.0,
        kappa: PerMode::all(kappa),
        gain: PerMode::all(10.0),
        epsilon_tracking: 0.01,
        // Distinct weights per joint, so that a joint's index cannot be mixed up unnoticed.
        joint: JointTerm {
            target: [0.578, -0.472, 0.078, -0.150, 0.887, 0.910],
            approach: [0.05, 0.06, 0.07, 0.08, 0.09, 0.10],
            surface: [0.0, 0.0, 0.0, 0.02, 0.03, 0.04],
        },
    }
}

/// One state of a mode: configuration, rates, F_T and the tracking reference.
#[derive(Debug, Clone, Copy)]
struct State {
    q: Vector6,
    qd: Vector6,
    f_t: Vector6,
    p_d: Vector3<f64>,
    v_d: Vector3<f64>,
    a_d: Vector3<f64>,
}

struct Sampler {
    robot: Robot,
    rng: Pcg64,
}

impl Sampler {
    fn new(seed: u64) -> Self {
        Sampler {
            robot: common::puma_robot(),
            rng: Pcg64::seed_from_u64(seed),
        }
    }

    /// A scene with κ drawn in [2, 8], as the golden vectors.
    fn navigator(&mut self) -> (NavScene, Navigator) {
        let scene = paper_scene(self.rng.random_range(2.0..8.0));
        let navigator = Navigator::new(&self.robot, &scene).unwrap();
        (scene, navigator)
    }

    fn within_limits(&self, q: &Vector6) -> bool {
        self.robot
            .links
            .iter()
            .zip(q.iter())
            .all(|(l, &qi)| l.q_limits[0] < qi && qi < l.q_limits[1])
    }

    /// A state of `mode` in `navigator`'s free space, or None for this draw.
    fn state(&mut self, navigator: &Navigator, scene: &NavScene, mode: Mode) -> Option<State> {
        let q = Vector6::from_fn(|i, _| {
            let [lo, hi] = self.robot.links[i].q_limits;
            self.rng.random_range(lo..hi)
        });
        let qd = Vector6::from_fn(|_, _| self.rng.random_range(-2.0..2.0));
        let damping = self.rng.random_range(0.0..1.0);
        let level = 2.0 * DELTA * self.rng.random_range(0.05..0.95);
        let offset = Vector3::from_fn(|_, _| self.rng.random_range(-0.03..0.03));
        let v_d = Vector3::from_fn(|_, _| self.rng.random_range(-0.1..0.1));
        let a_d = Vector3::from_fn(|_, _| self.rng.random_range(-0.5..0.5));
        let q = match mode {
            Mode::Approach => q,
            Mode::Surface | Mode::Tracking => on_level(navigator, q, level)?,
        };
        if !self.within_limits(&q) {
            return None;
        }
        let factors = navigator.factors(&q);
        let families = [
            factors.obstacles,
            factors.surface,
            factors.bad_regions,
            factors.singularities,
            factors.joint_limits,
        ];
        let workspace = match mode {
            Mode::Approach => factors.beta_0 > 0.0 && factors.h > 2.0 * DELTA,
            Mode::Surface | Mode::Tracking => factors.beta_perp > 0.0,
        };
        if !(workspace && families.iter().all(|&b| b > 0.0)) {
            return None;
        }
        let p = navigator.belt_distance(&q).p;
        Some(State {
            q,
            qd,
            f_t: dissipative_force(&qd, 0.0, DELTA, EPS_PERP) * damping,
            p_d: on_g_prime(scene, &(p + offset)),
            v_d,
            a_d,
        })
    }

    /// `count` states of `mode`, each in a scene of its own κ.
    fn states(&mut self, mode: Mode, count: usize) -> Vec<(NavScene, Navigator, State)> {
        let mut states = Vec::new();
        for _ in 0..100 * count {
            let (scene, navigator) = self.navigator();
            if let Some(state) = self.state(&navigator, &scene, mode) {
                states.push((scene, navigator, state));
                if states.len() == count {
                    return states;
                }
            }
        }
        panic!("only {} of {count} states of {mode:?} found", states.len());
    }
}

/// q moved by Newton steps along ∇_q h (central differences) until h = level, or None.
fn on_level(navigator: &Navigator, mut q: Vector6, level: f64) -> Option<Vector6> {
    for _ in 0..20 {
        let error = navigator.belt_distance(&q).h - level;
        if error.abs() < 1e-12 {
            return Some(q);
        }
        let grad = Vector6::from_fn(|i, _| {
            let step = Vector6::from_fn(|k, _| if k == i { 1e-7 } else { 0.0 });
            (navigator.belt_distance(&(q + step)).h - navigator.belt_distance(&(q - step)).h) / 2e-7
        });
        let norm2 = grad.norm_squared();
        if norm2.is_nan() || norm2 <= 0.0 {
            return None;
        }
        q -= grad * (error / norm2);
    }
    None
}

/// x moved radially onto the surface g, then ε⊥ along its inward normal: a point of g′.
fn on_g_prime(scene: &NavScene, x: &Vector3<f64>) -> Vector3<f64> {
    let s = &scene.surface;
    let local = s.rotation.transpose() * (x - s.center);
    let on_g = local / local.component_div(&s.axes).norm();
    let normal = on_g
        .component_div(&s.axes.component_mul(&s.axes))
        .normalize();
    s.center + s.rotation * (on_g - normal * scene.eps_perp)
}

/// The largest entry of |a − b| over the largest entry of |b|.
fn relative_error<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    reference: &SMatrix<f64, R, C>,
) -> f64 {
    (a - reference).amax() / reference.amax()
}

/// The largest entry of |a − fd| over the larger of fd's largest entry and [`FD_FLOOR`].
fn fd_error<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    fd: &SMatrix<f64, R, C>,
) -> f64 {
    (a - fd).amax() / fd.amax().max(FD_FLOOR)
}

fn unit(i: usize) -> Vector6 {
    Vector6::from_fn(|k, _| f64::from(k == i))
}

/// Central difference of t ↦ f(t) at 0 with step α/`scale`: for f(t) = F(x + t·v) and scale = ‖v‖, a step of
/// length α along v.
fn directional<const R: usize>(f: impl Fn(f64) -> SVector<f64, R>, scale: f64) -> SVector<f64, R> {
    let step = ALPHA / scale;
    (f(step) - f(-step)) / (2.0 * step)
}

/// Running maximum of each checked quantity, printed for the record.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn record(&mut self, name: &'static str, error: f64) {
        assert!(error < FD_TOLERANCE, "{name}: relative error {error:.3e}");
        match self.0.iter_mut().find(|(n, _)| *n == name) {
            Some((_, worst)) => *worst = worst.max(error),
            None => self.0.push((name, error)),
        }
    }

    fn print(&self, mode: Mode) {
        for (name, error) in &self.0 {
            eprintln!("{mode:?}: largest relative error of {name}: {error:.2e}");
        }
    }
}

fn check_field_mode(mode: Mode, seed: u64) {
    let mut sampler = Sampler::new(seed);
    let mut worst = Worst::default();
    for (_, navigator, s) in sampler.states(mode, STATES) {
        let field = |q: &Vector6| match mode {
            Mode::Approach => navigator.approach(q, &s.qd, &s.f_t),
            _ => navigator.surface(q, &s.qd, &s.f_t),
        };
        let out = field(&s.q);
        assert!((0.0..1.0).contains(&out.phi), "φ = {}", out.phi);
        let phi = |q: &Vector6| navigator.phi(mode, q, &s.p_d);
        assert!((out.phi - phi(&s.q)).abs() <= 1e-15);
        let fd_grad = Vector6::from_fn(|i, _| {
            (phi(&(s.q + unit(i) * ALPHA)) - phi(&(s.q - unit(i) * ALPHA))) / (2.0 * ALPHA)
        });
        worst.record("∇φ vs central differences", fd_error(&out.grad, &fd_grad));
        let gain = 10.0;
        assert!(relative_error(&out.f, &(-(out.grad - s.f_t) * gain)) < 1e-15);
        let speed = s.qd.norm();
        let fd_df = directional(|t| field(&(s.q + s.qd * t)).f, speed);
        worst.record(
            "(∂f/∂q)q̇ vs central differences",
            fd_error(&out.df_dq_qd, &fd_df),
        );
        let hessian = navigator.hessian(mode, &s.q, &s.p_d);
        assert_eq!(hessian, hessian.transpose());
        let fd_hessian = SMatrix::<f64, NQ, NQ>::from_fn(|r, c| {
            (field(&(s.q + unit(c) * ALPHA)).grad[r] - field(&(s.q - unit(c) * ALPHA)).grad[r])
                / (2.0 * ALPHA)
        });
        worst.record(
            "∇²φ vs central differences",
            fd_error(&hessian, &fd_hessian),
        );
        // (∂f/∂q)q̇ = −K·∇²φ·q̇ (law (8)): the two passes agree.
        worst.record(
            "(∂f/∂q)q̇ vs −K·∇²φ·q̇",
            relative_error(&out.df_dq_qd, &(-hessian * s.qd * gain)),
        );
    }
    worst.print(mode);
}

#[test]
fn approach_derivatives_match_central_differences() {
    check_field_mode(Mode::Approach, 0xa11);
}

#[test]
fn surface_derivatives_match_central_differences() {
    check_field_mode(Mode::Surface, 0xb22);
}

#[test]
fn tracking_derivatives_match_central_differences() {
    let mut sampler = Sampler::new(0xc33);
    let mut worst = Worst::default();
    for (_, navigator, s) in sampler.states(Mode::Tracking, STATES) {
        let track = |q: &Vector6, p_d: &Vector3<f64>, v_d: &Vector3<f64>| {
            navigator.tracking(q, &s.qd, &s.f_t, p_d, v_d, &s.a_d)
        };
        let out = track(&s.q, &s.p_d, &s.v_d);
        assert!((0.0..1.0).contains(&out.phi), "φ = {}", out.phi);
        let phi = |q: &Vector6, p_d: &Vector3<f64>| navigator.phi(Mode::Tracking, q, p_d);
        assert!((out.phi - phi(&s.q, &s.p_d)).abs() <= 1e-15);
        let fd_grad = Vector6::from_fn(|i, _| {
            (phi(&(s.q + unit(i) * ALPHA), &s.p_d) - phi(&(s.q - unit(i) * ALPHA), &s.p_d))
                / (2.0 * ALPHA)
        });
        worst.record("∇φ vs central differences", fd_error(&out.grad, &fd_grad));
        let speed = s.v_d.norm();
        let fd_phi_t = directional(
            |t| SVector::<f64, 1>::new(phi(&s.q, &(s.p_d + s.v_d * t))),
            speed,
        );
        worst.record(
            "φ_t vs central differences",
            fd_error(&SVector::<f64, 1>::new(out.phi_t), &fd_phi_t),
        );
        let fd_df_dq = directional(|t| track(&(s.q + s.qd * t), &s.p_d, &s.v_d).f, s.qd.norm());
        worst.record(
            "(∂f/∂q)q̇ vs central differences",
            fd_error(&out.df_dq_qd, &fd_df_dq),
        );
        // ∂f_tr/∂t moves p_d along ṗ_d and ṗ_d along p̈_d, with q held.
        let fd_df_dt = directional(
            |t| track(&s.q, &(s.p_d + s.v_d * t), &(s.v_d + s.a_d * t)).f,
            speed.max(s.a_d.norm()),
        );
        worst.record(
            "∂f_tr/∂t vs central differences",
            fd_error(&out.df_dt, &fd_df_dt),
        );
        let hessian = navigator.hessian(Mode::Tracking, &s.q, &s.p_d);
        assert_eq!(hessian, hessian.transpose());
        let fd_hessian = SMatrix::<f64, NQ, NQ>::from_fn(|r, c| {
            (track(&(s.q + unit(c) * ALPHA), &s.p_d, &s.v_d).grad[r]
                - track(&(s.q - unit(c) * ALPHA), &s.p_d, &s.v_d).grad[r])
                / (2.0 * ALPHA)
        });
        worst.record(
            "∇²φ vs central differences",
            fd_error(&hessian, &fd_hessian),
        );
        // The field of §V-B from the outputs' own φ_t and ∇φ.
        let g = out.grad - s.f_t;
        let (g2, e2) = (g.norm_squared(), 0.01_f64 * 0.01);
        let sigma = |x: f64| x / (1.0 + x.abs());
        let d = g2.max(e2) - e2 * sigma(out.phi_t) * sigma(g2);
        assert!(relative_error(&out.f, &(-g * 10.0 - g * (out.phi_t / d))) < 1e-14);
    }
    worst.print(Mode::Tracking);
}

/// docs/navigation.md transcribed with nalgebra, from the hand-written kinematics and the surface module's h:
/// (φ, [obstacles, surface, bad regions, singularities, joint limits], β_ws).
fn doc_phi(
    robot: &Robot,
    scene: &NavScene,
    mode: Mode,
    q: &Vector6,
    p_d: &Vector3<f64>,
) -> (f64, [f64; 5], f64) {
    let arm = SerialArm::<NQ>::new(robot).unwrap();
    let frames = arm.frames(q);
    let ee = arm.end_effector(q);
    let p = ee.translation.vector;
    let s = &scene.scales;
    let b = |u: f64, scale: f64| (u / scale).tanh();
    let clearance = |e: &EllipsoidShape, c: &Vector3<f64>, r: f64| {
        let x = e.rotation.transpose() * (c - e.center);
        x.component_div(&e.axes).norm_squared() - (1.0 + r / e.axes.min()).powi(2)
    };
    let spheres: Vec<(Vector3<f64>, f64)> = robot
        .spheres
        .iter()
        .map(|sp| {
            (
                (frames[sp.link - 1] * Point3::from(sp.center)).coords,
                sp.radius,
            )
        })
        .collect();
    let mut families = [1.0; 5];
    for e in &scene.obstacles {
        for (c, r) in spheres.iter().chain([(p, 0.0)].iter()) {
            families[0] *= b(clearance(e, c, *r), s.obstacle);
        }
    }
    for (c, r) in &spheres {
        families[1] *= b(clearance(&scene.surface, c, *r), s.surface);
    }
    for region in &scene.bad_regions {
        families[2] *= b(
            ((p - region.center).norm_squared() - region.radius.powi(2)) / region.radius.powi(2),
            s.bad_region,
        );
    }
    let z = |i: usize| -> Vector3<f64> {
        if i == 0 {
            Vector3::z()
        } else {
            frames[i - 1].rotation.matrix().column(2).into_owned()
        }
    };
    let o = |i: usize| -> Vector3<f64> {
        if i == 0 {
            Vector3::zeros()
        } else {
            frames[i - 1].translation.vector
        }
    };
    let s_w2 = z(3).cross(&z(5)).norm_squared();
    let s_e = (o(2) - o(1)).cross(&(o(4) - o(2))).dot(&z(1)) / (o(2) - o(1)).norm();
    let s_s = z(0).cross(&z(1)).dot(&(o(4) - o(0)));
    families[3] = b(s_w2, s.wrist) * b(s_e * s_e, s.elbow) * b(s_s * s_s, s.shoulder);
    for (link, qi) in robot.links.iter().zip(q.iter()) {
        let [lo, hi] = link.q_limits;
        families[4] *= b((qi - lo) * (hi - qi), s.joint_limit);
    }
    let surface = Ellipsoid::new(
        scene.surface.center,
        scene.surface.axes,
        Vector3::new(0.0, 0.0, -BASE_YAW),
        1e3,
    )
    .unwrap();
    let zone = BeltZone::new(&surface, scene.delta, scene.eps_perp, 0.5).unwrap();
    let h = zone.h(&surface, &p);
    let r = ee.rotation.matrix();
    let e_r = |rd: &Matrix3<f64>| 3.0 - (rd.transpose() * r).trace();
    let beta_perp = 1.0 - ((h - scene.delta) / scene.delta).powi(2);
    let joint = |w: &[f64; 6]| {
        (0..6)
            .map(|i| w[i] * (q[i] - scene.joint.target[i]).powi(2))
            .sum::<f64>()
    };
    let (beta_ws, gamma) = match mode {
        Mode::Approach => (
            (scene.workspace_radius.powi(2) - (p - scene.workspace_center).norm_squared())
                / scene.workspace_radius.powi(2),
            (p - scene.target_approach_position).norm_squared()
                + scene.weight_orientation * e_r(&scene.target_approach_rotation)
                + joint(&scene.joint.approach),
        ),
        Mode::Surface => (
            beta_perp,
            (p - scene.target_surface_position).norm_squared()
                + scene.weight_normal * (h - scene.delta).powi(2)
                + scene.weight_orientation * e_r(&scene.target_surface_rotation)
                + joint(&scene.joint.surface),
        ),
        Mode::Tracking => (
            beta_perp,
            (p - p_d).norm_squared()
                + scene.weight_normal * (h - scene.delta).powi(2)
                + scene.weight_orientation * e_r(&scene.tracking_rotation),
        ),
    };
    let beta = beta_ws * families.iter().product::<f64>();
    let kappa = scene.kappa.get(mode);
    (
        gamma / (gamma.powf(kappa) + beta).powf(1.0 / kappa),
        families,
        beta_ws,
    )
}

#[test]
fn phi_and_factors_equal_the_documented_formulas() {
    let mut sampler = Sampler::new(0xd44);
    let mut worst = [0.0_f64; 3];
    for mode in [Mode::Approach, Mode::Surface, Mode::Tracking] {
        for (scene, navigator, s) in sampler.states(mode, 20) {
            let (phi, families, beta_ws) = doc_phi(&sampler.robot, &scene, mode, &s.q, &s.p_d);
            let phi_error = (navigator.phi(mode, &s.q, &s.p_d) - phi).abs() / phi;
            let f = navigator.factors(&s.q);
            let mine = [
                f.obstacles,
                f.surface,
                f.bad_regions,
                f.singularities,
                f.joint_limits,
            ];
            let factor_error = mine
                .iter()
                .zip(&families)
                .map(|(a, b)| (a - b).abs() / b)
                .fold(0.0, f64::max);
            let ws = if mode == Mode::Approach {
                f.beta_0
            } else {
                f.beta_perp
            };
            let ws_error = (ws - beta_ws).abs() / beta_ws;
            for (w, e) in worst.iter_mut().zip([phi_error, factor_error, ws_error]) {
                *w = w.max(e);
            }
        }
    }
    eprintln!(
        "largest relative differences from the transcription: φ {:.1e}, factors {:.1e}, β_ws {:.1e}",
        worst[0], worst[1], worst[2]
    );
    // β_ws of a belt state near the edge of the belt loses digits in 1 − ((h − δ)/δ)², and h itself is the
    // Newton distance on both sides, computed through different local transforms.
    assert!(worst.iter().all(|&e| e < 1e-10), "{worst:?}");
}

#[test]
fn belt_distance_is_the_surface_modules_and_eberlys() {
    let mut sampler = Sampler::new(0xe55);
    for (scene, navigator, s) in sampler.states(Mode::Surface, 20) {
        let surface = Ellipsoid::new(
            scene.surface.center,
            scene.surface.axes,
            Vector3::new(0.0, 0.0, -BASE_YAW),
            1e3,
        )
        .unwrap();
        let zone = BeltZone::new(&surface, DELTA, EPS_PERP, 0.5).unwrap();
        let belt = navigator.belt_distance(&s.q);
        let p = surfnav::robot::arm::SerialArm::<NQ>::new(&sampler.robot)
            .unwrap()
            .end_effector(&s.q)
            .translation
            .vector;
        assert!((belt.p - p).amax() < 1e-15);
        assert!((belt.h - zone.h(&surface, &p)).abs() < 1e-15);
        assert!((belt.h - zone.h_exact(&surface, &p)).abs() < 1e-12);
        assert_eq!(navigator.surface(&s.q, &s.qd, &s.f_t).h, belt.h);
        assert_eq!(navigator.factors(&s.q).h, belt.h);
    }
}

#[test]
fn phi_rises_to_one_on_contact() {
    let mut sampler = Sampler::new(0xf66);
    let arm = SerialArm::<NQ>::new(&sampler.robot).unwrap();
    let mut walks = 0;
    for (mut scene, _, s) in sampler.states(Mode::Approach, 100) {
        // An obstacle 0.15 m from the end effector, and the straight joint-space path whose first-order
        // motion takes the end effector to its centre: q(t) = q + t·J_p⁺(c − p).
        let p = arm.end_effector(&s.q).translation.vector;
        let mut rng = Pcg64::seed_from_u64(walks + 7);
        let towards = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
        let center = p + towards * 0.15;
        scene.obstacles.push(EllipsoidShape {
            center,
            axes: Vector3::new(0.05, 0.04, 0.06),
            rotation: rpy(
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.5..1.5),
                0.7,
            ),
        });
        let navigator = Navigator::new(&sampler.robot, &scene).unwrap();
        let j = arm.jacobian(&s.q).fixed_rows::<3>(0).into_owned();
        let Some(inverse) = (j * j.transpose()).try_inverse() else {
            continue;
        };
        let direction = j.transpose() * inverse * (center - p);
        let at = |t: f64| s.q + direction * t;
        let others_clear = |t: f64| {
            let f = navigator.factors(&at(t));
            [f.surface, f.bad_regions, f.singularities, f.joint_limits]
                .iter()
                .all(|&b| b > 0.0)
                && f.beta_0 > 0.0
        };
        // The first contact on a grid, bisected, if no other factor family reaches 0 before it.
        if navigator.factors(&s.q).obstacles <= 0.0 {
            continue;
        }
        let Some(k) = (1..=100_u32).find(|&k| {
            navigator.factors(&at(0.01 * f64::from(k))).obstacles <= 0.0
                || !others_clear(0.01 * f64::from(k))
        }) else {
            continue;
        };
        let (mut lo, mut hi) = (0.01 * f64::from(k - 1), 0.01 * f64::from(k));
        if !others_clear(hi) {
            continue;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if navigator.factors(&at(mid)).obstacles > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        assert!(navigator.factors(&at(lo)).obstacles.abs() < 1e-12);
        // Close to contact β shrinks in proportion to the gap while γ stays put, so φ climbs to 1.
        let mut previous = 0.0;
        for gap in [1e-4, 1e-6, 1e-8, 0.0] {
            let phi = navigator.phi(Mode::Approach, &at(lo * (1.0 - gap)), &Vector3::zeros());
            // At the bisected contact β is ~10⁻¹⁷ and φ rounds to 1 (within an ulp or two when γ is
            // large: γ/(γ^κ)^(1/κ) is not exactly 1 in floating point).
            assert!(
                phi > previous && phi <= 1.0 + 4.0 * f64::EPSILON,
                "φ = {phi} at gap {gap}, before {previous}"
            );
            previous = phi;
        }
        assert!(previous > 0.999_999, "φ = {previous} at contact");
        walks += 1;
        if walks == 10 {
            break;
        }
    }
    assert_eq!(walks, 10, "too few straight paths reach the obstacle first");

    // A joint at its stop and the wrist at its singularity: the factor is exactly 0 and φ = 1.
    let (_, navigator, s) = sampler.states(Mode::Approach, 1).pop().unwrap();
    let limits = sampler.robot.links[1].q_limits;
    let mut q = s.q;
    q[1] = limits[0];
    assert_eq!(navigator.factors(&q).joint_limits, 0.0);
    assert!((navigator.phi(Mode::Approach, &q, &Vector3::zeros()) - 1.0).abs() < 1e-15);
    let mut q = s.q;
    q[4] = 0.0;
    assert!(navigator.factors(&q).singularities.abs() < 1e-20);
    assert!((navigator.phi(Mode::Approach, &q, &Vector3::zeros()) - 1.0).abs() < 1e-15);
}

#[test]
fn phi_and_its_gradient_vanish_at_the_target() {
    let mut sampler = Sampler::new(0x177);
    let robot = sampler.robot.clone();
    let arm = SerialArm::<NQ>::new(&robot).unwrap();
    let mut checked = 0;
    for mode in [Mode::Approach, Mode::Surface, Mode::Tracking] {
        for (mut scene, _, s) in sampler.states(mode, 10) {
            let ee = arm.end_effector(&s.q);
            let (p, r) = (ee.translation.vector, *ee.rotation.matrix());
            // The joint term's target is the state's own branch.
            scene.joint.target = s.q.into();
            match mode {
                Mode::Approach => {
                    scene.target_approach_position = p;
                    scene.target_approach_rotation = r;
                }
                Mode::Surface | Mode::Tracking => {
                    scene.target_surface_position = p;
                    scene.target_surface_rotation = r;
                    scene.tracking_rotation = r;
                    // Move the surface along its normal until p is on g′ (h = δ): each step removes the
                    // error h − δ to first order.
                    for _ in 0..10 {
                        let h = Navigator::new(&robot, &scene)
                            .unwrap()
                            .belt_distance(&s.q)
                            .h;
                        let e = &scene.surface;
                        let local = e.rotation.transpose() * (p - e.center);
                        let normal = e.rotation
                            * local
                                .component_div(&e.axes.component_mul(&e.axes))
                                .normalize();
                        scene.surface.center += normal * (h - DELTA);
                    }
                }
            }
            let at_target = Navigator::new(&robot, &scene).unwrap();
            let factors = at_target.factors(&s.q);
            if mode != Mode::Approach {
                assert!(
                    (factors.h - DELTA).abs() < 1e-16,
                    "h − δ = {:e}",
                    factors.h - DELTA
                );
                assert_eq!(factors.beta_perp, 1.0);
            }
            if ![
                factors.obstacles,
                factors.surface,
                factors.bad_regions,
                factors.singularities,
            ]
            .iter()
            .all(|&b| b > 0.0)
            {
                // The moved surface touches the arm: not a free target.
                continue;
            }
            let zero = Vector6::zeros();
            let (phi, grad, extra) = match mode {
                Mode::Approach => {
                    let out = at_target.approach(&s.q, &s.qd, &zero);
                    (out.phi, out.grad, out.f.amax())
                }
                Mode::Surface => {
                    let out = at_target.surface(&s.q, &s.qd, &zero);
                    (out.phi, out.grad, out.f.amax())
                }
                Mode::Tracking => {
                    let out = at_target.tracking(&s.q, &s.qd, &zero, &p, &s.v_d, &s.a_d);
                    (out.phi, out.grad, out.phi_t.abs().max(out.f.amax()))
                }
            };
            assert!(
                phi.abs() < 1e-12 && grad.amax() < 1e-12 && extra < 1e-11,
                "{mode:?}: φ = {phi:e}, |∇φ| = {:e}, {extra:e}",
                grad.amax()
            );
            // A minimum: the Hessian is positive semi-definite there.
            let hessian = at_target.hessian(mode, &s.q, &p);
            let eigenvalues = hessian.symmetric_eigenvalues();
            assert!(
                eigenvalues.min() > -1e-9 * eigenvalues.amax(),
                "{eigenvalues}"
            );
            // And the target was not trivial: φ is positive a little away from it.
            assert!(at_target.phi(mode, &(s.q + s.qd * 1e-3), &p) > 0.0);
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} free targets");
}

#[test]
fn det_j_is_the_product_of_the_singularity_measures() {
    // det J = κ_J · s_s · s_e · s̃_w with s̃_w = (z₃ × z₅)·z₄ = ±s_w: the wrist-centre block structure of J
    // (whose determinant does not depend on the reference point, so a tool does not change it).
    let base = common::puma_robot();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/puma560.toml"
    ))
    .unwrap()
    .replacen(
        "translation = [0.0, 0.0, 0.0]\nrpy = [0.0, 0.0, 0.0]",
        "translation = [0.01, -0.02, 0.1]\nrpy = [0.3, -0.5, 1.1]",
        1,
    );
    let with_tool = Robot::from_toml_str(&text).unwrap();
    assert_ne!(with_tool.tool, base.tool);
    let mut rng = Pcg64::seed_from_u64(0x288);
    let mut kappas = Vec::new();
    for robot in [base, with_tool] {
        let arm = SerialArm::<NQ>::new(&robot).unwrap();
        let navigator = Navigator::new(&robot, &paper_scene(4.0)).unwrap();
        for _ in 0..100 {
            let q = Vector6::from_fn(|i, _| {
                let [lo, hi] = robot.links[i].q_limits;
                rng.random_range(lo..hi)
            });
            let frames = arm.frames(&q);
            let z = |i: usize| frames[i - 1].rotation.matrix().column(2).into_owned();
            let signed_wrist = z(3).cross(&z(5)).dot(&z(4));
            let m = navigator.singularity_measures(&q);
            assert!((signed_wrist * signed_wrist - m.wrist_squared).abs() < 1e-15);
            let det = arm.jacobian(&q).determinant();
            kappas.push(det / (m.shoulder * m.elbow * signed_wrist));
        }
    }
    let a2 = 0.4318;
    let worst = kappas.iter().map(|k| (k - a2).abs()).fold(0.0, f64::max);
    eprintln!(
        "det J / (s_s·s_e·s̃_w) = {a2} within {worst:.1e} over {} configurations",
        kappas.len()
    );
    assert!(worst < 1e-10 * a2);
}

#[test]
fn scenes_out_of_range_are_refused() {
    let robot = common::puma_robot();
    let mut scene = paper_scene(4.0);
    scene.obstacles[1].axes.y = 0.0;
    let message = Navigator::new(&robot, &scene).unwrap_err().to_string();
    assert_eq!(
        message,
        "scene obstacles[1].axes: must be finite and > 0, got 0"
    );
    let mut scene = paper_scene(4.0);
    scene.eps_perp = DELTA;
    assert!(
        Navigator::new(&robot, &scene)
            .unwrap_err()
            .to_string()
            .starts_with("scene eps_perp")
    );
    let mut scene = paper_scene(4.0);
    scene.kappa.surface = f64::NAN;
    assert!(
        Navigator::new(&robot, &scene)
            .unwrap_err()
            .to_string()
            .starts_with("scene kappa.Surface")
    );
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/puma560.toml"
    ))
    .unwrap()
    .replacen(
        "a = 0.0\nd = 0.0\nalpha = -1.5707963267948966",
        "a = 0.01\nd = 0.0\nalpha = -1.5707963267948966",
        1,
    );
    let robot = Robot::from_toml_str(&text).unwrap();
    let message = Navigator::new(&robot, &paper_scene(4.0))
        .unwrap_err()
        .to_string();
    assert!(message.contains("spherical wrist"), "{message}");
}

#[test]
fn proximity_arguments_multiply_into_the_factor_products() {
    // The paper's scene, two obstacles and three bad regions: each family's factors, tanh(u/s) of the
    // arguments one by one, multiply into the product the navigation functions use.
    let scenario = surfnav::scenario::Scenario::paper().unwrap();
    let navigator = surfnav::navigation::Navigator::new(&scenario.robot, &scenario.scene).unwrap();
    let s = &scenario.scene.scales;
    for q in [
        scenario.q0.q,
        scenario.q_surface_target.q,
        SVector::<f64, 6>::from([0.3, 1.0, -2.0, 0.5, 0.8, 0.1]),
    ] {
        let arguments = navigator.proximity_arguments(&q);
        let count = |pick: fn(&surfnav::navigation::Target) -> bool| {
            arguments.iter().filter(|a| pick(&a.pair.target)).count()
        };
        let spheres = scenario.robot.spheres.len();
        assert_eq!(
            count(|a| matches!(a, surfnav::navigation::Target::Obstacle(_))),
            2 * (spheres + 1)
        );
        assert_eq!(
            count(|a| matches!(a, surfnav::navigation::Target::Surface)),
            spheres
        );
        assert_eq!(
            count(|a| matches!(a, surfnav::navigation::Target::BadRegion(_))),
            3
        );
        let product = |pick: fn(&surfnav::navigation::Target) -> bool, scale: f64| {
            arguments
                .iter()
                .filter(|a| pick(&a.pair.target))
                .map(|a| (a.u / scale).tanh())
                .product::<f64>()
        };
        let factors = navigator.factors(&q);
        for (got, want) in [
            (
                product(
                    |a| matches!(a, surfnav::navigation::Target::Obstacle(_)),
                    s.obstacle,
                ),
                factors.obstacles,
            ),
            (
                product(
                    |a| matches!(a, surfnav::navigation::Target::Surface),
                    s.surface,
                ),
                factors.surface,
            ),
            (
                product(
                    |a| matches!(a, surfnav::navigation::Target::BadRegion(_)),
                    s.bad_region,
                ),
                factors.bad_regions,
            ),
        ] {
            assert!(
                (got - want).abs() <= 1e-14 * want.abs().max(1e-300),
                "{got} vs {want}"
            );
        }
    }
}
