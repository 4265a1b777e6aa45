//! The two forms of a robot file's joints against each other: the PUMA-560's DH table
//! (`codegen/robots/puma560.toml`) and the same arm written as general URDF joints (a fixed origin, then the
//! rotation about `axis`; `tests/data/puma560_joints.toml`, whose header derives each value). The hand-written
//! `SerialArm` of both must give the same pose, Jacobian, B, C(q, q̇)q̇, g and τ, and frames that differ by the
//! constant F_k = Tz(d_k)·Tx(a_k)·Rx(α_k) between link frame k and DH frame k.
//!
//! Tolerance: 1e-12 × the largest magnitude of each quantity, as in `handwritten_reference.rs`: both sides
//! are double precision with different operation orders (the DH side rotates by four sines and cosines, the
//! general side by 3×3 matrices), while a wrong frame, axis or inertia shows at 1e-6 or more.
//!
//! A second robot, the fixture with every origin and axis turned by arbitrary angles (no DH table describes
//! it), checks the general-joint code paths the PUMA's z axes and roll-only origins leave out: the Jacobian
//! against differences of the pose, B against RNEA, C(q, q̇)q̇ against the Lagrangian of B, g against the
//! gradient of the potential energy.

use nalgebra::{IsometryMatrix3, Rotation3, SMatrix, SVector, Translation3, Vector3};
use surfnav::robot::{Robot, arm::SerialArm};

type V6 = SVector<f64, 6>;

const TOLERANCE: f64 = 1e-12;
const JOINTS_FILE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/puma560_joints.toml"
);

fn dh_robot() -> Robot {
    Robot::embedded().unwrap()
}

fn joints_robot() -> Robot {
    Robot::load(JOINTS_FILE).unwrap()
}

/// A small deterministic generator (xorshift64*), uniform in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }

    fn state(&mut self, arm: &SerialArm<6>) -> (V6, V6, V6) {
        let l = arm.limits();
        let q = V6::from_fn(|i, _| self.range(l.q_min[i], l.q_max[i]));
        let qd = V6::from_fn(|_, _| self.range(-2.0, 2.0));
        let qdd = V6::from_fn(|_, _| self.range(-5.0, 5.0));
        (q, qd, qdd)
    }
}

/// The largest entry difference relative to the larger of the two quantities' largest magnitude, or to 1
/// for quantities below 1 (q̈ = 0 from τ = 0, say, comes out as 1e-16 on one side and 0 on the other).
fn relative_difference<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
) -> f64 {
    let scale = a.amax().max(b.amax()).max(1.0);
    (a - b).amax() / scale
}

/// Tracks the largest relative difference seen per quantity, and fails on one above `TOLERANCE`.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn check<const R: usize, const C: usize>(
        &mut self,
        what: &'static str,
        a: &SMatrix<f64, R, C>,
        b: &SMatrix<f64, R, C>,
    ) {
        let d = relative_difference(a, b);
        assert!(
            d <= TOLERANCE,
            "{what}: relative difference {d:e}\n{a}\n{b}"
        );
        match self.0.iter_mut().find(|(w, _)| *w == what) {
            Some((_, worst)) => *worst = worst.max(d),
            None => self.0.push((what, d)),
        }
    }
}

fn frame_matrix(frame: &surfnav::robot::chain::Frame<f64>) -> nalgebra::Matrix4<f64> {
    let mut m = nalgebra::Matrix4::identity();
    for (j, column) in [frame.x, frame.y, frame.z, frame.origin].iter().enumerate() {
        for r in 0..3 {
            m[(r, j)] = column[r];
        }
    }
    m
}

#[test]
fn the_joints_file_is_read_as_general_joints() {
    let robot = joints_robot();
    assert!(
        robot
            .links
            .iter()
            .all(|l| !l.is_dh() && l.joint().is_some())
    );
    assert!(dh_robot().links.iter().all(|l| l.is_dh()));
}

#[test]
fn general_joints_reproduce_the_dh_puma() {
    let (dh_file, joints_file) = (dh_robot(), joints_robot());
    let dh = SerialArm::<6>::new(&dh_file).unwrap();
    let general = SerialArm::<6>::new(&joints_file).unwrap();
    // DH frame k = link frame k · F_k, F_k = Tz(d)·Tx(a)·Rx(α) of DH link k.
    let f: Vec<IsometryMatrix3<f64>> = dh_file
        .links
        .iter()
        .map(|l| {
            IsometryMatrix3::from_parts(
                Translation3::new(l.a.unwrap(), 0.0, l.d.unwrap()),
                Rotation3::from_axis_angle(&Vector3::x_axis(), l.alpha.unwrap()),
            )
        })
        .collect();
    let mut rng = Rng(0x6a09_e667_f3bc_c908);
    let mut worst = Worst::default();
    for n in 0..60 {
        let (q, qd, qdd) = if n == 0 {
            (V6::zeros(), V6::zeros(), V6::zeros())
        } else {
            rng.state(&dh)
        };
        worst.check(
            "end effector",
            &dh.end_effector(&q).to_homogeneous(),
            &general.end_effector(&q).to_homogeneous(),
        );
        for (k, (a, b)) in dh.frames(&q).iter().zip(general.frames(&q)).enumerate() {
            worst.check("frames", &a.to_homogeneous(), &(b * f[k]).to_homogeneous());
        }
        worst.check("jacobian", &dh.jacobian(&q), &general.jacobian(&q));
        // The navigation layer's chaining over any scalar (here f64) against `frames`.
        let poses = general.poses(&<[f64; 6]>::from(q));
        for (frame, expected) in poses.frames.iter().zip(general.frames(&q)) {
            worst.check("poses", &frame_matrix(frame), &expected.to_homogeneous());
        }
        worst.check("B (CRBA)", &dh.crba(&q), &general.crba(&q));
        worst.check(
            "C(q, qd) qd",
            &dh.coriolis(&q, &qd),
            &general.coriolis(&q, &qd),
        );
        worst.check("g", &dh.gravity(&q), &general.gravity(&q));
        worst.check(
            "tau (RNEA)",
            &dh.rnea(&q, &qd, &qdd),
            &general.rnea(&q, &qd, &qdd),
        );
        worst.check(
            "C + g",
            &dh.nonlinear_effects(&q, &qd),
            &general.nonlinear_effects(&q, &qd),
        );
        let tau = dh.rnea(&q, &qd, &qdd);
        worst.check(
            "forward dynamics",
            &dh.forward_dynamics(&q, &qd, &tau).unwrap(),
            &general.forward_dynamics(&q, &qd, &tau).unwrap(),
        );
    }
    eprintln!("largest relative differences over 60 states: {:?}", worst.0);
}

