//! The tracking task of `[tracking]`: the reference p_d(t) on g′ from p_d2 through `via` to `to`, its
//! orientation and tolerances; and the checks of the reference and of the arm along it.

use nalgebra::{IsometryMatrix3, Matrix3, SVector, Vector3};

use super::contacts::{Contacts, touched_factor};
use super::file::{SlowdownSection, TrackingSection, finite3};
use super::geometry::{Geometry, bad_region_containing, obstacle_containing};
use super::orientation::rotation;
use super::path_margins::MarginCheck;
use super::placement::{point_to_base, rotation_to_base};
use super::{ScenarioError, Tracking, invalid};
use crate::control::{ForceProfile, ParameterCurve, Slowdown, Trajectory, surface_parameters};
use crate::navigation::params::NavParams;
use crate::plant::monitor::{BadRegion, Target};
use crate::robot::arm::SerialArm;
use crate::robot::ik::{self, Pose, Solution};
use crate::robot::model::NQ;
use crate::surface::{BeltZone, Ellipsoid};
use crate::validate::{non_negative, positive};

/// Samples of the tracking path checked for clearance.
const PATH_CHECKS: usize = 60;

/// Inverse-kinematics solutions per clearance sample, checked for reachability and p_d2's margins
/// (src/scenario/path_margins.rs): a close pass by a singularity lasts a fraction of a clearance step.
const MARGIN_STEPS: usize = 10;

/// `[tracking]`, starting at p_d2 (`surface_target`) with the force `force`; R_tr is R_d2 when the section
/// gives no orientation. The reference is checked against the obstacles and bad regions
/// ([`check_reference`]); the arm along it is checked once p_d2's branch is known ([`check_path`]).
pub(super) fn read(
    tr: &TrackingSection,
    base: &IsometryMatrix3<f64>,
    geometry: &Geometry,
    belt: &BeltZone,
    surface_target: &Pose,
    force: ForceProfile,
) -> Result<Tracking, ScenarioError> {
    let surface = &geometry.surface;
    let duration = positive("tracking.duration_s", tr.duration_s)?;
    let rotation: Matrix3<f64> = match (tr.rpy, tr.zyz) {
        (None, None) => surface_target.rotation,
        (rpy, zyz) => rotation_to_base(base, &rotation("tracking", rpy, zyz)?),
    };
    let start = surface_parameters(surface, &surface_target.position, 0.0);
    let on_surface = |field: &str, v: [f64; 3]| on_surface(field, v, base, surface, belt.delta());
    let via = tr
        .via
        .map(|v| on_surface("tracking.via", v))
        .transpose()?
        .map(|v| surface_parameters(surface, &v, start[0]));
    let to = on_surface("tracking.to", tr.to)?;
    let end = surface_parameters(surface, &to, via.unwrap_or(start)[0]);
    let curve = ParameterCurve { start, via, end };
    let tracking = Tracking {
        trajectory: Trajectory::new(*surface, curve, duration, force).with_slowdown(
            tr.slow_near_bad_regions
                .as_ref()
                .map(slowdown)
                .transpose()?,
        ),
        rotation,
        tolerance: positive("tracking.tolerance_m", tr.tolerance_m)?,
        exclusion_margin: non_negative("tracking.exclusion_margin_m", tr.exclusion_margin_m)?,
        rejoin: non_negative("tracking.rejoin_s", tr.rejoin_s)?,
        settle: non_negative("tracking.settle_s", tr.settle_s)?,
    };
    check_reference(&tracking, &geometry.obstacles, &geometry.bad_regions, base)?;
    Ok(tracking)
}

/// `tracking.slow_near_bad_regions`: σ_min in (0, 1], d₀ > 0.
fn slowdown(s: &SlowdownSection) -> Result<Slowdown, ScenarioError> {
    let field = "tracking.slow_near_bad_regions";
    if !(s.speed > 0.0 && s.speed <= 1.0) {
        return Err(invalid(
            &format!("{field}.speed"),
            format!(
                "must be in (0, 1] (a fraction of the time law's speed), got {}",
                s.speed
            ),
        ));
    }
    Ok(Slowdown {
        speed: s.speed,
        within: positive(&format!("{field}.within_m"), s.within_m)?,
    })
}

/// A node of the path (`via`, `to`; world frame) must be within δ of the surface: the path runs on g′
/// through its foot point, and a point far from the surface is a typo, not a path. The node in the base
/// frame.
fn on_surface(
    field: &str,
    v: [f64; 3],
    base: &IsometryMatrix3<f64>,
    surface: &Ellipsoid,
    delta: f64,
) -> Result<Vector3<f64>, ScenarioError> {
    let p = point_to_base(base, &finite3(field, v)?);
    let distance = surface.foot_point(&p).signed_distance;
    if distance.abs() > delta {
        return Err(invalid(
            field,
            format!(
                "the trajectory would leave the surface: this point is {:.4} m {} it, more than \
                 belt.delta = {delta} m (the path runs on g' through its foot point)",
                distance.abs(),
                if distance > 0.0 { "outside" } else { "inside" }
            ),
        ));
    }
    Ok(p)
}

