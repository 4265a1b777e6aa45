//! The tracking task's reference (paper §V-B, §VI): a curve (s₁(t), s₂(t)) in the surface's parameters,
//! lifted to g′ = g − ε⊥N, and the desired normal force F^d(t) that sets ε⊥(t) = F^d(t)/K_e.
//!
//! - The curve is a line in parameter space from the foot point of p_d2 to the foot point of the file's
//!   `to` point, or the parabola through the foot point of its `via` point too (at its middle), traversed
//!   with the quintic time law σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/T: it starts and stops at rest, with zero
//!   acceleration, so the reference is C² in time.
//! - p_d(t) = g(s(t)) − ε⊥(t)·N(s(t)), the point of g′ above s(t); ṗ_d and p̈_d by central differences with
//!   step [`DIFFERENCE_STEP`]: for this curve and time law the truncation error is ~H²·|p⃛_d| ≈ 10⁻¹⁰ m/s
//!   and the rounding error ~ulp(p)/H² ≈ 10⁻¹⁰ m/s², far below anything the controller feels, and the
//!   differences include the ε̇⊥·N term of a force ramp for free.
//!
//! Nothing here allocates: the controller samples the reference every control period.

use nalgebra::Vector3;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::{ComplexField, RealField};

use super::error::ConfigError;
use super::pacing::Slowdown;
use super::types::{BadRegion, ReferenceSample};
use crate::surface::Ellipsoid;

/// Step of the central differences for ṗ_d and p̈_d, s.
pub const DIFFERENCE_STEP: f64 = 1e-3;

/// Points a [`ForceProfile`] holds at most: the generated crate's capacity (robot file
/// `codegen.force_profile_capacity`).
pub const FORCE_PROFILE_CAPACITY: usize = surfnav_generated::FORCE_PROFILE_CAPACITY;

/// The desired normal force F^d over time (§IV-A): constant before tracking, then piecewise linear in the
/// time since tracking started, held at its last value. At most [`FORCE_PROFILE_CAPACITY`] points, in a
/// fixed array.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceProfile {
    /// F^d before tracking and at its start, N.
    desired: f64,
    /// (time since tracking started, s; F^d, N), strictly increasing times, the first at 0 s; the first
    /// `len` are used.
    points: [(f64, f64); FORCE_PROFILE_CAPACITY],
    len: usize,
}

impl ForceProfile {
    /// A constant F^d = `desired` (N).
    pub fn constant(desired: f64) -> Self {
        let mut points = [(0.0, 0.0); FORCE_PROFILE_CAPACITY];
        points[0] = (0.0, desired);
        ForceProfile {
            desired,
            points,
            len: 1,
        }
    }

    /// F^d = `desired` before tracking, then the piecewise-linear `points` (s since tracking started, N);
    /// (0, desired) is put first if the first point is later. Callers check that times increase strictly
    /// from ≥ 0 and that forces are finite and ≥ 0; more points than [`FORCE_PROFILE_CAPACITY`] (counting
    /// the one put first) are refused.
    pub fn piecewise(desired: f64, points: &[(f64, f64)]) -> Result<Self, ConfigError> {
        let mut profile = ForceProfile::constant(desired);
        let lead = usize::from(points.first().is_none_or(|p| p.0 > 0.0));
        let len = lead + points.len();
        if len > FORCE_PROFILE_CAPACITY {
            return Err(ConfigError::Capacity {
                what: "force-profile points",
                key: "force_profile_capacity",
                found: len,
                capacity: FORCE_PROFILE_CAPACITY,
            });
        }
        profile.points[lead..len].copy_from_slice(points);
        profile.len = len;
        Ok(profile)
    }

    /// F^d before tracking (the force of mode B), N.
    pub fn desired(&self) -> f64 {
        self.desired
    }

    /// The largest F^d of the profile, N (it sets the deepest ε⊥ the belt must allow).
    pub fn max(&self) -> f64 {
        self.points()
            .iter()
            .map(|p| p.1)
            .fold(self.desired, f64::max)
    }

    /// The profile's points (s since tracking started, N).
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points[..self.len]
    }

    /// F^d at `t` s after tracking started (N); t < 0 gives the first point's value.
    pub fn at(&self, t: f64) -> f64 {
        let points = self.points();
        let Some(&(_, first)) = points.first() else {
            return self.desired;
        };
        if t <= points[0].0 {
            return first;
        }
        for pair in points.windows(2) {
            let ((t0, f0), (t1, f1)) = (pair[0], pair[1]);
            if t <= t1 {
                return f0 + (f1 - f0) * (t - t0) / (t1 - t0);
            }
        }
        points[points.len() - 1].1
    }
}

