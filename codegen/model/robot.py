"""Reading and checking a robot file (`codegen/robots/<name>.toml`).

The robot file is the single source of truth for a manipulator's parameters: this script and the Rust runtime
both read it, and no value in it is copied into code. This module reads the fields that the symbolic model
needs and checks each one, so that a mistake stops the build with one line naming the file and the field
instead of surfacing later as a wrong number in generated code. Fields the model does not use (the runtime's
velocity and torque limits, for example) are left to their own readers.
"""

import math
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

# The name prefixes every generated function and, upper-cased, every constant: it must be a Rust identifier.
_NAME = re.compile(r"[a-z][a-z0-9_]*")


class RobotFileError(ValueError):
    """A robot file that cannot be read or fails a check; the message is one line naming file and field."""


@dataclass(frozen=True)
class Link:
    """One link of a serial chain and the revolute joint that moves it, in one of two forms.

    Standard DH (`a`, `d`, `alpha`, `offset` set; the joint fields None): frame i follows joint i; its transform
    from frame i-1 is Rz(q_i + offset) Tz(d) Tx(a) Rx(alpha).
    A general joint, URDF's convention (`origin_xyz`, `origin_rpy`, `axis` set; the DH fields None): the fixed
    origin Tr(xyz) Rz(yaw) Ry(pitch) Rx(roll) from frame i-1, then the rotation by q_i about the unit `axis`
    (in the frame after the origin); frame i is the frame after that rotation.
    `com` is the centre of mass in frame i, `inertia` = (Ixx, Iyy, Izz, Ixy, Iyz, Ixz) about the centre of mass
    in frame i's axes; SI units throughout (m, rad, kg, kg·m²).
    """

    a: float | None
    d: float | None
    alpha: float | None
    offset: float | None
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]
    motor_inertia: float
    gear_ratio: float
    q_limits: tuple[float, float]
    origin_xyz: tuple[float, float, float] | None = None
    origin_rpy: tuple[float, float, float] | None = None
    axis: tuple[float, float, float] | None = None

    @property
    def is_dh(self) -> bool:
        """Whether the link is written as a DH row (every link of the PUMA-560's file is)."""
        return self.axis is None

    @property
    def armature(self) -> float:
        """The motor's rotor inertia reflected to the joint side, G²·Jm (kg·m²)."""
        return self.gear_ratio**2 * self.motor_inertia


@dataclass(frozen=True)
class Tool:
    """Pose of the end effector in the last link frame: a translation (m) and roll-pitch-yaw angles (rad)."""

    translation: tuple[float, float, float]
    rpy: tuple[float, float, float]


@dataclass(frozen=True)
class Sphere:
    """A sphere of the robot's volume for the obstacle functions (paper §III-A), fixed to one link frame.

    `link` is the frame's index, 1 … n (the base, frame 0, does not move); `center` is in that frame (m).
    """

    link: int
    center: tuple[float, float, float]
    radius: float


@dataclass(frozen=True)
class Capacities:
    """Slots of the generated navigation functions' parameter vector (`[codegen]`, docs/navigation.md).

    At least 1 each: an unused slot is masked, and the renderer refuses an empty block of the vector.
    """

    obstacles: int
    bad_regions: int
    # Points of a tracking force profile the runtime holds (fixed arrays; not part of the parameter vector).
    force_profile_points: int


@dataclass(frozen=True)
class Singularities:
    """The `[singularities]` table: the three ways det J vanishes, as geometry on the joints (docs/singularities.md).

    Joints are numbered 1 … n. a_j is joint j's unit axis and o_j "the point of joint j", the frame origin on
    that axis (a general joint's own frame; DH frame j−1), both in the base frame:
    - wrist: s_w² = ‖a_i × a_j‖² for `wrist_axes` (i, j), signed s̃_w = (a_i × a_j)·a_k, k = `wrist_sign_axis`;
    - elbow: s_e = ((o_b − o_a) × (o_c − o_b))·a_k / L for `elbow_points` (a, b, c), k = `elbow_axis`,
      L = ‖a_k × (o_b − o_a)‖ at q = 0;
    - shoulder: s_s = (a_i × a_j)·(o_p − o_i) for `shoulder_axes` (i, j), p = `shoulder_point`.
    """

    wrist_axes: tuple[int, int]
    wrist_sign_axis: int
    elbow_points: tuple[int, int, int]
    elbow_axis: int
    shoulder_axes: tuple[int, int]
    shoulder_point: int


