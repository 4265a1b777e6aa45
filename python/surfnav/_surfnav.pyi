# Type stubs of the extension module (python/src/, Rust): what each function takes and returns. The docstrings
# (help(surfnav.run), ...) give the units, shapes and frames.
import os
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import generated as generated

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
ScenarioLike = Union[None, "Scenario", str, "os.PathLike[str]"]

__version__: str
NQ: int
PAPER_TOML: str
MODES: list[str]
FAULT_KINDS: list[str]

class SurfnavError(ValueError): ...

class Scenario:
    def __init__(
        self, path_or_toml: Union[None, str, "os.PathLike[str]"] = None, *, dir: Optional[Union[str, "os.PathLike[str]"]] = None
    ) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def file(self) -> Optional[str]: ...
    @property
    def params(self) -> FloatArray: ...
    @property
    def q0(self) -> FloatArray: ...
    @property
    def q_star(self) -> FloatArray: ...
    @property
    def base(self) -> FloatArray: ...
    @property
    def horizon_s(self) -> float: ...

class Run:
    scenario: str
    failure: str | None
    summary: dict[str, Any]
    world: dict[str, Any]
    events: dict[str, Any]
    t: FloatArray
    mode: npt.NDArray[np.str_]
    mode_code: npt.NDArray[np.uint8]
    q: FloatArray
    qd: FloatArray
    tau: FloatArray
    p: FloatArray
    rpy: FloatArray
    reference: FloatArray
    reference_in_bad_region: npt.NDArray[np.bool_]
    force: FloatArray
    desired_force: FloatArray
    lyapunov: FloatArray
    min_clearance: FloatArray
    faults: npt.NDArray[np.uint8]
    @property
    def log(self) -> dict[str, np.ndarray]: ...
    def __len__(self) -> int: ...
    def table(self) -> str: ...
    def write_report(self, dir: Union[str, "os.PathLike[str]"]) -> list[str]: ...
    def replay_html(self) -> str: ...

class Sweep:
    summary: dict[str, Any]
    starts: dict[str, np.ndarray]
    def __len__(self) -> int: ...
    def table(self) -> str: ...
    def csv(self) -> str: ...
    def write_report(self, dir: Union[str, "os.PathLike[str]"]) -> list[str]: ...

def run(
    scenario: ScenarioLike = None,
    *,
    start_from_sweep: Optional[str] = None,
    random_targets: bool = False,
    in_target_cell: bool = False,
    dir: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Run: ...
def sweep(
    scenario: ScenarioLike = None,
    *,
    n: int,
    seed: int = 1,
    random_targets: bool = False,
    in_target_cell: bool = False,
    threads: Optional[int] = None,
    starts: Union[None, range, Tuple[int, int]] = None,
    dir: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Sweep: ...
def model(
    q: ArrayLike,
    qd: Optional[ArrayLike] = None,
    qdd: Optional[ArrayLike] = None,
    *,
    robot: Union[None, str, "os.PathLike[str]"] = None,
    rigid: bool = False,
) -> dict[str, Any]: ...

class Controller:
    def __init__(self, scenario: ScenarioLike = None, *, dir: Optional[Union[str, "os.PathLike[str]"]] = None) -> None: ...
    def step(self, t: float, q: ArrayLike, qd: ArrayLike, wrench: Optional[ArrayLike] = None) -> FloatArray: ...
    def step_lost(self, t: float) -> FloatArray: ...
    @property
    def mode(self) -> str: ...
    @property
    def status(self) -> dict[str, Any]: ...
    @property
    def events(self) -> dict[str, Any]: ...
    def done(self, t: float, settle: Optional[float] = None) -> bool: ...

class ExternalLoop:
    def __init__(self, scenario: ScenarioLike = None, *, dir: Optional[Union[str, "os.PathLike[str]"]] = None) -> None: ...
    def command(self, t: float, q: ArrayLike, qd: ArrayLike, wrench: ArrayLike, normal_force: float) -> FloatArray: ...
    def observe(self, t: float, q: ArrayLike) -> None: ...
    def conclude(self, t_end: float) -> bool: ...
    @property
    def has_joint_losses(self) -> bool: ...
    def link_torque(self, tau: ArrayLike, q: ArrayLike, qd: ArrayLike) -> FloatArray: ...
    @property
    def period(self) -> float: ...
    @property
    def mode(self) -> str: ...
    @property
    def status(self) -> dict[str, Any]: ...
    def finish(self, collisions: int, plant: str, wall_time_s: float) -> Run: ...

def plant_description(scenario: ScenarioLike = None, *, dir: Optional[Union[str, "os.PathLike[str]"]] = None) -> dict[str, Any]: ...

class StartRow:
    @property
    def outcome(self) -> str: ...
    @property
    def cause(self) -> str: ...

class SweepStart:
    @property
    def scenario(self) -> Optional[Scenario]: ...
    @property
    def id(self) -> str: ...
    @property
    def outcome(self) -> Optional[str]: ...
    @property
    def message(self) -> str: ...
    def row(self, run: Optional[Run] = None, error: Optional[str] = None, wall_time_s: float = 0.0) -> StartRow: ...

def draw_start(
    scenario: ScenarioLike, seed: int, index: int, *, random_targets: bool = False, in_target_cell: bool = False
) -> SweepStart: ...
def sweep_report(
    scenario: ScenarioLike,
    rows: Sequence[Union[StartRow, str]],
    *,
    n: int,
    seed: int,
    random_targets: bool = False,
    in_target_cell: bool = False,
    threads: int = 1,
    wall_time_s: float = 0.0,
    scenario_file: Optional[str] = None,
) -> Sweep: ...
