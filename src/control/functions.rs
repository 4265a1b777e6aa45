//! The functions one control period evaluates, behind one trait, so that the same switched controller runs
//! on the generated code ([`Generated`], what a user links), on the hand-written nalgebra version
//! (`HandWritten`, with `std`, the reference the generated code is checked and benchmarked against), and on CasADi's
//! own C code (the bench-only crate `surfnav-casadi-c`, feature `casadi-c`).
//!
//! The inputs and outputs are the generated functions' own: flat arrays and the `#[repr(C)]` output
//! structs of `surfnav-generated`, column-major. The methods take `&mut self` because an implementation
//! may own work arrays (CasADi's C) or per-call state (ε⊥ of the hand-written navigator); none allocates.

use surfnav_generated as generated;

use super::{NP, NQ};

/// B(q), C(q, q̇)q̇, g(q), the end-effector pose and J(q) (the generated `puma560_dynamics_set`).
pub type DynamicsSet = generated::Puma560DynamicsSetOutput;
/// h and p (the generated `puma560_belt_distance`).
pub type BeltDistance = generated::Puma560BeltDistanceOutput;
/// φ, ∇φ, f, (∂f/∂q)q̇ and h of mode Φ or B (the generated `puma560_nav_approach`; `nav_surface`'s output
/// has the same fields).
pub type NavField = generated::Puma560NavApproachOutput;
/// φ_tr, ∇φ_tr, φ_t, f_tr, (∂f_tr/∂q)q̇, ∂f_tr/∂t and h (the generated `puma560_nav_tracking`).
pub type TrackingField = generated::Puma560NavTrackingOutput;

/// `nav_surface`'s output as a [`NavField`]: the same fields as `nav_approach`'s.
pub(super) fn surface_field(o: generated::Puma560NavSurfaceOutput) -> NavField {
    NavField {
        phi: o.phi,
        grad: o.grad,
        f: o.f,
        df_dq_qd: o.df_dq_qd,
        h: o.h,
    }
}

/// What the switched controller evaluates in one period (src/control/controller.rs, steps 1–5). `params` is the
/// navigation functions' parameter vector (layout `surfnav_generated::puma560_params`); `f_t` the
/// dissipative input of the fields (F_T/K, see the controller's "Dissipation").
pub trait ControlFunctions {
    /// B(q), C(q, q̇)q̇, g(q) of eq. (1), the end-effector pose and J(q).
    fn dynamics_set(&mut self, q: &[f64; NQ], qd: &[f64; NQ]) -> DynamicsSet;
    /// The belt distance h (§IV-B) and the end effector's position.
    fn belt_distance(&mut self, q: &[f64; NQ], params: &[f64; NP]) -> BeltDistance;
    /// Mode Φ: φ_Φ of eq. (4), its gradient, f_Φ of eq. (6) and (∂f_Φ/∂q)q̇ of law (8).
    fn nav_approach(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
    ) -> NavField;
    /// Mode B: φ_B of eqs. (4)–(5), its gradient, f_B of eq. (6) and (∂f_B/∂q)q̇ of law (8).
    fn nav_surface(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
    ) -> NavField;
    /// Tracking: φ_tr of eq. (9), f_tr of §V-B and the derivatives of law (10), at the reference
    /// (`p_d`, `v_d`, `a_d`).
    #[allow(clippy::too_many_arguments)]
    fn nav_tracking(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
        p_d: &[f64; 3],
        v_d: &[f64; 3],
        a_d: &[f64; 3],
    ) -> TrackingField;
    /// ∇²φ_tr at the reference `p_d`, column-major: the saddle test P₁ of §V-B.
    fn nav_tracking_hessian(
        &mut self,
        q: &[f64; NQ],
        params: &[f64; NP],
        p_d: &[f64; 3],
    ) -> [f64; NQ * NQ];
}

/// The generated functions of `surfnav-generated`: what the controller runs on by default.
#[derive(Debug, Clone, Copy, Default)]
pub struct Generated;

impl ControlFunctions for Generated {
    #[inline]
    fn dynamics_set(&mut self, q: &[f64; NQ], qd: &[f64; NQ]) -> DynamicsSet {
        generated::puma560_dynamics_set(q, qd)
    }

    #[inline]
    fn belt_distance(&mut self, q: &[f64; NQ], params: &[f64; NP]) -> BeltDistance {
        generated::puma560_belt_distance(q, params)
    }

    #[inline]
    fn nav_approach(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
    ) -> NavField {
        generated::puma560_nav_approach(q, qd, f_t, params)
    }

    #[inline]
    fn nav_surface(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
    ) -> NavField {
        surface_field(generated::puma560_nav_surface(q, qd, f_t, params))
    }

    #[inline]
    fn nav_tracking(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
        p_d: &[f64; 3],
        v_d: &[f64; 3],
        a_d: &[f64; 3],
    ) -> TrackingField {
        generated::puma560_nav_tracking(q, qd, f_t, params, p_d, v_d, a_d)
    }

    #[inline]
    fn nav_tracking_hessian(
        &mut self,
        q: &[f64; NQ],
        params: &[f64; NP],
        p_d: &[f64; 3],
    ) -> [f64; NQ * NQ] {
        generated::puma560_nav_tracking_hessian(q, params, p_d)
    }
}
