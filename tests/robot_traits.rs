//! The robot-generic traits of the generated crate: the PUMA-560's unit type gives, through them, exactly
//! what its flat functions give (the traits repackage the outputs, matrices as arrays of columns, so any
//! mix-up of rows and columns shows as a difference); the hand-written reference implements the same
//! control trait and agrees with it; and code written against the traits alone (finite differences of
//! the pose against the Jacobian) holds for the robot.

mod common;

use common::{NQ, States, puma_arm, puma_robot, rel_diff};
use nalgebra::{Matrix4, SMatrix, SVector};
use surfnav::control::{
    ControlFunctions, DynamicsView, GeneratedDynamics, GeneratedRobot, ParamLayout, matrix,
};
use surfnav::navigation::HandWritten;
use surfnav::scenario::Scenario;
use surfnav_generated::{self as generated, Puma560, puma560_params as layout};

const NP: usize = layout::LEN;

#[test]
fn the_trait_outputs_are_the_flat_functions_outputs() {
    let scenario = Scenario::paper().expect("paper scenario");
    let params = scenario.params.0;
    let mut states = States::new(7);
    let mut robot = Puma560;
    for _ in 0..50 {
        let (q, qd, f_t) = (states.q(), states.uniform(2.0), states.uniform(0.5));
        let (q, qd, f_t): ([f64; NQ], [f64; NQ], [f64; NQ]) = (q.into(), qd.into(), f_t.into());
        // The dynamics set is the flat function's own output, read in place through `DynamicsView`.
        let d = robot.dynamics_set(&q, &qd);
        let flat = generated::puma560_dynamics_set(&q, &qd);
        assert_eq!(d, flat);
        assert_eq!(
            (d.b(), d.j(), d.t_ee()),
            (&flat.b[..], &flat.j[..], &flat.t_ee[..])
        );
        assert_eq!((d.c(), d.g()), (&flat.c, &flat.g));
        assert_eq!(
            matrix(Puma560::fk(&q)),
            Matrix4::from_column_slice(&generated::puma560_fk(&q))
        );
        assert_eq!(
            matrix(Puma560::inertia(&q)),
            SMatrix::<f64, NQ, NQ>::from_column_slice(&generated::puma560_inertia(&q))
        );
        let frames = Puma560::frames(&q);
        let flat_frames = generated::puma560_frames(&q);
        assert_eq!(frames.links[2], generated::traits::columns(flat_frames.t3));
        assert_eq!(frames.t_ee, generated::traits::columns(flat_frames.t_ee));
        // Outside φ's domain the navigation functions are NaN: compared bit for bit.
        let bits = |m: &[f64]| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let nav = robot.nav_surface(&q, &qd, &f_t, &params);
        let flat_nav = generated::puma560_nav_surface(&q, &qd, &f_t, &params);
        assert_eq!(
            bits(&[nav.phi, nav.h]),
            bits(&[flat_nav.phi[0], flat_nav.h[0]])
        );
        assert_eq!(bits(&nav.grad), bits(&flat_nav.grad));
        let p = [0.4, 0.1, 0.2];
        assert_eq!(
            bits(robot.nav_tracking_hessian(&q, &params, &p).as_flattened()),
            bits(&generated::puma560_nav_tracking_hessian(&q, &params, &p))
        );
        let factors = Puma560::nav_factors(&q, &params);
        assert_eq!(
            bits(&[factors.beta_0]),
            bits(&generated::puma560_nav_factors(&q, &params).beta_0)
        );
    }
}

