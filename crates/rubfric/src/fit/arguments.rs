//! A model fit as a user states it, turned into a [`super::ModelFitProblem`]'s parts:
//! the names of the options to calibrate, their start values among the model's options,
//! their bounds as text with units or as numbers, and the temperature or pressure of every
//! measured point where the table has no such column. `rubfric fit` and the Python
//! `rubfric.fit` both state a fit this way; each prefixes the errors with the name its
//! user typed (`--bounds q1`, `bounds[q1]`).

use super::model_fit::{FreeParameter, FrictionObservation};
use crate::friction::{Conditions, ModelEntry, ModelOptions, OptionKind, OptionSpec, OptionValue};
use crate::io::friction_data::FrictionData;
use crate::units;
use std::fmt;
use thiserror::Error;

/// One end of a bound as given: text (a number, with its unit where the option has one)
/// or a number in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BoundValue<'a> {
    /// `"1e4 1/m"`, `"0.5"`.
    Text(&'a str),
    /// A number in SI.
    Number(f64),
}

impl fmt::Display for BoundValue<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BoundValue::Text(t) => f.write_str(t.trim()),
            BoundValue::Number(x) => f.write_str(&units::shown(x)),
        }
    }
}

/// The bounds of one parameter as given: `key` between `low` and `high`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StatedBound<'a> {
    /// The parameter's name.
    pub key: &'a str,
    /// Lower end.
    pub low: BoundValue<'a>,
    /// Upper end.
    pub high: BoundValue<'a>,
}

/// A condition a measured point needs: its temperature or its pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Condition {
    /// The temperature.
    Temperature,
    /// The nominal pressure.
    Pressure,
}

impl fmt::Display for Condition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Condition::Temperature => "temperature",
            Condition::Pressure => "pressure",
        })
    }
}

/// Why a stated fit cannot be turned into a problem. Each names the parameter or the
/// condition it concerns ([`Self::key`]); the caller prefixes the name its user gave it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitArgumentError {
    /// No parameter is named.
    #[error("name at least one option to fit")]
    NoParameters,
    /// An empty name in the list of parameters.
    #[error("an empty name among the parameters")]
    EmptyName,
    /// A number option to fit has no start value among the options.
    #[error("give the start value of {name} as the option {name}=VALUE{}", unit_hint(*unit))]
    MissingStart {
        /// The parameter.
        name: String,
        /// Its SI unit, where it has one.
        unit: Option<&'static str>,
    },
    /// Bounds of an option that is not among the parameters.
    #[error("'{key}' is not among the parameters ({parameters})")]
    BoundsNotFitted {
        /// The option the bounds are for.
        key: String,
        /// The parameters, comma separated.
        parameters: String,
    },
    /// Bounds of a parameter the model does not have.
    #[error("model '{model}' has no option '{key}'")]
    BoundsUnknownOption {
        /// The parameter.
        key: String,
        /// The model.
        model: &'static str,
    },
    /// An end of the bounds is not a value of the option.
    #[error("{message}")]
    BoundValue {
        /// The parameter.
        key: String,
        /// Why the value is refused.
        message: String,
    },
    /// The low end is not below the high end.
    #[error("the bounds are inverted: low {low} is not below high {high}")]
    BoundsInverted {
        /// The parameter.
        key: String,
        /// The low end as given.
        low: String,
        /// The high end as given.
        high: String,
    },
    /// The table has a column for the condition and a value for every point is given too.
    #[error("the table has a {0} column; give one or the other")]
    ConditionTwice(Condition),
    /// The table has no column for the condition and no value for every point is given.
    #[error("the table has no {0} column; add one or give the {0} of every point")]
    ConditionMissing(Condition),
}

fn unit_hint(unit: Option<&str>) -> String {
    unit.map(|u| format!(" (with a unit, e.g. {u})"))
        .unwrap_or_default()
}

impl FitArgumentError {
    /// The parameter whose bounds are refused, for the errors about bounds.
    pub fn bound_key(&self) -> Option<&str> {
        match self {
            FitArgumentError::BoundsNotFitted { key, .. }
            | FitArgumentError::BoundsUnknownOption { key, .. }
            | FitArgumentError::BoundValue { key, .. }
            | FitArgumentError::BoundsInverted { key, .. } => Some(key),
            _ => None,
        }
    }
}

