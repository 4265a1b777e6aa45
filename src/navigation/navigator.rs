//! [`Navigator`]: the three navigation functions, their gradients, fields and the derivatives the control
//! laws need, for one robot and one [`NavScene`], every formula as docs/navigation.md writes it.
//!
//! Each function is written once, generic over the [`Scalar`], and evaluated in the dual number that carries
//! exactly the derivatives its outputs need (one pass each, no allocation):
//!
//! | outputs | scalar | ε₁ lanes | ε₂ lanes |
//! |---|---|---|---|
//! | φ, ∇φ, f, (∂f/∂q)q̇ of modes Φ and B | `HyperDualVec<f64, 6, 1>` | q₁ … q₆ | along q̇ |
//! | tracking: φ, ∇φ, φ_t, f_tr, (∂f_tr/∂q)q̇, ∂f_tr/∂t | `HyperDualVec<f64, 7, 2>` | q₁ … q₆, τ | along q̇, along τ |
//! | ∇²φ | `Dual2Vec<f64, 6>` | q₁ … q₆ | (second derivatives) |
//! | φ, factors, h | `f64` | — | — |
//!
//! φ is never differentiated as written: γ and β are split into their values and first derivatives, each a
//! first-order dual over the ε₂ lanes (`split`), and assembled into ∇φ in the factored form
//! (γ^κ + β)^(−1/κ−1)·(β∇γ − (γ/κ)∇β) ([`navigation`]) in that arithmetic, whose lanes so differentiate the
//! factored form itself, as the generated code does. The tracking reference enters as the curve
//! p_d(τ) = p_d + ṗ_d·τ + ½p̈_d·τ², seeded in both ε₁ and ε₂ (τ = τ₁ + τ₂, so ½τ² = τ₁τ₂): the ε₁ τ lane of φ
//! is φ_t = ∇_{p_d}φ·ṗ_d, and its ε₂ τ lane ∂φ_t/∂t = ṗ_dᵀ∇²_{p_d}φ ṗ_d + ∇_{p_d}φ·p̈_d, while the ε₂ τ lanes
//! of ∇φ are ∇²_{q p_d}φ·ṗ_d. The tracking field is then formed in the ε₂ arithmetic, which applies the chain
//! rule through f_tr.
//!
//! (num-dual's hyper-dual and second-order types are 25–40 % faster here than the equivalent nested
//! `DualVec<DualVec<…>>`.)

use nalgebra::{Const, SMatrix, SVector, U1, Vector3};
use num_dual::{Derivative, Dual2Vec, DualVec, HyperDualVec};

use super::chain::Poses;
use super::scalar::{
    Scalar, Vec3, abs, cross, dot, floor_at, mat_vec_const, norm2, powf, sub, sub_const, tanh,
};
use super::scene::{
    EllipsoidShape, FactorScales, JointTerm, Mode, NavScene, NavigationError, PerMode,
};
use crate::arm::SerialArm;
use crate::monitor::{Pair, Part, Target};
use crate::robot::Robot;
use crate::surface::{CENTRE_REGULARISER, newton_foot};

/// Number of joints: the singularity factors are the PUMA's (an anthropomorphic arm with a spherical wrist).
pub const NQ: usize = 6;

/// Twist angles closer than this to 0 (mod 2π) count as 0 in the structural check of [`Navigator::new`].
const ANGLE_TOLERANCE: f64 = 1e-12;

/// φ, ∇φ, f, (∂f/∂q)q̇ and h of mode Φ or B (the generated `nav_approach`, `nav_surface`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavOutput {
    /// φ ∈ [0, 1) in free space, 0 at the target.
    pub phi: f64,
    /// ∇φ = ∂φ/∂q (1/rad).
    pub grad: SVector<f64, NQ>,
    /// f = −K(∇φ − F_T), eq. (6) (rad/s).
    pub f: SVector<f64, NQ>,
    /// (∂f/∂q)q̇ = −K·∇²φ·q̇, of law (8) (rad/s²).
    pub df_dq_qd: SVector<f64, NQ>,
    /// The belt distance h at the end effector (m).
    pub h: f64,
}

/// The tracking mode's outputs (the generated `nav_tracking`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingOutput {
    /// φ_tr of eq. (9) at p_d.
    pub phi: f64,
    /// ∇φ_tr = ∂φ_tr/∂q (1/rad).
    pub grad: SVector<f64, NQ>,
    /// φ_t = ∂φ_tr/∂t = ∇_{p_d}φ_tr·ṗ_d (1/s).
    pub phi_t: f64,
    /// f_tr = −K_tr·g − φ_t·g/D of §V-B (rad/s).
    pub f: SVector<f64, NQ>,
    /// (∂f_tr/∂q)q̇, of law (10) (rad/s²).
    pub df_dq_qd: SVector<f64, NQ>,
    /// ∂f_tr/∂t: the derivative along (ṗ_d, p̈_d) in (p_d, ṗ_d), of law (10) (rad/s²).
    pub df_dt: SVector<f64, NQ>,
    /// The belt distance h at the end effector (m).
    pub h: f64,
}

/// Each factor family's product, β₀, β⊥ and h (the generated `nav_factors`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    /// Product over obstacles and robot parts (spheres, then the end effector as a point).
    pub obstacles: f64,
    /// Product over the robot spheres against the surface ellipsoid.
    pub surface: f64,
    /// Product over bad regions (end effector).
    pub bad_regions: f64,
    /// Wrist · elbow · shoulder singularity factors (§III-B).
    pub singularities: f64,
    /// Product over the joint-limit factors.
    pub joint_limits: f64,
    /// β₀ = 1 − ‖p − p₀‖²/r₀² (§III-C).
    pub beta_0: f64,
    /// β⊥ = 1 − ((h − δ)/δ)² (§IV-B).
    pub beta_perp: f64,
    /// The belt distance h (m).
    pub h: f64,
}

