//! Whether two configurations of one singularity cell are in the same connected part of it.
//!
//! For an anthropomorphic arm with a spherical wrist the cell's signs are those of s_s (shoulder), s_e
//! (elbow) and s̃_w (wrist) (docs/navigation.md, "Proximity factors"): s_s and s_e depend on q₂ and q₃ alone
//! (the wrist centre in the arm's plane), s̃_w on q₅ alone. The wrist's part of a cell is an interval of q₅,
//! always connected, but the (q₂, q₃) part need not be: on the PUMA the "+ +" region of (s_s, s_e) within
//! the joint limits has two parts, and from the smaller one (the upper arm turned back, q₂ near its upper
//! limit) no path to the larger one avoids the shoulder singularity. Since the singularity factors vanish on
//! the cell's boundary, no run crosses it: a start in the other part cannot converge, whatever the
//! controller, and is refused ([`super::Scenario::branch_in_cell`]).
//!
//! The test floods a [`GRID`]² grid of the (q₂, q₃) box from one configuration's grid point, with the other
//! joints held at the first's values, and asks whether the other's grid point is reached.

use nalgebra::SVector;

use crate::arm::SerialArm;
use crate::model::NQ;
use crate::sweep::SingularityCell;

/// Grid points per joint of the (q₂, q₃) box: 2.5 cm of joint travel on the PUMA's 4.7 rad ranges.
pub(super) const GRID: usize = 160;

type Q = SVector<f64, NQ>;

/// Whether `a` and `b` (the same cell) are in one connected part of it (module documentation).
pub(super) fn connected(arm: &SerialArm<NQ>, a: &Q, b: &Q) -> bool {
    let limits = arm.limits();
    let cell = SingularityCell::of(arm, a);
    let (lo, hi) = (
        [limits.q_min[1], limits.q_min[2]],
        [limits.q_max[1], limits.q_max[2]],
    );
    let coordinate = |k: usize, i: usize| lo[k] + (hi[k] - lo[k]) * i as f64 / (GRID - 1) as f64;
    let index = |k: usize, v: f64| {
        (((v - lo[k]) / (hi[k] - lo[k])) * (GRID - 1) as f64)
            .round()
            .clamp(0.0, (GRID - 1) as f64) as usize
    };
    let inside = |i: usize, j: usize| {
        let mut q = *a;
        q[1] = coordinate(0, i);
        q[2] = coordinate(1, j);
        SingularityCell::of(arm, &q) == cell
    };
    let goal = (index(0, b[1]), index(1, b[2]));
    let mut seen = vec![false; GRID * GRID];
    let mut stack = vec![(index(0, a[1]), index(1, a[2]))];
    while let Some((i, j)) = stack.pop() {
        if seen[i * GRID + j] || !inside(i, j) {
            continue;
        }
        if (i, j) == goal {
            return true;
        }
        seen[i * GRID + j] = true;
        if i > 0 {
            stack.push((i - 1, j));
        }
        if i + 1 < GRID {
            stack.push((i + 1, j));
        }
        if j > 0 {
            stack.push((i, j - 1));
        }
        if j + 1 < GRID {
            stack.push((i, j + 1));
        }
    }
    false
}
