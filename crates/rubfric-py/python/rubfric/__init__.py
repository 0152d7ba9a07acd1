"""rubfric: rubber friction on rough, hard surfaces, from Python.

The numbers come from the rubfric engine (the Rust crate behind the ``rubfric`` command),
so a point computed here is the CLI's point, bit for bit::

    import numpy as np
    import rubfric

    compound = rubfric.Compound.builtin("sbr_tread")
    road = rubfric.Surface.builtin("asphalt_sharp")
    table = rubfric.friction(
        "persson", compound, road,
        velocity=np.logspace(-6, 1, 36), temperature="20 C", pressure="0.3 MPa",
        flash=True,
    )

``velocity``, ``temperature`` and ``pressure`` broadcast like NumPy arrays: SI numbers
(m/s, K, Pa) or strings with units as the CLI reads them ("0.3 MPa", "20 C", and for the
velocity a range "1e-6:10:36"). The result is a ``pandas.DataFrame`` with the columns of
``rubfric friction --out`` (or a dict of NumPy arrays with ``as_arrays=True``), one row per
point in C order of the broadcast shape.

Errors are exceptions: ``ValueError`` for bad input (a wrong shape, NaN, a negative
pressure, an unknown model or option), :class:`ModelError` (a ``ValueError``) when a model
cannot give a result (with ``strict=True``: a point outside its range). Without
``strict``, such a point has no numbers and its reason in the ``status`` column, as in
the CLI. The GIL is released while the engine computes.

:func:`run` runs a scenario (and with ``out`` writes the run directory of ``rubfric run``);
:func:`build_master_curve` and :func:`fit` are ``rubfric material build`` and ``rubfric
fit``. :mod:`rubfric.dask` runs scenarios and large grids on a ``dask.distributed`` cluster.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import ModelError

__all__ = [
    "Compound",
    "Surface",
    "ModelError",
    "friction",
    "prepare",
    "Model",
    "run",
    "models",
    "quantity",
    "build_master_curve",
    "MasterCurve",
    "fit",
    "Fit",
]
__version__: str = _native.__version__

_TAU = 2.0 * np.pi  # exactly 2π in binary: ω = 2π f as the engine's "Hz" converts


def quantity(text: str, kind: str) -> float:
    """The SI value of a quantity with its unit, as the CLI reads it.

    ``kind`` is one of velocity, temperature, pressure, time, length, wavevector,
    frequency (rad/s; "1 Hz" is 2π rad/s), dimensionless. ``quantity("20 C",
    "temperature")`` is 293.15.
    """
    return _native.quantity(text, kind, kind)


def _si(value: Any, kind: str, name: str) -> np.ndarray:
    """An array of SI values from numbers, a unit string or a sequence of either."""
    if isinstance(value, str):
        if kind == "velocity" and ":" in value:
            return np.asarray(_native.velocities(value), dtype=np.float64)
        return np.asarray(_native.quantity(value, kind, name), dtype=np.float64)
    if isinstance(value, (list, tuple)) and any(isinstance(x, str) for x in value):
        return np.asarray(
            [
                _native.quantity(x, kind, f"{name}[{i}]") if isinstance(x, str) else float(x)
                for i, x in enumerate(value)
            ],
            dtype=np.float64,
        )
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: expected numbers in SI units or strings with units ({e})") from None
    return array


def _table(columns: Sequence[str], data: Sequence[Any], as_arrays: bool):
    """The engine's table as a DataFrame or a dict of arrays (text columns as str)."""
    arrays: Dict[str, np.ndarray] = {}
    for name, column in zip(columns, data):
        if isinstance(column, list):
            arrays[name] = np.asarray(column, dtype=object)
        else:
            arrays[name] = column
    if as_arrays:
        return arrays
    try:
        import pandas as pd
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("rubfric: pandas is needed for a DataFrame; pass as_arrays=True") from None
    return pd.DataFrame(arrays, columns=list(columns))


def _load_state(cls, state):
    return cls._from_native(getattr(_native, cls.__name__).from_state(*state))


