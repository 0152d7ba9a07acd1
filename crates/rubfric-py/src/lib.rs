//! `rubfric._native`: the Python bindings of the rubfric engine.
//!
//! The bindings hold no physics: every number comes from the engine functions behind
//! `rubfric friction` and `rubfric run` (the scenario parser, [`Plan`], [`Instance`],
//! [`ResultsTable`]), so a point computed from Python is the CLI's point, bit for bit. This
//! module converts values at the edge (NumPy arrays, Python dicts, unit strings), releases
//! the GIL while the engine computes, and turns the engine's errors into Python exceptions:
//! `ValueError` for bad input, `ModelError` (a `ValueError`) for a model asked outside its
//! range. The user-facing API (broadcasting, pandas, Dask) is the Python package
//! `python/rubfric`.

use numpy::{Complex64, PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use numpy::{PyUntypedArrayMethods, ToPyArray};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use pyo3::IntoPyObjectExt;
use rubfric::fit::{
    build_master_curve as build_master_curve_engine, fit_model, free_parameters,
    observations as fit_observations, BoundValue, BuiltShift, FitArgumentError, FitError,
    ModelFitProblem, ParameterOutcome, ResidualForm, ShiftLaw, StatedBound, SuperpositionOptions,
    VerticalShiftRule, DEFAULT_PHASE_TOLERANCE_DEG,
};
use rubfric::friction::{Catalog, CatalogError, Conditions, FrictionError, OptionKind};
use rubfric::io::calibrated::{compound_toml, fitted_toml, master_curve_csv, shift_table_csv};
use rubfric::io::compound::{parse_compound_with, resolve_compound_with};
use rubfric::io::files::{InputFile, InputFiles};
use rubfric::io::friction_data::read_friction_data;
use rubfric::io::sweeps::read_sweeps;
use rubfric::material::{compound_warnings, Compound, PronyFitOptions};
use rubfric::scenario::results::Cell;
use rubfric::scenario::{
    parse_scenario, velocity_range, BandValues, ChunkValues, Instance, Plan, PlanError, PlanSize,
    PointValues, ResultsTable, RunError,
};
use rubfric::surface::input::parse_surface_table;
use rubfric::surface::psd::{Convention, PsdKind};
use rubfric::surface::{resolve_surface_with, Surface, SurfaceSpec, TabulatedPsd};
use rubfric::units::{self, Kind};
use rubfric_cli::commands::run::{RunArgs, DEFAULT_MAX_POINTS};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

create_exception!(
    _native,
    ModelError,
    PyValueError,
    "A friction model cannot give a result for these inputs: a point outside its range \
     (with strict=True), or a model that refuses the compound or surface."
);

fn bad_input(message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// A model that cannot be built: `ModelError` when the compound or surface is outside its
/// range, `ValueError` when an input is missing or wrong.
fn catalog_error(e: CatalogError) -> PyErr {
    match &e {
        CatalogError::Build {
            source:
                FrictionError::OutOfRange(_) | FrictionError::Material(_) | FrictionError::Numerics(_),
            ..
        } => ModelError::new_err(e.to_string()),
        _ => bad_input(e),
    }
}

fn run_error(e: RunError) -> PyErr {
    match e {
        RunError::Callback(m) => ModelError::new_err(m),
        other => ModelError::new_err(other.to_string()),
    }
}

/// A rayon pool of `threads` threads, or `None` for the global pool (one thread per core).
fn pool(threads: Option<usize>) -> PyResult<Option<rayon::ThreadPool>> {
    match threads {
        None => Ok(None),
        Some(0) => Err(bad_input("threads: give at least 1")),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(Some)
            .map_err(|e| bad_input(format!("threads: {e}"))),
    }
}

fn on_pool<T: Send>(pool: &Option<rayon::ThreadPool>, f: impl FnOnce() -> T + Send) -> T {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

// ---------------------------------------------------------------- values at the edge

/// The unit kind of a quantity by its name in the Python API.
fn kind(name: &str) -> PyResult<Kind> {
    Ok(match name {
        "velocity" => Kind::Velocity,
        "temperature" => Kind::Temperature,
        "pressure" => Kind::Pressure,
        "time" => Kind::Time,
        "length" => Kind::Length,
        "wavevector" => Kind::Wavevector,
        "frequency" => Kind::AngularFrequency,
        "dimensionless" => Kind::Dimensionless,
        other => return Err(bad_input(format!("unknown kind of quantity '{other}'"))),
    })
}

/// A quantity with its unit (`"0.3 MPa"`, `"20 C"`), in SI units; the error names `what`.
#[pyfunction]
fn quantity(text: &str, kind_name: &str, what: &str) -> PyResult<f64> {
    units::parse(text, kind(kind_name)?).map_err(|e| bad_input(format!("{what}: {e}")))
}

/// The velocities of a range `FROM:TO:N` (N log-spaced points), as `--velocities` gives them.
#[pyfunction]
fn velocities(text: &str) -> PyResult<Vec<f64>> {
    velocity_range(text).map_err(|e| bad_input(format!("velocity: {e}")))
}

/// The text of a scenario file (the CLI's reader: size and encoding checked).
#[pyfunction]
fn read_scenario(path: PathBuf) -> PyResult<String> {
    rubfric::io::text::read_text(&path).map_err(|e| bad_input(format!("{}: {e}", path.display())))
}

/// A Python value as TOML (dict, list, str, bool, int, float), for scenarios and tables
/// given as dicts.
fn toml_value(obj: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(obj.extract().map_err(|_| {
            bad_input(format!("{at}: the integer is too large"))
        })?));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(dict) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in dict.iter() {
            let key: String = k
                .extract()
                .map_err(|_| bad_input(format!("{at}: keys must be strings")))?;
            let inner = if at.is_empty() {
                key.clone()
            } else {
                format!("{at}.{key}")
            };
            table.insert(key, toml_value(&v, &inner)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for (i, item) in obj.try_iter()?.enumerate() {
            items.push(toml_value(&item?, &format!("{at}[{i}]"))?);
        }
        return Ok(toml::Value::Array(items));
    }
    // NumPy scalars and other numbers
    if let Ok(i) = obj.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(bad_input(format!(
        "{at}: cannot use a {} here (give a dict, list, str, bool, int or float)",
        obj.get_type().name()?
    )))
}

/// The TOML text of a dict (a scenario, a compound or surface table).
#[pyfunction]
fn toml_text(table: &Bound<'_, PyDict>) -> PyResult<String> {
    let value = toml_value(table.as_any(), "")?;
    toml::to_string(&value).map_err(|e| bad_input(format!("cannot write the table as TOML: {e}")))
}

type FileState = Vec<(String, Option<Vec<u8>>)>;

/// A table for Python: column names and one column each (an array or a list of str).
type TableObject = (Vec<String>, Vec<Py<PyAny>>);

/// One chunk's values for Python: an array (one row per velocity: mu, area_ratio, the
/// contributions, the diagnostics, and for an instance with a band its low and high end),
/// the statuses, and for an instance with a band the band statuses.
type ChunkObject = (Py<PyAny>, Vec<Option<String>>, Option<Vec<Option<String>>>);

/// One chunk's values back from Python, as [`ChunkObject`] gives them.
type ChunkInput<'py> = (
    PyReadonlyArray2<'py, f64>,
    Vec<Option<String>>,
    Option<Vec<Option<String>>>,
);

fn files_state(files: &[InputFile]) -> FileState {
    files
        .iter()
        .map(|f| {
            (
                f.path.display().to_string(),
                f.bytes.as_ref().map(|b| b.to_vec()),
            )
        })
        .collect()
}

fn input_files(state: &FileState) -> InputFiles {
    InputFiles::from_files(
        state
            .iter()
            .map(|(path, bytes)| InputFile {
                path: PathBuf::from(path),
                bytes: bytes.as_ref().map(|b| Arc::from(b.as_slice())),
            })
            .collect(),
    )
}

fn files_object<'py>(py: Python<'py>, files: &FileState) -> PyResult<Bound<'py, PyList>> {
    let items: Vec<Bound<'py, PyTuple>> = files
        .iter()
        .map(|(path, bytes)| {
            let b: Option<Bound<'py, PyBytes>> = bytes.as_ref().map(|b| PyBytes::new(py, b));
            PyTuple::new(
                py,
                [path.into_pyobject(py)?.into_any(), b.into_pyobject(py)?],
            )
        })
        .collect::<PyResult<_>>()?;
    PyList::new(py, items)
}

