//! DELAY.md's last section: the acceptance set of issue 26 on the shipped scenarios, one run each and an
//! in-cell sweep of N starts each, with the real-loop controller of `tests/suite/real_loop.rs`.

use std::fmt::Write as _;

use surfnav::scenario::Scenario;
use surfnav::simulation;
use surfnav::sweep::{self, Outcome, SweepOptions};

/// The scenarios of the acceptance, with their force RMS bounds (N).
const SCENARIOS: [(&str, f64); 3] = [
    ("paper.toml", 0.06),
    ("ur5_melon.toml", 0.06),
    ("stiff_surface.toml", 0.1),
];

/// The loop and the controller's keys for it, as `tests/suite/real_loop.rs` has them.
#[path = "../../tests/suite/support/real_loop_set.rs"]
mod set;

/// `scenarios/<name>` on the loop: 1 ms, damping 0.1 N·m·s/rad, Coulomb 2 % of tau_max, armature
/// +20 %, 0.2 N of wrench noise; the controller told 1 ms.
fn scenario(name: &str) -> Result<Scenario, String> {
    let disturbances = format!("{}{}", set::real_loop(1e-3, ""), set::WRENCH_NOISE);
    set::variant(name, &set::told(1e-3, ""), &disturbances)
}

/// The section: a table of single runs, then one of sweeps of `n` starts (none for n = 0).
pub(crate) fn section(n: u64) -> Result<String, String> {
    let mut out = format!(
        "\n## The issue's real loop on the shipped scenarios\n\n\
         1 ms measurement delay, joint damping 0.1 N·m·s/rad, Coulomb friction of 2 % of each joint's \
         tau_max, the plant's armature 20 % above the model's, 0.2 N of noise on each force component \
         (`tests/scenarios/noise/`'s wrench noise); the controller told 1 ms, with the momentum observer \
         ({:.0}/s), libfranka's torque-rate limit and F^d fed forward (`tests/suite/real_loop.rs`). \
         Bounds of the issue: tracking force RMS ≤ 0.06 N on 10³ N/m, ≤ 0.1 N on 10⁵ N/m.\n\n\
         | scenario | outcome | tracking force RMS (N) | bound (N) | smallest clearance (mm) | \
         torque-saturated periods | max torque rate (N·m/s) | bad-region entries | collision steps |\n\
         |---|---|---|---|---|---|---|---|---|\n",
        set::observer_gain()
    );
    for (name, bound) in SCENARIOS {
        let scenario = scenario(name)?;
        let run = simulation::run(&scenario).map_err(|e| format!("{name}: {e}"))?;
        let s = &run.summary;
        let line = format!(
            "| `{name}` | {} | {:.3} | {bound} | {:.3} | {} | {:.0} | {} | {} |",
            Outcome::of(&scenario, &run),
            s.tracking.normal_force_rms_error_n,
            s.min_clearance_m * 1e3,
            s.real_loop.saturated_periods,
            s.real_loop.max_torque_rate_nm_s,
            s.real_loop.bad_region_entries,
            s.collisions,
        );
        println!("{line}");
        let _ = writeln!(out, "{line}");
    }
    if n == 0 {
        return Ok(out);
    }
    let _ = write!(
        out,
        "\nIn-cell sweeps on the same loop (`surfnav sweep … --n {n} --seed 1 --in-target-cell` draws these \
         starts; the issue asks ≥ 99 % completed, 0 collisions, 0 bad-region entries — a bad-region entry \
         counts as a collision):\n\n\
         | scenario | starts | completed | starts with a collision | smallest clearance (mm) | \
         starts with a saturated period | not completed, by cause |\n|---|---|---|---|---|---|---|\n"
    );
    for (name, _) in SCENARIOS {
        let scenario = scenario(name)?;
        let options = SweepOptions {
            n,
            seed: 1,
            random_targets: false,
            in_target_cell: true,
            threads: None,
        };
        let report =
            sweep::sweep(&scenario, &options, &|_| {}).map_err(|e| format!("{name}: {e}"))?;
        let results = &report.results;
        let completed = results
            .iter()
            .filter(|r| r.outcome == Outcome::Completed)
            .count();
        let collided = results.iter().filter(|r| r.collisions > 0).count();
        let saturated = results.iter().filter(|r| r.saturated_periods > 0).count();
        let clearance = results
            .iter()
            .filter(|r| r.outcome.ran())
            .map(|r| r.min_clearance_m)
            .fold(f64::INFINITY, f64::min);
        let mut causes = std::collections::BTreeMap::<&str, usize>::new();
        for r in results.iter().filter(|r| r.outcome != Outcome::Completed) {
            *causes
                .entry(r.cause.map_or(r.outcome.name(), |c| c.name()))
                .or_default() += 1;
        }
        let causes = if causes.is_empty() {
            "—".to_string()
        } else {
            causes
                .iter()
                .map(|(c, k)| format!("`{c}` {k}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let line = format!(
            "| `{name}` | {} | {:.1} % ({completed}) | {collided} | {:.3} | {saturated} | {causes} |",
            results.len(),
            100.0 * completed as f64 / results.len() as f64,
            clearance * 1e3,
        );
        println!("{line}");
        let _ = writeln!(out, "{line}");
    }
    Ok(out)
}
