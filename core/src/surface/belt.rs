//! The belt zone of §IV-A, the distance h of §IV-B and the regions of §IV-A and §V-A.
//!
//! Everything is a threshold on h(p) = d(p) + δ + ε⊥, the signed distance measured from β: h = 0 on β,
//! h = δ on g′ (where the force is F^d), h = δ + ε⊥ on g, h = 2δ on γ. Writing the paper's sets with the offset
//! λ from g′, each (1 − λ)·g′ + λ·β or (1 − λ)·g′ + λ·γ, as thresholds on h, with their open and closed ends:
//!
//! | set | paper | h |
//! |---|---|---|
//! | belt, I ∪ E | | 0 ≤ h ≤ 2δ |
//! | I, internal belt | g′ to β, λ ∈ [0, 1] | 0 ≤ h ≤ δ |
//! | E, external belt | g′ to γ, λ ∈ (0, 1] | δ < h ≤ 2δ |
//! | δE, outer sliver | g′ to γ, λ ∈ (1 − ε_E, 1] | (2 − ε_E)δ < h ≤ 2δ |
//! | E′ | g to γ, λ ∈ [0, 1] | δ + ε⊥ ≤ h ≤ 2δ |
//! | I′ | g to β, λ ∈ [0, 1] | 0 ≤ h ≤ δ + ε⊥ |
//! | W_ext | (G⁺ ∖ ((E − δE) ∪ I)) | h > (2 − ε_E)δ |
//!
//! So g′ belongs to I (not E), the inner edge of δE to E − δE (mode Φ hands over to mode B there), and g to both
//! E′ and I′ (the paper's closed intervals; the dissipative term F_T of eq. (6) must pick one there). W_ext is
//! G⁺ = {h > δ + ε⊥} minus (E − δE) ∪ I; it equals {h > (2 − ε_E)δ} because ε_E ≤ 1 − ε⊥/δ is required, which
//! puts δE outside g. Without that, points of δE inside g would be in neither W_ext nor (E − δE) ∪ I, and so
//! in no mode. The partition into [`Region`]s refines all of these sets.

use super::{Ellipsoid, SurfaceError};
use core::f64::consts::PI;
use nalgebra::Vector3;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::{ComplexField, RealField};

/// Largest |h error| of the Newton h that [`BeltZone::new`] accepts in the belt, relative to δ: 10⁻⁶·δ, that is
/// 2·10⁻⁸ m for δ = 0.02 m, or 2·10⁻⁵ N of force at K_e = 10³ N/m.
pub const H_TOLERANCE: f64 = 1e-6;

/// The accuracy check of [`BeltZone::new`] samples g(s) + λN(s) at s₁ = kπ/16, s₂ = jπ/16 − π/2 (the vertices
/// of all three axes included, where the curvature is extreme) and at these fractions of the belt's depth below
/// g (−1) and height above it (+1): the error grows with depth.
const CHECK_LEVELS: [f64; 4] = [-1.0, -0.75, -0.5, 1.0];
const CHECK_STEPS: usize = 16;

/// The belt zone (§IV-A): its half-width δ, the penetration ε⊥ = F^d/K_e that gives the desired force, and the
/// relative width ε_E of its outer sliver δE (§V-A).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeltZone {
    delta: f64,
    eps_perp: f64,
    eps_e: f64,
}

/// Where a point is, as a partition of the h axis that refines every set of §IV-A and §V-A (see the module
/// documentation for the sets).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// h < 0: inside, deeper than β; below the belt.
    BelowBelt,
    /// 0 ≤ h ≤ δ: the internal belt I, between β and g′ (both included); also in I′.
    Internal,
    /// δ < h < δ + ε⊥: between g′ and g, in E and in I′ (empty when ε⊥ = 0).
    ExternalInside,
    /// δ + ε⊥ ≤ h ≤ (2 − ε_E)δ: between g (included) and the inner edge of δE (included); in E, E′ and
    /// E − δE.
    ExternalOutside,
    /// (2 − ε_E)δ < h ≤ 2δ: the outer sliver δE, up to γ (included); in E, E′ and W_ext.
    OuterSliver,
    /// h > 2δ: outside the belt, in W_ext.
    AboveBelt,
}