class Compound:
    """A rubber compound: its complex modulus E*(ω, T), time-temperature shift, and the
    optional thermal and adhesion data of the compound TOML format."""

    __slots__ = ("_native",)

    def __init__(self, *_: Any) -> None:
        raise TypeError("use Compound.builtin(name), Compound.from_toml(path) or Compound.from_dma(...)")

    @classmethod
    def _from_native(cls, native) -> "Compound":
        self = object.__new__(cls)
        self._native = native
        return self

    @classmethod
    def builtin(cls, name: str) -> "Compound":
        """A compound shipped with rubfric (e.g. ``"sbr_tread"``)."""
        return cls._from_native(_native.Compound.builtin(name))

    @classmethod
    def from_toml(cls, path: Union[str, os.PathLike]) -> "Compound":
        """A compound TOML file (the CLI's ``--compound FILE``) and the tables it names."""
        return cls._from_native(_native.Compound.from_toml(os.fspath(path)))

    @classmethod
    def from_dict(cls, table: Dict[str, Any], base: Union[str, os.PathLike] = ".") -> "Compound":
        """A compound from a dict with the keys of a compound TOML file; relative paths
        are resolved against ``base``."""
        return cls._from_native(_native.Compound.from_toml_text(_native.toml_text(table), os.fspath(base)))

    @classmethod
    def from_dma(
        cls,
        path: Union[str, os.PathLike],
        reference_temperature: Union[str, float],
        shift: Dict[str, Any],
        *,
        name: Optional[str] = None,
        poisson_ratio: Optional[float] = None,
        extrapolation: Optional[str] = None,
        smooth: Optional[bool] = None,
        thermal: Optional[Dict[str, Any]] = None,
        adhesion: Optional[Dict[str, Any]] = None,
    ) -> "Compound":
        """A compound from a DMA master-curve table (frequency, E', E'') at
        ``reference_temperature`` with the shift ``shift`` (e.g. ``{"wlf": {"c1": 8.86,
        "c2": "101.6 K"}}``); the other keys as in a compound TOML file."""
        path = os.path.abspath(os.fspath(path))
        if not isinstance(reference_temperature, str):
            reference_temperature = f"{float(reference_temperature)!r} K"
        modulus: Dict[str, Any] = {"reference_temperature": reference_temperature, "table": path}
        if extrapolation is not None:
            modulus["extrapolation"] = extrapolation
        if smooth is not None:
            modulus["smooth"] = smooth
        table: Dict[str, Any] = {
            "name": name or os.path.splitext(os.path.basename(path))[0],
            "modulus": modulus,
            "shift": shift,
        }
        if poisson_ratio is not None:
            table["poisson_ratio"] = poisson_ratio
        if thermal is not None:
            table["thermal"] = thermal
        if adhesion is not None:
            table["adhesion"] = adhesion
        return cls.from_dict(table)

    @property
    def name(self) -> str:
        return self._native.name

    @property
    def description(self) -> str:
        return self._native.description

    @property
    def reference_temperature(self) -> float:
        """Reference temperature of the master curve, K."""
        return self._native.reference_temperature

    @property
    def has_thermal(self) -> bool:
        """Whether the compound has the thermal constants flash heating needs."""
        return self._native.has_thermal

    def warnings(self) -> list:
        """The engine's sanity warnings about the compound (``rubfric material`` prints them)."""
        return self._native.warnings()

    def modulus(self, frequency_hz: Any, temperature_k: Any) -> np.ndarray:
        """E* = E' + iE'' in Pa (complex array of the broadcast shape) at frequencies in Hz
        (or strings with units, "10 Hz", "1e3 rad/s") and temperatures in K (or "20 C")."""
        if isinstance(frequency_hz, str) or (
            isinstance(frequency_hz, (list, tuple)) and any(isinstance(x, str) for x in frequency_hz)
        ):
            omega = _si(frequency_hz, "frequency", "frequency")
        else:
            omega = _TAU * _si(frequency_hz, "dimensionless", "frequency")
        temperature = _si(temperature_k, "temperature", "temperature")
        omega, temperature = _broadcast({"frequency": omega, "temperature": temperature})
        flat = self._native.modulus(_flat(omega), _flat(temperature))
        return flat.reshape(omega.shape)

    def shift(self, temperature_k: Any) -> np.ndarray:
        """log10 a_T at temperatures in K (or strings with units), the array's shape."""
        temperature = _si(temperature_k, "temperature", "temperature")
        return self._native.log10_shift(_flat(temperature)).reshape(temperature.shape)

    def __reduce__(self):
        return (_load_state, (Compound, self._native.state()))

    def __repr__(self) -> str:
        return f"Compound({self.name!r})"


