"""Where the time of a control step and of a simulated period goes: `make profile`.

Samples `examples/profile.rs` with `perf record` (DWARF call graphs, so that time inside inlined code and
inside the libm calls of each generated function is charged to its caller), one workload at a time: the
control steps of each mode of the paper's scenario replayed on the run's own measurements, and whole
simulated runs. The example enables the profiler only after its setup (`SURFNAV_PERF_CTL`). Writes
`profile.json` and `profile.md` (the section `benches/report.py` puts into BENCHMARKS.md) into --target.

Shares are of sampled CPU time (perf's cpu-clock; this machine has no hardware counters). Divisions are
not a symbol: their share is estimated from the number the generated functions execute per step (counted in
`generated/src`) times the cost of one, measured here (`profile divide`).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODES = ("approach", "surface", "tracking")
# Steps per mode and runs: about 3 s of work each on this machine, some 3000 samples at 1 kHz.
STEPS = 1_500_000
RUNS = 25
FREQUENCY = 1000
# libm's transcendental functions, as glibc names them (with their _fma and __ieee754 variants).
LIBM = re.compile(r"^(__)?(ieee754_)?(sin|cos|sincos|tan|tanh|exp|expm1|log|log1p|pow|atan|atan2|hypot|cbrt)(_fma)?(@.*)?$")
LINE = re.compile(r"^\s*([\d.]+)%\s+([\d.]+)%\s+\[[.k]\]\s+(.*?)\s+-\s+-\s*$")


def perf_report(binary: Path, args: list[str], work: Path) -> dict[str, tuple[float, float]]:
    """{symbol: (children %, self %)} of `binary args`, sampled after the example enables perf."""
    data, fifo = work / "perf.data", work / "ctl"
    if fifo.exists():
        fifo.unlink()
    os.mkfifo(fifo)
    env = dict(os.environ, SURFNAV_PERF_CTL=str(fifo))
    record = ["perf", "record", "-q", "-D", "-1", "--control", f"fifo:{fifo}", "-F", str(FREQUENCY),
              "--call-graph", "dwarf,65528", "-o", str(data), str(binary), *args]
    subprocess.run(record, check=True, env=env, stdout=subprocess.DEVNULL)
    report = subprocess.run(
        ["perf", "report", "-i", str(data), "--stdio", "--children", "--sort", "symbol", "-g", "none"],
        check=True, capture_output=True, text=True,
    ).stdout
    shares: dict[str, tuple[float, float]] = {}
    for line in report.splitlines():
        m = LINE.match(line)
        if m:
            name = m.group(3).strip()
            children, own = float(m.group(1)), float(m.group(2))
            old = shares.get(name, (0.0, 0.0))
            # One symbol may be listed twice (an inlined copy and the function): keep the larger share.
            shares[name] = (max(old[0], children), old[1] + own)
    return shares


def inclusive(shares, pattern: str) -> float:
    """The largest children % of the symbols matching `pattern` (the outermost frame of that code)."""
    values = [c for name, (c, _) in shares.items() if re.search(pattern, name)]
    return max(values, default=0.0)


def libm_self(shares) -> float:
    return sum(s for name, (_, s) in shares.items() if LIBM.match(name.split("::")[-1]))


def op_counts(function: str) -> dict[str, int]:
    """Divisions and libm calls in one generated function (`generated/src/<function>.rs`)."""
    text = (ROOT / "generated" / "src" / f"{function}.rs").read_text()
    return {
        "divisions": len(re.findall(r" / ", text)),
        "tanh": len(re.findall(r"\btanh\(", text)),
        "sin_cos": len(re.findall(r"\bsin_cos\(", text)),
        "pow": len(re.findall(r"\bpow\(", text)),
    }


def profile_step(binary: Path, mode: str, work: Path, ns_per_division: float, step_ns: float | None) -> dict:
    shares = perf_report(binary, ["step", mode, "--steps", str(STEPS)], work)
    total = inclusive(shares, r"Controller<.*>::step_sensed$") or 100.0
    parts = {
        "navigation function": inclusive(shares, rf"puma560_nav_{mode}::puma560_nav_{mode}$"),
        "dynamics set": inclusive(shares, r"puma560_dynamics_set::puma560_dynamics_set$"),
        "reference p_d(t)": inclusive(shares, r"Trajectory::sample$"),
    }
    parts = {k: 100.0 * v / total for k, v in parts.items()}
    parts["law, switching, force loop, limits"] = max(0.0, 100.0 - sum(parts.values()))
    counts = {f: op_counts(f) for f in (f"puma560_nav_{mode}", "puma560_dynamics_set")}
    divisions = sum(c["divisions"] for c in counts.values())
    result = {
        "mode": mode,
        "parts_percent": parts,
        "libm_percent": 100.0 * libm_self(shares) / total,
        "divisions_per_step": divisions,
        "ops": counts,
    }
    if step_ns:
        result["divisions_percent_estimate"] = 100.0 * divisions * ns_per_division / step_ns
    return result


def profile_run(binary: Path, work: Path) -> dict:
    shares = perf_report(binary, ["run", "--runs", str(RUNS)], work)
    total = inclusive(shares, r"^surfnav::simulation::run$") or 100.0
    # The monitor watches every physics step from inside the plant's step (its observer): the plant's row is
    # its step without the monitor. Either may be inlined, so each pattern names the inlined frame and the
    # function.
    plant = inclusive(shares, r"^(step_plant|step_observed)<|Plant<.*>::step_observed$")
    monitor = inclusive(shares, r"^observe<surfnav::plant|CollisionMonitor<.*>::(observe|record)$")
    parts = {
        "controller (one step)": inclusive(shares, r"Controller<.*>::step_sensed$"),
        "plant (RK4, contact)": max(0.0, plant - monitor),
        "collision monitor": monitor,
        "log": inclusive(shares, r"^push<surfnav::simulation::log::LogRecord"),
    }
    parts = {k: 100.0 * v / total for k, v in parts.items()}
    parts["the rest (the run's setup and the period's bookkeeping)"] = max(0.0, 100.0 - sum(parts.values()))
    return {"parts_percent": parts, "libm_percent": 100.0 * libm_self(shares) / total}


def division_cost(binary: Path) -> float:
    out = subprocess.run([str(binary), "divide"], check=True, capture_output=True, text=True).stdout
    return float(json.loads(out)["ns_per_division"])


def step_latency(target: Path) -> dict[str, float]:
    """p50 per mode from latency.json (`make bench`), if it is there."""
    path = target / "latency.json"
    if not path.exists():
        return {}
    report = json.loads(path.read_text())
    return {x["mode"]: x["p50_ns"] for x in report["latencies"] if x["implementation"] == "generated"}


def markdown(result: dict) -> str:
    lines = ["## Profile", "",
             "Where a control step's time goes, per mode, and a simulated period's (`make profile`, "
             "`benches/profile.py`: `perf record` with DWARF call graphs over `examples/profile.rs`; shares of "
             "sampled CPU time, each generated function's libm calls included in it).", ""]
    lines += ["| share of the step | " + " | ".join(m["mode"] for m in result["steps"]) + " |",
              "|---|" + "---|" * len(result["steps"])]
    for part in result["steps"][0]["parts_percent"]:
        lines.append(f"| {part} | " + " | ".join(f"{m['parts_percent'][part]:.1f} %" for m in result["steps"]) + " |")
    lines.append("| of all these: libm (sin/cos, tanh, exp, pow, …) | "
                 + " | ".join(f"{m['libm_percent']:.1f} %" for m in result["steps"]) + " |")
    row = []
    for m in result["steps"]:
        estimate = m.get("divisions_percent_estimate")
        row.append(f"{m['divisions_per_step']}" + (f" (≈ {estimate:.1f} %)" if estimate is not None else ""))
    lines.append("| divisions per step (share, estimated) | " + " | ".join(row) + " |")
    lines += ["", f"A division costs {result['ns_per_division']:.2f} ns here (`profile divide`: independent "
              "divisions, throughput); the estimate is that times the count over the step's p50 of "
              "`latency.json`.", ""]
    ops = [f"{f}: {c['tanh']} tanh, {c['sin_cos']} sin_cos, {c['pow']} pow, {c['divisions']} divisions"
           for m in result["steps"] for f, c in m["ops"].items() if f.startswith("puma560_nav")]
    lines += ["Per call: " + "; ".join(ops) + ".", ""]
    run = result["run"]
    lines += ["| share of a simulated run of the paper's scenario | |", "|---|---|"]
    lines += [f"| {k} | {v:.1f} % |" for k, v in run["parts_percent"].items()]
    lines += [f"| of all these: libm | {run['libm_percent']:.1f} % |", ""]
    lines += ["Each row is inclusive (the code and all it calls), sampled: rows of code that call one another "
              "can overlap by a point or so, and the rest is what they leave, floored at 0.", ""]
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", type=Path, required=True, help="the release examples/profile binary")
    parser.add_argument("--target", type=Path, required=True, help="where profile.json and profile.md go")
    args = parser.parse_args()
    ns_per_division = division_cost(args.binary)
    latency = step_latency(args.target)
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        steps = [profile_step(args.binary, m, work, ns_per_division, latency.get(m)) for m in MODES]
        run = profile_run(args.binary, work)
    result = {"ns_per_division": ns_per_division, "steps": steps, "run": run}
    args.target.mkdir(parents=True, exist_ok=True)
    (args.target / "profile.json").write_text(json.dumps(result, indent=2) + "\n")
    (args.target / "profile.md").write_text(markdown(result))
    print(markdown(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
