//! The surface of interest and the distance h that the navigation functions stand on (paper §II, §IV-A,
//! §IV-B: Surface, h(p), Regions).
//!
//! The surface is an ellipsoid with centre c, semi-axes a = (a₁, a₂, a₃) > 0 and orientation R (roll-pitch-yaw,
//! R = Rz(yaw)·Ry(pitch)·Rx(roll)); a point p has local coordinates x = Rᵀ(p − c). It is described three ways:
//! implicitly, F(x) = Σ (xᵢ/aᵢ)² − 1 (negative inside, the paper's G⁻); parametrically, eq. (2),
//! g(s₁, s₂) = c + R·(a₁ cos s₁ cos s₂, a₂ sin s₁ cos s₂, a₃ sin s₂); and by its signed distance d(p),
//! positive outside.
//!
//! The signed distance is computed two ways:
//! - [`Ellipsoid::foot_point`]: exact, by Eberly's robust bisection (submodule `eberly`), for reference, tests
//!   and the plant;
//! - [`Ellipsoid::signed_distance`]: what the controllers use, a fixed number ([`N_NEWTON`]) of unrolled Newton
//!   steps on the foot-point equation. It is smooth (no branch, no |·|), and `codegen/model/surface.py` builds
//!   the very same expression in CasADi for code generation; the two must be kept in step.
//!
//! [`BeltZone`] adds the belt of §IV-A (δ, ε⊥, ε_E), the distance h = d + δ + ε⊥ of §IV-B and the regions of
//! §IV-A/§V-A ([`Region`]).

mod belt;
mod distance;
mod eberly;

pub use belt::{BeltZone, H_TOLERANCE, Region};
// For the plant's contact (the std crate), which has already computed the local coordinates and F(0).
pub use distance::exact_distance_local;
pub use distance::{MAX_NEWTON, SurfaceDistance, exact_distance};

use core::ops::{Add, Div, Mul, Sub};

#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::{ComplexField, RealField};
use nalgebra::{Matrix3, Rotation3, Vector3};

/// Number of unrolled Newton steps in [`Ellipsoid::signed_distance`]: `N_NEWTON` of
/// `codegen/model/surface.py`, through the generated crate (one source for the model and the runtime).
///
/// The smallest count that meets |h error| < 10⁻⁹·δ over the whole belt of the paper's scenario (§VI, with our
/// δ = 0.02 m): measured over the belt, 3 steps leave 2·10⁻⁴·δ, 4 steps 8·10⁻⁹·δ, 5 steps 10⁻¹⁴·δ (rounding).
/// The slow part is the first step from t = 0 for inside points, which overshoots far to the left of the root.
pub const N_NEWTON: usize = surfnav_generated::N_NEWTON;

/// Safeguard of the Newton iteration: every iterate is kept at t ≥ −`NEWTON_FLOOR`·a_min².
///
/// F(t) has poles at t = −aᵢ² and is convex and decreasing only for t > −a_min². From t = 0 the first Newton
/// step of an inside point overshoots to the left of the root; for a shallow belt it stays well inside
/// (≥ −0.34·a_min² in the paper's belt, where the floor never binds), but for a near-spherical surface or a deep
/// belt ((δ + ε⊥)/ρ_m ≳ 0.5) it jumps past the pole and the iteration is lost (for a sphere at half-radius
/// depth, t₁ = −1.5·a²). With the floor, every iterate after the first lies left of the root in the convex
/// branch, so the iteration climbs monotonically to it. The root of any belt point is ≥ −((δ + ε⊥)/ρ_m)·a_min²
/// (|foot/a²| ≥ 1/a_max), so the floor only cuts off roots of belt points if (δ + ε⊥)/ρ_m ≥ 0.9, which the
/// accuracy check of [`BeltZone::new`] refuses. A hard max is enough: where it does not bind it changes nothing,
/// not even derivatives.
pub const NEWTON_FLOOR: f64 = surfnav_generated::NEWTON_FLOOR;

