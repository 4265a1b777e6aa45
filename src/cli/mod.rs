//! Subcommands of `surfnav`.

mod model;
mod replay;
mod run;
mod sweep;

pub(crate) use run::RunFailed;

use clap::{Parser, Subcommand};

/// Force control and motion on curved surfaces with navigation functions (see the README).
#[derive(Debug, Parser)]
#[command(name = "surfnav", version, about)]
pub(crate) struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario end to end (the paper's by default) and write its summary, log and figures.
    Run(run::RunArgs),
    /// Print the robot model of eq. (1) at one joint state: pose, Jacobian, B, C(q, q̇)q̇, g and τ.
    Model(model::ModelArgs),
    /// Make a run's replay.html again from its folder (log.csv and scene.json).
    Replay(replay::ReplayArgs),
    /// Run N random starts of a scenario in parallel: convergence rates, times, clearances, collisions.
    Sweep(sweep::SweepArgs),
}

pub(crate) fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Model(args) => model::run(&args),
        Command::Replay(args) => replay::run(&args),
        Command::Sweep(args) => sweep::run(&args),
    }
}
