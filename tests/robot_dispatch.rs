//! The std layers on more than one generated robot (`surfnav::robot::registry::Which`): a scenario runs on the
//! generated functions of its own robot file, and nothing runs one robot's scenario on another's functions.

use surfnav::robot::Robot;
use surfnav::robot::registry::Which;
use surfnav::scenario::Scenario;
use surfnav::simulation::{self, SimulationError};

fn robot(path: &str) -> Robot {
    Robot::load(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).expect(path)
}

#[test]
fn each_generated_robot_file_is_known_and_no_other() {
    assert_eq!(Which::of(&Robot::embedded().unwrap()), Some(Which::Puma560));
    assert_eq!(
        Which::of(&robot("codegen/robots/ur5.toml")),
        Some(Which::Ur5)
    );
    // The PUMA written as general joints: the same arm, another file, no generated navigation functions.
    assert_eq!(Which::of(&robot("tests/data/puma560_joints.toml")), None);
    for &which in Which::ALL {
        assert_eq!(
            Which::of(&robot(&format!("codegen/robots/{}.toml", which.name()))),
            Some(which)
        );
    }
}

#[test]
fn a_scenario_does_not_run_on_another_robots_functions() {
    let paper = Scenario::paper().unwrap();
    match simulation::run_with(&paper, surfnav_generated::Ur5) {
        Err(error @ SimulationError::OtherRobot { .. }) => {
            let message = error.to_string();
            assert!(
                message.starts_with("robot.file: ")
                    && message.contains("puma560")
                    && message.contains("ur5"),
                "{message}"
            );
        }
        other => panic!(
            "ran the PUMA's scenario on the UR5's functions: {:?}",
            other.map(|r| r.summary)
        ),
    }
}
