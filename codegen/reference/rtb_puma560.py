#!/usr/bin/env python3
"""Reference values of the PUMA-560's kinematics and dynamics from the Robotics Toolbox for Python.

Writes ``tests/data/rtb_puma560.json``, which ``tests/suite/handwritten_reference.rs`` compares the hand-written
Rust kinematics and dynamics (``src/kinematics.rs``, ``src/dynamics.rs``) against. The JSON file is
committed; this script is only needed to remake it::

    python codegen/reference/rtb_puma560.py [--out tests/data/rtb_puma560.json]

Requirements: ``roboticstoolbox-python==1.5.0`` (with its ``spatialmath-python`` and ``numpy``), Python
>= 3.11 (``tomllib``). The toolbox is *not* a build dependency of this project, nor part of
``codegen/requirements.txt``: install it in a virtual environment of its own.

What is evaluated, with the toolbox's ``rtb.models.DH.Puma560()``, at ``qz`` (zeros), ``qn`` = [0, π/4, −π,
0, π/4, 0] and 10 seeded random states (q uniform inside the joint limits, q̇ uniform in [−2, 2] rad/s, q̈
uniform in [−5, 5] rad/s²; ``numpy.random.default_rng(SEED)``):

- ``fkine``: ``fkine(q).A``, 4×4 pose of the last DH frame (the model has no tool), rows as rows;
- ``jacob0``: ``jacob0(q)``, 6×6 geometric Jacobian in the base frame, rows [v; ω];
- ``inertia``: ``inertia(q)``, 6×6 B(q);
- ``coriolis_qd``: ``coriolis(q, q̇) @ q̇``, the vector C(q, q̇)·q̇;
- ``gravload``: ``gravload(q)``, g(q);
- ``rne``: ``rne(q, q̇, q̈)``, τ.

Conventions that differ, or could, between the toolbox and the robot file ``codegen/robots/puma560.toml``:

- Armature: the toolbox includes the motor armature G²·Jm in ``inertia`` and ``rne`` (as the robot file does
  with ``armature = true``).
- Friction: the toolbox's ``rne`` adds viscous and Coulomb joint friction, which the project does not model,
  so every value is taken from ``Puma560().nofriction(coulomb=True, viscous=True)``. ``inertia``,
  ``gravload`` and ``coriolis`` are the same with or without friction (they run at q̇ = 0, or strip it).
- Gravity: the toolbox's ``gravity`` is the acceleration of gravity, [0, 0, −9.81] m/s² with z up, the same
  meaning and value as the file's ``gravity``; ``gravload`` and ``rne`` return the torque that the joints must
  apply (the Newton–Euler recursion starts from a base acceleration of −gravity), which is the project's
  g(q) of eq. (1). The script checks that the two gravity vectors are equal.
- d₁: the toolbox computes 26.45 in × 0.0254 = 0.6718299999999999 m, the file writes 0.67183 m (1 ulp
  apart). The model is used as the toolbox ships it; the difference is far below the test's tolerance.

Every other kinematic and inertial parameter is compared with the robot file, and the script stops if one
differs by more than 1e-15.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import tomllib
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
ROBOT_FILE = REPO / "codegen" / "robots" / "puma560.toml"
DEFAULT_OUT = REPO / "tests" / "data" / "rtb_puma560.json"
RTB_VERSION = "1.5.0"
SEED = 560
N_RANDOM = 10


def check_model_matches_robot_file(robot, spec: dict) -> list[str]:
    """Compares the toolbox's parameters with the robot file's; returns notes on the tiny differences."""
    notes = []
    if not np.array_equal(np.asarray(robot.gravity, dtype=float), np.asarray(spec["gravity"], dtype=float)):
        raise SystemExit(f"gravity differs: toolbox {robot.gravity}, file {spec['gravity']}")
    if not np.array_equal(robot.tool.A, np.eye(4)) or not np.array_equal(robot.base.A, np.eye(4)):
        raise SystemExit("the toolbox model has a base or tool transform; the reference assumes neither")
    if len(robot.links) != len(spec["links"]):
        raise SystemExit(f"{len(robot.links)} links in the toolbox, {len(spec['links'])} in the file")
    for i, (link, row) in enumerate(zip(robot.links, spec["links"])):
        pairs = {
            "a": (link.a, row["a"]),
            "d": (link.d, row["d"]),
            "alpha": (link.alpha, row["alpha"]),
            "offset": (link.offset, row["offset"]),
            "mass": (link.m, row["mass"]),
            "motor_inertia": (link.Jm, row["motor_inertia"]),
            "gear_ratio": (link.G, row["gear_ratio"]),
        }
        pairs.update({f"com[{k}]": (link.r[k], row["com"][k]) for k in range(3)})
        inertia = link.I  # 3×3 about the COM
        for k, (r, c) in enumerate([(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)]):
            pairs[f"inertia[{k}]"] = (inertia[r, c], row["inertia"][k])
        pairs["q_limits[0]"] = (link.qlim[0], row["q_limits"][0])
        pairs["q_limits[1]"] = (link.qlim[1], row["q_limits"][1])
        for name, (toolbox, file) in pairs.items():
            toolbox, file = float(toolbox), float(file)
            if toolbox != file:
                if abs(toolbox - file) > 1e-15 * max(1.0, abs(file)):
                    raise SystemExit(f"links[{i}].{name}: toolbox {toolbox!r}, file {file!r}")
                notes.append(f"links[{i}].{name}: toolbox {toolbox!r}, file {file!r}")
    return notes


def rows(a) -> list:
    return np.asarray(a, dtype=float).tolist()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = parser.parse_args()

    import roboticstoolbox as rtb

    if rtb.__version__ != RTB_VERSION:
        raise SystemExit(f"roboticstoolbox-python {RTB_VERSION} is required, found {rtb.__version__}")

    spec = tomllib.loads(ROBOT_FILE.read_text(encoding="utf-8"))
    puma = rtb.models.DH.Puma560()
    notes = check_model_matches_robot_file(puma, spec)
    robot = puma.nofriction(coulomb=True, viscous=True)

    rng = np.random.default_rng(SEED)
    qlim = np.array([link.qlim for link in puma.links], dtype=float)

    def random_rates() -> tuple[np.ndarray, np.ndarray]:
        return rng.uniform(-2.0, 2.0, 6), rng.uniform(-5.0, 5.0, 6)

    states = []
    for label, q in [("qz", puma.qz), ("qn", np.array([0.0, math.pi / 4, -math.pi, 0.0, math.pi / 4, 0.0]))]:
        states.append((label, np.asarray(q, dtype=float), *random_rates()))
    for k in range(N_RANDOM):
        q = rng.uniform(qlim[:, 0], qlim[:, 1])
        states.append((f"random{k}", q, *random_rates()))

    out_states = []
    for label, q, qd, qdd in states:
        out_states.append(
            {
                "label": label,
                "q": rows(q),
                "qd": rows(qd),
                "qdd": rows(qdd),
                "fkine": rows(robot.fkine(q).A),
                "jacob0": rows(robot.jacob0(q)),
                "inertia": rows(robot.inertia(q)),
                "coriolis_qd": rows(robot.coriolis(q, qd) @ qd),
                "gravload": rows(robot.gravload(q)),
                "rne": rows(robot.rne(q, qd, qdd)),
            }
        )

    document = {
        "format": "surfnav-rtb-reference-1",
        "generator": "codegen/reference/rtb_puma560.py",
        "robot_file": "codegen/robots/puma560.toml",
        "roboticstoolbox_version": rtb.__version__,
        "numpy_version": np.__version__,
        "model": "roboticstoolbox.models.DH.Puma560().nofriction(coulomb=True, viscous=True)",
        "seed": SEED,
        "matrices": "row-major: a list of rows",
        "notes": notes,
        "states": out_states,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    # One vector, or one matrix row, per line.
    text = re.sub(
        r"\[\s*([-+0-9.eE,\s]+?)\s*\]",
        lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]",
        json.dumps(document, indent=1),
    )
    args.out.write_text(text + "\n", encoding="utf-8")
    print(f"wrote {args.out.relative_to(REPO) if args.out.is_relative_to(REPO) else args.out}: {len(out_states)} states")


if __name__ == "__main__":
    main()