/// A curve in the surface's parameters (s₁, s₂): a line, or the parabola through a middle point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterCurve {
    /// (s₁, s₂) at σ = 0.
    pub start: [f64; 2],
    /// (s₁, s₂) at σ = ½, if the curve bends.
    pub via: Option<[f64; 2]>,
    /// (s₁, s₂) at σ = 1.
    pub end: [f64; 2],
}

impl ParameterCurve {
    /// (s₁, s₂) at σ ∈ [0, 1].
    pub fn at(&self, sigma: f64) -> [f64; 2] {
        let (s0, s1) = (self.start, self.end);
        match self.via {
            None => [0, 1].map(|i| s0[i] + (s1[i] - s0[i]) * sigma),
            Some(v) => {
                // Lagrange basis on the nodes 0, ½, 1.
                let l0 = 2.0 * (sigma - 0.5) * (sigma - 1.0);
                let l1 = -4.0 * sigma * (sigma - 1.0);
                let l2 = 2.0 * sigma * (sigma - 0.5);
                [0, 1].map(|i| s0[i] * l0 + v[i] * l1 + s1[i] * l2)
            }
        }
    }
}

/// The parameters (s₁, s₂) of the exact foot point of `p` on `surface` (g of eq. (2): s₁ the longitude about
/// the local z axis, s₂ the latitude), with s₁ taken within π of `near` (so a curve does not go the long way
/// round).
pub fn surface_parameters(surface: &Ellipsoid, p: &Vector3<f64>, near: f64) -> [f64; 2] {
    let foot = surface.to_local(&surface.foot_point(p).point);
    let a = surface.semi_axes();
    let s2 = (foot.z / a.z).clamp(-1.0, 1.0).asin();
    let s1 = (foot.y / a.y).atan2(foot.x / a.x);
    let turns = ((near - s1) / core::f64::consts::TAU).round();
    [s1 + turns * core::f64::consts::TAU, s2]
}

/// The quintic time law σ(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ = t/T clamped to [0, 1].
fn time_law(t: f64, duration: f64) -> f64 {
    let tau = (t / duration).clamp(0.0, 1.0);
    tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
}

/// The tracking reference of one run, in the frame of its `surface` (the robot's base frame at run time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trajectory {
    surface: Ellipsoid,
    curve: ParameterCurve,
    duration: f64,
    force: ForceProfile,
    slowdown: Option<Slowdown>,
}

impl Trajectory {
    /// The reference along `curve` on `surface` over `duration` s (> 0), pressing with `force`.
    pub fn new(
        surface: Ellipsoid,
        curve: ParameterCurve,
        duration: f64,
        force: ForceProfile,
    ) -> Self {
        Trajectory {
            surface,
            curve,
            duration,
            force,
            slowdown: None,
        }
    }

    /// The same reference, paced near bad regions by `slowdown` (`None`: the time law alone).
    #[must_use]
    pub fn with_slowdown(self, slowdown: Option<Slowdown>) -> Self {
        Trajectory { slowdown, ..self }
    }

    /// How the reference slows near bad regions, if it does.
    pub fn slowdown(&self) -> Option<&Slowdown> {
        self.slowdown.as_ref()
    }

    /// An upper bound on the time the paced reference takes to its end among `regions`, s: ∫₀^T dτ/σ
    /// (`crate::control` pacing), σ taken at the slower end of each of 2000 steps; the time law's duration
    /// without a slowdown.
    pub fn paced_duration(&self, regions: &[BadRegion]) -> f64 {
        let Some(slowdown) = &self.slowdown else {
            return self.duration;
        };
        const STEPS: usize = 2000;
        let sigma = |k: usize| {
            let p = self.position(self.duration * k as f64 / STEPS as f64);
            let d = regions
                .iter()
                .map(|b| b.distance(&p))
                .fold(f64::INFINITY, f64::min);
            slowdown.rate(d).0
        };
        let dt = self.duration / STEPS as f64;
        let mut before = sigma(0);
        (1..=STEPS)
            .map(|k| {
                let after = sigma(k);
                let slower = before.min(after);
                before = after;
                dt / slower
            })
            .sum()
    }

    /// Time from start to stop, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// The curve in parameter space.
    pub fn curve(&self) -> &ParameterCurve {
        &self.curve
    }

    /// The desired force profile.
    pub fn force(&self) -> &ForceProfile {
        &self.force
    }

