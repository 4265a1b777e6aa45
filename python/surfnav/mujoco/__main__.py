"""``python -m surfnav.mujoco run [SCENARIO.toml] --out DIR``: a scenario's closed loop in MuJoCo, beside the
own plant's (docs/mujoco.md); ``sweep SCENARIO.toml --n N --seed S``: the starts ``surfnav sweep`` draws, in
MuJoCo; ``report``: MUJOCO.md. As ``surfnav run``: exit status 0 for a run that completed, 1 for one that
failed (its files written all the same, ``error: the run failed: ...`` on stderr), 2 for input that could not
be used (one line, ``error: ...``, never a traceback)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .export import Options


class _Parser(argparse.ArgumentParser):
    """argparse whose usage errors are one line and exit status 2, as ``surfnav``'s."""

    def error(self, message):
        print(f"error: {message}", file=sys.stderr)
        sys.exit(2)


def _options(args) -> Options:
    return Options(contact=args.contact, friction=args.friction, links=args.links, substeps=args.substeps)


def _add_plant_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--contact", choices=("tuned", "default"), default="tuned",
                   help="the tip's contact: the own plant's spring (tuned) or MuJoCo's default soft contact")
    p.add_argument("--friction", type=float, default=None,
                   help="Coulomb μ on the surface (default: [disturbances.contact] friction, else none)")
    p.add_argument("--links", choices=("spheres", "capsules"), default="spheres",
                   help="the links' collision geoms: the robot file's spheres, or capsules joining them")
    p.add_argument("--substeps", type=int, default=None,
                   help="MuJoCo RK4 steps per control period (default: the scenario's control.substeps)")


def run_command(scenario, options: Options, out, compare: bool) -> int:
    """``run``: the MuJoCo run's report into ``out``, the own plant's beside it (``out/own-plant``) and the
    overlay figure; prints both summaries side by side."""
    from .. import _surfnav
    from .compare import table
    from .closed_loop import resolve, run

    scenario = resolve(scenario)
    result = run(scenario, options)
    out = Path(out) if out is not None else Path("out") / f"mujoco-{scenario.name}"
    result.write(out)
    info = result.mujoco
    print(f"scenario {scenario.name} in MuJoCo {info['mujoco_version']} (RK4, {info['timestep_s'] * 1e3:g} ms, "
          f"contact {options.contact}, μ = {info['friction']:g}, links as {options.links})")
    if compare:
        from .figure import overlay

        own = _surfnav.run(scenario)
        own.write_report(out / "own-plant")
        overlay(own, result.run, out / "overlay.png", title=f"{scenario.name}: own plant and MuJoCo")
        print(table(own.summary, result.summary), end="")
    else:
        print(result.run.table(), end="")
    if info["collisions_by_kind"]:
        print("collisions in MuJoCo:", ", ".join(f"{k} ({n} steps)" for k, n in info["collisions_by_kind"].items()))
    print(f"real-time factor {info['real_time_factor']:.1f}; wrote {out}")
    if result.failure is not None:
        print(f"error: the run failed: {result.failure}", file=sys.stderr)
        return 1
    return 0


def main(argv=None) -> int:
    parser = _Parser(prog="python -m surfnav.mujoco", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p_run = sub.add_parser("run", help="one scenario in MuJoCo, beside the own plant's run")
    p_run.add_argument("scenario", nargs="?", default=None, help="scenario file (default: the paper's)")
    p_run.add_argument("--out", type=Path, default=None, help="report folder (default: out/mujoco-<name>)")
    p_run.add_argument("--no-compare", action="store_true", help="skip the own plant's run and the overlay")
    _add_plant_options(p_run)
    p_sweep = sub.add_parser("sweep", help="the starts of `surfnav sweep` for (S, N), in MuJoCo")
    p_sweep.add_argument("scenario", help="scenario file")
    p_sweep.add_argument("--n", type=int, required=True, help="number of starts N")
    p_sweep.add_argument("--seed", type=int, default=1, help="the seed S")
    p_sweep.add_argument("--in-target-cell", action="store_true")
    p_sweep.add_argument("--random-targets", action="store_true")
    p_sweep.add_argument("--jobs", type=int, default=None, help="worker processes (default: one per core)")
    p_sweep.add_argument("--out", type=Path, default=None, help="report folder (default: out/mujoco-sweep-<name>)")
    _add_plant_options(p_sweep)
    p_report = sub.add_parser("report", help="MUJOCO.md: the scenarios side by side, own plant and MuJoCo")
    p_report.add_argument("--root", type=Path, default=Path("."), help="the repository (its scenarios/)")
    p_report.add_argument("--md", type=Path, default=Path("MUJOCO.md"))
    p_report.add_argument("--figures", type=Path, default=Path("docs/figures"))
    p_report.add_argument("--n", type=int, default=20, help="starts of the in-cell sweep")
    p_report.add_argument("--seed", type=int, default=1)
    p_report.add_argument("--jobs", type=int, default=None, help="worker processes (default: one per core)")
    p_report.add_argument("--only", choices=("engine",), default=None,
                          help="rewrite only this section of --md (engine: what only an engine of its own has)")
    args = parser.parse_args(argv)
    try:
        if args.command == "sweep":
            from .sweep import sweep_command

            return sweep_command(args.scenario, args.n, args.seed, args.in_target_cell, args.random_targets,
                                 _options(args), args.jobs, args.out)
        if args.command == "report":
            from .report import main as report

            if args.only == "engine":
                from .report import engine_command

                return engine_command(args.root, args.md)
            return report(args.root, args.md, args.figures, args.n, args.seed, args.jobs)
        return run_command(args.scenario, _options(args), args.out, compare=not args.no_compare)
    except (ValueError, OSError) as error:  # MujocoRunError and SurfnavError are ValueErrors
        print(f"error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
