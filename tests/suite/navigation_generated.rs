//! The PUMA-560's generated navigation functions: the checks every robot runs (tests/suite/common/navigation.rs:
//! generated vs hand-written vs CasADi's own evaluation, and finite differences), then the parameter
//! vector's round trip through the scene and the capacity errors.

use crate::common;
use crate::navigation_tests;

use common::{a6, golden};
use surfnav::navigation::params::NavParams;
use surfnav_generated as generated;

/// Hand-written (dual numbers through 5 Newton steps) vs generated (CasADi reverse mode with h's
/// derivatives in closed form): the same functions, differentiated two ways.
const TOL: f64 = 1e-10;

navigation_tests! {
    golden: "puma560",
    robot: common::puma_robot(),
    tol: TOL,
    approach: generated::puma560_nav_approach,
    surface: generated::puma560_nav_surface,
    tracking: generated::puma560_nav_tracking,
    approach_hessian: generated::puma560_nav_approach_hessian,
    surface_hessian: generated::puma560_nav_surface_hessian,
    tracking_hessian: generated::puma560_nav_tracking_hessian,
    factors: generated::puma560_nav_factors,
    belt_distance: generated::puma560_belt_distance,
}

fn params(v: &[f64]) -> NavParams {
    NavParams(common::navigation::params(v))
}

#[test]
fn parameter_vector_round_trips_through_the_scene() {
    for g in golden("puma560_nav_surface") {
        let p = params(&g.inputs[3]);
        let again = NavParams::from_scene(&p.to_scene()).expect("fits");
        assert_eq!(
            again.to_scene(),
            p.to_scene(),
            "scene → vector → scene must be the identity"
        );
        // Masked slots may hold anything; every output must be the same with the canonical filling.
        let q = a6(&g.inputs[0]);
        let (a, b) = (
            generated::puma560_nav_surface(&q, &[0.0; 6], &[0.0; 6], &p.0),
            generated::puma560_nav_surface(&q, &[0.0; 6], &[0.0; 6], &again.0),
        );
        assert_eq!(a, b);
    }
}

#[test]
fn a_scene_over_capacity_is_refused_with_a_clear_error() {
    let mut scene = params(&golden("puma560_nav_surface")[0].inputs[3]).to_scene();
    let extra = scene.obstacles[0];
    while scene.obstacles.len() <= generated::PUMA560_OBSTACLE_CAPACITY {
        scene.obstacles.push(extra);
    }
    let message = NavParams::from_scene(&scene)
        .expect_err("over capacity")
        .to_string();
    assert!(
        message.contains("5 obstacles")
            && message.contains("4 slots")
            && message.contains("obstacle_capacity")
            && message.contains("make codegen"),
        "{message}"
    );
    let mut scene = params(&golden("puma560_nav_surface")[0].inputs[3]).to_scene();
    let ball = scene.bad_regions[0];
    scene
        .bad_regions
        .resize(generated::PUMA560_BAD_REGION_CAPACITY + 1, ball);
    let message = NavParams::from_scene(&scene)
        .expect_err("over capacity")
        .to_string();
    assert!(
        message.contains("bad regions") && message.contains("bad_region_capacity"),
        "{message}"
    );
}