/// A tiny isotropic term in the final ratio of [`Ellipsoid::signed_distance`], so that the centre, where the
/// ratio is 0/0, gets d = −NEWTON_FLOOR·a_min (deep inside) instead of NaN. At 10⁻²⁰⁰ it changes nothing at any
/// point farther than ~10⁻¹⁰⁰ m from the centre.
pub const CENTRE_REGULARISER: f64 = surfnav_generated::CENTRE_REGULARISER;

/// Why a surface or a belt was refused. Each message is one line and names the offending field.
/// (Its messages need `std`; without it, `Debug`.)
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "std", derive(thiserror::Error))]
pub enum SurfaceError {
    /// The centre has a non-finite coordinate.
    #[cfg_attr(feature = "std", error("surface centre must be finite, got {0:?}"))]
    Centre([f64; 3]),
    /// A semi-axis is not positive and finite.
    #[cfg_attr(
        feature = "std",
        error("surface semi_axes must be positive and finite, got {0:?}")
    )]
    SemiAxes([f64; 3]),
    /// An orientation angle is not finite.
    #[cfg_attr(
        feature = "std",
        error("surface rpy (roll, pitch, yaw) must be finite, got {0:?}")
    )]
    Rpy([f64; 3]),
    /// The stiffness K_e is not positive and finite.
    #[cfg_attr(
        feature = "std",
        error("surface stiffness K_e must be positive and finite, got {0} N/m")
    )]
    Stiffness(f64),
    /// δ is not positive and finite.
    #[cfg_attr(
        feature = "std",
        error("belt delta must be positive and finite, got {0} m")
    )]
    Delta(f64),
    /// ε⊥ is outside [0, δ).
    #[cfg_attr(
        feature = "std",
        error("belt eps_perp must satisfy 0 <= eps_perp < delta = {delta} m, got {eps_perp} m")
    )]
    EpsPerp {
        /// The offending ε⊥ (m).
        eps_perp: f64,
        /// δ (m).
        delta: f64,
    },
    /// The desired force F^d is not non-negative and finite.
    #[cfg_attr(
        feature = "std",
        error("desired force must be non-negative and finite, got {0} N")
    )]
    Force(f64),
    /// 2δ ≥ ρ_m: the offset surfaces would fold over (§II, §IV-A).
    #[cfg_attr(
        feature = "std",
        error(
            "belt delta too large: 2*delta = {two_delta} m must be below rho_m = {rho_m} m (the surface's smallest principal radius of curvature, a_min^2/a_max)"
        )
    )]
    BeltTooWide {
        /// 2δ (m).
        two_delta: f64,
        /// ρ_m (m).
        rho_m: f64,
    },
    /// ε_E is outside (0, 1 − ε⊥/δ].
    #[cfg_attr(
        feature = "std",
        error(
            "belt eps_e must satisfy 0 < eps_e <= 1 - eps_perp/delta = {max} (so that the outer sliver lies outside the surface), got {eps_e}"
        )
    )]
    EpsE {
        /// The offending ε_E.
        eps_e: f64,
        /// 1 − ε⊥/δ.
        max: f64,
    },
    /// The Newton h is not accurate enough in this belt.
    #[cfg_attr(
        feature = "std",
        error(
            "belt delta, eps_perp too deep for the {N_NEWTON}-step Newton h: error {error:.3e} m exceeds {tolerance:.3e} m ({H_TOLERANCE}*delta) at depth (delta+eps_perp)/rho_m = {depth_ratio:.3}; make the belt shallower or raise N_NEWTON in src/surface.rs and codegen/model/surface.py"
        )
    )]
    HInaccurate {
        /// Largest sampled |h error| (m).
        error: f64,
        /// H_TOLERANCE·δ (m).
        tolerance: f64,
        /// (δ + ε⊥)/ρ_m.
        depth_ratio: f64,
    },
}

/// The ellipsoidal surface of interest (§II, §VI): centre, semi-axes, orientation and stiffness K_e.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    centre: Vector3<f64>,
    semi_axes: Vector3<f64>,
    rpy: Vector3<f64>,
    rotation: Matrix3<f64>,
    stiffness: f64,
}

