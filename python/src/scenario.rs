//! `surfnav.Scenario`: a checked scenario, read once from a file or from TOML text, to run, sweep or take
//! the generated functions' parameter vector from.

use std::path::PathBuf;

use nalgebra::SVector;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyString;
use surfnav::robot::model::NQ;
use surfnav::scenario::Scenario as Checked;

use crate::arrays::{Input, Rows, matrix_array, type_name};
use crate::{error, library_error};

/// A checked scenario (``surfnav.Scenario(path_or_toml=None, *, dir=None)``).
///
/// ``path_or_toml`` is ``None`` (the paper's scenario, embedded), a path (``str`` or ``os.PathLike``) of
/// a scenario file, or the TOML text itself (a ``str`` with a newline or a ``=``). A relative robot file
/// is read from the file's folder, or for TOML text from ``dir`` (default: the current folder). Raises
/// ``SurfnavError`` with the line the command line prints when the scenario is not accepted.
#[pyclass(frozen, module = "surfnav", name = "Scenario")]
#[derive(Debug)]
pub(crate) struct Scenario {
    pub(crate) scenario: Checked,
    /// The file it was read from, as given (`None`: TOML text or the paper's).
    pub(crate) file: Option<String>,
}

/// Where a scenario comes from.
enum Source {
    Paper,
    File(PathBuf),
    Text(String),
}

/// Whether `text` is TOML rather than a file name: scenario files have many lines and keys.
fn is_toml_text(text: &str) -> bool {
    text.contains('\n') || text.contains('=')
}

fn source_of(value: Option<&Bound<'_, PyAny>>) -> PyResult<Source> {
    let Some(value) = value.filter(|v| !v.is_none()) else {
        return Ok(Source::Paper);
    };
    if value.is_instance_of::<PyString>() {
        let text: String = value.extract()?;
        return Ok(if is_toml_text(&text) {
            Source::Text(text)
        } else {
            Source::File(PathBuf::from(text))
        });
    }
    value.extract::<PathBuf>().map(Source::File).map_err(|_| {
        error(format!(
            "scenario: expected None, a surfnav.Scenario, a path or TOML text, got {}",
            type_name(value)
        ))
    })
}

impl Scenario {
    /// Reads and checks the scenario `value` stands for (class documentation); `dir` for TOML text.
    pub(crate) fn read(
        value: Option<&Bound<'_, PyAny>>,
        dir: Option<PathBuf>,
    ) -> PyResult<Scenario> {
        Ok(match source_of(value)? {
            Source::Paper => Scenario {
                scenario: Checked::paper().map_err(|e| library_error(&e))?,
                file: None,
            },
            Source::File(path) => Scenario {
                scenario: Checked::load(&path).map_err(|e| library_error(&e))?,
                file: Some(path.display().to_string()),
            },
            Source::Text(text) => Scenario {
                scenario: Checked::from_toml_str(&text, dir.as_deref())
                    .map_err(|e| library_error(&e))?,
                file: None,
            },
        })
    }

    /// The scenario `value` stands for: a `surfnav.Scenario` as it is, or one read by [`Scenario::read`].
    pub(crate) fn resolve(
        value: Option<&Bound<'_, PyAny>>,
        dir: Option<PathBuf>,
    ) -> PyResult<Scenario> {
        if let Some(given) = value.and_then(|v| v.cast::<Scenario>().ok()) {
            let given = given.get();
            return Ok(Scenario {
                scenario: given.scenario.clone(),
                file: given.file.clone(),
            });
        }
        Scenario::read(value, dir)
    }
}

#[pymethods]
impl Scenario {
    #[new]
    #[pyo3(signature = (path_or_toml = None, *, dir = None))]
    fn new(path_or_toml: Option<&Bound<'_, PyAny>>, dir: Option<PathBuf>) -> PyResult<Self> {
        Scenario::read(path_or_toml, dir)
    }

    /// The scenario's short name (``"paper"``).
    #[getter]
    fn name(&self) -> &str {
        &self.scenario.name
    }

    /// Its one-line description.
    #[getter]
    fn description(&self) -> &str {
        &self.scenario.description
    }

    /// The file it was read from, as given (``None`` for TOML text and the embedded paper's scenario).
    #[getter]
    fn file(&self) -> Option<&str> {
        self.file.as_deref()
    }

    /// The generated navigation functions' parameter vector of this scene, ``(172,)``, in the robot's
    /// base frame (layout: ``surfnav.generated.PARAMS``).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.scenario.params.0)
    }

    /// q(0), the start's joint angles, rad, ``(6,)``.
    #[getter]
    fn q0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.scenario.q0.q.as_slice())
    }

    /// q*, the branch at (p_d2, R_d2) in q(0)'s singularity cell that the navigation functions' joint
    /// term pulls to, rad, ``(6,)``.
    #[getter]
    fn q_star<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.scenario.q_surface_target.q.as_slice())
    }

    /// The robot's base in the world frame (world ← base), homogeneous ``(4, 4)``, m: the log and the
    /// summary are in the world frame, the generated functions in the base frame.
    #[getter]
    fn base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        matrix_array(py, &self.scenario.base.to_homogeneous())
    }

    /// The same scenario started from the joint angles ``q`` (rad, ``(6,)``, finite) instead of its start,
    /// checked as a file's ``targets.start.q`` is (joint limits, collisions, the free space of mode Φ).
    /// Raises ``SurfnavError`` with the command line's line if the start is refused.
    fn with_start_q(&self, py: Python<'_>, q: &Bound<'_, PyAny>) -> PyResult<Scenario> {
        let q = Input::<NQ>::new(py, "q", q)?;
        if q.rows().is_some() {
            return Err(error(format!("q: expected shape ({NQ},), one start")));
        }
        let q0 = SVector::<f64, NQ>::from_column_slice(q.row(0));
        let scenario = py
            .detach(|| self.scenario.with_start(q0))
            .map_err(|e| library_error(&e))?;
        Ok(Scenario {
            scenario,
            file: self.file.clone(),
        })
    }

    /// The longest a run of it lasts, s (every phase at its progress cap).
    #[getter]
    fn horizon_s(&self) -> f64 {
        self.scenario.horizon()
    }

    fn __repr__(&self) -> String {
        match &self.file {
            Some(file) => format!("surfnav.Scenario({file:?}, name={:?})", self.scenario.name),
            None => format!("surfnav.Scenario(name={:?})", self.scenario.name),
        }
    }
}