#[test]
fn the_layout_constants_are_the_params_modules() {
    assert_eq!(<Puma560 as ParamLayout>::LEN, layout::LEN);
    assert_eq!(<Puma560 as ParamLayout>::EPS_PERP, layout::EPS_PERP);
    assert_eq!(
        <Puma560 as ParamLayout>::TARGET_SURFACE_POSITION,
        layout::TARGET_SURFACE_POSITION
    );
    let slots = <Puma560 as ParamLayout>::BAD_REGION;
    assert_eq!(
        (slots.offset, slots.slots, slots.stride),
        (
            layout::bad_region::OFFSET,
            layout::bad_region::SLOTS,
            layout::bad_region::STRIDE
        )
    );
    let k = slots.slots - 1;
    let start = layout::bad_region::OFFSET + k * layout::bad_region::STRIDE;
    assert_eq!(
        slots.field(k, <Puma560 as ParamLayout>::BAD_REGION_RADIUS),
        start + layout::bad_region::RADIUS.start..start + layout::bad_region::RADIUS.end
    );
    assert_eq!(<Puma560 as GeneratedDynamics<NQ>>::NAME, puma_robot().name);
    assert_eq!(
        <Puma560 as GeneratedDynamics<NQ>>::ROBOT_FILE_FNV1A64,
        puma_robot().file_fnv1a64
    );
}

#[test]
fn the_hand_written_reference_implements_the_same_trait() {
    let scenario = Scenario::paper().expect("paper scenario");
    let mut hand = HandWritten::new(&scenario.robot, &scenario.scene).expect("hand-written");
    let mut generated_robot = Puma560;
    let params = scenario.params.0;
    let mut states = States::new(11);
    for _ in 0..20 {
        let (q, qd) = (states.q(), states.uniform(2.0));
        let (q, qd): ([f64; NQ], [f64; NQ]) = (q.into(), qd.into());
        let (a, b) = (
            generated_robot.dynamics_set(&q, &qd),
            hand.dynamics_set(&q, &qd),
        );
        let m = |x: &[f64]| SMatrix::<f64, 6, 6>::from_column_slice(x);
        assert!(rel_diff(&m(a.b()), &m(b.b())) < 1e-10);
        assert!(rel_diff(&m(a.j()), &m(b.j())) < 1e-10);
        assert!(
            rel_diff(
                &Matrix4::from_column_slice(a.t_ee()),
                &Matrix4::from_column_slice(b.t_ee())
            ) < 1e-10
        );
        let (ha, hb) = (
            generated_robot.belt_distance(&q, &params).h,
            hand.belt_distance(&q, &params).h,
        );
        assert!((ha - hb).abs() < 1e-10 * (1.0 + ha.abs()), "h {ha} vs {hb}");
    }
}

/// The Jacobian's linear rows against central differences of the pose, through the traits alone.
fn jacobian_matches_the_pose<R: GeneratedRobot<N, P>, const N: usize, const P: usize>(
    q: &SVector<f64, N>,
) -> f64 {
    let j = matrix(R::jacobian(&(*q).into()));
    let step = 1e-6;
    let mut worst = 0.0_f64;
    for i in 0..N {
        let mut e = SVector::<f64, N>::zeros();
        e[i] = step;
        let p = |q: SVector<f64, N>| {
            matrix(R::fk(&q.into()))
                .fixed_view::<3, 1>(0, 3)
                .into_owned()
        };
        let numeric = (p(q + e) - p(q - e)) / (2.0 * step);
        worst = worst.max((numeric - j.fixed_view::<3, 1>(0, i)).norm());
    }
    worst
}

#[test]
fn code_written_against_the_traits_holds_for_the_robot() {
    let arm = puma_arm();
    let mut states = States::new(3);
    for _ in 0..20 {
        let q = states.q();
        assert!(jacobian_matches_the_pose::<Puma560, NQ, NP>(&q) < 1e-8);
        // The inverse dynamics through the trait is B q̈ + C q̇ + g through the trait.
        let (qd, qdd) = (states.uniform(1.0), states.uniform(3.0));
        let (qa, qda, qdda) = (q.into(), qd.into(), qdd.into());
        let tau = SVector::from(Puma560::inverse_dynamics(&qa, &qda, &qdda));
        let sum = matrix(Puma560::inertia(&qa)) * qdd
            + SVector::from(Puma560::coriolis(&qa, &qda))
            + SVector::from(Puma560::gravity(&qa));
        assert!((tau - sum).norm() < 1e-9 * (1.0 + tau.norm()));
        assert!((matrix(Puma560::inertia(&qa)) - arm.crba(&q)).norm() < 1e-9);
    }
}
