//! Transit planning (issue 29, item 2, the planner only): a joint-space path from a start q(0) to a
//! hand-over configuration, clear of the scene by a margin along every edge, found by OpenRR's dual
//! RRT-Connect (crate `rrt`), then shortcut. The navigation functions cannot leave a singularity cell; a
//! joint-space path may cross singular configurations, which are harmless there.
//!
//! The scene enters as a clearance function c(q) (the collision monitor's smallest exact clearance, m) with
//! a Lipschitz bound: |c(q + Δ) − c(q)| ≤ Σᵢ Lᵢ·|Δᵢ| ([`Lipschitz`]). Every edge is checked with it, so the
//! check is sound between samples, not only at them:
//! - a tree edge, at most `extend` rad long (Euclidean), joins two nodes with c ≥ margin + ‖L‖₂·extend/2:
//!   every point of it is within extend/2 of one of them, so within ‖L‖₂·extend/2 of its clearance
//!   (Cauchy–Schwarz), so ≥ margin; the edges at the start and the goal (which need only the margin) are
//!   proven by bisection, as every edge of the result is again;
//! - a shortcut edge [a, b] by bisection ([`segment_clear`]): at its midpoint m with half-length h,
//!   c(m) − Σᵢ Lᵢ|hᵢ| ≥ margin clears the whole edge; otherwise each half is checked, down to
//!   [`MIN_SEGMENT`], where the edge is refused.
//!
//! The samples come from a seeded PCG stream: a plan is a function of the scene, the start, the goal and
//! the seed. Its cost is bounded by the sample budget.

use nalgebra::SVector;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::cell::RefCell;

/// Joint-space configurations of the planner.
pub type Q<const N: usize> = SVector<f64, N>;

/// Shortest edge the bisection splits, rad (‖·‖∞): below it an edge not proven clear is refused.
pub const MIN_SEGMENT: f64 = 1e-4;

/// Lᵢ of the clearance function, m/rad per joint: |c(q + Δ) − c(q)| ≤ Σᵢ Lᵢ·|Δᵢ| for all q, Δ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lipschitz<const N: usize>(pub [f64; N]);

impl<const N: usize> Lipschitz<N> {
    /// Σᵢ Lᵢ·|Δᵢ|: the most the clearance can change over Δ.
    pub fn bound(&self, delta: &Q<N>) -> f64 {
        self.0
            .iter()
            .zip(delta.iter())
            .map(|(l, d)| l * d.abs())
            .sum()
    }

    /// ‖L‖₂: the most it can change per rad of Euclidean joint motion.
    pub fn norm(&self) -> f64 {
        self.0.iter().map(|l| l * l).sum::<f64>().sqrt()
    }
}

/// A transit problem: the scene's clearance with its bound, the joint box, the margin and the budget.
#[derive(Debug, Clone, Copy)]
pub struct TransitProblem<C> {
    /// c(q), m: the smallest clearance between the robot and the scene (negative in contact).
    pub clearance: C,
    /// Its Lipschitz bound.
    pub lipschitz: Lipschitz<6>,
    /// The joint limits, rad, and the margin the path keeps from them.
    pub q_min: Q<6>,
    /// Upper limits, rad.
    pub q_max: Q<6>,
    /// Clearance the whole path keeps, m (larger than the transit tracking error).
    pub margin: f64,
    /// Euclidean length of a tree edge, rad.
    pub extend: f64,
    /// Most RRT-Connect iterations (samples).
    pub samples: usize,
    /// Shortcut attempts after a path is found.
    pub shortcuts: usize,
    /// Seed of the sample stream.
    pub seed: u64,
}

/// Why no plan was made; one line each.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TransitError {
    /// The start or the goal is not clear by the margin (or not finite).
    #[error(
        "the {which} configuration is not clear of the scene by {margin} m (clearance {clearance:.4} m)"
    )]
    EndNotClear {
        /// `start` or `goal`.
        which: &'static str,
        /// Its clearance, m.
        clearance: f64,
        /// The margin asked for, m.
        margin: f64,
    },
    /// RRT-Connect found no path within the budget.
    #[error("no path found in {samples} samples")]
    NotFound {
        /// The budget.
        samples: usize,
    },
}

