//! The catalog entry of the Kaiser-Savio model: its options and how they become
//! [`KaiserOptions`].

use super::model::{BondingLaw, KaiserModel, KaiserOptions};
use crate::friction::catalog::ModelEntry;
use crate::friction::options::{OptionSpec, Range};
use crate::friction::persson::model::{FlashOptions, UpperCutoff};
use crate::friction::FrictionError;
use crate::units::{Kind, ELECTRON_VOLT};

/// The names of the contributions, in result order.
pub const CONTRIBUTIONS: &[&str] = &["bonding", "transfer", "viscoelastic"];

/// The names of the diagnostics, in result order (see [`KaiserModel`]).
pub const DIAGNOSTICS: &[&str] = &[
    "mu_dynamic",
    "shear_stress_pa",
    "tau0_pa",
    "bond_log10_shift",
    "flash_temperature_k",
    "area_ratio_static",
    "area_ratio_static_over_sliding",
    "relaxed_contact_modulus_pa",
    "strong_bonds_initial",
    "static_shear_stress_pa",
    "strong_bond_excess",
];

/// Options of `kaiser` (see [`KaiserOptions`] for their meaning and defaults).
const KAISER_OPTIONS: &[OptionSpec] = &[
    OptionSpec::number(
        "k",
        "k of tau0 = |E_c|/k (Eq. 7; default: Table 3 of the compound)",
    )
    .within(Range::Open(0.0, 100.0)),
    OptionSpec::number(
        "c",
        "width c of the bonding Gaussian (Eq. 5; default: Table 3 of the compound)",
    )
    .within(Range::Open(0.0, 10.0)),
    // (0, 10 eV) in J
    OptionSpec::quantity(
        "activation_energy",
        Kind::Energy,
        "activation energy of the bonding shift, e.g. \"0.89 eV\" (Eq. 6; default: Table 3)",
    )
    .within(Range::Open(0.0, 10.0 * ELECTRON_VOLT)),
    OptionSpec::quantity(
        "glass_transition",
        Kind::Temperature,
        "bulk glass transition of the bonding shift (Eq. 6; default: Table 1 of the compound)",
    )
    .within(Range::Open(100.0, 500.0)),
    OptionSpec::number(
        "u",
        "bond activation parameter u (Eqs. 8, 14; default: Table 3, else Eq. 10 from c)",
    )
    .within(Range::Open(0.0, 1.0)),
    OptionSpec::number(
        "tau_star",
        "stress scale tau* (Eqs. 8, 14; default: Table 3, else Eq. 10 from c)",
    ),
    OptionSpec::number("transfer", "transfer-film friction (default 0.4)")
        .within(Range::Closed(0.0, 2.0)),
    OptionSpec::quantity(
        "tau0_frequency",
        Kind::AngularFrequency,
        "frequency of the modulus in tau0 (default 1 Hz)",
    )
    .within(Range::Open(0.0, 2.0 * std::f64::consts::PI * 1e12)),
    OptionSpec::choice(
        "bonding",
        &["gaussian", "population"],
        "dynamic bonding law: the Gaussian of Eq. 5 or the population model of Eq. 8 \
         (default gaussian)",
    ),
    OptionSpec::number(
        "strong_bonds_per_decade",
        "strong bonds formed per decade of standstill time (default 0.025)",
    )
    .within(Range::Closed(0.0, 0.999)),
    OptionSpec::quantity(
        "q1",
        Kind::Wavevector,
        "short-wavelength cut-off q1 (default: the spectrum's end)",
    ),
    OptionSpec::number(
        "rms_slope",
        "cut the spectrum where its rms slope reaches this value (instead of q1)",
    ),
    OptionSpec::flag("flash", "flash heating (needs the compound's [thermal])"),
    OptionSpec::flag(
        "clamp_area_ratio",
        "hold A_static/A_rel at 1 or above (default false)",
    ),
];

/// The catalog entry of `kaiser`.
pub fn entry() -> ModelEntry {
    ModelEntry {
        name: "kaiser",
        summary: "Kaiser-Savio seal friction: bonding, transfer film and viscoelastic terms \
                  (Persson, Wang-Mueser); static friction after a standstill time",
        requires: &[
            "compound: viscoelastic master curve and its shift; the bonding constants k, c, \
             activation_energy, glass_transition (built-in for kaiser_fkm1, kaiser_fkm2, \
             kaiser_nbr, kaiser_epdm, else as options); [thermal] for flash heating",
            "surface: an isotropic power spectrum (PSD table, topography, self_affine = {...} \
             or a built-in such as steel_ground_across)",
        ],
        contributions: CONTRIBUTIONS,
        diagnostics: DIAGNOSTICS,
        static_friction: true,
        options: KAISER_OPTIONS,
        example: r#"
compound = "builtin:kaiser_fkm1"
surface = "builtin:steel_ground_across"
[models.kaiser]
"#,
        builder: None,
        build: |o, compound, surface| {
            let upper_cutoff = UpperCutoff::from_options(o)?;
            let defaults = KaiserOptions::default();
            let options = KaiserOptions {
                k: o.number("k"),
                c: o.number("c"),
                activation_energy: o.number("activation_energy").map(|e| e / ELECTRON_VOLT),
                glass_transition: o.number("glass_transition"),
                u: o.number("u"),
                tau_star: o.number("tau_star"),
                transfer: o.number("transfer").unwrap_or(defaults.transfer),
                tau0_frequency: o
                    .number("tau0_frequency")
                    .map_or(defaults.tau0_frequency, |w| {
                        w / (2.0 * std::f64::consts::PI)
                    }),
                bonding: match o.text("bonding") {
                    Some("population") => BondingLaw::Population,
                    _ => BondingLaw::Gaussian,
                },
                strong_bonds_per_decade: o
                    .number("strong_bonds_per_decade")
                    .unwrap_or(defaults.strong_bonds_per_decade),
                upper_cutoff,
                flash: (o.flag("flash") == Some(true)).then(FlashOptions::default),
                clamp_area_ratio: o.flag("clamp_area_ratio") == Some(true),
            };
            if surface.anisotropic.is_some() {
                return Err(FrictionError::MissingInput(
                    "kaiser: an isotropic power spectrum; this surface is anisotropic and the \
                     model takes no sliding direction (give one isotropic spectrum per \
                     direction, as the built-ins steel_ground_across and steel_ground_along \
                     do)"
                    .into(),
                ));
            }
            let psd = surface.require_psd()?.clone();
            Ok(Box::new(KaiserModel::new(compound.clone(), psd, options)?))
        },
    }
}
