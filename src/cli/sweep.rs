//! `surfnav sweep`: N random starts of a scenario (the paper's by default) run in parallel, with a progress
//! bar; prints the convergence rates, time-to-converge percentiles, the smallest clearance, collisions,
//! the failure causes and the failing starts, and writes `summary.json`, `sweep.csv`, the histogram and the
//! figure of the starts by outcome. A start that cannot run (no acceptable q(0) or p_d2, or refused) is a
//! row of its own, not an error of the sweep.
//!
//! Exit codes: 0 when no start collided (failures to converge are results, listed, not errors); 1 when
//! some start collided (the claim of collision avoidance failed; everything is still written); 2 when the
//! sweep could not run (bad scenario or arguments).

//!
//! `surfnav sweep --shard K/M` (or the shard of a cluster's array job, from its environment: [`shard_of`])
//! runs only shard K's starts and writes their rows, `sweep.csv`, then `shard.json`; `surfnav sweep merge
//! DIR... --out DIR` writes from the M shards what the unsharded sweep writes (docs/cluster.md).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use surfnav::report::sweep::{write_shard_report, write_sweep_report};
use surfnav::scenario::{PAPER_TOML, Scenario};
use surfnav::sweep::{
    Shard, ShardManifest, SweepOptions, merge_shards, merged_report, sweep, sweep_shard,
};

#[derive(Debug, Args)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = "Exit status: 0 when no start collided (starts that fail to converge are listed, \
                        not errors), 1 when some start collided (everything is still written), 2 when the \
                        sweep could not run."
)]
pub(crate) struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    /// Scenario file (TOML) [default: the paper's scenario, embedded in the binary].
    scenario: Option<PathBuf>,
    /// Number of random starts N (at least 1).
    #[arg(long, required = true)]
    n: Option<u64>,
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
    /// Run only shard K of M (K = 0 … M−1): the contiguous block of starts ⌊K·N/M⌋ … ⌊(K+1)·N/M⌋ − 1,
    /// writing their rows (sweep.csv) and then shard.json, for `surfnav sweep merge`. Without it, the
    /// shard of a Slurm, Kubernetes or AWS Batch array job is read from the environment, when set.
    #[arg(long, value_name = "K/M", allow_hyphen_values = true)]
    shard: Option<String>,
    /// The number of shards M of a Kubernetes Indexed Job, whose JOB_COMPLETION_INDEX is K (with Slurm
    /// or AWS Batch, M comes from the environment; if given, it must agree).
    #[arg(long, value_name = "M")]
    shards: Option<u64>,
}

#[derive(Debug, Subcommand)]
enum SweepCommand {
    /// Merge the shards of one sweep (`surfnav sweep --shard K/M`) into what the unsharded sweep writes:
    /// summary.json (its wall time the sum of the shards'), sweep.csv and the figures.
    Merge(MergeArgs),
}

#[derive(Debug, Args)]
pub(crate) struct MergeArgs {
    /// The shards' folders, every shard K/M of the sweep once, in any order.
    #[arg(required = true, value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// Folder for summary.json, sweep.csv and the figures.
    #[arg(long)]
    out: PathBuf,
}

/// The value of the environment variable `name`, `None` if unset or empty.
fn env_var(env: &dyn Fn(&str) -> Option<String>, name: &str) -> Option<String> {
    env(name).filter(|v| !v.trim().is_empty())
}

/// The environment variable `name` as a number.
fn env_number(env: &dyn Fn(&str) -> Option<String>, name: &str) -> Result<Option<u64>> {
    env_var(env, name)
        .map(|v| {
            v.trim()
                .parse::<u64>()
                .map_err(|_| anyhow::anyhow!("{name}: expected a non-negative integer, got `{v}`"))
        })
        .transpose()
}

