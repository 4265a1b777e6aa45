"""Forward kinematics and geometric Jacobian of a serial arm, standard Denavit–Hartenberg convention, and
(`GeneralJoint`, `general_jacobian`) of one with general joints, URDF's convention: origin, then rotation.

Frame i follows joint i: T_i = T_{i-1} · Rz(q_i + offset) Tz(d) Tx(a) Rx(alpha) (Siciliano, Sciavicco, Villani,
Oriolo, "Robotics: Modelling, Planning and Control", Springer 2009, §2.8.2), with the base frame T_0 = I, and
the end effector is the last frame times the robot file's tool transform. The Jacobian is the geometric one of
§3.1, in the base frame, rows [v; ω].

The expressions are built element by element on 3-vectors (lists of three scalars) and 3×3 rotations (tuples
of three column vectors), where a scalar is either a CasADi `SX` or a Python `float`. Keeping every value the
robot file fixes as a plain `float` is what keeps the tapes short: CasADi folds x·0, x·1, x·(−1) and x + 0
only when the constant is an exact literal, and products of two floats never reach CasADi at all. This is
also why a twist angle of ±π/2 gets exact trigonometric values (0 and ±1 rather than cos(π/2) = 6e-17).
"""

import math

import casadi as ca

from .robot import Link, Robot

Scalar = float | ca.SX
Vec3 = list[Scalar]
# A rotation matrix stored as its three columns; column 2 of a DH frame's rotation is its joint axis z.
Rot3 = tuple[Vec3, Vec3, Vec3]

IDENTITY: Rot3 = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0])
ORIGIN: Vec3 = [0.0, 0.0, 0.0]

# Angles closer than this to a multiple of π/2 are taken as exact: robot files write ±π/2 as the nearest
# double, 1.5707963267948966, whose true cosine 6.1e-17 is rounding noise, not geometry.
_RIGHT_ANGLE_TOLERANCE = 1e-12


def exact_cos_sin(angle: float) -> tuple[float, float]:
    """Cosine and sine of a constant angle, exactly 0 or ±1 at multiples of π/2."""
    quarter_turns = round(angle / (math.pi / 2))
    if abs(angle - quarter_turns * (math.pi / 2)) <= _RIGHT_ANGLE_TOLERANCE:
        return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[quarter_turns % 4]
    return math.cos(angle), math.sin(angle)


def negate(x: Scalar) -> Scalar:
    """−x, with the sign taken into x's own operation where it can be: −(a − b) = b − a, −(k·a) = (−k)·a.

    CasADi folds a negation into the product or sum that uses it, but not into an output; this helper is for
    signs that come from the robot's geometry (a twist of −π/2, a frame turned by π), where the negated value
    is often an output itself. Rewriting sums as well could cost more than it saves, so it is not tried.
    """
    if isinstance(x, float):
        return -x
    if x.is_constant():
        return -float(x)
    if x.is_op(ca.OP_NEG):
        return x.dep(0)
    if x.is_op(ca.OP_SUB):
        return x.dep(1) - x.dep(0)
    if x.is_op(ca.OP_MUL):
        for k, other in ((x.dep(0), x.dep(1)), (x.dep(1), x.dep(0))):
            if k.is_constant():
                return -float(k) * other
    return -x


def mul(a: Scalar, b: Scalar) -> Scalar:
    """a·b, an exact 0 or ±1 factor folded here (keeping 0 a float, and a sign inside an operation)."""
    if isinstance(a, float) and isinstance(b, float):
        return a * b
    if isinstance(b, float):
        a, b = b, a
    if isinstance(a, float):
        if a == 0.0:
            return 0.0
        if a == 1.0:
            return b
        if a == -1.0:
            return negate(b)
    return a * b


def plus(a: Scalar, b: Scalar) -> Scalar:
    """a + b, with an exact 0 term left out."""
    if isinstance(a, float) and a == 0.0:
        return b
    if isinstance(b, float) and b == 0.0:
        return a
    return a + b


