//! The figures against time: position (Fig. 7), joint angles (Fig. 8), tracking error (Fig. 9), normal
//! force, mode timeline and V(t).

use std::ops::Range;

use plotters::coord::ranged1d::{AsRangedCoord, SegmentValue, ValueFormatter};
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;

use super::series::{MAX_POINTS, Segments, decimate, drawable, intervals, padded_range};
use super::style::{
    BAD_REGION, DrawError, FONT, Figure, LABEL_SIZE, MODES, PAPER, TICK_SIZE, TITLE_SIZE,
    draw_note, mode_color,
};
use crate::simulation::log::{LogRecord, LoggedMode, WorldGeometry};

const SIZE: (u32, u32) = (1200, 700);

/// One line of a time chart (several polylines when non-finite samples break it).
struct Line {
    label: String,
    color: RGBColor,
    dashed: bool,
    segments: Segments,
}

/// Time intervals shaded across the whole height, with the legend entry they get.
struct Shading {
    label: String,
    color: RGBColor,
    spans: Vec<(f64, f64)>,
}

/// A horizontal band (the ±ε of the tracking error), drawn under the lines.
struct Band {
    label: String,
    lo: f64,
    hi: f64,
}

/// A chart of lines against time.
pub(super) struct TimeChart {
    title: String,
    y_label: String,
    x_range: Range<f64>,
    y_range: Range<f64>,
    /// A logarithmic y axis (only for positive data: the lines then hold only positive samples).
    log_y: bool,
    lines: Vec<Line>,
    shading: Option<Shading>,
    band: Option<Band>,
    /// Said in the middle of the plot when there is nothing to draw.
    note: Option<String>,
    /// When the mode changed: thin vertical lines, so that each phase can be told apart.
    switches: Vec<f64>,
}

impl TimeChart {
    fn new(title: &str, y_label: &str, x_range: Range<f64>, lines: Vec<Line>) -> Self {
        let y_range = padded_range(
            lines
                .iter()
                .flat_map(|l| l.segments.iter().flatten().map(|p| p.1)),
            0.05,
        );
        TimeChart {
            title: title.to_string(),
            y_label: y_label.to_string(),
            x_range,
            y_range,
            log_y: false,
            lines,
            shading: None,
            band: None,
            note: None,
            switches: Vec::new(),
        }
    }

