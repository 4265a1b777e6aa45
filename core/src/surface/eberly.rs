//! Exact closest point of an axis-aligned ellipsoid, after D. Eberly, "Distance from a Point to an Ellipse, an
//! Ellipsoid, or a Hyperellipsoid" (Geometric Tools, 2013): the reference distance of §IV-B's h in tests.
//!
//! By symmetry the problem is solved with the semi-axes sorted, e₀ ≥ e₁ ≥ e₂, and the point reflected into the
//! first octant, y ≥ 0. Off the coordinate planes the closest point is xᵢ = eᵢ²yᵢ/(t + eᵢ²) with t the unique root in
//! t > −e₂² of Σ (eᵢyᵢ/(t + eᵢ²))² − 1; in a scaled variable the root is bracketed and bisected until the midpoint
//! equals an end point, that is, to machine precision. A zero coordinate reduces the problem to an ellipse,
//! except for an inside point on the plane of the shortest axis near the centre, whose closest point leaves that
//! plane (the case `discr > 0` below).
//!
//! One change to Eberly's listing: he bisects on s = t/e₂², we on σ = s + 1 = (t + e₂²)/e₂². For an inside point
//! a hair off that plane (y₂ ~ 10⁻¹⁷, as rounding in Rᵀ(p − c) leaves it) the root is at σ ~ y₂, which s ≈ −1
//! cannot resolve (ulp(1) ≈ 10⁻¹⁶), so x₂ = y₂/σ came out wrong by a factor of order one; σ resolves it.

use nalgebra::Vector3;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::{ComplexField, RealField};

/// More than enough halvings to shrink any bracket of doubles to adjacent numbers (53 bits of mantissa and
/// 1074 binary orders of magnitude below 1); the loop ends far earlier, when the midpoint equals an end point.
const MAX_BISECTIONS: usize = 1200;

/// The closest point of the surface Σ (xᵢ/aᵢ)² = 1 to the local point `x` (any a > 0, any x).
pub(super) fn closest_point(a: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    // Sort the axes by decreasing length, and reflect the point into the first octant.
    let mut order = [0, 1, 2];
    // A stable insertion sort (what `sort_by` did; slices sort only with `std`): ties keep their order.
    for i in 1..3 {
        let mut k = i;
        while k > 0 && a[order[k]].total_cmp(&a[order[k - 1]]).is_gt() {
            order.swap(k, k - 1);
            k -= 1;
        }
    }
    let e = order.map(|i| a[i]);
    let y = order.map(|i| x[i].abs());
    let z = closest_point_sorted(e, y);
    let mut foot = Vector3::zeros();
    for (k, &i) in order.iter().enumerate() {
        // A zero coordinate whose closest point leaves the plane can take either sign: keep the point's own.
        foot[i] = z[k].copysign(x[i]);
    }
    foot
}

/// Eberly's `DistancePointEllipsoid` for e₀ ≥ e₁ ≥ e₂ > 0 and y ≥ 0: the closest point.
fn closest_point_sorted(e: [f64; 3], y: [f64; 3]) -> [f64; 3] {
    let [e0, e1, e2] = e;
    let [y0, y1, y2] = y;
    if y2 > 0.0 {
        if y1 > 0.0 {
            if y0 > 0.0 {
                let z = [y0 / e0, y1 / e1, y2 / e2];
                let g = z[0] * z[0] + z[1] * z[1] + z[2] * z[2] - 1.0;
                if g == 0.0 {
                    return y;
                }
                let r = [(e0 / e2) * (e0 / e2), (e1 / e2) * (e1 / e2), 1.0];
                let sigma = root(r, z, g);
                [
                    r[0] * y0 / (sigma + (r[0] - 1.0)),
                    r[1] * y1 / (sigma + (r[1] - 1.0)),
                    y2 / sigma,
                ]
            } else {
                let [x1, x2] = closest_point_ellipse([e1, e2], [y1, y2]);
                [0.0, x1, x2]
            }
        } else if y0 > 0.0 {
            let [x0, x2] = closest_point_ellipse([e0, e2], [y0, y2]);
            [x0, 0.0, x2]
        } else {
            [0.0, 0.0, e2]
        }
    } else {
        // y₂ = 0: for a point near the centre the closest point may lie off this plane, with t = −e₂².
        let (denom0, denom1) = (e0 * e0 - e2 * e2, e1 * e1 - e2 * e2);
        let (numer0, numer1) = (e0 * y0, e1 * y1);
        if numer0 < denom0 && numer1 < denom1 {
            let (xde0, xde1) = (numer0 / denom0, numer1 / denom1);
            let discr = 1.0 - xde0 * xde0 - xde1 * xde1;
            if discr > 0.0 {
                return [e0 * xde0, e1 * xde1, e2 * discr.sqrt()];
            }
        }
        let [x0, x1] = closest_point_ellipse([e0, e1], [y0, y1]);
        [x0, x1, 0.0]
    }
}

