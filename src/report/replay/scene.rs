//! [`ReplayScene`]: what of a scenario the page needs beside the log, in the world frame. `surfnav run`
//! writes it as `scene.json`, so that a run's folder alone remakes the page (`surfnav replay DIR`).

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};
use serde::{Deserialize, Serialize};

use super::robot::RobotGeometry;
use crate::scenario::Scenario;
use crate::simulation::log::DrawnEllipsoid;

/// The `format` of the `scene.json` this version writes and reads.
const FORMAT: u32 = 1;

/// A rigid placement: translation and rotation (rows), world ← local.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFrame {
    /// Translation, m.
    pub position: [f64; 3],
    /// Rotation, rows.
    pub rotation: [[f64; 3]; 3],
}

/// An ellipsoid, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneEllipsoid {
    /// Centre, m.
    pub center: [f64; 3],
    /// Semi-axes along its local x, y, z, m.
    pub semi_axes: [f64; 3],
    /// Local → world, rows.
    pub rotation: [[f64; 3]; 3],
}

/// A bad region: a ball on the surface, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ball {
    /// Centre, m.
    pub center: [f64; 3],
    /// Radius, m.
    pub radius: f64,
}

/// The scene of a run, world frame (`scene.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplayScene {
    /// The file format's version.
    pub format: u32,
    /// The scenario's name.
    pub scenario: String,
    /// Its one line for people.
    pub description: String,
    /// `S:K` when the run started from start K of the sweep with seed S.
    pub start: Option<String>,
    /// The robot: whose kinematics, and the shapes on its frames.
    pub robot: RobotGeometry,
    /// The robot's base, world ← base.
    pub base: SceneFrame,
    /// The surface of interest.
    pub surface: SceneEllipsoid,
    /// Workspace obstacles.
    pub obstacles: Vec<SceneEllipsoid>,
    /// Bad regions.
    pub bad_regions: Vec<Ball>,
    /// p_d2, the surface target, m.
    pub surface_target: [f64; 3],
    /// The tracking tolerance ε, m.
    pub epsilon_m: f64,
}

