//! A transit plan in a scenario's scene ([`Scenario::plan_transit`]): the planner of
//! [`crate::navigation::transit`] given the collision monitor's exact clearance of the robot's spheres
//! against the obstacles and the surface ([`Contacts::clearance`]) and its Lipschitz bound
//! ([`lipschitz`]), within the joint limits.
//!
//! [`Contacts::clearance`]: super::contacts::Contacts

use nalgebra::SVector;

use super::{Scenario, ScenarioError};
use crate::navigation::transit::{Lipschitz, TransitProblem};
use crate::robot::Robot;
use crate::robot::arm::SerialArm;
use crate::robot::model::NQ;

/// Clearance every point of a transit plan keeps from the obstacles and the surface, m.
pub const TRANSIT_MARGIN: f64 = 0.02;

/// Distance a transit plan keeps from every joint limit, rad.
pub const TRANSIT_LIMIT_MARGIN: f64 = 0.05;

/// RRT-Connect's budget: iterations, and the Euclidean length of a tree edge, rad.
pub const TRANSIT_SAMPLES: usize = 40000;
const EXTEND: f64 = 0.02;
const SHORTCUTS: usize = 150;

/// Lᵢ of the spheres' clearance: joint i turns a sphere centre c about an axis through the origin o_{i−1}
/// of frame i − 1, so c moves at most |Δqᵢ|·‖c − o_{i−1}‖, and ‖c − o_{i−1}‖ ≤ Σ_{j=i}^{k} ‖o_j − o_{j−1}‖ +
/// ‖c in frame k‖ for a sphere on link k (each ‖o_j − o_{j−1}‖ is the same at every q: a rotation about
/// joint j's axis does not change it). A distance to a convex set is 1-Lipschitz in the point; the
/// smallest clearance is Lipschitz with the largest Lᵢ of its spheres.
pub(super) fn lipschitz(arm: &SerialArm<NQ>, robot: &Robot) -> Lipschitz<NQ> {
    let frames = arm.frames(&SVector::zeros());
    let origin = |j: usize| {
        if j == 0 {
            nalgebra::Vector3::zeros()
        } else {
            frames[j - 1].translation.vector
        }
    };
    let step: Vec<f64> = (1..=NQ)
        .map(|j| (origin(j) - origin(j - 1)).norm())
        .collect();
    let mut l = [0.0; NQ];
    for s in &robot.spheres {
        let local = nalgebra::Vector3::from(s.center).norm();
        for i in 1..=s.link {
            let reach: f64 = step[i - 1..s.link].iter().sum::<f64>() + local;
            l[i - 1] = f64::max(l[i - 1], reach);
        }
    }
    Lipschitz(l)
}

impl Scenario {
    /// A joint-space path from `from` to `to`, every point of it [`TRANSIT_MARGIN`] clear of the obstacles
    /// and the surface (by the collision monitor's exact clearances, proven between samples) and
    /// [`TRANSIT_LIMIT_MARGIN`] inside the joint limits; deterministic for `seed`. An error says why there
    /// is none (an end not clear, or no path within [`TRANSIT_SAMPLES`]).
    pub fn plan_transit(
        &self,
        from: &SVector<f64, NQ>,
        to: &SVector<f64, NQ>,
        seed: u64,
    ) -> Result<Vec<SVector<f64, NQ>>, ScenarioError> {
        let contacts = self.contacts()?;
        let limits = self.arm.limits();
        let problem = TransitProblem {
            clearance: |q: &SVector<f64, NQ>| contacts.clearance(q),
            lipschitz: lipschitz(&self.arm, &self.robot),
            q_min: SVector::from(limits.q_min).add_scalar(TRANSIT_LIMIT_MARGIN),
            q_max: SVector::from(limits.q_max).add_scalar(-TRANSIT_LIMIT_MARGIN),
            margin: TRANSIT_MARGIN,
            extend: EXTEND,
            samples: TRANSIT_SAMPLES,
            shortcuts: SHORTCUTS,
            seed,
        };
        problem
            .plan(from, to)
            .map_err(|e| super::invalid("targets.start", format!("no transit: {e}")))
    }

