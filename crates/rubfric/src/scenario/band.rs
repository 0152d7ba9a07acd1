//! Sensitivity bands: the band of μ(v) that the uncertainty of a model's options implies.
//!
//! A scenario's `[uncertainty.MODEL]` table gives, for options of a selected model that
//! have a value in `[models.MODEL]` (the central value), either
//!
//! * **standard errors** (`q1 = { standard_error = "2e4 1/m" }` or `"10 %"` of the
//!   value; an optional `correlation` matrix in the order of the options), or the
//!   standard errors and correlation matrix of a `rubfric fit` (`from = "fitted.toml"`,
//!   its `[fit]` table): the **linearised band** ([`BandRule::Linearised`]). The
//!   covariance `C` is taken in each option's natural coordinate `w` (`ln x` for an
//!   option whose range is positive, `x` otherwise; `σ_{ln x} = σ_x / x`), as the fit
//!   takes it; the gradient of `ln μ` by central differences in `w`
//!   ([`crate::fit::CentralStep`], the fit's own steps) at every point; the band
//!   `μ e^(±q √(gᵀ C g))` ([`crate::fit::linearised_band`], the fit's own formula). The
//!   quantile `q` is `t₀.₉₇₅` of the fit's residual degrees of freedom for a fitted file
//!   (and the band in `ln μ` or in `μ` as the fit's residuals were), so that the band of
//!   a scenario at the fit's conditions is the fit's 95 % prediction band; for standard
//!   errors given by hand it is the normal 97.5 % quantile 1.96 (no degrees of freedom
//!   are known), in `ln μ`.
//! * **ranges** (`q1 = ["1e5 1/m", "3e5 1/m"]`, or `{ plus_minus = "20 %" }`): the
//!   **envelope** ([`BandRule::Envelope`]): the least and the largest μ over the `2ⁿ`
//!   corners of the box of ranges and its centre (the central values). A range states
//!   where a value may lie, not how it is distributed, so the band is the set of μ the
//!   box gives rather than a quantile of an assumed distribution; where μ is monotone in
//!   each option over the box (as in the options of the catalog's models over ranges of
//!   practical width: q1, the adhesion constants, b, s) that set's extremes lie at
//!   corners, and the envelope is exact. Where μ is not monotone in an option over its
//!   range (a peak inside it) the envelope of the corners can miss the peak: it is then
//!   a lower estimate of the band, as the documentation says. At most
//!   [`MAX_RANGE_OPTIONS`] options (64 corners) per model.
//!
//! Each perturbed model (central differences: 2n, corners: 2ⁿ) is prepared once per
//! instance, through the model's builder ([`crate::friction::ModelBuilder`]: what does not
//! depend on the options, such as Persson's angular tables, is prepared once for all of
//! them, and the models are those of a preparation from scratch to the last bit), and
//! evaluated on the same sweeps as the central model, which is left alone:
//! the central μ is bit for bit that of the run without uncertainty. A point where a
//! perturbed model gives no result has no band and a `band_status` with the reason; a
//! point where the central model gives none has neither (its `status` says why).

use super::file::{ModelChoice, SweepAxis};
use crate::fit::{linearised_band, student_t_975, CentralStep, ResidualForm};
use crate::friction::{Catalog, ModelEntry, OptionKind, OptionSpec, Range};
use crate::io::text::{error_at, line_of, parse_toml, Spanned, TomlError};
use crate::surface::input::resolve_path;
use crate::units::{self, Kind};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Most options of one model with a range: the envelope takes `2ⁿ` perturbed models.
pub const MAX_RANGE_OPTIONS: usize = 6;

/// Relative difference above which a scenario's central value and the value a fitted file
/// gives for the same option count as different (the fit writes values that read back bit
/// for bit, so a copied `[models.NAME]` table agrees exactly).
const FITTED_VALUE_TOLERANCE: f64 = 1e-9;

/// Tolerance of the checks of a correlation matrix (unit diagonal, symmetry, eigenvalues
/// not below zero): far above the rounding of a matrix the fit writes, far below any
/// meaningful correlation.
const CORRELATION_TOLERANCE: f64 = 1e-9;