/// A `scene.json` that cannot be read back: one line.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// Not JSON, or not the keys and types of a scene.
    #[error("not a scene surfnav run wrote: {0}")]
    Json(#[from] serde_json::Error),
    /// Another version's file.
    #[error("format {found}, this surfnav reads format {FORMAT}: rerun the scenario")]
    Format {
        /// The file's `format`.
        found: u32,
    },
    /// A value out of its range.
    #[error("{field}: {message}")]
    Invalid {
        /// The key, as a path (`obstacles[1].semi_axes`).
        field: String,
        /// What is wrong.
        message: String,
    },
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

fn ellipsoid(e: &DrawnEllipsoid) -> SceneEllipsoid {
    SceneEllipsoid {
        center: e.center.into(),
        semi_axes: e.axes.into(),
        rotation: rows(&e.rotation),
    }
}

impl ReplayScene {
    /// The scene of `scenario` (as it ran: with a sweep's start and target, say), `start` the sweep start it
    /// was drawn as, if any.
    pub fn of(scenario: &Scenario, start: Option<String>) -> ReplayScene {
        let world = &scenario.world;
        ReplayScene {
            format: FORMAT,
            scenario: scenario.name.clone(),
            description: scenario.description.clone(),
            start,
            robot: RobotGeometry::of(&scenario.robot, scenario.arm.tool()),
            base: SceneFrame {
                position: scenario.base.translation.vector.into(),
                rotation: rows(scenario.base.rotation.matrix()),
            },
            surface: ellipsoid(&world.surface),
            obstacles: world.obstacles.iter().map(ellipsoid).collect(),
            bad_regions: world
                .bad_regions
                .iter()
                .map(|(center, radius)| Ball {
                    center: (*center).into(),
                    radius: *radius,
                })
                .collect(),
            surface_target: scenario
                .point_to_world(&scenario.surface_target.position)
                .into(),
            epsilon_m: world.epsilon,
        }
    }

    /// Reads `scene.json`'s text and checks what the page relies on: every number finite, the lengths
    /// positive, the rotations rotations, every shape on a frame the robot has.
    pub fn from_json(text: &str) -> Result<ReplayScene, SceneError> {
        let scene: ReplayScene = serde_json::from_str(text)?;
        if scene.format != FORMAT {
            return Err(SceneError::Format {
                found: scene.format,
            });
        }
        scene.check()?;
        Ok(scene)
    }

    /// The base as an isometry, world ← base.
    pub fn base(&self) -> IsometryMatrix3<f64> {
        placement(&self.base.position, &self.base.rotation)
    }

    fn check(&self) -> Result<(), SceneError> {
        let invalid = |field: String, message: String| Err(SceneError::Invalid { field, message });
        let finite = |field: &str, values: &[f64]| match values.iter().find(|v| !v.is_finite()) {
            Some(v) => invalid(field.to_owned(), format!("{v} is not finite")),
            None => Ok(()),
        };
        let positive = |field: &str, values: &[f64]| match values
            .iter()
            .find(|v| !v.is_finite() || **v <= 0.0)
        {
            Some(v) => invalid(field.to_owned(), format!("{v} is not a finite number > 0")),
            None => Ok(()),
        };
        let rotation = |field: &str, r: &[[f64; 3]; 3]| {
            finite(field, r.as_flattened())?;
            let m = Matrix3::from_fn(|i, j| r[i][j]);
            let error = (m.transpose() * m - Matrix3::identity()).abs().max();
            if error > 1e-9 || m.determinant() < 0.0 {
                return invalid(field.to_owned(), "is not a rotation".to_owned());
            }
            Ok(())
        };
        let shape = |field: &str, e: &SceneEllipsoid| {
            finite(&format!("{field}.center"), &e.center)?;
            positive(&format!("{field}.semi_axes"), &e.semi_axes)?;
            rotation(&format!("{field}.rotation"), &e.rotation)
        };
        finite("base.position", &self.base.position)?;
        rotation("base.rotation", &self.base.rotation)?;
        shape("surface", &self.surface)?;
        for (i, o) in self.obstacles.iter().enumerate() {
            shape(&format!("obstacles[{i}]"), o)?;
        }
        for (i, b) in self.bad_regions.iter().enumerate() {
            finite(&format!("bad_regions[{i}].center"), &b.center)?;
            positive(&format!("bad_regions[{i}].radius"), &[b.radius])?;
        }
        finite("surface_target", &self.surface_target)?;
        positive("epsilon_m", &[self.epsilon_m])?;
        let robot = &self.robot;
        if robot.joints == 0 {
            return invalid("robot.joints".to_owned(), "is 0".to_owned());
        }
        for (i, s) in robot.chain.iter().enumerate() {
            if s.frame > robot.joints {
                return invalid(
                    format!("robot.chain[{i}].frame"),
                    format!("{} is not a frame of {} joints", s.frame, robot.joints),
                );
            }
            finite(&format!("robot.chain[{i}]"), &[s.from, s.to].concat())?;
        }
        for (i, s) in robot.spheres.iter().enumerate() {
            if s.frame == 0 || s.frame > robot.joints {
                return invalid(
                    format!("robot.spheres[{i}].frame"),
                    format!("{} is not a link of {} joints", s.frame, robot.joints),
                );
            }
            finite(&format!("robot.spheres[{i}].center"), &s.center)?;
            positive(&format!("robot.spheres[{i}].radius"), &[s.radius])?;
        }
        finite("robot.tool_position", &robot.tool_position)?;
        rotation("robot.tool_rotation", &robot.tool_rotation)
    }
}

/// The isometry of a translation and a rotation's rows.
pub(super) fn placement(position: &[f64; 3], rotation: &[[f64; 3]; 3]) -> IsometryMatrix3<f64> {
    IsometryMatrix3::from_parts(
        Translation3::from(Vector3::from(*position)),
        Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| rotation[i][j])),
    )
}
