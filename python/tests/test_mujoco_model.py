"""The MuJoCo scene against the generated model: MuJoCo's own mass matrix and bias force (mj_fullM,
qfrc_bias) on the exported model equal the generated B and C q̇ + g, its tool site the generated forward
kinematics, for the PUMA-560 (DH) and the UR5 (general joints); and the tuned contact presses with K·depth."""

import mujoco
import numpy as np
import pytest

import surfnav
from surfnav.mujoco import export as mjscene
from surfnav.mujoco.plant import Plant

from conftest import ROOT

ROBOTS = [
    ("puma560", ROOT / "scenarios" / "paper.toml", "puma560"),
    ("ur5", ROOT / "scenarios" / "ur5_melon.toml", "ur5"),
]


@pytest.mark.parametrize("name, scenario, robot", ROBOTS, ids=[r[0] for r in ROBOTS])
def test_mujoco_dynamics_and_kinematics_equal_the_generated_model(name, scenario, robot):
    m = mjscene.model(scenario)
    d = mujoco.MjData(m)
    rng = np.random.default_rng(27)
    q = rng.uniform(-np.pi, np.pi, (50, 6))
    qd = rng.uniform(-3.0, 3.0, (50, 6))
    generated = surfnav.model(q, qd=qd, robot=robot)
    assert generated["implementation"] == "generated"
    site = m.site("tool").id
    worst = {"inertia": 0.0, "bias": 0.0, "position": 0.0, "rotation": 0.0}
    for k in range(len(q)):
        d.qpos[:], d.qvel[:] = q[k], qd[k]
        mujoco.mj_forward(m, d)
        inertia = np.zeros((6, 6))
        mujoco.mj_fullM(m, d, inertia)
        np.testing.assert_allclose(inertia, generated["inertia"][k], rtol=0, atol=1e-8)
        bias = generated["coriolis"][k] + generated["gravity"][k]
        np.testing.assert_allclose(d.qfrc_bias, bias, rtol=0, atol=1e-8)
        pose = generated["pose"][k]
        np.testing.assert_allclose(d.site_xpos[site], pose[:3, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(d.site_xmat[site].reshape(3, 3), pose[:3, :3], rtol=0, atol=1e-12)
        worst["inertia"] = max(worst["inertia"], np.abs(inertia - generated["inertia"][k]).max())
        worst["bias"] = max(worst["bias"], np.abs(d.qfrc_bias - bias).max())
        worst["position"] = max(worst["position"], np.abs(d.site_xpos[site] - pose[:3, 3]).max())
        worst["rotation"] = max(worst["rotation"], np.abs(d.site_xmat[site].reshape(3, 3) - pose[:3, :3]).max())
    print(f"{name}: worst |M − B| {worst['inertia']:.2e}, |bias − (Cq̇ + g)| {worst['bias']:.2e}, "
          f"tool site {worst['position']:.2e} m, {worst['rotation']:.2e}")


def test_the_puma_inertias_the_compiler_refuses_are_set_exactly():
    """Links 1 (massless) and 3 (its moments break the triangle inequality) get a stand-in in the XML and
    the robot file's values in the model."""
    xml = mjscene.scene(ROOT / "scenarios" / "paper.toml")
    assert xml.count("stand-in: the robot file's inertia") == 2
    m = mjscene.model(ROOT / "scenarios" / "paper.toml")
    assert m.body_mass[m.body("link1").id] == 0.0
    np.testing.assert_allclose(sorted(m.body_inertia[m.body("link3").id]), [0.0125, 0.066, 0.086], rtol=1e-15)


def exact_signed_distance(p, centre, axes, rotation):
    """The signed distance of p to an ellipsoid and the outward normal at its foot point, by bisection on
    the foot point's Lagrange multiplier (independent of the library's solver)."""
    x = rotation.T @ (np.asarray(p) - centre)
    inside = np.sum((x / axes) ** 2) < 1.0

    def f(lam):
        return np.sum((axes * x / (axes**2 + lam)) ** 2) - 1.0

    lo, hi = (-np.min(axes) ** 2, 0.0) if inside else (0.0, 1.0)
    while not inside and f(hi) > 0:
        hi *= 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if (f(mid) > 0) == True:  # noqa: E712
            lo = mid
        else:
            hi = mid
    lam = 0.5 * (lo + hi)
    foot = axes**2 * x / (axes**2 + lam)
    normal = foot / axes**2
    normal /= np.linalg.norm(normal)
    distance = np.linalg.norm(x - foot) * (-1.0 if inside else 1.0)
    return distance, rotation @ normal


@pytest.mark.parametrize("name, stiffness", [("paper.toml", 1e3), ("stiff_surface.toml", 1e5)])
def test_the_tuned_contact_presses_with_the_surface_stiffness(name, stiffness):
    """At q*, the end effector is inside g by about ε⊥ = F^d/K_e: the tip's contact force is K_e·depth
    within 1 % (the depth from an independent foot-point solve),
    along the outward normal, and the force/torque sensor reads the force the end effector exerts on the
    surface (−f_n N, no moment) in the base frame."""
    scenario = surfnav.Scenario(str(ROOT / "scenarios" / name))
    plant = Plant(mjscene.build(scenario))
    description = plant.scene.description
    assert description["surface"]["plant_stiffness"] == stiffness
    d = plant.data
    d.qpos[:] = scenario.q_star
    d.qvel[:] = 0.0
    mujoco.mj_forward(plant.model, d)
    s = description["surface"]
    distance, normal = exact_signed_distance(plant.end_effector(), s["centre"], s["semi_axes"], s["rotation"])
    depth = -distance
    assert 0 < depth < 0.01
    expected = stiffness * depth
    print(f"{name}: depth {depth * 1e3:.4f} mm, K·depth {expected:.5f} N, MuJoCo {plant.normal_force():.5f} N "
          f"({(plant.normal_force() / expected - 1) * 100:+.4f} %)")
    assert plant.normal_force() == pytest.approx(expected, rel=0.01)
    wrench = plant.wrench()
    np.testing.assert_allclose(wrench[:3], -plant.normal_force() * normal, rtol=0, atol=0.01 * expected)
    np.testing.assert_allclose(wrench[3:], 0.0, atol=1e-6)


def test_the_tuned_contact_is_the_tip_centre_point():
    """Out of the surface by less than the tip's radius there is no force: the tip acts as its centre."""
    scenario = surfnav.Scenario(str(ROOT / "scenarios" / "paper.toml"))
    plant = Plant(mjscene.build(scenario))
    d = plant.data
    # q* lifted: the end effector just outside g, by under the tip's radius.
    d.qpos[:] = scenario.q_star
    mujoco.mj_forward(plant.model, d)
    s = plant.scene.description["surface"]
    for dq in np.linspace(0.0, 0.05, 501):
        d.qpos[1] = scenario.q_star[1] - dq
        mujoco.mj_forward(plant.model, d)
        distance, _ = exact_signed_distance(plant.end_effector(), s["centre"], s["semi_axes"], s["rotation"])
        if 0 < distance < mjscene.TIP_RADIUS:
            assert plant.normal_force() == 0.0
            return
    pytest.fail("no configuration with the end effector within the tip's radius outside g")


def test_mujoco_counts_what_the_issue_calls_a_collision():
    """On the paper's scene with an obstacle moved onto link 3's first sphere and a bad region onto the
    tool point at q(0): the initial state is in collision with both, judged on MuJoCo's own contacts; a
    joint beyond its limit counts too; the scene as it is has none."""
    scenario = surfnav.Scenario(str(ROOT / "scenarios" / "paper.toml"))
    description = surfnav._surfnav.plant_description(scenario)
    clean = Plant(mjscene.build(description))
    assert clean.collision_steps == 0
    m, d = clean.model, clean.data
    sphere = next(s for s in description["robot"]["spheres"] if s["link"] == 3)
    body = m.body("link3").id
    centre = d.xpos[body] + d.xmat[body].reshape(3, 3) @ np.asarray(sphere["center"])
    tool = clean.end_effector()
    moved = dict(description)
    moved["obstacles"] = [dict(description["obstacles"][0], centre=centre)] + description["obstacles"][1:]
    moved["bad_regions"] = [{"centre": tool, "radius": 0.01}]
    plant = Plant(mjscene.build(moved))
    assert plant.collision_steps == 1
    assert set(plant.collision_kinds) == {"arm–obstacle 0", "end effector–bad region 0"}
    clean.data.qpos[0] = description["robot"]["links"][0]["q_limits"][1] + 0.01
    mujoco.mj_forward(clean.model, clean.data)
    clean.check()
    assert clean.collision_kinds == {"joint 1 beyond its limit": 1}