    /// Draws the chart on `root`, `y_spec` its y axis (linear or logarithmic): the mesh, then the switches,
    /// shading, band and lines, the note and the legend.
    fn draw_on<DB, Y>(&self, root: &DrawingArea<DB, Shift>, y_spec: Y) -> Result<(), DrawError>
    where
        DB: DrawingBackend,
        Y: AsRangedCoord<Value = f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, TITLE_SIZE))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(90)
            .build_cartesian_2d(self.x_range.clone(), y_spec)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(&self.y_label)
            .axis_desc_style((FONT, LABEL_SIZE))
            .label_style((FONT, TICK_SIZE))
            .max_light_lines(4)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        self.draw_switches(&mut chart)?;
        self.draw_shading(&mut chart)?;
        self.draw_band(&mut chart)?;
        self.draw_lines(&mut chart)?;
        if let Some(note) = &self.note {
            draw_note(root, note)?;
        }
        if self.lines.iter().any(|l| !l.segments.is_empty())
            || self.shading.is_some()
            || self.band.is_some()
        {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font((FONT, TICK_SIZE))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(150, 150, 150))
                .draw()?;
        }
        Ok(())
    }

    /// The mode switches: grey dashed verticals across the y range.
    fn draw_switches<DB, CT>(&self, chart: &mut ChartContext<'_, DB, CT>) -> Result<(), DrawError>
    where
        DB: DrawingBackend,
        CT: CoordTranslate<From = (f64, f64)>,
    {
        let (y_lo, y_hi) = (self.y_range.start, self.y_range.end);
        for &t in &self.switches {
            let grey = RGBColor(140, 140, 140);
            chart.draw_series(DashedLineSeries::new(
                [(t, y_lo), (t, y_hi)],
                4,
                4,
                grey.stroke_width(1),
            ))?;
        }
        Ok(())
    }

    /// The shaded time intervals, if any, across the y range, with one legend entry.
    fn draw_shading<DB, CT>(&self, chart: &mut ChartContext<'_, DB, CT>) -> Result<(), DrawError>
    where
        DB: DrawingBackend,
        CT: CoordTranslate<From = (f64, f64)>,
    {
        let Some(shading) = &self.shading else {
            return Ok(());
        };
        let (y_lo, y_hi) = (self.y_range.start, self.y_range.end);
        let color = shading.color;
        let fill = color.mix(0.15).filled();
        let mut first = true;
        for &(t0, t1) in &shading.spans {
            let drawn = chart.draw_series(std::iter::once(Rectangle::new(
                [(t0, y_lo), (t1, y_hi)],
                fill,
            )))?;
            if std::mem::take(&mut first) {
                drawn.label(&shading.label).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 20, y + 6)], color.mix(0.3).filled())
                });
            }
        }
        Ok(())
    }

    /// The horizontal band, if any: shaded across the x range, its edges dashed.
    fn draw_band<DB, CT>(&self, chart: &mut ChartContext<'_, DB, CT>) -> Result<(), DrawError>
    where
        DB: DrawingBackend,
        CT: CoordTranslate<From = (f64, f64)>,
    {
        let Some(band) = &self.band else {
            return Ok(());
        };
        let (x0, x1) = (self.x_range.start, self.x_range.end);
        let grey = RGBColor(120, 120, 120);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x0, band.lo), (x1, band.hi)],
                grey.mix(0.12).filled(),
            )))?
            .label(&band.label)
            .legend(move |(x, y)| {
                Rectangle::new([(x, y - 6), (x + 20, y + 6)], grey.mix(0.3).filled())
            });
        for level in [band.lo, band.hi] {
            chart.draw_series(DashedLineSeries::new(
                [(x0, level), (x1, level)],
                8,
                5,
                grey.stroke_width(1),
            ))?;
        }
        Ok(())
    }

    /// The lines, solid or dashed, each with one legend entry.
    fn draw_lines<DB, CT>(&self, chart: &mut ChartContext<'_, DB, CT>) -> Result<(), DrawError>
    where
        DB: DrawingBackend,
        CT: CoordTranslate<From = (f64, f64)>,
    {
        for line in &self.lines {
            let style = line.color.stroke_width(if line.dashed { 1 } else { 2 });
            let mut first = true;
            for segment in &line.segments {
                let drawn = if line.dashed {
                    chart.draw_series(DashedLineSeries::new(
                        segment.iter().copied(),
                        7,
                        4,
                        style,
                    ))?
                } else {
                    chart.draw_series(LineSeries::new(segment.iter().copied(), style))?
                };
                if std::mem::take(&mut first) {
                    let dashed = line.dashed;
                    drawn.label(&line.label).legend(move |(x, y)| {
                        let end = if dashed { x + 8 } else { x + 20 };
                        PathElement::new(vec![(x, y), (end, y)], style.stroke_width(2))
                    });
                }
            }
        }
        Ok(())
    }
}

impl Figure for TimeChart {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        if self.log_y {
            self.draw_on(root, self.y_range.clone().log_scale())
        } else {
            self.draw_on(root, self.y_range.clone())
        }
    }
}

/// Which mode the controller was in, against time: one row per mode, a bar where it was in it.
pub(super) struct ModeChart {
    x_range: Range<f64>,
    /// For each mode (in [`MODES`] order), the intervals it was active.
    spans: Vec<Vec<(f64, f64)>>,
    note: Option<String>,
}