/// The two-sided 95 % quantile of the standard normal distribution, `√2 erf⁻¹(0.95)`
/// (1.959964; Abramowitz and Stegun, Table 26.1).
pub fn normal_975() -> f64 {
    std::f64::consts::SQRT_2 * puruspe::inverf(0.95)
}

/// How one option is uncertain.
#[derive(Debug, Clone, PartialEq)]
pub enum Spread {
    /// A standard error (SI).
    StandardError(f64),
    /// A range `[low, high]` (SI) that holds the central value.
    Range(f64, f64),
}

/// One uncertain option of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct UncertainOption {
    /// The option's spec (name, kind, range).
    pub spec: OptionSpec,
    /// Its central value (SI), from `[models.MODEL]`.
    pub value: f64,
    /// Its uncertainty.
    pub spread: Spread,
}

/// The rule that turns the options' uncertainty into a band of μ.
#[derive(Debug, Clone, PartialEq)]
pub enum BandRule {
    /// The linearised band (module documentation).
    Linearised {
        /// Covariance of the natural coordinates (`ln x` or `x`), in option order.
        covariance: Vec<Vec<f64>>,
        /// The correlation matrix as given (identity when none is).
        correlation: Vec<Vec<f64>>,
        /// Whether each option's natural coordinate is `ln x`.
        logarithmic: Vec<bool>,
        /// The quantile that multiplies the standard deviation (`t₀.₉₇₅` or 1.96).
        quantile: f64,
        /// The fit's residual degrees of freedom, for a fitted file.
        degrees_of_freedom: Option<usize>,
        /// Band in `ln μ` (multiplicative) or in `μ`.
        form: ResidualForm,
    },
    /// The envelope over the corners of the box of ranges and its centre.
    Envelope,
}

/// The uncertainty of one model's options and the band it gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Uncertainty {
    /// The uncertain options, in file order (a fitted file's in its `correlation_order`).
    pub options: Vec<UncertainOption>,
    /// The rule.
    pub rule: BandRule,
    /// The fitted file the standard errors come from, if any, and its text.
    pub fitted_file: Option<(PathBuf, String)>,
}

impl Uncertainty {
    /// Each option's bounds for the central differences: its declared range.
    fn bounds(spec: &OptionSpec) -> (f64, f64) {
        match spec.range {
            Range::Any => (f64::NEG_INFINITY, f64::INFINITY),
            Range::Positive => (0.0, f64::INFINITY),
            Range::Closed(a, b) | Range::Open(a, b) => (a, b),
        }
    }

    /// The option values of every perturbed model, in the order [`Self::band_of`] takes
    /// their μ: for the linearised band, option `j` at its lower step (`2j`) and upper
    /// step (`2j + 1`), the others at their central values; for the envelope, the corners
    /// (option `i` at its high end where bit `i` of the corner's index is set).
    pub fn perturbations(&self) -> Vec<Vec<f64>> {
        let central: Vec<f64> = self.options.iter().map(|o| o.value).collect();
        match &self.rule {
            BandRule::Linearised { logarithmic, .. } => {
                let mut out = Vec::with_capacity(2 * central.len());
                for (j, o) in self.options.iter().enumerate() {
                    let step = CentralStep::at(o.value, Self::bounds(&o.spec), logarithmic[j]);
                    for x in [step.minus, step.plus] {
                        let mut p = central.clone();
                        p[j] = x;
                        out.push(p);
                    }
                }
                out
            }
            BandRule::Envelope => (0..1usize << self.options.len())
                .map(|corner| {
                    self.options
                        .iter()
                        .enumerate()
                        .map(|(i, o)| match o.spread {
                            Spread::Range(low, high) => {
                                if corner >> i & 1 == 1 {
                                    high
                                } else {
                                    low
                                }
                            }
                            Spread::StandardError(_) => o.value,
                        })
                        .collect()
                })
                .collect(),
        }
    }

