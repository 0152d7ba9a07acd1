//! The catalog entry of the Farroni-Russo-Timpone model: its options, the macro-texture it
//! takes from the surface, and how they become a [`FarroniModel`].

use super::field::LateralMean;
use super::model::{AreaRule, Evaluation, FarroniModel, FarroniOptions, ModulusRule, DIAGNOSTICS};
use super::reference::VolumeGrid;
use crate::friction::catalog::ModelEntry;
use crate::friction::options::{ModelOptions, OptionSpec, Range};
use crate::friction::FrictionError;
use crate::material::Compound;
use crate::surface::greta::greta_descriptors;
use crate::surface::input::Surface;
use crate::units::Kind;

/// Options of `farroni` (see [`FarroniOptions`] for their meaning and defaults).
const FARRONI_OPTIONS: &[OptionSpec] = &[
    OptionSpec::quantity(
        "wavelength",
        Kind::Length,
        "macro-texture wavelength lambda (default: the surface's wavy, GrETA macro level or spectrum)",
    ),
    OptionSpec::quantity(
        "amplitude",
        Kind::Length,
        "amplitude Ra of Ra cos(2 pi x/lambda) (default: from the surface, as the wavelength)",
    ),
    OptionSpec::quantity(
        "tread_thickness",
        Kind::Length,
        "depth t of the elementary volume (default 8 mm)",
    ),
    OptionSpec::number(
        "kuznetsov_k",
        "Kuznetsov's friction coefficient K of the x-z plane (default 0)",
    )
    .within(Range::Closed(0.0, 2.0)),
    OptionSpec::choice(
        "modulus",
        &["harmonic", "fundamental"],
        "modulus of harmonic n at n*omega (default) or every harmonic at omega = 2 pi v/lambda",
    ),
    OptionSpec::choice(
        "lateral_mean",
        &["confined", "free"],
        "uniform lateral stress of the plane fields: -p (default) or none",
    ),
    OptionSpec::choice(
        "grid",
        &["fast", "paper"],
        "tabulated depth integrals (default) or the seed's 200 x 200 x 50 volume (reference, slow)",
    ),
    OptionSpec::choice(
        "area",
        &["square", "disc"],
        "real area (2N/lambda)^2 (default) or pi N^2/lambda^2",
    ),
];

/// The typed options of a validated option table.
pub fn options_from(o: &ModelOptions) -> FarroniOptions {
    let d = FarroniOptions::default();
    FarroniOptions {
        tread_thickness: o.number("tread_thickness").unwrap_or(d.tread_thickness),
        kuznetsov_k: o.number("kuznetsov_k").unwrap_or(d.kuznetsov_k),
        modulus: match o.text("modulus") {
            Some("fundamental") => ModulusRule::Fundamental,
            _ => ModulusRule::Harmonic,
        },
        lateral_mean: match o.text("lateral_mean") {
            Some("free") => LateralMean::Free,
            _ => LateralMean::Confined,
        },
        evaluation: match o.text("grid") {
            Some("paper") => Evaluation::Grid(VolumeGrid::PAPER),
            _ => Evaluation::Fast,
        },
        area: match o.text("area") {
            Some("disc") => AreaRule::Disc,
            _ => AreaRule::Square,
        },
    }
}

/// Where the macro-texture came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextureSource {
    /// The surface's `wavy` table.
    Wavy,
    /// The surface's GrETA road: `λ = λ_macro`, amplitude `Ra` (the amplitude of the
    /// macro sinusoid in GrETA's Eq. 4, as in this seed's Eq. 8).
    GretaMacro,
    /// The surface's spectrum: `λ = 2π/q_peak` (the maximum of `q² C(q)`), amplitude
    /// `√2 h` with `h` the rms height of the band `[q_peak, 10 q_peak]` (the sinusoid of the
    /// band's rms height).
    Spectrum,
}

/// The macro-texture `(λ, A)` of the surface, and its source (see [`TextureSource`]).
pub fn surface_texture(surface: &Surface) -> Result<(f64, f64, TextureSource), FrictionError> {
    if let Some(w) = &surface.wavy {
        return Ok((w.wavelength, w.amplitude, TextureSource::Wavy));
    }
    if let Some(g) = &surface.greta {
        return Ok((g.macro_wavelength, g.ra, TextureSource::GretaMacro));
    }
    if let Some(psd) = &surface.psd {
        let d = greta_descriptors(psd.as_ref(), 10.0).map_err(|e| {
            FrictionError::MissingInput(format!(
                "the macro-texture could not be derived from the surface's spectrum ({e})"
            ))
        })?;
        let band = d.levels.first().ok_or_else(|| {
            FrictionError::MissingInput("the surface's spectrum has no macro band".into())
        })?;
        return Ok((
            d.macro_wavelength,
            std::f64::consts::SQRT_2 * band.rms_height,
            TextureSource::Spectrum,
        ));
    }
    Err(FrictionError::MissingInput(format!(
        "this model needs a macro-texture; the surface ({}) has none: give wavy = {{ wavelength, \
         amplitude }}, a GrETA road, a spectrum, or the model options wavelength and amplitude",
        surface.description
    )))
}

/// Prepares the model from options, compound and surface: the options `wavelength` and
/// `amplitude` where given, else the surface's texture ([`surface_texture`]).
pub fn build(
    o: &ModelOptions,
    compound: &Compound,
    surface: &Surface,
) -> Result<FarroniModel, FrictionError> {
    let (wavelength, amplitude) = match (o.number("wavelength"), o.number("amplitude")) {
        (Some(l), Some(a)) => (l, a),
        (l, a) => {
            let (sl, sa, _) = surface_texture(surface)?;
            (l.unwrap_or(sl), a.unwrap_or(sa))
        }
    };
    FarroniModel::new(compound.clone(), wavelength, amplitude, options_from(o))
}

/// The catalog entry of `farroni`.
pub fn entry() -> ModelEntry {
    ModelEntry {
        name: "farroni",
        summary: "Farroni-Russo-Timpone (Naples 2013): rubber sliding on a periodic sinusoidal asperity row, Kuznetsov plane fields extended to 3-D by scaling functions, hysteresis from the energy dissipated in the tread volume",
        requires: &[
            "compound: viscoelastic master curve and its shift (WLF or per_decade)",
            "surface: wavy = { wavelength, amplitude }, a GrETA road (macro level) or a spectrum; or the options wavelength and amplitude",
        ],
        contributions: &["hysteresis"],
        diagnostics: DIAGNOSTICS,
        static_friction: false,
        options: FARRONI_OPTIONS,
        example: r#"
compound = "builtin:sbr_tread"
[surface]
wavy = { wavelength = "5 mm", amplitude = "0.05 mm" }
[models.farroni]
"#,
        builder: None,
        build: |o, compound, surface| Ok(Box::new(build(o, compound, surface)?)),
    }
}