class Surface:
    """A rough surface as the friction models see it: a power spectrum, Klüppel's
    descriptors, the GrETA road, where given."""

    __slots__ = ("_native",)

    def __init__(self, *_: Any) -> None:
        raise TypeError("use Surface.builtin(name), Surface.from_file(path), Surface.from_psd(q, c), ...")

    @classmethod
    def _from_native(cls, native) -> "Surface":
        self = object.__new__(cls)
        self._native = native
        return self

    @classmethod
    def builtin(cls, name: str) -> "Surface":
        """A surface shipped with rubfric (e.g. ``"asphalt_sharp"``)."""
        return cls._from_native(_native.Surface.builtin(name))

    @classmethod
    def from_file(cls, path: Union[str, os.PathLike]) -> "Surface":
        """A surface file as the CLI's ``--surface FILE`` reads it: a PSD CSV, a surface
        TOML, or a topography in any instrument format the CLI reads (with its sidecar)."""
        return cls._from_native(_native.Surface.from_file(os.fspath(path)))

    @classmethod
    def from_dict(cls, table: Dict[str, Any], base: Union[str, os.PathLike] = ".") -> "Surface":
        """A surface from a dict with the keys of a surface TOML file (``self_affine``,
        ``kluppel``, ``greta``, ``psd``, ``topography``, ...)."""
        return cls._from_native(_native.Surface.from_toml_text(_native.toml_text(table), os.fspath(base)))

    @classmethod
    def from_psd(cls, q: Any, c: Any) -> "Surface":
        """An isotropic 2-D PSD table: wavevectors q (rad/m) and C(q) (m^4, Persson's
        convention)."""
        q = np.ascontiguousarray(q, dtype=np.float64)
        c = np.ascontiguousarray(c, dtype=np.float64)
        if q.ndim != 1 or c.ndim != 1:
            raise ValueError(f"from_psd: q and c must be 1-D arrays (got shapes {q.shape} and {c.shape})")
        return cls._from_native(_native.Surface.from_psd(q, c))

    @classmethod
    def self_affine(cls, *, hurst: float, q0: Any, q1: Any, rms_height: Any = None, c0: Any = None,
                    q_rolloff: Any = None) -> "Surface":
        """A self-affine PSD (the scenario's ``self_affine = {...}``): SI numbers or strings
        with units; ``rms_height`` or ``c0``."""
        table = {"hurst": hurst, "q0": q0, "q1": q1, "rms_height": rms_height, "c0": c0, "q_rolloff": q_rolloff}
        return cls.from_dict({"self_affine": _quantities(table, {"q0": "1/m", "q1": "1/m", "q_rolloff": "1/m",
                                                                  "rms_height": "m", "c0": "m^4"})})

    @classmethod
    def kluppel(cls, *, fractal_dimension: float, xi_perp: Any, xi_par: Any) -> "Surface":
        """Klüppel's descriptors (the scenario's ``kluppel = {...}``)."""
        table = {"fractal_dimension": fractal_dimension, "xi_perp": xi_perp, "xi_par": xi_par}
        return cls.from_dict({"kluppel": _quantities(table, {"xi_perp": "m", "xi_par": "m"})})

    @property
    def description(self) -> str:
        return self._native.description

    def stats(self) -> Dict[str, Any]:
        """Roughness descriptors (SI): the PSD's range, rms height and slope; Klüppel's
        descriptors and the GrETA road where the surface has them."""
        return self._native.stats()

    def psd(self, q: Any = None, kind: str = "persson", points: int = 200) -> Tuple[np.ndarray, np.ndarray]:
        """(q, C): the isotropic 2-D PSD at ``q`` (rad/m; default ``points`` log-spaced over
        its support), in Persson's convention or ``kind="jjp"`` (contact.engineering)."""
        if q is None:
            lo, hi = self._native.support()
            q = np.logspace(np.log10(lo), np.log10(hi), points)
        q = np.asarray(q, dtype=np.float64)
        return q, self._native.psd(_flat(q), kind).reshape(q.shape)

    def __reduce__(self):
        return (_load_state, (Surface, self._native.state()))

    def __repr__(self) -> str:
        return f"Surface({self.description!r})"