/// The table as (column names, columns): a float64 array per numeric column (NaN for an
/// empty cell), a list of str per text column (`model`, `status`, word options; "" for an
/// empty cell).
fn table_object(py: Python<'_>, table: &ResultsTable) -> PyResult<TableObject> {
    let mut columns = Vec::with_capacity(table.columns.len());
    for (k, name) in table.columns.iter().enumerate() {
        let cells = table.rows.iter().map(|r| &r[k]);
        let text = name == "model"
            || name == "status"
            || table.rows.iter().any(|r| matches!(r[k], Cell::Text(_)));
        let column: Py<PyAny> = if text {
            let words: Vec<String> = cells
                .map(|c| match c {
                    Cell::Text(s) => s.clone(),
                    Cell::Number(x) => format!("{x:?}"),
                    Cell::Empty => String::new(),
                })
                .collect();
            PyList::new(py, words)?.into_any().unbind()
        } else {
            let numbers: Vec<f64> = cells
                .map(|c| match c {
                    Cell::Number(x) => *x,
                    _ => f64::NAN,
                })
                .collect();
            PyArray1::from_vec(py, numbers).into_any().unbind()
        };
        columns.push(column);
    }
    Ok((table.columns.clone(), columns))
}

// ---------------------------------------------------------------- compounds and surfaces

/// How a compound or a surface was given, enough to load it again elsewhere (pickling, Dask
/// workers): the source's `kind` and `text` (a name, a path or TOML text, its relative paths
/// against `base`), with the bytes of every file read. The kinds are those of
/// [`PyCompound::load`] and [`PySurface::load`].
#[derive(Clone)]
struct SourceState {
    kind: String,
    text: String,
    base: String,
    files: FileState,
}

impl SourceState {
    fn new(kind: impl Into<String>, text: String, base: String) -> Self {
        Self {
            kind: kind.into(),
            text,
            base,
            files: Vec::new(),
        }
    }

    /// What `read` makes of this source and its files, read without the GIL; the state
    /// comes back with the bytes of every file read.
    fn load<T: Send>(
        mut self,
        py: Python<'_>,
        read: impl FnOnce(&Self, &InputFiles) -> Result<T, String> + Send,
    ) -> PyResult<(Arc<T>, Self)> {
        let (value, files) = py.detach(|| {
            let files = input_files(&self.files);
            (read(&self, &files), files.files())
        });
        self.files = files_state(&files);
        Ok((Arc::new(value.map_err(bad_input)?), self))
    }

    /// `(kind, text, base, files)` for `from_state`, with `middle` (a surface's PSD table)
    /// before the files.
    fn to_tuple<'py>(
        &self,
        py: Python<'py>,
        middle: Vec<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let mut items = vec![
            self.kind.clone().into_pyobject(py)?.into_any(),
            self.text.clone().into_pyobject(py)?.into_any(),
            self.base.clone().into_pyobject(py)?.into_any(),
        ];
        items.extend(middle);
        items.push(files_object(py, &self.files)?.into_any());
        PyTuple::new(py, items)
    }
}

// ---------------------------------------------------------------- compounds

/// A compound: its viscoelastic modulus, shift and optional thermal and adhesion data.
#[pyclass(module = "rubfric._native", name = "Compound", frozen)]
struct PyCompound {
    compound: Arc<Compound>,
    state: SourceState,
}

impl PyCompound {
    /// Loads a compound from its source: `spec`, text `builtin:NAME` or a path; `table`,
    /// text the compound TOML.
    fn load(py: Python<'_>, state: SourceState) -> PyResult<Self> {
        let (compound, state) = state.load(py, |state, files| match state.kind.as_str() {
            "spec" => resolve_compound_with(&state.text, files).map_err(|e| {
                if state.text.starts_with("builtin:") {
                    e.to_string()
                } else {
                    format!("{}: {e}", state.text)
                }
            }),
            "table" => parse_compound_with(&state.text, Path::new(&state.base), files)
                .map_err(|e| format!("compound table: {e}")),
            other => Err(format!("unknown compound source '{other}'")),
        })?;
        Ok(Self { compound, state })
    }
}

#[pymethods]
impl PyCompound {
    /// A compound shipped with rubfric (`sbr_tread`, ...).
    #[staticmethod]
    fn builtin(py: Python<'_>, name: &str) -> PyResult<Self> {
        let text = if name.starts_with("builtin:") {
            name.to_string()
        } else {
            format!("builtin:{name}")
        };
        Self::load(py, SourceState::new("spec", text, String::new()))
    }

