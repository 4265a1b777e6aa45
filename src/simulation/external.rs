//! The closed loop of one scenario on a plant outside the library (a physics engine such as MuJoCo, driven
//! from Python): everything [`super::run`] does but the physics, on the states and wrenches that plant
//! reports. The controller, the scenario's measurement noise, faults, delays and lost readings, the drives'
//! friction and ripple ([`ExternalLoop::link_torque`]), the log's plant pose, the collision monitor on the
//! controller's spheres, the Lyapunov check, the stop rule and the summary are the very code of the
//! library's own loop ([`super::closed_loop`]), so the two runs differ only by their plant.
//!
//! One control period is three calls: [`ExternalLoop::command`] with the plant's state at the period's start
//! (its q, q̇, the wrench its sensor reads and the contact's normal force) gives the torque the drives hold
//! over the period; [`ExternalLoop::observe`] takes each physics step's q (the monitor's clearance); and
//! [`ExternalLoop::conclude`] at the period's end records it and says whether the run ends there.
//! [`ExternalLoop::finish`] then gives the [`Run`], whose `collisions` are the outside plant's own count
//! (contacts judged on its geometry), not the spheres'.

use nalgebra::SVector;

use super::closed_loop::{measured_pose_is_plants, reading_at};
use super::disturbances::NoiseSource;
use super::figures::Figures;
use super::lyapunov::LyapunovCheck;
use super::period::Period;
use super::real_loop::{LoopLine, Reading};
use super::stop::StopRule;
use super::{Run, SimulationError};
use crate::control::{ControlFunctions, Controller};
use crate::plant::monitor::CollisionMonitor;
use crate::plant::{GeneratedModel, JointLosses, PlantDynamics, PlantError};
use crate::robot::generated::{NP, NQ};
use crate::scenario::Scenario;
use crate::simulation::log::{FaultSet, LogRecord, RobotRun};

/// The period between [`ExternalLoop::command`] and [`ExternalLoop::conclude`].
#[derive(Debug)]
struct Open {
    period: Period,
}

/// The closed loop of one scenario whose plant is outside (module documentation).
#[derive(Debug)]
pub struct ExternalLoop<F> {
    scenario: Scenario,
    controller: Controller<F, NQ, NP>,
    noise: Option<NoiseSource>,
    /// The delay lines and lost readings, made on the first reading (the plant's state at t = 0).
    line: Option<LoopLine>,
    joints: JointLosses<NQ>,
    stop: StopRule,
    lyapunov: LyapunovCheck,
    figures: Figures,
    monitor: CollisionMonitor<NQ>,
    open: Option<Open>,
    records: Vec<LogRecord>,
    t_end: f64,
}

impl<F: ControlFunctions<NQ, NP>> ExternalLoop<F> {
    /// The loop of `scenario` with the controller on `functions` (which must follow its robot), nothing
    /// recorded yet. The plant is to start at q(0) at rest.
    pub fn new(scenario: &Scenario, functions: F) -> Result<Self, SimulationError> {
        let robot = <F::Robot as surfnav_generated::GeneratedDynamics<NQ>>::NAME;
        if robot != scenario.robot.name {
            return Err(SimulationError::OtherRobot {
                scenario: scenario.robot.name.clone(),
                functions: robot,
            });
        }
        let monitor = CollisionMonitor::<NQ>::new(
            &scenario.robot.spheres,
            &scenario.obstacles,
            &scenario.surface,
            &scenario.bad_regions,
        )?;
        let joints = scenario.disturbances.real_loop.joints;
        joints.check().map_err(PlantError::JointLosses)?;
        Ok(ExternalLoop {
            controller: scenario.controller(functions),
            noise: scenario.disturbances.noise.map(NoiseSource::new),
            line: None,
            joints,
            stop: StopRule::new(scenario),
            lyapunov: LyapunovCheck::default(),
            figures: Figures::new(scenario),
            monitor,
            open: None,
            records: Vec::new(),
            t_end: 0.0,
            scenario: scenario.clone(),
        })
    }

    /// The controller (its status, mode and events).
    pub fn controller(&self) -> &Controller<F, NQ, NP> {
        &self.controller
    }

    /// The control period, s.
    pub fn period(&self) -> f64 {
        1.0 / self.scenario.control.rate_hz
    }

    /// Whether the drives lose anything to friction or ripple ([`ExternalLoop::link_torque`]).
    pub fn has_joint_losses(&self) -> bool {
        !self.joints.is_none()
    }

    /// The torque that reaches the links at the plant's state (`q`, `qd`) under the drives' `tau`: the
    /// scenario's joint friction and ripple ([`JointLosses::link_torque`], the own plant's), for the outside
    /// plant to apply at each of its integration stages.
    pub fn link_torque(
        &self,
        tau: &SVector<f64, NQ>,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
    ) -> SVector<f64, NQ> {
        self.joints.link_torque(tau, q, qd)
    }

