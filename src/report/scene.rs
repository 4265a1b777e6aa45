//! The 3-D scene (the paper's Figs. 5–6): the surface and the obstacles as wireframes, the bad regions as
//! red spheres, the end-effector path coloured by mode, the tracking reference, the two targets and the arm
//! (its chain of joints) at the start and at the end.

use std::f64::consts::PI;

use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::coord::ranged3d::{Cartesian3d, ProjectionMatrixBuilder};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::series::{MAX_POINTS, drawable};
use super::style::{
    BAD_REGION, DrawError, FONT, Figure, LABEL_SIZE, MODES, REFERENCE, TICK_SIZE, TITLE_SIZE,
    draw_note, mode_color,
};
use crate::simulation::log::{DrawnEllipsoid, LogRecord, LoggedMode, WorldGeometry};

/// A point in the world frame.
type Point = [f64; 3];

/// The arm's colours at the start and at the end of the run.
const ARM_START: RGBColor = RGBColor(175, 175, 175);
/// See [`ARM_START`].
const ARM_END: RGBColor = RGBColor(70, 70, 70);

/// A polyline in the world frame.
type Polyline = Vec<Point>;

/// An axis-aligned box, world frame: (low, high) per axis. The chart gives each axis a length on screen
/// proportional to its span, so the scene keeps its proportions: an ellipsoid looks like itself.
#[derive(Debug, Clone, Copy)]
struct Bounds([(f64, f64); 3]);