impl Figure for ModeChart {
    fn size(&self) -> (u32, u32) {
        (SIZE.0, 400)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&WHITE)?;
        let rows = MODES.len() as i32;
        // A segmented 0..n has n + 1 slots (its ends are inclusive): 0..rows − 1 gives one per mode.
        let mut chart = ChartBuilder::on(root)
            .caption("Controller mode", (FONT, TITLE_SIZE))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(110)
            .build_cartesian_2d(self.x_range.clone(), (0..rows - 1).into_segmented())?;
        let name = |v: &SegmentValue<i32>| match v {
            SegmentValue::CenterOf(i) => usize::try_from(rows - 1 - i)
                .ok()
                .and_then(|row| MODES.get(row))
                .map_or_else(String::new, |m| m.name().to_string()),
            _ => String::new(),
        };
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("mode")
            .axis_desc_style((FONT, LABEL_SIZE))
            .label_style((FONT, TICK_SIZE))
            .y_label_formatter(&name)
            .disable_y_mesh()
            .max_light_lines(4)
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
        for (row, (mode, spans)) in MODES.iter().zip(&self.spans).enumerate() {
            // The first mode on top, as a run reads.
            let slot = rows - 1 - row as i32;
            let color = mode_color(*mode);
            chart.draw_series(spans.iter().map(|&(t0, t1)| {
                Rectangle::new(
                    [
                        (t0, SegmentValue::Exact(slot)),
                        (t1, SegmentValue::Exact(slot + 1)),
                    ],
                    color.mix(0.8).filled(),
                )
            }))?;
        }
        if let Some(note) = &self.note {
            draw_note(root, note)?;
        }
        Ok(())
    }
}

/// The figures against time of one run.
pub(super) struct Figures {
    pub(super) position: TimeChart,
    pub(super) joints: TimeChart,
    pub(super) tracking_error: TimeChart,
    pub(super) normal_force: TimeChart,
    pub(super) modes: ModeChart,
    pub(super) lyapunov: TimeChart,
}

const NO_RECORDS: &str = "(no records in this run)";

impl Figures {
    /// The charts against time of a run's `records` (`geometry` gives the tracking tolerance ε).
    pub(super) fn new(records: &[LogRecord], geometry: &WorldGeometry) -> Self {
        let run = Run::of(records);
        let mut lyapunov = lyapunov(records, run.x_range.clone());
        lyapunov.note.clone_from(&run.note);
        lyapunov.switches.clone_from(&run.switches);
        Figures {
            position: run.position(),
            joints: run.joints(),
            tracking_error: tracking_error(records, geometry.epsilon),
            normal_force: run.normal_force(),
            modes: run.modes(),
            lyapunov,
        }
    }
}

/// What the charts of one run over its whole time share: its records and their times, the time axis, the
/// note for a run without records, and the times of its mode switches.
struct Run<'a> {
    records: &'a [LogRecord],
    times: Vec<f64>,
    x_range: Range<f64>,
    note: Option<String>,
    switches: Vec<f64>,
}

impl<'a> Run<'a> {
    /// The shared parts of the charts of `records`.
    fn of(records: &'a [LogRecord]) -> Self {
        let times: Vec<f64> = records.iter().map(|r| r.t).collect();
        let x_range = padded_range(times.iter().copied(), 0.0);
        let note = records.is_empty().then(|| NO_RECORDS.to_string());
        let switches: Vec<f64> = records
            .windows(2)
            .filter(|w| w[0].mode != w[1].mode)
            .map(|w| w[1].t)
            .filter(|&t| drawable(t))
            .collect();
        Run {
            records,
            times,
            x_range,
            note,
            switches,
        }
    }

    /// One line: `value` of every record against time, decimated.
    fn line(
        &self,
        label: &str,
        color: RGBColor,
        dashed: bool,
        value: &dyn Fn(&LogRecord) -> f64,
    ) -> Line {
        Line {
            label: label.to_string(),
            color,
            dashed,
            segments: decimate(self.records.iter().map(|r| (r.t, value(r))), MAX_POINTS),
        }
    }

