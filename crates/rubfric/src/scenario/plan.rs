//! Execution of a scenario: the prepared models, the chunks of work and their results.
//!
//! A [`Plan`] holds one prepared model per (model, swept-parameter combination), called an
//! [`Instance`], and the list of [`Chunk`]s: one velocity sweep at one temperature, pressure
//! (and standstill time) for one instance. A chunk is the unit of parallel work, of
//! progress and of resumption; its results ([`ChunkValues`]) are plain numbers so that the
//! caller can journal them exactly.
//!
//! Order is fixed: instances in scenario order (models in file order, then the cartesian
//! product of the swept values, first axis slowest), then temperature, pressure, standstill
//! time, and velocity fastest. Each chunk is computed by the same code whatever the number
//! of threads, so a parallel run gives the same numbers, bit for bit, as a serial one.
//!
//! The engine stays silent: [`Plan::run`] reports each finished chunk to a callback (the
//! CLI draws a progress bar and writes its journal there) and stops early when a
//! cancellation flag is raised.
//!
//! A point a model cannot give (outside its range, a failed solve, a result that is not a
//! finite number) does not stop the run: its [`PointValues`] carry no numbers and a
//! `status` with the reason, and the other points and models go on. Standstill times apply
//! only to models of static friction (their catalog entry says so); the other models get
//! one chunk per temperature and pressure.

use super::band::Uncertainty;
use super::file::{Scenario, SweepAxis};
use crate::friction::{Catalog, CatalogError, ModelBuilder, ModelOptions, OptionValue};
use crate::friction::{Conditions, FrictionModel, FrictionResult, PointResult, Sweep};
use crate::material::Compound;
use crate::surface::Surface;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// One prepared model: a catalog model with one combination of swept values.
pub struct Instance {
    /// Catalog name of the model.
    pub model: String,
    /// The value of each sweep axis (in [`Plan::sweep`] order); `None` where the axis does
    /// not apply to this model.
    pub parameters: Vec<Option<OptionValue>>,
    /// Model name, plus the swept values when there are any (`persson q1=1e6`).
    pub label: String,
    /// Contribution names, in result order.
    pub contribution_names: Vec<&'static str>,
    /// Diagnostic names, in result order.
    pub diagnostic_names: Vec<&'static str>,
    /// `true` for a model of static friction: it is run at every standstill time.
    pub static_friction: bool,
    prepared: Box<dyn FrictionModel>,
    /// The uncertainty of its options and the perturbed models of its band, if it has one.
    band: Option<InstanceBand>,
}

/// The band of an instance: the uncertainty and one prepared model per perturbation
/// ([`Uncertainty::perturbations`] order).
struct InstanceBand {
    uncertainty: Uncertainty,
    perturbations: Vec<Vec<f64>>,
    models: Vec<Box<dyn FrictionModel>>,
}

impl Instance {
    /// Prepares catalog model `model` with validated `options` on its own (no sweep): the
    /// label is the model name.
    pub fn prepare(
        catalog: &Catalog,
        model: &str,
        options: &ModelOptions,
        compound: &Compound,
        surface: &Surface,
    ) -> Result<Self, CatalogError> {
        let prepared = catalog.build(model, options, compound, surface)?;
        Self::of(
            catalog,
            model.to_string(),
            Vec::new(),
            model.to_string(),
            prepared,
        )
    }

    fn of(
        catalog: &Catalog,
        model: String,
        parameters: Vec<Option<OptionValue>>,
        label: String,
        prepared: Box<dyn FrictionModel>,
    ) -> Result<Self, CatalogError> {
        Ok(Self {
            contribution_names: prepared.contribution_names(),
            diagnostic_names: prepared.diagnostic_names(),
            static_friction: catalog.get(&model)?.static_friction,
            model,
            parameters,
            label,
            prepared,
            band: None,
        })
    }

    /// The uncertainty of the instance's options, if it draws a band.
    pub fn uncertainty(&self) -> Option<&Uncertainty> {
        self.band.as_ref().map(|b| &b.uncertainty)
    }

