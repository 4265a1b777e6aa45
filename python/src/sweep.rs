//! `surfnav.sweep`: N random starts of a scenario in parallel, as `surfnav sweep` runs them, and its
//! `surfnav.Sweep`: the figures as a dict (`summary.json`'s), one row per start as NumPy columns
//! (`sweep.csv`'s), the table the command prints.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyRange, PyRangeMethods};
use surfnav::report::sweep::write_sweep_report;
use surfnav::sweep::{StartResult, SweepOptions, SweepReport, sweep as run_sweep, sweep_range};

use crate::arrays::{f64_array, rows_array, str_array};
use crate::scenario::Scenario;
use crate::{error, json, library_error, message_of};

/// The starts to run: a `range` (step 1) or a `(start, stop)` pair.
fn starts_of(value: &Bound<'_, PyAny>, n: u64) -> PyResult<std::ops::Range<u64>> {
    let (lo, hi) = if let Ok(range) = value.cast::<PyRange>() {
        if range.step()? != 1 {
            return Err(error("starts: a range with step 1 is expected"));
        }
        (range.start()?, range.stop()?)
    } else {
        value
            .extract::<(isize, isize)>()
            .map_err(|_| error("starts: expected a range or a (start, stop) pair of integers"))?
    };
    if lo < 0 || hi as i128 > i128::from(n) || lo >= hi {
        return Err(error(format!(
            "starts: expected start < stop within 0 … n = {n}, got {lo} … {hi}"
        )));
    }
    Ok(lo as u64..hi as u64)
}

/// Runs N random starts of a scenario in parallel and returns its ``Sweep``, as ``surfnav sweep`` does
/// (without writing files: ``Sweep.write_report`` does).
///
/// ``scenario`` as for ``surfnav.run``. ``n``: the number of starts N (≥ 1); ``seed``: S, start K of
/// the sweep depends on (S, K) alone; ``random_targets``: a random p_d2 per start; ``in_target_cell``:
/// starts only in the singularity cell of p_d2's branch; ``threads``: worker threads (default: one per
/// core); ``starts``: only these starts of the N (a ``range`` or ``(start, stop)``), the same rows the
/// whole sweep gives them, as the shards of ``surfnav sweep --shard`` are. A start that cannot run is a
/// row of its own, never an error. Raises ``SurfnavError`` for a refused scenario or bad arguments.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, n, seed = 1, random_targets = false, in_target_cell = false, threads = None, starts = None, dir = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn sweep(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    n: u64,
    seed: u64,
    random_targets: bool,
    in_target_cell: bool,
    threads: Option<usize>,
    starts: Option<&Bound<'_, PyAny>>,
    dir: Option<PathBuf>,
) -> PyResult<Sweep> {
    if n == 0 {
        return Err(error("n: the number of starts must be at least 1, got 0"));
    }
    if threads == Some(0) {
        return Err(error("threads: must be at least 1, got 0"));
    }
    let range = starts.map(|s| starts_of(s, n)).transpose()?;
    let resolved = Scenario::resolve(scenario, dir)?;
    let options = SweepOptions {
        n,
        seed,
        random_targets,
        in_target_cell,
        threads,
    };
    let report = py
        .detach(|| {
            let progress = |_: &StartResult| {};
            let mut report = match range {
                Some(range) => sweep_range(&resolved.scenario, &options, range, &progress),
                None => run_sweep(&resolved.scenario, &options, &progress),
            }?;
            report.scenario_file.clone_from(&resolved.file);
            Ok::<_, surfnav::sweep::SweepError>(report)
        })
        .map_err(|e| library_error(&e))?;
    Sweep::new(py, report)
}

/// A finished sweep (``surfnav.sweep``): ``summary``, ``starts``, ``table()``, ``csv()``,
/// ``write_report(dir)``.
#[pyclass(frozen, module = "surfnav", name = "Sweep")]
#[derive(Debug)]
pub(crate) struct Sweep {
    /// The sweep's figures, as its ``summary.json`` has them (``dict``: rates of the runnable starts,
    /// outcomes, causes, cells, percentiles, clearances, collisions, ...).
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// One row per start, in index order, as ``sweep.csv`` has them, as a ``dict`` of NumPy columns:
    /// ``k``, ``seed``, ``start`` (``"S:K"``), ``start_draws``, ``target_draws``, ``q0`` (rad,
    /// ``(N, 6)``), ``p0``, ``pd2`` (m, world frame, ``(N, 3)``), ``pd2_rpy`` (rad, ``(N, 3)``),
    /// ``cell``, ``target_cell``, ``outcome``, ``cause`` (strings, ``""`` for none), the times
    /// ``t_switch_s``, ``t_converged_s``, ``t_tracking_start_s``, ``sim_time_s`` (s, NaN for none),
    /// ``switches``, ``final_position_error_m``, ``final_orientation_error_rad``,
    /// ``final_normal_force_n``, ``tracking_max_error_m``, ``min_clearance_m``, ``min_clearance_pair``,
    /// ``end_surface_distance_m``, ``end_joint_speed_rad_s``, ``end_limit_joint``,
    /// ``end_limit_margin_rad``, ``collisions``, ``lyapunov_increases``, ``saturated_periods``,
    /// ``end_saturated_share``, ``p1_waits``, ``error`` and ``wall_time_s`` (s, not in ``sweep.csv``).
    #[pyo3(get)]
    starts: Py<PyAny>,
    report: SweepReport,
}

