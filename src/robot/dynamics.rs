//! Hand-written rigid-body dynamics of a [`SerialArm`]: the terms of the paper's eq. (1),
//!
//! > B(q)·q̈ + C(q, q̇) + g(q) + Jᵀ(q)·F = τ,
//!
//! with C(q, q̇) the Coriolis and centrifugal torque vector (C(q, q̇)·q̇ in the matrix notation of the
//! textbooks), g(q) the gravity torque (the paper's gr(q)) and F the wrench that the end effector exerts on
//! the environment. They are the reference for the generated `<robot>_inertia`, `_coriolis`, `_gravity` and
//! inverse dynamics.
//!
//! Two independent algorithms, each in the link-frame form (every vector of link i in DH frame i, so that
//! inertias stay constant and only the 4-term DH rotations are applied between frames):
//! - recursive Newton–Euler (RNEA) for τ(q, q̇, q̈), g(q) and C(q, q̇): J. Y. S. Luh, M. W. Walker,
//!   R. P. C. Paul, "On-line computational scheme for mechanical manipulators", ASME J. Dyn. Sys. Meas.
//!   Control 102, 1980; B. Siciliano, L. Sciavicco, L. Villani, G. Oriolo, *Robotics: Modelling, Planning and
//!   Control*, Springer 2009, §7.5.2–7.5.3 (eq. 7.107–7.112);
//! - composite rigid body algorithm (CRBA) for B(q): R. Featherstone, *Rigid Body Dynamics Algorithms*,
//!   Springer 2008, ch. 6 (Table 6.2), with spatial inertias kept as (mass, first moment, inertia about the
//!   frame origin).
//!
//! Units: q in rad, q̇ in rad/s, q̈ in rad/s², τ in N·m, B in kg·m². The motor armature G²·Jm (when the arm
//! has it on) adds G²·Jm·q̈ to τ and G²·Jm to the diagonal of B, as the Robotics Toolbox does. Joint friction
//! is not modelled.

use nalgebra::{Cholesky, Matrix3, SMatrix, SVector, Vector3};

use super::arm::SerialArm;
use super::link::LinkRotation;

impl<const N: usize> SerialArm<N> {
    /// Inverse dynamics τ = B(q)·q̈ + C(q, q̇) + g(q), the left side of eq. (1) without the contact term
    /// Jᵀ(q)·F, by the recursive Newton–Euler algorithm with the robot file's gravity (Luh, Walker and Paul
    /// 1980; Siciliano et al. §7.5).
    ///
    /// `q` joint angles, rad, `[N]`; `qd` joint rates, rad/s, `[N]`; `qdd` joint accelerations, rad/s², `[N]`.
    /// Returns the joint torques, N·m, `[N]`, including the armature G²·Jm·q̈ when it is on.
    pub fn rnea(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let mut tau =
            self.newton_euler::<true>(&self.rotations(q), qd, qdd, &self.base_acceleration);
        if self.armature {
            tau += self.armature_inertia.component_mul(qdd);
        }
        tau
    }

