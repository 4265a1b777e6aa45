//! `surfnav run`: a scenario end to end (the paper's by default): approach, force on the surface, motion to
//! a point, tracking; prints the summary and writes `summary.json`, `log.csv`, the figures, `scene.json`
//! and the 3-D replay `replay.html`. Exit status 0 for a completed, collision-free run with no fault in
//! force at its end, 1 (with the reason in one line) for a run that collided, ended in a fault or did not
//! complete its task, 2 for bad input.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Args;
use nalgebra::SVector;
use surfnav::report::replay::{self, ReplayScene};
use surfnav::report::{summary_table, write_report};
use surfnav::robot::model::NQ;
use surfnav::scenario::Scenario;
use surfnav::simulation;
use surfnav::sweep::{Outcome, StartId, draw_start, failure};

#[derive(Debug, Args)]
pub(crate) struct RunArgs {
    /// Scenario file (TOML) [default: the paper's scenario, embedded in the binary].
    scenario: Option<PathBuf>,
    /// Folder for summary.json, log.csv, the figures and replay.html [default: out/<scenario name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Start from start K of the sweep with seed S (`surfnav sweep --seed S`), written S:K, instead of the
    /// scenario's p(0).
    #[arg(long, value_name = "S:K")]
    start_from_sweep: Option<String>,
    /// Start from these joint angles q(0), rad, written q1,…,q6, instead of the scenario's start (checked
    /// as a file's `targets.start.q` is).
    #[arg(
        long,
        value_name = "Q1,..,Q6",
        value_delimiter = ',',
        allow_hyphen_values = true,
        num_args = 1,
        conflicts_with = "start_from_sweep"
    )]
    start_q: Option<Vec<f64>>,
    /// With --start-from-sweep: that start's random surface target too (a sweep with --random-targets).
    #[arg(long, requires = "start_from_sweep")]
    random_targets: bool,
    /// With --start-from-sweep: a sweep with --in-target-cell.
    #[arg(long, requires = "start_from_sweep")]
    in_target_cell: bool,
    /// Do not write replay.html (scene.json is still written: `surfnav replay DIR` makes the page later).
    #[arg(long)]
    no_replay: bool,
}

pub(crate) fn run(args: &RunArgs) -> Result<()> {
    // Checked before the scenario is read: a malformed id is the first error, whatever the file.
    let start = args
        .start_from_sweep
        .as_deref()
        .map(|s| s.parse::<StartId>().context("--start-from-sweep"))
        .transpose()?;
    let start_q = args.start_q.as_deref().map(start_joints).transpose()?;
    let scenario = match &args.scenario {
        Some(path) => Scenario::load(path)?,
        None => Scenario::paper().context("embedded paper scenario")?,
    };
    let scenario = match (start, start_q) {
        (Some(id), _) => {
            draw_start(&scenario, id, args.random_targets, args.in_target_cell)?.scenario
        }
        (None, Some(q)) => scenario.with_start(q)?,
        (None, None) => scenario,
    };
    let result = simulation::run(&scenario)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let name = match start {
            Some(id) => format!("{}-start-{}-{}", scenario.name, id.seed, id.index),
            None => scenario.name.clone(),
        };
        PathBuf::from("out").join(name)
    });
    let mut written = write_report(&out, &result.records, &result.summary, &result.world)?;
    let scene = ReplayScene::of(&scenario, start.map(|id| id.to_string()));
    written.extend(replay::write(
        &out,
        &result.records,
        &scene,
        !args.no_replay,
    )?);
    let mut stdout = std::io::stdout().lock();
    if args.json {
        writeln!(stdout, "{}", serde_json::to_string_pretty(&result.summary)?)?;
    } else {
        writeln!(stdout, "scenario {}", scenario.name)?;
        if let Some(id) = start {
            writeln!(
                stdout,
                "sweep start {id}: q(0) = {:?} rad, outcome {}",
                scenario.q0.q.as_slice(),
                Outcome::of(&scenario, &result)
            )?;
        }
        write!(stdout, "{}", summary_table(&result.summary))?;
        writeln!(stdout, "wrote {} files to {}", written.len(), out.display())?;
    }
    match failure(&scenario, &result) {
        Some(reason) => Err(RunFailed(reason).into()),
        None => Ok(()),
    }
}

/// The joint angles of `--start-q`: exactly one per joint, each finite.
fn start_joints(q: &[f64]) -> Result<SVector<f64, NQ>> {
    if q.len() != NQ {
        bail!(
            "--start-q: give {NQ} joint angles q1,...,q{NQ} (rad), got {}",
            q.len()
        );
    }
    if let Some(i) = q.iter().position(|v| !v.is_finite()) {
        bail!("--start-q: q{} = {} is not finite", i + 1, q[i]);
    }
    Ok(SVector::from_column_slice(q))
}

/// A run that ran to its end without completing its task safely (`sweep::failure`): exit status 1, its
/// summary and files written all the same.
#[derive(Debug, thiserror::Error)]
#[error("the run failed: {0}")]
pub(crate) struct RunFailed(pub(crate) String);
