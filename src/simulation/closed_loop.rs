//! The loop of one run, one control period at a time (module documentation of [`crate::simulation`]).

use nalgebra::{Matrix3, SVector, Vector3};

use super::disturbances::{NoiseSource, inject_faults, plant_config};
use super::figures::Figures;
use super::lyapunov::LyapunovCheck;
use super::period::Period;
use super::real_loop::{LoopLine, Reading};
use super::stop::StopRule;
use super::{Run, SimulationError};
use crate::control::{ControlFunctions, Controller, Measurement, Status};
use crate::plant::monitor::CollisionMonitor;
use crate::plant::{PhysicsObserver, PhysicsSample, Plant, PlantDynamics};
use crate::robot::generated::{NP, NQ};
use crate::scenario::{Disturbances, Scenario};
use crate::simulation::log::{FaultSet, LogRecord, LoggedMode, RobotRun};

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

/// The plant, monitor and controller of one run, and what the run has gathered so far.
pub(super) struct ClosedLoop<'s, F, D> {
    scenario: &'s Scenario,
    /// The control period, s.
    dt: f64,
    plant: Plant<D, NQ>,
    monitor: CollisionMonitor<NQ>,
    controller: Controller<F, NQ, NP>,
    /// The wrench the sensor read at the end of the last period: the next period's reading.
    wrench: SVector<f64, 6>,
    noise: Option<NoiseSource>,
    /// The real loop's delay lines and lost readings.
    line: LoopLine,
    /// Whether a reading has reached the controller yet (the first is never lost: the controller starts on
    /// it).
    started: bool,
    stop: StopRule,
    lyapunov: LyapunovCheck,
    figures: Figures,
    records: Vec<LogRecord>,
}

impl<'s, F: ControlFunctions<NQ, NP>, D: PlantDynamics<NQ>> ClosedLoop<'s, F, D> {
    /// The plant (on `dynamics`, with the scenario's contact) at q(0) at rest, the monitor watching it, the
    /// controller on `functions`, and nothing gathered yet.
    pub(super) fn new(
        scenario: &'s Scenario,
        functions: F,
        dynamics: D,
    ) -> Result<Self, SimulationError> {
        let dt = 1.0 / scenario.control.rate_hz;
        let config = plant_config(scenario)?;
        let mut plant = Plant::new(dynamics, scenario.q0.q, SVector::zeros(), config)?;
        let real_loop = &scenario.disturbances.real_loop;
        plant.set_joint_losses(real_loop.joints)?;
        let line = LoopLine::new(
            real_loop,
            Reading {
                q: *plant.q(),
                qd: *plant.qd(),
                wrench: plant.measured_wrench(),
            },
        );
        let mut monitor = CollisionMonitor::<NQ>::new(
            &scenario.robot.spheres,
            &scenario.obstacles,
            &scenario.surface,
            &scenario.bad_regions,
        )?;
        plant.observe(&mut monitor);
        let stop = StopRule::new(scenario);
        // Room for the longest run the phase limits allow, up to 2·10⁵ records (56 MB); a longer one grows.
        let records = Vec::with_capacity(((stop.horizon() / dt).ceil() as usize + 1).min(200_000));
        Ok(ClosedLoop {
            scenario,
            dt,
            wrench: plant.measured_wrench(),
            plant,
            monitor,
            controller: scenario.controller(functions),
            noise: scenario.disturbances.noise.map(NoiseSource::new),
            line,
            started: false,
            stop,
            lyapunov: LyapunovCheck::default(),
            figures: Figures::new(scenario),
            records,
        })
    }

    /// Runs one control period: measure, control, step the plant, check V, record; returns whether the
    /// run ends with it.
    pub(super) fn period(&mut self) -> Result<bool, SimulationError> {
        let t = self.plant.t();
        let (q, qd) = (*self.plant.q(), *self.plant.qd());
        let now = Reading {
            q,
            qd,
            wrench: self.wrench,
        };
        let delivered = match self.line.measure(now) {
            None if self.started => None,
            delivered => Some(delivered.unwrap_or(now)),
        };
        self.started = true;
        let (measurement, dropout) = self.measure(t, delivered)?;
        let normal_force = self.plant.contact().normal_force;
        let tau = match measurement {
            None => self.controller.step_lost(t),
            Some(m) if dropout => self.controller.step_without_wrench(&m),
            Some(m) => self.controller.step(&m),
        };
        let status = *self.controller.status();
        let (position_base, rotation_base) = self.plant_pose(&status, measurement.as_ref(), &q);
        let to_drives = self.line.actuate(tau.0);
        let min_clearance = self.step_plant(&to_drives)?;
        let mut faults = status.faults;
        if self.plant.clipped() {
            faults |= FaultSet::TORQUE_LIMIT;
        }
        let applied = *self.plant.applied_torque();
        self.figures.count_faults(t, faults, status.mode);
        self.lyapunov.check(&status, self.figures.in_fault());
        let scenario = self.scenario;
        self.record(Period {
            t,
            q,
            qd,
            status,
            normal_force,
            position_base,
            position: scenario.point_to_world(&position_base),
            rotation: scenario.rotation_to_world(&rotation_base),
            reference: scenario.point_to_world(&status.reference),
            applied,
            faults,
            min_clearance,
        });
        Ok(self.stop.stops(&self.controller, self.plant.t(), &status))
    }

