//! The normal force against time on the paper's scenario at K_e = 10³, 10⁴ and 10⁵ N/m, with the force
//! loop (`force.feedback_gain`) on a plant as stiff as believed, 0.5× and 2× as stiff, and without the loop
//! on the 2× plant: the figure `force_stiffness` of the README (`make figures`).
//!
//! `cargo run --release --example force_stiffness -- [DIR]` writes `DIR/force_stiffness.png` and `.svg`
//! (default `out/force_stiffness`) and prints each run's figures.

#[path = "../tests/support/stiffness.rs"]
mod stiffness;

use std::path::PathBuf;
use std::process::ExitCode;

use surfnav::report::{ForcePanel, write_force_comparison};
use surfnav::simulation;
use surfnav::simulation::log::{LogRecord, LoggedMode};

/// The runs of one panel: each case's label and its records in contact.
type Group = Vec<(&'static str, Vec<LogRecord>)>;

/// The gains of `tests/force_feedback.rs` (mode B, tracking), 1/s.
const GAIN: (f64, f64) = (20.0, 100.0);
/// The reference's speed near bad regions of `tests/force_feedback.rs`.
const SPEED: f64 = 0.2;

fn main() -> ExitCode {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "out/force_stiffness".to_string()),
    );
    let cases = [
        ("loop, plant as believed", GAIN, ""),
        ("loop, plant 0.5× as stiff", GAIN, "stiffness_scale = 0.5"),
        ("loop, plant 2× as stiff", GAIN, "stiffness_scale = 2.0"),
        (
            "no loop, plant 2× as stiff",
            (0.0, 0.0),
            "stiffness_scale = 2.0",
        ),
    ];
    let mut runs: Vec<(String, Group)> = Vec::new();
    for (k_e, name) in [(1e3, "10³"), (1e4, "10⁴"), (1e5, "10⁵")] {
        let mut group: Group = Vec::new();
        for (label, gain, contact) in cases {
            let run = match simulation::run(&stiffness::variant(k_e, gain, SPEED, contact)) {
                Ok(run) => run,
                Err(e) => {
                    eprintln!("error: K_e {k_e:.0e} N/m, {label}: {e}");
                    return ExitCode::FAILURE;
                }
            };
            let s = &run.summary;
            let tracking = if s.tracking.t_start_s.is_some() {
                format!(
                    "tracking force RMS {:.3} N ({:.3} N outside bad regions)",
                    s.tracking.normal_force_rms_error_n,
                    s.tracking.normal_force_rms_error_outside_bad_regions_n
                )
            } else {
                "B did not converge, no tracking".to_string()
            };
            println!(
                "K_e {k_e:.0e} N/m, {label}: B {:.3} N, {tracking}",
                s.surface.final_normal_force_n
            );
            // In contact only: the approach's zero force would squash the axis.
            let contact: Vec<LogRecord> = run
                .records
                .into_iter()
                .filter(|r| matches!(r.mode, LoggedMode::Surface | LoggedMode::Tracking))
                .collect();
            group.push((label, contact));
        }
        // The run without the loop never converges in B and runs on to its phase's cap: drawn up to
        // where the runs with the loop end.
        let end = group
            .iter()
            .filter_map(|(_, r)| r.last().map(|r| r.t))
            .take(cases.len() - 1)
            .fold(0.0, f64::max);
        for (_, records) in &mut group {
            records.retain(|r| r.t <= end);
        }
        runs.push((
            format!("K_e = {name} N/m: normal force in modes B and tracking"),
            group,
        ));
    }
    let groups: Vec<ForcePanel<'_>> = runs
        .iter()
        .map(|(title, group)| ForcePanel {
            title,
            runs: group.iter().map(|(l, r)| (*l, r.as_slice())).collect(),
        })
        .collect();
    match write_force_comparison(&dir, "force_stiffness", &groups) {
        Ok(files) => {
            println!("wrote {} files to {}", files.len(), dir.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
