//! The paper's scenario recorded once and replayed, for the control-step benchmarks
//! (`benches/control_step.rs`) and the latency example (`examples/latency.rs`): both time
//! [`Controller::step`] on real measurements of one mode, on a controller that is in that mode.
//!
//! A [`Recording`] holds the measurement (t, q, q̇, F) of every control period of `simulation::run` on the
//! generated functions, with the mode and the torque the run logged. The run's records carry t, q and q̇
//! but not the wrench: F is the plant's measured wrench at the recorded state, a function of (q, q̇)
//! alone, rebuilt with [`Plant::set_state`]. [`Recording::record`] then replays a generated controller on
//! the whole recording and requires the run's torques bit for bit, so the replay is the run.
//!
//! A controller's state is a function of the measurements it was given and of what its functions
//! returned, so any implementation replayed on the recording up to the first period of a mode is in that
//! mode, with the run's events and timers ([`Recording::replay`]). The benchmarks then step it through the
//! rest of that mode's periods, round and round ([`ModeReplay::step`]): every step is a real period of the
//! mode. Wrapping round sends t back to the mode's start, which leaves the mode's state as the run had it
//! there (Φ switches on h alone, B's convergence timer restarts on the unconverged early periods, tracking
//! samples its reference at t − t_start), and [`ModeReplay::check_cycle`] checks it: a whole cycle stays in
//! the mode and reproduces the run's torques.

use std::ops::Range;

use anyhow::{Context, Result, bail, ensure};
use nalgebra::{SVector, Vector6};
use surfnav::control::{ControlFunctions, Torque};
use surfnav::navigation::Mode;
use surfnav::plant::GeneratedArm;
use surfnav::plant::{Plant, PlantConfig};
use surfnav::robot::generated::{Controller, Generated, Measurement, NP, NQ};
use surfnav::scenario::Scenario;
use surfnav::simulation;
use surfnav::simulation::log::LoggedMode;

/// The three modes, in the order a run visits them.
pub(crate) const MODES: [Mode; 3] = [Mode::Approach, Mode::Surface, Mode::Tracking];

/// A replayed torque may differ from the run's (generated) one by this much relative to max(1, |τ|):
/// the implementations evaluate the same expressions in another order, 10⁻¹³ apart (the cross-check
/// tests), and a controller that computed something else would miss by far more.
const TORQUE_TOLERANCE: f64 = 1e-7;

/// The short name of a mode in bench and table names (that of the run's log).
pub(crate) fn mode_name(mode: Mode) -> &'static str {
    logged(mode).name()
}

fn logged(mode: Mode) -> LoggedMode {
    match mode {
        Mode::Approach => LoggedMode::Approach,
        Mode::Surface => LoggedMode::Surface,
        Mode::Tracking => LoggedMode::Tracking,
    }
}

/// One control period of the run: what the controller measured, the mode it logged, the torque it chose.
#[derive(Debug, Clone, Copy)]
struct Period {
    measurement: Measurement,
    mode: LoggedMode,
    torque: Vector6<f64>,
}

/// Every control period of one run of a scenario on the generated functions.
#[derive(Debug)]
pub(crate) struct Recording {
    /// The scenario that was run.
    pub(crate) scenario: Scenario,
    periods: Vec<Period>,
}

impl Recording {
    /// The paper's scenario (§VI), recorded.
    pub(crate) fn paper() -> Result<Self> {
        Recording::record(Scenario::paper().context("the paper's scenario")?)
    }

