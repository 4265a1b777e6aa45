"""The singularity measures of a `[singularities]` table, for any serial arm (docs/singularities.md).

Each is geometry on the joints, in the base frame: a_j is joint j's unit axis and o_j the point of joint j, the
frame origin on that axis (DH: z_{j−1} and o_{j−1}; a general joint: R_{0j}·axis and o_j). Then

    s̃_w = (a_i × a_j)·a_k,  s_w² = ‖a_i × a_j‖²      wrist: axes i, j line up (sign axis k)
    s_e = ((o_b − o_a) × (o_c − o_b))·a_k / L          elbow: points a, b, c collinear seen along a_k
    s_s = (a_i × a_j)·(o_p − o_i)                      shoulder: point p in the plane of axes i, j through o_i

with L = ‖a_k × (o_b − o_a)‖ at q = 0, a constant that makes s_e a length. Scalars and vectors are those of
`kinematics` (floats fold before they reach CasADi).
"""

from dataclasses import dataclass

import casadi as ca

from .kinematics import IDENTITY, ORIGIN, Rot3, Scalar, Vec3, cross, dot, mat_vec, mul, sub
from .robot import Robot, RobotFileError, Singularities

# An elbow length L below this (m) means o_a and o_b lie on a_k's line: s_e would divide by 0.
_MIN_LENGTH = 1e-9


@dataclass(frozen=True)
class Measures:
    """Signed s̃_w, s_e, s_s (the singularity cell's signs) and the squares the factors of β take."""

    wrist: Scalar
    wrist_squared: Scalar
    elbow: Scalar
    shoulder: Scalar

    @property
    def squared(self) -> tuple[Scalar, Scalar, Scalar]:
        """(s_w², s_e², s_s²), the arguments of the wrist, elbow and shoulder factors."""
        return self.wrist_squared, mul(self.elbow, self.elbow), mul(self.shoulder, self.shoulder)


def joint_lines(robot: Robot, poses: list[tuple[Rot3, Vec3]]) -> list[tuple[Vec3, Vec3]]:
    """(a_j, o_j) of joints 1 … n from the link frames' poses 1 … n (`kinematics.frame_poses`)."""
    if robot.is_dh:
        return [(r[2], p) for r, p in [(IDENTITY, ORIGIN)] + poses[:-1]]
    return [(mat_vec(r, list(link.axis)), p) for (r, p), link in zip(poses, robot.links)]


def _triple(table: Singularities, lines: list[tuple[Vec3, Vec3]]) -> tuple[Vec3, Vec3, Vec3]:
    """o_b − o_a, o_c − o_b and a_k of the elbow."""
    a, b, c = (lines[j - 1][1] for j in table.elbow_points)
    return sub(b, a), sub(c, b), lines[table.elbow_axis - 1][0]


def elbow_length(robot: Robot, poses_at) -> float:
    """L = ‖a_k × (o_b − o_a)‖ at q = 0 (m); `poses_at(q)` gives the link poses for an SX q.

    A one-line error naming the key if it is 0 (o_a and o_b on a_k's line): s_e would not be defined.
    """
    table = robot.singularities
    q = ca.SX.sym("q", robot.nq)
    upper, _, axis = _triple(table, joint_lines(robot, poses_at(q)))
    w = cross(axis, upper)
    length = float(ca.Function("elbow_length", [q], [ca.sqrt(ca.SX(dot(w, w)))])(ca.DM.zeros(robot.nq)))
    if not length > _MIN_LENGTH:
        a, b = table.elbow_points[:2]
        raise RobotFileError(
            f"{robot.name}: singularities.elbow: the points of joints {a} and {b} lie on joint "
            f"{table.elbow_axis}'s axis (L = {length!r} m), so the elbow measure is not defined"
        )
    return length


def measures(robot: Robot, poses: list[tuple[Rot3, Vec3]], length: float) -> Measures:
    """s̃_w, s_w², s_e and s_s of `robot.singularities` at the link poses (module docstring)."""
    table = robot.singularities
    lines = joint_lines(robot, poses)
    axis = [lines[j - 1][0] for j in range(1, robot.nq + 1)]
    point = [lines[j - 1][1] for j in range(1, robot.nq + 1)]
    i, j = table.wrist_axes
    w = cross(axis[i - 1], axis[j - 1])
    upper, fore, elbow_axis = _triple(table, lines)
    i, j = table.shoulder_axes
    plane = cross(axis[i - 1], axis[j - 1])
    return Measures(
        wrist=dot(w, axis[table.wrist_sign_axis - 1]),
        wrist_squared=dot(w, w),
        elbow=mul(dot(cross(upper, fore), elbow_axis), 1.0 / length),
        shoulder=dot(plane, sub(point[table.shoulder_point - 1], point[i - 1])),
    )
