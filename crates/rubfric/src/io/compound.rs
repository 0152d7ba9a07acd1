//! Compound TOML files (interface.md, "Files users write").
//!
//! ```toml
//! name = "example"
//! description = "where the data come from"
//! poisson_ratio = 0.5                     # default 0.5
//!
//! [modulus]                               # exactly one of: table | temperature_sweep | zener | prony | havriliak_negami
//! reference_temperature = "20 C"
//! zener = { relaxed = "3 MPa", unrelaxed = "3 GPa", relaxation_time = "1e-3 s" }
//! # table = "dma.csv"                     # path relative to this file (see io::dma)
//! # temperature_sweep = { table = "sweep.csv", frequency = "1 Hz" }   # needs shift.per_decade (below)
//! # extrapolation = "hold"                # or "power-law" (table and temperature_sweep only)
//! # smooth = true                         # replace the table by its Prony fit (table only)
//! # prony = { equilibrium = "2 MPa", amplitudes = ["1 GPa", "0.1 GPa"], relaxation_times = ["1e-6 s", "1e-3 s"] }
//! # havriliak_negami = { relaxed = "8 MPa", unrelaxed = "2.5 GPa", relaxation_time = "3e-8 s", alpha = 0.55, beta = 0.25 }
//!
//! [shift]                                 # exactly one of: wlf | arrhenius | per_decade | table
//! wlf = { c1 = 8.86, c2 = "101.6 K" }
//! # arrhenius = { activation_energy = "0.89 eV" }
//! # per_decade = { kelvin_per_decade = "8 K" }
//! # table = "shift.csv"                   # columns: temperature [C], log10_aT
//! vertical = "none"                       # or "entropic" (b_T = T/T_ref)
//!
//! [thermal]                               # optional; all three keys
//! conductivity = "0.25 W/(m K)"
//! density = "1150 kg/m^3"
//! heat_capacity = "1700 J/(kg K)"
//!
//! [adhesion.persson]                      # optional
//! peak_shear_stress = "5 MPa"
//! peak_velocity = "1e-2 m/s"
//! width = 0.1
//!
//! [adhesion.kluppel]                      # optional
//! shear_stress = "0.3 MPa"
//! crossover_velocity = "1e-3 m/s"
//! exponent = 0.5
//! # modulus_ratio = 300                   # default: from the modulus model
//! ```
//!
//! A **temperature sweep** (`temperature_sweep`, the VESevo practice of the GrETA seed,
//! Fig. 3) is `E'(T)`, `E''(T)` measured at one frequency: a table like a DMA table with a
//! temperature column in place of the frequency (`temperature [C], E' [MPa], E'' [MPa]`,
//! [`crate::io::dma::parse_temperature_sweep`]; strictly increasing temperatures). It becomes the master
//! curve at `reference_temperature` by the seed's rule of a constant `ΔT` per decade
//! (Eq. 19), which must be the compound's shift: `[shift] per_decade` is required beside it
//! (and `vertical = "none"`). The curve is
//! `E*(ω, T_ref) = E_sw(T_ref − ΔT log₁₀(ω/ω_sw))` ([`crate::material::TemperatureSweep`]),
//! held or continued as a power law outside the sweep (`extrapolation`).
//!
//! Unknown keys, wrong types, missing keys and values with wrong units are errors naming
//! the key and its line.

use super::delimited::{Delimiter, Dialect, Record, SyntaxError, Table};
use super::dma::{read_dma, read_temperature_sweep, DmaError};
use super::files::InputFiles;
use super::text::{
    error_at, line_of, parse_toml, quantity, Quantity, Spanned, TomlError, MAX_TEXT_BYTES,
};
use crate::material::{
    builtin, fit_prony, AdhesionParameters, Arrhenius, Compound, CurveExtrapolation,
    HavriliakNegami, KelvinPerDecade, KluppelAdhesion, MasterCurve, MaterialError, ModulusModel,
    PerssonShear, PronyFitOptions, PronySeries, ShiftFactor, TabulatedShift, TemperatureSweep,
    ThermalProperties, VerticalShift, Wlf, Zener,
};
use crate::units::Kind;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use thiserror::Error;

