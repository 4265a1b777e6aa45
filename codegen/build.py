"""Build-time code generation, step 1 of `make codegen`: robot files → CasADi functions → expression tapes.

    python3 codegen/build.py [--robots DIR] [--out-tapes DIR] [--out-c DIR]

For every robot file `<DIR>/*.toml` (default codegen/robots) this builds the functions of codegen/README.md's
table and the navigation functions of docs/navigation.md symbolically, as CasADi `SX` functions with common
subexpressions eliminated, and writes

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

from model import dynamics, kinematics, navigation, obstacles, surface
from model.params import Layout, Params
from model.robot import Robot, RobotFileError, load_robot
from model.tape import Golden, Port, count_operations, dumps, evaluate_finite, make_function, tape_text

from golden_scene import QD_RANGE, Scenario

REPO = Path(__file__).resolve().parent.parent
GOLDEN_COUNT = 20
# The navigation functions' golden vectors: more of them, as they have more branches (masks, fmax, |·|).
NAV_GOLDEN_COUNT = 50
GOLDEN_ATTEMPTS = 100
# Golden joint accelerations (rad/s², a range a controller can meet; the rates' QD_RANGE is golden_scene's).
QDD_RANGE = (-5.0, 5.0)
EQ1 = "B(q)q̈ + C(q, q̇) + g(q) + Jᵀ(q)F = τ"


@dataclass(frozen=True)
class Input:
    """A function input and how golden vectors draw it: `sample(rng)` returns its flat values."""

    port: Port
    sample: Callable[[random.Random], list[float]]


@dataclass(frozen=True)
class Spec:
    """One function to generate: name, meaning, the model functions that build it, signature.

    Golden vectors come from `sample(rng)`, every input's flat values, or None for a state to draw again;
    by default each input is drawn on its own by its `Input.sample`.
    """

    name: str
    doc: str
    sources: tuple[Callable, ...]
    inputs: tuple[Input, ...]
    outputs: tuple[Port, ...]
    sample: Callable[[random.Random], list[list[float]] | None] | None = None
    golden_count: int = GOLDEN_COUNT

    def draw(self, rng: random.Random) -> list[list[float]] | None:
        if self.sample is not None:
            return self.sample(rng)
        return [i.sample(rng) for i in self.inputs]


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

    # A robot file in DH form uses the DH-specialised model; one with general (URDF) joints the general one.
    # `sources` names the model functions each output comes from.
    dh = robot.is_dh
    if dh:
        joints = kinematics.dh_joints(robot, q)
        poses = kinematics.frame_poses(joints)
        ee = kinematics.end_effector_pose(robot, poses[-1])
        jacobian = kinematics.columns_matrix(kinematics.geometric_jacobian(poses, ee[1]))
        inertia = kinematics.columns_matrix(dynamics.inertia_matrix(robot, joints))
        coriolis = ca.vertcat(*dynamics.newton_euler(robot, joints, qd_list, zeros, gravity=False))
        gravity = ca.vertcat(*dynamics.gravity_torque(robot, poses, joints))
        tau = ca.vertcat(*dynamics.newton_euler(robot, joints, qd_list, qdd_list, gravity=True))
    else:
        joints = kinematics.general_joints(robot, q)
        poses = kinematics.frame_poses(joints)
        ee = kinematics.end_effector_pose(robot, poses[-1])
        jacobian = kinematics.columns_matrix(kinematics.general_jacobian(poses, joints, ee[1]))
        inertia = kinematics.columns_matrix(dynamics.general_inertia_matrix(robot, joints))
        coriolis = ca.vertcat(*dynamics.general_newton_euler(robot, joints, qd_list, zeros, gravity=False))
        gravity = ca.vertcat(*dynamics.general_gravity_torque(robot, poses, joints))
        tau = ca.vertcat(*dynamics.general_newton_euler(robot, joints, qd_list, qdd_list, gravity=True))
    t_ee = kinematics.pose_matrix(ee)
    general_source = {
        kinematics.frame_poses: kinematics.GeneralJoint,
        kinematics.geometric_jacobian: kinematics.general_jacobian,
        dynamics.inertia_matrix: dynamics.general_inertia_matrix,
        dynamics.newton_euler: dynamics.general_newton_euler,
        dynamics.gravity_torque: dynamics.general_gravity_torque,
    }

    def sources(*functions: Callable) -> tuple:
        if dh:
            return functions
        mapped = [general_source.get(f, f) for f in functions]
        return tuple(f for k, f in enumerate(mapped) if f not in mapped[:k])

    frame_name = "DH frame" if dh else "link frame"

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
    t_ee_out = Port(
        "t_ee", t_ee, f"[4×4] end-effector pose: the last {frame_name} times the tool transform; {pose_doc}"
    )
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
        Port(f"t{i + 1}", kinematics.pose_matrix(pose), f"[4×4] pose of {frame_name} {i + 1}: {pose_doc}")
        for i, pose in enumerate(poses)
    )

    eq1 = f"the paper's eq. (1), {EQ1}"
    return [
        Spec(
            "frames",
            (
                "Poses of every DH frame and of the end effector in the base frame: standard Denavit–Hartenberg, "
                "T_i = T_{i-1} Rz(q_i + offset) Tz(d) Tx(a) Rx(α), end effector = T_n × tool."
                if dh
                else "Poses of every link frame and of the end effector in the base frame: general joints (URDF), "
                "T_i = T_{i-1} T_origin,i Rot(axis_i, q_i), end effector = T_n × tool."
            ),
            sources(kinematics.frame_poses, kinematics.end_effector_pose),
            (q_in,),
            (*frame_outs, t_ee_out),
        ),
        Spec(
            "fk",
            "Forward kinematics: the end effector's pose T_n × tool in the base frame "
            f"({'standard DH' if dh else 'general joints'}).",
            sources(kinematics.frame_poses, kinematics.end_effector_pose),
            (q_in,),
            (t_ee_out,),
        ),
        Spec(
            "jacobian",
            "Geometric Jacobian J(q) of the end effector in the base frame, rows [v; ω] (ṗ = J_v q̇, ω = J_ω q̇), "
            f"the J of Jᵀ(q)F in {eq1}.",
            sources(kinematics.frame_poses, kinematics.end_effector_pose, kinematics.geometric_jacobian),
            (q_in,),
            (j_out,),
        ),
        Spec(
            "inertia",
            f"Inertia matrix B(q) of {eq1}{armature}: by the composite-rigid-body algorithm, independently of "
            "the Newton–Euler terms, and exactly symmetric.",
            sources(dynamics.inertia_matrix),
            (q_in,),
            (b_out,),
        ),
        Spec(
            "coriolis",
            f"Coriolis and centrifugal torques C(q, q̇) of {eq1} (the vector C(q, q̇)q̇ in matrix notation), by "
            "recursive Newton–Euler with q̈ = 0 and no gravity.",
            sources(dynamics.newton_euler),
            (q_in, qd_in),
            (c_out,),
        ),
        Spec(
            "gravity",
            f"Gravity torques g(q) of {eq1}, where the paper writes gr(q): for each joint, the torque that holds "
            "the bodies beyond it against gravity, from their composite first moments (equal to Newton–Euler at "
            "q̇ = q̈ = 0, computed independently of it).",
            sources(kinematics.frame_poses, dynamics.gravity_torque),
            (q_in,),
            (g_out,),
        ),
        Spec(
            "inverse_dynamics",
            f"Inverse dynamics τ = B(q)q̈ + C(q, q̇) + g(q): {eq1} with no external wrench (F = 0), by recursive "
            f"Newton–Euler in link frames{', armature included' if robot.armature else ''}.",
            sources(dynamics.newton_euler),
            (q_in, qd_in, qdd_in),
            (Port("tau", tau, f"[{n}×1] joint torques τ (N·m)"),),
        ),
        Spec(
            "dynamics_set",
            "Everything one step of the inverse-dynamics control law τ = B(q)u + C(q, q̇) + g(q) + Jᵀ(q)F "
            f"(section V) needs: the terms B, C, g of {eq1}, the end-effector pose and its Jacobian, with common "
            "subexpressions shared across all of them.",
            sources(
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


def navigation_specs(robot: Robot, layout: Layout) -> list[Spec]:
    """The navigation functions of docs/navigation.md for one robot, golden vectors from `Scenario`."""
    n = robot.nq
    params = Params(layout)
    q, qd, f_t = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("f_t", n)
    p_d, v_d, a_d = ca.SX.sym("p_d", 3), ca.SX.sym("v_d", 3), ca.SX.sym("a_d", 3)
    scenario = Scenario(robot, layout)

    ports = {
        "q": Port("q", q, f"[{n}×1] joint angles q (rad)"),
        "qd": Port("qd", qd, f"[{n}×1] joint rates q̇ (rad/s)"),
        "f_t": Port(
            "f_t",
            f_t,
            f"[{n}×1] the dissipative term F_T of §V-A, formed by the runtime from q̇ and h: "
            "−q̇·tanh(‖q̇‖)/‖q̇‖ in I′ (h ≤ δ + ε⊥), 0 elsewhere",
        ),
        "params": Port(
            "params",
            params.vector,
            f"[{layout.length}×1] the parameter vector of docs/navigation.md (scenario geometry in the base frame, "
            "targets, weights, κ, gains); its layout is index.json's `params`",
        ),
        "p_d": Port("p_d", p_d, "[3×1] position reference p_d(t) of the tracking task (m, base frame)"),
        "v_d": Port("v_d", v_d, "[3×1] its velocity ṗ_d(t) (m/s)"),
        "a_d": Port("a_d", a_d, "[3×1] its acceleration p̈_d(t) (m/s²)"),
    }

    def sampler(names: tuple[str, ...], belt: bool | None):
        """Draws the named inputs at a scenario state: belt or free, or either (None) with equal odds."""

        def sample(rng: random.Random) -> list[list[float]] | None:
            state = scenario.state(rng, rng.random() < 0.5 if belt is None else belt)
            return None if state is None else [state[name] for name in names]

        return sample

    outputs_doc = {
        "phi": "[1×1] φ ∈ [0, 1) (dimensionless), 0 at the target",
        "grad": f"[{n}×1] ∇φ = ∂φ/∂q (1/rad)",
        "f": f"[{n}×1] the vector field f, a joint-rate reference (rad/s)",
        "df_dq_qd": f"[{n}×1] (∂f/∂q)q̇, the directional derivative of f along q̇ of the law (rad/s²)",
        "h": "[1×1] the belt distance h at the end effector (m): 0 on β, δ on g′, 2δ on γ (§IV-B)",
        "hess": f"[{n}×{n}] the Hessian ∇²φ (1/rad²), exactly symmetric; column-major",
    }

    approach = navigation.approach(robot, q, qd, f_t, params)
    surface = navigation.surface_mode(robot, q, qd, f_t, params)
    tracking = navigation.tracking(robot, q, qd, f_t, params, p_d, v_d, a_d)
    monitor = navigation.monitor(robot, q, params)
    h, p = navigation.end_effector_and_belt_distance(robot, q, params)

    def mode_outputs(mode: navigation.Mode, law: str) -> tuple[Port, ...]:
        """phi, grad, [phi_t], f, df_dq_qd, [df_dt], h: docs/navigation.md's order, tracking's extras in brackets."""
        ports = [Port("phi", mode.phi, outputs_doc["phi"]), Port("grad", mode.grad, outputs_doc["grad"])]
        if mode.phi_t is not None:
            ports.append(
                Port(
                    "phi_t",
                    mode.phi_t,
                    "[1×1] φ_t = ∂φ_tr/∂t = ∇_{p_d}φ_tr·ṗ_d (1/s), the explicit time dependence of eq. (9)",
                )
            )
        ports += [
            Port("f", mode.f, outputs_doc["f"]),
            Port("df_dq_qd", mode.df_dq_qd, f"{outputs_doc['df_dq_qd']} {law}"),
        ]
        if mode.df_dt is not None:
            ports.append(
                Port(
                    "df_dt",
                    mode.df_dt,
                    f"[{n}×1] ∂f_tr/∂t, the derivative of f_tr along (ṗ_d, p̈_d) in (p_d, ṗ_d), of law (10) (rad/s²)",
                )
            )
        return (*ports, Port("h", mode.h, outputs_doc["h"]))

    common = (
        "With every factor tanh-normalised and unused slots masked (docs/navigation.md), in the factored form "
        "∇φ = (γ^κ + β)^(−1/κ−1)(β∇γ − (γ/κ)∇β)."
    )
    nav_sources = (navigation.navigation, navigation.factors, navigation.arm)
    belt_sources = (*nav_sources, navigation.BeltModel)
    field_inputs = ("q", "qd", "f_t", "params")

    def spec(name, doc, sources, names, outputs, belt):
        return Spec(
            name,
            doc,
            sources,
            tuple(Input(ports[n], None) for n in names),
            outputs,
            sampler(names, belt),
            NAV_GOLDEN_COUNT,
        )

    hess_doc = outputs_doc["hess"]
    return [
        spec(
            "nav_approach",
            "Mode Φ (§III-C, §V-A): the navigation function φ_Φ of eq. (4), γ_Φ = ‖p − p_d1‖² + w_R·½‖R − R_d1‖²_F, "
            "β = β₀·β_O·β_s·β_J, its gradient, the field f_Φ = −K_Φ(∇φ_Φ − F_T) of eq. (6) and (∂f_Φ/∂q)q̇ of law "
            f"(8). {common}",
            (*nav_sources, navigation.approach),
            field_inputs,
            mode_outputs(approach, "(8)"),
            False,
        ),
        spec(
            "nav_surface",
            "Mode B (§IV-B, §V-A): φ_B of eq. (4) with γ_B of eq. (5), ‖p − p_d2‖² + w_h(h − δ)² + "
            "w_R·½‖R − R_d2‖²_F, and β = β⊥·β_O·β_s·β_J, its gradient, the field f_B = −K_B(∇φ_B − F_T) of eq. "
            f"(6) and (∂f_B/∂q)q̇ of law (8). {common}",
            (*belt_sources, navigation.surface_mode),
            field_inputs,
            mode_outputs(surface, "(8)"),
            True,
        ),
        spec(
            "nav_tracking",
            "Tracking (§V-B): φ_tr of eq. (9) along the reference p_d(t) (γ as eq. (5) with p_d(t) and R_tr held), "
            "its gradient, φ_t, the field f_tr = −K_tr g − φ_t g/D (g = ∇φ_tr − F_T, D = max(‖g‖², ε²) − "
            f"ε²σ(φ_t)σ(‖g‖²)) and (∂f_tr/∂q)q̇ and ∂f_tr/∂t of law (10). {common}",
            (*belt_sources, navigation.tracking, navigation.tracking_field),
            (*field_inputs, "p_d", "v_d", "a_d"),
            mode_outputs(tracking, "(10)"),
            True,
        ),
        spec(
            "nav_approach_hessian",
            "The Hessian ∇²φ_Φ of mode Φ's navigation function (eq. 4), for the saddle-point set P₁ of §V-B.",
            (*nav_sources, navigation.approach, navigation.hessian),
            ("q", "params"),
            (Port("hess", approach.hess, hess_doc),),
            False,
        ),
        spec(
            "nav_surface_hessian",
            "The Hessian ∇²φ_B of mode B's navigation function (eq. 4 with eq. 5), for the saddle-point set P₁ of "
            "§V-B.",
            (*belt_sources, navigation.surface_mode, navigation.hessian),
            ("q", "params"),
            (Port("hess", surface.hess, hess_doc),),
            True,
        ),
        spec(
            "nav_tracking_hessian",
            "The Hessian ∇²φ_tr of the tracking navigation function (eq. 9) at the reference p_d, for the "
            "saddle-point set P₁ of §V-B.",
            (*belt_sources, navigation.tracking, navigation.hessian),
            ("q", "params", "p_d"),
            (Port("hess", tracking.hess, hess_doc),),
            True,
        ),
        spec(
            "belt_distance",
            "The belt distance h of §IV-B at the end effector (0 on β, δ on g′, 2δ on γ), by unrolled Newton steps "
            "on the ellipsoid's foot-point equation, and the end effector's position: what the runtime needs "
            "before it can form F_T and pick the mode.",
            (navigation.end_effector_and_belt_distance, navigation.belt_distance),
            ("q", "params"),
            (Port("h", h, outputs_doc["h"]), Port("p", p, "[3×1] end-effector position p (m, base frame)")),
            None,
        ),
        spec(
            "nav_factors",
            "Each family's product of β factors (docs/navigation.md), β₀, β⊥ and h at q, for tests and monitoring: "
            "every factor is tanh(u/s), 1 far from its obstacle, 0 on contact.",
            (navigation.monitor, navigation.factors),
            ("q", "params"),
            (
                Port(
                    "beta_obstacles",
                    monitor.factors.obstacles,
                    "[1×1] product over obstacle slots and robot parts (spheres, end effector)",
                ),
                Port(
                    "beta_surface",
                    monitor.factors.surface,
                    "[1×1] product over the robot spheres against the surface ellipsoid",
                ),
                Port(
                    "beta_bad_regions",
                    monitor.factors.bad_regions,
                    "[1×1] product over bad-region slots (end effector)",
                ),
                Port(
                    "beta_singular",
                    monitor.factors.singular,
                    "[1×1] wrist · elbow · shoulder singularity factors (§III-B)",
                ),
                Port("beta_joint_limits", monitor.factors.joint_limits, "[1×1] product over the joint-limit factors"),
                Port("beta_0", monitor.beta_0, "[1×1] β₀ = 1 − ‖p − p₀‖²/r₀², the workspace of mode Φ (§III-C)"),
                Port(
                    "beta_perp",
                    monitor.beta_perp,
                    "[1×1] β⊥ = 1 − ((h − δ)/δ)², the belt of modes B and tracking (§IV-B)",
                ),
                Port("h", monitor.h, outputs_doc["h"]),
            ),
            None,
        ),
    ]


def fnv1a64(data: bytes) -> str:
    """The 64-bit FNV-1a hash of `data`, as 16 lowercase hex digits."""
    h = 0xCBF29CE484222325
    for byte in data:
        h = ((h ^ byte) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def golden_vectors(function: ca.Function, spec: Spec) -> list[Golden]:
    """`spec.golden_count` evaluations at inputs drawn from a generator seeded by the function's name.

    crc32 rather than `hash()`, which Python salts per process, so that the vectors are the same every run. A
    draw that the spec's sampler refuses, or where any output is not finite, is drawn again; a function that
    cannot fill its quota within `GOLDEN_ATTEMPTS` draws per vector is an error.
    """
    rng = random.Random(zlib.crc32(function.name().encode()))
    vectors: list[Golden] = []
    for _ in range(GOLDEN_ATTEMPTS * spec.golden_count):
        inputs = spec.draw(rng)
        golden = None if inputs is None else evaluate_finite(function, inputs)
        if golden is not None:
            vectors.append(golden)
            if len(vectors) == spec.golden_count:
                return vectors
    raise ValueError(
        f"{function.name()}: only {len(vectors)} of {spec.golden_count} golden vectors drawn in "
        f"{GOLDEN_ATTEMPTS * spec.golden_count} tries (the test scene fitted to the robot: codegen/golden_scene.py)"
    )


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
    specs = robot_specs(robot)
    # CasADi's C of each function: of the same model, with plain far-field factors (`obstacles.far_factor`).
    c_specs = {}
    layout = None
    if robot.navigates:
        layout = Layout.for_robot(robot)
        specs += navigation_specs(robot, layout)
        with obstacles.plain_far_factors():
            c_specs = {spec.name: spec for spec in navigation_specs(robot, layout)}
    else:
        print(
            f"{robot.name}: general joints without a [singularities] table: kinematics and dynamics functions "
            "only; the navigation functions and their parameter layout are skipped (docs/singularities.md)"
        )
    tapes, c_files, names = {}, {}, []
    for spec in specs:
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
            golden=golden_vectors(function, spec),
        )
        c_spec = c_specs.get(spec.name)
        c_function = (
            function
            if c_spec is None
            else make_function(function.name(), tuple(i.port for i in c_spec.inputs), c_spec.outputs)
        )
        c_files.update(casadi_c(c_function))
        print(f"{function.name():32} {count_operations(function):6} ops")
    prefix = robot.name.upper()
    constants = [
        (f"{prefix}_NQ", robot.nq, "number of joints"),
        (f"{prefix}_OBSTACLE_CAPACITY", robot.capacities.obstacles, "obstacle slots of the parameter vector"),
        (f"{prefix}_BAD_REGION_CAPACITY", robot.capacities.bad_regions, "bad-region slots of the parameter vector"),
        (
            f"{prefix}_FORCE_PROFILE_CAPACITY",
            robot.capacities.force_profile_points,
            "points of a tracking force profile the controller holds",
        ),
        (f"{prefix}_NP", layout.length if layout else None, "length of the navigation functions' parameter vector"),
        (f"{prefix}_N_SPHERES", len(robot.spheres), "spheres of the robot's volume (robot file [[spheres]])"),
    ]
    constants = [c for c in constants if c[1] is not None]
    entry = [
        ("name", dumps(robot.name)),
        ("file", dumps(repo_path(path))),
        ("file_fnv1a64", dumps(fnv1a64(path.read_bytes()))),
        ("constants", _lines([dumps({"name": n, "value": v, "doc": d}) for n, v, d in constants], 6)),
        ("functions", _lines([dumps(n) for n in names], 6)),
    ]
    if layout is not None:
        description = layout.describe()
        params = [
            ("len", str(description["len"])),
            ("blocks", _lines([dumps(block) for block in description["blocks"]], 8)),
        ]
        entry.append(("params", _object(params, 6)))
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


def model_constants() -> list[dict]:
    """The model's own numbers the runtime needs too, written once here: the generated crate exports them."""
    return [
        {
            "name": "N_NEWTON",
            "type": "usize",
            "value": surface.N_NEWTON,
            "doc": "Newton steps of the belt distance h (codegen/model/surface.py)",
        },
        {
            "name": "NEWTON_FLOOR",
            "type": "f64",
            "value": surface.NEWTON_FLOOR,
            "doc": "floor of the Newton iterate, t >= -NEWTON_FLOOR * a_min^2 (codegen/model/surface.py)",
        },
        {
            "name": "CENTRE_REGULARISER",
            "type": "f64",
            "value": surface.CENTRE_REGULARISER,
            "doc": "the isotropic term that keeps h finite at the ellipsoid's centre (codegen/model/surface.py)",
        },
    ]


