//! Subcommands of `surfnav`.

mod model;
mod place;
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
    /// Report the part of the surface the arm can press on from its base (or from --base-position).
    Place(place::PlaceArgs),
    /// Make a run's replay.html again from its folder (log.csv and scene.json).
    Replay(replay::ReplayArgs),
    /// Run N random starts of a scenario in parallel: convergence rates, times, clearances, collisions.
    Sweep(sweep::SweepArgs),
}

pub(crate) fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => run::run(&args),
        Command::Model(args) => model::run(&args),
        Command::Place(args) => place::run(&args),
        Command::Replay(args) => replay::run(&args),
        Command::Sweep(args) => sweep::run(&args),
    }
}