    /// The band at each point of `sweep`, whose central values are `central` (module
    /// [`super::band`]); `None` without an uncertainty. The perturbed models are evaluated
    /// on the same sweep as the central one, in parallel, and combined in a fixed order.
    pub fn evaluate_band(
        &self,
        sweep: &Sweep<'_>,
        central: &[PointValues],
    ) -> Option<Vec<BandValues>> {
        let band = self.band.as_ref()?;
        let perturbed: Vec<Vec<Result<f64, String>>> = band
            .models
            .par_iter()
            .map(|m| {
                let results = m.evaluate_sweep(sweep);
                (0..sweep.velocities.len())
                    .map(|k| match results.get(k) {
                        Some(Ok(r)) if r.mu.is_finite() => Ok(r.mu),
                        Some(Ok(r)) => Err(format!("mu = {}", r.mu)),
                        Some(Err(e)) => Err(e.to_string()),
                        None => Err("the model returned fewer results than velocities".into()),
                    })
                    .collect()
            })
            .collect();
        Some(
            central
                .iter()
                .enumerate()
                .map(|(k, point)| {
                    if !point.is_ok() {
                        return BandValues::none();
                    }
                    let mut mu = Vec::with_capacity(perturbed.len());
                    for (p, values) in perturbed.iter().enumerate() {
                        match &values[k] {
                            Ok(m) => mu.push(*m),
                            Err(reason) => {
                                return BandValues::missing(format!(
                                    "no band: the model with {} gives no result here: {reason}",
                                    band.uncertainty.describe(&band.perturbations[p])
                                ))
                            }
                        }
                    }
                    match band.uncertainty.band_of(point.mu, &mu) {
                        Ok((low, high)) if low.is_finite() && high.is_finite() => BandValues {
                            low,
                            high,
                            status: None,
                        },
                        Ok((low, high)) => BandValues::missing(format!(
                            "no band: its ends are not finite ({low}, {high})"
                        )),
                        Err(reason) => BandValues::missing(format!("no band: {reason}")),
                    }
                })
                .collect(),
        )
    }

    /// The prepared model.
    pub fn model(&self) -> &dyn FrictionModel {
        self.prepared.as_ref()
    }

    /// The values of one velocity sweep. A point the model cannot give gets a status; an
    /// error is returned only when the model breaks its contract (results that do not
    /// match the velocities or its declared names).
    pub fn evaluate(&self, sweep: &Sweep<'_>) -> Result<Vec<PointValues>, PointError> {
        let instance = self;
        let fail = |velocity: f64, message: String| PointError {
            label: instance.label.clone(),
            velocity,
            temperature: sweep.temperature,
            pressure: sweep.pressure,
            message,
        };
        let results = instance.prepared.evaluate_sweep(sweep);
        if results.len() != sweep.velocities.len() {
            return Err(fail(
                sweep.velocities.first().copied().unwrap_or(f64::NAN),
                format!(
                    "the model returned {} results for {} velocities",
                    results.len(),
                    sweep.velocities.len()
                ),
            ));
        }
        let mut points = Vec::with_capacity(results.len());
        for (&v, r) in sweep.velocities.iter().zip(results) {
            if let Ok(r) = &r {
                let names: Vec<&str> = r.contributions.iter().map(|c| c.name).collect();
                if names != instance.contribution_names {
                    return Err(fail(
                        v,
                        format!(
                            "contributions {names:?} differ from the declared {:?}",
                            instance.contribution_names
                        ),
                    ));
                }
                let names: Vec<&str> = r.diagnostics.iter().map(|d| d.name).collect();
                if names != instance.diagnostic_names {
                    return Err(fail(
                        v,
                        format!(
                            "diagnostics {names:?} differ from the declared {:?}",
                            instance.diagnostic_names
                        ),
                    ));
                }
            }
            points.push(point_values(instance, r));
        }
        Ok(points)
    }

    /// The values at any list of points, in their order. Points of one temperature,
    /// pressure and standstill time form velocity sweeps (in the order the points come, at
    /// most [`POINTS_PER_SWEEP`] velocities each), computed on the current rayon pool. Each
    /// point is computed by the same code as in a [`Plan`]'s chunk, whatever the sweep it
    /// lands in, so the numbers are those of a scenario with the same conditions.
    pub fn evaluate_points(&self, points: &[Conditions]) -> Result<Vec<PointValues>, PointError> {
        type Key = (u64, u64, Option<u64>);
        let key = |c: &Conditions| -> Key {
            (
                c.temperature.to_bits(),
                c.pressure.to_bits(),
                c.standstill_time.map(f64::to_bits),
            )
        };
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut group_of: std::collections::HashMap<Key, usize> = Default::default();
        for (i, c) in points.iter().enumerate() {
            let g = *group_of.entry(key(c)).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[g].push(i);
        }
        let pieces: Vec<&[usize]> = groups
            .iter()
            .flat_map(|g| g.chunks(POINTS_PER_SWEEP))
            .collect();
        let computed: Vec<Result<Vec<PointValues>, PointError>> = pieces
            .par_iter()
            .map(|piece| {
                let first = points[piece[0]];
                let velocities: Vec<f64> = piece.iter().map(|&i| points[i].velocity).collect();
                self.evaluate(&Sweep {
                    velocities: &velocities,
                    temperature: first.temperature,
                    pressure: first.pressure,
                    standstill_time: first.standstill_time,
                })
            })
            .collect();
        let mut out: Vec<(usize, PointValues)> = Vec::with_capacity(points.len());
        for (piece, values) in pieces.iter().zip(computed) {
            out.extend(piece.iter().copied().zip(values?));
        }
        out.sort_unstable_by_key(|(i, _)| *i);
        Ok(out.into_iter().map(|(_, v)| v).collect())
    }
}

