//! The robot file: a serial manipulator's joints (a standard Denavit–Hartenberg table, or general joints as
//! URDF writes them: a fixed origin, then the rotation about an axis), inertial parameters, motor armature
//! and joint limits, read from TOML (`codegen/robots/*.toml`; the two forms: `codegen/README.md`).
//!
//! The file is the single source of truth: the CasADi model (`codegen/build.py`) and this runtime both read
//! it, and its header comments define the conventions (frames, units, inertia order). [`Robot::load`]
//! keeps the 64-bit FNV-1a hash of the file's bytes ([`fnv1a64`]) so that the runtime can tell whether the
//! generated crate was built from the same file.

use std::path::Path;

use nalgebra::{Matrix3, SymmetricEigen};
use serde::Deserialize;

use super::error::{RobotError, invalid};
use super::singularities::SingularityTable;
use crate::validate::{self, finite, finite_all, non_negative, positive};

/// A serial manipulator with revolute joints, as written in its robot file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Short identifier (`puma560`, say), the prefix of the generated functions.
    pub name: String,
    /// One line for people.
    pub description: String,
    /// Acceleration of gravity in the base frame, m/s² (`[0, 0, −9.81]` with z up).
    pub gravity: [f64; 3],
    /// Whether the motor armature G²·Jm is added to the diagonal of B(q) (and G²·Jm·q̈ to τ).
    pub armature: bool,
    /// Last link frame → end effector (tool centre point); identity when the file has no `[tool]`.
    #[serde(default)]
    pub tool: Tool,
    /// One entry per joint, from the base outwards.
    pub links: Vec<Link>,
    /// The robot's volume for the obstacle functions (paper section III-A): spheres fixed to link frames.
    #[serde(default)]
    pub spheres: Vec<Sphere>,
    /// Choices the code generator makes for this robot.
    #[serde(default)]
    pub codegen: CodegenConfig,
    /// The three singularities as geometry on the joints (docs/singularities.md); `None`: a DH file's
    /// anthropomorphic closed forms ([`SingularityTable::ANTHROPOMORPHIC`]), no navigation functions for a
    /// general-joint file.
    #[serde(default)]
    pub singularities: Option<SingularityTable>,
    /// 64-bit FNV-1a hash of the TOML text's bytes (the file's bytes, for [`Robot::load`]).
    #[serde(skip)]
    pub file_fnv1a64: u64,
}

/// Transform from the last link frame to the end effector: rotation `Rz(yaw)·Ry(pitch)·Rx(roll)`, then
/// `translation`, expressed in the last link frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tool {
    /// Position of the tool centre point in the last link frame, m.
    pub translation: [f64; 3],
    /// `[roll, pitch, yaw]`, rad: rotation `Rz(yaw)·Ry(pitch)·Rx(roll)` about the last frame's axes.
    pub rpy: [f64; 3],
}

/// A sphere of the robot's volume, fixed to one link frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sphere {
    /// Index of the link frame it is fixed to: 1 … n (0 is the base, which does not move).
    pub link: usize,
    /// Centre in that frame, m.
    pub center: [f64; 3],
    /// Radius, m.
    pub radius: f64,
}

/// Capacities of the generated navigation functions: the scenario's geometry is a runtime parameter vector
/// with this many slots; an unused slot is masked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CodegenConfig {
    /// Slots for workspace obstacles.
    pub obstacle_capacity: usize,
    /// Slots for bad regions on the surface.
    pub bad_region_capacity: usize,
    /// Points of a tracking force profile the controller holds (its arrays are fixed).
    pub force_profile_capacity: usize,
}

impl Default for CodegenConfig {
    fn default() -> Self {
        CodegenConfig {
            obstacle_capacity: 4,
            bad_region_capacity: 4,
            force_profile_capacity: 16,
        }
    }
}

