//! The robot and its base placement: the robot file (one the generated code was built from), its
//! hand-written arm, and the world ← base isometry every world-frame value of the file goes through.

use std::path::Path;

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, Translation3, Vector3};

use super::file::{RobotSection, finite3};
use super::{ScenarioError, invalid};
use crate::robot::Robot;
use crate::robot::arm::SerialArm;
use crate::robot::model::NQ;
use crate::robot::registry::Which;

/// The robot of `robot.file` (relative to `dir`; the embedded PUMA-560 when absent), its arm and the file
/// as read ([`EMBEDDED_ROBOT`] for the embedded one). The robot must be one the generated code was built from
/// ([`Which`]): the navigation functions and the plant are compiled for it.
pub(super) fn robot(
    section: &RobotSection,
    dir: Option<&Path>,
) -> Result<(Robot, SerialArm<NQ>, String), ScenarioError> {
    let (robot, file) = match &section.file {
        None => (Robot::embedded()?, EMBEDDED_ROBOT.to_owned()),
        Some(path) => {
            let full = dir.map_or_else(|| path.clone(), |d| d.join(path));
            (Robot::load(&full)?, full.display().to_string())
        }
    };
    if Which::of(&robot).is_none() {
        let names: Vec<&str> = Which::ALL.iter().map(|w| w.name()).collect();
        return Err(invalid(
            "robot.file",
            format!(
                "robot `{}` is none of the files the navigation functions were generated from \
                 ({}); run `make codegen` for it",
                robot.name,
                names.join(", ")
            ),
        ));
    }
    let arm = SerialArm::<NQ>::new(&robot)?;
    Ok((robot, arm, file))
}

/// [`crate::scenario::Scenario::robot_file`] of a scenario without `robot.file`: the PUMA-560's file,
/// embedded in the binary.
pub const EMBEDDED_ROBOT: &str = "embedded codegen/robots/puma560.toml";

/// The robot's base in the world frame (world ← base), from a finite `robot.base_position` and
/// `robot.base_rpy`.
pub(super) fn base(section: &RobotSection) -> Result<IsometryMatrix3<f64>, ScenarioError> {
    let position = finite3("robot.base_position", section.base_position)?;
    let rpy = finite3("robot.base_rpy", section.base_rpy)?;
    Ok(IsometryMatrix3::from_parts(
        Translation3::from(position),
        Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z),
    ))
}

/// World → base for a point.
pub(super) fn point_to_base(base: &IsometryMatrix3<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    base.inverse_transform_vector(&(p - base.translation.vector))
}

/// World → base for a rotation.
pub(super) fn rotation_to_base(base: &IsometryMatrix3<f64>, r: &Matrix3<f64>) -> Matrix3<f64> {
    base.rotation.matrix().transpose() * r
}