    /// The smallest exact clearance of the robot's spheres against the obstacles and the surface at `q`, m
    /// (what [`Scenario::plan_transit`] keeps above its margin).
    pub fn sphere_clearance(&self, q: &SVector<f64, NQ>) -> Result<f64, ScenarioError> {
        Ok(self.contacts()?.clearance(q))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    type Q = SVector<f64, NQ>;

    fn random_q(s: &Scenario, rng: &mut Pcg64) -> Q {
        let l = s.arm.limits();
        Q::from_fn(|i, _| rng.random_range(l.q_min[i]..l.q_max[i]))
    }

    /// The smallest clearance along `path`, sampled every 2·10⁻³ rad (‖·‖∞) on every edge: a check of the
    /// plan independent of the Lipschitz argument it was proven with.
    fn sampled_minimum(s: &Scenario, path: &[Q]) -> f64 {
        let mut least = f64::INFINITY;
        for w in path.windows(2) {
            let n = ((w[1] - w[0]).amax() / 2e-3).ceil().max(1.0) as usize;
            for k in 0..=n {
                let q = w[0] + (w[1] - w[0]) * (k as f64 / n as f64);
                least = least.min(s.sphere_clearance(&q).unwrap());
            }
        }
        least
    }

    /// Every point of `path` within the joint limits less the margin, or as near a limit as its ends.
    fn within_limits(s: &Scenario, path: &[Q]) -> bool {
        let l = s.arm.limits();
        let (a, b) = (path[0], path[path.len() - 1]);
        path.iter().all(|q| {
            (0..NQ).all(|i| {
                let lo = (l.q_min[i] + TRANSIT_LIMIT_MARGIN).min(a[i]).min(b[i]);
                let hi = (l.q_max[i] - TRANSIT_LIMIT_MARGIN).max(a[i]).max(b[i]);
                q[i] >= lo && q[i] <= hi
            })
        })
    }

    #[test]
    fn the_lipschitz_bound_holds_for_the_puma_and_the_ur5() {
        let ur5 = Scenario::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenarios/ur5_melon.toml"
        ));
        for s in [Scenario::paper().unwrap(), ur5.unwrap()] {
            let l = lipschitz(&s.arm, &s.robot);
            let mut rng = Pcg64::seed_from_u64(7);
            let mut checked = 0;
            for _ in 0..400 {
                let q = random_q(&s, &mut rng);
                let dq = Q::from_fn(|_, _| rng.random_range(-0.02..0.02));
                let (a, b) = (
                    s.sphere_clearance(&q).unwrap(),
                    s.sphere_clearance(&(q + dq)).unwrap(),
                );
                if a > 0.0 && b > 0.0 {
                    checked += 1;
                    assert!((a - b).abs() <= l.bound(&dq) + 1e-12, "{}: {a} {b}", s.name);
                }
            }
            assert!(checked > 100, "{}: {checked}", s.name);
        }
    }

    #[test]
    fn a_start_in_another_cell_gets_a_clear_deterministic_plan_to_q_star() {
        let s = Scenario::paper().unwrap();
        // In cell +-+ (elbow flipped), where p_d2 has no solution: today's refusal.
        let from = Q::from([-0.37, 0.09, -2.2, 0.0, 1.0, 3.2]);
        assert!(matches!(
            s.with_start(from),
            Err(ScenarioError::Unreachable { .. })
        ));
        let to = s.q_surface_target.q;
        let path = s.plan_transit(&from, &to, 1).unwrap();
        assert_eq!(path.first(), Some(&from));
        assert_eq!(path.last(), Some(&to));
        assert!(within_limits(&s, &path));
        let least = sampled_minimum(&s, &path);
        assert!(
            least >= TRANSIT_MARGIN,
            "clearance {least} m along the plan"
        );
        assert_eq!(
            s.plan_transit(&from, &to, 1).unwrap(),
            path,
            "not deterministic"
        );
    }

    #[test]
    fn an_end_in_collision_is_refused_in_one_line() {
        let s = Scenario::paper().unwrap();
        let touching = Q::from([-0.37, 0.4, -1.1, 0.0, 1.0, 3.2]);
        let message = s
            .plan_transit(&touching, &s.q_surface_target.q, 1)
            .unwrap_err()
            .to_string();
        assert!(
            message.starts_with("targets.start: no transit: the start configuration is not clear")
                && !message.contains('\n'),
            "{message}"
        );
    }

    /// The paper's scene with its two obstacles moved by up to 0.2 m.
    fn moved_obstacles(d: [f64; 6]) -> Option<Scenario> {
        let text = crate::scenario::PAPER_TOML.replacen(
            "center = [-0.2, -0.5, 0.0]",
            &format!("center = [{}, {}, {}]", -0.2 + d[0], -0.5 + d[1], d[2]),
            1,
        );
        let second = text
            .find("[[obstacles]]")
            .and_then(|i| text[i + 1..].find("[[obstacles]]").map(|j| i + 1 + j))?;
        let (head, tail) = text.split_at(second);
        let line = tail.lines().find(|l| l.starts_with("center"))?;
        let c: Vec<f64> = line
            .split(['[', ']'])
            .nth(1)?
            .split(',')
            .map(|v| v.trim().parse().unwrap())
            .collect();
        let moved = format!(
            "center = [{}, {}, {}]",
            c[0] + d[3],
            c[1] + d[4],
            c[2] + d[5]
        );
        let text = format!(
            "{head}{}",
            tail.replacen(line.split('#').next()?.trim_end(), &moved, 1)
        );
        Scenario::from_toml_str(&text, None).ok()
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]
        #[test]
        fn a_plan_never_enters_an_obstacle_inflated_by_the_margin(
            d in prop::array::uniform6(-0.2f64..0.2),
            seed in 0u64..1000,
        ) {
            let s = moved_obstacles(d);
            prop_assume!(s.is_some());
            let s = s.unwrap();
            let mut rng = Pcg64::seed_from_u64(seed);
            let from = (0..200)
                .map(|_| random_q(&s, &mut rng))
                .find(|q| s.sphere_clearance(q).unwrap() > TRANSIT_MARGIN);
            prop_assume!(from.is_some());
            let from = from.unwrap();
            match s.plan_transit(&from, &s.q_surface_target.q, seed) {
                Ok(path) => {
                    prop_assert!(within_limits(&s, &path));
                    let least = sampled_minimum(&s, &path);
                    prop_assert!(least >= TRANSIT_MARGIN, "clearance {} m", least);
                }
                Err(e) => {
                    let message = e.to_string();
                    prop_assert!(message.contains("no transit") && !message.contains('\n'));
                }
            }
        }
    }
}