    /// The band `(low, high)` at a point with central `mu` and `perturbed` the μ of every
    /// perturbed model there (in [`Self::perturbations`] order); `Err` with the reason
    /// where no band can be given.
    pub fn band_of(&self, mu: f64, perturbed: &[f64]) -> Result<(f64, f64), String> {
        match &self.rule {
            BandRule::Linearised {
                covariance,
                logarithmic,
                quantile,
                form,
                ..
            } => {
                let f = |m: f64| match form {
                    ResidualForm::Log => m.ln(),
                    ResidualForm::Linear => m,
                };
                if *form == ResidualForm::Log {
                    if let Some(m) = std::iter::once(&mu).chain(perturbed).find(|m| !(**m > 0.0)) {
                        return Err(format!(
                            "mu = {m} is not positive, so the band in ln mu is not defined"
                        ));
                    }
                }
                let gradient: Vec<f64> = self
                    .options
                    .iter()
                    .enumerate()
                    .map(|(j, o)| {
                        let step = CentralStep::at(o.value, Self::bounds(&o.spec), logarithmic[j]);
                        (f(perturbed[2 * j + 1]) - f(perturbed[2 * j])) / step.span
                    })
                    .collect();
                Ok(linearised_band(mu, &gradient, covariance, *quantile, *form))
            }
            BandRule::Envelope => Ok(perturbed
                .iter()
                .fold((mu, mu), |(lo, hi), &m| (lo.min(m), hi.max(m)))),
        }
    }

    /// What a perturbed model is, for messages: `q1 = 1e5 1/m, amplitude = 0.8`.
    pub fn describe(&self, values: &[f64]) -> String {
        self.options
            .iter()
            .zip(values)
            .filter(|(o, &x)| x != o.value)
            .map(|(o, &x)| format!("{} = {}", o.spec.name, shown_option(&o.spec, x)))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// One sentence: the rule and the uncertain options, for the console and the report.
    pub fn description(&self) -> String {
        let options: Vec<String> = self
            .options
            .iter()
            .map(|o| match o.spread {
                Spread::StandardError(s) => format!(
                    "{} = {} ± {}",
                    o.spec.name,
                    shown_option(&o.spec, o.value),
                    shown_option(&o.spec, s)
                ),
                Spread::Range(low, high) => format!(
                    "{} in [{}, {}]",
                    o.spec.name,
                    shown_option(&o.spec, low),
                    shown_option(&o.spec, high)
                ),
            })
            .collect();
        match &self.rule {
            BandRule::Linearised {
                quantile,
                degrees_of_freedom,
                form,
                ..
            } => format!(
                "linearised 95 % band ({} = {quantile:.4}{}, in {}) from {}: {}",
                if degrees_of_freedom.is_some() {
                    "t"
                } else {
                    "z"
                },
                degrees_of_freedom
                    .map(|d| format!(" for {d} degrees of freedom"))
                    .unwrap_or_default(),
                match form {
                    ResidualForm::Log => "ln mu",
                    ResidualForm::Linear => "mu",
                },
                match &self.fitted_file {
                    Some((path, _)) => format!("the fit in {}", path.display()),
                    None => "the given standard errors".into(),
                },
                options.join(", ")
            ),
            BandRule::Envelope => format!(
                "envelope of mu over the {} corners of the ranges and their centre: {}",
                1usize << self.options.len(),
                options.join(", ")
            ),
        }
    }

    /// `linearised` or `envelope`.
    pub fn rule_name(&self) -> &'static str {
        match self.rule {
            BandRule::Linearised { .. } => "linearised",
            BandRule::Envelope => "envelope",
        }
    }
}

/// A value of an option as a user reads it, with its SI unit.
fn shown_option(spec: &OptionSpec, x: f64) -> String {
    match spec.kind {
        OptionKind::Quantity(kind) if !kind.si_unit().is_empty() => {
            format!("{} {}", units::shown(&x), kind.si_unit())
        }
        _ => units::shown(&x),
    }
}

type OptionTable = BTreeMap<Spanned<String>, Spanned<toml::Value>>;

