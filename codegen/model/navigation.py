"""The navigation functions of the three modes, their gradients, vector fields and the derivatives the control
laws need (paper §III-C, §IV-B, §V; docs/navigation.md is the contract for every formula here).

    φ = γ / (γ^κ + β)^(1/κ)                               eq. (4), eq. (9)
    ∇φ = (γ^κ + β)^(−1/κ − 1) · (β∇γ − (γ/κ)∇β)           the κ-th powers cancel

φ is never differentiated as written: ∇φ is assembled from ∇γ and ∇β in the factored form, which stays finite
and accurate for large κ and at the target (γ = 0, where γ^κ = pow(0, κ) = 0). The two gradients come from one
reverse sweep, ∇(w_γ·γ + w_β·β) with the weights held constant and then set to w_γ = β, w_β = −γ/κ: linearity
makes it exactly w_γ∇γ + w_β∇β, and the kinematic chain is swept once instead of twice.

The derivatives of the fields that the laws (8) and (10) need are directional derivatives (forward mode,
`casadi.jtimes`), far cheaper than the Hessian; the Hessian itself (`casadi.jacobian` of ∇φ) is for the
saddle-point set P₁ of §V-B only. Wherever φ depends on the belt distance h (modes B and tracking), CasADi
differentiates `BeltModel`'s stand-in, which carries h's closed-form gradient and Hessian, rather than h's
unrolled Newton iteration.
"""

from dataclasses import dataclass
from functools import partial

import casadi as ca

from . import obstacles, singularities, surface
from .kinematics import Rot3, Vec3, dh_joints, end_effector_pose, frame_poses, general_joints, sub
from .obstacles import EllipsoidMetric, factor, far_factor, masked, reciprocal
from .params import Params
from .robot import Robot


@dataclass(frozen=True)
class Arm:
    """The kinematic quantities the factors and the γ's are built on, each built once per function."""

    q: ca.SX
    p: Vec3
    rotation: Rot3
    sphere_centers: list[Vec3]
    singular: tuple[ca.SX, ca.SX, ca.SX]


def arm(robot: Robot, q: ca.SX) -> Arm:
    """End-effector pose, robot-sphere centres and the squared singularity measures (s_w², s_e², s_s²) at q.

    With a `[singularities]` table the measures are its definitions (`singularities`, any robot); a DH file
    without one gets the anthropomorphic closed forms of `obstacles`, computed in link frames.
    """
    if robot.singularities is None:
        obstacles.check_anthropomorphic(robot)
        joints = dh_joints(robot, q)
        poses = frame_poses(joints)
        singular = (
            obstacles.wrist_singularity(joints),
            obstacles.elbow_singularity(joints),
            obstacles.shoulder_singularity(joints),
        )
    else:
        poses = link_poses(robot, q)
        length = singularities.elbow_length(robot, partial(link_poses, robot))
        singular = singularities.measures(robot, poses, length).squared
    rotation, p = end_effector_pose(robot, poses[-1])
    return Arm(q, p, rotation, obstacles.sphere_centers(robot, poses), singular)


def link_poses(robot: Robot, q: ca.SX):
    """Poses of link frames 1 … n in the base frame, DH or general joints."""
    joints = dh_joints(robot, q) if robot.is_dh else general_joints(robot, q)
    return frame_poses(joints)


@dataclass(frozen=True)
class Factors:
    """Each family's product of factors (docs/navigation.md, "Proximity factors" and "Workspace functions")."""

    obstacles: ca.SX
    surface: ca.SX
    bad_regions: ca.SX
    singular: ca.SX
    joint_limits: ca.SX

    @property
    def common(self) -> ca.SX:
        """β_O · β_s · β_J, the part of β that every mode shares (β_O = obstacles · surface · bad regions)."""
        return self.obstacles * self.surface * self.bad_regions * self.singular * self.joint_limits


