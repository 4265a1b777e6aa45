"""The scene of a scenario as MJCF: the robot of its robot file (DH or general joints), the surface, the
obstacles, the bad regions (drawn only) and a small tool-tip geom, in the robot's base frame (MuJoCo's world
is the base frame; the log and the summary are turned into the scenario's world frame by the library).

``scene(scenario)`` is the XML, ``model(scenario)`` the compiled ``mujoco.MjModel`` the runner uses, with
the values the XML cannot carry set after compiling (docs/mujoco.md): the robot file's exact inertias where
MuJoCo's compiler refuses them, and the contact gain, which needs the compiled tip body's inverse weight.
"""

from __future__ import annotations

from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

import mujoco
import numpy as np

from .. import _surfnav

#: The tool-tip geom's radius, m. With the tuned contact it acts as its centre point (``Options``); with
#: the default contact it is small, so that tilted it touches little before the tool point would.
TIP_RADIUS = 0.001
#: The impedance of the tuned contact: MuJoCo's smallest (mjMINIMP), so that the constraint is a spring of
#: the gain below and nothing of the solver's own stiffness.
TUNED_IMPEDANCE = 1e-4
#: MuJoCo's smallest mass and inertia of a moving body (mjMINVAL): a link below it gets a stand-in in the XML.
MIN_VALUE = 1e-15
#: The viscous gain of the tuned contact's friction inside its Coulomb cone, N·s/m: μ f_n / v_s at μ = 0.3,
#: f_n = 5 N and a v_s of 10 mm/s, above which MuJoCo's soft friction saturates as Coulomb's μ f_n. Its
#: elliptic cone projects the contact's unconstrained force onto the cone, so a friction demand b·v far
#: outside it raises the normal force, whatever the depth: at the own plant's v_s = 1 mm/s (1500 N·s/m) that
#: exceeded F^d at the tracking speeds, and the force loop, reading it, lifted the tool off the surface
#: (docs/mujoco.md, "Contact").
FRICTION_VISCOSITY = 150.0

# contype/conaffinity bits: the arm's geoms (1) and the tool tip (2) against the obstacles (1|2) and the
# surface (1; the tip meets it through its own <pair>). Nothing else collides: no self-collision, as in the
# own plant's monitor.
ARM, TIP = 1, 2


@dataclass(frozen=True)
class Options:
    """How the MuJoCo plant is made (docs/mujoco.md, "Contact" and "What only an engine of its own has").

    - ``contact``: ``"tuned"`` (the own plant's spring: K·depth of the tip's centre, with the surface's
      stiffness of ``[disturbances.contact]``) or ``"default"`` (MuJoCo's default soft contact of the tip
      sphere, whose stiffness is not the controller's K_e).
    - ``friction``: Coulomb μ on the surface (``condim`` 3); ``None``: ``[disturbances.contact] friction``
      (frictionless without it, as the own plant).
    - ``links``: ``"spheres"`` (the robot file's, the controller's model) or ``"capsules"`` (each link's
      consecutive spheres joined into capsules of the larger radius: a shape the controller does not know).
    - ``substeps``: MuJoCo RK4 steps per control period; ``None``: the scenario's ``control.substeps``
      (the own plant's physics step).

    The scenario's ``[disturbances]`` (noise, faults, delays, lost readings, joint friction and ripple,
    the model error's plant robot, the contact's stiffness, damping and friction) act on a MuJoCo run
    through the library's loop and the plant description, as on the own plant: they are no options here.
    """

    contact: str = "tuned"
    friction: float | None = None
    links: str = "spheres"
    substeps: int | None = None

    def __post_init__(self):
        if self.contact not in ("tuned", "default"):
            raise ValueError(f"contact: expected 'tuned' or 'default', got {self.contact!r}")
        if self.links not in ("spheres", "capsules"):
            raise ValueError(f"links: expected 'spheres' or 'capsules', got {self.links!r}")
        if self.friction is not None and not (np.isfinite(self.friction) and self.friction >= 0):
            raise ValueError(f"friction: expected a finite μ >= 0, got {self.friction!r}")
        if self.substeps is not None and not (isinstance(self.substeps, int) and self.substeps >= 1):
            raise ValueError(f"substeps: expected an integer >= 1, got {self.substeps!r}")


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in np.ravel(values))


