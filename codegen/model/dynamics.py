"""Rigid-body dynamics of a serial arm with revolute joints: the terms of the paper's eq. (1),
B(q) q̈ + C(q, q̇) + g(q) + Jᵀ(q) F = τ.

Three algorithms, each chosen so that no term is derived from another one, and tests can check them against
each other:

- the inertia matrix B(q) by the composite-rigid-body algorithm (Walker & Orin 1982; Featherstone, "Rigid Body
  Dynamics Algorithms", Springer 2008, §6.2), built on its upper triangle and mirrored, so it is exactly
  symmetric;
- C(q, q̇)q̇ and τ(q, q̇, q̈) by the recursive Newton–Euler algorithm in link frames (Luh, Walker & Paul 1980;
  Siciliano, Sciavicco, Villani & Oriolo, "Robotics: Modelling, Planning and Control", Springer 2009, §7.5);
- g(q) from the composite bodies' first moments: the torque that holds bodies i…n against gravity about
  joint i's axis, g_i = z_{i-1} · (g₀ × Σ_{k≥i} m_k (p_Ck − p_{i-1})), the gradient of the potential energy
  (Siciliano et al. §7.1), with no velocity or acceleration terms to carry along.

Everything is expressed in link frames, where the offset of frame i from frame i-1, the centres of mass and
the link inertias are constants of the robot file: rotating with the 3×3 R_i keeps those terms numeric, which a
base-frame formulation would make symbolic. Products of constants are folded in Python before they reach
CasADi (`kinematics` explains why this matters for the op count).

With `armature = true` the motor inertia reflected through the gears, G²·Jm, adds to B's diagonal and, as
G²·Jm·q̈_i, to τ_i (the rotor's own gyroscopic coupling is neglected, as in the Robotics Toolbox).
"""

import itertools

from .kinematics import (
    ORIGIN,
    DHJoint,
    Rot3,
    Scalar,
    Vec3,
    add,
    cross,
    dot,
    lincomb,
    minus,
    mul,
    plus,
    scale,
)
from .robot import Link, Robot

# A symmetric 3×3 matrix as its six distinct entries, in the robot file's order (xx, yy, zz, xy, yz, xz).
Sym3 = tuple[Scalar, Scalar, Scalar, Scalar, Scalar, Scalar]
# Index of entry (a, b) of a 3×3 symmetric matrix in a Sym3.
_SYM = {(0, 0): 0, (1, 1): 1, (2, 2): 2, (0, 1): 3, (1, 0): 3, (1, 2): 4, (2, 1): 4, (0, 2): 5, (2, 0): 5}
# (b, d) index pairs of a Sym3, in its order.
_SYM_PAIRS = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (0, 2))


def _levi_civita(a: int, b: int, c: int) -> int:
    return (a - b) * (b - c) * (c - a) // 2


class Spin:
    """An angular velocity ω in a link frame, with the products ω_a ω_b that its quadratic terms share.

    ω × (ω × v) and ω × (I ω) are both linear in the six products ω_a ω_b, with coefficients that are
    constants when v and I are: computing the products once per link replaces the two cross products of each
    term by a few scalings.
    """

    def __init__(self, w: Vec3):
        self.products = [mul(w[b], w[d]) for b, d in _SYM_PAIRS]
        p = self.products
        # ω × (ω × v) = ω ωᵀ v − |ω|² v; the diagonal of ω ωᵀ − |ω|² 1 is −(ω_b² + ω_c²).
        self._minus_diagonal = (plus(p[1], p[2]), plus(p[0], p[2]), plus(p[0], p[1]))

    def double_cross(self, v: Vec3) -> Vec3:
        """ω × (ω × v) for a constant vector v."""
        p = self.products
        return [
            lincomb([(v[b], p[_SYM[a, b]]) for b in range(3) if b != a] + [(-v[a], self._minus_diagonal[a])])
            for a in range(3)
        ]

    def gyroscopic(self, inertia: Sym3) -> Vec3:
        """ω × (I ω) for a constant inertia I: (ω × Iω)_a = Σ ε_abc I_cd ω_b ω_d."""
        result = []
        for a in range(3):
            coefficients = [0.0] * 6
            for b, c, d in itertools.product(range(3), repeat=3):
                coefficients[_SYM[b, d]] += _levi_civita(a, b, c) * inertia[_SYM[c, d]]
            result.append(lincomb(zip(coefficients, self.products)))
        return result


