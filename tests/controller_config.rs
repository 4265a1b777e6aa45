//! `ControllerConfig`: the scenario's configuration passes its own checks, every field a user fills in
//! by hand is refused out of range with one line naming it, capacities are refused naming the robot
//! file's key, and the controller runs the same from a configuration as from the scenario.

use nalgebra::{SVector, Vector3};
use surfnav::control::{
    BAD_REGION_CAPACITY, BadRegion, BadRegions, ConfigError, Controller, ControllerConfig,
    Measurement,
};
use surfnav::scenario::Scenario;

/// A change of one field.
type Edit = Box<dyn Fn(&mut ControllerConfig)>;

fn paper() -> ControllerConfig {
    ControllerConfig::from_scenario(&Scenario::paper().expect("paper scenario"))
}

/// The error of `Controller::new` on the paper's configuration changed by `edit`.
fn refused(edit: impl Fn(&mut ControllerConfig)) -> String {
    let mut config = paper();
    edit(&mut config);
    let error = Controller::new(&config).expect_err("the configuration was accepted");
    // `validate` is the check `new` makes (compared as text: a NaN value is not equal to itself).
    assert_eq!(config.validate().unwrap_err().to_string(), error.to_string());
    error.to_string()
}

#[test]
fn the_scenarios_configuration_is_valid_and_holds_its_numbers() {
    let scenario = Scenario::paper().unwrap();
    let config = paper();
    assert_eq!(config.validate(), Ok(()));
    assert_eq!(config.params, scenario.params.0);
    assert_eq!(config.delta(), scenario.belt.delta());
    assert_eq!(config.gain(), scenario.scene.gain);
    assert_eq!(
        config.bad_regions.as_slice(),
        scenario.bad_regions.as_slice()
    );
    assert_eq!(config.q0, <[f64; 6]>::from(scenario.q0.q));
}

#[test]
fn each_field_out_of_range_is_one_line_naming_it() {
    let cases: [(&str, Edit); 9] = [
        (
            "rate_hz: must be finite and > 0, got 0",
            Box::new(|c| c.rate_hz = 0.0),
        ),
        (
            "c.surface: must be finite and > 0, got NaN",
            Box::new(|c| c.c.surface = f64::NAN),
        ),
        (
            "tau_max[2]: must be finite and > 0, got -1",
            Box::new(|c| c.tau_max[2] = -1.0),
        ),
        (
            "eps_e: must be in (0, 1], got 1.5",
            Box::new(|c| c.eps_e = 1.5),
        ),
        (
            "params: must be finite, got inf",
            Box::new(|c| c.params[40] = f64::INFINITY),
        ),
        (
            "force: must be finite and >= 0, got -5",
            Box::new(|c| c.force = -5.0),
        ),
        (
            "force_feedback_gain.tracking: must be finite and >= 0, got -1",
            Box::new(|c| c.force_feedback_gain.tracking = -1.0),
        ),
        (
            "convergence.position: must be finite and > 0, got 0",
            Box::new(|c| c.convergence.position = 0.0),
        ),
        (
            "speed_limit.approach: must be > 0 (infinity: no bound), got NaN",
            Box::new(|c| c.speed_limit.approach = f64::NAN),
        ),
    ];
    for (message, edit) in cases {
        let found = refused(edit);
        assert_eq!(found, message);
        assert!(!found.contains('\n'));
    }
}

#[test]
fn more_bad_regions_than_the_generated_slots_are_refused_naming_the_key() {
    let region = BadRegion {
        centre: Vector3::zeros(),
        radius: 0.05,
    };
    let fits = vec![region; BAD_REGION_CAPACITY];
    assert_eq!(BadRegions::new(&fits).unwrap().as_slice(), fits.as_slice());
    let over = vec![region; BAD_REGION_CAPACITY + 1];
    let error = BadRegions::new(&over).unwrap_err();
    assert!(
        matches!(error, ConfigError::Capacity { found, .. } if found == BAD_REGION_CAPACITY + 1)
    );
    assert!(
        error.to_string().contains("codegen.bad_region_capacity"),
        "{error}"
    );
}

#[test]
fn a_configuration_drives_the_controller_as_its_scenario_does() {
    let scenario = Scenario::paper().unwrap();
    let mut from_scenario = Controller::from_scenario(&scenario);
    let mut from_config = Controller::new(&paper()).unwrap();
    let mut qd = SVector::zeros();
    for k in 0..200 {
        qd[k % 6] = 1e-3 * k as f64;
        let m = Measurement {
            t: k as f64 * 1e-3,
            q: scenario.q0.q,
            qd,
            wrench: SVector::zeros(),
        };
        assert_eq!(from_scenario.step(&m), from_config.step(&m));
    }
}
