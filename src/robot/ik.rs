//! Numerical inverse kinematics on the hand-written kinematics ([`SerialArm::fk_jacobian`]): damped least
//! squares from many seeds, every solution inside the joint limits, and the choice of one branch.
//!
//! A scenario gives the start as a pose p(0) (§VI); the plant needs q(0). The choice among the arm's
//! branches matters: from the branch with
//! q₆ = −3.05 the flow drove q₆ into its −4.64 rad limit, while q₆ + 2π worked. So [`choose_start`] takes
//! the start branch and the branch at the surface target p_d2 together: among the pairs whose every joint
//! keeps a margin from its limits and whose Jacobian keeps a smallest singular value above a floor, it takes
//! the pair closest in joint space, since the navigation flow moves the arm from one to the other and a
//! short joint path keeps the joints from sweeping towards a stop.
//!
//! - Damped least squares: Δq = Jᵀ(JJᵀ + λ²I)⁻¹e with e = [p_d − p; θ·k] (θ·k the rotation vector of
//!   R_d·Rᵀ, exact, not the small-angle cross-product form), the step capped at [`MAX_STEP`] rad and q
//!   clamped to the limits after each step: a solution that converges lies within them.
//! - Seeds: a Halton sequence over the joint box (deterministic, evenly spread); then, for the joints whose
//!   range exceeds 2π (the PUMA's q₄ and q₆, every joint of the UR5), each solution's copies at every
//!   combination of q_i + 2πk within the limits, which are other branches with the same pose.

use std::f64::consts::TAU;

use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, UnitQuaternion};

use crate::robot::arm::SerialArm;

/// Joints of the arms surfnav runs (the generated PUMA-560's).
pub const NQ: usize = crate::robot::model::NQ;

type Q = SVector<f64, NQ>;

/// Largest step of one iteration, rad (a damped step can still be long far from the solution).
pub const MAX_STEP: f64 = 0.3;

/// Damping λ of the least squares (m, or rad): small against the PUMA's Jacobian entries (0.1–0.9 m), so
/// convergence is Newton-like away from singularities and bounded near them.
pub const DAMPING: f64 = 0.01;

/// Iterations per seed.
pub const MAX_ITERATIONS: usize = 200;

/// Position (m) and orientation (rad) residual at which a solution counts as converged.
pub const TOLERANCE: f64 = 1e-11;

/// Seeds per solve.
pub const SEEDS: usize = 96;

pub use crate::control::Pose;

/// One solution and how good a configuration it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution {
    /// Joint angles, rad.
    pub q: Q,
    /// Smallest distance of any joint to one of its limits, rad (≥ 0).
    pub limit_margin: f64,
    /// Smallest singular value of the geometric Jacobian (rows [v; ω], m and 1): 0 at a singularity.
    pub sigma_min: f64,
}

/// What a branch must keep to be preferred ([`choose_start`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchCriteria {
    /// Smallest allowed distance of every joint to its limits, rad.
    pub limit_margin: f64,
    /// Smallest allowed singular value of the Jacobian.
    pub sigma_min: f64,
}

impl BranchCriteria {
    /// Whether `s` keeps the margin from every joint limit and the floor on σ_min.
    pub fn admits(&self, s: &Solution) -> bool {
        s.limit_margin >= self.limit_margin && s.sigma_min >= self.sigma_min
    }
}

impl Default for BranchCriteria {
    /// 0.2 rad from every limit (11°), σ_min ≥ 0.02 (the study's p(0), near full stretch, has a smallest
    /// position singular value of 0.079).
    fn default() -> Self {
        BranchCriteria {
            limit_margin: 0.2,
            sigma_min: 0.02,
        }
    }
}

/// The residual e = [p_d − p; rotation vector of R_d·Rᵀ] at q; None where it is not finite (a non-finite
/// target, or a q that a step towards a huge one made NaN).
fn residual(
    arm: &SerialArm<NQ>,
    target: &Pose,
    q: &Q,
) -> Option<(SVector<f64, 6>, SMatrix<f64, 6, NQ>)> {
    let (pose, jacobian) = arm.fk_jacobian(q);
    let dp = target.position - pose.translation.vector;
    let r = target.rotation * pose.rotation.matrix().transpose();
    if !dp.iter().chain(r.iter()).all(|x| x.is_finite()) {
        return None;
    }
    let dr = rotation_vector(&r);
    Some((
        SVector::<f64, 6>::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z),
        jacobian,
    ))
}

