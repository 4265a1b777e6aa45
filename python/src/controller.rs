//! `surfnav.Controller`: the library's switched controller of a scenario, one control period at a time
//! (`Scenario::controller`, the controller `surfnav run` runs), and `surfnav.ExternalLoop`: the library's
//! closed loop on a plant outside it (`surfnav::simulation::ExternalLoop`: noise, faults, delays, lost
//! readings, the drives' losses, the log, the Lyapunov check, the stop rule and the summary), which
//! `surfnav.mujoco` drives with MuJoCo.
//!
//! Both are generic over the robot in Rust; here each is a trait object made for the scenario's generated
//! robot (`surfnav::robot::registry::Which`).

use nalgebra::SVector;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use surfnav::control::{
    ControlFunctions, Controller as Library, Events, Measurement, Mode, Status,
};
use surfnav::report::replay::ReplayScene;
use surfnav::robot::generated::{NP, NQ};
use surfnav::robot::registry::{Visit, Which};
use surfnav::scenario::Scenario as Checked;
use surfnav::simulation::{self, ExternalLoop as LibraryLoop, SimulationError};
use surfnav::sweep::failure;
use surfnav_generated::GeneratedRobot;

use crate::arrays::type_name;
use crate::run::Run;
use crate::scenario::Scenario;
use crate::{error, library_error};

/// `value` as `K` floats (a NumPy array or a sequence; NaN and ±∞ pass: the controller judges them).
fn vector<const K: usize>(name: &str, value: &Bound<'_, PyAny>) -> PyResult<SVector<f64, K>> {
    let values: Vec<f64> = match value.extract::<PyReadonlyArray1<'_, f64>>() {
        Ok(array) => array
            .as_slice()
            .map_err(|e| error(format!("{name}: {e}")))?
            .to_vec(),
        Err(_) => value.extract::<Vec<f64>>().map_err(|_| {
            error(format!(
                "{name}: expected {K} numbers (a NumPy array or a sequence), got {}",
                type_name(value)
            ))
        })?,
    };
    if values.len() != K {
        return Err(error(format!(
            "{name}: expected shape ({K},), got ({},)",
            values.len()
        )));
    }
    Ok(SVector::from_column_slice(&values))
}

/// The robot of `scenario`'s generated functions, or the error `surfnav run` gives without one.
fn which(scenario: &Checked) -> PyResult<Which> {
    Which::of(&scenario.robot).ok_or_else(|| {
        library_error(&SimulationError::OtherRobot {
            scenario: scenario.robot.name.clone(),
            functions: "no generated robot",
        })
    })
}

fn mode_name(mode: Mode) -> &'static str {
    match mode {
        Mode::Approach => "approach",
        Mode::Surface => "surface",
        Mode::Tracking => "tracking",
    }
}

/// [`Status`] as a `dict`.
fn status_dict<'py>(py: Python<'py>, s: &Status) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("mode", s.mode.name())?;
    d.set_item("nav_mode", mode_name(s.nav_mode))?;
    d.set_item("switched", s.switched)?;
    d.set_item("lyapunov", s.lyapunov)?;
    d.set_item("phi", s.phi)?;
    d.set_item("h", s.h)?;
    d.set_item("position", PyArray1::from_slice(py, s.position.as_slice()))?;
    d.set_item(
        "reference",
        PyArray1::from_slice(py, s.reference.as_slice()),
    )?;
    d.set_item("reference_in_bad_region", s.reference_in_bad_region)?;
    d.set_item("desired_force", s.desired_force)?;
    d.set_item("dissipating", s.dissipating)?;
    d.set_item("adapted", s.adapted)?;
    d.set_item("saturated", s.saturated)?;
    d.set_item("rate_limited", s.rate_limited)?;
    d.set_item("faults", s.faults.names().collect::<Vec<_>>())?;
    Ok(d)
}

/// [`Events`] as a `dict` (as `surfnav.Run.events`).
fn events_dict<'py>(py: Python<'py>, e: &Events) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("first_switch", e.first_switch)?;
    d.set_item("switches", e.switches)?;
    d.set_item("surface_converged", e.surface_converged)?;
    d.set_item("surface_done", e.surface_done)?;
    d.set_item("tracking_start", e.tracking_start)?;
    d.set_item("p1_waits", e.p1_waits)?;
    d.set_item("eps_1", e.eps_1)?;
    Ok(d)
}