def rotation_rpy(rpy) -> np.ndarray:
    """R = Rz(yaw)·Ry(pitch)·Rx(roll), the robot file's convention (URDF's)."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def _quat(rotation) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(rotation, dtype=float).ravel())
    return q


def link_transforms(robot: dict) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """Per link i: frame i in frame i−1 at q = 0 (rotation, translation) and joint i's axis and a point on it
    in frame i. DH (standard): Rz(q + offset)·Tz(d)·Tx(a)·Rx(α), so joint i turns about z of frame i−1
    through its origin; general (URDF): the origin, then the rotation about ``axis`` at frame i's origin."""
    out = []
    for link in robot["links"]:
        if link["dh"]:
            ct, st = np.cos(link["offset"]), np.sin(link["offset"])
            ca, sa = np.cos(link["alpha"]), np.sin(link["alpha"])
            rotation = np.array([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0, sa, ca]])
            translation = np.array([link["a"] * ct, link["a"] * st, link["d"]])
            axis = rotation.T @ np.array([0.0, 0.0, 1.0])
            point = -rotation.T @ translation
        else:
            rotation = rotation_rpy(link["origin_rpy"])
            translation = np.asarray(link["origin_xyz"], dtype=float)
            axis = np.asarray(link["axis"], dtype=float) / np.linalg.norm(link["axis"])
            point = np.zeros(3)
        out.append((rotation, translation, axis, point))
    return out


def principal_inertia(inertia) -> tuple[np.ndarray, np.ndarray]:
    """The principal moments and the rotation of the principal axes (columns, right-handed) of a 3×3
    inertia tensor."""
    moments, axes = np.linalg.eigh(np.asarray(inertia, dtype=float))
    if np.linalg.det(axes) < 0:
        axes[:, 2] = -axes[:, 2]
    return moments, axes


def accepted_by_compiler(mass: float, moments) -> bool:
    """Whether MuJoCo's compiler takes this body's mass and principal moments as they are: positive, and
    each at most the sum of the other two (the triangle inequality of a rigid body)."""
    a, b, c = moments
    return mass >= MIN_VALUE and min(moments) >= MIN_VALUE and a + b >= c and b + c >= a and a + c >= b


def _capsules(spheres: list[dict]) -> list[tuple[str, str]]:
    """Each run of consecutive spheres of one link as capsules of the larger radius between centres (a lone
    sphere stays one): (type, attributes)."""
    geoms = []
    for k, s in enumerate(spheres):
        following = spheres[k + 1] if k + 1 < len(spheres) else None
        previous = spheres[k - 1] if k > 0 else None
        if following is not None and following["link"] == s["link"]:
            radius = max(s["radius"], following["radius"])
            geoms.append(("capsule", f'fromto="{_fmt(s["center"])} {_fmt(following["center"])}" size="{radius!r}"'))
        elif previous is None or previous["link"] != s["link"]:
            geoms.append(("sphere", f'pos="{_fmt(s["center"])}" size="{s["radius"]!r}"'))
    return geoms


def _geoms_of_link(robot: dict, i: int, links: str) -> list[str]:
    """The collision geoms of link i (1-based) as XML lines."""
    spheres = [s for s in robot["spheres"] if s["link"] == i]
    if links == "spheres":
        shapes = [("sphere", f'pos="{_fmt(s["center"])}" size="{s["radius"]!r}"') for s in spheres]
    else:
        shapes = _capsules(spheres)
    return [
        f'<geom name="link{i}_{kind}{k}" type="{kind}" {attrs} contype="{ARM}" conaffinity="0" '
        f'group="1" rgba="0.55 0.6 0.7 0.6"/>'
        for k, (kind, attrs) in enumerate(shapes)
    ]


def _ellipsoid(name: str, e: dict, attrs: str) -> str:
    return (
        f'<geom name="{name}" type="ellipsoid" size="{_fmt(e["semi_axes"])}" pos="{_fmt(e["centre"])}" '
        f'quat="{_fmt(_quat(e["rotation"]))}" {attrs}/>'
    )


def substeps_of(description: dict, options: Options) -> int:
    """MuJoCo steps per control period: the option's, else the scenario's ``control.substeps``."""
    return description["substeps"] if options.substeps is None else options.substeps


def friction_of(description: dict, options: Options) -> float:
    """μ of the surface: the option's, else ``[disturbances.contact] friction`` (0 without it)."""
    return description["surface"]["friction"] if options.friction is None else options.friction


