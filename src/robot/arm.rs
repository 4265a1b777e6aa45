//! [`SerialArm`]: an `N`-joint revolute arm with every constant of its robot file precomputed, the
//! receiver of the hand-written kinematics ([`crate::robot::kinematics`]) and dynamics ([`crate::robot::dynamics`]).
//!
//! It is a plain `Copy` value of fixed size: no function on it allocates.

use nalgebra::{IsometryMatrix3, Rotation3, SVector, Translation3, Vector3};

use super::chain::{self, Poses};
use super::error::RobotError;
use super::file::{JointLimits, Robot};
use super::link::DhLink;
use super::measures::Singularities;
use crate::autodiff::Scalar;

/// An `N`-joint serial arm of revolute joints (standard DH or general URDF joints), built once from a [`Robot`] with every
/// constant precomputed: sines and cosines of the twists, the θ-independent part of each transform, inertias
/// about the link origins, armature, gravity and the tool transform.
///
/// # Example
/// ```
/// use surfnav::robot::{Robot, arm::SerialArm};
/// let robot = Robot::embedded().unwrap();
/// let arm = SerialArm::<6>::new(&robot).unwrap();
/// assert!(arm.armature());
/// assert!(!arm.with_armature(false).armature());
/// assert!(SerialArm::<7>::new(&robot).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SerialArm<const N: usize> {
    pub(crate) links: [DhLink; N],
    pub(crate) tool: IsometryMatrix3<f64>,
    /// `−gravity`: the base's fictitious upward acceleration that RNEA starts from, m/s².
    pub(crate) base_acceleration: Vector3<f64>,
    pub(crate) armature: bool,
    pub(crate) armature_inertia: SVector<f64, N>,
    limits: JointLimits<N>,
    file_fnv1a64: u64,
    /// The robot file's singularity measures (docs/singularities.md); `None` for a robot they do not
    /// describe (a general-joint file without a table, a DH arm that is not anthropomorphic).
    singularities: Option<Singularities<N>>,
}

impl<const N: usize> SerialArm<N> {
    /// Number of joints.
    pub const DOF: usize = N;

    /// Precomputes the arm of `robot`, with armature on or off as its file says; an error if the robot does
    /// not have exactly `N` links.
    pub fn new(robot: &Robot) -> Result<Self, RobotError> {
        let limits = robot.joint_limits::<N>()?;
        let links: [DhLink; N] = std::array::from_fn(|i| DhLink::new(&robot.links[i]));
        let [roll, pitch, yaw] = robot.tool.rpy;
        let tool = IsometryMatrix3::from_parts(
            Translation3::from(robot.tool.translation),
            Rotation3::from_euler_angles(roll, pitch, yaw),
        );
        let mut arm = SerialArm {
            links,
            tool,
            base_acceleration: -Vector3::from(robot.gravity),
            armature: robot.armature,
            armature_inertia: SVector::from_fn(|i, _| robot.links[i].armature_inertia()),
            limits,
            file_fnv1a64: robot.file_fnv1a64,
            singularities: None,
        };
        arm.singularities = Singularities::new(robot, &arm.poses(&[0.0_f64; N])).ok();
        Ok(arm)
    }

    /// The pose of every DH frame and of the end effector in the base frame, for any scalar (the `f64`
    /// values equal [`SerialArm::frames`] and [`SerialArm::end_effector`] to rounding;
    /// [`chain::poses`]).
    ///
    /// `q`: joint angles, rad, `[N]`.
    pub fn poses<T: Scalar>(&self, q: &[T; N]) -> Poses<T, N> {
        chain::poses(&self.links, &self.tool, q)
    }

    /// The robot file's singularity measures, if it has them.
    pub(crate) fn singularities(&self) -> Option<&Singularities<N>> {
        self.singularities.as_ref()
    }

    /// The same arm with the motor armature G²·Jm switched on or off (the CLI's `--rigid` switches it off).
    pub fn with_armature(mut self, on: bool) -> Self {
        self.armature = on;
        self
    }

    /// Whether B(q) and τ include the motor armature.
    pub fn armature(&self) -> bool {
        self.armature
    }

