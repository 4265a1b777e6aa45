//! Branch selection: the inverse-kinematics solutions of the file's p(0) and p_d2 ([`solve`]), and the
//! branch of p_d2 a start converges to ([`branch_in_cell`]): the solution at p_d2, in q(0)'s singularity
//! cell, that the navigation functions can take the arm to (the joint term's q*).

use nalgebra::{IsometryMatrix3, SVector};

use super::contacts::{Contacts, joints, touched_factor};
use super::start::{StartScene, check_joint_limits, check_start, pose_at};
use super::targets::{Start, Targets};
use super::{ScenarioError, Tracking, component, invalid, tracking};
use crate::navigation::params::NavParams;
use crate::robot::arm::SerialArm;
use crate::robot::cell::SingularityCell;
use crate::robot::ik::{self, BranchCriteria, Pose, Solution};
use crate::robot::model::NQ;

/// The file's start and p_d2 in joint space.
pub(super) struct Branches {
    /// p(0) and R(0): the file's pose, or the pose at its joint angles.
    pub start: Pose,
    /// q(0), the chosen branch of p(0).
    pub q0: Solution,
    /// The branch at p_d2 a run from q(0) converges to.
    pub q_surface_target: Solution,
    /// Every solution of p_d2 within the joint limits.
    pub surface_target_solutions: Vec<Solution>,
}

/// The file's q(0) and p_d2's branch: q(0) chosen together with the branch at p_d2 ([`ik::choose_start`])
/// and checked as every start is ([`check_start`]); the arm clear of everything at that branch of p_d2; the
/// branch the run steers to in q(0)'s cell ([`branch_in_cell`]); and the tracking path reachable from it
/// and clear of the obstacles and the surface (bad regions excepted: the path may cross one).
pub(super) fn solve(
    s: &StartScene<'_>,
    targets: &Targets,
    tracking: Option<&Tracking>,
    base: &IsometryMatrix3<f64>,
) -> Result<Branches, ScenarioError> {
    let arm = s.contacts.arm;
    let surface_target_solutions = ik::solutions(arm, &targets.surface);
    let (start, q0) = match targets.start {
        Start::Pose(start) => {
            let (q0, nearest_target) = choose_start(
                arm,
                s.contacts,
                &start,
                &targets.surface,
                &surface_target_solutions,
            )?;
            check_start(s, &start, &q0.q)?;
            if let Some(what) = s.contacts.first(&nearest_target.q, |_| true) {
                return Err(invalid(
                    "targets.surface",
                    format!(
                        "the arm at p_d2 (q = {}) is in collision: {what}",
                        joints(&nearest_target.q)
                    ),
                ));
            }
            (start, q0)
        }
        Start::Joints(q) => {
            check_joint_limits(arm, &q)?;
            let start = pose_at(arm, &q);
            check_start(s, &start, &q)?;
            if surface_target_solutions.is_empty() {
                return Err(invalid(
                    "targets.surface",
                    "the arm cannot reach p_d2: no inverse-kinematics solution within the joint limits",
                ));
            }
            (start, ik::assess(arm, q))
        }
    };
    let q_surface_target =
        branch_in_cell(arm, s.contacts, s.params, &surface_target_solutions, &q0.q)?;
    if let Some(tr) = tracking {
        let samples = tracking::check_path(arm, tr, &q_surface_target, base)?;
        tracking::check_path_clear(s.contacts, s.params, &samples)?;
    }
    Ok(Branches {
        start,
        q0,
        q_surface_target,
        surface_target_solutions,
    })
}

