//! `surfnav sweep`: N random starts of a scenario (the paper's by default) run in parallel, with a progress
//! bar; prints the convergence rates, time-to-converge percentiles, the smallest clearance, collisions,
//! the failure causes and the failing starts, and writes `summary.json`, `sweep.csv`, the histogram and the
//! figure of the starts by outcome. A start that cannot run (no acceptable q(0) or p_d2, or refused) is a
//! row of its own, not an error of the sweep.
//!
//! Exit codes: 0 when no start collided (failures to converge are results, listed, not errors); 1 when
//! some start collided (the claim of collision avoidance failed; everything is still written); 2 when the
//! sweep could not run (bad scenario or arguments).

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use surfnav::report::sweep::write_sweep_report;
use surfnav::scenario::Scenario;
use surfnav::sweep::{SweepOptions, sweep};

#[derive(Debug, Args)]
#[command(
    after_help = "Exit status: 0 when no start collided (starts that fail to converge are listed, \
                        not errors), 1 when some start collided (everything is still written), 2 when the \
                        sweep could not run."
)]
pub(crate) struct SweepArgs {
    /// Scenario file (TOML) [default: the paper's scenario, embedded in the binary].
    scenario: Option<PathBuf>,
    /// Number of random starts N (at least 1).
    #[arg(long)]
    n: u64,
    /// Seed S: start K of the sweep is a function of (S, K) alone, rerun by `surfnav run
    /// --start-from-sweep S:K`.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Folder for summary.json, sweep.csv and the figures [default: out/sweep-<scenario name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also draw each start's surface target p_d2 on the surface, outside the bad regions.
    #[arg(long)]
    random_targets: bool,
    /// Draw only starts in the singularity cell of p_d2's branch: the part of the free space where the
    /// navigation function can converge (a start in another cell never reaches p_d2).
    #[arg(long)]
    in_target_cell: bool,
    /// Worker threads [default: one per core].
    #[arg(long)]
    threads: Option<usize>,
}

pub(crate) fn run(args: &SweepArgs) -> Result<()> {
    if args.n == 0 {
        bail!("--n: the number of starts must be at least 1, got 0");
    }
    if args.threads == Some(0) {
        bail!("--threads: must be at least 1, got 0");
    }
    let scenario = match &args.scenario {
        Some(path) => Scenario::load(path)?,
        None => Scenario::paper().context("embedded paper scenario")?,
    };
    let options = SweepOptions {
        n: args.n,
        seed: args.seed,
        random_targets: args.random_targets,
        in_target_cell: args.in_target_cell,
        threads: args.threads,
    };
    // Hidden by indicatif itself when stderr is not a terminal.
    let bar = ProgressBar::new(args.n);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} starts, ETA {eta} {msg}",
        )
        .context("progress bar template")?
        .progress_chars("=> "),
    );
    let failures = std::sync::atomic::AtomicU64::new(0);
    let not_run = std::sync::atomic::AtomicU64::new(0);
    let report = sweep(&scenario, &options, &|result| {
        use std::sync::atomic::Ordering::Relaxed;
        if result.failed() {
            failures.fetch_add(1, Relaxed);
        } else if !result.outcome.ran() {
            not_run.fetch_add(1, Relaxed);
        }
        let (f, r) = (failures.load(Relaxed), not_run.load(Relaxed));
        if f + r > 0 {
            bar.set_message(format!("({f} failed, {r} not run)"));
        }
        bar.inc(1);
    });
    bar.finish_and_clear();
    let mut report = report?;
    report.scenario_file = args.scenario.as_ref().map(|p| p.display().to_string());

    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("sweep-{}", scenario.name)));
    let written = write_sweep_report(&out, &report)?;
    let collided = report.stats().collided;
    {
        let mut stdout = std::io::stdout().lock();
        write!(stdout, "{}", report.table())?;
        writeln!(stdout, "wrote {} files to {}", written.len(), out.display())?;
        stdout.flush()?;
    }
    if !collided.is_empty() {
        eprintln!(
            "error: {} of {} starts collided: {}",
            collided.len(),
            report.results.len(),
            collided.join(" ")
        );
        std::process::exit(1);
    }
    Ok(())
}