def factors(robot: Robot, a: Arm, params: Params) -> Factors:
    """The products of §III-A (obstacles, surface), §IV-B (bad regions), §III-B (singularities) and joint limits.

    Order, which the hand-written Rust follows so that both round alike:
    - obstacles: slot k = 0, 1, …, each slot the product over the robot's spheres in file order then the end
      effector (a point), masked once per slot;
    - surface: the robot's spheres in file order (the end effector is exempt: it must touch the surface);
    - bad regions: slot k = 0, 1, …, each masked;
    - singularities: wrist · elbow · shoulder;
    - joint limits: joint 1 … n.
    """
    inverse = {
        name: reciprocal(params.get(f"scale_{name}")) for name in ("obstacle", "surface", "bad_region", "joint_limit")
    }
    parts = [(center, s.radius) for center, s in zip(a.sphere_centers, robot.spheres)] + [(a.p, 0.0)]

    obstacle_product = 1
    for obstacle in params.obstacles:
        metric = EllipsoidMetric(obstacle.ellipsoid)
        slot = 1
        for center, radius in parts:
            slot = slot * far_factor(metric.clearance(center, radius), inverse["obstacle"], obstacle.active)
        obstacle_product = obstacle_product * masked(obstacle.active, slot)

    metric = EllipsoidMetric(params.surface)
    surface_product = 1
    for center, radius in parts[:-1]:
        surface_product = surface_product * factor(metric.clearance(center, radius), inverse["surface"])

    bad_product = 1
    for region in params.bad_regions:
        bad = far_factor(obstacles.bad_region_clearance(a.p, region), inverse["bad_region"], region.active)
        bad_product = bad_product * masked(region.active, bad)

    singular = 1
    for value, name in zip(a.singular, ("wrist", "elbow", "shoulder")):
        singular = singular * factor(value, reciprocal(params.get(f"scale_{name}")))

    joint_product = 1
    for i, link in enumerate(robot.links):
        joint_product = joint_product * factor(
            obstacles.joint_limit_clearance(a.q[i], link.q_limits), inverse["joint_limit"]
        )

    return Factors(
        ca.SX(obstacle_product), ca.SX(surface_product), ca.SX(bad_product), ca.SX(singular), ca.SX(joint_product)
    )


def belt_distance(a: Arm, params: Params) -> ca.SX:
    """h(p) of §IV-B at the end effector: 0 on β, δ on g′, 2δ on γ (`surface.h`)."""
    s = params.surface
    return surface.h(ca.vertcat(*a.p), s.center, s.axes, s.rotation, params.get("delta"), params.get("eps_perp"))


def _foot_parameter(d: ca.SX) -> ca.SX:
    """The Newton iterate t of `surface.signed_distance`, whose result is d = t·√(…)."""
    if not (d.is_op(ca.OP_MUL) and d.dep(1).is_op(ca.OP_SQRT)):
        raise ValueError("surface.signed_distance no longer returns t·sqrt(...): update navigation._foot_parameter")
    return d.dep(0)


class BeltModel:
    """h at the end effector, for modes B and tracking: its value, and a stand-in to differentiate.

    CasADi would differentiate h through its unrolled Newton iteration, at several times the cost of h itself
    in every derivative. Its derivatives are known in closed form instead (§IV-B): in the ellipsoid's local
    coordinates x, with the foot-point parameter t, q_i = t + a_i², v = x/q (the foot point is y = a²v and
    x − y = t·v),

        ∇_x h = n = v/‖v‖ (the unit normal at the foot point),
        ∇²_x h = P (D⁻¹ + (t/W) u uᵀ) P / ‖v‖,   P = I − n nᵀ, D = diag(q), u = v/q, W = Σ a_i² v_i²/q_i,

    the second from the implicit derivative of the foot-point equation (n is in its null space). At the
    converged iterate they are the derivatives of the Newton h to rounding (10⁻¹⁵ for ∇h, 10⁻¹³ relative for
    ∇²h over the paper's belt). The stand-in is the quadratic with those coefficients about the current point
    p₀, h̃(p) = h₀ + n_bᵀ(p − p₀) + ½(p − p₀)ᵀR ∇²_x h Rᵀ(p − p₀) (n_b = R n), with h₀, p₀ and every
    coefficient held as a symbol: it has h's value, gradient and Hessian at p = p₀, so every derivative of φ up
    to the second (∇φ, (∂f/∂q)q̇, ∇²φ) is exact when the symbols are set to their values after differentiation
    (`resolve`), and p − p₀ then folds to 0. ‖v‖ carries `surface.CENTRE_REGULARISER`, as h does, so that the
    centre gives finite numbers.
    """

    def __init__(self, a: Arm, params: Params):
        s = params.surface
        p = ca.vertcat(*a.p)
        self.value = belt_distance(a, params)
        t = _foot_parameter(surface.signed_distance(p, s.center, s.axes, s.rotation))
        x = surface.to_local(p, s.center, s.rotation)
        # The same expressions as in surface.signed_distance, merged with them by CSE.
        a2 = [s.axes[i] * s.axes[i] for i in range(3)]
        v = [x[i] / (t + a2[i]) for i in range(3)]
        v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
        inverse_norm = reciprocal(ca.sqrt(v2 + surface.CENTRE_REGULARISER))
        inverse_q = [reciprocal(t + a2[i]) for i in range(3)]
        normal = [v[i] * inverse_norm for i in range(3)]
        u = [v[i] * inverse_q[i] for i in range(3)]
        weight = a2[0] * v[0] * u[0] + a2[1] * v[1] * u[1] + a2[2] * v[2] * u[2]
        actual = {
            "h0": self.value,
            "p0": p,
            "normal_base": ca.mtimes(s.rotation, ca.vertcat(*normal)),
            "normal": ca.vertcat(*normal),
            "inverse_q": ca.vertcat(*inverse_q),
            "u": ca.vertcat(*u),
            "half_inverse_norm": 0.5 * inverse_norm,
            "t_over_w": t / weight,
        }
        symbols = {name: ca.SX.sym(name, value.shape[0]) for name, value in actual.items()}
        self._symbols = ca.vertcat(*symbols.values())
        self._values = ca.vertcat(*actual.values())

        e = p - symbols["p0"]
        w = ca.mtimes(s.rotation.T, e)
        n = symbols["normal"]
        z = w - n * ca.dot(n, w)
        quadratic = ca.dot(z * z, symbols["inverse_q"]) + symbols["t_over_w"] * ca.dot(symbols["u"], z) ** 2
        self.model = symbols["h0"] + ca.dot(symbols["normal_base"], e) + symbols["half_inverse_norm"] * quadratic

    def resolve(self, expressions: list[ca.SX]) -> list[ca.SX]:
        """The expressions with every held symbol set to its value: call once, after all differentiation."""
        return ca.substitute(expressions, [self._symbols], [self._values])


