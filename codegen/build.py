"""Build-time code generation, step 1 of `make codegen`: robot files → CasADi functions → expression tapes.

    python3 codegen/build.py [--robots DIR] [--out-tapes DIR] [--out-c DIR]

For every robot file `<DIR>/*.toml` (default codegen/robots) this builds the functions of codegen/README.md's
table symbolically, as CasADi `SX` functions with common subexpressions eliminated, and writes

- one tape per function, `<out-tapes>/<robot>_<function>.json` (default codegen/tapes), and the index
  `<out-tapes>/index.json`, for the Rust renderer (step 2);
- CasADi's own C code of each function, `<out-c>/<robot>_<function>.c` and `.h` (default codegen/casadi_c),
  the peer that the generated Rust is benchmarked against.

The output is deterministic byte for byte and does not depend on the output folders (paths in it are relative
to the repository), so `make codegen-check` can regenerate into a temporary folder and compare. Everything is
built in memory first; the stale files of the kinds this script writes are removed only once every robot
has built.
"""

import argparse
import random
import sys
import tempfile
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from model import dynamics, kinematics
from model.robot import Robot, RobotFileError, load_robot
from model.tape import Golden, Port, count_operations, dumps, evaluate, make_function, tape_text

REPO = Path(__file__).resolve().parent.parent
GOLDEN_COUNT = 20
# Golden joint rates and accelerations: rad/s and rad/s², a range a controller can meet.
QD_RANGE = (-2.0, 2.0)
QDD_RANGE = (-5.0, 5.0)
EQ1 = "B(q)q̈ + C(q, q̇) + g(q) + Jᵀ(q)F = τ"


@dataclass(frozen=True)
class Input:
    """A function input and how golden vectors draw it: `sample(rng)` returns its flat values."""

    port: Port
    sample: Callable[[random.Random], list[float]]


@dataclass(frozen=True)
class Spec:
    """One function to generate: name, meaning, the model functions that build it, signature."""

    name: str
    doc: str
    sources: tuple[Callable, ...]
    inputs: tuple[Input, ...]
    outputs: tuple[Port, ...]


@dataclass(frozen=True)
class Generated:
    """A robot's generated files, in memory: tapes and C by file name, and its index entry."""

    tapes: dict[str, str]
    c_files: dict[str, str]
    index_entry: str


def source_of(functions: tuple[Callable, ...]) -> str:
    """'codegen/model/dynamics.py: inertia_matrix' for the model functions that build an expression."""
    by_file: dict[str, list[str]] = {}
    for f in functions:
        by_file.setdefault(f"codegen/{f.__module__.replace('.', '/')}.py", []).append(f.__qualname__)
    return "; ".join(f"{file}: {', '.join(names)}" for file, names in by_file.items())