@dataclass(frozen=True)
class Robot:
    """A serial manipulator with revolute joints, as its robot file describes it."""

    name: str
    gravity: tuple[float, float, float]
    armature: bool
    tool: Tool
    links: tuple[Link, ...]
    spheres: tuple[Sphere, ...]
    capacities: Capacities
    # None: no [singularities] table (a DH file then uses the anthropomorphic closed forms).
    singularities: Singularities | None = None

    @property
    def nq(self) -> int:
        """Number of joints."""
        return len(self.links)

    @property
    def is_dh(self) -> bool:
        """Whether every link is a DH row (the closed-form singularity factors need it)."""
        return all(link.is_dh for link in self.links)

    @property
    def navigates(self) -> bool:
        """Whether the navigation functions can be built: a `[singularities]` table, or a DH file (whose
        anthropomorphic closed forms `obstacles.check_anthropomorphic` then checks)."""
        return self.singularities is not None or self.is_dh


class _Table:
    """A TOML table being read, with the dotted path of the field names for error messages."""

    def __init__(self, file: str, table: dict, where: str = ""):
        self._file = file
        self._table = table
        self._where = where

    def error(self, key: str, message: str) -> RobotFileError:
        return RobotFileError(f"{self._file}: {self._where}{key}: {message}")

    def error_here(self, message: str) -> RobotFileError:
        """An error about the table itself (`links[2]: …`)."""
        return RobotFileError(f"{self._file}: {self._where.rstrip('.')}: {message}")

    def has(self, key: str) -> bool:
        return key in self._table

    def _get(self, key: str):
        if key not in self._table:
            raise self.error(key, "missing")
        return self._table[key]

    def _to_number(self, key: str, value) -> float:
        # TOML booleans are Python ints: refuse them explicitly rather than read `true` as 1.0.
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(key, f"expected a number, got {value!r}")
        if not math.isfinite(value):
            raise self.error(key, f"expected a finite number, got {value!r}")
        return float(value)

    def number(self, key: str, minimum: float | None = None) -> float:
        value = self._to_number(key, self._get(key))
        if minimum is not None and value < minimum:
            raise self.error(key, f"must be at least {minimum!r}, got {value!r}")
        return value

    def numbers(self, key: str, count: int) -> tuple[float, ...]:
        value = self._get(key)
        if not isinstance(value, list) or len(value) != count:
            raise self.error(key, f"expected an array of {count} numbers, got {value!r}")
        return tuple(self._to_number(key, v) for v in value)

    def integer(self, key: str, minimum: int, maximum: int | None = None) -> int:
        """A TOML integer (not a float, not a boolean) in [minimum, maximum]."""
        value = self._get(key)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"expected an integer, got {value!r}")
        if value < minimum or (maximum is not None and value > maximum):
            bounds = f"{minimum} … {maximum}" if maximum is not None else f"at least {minimum}"
            raise self.error(key, f"must be {bounds}, got {value!r}")
        return value

    def boolean(self, key: str) -> bool:
        value = self._get(key)
        if not isinstance(value, bool):
            raise self.error(key, f"expected true or false, got {value!r}")
        return value

    def string(self, key: str) -> str:
        value = self._get(key)
        if not isinstance(value, str):
            raise self.error(key, f"expected a string, got {value!r}")
        return value

    def keys(self) -> list[str]:
        return list(self._table)

    def joints(self, key: str, count: int, n: int) -> tuple[int, ...]:
        """`count` different joint numbers 1 … n (a single integer when count is 1)."""
        value = self._get(key)
        values = [value] if count == 1 else value
        what = "a joint number" if count == 1 else f"an array of {count} different joint numbers"
        if (
            not isinstance(values, list)
            or len(values) != count
            or any(isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= n for v in values)
            or len(set(values)) != count
        ):
            raise self.error(key, f"expected {what} 1 … {n}, got {value!r}")
        return tuple(values)

    def table(self, key: str) -> "_Table":
        value = self._get(key)
        if not isinstance(value, dict):
            raise self.error(key, f"expected a table ([{key}]), got {value!r}")
        return _Table(self._file, value, f"{self._where}{key}.")

    def tables(self, key: str) -> list["_Table"]:
        value = self._get(key)
        if not isinstance(value, list) or not value or not all(isinstance(v, dict) for v in value):
            raise self.error(key, f"expected one or more [[{key}]] tables")
        return [_Table(self._file, v, f"{self._where}{key}[{i}].") for i, v in enumerate(value)]


