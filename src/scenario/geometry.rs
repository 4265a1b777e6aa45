//! The surface, the obstacles and the bad regions of the file, in the base frame, with their world-frame
//! drawings for the figures; and the point-in-shape tests the other checks use.

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Vector3};

use super::file::{BadRegionSection, ObstacleSection, ScenarioFile, SurfaceSection, finite3};
use super::placement::{point_to_base, rotation_to_base};
use super::{ScenarioError, invalid, rpy_of};
use crate::navigation::EllipsoidShape;
use crate::plant::monitor::BadRegion;
use crate::surface::Ellipsoid;
use crate::validate::{positive, positive_all};

/// A bad region as the figures draw it: centre (world frame) and radius, m.
type DrawnBall = (Vector3<f64>, f64);

/// The scene's shapes in the base frame, and as the figures draw them (world frame).
pub(super) struct Geometry {
    /// The surface of interest, with its stiffness K_e.
    pub surface: Ellipsoid,
    /// Workspace obstacles (their stiffness is unused).
    pub obstacles: Vec<Ellipsoid>,
    /// Bad regions.
    pub bad_regions: Vec<BadRegion>,
    /// The world-frame surface.
    drawn_surface: DrawnEllipsoid,
    /// The world-frame obstacles.
    drawn_obstacles: Vec<DrawnEllipsoid>,
    /// The world-frame bad regions: centre and radius.
    drawn_regions: Vec<DrawnBall>,
}

impl Geometry {
    /// `[surface]`, `[[obstacles]]` and `[[bad_regions]]`, checked and placed in the base frame `base`.
    pub(super) fn read(
        file: &ScenarioFile,
        base: &IsometryMatrix3<f64>,
    ) -> Result<Geometry, ScenarioError> {
        let (surface, drawn_surface) = surface(&file.surface, base)?;
        let (obstacles, drawn_obstacles) = obstacles(&file.obstacles, base)?;
        let (bad_regions, drawn_regions) = bad_regions(&file.bad_regions, &surface, base)?;
        Ok(Geometry {
            surface,
            obstacles,
            bad_regions,
            drawn_surface,
            drawn_obstacles,
            drawn_regions,
        })
    }

    /// The world-frame geometry of the figures, with the tracking tolerance ε of their band.
    pub(super) fn world(&self, epsilon: f64) -> WorldGeometry {
        WorldGeometry {
            surface: self.drawn_surface,
            obstacles: self.drawn_obstacles.clone(),
            bad_regions: self.drawn_regions.clone(),
            epsilon,
            arm: Vec::new(),
        }
    }
}

/// `[surface]`: a stiffness > 0 and a valid ellipsoid.
fn surface(
    s: &SurfaceSection,
    base: &IsometryMatrix3<f64>,
) -> Result<(Ellipsoid, DrawnEllipsoid), ScenarioError> {
    let stiffness = positive("surface.stiffness", s.stiffness)?;
    ellipsoid_in_base(
        "surface",
        base,
        finite3("surface.center", s.center)?,
        s.semi_axes,
        s.rpy,
        stiffness,
    )
}

/// `[[obstacles]]`: each a valid ellipsoid.
fn obstacles(
    sections: &[ObstacleSection],
    base: &IsometryMatrix3<f64>,
) -> Result<(Vec<Ellipsoid>, Vec<DrawnEllipsoid>), ScenarioError> {
    let mut obstacles = Vec::with_capacity(sections.len());
    let mut drawn = Vec::with_capacity(sections.len());
    for (k, o) in sections.iter().enumerate() {
        let field = format!("obstacles[{k}]");
        // An obstacle is rigid: the monitor reads only its shape, so its "stiffness" is a placeholder.
        let (e, d) = ellipsoid_in_base(
            &field,
            base,
            finite3(&format!("{field}.center"), o.center)?,
            o.semi_axes,
            o.rpy,
            1.0,
        )?;
        obstacles.push(e);
        drawn.push(d);
    }
    Ok((obstacles, drawn))
}

