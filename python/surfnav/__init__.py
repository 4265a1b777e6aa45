"""surfnav: a switched backstepping force controller that makes a robot manipulator reach a curved surface,
press on it with a chosen force and move across it, with navigation functions (the Rust crate of the same
name, through its Python bindings).

- ``run(scenario=None)`` runs a scenario end to end (the paper's by default) and returns a ``Run``: the
  summary as a ``dict`` (``summary.json``'s), the log as NumPy arrays (``t``, ``q``, ``qd``, ``tau``, ``p``,
  ``force``, ``mode``, ...; world frame), the scene and the controller's events.
- ``sweep(scenario=None, n=...)`` runs N random starts in parallel and returns a ``Sweep``.
- ``Scenario(path_or_toml=None)`` reads and checks a scenario once (``params``, ``q0``, ``base``, ...).
- ``model(q, qd, qdd, robot=None)`` gives the terms of the robot model, eq. (1), as NumPy arrays.
- ``Controller(scenario=None)`` is the library's controller of a scenario, one control period per ``step``;
  ``ExternalLoop(scenario=None)`` the library's closed loop on a plant outside it (``surfnav.mujoco`` drives
  it with MuJoCo: docs/mujoco.md).
- ``surfnav.generated`` holds the generated functions (``puma560_nav_surface``, ``puma560_dynamics_set``,
  ...) on one configuration ``(6,)`` or a batch ``(N, 6)``.

Every error is a ``SurfnavError`` (a ``ValueError``) with a one-line message: the library's errors read as
the ``surfnav`` command line prints them.
"""

import sys as _sys

try:
    from . import _surfnav
except ImportError as _error:  # the source folder python/surfnav/, not an installed wheel
    raise ImportError(
        f"surfnav's extension module is missing beside {__file__}: install the package "
        "(`make python-test` into the project's .venv, or `pip install ./python`)"
    ) from _error
from ._surfnav import (
    FAULT_KINDS,
    Controller,
    ExternalLoop,
    MODES,
    NQ,
    PAPER_TOML,
    Run,
    Scenario,
    Sweep,
    SurfnavError,
    __version__,
    generated,
    model,
    run,
    sweep,
)

# `import surfnav.generated` and `from surfnav.generated import ...` find the extension's submodule.
_sys.modules[__name__ + ".generated"] = generated

__all__ = [
    "Controller",
    "ExternalLoop",
    "FAULT_KINDS",
    "MODES",
    "NQ",
    "PAPER_TOML",
    "Run",
    "Scenario",
    "Sweep",
    "SurfnavError",
    "__version__",
    "generated",
    "model",
    "run",
    "sweep",
]