/// Most velocities of one sweep in [`Instance::evaluate_points`]: enough to share the work
/// of a sweep (one temperature shift, work buffers), small enough to spread a long sweep
/// over the threads; even, so that models that pair velocities pair them as in one sweep.
pub const POINTS_PER_SWEEP: usize = 64;

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("label", &self.label)
            .finish()
    }
}

/// One unit of work: a velocity sweep for one instance at one temperature, pressure and
/// standstill time (indices into the scenario's condition lists).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Chunk {
    /// Index into [`Plan::instances`].
    pub instance: usize,
    /// Index into the temperatures.
    pub temperature: usize,
    /// Index into the pressures.
    pub pressure: usize,
    /// Index into the standstill times (`None` when the scenario has none).
    pub standstill: Option<usize>,
}

/// The result at one point, as plain numbers (names come from the [`Instance`]). A value
/// that does not exist is NaN (written as an empty cell): the area ratio of a model
/// without one, a diagnostic that does not apply, every number of a failed point.
#[derive(Debug, Clone, PartialEq)]
pub struct PointValues {
    /// Total friction coefficient.
    pub mu: f64,
    /// Contributions, in the order of [`Instance::contribution_names`].
    pub contributions: Vec<f64>,
    /// `A/A₀`; NaN (an empty cell) where the model gives no contact area.
    pub area_ratio: f64,
    /// Diagnostics, in the order of [`Instance::diagnostic_names`]; NaN (an empty cell)
    /// where one does not apply to the point.
    pub diagnostics: Vec<f64>,
    /// Why the model gave no result here; `None` for a result.
    pub status: Option<String>,
}

impl PointValues {
    /// A point without a result, for a model with `contributions` contributions and
    /// `diagnostics` diagnostics.
    pub fn failed(reason: impl Into<String>, contributions: usize, diagnostics: usize) -> Self {
        Self {
            mu: f64::NAN,
            contributions: vec![f64::NAN; contributions],
            area_ratio: f64::NAN,
            diagnostics: vec![f64::NAN; diagnostics],
            status: Some(reason.into()),
        }
    }

    /// `true` when the model gave a result.
    pub fn is_ok(&self) -> bool {
        self.status.is_none()
    }
}

/// The band of μ at one point ([`super::band`]). A point without a central result has
/// no band and no band status (its [`PointValues::status`] says why); a point where a
/// perturbed model gives no result has no band and the reason in `status`.
#[derive(Debug, Clone, PartialEq)]
pub struct BandValues {
    /// Lower end of the band; NaN where there is none.
    pub low: f64,
    /// Upper end of the band; NaN where there is none.
    pub high: f64,
    /// Why there is no band though the central model gives a result.
    pub status: Option<String>,
}

impl BandValues {
    /// No band, because the central model gives no result.
    pub fn none() -> Self {
        Self {
            low: f64::NAN,
            high: f64::NAN,
            status: None,
        }
    }

    /// No band, for `reason`.
    pub fn missing(reason: impl Into<String>) -> Self {
        Self {
            low: f64::NAN,
            high: f64::NAN,
            status: Some(reason.into()),
        }
    }
}

/// The results of one chunk, one entry per velocity.
#[derive(Debug, Clone, PartialEq)]
pub struct ChunkValues {
    /// One per velocity, in velocity order.
    pub points: Vec<PointValues>,
    /// The band at each point, for an instance with an uncertainty; `None` otherwise.
    pub bands: Option<Vec<BandValues>>,
}

impl ChunkValues {
    /// The points without a result, with their velocity index.
    pub fn failures(&self) -> impl Iterator<Item = (usize, &str)> {
        self.points
            .iter()
            .enumerate()
            .filter_map(|(k, p)| p.status.as_deref().map(|s| (k, s)))
    }
}

/// A model broke its contract at a point (results that do not match its declared names).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{label} at v = {velocity:e} m/s, T = {temperature} K, p = {pressure:e} Pa: {message}")]
pub struct PointError {
    /// Instance label.
    pub label: String,
    /// Velocity, m/s (the first of the chunk when the failure is not tied to one point).
    pub velocity: f64,
    /// Temperature, K.
    pub temperature: f64,
    /// Pressure, Pa.
    pub pressure: f64,
    /// What went wrong.
    pub message: String,
}

/// Why a plan cannot be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// A model could not be prepared.
    #[error(transparent)]
    Catalog(#[from] CatalogError),
    /// A perturbed model of a band could not be prepared.
    #[error("{0}")]
    Band(String),
}

/// Why a run stopped before every chunk was done.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RunError {
    /// The cancellation flag was raised; `completed` chunks finished (and were reported).
    #[error("interrupted after {completed} of {pending} pending chunks")]
    Cancelled { completed: usize, pending: usize },
    /// A point failed.
    #[error(transparent)]
    Point(#[from] PointError),
    /// The callback refused a chunk (e.g. its journal could not be written).
    #[error("{0}")]
    Callback(String),
}

