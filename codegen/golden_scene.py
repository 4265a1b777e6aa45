"""The test scene the navigation functions' golden vectors are drawn in, fitted to each robot (codegen/build.py).

The scene is the paper's (§VI; `scenarios/paper.toml`, world frame, so that its geometry is written once) as the
PUMA-560 sees it from its base, and mapped onto any other robot by the similarity that takes the PUMA's
shoulder and reach to the robot's own (`Fit`): a UR3 of half the PUMA's reach gets the scene at half the size
around its shoulder, a UR10 one half as large again, so that every robot can reach the surface and its belt
whatever its size. The joint target q* is clamped into the robot's joint limits. For the PUMA the fit is the
identity (its tapes are those of the paper's scene, bit for bit).

The weights and gains are the test's own (below), chosen to exercise every index rather than to steer well.
"""

import math
import random
import tomllib
from dataclasses import dataclass
from pathlib import Path

import casadi as ca

from model import navigation, singularities
from model.kinematics import end_effector_pose
from model.params import Layout, Params
from model.robot import Robot, load_robot

REPO = Path(__file__).resolve().parent.parent
PAPER_SCENARIO = tomllib.loads((REPO / "scenarios" / "paper.toml").read_text())
# The robot the paper's scene is placed for (scenarios/paper.toml: the embedded PUMA-560's file).
REFERENCE_ROBOT = REPO / "codegen" / "robots" / "puma560.toml"

# Golden joint rates (rad/s), for the dynamics functions and the navigation functions' states alike.
QD_RANGE = (-2.0, 2.0)
# κ is drawn per golden vector, the same for the three modes: it is a runtime parameter, κ ≥ 2 in practice.
KAPPA_RANGE = (2.0, 8.0)
# The far-field scales of a golden vector: the scene's own (most robot parts far enough from the obstacles and
# bad regions that their factors are saturated), or up to this many times larger (most of them not), so that
# the golden vectors check both sides of the renderer's saturation blocks.
FAR_SCALE_FACTOR = (1.0, 30.0)
# Belt states (modes B and tracking) are drawn at h uniform in this fraction of (0, 2δ); the tracking
# reference p_d lies on g′ within this distance (m, in the PUMA's scene: scaled by the fit) of the end
# effector, moving at up to V_D_MAX (m/s) and accelerating at up to A_D_MAX (m/s²) per axis.
BELT_FRACTION = (0.05, 0.95)
P_D_OFFSET = 0.03
V_D_MAX = 0.1
A_D_MAX = 0.5
# Projection of a random q onto a level set of h: Newton steps along ∇_q h, and its tolerance (m).
PROJECTION_STEPS = 20
PROJECTION_TOLERANCE = 1e-12
# The fit's scale and shoulder are rounded to these (1e-3 and 1e-4 m): a scene needs no finer fit, and a robot
# written another way with the same geometry (the PUMA as general joints, tests/data/puma560_joints.toml)
# gets the same scene, not one off by rounding dust.
FIT_SCALE_DIGITS = 3
FIT_SHOULDER_DIGITS = 4
# q* is clamped into each joint's range less this fraction of it at either end.
JOINT_TARGET_MARGIN = 0.05


