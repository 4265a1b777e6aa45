#!/usr/bin/env python3
"""Writes BENCHMARKS.md from what `make bench` measured (standard library only).

    report.py time --into FILE NAME -- COMMAND...   run COMMAND, record its wall time (s) as NAME in FILE
    report.py write --target DIR --timings FILE [--since STAMP] [--out BENCHMARKS.md]

`write` reads criterion's results (DIR/criterion/**/new/{benchmark,estimates}.json: the median is
`median.point_estimate`, ns), the latency example's DIR/latency.json, the timings FILE that `time` wrote and
the `Total ops: N` line of every generated function (generated/src/*.rs), and writes one Markdown page: the
medians with the ratios hand-written / generated, CasADi-C / generated and Pinocchio / generated, the latency table, the machine,
the toolchain and flags, the op counts of one control step per mode, the build and codegen times, and the
issue's targets, met or not. With --since, criterion results older than the file STAMP (left by earlier
runs) are ignored.

Errors are one line on stderr naming what is wrong, with exit code 2; the output is written through a
temporary file, so it is never half-written.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import re
import subprocess
import sys
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

# The implementations a bench name ends with, in table order, and their column titles.
IMPLEMENTATIONS = {
    "generated": "generated",
    "hand_written": "hand-written",
    "casadi_c": "CasADi-C",
    "pinocchio": "Pinocchio",
}
# The columns of ratios to the generated code, in table order.
RATIOS = ["hand_written", "casadi_c", "pinocchio"]

# The generated functions one control step evaluates in each mode (core/src/control/mod.rs, steps 1–5): the
# dynamics set and the mode's navigation function, whose h picks the mode (it is evaluated a second time
# only in a period whose h changes the mode or F_T). The Hessian of φ_tr is evaluated only while mode B
# waits to start tracking (the saddle test P₁), not per step.
STEP_FUNCTIONS = {
    "approach": ["puma560_dynamics_set", "puma560_nav_approach"],
    "surface": ["puma560_dynamics_set", "puma560_nav_surface"],
    "tracking": ["puma560_dynamics_set", "puma560_nav_tracking"],
}
MODES = list(STEP_FUNCTIONS)

# The issue's targets (issue 5), checked on the numbers below.
STEP_SPEEDUP_MIN = 10.0  # hand-written / generated, control step, every mode
CASADI_RATIO_MIN = 1.25  # CasADi-C / generated, control step and dynamics set
DYNAMICS_SET_MAX_NS = 300.0
CONTROL_STEP_MAX_NS = 1000.0
TAIL_RATIO_MAX = 3.0  # p99.9 / p50 of one control step
# The issue's targets (issue 13), checked on the same numbers.
CASADI_STEP_RATIO_MIN = 2.0  # CasADi-C / generated, control step
PINOCCHIO_RATIO_MIN = 5.0  # Pinocchio / generated, dynamics set
CPPADCG_RATIO_MIN = 2.5  # Pinocchio's CppADCodeGen / generated, dynamics set
REAL_TIME_MIN = 1000.0  # simulated s per wall s, the paper's scenario


class ReportError(Exception):
    """Bad input: printed as one line, exit code 2."""


# --- time ----------------------------------------------------------------------------------------------


def cmd_time(args: argparse.Namespace) -> int:
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        raise ReportError("time: no command given after --")
    start = time.perf_counter()
    try:
        code = subprocess.call(command)
    except OSError as e:
        raise ReportError(f"time: {command[0]}: {e.strerror}") from e
    seconds = time.perf_counter() - start
    if code != 0:
        print(f"report.py time: `{' '.join(command)}` exited with {code}", file=sys.stderr)
        return code
    path = Path(args.into)
    timings = load_json(path, "--into") if path.exists() else {}
    timings[args.name] = {"seconds": seconds, "command": command}
    write_atomically(path, json.dumps(timings, indent=2) + "\n")
    print(f"report.py time: {args.name} took {seconds:.2f} s")
    return 0


# --- reading the measurements ----------------------------------------------------------------------------


def load_json(path: Path, what: str):
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise ReportError(f"{what} {path}: {e.strerror}") from e
    except json.JSONDecodeError as e:
        raise ReportError(f"{what} {path}: not JSON ({e.msg}, line {e.lineno})") from e


@dataclass
class Bench:
    """One criterion benchmark: what it measures, on which implementation, its median."""

    subject: str
    implementation: str
    median_ns: float
    throughput_elements: int | None


def read_criterion(target: Path, since: float | None) -> list[Bench]:
    root = target / "criterion"
    if not root.is_dir():
        raise ReportError(f"--target {target}: no criterion/ results in it (run the benches first)")
    benches = []
    for estimates_path in sorted(root.glob("**/new/estimates.json")):
        if since is not None and estimates_path.stat().st_mtime < since:
            continue
        meta_path = estimates_path.with_name("benchmark.json")
        meta = load_json(meta_path, "criterion")
        estimates = load_json(estimates_path, "criterion")
        try:
            median = float(estimates["median"]["point_estimate"])
            parts = [meta["group_id"]]
        except (KeyError, TypeError, ValueError) as e:
            raise ReportError(f"criterion {estimates_path}: no median.point_estimate / group_id ({e})") from e
        parts += [p for p in (meta.get("function_id"), meta.get("value_str")) if p]
        full = "/".join(parts)
        subject, _, last = full.rpartition("/")
        if last not in IMPLEMENTATIONS or not subject:
            subject, last = full, ""
        throughput = meta.get("throughput") or {}
        elements = throughput.get("Elements") if isinstance(throughput, dict) else None
        benches.append(Bench(subject, last, median, elements))
    if not benches:
        raise ReportError(f"--target {target}: no criterion results newer than --since")
    return benches


def read_skipped_ops() -> dict[str, dict[int, int]]:
    """Per generated function, the ops each slot's `active` flag skips when 0 (`params[i]`: n of its doc
    comment; the renderer's guarded blocks, codegen/src/guards.rs), by parameter index."""
    skipped: dict[str, dict[int, int]] = {}
    pattern = re.compile(r"/// Total ops: \d+[^\n]*?skipped[^\n]*?: ([^\n]*)\n(?:\s*///[^\n]*\n|\s*#\[.*\]\n)*\s*pub fn (\w+)")
    for path in sorted((REPO / "generated" / "src").glob("*.rs")):
        for slots, name in pattern.findall(path.read_text(encoding="utf-8")):
            skipped[name] = {int(i): int(n) for i, n in re.findall(r"`params\[(\d+)\]`: (\d+)", slots)}
    return skipped