impl Bounds {
    /// The box around every drawable point given, widened by `margin` (a fraction of its largest side) on
    /// each side, and no side shorter than `min_side` of the largest: a path that runs nearly flat still
    /// gets a box one can see into. `None` if no point is drawable.
    fn around(points: impl IntoIterator<Item = Point>, margin: f64, min_side: f64) -> Option<Self> {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in points
            .into_iter()
            .filter(|p| p.iter().all(|&v| drawable(v)))
        {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if lo[0] > hi[0] {
            return None;
        }
        let largest = (0..3)
            .map(|k| hi[k] - lo[k])
            .fold(0.0_f64, f64::max)
            .max(1e-3);
        Some(Bounds(std::array::from_fn(|k| {
            let mid = 0.5 * (lo[k] + hi[k]);
            let half = 0.5 * (hi[k] - lo[k]).max(min_side * largest) + margin * largest;
            (mid - half, mid + half)
        })))
    }

    /// The box of a scene with nothing drawable: ±1 m on each axis.
    fn fallback() -> Self {
        Bounds([(-1.0, 1.0); 3])
    }

    fn span(&self, k: usize) -> f64 {
        self.0[k].1 - self.0[k].0
    }

    fn contains(&self, p: &Point) -> bool {
        (0..3).all(|k| p[k] >= self.0[k].0 && p[k] <= self.0[k].1)
    }

    /// The pieces of `line` inside the box (points outside, or not drawable, break it).
    fn clip(&self, line: &[Point]) -> Vec<Polyline> {
        let mut pieces = Vec::new();
        let mut current = Vec::new();
        for p in line {
            if self.contains(p) {
                current.push(*p);
            } else if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
        }
        if current.len() > 1 {
            pieces.push(current);
        }
        pieces.retain(|piece| piece.len() > 1);
        pieces
    }
}

/// The wireframe of an ellipsoid: parallels and meridians of its own frame.
fn wireframe(e: &DrawnEllipsoid, parallels: usize, meridians: usize) -> Vec<Polyline> {
    let point = |lat: f64, lon: f64| -> Point {
        let local = Vector3::new(
            e.axes.x * lat.cos() * lon.cos(),
            e.axes.y * lat.cos() * lon.sin(),
            e.axes.z * lat.sin(),
        );
        let p = e.center + e.rotation * local;
        [p.x, p.y, p.z]
    };
    const STEPS: usize = 48;
    let mut lines = Vec::with_capacity(parallels + meridians);
    for i in 1..=parallels {
        let lat = -PI / 2.0 + PI * i as f64 / (parallels + 1) as f64;
        lines.push(
            (0..=STEPS)
                .map(|j| point(lat, 2.0 * PI * j as f64 / STEPS as f64))
                .collect(),
        );
    }
    for i in 0..meridians {
        let lon = 2.0 * PI * i as f64 / meridians as f64;
        lines.push(
            (0..=STEPS)
                .map(|j| point(-PI / 2.0 + PI * j as f64 / STEPS as f64, lon))
                .collect(),
        );
    }
    lines
}

/// The half-extents of an ellipsoid's axis-aligned bounding box (world frame).
fn half_extents(e: &DrawnEllipsoid) -> Point {
    std::array::from_fn(|i| {
        (0..3)
            .map(|j| (e.rotation[(i, j)] * e.axes[j]).powi(2))
            .sum::<f64>()
            .sqrt()
    })
}

/// One view of the scene.
pub(super) struct Scene {
    title: String,
    bounds: Bounds,
    /// The view: rotation about the vertical, and elevation, rad.
    yaw: f64,
    pitch: f64,
    surface: Vec<Polyline>,
    obstacles: Vec<Polyline>,
    bad_regions: Vec<(Point, f64)>,
    /// The path, in stretches of one mode each (each stretch starts where the previous ended).
    path: Vec<(LoggedMode, Polyline)>,
    reference: Vec<Polyline>,
    /// The arm's chains (label, clipped pieces), start first.
    arm: Vec<(String, Vec<Polyline>)>,
    /// Marked points: the start and the targets p_d1, p_d2.
    marks: Vec<(String, Point)>,
    note: Option<String>,
}

/// The two views the report draws.
pub(super) struct Scenes {
    /// The whole scene: surface, obstacles and the whole path.
    pub(super) overall: Scene,
    /// Zoomed on the surface of interest, where the robot moves along it.
    pub(super) surface: Scene,
}

impl Scenes {
    /// The overall and the zoomed view of a run's `records` in the scene `geometry`.
    pub(super) fn new(records: &[LogRecord], geometry: &WorldGeometry) -> Self {
        let content = Content::of(records, geometry);
        Scenes {
            overall: content.view(
                "Scene: surface, obstacles and end-effector path",
                content.overall_bounds(),
                &content.surface,
                0.6,
                0.35,
            ),
            surface: content.view(
                "On the surface (zoomed): path, reference and bad regions",
                content.zoomed_bounds(geometry),
                &content.dense_surface,
                0.6,
                0.25,
            ),
        }
    }
}

/// What the views show, in the world frame and not yet clipped to a view's box.
struct Content {
    surface: Vec<Polyline>,
    /// The surface with a denser mesh, for the zoomed view.
    dense_surface: Vec<Polyline>,
    obstacles: Vec<Polyline>,
    bad_regions: Vec<(Point, f64)>,
    path: Vec<(LoggedMode, Polyline)>,
    reference: Vec<Polyline>,
    arm: Vec<(String, Polyline)>,
    marks: Vec<(String, Point)>,
    note: Option<String>,
}

impl Content {
    /// The wireframes, bad regions, path, reference and marks of a run.
    fn of(records: &[LogRecord], geometry: &WorldGeometry) -> Self {
        let surface = wireframe(&geometry.surface, 11, 16);
        // Zoomed in, a denser mesh: only a piece of the surface is in view, and it should still read as one.
        let dense_surface = wireframe(&geometry.surface, 35, 48);
        let obstacles: Vec<Polyline> = geometry
            .obstacles
            .iter()
            .flat_map(|o| wireframe(o, 7, 12))
            .collect();
        let bad_regions: Vec<(Point, f64)> = geometry
            .bad_regions
            .iter()
            .map(|(c, r)| ([c.x, c.y, c.z], *r))
            .collect();
        let path = path_by_mode(records);
        let reference = sampled(
            records
                .iter()
                .filter(|r| r.mode == LoggedMode::Tracking)
                .map(|r| r.reference),
            stride(records.len()),
        );
        let arm = geometry
            .arm
            .iter()
            .map(|(label, chain)| {
                (
                    label.clone(),
                    chain.iter().map(|p| [p.x, p.y, p.z]).collect(),
                )
            })
            .collect();
        let marks = marks(records);
        let note = records
            .is_empty()
            .then(|| "(no records in this run)".to_string());
        Content {
            surface,
            dense_surface,
            obstacles,
            bad_regions,
            path,
            reference,
            arm,
            marks,
            note,
        }
    }

