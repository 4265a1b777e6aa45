//! Force feedback within the belt (docs/navigation.md, "Force feedback"): the penetration target ε⊥, which
//! the paper fixes at F^d/K_e, becomes a state adapted from the measured normal force, so that the force
//! holds when K_e is not the surface's true stiffness or the position loop leaves a normal offset.
//!
//! ε⊥ = F^d/K̂ + Δε, with Δε̇ = k_F (F^d − f_n)/K̂ while the end effector is in contact (I′, or a
//! measured f_n above a fraction of F^d) and a fresh wrench is read, and ε⊥ kept within [ε_min, ε_max]:
//! at a bound Δε stops (anti-windup by clamping the state). K̂ is the contact stiffness fitted to f_n
//! against the penetration the kinematics give (K_e before the first reading; the controller feeds the
//! fit in mode B only, where f_n is the surface's reaction to the depth alone). Its depth F^d/K̂ puts g′
//! where the fitted surface gives F^d from the first readings on, and the integral only trims what the
//! fit and the position loop leave: a surface two decades stiffer than believed asks for a hundredth of
//! F^d/K_e, and an integral alone would press at F^d/K_e — a hundred times F^d — for as long as it took
//! to get there. Dividing the
//! integral by K̂ keeps its rate k_F on a surface of any stiffness: dividing by the believed K_e, a
//! surface s times as stiff made it s·k_F, past the position loop's bandwidth at s = 4. ε_min < 0 is
//! allowed: g′ then lies outside g, where the position loop's own inward offset presses (on a surface
//! of 10⁵ N/m, a 25 µm offset is 2.5 N).
//! Out of contact (in modes B and tracking, a fresh wrench read) a lifted g′ (Δε < 0) sinks back towards
//! F^d/K̂ at the rate of f_n = 0, and no further: after an overshoot lifts the end effector off, the
//! loop would otherwise stay frozen with g′ outside g, and the end effector at rest in the air.
//! g′, the belt, p_d2 and the tracking reference move with ε⊥ along the normal; the navigation functions,
//! the modes and their switching are the paper's for every frozen ε⊥.

/// What the force sensor says this period, for the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Reading {
    /// In contact (I′, or by the force itself), with a fresh wrench: the measured normal force f_n, N.
    Contact(f64),
    /// In mode B or tracking out of contact, with a fresh wrench: f_n = 0.
    Free,
    /// No fresh wrench, or in mode Φ: the loop holds.
    Hold,
}

/// Time constant of the contact-stiffness estimate, s: slower than the position loop's normal response
/// (tens of ms), so that a transient of the penetration does not move the loop's gain, and fast next to a
/// mode's duration.
const STIFFNESS_TIME_CONSTANT_S: f64 = 0.1;
/// The estimate reads only forces above this fraction of F^d: near first contact f_n/penetration is all
/// noise and damping. The delay's prediction takes a force below it for no contact (sensor noise).
pub(crate) const STIFFNESS_MIN_FORCE_FRACTION: f64 = 0.2;
/// The estimate stays within this factor of the believed K_e either way: a wild reading must not make
/// the loop stall or jump, yet a believed K_e is often a guess off by two decades (a stiffness the user
/// never measured, a simulator's default contact).
const STIFFNESS_RANGE: f64 = 1000.0;

/// The force loop's bounds, its state Δε and its estimate of the contact stiffness (its gain k_F is the
/// caller's, per mode).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ForceLoop {
    /// ε⊥'s bounds [ε_min, ε_max], m.
    min_depth: f64,
    max_depth: f64,
    /// Δε, m.
    offset: f64,
    /// The last ε⊥ − F^d/K_e, m: how far the loop has moved g′ from the paper's.
    shift: f64,
    /// Exponentially weighted Σ f_n·d and Σ d² of the contact stiffness's least-squares fit (f_n = K d,
    /// d the penetration); both 0 until the first reading.
    force_depth: f64,
    depth_squared: f64,
}

impl ForceLoop {
    /// A loop with `min_depth` ≤ ε⊥ ≤ `max_depth` (m), at Δε = 0.
    pub(crate) fn new(min_depth: f64, max_depth: f64) -> Self {
        ForceLoop {
            min_depth,
            max_depth,
            offset: 0.0,
            shift: 0.0,
            force_depth: 0.0,
            depth_squared: 0.0,
        }
    }

