//! One typed wrapper per CasADi C function, with the signature and the output type of the generated Rust
//! function of the same name (`surfnav_generated::puma560_*`, `ur3_*`, `ur5_*`, `ur10_*`), so that a benchmark or a test calls
//! both the same way. Every robot has the same sixteen functions: [`robot_wrappers!`] declares them from the
//! robot's names, once for every robot.

use crate::ffi::{self, CasadiError, CasadiFunction, Port};
use surfnav_generated::{
    self as generated, PUMA560_NP, PUMA560_NQ, UR3_NP, UR3_NQ, UR5_NP, UR5_NQ, UR10_NP, UR10_NQ,
};

/// Defines the wrapper `$wrapper` of the C function `$name`, whose inputs and outputs are dense matrices of
/// the given `[rows, cols]`: a single output is returned as an array, several as the generated struct
/// `$output_type` with one field per output.
macro_rules! wrapper {
    // The common part: the struct, its ports and its constructor.
    (@common $(#[$doc:meta])* $wrapper:ident = $name:ident
        ($($input:ident: [$ir:expr, $ic:expr]),*) -> ($($output:ident: [$or:expr, $oc:expr]),*)
    ) => {
        $(#[$doc])*
        #[doc = concat!(
            "\n\nCasADi's C code of [`generated::", stringify!($name), "`], compiled with `-O3`; [`",
            stringify!($wrapper), "::call`] has that function's signature and output type."
        )]
        #[derive(Debug)]
        pub struct $wrapper {
            function: CasadiFunction,
        }

        impl $wrapper {
            /// The C function's name, that of the generated Rust function it is the peer of.
            pub const NAME: &'static str = stringify!($name);

            /// Its inputs, as this wrapper checks them against the C code.
            pub const INPUTS: &'static [Port] =
                &[$(Port { name: stringify!($input), rows: $ir, cols: $ic }),*];

            /// Its outputs, as this wrapper checks them against the C code.
            pub const OUTPUTS: &'static [Port] =
                &[$(Port { name: stringify!($output), rows: $or, cols: $oc }),*];

            /// Checks that the C function has exactly [`Self::INPUTS`] and [`Self::OUTPUTS`] (count, names,
            /// dense shapes) and sizes its work arrays, once.
            pub fn new() -> Result<Self, CasadiError> {
                CasadiFunction::new(&ffi::$name::SYMBOLS, Self::INPUTS, Self::OUTPUTS)
                    .map(|function| $wrapper { function })
            }

            /// The C function behind its generic interface.
            pub fn function(&mut self) -> &mut CasadiFunction {
                &mut self.function
            }
        }
    };

    ($(#[$doc:meta])* $wrapper:ident = $name:ident ($($input:ident: [$ir:expr, $ic:expr]),* $(,)?)
        -> $output:ident: [$or:expr, $oc:expr]
    ) => {
        wrapper!(@common $(#[$doc])* $wrapper = $name
            ($($input: [$ir, $ic]),*) -> ($output: [$or, $oc]));

        impl $wrapper {
            #[doc = concat!(
                "Evaluates the C code: the same inputs and output as [`generated::", stringify!($name),
                "`]. Allocates nothing; an error only if the C evaluation fails."
            )]
            pub fn call(
                &mut self,
                $($input: &[f64; $ir * $ic]),*
            ) -> Result<[f64; $or * $oc], CasadiError> {
                let mut $output = [0.0; $or * $oc];
                self.function.eval(&[$(&$input[..]),*], &mut [&mut $output[..]])?;
                Ok($output)
            }
        }
    };

    ($(#[$doc:meta])* $wrapper:ident = $name:ident ($($input:ident: [$ir:expr, $ic:expr]),* $(,)?)
        -> $output_type:ident { $($output:ident: [$or:expr, $oc:expr]),* $(,)? }
    ) => {
        wrapper!(@common $(#[$doc])* $wrapper = $name
            ($($input: [$ir, $ic]),*) -> ($($output: [$or, $oc]),*));

        impl $wrapper {
            #[doc = concat!(
                "Evaluates the C code: the same inputs and outputs as [`generated::", stringify!($name),
                "`]. Allocates nothing; an error only if the C evaluation fails."
            )]
            // The generated function's arguments one for one, plus `self` (the tracking field has seven).
            #[allow(clippy::too_many_arguments)]
            pub fn call(
                &mut self,
                $($input: &[f64; $ir * $ic]),*
            ) -> Result<generated::$output_type, CasadiError> {
                let mut out = generated::$output_type { $($output: [0.0; $or * $oc]),* };
                self.function.eval(&[$(&$input[..]),*], &mut [$(&mut out.$output[..]),*])?;
                Ok(out)
            }
        }
    };
}