    /// The box of the overall view: around everything there is to draw.
    fn overall_bounds(&self) -> Bounds {
        let everything = self
            .surface
            .iter()
            .chain(&self.obstacles)
            .chain(self.path.iter().map(|(_, line)| line))
            .chain(&self.reference)
            .chain(self.arm.iter().map(|(_, chain)| chain))
            .flatten()
            .copied()
            .chain(self.marks.iter().map(|m| m.1))
            .chain(
                self.bad_regions
                    .iter()
                    .flat_map(|(c, r)| [c.map(|v| v - r), c.map(|v| v + r)]),
            );
        Bounds::around(everything, 0.02, 0.2).unwrap_or_else(Bounds::fallback)
    }

    /// The box of the zoomed view: where the end effector moves on the surface (modes B and tracking)
    /// and the reference it tracks; the whole surface if it never got there.
    fn zoomed_bounds(&self, geometry: &WorldGeometry) -> Bounds {
        let on_surface = self
            .path
            .iter()
            .filter(|(mode, _)| matches!(mode, LoggedMode::Surface | LoggedMode::Tracking))
            .flat_map(|(_, line)| line)
            .chain(self.reference.iter().flatten())
            .copied();
        Bounds::around(on_surface, 0.12, 0.35).unwrap_or_else(|| {
            let s = &geometry.surface;
            let h = half_extents(s);
            let corners =
                [-1.0, 1.0].map(|sign| std::array::from_fn(|k| s.center[k] + sign * h[k]));
            Bounds::around(corners, 0.05, 0.0).unwrap_or_else(Bounds::fallback)
        })
    }