def _sym_vec(m: Sym3, v: Vec3) -> Vec3:
    return [lincomb((m[_SYM[a, b]], v[b]) for b in range(3)) for a in range(3)]


def _inertia_about_origin(link: Link) -> Sym3:
    """The link's inertia about its frame's origin, I_C + m(|c|² 1 − c cᵀ) (parallel axes), as floats."""
    c, m = link.com, link.mass
    return tuple(
        link.inertia[k] + m * ((dot(c, c) if a == b else 0.0) - c[a] * c[b]) for k, (a, b) in enumerate(_SYM_PAIRS)
    )


class RotationTrig:
    """sin², sin·cos, sin 2θ and cos 2θ of a joint, for rotating symmetric matrices about its z axis."""

    def __init__(self, joint: DHJoint):
        c, s = joint.cos, joint.sin
        self.sin_sq = s * s
        self.sin_cos = s * c
        self.sin_2 = 2.0 * self.sin_cos
        self.cos_2 = 1.0 - 2.0 * self.sin_sq


def _rotate_sym_x(cos_alpha: float, sin_alpha: float, m: Sym3) -> Sym3:
    """Rx(α) M Rx(α)ᵀ for a constant angle α: a signed permutation of M's entries when α is 0 or ±π/2."""
    c, s = cos_alpha, sin_alpha
    xx, yy, zz, xy, yz, xz = m
    return (
        xx,
        lincomb([(c * c, yy), (-2.0 * c * s, yz), (s * s, zz)]),
        lincomb([(s * s, yy), (2.0 * c * s, yz), (c * c, zz)]),
        lincomb([(c, xy), (-s, xz)]),
        lincomb([(c * s, yy), (-c * s, zz), (c * c - s * s, yz)]),
        lincomb([(s, xy), (c, xz)]),
    )


def _rotate_sym_z(joint: DHJoint, trig: RotationTrig, m: Sym3) -> Sym3:
    """Rz(θ) M Rz(θ)ᵀ in double-angle form: xx' = xx − E, yy' = yy + E with E = sin²θ (xx − yy) + sin 2θ xy.

    The trace is invariant and zz is unchanged, so the upper-left block costs 9 operations, not the 30 of
    the product written out.
    """
    c, s = joint.cos, joint.sin
    xx, yy, zz, xy, yz, xz = m
    difference = minus(xx, yy)
    e = plus(mul(trig.sin_sq, difference), mul(trig.sin_2, xy))
    return (
        minus(xx, e),
        plus(yy, e),
        zz,
        plus(mul(trig.sin_cos, difference), mul(trig.cos_2, xy)),
        plus(mul(s, xz), mul(c, yz)),
        minus(mul(c, xz), mul(s, yz)),
    )


class Composite:
    """Mass, first moment h = M c and inertia I about a frame's origin of a set of rigid bodies, in its axes."""

    def __init__(self, mass: float, first_moment: Vec3, inertia: Sym3):
        self.mass = mass
        self.first_moment = first_moment
        self.inertia = inertia

    @classmethod
    def of_link(cls, link: Link) -> "Composite":
        return cls(link.mass, scale(link.mass, list(link.com)), _inertia_about_origin(link))

    def __add__(self, other: "Composite") -> "Composite":
        return Composite(
            self.mass + other.mass,
            add(self.first_moment, other.first_moment),
            tuple(plus(a, b) for a, b in zip(self.inertia, other.inertia)),
        )

    def shifted(self, r: Vec3) -> "Composite":
        """The same bodies about a new reference point, r the constant vector from it to the current one.

        h' = h + M r and I' = I + 2(h·r) 1 − (r hᵀ + h rᵀ) + M(|r|² 1 − r rᵀ): the parallel-axis theorem for
        reference points that are not the centre of mass, in terms of the first moment h.
        """
        h, m = self.first_moment, self.mass
        shift = []
        for a, b in _SYM_PAIRS:
            if a == b:
                others = [k for k in range(3) if k != a]
                shift.append(plus(lincomb([(2.0 * r[k], h[k]) for k in others]), m * sum(r[k] * r[k] for k in others)))
            else:
                shift.append(minus(lincomb([(-r[a], h[b]), (-r[b], h[a])]), m * r[a] * r[b]))
        return Composite(m, add(h, scale(m, r)), tuple(plus(i, s) for i, s in zip(self.inertia, shift)))

    def rotated_x(self, joint: DHJoint) -> "Composite":
        """The same bodies in axes rotated by Rx(α) of a joint."""
        ca_, sa = joint.cos_alpha, joint.sin_alpha
        h = self.first_moment
        return Composite(
            self.mass,
            [h[0], lincomb([(ca_, h[1]), (-sa, h[2])]), lincomb([(sa, h[1]), (ca_, h[2])])],
            _rotate_sym_x(ca_, sa, self.inertia),
        )

    def rotated_z(self, joint: DHJoint, trig: RotationTrig) -> "Composite":
        """The same bodies in axes rotated by Rz(θ) of a joint."""
        c, s = joint.cos, joint.sin
        h = self.first_moment
        return Composite(
            self.mass,
            [minus(mul(c, h[0]), mul(s, h[1])), plus(mul(s, h[0]), mul(c, h[1])), h[2]],
            _rotate_sym_z(joint, trig, self.inertia),
        )