    /// A time chart of `lines` over the whole run, with the run's note and switches.
    fn chart(&self, title: &str, y_label: &str, lines: Vec<Line>) -> TimeChart {
        let mut chart = TimeChart::new(title, y_label, self.x_range.clone(), lines);
        chart.note.clone_from(&self.note);
        chart.switches.clone_from(&self.switches);
        chart
    }

    /// Fig. 7, with the reference the controller steers to, dashed, in the same colours.
    fn position(&self) -> TimeChart {
        let axes = ["x", "y", "z"];
        let mut lines: Vec<Line> = (0..3)
            .map(|k| self.line(axes[k], PAPER[k], false, &|r: &LogRecord| r.position[k]))
            .collect();
        lines.extend((0..3).map(|k| {
            self.line(
                &format!("{} reference", axes[k]),
                PAPER[k],
                true,
                &|r: &LogRecord| r.reference[k],
            )
        }));
        self.chart("End-effector position (world frame)", "position (m)", lines)
    }

    /// Fig. 8.
    fn joints(&self) -> TimeChart {
        let lines = (0..6)
            .map(|k| {
                self.line(&format!("q{}", k + 1), PAPER[k], false, &|r: &LogRecord| {
                    r.q[k]
                })
            })
            .collect();
        self.chart("Joint angles", "angle (rad)", lines)
    }

    /// The normal force against F^d, dashed.
    fn normal_force(&self) -> TimeChart {
        let lines = vec![
            self.line("normal force F", PAPER[0], false, &|r: &LogRecord| {
                r.normal_force
            }),
            self.line(
                "desired force F\u{1d48}",
                PAPER[1],
                true,
                &|r: &LogRecord| r.desired_force,
            ),
        ];
        self.chart("Normal contact force", "force (N)", lines)
    }

    /// The mode timeline.
    fn modes(&self) -> ModeChart {
        let spans = MODES
            .iter()
            .map(|&mode| intervals(&self.times, |i| self.records[i].mode == mode))
            .collect();
        ModeChart {
            x_range: self.x_range.clone(),
            spans,
            note: self.note.clone(),
        }
    }
}

/// Fig. 9: p − p_d(t) while tracking, its components and norm, the ±ε band, and the intervals where the
/// reference is inside a bad region (where the paper's controller leaves the reference on purpose).
fn tracking_error(records: &[LogRecord], epsilon: f64) -> TimeChart {
    let tracking: Vec<&LogRecord> = records
        .iter()
        .filter(|r| r.mode == LoggedMode::Tracking)
        .collect();
    let error = |r: &LogRecord, k: usize| r.position[k] - r.reference[k];
    let mut lines: Vec<Line> = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(k, axis)| Line {
            label: format!("e_{axis}"),
            color: PAPER[k],
            dashed: false,
            segments: decimate(tracking.iter().map(|r| (r.t, error(r, k))), MAX_POINTS),
        })
        .collect();
    lines.push(Line {
        label: "‖e‖".to_string(),
        color: RGBColor(0, 0, 0),
        dashed: false,
        segments: decimate(
            tracking
                .iter()
                .map(|r| (r.t, (0..3).map(|k| error(r, k).powi(2)).sum::<f64>().sqrt())),
            MAX_POINTS,
        ),
    });
    let times: Vec<f64> = tracking.iter().map(|r| r.t).collect();
    let x_range = padded_range(times.iter().copied(), 0.0);
    let mut chart = TimeChart::new("Tracking error p − p_d(t)", "error (m)", x_range, lines);

    let epsilon = if drawable(epsilon) {
        epsilon.abs()
    } else {
        0.0
    };
    if epsilon > 0.0 {
        let data = chart
            .lines
            .iter()
            .flat_map(|l| l.segments.iter().flatten().map(|p| p.1));
        chart.y_range = padded_range(data.chain([-epsilon, epsilon]), 0.05);
        chart.band = Some(Band {
            label: format!("±ε = ±{epsilon} m"),
            lo: -epsilon,
            hi: epsilon,
        });
    }
    let spans = intervals(&times, |i| tracking[i].reference_in_bad_region);
    if !spans.is_empty() {
        chart.shading = Some(Shading {
            label: "reference in a bad region".to_string(),
            color: BAD_REGION,
            spans,
        });
    }
    if tracking.is_empty() {
        chart.note = Some("(no tracking phase in this run)".to_string());
    }
    chart
}