_DH_KEYS = ("a", "d", "alpha", "offset")
_JOINT_KEYS = ("origin_xyz", "origin_rpy", "axis")
# The joints of every arm surfnav runs: its runtime is written for 6 (`SerialArm<6>`, one parameter layout), and
# `make robot` refuses other chains; 7-joint arms are a later step.
JOINTS = 6
# How far from 1 the norm of a general joint's axis may be (rounding of the written digits); as src/robot.rs.
AXIS_NORM_TOLERANCE = 1e-9


def _read_joint(t: _Table) -> dict:
    """The DH or the general-joint fields of a link, exactly one form, complete (as src/robot.rs checks)."""
    dh = [k for k in _DH_KEYS if t.has(k)]
    general = [k for k in _JOINT_KEYS if t.has(k)]
    if dh and general:
        raise t.error(
            general[0],
            "a link is either DH (a, d, alpha, offset) or a general joint (origin_xyz, origin_rpy, axis), "
            f"this one also has the DH key `{dh[0]}`",
        )
    if not dh and not general:
        raise t.error_here("needs either the DH keys a, d, alpha, offset or the joint keys origin_xyz, origin_rpy, axis")
    if dh:
        for k in _DH_KEYS:
            if not t.has(k):
                raise t.error(k, "missing (a DH link needs a, d, alpha and offset)")
        return {k: t.number(k) for k in _DH_KEYS}
    for k in _JOINT_KEYS:
        if not t.has(k):
            raise t.error(k, "missing (a general joint needs origin_xyz, origin_rpy and axis)")
    axis = t.numbers("axis", 3)
    norm = math.sqrt(sum(x * x for x in axis))
    if abs(norm - 1.0) > AXIS_NORM_TOLERANCE:
        raise t.error("axis", f"must be a unit vector (norm within 1e-9 of 1), got norm {norm!r}")
    return {
        **{k: None for k in _DH_KEYS},
        "origin_xyz": t.numbers("origin_xyz", 3),
        "origin_rpy": t.numbers("origin_rpy", 3),
        "axis": axis,
    }


def _read_link(t: _Table) -> Link:
    joint = _read_joint(t)
    inertia = t.numbers("inertia", 6)
    if min(inertia[:3]) < 0.0:
        raise t.error("inertia", f"the moments Ixx, Iyy, Izz must not be negative, got {inertia[:3]!r}")
    lower, upper = t.numbers("q_limits", 2)
    if not lower < upper:
        raise t.error("q_limits", f"expected [lower, upper] with lower < upper, got {[lower, upper]!r}")
    return Link(
        **joint,
        mass=t.number("mass", minimum=0.0),
        com=t.numbers("com", 3),
        inertia=inertia,
        motor_inertia=t.number("motor_inertia", minimum=0.0),
        gear_ratio=t.number("gear_ratio"),
        q_limits=(lower, upper),
    )


def _read_sphere(t: _Table, n: int) -> Sphere:
    # Frame 0, the base, does not move: a sphere on it would be a constant factor.
    link = t.integer("link", 1, n)
    radius = t.number("radius")
    if not radius > 0.0:
        raise t.error("radius", f"must be positive, got {radius!r}")
    return Sphere(link=link, center=t.numbers("center", 3), radius=radius)