/// `tracking` moved to start at the new surface target `target` (base frame) instead of `from`, its `via`
/// and `to` kept. An R_tr equal to the old R_d2 (the file gave no `tracking.rpy`/`zyz`) becomes the new one.
pub(super) fn retarget(tracking: &mut Tracking, surface: &Ellipsoid, from: &Pose, target: &Pose) {
    if tracking.rotation == from.rotation {
        tracking.rotation = target.rotation;
    }
    let old = *tracking.trajectory.curve();
    let start = surface_parameters(surface, &target.position, old.start[0]);
    // Each node's longitude within π of the one before, as `read` takes them.
    let near = |s: [f64; 2], before: [f64; 2]| {
        let turns = ((s[0] - before[0]) / std::f64::consts::TAU).round();
        [s[0] - turns * std::f64::consts::TAU, s[1]]
    };
    let via = old.via.map(|v| near(v, start));
    let end = near(old.end, via.unwrap_or(start));
    tracking.trajectory = Trajectory::new(
        *surface,
        ParameterCurve { start, via, end },
        tracking.trajectory.duration(),
        *tracking.trajectory.force(),
    )
    .with_slowdown(tracking.trajectory.slowdown().copied());
}

/// The reference p_d(t) must stay out of every obstacle, and must not end inside a bad region: the end
/// effector goes round one the path crosses (as the paper's does), but could never reach an end inside one.
fn check_reference(
    tracking: &Tracking,
    obstacles: &[Ellipsoid],
    bad_regions: &[BadRegion],
    base: &IsometryMatrix3<f64>,
) -> Result<(), ScenarioError> {
    let trajectory = &tracking.trajectory;
    for k in 0..=PATH_CHECKS {
        let t = trajectory.duration() * k as f64 / PATH_CHECKS as f64;
        let p = trajectory.position(t);
        if let Some(j) = obstacle_containing(obstacles, &p) {
            let world = base * nalgebra::Point3::from(p);
            return Err(invalid(
                "tracking.to",
                format!(
                    "the reference at t = {t:.2} s, world ({:.3}, {:.3}, {:.3}) m, is inside obstacles[{j}]",
                    world.x, world.y, world.z
                ),
            ));
        }
    }
    let end = trajectory.position(trajectory.duration());
    if let Some((j, d)) = bad_region_containing(bad_regions, &end) {
        return Err(invalid(
            "tracking.to",
            format!(
                "the trajectory ends inside bad_regions[{j}], {d:.4} m from its centre (radius {} m): it may \
                 cross a bad region, not stop in one",
                bad_regions[j].radius
            ),
        ));
    }
    Ok(())
}

/// Every sampled reference point of the tracking path must be reachable with R_tr within the joint limits,
/// by continuation from the branch at p_d2, and keep p_d2's margins from the joint limits and the
/// singularities ([`MarginCheck`]); the clearance samples' times and configurations.
pub(super) fn check_path(
    arm: &SerialArm<NQ>,
    tracking: &Tracking,
    from: &Solution,
    base: &IsometryMatrix3<f64>,
) -> Result<Vec<(f64, SVector<f64, NQ>)>, ScenarioError> {
    let trajectory = &tracking.trajectory;
    let mut q = from.q;
    let mut margins = MarginCheck::new(arm, from);
    let mut samples = Vec::with_capacity(PATH_CHECKS + 1);
    let steps = PATH_CHECKS * MARGIN_STEPS;
    for k in 0..=steps {
        let t = trajectory.duration() * k as f64 / steps as f64;
        let target = Pose {
            position: trajectory.position(t),
            rotation: tracking.rotation,
        };
        match ik::solve_from(arm, &target, &q) {
            Some(s) => {
                q = s.q;
                margins.at(t, &q)?;
                if k % MARGIN_STEPS == 0 {
                    samples.push((t, q));
                }
            }
            None => {
                let world = base * nalgebra::Point3::from(target.position);
                return Err(invalid(
                    "tracking.to",
                    format!(
                        "the reference at t = {t:.2} s, world ({:.3}, {:.3}, {:.3}) m, is out of the arm's reach \
                         within its joint limits",
                        world.x, world.y, world.z
                    ),
                ));
            }
        }
    }
    Ok(samples)
}

/// The arm along the tracking path's samples ([`check_path`]) must be clear of the obstacles and the surface,
/// and every factor family of β but the bad regions' positive (φ_tr is not defined where one is not).
pub(super) fn check_path_clear(
    contacts: &Contacts<'_>,
    params: &NavParams,
    samples: &[(f64, SVector<f64, NQ>)],
) -> Result<(), ScenarioError> {
    for (t, q) in samples {
        if let Some(what) = contacts.first(q, |target| !matches!(target, Target::BadRegion(_))) {
            return Err(invalid(
                "tracking.to",
                format!(
                    "the arm following the reference at t = {t:.2} s is in collision: {what} \
                     (crossing a bad region is allowed, touching an obstacle or the surface is not)"
                ),
            ));
        }
        if let Some((name, value)) = touched_factor(contacts, params, q, false) {
            return Err(invalid(
                "tracking.to",
                format!(
                    "the arm following the reference at t = {t:.2} s leaves the navigation function's \
                     free space: its {name} factor is {value:.3e}"
                ),
            ));
        }
    }
    Ok(())
}