def minus(a: Scalar, b: Scalar) -> Scalar:
    """a − b, with an exact 0 term left out: 0 − b becomes `negate(b)`."""
    if isinstance(b, float) and b == 0.0:
        return a
    if isinstance(a, float) and a == 0.0:
        return negate(b)
    return a - b


def lincomb(terms) -> Scalar:
    """Σ k·x over (k, x) pairs, terms with an exact zero left out and subtracted terms placed last."""
    terms = [(k, x) for k, x in terms if not (isinstance(k, float) and k == 0.0)]
    terms.sort(key=lambda term: isinstance(term[0], float) and term[0] == -1.0)
    total: Scalar = 0.0
    for k, x in terms:
        total = minus(total, x) if isinstance(k, float) and k == -1.0 else plus(total, mul(k, x))
    return total


def add(u: Vec3, v: Vec3) -> Vec3:
    return [plus(a, b) for a, b in zip(u, v)]


def sub(u: Vec3, v: Vec3) -> Vec3:
    return [minus(a, b) for a, b in zip(u, v)]


def scale(k: Scalar, v: Vec3) -> Vec3:
    return [mul(k, x) for x in v]


def dot(u: Vec3, v: Vec3) -> Scalar:
    return plus(plus(mul(u[0], v[0]), mul(u[1], v[1])), mul(u[2], v[2]))


def cross(u: Vec3, v: Vec3) -> Vec3:
    return [
        minus(mul(u[1], v[2]), mul(u[2], v[1])),
        minus(mul(u[2], v[0]), mul(u[0], v[2])),
        minus(mul(u[0], v[1]), mul(u[1], v[0])),
    ]


def mat_vec(r: Rot3, v: Vec3) -> Vec3:
    """R v, with R stored by columns."""
    return add(add(scale(v[0], r[0]), scale(v[1], r[1])), scale(v[2], r[2]))


def mat_mat(r: Rot3, s: Rot3) -> Rot3:
    """R S, column by column."""
    return (mat_vec(r, s[0]), mat_vec(r, s[1]), mat_vec(r, s[2]))


def rpy_rotation(roll: float, pitch: float, yaw: float) -> Rot3:
    """Rz(yaw) Ry(pitch) Rx(roll) of constant angles, as floats."""
    cr, sr = exact_cos_sin(roll)
    cp, sp = exact_cos_sin(pitch)
    cy, sy = exact_cos_sin(yaw)
    return (
        [cy * cp, sy * cp, -sp],
        [cy * sp * sr - sy * cr, sy * sp * sr + cy * cr, cp * sr],
        [cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr],
    )