def _quantities(table: Dict[str, Any], units: Dict[str, str]) -> Dict[str, Any]:
    """Drops None; a bare number of a dimensional key gets its SI unit written out
    exactly (repr of a float reads back to the same float)."""
    out = {}
    for key, value in table.items():
        if value is None:
            continue
        if key in units and not isinstance(value, str):
            value = f"{float(value)!r} {units[key]}"
        out[key] = value
    return out


def _flat(a: Any) -> np.ndarray:
    """A contiguous, aligned float64 copy-if-needed, flattened (arrays that came through
    Dask's serialisation may be neither)."""
    return np.require(a, dtype=np.float64, requirements=["C", "A"]).ravel()


def _broadcast(named: Dict[str, np.ndarray]):
    try:
        return np.broadcast_arrays(*named.values())
    except ValueError:
        shapes = ", ".join(f"{k} {v.shape}" for k, v in named.items())
        raise ValueError(f"shapes do not broadcast together: {shapes}") from None


def _points(velocity, temperature, pressure, standstill_time):
    named = {
        "velocity": _si(velocity, "velocity", "velocity"),
        "temperature": _si(temperature, "temperature", "temperature"),
        "pressure": _si(pressure, "pressure", "pressure"),
    }
    if standstill_time is not None:
        named["standstill_time"] = _si(standstill_time, "time", "standstill_time")
    arrays = _broadcast(named)
    if arrays[0].size == 0:
        raise ValueError(f"no points: the broadcast shape is {arrays[0].shape}")
    flat = [_flat(a) for a in arrays]
    return flat[0], flat[1], flat[2], (flat[3] if standstill_time is not None else None), arrays[0].shape


def friction(
    model: str,
    compound: Compound,
    surface: Surface,
    velocity: Any,
    temperature: Any,
    pressure: Any,
    *,
    standstill_time: Any = None,
    as_arrays: bool = False,
    strict: bool = False,
    threads: Optional[int] = None,
    **options: Any,
):
    """Friction of ``model`` at every point of the broadcast of ``velocity`` (m/s),
    ``temperature`` (K) and ``pressure`` (Pa), with the model's options as keywords (as
    ``--option KEY=VALUE``: ``flash=True``, ``q1="1e6 1/m"``, ``adhesion="persson"``).

    Returns the table of ``rubfric friction --out``: ``velocity_m_per_s``,
    ``temperature_k``, ``pressure_pa`` (``standstill_time_s``), ``mu``, ``mu_<part>``,
    ``area_ratio``, the model's diagnostics, ``status`` (empty for a result), one row per
    point. ``strict=True`` raises :class:`ModelError` at the first point without a result.
    ``threads`` sets the engine's threads (default: one per core).
    """
    _check_model_objects(compound, surface)
    v, t, p, s, _shape = _points(velocity, temperature, pressure, standstill_time)
    prepared = _native.Model(model, compound._native, surface._native, options, threads)
    return _table(*prepared.evaluate(v, t, p, s, strict, threads), as_arrays)


class Model:
    """A friction model prepared for one compound and surface with its options
    (:func:`prepare`): evaluate it at many points without preparing it again."""

    __slots__ = ("_native", "name")

    def __init__(self, model: str, compound: Compound, surface: Surface, threads: Optional[int] = None,
                 **options: Any) -> None:
        _check_model_objects(compound, surface)
        self.name = model
        self._native = _native.Model(model, compound._native, surface._native, options, threads)

    def friction(self, velocity: Any, temperature: Any, pressure: Any, *, standstill_time: Any = None,
                 as_arrays: bool = False, strict: bool = False, threads: Optional[int] = None):
        """The table of :func:`friction` at the broadcast points."""
        v, t, p, s, _shape = _points(velocity, temperature, pressure, standstill_time)
        return _table(*self._native.evaluate(v, t, p, s, strict, threads), as_arrays)

    def __repr__(self) -> str:
        return f"Model({self.name!r})"


def prepare(model: str, compound: Compound, surface: Surface, *, threads: Optional[int] = None,
            **options: Any) -> Model:
    """``model`` prepared for ``compound`` and ``surface`` with its options; ``.friction(v,
    T, p)`` then gives what :func:`friction` gives, without preparing the model each time."""
    return Model(model, compound, surface, threads, **options)