    /// A compound TOML file (and the DMA/shift tables it names).
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let path = path.display().to_string();
        Self::load(py, SourceState::new("spec", path, String::new()))
    }

    /// A compound from the text of a compound TOML file; relative paths against `base`.
    #[staticmethod]
    fn from_toml_text(py: Python<'_>, text: String, base: PathBuf) -> PyResult<Self> {
        let base = base.display().to_string();
        Self::load(py, SourceState::new("table", text, base))
    }

    /// Rebuilds a compound from [`Self::state`] (pickling).
    #[staticmethod]
    fn from_state(
        py: Python<'_>,
        kind: String,
        text: String,
        base: String,
        files: FileState,
    ) -> PyResult<Self> {
        let state = SourceState {
            files,
            ..SourceState::new(kind, text, base)
        };
        Self::load(py, state)
    }

    /// (kind, text, base, files): how to load this compound again, with the bytes read.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        self.state.to_tuple(py, Vec::new())
    }

    #[getter]
    fn name(&self) -> String {
        self.compound.name().to_string()
    }

    #[getter]
    fn description(&self) -> String {
        self.compound.description().to_string()
    }

    /// Reference temperature of the master curve, K.
    #[getter]
    fn reference_temperature(&self) -> f64 {
        self.compound.reference_temperature()
    }

    /// Whether the compound has thermal constants (needed for flash heating).
    #[getter]
    fn has_thermal(&self) -> bool {
        self.compound.thermal().is_some()
    }

    /// The engine's sanity warnings about the compound (as `rubfric material` prints them).
    fn warnings(&self) -> Vec<String> {
        compound_warnings(&self.compound)
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// `E*(ω, T)` in Pa at angular frequencies `omega` (rad/s) and temperatures (K), two
    /// arrays of one length.
    fn modulus<'py>(
        &self,
        py: Python<'py>,
        omega: PyReadonlyArray1<'py, f64>,
        temperature: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let (omega, temperature) = (omega.to_vec()?, temperature.to_vec()?);
        if omega.len() != temperature.len() {
            return Err(bad_input(
                "modulus: frequency and temperature differ in length",
            ));
        }
        for (i, (&w, &t)) in omega.iter().zip(&temperature).enumerate() {
            if !(w > 0.0 && w.is_finite()) {
                return Err(bad_input(format!(
                    "frequency[{i}] = {} rad/s must be positive and finite",
                    units::shown(&w)
                )));
            }
            if !(t > 0.0 && t.is_finite()) {
                return Err(bad_input(format!(
                    "temperature[{i}] = {} K must be positive and finite",
                    units::shown(&t)
                )));
            }
        }
        let compound = Arc::clone(&self.compound);
        let values = py.detach(|| {
            omega
                .iter()
                .zip(&temperature)
                .map(|(&w, &t)| {
                    compound
                        .modulus(w, t)
                        .map(|e| Complex64::new(e.storage, e.loss))
                })
                .collect::<Result<Vec<_>, _>>()
        });
        let values = values.map_err(|e| ModelError::new_err(e.to_string()))?;
        Ok(values.to_pyarray(py))
    }

    /// `log10 a_T` at each temperature (K).
    fn log10_shift<'py>(
        &self,
        py: Python<'py>,
        temperature: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let temperature = temperature.to_vec()?;
        for (i, &t) in temperature.iter().enumerate() {
            if !(t > 0.0 && t.is_finite()) {
                return Err(bad_input(format!(
                    "temperature[{i}] = {} K must be positive and finite",
                    units::shown(&t)
                )));
            }
        }
        let values: Result<Vec<f64>, _> = temperature
            .iter()
            .map(|&t| self.compound.log10_shift_factor(t))
            .collect();
        let values = values.map_err(|e| ModelError::new_err(e.to_string()))?;
        Ok(PyArray1::from_vec(py, values))
    }

    fn __repr__(&self) -> String {
        format!("Compound({:?})", self.compound.name())
    }
}

// ---------------------------------------------------------------- surfaces

/// A rough surface, as the friction models see it.
#[pyclass(module = "rubfric._native", name = "Surface", frozen)]
struct PySurface {
    surface: Arc<Surface>,
    state: SourceState,
    /// The PSD table of a surface from Python (kind `psd`): q (rad/m) and C(q) (m^4);
    /// empty for the other kinds.
    psd: (Vec<f64>, Vec<f64>),
}

impl PySurface {
    /// Loads a surface from its source: `builtin`, text the name; `file`, text the path;
    /// `table`, text the surface TOML; `psd`, the table `psd` (empty for the other kinds).
    fn load(py: Python<'_>, state: SourceState, psd: (Vec<f64>, Vec<f64>)) -> PyResult<Self> {
        let (surface, state) = state.load(py, |state, files| {
            let spec = match state.kind.as_str() {
                "builtin" => SurfaceSpec::Builtin(state.text.clone()),
                "file" => {
                    let path = PathBuf::from(&state.text);
                    if !state.files.iter().any(|(p, _)| *p == state.text) && !path.is_file() {
                        return Err(format!("file '{}' not found", path.display()));
                    }
                    SurfaceSpec::File(path)
                }
                "table" => parse_surface_table(&state.text, Path::new(&state.base))
                    .map_err(|e| format!("surface table: {e}"))?,
                "psd" => {
                    let (q, c) = &psd;
                    let n = q.len();
                    let table = TabulatedPsd::new(q.clone(), c.clone())
                        .map_err(|e| format!("from_psd: {e}"))?;
                    return Ok(Surface {
                        description: format!(
                            "PSD table from Python ({n} points, q = {:e} to {:e} 1/m)",
                            q[0],
                            q[n - 1]
                        ),
                        psd: Some(Arc::new(table)),
                        kluppel: None,
                        greta: None,
                        wavy: None,
                        anisotropic: None,
                    });
                }
                other => return Err(format!("unknown surface source '{other}'")),
            };
            resolve_surface_with(&spec, files).map_err(|e| e.to_string())
        })?;
        Ok(Self {
            surface,
            state,
            psd,
        })
    }
}

#[pymethods]
impl PySurface {
    /// A surface shipped with rubfric (`asphalt_sharp`, ...).
    #[staticmethod]
    fn builtin(py: Python<'_>, name: &str) -> PyResult<Self> {
        let name = name.strip_prefix("builtin:").unwrap_or(name);
        let state = SourceState::new("builtin", name.into(), String::new());
        Self::load(py, state, Default::default())
    }