class DHJoint:
    """Link i's transform from frame i-1, R_i = Rz(θ) Rx(α) and p_i = (a cos θ, a sin θ, d), θ = q_i + offset.

    cos θ and sin θ are built once here and shared by every expression of the joint. Rotations are applied
    as two plane rotations, Rz then Rx, rather than as a 3×3 product: with α = 0 or ±π/2 the Rx step is a
    signed permutation that costs nothing, which leaves four products and two sums per rotated vector.
    """

    def __init__(self, link: Link, q: ca.SX):
        theta = q + link.offset if link.offset != 0.0 else q
        self.cos = ca.cos(theta)
        self.sin = ca.sin(theta)
        self.cos_alpha, self.sin_alpha = exact_cos_sin(link.alpha)
        self.a = link.a
        self.d = link.d

    def rotate(self, v: Vec3) -> Vec3:
        """R_i v: a vector in frame i's axes expressed in frame i-1's."""
        c, s = self.cos, self.sin
        y = lincomb([(self.cos_alpha, v[1]), (-self.sin_alpha, v[2])])
        z = lincomb([(self.sin_alpha, v[1]), (self.cos_alpha, v[2])])
        return [minus(mul(c, v[0]), mul(s, y)), plus(mul(s, v[0]), mul(c, y)), z]

    def rotate_back(self, v: Vec3) -> Vec3:
        """R_iᵀ v: a vector in frame i-1's axes expressed in frame i's."""
        c, s = self.cos, self.sin
        x, y = plus(mul(c, v[0]), mul(s, v[1])), minus(mul(c, v[1]), mul(s, v[0]))
        return [
            x,
            lincomb([(self.cos_alpha, y), (self.sin_alpha, v[2])]),
            lincomb([(self.cos_alpha, v[2]), (-self.sin_alpha, y)]),
        ]

    def axis_component(self, v: Vec3) -> Scalar:
        """z_{i-1} · R_i v: the component along joint i's axis of a vector given in frame i's axes.

        Row 2 of R_i is (0, sin α, cos α), free of θ, so this needs no trigonometric product.
        """
        return lincomb([(self.sin_alpha, v[1]), (self.cos_alpha, v[2])])

    def origin_in_link(self) -> Vec3:
        """R_iᵀ p_i = (a, d sin α, d cos α): frame i's origin seen from frame i-1's, in frame i's axes.

        Constant, unlike p_i itself: this is why the Newton–Euler recursions run in link frames.
        """
        return [self.a, self.d * self.sin_alpha, self.d * self.cos_alpha]

    def compose(self, r: Rot3, p: Vec3) -> tuple[Rot3, Vec3]:
        """The pose (R_{i-1} R_i, p_{i-1} + R_{i-1} p_i) of frame i from the pose (R_{i-1}, p_{i-1})."""
        c, s, ca_, sa = self.cos, self.sin, self.cos_alpha, self.sin_alpha
        # R_{i-1} Rz(θ) first: its column 0 also carries the a-offset, p_i = a·(R_{i-1}Rz)e_x + d·R_{i-1}e_z.
        m0 = add(scale(c, r[0]), scale(s, r[1]))
        m1 = sub(scale(c, r[1]), scale(s, r[0]))
        rotation = (
            m0,
            [lincomb([(ca_, a), (sa, b)]) for a, b in zip(m1, r[2])],
            [lincomb([(ca_, b), (-sa, a)]) for a, b in zip(m1, r[2])],
        )
        position = add(p, add(scale(self.a, m0), scale(self.d, r[2])))
        return rotation, position


class GeneralJoint:
    """A general joint, URDF's convention: frame i is frame i-1 times the fixed origin (R_o, p_o) times the
    rotation by q_i about the unit axis u, R_i = R_o Rot(u, q_i), p_i = p_o.

    Rot(u, q) = cos q 1 + sin q [u]× + (1 − cos q) u uᵀ (Rodrigues), its constant parts folded as floats, so
    an axis along x, y or z costs no more than DH's Rz. The axis passes through frame i's origin, not frame
    i-1's as in DH: the dynamics of such a robot use the `general_*` functions of `dynamics`.
    """

    def __init__(self, link: Link, q: ca.SX):
        self.cos = ca.cos(q)
        self.sin = ca.sin(q)
        u = list(link.axis)
        self.axis: Vec3 = u
        self.origin_rotation = rpy_rotation(*link.origin_rpy)
        self.origin: Vec3 = list(link.origin_xyz)
        self.axis_parent: Vec3 = mat_vec(self.origin_rotation, u)
        skew = ((0.0, u[2], -u[1]), (-u[2], 0.0, u[0]), (u[1], -u[0], 0.0))  # skew[j][r] = ([u]×)_rj
        columns = []
        for j in range(3):
            column = []
            for r in range(3):
                uu = u[r] * u[j]
                # u_r u_j + (δ_rj − u_r u_j) c + ([u]×)_rj s: the constant apart, so that zeros fold.
                constant = uu
                cos_coefficient = (1.0 if r == j else 0.0) - uu
                column.append(plus(constant, lincomb([(cos_coefficient, self.cos), (skew[j][r], self.sin)])))
            columns.append(column)
        self.rotation: Rot3 = mat_mat(self.origin_rotation, tuple(columns))

    def rotate(self, v: Vec3) -> Vec3:
        """R_i v: a vector in frame i's axes expressed in frame i-1's."""
        return mat_vec(self.rotation, v)

    def rotate_back(self, v: Vec3) -> Vec3:
        """R_iᵀ v: a vector in frame i-1's axes expressed in frame i's."""
        return [dot(column, v) for column in self.rotation]

    def compose(self, r: Rot3, p: Vec3) -> tuple[Rot3, Vec3]:
        """The pose (R_{i-1} R_i, p_{i-1} + R_{i-1} p_o) of frame i from the pose (R_{i-1}, p_{i-1})."""
        return mat_mat(r, self.rotation), add(p, mat_vec(r, self.origin))


