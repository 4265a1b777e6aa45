//! `surfnav.run`: one scenario end to end, as `surfnav run` runs it, and its `surfnav.Run`: the summary as
//! a dict, the log as NumPy arrays (world frame), the scene, the controller's events.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use surfnav::report::replay::{self, ReplayScene};
use surfnav::report::{summary_table, write_report};
use surfnav::simulation;
use surfnav::simulation::log::{
    DrawnEllipsoid, FaultSet, LogRecord, LoggedMode, Summary, WorldGeometry,
};
use surfnav::sweep::{StartId, draw_start, failure};

use crate::arrays::{f64_array, matrix_array, rows_array, str_array};
use crate::scenario::Scenario;
use crate::{error, json, library_error, message_of};

/// The controller's modes, in the order of their codes in `Run.mode_code`.
pub(crate) const MODES: [&str; 4] = ["approach", "surface", "tracking", "fault"];

fn mode_code(mode: LoggedMode) -> u8 {
    match mode {
        LoggedMode::Approach => 0,
        LoggedMode::Surface => 1,
        LoggedMode::Tracking => 2,
        LoggedMode::Fault => 3,
    }
}

/// The faults of a period as a bit mask: bit i for `FAULT_KINDS[i]`.
fn fault_bits(faults: FaultSet) -> u8 {
    FaultSet::KINDS
        .iter()
        .enumerate()
        .filter(|(_, (kind, _))| faults.contains(*kind))
        .fold(0, |bits, (i, _)| bits | (1 << i))
}

/// Runs a scenario to its end and returns its ``Run``, as ``surfnav run`` does (without writing files:
/// ``Run.write_report`` does).
///
/// ``scenario``: ``None`` (the paper's, embedded), a ``surfnav.Scenario``, a scenario file's path, or the
/// TOML text (see ``surfnav.Scenario``; ``dir`` is the folder of a relative robot file for TOML text).
/// ``start_from_sweep="S:K"`` starts from start K of the sweep with seed S instead of the scenario's p(0)
/// (with that sweep's ``random_targets`` and ``in_target_cell``), as ``surfnav run --start-from-sweep``.
/// Raises ``SurfnavError`` with the command line's message if the scenario or the start is refused or the
/// run cannot be made.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, start_from_sweep = None, random_targets = false, in_target_cell = false, dir = None))]
pub(crate) fn run(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    start_from_sweep: Option<&str>,
    random_targets: bool,
    in_target_cell: bool,
    dir: Option<PathBuf>,
) -> PyResult<Run> {
    if start_from_sweep.is_none() && (random_targets || in_target_cell) {
        return Err(error(
            "random_targets and in_target_cell: only with start_from_sweep (they say which sweep the start is of)",
        ));
    }
    // Checked before the scenario is read, as on the command line.
    let start = start_from_sweep
        .map(|s| {
            s.parse::<StartId>()
                .map_err(|e| error(format!("start_from_sweep: {}", message_of(&e))))
        })
        .transpose()?;
    let resolved = Scenario::resolve(scenario, dir)?;
    let result = py.detach(|| -> Result<_, String> {
        let scenario = match start {
            Some(id) => {
                draw_start(&resolved.scenario, id, random_targets, in_target_cell)
                    .map_err(|e| message_of(&e))?
                    .scenario
            }
            None => resolved.scenario,
        };
        let run = simulation::run(&scenario).map_err(|e| message_of(&e))?;
        let scene = ReplayScene::of(&scenario, start.map(|id| id.to_string()));
        let failed = failure(&scenario, &run);
        Ok((scenario.name, run, scene, failed))
    });
    let (name, run, scene, failed) = result.map_err(error)?;
    Run::new(py, name, run, scene, failed)
}

