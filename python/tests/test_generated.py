"""`surfnav.generated`: the generated functions on NumPy arrays. A batch equals each row alone; the
navigation functions' gradients and Hessians equal finite differences of their values; the dynamics set
equals the single functions; the target's q* is the navigation function's minimum."""

import numpy as np
import pytest

import surfnav
from conftest import ROOT
from surfnav import generated as g

SCENARIO = surfnav.Scenario()
PARAMS = SCENARIO.params
RNG = np.random.default_rng(7)

# Each function with random arguments: q near the paper's start (inside the free space), rates, and the
# scenario's parameter vector.
def q_near(n, centre=None, spread=0.05):
    centre = SCENARIO.q0 if centre is None else centre
    return centre + spread * RNG.standard_normal((n, 6))


def arguments(name, n):
    args = {
        "q": q_near(n),
        "qd": 0.3 * RNG.standard_normal((n, 6)),
        "qdd": RNG.standard_normal((n, 6)),
        "f_t": 0.1 * RNG.standard_normal((n, 6)),
        "params": np.tile(PARAMS, (n, 1)),
        "p_d": PARAMS[g.PARAMS["target_surface_position"]] + 0.01 * RNG.standard_normal((n, 3)),
        "v_d": 0.01 * RNG.standard_normal((n, 3)),
        "a_d": 0.01 * RNG.standard_normal((n, 3)),
    }
    return args


SIGNATURES = {
    "puma560_fk": ("q",),
    "puma560_jacobian": ("q",),
    "puma560_inertia": ("q",),
    "puma560_coriolis": ("q", "qd"),
    "puma560_gravity": ("q",),
    "puma560_inverse_dynamics": ("q", "qd", "qdd"),
    "puma560_dynamics_set": ("q", "qd"),
    "puma560_frames": ("q",),
    "puma560_belt_distance": ("q", "params"),
    "puma560_nav_factors": ("q", "params"),
    "puma560_nav_approach": ("q", "qd", "f_t", "params"),
    "puma560_nav_surface": ("q", "qd", "f_t", "params"),
    "puma560_nav_tracking": ("q", "qd", "f_t", "params", "p_d", "v_d", "a_d"),
    "puma560_nav_approach_hessian": ("q", "params"),
    "puma560_nav_surface_hessian": ("q", "params"),
    "puma560_nav_tracking_hessian": ("q", "params", "p_d"),
}


def as_dict(value):
    return value if isinstance(value, dict) else {"": value}


def test_every_generated_function_is_exposed():
    exposed = {n for n in dir(g) if n.startswith("puma560_")}
    assert exposed == set(SIGNATURES)
    assert g.NQ == 6 and g.NP == PARAMS.shape[0] == 172


# Each robot's functions by their name without the robot's prefix.
FUNCTIONS = {name.removeprefix("puma560_") for name in SIGNATURES}


def test_every_robot_of_the_generated_crate_is_bound():
    # One entry per robot file the generated crate was made from, each with the same 16 functions.
    files = sorted(p.stem for p in (ROOT / "codegen" / "robots").glob("*.toml"))
    assert sorted(g.ROBOTS) == files
    for name, robot in g.ROBOTS.items():
        expected = sorted(f"{name}_{f}" for f in FUNCTIONS)
        assert robot["functions"] == expected
        assert all("Inputs:" in getattr(g, f).__doc__ for f in expected)
        assert robot["file"] == f"codegen/robots/{name}.toml"
        assert robot["nq"] == 6 and robot["np"] == 172
    assert g.ROBOTS["puma560"]["params"] == g.PARAMS


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_each_robots_generated_dynamics_equal_the_hand_written_model(name, tmp_path):
    # A copy of the robot file with one more comment line is a file the code was not generated from, so
    # surfnav.model evaluates it by the hand-written version: an independent computation of the same terms.
    copy = tmp_path / f"{name}.toml"
    copy.write_text((ROOT / "codegen" / "robots" / f"{name}.toml").read_text() + "\n# a copy\n")
    q = RNG.uniform(-np.pi, np.pi, (5, 6))
    qd, qdd = RNG.standard_normal((5, 6)), RNG.standard_normal((5, 6))
    hand = surfnav.model(q, qd, qdd, robot=copy)
    assert hand["implementation"] == "hand-written"
    fn = lambda f: getattr(g, f"{name}_{f}")
    for got, key in [
        (fn("fk")(q), "pose"),
        (fn("jacobian")(q), "jacobian"),
        (fn("inertia")(q), "inertia"),
        (fn("coriolis")(q, qd), "coriolis"),
        (fn("gravity")(q), "gravity"),
        (fn("inverse_dynamics")(q, qd, qdd), "tau"),
    ]:
        scale = max(1.0, np.abs(hand[key]).max())
        np.testing.assert_allclose(got, hand[key], rtol=0, atol=1e-10 * scale, err_msg=f"{name} {key}")


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_each_robots_navigation_gradient_equals_finite_differences(name):
    # Mode Φ of the robot's shipped scenario, near its start: ∇φ from the generated function against
    # central differences of its φ.
    scenario = surfnav.Scenario(ROOT / "scenarios" / f"{name}_melon.toml")
    params, q0 = scenario.params, scenario.q0
    zero = np.zeros(6)
    nav = getattr(g, f"{name}_nav_approach")
    phi = lambda q: nav(q, zero, zero, params)["phi"]
    out = nav(q0, zero, zero, params)
    assert 0.0 < out["phi"] < 1.0
    step = 1e-6
    fd = np.array([(phi(q0 + step * e) - phi(q0 - step * e)) / (2 * step) for e in np.eye(6)])
    np.testing.assert_allclose(out["grad"], fd, rtol=1e-5, atol=1e-9)
    np.testing.assert_allclose(out["f"], -params[g.ROBOTS[name]["params"]["gain_approach"]][0] * out["grad"], atol=1e-12)