def _paper_scene(paper: dict) -> tuple[tuple[float, float, float], float, dict]:
    """The base position and yaw of the PUMA in the world frame, and the test scene (world frame)."""
    robot, surface = paper["robot"], paper["surface"]
    if robot["base_rpy"][0] != 0.0 or robot["base_rpy"][1] != 0.0:
        raise ValueError("scenarios/paper.toml: the test scene expects a base turned about z only")
    scene = {
        "surface_center": tuple(surface["center"]),
        "surface_axes": tuple(surface["semi_axes"]),
        "surface_rpy": tuple(surface["rpy"]),
        "delta": paper["belt"]["delta"],
        "eps_perp": paper["force"]["desired"] / surface["stiffness"],
        "workspace_center": tuple(paper["workspace"]["center"]),
        "workspace_radius": paper["workspace"]["radius"],
        "obstacles": tuple(
            (tuple(o["center"]), tuple(o["semi_axes"]), tuple(o["rpy"])) for o in paper["obstacles"]
        ),
        "bad_regions": tuple((tuple(b["center"]), b["radius"]) for b in paper["bad_regions"]),
        "scales": dict(paper["navigation"]["scales"]),
        "target_approach_position": tuple(paper["targets"]["approach"]["position"]),
        "target_surface_position": tuple(paper["targets"]["surface"]["position"]),
        "target_surface_zyz": tuple(paper["targets"]["surface"]["zyz"]),
        "weight_orientation": paper["navigation"]["weight_orientation"],
        # The test's own: the paper's eq. (5) weight; q* near the paper's p_d2 branch with weights distinct
        # per joint, so that the golden vectors check each one's index; one gain for every mode.
        "weight_normal": 1.0,
        "joint_target": (0.578, -0.472, 0.078, -0.150, 0.887, 0.910),
        "weight_joint_approach": (0.05, 0.06, 0.07, 0.08, 0.09, 0.10),
        "weight_joint_surface": (0.0, 0.0, 0.0, 0.02, 0.03, 0.04),
        "gain": 10.0,
        "epsilon_tracking": paper["navigation"]["epsilon"],
    }
    return tuple(robot["base_position"]), robot["base_rpy"][2], scene


SCENARIO_BASE, SCENARIO_BASE_YAW, SCENARIO = _paper_scene(PAPER_SCENARIO)


Mat3 = tuple[tuple[float, float, float], ...]
_IDENTITY: Mat3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def _rz(angle: float) -> Mat3:
    c, s = math.cos(angle), math.sin(angle)
    return ((c, -s, 0.0), (s, c, 0.0), (0.0, 0.0, 1.0))


def _ry(angle: float) -> Mat3:
    c, s = math.cos(angle), math.sin(angle)
    return ((c, 0.0, s), (0.0, 1.0, 0.0), (-s, 0.0, c))


def _rx(angle: float) -> Mat3:
    c, s = math.cos(angle), math.sin(angle)
    return ((1.0, 0.0, 0.0), (0.0, c, -s), (0.0, s, c))


def _matmul(a: Mat3, b: Mat3) -> Mat3:
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def _transpose(a: Mat3) -> Mat3:
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))


def _apply(a: Mat3, v) -> tuple[float, float, float]:
    return tuple(sum(a[i][k] * v[k] for k in range(3)) for i in range(3))


def _column_major(a: Mat3) -> list[float]:
    return [a[i][j] for j in range(3) for i in range(3)]


@dataclass(frozen=True)
class Size:
    """Where a robot's arm starts and how far it reaches: the point o₂ of joint 2 (the shoulder, base frame, at
    q = 0) and the length of the chain from it to the end effector, Σ‖o_{j+1} − o_j‖ + ‖p − o_n‖ (m), which no
    q changes (each term is a fixed link's offset) and which bounds the distance from o₂ the tool reaches."""

    shoulder: tuple[float, float, float]
    reach: float

    @staticmethod
    def of(robot: Robot) -> "Size":
        q = ca.SX.sym("q", robot.nq)
        poses = navigation.link_poses(robot, q)
        points = [o for _, o in singularities.joint_lines(robot, poses)]
        points.append(end_effector_pose(robot, poses[-1])[1])
        chain = [ca.vertcat(*p) for p in points[1:]]
        length = sum(ca.norm_2(b - a) for a, b in zip(chain, chain[1:]))
        evaluate = ca.Function("size", [q], [chain[0], length])
        shoulder, reach = evaluate(ca.DM.zeros(robot.nq))
        return Size(tuple(float(x) for x in shoulder.nonzeros()), float(reach))