def beta_0(a: Arm, params: Params) -> ca.SX:
    """β₀ = (r₀² − ‖p − p₀‖²)/r₀² = 1 − ‖p − p₀‖²/r₀² (§III-C): the spherical workspace of mode Φ, 1 at its
    centre, 0 on its boundary."""
    d = sub(a.p, [params.get("workspace_center")[i] for i in range(3)])
    r = params.get("workspace_radius")
    return 1 - (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * reciprocal(r * r)


def beta_perp(h: ca.SX, params: Params) -> ca.SX:
    """β⊥ = ((h_ext − h_d)² − (h − h_d)²)/(h_ext − h_d)² = 1 − ((h − δ)/δ)², h_ext = 2δ, h_d = δ (§IV-B)."""
    e = (h - params.get("delta")) * reciprocal(params.get("delta"))
    return 1 - e * e


def orientation_error(rotation: Rot3, target: ca.SX) -> ca.SX:
    """e_R = ½‖R − R_d‖²_F, which equals 3 − tr(R_dᵀR) for rotations (docs/navigation.md): 0 at R = R_d, 4 at
    the farthest rotation.

    The sum of squares is what keeps γ ≥ 0 in floating point: 3 − tr(R_dᵀR) rounds to −10⁻¹⁶ near R = R_d,
    where γ^κ would be NaN for a non-integer κ; and at R = R_d exactly, e_R and its gradient are exactly 0.
    """
    total = 0
    for j in range(3):
        for i in range(3):
            d = rotation[j][i] - target[i, j]
            total = total + d * d
    return 0.5 * total


def _position_error(p: Vec3, target: ca.SX) -> ca.SX:
    d = sub(p, [target[i] for i in range(3)])
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2]


def joint_error(q: ca.SX, params: Params, weights: str) -> ca.SX:
    """Σ w_q,i (q_i − q*_i)², the joint-space distance to the target's branch q* in the start's cell
    (docs/navigation.md, "Distance to the goal"): it pins the branch that e_R alone leaves open (q₆ and its 2π
    copy give the same R), and with all weights set it makes mode Φ a joint-space approach."""
    target, w = params.get("joint_target"), params.get(weights)
    total = 0
    for i in range(q.shape[0]):
        d = q[i] - target[i]
        total = total + w[i] * (d * d)
    return total


def gamma_approach(a: Arm, params: Params) -> ca.SX:
    """γ_Φ = ‖p − p_d1‖² + w_R·e_R(R_d1) + Σ w_q,i (q_i − q*_i)² (eq. 4; the joint term is ours)."""
    return (
        _position_error(a.p, params.get("target_approach_position"))
        + params.get("weight_orientation") * orientation_error(a.rotation, params.rotation("target_approach_rotation"))
        + joint_error(a.q, params, "weight_joint_approach")
    )


