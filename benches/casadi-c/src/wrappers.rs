//! One typed wrapper per CasADi C function, with the signature and the output type of the generated Rust
//! function of the same name (`surfnav_generated::puma560_*`), so that a benchmark or a test calls both the
//! same way.

use crate::ffi::{self, CasadiError, CasadiFunction, Port};
use surfnav_generated::{self as generated, PUMA560_NP, PUMA560_NQ};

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

const NQ: usize = PUMA560_NQ;
const NP: usize = PUMA560_NP;

wrapper!(
    /// The belt distance h of §IV-B at the end effector (0 on β, δ on g′, 2δ on γ) and its position.
    Puma560BeltDistance = puma560_belt_distance(q: [NQ, 1], params: [NP, 1])
        -> Puma560BeltDistanceOutput { h: [1, 1], p: [3, 1] }
);

wrapper!(
    /// The Coriolis and centrifugal torques C(q, q̇)q̇ of eq. (1).
    Puma560Coriolis = puma560_coriolis(q: [NQ, 1], qd: [NQ, 1]) -> c: [NQ, 1]
);

wrapper!(
    /// B(q), C(q, q̇)q̇, g(q) of eq. (1), the end-effector pose and its Jacobian: one control step's dynamics.
    Puma560DynamicsSet = puma560_dynamics_set(q: [NQ, 1], qd: [NQ, 1])
        -> Puma560DynamicsSetOutput {
            b: [NQ, NQ],
            c: [NQ, 1],
            g: [NQ, 1],
            t_ee: [4, 4],
            j: [6, NQ],
        }
);

wrapper!(
    /// Forward kinematics: the end effector's pose in the base frame.
    Puma560Fk = puma560_fk(q: [NQ, 1]) -> t_ee: [4, 4]
);

wrapper!(
    /// The pose of every DH frame and of the end effector in the base frame.
    Puma560Frames = puma560_frames(q: [NQ, 1])
        -> Puma560FramesOutput {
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
    /// The gravity torques g(q) of eq. (1).
    Puma560Gravity = puma560_gravity(q: [NQ, 1]) -> g: [NQ, 1]
);

wrapper!(
    /// The inertia matrix B(q) of eq. (1).
    Puma560Inertia = puma560_inertia(q: [NQ, 1]) -> b: [NQ, NQ]
);

wrapper!(
    /// The inverse dynamics τ(q, q̇, q̈) of eq. (1).
    Puma560InverseDynamics = puma560_inverse_dynamics(q: [NQ, 1], qd: [NQ, 1], qdd: [NQ, 1])
        -> tau: [NQ, 1]
);

wrapper!(
    /// The geometric Jacobian of the end effector (base frame, rows [v; ω]).
    Puma560Jacobian = puma560_jacobian(q: [NQ, 1]) -> j: [6, NQ]
);

wrapper!(
    /// Mode Φ: φ_Φ of eq. (4), its gradient, the field f_Φ of eq. (6) and (∂f_Φ/∂q)q̇ of law (8).
    Puma560NavApproach = puma560_nav_approach(
        q: [NQ, 1],
        qd: [NQ, 1],
        f_t: [NQ, 1],
        params: [NP, 1],
    ) -> Puma560NavApproachOutput {
        phi: [1, 1],
        grad: [NQ, 1],
        f: [NQ, 1],
        df_dq_qd: [NQ, 1],
        h: [1, 1],
    }
);

wrapper!(
    /// The Hessian ∇²φ_Φ (eq. 4), for the saddle-point set P₁ of §V-B.
    Puma560NavApproachHessian = puma560_nav_approach_hessian(q: [NQ, 1], params: [NP, 1])
        -> hess: [NQ, NQ]
);

wrapper!(
    /// Each family's product of β factors, β₀, β⊥ and h at q.
    Puma560NavFactors = puma560_nav_factors(q: [NQ, 1], params: [NP, 1])
        -> Puma560NavFactorsOutput {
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
    /// Mode B: φ_B of eq. (4) with eq. (5), its gradient, the field f_B of eq. (6) and (∂f_B/∂q)q̇ of law (8).
    Puma560NavSurface = puma560_nav_surface(
        q: [NQ, 1],
        qd: [NQ, 1],
        f_t: [NQ, 1],
        params: [NP, 1],
    ) -> Puma560NavSurfaceOutput {
        phi: [1, 1],
        grad: [NQ, 1],
        f: [NQ, 1],
        df_dq_qd: [NQ, 1],
        h: [1, 1],
    }
);

wrapper!(
    /// The Hessian ∇²φ_B (eq. 4 with eq. 5), for the saddle-point set P₁ of §V-B.
    Puma560NavSurfaceHessian = puma560_nav_surface_hessian(q: [NQ, 1], params: [NP, 1])
        -> hess: [NQ, NQ]
);

wrapper!(
    /// Tracking: φ_tr of eq. (9), its gradient, φ_t, the field f_tr, (∂f_tr/∂q)q̇ and ∂f_tr/∂t of law (10).
    Puma560NavTracking = puma560_nav_tracking(
        q: [NQ, 1],
        qd: [NQ, 1],
        f_t: [NQ, 1],
        params: [NP, 1],
        p_d: [3, 1],
        v_d: [3, 1],
        a_d: [3, 1],
    ) -> Puma560NavTrackingOutput {
        phi: [1, 1],
        grad: [NQ, 1],
        phi_t: [1, 1],
        f: [NQ, 1],
        df_dq_qd: [NQ, 1],
        df_dt: [NQ, 1],
        h: [1, 1],
    }
);

wrapper!(
    /// The Hessian ∇²φ_tr (eq. 9) at the reference p_d, for the saddle-point set P₁ of §V-B.
    Puma560NavTrackingHessian = puma560_nav_tracking_hessian(
        q: [NQ, 1],
        params: [NP, 1],
        p_d: [3, 1],
    ) -> hess: [NQ, NQ]
);

// The UR5's wrappers, after the macro they use.
mod ur5;
pub use ur5::*;
