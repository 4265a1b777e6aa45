"""MUJOCO.md (``make mujoco``, ``python -m surfnav.mujoco report``): the scenarios run on the own plant and in
MuJoCo side by side, what MuJoCo's own contact, surface friction and capsule links do to the force-loop
scenarios, and the speed of a MuJoCo run (docs/mujoco.md)."""

from __future__ import annotations

import datetime
import platform
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import mujoco

from .. import _surfnav
from .closed_loop import run
from .compare import COMPARED, value
from .export import Options
from .figure import overlay
from .real_loop import variant as real_loop_variant
from .sweep import sweep as mujoco_sweep

#: The single runs side by side.
SCENARIOS = ["paper.toml", "ur5_melon.toml", "stiff_surface.toml", "other_target.toml"]
#: The scenarios of the sweeps side by side, nominal (and, those of ``REAL_LOOP``, on the real loop).
SWEPT = SCENARIOS
#: The scenarios of the real loop's table, with their tracking force RMS bounds (N).
REAL_LOOP = [("paper.toml", 0.06), ("ur5_melon.toml", 0.06), ("stiff_surface.toml", 0.1)]
#: The figures of that table: label, the summary's keys, scale, format.
REAL_LOOP_FIGURES = [
    ("tracking force RMS", ("tracking", "normal_force_rms_error_n"), 1.0, "{:.3f} N"),
    ("smallest clearance", ("min_clearance_m",), 1e3, "{:.2f} mm"),
    ("torque-saturated periods", ("real_loop", "saturated_periods"), 1, "{:d}"),
    ("max torque rate", ("real_loop", "max_torque_rate_nm_s"), 1.0, "{:.0f} N·m/s"),
    ("periods inside a bad region", ("real_loop", "bad_region_periods"), 1, "{:d}"),
    ("collisions (physics steps)", ("collisions",), 1, "{:d}"),
]
#: The scenarios of the table of what only an engine of its own has: the force loop on.
ENGINE = ["paper_force_loop.toml", "stiff_surface.toml"]
#: (label, options) of that table.
VARIANTS = [
    ("tuned contact (the own plant's spring)", Options()),
    ("MuJoCo's default contact", Options(contact="default")),
    ("surface friction μ = 0.3 (condim 3)", Options(friction=0.3)),
    ("default contact and μ = 0.3", Options(contact="default", friction=0.3)),
    ("links as capsules", Options(links="capsules")),
]
#: The figures of the variants table: label, the summary's keys, scale, format.
VARIANT_FIGURES = [
    ("final position error", ("surface", "final_position_error_m"), 1e3, "{:.3f} mm"),
    ("final normal force", ("surface", "final_normal_force_n"), 1.0, "{:.3f} N"),
    ("force RMS error (tracking)", ("tracking", "normal_force_rms_error_n"), 1.0, "{:.3f} N"),
    ("collisions", ("collisions",), 1, "{:d}"),
]


def _row(cells) -> str:
    return "| " + " | ".join(cells) + " |"


def _outcome(result) -> str:
    return "completed" if result.failure is None else f"failed: {result.failure}"


