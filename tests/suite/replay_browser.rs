//! `replay.html` in a real browser: the paper's run and the UR5's, each opened from `file://` in headless
//! Chromium (tests/suite/support/cdp.rs). The page must load with no console error or failed load; three
//! screenshots (t = 0, mid-run, the end) must be neither blank nor alike; the end effector the page draws
//! at a time t must project, with the page's own camera, to where the logged position of that time does,
//! and the screenshot must show the end effector's colour there; the arm, the surface, the obstacles and
//! the force arrow must cover pixels. The screenshots land in `CARGO_TARGET_TMPDIR/replay_browser/`.

use crate::support::cdp;

use std::path::{Path, PathBuf};
use std::process::Command;

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use serde_json::Value;
use surfnav::report::replay::{frame_indices, read_log};
use surfnav::simulation::log::LogRecord;

/// The page's size in the browser, CSS px (device scale 1, so also screenshot px).
const WIDTH: u32 = 1200;
const HEIGHT: u32 = 800;
/// The acceptance bound on the paper run's page.
const MAX_PAGE_BYTES: u64 = 3_000_000;
/// The end effector's colour on the page (`EE` in page.js).
const END_EFFECTOR_RGB: [u8; 3] = [0xff, 0x1f, 0xa8];

fn run(scenario: Option<&Path>, out: &Path) {
    let mut command = Command::new(env!("CARGO_BIN_EXE_surfnav"));
    command.arg("run");
    if let Some(scenario) = scenario {
        command.arg(scenario);
    }
    let output = command.arg("--out").arg(out).output().expect("run surfnav");
    assert!(
        output.status.success(),
        "surfnav run failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
}

fn screenshots_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("replay_browser")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

struct Image {
    width: usize,
    height: usize,
    rgb: Vec<[u8; 3]>,
}

impl Image {
    fn decode(png_bytes: &[u8]) -> Image {
        let mut decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
        decoder.set_transformations(png::Transformations::normalize_to_color8());
        let mut reader = decoder.read_info().unwrap();
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buffer).unwrap();
        let channels = info.color_type.samples();
        let rgb = buffer[..info.buffer_size()]
            .chunks(channels)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        Image {
            width: info.width as usize,
            height: info.height as usize,
            rgb,
        }
    }

    fn at(&self, x: usize, y: usize) -> [u8; 3] {
        self.rgb[y * self.width + x]
    }

    /// The share of pixels unlike the page's background (#f4f5f7).
    fn drawn_share(&self) -> f64 {
        let background = [0xf4, 0xf5, 0xf7];
        let drawn = self
            .rgb
            .iter()
            .filter(|p| distance(**p, background) > 6)
            .count();
        drawn as f64 / self.rgb.len() as f64
    }

    /// The share of pixels that differ from `other`'s.
    fn changed_share(&self, other: &Image) -> f64 {
        assert_eq!((self.width, self.height), (other.width, other.height));
        let changed = self
            .rgb
            .iter()
            .zip(&other.rgb)
            .filter(|(a, b)| distance(**a, **b) > 6)
            .count();
        changed as f64 / self.rgb.len() as f64
    }
}