def _subtree_composites(robot: Robot, joints: list[DHJoint]) -> list[Composite]:
    """For each joint i, the composite of bodies i…n about frame i-1's origin, in frame i-1's axes."""
    subtrees: list[Composite] = [None] * robot.nq
    child = None
    for i in reversed(range(robot.nq)):
        bodies = Composite.of_link(robot.links[i])
        if child is not None:
            bodies = bodies + child
        # About o_{i-1} in frame i's axes, then turned into frame i-1's by R_i = Rz(θ_i) Rx(α_i). Not every
        # entry is used (B_ii = I_zz does not depend on θ_i, for one); CasADi keeps only those that are.
        shifted = bodies.shifted(joints[i].origin_in_link())
        child = shifted.rotated_x(joints[i]).rotated_z(joints[i], RotationTrig(joints[i]))
        subtrees[i] = child
    return subtrees


def inertia_matrix(robot: Robot, joints: list[DHJoint]) -> list[list[Scalar]]:
    """B(q) of eq. (1) (kg·m²), by the composite-rigid-body algorithm, with armature if the file says so.

    Column i: a unit rate of joint i moves the composite of bodies i…n as one rigid body, with momentum
    (I_i z, z × h_i) about frame i-1's origin. Carried down the chain with the constant offsets of each frame,
    its moment along joint j's axis is B_ji (Featherstone §6.2, for a serial chain).
    """
    n = robot.nq
    b = [[0.0] * n for _ in range(n)]
    for i, bodies in enumerate(_subtree_composites(robot, joints)):
        h, inertia = bodies.first_moment, bodies.inertia
        moment = [inertia[_SYM[0, 2]], inertia[_SYM[1, 2]], inertia[_SYM[2, 2]]]
        # z × h, with a plain minus rather than `negate`: CasADi folds this sign into the products that use it.
        force = [-h[1], h[0], 0.0]
        b[i][i] = plus(moment[2], robot.links[i].armature if robot.armature else 0.0)
        for j in reversed(range(i)):
            # From frame j+1 (joint j+1's axes, about its origin) to frame j: shift, then read the axis row.
            moment = add(moment, cross(joints[j].origin_in_link(), force))
            b[j][i] = b[i][j] = joints[j].axis_component(moment)
            if j > 0:
                moment, force = joints[j].rotate(moment), joints[j].rotate(force)
    return b


def gravity_torque(robot: Robot, poses: list[tuple[Rot3, Vec3]], joints: list[DHJoint]) -> list[Scalar]:
    """g(q) of eq. (1) (N·m): g_i = z_{i-1} · (g₀ × h_i), h_i the first moment of bodies i…n about o_{i-1}.

    `poses` are the DH frames' base-frame poses (`kinematics.frame_poses`); gravity in frame i-1's axes is
    R_{0,i-1}ᵀ g₀, one column of R_{0,i-1} dotted with g₀ per component.
    """
    g0 = list(robot.gravity)
    # Only the x and y components of gravity in frame i-1 enter (g₀ × h)·z: R_{0,i-1}ᵀ g₀'s first two rows.
    planar = [g0[:2]] + [[dot(r[0], g0), dot(r[1], g0)] for r, _ in poses[:-1]]
    torques = []
    for (gx, gy), bodies in zip(planar, _subtree_composites(robot, joints)):
        h = bodies.first_moment
        torques.append(minus(mul(gx, h[1]), mul(gy, h[0])))
    return torques


