//! The closed loop of one scenario: the [`Plant`] (the generated PUMA-560, RK4, the surface's spring), the
//! [`Controller`] at the scenario's control rate with its torque held over each period (zero-order hold),
//! and the [`CollisionMonitor`] at every physics step. It produces one [`LogRecord`] per control period, the
//! run's [`Summary`] and the [`WorldGeometry`](crate::log::WorldGeometry) (all in the world frame), and
//! measures its own wall time.
//!
//! - Physics step: the scenario's `control.substeps` RK4 steps per period. The paper's scenario uses one,
//!   a 1 ms step: the plant's test `one_substep_accuracy` measured 30 nm and 10 µN of error against eight
//!   substeps at K_e = 10³ N/m, a thousandth of the force tolerance (±0.1 N), at half the cost of two.
//! - The run ends when the task is done (tracking over plus its settle time; without tracking, mode B
//!   converged for its hold time), or when mode Φ or B has lasted longer than its phase limit.
//! - Cost (release build, measured on the paper's scenario): about 4 µs per 1 ms period, a real-time factor
//!   of 250: the controller 2.1 µs (the generated navigation function alone 1.3–2.0 µs, the dynamics and h
//!   0.3 µs), the plant 1.3 µs (four model evaluations, four exact contact distances and four 6×6 solves),
//!   the monitor 0.2 µs, the log and the summary the rest.
//! - Lyapunov check: a control period in mode Φ or B, not the first of its mode, counts as an increase when
//!   V rose by more than [`LYAPUNOV_TOLERANCE`]·max(1, V) from the previous period (see there). A period
//!   with a fault, or whose torque was shortened to tau_max, is not compared with the next: its torque was
//!   not the law's on a valid measurement (V̇ ≤ 0 holds only while the torque is within its limits); the
//!   sweeps count the saturated periods on their own.
//!
//! # Disturbances (`[disturbances]` of the scenario, [`Disturbances`])
//! - Noise is added to the plant's q, q̇ and wrench before the controller reads them, from a PCG-64 seeded
//!   with the scenario's seed: 18 standard normal draws per period, in the order q₁…q₆, q̇₁…q̇₆, f, m, drawn
//!   whatever the deviations, so that changing one signal's deviation leaves the others' noise as it was.
//! - A model error runs the plant on the hand-written model of the scaled robot
//!   ([`ModelError::plant_robot`]); the controller keeps the generated, nominal one.
//! - A fault active at a period's start (start ≤ t < start + duration) replaces a reading after the noise,
//!   withholds the wrench (the controller's [`Controller::step_without_wrench`]), or sets the plant's
//!   actuator limits for the period; the record and the summary's [`FaultSummary`] say what happened.
//! - The log and the summary are the plant's truth: its q, q̇, the torque it applied, the end-effector pose
//!   of its q (the controller's, from the measured q, only when the two are the same q) and its contact.
//!
//! Without disturbances the loop is the nominal one, bit for bit.

use std::time::Instant;

use nalgebra::{Matrix3, SVector, Vector3};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64;

use crate::arm::SerialArm;
use crate::control::{ControlFunctions, Controller, Events, Generated, Measurement};
use crate::log::{
    ApproachSummary, FaultSet, FaultSummary, LogRecord, LoggedMode, Summary, SurfaceSummary,
    TrackingSummary,
};
use crate::model::NQ;
use crate::monitor::{CollisionMonitor, MonitorError};
use crate::navigation::Mode;
use crate::plant::{
    GeneratedPuma560, PhysicsObserver, PhysicsSample, Plant, PlantConfig, PlantDynamics, PlantError,
};
use crate::robot::RobotError;
use crate::scenario::{
    Disturbances, FaultKind, ModelError, Noise, Scenario, Signal, angle_between, rpy_of,
};

/// The relative rise of V over one control period that counts as an increase in modes Φ and B.
///
/// In continuous time V̇ = −c‖q̇ − f‖² − K‖∇φ − F_T/K‖² + q̇·F_T/K ≤ 0 (`crate::control`,
/// "Dissipation"). The discrete loop differs from it by the zero-order hold of τ over a period and by the
/// plant's RK4 error, O(dt²) per period relative to the terms of V̇; near convergence, where V̇ → 0 with V,
/// they could make V rise by rounding-level amounts, and torque saturation could make it rise for real.
/// 10⁻⁹·max(1, V) is six orders of magnitude above the rounding of V (~10⁻¹⁵ relative) and far below any
/// rise a wrong law or a saturated torque produces (10⁻³–10⁻² per period, measured while tuning). In the
/// three scenarios of `scenarios/` V does not rise at all in any period of modes Φ and B.
pub const LYAPUNOV_TOLERANCE: f64 = 1e-9;

