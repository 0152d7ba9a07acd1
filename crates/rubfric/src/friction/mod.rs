//! Friction models.
//!
//! Every model is a type implementing [`FrictionModel`]: given [`Conditions`] (sliding
//! velocity, temperature, nominal pressure, standstill time) it returns a
//! [`FrictionResult`]: the total friction coefficient, each named contribution
//! (hysteresis, adhesion, ...), the real contact area ratio and model-specific diagnostics
//! (flash temperature, λ_min, ...). Models are prepared once for a compound-surface pair and
//! evaluated many times, so preparation may be expensive and evaluation must be cheap.

pub mod catalog;
pub mod farroni;
pub mod greta;
pub mod kaiser;
pub mod kluppel;
pub mod options;
pub mod persson;
pub mod shear;
#[cfg(feature = "toy-model")]
pub mod toy;

pub use catalog::{Catalog, CatalogError, ModelBuilder, ModelEntry, OptionError};
pub use options::{ModelOptions, OnlyWith, OptionKind, OptionSpec, OptionValue, Range};

use thiserror::Error;

/// Operating conditions of one friction evaluation (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditions {
    /// Sliding velocity `v`, m/s (positive).
    pub velocity: f64,
    /// Temperature of the rubber far from the contact `T₀`, K.
    pub temperature: f64,
    /// Nominal contact pressure `σ₀`, Pa (positive).
    pub pressure: f64,
    /// Standstill (dwell) time before sliding, s, for models of static friction.
    pub standstill_time: Option<f64>,
}

impl Conditions {
    /// Conditions without a standstill time.
    pub fn new(velocity: f64, temperature: f64, pressure: f64) -> Self {
        Self {
            velocity,
            temperature,
            pressure,
            standstill_time: None,
        }
    }

    /// Checks that every value is finite and positive (sliding friction).
    pub fn validate(&self) -> Result<(), FrictionError> {
        check_positive("velocity", self.velocity)?;
        self.validate_state()
    }

    /// Checks the conditions of a model of static friction: like [`Self::validate`], but a
    /// velocity of zero is accepted when a standstill time is given (the breakloose friction
    /// after a dwell of that length, the force needed to start sliding from rest).
    pub fn validate_static(&self) -> Result<(), FrictionError> {
        let at_rest = self.velocity == 0.0 && self.standstill_time.is_some();
        if !at_rest {
            check_positive("velocity", self.velocity)?;
        }
        self.validate_state()
    }

    fn validate_state(&self) -> Result<(), FrictionError> {
        check_positive("temperature", self.temperature)?;
        check_positive("pressure", self.pressure)?;
        if let Some(t) = self.standstill_time {
            check_positive("standstill_time", t)?;
        }
        Ok(())
    }
}

fn check_positive(name: &'static str, value: f64) -> Result<(), FrictionError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(FrictionError::BadCondition { name, value })
    }
}

/// A velocity sweep at one temperature, pressure and (for models of static friction)
/// standstill time: the unit of work the runner hands a model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sweep<'a> {
    /// Sliding velocities, m/s, in output order.
    pub velocities: &'a [f64],
    /// Temperature of the rubber far from the contact `T₀`, K.
    pub temperature: f64,
    /// Nominal contact pressure `σ₀`, Pa.
    pub pressure: f64,
    /// Standstill (dwell) time before sliding, s.
    pub standstill_time: Option<f64>,
}

impl<'a> Sweep<'a> {
    /// A sweep of sliding friction (no standstill time).
    pub fn sliding(velocities: &'a [f64], temperature: f64, pressure: f64) -> Self {
        Self {
            velocities,
            temperature,
            pressure,
            standstill_time: None,
        }
    }

    /// The conditions of the point at velocity `v`.
    pub fn at(&self, velocity: f64) -> Conditions {
        Conditions {
            velocity,
            temperature: self.temperature,
            pressure: self.pressure,
            standstill_time: self.standstill_time,
        }
    }
}

/// The outcome of one point: a result, or why the model cannot give one there.
pub type PointResult = Result<FrictionResult, FrictionError>;

/// A named part of the friction coefficient, e.g. `("hysteresis", 0.62)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contribution {
    /// Name, a lowercase identifier; output columns are `mu_<name>`.
    pub name: &'static str,
    /// Its share of the friction coefficient.
    pub value: f64,
}