/// q(0) for p(0) = `start`, with the branch at p_d2 = `surface_target` among its `solutions` that it was
/// chosen with ([`ik::choose_start`]), among the branches clear of the scene. Both poses must have a
/// solution within the joint limits; the error
/// names the one that has none.
fn choose_start(
    arm: &SerialArm<NQ>,
    contacts: &Contacts<'_>,
    start: &Pose,
    surface_target: &Pose,
    solutions: &[Solution],
) -> Result<(Solution, Solution), ScenarioError> {
    // Branches where the arm touches the scene are not candidates: the start's check would refuse them.
    // Without a clear pair the choice is made among them all, so that the checks after it name what
    // touches what at the closest pair.
    let clear = |q: &SVector<f64, NQ>| contacts.first(q, |_| true).is_none();
    let criteria = BranchCriteria::default();
    ik::choose_start(arm, start, solutions, &criteria, clear)
        .filter(|(s, g)| clear(&s.q) && clear(&g.q))
        .or_else(|| ik::choose_start(arm, start, solutions, &criteria, |_| true))
        .ok_or_else(|| {
            let (field, name, pose) = if ik::solutions(arm, start).is_empty() {
                ("targets.start", "p(0)", start)
            } else {
                ("targets.surface", "p_d2", surface_target)
            };
            invalid(
                field,
                format!(
                    "the arm cannot reach {name}: no inverse-kinematics solution within the joint \
                 limits for this position and orientation ({:.3} m from the robot's base)",
                    pose.position.norm()
                ),
            )
        })
}

/// The branch of p_d2, among its `solutions`, that a run from `q0` can converge to: no run leaves its
/// singularity cell (the singularity factors vanish on the cell's boundary), so among the solutions in the
/// connected part of q0's cell that holds q0 (src/scenario/component.rs), those keeping
/// [`BranchCriteria::default`], clear of every obstacle and the surface, and with every factor family of β
/// positive, the closest to q0 in joint space. [`ScenarioError::Unreachable`] (the cell and why) if there is none.
pub(super) fn branch_in_cell(
    arm: &SerialArm<NQ>,
    contacts: &Contacts<'_>,
    params: &NavParams,
    solutions: &[Solution],
    q0: &SVector<f64, NQ>,
) -> Result<Solution, ScenarioError> {
    let cell = SingularityCell::of(arm, q0);
    let unreachable = |reason: String| ScenarioError::Unreachable {
        cell: cell.to_string(),
        reason,
    };
    let mut in_cell: Vec<&Solution> = solutions
        .iter()
        .filter(|s| SingularityCell::of(arm, &s.q) == cell)
        .collect();
    if in_cell.is_empty() {
        return Err(unreachable(format!(
            "none of its {} solutions within the joint limits is in this cell",
            solutions.len()
        )));
    }
    // Closest first: the first that passes every test is the branch, and the part's floods are made only
    // for candidates nearer than it.
    in_cell.sort_by(|a, b| (a.q - q0).norm().total_cmp(&(b.q - q0).norm()));
    let part = component::CellPart::new(arm, q0);
    let criteria = BranchCriteria::default();
    let mut closest_connected: Option<&Solution> = None;
    let mut last: Option<String> = None;
    for s in in_cell {
        if !part.holds(&s.q) {
            continue;
        }
        closest_connected.get_or_insert(s);
        if !criteria.admits(s) {
            continue;
        }
        if let Some(what) = contacts.first(&s.q, |_| true) {
            last = Some(format!("the arm there is in collision: {what}"));
            continue;
        }
        // φ must be defined at its own minimum: a link sphere inside the surface's conservative bound
        // makes a factor negative at q*, and the flow stops short of it (random targets on the PUMA's far
        // side, where the forearm lies along the ellipsoid, stalled 15–35 mm off the surface).
        if let Some((name, value)) = touched_factor(contacts, params, &s.q, true) {
            last = Some(format!(
                "the navigation function's {name} factor is not positive at its solution there, q = {} \
                 (beta = {value:.3e})",
                joints(&s.q)
            ));
            continue;
        }
        return Ok(*s);
    }
    let Some(first) = closest_connected else {
        return Err(unreachable(String::from(
            "q(0) is in a part of the cell that the singularities separate from p_d2's solutions there \
             (no path of the joints from one part to the other keeps the cell's signs)",
        )));
    };
    Err(unreachable(last.unwrap_or_else(|| {
        format!(
            "its solution there, q = {}, is {:.3} rad from a joint limit (at least {} needed) or has a \
             smallest singular value of {:.3} (at least {} needed)",
            joints(&first.q),
            first.limit_margin,
            criteria.limit_margin,
            first.sigma_min,
            criteria.sigma_min
        )
    })))
}