/// One revolute joint and the link it moves, written in one of two forms (the file says which by its keys):
///
/// - standard DH, keys `a, d, alpha, offset`: link i's frame follows joint i, and its transform from frame
///   i−1 is `Rz(q_i + offset)·Tz(d)·Tx(a)·Rx(alpha)`;
/// - a general joint as URDF and Pinocchio write it, keys `origin_xyz, origin_rpy, axis`: a fixed `origin`
///   from the previous link's frame (translation `origin_xyz`, then rotation `Rz(yaw)·Ry(pitch)·Rx(roll)` of
///   `origin_rpy = [roll, pitch, yaw]`), then the rotation by q_i about the unit `axis` (in the frame after
///   the origin). The link's frame is the frame after that rotation.
///
/// Either way `com`, `inertia` and the spheres on the link are in the link's frame. [`Link::joint`] gives
/// the form; [`Robot::validate`] refuses a link that mixes the two or has neither.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// DH link length, m (along x_i).
    #[serde(default)]
    pub a: Option<f64>,
    /// DH link offset, m (along z_{i−1}).
    #[serde(default)]
    pub d: Option<f64>,
    /// DH link twist, rad (about x_i).
    #[serde(default)]
    pub alpha: Option<f64>,
    /// DH joint angle offset, rad: the DH angle is `q_i + offset`.
    #[serde(default)]
    pub offset: Option<f64>,
    /// General joint: origin of the joint frame in the previous link's frame, m.
    #[serde(default)]
    pub origin_xyz: Option<[f64; 3]>,
    /// General joint: `[roll, pitch, yaw]` of the joint frame in the previous link's frame, rad (URDF's
    /// `Rz(yaw)·Ry(pitch)·Rx(roll)`).
    #[serde(default)]
    pub origin_rpy: Option<[f64; 3]>,
    /// General joint: unit rotation axis in the joint frame.
    #[serde(default)]
    pub axis: Option<[f64; 3]>,
    /// Link mass, kg.
    pub mass: f64,
    /// Centre of mass in the link's frame, m.
    pub com: [f64; 3],
    /// `[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]` about the centre of mass, in the link frame, kg·m².
    pub inertia: [f64; 6],
    /// Motor rotor inertia Jm, kg·m² (motor side).
    pub motor_inertia: f64,
    /// Gear ratio G (motor turns per joint turn; its sign does not matter here).
    pub gear_ratio: f64,
    /// `[lower, upper]` joint position limits, rad.
    pub q_limits: [f64; 2],
    /// Largest joint speed, rad/s.
    pub qd_max: f64,
    /// Largest joint torque, N·m.
    pub tau_max: f64,
}

/// The joint of a [`Link`], in the form its robot file writes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Joint {
    /// Standard DH: `Rz(q + offset)·Tz(d)·Tx(a)·Rx(alpha)`.
    Dh {
        /// Link length, m.
        a: f64,
        /// Link offset, m.
        d: f64,
        /// Link twist, rad.
        alpha: f64,
        /// Joint angle offset, rad.
        offset: f64,
    },
    /// URDF joint: origin `Tr(origin_xyz)·Rz(yaw)·Ry(pitch)·Rx(roll)`, then rotation by q about `axis`.
    General {
        /// Origin translation, m.
        origin_xyz: [f64; 3],
        /// Origin `[roll, pitch, yaw]`, rad.
        origin_rpy: [f64; 3],
        /// Unit rotation axis in the joint frame.
        axis: [f64; 3],
    },
}

/// The DH keys and the general-joint keys of a `[[links]]` entry.
const DH_KEYS: [&str; 4] = ["a", "d", "alpha", "offset"];
const JOINT_KEYS: [&str; 3] = ["origin_xyz", "origin_rpy", "axis"];

/// How far from 1 the norm of a general joint's `axis` may be (rounding of the written digits).
pub const AXIS_NORM_TOLERANCE: f64 = 1e-9;

impl Link {
    /// The link's joint; `None` for a link that [`Robot::validate`] refuses (both forms, or neither, or one
    /// incomplete).
    pub fn joint(&self) -> Option<Joint> {
        match (self.a, self.d, self.alpha, self.offset) {
            (Some(a), Some(d), Some(alpha), Some(offset)) if !self.has_joint_key() => {
                Some(Joint::Dh {
                    a,
                    d,
                    alpha,
                    offset,
                })
            }
            (None, None, None, None) => Some(Joint::General {
                origin_xyz: self.origin_xyz?,
                origin_rpy: self.origin_rpy?,
                axis: self.axis?,
            }),
            _ => None,
        }
    }

