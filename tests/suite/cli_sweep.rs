//! `surfnav sweep` end to end on a short scenario (`tests/scenarios/sweep_short.toml`): the files it
//! writes, that `summary.json` agrees with `sweep.csv`, that the CSV does not depend on the number of
//! threads, that `surfnav run --start-from-sweep S:K` reruns row K alone, that no table prints `NaN`, and
//! its argument errors; and on `tests/scenarios/sweep_no_targets.toml`, where no random target can be
//! drawn, that such starts are rows of their own rather than the end of the sweep.

use crate::support::cli;

use cli::succeeded;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENARIO: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/scenarios/sweep_short.toml"
);
/// A scenario whose one bad region leaves no random target 2 cm clear of it (its comments say how).
const NO_TARGETS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/scenarios/sweep_no_targets.toml"
);
const N: usize = 8;
/// A seed whose sweep has both starts that complete and starts that fail (1 and 7 of 8 with this scenario
/// and controller), so that both kinds are checked and rerun. Should a change of the controller leave only
/// one kind, choose another seed.
const SEED: &str = "3";

fn surfnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_surfnav"))
        .args(args)
        .output()
        .expect("run surfnav")
}

/// Runs the sweep of the short scenario into `out` and returns its CSV as header → column, one map per
/// row.
fn sweep(out: &Path, threads: &str, extra: &[&str]) -> (String, Vec<BTreeMap<String, String>>) {
    let mut args = vec!["--seed", SEED, "--threads", threads];
    args.extend_from_slice(extra);
    let (text, rows, _) = sweep_of(SCENARIO, N, out, &args);
    (text, rows)
}

