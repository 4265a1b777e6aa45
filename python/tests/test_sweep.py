"""`surfnav.sweep` against `surfnav sweep --out DIR`: the same summary.json, the same sweep.csv, and a
range of starts gives the whole sweep's rows."""

import csv
import io

import numpy as np

import surfnav
from conftest import SWEEP_SHORT, load_json

N = 3
SEED = 2


def test_sweep_equals_the_command_line(cli, tmp_path):
    out = tmp_path / "cli"
    cli("sweep", SWEEP_SHORT, "--n", N, "--seed", SEED, "--in-target-cell", "--threads", 1, "--out", out)
    sweep = surfnav.sweep(str(SWEEP_SHORT), n=N, seed=SEED, in_target_cell=True, threads=1)
    expected = load_json(out / "summary.json")
    got = dict(sweep.summary)
    assert expected.pop("wall_time_s") >= 0 and got.pop("wall_time_s") >= 0
    assert got == expected
    assert got["options"] == {
        "n": N, "seed": SEED, "random_targets": False, "in_target_cell": True, "threads": 1,
    }
    assert got["runnable"] == N and got["collisions"] == 0
    # sweep.csv byte for byte, and the columns are its columns.
    text = (out / "sweep.csv").read_text(encoding="utf-8")
    assert sweep.csv() == text
    rows = list(csv.DictReader(io.StringIO(text)))
    starts = sweep.starts
    assert len(sweep) == N == len(rows)
    assert starts["start"].tolist() == [r["start"] for r in rows] == [f"{SEED}:{k}" for k in range(N)]
    assert starts["outcome"].tolist() == [r["outcome"] for r in rows]
    assert starts["cell"].tolist() == [r["cell"] for r in rows]
    for k, r in enumerate(rows):
        np.testing.assert_array_equal(starts["q0"][k], [float(r[f"q0_{i}_rad"]) for i in range(1, 7)])
        np.testing.assert_array_equal(starts["pd2"][k], [float(r[f"pd2_{a}_m"]) for a in "xyz"])
        for name in ("t_converged_s", "final_position_error_m", "min_clearance_m", "sim_time_s"):
            assert starts[name][k] == float(r[name]), name
        assert starts["collisions"][k] == int(r["collisions"])


def test_the_table_is_the_printed_one(cli, tmp_path):
    done = cli("sweep", SWEEP_SHORT, "--n", 1, "--seed", 1, "--in-target-cell", "--threads", 1, "--out", tmp_path)
    sweep = surfnav.sweep(SWEEP_SHORT, n=1, seed=1, in_target_cell=True, threads=1)

    def lines(text):
        return [l for l in text.splitlines() if "wall" not in l and not l.startswith("wrote ")]

    assert lines(done.stdout) == lines(sweep.table())


def test_a_range_of_starts_gives_the_whole_sweeps_rows():
    whole = surfnav.sweep(SWEEP_SHORT, n=N, seed=SEED, in_target_cell=True, threads=1)
    part = surfnav.sweep(SWEEP_SHORT, n=N, seed=SEED, in_target_cell=True, threads=2, starts=range(1, N))
    assert len(part) == N - 1
    skip = {"wall_time_s"}
    for name, column in part.starts.items():
        if name not in skip:
            np.testing.assert_array_equal(column, whole.starts[name][1:], err_msg=name)
    assert part.starts["k"].tolist() == list(range(1, N))
    same = surfnav.sweep(SWEEP_SHORT, n=N, seed=SEED, in_target_cell=True, starts=(1, 2))
    np.testing.assert_array_equal(same.starts["q0"], whole.starts["q0"][1:2])


def test_write_report_writes_what_the_command_line_writes(tmp_path):
    sweep = surfnav.sweep(SWEEP_SHORT, n=1, seed=1, in_target_cell=True, threads=1)
    written = sweep.write_report(tmp_path)
    names = sorted(p.rsplit("/", 1)[-1] for p in written)
    assert names == sorted(
        ["summary.json", "sweep.csv", "time_to_converge.png", "time_to_converge.svg",
         "success_by_start.png", "success_by_start.svg"]
    )
    assert load_json(tmp_path / "summary.json") == sweep.summary
    assert (tmp_path / "sweep.csv").read_text(encoding="utf-8") == sweep.csv()