    /// A surface file as `--surface` reads it: a PSD CSV (`.csv`), a surface TOML
    /// (`.toml`) or a topography in any instrument format of the CLI (with its sidecar).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let state = SourceState::new("file", path.display().to_string(), String::new());
        Self::load(py, state, Default::default())
    }

    /// A surface from the text of a surface TOML table; relative paths against `base`.
    #[staticmethod]
    fn from_toml_text(py: Python<'_>, text: String, base: PathBuf) -> PyResult<Self> {
        let state = SourceState::new("table", text, base.display().to_string());
        Self::load(py, state, Default::default())
    }

    /// An isotropic 2-D PSD table `C(q)` (Persson convention, m^4 at rad/m).
    #[staticmethod]
    fn from_psd(
        py: Python<'_>,
        q: PyReadonlyArray1<'_, f64>,
        c: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<Self> {
        let (q, c) = (q.to_vec()?, c.to_vec()?);
        if q.len() != c.len() || q.len() < 2 {
            return Err(bad_input(format!(
                "from_psd: q and C need one length of at least 2 (got {} and {})",
                q.len(),
                c.len()
            )));
        }
        let state = SourceState::new("psd", String::new(), String::new());
        Self::load(py, state, (q, c))
    }

    /// Rebuilds a surface from [`Self::state`] (pickling).
    #[staticmethod]
    #[allow(clippy::too_many_arguments)]
    fn from_state(
        py: Python<'_>,
        kind: String,
        text: String,
        base: String,
        q: Vec<f64>,
        c: Vec<f64>,
        files: FileState,
    ) -> PyResult<Self> {
        let state = SourceState {
            files,
            ..SourceState::new(kind, text, base)
        };
        Self::load(py, state, (q, c))
    }

    /// (kind, text, base, q, c, files): how to load this surface again.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let (q, c) = &self.psd;
        let psd = vec![
            q.clone().into_pyobject(py)?.into_any(),
            c.clone().into_pyobject(py)?.into_any(),
        ];
        self.state.to_tuple(py, psd)
    }

    #[getter]
    fn description(&self) -> String {
        self.surface.description.clone()
    }

    /// Roughness descriptors of the surface (SI units): the PSD's range and its moments,
    /// Klüppel's descriptors, the GrETA road, where the surface has them.
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let s = &self.surface;
        d.set_item("description", &s.description)?;
        if let Some(psd) = &s.psd {
            let (lo, hi) = psd.support();
            d.set_item("q_low_rad_per_m", lo)?;
            d.set_item("q_high_rad_per_m", hi)?;
            d.set_item("rms_height_m", psd.rms_height())?;
            d.set_item("rms_slope", psd.rms_slope())?;
        }
        if let Some(k) = &s.kluppel {
            d.set_item("fractal_dimension", k.fractal_dimension)?;
            d.set_item("xi_perp_m", k.xi_perp)?;
            d.set_item("xi_par_m", k.xi_par)?;
        }
        if let Some(g) = &s.greta {
            d.set_item("greta_ra_m", g.ra)?;
            d.set_item("greta_lambda_macro_m", g.macro_wavelength)?;
            d.set_item("greta_hurst", g.hurst)?;
        }
        Ok(d)
    }

    /// `(q_low, q_high)`, rad/m: the PSD is zero outside.
    fn support(&self) -> PyResult<(f64, f64)> {
        let psd = self.surface.require_psd().map_err(bad_input)?;
        Ok(psd.support())
    }

    /// The isotropic 2-D PSD at wavevectors `q` (rad/m), in the Persson convention (m^4)
    /// or, with `convention="jjp"`, contact.engineering's.
    fn psd<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        convention: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let psd = self.surface.require_psd().map_err(bad_input)?;
        let convention = Convention::parse(convention).ok_or_else(|| {
            bad_input(format!(
                "convention: '{convention}' is not persson or jjp (contact.engineering)"
            ))
        })?;
        let factor = convention.factor(PsdKind::Isotropic2d);
        let q = q.to_vec()?;
        if let Some((i, x)) = q
            .iter()
            .enumerate()
            .find(|(_, x)| !(**x > 0.0 && x.is_finite()))
        {
            return Err(bad_input(format!(
                "q[{i}] = {} rad/m must be positive and finite",
                units::shown(x)
            )));
        }
        Ok(PyArray1::from_vec(
            py,
            q.iter().map(|&x| factor * psd.psd(x)).collect(),
        ))
    }

    fn __repr__(&self) -> String {
        format!("Surface({:?})", self.surface.description)
    }
}

// ---------------------------------------------------------------- friction at points

/// The model options of `rubfric.friction(..., **options)`: a string as `--option
/// KEY=VALUE` reads it, a bool, int or float as its TOML value; then the scenario's checks.
fn model_options(
    entry: &rubfric::friction::ModelEntry,
    options: &Bound<'_, PyDict>,
) -> PyResult<rubfric::friction::ModelOptions> {
    let mut given: Vec<(String, toml::Value)> = Vec::new();
    for (k, v) in options.iter() {
        let key: String = k.extract()?;
        let spec = entry.option(&key).ok_or_else(|| {
            bad_input(format!(
                "model '{}' has no option '{key}'; its options: {}",
                entry.name,
                entry.option_list()
            ))
        })?;
        let value = if v.is_instance_of::<PyString>() {
            spec.value_from_text(&v.extract::<String>()?)
                .map_err(|e| bad_input(format!("option {key}: {e}")))?
        } else if v.is_instance_of::<PyBool>()
            || v.is_instance_of::<PyInt>()
            || v.is_instance_of::<PyFloat>()
        {
            toml_value(&v, &key)?
        } else {
            return Err(bad_input(format!(
                "option {key}: give a str, bool, int or float, got a {}",
                v.get_type().name()?
            )));
        };
        given.push((key, value));
    }
    let pairs: Vec<(&str, &toml::Value)> = given.iter().map(|(k, v)| (k.as_str(), v)).collect();
    entry
        .options_from(&pairs)
        .map_err(|e| bad_input(format!("option {e}")))
}

fn check_points(name: &str, unit: &str, values: &[f64], zero_allowed: bool) -> PyResult<()> {
    for (i, &x) in values.iter().enumerate() {
        let ok = x.is_finite() && (x > 0.0 || (zero_allowed && x == 0.0));
        if !ok {
            let need = if zero_allowed {
                "must be finite and not negative"
            } else {
                "must be positive and finite"
            };
            return Err(bad_input(format!(
                "{name}[{i}] = {} {unit} {need}",
                units::shown(&x)
            )));
        }
    }
    Ok(())
}

/// One friction model prepared for a compound and a surface, with its options (the work
/// `rubfric friction` does before its points).
#[pyclass(module = "rubfric._native", name = "Model", frozen)]
struct PyModel {
    instance: Arc<Instance>,
    static_friction: bool,
}

#[pymethods]
impl PyModel {
    #[new]
    #[pyo3(signature = (model, compound, surface, options, threads=None))]
    fn new(
        py: Python<'_>,
        model: &str,
        compound: &PyCompound,
        surface: &PySurface,
        options: &Bound<'_, PyDict>,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        let catalog = Catalog::product();
        let entry = catalog.get(model).map_err(bad_input)?;
        let static_friction = entry.static_friction;
        let options = model_options(entry, options)?;
        let pool = pool(threads)?;
        let (compound, surface) = (Arc::clone(&compound.compound), Arc::clone(&surface.surface));
        let instance = py.detach(|| {
            on_pool(&pool, || {
                Instance::prepare(&catalog, model, &options, &compound, &surface)
            })
        });
        Ok(Self {
            instance: Arc::new(instance.map_err(catalog_error)?),
            static_friction,
        })
    }

