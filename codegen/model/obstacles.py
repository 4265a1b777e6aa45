"""The factors of β: proximity of the robot to obstacles, the surface, bad regions, singularities and joint
limits (paper §III-A, §III-B, §IV-B; docs/navigation.md, "Proximity factors").

Every factor is b(u, s) = tanh(u/s): u = 0 on contact, u > 0 clear, s > 0 a scale, so that each factor is about
1 away from its obstacle and a product of many of them does not flatten φ. This
module builds the clearances u and the factors; `navigation` multiplies them into the β of each mode.

Scalars and 3-vectors are those of `kinematics` (CasADi `SX` or exact `float`, vectors as lists), so that the
robot file's constants fold before they reach CasADi.
"""

import contextlib
import math

import casadi as ca

from .kinematics import DHJoint, Scalar, Vec3, cross, dot, mat_vec, mul, plus, sub
from .params import BadRegion, Ellipsoid
from .robot import Robot

_E_Z: Vec3 = [0.0, 0.0, 1.0]
# A twist angle closer than this to a multiple of π makes two joint axes parallel (`check_anthropomorphic`).
_ANGLE_TOLERANCE = 1e-12


def reciprocal(x: ca.SX) -> ca.SX:
    """1/x, as a value that products keep: bit-identical to 1/x (halving a normal double is exact).

    CasADi rewrites every product y·(1/x) into a division y/x when it builds it, and AD then spreads such
    divisions through every derivative; a division costs about ten products at run time. A reciprocal written
    0.5/(0.5·x) is not CasADi's 1/x node, so the products that use it stay products. For values that are not
    differentiated (parameters, and the held coefficients of `navigation.BeltModel`): the derivative of a
    reciprocal is a division anyway.
    """
    return 0.5 / (0.5 * x)


def factor(u: Scalar, inverse_scale: Scalar) -> ca.SX:
    """b(u, s) = tanh(u/s), computed tanh(u·(1/s)) with 1/s = `reciprocal(s)` once per factor family."""
    return ca.tanh(u * inverse_scale)


# tanh(x) rounds to exactly 1 for x ≥ 19.1 (1 − tanh x ≈ 2e^(−2x) < 2⁻⁵⁴, half an ulp below 1); from here on a
# factor is 1 and its every derivative is 0, with a margin.
TANH_SATURATION = 20.0

_far_field_tests = True


@contextlib.contextmanager
def plain_far_factors():
    """Within it, `far_factor` is the plain tanh(u/s): for CasADi's C of the navigation functions, which
    evaluates both sides of every selection and could only lose by the test (the benchmark peer)."""
    global _far_field_tests
    _far_field_tests = False
    try:
        yield
    finally:
        _far_field_tests = True


def far_factor(u: Scalar, inverse_scale: Scalar, active: ca.SX) -> ca.SX:
    """b(u, s) = tanh(u/s) of a far-field family (obstacles, bad regions), as
    if_else(active ∧ u/s < `TANH_SATURATION`, tanh(u/s), 1).

    Beyond the saturation the factor is exactly 1 and its derivatives exactly 0, so the value is that of
    `factor`, bit for bit (up to the sign of a zero). The condition lets the renderer skip the factor's
    tanh and its share of every derivative when the part is far from the obstacle, as it is most of the time
    (`crate::guards` of the renderer). It carries the slot's `active` flag so that it is 0 in an unused
    slot, whose arithmetic the renderer skips as a whole.
    """
    x = u * inverse_scale
    if not _far_field_tests:
        return ca.tanh(x)
    near = ca.logic_and(active, x < TANH_SATURATION)
    return ca.if_else(near, ca.tanh(x), 1)


def masked(active: ca.SX, b: ca.SX) -> ca.SX:
    """1 + if_else_zero(active, b − 1): b for a used slot, exactly 1 for an unused one.

    The selection, not a product m·(b − 1), is what keeps an unused slot's numbers (zero axes, say) from leaking
    a NaN or an infinity into β; CasADi differentiates it into if_else_zero(active, ∂b), so its derivatives are
    masked alike.
    """
    return 1 + ca.if_else(active, b - 1, 0)


class EllipsoidMetric:
    """An ellipsoid (centre c, semi-axes a, rotation R) prepared once for the clearances of every robot part.

    The clearance of a sphere (centre x, radius r) is u = ‖A⁻¹Rᵀ(x − c)‖² − (1 + r/min(a))², A = diag(a): the
    Minkowski sum of the ellipsoid and the ball lies inside the ellipsoid scaled by 1 + r/min(a) (triangle
    inequality in the A⁻¹ norm), so u > 0 implies clearance, exactly for a spherical obstacle. The rows of
    A⁻¹Rᵀ (column i of R over a_i) and 1/min(a) = max(1/a_i) are shared by every sphere tested against it.
    """

    def __init__(self, ellipsoid: Ellipsoid):
        inverse_axes = [reciprocal(ellipsoid.axes[i]) for i in range(3)]
        self.center: Vec3 = [ellipsoid.center[i] for i in range(3)]
        self.rows = [[inverse_axes[i] * ellipsoid.rotation[r, i] for r in range(3)] for i in range(3)]
        # max(1/a_i) equals 1/min(a_i) exactly (rounding is monotonic) and saves a division.
        self.inverse_min_axis = ca.fmax(ca.fmax(inverse_axes[0], inverse_axes[1]), inverse_axes[2])

    def clearance(self, center: Vec3, radius: float) -> ca.SX:
        """u of a sphere of `radius` (≥ 0, a robot file constant) at `center`; radius 0 is a point."""
        d = sub(center, self.center)
        x = [dot(row, d) for row in self.rows]
        distance2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2]
        if radius == 0.0:
            return distance2 - 1
        grown = 1 + radius * self.inverse_min_axis
        return distance2 - grown * grown


