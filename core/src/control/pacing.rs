//! Pacing the tracking reference near bad regions (docs/navigation.md, "Pacing near bad regions"): the
//! reference's clock τ runs at a rate σ ∈ [σ_min, 1] that falls as the reference nears a bad region's
//! ball, so that the end effector, which the region's factor stops at the ball, is not left behind by a
//! reference running on through it, then sent chasing it round the ball. Away from every bad region σ = 1:
//! the user's time law.
//!
//! With d the reference's distance to the nearest ball and x = clamp(d/d₀, 0, 1):
//!
//! ```text
//! σ(d) = σ_min + (1 − σ_min)·x²(3 − 2x),   τ̇ = σ,
//! ṗ_d = σ p′(τ),   p̈_d = σ² p″(τ) + σ̇ p′(τ),   σ̇ = σ′(d)·(∇d · ṗ_d),
//! ```
//!
//! p′, p″ the trajectory's derivatives in its own time. σ is C¹ in d, so p̈_d stays bounded.

use nalgebra::Vector3;

use super::types::{BadRegion, ReferenceSample};

/// `tracking.slow_near_bad_regions`: the reference's speed factor σ_min inside a bad region's ball, and the
/// distance d₀ from the ball at which it is back to full speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slowdown {
    /// σ_min ∈ (0, 1].
    pub speed: f64,
    /// d₀ > 0, m.
    pub within: f64,
}

impl Slowdown {
    /// σ(d) and σ′(d) at distance `d` (m) from the nearest ball (negative inside it).
    pub fn rate(&self, d: f64) -> (f64, f64) {
        let x = (d / self.within).clamp(0.0, 1.0);
        let span = 1.0 - self.speed;
        (
            self.speed + span * x * x * (3.0 - 2.0 * x),
            span * 6.0 * x * (1.0 - x) / self.within,
        )
    }

    /// σ at a reference position `p`, and the nearest ball's distance gradient ∇d (zero without a region).
    fn rate_at(
        &self,
        p: &Vector3<f64>,
        regions: impl Iterator<Item = BadRegion>,
    ) -> (f64, f64, Vector3<f64>) {
        let nearest = regions
            .map(|b| {
                let r = p - b.centre;
                (r.norm() - b.radius, r)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match nearest {
            Some((d, r)) => {
                let (sigma, slope) = self.rate(d);
                let n = r.norm();
                (sigma, slope, if n > 0.0 { r / n } else { Vector3::zeros() })
            }
            None => (1.0, 0.0, Vector3::zeros()),
        }
    }
}

/// The reference's clock: how much of the elapsed tracking time the slowdown has taken so far.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ReferenceClock {
    /// ∫(1 − σ) dt so far, s.
    lost: f64,
    /// The tracking time of the last call, s.
    last: Option<f64>,
    /// σ of the last call.
    sigma: f64,
}

impl ReferenceClock {
    pub(crate) const fn new() -> Self {
        ReferenceClock {
            lost: 0.0,
            last: None,
            sigma: 1.0,
        }
    }

    /// τ for tracking time `t` (s since tracking started, time in the safe torque excluded): the last
    /// period's σ held over the step since the last call.
    pub(crate) fn advance(&mut self, t: f64) -> f64 {
        if let Some(last) = self.last {
            self.lost += (1.0 - self.sigma) * (t - last).max(0.0);
        }
        self.last = Some(t);
        t - self.lost
    }

    /// τ at tracking time `t` without moving the clock.
    pub(crate) fn time(&self, t: f64) -> f64 {
        t - self.lost
    }

