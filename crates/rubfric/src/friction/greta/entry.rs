//! The catalog entry of GrETA: its options and how they become [`GretaOptions`] and the
//! road levels.

use super::field::{Neighbours, StressMeasure};
use super::model::{
    AdhesionWavelength, Amplitude, GretaModel, GretaOptions, Integration, MAX_LEVELS,
};
use crate::friction::catalog::ModelEntry;
use crate::friction::options::{ModelOptions, OptionSpec, Range};
use crate::friction::FrictionError;
use crate::material::Compound;
use crate::surface::greta::greta_descriptors;
use crate::surface::input::Surface;
use crate::units::Kind;

/// Options of `greta` (see [`GretaOptions`] for their meaning and defaults).
const GRETA_OPTIONS: &[OptionSpec] = &[
    OptionSpec::choice(
        "amplitude",
        &["harmonic", "fundamental"],
        "harmonics of the convected stress that dissipate (default harmonic; fundamental = seed Eq. 15 literally)",
    ),
    OptionSpec::choice(
        "stress",
        &["components", "deviatoric"],
        "stress measure: normal components with eps = sigma/E (default) or the deviatoric stress",
    ),
    OptionSpec::choice(
        "neighbours",
        &["single", "five", "nine"],
        "indenters loading the elementary volume (default five, the seed's)",
    ),
    OptionSpec::number(
        "depth_factor",
        "k_z of the volume depth t_i = min(t, k_z lambda_i) (default 1)",
    )
    .within(Range::Closed(0.05, 10.0)),
    OptionSpec::quantity("tread_thickness", Kind::Length, "tread thickness t (default 8 mm)"),
    OptionSpec::number(
        "level_ratio",
        "step between levels r (default lambda_macro/lambda_X of the road, else 10)",
    )
    .within(Range::Closed(1.5, 100.0)),
    OptionSpec::quantity("lambda_min", Kind::Length, "finest road wavelength (default 10 um)"),
    OptionSpec::flag(
        "stop_when_buried",
        "stop the hierarchy at the first buried asperity (default true)",
    ),
    OptionSpec::number("m2", "slope variance of Eq. 9 (default: from the levels)"),
    OptionSpec::choice(
        "adhesion_wavelength",
        &["finest", "macro"],
        "wavelength whose frequency gives the modulus of Eq. 9 (default finest)",
    ),
    OptionSpec::choice(
        "adhesion",
        &["none", "kluppel"],
        "adhesive term from the compound's [adhesion.kluppel] (default: kluppel if the compound has it)",
    ),
    OptionSpec::choice(
        "integration",
        &["table", "direct"],
        "stress-field integrals tabulated at preparation (default) or integrated at every point (reference, slow)",
    ),
    OptionSpec::number(
        "rho_min",
        "smallest contact-radius ratio a/lambda of the table (default 0.02)",
    )
    .within(Range::Open(0.0, 0.1)),
];

/// The typed options of a validated option table.
pub fn options_from(o: &ModelOptions, compound: &Compound) -> GretaOptions {
    let d = GretaOptions::default();
    GretaOptions {
        amplitude: match o.text("amplitude") {
            Some("fundamental") => Amplitude::Fundamental,
            _ => Amplitude::Harmonic,
        },
        stress: match o.text("stress") {
            Some("deviatoric") => StressMeasure::Deviatoric,
            _ => StressMeasure::Components,
        },
        neighbours: match o.text("neighbours") {
            Some("single") => Neighbours::Single,
            Some("nine") => Neighbours::Nine,
            _ => Neighbours::Five,
        },
        depth_factor: o.number("depth_factor").unwrap_or(d.depth_factor),
        tread_thickness: o.number("tread_thickness").unwrap_or(d.tread_thickness),
        level_ratio: o.number("level_ratio"),
        lambda_min: o.number("lambda_min").unwrap_or(d.lambda_min),
        stop_when_buried: o.flag("stop_when_buried").unwrap_or(d.stop_when_buried),
        m2: o.number("m2"),
        adhesion_wavelength: match o.text("adhesion_wavelength") {
            Some("macro") => AdhesionWavelength::Macro,
            _ => AdhesionWavelength::Finest,
        },
        adhesion: match o.text("adhesion") {
            Some("kluppel") => true,
            Some(_) => false,
            None => compound.adhesion().kluppel.is_some(),
        },
        integration: match o.text("integration") {
            Some("direct") => Integration::Direct,
            _ => Integration::Table,
        },
        rho_min: o.number("rho_min").unwrap_or(d.rho_min),
        ..d
    }
}

/// Prepares GrETA from options, compound and surface: the road of the surface's `greta`
/// table (Table 1 form) where it has one, else the levels of its power spectrum.
pub fn build(
    o: &ModelOptions,
    compound: &Compound,
    surface: &Surface,
) -> Result<GretaModel, FrictionError> {
    let options = options_from(o, compound);
    if o.text("adhesion") == Some("kluppel") && compound.adhesion().kluppel.is_none() {
        return Err(FrictionError::MissingInput(
            "adhesion = \"kluppel\" needs the compound's [adhesion.kluppel] parameters".into(),
        ));
    }
    let levels = match (&surface.greta, &surface.psd) {
        (Some(g), _) => {
            let ratio = options.level_ratio.unwrap_or(
                g.crossover_wavelength
                    .map_or(10.0, |x| g.macro_wavelength / x),
            );
            if !(ratio > 1.0) {
                return Err(FrictionError::BadParameter {
                    name: "level_ratio".into(),
                    value: ratio,
                    reason: "the step between levels must exceed 1".into(),
                });
            }
            g.levels(ratio, options.lambda_min, MAX_LEVELS)
        }
        (None, Some(psd)) => {
            let ratio = options.level_ratio.unwrap_or(10.0);
            let d = greta_descriptors(psd.as_ref(), ratio).map_err(|e| {
                FrictionError::MissingInput(format!(
                    "GrETA levels could not be derived from the surface's spectrum ({e})"
                ))
            })?;
            let mut levels: Vec<_> = d
                .levels
                .iter()
                .copied()
                .filter(|l| l.wavelength >= options.lambda_min)
                .take(MAX_LEVELS)
                .collect();
            if levels.is_empty() {
                levels.extend(d.levels.first().copied());
            }
            levels
        }
        (None, None) => {
            surface.require_greta()?;
            Vec::new()
        }
    };
    GretaModel::new(compound.clone(), &levels, options)
}

/// The catalog entry of `greta`.
pub fn entry() -> ModelEntry {
    ModelEntry {
        name: "greta",
        summary: "GrETA (Naples): multiscale Hertz contacts with subsurface stress fields, hysteresis from the dissipated power, adhesion on the erf real contact area",
        requires: &[
            "compound: viscoelastic master curve and its shift (WLF or per_decade); [adhesion.kluppel] for the adhesive term",
            "surface: greta = { ra, lambda_macro, hurst, lambda_x } (seed Table 1), or a spectrum the levels are derived from",
        ],
        contributions: &["hysteresis", "adhesion"],
        diagnostics: &super::model::DIAGNOSTICS,
        static_friction: false,
        options: GRETA_OPTIONS,
        example: r#"
compound = "builtin:sbr_tread"
surface = "builtin:greta_asphalt_b"
[models.greta]
"#,
        builder: None,
        build: |o, compound, surface| Ok(Box::new(build(o, compound, surface)?)),
    }
}
