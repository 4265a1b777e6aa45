//! The report of a closed-loop run: what a person reads after `surfnav run`.
//!
//! [`write_report`] writes, into one directory,
//! - `summary.json`: the [`Summary`], pretty-printed;
//! - `log.csv`: one row per [`LogRecord`], the header naming each column's unit;
//! - the figures, each as PNG and as SVG, that reproduce the paper's §VI: the 3-D scene (Figs. 5–6, an
//!   overall view and one zoomed on the surface), the end-effector position (Fig. 7), the joint angles
//!   (Fig. 8), the tracking error with its ±ε band (Fig. 9), and three the paper does not have but a run
//!   needs: the normal force against F^d, the mode timeline and the Lyapunov function V(t).
//!
//! [`summary_table`] is the short table `surfnav run` prints; [`write_reach_csv`] writes `surfnav place`'s
//! `reach.csv`.
//!
//! Every file is written whole or not at all: its bytes are produced in memory, written to a temporary
//! name in the same directory and renamed into place, so an interrupted or failed report never leaves a
//! half-written file that looks like a finished one.
//!
//! Figures are decimated for drawing (a 60 s run at 1 kHz is 60,000 records per series), keeping each
//! bucket's extremes so that no spike disappears; `log.csv` keeps every record. Non-finite values are
//! written to the CSV as they are (`NaN`, `inf`) and left out of the figures, where a line breaks at them.

mod atomic;
mod csvlog;
mod figures;
mod reach;
pub mod replay;
mod scene;
mod series;
mod style;
pub mod sweep;
mod table;

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::simulation::log::{LogRecord, Summary, WorldGeometry};

pub use reach::write_reach_csv;
pub use table::summary_table;

/// Why a report could not be written. Each message is one line naming the file (or directory) at fault.
#[derive(Debug, Error)]
pub enum ReportError {
    /// The report directory does not exist and could not be created.
    #[error("cannot create the report directory {}: {error}", dir.display())]
    CreateDir {
        /// The directory.
        dir: PathBuf,
        /// What the file system said.
        error: io::Error,
    },
    /// A file could not be written or renamed into place.
    #[error("cannot write {}: {error}", path.display())]
    Write {
        /// The file that was being written.
        path: PathBuf,
        /// What the file system said.
        error: io::Error,
    },
    /// A file's content could not be produced (serialising, drawing or encoding it failed).
    #[error("cannot produce {}: {message}", path.display())]
    Render {
        /// The file that was being produced.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// Writes the report of a run into `dir` (created if missing) and returns the files written, in order:
/// `summary.json`, `log.csv`, then each figure as `NAME.png` and `NAME.svg`.
///
/// The figures are `scene_3d`, `scene_3d_surface`, `position`, `joints`, `tracking_error`,
/// `normal_force`, `modes` and `lyapunov`. An empty `records` still gives every file (the figures say
/// there is nothing to draw). On the first failure it stops and returns an error naming that file; the
/// files written before it are complete, and no partial file is left behind.
pub fn write_report(
    dir: &Path,
    records: &[LogRecord],
    summary: &Summary,
    geometry: &WorldGeometry,
) -> Result<Vec<PathBuf>, ReportError> {
    fs::create_dir_all(dir).map_err(|error| ReportError::CreateDir {
        dir: dir.to_path_buf(),
        error,
    })?;
    let mut written = Vec::new();

    // The data first: if a figure fails, the numbers are already safe.
    let path = dir.join("summary.json");
    let json = serde_json::to_vec_pretty(summary).map_err(|e| ReportError::Render {
        path: path.clone(),
        message: e.to_string(),
    })?;
    written.push(atomic::write(&path, &json)?);

    let path = dir.join("log.csv");
    let csv = csvlog::to_csv(records).map_err(|message| ReportError::Render {
        path: path.clone(),
        message,
    })?;
    written.push(atomic::write(&path, &csv)?);

    style::register_fonts();
    let figures = figures::Figures::new(records, geometry);
    let scenes = scene::Scenes::new(records, geometry);
    emit(dir, "scene_3d", &scenes.overall, &mut written)?;
    emit(dir, "scene_3d_surface", &scenes.surface, &mut written)?;
    emit(dir, "position", &figures.position, &mut written)?;
    emit(dir, "joints", &figures.joints, &mut written)?;
    emit(dir, "tracking_error", &figures.tracking_error, &mut written)?;
    emit(dir, "normal_force", &figures.normal_force, &mut written)?;
    emit(dir, "modes", &figures.modes, &mut written)?;
    emit(dir, "lyapunov", &figures.lyapunov, &mut written)?;
    Ok(written)
}

/// One panel of [`write_force_comparison`]: its title, and each run's label and records.
#[derive(Debug, Clone)]
pub struct ForcePanel<'a> {
    /// The panel's title.
    pub title: &'a str,
    /// Each run's label and records.
    pub runs: Vec<(&'a str, &'a [LogRecord])>,
}

/// Writes `NAME.png` and `NAME.svg` into `dir` (created if missing): the normal force of several runs against
/// time, one panel per group (its title, then each run's label and records), F^d dashed. Returns the
/// files written; every file is written whole or not at all, as by [`write_report`].
pub fn write_force_comparison(
    dir: &Path,
    name: &str,
    groups: &[ForcePanel<'_>],
) -> Result<Vec<PathBuf>, ReportError> {
    fs::create_dir_all(dir).map_err(|error| ReportError::CreateDir {
        dir: dir.to_path_buf(),
        error,
    })?;
    style::register_fonts();
    let mut written = Vec::new();
    emit(dir, name, &figures::force_panels(groups), &mut written)?;
    Ok(written)
}

/// Draws one figure as `NAME.png` and `NAME.svg` in `dir`, appending the paths to `written`.
fn emit<F: style::Figure>(
    dir: &Path,
    name: &str,
    figure: &F,
    written: &mut Vec<PathBuf>,
) -> Result<(), ReportError> {
    let path = dir.join(format!("{name}.png"));
    let png = style::render_png(figure).map_err(|message| ReportError::Render {
        path: path.clone(),
        message,
    })?;
    written.push(atomic::write(&path, &png)?);

    let path = dir.join(format!("{name}.svg"));
    let svg = style::render_svg(figure).map_err(|message| ReportError::Render {
        path: path.clone(),
        message,
    })?;
    written.push(atomic::write(&path, svg.as_bytes())?);
    Ok(())
}