/// The `[uncertainty]` section: sets the [`ModelChoice::uncertainty`] of the models it
/// names (module documentation; errors name the key and line, or the fitted file's).
pub(crate) fn parse_uncertainty(
    text: &str,
    section: Option<&Spanned<BTreeMap<Spanned<String>, Spanned<OptionTable>>>>,
    models: &mut [ModelChoice],
    sweep: &[SweepAxis],
    base: &Path,
    catalog: &Catalog,
) -> Result<(), TomlError> {
    let Some(section) = section else {
        return Ok(());
    };
    let mut tables: Vec<_> = section.get_ref().iter().collect();
    tables.sort_by_key(|(k, _)| k.span().start);
    for (name, table) in tables {
        let model_key = format!("uncertainty.{}", name.get_ref());
        let Some(choice) = models.iter_mut().find(|m| &m.name == name.get_ref()) else {
            return Err(error_at(
                text,
                &model_key,
                name,
                format!(
                    "model '{}' is not among the scenario's models ({}); an uncertainty belongs to a [models.{}] table",
                    name.get_ref(),
                    models.iter().map(|m| m.name.as_str()).collect::<Vec<_>>().join(", "),
                    name.get_ref()
                ),
            ));
        };
        let entry = catalog.get(&choice.name).map_err(|e| TomlError {
            line: line_of(text, name.span().start),
            key: model_key.clone(),
            message: e.to_string(),
        })?;
        let uncertainty = parse_model(text, &model_key, table, choice, entry, sweep, base)?;
        choice.uncertainty = Some(uncertainty);
    }
    Ok(())
}

/// A spread value: an absolute value of `kind` or a percentage of `central`.
fn spread_value(item: &toml::Value, kind: Kind, central: f64) -> Result<f64, String> {
    let x = match item {
        toml::Value::String(s) if s.trim().ends_with('%') => {
            let number = s.trim().trim_end_matches('%').trim();
            let p: f64 = number
                .parse()
                .map_err(|_| format!("'{s}' is not a percentage (e.g. \"10 %\")"))?;
            p / 100.0 * central.abs()
        }
        toml::Value::String(s) => units::parse(s, kind).map_err(|e| e.to_string())?,
        toml::Value::Float(x) => *x,
        toml::Value::Integer(i) => *i as f64,
        other => {
            return Err(format!(
                "expected {} or a percentage (\"10 %\"), got {}",
                kind.describe(),
                other.type_str()
            ))
        }
    };
    if !(x > 0.0 && x.is_finite()) {
        return Err(format!("must be positive and finite, got {x}"));
    }
    Ok(x)
}

/// The kind of a spread of an option: a temperature's spread is a temperature difference.
fn spread_kind(spec: &OptionSpec) -> Kind {
    match spec.kind {
        OptionKind::Quantity(Kind::Temperature) => Kind::TemperatureDifference,
        OptionKind::Quantity(kind) => kind,
        _ => Kind::Dimensionless,
    }
}

/// The spec and central value of option `name` of `choice`, or why it cannot be uncertain.
fn uncertain_option(
    entry: &ModelEntry,
    choice: &ModelChoice,
    sweep: &[SweepAxis],
    name: &str,
) -> Result<(OptionSpec, f64), String> {
    let spec = *entry.option(name).ok_or_else(|| {
        format!(
            "unknown option of model '{}'; it accepts: {}, and the keys from, correlation",
            entry.name,
            entry.option_list()
        )
    })?;
    if !matches!(spec.kind, OptionKind::Number | OptionKind::Quantity(_)) {
        return Err(format!(
            "option '{name}' of model '{}' is not a number, so it cannot have an uncertainty ({})",
            entry.name, spec.help
        ));
    }
    if sweep
        .iter()
        .any(|a| a.parameter == name && a.models.contains(&choice.name))
    {
        return Err(format!(
            "'{name}' is swept ([sweep]); a band is drawn around one central value"
        ));
    }
    let value = choice.options.number(name).ok_or_else(|| {
        format!(
            "'{name}' has no value in [models.{}]: give its central value there (the band is drawn around it)",
            choice.name
        )
    })?;
    Ok((spec, value))
}