    /// The controller's reading at the period's start `t` ([`reading_at`]); sets the plant's actuator limits
    /// of the faults for the period.
    fn measure(
        &mut self,
        t: f64,
        delivered: Option<Reading>,
    ) -> Result<(Option<Measurement<NQ>>, bool), SimulationError> {
        let disturbances = &self.scenario.disturbances;
        let (measurement, dropout, limits) =
            reading_at(&mut self.noise, disturbances, t, delivered);
        // Without faults the plant keeps no limits, as it was built.
        if !disturbances.faults.is_empty() {
            self.plant.set_actuator_limits(limits)?;
        }
        Ok((measurement, dropout))
    }

    /// The end-effector pose of the plant's `q` (base frame): the controller's when it measured that very
    /// q, which saves a forward kinematics.
    fn plant_pose(
        &self,
        status: &Status,
        measurement: Option<&Measurement<NQ>>,
        q: &SVector<f64, NQ>,
    ) -> (Vector3<f64>, Matrix3<f64>) {
        if measured_pose_is_plants(self.scenario, status, measurement, q) {
            (status.position, status.rotation)
        } else {
            let pose = self.plant.dynamics().frames(q).end_effector;
            (pose.translation.vector, *pose.rotation.matrix())
        }
    }

    /// Steps the plant over one period under `tau` (held), the monitor at every physics step; keeps the
    /// wrench the sensor reads at the end and returns the period's smallest clearance, m.
    fn step_plant(&mut self, tau: &SVector<f64, NQ>) -> Result<f64, SimulationError> {
        let mut observer = PeriodObserver {
            monitor: &mut self.monitor,
            minimum: f64::INFINITY,
        };
        self.wrench = self.plant.step_observed(tau, self.dt, &mut observer)?;
        Ok(observer.minimum)
    }

    /// Adds the period `p` to the running figures and its record to the log.
    fn record(&mut self, p: Period) {
        self.figures.add(self.scenario, &p);
        self.records.push(p.record());
    }

    /// The run: its records, its summary (the loop's wall time `wall`, s), the world, the controller's
    /// events and the monitor.
    pub(super) fn finish(self, wall: f64) -> Run {
        let events = *self.controller.events();
        let robot = RobotRun::of::<F, D>(&self.scenario.robot, &self.scenario.robot_file);
        let summary = self.figures.summary(
            robot,
            &events,
            &self.monitor,
            self.lyapunov.increases(),
            self.plant.t(),
            wall,
        );
        Run {
            world: super::world_with_arm(self.scenario, &self.records),
            records: self.records,
            summary,
            events,
            monitor: self.monitor,
        }
    }
}

/// The controller's reading at a period's start `t`: the `delivered` q, q̇ and wrench (the plant's of
/// `measurement_delay` periods ago; `None`: lost), with `noise` and the faults of `disturbances` active at
/// `t`; whether the wrench is withheld; and the actuator limits of the faults (`None`: no limit). The one
/// reading of both loops, the own plant's and an outside plant's ([`super::ExternalLoop`]).
pub(super) fn reading_at(
    noise: &mut Option<NoiseSource>,
    disturbances: &Disturbances,
    t: f64,
    delivered: Option<Reading>,
) -> (Option<Measurement<NQ>>, bool, Option<SVector<f64, NQ>>) {
    let mut measurement = delivered.map(|r| Measurement {
        t,
        q: r.q,
        qd: r.qd,
        wrench: r.wrench,
    });
    if let (Some(noise), Some(m)) = (noise, &mut measurement) {
        noise.apply(m);
    }
    if disturbances.faults.is_empty() {
        return (measurement, false, None);
    }
    let mut scratch = measurement.unwrap_or(Measurement {
        t,
        q: SVector::zeros(),
        qd: SVector::zeros(),
        wrench: SVector::zeros(),
    });
    let (withheld, limits) = inject_faults(disturbances, t, &mut scratch);
    if let Some(m) = &mut measurement {
        *m = scratch;
    }
    (measurement, withheld, limits)
}

/// Whether the controller's end-effector pose of this period (`status`) is the one of the plant's `q`: it
/// measured that very q, without a fault, delay or prediction (which saves the log a forward kinematics).
pub(super) fn measured_pose_is_plants(
    scenario: &Scenario,
    status: &Status,
    measurement: Option<&Measurement<NQ>>,
    q: &SVector<f64, NQ>,
) -> bool {
    status.mode != LoggedMode::Fault
        && measurement.is_some_and(|m| m.q == *q)
        && scenario.disturbances.real_loop.measurement_delay == 0
        && scenario.control.real_loop.delay_periods == 0
}
