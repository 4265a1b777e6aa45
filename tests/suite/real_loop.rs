//! The acceptance runs of issue 26 on the own plant: the scenarios of `scenarios/` on a real arm's loop —
//! a measurement delay, joint damping 0.1 N·m·s/rad, Coulomb friction of 2 % of each joint's tau_max, the
//! plant's motor armature 20 % above the model's, and the noise of `tests/scenarios/noise/noise.toml` — with
//! the controller told the delay (`control.delay_s`). Each run must complete, never saturate the torque,
//! never change a joint's torque faster than 1000 N·m/s, never enter a bad region and touch nothing.
//!
//! Run with `--nocapture` to see each run's figures.

use surfnav::scenario::Scenario;
use surfnav::simulation::{self, Run};
use surfnav::sweep::Outcome;

use crate::support::real_loop_set::{self as set, WRENCH_NOISE, full_noise, real_loop, told};

/// `scenarios/<name>` on a real loop ([`set::variant`]).
fn variant(name: &str, control: &str, disturbances: &str) -> Scenario {
    set::variant(name, control, disturbances).unwrap_or_else(|e| panic!("{e}"))
}

fn run(scenario: &Scenario) -> Run {
    simulation::run(scenario).unwrap_or_else(|e| panic!("{}: {e}", scenario.name))
}

/// The issue's bounds on one run: completed, tracking force RMS within `force_rms` (N; ∞: not judged),
/// no saturated period, the torque rate within 1000 N·m/s, never inside a bad region, no collision.
fn assert_real_loop(label: &str, scenario: &Scenario, run: &Run, force_rms: f64) {
    let s = &run.summary;
    let l = &s.real_loop;
    let force = s.tracking.normal_force_rms_error_n;
    println!(
        "{label}: {}, force RMS {force:.4} N, clearance {:.3} mm, saturated {}, rate-limited {}, \
         max torque rate {:.0} N·m/s, bad-region entries {}, collisions {}, faults {}",
        Outcome::of(scenario, run),
        s.min_clearance_m * 1e3,
        l.saturated_periods,
        l.rate_limited_periods,
        l.max_torque_rate_nm_s,
        l.bad_region_entries,
        s.collisions,
        s.faults.periods,
    );
    assert_eq!(Outcome::of(scenario, run), Outcome::Completed, "{label}");
    assert_eq!(s.collisions, 0, "{label}: collisions");
    assert_eq!(l.bad_region_periods, 0, "{label}: inside a bad region");
    assert_eq!(l.saturated_periods, 0, "{label}: torque-saturated periods");
    // The rate of the applied torque, from the log's differences: rounding of τ ± 1 N·m per period only.
    assert!(
        l.max_torque_rate_nm_s <= 1000.0 * (1.0 + 1e-9),
        "{label}: torque rate {} N·m/s",
        l.max_torque_rate_nm_s
    );
    assert!(force <= force_rms, "{label}: tracking force RMS {force} N");
}

#[test]
fn paper_on_the_real_loop() {
    let scenario = variant("paper.toml", &told(1e-3, ""), &real_loop(1e-3, ""));
    assert_real_loop("paper, 1 ms", &scenario, &run(&scenario), 0.06);
}

#[test]
fn ur5_on_the_real_loop() {
    let scenario = variant("ur5_melon.toml", &told(1e-3, ""), &real_loop(1e-3, ""));
    assert_real_loop("ur5, 1 ms", &scenario, &run(&scenario), 0.06);
}

#[test]
fn stiff_surface_on_the_real_loop() {
    let scenario = variant("stiff_surface.toml", &told(1e-3, ""), &real_loop(1e-3, ""));
    assert_real_loop("stiff, 1 ms", &scenario, &run(&scenario), 0.1);
}

#[test]
fn two_milliseconds_told_one_stay_safe() {
    // The true delay twice what the controller was told: complete and safe (the force is not judged).
    for name in ["paper.toml", "ur5_melon.toml", "stiff_surface.toml"] {
        let scenario = variant(name, &told(1e-3, ""), &real_loop(2e-3, ""));
        let label = format!("{name}, 2 ms told 1");
        assert_real_loop(&label, &scenario, &run(&scenario), f64::INFINITY);
    }
}

#[test]
fn two_milliseconds_told_complete_and_stay_safe() {
    for name in ["paper.toml", "ur5_melon.toml", "stiff_surface.toml"] {
        let scenario = variant(name, &told(2e-3, ""), &real_loop(2e-3, ""));
        let label = format!("{name}, 2 ms");
        assert_real_loop(&label, &scenario, &run(&scenario), f64::INFINITY);
    }
}

#[test]
fn bursts_of_three_lost_readings_do_no_harm() {
    // A burst of 3 lost readings starts in about one period in 200: ~100 bursts over a run, in every phase.
    let lost = "[disturbances.lost_measurements]\nseed = 4\nprobability = 0.005\nburst = 3\n";
    for (name, bound) in [("paper.toml", 0.06), ("stiff_surface.toml", 0.1)] {
        let scenario = variant(name, &told(1e-3, ""), &real_loop(1e-3, lost));
        let run = run(&scenario);
        assert_eq!(
            run.summary.faults.periods, 0,
            "{name}: a lost reading is no fault"
        );
        let label = format!("{name}, 1 ms, lost bursts");
        assert_real_loop(&label, &scenario, &run, bound);
    }
}