    /// One view: everything clipped to `bounds`, with `surface` as the surface's mesh, seen from `yaw`
    /// and `pitch`.
    fn view(
        &self,
        title: &str,
        bounds: Bounds,
        surface: &[Polyline],
        yaw: f64,
        pitch: f64,
    ) -> Scene {
        Scene {
            title: title.to_string(),
            bounds,
            yaw,
            pitch,
            surface: surface.iter().flat_map(|l| bounds.clip(l)).collect(),
            obstacles: self.obstacles.iter().flat_map(|l| bounds.clip(l)).collect(),
            bad_regions: self.bad_regions.clone(),
            path: self
                .path
                .iter()
                .flat_map(|(mode, l)| bounds.clip(l).into_iter().map(move |piece| (*mode, piece)))
                .collect(),
            reference: self.reference.iter().flat_map(|l| bounds.clip(l)).collect(),
            arm: self
                .arm
                .iter()
                .map(|(label, chain)| (label.clone(), bounds.clip(chain)))
                .collect(),
            marks: self
                .marks
                .iter()
                .filter(|m| bounds.contains(&m.1))
                .cloned()
                .collect(),
            note: self.note.clone(),
        }
    }
}

/// The path split where the mode changes; each stretch begins with the previous stretch's last point so
/// that the path is drawn without gaps.
fn path_by_mode(records: &[LogRecord]) -> Vec<(LoggedMode, Polyline)> {
    let mut stretches: Vec<(LoggedMode, Vec<Point>)> = Vec::new();
    for r in records {
        match stretches.last_mut() {
            Some((mode, points)) if *mode == r.mode => points.push(r.position),
            _ => {
                let joint = stretches
                    .last()
                    .and_then(|(_, points)| points.last().copied());
                stretches.push((r.mode, joint.into_iter().chain([r.position]).collect()));
            }
        }
    }
    let stride = stride(records.len());
    stretches
        .into_iter()
        .flat_map(|(mode, points)| {
            sampled(points.into_iter(), stride)
                .into_iter()
                .map(move |l| (mode, l))
        })
        .collect()
}

/// Every `n`-th point so that a whole run keeps at most [`MAX_POINTS`].
fn stride(n: usize) -> usize {
    n.div_ceil(MAX_POINTS).max(1)
}

/// Every `stride`-th point, and the last, of each run of drawable points.
fn sampled(points: impl Iterator<Item = Point>, stride: usize) -> Vec<Polyline> {
    let mut lines = Vec::new();
    let mut current: Vec<Point> = Vec::new();
    let mut last: Option<Point> = None;
    let flush = |current: &mut Vec<Point>, last: &mut Option<Point>, lines: &mut Vec<Polyline>| {
        if let Some(p) = last.take()
            && current.last() != Some(&p)
        {
            current.push(p);
        }
        if !current.is_empty() {
            lines.push(std::mem::take(current));
        }
    };
    let mut index = 0;
    for p in points {
        if p.iter().all(|&v| drawable(v)) {
            if index % stride == 0 {
                current.push(p);
            }
            last = Some(p);
            index += 1;
        } else {
            flush(&mut current, &mut last, &mut lines);
            index = 0;
        }
    }
    flush(&mut current, &mut last, &mut lines);
    lines
}

/// The start of the path and the targets of modes Φ (p_d1) and B (p_d2), where the run has them.
fn marks(records: &[LogRecord]) -> Vec<(String, Point)> {
    let drawn = |p: &Point| p.iter().all(|&v| drawable(v));
    let mut marks = Vec::new();
    if let Some(start) = records.iter().map(|r| r.position).find(drawn) {
        marks.push(("start".to_string(), start));
    }
    for (mode, name) in [
        (LoggedMode::Approach, "p_d1"),
        (LoggedMode::Surface, "p_d2"),
    ] {
        if let Some(target) = records
            .iter()
            .filter(|r| r.mode == mode)
            .map(|r| r.reference)
            .rfind(drawn)
        {
            marks.push((name.to_string(), target));
        }
    }
    marks
}

/// The chart's coordinates of a world point. plotters' 3-D box has its second axis vertical; the world's
/// z is up, so it goes there. Swapping two axes mirrors the scene, so world y is negated onto the depth
/// axis (and its labels negated back): a rotation, and the picture is the world as seen.
fn to_chart(p: &Point) -> (f64, f64, f64) {
    (p[0], p[2], -p[1])
}

impl Figure for Scene {
    fn size(&self) -> (u32, u32) {
        (1100, 1000)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&WHITE)?;
        let [x, y, z] = self.bounds.0;
        // The chart's ranges, per chart axis (see `to_chart`).
        let lo = [x.0, z.0, -y.1];
        let hi = [x.1, z.1, -y.0];
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FONT, TITLE_SIZE))
            .margin(20)
            .build_cartesian_3d(lo[0]..hi[0], lo[1]..hi[1], lo[2]..hi[2])?;
        self.fit_view(&mut chart, lo, hi);
        draw_axes(&mut chart, lo, hi)?;
        self.draw_wireframes(&mut chart)?;
        self.draw_bad_regions(&mut chart)?;
        self.draw_arm(&mut chart)?;
        self.draw_path(&mut chart)?;
        self.draw_marks(&mut chart)?;
        if let Some(note) = &self.note {
            draw_note(root, note)?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font((FONT, TICK_SIZE))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(150, 150, 150))
            .draw()?;
        Ok(())
    }
}