def build_error(path: Path, error: Exception) -> str:
    """The one-line reason a robot file did not build, naming the file (the loader's errors name it already)
    and saying that nothing was written."""
    message = " ".join(str(error).split()) or type(error).__name__
    if not isinstance(error, ValueError):
        message = f"{type(error).__name__}: {message}"
    label = repo_path(path)
    if not message.startswith(label):
        message = f"{label}: {message}"
    return f"{message} (nothing written: fix {label} or move it out of the robots folder)"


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
    robots = []
    for path in robot_files:
        try:
            robots.append(build_robot(path))
        except Exception as e:  # noqa: BLE001 - one line naming the file, never a traceback
            print(f"error: {build_error(path, e)}", file=sys.stderr)
            return 1

    tapes = {name: text for r in robots for name, text in r.tapes.items()}
    index = [
        ("format", dumps("surfnav-index-1")),
        ("casadi_version", dumps(ca.__version__)),
        ("model_constants", _lines([dumps(c) for c in model_constants()], 2)),
        ("robots", _lines([r.index_entry for r in robots], 2)),
    ]
    tapes["index.json"] = _object(index, 0) + "\n"
    replace_outputs(args.out_tapes, (".json",), tapes)
    replace_outputs(args.out_c, (".c", ".h"), {name: text for r in robots for name, text in r.c_files.items()})
    return 0


if __name__ == "__main__":
    sys.exit(main())