/// The belt distance and the end effector's position (the generated `belt_distance`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeltDistance {
    /// h (m): 0 on β, δ on g′, 2δ on γ (§IV-B).
    pub h: f64,
    /// The end effector's position p (m, base frame).
    pub p: Vector3<f64>,
}

/// The singularity measures of docs/navigation.md at a configuration, the u of the singularity factors being
/// their squares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityMeasures {
    /// s_w² = ‖z₃ × z₅‖² (sin²q₅ for the PUMA).
    pub wrist_squared: f64,
    /// s_e = ((o₂ − o₁) × (o₄ − o₂))·z₁/‖o₂ − o₁‖ (m).
    pub elbow: f64,
    /// s_s = (z₀ × z₁)·(o₄ − o₀) (m).
    pub shoulder: f64,
}

/// One proximity factor's argument u at a configuration ([`Navigator::proximity_arguments`]): positive
/// clear, 0 on contact; for the pair the collision monitor names the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProximityArgument {
    /// The robot part and what it is kept away from.
    pub pair: Pair,
    /// u of docs/navigation.md ("Proximity factors").
    pub u: f64,
}

/// An ellipsoid prepared for the clearance u = ‖A⁻¹Rᵀ(x − c)‖² − (1 + r/min(a))² of every robot sphere.
#[derive(Debug, Clone)]
struct EllipsoidMetric {
    center: [f64; 3],
    /// Row i of A⁻¹Rᵀ: column i of R over a_i.
    rows: [[f64; 3]; 3],
    /// (1 + r_j/min(a))² of each robot sphere j, in the robot file's order.
    grown2: Vec<f64>,
}

impl EllipsoidMetric {
    fn new(shape: &EllipsoidShape, robot: &Robot) -> Self {
        let inverse_axes: [f64; 3] = std::array::from_fn(|i| 1.0 / shape.axes[i]);
        // max(1/aᵢ) is 1/min(a) exactly: rounding is monotonic.
        let inverse_min_axis = inverse_axes[0].max(inverse_axes[1]).max(inverse_axes[2]);
        EllipsoidMetric {
            center: shape.center.into(),
            rows: std::array::from_fn(|i| {
                std::array::from_fn(|r| inverse_axes[i] * shape.rotation[(r, i)])
            }),
            grown2: robot
                .spheres
                .iter()
                .map(|s| {
                    let grown = 1.0 + s.radius * inverse_min_axis;
                    grown * grown
                })
                .collect(),
        }
    }

    /// ‖A⁻¹Rᵀ(x − c)‖² − grown2.
    #[inline(always)]
    fn clearance<T: Scalar>(&self, x: &Vec3<T>, grown2: f64) -> T {
        norm2(&mat_vec_const(&self.rows, &sub_const(x, &self.center))) - grown2
    }
}

/// A bad region prepared for u = ‖p − b‖²/ρ² − 1.
#[derive(Debug, Clone, Copy)]
struct BadRegionMetric {
    center: [f64; 3],
    inverse_radius2: f64,
}

/// The product of each factor family.
#[derive(Debug, Clone, Copy)]
struct FactorProducts<T> {
    obstacles: T,
    surface: T,
    bad_regions: T,
    singularities: T,
    joint_limits: T,
}

impl<T: Scalar> FactorProducts<T> {
    /// β_O · β_s · β_J, the part of β every mode shares.
    fn common(&self) -> T {
        self.obstacles * self.surface * self.bad_regions * self.singularities * self.joint_limits
    }
}

/// γ, β and h of one mode at one configuration.
#[derive(Debug, Clone, Copy)]
struct Terms<T> {
    gamma: T,
    beta: T,
    /// h (m): an output of every mode, differentiated only where γ and β use it (modes B and tracking).
    h: f64,
}

/// The navigation functions of one robot in one scene, with every per-scene constant precomputed
/// (reciprocals of the scales, axes and radii, the ellipsoids' A⁻¹Rᵀ, each sphere's inflation).
///
/// # Example
/// ```
/// # use surfnav::navigation::*;
/// # use nalgebra::{Matrix3, SVector, Vector3};
/// let robot = surfnav::robot::Robot::load(concat!(env!("CARGO_MANIFEST_DIR"), "/codegen/robots/puma560.toml"))
///     .unwrap();
/// let scene = NavScene {
///     surface: EllipsoidShape { center: Vector3::new(0.4, 0.0, 0.3), axes: Vector3::new(0.5, 0.3, 0.2),
///                               rotation: Matrix3::identity() },
///     delta: 0.02, eps_perp: 0.005,
///     workspace_center: Vector3::new(0.4, 0.0, 0.3), workspace_radius: 1.0,
///     obstacles: vec![], bad_regions: vec![],
///     scales: FactorScales { obstacle: 1.0, surface: 1.0, bad_region: 1.0, joint_limit: 0.5,
///                            wrist: 0.1, elbow: 0.01, shoulder: 0.01 },
///     target_approach_position: Vector3::new(0.4, 0.0, 0.3), target_approach_rotation: Matrix3::identity(),
///     target_surface_position: Vector3::new(0.4, 0.0, 0.52), target_surface_rotation: Matrix3::identity(),
///     tracking_rotation: Matrix3::identity(),
///     weight_orientation: 0.3, weight_normal: 1.0,
///     kappa: PerMode::all(4.0), gain: PerMode::all(10.0), epsilon_tracking: 0.01,
///     joint: JointTerm::default(),
/// };
/// let navigator = Navigator::new(&robot, &scene).unwrap();
/// let q = SVector::<f64, 6>::from([0.3, 1.0, -2.0, 0.5, 0.8, 0.1]);
/// let out = navigator.approach(&q, &SVector::zeros(), &SVector::zeros());
/// assert!((0.0..1.0).contains(&out.phi));
/// assert!((out.phi - navigator.phi(Mode::Approach, &q, &Vector3::zeros())).abs() < 1e-15);
/// ```
#[derive(Debug, Clone)]
pub struct Navigator {
    arm: SerialArm<NQ>,
    /// The robot file's spheres: (frame index 1 … n, centre in that frame, radius).
    spheres: Vec<(usize, [f64; 3])>,
    surface_metric: EllipsoidMetric,
    obstacles: Vec<EllipsoidMetric>,
    bad_regions: Vec<BadRegionMetric>,
    /// 1/s of each factor family.
    inverse_scales: FactorScales,
    joint_limits: [[f64; 2]; NQ],
    /// 1/‖o₂ − o₁‖ = 1/√(a₂² + d₂²), a DH constant.
    inverse_upper_arm: f64,
    surface_center: [f64; 3],
    /// Rows of Rᵀ of the surface: x = Rᵀ(p − c).
    surface_to_local: [[f64; 3]; 3],
    surface_axes: [f64; 3],
    delta: f64,
    eps_perp: f64,
    inverse_delta: f64,
    workspace_center: [f64; 3],
    inverse_workspace_radius2: f64,
    target_approach_position: [f64; 3],
    target_surface_position: [f64; 3],
    /// R_d1, R_d2, R_tr.
    target_rotation: PerMode<nalgebra::Matrix3<f64>>,
    weight_orientation: f64,
    weight_normal: f64,
    kappa: PerMode<f64>,
    gain: PerMode<f64>,
    epsilon_tracking: f64,
    joint: JointTerm,
}

