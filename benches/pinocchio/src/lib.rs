//! # surfnav-pinocchio
//!
//! [Pinocchio](https://github.com/stack-of-tasks/pinocchio) 4.1 (C++, from pip's `pin`) on the same URDF
//! and inputs as the generated functions: the peer they are benchmarked against
//! (`cargo bench --features pinocchio --bench dynamics`). A C++ shim (`shim/surfnav_pinocchio.cpp`, built
//! by `build.rs` with `-O3` and the baseline target, as CasADi's C) loads the model once and reuses its
//! `pinocchio::Data`: no call allocates. Outputs have the generated functions' types and layouts.
//!
//! [`compare`] checks a model against a robot's generated functions; the bench runs it before timing and
//! `tests/against_generated.rs` on many seeded states. All `unsafe` is in `src/ffi.rs`.

mod ffi;

use std::path::{Path, PathBuf};
use surfnav_generated::traits::{ControlFunctions, DynamicsSet, DynamicsView, GeneratedDynamics};

/// Joints of the models this crate loads (both benchmarked arms have six).
pub const NQ: usize = 6;

/// A robot both sides know: its URDF for Pinocchio, its robot file for the generated functions, and the
/// URDF frame that is the generated end effector. Paths are relative to the workspace root.
#[derive(Clone, Copy, Debug)]
pub struct Peer {
    /// The generated functions' prefix.
    pub name: &'static str,
    pub urdf: &'static str,
    pub robot_file: &'static str,
    pub tool_frame: &'static str,
}

/// The UR5: URDF vendored from example-robot-data, the robot file imported from it; the tool is `tool0`.
pub const UR5: Peer = Peer {
    name: "ur5",
    urdf: "codegen/robots/urdf/ur5_robot.urdf",
    robot_file: "codegen/robots/ur5.toml",
    tool_frame: "tool0",
};

/// The PUMA-560: tests/data/puma560.urdf is the DH robot file written with general joints. Its root link
/// `world` is the DH base frame (the fixed `base_mount` and joint 1's origin compose to the identity) and
/// the DH frame 6 is `link6` (the robot file's tool is the identity; the URDF's own tool joints after
/// `link6` are not the robot file's and are left out).
pub const PUMA560: Peer = Peer {
    name: "puma560",
    urdf: "tests/data/puma560.urdf",
    robot_file: "codegen/robots/puma560.toml",
    tool_frame: "link6",
};

impl Peer {
    /// `path` (one of this peer's) from the workspace root.
    pub fn path(path: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(path)
    }
}

/// A Pinocchio model of an [`NQ`]-joint arm with its reused data.
#[derive(Debug)]
pub struct Pinocchio {
    handle: ffi::Handle,
}

impl Pinocchio {
    /// Loads `urdf` (pinocchio::urdf::buildModel) with the armature (G²·Jm per joint, kg·m², 0 where the
    /// robot file leaves it out) and `tool_frame` as the end effector; the error names what is wrong.
    pub fn load(urdf: &Path, tool_frame: &str, armature: &[f64; NQ]) -> Result<Self, String> {
        let path = urdf.to_str().ok_or("a URDF path that is not UTF-8")?;
        ffi::Handle::new(path, tool_frame, armature).map(|handle| Pinocchio { handle })
    }

    /// τ = RNEA(q, q̇, q̈), the peer of `<robot>_inverse_dynamics`.
    pub fn rnea(&mut self, q: &[f64; NQ], qd: &[f64; NQ], qdd: &[f64; NQ]) -> [f64; NQ] {
        self.handle.rnea(q, qd, qdd)
    }

    /// B(q) by the CRBA (both triangles), column-major: the peer of `<robot>_inertia`.
    pub fn crba(&mut self, q: &[f64; NQ]) -> [f64; NQ * NQ] {
        self.handle.crba(q)
    }

    /// C(q, q̇)q̇ + g(q) (nonLinearEffects).
    pub fn nonlinear_effects(&mut self, q: &[f64; NQ], qd: &[f64; NQ]) -> [f64; NQ] {
        self.handle.nle(q, qd)
    }

    /// C(q, q̇)q̇ (nonLinearEffects without gravity): the peer of `<robot>_coriolis`.
    pub fn coriolis(&mut self, q: &[f64; NQ], qd: &[f64; NQ]) -> [f64; NQ] {
        self.handle.coriolis(q, qd)
    }