@pytest.mark.parametrize("name", sorted(SIGNATURES))
def test_a_batch_equals_each_row_alone(name):
    fn = getattr(g, name)
    n = 5
    args = arguments(name, n)
    batch = as_dict(fn(*(args[a] for a in SIGNATURES[name])))
    for i in range(n):
        alone = as_dict(fn(*(args[a][i] for a in SIGNATURES[name])))
        assert alone.keys() == batch.keys()
        for key, value in alone.items():
            assert np.shape(batch[key]) == (n,) + np.shape(value), key
            np.testing.assert_array_equal(batch[key][i], value, err_msg=f"{name} {key} row {i}")
    # The parameter vector given once is broadcast over the batch: the same values.
    if "params" in SIGNATURES[name]:
        args["params"] = PARAMS
        once = as_dict(fn(*(args[a] for a in SIGNATURES[name])))
        for key in batch:
            np.testing.assert_array_equal(once[key], batch[key])


def test_scalars_are_floats_for_one_row_and_arrays_for_a_batch():
    one = g.puma560_nav_surface(SCENARIO.q0, np.zeros(6), np.zeros(6), PARAMS)
    assert isinstance(one["phi"], float) and isinstance(one["h"], float)
    assert one["grad"].shape == (6,)
    many = g.puma560_nav_surface(q_near(3), np.zeros(6), np.zeros(6), PARAMS)
    assert many["phi"].shape == (3,) and many["grad"].shape == (3, 6)


def central_difference(f, q, h):
    out = []
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = h
        out.append((f(q + dq) - f(q - dq)) / (2 * h))
    return np.stack(out, axis=-1)


NAVIGATION = {
    "approach": (g.puma560_nav_approach, g.puma560_nav_approach_hessian),
    "surface": (g.puma560_nav_surface, g.puma560_nav_surface_hessian),
    "tracking": (g.puma560_nav_tracking, g.puma560_nav_tracking_hessian),
}


def to_base(p_world):
    """World-frame points (the log's) in the robot's base frame (the generated functions')."""
    base = SCENARIO.base
    return (np.asarray(p_world) - base[:3, 3]) @ base[:3, :3]


