//! Scenario TOML files: parsing and validation (the schema is documented in
//! [`crate::scenario`]).

use super::band::{parse_uncertainty, Uncertainty};
use crate::friction::{Catalog, ModelEntry, ModelOptions, OptionSpec, OptionValue};
use crate::io::compound::resolve_compound_with;
use crate::io::files::InputFiles;
use crate::io::text::{error_at, line_of, parse_toml, read_text, Spanned, TomlError};
use crate::material::Compound;
use crate::numerics::grid::logspace;
use crate::surface::input::{describe_table, resolve_path, SurfaceSpec, SurfaceTable};
use crate::units::{self, Kind};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Most points on one axis of the condition grid (velocities, temperatures, ...): far more
/// than any plot or fit needs, and small enough that a typo (`1e-6:10:6100000`) is caught
/// before it starts a week-long run.
pub const MAX_AXIS_POINTS: usize = 100_000;

/// Why a scenario cannot be loaded.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScenarioError {
    /// A problem at a key of the scenario file (with its line).
    #[error(transparent)]
    Toml(#[from] TomlError),
    /// The scenario file cannot be read.
    #[error("{0}")]
    File(String),
}

/// Which plots a run draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PlotKind {
    /// μ against log v, one colour per temperature, contributions dashed.
    MuVelocity,
    /// A/A₀ against log v.
    AreaRatio,
    /// Every model (and swept parameter value) side by side, one panel per temperature.
    Comparison,
    /// μ(v, T) heat map on a log v axis.
    Map,
    /// μ(v, p) heat map on a log v axis, one per temperature (the friction map of the
    /// Farroni-Russo-Timpone seed's Fig. 17).
    MapPressure,
}

impl PlotKind {
    /// Every plot kind, in drawing order.
    pub const ALL: [PlotKind; 5] = [
        PlotKind::MuVelocity,
        PlotKind::AreaRatio,
        PlotKind::Comparison,
        PlotKind::Map,
        PlotKind::MapPressure,
    ];

    /// The plots of a run that names none: every kind but `map_pressure` (asked for by name).
    pub const DEFAULT: [PlotKind; 4] = [
        PlotKind::MuVelocity,
        PlotKind::AreaRatio,
        PlotKind::Comparison,
        PlotKind::Map,
    ];

    /// Name in files (`mu_velocity`, `area_ratio`, `comparison`, `map`, `map_pressure`).
    pub fn name(self) -> &'static str {
        match self {
            PlotKind::MuVelocity => "mu_velocity",
            PlotKind::AreaRatio => "area_ratio",
            PlotKind::Comparison => "comparison",
            PlotKind::Map => "map",
            PlotKind::MapPressure => "map_pressure",
        }
    }
}

/// Image formats of the plots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ImageFormat {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics.
    Png,
}

impl ImageFormat {
    /// File extension.
    pub fn extension(self) -> &'static str {
        match self {
            ImageFormat::Svg => "svg",
            ImageFormat::Png => "png",
        }
    }
}

/// The `[output]` section.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSpec {
    /// Run directory (relative to the scenario file), if given.
    pub directory: Option<PathBuf>,
    /// Plots to draw (default: all).
    pub plots: Vec<PlotKind>,
    /// Image formats (default: SVG and PNG).
    pub formats: Vec<ImageFormat>,
    /// Whether to write the `index.html` report (default: yes).
    pub report: bool,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            directory: None,
            plots: PlotKind::DEFAULT.to_vec(),
            formats: vec![ImageFormat::Svg, ImageFormat::Png],
            report: true,
        }
    }
}

/// The operating conditions of a scenario (SI). Every combination is evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct ConditionGrid {
    /// Sliding velocities, m/s, in the order given.
    pub velocities: Vec<f64>,
    /// Temperatures, K.
    pub temperatures: Vec<f64>,
    /// Nominal pressures, Pa.
    pub pressures: Vec<f64>,
    /// Standstill times, s; empty for none.
    pub standstill_times: Vec<f64>,
}

/// One model of the scenario with its validated options.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelChoice {
    /// Catalog name.
    pub name: String,
    /// Fixed options from `[models.NAME]`.
    pub options: ModelOptions,
    /// The uncertainty of some of those options (`[uncertainty.NAME]`), if any: the run
    /// then draws the band of μ it implies ([`super::band`]).
    pub uncertainty: Option<Uncertainty>,
}

/// One swept parameter: every value is run for every model that accepts the option.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAxis {
    /// Option name.
    pub parameter: String,
    /// Its spec (the same for every model that has it).
    pub spec: OptionSpec,
    /// The values, in file order.
    pub values: Vec<OptionValue>,
    /// Models (catalog names) the sweep applies to.
    pub models: Vec<String>,
}

