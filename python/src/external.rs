//! What a plant outside the library needs from it (`surfnav.mujoco`): the scene and the plant's robot of a
//! scenario as plain data (`plant_description`: the scenario's frames, its `[disturbances.model_error]`'s
//! plant robot, its `[disturbances.contact]`), the starts of a sweep as `surfnav sweep` draws them
//! (`draw_start`), and a sweep's rows and report from runs made elsewhere (`SweepStart.row`,
//! `sweep_report`), all by the library's own code.

use nalgebra::Matrix3;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use surfnav::robot::Robot;
use surfnav::scenario::Scenario as Checked;
use surfnav::surface::Ellipsoid;
use surfnav::sweep::{
    Drawn, StartId, StartResult, SweepOptions, draw, report_of, results_from_csv,
};

use crate::arrays::matrix_array;
use crate::error;
use crate::run::Run;
use crate::scenario::Scenario;
use crate::sweep::Sweep;

fn ellipsoid<'py>(py: Python<'py>, e: &Ellipsoid) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("centre", PyArray1::from_slice(py, e.centre().as_slice()))?;
    d.set_item(
        "semi_axes",
        PyArray1::from_slice(py, e.semi_axes().as_slice()),
    )?;
    d.set_item("rotation", matrix_array(py, &e.rotation())?)?;
    Ok(d)
}

/// A robot file's values as a `dict` of its keys (links' DH or general-joint fields, inertias, the
/// armature G²·Jm per joint, limits, spheres, tool, gravity).
fn robot_dict<'py>(py: Python<'py>, robot: &Robot) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &robot.name)?;
    d.set_item("gravity", robot.gravity.to_vec())?;
    d.set_item("armature", robot.armature)?;
    let tool = PyDict::new(py);
    tool.set_item("translation", robot.tool.translation.to_vec())?;
    tool.set_item("rpy", robot.tool.rpy.to_vec())?;
    d.set_item("tool", tool)?;
    let links = PyList::empty(py);
    for link in &robot.links {
        let l = PyDict::new(py);
        l.set_item("dh", link.is_dh())?;
        l.set_item("a", link.a)?;
        l.set_item("d", link.d)?;
        l.set_item("alpha", link.alpha)?;
        l.set_item("offset", link.offset)?;
        l.set_item("origin_xyz", link.origin_xyz.map(|v| v.to_vec()))?;
        l.set_item("origin_rpy", link.origin_rpy.map(|v| v.to_vec()))?;
        l.set_item("axis", link.axis.map(|v| v.to_vec()))?;
        l.set_item("mass", link.mass)?;
        l.set_item("com", link.com.to_vec())?;
        let inertia: Matrix3<f64> = link.inertia_matrix();
        l.set_item("inertia", matrix_array(py, &inertia)?)?;
        l.set_item(
            "armature",
            if robot.armature {
                link.armature_inertia()
            } else {
                0.0
            },
        )?;
        l.set_item("q_limits", link.q_limits.to_vec())?;
        l.set_item("qd_max", link.qd_max)?;
        l.set_item("tau_max", link.tau_max)?;
        links.append(l)?;
    }
    d.set_item("links", links)?;
    let spheres = PyList::empty(py);
    for s in &robot.spheres {
        let sd = PyDict::new(py);
        sd.set_item("link", s.link)?;
        sd.set_item("center", s.center.to_vec())?;
        sd.set_item("radius", s.radius)?;
        spheres.append(sd)?;
    }
    d.set_item("spheres", spheres)?;
    Ok(d)
}