/// The fixture with every joint's origin turned by `Rz(γ)·Ry(β)·Rx(α)` more and its axis tilted: a chain no
/// DH table describes, whose values are no longer those of a real arm but still a valid model.
fn twisted_robot() -> Robot {
    let mut robot = joints_robot();
    let mut rng = Rng(0xbb67_ae85_84ca_a73b);
    for link in &mut robot.links {
        let rpy = link.origin_rpy.unwrap();
        link.origin_rpy = Some(rpy.map(|a| a + rng.range(-1.0, 1.0)));
        let xyz = link.origin_xyz.unwrap();
        link.origin_xyz = Some(xyz.map(|x| x + rng.range(-0.1, 0.1)));
        let axis = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(0.5, 1.0),
        )
        .normalize();
        link.axis = Some(axis.into());
        // A link with mass everywhere, so that every term is exercised.
        link.mass += 0.5;
    }
    robot.validate().unwrap();
    robot
}

fn twisted_arm() -> SerialArm<6> {
    SerialArm::<6>::new(&twisted_robot()).unwrap()
}

fn unit(i: usize) -> V6 {
    V6::ith(i, 1.0)
}

#[test]
fn twisted_general_joints_jacobian_matches_differences_of_the_pose() {
    let arm = twisted_arm();
    let mut rng = Rng(1);
    let h = 1e-6;
    for _ in 0..10 {
        let (q, _, _) = rng.state(&arm);
        let poses = arm.poses(&<[f64; 6]>::from(q));
        for (frame, expected) in poses.frames.iter().zip(arm.frames(&q)) {
            let d = relative_difference(&frame_matrix(frame), &expected.to_homogeneous());
            assert!(d < 1e-14, "poses: {d:e}");
        }
        let jacobian = arm.jacobian(&q);
        let r = arm.end_effector(&q).rotation.into_inner();
        for i in 0..6 {
            let (plus, minus) = (
                arm.end_effector(&(q + h * unit(i))),
                arm.end_effector(&(q - h * unit(i))),
            );
            let v = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
            let w = (plus.rotation.matrix() - minus.rotation.matrix()) / (2.0 * h) * r.transpose();
            let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let column = jacobian.column(i);
            assert!(
                (column.fixed_rows::<3>(0) - v).amax() < 1e-8,
                "v, joint {i}"
            );
            assert!(
                (column.fixed_rows::<3>(3) - omega).amax() < 1e-8,
                "ω, joint {i}"
            );
        }
    }
}

#[test]
fn twisted_general_joints_dynamics_agree_with_each_other() {
    let arm = twisted_arm().with_armature(false);
    let robot = twisted_robot();
    let mut rng = Rng(2);
    let h = 1e-5;
    // Potential energy −Σ m_k g·p_Ck, with p_Ck from the link frames.
    let gravity = Vector3::from(robot.gravity);
    let potential = |q: &V6| -> f64 {
        arm.frames(q)
            .iter()
            .zip(&robot.links)
            .map(|(frame, link)| {
                -link.mass * gravity.dot(&(frame * nalgebra::Point3::from(link.com)).coords)
            })
            .sum()
    };
    for _ in 0..10 {
        let (q, qd, _) = rng.state(&arm);
        // B from the CRBA against RNEA: column i is τ(q, 0, e_i) − g(q).
        let b = arm.crba(&q);
        let g = arm.gravity(&q);
        let b_rnea =
            SMatrix::<f64, 6, 6>::from_fn(|r, c| arm.rnea(&q, &V6::zeros(), &unit(c))[r] - g[r]);
        assert!(relative_difference(&b, &b_rnea) < 1e-12, "B\n{b}\n{b_rnea}");
        // g against the gradient of the potential energy.
        let g_fd = V6::from_fn(|i, _| {
            (potential(&(q + h * unit(i))) - potential(&(q - h * unit(i)))) / (2.0 * h)
        });
        assert!(relative_difference(&g, &g_fd) < 1e-7, "g\n{g}\n{g_fd}");
        // C(q, q̇)q̇ = Ḃq̇ − ½ ∂(q̇ᵀBq̇)/∂q, Ḃ along q̇.
        let b_dot = (arm.crba(&(q + h * qd)) - arm.crba(&(q - h * qd))) / (2.0 * h);
        let kinetic_gradient = V6::from_fn(|i, _| {
            let e = |q: V6| (qd.transpose() * arm.crba(&q) * qd)[0];
            (e(q + h * unit(i)) - e(q - h * unit(i))) / (2.0 * h)
        });
        let c_lagrange = b_dot * qd - 0.5 * kinetic_gradient;
        let c = arm.coriolis(&q, &qd);
        assert!(
            relative_difference(&c, &c_lagrange) < 1e-7,
            "C\n{c}\n{c_lagrange}"
        );
    }
}