def newton_euler(
    robot: Robot, joints: list[DHJoint], qd: list[Scalar], qdd: list[Scalar], gravity: bool
) -> list[Scalar]:
    """τ (N·m) by the recursive Newton–Euler algorithm in link frames (Siciliano et al. §7.5).

    Pass 0.0 (a float, not an SX zero) for the q̇ or q̈ entries that are zero, so whole terms fold away;
    with `gravity` the base accelerates at −g₀, the usual initial condition that carries gravity to every
    link at no extra cost. Armature torques G²·Jm·q̈_i are included when the file says so.
    """
    n = robot.nq
    # Forward recursion: each link's angular velocity ω, angular acceleration ω̇ and the linear acceleration
    # of its frame's origin, all in its own axes; then the force f and the moment μ (about the origin of
    # the previous frame) that the link's own motion needs.
    w: Vec3 = ORIGIN
    wd: Vec3 = ORIGIN
    acc: Vec3 = [0.0 - g for g in robot.gravity] if gravity else ORIGIN
    wrenches = []
    for i, (link, joint) in enumerate(zip(robot.links, joints)):
        # Joint i adds q̇_i z to the angular velocity and q̈_i z + q̇_i ω × z to its rate, ω × z = (ω_y, −ω_x, 0).
        wd = joint.rotate_back([plus(wd[0], mul(qd[i], w[1])), minus(wd[1], mul(qd[i], w[0])), plus(wd[2], qdd[i])])
        w = joint.rotate_back([w[0], w[1], plus(w[2], qd[i])])
        spin = Spin(w)
        r = joint.origin_in_link()
        # The origin's acceleration, p̈_i = R_iᵀ p̈_{i-1} + ω̇ × r + ω × (ω × r), r = o_i − o_{i-1} (constant).
        acc = add(joint.rotate_back(acc), add(cross(wd, r), spin.double_cross(r)))
        # Newton: f = m p̈_C = m p̈ + ω̇ × h + ω × (ω × h), with the first moment h = m c.
        h = scale(link.mass, list(link.com))
        force = add(scale(link.mass, acc), add(cross(wd, h), spin.double_cross(h)))
        # Euler about the centre of mass, I ω̇ + ω × (I ω), moved to the previous frame's origin by (r + c) × f;
        # the child's force and moment are added by the backward pass.
        inertia = link.inertia
        moment = add(cross(add(r, list(link.com)), force), add(_sym_vec(inertia, wd), spin.gyroscopic(inertia)))
        wrenches.append((force, moment))

    # Backward recursion: add each child's force and moment, rotated into the parent's axes; the child's force
    # acts at this frame's origin, hence r × f_child in the moment about the previous one.
    tau = [0.0] * n
    child_force: Vec3 = ORIGIN
    child_moment: Vec3 = ORIGIN
    for i in reversed(range(n)):
        force, moment = wrenches[i]
        joint = joints[i]
        force = add(force, child_force)
        moment = add(moment, add(child_moment, cross(joint.origin_in_link(), child_force)))
        # The joint torque is the moment's component along the joint axis z_{i-1}.
        tau[i] = joint.axis_component(moment)
        if robot.armature:
            tau[i] = plus(tau[i], mul(robot.links[i].armature, qdd[i]))
        if i > 0:
            child_force, child_moment = joint.rotate(force), joint.rotate(moment)
    return tau


# General joints (URDF's convention, `kinematics.GeneralJoint`): the same three algorithms written for any
# joint axis through frame i's own origin, with full 3×3 rotations. The DH functions above keep their
# Rz/Rx-specialised forms, which general joints cannot use.


def _rotate_sym(r: Rot3, m: Sym3) -> Sym3:
    """R M Rᵀ for a rotation R (by columns) and a symmetric M: (R M Rᵀ)_ab = Σ_c R_ac (M Rᵀ)_cb."""
    m_rt = [[lincomb((m[_SYM[c, d]], r[d][b]) for d in range(3)) for b in range(3)] for c in range(3)]
    return tuple(lincomb((r[c][a], m_rt[c][b]) for c in range(3)) for a, b in _SYM_PAIRS)


def _general_composites(robot: Robot, joints: list) -> list[Composite]:
    """For each joint i, the composite of bodies i…n about frame i's origin (on joint i's axis), in frame i."""
    composites: list[Composite] = [None] * robot.nq
    child = None
    for i in reversed(range(robot.nq)):
        bodies = Composite.of_link(robot.links[i])
        if child is not None:
            # The child's composite, from frame i+1's axes to frame i's, then about o_i: o_{i+1} − o_i = p_o.
            joint = joints[i + 1]
            rotated = Composite(child.mass, joint.rotate(child.first_moment), _rotate_sym(joint.rotation, child.inertia))
            bodies = bodies + rotated.shifted(joint.origin)
        composites[i] = child = bodies
    return composites