/// What a plant of the scenario needs, as plain data in the robot's base frame (``dict``): ``robot``, the
/// plant's robot (the robot file's values, with ``[disturbances.model_error]``'s masses and inertias if
/// the scenario has one; ``links[i]["inertia"]`` the 3×3 tensor about the centre of mass in link frame i,
/// ``armature`` G²·Jm or 0); ``controller_robot``, the robot file as the controller has it; ``surface``
/// (``centre``, ``semi_axes``, ``rotation`` local → base, ``stiffness`` K_e the controller believes,
/// ``plant_stiffness`` with ``stiffness_scale``, ``damping`` N·s/m and ``friction`` μ of
/// ``[disturbances.contact]``, 0 without it); ``obstacles`` (ellipsoids as the surface); ``bad_regions``
/// (``centre``, ``radius``); ``q0`` (rad); ``rate_hz``; ``substeps``; ``base`` (world ← base, ``(4, 4)``);
/// ``name``.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, dir = None))]
pub(crate) fn plant_description<'py>(
    py: Python<'py>,
    scenario: Option<&Bound<'py, PyAny>>,
    dir: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let resolved = Scenario::resolve(scenario, dir)?;
    let s = &resolved.scenario;
    let d = PyDict::new(py);
    d.set_item("name", &s.name)?;
    let plant = match &s.disturbances.model_error {
        Some(e) => e.plant_robot(&s.robot),
        None => s.robot.clone(),
    };
    d.set_item("robot", robot_dict(py, &plant)?)?;
    d.set_item("controller_robot", robot_dict(py, &s.robot)?)?;
    let surface = ellipsoid(py, &s.surface)?;
    let contact = s.disturbances.contact;
    surface.set_item("stiffness", s.surface.stiffness())?;
    surface.set_item(
        "plant_stiffness",
        contact.map_or(1.0, |c| c.stiffness_scale) * s.surface.stiffness(),
    )?;
    surface.set_item("damping", contact.map_or(0.0, |c| c.damping))?;
    surface.set_item("friction", contact.map_or(0.0, |c| c.friction))?;
    d.set_item("surface", surface)?;
    let obstacles = PyList::empty(py);
    for o in &s.obstacles {
        obstacles.append(ellipsoid(py, o)?)?;
    }
    d.set_item("obstacles", obstacles)?;
    let regions = PyList::empty(py);
    for b in &s.bad_regions {
        let r = PyDict::new(py);
        r.set_item("centre", PyArray1::from_slice(py, b.centre.as_slice()))?;
        r.set_item("radius", b.radius)?;
        regions.append(r)?;
    }
    d.set_item("bad_regions", regions)?;
    d.set_item("q0", PyArray1::from_slice(py, s.q0.q.as_slice()))?;
    d.set_item("rate_hz", s.control.rate_hz)?;
    d.set_item("substeps", s.control.substeps)?;
    d.set_item("base", matrix_array(py, &s.base.to_homogeneous())?)?;
    Ok(d)
}

/// One start of a sweep as ``surfnav sweep`` draws it (``surfnav._surfnav.draw_start``): ``scenario``
/// (a ``surfnav.Scenario`` with this start's q(0), and p_d2 with random targets; ``None`` for a start that
/// cannot run), ``id`` (``"S:K"``), ``outcome`` (``None`` to run, else the refusal's outcome) and
/// ``message``.
#[pyclass(frozen, module = "surfnav", name = "SweepStart")]
#[derive(Debug)]
pub(crate) struct SweepStart {
    drawn: Drawn,
    /// The sweep's scenario (an unrun start's row reads it).
    base: Checked,
    random_targets: bool,
}

/// Start ``index`` of the sweep of ``scenario`` with ``seed``: the very start ``surfnav sweep`` draws
/// for (S, K) with these flags (``surfnav::sweep::draw``).
#[pyfunction]
#[pyo3(signature = (scenario, seed, index, *, random_targets = false, in_target_cell = false))]
pub(crate) fn draw_start(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    seed: u64,
    index: u64,
    random_targets: bool,
    in_target_cell: bool,
) -> PyResult<SweepStart> {
    let resolved = Scenario::resolve(Some(scenario), None)?;
    let base = resolved.scenario;
    let id = StartId { seed, index };
    let drawn = py.detach(|| draw(&base, id, random_targets, in_target_cell));
    Ok(SweepStart {
        drawn,
        base,
        random_targets,
    })
}

#[pymethods]
impl SweepStart {
    /// The start's scenario, ``None`` if it cannot run.
    #[getter]
    fn scenario(&self) -> Option<Scenario> {
        match &self.drawn {
            Drawn::Run(d) => Some(Scenario {
                scenario: d.scenario.clone(),
                file: None,
            }),
            Drawn::Unrun(_) => None,
        }
    }

    /// ``"S:K"``.
    #[getter]
    fn id(&self) -> String {
        match &self.drawn {
            Drawn::Run(d) => d.id.to_string(),
            Drawn::Unrun(u) => u.id.to_string(),
        }
    }

