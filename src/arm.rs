//! [`SerialArm`]: an `N`-joint revolute arm with every constant of its robot file precomputed, the
//! receiver of the hand-written kinematics ([`crate::kinematics`]) and dynamics ([`crate::dynamics`]).
//!
//! It is a plain `Copy` value of fixed size: no function on it allocates.

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, SVector, Translation3, Vector3};

use crate::navigation::Singularities;
use crate::robot::{Joint, JointLimits, Robot, RobotError};

/// The rotation `R = Rz(θ)·Rx(α)` of one DH transform (frame i in frame i−1), kept as its four sines and
/// cosines: applying it costs 8 multiplications instead of a 3×3 product's 9, and it is never assembled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DhRotation {
    pub(crate) cos_theta: f64,
    pub(crate) sin_theta: f64,
    pub(crate) cos_alpha: f64,
    pub(crate) sin_alpha: f64,
}

impl DhRotation {
    /// `R·v`: a vector in frame i, expressed in frame i−1.
    #[inline(always)]
    pub(crate) fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (c, s, ca, sa) = (
            self.cos_theta,
            self.sin_theta,
            self.cos_alpha,
            self.sin_alpha,
        );
        let y = ca * v.y - sa * v.z;
        Vector3::new(c * v.x - s * y, s * v.x + c * y, sa * v.y + ca * v.z)
    }

    /// `Rᵀ·v`: a vector in frame i−1, expressed in frame i.
    #[inline(always)]
    pub(crate) fn apply_transpose(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (c, s, ca, sa) = (
            self.cos_theta,
            self.sin_theta,
            self.cos_alpha,
            self.sin_alpha,
        );
        let y = c * v.y - s * v.x;
        Vector3::new(c * v.x + s * v.y, ca * y + sa * v.z, ca * v.z - sa * y)
    }
}

/// The rotation of link i's frame in frame i−1 at one joint angle: the 4-term DH form, or a 3×3 matrix for a
/// general (URDF) joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LinkRotation {
    Dh(DhRotation),
    General(Matrix3<f64>),
}

impl LinkRotation {
    /// `R·v`: a vector in frame i, expressed in frame i−1.
    #[inline(always)]
    pub(crate) fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            LinkRotation::Dh(r) => r.apply(v),
            LinkRotation::General(r) => r * v,
        }
    }

    /// `Rᵀ·v`: a vector in frame i−1, expressed in frame i.
    #[inline(always)]
    pub(crate) fn apply_transpose(&self, v: &Vector3<f64>) -> Vector3<f64> {
        match self {
            LinkRotation::Dh(r) => r.apply_transpose(v),
            LinkRotation::General(r) => r.tr_mul(v),
        }
    }
}

/// A general joint's constants (URDF convention: the fixed origin, then the rotation about `axis`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GeneralJoint {
    /// The origin's rotation `Rz(yaw)·Ry(pitch)·Rx(roll)`, joint frame in frame i−1.
    pub(crate) origin_rotation: Matrix3<f64>,
    /// The origin's translation, frame i's origin from frame i−1's, in frame i−1 (constant: the joint's
    /// rotation does not move it).
    pub(crate) origin_translation: Vector3<f64>,
    /// The unit axis in the joint frame, which is also its direction in link frame i.
    pub(crate) axis: Vector3<f64>,
    /// The axis in frame i−1: `origin_rotation·axis`.
    pub(crate) axis_parent: Vector3<f64>,
}

impl GeneralJoint {
    /// `Rodrigues(axis, q)`: the joint's rotation of link i's frame in the joint frame.
    #[inline(always)]
    pub(crate) fn joint_rotation(&self, q: f64) -> Matrix3<f64> {
        let (s, c) = q.sin_cos();
        let u = &self.axis;
        Matrix3::from_diagonal_element(c) + s * u.cross_matrix() + (1.0 - c) * (u * u.transpose())
    }
}

/// One link's constants, in its own frame i unless said otherwise. For a DH link every field applies; for a
/// general joint (`general` is `Some`) the DH fields are the identity's and the transform comes from there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DhLink {
    pub(crate) a: f64,
    pub(crate) d: f64,
    pub(crate) offset: f64,
    pub(crate) cos_alpha: f64,
    pub(crate) sin_alpha: f64,
    /// DH: origin of frame i from origin of frame i−1, in frame i: `Rᵀ·[a cθ, a sθ, d] = [a, d sα, d cα]`,
    /// independent of θ (see [`DhLink::origin_step`]).
    pub(crate) origin_step: Vector3<f64>,
    /// Joint axis in frame i: DH `Rᵀ·[0, 0, 1] = [0, sα, cα]`, general `axis`.
    pub(crate) axis: Vector3<f64>,
    /// Velocity of frame i's origin per unit joint rate, in frame i: DH `axis × origin_step = [0, a cα,
    /// −a sα]`; 0 for a general joint, whose axis passes through frame i's origin. With `axis` it is the
    /// joint's motion subspace at that origin.
    pub(crate) axis_velocity: Vector3<f64>,
    /// `Some` for a general joint.
    pub(crate) general: Option<GeneralJoint>,
    pub(crate) mass: f64,
    /// Centre of mass from the frame's origin, m.
    pub(crate) com: Vector3<f64>,
    /// First moment of mass `m·com`, kg·m.
    pub(crate) first_moment: Vector3<f64>,
    /// Inertia about the frame's origin (parallel axes), kg·m².
    pub(crate) inertia_origin: Matrix3<f64>,
}

