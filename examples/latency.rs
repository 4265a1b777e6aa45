//! The latency of one control step: 10⁶ timed [`Controller::step`](surfnav::control::Controller::step)s
//! per mode of the paper's scenario, on the generated functions and, with the feature `casadi-c`, on
//! CasADi's own C code; p50, p99, p99.9 and the maximum of each, as a Markdown table on stdout and as JSON
//! (`target/latency.json`, or `--out`).
//!
//! ```sh
//! cargo run --release --example latency [--features casadi-c] -- [--steps N] [--out FILE]
//! ```
//!
//! Each mode's controller is replayed on the run up to the mode and then steps through the run's own
//! measurements of that mode, round and round (`benches/support/replay.rs`), so every timed step is a real
//! period of the mode on a warm controller. Each step is timed alone with two `Instant::now()` calls; the
//! timer's own cost, measured the same way around nothing, is reported beside it and is included in every
//! figure (it is not subtracted: its own distribution has a tail too). So is a fixed workload as long as
//! the generated steps' median, the same arithmetic every call: the tail the machine alone (its interrupts,
//! the hypervisor, other processes) gives a task of that length, which a step's own tail is to be read
//! against.
//!
//! An example rather than a criterion bench: criterion reports means of batches, never the tail of single
//! calls, and a bench binary under `benches/` would be built and run by every `cargo bench`, for tens of
//! seconds.

#[path = "../benches/support/replay.rs"]
mod replay;

use std::hint::black_box;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::Parser;
use serde::Serialize;
use surfnav::control::ControlFunctions;
use surfnav::robot::generated::{Generated, NP, NQ};

use replay::{MODES, Recording, mode_name};

/// Times single control steps of the paper's scenario in each mode.
#[derive(Debug, Parser)]
#[command(about)]
struct Args {
    /// Control steps timed per mode and implementation.
    #[arg(long, default_value_t = 1_000_000, value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    steps: u64,
    /// The JSON file to write (default: latency.json in $CARGO_TARGET_DIR, or in the workspace's target/).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// Order statistics of one set of timings, ns (nearest rank).
#[derive(Debug, Clone, Copy, Serialize)]
struct Percentiles {
    p50_ns: u64,
    p99_ns: u64,
    p99_9_ns: u64,
    max_ns: u64,
    mean_ns: f64,
}

impl Percentiles {
    fn of(mut ns: Vec<u64>) -> Self {
        ns.sort_unstable();
        let rank = |p: f64| ns[((p * ns.len() as f64).ceil() as usize).clamp(1, ns.len()) - 1];
        Percentiles {
            p50_ns: rank(0.5),
            p99_ns: rank(0.99),
            p99_9_ns: rank(0.999),
            max_ns: ns[ns.len() - 1],
            mean_ns: ns.iter().sum::<u64>() as f64 / ns.len() as f64,
        }
    }

    /// p99.9 / p50: how far the tail reaches beyond the typical call.
    fn tail_ratio(&self) -> f64 {
        self.p99_9_ns as f64 / self.p50_ns as f64
    }
}

/// The timings of one mode on one implementation.
#[derive(Debug, Serialize)]
struct ModeLatency {
    mode: &'static str,
    implementation: &'static str,
    /// The distinct recorded periods the replay cycles through.
    periods: usize,
    steps: u64,
    #[serde(flatten)]
    percentiles: Percentiles,
}

/// What `--out` receives.
#[derive(Debug, Serialize)]
struct Report {
    scenario: String,
    steps_per_mode: u64,
    /// Two back-to-back `Instant::now()` calls around nothing, timed as the steps are.
    timer_overhead: Percentiles,
    /// The fixed workload of about the generated steps' median length, timed as the steps are.
    fixed_work: FixedWork,
    latencies: Vec<ModeLatency>,
}

/// The same arithmetic every call, `iterations` dependent multiply-adds long.
#[derive(Debug, Serialize)]
struct FixedWork {
    iterations: u32,
    #[serde(flatten)]
    percentiles: Percentiles,
}

/// A dependent chain of `iterations` multiply-adds: no branch on data, no memory traffic, so every call
/// does the same work and takes the same time but for what the machine adds.
fn fixed_work(iterations: u32) -> f64 {
    let mut x = black_box(1.0_f64);
    for _ in 0..black_box(iterations) {
        x = x * 0.999_999_9 + 1e-7;
    }
    x
}

/// The fixed workload sized to take `target_ns` (its median over a calibration run), then timed `steps`
/// times.
fn time_fixed_work(target_ns: u64, steps: u64) -> FixedWork {
    const CALIBRATION: u32 = 10_000;
    let p50 = Percentiles::of(time_each(2_000, || {
        black_box(fixed_work(CALIBRATION));
    }))
    .p50_ns;
    let iterations = (target_ns as f64 / p50.max(1) as f64 * f64::from(CALIBRATION)).round();
    let iterations = iterations.clamp(1.0, 1e8) as u32;
    FixedWork {
        iterations,
        percentiles: Percentiles::of(time_each(steps, || {
            black_box(fixed_work(iterations));
        })),
    }
}

/// `steps` timings of `f`, one call each, ns.
fn time_each(steps: u64, mut f: impl FnMut()) -> Vec<u64> {
    let mut ns = vec![0u64; steps as usize];
    for slot in &mut ns {
        let start = Instant::now();
        f();
        *slot = start.elapsed().as_nanos() as u64;
    }
    ns
}

fn time_modes<F: ControlFunctions<NQ, NP>>(
    recording: &Recording,
    implementation: &'static str,
    steps: u64,
    functions: impl Fn() -> Result<F>,
    into: &mut Vec<ModeLatency>,
) -> Result<()> {
    for mode in MODES {
        let context = || format!("{implementation}, mode {}", mode_name(mode));
        let mut replay = recording.replay(mode, functions()?).with_context(context)?;
        let periods = replay.check_cycle().with_context(context)?;
        let ns = time_each(steps, || {
            black_box(replay.step());
        });
        into.push(ModeLatency {
            mode: mode_name(mode),
            implementation,
            periods,
            steps,
            percentiles: Percentiles::of(ns),
        });
    }
    Ok(())
}

fn default_out() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(
            || Path::new(env!("CARGO_MANIFEST_DIR")).join("target"),
            PathBuf::from,
        )
        .join("latency.json")
}