/// Runs `surfnav sweep scenario --n n --out out` with `extra`, checks that it succeeded, printed no `NaN`
/// and wrote a CSV with a cause column and no `NaN`, and returns the CSV, its rows (header → column) and
/// what it printed.
fn sweep_of(
    scenario: &str,
    n: usize,
    out: &Path,
    extra: &[&str],
) -> (String, Vec<BTreeMap<String, String>>, String) {
    let n = n.to_string();
    let mut args = vec!["sweep", scenario, "--n", &n, "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let output = surfnav(&args);
    succeeded(&output, "surfnav sweep");
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(!stdout.contains("NaN"), "`NaN` printed: {stdout}");
    let text = std::fs::read_to_string(out.join("sweep.csv")).expect("sweep.csv");
    assert!(!text.contains("NaN"), "`NaN` in sweep.csv: {text}");
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    let rows = reader
        .records()
        .map(|r| {
            let r = r.expect("a CSV row");
            assert_eq!(r.len(), header.len(), "row of the wrong width");
            header
                .iter()
                .cloned()
                .zip(r.iter().map(str::to_owned))
                .collect()
        })
        .collect();
    assert!(
        header.iter().any(|h| h == "cause"),
        "no cause column: {header:?}"
    );
    (text, rows, stdout)
}

fn time(row: &BTreeMap<String, String>, column: &str) -> Option<f64> {
    let v = &row[column];
    (!v.is_empty()).then(|| v.parse().unwrap_or_else(|_| panic!("{column} = {v:?}")))
}

/// The number at `path` (object keys, outermost first) of a JSON text as serde_json pretty-prints it, read
/// with Rust's correctly rounded parser: serde_json's default one can be an ulp off, and these numbers are
/// compared exactly. `None` for `null`. A one-key path must name a key that occurs once.
fn json_number(text: &str, path: &[&str]) -> Option<f64> {
    let mut rest = text;
    for (i, key) in path.iter().enumerate() {
        let needle = format!("\"{key}\": ");
        if path.len() == 1 {
            assert_eq!(rest.matches(&needle).count(), 1, "{key} is not unique");
        }
        let at = rest
            .find(&needle)
            .unwrap_or_else(|| panic!("no {key} in {text}"));
        rest = &rest[at + needle.len()..];
        if i + 1 < path.len() {
            // The object the next key is in: up to its closing brace (these objects hold no others).
            rest = &rest[..rest.find('}').expect("an object")];
        }
    }
    let value = rest.split([',', '\n', '}']).next().unwrap().trim();
    (value != "null").then(|| {
        value
            .parse()
            .unwrap_or_else(|_| panic!("{path:?} = {value:?}"))
    })
}

#[test]
fn a_sweep_writes_its_report_independent_of_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let (one, out) = (dir.path().join("one"), dir.path().join("two"));
    let (csv_one, rows) = sweep(&one, "1", &[]);
    let (csv_two, _) = sweep(&out, "2", &[]);
    assert_eq!(
        csv_one, csv_two,
        "sweep.csv differs between 1 and 2 threads"
    );

    for file in ["summary.json", "sweep.csv"] {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    for (figure, ext) in ["time_to_converge", "success_by_start"]
        .into_iter()
        .flat_map(|f| ["png", "svg"].map(|e| (f, e)))
    {
        let path = out.join(format!("{figure}.{ext}"));
        assert!(
            std::fs::metadata(&path).is_ok_and(|m| m.len() > 1000),
            "{} missing or empty",
            path.display()
        );
    }
    assert_eq!(rows.len(), N);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row["k"], k.to_string());
        assert_eq!(row["start"], format!("{SEED}:{k}"));
        if row["outcome"] == "refused" {
            // Refused before it moves: the reason, and no run.
            assert!(
                !row["error"].is_empty() && row["t_switch_s"].is_empty(),
                "start {k}"
            );
            continue;
        }
        assert_eq!(row["collisions"], "0", "start {k} collided");
        let clearance: f64 = row["min_clearance_m"].parse().unwrap();
        assert!(clearance > 0.0, "start {k}: clearance {clearance}");
    }
    // Random starts: no two alike.
    for a in 0..N {
        for b in a + 1..N {
            assert_ne!(rows[a]["q0_1_rad"], rows[b]["q0_1_rad"]);
        }
    }

    // summary.json against the rows it summarises.
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(summary["collisions"], 0);
    assert_eq!(summary["options"]["n"], N);
    let count =
        |f: &dyn Fn(&BTreeMap<String, String>) -> bool| rows.iter().filter(|r| f(r)).count();
    assert_eq!(
        summary["reached_surface"]["count"],
        count(&|r| time(r, "t_switch_s").is_some())
    );
    assert_eq!(
        summary["converged"]["count"],
        count(&|r| time(r, "t_converged_s").is_some())
    );
    assert_eq!(
        summary["completed"]["count"],
        count(&|r| r["outcome"] == "completed")
    );
    let failures: Vec<String> = rows
        .iter()
        .filter(|r| {
            !["completed", "refused", "start-refused", "target-refused"]
                .contains(&r["outcome"].as_str())
        })
        .map(|r| r["start"].clone())
        .collect();
    assert_eq!(summary["failures"], serde_json::json!(failures));
    // Every failure has a cause, a completed start none, and summary.json counts them with an example.
    let mut causes: BTreeMap<String, usize> = BTreeMap::new();
    for r in &rows {
        assert_eq!(
            r["cause"].is_empty(),
            r["outcome"] == "completed",
            "{}: outcome {}, cause {:?}",
            r["start"],
            r["outcome"],
            r["cause"]
        );
        if !r["cause"].is_empty() {
            *causes.entry(r["cause"].clone()).or_default() += 1;
        }
    }
    for (cause, count) in &causes {
        assert_eq!(summary["causes"][cause]["count"], *count, "{cause}");
        let example = summary["causes"][cause]["example"].as_str().unwrap();
        assert!(
            rows.iter()
                .any(|r| r["start"] == example && &r["cause"] == cause)
        );
    }
    let not_run = ["refused", "start-refused", "target-refused"];
    let runnable: Vec<_> = rows
        .iter()
        .filter(|r| !not_run.contains(&r["outcome"].as_str()))
        .collect();
    assert_eq!(summary["runnable"], runnable.len());
    assert_eq!(
        summary["torque_saturation_periods"],
        runnable
            .iter()
            .map(|r| r["saturated_periods"].parse::<u64>().unwrap())
            .sum::<u64>()
    );
    assert_eq!(summary["cells"].as_array().map(Vec::len), Some(8));
    let mut converge: Vec<f64> = rows
        .iter()
        .filter_map(|r| time(r, "t_converged_s"))
        .collect();
    converge.sort_by(f64::total_cmp);
    if let Some(&max) = converge.last() {
        assert_eq!(
            json_number(&text, &["time_to_converge_s", "max"]),
            Some(max)
        );
        let p50 = json_number(&text, &["time_to_converge_s", "p50"]).unwrap();
        assert!(converge.contains(&p50) && p50 <= max);
    }
    let smallest = runnable
        .iter()
        .map(|r| r["min_clearance_m"].parse::<f64>().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(
        json_number(&text, &["min_clearance", "clearance_m"]),
        Some(smallest)
    );
    // A run that completed had to reach the surface and converge first, in that order, and started in the
    // singularity cell of the branch at p_d2 (the singularity factors keep every run in its cell).
    for r in rows.iter().filter(|r| r["outcome"] == "completed") {
        assert_eq!(
            r["cell"], r["target_cell"],
            "{} completed from another cell",
            r["start"]
        );
        let (s, c, t) = (
            time(r, "t_switch_s").unwrap(),
            time(r, "t_converged_s").unwrap(),
            time(r, "t_tracking_start_s").unwrap(),
        );
        assert!(0.0 < s && s < c && c < t, "{}: {s} {c} {t}", r["start"]);
    }

    // A failure and a completed start alone again.
    let failed = runnable.iter().find(|r| r["outcome"] != "completed");
    let completed = rows.iter().find(|r| r["outcome"] == "completed");
    // Since the barrier and the joint term, a short sweep may have no failure: rerun one if there is.
    let completed = completed.expect("no start of the sweep completed");
    if let Some(failed) = failed {
        rerun_matches(failed, dir.path().join("failed"), &[]);
    }
    rerun_matches(completed, dir.path().join("completed"), &[]);
}