def _check_model_objects(compound, surface):
    if not isinstance(compound, Compound):
        raise ValueError(f"compound: expected a rubfric.Compound, got {type(compound).__name__}")
    if not isinstance(surface, Surface):
        raise ValueError(f"surface: expected a rubfric.Surface, got {type(surface).__name__}")


def _scenario_source(scenario: Any) -> Tuple[str, str]:
    """(text, base directory) of a scenario file or dict."""
    if isinstance(scenario, dict):
        return _native.toml_text(scenario), os.getcwd()
    if isinstance(scenario, (str, os.PathLike)):
        path = os.fspath(scenario)
        return _native.read_scenario(path), os.path.dirname(path)
    raise ValueError(f"scenario: expected a path or a dict, got {type(scenario).__name__}")


def plan(scenario: Any, threads: Optional[int] = None):
    """The scenario parsed, its inputs loaded and its models prepared (the work of
    ``rubfric run`` before the chunks)."""
    text, base = _scenario_source(scenario)
    return _native.ScenarioPlan.load(text, base, None, threads)


def run(scenario: Any, out: Optional[Union[str, os.PathLike]] = None, threads: Optional[int] = None,
        *, force: bool = False, resume: bool = False, strict: bool = False,
        max_points: Optional[int] = None, as_arrays: bool = False):
    """Runs a scenario (a TOML file or a dict with its keys) as ``rubfric run`` does and
    returns its results table (the columns of ``results.csv``; with ``[uncertainty.MODEL]``
    the sensitivity band too: ``mu_low``, ``mu_high`` and ``band_status``).

    With ``out``, writes the run directory ``rubfric run --out OUT`` writes, by the CLI's
    own code: ``results.csv``, ``summary.json``, the plots and ``index.html`` the scenario's
    ``[output]`` asks for, and the journal and manifest; ``force=True`` replaces the outputs
    of an earlier run there (only the files it wrote; a folder that never held a run is
    refused), ``resume=True`` continues an interrupted run, ``strict=True`` stops at the
    first point a model cannot give (as ``--force``, ``--resume``, ``--strict``).
    ``max_points`` is ``--max-points``. Example::

        table = rubfric.run("scenario.toml", out="run1")   # run1/results.csv, summary.json, ...
    """
    if out is None:
        if force or resume:
            raise ValueError("force and resume need a run directory (out=...)")
        prepared = plan(scenario, threads)
        chunks = prepared.evaluate(list(range(prepared.chunk_count)), threads)
        return _table(*prepared.table(chunks), as_arrays)
    limit = _native.DEFAULT_MAX_POINTS if max_points is None else int(max_points)
    if isinstance(scenario, dict):
        path, text, base = None, _native.toml_text(scenario), os.getcwd()
    elif isinstance(scenario, (str, os.PathLike)):
        path, text, base = os.fspath(scenario), None, ""
    else:
        raise ValueError(f"scenario: expected a path or a dict, got {type(scenario).__name__}")
    _lines, _failed, table = _native.run_directory(path, text, base, os.fspath(out), threads, limit,
                                                   bool(force), bool(resume), bool(strict))
    if table is None:  # a resumed run that was complete: its results, computed again
        return run(scenario, None, threads, as_arrays=as_arrays)
    return _table(*table, as_arrays)


# ---------------------------------------------------------------- calibration


def _csv_of(table: Any, what: str) -> bytes:
    """The CSV bytes the engine's reader takes, from a DataFrame or a dict of columns
    (header = the column names, units as in the CLI's headers, e.g. ``"T [C]"``); numbers
    in Python's shortest round-trip form, so the engine reads the same doubles."""
    if hasattr(table, "to_csv") and hasattr(table, "columns"):
        columns = {str(c): np.asarray(table[c]) for c in table.columns}
    elif isinstance(table, dict):
        columns = {str(k): np.asarray(v) for k, v in table.items()}
    else:
        raise ValueError(f"{what}: expected a path, a pandas.DataFrame or a dict of columns, "
                         f"got {type(table).__name__}")
    if not columns:
        raise ValueError(f"{what}: the table has no columns")
    lengths = {len(np.atleast_1d(v)) for v in columns.values()}
    if len(lengths) != 1:
        raise ValueError(f"{what}: the columns differ in length")
    for name in columns:
        if any(ch in name for ch in ',"\n\r'):
            raise ValueError(f"{what}: column name {name!r} holds a comma, quote or line break")

    def cell(x: Any) -> str:
        if isinstance(x, (float, np.floating)):
            return repr(float(x)) if np.isfinite(x) else str(float(x))
        text = str(x)
        if any(ch in text for ch in ',"\n\r'):
            raise ValueError(f"{what}: cell {text!r} holds a comma, quote or line break")
        return text

    lines = [",".join(columns)]
    cols = [np.atleast_1d(v) for v in columns.values()]
    for i in range(lengths.pop()):
        lines.append(",".join(cell(c[i]) for c in cols))
    return ("\n".join(lines) + "\n").encode("utf-8")