/// Why a compound cannot be loaded.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CompoundError {
    /// A problem in the TOML file itself.
    #[error(transparent)]
    Toml(#[from] TomlError),
    /// A problem in a file the TOML refers to.
    #[error("{path}: {message}")]
    Referenced { path: String, message: String },
    /// The TOML file cannot be read.
    #[error("{0}")]
    File(String),
    /// A built-in name that does not exist.
    #[error(transparent)]
    Builtin(MaterialError),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CompoundFile {
    name: Option<String>,
    description: Option<String>,
    poisson_ratio: Option<Spanned<f64>>,
    modulus: Option<Spanned<ModulusSection>>,
    shift: Option<Spanned<ShiftSection>>,
    thermal: Option<ThermalSection>,
    adhesion: Option<AdhesionSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModulusSection {
    reference_temperature: Option<Spanned<Quantity>>,
    table: Option<Spanned<String>>,
    extrapolation: Option<Spanned<String>>,
    smooth: Option<bool>,
    temperature_sweep: Option<Spanned<SweepSection>>,
    zener: Option<Spanned<ZenerSection>>,
    prony: Option<Spanned<PronySection>>,
    havriliak_negami: Option<Spanned<HavriliakNegamiSection>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepSection {
    table: Spanned<String>,
    frequency: Spanned<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ZenerSection {
    relaxed: Spanned<Quantity>,
    unrelaxed: Spanned<Quantity>,
    relaxation_time: Spanned<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PronySection {
    equilibrium: Spanned<Quantity>,
    amplitudes: Vec<Spanned<Quantity>>,
    relaxation_times: Vec<Spanned<Quantity>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HavriliakNegamiSection {
    relaxed: Spanned<Quantity>,
    unrelaxed: Spanned<Quantity>,
    relaxation_time: Spanned<Quantity>,
    alpha: Spanned<f64>,
    beta: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShiftSection {
    wlf: Option<Spanned<WlfSection>>,
    arrhenius: Option<Spanned<ArrheniusSection>>,
    per_decade: Option<Spanned<PerDecadeSection>>,
    table: Option<Spanned<String>>,
    vertical: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct WlfSection {
    c1: Spanned<f64>,
    c2: Spanned<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ArrheniusSection {
    activation_energy: Spanned<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PerDecadeSection {
    kelvin_per_decade: Spanned<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ThermalSection {
    conductivity: Spanned<Quantity>,
    density: Spanned<Quantity>,
    heat_capacity: Spanned<Quantity>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AdhesionSection {
    persson: Option<PerssonSection>,
    kluppel: Option<KluppelSection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PerssonSection {
    peak_shear_stress: Spanned<Quantity>,
    peak_velocity: Spanned<Quantity>,
    width: Spanned<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct KluppelSection {
    shear_stress: Spanned<Quantity>,
    crossover_velocity: Spanned<Quantity>,
    exponent: Spanned<f64>,
    modulus_ratio: Option<Spanned<f64>>,
}

/// Reads a compound: `builtin:NAME` or the path of a compound TOML file.
pub fn resolve_compound(spec: &str) -> Result<Compound, CompoundError> {
    resolve_compound_with(spec, &InputFiles::new())
}

/// [`resolve_compound`], reading the files through `files`.
pub fn resolve_compound_with(spec: &str, files: &InputFiles) -> Result<Compound, CompoundError> {
    match spec.strip_prefix("builtin:") {
        Some(name) => builtin::compound(name).map_err(CompoundError::Builtin),
        None => load_compound_with(Path::new(spec), files),
    }
}

/// Reads a compound TOML file and the files it refers to.
pub fn load_compound(path: &Path) -> Result<Compound, CompoundError> {
    load_compound_with(path, &InputFiles::new())
}

/// [`load_compound`], reading the files through `files`.
pub fn load_compound_with(path: &Path, files: &InputFiles) -> Result<Compound, CompoundError> {
    let text = files
        .read_text(path)
        .map_err(|e| CompoundError::File(e.to_string()))?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse_compound_with(&text, &base, files)
}

struct Ctx<'a> {
    text: &'a str,
    base: &'a Path,
    files: &'a InputFiles,
}

impl Ctx<'_> {
    fn q(&self, key: &str, v: &Spanned<Quantity>, kind: Kind) -> Result<f64, TomlError> {
        quantity(self.text, key, v, kind)
    }

    fn material<T, S>(
        &self,
        key: &str,
        at: &Spanned<S>,
        r: Result<T, MaterialError>,
    ) -> Result<T, TomlError> {
        r.map_err(|e| error_at(self.text, key, at, e.to_string()))
    }

    fn path(&self, p: &str) -> PathBuf {
        let p = Path::new(p);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.base.join(p)
        }
    }
}

/// Parses compound TOML text; relative paths are resolved against `base`.
pub fn parse_compound(text: &str, base: &Path) -> Result<Compound, CompoundError> {
    parse_compound_with(text, base, &InputFiles::new())
}

/// [`parse_compound`], reading the files the text names through `files`.
pub fn parse_compound_with(
    text: &str,
    base: &Path,
    files: &InputFiles,
) -> Result<Compound, CompoundError> {
    let file: CompoundFile = parse_toml(text)?;
    let ctx = Ctx { text, base, files };
    let missing = |key: &str| TomlError {
        line: 0,
        key: key.to_string(),
        message: "missing".into(),
    };
    let poisson_ratio = file
        .poisson_ratio
        .as_ref()
        .map(|p| *p.get_ref())
        .unwrap_or(0.5);
    let modulus_section = file.modulus.as_ref().ok_or_else(|| missing("modulus"))?;
    let m = modulus_section.get_ref();
    let t_ref_value = m.reference_temperature.as_ref().ok_or_else(|| TomlError {
        line: line_of(text, modulus_section.span().start),
        key: "modulus.reference_temperature".into(),
        message: "missing (e.g. reference_temperature = \"20 C\")".into(),
    })?;
    let reference_temperature = ctx.q(
        "modulus.reference_temperature",
        t_ref_value,
        Kind::Temperature,
    )?;

    let chosen: Vec<&str> = [
        m.table.is_some().then_some("table"),
        m.temperature_sweep.is_some().then_some("temperature_sweep"),
        m.zener.is_some().then_some("zener"),
        m.prony.is_some().then_some("prony"),
        m.havriliak_negami.is_some().then_some("havriliak_negami"),
    ]
    .into_iter()
    .flatten()
    .collect();
    if chosen.len() != 1 {
        return Err(error_at(
            text,
            "modulus",
            modulus_section,
            format!(
                "give exactly one of table, temperature_sweep, zener, prony, havriliak_negami (found {})",
                if chosen.is_empty() {
                    "none".to_string()
                } else {
                    chosen.join(", ")
                }
            ),
        )
        .into());
    }
    if m.table.is_none() && m.temperature_sweep.is_none() {
        if let Some(e) = &m.extrapolation {
            return Err(error_at(
                text,
                "modulus.extrapolation",
                e,
                "applies to table and temperature_sweep only",
            )
            .into());
        }
    }
    if m.temperature_sweep.is_some() && m.smooth.is_some() {
        return Err(error_at(
            text,
            "modulus.smooth",
            modulus_section,
            "applies to table only, not to temperature_sweep",
        )
        .into());
    }
    let extrapolation = match m.extrapolation.as_ref().map(|e| (e, e.get_ref().as_str())) {
        None | Some((_, "hold")) => CurveExtrapolation::Hold,
        Some((_, "power-law")) => CurveExtrapolation::PowerLaw,
        Some((e, other)) => {
            return Err(error_at(
                text,
                "modulus.extrapolation",
                e,
                format!("'{other}' is not one of hold, power-law"),
            )
            .into())
        }
    };
    let modulus: Arc<dyn ModulusModel> = if let Some(z) = &m.zener {
        let zs = z.get_ref();
        let model = Zener::new(
            ctx.q("modulus.zener.relaxed", &zs.relaxed, Kind::Pressure)?,
            ctx.q("modulus.zener.unrelaxed", &zs.unrelaxed, Kind::Pressure)?,
            ctx.q(
                "modulus.zener.relaxation_time",
                &zs.relaxation_time,
                Kind::Time,
            )?,
        );
        Arc::new(ctx.material("modulus.zener", z, model)?)
    } else if let Some(h) = &m.havriliak_negami {
        let hs = h.get_ref();
        let model = HavriliakNegami::new(
            ctx.q(
                "modulus.havriliak_negami.relaxed",
                &hs.relaxed,
                Kind::Pressure,
            )?,
            ctx.q(
                "modulus.havriliak_negami.unrelaxed",
                &hs.unrelaxed,
                Kind::Pressure,
            )?,
            ctx.q(
                "modulus.havriliak_negami.relaxation_time",
                &hs.relaxation_time,
                Kind::Time,
            )?,
            *hs.alpha.get_ref(),
            *hs.beta.get_ref(),
        );
        Arc::new(ctx.material("modulus.havriliak_negami", h, model)?)
    } else if let Some(p) = &m.prony {
        let ps = p.get_ref();
        if ps.amplitudes.len() != ps.relaxation_times.len() {
            return Err(error_at(
                text,
                "modulus.prony",
                p,
                format!(
                    "{} amplitudes but {} relaxation_times",
                    ps.amplitudes.len(),
                    ps.relaxation_times.len()
                ),
            )
            .into());
        }
        let mut terms = Vec::new();
        for (a, t) in ps.amplitudes.iter().zip(&ps.relaxation_times) {
            terms.push((
                ctx.q("modulus.prony.amplitudes", a, Kind::Pressure)?,
                ctx.q("modulus.prony.relaxation_times", t, Kind::Time)?,
            ));
        }
        let equilibrium = ctx.q("modulus.prony.equilibrium", &ps.equilibrium, Kind::Pressure)?;
        Arc::new(ctx.material("modulus.prony", p, PronySeries::new(equilibrium, terms))?)
    } else if let Some(sweep) = &m.temperature_sweep {
        Arc::new(temperature_sweep(
            &ctx,
            sweep,
            file.shift.as_ref(),
            poisson_ratio,
            reference_temperature,
            extrapolation,
        )?)
    } else {
        let table = m.table.as_ref().ok_or_else(|| missing("modulus.table"))?;
        let path = ctx.path(table.get_ref());
        let referenced = |message: String| CompoundError::Referenced {
            path: path.display().to_string(),
            message,
        };
        let bytes = ctx
            .files
            .read(&path, MAX_TEXT_BYTES)
            .map_err(|e| referenced(e.to_string()))?;
        let dma =
            read_dma(&bytes, poisson_ratio).map_err(|e: DmaError| referenced(e.to_string()))?;
        if m.smooth == Some(true) {
            let fit = fit_prony(
                dma.omega(),
                &dma.storage,
                &dma.loss,
                PronyFitOptions::default(),
            )
            .map_err(|e| referenced(e.to_string()))?;
            Arc::new(fit.series)
        } else {
            let curve =
                MasterCurve::with_extrapolation(dma.abscissa, dma.storage, dma.loss, extrapolation)
                    .map_err(|e| referenced(e.to_string()))?;
            Arc::new(curve)
        }
    };

    let shift_section = file.shift.as_ref().ok_or_else(|| missing("shift"))?;
    let s = shift_section.get_ref();
    let chosen: Vec<&str> = [
        s.wlf.is_some().then_some("wlf"),
        s.arrhenius.is_some().then_some("arrhenius"),
        s.per_decade.is_some().then_some("per_decade"),
        s.table.is_some().then_some("table"),
    ]
    .into_iter()
    .flatten()
    .collect();
    if chosen.len() != 1 {
        return Err(error_at(
            text,
            "shift",
            shift_section,
            format!(
                "give exactly one of wlf, arrhenius, per_decade, table (found {})",
                if chosen.is_empty() {
                    "none".to_string()
                } else {
                    chosen.join(", ")
                }
            ),
        )
        .into());
    }
    let shift_err = |key: &str, at_start: usize, e: crate::material::ShiftError| TomlError {
        line: line_of(text, at_start),
        key: key.to_string(),
        message: e.to_string(),
    };
    let shift: Arc<dyn ShiftFactor> = if let Some(w) = &s.wlf {
        let ws = w.get_ref();
        let c2 = ctx.q("shift.wlf.c2", &ws.c2, Kind::TemperatureDifference)?;
        Arc::new(
            Wlf::new(*ws.c1.get_ref(), c2, reference_temperature)
                .map_err(|e| shift_err("shift.wlf", w.span().start, e))?,
        )
    } else if let Some(a) = &s.arrhenius {
        let energy = ctx.q(
            "shift.arrhenius.activation_energy",
            &a.get_ref().activation_energy,
            Kind::Energy,
        )?;
        Arc::new(
            Arrhenius::new(energy, reference_temperature)
                .map_err(|e| shift_err("shift.arrhenius", a.span().start, e))?,
        )
    } else if let Some(p) = &s.per_decade {
        let k = ctx.q(
            "shift.per_decade.kelvin_per_decade",
            &p.get_ref().kelvin_per_decade,
            Kind::TemperatureDifference,
        )?;
        Arc::new(
            KelvinPerDecade::new(k, reference_temperature)
                .map_err(|e| shift_err("shift.per_decade", p.span().start, e))?,
        )
    } else {
        let table = s.table.as_ref().ok_or_else(|| missing("shift.table"))?;
        let path = ctx.path(table.get_ref());
        let referenced = |message: String| CompoundError::Referenced {
            path: path.display().to_string(),
            message,
        };
        let text = ctx
            .files
            .read_text(&path)
            .map_err(|e| referenced(e.to_string()))?;
        let (temperatures, log10_shift) = parse_shift_table(&text).map_err(referenced)?;
        Arc::new(
            TabulatedShift::new(temperatures, log10_shift, reference_temperature)
                .map_err(|e| referenced(e.to_string()))?,
        )
    };
    let vertical_shift = match s.vertical.as_ref().map(|v| (v, v.get_ref().as_str())) {
        None | Some((_, "none")) => VerticalShift::None,
        Some((_, "entropic")) => VerticalShift::Entropic,
        Some((v, other)) => {
            return Err(error_at(
                text,
                "shift.vertical",
                v,
                format!("'{other}' is not one of none, entropic"),
            )
            .into())
        }
    };

    let name = file.name.clone().unwrap_or_else(|| "compound".into());
    let mut compound =
        Compound::new(name, modulus, shift, poisson_ratio).map_err(|e| {
            match &file.poisson_ratio {
                Some(p) => CompoundError::Toml(error_at(text, "poisson_ratio", p, e.to_string())),
                None => CompoundError::Toml(missing("poisson_ratio")),
            }
        })?;
    compound = compound.with_vertical_shift(vertical_shift);
    if let Some(d) = &file.description {
        compound = compound.with_description(d.clone());
    }
    if let Some(t) = &file.thermal {
        let thermal = ThermalProperties {
            conductivity: positive(
                &ctx,
                "thermal.conductivity",
                &t.conductivity,
                Kind::ThermalConductivity,
            )?,
            density: positive(&ctx, "thermal.density", &t.density, Kind::Density)?,
            heat_capacity: positive(
                &ctx,
                "thermal.heat_capacity",
                &t.heat_capacity,
                Kind::SpecificHeat,
            )?,
        };
        compound = compound.with_thermal(thermal);
    }
    if let Some(a) = &file.adhesion {
        let mut adhesion = AdhesionParameters::default();
        if let Some(p) = &a.persson {
            adhesion.persson = Some(PerssonShear {
                peak_shear_stress: positive(
                    &ctx,
                    "adhesion.persson.peak_shear_stress",
                    &p.peak_shear_stress,
                    Kind::Pressure,
                )?,
                peak_velocity: positive(
                    &ctx,
                    "adhesion.persson.peak_velocity",
                    &p.peak_velocity,
                    Kind::Velocity,
                )?,
                width: positive_number(text, "adhesion.persson.width", &p.width)?,
            });
        }
        if let Some(k) = &a.kluppel {
            adhesion.kluppel = Some(KluppelAdhesion {
                shear_stress: positive(
                    &ctx,
                    "adhesion.kluppel.shear_stress",
                    &k.shear_stress,
                    Kind::Pressure,
                )?,
                crossover_velocity: positive(
                    &ctx,
                    "adhesion.kluppel.crossover_velocity",
                    &k.crossover_velocity,
                    Kind::Velocity,
                )?,
                exponent: positive_number(text, "adhesion.kluppel.exponent", &k.exponent)?,
                modulus_ratio: k
                    .modulus_ratio
                    .as_ref()
                    .map(|r| positive_number(text, "adhesion.kluppel.modulus_ratio", r))
                    .transpose()?,
            });
        }
        compound = compound.with_adhesion(adhesion);
    }
    Ok(compound)
}

/// The modulus of `[modulus] temperature_sweep`: the sweep table read through the context's
/// files, made a master curve by the `ΔT` of `[shift] per_decade` (module documentation).
fn temperature_sweep(
    ctx: &Ctx<'_>,
    sweep: &Spanned<SweepSection>,
    shift: Option<&Spanned<ShiftSection>>,
    poisson_ratio: f64,
    reference_temperature: f64,
    extrapolation: CurveExtrapolation,
) -> Result<TemperatureSweep, CompoundError> {
    let text = ctx.text;
    let per_decade = shift.and_then(|s| s.get_ref().per_decade.as_ref());
    let Some(per_decade) = per_decade else {
        let found = shift
            .map(|s| {
                let s = s.get_ref();
                [
                    s.wlf.is_some().then_some("wlf"),
                    s.arrhenius.is_some().then_some("arrhenius"),
                    s.table.is_some().then_some("table"),
                ]
                .into_iter()
                .flatten()
                .collect::<Vec<_>>()
                .join(", ")
            })
            .filter(|f| !f.is_empty())
            .unwrap_or_else(|| "none".into());
        return Err(error_at(
            text,
            "shift.per_decade",
            sweep,
            format!(
                "modulus.temperature_sweep becomes a master curve by a constant shift per \
                 decade: give [shift] per_decade = {{ kelvin_per_decade = \"8 K\" }} (found \
                 {found})"
            ),
        )
        .into());
    };
    if let Some(v) = shift.and_then(|s| s.get_ref().vertical.as_ref()) {
        if v.get_ref() != "none" {
            return Err(error_at(
                text,
                "shift.vertical",
                v,
                "a temperature sweep is shifted horizontally only: vertical = \"none\"",
            )
            .into());
        }
    }
    let kelvin_per_decade = ctx.q(
        "shift.per_decade.kelvin_per_decade",
        &per_decade.get_ref().kelvin_per_decade,
        Kind::TemperatureDifference,
    )?;
    let s = sweep.get_ref();
    let frequency = positive(
        ctx,
        "modulus.temperature_sweep.frequency",
        &s.frequency,
        Kind::AngularFrequency,
    )?;
    let path = ctx.path(s.table.get_ref());
    let referenced = |message: String| CompoundError::Referenced {
        path: path.display().to_string(),
        message,
    };
    let bytes = ctx
        .files
        .read(&path, MAX_TEXT_BYTES)
        .map_err(|e| referenced(e.to_string()))?;
    let table =
        read_temperature_sweep(&bytes, poisson_ratio).map_err(|e| referenced(e.to_string()))?;
    let lines = table.lines.clone();
    TemperatureSweep::new(
        table.abscissa,
        table.storage,
        table.loss,
        frequency,
        kelvin_per_decade,
        reference_temperature,
        extrapolation,
    )
    .map_err(|e| match e {
        MaterialError::BadPoint { index, reason } => referenced(format!(
            "line {}: {reason}",
            lines.get(index).copied().unwrap_or(0)
        )),
        other => CompoundError::Toml(error_at(
            text,
            "modulus.temperature_sweep",
            sweep,
            other.to_string(),
        )),
    })
}

fn positive(ctx: &Ctx<'_>, key: &str, v: &Spanned<Quantity>, kind: Kind) -> Result<f64, TomlError> {
    let x = ctx.q(key, v, kind)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(error_at(ctx.text, key, v, format!("{x} must be positive")))
    }
}

fn positive_number(text: &str, key: &str, v: &Spanned<f64>) -> Result<f64, TomlError> {
    let x = *v.get_ref();
    if x > 0.0 && x.is_finite() {
        Ok(x)
    } else {
        Err(error_at(
            text,
            key,
            v,
            format!("{x} must be positive and finite"),
        ))
    }
}

/// Comment prefix and delimiters of shift-factor tables.
const SHIFT_DIALECT: Dialect = Dialect {
    comments: &["#"],
    delimiters: &[Delimiter::Tab, Delimiter::Semicolon, Delimiter::Comma],
};

/// Parses a shift-factor table: a header `temperature [C|K], log10_aT` (comma, semicolon or
/// tab delimited, detected from the header as in `io::dma`; with a semicolon or a tab a
/// decimal comma is accepted), then rows. Returns temperatures in K and `log₁₀ a_T`.
fn parse_shift_table(text: &str) -> Result<(Vec<f64>, Vec<f64>), String> {
    let syntax = |e: SyntaxError| format!("line {}: {}", e.line, e.reason);
    let table = Table::open(text, SHIFT_DIALECT)
        .map_err(syntax)?
        .ok_or("no header line")?;
    let (hline, cols) = (table.header.line, table.header.fields.clone());
    let delimiter = table.delimiter;
    if cols.len() < 2 {
        return Err(format!(
            "line {hline}: header needs two columns: temperature [C], log10_aT"
        ));
    }
    let unit = cols[0]
        .rsplit_once('[')
        .map(|(_, u)| u.trim_end_matches(']').trim().to_string())
        .ok_or_else(|| {
            format!(
                "line {hline}: temperature column '{}' needs a unit: [C] or [K]",
                cols[0]
            )
        })?;
    let (mut t, mut a) = (Vec::new(), Vec::new());
    for row in table {
        let Record { line, fields: f } = row.map_err(syntax)?;
        if f.len() < 2 {
            return Err(format!("line {line}: expected 2 fields, found {}", f.len()));
        }
        let temperature = delimiter.number_text(&f[0]);
        let kelvin = crate::units::parse(&format!("{temperature} {unit}"), Kind::Temperature)
            .map_err(|e| format!("line {line}: {e}"))?;
        let shift: f64 = delimiter
            .number_text(&f[1])
            .parse()
            .map_err(|_| format!("line {line}: '{}' is not a number", f[1]))?;
        if !shift.is_finite() {
            return Err(format!("line {line}: '{}' is not finite", f[1]));
        }
        t.push(kelvin);
        a.push(shift);
    }
    Ok((t, a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::tolerance::{close, ALGEBRA};

    const EXAMPLE: &str = r#"
name = "example"
poisson_ratio = 0.5
[modulus]
zener = { relaxed = "3 MPa", unrelaxed = "3 GPa", relaxation_time = "1e-3 s" }
reference_temperature = "20 C"
[shift]
wlf = { c1 = 8.86, c2 = "101.6 K" }
"#;

    #[test]
    fn interface_example_parses() {
        let c = parse_compound(EXAMPLE, Path::new(".")).unwrap();
        assert_eq!(c.name(), "example");
        assert!(close(c.reference_temperature(), 293.15, ALGEBRA));
        let m = c.modulus(1e3, 293.15).unwrap();
        assert!(close(m.loss, (3e9 - 3e6) / 2.0, ALGEBRA));
    }

    /// Found by the `compound` fuzz target (2.3 million executions): WLF with c1 = 8086 gave
    /// log10 aT = 11 662 at -40 C, aT = inf and a NaN modulus returned as a value.
    #[test]
    fn a_shift_beyond_the_range_of_numbers_is_an_error_not_nan() {
        let c = parse_compound(&EXAMPLE.replace("c1 = 8.86", "c1 = 8086"), Path::new(".")).unwrap();
        for (temperature, rises) in [(233.15, true), (373.15, false)] {
            let e = c.modulus(1.0, temperature).unwrap_err().to_string();
            assert!(e.contains("log10 aT = ") && e.contains("beyond"), "{e}");
            assert_eq!(e.contains("log10 aT = -"), !rises, "{e}");
            assert!(c.log10_shift_factor(temperature).is_err());
        }
        // within +-300 decades the modulus is a number (the Zener's relaxed plateau here)
        let m = c.modulus(1.0, 295.15).unwrap();
        assert!(m.storage.is_finite() && m.loss.is_finite(), "{m:?}");
    }

    fn err(text: &str) -> String {
        parse_compound(text, Path::new("."))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn unknown_key_is_named_with_its_line() {
        let e = err(&EXAMPLE.replace(
            "poisson_ratio = 0.5",
            "poisson_ratio = 0.5\ncolour = \"red\"",
        ));
        assert!(e.contains("line 4") && e.contains("colour"), "{e}");
        let e = err(&EXAMPLE.replace("c1 = 8.86,", "c1 = 8.86, c3 = 1.0,"));
        assert!(e.contains("c3") && e.contains("line 8"), "{e}");
    }

    #[test]
    fn bare_temperature_is_refused() {
        let e = err(&EXAMPLE.replace("\"20 C\"", "20"));
        assert!(
            e.contains("modulus.reference_temperature")
                && e.contains("needs a unit")
                && e.contains("line 6"),
            "{e}"
        );
    }

    #[test]
    fn wrong_unit_and_bad_values_named() {
        let e = err(&EXAMPLE.replace("\"3 MPa\"", "\"3 m/s\""));
        assert!(
            e.contains("line 5") && e.contains("modulus.zener.relaxed"),
            "{e}"
        );
        let e = err(&EXAMPLE.replace("\"3 MPa\"", "\"-3 MPa\""));
        assert!(e.contains("line 5") && e.contains("relaxed modulus"), "{e}");
        let e = err(&EXAMPLE.replace("c1 = 8.86", "c1 = \"abc\""));
        assert!(e.contains("line 8"), "{e}");
        let e = err(&EXAMPLE.replace("[shift]\nwlf = { c1 = 8.86, c2 = \"101.6 K\" }", ""));
        assert!(e.contains("shift") && e.contains("missing"), "{e}");
        let e = err(&EXAMPLE.replace("poisson_ratio = 0.5", "poisson_ratio = 0.7"));
        assert!(e.contains("poisson_ratio") && e.contains("line 3"), "{e}");
    }

    #[test]
    fn shift_tables_in_each_delimiter() {
        let kelvin = |c: f64| c + 273.15;
        let (t, a) = parse_shift_table("temperature [C], log10_aT\n0, 2.5\n20, 0\n").unwrap();
        assert_eq!(
            (t.clone(), a.clone()),
            (vec![kelvin(0.0), kelvin(20.0)], vec![2.5, 0.0])
        );
        // Semicolons with decimal commas, quoted header cells, a comment and a blank line.
        let semicolon = "# DMA export\n\"temperature [C]\";\"log10_aT\"\n0;2,5\n\n20,0;0\n";
        assert_eq!(
            parse_shift_table(semicolon).unwrap(),
            (t.clone(), a.clone())
        );
        // Tabs, kelvin, decimal commas.
        let (tk, ak) =
            parse_shift_table("temperature [K]\tlog10_aT\n273,15\t2,5\n293,15\t0\n").unwrap();
        assert_eq!(ak, a);
        assert!(
            tk.iter().zip(&t).all(|(x, y)| close(*x, *y, 1e-12)),
            "{tk:?}"
        );
        // A short row names its source line; an unclosed quote too.
        let e = parse_shift_table("temperature [C], log10_aT\n0, 2.5\n\n# c\n20\n").unwrap_err();
        assert_eq!(e, "line 5: expected 2 fields, found 1");
        let e = parse_shift_table("temperature [C], log10_aT\n0,\"2.5\n20, 0\n").unwrap_err();
        assert!(e.starts_with("line 2: a quoted field is not closed"), "{e}");
        // In a comma table a quoted decimal comma is not a number.
        let e = parse_shift_table("temperature [C], log10_aT\n0, \"2,5\"\n").unwrap_err();
        assert_eq!(e, "line 2: '2,5' is not a number");
    }

    #[test]
    fn table_and_shift_files() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("dma.csv"),
            "frequency [Hz], E' [MPa], E'' [MPa]\n1, 8, 0.5\n10, 9, 0.7\n100, 12, 2\n",
        )
        .unwrap();
        std::fs::write(
            dir.path().join("shift.csv"),
            "temperature [C], log10_aT\n0, 2.5\n20, 0\n40, -2\n",
        )
        .unwrap();
        let text = r#"
[modulus]
table = "dma.csv"
reference_temperature = "20 C"
[shift]
table = "shift.csv"
"#;
        let c = parse_compound(text, dir.path()).unwrap();
        assert!(close(
            c.modulus(std::f64::consts::TAU * 10.0, 293.15)
                .unwrap()
                .storage,
            9e6,
            1e-12
        ));
        assert!(close(c.log10_shift_factor(273.15).unwrap(), 2.5, 1e-12));
        // an error in the referenced table names that file and line
        std::fs::write(
            dir.path().join("dma.csv"),
            "frequency [Hz], E' [MPa], E'' [MPa]\n1, 8, 0.5\n10, -9, 0.7\n",
        )
        .unwrap();
        let e = parse_compound(text, dir.path()).unwrap_err().to_string();
        assert!(e.contains("dma.csv: line 3"), "{e}");
    }

    const SWEEP_COMPOUND: &str = r#"
[modulus]
temperature_sweep = { table = "sweep.csv", frequency = "1 Hz" }
reference_temperature = "20 C"
[shift]
per_decade = { kelvin_per_decade = "8 K" }
"#;

    #[test]
    fn temperature_sweep_becomes_the_master_curve_by_the_per_decade_rule() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("sweep.csv"),
            "# 1 Hz sweep\ntemperature [C], E' [MPa], E'' [MPa]\n-20, 900, 300\n0, 60, 30\n\
             20, 9, 2\n60, 5, 0.5\n",
        )
        .unwrap();
        let c = parse_compound(SWEEP_COMPOUND, dir.path()).unwrap();
        let nodes = [
            (-20.0, 900e6, 300e6),
            (0.0, 60e6, 30e6),
            (20.0, 9e6, 2e6),
            (60.0, 5e6, 0.5e6),
        ];
        let one_hertz = std::f64::consts::TAU;
        for (t_c, e1, e2) in nodes {
            let t = t_c + 273.15;
            // at 1 Hz and the node's temperature: the measured value
            let m = c.modulus(one_hertz, t).unwrap();
            assert!(
                close(m.storage, e1, 1e-12) && close(m.loss, e2, 1e-12),
                "{t_c} C: {m:?}"
            );
            // at 20 C, the frequency 8 K per decade away: (20 C − T)/8 K decades above 1 Hz
            let omega = one_hertz * 10f64.powf((20.0 - t_c) / 8.0);
            let m = c.modulus(omega, 293.15).unwrap();
            assert!(
                close(m.storage, e1, 1e-12) && close(m.loss, e2, 1e-12),
                "{t_c} C: {m:?}"
            );
        }
        // colder than the sweep at 1 Hz: the glassy end held (default extrapolation)
        assert!(close(
            c.modulus(one_hertz, 233.15).unwrap().storage,
            900e6,
            1e-15
        ));
    }

    #[test]
    fn temperature_sweep_errors_name_the_key_or_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let header = "temperature [C], E' [MPa], E'' [MPa]\n";
        std::fs::write(
            dir.path().join("sweep.csv"),
            format!("{header}-20, 900, 300\n0, 60, 30\n"),
        )
        .unwrap();
        let e = |text: &str| parse_compound(text, dir.path()).unwrap_err().to_string();
        // another shift, or none
        let wlf = SWEEP_COMPOUND.replace(
            "per_decade = { kelvin_per_decade = \"8 K\" }",
            "wlf = { c1 = 8.86, c2 = \"101.6 K\" }",
        );
        let msg = e(&wlf);
        assert!(
            msg.contains("shift.per_decade") && msg.contains("found wlf") && msg.contains("line 3"),
            "{msg}"
        );
        let msg = e(
            &SWEEP_COMPOUND.replace("[shift]\nper_decade = { kelvin_per_decade = \"8 K\" }", "")
        );
        assert!(
            msg.contains("shift.per_decade") && msg.contains("found none"),
            "{msg}"
        );
        // a vertical shift, smoothing, a bad frequency
        let msg = e(&format!("{SWEEP_COMPOUND}vertical = \"entropic\"\n"));
        assert!(
            msg.contains("shift.vertical") && msg.contains("line 7"),
            "{msg}"
        );
        let msg = e(&SWEEP_COMPOUND.replace(
            "reference_temperature",
            "smooth = true\nreference_temperature",
        ));
        assert!(msg.contains("modulus.smooth"), "{msg}");
        let msg = e(&SWEEP_COMPOUND.replace("\"1 Hz\"", "\"1 MPa\""));
        assert!(msg.contains("modulus.temperature_sweep.frequency"), "{msg}");
        // a sweep and a table at once
        let msg = e(&SWEEP_COMPOUND.replace(
            "reference_temperature",
            "table = \"dma.csv\"\nreference_temperature",
        ));
        assert!(msg.contains("table, temperature_sweep"), "{msg}");
        // unsorted temperatures: the file and its line
        std::fs::write(
            dir.path().join("sweep.csv"),
            format!("{header}-20, 900, 300\n20, 9, 2\n0, 60, 30\n"),
        )
        .unwrap();
        let msg = e(SWEEP_COMPOUND);
        assert!(
            msg.contains("sweep.csv: line 4") && msg.contains("sort"),
            "{msg}"
        );
        // a master-curve table given as a sweep
        std::fs::write(
            dir.path().join("sweep.csv"),
            "frequency [Hz], E' [MPa], E'' [MPa]\n1, 8, 0.5\n10, 9, 0.7\n",
        )
        .unwrap();
        let msg = e(SWEEP_COMPOUND);
        assert!(
            msg.contains("sweep.csv: line 1") && msg.contains("no temperature column"),
            "{msg}"
        );
    }

    proptest::proptest! {
        /// Arbitrary text as a shift-factor table: a table or an error naming a line of the
        /// text, never a panic.
        #[test]
        fn shift_table_garbage_gives_an_error_never_a_panic(
            text in "(temperature \\[[CK]\\][,;\t] ?log10_aT\n)?[0-9eE.,;\t \"#+\\-\r\nCK]{0,120}",
        ) {
            let lines = text.split('\n').count();
            if let Err(e) = parse_shift_table(&text) {
                if let Some(line) = e.strip_prefix("line ").and_then(|r| r.split(':').next()) {
                    let line: usize = line.parse().unwrap();
                    proptest::prop_assert!(line >= 1 && line <= lines, "{} in {:?}", e, text);
                }
            }
        }
    }
}