impl Navigator {
    /// Prepares the navigation functions of `robot` in `scene`; an error if the robot is not a 6-joint
    /// anthropomorphic arm with a spherical wrist (joints 2 and 3 parallel, a₄ = a₅ = d₅ = 0: the singularity
    /// factors are its) or a scene value is out of range ([`NavScene::validate`]).
    pub fn new(robot: &Robot, scene: &NavScene) -> Result<Self, NavigationError> {
        let arm = SerialArm::<NQ>::new(robot)?;
        check_anthropomorphic(robot)?;
        scene.validate()?;
        let s = &scene.scales;
        let links = &robot.links;
        Ok(Navigator {
            arm,
            spheres: robot.spheres.iter().map(|s| (s.link, s.center)).collect(),
            surface_metric: EllipsoidMetric::new(&scene.surface, robot),
            obstacles: scene
                .obstacles
                .iter()
                .map(|o| EllipsoidMetric::new(o, robot))
                .collect(),
            bad_regions: scene
                .bad_regions
                .iter()
                .map(|b| BadRegionMetric {
                    center: b.center.into(),
                    inverse_radius2: 1.0 / (b.radius * b.radius),
                })
                .collect(),
            inverse_scales: FactorScales {
                obstacle: 1.0 / s.obstacle,
                surface: 1.0 / s.surface,
                bad_region: 1.0 / s.bad_region,
                joint_limit: 1.0 / s.joint_limit,
                wrist: 1.0 / s.wrist,
                elbow: 1.0 / s.elbow,
                shoulder: 1.0 / s.shoulder,
            },
            joint_limits: std::array::from_fn(|i| links[i].q_limits),
            inverse_upper_arm: 1.0 / links[1].a.hypot(links[1].d),
            surface_center: scene.surface.center.into(),
            surface_to_local: std::array::from_fn(|i| {
                std::array::from_fn(|r| scene.surface.rotation[(r, i)])
            }),
            surface_axes: scene.surface.axes.into(),
            delta: scene.delta,
            eps_perp: scene.eps_perp,
            inverse_delta: 1.0 / scene.delta,
            workspace_center: scene.workspace_center.into(),
            inverse_workspace_radius2: 1.0 / (scene.workspace_radius * scene.workspace_radius),
            target_approach_position: scene.target_approach_position.into(),
            target_surface_position: scene.target_surface_position.into(),
            target_rotation: PerMode {
                approach: scene.target_approach_rotation,
                surface: scene.target_surface_rotation,
                tracking: scene.tracking_rotation,
            },
            weight_orientation: scene.weight_orientation,
            weight_normal: scene.weight_normal,
            kappa: scene.kappa,
            gain: scene.gain,
            epsilon_tracking: scene.epsilon_tracking,
            joint: scene.joint,
        })
    }

    /// Sets ε⊥ (m), the depth of g′ (h = δ) below the surface: the controller moves it with the force
    /// profile every period, ε⊥ = F^d/K_e (§V-A).
    pub fn set_eps_perp(&mut self, eps_perp: f64) {
        self.eps_perp = eps_perp;
    }

    /// The arm the functions are built on.
    pub fn arm(&self) -> &SerialArm<NQ> {
        &self.arm
    }

    /// Mode Φ (§III-C, §V-A): φ_Φ of eq. (4) with γ_Φ = ‖p − p_d1‖² + w_R·e_R(R_d1) and β = β₀·β_O·β_s·β_J, its
    /// gradient, the field f_Φ = −K_Φ(∇φ_Φ − F_T) of eq. (6) and (∂f_Φ/∂q)q̇ of law (8).
    ///
    /// `q`: joint angles (rad), `qd`: joint rates (rad/s), `f_t`: the dissipative term F_T
    /// ([`super::dissipative_force`]).
    pub fn approach(
        &self,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
        f_t: &SVector<f64, NQ>,
    ) -> NavOutput {
        self.field(Mode::Approach, &self.target_approach_position, q, qd, f_t)
    }

    /// Mode B (§IV-B, §V-A): φ_B of eq. (4) with γ_B = ‖p − p_d2‖² + w_h(h − δ)² + w_R·e_R(R_d2) of eq. (5) and
    /// β = β⊥·β_O·β_s·β_J, its gradient, f_B = −K_B(∇φ_B − F_T) of eq. (6) and (∂f_B/∂q)q̇ of law (8).
    pub fn surface(
        &self,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
        f_t: &SVector<f64, NQ>,
    ) -> NavOutput {
        self.field(Mode::Surface, &self.target_surface_position, q, qd, f_t)
    }

