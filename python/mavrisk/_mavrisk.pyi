"""Typed interface of the mavrisk extension module (docs/python.md)."""

import os
from typing import Any, Callable, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, "os.PathLike[str]"]
ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]
Progress = Optional[Callable[[float, str], Any]]
Wrench = Literal["4d", "6d"]
FaultList = Union[str, Sequence[str]]

class Error(RuntimeError):
    """An error of the engine."""

class ValidationError(ValueError):
    """A value of a project, an argument or a setting is invalid."""

    field: str
    """The field path, e.g. 'airframe.rotors[2].omega_max' or an argument name ('capacities[0][3]')."""
    message: str
    """The full one-line message (the field, then the problem)."""

class FileError(OSError):
    """A file could not be read, parsed or written."""

class SolverError(Error):
    """A numerical method did not reach its result."""

class CancelledError(Error):
    """The job was cancelled by the engine."""

class Rotor:
    """One rotor; Rotor(...) is a value of its own, airframe.rotors[i] a live view of rotor i."""

    def __init__(
        self,
        position: ArrayLike,
        spin: str,
        b: float,
        d: float,
        omega_max: float,
        axis: Optional[ArrayLike] = None,
        capacity: float = 1.0,
    ) -> None: ...
    position: FloatArray
    """Position [m] in the body frame (x forward, y left, z up), shape (3,)."""
    axis: FloatArray
    """Thrust axis, shape (3,)."""
    spin: str
    """'CW' or 'CCW' (assign 'N' or 'P' too)."""
    b: float
    """Thrust coefficient [N s^2/rad^2]."""
    d: float
    """Drag coefficient [N m s^2/rad^2]."""
    omega_max: float
    """Speed limit [rad/s]."""
    capacity: float
    """Capacity theta in [0, 1]."""
    @property
    def attached(self) -> bool:
        """True for a view of an airframe's rotor."""
    def copy(self) -> Rotor: ...
    def __eq__(self, other: object) -> bool: ...

class Airframe:
    """The vehicle: mass, inertia and rotors; every edit is validated."""

    def __init__(
        self,
        name: str,
        mass: float,
        inertia: ArrayLike,
        rotors: Sequence[Rotor],
        gravity: float = 9.81,
        rotor_inertia: float = 0.0,
    ) -> None: ...
    @staticmethod
    def symmetric(
        rotors: int, spins: str, arm_length: float = 0.211, mass: float = 1.8, name: str = ""
    ) -> Airframe:
        """The paper's symmetric planar frame; spins a string of P (CCW) and N (CW)."""
    name: str
    mass: float
    """[kg]"""
    gravity: float
    """[m/s^2]"""
    inertia: FloatArray
    """diag(Ixx, Iyy, Izz) [kg m^2], shape (3,)."""
    rotor_inertia: float
    """[kg m^2]"""
    @property
    def rotors(self) -> Tuple[Rotor, ...]:
        """Live views of the rotors."""
    @rotors.setter
    def rotors(self, value: Sequence[Rotor]) -> None: ...
    @property
    def rotor_count(self) -> int: ...
    positions: FloatArray
    """(m, 3) rotor positions [m]."""
    axes: FloatArray
    """(m, 3) thrust axes."""
    @property
    def spins(self) -> List[str]: ...
    @spins.setter
    def spins(self, value: Union[str, Sequence[str]]) -> None: ...
    b: FloatArray
    """(m,) thrust coefficients."""
    d: FloatArray
    """(m,) drag coefficients."""
    omega_max: FloatArray
    """(m,) speed limits [rad/s]."""
    capacity: FloatArray
    """(m,) capacities theta."""
    def actuation_matrix(self, wrench: Wrench = "4d") -> FloatArray:
        """The 4 x m (6 x m with wrench='6d') actuation matrix of eq. (13)."""
    def hover_wrench(self) -> FloatArray:
        """u_ref = [m g, 0, 0, 0]."""
    def copy(self) -> Airframe: ...
    def __copy__(self) -> Airframe: ...
    def __deepcopy__(self, memo: Any) -> Airframe: ...
    def __eq__(self, other: object) -> bool: ...