def _table_input(table: Any, what: str) -> Tuple[bytes, str]:
    """(bytes, name in messages) of a table given as a path, a DataFrame or a dict."""
    if isinstance(table, (str, os.PathLike)):
        path = os.fspath(table)
        try:
            with open(path, "rb") as f:
                return f.read(), path
        except OSError as e:
            raise ValueError(f"{path}: {e.strerror or e}") from None
    return _csv_of(table, what), f"{what} table"


def _write_files(files: Sequence[Tuple[str, str]], force: bool) -> None:
    """Writes (path, text) pairs in order, each whole (a temporary file renamed), none
    over an existing file unless ``force`` (all checked before the first is written)."""
    if not force:
        for path, _ in files:
            if os.path.exists(path):
                raise ValueError(f"{path}: exists; use force=True to replace it (or choose another out)")
    for path, text in files:
        tmp = os.path.join(os.path.dirname(path) or ".", f".{os.path.basename(path)}.{os.getpid()}.tmp")
        try:
            with open(tmp, "w", encoding="utf-8", newline="") as f:
                f.write(text)
            os.replace(tmp, path)
        except OSError as e:
            if os.path.exists(tmp):
                os.remove(tmp)
            raise ValueError(f"{path}: {e.strerror or e}") from None


class MasterCurve:
    """A master curve built by :func:`build_master_curve` (``rubfric material build``).

    Attributes: ``compound`` (a :class:`Compound`, usable by :func:`friction` at once),
    ``reference_temperature`` (K), ``temperatures`` (K) and ``log10_shift_factor`` (the
    ``log10 aT`` applied to each sweep), ``pairs`` (the measured shift between neighbouring
    temperatures: ``log10_increment``, ``standard_error``, ``rms_mismatch_decades``),
    ``shift`` (the fitted law: ``{"law": "wlf", "c1", "c1_standard_error", "c2_k",
    "c2_standard_error_k", "correlation", ...}``, ``{"law": "arrhenius",
    "activation_energy_j", "activation_energy_standard_error_j", ...}`` or ``{"law":
    "free"}``), ``angular_frequency`` (rad/s), ``storage_modulus`` and ``loss_modulus``
    (Pa) of the curve at the reference temperature, ``warnings`` (van Gurp-Palmen: where
    superposition may not hold), ``flagged_temperatures`` (K), and the files the CLI
    writes: ``compound_toml``, ``master_csv``, ``shift_csv`` (free shift only; else None)
    under the names ``master_file`` / ``shift_file`` beside the TOML.
    """

    def __init__(self, result: Dict[str, Any]) -> None:
        self.compound: Compound = Compound._from_native(result["compound"])
        self.reference_temperature: float = result["reference_temperature_k"]
        self.temperatures: np.ndarray = result["temperatures_k"]
        self.log10_shift_factor: np.ndarray = result["log10_shift_factor"]
        self.pairs: list = result["pairs"]
        self.shift: Dict[str, Any] = result["shift"]
        self.angular_frequency: np.ndarray = result["angular_frequency_rad_per_s"]
        self.storage_modulus: np.ndarray = result["storage_modulus_pa"]
        self.loss_modulus: np.ndarray = result["loss_modulus_pa"]
        self.smoothing_rms_relative_residual: Optional[float] = result["smoothing_rms_relative_residual"]
        self.warnings: list = result["warnings"]
        self.flagged_temperatures: list = result["flagged_temperatures_k"]
        self.compound_toml: str = result["compound_toml"]
        self.master_csv: str = result["master_csv"]
        self.shift_csv: Optional[str] = result["shift_csv"]
        self.master_file: str = result["master_file"]
        self.shift_file: str = result["shift_file"]

    def __repr__(self) -> str:
        return (f"MasterCurve({self.compound.name!r}, {len(self.temperatures)} temperatures, "
                f"shift {self.shift['law']})")