impl DhLink {
    fn new(link: &crate::robot::Link) -> Self {
        let com = Vector3::from(link.com);
        // Parallel axes: I_O = I_C + m·(|c|²·1 − c·cᵀ).
        let inertia_origin = link.inertia_matrix()
            + link.mass
                * (Matrix3::from_diagonal_element(com.norm_squared()) - com * com.transpose());
        let mut dh = DhLink {
            a: 0.0,
            d: 0.0,
            offset: 0.0,
            cos_alpha: 1.0,
            sin_alpha: 0.0,
            origin_step: Vector3::zeros(),
            axis: Vector3::z(),
            axis_velocity: Vector3::zeros(),
            general: None,
            mass: link.mass,
            com,
            first_moment: link.mass * com,
            inertia_origin,
        };
        match link.joint() {
            Some(Joint::General {
                origin_xyz,
                origin_rpy: [roll, pitch, yaw],
                axis,
            }) => {
                let origin_rotation = *Rotation3::from_euler_angles(roll, pitch, yaw).matrix();
                let axis = Vector3::from(axis);
                dh.axis = axis;
                dh.general = Some(GeneralJoint {
                    origin_rotation,
                    origin_translation: Vector3::from(origin_xyz),
                    axis,
                    axis_parent: origin_rotation * axis,
                });
            }
            // A validated robot has one of the two forms; anything else is read as DH.
            Some(Joint::Dh { .. }) | None => {
                let (alpha, a, d) = (
                    link.alpha.unwrap_or_default(),
                    link.a.unwrap_or_default(),
                    link.d.unwrap_or_default(),
                );
                let (sin_alpha, cos_alpha) = alpha.sin_cos();
                dh.a = a;
                dh.d = d;
                dh.offset = link.offset.unwrap_or_default();
                dh.cos_alpha = cos_alpha;
                dh.sin_alpha = sin_alpha;
                dh.origin_step = Vector3::new(a, d * sin_alpha, d * cos_alpha);
                dh.axis = Vector3::new(0.0, sin_alpha, cos_alpha);
                dh.axis_velocity = Vector3::new(0.0, a * cos_alpha, -a * sin_alpha);
            }
        }
        dh
    }

    /// The rotation of frame i in frame i−1 at joint angle `q`.
    #[inline(always)]
    pub(crate) fn rotation(&self, q: f64) -> LinkRotation {
        if let Some(g) = &self.general {
            return LinkRotation::General(g.origin_rotation * g.joint_rotation(q));
        }
        let (sin_theta, cos_theta) = (q + self.offset).sin_cos();
        LinkRotation::Dh(DhRotation {
            cos_theta,
            sin_theta,
            cos_alpha: self.cos_alpha,
            sin_alpha: self.sin_alpha,
        })
    }

    /// Origin of frame i from origin of frame i−1, in frame i−1: DH `[a cθ, a sθ, d]`, general the origin's
    /// translation.
    #[inline(always)]
    pub(crate) fn translation(&self, rotation: &LinkRotation) -> Vector3<f64> {
        match rotation {
            LinkRotation::Dh(r) => Vector3::new(self.a * r.cos_theta, self.a * r.sin_theta, self.d),
            LinkRotation::General(_) => self
                .general
                .as_ref()
                .map_or_else(Vector3::zeros, |g| g.origin_translation),
        }
    }

    /// Origin of frame i from origin of frame i−1, in frame i: constant for DH, `Rᵀ·origin` in general.
    #[inline(always)]
    pub(crate) fn origin_step(&self, rotation: &LinkRotation) -> Vector3<f64> {
        match rotation {
            LinkRotation::Dh(_) => self.origin_step,
            LinkRotation::General(_) => rotation.apply_transpose(&self.translation(rotation)),
        }
    }
}

/// An `N`-joint serial arm of revolute joints (standard DH or general URDF joints), built once from a [`Robot`] with every
/// constant precomputed: sines and cosines of the twists, the θ-independent part of each transform, inertias
/// about the link origins, armature, gravity and the tool transform.
///
/// # Example
/// ```
/// use surfnav::{arm::SerialArm, robot::Robot};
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
        arm.singularities = Singularities::new(robot, &arm).ok();
        Ok(arm)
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
        let robot = Robot::from_toml_str(crate::robots::ROBOT_TOML).unwrap();
        SerialArm::new(&robot).unwrap()
    }

    /// The PUMA with a tool that is neither a pure translation nor a pure rotation, so that tests see it.
    pub(crate) fn puma_with_tool() -> SerialArm<6> {
        let text = crate::robots::ROBOT_TOML.replacen(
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
