//! The report of a sweep ([`crate::sweep`]): `summary.json` (the [`SweepStats`]), `sweep.csv` (one row
//! per start), the histogram of the time to converge, `time_to_converge.png` and `.svg`, and the starts by
//! outcome, `success_by_start.png` and `.svg`, each file written whole or not at all, as
//! [`super::write_report`] writes a run's.

use std::fs;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style::{DrawError, FONT, Figure, LABEL_SIZE, TICK_SIZE, TITLE_SIZE, draw_note};
use super::{ReportError, atomic, emit, style};
use crate::simulation::log::DrawnEllipsoid;
use crate::sweep::{
    Cause, MANIFEST, Percentiles, ROWS, ShardManifest, SweepReport, SweepStats, rerun_flags,
};

const SIZE: (u32, u32) = (1200, 700);

/// The figure of the starts: two panels side by side.
const STARTS_SIZE: (u32, u32) = (1600, 800);

/// Writes the report of `sweep` into `dir` (created if missing) and returns the files written, in order:
/// `summary.json`, `sweep.csv`, `time_to_converge.png`, `time_to_converge.svg`, `success_by_start.png`,
/// `success_by_start.svg`.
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
    emit(
        dir,
        "success_by_start",
        &StartsFigure::new(sweep),
        &mut written,
    )?;
    Ok(written)
}