/// The option `spec`'s value in SI of one end of a bound. A bound may lie outside the
/// option's range (the fit cuts it to the range), so only the kind is checked here.
fn bound_number(spec: &OptionSpec, value: BoundValue<'_>) -> Result<f64, String> {
    match (spec.kind, value) {
        (OptionKind::Number | OptionKind::Quantity(_), BoundValue::Number(x)) => Ok(x),
        (OptionKind::Quantity(kind), BoundValue::Text(t)) => {
            units::parse(t, kind).map_err(|e| e.to_string())
        }
        (OptionKind::Number, BoundValue::Text(t)) => t
            .trim()
            .parse::<f64>()
            .map_err(|_| format!("'{}' is not a number", t.trim())),
        _ => Err(format!(
            "option '{}' is not a number, so it has no bounds",
            spec.name
        )),
    }
}

/// The parameters to fit: one per name of `names`, in that order, started at its value
/// among `options` and bounded by `bounds` (the option's own range applies besides);
/// removes them from `options`, which then hold the fixed options.
///
/// A name the model does not have, or an option that is not a number, is passed on with
/// a NaN start: [`super::fit_model`] refuses it naming the option and the model's options.
pub fn free_parameters(
    entry: &ModelEntry,
    names: &[&str],
    options: &mut ModelOptions,
    bounds: &[StatedBound<'_>],
) -> Result<Vec<FreeParameter>, FitArgumentError> {
    if names.is_empty() {
        return Err(FitArgumentError::NoParameters);
    }
    let mut parameters = Vec::with_capacity(names.len());
    for &name in names {
        let name = name.trim();
        if name.is_empty() {
            return Err(FitArgumentError::EmptyName);
        }
        let start = match (entry.option(name), options.get(name)) {
            (_, Some(OptionValue::Number(x))) => *x,
            (Some(spec), None) => match spec.kind {
                OptionKind::Number | OptionKind::Quantity(_) => {
                    return Err(FitArgumentError::MissingStart {
                        name: name.to_string(),
                        unit: match spec.kind {
                            OptionKind::Quantity(kind) if !kind.si_unit().is_empty() => {
                                Some(kind.si_unit())
                            }
                            _ => None,
                        },
                    })
                }
                _ => f64::NAN,
            },
            _ => f64::NAN,
        };
        parameters.push(FreeParameter::new(name, start));
    }
    for b in bounds {
        let key = b.key.trim();
        let Some(p) = parameters.iter_mut().find(|p| p.name == key) else {
            return Err(FitArgumentError::BoundsNotFitted {
                key: key.to_string(),
                parameters: names
                    .iter()
                    .map(|n| n.trim())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        };
        let spec = entry
            .option(key)
            .ok_or_else(|| FitArgumentError::BoundsUnknownOption {
                key: key.to_string(),
                model: entry.name,
            })?;
        let end = |v| {
            bound_number(spec, v).map_err(|message| FitArgumentError::BoundValue {
                key: key.to_string(),
                message,
            })
        };
        let (lo, hi) = (end(b.low)?, end(b.high)?);
        if !(lo < hi) {
            return Err(FitArgumentError::BoundsInverted {
                key: key.to_string(),
                low: b.low.to_string(),
                high: b.high.to_string(),
            });
        }
        *p = p.clone().within(lo, hi);
    }
    for p in &parameters {
        options.remove(&p.name);
    }
    Ok(parameters)
}

/// The measured points of `table` with every condition filled in: a point's temperature
/// and pressure from the table's columns, or `temperature` / `pressure` (SI) for a table
/// without that column (exactly one of the two).
pub fn observations(
    table: &FrictionData,
    temperature: Option<f64>,
    pressure: Option<f64>,
) -> Result<Vec<FrictionObservation>, FitArgumentError> {
    let fallback = |given: Option<f64>, has_column: bool, what: Condition| match (given, has_column)
    {
        (Some(_), true) => Err(FitArgumentError::ConditionTwice(what)),
        (None, false) => Err(FitArgumentError::ConditionMissing(what)),
        (given, _) => Ok(given),
    };
    let temperature = fallback(temperature, table.has_temperature, Condition::Temperature)?;
    let pressure = fallback(pressure, table.has_pressure, Condition::Pressure)?;
    Ok(table
        .points
        .iter()
        .map(|p| FrictionObservation {
            conditions: Conditions {
                velocity: p.velocity,
                // a table with the column has a value on every row (the reader's rule)
                temperature: p.temperature.or(temperature).unwrap_or(f64::NAN),
                pressure: p.pressure.or(pressure).unwrap_or(f64::NAN),
                standstill_time: p.standstill_time,
            },
            mu: p.mu,
        })
        .collect())
}

#[cfg(test)]
#[path = "arguments_tests.rs"]
mod tests;
