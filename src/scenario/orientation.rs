//! Orientations as a scenario file writes them: roll-pitch-yaw, or ZYZ Euler angles (the paper's §VI
//! writes p_d2's orientation that way).

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::Deserialize;

/// An orientation in a scenario file: exactly one of `rpy` or `zyz`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrientationFile {
    /// (roll, pitch, yaw), rad: R = Rz(yaw)·Ry(pitch)·Rx(roll).
    pub rpy: Option<[f64; 3]>,
    /// ZYZ Euler angles (φ, θ, ψ), rad: R = Rz(φ)·Ry(θ)·Rz(ψ).
    pub zyz: Option<[f64; 3]>,
}

/// An orientation, with the convention it was written in (kept for reports).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Orientation {
    /// (roll, pitch, yaw), rad: R = Rz(yaw)·Ry(pitch)·Rx(roll).
    Rpy(Vector3<f64>),
    /// ZYZ Euler angles (φ, θ, ψ), rad: R = Rz(φ)·Ry(θ)·Rz(ψ).
    Zyz(Vector3<f64>),
}

impl Orientation {
    /// The rotation matrix (local → frame the angles are written in).
    pub fn rotation(&self) -> Matrix3<f64> {
        match *self {
            Orientation::Rpy(a) => *Rotation3::from_euler_angles(a.x, a.y, a.z).matrix(),
            Orientation::Zyz(a) => {
                let z = Vector3::z_axis();
                let y = Vector3::y_axis();
                *(Rotation3::from_axis_angle(&z, a.x)
                    * Rotation3::from_axis_angle(&y, a.y)
                    * Rotation3::from_axis_angle(&z, a.z))
                .matrix()
            }
        }
    }

    /// From the file's table; `field` names it in the error ("one of rpy or zyz").
    pub(super) fn from_file(file: &OrientationFile, field: &str) -> Result<Self, String> {
        let finite = |a: &[f64; 3], key: &str| {
            if a.iter().all(|v| v.is_finite()) {
                Ok(Vector3::from(*a))
            } else {
                Err(format!("{field}.{key}: angles must be finite, got {a:?}"))
            }
        };
        match (&file.rpy, &file.zyz) {
            (Some(a), None) => finite(a, "rpy").map(Orientation::Rpy),
            (None, Some(a)) => finite(a, "zyz").map(Orientation::Zyz),
            _ => Err(format!("{field}: give exactly one of `rpy` or `zyz` (rad)")),
        }
    }
}

/// The rotation of a table with `rpy` and `zyz` keys at `field` (a target, `tracking`): exactly one of
/// them, its angles finite.
pub(super) fn rotation(
    field: &str,
    rpy: Option<[f64; 3]>,
    zyz: Option<[f64; 3]>,
) -> Result<Matrix3<f64>, super::ScenarioError> {
    Orientation::from_file(&OrientationFile { rpy, zyz }, field)
        .map(|o| o.rotation())
        .map_err(|message| super::ScenarioError::Invalid {
            field: field.to_owned(),
            message: message
                .strip_prefix(&format!("{field}: "))
                .unwrap_or(&message)
                .to_owned(),
        })
}

/// (roll, pitch, yaw) of a rotation matrix, R = Rz(yaw)·Ry(pitch)·Rx(roll), as [`crate::simulation::log::LogRecord`]
/// writes orientations.
pub fn rpy_of(rotation: &Matrix3<f64>) -> [f64; 3] {
    let (roll, pitch, yaw) = Rotation3::from_matrix_unchecked(*rotation).euler_angles();
    [roll, pitch, yaw]
}

pub use crate::control::angle_between;

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn zyz_and_rpy_agree_on_a_pure_yaw() {
        let a = Orientation::Rpy(Vector3::new(0.0, 0.0, 1.5)).rotation();
        let b = Orientation::Zyz(Vector3::new(0.0, 0.0, 1.5)).rotation();
        assert_relative_eq!(a, b, epsilon = 1e-15);
        assert_relative_eq!(angle_between(&a, &b), 0.0, epsilon = 1e-7);
        let r = Orientation::Rpy(Vector3::new(0.3, -0.4, 2.0)).rotation();
        let [roll, pitch, yaw] = rpy_of(&r);
        assert_relative_eq!(
            Vector3::new(roll, pitch, yaw),
            Vector3::new(0.3, -0.4, 2.0),
            epsilon = 1e-12
        );
    }

    #[test]
    fn zyz_tool_axis() {
        // The z column of Rz(φ)Ry(θ)Rz(ψ) is (cos φ sin θ, sin φ sin θ, cos θ).
        let (phi, theta) = (2.1, 0.5);
        let r = Orientation::Zyz(Vector3::new(phi, theta, -0.7)).rotation();
        let z = Vector3::new(
            phi.cos() * theta.sin(),
            phi.sin() * theta.sin(),
            theta.cos(),
        );
        assert_relative_eq!(r.column(2).into_owned(), z, epsilon = 1e-15);
    }

    #[test]
    fn exactly_one_convention() {
        let both = OrientationFile {
            rpy: Some([0.0; 3]),
            zyz: Some([0.0; 3]),
        };
        assert!(
            Orientation::from_file(&both, "targets.start")
                .unwrap_err()
                .contains("exactly one")
        );
        let nan = OrientationFile {
            rpy: Some([f64::NAN, 0.0, 0.0]),
            zyz: None,
        };
        assert!(
            Orientation::from_file(&nan, "targets.start")
                .unwrap_err()
                .contains("targets.start.rpy")
        );
    }
}
