//! The report of a run: files, formats, atomicity, and robustness to odd data.
//!
//! The run here is synthetic: a made-up but plausible motion through the paper's scene (approach the
//! ellipsoid, move on it to p_d2, track a reference that crosses a bad region and leave the reference
//! there). Set `SURFNAV_REPORT_KEEP=DIR` to also write its report to DIR and look at the figures.

use std::collections::BTreeSet;
use std::fs;
use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use surfnav::report::{
    ForcePanel, ReportError, summary_table, write_force_comparison, write_report,
};
use surfnav::simulation::log::{
    ApproachSummary, DrawnEllipsoid, FaultSet, FaultSummary, LogRecord, LoggedMode, RobotRun,
    Summary, SurfaceSummary, TrackingSummary, WorldGeometry,
};

const FIGURES: [&str; 8] = [
    "scene_3d",
    "scene_3d_surface",
    "position",
    "joints",
    "tracking_error",
    "normal_force",
    "modes",
    "lyapunov",
];

/// Semi-axes of the paper's ellipsoid, centred at the origin.
const AXES: [f64; 3] = [0.5, 0.3, 0.2];

fn geometry() -> WorldGeometry {
    let ellipsoid = |c: [f64; 3], a: [f64; 3]| DrawnEllipsoid {
        center: Vector3::from(c),
        axes: Vector3::from(a),
        rotation: Matrix3::identity(),
    };
    WorldGeometry {
        surface: ellipsoid([0.0; 3], AXES),
        obstacles: vec![
            ellipsoid([-0.2, -0.5, 0.0], [0.08, 0.06, 0.1]),
            ellipsoid([0.2, -0.4, -0.5], [0.1, 0.1, 0.08]),
        ],
        bad_regions: vec![
            (Vector3::new(-0.25, 0.15, 0.14), 0.04),
            (Vector3::new(0.25, 0.15, 0.14), 0.04),
            (Vector3::new(-0.25, -0.15, -0.14), 0.04),
        ],
        epsilon: 0.01,
        // An arm of three links from below the surface, drawn at the start and the end.
        arm: ["arm at the start", "arm at the end"]
            .into_iter()
            .zip([0.3, -0.3])
            .map(|(label, y)| {
                let chain = [
                    [0.0, 0.0, -0.9],
                    [0.0, 0.0, -0.5],
                    [0.3, y, -0.5],
                    [0.2, -0.15, -0.2],
                ];
                (
                    label.to_owned(),
                    chain.iter().map(|p| Vector3::from(*p)).collect(),
                )
            })
            .collect(),
    }
}

/// `p` pushed radially onto the ellipsoid.
fn onto_surface(p: [f64; 3]) -> [f64; 3] {
    let s = (0..3).map(|k| (p[k] / AXES[k]).powi(2)).sum::<f64>().sqrt();
    p.map(|v| v / s)
}

fn lerp(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
    std::array::from_fn(|k| a[k] + (b[k] - a[k]) * s)
}

