//! [`Navigator`]: the three navigation functions, their gradients, fields and the derivatives the control
//! laws need, for one robot and one [`NavScene`], every formula as docs/navigation.md writes it.
//!
//! Each function is written once, generic over the [`Scalar`], and evaluated in the dual number that carries
//! exactly the derivatives its outputs need (one pass each, no allocation):
//!
//! | outputs | scalar | ε₁ lanes | ε₂ lanes |
//! |---|---|---|---|
//! | φ, ∇φ, f, (∂f/∂q)q̇ of modes Φ and B | `HyperDual<6, 1>` | q₁ … q₆ | along q̇ |
//! | tracking: φ, ∇φ, φ_t, f_tr, (∂f_tr/∂q)q̇, ∂f_tr/∂t | `HyperDual<7, 2>` | q₁ … q₆, τ | along q̇, along τ |
//! | ∇²φ | `HyperDual<6, 6>` | q₁ … q₆ | q₁ … q₆ |
//! | φ, factors, h | `f64` | — | — |
//!
//! φ is never differentiated as written: γ and β are split into their values and first derivatives, each a
//! first-order dual over the ε₂ lanes (`split`), and assembled into ∇φ in the factored form
//! (γ^κ + β)^(−1/κ−1)·(β∇γ − (γ/κ)∇β) ([`navigation`](factored::navigation)) in that arithmetic, whose
//! lanes so differentiate the factored form itself, as the generated code does. The tracking reference
//! enters as the curve p_d(τ) = p_d + ṗ_d·τ + ½p̈_d·τ², seeded in both ε₁ and ε₂ (τ = τ₁ + τ₂, so
//! ½τ² = τ₁τ₂): the ε₁ τ lane of φ is φ_t = ∇_{p_d}φ·ṗ_d, and its ε₂ τ lane
//! ∂φ_t/∂t = ṗ_dᵀ∇²_{p_d}φ ṗ_d + ∇_{p_d}φ·p̈_d, while the ε₂ τ lanes of ∇φ are ∇²_{q p_d}φ·ṗ_d. The tracking
//! field is then formed in the ε₂ arithmetic, which applies the chain rule through f_tr.
//!
//! The dual numbers are those of [`dual`](super::dual): hyper-dual rather than nested first-order ones, so
//! the mixed part is carried once; the test module `reference` evaluates the same formulas in num-dual's
//! and checks every output against it.
//!
//! The construction (the scene's constants precomputed, the robot checked) is here; the rest in submodules,
//! one concern each: `modes` (φ, ∇φ and the fields of the three modes), `hessian` (∇²φ), `factored` (the
//! factored form), `factors` (β's factor families and their
//! arguments), `belt` (h and its closed-form derivatives) and `outputs` (what the functions return).

mod belt;
mod factored;
mod factors;
mod hessian;
mod modes;
mod outputs;
#[cfg(test)]
pub(crate) mod reference;
#[cfg(test)]
mod tests;

pub use outputs::{
    BeltDistance, Factors, NavOutput, ProximityArgument, SingularityMeasures, TrackingOutput,
};

use super::scene::{EllipsoidShape, FactorScales, JointTerm, NavScene, NavigationError, PerMode};
use crate::autodiff::scalar::{Scalar, Vec3, mat_vec_const, norm2, sub_const};
use crate::robot::Robot;
use crate::robot::arm::SerialArm;
use crate::robot::measures::Singularities;

/// Number of joints of the robots the navigation functions are written for (the PUMA-560, the UR5).
pub const NQ: usize = 6;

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

/// The navigation functions of one robot in one scene, with every per-scene constant precomputed
/// (reciprocals of the scales, axes and radii, the ellipsoids' A⁻¹Rᵀ, each sphere's inflation).
///
/// # Example
/// ```
/// # use surfnav::navigation::*;
/// # use nalgebra::{Matrix3, SVector, Vector3};
/// let robot = surfnav::robot::Robot::embedded()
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
    /// The singularity measures of the robot file's table (docs/singularities.md).
    singularities: Singularities<NQ>,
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
    /// Prepares the navigation functions of `robot` in `scene`; an error if the robot has not 6 joints, has
    /// no `[singularities]` table and is not a DH anthropomorphic arm with a spherical wrist (whose closed
    /// forms it then gets: joints 2 and 3 parallel, a₄ = a₅ = d₅ = 0), or a scene value is out of range
    /// ([`NavScene::validate`]).
    pub fn new(robot: &Robot, scene: &NavScene) -> Result<Self, NavigationError> {
        let arm = SerialArm::<NQ>::new(robot)?;
        let singularities = Singularities::new(robot, &arm.poses(&[0.0_f64; NQ]))?;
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
            singularities,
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
}
