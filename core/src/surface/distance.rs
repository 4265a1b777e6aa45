//! The exact signed distance of a point to an ellipsoid and the outward normal at its foot point, fast: the
//! plant's contact spring and the collision monitor both need it at every physics step.
//!
//! In local coordinates x (semi-axes a), the foot point is y = a²∘x/(t + a²) with t the root in t > −a_min²
//! of F(t) = Σ (aᵢxᵢ/(t + aᵢ²))² − 1, the Lagrange multiplier of the closest-point problem; then x − y = t·v
//! with v = x/(t + a²) = y/a², which is along the outward normal at y, so d = t·‖v‖ and N = R·v/‖v‖. F is
//! convex and decreasing on t > −a_min², so Newton's method started from its first step from t = 0 (the
//! first-order estimate t₁ = F(0)/(2‖x/a²‖²), which lies left of the root for every point, inside or out)
//! climbs monotonically and quadratically to the unique root; it stops when the step is at rounding level, so
//! the result is exact to rounding. The same equation, solved to convergence, is Eberly's; the test
//! `exact_distance_equals_eberly` compares the two (2·10⁻¹⁶ m).
//!
//! On the paper's surface (ρ_m = 8 cm) an inside point takes 2–4 iterations up to 1 cm deep (the force
//! task's 5 mm included), 4–5 at 2 cm, 5–9 at 6 cm; outside points within a few centimetres, as many. That is
//! about 60 ns, against 550 ns for Eberly's bisection. A point so deep that t₁ jumps past the pole −a_min²
//! (from about ρ_m deep), or that has not converged in [`MAX_NEWTON`] iterations (near the centre, on the
//! plane of the shortest axis inside its evolute, or far outside), goes to Eberly's robust bisection
//! ([`Ellipsoid::foot_point`]), exact everywhere.

use nalgebra::Vector3;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::{ComplexField, RealField};

use super::Ellipsoid;

/// Newton iterations before [`exact_distance`] gives up and calls Eberly's bisection. A penetration of
/// 0.75·ρ_m converges in at most 9 (module documentation); the limit only matters for degenerate or far
/// points.
pub const MAX_NEWTON: usize = 16;

/// A point's exact signed distance to an ellipsoid and the outward normal at its foot point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceDistance {
    /// d, m: positive outside, negative inside.
    pub signed_distance: f64,
    /// Outward unit normal at the foot point (base frame).
    pub normal: Vector3<f64>,
}

/// The exact signed distance of `p` (base frame, m) to `surface` and the normal at its foot point (module
/// documentation). A non-finite `p` gives a NaN distance.
pub fn exact_distance(surface: &Ellipsoid, p: &Vector3<f64>) -> SurfaceDistance {
    let x = surface.to_local(p);
    let implicit = x.component_div(&surface.semi_axes()).norm_squared() - 1.0;
    exact_distance_local(surface, &x, implicit)
}

/// [`exact_distance`] for the local coordinates `x` of a point where the implicit function F(0) is
/// `implicit`.
pub fn exact_distance_local(
    surface: &Ellipsoid,
    x: &Vector3<f64>,
    implicit: f64,
) -> SurfaceDistance {
    newton(surface, x, implicit).unwrap_or_else(|| {
        let p = surface.centre() + surface.rotation() * x;
        let foot = surface.foot_point(&p);
        // Eberly's foot point is on the surface, never at the centre, so its normal exists; a NaN input
        // leaves the normal NaN too.
        let normal = surface
            .normal_at(&foot.point)
            .unwrap_or_else(|| Vector3::repeat(f64::NAN));
        SurfaceDistance {
            signed_distance: foot.signed_distance,
            normal,
        }
    })
}

/// Newton on F(t) from its first-order estimate; `None` if it leaves the convex branch t > −a_min² or does
/// not converge in [`MAX_NEWTON`] iterations.
fn newton(surface: &Ellipsoid, x: &Vector3<f64>, implicit: f64) -> Option<SurfaceDistance> {
    let a = surface.semi_axes();
    let a2 = a.component_mul(&a);
    let ax = a.component_mul(x);
    let pole = -a2.min();
    // The first Newton step from t = 0, where −F′(0)/2 = ‖x/a²‖².
    let mut t = implicit / (2.0 * x.component_div(&a2).norm_squared());
    for _ in 0..MAX_NEWTON {
        if t <= pole || t.is_nan() {
            return None;
        }
        // With qᵢ = t + aᵢ², uᵢ = aᵢxᵢ/qᵢ: F = Σuᵢ² − 1 and −F′/2 = Σuᵢ²/qᵢ (three reciprocals, one
        // division).
        let inverse = a2.add_scalar(t).map(|q| 1.0 / q);
        let u = ax.component_mul(&inverse);
        let u2 = u.component_mul(&u);
        let f = u2.sum() - 1.0;
        let step = f / (2.0 * u2.dot(&inverse));
        t += step;
        // Rounding leaves steps of about ε·(t + a²) at the root; a step below a few of them moves d by ~ε·a.
        if step.abs() <= 4.0 * f64::EPSILON * (a2.max() + t.abs()) {
            let v = x.component_div(&a2.add_scalar(t));
            let norm = v.norm();
            return Some(SurfaceDistance {
                signed_distance: t * norm,
                normal: surface.rotation() * (v / norm),
            });
        }
    }
    None
}