impl BeltZone {
    /// A belt of half-width `delta` (m) with penetration `eps_perp` (m) and outer-sliver fraction `eps_e`, on
    /// `surface`. Requires (§IV-A) 0 ≤ ε⊥ < δ and 0 < 2δ < ρ_m; 0 < ε_E ≤ 1 − ε⊥/δ (see the module
    /// documentation); and that the [`N_NEWTON`](super::N_NEWTON)-step h be within [`H_TOLERANCE`]·δ of the exact one over the
    /// belt, checked on points placed at known distance ([`BeltZone::sampled_h_error`]).
    pub fn new(
        surface: &Ellipsoid,
        delta: f64,
        eps_perp: f64,
        eps_e: f64,
    ) -> Result<Self, SurfaceError> {
        if !(delta.is_finite() && delta > 0.0) {
            return Err(SurfaceError::Delta(delta));
        }
        if !(0.0..delta).contains(&eps_perp) {
            return Err(SurfaceError::EpsPerp { eps_perp, delta });
        }
        let rho_m = surface.rho_m();
        if 2.0 * delta >= rho_m {
            return Err(SurfaceError::BeltTooWide {
                two_delta: 2.0 * delta,
                rho_m,
            });
        }
        let max = 1.0 - eps_perp / delta;
        if !(eps_e > 0.0 && eps_e <= max) {
            return Err(SurfaceError::EpsE { eps_e, max });
        }
        let zone = Self {
            delta,
            eps_perp,
            eps_e,
        };
        let error = zone.sampled_h_error(surface);
        let tolerance = H_TOLERANCE * delta;
        if error.is_nan() || error > tolerance {
            return Err(SurfaceError::HInaccurate {
                error,
                tolerance,
                depth_ratio: (delta + eps_perp) / rho_m,
            });
        }
        Ok(zone)
    }

    /// [`BeltZone::new`] with ε⊥ = K_e⁻¹·F^d (§IV-A) from the desired normal force `force` (N) and the surface's
    /// stiffness.
    pub fn from_force(
        surface: &Ellipsoid,
        delta: f64,
        force: f64,
        eps_e: f64,
    ) -> Result<Self, SurfaceError> {
        if !(force.is_finite() && force >= 0.0) {
            return Err(SurfaceError::Force(force));
        }
        Self::new(surface, delta, force / surface.stiffness(), eps_e)
    }

    /// Half-width δ (m).
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// Penetration ε⊥ = F^d/K_e (m).
    pub fn eps_perp(&self) -> f64 {
        self.eps_perp
    }

    /// Relative width ε_E of the outer sliver δE.
    pub fn eps_e(&self) -> f64 {
        self.eps_e
    }

    /// g′(s) = g(s) − ε⊥·N(s) (§IV-A): the surface where the end effector presses with F^d; h = δ on it.
    pub fn g_prime(&self, surface: &Ellipsoid, s1: f64, s2: f64) -> Vector3<f64> {
        surface.offset_point(s1, s2, -self.eps_perp)
    }

    /// β(s) = g(s) − (δ + ε⊥)·N(s) (§IV-A): the inner boundary of the belt; h = 0 on it.
    pub fn beta(&self, surface: &Ellipsoid, s1: f64, s2: f64) -> Vector3<f64> {
        surface.offset_point(s1, s2, -(self.delta + self.eps_perp))
    }

    /// γ(s) = g(s) + (δ − ε⊥)·N(s) (§IV-A): the outer boundary of the belt; h = 2δ on it.
    pub fn gamma(&self, surface: &Ellipsoid, s1: f64, s2: f64) -> Vector3<f64> {
        surface.offset_point(s1, s2, self.delta - self.eps_perp)
    }

    /// h(p) = d(p) + δ + ε⊥ (§IV-B, in γ_d of eq. (5) and in β⊥) with the Newton distance
    /// [`Ellipsoid::signed_distance`], the one the controllers use.
    pub fn h(&self, surface: &Ellipsoid, p: &Vector3<f64>) -> f64 {
        surface.signed_distance(p) + self.delta + self.eps_perp
    }

    /// h(p) (§IV-B) with the exact distance of [`Ellipsoid::foot_point`].
    pub fn h_exact(&self, surface: &Ellipsoid, p: &Vector3<f64>) -> f64 {
        surface.foot_point(p).signed_distance + self.delta + self.eps_perp
    }

