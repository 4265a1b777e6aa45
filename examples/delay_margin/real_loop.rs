//! DELAY.md's last section: the acceptance set of issue 26 on the shipped scenarios, one run each and an
//! in-cell sweep of N starts each, with the real-loop controller of `tests/suite/real_loop.rs`.

use std::fmt::Write as _;
use std::path::Path;

use surfnav::scenario::Scenario;
use surfnav::simulation;
use surfnav::sweep::{self, Outcome, SweepOptions};

/// The scenarios of the acceptance, with their force RMS bounds (N).
const SCENARIOS: [(&str, f64); 3] = [
    ("paper.toml", 0.06),
    ("ur5_melon.toml", 0.06),
    ("stiff_surface.toml", 0.1),
];

/// The controller's keys: told 1 ms, the momentum observer, libfranka's rate limit, F^d fed forward.
const CONTROL: &str = "delay_s = 0.001\nobserver_gain = 30.0\ntorque_rate_limit_nm_s = 1000.0\n\
                       desired_force_feedforward = true\n";

/// The loop: 1 ms, damping 0.1 N·m·s/rad, Coulomb 2 % of tau_max, armature +20 %, 0.2 N of wrench noise.
const LOOP: &str = "\n[disturbances]\nmeasurement_delay_s = 0.001\n\
                    [disturbances.friction]\nviscous_nm_s_rad = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]\n\
                    coulomb_tau_max_fraction = 0.02\n\
                    [disturbances.model_error]\narmature_fraction = [0.2, 0.2, 0.2, 0.2, 0.2, 0.2]\n\
                    [disturbances.noise]\nseed = 1\nq_rad = 0.0\nqd_rad_s = 0.0\nforce_n = 0.2\nmoment_nm = 0.0\n\
                    [sensors]\nconvergence_filter_s = 0.05\n";

/// `scenarios/<name>` on the loop.
fn scenario(name: &str) -> Result<Scenario, String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let text = std::fs::read_to_string(dir.join(name)).map_err(|e| format!("{name}: {e}"))?;
    let marker = "[control]\n";
    if !text.contains(marker) || text.lines().any(|l| l.starts_with("[disturbances")) {
        return Err(format!(
            "{name}: expected a [control] section and no [disturbances]"
        ));
    }
    let mut text = text.replacen(marker, &format!("{marker}{CONTROL}"), 1);
    text.push_str(LOOP);
    Scenario::from_toml_str(&text, Some(&dir)).map_err(|e| format!("{name}: {e}"))
}

/// The section: a table of single runs, then one of sweeps of `n` starts (none for n = 0).
pub(crate) fn section(n: u64) -> Result<String, String> {
    let mut out = String::from(
        "\n## The issue's real loop on the shipped scenarios\n\n\
         1 ms measurement delay, joint damping 0.1 N·m·s/rad, Coulomb friction of 2 % of each joint's \
         tau_max, the plant's armature 20 % above the model's, 0.2 N of noise on each force component \
         (`tests/scenarios/noise/`'s wrench noise); the controller told 1 ms, with the momentum observer \
         (30/s), libfranka's torque-rate limit and F^d fed forward (`tests/suite/real_loop.rs`). \
         Bounds of the issue: tracking force RMS ≤ 0.06 N on 10³ N/m, ≤ 0.1 N on 10⁵ N/m.\n\n\
         | scenario | outcome | tracking force RMS (N) | bound (N) | smallest clearance (mm) | \
         torque-saturated periods | max torque rate (N·m/s) | bad-region entries | collision steps |\n\
         |---|---|---|---|---|---|---|---|---|\n",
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
