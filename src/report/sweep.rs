//! The report of a sweep ([`crate::sweep`]): `summary.json` (the [`SweepStats`]), `sweep.csv` (one row
//! per start) and the histogram of the time to converge, `time_to_converge.png` and `.svg`, each file
//! written whole or not at all, as [`super::write_report`] writes a run's.

use std::fs;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style::{DrawError, FONT, Figure, LABEL_SIZE, TICK_SIZE, TITLE_SIZE, draw_note};
use super::{ReportError, atomic, emit, style};
use crate::sweep::{Percentiles, SweepReport, SweepStats};

const SIZE: (u32, u32) = (1200, 700);

/// Writes the report of `sweep` into `dir` (created if missing) and returns the files written, in order:
/// `summary.json`, `sweep.csv`, `time_to_converge.png`, `time_to_converge.svg`.
pub fn write_sweep_report(dir: &Path, sweep: &SweepReport) -> Result<Vec<PathBuf>, ReportError> {
    fs::create_dir_all(dir).map_err(|error| ReportError::CreateDir {
        dir: dir.to_path_buf(),
        error,
    })?;
    let mut written = Vec::new();
    let stats = sweep.stats();

    let path = dir.join("summary.json");
    let json = serde_json::to_vec_pretty(&stats).map_err(|e| ReportError::Render {
        path: path.clone(),
        message: e.to_string(),
    })?;
    written.push(atomic::write(&path, &json)?);

    let path = dir.join("sweep.csv");
    let csv = sweep.csv().map_err(|message| ReportError::Render {
        path: path.clone(),
        message,
    })?;
    written.push(atomic::write(&path, csv.as_bytes())?);

    style::register_fonts();
    emit(
        dir,
        "time_to_converge",
        &Histogram::new(sweep, &stats),
        &mut written,
    )?;
    Ok(written)
}

/// One sample drawn as bars.
struct Sample {
    label: String,
    color: RGBColor,
    counts: Vec<u32>,
}

/// The histogram of the times to reach the surface and to converge, with the percentiles of the latter.
struct Histogram {
    title: String,
    /// Bin edges, s (one more than each sample's counts).
    edges: Vec<f64>,
    samples: Vec<Sample>,
    percentiles: Option<Percentiles>,
}

impl Histogram {
    fn new(sweep: &SweepReport, stats: &SweepStats) -> Self {
        let n = sweep.results.len();
        let converge: Vec<f64> = sweep
            .results
            .iter()
            .filter_map(|r| r.t_converged_s)
            .filter(|t| t.is_finite())
            .collect();
        let surface: Vec<f64> = sweep
            .results
            .iter()
            .filter_map(|r| r.t_switch_s)
            .filter(|t| t.is_finite())
            .collect();
        let all = || converge.iter().chain(&surface).copied();
        let lo = all().fold(f64::INFINITY, f64::min).min(0.0);
        let hi = all().fold(f64::NEG_INFINITY, f64::max);
        // Twice the square-root rule's √n bins (both samples share them, and the earlier times are the
        // denser ones), 10 to 60, from 0 s to 5 % past the latest time.
        let bins =
            (2 * (converge.len().max(surface.len()) as f64).sqrt().ceil() as usize).clamp(10, 60);
        let hi = if hi.is_finite() && hi > lo {
            lo + (hi - lo) * 1.05
        } else {
            lo + 1.0
        };
        let width = (hi - lo) / bins as f64;
        let edges: Vec<f64> = (0..=bins).map(|i| lo + width * i as f64).collect();
        let count = |values: &[f64]| {
            let mut counts = vec![0u32; bins];
            for &v in values {
                counts[(((v - lo) / width) as usize).min(bins - 1)] += 1;
            }
            counts
        };
        Histogram {
            title: format!(
                "Sweep of {}: {n} starts, seed {}; {} converged, {} reached the surface",
                sweep.scenario,
                sweep.options.seed,
                converge.len(),
                surface.len()
            ),
            samples: vec![
                Sample {
                    label: "reached the surface (Φ → B)".into(),
                    color: RGBColor(0, 70, 220),
                    counts: count(&surface),
                },
                Sample {
                    label: "converged to p_d2 (mode B)".into(),
                    color: RGBColor(220, 20, 30),
                    counts: count(&converge),
                },
            ],
            edges,
            percentiles: stats.time_to_converge_s,
        }
    }
}

impl Figure for Histogram {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&WHITE)?;
        let total: u32 = self.samples.iter().flat_map(|s| &s.counts).sum();
        if total == 0 {
            root.titled(&self.title, (FONT, TITLE_SIZE))?;
            return draw_note(root, "no start reached the surface: nothing to draw");
        }
        let top = self
            .samples
            .iter()
            .flat_map(|s| s.counts.iter().copied())
            .max()
            .unwrap_or(1);
        let y_max = f64::from(top) * 1.1;
        let (x0, x1) = (self.edges[0], self.edges[self.edges.len() - 1]);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, TITLE_SIZE))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, 0.0..y_max)?;
        chart
            .configure_mesh()
            .x_desc("time since the start (s)")
            .y_desc("starts")
            .y_label_formatter(&|y| format!("{y:.0}"))
            .axis_desc_style((FONT, LABEL_SIZE))
            .label_style((FONT, TICK_SIZE))
            .max_light_lines(4)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        for sample in &self.samples {
            let color = sample.color;
            let bars = sample
                .counts
                .iter()
                .zip(self.edges.windows(2))
                .filter(|(c, _)| **c > 0)
                .map(|(c, e)| {
                    Rectangle::new(
                        [(e[0], 0.0), (e[1], f64::from(*c))],
                        color.mix(0.45).filled(),
                    )
                });
            chart
                .draw_series(bars)?
                .label(&sample.label)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 20, y + 6)], color.mix(0.45).filled())
                });
        }
        if let Some(p) = self.percentiles {
            let grey = RGBColor(60, 60, 60);
            // Labels one below the other, so that close percentiles stay readable, and below the legend.
            for (row, (name, t)) in [("p50", p.p50), ("p90", p.p90), ("p99", p.p99)]
                .into_iter()
                .enumerate()
            {
                chart.draw_series(DashedLineSeries::new(
                    [(t, 0.0), (t, y_max)],
                    6,
                    4,
                    grey.stroke_width(1),
                ))?;
                // Right of its line, or left of it in the last fifth of the axis, where it would be cut.
                let anchor = if t > x0 + 0.8 * (x1 - x0) {
                    HPos::Right
                } else {
                    HPos::Left
                };
                let style = TextStyle::from((FONT, TICK_SIZE).into_font())
                    .color(&grey)
                    .pos(Pos::new(anchor, VPos::Top));
                chart.draw_series(std::iter::once(Text::new(
                    format!(" {name} {t:.2} s "),
                    (t, y_max * (0.85 - 0.06 * row as f64)),
                    style,
                )))?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FONT, TICK_SIZE))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .draw()?;
        Ok(())
    }
}