/// The largest channel difference.
fn distance(a: [u8; 3], b: [u8; 3]) -> u8 {
    (0..3).map(|i| a[i].abs_diff(b[i])).max().unwrap()
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

/// `p` (world, m) on the page, CSS px from its top left, through the camera's view and projection
/// matrices as the page reports them (column-major) and the canvas's box.
fn project(camera: &Value, p: [f64; 3]) -> (f64, f64) {
    let matrix = |key: &str| {
        let m: Vec<f64> = camera[key].as_array().unwrap().iter().map(number).collect();
        Matrix4::from_column_slice(&m)
    };
    let clip = matrix("projection") * matrix("view") * Vector4::new(p[0], p[1], p[2], 1.0);
    assert!(clip.w > 0.0, "{p:?} is behind the camera");
    let (ndc_x, ndc_y) = (clip.x / clip.w, clip.y / clip.w);
    let (left, top) = (number(&camera["left"]), number(&camera["top"]));
    let (width, height) = (number(&camera["width"]), number(&camera["height"]));
    (
        left + (ndc_x + 1.0) / 2.0 * width,
        top + (1.0 - ndc_y) / 2.0 * height,
    )
}

/// The surface's implicit function at `p`: Σ (xᵢ/aᵢ)² in its own axes (1 on it, < 1 inside).
fn implicit(surface: &Value, p: [f64; 3]) -> f64 {
    let v = |key: &str| -> Vec<f64> {
        surface[key]
            .as_array()
            .unwrap()
            .iter()
            .map(number)
            .collect()
    };
    let rows: Vec<Vec<f64>> = surface["rotation"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(number).collect())
        .collect();
    let rotation = Matrix3::from_fn(|i, j| rows[i][j]);
    let local =
        rotation.transpose() * (Vector3::from(p) - Vector3::from_column_slice(&v("center")));
    let axes = v("semi_axes");
    (0..3).map(|i| (local[i] / axes[i]).powi(2)).sum()
}

/// The logged record a page frame shows: its time is the record's, rounded to 1 µs.
fn record_at(records: &[LogRecord], t: f64) -> &LogRecord {
    let record = records
        .iter()
        .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
        .unwrap();
    assert!((record.t - t).abs() < 1e-6, "no record at t = {t}");
    record
}

/// Opens `page`, checks what the module's doc says, and returns the browser for more checks.
fn check_page(page: &Path, log: &Path, name: &str, robot: &str) -> cdp::Browser {
    let records = read_log(log).unwrap();
    let scene: Value =
        serde_json::from_str(&std::fs::read_to_string(log.with_file_name("scene.json")).unwrap())
            .unwrap();
    let surface = scene["surface"].clone();
    let frames = frame_indices(&records);
    let mut browser = cdp::Browser::start(WIDTH, HEIGHT).unwrap();
    browser
        .open(page, "window.surfnav && window.surfnav.ready")
        .unwrap();
    let hook = browser
        .evaluate(
            "({ robot: surfnav.robot, frames: surfnav.frames, t0: surfnav.t0, t1: surfnav.t1 })",
        )
        .unwrap();
    assert_eq!(hook["robot"], robot, "{name}: the page's robot");
    assert_eq!(
        hook["frames"].as_u64(),
        Some(frames.len() as u64),
        "{name}: frames"
    );
    let (t0, t1) = (number(&hook["t0"]), number(&hook["t1"]));
    assert!((t0 - records[0].t).abs() < 1e-6 && (t1 - records.last().unwrap().t).abs() < 1e-6);

    // The first frame pressing with at least 90 % of F^d (the force arrow is long there), halfway, the end.
    let touching = frames
        .iter()
        .map(|&i| &records[i])
        .find(|r| r.normal_force > 0.9 * r.desired_force && r.desired_force > 0.0)
        .expect("a frame in contact")
        .t;
    let times = [t0, touching, (t0 + t1) / 2.0, t1];
    browser.evaluate("surfnav.panels(false)").unwrap();
    let dir = screenshots_dir(name);
    let mut shots = Vec::new();
    for (k, &t) in times.iter().enumerate() {
        let at = browser
            .evaluate(&format!("surfnav.endEffectorScreen({t})"))
            .unwrap();
        let camera = browser.evaluate("surfnav.camera()").unwrap();
        let shown = number(&at["t"]);
        let record = record_at(&records, shown);
        // The drawn end effector (the last link frame's pose from Rust times the tool) is the logged one.
        let world: Vec<f64> = at["world"].as_array().unwrap().iter().map(number).collect();
        for i in 0..3 {
            assert!(
                (world[i] - record.position[i]).abs() < 1e-4,
                "{name}, t = {shown}: drawn end effector {world:?}, logged {:?}",
                record.position
            );
        }
        // The trace drawn up to t ends there too, or on the surface beside it where the contact spring
        // has the end effector inside the surface.
        let trace_end = browser.evaluate(&format!("surfnav.traceEnd({t})")).unwrap();
        let trace_end: Vec<f64> = trace_end.as_array().unwrap().iter().map(number).collect();
        let gap = (Vector3::from_column_slice(&trace_end) - Vector3::from(record.position)).norm();
        let inside = implicit(&surface, record.position) < 1.0;
        if inside {
            let on = implicit(&surface, [trace_end[0], trace_end[1], trace_end[2]]);
            assert!(
                (on - 1.0).abs() < 1e-3 && gap < 0.02,
                "{name}, t = {shown}: the trace ends at {trace_end:?} (F = {on}), {gap} m from the end effector inside the surface"
            );
        } else {
            assert!(
                gap < 1e-4,
                "{name}, t = {shown}: the trace ends {gap} m from the end effector"
            );
        }
        let (x, y) = project(&camera, record.position);
        let (page_x, page_y) = (number(&at["x"]), number(&at["y"]));
        assert!(
            (x - page_x).abs() < 0.5 && (y - page_y).abs() < 0.5,
            "{name}, t = {shown}: the logged end effector projects to ({x:.2}, {y:.2}), the page says ({page_x:.2}, {page_y:.2})"
        );
        let png_bytes = browser.screenshot().unwrap();
        std::fs::write(dir.join(format!("t{k}.png")), &png_bytes).unwrap();
        let image = Image::decode(&png_bytes);
        assert_eq!(
            (image.width, image.height),
            (WIDTH as usize, HEIGHT as usize)
        );
        // The end effector is drawn over everything: its colour is at the logged position's pixel.
        assert!(
            x >= 0.0 && y >= 0.0 && x < WIDTH as f64 && y < HEIGHT as f64,
            "{name}: off the page"
        );
        let pixel = image.at(x as usize, y as usize);
        assert!(
            distance(pixel, END_EFFECTOR_RGB) <= 8,
            "{name}, t = {shown}: the pixel at the logged end effector is {pixel:?}, not the end effector's"
        );
        let drawn = image.drawn_share();
        assert!(
            drawn > 0.05,
            "{name}, t = {shown}: {:.1} % drawn, blank",
            100.0 * drawn
        );
        shots.push((shown, image));
    }
    let [(_, first), _, (_, middle), (_, last)] = &shots[..] else {
        unreachable!()
    };
    for (a, b, what) in [
        (first, middle, "t = 0 and mid-run"),
        (middle, last, "mid-run and the end"),
        (first, last, "t = 0 and the end"),
    ] {
        let changed = a.changed_share(b);
        assert!(
            changed > 0.002,
            "{name}: the screenshots at {what} differ in {:.3} % of pixels",
            100.0 * changed
        );
    }

    // What covers pixels at the first contact, from the page's flat-id render.
    let coverage = browser
        .evaluate(&format!("surfnav.coverage({touching})"))
        .unwrap();
    for kind in [
        "arm",
        "surface",
        "obstacles",
        "force",
        "endEffector",
        "trace",
    ] {
        let pixels = number(&coverage["counts"][kind]);
        assert!(
            pixels > 20.0,
            "{name}: `{kind}` covers {pixels} px at t = {touching}: {coverage}"
        );
    }
    browser.evaluate("surfnav.panels(true)").unwrap();
    // A last round trip: events the page sent before it are in.
    browser.evaluate("1").unwrap();
    assert!(
        browser.problems().is_empty(),
        "{name}: {:?}",
        browser.problems()
    );
    browser
}

#[test]
fn the_paper_runs_page_shows_the_run_in_chromium() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    run(None, &out);
    let page = out.join("replay.html");
    let bytes = std::fs::metadata(&page).unwrap().len();
    assert!(
        bytes <= MAX_PAGE_BYTES,
        "replay.html is {bytes} bytes, over {MAX_PAGE_BYTES}"
    );
    let mut browser = check_page(&page, &out.join("log.csv"), "paper", "puma560");
    // Playing moves time on (the timeline's own clock, not the test's).
    browser
        .evaluate("surfnav.setTime(surfnav.t0); document.getElementById('play').click()")
        .unwrap();
    let moved = browser
        .evaluate("new Promise((done) => setTimeout(() => done(Number(document.getElementById('scrub').value)), 500))")
        .unwrap();
    let t0 = number(&browser.evaluate("surfnav.t0").unwrap());
    assert!(number(&moved) > t0, "play did not move the time: {moved}");
    browser.evaluate("1").unwrap();
    assert!(browser.problems().is_empty(), "{:?}", browser.problems());
}

#[test]
fn the_ur5s_page_draws_the_ur5() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ur5");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/ur5_melon.toml");
    run(Some(&scenario), &out);
    check_page(&out.join("replay.html"), &out.join("log.csv"), "ur5", "ur5");
}