    /// Runs `scenario` on the generated functions, rebuilds the wrench of every period, and checks that a
    /// generated controller replayed on the recording gives the run's torques bit for bit.
    pub(crate) fn record(scenario: Scenario) -> Result<Self> {
        let run = simulation::run(&scenario).context("simulating the scenario")?;
        let config = PlantConfig {
            substeps: scenario.control.substeps,
            surface: Some(scenario.surface),
            contact_damping: 0.0,
            contact_friction: 0.0,
        };
        let mut plant = Plant::new(GeneratedArm::new(), scenario.q0.q, SVector::zeros(), config)
            .context("the plant")?;
        let mut periods = Vec::with_capacity(run.records.len());
        for r in &run.records {
            let (q, qd) = (SVector::from(r.q), SVector::from(r.qd));
            plant
                .set_state(r.t, q, qd)
                .with_context(|| format!("the recorded state at t = {} s", r.t))?;
            periods.push(Period {
                measurement: Measurement {
                    t: r.t,
                    q,
                    qd,
                    wrench: plant.measured_wrench(),
                },
                mode: r.mode,
                torque: Vector6::from(r.tau),
            });
        }
        let recording = Recording { scenario, periods };
        let mut controller = recording.scenario.controller(Generated::default());
        for (i, p) in recording.periods.iter().enumerate() {
            let tau = controller.step(&p.measurement);
            ensure!(
                tau.0 == p.torque,
                "replaying period {i} (t = {} s) gives τ = {:?}, the run gave {:?}: the run's measurement \
                 is no longer (t, q, q̇, plant wrench), update benches/support/replay.rs",
                p.measurement.t,
                tau.0.as_slice(),
                p.torque.as_slice()
            );
        }
        Ok(recording)
    }

    /// The periods the run spent in `mode`: the first contiguous stretch of them.
    pub(crate) fn mode_periods(&self, mode: Mode) -> Result<Range<usize>> {
        let mode = logged(mode);
        let Some(start) = self.periods.iter().position(|p| p.mode == mode) else {
            bail!("the run never enters mode {}", mode.name());
        };
        let len = self.periods[start..]
            .iter()
            .take_while(|p| p.mode == mode)
            .count();
        Ok(start..start + len)
    }

    /// A controller on `functions` in `mode`: replayed on the recording up to and including the first
    /// period of `mode`, with the mode's other periods to step through.
    pub(crate) fn replay<F: ControlFunctions<NQ, NP>>(
        &self,
        mode: Mode,
        functions: F,
    ) -> Result<ModeReplay<'_, F>> {
        let range = self.mode_periods(mode)?;
        ensure!(
            range.len() >= 2,
            "the run spends {} period(s) in mode {}: nothing to replay",
            range.len(),
            mode_name(mode)
        );
        let mut controller = self.scenario.controller(functions);
        for p in &self.periods[..=range.start] {
            controller.step(&p.measurement);
        }
        ensure!(
            controller.mode() == mode,
            "replayed to t = {} s the controller is in mode {}, the run was in {}",
            self.periods[range.start].measurement.t,
            mode_name(controller.mode()),
            mode_name(mode)
        );
        Ok(ModeReplay {
            mode,
            controller,
            periods: &self.periods[range.start + 1..range.end],
            next: 0,
        })
    }
}

/// A controller in one mode and the run's periods of that mode, stepped through cyclically.
#[derive(Debug)]
pub(crate) struct ModeReplay<'a, F> {
    mode: Mode,
    controller: Controller<F>,
    periods: &'a [Period],
    next: usize,
}

impl<F: ControlFunctions<NQ, NP>> ModeReplay<'_, F> {
    /// One control period: [`Controller::step`] on the next recorded measurement of the mode.
    #[inline]
    pub(crate) fn step(&mut self) -> Torque<NQ> {
        let m = &self.periods[self.next].measurement;
        self.next += 1;
        if self.next == self.periods.len() {
            self.next = 0;
        }
        self.controller.step(std::hint::black_box(m))
    }

    /// Steps once through every period of the mode (also a warm-up), checking that each stays in the mode
    /// and gives the run's torque to [`TORQUE_TOLERANCE`]; the number of periods, those the replay cycles
    /// through.
    pub(crate) fn check_cycle(&mut self) -> Result<usize> {
        for _ in 0..self.periods.len() {
            let p = self.periods[self.next];
            let tau = self.step().0;
            let status = self.controller.status();
            ensure!(
                status.mode == logged(self.mode),
                "replaying t = {} s the controller logged mode {}, the run {}",
                p.measurement.t,
                status.mode.name(),
                mode_name(self.mode)
            );
            let worst = (tau - p.torque)
                .iter()
                .zip(p.torque.iter())
                .map(|(d, t)| d.abs() / t.abs().max(1.0))
                .fold(0.0, f64::max);
            ensure!(
                worst <= TORQUE_TOLERANCE,
                "replaying t = {} s in mode {} gives τ = {:?}, the run gave {:?}",
                p.measurement.t,
                mode_name(self.mode),
                tau.as_slice(),
                p.torque.as_slice()
            );
        }
        Ok(self.periods.len())
    }
}