#[test]
fn the_issues_set_with_the_wrench_noise() {
    // The acceptance set of issue 26: 1 ms, friction, the armature's error and the wrench noise. Before
    // the prediction took a force below a fifth of F^d for no contact, the sensor's noise in the air,
    // moved by K̂ = 10⁵ N/m over the delay, drove the stiff run's link 3 43 mm into the surface.
    let disturbances = format!("{}{WRENCH_NOISE}", real_loop(1e-3, ""));
    for (name, bound) in [
        ("paper.toml", 0.06),
        ("ur5_melon.toml", 0.06),
        ("stiff_surface.toml", 0.1),
    ] {
        let scenario = variant(name, &told(1e-3, ""), &disturbances);
        let label = format!("{name}, 1 ms, wrench noise");
        assert_real_loop(&label, &scenario, &run(&scenario), bound);
    }
}

#[test]
fn the_paper_with_the_whole_noise_completes_and_stays_safe() {
    // With the joints' noise as well (1 mrad: half a millimetre at the tool) the paper's task completes,
    // safe and unsaturated, through the state estimate (control.estimate_gain); its force RMS is not held
    // to the issue's bound, which asks for the wrench noise only.
    let disturbances = format!("{}{}", real_loop(1e-3, ""), full_noise());
    let scenario = variant(
        "paper.toml",
        &told(1e-3, "estimate_gain = 0.1"),
        &disturbances,
    );
    assert_real_loop("paper, 1 ms, all noise", &scenario, &run(&scenario), 0.1);
}

#[test]
fn the_torque_rate_limit_starts_from_the_holding_torque() {
    // Start 1:981 of the in-cell sweep on the issue's set begins 0.15 m above the surface. The rate
    // limit used to let the first command through whole (186 N·m on joint 2 against ~90 N·m of
    // gravity), then brake it at 1 N·m per period: joint 2 reached 2.7 rad/s and link 3 went 40 mm into
    // the surface. Started from gravity at the first reading, the torque ramps up and the run completes.
    let disturbances = format!("{}{WRENCH_NOISE}", real_loop(1e-3, ""));
    let scenario = variant("paper.toml", &told(1e-3, ""), &disturbances);
    let id = surfnav::sweep::StartId {
        seed: 1,
        index: 981,
    };
    let drawn = surfnav::sweep::draw_start(&scenario, id, false, true).expect("a runnable start");
    let run = run(&drawn.scenario);
    let s = &run.summary;
    // A sweep start, not the nominal task: the law may ask for more than tau_max (the rate-limited torque
    // the drives get stays within it), so saturation is not judged here.
    assert_eq!(Outcome::of(&drawn.scenario, &run), Outcome::Completed);
    assert_eq!((s.collisions, s.real_loop.bad_region_periods), (0, 0));
    assert!(s.real_loop.max_torque_rate_nm_s <= 1000.0 * (1.0 + 1e-9));
    let peak = run
        .records
        .iter()
        .take_while(|r| r.t < 1.0)
        .map(|r| r.qd[1].abs())
        .fold(0.0, f64::max);
    assert!(
        peak < 2.0,
        "joint 2 reached {peak} rad/s in the first second"
    );
}

#[test]
fn the_field_rises_from_rest_under_the_rate_limit() {
    // Start 1:254 of the UR5's in-cell sweep on the issue's set: the law's first torque (−59 N·m on
    // joint 2 against 1 N·m of gravity) reached through the rate limit only after 60 ms, and the lag grew
    // into a limit cycle: joint 3 passed its sensor range within 0.12 s, and the safe torque that followed
    // ended with link 3 114 mm inside the table. With the field raised from rest (START_RAMP_S) the run
    // completes with no fault, and no joint reaches its qd_max (the fastest moment is when the joints break
    // away from Coulomb friction and the observer's estimate of it lags).
    let disturbances = format!("{}{WRENCH_NOISE}", real_loop(1e-3, ""));
    let scenario = variant("ur5_melon.toml", &told(1e-3, ""), &disturbances);
    let id = surfnav::sweep::StartId {
        seed: 1,
        index: 254,
    };
    let drawn = surfnav::sweep::draw_start(&scenario, id, false, true).expect("a runnable start");
    let run = run(&drawn.scenario);
    let s = &run.summary;
    assert_eq!(Outcome::of(&drawn.scenario, &run), Outcome::Completed);
    assert_eq!((s.collisions, s.real_loop.bad_region_periods), (0, 0));
    assert_eq!(s.faults.periods, 0);
    let qd_max = drawn.scenario.arm.limits().qd_max;
    let peak = run
        .records
        .iter()
        .take_while(|r| r.t < 1.0)
        .flat_map(|r| (0..6).map(|i| r.qd[i].abs() / qd_max[i]))
        .fold(0.0, f64::max);
    assert!(
        peak < 1.0,
        "a joint reached {peak} of its qd_max in the first second"
    );
}