def gamma_surface(a: Arm, h: ca.SX, params: Params, position: ca.SX, rotation: ca.SX) -> ca.SX:
    """γ = ‖p − p_d‖² + w_h·(h − δ)² + w_R·e_R(R_d) (eq. 5 with p_d = p_d2, eq. 9 with p_d = p_d(t))."""
    normal = h - params.get("delta")
    return (
        _position_error(a.p, position)
        + params.get("weight_normal") * (normal * normal)
        + params.get("weight_orientation") * orientation_error(a.rotation, rotation)
    )


@dataclass(frozen=True)
class Navigation:
    """φ, ∇φ and the scale (γ^κ + β)^(−1/κ−1)·β that also turns ∇_{p_d}γ into ∇_{p_d}φ (tracking)."""

    phi: ca.SX
    grad: ca.SX
    beta_scale: ca.SX


def navigation(gamma: ca.SX, beta: ca.SX, kappa: ca.SX, q: ca.SX) -> Navigation:
    """φ = γ/(γ^κ + β)^(1/κ) and ∇φ = (γ^κ + β)^(−1/κ−1)·(β∇γ − (γ/κ)∇β) (eq. 4), in the factored form.

    With S = γ^κ + β and r = S^(−1/κ), φ = γ·r and the outer power is r/S: two powers in all. γ ≥ 0 (a sum of
    squares); pow(0, κ) = 0 and its derivative κ·pow(γ, κ − 1) is finite at γ = 0 for κ ≥ 1, so φ, ∇φ and their
    derivatives are finite at the target.
    """
    s = ca.power(gamma, kappa) + beta
    inverse_kappa = reciprocal(kappa)
    r = ca.power(s, -inverse_kappa)
    weights = ca.SX.sym("w", 2)
    combined = ca.gradient(weights[0] * gamma + weights[1] * beta, q)
    combined = ca.substitute(combined, weights, ca.vertcat(beta, -gamma * inverse_kappa))
    outer = r / s
    return Navigation(gamma * r, outer * combined, outer * beta)


def field(grad: ca.SX, f_t: ca.SX, gain: ca.SX) -> ca.SX:
    """f = −K·(∇φ − F_T), eq. (6) with the mode's gain K (F_T an input: the runtime forms it from q̇ and h)."""
    return -gain * (grad - f_t)


def _sigma(x: ca.SX) -> ca.SX:
    """σ(x) = x/(1 + |x|) (§V-B)."""
    return x / (1 + ca.fabs(x))


def tracking_field(grad: ca.SX, f_t: ca.SX, gain: ca.SX, phi_t: ca.SX, epsilon: ca.SX) -> ca.SX:
    """f_tr = −K_tr·g − φ_t·g/D, g = ∇φ_tr − F_T, D = sw(‖g‖², ε²) − ε²σ(φ_t)σ(‖g‖²) (§V-B).

    sw(x, e) = max(x, e). The paper prints g² in the numerator; the derivation of V̇_tr needs the vector g
    over the scalar D. D > 0 everywhere: D ≥ ε²(1 − |σσ|) for ‖g‖² < ε², D > ‖g‖² − ε² ≥ 0 otherwise.
    """
    g = grad - f_t
    g2 = ca.dot(g, g)
    e2 = epsilon * epsilon
    d = ca.fmax(g2, e2) - e2 * _sigma(phi_t) * _sigma(g2)
    return -gain * g - (phi_t / d) * g


def hessian(grad: ca.SX, q: ca.SX) -> ca.SX:
    """∇²φ = ∂(∇φ)/∂q, built on the lower triangle and mirrored: exactly symmetric, and the upper triangle's
    derivatives are never computed (for the eigenvalues of the saddle-point set P₁, §V-B)."""
    n = q.shape[0]
    full = ca.jacobian(grad, q)
    symmetric = ca.SX(n, n)
    for i in range(n):
        for j in range(n):
            symmetric[i, j] = full[max(i, j), min(i, j)]
    return symmetric


@dataclass(frozen=True)
class Mode:
    """The symbolic outputs of one mode's generated functions."""

    phi: ca.SX
    grad: ca.SX
    f: ca.SX
    df_dq_qd: ca.SX
    h: ca.SX
    hess: ca.SX
    phi_t: ca.SX | None = None
    df_dt: ca.SX | None = None