/// The controller of one robot, its type erased.
trait Control {
    fn step(&mut self, m: &Measurement<NQ>, with_wrench: bool) -> SVector<f64, NQ>;
    fn step_lost(&mut self, t: f64) -> SVector<f64, NQ>;
    fn status(&self) -> &Status;
    fn events(&self) -> &Events;
    fn mode(&self) -> Mode;
    fn done(&self, t: f64, settle: f64) -> bool;
}

impl<F: ControlFunctions<NQ, NP>> Control for Library<F, NQ, NP> {
    fn step(&mut self, m: &Measurement<NQ>, with_wrench: bool) -> SVector<f64, NQ> {
        if with_wrench {
            Library::step(self, m).0
        } else {
            self.step_without_wrench(m).0
        }
    }
    fn step_lost(&mut self, t: f64) -> SVector<f64, NQ> {
        Library::step_lost(self, t).0
    }
    fn status(&self) -> &Status {
        Library::status(self)
    }
    fn events(&self) -> &Events {
        Library::events(self)
    }
    fn mode(&self) -> Mode {
        Library::mode(self)
    }
    fn done(&self, t: f64, settle: f64) -> bool {
        Library::done(self, t, settle)
    }
}

/// The controller of `scenario` on its robot's generated functions.
struct MakeController<'a>(&'a Checked);

impl Visit for MakeController<'_> {
    type Output = Box<dyn Control>;
    fn visit<R: GeneratedRobot<NQ, NP, Robot = R> + 'static>(self) -> Self::Output {
        Box::new(self.0.controller(R::default()))
    }
}

/// The switched controller of a scenario (``surfnav.Controller(scenario=None, *, dir=None)``), built by
/// the library's ``Scenario::controller`` on the scenario robot's generated functions: the very controller
/// ``surfnav run`` runs, one control period per ``step``.
///
/// ``scenario`` as for ``surfnav.run``. Every quantity is in the robot's base frame. The controller starts
/// in mode Φ at t = 0 with the arm at q(0).
#[pyclass(unsendable, module = "surfnav", name = "Controller")]
pub(crate) struct Controller {
    inner: Box<dyn Control>,
    settle: f64,
}

impl std::fmt::Debug for Controller {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Controller").finish_non_exhaustive()
    }
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (scenario = None, *, dir = None))]
    fn new(scenario: Option<&Bound<'_, PyAny>>, dir: Option<std::path::PathBuf>) -> PyResult<Self> {
        let resolved = Scenario::resolve(scenario, dir)?;
        let s = &resolved.scenario;
        Ok(Controller {
            inner: which(s)?.visit(MakeController(s)),
            settle: s.tracking.as_ref().map_or(0.0, |t| t.settle),
        })
    }

    /// One control period: the joint torques (N·m, ``(6,)``, within the robot file's ``tau_max``) for the
    /// measurement at time ``t`` (s): the joint angles ``q`` (rad) and rates ``qd`` (rad/s), ``(6,)``
    /// each, and ``wrench``, ``(6,)``: the force (N) and the moment (N·m, about the end effector) that the
    /// end effector exerts on the environment, in the robot's base frame. A 6-axis sensor at the tool reads
    /// the environment's force on the tool in its own frame: turn it into the base frame and negate it.
    /// ``wrench=None``: the force sensor gave no sample this period, the last valid wrench is held.
    /// Readings that are not finite or out of range are faults, which the controller answers with its
    /// safe torque (``status["faults"]``), never an error.
    #[pyo3(signature = (t, q, qd, wrench = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        wrench: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = Measurement {
            t,
            q: vector::<NQ>("q", q)?,
            qd: vector::<NQ>("qd", qd)?,
            wrench: match wrench {
                Some(w) => vector::<6>("wrench", w)?,
                None => SVector::zeros(),
            },
        };
        let tau = self.inner.step(&m, wrench.is_some());
        Ok(PyArray1::from_slice(py, tau.as_slice()))
    }

    /// One control period at time ``t`` (s) whose reading did not arrive: the torque for the last reading
    /// that did, predicted over the periods since (``control.delay_s``'s prediction), its wrench held.
    fn step_lost<'py>(&mut self, py: Python<'py>, t: f64) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.step_lost(t).as_slice())
    }

    /// The navigation mode the controller is in: ``"approach"`` (Φ), ``"surface"`` (B) or ``"tracking"``.
    #[getter]
    fn mode(&self) -> &'static str {
        mode_name(self.inner.mode())
    }

    /// What the last period did (``dict``): ``mode`` (as logged: ``"fault"`` when the safe torque was
    /// applied), ``nav_mode``, ``lyapunov`` (V), ``phi``, ``h`` (m), ``position`` and ``reference`` (m, base
    /// frame), ``desired_force`` (N), ``saturated``, ``faults`` (names), ...
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        status_dict(py, self.inner.status())
    }

    /// The controller's events so far (``dict``, as ``surfnav.Run.events``).
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        events_dict(py, self.inner.events())
    }

    /// Whether the task is complete at time ``t`` (s): tracking over with the scenario's settle time
    /// (``settle``, s, to override it), or, without tracking, mode B converged for its hold time.
    #[pyo3(signature = (t, settle = None))]
    fn done(&self, t: f64, settle: Option<f64>) -> bool {
        self.inner.done(t, settle.unwrap_or(self.settle))
    }
}