# The keys of each `[singularities]` entry (docs/singularities.md); as src/robot/singularities.rs.
_SINGULARITY_KEYS = {"wrist": ("axes", "sign_axis"), "elbow": ("points", "axis"), "shoulder": ("axes", "point")}


def _read_singularities(top: _Table, n: int) -> Singularities | None:
    """The optional `[singularities]` table: exactly wrist, elbow and shoulder, each with exactly its keys."""
    if not top.has("singularities"):
        return None
    table = top.table("singularities")
    entries = {}
    for name, keys in _SINGULARITY_KEYS.items():
        entry = table.table(name)
        for key in entry.keys():
            if key not in keys:
                raise entry.error(key, f"unknown key (expected {' and '.join(keys)})")
        entries[name] = entry
    for key in table.keys():
        if key not in _SINGULARITY_KEYS:
            raise table.error(key, "unknown key (expected wrist, elbow and shoulder)")
    wrist, elbow, shoulder = entries["wrist"], entries["elbow"], entries["shoulder"]
    table = Singularities(
        wrist_axes=wrist.joints("axes", 2, n),
        wrist_sign_axis=wrist.joints("sign_axis", 1, n)[0],
        elbow_points=elbow.joints("points", 3, n),
        elbow_axis=elbow.joints("axis", 1, n)[0],
        shoulder_axes=shoulder.joints("axes", 2, n),
        shoulder_point=shoulder.joints("point", 1, n)[0],
    )
    # Measures that vanish at every q: (a_i × a_j)·a_i = 0, and o_p − o_i = 0.
    if table.wrist_sign_axis in table.wrist_axes:
        raise wrist.error("sign_axis", f"must be another joint than axes {list(table.wrist_axes)!r}")
    if table.shoulder_point == table.shoulder_axes[0]:
        raise shoulder.error("point", f"must be another joint than axes[0] = {table.shoulder_axes[0]}")
    return table


def load_robot(path: Path, label: str | None = None) -> Robot:
    """Read and check the robot file at `path`; error messages name it `label` (default: `path`).

    Raises `RobotFileError` with a one-line message naming the file and the field at the first problem.
    """
    label = label or str(path)
    try:
        with open(path, "rb") as f:
            top = _Table(label, tomllib.load(f))
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise RobotFileError(f"{label}: {e}") from e

    name = top.string("name")
    if not _NAME.fullmatch(name):
        raise top.error("name", f"expected lowercase snake_case starting with a letter, got {name!r}")
    if name != path.stem:
        raise top.error("name", f"{name!r} differs from the file name {path.name!r}")
    tool = top.table("tool")
    links = tuple(_read_link(t) for t in top.tables("links"))
    if len(links) != JOINTS:
        raise top.error(
            "links",
            f"{len(links)} joints: surfnav runs arms of {JOINTS} revolute joints (7-joint arms are a later step)",
        )
    for i, link in enumerate(links):
        if link.is_dh != links[0].is_dh:
            forms = ("a general joint", "DH")
            raise top.error(
                f"links[{i}]",
                f"is {forms[link.is_dh]} but links[0] is {forms[links[0].is_dh]}: every link uses the same form",
            )
    codegen = top.table("codegen")
    return Robot(
        name=name,
        gravity=top.numbers("gravity", 3),
        armature=top.boolean("armature"),
        tool=Tool(translation=tool.numbers("translation", 3), rpy=tool.numbers("rpy", 3)),
        links=links,
        spheres=tuple(_read_sphere(t, len(links)) for t in top.tables("spheres")),
        capacities=Capacities(
            obstacles=codegen.integer("obstacle_capacity", 1),
            bad_regions=codegen.integer("bad_region_capacity", 1),
            force_profile_points=codegen.integer("force_profile_capacity", 2),
        ),
        singularities=_read_singularities(top, len(links)),
    )
