"""`surfnav.model` against `surfnav model --json`, for one state and a batch, with the generated code and
with the hand-written version (a robot file the code was not generated from)."""

import json

import numpy as np
import pytest

import surfnav
from conftest import INVALID, ROOT

STATES = [
    ([0, 0.785398, -3.141593, 0, 0.785398, 0], [0.1, -0.2, 0.3, 0.4, -0.5, 0.6], [1, 2, 3, 4, 5, 6]),
    ([0.3, -0.4, 0.2, 1.1, -0.7, 2.0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]),
    ([-1.2, 0.5, -2.5, -0.3, 1.4, -1.0], [-1, 0.5, 0.25, -2, 1, 3], [-3, 0.5, 1, 2, -1, 0.1]),
]
MATRICES = ("pose", "jacobian", "inertia")
VECTORS = ("coriolis", "gravity", "tau")


def csv_of(values):
    return ",".join(repr(float(v)) for v in values)


def cli_model(cli, q, qd, qdd, *flags):
    done = cli("model", "--q", csv_of(q), "--qd", csv_of(qd), "--qdd", csv_of(qdd), "--json", *flags)
    return json.loads(done.stdout)


def assert_same_terms(py, expected, i=None):
    for key in MATRICES + VECTORS:
        got = py[key] if i is None else py[key][i]
        np.testing.assert_allclose(got, np.array(expected[key]), rtol=0, atol=1e-12, err_msg=key)
    assert py["robot"] == expected["robot"]
    assert py["implementation"] == expected["implementation"]
    assert py["armature"] == expected["armature"]


@pytest.mark.parametrize("flags", [(), ("--rigid",)])
def test_model_equals_the_command_line(cli, flags):
    for q, qd, qdd in STATES:
        expected = cli_model(cli, q, qd, qdd, *flags)
        got = surfnav.model(q, qd, qdd, rigid=bool(flags))
        assert got["implementation"] == "generated"
        assert got["pose"].shape == (4, 4) and got["jacobian"].shape == (6, 6)
        assert got["inertia"].shape == (6, 6) and got["tau"].shape == (6,)
        assert_same_terms(got, expected)
        np.testing.assert_array_equal(got["q"], q)


def test_a_robot_file_without_generated_code_is_evaluated_by_the_hand_written_version(cli):
    heavier = INVALID / "robots" / "heavier_link.toml"
    for q, qd, qdd in STATES:
        expected = cli_model(cli, q, qd, qdd, "--robot", heavier)
        got = surfnav.model(q, qd, qdd, robot=heavier)
        assert got["implementation"] == "hand-written"
        assert_same_terms(got, expected)
    # The robot file the code was generated from is evaluated by the generated code, as the embedded one.
    puma = ROOT / "codegen" / "robots" / "puma560.toml"
    q, qd, qdd = STATES[0]
    from_file = surfnav.model(q, qd, qdd, robot=str(puma))
    assert from_file["implementation"] == "generated"
    assert_same_terms(from_file, cli_model(cli, q, qd, qdd))
    assert_same_terms(surfnav.model(q, qd, qdd, robot="puma560"), cli_model(cli, q, qd, qdd))


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_every_generated_robot_is_found_by_its_name(cli, name):
    # By name: the robot file embedded in the library, evaluated by its generated code, as the file itself
    # is by the command line.
    file = ROOT / "codegen" / "robots" / f"{name}.toml"
    for q, qd, qdd in STATES:
        got = surfnav.model(q, qd, qdd, robot=name)
        assert got["robot"] == name and got["implementation"] == "generated"
        assert_same_terms(got, cli_model(cli, q, qd, qdd, "--robot", file))
        assert_same_terms(got, surfnav.model(q, qd, qdd, robot=file))


def test_a_batch_equals_each_state_alone():
    q = np.array([s[0] for s in STATES], dtype=float)
    qd = np.array([s[1] for s in STATES], dtype=float)
    qdd = np.array([s[2] for s in STATES], dtype=float)
    batch = surfnav.model(q, qd, qdd)
    assert batch["pose"].shape == (3, 4, 4) and batch["tau"].shape == (3, 6)
    for i in range(3):
        alone = surfnav.model(q[i], qd[i], qdd[i])
        for key in MATRICES + VECTORS:
            np.testing.assert_array_equal(batch[key][i], alone[key], err_msg=key)
    # One state broadcast against a batch of another.
    broadcast = surfnav.model(q, qd[0])
    for i in range(3):
        np.testing.assert_array_equal(broadcast["tau"][i], surfnav.model(q[i], qd[0])["tau"])
    empty = surfnav.model(np.zeros((0, 6)))
    assert empty["tau"].shape == (0, 6) and empty["pose"].shape == (0, 4, 4)


def test_the_model_is_consistent():
    q, qd, qdd = (np.array(v, dtype=float) for v in STATES[2])
    m = surfnav.model(q, qd, qdd)
    # τ = B q̈ + C q̇ + g, B symmetric positive definite, the pose a rigid transform.
    np.testing.assert_allclose(m["tau"], m["inertia"] @ qdd + m["coriolis"] + m["gravity"], atol=1e-10)
    np.testing.assert_array_equal(m["inertia"], m["inertia"].T)
    assert np.linalg.eigvalsh(m["inertia"]).min() > 0
    r = m["pose"][:3, :3]
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-12)
    # The Jacobian's v rows are the derivative of the position.
    h = 1e-6
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = h
        dp = (surfnav.model(q + dq)["pose"][:3, 3] - surfnav.model(q - dq)["pose"][:3, 3]) / (2 * h)
        np.testing.assert_allclose(dp, m["jacobian"][:3, j], atol=1e-8)
    # Armature: rigid drops only a constant diagonal from B.
    rigid = surfnav.model(q, qd, qdd, rigid=True)
    diff = m["inertia"] - rigid["inertia"]
    np.testing.assert_allclose(diff, np.diag(np.diag(diff)), atol=1e-15)
    assert (np.diag(diff) > 0).all() and not rigid["armature"] and m["armature"]
