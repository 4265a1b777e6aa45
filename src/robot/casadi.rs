//! [`ControlFunctions`] on CasADi's own C code of the same functions (`codegen/casadi_c`, compiled with
//! `-O3` by the bench-only crate `surfnav-casadi-c`; feature `casadi-c`): the peer the generated Rust is
//! benchmarked against, in the same switched controller.
//!
//! Each wrapper owns its C work arrays and memory handle, sized once when [`CasadiC::new`] checks the C
//! code's signatures, so a control step allocates nothing here either. CasADi's C returns nonzero only
//! when an evaluation fails, which code generated from an `SX` function does not do; should it, the
//! outputs are NaN, and the controller treats a non-finite navigation function as a fault and applies its
//! safe torque (the controller's "Faults").

use surfnav_casadi_c as casadi;

use surfnav_generated::Puma560DynamicsSetOutput;
use surfnav_generated::traits::{BeltDistance, ControlFunctions, NavField, TrackingField, columns};

use super::{Generated, NP, NQ};

/// The functions of one control period in CasADi's C: one checked wrapper each.
///
/// Not `Clone`: a copy needs work arrays and a memory handle of its own, so make another with
/// [`CasadiC::new`]. Not `Send` either, as the wrappers hold the raw pointer arrays C reads from.
#[derive(Debug)]
pub struct CasadiC {
    dynamics_set: casadi::Puma560DynamicsSet,
    belt_distance: casadi::Puma560BeltDistance,
    nav_approach: casadi::Puma560NavApproach,
    nav_surface: casadi::Puma560NavSurface,
    nav_tracking: casadi::Puma560NavTracking,
    nav_tracking_hessian: casadi::Puma560NavTrackingHessian,
}

impl CasadiC {
    /// The C functions, each checked against the generated function's signature (an error names the
    /// function and what differs: the C code is of another `make codegen`).
    pub fn new() -> Result<Self, casadi::CasadiError> {
        Ok(CasadiC {
            dynamics_set: casadi::Puma560DynamicsSet::new()?,
            belt_distance: casadi::Puma560BeltDistance::new()?,
            nav_approach: casadi::Puma560NavApproach::new()?,
            nav_surface: casadi::Puma560NavSurface::new()?,
            nav_tracking: casadi::Puma560NavTracking::new()?,
            nav_tracking_hessian: casadi::Puma560NavTrackingHessian::new()?,
        })
    }
}

const NAN: f64 = f64::NAN;

/// The outputs of a failed mode Φ or B evaluation (module documentation).
const NAV_FAILED: NavField<NQ> = NavField {
    phi: NAN,
    grad: [NAN; NQ],
    f: [NAN; NQ],
    df_dq_qd: [NAN; NQ],
    h: NAN,
};

/// A field of mode Φ or B from the C outputs' fields (`nav_approach`'s and `nav_surface`'s are alike).
macro_rules! nav_field {
    ($o:expr) => {{
        let o = $o;
        NavField {
            phi: o.phi[0],
            grad: o.grad,
            f: o.f,
            df_dq_qd: o.df_dq_qd,
            h: o.h[0],
        }
    }};
}

impl ControlFunctions<NQ, NP> for CasadiC {
    type Robot = Generated;
    type Dynamics = Puma560DynamicsSetOutput;

    #[inline]
    fn dynamics_set(&mut self, q: &[f64; NQ], qd: &[f64; NQ]) -> Puma560DynamicsSetOutput {
        self.dynamics_set
            .call(q, qd)
            .unwrap_or(Puma560DynamicsSetOutput {
                b: [NAN; NQ * NQ],
                c: [NAN; NQ],
                g: [NAN; NQ],
                t_ee: [NAN; 16],
                j: [NAN; 6 * NQ],
            })
    }

    #[inline]
    fn belt_distance(&mut self, q: &[f64; NQ], params: &[f64; NP]) -> BeltDistance {
        self.belt_distance.call(q, params).map_or(
            BeltDistance {
                h: NAN,
                p: [NAN; 3],
            },
            |o| BeltDistance { h: o.h[0], p: o.p },
        )
    }

    #[inline]
    fn nav_approach(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
    ) -> NavField<NQ> {
        self.nav_approach
            .call(q, qd, f_t, params)
            .map_or(NAV_FAILED, |o| nav_field!(o))
    }

    #[inline]
    fn nav_surface(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
    ) -> NavField<NQ> {
        self.nav_surface
            .call(q, qd, f_t, params)
            .map_or(NAV_FAILED, |o| nav_field!(o))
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
    ) -> TrackingField<NQ> {
        self.nav_tracking
            .call(q, qd, f_t, params, p_d, v_d, a_d)
            .map_or(
                TrackingField {
                    phi: NAN,
                    grad: [NAN; NQ],
                    phi_t: NAN,
                    f: [NAN; NQ],
                    df_dq_qd: [NAN; NQ],
                    df_dt: [NAN; NQ],
                    h: NAN,
                },
                |o| TrackingField {
                    phi: o.phi[0],
                    grad: o.grad,
                    phi_t: o.phi_t[0],
                    f: o.f,
                    df_dq_qd: o.df_dq_qd,
                    df_dt: o.df_dt,
                    h: o.h[0],
                },
            )
    }

    #[inline]
    fn nav_tracking_hessian(
        &mut self,
        q: &[f64; NQ],
        params: &[f64; NP],
        p_d: &[f64; 3],
    ) -> [[f64; NQ]; NQ] {
        self.nav_tracking_hessian
            .call(q, params, p_d)
            .map_or([[NAN; NQ]; NQ], columns)
    }
}
