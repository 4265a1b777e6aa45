//! Hand-written forward kinematics and geometric Jacobian of a [`SerialArm`] (revolute joints, standard DH
//! or general URDF joints: a fixed origin, then the rotation about the joint's axis), the reference for the generated `<robot>_frames`, `<robot>_fk` and `<robot>_jacobian`.
//!
//! Frames are chained as a 3×3 rotation and a translation, never as 4×4 products: appending
//! `Rz(θ)·Tz(d)·Tx(a)·Rx(α)` to a pose is two plane rotations of its columns and two scaled additions.
//! Poses are [`IsometryMatrix3`] (rotation stored as a matrix), so no quaternion is ever formed.
//!
//! Reference: B. Siciliano, L. Sciavicco, L. Villani, G. Oriolo, *Robotics: Modelling, Planning and
//! Control*, Springer 2009, §2.8 (DH convention, eq. 2.52) and §3.1 (geometric Jacobian, eq. 3.30).

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, SMatrix, SVector, Translation3, Vector3};

use super::arm::SerialArm;
use super::link::DhLink;

/// A pose being chained: rotation columns (x, y, z axes) and origin, in the base frame.
#[derive(Clone, Copy)]
struct Pose {
    x: Vector3<f64>,
    y: Vector3<f64>,
    z: Vector3<f64>,
    p: Vector3<f64>,
}

impl Pose {
    const IDENTITY: Pose = Pose {
        x: Vector3::new(1.0, 0.0, 0.0),
        y: Vector3::new(0.0, 1.0, 0.0),
        z: Vector3::new(0.0, 0.0, 1.0),
        p: Vector3::new(0.0, 0.0, 0.0),
    };

    /// `R·v` for a vector `v` given in this pose's axes.
    #[inline(always)]
    fn mul(&self, v: &Vector3<f64>) -> Vector3<f64> {
        v.x * self.x + v.y * self.y + v.z * self.z
    }

    /// `self · Rz(q + offset)·Tz(d)·Tx(a)·Rx(α)`, or for a general joint `self · origin · Rot(axis, q)`.
    #[inline(always)]
    fn then(&self, link: &DhLink, q: f64) -> Pose {
        if let Some(g) = &link.general {
            let m = g.origin_rotation * g.joint_rotation(q);
            return Pose {
                x: self.mul(&m.column(0).into_owned()),
                y: self.mul(&m.column(1).into_owned()),
                z: self.mul(&m.column(2).into_owned()),
                p: self.p + self.mul(&g.origin_translation),
            };
        }
        let (s, c) = (q + link.offset).sin_cos();
        let (ca, sa) = (link.cos_alpha, link.sin_alpha);
        // Rz(θ) turns the x and y columns; Tz(d) then Tx(a) move along the old z and the new x;
        // Rx(α) turns the y and z columns.
        let x = c * self.x + s * self.y;
        let y = c * self.y - s * self.x;
        Pose {
            x,
            y: ca * y + sa * self.z,
            z: ca * self.z - sa * y,
            p: self.p + link.d * self.z + link.a * x,
        }
    }

    fn isometry(&self) -> IsometryMatrix3<f64> {
        IsometryMatrix3::from_parts(
            Translation3::from(self.p),
            Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[self.x, self.y, self.z])),
        )
    }
}

impl<const N: usize> SerialArm<N> {
    /// Pose of every link frame in the base frame: element i is frame i+1, `T₀,ᵢ₊₁ = ∏ₖ Rz(qₖ + offsetₖ)·
    /// Tz(dₖ)·Tx(aₖ)·Rx(αₖ)` for DH links (Siciliano et al. eq. 2.50–2.52), `origin_k·Rot(axis_k, q_k)` for
    /// general joints.
    ///
    /// `q`: joint angles, rad, `[N]`. Returns `N` rigid transforms (m, rad); the last one is the last DH
    /// frame, without the tool.
    pub fn frames(&self, q: &SVector<f64, N>) -> [IsometryMatrix3<f64>; N] {
        let mut frames = [IsometryMatrix3::identity(); N];
        let mut pose = Pose::IDENTITY;
        for (i, frame) in frames.iter_mut().enumerate() {
            pose = pose.then(&self.links[i], q[i]);
            *frame = pose.isometry();
        }
        frames
    }