    /// The model at the points `(velocity[i], temperature[i], pressure[i][,
    /// standstill_time[i]])` (SI, one length): the table of `rubfric friction` (its
    /// columns, one row per point) as (columns, data).
    #[pyo3(signature = (velocity, temperature, pressure, standstill_time=None, strict=false, threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &self,
        py: Python<'_>,
        velocity: PyReadonlyArray1<'_, f64>,
        temperature: PyReadonlyArray1<'_, f64>,
        pressure: PyReadonlyArray1<'_, f64>,
        standstill_time: Option<PyReadonlyArray1<'_, f64>>,
        strict: bool,
        threads: Option<usize>,
    ) -> PyResult<TableObject> {
        let (v, t, p) = (
            velocity.to_vec()?,
            temperature.to_vec()?,
            pressure.to_vec()?,
        );
        let s = standstill_time.map(|s| s.to_vec()).transpose()?;
        if t.len() != v.len()
            || p.len() != v.len()
            || s.as_ref().is_some_and(|s| s.len() != v.len())
        {
            return Err(bad_input(
                "velocity, temperature, pressure and standstill_time differ in length",
            ));
        }
        let model = &self.instance.model;
        if s.is_some() && !self.static_friction {
            return Err(bad_input(format!(
                "standstill_time: model '{model}' is not a model of static friction"
            )));
        }
        check_points("velocity", "m/s", &v, s.is_some())?;
        check_points("temperature", "K", &t, false)?;
        check_points("pressure", "Pa", &p, false)?;
        if let Some(s) = &s {
            check_points("standstill_time", "s", s, false)?;
        }
        let points: Vec<Conditions> = (0..v.len())
            .map(|i| Conditions {
                velocity: v[i],
                temperature: t[i],
                pressure: p[i],
                standstill_time: s.as_ref().map(|s| s[i]),
            })
            .collect();
        let pool = pool(threads)?;
        let instance = Arc::clone(&self.instance);
        let table = py.detach(|| {
            on_pool(&pool, || -> PyResult<ResultsTable> {
                let values = instance
                    .evaluate_points(&points)
                    .map_err(|e| ModelError::new_err(e.to_string()))?;
                if strict {
                    if let Some((i, reason)) = values
                        .iter()
                        .enumerate()
                        .find_map(|(i, p)| p.status.as_deref().map(|r| (i, r)))
                    {
                        let c = &points[i];
                        return Err(ModelError::new_err(format!(
                            "strict: {} at v = {:e} m/s, T = {} K, p = {:e} Pa (point {i}): \
                             {reason}",
                            instance.label, c.velocity, c.temperature, c.pressure
                        )));
                    }
                }
                Ok(ResultsTable::for_points(&instance, &points, &values))
            })
        })?;
        table_object(py, &table)
    }

    #[getter]
    fn name(&self) -> String {
        self.instance.model.clone()
    }
}

/// The models of this build: (name, summary, option names, static friction).
#[pyfunction]
fn models() -> Vec<(String, String, Vec<String>, bool)> {
    Catalog::product()
        .entries()
        .iter()
        .map(|e| {
            (
                e.name.to_string(),
                e.summary.to_string(),
                e.options.iter().map(|o| o.name.to_string()).collect(),
                e.static_friction,
            )
        })
        .collect()
}

// ---------------------------------------------------------------- scenarios

/// A scenario prepared for running: parsed, its compound and surface loaded, its models
/// prepared, its work split into the chunks of `rubfric run`.
#[pyclass(module = "rubfric._native", name = "ScenarioPlan", frozen)]
struct PyPlan {
    plan: Arc<Plan>,
    text: String,
    base: String,
    files: FileState,
}

fn plan_error(e: PlanError) -> PyErr {
    match e {
        PlanError::Catalog(c) => catalog_error(c),
        PlanError::Band(message) => bad_input(format!("scenario: {message}")),
    }
}

#[pymethods]
impl PyPlan {
    /// Parses scenario text (relative paths against `base`), loads its inputs (through
    /// `files` when given: the bytes another process read) and prepares its models.
    #[staticmethod]
    #[pyo3(signature = (text, base, files=None, threads=None))]
    fn load(
        py: Python<'_>,
        text: String,
        base: PathBuf,
        files: Option<FileState>,
        threads: Option<usize>,
    ) -> PyResult<Self> {
        let pool = pool(threads)?;
        let base_text = base.display().to_string();
        let scenario_text = text.clone();
        let (plan, files) = py.detach(|| {
            on_pool(&pool, || -> PyResult<(Plan, Vec<InputFile>)> {
                let catalog = Catalog::product();
                let files = input_files(&files.unwrap_or_default());
                let scenario = parse_scenario(&text, &base, &catalog)
                    .map_err(|e| bad_input(format!("scenario: {e}")))?;
                let compound = scenario
                    .load_compound_with(&files)
                    .map_err(|e| bad_input(format!("scenario: {e}")))?;
                let surface = resolve_surface_with(&scenario.surface, &files)
                    .map_err(|e| bad_input(format!("scenario: surface: {e}")))?;
                let plan =
                    Plan::new(&scenario, &catalog, &compound, &surface).map_err(plan_error)?;
                Ok((plan, files.files()))
            })
        })?;
        Ok(Self {
            plan: Arc::new(plan),
            text: scenario_text,
            base: base_text,
            files: files_state(&files),
        })
    }