    /// Opens the period starting at `t` (s) on the plant's state `q`, `qd` (rad, rad/s), the wrench its
    /// sensor reads (the force and moment the end effector exerts on the environment, N and N·m, base
    /// frame, about the end effector) and its contact's normal force (N): the reading that reaches the
    /// controller (delayed, lost, with the noise and faults), its step, and the torque the drives hold over
    /// the period (delayed, clipped at a fault's actuator limits). Fails if the previous period was not
    /// concluded or a fault's actuator limit is not valid.
    pub fn command(
        &mut self,
        t: f64,
        q: SVector<f64, NQ>,
        qd: SVector<f64, NQ>,
        wrench: SVector<f64, 6>,
        normal_force: f64,
    ) -> Result<SVector<f64, NQ>, SimulationError> {
        if self.open.is_some() {
            return Err(SimulationError::External(
                "the period opened before was not concluded",
            ));
        }
        let now = Reading { q, qd, wrench };
        let started = self.line.is_some();
        let line = self
            .line
            .get_or_insert_with(|| LoopLine::new(&self.scenario.disturbances.real_loop, now));
        // The first reading is never lost: the controller starts on it.
        let delivered = match line.measure(now) {
            None if started => None,
            delivered => Some(delivered.unwrap_or(now)),
        };
        let disturbances = &self.scenario.disturbances;
        let (measurement, dropout, limits) =
            reading_at(&mut self.noise, disturbances, t, delivered);
        if let Some(l) = &limits
            && let Some((i, &value)) = l.iter().enumerate().find(|(_, v)| v.is_nan() || **v < 0.0)
        {
            return Err(PlantError::ActuatorLimit {
                joint: i + 1,
                value,
            }
            .into());
        }
        let tau = match measurement {
            None => self.controller.step_lost(t),
            Some(m) if dropout => self.controller.step_without_wrench(&m),
            Some(m) => self.controller.step(&m),
        };
        let status = *self.controller.status();
        let to_drives = line.actuate(tau.0);
        let mut faults = status.faults;
        let applied = match limits {
            Some(l) if to_drives.iter().zip(l.iter()).any(|(t, l)| t.abs() > *l) => {
                faults |= FaultSet::TORQUE_LIMIT;
                to_drives.zip_map(&l, |t, l| t.clamp(-l, l))
            }
            _ => to_drives,
        };
        let s = &self.scenario;
        let (position_base, rotation_base) =
            if measured_pose_is_plants(s, &status, measurement.as_ref(), &q) {
                (status.position, status.rotation)
            } else {
                let pose = GeneratedModel::<F::Robot, NQ, NP>::new()
                    .frames(&q)
                    .end_effector;
                (pose.translation.vector, *pose.rotation.matrix())
            };
        self.open = Some(Open {
            period: Period {
                t,
                q,
                qd,
                status,
                normal_force,
                position_base,
                position: s.point_to_world(&position_base),
                rotation: s.rotation_to_world(&rotation_base),
                reference: s.point_to_world(&status.reference),
                applied,
                faults,
                min_clearance: f64::INFINITY,
            },
        });
        Ok(applied)
    }

    /// One physics step of the plant at time `t` (s) and angles `q` (rad): the collision monitor on the
    /// controller's spheres and the period's smallest clearance (the initial state too, before the first
    /// period).
    pub fn observe(&mut self, t: f64, q: &SVector<f64, NQ>) {
        let frames = GeneratedModel::<F::Robot, NQ, NP>::new().frames(q);
        self.monitor
            .record(t, &frames.links, &frames.end_effector.translation.vector);
        if let Some(open) = &mut self.open {
            open.period.min_clearance = open
                .period
                .min_clearance
                .min(self.monitor.last_step_minimum());
        }
    }

    /// Concludes the open period at the plant's time `t_end` (s): the fault count, the Lyapunov check,
    /// the record; returns whether the run ends with it (the library's stop rule).
    pub fn conclude(&mut self, t_end: f64) -> Result<bool, SimulationError> {
        let Some(Open { period: p }) = self.open.take() else {
            return Err(SimulationError::External(
                "no period is open: command first",
            ));
        };
        self.figures.count_faults(p.t, p.faults, p.status.mode);
        self.lyapunov.check(&p.status, self.figures.in_fault());
        self.figures.add(&self.scenario, &p);
        self.records.push(p.record());
        self.t_end = t_end;
        Ok(self.stop.stops(&self.controller, t_end, &p.status))
    }

    /// The run: its records and summary, with `collisions` (the plant's own count of physics steps in
    /// collision) in place of the spheres', `plant` the summary's name of the plant's model and `wall` the
    /// loop's wall time (s).
    pub fn finish(self, collisions: u64, plant: &str, wall: f64) -> Run {
        let events = *self.controller.events();
        let mut robot = RobotRun::of::<F, ()>(&self.scenario.robot, &self.scenario.robot_file);
        robot.plant = plant.to_owned();
        let mut summary = self.figures.summary(
            robot,
            &events,
            &self.monitor,
            self.lyapunov.increases(),
            self.t_end,
            wall,
        );
        summary.collisions = collisions;
        Run {
            world: super::world_with_arm(&self.scenario, &self.records),
            records: self.records,
            summary,
            events,
            monitor: self.monitor,
        }
    }
}
