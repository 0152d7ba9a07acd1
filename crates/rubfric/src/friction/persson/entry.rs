//! The catalog entry of Persson's model: its options and how they become
//! [`PerssonOptions`].

use super::model::{
    AdhesionChoice, Correction, FlashOptions, PerssonModel, PerssonOptions, UpperCutoff,
};
use super::tables::{AngularTables, TableOptions};
use crate::friction::catalog::{ModelBuilder, ModelEntry};
use crate::friction::options::{ModelOptions, OnlyWith, OptionSpec, Range};
use crate::friction::{FrictionError, FrictionModel};
use crate::material::{AdhesionParameters, Compound, ModulusModel, PerssonShear};
use crate::surface::input::Surface;
use crate::units::Kind;
use std::sync::OnceLock;

/// Options of `persson` (see [`PerssonOptions`] for their meaning and defaults).
const PERSSON_OPTIONS: &[OptionSpec] = &[
    OptionSpec::quantity(
        "q1",
        Kind::Wavevector,
        "short-wavelength cut-off q1 (default: the spectrum's end)",
    ),
    OptionSpec::number(
        "rms_slope",
        "cut the spectrum where its rms slope reaches this value (instead of q1)",
    ),
    OptionSpec::quantity(
        "q0",
        Kind::Wavevector,
        "long-wavelength cut-off (default: the spectrum's start)",
    ),
    OptionSpec::choice(
        "correction",
        &["none", "linear", "wang-muser"],
        "correction factor S(q) (default linear)",
    ),
    OptionSpec::number(
        "gamma",
        "γ of the linear correction S = γ + (1 − γ) P² (default 0.5)",
    )
    .within(Range::Closed(0.0, 1.0))
    .only_with(OnlyWith {
        option: "correction",
        value: "linear",
        is_default: true,
    }),
    OptionSpec::flag("flash", "flash heating (needs the compound's [thermal])"),
    OptionSpec::choice(
        "adhesion",
        &["none", "persson", "kluppel"],
        "adhesive term from the compound's [adhesion.*] (default none)",
    ),
    OptionSpec::quantity(
        "adhesion_peak_shear_stress",
        Kind::Pressure,
        "tau_f0 of the Persson shear law, in place of the compound's [adhesion.persson] value (with adhesion = persson)",
    ),
    OptionSpec::quantity(
        "adhesion_peak_velocity",
        Kind::Velocity,
        "v0 of the Persson shear law, in place of the compound's value (with adhesion = persson)",
    ),
    OptionSpec::number(
        "adhesion_width",
        "width c of the Persson shear law, in place of the compound's value (with adhesion = persson)",
    ),
    OptionSpec::quantity(
        "direction",
        Kind::Angle,
        "sliding direction from the surface's x axis, on an anisotropic surface (default 0)",
    )
    .within(Range::Any),
];

/// The catalog entry of `persson`.
pub fn entry() -> ModelEntry {
    ModelEntry {
        name: "persson",
        summary: "Persson's multiscale viscoelastic friction with contact area, optional flash heating and adhesion",
        requires: &[
            "compound: viscoelastic master curve and its shift; [thermal] for flash heating, [adhesion.*] for an adhesive term",
            "surface: a power spectrum (PSD table, topography, self_affine = {...} or a built-in); anisotropy for a sliding direction",
        ],
        contributions: &["hysteresis", "adhesion"],
        diagnostics: &["flash_temperature_k"],
        static_friction: false,
        options: PERSSON_OPTIONS,
        example: r#"
compound = "builtin:sbr_tread"
[surface]
self_affine = { hurst = 0.86, c0 = "6.75e-16 m^4", q0 = "1.62e3 1/m", q1 = "1e6 1/m" }
[models.persson]
flash = true
"#,
        build: |o, compound, surface| build(o, compound, surface, &|_, _| None),
        builder: Some(|compound, surface| {
            Box::new(Builder {
                compound,
                surface,
                tables: OnceLock::new(),
            })
        }),
    }
}

/// The isotropic model's angular tables for the compound at hand, or `None` to compute them
/// (called with the compound's modulus model and the table options).
type KeptTables<'k> =
    dyn Fn(&dyn ModulusModel, TableOptions) -> Option<Result<AngularTables, FrictionError>> + 'k;