    /// The largest |Newton d − λ| over points g(s) + λN(s) of this belt, whose distance is exactly λ (|λ| < ρ_m),
    /// on the grid described at `CHECK_LEVELS` (m).
    pub fn sampled_h_error(&self, surface: &Ellipsoid) -> f64 {
        let mut worst = 0.0_f64;
        for k in 0..2 * CHECK_STEPS {
            for j in 0..=CHECK_STEPS {
                let (s1, s2) = (
                    k as f64 * PI / CHECK_STEPS as f64,
                    j as f64 * PI / CHECK_STEPS as f64 - PI / 2.0,
                );
                for level in CHECK_LEVELS {
                    let lambda = if level < 0.0 {
                        level * (self.delta + self.eps_perp)
                    } else {
                        level * (self.delta - self.eps_perp)
                    };
                    let error = (surface.signed_distance(&surface.offset_point(s1, s2, lambda))
                        - lambda)
                        .abs();
                    // NaN propagates: f64::max would drop it.
                    worst = if error.is_nan() {
                        error
                    } else {
                        worst.max(error)
                    };
                }
            }
        }
        worst
    }

    /// The region of a point at distance `h` from β; `None` if h is NaN (every predicate below is then false).
    pub fn region(&self, h: f64) -> Option<Region> {
        if h.is_nan() {
            return None;
        }
        let delta = self.delta;
        let region = if h < 0.0 {
            Region::BelowBelt
        } else if h <= delta {
            Region::Internal
        } else if h < delta + self.eps_perp {
            Region::ExternalInside
        } else if h <= (2.0 - self.eps_e) * delta {
            Region::ExternalOutside
        } else if h <= 2.0 * delta {
            Region::OuterSliver
        } else {
            Region::AboveBelt
        };
        Some(region)
    }

    /// In the belt I ∪ E: 0 ≤ h ≤ 2δ (§IV-A; mode B of §V-A).
    pub fn in_belt(&self, h: f64) -> bool {
        (0.0..=2.0 * self.delta).contains(&h)
    }

    /// In the internal belt I, between β and g′: 0 ≤ h ≤ δ (§IV-A).
    pub fn in_internal(&self, h: f64) -> bool {
        (0.0..=self.delta).contains(&h)
    }

    /// In the external belt E, between g′ (excluded) and γ: δ < h ≤ 2δ (§IV-A).
    pub fn in_external(&self, h: f64) -> bool {
        h > self.delta && h <= 2.0 * self.delta
    }

    /// In the outer sliver δE, λ ∈ (1 − ε_E, 1]: (2 − ε_E)δ < h ≤ 2δ (§V-A).
    pub fn in_outer_sliver(&self, h: f64) -> bool {
        h > (2.0 - self.eps_e) * self.delta && h <= 2.0 * self.delta
    }

    /// In E′, between g and γ: δ + ε⊥ ≤ h ≤ 2δ (§V-A, where F_T = 0).
    pub fn in_e_prime(&self, h: f64) -> bool {
        (self.delta + self.eps_perp..=2.0 * self.delta).contains(&h)
    }

    /// In I′, between β and g: 0 ≤ h ≤ δ + ε⊥ (§V-A, where F_T is dissipative).
    pub fn in_i_prime(&self, h: f64) -> bool {
        (0.0..=self.delta + self.eps_perp).contains(&h)
    }

    /// In W_ext, outside g and not in (E − δE) ∪ I: h > (2 − ε_E)δ (§V-A, mode Φ).
    pub fn in_w_ext(&self, h: f64) -> bool {
        h > (2.0 - self.eps_e) * self.delta
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn region_of_nan_is_none() {
        let e = Ellipsoid::new(
            Vector3::zeros(),
            Vector3::new(0.5, 0.3, 0.2),
            Vector3::zeros(),
            1e3,
        )
        .unwrap();
        let zone = BeltZone::new(&e, 0.02, 5e-3, 0.5).unwrap();
        assert_eq!(zone.region(f64::NAN), None);
        assert!(!zone.in_belt(f64::NAN) && !zone.in_w_ext(f64::NAN) && !zone.in_i_prime(f64::NAN));
        assert_eq!(zone.region(f64::INFINITY), Some(Region::AboveBelt));
        assert_eq!(zone.region(f64::NEG_INFINITY), Some(Region::BelowBelt));
    }
}