@dataclass(frozen=True)
class Fit:
    """The similarity x ↦ shoulder + scale·(x − reference shoulder) that maps the PUMA's scene onto a robot,
    scale = its reach over the PUMA's (both rounded, `FIT_*_DIGITS`), and the robot's joint limits for q*."""

    scale: float
    reference_shoulder: tuple[float, float, float]
    shoulder: tuple[float, float, float]
    limits: tuple[tuple[float, float], ...]

    @staticmethod
    def of(robot: Robot, reference: Size) -> "Fit":
        size = Size.of(robot)
        if not size.reach > 0.0:
            raise ValueError(f"{robot.name}: the chain from joint 2 to the end effector has no length")

        def rounded(p):
            return tuple(round(x, FIT_SHOULDER_DIGITS) + 0.0 for x in p)

        return Fit(
            scale=round(size.reach / reference.reach, FIT_SCALE_DIGITS),
            reference_shoulder=rounded(reference.shoulder),
            shoulder=rounded(size.shoulder),
            limits=tuple(link.q_limits for link in robot.links),
        )

    @property
    def is_identity(self) -> bool:
        return self.scale == 1.0 and self.shoulder == self.reference_shoulder

    def point(self, x) -> tuple[float, float, float]:
        if self.is_identity:
            return tuple(x)
        return tuple(s + self.scale * (xi - r) for xi, s, r in zip(x, self.shoulder, self.reference_shoulder))

    def length(self, x: float, power: int = 1) -> float:
        """A quantity in m^power of the PUMA's scene, in the robot's."""
        return x if self.is_identity else x * self.scale**power

    def weights(self, xs) -> tuple[float, ...]:
        """Weights in m² per unit (w_q: m²/rad²) of the PUMA's scene, in the robot's."""
        return tuple(self.length(x, 2) for x in xs)

    def joint_target(self, q_star) -> tuple[float, ...]:
        """q* of the PUMA's scene, each clamped into the joint's range less `JOINT_TARGET_MARGIN` at either end."""
        if len(q_star) != len(self.limits):
            raise ValueError(f"the test scene's q* has {len(q_star)} joints, the robot {len(self.limits)}")
        out = []
        for q, (lo, hi) in zip(q_star, self.limits):
            margin = JOINT_TARGET_MARGIN * (hi - lo)
            out.append(min(max(q, lo + margin), hi - margin))
        return tuple(out)


_REFERENCE_SIZE: Size | None = None


def reference_size() -> Size:
    """The PUMA-560's `Size`, the scene's own (computed once)."""
    global _REFERENCE_SIZE
    if _REFERENCE_SIZE is None:
        _REFERENCE_SIZE = Size.of(load_robot(REFERENCE_ROBOT, "codegen/robots/puma560.toml"))
    return _REFERENCE_SIZE