/// The rotation vector θ·n of a rotation matrix (orthonormal to rounding, as R_d·Rᵀ is), through its unit
/// quaternion (w, v) = (cos θ/2, sin θ/2·n): θ·n = 2·atan2(‖v‖, w)·v/‖v‖ with w ≥ 0, accurate at every
/// angle. Rotation3::from_matrix re-orthonormalises by iterating to convergence (60 % of a sweep's target
/// draws went there), and Rotation3's own angle is an acos, NaN where rounding puts the trace above 3.
fn rotation_vector(r: &Matrix3<f64>) -> SVector<f64, 3> {
    let quaternion = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r));
    let (w, v) = if quaternion.w < 0.0 {
        (-quaternion.w, -quaternion.imag())
    } else {
        (quaternion.w, quaternion.imag())
    };
    let s = v.norm();
    if s > 0.0 {
        v * (2.0 * s.atan2(w) / s)
    } else {
        SVector::zeros()
    }
}

/// Damped least squares from `seed`; the solution if it converged within the joint limits.
pub fn solve_from(arm: &SerialArm<NQ>, target: &Pose, seed: &Q) -> Option<Solution> {
    let limits = arm.limits();
    let clamp = |q: &mut Q| {
        for i in 0..NQ {
            q[i] = q[i].clamp(limits.q_min[i], limits.q_max[i]);
        }
    };
    let mut q = *seed;
    clamp(&mut q);
    for _ in 0..MAX_ITERATIONS {
        let (e, j) = residual(arm, target, &q)?;
        if e.fixed_rows::<3>(0).norm() < TOLERANCE && e.fixed_rows::<3>(3).norm() < TOLERANCE {
            return Some(assess(arm, q));
        }
        let jjt = j * j.transpose() + SMatrix::<f64, 6, 6>::identity() * (DAMPING * DAMPING);
        let step = j.transpose() * jjt.cholesky()?.solve(&e);
        let norm = step.norm();
        q += if norm > MAX_STEP {
            step * (MAX_STEP / norm)
        } else {
            step
        };
        clamp(&mut q);
    }
    None
}

/// The margin and the smallest singular value of the Jacobian at q.
pub fn assess(arm: &SerialArm<NQ>, q: Q) -> Solution {
    let limits = arm.limits();
    let limit_margin = (0..NQ)
        .map(|i| (q[i] - limits.q_min[i]).min(limits.q_max[i] - q[i]))
        .fold(f64::INFINITY, f64::min);
    let sigma_min = arm
        .jacobian(&q)
        .singular_values()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    Solution {
        q,
        limit_margin,
        sigma_min,
    }
}

/// The `k`-th point of the Halton sequence in the joint box (bases 2, 3, 5, 7, 11, 13).
fn halton_seed(arm: &SerialArm<NQ>, k: usize) -> Q {
    const BASES: [usize; NQ] = [2, 3, 5, 7, 11, 13];
    let limits = arm.limits();
    Q::from_fn(|i, _| {
        let (mut index, mut fraction, mut value) = (k + 1, 1.0, 0.0);
        while index > 0 {
            fraction /= BASES[i] as f64;
            value += fraction * (index % BASES[i]) as f64;
            index /= BASES[i];
        }
        limits.q_min[i] + value * (limits.q_max[i] - limits.q_min[i])
    })
}

/// Every distinct solution found from [`SEEDS`] seeds, with their 2π copies (module documentation).
pub fn solutions(arm: &SerialArm<NQ>, target: &Pose) -> Vec<Solution> {
    let limits = arm.limits();
    let mut found: Vec<Solution> = Vec::new();
    let add = |s: Solution, found: &mut Vec<Solution>| {
        if found.iter().all(|f| (f.q - s.q).amax() > 1e-6) {
            found.push(s);
        }
    };
    for k in 0..SEEDS {
        if let Some(s) = solve_from(arm, target, &halton_seed(arm, k)) {
            add(s, &mut found);
        }
    }
    // Every combination of copies: on an arm whose joints all span 4π (the UR5) a branch has up to 2⁶
    // copies, and the one a start can reach may differ from a found solution in several joints.
    let originals = found.clone();
    for s in originals {
        let values: Vec<Vec<f64>> = (0..NQ)
            .map(|i| {
                let (lo, hi) = (limits.q_min[i], limits.q_max[i]);
                let lowest = s.q[i] - TAU * ((s.q[i] - lo) / TAU).floor();
                (0..)
                    .map(|k| lowest + TAU * k as f64)
                    .take_while(|&v| v <= hi)
                    .collect()
            })
            .collect();
        let mut index = [0usize; NQ];
        loop {
            let q = Q::from_fn(|i, _| values[i][index[i]]);
            add(assess(arm, q), &mut found);
            let Some(i) = (0..NQ).find(|&i| index[i] + 1 < values[i].len()) else {
                break;
            };
            index[i] += 1;
            index[..i].fill(0);
        }
    }
    found
}