    /// Whether the link is written in the DH form (every `[[links]]` of the PUMA-560's file is).
    pub fn is_dh(&self) -> bool {
        matches!(self.joint(), Some(Joint::Dh { .. }))
    }

    fn dh_present(&self) -> [bool; 4] {
        [self.a, self.d, self.alpha, self.offset].map(|v| v.is_some())
    }

    fn joint_present(&self) -> [bool; 3] {
        [
            self.origin_xyz.is_some(),
            self.origin_rpy.is_some(),
            self.axis.is_some(),
        ]
    }

    fn has_joint_key(&self) -> bool {
        self.joint_present().contains(&true)
    }

    /// Motor armature reflected to the joint side, G²·Jm, kg·m².
    pub fn armature_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.motor_inertia
    }

    /// Inertia tensor about the centre of mass in the link frame, kg·m².
    pub fn inertia_matrix(&self) -> Matrix3<f64> {
        let [ixx, iyy, izz, ixy, iyz, ixz] = self.inertia;
        Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
    }
}

/// Per-joint limits of an `N`-joint arm, as arrays (index i is joint i+1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits<const N: usize> {
    /// Lower position limits, rad.
    pub q_min: [f64; N],
    /// Upper position limits, rad.
    pub q_max: [f64; N],
    /// Largest joint speeds, rad/s.
    pub qd_max: [f64; N],
    /// Largest joint torques, N·m.
    pub tau_max: [f64; N],
}

impl Robot {
    /// The robot the generated code of the std layers is built from ([`crate::robot::generated::ROBOT_TOML`]).
    pub fn embedded() -> Result<Robot, RobotError> {
        Robot::from_toml_str(crate::robot::generated::ROBOT_TOML)
    }

    /// Parses and validates a robot file's text; `file_fnv1a64` is the hash of `text`'s bytes.
    pub fn from_toml_str(text: &str) -> Result<Robot, RobotError> {
        let mut robot: Robot = validate::from_toml(text)?;
        robot.file_fnv1a64 = fnv1a64(text.as_bytes());
        robot.validate()?;
        Ok(robot)
    }

