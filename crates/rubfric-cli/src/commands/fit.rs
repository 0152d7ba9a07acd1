//! `rubfric fit`: the free parameters of a model calibrated to measured friction.
//!
//! The model, compound, surface and fixed options are stated as for `rubfric friction`
//! (the same flags, the same one-model scenario and its validation); the measured points
//! come from a table (`rubfric::io::friction_data`), the fit from
//! `rubfric::fit::model_fit`. Writes `--out` (a `[models.NAME]` table with the fitted
//! and fixed options, a scenario can take it as it is, and a `[fit]` table with the
//! standard errors, correlations and chi-square), and `--plot` (the data, the fitted
//! curves and their 95 % confidence band).

use super::friction::{flag_error, scenario_text, ModelOptionFlags};
use super::run::plots::{render_fit, FitPanel};
use crate::error::{fail, CliError, CliResult, Context};
use crate::output::{json_number, write_atomic};
use clap::{Args, ValueEnum};
use rubfric::fit::{
    self, fit_model, BoundValue, Condition, FitArgumentError, FitError, FreeParameter,
    FrictionObservation, ModelFit, ModelFitProblem, ParameterOutcome, ResidualForm, StatedBound,
};
use rubfric::friction::{Catalog, Conditions, ModelEntry, OptionKind};
use rubfric::io::calibrated::fitted_toml;
use rubfric::io::friction_data::{read_friction_data, FrictionData};
use rubfric::numerics::grid::logspace;
use rubfric::scenario::{parse_scenario, ImageFormat};
use rubfric::surface::resolve_surface;
use rubfric::units::{self, Kind, ZERO_CELSIUS};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct FitArgs {
    /// Friction model (see `rubfric friction --list-models`).
    #[arg(long)]
    pub model: String,
    /// Compound TOML file or builtin:NAME.
    #[arg(long)]
    pub compound: String,
    /// Surface: builtin:NAME, a PSD CSV, a surface TOML or a topography file.
    #[arg(long)]
    pub surface: String,
    /// Measured friction: CSV with velocity, mu and optionally temperature, pressure and
    /// standstill-time columns, units in the header (velocity_m_per_s,temperature_k,
    /// pressure_pa,mu).
    #[arg(long)]
    pub data: PathBuf,
    /// The options to calibrate, comma separated (their start values by --option).
    #[arg(long)]
    pub parameters: String,
    /// Bounds of a parameter, KEY=LOW:HIGH with units where it has them (repeatable),
    /// e.g. "q1=1e4 1/m:1e6 1/m".
    #[arg(long = "bounds", value_name = "KEY=LOW:HIGH")]
    pub bounds: Vec<String>,
    /// Temperature of every point, for a table without a temperature column.
    #[arg(long, short = 't', allow_hyphen_values = true)]
    pub temperature: Option<String>,
    /// Nominal pressure of every point, for a table without a pressure column.
    #[arg(long)]
    pub pressure: Option<String>,
    /// Residuals: log (ln mu, errors proportional to mu) or linear.
    #[arg(long, value_enum, default_value_t = ResidualArg::Log)]
    pub residuals: ResidualArg,
    #[command(flatten)]
    pub model_options: ModelOptionFlags,
    /// Write the fitted options ([models.NAME]) and the fit's statistics ([fit]) as TOML.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw the data, the fitted curves and their 95 % confidence band (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
    /// Print the result as JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ResidualArg {
    /// ln mu_model - ln mu_measured.
    Log,
    /// mu_model - mu_measured.
    Linear,
}

