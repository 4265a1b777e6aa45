"""`surfnav.run` and `surfnav.Run` against `surfnav run --out DIR`: the same summary, the same log."""

import csv

import numpy as np
import pytest

import surfnav
from conftest import PAPER, SWEEP_SHORT, load_json, without_wall_time


def test_summary_equals_the_command_lines_summary_json(paper_run, cli_paper):
    cli_summary = load_json(cli_paper.out / "summary.json")
    assert without_wall_time(paper_run.summary) == without_wall_time(cli_summary)
    # The paper's figures, as the README's table gives them.
    s = paper_run.summary
    assert s["approach"]["switches"] == 1
    assert s["collisions"] == 0
    assert s["lyapunov_increases"] == 0
    assert abs(s["surface"]["final_normal_force_n"] - 5.0) < 0.1
    assert s["surface"]["final_position_error_m"] < 2e-3

    # The table `surfnav run` prints, but for the wall-time line.
    def lines(text):
        return [l for l in text.splitlines() if "wall" not in l and "real-time" not in l]

    table = lines(paper_run.table())
    printed = lines(cli_paper.stdout)
    assert len(table) > 10 and printed[1 : 1 + len(table)] == table


def test_log_equals_the_command_lines_log_csv(paper_run, cli_paper):
    with open(cli_paper.out / "log.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(paper_run)

    def column(name):
        return np.array([float(r[name]) for r in rows])

    def columns(names):
        return np.stack([column(n) for n in names], axis=1)

    # log.csv writes every number in its shortest round-trip form: equal means bit for bit.
    np.testing.assert_array_equal(paper_run.t, column("t_s"))
    np.testing.assert_array_equal(paper_run.q, columns([f"q{i}_rad" for i in range(1, 7)]))
    np.testing.assert_array_equal(paper_run.qd, columns([f"qd{i}_rad_s" for i in range(1, 7)]))
    np.testing.assert_array_equal(paper_run.tau, columns([f"tau{i}_nm" for i in range(1, 7)]))
    np.testing.assert_array_equal(paper_run.p, columns(["x_m", "y_m", "z_m"]))
    np.testing.assert_array_equal(paper_run.rpy, columns(["roll_rad", "pitch_rad", "yaw_rad"]))
    np.testing.assert_array_equal(paper_run.reference, columns(["ref_x_m", "ref_y_m", "ref_z_m"]))
    np.testing.assert_array_equal(paper_run.force, column("normal_force_n"))
    np.testing.assert_array_equal(paper_run.desired_force, column("desired_force_n"))
    np.testing.assert_array_equal(paper_run.lyapunov, column("lyapunov"))
    np.testing.assert_array_equal(paper_run.min_clearance, column("min_clearance_m"))
    np.testing.assert_array_equal(
        paper_run.reference_in_bad_region, column("ref_in_bad_region").astype(bool)
    )
    assert paper_run.mode.tolist() == [r["mode"] for r in rows]


def test_log_arrays_shapes_modes_and_events(paper_run):
    n = len(paper_run)
    assert n > 1000
    for name, shape in [
        ("t", (n,)),
        ("q", (n, 6)),
        ("qd", (n, 6)),
        ("tau", (n, 6)),
        ("p", (n, 3)),
        ("rpy", (n, 3)),
        ("reference", (n, 3)),
        ("force", (n,)),
        ("mode", (n,)),
        ("mode_code", (n,)),
        ("faults", (n,)),
    ]:
        value = getattr(paper_run, name)
        assert isinstance(value, np.ndarray) and value.shape == shape, name
        assert paper_run.log[name] is value
    # One record per 1 ms control period.
    np.testing.assert_allclose(np.diff(paper_run.t), 1e-3, rtol=1e-9)
    assert np.array(surfnav.MODES)[paper_run.mode_code].tolist() == paper_run.mode.tolist()
    # Φ, then B, then tracking, each once, in that order; no fault in the paper's ideal run.
    changes = [paper_run.mode[0]] + [
        m for a, m in zip(paper_run.mode[:-1], paper_run.mode[1:]) if a != m
    ]
    assert changes == ["approach", "surface", "tracking"]
    assert not paper_run.faults.any()
    first_surface = paper_run.t[np.argmax(paper_run.mode == "surface")]
    events, summary = paper_run.events, paper_run.summary
    assert events["first_switch"] == summary["approach"]["t_switch_s"]
    assert events["tracking_start"] == summary["tracking"]["t_start_s"]
    assert abs(first_surface - events["first_switch"]) <= 1e-3 + 1e-12
    # No contact force in mode Φ before the belt; F^d = 5 N throughout.
    approach = paper_run.mode == "approach"
    assert paper_run.force[approach][:100].max() == 0.0
    np.testing.assert_array_equal(paper_run.desired_force, 5.0)
    assert paper_run.min_clearance.min() == pytest.approx(summary["min_clearance_m"], rel=1e-12)
    world = paper_run.world
    assert world["surface"]["axes"].tolist() == [0.5, 0.3, 0.2]
    assert len(world["bad_regions"]) >= 1 and len(world["obstacles"]) >= 1
    assert world["epsilon"] > 0


def test_every_way_of_naming_the_paper_scenario_gives_the_same_run(paper_run):
    expected = without_wall_time(paper_run.summary)
    text = PAPER.read_text(encoding="utf-8")
    assert text == surfnav.PAPER_TOML
    scenario = surfnav.Scenario(PAPER)
    assert scenario.name == "paper" and scenario.file == str(PAPER)
    for given in (str(PAPER), PAPER, text, scenario):
        assert without_wall_time(surfnav.run(given).summary) == expected, repr(given)[:60]


def test_write_report_writes_what_the_command_line_writes(paper_run, cli_paper, tmp_path):
    written = paper_run.write_report(tmp_path / "report")
    names = sorted(p.rsplit("/", 1)[-1] for p in written)
    assert names == sorted(p.name for p in cli_paper.out.iterdir())
    assert load_json(tmp_path / "report" / "summary.json") == paper_run.summary
    assert (tmp_path / "report" / "log.csv").read_bytes() == (cli_paper.out / "log.csv").read_bytes()
    assert (tmp_path / "report" / "replay.html").read_bytes() == (cli_paper.out / "replay.html").read_bytes()


def test_replay_html_is_the_command_lines_replay_page(paper_run, cli_paper):
    html = paper_run.replay_html()
    assert html.startswith("<!doctype html>") and 'id="surfnav-data"' in html
    assert html == (cli_paper.out / "replay.html").read_text(encoding="utf-8")


def test_a_sweep_start_rerun_alone_gives_its_sweep_row():
    sweep = surfnav.sweep(SWEEP_SHORT, n=2, seed=3, in_target_cell=True, threads=1)
    for k in range(2):
        rerun = surfnav.run(SWEEP_SHORT, start_from_sweep=f"3:{k}", in_target_cell=True)
        rows = sweep.starts
        assert rows["final_position_error_m"][k] == rerun.summary["surface"]["final_position_error_m"]
        assert rows["min_clearance_m"][k] == rerun.summary["min_clearance_m"]
        assert rows["sim_time_s"][k] == rerun.summary["sim_time_s"]
        np.testing.assert_array_equal(rows["q0"][k], rerun.q[0])


def test_scenario_properties_are_the_scenarios():
    s = surfnav.Scenario()
    assert s.name == "paper" and s.file is None
    assert s.params.shape == (surfnav.generated.NP,)
    assert s.q0.shape == (6,) and s.q_star.shape == (6,)
    base = s.base
    assert base.shape == (4, 4)
    np.testing.assert_allclose(base[:3, :3] @ base[:3, :3].T, np.eye(3), atol=1e-12)
    np.testing.assert_array_equal(base[3], [0, 0, 0, 1])
    # The paper's file places the base at base_position (world frame).
    np.testing.assert_allclose(base[:3, 3], [-0.049, 0.361, -1.004], atol=1e-12)
    assert s.horizon_s > 10


def test_a_joint_start_is_the_command_lines_start_q(cli, tmp_path):
    paper = surfnav.Scenario()
    same = paper.with_start_q(paper.q0)
    np.testing.assert_array_equal(same.q0, paper.q0)
    np.testing.assert_array_equal(same.q_star, paper.q_star)
    # Another start in the paper's cell: the Python run is the command line's `--start-q` run.
    q = paper.q0 + np.array([0.05, -0.03, 0.04, 0.0, -0.05, 0.02])
    moved = paper.with_start_q(q)
    np.testing.assert_array_equal(moved.q0, q)
    run = surfnav.run(moved)
    np.testing.assert_array_equal(run.q[0], q)
    cli("run", "--no-replay", "--out", tmp_path, f"--start-q={','.join(repr(float(v)) for v in q)}")
    log = np.genfromtxt(tmp_path / "log.csv", delimiter=",", names=True, dtype=None, encoding=None)
    np.testing.assert_array_equal(log["t_s"], run.t)
    np.testing.assert_array_equal(np.column_stack([log[f"q{i}_rad"] for i in range(1, 7)]), run.q)


def test_a_joint_start_is_refused_with_the_command_lines_line(cli, tmp_path):
    from test_errors import cli_error, raised

    q = [-0.37, 0.4, -1.1, 0.0, 1.0, 3.2]
    expected = cli_error(cli, "run", "--out", tmp_path, f"--start-q={','.join(map(str, q))}")
    assert "in collision" in expected
    assert raised(surfnav.Scenario().with_start_q, q) == expected
    assert "shape" in raised(surfnav.Scenario().with_start_q, [0.0, 1.0])
