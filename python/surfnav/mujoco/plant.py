"""The MuJoCo plant of a scene, one control period at a time: its state, what its force/torque sensor and
its contact read, its collisions judged on its own geoms, and the steps under a held torque
(docs/mujoco.md)."""

from __future__ import annotations

from collections import Counter

import mujoco
import numpy as np

from .export import Scene


class Plant:
    """The MuJoCo model and data of a compiled ``Scene``, at q(0) at rest."""

    def __init__(self, scene: Scene):
        self.scene = scene
        m = self.model = scene.model
        d = self.data = mujoco.MjData(m)
        description = scene.description
        d.qpos[:] = description["q0"]
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        self.tool_site = m.site("tool").id
        self.tip = m.geom("tip").id
        self.surface = m.geom("surface").id
        self.obstacles = {m.geom(f"obstacle{k}").id: k for k in range(len(description["obstacles"]))}
        self.force_adr = m.sensor_adr[m.sensor("tool_force").id]
        self.torque_adr = m.sensor_adr[m.sensor("tool_torque").id]
        limits = np.array([link["q_limits"] for link in description["robot"]["links"]])
        self.q_min, self.q_max = limits[:, 0], limits[:, 1]
        self.bad_regions = [(np.asarray(b["centre"]), b["radius"]) for b in description["bad_regions"]]
        self.collision_steps = 0
        self.collision_kinds: Counter = Counter()
        self.first_collision: tuple[float, str] | None = None
        self.steps = 0
        self.check()

    @property
    def t(self) -> float:
        return float(self.data.time)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        return self.data.qpos.copy(), self.data.qvel.copy()

    def end_effector(self) -> np.ndarray:
        """The tool point (the end effector), base frame, m."""
        return self.data.site_xpos[self.tool_site].copy()

    def wrench(self) -> np.ndarray:
        """The wrench the end effector exerts on the environment, [force; moment about the tool point] (N,
        N·m) in the base frame (MuJoCo's world), from the force/torque sensor at the tool site: the sensor
        reads, in the site's frame, the force on the welded, massless tool body from the last link, which
        balances the environment's force on the tip, so the end effector's force on the environment is the
        sensor's reading turned into the world frame (docs/mujoco.md, "Sensor frame and sign")."""
        d = self.data
        rotation = d.site_xmat[self.tool_site].reshape(3, 3)
        force = rotation @ d.sensordata[self.force_adr : self.force_adr + 3]
        torque = rotation @ d.sensordata[self.torque_adr : self.torque_adr + 3]
        return np.concatenate([force, torque])

    def normal_force(self) -> float:
        """The normal force of the tip's contact with the surface, N (0 out of contact), from MuJoCo's
        contact (``mj_contactForce``)."""
        m, d = self.model, self.data
        total = 0.0
        force = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if {c.geom1, c.geom2} == {self.tip, self.surface} and c.efc_address >= 0:
                mujoco.mj_contactForce(m, d, i, force)
                total += force[0]
        return total

    def check(self) -> None:
        """Counts the state whose contacts MuJoCo computed last as a collision step if any geom of the arm
        or the tool touches an obstacle, an arm geom the surface, the tool point is inside a bad region or a
        joint is beyond its limit."""
        d = self.data
        kinds = set()
        for i in range(d.ncon):
            c = d.contact[i]
            pair = {c.geom1, c.geom2}
            if pair == {self.tip, self.surface} or c.dist >= 0.0:
                continue
            obstacle = next((self.obstacles[g] for g in pair if g in self.obstacles), None)
            part = "tool" if self.tip in pair else "arm"
            kinds.add(f"{part}–obstacle {obstacle}" if obstacle is not None else f"{part}–surface")
        p = d.site_xpos[self.tool_site]
        for k, (centre, radius) in enumerate(self.bad_regions):
            if np.linalg.norm(p - centre) < radius:
                kinds.add(f"end effector–bad region {k}")
        for i in np.flatnonzero((d.qpos < self.q_min) | (d.qpos > self.q_max)):
            kinds.add(f"joint {i + 1} beyond its limit")
        if kinds:
            self.collision_steps += 1
            self.collision_kinds.update(kinds)
            if self.first_collision is None:
                self.first_collision = (self.t, sorted(kinds)[0])

    def finite(self) -> bool:
        d = self.data
        return bool(np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all() and np.isfinite(d.sensordata).all())

    def step(self, tau: np.ndarray, dt: float, substeps: int, observe) -> None:
        """Holds ``tau`` (N·m) in the actuators over one control period of ``dt`` s in ``substeps`` MuJoCo
        steps, calls ``observe(t, q)`` after each, and leaves the contacts and the sensors computed at the
        final state. The torque is held in ``ctrl``, not set from a control callback, which RK4 would call
        at each of its four stages. The time is the own plant's: the period's start plus k/substeps of
        ``dt`` (no rounding accumulates over the substeps)."""
        m, d = self.model, self.data
        d.ctrl[:] = tau
        t0 = self.t
        for k in range(1, substeps + 1):
            mujoco.mj_step(m, d)
            d.time = t0 + dt * (k / substeps)
            self.steps += 1
            if k > 1:
                # mj_step computed the contacts at the state it started from: the intermediate one.
                self.check()
            observe(self.t, d.qpos)
        mujoco.mj_forward(m, d)
        self.check()