fn parse_model(
    text: &str,
    model_key: &str,
    table: &Spanned<OptionTable>,
    choice: &ModelChoice,
    entry: &ModelEntry,
    sweep: &[SweepAxis],
    base: &Path,
) -> Result<Uncertainty, TomlError> {
    let mut keys: Vec<_> = table.get_ref().iter().collect();
    keys.sort_by_key(|(k, _)| k.span().start);
    let mut fitted: Option<FittedBlock> = None;
    let mut fitted_file = None;
    let mut given: Vec<UncertainOption> = Vec::new();
    let mut correlation: Option<(&Spanned<toml::Value>, Vec<Vec<f64>>)> = None;
    for (key, value) in keys {
        let k = key.get_ref().as_str();
        let full = format!("{model_key}.{k}");
        match k {
            "from" => {
                let toml::Value::String(path) = value.get_ref() else {
                    return Err(error_at(
                        text,
                        &full,
                        value,
                        "expected the path of a `rubfric fit --out` file",
                    ));
                };
                let resolved = resolve_path(base, path.trim());
                let fitted_text = crate::io::text::read_text(&resolved).map_err(|e| {
                    error_at(text, &full, value, format!("{}: {e}", resolved.display()))
                })?;
                let parsed = parse_fitted(&fitted_text, choice, entry, sweep).map_err(|e| {
                    error_at(text, &full, value, format!("{}: {e}", resolved.display()))
                })?;
                fitted = Some(parsed);
                fitted_file = Some((resolved, fitted_text));
            }
            "correlation" => {
                let rows =
                    number_matrix(value.get_ref()).map_err(|m| error_at(text, &full, value, m))?;
                correlation = Some((value, rows));
            }
            name => {
                let (spec, central) = uncertain_option(entry, choice, sweep, name)
                    .map_err(|m| error_at(text, &full, key, m))?;
                let spread = parse_spread(value.get_ref(), &spec, central)
                    .map_err(|m| error_at(text, &full, value, m))?;
                given.push(UncertainOption {
                    spec,
                    value: central,
                    spread,
                });
            }
        }
    }
    let ranges = given
        .iter()
        .filter(|o| matches!(o.spread, Spread::Range(..)))
        .count();
    let errors = given.len() - ranges;
    if ranges > 0 && (errors > 0 || fitted.is_some()) {
        return Err(error_at(
            text,
            model_key,
            table,
            "mixes ranges with standard errors: a band is either linearised (standard errors, a covariance) or the envelope of ranges; give one kind",
        ));
    }
    if ranges > 0 {
        if let Some((at, _)) = correlation {
            return Err(error_at(
                text,
                &format!("{model_key}.correlation"),
                at,
                "a correlation applies to standard errors, not to ranges",
            ));
        }
        if ranges > MAX_RANGE_OPTIONS {
            return Err(error_at(
                text,
                model_key,
                table,
                format!(
                    "{ranges} options with ranges: the envelope takes 2^{ranges} runs of the model; at most {MAX_RANGE_OPTIONS} (give standard errors for a linearised band instead)"
                ),
            ));
        }
        return Ok(Uncertainty {
            options: given,
            rule: BandRule::Envelope,
            fitted_file: None,
        });
    }
    // standard errors: the fitted block, then the given ones (independent of the fitted)
    let n_given = given.len();
    let given_correlation = match correlation {
        Some((at, rows)) => {
            if rows.len() != n_given || rows.iter().any(|r| r.len() != n_given) {
                return Err(error_at(
                    text,
                    &format!("{model_key}.correlation"),
                    at,
                    format!(
                        "expected a {n_given} x {n_given} matrix (one row per option with a standard_error in this table, in its order)"
                    ),
                ));
            }
            check_correlation(&rows)
                .map_err(|m| error_at(text, &format!("{model_key}.correlation"), at, m))?;
            rows
        }
        None => identity(n_given),
    };
    let (mut options, mut rho, dof, form) = match fitted {
        Some(f) => (f.options, f.correlation, Some(f.degrees_of_freedom), f.form),
        None => (Vec::new(), Vec::new(), None, ResidualForm::Log),
    };
    if options.is_empty() && given.is_empty() {
        return Err(error_at(
            text,
            model_key,
            table,
            "no uncertainty given (e.g. from = \"fitted.toml\", q1 = { standard_error = \"10 %\" } or q1 = [\"1e5 1/m\", \"3e5 1/m\"])",
        ));
    }
    for o in &given {
        if options.iter().any(|f| f.spec.name == o.spec.name) {
            return Err(error_at(
                text,
                &format!("{model_key}.{}", o.spec.name),
                table,
                format!(
                    "'{}' has a standard error from the fitted file already; give it once",
                    o.spec.name
                ),
            ));
        }
    }
    let n_fitted = options.len();
    let n = n_fitted + n_given;
    for row in &mut rho {
        row.resize(n, 0.0);
    }
    for r in &given_correlation {
        let mut row = vec![0.0; n_fitted];
        row.extend(r);
        rho.push(row);
    }
    options.extend(given);
    let logarithmic: Vec<bool> = options
        .iter()
        .map(|o| Uncertainty::bounds(&o.spec).0 >= 0.0 && o.value > 0.0)
        .collect();
    let sigma_w: Vec<f64> = options
        .iter()
        .zip(&logarithmic)
        .map(|(o, &log)| match o.spread {
            Spread::StandardError(s) if log => s / o.value,
            Spread::StandardError(s) => s,
            Spread::Range(..) => 0.0,
        })
        .collect();
    let covariance = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| rho[i][j] * sigma_w[i] * sigma_w[j])
                .collect()
        })
        .collect();
    Ok(Uncertainty {
        options,
        rule: BandRule::Linearised {
            covariance,
            correlation: rho,
            logarithmic,
            quantile: dof.map_or_else(normal_975, student_t_975),
            degrees_of_freedom: dof,
            form,
        },
        fitted_file,
    })
}

