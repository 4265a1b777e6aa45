//! The closed loop of one scenario: the [`Plant`] (the generated PUMA-560, RK4, the surface's spring), the
//! [`Controller`] at the scenario's control rate with its torque held over each period (zero-order hold),
//! and the [`CollisionMonitor`] at every physics step. It produces one [`LogRecord`] per control period, the
//! run's [`Summary`] and the [`WorldGeometry`](crate::simulation::log::WorldGeometry) (all in the world frame), and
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
//!
//! [`Plant`]: crate::plant::Plant
//! [`Controller`]: crate::control::Controller
//! [`Controller::step_without_wrench`]: crate::control::Controller::step_without_wrench
//! [`Disturbances`]: crate::scenario::Disturbances
//! [`FaultSummary`]: crate::simulation::log::FaultSummary

mod closed_loop;
mod disturbances;
mod external;
mod figures;
pub mod log;
mod lyapunov;
mod period;
mod real_loop;
mod stop;

use std::time::Instant;

use crate::control::{ControlFunctions, Events};
use crate::plant::GeneratedModel;
use crate::plant::monitor::{CollisionMonitor, MonitorError};
use crate::plant::{PlantDynamics, PlantError};
use crate::robot::RobotError;
use crate::robot::arm::SerialArm;
use crate::robot::generated::{NP, NQ};
use crate::robot::registry::{Visit, Which};
use crate::scenario::{ModelError, Scenario};
use crate::simulation::log::{LogRecord, Summary};
use surfnav_generated::{GeneratedDynamics, GeneratedRobot};

use closed_loop::ClosedLoop;
pub use external::ExternalLoop;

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
    /// The controller's functions are another robot's than the scenario's.
    #[error(
        "robot.file: the scenario's robot is `{scenario}`, the controller's functions are `{functions}`'s"
    )]
    OtherRobot {
        /// The scenario's robot file's name.
        scenario: String,
        /// The robot the functions follow.
        functions: &'static str,
    },
    /// An [`ExternalLoop`]'s calls out of their order (command, observe, conclude).
    #[error("external loop: {0}")]
    External(&'static str),
}

/// What a run produces.
#[derive(Debug, Clone)]
pub struct Run {
    /// One record per control period (world frame).
    pub records: Vec<LogRecord>,
    /// The figures of merit.
    pub summary: Summary,
    /// The scene in the world frame.
    pub world: crate::simulation::log::WorldGeometry,
    /// The controller's events (base-frame independent: times and counts).
    pub events: Events,
    /// The collision monitor at the end of the run (every pair's minimum).
    pub monitor: CollisionMonitor<NQ>,
}

pub use crate::scenario::PROGRESS_CAP;

/// The window over which progress is judged, s, and the fall of V over it that counts as progress
/// (relative to max(1, V)).
pub const PROGRESS_WINDOW: f64 = 1.0;
/// See [`PROGRESS_WINDOW`].
pub const PROGRESS_FALL: f64 = 1e-4;

/// Runs `scenario` to its end (module documentation), the controller on the generated functions of its
/// robot.
pub fn run(scenario: &Scenario) -> Result<Run, SimulationError> {
    struct Generated<'a>(&'a Scenario);
    impl Visit for Generated<'_> {
        type Output = Result<Run, SimulationError>;
        fn visit<R: GeneratedRobot<NQ, NP, Robot = R>>(self) -> Self::Output {
            run_with(self.0, R::default())
        }
    }
    let Some(robot) = Which::of(&scenario.robot) else {
        return Err(SimulationError::OtherRobot {
            scenario: scenario.robot.name.clone(),
            functions: "no generated robot",
        });
    };
    robot.visit(Generated(scenario))
}

/// Runs `scenario` to its end with the controller on `functions` (the hand-written reference, say, to
/// compare whole runs or time them), which must follow the scenario's robot; the plant is that robot's
/// generated model (or the hand-written one of a model error).
pub fn run_with<F: ControlFunctions<NQ, NP>>(
    scenario: &Scenario,
    functions: F,
) -> Result<Run, SimulationError> {
    let robot = <F::Robot as GeneratedDynamics<NQ>>::NAME;
    if robot != scenario.robot.name {
        return Err(SimulationError::OtherRobot {
            scenario: scenario.robot.name.clone(),
            functions: robot,
        });
    }
    match &scenario.disturbances.model_error {
        None => run_on(
            scenario,
            functions,
            GeneratedModel::<F::Robot, NQ, NP>::new(),
        ),
        Some(error) => run_on(scenario, functions, plant_model(scenario, error)?),
    }
}

/// The plant's model under `error`: the hand-written arm of the scaled robot.
fn plant_model(scenario: &Scenario, error: &ModelError) -> Result<SerialArm<NQ>, RobotError> {
    SerialArm::new(&error.plant_robot(&scenario.robot))
}

/// The scenario's world geometry with the arm at the run's first and last record (the scene figure's arm).
fn world_with_arm(
    scenario: &Scenario,
    records: &[LogRecord],
) -> crate::simulation::log::WorldGeometry {
    let mut world = scenario.world.clone();
    let ends = [
        ("arm at the start", records.first()),
        ("arm at the end", records.last()),
    ];
    world.arm = ends
        .into_iter()
        .filter_map(|(label, r)| {
            r.map(|r| (label.to_owned(), scenario.chain_in_world(&r.q.into())))
        })
        .collect();
    world
}

/// The closed loop on the plant model `dynamics`: set up, run period by period until the stop rule ends it,
/// and gather the records and the summary.
fn run_on<F: ControlFunctions<NQ, NP>, D: PlantDynamics<NQ>>(
    scenario: &Scenario,
    functions: F,
    dynamics: D,
) -> Result<Run, SimulationError> {
    let mut closed_loop = ClosedLoop::new(scenario, functions, dynamics)?;
    // The wall time is the loop's alone, without the setup.
    let started = Instant::now();
    while !closed_loop.period()? {}
    let wall = started.elapsed().as_secs_f64();
    Ok(closed_loop.finish(wall))
}