impl Scene {
    /// Gives each axis a length on screen proportional to its span, then sets the view, scaled so that the
    /// box (`lo`–`hi`, chart coordinates) fills the plotting area.
    fn fit_view<DB: DrawingBackend>(&self, chart: &mut SceneChart<'_, DB>, lo: Point, hi: Point) {
        // Each axis as long on screen as its span asks (the longest as long as plotters' default, 4/5 of
        // the plotting area's smaller side), then the view (setting the pixel range resets it).
        let (area_x, area_y) = chart.plotting_area().get_pixel_range();
        let longest = f64::from((area_x.end - area_x.start).min(area_y.end - area_y.start)) * 0.8;
        let largest = (0..3).map(|k| self.bounds.span(k)).fold(0.0_f64, f64::max);
        let pixels = |k: usize| (longest * self.bounds.span(k) / largest).round().max(1.0) as i32;
        chart.set_3d_pixel_range((pixels(0), pixels(2), pixels(1)));
        let (yaw, pitch) = (self.yaw, self.pitch);
        let view = |scale: f64| {
            move |mut p: ProjectionMatrixBuilder| {
                p.yaw = yaw;
                p.pitch = pitch;
                p.scale = scale;
                p.into_matrix()
            }
        };
        // Scale the view so that the box fills the plotting area whatever its shape, leaving room around
        // it for the tick labels and the axis names.
        chart.with_projection(view(1.0));
        let (mut min, mut max) = ((i32::MAX, i32::MAX), (i32::MIN, i32::MIN));
        for corner in 0..8 {
            let p: Point =
                std::array::from_fn(|k| if corner >> k & 1 == 0 { lo[k] } else { hi[k] });
            let (u, v) = chart.as_coord_spec().translate(&(p[0], p[1], p[2]));
            (min, max) = ((min.0.min(u), min.1.min(v)), (max.0.max(u), max.1.max(v)));
        }
        let fits = f64::min(
            f64::from(area_x.end - area_x.start - 200) / f64::from((max.0 - min.0).max(1)),
            f64::from(area_y.end - area_y.start - 120) / f64::from((max.1 - min.1).max(1)),
        );
        chart.with_projection(view(fits.clamp(0.3, 3.0)));
    }

    /// The obstacles' and the surface's wireframes, with a legend entry each.
    fn draw_wireframes<DB: DrawingBackend>(
        &self,
        chart: &mut SceneChart<'_, DB>,
    ) -> Result<(), DrawError> {
        let grey = RGBColor(150, 150, 150);
        draw_wireframe(
            chart,
            &self.obstacles,
            grey.stroke_width(1),
            "obstacles",
            grey,
        )?;
        let teal = RGBColor(40, 120, 160);
        draw_wireframe(
            chart,
            &self.surface,
            teal.mix(0.55).stroke_width(1),
            "surface",
            teal,
        )
    }

    /// The bad regions in the box, each a disc with a rim, with one legend entry.
    fn draw_bad_regions<DB: DrawingBackend>(
        &self,
        chart: &mut SceneChart<'_, DB>,
    ) -> Result<(), DrawError> {
        // Bad regions: a sphere projects to a disc; its radius on screen is the largest projected length of
        // a radius, tried along a few directions.
        let mut first = true;
        for (centre, radius) in &self.bad_regions {
            if !self.bounds.contains(centre) || !drawable(*radius) {
                continue;
            }
            let spec = chart.as_coord_spec();
            let c = spec.translate(&to_chart(centre));
            let px = (0..12)
                .map(|i| {
                    let (a, b) = (PI * (i / 4) as f64 / 3.0, PI * (i % 4) as f64 / 4.0);
                    let d = [a.cos() * b.cos(), a.cos() * b.sin(), a.sin()];
                    let q = spec.translate(&to_chart(&std::array::from_fn(|k| {
                        centre[k] + radius * d[k]
                    })));
                    f64::from(q.0 - c.0).hypot(f64::from(q.1 - c.1))
                })
                .fold(2.0, f64::max)
                // No larger than the canvas: a huge disc would cost its area in pixels to fill.
                .min(2000.0);
            let disc = Circle::new(
                to_chart(centre),
                px.round() as i32,
                BAD_REGION.mix(0.45).filled(),
            );
            let rim = Circle::new(
                to_chart(centre),
                px.round() as i32,
                BAD_REGION.stroke_width(1),
            );
            let drawn = chart.draw_series([disc, rim])?;
            if std::mem::take(&mut first) {
                drawn
                    .label("bad regions")
                    .legend(|(x, y)| Circle::new((x + 10, y), 6, BAD_REGION.mix(0.6).filled()));
            }
        }
        Ok(())
    }