/// The parameters to fit: names, start values (from the options, which keep the fixed
/// ones) and the `--bounds` (`KEY=LOW:HIGH`).
fn free_parameters(
    args: &FitArgs,
    entry: &ModelEntry,
    options: &mut rubfric::friction::ModelOptions,
) -> CliResult<Vec<FreeParameter>> {
    let mut bounds = Vec::with_capacity(args.bounds.len());
    for b in &args.bounds {
        let (key, range) = b
            .split_once('=')
            .ok_or_else(|| CliError(format!("--bounds: expected KEY=LOW:HIGH, got '{b}'")))?;
        let (low, high) = range.split_once(':').ok_or_else(|| {
            CliError(format!(
                "--bounds {}: expected LOW:HIGH, got '{range}'",
                key.trim()
            ))
        })?;
        bounds.push(StatedBound {
            key,
            low: BoundValue::Text(low),
            high: BoundValue::Text(high),
        });
    }
    let names: Vec<&str> = args.parameters.split(',').collect();
    fit::free_parameters(entry, &names, options, &bounds).map_err(|e| {
        CliError(match (&e, e.bound_key()) {
            (FitArgumentError::EmptyName, _) => {
                format!("--parameters: empty item in '{}'", args.parameters)
            }
            (FitArgumentError::MissingStart { name, unit }, _) => format!(
                "--parameters: give the start value of {name} with --option {name}=VALUE{}",
                unit.map(|u| format!(" (with a unit, e.g. {u})"))
                    .unwrap_or_default()
            ),
            (_, Some(key)) => format!("--bounds {key}: {e}"),
            _ => format!("--parameters: {e}"),
        })
    })
}

/// The measured points with every condition filled in (the table's or the flags').
fn observations(
    args: &FitArgs,
    data_name: &str,
    table: &FrictionData,
) -> CliResult<Vec<FrictionObservation>> {
    let flag = |what: Condition| match what {
        Condition::Temperature => "--temperature",
        Condition::Pressure => "--pressure",
    };
    let given = |what: Condition, text: &Option<String>, kind: Kind| {
        text.as_deref()
            .map(|t| units::parse(t, kind).context(flag(what)))
            .transpose()
    };
    let temperature = given(Condition::Temperature, &args.temperature, Kind::Temperature)?;
    let pressure = given(Condition::Pressure, &args.pressure, Kind::Pressure)?;
    fit::observations(table, temperature, pressure).map_err(|e| {
        CliError(match e {
            FitArgumentError::ConditionTwice(what) => {
                format!(
                    "{}: {data_name} has a {what} column; give one or the other",
                    flag(what)
                )
            }
            FitArgumentError::ConditionMissing(what) => format!(
                "{data_name}: the table has no {what} column; add one or give {}",
                flag(what)
            ),
            other => format!("{data_name}: {other}"),
        })
    })
}

