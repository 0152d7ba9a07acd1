# Type stubs of the rubfric package (the implementation is __init__.py over rubfric._native).
import os
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt


__version__: str

_Path = Union[str, os.PathLike[str]]
# SI numbers (scalars or arrays of any shape that broadcast), or strings with units
_Quantity = Union[float, npt.ArrayLike, str, List[str]]

class ModelError(ValueError): ...

def quantity(text: str, kind: str) -> float: ...

class Compound:
    @classmethod
    def builtin(cls, name: str) -> Compound: ...
    @classmethod
    def from_toml(cls, path: _Path) -> Compound: ...
    @classmethod
    def from_dict(cls, table: Dict[str, Any], base: _Path = ...) -> Compound: ...
    @classmethod
    def from_dma(
        cls,
        path: _Path,
        reference_temperature: Union[str, float],
        shift: Dict[str, Any],
        *,
        name: Optional[str] = ...,
        poisson_ratio: Optional[float] = ...,
        extrapolation: Optional[str] = ...,
        smooth: Optional[bool] = ...,
        thermal: Optional[Dict[str, Any]] = ...,
        adhesion: Optional[Dict[str, Any]] = ...,
    ) -> Compound: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def reference_temperature(self) -> float: ...
    @property
    def has_thermal(self) -> bool: ...
    def warnings(self) -> List[str]: ...
    def modulus(self, frequency_hz: _Quantity, temperature_k: _Quantity) -> npt.NDArray[np.complex128]: ...
    def shift(self, temperature_k: _Quantity) -> npt.NDArray[np.float64]: ...

class Surface:
    @classmethod
    def builtin(cls, name: str) -> Surface: ...
    @classmethod
    def from_file(cls, path: _Path) -> Surface: ...
    @classmethod
    def from_dict(cls, table: Dict[str, Any], base: _Path = ...) -> Surface: ...
    @classmethod
    def from_psd(cls, q: npt.ArrayLike, c: npt.ArrayLike) -> Surface: ...
    @classmethod
    def self_affine(
        cls,
        *,
        hurst: float,
        q0: Union[float, str],
        q1: Union[float, str],
        rms_height: Union[float, str, None] = ...,
        c0: Union[float, str, None] = ...,
        q_rolloff: Union[float, str, None] = ...,
    ) -> Surface: ...
    @classmethod
    def kluppel(cls, *, fractal_dimension: float, xi_perp: Union[float, str], xi_par: Union[float, str]) -> Surface: ...
    @property
    def description(self) -> str: ...
    def stats(self) -> Dict[str, Any]: ...
    def psd(
        self, q: Optional[npt.ArrayLike] = ..., kind: str = ..., points: int = ...
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...

def friction(
    model: str,
    compound: Compound,
    surface: Surface,
    velocity: _Quantity,
    temperature: _Quantity,
    pressure: _Quantity,
    *,
    standstill_time: Optional[_Quantity] = ...,
    as_arrays: bool = ...,
    strict: bool = ...,
    threads: Optional[int] = ...,
    **options: Union[str, bool, int, float],
) -> Any: ...  # pandas.DataFrame, or Dict[str, np.ndarray] with as_arrays=True
class Model:
    name: str
    def __init__(
        self, model: str, compound: Compound, surface: Surface, threads: Optional[int] = ..., **options: Union[str, bool, int, float]
    ) -> None: ...
    def friction(
        self,
        velocity: _Quantity,
        temperature: _Quantity,
        pressure: _Quantity,
        *,
        standstill_time: Optional[_Quantity] = ...,
        as_arrays: bool = ...,
        strict: bool = ...,
        threads: Optional[int] = ...,
    ) -> Any: ...

def prepare(
    model: str, compound: Compound, surface: Surface, *, threads: Optional[int] = ..., **options: Union[str, bool, int, float]
) -> Model: ...
def plan(scenario: Union[_Path, Dict[str, Any]], threads: Optional[int] = ...) -> Any: ...
def run(
    scenario: Union[_Path, Dict[str, Any]],
    out: Optional[_Path] = ...,
    threads: Optional[int] = ...,
    *,
    force: bool = ...,
    resume: bool = ...,
    strict: bool = ...,
    max_points: Optional[int] = ...,
    as_arrays: bool = ...,
) -> Any: ...  # pandas.DataFrame, or Dict[str, np.ndarray] with as_arrays=True

# a table: a path, a pandas.DataFrame or a dict of columns (header names with units as in
# the CLI's files)
_Table = Union[_Path, Any, Dict[str, npt.ArrayLike]]

class MasterCurve:
    compound: Compound
    reference_temperature: float
    temperatures: npt.NDArray[np.float64]
    log10_shift_factor: npt.NDArray[np.float64]
    pairs: List[Dict[str, float]]
    shift: Dict[str, Any]
    angular_frequency: npt.NDArray[np.float64]
    storage_modulus: npt.NDArray[np.float64]
    loss_modulus: npt.NDArray[np.float64]
    smoothing_rms_relative_residual: Optional[float]
    warnings: List[str]
    flagged_temperatures: List[float]
    compound_toml: str
    master_csv: str
    shift_csv: Optional[str]
    master_file: str
    shift_file: str

def build_master_curve(
    sweeps: _Table,
    reference_temperature: Union[str, float],
    *,
    shift: str = ...,  # "wlf", "arrhenius", "free"
    vertical_shift: str = ...,  # "none", "density"
    points_per_decade: int = ...,
    phase_tolerance: Optional[float] = ...,
    smooth: bool = ...,
    poisson_ratio: float = ...,
    name: Optional[str] = ...,
    out: Optional[_Path] = ...,
    force: bool = ...,
) -> MasterCurve: ...

class Fit:
    model: str
    parameters: List[Dict[str, Any]]
    names: List[str]
    values: Dict[str, float]
    standard_errors: Dict[str, float]
    not_identifiable: Dict[str, str]
    correlation: List[List[Optional[float]]]
    chi_square: float
    degrees_of_freedom: int
    reduced_chi_square: float
    rms_residual: float
    residuals: npt.NDArray[np.float64]
    fitted_mu: npt.NDArray[np.float64]
    evaluations: int
    fitted_toml: str

def fit(
    model: str,
    compound: Compound,
    surface: Surface,
    data: _Table,
    parameters: Union[str, List[str]],
    *,
    bounds: Optional[Dict[str, Tuple[Union[float, str], Union[float, str]]]] = ...,
    temperature: Union[float, str, None] = ...,
    pressure: Union[float, str, None] = ...,
    residuals: str = ...,  # "log", "linear"
    out: Optional[_Path] = ...,
    force: bool = ...,
    **options: Union[str, bool, int, float],
) -> Fit: ...
def models() -> List[Dict[str, Any]]: ...
