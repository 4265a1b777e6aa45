//! A start given as joint angles (issue 29, item 1): `targets.start = { q = [...] }` in a scenario file and
//! `surfnav run --start-q`, held to the checks of a start given as a pose.

use std::process::Command;

use surfnav::scenario::{PAPER_TOML, Scenario};

const PAPER_START: &str = "start = { position = [-0.33, -0.41, -0.08], rpy = [0.0, 0.0, 1.5] }";

/// The paper's scenario with its start replaced by `start` (the inline table's contents).
fn paper_starting(start: &str) -> String {
    assert!(
        PAPER_TOML.contains(PAPER_START),
        "fixture: paper.toml's start"
    );
    PAPER_TOML.replacen(PAPER_START, &format!("start = {{ {start} }}"), 1)
}

fn joints(q: &[f64]) -> String {
    q.iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn refusal(text: &str) -> String {
    let message = Scenario::from_toml_str(text, None)
        .expect_err("the start should be refused")
        .to_string();
    assert!(!message.contains('\n'), "not one line: {message:?}");
    message
}

#[test]
fn a_joint_start_at_the_pose_starts_branch_is_the_same_scenario() {
    let paper = Scenario::paper().unwrap();
    let q0 = paper.q0.q;
    let text = paper_starting(&format!("q = [{}]", joints(q0.as_slice())));
    let s = Scenario::from_toml_str(&text, None).unwrap();
    assert_eq!(s.q0.q, q0);
    // p(0) is the forward kinematics of q(0), which the paper's inverse kinematics solved for its p(0).
    assert!((s.start.position - paper.start.position).norm() < 1e-9);
    assert!((s.start.rotation - paper.start.rotation).norm() < 1e-9);
    assert_eq!(s.q_surface_target.q, paper.q_surface_target.q);
    assert_eq!(s.params.0, paper.params.0);
}

#[test]
fn a_joint_start_is_refused_as_a_pose_start_is() {
    let both = refusal(&paper_starting(
        "position = [-0.33, -0.41, -0.08], q = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    ));
    assert!(
        both.starts_with("targets.start:") && both.contains("not both"),
        "{both}"
    );
    let orientation_only = refusal(&paper_starting(
        "rpy = [0.0, 0.0, 1.5], q = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    ));
    assert!(orientation_only.contains("not both"), "{orientation_only}");
    let neither = refusal(&paper_starting("rpy = [0.0, 0.0, 1.5]"));
    assert!(neither.starts_with("targets.start:"), "{neither}");
    let short = refusal(&paper_starting("q = [0.0, 0.0, 0.0]"));
    assert!(
        short.contains("targets.start.q") && short.contains("invalid length 3"),
        "{short}"
    );
    let limits = refusal(&paper_starting("q = [9.0, 0.0, 0.0, 0.0, 0.0, 0.0]"));
    assert!(
        limits.starts_with("targets.start:")
            && limits.contains("q1 = 9")
            && limits.contains("joint limits"),
        "{limits}"
    );
    // The upper arm pushed down into the ellipsoid, as the collision monitor measures it.
    let collision = refusal(&paper_starting("q = [-0.37, 0.4, -1.1, 0.0, 1.0, 3.2]"));
    assert!(
        collision.starts_with("targets.start:")
            && collision.contains("in collision")
            && collision.contains("overlaps the surface"),
        "{collision}"
    );
    let nan = refusal(&paper_starting("q = [-0.37, nan, -1.1, 0.0, 1.0, 3.2]"));
    assert!(nan.contains("targets.start.q[1]"), "{nan}");
}

fn surfnav(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_surfnav"))
        .args(args)
        .output()
        .expect("run surfnav")
}

#[test]
fn surfnav_run_from_the_papers_q0_by_start_q_logs_the_same_run() {
    let q0 = Scenario::paper().unwrap().q0.q;
    let list = q0
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(",");
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    for (out, extra) in [(&a, None), (&b, Some(format!("--start-q={list}")))] {
        let mut args = vec!["run", "--no-replay", "--out", out.to_str().unwrap()];
        args.extend(extra.as_deref());
        let output = surfnav(&args);
        assert!(
            output.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let log = |d: &std::path::Path| std::fs::read(d.join("log.csv")).unwrap();
    assert!(log(&a) == log(&b), "--start-q at q(0) changed log.csv");
}

#[test]
fn surfnav_run_start_q_errors_are_one_line_with_status_2() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    for (args, says) in [
        (vec!["--start-q", "1,2,3"], "give 6 joint angles"),
        (vec!["--start-q=-0.37,0.4,-1.1,0,1,3.2"], "in collision"),
        (vec!["--start-q=0,0,0,0,0,9"], "q6 = 9 is not within"),
        (
            vec!["--start-q=0,0,0,0,0,0", "--start-from-sweep", "1:2"],
            "cannot be used with",
        ),
    ] {
        let mut all = vec!["run", "--out", out.to_str().unwrap()];
        all.extend(args);
        let output = surfnav(&all);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{all:?}: {stderr}");
        assert!(stderr.contains(says), "{all:?}: {stderr}");
        if !says.contains("cannot") {
            assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        }
        assert!(!out.exists(), "{all:?} wrote {}", out.display());
    }
}