    /// ``None`` for a start to run, else why not (``"start-refused"``, ``"target-refused"``, ``"refused"``).
    #[getter]
    fn outcome(&self) -> Option<&'static str> {
        match &self.drawn {
            Drawn::Run(_) => None,
            Drawn::Unrun(u) => Some(u.outcome.name()),
        }
    }

    /// Why it cannot run (``""`` for one to run).
    #[getter]
    fn message(&self) -> String {
        match &self.drawn {
            Drawn::Run(_) => String::new(),
            Drawn::Unrun(u) => u.message.clone(),
        }
    }

    /// The start's row of ``sweep.csv`` (``sweep_report`` takes a list of them): from its ``run`` (a
    /// ``surfnav.Run`` on any plant), or ``error`` (why the run could not be made), or for a start that
    /// cannot run, from nothing. ``wall_time_s``: the run's.
    #[pyo3(signature = (run = None, error = None, wall_time_s = 0.0))]
    fn row(
        &self,
        run: Option<PyRef<'_, Run>>,
        error: Option<String>,
        wall_time_s: f64,
    ) -> PyResult<StartRow> {
        let result = match (&self.drawn, run, error) {
            (Drawn::Unrun(u), None, None) => StartResult::unrun(&self.base, u, self.random_targets),
            (Drawn::Run(d), Some(run), None) => {
                StartResult::of_run(d, Ok(run.to_library()), wall_time_s)
            }
            (Drawn::Run(d), None, Some(e)) => StartResult::of_run(d, Err(e), wall_time_s),
            _ => {
                return Err(crate::error(
                    "row: a start to run takes its run or its error, one that cannot run neither",
                ));
            }
        };
        Ok(StartRow { result })
    }
}

/// One row of a sweep (``SweepStart.row``).
#[pyclass(frozen, module = "surfnav", name = "StartRow")]
#[derive(Debug)]
pub(crate) struct StartRow {
    result: StartResult,
}

#[pymethods]
impl StartRow {
    /// How the start ended (``sweep.csv``'s ``outcome``).
    #[getter]
    fn outcome(&self) -> &'static str {
        self.result.outcome.name()
    }

    /// Why it did not complete (``""`` if it did).
    #[getter]
    fn cause(&self) -> &'static str {
        self.result.cause.map_or("", |c| c.name())
    }
}

/// A sweep's report from rows made elsewhere (``surfnav.Sweep``, as ``surfnav.sweep`` returns it):
/// ``rows`` a list of ``StartRow`` or the texts of ``sweep.csv`` (``Sweep.csv()``) of parts of the sweep,
/// in index order; the options as ``surfnav.sweep`` takes them (``threads``: how many ran it).
#[pyfunction]
#[pyo3(signature = (scenario, rows, *, n, seed, random_targets = false, in_target_cell = false, threads = 1, wall_time_s = 0.0, scenario_file = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep_report(
    py: Python<'_>,
    scenario: &Bound<'_, PyAny>,
    rows: &Bound<'_, PyList>,
    n: u64,
    seed: u64,
    random_targets: bool,
    in_target_cell: bool,
    threads: usize,
    wall_time_s: f64,
    scenario_file: Option<String>,
) -> PyResult<Sweep> {
    let resolved = Scenario::resolve(Some(scenario), None)?;
    let mut results = Vec::new();
    for (i, item) in rows.iter().enumerate() {
        if let Ok(row) = item.cast::<StartRow>() {
            results.push(row.get().result.clone());
        } else if let Ok(text) = item.extract::<String>() {
            results.extend(results_from_csv(&text).map_err(|e| error(format!("rows[{i}]: {e}")))?);
        } else {
            return Err(error(format!(
                "rows[{i}]: expected a surfnav.StartRow or the text of a sweep.csv"
            )));
        }
    }
    if results.is_empty() {
        return Err(error("rows: no start"));
    }
    let options = SweepOptions {
        n,
        seed,
        random_targets,
        in_target_cell,
        threads: Some(threads),
    };
    let mut report = report_of(&resolved.scenario, &options, results, wall_time_s);
    report.scenario_file = scenario_file.or_else(|| resolved.file.clone());
    Sweep::new(py, report)
}
