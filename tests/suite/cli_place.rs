//! `surfnav place` end to end: the reach of a shipped scenario's base against the scenario's own solution at
//! p_d2, every reachable point on g′ with the margins it claims, a base out of reach, and its errors.

use std::process::{Command, Output};

use surfnav::robot::cell::SingularityCell;
use surfnav::scenario::Scenario;

fn surfnav(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_surfnav"))
        .args(args)
        .output()
        .expect("run surfnav")
}

const UR5: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/ur5_melon.toml");

/// The rows of `reach.csv` in `dir`, each as its fields.
fn rows(dir: &std::path::Path) -> Vec<Vec<String>> {
    let mut reader = csv::Reader::from_path(dir.join("reach.csv")).unwrap();
    assert_eq!(reader.headers().unwrap().len(), 10);
    reader
        .records()
        .map(|r| r.unwrap().iter().map(str::to_owned).collect())
        .collect()
}

#[test]
fn the_scenarios_own_base_reaches_p_d2_in_the_cell_it_runs_in_and_every_point_on_g_prime() {
    let dir = tempfile::tempdir().unwrap();
    let out = surfnav(&[
        "place",
        UR5,
        "--n",
        "60",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    // The scenario's own branch at p_d2 (found by the scenario's checks) is in a cell the reach names.
    let s = Scenario::load(UR5).unwrap();
    let cell = SingularityCell::of(&s.arm, &s.q_surface_target.q).to_string();
    let line = stdout.lines().find(|l| l.starts_with("p_d2")).unwrap();
    assert!(
        line.contains("reachable in cell") && line.contains(&cell),
        "{line} (cell {cell})"
    );
    let rows = rows(dir.path());
    assert_eq!(rows.len(), 60);
    let mut reachable = 0;
    for r in &rows {
        let v = |i: usize| r[i].parse::<f64>().unwrap();
        // On g′: ε⊥ = F^d/K_e inside the surface, with a unit normal, whatever its status.
        let p = s.point_to_base(&nalgebra::Vector3::new(v(0), v(1), v(2)));
        let depth = s.surface.signed_distance(&p);
        assert!(
            (depth + s.belt.eps_perp()).abs() < 1e-9,
            "{r:?}: {depth} m from the surface"
        );
        assert!((nalgebra::Vector3::new(v(3), v(4), v(5)).norm() - 1.0).abs() < 1e-12);
        if r[6] == "reachable" {
            reachable += 1;
            assert!(!r[7].is_empty(), "{r:?}: reachable in no cell");
            assert!(
                v(8) >= 0.2 && v(9) >= 0.02,
                "{r:?}: below the margins it claims"
            );
        } else {
            assert!(r[7].is_empty() && r[8].is_empty(), "{r:?}");
        }
    }
    assert!(reachable > 10, "{reachable} of 60 reachable");
    assert!(
        stdout.contains(&format!("reachable  {reachable} of")),
        "{stdout}"
    );
}

#[test]
fn a_base_far_from_the_surface_reaches_none_of_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = surfnav(&[
        "place",
        UR5,
        "--n",
        "20",
        "--base-position",
        "5,0,0",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("reachable  0 of"), "{stdout}");
    assert!(
        stdout.contains("p_d2       not reachable: out-of-reach"),
        "{stdout}"
    );
    assert!(rows(dir.path()).iter().all(|r| r[6] != "reachable"));
}

#[test]
fn bad_arguments_get_one_line_and_exit_2() {
    for (args, message) in [
        (
            vec!["--base-position", "1,2"],
            "--base-position: expected 3 comma-separated numbers, got 2",
        ),
        (
            vec!["--base-rpy", "0,x,0"],
            "--base-rpy: `x` is not a finite number",
        ),
        (
            vec!["--n", "0"],
            "--n: give between 1 and 100000 points, got 0",
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let mut all = vec!["place", UR5, "--out", dir.path().to_str().unwrap()];
        all.extend(args);
        let out = surfnav(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {stderr}");
        assert_eq!(stderr.trim(), format!("error: {message}"), "{all:?}");
        assert!(!dir.path().join("reach.csv").exists());
    }
}
