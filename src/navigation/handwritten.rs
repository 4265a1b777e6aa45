//! The hand-written nalgebra functions behind the control core's [`ControlFunctions`]: the reference the
//! generated code is checked and benchmarked against, run by the same controller.

use nalgebra::{SVector, Vector3};

use crate::control::{
    BeltDistance, ControlFunctions, DynamicsSet, NavField, ParamLayout, TrackingField,
    matrix_columns,
};
use crate::navigation::{NavOutput, NavScene, NavigationError, Navigator};
use crate::robot::Robot;
use crate::robot::arm::SerialArm;
use crate::robot::generated::{Generated, NP, NQ};

/// The hand-written nalgebra version: [`SerialArm`]'s FK, Jacobian, CRBA and RNEA and the forward-mode
/// [`Navigator`], prepared once from the robot file and the scene.
///
/// Of `params` it reads only ε⊥ (the controller writes F^d/K_e there every period, so that g′ follows the
/// force profile); every other scene value is the one it was built with, which is the scenario's, the
/// same numbers the controller's parameter vector holds ([`crate::navigation::params::NavParams`]).
#[derive(Debug, Clone)]
pub struct HandWritten {
    arm: SerialArm<NQ>,
    navigator: Navigator,
}

impl HandWritten {
    /// The hand-written functions of `robot` in `scene`.
    pub fn new(robot: &Robot, scene: &NavScene) -> Result<Self, NavigationError> {
        Ok(HandWritten {
            arm: SerialArm::new(robot)?,
            navigator: Navigator::new(robot, scene)?,
        })
    }

    fn follow_eps_perp(&mut self, params: &[f64; NP]) {
        self.navigator
            .set_eps_perp(params[<Generated as ParamLayout>::EPS_PERP.start]);
    }
}

fn nav_field(o: NavOutput) -> NavField<NQ> {
    NavField {
        phi: o.phi,
        grad: o.grad.into(),
        f: o.f.into(),
        df_dq_qd: o.df_dq_qd.into(),
        h: o.h,
    }
}

/// The hand-written functions follow the parameter layout and the dimensions of the generated robot the
/// std layers run (the navigator is written for its joint count).
impl ControlFunctions<NQ, NP> for HandWritten {
    type Robot = Generated;
    type Dynamics = DynamicsSet<NQ>;

    fn dynamics_set(&mut self, q: &[f64; NQ], qd: &[f64; NQ]) -> DynamicsSet<NQ> {
        let (q, qd) = (SVector::from(*q), SVector::from(*qd));
        let (pose, j) = self.arm.fk_jacobian(&q);
        let t_ee = pose.to_homogeneous();
        DynamicsSet {
            b: matrix_columns(&self.arm.crba(&q)),
            c: self.arm.coriolis(&q, &qd).into(),
            g: self.arm.gravity(&q).into(),
            t_ee: matrix_columns(&t_ee),
            j: matrix_columns(&j),
        }
    }

    fn belt_distance(&mut self, q: &[f64; NQ], params: &[f64; NP]) -> BeltDistance {
        self.follow_eps_perp(params);
        let b = self.navigator.belt_distance(&SVector::from(*q));
        BeltDistance {
            h: b.h,
            p: b.p.into(),
        }
    }

    fn nav_approach(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
    ) -> NavField<NQ> {
        self.follow_eps_perp(params);
        let (q, qd, f_t) = (SVector::from(*q), SVector::from(*qd), SVector::from(*f_t));
        nav_field(self.navigator.approach(&q, &qd, &f_t))
    }

    fn nav_surface(
        &mut self,
        q: &[f64; NQ],
        qd: &[f64; NQ],
        f_t: &[f64; NQ],
        params: &[f64; NP],
    ) -> NavField<NQ> {
        self.follow_eps_perp(params);
        let (q, qd, f_t) = (SVector::from(*q), SVector::from(*qd), SVector::from(*f_t));
        nav_field(self.navigator.surface(&q, &qd, &f_t))
    }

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
        self.follow_eps_perp(params);
        let (q, qd, f_t) = (SVector::from(*q), SVector::from(*qd), SVector::from(*f_t));
        let o = self.navigator.tracking(
            &q,
            &qd,
            &f_t,
            &Vector3::from(*p_d),
            &Vector3::from(*v_d),
            &Vector3::from(*a_d),
        );
        TrackingField {
            phi: o.phi,
            grad: o.grad.into(),
            phi_t: o.phi_t,
            f: o.f.into(),
            df_dq_qd: o.df_dq_qd.into(),
            df_dt: o.df_dt.into(),
            h: o.h,
        }
    }

    fn nav_tracking_hessian(
        &mut self,
        q: &[f64; NQ],
        params: &[f64; NP],
        p_d: &[f64; 3],
    ) -> [[f64; NQ]; NQ] {
        self.follow_eps_perp(params);
        let h = self.navigator.hessian(
            super::Mode::Tracking,
            &SVector::from(*q),
            &Vector3::from(*p_d),
        );
        matrix_columns(&h)
    }
}