/// The exact closest point of the surface to a point p, and the signed distance to it (positive outside).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootPoint {
    /// The closest point of the surface, world frame (m).
    pub point: Vector3<f64>,
    /// ±|p − point|, positive outside the surface (m).
    pub signed_distance: f64,
}

impl Ellipsoid {
    /// An ellipsoid with centre `centre` (m), semi-axes `semi_axes` (m) along its local x, y, z axes, orientation
    /// `rpy` = (roll, pitch, yaw) (rad, R = Rz(yaw)·Ry(pitch)·Rx(roll)) and stiffness K_e = `stiffness` (N/m),
    /// the spring of §IV-A.
    pub fn new(
        centre: Vector3<f64>,
        semi_axes: Vector3<f64>,
        rpy: Vector3<f64>,
        stiffness: f64,
    ) -> Result<Self, SurfaceError> {
        if !centre.iter().all(|c| c.is_finite()) {
            return Err(SurfaceError::Centre(centre.into()));
        }
        if !semi_axes.iter().all(|a| a.is_finite() && *a > 0.0) {
            return Err(SurfaceError::SemiAxes(semi_axes.into()));
        }
        if !rpy.iter().all(|r| r.is_finite()) {
            return Err(SurfaceError::Rpy(rpy.into()));
        }
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(SurfaceError::Stiffness(stiffness));
        }
        let rotation = *Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z).matrix();
        Ok(Self {
            centre,
            semi_axes,
            rpy,
            rotation,
            stiffness,
        })
    }

    /// Centre c (m).
    pub fn centre(&self) -> Vector3<f64> {
        self.centre
    }

    /// Semi-axes a (m).
    pub fn semi_axes(&self) -> Vector3<f64> {
        self.semi_axes
    }

    /// Orientation as (roll, pitch, yaw) (rad).
    pub fn rpy(&self) -> Vector3<f64> {
        self.rpy
    }

    /// Orientation R = Rz(yaw)·Ry(pitch)·Rx(roll): its columns are the local axes in the world frame.
    pub fn rotation(&self) -> Matrix3<f64> {
        self.rotation
    }

    /// Stiffness K_e (N/m), §IV-A.
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// The same surface with stiffness `stiffness` (N/m, positive and finite): the plant's, when it differs
    /// from the K_e the controller believes (`[disturbances.contact] stiffness_scale`).
    pub fn with_stiffness(&self, stiffness: f64) -> Result<Self, SurfaceError> {
        if !(stiffness.is_finite() && stiffness > 0.0) {
            return Err(SurfaceError::Stiffness(stiffness));
        }
        Ok(Self { stiffness, ..*self })
    }

    /// Local coordinates x = Rᵀ(p − c).
    pub fn to_local(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation.tr_mul(&(p - self.centre))
    }

    /// The implicit function F(x) = Σ (xᵢ/aᵢ)² − 1 at p: negative inside (G⁻), zero on ∂g, positive outside (G⁺)
    /// (§II).
    pub fn implicit(&self, p: &Vector3<f64>) -> f64 {
        self.to_local(p)
            .component_div(&self.semi_axes)
            .norm_squared()
            - 1.0
    }

    /// The parametrisation g(s₁, s₂) of eq. (2): c + R·(a₁ cos s₁ cos s₂, a₂ sin s₁ cos s₂, a₃ sin s₂), with s₁ the
    /// longitude about the local z axis and s₂ ∈ [−π/2, π/2] the latitude.
    pub fn point(&self, s1: f64, s2: f64) -> Vector3<f64> {
        let ((sin1, cos1), (sin2, cos2)) = (s1.sin_cos(), s2.sin_cos());
        let a = self.semi_axes;
        self.centre + self.rotation * Vector3::new(a.x * cos1 * cos2, a.y * sin1 * cos2, a.z * sin2)
    }

    /// The tangent vectors [g_s₁, g_s₂] = [∂g/∂s₁, ∂g/∂s₂] of §II (world frame). g_s₁ vanishes at the poles
    /// s₂ = ±π/2, where the parametrisation is singular.
    pub fn tangents(&self, s1: f64, s2: f64) -> [Vector3<f64>; 2] {
        let ((sin1, cos1), (sin2, cos2)) = (s1.sin_cos(), s2.sin_cos());
        let a = self.semi_axes;
        [
            self.rotation * Vector3::new(-a.x * sin1 * cos2, a.y * cos1 * cos2, 0.0),
            self.rotation * Vector3::new(-a.x * cos1 * sin2, -a.y * sin1 * sin2, a.z * cos2),
        ]
    }

    /// The unit outward normal N(s₁, s₂) at g(s₁, s₂) (§II, eq. (3)).
    ///
    /// Computed as the normalised gradient of F at g(s), R·(cos s₁ cos s₂/a₁, sin s₁ cos s₂/a₂, sin s₂/a₃)
    /// normalised, because the paper's g_s₁ × g_s₂ = a₁a₂a₃ cos s₂ · (that gradient direction, unnormalised):
    /// the cross product is outward only for cos s₂ > 0, and vanishes at the poles. For |s₂| < π/2 the two agree.
    pub fn normal(&self, s1: f64, s2: f64) -> Vector3<f64> {
        let ((sin1, cos1), (sin2, cos2)) = (s1.sin_cos(), s2.sin_cos());
        let a = self.semi_axes;
        self.rotation * Vector3::new(cos1 * cos2 / a.x, sin1 * cos2 / a.y, sin2 / a.z).normalize()
    }

    /// The unit outward normal of the level set of F through p: R·(x/a²)/‖x/a²‖ (§II). On the surface it is
    /// N; off it, it is not the direction to the foot point. `None` at the centre, where the gradient vanishes.
    pub fn normal_at(&self, p: &Vector3<f64>) -> Option<Vector3<f64>> {
        let a = self.semi_axes;
        let gradient = self.to_local(p).component_div(&a.component_mul(&a));
        gradient.try_normalize(0.0).map(|n| self.rotation * n)
    }

    /// The offset surface g(s) + λ·N(s) (§IV-A): λ = −ε⊥ gives g′, λ = −(δ + ε⊥) gives β, λ = δ − ε⊥ gives γ
    /// (see [`BeltZone::g_prime`], [`BeltZone::beta`], [`BeltZone::gamma`]). For −ρ_m < λ its points are at signed
    /// distance exactly λ from the surface, with foot point g(s).
    pub fn offset_point(&self, s1: f64, s2: f64, lambda: f64) -> Vector3<f64> {
        self.point(s1, s2) + lambda * self.normal(s1, s2)
    }

    /// ρ_m, the smallest principal radius of curvature (§II: the offset a(s) = g + ρN of eq. (3) is bijective for
    /// 0 < ρ < ρ_m). For an ellipsoid it is a_min²/a_max, reached at the ends of the longest axis, in the plane of
    /// the shortest one.
    pub fn rho_m(&self) -> f64 {
        let a = self.semi_axes;
        a.min() * a.min() / a.max()
    }

    /// The exact closest point and signed distance (positive outside), by Eberly's robust bisection ("Distance
    /// from a Point to an Ellipse, an Ellipsoid, or a Hyperellipsoid"), to machine precision, for every p,
    /// inside points and points on symmetry planes included. The reference for [`Ellipsoid::signed_distance`].
    pub fn foot_point(&self, p: &Vector3<f64>) -> FootPoint {
        let x = self.to_local(p);
        let foot = eberly::closest_point(&self.semi_axes, &x);
        let distance = (x - foot).norm();
        let implicit = self.implicit(p);
        let signed_distance = if implicit > 0.0 {
            distance
        } else if implicit < 0.0 {
            -distance
        } else {
            0.0
        };
        FootPoint {
            point: self.centre + self.rotation * foot,
            signed_distance,
        }
    }

    /// The signed distance d(p) (positive outside) that the controllers use, smooth and identical to
    /// `signed_distance` in `codegen/model/surface.py` (§IV-B: h = d + δ + ε⊥).
    ///
    /// The foot point of x is y = a²x/(t + a²) (componentwise) where t is the root of
    /// F(t) = Σ (aᵢxᵢ/(t + aᵢ²))² − 1 in t > −a_min² (the Lagrange multiplier of the closest-point problem), and
    /// then x − y = t·x/(t + a²). From t₀ = 0, [`N_NEWTON`] Newton steps t ← t − F(t)/F′(t), with
    /// F′(t) = −2 Σ aᵢ²xᵢ²/(t + aᵢ²)³, each kept at t ≥ −[`NEWTON_FLOOR`]·a_min². F is convex and decreasing
    /// there, so from the left of the root (every outside point; every inside point after its first step,
    /// which overshoots) the iterates climb monotonically to it.
    ///
    /// d = t·‖x/(t + a²)‖ / ‖a∘x/(t + a²)‖: the numerator is the usual t·sqrt(Σ xᵢ²/(t + aᵢ²)²) (smooth across
    /// d = 0, unlike sign·|p − foot|) and the denominator is 1 at the root, so in the belt nothing changes. Off
    /// the root it keeps |d| ≥ |t|/a_max, so a point the floor has stopped short of its root (deep inside)
    /// still reads as deeper than NEWTON_FLOOR·ρ_m, never as "on the surface" (the unnormalised form tends to 0
    /// at the centre); with [`CENTRE_REGULARISER`] it is finite at the centre too.
    ///
    /// Accuracy: in a belt accepted by [`BeltZone::new`], within [`H_TOLERANCE`]·δ (10⁻¹⁴·δ in the paper's).
    /// Off the belt it is not accurate (far outside, 5 steps from t = 0 have not converged, and d is
    /// underestimated), but it has the right sign everywhere and, in the tests, puts every sampled point in the
    /// same [`Region`] as the exact distance does.
    pub fn signed_distance(&self, p: &Vector3<f64>) -> f64 {
        newton_foot(&self.semi_axes.into(), self.to_local(p).into()).distance
    }
}