    /// Tracking (§V-B): φ_tr of eq. (9) along the reference p_d(t) (γ of eq. (5) with p_d(t) and R_tr), its
    /// gradient, φ_t, f_tr = −K_tr·g − φ_t·g/D with g = ∇φ_tr − F_T, D = sw(‖g‖², ε²) − ε²σ(φ_t)σ(‖g‖²),
    /// sw = max, σ(x) = x/(1 + |x|), and (∂f_tr/∂q)q̇ and ∂f_tr/∂t of law (10).
    ///
    /// `p_d`, `v_d`, `a_d`: the reference's position (m), velocity (m/s) and acceleration (m/s²).
    pub fn tracking(
        &self,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
        f_t: &SVector<f64, NQ>,
        p_d: &Vector3<f64>,
        v_d: &Vector3<f64>,
        a_d: &Vector3<f64>,
    ) -> TrackingOutput {
        // Lanes of ε₁: q₁ … q₆, τ. Lanes of ε₂: along q̇, along τ.
        type X = HyperDualVec<f64, Const<7>, Const<2>>;
        let x: [X; NQ] = std::array::from_fn(|i| {
            X::new(
                q[i],
                unit(i),
                Derivative::some(SMatrix::from([[qd[i]], [0.0]])),
                Derivative::none(),
            )
        });
        let p_d: [X; 3] = std::array::from_fn(|k| {
            let mut curvature = SMatrix::<f64, 7, 2>::zeros();
            curvature[(NQ, 1)] = a_d[k];
            X::new(
                p_d[k],
                Derivative::some(SVector::from_fn(|i, _| if i == NQ { v_d[k] } else { 0.0 })),
                Derivative::some(SMatrix::from([[0.0], [v_d[k]]])),
                Derivative::some(curvature),
            )
        });
        let terms = self.terms(Mode::Tracking, &x, &p_d);
        let nav = navigation(
            &split(&terms.gamma),
            &split(&terms.beta),
            self.kappa.tracking,
        );
        type Inner = DualVec<f64, Const<2>>;
        let phi_t = nav.grad[NQ];
        let g: [Inner; NQ] = std::array::from_fn(|i| nav.grad[i] - f_t[i]);
        let g2 = g.iter().fold(Inner::from(0.0), |sum, &g_i| sum + g_i * g_i);
        let e2 = self.epsilon_tracking * self.epsilon_tracking;
        let d = floor_at(g2, e2) - sigma(phi_t) * e2 * sigma(g2);
        let c = phi_t / d;
        let gain = self.gain.tracking;
        let f: [Inner; NQ] = std::array::from_fn(|i| g[i] * (-gain) - c * g[i]);
        let lane = |v: &Inner, k: usize| v.eps.0.map_or(0.0, |e| e[k]);
        TrackingOutput {
            phi: nav.phi.re,
            grad: SVector::from_fn(|i, _| nav.grad[i].re),
            phi_t: phi_t.re,
            f: SVector::from_fn(|i, _| f[i].re),
            df_dq_qd: SVector::from_fn(|i, _| lane(&f[i], 0)),
            df_dt: SVector::from_fn(|i, _| lane(&f[i], 1)),
            h: terms.h,
        }
    }

    /// The Hessian ∇²φ of `mode` (1/rad²), for the saddle-point set P₁ of §V-B ([`super::saddle_set_p1`]);
    /// `p_d` is the tracking reference (m), read only in [`Mode::Tracking`]. Symmetric: the lower triangle
    /// mirrored, as the generated `nav_<mode>_hessian`.
    pub fn hessian(
        &self,
        mode: Mode,
        q: &SVector<f64, NQ>,
        p_d: &Vector3<f64>,
    ) -> SMatrix<f64, NQ, NQ> {
        type X = Dual2Vec<f64, Const<NQ>>;
        let x: [X; NQ] = std::array::from_fn(|i| {
            X::new(
                q[i],
                Derivative::derivative_generic(U1, Const::<NQ>, i),
                Derivative::none(),
            )
        });
        let target = self.target_position(mode, p_d).map(X::from);
        let terms = self.terms(mode, &x, &target);
        let nav = navigation(
            &split_second(&terms.gamma),
            &split_second(&terms.beta),
            self.kappa.get(mode),
        );
        SMatrix::from_fn(|i, j| nav.grad[i.max(j)].eps.0.map_or(0.0, |row| row[i.min(j)]))
    }

    /// φ of `mode` at q alone (one `f64` pass): eq. (4), or eq. (9) at the reference `p_d` (m, read only in
    /// [`Mode::Tracking`]).
    pub fn phi(&self, mode: Mode, q: &SVector<f64, NQ>, p_d: &Vector3<f64>) -> f64 {
        let terms = self.terms(
            mode,
            &<[f64; NQ]>::from(*q),
            &self.target_position(mode, p_d),
        );
        let s = powf(terms.gamma, self.kappa.get(mode)) + terms.beta;
        terms.gamma * powf(s, -1.0 / self.kappa.get(mode))
    }

    /// Every factor family's product, β₀, β⊥ and h at q, for tests and monitoring.
    pub fn factors(&self, q: &SVector<f64, NQ>) -> Factors {
        let q: [f64; NQ] = (*q).into();
        let poses = self.arm.poses(&q);
        let products = self.factor_products(&poses, &q);
        let p = poses.end_effector.origin;
        let h = self.belt_h(&p);
        Factors {
            obstacles: products.obstacles,
            surface: products.surface,
            bad_regions: products.bad_regions,
            singularities: products.singularities,
            joint_limits: products.joint_limits,
            beta_0: self.beta_0(&p),
            beta_perp: self.beta_perp(h),
            h,
        }
    }

    /// The belt distance h (§IV-B) at the end effector and its position: what the runtime needs before it can
    /// form F_T and pick the mode.
    pub fn belt_distance(&self, q: &SVector<f64, NQ>) -> BeltDistance {
        let p = self.arm.poses(&<[f64; NQ]>::from(*q)).end_effector.origin;
        BeltDistance {
            h: self.belt_h(&p),
            p: Vector3::from(p),
        }
    }

