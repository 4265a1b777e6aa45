//! The UR5's wrappers (codegen/robots/ur5.toml, imported from its URDF): kinematics, dynamics and the
//! navigation functions, as the PUMA-560's in the parent module.

use crate::ffi::{self, CasadiError, CasadiFunction, Port};
use surfnav_generated as generated;

/// Joints of the UR5 (codegen/robots/ur5.toml, imported from its URDF).
const UR5_NQ: usize = surfnav_generated::UR5_NQ;

/// Length of the UR5's parameter vector.
const UR5_NP: usize = surfnav_generated::UR5_NP;

wrapper!(
    /// The UR5's belt distance h of §IV-B at the end effector and its position.
    Ur5BeltDistance = ur5_belt_distance(q: [UR5_NQ, 1], params: [UR5_NP, 1])
        -> Ur5BeltDistanceOutput { h: [1, 1], p: [3, 1] }
);

wrapper!(
    /// The UR5's Coriolis and centrifugal torques C(q, q̇)q̇.
    Ur5Coriolis = ur5_coriolis(q: [UR5_NQ, 1], qd: [UR5_NQ, 1]) -> c: [UR5_NQ, 1]
);

wrapper!(
    /// The UR5's B(q), C(q, q̇)q̇, g(q), end-effector pose and Jacobian.
    Ur5DynamicsSet = ur5_dynamics_set(q: [UR5_NQ, 1], qd: [UR5_NQ, 1])
        -> Ur5DynamicsSetOutput {
            b: [UR5_NQ, UR5_NQ],
            c: [UR5_NQ, 1],
            g: [UR5_NQ, 1],
            t_ee: [4, 4],
            j: [6, UR5_NQ],
        }
);

wrapper!(
    /// The UR5's forward kinematics.
    Ur5Fk = ur5_fk(q: [UR5_NQ, 1]) -> t_ee: [4, 4]
);

wrapper!(
    /// The pose of every UR5 joint frame and of the end effector.
    Ur5Frames = ur5_frames(q: [UR5_NQ, 1])
        -> Ur5FramesOutput {
            t1: [4, 4],
            t2: [4, 4],
            t3: [4, 4],
            t4: [4, 4],
            t5: [4, 4],
            t6: [4, 4],
            t_ee: [4, 4],
        }
);

wrapper!(
    /// The UR5's gravity torques g(q).
    Ur5Gravity = ur5_gravity(q: [UR5_NQ, 1]) -> g: [UR5_NQ, 1]
);

wrapper!(
    /// The UR5's inertia matrix B(q).
    Ur5Inertia = ur5_inertia(q: [UR5_NQ, 1]) -> b: [UR5_NQ, UR5_NQ]
);

wrapper!(
    /// The UR5's inverse dynamics τ = B q̈ + C q̇ + g.
    Ur5InverseDynamics = ur5_inverse_dynamics(q: [UR5_NQ, 1], qd: [UR5_NQ, 1], qdd: [UR5_NQ, 1])
        -> tau: [UR5_NQ, 1]
);

wrapper!(
    /// The UR5's geometric Jacobian.
    Ur5Jacobian = ur5_jacobian(q: [UR5_NQ, 1]) -> j: [6, UR5_NQ]
);

wrapper!(
    /// The UR5's mode Φ: φ_Φ of eq. (4), its gradient, the field f_Φ and (∂f_Φ/∂q)q̇ of law (8).
    Ur5NavApproach = ur5_nav_approach(
        q: [UR5_NQ, 1],
        qd: [UR5_NQ, 1],
        f_t: [UR5_NQ, 1],
        params: [UR5_NP, 1],
    ) -> Ur5NavApproachOutput {
        phi: [1, 1],
        grad: [UR5_NQ, 1],
        f: [UR5_NQ, 1],
        df_dq_qd: [UR5_NQ, 1],
        h: [1, 1],
    }
);

wrapper!(
    /// The UR5's Hessian ∇²φ_Φ, for the saddle-point set P₁ of §V-B.
    Ur5NavApproachHessian = ur5_nav_approach_hessian(q: [UR5_NQ, 1], params: [UR5_NP, 1])
        -> hess: [UR5_NQ, UR5_NQ]
);

wrapper!(
    /// The UR5's β factor families, β₀, β⊥ and h at q.
    Ur5NavFactors = ur5_nav_factors(q: [UR5_NQ, 1], params: [UR5_NP, 1])
        -> Ur5NavFactorsOutput {
            beta_obstacles: [1, 1],
            beta_surface: [1, 1],
            beta_bad_regions: [1, 1],
            beta_singular: [1, 1],
            beta_joint_limits: [1, 1],
            beta_0: [1, 1],
            beta_perp: [1, 1],
            h: [1, 1],
        }
);

wrapper!(
    /// The UR5's mode B: φ_B of eq. (4) with eq. (5), its gradient, f_B and (∂f_B/∂q)q̇ of law (8).
    Ur5NavSurface = ur5_nav_surface(
        q: [UR5_NQ, 1],
        qd: [UR5_NQ, 1],
        f_t: [UR5_NQ, 1],
        params: [UR5_NP, 1],
    ) -> Ur5NavSurfaceOutput {
        phi: [1, 1],
        grad: [UR5_NQ, 1],
        f: [UR5_NQ, 1],
        df_dq_qd: [UR5_NQ, 1],
        h: [1, 1],
    }
);

wrapper!(
    /// The UR5's Hessian ∇²φ_B, for the saddle-point set P₁ of §V-B.
    Ur5NavSurfaceHessian = ur5_nav_surface_hessian(q: [UR5_NQ, 1], params: [UR5_NP, 1])
        -> hess: [UR5_NQ, UR5_NQ]
);

wrapper!(
    /// The UR5's tracking: φ_tr of eq. (9), its gradient, φ_t, f_tr, (∂f_tr/∂q)q̇ and ∂f_tr/∂t of law (10).
    Ur5NavTracking = ur5_nav_tracking(
        q: [UR5_NQ, 1],
        qd: [UR5_NQ, 1],
        f_t: [UR5_NQ, 1],
        params: [UR5_NP, 1],
        p_d: [3, 1],
        v_d: [3, 1],
        a_d: [3, 1],
    ) -> Ur5NavTrackingOutput {
        phi: [1, 1],
        grad: [UR5_NQ, 1],
        phi_t: [1, 1],
        f: [UR5_NQ, 1],
        df_dq_qd: [UR5_NQ, 1],
        df_dt: [UR5_NQ, 1],
        h: [1, 1],
    }
);

wrapper!(
    /// The UR5's Hessian ∇²φ_tr at the reference p_d, for the saddle-point set P₁ of §V-B.
    Ur5NavTrackingHessian = ur5_nav_tracking_hessian(
        q: [UR5_NQ, 1],
        params: [UR5_NP, 1],
        p_d: [3, 1],
    ) -> hess: [UR5_NQ, UR5_NQ]
);
