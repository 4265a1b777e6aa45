//! The page's data: the scene, and per frame the link frames' poses (from the plant's generated forward
//! kinematics), the logged end effector, the reference, the contact force and the readout's values. One
//! JSON object, arrays per quantity (structure of arrays: the smallest text).

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, SVector, UnitQuaternion, Vector3};
use serde::Serialize;
use surfnav_generated::GeneratedRobot;

use super::ReplayError;
use super::robot::{Segment, SphereOnFrame};
use super::scene::{Ball, ReplayScene, SceneEllipsoid, placement};
use crate::plant::{GeneratedModel, PlantDynamics};
use crate::report::style::{BAD_REGION, MODES, REFERENCE, mode_color};
use crate::robot::generated::{NP, NQ};
use crate::robot::registry::{Visit, Which};
use crate::simulation::log::{LogRecord, LoggedMode};
use crate::surface::{Ellipsoid, exact_distance};

/// Frames per simulated second the page gets (and the first period of every mode).
pub const FRAMES_PER_SECOND: f64 = 50.0;

/// The longest the force arrow is drawn, m: the scale (m per N) is the largest of 2 cm/N, 1 cm/N, 5 mm/N,
/// … that keeps the run's largest force within it.
const LONGEST_ARROW_M: f64 = 0.3;

fn code(mode: LoggedMode) -> u8 {
    MODES.iter().position(|m| *m == mode).unwrap_or(0) as u8
}

/// The records the page shows: one every 1/[`FRAMES_PER_SECOND`] s of the log's period (every record of a
/// log slower than that), the first record of every mode after a switch, and the last record.
pub fn frame_indices(records: &[LogRecord]) -> Vec<usize> {
    let n = records.len();
    if n == 0 {
        return Vec::new();
    }
    let period = if n > 1 {
        (records[n - 1].t - records[0].t) / (n - 1) as f64
    } else {
        1.0
    };
    let stride = ((1.0 / (FRAMES_PER_SECOND * period)).round() as usize).max(1);
    (0..n)
        .filter(|&i| {
            i % stride == 0 || i == n - 1 || (i > 0 && records[i].mode != records[i - 1].mode)
        })
        .collect()
}

/// `x` rounded to a multiple of 1/`per_unit` (a power of ten), the closest `f64` to that decimal, so that
/// the JSON has its short text.
fn round(x: f64, per_unit: f64) -> f64 {
    (x * per_unit).round() / per_unit
}

/// `x` to 5 significant digits, `None` if not finite (JSON `null`).
fn significant(x: f64) -> Option<f64> {
    x.is_finite()
        .then(|| format!("{x:.4e}").parse().unwrap_or(x))
}

/// Positions to 10 µm, unit quaternions, normals and times to 10⁻⁶, forces to 0.1 mN.
const METRE: f64 = 1e5;
const UNIT: f64 = 1e6;
const NEWTON: f64 = 1e4;

fn pose7(pose: &IsometryMatrix3<f64>) -> [f64; 7] {
    let p = pose.translation.vector;
    let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
    [
        round(p.x, METRE),
        round(p.y, METRE),
        round(p.z, METRE),
        round(q.i, UNIT),
        round(q.j, UNIT),
        round(q.k, UNIT),
        round(q.w, UNIT),
    ]
}

fn rotation(rows: &[[f64; 3]; 3]) -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(Matrix3::from_fn(|i, j| rows[i][j]))
}

#[derive(Debug, Serialize)]
struct Shape {
    center: [f64; 3],
    semi_axes: [f64; 3],
    /// x, y, z, w.
    quaternion: [f64; 4],
}

fn shape(e: &SceneEllipsoid) -> Shape {
    let q = UnitQuaternion::from_rotation_matrix(&rotation(&e.rotation));
    Shape {
        center: e.center,
        semi_axes: e.semi_axes,
        quaternion: [q.i, q.j, q.k, q.w],
    }
}

#[derive(Debug, Serialize)]
struct Robot<'a> {
    name: &'a str,
    joints: usize,
    chain: &'a [Segment],
    spheres: &'a [SphereOnFrame],
    /// The end effector in the last link frame: x, y, z, then the quaternion x, y, z, w.
    tool: [f64; 7],
}