    /// `sample` (taken at τ in the trajectory's own time) as the paced reference: σ from its position,
    /// ṗ_d and p̈_d by the chain rule (module documentation). σ is kept for the next [`Self::advance`].
    pub(crate) fn pace(
        &mut self,
        slowdown: &Slowdown,
        sample: ReferenceSample,
        regions: impl Iterator<Item = BadRegion>,
    ) -> ReferenceSample {
        let (sigma, slope, normal) = slowdown.rate_at(&sample.position, regions);
        self.sigma = sigma;
        let velocity = sample.velocity * sigma;
        let sigma_dot = slope * normal.dot(&velocity);
        ReferenceSample {
            velocity,
            acceleration: sample.acceleration * (sigma * sigma) + sample.velocity * sigma_dot,
            ..sample
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{ForceProfile, ParameterCurve, Trajectory};
    use crate::surface::Ellipsoid;

    /// A 10 s reference on the paper's ellipsoid, slowed to 0.2 within 3 cm of a ball of 2 cm on its path.
    fn paced() -> (Trajectory, [BadRegion; 1]) {
        let surface = Ellipsoid::new(
            Vector3::zeros(),
            Vector3::new(0.5, 0.3, 0.2),
            Vector3::zeros(),
            1e3,
        )
        .unwrap();
        let curve = ParameterCurve {
            start: [-0.8, -0.75],
            via: None,
            end: [-2.6, -0.7],
        };
        let slowdown = Slowdown {
            speed: 0.2,
            within: 0.03,
        };
        let tr = Trajectory::new(surface, curve, 10.0, ForceProfile::constant(5.0))
            .with_slowdown(Some(slowdown));
        let region = BadRegion {
            centre: tr.position(5.0),
            radius: 0.02,
        };
        (tr, [region])
    }

    #[test]
    fn the_paced_reference_is_differentiated_right_and_takes_its_paced_duration() {
        let (tr, regions) = paced();
        let slowdown = *tr.slowdown().unwrap();
        let dt = 1e-4;
        let mut clock = ReferenceClock::new();
        let mut samples = Vec::new();
        let mut t = 0.0;
        while clock.time(t) < tr.duration() {
            let sample = tr.sample(clock.advance(t));
            samples.push(clock.pace(&slowdown, sample, regions.iter().copied()));
            t += dt;
        }
        // ṗ_d and p̈_d against central differences of the paced positions: O(dt) from the σ held over a
        // step (halving dt halves both).
        let mut worst = (0.0f64, 0.0f64);
        for w in samples.windows(3) {
            let v = (w[2].position - w[0].position) / (2.0 * dt);
            let a = (w[2].position - 2.0 * w[1].position + w[0].position) / (dt * dt);
            worst.0 = worst.0.max((v - w[1].velocity).norm());
            worst.1 = worst.1.max((a - w[1].acceleration).norm());
        }
        assert!(worst.0 < 4e-5 && worst.1 < 1e-3, "{worst:?}");
        // The reference slowed: the clock took longer than the time law, within the bound.
        let bound = tr.paced_duration(&regions);
        assert!(
            t > tr.duration() + 1.0 && t <= bound + dt && t > 0.995 * bound,
            "{t} vs {bound}"
        );
    }

    #[test]
    fn the_rate_is_smooth_and_bounded() {
        let s = Slowdown {
            speed: 0.2,
            within: 0.05,
        };
        assert_eq!(s.rate(-0.01), (0.2, 0.0));
        assert_eq!(s.rate(0.0), (0.2, 0.0));
        assert_eq!(s.rate(0.05), (1.0, 0.0));
        assert_eq!(s.rate(1.0), (1.0, 0.0));
        // σ′ against central differences inside (0, d₀).
        for d in [0.005, 0.02, 0.031, 0.049] {
            let h = 1e-7;
            let fd = (s.rate(d + h).0 - s.rate(d - h).0) / (2.0 * h);
            assert!(
                (fd - s.rate(d).1).abs() < 1e-6,
                "{d}: {fd} vs {}",
                s.rate(d).1
            );
        }
    }

    #[test]
    fn the_clock_loses_what_the_slowdown_takes() {
        let mut clock = ReferenceClock::new();
        assert_eq!(clock.advance(0.0), 0.0);
        clock.sigma = 0.25;
        // 1 s at σ = 0.25: the reference moves 0.25 s.
        assert!((clock.advance(1.0) - 0.25).abs() < 1e-15);
        clock.sigma = 1.0;
        assert!((clock.advance(2.0) - 1.25).abs() < 1e-15);
        assert!((clock.time(3.0) - 2.25).abs() < 1e-15);
    }
}