def build_master_curve(
    sweeps: Any,
    reference_temperature: Union[str, float],
    *,
    shift: str = "wlf",
    vertical_shift: str = "none",
    points_per_decade: int = 10,
    phase_tolerance: Optional[float] = None,
    smooth: bool = False,
    poisson_ratio: float = 0.5,
    name: Optional[str] = None,
    out: Optional[Union[str, os.PathLike]] = None,
    force: bool = False,
) -> MasterCurve:
    """A compound from isothermal DMA sweeps by time-temperature superposition, as
    ``rubfric material build SWEEPS --reference-temperature T --out OUT`` builds it.

    ``sweeps``: a sweeps file (CSV with temperature, frequency and modulus columns, units
    in the header), or a ``pandas.DataFrame`` / dict of arrays with such columns (e.g.
    ``temperature_k, frequency_hz, storage_modulus_pa, loss_modulus_pa``, or ``"T [C]"``,
    ``"E' [MPa]"``, tan δ, shear moduli). ``reference_temperature``: K or a string with
    unit (``"20 C"``). ``shift``: ``"wlf"``, ``"arrhenius"`` or ``"free"`` (the measured
    shifts as a table); ``vertical_shift``: ``"none"`` or ``"density"`` (b_T = T/T_ref).
    ``phase_tolerance`` (degrees, default the CLI's) sets the van Gurp-Palmen check.
    With ``out`` (the compound TOML's path), writes the files the CLI writes (the tables
    beside it, the TOML last; an existing file is replaced only with ``force=True``).

    Example::

        mc = rubfric.build_master_curve("sweeps.csv", "20 C", shift="wlf")
        print(mc.shift["c1"], "±", mc.shift["c1_standard_error"])
        table = rubfric.friction("persson", mc.compound, road, velocity="1e-6:10:36",
                                 temperature="20 C", pressure="0.3 MPa")

    Bad input raises ``ValueError`` with the engine's message (file, line, column).
    """
    data, source = _table_input(sweeps, "sweeps")
    if isinstance(reference_temperature, str):
        reference = _native.quantity(reference_temperature, "temperature", "reference_temperature")
    else:
        reference = float(reference_temperature)
    tolerance = _native.DEFAULT_PHASE_TOLERANCE_DEG if phase_tolerance is None else float(phase_tolerance)
    if isinstance(points_per_decade, bool) or not isinstance(points_per_decade, (int, np.integer)) \
            or points_per_decade < 0:
        raise ValueError("points_per_decade: give a whole number between 1 and 1000")
    target = os.fspath(out) if out is not None else "compound.toml"
    result = MasterCurve(_native.build_master_curve(
        data, source, reference, shift, vertical_shift, int(points_per_decade), tolerance,
        bool(smooth), float(poisson_ratio), name, target,
    ))
    if out is not None:
        folder = os.path.dirname(target)
        files = [(os.path.join(folder, result.master_file), result.master_csv)]
        if result.shift_csv is not None:
            files.append((os.path.join(folder, result.shift_file), result.shift_csv))
        files.append((target, result.compound_toml))
        _write_files(files, force)
    return result


