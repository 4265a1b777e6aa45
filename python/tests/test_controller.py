"""surfnav.Controller, the library's controller one period at a time, replays a logged run: fed the plant
states of `surfnav.run`'s log and the wrench of its contact, it gives the logged torques back."""

import numpy as np
import pytest

import surfnav

from conftest import PAPER


def outward_normals(points, centre, axes, rotation):
    """The outward normals of an ellipsoid at the foot points of `points` (N, 3) inside it, by bisection
    on each foot point's Lagrange multiplier λ ∈ (−min(a)², 0), all points at once (independent of the
    library's solver)."""
    x = (np.asarray(points) - centre) @ rotation
    lo = np.full(len(x), -np.min(axes) ** 2)
    hi = np.zeros(len(x))
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        f = np.sum((axes * x / (axes**2 + mid[:, None])) ** 2, axis=1) - 1.0
        lo, hi = np.where(f > 0, mid, lo), np.where(f > 0, hi, mid)
    lam = 0.5 * (lo + hi)
    foot = axes**2 * x / (axes**2 + lam[:, None])
    normal = foot / axes**2
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    return normal @ rotation.T


def test_controller_replays_the_logged_torques(paper_run):
    """The wrench is rebuilt from the log (−f_n along the outward normal at the end effector's foot point,
    frictionless, no moment), the normal by an independent bisection; the torques agree to 1e-12 N·m and
    the modes period by period."""
    scenario = surfnav.Scenario(str(PAPER))
    controller = surfnav.Controller(scenario)
    s = surfnav._surfnav.plant_description(scenario)["surface"]
    base = scenario.base
    p_base = (paper_run.p - base[:3, 3]) @ base[:3, :3]
    wrenches = np.zeros((len(paper_run), 6))
    touching = paper_run.force > 0
    normals = outward_normals(p_base[touching], s["centre"], s["semi_axes"], s["rotation"])
    wrenches[touching, :3] = -paper_run.force[touching, None] * normals
    worst = 0.0
    for k in range(len(paper_run)):
        tau = controller.step(paper_run.t[k], paper_run.q[k], paper_run.qd[k], wrenches[k])
        assert controller.status["mode"] == paper_run.mode[k], f"period {k}"
        worst = max(worst, np.abs(tau - paper_run.tau[k]).max())
    print(f"worst |τ − τ_logged| over {len(paper_run)} periods: {worst:.2e} N·m")
    assert worst <= 1e-12
    assert controller.mode == "tracking"
    assert controller.events["first_switch"] == pytest.approx(paper_run.events["first_switch"])
    assert not controller.done(paper_run.t[0])
    assert controller.done(paper_run.t[-1] + 1e-3)


def test_controller_refuses_bad_shapes_and_answers_bad_readings_with_its_safe_torque():
    controller = surfnav.Controller()
    q0 = surfnav.Scenario().q0
    with pytest.raises(surfnav.SurfnavError, match=r"q: expected shape \(6,\), got \(5,\)"):
        controller.step(0.0, q0[:5], np.zeros(6))
    with pytest.raises(surfnav.SurfnavError, match="wrench: expected 6 numbers"):
        controller.step(0.0, q0, np.zeros(6), "no")
    q = q0.copy()
    q[2] = np.nan
    tau = controller.step(0.0, q, np.zeros(6), np.zeros(6))
    assert np.isfinite(tau).all()
    assert controller.status["mode"] == "fault" and "non-finite" in " ".join(controller.status["faults"])
