//! Friction measurements synthesised from a model with known parameters: its own μ times
//! `1 + ε N(0, 1)`, for round trips of [`super::fit_model`] (the parameters must come back
//! within their reported uncertainty). The engine's tests and the fit benchmark
//! (`benches/fit.rs`) take the same data from here.

use super::model_fit::{FreeParameter, FrictionObservation};
use super::FitError;
use crate::friction::{
    Catalog, Conditions, FrictionError, FrictionModel, ModelEntry, ModelOptions, OptionValue,
};
use crate::material::Compound;
use crate::numerics::grid::logspace;
use crate::scenario::parse_scenario;
use crate::surface::input::Surface;
use crate::surface::resolve_surface;
use crate::units::ZERO_CELSIUS;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::StandardNormal;
use std::path::Path;

/// A model's catalog example ([`ModelEntry::example`]) with `extra` lines added to its
/// `[models.NAME]` table: its fixed options, its compound and its surface.
pub fn catalog_example(
    entry: &ModelEntry,
    extra: &str,
) -> Result<(ModelOptions, Compound, Surface), FitError> {
    let text = format!(
        "{}\n{extra}\n[conditions]\nvelocities = [\"1 m/s\"]\ntemperatures = [\"20 C\"]\npressures = [\"0.3 MPa\"]\n",
        entry.example
    );
    let failure = |e: String| FitError::ModelFailure {
        point: None,
        message: format!("the example of model '{}': {e}", entry.name),
    };
    let scenario = parse_scenario(&text, Path::new("."), &Catalog::product())
        .map_err(|e| failure(e.to_string()))?;
    let compound = scenario
        .load_compound()
        .map_err(|e| failure(e.to_string()))?;
    let surface = resolve_surface(&scenario.surface).map_err(|e| failure(e.to_string()))?;
    let options = scenario
        .models
        .into_iter()
        .next()
        .map(|m| m.options)
        .unwrap_or_default();
    Ok((options, compound, surface))
}

/// Every velocity of `velocities` at each temperature of `temperatures_c` (°C, outer loop)
/// and the pressure `pressure` (Pa).
pub fn conditions_grid(
    velocities: &[f64],
    temperatures_c: &[f64],
    pressure: f64,
) -> Vec<Conditions> {
    temperatures_c
        .iter()
        .flat_map(|&t| {
            velocities
                .iter()
                .map(move |&v| Conditions::new(v, ZERO_CELSIUS + t, pressure))
        })
        .collect()
}

/// μ of `model` at each of `conditions`, times `1 + relative_noise · N(0, 1)`, the normal
/// deviates drawn in order from ChaCha20 seeded with `seed` (the same data on every
/// platform).
pub fn noisy_friction(
    model: &dyn FrictionModel,
    conditions: &[Conditions],
    relative_noise: f64,
    seed: u64,
) -> Result<Vec<FrictionObservation>, FrictionError> {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    conditions
        .iter()
        .map(|c| {
            let mu = model.evaluate(c)?.mu;
            let n: f64 = rng.sample(StandardNormal);
            Ok(FrictionObservation {
                conditions: *c,
                mu: mu * (1.0 + relative_noise * n),
            })
        })
        .collect()
}

/// [`noisy_friction`] of `entry` prepared with `options` for `compound` and `surface`.
pub fn measured_friction(
    entry: &ModelEntry,
    options: &ModelOptions,
    compound: &Compound,
    surface: &Surface,
    conditions: &[Conditions],
    relative_noise: f64,
    seed: u64,
) -> Result<Vec<FrictionObservation>, FitError> {
    let failure = |e: FrictionError| FitError::ModelFailure {
        point: None,
        message: e.to_string(),
    };
    let model = (entry.build)(options, compound, surface).map_err(failure)?;
    noisy_friction(model.as_ref(), conditions, relative_noise, seed).map_err(failure)
}

/// The Persson round trip of issue 22: the Persson model of its catalog example
/// (sbr_tread on the self-affine road) without flash heating, with Persson's shear law for
/// the adhesive term, at 20 velocities (1e-7 to 1 m/s) × 3 temperatures (0, 20, 40 °C) and
/// 0.3 MPa, with the parameters of [`Self::TRUTH`] and 3 % noise.
#[derive(Debug, Clone)]
pub struct PerssonRoundTrip {
    /// The catalog entry of `persson`.
    pub entry: ModelEntry,
    /// The example's compound.
    pub compound: Compound,
    /// The example's surface.
    pub surface: Surface,
    /// The example's options with `flash = false` and `adhesion = "persson"` (none of
    /// [`Self::TRUTH`] among them).
    pub options: ModelOptions,
    /// The 60 measured points.
    pub data: Vec<FrictionObservation>,
}

impl PerssonRoundTrip {
    /// The parameters that made the data: q1 (1/m), τ_f0 (Pa), v0 (m/s) and the width c.
    pub const TRUTH: [(&'static str, f64); 4] = [
        ("q1", 2e5),
        ("adhesion_peak_shear_stress", 4e6),
        ("adhesion_peak_velocity", 1e-3),
        ("adhesion_width", 0.08),
    ];

    /// The relative noise of the data.
    pub const NOISE: f64 = 0.03;

    /// The data drawn with noise seed `seed`.
    pub fn new(seed: u64) -> Result<Self, FitError> {
        let entry = Catalog::product()
            .get("persson")
            .copied()
            .map_err(|e| FitError::BadParameter(e.to_string()))?;
        let (mut options, compound, surface) = catalog_example(&entry, "adhesion = \"persson\"")?;
        options.set("flash", OptionValue::Bool(false));
        let truth = with_truth(options.clone(), &Self::TRUTH.map(|(name, _)| name));
        let conditions = conditions_grid(&logspace(1e-7, 1.0, 20), &[0.0, 20.0, 40.0], 3e5);
        let data = measured_friction(
            &entry,
            &truth,
            &compound,
            &surface,
            &conditions,
            Self::NOISE,
            seed,
        )?;
        Ok(Self {
            entry,
            compound,
            surface,
            options,
            data,
        })
    }

    /// The options with the parameters named in `held` at their true values (the others
    /// are left to a fit).
    pub fn holding(&self, held: &[&str]) -> ModelOptions {
        with_truth(self.options.clone(), held)
    }

    /// The three-parameter fit of issue 22's speed target: q1 started at 5e5 1/m within
    /// [1e4, 1e6] 1/m, τ_f0 at 1 MPa, v0 at 1e-2 m/s; the width is held at its true value.
    pub fn three_parameters(&self) -> (ModelOptions, Vec<FreeParameter>) {
        (
            self.holding(&["adhesion_width"]),
            vec![
                FreeParameter::new("q1", 5e5).within(1e4, 1e6),
                FreeParameter::new("adhesion_peak_shear_stress", 1e6),
                FreeParameter::new("adhesion_peak_velocity", 1e-2),
            ],
        )
    }
}

/// `options` with the parameters `names` of [`PerssonRoundTrip::TRUTH`] set.
fn with_truth(mut options: ModelOptions, names: &[&str]) -> ModelOptions {
    for (name, value) in PerssonRoundTrip::TRUTH {
        if names.contains(&name) {
            options.set(name, OptionValue::Number(value));
        }
    }
    options
}
