//! A workload to profile (`make profile`, `benches/profile.py`): control steps of one mode of the paper's
//! scenario replayed round and round (`benches/support/replay.rs`, as `examples/latency.rs` times them), or
//! whole simulated runs of it (plant, monitor and log included). It measures nothing itself: a sampling
//! profiler (`perf record`) attributes its time. With `SURFNAV_PERF_CTL` naming the control FIFO of a
//! `perf record -D -1 --control fifo:…` that started disabled, it enables the profiler once the setup
//! (recording the run to replay) is done, so that only the workload is sampled.
//!
//! ```sh
//! cargo run --release --example profile -- step tracking --steps 2000000
//! cargo run --release --example profile -- run --runs 20
//! ```

#[path = "../benches/support/replay.rs"]
mod replay;

use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use surfnav::robot::generated::Generated;
use surfnav::scenario::Scenario;
use surfnav::simulation;

use replay::{MODES, Recording, mode_name};

#[derive(Debug, Parser)]
#[command(
    about = "A workload to profile: control steps of one mode, or whole runs of the paper's scenario"
)]
struct Args {
    #[command(subcommand)]
    what: What,
}

#[derive(Debug, Subcommand)]
enum What {
    /// Control steps of one mode, replayed on the run's own measurements.
    Step {
        mode: ModeArg,
        /// Control steps.
        #[arg(long, default_value_t = 1_000_000, value_parser = clap::value_parser!(u64).range(1..=1_000_000_000))]
        steps: u64,
    },
    /// The cost of one f64 division, independent ones back to back (throughput), as JSON on stdout.
    Divide,
    /// Whole simulated runs of the paper's scenario.
    Run {
        /// Runs.
        #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=100_000))]
        runs: u64,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ModeArg {
    Approach,
    Surface,
    Tracking,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Tells a waiting `perf record` (`SURFNAV_PERF_CTL`, its control FIFO) to start sampling now.
fn enable_profiler() -> Result<()> {
    if let Some(fifo) = std::env::var_os("SURFNAV_PERF_CTL") {
        std::fs::write(&fifo, "enable\n").with_context(|| format!("{}", fifo.to_string_lossy()))?;
    }
    Ok(())
}

fn run(args: Args) -> Result<()> {
    match args.what {
        What::Step { mode, steps } => {
            let mode = MODES[mode as usize];
            let recording = Recording::paper()?;
            let mut replay = recording
                .replay(mode, Generated::default())
                .with_context(|| format!("mode {}", mode_name(mode)))?;
            replay.check_cycle()?;
            enable_profiler()?;
            for _ in 0..steps {
                black_box(replay.step());
            }
        }
        What::Divide => {
            // Eight independent chains of scalar divisions (each operand through `black_box`, so that
            // nothing packs them into vector divisions): the divider's throughput, as the generated code's
            // independent divisions see it, not one chain's latency.
            const N: usize = 50_000_000;
            let mut x = [1.0f64 + 1e-9; 8];
            let d = black_box(1.0 + 1e-12);
            let start = Instant::now();
            for _ in 0..N / 8 {
                for v in &mut x {
                    *v = black_box(*v) / d;
                }
            }
            let ns = start.elapsed().as_nanos() as f64 / N as f64;
            black_box(x);
            println!("{{\"ns_per_division\": {ns}}}");
        }
        What::Run { runs } => {
            let scenario = Scenario::paper().context("the paper's scenario")?;
            enable_profiler()?;
            for _ in 0..runs {
                black_box(simulation::run(&scenario).context("simulating the scenario")?);
            }
        }
    }
    Ok(())
}