/// The library's closed loop of one robot, its type erased.
trait External {
    fn command(
        &mut self,
        t: f64,
        q: SVector<f64, NQ>,
        qd: SVector<f64, NQ>,
        wrench: SVector<f64, 6>,
        normal_force: f64,
    ) -> Result<SVector<f64, NQ>, SimulationError>;
    fn observe(&mut self, t: f64, q: &SVector<f64, NQ>);
    fn conclude(&mut self, t_end: f64) -> Result<bool, SimulationError>;
    fn finish(self: Box<Self>, collisions: u64, plant: &str, wall: f64) -> simulation::Run;
    fn status(&self) -> &Status;
    fn mode(&self) -> Mode;
    fn has_joint_losses(&self) -> bool;
    fn link_torque(
        &self,
        tau: &SVector<f64, NQ>,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
    ) -> SVector<f64, NQ>;
}

impl<F: ControlFunctions<NQ, NP>> External for LibraryLoop<F> {
    fn command(
        &mut self,
        t: f64,
        q: SVector<f64, NQ>,
        qd: SVector<f64, NQ>,
        wrench: SVector<f64, 6>,
        normal_force: f64,
    ) -> Result<SVector<f64, NQ>, SimulationError> {
        LibraryLoop::command(self, t, q, qd, wrench, normal_force)
    }
    fn observe(&mut self, t: f64, q: &SVector<f64, NQ>) {
        LibraryLoop::observe(self, t, q);
    }
    fn conclude(&mut self, t_end: f64) -> Result<bool, SimulationError> {
        LibraryLoop::conclude(self, t_end)
    }
    fn finish(self: Box<Self>, collisions: u64, plant: &str, wall: f64) -> simulation::Run {
        LibraryLoop::finish(*self, collisions, plant, wall)
    }
    fn status(&self) -> &Status {
        self.controller().status()
    }
    fn mode(&self) -> Mode {
        self.controller().mode()
    }
    fn has_joint_losses(&self) -> bool {
        LibraryLoop::has_joint_losses(self)
    }
    fn link_torque(
        &self,
        tau: &SVector<f64, NQ>,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
    ) -> SVector<f64, NQ> {
        LibraryLoop::link_torque(self, tau, q, qd)
    }
}

/// The loop of `scenario` on its robot's generated functions.
struct MakeLoop<'a>(&'a Checked);

impl Visit for MakeLoop<'_> {
    type Output = Result<Box<dyn External>, SimulationError>;
    fn visit<R: GeneratedRobot<NQ, NP, Robot = R> + 'static>(self) -> Self::Output {
        Ok(Box::new(LibraryLoop::new(self.0, R::default())?))
    }
}

/// The library's closed loop of a scenario on a plant outside it (``surfnav.ExternalLoop(scenario)``):
/// what ``surfnav run`` does but the physics (``surfnav::simulation::ExternalLoop``). Each control period:
/// ``command(t, q, qd, wrench, normal_force)`` on the plant's state at the period's start gives the torque
/// the drives hold over it (the scenario's delays, lost readings, noise and faults applied to the reading,
/// a fault's actuator limit to the torque); ``observe(t, q)`` after each physics step (and once at t = 0);
/// ``conclude(t_end)`` at its end (True when the run ends there). ``link_torque(tau, q, qd)``: what
/// reaches the links of the drives' torque, with the scenario's joint friction and ripple, for the plant to
/// apply at each integration stage. ``finish(collisions, plant, wall_time_s)`` gives the ``surfnav.Run``
/// (its ``failure``: why it failed).
/// ``wrench``: as ``Controller.step`` (base frame, the end effector's on the environment);
/// ``normal_force``: the contact's, N, for the log.
#[pyclass(unsendable, module = "surfnav", name = "ExternalLoop")]
pub(crate) struct ExternalLoop {
    inner: Option<Box<dyn External>>,
    scenario: Checked,
}