fn smooth(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// A 12 s run at `hz`: approach until 3 s, surface until 6 s, tracking after.
fn run(hz: f64) -> Vec<LogRecord> {
    let start = [-0.33, -0.41, -0.08];
    let contact = onto_surface(start);
    let p_d2 = [0.2475, -0.1475, -0.1375];
    let bad = [-0.25, -0.15, -0.14];
    let (radius, margin) = (0.04, 0.01);
    let n = (12.0 * hz) as usize;
    (0..n)
        .map(|i| {
            let t = i as f64 / hz;
            let (mode, position, reference, force, lyapunov) = if t < 3.0 {
                let p = lerp(start, contact, smooth(t / 3.0));
                (
                    LoggedMode::Approach,
                    p,
                    [0.0; 3],
                    0.0,
                    2.0 * (-3.0 * t).exp(),
                )
            } else if t < 6.0 {
                let p = onto_surface(lerp(contact, p_d2, smooth((t - 3.0) / 2.5)));
                let force = 5.0 * (1.0 - (-(t - 3.0) * 8.0).exp() * (12.0 * (t - 3.0)).cos());
                (
                    LoggedMode::Surface,
                    p,
                    p_d2,
                    force,
                    0.5 * (-2.5 * (t - 3.0)).exp(),
                )
            } else {
                // The reference runs along the ellipsoid at z ≈ p_d2's, through the third bad region.
                let theta = -0.78 - 1.9 * (t - 6.0) / 6.0;
                let reference = onto_surface([0.363 * theta.cos(), 0.2178 * theta.sin(), -0.1375]);
                let away: [f64; 3] = std::array::from_fn(|k| reference[k] - bad[k]);
                let d = away.iter().map(|v| v * v).sum::<f64>().sqrt();
                let p = if d < radius + margin {
                    // Leave the reference: go round the bad region.
                    std::array::from_fn(|k| bad[k] + away[k] / d * (radius + margin))
                } else {
                    std::array::from_fn(|k| reference[k] + 0.002 * (7.0 * t + k as f64).sin())
                };
                let force = 5.0 + 0.3 * (3.0 * t).sin();
                (
                    LoggedMode::Tracking,
                    p,
                    reference,
                    force,
                    1e-3 * (1.0 + (5.0 * t).sin().powi(2)),
                )
            };
            let q = std::array::from_fn(|k| 0.3 * (k as f64 + 1.0) * (0.4 * t + k as f64).sin());
            let qd = std::array::from_fn(|k| 0.12 * (k as f64 + 1.0) * (0.4 * t + k as f64).cos());
            let tau = std::array::from_fn(|k| 20.0 / (k as f64 + 1.0) * (0.7 * t).cos());
            let desired_force = if t < 3.0 {
                5.0
            } else {
                5.0 + if t >= 6.0 { 0.3 * (3.0 * t).sin() } else { 0.0 }
            };
            let in_bad = mode == LoggedMode::Tracking
                && (0..3)
                    .map(|k| (reference[k] - bad[k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
                    < radius;
            LogRecord {
                t,
                mode,
                q,
                qd,
                tau,
                faults: FaultSet::NONE,
                position,
                rpy: [0.1 * t.sin(), 0.5, -1.0 + 0.01 * t],
                reference,
                reference_in_bad_region: in_bad,
                normal_force: force,
                desired_force,
                lyapunov,
                min_clearance: 0.05 + 0.1 * (0.3 * t).cos().abs(),
            }
        })
        .collect()
}

fn summary() -> Summary {
    Summary {
        robot: RobotRun {
            name: "puma560".into(),
            file: "embedded codegen/robots/puma560.toml".into(),
            file_fnv1a64: "fa34c3e07fad4930".into(),
            controller: "Puma560".into(),
            plant: "GeneratedModel<Puma560, 6, 172>".into(),
        },
        approach: ApproachSummary {
            t_switch_s: Some(3.0),
            switches: 1,
        },
        surface: SurfaceSummary {
            t_converged_s: Some(5.5),
            final_position_error_m: 8.4e-4,
            final_orientation_error_rad: 0.012,
            final_normal_force_n: 4.98,
        },
        tracking: TrackingSummary {
            t_start_s: Some(6.0),
            max_error_outside_bad_regions_m: 3.2e-3,
            rms_error_m: 1.1e-3,
            normal_force_rms_error_n: 0.21,
            normal_force_rms_error_outside_bad_regions_n: 0.07,
            min_bad_region_clearance_m: 0.0045,
        },
        min_clearance_m: 0.0123,
        min_clearance_pair: "sphere 2 (link 3) – obstacle 1".to_string(),
        collisions: 0,
        lyapunov_increases: 2,
        lyapunov_tolerance: 1e-9,
        faults: FaultSummary::default(),
        real_loop: surfnav::simulation::log::LoopSummary::default(),
        sim_time_s: 12.0,
        wall_time_s: 1.92,
        real_time_factor: 6.25,
    }
}

fn expected_names() -> BTreeSet<String> {
    let mut names: BTreeSet<String> = ["summary.json", "log.csv"].map(String::from).into();
    for figure in FIGURES {
        names.insert(format!("{figure}.png"));
        names.insert(format!("{figure}.svg"));
    }
    names
}

/// Every entry of `dir`, by name (temporary files included, which is the point).
fn entries(dir: &Path) -> BTreeSet<String> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

/// Width and height from a PNG's IHDR, after checking the signature and decoding the whole image.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} has no PNG signature",
        path.display()
    );
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let frame = reader.next_frame(&mut pixels).unwrap();
    // Not blank: a figure has lines and text in several colours.
    let colours: BTreeSet<&[u8]> = pixels[..frame.buffer_size()].chunks(3).collect();
    assert!(
        colours.len() > 20,
        "{} has only {} colours",
        path.display(),
        colours.len()
    );
    (frame.width, frame.height)
}

/// Checks that `svg` is well-formed as far as its tags go: every element opened is closed, in order.
fn check_xmlish(name: &str, svg: &str) {
    assert!(
        svg.trim_start().starts_with("<svg"),
        "{name} does not start with <svg"
    );
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(open) = rest.find('<') {
        let close = rest[open..]
            .find('>')
            .unwrap_or_else(|| panic!("{name}: unclosed tag"))
            + open;
        let tag = &rest[open + 1..close];
        if tag.starts_with('?') || tag.starts_with('!') {
            // A declaration or a comment.
        } else if let Some(end) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop(),
                Some(end.trim()),
                "{name}: </{end}> closes the wrong element"
            );
        } else if !tag.ends_with('/') {
            stack.push(tag.split_whitespace().next().unwrap_or(""));
        }
        rest = &rest[close + 1..];
    }
    assert!(stack.is_empty(), "{name}: elements left open: {stack:?}");
}