/// The shard to run and where it came from: `--shard K/M`, else SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN
/// of SLURM_ARRAY_TASK_COUNT, else JOB_COMPLETION_INDEX of `--shards M` (Kubernetes), else
/// AWS_BATCH_JOB_ARRAY_INDEX of AWS_BATCH_JOB_ARRAY_SIZE; `None`: the whole sweep.
fn shard_of(
    shard: Option<&str>,
    shards: Option<u64>,
    env: &dyn Fn(&str) -> Option<String>,
) -> Result<Option<(Shard, &'static str)>> {
    let agree = |found: Shard, from: &'static str| -> Result<Option<(Shard, &'static str)>> {
        match shards {
            Some(m) if m != found.count => {
                bail!("--shards: {m} shards given, but {from} gives shard {found}")
            }
            _ => Ok(Some((found, from))),
        }
    };
    if shards == Some(0) {
        bail!("--shards: the number of shards must be at least 1, got 0");
    }
    if let Some(text) = shard {
        let found: Shard = text.parse().map_err(|e| anyhow::anyhow!("--shard: {e}"))?;
        return agree(found, "--shard");
    }
    if let Some(id) = env_number(env, "SLURM_ARRAY_TASK_ID")? {
        let from = "SLURM_ARRAY_TASK_ID";
        let min = env_number(env, "SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let Some(count) = env_number(env, "SLURM_ARRAY_TASK_COUNT")? else {
            bail!(
                "{from} is set but SLURM_ARRAY_TASK_COUNT is not: cannot tell the number of shards"
            );
        };
        let Some(k) = id.checked_sub(min) else {
            bail!("{from}: {id} is below SLURM_ARRAY_TASK_MIN {min}");
        };
        let found = Shard::new(k, count).map_err(|e| {
            anyhow::anyhow!("{from}: {e} (an array with a step other than 1 cannot be sharded)")
        })?;
        return agree(found, from);
    }
    if let Some(k) = env_number(env, "JOB_COMPLETION_INDEX")? {
        let from = "JOB_COMPLETION_INDEX";
        let Some(m) = shards else {
            bail!(
                "{from} is set (a Kubernetes Indexed Job): give the number of shards with --shards M"
            );
        };
        let found = Shard::new(k, m).map_err(|e| anyhow::anyhow!("{from} with --shards: {e}"))?;
        return Ok(Some((found, from)));
    }
    if let Some(k) = env_number(env, "AWS_BATCH_JOB_ARRAY_INDEX")? {
        let from = "AWS_BATCH_JOB_ARRAY_INDEX";
        let Some(count) = env_number(env, "AWS_BATCH_JOB_ARRAY_SIZE")? else {
            bail!(
                "{from} is set but AWS_BATCH_JOB_ARRAY_SIZE is not: cannot tell the number of shards"
            );
        };
        let found = Shard::new(k, count).map_err(|e| anyhow::anyhow!("{from}: {e}"))?;
        return agree(found, from);
    }
    if shards.is_some() {
        bail!(
            "--shards: given without --shard or JOB_COMPLETION_INDEX: cannot tell which shard to run"
        );
    }
    Ok(None)
}

pub(crate) fn run(args: &SweepArgs) -> Result<()> {
    if let Some(SweepCommand::Merge(merge)) = &args.command {
        return run_merge(merge);
    }
    let Some(n) = args.n else {
        bail!("--n: the number of starts is required");
    };
    if n == 0 {
        bail!("--n: the number of starts must be at least 1, got 0");
    }
    if args.threads == Some(0) {
        bail!("--threads: must be at least 1, got 0");
    }
    let shard = shard_of(args.shard.as_deref(), args.shards, &|name| {
        std::env::var(name).ok()
    })?;
    let scenario = match &args.scenario {
        Some(path) => Scenario::load(path)?,
        None => Scenario::paper().context("embedded paper scenario")?,
    };
    let options = SweepOptions {
        n,
        seed: args.seed,
        random_targets: args.random_targets,
        in_target_cell: args.in_target_cell,
        threads: args.threads,
    };
    let starts = shard.map_or(n, |(s, _)| {
        let range = s.range(n);
        range.end - range.start
    });
    if let Some((s, from)) = shard {
        let range = s.range(n);
        eprintln!(
            "shard {s} (from {from}): starts {} … {} of {n}",
            range.start,
            range.end.saturating_sub(1)
        );
    }
    // Hidden by indicatif itself when stderr is not a terminal.
    let bar = ProgressBar::new(starts);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} starts, ETA {eta} {msg}",
        )
        .context("progress bar template")?
        .progress_chars("=> "),
    );
    let failures = std::sync::atomic::AtomicU64::new(0);
    let not_run = std::sync::atomic::AtomicU64::new(0);
    let progress = |result: &surfnav::sweep::StartResult| {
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
    };
    let report = match shard {
        Some((s, _)) => sweep_shard(&scenario, &options, s, &progress),
        None => sweep(&scenario, &options, &progress),
    };
    bar.finish_and_clear();
    let mut report = report?;
    report.scenario_file = args.scenario.as_ref().map(|p| p.display().to_string());

    let out = args.out.clone().unwrap_or_else(|| {
        let dir = PathBuf::from("out").join(format!("sweep-{}", scenario.name));
        match shard {
            Some((s, _)) => dir.join(format!("shard-{}-of-{}", s.index, s.count)),
            None => dir,
        }
    });
    let written = match shard {
        Some((s, _)) => {
            let (text, dir) = match &args.scenario {
                Some(path) => (
                    std::fs::read_to_string(path)
                        .with_context(|| format!("reading {}", path.display()))?,
                    Some(scenario_dir(path)?),
                ),
                None => (PAPER_TOML.to_owned(), None),
            };
            let manifest = ShardManifest::of(&report, s, &text, dir);
            write_shard_report(&out, &report, &manifest)?
        }
        None => write_sweep_report(&out, &report)?,
    };
    finish(&report, &written, &out)
}

/// The absolute folder of the scenario file `path` (relative robot files are read from it).
fn scenario_dir(path: &Path) -> Result<String> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let dir = std::fs::canonicalize(dir).with_context(|| format!("{}", dir.display()))?;
    Ok(dir.display().to_string())
}

/// `surfnav sweep merge`.
fn run_merge(args: &MergeArgs) -> Result<()> {
    let merged = merge_shards(&args.dirs)?;
    let report = merged_report(merged, &args.dirs)?;
    let written = write_sweep_report(&args.out, &report)?;
    finish(&report, &written, &args.out)
}

/// Prints the table and what was written; exits 1 when some start collided.
fn finish(report: &surfnav::sweep::SweepReport, written: &[PathBuf], out: &Path) -> Result<()> {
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