/// A validated scenario. Nothing but the scenario file itself (and the existence of the
/// files it names) has been read; [`Scenario::load_compound`] and
/// [`super::resolve_surface`] read the rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// `title`, if given.
    pub title: Option<String>,
    /// The compound as written (`builtin:NAME` or a path as written in the file).
    pub compound: String,
    /// The compound spec with a path resolved against the scenario's directory.
    pub compound_resolved: String,
    compound_line: usize,
    /// The surface, unresolved.
    pub surface: SurfaceSpec,
    /// The condition grid.
    pub conditions: ConditionGrid,
    /// Models, in file order (every registered model when `[models]` is absent).
    pub models: Vec<ModelChoice>,
    /// Swept parameters, in file order (their cartesian product is run).
    pub sweep: Vec<SweepAxis>,
    /// The `[output]` section.
    pub output: OutputSpec,
    /// The scenario text as read.
    pub text: String,
    /// Directory relative paths are resolved against.
    pub base: PathBuf,
}

impl Scenario {
    /// Reads the compound (`builtin:NAME` or its TOML file); errors carry the scenario's
    /// `compound` key and line, and the compound file's own line.
    pub fn load_compound(&self) -> Result<Compound, ScenarioError> {
        self.load_compound_with(&InputFiles::new())
    }

