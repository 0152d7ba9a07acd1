//! The catalog entry of the Klüppel-Heinrich model: its options and how they become
//! [`KluppelOptions`] and the roughness descriptors.

use super::model::{KluppelHeinrichModel, KluppelOptions};
use crate::contact::kluppel::KluppelRoughness;
use crate::friction::catalog::ModelEntry;
use crate::friction::options::{OptionSpec, Range};
use crate::friction::FrictionError;
use crate::units::Kind;

/// Options of `kluppel-heinrich` (see [`KluppelOptions`] for their meaning and defaults).
const KLUPPEL_OPTIONS: &[OptionSpec] = &[
    OptionSpec::number(
        "b",
        "ratio <delta>/<z_p> of the excited layer to the penetration depth (default 50, the paper's Fig. 6b)",
    ),
    OptionSpec::number(
        "affine_factor",
        "affine scaling factor s >= 1 of the summit heights, sigma_s = sigma/s (default 1.1, the paper's Figs. 5-9)",
    ),
    OptionSpec::number(
        "max_height",
        "z_max - <z> of the profile in units of its rms height (Eq. 7; default 3)",
    ),
    OptionSpec::quantity(
        "lambda_min",
        Kind::Length,
        "fixed lambda_min instead of the law (sensitivity studies)",
    ),
    OptionSpec::number(
        "micro_fractal_dimension",
        "fractal dimension of a second (micro-texture) regime below crossover_length",
    )
    .within(Range::Open(2.0, 3.0)),
    OptionSpec::quantity(
        "crossover_length",
        Kind::Length,
        "crossover between the macro and micro regimes (with micro_fractal_dimension)",
    ),
    OptionSpec::choice(
        "adhesion",
        &["none", "kluppel"],
        "adhesive term from the compound's [adhesion.kluppel] (default: kluppel if the compound has it)",
    ),
];

/// The catalog entry of `kluppel-heinrich`.
pub fn entry() -> ModelEntry {
    ModelEntry {
        name: "kluppel-heinrich",
        summary: "Kluppel-Heinrich hysteresis friction on self-affine tracks (HDC descriptors) with real contact area and adhesion",
        requires: &[
            "compound: viscoelastic master curve and its shift; [adhesion.kluppel] for the adhesive term",
            "surface: Klueppel's descriptors kluppel = { fractal_dimension, xi_perp, xi_par }, or a spectrum they are fitted to",
        ],
        contributions: &["hysteresis", "adhesion"],
        diagnostics: super::model::DIAGNOSTICS,
        static_friction: false,
        options: KLUPPEL_OPTIONS,
        example: r#"
compound = "builtin:sbr_tread"
[surface]
kluppel = { fractal_dimension = 2.14, xi_perp = "0.81 mm", xi_par = "3.87 mm" }
[models.kluppel-heinrich]
"#,
        builder: None,
        build: |o, compound, surface| {
            let bad = |name: &str, value: f64, reason: &str| FrictionError::BadParameter {
                name: name.into(),
                value,
                reason: reason.into(),
            };
            let contact = |e: crate::contact::ContactError| match e {
                crate::contact::ContactError::BadParameter {
                    name,
                    value,
                    reason,
                } => bad(name, value, reason),
                other => FrictionError::MissingInput(other.to_string()),
            };
            let descriptors = match (&surface.kluppel, &surface.psd) {
                (Some(k), _) => *k,
                (None, Some(psd)) => crate::surface::kluppel::descriptors_from_psd(psd.as_ref())
                    .map_err(|e| {
                        FrictionError::MissingInput(format!(
                            "Klueppel descriptors could not be fitted to the surface's \
                             spectrum ({e}); give kluppel = {{ fractal_dimension, xi_perp, xi_par }}"
                        ))
                    })?,
                // no descriptors and no spectrum: the error says what to add
                (None, None) => *surface.require_kluppel()?,
            };
            let mut roughness =
                KluppelRoughness::from_descriptors(&descriptors).map_err(contact)?;
            match (o.number("micro_fractal_dimension"), o.number("crossover_length")) {
                (Some(dm), Some(lc)) => {
                    roughness = roughness.with_micro_regime(dm, lc).map_err(contact)?
                }
                (None, None) => {}
                (Some(dm), None) => {
                    return Err(bad(
                        "micro_fractal_dimension",
                        dm,
                        "needs crossover_length as well",
                    ))
                }
                (None, Some(lc)) => {
                    return Err(bad(
                        "crossover_length",
                        lc,
                        "needs micro_fractal_dimension as well",
                    ))
                }
            }
            let defaults = KluppelOptions::default();
            let adhesion = match o.text("adhesion") {
                Some("kluppel") => true,
                Some(_) => false,
                None => compound.adhesion().kluppel.is_some(),
            };
            let options = KluppelOptions {
                penetration_factor: o.number("b").unwrap_or(defaults.penetration_factor),
                affine_factor: o.number("affine_factor").unwrap_or(defaults.affine_factor),
                max_height: o.number("max_height").unwrap_or(defaults.max_height),
                fixed_lambda_min: o.number("lambda_min"),
                adhesion,
                ..defaults
            };
            Ok(Box::new(KluppelHeinrichModel::new(
                compound.clone(),
                roughness,
                options,
            )?))
        },
    }
}
