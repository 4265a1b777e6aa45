"""Sweeps in MuJoCo: the very starts ``surfnav sweep`` draws for (S, N) (``surfnav._surfnav.draw_start``), each
run in MuJoCo, their rows and report made by the library (``SweepStart.row``, ``sweep_report``), so that
``sweep.csv`` and ``summary.json`` have ``surfnav sweep``'s columns and keys (docs/mujoco.md)."""

from __future__ import annotations

import multiprocessing
import os
import time
from pathlib import Path

from .. import _surfnav
from .closed_loop import MujocoRunError, run
from .export import Options


def _flags(in_target_cell: bool, random_targets: bool) -> dict:
    return {"in_target_cell": in_target_cell, "random_targets": random_targets}


def start_row(scenario, seed: int, index: int, in_target_cell: bool, random_targets: bool, options: Options):
    """Start ``index`` of the sweep (S = ``seed``) run in MuJoCo: its ``StartRow``."""
    start = _surfnav.draw_start(scenario, seed, index, **_flags(in_target_cell, random_targets))
    if start.scenario is None:
        return start.row()
    started = time.perf_counter()
    try:
        result = run(start.scenario, options)
    except MujocoRunError as error:
        return start.row(error=str(error), wall_time_s=time.perf_counter() - started)
    return start.row(run=result.run, wall_time_s=time.perf_counter() - started)


def _csv_of_start(job) -> str:
    """A worker's job: one start's row as the text of a one-row ``sweep.csv`` (picklable)."""
    path, n, seed, index, in_target_cell, random_targets, options = job
    scenario = _surfnav.Scenario(path)
    row = start_row(scenario, seed, index, in_target_cell, random_targets, options)
    return _surfnav.sweep_report(scenario, [row], n=n, seed=seed, **_flags(in_target_cell, random_targets)).csv()


def sweep(scenario_path, n: int, seed: int = 1, in_target_cell: bool = False, random_targets: bool = False,
          options: Options = Options(), jobs: int | None = None):
    """Starts 0 … N−1 of ``surfnav sweep SCENARIO --n N --seed S`` with the same flags, run in MuJoCo on
    ``jobs`` worker processes (default: one per core): a ``surfnav.Sweep`` (``summary``, ``starts``,
    ``write_report``)."""
    path = str(scenario_path)
    scenario = _surfnav.Scenario(path)
    if not (isinstance(n, int) and n >= 1):
        raise MujocoRunError(f"--n: expected a number of starts >= 1, got {n!r}")
    jobs = jobs or os.cpu_count() or 1
    work = [(path, n, seed, k, in_target_cell, random_targets, options) for k in range(n)]
    started = time.perf_counter()
    if jobs == 1:
        texts = [_csv_of_start(w) for w in work]
    else:
        with multiprocessing.get_context("spawn").Pool(jobs) as pool:
            texts = pool.map(_csv_of_start, work, chunksize=1)
    return _surfnav.sweep_report(scenario, texts, n=n, seed=seed, threads=jobs,
                                 wall_time_s=time.perf_counter() - started, scenario_file=path,
                                 **_flags(in_target_cell, random_targets))


def sweep_command(scenario, n, seed, in_target_cell, random_targets, options, jobs, out) -> int:
    """``python -m surfnav.mujoco sweep``: the sweep's report into ``out``, its table printed."""
    from .closed_loop import resolve

    name = resolve(scenario).name
    result = sweep(scenario, n, seed, in_target_cell, random_targets, options, jobs)
    out = Path(out) if out is not None else Path("out") / f"mujoco-sweep-{name}"
    result.write_report(out)
    print(result.table(), end="")
    print(f"wrote {out}")
    return 0

