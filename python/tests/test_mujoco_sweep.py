"""Sweeps in MuJoCo draw the very starts `surfnav sweep` draws and write its columns: on the short sweep
scenario, three in-cell starts end alike on both plants (the tuned MuJoCo plant is the own plant's model)."""

import csv
import subprocess
import sys

import numpy as np

from conftest import ROOT, SWEEP_SHORT

N, SEED = 3, 2


def test_a_mujoco_sweep_runs_surfnav_sweeps_starts_with_its_columns(tmp_path, cli):
    cli("sweep", SWEEP_SHORT, "--n", N, "--seed", SEED, "--in-target-cell", "--threads", 1, "--out", tmp_path / "own")
    done = subprocess.run(
        [sys.executable, "-m", "surfnav.mujoco", "sweep", str(SWEEP_SHORT), "--n", str(N), "--seed", str(SEED),
         "--in-target-cell", "--jobs", "1", "--out", str(tmp_path / "mujoco")],
        capture_output=True, text=True, cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr

    def rows(path):
        with open(path, encoding="utf-8") as f:
            return list(csv.DictReader(f))

    own, mj = rows(tmp_path / "own" / "sweep.csv"), rows(tmp_path / "mujoco" / "sweep.csv")
    assert list(own[0]) == list(mj[0])
    assert len(own) == len(mj) == N
    for a, b in zip(own, mj):
        for key in ("start", "q0_1_rad", "q0_6_rad", "start_draws", "cell", "outcome", "cause", "collisions"):
            if key in a:
                assert a[key] == b[key], (a["start"], key)
        for key in ("t_switch_s", "final_position_error_m", "final_normal_force_n"):
            if a.get(key):
                assert np.isclose(float(a[key]), float(b[key]), rtol=0, atol=2e-3), (a["start"], key)