/// The scalar of [`newton_foot`]: `f64` (and, in the tests, num-dual's second-order dual numbers).
pub trait NewtonScalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
{
    /// The real part.
    fn real(&self) -> f64;
    /// The constant `x` (derivative parts 0).
    fn constant(x: f64) -> Self;
    /// √self.
    fn root(self) -> Self;
}

impl NewtonScalar for f64 {
    fn real(&self) -> f64 {
        *self
    }
    fn constant(x: f64) -> Self {
        x
    }
    fn root(self) -> Self {
        libm::sqrt(self)
    }
}

/// num-dual's second-order dual numbers (feature `num-dual`, for tests only): the derivatives of the unrolled
/// iteration, which the navigator's tests compare with its closed forms.
#[cfg(feature = "num-dual")]
impl<const N: usize> NewtonScalar for num_dual::Dual2Vec<f64, nalgebra::Const<N>> {
    fn real(&self) -> f64 {
        self.re
    }
    fn constant(x: f64) -> Self {
        Self::from(x)
    }
    fn root(self) -> Self {
        num_dual::DualNum::sqrt(&self)
    }
}

/// The result of [`newton_foot`]: the final Newton iterate and the signed distance it gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonFoot<T> {
    /// The last iterate t of the foot-point parameter: the foot point is y = a²x/(t + a²) (componentwise).
    pub parameter: T,
    /// The signed distance d (m), positive outside: [`Ellipsoid::signed_distance`].
    pub distance: T,
}