pub fn run(args: FitArgs) -> CliResult<()> {
    let catalog = Catalog::product();
    let entry = catalog.get(&args.model).context("--model")?;
    let data_name = args.data.display().to_string();
    for path in [&args.out, &args.plot].into_iter().flatten() {
        if !args.force && path.exists() {
            return fail(format!(
                "{}: exists; use --force to replace it",
                path.display()
            ));
        }
    }
    let plot_format = match &args.plot {
        Some(p) => Some(match p.extension().and_then(|e| e.to_str()) {
            Some("svg") => ImageFormat::Svg,
            Some("png") => ImageFormat::Png,
            _ => {
                return fail(format!(
                    "--plot {}: the name must end in .svg or .png",
                    p.display()
                ))
            }
        }),
        None => None,
    };
    let bytes = std::fs::read(&args.data).context(&data_name)?;
    let table = read_friction_data(&bytes).context(&data_name)?;
    let data = observations(&args, &data_name, &table)?;

    // The model, compound and surface as `rubfric friction` states them; the scenario's
    // conditions are not used (the fit evaluates the measured points), one plain point
    // stands in for them.
    let mut conditions = toml::Table::new();
    for (key, value) in [
        ("velocities", "1 m/s"),
        ("temperatures", "20 C"),
        ("pressures", "0.1 MPa"),
    ] {
        conditions.insert(key.into(), toml::Value::String(value.into()));
    }
    let text = scenario_text(
        entry,
        &args.compound,
        &args.surface,
        &args.model_options,
        conditions,
    )?;
    let flag_error = |e| flag_error(&args.model_options, |_| None, e);
    let scenario = parse_scenario(&text, Path::new(""), &catalog).map_err(flag_error)?;
    let compound = scenario.load_compound().map_err(flag_error)?;
    super::material::warn_about(compound.name(), &compound);
    let surface = resolve_surface(&scenario.surface).context("--surface")?;
    let mut fixed = scenario.models[0].options.clone();
    let parameters = free_parameters(&args, entry, &mut fixed)?;
    let problem = ModelFitProblem {
        entry,
        fixed: &fixed,
        compound: &compound,
        surface: &surface,
        data: &data,
        parameters: &parameters,
        residuals: match args.residuals {
            ResidualArg::Log => ResidualForm::Log,
            ResidualArg::Linear => ResidualForm::Linear,
        },
    };
    let at_line = |e: FitError| match e {
        FitError::ModelFailure {
            point: Some(k),
            message,
        } => CliError(format!(
            "{data_name}: line {}: {message}",
            table.points[k].line
        )),
        FitError::BadParameter(m) => CliError(format!("--parameters: {m}")),
        other => CliError(format!("{data_name}: {other}")),
    };
    let fit = fit_model(&problem).map_err(at_line)?;

    if let Some(out) = &args.out {
        let text = fitted_toml(entry, &fixed, &fit, &data_name);
        write_atomic(out, text.as_bytes())?;
    }
    if let (Some(path), Some(format)) = (&args.plot, plot_format) {
        let panels = plot_panels(&problem, &fit).map_err(at_line)?;
        let title = format!(
            "{} fitted to {} ({})",
            entry.name,
            args.data
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            fit.names.join(", ")
        );
        let bytes = render_fit(&title, &panels, format).map_err(CliError)?;
        write_atomic(path, &bytes)?;
    }
    if args.json {
        println!("{}", fit_json(entry, &fit));
    } else {
        print_summary(&args, entry, &fit, &data_name);
    }
    Ok(())
}

/// One panel per temperature, pressure and standstill time of the data: the points, and
/// the fitted curve with its band on 60 velocities over the measured span.
fn plot_panels(problem: &ModelFitProblem<'_>, fit: &ModelFit) -> Result<Vec<FitPanel>, FitError> {
    let mut panels: Vec<FitPanel> = Vec::new();
    let mut keys: Vec<Conditions> = Vec::new();
    for d in problem.data {
        let c = d.conditions;
        let index = match keys.iter().position(|k| {
            k.temperature == c.temperature
                && k.pressure == c.pressure
                && k.standstill_time == c.standstill_time
        }) {
            Some(i) => i,
            None => {
                keys.push(c);
                panels.push(FitPanel {
                    label: panel_label(&c),
                    data: Vec::new(),
                    curve: Vec::new(),
                });
                keys.len() - 1
            }
        };
        panels[index].data.push((c.velocity, d.mu));
    }
    for (panel, key) in panels.iter_mut().zip(&keys) {
        let positive = panel.data.iter().map(|p| p.0).filter(|v| *v > 0.0);
        let (lo, hi) = positive.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        if !(lo < hi) {
            continue;
        }
        let velocities = logspace(lo, hi, 60);
        let conditions: Vec<Conditions> = velocities
            .iter()
            .map(|&v| Conditions {
                velocity: v,
                ..*key
            })
            .collect();
        let band = fit.prediction_band(problem, &conditions)?;
        panel.curve = velocities
            .iter()
            .zip(band)
            .map(|(&v, (mu, low, high))| (v, mu, low, high))
            .collect();
    }
    Ok(panels)
}

fn panel_label(c: &Conditions) -> String {
    let mut label = format!(
        "{:.1} °C, {}",
        c.temperature - ZERO_CELSIUS,
        super::run::plots::pressure_label(c.pressure)
    );
    if let Some(t) = c.standstill_time {
        label.push_str(&format!(", {t} s"));
    }
    label
}

