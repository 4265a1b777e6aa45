"""Write a robot file (codegen/robots/<name>.toml, general joints) from a URDF's chain between two links.

    python3 codegen/urdf_import.py URDF --base LINK --tip LINK [--side SIDE.toml] [--name NAME] [--out FILE]

(`make robot URDF=… BASE=… TIP=… [SIDE=…] [NAME=…]` runs it with the project's venv.) The URDF is parsed with
urdf_parser_py (ROS's parser, pinned in codegen/requirements.txt); this script only walks the chain:

- each revolute joint becomes one `[[links]]` entry: its origin relative to the previous movable frame
  (`origin_xyz`, `origin_rpy`), its unit `axis`, the child link's inertial moved into the link frame (`mass`,
  `com`, `inertia` = [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] about the centre of mass in the link frame's axes: URDF
  gives it in the <inertial><origin> frame, so it is rotated), and its <limit> (lower/upper → `q_limits`,
  velocity → `qd_max`, effort → `tau_max`);
- a fixed joint is merged: its origin is chained into the next joint's origin (before the first revolute
  joint: into the first joint's origin, since a robot file has no base transform) or, after the last one,
  into `[tool]`; a fixed child link's inertial is added to its movable link's (rotated, parallel-axis
  theorem); those fixed to the base never move and are left out;
- a continuous joint is taken only if the side file gives its `q_limits`; a prismatic, planar or floating
  joint is refused, and so is a chain of other than 6 movable joints (the runtime's `SerialArm<6>`).

What URDF does not carry comes from the optional side file (TOML; codegen/README.md, "From a URDF"):

    armature = false                 # add G²·Jm to B(q); default false
    gravity = [0.0, 0.0, -9.81]      # default
    [joints.<joint name>]            # every key optional
    motor_inertia = 0.0              # Jm, kg·m²; default 0
    gear_ratio = 1.0                 # G; default 1
    q_limits = [lo, hi]              # required for a continuous joint; overrides the URDF's otherwise
    qd_max = 3.0                     # overrides the URDF's velocity limit
    tau_max = 100.0                  # overrides the URDF's effort limit
    [[spheres]]                      # the robot's volume; on any link of the chain after the base
    link = "<link name>"
    center = [x, y, z]               # in that link's frame, m
    radius = 0.05
    [singularities]                  # optional: the three singularities by joint name (docs/singularities.md);
    wrist = { axes = [j, j], sign_axis = j }     # without it a general-joint robot gets no navigation functions
    elbow = { points = [j, j, j], axis = j }
    shoulder = { axes = [j, j], point = j }
    [codegen]                        # default: the PUMA-560's 4, 4, 16
    obstacle_capacity = 4
    bad_region_capacity = 4
    force_profile_capacity = 16

Without `[[spheres]]` each movable link gets one sphere of radius 0.05 m at its centre of mass (a robot file
needs at least one), and the script says so. Every error is one line naming the joint, link or key, exits 2
and writes nothing: the file is written to a temporary name, checked by codegen/model/robot.py, then renamed.
"""

import argparse
import json
import math
import os
import re
import sys
import tempfile
import tomllib
from functools import partial
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from model import navigation, singularities  # noqa: E402
from model.robot import JOINTS, RobotFileError, load_robot  # noqa: E402
from urdf_singularities import singularities_lines  # noqa: E402

# The side file's defaults (module docstring; codegen/README.md).
DEFAULT_GRAVITY = (0.0, 0.0, -9.81)
DEFAULT_SPHERE_RADIUS = 0.05
DEFAULT_CAPACITIES = {"obstacle_capacity": 4, "bad_region_capacity": 4, "force_profile_capacity": 16}
_NAME = re.compile(r"[a-z][a-z0-9_]*")
_SIDE_KEYS = {"armature", "gravity", "joints", "spheres", "codegen", "singularities"}
_SIDE_JOINT_KEYS = {"motor_inertia", "gear_ratio", "q_limits", "qd_max", "tau_max"}


class ImportError_(Exception):
    """A one-line reason the import is refused."""