def bad_region_clearance(p: Vec3, region: BadRegion) -> ca.SX:
    """u = ‖p − b_k‖²/ρ_k² − 1 of the end effector at p and the bad region's sphere (b_k, ρ_k)."""
    d = sub(p, [region.center[i] for i in range(3)])
    return dot(d, d) * reciprocal(region.radius * region.radius) - 1


def joint_limit_clearance(q: ca.SX, limits: tuple[float, float]) -> ca.SX:
    """u = (q_i − lo_i)(hi_i − q_i) (rad²): positive strictly inside the joint's range, 0 at either stop."""
    lower, upper = limits
    return (q - lower) * (upper - q)


def check_anthropomorphic(robot: Robot) -> None:
    """Refuse a robot without a `[singularities]` table that the closed-form singularity factors do not describe.

    They are those of an anthropomorphic arm with a spherical wrist (docs/singularities.md): six joints, joints
    2 and 3 parallel (α₂ = 0 or π), the wrist axes meeting at one point, the wrist centre o₄ (a₄ = a₅ = d₅ = 0).
    Any other arm needs the table.
    """
    if robot.nq != 6:
        raise ValueError(f"{robot.name}: the singularity factors need 6 joints, the robot has {robot.nq}")
    if not robot.is_dh:
        raise ValueError(
            f"{robot.name}: a general-joint robot file needs a [singularities] table (docs/singularities.md)"
        )
    links = robot.links
    if abs(math.remainder(links[1].alpha, math.pi)) > _ANGLE_TOLERANCE:
        raise ValueError(f"{robot.name}: the elbow factor needs joints 2 and 3 parallel (alpha of link 2 = 0 or π)")
    if links[3].a != 0.0 or links[4].a != 0.0 or links[4].d != 0.0:
        raise ValueError(f"{robot.name}: the wrist factors need a spherical wrist (a4 = a5 = d5 = 0)")


def _translation(joint: DHJoint) -> Vec3:
    """p_i = (a cos θ, a sin θ, d): frame i's origin in frame i−1, in frame i−1's axes."""
    return [mul(joint.a, joint.cos), mul(joint.a, joint.sin), joint.d]


def _elbow_to_wrist(joints: list[DHJoint]) -> Vec3:
    """o₄ − o₂ in frame 2's axes, p₃ + R₃p₄: a function of q₃ alone."""
    return [plus(a, b) for a, b in zip(_translation(joints[2]), joints[2].rotate(_translation(joints[3])))]


def wrist_singularity(joints: list[DHJoint]) -> ca.SX:
    """s_w² = ‖z₃ × z₅‖² = 1 − (z₃·z₅)² (§III-B): 0 when the axes of joints 4 and 6 line up (sin²q₅ for the PUMA).

    z₃·z₅ is read in frame 3's axes, where z₃ = e_z and z₅ = R₄R₅e_z depends on q₄, q₅ only.
    """
    c = joints[3].axis_component(joints[4].rotate(_E_Z))
    return 1 - c * c


def elbow_singularity(joints: list[DHJoint]) -> Scalar:
    """s_e² with s_e = ((o₂ − o₁) × (o₄ − o₂))·z₁ / L (§III-B): 0 with the arm stretched or folded.

    A triple product does not depend on the axes it is written in: in frame 2's axes o₂ − o₁ = R₂ᵀp₂ and z₁ are
    constants and o₄ − o₂ depends on q₃ alone, so s_e = k·(o₄ − o₂) with k = (z₁ × (o₂ − o₁))/L a constant
    vector. L = ‖z₁ × (o₂ − o₁)‖ = |a₂|, the distance between the parallel axes z₁ and z₂, is the `[singularities]`
    table's elbow length (docs/singularities.md); it is ‖o₂ − o₁‖ when d₂ = 0, as for the PUMA.
    """
    upper_arm = joints[1].origin_in_link()
    z1 = [0.0, joints[1].sin_alpha, joints[1].cos_alpha]
    length = abs(joints[1].a)
    if length == 0.0:
        raise ValueError("the elbow factor needs a2 ≠ 0 (joints 2 and 3 on one line), or a [singularities] table")
    k = [x / length for x in cross(z1, upper_arm)]
    s = dot(k, _elbow_to_wrist(joints))
    return s * s


def shoulder_singularity(joints: list[DHJoint]) -> Scalar:
    """s_s² with s_s = (z₀ × z₁)·(o₄ − o₀) (§III-B): 0 with the wrist centre in the plane of z₀ and z₁ through
    o₀, where joints 1–3 all move it within the arm's plane and none along z₁.

    Written in frame 1's axes, z₀ = R₁ᵀe_z and z₁ = e_z are constants and o₄ − o₀ = R₁ᵀp₁ + p₂ + R₂(o₄ − o₂)
    depends on q₂, q₃ only.
    """
    z0 = [0.0, joints[0].sin_alpha, joints[0].cos_alpha]
    k = cross(z0, _E_Z)
    wrist = [
        plus(plus(a, b), c)
        for a, b, c in zip(
            joints[0].origin_in_link(), _translation(joints[1]), joints[1].rotate(_elbow_to_wrist(joints))
        )
    ]
    s = dot(k, wrist)
    return s * s


def sphere_centers(robot: Robot, poses) -> list[Vec3]:
    """Centres of the robot file's spheres in the base frame, o_i + R_i·centre, in the file's order."""
    return [
        [plus(o, c) for o, c in zip(poses[s.link - 1][1], mat_vec(poses[s.link - 1][0], list(s.center)))]
        for s in robot.spheres
    ]