/// The size of a scenario's plan, counted from the scenario alone, before any model is
/// prepared or any list is built (a caller refuses a grid too large for it here). Counts
/// saturate at `u64::MAX`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanSize {
    /// Instances: models times the swept combinations that apply to each.
    pub instances: u64,
    /// Chunks (one velocity sweep each).
    pub chunks: u64,
    /// Velocities per chunk.
    pub velocities: u64,
    /// Points: chunks times velocities.
    pub points: u64,
    /// Numbers of the results: per point, `mu`, the area ratio, the contributions and the
    /// diagnostics of its model.
    pub values: u64,
}

impl PlanSize {
    /// The size [`Plan::new`] would give `scenario` (a model not in `catalog` counts as one
    /// without contributions: `Plan::new` refuses it).
    pub fn of(scenario: &Scenario, catalog: &Catalog) -> Self {
        let c = &scenario.conditions;
        let count = |n: usize| n as u64;
        let velocities = count(c.velocities.len());
        let mut size = PlanSize {
            instances: 0,
            chunks: 0,
            velocities,
            points: 0,
            values: 0,
        };
        for choice in &scenario.models {
            let entry = catalog.get(&choice.name).ok();
            let combinations = scenario
                .sweep
                .iter()
                .filter(|axis| axis.models.contains(&choice.name))
                .fold(1u64, |n, axis| n.saturating_mul(count(axis.values.len())));
            let standstills = match entry {
                Some(e) if e.static_friction && !c.standstill_times.is_empty() => {
                    count(c.standstill_times.len())
                }
                _ => 1,
            };
            let chunks = combinations
                .saturating_mul(count(c.temperatures.len()))
                .saturating_mul(count(c.pressures.len()))
                .saturating_mul(standstills);
            let points = chunks.saturating_mul(velocities);
            let width = entry.map_or(2, |e| 2 + e.contributions.len() + e.diagnostics.len());
            size.instances = size.instances.saturating_add(combinations);
            size.chunks = size.chunks.saturating_add(chunks);
            size.points = size.points.saturating_add(points);
            size.values = size
                .values
                .saturating_add(points.saturating_mul(count(width)));
        }
        size
    }
}

/// A prepared scenario: models built, work split into chunks.
#[derive(Debug)]
pub struct Plan {
    /// Velocities, m/s.
    pub velocities: Vec<f64>,
    /// Temperatures, K.
    pub temperatures: Vec<f64>,
    /// Pressures, Pa.
    pub pressures: Vec<f64>,
    /// Standstill times, s (empty for none).
    pub standstill_times: Vec<f64>,
    /// Sweep axes.
    pub sweep: Vec<SweepAxis>,
    /// Prepared models.
    pub instances: Vec<Instance>,
    /// Chunks, in output order.
    pub chunks: Vec<Chunk>,
}

/// The plain numbers of one outcome; a failure, or a result whose friction coefficient,
/// contributions or area ratio are not finite numbers, becomes a point with a status.
fn point_values(instance: &Instance, outcome: PointResult) -> PointValues {
    let failed = |reason: String| {
        PointValues::failed(
            reason,
            instance.contribution_names.len(),
            instance.diagnostic_names.len(),
        )
    };
    let r: FrictionResult = match outcome {
        Ok(r) => r,
        Err(e) => return failed(e.to_string()),
    };
    if !r.mu.is_finite() {
        return failed(format!("the model returned mu = {}", r.mu));
    }
    if let Some(c) = r.contributions.iter().find(|c| !c.value.is_finite()) {
        return failed(format!("the model returned mu_{} = {}", c.name, c.value));
    }
    if let Some(a) = r.area_ratio.filter(|a| !a.is_finite()) {
        return failed(format!("the model returned area_ratio = {a}"));
    }
    PointValues {
        mu: r.mu,
        contributions: r.contributions.iter().map(|c| c.value).collect(),
        area_ratio: r.area_ratio.unwrap_or(f64::NAN),
        diagnostics: r.diagnostics.iter().map(|d| d.value).collect(),
        status: None,
    }
}

/// Every combination of the sweep values that apply to `model` (first axis slowest).
fn combinations(sweep: &[SweepAxis], model: &str) -> Vec<Vec<Option<OptionValue>>> {
    let mut combos: Vec<Vec<Option<OptionValue>>> = vec![Vec::new()];
    for axis in sweep {
        if axis.models.iter().any(|m| m == model) {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    axis.values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push(Some(v.clone()));
                        c
                    })
                })
                .collect();
        } else {
            for c in &mut combos {
                c.push(None);
            }
        }
    }
    combos
}

