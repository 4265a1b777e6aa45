"""The arms imported from their URDFs (codegen/robots/ur3.toml, ur5.toml, ur10.toml, `make robot` of
codegen/robots/urdf/urN_robot.urdf) against Pinocchio loading the same URDF: the end-effector pose, the
Jacobian (world-aligned, at the tool frame), B (CRBA), C(q, q̇)q̇ (non-linear effects minus gravity), g and τ
(RNEA), on 100 seeded states each.

Pinocchio is an independent implementation (its own URDF parser, spatial algebra and algorithms); surfnav's
side is `surfnav model --robot codegen/robots/urN.toml --json`, which evaluates the arm's generated functions
(`implementation` is checked). tests/suite/generated_ur5.rs checks those against the hand-written model.
"""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

ROOT = Path(__file__).resolve().parents[2]
ARMS = ("ur3", "ur5", "ur10")
SURFNAV = os.environ.get("SURFNAV_BIN", str(ROOT / "target/test-opt/surfnav"))
TOLERANCE = 1e-10


def surfnav_model(robot, q, qd, qdd):
    def arg(v):
        return ",".join(repr(float(x)) for x in v)

    out = subprocess.run(
        [SURFNAV, "model", "--robot", str(robot), "--json", "--q", arg(q), "--qd", arg(qd), "--qdd", arg(qdd)],
        check=True,
        capture_output=True,
        text=True,
    )
    return {k: np.array(v) if isinstance(v, list) else v for k, v in json.loads(out.stdout).items()}


def pinocchio_model(urdf):
    model = pin.buildModelFromUrdf(str(urdf))
    return model, model.createData(), model.getFrameId("tool0")


def relative(a, b):
    return np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))


@pytest.mark.parametrize("arm", ARMS)
def test_the_imported_arm_agrees_with_pinocchio(arm):
    robot = ROOT / f"codegen/robots/{arm}.toml"
    model, data, tool = pinocchio_model(ROOT / f"codegen/robots/urdf/{arm}_robot.urdf")
    assert model.nq == 6
    rng = np.random.default_rng(5)
    worst = {}
    for _ in range(100):
        q = rng.uniform(-np.pi, np.pi, 6)
        qd = rng.uniform(-2.0, 2.0, 6)
        qdd = rng.uniform(-5.0, 5.0, 6)
        ours = surfnav_model(robot, q, qd, qdd)
        assert not ours["armature"]
        assert ours["implementation"] == "generated", ours["implementation"]

        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        pose = data.oMf[tool].homogeneous
        jacobian = pin.computeFrameJacobian(model, data, q, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        inertia = pin.crba(model, data, q)
        inertia = np.triu(inertia) + np.triu(inertia, 1).T
        gravity = pin.computeGeneralizedGravity(model, data, q)
        coriolis = pin.nonLinearEffects(model, data, q, qd) - gravity
        tau = pin.rnea(model, data, q, qd, qdd)

        for name, theirs in [
            ("pose", pose),
            ("jacobian", jacobian),
            ("inertia", inertia),
            ("coriolis", coriolis),
            ("gravity", gravity),
            ("tau", tau),
        ]:
            worst[name] = max(worst.get(name, 0.0), relative(ours[name], theirs))
    print(f"{arm}: largest relative differences:", {k: f"{v:.1e}" for k, v in worst.items()})
    for name, value in worst.items():
        assert value < TOLERANCE, f"{arm} {name}: {value:e}"