    /// The argument u of every ellipsoid and bad-region factor at q, each on its own (docs/navigation.md,
    /// "Proximity factors"), in the order of the factors: each robot sphere against every obstacle then the
    /// surface, then the end effector against every obstacle and every bad region. A family's product can
    /// be positive with two of its factors negative; a start must have every u > 0.
    pub fn proximity_arguments(&self, q: &SVector<f64, NQ>) -> Vec<ProximityArgument> {
        let poses = self.arm.poses(&<[f64; NQ]>::from(*q));
        let argument = |part, target, u| ProximityArgument {
            pair: Pair { part, target },
            u,
        };
        let mut arguments = Vec::new();
        for (index, (link, center)) in self.spheres.iter().enumerate() {
            let part = Part::Sphere { index, link: *link };
            let c = poses.frames[*link - 1].point(center);
            for (k, obstacle) in self.obstacles.iter().enumerate() {
                let u = obstacle.clearance(&c, obstacle.grown2[index]);
                arguments.push(argument(part, Target::Obstacle(k), u));
            }
            let m = &self.surface_metric;
            arguments.push(argument(
                part,
                Target::Surface,
                m.clearance(&c, m.grown2[index]),
            ));
        }
        let p = poses.end_effector.origin;
        for (k, obstacle) in self.obstacles.iter().enumerate() {
            let u = obstacle.clearance(&p, 1.0);
            arguments.push(argument(Part::EndEffector, Target::Obstacle(k), u));
        }
        for (k, region) in self.bad_regions.iter().enumerate() {
            let u = norm2(&sub_const(&p, &region.center)) * region.inverse_radius2 - 1.0;
            arguments.push(argument(Part::EndEffector, Target::BadRegion(k), u));
        }
        arguments
    }

    /// s_w², s_e and s_s at q (docs/navigation.md, "Proximity factors").
    pub fn singularity_measures(&self, q: &SVector<f64, NQ>) -> SingularityMeasures {
        let [wrist_squared, elbow, shoulder] =
            self.singular(&self.arm.poses(&<[f64; NQ]>::from(*q)));
        SingularityMeasures {
            wrist_squared,
            elbow,
            shoulder,
        }
    }

    /// The position target of `mode`: p_d1, p_d2 or the tracking reference.
    fn target_position(&self, mode: Mode, p_d: &Vector3<f64>) -> [f64; 3] {
        match mode {
            Mode::Approach => self.target_approach_position,
            Mode::Surface => self.target_surface_position,
            Mode::Tracking => (*p_d).into(),
        }
    }

    /// Modes Φ and B: one pass in `HyperDualVec<f64, 6, 1>` (∂/∂q_i, and along q̇).
    fn field(
        &self,
        mode: Mode,
        target: &[f64; 3],
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
        f_t: &SVector<f64, NQ>,
    ) -> NavOutput {
        type X = HyperDualVec<f64, Const<NQ>, Const<1>>;
        let x: [X; NQ] = std::array::from_fn(|i| {
            X::new(
                q[i],
                unit(i),
                Derivative::some(SMatrix::from([[qd[i]]])),
                Derivative::none(),
            )
        });
        let terms = self.terms(mode, &x, &target.map(X::from));
        let nav = navigation(
            &split(&terms.gamma),
            &split(&terms.beta),
            self.kappa.get(mode),
        );
        let gain = self.gain.get(mode);
        let f: [DualVec<f64, Const<1>>; NQ] =
            std::array::from_fn(|i| (nav.grad[i] - f_t[i]) * (-gain));
        let along_qd = |v: &DualVec<f64, Const<1>>| v.eps.0.map_or(0.0, |e| e[0]);
        NavOutput {
            phi: nav.phi.re,
            grad: SVector::from_fn(|i, _| nav.grad[i].re),
            f: SVector::from_fn(|i, _| f[i].re),
            df_dq_qd: SVector::from_fn(|i, _| along_qd(&f[i])),
            h: terms.h,
        }
    }

    /// γ, β and h of `mode` at q with the position target `target` (docs/navigation.md, "Workspace functions"
    /// and "Distance to the goal").
    fn terms<T: Scalar>(&self, mode: Mode, q: &[T; NQ], target: &Vec3<T>) -> Terms<T> {
        let poses = self.arm.poses(q);
        let products = self.factor_products(&poses, q);
        let e = &poses.end_effector;
        let p = e.origin;
        // e_R = ½‖R − R_d‖²_F (= 3 − tr(R_dᵀR) for rotations, but ≥ 0 in floating point and exactly 0 with
        // its gradient at R = R_d), column by column.
        let rd = &self.target_rotation.get(mode);
        let mut squares = T::zero();
        for (j, column) in [&e.x, &e.y, &e.z].into_iter().enumerate() {
            for (i, r) in column.iter().enumerate() {
                let d = *r - rd[(i, j)];
                squares += d * d;
            }
        }
        let orientation = squares * 0.5 * self.weight_orientation;
        let position = norm2(&sub(&p, target));
        let common = products.common();
        // Σ w_q,i (q_i − q*_i)² (docs/navigation.md, "Distance to the goal"); none while tracking.
        let joint = |weights: &[f64; NQ]| {
            let mut total = T::zero();
            for i in 0..NQ {
                let d = q[i] - self.joint.target[i];
                total += d * d * weights[i];
            }
            total
        };
        match mode {
            Mode::Approach => Terms {
                gamma: position + orientation + joint(&self.joint.approach),
                beta: self.beta_0(&p) * common,
                h: self.belt_h(&p.map(|c| c.re())),
            },
            Mode::Surface | Mode::Tracking => {
                let h = self.belt_h(&p);
                let normal = h - self.delta;
                let joint = if mode == Mode::Surface {
                    joint(&self.joint.surface)
                } else {
                    T::zero()
                };
                Terms {
                    gamma: position + normal * normal * self.weight_normal + orientation + joint,
                    beta: self.beta_perp(h) * common,
                    h: h.re(),
                }
            }
        }
    }

