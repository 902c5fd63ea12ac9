# Type stubs of the biped package (docs/PYTHON.md).
from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = Union[Sequence[float], npt.NDArray[np.float64]]
PathOrDict = Union[str, PathLike, Mapping[str, Any], "Scenario"]

class ScenarioError(ValueError): ...

class Model:
    total_mass: float
    def __init__(self, plant: str = "nominal", t: float = 0.0, model: Union[str, Dict[str, Any]] = "paper") -> None: ...
    def dynamics(self, theta: ArrayLike, dtheta: ArrayLike) -> Tuple[np.ndarray, np.ndarray, np.ndarray]: ...
    def relative(self, theta: ArrayLike, dtheta: ArrayLike) -> Dict[str, np.ndarray]: ...
    def relative_dynamics(self, q: ArrayLike, dq: ArrayLike) -> Tuple[np.ndarray, np.ndarray, np.ndarray]: ...
    def mass_matrix(self, theta: ArrayLike) -> np.ndarray: ...
    def gravity(self, theta: ArrayLike) -> np.ndarray: ...
    def forward_dynamics(self, theta: ArrayLike, dtheta: ArrayLike, tau: ArrayLike) -> np.ndarray: ...
    def kinetic_energy(self, theta: ArrayLike, dtheta: ArrayLike) -> float: ...
    def potential_energy(self, theta: ArrayLike) -> float: ...
    def position(self, point: str, theta: ArrayLike) -> np.ndarray: ...
    def jacobian(self, point: str, theta: ArrayLike) -> np.ndarray: ...
    def hip(self, theta: ArrayLike) -> np.ndarray: ...
    def swing_foot(self, theta: ArrayLike) -> np.ndarray: ...

def to_relative(theta: ArrayLike) -> np.ndarray: ...
def to_absolute(q: ArrayLike) -> np.ndarray: ...
def controller_kinds() -> List[str]: ...

class Scenario:
    name: str
    kind: str  # "single_step", "walking" or "campaign"
    source: str
    controllers: List[str]
    def set(self, path: str, value: Any) -> "Scenario": ...
    def resolved_yaml(self) -> str: ...
    def yaml(self) -> str: ...

def load_scenario(source: PathOrDict) -> Scenario: ...

class Reference:
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    phase: float
    phase_indexed: bool
    nominal: Tuple[np.ndarray, np.ndarray, np.ndarray]
    def torques_for(self, U_actuated: ArrayLike) -> np.ndarray: ...

class Controller:
    def reset(self) -> None: ...
    def compute(self, t: float, q: np.ndarray, dq: np.ndarray, ref: Reference) -> ArrayLike: ...

class ControllerResult:
    name: str
    kind: str
    status: str
    reason: str
    walking: bool
    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    q_ref: np.ndarray
    e: np.ndarray
    tau: np.ndarray
    s: Optional[np.ndarray]
    grf: np.ndarray
    hip: np.ndarray
    swing_foot: np.ndarray
    step: Optional[np.ndarray]
    tau_phase: Optional[np.ndarray]
    metrics: Dict[str, Any]
    steps_csv: str
    steps: Any  # walking: pandas.DataFrame (or dict of arrays); None for a single step

class Result:
    name: str
    walking: bool
    controllers: Dict[str, ControllerResult]
    summary: Optional[Dict[str, Any]]
    wall_time_s: Optional[float]
    def save(self, folder: Union[str, PathLike]) -> Union[str, PathLike]: ...
    def view(self, folder: Optional[Union[str, PathLike]] = None, height: int = 900) -> View: ...

class View:
    path: str
    html: str
    height: int
    def _repr_html_(self) -> str: ...

ControllerEntry = Union[str, Tuple[str, Mapping[str, Any]], Mapping[str, Any], Controller]

def run(scenario: PathOrDict, controllers: Optional[Mapping[str, ControllerEntry]] = None) -> Result: ...
def mc(scenario: PathOrDict, runs: Optional[int] = None, threads: int = 1, seed: Optional[int] = None,
       client: Any = None, shards: Optional[int] = None, as_text: bool = False) -> Any: ...
