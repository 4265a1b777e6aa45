//! [`NavScene`]: every number the navigation functions read besides the robot file, in the robot's base frame
//! (docs/navigation.md, "Parameter vector": the same quantities, as typed fields).
//!
//! The runtime expresses the scenario (given in the world frame) in the base frame before it builds a scene;
//! the generated functions receive the same numbers as their parameter vector.

use nalgebra::{Matrix3, Vector3};

use crate::robot::RobotError;
use crate::robot::model::NQ;
use crate::validate::{FieldError, at_least, finite_all, non_negative, positive};

/// The smallest κ of φ = γ_d/(γ_d^κ + β)^{1/κ} (eqs. 4, 9) accepted. The paper asks only κ > 0, but
/// Koditschek and Rimon's φ is a navigation function only for κ large enough (with a small κ the obstacles'
/// repulsion can make local minima); the floor is 2.
pub const KAPPA_MIN: f64 = 2.0;

/// Why κ has a floor, for error messages.
pub const KAPPA_MIN_REASON: &str =
    "Koditschek-Rimon: a smaller kappa lets the obstacles make local minima of phi";

pub use crate::control::{Mode, PerMode};

/// An ellipsoid {c + R·A·x : ‖x‖ ≤ 1} with A = diag(axes): the surface of interest or an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipsoidShape {
    /// Centre c (m, base frame).
    pub center: Vector3<f64>,
    /// Semi-axes along the ellipsoid's local x, y, z (m, > 0).
    pub axes: Vector3<f64>,
    /// Orientation R, local → base frame (its columns are the local axes).
    pub rotation: Matrix3<f64>,
}

/// A ball: a bad region on the surface (§IV-B), which the end effector must not enter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    /// Centre b (m, base frame).
    pub center: Vector3<f64>,
    /// Radius ρ (m, > 0).
    pub radius: f64,
}

/// The scale s of each factor family's b(u, s) = tanh(u/s) (docs/navigation.md, "Proximity factors").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FactorScales {
    /// Robot parts against obstacles (dimensionless).
    pub obstacle: f64,
    /// Robot spheres against the surface ellipsoid (dimensionless).
    pub surface: f64,
    /// The end effector against bad regions (dimensionless).
    pub bad_region: f64,
    /// Joint limits (rad²).
    pub joint_limit: f64,
    /// Wrist singularity s_w² (dimensionless).
    pub wrist: f64,
    /// Elbow singularity s_e² (m²).
    pub elbow: f64,
    /// Shoulder singularity s_s² (m²).
    pub shoulder: f64,
}

/// Everything the navigation functions read besides the robot file, in the robot's base frame; the blocks of
/// docs/navigation.md's parameter vector, with obstacles and bad regions as lists of any length.
#[derive(Debug, Clone, PartialEq)]
pub struct NavScene {
    /// The surface of interest (§II).
    pub surface: EllipsoidShape,
    /// δ, the belt's half-width (m): h = 0 on β, δ on g′, 2δ on γ (§IV-A).
    pub delta: f64,
    /// ε⊥ = F^d/K_e, the penetration at the desired force (m), 0 ≤ ε⊥ < δ (§IV-A).
    pub eps_perp: f64,
    /// Centre p₀ of the workspace sphere of β₀ (m, §III-C).
    pub workspace_center: Vector3<f64>,
    /// Radius r₀ of the workspace sphere (m, > 0).
    pub workspace_radius: f64,
    /// Workspace obstacles (§III-A): no robot sphere and not the end effector may touch them.
    pub obstacles: Vec<EllipsoidShape>,
    /// Bad regions on the surface (§IV-B): the end effector may not enter them.
    pub bad_regions: Vec<Ball>,
    /// The scale of each factor family.
    pub scales: FactorScales,
    /// p_d1, the target of mode Φ (m, eq. 4), inside the surface.
    pub target_approach_position: Vector3<f64>,
    /// R_d1, the end effector's orientation at p_d1.
    pub target_approach_rotation: Matrix3<f64>,
    /// p_d2, the target of mode B on g′ (m, eq. 5).
    pub target_surface_position: Vector3<f64>,
    /// R_d2, the end effector's orientation at p_d2.
    pub target_surface_rotation: Matrix3<f64>,
    /// R_tr, the orientation held while tracking (eq. 9).
    pub tracking_rotation: Matrix3<f64>,
    /// w_R, the weight of the orientation error 3 − tr(R_dᵀR) in γ (m², > 0).
    pub weight_orientation: f64,
    /// w_h, the weight of (h − δ)² in γ of modes B and tracking (dimensionless, > 0; eq. (5) has 1).
    pub weight_normal: f64,
    /// κ of each mode's φ (≥ [`KAPPA_MIN`] = 2).
    pub kappa: PerMode<f64>,
    /// K, the gain of each mode's field (1/s, > 0).
    pub gain: PerMode<f64>,
    /// ε of sw(‖g‖², ε²) in f_tr (§V-B, > 0), in the units of ‖∇φ_tr‖.
    pub epsilon_tracking: f64,
    /// The joint-space term Σ w_q,i (q_i − q*_i)² of γ_Φ and γ_B (docs/navigation.md, "Distance to the
    /// goal"); all weights 0 is the paper's γ.
    pub joint: JointTerm,
}