    /// Reads, parses and validates a robot file; errors carry the path.
    pub fn load(path: impl AsRef<Path>) -> Result<Robot, RobotError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|error| RobotError::Io {
            path: path.to_owned(),
            error,
        })?;
        let text = std::str::from_utf8(&bytes).map_err(|error| RobotError::NotUtf8 {
            path: path.to_owned(),
            error,
        })?;
        Robot::from_toml_str(text).map_err(|error| RobotError::InFile {
            path: path.to_owned(),
            error: Box::new(error),
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Motor armature G²·Jm of every joint, kg·m² (whether or not `armature` is on).
    pub fn armature_inertias(&self) -> Vec<f64> {
        self.links.iter().map(Link::armature_inertia).collect()
    }

    /// The joint limits as arrays; an error if the file does not have exactly `N` links.
    pub fn joint_limits<const N: usize>(&self) -> Result<JointLimits<N>, RobotError> {
        self.check_dof(N)?;
        let l = &self.links;
        Ok(JointLimits {
            q_min: std::array::from_fn(|i| l[i].q_limits[0]),
            q_max: std::array::from_fn(|i| l[i].q_limits[1]),
            qd_max: std::array::from_fn(|i| l[i].qd_max),
            tau_max: std::array::from_fn(|i| l[i].tau_max),
        })
    }

    /// An error unless the robot has exactly `n` links.
    pub fn check_dof(&self, n: usize) -> Result<(), RobotError> {
        if self.links.len() == n {
            Ok(())
        } else {
            Err(RobotError::LinkCount {
                expected: n,
                found: self.links.len(),
            })
        }
    }

    /// Checks every value's range; the first failure is returned.
    pub fn validate(&self) -> Result<(), RobotError> {
        finite_all("gravity", &self.gravity)?;
        finite_all("tool.translation", &self.tool.translation)?;
        finite_all("tool.rpy", &self.tool.rpy)?;
        if self.links.is_empty() {
            return Err(invalid("links", "at least one [[links]] entry is required"));
        }
        for (i, link) in self.links.iter().enumerate() {
            let field = |name: &str| format!("links[{i}].{name}");
            check_joint(i, link)?;
            non_negative(&field("mass"), link.mass)?;
            finite_all(&field("com"), &link.com)?;
            finite_all(&field("inertia"), &link.inertia)?;
            check_inertia(&field("inertia"), link)?;
            non_negative(&field("motor_inertia"), link.motor_inertia)?;
            finite(&field("gear_ratio"), link.gear_ratio)?;
            finite_all(&field("q_limits"), &link.q_limits)?;
            let [lo, hi] = link.q_limits;
            if lo >= hi {
                return Err(invalid(
                    &field("q_limits"),
                    format!("lower must be < upper, got [{lo}, {hi}]"),
                ));
            }
            positive(&field("qd_max"), link.qd_max)?;
            positive(&field("tau_max"), link.tau_max)?;
        }
        let first_is_dh = self.links[0].is_dh();
        if let Some(i) = self.links.iter().position(|l| l.is_dh() != first_is_dh) {
            let forms = |dh: bool| if dh { "DH" } else { "a general joint" };
            return Err(invalid(
                &format!("links[{i}]"),
                format!(
                    "is {} but links[0] is {}: every link uses the same form",
                    forms(!first_is_dh),
                    forms(first_is_dh)
                ),
            ));
        }
        for (i, sphere) in self.spheres.iter().enumerate() {
            let field = |name: &str| format!("spheres[{i}].{name}");
            if sphere.link == 0 || sphere.link > self.links.len() {
                return Err(invalid(
                    &field("link"),
                    format!(
                        "must be a DH frame 1 … {}, got {}",
                        self.links.len(),
                        sphere.link
                    ),
                ));
            }
            finite_all(&field("center"), &sphere.center)?;
            positive(&field("radius"), sphere.radius)?;
        }
        if let Some(table) = &self.singularities {
            table.validate(self.links.len())?;
        }
        Ok(())
    }
}

/// 64-bit FNV-1a hash (offset basis 0xcbf29ce484222325, prime 0x100000001b3) of `bytes`.
///
/// # Example
/// ```
/// assert_eq!(surfnav::robot::fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
/// assert_eq!(surfnav::robot::fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
/// ```
pub const fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash = 0xcbf2_9ce4_8422_2325_u64;
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    hash
}

/// Exactly one of the two joint forms, complete; finite values; a unit general axis.
fn check_joint(i: usize, link: &Link) -> Result<(), RobotError> {
    let field = |name: &str| format!("links[{i}].{name}");
    let dh = link.dh_present();
    let general = link.joint_present();
    let first = |keys: &[&'static str], present: &[bool]| {
        keys.iter().zip(present).find(|(_, p)| **p).map(|(k, _)| *k)
    };
    match (first(&DH_KEYS, &dh), first(&JOINT_KEYS, &general)) {
        (Some(d), Some(g)) => {
            return Err(invalid(
                &field(g),
                format!(
                    "a link is either DH (a, d, alpha, offset) or a general joint (origin_xyz, origin_rpy, \
                     axis), this one also has the DH key `{d}`"
                ),
            ));
        }
        (None, None) => {
            return Err(invalid(
                &format!("links[{i}]"),
                "needs either the DH keys a, d, alpha, offset or the joint keys origin_xyz, origin_rpy, axis",
            ));
        }
        _ => {}
    }
    if let Some(k) = DH_KEYS
        .iter()
        .zip(dh)
        .find(|(_, p)| !p)
        .filter(|_| dh.contains(&true))
    {
        return Err(invalid(
            &field(k.0),
            "missing (a DH link needs a, d, alpha and offset)",
        ));
    }
    if let Some(k) = JOINT_KEYS
        .iter()
        .zip(general)
        .find(|(_, p)| !p)
        .filter(|_| general.contains(&true))
    {
        return Err(invalid(
            &field(k.0),
            "missing (a general joint needs origin_xyz, origin_rpy and axis)",
        ));
    }
    match link.joint() {
        Some(Joint::Dh {
            a,
            d,
            alpha,
            offset,
        }) => {
            for (name, value) in [("a", a), ("d", d), ("alpha", alpha), ("offset", offset)] {
                finite(&field(name), value)?;
            }
        }
        Some(Joint::General {
            origin_xyz,
            origin_rpy,
            axis,
        }) => {
            finite_all(&field("origin_xyz"), &origin_xyz)?;
            finite_all(&field("origin_rpy"), &origin_rpy)?;
            finite_all(&field("axis"), &axis)?;
            let norm = nalgebra::Vector3::from(axis).norm();
            if (norm - 1.0).abs() > AXIS_NORM_TOLERANCE {
                return Err(invalid(
                    &field("axis"),
                    format!(
                        "must be a unit vector (norm within {AXIS_NORM_TOLERANCE:e} of 1), got norm {norm}"
                    ),
                ));
            }
        }
        None => unreachable!("the checks above leave exactly one complete form"),
    }
    Ok(())
}