/// Why a run could not be made.
#[derive(Debug, thiserror::Error)]
pub enum SimulationError {
    /// The plant refused its configuration or diverged.
    #[error("plant: {0}")]
    Plant(#[from] PlantError),
    /// The collision monitor could not be built from the robot's spheres and the scene.
    #[error("collision monitor: {0}")]
    Monitor(#[from] MonitorError),
    /// The plant's model of a model error could not be built.
    #[error("plant model: {0}")]
    PlantModel(#[from] RobotError),
    /// The plant's contact of `[disturbances.contact]` could not be built.
    #[error("disturbances.contact: {0}")]
    Contact(String),
}

/// What a run produces.
#[derive(Debug, Clone)]
pub struct Run {
    /// One record per control period (world frame).
    pub records: Vec<LogRecord>,
    /// The figures of merit.
    pub summary: Summary,
    /// The scene in the world frame.
    pub world: crate::log::WorldGeometry,
    /// The controller's events (base-frame independent: times and counts).
    pub events: Events,
    /// The collision monitor at the end of the run (every pair's minimum).
    pub monitor: CollisionMonitor<NQ>,
}

/// Passes every physics step to the monitor and keeps the period's smallest clearance.
struct PeriodObserver<'a> {
    monitor: &'a mut CollisionMonitor<NQ>,
    minimum: f64,
}

impl PhysicsObserver<NQ> for PeriodObserver<'_> {
    fn observe<D: PlantDynamics<NQ>>(&mut self, sample: &PhysicsSample<'_, D, NQ>) {
        self.monitor.observe(sample);
        self.minimum = self.minimum.min(self.monitor.last_step_minimum());
    }
}

/// Running figures of the tracking phase.
#[derive(Debug, Default)]
struct TrackingFigures {
    periods: u64,
    squared_error: f64,
    squared_force_error: f64,
    /// Periods and the sum of squared force errors where the position error is judged too.
    periods_judged: u64,
    squared_force_error_judged: f64,
    max_error_judged: f64,
    min_region_clearance: f64,
    /// The last time the reference was within the exclusion margin of a bad region.
    last_near_region: Option<f64>,
}

pub use crate::scenario::PROGRESS_CAP;

/// The window over which progress is judged, s, and the fall of V over it that counts as progress
/// (relative to max(1, V)).
pub const PROGRESS_WINDOW: f64 = 1.0;
/// See [`PROGRESS_WINDOW`].
pub const PROGRESS_FALL: f64 = 1e-4;

/// Whether a mode still makes progress: V, sampled every [`PROGRESS_WINDOW`] of the mode's time, fell by
/// more than [`PROGRESS_FALL`]·max(1, V) over the last window (V is the mode's Lyapunov function, so it
/// falls while the arm moves towards the target and stays put at an equilibrium).
#[derive(Debug, Clone, Copy, Default)]
struct Progress {
    /// The mode's time and V at the start of the current window, and the fall over the last one.
    sample: Option<(f64, f64)>,
    fell: Option<f64>,
}

impl Progress {
    fn progressing(&mut self, in_mode: f64, v: f64) -> bool {
        if !v.is_finite() {
            return true;
        }
        match self.sample {
            None => self.sample = Some((in_mode, v)),
            Some((t0, v0)) if in_mode - t0 >= PROGRESS_WINDOW => {
                self.fell = Some((v0 - v) / v0.abs().max(1.0));
                self.sample = Some((in_mode, v));
            }
            Some(_) => {}
        }
        self.fell.is_none_or(|fell| fell > PROGRESS_FALL)
    }
}

/// Runs `scenario` to its end (module documentation), the controller on the generated functions.
pub fn run(scenario: &Scenario) -> Result<Run, SimulationError> {
    run_with(scenario, Generated)
}

/// Gaussian measurement noise (module documentation, "Disturbances").
struct NoiseSource {
    noise: Noise,
    rng: Pcg64,
}

impl NoiseSource {
    fn new(noise: Noise) -> Self {
        NoiseSource {
            noise,
            rng: Pcg64::seed_from_u64(noise.seed),
        }
    }