def _sweep_section(path: Path, label: str, n: int, seed: int, jobs: int | None) -> list[str]:
    """The in-cell sweep of the scenario file ``path`` on both plants on the same starts, and every start
    whose outcome differs."""
    own = _surfnav.sweep(str(path), n=n, seed=seed, in_target_cell=True)
    mj = mujoco_sweep(path, n, seed, in_target_cell=True, jobs=jobs)

    def counts(sweep) -> tuple[int, int, int]:
        outcome = list(sweep.starts["outcome"])
        runnable = sum(o not in ("start-refused", "target-refused", "refused") for o in outcome)
        return runnable, outcome.count("completed"), int(sum(sweep.starts["collisions"] > 0))

    (ran_a, done_a, hit_a), (ran_b, done_b, hit_b) = counts(own), counts(mj)
    lines = [f"### {label}, in-cell, N = {n}, seed {seed}", "",
             _row(["", "own plant", "MuJoCo"]), _row(["---"] * 3),
             _row(["runnable starts", str(ran_a), str(ran_b)]),
             _row(["completed", f"{done_a} ({done_a / max(ran_a, 1):.1%})", f"{done_b} ({done_b / max(ran_b, 1):.1%})"]),
             _row(["with a collision", str(hit_a), str(hit_b)]), ""]
    differ = [k for k in range(n) if own.starts["outcome"][k] != mj.starts["outcome"][k]]
    failed = [k for k in range(n) if own.starts["outcome"][k] != "completed" or mj.starts["outcome"][k] != "completed"]
    if differ:
        lines += ["Starts whose outcome differs (rerun one with `surfnav run --start-from-sweep S:K --in-target-cell` "
                  "and `python -m surfnav.mujoco sweep`):", ""]
    elif failed:
        lines += ["Every start has the same outcome on both plants; those that fail on both:", ""]
    else:
        lines.append("Every start completes on both plants.")
    if failed:
        lines += [_row(["start", "own plant", "MuJoCo"]), _row(["---"] * 3)]
        for k in (differ or failed):
            cells = [f"{o} ({c})" if c else o for o, c in
                     ((own.starts["outcome"][k], own.starts["cause"][k]), (mj.starts["outcome"][k], mj.starts["cause"][k]))]
            lines.append(_row([own.starts["start"][k]] + cells))
    return lines + [""]


def _real_loop_section(scenarios: Path, work: Path) -> list[str]:
    """The acceptance set of the real loop (``real_loop.py``) on both plants."""
    lines = ["## The real loop on both plants", "",
             "1 ms measurement delay, joint damping 0.1 N·m·s/rad, Coulomb friction of 2 % of tau_max, the armature "
             "20 % off, 0.2 N of wrench noise; the controller told 1 ms, with the momentum observer, libfranka's "
             "1000 N·m/s rate limit and F^d fed forward (python/surfnav/mujoco/real_loop.py; the same keys drive "
             "both plants).", "",
             _row(["scenario", "plant", "outcome", "bound"] + [f[0] for f in REAL_LOOP_FIGURES]),
             _row(["---"] * (4 + len(REAL_LOOP_FIGURES)))]
    for name, bound in REAL_LOOP:
        path = real_loop_variant(scenarios / name, work / f"real_loop_{name}")
        scenario = _surfnav.Scenario(str(path))
        own = _surfnav.run(scenario)
        result = run(scenario)
        for plant, summary, outcome in (("own", own.summary, _outcome(own)), ("MuJoCo", result.summary, _outcome(result))):
            cells = [value(summary, keys, scale, fmt) for _, keys, scale, fmt in REAL_LOOP_FIGURES]
            lines.append(_row([f"`{name}`", plant, outcome, f"{bound} N"] + cells))
    return lines + [""]


ENGINE_HEADING = "## What only an engine of its own has (the force loop on)"


