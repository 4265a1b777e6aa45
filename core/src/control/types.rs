//! The values the controller is configured with that are not numbers of the parameter vector: targets,
//! bad regions, mode B's convergence test and what counts as a valid measurement. All in the robot's base
//! frame.

#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::{ComplexField, RealField};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::ParamLayout;

/// A joint-space vector of a robot of `NQ` joints (q, q̇, τ).
pub type JointVector<const NQ: usize> = SVector<f64, NQ>;
/// A joint-space matrix of a robot of `NQ` joints (B(q), ∂F_T/∂q̇).
pub type JointMatrix<const NQ: usize> = SMatrix<f64, NQ, NQ>;

/// A pose to reach: position (m) and orientation (rotation matrix), in the robot's base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// End-effector position, m.
    pub position: Vector3<f64>,
    /// End-effector orientation, local → base.
    pub rotation: Matrix3<f64>,
}

/// A bad region on the surface (paper §III, §VI): a ball the end effector must stay out of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BadRegion {
    /// Centre, base frame, m.
    pub centre: Vector3<f64>,
    /// Radius, m.
    pub radius: f64,
}

impl BadRegion {
    /// The distance of `p` (base frame) to the ball, m: negative inside it.
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        (p - self.centre).norm() - self.radius
    }
}

/// The active bad regions of a parameter vector of layout `L` (their centres and radii, as the
/// navigation functions read them): the one place they are kept.
pub fn bad_regions<L: ParamLayout>(params: &[f64]) -> impl Iterator<Item = BadRegion> + '_ {
    (0..L::BAD_REGION.slots).filter_map(move |k| {
        let field = |f| &params[L::BAD_REGION.field(k, f)];
        (field(L::BAD_REGION_ACTIVE)[0] != 0.0).then(|| BadRegion {
            centre: Vector3::from_column_slice(field(L::BAD_REGION_CENTER)),
            radius: field(L::BAD_REGION_RADIUS)[0],
        })
    })
}

/// When mode B has converged, and the saddle-point test's ε₀ (Remark 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// ‖p − p_d2‖ bound, m.
    pub position: f64,
    /// Rotation angle between R and R_d2 bound, rad.
    pub orientation: f64,
    /// |measured normal force − F^d| bound, N.
    pub force: f64,
    /// How long both must hold, s.
    pub hold: f64,
    /// ε₀ of Remark 1: ε₁ = ½·min(ε₀, ‖∇φ_tr(q₀, t₀)‖).
    pub saddle_eps0: f64,
}

/// What the controller takes for a valid measurement (a scenario's `[sensors]`, checked by the std crate's scenario layer).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensors<const NQ: usize> {
    /// Lower joint limits minus the margin, rad.
    pub q_min: [f64; NQ],
    /// Upper joint limits plus the margin, rad.
    pub q_max: [f64; NQ],
    /// Largest valid |q̇_i|: qd_factor·qd_max_i, rad/s.
    pub qd_max: [f64; NQ],
    /// Largest valid ‖f‖ of the wrench's force, N.
    pub force_range: f64,
    /// Largest valid ‖m‖ of the wrench's moment, N·m.
    pub moment_range: f64,
    /// Time constant of the first-order low-pass through which mode B's convergence test reads the
    /// position error, the orientation error and the normal force, s (0: the raw values, every period).
    pub convergence_filter: f64,
}

impl<const NQ: usize> Sensors<NQ> {
    /// Whether the measured angle `q` (rad) of joint `i` (0-based) is within its widened limits (NaN is
    /// not).
    pub fn q_joint_valid(&self, i: usize, q: f64) -> bool {
        q >= self.q_min[i] && q <= self.q_max[i]
    }

    /// Whether the measured rate `qd` (rad/s) of joint `i` (0-based) is within its valid range (NaN is not).
    pub fn qd_joint_valid(&self, i: usize, qd: f64) -> bool {
        qd.abs() <= self.qd_max[i]
    }

    /// Whether every measured joint angle is within its widened limits.
    pub fn q_valid(&self, q: &SVector<f64, NQ>) -> bool {
        (0..NQ).all(|i| self.q_joint_valid(i, q[i]))
    }

    /// Whether every measured joint rate is within its valid range.
    pub fn qd_valid(&self, qd: &SVector<f64, NQ>) -> bool {
        (0..NQ).all(|i| self.qd_joint_valid(i, qd[i]))
    }

    /// Whether the measured wrench [force; moment] is within the sensor's range (NaN is not).
    pub fn wrench_valid(&self, wrench: &SVector<f64, 6>) -> bool {
        let (f, m) = (wrench.fixed_rows::<3>(0), wrench.fixed_rows::<3>(3));
        f.norm() <= self.force_range && m.norm() <= self.moment_range
    }
}

/// The rotation angle between two rotations, rad: the angle of R_aᵀR_b, from its trace (clamped against
/// rounding), in [0, π].
pub fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let cos = ((a.transpose() * b).trace() - 1.0) / 2.0;
    cos.clamp(-1.0, 1.0).acos()
}

/// The reference at one time: p_d, ṗ_d, p̈_d, and F^d.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceSample {
    /// p_d(t), m.
    pub position: Vector3<f64>,
    /// ṗ_d(t), m/s.
    pub velocity: Vector3<f64>,
    /// p̈_d(t), m/s².
    pub acceleration: Vector3<f64>,
    /// F^d(t), N.
    pub force: f64,
}