@pytest.mark.parametrize("mode", sorted(NAVIGATION))
def test_gradient_and_hessian_equal_finite_differences(mode, paper_run):
    nav, hessian = NAVIGATION[mode]
    zeros = np.zeros(6)
    # States of the paper's run in that mode: inside the free space, where 0 ≤ φ < 1.
    rows = np.flatnonzero(paper_run.mode == mode)
    for i in rows[:: max(1, len(rows) // 4)][:4]:
        q = paper_run.q[i]
        # Tracking: along the reference the run tracked at that time, at rest.
        more = (to_base(paper_run.reference[i]), np.zeros(3), np.zeros(3)) if mode == "tracking" else ()

        def phi(x):
            return nav(x, zeros, zeros, PARAMS, *more)["phi"]

        def grad(x):
            return nav(x, zeros, zeros, PARAMS, *more)["grad"]

        out = nav(q, zeros, zeros, PARAMS, *more)
        assert 0 <= out["phi"] < 1, (mode, i)
        scale = np.abs(out["grad"]).max()
        np.testing.assert_allclose(
            central_difference(phi, q, 1e-6), out["grad"], rtol=1e-5, atol=1e-6 * scale
        )
        hess = hessian(q, PARAMS, *more[:1])
        np.testing.assert_array_equal(hess, hess.T)
        np.testing.assert_allclose(
            central_difference(grad, q, 1e-5), hess, rtol=1e-4, atol=1e-5 * np.abs(hess).max()
        )


def test_the_field_is_minus_k_times_the_gradient_outside_the_belt():
    # f = −K(∇φ − F_T): with F_T = 0 and the paper's field (no speed bound in the generated function).
    q = SCENARIO.q0
    out = g.puma560_nav_approach(q, np.zeros(6), np.zeros(6), PARAMS)
    k = PARAMS[g.PARAMS["gain_approach"]][0]
    np.testing.assert_allclose(out["f"], -k * out["grad"], rtol=1e-12, atol=1e-15)


def test_q_star_is_the_minimum_of_mode_bs_navigation_function():
    q_star = SCENARIO.q_star
    out = g.puma560_nav_surface(q_star, np.zeros(6), np.zeros(6), PARAMS)
    # There the end effector is at p_d2 (base frame), where φ_B nearly vanishes (p_d2 lies on g′ within
    # the convergence tolerance, so γ_B is not exactly 0), and φ_B rises all round.
    p = g.puma560_fk(q_star)[:3, 3]
    np.testing.assert_allclose(p, PARAMS[g.PARAMS["target_surface_position"]], atol=1e-9)
    assert out["phi"] < 1e-6
    delta = PARAMS[g.PARAMS["delta"]][0]
    assert g.puma560_belt_distance(q_star, PARAMS)["h"] == pytest.approx(delta, abs=1e-3)
    # Round it (small steps: the arm is pressed on the surface there, and a step into it leaves the free
    # space, where φ is not defined and comes out NaN).
    others = g.puma560_nav_surface(q_near(20, q_star, 0.003), np.zeros(6), np.zeros(6), PARAMS)["phi"]
    assert np.isfinite(others).sum() >= 10
    assert (others[np.isfinite(others)] > 10 * out["phi"]).all()


def test_the_dynamics_set_equals_the_single_functions():
    q, qd, qdd = q_near(6), RNG.standard_normal((6, 6)), RNG.standard_normal((6, 6))
    d = g.puma560_dynamics_set(q, qd)
    np.testing.assert_allclose(d["b"], g.puma560_inertia(q), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(d["c"], g.puma560_coriolis(q, qd), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(d["g"], g.puma560_gravity(q), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(d["t_ee"], g.puma560_fk(q), rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(d["j"], g.puma560_jacobian(q), rtol=1e-13, atol=1e-13)
    tau = np.einsum("nij,nj->ni", d["b"], qdd) + d["c"] + d["g"]
    np.testing.assert_allclose(g.puma560_inverse_dynamics(q, qd, qdd), tau, rtol=1e-10, atol=1e-10)
    frames = g.puma560_frames(q)
    np.testing.assert_array_equal(frames["t_ee"], g.puma560_fk(q))
    np.testing.assert_allclose(g.puma560_belt_distance(q, PARAMS)["p"], d["t_ee"][:, :3, 3], atol=1e-14)
    # The same functions as surfnav.model's (the generated PUMA-560): bit for bit.
    m = surfnav.model(q, qd, qdd)
    np.testing.assert_array_equal(m["pose"], g.puma560_fk(q))
    np.testing.assert_array_equal(m["inertia"], g.puma560_inertia(q))
    np.testing.assert_array_equal(m["tau"], g.puma560_inverse_dynamics(q, qd, qdd))


def test_the_factors_are_those_of_a_free_start():
    f = g.puma560_nav_factors(SCENARIO.q0, PARAMS)
    for key in ("beta_obstacles", "beta_surface", "beta_bad_regions", "beta_singular", "beta_joint_limits", "beta_0"):
        assert 0 < f[key] <= 1, key
    assert f["h"] > 2 * PARAMS[g.PARAMS["delta"]][0]  # p(0) is outside the belt


def test_the_params_layout_covers_the_vector():
    covered = np.zeros(g.NP, dtype=int)
    for name, where in g.PARAMS.items():
        if isinstance(where, slice):
            covered[where] += 1
        else:
            span = where["slots"] * where["stride"]
            covered[where["offset"] : where["offset"] + span] += 1
    np.testing.assert_array_equal(covered, 1)