/// A finished run (``surfnav.run``): ``summary``, the log as NumPy arrays, one row per control period
/// (at its start; positions in the world frame), ``world``, ``events``.
#[pyclass(frozen, module = "surfnav", name = "Run")]
#[derive(Debug)]
pub(crate) struct Run {
    /// The scenario's name.
    #[pyo3(get)]
    scenario: String,
    /// Why the run failed, the line ``surfnav run`` gives after ``error: the run failed:`` (``None``: it
    /// completed, collision-free).
    #[pyo3(get)]
    failure: Option<String>,
    /// The figures of merit, as ``summary.json`` has them (``dict``; ``None`` where the JSON has
    /// ``null``).
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// The scene in the world frame (``dict``): ``surface`` and each of ``obstacles`` as ``center``
    /// ``(3,)``, ``axes`` ``(3,)`` (semi-axes) and ``rotation`` ``(3, 3)`` (local → world), m;
    /// ``bad_regions`` as ``center`` and ``radius``, m; ``epsilon``, the tracking tolerance ε, m.
    #[pyo3(get)]
    world: Py<PyAny>,
    /// The controller's events (``dict``, seconds or ``None``): ``first_switch``, ``switches``,
    /// ``surface_converged``, ``surface_done``, ``tracking_start``, ``p1_waits``, ``eps_1``.
    #[pyo3(get)]
    events: Py<PyAny>,
    /// Time, s, ``(N,)``.
    #[pyo3(get)]
    t: Py<PyAny>,
    /// The mode of each period, ``(N,)`` strings of ``surfnav.MODES``.
    #[pyo3(get)]
    mode: Py<PyAny>,
    /// The mode as its index in ``surfnav.MODES``, ``(N,)`` uint8.
    #[pyo3(get)]
    mode_code: Py<PyAny>,
    /// Joint angles q (the plant's), rad, ``(N, 6)``.
    #[pyo3(get)]
    q: Py<PyAny>,
    /// Joint rates q̇ (the plant's), rad/s, ``(N, 6)``.
    #[pyo3(get)]
    qd: Py<PyAny>,
    /// Joint torques τ the plant applied, N·m, ``(N, 6)``.
    #[pyo3(get)]
    tau: Py<PyAny>,
    /// End-effector position p, m, world frame, ``(N, 3)``.
    #[pyo3(get)]
    p: Py<PyAny>,
    /// End-effector orientation as roll, pitch, yaw, rad, world frame (R = Rz(yaw)·Ry(pitch)·Rx(roll)),
    /// ``(N, 3)``.
    #[pyo3(get)]
    rpy: Py<PyAny>,
    /// The position the controller steers to (p_d1, p_d2 or the tracking reference p_d(t)), m, world
    /// frame, ``(N, 3)``.
    #[pyo3(get)]
    reference: Py<PyAny>,
    /// Whether the tracking reference is inside a bad region, ``(N,)`` bool.
    #[pyo3(get)]
    reference_in_bad_region: Py<PyAny>,
    /// Normal contact force the surface exerts on the end effector, N (0 out of contact), ``(N,)``.
    #[pyo3(get)]
    force: Py<PyAny>,
    /// The desired normal force F^d, N, ``(N,)``.
    #[pyo3(get)]
    desired_force: Py<PyAny>,
    /// The Lyapunov function V of the current mode, ``(N,)``.
    #[pyo3(get)]
    lyapunov: Py<PyAny>,
    /// The smallest clearance of any monitored pair over the period's physics steps, m, ``(N,)``.
    #[pyo3(get)]
    min_clearance: Py<PyAny>,
    /// The faults of each period as a bit mask, bit i for ``surfnav.FAULT_KINDS[i]``, ``(N,)`` uint8.
    #[pyo3(get)]
    faults: Py<PyAny>,
    records: Vec<LogRecord>,
    summary_rust: Summary,
    world_rust: WorldGeometry,
    events_rust: surfnav::control::Events,
    monitor: surfnav::plant::monitor::CollisionMonitor<{ surfnav::robot::generated::NQ }>,
    /// What the replay page needs beside the records (`scene.json`).
    scene: ReplayScene,
}

fn ellipsoid<'py>(py: Python<'py>, e: &DrawnEllipsoid) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("center", f64_array(py, e.center.iter().copied()))?;
    dict.set_item("axes", f64_array(py, e.axes.iter().copied()))?;
    dict.set_item("rotation", matrix_array(py, &e.rotation)?)?;
    Ok(dict)
}

fn world_dict<'py>(py: Python<'py>, world: &WorldGeometry) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("surface", ellipsoid(py, &world.surface)?)?;
    let obstacles = PyList::empty(py);
    for o in &world.obstacles {
        obstacles.append(ellipsoid(py, o)?)?;
    }
    dict.set_item("obstacles", obstacles)?;
    let regions = PyList::empty(py);
    for (center, radius) in &world.bad_regions {
        let region = PyDict::new(py);
        region.set_item("center", f64_array(py, center.iter().copied()))?;
        region.set_item("radius", *radius)?;
        regions.append(region)?;
    }
    dict.set_item("bad_regions", regions)?;
    dict.set_item("epsilon", world.epsilon)?;
    Ok(dict)
}

impl Run {
    /// The library's run this one holds (a copy).
    pub(crate) fn to_library(&self) -> simulation::Run {
        simulation::Run {
            records: self.records.clone(),
            summary: self.summary_rust.clone(),
            world: self.world_rust.clone(),
            events: self.events_rust,
            monitor: self.monitor.clone(),
        }
    }