impl Plan {
    /// Prepares every model (in parallel on the current rayon pool) and lists the chunks.
    pub fn new(
        scenario: &Scenario,
        catalog: &Catalog,
        compound: &Compound,
        surface: &Surface,
    ) -> Result<Self, PlanError> {
        let mut wanted: Vec<(String, ModelOptions, Vec<Option<OptionValue>>, String)> = Vec::new();
        for choice in &scenario.models {
            for combo in combinations(&scenario.sweep, &choice.name) {
                let mut options = choice.options.clone();
                let mut label = choice.name.clone();
                for (axis, value) in scenario.sweep.iter().zip(&combo) {
                    if let Some(v) = value {
                        options.set(axis.parameter.clone(), v.clone());
                        label.push_str(&format!(" {}={v}", axis.parameter));
                    }
                }
                wanted.push((choice.name.clone(), options, combo, label));
            }
        }
        // One builder per model of the scenario for every preparation of it (the swept
        // values, the perturbations of its band): it keeps what does not depend on the
        // options (Persson's angular tables) and gives the models a preparation from
        // scratch gives, to the last bit ([`ModelBuilder`]).
        let mut builders: Vec<(&str, Box<dyn ModelBuilder + '_>)> = Vec::new();
        for choice in &scenario.models {
            if !builders.iter().any(|(name, _)| *name == choice.name) {
                let entry = catalog.get(&choice.name)?;
                builders.push((&choice.name, entry.builder(compound, surface)));
            }
        }
        let prepare = |name: &str, options: &ModelOptions| {
            let (_, builder) = builders
                .iter()
                .find(|(n, _)| *n == name)
                .unwrap_or_else(|| unreachable!("a builder per model of the scenario"));
            builder
                .build(options)
                .map_err(|source| CatalogError::Build {
                    name: name.to_string(),
                    source,
                })
        };
        let built: Vec<Result<Box<dyn FrictionModel>, CatalogError>> = wanted
            .par_iter()
            .map(|(name, options, _, _)| prepare(name, options))
            .collect();
        // the perturbed models of every band, in instance order
        let uncertainties: Vec<Option<&Uncertainty>> = wanted
            .iter()
            .map(|(name, ..)| {
                scenario
                    .models
                    .iter()
                    .find(|m| &m.name == name)
                    .and_then(|m| m.uncertainty.as_ref())
            })
            .collect();
        let perturbed: Vec<(usize, Vec<f64>, ModelOptions)> = wanted
            .iter()
            .zip(&uncertainties)
            .enumerate()
            .flat_map(|(i, ((_, options, _, _), u))| {
                u.map(|u| u.perturbations())
                    .unwrap_or_default()
                    .into_iter()
                    .map(move |values| {
                        let mut o = options.clone();
                        for (option, &x) in u.iter().flat_map(|u| &u.options).zip(&values) {
                            o.set(option.spec.name, OptionValue::Number(x));
                        }
                        (i, values, o)
                    })
            })
            .collect();
        let built_perturbed: Vec<Result<Box<dyn FrictionModel>, CatalogError>> = perturbed
            .par_iter()
            .map(|(i, _, options)| prepare(&wanted[*i].0, options))
            .collect();
        let mut bands: Vec<Option<InstanceBand>> = uncertainties
            .iter()
            .map(|u| {
                u.map(|u| InstanceBand {
                    uncertainty: u.clone(),
                    perturbations: Vec::new(),
                    models: Vec::new(),
                })
            })
            .collect();
        for ((i, values, _), b) in perturbed.into_iter().zip(built_perturbed) {
            let band = bands[i].as_mut().unwrap_or_else(|| unreachable!());
            let model = b.map_err(|e| {
                PlanError::Band(format!(
                    "{}: uncertainty: the model with {} cannot be prepared: {e}",
                    wanted[i].3,
                    band.uncertainty.describe(&values)
                ))
            })?;
            band.perturbations.push(values);
            band.models.push(model);
        }
        let mut instances = Vec::with_capacity(wanted.len());
        for (((model, _, parameters, label), b), band) in wanted.into_iter().zip(built).zip(bands) {
            let mut instance = Instance::of(catalog, model, parameters, label, b?)?;
            instance.band = band;
            instances.push(instance);
        }
        let c = &scenario.conditions;
        let mut chunks = Vec::new();
        for (instance, model) in instances.iter().enumerate() {
            let standstills: Vec<Option<usize>> =
                if c.standstill_times.is_empty() || !model.static_friction {
                    vec![None]
                } else {
                    (0..c.standstill_times.len()).map(Some).collect()
                };
            for temperature in 0..c.temperatures.len() {
                for pressure in 0..c.pressures.len() {
                    for &standstill in &standstills {
                        chunks.push(Chunk {
                            instance,
                            temperature,
                            pressure,
                            standstill,
                        });
                    }
                }
            }
        }
        Ok(Self {
            velocities: c.velocities.clone(),
            temperatures: c.temperatures.clone(),
            pressures: c.pressures.clone(),
            standstill_times: c.standstill_times.clone(),
            sweep: scenario.sweep.clone(),
            instances,
            chunks,
        })
    }

    /// Number of points (rows of the results table).
    pub fn point_count(&self) -> usize {
        self.chunks.len() * self.velocities.len()
    }

    /// Computes chunk `index`. A point the model cannot give gets a status; an error is
    /// returned only when the model breaks its contract (results that do not match the
    /// velocities or its declared names).
    pub fn evaluate_chunk(&self, index: usize) -> Result<ChunkValues, PointError> {
        let chunk = self.chunks[index];
        let sweep = Sweep {
            velocities: &self.velocities,
            temperature: self.temperatures[chunk.temperature],
            pressure: self.pressures[chunk.pressure],
            standstill_time: chunk.standstill.map(|s| self.standstill_times[s]),
        };
        let instance = &self.instances[chunk.instance];
        let points = instance.evaluate(&sweep)?;
        let bands = instance.evaluate_band(&sweep, &points);
        Ok(ChunkValues { points, bands })
    }

    /// Computes the `pending` chunks on the current rayon pool (install a pool to choose
    /// the number of threads) and returns their values in `pending` order.
    ///
    /// `on_chunk(index, values)` is called from the worker threads as each chunk finishes;
    /// an error from it stops the run. When `cancel` is raised no new chunk starts, chunks
    /// in flight finish (and are reported), and the run returns [`RunError::Cancelled`].
    /// When several chunks fail, the error of the first in output order is returned.
    pub fn run(
        &self,
        pending: &[usize],
        cancel: &AtomicBool,
        on_chunk: &(dyn Fn(usize, &ChunkValues) -> Result<(), String> + Sync),
    ) -> Result<Vec<ChunkValues>, RunError> {
        let failed = AtomicBool::new(false);
        let outcomes: Vec<Option<Result<ChunkValues, RunError>>> = pending
            .par_iter()
            .map(|&index| {
                if cancel.load(Ordering::SeqCst) || failed.load(Ordering::SeqCst) {
                    return None;
                }
                let outcome =
                    self.evaluate_chunk(index)
                        .map_err(RunError::from)
                        .and_then(|values| {
                            on_chunk(index, &values).map_err(RunError::Callback)?;
                            Ok(values)
                        });
                if outcome.is_err() {
                    failed.store(true, Ordering::SeqCst);
                }
                Some(outcome)
            })
            .collect();
        let mut values = Vec::with_capacity(pending.len());
        let mut completed = 0;
        let mut cancelled = false;
        for outcome in outcomes {
            match outcome {
                Some(Ok(v)) => {
                    completed += 1;
                    values.push(v);
                }
                Some(Err(e)) => return Err(e),
                None => cancelled = true,
            }
        }
        if cancelled {
            return Err(RunError::Cancelled {
                completed,
                pending: pending.len(),
            });
        }
        Ok(values)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    //! A closed-form test model and the runner's invariants. The model is test-only: it
    //! exercises the runner, it is not a friction model of the product.
    use super::*;
    use crate::friction::{Contribution, Diagnostic, FrictionError};
    use crate::friction::{ModelEntry, OptionSpec};
    use crate::scenario::{parse_scenario, results::ResultsTable};
    use crate::units::Kind;
    use std::path::Path;
    use std::sync::atomic::AtomicUsize;

    /// μ(v, T, p) in closed form: a log-normal "hysteresis" bump in log10 v shifted by
    /// 0.1 decade per kelvin, times (q1/1e6)^0.1, plus an "adhesion" term p^(-1/3).
    pub(crate) struct ClosedForm {
        pub q1: f64,
        pub amplitude: f64,
    }

    impl ClosedForm {
        pub fn hysteresis(&self, v: f64, t: f64) -> f64 {
            let x = v.log10() + 0.1 * (t - 293.15) + 2.0;
            self.amplitude * (-x * x / 8.0).exp() * (self.q1 / 1e6).powf(0.1)
        }
        pub fn adhesion(p: f64) -> f64 {
            0.2 * (p / 1e5).powf(-1.0 / 3.0)
        }
    }

    impl FrictionModel for ClosedForm {
        fn name(&self) -> &'static str {
            "closed-form"
        }
        fn contribution_names(&self) -> Vec<&'static str> {
            vec!["hysteresis", "adhesion"]
        }
        fn diagnostic_names(&self) -> Vec<&'static str> {
            vec!["shifted_log10_velocity"]
        }
        fn evaluate(&self, c: &Conditions) -> Result<FrictionResult, FrictionError> {
            c.validate()?;
            if c.velocity > 1e3 {
                return Err(FrictionError::Numerics("test failure above 1 km/s".into()));
            }
            let h = self.hysteresis(c.velocity, c.temperature);
            let a = Self::adhesion(c.pressure);
            Ok(FrictionResult {
                mu: h + a,
                contributions: vec![
                    Contribution {
                        name: "hysteresis",
                        value: h,
                    },
                    Contribution {
                        name: "adhesion",
                        value: a,
                    },
                ],
                area_ratio: Some(c.pressure / (c.pressure + 1e6)),
                diagnostics: vec![Diagnostic {
                    name: "shifted_log10_velocity",
                    value: c.velocity.log10() + 0.1 * (c.temperature - 293.15),
                }],
            })
        }
    }

    /// A second test model with a different contribution, for the column union.
    struct Constant;
    impl FrictionModel for Constant {
        fn name(&self) -> &'static str {
            "constant"
        }
        fn contribution_names(&self) -> Vec<&'static str> {
            vec!["coulomb"]
        }
        fn diagnostic_names(&self) -> Vec<&'static str> {
            Vec::new()
        }
        fn evaluate(&self, c: &Conditions) -> Result<FrictionResult, FrictionError> {
            c.validate()?;
            Ok(FrictionResult {
                mu: 0.5,
                contributions: vec![Contribution {
                    name: "coulomb",
                    value: 0.5,
                }],
                area_ratio: Some(1.0),
                diagnostics: Vec::new(),
            })
        }
    }

    pub(crate) fn test_catalog() -> Catalog {
        const OPTIONS: &[OptionSpec] = &[
            OptionSpec::quantity("q1", Kind::Wavevector, "cut-off"),
            OptionSpec::number("amplitude", "bump height"),
        ];
        Catalog::from_entries(vec![
            ModelEntry {
                name: "closed-form",
                summary: "test model",
                requires: &[],
                contributions: &["hysteresis", "adhesion"],
                diagnostics: &["shifted_log10_velocity"],
                static_friction: false,
                options: OPTIONS,
                example: "",
                builder: None,
                build: |o, _, _| {
                    Ok(Box::new(ClosedForm {
                        q1: o.number("q1").unwrap_or(1e6),
                        amplitude: o.number("amplitude").unwrap_or(1.0),
                    }))
                },
            },
            ModelEntry {
                name: "constant",
                summary: "test",
                requires: &[],
                contributions: &["coulomb"],
                diagnostics: &[],
                static_friction: false,
                options: &[],
                example: "",
                builder: None,
                build: |_, _, _| Ok(Box::new(Constant)),
            },
        ])
    }

    pub(crate) const SCENARIO: &str = r#"