def general_joints(robot: Robot, q: ca.SX) -> list[GeneralJoint]:
    """One `GeneralJoint` per link of a robot file written with general joints (no link in DH form)."""
    return [GeneralJoint(link, q[i]) for i, link in enumerate(robot.links)]


def general_jacobian(poses: list[tuple[Rot3, Vec3]], joints: list[GeneralJoint], p_ee: Vec3) -> list[list[Scalar]]:
    """The geometric Jacobian for general joints: column i is [a_i × (p_e − o_i); a_i], a_i = R_{0i} u_i the
    axis in the base frame and o_i the origin of frame i, which lies on it."""
    columns = []
    for (r, p), joint in zip(poses, joints):
        axis = mat_vec(r, joint.axis)
        columns.append(cross(axis, sub(p_ee, p)) + axis)
    return columns


def dh_joints(robot: Robot, q: ca.SX) -> list[DHJoint]:
    """One `DHJoint` per link, for the joint vector q (n×1 SX)."""
    return [DHJoint(link, q[i]) for i, link in enumerate(robot.links)]


def frame_poses(joints: list[DHJoint]) -> list[tuple[Rot3, Vec3]]:
    """Poses (R_0i, p_0i) of DH frames 1…n in the base frame."""
    poses = []
    pose = (IDENTITY, ORIGIN)
    for joint in joints:
        pose = joint.compose(*pose)
        poses.append(pose)
    return poses


def end_effector_pose(robot: Robot, last: tuple[Rot3, Vec3]) -> tuple[Rot3, Vec3]:
    """The end effector's pose: the last DH frame's pose times the tool transform."""
    r, p = last
    tool_rotation = rpy_rotation(*robot.tool.rpy)
    return mat_mat(r, tool_rotation), add(p, mat_vec(r, list(robot.tool.translation)))


def geometric_jacobian(poses: list[tuple[Rot3, Vec3]], p_ee: Vec3) -> list[list[Scalar]]:
    """Columns of the geometric Jacobian, rows [v; ω]: column i is [z_{i-1} × (p_e − p_{i-1}); z_{i-1}].

    Siciliano et al. §3.1, revolute joints; frame 0 is the base, z_0 = e_z at the origin.
    """
    columns = []
    for r, p in [(IDENTITY, ORIGIN)] + poses[:-1]:
        z = r[2]
        columns.append(cross(z, sub(p_ee, p)) + z)
    return columns


def pose_matrix(pose: tuple[Rot3, Vec3]) -> ca.SX:
    """The 4×4 homogeneous matrix of a pose, dense."""
    r, p = pose
    top = ca.horzcat(*(ca.vertcat(*column) for column in (*r, p)))
    return ca.densify(ca.vertcat(top, ca.SX([[0.0, 0.0, 0.0, 1.0]])))


def columns_matrix(columns: list[list[Scalar]]) -> ca.SX:
    """A dense SX matrix from its columns."""
    return ca.densify(ca.horzcat(*(ca.vertcat(*column) for column in columns)))
