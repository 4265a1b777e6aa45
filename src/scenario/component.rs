//! Whether two configurations of one singularity cell are in the same connected part of it.
//!
//! A cell is the signs of the robot's three measures (s_s, s_e, s̃_w) (docs/singularities.md). Each measure
//! depends on a few joints only: on the PUMA s_s and s_e on (q₂, q₃), s̃_w on q₅; on the UR5 s_s on
//! (q₂, q₃, q₄), s_e on q₃, s̃_w on q₅. Measures that share a joint form a *group*; the groups' joints are
//! disjoint, so a cell is a product of one region per group, and two configurations are in one part of the
//! cell iff they are in one part of every group's region. A region need not be connected: on the PUMA the
//! "+ +" region of (s_s, s_e) within the joint limits has two parts, and from the smaller one (the upper
//! arm turned back, q₂ near its upper limit) no path to the larger one avoids the shoulder singularity; on
//! the UR5, whose joints span 4π, s̃_w's region is two intervals of q₅ (sin q₅ of one sign on (−2π, −π) and
//! on (0, π), say). Since the singularity factors vanish on the cell's boundary, no run crosses it: a target
//! in another part cannot be reached, whatever the controller.
//!
//! [`CellPart`] finds each measure's joints by evaluating it (a measure is invariant to the joints before
//! its first axis and to those after its last), then searches each group's grid of the joint box (other
//! joints held at the first configuration's values, which do not change the group's signs) for a path from
//! one configuration's grid point to the other's, best first; a search that fails has flooded the whole
//! part, which is kept for the next target.

use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

use nalgebra::SVector;

use crate::robot::arm::SerialArm;
use crate::robot::cell::SingularityCell;
use crate::robot::model::NQ;

type Q = SVector<f64, NQ>;

/// Grid points per joint of a group with 1, 2, … joints: 2.5 cm of joint travel on the PUMA's 4.7 rad
/// ranges for up to two joints, coarser for more, so that a flood stays under 2.7·10⁵ points.
const GRID: [usize; NQ] = [160, 160, 64, 22, 12, 8];

/// Joint offset at which a measure's dependence on a joint is tested, rad.
const PROBE: f64 = 0.37;

/// The connected part of a cell that holds one configuration ([module documentation](self)).
pub(super) struct CellPart<'a> {
    arm: &'a SerialArm<NQ>,
    a: Q,
    signs: [bool; 3],
    groups: Vec<Group>,
}

/// Measures that share joints, with the grid of those joints.
struct Group {
    measures: Vec<usize>,
    joints: Vec<usize>,
    points: usize,
    /// The grid points of the part, once a search has flooded it.
    flooded: RefCell<Option<Vec<bool>>>,
}