#[test]
fn a_report_has_every_file_and_each_is_readable() {
    let records = run(50.0);
    assert_eq!(records.len(), 600);
    let dir = tempfile::tempdir().unwrap();
    // A directory that does not exist yet, two levels down: write_report creates it.
    let out = dir.path().join("runs/first");
    let written = write_report(&out, &records, &summary(), &geometry()).unwrap();
    if let Some(keep) = std::env::var_os("SURFNAV_REPORT_KEEP") {
        write_report(Path::new(&keep), &records, &summary(), &geometry()).unwrap();
    }

    let names: BTreeSet<String> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, expected_names());
    assert_eq!(written.len(), names.len(), "no file is listed twice");
    assert_eq!(
        entries(&out),
        expected_names(),
        "exactly these files, no temporary left behind"
    );
    for path in &written {
        assert!(path.starts_with(&out));
        assert!(
            fs::metadata(path).unwrap().len() > 0,
            "{} is empty",
            path.display()
        );
    }

    for figure in FIGURES {
        let expected = match figure {
            "scene_3d" | "scene_3d_surface" => (1100, 1000),
            "modes" => (1200, 400),
            _ => (1200, 700),
        };
        assert_eq!(
            png_size(&out.join(format!("{figure}.png"))),
            expected,
            "{figure}.png"
        );
        let svg = fs::read_to_string(out.join(format!("{figure}.svg"))).unwrap();
        check_xmlish(figure, &svg);
        assert!(
            svg.contains(&format!(r#"width="{}""#, expected.0)),
            "{figure}.svg has the PNG's size"
        );
    }

    // The plotted series are in the SVGs: the legend names them, and their lines have their colours
    // (the paper's: blue x / q1, red y / q2, green z / q3, …).
    let svg = |name: &str| fs::read_to_string(out.join(format!("{name}.svg"))).unwrap();
    let position = svg("position");
    for label in [
        "x",
        "y",
        "z",
        "x reference",
        "End-effector position",
        "t (s)",
        "position (m)",
    ] {
        assert!(
            position.contains(&format!(">{label}<")) || position.contains(label),
            "position.svg lacks {label}"
        );
    }
    for colour in ["#0046DC", "#DC141E", "#009628"] {
        assert!(
            position.contains(&format!(r#"stroke="{colour}""#)),
            "position.svg has no {colour} line"
        );
    }
    assert!(
        position.matches("<polyline").count() >= 6,
        "three positions and three references"
    );
    let joints = svg("joints");
    for k in 1..=6 {
        assert!(
            joints.contains(&format!(">q{k}<")) || joints.contains(&format!("q{k}")),
            "joints.svg lacks q{k}"
        );
    }
    for colour in [
        "#0046DC", "#DC141E", "#009628", "#00B4C8", "#C800C8", "#D7B900",
    ] {
        assert!(
            joints.contains(&format!(r#"stroke="{colour}""#)),
            "joints.svg has no {colour} line"
        );
    }
    let tracking = svg("tracking_error");
    for label in [
        "e_x",
        "e_y",
        "e_z",
        "‖e‖",
        "±ε = ±0.01 m",
        "reference in a bad region",
    ] {
        assert!(tracking.contains(label), "tracking_error.svg lacks {label}");
    }
    let force = svg("normal_force");
    assert!(force.contains("normal force F") && force.contains("desired force"));
    let modes = svg("modes");
    for mode in ["approach", "surface", "tracking", "fault"] {
        assert!(modes.contains(mode), "modes.svg lacks {mode}");
    }
    let lyapunov = svg("lyapunov");
    assert!(
        lyapunov.contains("log scale"),
        "V spans more than two decades, so a log axis"
    );
    let scene = svg("scene_3d");
    for label in [
        "surface",
        "obstacles",
        "bad regions",
        "tracking reference",
        "path (approach)",
        "p_d2",
        "start",
        "arm at the start",
        "arm at the end",
    ] {
        assert!(scene.contains(label), "scene_3d.svg lacks {label}");
    }
    // The arm's chains in their colours (the start's light grey, the end's dark grey).
    for colour in ["#AFAFAF", "#464646"] {
        assert!(
            scene.contains(colour),
            "scene_3d.svg has no arm in {colour}"
        );
    }
    assert!(svg("scene_3d_surface").contains("bad regions"));
}

#[test]
fn the_csv_has_a_row_per_record_and_gives_the_numbers_back() {
    let records = run(50.0);
    let dir = tempfile::tempdir().unwrap();
    write_report(dir.path(), &records, &summary(), &geometry()).unwrap();

    let mut reader = csv::Reader::from_path(dir.path().join("log.csv")).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header.len(), 34);
    assert_eq!(&header[..3], ["t_s", "mode", "q1_rad"]);
    assert!(header.contains(&"qd6_rad_s".to_string()) && header.contains(&"tau1_nm".to_string()));
    assert_eq!(&header[20..23], ["x_m", "y_m", "z_m"]);
    assert_eq!(
        &header[30..],
        [
            "normal_force_n",
            "desired_force_n",
            "lyapunov",
            "min_clearance_m"
        ]
    );

    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), records.len());
    for (row, r) in rows.iter().zip(&records) {
        assert_eq!(row.len(), 34);
        let f = |i: usize| row[i].parse::<f64>().unwrap();
        assert_eq!(f(0), r.t);
        assert_eq!(&row[1], r.mode.name());
        for k in 0..6 {
            assert_eq!(f(2 + k), r.q[k]);
            assert_eq!(f(8 + k), r.qd[k]);
            assert_eq!(f(14 + k), r.tau[k]);
        }
        for k in 0..3 {
            assert_eq!(f(20 + k), r.position[k]);
            assert_eq!(f(23 + k), r.rpy[k]);
            assert_eq!(f(26 + k), r.reference[k]);
        }
        assert_eq!(&row[29], if r.reference_in_bad_region { "1" } else { "0" });
        assert_eq!(
            [f(30), f(31), f(32), f(33)],
            [r.normal_force, r.desired_force, r.lyapunov, r.min_clearance]
        );
    }
    assert!(
        records.iter().any(|r| r.reference_in_bad_region),
        "the synthetic run crosses a bad region"
    );
}

#[test]
fn summary_json_parses_back_with_every_key() {
    let dir = tempfile::tempdir().unwrap();
    write_report(dir.path(), &run(20.0), &summary(), &geometry()).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    let expected = [
        ("/approach/t_switch_s", 3.0),
        ("/surface/final_position_error_m", 8.4e-4),
        ("/surface/final_orientation_error_rad", 0.012),
        ("/surface/final_normal_force_n", 4.98),
        ("/tracking/max_error_outside_bad_regions_m", 3.2e-3),
        ("/tracking/rms_error_m", 1.1e-3),
        ("/tracking/normal_force_rms_error_n", 0.21),
        (
            "/tracking/normal_force_rms_error_outside_bad_regions_n",
            0.07,
        ),
        ("/min_clearance_m", 0.0123),
        ("/collisions", 0.0),
        ("/lyapunov_increases", 2.0),
        ("/sim_time_s", 12.0),
        ("/wall_time_s", 1.92),
        ("/real_time_factor", 6.25),
    ];
    for (pointer, value) in expected {
        let found = json
            .pointer(pointer)
            .unwrap_or_else(|| panic!("summary.json lacks {pointer}"));
        assert_eq!(found.as_f64(), Some(value), "{pointer}");
    }
    assert_eq!(json["min_clearance_pair"], "sphere 2 (link 3) – obstacle 1");
}

#[test]
fn a_directory_under_a_regular_file_is_a_clean_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("not-a-directory");
    fs::write(&file, "x").unwrap();
    let out = file.join("report");
    let error = write_report(&out, &run(20.0), &summary(), &geometry()).unwrap_err();
    assert!(matches!(error, ReportError::CreateDir { .. }), "{error:?}");
    let message = error.to_string();
    assert!(
        message.contains(&out.display().to_string()),
        "the error names the directory: {message}"
    );
    assert!(!message.contains('\n'), "one line: {message}");
    assert_eq!(
        entries(dir.path()),
        BTreeSet::from(["not-a-directory".to_string()])
    );
    assert_eq!(fs::read_to_string(&file).unwrap(), "x");
}

#[test]
fn a_failure_midway_names_the_file_and_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    // A directory where log.csv should go: writing the temporary file works, renaming it over a
    // directory does not.
    fs::create_dir(dir.path().join("log.csv")).unwrap();
    let error = write_report(dir.path(), &run(20.0), &summary(), &geometry()).unwrap_err();
    let message = error.to_string();
    assert!(matches!(error, ReportError::Write { .. }), "{error:?}");
    assert!(
        message.contains("log.csv"),
        "the error names the file: {message}"
    );
    assert!(!message.contains('\n'), "one line: {message}");
    // summary.json came first and is whole; nothing else is there, no temporary file either.
    assert_eq!(
        entries(dir.path()),
        BTreeSet::from(["log.csv".to_string(), "summary.json".to_string()])
    );
    assert!(
        fs::read_dir(dir.path().join("log.csv"))
            .unwrap()
            .next()
            .is_none()
    );
    serde_json::from_str::<serde_json::Value>(
        &fs::read_to_string(dir.path().join("summary.json")).unwrap(),
    )
    .unwrap();
}

