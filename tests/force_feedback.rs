//! The force loop (`force.feedback_gain`, docs/navigation.md "Force feedback") on stiff and uncertain
//! surfaces: the paper's scenario with K_e = 10³, 10⁴ and 10⁵ N/m (p_d2 moved onto the new g′), each on the
//! nominal plant, on a plant 0.5× and 2× as stiff as the controller believes (`[disturbances.contact]
//! stiffness_scale`) and with Coulomb friction 0.3; and the paper's pure penetration control (gain 0),
//! which the loop must leave as it was.

#[path = "support/stiffness.rs"]
mod stiffness;

use stiffness::{variant, with_gain};
use surfnav::scenario::{PAPER_TOML, Scenario};
use surfnav::simulation;
use surfnav::simulation::log::Summary;

/// The loop's gains of the runs here, 1/s, in mode B and while tracking. The loop's rate is k_F times the
/// stiffness ratio: mode B at 50 oscillated on the 2× stiffer plant at 10³ N/m, and at 5 had not converged
/// on the 0.5× plant after 40 s; tracking at 200 oscillated on the 2× plants, at 20 left 0.7 N RMS at 10⁵.
const GAIN: (f64, f64) = (20.0, 100.0);
/// The reference's speed near bad regions (`tracking.slow_near_bad_regions`, within 5 cm of a ball), as a
/// fraction of its time law: at 1 (the paper's) the reference ran on through Og3 while the end effector
/// stopped at its ball, then chased it round at 20 cm/s, 0.32 N RMS on the 2× plant at 10⁵ N/m; at 0.3,
/// 0.098 N; at 0.2, 0.071 N; at 0.15, 0.059 N, the run 15 s longer.
const SPEED: f64 = 0.2;
/// The loop off: the paper's control.
const OFF: (f64, f64) = (0.0, 0.0);

fn summary(scenario: &Scenario) -> Summary {
    simulation::run(scenario)
        .unwrap_or_else(|e| panic!("{e}"))
        .summary
}

#[test]
fn the_force_holds_on_stiff_and_mismatched_surfaces() {
    let contacts = [
        "",
        "stiffness_scale = 0.5",
        "stiffness_scale = 2.0",
        "friction = 0.3",
    ];
    let mut table = Vec::new();
    for k_e in [1e3, 1e4, 1e5] {
        for contact in contacts {
            let s = summary(&variant(k_e, GAIN, SPEED, contact));
            let case = format!(
                "K_e {k_e:.0e} N/m, {}",
                if contact.is_empty() {
                    "nominal"
                } else {
                    contact
                }
            );
            table.push(format!(
                "{case}: B {:.3} N, tracking force RMS {:.3} N ({:.3} N outside bad regions), max error {:.2} mm",
                s.surface.final_normal_force_n,
                s.tracking.normal_force_rms_error_n,
                s.tracking.normal_force_rms_error_outside_bad_regions_n,
                1e3 * s.tracking.max_error_outside_bad_regions_m
            ));
            assert!(
                s.surface.t_converged_s.is_some(),
                "{case}: mode B did not converge"
            );
            assert!(
                (s.surface.final_normal_force_n - 5.0).abs() <= 0.1,
                "{case}: B's force {}",
                s.surface.final_normal_force_n
            );
            assert!(s.tracking.max_error_outside_bad_regions_m <= 0.01, "{case}");
            assert_eq!(s.collisions, 0, "{case}");
            // Over the whole phase, the detour round bad region Og3 included, and outside bad regions
            // (where the position error is judged).
            let outside = s.tracking.normal_force_rms_error_outside_bad_regions_n;
            assert!(
                outside <= 0.1,
                "{case}: tracking force RMS outside bad regions {outside}"
            );
            assert!(
                s.tracking.normal_force_rms_error_n <= 0.1,
                "{case}: tracking force RMS {}",
                s.tracking.normal_force_rms_error_n
            );
        }
    }
    println!("{}", table.join("\n"));
}