    /// The path, one colour and legend entry per mode, then the tracking reference over it, dashed.
    fn draw_path<DB: DrawingBackend>(
        &self,
        chart: &mut SceneChart<'_, DB>,
    ) -> Result<(), DrawError> {
        for mode in MODES {
            let color = mode_color(mode);
            let mut first = true;
            for (_, line) in self.path.iter().filter(|(m, _)| *m == mode) {
                let drawn = chart.draw_series(LineSeries::new(
                    line.iter().map(to_chart),
                    color.stroke_width(2),
                ))?;
                if std::mem::take(&mut first) {
                    drawn
                        .label(format!("path ({})", mode.name()))
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                        });
                }
            }
        }
        // The reference over the path, dashed, so that both show where they coincide.
        let mut first = true;
        for line in &self.reference {
            let style = REFERENCE.stroke_width(2);
            let drawn = chart.draw_series(DashedLineSeries::new(
                line.iter().map(to_chart),
                9,
                5,
                style,
            ))?;
            if std::mem::take(&mut first) {
                drawn.label("tracking reference").legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], style.stroke_width(3))
                });
            }
        }
        Ok(())
    }

    /// The arm's chains, the base to the end effector through every joint frame's origin: light grey at
    /// the start, dark grey at the end, a dot at each joint.
    fn draw_arm<DB: DrawingBackend>(
        &self,
        chart: &mut SceneChart<'_, DB>,
    ) -> Result<(), DrawError> {
        for (k, (label, pieces)) in self.arm.iter().enumerate() {
            let color = if k == 0 { ARM_START } else { ARM_END };
            let mut first = true;
            for piece in pieces {
                let drawn = chart.draw_series(LineSeries::new(
                    piece.iter().map(to_chart),
                    color.stroke_width(4),
                ))?;
                if std::mem::take(&mut first) {
                    drawn.label(label.clone()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(4))
                    });
                }
                chart.draw_series(
                    piece
                        .iter()
                        .map(|p| Circle::new(to_chart(p), 4, color.filled())),
                )?;
            }
        }
        Ok(())
    }

    /// The marked points: a cross and the point's name.
    fn draw_marks<DB: DrawingBackend>(
        &self,
        chart: &mut SceneChart<'_, DB>,
    ) -> Result<(), DrawError> {
        let mark_style = (FONT, TICK_SIZE).into_font();
        for (name, at) in &self.marks {
            let p = to_chart(at);
            chart.draw_series([EmptyElement::at(p)
                + Cross::new((0, 0), 6, BLACK.stroke_width(2))
                + Text::new(name.clone(), (8, -18), mark_style.clone())])?;
        }
        Ok(())
    }
}

/// The wireframe `lines` in `style`, with one legend entry `label`, a line of colour `legend`.
fn draw_wireframe<DB: DrawingBackend>(
    chart: &mut SceneChart<'_, DB>,
    lines: &[Polyline],
    style: ShapeStyle,
    label: &str,
    legend: RGBColor,
) -> Result<(), DrawError> {
    let mut first = true;
    for line in lines {
        let drawn = chart.draw_series(LineSeries::new(line.iter().map(to_chart), style))?;
        if std::mem::take(&mut first) {
            drawn
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], legend));
        }
    }
    Ok(())
}

/// The axes: ticks in metres (the depth axis's negated back to world y), the grid, and the axis names.
fn draw_axes<DB: DrawingBackend>(
    chart: &mut SceneChart<'_, DB>,
    lo: Point,
    hi: Point,
) -> Result<(), DrawError> {
    let metres = |v: &f64| tick(*v);
    let negated = |v: &f64| tick(-v);
    chart
        .configure_axes()
        .label_style((FONT, TICK_SIZE))
        .x_formatter(&metres)
        .y_formatter(&metres)
        .z_formatter(&negated)
        .light_grid_style(RGBColor(238, 238, 238))
        .bold_grid_style(RGBColor(215, 215, 215))
        .max_light_lines(2)
        .draw()?;
    draw_axis_names(chart, lo, hi)
}