/// The model of `o` for `compound` and `surface`, the angular tables taken from `kept`
/// where it has them.
fn build(
    o: &ModelOptions,
    compound: &Compound,
    surface: &Surface,
    kept: &KeptTables<'_>,
) -> Result<Box<dyn FrictionModel>, FrictionError> {
    let upper_cutoff = UpperCutoff::from_options(o)?;
    let gamma = o.number("gamma").unwrap_or(0.5);
    let correction = match o.text("correction") {
        Some("none") => Correction::None,
        Some("wang-muser") => Correction::WangMuser,
        _ => Correction::Linear { gamma },
    };
    let flash = (o.flag("flash") == Some(true)).then(FlashOptions::default);
    let adhesion = match o.text("adhesion") {
        Some("persson") => AdhesionChoice::Persson,
        Some("kluppel") => AdhesionChoice::Kluppel,
        _ => AdhesionChoice::None,
    };
    let compound = &with_shear_options(o, compound, adhesion)?;
    let options = PerssonOptions {
        upper_cutoff,
        lower_cutoff: o.number("q0"),
        correction,
        flash,
        adhesion,
        ..PerssonOptions::default()
    };
    let direction = o.number("direction");
    match (&surface.anisotropic, direction) {
        (Some(psd), _) => Ok(Box::new(PerssonModel::anisotropic(
            compound.clone(),
            psd.clone(),
            direction.unwrap_or(0.0),
            options,
        )?)),
        (None, Some(theta)) => Err(FrictionError::BadParameter {
            name: "direction".into(),
            value: theta,
            reason: "a sliding direction needs an anisotropic surface (give the \
                     surface anisotropy = { ratio = ... })"
                .into(),
        }),
        (None, None) => {
            let psd = surface.require_psd()?.clone();
            Ok(Box::new(PerssonModel::with_tables(
                compound.clone(),
                psd,
                options,
                |model, table_options| {
                    kept(model, table_options)
                        .unwrap_or_else(|| AngularTables::new(model, table_options))
                },
            )?))
        }
    }
}

/// The builder of `persson` ([`ModelBuilder`]): it keeps the angular tables of an isotropic
/// surface, which depend only on the compound's modulus model and the table options, none
/// of them a model option (the shear options replace the compound's adhesion constants, not
/// its modulus). The grid, `q³C`, the shear law and, on an anisotropic surface, the
/// directional integrals depend on the cut-offs and are prepared anew.
struct Builder<'a> {
    compound: &'a Compound,
    surface: &'a Surface,
    /// The tables with the options they were computed for (at the first preparation).
    tables: OnceLock<(TableOptions, Result<AngularTables, FrictionError>)>,
}

impl ModelBuilder for Builder<'_> {
    fn build(&self, options: &ModelOptions) -> Result<Box<dyn FrictionModel>, FrictionError> {
        build(
            options,
            self.compound,
            self.surface,
            &|model, table_options| {
                // keyed on what the tables depend on: the same modulus model (the compound's,
                // shared by its copies with other adhesion constants) and the same options
                if !std::ptr::addr_eq(model, self.compound.modulus_model()) {
                    return None;
                }
                let (kept_options, tables) = self
                    .tables
                    .get_or_init(|| (table_options, AngularTables::new(model, table_options)));
                (*kept_options == table_options).then(|| tables.clone())
            },
        )
    }
}

/// The options that replace constants of the compound's `[adhesion.persson]` table (so
/// that a fit can calibrate them, `rubfric fit`).
const SHEAR_OPTIONS: [&str; 3] = [
    "adhesion_peak_shear_stress",
    "adhesion_peak_velocity",
    "adhesion_width",
];

/// `compound` with the Persson shear constants given as options in place of its own; the
/// options act only with `adhesion = "persson"` (an error otherwise), and a compound
/// without `[adhesion.persson]` needs all three.
fn with_shear_options(
    o: &ModelOptions,
    compound: &Compound,
    adhesion: AdhesionChoice,
) -> Result<Compound, FrictionError> {
    let given: Vec<(&str, f64)> = SHEAR_OPTIONS
        .iter()
        .filter_map(|&name| o.number(name).map(|v| (name, v)))
        .collect();
    let Some(&(first, value)) = given.first() else {
        return Ok(compound.clone());
    };
    if adhesion != AdhesionChoice::Persson {
        return Err(FrictionError::BadParameter {
            name: first.into(),
            value,
            reason: "acts only with adhesion = \"persson\"; give that option or remove this one"
                .into(),
        });
    }
    let shear = match compound.adhesion().persson {
        Some(shear) => shear,
        None if given.len() == SHEAR_OPTIONS.len() => PerssonShear {
            peak_shear_stress: 0.0,
            peak_velocity: 0.0,
            width: 0.0,
        },
        None => {
            return Err(FrictionError::BadParameter {
                name: first.into(),
                value,
                reason: format!(
                    "compound '{}' has no [adhesion.persson]: give all of {}",
                    compound.name(),
                    SHEAR_OPTIONS.join(", ")
                ),
            })
        }
    };
    let shear = PerssonShear {
        peak_shear_stress: o
            .number("adhesion_peak_shear_stress")
            .unwrap_or(shear.peak_shear_stress),
        peak_velocity: o
            .number("adhesion_peak_velocity")
            .unwrap_or(shear.peak_velocity),
        width: o.number("adhesion_width").unwrap_or(shear.width),
    };
    Ok(compound.clone().with_adhesion(AdhesionParameters {
        persson: Some(shear),
        ..compound.adhesion().clone()
    }))
}