/// A model-specific scalar output, e.g. `("flash_temperature_k", 331.2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostic {
    /// Name including its unit suffix (`_k`, `_m`, `_pa`, ...), used as the column name.
    pub name: &'static str,
    /// Value in SI units.
    pub value: f64,
}

/// The result of one friction evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionResult {
    /// Total friction coefficient `μ` (the sum of the contributions).
    pub mu: f64,
    /// The contributions, in the order of [`FrictionModel::contribution_names`].
    pub contributions: Vec<Contribution>,
    /// Real contact area over nominal area `A/A₀` (at the finest scale the model resolves);
    /// `None` for a model that does not give a contact area.
    pub area_ratio: Option<f64>,
    /// Model-specific outputs, in the order of [`FrictionModel::diagnostic_names`].
    pub diagnostics: Vec<Diagnostic>,
}

impl FrictionResult {
    /// The contribution `name`, if the model has it.
    pub fn contribution(&self, name: &str) -> Option<f64> {
        self.contributions
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.value)
    }

    /// The diagnostic `name`, if the model has it.
    pub fn diagnostic(&self, name: &str) -> Option<f64> {
        self.diagnostics
            .iter()
            .find(|d| d.name == name)
            .map(|d| d.value)
    }
}

/// A table of per-scale quantities: column names (with unit suffixes) and rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScaleTable {
    /// Column names, e.g. `q_rad_per_m`, `area_ratio`.
    pub columns: Vec<&'static str>,
    /// One row per scale, one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl From<crate::surface::input::MissingSurfaceInput> for FrictionError {
    fn from(e: crate::surface::input::MissingSurfaceInput) -> Self {
        FrictionError::MissingInput(e.0)
    }
}

/// Why a friction evaluation failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FrictionError {
    /// An operating condition is not positive and finite.
    #[error("{name} = {} must be positive and finite", crate::units::shown(.value))]
    BadCondition { name: &'static str, value: f64 },
    /// The model lacks an input it needs (e.g. thermal constants for flash heating).
    #[error("missing input: {0}")]
    MissingInput(String),
    /// A model parameter is invalid.
    #[error("{name} = {} is invalid: {reason}", crate::units::shown(.value))]
    BadParameter {
        name: String,
        value: f64,
        reason: String,
    },
    /// The compound could not be evaluated (e.g. a shift outside its range).
    #[error(transparent)]
    Material(#[from] crate::material::MaterialError),
    /// The point lies outside the model's range of validity (the reason says where).
    #[error("outside the model's range: {0}")]
    OutOfRange(String),
    /// A numerical method failed.
    #[error("numerical failure: {0}")]
    Numerics(String),
}

/// A friction model prepared for one compound-surface pair.
pub trait FrictionModel: Send + Sync {
    /// Identifier used on the command line and in files (`persson`, `kluppel-heinrich`, ...).
    fn name(&self) -> &'static str;

    /// Names of the contributions, in result order (`hysteresis`, `adhesion`, ...).
    fn contribution_names(&self) -> Vec<&'static str>;

    /// Names of the diagnostics, in result order, each with its unit suffix.
    fn diagnostic_names(&self) -> Vec<&'static str>;

    /// Friction at one operating point.
    fn evaluate(&self, conditions: &Conditions) -> Result<FrictionResult, FrictionError>;

    /// Quantities at each length scale for one evaluation (for Persson: `q`, `G`, `P`, `T_q`,
    /// `dμ/d ln q`), if the model resolves scales; `None` otherwise.
    fn scale_profile(&self, _conditions: &Conditions) -> Option<Result<ScaleTable, FrictionError>> {
        None
    }

    /// Friction along a sweep, one outcome per velocity: a point the model cannot give
    /// (outside its range, a failed solve) is an error of its own and does not stop the
    /// others. Models override this when they can share work between the velocities of a
    /// sweep (one temperature shift, work buffers, a static contact area); the default
    /// evaluates each point.
    fn evaluate_sweep(&self, sweep: &Sweep<'_>) -> Vec<PointResult> {
        sweep
            .velocities
            .iter()
            .map(|&v| self.evaluate(&sweep.at(v)))
            .collect()
    }
}