def robot_specs(robot: Robot) -> list[Spec]:
    """The functions of codegen/README.md's table for one robot, each from the same symbolic model."""
    n = robot.nq
    q, qd, qdd = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("qdd", n)
    qd_list, qdd_list, zeros = [qd[i] for i in range(n)], [qdd[i] for i in range(n)], [0.0] * n

    joints = kinematics.dh_joints(robot, q)
    poses = kinematics.frame_poses(joints)
    ee = kinematics.end_effector_pose(robot, poses[-1])
    t_ee = kinematics.pose_matrix(ee)
    jacobian = kinematics.columns_matrix(kinematics.geometric_jacobian(poses, ee[1]))
    inertia = kinematics.columns_matrix(dynamics.inertia_matrix(robot, joints))
    coriolis = ca.vertcat(*dynamics.newton_euler(robot, joints, qd_list, zeros, gravity=False))
    gravity = ca.vertcat(*dynamics.gravity_torque(robot, poses, joints))
    tau = ca.vertcat(*dynamics.newton_euler(robot, joints, qd_list, qdd_list, gravity=True))

    limits = [link.q_limits for link in robot.links]
    q_in = Input(
        Port("q", q, f"[{n}×1] joint angles q (rad)"),
        lambda rng: [rng.uniform(lower, upper) for lower, upper in limits],
    )
    qd_in = Input(
        Port("qd", qd, f"[{n}×1] joint rates q̇ (rad/s)"), lambda rng: [rng.uniform(*QD_RANGE) for _ in range(n)]
    )
    qdd_in = Input(
        Port("qdd", qdd, f"[{n}×1] joint accelerations q̈ (rad/s²)"),
        lambda rng: [rng.uniform(*QDD_RANGE) for _ in range(n)],
    )

    pose_doc = "rotation block and translation (m) in the base frame, last row (0, 0, 0, 1), column-major"
    t_ee_out = Port("t_ee", t_ee, f"[4×4] end-effector pose: the last DH frame times the tool transform; {pose_doc}")
    j_out = Port(
        "j",
        jacobian,
        f"[6×{n}] geometric Jacobian of the end effector in the base frame, rows [v; ω]: rows 1–3 in m/rad "
        "(m/s per rad/s), rows 4–6 dimensionless; column-major",
    )
    armature = ", with the motor armature G²·Jm on its diagonal" if robot.armature else ""
    b_out = Port("b", inertia, f"[{n}×{n}] inertia matrix B(q) of eq. (1) (kg·m²){armature}; exactly symmetric")
    c_out = Port("c", coriolis, f"[{n}×1] Coriolis and centrifugal torques C(q, q̇) of eq. (1), that is C(q, q̇)q̇ (N·m)")
    g_out = Port("g", gravity, f"[{n}×1] gravity torques g(q) of eq. (1) (N·m), gravity {list(robot.gravity)} m/s²")
    frame_outs = tuple(
        Port(f"t{i + 1}", kinematics.pose_matrix(pose), f"[4×4] pose of DH frame {i + 1}: {pose_doc}")
        for i, pose in enumerate(poses)
    )

    eq1 = f"the paper's eq. (1), {EQ1}"
    return [
        Spec(
            "frames",
            "Poses of every DH frame and of the end effector in the base frame: standard Denavit–Hartenberg, "
            "T_i = T_{i-1} Rz(q_i + offset) Tz(d) Tx(a) Rx(α), end effector = T_n × tool.",
            (kinematics.frame_poses, kinematics.end_effector_pose),
            (q_in,),
            (*frame_outs, t_ee_out),
        ),
        Spec(
            "fk",
            "Forward kinematics: the end effector's pose T_n × tool in the base frame (standard DH).",
            (kinematics.frame_poses, kinematics.end_effector_pose),
            (q_in,),
            (t_ee_out,),
        ),
        Spec(
            "jacobian",
            "Geometric Jacobian J(q) of the end effector in the base frame, rows [v; ω] (ṗ = J_v q̇, ω = J_ω q̇), "
            f"the J of Jᵀ(q)F in {eq1}.",
            (kinematics.frame_poses, kinematics.end_effector_pose, kinematics.geometric_jacobian),
            (q_in,),
            (j_out,),
        ),
        Spec(
            "inertia",
            f"Inertia matrix B(q) of {eq1}{armature}: by the composite-rigid-body algorithm, independently of "
            "the Newton–Euler terms, and exactly symmetric.",
            (dynamics.inertia_matrix,),
            (q_in,),
            (b_out,),
        ),
        Spec(
            "coriolis",
            f"Coriolis and centrifugal torques C(q, q̇) of {eq1} (the vector C(q, q̇)q̇ in matrix notation), by "
            "recursive Newton–Euler with q̈ = 0 and no gravity.",
            (dynamics.newton_euler,),
            (q_in, qd_in),
            (c_out,),
        ),
        Spec(
            "gravity",
            f"Gravity torques g(q) of {eq1}, where the paper writes gr(q): for each joint, the torque that holds "
            "the bodies beyond it against gravity, from their composite first moments (equal to Newton–Euler at "
            "q̇ = q̈ = 0, computed independently of it).",
            (kinematics.frame_poses, dynamics.gravity_torque),
            (q_in,),
            (g_out,),
        ),
        Spec(
            "inverse_dynamics",
            f"Inverse dynamics τ = B(q)q̈ + C(q, q̇) + g(q): {eq1} with no external wrench (F = 0), by recursive "
            f"Newton–Euler in link frames{', armature included' if robot.armature else ''}.",
            (dynamics.newton_euler,),
            (q_in, qd_in, qdd_in),
            (Port("tau", tau, f"[{n}×1] joint torques τ (N·m)"),),
        ),
        Spec(
            "dynamics_set",
            "Everything one step of the inverse-dynamics control law τ = B(q)u + C(q, q̇) + g(q) + Jᵀ(q)F "
            f"(section V) needs: the terms B, C, g of {eq1}, the end-effector pose and its Jacobian, with common "
            "subexpressions shared across all of them.",
            (
                dynamics.inertia_matrix,
                dynamics.newton_euler,
                dynamics.gravity_torque,
                kinematics.frame_poses,
                kinematics.end_effector_pose,
                kinematics.geometric_jacobian,
            ),
            (q_in, qd_in),
            (b_out, c_out, g_out, t_ee_out, j_out),
        ),
    ]