    /// K̂, the contact stiffness the loop divides by (N/m): the least-squares fit of f_n = K d over the
    /// readings of the last ~0.1 s, within [K_e/8, 8K_e] of the believed `stiffness`; `stiffness` itself
    /// before any reading.
    pub(crate) fn stiffness(&self, stiffness: f64) -> f64 {
        if self.depth_squared > 0.0 {
            (self.force_depth / self.depth_squared)
                .clamp(stiffness / STIFFNESS_RANGE, stiffness * STIFFNESS_RANGE)
        } else {
            stiffness
        }
    }

    /// One period's reading for K̂: the measured normal force `f_n` (N) at penetration `depth` (m, the end
    /// effector's depth inside g from the kinematics), for F^d = `desired` (N). Readings of little force or
    /// no depth are skipped.
    pub(crate) fn observe(&mut self, f_n: f64, depth: f64, desired: f64, dt: f64) {
        if !(f_n.is_finite() && depth.is_finite())
            || f_n < STIFFNESS_MIN_FORCE_FRACTION * desired
            || depth <= 0.0
        {
            return;
        }
        let w = (dt / STIFFNESS_TIME_CONSTANT_S).min(1.0);
        self.force_depth += w * (f_n * depth - self.force_depth);
        self.depth_squared += w * (depth * depth - self.depth_squared);
    }

    /// ε⊥ of this period for F^d = `desired` (N) on a surface believed of stiffness `stiffness` (N/m), after
    /// one step of `dt` s of the integral with gain `gain` (k_F, 1/s) on `reading`; and whether Δε moved.
    /// The integral divides by K̂ (`Self::stiffness`), so that its rate is k_F on any surface.
    pub(crate) fn depth(
        &mut self,
        desired: f64,
        stiffness: f64,
        reading: Reading,
        gain: f64,
        dt: f64,
    ) -> (f64, bool) {
        let fitted = self.stiffness(stiffness);
        let nominal = desired / fitted;
        let before = (self.offset, self.shift);
        if gain > 0.0 {
            match reading {
                Reading::Contact(f_n) if f_n.is_finite() => {
                    self.offset += dt * gain * (desired - f_n) / fitted;
                }
                // Only back towards F^d/K̂: out of contact the loop must not wind up.
                Reading::Free if self.offset < 0.0 => {
                    self.offset = (self.offset + dt * gain * desired / fitted).min(0.0);
                }
                _ => {}
            }
        }
        // Anti-windup: the state itself stays where ε⊥ is within its bounds.
        self.offset = self
            .offset
            .clamp(self.min_depth - nominal, self.max_depth - nominal);
        let depth = nominal + self.offset;
        self.shift = depth - desired / stiffness;
        (depth, (self.offset, self.shift) != before)
    }