    /// g(q) (computeGeneralizedGravity): the peer of `<robot>_gravity`.
    pub fn gravity(&mut self, q: &[f64; NQ]) -> [f64; NQ] {
        self.handle.gravity(q)
    }

    /// The tool's pose (4×4) and its Jacobian (6×NQ, LOCAL_WORLD_ALIGNED: linear rows first), column-major:
    /// the peers of `<robot>_fk` and `<robot>_jacobian`.
    pub fn fk_jacobian(&mut self, q: &[f64; NQ]) -> ([f64; 16], [f64; 6 * NQ]) {
        self.handle.fk_jacobian(q)
    }

    /// B, C(q, q̇)q̇, g, the tool's pose and J in one call: the peer of `<robot>_dynamics_set`.
    pub fn dynamics_set(&mut self, q: &[f64; NQ], qd: &[f64; NQ]) -> DynamicsSet<NQ> {
        self.handle.dynamics_set(q, qd)
    }
}

/// The largest difference of each output between Pinocchio and the generated functions, relative to
/// max(1, the generated output's largest magnitude): relative for outputs larger than 1, absolute below.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Differences {
    pub pose: f64,
    pub jacobian: f64,
    pub inertia: f64,
    pub coriolis: f64,
    pub nonlinear_effects: f64,
    pub gravity: f64,
    pub tau: f64,
    pub dynamics_set: f64,
}

impl Differences {
    /// Each output's name and difference.
    pub fn named(&self) -> [(&'static str, f64); 8] {
        [
            ("pose", self.pose),
            ("jacobian", self.jacobian),
            ("inertia", self.inertia),
            ("coriolis", self.coriolis),
            ("nonlinear_effects", self.nonlinear_effects),
            ("gravity", self.gravity),
            ("tau", self.tau),
            ("dynamics_set", self.dynamics_set),
        ]
    }

    /// The largest of each output over both.
    pub fn max(self, other: Differences) -> Differences {
        let (a, b) = (self.named(), other.named());
        let m = |k: usize| a[k].1.max(b[k].1);
        Differences {
            pose: m(0),
            jacobian: m(1),
            inertia: m(2),
            coriolis: m(3),
            nonlinear_effects: m(4),
            gravity: m(5),
            tau: m(6),
            dynamics_set: m(7),
        }
    }

    /// The name and difference of the first output over `tolerance`, if any.
    pub fn over(&self, tolerance: f64) -> Option<(&'static str, f64)> {
        self.named()
            .into_iter()
            .find(|(_, d)| d.is_nan() || *d > tolerance)
    }
}

/// max |a − b| / max(1, max |b|).
pub fn relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "outputs of different lengths");
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    let d = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    d / scale
}

/// Pinocchio against robot `R`'s generated functions at one state.
pub fn compare<R, const NP: usize>(
    pin: &mut Pinocchio,
    q: &[f64; NQ],
    qd: &[f64; NQ],
    qdd: &[f64; NQ],
) -> Differences
where
    R: GeneratedDynamics<NQ> + ControlFunctions<NQ, NP>,
{
    let (pose, jacobian) = pin.fk_jacobian(q);
    let (g, c) = (R::gravity(q), R::coriolis(q, qd));
    let nle: [f64; NQ] = std::array::from_fn(|i| c[i] + g[i]);
    let ours = R::default().dynamics_set(q, qd);
    let theirs = pin.dynamics_set(q, qd);
    let set = [
        relative(theirs.b(), ours.b()),
        relative(theirs.c(), ours.c()),
        relative(theirs.g(), ours.g()),
        relative(theirs.t_ee(), ours.t_ee()),
        relative(theirs.j(), ours.j()),
    ];
    Differences {
        pose: relative(&pose, R::fk(q).as_flattened()),
        jacobian: relative(&jacobian, R::jacobian(q).as_flattened()),
        inertia: relative(&pin.crba(q), R::inertia(q).as_flattened()),
        coriolis: relative(&pin.coriolis(q, qd), &c),
        nonlinear_effects: relative(&pin.nonlinear_effects(q, qd), &nle),
        gravity: relative(&pin.gravity(q), &g),
        tau: relative(&pin.rnea(q, qd, qdd), &R::inverse_dynamics(q, qd, qdd)),
        dynamics_set: set.into_iter().fold(0.0, f64::max),
    }
}