def general_inertia_matrix(robot: Robot, joints: list) -> list[list[Scalar]]:
    """B(q) of eq. (1) (kg·m²) for general joints, by the composite-rigid-body algorithm (Featherstone §6.2).

    A unit rate of joint i turns the composite of bodies i…n about the axis u_i through o_i: momentum
    (I_i u_i, u_i × h_i) about o_i, carried down the chain; its moment along joint j's axis is B_ji.
    """
    n = robot.nq
    b = [[0.0] * n for _ in range(n)]
    for i, bodies in enumerate(_general_composites(robot, joints)):
        u = joints[i].axis
        moment = _sym_vec(bodies.inertia, u)
        force = cross(u, bodies.first_moment)
        b[i][i] = plus(dot(moment, u), robot.links[i].armature if robot.armature else 0.0)
        for j in reversed(range(i)):
            child = joints[j + 1]
            force = child.rotate(force)
            moment = add(child.rotate(moment), cross(child.origin, force))
            b[j][i] = b[i][j] = dot(moment, joints[j].axis)
    return b


def general_gravity_torque(robot: Robot, poses: list[tuple[Rot3, Vec3]], joints: list) -> list[Scalar]:
    """g(q) of eq. (1) (N·m) for general joints: g_i = u_i · (g₀ × h_i), as `gravity_torque`, h_i the first
    moment of bodies i…n about o_i; u_i, h_i and gravity in frame i's axes (gravity R_{0i}ᵀ g₀, one column of
    R_{0i} dotted with g₀ per component)."""
    g0 = list(robot.gravity)
    torques = []
    for (r, _), joint, bodies in zip(poses, joints, _general_composites(robot, joints)):
        gravity = [dot(column, g0) for column in r]
        torques.append(dot(joint.axis, cross(gravity, bodies.first_moment)))
    return torques


def general_newton_euler(robot: Robot, joints: list, qd: list[Scalar], qdd: list[Scalar], gravity: bool) -> list[Scalar]:
    """τ (N·m) for general joints by the recursive Newton–Euler algorithm in link frames (Siciliano et al.
    §7.5), moments about each frame's origin, which lies on its joint's axis; as `newton_euler` otherwise."""
    n = robot.nq
    w: Vec3 = ORIGIN
    wd: Vec3 = ORIGIN
    acc: Vec3 = [0.0 - g for g in robot.gravity] if gravity else ORIGIN
    wrenches = []
    for i, (link, joint) in enumerate(zip(robot.links, joints)):
        # In frame i-1: o_i is fixed to link i-1; joint i adds q̇ u and q̈ u + q̇ ω × u, u its axis there.
        p, u = joint.origin, joint.axis_parent
        acc = joint.rotate_back(add(acc, add(cross(wd, p), cross(w, cross(w, p)))))
        wd = joint.rotate_back(add(wd, add(scale(qdd[i], u), scale(qd[i], cross(w, u)))))
        w = joint.rotate_back(add(w, scale(qd[i], u)))
        spin = Spin(w)
        h = scale(link.mass, list(link.com))
        inertia = _inertia_about_origin(link)
        force = add(scale(link.mass, acc), add(cross(wd, h), spin.double_cross(h)))
        moment = add(add(_sym_vec(inertia, wd), spin.gyroscopic(inertia)), cross(h, acc))
        wrenches.append((force, moment))

    tau = [0.0] * n
    child_force: Vec3 = ORIGIN
    child_moment: Vec3 = ORIGIN
    for i in reversed(range(n)):
        force, moment = wrenches[i]
        force = add(force, child_force)
        moment = add(moment, child_moment)
        tau[i] = dot(moment, joints[i].axis)
        if robot.armature:
            tau[i] = plus(tau[i], mul(robot.links[i].armature, qdd[i]))
        if i > 0:
            # Into frame i-1's axes, about o_{i-1}: o_i − o_{i-1} = p_o of joint i.
            joint = joints[i]
            child_force = joint.rotate(force)
            child_moment = add(joint.rotate(moment), cross(joint.origin, child_force))
    return tau
