//! The whole control step, [`Controller::step`](surfnav::control::Controller::step) (measurement in,
//! torque out), in each mode of the paper's scenario, on the generated functions, the hand-written
//! nalgebra version and, with the feature `casadi-c`, CasADi's own C code, side by side; and the paper's
//! scenario end to end (`cargo bench --features casadi-c --bench control_step`).
//!
//! - `control_step_<mode>/<implementation>`: a controller already in the mode steps through the run's
//!   recorded measurements of that mode, one per iteration (`support/replay.rs`), so the time is the mean
//!   over the mode's real states: the same measurements for every implementation.
//! - `paper_scenario/<implementation>`: `simulation::run_with`, plant, collision monitor and log included;
//!   its throughput is the run's simulated time in µs, so `elements/s` ÷ 10⁶ is simulated s per wall s.

#[path = "support/replay.rs"]
mod replay;

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{
    BatchSize, BenchmarkGroup, Criterion, SamplingMode, Throughput, criterion_group, criterion_main,
};
use surfnav::control::ControlFunctions;
use surfnav::navigation::HandWritten;
use surfnav::robot::generated::{Generated, NP, NQ};
use surfnav::scenario::Scenario;
use surfnav::simulation;

use replay::{MODES, ModeReplay, Recording, mode_name};

fn hand_written(scenario: &Scenario) -> HandWritten {
    HandWritten::new(&scenario.robot, &scenario.scene).expect("hand-written functions of the scene")
}

#[cfg(feature = "casadi-c")]
fn casadi_c() -> surfnav::robot::casadi::CasadiC {
    surfnav::robot::casadi::CasadiC::new().expect("CasADi's C code with the generated signatures")
}

/// Benches `replay` as `name`, after one checked cycle through its periods (which also warms it up).
fn bench_replay<F: ControlFunctions<NQ, NP>>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    replay: anyhow::Result<ModeReplay<'_, F>>,
) {
    let mut replay = replay.unwrap_or_else(|e| panic!("{name}: {e:#}"));
    replay
        .check_cycle()
        .unwrap_or_else(|e| panic!("{name}: {e:#}"));
    group.bench_function(name, |b| b.iter(|| replay.step()));
}

fn control_step(c: &mut Criterion) {
    let recording = Recording::paper().unwrap_or_else(|e| panic!("{e:#}"));
    let scenario = &recording.scenario;
    for mode in MODES {
        let mut group = c.benchmark_group(format!("control_step_{}", mode_name(mode)));
        bench_replay(
            &mut group,
            "generated",
            recording.replay(mode, Generated::default()),
        );
        bench_replay(
            &mut group,
            "hand_written",
            recording.replay(mode, hand_written(scenario)),
        );
        #[cfg(feature = "casadi-c")]
        bench_replay(&mut group, "casadi_c", recording.replay(mode, casadi_c()));
        group.finish();
    }
}

/// Times whole runs of `scenario` on `functions` (fresh copies of `prototype`), with the run's simulated
/// time in µs as the throughput.
fn bench_run<F: ControlFunctions<NQ, NP> + Clone>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    scenario: &Scenario,
    prototype: F,
) {
    let run = simulation::run_with(scenario, prototype.clone()).expect("the paper's scenario runs");
    group.throughput(Throughput::Elements(
        (run.summary.sim_time_s * 1e6).round() as u64
    ));
    group.bench_function(name, |b| {
        b.iter_batched(
            || prototype.clone(),
            |functions| simulation::run_with(black_box(scenario), functions),
            BatchSize::PerIteration,
        )
    });
}

fn paper_scenario(c: &mut Criterion) {
    let scenario = Scenario::paper().expect("the paper's scenario");
    let mut group = c.benchmark_group("paper_scenario");
    // A run takes 0.1 s (generated) to seconds (hand-written): few samples of one or a few runs each.
    group.sampling_mode(SamplingMode::Flat);
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    bench_run(&mut group, "generated", &scenario, Generated::default());
    bench_run(
        &mut group,
        "hand_written",
        &scenario,
        hand_written(&scenario),
    );
    group.finish();
}

criterion_group!(benches, control_step, paper_scenario);
criterion_main!(benches);