fn u64_array(py: Python<'_>, values: impl IntoIterator<Item = u64>) -> Bound<'_, PyAny> {
    PyArray1::from_vec(py, values.into_iter().collect()).into_any()
}

/// A float column of the starts: its name and how a row gives it.
type FloatColumn = (&'static str, fn(&StartResult) -> f64);

fn columns<'py>(py: Python<'py>, r: &[StartResult]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let time = |f: fn(&StartResult) -> Option<f64>| {
        f64_array(py, r.iter().map(|x| f(x).unwrap_or(f64::NAN)))
    };
    d.set_item("k", u64_array(py, r.iter().map(|x| x.id.index)))?;
    d.set_item("seed", u64_array(py, r.iter().map(|x| x.id.seed)))?;
    d.set_item("start", str_array(py, r.iter().map(|x| x.id.to_string()))?)?;
    d.set_item(
        "start_draws",
        u64_array(py, r.iter().map(|x| u64::from(x.start_draws))),
    )?;
    d.set_item(
        "target_draws",
        u64_array(py, r.iter().map(|x| u64::from(x.target_draws))),
    )?;
    d.set_item("q0", rows_array(py, r.iter().map(|x| x.q0))?)?;
    d.set_item("p0", rows_array(py, r.iter().map(|x| x.start_position))?)?;
    d.set_item("pd2", rows_array(py, r.iter().map(|x| x.surface_target))?)?;
    d.set_item(
        "pd2_rpy",
        rows_array(py, r.iter().map(|x| x.surface_target_rpy))?,
    )?;
    let cell = |c: &Option<surfnav::robot::cell::SingularityCell>| {
        c.map(|c| c.to_string()).unwrap_or_default()
    };
    d.set_item("cell", str_array(py, r.iter().map(|x| cell(&x.cell)))?)?;
    d.set_item(
        "target_cell",
        str_array(py, r.iter().map(|x| cell(&x.target_cell)))?,
    )?;
    d.set_item(
        "outcome",
        str_array(py, r.iter().map(|x| x.outcome.to_string()))?,
    )?;
    d.set_item(
        "cause",
        str_array(
            py,
            r.iter()
                .map(|x| x.cause.map(|c| c.to_string()).unwrap_or_default()),
        )?,
    )?;
    d.set_item("t_switch_s", time(|x| x.t_switch_s))?;
    d.set_item("t_converged_s", time(|x| x.t_converged_s))?;
    d.set_item("t_tracking_start_s", time(|x| x.t_tracking_start_s))?;
    d.set_item("sim_time_s", f64_array(py, r.iter().map(|x| x.sim_time_s)))?;
    d.set_item(
        "switches",
        u64_array(py, r.iter().map(|x| u64::from(x.switches))),
    )?;
    let floats: [FloatColumn; 10] = [
        ("final_position_error_m", |x| x.final_position_error_m),
        ("final_orientation_error_rad", |x| {
            x.final_orientation_error_rad
        }),
        ("final_normal_force_n", |x| x.final_normal_force_n),
        ("tracking_max_error_m", |x| x.tracking_max_error_m),
        ("min_clearance_m", |x| x.min_clearance_m),
        ("end_surface_distance_m", |x| x.end_surface_distance_m),
        ("end_joint_speed_rad_s", |x| x.end_joint_speed_rad_s),
        ("end_limit_margin_rad", |x| x.end_limit_margin_rad),
        ("end_saturated_share", |x| x.end_saturated_share),
        ("wall_time_s", |x| x.wall_time_s),
    ];
    for (name, f) in floats {
        d.set_item(name, f64_array(py, r.iter().map(f)))?;
    }
    d.set_item(
        "min_clearance_pair",
        str_array(py, r.iter().map(|x| x.min_clearance_pair.as_str()))?,
    )?;
    d.set_item(
        "end_limit_joint",
        u64_array(py, r.iter().map(|x| x.end_limit_joint as u64)),
    )?;
    d.set_item("collisions", u64_array(py, r.iter().map(|x| x.collisions)))?;
    d.set_item(
        "lyapunov_increases",
        u64_array(py, r.iter().map(|x| x.lyapunov_increases)),
    )?;
    d.set_item(
        "saturated_periods",
        u64_array(py, r.iter().map(|x| x.saturated_periods)),
    )?;
    d.set_item("p1_waits", u64_array(py, r.iter().map(|x| x.p1_waits)))?;
    d.set_item(
        "error",
        str_array(py, r.iter().map(|x| x.error.clone().unwrap_or_default()))?,
    )?;
    Ok(d)
}

impl Sweep {
    pub(crate) fn new(py: Python<'_>, report: SweepReport) -> PyResult<Sweep> {
        Ok(Sweep {
            summary: json::serialize(py, &report.stats())?.unbind(),
            starts: columns(py, &report.results)?.into_any().unbind(),
            report,
        })
    }
}

#[pymethods]
impl Sweep {
    /// The number of starts in it.
    fn __len__(&self) -> usize {
        self.report.results.len()
    }

    /// The table ``surfnav sweep`` prints (``str``).
    fn table(&self) -> String {
        self.report.table()
    }

    /// The text of ``sweep.csv`` (``str``).
    fn csv(&self) -> PyResult<String> {
        self.report.csv().map_err(error)
    }

    /// Writes what ``surfnav sweep --out DIR`` writes into ``dir`` (created if missing): ``summary.json``,
    /// ``sweep.csv`` and the figures as PNG and SVG. Returns the paths written (``list[str]``).
    fn write_report(&self, py: Python<'_>, dir: PathBuf) -> PyResult<Vec<String>> {
        let written = py
            .detach(|| write_sweep_report(&dir, &self.report))
            .map_err(|e| error(message_of(&e)))?;
        Ok(written.iter().map(|p| p.display().to_string()).collect())
    }

    fn __repr__(&self) -> String {
        format!(
            "<surfnav.Sweep of {:?}: {} starts, seed {}>",
            self.report.scenario,
            self.report.results.len(),
            self.report.options.seed
        )
    }
}
