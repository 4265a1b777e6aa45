//! `surfnav._surfnav`: the native half of the Python package `surfnav` (python/surfnav/__init__.py
//! re-exports it). A thin layer over surfnav's high-level API: [`Scenario::load`] and
//! [`Scenario::from_toml_str`], [`simulation::run`], [`sweep::sweep`] and [`sweep::sweep_range`],
//! [`ModelTerms`] and the free functions of `surfnav-generated`, with NumPy arrays in and out.
//!
//! Every error, the library's or a bad input's (an array of the wrong shape, a non-finite value, an unknown
//! robot), is a `surfnav.SurfnavError` (a `ValueError`) carrying one line: the library's errors with the
//! message the command line prints after `error: `.
//!
//! [`Scenario::load`]: surfnav::scenario::Scenario::load
//! [`Scenario::from_toml_str`]: surfnav::scenario::Scenario::from_toml_str
//! [`simulation::run`]: surfnav::simulation::run
//! [`sweep::sweep`]: surfnav::sweep::sweep
//! [`sweep::sweep_range`]: surfnav::sweep::sweep_range
//! [`ModelTerms`]: surfnav::robot::model::ModelTerms

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

mod arrays;
mod controller;
mod external;
mod generated;
mod json;
mod model;
mod run;
mod scenario;
mod sweep;

create_exception!(
    surfnav,
    SurfnavError,
    PyValueError,
    "An error of surfnav or of its inputs, with a one-line message (the library's errors read as \
     `surfnav` on the command line prints them after `error: `)."
);

/// A [`SurfnavError`] with `message`.
pub(crate) fn error(message: impl Into<String>) -> PyErr {
    SurfnavError::new_err(message.into())
}

/// `e`'s message and its causes', joined by ": " as the command line prints them (anyhow's alternate
/// form).
pub(crate) fn message_of(e: &(dyn std::error::Error + 'static)) -> String {
    let mut message = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        message.push_str(": ");
        message.push_str(&c.to_string());
        cause = c.source();
    }
    message
}

/// A [`SurfnavError`] with [`message_of`] `e`.
pub(crate) fn library_error(e: &(dyn std::error::Error + 'static)) -> PyErr {
    error(message_of(e))
}

#[pymodule]
fn _surfnav(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("SurfnavError", py.get_type::<SurfnavError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("NQ", surfnav::robot::model::NQ)?;
    m.add("PAPER_TOML", surfnav::scenario::PAPER_TOML)?;
    m.add("MODES", run::MODES)?;
    m.add(
        "FAULT_KINDS",
        surfnav::simulation::log::FaultSet::KINDS
            .iter()
            .map(|(_, name)| *name)
            .collect::<Vec<_>>(),
    )?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<run::Run>()?;
    m.add_class::<sweep::Sweep>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(model::model, m)?)?;
    m.add_class::<controller::Controller>()?;
    m.add_class::<controller::ExternalLoop>()?;
    m.add_class::<external::SweepStart>()?;
    m.add_class::<external::StartRow>()?;
    m.add_function(wrap_pyfunction!(external::plant_description, m)?)?;
    m.add_function(wrap_pyfunction!(external::draw_start, m)?)?;
    m.add_function(wrap_pyfunction!(external::sweep_report, m)?)?;
    let generated = PyModule::new(py, "generated")?;
    generated::register(&generated)?;
    m.add_submodule(&generated)?;
    Ok(())
}
