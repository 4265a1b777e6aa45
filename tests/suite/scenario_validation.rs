//! Scenario validation (issue 6, item 1): each file of `tests/scenarios/invalid/` is `scenarios/paper.toml`
//! with one edit that breaks one rule. Loading it must fail with one line that names the TOML path of the
//! field and says the rule or the value found; `surfnav run FILE --out DIR` must exit with code 2, print
//! that line and nothing else, not panic, and write nothing (not even the folder).

use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::process::Command;

use surfnav::scenario::{PAPER_TOML, Scenario};

/// One malformed file: its name (without `.toml`), the TOML path its error must begin with, and what else
/// the message must say (the rule, the value found).
struct Case {
    file: &'static str,
    field: &'static str,
    says: &'static [&'static str],
}

const fn case(file: &'static str, field: &'static str, says: &'static [&'static str]) -> Case {
    Case { file, field, says }
}

const CASES: &[Case] = &[
    // Keys and types, as the TOML parser and serde see them.
    case(
        "unknown_key",
        "belt.esp_e",
        &["unknown field `esp_e`", "line 59"],
    ),
    case("missing_key", "belt.eps_e", &["missing field `eps_e`"]),
    case(
        "missing_section",
        "convergence",
        &["missing field `convergence`"],
    ),
    case(
        "wrong_type",
        "surface.stiffness",
        &["invalid type: string \"1000 N/m\", expected f64"],
    ),
    case(
        "wrong_type_in_array",
        "surface.semi_axes[1]",
        &["invalid type: string \"0.3\""],
    ),
    case(
        "wrong_type_in_inline_table",
        "navigation.kappa.surface",
        &["invalid type: string \"8\""],
    ),
    case("duplicate_key", "belt.delta", &["duplicate key", "line 59"]),
    case("duplicate_table", "belt", &["duplicate key"]),
    case(
        "empty_array",
        "surface.semi_axes",
        &["invalid length 0, expected an array of length 3"],
    ),
    case(
        "array_too_short",
        "robot.base_position",
        &["invalid length 2"],
    ),
    case(
        "empty_force_point",
        "force.profile[0]",
        &["invalid length 0, expected an array of length 2"],
    ),
    case("not_toml", "name", &["must be quoted", "line 8, column 8"]),
    case(
        "negative_substeps",
        "control.substeps",
        &["integer `-1`", "expected usize"],
    ),
    // Values out of their ranges.
    case("nan_value", "belt.delta", &["must be finite", "got NaN"]),
    case(
        "inf_value",
        "obstacles[1].center[1]",
        &["must be finite", "got inf"],
    ),
    case(
        "negative_size",
        "obstacles[0].semi_axes[1]",
        &["> 0", "got -0.04"],
    ),
    case("zero_radius", "bad_regions[1].radius", &["> 0", "got 0"]),
    case("zero_stiffness", "surface.stiffness", &["> 0", "got 0"]),
    case(
        "negative_gain",
        "navigation.gain.surface",
        &["> 0", "got -20"],
    ),
    case("negative_force", "force.desired", &[">= 0", "got -5"]),
    case("zero_rate", "control.rate_hz", &["> 0", "got 0"]),
    case(
        "zero_substeps",
        "control.substeps",
        &["at least 1", "got 0"],
    ),
    case("zero_duration", "tracking.duration_s", &["> 0", "got 0"]),
    case(
        "negative_time_limit",
        "phases.approach_max_s",
        &["> 0", "got -5"],
    ),
    case(
        "rate_typo",
        "control.rate_hz",
        &["1000000000 Hz", "2.01e11 physics steps", "mistyped"],
    ),
    case(
        "hold_longer_than_phase",
        "convergence.hold_s",
        &["phases.surface_max_s = 40 s", "got 50 s"],
    ),
    case(
        "force_profile_not_increasing",
        "force.profile[1]",
        &["strictly increasing", "got 1"],
    ),
    case("name_with_path", "name", &["out/<name>", "\"../paper\""]),
    case(
        "two_orientations",
        "targets.start",
        &["exactly one of `rpy` or `zyz`"],
    ),
    // The belt of §IV-A and the navigation function's κ.
    case(
        "eps_perp_not_below_delta",
        "force.desired",
        &[
            "0 <= eps_perp < delta",
            "25 N / 1000 N/m = 0.0250 m",
            "belt.delta = 0.02 m",
        ],
    ),
    case(
        "eps_perp_of_profile_not_below_delta",
        "force.profile[1]",
        &["0 <= eps_perp < delta", "0.0300 m"],
    ),
    case(
        "belt_wider_than_rho_m",
        "belt.delta",
        &["0 < 2*delta < rho_m", "2*delta = 0.1 m", "rho_m = 0.0800 m"],
    ),
    case(
        "eps_e_out_of_range",
        "belt.eps_e",
        &["1 - eps_perp/delta = 0.75", "got 0.9"],
    ),
    case(
        "kappa_below_2",
        "navigation.kappa.surface",
        &[">= 2", "got 1.5"],
    ),
    // Geometry: the workspace, bad regions, targets and the trajectory.
    case(
        "workspace_too_small",
        "workspace.radius",
        &["must contain p(0)", "0.5324 m"],
    ),
    case(
        "bad_region_off_surface",
        "bad_regions[0].center",
        &["must lie on the surface", "0.3744 m outside"],
    ),
    case(
        "start_inside_obstacle",
        "targets.start.position",
        &["p(0) is inside obstacles[0]"],
    ),
    case(
        "start_not_in_w_ext",
        "targets.start.position",
        &["W_ext", "h = 0.0278 m"],
    ),
    case(
        "approach_target_outside_surface",
        "targets.approach.position",
        &["inside the surface"],
    ),
    case(
        "target_inside_obstacle",
        "targets.surface.position",
        &["p_d2 is inside obstacles[1]"],
    ),
    case(
        "target_inside_bad_region",
        "targets.surface.position",
        &["p_d2 is inside bad_regions[1]"],
    ),
    case(
        "target_not_on_g_prime",
        "targets.surface.position",
        &["on g'", "8.73 mm outside g'"],
    ),
    case(
        "target_outside_belt",
        "targets.surface.position",
        &["in the belt", "h = 0.1104 m"],
    ),
    case(
        "trajectory_leaves_surface",
        "tracking.to",
        &["leave the surface", "0.2633 m outside"],
    ),
    case(
        "trajectory_via_leaves_surface",
        "tracking.via",
        &["leave the surface", "0.3265 m outside"],
    ),
    case(
        "trajectory_ends_in_bad_region",
        "tracking.to",
        &["ends inside bad_regions[2]"],
    ),
    case(
        "trajectory_enters_obstacle",
        "tracking.to",
        &["inside obstacles[1]", "t = 9.67 s"],
    ),
    // The arm: inverse kinematics and collisions at q(0), at p_d2 and along the path.
    case(
        "unreachable_start",
        "targets.start",
        &["cannot reach p(0)", "inverse-kinematics"],
    ),
    case(
        "unreachable_target",
        "targets.surface",
        &["cannot reach p_d2", "inverse-kinematics"],
    ),
    case(
        "trajectory_unreachable",
        "tracking.to",
        // Out of reach from t = 13.33 s; refused at 13.07 s, where q3 comes within the path's margin of
        // the limit that stops it (src/scenario/path_margins.rs).
        &[
            "t = 13.07 s",
            "q3 = ",
            "of its joint limit",
            "refused before it moves",
        ],
    ),
    case(
        "start_arm_in_collision",
        "targets.start",
        &["q(0)", "spheres[1] (link 2) overlaps obstacles[1]"],
    ),
    case(
        "target_arm_in_collision",
        "targets.surface",
        &["p_d2", "spheres[1] (link 2) overlaps obstacles[1]"],
    ),
    case(
        "target_arm_touches_surface",
        "targets.surface",
        &["spheres[1] (link 2) overlaps the surface"],
    ),
    case(
        "trajectory_arm_in_collision",
        "tracking.to",
        &["t = 10.00 s", "overlaps obstacles[1]"],
    ),
    // The generated code's capacities and the robot file.
    case(
        "too_many_obstacles",
        "obstacles",
        &[
            "5 obstacles",
            "4 slots",
            "`codegen.obstacle_capacity`",
            "make codegen",
        ],
    ),
    case(
        "too_many_bad_regions",
        "bad_regions",
        &[
            "5 bad regions",
            "4 slots",
            "`codegen.bad_region_capacity`",
            "make codegen",
        ],
    ),
    case(
        "robot_file_missing",
        "robot.file",
        &["robots/no_such_robot.toml", "No such file"],
    ),
    case(
        "contact_zero_stiffness_scale",
        "disturbances.contact.stiffness_scale",
        &["got 0"],
    ),
    case(
        "negative_feedback_gain",
        "force.feedback_gain.surface",
        &["got -1"],
    ),
    case(
        "slowdown_speed_above_one",
        "tracking.slow_near_bad_regions.speed",
        &["must be in (0, 1]", "got 1.5"],
    ),
    case(
        "slowdown_zero_distance",
        "tracking.slow_near_bad_regions.within_m",
        &["got 0"],
    ),
    case(
        "force_profile_over_capacity",
        "force.profile",
        &[
            "17 force-profile points",
            "holds 16",
            "codegen.force_profile_capacity",
        ],
    ),
    case(
        "robot_file_does_not_parse",
        "robot.file",
        &[
            "robots/unparsable.toml: links[1].mass:",
            "must be quoted",
            "line 54",
        ],
    ),
    case(
        "robot_file_not_generated",
        "robot.file",
        &[
            // The list names every generated robot (so a robot a user adds joins it): the PUMA among them.
            "none of the files the navigation functions were generated from (",
            "puma560",
            "make codegen",
        ],
    ),
];