/// `[[bad_regions]]`: each a ball of radius > 0 whose centre is within its radius of the surface.
fn bad_regions(
    sections: &[BadRegionSection],
    surface: &Ellipsoid,
    base: &IsometryMatrix3<f64>,
) -> Result<(Vec<BadRegion>, Vec<DrawnBall>), ScenarioError> {
    let mut regions = Vec::with_capacity(sections.len());
    let mut drawn = Vec::with_capacity(sections.len());
    for (k, b) in sections.iter().enumerate() {
        let center = finite3(&format!("bad_regions[{k}].center"), b.center)?;
        let radius = positive(&format!("bad_regions[{k}].radius"), b.radius)?;
        // §IV-B: a bad region is a patch of the surface; a ball that misses it (a sign typed wrong) would
        // silently guard nothing.
        let distance = surface
            .foot_point(&point_to_base(base, &center))
            .signed_distance;
        if distance.abs() > radius {
            return Err(invalid(
                &format!("bad_regions[{k}].center"),
                format!(
                    "a bad region must lie on the surface: its centre is {:.4} m {} it, more than its radius {radius} m",
                    distance.abs(),
                    if distance > 0.0 { "outside" } else { "inside" }
                ),
            ));
        }
        regions.push(BadRegion {
            centre: point_to_base(base, &center),
            radius,
        });
        drawn.push((center, radius));
    }
    Ok((regions, drawn))
}

/// The world-frame ellipsoid (centre, axes, rpy) in the base frame, with stiffness `stiffness`: rpy finite,
/// semi-axes > 0, and whatever [`Ellipsoid::new`] requires.
fn ellipsoid_in_base(
    field: &str,
    base: &IsometryMatrix3<f64>,
    center: Vector3<f64>,
    axes: [f64; 3],
    rpy: [f64; 3],
    stiffness: f64,
) -> Result<(Ellipsoid, DrawnEllipsoid), ScenarioError> {
    let rpy = finite3(&format!("{field}.rpy"), rpy)?;
    positive_all(&format!("{field}.semi_axes"), &axes)?;
    let axes = Vector3::from(axes);
    let world_rotation = *Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z).matrix();
    let base_rotation = rotation_to_base(base, &world_rotation);
    let e = Ellipsoid::new(
        point_to_base(base, &center),
        axes,
        Vector3::from(rpy_of(&base_rotation)),
        stiffness,
    )
    .map_err(|error| invalid(field, error.to_string()))?;
    Ok((
        e,
        DrawnEllipsoid {
            center,
            axes,
            rotation: world_rotation,
        },
    ))
}

/// The navigation functions' view of an ellipsoid.
pub(super) fn shape(e: &Ellipsoid) -> EllipsoidShape {
    EllipsoidShape {
        center: e.centre(),
        axes: e.semi_axes(),
        rotation: e.rotation(),
    }
}

/// The first obstacle whose ellipsoid contains `p` (base frame).
pub(super) fn obstacle_containing(obstacles: &[Ellipsoid], p: &Vector3<f64>) -> Option<usize> {
    obstacles.iter().position(|o| o.implicit(p) <= 0.0)
}

/// The first bad region whose ball contains `p` (base frame), with the distance to its centre.
pub(super) fn bad_region_containing(
    regions: &[BadRegion],
    p: &Vector3<f64>,
) -> Option<(usize, f64)> {
    regions
        .iter()
        .map(|b| (p - b.centre).norm())
        .enumerate()
        .find(|&(k, d)| d <= regions[k].radius)
}

/// An ellipsoid to draw: centre, semi-axes, orientation (local → world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawnEllipsoid {
    /// Centre, m.
    pub center: Vector3<f64>,
    /// Semi-axes, m.
    pub axes: Vector3<f64>,
    /// Orientation, local → world.
    pub rotation: Matrix3<f64>,
}

/// The scene as the figures draw it, in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct WorldGeometry {
    /// The surface of interest.
    pub surface: DrawnEllipsoid,
    /// Workspace obstacles.
    pub obstacles: Vec<DrawnEllipsoid>,
    /// Bad regions: centre and radius, m.
    pub bad_regions: Vec<(Vector3<f64>, f64)>,
    /// The tracking tolerance ε, m (the band of the tracking-error figure).
    pub epsilon: f64,
    /// The arm at moments of a run, each a label and its chain (the base, every joint frame's origin and
    /// the end effector), m; empty until a run fills it in (the scenario's own has no run).
    pub arm: Vec<(String, Vec<Vector3<f64>>)>,
}