    /// ε⊥ − F^d/K_e at the last [`Self::depth`], m: how far g′ is moved inwards from the paper's (by
    /// the fit and the integral).
    pub(crate) fn shift(&self) -> f64 {
        self.shift
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_fits_the_true_stiffness_and_sets_the_loops_rate() {
        // A plant 4× as stiff as believed: K̂ = 4K_e from readings at the loop's first ε⊥ = F^d/K_e
        // (f_n = 4F^d there), and ε⊥ = F^d/K̂ at once.
        let (k_e, desired, dt, gain) = (1e5, 5.0, 1e-3, 20.0);
        let mut force = ForceLoop::new(-0.005, 0.015);
        assert_eq!(force.stiffness(k_e), k_e);
        let mut eps = force.depth(desired, k_e, Reading::Hold, gain, dt).0;
        assert_eq!(eps, desired / k_e);
        for _ in 0..1000 {
            force.observe(4.0 * k_e * eps, eps, desired, dt);
        }
        assert!((force.stiffness(k_e) / (4.0 * k_e) - 1.0).abs() < 1e-12);
        eps = force.depth(desired, k_e, Reading::Hold, gain, dt).0;
        assert!((eps - desired / (4.0 * k_e)).abs() < 1e-15, "{eps}");
        assert!((force.shift() - (eps - desired / k_e)).abs() < 1e-18);
        // A position loop that stops 10 µm short of ε⊥: the integral trims the force error at the rate
        // k_F (not 4k_F) per second.
        let short = 1e-5;
        let error = |eps: f64| 4.0 * k_e * (eps - short) - desired;
        let before = error(eps);
        for _ in 0..50 {
            let f_n = 4.0 * k_e * (eps - short);
            force.observe(f_n, eps - short, desired, dt);
            eps = force.depth(desired, k_e, Reading::Contact(f_n), gain, dt).0;
        }
        // 50 ms at k_F = 20 1/s: e^(−1) of the error, to the first-order step's rounding.
        let ratio = error(eps) / before;
        assert!((ratio - (1.0 - gain * dt).powi(50)).abs() < 1e-9, "{ratio}");
        // Readings of little force or none, or no depth, leave it; a wild one is clamped to 1000K_e.
        let k = force.stiffness(k_e);
        force.observe(0.1 * desired, 1e-6, desired, dt);
        force.observe(desired, 0.0, desired, dt);
        force.observe(f64::NAN, 1e-5, desired, dt);
        assert_eq!(force.stiffness(k_e), k);
        for _ in 0..10_000 {
            force.observe(1e3, 1e-6, desired, dt);
        }
        assert_eq!(force.stiffness(k_e), STIFFNESS_RANGE * k_e);
    }

    #[test]
    fn the_integral_finds_the_true_stiffness_and_stops_at_its_bounds() {
        // A surface twice as stiff as believed, the end effector exactly at ε⊥ (a perfect position loop):
        // f_n = 2 K_e ε⊥ converges to F^d, ε⊥ to F^d/(2 K_e).
        let (k_e, desired, dt) = (1e4, 5.0, 1e-3);
        let mut force = ForceLoop::new(-0.001, 0.01);
        let gain = 5.0;
        let mut eps = desired / k_e;
        for _ in 0..5000 {
            eps = force
                .depth(desired, k_e, Reading::Contact(2.0 * k_e * eps), gain, dt)
                .0;
        }
        assert!(
            (2.0 * k_e * eps - desired).abs() < 1e-6,
            "{}",
            2.0 * k_e * eps
        );
        assert!((force.shift() + desired / (2.0 * k_e)).abs() < 1e-9);
        // No contact force at all: ε⊥ deepens to its bound and stays there.
        for _ in 0..100_000 {
            eps = force.depth(desired, k_e, Reading::Contact(0.0), gain, dt).0;
        }
        assert_eq!(eps, 0.01);
        // Far too much force: ε⊥ stops at its lower bound, and leaves it at once when the force falls.
        for _ in 0..100_000 {
            eps = force.depth(desired, k_e, Reading::Contact(1e3), gain, dt).0;
        }
        assert!((eps + 0.001).abs() < 1e-15, "{eps}");
        let (eps, moved) = force.depth(desired, k_e, Reading::Contact(0.0), gain, dt);
        assert!(eps > -0.001 && moved);
        // Without a reading, or off, nothing moves.
        let before = force.shift();
        assert!(!force.depth(desired, k_e, Reading::Hold, gain, dt).1);
        assert_eq!(force.shift(), before);
        // Lifted off (Δε < 0) and out of contact: g′ sinks back to F^d/K_e and stops there.
        let mut lifted = ForceLoop::new(-0.001, 0.01);
        for _ in 0..100_000 {
            lifted.depth(desired, k_e, Reading::Contact(1e3), gain, dt);
        }
        assert!(lifted.shift() < 0.0);
        let mut steps = 0;
        while lifted.depth(desired, k_e, Reading::Free, gain, dt).1 {
            steps += 1;
        }
        assert_eq!(lifted.shift(), 0.0);
        // (ε_min − F^d/K_e) / (k_F F^d/K_e dt) = 1.5 mm / 2.5 µm: 600 periods.
        assert!((599..=601).contains(&steps), "{steps}");
        assert!(!lifted.depth(desired, k_e, Reading::Free, gain, dt).1);
        let mut off = ForceLoop::new(-0.001, 0.01);
        assert_eq!(
            off.depth(desired, k_e, Reading::Contact(0.0), 0.0, dt),
            (desired / k_e, false)
        );
    }
}
