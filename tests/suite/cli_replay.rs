//! `surfnav replay DIR` and `surfnav run --no-replay`: the page remade from a run's folder is the page the
//! run wrote, byte for byte (log.csv reads back as the very numbers logged); a missing or damaged log or
//! scene is a one-line error naming the file, with the folder left as it was.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn surfnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_surfnav"))
        .args(args)
        .output()
        .expect("run surfnav")
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A one-line error on stderr that names `file` and says `what`, and a failing exit.
fn assert_one_line_error(output: &Output, file: &str, what: &str) {
    assert!(!output.status.success(), "surfnav replay succeeded");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    assert!(
        stderr.contains(file) && stderr.contains(what),
        "`{stderr}` lacks `{file}` or `{what}`"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn replay_remakes_the_runs_page_and_refuses_a_damaged_folder() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let run = surfnav(&["run", "--out", path(&out)]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let page = out.join("replay.html");
    let written = fs::read(&page).unwrap();

    // Remade from log.csv and scene.json alone: the same page.
    fs::remove_file(&page).unwrap();
    let replay = surfnav(&["replay", path(&out)]);
    assert!(
        replay.status.success(),
        "{}",
        String::from_utf8_lossy(&replay.stderr)
    );
    assert!(String::from_utf8_lossy(&replay.stdout).contains("replay.html"));
    assert!(
        fs::read(&page).unwrap() == written,
        "the remade page differs from the run's"
    );

    // A damaged log: a number that is not one, on line 100.
    let log = out.join("log.csv");
    let good_log = fs::read_to_string(&log).unwrap();
    let mut lines: Vec<String> = good_log.lines().map(str::to_owned).collect();
    lines[99] = lines[99].replacen(',', ",x", 2);
    fs::write(&log, lines.join("\n")).unwrap();
    assert_one_line_error(&surfnav(&["replay", path(&out)]), "log.csv", "line 100");
    assert!(
        fs::read(&page).unwrap() == written,
        "a failed replay touched the page"
    );

    // A log cut off mid-row (just before a comma, so the last row lacks its later fields).
    let cut = good_log[..good_log.len() / 2].rfind(',').unwrap();
    fs::write(&log, &good_log[..cut]).unwrap();
    assert_one_line_error(&surfnav(&["replay", path(&out)]), "log.csv", "fields");
    // No log.
    fs::remove_file(&log).unwrap();
    assert_one_line_error(&surfnav(&["replay", path(&out)]), "log.csv", "");
    fs::write(&log, &good_log).unwrap();

    // A damaged scene.
    let scene = out.join("scene.json");
    let good_scene = fs::read_to_string(&scene).unwrap();
    fs::write(&scene, &good_scene[..good_scene.len() / 2]).unwrap();
    assert_one_line_error(
        &surfnav(&["replay", path(&out)]),
        "scene.json",
        "not a scene",
    );
    fs::write(
        &scene,
        good_scene.replacen("\"radius\": ", "\"radius\": -", 1),
    )
    .unwrap();
    assert_one_line_error(&surfnav(&["replay", path(&out)]), "scene.json", "radius");
    assert!(
        fs::read(&page).unwrap() == written,
        "a failed replay touched the page"
    );
    // Not a run's folder at all.
    assert_one_line_error(
        &surfnav(&["replay", path(&dir.path().join("nothing"))]),
        "scene.json",
        "",
    );
}

#[test]
fn no_replay_writes_the_scene_but_no_page() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let run = surfnav(&["run", "--out", path(&out), "--no-replay"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(out.join("scene.json").is_file());
    assert!(!out.join("replay.html").exists());
    // The page can still be made from the folder.
    let replay = surfnav(&["replay", path(&out)]);
    assert!(
        replay.status.success(),
        "{}",
        String::from_utf8_lossy(&replay.stderr)
    );
    assert!(out.join("replay.html").is_file());
}

#[test]
fn a_sweep_start_gets_its_own_page() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("start");
    let run = surfnav(&[
        "run",
        "--start-from-sweep",
        "7:3",
        "--in-target-cell",
        "--out",
        path(&out),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let page = fs::read_to_string(out.join("replay.html")).unwrap();
    assert!(page.contains("<title>surfnav replay: paper (sweep start 7:3)</title>"));
    let scene: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("scene.json")).unwrap()).unwrap();
    assert_eq!(scene["start"], "7:3");
    // The start's page shows its own run: its first frame is the drawn start, not the paper's p(0).
    let paper = dir.path().join("paper");
    assert!(surfnav(&["run", "--out", path(&paper)]).status.success());
    let first_row = |dir: &Path| {
        fs::read_to_string(dir.join("log.csv"))
            .unwrap()
            .lines()
            .nth(1)
            .unwrap()
            .to_owned()
    };
    assert_ne!(first_row(&out), first_row(&paper));
}
