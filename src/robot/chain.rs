//! Forward kinematics over any [`Scalar`]: the DH frames' poses, the end effector's pose and points fixed to
//! the links, in the base frame (the notation of docs/navigation.md: o_i, z_i of frame i, o_0 = 0, z_0 = e_z).
//!
//! The same chaining as `SerialArm::frames` (`crate::robot::kinematics`), `T_i = T_{i−1}·Rz(q_i + offset)·
//! Tz(d)·Tx(a)·Rx(α)` as two plane rotations of the rotation's columns and two scaled additions, written once
//! for `f64` and dual numbers: with duals the derivatives of every pose with respect to q come along.

use nalgebra::{IsometryMatrix3, Matrix3};

use super::link::DhLink;
use crate::autodiff::scalar::{Scalar, Vec3};

/// A pose in the base frame: the columns x, y, z of its rotation and its origin.
#[derive(Debug, Clone, Copy)]
pub struct Frame<T> {
    /// x axis.
    pub x: Vec3<T>,
    /// y axis.
    pub y: Vec3<T>,
    /// z axis.
    pub z: Vec3<T>,
    /// Origin (m).
    pub origin: Vec3<T>,
}

impl<T: Scalar> Frame<T> {
    /// The base frame.
    pub fn base() -> Self {
        let (zero, one) = (T::zero(), T::one());
        Frame {
            x: [one, zero, zero],
            y: [zero, one, zero],
            z: [zero, zero, one],
            origin: [zero; 3],
        }
    }

    /// `self · Rz(q + offset)·Tz(d)·Tx(a)·Rx(α)`, the next DH frame (Siciliano et al. eq. 2.52), or for a
    /// general joint `self · origin · Rot(axis, q)`.
    #[inline(always)]
    fn then(&self, link: &DhLink, q: T) -> Self {
        if let Some(g) = &link.general {
            // URDF joint: the constant origin, then Rodrigues' rotation c·1 + s·[u]× + (1 − c)·u·uᵀ.
            let f = self.compose(&g.origin_rotation, &g.origin_translation.into());
            let (s, c) = q.sin_cos();
            let (k, u) = (T::one() - c, &g.axis);
            let skew = u.cross_matrix();
            let m = |r: usize, j: usize| {
                let v = k * (u[r] * u[j]) + s * skew[(r, j)];
                if r == j { v + c } else { v }
            };
            let column = |j: usize| -> Vec3<T> {
                std::array::from_fn(|n| f.x[n] * m(0, j) + f.y[n] * m(1, j) + f.z[n] * m(2, j))
            };
            return Frame {
                x: column(0),
                y: column(1),
                z: column(2),
                origin: f.origin,
            };
        }
        let (s, c) = (q + link.offset).sin_cos();
        let (ca, sa) = (link.cos_alpha, link.sin_alpha);
        // Rz(θ) turns the x and y columns; Tz(d) then Tx(a) move along the old z and the new x; Rx(α) turns
        // the y and z columns.
        let x: Vec3<T> = std::array::from_fn(|k| self.x[k] * c + self.y[k] * s);
        let y: Vec3<T> = std::array::from_fn(|k| self.y[k] * c - self.x[k] * s);
        Frame {
            x,
            y: std::array::from_fn(|k| y[k] * ca + self.z[k] * sa),
            z: std::array::from_fn(|k| self.z[k] * ca - y[k] * sa),
            origin: std::array::from_fn(|k| self.origin[k] + self.z[k] * link.d + x[k] * link.a),
        }
    }

    /// The point with coordinates `local` in this frame, in the base frame: origin + R·local.
    #[inline(always)]
    pub fn point(&self, local: &[f64; 3]) -> Vec3<T> {
        std::array::from_fn(|k| {
            self.origin[k] + self.x[k] * local[0] + self.y[k] * local[1] + self.z[k] * local[2]
        })
    }

    /// This pose times a constant rigid transform (rotation `rotation`, then `translation` in this frame).
    #[inline(always)]
    fn compose(&self, rotation: &Matrix3<f64>, translation: &[f64; 3]) -> Self {
        let column = |j: usize| -> Vec3<T> {
            std::array::from_fn(|k| {
                self.x[k] * rotation[(0, j)]
                    + self.y[k] * rotation[(1, j)]
                    + self.z[k] * rotation[(2, j)]
            })
        };
        Frame {
            x: column(0),
            y: column(1),
            z: column(2),
            origin: self.point(translation),
        }
    }
}

