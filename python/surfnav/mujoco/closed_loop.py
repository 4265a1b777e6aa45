"""The closed loop in MuJoCo: the library's loop (``surfnav.ExternalLoop``: the controller, the scenario's
noise, faults, delays, lost readings and joint losses, the log, the Lyapunov check, the stop rule and the
summary, all the library's own code) at the scenario's rate on MuJoCo's state and force/torque sensor, the
torque held over each period (docs/mujoco.md).

What is MuJoCo's is computed here: the plant, the contact force, the collisions (MuJoCo's contacts of the
arm's geoms and the tool with the obstacles, of the arm's geoms with the surface, the tool point inside a bad
region, a joint beyond its limit; the summary's ``collisions`` counts the physics steps with any).
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import mujoco
import numpy as np

from .. import _surfnav
from .plant import Plant
from .export import Options, build, friction_of, substeps_of


class MujocoRunError(ValueError):
    """A MuJoCo run that could not be made or went non-finite, with a one-line message."""


@dataclass
class MujocoRun:
    """A run in MuJoCo: ``run``, the ``surfnav.Run`` (summary, log, ``write_report``) as the library
    records it; ``failure``, the line ``surfnav run`` gives a failed run (``None``: it completed);
    ``mujoco``, what only MuJoCo knows (``dict``: collisions by kind, the plant's options, its time step and
    integrator, the wall time); ``xml``, the scene as compiled."""

    run: object
    failure: str | None
    mujoco: dict
    xml: str

    @property
    def summary(self) -> dict:
        return self.run.summary

    def write(self, out) -> list[str]:
        """Writes what ``surfnav run --out`` writes into ``out`` (``summary.json``, ``log.csv``, figures,
        the replay page), and ``mjcf.xml`` and ``mujoco.json`` beside them. Returns the paths written."""
        out = Path(out)
        written = self.run.write_report(out)
        for name, text in (("mjcf.xml", self.xml), ("mujoco.json", json.dumps(self.mujoco, indent=2) + "\n")):
            path = out / name
            tmp = out / f".{name}.tmp"
            tmp.write_text(text)
            tmp.replace(path)
            written.append(str(path))
        return written


def resolve(scenario):
    """``scenario`` as a ``surfnav.Scenario`` (as ``surfnav.run`` takes it), or the one-line refusal."""
    try:
        if isinstance(scenario, _surfnav.Scenario):
            return scenario
        return _surfnav.Scenario(None if scenario is None else str(scenario))
    except _surfnav.SurfnavError as error:
        raise MujocoRunError(str(error)) from None


def _joint_losses(loop):
    """The passive-force callback that applies the scenario's joint friction and ripple (the library's
    ``link_torque``) at every stage of MuJoCo's RK4, as the own plant does at every stage of its own."""

    def passive(m, d):
        tau = d.ctrl.copy()
        d.qfrc_passive[:] += loop.link_torque(tau, d.qpos, d.qvel) - tau

    return passive


def run(scenario=None, options: Options = Options()) -> MujocoRun:
    """Runs ``scenario`` (``None``: the paper's; a path, TOML text or a ``surfnav.Scenario``) in MuJoCo to
    the end the library's stop rule gives. Raises ``MujocoRunError`` with the line ``surfnav run`` prints
    for a refused scenario, or naming what went wrong in MuJoCo (a non-finite state)."""
    scenario = resolve(scenario)
    try:
        description = _surfnav.plant_description(scenario)
        loop = _surfnav.ExternalLoop(scenario)
    except _surfnav.SurfnavError as error:
        raise MujocoRunError(str(error)) from None
    scene = build(description, options)
    plant = Plant(scene)
    substeps = substeps_of(description, options)
    dt = loop.period
    if loop.has_joint_losses:
        mujoco.set_mjcb_passive(_joint_losses(loop))
    try:
        loop.observe(plant.t, plant.data.qpos)
        started = time.perf_counter()
        while True:
            t = plant.t
            q, qd = plant.state()
            wrench = plant.wrench()
            if not (plant.finite() and np.isfinite(wrench).all()):
                raise MujocoRunError(f"MuJoCo: the state is not finite at t = {t:.3f} s")
            try:
                tau = loop.command(t, q, qd, wrench, plant.normal_force())
            except _surfnav.SurfnavError as error:
                raise MujocoRunError(str(error)) from None
            plant.step(tau, dt, substeps, loop.observe)
            if loop.conclude(plant.t):
                break
        wall = time.perf_counter() - started
    finally:
        if loop.has_joint_losses:
            mujoco.set_mjcb_passive(None)
    if not plant.finite():
        raise MujocoRunError(f"MuJoCo: the state is not finite at t = {plant.t:.3f} s")
    result = loop.finish(plant.collision_steps, f"MuJoCo {mujoco.__version__}", wall)
    m = scene.model
    info = {
        "options": asdict(options),
        "friction": friction_of(description, options),
        "integrator": "RK4",
        "timestep_s": float(m.opt.timestep),
        "physics_steps": plant.steps,
        "collision_steps": plant.collision_steps,
        "collisions_by_kind": dict(plant.collision_kinds),
        "first_collision": None
        if plant.first_collision is None
        else {"t_s": plant.first_collision[0], "kind": plant.first_collision[1]},
        "mujoco_version": mujoco.__version__,
        "wall_time_s": wall,
        "real_time_factor": plant.t / wall if wall > 0 else None,
    }
    return MujocoRun(run=result, failure=result.failure, mujoco=info, xml=scene.xml)
