//! Measurement noise and model error on the paper's scenario (issue 6, item 3), from the scenario files of
//! `tests/scenarios/noise/`: how far the acceptance numbers move, with margin over what was measured, and
//! that the disturbances' machinery changes nothing when it has nothing to do.
//!
//! Measured (release build; the paper's run: final position error 0.90 mm, orientation 0.0008 rad, force
//! 5.027 N, tracking max error 7.01 mm, RMS 10.70 mm, force RMS 0.047 N, min clearance 1.17 mm):
//! - noise of 1 mrad, 10 mrad/s and 0.2 N (seeds 1–10, with the 0.05 s convergence filter): final position
//!   0.44–0.90 mm, orientation ≤ 0.0015 rad, force 4.93–5.08 N; tracking max 7.23–7.42 mm, RMS
//!   10.80–10.87 mm, force RMS 0.073–0.082 N; min clearance 1.30–1.76 mm; no collision. In 3 of the 10 runs
//!   one to three periods near bad region Og3 (1.3 mm away) read the end effector inside it, where φ is not
//!   defined: the safe torque for those periods ([`FaultSet::NAVIGATION`]).
//! - every link ±10 % (loosened convergence, see the files): mode B settles 7.5–8.2 mm from p_d2 and 0.64 N
//!   off F^d; tracking max 7.5–8.2 mm (the offset it starts from), RMS 10.82–10.85 mm, force RMS
//!   0.13–0.16 N; with the paper's bounds mode B never converges (7.9–8.3 mm, 4.35–5.62 N after 40 s).
//! - links alternately ±10 % (either way round) with noise: mode B 1.8–2.4 mm from p_d2; tracking max
//!   7.24 mm, RMS 10.83–10.84 mm, force RMS 0.071–0.077 N, min clearance 1.46–1.65 mm.
//!
//! Under noise V rises in thousands of periods (it is computed from the noisy measurement), and under some
//! model errors (every link 10 % lighter: 678–7425 periods; every link heavier: none): no bound on it is
//! asserted here.

use surfnav::scenario::{PAPER_TOML, Scenario};
use surfnav::simulation::log::{FaultSet, LoggedMode, Summary};
use surfnav::simulation::{self, Run};