fn invalid_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenarios/invalid")
}

fn path_of(case: &Case) -> PathBuf {
    invalid_dir().join(format!("{}.toml", case.file))
}

/// Checks one error line (without the CLI's `error: ` prefix) against its case.
fn check_message(case: &Case, path: &Path, message: &str) {
    let name = case.file;
    assert!(!message.contains('\n'), "{name}: not one line: {message:?}");
    let rest = message
        .strip_prefix(&format!("{}: ", path.display()))
        .unwrap_or_else(|| panic!("{name}: does not start with the file's path: {message}"));
    assert!(
        rest.starts_with(&format!("{}: ", case.field)),
        "{name}: does not name `{}` first: {rest}",
        case.field
    );
    for says in case.says {
        assert!(rest.contains(says), "{name}: does not say `{says}`: {rest}");
    }
}

#[test]
fn every_invalid_file_has_its_case() {
    let on_disk: BTreeSet<String> = std::fs::read_dir(invalid_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    let cased: BTreeSet<String> = CASES.iter().map(|c| c.file.to_owned()).collect();
    assert_eq!(cased.len(), CASES.len(), "a file is listed twice");
    assert_eq!(
        on_disk, cased,
        "tests/scenarios/invalid/*.toml and CASES differ"
    );
}

/// The lines of `a` that `b` lacks and those of `b` that `a` lacks (as multisets).
fn changed_lines(a: &str, b: &str) -> usize {
    let mut count: HashMap<&str, i64> = HashMap::new();
    for line in a.lines() {
        *count.entry(line).or_default() += 1;
    }
    for line in b.lines() {
        *count.entry(line).or_default() -= 1;
    }
    count.values().map(|c| c.unsigned_abs() as usize).sum()
}

#[test]
fn each_invalid_file_is_a_small_edit_of_the_paper_scenario() {
    for case in CASES {
        let text = std::fs::read_to_string(path_of(case)).unwrap();
        let changed = changed_lines(PAPER_TOML, &text);
        // Two header lines each way, the edit itself (an added table at most: `too_many_obstacles`), and the
        // whole [convergence] table for `missing_section`.
        assert!(
            changed <= 24,
            "{}: {changed} lines differ from paper.toml",
            case.file
        );
    }
    let puma = include_str!("../../codegen/robots/puma560.toml");
    for robot in ["unparsable", "heavier_link"] {
        let text =
            std::fs::read_to_string(invalid_dir().join(format!("robots/{robot}.toml"))).unwrap();
        assert_eq!(changed_lines(puma, &text), 3, "robots/{robot}.toml");
    }
}

#[test]
fn each_invalid_file_is_refused_with_one_line_naming_its_field() {
    for case in CASES {
        let path = path_of(case);
        match Scenario::load(&path) {
            Ok(_) => panic!("{}: the scenario was accepted", case.file),
            Err(error) => check_message(case, &path, &error.to_string()),
        }
    }
}

#[test]
fn surfnav_run_exits_2_prints_the_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    for case in CASES {
        let path = path_of(case);
        let out = dir.path().join(case.file);
        let output = Command::new(env!("CARGO_BIN_EXE_surfnav"))
            .arg("run")
            .arg(&path)
            .arg("--out")
            .arg(&out)
            .output()
            .expect("run surfnav");
        let stderr = String::from_utf8_lossy(&output.stderr);
        let name = case.file;
        assert_eq!(output.status.code(), Some(2), "{name}: {stderr}");
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        assert!(output.stdout.is_empty(), "{name}: printed to stdout");
        let line = stderr
            .strip_suffix('\n')
            .and_then(|s| s.strip_prefix("error: "))
            .unwrap_or_else(|| panic!("{name}: not `error: ...` and a newline: {stderr:?}"));
        check_message(case, &path, line);
        assert!(!out.exists(), "{name}: {} was created", out.display());
    }
}

/// The embedded paper scenario, through the same checks: every rule above passes on it, so each failure is
/// the one edit's doing.
#[test]
fn the_paper_scenario_passes_every_check() {
    let scenario = Scenario::paper().expect("the paper's scenario");
    assert_eq!(scenario.name, "paper");
    // An integer where a float is written is still a number (TOML `1000` for `1000.0`).
    let text = PAPER_TOML.replacen("stiffness = 1000.0", "stiffness = 1000", 1);
    assert_ne!(text, PAPER_TOML);
    let scenario = Scenario::from_toml_str(&text, None).expect("integer stiffness");
    assert_eq!(scenario.surface.stiffness(), 1000.0);
}
