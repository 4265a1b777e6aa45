//! `surfnav run` end to end: the embedded paper scenario through the binary, and its errors.

use std::process::Command;

fn surfnav(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_surfnav"))
        .args(args)
        .output()
        .expect("run surfnav")
}

#[test]
fn the_paper_scenario_runs_and_writes_its_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let output = surfnav(&["run", "--out", out.to_str().unwrap(), "--json"]);
    assert!(
        output.status.success(),
        "surfnav run failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&output.stdout).expect("JSON summary on stdout");
    let on_disk: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary, on_disk,
        "the printed and the written summary differ"
    );
    for key in [
        "/approach/t_switch_s",
        "/surface/final_position_error_m",
        "/surface/final_orientation_error_rad",
        "/surface/final_normal_force_n",
        "/tracking/max_error_outside_bad_regions_m",
        "/tracking/rms_error_m",
        "/tracking/normal_force_rms_error_n",
        "/tracking/normal_force_rms_error_outside_bad_regions_n",
        "/min_clearance_m",
        "/collisions",
        "/lyapunov_increases",
        "/sim_time_s",
        "/wall_time_s",
        "/real_time_factor",
    ] {
        assert!(
            summary.pointer(key).is_some_and(|v| !v.is_null()),
            "summary.json lacks {key}"
        );
    }
    assert_eq!(summary["collisions"], 0);
    // The robot that ran, its file and the code: the PUMA-560's generated functions and dynamics.
    assert_eq!(summary["robot"]["name"], "puma560");
    assert_eq!(
        summary["robot"]["file"],
        "embedded codegen/robots/puma560.toml"
    );
    assert_eq!(summary["robot"]["controller"], "Puma560");
    assert_eq!(summary["robot"]["plant"], "GeneratedModel<Puma560, 6, 172>");
    let log = std::fs::read_to_string(out.join("log.csv")).unwrap();
    assert!(log.lines().count() > 1000, "log.csv has too few rows");
    for figure in [
        "scene_3d",
        "position",
        "joints",
        "tracking_error",
        "normal_force",
        "modes",
        "lyapunov",
    ] {
        for ext in ["png", "svg"] {
            let path = out.join(format!("{figure}.{ext}"));
            assert!(
                std::fs::metadata(&path).is_ok_and(|m| m.len() > 1000),
                "{} missing or empty",
                path.display()
            );
        }
    }
}

#[test]
fn a_bad_scenario_is_a_one_line_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "this is = not [ a scenario").unwrap();
    let out = dir.path().join("out");
    for (args, needle) in [
        (
            vec![
                "run",
                "/nonexistent/scenario.toml",
                "--out",
                out.to_str().unwrap(),
            ],
            "/nonexistent/scenario.toml",
        ),
        (
            vec!["run", bad.to_str().unwrap(), "--out", out.to_str().unwrap()],
            "bad.toml",
        ),
    ] {
        let output = surfnav(&args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(
            stderr.trim_end().lines().count(),
            1,
            "{args:?}: not one line: {stderr}"
        );
        assert!(
            stderr.contains(needle),
            "{args:?}: `{stderr}` does not name `{needle}`"
        );
        assert!(!out.exists(), "{args:?}: wrote {}", out.display());
    }
}

/// The paper scenario with `edit` applied, written into `dir`.
fn edited_paper(dir: &std::path::Path, edit: impl Fn(&str) -> String) -> std::path::PathBuf {
    let paper =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml"))
            .unwrap();
    let edited = edit(&paper);
    assert_ne!(edited, paper, "the edit changed nothing");
    let path = dir.join("edited.toml");
    std::fs::write(&path, edited).unwrap();
    path
}

#[test]
fn a_run_that_does_not_complete_its_task_exits_1_with_its_reason_and_writes_its_report() {
    // Mode Φ given 0.2 s: it cannot reach the belt (the paper's switch is at about 3 s).
    let dir = tempfile::tempdir().unwrap();
    let scenario = edited_paper(dir.path(), |paper| {
        with_number(paper, "approach_max_s = ", "0.2")
    });
    let out = dir.path().join("out");
    let output = surfnav(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert_eq!(
        stderr.trim_end(),
        "error: the run failed: mode Φ never reached the belt within its phase limit"
    );
    // The summary is printed and written all the same: the failure is the run's, not the input's.
    assert!(String::from_utf8_lossy(&output.stdout).contains("switch Φ → B at"));
    assert!(out.join("summary.json").is_file());
}

/// `text` with the number after the first `key` replaced by `value`.
fn with_number(text: &str, key: &str, value: &str) -> String {
    let start = text.find(key).expect("key") + key.len();
    let end = start
        + text[start..]
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap();
    format!("{}{value}{}", &text[..start], &text[end..])
}
