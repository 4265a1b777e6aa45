//! The UR5's generated navigation functions (codegen/robots/ur5.toml: general joints, its `[singularities]`
//! table, 13 spheres, a tool): the checks every robot runs (tests/suite/common/navigation.rs: generated vs the
//! hand-written ones of the same file vs CasADi's own evaluation, the tapes' golden vectors drawn in the
//! test scene fitted to the UR5, codegen/golden_scene.py; then finite differences), its parameter layout and
//! its traits. tests/suite/navigation_ur3_ur10.rs runs the same checks on the UR3 and the UR10.

use crate::common;
use crate::navigation_tests;

use common::navigation::params;
use common::{a3, a6, golden};

use surfnav::robot::Robot;
use surfnav_generated::{self as generated, ParamLayout, Puma560, Ur5};

/// The hand-written side differentiates with dual numbers through h's Newton steps, the generated side
/// in reverse mode with h's derivatives in closed form (tests/suite/navigation_generated.rs allows 1e-10); measured
/// here: 8e-14 (modes Φ, B), 7e-13 (tracking), 4e-14 (Hessians, factors, h).
const TOL: f64 = 1e-12;

fn ur5() -> Robot {
    let robot = Robot::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/codegen/robots/ur5.toml"
    ))
    .unwrap();
    assert_eq!(
        robot.file_fnv1a64,
        generated::UR5_ROBOT_FILE_FNV1A64,
        "run `make codegen`"
    );
    robot
}

navigation_tests! {
    golden: "ur5",
    robot: ur5(),
    tol: TOL,
    approach: generated::ur5_nav_approach,
    surface: generated::ur5_nav_surface,
    tracking: generated::ur5_nav_tracking,
    approach_hessian: generated::ur5_nav_approach_hessian,
    surface_hessian: generated::ur5_nav_surface_hessian,
    tracking_hessian: generated::ur5_nav_tracking_hessian,
    factors: generated::ur5_nav_factors,
    belt_distance: generated::ur5_belt_distance,
}

/// The shared tests hand the UR5 the PUMA's `NavParams` layout.
#[test]
fn the_ur5_shares_the_pumas_parameter_layout() {
    assert_eq!(Ur5::LEN, Puma560::LEN);
    assert_eq!(Ur5::OBSTACLE, Puma560::OBSTACLE);
    assert_eq!(Ur5::BAD_REGION, Puma560::BAD_REGION);
    assert_eq!(Ur5::JOINT_TARGET, Puma560::JOINT_TARGET);
    assert_eq!(Ur5::SCALE_SHOULDER, Puma560::SCALE_SHOULDER);
    assert_eq!(Ur5::TRACKING_ROTATION, Puma560::TRACKING_ROTATION);
}

#[test]
fn the_ur5_traits_give_its_flat_functions() {
    // `Ur5` now implements the navigation traits (a parameter layout and every navigation function): a
    // controller generic over `GeneratedRobot` runs it as it runs the PUMA.
    use generated::{ControlFunctions, GeneratedRobot};
    let mut robot = Ur5;
    for g in golden("ur5_nav_tracking").iter().take(20) {
        let i = &g.inputs;
        let (q, qd, f_t, p) = (a6(&i[0]), a6(&i[1]), a6(&i[2]), params(&i[3]));
        let (p_d, v_d, a_d) = (a3(&i[4]), a3(&i[5]), a3(&i[6]));
        let nav = robot.nav_surface(&q, &qd, &f_t, &p);
        let flat = generated::ur5_nav_surface(&q, &qd, &f_t, &p);
        assert_eq!((nav.phi, nav.grad, nav.f), (flat.phi[0], flat.grad, flat.f));
        let nav = robot.nav_approach(&q, &qd, &f_t, &p);
        let flat = generated::ur5_nav_approach(&q, &qd, &f_t, &p);
        assert_eq!((nav.phi, nav.df_dq_qd), (flat.phi[0], flat.df_dq_qd));
        let nav = robot.nav_tracking(&q, &qd, &f_t, &p, &p_d, &v_d, &a_d);
        let flat = generated::ur5_nav_tracking(&q, &qd, &f_t, &p, &p_d, &v_d, &a_d);
        assert_eq!((nav.phi_t, nav.df_dt), (flat.phi_t[0], flat.df_dt));
        assert_eq!(
            robot.nav_tracking_hessian(&q, &p, &p_d).as_flattened(),
            &generated::ur5_nav_tracking_hessian(&q, &p, &p_d)[..]
        );
        assert_eq!(
            robot.belt_distance(&q, &p).p,
            generated::ur5_belt_distance(&q, &p).p
        );
        assert_eq!(
            Ur5::nav_factors(&q, &p).beta_singular,
            generated::ur5_nav_factors(&q, &p).beta_singular[0]
        );
    }
}