fn fit_json(entry: &ModelEntry, fit: &ModelFit) -> serde_json::Value {
    let parameters: Vec<serde_json::Value> = fit
        .names
        .iter()
        .zip(&fit.outcomes)
        .map(|(name, outcome)| {
            let unit = match entry.option(name).map(|s| s.kind) {
                Some(OptionKind::Quantity(kind)) => kind.si_unit(),
                _ => "",
            };
            match outcome {
                ParameterOutcome::Estimated {
                    value,
                    standard_error,
                    at_bound,
                } => serde_json::json!({
                    "name": name, "unit": unit, "value": json_number(*value),
                    "standard_error": json_number(*standard_error), "at_bound": at_bound,
                }),
                ParameterOutcome::NotIdentifiable { reason } => serde_json::json!({
                    "name": name, "unit": unit, "not_identifiable": reason,
                }),
            }
        })
        .collect();
    let correlation: Vec<Vec<serde_json::Value>> = fit
        .correlation
        .iter()
        .map(|row| {
            row.iter()
                .map(|c| c.map_or(serde_json::Value::Null, json_number))
                .collect()
        })
        .collect();
    serde_json::json!({
        "model": entry.name,
        "parameters": parameters,
        "correlation": correlation,
        "chi_square": json_number(fit.chi_square),
        "degrees_of_freedom": fit.degrees_of_freedom,
        "reduced_chi_square": json_number(fit.reduced_chi_square),
        "rms_residual": json_number(fit.rms_residual),
        "residuals": fit.residuals.iter().map(|&r| json_number(r)).collect::<Vec<_>>(),
        "fitted_mu": fit.fitted_mu.iter().map(|&m| json_number(m)).collect::<Vec<_>>(),
        "evaluations": fit.evaluations,
    })
}

fn print_summary(args: &FitArgs, entry: &ModelEntry, fit: &ModelFit, data_name: &str) {
    println!("model        {}", entry.name);
    println!(
        "data         {} ({} points, {} residuals)",
        data_name,
        fit.residuals.len(),
        match fit.form {
            ResidualForm::Log => "log",
            ResidualForm::Linear => "linear",
        }
    );
    println!(
        "fit          chi-square {:.4e}, reduced {:.4e} ({} degrees of freedom), rms residual {:.4e}; {} model evaluations",
        fit.chi_square, fit.reduced_chi_square, fit.degrees_of_freedom, fit.rms_residual, fit.evaluations
    );
    println!();
    println!(
        "{:>28} {:>16} {:>14} {:>10}",
        "parameter", "value", "std_error", "rel_error"
    );
    for (name, outcome) in fit.names.iter().zip(&fit.outcomes) {
        let unit = match entry.option(name).map(|s| s.kind) {
            Some(OptionKind::Quantity(kind)) => kind.si_unit(),
            _ => "",
        };
        match outcome {
            ParameterOutcome::Estimated {
                value,
                standard_error,
                at_bound,
            } => println!(
                "{name:>28} {value:>16.6e} {standard_error:>14.3e} {:>9.2}% {unit}{}",
                100.0 * standard_error / value.abs(),
                if *at_bound { "  (at a bound)" } else { "" }
            ),
            ParameterOutcome::NotIdentifiable { reason } => {
                println!(
                    "{name:>28} {:>16} {:>14} {:>10} {reason}",
                    "not identifiable", "", ""
                )
            }
        }
    }
    let identified: Vec<usize> = (0..fit.names.len())
        .filter(|&i| fit.correlation[i][i].is_some())
        .collect();
    if identified.len() > 1 {
        println!("\ncorrelation");
        for &i in &identified {
            let row: String = identified
                .iter()
                .map(|&j| format!("{:>9.4}", fit.correlation[i][j].unwrap_or(f64::NAN)))
                .collect();
            println!("{:>28} {row}", fit.names[i]);
        }
    }
    if !fit.all_identified() {
        eprintln!(
            "warning: the data do not determine every parameter; those marked are left out of --out"
        );
    }
    if let Some(out) = &args.out {
        println!("\nfitted options written to {}", out.display());
    }
    if let Some(plot) = &args.plot {
        println!("plot written to {}", plot.display());
    }
}