/// The poses of an `N`-joint arm at one configuration.
#[derive(Debug, Clone, Copy)]
pub struct Poses<T, const N: usize> {
    /// DH frames 1 … N: element i is frame i + 1 (frame 0 is [`Frame::base`]).
    pub frames: [Frame<T>; N],
    /// The end effector: the last frame times the robot file's tool.
    pub end_effector: Frame<T>,
}

/// The pose of every DH frame of the chain `links` and of the end effector (the last frame times `tool`) in
/// the base frame, for any scalar: `T_i = T_{i−1}·Rz(q_i + offset)·Tz(d)·Tx(a)·Rx(α)` (or a general
/// joint's origin and rotation), which [`SerialArm::poses`](super::arm::SerialArm::poses) calls.
///
/// `q`: joint angles, rad, `[N]`.
pub(crate) fn poses<T: Scalar, const N: usize>(
    links: &[DhLink; N],
    tool: &IsometryMatrix3<f64>,
    q: &[T; N],
) -> Poses<T, N> {
    let mut frames = [Frame::base(); N];
    let mut pose = Frame::base();
    for (i, frame) in frames.iter_mut().enumerate() {
        pose = pose.then(&links[i], q[i]);
        *frame = pose;
    }
    let end_effector = if *tool == IsometryMatrix3::identity() {
        // The PUMA's model ends at the wrist centre: skip 36 products by 0 and 1.
        pose
    } else {
        pose.compose(tool.rotation.matrix(), &tool.translation.vector.into())
    };
    Poses {
        frames,
        end_effector,
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;
    use nalgebra::{Const, Matrix3, SMatrix, SVector, Vector3};
    use num_dual::{Derivative, DualVec};

    use super::*;
    use crate::robot::arm::test_support::*;

    fn vector(v: &Vec3<f64>) -> Vector3<f64> {
        Vector3::from(*v)
    }

    #[test]
    fn f64_poses_equal_the_hand_written_frames() {
        let mut rng = rng();
        for arm in [puma(), puma_with_tool()] {
            for _ in 0..20 {
                let q = random_q(&arm, &mut rng);
                let poses = arm.poses(&<[f64; 6]>::from(q));
                for (frame, expected) in poses.frames.iter().zip(arm.frames(&q)) {
                    let r = Matrix3::from_columns(&[
                        vector(&frame.x),
                        vector(&frame.y),
                        vector(&frame.z),
                    ]);
                    assert_relative_eq!(r, *expected.rotation.matrix(), epsilon = 1e-15);
                    assert_relative_eq!(
                        vector(&frame.origin),
                        expected.translation.vector,
                        epsilon = 1e-15
                    );
                }
                let ee = arm.end_effector(&q);
                let e = &poses.end_effector;
                let r = Matrix3::from_columns(&[vector(&e.x), vector(&e.y), vector(&e.z)]);
                assert_relative_eq!(r, *ee.rotation.matrix(), epsilon = 1e-15);
                assert_relative_eq!(vector(&e.origin), ee.translation.vector, epsilon = 1e-15);
            }
        }
    }

    #[test]
    fn dual_derivative_of_the_end_effector_is_the_jacobian() {
        // Dual numbers along each joint give ∂p/∂q and ∂R/∂q; the hand-written Jacobian gives v and ω.
        let mut rng = rng();
        let arm = puma_with_tool();
        for _ in 0..10 {
            let q = random_q(&arm, &mut rng);
            let dual: [DualVec<f64, Const<6>>; 6] = std::array::from_fn(|i| {
                DualVec::new(
                    q[i],
                    Derivative::some(SVector::from_fn(|k, _| f64::from(k == i))),
                )
            });
            let e = arm.poses(&dual).end_effector;
            let d = |v: &DualVec<f64, Const<6>>| v.eps.unwrap_generic(Const::<6>, Const::<1>);
            let jacobian = arm.jacobian(&q);
            let r = Matrix3::from_columns(&[e.x, e.y, e.z].map(|c| Vector3::from(c.map(|v| v.re))));
            for j in 0..6 {
                let v = Vector3::from_fn(|k, _| d(&e.origin[k])[j]);
                assert_relative_eq!(
                    v,
                    jacobian.fixed_view::<3, 1>(0, j).into_owned(),
                    epsilon = 1e-14
                );
                // Ṙ Rᵀ = [ω]×.
                let r_dot = Matrix3::from_columns(
                    &[e.x, e.y, e.z].map(|c| Vector3::from(c.map(|v| d(&v)[j]))),
                );
                let w: SMatrix<f64, 3, 3> = r_dot * r.transpose();
                let omega = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
                assert_relative_eq!(
                    omega,
                    jacobian.fixed_view::<3, 1>(3, j).into_owned(),
                    epsilon = 1e-14
                );
            }
        }
    }
}