/// V(t), coloured by mode (each mode has its own V, so it jumps at a switch). Logarithmic when the
/// positive values span more than two decades, as they do when V converges.
fn lyapunov(records: &[LogRecord], x_range: Range<f64>) -> TimeChart {
    let positive = records
        .iter()
        .map(|r| r.lyapunov)
        .filter(|&v| drawable(v) && v > 0.0);
    let (lo, hi) = positive.fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    let log_y = lo.is_finite() && hi / lo > 100.0;
    // A log axis cannot show the samples ≤ 0; V ≥ 0 by construction, so those are exact zeros of a
    // converged V, and the line just stops there.
    let keep = |v: f64| if log_y && v <= 0.0 { f64::NAN } else { v };

    let mut lines = Vec::new();
    for mode in MODES {
        // One polyline per stretch of this mode: the stretches of other modes break it.
        let points = records.iter().map(|r| {
            (
                r.t,
                if r.mode == mode {
                    keep(r.lyapunov)
                } else {
                    f64::NAN
                },
            )
        });
        let segments = decimate(points, MAX_POINTS);
        if !segments.is_empty() {
            lines.push(Line {
                label: format!("V ({})", mode.name()),
                color: mode_color(mode),
                dashed: false,
                segments,
            });
        }
    }
    let label = if log_y { "V (log scale)" } else { "V" };
    let mut chart = TimeChart::new(
        "Lyapunov function V(t) of the current mode",
        label,
        x_range,
        lines,
    );
    if log_y {
        chart.log_y = true;
        chart.y_range = lo / 2.0..hi * 2.0;
    } else if records
        .iter()
        .all(|r| !drawable(r.lyapunov) || r.lyapunov >= 0.0)
        && hi > 0.0
    {
        // Linear, from 0: V ≥ 0 and its convergence reads best against zero.
        chart.y_range = 0.0..chart.y_range.end;
    }
    chart
}

/// Panels of time charts stacked top to bottom, one figure.
pub(super) struct Panels(Vec<TimeChart>);

impl Figure for Panels {
    fn size(&self) -> (u32, u32) {
        (SIZE.0, 420 * self.0.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&WHITE)?;
        for (chart, area) in self.0.iter().zip(root.split_evenly((self.0.len(), 1))) {
            chart.draw(&area)?;
        }
        Ok(())
    }
}

/// The normal force of several runs against time, one panel per group of runs (title, then each run's
/// label and records), with F^d of each group's first run dashed.
pub(super) fn force_panels(groups: &[super::ForcePanel<'_>]) -> Panels {
    let charts = groups
        .iter()
        .map(|super::ForcePanel { title, runs }| {
            let times = runs
                .iter()
                .flat_map(|(_, records)| records.iter().map(|r| r.t));
            let x_range = padded_range(times, 0.0);
            let mut lines: Vec<Line> = runs
                .iter()
                .enumerate()
                .map(|(k, (label, records))| Line {
                    label: label.to_string(),
                    color: PAPER[k % PAPER.len()],
                    dashed: false,
                    segments: decimate(records.iter().map(|r| (r.t, r.normal_force)), MAX_POINTS),
                })
                .collect();
            if let Some((_, records)) = runs.first() {
                lines.push(Line {
                    label: "desired force F\u{1d48}".to_string(),
                    color: RGBColor(60, 60, 60),
                    dashed: true,
                    segments: decimate(records.iter().map(|r| (r.t, r.desired_force)), MAX_POINTS),
                });
            }
            let mut chart = TimeChart::new(title, "normal force (N)", x_range, lines);
            if runs.iter().all(|(_, records)| records.is_empty()) {
                chart.note = Some(NO_RECORDS.to_string());
            }
            chart
        })
        .collect();
    Panels(charts)
}