    fn draw(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    /// Adds one period's noise to `m`.
    fn apply(&mut self, m: &mut Measurement) {
        let n = self.noise;
        for i in 0..NQ {
            m.q[i] += n.q * self.draw();
        }
        for i in 0..NQ {
            m.qd[i] += n.qd * self.draw();
        }
        for k in 0..6 {
            m.wrench[k] += if k < 3 { n.force } else { n.moment } * self.draw();
        }
    }
}

/// What the faults active at time `t` do to the measurement `m`: whether the wrench is withheld, and the
/// actuator limits (None: no limit).
fn inject_faults(
    disturbances: &Disturbances,
    t: f64,
    m: &mut Measurement,
) -> (bool, Option<SVector<f64, NQ>>) {
    let mut dropout = false;
    let mut limits: Option<SVector<f64, NQ>> = None;
    for fault in disturbances.faults.iter().filter(|f| f.active(t)) {
        match fault.kind {
            FaultKind::Reading {
                signal,
                index,
                value,
            } => match signal {
                Signal::Q => m.q[index] = value,
                Signal::Qd => m.qd[index] = value,
                Signal::Wrench => m.wrench[index] = value,
            },
            FaultKind::WrenchDropout => dropout = true,
            FaultKind::TorqueLimit { joint, limit } => {
                let l = limits.get_or_insert_with(|| SVector::repeat(f64::INFINITY));
                l[joint] = l[joint].min(limit);
            }
        }
    }
    (dropout, limits)
}

/// Runs `scenario` to its end with the controller on `functions` (the hand-written reference, say, to
/// compare whole runs or time them).
pub fn run_with<F: ControlFunctions>(
    scenario: &Scenario,
    functions: F,
) -> Result<Run, SimulationError> {
    match &scenario.disturbances.model_error {
        None => run_on(scenario, functions, GeneratedPuma560),
        Some(error) => run_on(scenario, functions, plant_model(scenario, error)?),
    }
}

/// The plant's model under `error`: the hand-written arm of the scaled robot.
fn plant_model(scenario: &Scenario, error: &ModelError) -> Result<SerialArm<NQ>, RobotError> {
    SerialArm::new(&error.plant_robot(&scenario.robot))
}

/// The closed loop on the plant model `dynamics`.
fn run_on<F: ControlFunctions, D: PlantDynamics<NQ>>(
    scenario: &Scenario,
    functions: F,
    dynamics: D,
) -> Result<Run, SimulationError> {
    let dt = 1.0 / scenario.control.rate_hz;
    // The plant's contact: the scenario's spring, or `[disturbances.contact]`'s (the controller keeps K_e).
    let contact = scenario.disturbances.contact;
    let surface = match contact {
        Some(c) => scenario
            .surface
            .with_stiffness(c.stiffness_scale * scenario.surface.stiffness())
            .map_err(|error| SimulationError::Contact(error.to_string()))?,
        None => scenario.surface,
    };
    let config = PlantConfig {
        substeps: scenario.control.substeps,
        surface: Some(surface),
        contact_damping: contact.map_or(0.0, |c| c.damping),
        contact_friction: contact.map_or(0.0, |c| c.friction),
    };
    let mut plant = Plant::new(dynamics, scenario.q0.q, SVector::zeros(), config)?;
    let mut monitor = CollisionMonitor::<NQ>::new(
        &scenario.robot.spheres,
        &scenario.obstacles,
        &scenario.surface,
        &scenario.bad_regions,
    )?;
    plant.observe(&mut monitor);
    let mut controller = Controller::from_scenario_with(scenario, functions);
    let tracking = scenario.tracking.as_ref();
    let settle = tracking.map_or(0.0, |t| t.settle);
    let disturbances = &scenario.disturbances;
    let horizon = scenario.horizon();
    // Room for the longest run the phase limits allow, up to 2·10⁵ records (56 MB); a longer one grows.
    let mut records = Vec::with_capacity(((horizon / dt).ceil() as usize + 1).min(200_000));

    let r_d2_world = scenario.rotation_to_world(&scenario.surface_target.rotation);
    let mut end_of_surface = (f64::NAN, f64::NAN, f64::NAN);
    let mut figures = TrackingFigures {
        min_region_clearance: f64::INFINITY,
        ..TrackingFigures::default()
    };
    let mut lyapunov_increases = 0;
    let mut previous: Option<(Mode, f64, bool)> = None;
    let mut progress = Progress::default();
    let mut wrench = plant.measured_wrench();
    let mut noise = disturbances.noise.map(NoiseSource::new);
    let mut faults = FaultSummary::default();
    let mut in_fault = false;

    let started = Instant::now();
    loop {
        let t = plant.t();
        let (q, qd) = (*plant.q(), *plant.qd());
        let mut measurement = Measurement { t, q, qd, wrench };
        if let Some(noise) = &mut noise {
            noise.apply(&mut measurement);
        }
        let mut dropout = false;
        if !disturbances.faults.is_empty() {
            let (withheld, limits) = inject_faults(disturbances, t, &mut measurement);
            dropout = withheld;
            plant.set_actuator_limits(limits)?;
        }
        let normal_force = plant.contact().normal_force;
        let tau = if dropout {
            controller.step_without_wrench(&measurement)
        } else {
            controller.step(&measurement)
        };
        let status = *controller.status();
        // The plant's end-effector pose: the controller's when it measured the plant's very q.
        let (position_base, rotation_base): (Vector3<f64>, Matrix3<f64>) =
            if status.mode != LoggedMode::Fault && measurement.q == q {
                (status.position, status.rotation)
            } else {
                let pose = plant.dynamics().frames(&q).end_effector;
                (pose.translation.vector, *pose.rotation.matrix())
            };
        let mut observer = PeriodObserver {
            monitor: &mut monitor,
            minimum: f64::INFINITY,
        };
        wrench = plant.step_observed(&tau.0, dt, &mut observer)?;
        let period_minimum = observer.minimum;
        let mut period_faults = status.faults;
        let applied = if plant.clipped() {
            period_faults |= FaultSet::TORQUE_LIMIT;
            *plant.applied_torque()
        } else {
            tau.0
        };
        if !period_faults.is_empty() {
            faults.periods += 1;
            faults.kinds |= period_faults;
            faults.first_s.get_or_insert(t);
            if !in_fault {
                faults.episodes += 1;
            }
            if status.mode == LoggedMode::Fault {
                faults.safe_torque_periods += 1;
            }
        }
        in_fault = !period_faults.is_empty();

        // V must not rise within mode Φ or B (the first period of a mode starts a new V).
        let v = status.lyapunov;
        if status.mode == LoggedMode::Fault {
            previous = None;
        } else {
            // F_T switching on or off (the end effector crossing into or out of I′) changes the field, and
            // V with it, as a mode switch does: the paper's F_T is discontinuous there.
            if let Some((mode, v_before, dissipating)) = previous
                && mode == status.nav_mode
                && mode != Mode::Tracking
                && !status.switched
                && dissipating == status.dissipating
                && v - v_before > LYAPUNOV_TOLERANCE * v_before.max(1.0)
            {
                lyapunov_increases += 1;
            }
            previous = Some((status.nav_mode, v, status.dissipating));
        }
        if in_fault || status.saturated || status.adapted {
            // This period's torque was not the law's on a valid measurement, or was the law's shortened to
            // tau_max (V̇ ≤ 0 holds only while it is not): V may rise over it. The summary counts those
            // periods (`saturated_periods`). With force feedback, ε⊥ moved: V is another function now
            // (V̇ ≤ 0 holds for a frozen ε⊥).
            previous = None;
        }

        let position = scenario.point_to_world(&position_base);
        let rotation = scenario.rotation_to_world(&rotation_base);
        let reference = scenario.point_to_world(&status.reference);
        match status.mode {
            LoggedMode::Surface => {
                // p_d2 as the controller steered to it: the file's, moved along N by the force loop.
                end_of_surface = (
                    (position - reference).norm(),
                    angle_between(&rotation, &r_d2_world),
                    normal_force,
                );
            }
            LoggedMode::Tracking => {
                let error = (position - reference).norm();
                figures.periods += 1;
                figures.squared_error += error * error;
                let force_error = normal_force - status.desired_force;
                figures.squared_force_error += force_error * force_error;
                let margin = tracking.map_or(0.0, |tr| tr.exclusion_margin);
                if status.reference_bad_region_distance < margin {
                    figures.last_near_region = Some(t);
                }
                let rejoin = tracking.map_or(0.0, |tr| tr.rejoin);
                if figures
                    .last_near_region
                    .is_none_or(|last| t - last > rejoin)
                {
                    figures.max_error_judged = figures.max_error_judged.max(error);
                    figures.periods_judged += 1;
                    figures.squared_force_error_judged += force_error * force_error;
                }
                let clearance = scenario
                    .bad_regions
                    .iter()
                    .map(|b| (position_base - b.centre).norm() - b.radius)
                    .fold(f64::INFINITY, f64::min);
                figures.min_region_clearance = figures.min_region_clearance.min(clearance);
            }
            LoggedMode::Approach | LoggedMode::Fault => {}
        }
        records.push(LogRecord {
            t,
            mode: status.mode,
            q: q.into(),
            qd: qd.into(),
            tau: applied.into(),
            faults: period_faults,
            position: position.into(),
            rpy: rpy_of(&rotation),
            reference: reference.into(),
            reference_in_bad_region: status.reference_in_bad_region,
            normal_force,
            desired_force: status.desired_force,
            lyapunov: v,
            min_clearance: period_minimum,
        });

        let t = plant.t();
        let in_mode = controller.time_in_mode(t);
        if status.switched {
            progress = Progress::default();
        }
        let progressing = progress.progressing(in_mode, v);
        let limit = match controller.mode() {
            Mode::Approach => Some(scenario.control.approach_max),
            Mode::Surface => Some(scenario.control.surface_max),
            Mode::Tracking => None,
        };
        // A phase ends at its limit only once it has stopped making progress, and at PROGRESS_CAP times
        // the limit whatever it does.
        let timed_out = limit.is_some_and(|limit| {
            in_mode > PROGRESS_CAP * limit || (in_mode > limit && !progressing)
        });
        if controller.done(t, settle) || timed_out || t > horizon {
            break;
        }
    }
    let wall = started.elapsed().as_secs_f64();

    let events = *controller.events();
    let sim_time = plant.t();
    let (pair, minimum) = monitor
        .global_minimum()
        .map_or((String::from("none"), f64::INFINITY), |(pair, m)| {
            (pair.to_string(), m.clearance)
        });
    // Without tracking periods every tracking figure is NaN (no value), not 0.
    let per_period = |sum: f64| {
        if figures.periods > 0 {
            (sum / figures.periods as f64).sqrt()
        } else {
            f64::NAN
        }
    };
    let summary = Summary {
        approach: ApproachSummary {
            t_switch_s: events.first_switch,
            switches: events.switches,
        },
        surface: SurfaceSummary {
            t_converged_s: events.surface_converged,
            final_position_error_m: end_of_surface.0,
            final_orientation_error_rad: end_of_surface.1,
            final_normal_force_n: end_of_surface.2,
        },
        tracking: TrackingSummary {
            t_start_s: events.tracking_start,
            max_error_outside_bad_regions_m: if figures.periods > 0 {
                figures.max_error_judged
            } else {
                f64::NAN
            },
            rms_error_m: per_period(figures.squared_error),
            normal_force_rms_error_n: per_period(figures.squared_force_error),
            normal_force_rms_error_outside_bad_regions_n: if figures.periods_judged > 0 {
                (figures.squared_force_error_judged / figures.periods_judged as f64).sqrt()
            } else {
                f64::NAN
            },
            min_bad_region_clearance_m: if figures.periods > 0 {
                figures.min_region_clearance
            } else {
                f64::NAN
            },
        },
        min_clearance_m: minimum,
        min_clearance_pair: pair,
        collisions: monitor.collisions(),
        lyapunov_increases,
        lyapunov_tolerance: LYAPUNOV_TOLERANCE,
        faults,
        sim_time_s: sim_time,
        wall_time_s: wall,
        real_time_factor: sim_time / wall,
    };
    Ok(Run {
        records,
        summary,
        world: scenario.world.clone(),
        events,
        monitor,
    })
}