/// The sixteen wrappers of one robot's functions ([`wrapper!`]), from the robot's name (for the docs), its
/// joint count and parameter-vector length, and the names of each wrapper, C function and output struct.
macro_rules! robot_wrappers {
    ($robot:literal, nq = $nq:expr, np = $np:expr, {
        $belt:ident = $belt_fn:ident -> $belt_out:ident,
        $coriolis:ident = $coriolis_fn:ident,
        $dynamics:ident = $dynamics_fn:ident -> $dynamics_out:ident,
        $fk:ident = $fk_fn:ident,
        $frames:ident = $frames_fn:ident -> $frames_out:ident,
        $gravity:ident = $gravity_fn:ident,
        $inertia:ident = $inertia_fn:ident,
        $inverse:ident = $inverse_fn:ident,
        $jacobian:ident = $jacobian_fn:ident,
        $approach:ident = $approach_fn:ident -> $approach_out:ident,
        $approach_hessian:ident = $approach_hessian_fn:ident,
        $factors:ident = $factors_fn:ident -> $factors_out:ident,
        $surface:ident = $surface_fn:ident -> $surface_out:ident,
        $surface_hessian:ident = $surface_hessian_fn:ident,
        $tracking:ident = $tracking_fn:ident -> $tracking_out:ident,
        $tracking_hessian:ident = $tracking_hessian_fn:ident $(,)?
    }) => {
        wrapper!(
            #[doc = concat!("The ", $robot, "'s belt distance h of §IV-B at the end effector (0 on β, δ on g′, 2δ on γ) and its position.")]
            $belt = $belt_fn(q: [$nq, 1], params: [$np, 1]) -> $belt_out { h: [1, 1], p: [3, 1] }
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s Coriolis and centrifugal torques C(q, q̇)q̇ of eq. (1).")]
            $coriolis = $coriolis_fn(q: [$nq, 1], qd: [$nq, 1]) -> c: [$nq, 1]
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s B(q), C(q, q̇)q̇, g(q) of eq. (1), end-effector pose and Jacobian: one control step's dynamics.")]
            $dynamics = $dynamics_fn(q: [$nq, 1], qd: [$nq, 1])
                -> $dynamics_out { b: [$nq, $nq], c: [$nq, 1], g: [$nq, 1], t_ee: [4, 4], j: [6, $nq] }
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s forward kinematics: the end effector's pose in the base frame.")]
            $fk = $fk_fn(q: [$nq, 1]) -> t_ee: [4, 4]
        );
        wrapper!(
            #[doc = concat!("The pose of every ", $robot, " joint frame and of the end effector in the base frame.")]
            $frames = $frames_fn(q: [$nq, 1]) -> $frames_out {
                t1: [4, 4], t2: [4, 4], t3: [4, 4], t4: [4, 4], t5: [4, 4], t6: [4, 4], t_ee: [4, 4],
            }
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s gravity torques g(q) of eq. (1).")]
            $gravity = $gravity_fn(q: [$nq, 1]) -> g: [$nq, 1]
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s inertia matrix B(q) of eq. (1).")]
            $inertia = $inertia_fn(q: [$nq, 1]) -> b: [$nq, $nq]
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s inverse dynamics τ(q, q̇, q̈) of eq. (1).")]
            $inverse = $inverse_fn(q: [$nq, 1], qd: [$nq, 1], qdd: [$nq, 1]) -> tau: [$nq, 1]
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s geometric Jacobian of the end effector (base frame, rows [v; ω]).")]
            $jacobian = $jacobian_fn(q: [$nq, 1]) -> j: [6, $nq]
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s mode Φ: φ_Φ of eq. (4), its gradient, the field f_Φ of eq. (6) and (∂f_Φ/∂q)q̇ of law (8).")]
            $approach = $approach_fn(q: [$nq, 1], qd: [$nq, 1], f_t: [$nq, 1], params: [$np, 1])
                -> $approach_out { phi: [1, 1], grad: [$nq, 1], f: [$nq, 1], df_dq_qd: [$nq, 1], h: [1, 1] }
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s Hessian ∇²φ_Φ (eq. 4), for the saddle-point set P₁ of §V-B.")]
            $approach_hessian = $approach_hessian_fn(q: [$nq, 1], params: [$np, 1]) -> hess: [$nq, $nq]
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s product of β factors per family, β₀, β⊥ and h at q.")]
            $factors = $factors_fn(q: [$nq, 1], params: [$np, 1]) -> $factors_out {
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
            #[doc = concat!("The ", $robot, "'s mode B: φ_B of eq. (4) with eq. (5), its gradient, the field f_B of eq. (6) and (∂f_B/∂q)q̇ of law (8).")]
            $surface = $surface_fn(q: [$nq, 1], qd: [$nq, 1], f_t: [$nq, 1], params: [$np, 1])
                -> $surface_out { phi: [1, 1], grad: [$nq, 1], f: [$nq, 1], df_dq_qd: [$nq, 1], h: [1, 1] }
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s Hessian ∇²φ_B (eq. 4 with eq. 5), for the saddle-point set P₁ of §V-B.")]
            $surface_hessian = $surface_hessian_fn(q: [$nq, 1], params: [$np, 1]) -> hess: [$nq, $nq]
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s tracking: φ_tr of eq. (9), its gradient, φ_t, the field f_tr, (∂f_tr/∂q)q̇ and ∂f_tr/∂t of law (10).")]
            $tracking = $tracking_fn(
                q: [$nq, 1],
                qd: [$nq, 1],
                f_t: [$nq, 1],
                params: [$np, 1],
                p_d: [3, 1],
                v_d: [3, 1],
                a_d: [3, 1],
            ) -> $tracking_out {
                phi: [1, 1],
                grad: [$nq, 1],
                phi_t: [1, 1],
                f: [$nq, 1],
                df_dq_qd: [$nq, 1],
                df_dt: [$nq, 1],
                h: [1, 1],
            }
        );
        wrapper!(
            #[doc = concat!("The ", $robot, "'s Hessian ∇²φ_tr (eq. 9) at the reference p_d, for the saddle-point set P₁ of §V-B.")]
            $tracking_hessian = $tracking_hessian_fn(q: [$nq, 1], params: [$np, 1], p_d: [3, 1])
                -> hess: [$nq, $nq]
        );
    };
}

robot_wrappers!("PUMA-560", nq = PUMA560_NQ, np = PUMA560_NP, {
    Puma560BeltDistance = puma560_belt_distance -> Puma560BeltDistanceOutput,
    Puma560Coriolis = puma560_coriolis,
    Puma560DynamicsSet = puma560_dynamics_set -> Puma560DynamicsSetOutput,
    Puma560Fk = puma560_fk,
    Puma560Frames = puma560_frames -> Puma560FramesOutput,
    Puma560Gravity = puma560_gravity,
    Puma560Inertia = puma560_inertia,
    Puma560InverseDynamics = puma560_inverse_dynamics,
    Puma560Jacobian = puma560_jacobian,
    Puma560NavApproach = puma560_nav_approach -> Puma560NavApproachOutput,
    Puma560NavApproachHessian = puma560_nav_approach_hessian,
    Puma560NavFactors = puma560_nav_factors -> Puma560NavFactorsOutput,
    Puma560NavSurface = puma560_nav_surface -> Puma560NavSurfaceOutput,
    Puma560NavSurfaceHessian = puma560_nav_surface_hessian,
    Puma560NavTracking = puma560_nav_tracking -> Puma560NavTrackingOutput,
    Puma560NavTrackingHessian = puma560_nav_tracking_hessian,
});

// The UR5 (codegen/robots/ur5.toml, imported from its URDF).
robot_wrappers!("UR5", nq = UR5_NQ, np = UR5_NP, {
    Ur5BeltDistance = ur5_belt_distance -> Ur5BeltDistanceOutput,
    Ur5Coriolis = ur5_coriolis,
    Ur5DynamicsSet = ur5_dynamics_set -> Ur5DynamicsSetOutput,
    Ur5Fk = ur5_fk,
    Ur5Frames = ur5_frames -> Ur5FramesOutput,
    Ur5Gravity = ur5_gravity,
    Ur5Inertia = ur5_inertia,
    Ur5InverseDynamics = ur5_inverse_dynamics,
    Ur5Jacobian = ur5_jacobian,
    Ur5NavApproach = ur5_nav_approach -> Ur5NavApproachOutput,
    Ur5NavApproachHessian = ur5_nav_approach_hessian,
    Ur5NavFactors = ur5_nav_factors -> Ur5NavFactorsOutput,
    Ur5NavSurface = ur5_nav_surface -> Ur5NavSurfaceOutput,
    Ur5NavSurfaceHessian = ur5_nav_surface_hessian,
    Ur5NavTracking = ur5_nav_tracking -> Ur5NavTrackingOutput,
    Ur5NavTrackingHessian = ur5_nav_tracking_hessian,
});

// The UR10 (codegen/robots/ur10.toml, imported from its URDF).
robot_wrappers!("UR10", nq = UR10_NQ, np = UR10_NP, {
    Ur10BeltDistance = ur10_belt_distance -> Ur10BeltDistanceOutput,
    Ur10Coriolis = ur10_coriolis,
    Ur10DynamicsSet = ur10_dynamics_set -> Ur10DynamicsSetOutput,
    Ur10Fk = ur10_fk,
    Ur10Frames = ur10_frames -> Ur10FramesOutput,
    Ur10Gravity = ur10_gravity,
    Ur10Inertia = ur10_inertia,
    Ur10InverseDynamics = ur10_inverse_dynamics,
    Ur10Jacobian = ur10_jacobian,
    Ur10NavApproach = ur10_nav_approach -> Ur10NavApproachOutput,
    Ur10NavApproachHessian = ur10_nav_approach_hessian,
    Ur10NavFactors = ur10_nav_factors -> Ur10NavFactorsOutput,
    Ur10NavSurface = ur10_nav_surface -> Ur10NavSurfaceOutput,
    Ur10NavSurfaceHessian = ur10_nav_surface_hessian,
    Ur10NavTracking = ur10_nav_tracking -> Ur10NavTrackingOutput,
    Ur10NavTrackingHessian = ur10_nav_tracking_hessian,
});

// The UR3 (codegen/robots/ur3.toml, imported from its URDF).
robot_wrappers!("UR3", nq = UR3_NQ, np = UR3_NP, {
    Ur3BeltDistance = ur3_belt_distance -> Ur3BeltDistanceOutput,
    Ur3Coriolis = ur3_coriolis,
    Ur3DynamicsSet = ur3_dynamics_set -> Ur3DynamicsSetOutput,
    Ur3Fk = ur3_fk,
    Ur3Frames = ur3_frames -> Ur3FramesOutput,
    Ur3Gravity = ur3_gravity,
    Ur3Inertia = ur3_inertia,
    Ur3InverseDynamics = ur3_inverse_dynamics,
    Ur3Jacobian = ur3_jacobian,
    Ur3NavApproach = ur3_nav_approach -> Ur3NavApproachOutput,
    Ur3NavApproachHessian = ur3_nav_approach_hessian,
    Ur3NavFactors = ur3_nav_factors -> Ur3NavFactorsOutput,
    Ur3NavSurface = ur3_nav_surface -> Ur3NavSurfaceOutput,
    Ur3NavSurfaceHessian = ur3_nav_surface_hessian,
    Ur3NavTracking = ur3_nav_tracking -> Ur3NavTrackingOutput,
    Ur3NavTrackingHessian = ur3_nav_tracking_hessian,
});
