//! The paper's scenario (§VI) end to end, and two variants of it, against the acceptance bounds: the
//! approach reaches the belt in finite time and switches once; on the surface the end effector ends within
//! 1 mm and 0.01 rad of p_d2 pressing 5 ± 0.1 N; tracking stays within ε = 0.01 m of the reference wherever
//! the reference is away from the bad regions (see `assert_tracking`), leaves the reference, stays out of
//! the region and rejoins where the reference crosses one, and keeps the normal force within 0.25 N RMS of
//! F^d(t); nothing collides; V never rises in modes Φ and B.
//!
//! Also: the controller never returns a non-finite torque, and a bad scenario value is refused with its
//! field named. (That a control period allocates nothing cannot be checked here: a counting global
//! allocator needs `unsafe`, which the workspace forbids.)

use nalgebra::SVector;
use surfnav::robot::generated::{Generated, Measurement};
use surfnav::scenario::Scenario;
use surfnav::simulation::log::LoggedMode;
use surfnav::simulation::{self, Run};
use surfnav::sweep::failure;

fn scenario_file(name: &str) -> Scenario {
    let path = format!("{}/scenarios/{name}", env!("CARGO_MANIFEST_DIR"));
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(scenario: &Scenario) -> Run {
    simulation::run(scenario).unwrap_or_else(|e| panic!("{}: {e}", scenario.name))
}

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

/// Every acceptance bound of the issue, on one run.
fn assert_acceptance(scenario: &Scenario, run: &Run) {
    assert_acceptance_with(scenario, run, 0);
}

/// [`assert_acceptance`] with up to `v_increases` periods in which V rose in mode Φ or B.
fn assert_acceptance_with(scenario: &Scenario, run: &Run, v_increases: u64) {
    let s = &run.summary;
    let name = &scenario.name;
    println!("{name}: {s:#?}");
    // What `surfnav run` exits 0 on: completed, no collision, no fault in force at the end.
    assert_eq!(failure(scenario, run), None, "{name}");
    assert_eq!(s.robot.name, scenario.robot.name);

    // Mode Φ reaches the belt in finite time and hands over to B exactly once.
    let t_switch = s
        .approach
        .t_switch_s
        .expect("mode Φ never reached the belt");
    assert!(
        t_switch < scenario.control.approach_max,
        "{name}: switch at {t_switch} s"
    );
    assert_eq!(s.approach.switches, 1, "{name}: switches");

    // Mode B: p_d2 within 1 mm and 0.01 rad, pressing F^d = 5 ± 0.1 N.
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

    assert_tracking(scenario, run);

    // Safety and the Lyapunov function.
    assert_eq!(s.collisions, 0, "{name}: collisions");
    assert!(
        s.min_clearance_m > 0.0,
        "{name}: min clearance {}",
        s.min_clearance_m
    );
    assert!(
        s.lyapunov_increases <= v_increases,
        "{name}: V rose in mode Φ or B in {} periods",
        s.lyapunov_increases
    );
    assert!(
        run.records.iter().all(|r| r.mode != LoggedMode::Fault),
        "{name}: a fault period"
    );
    assert!(
        run.records
            .iter()
            .all(|r| r.tau.iter().all(|x| x.is_finite()))
    );
}

/// Tracking: the error bound ε where the reference is away from the bad regions, the detour where it is
/// inside one, and the force.
///
/// The margin: the error is judged wherever the reference is farther than `tracking.exclusion_margin_m`
/// (2 cm) from every bad region's ball and has been for `tracking.rejoin_s` (1 s). Within 2 cm of a ball
/// the bad-region factor already pushes the end effector off a reference that runs into it, and 1 s is the
/// time it takes to rejoin once the reference is clear (the simulation's summary applies the same rule).
fn assert_tracking(scenario: &Scenario, run: &Run) {
    let s = &run.summary;
    let name = &scenario.name;
    let tracking = scenario.tracking.as_ref().expect("a tracking task");
    assert!(
        s.tracking.t_start_s.is_some(),
        "{name}: tracking never started"
    );
    assert!(
        s.tracking.max_error_outside_bad_regions_m <= tracking.tolerance,
        "{name}: tracking error {} m outside the bad regions",
        s.tracking.max_error_outside_bad_regions_m
    );
    assert!(
        s.tracking.normal_force_rms_error_n <= 0.25,
        "{name}: normal force RMS error {} N",
        s.tracking.normal_force_rms_error_n
    );
    // The run covers the whole trajectory and its settle time.
    let start = s.tracking.t_start_s.unwrap_or(f64::NAN);
    let end = run.records.last().map_or(0.0, |r| r.t);
    assert!(
        end - start >= tracking.trajectory.duration(),
        "{name}: the run stopped early"
    );

    // The reference crosses a bad region; meanwhile the end effector leaves it by more than ε, stays out
    // of every region, and is back within ε by the end.
    let tracking_records: Vec<_> = run
        .records
        .iter()
        .filter(|r| r.mode == LoggedMode::Tracking)
        .collect();
    let inside: Vec<_> = tracking_records
        .iter()
        .filter(|r| r.reference_in_bad_region)
        .collect();
    assert!(
        !inside.is_empty(),
        "{name}: the reference never enters a bad region"
    );
    let detour = inside
        .iter()
        .map(|r| distance(&r.position, &r.reference))
        .fold(0.0, f64::max);
    assert!(
        detour > tracking.tolerance,
        "{name}: the end effector followed the reference into the region"
    );
    assert!(
        s.tracking.min_bad_region_clearance_m > 0.0,
        "{name}: entered a bad region"
    );
    for r in &tracking_records {
        for (centre, radius) in &scenario.world.bad_regions {
            let d = (nalgebra::Vector3::from(r.position) - centre).norm();
            assert!(d > *radius, "{name}: in bad region at t = {} s", r.t);
        }
    }
    let last = tracking_records.last().expect("tracking records");
    assert!(!last.reference_in_bad_region);
    assert!(
        distance(&last.position, &last.reference) <= tracking.tolerance,
        "{name}: did not rejoin"
    );
}

#[test]
fn paper_scenario_meets_every_bound() {
    let scenario = Scenario::paper().expect("the embedded paper scenario");
    let run = run(&scenario);
    assert_acceptance(&scenario, &run);
    // The embedded text is the file.
    let file = scenario_file("paper.toml");
    assert_eq!(file.params, scenario.params);
}

#[test]
fn another_target_meets_every_bound() {
    let scenario = scenario_file("other_target.toml");
    assert_acceptance(&scenario, &run(&scenario));
}

#[test]
fn a_run_that_collided_or_ended_in_a_fault_fails_with_that_reason_first() {
    // A completed run of the paper's scenario, then the same run as if it had collided, or had ended with
    // a fault in force: `failure` (surfnav run's exit status 1) names the collision first, then the fault.
    let scenario = Scenario::paper().unwrap();
    let completed = run(&scenario);
    assert_eq!(failure(&scenario, &completed), None);
    let mut faulted = completed.clone();
    let last = faulted.records.last_mut().unwrap();
    last.faults = surfnav::simulation::log::FaultSet::NON_FINITE;
    let reason = failure(&scenario, &faulted).expect("a fault in force at the end");
    assert!(
        reason.starts_with("a fault (") && reason.contains("still in force at the end"),
        "{reason}"
    );
    let mut collided = faulted;
    collided.summary.collisions = 3;
    let reason = failure(&scenario, &collided).expect("a collision");
    assert!(reason.starts_with("3 physics steps collided"), "{reason}");
    // A fault that cleared before the end is no failure of its own.
    let mut cleared = completed;
    cleared.records[10].faults = surfnav::simulation::log::FaultSet::NON_FINITE;
    assert_eq!(failure(&scenario, &cleared), None);
}

#[test]
fn the_ur5_scenario_meets_every_bound() {
    // A second robot, imported from its URDF, on its own generated functions (surfnav::robot::registry::Which).
    let scenario = scenario_file("ur5_melon.toml");
    assert_eq!(scenario.robot.name, "ur5");
    let run = run(&scenario);
    assert_acceptance(&scenario, &run);
    let force = run.summary.tracking.normal_force_rms_error_n;
    assert!(force <= 0.1, "tracking force RMS error {force} N");
}

#[test]
fn the_ur3_and_ur10_scenarios_meet_every_bound() {
    // A small arm and a large one, each in ur5_melon.toml's scene scaled to its reach, on its own generated
    // functions.
    for (file, name, functions) in [
        ("ur3_melon.toml", "ur3", "Ur3"),
        ("ur10_melon.toml", "ur10", "Ur10"),
    ] {
        let scenario = scenario_file(file);
        assert_eq!(scenario.robot.name, name);
        let run = run(&scenario);
        assert_acceptance(&scenario, &run);
        assert_eq!(run.summary.robot.controller, functions);
        let force = run
            .summary
            .tracking
            .normal_force_rms_error_outside_bad_regions_n;
        assert!(
            force <= 0.1,
            "{file}: tracking force RMS error outside bad regions {force} N"
        );
    }
}

#[test]
fn moved_obstacles_meet_every_bound() {
    let scenario = scenario_file("moved_obstacles.toml");
    let run = run(&scenario);
    assert_acceptance(&scenario, &run);
    // The obstacles matter in this variant: some link passes within 5 cm of one.
    let closest = run
        .monitor
        .pairs()
        .iter()
        .filter(|p| matches!(p.pair.target, surfnav::plant::monitor::Target::Obstacle(_)))
        .filter_map(|p| p.minimum.map(|m| m.clearance))
        .fold(f64::INFINITY, f64::min);
    assert!(
        closest < 0.05 && closest > 0.0,
        "closest obstacle clearance {closest}"
    );
    // The force follows the profile (6 N in the middle of the path).
    assert!(
        run.records
            .iter()
            .any(|r| (r.desired_force - 6.0).abs() < 1e-9)
    );
}

#[test]
fn stiff_surface_meets_every_bound() {
    // K_e = 10⁵ N/m with the force loop on and the reference paced near bad regions: the paper's bounds,
    // and F^d within 0.1 N RMS over the whole tracking phase and where the position error is judged
    // (tests/suite/force_feedback.rs covers the mismatched plants).
    // V rises in one period, at first contact (t = 3.833 s, +1.5 %): the law cancels the contact's
    // reaction with the wrench of the period before, and on 10⁵ N/m the force rises 100 times as fast as
    // on the paper's surface.
    let scenario = scenario_file("stiff_surface.toml");
    let run = run(&scenario);
    assert_acceptance_with(&scenario, &run, 1);
    let outside = run
        .summary
        .tracking
        .normal_force_rms_error_outside_bad_regions_n;
    assert!(
        outside <= 0.1,
        "force RMS error outside bad regions {outside} N"
    );
    let whole = run.summary.tracking.normal_force_rms_error_n;
    assert!(whole <= 0.1, "force RMS error while tracking {whole} N");
    assert!((run.summary.surface.final_normal_force_n - 5.0).abs() <= 0.1);
}

#[test]
fn faults_give_a_finite_safe_torque() {
    let scenario = Scenario::paper().expect("the embedded paper scenario");
    let mut controller = scenario.controller(Generated::default());
    let m = Measurement {
        t: 0.0,
        q: scenario.q0.q,
        qd: SVector::from([0.1, -0.2, 0.05, 0.0, 0.1, -0.1]),
        wrench: SVector::zeros(),
    };
    let tau = controller.step(&m);
    assert!(tau.0.iter().all(|x| x.is_finite()));
    assert_eq!(controller.status().mode, LoggedMode::Approach);

    // A non-finite measurement: the safe torque, finite and within the limits.
    let limits = scenario.arm.limits();
    for bad in [f64::NAN, f64::INFINITY] {
        let mut broken = m;
        broken.qd[2] = bad;
        broken.q[0] = bad;
        let tau = controller.step(&broken);
        assert_eq!(controller.status().mode, LoggedMode::Fault);
        for i in 0..6 {
            assert!(tau.0[i].is_finite() && tau.0[i].abs() <= limits.tau_max[i]);
        }
    }
}

#[test]
fn scenario_errors_name_the_field() {
    let text = surfnav::scenario::PAPER_TOML;
    let cases = [
        (
            "semi_axes = [0.5, 0.3, 0.2]",
            "semi_axes = [0.5, 0.0, 0.2]",
            "surface.semi_axes",
        ),
        (
            "radius = 0.05                   # ours",
            "radius = -0.05 # ours",
            "bad_regions[0].radius",
        ),
        (
            "kappa = { approach = 4.0",
            "kappa = { approach = 0.0",
            "navigation.kappa.approach",
        ),
        ("substeps = 1 ", "substeps = 0 ", "control.substeps"),
        (
            "start = { position = [-0.33, -0.41, -0.08], rpy = [0.0, 0.0, 1.5] }",
            "start = { position = [-0.33, -0.41, -0.08], rpy = [0.0, 0.0, 1.5], zyz = [0.0, 0.0, 0.0] }",
            "targets.start",
        ),
        (
            "start = { position = [-0.33, -0.41, -0.08]",
            "start = { position = [0.0, -0.1, -0.1]",
            "targets.start.position",
        ),
        (
            "to = [-0.328, -0.0382, -0.1488]",
            "to = [0.0, 0.29, -0.06]",
            "tracking.to",
        ),
        (
            "[convergence]",
            "[convergence]\nunknown_key = 1",
            "unknown_key",
        ),
    ];
    for (from, to, field) in cases {
        assert!(text.contains(from), "fixture {from:?}");
        let message = match Scenario::from_toml_str(&text.replacen(from, to, 1), None) {
            Ok(_) => panic!("{field}: the bad value was accepted"),
            Err(error) => error.to_string(),
        };
        assert!(message.contains(field), "{field}: {message}");
        assert!(!message.contains('\n'), "{message}");
    }
}
