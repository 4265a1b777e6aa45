//! One link's constants, precomputed from the robot file: the parts of its joint transform that do not depend
//! on the joint angle, its inertia about the frame origin, its axis and motion subspace. The hand-written
//! kinematics, dynamics and forward kinematics over any scalar chain these.

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::file::{Joint, Link};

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
    pub(crate) fn new(link: &Link) -> Self {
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
