//! What the navigator's functions return: one struct per generated function, and the diagnostics.

use nalgebra::{SVector, Vector3};

use super::NQ;
use crate::navigation::Pair;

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

/// The singularity measures of the robot's `[singularities]` table at a configuration (docs/singularities.md;
/// the PUMA's in the comments), the u of the singularity factors being s_w², s_e², s_s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularityMeasures {
    /// s_w² = ‖a_i × a_j‖² (‖z₃ × z₅‖² = sin²q₅ for the PUMA).
    pub wrist_squared: f64,
    /// s̃_w = (a_i × a_j)·a_k, ±s_w, the wrist's sign for the singularity cell ((z₃ × z₅)·z₄ for the PUMA).
    pub wrist: f64,
    /// s_e = ((o_b − o_a) × (o_c − o_b))·a_k / L (m; ((o₂ − o₁) × (o₄ − o₂))·z₁/‖o₂ − o₁‖ for the PUMA).
    pub elbow: f64,
    /// s_s = (a_i × a_j)·(o_p − o_i) (m; (z₀ × z₁)·(o₄ − o₀) for the PUMA).
    pub shoulder: f64,
}

/// One proximity factor's argument u at a configuration
/// ([`Navigator::proximity_arguments`](super::Navigator::proximity_arguments)): positive clear, 0 on
/// contact; for the pair the collision monitor names the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProximityArgument {
    /// The robot part and what it is kept away from.
    pub pair: Pair,
    /// u of docs/navigation.md ("Proximity factors").
    pub u: f64,
}