class Fit:
    """A model fitted by :func:`fit` (``rubfric fit``).

    Attributes: ``model``; ``parameters`` (one dict per fitted option: ``name``, ``unit``
    (SI), and ``value``, ``standard_error``, ``at_bound``, or ``not_identifiable`` with the
    reason); ``values`` (name -> value in SI, identifiable parameters only);
    ``standard_errors`` (name -> standard error); ``not_identifiable`` (name -> reason: a
    direction the data do not determine gets no number); ``correlation`` (matrix in the
    order of ``names``, None in the rows and columns of parameters not identified);
    ``chi_square``, ``degrees_of_freedom``, ``reduced_chi_square``, ``rms_residual``,
    ``residuals`` and ``fitted_mu`` (per measured point), ``evaluations``; and
    ``fitted_toml``, the text ``rubfric fit --out`` writes (``[models.NAME]`` a scenario
    takes as it is, ``[fit]`` with the statistics).
    """

    def __init__(self, result: Dict[str, Any]) -> None:
        self.model: str = result["model"]
        self.parameters: list = result["parameters"]
        self.names: list = [p["name"] for p in self.parameters]
        self.values: Dict[str, float] = {p["name"]: p["value"] for p in self.parameters if "value" in p}
        self.standard_errors: Dict[str, float] = {
            p["name"]: p["standard_error"] for p in self.parameters if "value" in p
        }
        self.not_identifiable: Dict[str, str] = {
            p["name"]: p["not_identifiable"] for p in self.parameters if "not_identifiable" in p
        }
        self.correlation: list = result["correlation"]
        self.chi_square: float = result["chi_square"]
        self.degrees_of_freedom: int = result["degrees_of_freedom"]
        self.reduced_chi_square: float = result["reduced_chi_square"]
        self.rms_residual: float = result["rms_residual"]
        self.residuals: np.ndarray = result["residuals"]
        self.fitted_mu: np.ndarray = result["fitted_mu"]
        self.evaluations: int = result["evaluations"]
        self.fitted_toml: str = result["fitted_toml"]

    def __repr__(self) -> str:
        return f"Fit({self.model!r}, {self.values!r}, not identifiable {list(self.not_identifiable)!r})"


def fit(
    model: str,
    compound: Compound,
    surface: Surface,
    data: Any,
    parameters: Union[str, Sequence[str]],
    *,
    bounds: Optional[Dict[str, Tuple[Any, Any]]] = None,
    temperature: Any = None,
    pressure: Any = None,
    residuals: str = "log",
    out: Optional[Union[str, os.PathLike]] = None,
    force: bool = False,
    **options: Any,
) -> Fit:
    """The named ``parameters`` of ``model`` calibrated to measured friction by
    Levenberg-Marquardt, as ``rubfric fit`` does.

    ``data``: a file, ``pandas.DataFrame`` or dict of arrays with the columns of
    ``rubfric friction`` (``velocity_m_per_s``, ``mu``, optionally ``temperature_k``,
    ``pressure_pa``, ``standstill_time_s``; other unit headers such as ``"v [mm/s]"``
    accepted). ``temperature``/``pressure`` (SI or strings with units) stand for a column
    the table does not have. Start values of the parameters and the fixed options go in
    ``**options`` as in :func:`friction` (``q1="1e5 1/m"``); ``bounds`` maps a parameter
    to ``(low, high)`` (SI numbers or strings with units). ``residuals``: ``"log"`` or
    ``"linear"``. With ``out``, writes the ``fitted.toml`` the CLI writes.

    Example::

        f = rubfric.fit("kluppel-heinrich", compound, road, "mu.csv", ["b", "s"],
                        b=60, s=1.05, bounds={"s": (1.0, 2.0)})
        print(f.values, f.standard_errors, f.not_identifiable)

    Bad input raises ``ValueError`` naming the file, line or parameter; a model that
    cannot give a result at a measured point raises :class:`ModelError`.
    """
    _check_model_objects(compound, surface)
    source_bytes, source = _table_input(data, "data")
    names = [p.strip() for p in parameters.split(",")] if isinstance(parameters, str) else list(parameters)
    for n in names:
        if not isinstance(n, str) or not n.strip():
            raise ValueError(f"parameters: expected option names, got {n!r}")
    bound_list = []
    for key, pair in (bounds or {}).items():
        if not isinstance(pair, (tuple, list)) or len(pair) != 2:
            raise ValueError(f"bounds[{key}]: expected (low, high), got {pair!r}")
        bound_list.append((str(key), pair[0], pair[1]))

    def condition(value: Any, kind: str) -> Optional[float]:
        if value is None:
            return None
        if isinstance(value, str):
            return _native.quantity(value, kind, kind)
        return float(value)

    result = Fit(_native.fit(
        model, compound._native, surface._native, source_bytes, source, names, bound_list,
        condition(temperature, "temperature"), condition(pressure, "pressure"), residuals, options,
    ))
    if out is not None:
        _write_files([(os.fspath(out), result.fitted_toml)], force)
    return result


def models() -> list:
    """The friction models of this build: dicts of name, summary, options, static_friction."""
    return [
        {"name": n, "summary": s, "options": list(o), "static_friction": st}
        for (n, s, o, st) in _native.models()
    ]
