#!/usr/bin/env python3
"""Writes SWEEP.md from the convergence sweeps `make sweep` ran (standard library only).

    sweep_report.py [--out SWEEP.md] [--figures docs/figures] DIR...

Each DIR is the output folder of one `surfnav sweep` (out/sweep-<name>/). From its summary.json (the sweep's
SweepStats, src/sweep/report.rs) the page has one section per sweep, in the order given: the command, N, seed, wall
time, the completion rate (of the runnable starts: those refused before they ran are counted apart), reached
the surface, converged, time to converge p50/p90/p99, the smallest clearance and its pair, collisions,
torque-saturation periods, Lyapunov increases, the per-cell table (a sweep over every cell), and the failure
causes with their counts and, for each, one start with the command that reruns it. Each sweep's figure of
the starts by outcome (DIR/success_by_start.png) is copied to the --figures folder as <DIR name>.png, which
the page shows. The machine (CPU, logical CPUs, load) and the git commit head the page, as in BENCHMARKS.md.

With --keep-others the sections of the earlier page for the sweeps not given are kept as they are, with the
commit they ran at (`make sweep SWEEP_ONLY=…`).

Errors are one line on stderr naming what is wrong, with exit code 2; the output is written through a
temporary file, so it is never half-written.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import shutil
import sys
from pathlib import Path

# The machine and commit lines are the benchmark page's own.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from report import (  # noqa: E402
    REPO,
    ReportError,
    cpu_model,
    load_average,
    run_text,
    table,
    write_atomically,
)

# What each cause means (src/sweep/outcome.rs, `Cause::of`: the first rule that holds), in the page's order.
CAUSES = {
    "collision": "a physics step had a negative clearance",
    "error": "the simulation stopped with an error (the plant diverged)",
    "saddle": "mode B converged but tracking never started: the state stayed in the saddle test's P₁",
    "torque-saturation": "the torque was saturated in at least a fifth of the run's last second",
    "joint-limit-equilibrium": "ended at rest (every joint slower than 10⁻³ rad/s) within 0.1 rad of a joint limit",
    "no-progress": "ended at rest away from every joint limit: a spurious equilibrium of φ",
    "still-moving": "the phase limit stopped the run while the joints still moved",
    "refused": "not run: p_d2 has no usable solution in q(0)'s singularity cell",
    "target-refused": "not run: no acceptable p_d2 in 1000 draws",
    "start-refused": "not run: no acceptable q(0) in 10 000 draws",
}
NOT_RUN = ("refused", "target-refused", "start-refused")


def load_summary(directory: Path) -> dict:
    path = directory / "summary.json"
    try:
        summary = json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ReportError(f"{path}: {e.strerror}") from e
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}: not JSON ({e.msg}, line {e.lineno})") from e
    for key in ("scenario", "options", "runnable", "completed", "causes", "cells"):
        if key not in summary:
            raise ReportError(f"{path}: no `{key}` (written by an older surfnav? rerun the sweep)")
    return summary


# --- formatting ----------------------------------------------------------------------------------------


def pct(fraction) -> str:
    return "–" if fraction is None else f"{100.0 * fraction:.1f} %"


def rate(r: dict | None, runnable: int) -> str:
    if r is None:
        return "–"
    return f"{pct(r.get('fraction'))} ({r['count']:,} of {runnable:,})"


def seconds(value, decimals: int = 2) -> str:
    return "–" if value is None else f"{value:.{decimals}f} s"


def flags(options: dict) -> str:
    out = ""
    if options.get("random_targets"):
        out += " --random-targets"
    if options.get("in_target_cell"):
        out += " --in-target-cell"
    return out


def scenario_arg(summary: dict) -> str:
    # `null`: the embedded paper scenario, which the commands name by leaving the file out.
    file = summary.get("scenario_file")
    return f" {file}" if file else ""


def title(summary: dict) -> str:
    options = summary["options"]
    what = summary.get("scenario_file") or "the paper's scenario"
    if options.get("in_target_cell"):
        where = "starts in p_d2's singularity cell"
    else:
        where = "starts in every singularity cell"
    targets = ", random targets" if options.get("random_targets") else ""
    return f"{what}: {where}{targets}"


def rerun(summary: dict, start: str) -> str:
    return f"`surfnav run{scenario_arg(summary)} --start-from-sweep {start}{flags(summary['options'])}`"


# --- one sweep -------------------------------------------------------------------------------------------


def section(directory: Path, summary: dict, figures: Path, out: Path, run: str) -> list[str]:
    options = summary["options"]
    runnable = summary["runnable"]
    n = options["n"]
    outcomes = summary.get("outcomes", {})
    not_run = [f"{outcomes[k]:,} {k}" for k in NOT_RUN if outcomes.get(k)]
    command = (
        f"surfnav sweep{scenario_arg(summary)} --n {n} --seed {options['seed']}{flags(options)} "
        f"--out {directory.as_posix()}"
    )
    lines = [f"## {title(summary)}", "", f"`{command}`", "", f"{run}.", ""]

    t = summary.get("time_to_converge_s")
    converge = (
        "none converged"
        if not t
        else f"p50 {seconds(t['p50'])}, p90 {seconds(t['p90'])}, p99 {seconds(t['p99'])} (max {seconds(t['max'])})"
    )
    c = summary.get("min_clearance")
    clearance = "–" if not c else f"{c['clearance_m'] * 1e3:.2f} mm ({c['pair']}, start {c['start']})"
    collided = summary.get("collided", [])
    wall = summary.get("wall_time_s")
    threads = options.get("threads")
    rows = [
        ["starts N, seed", f"{n:,}, seed {options['seed']}"],
        ["wall time", f"{seconds(wall, 1)} on {threads} threads" if wall is not None else "–"],
        [
            "runnable starts",
            f"{runnable:,} of {n:,}" + (f" (not run: {', '.join(not_run)})" if not_run else ""),
        ],
        ["**completed the task** (of runnable)", f"**{rate(summary['completed'], runnable)}**"],
        ["reached the surface (Φ → B)", rate(summary.get("reached_surface"), runnable)],
        ["converged to p_d2 (mode B)", rate(summary.get("converged"), runnable)],
        ["time to converge", converge],
        ["smallest clearance", clearance],
        [
            "collisions (physics steps)",
            f"{summary.get('collisions', 0):,} in {len(collided):,} starts"
            + (f" ({', '.join(collided[:5])}{', …' if len(collided) > 5 else ''})" if collided else ""),
        ],
        [
            "torque-saturation periods",
            f"{summary.get('torque_saturation_periods', 0):,} in {summary.get('saturated_starts', 0):,} starts",
        ],
        ["Lyapunov increases (periods)", f"{summary.get('lyapunov_increases', 0):,}"],
    ]
    if summary.get("tracked_within_tolerance"):
        rows.insert(4, ["tracked within ε (of runnable)", rate(summary["tracked_within_tolerance"], runnable)])
    # A `|` in a value (a pair's name, say) would end its Markdown cell.
    rows = [[v.replace("|", "\\|") for v in row] for row in rows]
    lines += table(["figure", "value"], rows, "ll")

    if not options.get("in_target_cell"):
        target_cell = summary.get("surface_target_cell") or "random"
        lines += [
            "",
            f"By the singularity cell of q(0) (signs of shoulder, elbow, wrist; p_d2's cell: `{target_cell}`). "
            "A refused start is not run: it is left out of the completion rate of its cell.",
            "",
        ]
        cell_rows = [
            [
                f"`{c['cell']}`",
                f"{c['starts']:,}",
                f"{c['refused']:,}",
                f"{c['runnable']:,}",
                f"{pct(c.get('completed_fraction'))} ({c['completed']:,})",
            ]
            for c in summary["cells"]
        ]
        lines += table(["cell", "starts", "refused", "runnable", "completed of runnable"], cell_rows, "lrrrr")

    causes = summary["causes"]
    lines += ["", "Why the starts that did not complete did not (first rule that holds, `Cause::of` in src/sweep/outcome.rs):", ""]
    if causes:
        cause_rows = []
        for name in [*CAUSES, *sorted(set(causes) - set(CAUSES))]:
            if name not in causes:
                continue
            entry = causes[name]
            share = pct(entry["count"] / runnable) if runnable and name not in NOT_RUN else "not run"
            cause_rows.append(
                [
                    f"`{name}`",
                    CAUSES.get(name, ""),
                    f"{entry['count']:,}",
                    share,
                    entry["example"],
                    rerun(summary, entry["example"]),
                ]
            )
        lines += table(["cause", "meaning", "starts", "of runnable", "example", "rerun it"], cause_rows, "llrrll")
    else:
        lines.append("Every start completed.")

    png = directory / "success_by_start.png"
    if png.is_file():
        figures.mkdir(parents=True, exist_ok=True)
        copy = figures / f"{directory.name}.png"
        try:
            shutil.copyfile(png, copy)
        except OSError as e:
            raise ReportError(f"{copy}: {e.strerror}") from e
        link = os.path.relpath(copy, out.parent).replace(os.sep, "/")
        lines += ["", f"![p(0) of every start by outcome]({link})", "", f"`{link}`"]
    else:
        lines += ["", f"No figure of the starts: {png} is missing."]
    lines.append("")
    return lines


# --- the page -------------------------------------------------------------------------------------------


def kept_sections(page: Path) -> tuple[list[tuple[str, list[str]]], dict[str, str]]:
    """The sweep sections of an earlier page, in its order, each with its own "Run … at commit …" line (a
    page written before sections had one gets the page's), and its "Sweeps on this page" lines by title."""
    try:
        text = page.read_text(encoding="utf-8")
    except FileNotFoundError:
        return [], {}
    except OSError as e:
        raise ReportError(f"{page}: {e.strerror}") from e
    page_run = next((line.rstrip(".") for line in text.splitlines() if line.startswith("Run ")), None)
    sections: list[tuple[str, list[str]]] = []
    listed: dict[str, str] = {}
    for line in text.splitlines():
        if line.startswith("## "):
            sections.append((line[3:], [line]))
        elif sections:
            sections[-1][1].append(line)
        if line.startswith("- ") and line.endswith(" completed") and ": " in line:
            listed[line[2:].rsplit(": ", 1)[0]] = line
    sections = [(t, body) for t, body in sections if t not in ("Machine", "How to read it")]
    for _, body in sections:
        if page_run and not any(line.startswith("Run ") for line in body):
            # The heading, a blank line, the command, a blank line: the run's line goes after them.
            body[4:4] = [f"{page_run}.", ""]
    return sections, listed


def cmd_write(args: argparse.Namespace) -> int:
    if not args.dirs:
        raise ReportError("no sweep folder given")
    out = Path(args.out)
    figures = Path(args.figures)
    summaries = [(Path(d), load_summary(Path(d))) for d in args.dirs]
    commit = run_text(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"])
    dirty = run_text(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"])
    now = datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
    run = f"Run {now} at commit `{commit}`" + (" (with uncommitted changes)" if dirty else "")
    lines = [
        "# Convergence sweeps",
        "",
        "Written by `make sweep` (`benches/sweep_report.py`); rerun it to refresh this page, do not edit it by hand.",
        f"Page written {now}; each sweep's section names the commit it ran at (`make sweep SWEEP_ONLY=…` "
        "reruns some sweeps and keeps the others' sections).",
        "",
        "## Machine",
        "",
        f"- CPU: {cpu_model()}, {os.cpu_count()} logical CPUs (`nproc`: {run_text(['nproc'])}); load average "
        f"(1, 5, 15 min) when this page was written: {load_average()}. Only the wall times depend on it: "
        "every start depends on (seed, index) alone, whatever the machine or the number of threads.",
        f"- {run_text(['rustc', '-V'])}; the release binary (`cargo build --release`)",
        "",
        "## How to read it",
        "",
        "Each sweep draws N random starts q(0) (`surfnav sweep`, README). A start is *runnable* unless it was "
        "recorded without running: `refused` (p_d2 has no usable inverse-kinematics solution in q(0)'s "
        "singularity cell, so no run from it can reach p_d2), `target-refused` (no acceptable random p_d2) or "
        "`start-refused` (no acceptable q(0)). Those are not failures of the controller: every rate below is of "
        "the runnable starts. Start `S:K` reruns alone with the command given.",
        "",
    ]
    new = {title(s): (d, s) for d, s in summaries}
    kept, listed = kept_sections(out) if args.keep_others else ([], {})
    # The earlier page's order, its sections rerun here replaced; the sweeps new to it after them.
    order = [t for t, _ in kept] + [t for t in new if t not in dict(kept)]
    bodies = dict(kept)
    lines += ["Sweeps on this page:", ""]
    for t in order:
        if t in new:
            lines.append(f"- {t}: {pct(new[t][1]['completed'].get('fraction'))} completed")
        elif t in listed:
            lines.append(listed[t])
    lines.append("")
    for t in order:
        if t in new:
            directory, summary = new[t]
            lines += section(directory, summary, figures, out, run)
        else:
            lines += bodies[t]
    while lines and lines[-1] == "":
        lines.pop()
    write_atomically(out, "\n".join(lines) + "\n")
    print(f"sweep_report.py: wrote {out}")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="*", metavar="DIR", help="a sweep's output folder (summary.json in it)")
    parser.add_argument("--out", default=str(REPO / "SWEEP.md"))
    parser.add_argument("--figures", default=str(REPO / "docs" / "figures"), help="where the figures are copied")
    parser.add_argument(
        "--keep-others",
        action="store_true",
        help="keep the sections of --out's earlier page for the sweeps not given (a partial refresh)",
    )
    args = parser.parse_args()
    try:
        return cmd_write(args)
    except ReportError as e:
        print(f"sweep_report.py: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