    /// h(p) = d(p) + δ + ε⊥ (§IV-B) with the Newton distance of `crate::surface`, and its derivatives in
    /// closed form (docs/navigation.md, "Workspace functions"), not through the unrolled iteration: with the
    /// final iterate t at the real part p₀, q_i = t + a_i², v = x/q, the second-order expansion
    /// h₀ + nᵀw + ½wᵀ∇²_x h w in w = Rᵀ(p − p₀), n = v/‖v‖, ∇²_x h = P(D⁻¹ + (t/W)uuᵀ)P/‖v‖ (P = I − nnᵀ,
    /// D = diag(q), u = v/q, W = Σa_i²v_i u_i), which is exact for dual numbers of order ≤ 2.
    fn belt_h<T: Scalar>(&self, p: &Vec3<T>) -> T {
        let p0 = p.map(|c| c.re());
        let x = mat_vec_const(
            &self.surface_to_local,
            &sub_const(&p0, &self.surface_center),
        );
        let foot = newton_foot(&self.surface_axes, x);
        let h0 = foot.distance + self.delta + self.eps_perp;
        if T::NDERIV == 0 {
            return T::from(h0);
        }
        let t = foot.parameter;
        let a2 = self.surface_axes.map(|a| a * a);
        let q = a2.map(|a2_i| t + a2_i);
        let v = [x[0] / q[0], x[1] / q[1], x[2] / q[2]];
        let inverse_norm =
            1.0 / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + CENTRE_REGULARISER).sqrt();
        let n = v.map(|v_i| v_i * inverse_norm);
        // The local displacement w = Rᵀ(p − p₀): its real part is exactly 0.
        let w = mat_vec_const(&self.surface_to_local, &sub_const(p, &p0));
        let along = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
        if T::NDERIV == 1 {
            return along + h0;
        }
        let u = [v[0] / q[0], v[1] / q[1], v[2] / q[2]];
        let weight = a2[0] * v[0] * u[0] + a2[1] * v[1] * u[1] + a2[2] * v[2] * u[2];
        let z: Vec3<T> = std::array::from_fn(|i| w[i] - along * n[i]);
        let uz = z[0] * u[0] + z[1] * u[1] + z[2] * u[2];
        let quadratic =
            z[0] * z[0] / q[0] + z[1] * z[1] / q[1] + z[2] * z[2] / q[2] + uz * uz * (t / weight);
        quadratic * (0.5 * inverse_norm) + along + h0
    }

    /// β₀ = (r₀² − ‖p − p₀‖²)/r₀² (§III-C).
    fn beta_0<T: Scalar>(&self, p: &Vec3<T>) -> T {
        -(norm2(&sub_const(p, &self.workspace_center)) * self.inverse_workspace_radius2) + 1.0
    }

    /// β⊥ = 1 − ((h − δ)/δ)² (§IV-B).
    fn beta_perp<T: Scalar>(&self, h: T) -> T {
        let e = (h - self.delta) * self.inverse_delta;
        -(e * e) + 1.0
    }

    /// [s_w², s_e, s_s] (§III-B), from the frames' axes and origins.
    fn singular<T: Scalar>(&self, poses: &Poses<T, NQ>) -> [T; 3] {
        let [f1, f2, f3, f4, f5, _] = &poses.frames;
        let wrist = norm2(&cross(&f3.z, &f5.z));
        let upper_arm = sub(&f2.origin, &f1.origin);
        let elbow =
            dot(&cross(&upper_arm, &sub(&f4.origin, &f2.origin)), &f1.z) * self.inverse_upper_arm;
        // z₀ = e_z and o₀ = 0, so s_s = (−z₁,y, z₁,x, 0)·o₄.
        let shoulder = f4.origin[1] * f1.z[0] - f4.origin[0] * f1.z[1];
        [wrist, elbow, shoulder]
    }

    /// The product of each factor family b(u, s) = tanh(u/s) (docs/navigation.md, "Proximity factors").
    fn factor_products<T: Scalar>(&self, poses: &Poses<T, NQ>, q: &[T; NQ]) -> FactorProducts<T> {
        let s = &self.inverse_scales;
        let factor = |u: T, inverse_scale: f64| tanh(u * inverse_scale);
        let mut obstacles = T::one();
        let mut surface = T::one();
        for (j, (link, center)) in self.spheres.iter().enumerate() {
            // The robot file's links are 1 … n (checked by `Robot::validate`).
            let c = poses.frames[*link - 1].point(center);
            for obstacle in &self.obstacles {
                obstacles *= factor(obstacle.clearance(&c, obstacle.grown2[j]), s.obstacle);
            }
            let m = &self.surface_metric;
            surface *= factor(m.clearance(&c, m.grown2[j]), s.surface);
        }
        // The end effector: a sphere of radius 0 for obstacles and bad regions, exempt from the surface.
        let p = poses.end_effector.origin;
        for obstacle in &self.obstacles {
            obstacles *= factor(obstacle.clearance(&p, 1.0), s.obstacle);
        }
        let mut bad_regions = T::one();
        for region in &self.bad_regions {
            let u = norm2(&sub_const(&p, &region.center)) * region.inverse_radius2 - 1.0;
            bad_regions *= factor(u, s.bad_region);
        }
        let [wrist, elbow, shoulder] = self.singular(poses);
        let singularities = factor(wrist, s.wrist)
            * factor(elbow * elbow, s.elbow)
            * factor(shoulder * shoulder, s.shoulder);
        let mut joint_limits = T::one();
        for (qi, [lo, hi]) in q.iter().zip(&self.joint_limits) {
            joint_limits *= factor((*qi - *lo) * (-*qi + *hi), s.joint_limit);
        }
        FactorProducts {
            obstacles,
            surface,
            bad_regions,
            singularities,
            joint_limits,
        }
    }
}

/// A second-order dual split into first-order duals: the value and each ∂/∂x_i, each carrying its own
/// derivatives along the second-order lanes (the directions of ε₂, or every x_j for a Hessian).
type Split<I, const K: usize> = (I, [I; K]);