/// A range `[LOW, HIGH]`, `{ plus_minus = ... }` or `{ standard_error = ... }`.
fn parse_spread(value: &toml::Value, spec: &OptionSpec, central: f64) -> Result<Spread, String> {
    let shown = |x: f64| shown_option(spec, x);
    let range = |low: f64, high: f64| -> Result<Spread, String> {
        if !(low < high) {
            return Err(format!(
                "the range [{}, {}] is empty: LOW must be below HIGH",
                shown(low),
                shown(high)
            ));
        }
        if !(low <= central && central <= high) {
            return Err(format!(
                "the range [{}, {}] does not hold the central value {} of [models]",
                shown(low),
                shown(high),
                shown(central)
            ));
        }
        for x in [low, high] {
            if let Some(need) = spec.range.check(x) {
                return Err(format!(
                    "the range [{}, {}] leaves the option's range: {} {need}",
                    shown(low),
                    shown(high),
                    spec.name
                ));
            }
        }
        Ok(Spread::Range(low, high))
    };
    match value {
        toml::Value::Array(items) => {
            let [low, high] = items.as_slice() else {
                return Err(format!(
                    "a range has two values [LOW, HIGH], got {}",
                    items.len()
                ));
            };
            let convert = |v: &toml::Value, end: &str| {
                spec.convert(v)
                    .map_err(|m| format!("{end}: {m}"))
                    .and_then(|v| match v {
                        crate::friction::OptionValue::Number(x) => Ok(x),
                        other => Err(format!("{end}: {other} is not a number")),
                    })
            };
            range(convert(low, "LOW")?, convert(high, "HIGH")?)
        }
        toml::Value::Table(t) if t.len() == 1 => {
            let (k, v) = t.iter().next().unwrap_or_else(|| unreachable!());
            let x = spread_value(v, spread_kind(spec), central).map_err(|m| format!("{k}: {m}"))?;
            match k.as_str() {
                "standard_error" => Ok(Spread::StandardError(x)),
                "plus_minus" => range(central - x, central + x),
                other => Err(format!(
                    "unknown key '{other}'; expected standard_error or plus_minus"
                )),
            }
        }
        _ => Err(format!(
            "expected a range [LOW, HIGH], {{ standard_error = ... }} or {{ plus_minus = ... }} (in the option's units or \"10 %\"), got {}",
            value.type_str()
        )),
    }
}

fn identity(n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect()
}

/// A matrix of numbers (an array of arrays).
fn number_matrix(value: &toml::Value) -> Result<Vec<Vec<f64>>, String> {
    let toml::Value::Array(rows) = value else {
        return Err("expected a matrix: an array of rows of numbers".into());
    };
    rows.iter()
        .enumerate()
        .map(|(i, row)| {
            let toml::Value::Array(cells) = row else {
                return Err(format!("row {i} is not an array of numbers"));
            };
            cells
                .iter()
                .map(|c| match c {
                    toml::Value::Float(x) => Ok(*x),
                    toml::Value::Integer(k) => Ok(*k as f64),
                    other => Err(format!("row {i}: {} is not a number", other.type_str())),
                })
                .collect()
        })
        .collect()
}