#[test]
fn non_finite_values_do_not_break_the_report() {
    let mut records = run(20.0);
    records[10].position[1] = f64::NAN;
    records[50].lyapunov = f64::NAN;
    records[51].lyapunov = f64::INFINITY;
    records[100].normal_force = f64::NAN;
    records[130].reference = [f64::NAN; 3];
    records[150].q[3] = f64::NEG_INFINITY;
    records[200].t = f64::NAN;
    // Finite but absurd, as a diverging simulation logs: the axes must still be drawable.
    records[220].q[0] = 1e300;
    records[221].q[0] = -f64::MAX;
    records[230].position = [f64::MAX, -1e300, 1e-300];
    records[235].lyapunov = 1e300;
    let mut summary = summary();
    summary.tracking.min_bad_region_clearance_m = f64::INFINITY;
    summary.real_time_factor = f64::NAN;
    let dir = tempfile::tempdir().unwrap();
    write_report(dir.path(), &records, &summary, &geometry()).unwrap();
    assert_eq!(entries(dir.path()), expected_names());

    let csv = fs::read_to_string(dir.path().join("log.csv")).unwrap();
    assert!(csv.contains("NaN") && csv.contains("-inf"));
    assert_eq!(csv.lines().count(), records.len() + 1);
    // The table says `–` for a value that is not finite, never `NaN` or `inf`.
    let table = summary_table(&summary);
    assert!(!table.contains("NaN") && !table.contains("inf"), "{table}");
    assert!(
        table.contains("min bad-region clearance       –\n"),
        "{table}"
    );
    assert!(
        table.contains("real-time factor               –\n"),
        "{table}"
    );
}

