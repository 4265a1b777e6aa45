//! The singularity measures of a robot's `[singularities]` table, for any serial arm (docs/singularities.md):
//! a_j is joint j's unit axis and o_j the point of joint j (DH: z_{j−1}, o_{j−1}; a general joint: R_{0j}·axis,
//! o_j), in the base frame, and
//!
//! ```text
//! s̃_w = (a_i × a_j)·a_k,  s_w² = ‖a_i × a_j‖²     wrist (axes i, j; sign axis k)
//! s_e = ((o_b − o_a) × (o_c − o_b))·a_k / L         elbow (points a, b, c; axis k), L at q = 0
//! s_s = (a_i × a_j)·(o_p − o_i)                     shoulder (axes i, j; point p)
//! ```
//!
//! As `codegen/model/singularities.py`; a DH file without a table gets [`SingularityTable::ANTHROPOMORPHIC`],
//! whose measures are the closed forms the generated code computes in link frames.

use super::chain::Poses;
use super::error::RobotError;
use super::file::Robot;
use super::singularities::SingularityTable;
use crate::autodiff::scalar::{Scalar, Vec3, cross, dot, norm2, sub};

/// An elbow length L below this (m): o_a and o_b on a_k's line, s_e undefined.
const MIN_LENGTH: f64 = 1e-9;

/// Twist angles closer than this to 0 (mod 2π) count as 0 in [`check_anthropomorphic`].
const ANGLE_TOLERANCE: f64 = 1e-12;

/// The signed measures at one configuration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Measures<T> {
    /// s̃_w = (a_i × a_j)·a_k.
    pub(crate) wrist: T,
    /// s_w² = ‖a_i × a_j‖².
    pub(crate) wrist_squared: T,
    /// s_e (m).
    pub(crate) elbow: T,
    /// s_s (m).
    pub(crate) shoulder: T,
}

/// A robot's singularity table with its constants: each general joint's axis in its frame and 1/L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Singularities<const N: usize> {
    table: SingularityTable,
    /// `Some(axes)` for general joints (axis j in link frame j), `None` for DH (z_{j−1}).
    general_axes: Option<[[f64; 3]; N]>,
    inverse_length: f64,
}

impl<const N: usize> Singularities<N> {
    /// The robot file's table, or for a DH file without one the anthropomorphic arm's (checked).
    /// `zero`: the arm's poses at q = 0, where the elbow length L is measured.
    pub(crate) fn new(robot: &Robot, zero: &Poses<f64, N>) -> Result<Self, RobotError> {
        let table = match robot.singularities {
            Some(table) => table,
            None => {
                check_anthropomorphic(robot)?;
                SingularityTable::ANTHROPOMORPHIC
            }
        };
        let general_axes = robot
            .links
            .iter()
            .map(|l| l.axis)
            .collect::<Option<Vec<_>>>()
            .map(|axes| std::array::from_fn(|j| axes[j]));
        let mut singularities = Singularities {
            table,
            general_axes,
            inverse_length: 1.0,
        };
        let lines = singularities.lines(zero);
        let [a, b, _] = table.elbow.points.map(|j| lines[j - 1].1);
        let length = norm2(&cross(&lines[table.elbow.axis - 1].0, &sub(&b, &a))).sqrt();
        if !length.is_finite() || length <= MIN_LENGTH {
            return Err(RobotError::NoSingularityModel(format!(
                "{}: singularities.elbow: the points of joints {} and {} lie on joint {}'s axis \
                 (L = {length} m), so the elbow measure is not defined",
                robot.name, table.elbow.points[0], table.elbow.points[1], table.elbow.axis
            )));
        }
        singularities.inverse_length = 1.0 / length;
        Ok(singularities)
    }

    /// (a_j, o_j) of joints 1 … N.
    fn lines<T: Scalar>(&self, poses: &Poses<T, N>) -> [(Vec3<T>, Vec3<T>); N] {
        std::array::from_fn(|j| match &self.general_axes {
            Some(axes) => {
                let (f, u) = (&poses.frames[j], &axes[j]);
                let axis = std::array::from_fn(|k| f.x[k] * u[0] + f.y[k] * u[1] + f.z[k] * u[2]);
                (axis, f.origin)
            }
            None if j == 0 => {
                let (zero, one) = (T::zero(), T::one());
                ([zero, zero, one], [zero; 3])
            }
            None => (poses.frames[j - 1].z, poses.frames[j - 1].origin),
        })
    }

    /// s̃_w, s_w², s_e and s_s at the poses.
    pub(crate) fn measures<T: Scalar>(&self, poses: &Poses<T, N>) -> Measures<T> {
        let lines = self.lines(poses);
        let (axis, point) = (|j: usize| lines[j - 1].0, |j: usize| lines[j - 1].1);
        let t = &self.table;
        let w = cross(&axis(t.wrist.axes[0]), &axis(t.wrist.axes[1]));
        let [a, b, c] = t.elbow.points.map(point);
        let plane = cross(&axis(t.shoulder.axes[0]), &axis(t.shoulder.axes[1]));
        Measures {
            wrist: dot(&w, &axis(t.wrist.sign_axis)),
            wrist_squared: norm2(&w),
            elbow: dot(&cross(&sub(&b, &a), &sub(&c, &b)), &axis(t.elbow.axis))
                * self.inverse_length,
            shoulder: dot(
                &plane,
                &sub(&point(t.shoulder.point), &point(t.shoulder.axes[0])),
            ),
        }
    }
}

/// Refuses a DH robot without a `[singularities]` table that the anthropomorphic closed forms do not
/// describe: 6 joints, joints 2 and 3 parallel (α₂ = 0), the wrist axes meeting at the wrist centre o₄
/// (a₄ = a₅ = d₅ = 0); and a general-joint robot without one. As `check_anthropomorphic` in
/// `codegen/model/obstacles.py`.
fn check_anthropomorphic(robot: &Robot) -> Result<(), RobotError> {
    let links = &robot.links;
    let refuse = |why: &str| {
        Err(RobotError::NoSingularityModel(format!(
            "{}: {why}",
            robot.name
        )))
    };
    if !links.iter().all(crate::robot::Link::is_dh) {
        return refuse(
            "a robot file with general joints needs a [singularities] table for the navigation functions \
             (docs/singularities.md)",
        );
    }
    if links.len() != 6 {
        return refuse(
            "the closed-form singularity factors need 6 joints, or a [singularities] table",
        );
    }
    // DH from here on: the check above makes every `unwrap_or_default` a no-op.
    let tau = std::f64::consts::TAU;
    let alpha = links[1].alpha.unwrap_or_default();
    if (alpha - tau * (alpha / tau).round()).abs() > ANGLE_TOLERANCE {
        return refuse(
            "the elbow factor needs joints 2 and 3 parallel (alpha of link 2 = 0), or a [singularities] table",
        );
    }
    if links[3].a != Some(0.0) || links[4].a != Some(0.0) || links[4].d != Some(0.0) {
        return refuse(
            "the wrist factors need a spherical wrist (a4 = a5 = d5 = 0), or a [singularities] table",
        );
    }
    Ok(())
}