/// Whether `rows` is a correlation matrix: square, finite, unit diagonal, symmetric,
/// entries within [−1, 1], and positive semi-definite (no eigenvalue below zero).
pub fn check_correlation(rows: &[Vec<f64>]) -> Result<(), String> {
    let n = rows.len();
    if rows.iter().any(|r| r.len() != n) {
        return Err(format!("not a square matrix ({n} rows of other lengths)"));
    }
    for (i, row) in rows.iter().enumerate() {
        for (j, &r) in row.iter().enumerate() {
            if !r.is_finite() {
                return Err(format!("entry ({}, {}) = {r} is not finite", i + 1, j + 1));
            }
            if i == j && (r - 1.0).abs() > CORRELATION_TOLERANCE {
                return Err(format!(
                    "diagonal entry ({}, {}) = {r}: a correlation matrix has ones on its diagonal",
                    i + 1,
                    j + 1
                ));
            }
            if r.abs() > 1.0 + CORRELATION_TOLERANCE {
                return Err(format!(
                    "entry ({}, {}) = {r} lies outside [-1, 1]",
                    i + 1,
                    j + 1
                ));
            }
            if (r - rows[j][i]).abs() > CORRELATION_TOLERANCE {
                return Err(format!(
                    "not symmetric: entry ({}, {}) = {r}, entry ({}, {}) = {}",
                    i + 1,
                    j + 1,
                    j + 1,
                    i + 1,
                    rows[j][i]
                ));
            }
        }
    }
    let matrix = nalgebra::DMatrix::from_fn(n, n, |i, j| 0.5 * (rows[i][j] + rows[j][i]));
    let smallest = matrix
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if n > 0 && smallest < -CORRELATION_TOLERANCE {
        return Err(format!(
            "not positive semi-definite (smallest eigenvalue {smallest:.3e}): no set of variables has these correlations"
        ));
    }
    Ok(())
}

/// What a fitted file gives: the options with their standard errors, their correlation
/// matrix, the fit's residual degrees of freedom and its residual form.
struct FittedBlock {
    options: Vec<UncertainOption>,
    correlation: Vec<Vec<f64>>,
    degrees_of_freedom: usize,
    form: ResidualForm,
}

#[derive(Debug, Deserialize)]
struct FittedFile {
    models: Option<Spanned<BTreeMap<Spanned<String>, Spanned<OptionTable>>>>,
    fit: Option<Spanned<FitTable>>,
}

/// The value of `key` in a table read with its spans, or an error at the table, under the
/// dotted `path`, saying what is `missing`.
fn table_entry<'t>(
    text: &str,
    table: &'t Spanned<OptionTable>,
    key: &str,
    path: &str,
    missing: &str,
) -> Result<&'t Spanned<toml::Value>, TomlError> {
    table
        .get_ref()
        .iter()
        .find(|(k, _)| k.get_ref() == key)
        .map(|(_, value)| value)
        .ok_or_else(|| error_at(text, path, table, missing))
}

#[derive(Debug, Deserialize)]
struct FitTable {
    residuals: Option<Spanned<String>>,
    degrees_of_freedom: Option<Spanned<i64>>,
    standard_errors: Option<Spanned<OptionTable>>,
    correlation_order: Option<Spanned<Vec<Spanned<String>>>>,
    correlation: Option<Spanned<OptionTable>>,
}