    pub(crate) fn new(
        py: Python<'_>,
        scenario: String,
        run: simulation::Run,
        scene: ReplayScene,
        failure: Option<String>,
    ) -> PyResult<Run> {
        let r = &run.records;
        let events = PyDict::new(py);
        let e = &run.events;
        events.set_item("first_switch", e.first_switch)?;
        events.set_item("switches", e.switches)?;
        events.set_item("surface_converged", e.surface_converged)?;
        events.set_item("surface_done", e.surface_done)?;
        events.set_item("tracking_start", e.tracking_start)?;
        events.set_item("p1_waits", e.p1_waits)?;
        events.set_item("eps_1", e.eps_1)?;
        let codes: Vec<u8> = r.iter().map(|x| mode_code(x.mode)).collect();
        let bits: Vec<u8> = r.iter().map(|x| fault_bits(x.faults)).collect();
        let in_bad: Vec<bool> = r.iter().map(|x| x.reference_in_bad_region).collect();
        Ok(Run {
            scenario,
            failure,
            summary: json::serialize(py, &run.summary)?.unbind(),
            world: world_dict(py, &run.world)?.into_any().unbind(),
            events: events.into_any().unbind(),
            t: f64_array(py, r.iter().map(|x| x.t)).unbind(),
            mode: str_array(py, r.iter().map(|x| x.mode.name()))?.unbind(),
            mode_code: numpy::PyArray1::from_vec(py, codes).into_any().unbind(),
            q: rows_array(py, r.iter().map(|x| x.q))?.unbind(),
            qd: rows_array(py, r.iter().map(|x| x.qd))?.unbind(),
            tau: rows_array(py, r.iter().map(|x| x.tau))?.unbind(),
            p: rows_array(py, r.iter().map(|x| x.position))?.unbind(),
            rpy: rows_array(py, r.iter().map(|x| x.rpy))?.unbind(),
            reference: rows_array(py, r.iter().map(|x| x.reference))?.unbind(),
            reference_in_bad_region: numpy::PyArray1::from_vec(py, in_bad).into_any().unbind(),
            force: f64_array(py, r.iter().map(|x| x.normal_force)).unbind(),
            desired_force: f64_array(py, r.iter().map(|x| x.desired_force)).unbind(),
            lyapunov: f64_array(py, r.iter().map(|x| x.lyapunov)).unbind(),
            min_clearance: f64_array(py, r.iter().map(|x| x.min_clearance)).unbind(),
            faults: numpy::PyArray1::from_vec(py, bits).into_any().unbind(),
            records: run.records,
            summary_rust: run.summary,
            world_rust: run.world,
            events_rust: run.events,
            monitor: run.monitor,
            scene,
        })
    }
}

/// The log's columns by name, in `Run.log`'s order.
const LOG_COLUMNS: [&str; 15] = [
    "t",
    "mode",
    "mode_code",
    "q",
    "qd",
    "tau",
    "p",
    "rpy",
    "reference",
    "reference_in_bad_region",
    "force",
    "desired_force",
    "lyapunov",
    "min_clearance",
    "faults",
];

#[pymethods]
impl Run {
    /// The log as one ``dict`` of its arrays (``t``, ``mode``, ``mode_code``, ``q``, ``qd``, ``tau``,
    /// ``p``, ``rpy``, ``reference``, ``reference_in_bad_region``, ``force``, ``desired_force``,
    /// ``lyapunov``, ``min_clearance``, ``faults``), the same objects as the attributes.
    #[getter]
    fn log<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyDict>> {
        let py = slf.py();
        let dict = PyDict::new(py);
        for name in LOG_COLUMNS {
            dict.set_item(name, slf.getattr(name)?)?;
        }
        Ok(dict)
    }

    /// The number of control periods logged.
    fn __len__(&self) -> usize {
        self.records.len()
    }

    /// The summary as the table ``surfnav run`` prints (``str``).
    fn table(&self) -> String {
        summary_table(&self.summary_rust)
    }

    /// Writes what ``surfnav run --out DIR`` writes into ``dir`` (created if missing): ``summary.json``,
    /// ``log.csv``, the figures as PNG and SVG, ``scene.json`` and the replay page ``replay.html``.
    /// Returns the paths written (``list[str]``).
    fn write_report(&self, py: Python<'_>, dir: PathBuf) -> PyResult<Vec<String>> {
        let written = py.detach(|| -> Result<_, String> {
            let mut written =
                write_report(&dir, &self.records, &self.summary_rust, &self.world_rust)
                    .map_err(|e| message_of(&e))?;
            written.extend(
                replay::write(&dir, &self.records, &self.scene, true)
                    .map_err(|e| message_of(&e))?,
            );
            Ok(written)
        });
        Ok(written
            .map_err(error)?
            .iter()
            .map(|p| p.display().to_string())
            .collect())
    }

    /// The run's 3-D replay page, what ``surfnav run`` writes as ``replay.html`` (``str``: one HTML
    /// document with three.js and the run's frames inside it; docs/replay.md).
    fn replay_html(&self, py: Python<'_>) -> PyResult<String> {
        py.detach(|| replay::page(&self.records, &self.scene))
            .map_err(|e| library_error(&e))
    }

    fn __repr__(&self) -> String {
        format!(
            "<surfnav.Run of {:?}: {} periods, {:.3} s simulated>",
            self.scenario,
            self.records.len(),
            self.summary_rust.sim_time_s
        )
    }
}