compound = "builtin:sbr_tread"
[surface]
kluppel = { fractal_dimension = 2.14, xi_perp = "0.81 mm", xi_par = "3.87 mm" }
[conditions]
velocities = "1e-6 m/s:10 m/s:36"
temperatures = ["0 C", "20 C", "40 C", "60 C"]
pressures = ["0.1 MPa", "0.3 MPa"]
[models.closed-form]
amplitude = 1.5
[models.constant]
[sweep]
q1 = ["1e5 1/m", "1e6 1/m", "1e7 1/m"]
"#;

    pub(crate) fn plan(text: &str) -> Plan {
        let catalog = test_catalog();
        let s = parse_scenario(text, Path::new("."), &catalog).unwrap();
        let compound = s.load_compound().unwrap();
        let surface = crate::surface::resolve_surface(&s.surface).unwrap();
        Plan::new(&s, &catalog, &compound, &surface).unwrap()
    }

    fn no_callback(_: usize, _: &ChunkValues) -> Result<(), String> {
        Ok(())
    }

    fn run_on(threads: usize, plan: &Plan) -> Vec<ChunkValues> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let all: Vec<usize> = (0..plan.chunks.len()).collect();
        pool.install(|| plan.run(&all, &AtomicBool::new(false), &no_callback))
            .unwrap()
    }

    #[test]
    fn chunks_cover_the_grid_in_order() {
        let p = plan(SCENARIO);
        // counted before any model is prepared, the same size
        let catalog = test_catalog();
        let s = parse_scenario(SCENARIO, Path::new("."), &catalog).unwrap();
        let size = PlanSize::of(&s, &catalog);
        assert_eq!(
            (size.instances, size.chunks, size.velocities, size.points),
            (4, 4 * 4 * 2, 36, 32 * 36)
        );
        let values: usize = p
            .chunks
            .iter()
            .map(|c| {
                let i = &p.instances[c.instance];
                p.velocities.len() * (2 + i.contribution_names.len() + i.diagnostic_names.len())
            })
            .sum();
        assert_eq!(size.values, values as u64);
        // closed-form: 3 q1 values; constant: not swept, one instance.
        assert_eq!(p.instances.len(), 4);
        assert_eq!(p.instances[1].label, "closed-form q1=1e6");
        assert_eq!(p.instances[3].label, "constant");
        assert_eq!(p.chunks.len(), 4 * 4 * 2);
        assert_eq!(p.point_count(), 32 * 36);
        assert_eq!(
            p.chunks[1],
            Chunk {
                instance: 0,
                temperature: 0,
                pressure: 1,
                standstill: None
            }
        );
    }

    #[test]
    fn values_are_the_model_at_each_point() {
        let p = plan(SCENARIO);
        let values = run_on(2, &p);
        for (chunk, cv) in p.chunks.iter().zip(&values) {
            let t = p.temperatures[chunk.temperature];
            let pr = p.pressures[chunk.pressure];
            for (&v, point) in p.velocities.iter().zip(&cv.points) {
                if p.instances[chunk.instance].model == "constant" {
                    assert_eq!(point.mu, 0.5);
                    continue;
                }
                let q1 = match &p.instances[chunk.instance].parameters[0] {
                    Some(OptionValue::Number(q)) => *q,
                    other => panic!("{other:?}"),
                };
                let m = ClosedForm { q1, amplitude: 1.5 };
                assert_eq!(
                    point.contributions,
                    vec![m.hysteresis(v, t), ClosedForm::adhesion(pr)]
                );
                assert_eq!(point.mu, m.hysteresis(v, t) + ClosedForm::adhesion(pr));
                assert_eq!(point.area_ratio, pr / (pr + 1e6));
            }
        }
    }

    #[test]
    fn one_and_two_threads_give_identical_csv() {
        let p = plan(SCENARIO);
        let serial = ResultsTable::new(&p, &run_on(1, &p)).to_csv();
        let parallel = ResultsTable::new(&p, &run_on(2, &p)).to_csv();
        assert_eq!(serial, parallel);
        assert_eq!(serial.lines().count(), 1 + p.point_count());
    }

    #[test]
    fn cancelled_run_resumed_gives_the_uninterrupted_result() {
        let p = plan(SCENARIO);
        let reference = ResultsTable::new(&p, &run_on(2, &p)).to_csv();
        let cancel = AtomicBool::new(false);
        let done = std::sync::Mutex::new(Vec::new());
        let count = AtomicUsize::new(0);
        let all: Vec<usize> = (0..p.chunks.len()).collect();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let record = |i: usize, v: &ChunkValues| {
            done.lock().unwrap().push((i, v.clone()));
            if count.fetch_add(1, Ordering::SeqCst) + 1 >= 5 {
                cancel.store(true, Ordering::SeqCst);
            }
            Ok(())
        };
        let e = pool.install(|| p.run(&all, &cancel, &record)).unwrap_err();
        let RunError::Cancelled { completed, .. } = e else {
            panic!("{e}")
        };
        let mut done = done.into_inner().unwrap();
        assert_eq!(completed, done.len());
        assert!(completed >= 5 && completed < p.chunks.len(), "{completed}");
        // Resume: compute only what is missing, then merge by index.
        let have: Vec<usize> = done.iter().map(|(i, _)| *i).collect();
        let rest: Vec<usize> = all.iter().copied().filter(|i| !have.contains(i)).collect();
        let more = p.run(&rest, &AtomicBool::new(false), &no_callback).unwrap();
        done.extend(rest.into_iter().zip(more));
        done.sort_by_key(|(i, _)| *i);
        let merged: Vec<ChunkValues> = done.into_iter().map(|(_, v)| v).collect();
        assert_eq!(ResultsTable::new(&p, &merged).to_csv(), reference);
    }

    #[test]
    fn a_failing_point_gets_a_status_and_the_rest_goes_on() {
        // 1e-6..1e4 m/s in 5 points: the last (1e4 m/s) is outside the closed form's range
        let p = plan(&SCENARIO.replace("10 m/s:36", "1e4 m/s:5"));
        let values = run_on(2, &p);
        for (chunk, cv) in p.chunks.iter().zip(&values) {
            let closed_form = p.instances[chunk.instance].model == "closed-form";
            for (&v, point) in p.velocities.iter().zip(&cv.points) {
                if closed_form && v > 1e3 {
                    assert_eq!(
                        point.status.as_deref(),
                        Some("numerical failure: test failure above 1 km/s")
                    );
                    assert!(point.mu.is_nan() && point.contributions.iter().all(|c| c.is_nan()));
                } else {
                    assert!(point.is_ok() && point.mu.is_finite(), "{point:?}");
                }
            }
        }
        let failed: usize = values.iter().map(|c| c.failures().count()).sum();
        assert_eq!(failed, 3 * 4 * 2, "one point per closed-form chunk");
        // the table has the status column, and no number where there is no result
        let csv = ResultsTable::new(&p, &values).to_csv();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let (mu, status) = (
            header.iter().position(|c| *c == "mu").unwrap(),
            header.iter().position(|c| *c == "status").unwrap(),
        );
        for line in csv.lines().skip(1) {
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells[mu].is_empty(), !cells[status].is_empty(), "{line}");
        }
    }

    #[test]
    fn callback_error_stops_the_run() {
        let p = plan(SCENARIO);
        let all: Vec<usize> = (0..p.chunks.len()).collect();
        let e = p
            .run(&all, &AtomicBool::new(false), &|_, _| {
                Err("disk full".into())
            })
            .unwrap_err();
        assert_eq!(e, RunError::Callback("disk full".into()));
    }
}