/// The output file, opened before the timing starts (a bad `--out` fails at once) as a temporary file
/// beside its path, renamed onto the path once written: the path is never half-written.
#[derive(Debug)]
struct Output {
    path: PathBuf,
    tmp: PathBuf,
    file: std::fs::File,
}

impl Output {
    fn open(path: PathBuf) -> std::io::Result<Self> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        let mut tmp = path.clone().into_os_string();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        let file = std::fs::File::create(&tmp)?;
        Ok(Output { path, tmp, file })
    }

    fn commit(mut self, text: &str) -> std::io::Result<()> {
        self.file.write_all(text.as_bytes())?;
        self.file.sync_all()?;
        std::fs::rename(&self.tmp, &self.path)
    }
}

impl Drop for Output {
    /// A run that failed leaves no temporary file behind (after a commit there is none to remove).
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.tmp);
    }
}

fn markdown(report: &Report) -> String {
    let mut s = String::from(
        "| mode | implementation | periods | p50 (ns) | p99 (ns) | p99.9 (ns) | max (ns) | p99.9 / p50 |\n\
         |---|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for l in &report.latencies {
        let p = &l.percentiles;
        s += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} |\n",
            l.mode,
            l.implementation,
            l.periods,
            p.p50_ns,
            p.p99_ns,
            p.p99_9_ns,
            p.max_ns,
            p.tail_ratio()
        );
    }
    let t = &report.timer_overhead;
    s += &format!(
        "\n{} timed steps per row; the timer's own cost (two `Instant::now()`, included in every figure): \
         p50 {} ns, p99 {} ns, p99.9 {} ns, max {} ns.\n",
        report.steps_per_mode, t.p50_ns, t.p99_ns, t.p99_9_ns, t.max_ns
    );
    let w = &report.fixed_work.percentiles;
    s += &format!(
        "A fixed workload of {} multiply-adds, timed the same way: p50 {} ns, p99 {} ns, p99.9 {} ns, max {} ns \
         (p99.9 / p50 {:.2}).\n",
        report.fixed_work.iterations,
        w.p50_ns,
        w.p99_ns,
        w.p99_9_ns,
        w.max_ns,
        w.tail_ratio()
    );
    s
}

fn run(args: &Args, out: Output) -> Result<()> {
    let recording = Recording::paper()?;
    let timer_overhead = Percentiles::of(time_each(args.steps, || black_box(())));
    let mut latencies = Vec::new();
    time_modes(
        &recording,
        "generated",
        args.steps,
        || Ok(Generated::default()),
        &mut latencies,
    )?;
    #[cfg(feature = "casadi-c")]
    time_modes(
        &recording,
        "casadi_c",
        args.steps,
        || surfnav::robot::casadi::CasadiC::new().context("CasADi's C code"),
        &mut latencies,
    )?;
    // As long as the generated steps' median p50, so that its tail is that of a task of their length.
    let mut generated: Vec<u64> = latencies
        .iter()
        .filter(|l| l.implementation == "generated")
        .map(|l| l.percentiles.p50_ns)
        .collect();
    generated.sort_unstable();
    let fixed_work = time_fixed_work(generated[generated.len() / 2], args.steps);
    let report = Report {
        scenario: recording.scenario.name.clone(),
        steps_per_mode: args.steps,
        timer_overhead,
        fixed_work,
        latencies,
    };
    print!("{}", markdown(&report));
    let json = serde_json::to_string_pretty(&report)? + "\n";
    let path = out.path.clone();
    out.commit(&json)
        .with_context(|| format!("writing {}", path.display()))?;
    println!("\nwrote {}", path.display());
    Ok(())
}

fn main() -> ExitCode {
    let args = Args::parse();
    let path = args.out.clone().unwrap_or_else(default_out);
    // A bad --out is bad input (exit 2); a failure while timing is this program's (exit 1).
    let out = match Output::open(path.clone()) {
        Ok(out) => out,
        Err(e) => {
            eprintln!("error: --out {}: {e}", path.display());
            return ExitCode::from(2);
        }
    };
    match run(&args, out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