class Scenario:
    """The test scene fitted to the robot, in its base frame, and the states its golden vectors are drawn at."""

    def __init__(self, robot: Robot, layout: Layout):
        self.robot = robot
        self.layout = layout
        self.fit = fit = Fit.of(robot, reference_size())
        to_base = _transpose(_rz(SCENARIO_BASE_YAW))

        def point(x) -> tuple[float, float, float]:
            return fit.point(_apply(to_base, [x[i] - SCENARIO_BASE[i] for i in range(3)]))

        def rotation(r: Mat3) -> list[float]:
            return _column_major(_matmul(to_base, r))

        def rpy(angles) -> Mat3:
            return _matmul(_rz(angles[2]), _matmul(_ry(angles[1]), _rx(angles[0])))

        def lengths(xs) -> tuple[float, ...]:
            return tuple(fit.length(x) for x in xs)

        sc = SCENARIO
        for key, capacity in (("obstacles", robot.capacities.obstacles), ("bad_regions", robot.capacities.bad_regions)):
            if len(sc[key]) > capacity:
                raise ValueError(
                    f"{robot.name}: the test scenario has {len(sc[key])} {key}, the capacity is {capacity}"
                )
        self.delta = fit.length(sc["delta"])
        self.eps_perp = fit.length(sc["eps_perp"])
        self.surface_center = point(sc["surface_center"])
        self.surface_rotation = _matmul(to_base, rpy(sc["surface_rpy"]))
        self.surface_axes = lengths(sc["surface_axes"])
        zero_rotation = [0.0] * 9
        # Unused slots are left all zero, as a runtime fills them: zero axes and radii put infinities and
        # NaNs in the masked factors, and the golden vectors check that none leaks out.
        obstacles = [
            {"center": point(c), "axes": lengths(a), "rotation": rotation(rpy(angles)), "active": 1.0}
            for c, a, angles in sc["obstacles"]
        ]
        obstacles += [{"center": (0.0,) * 3, "axes": (0.0,) * 3, "rotation": zero_rotation, "active": 0.0}] * (
            robot.capacities.obstacles - len(obstacles)
        )
        bad = [{"center": point(c), "radius": fit.length(r), "active": 1.0} for c, r in sc["bad_regions"]]
        bad += [{"center": (0.0,) * 3, "radius": 0.0, "active": 0.0}] * (robot.capacities.bad_regions - len(bad))
        zyz = sc["target_surface_zyz"]
        surface_target = _matmul(_rz(zyz[0]), _matmul(_ry(zyz[1]), _rz(zyz[2])))
        scales = dict(sc["scales"])
        # The singularity measures s_e and s_s are lengths: their factors' scales are in m².
        for key in ("elbow", "shoulder"):
            scales[key] = fit.length(scales[key], 2)
        self.values = {
            "surface_center": self.surface_center,
            "surface_axes": self.surface_axes,
            "surface_rotation": _column_major(self.surface_rotation),
            "delta": self.delta,
            "eps_perp": self.eps_perp,
            "workspace_center": point(sc["workspace_center"]),
            "workspace_radius": fit.length(sc["workspace_radius"]),
            "obstacle": obstacles,
            "bad_region": bad,
            **{f"scale_{name}": value for name, value in scales.items()},
            "target_approach_position": point(sc["target_approach_position"]),
            "target_approach_rotation": rotation(_IDENTITY),
            "target_surface_position": point(sc["target_surface_position"]),
            "target_surface_rotation": rotation(surface_target),
            "tracking_rotation": rotation(surface_target),
            # w_R and w_q weigh squared angles against squared lengths (m², m²/rad²).
            "weight_orientation": fit.length(sc["weight_orientation"], 2),
            "weight_normal": sc["weight_normal"],
            "joint_target": fit.joint_target(sc["joint_target"]),
            **{key: fit.weights(sc[key]) for key in ("weight_joint_approach", "weight_joint_surface")},
            **{f"gain_{mode}": sc["gain"] for mode in ("approach", "surface", "tracking")},
            "epsilon_tracking": sc["epsilon_tracking"],
        }
        self.p_d_offset = fit.length(P_D_OFFSET)
        self.v_d_max = fit.length(V_D_MAX)
        self.a_d_max = fit.length(A_D_MAX)

        # Numeric helpers from the same symbolic model: h and p at q, ∇_q h, and every factor family.
        q = ca.SX.sym("q", robot.nq)
        params = Params(layout)
        h, p = navigation.end_effector_and_belt_distance(robot, q, params)
        self._belt = ca.Function("belt", [q, params.vector], [h, p, ca.gradient(h, q)])
        m = navigation.monitor(robot, q, params)
        f = m.factors
        self._factors = ca.Function(
            "factors",
            [q, params.vector],
            [ca.vertcat(f.obstacles, f.surface, f.bad_regions, f.singular, f.joint_limits), m.beta_0, m.beta_perp],
        )

    def params(self, rng: random.Random) -> list[float]:
        kappa = rng.uniform(*KAPPA_RANGE)
        far = rng.uniform(*FAR_SCALE_FACTOR) if rng.random() < 0.5 else 1.0
        scales = {key: far * self.values[key] for key in ("scale_obstacle", "scale_bad_region")}
        return self.layout.pack(
            {**self.values, **scales, "kappa_approach": kappa, "kappa_surface": kappa, "kappa_tracking": kappa}
        )

    def _clear(self, q: list[float], params: list[float]) -> tuple[bool, float, float]:
        """Whether every factor family is positive at q (no contact, singularity or joint stop), and β₀, β⊥."""
        families, beta_0, beta_perp = self._factors(q, params)
        return bool(min(float(x) for x in families.nonzeros()) > 0.0), float(beta_0), float(beta_perp)

    def _on_level(self, q: list[float], params: list[float], level: float) -> list[float] | None:
        """q moved by Newton steps along ∇_q h until h = level, or None if it fails or leaves the joint limits."""
        for _ in range(PROJECTION_STEPS):
            h, _, grad = self._belt(q, params)
            error, grad = float(h) - level, [float(g) for g in grad.nonzeros()]
            if abs(error) < PROJECTION_TOLERANCE:
                break
            norm2 = sum(g * g for g in grad)
            if not norm2 > 0.0:
                return None
            q = [qi - error * gi / norm2 for qi, gi in zip(q, grad)]
        else:
            return None
        within = all(lo < qi < hi for qi, (lo, hi) in zip(q, (link.q_limits for link in self.robot.links)))
        return q if within else None

    def state(self, rng: random.Random, belt: bool) -> dict[str, list[float]] | None:
        """A random state of mode Φ (free, outside the belt) or, with `belt`, of modes B and tracking (free, in
        the belt); None when the draw is not such a state.

        q is uniform within the joint limits (for a belt state, then moved onto h = uniform in BELT_FRACTION·2δ),
        q̇ uniform in QD_RANGE, F_T = −λ·q̇·tanh(‖q̇‖)/‖q̇‖ with λ uniform in [0, 1] (at most the dissipative term of
        §V-A), p_d on g′ near the end effector, ṗ_d, p̈_d uniform within V_D_MAX, A_D_MAX (fitted).
        """
        params = self.params(rng)
        q = [rng.uniform(link.q_limits[0], link.q_limits[1]) for link in self.robot.links]
        qd = [rng.uniform(*QD_RANGE) for _ in q]
        speed = math.sqrt(sum(x * x for x in qd))
        damping = rng.uniform(0.0, 1.0) * math.tanh(speed) / speed
        delta = self.delta
        level = 2.0 * delta * rng.uniform(*BELT_FRACTION)
        offset = [rng.uniform(-self.p_d_offset, self.p_d_offset) for _ in range(3)]
        v_d = [rng.uniform(-self.v_d_max, self.v_d_max) for _ in range(3)]
        a_d = [rng.uniform(-self.a_d_max, self.a_d_max) for _ in range(3)]
        if belt:
            q = self._on_level(q, params, level)
            if q is None:
                return None
        h, p, _ = self._belt(q, params)
        clear, beta_0, beta_perp = self._clear(q, params)
        if not clear or (beta_perp <= 0.0 if belt else (beta_0 <= 0.0 or float(h) <= 2.0 * delta)):
            return None
        return {
            "q": q,
            "qd": qd,
            "f_t": [-damping * x for x in qd],
            "params": params,
            "p_d": self._on_g_prime([float(x) + o for x, o in zip(p.nonzeros(), offset)]),
            "v_d": v_d,
            "a_d": a_d,
        }

    def _on_g_prime(self, x: list[float]) -> list[float]:
        """x moved radially onto the ellipsoid g, then ε⊥ along its inward normal: a point of g′."""
        r = self.surface_rotation
        local = _apply(_transpose(r), [x[i] - self.surface_center[i] for i in range(3)])
        a = self.surface_axes
        on_g = [v / math.sqrt(sum((local[i] / a[i]) ** 2 for i in range(3))) for v in local]
        gradient = [on_g[i] / (a[i] * a[i]) for i in range(3)]
        norm = math.sqrt(sum(g * g for g in gradient))
        inside = [on_g[i] - self.eps_perp * gradient[i] / norm for i in range(3)]
        return [c + d for c, d in zip(self.surface_center, _apply(r, inside))]