/// Whether every point of the segment [a, b] has clearance ≥ `margin`, proven with the Lipschitz bound by
/// bisection (module documentation). (The joint box is convex: a segment between two points in it stays
/// in it.)
pub fn segment_clear<C: Fn(&Q<6>) -> f64>(
    clearance: &C,
    lipschitz: &Lipschitz<6>,
    margin: f64,
    a: &Q<6>,
    b: &Q<6>,
) -> bool {
    let mut stack = vec![(*a, *b)];
    while let Some((a, b)) = stack.pop() {
        let mid = (a + b) * 0.5;
        let half = (b - a) * 0.5;
        let c = clearance(&mid);
        if c - lipschitz.bound(&half) >= margin {
            continue;
        }
        // A NaN clearance is not clear.
        if c.is_nan() || c < margin || half.amax() * 2.0 < MIN_SEGMENT {
            return false;
        }
        stack.push((a, mid));
        stack.push((mid, b));
    }
    true
}

impl<C: Fn(&Q<6>) -> f64 + Copy> TransitProblem<C> {
    fn within_box(&self, q: &Q<6>) -> bool {
        (0..6).all(|i| q[i] >= self.q_min[i] && q[i] <= self.q_max[i])
    }

    /// A tree node: in the box, and clear enough that every edge of length ≤ `extend` between two nodes is
    /// clear by the margin (each point of it is within `extend`/2 of one of its ends).
    fn node_free(&self, q: &Q<6>) -> bool {
        self.within_box(q)
            && (self.clearance)(q) >= self.margin + 0.5 * self.lipschitz.norm() * self.extend
    }

    /// A clear path from `start` to `goal`, its edges each proven clear by the margin, within the box
    /// (widened to the ends where they are nearer a limit): RRT-Connect, then shortcuts (deterministic for
    /// the seed).
    pub fn plan(&self, start: &Q<6>, goal: &Q<6>) -> Result<Vec<Q<6>>, TransitError> {
        for (which, q) in [("start", start), ("goal", goal)] {
            let c = (self.clearance)(q);
            if !(q.iter().all(|v| v.is_finite()) && c >= self.margin) {
                return Err(TransitError::EndNotClear {
                    which,
                    clearance: c,
                    margin: self.margin,
                });
            }
        }
        // An end nearer a joint limit than the box's margin (the arm is where it is) widens the box to it:
        // the path never goes nearer that limit than the end itself.
        let this = TransitProblem {
            q_min: self.q_min.inf(start).inf(goal),
            q_max: self.q_max.sup(start).sup(goal),
            ..*self
        };
        this.plan_in_box(start, goal)
    }

    /// [`Self::plan`] with both ends in the box.
    fn plan_in_box(&self, start: &Q<6>, goal: &Q<6>) -> Result<Vec<Q<6>>, TransitError> {
        if segment_clear(&self.clearance, &self.lipschitz, self.margin, start, goal) {
            return Ok(vec![*start, *goal]);
        }
        let rng = RefCell::new(Pcg64::seed_from_u64(self.seed));
        let sample = || -> Vec<f64> {
            let mut rng = rng.borrow_mut();
            (0..6)
                .map(|i| rng.random_range(self.q_min[i]..=self.q_max[i]))
                .collect()
        };
        // The ends themselves may be closer than a node must be: the edge next to each is re-proven below.
        let (s, g) = (*start, *goal);
        let is_free = |p: &[f64]| {
            let q = Q::<6>::from_column_slice(p);
            q == s || q == g || self.node_free(&q)
        };
        let raw = rrt::dual_rrt_connect(
            start.as_slice(),
            goal.as_slice(),
            is_free,
            sample,
            self.extend,
            self.samples,
        )
        .map_err(|_| TransitError::NotFound {
            samples: self.samples,
        })?;
        let mut path: Vec<Q<6>> = raw.iter().map(|p| Q::from_column_slice(p)).collect();
        // Every edge proven clear (the tree's by construction except those at the ends).
        if !path
            .windows(2)
            .all(|w| segment_clear(&self.clearance, &self.lipschitz, self.margin, &w[0], &w[1]))
        {
            return Err(TransitError::NotFound {
                samples: self.samples,
            });
        }
        self.shortcut(&mut path, &mut rng.borrow_mut());
        Ok(path)
    }

    /// Random shortcuts: two points of the path joined by a straight edge where it is proven clear.
    fn shortcut(&self, path: &mut Vec<Q<6>>, rng: &mut Pcg64) {
        for _ in 0..self.shortcuts {
            if path.len() < 3 {
                return;
            }
            let i = rng.random_range(0..path.len() - 2);
            let j = rng.random_range(i + 2..path.len());
            if segment_clear(
                &self.clearance,
                &self.lipschitz,
                self.margin,
                &path[i],
                &path[j],
            ) {
                path.drain(i + 1..j);
            }
        }
    }
}

/// The length of a path, rad (Euclidean).
pub fn path_length(path: &[Q<6>]) -> f64 {
    path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}