    /// Pose of the end effector in the base frame: the last DH frame times the robot file's tool.
    ///
    /// `q`: joint angles, rad, `[N]`.
    pub fn end_effector(&self, q: &SVector<f64, N>) -> IsometryMatrix3<f64> {
        let mut pose = Pose::IDENTITY;
        for (link, &qi) in self.links.iter().zip(q.iter()) {
            pose = pose.then(link, qi);
        }
        pose.isometry() * self.tool
    }

    /// Geometric Jacobian of the end effector in the base frame, rows `[v; ω]` (linear velocity of the tool
    /// centre point, m/s, then angular velocity, rad/s, per rad/s of each joint): for revolute joint i,
    /// column i is `[z_{i−1} × (p_e − p_{i−1}); z_{i−1}]` (Siciliano et al. eq. 3.30).
    ///
    /// `q`: joint angles, rad, `[N]`. Returns `[6 × N]`.
    pub fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        self.fk_jacobian(q).1
    }

    /// [`end_effector`](Self::end_effector) and [`jacobian`](Self::jacobian) from one pass of the chain.
    pub fn fk_jacobian(&self, q: &SVector<f64, N>) -> (IsometryMatrix3<f64>, SMatrix<f64, 6, N>) {
        // Each joint's axis and a point on it: for DH, z_{i−1} and p_{i−1} of the frame before the joint;
        // for a general joint, the axis in frame i and frame i's origin (the joint frame's).
        let mut axes = [Vector3::zeros(); N];
        let mut origins = [Vector3::zeros(); N];
        let mut pose = Pose::IDENTITY;
        for i in 0..N {
            let link = &self.links[i];
            let before = pose;
            pose = pose.then(link, q[i]);
            (axes[i], origins[i]) = match &link.general {
                None => (before.z, before.p),
                Some(g) => (pose.mul(&g.axis), pose.p),
            };
        }
        let end = pose.isometry() * self.tool;
        let p_e = end.translation.vector;
        let mut jacobian = SMatrix::<f64, 6, N>::zeros();
        for i in 0..N {
            let v = axes[i].cross(&(p_e - origins[i]));
            jacobian.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            jacobian.fixed_view_mut::<3, 1>(3, i).copy_from(&axes[i]);
        }
        (end, jacobian)
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;
    use nalgebra::{Matrix4, SMatrix, SVector, Vector3, Vector6};

    use crate::robot::Robot;
    use crate::robot::arm::test_support::*;

    /// Textbook homogeneous DH matrix, built entry by entry (Siciliano et al. eq. 2.52).
    fn dh_matrix(a: f64, d: f64, alpha: f64, theta: f64) -> Matrix4<f64> {
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = alpha.sin_cos();
        #[rustfmt::skip]
        let m = Matrix4::new(
            ct, -st * ca,  st * sa, a * ct,
            st,  ct * ca, -ct * sa, a * st,
            0.0,      sa,       ca,      d,
            0.0,     0.0,      0.0,    1.0,
        );
        m
    }

    /// The PUMA's DH table straight from its robot file (not through `DhLink`), chained as 4×4 products.
    fn puma_matrices(q: &SVector<f64, 6>) -> Vec<Matrix4<f64>> {
        let robot = Robot::from_toml_str(crate::robot::generated::ROBOT_TOML).unwrap();
        let mut t = Matrix4::identity();
        robot
            .links
            .iter()
            .zip(q.iter())
            .map(|(link, &qi)| {
                t *= dh_matrix(
                    link.a.unwrap(),
                    link.d.unwrap(),
                    link.alpha.unwrap(),
                    qi + link.offset.unwrap(),
                );
                t
            })
            .collect()
    }

    #[test]
    fn frames_equal_the_product_of_homogeneous_dh_matrices() {
        let arm = puma();
        let mut rng = rng();
        for _ in 0..20 {
            let q = random_q(&arm, &mut rng);
            for (frame, expected) in arm.frames(&q).iter().zip(puma_matrices(&q)) {
                assert_relative_eq!(frame.to_homogeneous(), expected, epsilon = 1e-14);
            }
            assert_relative_eq!(
                arm.end_effector(&q).to_homogeneous(),
                puma_matrices(&q)[5],
                epsilon = 1e-14
            );
        }
    }

    #[test]
    fn end_effector_is_last_frame_times_tool() {
        let arm = puma_with_tool();
        let q = SVector::<f64, 6>::from([0.1, 0.7, -2.0, 0.5, 1.2, -0.4]);
        let expected = puma_matrices(&q)[5] * arm.tool().to_homogeneous();
        assert_relative_eq!(
            arm.end_effector(&q).to_homogeneous(),
            expected,
            epsilon = 1e-14
        );
        assert_relative_eq!(
            arm.fk_jacobian(&q).0.to_homogeneous(),
            expected,
            epsilon = 1e-14
        );
    }

    #[test]
    fn frames_are_rigid_transforms() {
        let arm = puma();
        let mut rng = rng();
        let q = random_q(&arm, &mut rng);
        for frame in arm.frames(&q) {
            let r = frame.rotation.matrix();
            assert_relative_eq!(
                r.transpose() * r,
                nalgebra::Matrix3::identity(),
                epsilon = 1e-14
            );
            assert_relative_eq!(r.determinant(), 1.0, epsilon = 1e-14);
        }
    }

    /// Central differences of the pose along each joint: linear velocity from the position, angular velocity
    /// from `Ṙ Rᵀ = [ω]×`.
    fn finite_difference_jacobian(
        arm: &crate::robot::arm::SerialArm<6>,
        q: &SVector<f64, 6>,
    ) -> SMatrix<f64, 6, 6> {
        let alpha = 1e-7;
        let r = arm.end_effector(q).rotation.into_inner();
        let mut jacobian = SMatrix::<f64, 6, 6>::zeros();
        for i in 0..6 {
            let mut step = SVector::<f64, 6>::zeros();
            step[i] = alpha;
            let (plus, minus) = (arm.end_effector(&(q + step)), arm.end_effector(&(q - step)));
            let dp = (plus.translation.vector - minus.translation.vector) / (2.0 * alpha);
            let dr = (plus.rotation.matrix() - minus.rotation.matrix()) / (2.0 * alpha);
            let w = dr * r.transpose();
            let omega = Vector3::new(
                w[(2, 1)] - w[(1, 2)],
                w[(0, 2)] - w[(2, 0)],
                w[(1, 0)] - w[(0, 1)],
            ) / 2.0;
            jacobian.set_column(
                i,
                &Vector6::new(dp.x, dp.y, dp.z, omega.x, omega.y, omega.z),
            );
        }
        jacobian
    }

    #[test]
    fn jacobian_matches_central_differences_of_the_pose() {
        // Truncation error is O(α²·|∂³p|) ≈ 1e-14; rounding is O(ε/α) ≈ 1e-9: tolerance sqrt(α)·0.01.
        let mut rng = rng();
        for arm in [puma(), puma_with_tool()] {
            for _ in 0..20 {
                let q = random_q(&arm, &mut rng);
                assert_relative_eq!(
                    arm.jacobian(&q),
                    finite_difference_jacobian(&arm, &q),
                    epsilon = 3e-6
                );
            }
        }
    }

    #[test]
    fn jacobian_maps_joint_rates_to_the_velocity_of_a_moving_pose() {
        // A second, directional check: d/dt of the pose along q(t) = q + t·q̇ equals J q̇.
        let arm = puma_with_tool();
        let mut rng = rng();
        let q = random_q(&arm, &mut rng);
        let qd = random_vector(1.0, &mut rng);
        let h = 1e-6;
        let (plus, minus) = (
            arm.end_effector(&(q + h * qd)),
            arm.end_effector(&(q - h * qd)),
        );
        let v = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
        let twist = arm.jacobian(&q) * qd;
        assert_relative_eq!(twist.fixed_rows::<3>(0).into_owned(), v, epsilon = 1e-7);
    }
}
