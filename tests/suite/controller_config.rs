//! `ControllerConfig`: the scenario's configuration passes its own checks, every field a user fills in
//! by hand is refused out of range with one line naming it, a parameter vector of another robot's length
//! is refused, the bad regions the controller reads are the scenario's, and the controller runs the same
//! from a configuration as from the scenario.

use nalgebra::SVector;
use surfnav::control::{ParamLayout, bad_regions};
use surfnav::robot::generated::{Controller, ControllerConfig, Generated, Measurement};
use surfnav::scenario::Scenario;

/// A change of one field.
type Edit = Box<dyn Fn(&mut ControllerConfig)>;

fn paper() -> ControllerConfig {
    Scenario::paper()
        .expect("paper scenario")
        .controller_config()
}

/// The error of `Controller::new` on the paper's configuration changed by `edit`.
fn refused(edit: impl Fn(&mut ControllerConfig)) -> String {
    let mut config = paper();
    edit(&mut config);
    let error =
        Controller::new(&config, Generated::default()).expect_err("the configuration was accepted");
    // `validate` is the check `new` makes (compared as text: a NaN value is not equal to itself).
    assert_eq!(
        config.validate::<Generated>().unwrap_err().to_string(),
        error.to_string()
    );
    error.to_string()
}

#[test]
fn the_scenarios_configuration_is_valid_and_holds_its_numbers() {
    let scenario = Scenario::paper().unwrap();
    let config = paper();
    assert_eq!(config.validate::<Generated>(), Ok(()));
    assert_eq!(config.params, scenario.params.0);
    assert_eq!(config.delta::<Generated>(), scenario.belt.delta());
    assert_eq!(config.gain::<Generated>(), scenario.scene.gain);
    // The controller reads the bad regions from the parameter vector: they are the scenario's.
    let read: Vec<_> = bad_regions::<Generated>(&config.params).collect();
    assert!(!read.is_empty());
    assert_eq!(read.len(), scenario.bad_regions.len());
    for (a, b) in read.iter().zip(&scenario.bad_regions) {
        assert!((a.centre - b.centre).norm() < 1e-15 && (a.radius - b.radius).abs() < 1e-15);
    }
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
fn a_parameter_vector_of_another_length_is_refused() {
    let paper = paper();
    let mut params = [0.0; 100];
    params.copy_from_slice(&paper.params[..100]);
    let short = surfnav::control::ControllerConfig::<6, 100> {
        params,
        surface: paper.surface,
        eps_e: paper.eps_e,
        rate_hz: paper.rate_hz,
        c: paper.c,
        speed_limit: paper.speed_limit,
        barrier: paper.barrier,
        potential_weight: paper.potential_weight,
        tau_max: paper.tau_max,
        approach_target: paper.approach_target,
        surface_target: paper.surface_target,
        tracking: paper.tracking,
        force: paper.force,
        force_feedback_gain: paper.force_feedback_gain,
        convergence: paper.convergence,
        sensors: paper.sensors,
        q0: paper.q0,
        real_loop: paper.real_loop,
    };
    assert_ne!(100, <Generated as ParamLayout>::LEN);
    assert_eq!(
        short.validate::<Generated>().unwrap_err().to_string(),
        "params: must be of the robot's length, got 100"
    );
}

#[test]
fn a_configuration_drives_the_controller_as_its_scenario_does() {
    let scenario = Scenario::paper().unwrap();
    let mut from_scenario = scenario.controller(Generated::default());
    let mut from_config = Controller::new(&paper(), Generated::default()).unwrap();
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