    /// p_d at `t` s after tracking started: the point of g′ = g − ε⊥(t)N above s(σ(t)).
    pub fn position(&self, t: f64) -> Vector3<f64> {
        let [s1, s2] = self.curve.at(time_law(t, self.duration));
        let eps_perp = self.force.at(t) / self.surface.stiffness();
        self.surface.offset_point(s1, s2, -eps_perp)
    }

    /// p_d, ṗ_d, p̈_d (central differences, module documentation) and F^d at `t` s after tracking started.
    pub fn sample(&self, t: f64) -> ReferenceSample {
        let h = DIFFERENCE_STEP;
        let (before, now, after) = (self.position(t - h), self.position(t), self.position(t + h));
        ReferenceSample {
            position: now,
            velocity: (after - before) / (2.0 * h),
            acceleration: (after - 2.0 * now + before) / (h * h),
            force: self.force.at(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn paper_surface() -> Ellipsoid {
        Ellipsoid::new(
            Vector3::zeros(),
            Vector3::new(0.5, 0.3, 0.2),
            Vector3::zeros(),
            1e3,
        )
        .unwrap()
    }

    #[test]
    fn force_profile_interpolates_and_holds() {
        let f = ForceProfile::piecewise(5.0, &[(2.0, 7.0), (4.0, 7.0), (6.0, 4.0)]).unwrap();
        assert_eq!(f.at(-1.0), 5.0);
        assert_eq!(f.at(0.0), 5.0);
        assert_relative_eq!(f.at(1.0), 6.0);
        assert_relative_eq!(f.at(3.0), 7.0);
        assert_relative_eq!(f.at(5.0), 5.5);
        assert_eq!(f.at(100.0), 4.0);
        assert_eq!(f.max(), 7.0);
        assert_eq!(ForceProfile::constant(5.0).at(3.0), 5.0);
        assert_eq!(f.points().len(), 4);
        // The capacity holds, the lead point (0, F^d) included; one more is refused, naming it.
        let full: Vec<(f64, f64)> = (1..FORCE_PROFILE_CAPACITY)
            .map(|k| (k as f64, 5.0))
            .collect();
        assert_eq!(
            ForceProfile::piecewise(5.0, &full).unwrap().points().len(),
            FORCE_PROFILE_CAPACITY
        );
        let over: Vec<(f64, f64)> = (1..=FORCE_PROFILE_CAPACITY)
            .map(|k| (k as f64, 5.0))
            .collect();
        let error = ForceProfile::piecewise(5.0, &over).unwrap_err().to_string();
        assert!(
            error.contains("force-profile points") && error.contains("force_profile_capacity"),
            "{error}"
        );
    }

    #[test]
    fn reference_lies_on_g_prime_and_differences_match_the_time_law() {
        let e = paper_surface();
        let curve = ParameterCurve {
            start: [-0.8, -0.75],
            via: Some([-1.5, -0.9]),
            end: [-2.6, -0.7],
        };
        let tr = Trajectory::new(e, curve, 10.0, ForceProfile::constant(5.0));
        for k in 0..=20 {
            let t = k as f64 * 0.5;
            let s = tr.sample(t);
            // On g′: exactly ε⊥ = 5 mm inside g.
            assert_relative_eq!(
                e.foot_point(&s.position).signed_distance,
                -5e-3,
                epsilon = 1e-12
            );
            // Against a much finer difference.
            let h = 1e-5;
            let v = (tr.position(t + h) - tr.position(t - h)) / (2.0 * h);
            assert!(
                (s.velocity - v).norm() < 1e-8,
                "t = {t}: {} vs {v}",
                s.velocity
            );
        }
        // At rest at both ends.
        assert!(tr.sample(0.0).velocity.norm() < 1e-6);
        assert!(tr.sample(10.0).velocity.norm() < 1e-6);
        assert_eq!(tr.sample(12.0).velocity, Vector3::zeros());
    }

    #[test]
    fn parameters_of_a_surface_point_round_trip() {
        let e = paper_surface();
        let p = e.point(-2.4, -0.7);
        let [s1, s2] = surface_parameters(&e, &p, -2.0);
        assert_relative_eq!(s1, -2.4, epsilon = 1e-12);
        assert_relative_eq!(s2, -0.7, epsilon = 1e-12);
        // Unwrapped towards `near`.
        let [s1, _] = surface_parameters(&e, &e.point(3.0, 0.1), -3.0);
        assert_relative_eq!(s1, 3.0 - core::f64::consts::TAU, epsilon = 1e-12);
    }
}
