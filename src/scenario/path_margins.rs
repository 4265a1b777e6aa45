//! The tracking path held to margins before the arm moves (issue 29, item 6): along the whole path, the
//! inverse kinematics by continuation from q* keeps the Jacobian's smallest singular value at least p_d2's
//! [`BranchCriteria::sigma_min`], every joint [`PATH_LIMIT_MARGIN`] from its limits, and never changes
//! singularity cell. Mode T steers the end effector in Cartesian space through J⁻¹; a path that
//! grazes a singularity asks for joint rates the torque limits cannot give (a path across a flat panel
//! 0.02 rad from the PUMA's wrist singularity ended 17.7 mm off the path and never recovered).

use nalgebra::SVector;

use super::{ScenarioError, invalid};
use crate::robot::arm::SerialArm;
use crate::robot::cell::SingularityCell;
use crate::robot::ik::{BranchCriteria, Solution, assess};
use crate::robot::model::NQ;

/// Smallest distance of every joint to its limits along the path, rad: half p_d2's 0.2 rad
/// ([`BranchCriteria::default`], a margin for choosing a branch). The shipped paths come closer than 0.2
/// and complete within their tolerance: `scenarios/other_target.toml` ends 0.150 rad from q2's limit,
/// `stiff_surface.toml` 0.206 and `paper.toml` 0.216.
pub(super) const PATH_LIMIT_MARGIN: f64 = 0.1;

/// The names of [`SingularityCell::measures`], in its order.
const SINGULARITIES: [&str; 3] = ["shoulder", "elbow", "wrist"];

/// The path's configurations, in order, from q* at p_d2: the first breach of the margins, with the time
/// along the path, the joint or the singularity and the margin, or none.
#[derive(Debug)]
pub(super) struct MarginCheck<'a> {
    arm: &'a SerialArm<NQ>,
    criteria: BranchCriteria,
    /// The measures at q* (each singularity's distance is judged against its own value there).
    start: [f64; 3],
    /// The previous configuration's measures (a sign change between samples crosses a wall of the cell).
    last: [f64; 3],
}

impl<'a> MarginCheck<'a> {
    /// A check along a path that starts at q* = `from`.
    pub(super) fn new(arm: &'a SerialArm<NQ>, from: &Solution) -> Self {
        let start = SingularityCell::measures(arm, &from.q);
        MarginCheck {
            arm,
            criteria: BranchCriteria {
                limit_margin: PATH_LIMIT_MARGIN,
                ..BranchCriteria::default()
            },
            start,
            last: start,
        }
    }

    /// The configuration `q` the path reaches at `t` s: an error naming `t`, the joint or singularity and the
    /// margin if it breaches p_d2's margins.
    pub(super) fn at(&mut self, t: f64, q: &SVector<f64, NQ>) -> Result<(), ScenarioError> {
        let s = assess(self.arm, *q);
        let measures = SingularityCell::measures(self.arm, q);
        let refuse = |what: String| {
            Err(invalid(
                "tracking.to",
                format!(
                    "the arm following the reference at t = {t:.2} s {what}; refused before it moves"
                ),
            ))
        };
        if let Some(k) = (0..3).find(|&k| measures[k].signum() != self.last[k].signum()) {
            return refuse(format!(
                "crosses the {} singularity (its measure goes from {:.3e} to {:.3e}), which mode T cannot \
                 pass",
                SINGULARITIES[k], self.last[k], measures[k]
            ));
        }
        self.last = measures;
        if s.limit_margin < self.criteria.limit_margin {
            let limits = self.arm.limits();
            let (i, d) = (0..NQ)
                .map(|i| (i, (q[i] - limits.q_min[i]).min(limits.q_max[i] - q[i])))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("NQ > 0");
            return refuse(format!(
                "brings q{} = {:.3} rad within {d:.3} rad of its joint limit (the path's margin: at least {} rad)",
                i + 1,
                q[i],
                self.criteria.limit_margin
            ));
        }
        if s.sigma_min < self.criteria.sigma_min {
            // The singularity approached: the measure that fell most from its value at q*.
            let k = (0..3)
                .min_by(|&a, &b| {
                    let ratio = |k: usize| (measures[k] / self.start[k]).abs();
                    ratio(a).total_cmp(&ratio(b))
                })
                .expect("three measures");
            return refuse(format!(
                "passes the {} singularity with a smallest singular value of J of {:.4} (p_d2's margin: at \
                 least {}; its measure is {:.3e}, {:.3e} at p_d2)",
                SINGULARITIES[k], s.sigma_min, self.criteria.sigma_min, measures[k], self.start[k]
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The paper's q* with q5 (the PUMA's wrist bend: s̃_w = sin q5) moved linearly to `q5` and back, in
    /// 2·`half` steps over 10 s: the first refusal, if any.
    fn wrist_pass(q5: f64, half: usize) -> Result<(), String> {
        let s = Scenario::paper().unwrap();
        let from = s.q_surface_target;
        let mut check = MarginCheck::new(&s.arm, &from);
        for k in 0..=2 * half {
            let x = 1.0 - (k as f64 / half as f64 - 1.0).abs();
            let mut q = from.q;
            q[4] += x * (q5 - from.q[4]);
            check
                .at(5.0 * k as f64 / half as f64, &q)
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    #[test]
    fn a_pass_0_02_rad_from_the_wrist_singularity_is_refused_naming_time_singularity_and_margin() {
        let s = Scenario::paper().unwrap();
        assert!(s.q_surface_target.q[4] > 0.3, "fixture: q* bends the wrist");
        let message = wrist_pass(0.02, 100).unwrap_err();
        assert!(
            message.starts_with("tracking.to: the arm following the reference at t = ")
                && message.contains("wrist singularity")
                && message.contains("at least 0.02")
                && !message.contains('\n'),
            "{message}"
        );
        // Where it is refused, the Jacobian's smallest singular value is below the margin, and not before.
        let t: f64 = message
            .split("t = ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|v| v.parse().ok())
            .unwrap();
        let x = t / 5.0;
        let at = |x: f64| {
            let mut q = s.q_surface_target.q;
            q[4] += x * (0.02 - q[4]);
            crate::robot::ik::assess(&s.arm, q).sigma_min
        };
        assert!(at(x + 0.01) < 0.02 && at(x - 0.05) > 0.02, "t = {t}");
        // 0.2 rad from it keeps the margin; a step over it (samples on both sides, each clear of the
        // margin) is refused as a crossing.
        assert_eq!(wrist_pass(0.2, 100), Ok(()));
        let crossing = wrist_pass(-0.3, 2).unwrap_err();
        assert!(
            crossing.contains("crosses the wrist singularity"),
            "{crossing}"
        );
    }

    #[test]
    fn a_path_to_a_joint_limit_is_refused_naming_the_joint() {
        let s = Scenario::paper().unwrap();
        let from = s.q_surface_target;
        let mut check = MarginCheck::new(&s.arm, &from);
        let hi = s.arm.limits().q_max[0];
        let mut q = from.q;
        q[0] = hi - 0.5 * PATH_LIMIT_MARGIN;
        let message = check.at(3.0, &q).unwrap_err().to_string();
        assert!(
            message.contains("t = 3.00 s")
                && message.contains("q1 = ")
                && message.contains("0.1 rad"),
            "{message}"
        );
    }
}
