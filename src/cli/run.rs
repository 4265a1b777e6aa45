//! `surfnav run`: a scenario end to end (the paper's by default): approach, force on the surface, motion to
//! a point, tracking; prints the summary and writes `summary.json`, `log.csv` and the figures.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use surfnav::report::{summary_table, write_report};
use surfnav::scenario::Scenario;
use surfnav::simulation;

#[derive(Debug, Args)]
pub(crate) struct RunArgs {
    /// Scenario file (TOML) [default: the paper's scenario, embedded in the binary].
    scenario: Option<PathBuf>,
    /// Folder for summary.json, log.csv and the figures [default: out/<scenario name>].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print the summary as JSON instead of a table.
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(args: &RunArgs) -> Result<()> {
    let scenario = match &args.scenario {
        Some(path) => Scenario::load(path)?,
        None => Scenario::paper().context("embedded paper scenario")?,
    };
    let result = simulation::run(&scenario)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    let written = write_report(&out, &result.records, &result.summary, &result.world)?;
    let mut stdout = std::io::stdout().lock();
    if args.json {
        writeln!(stdout, "{}", serde_json::to_string_pretty(&result.summary)?)?;
    } else {
        writeln!(stdout, "scenario {}", scenario.name)?;
        write!(stdout, "{}", summary_table(&result.summary))?;
        writeln!(stdout, "wrote {} files to {}", written.len(), out.display())?;
    }
    Ok(())
}
