"""Shared fixtures of the Python package's tests: the repository, the `surfnav` command line they are checked
against (SURFNAV_BIN, set by `make python-test` to the binary `cargo test --workspace` builds), and the paper's
run, made once."""

import json
import os
import subprocess
from pathlib import Path

import pytest

import surfnav

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "scenarios" / "paper.toml"
SWEEP_SHORT = ROOT / "tests" / "scenarios" / "sweep_short.toml"
INVALID = ROOT / "tests" / "scenarios" / "invalid"

# The summary's keys that measure this machine's wall time, not the run.
WALL_TIME_KEYS = ("wall_time_s", "real_time_factor")


def without_wall_time(summary):
    """`summary` (a dict) without the wall-time figures, which differ from one run to the next."""
    return {k: v for k, v in summary.items() if k not in WALL_TIME_KEYS}


@pytest.fixture(scope="session")
def cli():
    """A function that runs the `surfnav` binary with the given arguments and returns the finished process."""
    binary = os.environ.get("SURFNAV_BIN")
    if not binary:
        for profile in ("test-opt", "release", "debug"):
            candidate = ROOT / "target" / profile / "surfnav"
            if candidate.is_file():
                binary = str(candidate)
                break
    if not binary or not Path(binary).is_file():
        pytest.fail(
            "no `surfnav` binary to check against: set SURFNAV_BIN (make python-test does) or build it"
        )

    def run(*args, check=True):
        done = subprocess.run(
            [binary, *map(str, args)], capture_output=True, text=True, cwd=ROOT
        )
        if check and done.returncode != 0:
            raise AssertionError(f"surfnav {' '.join(map(str, args))} failed: {done.stderr}")
        return done

    return run


@pytest.fixture(scope="session")
def paper_run():
    """`surfnav.run()`: the paper's scenario, embedded."""
    return surfnav.run()


class CliRun:
    """What `surfnav run --out DIR` gave: the folder it wrote (summary.json, log.csv, figures) and what it
    printed."""

    def __init__(self, out, stdout):
        self.out = out
        self.stdout = stdout


@pytest.fixture(scope="session")
def cli_paper(cli, tmp_path_factory):
    """`surfnav run --out DIR` on the paper's scenario."""
    out = tmp_path_factory.mktemp("cli-paper")
    return CliRun(out, cli("run", "--out", out).stdout)


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)