def scene_xml(description: dict, options: Options = Options(), contact_gain: tuple[float, float] | None = None) -> str:
    """The MJCF of a plant description (``surfnav._surfnav.plant_description``) with ``options``;
    ``contact_gain``: the tuned contact's (stiffness, damping, friction) acceleration gains, which ``model`` computes
    from the compiled model (placeholders before)."""
    robot = description["robot"]
    dt = 1.0 / description["rate_hz"] / substeps_of(description, options)
    mu = friction_of(description, options)
    lines = [
        f'<mujoco model={quoteattr("surfnav-" + description["name"])}>',
        "  <!-- Generated by surfnav.mujoco.scene from the scenario and its robot file (docs/mujoco.md); MuJoCo's",
        "       world is the robot's base frame. Where a link's inertia is a stand-in (noted below), and for the",
        "       tip's contact gain, surfnav.mujoco.model() sets the robot file's values after compiling. -->",
        '  <compiler angle="radian" autolimits="true"/>',
        # RK4 like the own plant; the convex collider native, tight (docs/mujoco.md, "Integrator").
        f'  <option timestep="{dt!r}" integrator="RK4" gravity="{_fmt(robot["gravity"])}" cone="elliptic" '
        'ccd_tolerance="1e-10" ccd_iterations="200">',
        '    <flag nativeccd="enable"/>',
        "  </option>",
        "  <worldbody>",
        '    <light pos="0 0 3" dir="0 0 -1"/>',
        _ellipsoid("surface", description["surface"], f'contype="0" conaffinity="{ARM}" rgba="0.9 0.75 0.4 0.5"'),
    ]
    for k, o in enumerate(description["obstacles"]):
        lines.append("    " + _ellipsoid(f"obstacle{k}", o, f'contype="0" conaffinity="{ARM | TIP}" rgba="0.8 0.2 0.2 0.6"'))
    for k, b in enumerate(description["bad_regions"]):
        lines.append(
            f'    <site name="bad_region{k}" type="sphere" size="{b["radius"]!r}" pos="{_fmt(b["centre"])}" '
            'rgba="1 0 0 0.3"/>'
        )
    indent = "    "
    closing = []
    for i, (link, (rotation, translation, axis, point)) in enumerate(zip(robot["links"], link_transforms(robot)), 1):
        lines.append(f'{indent}<body name="link{i}" pos="{_fmt(translation)}" quat="{_fmt(_quat(rotation))}">')
        indent += "  "
        # Unlimited: the joint limits are the controller's to keep; the runner counts a joint beyond one.
        lines.append(
            f'{indent}<joint name="joint{i}" type="hinge" axis="{_fmt(axis)}" pos="{_fmt(point)}" '
            f'armature="{link["armature"]!r}" limited="false"/>'
        )
        moments, axes = principal_inertia(link["inertia"])
        if accepted_by_compiler(link["mass"], moments):
            mass, diag, note = link["mass"], moments, ""
        else:
            # A stand-in the compiler takes; model() sets the robot file's mass and moments after compiling.
            mass = max(link["mass"], 1e-6)
            diag = np.full(3, max(moments.max(), 1e-6))
            note = " <!-- stand-in: the robot file's inertia is set after compiling -->"
        lines.append(
            f'{indent}<inertial pos="{_fmt(link["com"])}" quat="{_fmt(_quat(axes))}" mass="{mass!r}" '
            f'diaginertia="{_fmt(diag)}"/>{note}'
        )
        lines.extend(indent + g for g in _geoms_of_link(robot, i, options.links))
        closing.append(indent[:-2] + "</body>")
    tool = robot["tool"]
    lines += [
        # Welded to the last link and massless: its force/torque sensor reads the tip's contact alone.
        f'{indent}<body name="tool" pos="{_fmt(tool["translation"])}" quat="{_fmt(_quat(rotation_rpy(tool["rpy"])))}">',
        f'{indent}  <site name="tool" size="0.004"/>',
        # Tuned: centred on the tool point, which alone touches (point contact). Default: its surface at the
        # tool point (the centre r back along the tool axis z), so that contact starts where the tool point
        # reaches g, as the controller's ε⊥ assumes.
        f'{indent}  <geom name="tip" type="sphere" size="{TIP_RADIUS!r}" '
        f'pos="0 0 {0.0 if options.contact == "tuned" else -TIP_RADIUS!r}" contype="{TIP}" conaffinity="0" '
        'mass="0" rgba="0.1 0.8 0.1 1"/>',
        f"{indent}</body>",
    ]
    lines += reversed(closing)
    lines.append("  </worldbody>")
    condim = 3 if mu > 0 else 1
    if options.contact == "tuned":
        k, b, bf = contact_gain if contact_gain is not None else (1.0, 0.0, 1.0)
        # Point contact of the tip's centre: a negative margin with a gap as large (docs/mujoco.md, "Contact").
        pair = (
            f'margin="{-TIP_RADIUS!r}" gap="{TIP_RADIUS!r}" solref="{-k!r} {-b!r}" '
            f'solimp="{TUNED_IMPEDANCE!r} {TUNED_IMPEDANCE!r} 0.001 0.5 2"'
        )
        if condim == 3:
            pair += f' solreffriction="-1 {-bf!r}"'
    else:
        pair = ""
    friction = f' friction="{mu!r} {mu!r} 0.005 0.0001 0.0001"' if condim == 3 else ""
    lines += [
        "  <contact>",
        f'    <pair name="tip_surface" geom1="tip" geom2="surface" condim="{condim}"{friction} {pair}/>',
        "  </contact>",
        "  <actuator>",
    ]
    for i, link in enumerate(robot["links"], 1):
        lines.append(f'    <motor name="joint{i}" joint="joint{i}" gear="1" ctrlrange="{-link["tau_max"]!r} {link["tau_max"]!r}"/>')
    lines += [
        "  </actuator>",
        "  <sensor>",
        '    <force name="tool_force" site="tool"/>',
        '    <torque name="tool_torque" site="tool"/>',
        "  </sensor>",
        "</mujoco>",
    ]
    return "\n".join(lines) + "\n"


