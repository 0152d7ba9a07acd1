//! The files of calibration: the compound TOML, master-curve table and shift table of
//! `rubfric material build` ([`crate::fit::build_master_curve`]), and the `[models.NAME]`
//! / `[fit]` TOML of `rubfric fit` ([`crate::fit::fit_model`]). Text only: the caller
//! writes it (the CLI, the Python package), so every front end writes the same bytes.

use super::csv_text;
use super::dma::write_dma;
use crate::fit::VerticalShiftRule;
use crate::fit::{BuiltShift, MasterCurveBuild, ModelFit, ParameterOutcome, ResidualForm};
use crate::friction::{ModelEntry, ModelOptions, OptionValue};
use crate::material::ComplexModulus;
use crate::units::ELECTRON_VOLT;

/// A TOML basic string (quoted and escaped).
fn toml_string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// The master curve as a DMA table (`frequency_hz,storage_modulus_pa,loss_modulus_pa,
/// tan_delta`, [`write_dma`]).
pub fn master_curve_csv(build: &MasterCurveBuild) -> String {
    let moduli: Vec<ComplexModulus> = build
        .curve
        .storage
        .iter()
        .zip(&build.curve.loss)
        .map(|(&s, &l)| ComplexModulus::new(s, l))
        .collect();
    write_dma(&build.curve.omega, &moduli)
}

/// The measured shifts as the table a free shift reads (`temperature [K],log10_aT`).
pub fn shift_table_csv(build: &MasterCurveBuild) -> String {
    let rows = build
        .shifts
        .temperatures
        .iter()
        .zip(&build.log10_shift_factor)
        .map(|(t, a)| vec![format!("{t}"), format!("{a}")]);
    csv_text(
        std::iter::once(vec!["temperature [K]".to_string(), "log10_aT".to_string()]).chain(rows),
    )
}

/// The compound TOML of a built master curve: `name`, a description naming the sweeps'
/// file `source`, `poisson_ratio`, the master-curve table `master_file` and the shift
/// (the fitted law with its standard errors in a comment, or the table `shift_file` for
/// a free shift), both file names relative to the TOML.
pub fn compound_toml(
    build: &MasterCurveBuild,
    name: &str,
    source: &str,
    poisson_ratio: f64,
    master_file: &str,
    shift_file: &str,
) -> String {
    let temperatures = &build.shifts.temperatures;
    let shift_toml = match &build.law {
        BuiltShift::Wlf(f) => format!(
            "wlf = {{ c1 = {}, c2 = \"{} K\" }}\n# standard errors: c1 ± {:.3e}, c2 ± {:.3e} K (correlation {:.3}); reduced chi-square {:.3}\n",
            f.wlf.c1, f.wlf.c2, f.c1_standard_error, f.c2_standard_error, f.correlation, f.reduced_chi_square
        ),
        BuiltShift::Arrhenius(f) => {
            let (e, s) = (f.arrhenius.activation_energy, f.activation_energy_standard_error);
            format!(
                "arrhenius = {{ activation_energy = \"{e} J\" }}\n# {:.6} ± {:.3e} eV; reduced chi-square {:.3}\n",
                e / ELECTRON_VOLT, s / ELECTRON_VOLT, f.reduced_chi_square
            )
        }
        BuiltShift::Free => format!("table = {}\n", toml_string(shift_file)),
    };
    let description = format!(
        "master curve built by rubfric material build from {} ({} temperatures, {:.2} C to {:.2} C; time-temperature superposition)",
        source,
        temperatures.len(),
        temperatures[0] - crate::units::ZERO_CELSIUS,
        temperatures[temperatures.len() - 1] - crate::units::ZERO_CELSIUS,
    );
    format!(
        "# Written by `rubfric material build`.\nname = {}\ndescription = {}\npoisson_ratio = {}\n\n[modulus]\nreference_temperature = \"{} K\"\ntable = {}\n\n[shift]\n{}vertical = \"{}\"\n",
        toml_string(name),
        toml_string(&description),
        poisson_ratio,
        build.options.reference_temperature,
        toml_string(master_file),
        shift_toml,
        match build.options.vertical {
            VerticalShiftRule::None => "none",
            VerticalShiftRule::Density => "entropic",
        }
    )
}

