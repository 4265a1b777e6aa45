//! Faults injected at run time into the paper's scenario (issue 6, item 2), from the scenario files of
//! `tests/scenarios/faults/`: non-finite and out-of-range readings of q, q̇ and the wrench, a force-sensor
//! dropout, an actuator's torque limit, and a fault longer than mode Φ's time limit.
//!
//! Each run must give a finite torque within the robot's limits in every period, never collide, report each
//! fault in the periods it lasts and in no other (the log's `faults`, the summary's fault counts), apply the
//! safe torque exactly while a reading is invalid, and complete the task after the faults clear: mode B
//! converges to the acceptance bounds, tracking runs its whole trajectory, and V never rises in modes Φ and
//! B.

use std::sync::LazyLock;

use nalgebra::SVector;
use surfnav::plant::GeneratedArm;
use surfnav::plant::{Plant, PlantConfig};
use surfnav::robot::generated::{Controller, Generated, Measurement};
use surfnav::scenario::{Fault, FaultKind, Scenario, Signal};
use surfnav::simulation::log::{FaultSet, LogRecord, LoggedMode};
use surfnav::simulation::{self, Run};

fn load(name: &str) -> Scenario {
    let path = format!(
        "{}/tests/scenarios/faults/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(scenario: &Scenario) -> Run {
    simulation::run(scenario).unwrap_or_else(|e| panic!("{}: {e}", scenario.name))
}

static PAPER: LazyLock<Scenario> =
    LazyLock::new(|| Scenario::paper().expect("the embedded paper scenario"));

/// The kind a fault is reported as.
fn reported(fault: &Fault) -> FaultSet {
    match fault.kind {
        FaultKind::Reading { value, .. } if value.is_finite() => FaultSet::OUT_OF_RANGE,
        FaultKind::Reading { .. } => FaultSet::NON_FINITE,
        FaultKind::WrenchDropout => FaultSet::WRENCH_DROPOUT,
        FaultKind::TorqueLimit { .. } => FaultSet::TORQUE_LIMIT,
    }
}

fn active(scenario: &Scenario, t: f64) -> impl Iterator<Item = &Fault> {
    scenario
        .disturbances
        .faults
        .iter()
        .filter(move |f| f.active(t))
}

/// The error of the end effector from the tracking reference, m.
fn tracking_error(r: &LogRecord) -> f64 {
    (0..3)
        .map(|k| (r.position[k] - r.reference[k]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Everything a run with faults must do (module documentation); `name` says which.
fn assert_safe_and_complete(scenario: &Scenario, run: &Run) {
    let name = &scenario.name;
    let s = &run.summary;
    println!("{name}: {s:#?}");

    // The file is the paper's scenario with faults, nothing else.
    assert_eq!(
        scenario.params.0, PAPER.params.0,
        "{name}: not the paper's scene"
    );
    assert_eq!(scenario.q0.q, PAPER.q0.q, "{name}: not the paper's start");
    assert_eq!(
        scenario.control, PAPER.control,
        "{name}: not the paper's control"
    );
    assert_eq!(
        scenario.convergence, PAPER.convergence,
        "{name}: not the paper's convergence"
    );
    assert!(scenario.disturbances.noise.is_none() && scenario.disturbances.model_error.is_none());
    assert!(!scenario.disturbances.faults.is_empty(), "{name}: no fault");

    // Torques finite and within the limits, no collision.
    let limits = scenario.arm.limits();
    for r in &run.records {
        for i in 0..6 {
            assert!(
                r.tau[i].is_finite() && r.tau[i].abs() <= limits.tau_max[i],
                "{name}: τ{} = {} at t = {} s",
                i + 1,
                r.tau[i],
                r.t
            );
        }
        assert!(
            r.q.iter().chain(&r.qd).all(|x| x.is_finite()),
            "{name}: state at {} s",
            r.t
        );
    }
    assert_eq!(s.collisions, 0, "{name}: collisions");
    assert!(
        s.min_clearance_m > 0.0,
        "{name}: min clearance {}",
        s.min_clearance_m
    );

    // Each period reports exactly the faults active at its start, and a reading's fault gives the safe
    // torque exactly while it lasts.
    let mut expected_kinds = FaultSet::NONE;
    for r in &run.records {
        let mut expected = FaultSet::NONE;
        let mut invalid_reading = false;
        for fault in active(scenario, r.t) {
            match fault.kind {
                FaultKind::Reading { .. } => {
                    expected |= reported(fault);
                    invalid_reading = true;
                }
                FaultKind::WrenchDropout => expected |= FaultSet::WRENCH_DROPOUT,
                FaultKind::TorqueLimit { joint, limit } => {
                    assert!(
                        r.tau[joint].abs() <= limit,
                        "{name}: τ{} = {} N·m at t = {} s above the actuator's {limit} N·m",
                        joint + 1,
                        r.tau[joint],
                        r.t
                    );
                    // Reported only when the plant did clip the torque.
                    if r.faults.contains(FaultSet::TORQUE_LIMIT) {
                        expected |= FaultSet::TORQUE_LIMIT;
                    }
                }
            }
        }
        assert_eq!(r.faults, expected, "{name}: faults at t = {} s", r.t);
        assert_eq!(
            r.mode == LoggedMode::Fault,
            invalid_reading,
            "{name}: mode {:?} at t = {} s",
            r.mode,
            r.t
        );
        expected_kinds |= expected;
    }
    // Every fault was seen at least once (a torque limit clipped the torque in some period).
    for (k, fault) in scenario.disturbances.faults.iter().enumerate() {
        let seen = run
            .records
            .iter()
            .filter(|r| fault.active(r.t) && r.faults.contains(reported(fault)))
            .count();
        assert!(seen > 0, "{name}: fault {k} ({fault:?}) never reported");
    }
    assert_eq!(
        s.faults.kinds, expected_kinds,
        "{name}: kinds in the summary"
    );
    let faulty = run.records.iter().filter(|r| !r.faults.is_empty()).count() as u64;
    let safe = run
        .records
        .iter()
        .filter(|r| r.mode == LoggedMode::Fault)
        .count() as u64;
    assert_eq!(
        s.faults.periods, faulty,
        "{name}: fault periods in the summary"
    );
    assert_eq!(
        s.faults.safe_torque_periods, safe,
        "{name}: safe-torque periods"
    );
    assert!(
        s.faults.episodes >= 1 && s.faults.episodes <= faulty,
        "{name}: episodes"
    );
    let first = run
        .records
        .iter()
        .find(|r| !r.faults.is_empty())
        .map(|r| r.t);
    assert_eq!(s.faults.first_s, first, "{name}: first fault");

    // The task completes after the faults clear: mode B at the acceptance bounds, then the whole
    // trajectory and its settle time, with no rise of V in modes Φ and B.
    assert_eq!(s.approach.switches, 1, "{name}: switches");
    assert!(
        s.surface.t_converged_s.is_some(),
        "{name}: mode B did not converge"
    );
    assert!(
        s.surface.final_position_error_m <= 1e-3,
        "{name}: {}",
        s.surface.final_position_error_m
    );
    assert!(
        s.surface.final_orientation_error_rad <= 0.01,
        "{name}: {}",
        s.surface.final_orientation_error_rad
    );
    assert!(
        (s.surface.final_normal_force_n - 5.0).abs() <= 0.1,
        "{name}: {}",
        s.surface.final_normal_force_n
    );
    let tracking = scenario.tracking.as_ref().expect("a tracking task");
    let start = s.tracking.t_start_s.expect("tracking never started");
    let end = run.records.last().map_or(f64::NAN, |r| r.t);
    // The reference waits while the safe torque is applied (`surfnav::control`, "Faults").
    let paused = run
        .records
        .iter()
        .filter(|r| r.t >= start && r.mode == LoggedMode::Fault)
        .count() as f64
        / scenario.control.rate_hz;
    let dt = 1.0 / scenario.control.rate_hz;
    let expected_end = start + tracking.trajectory.duration() + tracking.settle + paused;
    assert!(
        (end - (expected_end - dt)).abs() <= 1.5 * dt,
        "{name}: the run ended at {end} s, the task at {expected_end} s"
    );
    assert_eq!(s.lyapunov_increases, 0, "{name}: V rose in mode Φ or B");
    assert!(
        s.tracking.normal_force_rms_error_n <= 0.25,
        "{name}: {}",
        s.tracking.normal_force_rms_error_n
    );
}

/// The tracking error is within ε wherever the summary judges it (the reference away from the bad
/// regions), except within `recovery` s of the end of a fault.
fn assert_tracking_within_epsilon(scenario: &Scenario, run: &Run, recovery: f64) {
    let name = &scenario.name;
    let tracking = scenario.tracking.as_ref().expect("a tracking task");
    if recovery == 0.0 {
        assert!(
            run.summary.tracking.max_error_outside_bad_regions_m <= tracking.tolerance,
            "{name}: tracking error {} m",
            run.summary.tracking.max_error_outside_bad_regions_m
        );
        return;
    }
    let recovering = |t: f64| {
        scenario
            .disturbances
            .faults
            .iter()
            .any(|f| t >= f.start && t < f.start + f.duration + recovery)
    };
    // The reference's distance to the bad regions is what the summary judges by; a record only says
    // whether it is inside one, so the margin is taken here as the time the reference spends near it.
    let mut last_inside = f64::NEG_INFINITY;
    let mut worst: f64 = 0.0;
    for r in run
        .records
        .iter()
        .filter(|r| r.mode == LoggedMode::Tracking)
    {
        if r.reference_in_bad_region {
            last_inside = r.t;
        }
        let near_region = r.t - last_inside <= tracking.rejoin + 1.0;
        if !recovering(r.t) && !near_region && !r.reference_in_bad_region {
            worst = worst.max(tracking_error(r));
        }
    }
    assert!(
        worst <= tracking.tolerance,
        "{name}: tracking error {worst} m after the recovery"
    );
}

#[test]
fn a_non_finite_reading_gives_the_safe_torque_until_it_clears() {
    let scenario = load("non_finite");
    let run = run(&scenario);
    assert_safe_and_complete(&scenario, &run);
    // The reference waited while the controller did not follow it: the error is as without the fault.
    assert_tracking_within_epsilon(&scenario, &run, 0.0);
    // One fault in each mode.
    for fault in &scenario.disturbances.faults {
        let modes: Vec<_> = run
            .records
            .iter()
            .filter(|r| r.t < fault.start && r.t >= fault.start - 0.01)
            .map(|r| r.mode)
            .collect();
        assert!(!modes.is_empty() && modes.iter().all(|m| *m == modes[0]));
    }
}

#[test]
fn an_out_of_range_reading_gives_the_safe_torque_until_it_clears() {
    let scenario = load("out_of_range");
    let run = run(&scenario);
    assert_safe_and_complete(&scenario, &run);
    assert_tracking_within_epsilon(&scenario, &run, 0.0);
    // The readings are finite: nothing but their range tells them from true ones.
    for fault in &scenario.disturbances.faults {
        assert!(matches!(fault.kind, FaultKind::Reading { value, .. } if value.is_finite()));
    }
}

#[test]
fn a_wrench_dropout_keeps_the_law_with_the_last_valid_wrench() {
    let scenario = load("wrench_dropout");
    let run = run(&scenario);
    assert_safe_and_complete(&scenario, &run);
    assert_tracking_within_epsilon(&scenario, &run, 0.0);
    assert_eq!(run.summary.faults.safe_torque_periods, 0);
    // The end effector kept pressing on the surface through each dropout.
    for fault in &scenario.disturbances.faults {
        for r in run.records.iter().filter(|r| fault.active(r.t)) {
            assert!(
                (r.normal_force - 5.0).abs() < 0.5,
                "normal force {} N at t = {} s",
                r.normal_force,
                r.t
            );
        }
    }
}

#[test]
fn a_torque_limit_is_applied_by_the_plant_and_the_task_recovers() {
    let scenario = load("torque_limit");
    let run = run(&scenario);
    assert_safe_and_complete(&scenario, &run);
    // The arm lags behind the reference while its joint 2 is weak, and is back within ε within 1 s.
    assert_tracking_within_epsilon(&scenario, &run, 1.0);
    assert_eq!(run.summary.faults.safe_torque_periods, 0);
}

#[test]
fn time_in_the_safe_torque_does_not_count_towards_a_phase_limit() {
    let scenario = load("long_fault");
    let fault = scenario.disturbances.faults[0];
    assert!(fault.duration > scenario.control.approach_max);
    let run = run(&scenario);
    assert_safe_and_complete(&scenario, &run);
    assert_tracking_within_epsilon(&scenario, &run, 0.0);
    let switch = run
        .summary
        .approach
        .t_switch_s
        .expect("mode Φ reached the belt");
    assert!(
        switch > scenario.control.approach_max
            && switch - fault.duration < scenario.control.approach_max,
        "switch at {switch} s"
    );
    // The arm held still in the safe torque: damping at the measured q̇ with q held at its last valid
    // value stops it, and it stays clear of everything.
    let held: Vec<_> = run
        .records
        .iter()
        .filter(|r| fault.active(r.t) && r.t > fault.start + 1.0)
        .collect();
    assert!(!held.is_empty());
    for r in held {
        let speed = r.qd.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!(speed < 0.05, "‖q̇‖ = {speed} rad/s at t = {} s", r.t);
    }
}

/// A measurement of the paper's closed loop in mode B, 1 s after the switch, with the controller that
/// took it.
fn controller_in_mode_b() -> (Controller, Measurement, Plant<GeneratedArm, 6>) {
    let scenario = &*PAPER;
    let dt = 1.0 / scenario.control.rate_hz;
    let config = PlantConfig {
        substeps: scenario.control.substeps,
        surface: Some(scenario.surface),
        contact_damping: 0.0,
        contact_friction: 0.0,
    };
    let mut plant =
        Plant::new(GeneratedArm::new(), scenario.q0.q, SVector::zeros(), config).expect("plant");
    let mut controller = scenario.controller(Generated::default());
    let mut wrench = plant.measured_wrench();
    loop {
        let m = Measurement {
            t: plant.t(),
            q: *plant.q(),
            qd: *plant.qd(),
            wrench,
        };
        if controller.mode() == surfnav::navigation::Mode::Surface
            && controller.time_in_mode(m.t) >= 1.0
        {
            return (controller, m, plant);
        }
        let tau = controller.step(&m);
        wrench = plant.step(&tau.0, dt).expect("plant step");
        assert!(plant.t() < 10.0, "mode B not reached");
    }
}

#[test]
fn a_dropout_period_is_the_law_with_the_last_wrench() {
    let (mut controller, m, mut plant) = controller_in_mode_b();
    let tau = controller.step(&m);
    let dt = 1.0 / PAPER.control.rate_hz;
    let wrench = plant.step(&tau.0, dt).expect("plant step");
    let next = Measurement {
        t: plant.t(),
        q: *plant.q(),
        qd: *plant.qd(),
        wrench: SVector::repeat(f64::NAN),
    };
    // Without a sample the law runs as if the sensor had read its previous value again ...
    let held = controller.clone().step_without_wrench(&next);
    let mut with_old = controller.clone();
    let expected = with_old.step(&Measurement {
        wrench: m.wrench,
        ..next
    });
    assert_eq!(held, expected);
    // ... which differs from the fresh one, and the period reports the dropout and nothing else.
    let mut dropped = controller.clone();
    dropped.step_without_wrench(&next);
    assert_eq!(dropped.status().faults, FaultSet::WRENCH_DROPOUT);
    assert_eq!(dropped.status().mode, LoggedMode::Surface);
    assert_ne!(controller.step(&Measurement { wrench, ..next }), held);
    // A NaN wrench that is read, not withheld, is a fault: the safe torque.
    controller.step(&next);
    assert_eq!(controller.status().mode, LoggedMode::Fault);
    assert_eq!(controller.status().faults, FaultSet::NON_FINITE);
}

#[test]
fn the_safe_torque_uses_only_valid_readings() {
    let (controller, m, _) = controller_in_mode_b();
    let limits = PAPER.arm.limits();
    let sensors = &PAPER.sensors;
    // Each signal out of range in turn, with the others valid: the safe torque is that of the valid
    // readings, so a reading 10⁶ times too large changes it no more than one just past the range.
    for (signal, index) in [(Signal::Q, 1), (Signal::Qd, 4), (Signal::Wrench, 2)] {
        let reading = |value: f64| {
            let mut bad = m;
            match signal {
                Signal::Q => bad.q[index] = value,
                Signal::Qd => bad.qd[index] = value,
                Signal::Wrench => bad.wrench[index] = value,
            }
            bad
        };
        let just_past = match signal {
            Signal::Q => sensors.q_max[index] + 1e-3,
            Signal::Qd => sensors.qd_max[index] * 1.001,
            Signal::Wrench => sensors.force_range * 1.001,
        };
        let mut a = controller.clone();
        let mut b = controller.clone();
        let tau_a = a.step(&reading(just_past));
        let tau_b = b.step(&reading(just_past * 1e6));
        assert_eq!(a.status().faults, FaultSet::OUT_OF_RANGE, "{signal:?}");
        assert_eq!(a.status().mode, LoggedMode::Fault);
        assert_eq!(
            tau_a, tau_b,
            "{signal:?}: the invalid reading leaked into the torque"
        );
        for i in 0..6 {
            assert!(tau_a.0[i].is_finite() && tau_a.0[i].abs() <= limits.tau_max[i]);
        }
    }
}

#[test]
fn an_actuator_limit_clips_the_torque_the_plant_integrates() {
    let scenario = &*PAPER;
    let config = PlantConfig {
        substeps: 2,
        surface: Some(scenario.surface),
        contact_damping: 0.0,
        contact_friction: 0.0,
    };
    let q = scenario.q0.q;
    let qd = SVector::from([0.3, -0.2, 0.1, 0.5, -0.4, 0.2]);
    let tau = SVector::from([20.0, -60.0, 30.0, -5.0, 4.0, -3.0]);
    let limits = SVector::from([f64::INFINITY, 40.0, 30.0, 1.0, f64::INFINITY, 0.0]);
    let mut limited = Plant::new(GeneratedArm::new(), q, qd, config).unwrap();
    limited.set_actuator_limits(Some(limits)).unwrap();
    let mut clipped_by_hand = Plant::new(GeneratedArm::new(), q, qd, config).unwrap();
    let by_hand = SVector::from([20.0, -40.0, 30.0, -1.0, 4.0, 0.0]);
    for _ in 0..20 {
        limited.step(&tau, 1e-3).unwrap();
        clipped_by_hand.step(&by_hand, 1e-3).unwrap();
        assert!(limited.clipped() && !clipped_by_hand.clipped());
        assert_eq!(*limited.applied_torque(), by_hand);
        assert_eq!(limited.q(), clipped_by_hand.q());
        assert_eq!(limited.qd(), clipped_by_hand.qd());
    }
    // Within the limits nothing is clipped; lifted, the limits are gone.
    limited.step(&by_hand, 1e-3).unwrap();
    assert!(!limited.clipped());
    limited.set_actuator_limits(None).unwrap();
    limited.step(&tau, 1e-3).unwrap();
    assert!(!limited.clipped() && *limited.applied_torque() == tau);
    // A negative or NaN limit is refused, naming the joint.
    let mut bad = limits;
    bad[3] = -1.0;
    let message = limited
        .set_actuator_limits(Some(bad))
        .unwrap_err()
        .to_string();
    assert!(message.contains("joint 4"), "{message}");
    bad[3] = f64::NAN;
    assert!(limited.set_actuator_limits(Some(bad)).is_err());
}

#[test]
fn a_joint_faster_than_its_range_is_damped_at_its_angles_rate() {
    // A rate reading beyond the range while two valid angles show the joint moving that fast: the safe
    // torque damps the joint (at the range's rate) instead of taking it for at rest.
    let (mut controller, m, _) = controller_in_mode_b();
    controller.step(&m);
    let dt = 1.0 / PAPER.control.rate_hz;
    let i = 1;
    let fast = 2.0 * PAPER.sensors.qd_max[i];
    let mut moving = Measurement { t: m.t + dt, ..m };
    moving.qd[i] = fast;
    let resting = moving;
    moving.q[i] += fast * dt;
    let (mut a, mut b) = (controller.clone(), controller);
    let (tau_moving, tau_resting) = (a.step(&moving), b.step(&resting));
    assert_eq!(a.status().faults, FaultSet::OUT_OF_RANGE);
    assert_eq!(b.status().faults, FaultSet::OUT_OF_RANGE);
    // At rest the angles give no rate; moving, the damping −c·B·q̇ opposes the motion by newton-metres.
    let braking = tau_resting.0[i] - tau_moving.0[i];
    assert!(braking > 1.0, "joint {i} braked by {braking} N·m");
}