/// (value, ∂/∂x_i) of a hyper-dual number, each with its derivatives along the lanes of ε₂.
fn split<const M: usize, const N: usize>(
    x: &HyperDualVec<f64, Const<M>, Const<N>>,
) -> Split<DualVec<f64, Const<N>>, M> {
    let first = x.eps1.unwrap_generic(Const::<M>, U1);
    let mixed = x.eps1eps2.unwrap_generic(Const::<M>, Const::<N>);
    (
        DualVec::new(x.re, Derivative::new(x.eps2.0.map(|row| row.transpose()))),
        std::array::from_fn(|i| DualVec::new(first[i], Derivative::some(mixed.row(i).transpose()))),
    )
}

/// (value, ∂/∂x_i) of a second-order dual number, each with its derivatives along every x_j.
fn split_second<const K: usize>(x: &Dual2Vec<f64, Const<K>>) -> Split<DualVec<f64, Const<K>>, K> {
    let first = x.v1.unwrap_generic(U1, Const::<K>);
    let second = x.v2.unwrap_generic(Const::<K>, Const::<K>);
    (
        DualVec::new(x.re, Derivative::some(first.transpose())),
        std::array::from_fn(|i| {
            DualVec::new(first[i], Derivative::some(second.row(i).transpose()))
        }),
    )
}

/// φ and ∇φ assembled from γ and β in the factored form, each an inner scalar.
#[derive(Debug, Clone, Copy)]
struct Assembled<I, const K: usize> {
    phi: I,
    grad: [I; K],
}

/// φ = γ/(γ^κ + β)^(1/κ) and ∇φ = (γ^κ + β)^(−1/κ−1)·(β∇γ − (γ/κ)∇β) (eq. 4, eq. 9; the κ-th powers cancel).
///
/// `gamma` and `beta` are split into their value and K first derivatives; everything is computed in the inner
/// scalar `I`, so its lanes are the derivatives of this very form. With t = (γ^κ + β)^(−1/κ), φ = γ·t and the
/// outer power is t/(γ^κ + β): two powers in all.
fn navigation<I: Scalar, const K: usize>(
    gamma: &Split<I, K>,
    beta: &Split<I, K>,
    kappa: f64,
) -> Assembled<I, K> {
    let ((gamma, d_gamma), (beta, d_beta)) = (gamma, beta);
    let inverse_kappa = 1.0 / kappa;
    let s = powf(*gamma, kappa) + *beta;
    let t = powf(s, -inverse_kappa);
    let outer = t / s;
    let weight_beta = *gamma * (-inverse_kappa);
    Assembled {
        phi: *gamma * t,
        grad: std::array::from_fn(|i| (d_gamma[i] * *beta + d_beta[i] * weight_beta) * outer),
    }
}

/// σ(x) = x/(1 + |x|) (§V-B).
fn sigma<T: Scalar>(x: T) -> T {
    x / (abs(x) + 1.0)
}

/// The ε₁ part with 1 in lane `i`: the seed of variable i.
fn unit<const M: usize>(i: usize) -> Derivative<f64, Const<M>, U1> {
    Derivative::derivative_generic(Const::<M>, U1, i)
}