    /// Parses scenario text and reads its inputs, without preparing the models: (text,
    /// base, files), what [`Self::load`] needs to prepare the plan anywhere.
    #[staticmethod]
    fn read_inputs<'py>(
        py: Python<'py>,
        text: String,
        base: PathBuf,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let files = py.detach(|| -> PyResult<Vec<InputFile>> {
            let catalog = Catalog::product();
            let files = InputFiles::new();
            let scenario = parse_scenario(&text, &base, &catalog)
                .map_err(|e| bad_input(format!("scenario: {e}")))?;
            scenario
                .load_compound_with(&files)
                .map_err(|e| bad_input(format!("scenario: {e}")))?;
            resolve_surface_with(&scenario.surface, &files)
                .map_err(|e| bad_input(format!("scenario: surface: {e}")))?;
            Ok(files.files())
        })?;
        PyTuple::new(
            py,
            [
                text.into_pyobject(py)?.into_any(),
                base.display().to_string().into_pyobject(py)?.into_any(),
                files_object(py, &files_state(&files))?.into_any(),
            ],
        )
    }

    /// Number of chunks the plan of this scenario has, counted without preparing it
    /// ([`PlanSize::of`]).
    #[staticmethod]
    fn chunk_count_of(text: &str, base: PathBuf) -> PyResult<usize> {
        let catalog = Catalog::product();
        let scenario = parse_scenario(text, &base, &catalog)
            .map_err(|e| bad_input(format!("scenario: {e}")))?;
        usize::try_from(PlanSize::of(&scenario, &catalog).chunks)
            .map_err(|_| bad_input("scenario: too many chunks"))
    }

    /// (text, base, files): everything needed to prepare the same plan elsewhere.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(
            py,
            [
                self.text.clone().into_pyobject(py)?.into_any(),
                self.base.clone().into_pyobject(py)?.into_any(),
                files_object(py, &self.files)?.into_any(),
            ],
        )
    }

    /// Number of chunks (one velocity sweep each).
    #[getter]
    fn chunk_count(&self) -> usize {
        self.plan.chunks.len()
    }

    /// Number of points (rows of the results table).
    #[getter]
    fn point_count(&self) -> usize {
        self.plan.point_count()
    }

    /// Computes the chunks `indices`: for each, (values, status, band_status): values an
    /// array of one row per velocity (mu, area_ratio, the contributions, the diagnostics of
    /// its model, then mu_low and mu_high where its model has an uncertainty), status one
    /// str or None per velocity, band_status the same for the band (None without one).
    #[pyo3(signature = (indices, threads=None))]
    fn evaluate(
        &self,
        py: Python<'_>,
        indices: Vec<usize>,
        threads: Option<usize>,
    ) -> PyResult<Vec<ChunkObject>> {
        if let Some(&i) = indices.iter().find(|&&i| i >= self.plan.chunks.len()) {
            return Err(bad_input(format!(
                "chunk {i} does not exist (the plan has {})",
                self.plan.chunks.len()
            )));
        }
        let pool = pool(threads)?;
        let plan = Arc::clone(&self.plan);
        let values = py.detach(|| {
            on_pool(&pool, || {
                plan.run(&indices, &AtomicBool::new(false), &|_, _| Ok(()))
            })
        });
        let values = values.map_err(run_error)?;
        values
            .into_iter()
            .map(|chunk| chunk_object(py, &chunk))
            .collect()
    }

    /// The results table of every chunk's values (as [`Self::evaluate`] gives them, in
    /// chunk order): `rubfric run`'s `results.csv` as (columns, data).
    fn table(&self, py: Python<'_>, chunks: Vec<ChunkInput<'_>>) -> PyResult<TableObject> {
        let values = self.chunk_values(chunks)?;
        table_object(py, &ResultsTable::new(&self.plan, &values))
    }

    /// The results table as `results.csv` text (the CLI's writer).
    fn csv(&self, chunks: Vec<ChunkInput<'_>>) -> PyResult<String> {
        let values = self.chunk_values(chunks)?;
        Ok(ResultsTable::new(&self.plan, &values).to_csv())
    }
}

impl PyPlan {
    /// Values from Python back into the engine's form, checked against the plan.
    fn chunk_values(&self, chunks: Vec<ChunkInput<'_>>) -> PyResult<Vec<ChunkValues>> {
        let plan = &self.plan;
        if chunks.len() != plan.chunks.len() {
            return Err(bad_input(format!(
                "{} chunk values for a plan of {} chunks",
                chunks.len(),
                plan.chunks.len()
            )));
        }
        let mut out = Vec::with_capacity(chunks.len());
        for (k, (values, status, band_status)) in chunks.into_iter().enumerate() {
            let instance = &plan.instances[plan.chunks[k].instance];
            let (nc, nd) = (
                instance.contribution_names.len(),
                instance.diagnostic_names.len(),
            );
            let banded = instance.uncertainty().is_some();
            let width = 2 + nc + nd + if banded { 2 } else { 0 };
            let shape = values.shape().to_vec();
            let rows = plan.velocities.len();
            if shape != [rows, width]
                || status.len() != rows
                || band_status.as_ref().map(Vec::len) != banded.then_some(rows)
            {
                return Err(bad_input(format!(
                    "chunk {k}: values of shape {shape:?}, {} statuses and {} band statuses do not fit the plan",
                    status.len(),
                    band_status.as_ref().map_or_else(|| "no".into(), |b| b.len().to_string())
                )));
            }
            let array = values.as_array();
            let points = array
                .rows()
                .into_iter()
                .zip(status)
                .map(|(row, status)| match status {
                    Some(reason) => PointValues::failed(reason, nc, nd),
                    None => PointValues {
                        mu: row[0],
                        area_ratio: row[1],
                        contributions: row.iter().skip(2).take(nc).copied().collect(),
                        diagnostics: row.iter().skip(2 + nc).take(nd).copied().collect(),
                        status: None,
                    },
                })
                .collect();
            let bands = band_status.map(|band_status| {
                array
                    .rows()
                    .into_iter()
                    .zip(band_status)
                    .map(|(row, status)| BandValues {
                        low: row[width - 2],
                        high: row[width - 1],
                        status,
                    })
                    .collect()
            });
            out.push(ChunkValues { points, bands });
        }
        Ok(out)
    }
}

fn chunk_object(py: Python<'_>, chunk: &ChunkValues) -> PyResult<ChunkObject> {
    let width = chunk
        .points
        .first()
        .map_or(2, |p| 2 + p.contributions.len() + p.diagnostics.len())
        + if chunk.bands.is_some() { 2 } else { 0 };
    let mut flat = Vec::with_capacity(chunk.points.len() * width);
    for (k, p) in chunk.points.iter().enumerate() {
        flat.push(p.mu);
        flat.push(p.area_ratio);
        flat.extend(&p.contributions);
        flat.extend(&p.diagnostics);
        if let Some(bands) = &chunk.bands {
            flat.push(bands[k].low);
            flat.push(bands[k].high);
        }
    }
    let array = PyArray1::from_vec(py, flat).reshape([chunk.points.len(), width])?;
    Ok((
        array.into_any().unbind(),
        chunk.points.iter().map(|p| p.status.clone()).collect(),
        chunk
            .bands
            .as_ref()
            .map(|b| b.iter().map(|b| b.status.clone()).collect()),
    ))
}

// ---------------------------------------------------------------- calibration

/// A dict from (key, value) pairs.
fn dict_of<'py>(
    py: Python<'py>,
    items: Vec<(&str, Bound<'py, PyAny>)>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in items {
        d.set_item(k, v)?;
    }
    Ok(d)
}