def unused_slot_flags(scenario: Path) -> list[int]:
    """The parameter indices of the `active` flags the scenario leaves at 0: its obstacles and bad regions fill
    the first slots of each family (src/navigation/params.rs), the rest are unused."""
    try:
        scene = tomllib.loads(scenario.read_text(encoding="utf-8"))
        layout = json.loads((REPO / "codegen" / "tapes" / "index.json").read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        raise ReportError(f"{scenario}: {error}") from error
    used = {"obstacle": len(scene.get("obstacles", [])), "bad_region": len(scene.get("bad_regions", []))}
    flags = []
    for block in layout["robots"][0]["params"]["blocks"]:
        if block["name"] not in used:
            continue
        active = next(f for f in block["fields"] if f["name"] == "active")
        for k in range(used[block["name"]], block["slots"]):
            flags.append(block["offset"] + k * block["stride"] + active["offset"])
    return flags


def read_op_counts() -> dict[str, int]:
    """`Total ops: N` of every generated function, by name."""
    counts = {}
    pattern = re.compile(r"/// Total ops: (\d+).*?\n(?:\s*#\[.*\]\n)*\s*pub fn (\w+)", re.S)
    for path in sorted((REPO / "generated" / "src").glob("*.rs")):
        for ops, name in pattern.findall(path.read_text(encoding="utf-8")):
            counts[name] = int(ops)
    if not counts:
        raise ReportError("generated/src: no `Total ops: N` doc line found")
    return counts


def run_text(command: list[str]) -> str:
    try:
        return subprocess.run(command, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "(unavailable)"


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "(unknown)"


def load_average() -> str:
    try:
        one, five, fifteen = Path("/proc/loadavg").read_text(encoding="utf-8").split()[:3]
    except (OSError, ValueError):
        return "(unavailable)"
    return f"{one}, {five}, {fifteen}"


def profile_settings() -> str:
    """The bench profile as Cargo.toml makes it (it inherits release; cargo's defaults otherwise)."""
    manifest = tomllib.loads((REPO / "Cargo.toml").read_text(encoding="utf-8"))
    profiles = manifest.get("profile", {})
    settings = {"opt-level": 3, "lto": False, "codegen-units": 16, "debug": 0, "panic": "unwind"}
    for name in ("release", "bench"):
        settings.update({k: v for k, v in profiles.get(name, {}).items() if not isinstance(v, dict)})
    return ", ".join(f"{k} = {json.dumps(v)}" for k, v in settings.items() if k != "inherits")


# --- formatting ----------------------------------------------------------------------------------------


def fmt_time(ns: float | None) -> str:
    if ns is None:
        return "–"
    for scale, unit in ((1e9, "s"), (1e6, "ms"), (1e3, "µs")):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}" if ns / scale < 100 else f"{ns / scale:.0f} {unit}"
    return f"{ns:.0f} ns"


def fmt_ratio(num: float | None, den: float | None) -> str:
    return "–" if num is None or den is None else f"{num / den:.2f}×"


def table(header: list[str], rows: list[list[str]], align: str) -> list[str]:
    rule = "|" + "|".join("---:" if a == "r" else "---" for a in align) + "|"
    lines = ["| " + " | ".join(header) + " |", rule]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return lines


@dataclass
class Target:
    name: str
    measured: str
    met: bool | None  # None: not measured

    def row(self) -> list[str]:
        verdict = {True: "met", False: "**not met**", None: "not measured"}[self.met]
        return [self.name, self.measured, verdict]


@dataclass
class Results:
    medians: dict[str, dict[str, Bench]] = field(default_factory=dict)

    def median(self, subject: str, implementation: str) -> float | None:
        bench = self.medians.get(subject, {}).get(implementation)
        return bench.median_ns if bench else None


def dynamics_set_subject(results: Results) -> str | None:
    """The PUMA-560's dynamics set (the paper's robot; the UR5's is a row of the table only)."""
    return "puma560/dynamics_set" if "puma560/dynamics_set" in results.medians else None


def issue_13_targets(results: Results, latency: dict | None, target: Path) -> list[Target]:
    """Issue 13's targets: the control step against CasADi's C, the dynamics set against Pinocchio and its
    CppADCodeGen path (each robot), the paper's scenario in real time; the step's p50 and tail are the rows
    above."""
    out = []
    for mode in MODES:
        subject = f"control_step_{mode}"
        name = f"control step ({mode}): CasADi-C / generated ≥ {CASADI_STEP_RATIO_MIN:g}"
        casadi, generated = results.median(subject, "casadi_c"), results.median(subject, "generated")
        out.append(ratio_target(name, casadi, generated, CASADI_STEP_RATIO_MIN))
    runs = cppadcg_runs(cppadcg_files(target))
    cppadcg = {run["robot"]: run["functions"].get("dynamics_set", {}).get("codegen_ns") for run in runs}
    for robot in ("puma560", "ur5"):
        subject = f"{robot}/dynamics_set"
        generated = results.median(subject, "generated")
        name = f"dynamics set ({robot}): Pinocchio / generated ≥ {PINOCCHIO_RATIO_MIN:g}"
        out.append(ratio_target(name, results.median(subject, "pinocchio"), generated, PINOCCHIO_RATIO_MIN))
        name = f"dynamics set ({robot}): Pinocchio's CppADCodeGen / generated ≥ {CPPADCG_RATIO_MIN:g}"
        out.append(ratio_target(name, cppadcg.get(robot), generated, CPPADCG_RATIO_MIN))
    run = results.medians.get("paper_scenario", {}).get("generated")
    name = f"the paper's scenario (generated) ≥ {REAL_TIME_MIN:g}× real time"
    if run is None or not run.throughput_elements:
        out.append(Target(name, "–", None))
    else:
        speed = (run.throughput_elements / 1e6) / (run.median_ns / 1e9)
        out.append(Target(name, f"{speed:.0f}×", speed >= REAL_TIME_MIN))
    return out


def ratio_target(name: str, num: float | None, den: float | None, minimum: float) -> Target:
    """The target num / den ≥ minimum; unjudged ("–") when either was not measured."""
    if num is None or den is None:
        return Target(name, "–", None)
    return Target(name, f"{num / den:.2f}×", num / den >= minimum)


def targets(results: Results, latency: dict | None) -> list[Target]:
    out = []

    def versus_generated(name: str, subject: str | None, implementation: str, minimum: float) -> None:
        num = results.median(subject, implementation) if subject else None
        den = results.median(subject, "generated") if subject else None
        out.append(ratio_target(name, num, den, minimum))

    for mode in MODES:
        versus_generated(
            f"control step ({mode}): hand-written / generated ≥ {STEP_SPEEDUP_MIN:g}",
            f"control_step_{mode}",
            "hand_written",
            STEP_SPEEDUP_MIN,
        )
    for mode in MODES:
        versus_generated(
            f"control step ({mode}): CasADi-C / generated ≥ {CASADI_RATIO_MIN:g}",
            f"control_step_{mode}",
            "casadi_c",
            CASADI_RATIO_MIN,
        )
    dyn = dynamics_set_subject(results)
    versus_generated(f"dynamics set: CasADi-C / generated ≥ {CASADI_RATIO_MIN:g}", dyn, "casadi_c", CASADI_RATIO_MIN)
    ns = results.median(dyn, "generated") if dyn else None
    met = None if ns is None else ns < DYNAMICS_SET_MAX_NS
    out.append(Target(f"dynamics set (generated) < {DYNAMICS_SET_MAX_NS:g} ns", fmt_time(ns), met))
    rows = {(r["mode"], r["implementation"]): r for r in (latency or {}).get("latencies", [])}
    for mode in MODES:
        # Judged on criterion's median; the latency p50 beside it is the same step timed one call at a time.
        ns = results.median(f"control_step_{mode}", "generated")
        measured = fmt_time(ns)
        if (mode, "generated") in rows:
            measured += f" (latency p50 {fmt_time(rows[(mode, 'generated')]['p50_ns'])})"
        met = None if ns is None else ns < CONTROL_STEP_MAX_NS
        out.append(Target(f"control step ({mode}, generated) < {CONTROL_STEP_MAX_NS / 1000:g} µs", measured, met))
    for mode in MODES:
        name = f"control step ({mode}, generated): p99.9 < {TAIL_RATIO_MAX:g}× p50"
        r = rows.get((mode, "generated"))
        if r is None:
            out.append(Target(name, "–", None))
            continue
        ratio = r["p99_9_ns"] / r["p50_ns"]
        measured = f"{ratio:.2f}× ({fmt_time(r['p99_9_ns'])} / {fmt_time(r['p50_ns'])})"
        work = latency.get("fixed_work")
        if work:
            measured += f"; fixed workload {work['p99_9_ns'] / work['p50_ns']:.2f}×"
        out.append(Target(name, measured, ratio < TAIL_RATIO_MAX))
    return out


# --- write ---------------------------------------------------------------------------------------------


def cmd_write(args: argparse.Namespace) -> int:
    target = Path(args.target)
    since = None
    if args.since:
        try:
            since = Path(args.since).stat().st_mtime
        except OSError as e:
            raise ReportError(f"--since {args.since}: {e.strerror}") from e
    results = Results()
    for bench in read_criterion(target, since):
        results.medians.setdefault(bench.subject, {})[bench.implementation] = bench
    latency_path = target / "latency.json"
    latency = load_json(latency_path, "latency") if latency_path.exists() else None
    timings = {}
    if args.timings and Path(args.timings).exists():
        timings = load_json(Path(args.timings), "--timings")
    ops = read_op_counts()

    commit = run_text(["git", "-C", str(REPO), "rev-parse", "--short", "HEAD"])
    # The page itself does not count: rewriting it is not a change to what was measured.
    out = Path(args.out).resolve()
    own = [f":(exclude){out.relative_to(REPO)}"] if out.is_relative_to(REPO) else []
    dirty = run_text(["git", "-C", str(REPO), "status", "--porcelain", "--", ".", *own])
    rustflags = os.environ.get("RUSTFLAGS", "")
    lines = [
        "# Benchmarks",
        "",
        "Written by `make bench` (`benches/report.py`); rerun it to refresh this page, do not edit it by hand.",
        f"Measured {datetime.datetime.now().astimezone().strftime('%Y-%m-%d %H:%M %Z')} at commit `{commit}`"
        + (" (with uncommitted changes)" if dirty else "")
        + ".",
        "",
        "## Machine and toolchain",
        "",
        f"- CPU: {cpu_model()}, {os.cpu_count()} logical CPUs; load average (1, 5, 15 min) when this page was "
        f"written: {load_average()}. Criterion times wall-clock batches, so other processes on the machine "
        "inflate its medians; the latency p50 below is of single steps and hardly moves with the load.",
        f"- {run_text(['rustc', '-V'])}; {run_text(['cc', '--version']).splitlines()[0]} for CasADi's C",
        f"- Rust: cargo profile `bench` ({profile_settings()}); RUSTFLAGS = `{rustflags}`"
        + ("" if rustflags else " (none: target-cpu is the default x86-64)"),
        "- CasADi's C: `-O3`, no `-march`, no `-ffast-math` (`benches/casadi-c/build.rs`): the same baseline "
        "target as the Rust",
        f"- Pinocchio 4.1.0 (pip `pin`, C++): its algorithms compiled from its headers into the shim of "
        f"`benches/pinocchio/` with the same flags and `-DNDEBUG` ({run_text(['c++', '--version']).splitlines()[0]}), "
        "the URDF of each robot loaded once, `pinocchio::Data` reused (`benches/pinocchio/build.rs`)",
        f"- criterion 0.8, arguments `{args.criterion_args or '(its defaults)'}`",
        "",
        "## Medians",
        "",
        "Criterion's median time per call. The control-step rows are `Controller::step` (measurement in, torque "
        "out) on a controller already in the mode, stepping through the paper's run's own measurements of that "
        "mode (`benches/control_step.rs`); the `puma560/*` and `ur5/*` rows are single functions on seeded inputs "
        "(`benches/dynamics.rs`; hand-written: the nalgebra reference model of the robot file and the navigation "
        "functions in fixed-size dual numbers, docs/benchmarks.md). Pinocchio runs on "
        "the robot's URDF (`tests/data/puma560.urdf`, `codegen/robots/urdf/ur5_robot.urdf`) with the robot "
        "file's armature, checked equal to the generated functions to 1e-12 before timing; its `coriolis` is "
        "`nonLinearEffects` of the model without gravity, its `dynamics_set` one call of the shim (B, C q̇, g, the "
        "pose and J). Ratios above 1 mean the generated Rust is faster.",
        "",
    ]
    rows = []
    for subject in sorted(results.medians, key=lambda s: (not s.startswith("control_step"), s)):
        if subject == "paper_scenario":
            continue
        m = {i: results.median(subject, i) for i in IMPLEMENTATIONS}
        rows.append(
            [f"`{subject}`"]
            + [fmt_time(m[i]) for i in IMPLEMENTATIONS]
            + [fmt_ratio(m[i], m["generated"]) for i in RATIOS]
        )
    lines += table(
        ["benchmark", *IMPLEMENTATIONS.values(), *(f"{IMPLEMENTATIONS[i]} / generated" for i in RATIOS)],
        rows,
        "l" + "r" * (len(IMPLEMENTATIONS) + len(RATIOS)),
    )
    scenario = results.medians.get("paper_scenario", {})
    if scenario:
        lines += [
            "",
            "### The paper's scenario end to end",
            "",
            "`simulation::run_with` on the paper's scenario: plant (RK4), controller, collision monitor and log.",
            "",
        ]
        rows = []
        for implementation, title in IMPLEMENTATIONS.items():
            bench = scenario.get(implementation)
            if bench is None:
                continue
            sim_s = bench.throughput_elements / 1e6 if bench.throughput_elements else None
            rows.append(
                [
                    title,
                    f"{sim_s:.3f} s" if sim_s else "–",
                    fmt_time(bench.median_ns),
                    f"{sim_s / (bench.median_ns / 1e9):.1f}" if sim_s else "–",
                ]
            )
        header = ["implementation", "simulated time", "wall time (median)", "simulated s per wall s"]
        lines += table(header, rows, "lrrr")

    lines += cppadcg_section(target, results)

    lines += ["", "## Latency of one control step", ""]
    if latency:
        t = latency["timer_overhead"]
        lines += [
            f"`examples/latency.rs`: {latency['steps_per_mode']:,} steps per mode of the {latency['scenario']} "
            "scenario, each timed alone with `std::time::Instant`, on a controller in the mode replaying the run's "
            "measurements of that mode. Every figure includes the timer's own cost, measured the same way around "
            f"nothing: p50 {fmt_time(t['p50_ns'])}, p99 {fmt_time(t['p99_ns'])}, p99.9 {fmt_time(t['p99_9_ns'])}, "
            f"max {fmt_time(t['max_ns'])}. The maxima are the scheduler's: a step preempted by another process; the "
            "mean includes those preemptions, as criterion's batches do.",
            "",
        ]
        work = latency.get("fixed_work")
        if work:
            lines += [
                f"The machine's own tail for a task of a step's length: a fixed workload of {work['iterations']:,} "
                "dependent multiply-adds (the same arithmetic every call, sized to the generated steps' median "
                f"p50), timed the same way: p50 {fmt_time(work['p50_ns'])}, p99 {fmt_time(work['p99_ns'])}, "
                f"p99.9 {fmt_time(work['p99_9_ns'])}, max {fmt_time(work['max_ns'])}, p99.9 / p50 "
                f"{work['p99_9_ns'] / work['p50_ns']:.2f}. A step's p99.9 / p50 is to be read against it.",
                "",
            ]
        rows = [
            [
                r["mode"],
                IMPLEMENTATIONS.get(r["implementation"], r["implementation"]),
                str(r["periods"]),
                fmt_time(r["p50_ns"]),
                fmt_time(r["p99_ns"]),
                fmt_time(r["p99_9_ns"]),
                fmt_time(r["max_ns"]),
                fmt_time(r["mean_ns"]),
                f"{r['p99_9_ns'] / r['p50_ns']:.2f}",
            ]
            for r in latency["latencies"]
        ]
        header = ["mode", "implementation", "recorded periods", "p50", "p99", "p99.9", "max", "mean", "p99.9 / p50"]
        lines += table(header, rows, "llrrrrrrr")
    else:
        lines.append(f"Not measured: no {latency_path}.")

    profile_path = target / "profile.md"
    lines += [""]
    if profile_path.exists():
        lines += profile_path.read_text().rstrip("\n").splitlines()
    else:
        lines += ["## Profile", "", f"Not measured: no {profile_path} (`make profile`)."]

    lines += [
        "",
        "## Generated code size and build cost",
        "",
        "Operations per generated function (`Total ops: N` of its doc comment) that one control step evaluates, "
        "per mode (core/src/control/mod.rs, steps 1–5; the Hessian of φ_tr only while mode B waits to start tracking):",
        "",
    ]
    skipped = read_skipped_ops()
    unused = unused_slot_flags(REPO / "scenarios" / "paper.toml")
    rows = []
    for mode, functions in STEP_FUNCTIONS.items():
        missing = [f for f in functions if f not in ops]
        if missing:
            raise ReportError(f"generated/src: no `Total ops` for {', '.join(missing)}")
        terms = " + ".join(f"{f.removeprefix('puma560_')} {ops[f]}" for f in functions)
        executed = sum(ops[f] - sum(skipped.get(f, {}).get(i, 0) for i in unused) for f in functions)
        rows.append([mode, terms, str(sum(ops[f] for f in functions)), str(executed)])
    lines += table(["mode", "functions (ops)", "ops per step", "run in the paper's scene, at most"], rows, "llrr")
    lines += [
        "",
        "The last column leaves out the guarded blocks of the obstacle and bad-region slots that "
        "`scenarios/paper.toml` leaves unused (`params[i]` flags "
        + ", ".join(str(i) for i in unused)
        + "): the renderer puts each slot's arithmetic in a block that is skipped when its flag is 0. It is an "
        "upper bound: within a used slot, the share of each far-field factor (a robot part against an obstacle, "
        "the end effector against a bad region) is skipped as well while the factor is saturated, its tanh "
        "exactly 1, as most are in the paper's run; the column counts them as run.",
    ]
    lines += ["", "Every generated function:", ""]
    lines += table(["function", "ops"], [[f"`{name}`", str(n)] for name, n in sorted(ops.items())], "lr")
    lines += [""]

    def timing(name: str) -> float | None:
        entry = timings.get(name)
        return float(entry["seconds"]) if entry else None

    build = timing("generated_release_build")
    build_py, render = timing("codegen_build_py"), timing("codegen_render")
    codegen = build_py + render if build_py is not None and render is not None else None
    rows = [
        ["`cargo build --release -p surfnav-generated` after `cargo clean --release -p ...`", fmt_s(build)],
        ["`codegen/build.py` (CasADi: tapes and C, into a temporary folder)", fmt_s(build_py)],
        ["render (tapes → Rust and rustfmt, into a temporary folder; the renderer already built)", fmt_s(render)],
        ["`make codegen` (the two above)", fmt_s(codegen)],
    ]
    lines += table(["build step", "wall time"], rows, "lr")

    lines += ["", "## Targets (issues 5 and 13)", ""]
    every = targets(results, latency) + issue_13_targets(results, latency, target)
    lines += table(["target", "measured", "verdict"], [t.row() for t in every], "lrl")
    lines += [
        "",
        "Issue 5's hand-written / generated ≥ 10 was set against a hand-written baseline whose navigation "
        "functions ran in num-dual's dual numbers; since issue 13 they run in fixed-size dual numbers of their "
        "own (docs/benchmarks.md), and the target is kept as it was set.",
        "",
        "Zero allocations per control step is asserted, not measured: `tests/no_allocation.rs` (in `make test`) "
        "counts the allocations inside `Controller::step` with a counting global allocator.",
        "",
    ]
    write_atomically(Path(args.out), "\n".join(lines))
    print(f"report.py: wrote {args.out}")
    return 0


def cppadcg_files(target: Path) -> list[Path]:
    """The JSON files `make pinocchio-cppadcg-bench` leaves in the target directory, one per robot."""
    return sorted(target.glob("pinocchio-cppadcg-*.json"))


def cppadcg_runs(files: list[Path]) -> list[dict]:
    return [load_json(path, "cppadcg") for path in files]


def cppadcg_section(target: Path, results: Results) -> list[str]:
    """Pinocchio's CppADCodeGen path, if `make pinocchio-cppadcg-bench` left its JSON files in the target
    directory: its own run (a C++ timing loop, not criterion), so its time is named and its ratio to the
    generated code uses this page's criterion medians."""
    files = cppadcg_files(target)
    if not files:
        return []
    when = max(f.stat().st_mtime for f in files)
    stamp = datetime.datetime.fromtimestamp(when).astimezone().strftime("%Y-%m-%d %H:%M %Z")
    lines = [
        "",
        "### Pinocchio's CppADCodeGen path",
        "",
        f"`make pinocchio-cppadcg-bench` (its own target, not part of `make bench`; measured {stamp}): each "
        "function traced with Pinocchio's CppAD scalar, its C code compiled by CppADCodeGen with `-O3` (no "
        "`-march`, not Pinocchio's default `-Ofast`) and called through CppADCodeGen's model interface, checked "
        "equal to plain Pinocchio to 1e-12 (`benches/pinocchio/cppadcg/cppadcg_bench.cpp`). Its times are the "
        "median of 31 batches of 2000 calls in one C++ loop, plain Pinocchio timed the same way beside it; the "
        "last column divides by this page's criterion median of the generated function.",
        "",
    ]
    rows = []
    for run in cppadcg_runs(files):
        for function, r in run["functions"].items():
            subject = f"{run['robot']}/{function}"
            generated = results.median(subject, "generated")
            rows.append(
                [
                    f"`{subject}`",
                    fmt_time(r["plain_ns"]),
                    fmt_time(r["codegen_ns"]),
                    f"{r['max_difference']:.0e}",
                    fmt_ratio(r["codegen_ns"], generated),
                ]
            )
    header = ["function", "Pinocchio", "CppADCodeGen", "max difference", "CppADCodeGen / generated"]
    return lines + table(header, rows, "lrrrr")


def fmt_s(seconds: float | None) -> str:
    return "not measured" if seconds is None else f"{seconds:.1f} s"


def write_atomically(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise ReportError(f"{path}: {e.strerror}") from e


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("time", help="run a command and record its wall time")
    t.add_argument("--into", required=True, help="the JSON file of timings")
    t.add_argument("name", help="the timing's name")
    t.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND...")
    w = sub.add_parser("write", help="write BENCHMARKS.md")
    w.add_argument("--target", required=True, help="cargo's target directory (criterion/, latency.json)")
    w.add_argument("--timings", help="the JSON file `time` wrote")
    w.add_argument("--since", help="ignore criterion results older than this file")
    w.add_argument("--criterion-args", help="the arguments the benches ran with, for the page")
    w.add_argument("--out", default=str(REPO / "BENCHMARKS.md"))
    args = parser.parse_args()
    try:
        return cmd_time(args) if args.cmd == "time" else cmd_write(args)
    except ReportError as e:
        print(f"report.py: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