/// Eberly's `DistancePointEllipse` for e₀ ≥ e₁ > 0 and y ≥ 0: the closest point.
fn closest_point_ellipse(e: [f64; 2], y: [f64; 2]) -> [f64; 2] {
    let [e0, e1] = e;
    let [y0, y1] = y;
    if y1 > 0.0 {
        if y0 > 0.0 {
            let z = [y0 / e0, y1 / e1];
            let g = z[0] * z[0] + z[1] * z[1] - 1.0;
            if g == 0.0 {
                return y;
            }
            let r = [(e0 / e1) * (e0 / e1), 1.0];
            let sigma = root(r, z, g);
            [r[0] * y0 / (sigma + (r[0] - 1.0)), y1 / sigma]
        } else {
            [0.0, e1]
        }
    } else {
        // y₁ = 0: inside the evolute's cusp the closest point leaves the axis.
        let (numer0, denom0) = (e0 * y0, e0 * e0 - e1 * e1);
        if numer0 < denom0 {
            let xde0 = numer0 / denom0;
            [e0 * xde0, e1 * (1.0 - xde0 * xde0).sqrt()]
        } else {
            [e0, 0.0]
        }
    }
}

/// The root σ̄ > 0 of Σ (rᵢzᵢ/(σ − 1 + rᵢ))² − 1, with r_last = 1 and `g` its value at σ = 1 (Eberly's `GetRoot`
/// in σ = s + 1).
fn root<const N: usize>(r: [f64; N], z: [f64; N], g: f64) -> f64 {
    let n: [f64; N] = core::array::from_fn(|i| r[i] * z[i]);
    let shift = r.map(|ri| ri - 1.0);
    // At σ = z_last the last term alone is 1, so the function is ≥ 0 there; at the upper end it is ≤ 0.
    let upper = if g < 0.0 { 1.0 } else { robust_length(&n) };
    bisect(z[N - 1], upper, |sigma| {
        n.iter()
            .zip(shift)
            .map(|(ni, si)| (ni / (sigma + si)) * (ni / (sigma + si)))
            .sum::<f64>()
            - 1.0
    })
}

/// Bisection of a decreasing function on [s0, s1] (value ≥ 0 at s0, ≤ 0 at s1), until the midpoint is an end
/// point: on [0, 1] about 53 halvings, more (up to ~1100) when the root is tiny.
fn bisect(mut s0: f64, mut s1: f64, f: impl Fn(f64) -> f64) -> f64 {
    let mut s = 0.5 * (s0 + s1);
    for _ in 0..MAX_BISECTIONS {
        s = 0.5 * (s0 + s1);
        if s == s0 || s == s1 {
            break;
        }
        let g = f(s);
        if g > 0.0 {
            s0 = s;
        } else if g < 0.0 {
            s1 = s;
        } else {
            break;
        }
    }
    s
}

/// ‖v‖ without overflow or underflow of the squares.
fn robust_length(v: &[f64]) -> f64 {
    let scale = v.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    scale
        * v.iter()
            .map(|c| (c / scale) * (c / scale))
            .sum::<f64>()
            .sqrt()
}