/// The inertia about the centre of mass must be positive semi-definite (its principal moments ≥ 0), up to
/// rounding of the written digits. The triangle inequality (Ixx ≤ Iyy + Izz, …) is not required: a lumped
/// link such as the PUMA's first (mass 0, inertia [0, 0.35, 0]) violates it and is still a valid model of
/// what the joint feels.
fn check_inertia(field: &str, link: &Link) -> Result<(), RobotError> {
    let eigenvalues = SymmetricEigen::new(link.inertia_matrix()).eigenvalues;
    let smallest = eigenvalues.min();
    let scale = eigenvalues.amax();
    if smallest < -1e-12 * scale {
        return Err(invalid(
            field,
            format!(
                "must be positive semi-definite about the centre of mass, got principal moments \
                 [{:.3e}, {:.3e}, {:.3e}]",
                eigenvalues[0], eigenvalues[1], eigenvalues[2]
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const PUMA: &str = crate::robot::generated::ROBOT_TOML;

    /// The PUMA file with the first occurrence of `from` replaced by `to` (which must exist).
    fn puma_with(from: &str, to: &str) -> String {
        assert!(
            PUMA.contains(from),
            "test fixture: {from:?} not in the robot file"
        );
        PUMA.replacen(from, to, 1)
    }

    fn error_of(text: &str) -> String {
        let message = Robot::from_toml_str(text)
            .expect_err("the file should be refused")
            .to_string();
        assert!(
            !message.contains('\n'),
            "error message is not one line: {message:?}"
        );
        message
    }

    #[test]
    fn puma_file_parses_and_validates() {
        let robot = Robot::from_toml_str(PUMA).unwrap();
        assert_eq!(robot.name, crate::robot::generated::NAME);
        assert_eq!(robot.dof(), 6);
        assert!(robot.armature);
        assert_eq!(robot.gravity, [0.0, 0.0, -9.81]);
        assert_eq!(robot.links[1].a, Some(0.4318));
        assert_eq!(robot.links[2].com, [-0.0203, -0.0141, 0.070]);
        // G²·Jm of joint 1: 62.6111² · 200e-6.
        approx::assert_relative_eq!(
            robot.armature_inertias()[0],
            0.784_029_968_642,
            epsilon = 1e-12
        );
        let limits = robot.joint_limits::<6>().unwrap();
        assert_eq!(limits.q_min[1], -std::f64::consts::FRAC_PI_4);
        assert_eq!(limits.tau_max[5], 21.3);
        assert!(robot.joint_limits::<7>().is_err());
        assert_eq!(robot.file_fnv1a64, fnv1a64(PUMA.as_bytes()));
    }

    #[test]
    fn load_keeps_the_hash_of_the_file_bytes() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/codegen/robots/puma560.toml");
        let robot = Robot::load(path).unwrap();
        assert_eq!(robot.file_fnv1a64, fnv1a64(&std::fs::read(path).unwrap()));
        let message = Robot::load("/nonexistent/robot.toml")
            .unwrap_err()
            .to_string();
        assert!(
            message.starts_with("/nonexistent/robot.toml: "),
            "{message}"
        );
    }

    #[test]
    fn fnv1a64_matches_published_test_vectors() {
        // From the reference test suite of Fowler, Noll and Vo (fnv.h / test_fnv.c).
        assert_eq!(fnv1a64(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a64(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x85944171f73967e8);
    }

    #[test]
    fn tool_defaults_to_identity() {
        let text = PUMA.replace(
            "[tool]\ntranslation = [0.0, 0.0, 0.0]\nrpy = [0.0, 0.0, 0.0]\n",
            "",
        );
        assert_ne!(text, PUMA, "test fixture: [tool] table not found");
        assert_eq!(Robot::from_toml_str(&text).unwrap().tool, Tool::default());
    }

    #[test]
    fn unknown_key_is_refused_with_its_line() {
        let message = error_of(&puma_with("mass = 17.4", "mass = 17.4\nmas = 1.0"));
        let line = PUMA
            .lines()
            .position(|l| l.starts_with("mass = 17.4"))
            .unwrap()
            + 2;
        // Link 1 has mass 17.4: the key is named with its link, its line and column.
        assert!(
            message.starts_with("links[1].mas: unknown field `mas`"),
            "{message}"
        );
        assert!(
            message.ends_with(&format!("(line {line}, column 1)")),
            "{message}"
        );
    }

    #[test]
    fn negative_mass_is_refused() {
        assert_eq!(
            error_of(&puma_with("mass = 4.8", "mass = -1")),
            "links[2].mass: must be finite and >= 0, got -1"
        );
    }

    #[test]
    fn empty_joint_range_is_refused() {
        let message = error_of(&puma_with(
            "q_limits = [-1.7453292519943295, 1.7453292519943295]",
            "q_limits = [1.0, 1.0]",
        ));
        assert_eq!(
            message,
            "links[4].q_limits: lower must be < upper, got [1, 1]"
        );
    }

    #[test]
    fn nan_is_refused() {
        assert_eq!(
            error_of(&puma_with("a = 0.4318", "a = nan")),
            "links[1].a: must be finite, got NaN"
        );
        assert_eq!(
            error_of(&puma_with("mass = 0.34", "mass = nan")),
            "links[4].mass: must be finite and >= 0, got NaN"
        );
        let message = error_of(&puma_with(
            "gravity = [0.0, 0.0, -9.81]",
            "gravity = [0.0, -inf, -9.81]",
        ));
        assert_eq!(message, "gravity[1]: must be finite, got -inf");
    }

    #[test]
    fn non_positive_limits_are_refused() {
        assert_eq!(
            error_of(&puma_with("qd_max = 5.0", "qd_max = 0.0")),
            "links[3].qd_max: must be finite and > 0, got 0"
        );
        assert_eq!(
            error_of(&puma_with("tau_max = 97.6", "tau_max = -97.6")),
            "links[0].tau_max: must be finite and > 0, got -97.6"
        );
    }

    #[test]
    fn indefinite_inertia_is_refused() {
        // Principal moments of [[0.13, 0.2], [0.2, 0.13]] in the xy plane are 0.33 and −0.07.
        let message = error_of(&puma_with(
            "inertia = [0.13, 0.524, 0.539, 0.0, 0.0, 0.0]",
            "inertia = [0.13, 0.13, 0.539, 0.2, 0.0, 0.0]",
        ));
        assert!(
            message.starts_with("links[1].inertia: must be positive semi-definite"),
            "{message}"
        );
        let message = error_of(&puma_with(
            "inertia = [0.066, 0.086, 0.0125, 0.0, 0.0, 0.0]",
            "inertia = [0.066, -0.086, 0.0125, 0.0, 0.0, 0.0]",
        ));
        assert!(
            message.starts_with("links[2].inertia: must be positive semi-definite"),
            "{message}"
        );
    }

    /// The PUMA written with general joints (the test fixture of tests/general_joints.rs).
    const JOINTS: &str = include_str!("../../tests/data/puma560_joints.toml");
    /// The first link's joint keys in that file.
    const FIRST_JOINT: &str =
        "origin_xyz = [0.0, 0.0, 0.0]\norigin_rpy = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\n";

    /// The general-joint file with the first occurrence of `from` replaced by `to` (which must exist).
    fn joints_with(from: &str, to: &str) -> String {
        assert!(
            JOINTS.contains(from),
            "test fixture: {from:?} not in the joints file"
        );
        JOINTS.replacen(from, to, 1)
    }

    #[test]
    fn general_joint_links_parse() {
        let robot = Robot::from_toml_str(JOINTS).unwrap();
        assert_eq!(
            robot.links[0].joint(),
            Some(Joint::General {
                origin_xyz: [0.0; 3],
                origin_rpy: [0.0; 3],
                axis: [0.0, 0.0, 1.0]
            })
        );
        assert!(robot.links.iter().all(|l| !l.is_dh()));
        assert!(Robot::embedded().unwrap().links.iter().all(Link::is_dh));
    }

    #[test]
    fn mixed_or_missing_joint_forms_are_refused() {
        let message = error_of(&joints_with(
            FIRST_JOINT,
            &format!("{FIRST_JOINT}offset = 0.0\n"),
        ));
        assert!(
            message.starts_with("links[0].origin_xyz: a link is either DH"),
            "{message}"
        );
        assert!(
            message.ends_with("also has the DH key `offset`"),
            "{message}"
        );
        assert_eq!(
            error_of(&joints_with(FIRST_JOINT, "")),
            "links[0]: needs either the DH keys a, d, alpha, offset or the joint keys origin_xyz, \
             origin_rpy, axis"
        );
        assert_eq!(
            error_of(&joints_with("axis = [0.0, 0.0, 1.0]\n", "")),
            "links[0].axis: missing (a general joint needs origin_xyz, origin_rpy and axis)"
        );
        assert_eq!(
            error_of(&puma_with("offset = 0.0\n", "")),
            "links[0].offset: missing (a DH link needs a, d, alpha and offset)"
        );
        // One form per file: the PUMA's first DH row written as a general joint.
        let start = PUMA.find("a = 0.0\nd = 0.67183 ").unwrap();
        let end = start + PUMA[start..].find("mass = 0.0").unwrap();
        let mixed = format!("{}{FIRST_JOINT}{}", &PUMA[..start], &PUMA[end..]);
        assert_eq!(
            error_of(&mixed),
            "links[1]: is DH but links[0] is a general joint: every link uses the same form"
        );
    }

    #[test]
    fn non_unit_or_non_finite_axis_is_refused() {
        let message = error_of(&joints_with(
            "axis = [0.0, 0.0, 1.0]",
            "axis = [0.0, 0.0, 1.01]",
        ));
        assert!(
            message.starts_with("links[0].axis: must be a unit vector"),
            "{message}"
        );
        assert!(
            Robot::from_toml_str(&joints_with(
                "axis = [0.0, 0.0, 1.0]",
                "axis = [0.6, 0.0, 0.8]"
            ))
            .is_ok()
        );
        assert_eq!(
            error_of(&joints_with(
                "origin_rpy = [0.0, 0.0, 0.0]",
                "origin_rpy = [0.0, nan, 0.0]"
            )),
            "links[0].origin_rpy[1]: must be finite, got NaN"
        );
    }

    #[test]
    fn missing_links_and_missing_keys_are_refused() {
        let header = &PUMA[..PUMA.find("[tool]").unwrap()];
        assert!(error_of(&format!("{header}links = []\n")).starts_with("links: at least one"));
        let message = error_of(&puma_with("motor_inertia = 33e-6\n", ""));
        assert!(
            message.contains("missing field `motor_inertia`"),
            "{message}"
        );
        assert!(message.starts_with("links[3].motor_inertia: "), "{message}");
        let message = error_of(&puma_with("mass = 17.4", "mass = \"heavy\""));
        assert!(
            message.starts_with("links[1].mass: invalid type"),
            "{message}"
        );
    }
}