/// A tick label, m, with two decimals and without the "-0.00" that rounding a tiny negative gives.
fn tick(v: f64) -> String {
    let text = format!("{v:.2}");
    if text.bytes().all(|b| matches!(b, b'-' | b'0' | b'.')) {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}

/// The 3-D chart as the scene draws it: chart coordinates (x, z, −y) of the world.
type SceneChart<'a, DB> =
    ChartContext<'a, DB, Cartesian3d<RangedCoordf64, RangedCoordf64, RangedCoordf64>>;

/// Writes each axis's name beside the middle of the edge on which plotters puts its tick labels, beyond
/// those labels. plotters' 3-D axes have no names of their own; the edge is found the way plotters finds
/// it (among the edges bounding a back panel, the one nearest the viewer, then the highest on screen).
fn draw_axis_names<DB: DrawingBackend>(
    chart: &SceneChart<'_, DB>,
    lo: Point,
    hi: Point,
) -> Result<(), DrawError> {
    let spec = chart.as_coord_spec();
    let depth = |p: [f64; 3]| spec.projected_depth(&p[0], &p[1], &p[2]);
    let screen = |p: [f64; 3]| spec.translate(&(p[0], p[1], p[2]));
    // The coordinate of each axis's back panel: the end farther from the viewer.
    let back: [f64; 3] = std::array::from_fn(|i| {
        let mut far = lo;
        far[i] = hi[i];
        if depth(lo) >= depth(far) {
            lo[i]
        } else {
            hi[i]
        }
    });
    let centre = screen(std::array::from_fn(|k| 0.5 * (lo[k] + hi[k])));
    let centre = (f64::from(centre.0), f64::from(centre.1));
    // Chart axis → (name, world axis): the chart's second axis is world z, its third world y.
    for (axis, name) in [(0, "x (m)"), (1, "z (m)"), (2, "y (m)")] {
        let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
        let mut edges = Vec::new();
        for (fixed, free) in [(i, j), (j, i)] {
            for value in [lo[free], hi[free]] {
                let mut start = lo;
                start[fixed] = back[fixed];
                start[free] = value;
                let mut end = start;
                end[axis] = hi[axis];
                edges.push((start, end));
            }
        }
        let Some((start, end)) = edges
            .into_iter()
            .min_by_key(|&(s, e)| (depth(s) + depth(e), screen(s).1 + screen(e).1))
        else {
            continue;
        };
        // Across the edge on screen, away from the box's centre, far enough to clear the tick labels
        // (which stand out horizontally, so more so the more horizontal the way out is).
        let (b, e) = (screen(start), screen(end));
        let along = (f64::from(e.0 - b.0), f64::from(e.1 - b.1));
        let length = along.0.hypot(along.1).max(1.0);
        let mut out = (-along.1 / length, along.0 / length);
        let edge_mid = (f64::from(b.0 + e.0) / 2.0, f64::from(b.1 + e.1) / 2.0);
        if (edge_mid.0 - centre.0) * out.0 + (edge_mid.1 - centre.1) * out.1 < 0.0 {
            out = (-out.0, -out.1);
        }
        let distance = 42.0 + 48.0 * out.0.abs();
        let offset = (
            (out.0 * distance).round() as i32,
            (out.1 * distance).round() as i32,
        );
        let anchor = Pos::new(HPos::Center, VPos::Center);
        let middle: [f64; 3] = std::array::from_fn(|k| 0.5 * (start[k] + end[k]));
        let style = TextStyle::from((FONT, LABEL_SIZE).into_font())
            .color(&RGBColor(40, 40, 40))
            .pos(anchor);
        chart.plotting_area().draw(
            &(EmptyElement::at((middle[0], middle[1], middle[2])) + Text::new(name, offset, style)),
        )?;
    }
    Ok(())
}