/// `surfnav run --start-from-sweep S:K` gives row K's start, outcome and times.
fn rerun_matches(row: &BTreeMap<String, String>, out: PathBuf, extra: &[&str]) {
    let mut args = vec![
        "run",
        SCENARIO,
        "--start-from-sweep",
        &row["start"],
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let output = surfnav(&args);
    succeeded(&output, "surfnav run --start-from-sweep");
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(!stdout.contains("NaN"), "`NaN` printed: {stdout}");
    assert!(
        stdout.contains(&format!("sweep start {}: q(0) = ", row["start"]))
            && stdout.contains(&format!("outcome {}\n", row["outcome"])),
        "outcome {} not in: {stdout}",
        row["outcome"]
    );
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
    for (key, column) in [
        ("t_switch_s", "t_switch_s"),
        ("t_converged_s", "t_converged_s"),
        ("t_start_s", "t_tracking_start_s"),
        ("sim_time_s", "sim_time_s"),
        ("min_clearance_m", "min_clearance_m"),
    ] {
        assert_eq!(
            json_number(&summary, &[key]),
            time(row, column),
            "{}: {column}",
            row["start"]
        );
    }
    // The log's first record is q(0).
    let log = std::fs::read_to_string(out.join("log.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(log.as_bytes());
    let header = reader.headers().unwrap().clone();
    let first = reader.records().next().unwrap().unwrap();
    for j in 1..=6 {
        let column = header
            .iter()
            .position(|h| h.starts_with(&format!("q{j}")))
            .unwrap_or_else(|| panic!("no q{j} column in log.csv: {header:?}"));
        let logged: f64 = first[column].parse().unwrap();
        let swept: f64 = row[&format!("q0_{j}_rad")].parse().unwrap();
        assert_eq!(logged, swept, "{}: q{j}(0)", row["start"]);
    }
}

#[test]
fn random_targets_are_drawn_per_start_and_rerun_alone() {
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain");
    let random = dir.path().join("random");
    let (_, fixed) = sweep(&plain, "2", &[]);
    let (_, rows) = sweep(&random, "2", &["--random-targets"]);
    for (k, (a, b)) in fixed.iter().zip(&rows).enumerate() {
        // The start is its own stream: the same q(0) with and without random targets.
        for j in 1..=6 {
            let c = format!("q0_{j}_rad");
            assert_eq!(a[&c], b[&c], "start {k}: {c}");
        }
        assert_eq!(b["collisions"], "0", "start {k} collided");
        assert_ne!(a["pd2_x_m"], b["pd2_x_m"], "start {k}: p_d2 not drawn");
        let target_draws: u32 = b["target_draws"].parse().unwrap();
        assert!(target_draws >= 1);
    }
    // A start that ran (not one recorded without a target), a failed one if there is.
    let ran: Vec<_> = rows
        .iter()
        .filter(|r| r["outcome"] != "target-refused")
        .collect();
    let row = ran
        .iter()
        .find(|r| r["outcome"] != "completed")
        .or(ran.first())
        .expect("no start of the random-target sweep ran");
    rerun_matches(row, dir.path().join("rerun"), &["--random-targets"]);
}

#[test]
fn starts_in_the_target_cell_are_all_in_it_and_rerun_alone() {
    let dir = tempfile::tempdir().unwrap();
    let (_, rows) = sweep(&dir.path().join("cell"), "2", &["--in-target-cell"]);
    for r in &rows {
        assert_eq!(
            r["cell"], r["target_cell"],
            "{}: drawn outside p_d2's cell",
            r["start"]
        );
        assert_eq!(r["collisions"], "0", "{} collided", r["start"]);
    }
    rerun_matches(&rows[0], dir.path().join("rerun"), &["--in-target-cell"]);
}

#[test]
fn starts_without_an_acceptable_target_are_rows_not_the_end_of_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("no-targets");
    let (_, rows, stdout) = sweep_of(NO_TARGETS, 3, &out, &["--random-targets"]);
    assert_eq!(rows.len(), 3);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r["start"], format!("1:{k}"));
        assert_eq!(r["outcome"], "target-refused");
        assert_eq!(r["cause"], "target-refused");
        assert_eq!(r["target_draws"], "1000");
        assert!(
            r["error"].starts_with("no acceptable p_d2 in 1000 draws"),
            "{}",
            r["error"]
        );
        // The start itself was drawn: q(0), p(0) and its cell are there; no target, no run.
        assert!(r["q0_1_rad"].parse::<f64>().is_ok() && !r["cell"].is_empty());
        assert_eq!((r["pd2_x_m"].as_str(), r["t_switch_s"].as_str()), ("", ""));
    }
    assert!(
        stdout.contains("0 of 3; not run: 3 target-refused"),
        "{stdout}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["runnable"], 0);
    assert_eq!(summary["not_run"], 3);
    assert_eq!(summary["outcomes"]["target-refused"], 3);
    assert_eq!(summary["causes"]["target-refused"]["count"], 3);
    assert_eq!(summary["causes"]["target-refused"]["example"], "1:0");
    assert_eq!(summary["failures"], serde_json::json!([]));
    assert_eq!(summary["completed"]["fraction"], serde_json::Value::Null);

    // Rerunning such a start alone is a one-line error that says why.
    let output = surfnav(&[
        "run",
        NO_TARGETS,
        "--start-from-sweep",
        "1:0",
        "--random-targets",
        "--out",
        dir.path().join("rerun").to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("start 1:0: no acceptable p_d2 in 1000 draws"),
        "{stderr}"
    );
}

#[test]
fn bad_arguments_are_one_line_errors_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let out_s = out.to_str().unwrap();
    for (args, needle) in [
        (vec!["sweep", SCENARIO, "--n", "0", "--out", out_s], "--n"),
        (
            vec![
                "sweep",
                SCENARIO,
                "--n",
                "2",
                "--threads",
                "0",
                "--out",
                out_s,
            ],
            "--threads",
        ),
        (
            vec!["run", SCENARIO, "--start-from-sweep", "1:x", "--out", out_s],
            "--start-from-sweep",
        ),
        (
            vec!["run", SCENARIO, "--start-from-sweep", "17", "--out", out_s],
            "--start-from-sweep",
        ),
        (
            vec!["run", SCENARIO, "--start-from-sweep=-1:3", "--out", out_s],
            "--start-from-sweep",
        ),
        (
            vec![
                "sweep",
                "/nonexistent/sweep.toml",
                "--n",
                "2",
                "--out",
                out_s,
            ],
            "/nonexistent/sweep.toml",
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
