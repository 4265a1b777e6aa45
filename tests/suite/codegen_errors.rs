//! `make codegen` (codegen/build.py) on a robot file it cannot build: one line on stderr naming the file and
//! the key, exit status 1, nothing written, never a Python traceback, so that the file is named and can be
//! fixed or moved out of the robots folder. The files are the UR5's robot file with one fault each.
//!
//! Runs with the project's venv (`make codegen` makes it); without it each test prints why and passes.

use crate::common;

use std::path::Path;
use std::process::Command;

use common::venv::{ROOT, python_with};

/// build.py on a robots folder holding only `ur5.toml` = the UR5's file edited by `edit`; asserts the refusal.
fn assert_refused(edit: impl Fn(&str) -> String, needles: &[&str]) {
    let Some(python) = python_with("casadi") else {
        return;
    };
    let robots = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    let ur5 = std::fs::read_to_string(Path::new(ROOT).join("codegen/robots/ur5.toml")).unwrap();
    let file = robots.path().join("ur5.toml");
    std::fs::write(&file, edit(&ur5)).unwrap();
    let (tapes, c) = (out.path().join("tapes"), out.path().join("c"));
    let output = Command::new(python)
        .arg(Path::new(ROOT).join("codegen/build.py"))
        .arg("--robots")
        .arg(robots.path())
        .arg("--out-tapes")
        .arg(&tapes)
        .arg("--out-c")
        .arg(&c)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr)
        .trim_end()
        .to_owned();
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains('\n'), "not one line: {stderr:?}");
    assert!(!stderr.contains("Traceback"), "{stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    let name = file.display().to_string();
    for needle in [name.as_str()].iter().chain(needles) {
        assert!(stderr.contains(needle), "{needle:?} not in {stderr:?}");
    }
    assert!(!tapes.exists() && !c.exists(), "build.py wrote output");
}

/// The UR5's file with its first `[[links]]` entry written twice: 7 joints.
fn seven_joints(ur5: &str) -> String {
    let start = ur5.find("[[links]]").unwrap();
    let end = start + 1 + ur5[start + 1..].find("[[links]]").unwrap();
    format!("{}{}", &ur5[..end], &ur5[start..])
}

#[test]
fn a_robot_file_of_seven_joints_is_refused_by_its_count() {
    assert_refused(seven_joints, &["links", "7 joints", "6 revolute joints"]);
}

#[test]
fn an_elbow_measure_that_vanishes_everywhere_is_refused_by_key() {
    // o₂ − o₁ of the UR5 lies along joint 2's axis (the shoulder's lateral offset): L = 0.
    let edit = |ur5: &str| {
        ur5.replace(
            "elbow = { points = [2, 3, 4], axis = 2 }",
            "elbow = { points = [1, 2, 3], axis = 2 }",
        )
    };
    assert_refused(edit, &["singularities.elbow", "L = "]);
}

#[test]
fn a_singularity_entry_with_the_wrong_count_is_refused_by_key() {
    let edit = |ur5: &str| {
        ur5.replace(
            "wrist = { axes = [4, 6], sign_axis = 5 }",
            "wrist = { axes = [4, 5, 6], sign_axis = 5 }",
        )
    };
    assert_refused(
        edit,
        &["singularities.wrist.axes", "2 different joint numbers"],
    );
}

#[test]
fn a_robot_file_that_is_not_toml_is_refused() {
    assert_refused(|ur5: &str| format!("{ur5}\n[codegen\n"), &[]);
}