/// The `rubfric fit --out` file: `[models.NAME]` with the fitted and the `fixed` options
/// (a scenario takes the table as it is; each quantity a string in its SI unit), then
/// `[fit]`: the data's name, standard errors, correlations, chi-square and the parameters
/// the data do not determine (left out of the model's table).
pub fn fitted_toml(
    entry: &ModelEntry,
    fixed: &ModelOptions,
    fit: &ModelFit,
    data_name: &str,
) -> String {
    let spec = |name: &str| entry.option(name);
    let value = |name: &str, x: f64| match spec(name) {
        Some(s) => s.to_toml(&OptionValue::Number(x)),
        None => toml::Value::Float(x),
    };
    let mut model = toml::Table::new();
    for (name, v) in fixed.iter() {
        if let Some(s) = spec(name) {
            model.insert(name.to_string(), s.to_toml(v));
        }
    }
    let mut errors = toml::Table::new();
    let mut not_identifiable = toml::Table::new();
    for (name, outcome) in fit.names.iter().zip(&fit.outcomes) {
        match outcome {
            ParameterOutcome::Estimated {
                value: x,
                standard_error,
                ..
            } => {
                model.insert(name.clone(), value(name, *x));
                errors.insert(name.clone(), value(name, *standard_error));
            }
            ParameterOutcome::NotIdentifiable { reason } => {
                not_identifiable.insert(name.clone(), toml::Value::String(reason.clone()));
            }
        }
    }
    let mut correlation = toml::Table::new();
    for (i, name) in fit.names.iter().enumerate() {
        if fit.correlation[i][i].is_some() {
            let row: Vec<toml::Value> = fit.correlation[i]
                .iter()
                .filter_map(|c| c.map(toml::Value::Float))
                .collect();
            correlation.insert(name.clone(), toml::Value::Array(row));
        }
    }
    let identified: Vec<toml::Value> = fit
        .names
        .iter()
        .zip(&fit.outcomes)
        .filter(|(_, o)| matches!(o, ParameterOutcome::Estimated { .. }))
        .map(|(n, _)| toml::Value::String(n.clone()))
        .collect();
    let mut table = toml::Table::new();
    table.insert("data".into(), toml::Value::String(data_name.to_string()));
    table.insert(
        "points".into(),
        toml::Value::Integer(fit.residuals.len() as i64),
    );
    table.insert(
        "residuals".into(),
        toml::Value::String(match fit.form {
            ResidualForm::Log => "log".into(),
            ResidualForm::Linear => "linear".into(),
        }),
    );
    table.insert(
        "parameters".into(),
        toml::Value::Array(
            fit.names
                .iter()
                .map(|n| toml::Value::String(n.clone()))
                .collect(),
        ),
    );
    table.insert("chi_square".into(), toml::Value::Float(fit.chi_square));
    table.insert(
        "degrees_of_freedom".into(),
        toml::Value::Integer(fit.degrees_of_freedom as i64),
    );
    table.insert(
        "reduced_chi_square".into(),
        toml::Value::Float(fit.reduced_chi_square),
    );
    table.insert("rms_residual".into(), toml::Value::Float(fit.rms_residual));
    table.insert("standard_errors".into(), toml::Value::Table(errors));
    table.insert("correlation_order".into(), toml::Value::Array(identified));
    table.insert("correlation".into(), toml::Value::Table(correlation));
    if !not_identifiable.is_empty() {
        table.insert(
            "not_identifiable".into(),
            toml::Value::Table(not_identifiable),
        );
    }
    // the model's table first (TOML writes the keys of one table in name order)
    let mut models = toml::Table::new();
    models.insert(entry.name.to_string(), toml::Value::Table(model));
    let mut model_doc = toml::Table::new();
    model_doc.insert("models".into(), toml::Value::Table(models));
    let mut fit_doc = toml::Table::new();
    fit_doc.insert("fit".into(), toml::Value::Table(table));
    format!(
        "# Written by `rubfric fit`: [models.{}] holds the fitted and the fixed options (a\n# scenario takes the table as it is); [fit] the fit: standard errors (linearised,\n# scaled by the reduced chi-square) and the correlation matrix in the order of\n# correlation_order.\n{}\n{}",
        entry.name,
        toml::to_string(&model_doc).unwrap_or_default(),
        toml::to_string(&fit_doc).unwrap_or_default()
    )
}