class Project:
    """A project file: airframe, mission, planner and simulation blocks, stored results."""

    @staticmethod
    def load(path: PathLike) -> Project:
        """Reads and validates a project file."""
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> Project:
        """A project from the dict of its JSON file, validated."""
    @staticmethod
    def preset(id: str) -> Project:
        """One of the paper's five airframes ('quad-pnpn', 'hexa-pnpnpn', 'hexa-ppnnpn', 'octo-pnpnpnpn', 'octo-ppnnppnn')."""
    def to_dict(self) -> Dict[str, Any]:
        """The project as the dict of its JSON file."""
    def save(self, path: PathLike) -> None:
        """Writes the project file atomically."""
    name: str
    airframe: Airframe
    """The project's airframe (a live reference: edits change the project)."""
    @property
    def wrench(self) -> str: ...
    @property
    def has_design(self) -> bool: ...
    @property
    def design_is_current(self) -> bool: ...
    def copy(self) -> Project: ...
    def __copy__(self) -> Project: ...
    def __deepcopy__(self, memo: Any) -> Project: ...

@overload
def analyze(
    airframe: Airframe,
    max_order: Optional[int] = None,
    faults: Optional[FaultList] = None,
    wrench: Wrench = "4d",
    *,
    progress: Progress = None,
) -> Dict[str, Any]:
    """The fault table: one row per case in arrays, the summary per order, the actuation matrix."""

@overload
def analyze(
    project: Project,
    max_order: Optional[int] = None,
    faults: Optional[FaultList] = None,
    wrench: Optional[Wrench] = None,
    *,
    progress: Progress = None,
) -> Dict[str, Any]: ...
def margins(
    airframe: Airframe, capacities: ArrayLike, wrench: Wrench = "4d", *, progress: Progress = None
) -> FloatArray:
    """The hover margins of k capacity vectors (a (k, m) array) in one call: shape (k,)."""

def hull(
    airframe: Airframe,
    theta: Optional[ArrayLike] = None,
    *,
    fault: Optional[str] = None,
    wrench: Wrench = "4d",
) -> Dict[str, Any]:
    """The admissible set of one case: 'A', 'b' (A u <= b), 'vertices', 'dimension', 'facets', 'margin', 'set'."""

def plan(
    project: Project,
    *,
    planners: Optional[Union[str, Sequence[str]]] = None,
    wrench_model: Optional[Literal["linearised", "exact"]] = None,
    modes: Optional[FaultList] = None,
    fixed_time: Optional[float] = None,
    both_models: bool = False,
    progress: Progress = None,
) -> Dict[str, Any]:
    """The design procedure: 'result' (the CLI's JSON), 'plans' (arrays per run), 'minimum_times', 'project'."""

def simulate(
    project: Project,
    *,
    plan: Optional[str] = None,
    faults: Optional[FaultList] = None,
    worst_fault: bool = False,
    duration: Optional[float] = None,
    estimation: bool = True,
    allocation: Optional[Literal["prioritised", "pinv", "bvls"]] = None,
    detection: Optional[str] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """A closed-loop flight: the time series as arrays, 'summary' (the CLI's JSON), the crash fields."""

def campaign(
    project: Project,
    *,
    modes: Optional[FaultList] = None,
    times: Optional[int] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    planners: Optional[Union[str, Sequence[str]]] = None,
    threads: Optional[int] = None,
    allocation: Optional[Literal["prioritised", "pinv", "bvls"]] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """A fault campaign: 'result' (the CLI's JSON), 'flights' (arrays, one row per flight), 'plans', 'modes'."""

def search(
    rotors: int = 6,
    *,
    spins: Optional[Union[str, Sequence[str]]] = None,
    arm_offsets: Union[float, Sequence[float]] = 0.0,
    cants: Union[float, Sequence[float]] = 0.0,
    dihedrals: Union[float, Sequence[float]] = 0.0,
    max_order: int = 2,
    wrench: Wrench = "4d",
    base: Optional[Project] = None,
    arm_length: Optional[float] = None,
    threads: Optional[int] = None,
    progress: Progress = None,
) -> Dict[str, Any]:
    """The layout search: 'result' (the CLI's JSON), 'ranked' (best first), 'front_size'."""