impl<'a> CellPart<'a> {
    /// The part of `a`'s cell that holds `a`.
    pub(super) fn new(arm: &'a SerialArm<NQ>, a: &Q) -> CellPart<'a> {
        let signs = SingularityCell::measures(arm, a).map(|m| m > 0.0);
        let mut groups: Vec<Group> = Vec::new();
        for (m, joints) in dependence(arm).into_iter().enumerate() {
            let mut joints: Vec<usize> = (0..NQ).filter(|&j| joints[j]).collect();
            let mut measures = vec![m];
            // Merge every group that shares a joint with this measure.
            groups.retain(|g| {
                if g.joints.iter().any(|j| joints.contains(j)) {
                    joints.extend(&g.joints);
                    measures.extend(&g.measures);
                    false
                } else {
                    true
                }
            });
            joints.sort_unstable();
            joints.dedup();
            if joints.is_empty() {
                continue;
            }
            let points = GRID[joints.len() - 1];
            groups.push(Group {
                measures,
                joints,
                points,
                flooded: RefCell::new(None),
            });
        }
        CellPart {
            arm,
            a: *a,
            signs,
            groups,
        }
    }

    /// Whether `b` (in the same cell) is in this part.
    pub(super) fn holds(&self, b: &Q) -> bool {
        self.groups.iter().all(|g| self.connected_in(g, b))
    }

    fn connected_in(&self, g: &Group, b: &Q) -> bool {
        let limits = self.arm.limits();
        let k = g.joints.len();
        let n = g.points;
        let index = |q: &Q| -> usize {
            g.joints.iter().rev().fold(0, |acc, &j| {
                let (lo, hi) = (limits.q_min[j], limits.q_max[j]);
                let i = (((q[j] - lo) / (hi - lo)) * (n - 1) as f64)
                    .round()
                    .clamp(0.0, (n - 1) as f64) as usize;
                acc * n + i
            })
        };
        let digits = |mut cell: usize| {
            let mut d = [0usize; NQ];
            for slot in d.iter_mut().take(k) {
                *slot = cell % n;
                cell /= n;
            }
            d
        };
        let goal = index(b);
        if let Some(part) = g.flooded.borrow().as_ref() {
            return part[goal];
        }
        let goal_digits = digits(goal);
        let inside = |cell: usize| {
            let d = digits(cell);
            let mut q = self.a;
            for (slot, &j) in g.joints.iter().enumerate() {
                let (lo, hi) = (limits.q_min[j], limits.q_max[j]);
                q[j] = lo + (hi - lo) * d[slot] as f64 / (n - 1) as f64;
            }
            let m = SingularityCell::measures(self.arm, &q);
            g.measures.iter().all(|&i| (m[i] > 0.0) == self.signs[i])
        };
        let distance = |cell: usize| {
            let d = digits(cell);
            (0..k).map(|s| d[s].abs_diff(goal_digits[s])).sum::<usize>()
        };
        // Best-first (A*, unit steps, the L1 distance as the heuristic): a connected goal is found along
        // a near-straight path; an unreachable one floods the part.
        let total = n.pow(k as u32);
        let mut seen = vec![false; total];
        let start = index(&self.a);
        let mut open = BinaryHeap::from([Reverse((distance(start), 0usize, start))]);
        seen[start] = true;
        let mut part = vec![false; total];
        while let Some(Reverse((_, steps, cell))) = open.pop() {
            if !inside(cell) {
                continue;
            }
            if cell == goal {
                return true;
            }
            part[cell] = true;
            let d = digits(cell);
            let mut stride = 1;
            for &digit in d.iter().take(k) {
                for next in [
                    (digit > 0).then(|| cell - stride),
                    (digit + 1 < n).then(|| cell + stride),
                ]
                .into_iter()
                .flatten()
                {
                    if !seen[next] {
                        seen[next] = true;
                        open.push(Reverse((steps + 1 + distance(next), steps + 1, next)));
                    }
                }
                stride *= n;
            }
        }
        *g.flooded.borrow_mut() = Some(part);
        false
    }
}

/// Which joints each of the measures (s_s, s_e, s̃_w) depends on: those whose change by [`PROBE`] changes
/// it at one of a few configurations spread over the joint box.
fn dependence(arm: &SerialArm<NQ>) -> [[bool; NQ]; 3] {
    let limits = arm.limits();
    let mut depends = [[false; NQ]; 3];
    for sample in 1..=5 {
        let q = Q::from_fn(|i, _| {
            // Fractions of the golden-ratio sequence, a different one per joint.
            let f = ((sample * NQ + i) as f64 * 0.618_033_988_749_895).fract();
            limits.q_min[i] + f * (limits.q_max[i] - limits.q_min[i])
        });
        let m = SingularityCell::measures(arm, &q);
        for j in 0..NQ {
            let mut moved = q;
            moved[j] += PROBE;
            let n = SingularityCell::measures(arm, &moved);
            for i in 0..3 {
                depends[i][j] |= (n[i] - m[i]).abs() > 1e-9 * (1.0 + m[i].abs());
            }
        }
    }
    depends
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;

    fn arm(file: &str) -> SerialArm<NQ> {
        let path = format!("{}/codegen/robots/{file}", env!("CARGO_MANIFEST_DIR"));
        SerialArm::new(&Robot::load(path).unwrap()).unwrap()
    }

    #[test]
    fn the_measures_depend_on_the_joints_between_their_axes() {
        let joints = |a: &SerialArm<NQ>| {
            dependence(a).map(|d| (0..NQ).filter(|&j| d[j]).map(|j| j + 1).collect::<Vec<_>>())
        };
        assert_eq!(joints(&arm("puma560.toml")), [vec![2, 3], vec![3], vec![5]]);
        assert_eq!(joints(&arm("ur5.toml")), [vec![2, 3, 4], vec![3], vec![5]]);
    }

    #[test]
    fn the_ur5_wrist_region_is_two_intervals_of_q5() {
        let ur5 = arm("ur5.toml");
        let a = Q::from([0.5, -1.4, 1.6, -1.77, -1.2, 0.0]);
        let part = CellPart::new(&ur5, &a);
        // q₅ = −1.2 and −1.2 + 2π have sin q₅ of one sign, so one cell, but q₅ = ±π lies between them.
        let mut b = a;
        b[4] += std::f64::consts::TAU;
        assert_eq!(SingularityCell::of(&ur5, &a), SingularityCell::of(&ur5, &b));
        assert!(!part.holds(&b));
        // Asked again, the flooded part answers; a nearby q₅ and a moved q₁, q₆ are in it.
        assert!(!part.holds(&b));
        let mut c = a;
        c[4] = -2.0;
        c[0] = -2.0;
        c[5] = 3.0;
        assert!(part.holds(&c));
    }

    #[test]
    fn the_puma_cell_keeps_its_two_parts_of_q2_q3() {
        // The "+ +" region of (s_s, s_e) has a small part with the upper arm turned back (q₂ near its
        // upper limit), cut off from the usual elbow-up configurations.
        let puma = arm("puma560.toml");
        let usual = Q::from([0.0, -0.6, 0.3, 0.0, 0.8, 0.0]);
        let part = CellPart::new(&puma, &usual);
        let limits = puma.limits();
        let cell = SingularityCell::of(&puma, &usual);
        let mut other = None;
        'search: for i in 0..60 {
            for j in 0..60 {
                let mut q = usual;
                q[1] = limits.q_min[1] + (limits.q_max[1] - limits.q_min[1]) * i as f64 / 59.0;
                q[2] = limits.q_min[2] + (limits.q_max[2] - limits.q_min[2]) * j as f64 / 59.0;
                if SingularityCell::of(&puma, &q) == cell && !part.holds(&q) {
                    other = Some(q);
                    break 'search;
                }
            }
        }
        let other = other.expect("a configuration of the cell's other part");
        assert!(
            other[1] > 0.5,
            "the other part has q2 near its upper limit: {other}"
        );
        assert!(!CellPart::new(&puma, &other).holds(&usual));
    }
}
