//! `replay.html`: a run in 3-D, one self-contained page that opens offline from the run's folder.
//!
//! The page draws the arm (each link frame's chain segments and the robot file's collision spheres at the
//! frame's pose), the surface with the bad regions as patches on it, the obstacles, p_d2, the tracking
//! reference, the end-effector trace coloured by mode and the contact force as an arrow, with an orbit
//! camera, a timeline (play/pause, 0.25×–4×, the mode switches marked) and a readout of t, the mode, the
//! normal force, the tracking error and V.
//!
//! - **Data from Rust, drawing in JavaScript.** Every link frame's pose per frame comes from the plant's own
//!   forward kinematics (the generated `frames` of the run's robot, [`crate::plant::GeneratedModel`]); the
//!   page only places fixed shapes at the poses it is given, so there is no second kinematics in it. The
//!   data is one JSON blob in the page ([`data`]).
//! - **Decimated** to [`FRAMES_PER_SECOND`] frames per simulated second (plus the first period of each
//!   mode, so the trace changes colour where the mode does), rounded to 10 µm and 10⁻⁵ of a unit
//!   quaternion: the eye needs no more, and the paper's run stays well under 3 MB.
//! - **three.js** (`vendor/three/`, one pinned version with its MIT licence) is embedded as `data:` modules
//!   of an import map ([`page`]): nothing loads from the network or from another file.
//! - **What it is made from**: the records of the run and its [`ReplayScene`], which `surfnav run` writes
//!   beside the log as `scene.json` so that `surfnav replay DIR` can make the page again from the folder
//!   alone ([`remake`], reading `log.csv` with [`read_log`]).
//!
//! The page exposes `window.surfnav` for tests (`tests/suite/replay_browser.rs`): `setTime(t)`,
//! `endEffectorScreen(t)`, `traceEnd(t)`, `camera()` and `coverage(t)` (docs/replay.md).

mod data;
mod log_csv;
mod page;
mod robot;
mod scene;

use std::fs;
use std::path::{Path, PathBuf};

use crate::simulation::log::LogRecord;

pub use data::{FRAMES_PER_SECOND, frame_indices};
pub use log_csv::read_log;
pub use page::page;
pub use robot::{RobotGeometry, Segment, SphereOnFrame};
pub use scene::{Ball, ReplayScene, SceneEllipsoid, SceneError, SceneFrame};

use super::{ReportError, atomic};

/// The page's file name in a run's folder.
pub const PAGE: &str = "replay.html";

/// The scene's file name in a run's folder (what `surfnav replay` needs beside `log.csv`).
pub const SCENE: &str = "scene.json";

/// Why a replay page could not be made. Each message is one line naming the file at fault.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// A file of the run could not be read.
    #[error("{}: {error}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the file system said.
        error: std::io::Error,
    },
    /// `log.csv` is not a log `surfnav run` wrote, or a row of it is damaged.
    #[error("{}: {message}", path.display())]
    Log {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line and the column.
        message: String,
    },
    /// `scene.json` is not a scene `surfnav run` wrote.
    #[error("{}: {error}", path.display())]
    Scene {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        error: SceneError,
    },
    /// The records and the scene do not make a page (no records, a robot without generated kinematics).
    #[error("{0}")]
    Data(String),
    /// The page could not be written.
    #[error(transparent)]
    Write(#[from] ReportError),
}

/// Writes `scene.json` and, if `with_page`, `replay.html` into `dir` (which exists: [`super::write_report`]
/// made it), each whole or not at all, and returns the files written. The page is made before anything is
/// written, so a page that cannot be made leaves neither file. Without the page, a `replay.html` an earlier
/// run left in `dir` is removed: it would show another run than the folder's log.
pub fn write(
    dir: &Path,
    records: &[LogRecord],
    scene: &ReplayScene,
    with_page: bool,
) -> Result<Vec<PathBuf>, ReplayError> {
    let html = with_page.then(|| page(records, scene)).transpose()?;
    let path = dir.join(SCENE);
    let json = serde_json::to_vec_pretty(scene).map_err(|e| ReportError::Render {
        path: path.clone(),
        message: e.to_string(),
    })?;
    let mut written = vec![atomic::write(&path, &json)?];
    let page_path = dir.join(PAGE);
    match html {
        Some(html) => written.push(atomic::write(&page_path, html.as_bytes())?),
        None => match fs::remove_file(&page_path) {
            Err(error) if error.kind() != std::io::ErrorKind::NotFound => {
                return Err(ReportError::Write {
                    path: page_path,
                    error,
                }
                .into());
            }
            _ => {}
        },
    }
    Ok(written)
}

/// `surfnav replay DIR`: makes `DIR/replay.html` again from `DIR/log.csv` and `DIR/scene.json` and returns
/// its path and size in bytes. A missing or damaged file is an error naming it, and leaves the folder as
/// it was (an older page included).
pub fn remake(dir: &Path) -> Result<(PathBuf, usize), ReplayError> {
    let scene_path = dir.join(SCENE);
    let text = fs::read_to_string(&scene_path).map_err(|error| ReplayError::Read {
        path: scene_path.clone(),
        error,
    })?;
    let scene = ReplayScene::from_json(&text).map_err(|error| ReplayError::Scene {
        path: scene_path,
        error,
    })?;
    let records = read_log(&dir.join("log.csv"))?;
    let html = page(&records, &scene)?;
    let path = atomic::write(&dir.join(PAGE), html.as_bytes())?;
    Ok((path, html.len()))
}
