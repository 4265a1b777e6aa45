//! The part of a scenario's surface its arm can press on from a base placement (`surfnav place`): points
//! spread over the ellipsoid, each on g′ (ε⊥ inside the surface, where p_d2 lies) with the tool along the
//! inward normal −N, judged by the checks p_d2 gets ([`super::branch::branch_in_cell`]): an
//! inverse-kinematics solution within the joint limits that keeps [`BranchCriteria::default`] (a margin
//! from every limit, σ_min above its floor) with the arm clear of the obstacles, the surface and the bad
//! regions. It needs only the file's robot, base and scene, not a start or p_d2 the arm can reach, so it
//! answers where to put the base before a scenario runs.
//!
//! The tool's roll about N is R_d2's: its x axis projected onto the tangent plane (any tangent where R_d2's
//! x axis is along N).

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

use super::contacts::Contacts;
use super::file::ScenarioFile;
use super::{ScenarioError, build, geometry};
use crate::robot::cell::SingularityCell;
use crate::robot::ik::{self, BranchCriteria, Pose, Solution};
use crate::validate;

/// What a surface point is, from the base placement.
#[derive(Debug, Clone, PartialEq)]
pub enum PointStatus {
    /// Some solution keeps the margins with the arm clear; the singularity cells that hold one.
    Reachable(Vec<SingularityCell>),
    /// Inside an obstacle (a table under the surface, say): never a target.
    InObstacle,
    /// Inside a bad region: never pressed on.
    InBadRegion,
    /// No inverse-kinematics solution within the joint limits.
    OutOfReach,
    /// Solutions, but none keeps the joint-limit margin and the σ_min floor.
    Marginal,
    /// Solutions that keep the margins, but the arm collides at every one.
    Collides,
}

impl PointStatus {
    /// The status as the CSV writes it.
    pub fn name(&self) -> &'static str {
        match self {
            PointStatus::Reachable(_) => "reachable",
            PointStatus::InObstacle => "in-obstacle",
            PointStatus::InBadRegion => "in-bad-region",
            PointStatus::OutOfReach => "out-of-reach",
            PointStatus::Marginal => "marginal",
            PointStatus::Collides => "collides",
        }
    }
}

/// One point of the surface, world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachPoint {
    /// On g′, m.
    pub position: Vector3<f64>,
    /// The outward normal N there.
    pub normal: Vector3<f64>,
    /// What it is from the base.
    pub status: PointStatus,
    /// Among the solutions that keep the margins and are clear, the largest joint-limit margin (rad) and
    /// the largest σ_min; `None` unless reachable.
    pub best: Option<(f64, f64)>,
}

/// The surface from one base placement.
#[derive(Debug, Clone)]
pub struct Reach {
    /// The scenario's name.
    pub name: String,
    /// The robot file's name.
    pub robot: String,
    /// The base, world frame: position (m) and roll, pitch, yaw (rad).
    pub base_position: [f64; 3],
    /// See [`Reach::base_position`].
    pub base_rpy: [f64; 3],
    /// The points, in the order of the spiral that spreads them.
    pub points: Vec<ReachPoint>,
    /// The file's p_d2 (with its own R_d2), judged as the points.
    pub surface_target: ReachPoint,
}