impl std::fmt::Debug for ExternalLoop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExternalLoop")
            .field("scenario", &self.scenario.name)
            .finish_non_exhaustive()
    }
}

impl ExternalLoop {
    fn inner(&mut self) -> PyResult<&mut Box<dyn External>> {
        self.inner
            .as_mut()
            .ok_or_else(|| error("external loop: finished already"))
    }

    fn inner_ref(&self) -> PyResult<&dyn External> {
        self.inner
            .as_deref()
            .ok_or_else(|| error("external loop: finished already"))
    }
}

#[pymethods]
impl ExternalLoop {
    #[new]
    #[pyo3(signature = (scenario = None, *, dir = None))]
    fn new(scenario: Option<&Bound<'_, PyAny>>, dir: Option<std::path::PathBuf>) -> PyResult<Self> {
        let resolved = Scenario::resolve(scenario, dir)?;
        let s = resolved.scenario;
        let inner = which(&s)?
            .visit(MakeLoop(&s))
            .map_err(|e| library_error(&e))?;
        Ok(ExternalLoop {
            inner: Some(inner),
            scenario: s,
        })
    }

    /// Opens the period at ``t`` (class documentation); returns the torque the drives hold, N·m, ``(6,)``.
    fn command<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        wrench: &Bound<'py, PyAny>,
        normal_force: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (q, qd, wrench) = (
            vector::<NQ>("q", q)?,
            vector::<NQ>("qd", qd)?,
            vector::<6>("wrench", wrench)?,
        );
        let tau = self
            .inner()?
            .command(t, q, qd, wrench, normal_force)
            .map_err(|e| library_error(&e))?;
        Ok(PyArray1::from_slice(py, tau.as_slice()))
    }

    /// One physics step of the plant at ``t`` (s) and joint angles ``q`` (rad).
    fn observe(&mut self, t: f64, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let q = vector::<NQ>("q", q)?;
        self.inner()?.observe(t, &q);
        Ok(())
    }

    /// Concludes the open period at the plant's time ``t_end`` (s); True when the run ends with it.
    fn conclude(&mut self, t_end: f64) -> PyResult<bool> {
        self.inner()?.conclude(t_end).map_err(|e| library_error(&e))
    }

    /// Whether the scenario's drives lose torque to friction or ripple (``link_torque``).
    #[getter]
    fn has_joint_losses(&self) -> PyResult<bool> {
        Ok(self.inner_ref()?.has_joint_losses())
    }

    /// The torque reaching the links (N·m, ``(6,)``) at the state ``q``, ``qd`` under the drives' ``tau``.
    fn link_torque<'py>(
        &self,
        py: Python<'py>,
        tau: &Bound<'py, PyAny>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (tau, q, qd) = (
            vector::<NQ>("tau", tau)?,
            vector::<NQ>("q", q)?,
            vector::<NQ>("qd", qd)?,
        );
        let out = self.inner_ref()?.link_torque(&tau, &q, &qd);
        Ok(PyArray1::from_slice(py, out.as_slice()))
    }

    /// The control period, s.
    #[getter]
    fn period(&self) -> f64 {
        1.0 / self.scenario.control.rate_hz
    }

    /// The controller's navigation mode (as ``Controller.mode``).
    #[getter]
    fn mode(&self) -> PyResult<&'static str> {
        Ok(mode_name(self.inner_ref()?.mode()))
    }

    /// The controller's status after the last ``command`` (as ``Controller.status``).
    #[getter]
    fn status<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        status_dict(py, self.inner_ref()?.status())
    }

    /// The run (``surfnav.Run``; its ``failure`` is the line ``surfnav run`` gives a failed run, exit
    /// status 1: a collision, a fault in force at the end, the task not done; ``None`` for one that
    /// completed). ``collisions``, the plant's own count of physics steps in collision,
    /// replaces the spheres' in the summary; ``plant``, the summary's ``robot.plant``; ``wall_time_s``,
    /// the loop's wall time. The loop is finished after it.
    fn finish(
        &mut self,
        py: Python<'_>,
        collisions: u64,
        plant: &str,
        wall_time_s: f64,
    ) -> PyResult<Run> {
        let inner = self
            .inner
            .take()
            .ok_or_else(|| error("external loop: finished already"))?;
        let run = inner.finish(collisions, plant, wall_time_s);
        let failed = failure(&self.scenario, &run);
        let scene = ReplayScene::of(&self.scenario, None);
        Run::new(py, self.scenario.name.clone(), run, scene, failed)
    }
}