    /// Gravity torque g(q) of eq. (1), N·m, `[N]`: the torque that holds the arm still at `q` (rad, `[N]`).
    ///
    /// Equals `rnea(q, 0, 0)`, from a Newton–Euler pass with the velocity and acceleration terms left out.
    pub fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        let zero = SVector::zeros();
        self.newton_euler::<false>(&self.rotations(q), &zero, &zero, &self.base_acceleration)
    }

    /// Coriolis and centrifugal torque C(q, q̇) of eq. (1) (C(q, q̇)·q̇ as a matrix times q̇), N·m, `[N]`.
    ///
    /// `q` rad, `[N]`; `qd` rad/s, `[N]`. A Newton–Euler pass with q̈ = 0 and gravity off.
    pub fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.newton_euler::<true>(&self.rotations(q), qd, &SVector::zeros(), &Vector3::zeros())
    }

    /// C(q, q̇) + g(q) of eq. (1) in one Newton–Euler pass (`rnea(q, qd, 0)`), N·m, `[N]`: the bias that the
    /// inverse dynamics control law τ = B(q)·u + C(q, q̇) + g(q) + Jᵀ(q)·F adds to B(q)·u.
    ///
    /// `q` rad, `[N]`; `qd` rad/s, `[N]`.
    pub fn nonlinear_effects(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let zero = SVector::zeros();
        self.newton_euler::<true>(&self.rotations(q), qd, &zero, &self.base_acceleration)
    }

    /// Joint-space inertia matrix B(q) of eq. (1), kg·m², `[N × N]`, symmetric positive definite, by the
    /// composite rigid body algorithm (Featherstone 2008, ch. 6, Table 6.2), plus the armature G²·Jm on the
    /// diagonal when it is on.
    ///
    /// `q` joint angles, rad, `[N]`.
    pub fn crba(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.composite_rigid_body(&self.rotations(q))
    }

    /// Forward dynamics: solves eq. (1) for q̈ = B(q)⁻¹·(τ − C(q, q̇) − g(q)) by Cholesky factorisation of the
    /// CRBA's B(q). For a contact wrench F, pass `tau − Jᵀ(q)·F`.
    ///
    /// `q` rad, `[N]`; `qd` rad/s, `[N]`; `tau` N·m, `[N]`. Returns q̈, rad/s², `[N]`, or `None` when B(q) is not
    /// numerically positive definite (a non-finite input, or a robot file whose links and armature are all
    /// massless about some joint).
    pub fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> Option<SVector<f64, N>> {
        // One set of sines and cosines for both passes.
        let rotations = self.rotations(q);
        let zero = SVector::zeros();
        let bias = self.newton_euler::<true>(&rotations, qd, &zero, &self.base_acceleration);
        Cholesky::new(self.composite_rigid_body(&rotations)).map(|b| b.solve(&(tau - bias)))
    }

    /// The DH rotations of every joint at `q`.
    #[inline(always)]
    fn rotations(&self, q: &SVector<f64, N>) -> [LinkRotation; N] {
        std::array::from_fn(|i| self.links[i].rotation(q[i]))
    }

    /// CRBA (Featherstone 2008, Table 6.2) in DH link frames, with the armature when it is on.
    #[inline(always)]
    fn composite_rigid_body(&self, rotations: &[LinkRotation; N]) -> SMatrix<f64, N, N> {
        let mut b = SMatrix::<f64, N, N>::zeros();
        // Composite body of links i..N, in frame i, about its origin: mass, first moment, inertia.
        let mut mass = 0.0;
        let mut moment = Vector3::zeros();
        let mut inertia = Matrix3::zeros();
        for i in (0..N).rev() {
            let link = &self.links[i];
            if i + 1 < N {
                // Carry the composite of links i+1..N from frame i+1 (origin O_{i+1}) into frame i
                // (origin O_i): rotate, then shift by p = O_{i+1} − O_i (parallel axes with a first moment).
                let rotation = &rotations[i + 1];
                let p = self.links[i + 1].translation(rotation);
                let u = rotation.apply(&moment);
                inertia = rotate_symmetric(rotation, &inertia)
                    + Matrix3::from_diagonal_element(mass * p.norm_squared() + 2.0 * p.dot(&u))
                    - (mass * p + u) * p.transpose()
                    - p * u.transpose();
                moment = u + mass * p;
            }
            mass += link.mass;
            moment += link.first_moment;
            inertia += link.inertia_origin;

            // Spatial force I_i^c·S_i that the composite needs for a unit acceleration of joint i, where
            // S_i = (ω = axis, v = axis_velocity) is joint i's motion at O_i; then carried down the chain.
            let (w, v) = (&link.axis, &link.axis_velocity);
            let mut force = mass * v + w.cross(&moment);
            let mut torque = inertia * w + moment.cross(v);
            b[(i, i)] = torque.dot(w) + force.dot(v);
            for j in (0..i).rev() {
                let rotation = &rotations[j + 1];
                force = rotation.apply(&force);
                torque =
                    rotation.apply(&torque) + self.links[j + 1].translation(rotation).cross(&force);
                let lj = &self.links[j];
                let bij = torque.dot(&lj.axis) + force.dot(&lj.axis_velocity);
                b[(i, j)] = bij;
                b[(j, i)] = bij;
            }
        }
        if self.armature {
            for i in 0..N {
                b[(i, i)] += self.armature_inertia[i];
            }
        }
        b
    }

    /// Recursive Newton–Euler in link frames (Siciliano et al. eq. 7.107–7.112, written with each link's
    /// first moment and inertia about its frame origin). `MOTION = false` assumes q̇ = q̈ = 0 and skips every
    /// velocity and acceleration term. `base_acceleration` is −gravity (or zero), in the base frame. The
    /// armature is not included.
    #[inline(always)]
    fn newton_euler<const MOTION: bool>(
        &self,
        rotations: &[LinkRotation; N],
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        base_acceleration: &Vector3<f64>,
    ) -> SVector<f64, N> {
        // Per link, in its frame: net force m·a_C and net moment about the frame origin.
        let mut forces = [Vector3::zeros(); N];
        let mut moments = [Vector3::zeros(); N];

        // Outward: angular velocity, angular acceleration and origin acceleration of frame i, in frame i.
        let mut omega = Vector3::zeros();
        let mut omega_dot = Vector3::zeros();
        let mut accel = *base_acceleration;
        for i in 0..N {
            let link = &self.links[i];
            let rotation = &rotations[i];
            if let Some(g) = &link.general {
                // URDF joint: its axis passes through O_i, so O_i moves with link i−1; in frame i−1 the
                // axis is `axis_parent`.
                if MOTION {
                    let p = &g.origin_translation;
                    let a = accel + omega_dot.cross(p) + omega.cross(&omega.cross(p));
                    let u = &g.axis_parent;
                    let wd = omega_dot + qdd[i] * u + qd[i] * omega.cross(u);
                    omega = rotation.apply_transpose(&(omega + qd[i] * u));
                    omega_dot = rotation.apply_transpose(&wd);
                    accel = rotation.apply_transpose(&a);
                } else {
                    accel = rotation.apply_transpose(&accel);
                }
            } else if MOTION {
                // In frame i−1 the joint axis is z = [0, 0, 1]; ω_{i−1} × z = [ω_y, −ω_x, 0].
                let w = Vector3::new(omega.x, omega.y, omega.z + qd[i]);
                let wd = Vector3::new(
                    omega_dot.x + qd[i] * omega.y,
                    omega_dot.y - qd[i] * omega.x,
                    omega_dot.z + qdd[i],
                );
                omega = rotation.apply_transpose(&w);
                omega_dot = rotation.apply_transpose(&wd);
                let r = &link.origin_step;
                accel = rotation.apply_transpose(&accel)
                    + omega_dot.cross(r)
                    + omega.cross(&omega.cross(r));
            } else {
                accel = rotation.apply_transpose(&accel);
            }
            if MOTION {
                let h = &link.first_moment;
                let i_omega = link.inertia_origin * omega;
                forces[i] = link.mass * accel + omega_dot.cross(h) + omega.cross(&omega.cross(h));
                moments[i] =
                    link.inertia_origin * omega_dot + omega.cross(&i_omega) + h.cross(&accel);
            } else {
                forces[i] = link.mass * accel;
                moments[i] = link.first_moment.cross(&accel);
            }
        }

        // Inward: force and moment (about O_{i−1}) that link i−1 exerts on link i, in frame i.
        let mut tau = SVector::<f64, N>::zeros();
        let mut force = Vector3::zeros();
        let mut moment = Vector3::zeros();
        for i in (0..N).rev() {
            let link = &self.links[i];
            if i + 1 < N {
                force = rotations[i + 1].apply(&force);
                moment = rotations[i + 1].apply(&moment);
            }
            force += forces[i];
            if link.general.is_some() {
                // The axis passes through O_i: read τ there, then carry the moment to O_{i−1}.
                moment += moments[i];
                tau[i] = moment.dot(&link.axis);
                moment += link.origin_step(&rotations[i]).cross(&force);
            } else {
                moment += moments[i] + link.origin_step.cross(&force);
                tau[i] = moment.dot(&link.axis);
            }
        }
        tau
    }
}