def _description(scenario) -> dict:
    if isinstance(scenario, dict):
        return scenario
    return _surfnav.plant_description(scenario)


def _set_exact_inertias(m: mujoco.MjModel, robot: dict) -> None:
    """The robot file's masses and inertias in the compiled model (body i+1 is link i+1)."""
    for i, link in enumerate(robot["links"], 1):
        moments, axes = principal_inertia(link["inertia"])
        body = m.body(f"link{i}").id
        m.body_mass[body] = link["mass"]
        m.body_inertia[body] = moments
        m.body_iquat[body] = _quat(axes)
        m.body_ipos[body] = link["com"]


def contact_gains(m: mujoco.MjModel, stiffness: float, damping: float) -> tuple[float, float, float]:
    """The acceleration gains of MuJoCo's negative ``solref`` that make the tuned contact a spring of
    ``stiffness`` N/m and a damper of ``damping`` N·s/m, and of ``solreffriction`` that make its friction
    viscous at ``FRICTION_VISCOSITY`` inside the cone: with impedance d, the force is
    gain·depth / ((1 − d)·Â), Â the tip body's translational inverse weight (``body_invweight0``)."""
    inverse_weight = m.body_invweight0[m.body("tool").id][0]
    scale = inverse_weight * (1.0 - TUNED_IMPEDANCE)
    return stiffness * scale, damping * scale, FRICTION_VISCOSITY * scale


@dataclass
class Scene:
    """A compiled scene: the model, its XML (as written to ``mjcf.xml``), the description and options."""

    model: mujoco.MjModel
    xml: str
    description: dict
    options: Options


def build(scenario=None, options: Options = Options()) -> Scene:
    """The compiled scene of ``scenario`` (as ``surfnav.run`` takes it, or a plant description)."""
    description = _description(scenario)
    m = mujoco.MjModel.from_xml_string(scene_xml(description, options))
    _set_exact_inertias(m, description["robot"])
    data = mujoco.MjData(m)
    mujoco.mj_setConst(m, data)
    gains = None
    if options.contact == "tuned":
        surface = description["surface"]
        gains = contact_gains(m, surface["plant_stiffness"], surface["damping"])
        pair = m.pair("tip_surface").id
        m.pair_solref[pair] = [-gains[0], -gains[1]]
        m.pair_solreffriction[pair] = [-1.0, -gains[2]]
    return Scene(model=m, xml=scene_xml(description, options, gains), description=description, options=options)


def scene(scenario=None, options: Options = Options()) -> str:
    """The MJCF of ``scenario``'s scene (module documentation)."""
    return build(scenario, options).xml


def model(scenario=None, options: Options = Options()) -> mujoco.MjModel:
    """The compiled ``mujoco.MjModel`` of ``scenario``'s scene, as the runner uses it (module
    documentation)."""
    return build(scenario, options).model