/// [`Reach`] of the scenario `text` (a relative robot file taken from `dir`) with `n` points, its base's
/// position and roll-pitch-yaw replaced by `base_position` and `base_rpy` where given.
pub fn reach(
    text: &str,
    dir: Option<&Path>,
    base_position: Option<[f64; 3]>,
    base_rpy: Option<[f64; 3]>,
    n: usize,
) -> Result<Reach, ScenarioError> {
    let mut file: ScenarioFile = validate::from_toml(text)?;
    if let Some(position) = base_position {
        file.robot.base_position = position;
    }
    if let Some(rpy) = base_rpy {
        file.robot.base_rpy = rpy;
    }
    let read = build::read(&file, dir)?;
    let g = &read.geometry;
    let contacts = Contacts::new(
        &read.arm,
        &read.robot,
        &g.obstacles,
        &g.surface,
        &g.bad_regions,
    )?;
    let eps_perp = read.force.belt.eps_perp();
    let roll = read.targets.surface.rotation;
    let judge = |position: Vector3<f64>, normal: Vector3<f64>, rotation: Matrix3<f64>| {
        let (status, best) = if geometry::obstacle_containing(&g.obstacles, &position).is_some() {
            (PointStatus::InObstacle, None)
        } else if geometry::bad_region_containing(&g.bad_regions, &position).is_some() {
            (PointStatus::InBadRegion, None)
        } else {
            judge_pose(&contacts, &Pose { position, rotation })
        };
        ReachPoint {
            position: read.base.rotation * position + read.base.translation.vector,
            normal: read.base.rotation * normal,
            status,
            best,
        }
    };
    let points = spiral(n)
        .into_par_iter()
        .map(|(s1, s2)| {
            let normal = g.surface.normal(s1, s2);
            let position = g.surface.point(s1, s2) - normal * eps_perp;
            judge(position, normal, tool_along(&normal, &roll))
        })
        .collect();
    let target = &read.targets.surface;
    let target_normal = g
        .surface
        .normal_at(&target.position)
        .unwrap_or_else(Vector3::z);
    Ok(Reach {
        name: file.name.clone(),
        robot: read.robot.name.clone(),
        base_position: file.robot.base_position,
        base_rpy: file.robot.base_rpy,
        points,
        surface_target: judge(target.position, target_normal, target.rotation),
    })
}

/// The status of one tool pose and, when reachable, its best margins.
fn judge_pose(contacts: &Contacts<'_>, pose: &Pose) -> (PointStatus, Option<(f64, f64)>) {
    let solutions = ik::solutions(contacts.arm, pose);
    if solutions.is_empty() {
        return (PointStatus::OutOfReach, None);
    }
    let criteria = BranchCriteria::default();
    let kept: Vec<&Solution> = solutions.iter().filter(|s| criteria.admits(s)).collect();
    if kept.is_empty() {
        return (PointStatus::Marginal, None);
    }
    let clear: Vec<&Solution> = kept
        .into_iter()
        .filter(|s| contacts.first(&s.q, |_| true).is_none())
        .collect();
    if clear.is_empty() {
        return (PointStatus::Collides, None);
    }
    let mut cells: Vec<SingularityCell> = clear
        .iter()
        .map(|s| SingularityCell::of(contacts.arm, &s.q))
        .collect();
    cells.sort_by_key(ToString::to_string);
    cells.dedup();
    let margin = clear.iter().map(|s| s.limit_margin).fold(0.0, f64::max);
    let sigma = clear.iter().map(|s| s.sigma_min).fold(0.0, f64::max);
    (PointStatus::Reachable(cells), Some((margin, sigma)))
}

/// The rotation with its z axis (the tool's) along −N and its x axis `reference`'s projected onto the
/// tangent plane.
fn tool_along(normal: &Vector3<f64>, reference: &Matrix3<f64>) -> Matrix3<f64> {
    let z = -normal;
    let x = [reference.column(0).into_owned(), Vector3::x(), Vector3::y()]
        .into_iter()
        .map(|v| v - z * z.dot(&v))
        .find_map(|v| v.try_normalize(1e-6))
        .expect("x and y are not both along one unit vector");
    Matrix3::from_columns(&[x, z.cross(&x), z])
}

/// `n` (s₁, s₂) of the ellipsoid's parametrisation from a Fibonacci spiral on the unit sphere: evenly spread
/// directions, mapped by longitude and latitude.
fn spiral(n: usize) -> Vec<(f64, f64)> {
    let golden = std::f64::consts::PI * (3.0 - 5.0_f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
            (golden * k as f64, z.asin())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tool_frame_is_a_rotation_with_its_z_axis_along_minus_n() {
        let reference = *nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 1.1).matrix();
        for normal in [
            Vector3::z(),
            Vector3::new(1.0, -2.0, 0.5).normalize(),
            -Vector3::x(),
        ] {
            let r = tool_along(&normal, &reference);
            assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-12);
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            assert!((r.column(2) + normal).amax() < 1e-12);
        }
    }

    #[test]
    fn the_spiral_spreads_its_points_over_both_hemispheres() {
        let points = spiral(400);
        let upper = points.iter().filter(|(_, s2)| *s2 > 0.0).count();
        assert_eq!(upper, 200);
        assert!(
            points
                .iter()
                .all(|(_, s2)| s2.abs() < std::f64::consts::FRAC_PI_2)
        );
    }
}