/// The start branch q(0) for `start` and the branch at `goal` (module documentation): the closest pair in
/// joint space among those meeting `criteria` and `admissible` (the caller's test of a configuration: the
/// arm clear of the scene, say), else (no such pair) the pair whose worse member has the largest limit
/// margin. `goals` are the goal's [`solutions`] (the caller keeps them). `None` if either pose has no
/// solution within the limits.
pub fn choose_start(
    arm: &SerialArm<NQ>,
    start: &Pose,
    goals: &[Solution],
    criteria: &BranchCriteria,
    admissible: impl Fn(&Q) -> bool,
) -> Option<(Solution, Solution)> {
    let starts = solutions(arm, start);
    let good = |s: &Solution| criteria.admits(s) && admissible(&s.q);
    let pairs = || {
        starts
            .iter()
            .flat_map(|s| goals.iter().map(move |g| (*s, *g)))
    };
    let closest = pairs()
        .filter(|(s, g)| good(s) && good(g))
        .min_by(|a, b| (a.0.q - a.1.q).norm().total_cmp(&(b.0.q - b.1.q).norm()));
    closest.or_else(|| {
        pairs().max_by(|a, b| {
            let worse = |p: &(Solution, Solution)| p.0.limit_margin.min(p.1.limit_margin);
            worse(a).total_cmp(&worse(b))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;
    use nalgebra::Vector3;

    fn arm() -> SerialArm<NQ> {
        let robot = Robot::from_toml_str(crate::robot::generated::ROBOT_TOML).unwrap();
        SerialArm::new(&robot).unwrap()
    }

    #[test]
    fn every_solution_reaches_the_pose_within_the_limits() {
        let arm = arm();
        let q = Q::from([0.3, 0.6, -2.2, 0.4, 0.9, 1.0]);
        let pose = arm.end_effector(&q);
        let target = Pose {
            position: pose.translation.vector,
            rotation: *pose.rotation.matrix(),
        };
        let found = solutions(&arm, &target);
        // The PUMA has up to 8 branches (here the wrist flips and one shoulder side fall outside the limits of
        // q₄ and q₁), and q₆'s 2π copies.
        assert!(found.len() >= 2, "{} solutions", found.len());
        assert!(found.iter().any(|s| (s.q - q).amax() < 1e-8));
        for s in &found {
            let p = arm.end_effector(&s.q);
            assert!((p.translation.vector - target.position).norm() < 1e-10);
            assert!(crate::scenario::angle_between(p.rotation.matrix(), &target.rotation) < 1e-8);
            assert!(s.limit_margin >= 0.0);
        }
    }

    #[test]
    fn the_chosen_pair_is_close_in_joint_space() {
        let arm = arm();
        let pose = |q: [f64; 6]| {
            let p = arm.end_effector(&Q::from(q));
            Pose {
                position: p.translation.vector,
                rotation: *p.rotation.matrix(),
            }
        };
        let (s, g) = choose_start(
            &arm,
            &pose([0.3, 0.6, -2.2, 0.4, 0.9, 1.0]),
            &solutions(&arm, &pose([0.5, 0.7, -2.0, 0.3, 1.1, 1.2])),
            &BranchCriteria::default(),
            |_| true,
        )
        .unwrap();
        assert!((s.q - g.q).norm() < 1.0, "{} vs {}", s.q, g.q);
    }

    #[test]
    fn every_combination_of_2pi_copies_is_a_solution() {
        // Five of the UR5's joints span 4π (the elbow 2π): a solution has a copy for every choice of q_i or
        // q_i ± 2π within the limits, several joints at once.
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/codegen/robots/ur5.toml");
        let ur5 = SerialArm::new(&Robot::load(path).unwrap()).unwrap();
        let q = Q::from([0.5, -1.4, 1.6, -1.77, -1.57, 0.3]);
        let pose = ur5.end_effector(&q);
        let target = Pose {
            position: pose.translation.vector,
            rotation: *pose.rotation.matrix(),
        };
        let found = solutions(&ur5, &target);
        let has = |q: &Q| found.iter().any(|s| (s.q - q).amax() < 1e-8);
        assert!(has(&q));
        let limits = ur5.limits();
        let mut copies = 0;
        for mask in 0..64u32 {
            let copy = Q::from_fn(|i, _| {
                let shift = if mask & (1 << i) != 0 { TAU } else { 0.0 };
                q[i] - shift * q[i].signum()
            });
            if (0..NQ).all(|i| copy[i] >= limits.q_min[i] && copy[i] <= limits.q_max[i]) {
                assert!(has(&copy), "copy {mask:06b} missing: {copy}");
                copies += 1;
            }
        }
        assert_eq!(
            copies, 32,
            "q₁, q₂, q₄, q₅, q₆ each have one copy within ±2π"
        );
        for s in &found {
            let p = ur5.end_effector(&s.q);
            assert!((p.translation.vector - target.position).norm() < 1e-10);
        }
    }

    #[test]
    fn an_unreachable_pose_has_no_solution() {
        let arm = arm();
        let target = Pose {
            position: Vector3::new(3.0, 0.0, 0.0),
            rotation: Matrix3::identity(),
        };
        assert!(solutions(&arm, &target).is_empty());
    }
}
