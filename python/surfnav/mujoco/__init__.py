"""surfnav in MuJoCo: a physics engine of its own as a second, independent plant for every scenario
(docs/mujoco.md). Needs the ``mujoco`` package (python/mujoco-requirements.txt pins it).

- ``scene(scenario)`` is the MJCF of a scenario's scene (the robot of its robot file, the surface, the
  obstacles, the tool tip), ``model(scenario)`` the compiled ``mujoco.MjModel`` the runner uses.
- ``run(scenario, options)`` runs the library's closed loop (``surfnav.ExternalLoop``) on MuJoCo and returns
  a ``MujocoRun``: the ``surfnav.Run`` of the same summary and log as ``surfnav.run``'s, MuJoCo's own figures
  and the scene's XML.
- ``python -m surfnav.mujoco run SCENARIO.toml --out DIR`` is the command line.
"""

from .closed_loop import MujocoRun, MujocoRunError, run
from .export import Options, model, scene

__all__ = ["MujocoRun", "MujocoRunError", "Options", "model", "run", "scene"]