fn load(name: &str) -> Scenario {
    let path = format!(
        "{}/tests/scenarios/noise/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(scenario: &Scenario) -> Run {
    let run = simulation::run(scenario).unwrap_or_else(|e| panic!("{}: {e}", scenario.name));
    println!("{}: {:#?}", scenario.name, run.summary);
    run
}

/// The summary without its wall-clock figures, which no two runs share.
fn timeless(summary: &Summary) -> Summary {
    Summary {
        wall_time_s: 0.0,
        real_time_factor: 0.0,
        ..summary.clone()
    }
}

/// Bounds on one run's acceptance numbers.
#[derive(Debug)]
struct Bounds {
    /// ‖p − p_d2‖ at the end of mode B, m.
    position: f64,
    /// |force − F^d| at the end of mode B, N.
    force: f64,
    /// Tracking: max error outside the bad regions, RMS error (m), normal force RMS error (N).
    tracking_max: f64,
    tracking_rms: f64,
    force_rms: f64,
    /// Smallest clearance of any pair, m.
    clearance: f64,
}

fn assert_within(run: &Run, name: &str, b: &Bounds) {
    let s = &run.summary;
    assert!(
        s.surface.t_converged_s.is_some(),
        "{name}: mode B did not converge"
    );
    assert!(
        s.tracking.t_start_s.is_some(),
        "{name}: tracking never started"
    );
    let checks = [
        (
            "final position error",
            s.surface.final_position_error_m,
            b.position,
        ),
        (
            "final force error",
            (s.surface.final_normal_force_n - 5.0).abs(),
            b.force,
        ),
        (
            "final orientation error",
            s.surface.final_orientation_error_rad,
            0.01,
        ),
        (
            "tracking max error",
            s.tracking.max_error_outside_bad_regions_m,
            b.tracking_max,
        ),
        ("tracking RMS error", s.tracking.rms_error_m, b.tracking_rms),
        (
            "force RMS error",
            s.tracking.normal_force_rms_error_n,
            b.force_rms,
        ),
    ];
    for (what, value, bound) in checks {
        assert!(value <= bound, "{name}: {what} {value} above {bound}");
    }
    assert!(
        s.min_clearance_m >= b.clearance,
        "{name}: min clearance {}",
        s.min_clearance_m
    );
    assert_eq!(s.collisions, 0, "{name}: collisions");
    // The whole trajectory ran.
    let tracking = run
        .records
        .iter()
        .filter(|r| r.mode == LoggedMode::Tracking)
        .count() as f64;
    assert!(
        tracking / 1000.0 >= 20.0,
        "{name}: {tracking} tracking periods"
    );
    // No fault but the navigation function's domain, which noise can cross near a bad region.
    assert!(
        FaultSet::NAVIGATION.contains(s.faults.kinds) && s.faults.safe_torque_periods <= 10,
        "{name}: {:?}",
        s.faults
    );
    assert!(
        run.records
            .iter()
            .all(|r| r.tau.iter().all(|x| x.is_finite()))
    );
}

#[test]
fn zero_noise_and_a_fault_that_never_starts_are_the_paper_run_bit_for_bit() {
    let paper = run(&Scenario::paper().unwrap());
    let zero = load("zero_noise");
    assert!(zero.disturbances.noise.is_some());
    let zero = run(&zero);
    assert_eq!(zero.records, paper.records);
    assert_eq!(timeless(&zero.summary), timeless(&paper.summary));

    let late = format!(
        "{PAPER_TOML}\n[[disturbances.faults]]\nkind = \"torque-limit\"\n\
         start_s = 1000.0\nduration_s = 1.0\njoint = 2\ntau_max_nm = 1.0\n"
    );
    let late = Scenario::from_toml_str(&late, None).unwrap();
    let late = simulation::run(&late).unwrap();
    assert_eq!(late.records, paper.records);
    assert_eq!(timeless(&late.summary), timeless(&paper.summary));
}

#[test]
fn zero_model_error_plant_equals_the_generated_plant() {
    // The hand-written model (CRBA, RNEA, its own kinematics) against the generated one, through the whole
    // closed loop: they differ by rounding, which the loop may amplify but must not let grow (measured:
    // 1.2e-14 rad at most, every period in the same mode).
    let paper = run(&Scenario::paper().unwrap());
    let hand = load("zero_model_error");
    assert_eq!(
        hand.disturbances.model_error.unwrap().mass_fraction,
        [0.0; 6]
    );
    let hand = run(&hand);
    let (a, b) = (&paper.summary, &hand.summary);
    let close = |x: Option<f64>, y: Option<f64>| (x.unwrap() - y.unwrap()).abs() <= 2e-3;
    assert!(
        close(a.approach.t_switch_s, b.approach.t_switch_s),
        "{a:?}\n{b:?}"
    );
    assert!(
        close(a.surface.t_converged_s, b.surface.t_converged_s),
        "{a:?}\n{b:?}"
    );
    assert!(
        close(a.tracking.t_start_s, b.tracking.t_start_s),
        "{a:?}\n{b:?}"
    );
    assert_eq!(a.approach.switches, b.approach.switches);
    assert_eq!(b.collisions, 0);
    assert_eq!(b.lyapunov_increases, 0);
    for (x, y, tolerance) in [
        (
            a.surface.final_position_error_m,
            b.surface.final_position_error_m,
            1e-7,
        ),
        (
            a.surface.final_normal_force_n,
            b.surface.final_normal_force_n,
            1e-5,
        ),
        (
            a.tracking.max_error_outside_bad_regions_m,
            b.tracking.max_error_outside_bad_regions_m,
            1e-7,
        ),
        (a.tracking.rms_error_m, b.tracking.rms_error_m, 1e-7),
        (
            a.tracking.normal_force_rms_error_n,
            b.tracking.normal_force_rms_error_n,
            1e-5,
        ),
        (a.min_clearance_m, b.min_clearance_m, 1e-7),
    ] {
        assert!((x - y).abs() <= tolerance, "{x} vs {y}\n{a:#?}\n{b:#?}");
    }
    // Period by period, over the periods both runs have: the same mode (but for the few around a switch
    // the two runs make a period apart) and the same joint angles to well below a micro-radian.
    let n = paper.records.len().min(hand.records.len());
    let mut worst: f64 = 0.0;
    let mut other_mode = 0;
    for (p, h) in paper.records[..n].iter().zip(&hand.records[..n]) {
        assert_eq!(p.t, h.t);
        other_mode += usize::from(p.mode != h.mode);
        for i in 0..6 {
            worst = worst.max((p.q[i] - h.q[i]).abs());
        }
    }
    println!("joint angles within {worst:e} rad; {other_mode} periods in another mode");
    assert!(worst <= 1e-9, "joint angles {worst} rad apart");
    assert!(other_mode <= 2, "{other_mode} periods in another mode");
}

#[test]
fn noise_is_seeded() {
    let scenario = load("noise");
    let a = simulation::run(&scenario).unwrap();
    let b = simulation::run(&scenario).unwrap();
    assert_eq!(a.records, b.records);
    let mut other = scenario.clone();
    if let Some(noise) = &mut other.disturbances.noise {
        noise.seed += 1;
    }
    let c = simulation::run(&other).unwrap();
    let n = a.records.len().min(c.records.len());
    assert!(
        a.records[..n]
            .iter()
            .zip(&c.records[..n])
            .any(|(x, y)| x.q != y.q)
    );
    // Noise moved the arm, and the log keeps the plant's state, not the measured one: its q and q̇ agree as
    // a trajectory's do, (q_{k+1} − q_k)/dt = (q̇_k + q̇_{k+1})/2 up to the trapezoid rule's error, where a
    // noisy q would be 1.4 rad/s off (1 mrad over 1 ms, √2 for the difference).
    let paper = simulation::run(&Scenario::paper().unwrap()).unwrap();
    assert!(
        a.records
            .iter()
            .zip(&paper.records)
            .any(|(x, y)| x.q != y.q)
    );
    let dt = 1.0 / scenario.control.rate_hz;
    let worst = a
        .records
        .windows(2)
        .flat_map(|w| {
            (0..6).map(move |i| {
                ((w[1].q[i] - w[0].q[i]) / dt - 0.5 * (w[0].qd[i] + w[1].qd[i])).abs()
            })
        })
        .fold(0.0, f64::max);
    println!("logged q and q̇ agree to {worst:e} rad/s");
    assert!(
        worst <= 0.01,
        "the logged q and q̇ disagree by {worst} rad/s"
    );
}

#[test]
fn noise_moves_the_acceptance_numbers_within_bounds() {
    let scenario = load("noise");
    let run = run(&scenario);
    assert_within(
        &run,
        &scenario.name,
        &Bounds {
            position: 1e-3,
            force: 0.1,
            tracking_max: 8e-3,
            tracking_rms: 11.5e-3,
            force_rms: 0.12,
            clearance: 0.5e-3,
        },
    );
}

#[test]
fn a_ten_percent_mass_error_leaves_mode_b_at_a_static_offset() {
    let scenario = load("mass_paper_bounds");
    let run = run(&scenario);
    let s = &run.summary;
    // The paper's 1 mm and 0.05 N are never met: the run stops at mode B's time limit ...
    assert_eq!(s.surface.t_converged_s, None);
    assert_eq!(s.tracking.t_start_s, None);
    let limit = s.approach.t_switch_s.unwrap() + scenario.control.surface_max;
    assert!(
        (s.sim_time_s - limit).abs() <= 2e-3,
        "{} vs {limit}",
        s.sim_time_s
    );
    // ... with the end effector at rest a few millimetres from p_d2, pressing within 1 N of F^d, and safe.
    assert!(
        s.surface.final_position_error_m > 1e-3 && s.surface.final_position_error_m < 10e-3,
        "{}",
        s.surface.final_position_error_m
    );
    assert!((s.surface.final_normal_force_n - 5.0).abs() < 1.0);
    assert!(s.surface.final_orientation_error_rad <= 0.01);
    let last = run.records.last().unwrap();
    assert!(last.qd.iter().all(|x| x.abs() < 1e-3), "{:?}", last.qd);
    assert_eq!(s.collisions, 0);
    assert_eq!(s.lyapunov_increases, 0);
}

#[test]
fn ten_percent_heavier_or_lighter_links_keep_tracking_within_bounds() {
    for name in ["mass_plus_10", "mass_minus_10"] {
        let scenario = load(name);
        let run = run(&scenario);
        assert_within(
            &run,
            name,
            &Bounds {
                position: 9.5e-3,
                force: 0.8,
                tracking_max: 9.5e-3,
                tracking_rms: 11.5e-3,
                force_rms: 0.25,
                clearance: 0.5e-3,
            },
        );
        // The offset is the model error's, not a slow convergence: mode B held it for 2 s, beyond twice
        // the paper's 1 mm bound (the joint term of γ_B stiffens the field, which shrinks the offset).
        assert!(run.summary.surface.final_position_error_m > 2e-3);
    }
}

#[test]
fn noise_and_model_error_together() {
    let scenario = load("noise_and_mass");
    let run = run(&scenario);
    assert_within(
        &run,
        &scenario.name,
        &Bounds {
            position: 9.5e-3,
            force: 0.8,
            tracking_max: 8.5e-3,
            tracking_rms: 11.5e-3,
            force_rms: 0.15,
            clearance: 0.5e-3,
        },
    );
}
