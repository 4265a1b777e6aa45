//! The targets p(0), p_d1 and p_d2 of `[targets]` and the workspace sphere of β₀, in the base frame; the
//! checks of p_d1 and p_d2 (those of p(0) are [`super::start`]'s, shared with other starts).

use nalgebra::{IsometryMatrix3, SVector, Vector3};

use super::file::{PoseSection, ScenarioFile, StartSection, finite3};
use super::geometry::{Geometry, bad_region_containing, obstacle_containing};
use super::orientation::rotation;
use super::placement::{point_to_base, rotation_to_base};
use super::{ScenarioError, invalid};
use crate::robot::ik::Pose;
use crate::robot::model::NQ;
use crate::surface::BeltZone;
use crate::validate::positive;

/// The file's targets and workspace sphere, in the base frame.
pub(super) struct Targets {
    /// p(0) and R(0), or q(0), checked with the arm later ([`super::start::check_start`]).
    pub start: Start,
    /// p_d1 and R_d1.
    pub approach: Pose,
    /// p_d2 and R_d2.
    pub surface: Pose,
    /// The centre of the workspace sphere of β₀.
    pub workspace_center: Vector3<f64>,
    /// Its radius, m.
    pub workspace_radius: f64,
}

impl Targets {
    /// `[targets]` and `[workspace]`, with the checks of p_d1 and p_d2.
    pub(super) fn read(
        file: &ScenarioFile,
        base: &IsometryMatrix3<f64>,
        geometry: &Geometry,
        belt: &BeltZone,
    ) -> Result<Targets, ScenarioError> {
        let t = &file.targets;
        let start = Start::read(&t.start, base)?;
        let approach = pose("targets.approach", &t.approach, base)?;
        let surface = pose("targets.surface", &t.surface, base)?;
        for (field, name, p) in [
            ("targets.approach.position", "p_d1", &approach.position),
            ("targets.surface.position", "p_d2", &surface.position),
        ] {
            if let Some(k) = obstacle_containing(&geometry.obstacles, p) {
                return Err(invalid(field, format!("{name} is inside obstacles[{k}]")));
            }
        }
        if geometry.surface.implicit(&approach.position) >= 0.0 {
            return Err(invalid(
                "targets.approach.position",
                "p_d1 must be inside the surface (§III-C: the approach aims through it)",
            ));
        }
        check_surface_target(&surface, geometry, belt, file.convergence.position_m)?;
        let workspace_center = finite3("workspace.center", file.workspace.center)?;
        let workspace_radius = positive("workspace.radius", file.workspace.radius)?;
        let workspace_center = point_to_base(base, &workspace_center);
        check_in_workspace(
            "p_d1",
            &approach.position,
            &workspace_center,
            workspace_radius,
        )?;
        Ok(Targets {
            start,
            approach,
            surface,
            workspace_center,
            workspace_radius,
        })
    }
}

/// The start as the file gives it: a pose to solve for, or the joint angles a robot reports.
#[derive(Debug, Clone, Copy)]
pub(super) enum Start {
    /// p(0) and R(0), base frame: q(0) is the inverse-kinematics branch chosen with p_d2's.
    Pose(Pose),
    /// q(0) itself, rad (`targets.start.q`), checked against the joint limits with the arm.
    Joints(SVector<f64, NQ>),
}

impl Start {
    /// `targets.start`: exactly one of a pose (`position` with `rpy` or `zyz`) and `q`.
    fn read(s: &StartSection, base: &IsometryMatrix3<f64>) -> Result<Start, ScenarioError> {
        const FIELD: &str = "targets.start";
        let pose_given = s.position.is_some() || s.rpy.is_some() || s.zyz.is_some();
        match (s.q, s.position) {
            (Some(_), _) if pose_given => Err(invalid(
                FIELD,
                "give either the joint angles `q` or the pose `position` with `rpy`/`zyz`, not both",
            )),
            (Some(q), _) => {
                crate::validate::finite_all("targets.start.q", &q)?;
                Ok(Start::Joints(SVector::from(q)))
            }
            (None, Some(position)) => pose(
                FIELD,
                &PoseSection {
                    position,
                    rpy: s.rpy,
                    zyz: s.zyz,
                },
                base,
            )
            .map(Start::Pose),
            (None, None) => Err(invalid(
                FIELD,
                "give the joint angles `q` (rad) or the pose `position` (m) with `rpy`/`zyz` (rad)",
            )),
        }
    }
}

/// A pose of `[targets]` (world frame: a finite position, one orientation) in the base frame.
fn pose(field: &str, p: &PoseSection, base: &IsometryMatrix3<f64>) -> Result<Pose, ScenarioError> {
    let position = finite3(&format!("{field}.position"), p.position)?;
    let r = rotation(field, p.rpy, p.zyz)?;
    Ok(Pose {
        position: point_to_base(base, &position),
        rotation: rotation_to_base(base, &r),
    })
}

/// p_d2 must be in the belt (0 < h < 2δ), on g′ within `convergence.position_m` (> 0; mode B converges to
/// p_d2 within it while pressing with F^d, that is on g′), and in no bad region.
fn check_surface_target(
    target: &Pose,
    geometry: &Geometry,
    belt: &BeltZone,
    position_m: f64,
) -> Result<(), ScenarioError> {
    const FIELD: &str = "targets.surface.position";
    let delta = belt.delta();
    let h = belt.h_exact(&geometry.surface, &target.position);
    if !(h > 0.0 && h < 2.0 * delta) {
        return Err(invalid(
            FIELD,
            format!(
                "p_d2 must be in the belt, 0 < h < 2*delta = {} m, got h = {h:.4} m",
                2.0 * delta
            ),
        ));
    }
    let on_g_prime = positive("convergence.position_m", position_m)?;
    let off_g_prime = h - delta;
    if off_g_prime.abs() > on_g_prime {
        return Err(invalid(
            FIELD,
            format!(
                "p_d2 must be on g' (§IV-B: eps_perp = {:.4} m inside the surface, where the force is F^d) \
                 within convergence.position_m = {on_g_prime} m, but it is {:.2} mm {} g'",
                belt.eps_perp(),
                off_g_prime.abs() * 1e3,
                if off_g_prime > 0.0 {
                    "outside"
                } else {
                    "inside"
                }
            ),
        ));
    }
    if let Some((k, d)) = bad_region_containing(&geometry.bad_regions, &target.position) {
        return Err(invalid(
            FIELD,
            format!(
                "p_d2 is inside bad_regions[{k}], {d:.4} m from its centre (radius {} m)",
                geometry.bad_regions[k].radius
            ),
        ));
    }
    Ok(())
}

/// The workspace sphere of β₀ (§III-C; `center`, `radius`, base frame) must contain the target `name` at
/// `p`: β₀ is negative outside it.
pub(super) fn check_in_workspace(
    name: &str,
    p: &Vector3<f64>,
    center: &Vector3<f64>,
    radius: f64,
) -> Result<(), ScenarioError> {
    let distance = (p - center).norm();
    if distance >= radius {
        return Err(invalid(
            "workspace.radius",
            format!(
                "the workspace sphere of beta_0 (§III-C) must contain {name}, which is {distance:.4} m \
                 from workspace.center"
            ),
        ));
    }
    Ok(())
}