/// [`Ellipsoid::signed_distance`] of the local point `x` = Rᵀ(p − c) of an ellipsoid with semi-axes `a`, and
/// its final Newton iterate, for any scalar: `f64` (bit-identical to the method, which calls it) or a
/// forward-mode dual number of num-dual, whose derivative parts are then the derivatives of the unrolled
/// iteration (the navigation functions take them in closed form instead, from the iterate; its tests compare
/// the two).
///
/// The floor t ≥ −[`NEWTON_FLOOR`]·a_min² is a branch on the real part: the iterate where it does not bind, the
/// constant floor (derivative 0) where it does. That is f64::max for `f64` (NaN and −∞ steps included: both
/// give the floor) and CasADi's fmax, derivative included, almost everywhere.
pub fn newton_foot<T: NewtonScalar>(a: &[f64; 3], x: [T; 3]) -> NewtonFoot<T> {
    // Operation for operation as in `codegen/model/surface.py`.
    let a2 = a.map(|a_i| a_i * a_i);
    let a_min2 = a2[0].min(a2[1]).min(a2[2]);
    let ax = [x[0] * a[0], x[1] * a[1], x[2] * a[2]];
    let floor = -NEWTON_FLOOR * a_min2;
    let mut t = T::constant(0.0);
    for _ in 0..N_NEWTON {
        // With qᵢ = t + aᵢ² and uᵢ = aᵢxᵢ/qᵢ: F = Σuᵢ² − 1 and −F′/2 = Σuᵢ²/qᵢ.
        let q = a2.map(|a2_i| t + a2_i);
        let u = [ax[0] / q[0], ax[1] / q[1], ax[2] / q[2]];
        let u2 = u.map(|u_i| u_i * u_i);
        let f = u2[0] + u2[1] + u2[2] - 1.0;
        let half_slope = u2[0] / q[0] + u2[1] / q[1] + u2[2] / q[2];
        let step = t + f / (half_slope * 2.0);
        // `>=` is false for a NaN step (at the centre F′ = 0 and the step is −∞ or NaN): the floor, as f64::max.
        t = if step.real() >= floor {
            step
        } else {
            T::constant(floor)
        };
    }
    let q = a2.map(|a2_i| t + a2_i);
    let v = [x[0] / q[0], x[1] / q[1], x[2] / q[2]];
    let w = [v[0] * a[0], v[1] * a[1], v[2] * a[2]];
    let v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    NewtonFoot {
        parameter: t,
        distance: t * ((v2 + CENTRE_REGULARISER) / (w2 + a_min2 * CENTRE_REGULARISER)).root(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn paper() -> Ellipsoid {
        Ellipsoid::new(
            Vector3::zeros(),
            Vector3::new(0.5, 0.3, 0.2),
            Vector3::zeros(),
            1e3,
        )
        .unwrap()
    }

    #[test]
    fn rotation_is_rz_ry_rx() {
        let rpy = Vector3::new(0.3, -0.5, 1.2);
        let e = Ellipsoid::new(Vector3::zeros(), Vector3::new(0.5, 0.3, 0.2), rpy, 1e3).unwrap();
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), rpy.z)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), rpy.y)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), rpy.x);
        assert_relative_eq!(e.rotation(), *r.matrix(), epsilon = 1e-15);
    }

    #[test]
    fn paper_rho_m_and_centre() {
        let e = paper();
        assert_relative_eq!(e.rho_m(), 0.08, epsilon = 1e-17);
        // The centre: the Newton iteration is stopped by the floor, the regulariser makes the ratio 1/a_min².
        let d = e.signed_distance(&Vector3::zeros());
        assert_relative_eq!(d, -NEWTON_FLOOR * 0.2, epsilon = 1e-15);
        assert_eq!(e.normal_at(&Vector3::zeros()), None);
        assert_relative_eq!(
            e.foot_point(&Vector3::zeros()).signed_distance,
            -0.2,
            epsilon = 1e-15
        );
    }

    #[test]
    fn validation() {
        let z = Vector3::zeros();
        let a = Vector3::new(0.5, 0.3, 0.2);
        let err = |c, a, r, k| Ellipsoid::new(c, a, r, k).unwrap_err().to_string();
        assert!(err(Vector3::new(f64::NAN, 0.0, 0.0), a, z, 1e3).contains("centre"));
        assert!(err(z, Vector3::new(0.5, 0.0, 0.2), z, 1e3).contains("semi_axes"));
        assert!(err(z, Vector3::new(0.5, f64::INFINITY, 0.2), z, 1e3).contains("semi_axes"));
        assert!(err(z, a, Vector3::new(0.0, f64::NAN, 0.0), 1e3).contains("rpy"));
        assert!(err(z, a, z, -1.0).contains("stiffness"));
        assert!(err(z, a, z, f64::INFINITY).contains("stiffness"));
    }
}