/// Writes shard `manifest.shard` of a sweep (`surfnav sweep --shard`, [`crate::sweep::sweep_shard`]) into
/// `dir` (created if missing) and returns the files written: its rows, `sweep.csv`, then its manifest,
/// `shard.json`, last, so that a shard killed before the end has none. A manifest already in `dir` is
/// removed first: a rerun killed half way does not leave the old one beside new rows.
pub fn write_shard_report(
    dir: &Path,
    shard: &SweepReport,
    manifest: &ShardManifest,
) -> Result<Vec<PathBuf>, ReportError> {
    fs::create_dir_all(dir).map_err(|error| ReportError::CreateDir {
        dir: dir.to_path_buf(),
        error,
    })?;
    let path = dir.join(MANIFEST);
    match fs::remove_file(&path) {
        Err(error) if error.kind() != std::io::ErrorKind::NotFound => {
            return Err(ReportError::Write { path, error });
        }
        _ => {}
    }
    let mut written = Vec::new();
    let rows = dir.join(ROWS);
    let csv = shard.csv().map_err(|message| ReportError::Render {
        path: rows.clone(),
        message,
    })?;
    written.push(atomic::write(&rows, csv.as_bytes())?);
    let json = serde_json::to_vec_pretty(manifest).map_err(|e| ReportError::Render {
        path: path.clone(),
        message: e.to_string(),
    })?;
    written.push(atomic::write(&path, &json)?);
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

    /// Each sample's bars, with a legend entry each.
    fn draw_bars<DB: DrawingBackend>(&self, chart: &mut Chart<'_, DB>) -> Result<(), DrawError> {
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
        Ok(())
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
        self.draw_bars(&mut chart)?;
        if let Some(p) = self.percentiles {
            draw_percentiles(&mut chart, &p, (x0, x1), y_max)?;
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

/// The percentiles `p` of the time to converge: dashed verticals up to `y_max`, each labelled, on the x
/// range `x0`–`x1`.
fn draw_percentiles<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    p: &Percentiles,
    (x0, x1): (f64, f64),
    y_max: f64,
) -> Result<(), DrawError> {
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
    Ok(())
}

/// A chart of the sweep's figures: a plane, in seconds or metres.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One kind of start in the figure of the starts: completed, or one cause.
struct Class {
    label: String,
    color: RGBColor,
    /// p(0) of each start of the kind, m (world frame).
    points: Vec<[f64; 3]>,
}

/// The colour of the starts that completed (`None`) or failed for `cause`, in the figure of the starts.
fn class_color(cause: Option<Cause>) -> RGBColor {
    match cause {
        None => RGBColor(0, 150, 40),
        Some(Cause::StillMoving) => RGBColor(0, 70, 220),
        Some(Cause::NoProgress) => RGBColor(230, 140, 0),
        Some(Cause::JointLimitEquilibrium) => RGBColor(130, 60, 190),
        Some(Cause::Saddle) => RGBColor(0, 180, 200),
        Some(Cause::TorqueSaturation) => RGBColor(200, 0, 200),
        Some(Cause::Collision) => RGBColor(220, 20, 30),
        Some(Cause::Error) => RGBColor(20, 20, 20),
        Some(Cause::Refused) => RGBColor(150, 150, 150),
        Some(Cause::TargetRefused | Cause::StartRefused) => RGBColor(195, 195, 195),
    }
}

/// The order the kinds are drawn in, the later on top: the starts not run behind, the rare and telling
/// ones (collisions, errors) in front.
const DRAW_ORDER: [Option<Cause>; 11] = [
    Some(Cause::StartRefused),
    Some(Cause::TargetRefused),
    Some(Cause::Refused),
    Some(Cause::StillMoving),
    Some(Cause::NoProgress),
    Some(Cause::JointLimitEquilibrium),
    Some(Cause::Saddle),
    None,
    Some(Cause::TorqueSaturation),
    Some(Cause::Error),
    Some(Cause::Collision),
];

/// A closed line in a panel's coordinates, m, and its colour.
type Outline = (Vec<(f64, f64)>, RGBColor);

/// The starts of a sweep: p(0) projected on the world's x–z and x–y planes, coloured by outcome
/// (completed, or the cause of the failure), over the outlines of the surface, the obstacles and the bad
/// regions, and the scenario's p_d2 (without random targets).
struct StartsFigure {
    title: String,
    classes: Vec<Class>,
    /// Closed outlines in world coordinates, per panel (x–z, x–y), each with its colour.
    outlines: [Vec<Outline>; 2],
    target: Option<[f64; 3]>,
    /// Starts without a p(0) (start-refused), not drawn.
    undrawn: usize,
}

/// The world axes of the two panels: (x, z) and (x, y).
const PANELS: [(usize, usize, &str, &str); 2] =
    [(0, 2, "x (m)", "z (m)"), (0, 1, "x (m)", "y (m)")];

/// The outline of `e` projected on the plane of world axes `i`, `j`: the image of the unit sphere under
/// the rows i, j of R·diag(a) is the ellipse L·(cos θ, sin θ) + c, with L Lᵀ = A Aᵀ (Cholesky).
fn ellipse_outline(e: &DrawnEllipsoid, i: usize, j: usize) -> Vec<(f64, f64)> {
    let m = e.rotation * nalgebra::Matrix3::from_diagonal(&e.axes);
    let (ri, rj) = (m.row(i), m.row(j));
    let (a, b, c) = (ri.dot(&ri), ri.dot(&rj), rj.dot(&rj));
    let l11 = a.sqrt();
    let l21 = b / l11;
    let l22 = (c - l21 * l21).max(0.0).sqrt();
    (0..=96)
        .map(|k| {
            let t = std::f64::consts::TAU * f64::from(k) / 96.0;
            let (u, v) = (t.cos(), t.sin());
            (e.center[i] + l11 * u, e.center[j] + l21 * u + l22 * v)
        })
        .collect()
}

impl StartsFigure {
    fn new(sweep: &SweepReport) -> Self {
        let n = sweep.results.len();
        let mut classes: Vec<Class> = DRAW_ORDER
            .iter()
            .map(|&cause| Class {
                label: cause.map_or("completed", Cause::name).to_owned(),
                color: class_color(cause),
                points: Vec::new(),
            })
            .collect();
        let mut undrawn = 0;
        for r in &sweep.results {
            let slot = DRAW_ORDER.iter().position(|c| *c == r.cause).unwrap_or(0);
            if r.start_position.iter().all(|x| x.is_finite()) {
                classes[slot].points.push(r.start_position);
            } else {
                undrawn += 1;
            }
        }
        classes.retain(|c| !c.points.is_empty());
        for c in &mut classes {
            c.label = format!("{} ({})", c.label, c.points.len());
        }
        let w = &sweep.world;
        let outlines = PANELS.map(|(i, j, _, _)| {
            let mut lines = vec![(ellipse_outline(&w.surface, i, j), RGBColor(60, 60, 60))];
            lines.extend(
                w.obstacles
                    .iter()
                    .map(|o| (ellipse_outline(o, i, j), RGBColor(120, 120, 120))),
            );
            lines.extend(w.bad_regions.iter().map(|(centre, radius)| {
                let ball = DrawnEllipsoid {
                    center: *centre,
                    axes: nalgebra::Vector3::repeat(*radius),
                    rotation: nalgebra::Matrix3::identity(),
                };
                (ellipse_outline(&ball, i, j), RGBColor(220, 20, 30))
            }));
            lines
        });
        StartsFigure {
            title: format!(
                "Starts of the sweep of {}: p(0) by outcome ({n} starts, seed {}{})",
                sweep.scenario,
                sweep.options.seed,
                rerun_flags(&sweep.options)
            ),
            classes,
            outlines,
            target: sweep.surface_target,
            undrawn,
        }
    }

    /// The range of each panel's axes: every start and outline, 5 % margin, widened so that a metre is as
    /// long on both axes of a panel of `aspect` = width / height pixels.
    fn ranges(&self, panel: usize, aspect: f64) -> ((f64, f64), (f64, f64)) {
        let (i, j, _, _) = PANELS[panel];
        let points = self
            .classes
            .iter()
            .flat_map(|c| c.points.iter().map(|p| (p[i], p[j])))
            .chain(
                self.outlines[panel]
                    .iter()
                    .flat_map(|(l, _)| l.iter().copied()),
            )
            .filter(|(u, v)| u.is_finite() && v.is_finite());
        let (mut u0, mut u1, mut v0, mut v1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (u, v) in points {
            (u0, u1, v0, v1) = (u0.min(u), u1.max(u), v0.min(v), v1.max(v));
        }
        if u0 > u1 {
            return ((-1.0, 1.0), (-1.0, 1.0));
        }
        let (mut du, mut dv) = ((u1 - u0).max(1e-3) * 1.1, (v1 - v0).max(1e-3) * 1.1);
        if du / dv < aspect {
            du = dv * aspect;
        } else {
            dv = du / aspect;
        }
        let (cu, cv) = ((u0 + u1) / 2.0, (v0 + v1) / 2.0);
        (
            (cu - du / 2.0, cu + du / 2.0),
            (cv - dv / 2.0, cv + dv / 2.0),
        )
    }

    /// Panel `panel` on `area`: its outlines, the starts as dots of radius `dot` px, the scenario's p_d2,
    /// and in the second panel the legend.
    fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        panel: usize,
        aspect: f64,
        dot: i32,
    ) -> Result<(), DrawError> {
        let (i, j, x_desc, y_desc) = PANELS[panel];
        let ((u0, u1), (v0, v1)) = self.ranges(panel, aspect);
        let mut chart = ChartBuilder::on(area)
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(80)
            .build_cartesian_2d(u0..u1, v0..v1)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .axis_desc_style((FONT, LABEL_SIZE))
            .label_style((FONT, TICK_SIZE))
            .max_light_lines(4)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        for (line, color) in &self.outlines[panel] {
            chart.draw_series(LineSeries::new(line.iter().copied(), color.stroke_width(1)))?;
        }
        for class in &self.classes {
            let color = class.color;
            let drawn = chart.draw_series(
                class
                    .points
                    .iter()
                    .map(|p| Circle::new((p[i], p[j]), dot, color.mix(0.7).filled())),
            )?;
            if panel == 1 {
                drawn
                    .label(&class.label)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
            }
        }
        if let Some(p) = self.target {
            let mark = EmptyElement::at((p[i], p[j]))
                + Cross::new((0, 0), 7, BLACK.stroke_width(2))
                + Text::new("p_d2", (8, -18), (FONT, TICK_SIZE).into_font());
            chart.draw_series(std::iter::once(mark))?;
        }
        if panel == 1 {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font((FONT, TICK_SIZE))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .draw()?;
        }
        Ok(())
    }
}

impl Figure for StartsFigure {
    fn size(&self) -> (u32, u32) {
        STARTS_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&WHITE)?;
        let root = root.titled(&self.title, (FONT, TITLE_SIZE))?;
        if self.classes.is_empty() {
            return draw_note(&root, "no start has a p(0): nothing to draw");
        }
        let (w, h) = root.dim_in_pixel();
        let panels = root.split_evenly((1, 2));
        // The plotting area of a panel: its size less the label areas and margins below.
        let aspect = (f64::from(w) / 2.0 - 80.0 - 32.0) / (f64::from(h) - 56.0 - 32.0);
        let dot = if self.classes.iter().map(|c| c.points.len()).sum::<usize>() > 2000 {
            2
        } else {
            4
        };
        for (panel, area) in panels.iter().enumerate() {
            self.draw_panel(area, panel, aspect, dot)?;
        }
        if self.undrawn > 0 {
            let style = TextStyle::from((FONT, TICK_SIZE).into_font())
                .color(&RGBColor(90, 90, 90))
                .pos(Pos::new(HPos::Right, VPos::Bottom));
            root.draw(&Text::new(
                format!(
                    "{} starts without an acceptable q(0) not drawn",
                    self.undrawn
                ),
                (w as i32 - 8, h as i32 - 4),
                style,
            ))?;
        }
        Ok(())
    }
}