fn any<'py, T: IntoPyObjectExt<'py>>(py: Python<'py>, value: T) -> PyResult<Bound<'py, PyAny>> {
    value.into_bound_py_any(py)
}

fn array<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyAny> {
    PyArray1::from_slice(py, values).into_any()
}

/// The master curve of isothermal sweeps (`rubfric material build`): `sweeps` the bytes
/// of a sweeps table (a file's, or a DataFrame's CSV), `source` its name in messages,
/// `out` the compound TOML the files are named after (the tables beside it). Returns a
/// dict of the shifts, the law, the curve, the warnings, the files' text and the compound.
#[pyfunction]
#[pyo3(signature = (sweeps, source, reference_temperature, shift, vertical_shift, points_per_decade, phase_tolerance, smooth, poisson_ratio, name, out))]
#[allow(clippy::too_many_arguments)]
fn build_master_curve<'py>(
    py: Python<'py>,
    sweeps: Vec<u8>,
    source: String,
    reference_temperature: f64,
    shift: &str,
    vertical_shift: &str,
    points_per_decade: usize,
    phase_tolerance: f64,
    smooth: bool,
    poisson_ratio: f64,
    name: Option<String>,
    out: PathBuf,
) -> PyResult<Bound<'py, PyDict>> {
    let law = match shift {
        "wlf" => ShiftLaw::Wlf,
        "arrhenius" => ShiftLaw::Arrhenius,
        "free" => ShiftLaw::Free,
        other => {
            return Err(bad_input(format!(
                "shift: '{other}' is not one of wlf, arrhenius, free"
            )))
        }
    };
    let vertical = match vertical_shift {
        "none" => VerticalShiftRule::None,
        "density" => VerticalShiftRule::Density,
        other => {
            return Err(bad_input(format!(
                "vertical_shift: '{other}' is not one of none, density"
            )))
        }
    };
    let options = SuperpositionOptions {
        reference_temperature,
        vertical,
        points_per_decade,
        phase_tolerance_deg: phase_tolerance,
        smoothing: smooth.then(PronyFitOptions::default),
    };
    let file_name = |p: &Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let stem = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "compound".into());
    let master_file = format!("{stem}.master.csv");
    let shift_file = format!("{stem}.shift.csv");
    let name = name.unwrap_or_else(|| stem.clone());
    let source_file = file_name(Path::new(&source));
    let (built, toml_text, master_csv, shift_csv) = py
        .detach(|| {
            let table =
                read_sweeps(&sweeps, poisson_ratio).map_err(|e| format!("{source}: {e}"))?;
            let built =
                build_master_curve_engine(&table.sweeps, &options, law).map_err(|e| match e {
                    FitError::BadParameter(m) => m,
                    other => format!("{source}: {other}"),
                })?;
            let toml_text = compound_toml(
                &built,
                &name,
                &source_file,
                poisson_ratio,
                &master_file,
                &shift_file,
            );
            let master_csv = master_curve_csv(&built);
            let shift_csv = (law == ShiftLaw::Free).then(|| shift_table_csv(&built));
            Ok::<_, String>((built, toml_text, master_csv, shift_csv))
        })
        .map_err(bad_input)?;

    // the compound, its tables served from their bytes (nothing is read from disk)
    let base = out.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut files: FileState = vec![(
        base.join(&master_file).display().to_string(),
        Some(master_csv.clone().into_bytes()),
    )];
    if let Some(text) = &shift_csv {
        files.push((
            base.join(&shift_file).display().to_string(),
            Some(text.clone().into_bytes()),
        ));
    }
    let compound = PyCompound::load(
        py,
        SourceState {
            kind: "table".into(),
            text: toml_text.clone(),
            base: base.display().to_string(),
            files,
        },
    )?;

    let pairs = built
        .shifts
        .pairs
        .iter()
        .map(|p| {
            dict_of(
                py,
                vec![
                    ("lower_temperature_k", any(py, p.lower_temperature)?),
                    ("upper_temperature_k", any(py, p.upper_temperature)?),
                    ("log10_increment", any(py, p.log10_increment)?),
                    ("standard_error", any(py, p.standard_error)?),
                    ("rms_mismatch_decades", any(py, p.rms_mismatch)?),
                ],
            )
        })
        .collect::<PyResult<Vec<_>>>()?;
    let law_dict = match &built.law {
        BuiltShift::Wlf(f) => dict_of(
            py,
            vec![
                ("law", any(py, "wlf")?),
                ("c1", any(py, f.wlf.c1)?),
                ("c1_standard_error", any(py, f.c1_standard_error)?),
                ("c2_k", any(py, f.wlf.c2)?),
                ("c2_standard_error_k", any(py, f.c2_standard_error)?),
                ("correlation", any(py, f.correlation)?),
                ("reduced_chi_square", any(py, f.reduced_chi_square)?),
                ("rms_residual_decades", any(py, f.rms_residual)?),
            ],
        )?,
        BuiltShift::Arrhenius(f) => dict_of(
            py,
            vec![
                ("law", any(py, "arrhenius")?),
                (
                    "activation_energy_j",
                    any(py, f.arrhenius.activation_energy)?,
                ),
                (
                    "activation_energy_standard_error_j",
                    any(py, f.activation_energy_standard_error)?,
                ),
                ("reduced_chi_square", any(py, f.reduced_chi_square)?),
                ("rms_residual_decades", any(py, f.rms_residual)?),
            ],
        )?,
        BuiltShift::Free => dict_of(py, vec![("law", any(py, "free")?)])?,
    };
    let curve = &built.curve;
    dict_of(
        py,
        vec![
            ("reference_temperature_k", any(py, reference_temperature)?),
            ("temperatures_k", array(py, &built.shifts.temperatures)),
            ("log10_shift_factor", array(py, &built.log10_shift_factor)),
            ("pairs", any(py, pairs)?),
            ("shift", law_dict.into_any()),
            ("angular_frequency_rad_per_s", array(py, &curve.omega)),
            ("storage_modulus_pa", array(py, &curve.storage)),
            ("loss_modulus_pa", array(py, &curve.loss)),
            (
                "smoothing_rms_relative_residual",
                any(py, curve.smoothing_rms_residual)?,
            ),
            ("warnings", any(py, built.warnings.clone())?),
            ("flagged_temperatures_k", any(py, built.flagged.clone())?),
            ("compound_toml", any(py, toml_text)?),
            ("master_csv", any(py, master_csv)?),
            ("shift_csv", any(py, shift_csv)?),
            ("master_file", any(py, master_file)?),
            ("shift_file", any(py, shift_file)?),
            ("compound", any(py, compound)?),
        ],
    )
}

/// One end of a bound from Python: a number (SI) or a string with its unit where the
/// option has one.
enum BoundEnd {
    Text(String),
    Number(f64),
}

impl BoundEnd {
    fn of(at: &str, value: &Bound<'_, PyAny>) -> PyResult<Self> {
        if value.is_instance_of::<PyString>() {
            return Ok(BoundEnd::Text(value.extract()?));
        }
        if value.is_instance_of::<PyBool>() {
            return Err(bad_input(format!("{at}: expected a number, got a bool")));
        }
        value
            .extract::<f64>()
            .map(BoundEnd::Number)
            .map_err(|_| bad_input(format!("{at}: expected a number or a str with a unit")))
    }

    fn stated(&self) -> BoundValue<'_> {
        match self {
            BoundEnd::Text(t) => BoundValue::Text(t),
            BoundEnd::Number(x) => BoundValue::Number(*x),
        }
    }
}