/// The standard errors, correlation matrix, degrees of freedom and residual form of a
/// `rubfric fit --out` file, for the model of `choice`; errors name the file's line and key
/// (the caller adds the file).
fn parse_fitted(
    text: &str,
    choice: &ModelChoice,
    entry: &ModelEntry,
    sweep: &[SweepAxis],
) -> Result<FittedBlock, TomlError> {
    let file: FittedFile = parse_toml(text)?;
    let missing = |key: &str| TomlError {
        line: 0,
        key: key.into(),
        message: "missing (is this a `rubfric fit --out` file?)".into(),
    };
    let fit = file.fit.as_ref().ok_or_else(|| missing("fit"))?;
    let f = fit.get_ref();
    let models = file.models.as_ref().ok_or_else(|| missing("models"))?;
    let fitted_model = models
        .get_ref()
        .iter()
        .find(|(k, _)| k.get_ref() == &choice.name);
    let Some((_, fitted_options)) = fitted_model else {
        let names: Vec<&str> = models
            .get_ref()
            .keys()
            .map(|k| k.get_ref().as_str())
            .collect();
        return Err(error_at(
            text,
            "models",
            models,
            format!(
                "a fit of {} , not of model '{}'",
                names.join(", "),
                choice.name
            ),
        ));
    };
    let form = match &f.residuals {
        Some(r) if r.get_ref() == "log" => ResidualForm::Log,
        Some(r) if r.get_ref() == "linear" => ResidualForm::Linear,
        Some(r) => {
            return Err(error_at(
                text,
                "fit.residuals",
                r,
                "expected \"log\" or \"linear\"",
            ))
        }
        None => return Err(missing("fit.residuals")),
    };
    let dof = f
        .degrees_of_freedom
        .as_ref()
        .ok_or_else(|| missing("fit.degrees_of_freedom"))?;
    if *dof.get_ref() < 1 {
        return Err(error_at(
            text,
            "fit.degrees_of_freedom",
            dof,
            "must be at least 1",
        ));
    }
    let errors = f
        .standard_errors
        .as_ref()
        .ok_or_else(|| missing("fit.standard_errors"))?;
    let order = f
        .correlation_order
        .as_ref()
        .ok_or_else(|| missing("fit.correlation_order"))?;
    let correlation = f
        .correlation
        .as_ref()
        .ok_or_else(|| missing("fit.correlation"))?;
    let mut options = Vec::new();
    let mut rows = Vec::new();
    for name in order.get_ref() {
        let n = name.get_ref().as_str();
        let key = format!("fit.correlation_order ('{n}')");
        let (spec, central) =
            uncertain_option(entry, choice, sweep, n).map_err(|m| error_at(text, &key, name, m))?;
        let fitted_key = format!("models.{}.{n}", choice.name);
        let fitted_value = table_entry(
            text,
            fitted_options,
            n,
            &fitted_key,
            "missing: the fitted value of a parameter with a standard error",
        )?;
        let x = match spec.convert(fitted_value.get_ref()) {
            Ok(crate::friction::OptionValue::Number(x)) => x,
            Ok(other) => {
                return Err(error_at(
                    text,
                    &fitted_key,
                    fitted_value,
                    format!("{other} is not a number"),
                ))
            }
            Err(m) => return Err(error_at(text, &fitted_key, fitted_value, m)),
        };
        if (x - central).abs() > FITTED_VALUE_TOLERANCE * x.abs().max(central.abs()) {
            return Err(error_at(
                text,
                &fitted_key,
                fitted_value,
                format!(
                    "the fitted value {} differs from the scenario's {} in [models.{}]: the standard errors and correlations describe the fitted values; take them from this file",
                    shown_option(&spec, x),
                    shown_option(&spec, central),
                    choice.name
                ),
            ));
        }
        let se = table_entry(
            text,
            errors,
            n,
            &format!("fit.standard_errors.{n}"),
            "missing: every parameter of correlation_order needs its standard error",
        )?;
        let sigma = spread_value(se.get_ref(), spread_kind(&spec), central)
            .map_err(|m| error_at(text, &format!("fit.standard_errors.{n}"), se, m))?;
        let row = table_entry(
            text,
            correlation,
            n,
            &format!("fit.correlation.{n}"),
            "missing: one row per parameter of correlation_order",
        )?;
        let row_values = number_matrix(&toml::Value::Array(vec![row.get_ref().clone()]))
            .map_err(|m| error_at(text, &format!("fit.correlation.{n}"), row, m))?;
        if row_values[0].len() != order.get_ref().len() {
            return Err(error_at(
                text,
                &format!("fit.correlation.{n}"),
                row,
                format!(
                    "{} entries for {} parameters of correlation_order",
                    row_values[0].len(),
                    order.get_ref().len()
                ),
            ));
        }
        rows.push(row_values[0].clone());
        options.push(UncertainOption {
            spec,
            value: central,
            spread: Spread::StandardError(sigma),
        });
    }
    if options.is_empty() {
        return Err(error_at(
            text,
            "fit.correlation_order",
            order,
            "no identified parameter: the fit gives no standard error",
        ));
    }
    check_correlation(&rows).map_err(|m| error_at(text, "fit.correlation", correlation, m))?;
    Ok(FittedBlock {
        options,
        correlation: rows,
        degrees_of_freedom: *dof.get_ref() as usize,
        form,
    })
}

#[cfg(test)]
#[path = "band_tests.rs"]
mod tests;