def approach(robot: Robot, q, qd, f_t, params: Params) -> Mode:
    """Mode Φ (§III-C, §V-A): φ_Φ with β = β₀·β_O·β_s·β_J and γ_Φ, the field f_Φ and (∂f_Φ/∂q)q̇ of law (8)."""
    a = arm(robot, q)
    beta = beta_0(a, params) * factors(robot, a, params).common
    nav = navigation(gamma_approach(a, params), beta, params.get("kappa_approach"), q)
    f = field(nav.grad, f_t, params.get("gain_approach"))
    return Mode(nav.phi, nav.grad, f, ca.jtimes(f, q, qd), belt_distance(a, params), hessian(nav.grad, q))


def surface_mode(robot: Robot, q, qd, f_t, params: Params) -> Mode:
    """Mode B (§IV-B, §V-A): φ_B with β = β⊥·β_O·β_s·β_J and γ_B of eq. (5), f_B and (∂f_B/∂q)q̇ of law (8)."""
    a = arm(robot, q)
    belt = BeltModel(a, params)
    beta = beta_perp(belt.model, params) * factors(robot, a, params).common
    gamma = gamma_surface(
        a, belt.model, params, params.get("target_surface_position"), params.rotation("target_surface_rotation")
    ) + joint_error(q, params, "weight_joint_surface")
    nav = navigation(gamma, beta, params.get("kappa_surface"), q)
    f = field(nav.grad, f_t, params.get("gain_surface"))
    phi, grad, f, df_dq_qd, hess = belt.resolve([nav.phi, nav.grad, f, ca.jtimes(f, q, qd), hessian(nav.grad, q)])
    return Mode(phi, grad, f, df_dq_qd, belt.value, hess)


def tracking(robot: Robot, q, qd, f_t, params: Params, p_d, v_d, a_d) -> Mode:
    """Tracking (§V-B): φ_tr of eq. (9) along p_d(t), φ_t, f_tr, and (∂f_tr/∂q)q̇ and ∂f_tr/∂t of law (10).

    φ_t = ∇_{p_d}φ·ṗ_d; β does not depend on p_d, so the factored form gives ∇_{p_d}φ = (γ^κ + β)^(−1/κ−1)·β·∇_{p_d}γ.
    ∂f_tr/∂t is the directional derivative of f_tr along (ṗ_d, p̈_d) in (p_d, ṗ_d): f_tr depends on time
    through p_d in φ_tr and through ṗ_d in φ_t.
    """
    a = arm(robot, q)
    belt = BeltModel(a, params)
    beta = beta_perp(belt.model, params) * factors(robot, a, params).common
    gamma = gamma_surface(a, belt.model, params, p_d, params.rotation("tracking_rotation"))
    nav = navigation(gamma, beta, params.get("kappa_tracking"), q)
    phi_t = nav.beta_scale * ca.jtimes(gamma, p_d, v_d)
    f = tracking_field(nav.grad, f_t, params.get("gain_tracking"), phi_t, params.get("epsilon_tracking"))
    df_dt = ca.jtimes(f, ca.vertcat(p_d, v_d), ca.vertcat(v_d, a_d))
    resolved = belt.resolve([nav.phi, nav.grad, f, ca.jtimes(f, q, qd), hessian(nav.grad, q), phi_t, df_dt])
    phi, grad, f, df_dq_qd, hess, phi_t, df_dt = resolved
    return Mode(phi, grad, f, df_dq_qd, belt.value, hess, phi_t, df_dt)


@dataclass(frozen=True)
class Monitor:
    """The outputs of `nav_factors`: each family's product, β₀, β⊥ and h."""

    factors: Factors
    beta_0: ca.SX
    beta_perp: ca.SX
    h: ca.SX


def monitor(robot: Robot, q, params: Params) -> Monitor:
    """Every factor family's product, β₀, β⊥ and h at q, for tests and monitoring."""
    a = arm(robot, q)
    h = belt_distance(a, params)
    return Monitor(factors(robot, a, params), beta_0(a, params), beta_perp(h, params), h)


def end_effector_and_belt_distance(robot: Robot, q, params: Params) -> tuple[ca.SX, ca.SX]:
    """(h, p): the belt distance of §IV-B at the end effector and its position (m), base frame."""
    a = arm(robot, q)
    return belt_distance(a, params), ca.vertcat(*a.p)