def _engine_section(scenarios: Path, regenerated: bool = False) -> list[str]:
    """The table of what only an engine of its own has; ``regenerated``: say that it was made alone."""
    lines = [
        ENGINE_HEADING,
        "",
        "Each row is a MuJoCo run of the scenario with one plant option changed (`python -m surfnav.mujoco run "
        "--contact default`, `--friction 0.3`, `--links capsules`; docs/mujoco.md, \"Contact\").",
        "",
    ]
    if regenerated:
        lines += [f"This section was regenerated alone (`python -m surfnav.mujoco report --only engine`) on "
                  f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC.", ""]
    for name in ENGINE:
        scenario = _surfnav.Scenario(str(scenarios / name))
        lines += [f"### `{name}`", "", _row(["plant", "outcome"] + [f[0] for f in VARIANT_FIGURES]),
                  _row(["---"] * (2 + len(VARIANT_FIGURES)))]
        for label, options in VARIANTS:
            result = run(scenario, replace(options))
            cells = [value(result.summary, keys, scale, fmt) for _, keys, scale, fmt in VARIANT_FIGURES]
            lines.append(_row([label, _outcome(result)] + cells))
        lines.append("")
    return lines


def engine_command(root: Path, md: Path) -> int:
    """Rewrites only MUJOCO.md's engine section in ``md`` (minutes, not the hours of the sweeps); returns 0.
    Raises ``ValueError`` (one line) when ``md`` has no such section."""
    lines = (md.read_text() if md.exists() else "").split("\n")
    if ENGINE_HEADING not in lines:
        raise ValueError(f"{md} has no section '{ENGINE_HEADING[3:]}': run the whole report")
    start = lines.index(ENGINE_HEADING)
    end = next((i for i in range(start + 1, len(lines)) if lines[i].startswith("## ")), len(lines))
    lines[start:end] = _engine_section(root / "scenarios", regenerated=True)
    tmp = md.with_name(f".{md.name}.tmp")
    tmp.write_text("\n".join(lines))
    tmp.replace(md)
    print(f"wrote the engine section of {md}")
    return 0


def report_command(root: Path, md: Path, figures: Path, n: int = 20, seed: int = 1, jobs: int | None = None) -> int:
    """Runs everything, writes ``md`` and the paper's overlay figure into ``figures``; returns 0."""
    scenarios = root / "scenarios"
    lines = [
        "# MuJoCo: the controller on a physics engine we did not write",
        "",
        f"Generated by `make mujoco` (python/surfnav/mujoco/report.py) on "
        f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, MuJoCo {mujoco.__version__}, "
        f"{platform.processor() or platform.machine()}; docs/mujoco.md says how the scene is exported and why.",
        "",
        "## Single runs: own plant and MuJoCo (tuned contact, no friction, the robot file's spheres)",
        "",
    ]
    speed = []
    for name in SCENARIOS:
        scenario = _surfnav.Scenario(str(scenarios / name))
        own = _surfnav.run(scenario)
        result = run(scenario)
        speed.append((name, result))
        lines += [f"### `{name}`: in MuJoCo {_outcome(result)}", "", _row(["", "own plant", "MuJoCo"]),
                  _row(["---"] * 3)]
        lines += [_row([label, value(own.summary, keys, scale, fmt), value(result.summary, keys, scale, fmt)])
                  for label, keys, scale, fmt in COMPARED]
        lines.append("")
        if name == "paper.toml":
            overlay(own, result.run, figures / "mujoco_overlay.png", title="paper.toml: own plant and MuJoCo")
    lines += [
        "![The paper's run on the own plant and in MuJoCo](docs/figures/mujoco_overlay.png)",
        "",
    ]
    with tempfile.TemporaryDirectory() as work:
        lines += _real_loop_section(scenarios, Path(work))
    lines += _engine_section(scenarios)
    lines += ["## A sweep on the same starts", "",
              f"The starts `surfnav sweep --n {n} --seed {seed} --in-target-cell` draws, run on both plants "
              "(`python -m surfnav.mujoco sweep`): each scenario as it is, then those of the real loop's table "
              "on the real loop.", ""]
    with tempfile.TemporaryDirectory() as work:
        for name in SWEPT:
            lines += _sweep_section(scenarios / name, f"`{name}`", n, seed, jobs)
        for name, _ in REAL_LOOP:
            path = real_loop_variant(scenarios / name, Path(work) / f"real_loop_{name}")
            lines += _sweep_section(path, f"`{name}` on the real loop", n, seed, jobs)
    lines += ["## Speed", "", _row(["scenario", "simulated", "wall", "real-time factor", "runs/s"]),
              _row(["---"] * 5)]
    for name, result in speed:
        sim = result.summary["sim_time_s"]
        wall = result.mujoco["wall_time_s"]
        lines.append(_row([f"`{name}`", f"{sim:.2f} s", f"{wall:.2f} s", f"{sim / wall:.1f}", f"{1 / wall:.2f}"]))
    lines += ["", "The wall time is the loop's (MuJoCo's steps, the library's loop through PyO3, the sensor and "
              "contact reads in Python) on one core, of the machine as it was shared while the report ran; runs/s is "
              "one process's (a sweep runs one per core).", ""]
    md.write_text("\n".join(lines))
    print(f"wrote {md} and {figures / 'mujoco_overlay.png'}")
    return 0


def main(root: Path, md: Path, figures: Path, n: int, seed: int, jobs: int | None) -> int:
    started = time.perf_counter()
    status = report_command(root, md, figures, n, seed, jobs)
    print(f"in {time.perf_counter() - started:.0f} s")
    return status