def _rotation(rpy) -> np.ndarray:
    """Rz(yaw)·Ry(pitch)·Rx(roll), URDF's and the robot file's convention."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    return rz @ ry @ rx


def _transform(pose) -> np.ndarray:
    """The 4×4 transform of a URDF <origin> (None: the identity)."""
    t = np.eye(4)
    if pose is not None:
        t[:3, :3] = _rotation(pose.rpy if pose.rpy is not None else (0.0, 0.0, 0.0))
        t[:3, 3] = pose.xyz if pose.xyz is not None else (0.0, 0.0, 0.0)
    return t


def _rpy(r: np.ndarray) -> list[float]:
    """[roll, pitch, yaw] with r = Rz(yaw)·Ry(pitch)·Rx(roll); yaw = 0 at the gimbal lock (|pitch| = π/2)."""
    cos_pitch = math.hypot(r[0, 0], r[1, 0])
    pitch = math.atan2(-r[2, 0], cos_pitch)
    if cos_pitch < 1e-12:
        return [math.atan2(-r[1, 2], r[1, 1]), pitch, 0.0]
    return [math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])]


def _clean(x: float) -> float:
    """Rounding dust (|x| < 1e-15) and −0 written as 0: the file reads as the chain it describes."""
    return 0.0 if abs(x) < 1e-15 else float(x)


class _Body:
    """Mass, centre of mass and inertia about it, all in one movable link's frame, summed over URDF links."""

    def __init__(self):
        self.parts: list[tuple[float, np.ndarray, np.ndarray]] = []

    def add(self, inertial, link_frame: np.ndarray):
        """A URDF link's <inertial>, the link's frame being `link_frame` in the movable frame."""
        if inertial is None:
            return
        t = link_frame @ _transform(inertial.origin)
        i = inertial.inertia
        local = np.zeros((3, 3)) if i is None else np.array(i.to_matrix(), dtype=float)
        rotation = t[:3, :3]
        self.parts.append((float(inertial.mass or 0.0), t[:3, 3].copy(), rotation @ local @ rotation.T))

    def totals(self) -> tuple[float, list[float], list[float]]:
        """mass, com, [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] about the com (parallel-axis theorem)."""
        if not self.parts:
            return 0.0, [0.0, 0.0, 0.0], [0.0] * 6
        mass = sum(m for m, _, _ in self.parts)
        # Massless parts' centres do not matter (no parallel-axis term); one massless part keeps its own.
        com = sum(m * c for m, c, _ in self.parts) / mass if mass > 0.0 else self.parts[0][1]
        inertia = np.zeros((3, 3))
        for m, c, i in self.parts:
            d = c - com
            inertia += i + m * (d @ d * np.eye(3) - np.outer(d, d))
        order = [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2)]
        return mass, [_clean(x) for x in com], [_clean(inertia[a, b]) for a, b in order]