#[test]
fn odd_runs_still_give_every_file() {
    // No records at all, a single record, and a run that never leaves the approach.
    let all = run(20.0);
    let approach_only: Vec<LogRecord> = all
        .iter()
        .filter(|r| r.mode == LoggedMode::Approach)
        .copied()
        .collect();
    let mut geometry = geometry();
    for records in [&[][..], &all[..1], &approach_only[..]] {
        let dir = tempfile::tempdir().unwrap();
        write_report(dir.path(), records, &summary(), &geometry).unwrap();
        assert_eq!(entries(dir.path()), expected_names());
    }
    // No obstacles, no bad regions, no ε.
    geometry.obstacles.clear();
    geometry.bad_regions.clear();
    geometry.epsilon = f64::NAN;
    let dir = tempfile::tempdir().unwrap();
    write_report(dir.path(), &all, &summary(), &geometry).unwrap();
    assert_eq!(entries(dir.path()), expected_names());
}

#[test]
fn a_long_run_is_decimated_for_drawing_but_logged_whole() {
    // 60 s at 1 kHz, as a long run has: the figures draw at most a few thousand points a series.
    let records: Vec<LogRecord> = run(5_000.0);
    assert_eq!(records.len(), 60_000);
    let dir = tempfile::tempdir().unwrap();
    let started = std::time::Instant::now();
    write_report(dir.path(), &records, &summary(), &geometry()).unwrap();
    eprintln!(
        "report of {} records in {:.2?}",
        records.len(),
        started.elapsed()
    );

    let csv = fs::read_to_string(dir.path().join("log.csv")).unwrap();
    assert_eq!(csv.lines().count(), records.len() + 1);
    let joints = fs::read_to_string(dir.path().join("joints.svg")).unwrap();
    for polyline in joints.split("<polyline").skip(1) {
        let points = polyline
            .split("points=\"")
            .nth(1)
            .and_then(|p| p.split('"').next())
            .unwrap_or("");
        let n = points.split_whitespace().count();
        assert!(n <= 4_100, "a series of {n} points");
    }
    let biggest = fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".svg"))
        .map(|e| e.metadata().unwrap().len())
        .max()
        .unwrap();
    assert!(biggest < 2_000_000, "an SVG of {biggest} bytes");
}

