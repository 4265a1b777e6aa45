"""Errors are `surfnav.SurfnavError` (a ValueError) with one line: the library's as the command line prints
them after `error: `, and a bad input's naming the argument, never a panic."""

import math

import numpy as np
import pytest

import surfnav
from surfnav import SurfnavError
from conftest import INVALID, ROOT, SWEEP_SHORT

# Scenario files the library refuses, each for a different check: parsing, keys, values, the robot file,
# the geometry and the inverse kinematics.
INVALID_FILES = [
    "not_toml.toml",
    "unknown_key.toml",
    "nan_value.toml",
    "kappa_below_2.toml",
    "robot_file_missing.toml",
    "robot_file_not_generated.toml",
    "target_inside_obstacle.toml",
    "unreachable_start.toml",
]


def cli_error(cli, *args):
    """The one-line message `surfnav ARGS` exits 2 with, without its `error: ` prefix."""
    done = cli(*args, check=False)
    assert done.returncode == 2, done
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), done.stderr
    return lines[0][len("error: ") :]


def raised(fn, *args, **kwargs):
    with pytest.raises(SurfnavError) as info:
        fn(*args, **kwargs)
    message = str(info.value)
    assert "\n" not in message, message
    return message


def test_surfnav_error_is_a_value_error():
    assert issubclass(SurfnavError, ValueError)
    assert SurfnavError.__module__ == "surfnav"


@pytest.mark.parametrize("name", INVALID_FILES)
def test_a_refused_scenario_file_raises_the_command_lines_message(cli, tmp_path, name):
    path = INVALID / name
    expected = cli_error(cli, "run", path, "--out", tmp_path)
    assert raised(surfnav.Scenario, path) == expected
    assert raised(surfnav.run, str(path)) == expected
    assert raised(surfnav.sweep, path, n=1) == expected


def test_refused_toml_text_raises_the_files_message_without_its_path(cli, tmp_path):
    # The message for the file is "PATH: MESSAGE"; for the text it is MESSAGE.
    path = INVALID / "kappa_below_2.toml"
    expected = cli_error(cli, "run", path, "--out", tmp_path)
    text = path.read_text(encoding="utf-8")
    message = raised(surfnav.run, text)
    assert expected == f"{path}: {message}"
    assert message.startswith("navigation.kappa")


def test_a_relative_robot_file_of_toml_text_is_read_from_dir(cli, tmp_path):
    # The scenario names robots/heavier_link.toml, relative to its folder: from the text, relative to `dir`.
    path = INVALID / "robot_file_not_generated.toml"
    expected = cli_error(cli, "run", path, "--out", tmp_path)
    text = path.read_text(encoding="utf-8")
    assert f"{path}: {raised(surfnav.Scenario, text, dir=INVALID)}" == expected
    elsewhere = raised(surfnav.Scenario, text, dir=tmp_path)
    assert elsewhere.startswith("robot.file: ") and "No such file" in elsewhere


def test_a_missing_file_raises_the_command_lines_message(cli, tmp_path):
    missing = tmp_path / "missing.toml"
    expected = cli_error(cli, "run", missing, "--out", tmp_path)
    assert raised(surfnav.run, missing) == expected
    assert "No such file" in expected


def test_bad_arguments_of_run_and_sweep():
    assert raised(surfnav.run, 42).startswith("scenario: expected None, a surfnav.Scenario")
    assert raised(surfnav.run, start_from_sweep="1-2") == (
        "start_from_sweep: expected SEED:INDEX, two non-negative integers such as 1:17, got `1-2`"
    )
    assert raised(surfnav.run, in_target_cell=True).startswith("random_targets and in_target_cell")
    assert raised(surfnav.sweep, n=0) == "n: the number of starts must be at least 1, got 0"
    assert raised(surfnav.sweep, n=2, threads=0) == "threads: must be at least 1, got 0"
    assert raised(surfnav.sweep, n=2, starts=range(1, 5)).startswith("starts: expected start < stop")
    assert raised(surfnav.sweep, n=4, starts=range(0, 4, 2)) == "starts: a range with step 1 is expected"


def test_a_start_that_cannot_run_raises_the_command_lines_message(cli, tmp_path):
    # Over every cell most starts are refused before they move (p_d2 has no usable solution in their cell).
    starts = surfnav.sweep(SWEEP_SHORT, n=6, seed=1, threads=1).starts
    refused = [k for k in range(6) if starts["outcome"][k] == "refused"]
    assert refused, starts["outcome"]
    k = refused[0]
    expected = cli_error(
        cli, "run", SWEEP_SHORT, "--start-from-sweep", f"1:{k}", "--out", tmp_path
    )
    assert raised(surfnav.run, SWEEP_SHORT, start_from_sweep=f"1:{k}") == expected
    assert expected.startswith(f"start 1:{k}: refused before it moves")


def test_wrong_shapes_are_one_line_errors_naming_the_argument():
    g = surfnav.generated
    q = np.zeros(6)
    assert raised(surfnav.model, np.zeros(5)) == "q: expected shape (6,) or (N, 6), got (5,)"
    assert raised(surfnav.model, np.zeros((2, 3, 6))) == "q: expected shape (6,) or (N, 6), got (2, 3, 6)"
    assert raised(surfnav.model, 0.5) == "q: expected shape (6,) or (N, 6), got ()"
    assert raised(g.puma560_fk, np.zeros((4, 7))) == "q: expected shape (6,) or (N, 6), got (4, 7)"
    assert raised(g.puma560_nav_factors, q, np.zeros(171)) == (
        "params: expected shape (172,) or (N, 172), got (171,)"
    )
    assert raised(g.puma560_coriolis, np.zeros((3, 6)), np.zeros((2, 6))) == (
        "qd: 2 rows, but q has 3: the batched inputs must have the same N"
    )
    assert raised(surfnav.model, q, qd=[1, 2, 3]) == "qd: expected shape (6,) or (N, 6), got (3,)"
    assert raised(g.puma560_fk, ["a"] * 6).startswith("q: expected an array of numbers, got list")
    assert raised(g.puma560_fk, None).startswith("q: expected")


def test_non_finite_values_are_refused():
    g = surfnav.generated
    q = np.zeros(6)
    bad = q.copy()
    bad[2] = math.nan
    assert raised(surfnav.model, bad) == "q[2] = NaN is not a finite number"
    batch = np.zeros((3, 6))
    batch[1, 4] = math.inf
    assert raised(g.puma560_gravity, batch) == "q[1, 4] = inf is not a finite number"
    params = surfnav.Scenario().params
    params[7] = -math.inf
    assert raised(g.puma560_nav_surface, q, q, q, params) == "params[7] = -inf is not a finite number"


def test_an_unknown_robot_is_a_one_line_error(cli):
    message = raised(surfnav.model, np.zeros(6), robot="kuka")
    assert message.startswith(
        'robot: `kuka` is not a known robot ("puma560", "ur10", "ur3", "ur5") nor a robot file: kuka: '
    )
    assert raised(surfnav.model, np.zeros(6), robot=3).startswith("robot: expected None")
    # A robot file that does not parse: the command line's message.
    bad = INVALID / "robots" / "unparsable.toml"
    expected = cli_error(cli, "model", "--q", "0,0,0,0,0,0", "--robot", bad)
    assert raised(surfnav.model, np.zeros(6), robot=bad) == expected
