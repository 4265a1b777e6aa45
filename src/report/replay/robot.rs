//! The arm as the page draws it: shapes fixed to the link frames, from the robot file alone. The page moves
//! each frame's shapes by the frame's pose of the run; nothing here depends on q.

use nalgebra::{IsometryMatrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::robot::{Joint, Robot};

/// A piece of the kinematic chain, fixed to link frame `frame` (0: the base): from one joint's origin to the
/// next, in that frame, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// The link frame it is fixed to, 0 (the base) … n.
    pub frame: usize,
    /// One end, m (frame `frame`).
    pub from: [f64; 3],
    /// The other end, m (frame `frame`).
    pub to: [f64; 3],
}

/// A sphere of the robot's volume (the robot file's `[[spheres]]`, what the navigation functions and the
/// collision monitor see), fixed to link frame `frame`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereOnFrame {
    /// The link frame, 1 … n.
    pub frame: usize,
    /// Centre in that frame, m.
    pub center: [f64; 3],
    /// Radius, m.
    pub radius: f64,
}

/// The robot of a run: which generated kinematics give its frames, and the shapes fixed to them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotGeometry {
    /// The robot file's `name`.
    pub name: String,
    /// The FNV-1a hash of the robot file's bytes: with the name, which generated robot the frames come from.
    pub file_fnv1a64: u64,
    /// Joints (= moving link frames).
    pub joints: usize,
    /// The chain from the base's origin through every joint's origin to the end effector.
    pub chain: Vec<Segment>,
    /// The robot file's spheres.
    pub spheres: Vec<SphereOnFrame>,
    /// The end effector in the last link frame (the robot file's `[tool]`): translation, m.
    pub tool_position: [f64; 3],
    /// The tool's rotation (last link frame ← end effector), rows.
    pub tool_rotation: [[f64; 3]; 3],
}

/// Segments shorter than this are not drawn, m.
const SHORTEST: f64 = 1e-9;

impl RobotGeometry {
    /// The geometry of `robot`, whose end effector is `tool` in its last link frame.
    ///
    /// The chain follows the file's joints. A DH link i (`Rz(θ)·Tz(d)·Tx(a)·Rx(α)` from frame i−1) moves
    /// along z_{i−1} by d, then along x_i by a; both pieces lie on the body of frame i, whose rotation
    /// about z_{i−1} leaves them in place, and in frame i they are −[a, d sin α, d cos α] → [−a, 0, 0] → 0.
    /// A general joint's origin is fixed in the parent's frame i−1: 0 → `origin_xyz`. The tool adds
    /// 0 → its translation in the last frame.
    pub fn of(robot: &Robot, tool: &IsometryMatrix3<f64>) -> RobotGeometry {
        let mut chain = Vec::new();
        let mut push = |frame: usize, from: Vector3<f64>, to: Vector3<f64>| {
            if (to - from).norm() > SHORTEST {
                chain.push(Segment {
                    frame,
                    from: from.into(),
                    to: to.into(),
                });
            }
        };
        for (k, link) in robot.links.iter().enumerate() {
            let i = k + 1;
            match link.joint() {
                Some(Joint::Dh { a, d, alpha, .. }) => {
                    let (s, c) = alpha.sin_cos();
                    let previous = -Vector3::new(a, d * s, d * c);
                    let elbow = Vector3::new(-a, 0.0, 0.0);
                    push(i, previous, elbow);
                    push(i, elbow, Vector3::zeros());
                }
                Some(Joint::General { origin_xyz, .. }) => {
                    push(i - 1, Vector3::zeros(), Vector3::from(origin_xyz));
                }
                // A robot file validates, so every link has a joint.
                None => {}
            }
        }
        let n = robot.links.len();
        push(n, Vector3::zeros(), tool.translation.vector);
        let r = tool.rotation.matrix();
        RobotGeometry {
            name: robot.name.clone(),
            file_fnv1a64: robot.file_fnv1a64,
            joints: n,
            chain,
            spheres: robot
                .spheres
                .iter()
                .map(|s| SphereOnFrame {
                    frame: s.link,
                    center: s.center,
                    radius: s.radius,
                })
                .collect(),
            tool_position: tool.translation.vector.into(),
            tool_rotation: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
        }
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;
    use nalgebra::{Point3, SVector};

    use super::*;
    use crate::plant::{GeneratedModel, PlantDynamics};
    use crate::robot::arm::SerialArm;
    use crate::robot::generated::{NP, NQ};

    /// The chain's segments, placed by the plant's generated frames at random q, join end to end from the
    /// base's origin to the end effector: the shapes are fixed where the kinematics says they are.
    fn chain_is_connected<R: surfnav_generated::GeneratedRobot<NQ, NP>>(robot: &Robot) {
        let arm = SerialArm::<NQ>::new(robot).unwrap();
        let geometry = RobotGeometry::of(robot, arm.tool());
        let model = GeneratedModel::<R, NQ, NP>::new();
        let limits = arm.limits();
        for k in 0..20 {
            let q = SVector::<f64, NQ>::from_fn(|i, _| {
                let u = ((k * 7 + i * 13) % 17) as f64 / 16.0;
                limits.q_min[i] + u * (limits.q_max[i] - limits.q_min[i])
            });
            let frames = model.frames(&q);
            let pose = |frame: usize| {
                if frame == 0 {
                    IsometryMatrix3::identity()
                } else {
                    frames.links[frame - 1]
                }
            };
            let mut at = Point3::origin();
            for s in &geometry.chain {
                let from = pose(s.frame) * Point3::from(s.from);
                assert_relative_eq!(from, at, epsilon = 1e-12);
                at = pose(s.frame) * Point3::from(s.to);
            }
            assert_relative_eq!(
                at.coords,
                frames.end_effector.translation.vector,
                epsilon = 1e-12
            );
        }
    }

    #[test]
    fn the_pumas_chain_runs_from_the_base_to_the_end_effector() {
        let robot = Robot::embedded().unwrap();
        chain_is_connected::<surfnav_generated::Puma560>(&robot);
        // The column, the upper arm, the elbow's offset d₃ and a₃, the forearm: nothing else has length.
        let geometry = RobotGeometry::of(&robot, &IsometryMatrix3::identity());
        assert_eq!(geometry.chain.len(), 5);
        assert_eq!(geometry.spheres.len(), robot.spheres.len());
    }

    #[test]
    fn the_ur5s_chain_runs_from_the_base_to_the_end_effector() {
        let robot = Robot::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/codegen/robots/ur5.toml"
        ))
        .unwrap();
        chain_is_connected::<surfnav_generated::Ur5>(&robot);
    }
}