/// `R·I·Rᵀ` for a symmetric `I`.
#[inline(always)]
fn rotate_symmetric(rotation: &LinkRotation, inertia: &Matrix3<f64>) -> Matrix3<f64> {
    // A = R·I column by column; R·I·Rᵀ = (R·Aᵀ)ᵀ = R·Aᵀ, since the result is symmetric.
    let a = Matrix3::from_columns(&[
        rotation.apply(&inertia.column(0).into_owned()),
        rotation.apply(&inertia.column(1).into_owned()),
        rotation.apply(&inertia.column(2).into_owned()),
    ]);
    Matrix3::from_columns(&[
        rotation.apply(&a.row(0).transpose()),
        rotation.apply(&a.row(1).transpose()),
        rotation.apply(&a.row(2).transpose()),
    ])
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;
    use nalgebra::{Point3, SMatrix, SVector, Vector3};

    use crate::robot::arm::{SerialArm, test_support::*};

    type V6 = SVector<f64, 6>;

    /// The states the tests visit: zero and non-zero q, q̇, q̈ (as Pinocchio's tests do).
    fn states(arm: &SerialArm<6>) -> Vec<(V6, V6, V6)> {
        let mut rng = rng();
        let mut states = vec![(V6::zeros(), V6::zeros(), V6::zeros())];
        for _ in 0..20 {
            let q = random_q(arm, &mut rng);
            states.push((q, V6::zeros(), V6::zeros()));
            states.push((q, random_vector(2.0, &mut rng), V6::zeros()));
            states.push((q, V6::zeros(), random_vector(5.0, &mut rng)));
            states.push((
                q,
                random_vector(2.0, &mut rng),
                random_vector(5.0, &mut rng),
            ));
        }
        states
    }

    fn arms() -> [SerialArm<6>; 3] {
        [puma(), puma().with_armature(false), puma_with_tool()]
    }

    #[test]
    fn crba_equals_rnea_columns() {
        // B e_i = τ(q, 0, e_i) − g(q): Newton–Euler and the composite-body recursion share no code but the
        // link constants.
        for arm in arms() {
            for (q, _, _) in states(&arm) {
                let b = arm.crba(&q);
                let g = arm.gravity(&q);
                for i in 0..6 {
                    let column = arm.rnea(&q, &V6::zeros(), &V6::ith(i, 1.0)) - g;
                    assert_relative_eq!(b.column(i).into_owned(), column, epsilon = 1e-12);
                }
            }
        }
    }

    #[test]
    fn inertia_matrix_is_symmetric_positive_definite() {
        for arm in arms() {
            for (q, _, _) in states(&arm) {
                let b = arm.crba(&q);
                assert_relative_eq!(b, b.transpose(), epsilon = 1e-15);
                let eigenvalues = b.symmetric_eigen().eigenvalues;
                assert!(
                    eigenvalues.min() > 0.0,
                    "B(q) not positive definite at {q}: {eigenvalues}"
                );
            }
        }
    }

    #[test]
    fn armature_adds_g2_jm_on_the_diagonal() {
        let (with, without) = (puma(), puma().with_armature(false));
        let q = random_q(&with, &mut rng());
        let expected = SMatrix::<f64, 6, 6>::from_diagonal(with.armature_inertia());
        assert_relative_eq!(with.crba(&q) - without.crba(&q), expected, epsilon = 1e-14);
    }

    #[test]
    fn gravity_and_coriolis_split_rnea() {
        // τ(q, q̇, q̈) = B q̈ + C(q, q̇) + g(q), with B from CRBA.
        for arm in arms() {
            for (q, qd, qdd) in states(&arm) {
                let expected = arm.crba(&q) * qdd + arm.coriolis(&q, &qd) + arm.gravity(&q);
                assert_relative_eq!(arm.rnea(&q, &qd, &qdd), expected, epsilon = 1e-11);
                assert_relative_eq!(
                    arm.gravity(&q),
                    arm.rnea(&q, &V6::zeros(), &V6::zeros()),
                    epsilon = 1e-12
                );
                assert_relative_eq!(
                    arm.nonlinear_effects(&q, &qd),
                    arm.coriolis(&q, &qd) + arm.gravity(&q),
                    epsilon = 1e-12
                );
            }
        }
    }

    #[test]
    fn forward_dynamics_inverts_rnea() {
        for arm in arms() {
            for (q, qd, qdd) in states(&arm) {
                let tau = arm.rnea(&q, &qd, &qdd);
                let qdd_back = arm
                    .forward_dynamics(&q, &qd, &tau)
                    .expect("B(q) is positive definite");
                assert_relative_eq!(qdd_back, qdd, epsilon = 1e-9);
            }
        }
        let arm = puma();
        assert!(
            arm.forward_dynamics(&V6::repeat(f64::NAN), &V6::zeros(), &V6::zeros())
                .is_none()
        );
    }

    /// Potential energy U(q) = −Σ mᵢ gravityᵀ·c_i(q), from the forward kinematics' frames alone.
    fn potential_energy(arm: &SerialArm<6>, q: &V6) -> f64 {
        let gravity = arm.gravity_vector();
        arm.frames(q)
            .iter()
            .zip(&arm.links)
            .map(|(frame, link)| -link.mass * gravity.dot(&(frame * Point3::from(link.com)).coords))
            .sum()
    }

    #[test]
    fn gravity_is_the_gradient_of_potential_energy() {
        // g(q) = ∂U/∂q (Siciliano et al. eq. 7.40), by central differences of U; truncation ~1e-12 N·m.
        let arm = puma();
        let mut rng = rng();
        let h = 1e-6;
        for _ in 0..20 {
            let q = random_q(&arm, &mut rng);
            let gradient = V6::from_fn(|i, _| {
                let step = V6::ith(i, h);
                (potential_energy(&arm, &(q + step)) - potential_energy(&arm, &(q - step)))
                    / (2.0 * h)
            });
            assert_relative_eq!(arm.gravity(&q), gradient, epsilon = 1e-7);
        }
    }

    #[test]
    fn coriolis_satisfies_the_energy_balance() {
        // Ḃ − 2C is skew-symmetric, so q̇ᵀ·Ḃ(q)·q̇ = 2·q̇ᵀ·C(q, q̇) (Siciliano et al. eq. 7.49). Ḃ along q̇ by
        // central differences of the CRBA; C from Newton–Euler.
        let mut rng = rng();
        let h = 1e-6;
        for arm in arms() {
            for _ in 0..20 {
                let q = random_q(&arm, &mut rng);
                let qd = random_vector(2.0, &mut rng);
                let b_dot = (arm.crba(&(q + h * qd)) - arm.crba(&(q - h * qd))) / (2.0 * h);
                let lhs = qd.dot(&(b_dot * qd));
                let rhs = 2.0 * qd.dot(&arm.coriolis(&q, &qd));
                assert_relative_eq!(lhs, rhs, epsilon = 1e-6, max_relative = 1e-7);
            }
        }
    }

    #[test]
    fn free_motion_conserves_energy() {
        // With τ = 0 the arm swings under gravity alone: ½·q̇ᵀB(q)q̇ + U(q), with U from the frames, must
        // stay constant along forward dynamics integrated by RK4 (h = 1 ms, error O(h⁴) per unit time).
        let arm = puma();
        let mut rng = rng();
        let (mut q, mut qd) = (random_q(&arm, &mut rng), random_vector(1.0, &mut rng));
        let energy =
            |q: &V6, qd: &V6| 0.5 * qd.dot(&(arm.crba(q) * qd)) + potential_energy(&arm, q);
        let accel = |q: &V6, qd: &V6| arm.forward_dynamics(q, qd, &V6::zeros()).unwrap();
        let e0 = energy(&q, &qd);
        let h = 1e-3;
        for _ in 0..500 {
            let (k1q, k1v) = (qd, accel(&q, &qd));
            let (k2q, k2v) = (
                qd + 0.5 * h * k1v,
                accel(&(q + 0.5 * h * k1q), &(qd + 0.5 * h * k1v)),
            );
            let (k3q, k3v) = (
                qd + 0.5 * h * k2v,
                accel(&(q + 0.5 * h * k2q), &(qd + 0.5 * h * k2v)),
            );
            let (k4q, k4v) = (qd + h * k3v, accel(&(q + h * k3q), &(qd + h * k3v)));
            q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
            qd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        let kinetic = 0.5 * qd.dot(&(arm.crba(&q) * qd));
        assert!(
            kinetic > 0.1,
            "the arm should be moving, kinetic energy {kinetic}"
        );
        assert_relative_eq!(energy(&q, &qd), e0, epsilon = 1e-9);
    }

    #[test]
    fn coriolis_is_quadratic_in_the_joint_rates() {
        let arm = puma();
        let mut rng = rng();
        let q = random_q(&arm, &mut rng);
        let qd = random_vector(2.0, &mut rng);
        assert_relative_eq!(
            arm.coriolis(&q, &(3.0 * qd)),
            9.0 * arm.coriolis(&q, &qd),
            epsilon = 1e-12
        );
        assert_eq!(arm.coriolis(&q, &V6::zeros()), V6::zeros());
    }

    #[test]
    fn a_single_link_pendulum_matches_its_closed_form() {
        // Gravity along −y of the base, so joint 1 (about z₀) swings the link in the vertical x–y plane; the
        // centre of mass is l = a − 0.2 from the axis: U = m·g·l·sin q, so g(q) = m·g·l·cos q,
        // B = I_zz + m·l² + G²·Jm, C = 0.
        let text = r#"
            name = "pendulum"
            description = "one link"
            gravity = [0.0, -9.81, 0.0]
            armature = true
            [[links]]
            a = 0.5
            d = 0.1
            alpha = 0.0
            offset = 0.0
            mass = 2.0
            com = [-0.2, 0.0, 0.0]
            inertia = [0.001, 0.03, 0.04, 0.0, 0.0, 0.0]
            motor_inertia = 1e-4
            gear_ratio = 10.0
            q_limits = [-3.0, 3.0]
            qd_max = 1.0
            tau_max = 1.0
        "#;
        let arm = SerialArm::<1>::new(&crate::robot::Robot::from_toml_str(text).unwrap()).unwrap();
        let (m, l, izz, armature) = (2.0, 0.3, 0.04, 100.0 * 1e-4);
        for q in [-1.0, 0.0, 0.4, 2.0_f64] {
            let q = SVector::<f64, 1>::new(q);
            assert_relative_eq!(
                arm.gravity(&q)[0],
                m * 9.81 * l * q[0].cos(),
                epsilon = 1e-13
            );
            assert_relative_eq!(
                arm.crba(&q)[(0, 0)],
                izz + m * l * l + armature,
                epsilon = 1e-15
            );
            assert_relative_eq!(
                arm.coriolis(&q, &SVector::<f64, 1>::new(1.7))[0],
                0.0,
                epsilon = 1e-15
            );
            let end = arm.end_effector(&q).translation.vector;
            assert_relative_eq!(
                end,
                Vector3::new(0.5 * q[0].cos(), 0.5 * q[0].sin(), 0.1),
                epsilon = 1e-15
            );
        }
    }
}