/// The joint-space term of γ_Φ and γ_B: the target's branch q* and one weight per joint and mode.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointTerm {
    /// q*, the branch at (p_d2, R_d2) in the start's singularity cell (rad).
    pub target: [f64; NQ],
    /// w_q,i of γ_Φ (m²/rad², ≥ 0).
    pub approach: [f64; NQ],
    /// w_q,i of γ_B (m²/rad², ≥ 0).
    pub surface: [f64; NQ],
}

/// Why a robot or a scene cannot be given navigation functions. Each message is one line naming the field.
#[derive(Debug, thiserror::Error)]
pub enum NavigationError {
    /// The robot file does not make a 6-joint arm, or has no singularity model.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// A scene value is out of its range.
    #[error("scene {field}: {message}")]
    Scene {
        /// The field (`obstacles[1].axes`).
        field: String,
        /// What is wrong with it, and the value found.
        message: String,
    },
}

impl NavScene {
    /// Checks that every value is finite, every length, scale, weight, gain and ε positive, 0 ≤ ε⊥ < δ and
    /// κ ≥ [`KAPPA_MIN`]; the first failure is returned.
    pub fn validate(&self) -> Result<(), NavigationError> {
        check_ellipsoid("surface", &self.surface)?;
        positive("delta", self.delta)?;
        if !(self.eps_perp >= 0.0 && self.eps_perp < self.delta) {
            return Err(scene_error(
                "eps_perp",
                format!(
                    "must satisfy 0 <= eps_perp < delta = {}, got {}",
                    self.delta, self.eps_perp
                ),
            ));
        }
        finite_all("workspace_center", self.workspace_center.as_slice())?;
        positive("workspace_radius", self.workspace_radius)?;
        for (k, obstacle) in self.obstacles.iter().enumerate() {
            check_ellipsoid(&format!("obstacles[{k}]"), obstacle)?;
        }
        for (k, region) in self.bad_regions.iter().enumerate() {
            finite_all(
                &format!("bad_regions[{k}].center"),
                region.center.as_slice(),
            )?;
            positive(&format!("bad_regions[{k}].radius"), region.radius)?;
        }
        let s = &self.scales;
        for (name, value) in [
            ("obstacle", s.obstacle),
            ("surface", s.surface),
            ("bad_region", s.bad_region),
            ("joint_limit", s.joint_limit),
            ("wrist", s.wrist),
            ("elbow", s.elbow),
            ("shoulder", s.shoulder),
        ] {
            positive(&format!("scales.{name}"), value)?;
        }
        for (name, value) in [
            ("target_approach_position", &self.target_approach_position),
            ("target_surface_position", &self.target_surface_position),
        ] {
            finite_all(name, value.as_slice())?;
        }
        for (name, value) in [
            ("target_approach_rotation", &self.target_approach_rotation),
            ("target_surface_rotation", &self.target_surface_rotation),
            ("tracking_rotation", &self.tracking_rotation),
        ] {
            finite_all(name, value.as_slice())?;
        }
        positive("weight_orientation", self.weight_orientation)?;
        positive("weight_normal", self.weight_normal)?;
        finite_all("joint.target", &self.joint.target)?;
        for (name, weights) in [
            ("joint.approach", &self.joint.approach),
            ("joint.surface", &self.joint.surface),
        ] {
            for (i, w) in weights.iter().enumerate() {
                non_negative(&format!("{name}[{i}]"), *w)?;
            }
        }
        for mode in [Mode::Approach, Mode::Surface, Mode::Tracking] {
            at_least(
                &format!("kappa.{mode:?}"),
                self.kappa.get(mode),
                KAPPA_MIN,
                KAPPA_MIN_REASON,
            )?;
            positive(&format!("gain.{mode:?}"), self.gain.get(mode))?;
        }
        positive("epsilon_tracking", self.epsilon_tracking)?;
        Ok(())
    }
}

fn scene_error(field: &str, message: String) -> NavigationError {
    NavigationError::Scene {
        field: field.to_owned(),
        message,
    }
}

impl From<FieldError> for NavigationError {
    fn from(error: FieldError) -> Self {
        scene_error(&error.field, error.message)
    }
}

fn check_ellipsoid(field: &str, e: &EllipsoidShape) -> Result<(), NavigationError> {
    finite_all(&format!("{field}.center"), e.center.as_slice())?;
    finite_all(&format!("{field}.rotation"), e.rotation.as_slice())?;
    for a in e.axes.iter() {
        positive(&format!("{field}.axes"), *a)?;
    }
    Ok(())
}