#[test]
fn the_summary_table_is_aligned_and_says_what_happened() {
    let table = summary_table(&summary());
    for needle in [
        "puma560",
        "embedded codegen/robots/puma560.toml (FNV-1a fa34c3e07fad4930)",
        "controller Puma560, plant GeneratedModel<Puma560, 6, 172>",
        "switch Φ → B at",
        "3.000 s (1 switch)",
        "0.84 mm",
        "0.0120 rad (0.69°)",
        "4.980 N",
        "3.20 mm",
        "1.10 mm",
        "0.210 N",
        "12.30 mm (sphere 2 (link 3) – obstacle 1)",
        "collisions",
        "Lyapunov increases",
        "2 (tolerance 1e-9)",
        "12.000 s",
        "1.920 s",
        "6.25×",
    ] {
        assert!(
            table.contains(needle),
            "the table lacks {needle:?}:\n{table}"
        );
    }
    // Every value starts in the same column (counted in characters: Φ and → are one each).
    let columns: BTreeSet<usize> = table
        .lines()
        .map(|line| {
            let chars: Vec<char> = line.chars().collect();
            (11..chars.len())
                .find(|&i| chars[i - 2] == ' ' && chars[i - 1] == ' ' && chars[i] != ' ')
                .unwrap()
        })
        .collect();
    assert_eq!(columns.len(), 1, "values start in one column:\n{table}");

    let mut never = summary();
    never.approach = ApproachSummary {
        t_switch_s: None,
        switches: 0,
    };
    never.tracking.t_start_s = None;
    let table = summary_table(&never);
    assert!(table.contains("never (0 switches)"), "{table}");
}