#[test]
fn the_stiffness_estimate_keeps_the_loop_stable_on_a_plant_four_times_as_stiff() {
    // At 4 × 10⁵ N/m a loop dividing by the believed K_e runs at 4 k_F = 400 1/s, past the position loop's
    // bandwidth: it oscillated (1.2 N RMS while tracking). Dividing by K̂ it runs at k_F.
    let s = summary(&variant(1e5, GAIN, SPEED, "stiffness_scale = 4.0"));
    assert!(
        (s.surface.final_normal_force_n - 5.0).abs() <= 0.1,
        "{}",
        s.surface.final_normal_force_n
    );
    assert!(
        s.tracking.normal_force_rms_error_n <= 0.2,
        "{}",
        s.tracking.normal_force_rms_error_n
    );
    assert_eq!(s.collisions, 0);
}

#[test]
fn without_the_loop_a_stiffer_surface_takes_the_force_with_it() {
    // The paper's control presses to ε⊥ = F^d/K_e: on a plant twice as stiff, twice the force.
    let s = summary(&variant(1e4, OFF, 1.0, "stiffness_scale = 2.0"));
    assert!(
        (s.surface.final_normal_force_n - 10.0).abs() < 0.5,
        "{}",
        s.surface.final_normal_force_n
    );
    assert!(s.surface.t_converged_s.is_none());
}

#[test]
fn gain_zero_is_the_papers_control_bit_for_bit() {
    let paper = Scenario::from_toml_str(PAPER_TOML, None).expect("paper");
    let off = variant(1e3, OFF, 1.0, "");
    let (a, b) = (
        simulation::run(&paper).unwrap(),
        simulation::run(&off).unwrap(),
    );
    assert_eq!(a.records.len(), b.records.len());
    assert!(
        a.records
            .iter()
            .zip(&b.records)
            .all(|(x, y)| x.q == y.q && x.tau == y.tau)
    );
    // A nominal plant under the loop: the same task, the force at least as close.
    let on = summary(&variant(1e3, GAIN, 1.0, ""));
    assert!(on.tracking.normal_force_rms_error_n <= a.summary.tracking.normal_force_rms_error_n);
}

/// RMS over the tracking phase of the commanded torque's change from one period to the next, N·m (all
/// joints): what chatter of the force loop would raise.
fn torque_change_rms(run: &simulation::Run) -> f64 {
    let tracking: Vec<_> = run
        .records
        .iter()
        .filter(|r| r.mode == surfnav::simulation::log::LoggedMode::Tracking)
        .collect();
    let sum: f64 = tracking
        .windows(2)
        .map(|w| {
            (0..6)
                .map(|i| (w[1].tau[i] - w[0].tau[i]).powi(2))
                .sum::<f64>()
        })
        .sum();
    (sum / (tracking.len() - 1) as f64).sqrt()
}

#[test]
fn under_wrench_noise_the_loop_does_not_chatter() {
    // The noise of tests/scenarios/noise/noise.toml (0.2 N on the wrench), with and without the loop.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/scenarios/noise/noise.toml"
    );
    let text = std::fs::read_to_string(path).expect("noise scenario");
    let with = |gain: (f64, f64)| {
        let text = with_gain(&text, gain);
        let scenario = Scenario::from_toml_str(&text, None).unwrap_or_else(|e| panic!("{e}"));
        simulation::run(&scenario).unwrap_or_else(|e| panic!("{e}"))
    };
    let (off, on) = (with(OFF), with(GAIN));
    let (d_off, d_on) = (torque_change_rms(&off), torque_change_rms(&on));
    let (f_off, f_on) = (
        off.summary.tracking.normal_force_rms_error_n,
        on.summary.tracking.normal_force_rms_error_n,
    );
    println!(
        "noise: torque change RMS {d_off:.4} N·m off, {d_on:.4} N·m on; force RMS error {f_off:.3} N off, \
         {f_on:.3} N on"
    );
    // The loop integrates the noise: 0.2 N moves ε⊥ by k_F·0.2 N/K_e·dt = 20 µm per period while tracking
    // (k_F = 100 1/s, K_e = 10³ N/m). The torque's change per period must stay that of the noise on q and q̇,
    // within 5 %.
    assert!(d_on <= 1.05 * d_off, "{d_on} vs {d_off}");
    assert!(f_on <= 0.1, "{f_on}");
}