/// Refuses a robot that the singularity factors do not describe: 6 joints, joints 2 and 3 parallel (α₂ = 0),
/// the wrist axes meeting at the wrist centre o₄ (a₄ = a₅ = d₅ = 0). As `check_anthropomorphic` in
/// `codegen/model/obstacles.py`.
fn check_anthropomorphic(robot: &Robot) -> Result<(), NavigationError> {
    let links = &robot.links;
    let refuse = |why: &str| {
        Err(NavigationError::NotAnthropomorphic(format!(
            "{}: {why}",
            robot.name
        )))
    };
    let tau = std::f64::consts::TAU;
    let alpha = links[1].alpha;
    if (alpha - tau * (alpha / tau).round()).abs() > ANGLE_TOLERANCE {
        return refuse("the elbow factor needs joints 2 and 3 parallel (alpha of link 2 = 0)");
    }
    if links[3].a != 0.0 || links[4].a != 0.0 || links[4].d != 0.0 {
        return refuse("the wrist factors need a spherical wrist (a4 = a5 = d5 = 0)");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, Rotation3, Vector3};

    use super::*;
    use crate::navigation::scene::{Ball, EllipsoidShape};
    use crate::surface::Ellipsoid;

    type X = Dual2Vec<f64, Const<3>>;

    fn robot() -> Robot {
        Robot::from_toml_str(include_str!("../../codegen/robots/puma560.toml")).unwrap()
    }

    fn scene(surface: EllipsoidShape) -> NavScene {
        NavScene {
            surface,
            delta: 0.02,
            eps_perp: 0.005,
            workspace_center: Vector3::zeros(),
            workspace_radius: 1.0,
            obstacles: vec![],
            bad_regions: vec![Ball {
                center: Vector3::new(0.3, 0.1, 0.2),
                radius: 0.05,
            }],
            scales: FactorScales {
                obstacle: 1.0,
                surface: 1.0,
                bad_region: 1.0,
                joint_limit: 0.5,
                wrist: 0.1,
                elbow: 0.01,
                shoulder: 0.01,
            },
            target_approach_position: Vector3::zeros(),
            target_approach_rotation: Matrix3::identity(),
            target_surface_position: Vector3::zeros(),
            target_surface_rotation: Matrix3::identity(),
            tracking_rotation: Matrix3::identity(),
            weight_orientation: 0.3,
            weight_normal: 1.0,
            kappa: PerMode::all(4.0),
            gain: PerMode::all(10.0),
            epsilon_tracking: 0.01,
            joint: JointTerm::default(),
        }
    }

    /// p as second-order duals over its own three coordinates.
    fn seeded(p: &Vector3<f64>) -> [X; 3] {
        std::array::from_fn(|i| {
            X::new(
                p[i],
                Derivative::derivative_generic(U1, Const::<3>, i),
                Derivative::none(),
            )
        })
    }

    /// (value, gradient, Hessian) of a second-order dual.
    fn parts(h: &X) -> (f64, Vector3<f64>, Matrix3<f64>) {
        (
            h.re,
            h.v1.unwrap_generic(U1, Const::<3>).transpose(),
            h.v2.unwrap_generic(Const::<3>, Const::<3>),
        )
    }

    #[test]
    fn closed_form_h_derivatives_equal_the_unrolled_newton_ones_in_the_belt() {
        // A rotated, shifted ellipsoid; points g(s) + λN(s) across the belt, the extreme curvatures included.
        let rpy = Vector3::new(0.3, -0.5, 1.2);
        let surface = Ellipsoid::new(
            Vector3::new(0.1, -0.2, 0.3),
            Vector3::new(0.5, 0.3, 0.2),
            rpy,
            1e3,
        )
        .unwrap();
        let shape = EllipsoidShape {
            center: surface.centre(),
            axes: surface.semi_axes(),
            rotation: surface.rotation(),
        };
        let navigator = Navigator::new(&robot(), &scene(shape)).unwrap();
        let (mut worst_grad, mut worst_hessian) = (0.0_f64, 0.0_f64);
        for k in 0..16 {
            for j in 0..=8 {
                let (s1, s2) = (
                    f64::from(k) * std::f64::consts::PI / 8.0,
                    f64::from(j) * std::f64::consts::PI / 8.0 - std::f64::consts::FRAC_PI_2,
                );
                for lambda in [-0.025, -0.01, 0.0, 0.015] {
                    let p = surface.offset_point(s1, s2, lambda);
                    let (h, grad, hessian) = parts(&navigator.belt_h(&seeded(&p)));
                    // The same h with the derivatives of the five Newton steps.
                    let local = mat_vec_const(
                        &navigator.surface_to_local,
                        &sub_const(&seeded(&p), &navigator.surface_center),
                    );
                    let newton =
                        newton_foot(&navigator.surface_axes, local).distance + 0.02 + 0.005;
                    let (h_newton, grad_newton, hessian_newton) = parts(&newton);
                    // num-dual divides as a·(1/b): the real parts round differently from f64's a/b.
                    assert!((h - h_newton).abs() < 1e-16);
                    assert!((h - (lambda + 0.025)).abs() < 1e-15);
                    // ∇h is the unit normal at the foot point.
                    assert!((grad - surface.normal(s1, s2)).amax() < 1e-12);
                    worst_grad = worst_grad.max((grad - grad_newton).amax());
                    worst_hessian = worst_hessian
                        .max((hessian - hessian_newton).amax() / hessian_newton.amax().max(1.0));
                    assert!((hessian - hessian.transpose()).amax() < 1e-12);
                }
            }
        }
        eprintln!(
            "closed form vs unrolled Newton: ∇h within {worst_grad:.1e}, ∇²h within {worst_hessian:.1e}"
        );
        assert!(worst_grad < 1e-14, "{worst_grad:e}");
        assert!(worst_hessian < 1e-11, "{worst_hessian:e}");
    }

    #[test]
    fn the_surface_factor_ignores_the_end_effector_and_bad_regions_only_see_it() {
        // A surface far from every robot sphere: its factor is 1 to rounding wherever the end effector is.
        let far = EllipsoidShape {
            center: Vector3::new(5.0, 5.0, 5.0),
            axes: Vector3::new(0.5, 0.3, 0.2),
            rotation: *Rotation3::from_euler_angles(0.1, 0.2, 0.3).matrix(),
        };
        let navigator = Navigator::new(&robot(), &scene(far)).unwrap();
        let q = SVector::<f64, NQ>::from([0.3, 1.0, -2.0, 0.5, 0.8, 0.1]);
        let factors = navigator.factors(&q);
        assert_eq!(factors.surface, 1.0);
        let p = navigator.belt_distance(&q).p;
        let u = ((p - Vector3::new(0.3, 0.1, 0.2)).norm_squared() / 0.05_f64.powi(2)) - 1.0;
        assert!((factors.bad_regions - u.tanh()).abs() < 1e-15);
    }

    #[test]
    fn proximity_arguments_multiply_into_the_factor_products() {
        // The paper's scene, two obstacles and three bad regions: each family's factors, tanh(u/s) of the
        // arguments one by one, multiply into the product the navigation functions use.
        let scenario = crate::scenario::Scenario::paper().unwrap();
        let navigator = Navigator::new(&scenario.robot, &scenario.scene).unwrap();
        let s = &scenario.scene.scales;
        for q in [
            scenario.q0.q,
            scenario.q_surface_target.q,
            SVector::<f64, NQ>::from([0.3, 1.0, -2.0, 0.5, 0.8, 0.1]),
        ] {
            let arguments = navigator.proximity_arguments(&q);
            let count = |pick: fn(&Target) -> bool| {
                arguments.iter().filter(|a| pick(&a.pair.target)).count()
            };
            let spheres = scenario.robot.spheres.len();
            assert_eq!(
                count(|a| matches!(a, Target::Obstacle(_))),
                2 * (spheres + 1)
            );
            assert_eq!(count(|a| matches!(a, Target::Surface)), spheres);
            assert_eq!(count(|a| matches!(a, Target::BadRegion(_))), 3);
            let product = |pick: fn(&Target) -> bool, scale: f64| {
                arguments
                    .iter()
                    .filter(|a| pick(&a.pair.target))
                    .map(|a| (a.u / scale).tanh())
                    .product::<f64>()
            };
            let factors = navigator.factors(&q);
            for (got, want) in [
                (
                    product(|a| matches!(a, Target::Obstacle(_)), s.obstacle),
                    factors.obstacles,
                ),
                (
                    product(|a| matches!(a, Target::Surface), s.surface),
                    factors.surface,
                ),
                (
                    product(|a| matches!(a, Target::BadRegion(_)), s.bad_region),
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
}
