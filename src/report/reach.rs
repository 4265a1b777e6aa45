//! `reach.csv` of `surfnav place`: one row per surface point, world frame.

use std::fs;
use std::path::{Path, PathBuf};

use super::{ReportError, atomic};
use crate::scenario::{PointStatus, Reach};

/// The header: the point on g′ (m), its outward normal, what it is from the base, the singularity cells
/// that reach it (`+++ ++-`, empty unless reachable) and the best joint-limit margin (rad) and σ_min there.
const HEADER: [&str; 10] = [
    "x_m",
    "y_m",
    "z_m",
    "nx",
    "ny",
    "nz",
    "status",
    "cells",
    "limit_margin_rad",
    "sigma_min",
];

/// Writes `reach.csv` into `dir` (created if missing), whole or not at all.
pub fn write_reach_csv(dir: &Path, reach: &Reach) -> Result<PathBuf, ReportError> {
    fs::create_dir_all(dir).map_err(|error| ReportError::CreateDir {
        dir: dir.to_path_buf(),
        error,
    })?;
    let path = dir.join("reach.csv");
    let render = |e: csv::Error| ReportError::Render {
        path: path.clone(),
        message: e.to_string(),
    };
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(HEADER).map_err(render)?;
    for p in &reach.points {
        let cells = match &p.status {
            PointStatus::Reachable(cells) => cells
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(" "),
            _ => String::new(),
        };
        let (margin, sigma) = p.best.map_or((String::new(), String::new()), |(m, s)| {
            (m.to_string(), s.to_string())
        });
        let mut row: Vec<String> = p
            .position
            .iter()
            .chain(&p.normal)
            .map(ToString::to_string)
            .collect();
        row.extend([p.status.name().to_owned(), cells, margin, sigma]);
        writer.write_record(&row).map_err(render)?;
    }
    let bytes = writer.into_inner().map_err(|e| ReportError::Render {
        path: path.clone(),
        message: e.to_string(),
    })?;
    atomic::write(&path, &bytes)
}
