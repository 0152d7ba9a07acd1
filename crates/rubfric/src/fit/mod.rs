//! Fitting material laws to measurements.
//!
//! * [`master_curve`]: a master curve from isothermal DMA frequency sweeps by
//!   time-temperature superposition (horizontal shifts `a_T` between neighbouring
//!   temperatures, optional vertical `b_T = T/T_ref`), and the van Gurp-Palmen check of
//!   whether superposition holds at all.
//! * [`build`]: the whole construction of `rubfric material build` (check, shifts, law,
//!   curve, warnings) in one call.
//! * [`shift_fit`]: WLF and Arrhenius laws fitted to those shifts, with standard errors.
//! * [`model_fit`]: the free parameters of a friction model of the catalog calibrated to
//!   measured friction coefficients (Levenberg-Marquardt), with standard errors,
//!   correlations, an explicit verdict on parameters the data do not determine, and the
//!   confidence band of the fitted curve.
//! * [`arguments`]: a model fit as a user states it (names, start values among the
//!   options, bounds with units, the temperature or pressure of a table without that
//!   column) into the parts of a [`ModelFitProblem`], with errors naming the key.
//! * [`synthetic`]: friction measurements made by a model with known parameters and noise,
//!   for round trips of those fits.
//!
//! Everything here returns values (results, warnings, errors); nothing prints.

pub mod arguments;
pub mod build;
pub mod master_curve;
pub mod model_fit;
pub mod shift_fit;
pub mod synthetic;

pub use arguments::{
    free_parameters, observations, BoundValue, Condition, FitArgumentError, StatedBound,
};
pub use build::{build_master_curve, BuiltShift, MasterCurveBuild, ShiftLaw};
pub use master_curve::{
    check_van_gurp_palmen, pairwise_shifts, superpose, HorizontalShifts, IsothermalSweep,
    PairShift, PhaseAngleCheck, SuperposedCurve, SuperpositionOptions, VerticalShiftRule,
    DEFAULT_PHASE_TOLERANCE_DEG,
};
pub use model_fit::{
    fit_model, linearised_band, student_t_975, CentralStep, FreeParameter, FrictionObservation,
    ModelFit, ModelFitProblem, ParameterOutcome, ResidualForm,
};
pub use shift_fit::{fit_arrhenius, fit_wlf, ArrheniusFit, WlfFit};

use thiserror::Error;

/// Why a fit cannot be made.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FitError {
    /// The data are unusable (too few, not positive, duplicated).
    #[error("{0}")]
    BadData(String),
    /// The data do not determine the law (no overlap, no minimum inside the bounds).
    #[error("{0}")]
    Undetermined(String),
    /// A parameter to fit is unknown, not a number, or its bounds or start are unusable.
    #[error("{0}")]
    BadParameter(String),
    /// The model gives no result at a measured point (`point`, an index into the data) or
    /// cannot be prepared (`None`).
    #[error("{message}")]
    ModelFailure {
        point: Option<usize>,
        message: String,
    },
}

#[cfg(test)]
mod tests;
