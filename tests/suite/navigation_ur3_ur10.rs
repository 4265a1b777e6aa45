//! The UR3's and the UR10's generated navigation functions (codegen/robots/ur3.toml, ur10.toml: general joints
//! imported from their URDFs, the UR5's `[singularities]` table, spheres sized to their links): the checks every
//! robot runs (tests/suite/common/navigation.rs: generated vs the hand-written ones of the same file vs CasADi's own
//! evaluation, at the tapes' golden vectors, drawn in the test scene fitted to each arm, then finite
//! differences), as tests/suite/navigation_ur5.rs runs them on the UR5.

use surfnav::robot::Robot;
use surfnav_generated as generated;

/// As tests/suite/navigation_ur5.rs: dual numbers through h's Newton steps against reverse mode with h's
/// derivatives in closed form.
const TOL: f64 = 1e-12;

/// The robot file `codegen/robots/<name>.toml`, checked to be the one its functions were generated from.
fn arm(name: &str, fnv1a64: u64) -> Robot {
    let robot = Robot::load(format!(
        "{}/codegen/robots/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    assert_eq!(robot.file_fnv1a64, fnv1a64, "run `make codegen`");
    robot
}

mod ur3 {
    use super::*;
    use crate::navigation_tests;

    navigation_tests! {
        golden: "ur3",
        robot: arm("ur3", generated::UR3_ROBOT_FILE_FNV1A64),
        tol: TOL,
        approach: generated::ur3_nav_approach,
        surface: generated::ur3_nav_surface,
        tracking: generated::ur3_nav_tracking,
        approach_hessian: generated::ur3_nav_approach_hessian,
        surface_hessian: generated::ur3_nav_surface_hessian,
        tracking_hessian: generated::ur3_nav_tracking_hessian,
        factors: generated::ur3_nav_factors,
        belt_distance: generated::ur3_belt_distance,
    }
}

mod ur10 {
    use super::*;
    use crate::navigation_tests;

    navigation_tests! {
        golden: "ur10",
        robot: arm("ur10", generated::UR10_ROBOT_FILE_FNV1A64),
        tol: TOL,
        approach: generated::ur10_nav_approach,
        surface: generated::ur10_nav_surface,
        tracking: generated::ur10_nav_tracking,
        approach_hessian: generated::ur10_nav_approach_hessian,
        surface_hessian: generated::ur10_nav_surface_hessian,
        tracking_hessian: generated::ur10_nav_tracking_hessian,
        factors: generated::ur10_nav_factors,
        belt_distance: generated::ur10_belt_distance,
    }
}