#[derive(Debug, Serialize)]
struct Mode {
    name: &'static str,
    color: String,
}

#[derive(Debug, Serialize)]
struct Switch {
    t: f64,
    from: u8,
    to: u8,
}

/// Per frame; vectors flattened (3 or 7 numbers per frame, in frame order).
#[derive(Debug, Default, Serialize)]
struct Frames {
    t: Vec<f64>,
    mode: Vec<u8>,
    /// Link frames 1 … n, world frame: 7 numbers each (position, quaternion x, y, z, w), n per frame.
    links: Vec<f64>,
    /// The logged end-effector position, world frame.
    end_effector: Vec<f64>,
    /// The trace's points: the logged position, or its foot point on the surface where the contact
    /// spring has it inside (by F/k, millimetres), so that the trace is not hidden in the surface.
    trace: Vec<f64>,
    /// The position the controller steers to (p_d1, p_d2 or p_d(t)).
    reference: Vec<f64>,
    reference_in_bad_region: Vec<u8>,
    normal_force: Vec<f64>,
    desired_force: Vec<f64>,
    /// The surface's outward normal at the end effector's foot point while in contact, else 0.
    force_direction: Vec<f64>,
    /// ‖p − p_d(t)‖ while tracking, m; `null` in the other modes.
    tracking_error: Vec<Option<f64>>,
    lyapunov: Vec<Option<f64>>,
    min_clearance: Vec<Option<f64>>,
}

/// Everything the page reads.
#[derive(Debug, Serialize)]
struct Data<'a> {
    scenario: &'a str,
    description: &'a str,
    start: Option<&'a str>,
    robot: Robot<'a>,
    base: [f64; 7],
    surface: Shape,
    obstacles: Vec<Shape>,
    bad_regions: &'a [Ball],
    surface_target: [f64; 3],
    epsilon_m: f64,
    modes: Vec<Mode>,
    reference_color: String,
    bad_region_color: String,
    force_scale_m_per_n: f64,
    switches: Vec<Switch>,
    frames: Frames,
}

fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// The generated robot the scene's frames come from: same name, same robot file bytes.
fn which(scene: &ReplayScene) -> Result<Which, ReplayError> {
    struct Identity;
    impl Visit for Identity {
        type Output = (&'static str, u64);
        fn visit<R: GeneratedRobot<NQ, NP, Robot = R>>(self) -> Self::Output {
            (R::NAME, R::ROBOT_FILE_FNV1A64)
        }
    }
    let robot = &scene.robot;
    Which::ALL
        .iter()
        .copied()
        .find(|w| w.visit(Identity) == (robot.name.as_str(), robot.file_fnv1a64))
        .filter(|_| robot.joints == NQ)
        .ok_or_else(|| {
            ReplayError::Data(format!(
                "robot `{}` (file hash {:016x}) is none of the generated robots: its file changed since the run, or it is another build's",
                robot.name, robot.file_fnv1a64
            ))
        })
}

/// The world poses of link frames 1 … n at each chosen record, 7 numbers each, from the plant's model.
fn link_poses(
    which: Which,
    base: &IsometryMatrix3<f64>,
    records: &[LogRecord],
    indices: &[usize],
) -> Vec<f64> {
    struct Poses<'a>(&'a IsometryMatrix3<f64>, &'a [LogRecord], &'a [usize]);
    impl Visit for Poses<'_> {
        type Output = Vec<f64>;
        fn visit<R: GeneratedRobot<NQ, NP, Robot = R>>(self) -> Vec<f64> {
            let Poses(base, records, indices) = self;
            let model = GeneratedModel::<R, NQ, NP>::new();
            let mut out = Vec::with_capacity(indices.len() * NQ * 7);
            for &i in indices {
                let frames = model.frames(&SVector::from(records[i].q));
                for link in &frames.links {
                    out.extend(pose7(&(base * link)));
                }
            }
            out
        }
    }
    which.visit(Poses(base, records, indices))
}