    /// [`Self::load_compound`], reading the files through `files`.
    pub fn load_compound_with(&self, files: &InputFiles) -> Result<Compound, ScenarioError> {
        resolve_compound_with(&self.compound_resolved, files).map_err(|e| {
            ScenarioError::Toml(TomlError {
                line: self.compound_line,
                key: "compound".into(),
                message: if self.compound_resolved.starts_with("builtin:") {
                    e.to_string()
                } else {
                    format!("{}: {e}", self.compound_resolved)
                },
            })
        })
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    title: Option<Spanned<String>>,
    compound: Option<Spanned<String>>,
    surface: Option<Spanned<toml::Value>>,
    conditions: Option<Spanned<ConditionsTable>>,
    models: Option<Spanned<BTreeMap<Spanned<String>, Spanned<OptionTable>>>>,
    sweep: Option<Spanned<BTreeMap<Spanned<String>, Spanned<toml::Value>>>>,
    uncertainty: Option<Spanned<BTreeMap<Spanned<String>, Spanned<OptionTable>>>>,
    output: Option<Spanned<OutputTable>>,
}

type OptionTable = BTreeMap<Spanned<String>, Spanned<toml::Value>>;

/// Second pass for an inline `[surface]` table, with spans for its keys.
#[derive(Debug, Deserialize)]
struct SurfaceOnly {
    surface: Spanned<SurfaceTable>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConditionsTable {
    velocities: Option<Spanned<toml::Value>>,
    temperatures: Option<Spanned<toml::Value>>,
    pressures: Option<Spanned<toml::Value>>,
    standstill_times: Option<Spanned<toml::Value>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputTable {
    directory: Option<Spanned<String>>,
    plots: Option<Vec<Spanned<String>>>,
    formats: Option<Vec<Spanned<String>>>,
    report: Option<bool>,
}

/// Reads and validates a scenario file against `catalog`.
pub fn load_scenario(path: &Path, catalog: &Catalog) -> Result<Scenario, ScenarioError> {
    let text = read_text(path).map_err(|e| ScenarioError::File(e.to_string()))?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse_scenario(&text, &base, catalog)
}

fn missing(key: &str, example: &str) -> TomlError {
    TomlError {
        line: 0,
        key: key.into(),
        message: format!("missing (e.g. {example})"),
    }
}

/// Parses and validates scenario text; relative paths are resolved against `base`.
pub fn parse_scenario(
    text: &str,
    base: &Path,
    catalog: &Catalog,
) -> Result<Scenario, ScenarioError> {
    let file: ScenarioFile = parse_toml(text)?;

    let compound_v = file
        .compound
        .as_ref()
        .ok_or_else(|| missing("compound", "compound = \"builtin:sbr_tread\""))?;
    let compound = compound_v.get_ref().trim().to_string();
    let compound_resolved = if compound.starts_with("builtin:") {
        compound.clone()
    } else {
        let path = resolve_path(base, &compound);
        if !path.is_file() {
            return Err(error_at(
                text,
                "compound",
                compound_v,
                format!("file '{}' not found", path.display()),
            )
            .into());
        }
        path.display().to_string()
    };

    let surface_v = file
        .surface
        .as_ref()
        .ok_or_else(|| missing("surface", "surface = \"road.csv\" or a [surface] table"))?;
    let surface = match surface_v.get_ref() {
        toml::Value::String(s) => match s.trim().strip_prefix("builtin:") {
            Some(name) => SurfaceSpec::Builtin(name.to_string()),
            None => {
                let path = resolve_path(base, s.trim());
                if !path.is_file() {
                    return Err(error_at(
                        text,
                        "surface",
                        surface_v,
                        format!("file '{}' not found", path.display()),
                    )
                    .into());
                }
                SurfaceSpec::File(path)
            }
        },
        toml::Value::Table(_) => {
            let only: SurfaceOnly = parse_toml(text)?;
            SurfaceSpec::Inline(describe_table(text, "surface", &only.surface, base)?)
        }
        _ => {
            return Err(error_at(
                text,
                "surface",
                surface_v,
                "expected a string (builtin:NAME or a file) or a table",
            )
            .into())
        }
    };

    let conditions = parse_conditions(text, file.conditions.as_ref())?;
    let mut models = parse_models(text, file.models.as_ref(), catalog)?;
    let sweep = parse_sweep(text, file.sweep.as_ref(), &mut models, catalog)?;
    parse_uncertainty(
        text,
        file.uncertainty.as_ref(),
        &mut models,
        &sweep,
        base,
        catalog,
    )?;
    let output = parse_output(text, file.output.as_ref(), base)?;

    Ok(Scenario {
        title: file.title.map(|t| t.into_inner()),
        compound,
        compound_resolved,
        compound_line: line_of(text, compound_v.span().start),
        surface,
        conditions,
        models,
        sweep,
        output,
        text: text.to_string(),
        base: base.to_path_buf(),
    })
}

/// Items of a one-or-many value: an array's elements (with their index) or the value.
fn items(v: &toml::Value) -> Vec<(Option<usize>, &toml::Value)> {
    match v {
        toml::Value::Array(a) => a.iter().enumerate().map(|(i, x)| (Some(i), x)).collect(),
        x => vec![(None, x)],
    }
}

/// A list of positive quantities (`["0.3 MPa", "1 MPa"]`, or one value).
/// What the values of a list may be.
#[derive(Clone, Copy, PartialEq)]
enum Sign {
    Positive,
    NonNegative,
}

/// A list of positive quantities of `kind`.
fn quantity_list(
    text: &str,
    key: &str,
    v: &Spanned<toml::Value>,
    kind: Kind,
) -> Result<Vec<f64>, TomlError> {
    list_of(text, key, v, kind, Sign::Positive)
}

fn list_of(
    text: &str,
    key: &str,
    v: &Spanned<toml::Value>,
    kind: Kind,
    sign: Sign,
) -> Result<Vec<f64>, TomlError> {
    let list = items(v.get_ref());
    if list.is_empty() {
        return Err(error_at(
            text,
            key,
            v,
            "empty list: give at least one value",
        ));
    }
    if list.len() > MAX_AXIS_POINTS {
        return Err(error_at(
            text,
            key,
            v,
            format!("more than {MAX_AXIS_POINTS} values"),
        ));
    }
    let mut out = Vec::with_capacity(list.len());
    for (index, item) in list {
        let k = match index {
            Some(i) => format!("{key}[{i}]"),
            None => key.to_string(),
        };
        let x = one_quantity(item, kind).map_err(|m| error_at(text, &k, v, m))?;
        // the value as the user wrote it, with their unit
        let given = match item {
            toml::Value::String(s) => format!("'{}'", s.trim()),
            _ => units::shown(&x),
        };
        match sign {
            Sign::Positive if x <= 0.0 => {
                return Err(error_at(text, &k, v, format!("{given} must be positive")))
            }
            Sign::NonNegative if x < 0.0 => {
                return Err(error_at(
                    text,
                    &k,
                    v,
                    format!("{given} must not be negative"),
                ))
            }
            _ => {}
        }
        out.push(x);
    }
    Ok(out)
}

fn one_quantity(item: &toml::Value, kind: Kind) -> Result<f64, String> {
    match item {
        toml::Value::String(s) => units::parse(s, kind).map_err(|e| e.to_string()),
        toml::Value::Float(x) => units::parse(&format!("{x:e}"), kind).map_err(|e| e.to_string()),
        toml::Value::Integer(i) => units::parse(&i.to_string(), kind).map_err(|e| e.to_string()),
        other => Err(format!(
            "expected {} (e.g. a string with a unit), got {}",
            kind.describe(),
            other.type_str()
        )),
    }
}

/// `"FROM:TO:N"`: N log-spaced velocities from FROM to TO (units allowed on both ends).
/// The velocities of a range `FROM:TO:N` (N log-spaced points, ends with units or bare
/// m/s), as a scenario's `velocities = "1e-6 m/s:10 m/s:71"` and `--velocities` give them.
pub fn velocity_range(s: &str) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = s.split(':').map(str::trim).collect();
    let [from, to, n] = parts.as_slice() else {
        return Err(format!(
            "'{s}' is not a range FROM:TO:N (e.g. \"1e-6 m/s:10 m/s:71\") or a list"
        ));
    };
    let from = units::parse(from, Kind::Velocity).map_err(|e| e.to_string())?;
    let to = units::parse(to, Kind::Velocity).map_err(|e| e.to_string())?;
    let n: usize = n
        .parse()
        .map_err(|_| format!("'{n}' is not a whole number of points"))?;
    if n == 0 {
        return Err("empty range: N must be at least 1".into());
    }
    if n > MAX_AXIS_POINTS {
        return Err(format!("{n} points exceeds the limit of {MAX_AXIS_POINTS}"));
    }
    if !(from > 0.0 && to > 0.0) {
        return Err("velocities of a log-spaced range must be positive".into());
    }
    if n == 1 && from != to {
        return Err("a range of 1 point needs FROM = TO".into());
    }
    if n > 1 && from >= to {
        // the ends as the user wrote them (a bare number is in m/s)
        let written = |t: &str| match t.parse::<f64>() {
            Ok(_) => format!("{t} m/s"),
            Err(_) => t.to_string(),
        };
        return Err(format!(
            "empty range: FROM ({}) must be below TO ({})",
            written(parts[0]),
            written(parts[1])
        ));
    }
    Ok(logspace(from, to, n))
}

fn parse_conditions(
    text: &str,
    table: Option<&Spanned<ConditionsTable>>,
) -> Result<ConditionGrid, TomlError> {
    let table = table.ok_or_else(|| missing("conditions", "a [conditions] table"))?;
    let c = table.get_ref();
    let at_table = |key: &str, example: &str| TomlError {
        line: line_of(text, table.span().start),
        key: key.into(),
        message: format!("missing (e.g. {example})"),
    };
    let v = c.velocities.as_ref().ok_or_else(|| {
        at_table(
            "conditions.velocities",
            "velocities = \"1e-6 m/s:10 m/s:71\"",
        )
    })?;
    let t = c
        .temperatures
        .as_ref()
        .ok_or_else(|| at_table("conditions.temperatures", "temperatures = [\"20 C\"]"))?;
    let temperatures = quantity_list(text, "conditions.temperatures", t, Kind::Temperature)?;
    let p = c
        .pressures
        .as_ref()
        .ok_or_else(|| at_table("conditions.pressures", "pressures = [\"0.3 MPa\"]"))?;
    let pressures = quantity_list(text, "conditions.pressures", p, Kind::Pressure)?;
    let standstill_times = match &c.standstill_times {
        Some(s) => quantity_list(text, "conditions.standstill_times", s, Kind::Time)?,
        None => Vec::new(),
    };
    // v = 0 is the breakloose from rest after a standstill: allowed with standstill times
    // (a model without static friction gives such a point a status)
    let velocities = match v.get_ref() {
        toml::Value::String(s) if s.contains(':') => {
            velocity_range(s).map_err(|m| error_at(text, "conditions.velocities", v, m))?
        }
        _ if !standstill_times.is_empty() => list_of(
            text,
            "conditions.velocities",
            v,
            Kind::Velocity,
            Sign::NonNegative,
        )?,
        _ => quantity_list(text, "conditions.velocities", v, Kind::Velocity)?,
    };
    for (key, values, at) in [
        ("conditions.velocities", &velocities, v),
        ("conditions.temperatures", &temperatures, t),
        ("conditions.pressures", &pressures, p),
    ] {
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        if sorted.windows(2).any(|w| w[0] == w[1]) {
            return Err(error_at(text, key, at, "a value is repeated"));
        }
    }
    Ok(ConditionGrid {
        velocities,
        temperatures,
        pressures,
        standstill_times,
    })
}

/// Entries of a spanned map in file order.
fn in_file_order<V>(map: &BTreeMap<Spanned<String>, V>) -> Vec<(&Spanned<String>, &V)> {
    let mut v: Vec<_> = map.iter().collect();
    v.sort_by_key(|(k, _)| k.span().start);
    v
}

fn parse_models(
    text: &str,
    models: Option<&Spanned<BTreeMap<Spanned<String>, Spanned<OptionTable>>>>,
    catalog: &Catalog,
) -> Result<Vec<ModelChoice>, TomlError> {
    let Some(models) = models else {
        if catalog.entries().is_empty() {
            return Err(TomlError {
                line: 0,
                key: "models".into(),
                message: "this build of rubfric has no friction model yet".into(),
            });
        }
        return Ok(catalog
            .entries()
            .iter()
            .map(|e| ModelChoice {
                name: e.name.to_string(),
                options: ModelOptions::new(),
                uncertainty: None,
            })
            .collect());
    };
    let mut out = Vec::new();
    for (name, table) in in_file_order(models.get_ref()) {
        let entry = catalog.get(name.get_ref()).map_err(|e| TomlError {
            line: line_of(text, name.span().start),
            key: format!("models.{}", name.get_ref()),
            message: e.to_string(),
        })?;
        let options: Vec<(Spanned<String>, Spanned<toml::Value>)> = in_file_order(table.get_ref())
            .into_iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        let options = entry.validate(text, &format!("models.{}", entry.name), &options)?;
        out.push(ModelChoice {
            name: entry.name.to_string(),
            options,
            uncertainty: None,
        });
    }
    if out.is_empty() {
        return Err(error_at(
            text,
            "models",
            models,
            format!(
                "no model selected; models in this build: {}",
                catalog.available()
            ),
        ));
    }
    Ok(out)
}

fn parse_sweep(
    text: &str,
    sweep: Option<&Spanned<BTreeMap<Spanned<String>, Spanned<toml::Value>>>>,
    models: &mut [ModelChoice],
    catalog: &Catalog,
) -> Result<Vec<SweepAxis>, TomlError> {
    let Some(sweep) = sweep else {
        return Ok(Vec::new());
    };
    let mut axes = Vec::new();
    // the line of each axis, for errors found once every axis is read
    let mut lines = Vec::new();
    for (name, values) in in_file_order(sweep.get_ref()) {
        let parameter = name.get_ref().clone();
        let key = format!("sweep.{parameter}");
        let entries: Vec<&ModelEntry> = models
            .iter()
            .filter_map(|m| catalog.get(&m.name).ok())
            .filter(|e| e.option(&parameter).is_some())
            .collect();
        let Some(first) = entries.first() else {
            let accepted: Vec<String> = models
                .iter()
                .filter_map(|m| catalog.get(&m.name).ok())
                .map(|e| format!("{}: {}", e.name, e.option_list()))
                .collect();
            return Err(TomlError {
                line: line_of(text, name.span().start),
                key,
                message: format!(
                    "no selected model has an option '{parameter}' ({})",
                    accepted.join("; ")
                ),
            });
        };
        let spec = *first.option(&parameter).unwrap_or_else(|| unreachable!());
        for e in &entries {
            if e.option(&parameter).map(|o| o.kind) != Some(spec.kind) {
                return Err(error_at(
                    text,
                    &key,
                    name,
                    format!(
                        "models {} and {} take '{parameter}' as different kinds",
                        first.name, e.name
                    ),
                ));
            }
        }
        let toml::Value::Array(list) = values.get_ref() else {
            return Err(error_at(
                text,
                &key,
                values,
                "expected a list of values, e.g. [\"1e5 1/m\", \"1e6 1/m\"]",
            ));
        };
        if list.is_empty() {
            return Err(error_at(
                text,
                &key,
                values,
                "empty list: give at least one value",
            ));
        }
        let mut converted = Vec::new();
        for (i, item) in list.iter().enumerate() {
            converted.push(
                spec.convert(item)
                    .map_err(|m| error_at(text, &format!("{key}[{i}]"), values, m))?,
            );
        }
        for m in models.iter() {
            if entries.iter().any(|e| e.name == m.name) && m.options.get(&parameter).is_some() {
                return Err(error_at(
                    text,
                    &key,
                    name,
                    format!(
                        "'{parameter}' is both swept here and fixed in [models.{}]",
                        m.name
                    ),
                ));
            }
        }
        axes.push(SweepAxis {
            parameter,
            spec,
            values: converted,
            models: entries.iter().map(|e| e.name.to_string()).collect(),
        });
        lines.push(line_of(text, name.span().start));
    }
    check_only_with(models, catalog, &axes, &lines)?;
    Ok(axes)
}

/// An option that would have no effect in some swept combination (swept `gamma` with
/// `correction = "none"`, or `gamma` with a swept `correction` that is not always
/// `"linear"`) is an error at the line of the sweep (a model's fixed options are checked by
/// [`ModelEntry::validate`]).
fn check_only_with(
    models: &[ModelChoice],
    catalog: &Catalog,
    axes: &[SweepAxis],
    lines: &[usize],
) -> Result<(), TomlError> {
    for m in models {
        let Ok(entry) = catalog.get(&m.name) else {
            continue;
        };
        let swept = |option: &str| {
            axes.iter()
                .position(|a| a.parameter == option && a.models.contains(&m.name))
        };
        for spec in entry.options {
            let Some(condition) = spec.only_with else {
                continue;
            };
            let (dependent, required) = (swept(spec.name), swept(condition.option));
            let given = dependent.is_some() || m.options.get(spec.name).is_some();
            let Some(axis) = required.or(dependent).filter(|_| given) else {
                continue;
            };
            let values: Vec<Option<String>> = match required {
                Some(r) => axes[r].values.iter().map(|v| Some(v.to_string())).collect(),
                None => vec![m.options.text(condition.option).map(str::to_string)],
            };
            for v in &values {
                if let Some(message) = condition.refusal(spec.name, v.as_deref()) {
                    return Err(TomlError {
                        line: lines[axis],
                        key: format!("sweep.{}", axes[axis].parameter),
                        message: format!("model {}: {message}", m.name),
                    });
                }
            }
        }
    }
    Ok(())
}

fn parse_output(
    text: &str,
    output: Option<&Spanned<OutputTable>>,
    base: &Path,
) -> Result<OutputSpec, TomlError> {
    let mut spec = OutputSpec::default();
    let Some(output) = output else {
        return Ok(spec);
    };
    let o = output.get_ref();
    spec.directory = o
        .directory
        .as_ref()
        .map(|d| resolve_path(base, d.get_ref()));
    if let Some(plots) = &o.plots {
        spec.plots.clear();
        for p in plots {
            let kind = PlotKind::ALL
                .into_iter()
                .find(|k| k.name() == p.get_ref())
                .ok_or_else(|| {
                    error_at(
                        text,
                        "output.plots",
                        p,
                        format!(
                            "unknown plot '{}'; plots: {}",
                            p.get_ref(),
                            PlotKind::ALL.map(PlotKind::name).join(", ")
                        ),
                    )
                })?;
            if !spec.plots.contains(&kind) {
                spec.plots.push(kind);
            }
        }
    }
    if let Some(formats) = &o.formats {
        spec.formats.clear();
        for f in formats {
            let format = match f.get_ref().to_ascii_lowercase().as_str() {
                "svg" => ImageFormat::Svg,
                "png" => ImageFormat::Png,
                other => {
                    return Err(error_at(
                        text,
                        "output.formats",
                        f,
                        format!("unknown format '{other}'; formats: svg, png"),
                    ))
                }
            };
            if !spec.formats.contains(&format) {
                spec.formats.push(format);
            }
        }
    }
    if let Some(r) = o.report {
        spec.report = r;
    }
    Ok(spec)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::tolerance::{close, ALGEBRA};
    use crate::scenario::plan::tests::{test_catalog, SCENARIO};

    fn parse(text: &str) -> Result<Scenario, ScenarioError> {
        parse_scenario(text, Path::new("."), &test_catalog())
    }

    fn err(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    /// The line (1-based) of the first occurrence of `needle` in `text`.
    fn line(text: &str, needle: &str) -> String {
        format!("line {}", line_of(text, text.find(needle).unwrap()))
    }

    #[test]
    fn full_scenario_parses_to_si() {
        let s = parse(SCENARIO).unwrap();
        let c = &s.conditions;
        assert_eq!(c.velocities.len(), 36);
        assert_eq!((c.velocities[0], c.velocities[35]), (1e-6, 10.0));
        assert!(close(c.velocities[5], 1e-5, ALGEBRA));
        assert_eq!(c.temperatures, vec![273.15, 293.15, 313.15, 333.15]);
        assert_eq!(c.pressures, vec![1e5, 3e5]);
        assert!(c.standstill_times.is_empty());
        assert_eq!(s.models.len(), 2);
        assert_eq!(s.models[0].name, "closed-form");
        assert_eq!(s.models[0].options.number("amplitude"), Some(1.5));
        assert_eq!(
            s.sweep[0].values,
            vec![
                OptionValue::Number(1e5),
                OptionValue::Number(1e6),
                OptionValue::Number(1e7)
            ]
        );
        assert_eq!(s.sweep[0].models, vec!["closed-form".to_string()]);
        assert_eq!(s.output, OutputSpec::default());
    }

    #[test]
    fn models_keep_file_order_and_default_to_all() {
        let text = SCENARIO.replace(
            "[models.closed-form]\namplitude = 1.5\n[models.constant]\n",
            "[models.constant]\n[models.closed-form]\n",
        );
        let s = parse(&text).unwrap();
        assert_eq!(
            s.models.iter().map(|m| m.name.as_str()).collect::<Vec<_>>(),
            ["constant", "closed-form"]
        );
        let text = SCENARIO.replace(
            "[models.closed-form]\namplitude = 1.5\n[models.constant]\n",
            "",
        );
        let s = parse(&text).unwrap();
        assert_eq!(s.models.len(), 2);
        // an empty catalog has nothing to default to
        let e =
            parse_scenario(&text, Path::new("."), &Catalog::from_entries(Vec::new())).unwrap_err();
        assert!(e.to_string().contains("no friction model"), "{e}");
    }

    #[test]
    fn unknown_key_is_named_with_its_line() {
        let text = SCENARIO.replace("pressures =", "humidity = 0.5\npressures =");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "humidity")) && e.contains("humidity"),
            "{e}"
        );
        let text = SCENARIO.replace("[sweep]", "[output]\ncolour = \"red\"\n[sweep]");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "colour")) && e.contains("colour"),
            "{e}"
        );
    }

    #[test]
    fn wrong_type_is_named_with_its_line() {
        let text = SCENARIO.replace("amplitude = 1.5", "amplitude = \"big\"");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "amplitude"))
                && e.contains("models.closed-form.amplitude")
                && e.contains("expected a number"),
            "{e}"
        );
        let text = SCENARIO.replace(
            "pressures = [\"0.1 MPa\", \"0.3 MPa\"]",
            "pressures = [true]",
        );
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "pressures"))
                && e.contains("conditions.pressures[0]")
                && e.contains("boolean"),
            "{e}"
        );
        let text = SCENARIO.replace("compound = \"builtin:sbr_tread\"", "compound = 3");
        let e = err(&text);
        assert!(e.contains("line 2"), "{e}");
    }

    #[test]
    fn missing_file_is_named_with_key_line_and_path() {
        let text = SCENARIO.replace("builtin:sbr_tread", "no-such-compound.toml");
        let e = err(&text);
        assert!(
            e.contains("line 2")
                && e.contains("compound")
                && e.contains("no-such-compound.toml")
                && e.contains("not found"),
            "{e}"
        );
        let text = SCENARIO.replace("[surface]\nkluppel = { fractal_dimension = 2.14, xi_perp = \"0.81 mm\", xi_par = \"3.87 mm\" }", "surface = \"no-such-psd.csv\"");
        let e = err(&text);
        assert!(
            e.contains("line 3") && e.contains("surface") && e.contains("no-such-psd.csv"),
            "{e}"
        );
    }

    #[test]
    fn bad_unit_is_named() {
        let text = SCENARIO.replace("\"0.3 MPa\"", "\"0.3 m/s\"");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "pressures"))
                && e.contains("conditions.pressures[1]")
                && e.contains("not a pressure"),
            "{e}"
        );
        let text = SCENARIO.replace("\"1e6 1/m\"", "\"1e6 Pa\"");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "q1 ="))
                && e.contains("sweep.q1[1]")
                && e.contains("wavevector"),
            "{e}"
        );
    }

    #[test]
    fn an_option_without_effect_is_named_with_its_line() {
        // Persson's gamma acts only with the linear correction (its default)
        let base = "compound = \"builtin:sbr_tread\"\nsurface = \"builtin:asphalt_sharp\"\n[conditions]\nvelocities = \"1e-3 m/s:1 m/s:3\"\ntemperatures = [\"20 C\"]\npressures = [\"0.3 MPa\"]\n[models.persson]\n";
        let catalog = Catalog::product();
        let parse = |text: &str| parse_scenario(text, Path::new("."), &catalog);
        for fine in ["gamma = 0.3\n", "correction = \"linear\"\ngamma = 0.3\n"] {
            parse(&format!("{base}{fine}")).unwrap();
        }
        let text = format!("{base}correction = \"none\"\ngamma = 0.3\n");
        let e = parse(&text).unwrap_err().to_string();
        assert!(
            e.contains(&line(&text, "gamma"))
                && e.contains("models.persson.gamma")
                && e.contains("no effect")
                && e.contains("correction = \"none\""),
            "{e}"
        );
        // swept gamma with a fixed correction that is not linear
        let text = format!("{base}correction = \"wang-muser\"\n[sweep]\ngamma = [0.3, 0.6]\n");
        let e = parse(&text).unwrap_err().to_string();
        assert!(
            e.contains(&line(&text, "gamma = ["))
                && e.contains("sweep.gamma")
                && e.contains("correction = \"wang-muser\""),
            "{e}"
        );
        // a fixed gamma with a swept correction that is not always linear
        let text = format!("{base}gamma = 0.3\n[sweep]\ncorrection = [\"linear\", \"none\"]\n");
        let e = parse(&text).unwrap_err().to_string();
        assert!(
            e.contains(&line(&text, "correction = ["))
                && e.contains("sweep.correction")
                && e.contains("gamma has no effect"),
            "{e}"
        );
        parse(&format!(
            "{base}gamma = 0.3\n[sweep]\ncorrection = [\"linear\"]\n"
        ))
        .unwrap();
    }

    #[test]
    fn unknown_model_and_option_are_named() {
        let text = SCENARIO.replace("[models.constant]", "[models.magic]");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "magic"))
                && e.contains("unknown model 'magic'")
                && e.contains("closed-form, constant"),
            "{e}"
        );
        let text = SCENARIO.replace("amplitude = 1.5", "amplitude = 1.5\nwidth = 2");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "width"))
                && e.contains("models.closed-form.width")
                && e.contains("q1, amplitude"),
            "{e}"
        );
        let text = SCENARIO.replace("q1 = [", "q9 = [");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "q9")) && e.contains("no selected model has an option 'q9'"),
            "{e}"
        );
        let text = SCENARIO.replace("amplitude = 1.5", "q1 = \"1e6 1/m\"");
        let e = err(&text);
        assert!(e.contains("both swept here and fixed"), "{e}");
    }

    #[test]
    fn bare_temperature_is_refused() {
        let text = SCENARIO.replace("\"20 C\"", "20");
        let e = err(&text);
        assert!(
            e.contains(&line(&text, "temperatures"))
                && e.contains("conditions.temperatures[1]")
                && e.contains("needs a unit"),
            "{e}"
        );
    }

    #[test]
    fn empty_velocity_range_and_lists_are_refused() {
        for (range, message) in [
            ("\"10 m/s:1e-6 m/s:36\"", "empty range"),
            ("\"1e-6 m/s:10 m/s:0\"", "empty range"),
            ("\"1e-6:10\"", "not a range"),
            ("[]", "empty list"),
            ("\"-1 m/s:10 m/s:5\"", "positive"),
        ] {
            let text = SCENARIO.replace("\"1e-6 m/s:10 m/s:36\"", range);
            let e = err(&text);
            assert!(
                e.contains(&line(&text, "velocities"))
                    && e.contains("conditions.velocities")
                    && e.contains(message),
                "{range}: {e}"
            );
        }
        let e = err(&SCENARIO.replace("[\"0.1 MPa\", \"0.3 MPa\"]", "[]"));
        assert!(
            e.contains("conditions.pressures") && e.contains("empty list"),
            "{e}"
        );
        let e = err(&SCENARIO.replace("[\"0.1 MPa\", \"0.3 MPa\"]", "[\"0.3 MPa\", \"300 kPa\"]"));
        assert!(e.contains("repeated"), "{e}");
    }

    #[test]
    fn missing_sections_are_named() {
        let e = err(&SCENARIO.replace("compound = \"builtin:sbr_tread\"", ""));
        assert!(e.contains("compound: missing"), "{e}");
        let text = SCENARIO.replace(
            "temperatures = [\"0 C\", \"20 C\", \"40 C\", \"60 C\"]\n",
            "",
        );
        let e = err(&text);
        assert!(
            e.contains("conditions.temperatures: missing")
                && e.contains(&line(&text, "[conditions]")),
            "{e}"
        );
    }

    #[test]
    fn velocity_list_standstill_and_output() {
        let text = SCENARIO
            .replace("\"1e-6 m/s:10 m/s:36\"", "[\"1 mm/s\", 0.1, \"1 m/s\"]")
            .replace("[sweep]", "[output]\nplots = [\"map\"]\nformats = [\"PNG\"]\nreport = false\ndirectory = \"out\"\n[sweep]")
            .replace("pressures =", "standstill_times = \"10 s\"\npressures =");
        let s = parse(&text).unwrap();
        assert_eq!(s.conditions.velocities, vec![1e-3, 0.1, 1.0]);
        assert_eq!(s.conditions.standstill_times, vec![10.0]);
        assert_eq!(s.output.plots, vec![PlotKind::Map]);
        assert_eq!(s.output.formats, vec![ImageFormat::Png]);
        assert!(!s.output.report);
        assert_eq!(s.output.directory, Some(PathBuf::from("./out")));
        let e = err(&text.replace("[\"map\"]", "[\"pie\"]"));
        assert!(e.contains("unknown plot 'pie'"), "{e}");
        // at rest (v = 0) only after a standstill; never negative
        let at_rest = parse(&text.replace("\"1 mm/s\", 0.1", "0, 0.1")).unwrap();
        assert_eq!(at_rest.conditions.velocities, vec![0.0, 0.1, 1.0]);
        let e = err(&text.replace("\"1 mm/s\", 0.1", "-1, 0.1"));
        assert!(
            e.contains("conditions.velocities[0]") && e.contains("negative"),
            "{e}"
        );
        let e = err(&text
            .replace("\"1 mm/s\", 0.1", "0, 0.1")
            .replace("standstill_times = \"10 s\"\n", ""));
        assert!(
            e.contains("conditions.velocities[0]") && e.contains("positive"),
            "{e}"
        );
    }

    #[test]
    fn compound_errors_carry_the_compound_file() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("c.toml"), "name = \"x\"\ncolour = 1\n").unwrap();
        let text = SCENARIO.replace("builtin:sbr_tread", "c.toml");
        let s = parse_scenario(&text, dir.path(), &test_catalog()).unwrap();
        let e = s.load_compound().unwrap_err().to_string();
        assert!(
            e.contains("line 2: compound:") && e.contains("c.toml: line 2") && e.contains("colour"),
            "{e}"
        );
    }
}