    /// G²·Jm of every joint, kg·m², whether or not it is switched on.
    pub fn armature_inertia(&self) -> &SVector<f64, N> {
        &self.armature_inertia
    }

    /// Joint position, speed and torque limits.
    pub fn limits(&self) -> &JointLimits<N> {
        &self.limits
    }

    /// Acceleration of gravity in the base frame, m/s².
    pub fn gravity_vector(&self) -> Vector3<f64> {
        -self.base_acceleration
    }

    /// Last link frame → end effector.
    pub fn tool(&self) -> &IsometryMatrix3<f64> {
        &self.tool
    }

    /// FNV-1a hash of the robot file this arm was built from ([`Robot::file_fnv1a64`]).
    pub fn file_fnv1a64(&self) -> u64 {
        self.file_fnv1a64
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    //! The PUMA-560 file, seeded random states and tolerances shared by the module tests.

    use nalgebra::SVector;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    use super::SerialArm;
    use crate::robot::Robot;

    pub(crate) fn puma() -> SerialArm<6> {
        let robot = Robot::from_toml_str(crate::robot::generated::ROBOT_TOML).unwrap();
        SerialArm::new(&robot).unwrap()
    }

    /// The PUMA with a tool that is neither a pure translation nor a pure rotation, so that tests see it.
    pub(crate) fn puma_with_tool() -> SerialArm<6> {
        let text = crate::robot::generated::ROBOT_TOML.replacen(
            "translation = [0.0, 0.0, 0.0]\nrpy = [0.0, 0.0, 0.0]",
            "translation = [0.01, -0.02, 0.1]\nrpy = [0.3, -0.5, 1.1]",
            1,
        );
        let robot = Robot::from_toml_str(&text).unwrap();
        assert_ne!(
            robot.tool.rpy, [0.0; 3],
            "test fixture: [tool] not replaced"
        );
        SerialArm::new(&robot).unwrap()
    }

    pub(crate) fn rng() -> Pcg64 {
        Pcg64::seed_from_u64(0x5eed_0f5e_71a1)
    }

    /// A joint vector inside the arm's limits.
    pub(crate) fn random_q(arm: &SerialArm<6>, rng: &mut Pcg64) -> SVector<f64, 6> {
        let l = arm.limits();
        SVector::from_fn(|i, _| rng.random_range(l.q_min[i]..l.q_max[i]))
    }

    /// A vector with entries uniform in [−bound, bound].
    pub(crate) fn random_vector(bound: f64, rng: &mut Pcg64) -> SVector<f64, 6> {
        SVector::from_fn(|_, _| rng.random_range(-bound..bound))
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;
    use nalgebra::{Rotation3, Vector3};

    use super::test_support::*;

    #[test]
    fn dh_rotation_equals_rz_times_rx() {
        let arm = puma();
        let v = Vector3::new(0.3, -1.2, 0.7);
        for (link, q) in arm.links.iter().zip([0.4, -2.0, 1.0, 3.0, -0.1, 0.0]) {
            let rot = link.rotation(q);
            let alpha = link.sin_alpha.atan2(link.cos_alpha);
            let r = Rotation3::from_axis_angle(&Vector3::z_axis(), q + link.offset)
                * Rotation3::from_axis_angle(&Vector3::x_axis(), alpha);
            assert_relative_eq!(rot.apply(&v), r * v, epsilon = 1e-15);
            assert_relative_eq!(rot.apply_transpose(&v), r.inverse() * v, epsilon = 1e-15);
            assert_relative_eq!(
                link.origin_step,
                r.inverse() * link.translation(&rot),
                epsilon = 1e-15
            );
            assert_relative_eq!(link.axis, r.inverse() * Vector3::z(), epsilon = 1e-15);
        }
    }

    #[test]
    fn tool_rotation_is_rz_ry_rx_of_rpy() {
        let arm = puma_with_tool();
        let expected = Rotation3::from_axis_angle(&Vector3::z_axis(), 1.1)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), -0.5)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3);
        assert_relative_eq!(arm.tool().rotation, expected, epsilon = 1e-15);
        assert_relative_eq!(
            arm.tool().translation.vector,
            Vector3::new(0.01, -0.02, 0.1)
        );
    }
}