def _number(where: str, value, minimum: float | None = None, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ImportError_(f"{where}: expected a finite number, got {value!r}")
    if minimum is not None and value < minimum:
        raise ImportError_(f"{where}: must be at least {minimum}, got {value!r}")
    if positive and not value > 0.0:
        raise ImportError_(f"{where}: must be positive, got {value!r}")
    return float(value)


def _numbers(where: str, value, count: int) -> list[float]:
    if not isinstance(value, list) or len(value) != count:
        raise ImportError_(f"{where}: expected an array of {count} numbers, got {value!r}")
    return [_number(where, v) for v in value]


def _read_side(path: Path | None) -> dict:
    if path is None:
        return {}
    try:
        with open(path, "rb") as f:
            side = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise ImportError_(f"side file {path}: {e}") from e
    for key in side:
        if key not in _SIDE_KEYS:
            raise ImportError_(f"side file {path}: unknown key `{key}` (known: {', '.join(sorted(_SIDE_KEYS))})")
    for name, joint in side.get("joints", {}).items():
        if not isinstance(joint, dict):
            raise ImportError_(f"side file {path}: joints.{name}: expected a table [joints.{name}]")
        for key in joint:
            if key not in _SIDE_JOINT_KEYS:
                raise ImportError_(
                    f"side file {path}: joints.{name}.{key}: unknown key "
                    f"(known: {', '.join(sorted(_SIDE_JOINT_KEYS))})"
                )
    return side


def _parse_urdf(path: Path):
    from urdf_parser_py import urdf
    from urdf_parser_py.xml_reflection import core

    warnings: list[str] = []
    core.on_error = warnings.append  # the parser's warnings (unknown tags, say) are not errors here
    try:
        text = path.read_bytes()
    except OSError as e:
        raise ImportError_(f"{path}: {e}") from e
    try:
        return urdf.URDF.from_xml_string(text)
    except Exception as e:  # the parser raises assorted types (lxml's, AssertionError, ValueError)
        message = " ".join(str(e).split()) or type(e).__name__
        raise ImportError_(f"{path}: not a valid URDF: {message}") from e


def _chain(robot, base: str, tip: str) -> list:
    """The joints from `base` to `tip`, base first."""
    for role, link in (("base", base), ("tip", tip)):
        if link not in robot.link_map:
            raise ImportError_(f"{role} link {link!r} is not in the URDF")
    joints = []
    link = tip
    while link != base:
        if link not in robot.parent_map:
            raise ImportError_(f"tip link {tip!r} is not below base link {base!r} in the URDF's tree")
        joint, link = robot.parent_map[link]
        joints.append(robot.joint_map[joint])
    joints.reverse()
    return joints


def _limits(joint, side_joint: dict, where: str) -> tuple[list[float], float, float]:
    """q_limits, qd_max, tau_max of a revolute or continuous joint, the side file's first."""
    limit = joint.limit
    if "q_limits" in side_joint:
        q_limits = _numbers(f"{where}.q_limits", side_joint["q_limits"], 2)
    elif joint.type == "continuous":
        raise ImportError_(
            f"joint {joint.name!r} is continuous: give it q_limits = [lower, upper] in the side file "
            f"([joints.{joint.name}])"
        )
    elif limit is None or limit.lower is None or limit.upper is None:
        raise ImportError_(
            f"joint {joint.name!r}: revolute without <limit lower upper>; give q_limits in the side file"
        )
    else:
        q_limits = [float(limit.lower), float(limit.upper)]
    if not q_limits[0] < q_limits[1]:
        raise ImportError_(f"joint {joint.name!r}: lower limit {q_limits[0]!r} is not below upper {q_limits[1]!r}")

    def bound(key: str, attribute: str) -> float:
        if key in side_joint:
            return _number(f"{where}.{key}", side_joint[key], positive=True)
        value = getattr(limit, attribute, None) if limit is not None else None
        if value is None or not value > 0.0:
            raise ImportError_(
                f"joint {joint.name!r}: <limit {attribute}> is missing or not positive ({value!r}); "
                f"give {key} in the side file"
            )
        return float(value)

    return q_limits, bound("qd_max", "velocity"), bound("tau_max", "effort")


def build(urdf_path: Path, base: str, tip: str, side_path: Path | None, name: str) -> str:
    """The robot file's text, or ImportError_."""
    robot = _parse_urdf(urdf_path)
    side = _read_side(side_path)
    side_label = f"side file {side_path}"
    side_joints = side.get("joints", {})
    chain = _chain(robot, base, tip)
    chain_names = {j.name for j in chain}
    for joint_name in side_joints:
        if joint_name not in chain_names:
            raise ImportError_(f"{side_label}: joints.{joint_name}: no such joint between {base!r} and {tip!r}")

    links: list[dict] = []
    bodies: list[_Body] = []
    # Frame of every URDF link after the base in its movable link's frame: (movable index 1 … n, 4×4).
    frames: dict[str, tuple[int, np.ndarray]] = {}
    current = np.eye(4)  # the current URDF link's frame in the current movable frame (the base: index 0)
    dropped: list[str] = []

    def attach(link_name: str, frame: np.ndarray, next_joint: str | None):
        """A link of the chain and, through fixed joints, every link off the chain rigidly fixed to it."""
        frames[link_name] = (len(links), frame.copy())
        for joint_name, child_name in robot.child_map.get(link_name, []):
            if joint_name == next_joint:
                continue
            joint = robot.joint_map[joint_name]
            if joint.type != "fixed":
                dropped.append(f"{joint_name} ({joint.type})")
                continue
            child_frame = frame @ _transform(joint.origin)
            if links:
                bodies[-1].add(robot.link_map[child_name].inertial, child_frame)
            attach(child_name, child_frame, None)

    next_names = [j.name for j in chain[1:]] + [None]
    attach(base, current, chain[0].name if chain else None)
    for joint, next_joint in zip(chain, next_names):
        origin = _transform(joint.origin)
        child = robot.link_map[joint.child]
        if joint.type == "fixed":
            current = current @ origin
            if links:
                bodies[-1].add(child.inertial, current)
            attach(child.name, current, next_joint)
            continue
        if joint.type not in ("revolute", "continuous"):
            raise ImportError_(
                f"joint {joint.name!r} is {joint.type}: only revolute joints (and continuous ones with limits "
                "in the side file) are supported; fixed joints are merged"
            )
        if joint.mimic is not None:
            raise ImportError_(f"joint {joint.name!r} mimics {joint.mimic.joint!r}: mimic joints are not supported")
        where = f"{side_label}: joints.{joint.name}"
        side_joint = side_joints.get(joint.name, {})
        axis = np.array(joint.axis if joint.axis is not None else (1.0, 0.0, 0.0), dtype=float)
        norm = float(np.linalg.norm(axis))
        if not norm > 1e-9 or not math.isfinite(norm):
            raise ImportError_(f"joint {joint.name!r}: axis {list(axis)!r} has no direction")
        # URDF's axis is normalised by its readers; the robot file wants it unit within 1e-9.
        axis = axis / norm
        joint_origin = current @ origin
        q_limits, qd_max, tau_max = _limits(joint, side_joint, where)
        links.append(
            {
                "joint": joint.name,
                "child": child.name,
                "origin_xyz": [_clean(x) for x in joint_origin[:3, 3]],
                "origin_rpy": [_clean(x) for x in _rpy(joint_origin[:3, :3])],
                "axis": [_clean(x) for x in axis],
                "motor_inertia": _number(f"{where}.motor_inertia", side_joint.get("motor_inertia", 0.0), minimum=0.0),
                "gear_ratio": _number(f"{where}.gear_ratio", side_joint.get("gear_ratio", 1.0)),
                "q_limits": q_limits,
                "qd_max": qd_max,
                "tau_max": tau_max,
            }
        )
        bodies.append(_Body())
        current = np.eye(4)
        bodies[-1].add(child.inertial, current)
        attach(child.name, current, next_joint)
    if len(links) != JOINTS:
        raise ImportError_(
            f"the chain {base!r} → {tip!r} has {len(links)} revolute joints: surfnav runs arms of {JOINTS} "
            "(7-joint arms are a later step)"
        )
    for link, body in zip(links, bodies):
        link["mass"], link["com"], link["inertia"] = body.totals()

    notes = []
    if dropped:
        notes.append(
            "left out the branches off the chain behind the movable joints " + ", ".join(dropped)
            + " (their links' masses are not in the model)"
        )
    spheres = []
    side_spheres = side.get("spheres", [])
    if not isinstance(side_spheres, list):
        raise ImportError_(f"{side_label}: spheres: expected [[spheres]] tables")
    for k, s in enumerate(side_spheres):
        at = f"{side_label}: spheres[{k}]"
        if not isinstance(s, dict) or set(s) != {"link", "center", "radius"}:
            raise ImportError_(f"{at}: expected exactly the keys link, center, radius")
        if s["link"] not in frames:
            raise ImportError_(
                f"{at}.link: {s['link']!r} is not a link after the base of the chain {base!r} … {tip!r}"
            )
        index, frame = frames[s["link"]]
        if index == 0:
            raise ImportError_(f"{at}.link: {s['link']!r} is fixed to the base: a sphere there never moves")
        center = frame[:3, :3] @ np.array(_numbers(f"{at}.center", s["center"], 3)) + frame[:3, 3]
        radius = _number(f"{at}.radius", s["radius"], positive=True)
        spheres.append((index, [_clean(x) for x in center], radius))
    if not spheres:
        spheres = [(i, link["com"], DEFAULT_SPHERE_RADIUS) for i, link in enumerate(links, start=1)]
        notes.append(
            f"no [[spheres]] in the side file: one of radius {DEFAULT_SPHERE_RADIUS} m at each link's centre of mass"
        )

    armature = side.get("armature", False)
    if not isinstance(armature, bool):
        raise ImportError_(f"{side_label}: armature: expected true or false, got {armature!r}")
    gravity = _numbers(f"{side_label}: gravity", side.get("gravity", list(DEFAULT_GRAVITY)), 3)
    codegen = dict(DEFAULT_CAPACITIES)
    for key, value in side.get("codegen", {}).items():
        if key not in DEFAULT_CAPACITIES:
            raise ImportError_(f"{side_label}: codegen.{key}: unknown key")
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ImportError_(f"{side_label}: codegen.{key}: expected a positive integer, got {value!r}")
        codegen[key] = value
    tool_xyz = [_clean(x) for x in current[:3, 3]]
    tool_rpy = [_clean(x) for x in _rpy(current[:3, :3])]

    def v(xs) -> str:
        return "[" + ", ".join(repr(float(x)) for x in xs) + "]"

    side_text = str(side_path) if side_path is not None else "none (defaults)"
    out = [
        f"# Imported from {urdf_path.name} by codegen/urdf_import.py: chain {base!r} → {tip!r},",
        f"# side file {side_text}.",
        "# General joints (codegen/README.md): link i's frame is URDF link `child` of joint i; fixed joints are",
        "# merged into the next joint's origin, into their movable link's inertial, or into [tool].",
        *[f"# note: {n}" for n in notes],
        "",
        f"name = {json.dumps(name)}",
        f"description = {json.dumps(f'{robot.name} from URDF ({base} → {tip})', ensure_ascii=False)}",
        "",
        f"gravity = {v(gravity)}",
        f"armature = {'true' if armature else 'false'}",
        "",
        "[tool]",
        f"translation = {v(tool_xyz)}",
        f"rpy = {v(tool_rpy)}",
    ]
    for link in links:
        out += [
            "",
            f"[[links]]  # joint {link['joint']!r} → link {link['child']!r}",
            f"origin_xyz = {v(link['origin_xyz'])}",
            f"origin_rpy = {v(link['origin_rpy'])}",
            f"axis = {v(link['axis'])}",
            f"mass = {link['mass']!r}",
            f"com = {v(link['com'])}",
            f"inertia = {v(link['inertia'])}",
            f"motor_inertia = {link['motor_inertia']!r}",
            f"gear_ratio = {link['gear_ratio']!r}",
            f"q_limits = {v(link['q_limits'])}",
            f"qd_max = {link['qd_max']!r}",
            f"tau_max = {link['tau_max']!r}",
        ]
    for index, center, radius in spheres:
        out += ["", "[[spheres]]", f"link = {index}", f"center = {v(center)}", f"radius = {radius!r}"]
    out += ["", "[codegen]", *[f"{k} = {codegen[k]}" for k in DEFAULT_CAPACITIES]]
    numbers = {link["joint"]: i for i, link in enumerate(links, start=1)}
    out += [*singularities_lines(side.get("singularities"), numbers, f"{side_label}: singularities", ImportError_), ""]
    for n in notes:
        print(f"urdf_import: note: {n}", file=sys.stderr)
    return "\n".join(out)


def check_buildable(robot) -> None:
    """The checks of `make codegen` that need no golden vectors, so that a file it would refuse is not written:
    the elbow measure's length L of a `[singularities]` table (codegen/model/singularities.py)."""
    if robot.singularities is not None:
        singularities.elbow_length(robot, partial(navigation.link_poses, robot))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("urdf", type=Path, help="the URDF file")
    parser.add_argument("--base", required=True, help="the link the chain starts from (fixed to the world)")
    parser.add_argument("--tip", required=True, help="the link the chain ends at (the end effector)")
    parser.add_argument("--side", type=Path, help="side file (TOML): armature, spheres, limits of continuous joints")
    parser.add_argument(
        "--name", help="robot name (lowercase snake_case); default: the --out file's stem, else the URDF's name"
    )
    parser.add_argument("--out", type=Path, help="output robot file; default: codegen/robots/NAME.toml")
    args = parser.parse_args(argv)
    try:
        name = args.name or (args.out.stem if args.out is not None else None)
        if name is None:
            # The URDF's robot name, made a robot-file name: lower case, anything else than [a-z0-9_] → _.
            name = re.sub(r"[^a-z0-9_]", "_", (_parse_urdf(args.urdf).name or "").lower())
        if not _NAME.fullmatch(name):
            raise ImportError_(f"name {name!r}: expected lowercase snake_case starting with a letter")
        out = args.out or Path(__file__).resolve().parent / "robots" / f"{name}.toml"
        if out.suffix != ".toml" or out.stem != name:
            raise ImportError_(f"--out {out}: a robot file is named NAME.toml with NAME = {name!r}")
        text = build(args.urdf, args.base, args.tip, args.side, name)
        out.parent.mkdir(parents=True, exist_ok=True)
        # Written and checked under a temporary folder beside the output, then renamed: nothing on failure.
        with tempfile.TemporaryDirectory(dir=out.parent, prefix=f".{name}.") as tmp:
            staged = Path(tmp) / out.name
            staged.write_text(text, encoding="utf-8")
            try:
                robot = load_robot(staged, label=str(out))
            except RobotFileError as e:
                raise ImportError_(f"the written robot file is refused: {e}") from e
            try:
                check_buildable(robot)
            except RobotFileError as e:
                raise ImportError_(f"side file {args.side}: {e}") from e
            os.replace(staged, out)
    except ImportError_ as e:
        print(f"urdf_import: error: {e}", file=sys.stderr)
        return 2
    print(f"urdf_import: wrote {out} ({text.count('[[links]]')} joints)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