def fnv1a64(data: bytes) -> str:
    """The 64-bit FNV-1a hash of `data`, as 16 lowercase hex digits."""
    h = 0xCBF29CE484222325
    for byte in data:
        h = ((h ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def golden_vectors(function: ca.Function, inputs: tuple[Input, ...]) -> list[Golden]:
    """`GOLDEN_COUNT` evaluations at inputs drawn from a generator seeded by the function's name.

    crc32 rather than `hash()`, which Python salts per process, so that the vectors are the same every run.
    """
    rng = random.Random(zlib.crc32(function.name().encode()))
    return [evaluate(function, [i.sample(rng) for i in inputs]) for _ in range(GOLDEN_COUNT)]


def casadi_c(function: ca.Function) -> dict[str, str]:
    """CasADi's C code of `function`: `<name>.c` and its header `<name>.h`."""
    name = function.name()
    generator = ca.CodeGenerator(f"{name}.c", {"with_header": True})
    generator.add(function)
    with tempfile.TemporaryDirectory() as folder:
        generator.generate(f"{folder}/")
        return {f"{name}{ext}": (Path(folder) / f"{name}{ext}").read_text() for ext in (".c", ".h")}


def repo_path(path: Path) -> str:
    """`path` relative to the repository, so that output does not depend on where the script runs."""
    resolved = path.resolve()
    return (resolved.relative_to(REPO) if resolved.is_relative_to(REPO) else resolved).as_posix()


def build_robot(path: Path) -> Generated:
    """Every tape and C file of one robot file, and its index entry."""
    robot = load_robot(path, repo_path(path))
    tapes, c_files, names = {}, {}, []
    for spec in robot_specs(robot):
        inputs = tuple(i.port for i in spec.inputs)
        function = make_function(f"{robot.name}_{spec.name}", inputs, spec.outputs)
        names.append(function.name())
        tapes[f"{function.name()}.json"] = tape_text(
            function,
            robot=robot.name,
            source=source_of(spec.sources),
            doc=spec.doc,
            inputs=inputs,
            outputs=spec.outputs,
            golden=golden_vectors(function, spec.inputs),
        )
        c_files.update(casadi_c(function))
        print(f"{function.name():32} {count_operations(function):6} ops")
    constant = {"name": f"{robot.name.upper()}_NQ", "value": robot.nq, "doc": "number of joints"}
    entry = [
        ("name", dumps(robot.name)),
        ("file", dumps(repo_path(path))),
        ("file_fnv1a64", dumps(fnv1a64(path.read_bytes()))),
        ("constants", _lines([dumps(constant)], 6)),
        ("functions", _lines([dumps(n) for n in names], 6)),
    ]
    return Generated(tapes, c_files, _object(entry, 4))


def _lines(items: list[str], indent: int) -> str:
    """A JSON array with one item per line, its closing bracket at `indent` spaces."""
    inner = ",\n".join(" " * (indent + 2) + item for item in items)
    return f"[\n{inner}\n{' ' * indent}]"


def _object(fields: list[tuple[str, str]], indent: int) -> str:
    """A JSON object with one key per line, in the given order, its closing brace at `indent` spaces."""
    inner = ",\n".join(f"{' ' * (indent + 2)}{dumps(key)}: {value}" for key, value in fields)
    return f"{{\n{inner}\n{' ' * indent}}}"


def replace_outputs(folder: Path, suffixes: tuple[str, ...], files: dict[str, str]) -> None:
    """Write `files` into `folder`, first removing the files with these suffixes that a past run left."""
    folder.mkdir(parents=True, exist_ok=True)
    for stale in sorted(folder.iterdir()):
        if stale.is_file() and stale.suffix in suffixes:
            stale.unlink()
    for name, text in sorted(files.items()):
        (folder / name).write_text(text, encoding="utf-8", newline="\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--robots", type=Path, default=REPO / "codegen/robots", help="folder of robot files (*.toml)")
    parser.add_argument("--out-tapes", type=Path, default=REPO / "codegen/tapes", help="folder for tapes and index")
    parser.add_argument("--out-c", type=Path, default=REPO / "codegen/casadi_c", help="folder for CasADi's C code")
    args = parser.parse_args(argv)

    robot_files = sorted(args.robots.glob("*.toml"))
    if not robot_files:
        print(f"error: no robot files (*.toml) in {args.robots}", file=sys.stderr)
        return 1
    try:
        robots = [build_robot(path) for path in robot_files]
    except RobotFileError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1

    tapes = {name: text for r in robots for name, text in r.tapes.items()}
    index = [
        ("format", dumps("surfnav-index-1")),
        ("casadi_version", dumps(ca.__version__)),
        ("robots", _lines([r.index_entry for r in robots], 2)),
    ]
    tapes["index.json"] = _object(index, 0) + "\n"
    replace_outputs(args.out_tapes, (".json",), tapes)
    replace_outputs(args.out_c, (".c", ".h"), {name: text for r in robots for name, text in r.c_files.items()})
    return 0


if __name__ == "__main__":
    sys.exit(main())