/// The force arrow's scale, m/N.
fn force_scale(records: &[LogRecord]) -> f64 {
    let largest = records
        .iter()
        .map(|r| r.normal_force.max(r.desired_force))
        .filter(|f| f.is_finite())
        .fold(0.0_f64, f64::max);
    // 2, 1, 0.5 cm/N, then each a tenth of the one three before, down to 10⁻⁹ m/N.
    (0..24)
        .map(|k| [0.02, 0.01, 0.005][k % 3] / 10f64.powi((k / 3) as i32))
        .find(|scale| largest * scale <= LONGEST_ARROW_M)
        .unwrap_or(1e-9)
}

/// The page's JSON text for `records` of a run of `scene`.
pub(super) fn json(records: &[LogRecord], scene: &ReplayScene) -> Result<String, ReplayError> {
    if records.is_empty() {
        return Err(ReplayError::Data("no records to replay".to_owned()));
    }
    let which = which(scene)?;
    let base = scene.base();
    let indices = frame_indices(records);
    let s = &scene.surface;
    let surface = Ellipsoid::new(
        Vector3::from(s.center),
        Vector3::from(s.semi_axes),
        {
            let (roll, pitch, yaw) = rotation(&s.rotation).euler_angles();
            Vector3::new(roll, pitch, yaw)
        },
        1.0,
    )
    .map_err(|e| ReplayError::Data(format!("surface: {e}")))?;

    let mut frames = Frames {
        links: link_poses(which, &base, records, &indices),
        ..Frames::default()
    };
    for &i in &indices {
        let r = &records[i];
        let p = Vector3::from(r.position);
        frames.t.push(round(r.t, UNIT));
        frames.mode.push(code(r.mode));
        frames
            .end_effector
            .extend(r.position.map(|x| round(x, METRE)));
        frames
            .reference
            .extend(r.reference.map(|x| round(x, METRE)));
        frames
            .reference_in_bad_region
            .push(u8::from(r.reference_in_bad_region));
        frames.normal_force.push(round(r.normal_force, NEWTON));
        frames.desired_force.push(round(r.desired_force, NEWTON));
        let distance = exact_distance(&surface, &p);
        let on_surface = if distance.signed_distance < 0.0 {
            p - distance.signed_distance * distance.normal
        } else {
            p
        };
        frames
            .trace
            .extend(on_surface.iter().map(|x| round(*x, METRE)));
        let direction = if r.normal_force > 0.0 {
            distance.normal
        } else {
            Vector3::zeros()
        };
        frames
            .force_direction
            .extend(direction.iter().map(|x| round(*x, UNIT)));
        frames.tracking_error.push(
            (r.mode == LoggedMode::Tracking)
                .then(|| round((p - Vector3::from(r.reference)).norm(), METRE))
                .filter(|e| e.is_finite()),
        );
        frames.lyapunov.push(significant(r.lyapunov));
        frames.min_clearance.push(significant(r.min_clearance));
    }
    let switches = records
        .windows(2)
        .filter(|w| w[0].mode != w[1].mode)
        .map(|w| Switch {
            t: round(w[1].t, UNIT),
            from: code(w[0].mode),
            to: code(w[1].mode),
        })
        .collect();
    let robot = &scene.robot;
    let tool = placement(&robot.tool_position, &robot.tool_rotation);
    let data = Data {
        scenario: &scene.scenario,
        description: &scene.description,
        start: scene.start.as_deref(),
        robot: Robot {
            name: &robot.name,
            joints: robot.joints,
            chain: &robot.chain,
            spheres: &robot.spheres,
            tool: pose7(&tool),
        },
        base: pose7(&base),
        surface: shape(&scene.surface),
        obstacles: scene.obstacles.iter().map(shape).collect(),
        bad_regions: &scene.bad_regions,
        surface_target: scene.surface_target,
        epsilon_m: scene.epsilon_m,
        modes: MODES
            .iter()
            .map(|m| Mode {
                name: m.name(),
                color: hex(mode_color(*m)),
            })
            .collect(),
        reference_color: hex(REFERENCE),
        bad_region_color: hex(BAD_REGION),
        force_scale_m_per_n: force_scale(records),
        switches,
        frames,
    };
    serde_json::to_string(&data).map_err(|e| ReplayError::Data(format!("page data: {e}")))
}