#[test]
fn phases_that_never_came_read_as_dashes_not_nan() {
    // A run that never reached the surface: what `simulation::run` leaves in the summary then.
    let mut summary = summary();
    summary.approach = ApproachSummary {
        t_switch_s: None,
        switches: 0,
    };
    summary.surface = SurfaceSummary {
        t_converged_s: None,
        final_position_error_m: f64::NAN,
        final_orientation_error_rad: f64::NAN,
        final_normal_force_n: f64::NAN,
    };
    summary.tracking = TrackingSummary {
        t_start_s: None,
        max_error_outside_bad_regions_m: f64::NAN,
        rms_error_m: f64::NAN,
        normal_force_rms_error_n: f64::NAN,
        normal_force_rms_error_outside_bad_regions_n: f64::NAN,
        min_bad_region_clearance_m: f64::NAN,
    };
    let table = summary_table(&summary);
    assert!(!table.contains("NaN"), "{table}");
    for label in [
        "final position error",
        "final orientation error",
        "final normal force",
        "max error outside bad regions",
        "RMS error",
        "normal force RMS error",
        "min bad-region clearance",
    ] {
        let line = table
            .lines()
            .find(|l| l.contains(label))
            .unwrap_or_else(|| panic!("no {label} in {table}"));
        assert!(line.trim_end().ends_with('–'), "{line}");
    }
    assert!(table.contains("never"), "{table}");
}

#[test]
fn the_force_comparison_is_two_whole_images() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (run(20.0), run(50.0));
    let groups = [
        ForcePanel {
            title: "first",
            runs: vec![("20 Hz", a.as_slice()), ("50 Hz", b.as_slice())],
        },
        ForcePanel {
            title: "empty",
            runs: vec![("none", &a[..0])],
        },
    ];
    let files = write_force_comparison(dir.path(), "force", &groups).unwrap();
    let names: Vec<_> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["force.png", "force.svg"]);
    let png = fs::read(&files[0]).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let svg = fs::read_to_string(&files[1]).unwrap();
    // Both panels' titles and every run's label are drawn.
    for text in ["first", "empty", "20 Hz", "50 Hz", "none"] {
        assert!(svg.contains(text), "{text} missing");
    }
    // Under a regular file: the directory error, naming it.
    let file = dir.path().join("file");
    fs::write(&file, "x").unwrap();
    let error = write_force_comparison(&file.join("out"), "force", &groups).unwrap_err();
    assert!(matches!(error, ReportError::CreateDir { .. }), "{error:?}");
}