/// `rubfric fit`: the free `parameters` of `model` (start values among `options`) fitted
/// to the measured friction table `data` (bytes; `source` its name), with `bounds`
/// (name, low, high). Returns a dict of the fit and the `--out` TOML's text.
#[pyfunction]
#[pyo3(signature = (model, compound, surface, data, source, parameters, bounds, temperature, pressure, residuals, options))]
#[allow(clippy::too_many_arguments)]
fn fit<'py>(
    py: Python<'py>,
    model: &str,
    compound: &PyCompound,
    surface: &PySurface,
    data: Vec<u8>,
    source: String,
    parameters: Vec<String>,
    bounds: Vec<(String, Bound<'py, PyAny>, Bound<'py, PyAny>)>,
    temperature: Option<f64>,
    pressure: Option<f64>,
    residuals: &str,
    options: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let catalog = Catalog::product();
    let entry = catalog.get(model).map_err(bad_input)?;
    let form = match residuals {
        "log" => ResidualForm::Log,
        "linear" => ResidualForm::Linear,
        other => {
            return Err(bad_input(format!(
                "residuals: '{other}' is not one of log, linear"
            )))
        }
    };
    let table = read_friction_data(&data).map_err(|e| bad_input(format!("{source}: {e}")))?;
    let observations = fit_observations(&table, temperature, pressure).map_err(|e| match e {
        FitArgumentError::ConditionTwice(what) => bad_input(format!("{what}: {source}: {e}")),
        other => bad_input(format!("{source}: {other}")),
    })?;

    let mut fixed = model_options(entry, options)?;
    let ends = bounds
        .iter()
        .map(|(key, low, high)| {
            let at = format!("bounds[{key}]");
            Ok((key, BoundEnd::of(&at, low)?, BoundEnd::of(&at, high)?))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let stated: Vec<StatedBound<'_>> = ends
        .iter()
        .map(|(key, low, high)| StatedBound {
            key,
            low: low.stated(),
            high: high.stated(),
        })
        .collect();
    let names: Vec<&str> = parameters.iter().map(String::as_str).collect();
    let free =
        free_parameters(entry, &names, &mut fixed, &stated).map_err(|e| match e.bound_key() {
            Some(key) => bad_input(format!("bounds[{key}]: {e}")),
            None => bad_input(format!("parameters: {e}")),
        })?;

    let (compound, surface) = (Arc::clone(&compound.compound), Arc::clone(&surface.surface));
    let (result, text) = py.detach(|| {
        let problem = ModelFitProblem {
            entry,
            fixed: &fixed,
            compound: &compound,
            surface: &surface,
            data: &observations,
            parameters: &free,
            residuals: form,
        };
        let result = fit_model(&problem).map_err(|e| match e {
            FitError::ModelFailure {
                point: Some(k),
                message,
            } => ModelError::new_err(format!(
                "{source}: line {}: {message}",
                table.points[k].line
            )),
            FitError::ModelFailure {
                point: None,
                message,
            } => ModelError::new_err(format!("{source}: {message}")),
            FitError::BadParameter(m) => bad_input(format!("parameters: {m}")),
            other => bad_input(format!("{source}: {other}")),
        })?;
        let text = fitted_toml(entry, &fixed, &result, &source);
        Ok::<_, PyErr>((result, text))
    })?;

    let outcomes = result
        .names
        .iter()
        .zip(&result.outcomes)
        .map(|(name, outcome)| {
            let unit = match entry.option(name).map(|s| s.kind) {
                Some(OptionKind::Quantity(kind)) => kind.si_unit(),
                _ => "",
            };
            let mut items = vec![("name", any(py, name.clone())?), ("unit", any(py, unit)?)];
            match outcome {
                ParameterOutcome::Estimated {
                    value,
                    standard_error,
                    at_bound,
                } => {
                    items.push(("value", any(py, *value)?));
                    items.push(("standard_error", any(py, *standard_error)?));
                    items.push(("at_bound", any(py, *at_bound)?));
                }
                ParameterOutcome::NotIdentifiable { reason } => {
                    items.push(("not_identifiable", any(py, reason.clone())?));
                }
            }
            dict_of(py, items)
        })
        .collect::<PyResult<Vec<_>>>()?;
    dict_of(
        py,
        vec![
            ("model", any(py, entry.name)?),
            ("parameters", any(py, outcomes)?),
            ("values", array(py, &result.values)),
            ("correlation", any(py, result.correlation.clone())?),
            ("chi_square", any(py, result.chi_square)?),
            ("degrees_of_freedom", any(py, result.degrees_of_freedom)?),
            ("reduced_chi_square", any(py, result.reduced_chi_square)?),
            ("rms_residual", any(py, result.rms_residual)?),
            ("residuals", array(py, &result.residuals)),
            ("fitted_mu", array(py, &result.fitted_mu)),
            ("evaluations", any(py, result.evaluations)?),
            ("fitted_toml", any(py, text)?),
        ],
    )
}

// ---------------------------------------------------------------- run directories

/// `rubfric run --out OUT` (the CLI's own code, `rubfric_cli::commands::run`): the
/// scenario file `scenario`, or scenario `text` read against `base`, run into the run
/// directory `out` (results.csv, summary.json, plots, report, journal and manifest), with
/// `--force`, `--resume` and `--strict` as the CLI has them. Returns (the CLI's closing
/// lines, points without a result, the results table or None where a resumed run was
/// complete).
#[pyfunction]
#[pyo3(signature = (scenario, text, base, out, threads, max_points, force, resume, strict))]
#[allow(clippy::too_many_arguments)]
fn run_directory(
    py: Python<'_>,
    scenario: Option<PathBuf>,
    text: Option<String>,
    base: PathBuf,
    out: PathBuf,
    threads: Option<usize>,
    max_points: u64,
    force: bool,
    resume: bool,
    strict: bool,
) -> PyResult<(Vec<String>, usize, Option<TableObject>)> {
    if force && resume {
        return Err(bad_input("force and resume: give one or the other"));
    }
    let args = RunArgs {
        scenario,
        out: Some(out),
        threads,
        max_points,
        resume,
        force,
        print_example: false,
        strict,
        scenario_text: text.map(|t| (t, base)),
    };
    let report = py
        .detach(|| rubfric_cli::commands::run::run_directory(&args))
        .map_err(|e| bad_input(e.0))?;
    let table = report
        .table
        .as_ref()
        .map(|t| table_object(py, t))
        .transpose()?;
    Ok((report.lines, report.failed_points, table))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ModelError", m.py().get_type::<ModelError>())?;
    m.add_class::<PyCompound>()?;
    m.add_class::<PySurface>()?;
    m.add_class::<PyPlan>()?;
    m.add_function(wrap_pyfunction!(quantity, m)?)?;
    m.add_function(wrap_pyfunction!(velocities, m)?)?;
    m.add_function(wrap_pyfunction!(toml_text, m)?)?;
    m.add_function(wrap_pyfunction!(read_scenario, m)?)?;
    m.add_class::<PyModel>()?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(build_master_curve, m)?)?;
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(run_directory, m)?)?;
    m.add("DEFAULT_MAX_POINTS", DEFAULT_MAX_POINTS)?;
    m.add("DEFAULT_PHASE_TOLERANCE_DEG", DEFAULT_PHASE_TOLERANCE_DEG)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
