//! Calibrating the free parameters of a friction model to measured friction coefficients.
//!
//! A [`ModelFitProblem`] is a model of the catalog (its entry), the options held fixed, the
//! compound and the surface, the measured points `μ(v, T, p[, t_s])` and the named options
//! to calibrate, each with a start value and bounds. [`fit_model`] minimises the sum of
//! squared residuals, `ln μ_model − ln μ_measured` ([`ResidualForm::Log`], for errors
//! proportional to μ) or `μ_model − μ_measured` ([`ResidualForm::Linear`]), by
//! Levenberg-Marquardt (the `levenberg-marquardt` crate, a port of MINPACK's `lmder`:
//! J. J. Moré, "The Levenberg-Marquardt algorithm: implementation and theory", Lecture
//! Notes in Mathematics 630 (1978)).
//!
//! * **Bounds** by a change of variable, so that the optimiser works without constraints:
//!   a parameter between two bounds is `x = lo + (hi − lo) s(u)` with the logistic
//!   `s(u) = 1/(1 + e^(−u))` (on `ln x` when both bounds are positive and a decade or more
//!   apart), one bounded below only is `x = lo + e^u`, above only `x = hi − e^u`, a free
//!   one `x = x₀ u`. The bounds are the user's intersected with the option's own range
//!   (a positive option is bounded below by 0).
//! * **Jacobian** by forward differences in `u` during the iterations, the columns in
//!   parallel. The model is prepared for each set of parameters (its options change)
//!   through the entry's [`ModelBuilder`] ([`ModelEntry::builder`]), which keeps what does
//!   not depend on the options (for Persson's model the angular tables) and gives the
//!   models a preparation from scratch would give, to the last bit.
//! * **Uncertainties** (the linearised estimate, e.g. Press et al., *Numerical Recipes*,
//!   3rd ed., §15.5): the Jacobian `J` at the solution by central differences in the
//!   parameter's natural coordinate `w` (`ln x` for a positive parameter, `x` otherwise),
//!   the covariance `C_w = s² (JᵀJ)⁻¹` with the reduced chi-square
//!   `s² = Σ r² / (m − n)` (the residuals are unweighted: their scatter estimates the
//!   measurement error), standard errors by the delta method (`σ_x = x σ_{ln x}`), and the
//!   correlation matrix of `C_w`.
//! * **Identifiability**: a parameter whose column of `J` is zero, or a direction in which
//!   the column-normalised `JᵀJ` is singular (its smallest singular value below
//!   [`IDENTIFIABILITY_THRESHOLD`] times its largest), is not determined by the data: the
//!   fit names those parameters ([`ParameterOutcome::NotIdentifiable`]) instead of giving
//!   a value, and the uncertainties of the others are those with them held at the value
//!   the optimiser left.
//! * **Prediction band** ([`ModelFit::prediction_band`]): `μ(x̂)` with the half-width
//!   `t_{0.975, m−n} √(gᵀ C g)`, `g` the gradient of `ln μ` (log residuals, the band is
//!   then multiplicative) or of `μ` at each point.
//!
//! A trial step at which the model cannot be prepared, or gives no result at a measured
//! point, is rejected (its residuals are set to [`FAILED_TRIAL_RESIDUAL`], larger than any
//! accepted step's), so the optimiser shortens its step; the start must give a result at
//! every point.

use super::FitError;
use crate::friction::{
    Conditions, FrictionModel, ModelBuilder, ModelEntry, ModelOptions, OptionKind, OptionValue,
    Range, Sweep,
};
use crate::material::Compound;
use crate::surface::input::Surface;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra::{DMatrix, DVector};
use nalgebra034 as lm;
use rayon::prelude::*;

/// Relative size of the smallest singular value of the column-normalised Jacobian below
/// which a direction counts as flat (`JᵀJ` then has a condition number above 10¹²): the
/// central differences of the Jacobian carry errors of about 10⁻⁸ of a column, so a
/// direction the data do determine stays well above it.
pub const IDENTIFIABILITY_THRESHOLD: f64 = 1e-6;

/// The residual given to every point of a rejected trial step (a model that cannot be
/// prepared there or gives no result at a measured point).
pub const FAILED_TRIAL_RESIDUAL: f64 = 1e3;

/// Forward-difference step in the optimiser's variables `u` (the transformed parameters,
/// of order one).
const FORWARD_STEP: f64 = 1e-6;

/// Central-difference step in the natural coordinates `w` (`ln x`, or `x` relative to its
/// size) for the uncertainties and the prediction band.
const CENTRAL_STEP: f64 = 1e-4;

/// One measured friction coefficient and its operating conditions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrictionObservation {
    /// Velocity, temperature, pressure, standstill time.
    pub conditions: Conditions,
    /// The measured friction coefficient.
    pub mu: f64,
}

/// What a residual is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ResidualForm {
    /// `ln μ_model − ln μ_measured`: errors proportional to μ (the usual case for friction
    /// over decades of velocity).
    #[default]
    Log,
    /// `μ_model − μ_measured`: errors of the same size everywhere.
    Linear,
}

/// A model option to calibrate: its name, its start value and bounds (SI; infinite for
/// none).
#[derive(Debug, Clone, PartialEq)]
pub struct FreeParameter {
    /// The option's name.
    pub name: String,
    /// Start value, strictly inside the bounds.
    pub start: f64,
    /// Lower bound (`f64::NEG_INFINITY` for none).
    pub lower: f64,
    /// Upper bound (`f64::INFINITY` for none).
    pub upper: f64,
}

impl FreeParameter {
    /// A parameter with no bounds of its own (the option's range still applies).
    pub fn new(name: impl Into<String>, start: f64) -> Self {
        Self {
            name: name.into(),
            start,
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
        }
    }

    /// The same parameter between `lower` and `upper`.
    pub fn within(mut self, lower: f64, upper: f64) -> Self {
        self.lower = lower;
        self.upper = upper;
        self
    }
}

/// A fit: the model, what is held fixed, the data and the parameters to calibrate.
#[derive(Clone, Copy)]
pub struct ModelFitProblem<'a> {
    /// The model's catalog entry.
    pub entry: &'a ModelEntry,
    /// Options held fixed (the free parameters must not be among them).
    pub fixed: &'a ModelOptions,
    /// The compound.
    pub compound: &'a Compound,
    /// The surface.
    pub surface: &'a Surface,
    /// The measured points.
    pub data: &'a [FrictionObservation],
    /// The parameters to calibrate, in output order.
    pub parameters: &'a [FreeParameter],
    /// Log or linear residuals.
    pub residuals: ResidualForm,
}

/// How one parameter came out.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterOutcome {
    /// Determined by the data.
    Estimated {
        /// The fitted value (SI).
        value: f64,
        /// Its standard error (SI, linearised).
        standard_error: f64,
        /// Whether it lies within 10⁻⁶ (relative) of one of its bounds, where the
        /// linearised error means little.
        at_bound: bool,
    },
    /// Not determined by the data: a flat direction of the residuals.
    NotIdentifiable {
        /// Why (the parameters that share the flat direction, or no effect at all).
        reason: String,
    },
}

/// The outcome of [`fit_model`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFit {
    /// Parameter names, in the problem's order.
    pub names: Vec<String>,
    /// The optimiser's final value of every parameter (SI), including those that are not
    /// identifiable (for re-evaluating the model, not for reporting).
    pub values: Vec<f64>,
    /// Each parameter's outcome.
    pub outcomes: Vec<ParameterOutcome>,
    /// Correlation matrix of the identifiable parameters (rows and columns in the
    /// problem's order; `None` in the rows and columns of the others).
    pub correlation: Vec<Vec<Option<f64>>>,
    /// Covariance of the natural coordinates `w` (`ln x` or `x`), zero in the rows and
    /// columns of parameters that are not identifiable.
    pub covariance: Vec<Vec<f64>>,
    /// Whether each parameter's natural coordinate is `ln x`.
    pub logarithmic: Vec<bool>,
    /// The model's μ at each measured point.
    pub fitted_mu: Vec<f64>,
    /// The residual at each point (log or linear, as asked).
    pub residuals: Vec<f64>,
    /// `Σ r²`.
    pub chi_square: f64,
    /// Degrees of freedom `m − n`.
    pub degrees_of_freedom: usize,
    /// `Σ r² / (m − n)`.
    pub reduced_chi_square: f64,
    /// Root-mean-square residual.
    pub rms_residual: f64,
    /// Residual form used.
    pub form: ResidualForm,
    /// Residual evaluations the optimiser made (each prepares the model once).
    pub evaluations: usize,
    /// Trial steps rejected because the model gave no result there.
    pub failed_trials: usize,
}

impl ModelFit {
    /// Whether every parameter is identifiable.
    pub fn all_identified(&self) -> bool {
        self.outcomes
            .iter()
            .all(|o| matches!(o, ParameterOutcome::Estimated { .. }))
    }

    /// The fitted value and standard error of parameter `name`, if it is identifiable.
    pub fn estimate(&self, name: &str) -> Option<(f64, f64)> {
        let i = self.names.iter().position(|n| n == name)?;
        match self.outcomes[i] {
            ParameterOutcome::Estimated {
                value,
                standard_error,
                ..
            } => Some((value, standard_error)),
            ParameterOutcome::NotIdentifiable { .. } => None,
        }
    }

    /// The fitted model's μ at `conditions` with the 95 % confidence band of the
    /// prediction: `(μ, lower, upper)` per point, or why the model gives none at a point.
    pub fn prediction_band(
        &self,
        problem: &ModelFitProblem<'_>,
        conditions: &[Conditions],
    ) -> Result<Vec<(f64, f64, f64)>, FitError> {
        let setup = Setup::new(problem)?;
        let groups = Groups::new(conditions);
        let predict = |x: &[f64]| setup.predict(x, conditions, &groups);
        let mu = predict(&self.values).map_err(|f| f.into_error("the fitted model", conditions))?;
        let gradient = natural_jacobian(&setup, &self.values, &predict, |m| match self.form {
            ResidualForm::Log => m.ln(),
            ResidualForm::Linear => m,
        })
        .map_err(|f| f.into_error("the fitted model", conditions))?;
        let t = student_t_975(self.degrees_of_freedom);
        Ok((0..conditions.len())
            .map(|k| {
                let g: Vec<f64> = gradient.row(k).iter().copied().collect();
                let (lower, upper) = linearised_band(mu[k], &g, &self.covariance, t, self.form);
                (mu[k], lower, upper)
            })
            .collect())
    }
}

/// The linearised band of a prediction `μ`: the half-width `quantile · √(gᵀ C g)` with
/// `g` the gradient of `ln μ` ([`ResidualForm::Log`]: the band `μ e^(±half)` is then
/// multiplicative) or of `μ` ([`ResidualForm::Linear`]: `μ ± half`) in the natural
/// coordinates of the covariance `C`. Returns `(lower, upper)`. [`ModelFit::prediction_band`]
/// and the sensitivity bands of a scenario (`scenario::band`) both use it.
pub fn linearised_band(
    mu: f64,
    gradient: &[f64],
    covariance: &[Vec<f64>],
    quantile: f64,
    form: ResidualForm,
) -> (f64, f64) {
    let n = gradient.len();
    let mut variance = 0.0;
    for i in 0..n {
        for j in 0..n {
            variance += gradient[i] * covariance[i][j] * gradient[j];
        }
    }
    let half = quantile * variance.max(0.0).sqrt();
    match form {
        ResidualForm::Log => (mu * (-half).exp(), mu * half.exp()),
        ResidualForm::Linear => (mu - half, mu + half),
    }
}

/// One parameter's central difference in its natural coordinate `w` (`ln x` when
/// `logarithmic`, else `x`), as the uncertainties and bands take it: the step
/// [`CENTRAL_STEP`] (relative to the parameter's size for `x`), one-sided next to a
/// bound of `(lo, hi)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentralStep {
    /// The parameter at `w − h` (or at `w` next to the lower bound).
    pub minus: f64,
    /// The parameter at `w + h` (or at `w` next to the upper bound).
    pub plus: f64,
    /// `w(plus) − w(minus)`: the derivative is `(f(plus) − f(minus)) / span`.
    pub span: f64,
}

impl CentralStep {
    /// The step of a parameter at `x` between the bounds `(lo, hi)`.
    pub fn at(x: f64, (lo, hi): (f64, f64), logarithmic: bool) -> Self {
        let (w, h) = if logarithmic {
            (x.ln(), CENTRAL_STEP)
        } else {
            (x, CENTRAL_STEP * x.abs().max(1e-3 * (hi - lo).min(1.0)))
        };
        let at = |w: f64| if logarithmic { w.exp() } else { w };
        let inside = |v: f64| v > lo && v < hi;
        let (w_minus, w_plus) = match (inside(at(w - h)), inside(at(w + h))) {
            (true, true) => (w - h, w + h),
            (false, true) => (w, w + h),
            (true, false) => (w - h, w),
            (false, false) => (w - h / 100.0, w + h / 100.0),
        };
        Self {
            minus: at(w_minus),
            plus: at(w_plus),
            span: w_plus - w_minus,
        }
    }
}

/// The two-sided 95 % quantile `t_{0.975, ν}` of Student's t distribution, from the
/// inverse regularised incomplete beta function: `P(|T| > t) = I_{ν/(ν+t²)}(ν/2, 1/2)`
/// (Abramowitz and Stegun 26.7.1 with 26.5.27).
pub fn student_t_975(degrees_of_freedom: usize) -> f64 {
    let nu = degrees_of_freedom.max(1) as f64;
    let x = puruspe::invbetai(0.05, nu / 2.0, 0.5);
    (nu * (1.0 - x) / x).sqrt()
}

/// A point at which the model gave no result, and why.
#[derive(Debug, Clone, PartialEq)]
struct Failure {
    /// Index of the point, `None` when the model could not be prepared.
    point: Option<usize>,
    reason: String,
}

impl Failure {
    fn into_error(self, at: &str, conditions: &[Conditions]) -> FitError {
        match self.point {
            Some(k) => FitError::ModelFailure {
                point: Some(k),
                message: format!(
                    "{at} gives no result at v = {:e} m/s, T = {} K, p = {:e} Pa: {}",
                    conditions[k].velocity,
                    conditions[k].temperature,
                    conditions[k].pressure,
                    self.reason
                ),
            },
            None => FitError::ModelFailure {
                point: None,
                message: format!("{at} cannot be prepared: {}", self.reason),
            },
        }
    }
}

/// The change of variable of one parameter (module documentation, "Bounds").
#[derive(Debug, Clone, Copy, PartialEq)]
enum Transform {
    /// `x = scale u`.
    Scaled { scale: f64 },
    /// `x = lo + e^u`.
    Above { lo: f64 },
    /// `x = hi − e^u`.
    Below { hi: f64 },
    /// `x = lo + (hi − lo) s(u)`.
    Logistic { lo: f64, hi: f64 },
    /// `ln x = ln lo + (ln hi − ln lo) s(u)`.
    LogLogistic { lo: f64, hi: f64 },
}

fn logistic(u: f64) -> f64 {
    1.0 / (1.0 + (-u).exp())
}

fn logit(s: f64) -> f64 {
    (s / (1.0 - s)).ln()
}

impl Transform {
    fn choose(lo: f64, hi: f64, start: f64) -> Self {
        match (lo.is_finite(), hi.is_finite()) {
            (true, true) if lo > 0.0 && hi >= 10.0 * lo => Transform::LogLogistic { lo, hi },
            (true, true) => Transform::Logistic { lo, hi },
            (true, false) => Transform::Above { lo },
            (false, true) => Transform::Below { hi },
            (false, false) => Transform::Scaled {
                scale: if start != 0.0 { start.abs() } else { 1.0 },
            },
        }
    }

    fn to_x(self, u: f64) -> f64 {
        match self {
            Transform::Scaled { scale } => scale * u,
            Transform::Above { lo } => lo + u.exp(),
            Transform::Below { hi } => hi - u.exp(),
            Transform::Logistic { lo, hi } => lo + (hi - lo) * logistic(u),
            Transform::LogLogistic { lo, hi } => {
                (lo.ln() + (hi.ln() - lo.ln()) * logistic(u)).exp()
            }
        }
    }

    fn to_u(self, x: f64) -> f64 {
        match self {
            Transform::Scaled { scale } => x / scale,
            Transform::Above { lo } => (x - lo).ln(),
            Transform::Below { hi } => (hi - x).ln(),
            Transform::Logistic { lo, hi } => logit((x - lo) / (hi - lo)),
            Transform::LogLogistic { lo, hi } => logit((x.ln() - lo.ln()) / (hi.ln() - lo.ln())),
        }
    }
}

/// Measured points grouped into sweeps of equal temperature, pressure and standstill
/// time (the unit a model evaluates at once).
struct Groups {
    /// `(template conditions, indices of the points, their velocities)`.
    sweeps: Vec<(Conditions, Vec<usize>, Vec<f64>)>,
}

impl Groups {
    fn new(conditions: &[Conditions]) -> Self {
        let mut sweeps: Vec<(Conditions, Vec<usize>, Vec<f64>)> = Vec::new();
        for (k, c) in conditions.iter().enumerate() {
            let same = |t: &Conditions| {
                t.temperature == c.temperature
                    && t.pressure == c.pressure
                    && t.standstill_time == c.standstill_time
            };
            match sweeps.iter_mut().find(|(t, _, _)| same(t)) {
                Some((_, indices, velocities)) => {
                    indices.push(k);
                    velocities.push(c.velocity);
                }
                None => sweeps.push((*c, vec![k], vec![c.velocity])),
            }
        }
        Self { sweeps }
    }
}

/// The validated problem: bounds, transforms, natural coordinates.
struct Setup<'a> {
    problem: &'a ModelFitProblem<'a>,
    transforms: Vec<Transform>,
    /// Effective bounds (user's within the option's range).
    bounds: Vec<(f64, f64)>,
    /// Whether the natural coordinate is `ln x`.
    logarithmic: Vec<bool>,
    /// Prepares the model for each set of parameters, keeping what does not depend on them.
    builder: Box<dyn ModelBuilder + 'a>,
}

impl<'a> Setup<'a> {
    fn new(problem: &'a ModelFitProblem<'a>) -> Result<Self, FitError> {
        let entry = problem.entry;
        let bad = |m: String| Err(FitError::BadParameter(m));
        if problem.parameters.is_empty() {
            return bad("no parameters to fit".into());
        }
        let mut transforms = Vec::new();
        let mut bounds = Vec::new();
        let mut logarithmic = Vec::new();
        for (i, p) in problem.parameters.iter().enumerate() {
            let name = p.name.as_str();
            if problem.parameters[..i].iter().any(|q| q.name == name) {
                return bad(format!("parameter '{name}' is named twice"));
            }
            let Some(spec) = entry.option(name) else {
                return bad(format!(
                    "model '{}' has no option '{name}'; its options: {}",
                    entry.name,
                    entry.option_list()
                ));
            };
            match spec.kind {
                OptionKind::Number | OptionKind::Quantity(_) => {}
                _ => {
                    return bad(format!(
                    "option '{name}' of model '{}' is not a number, so it cannot be fitted ({})",
                    entry.name, spec.help
                ))
                }
            }
            if problem.fixed.get(name).is_some() {
                return bad(format!(
                    "parameter '{name}' is also among the fixed options; give it once"
                ));
            }
            if p.lower.is_nan() || p.upper.is_nan() || !(p.lower < p.upper) {
                return bad(format!(
                    "bounds of '{name}' are inverted or empty: lower {:e} is not below upper {:e}",
                    p.lower, p.upper
                ));
            }
            let (range_lo, range_hi) = match spec.range {
                Range::Any => (f64::NEG_INFINITY, f64::INFINITY),
                Range::Positive => (0.0, f64::INFINITY),
                Range::Closed(a, b) | Range::Open(a, b) => (a, b),
            };
            let (lo, hi) = (p.lower.max(range_lo), p.upper.min(range_hi));
            if !(lo < hi) {
                return bad(format!(
                    "bounds of '{name}' [{:e}, {:e}] leave nothing of the option's range: {}",
                    p.lower,
                    p.upper,
                    spec.range.check(p.upper).unwrap_or_default()
                ));
            }
            if !(p.start > lo && p.start < hi) {
                return bad(format!(
                    "start value {:e} of '{name}' must lie strictly inside its bounds ({lo:e}, {hi:e})",
                    p.start
                ));
            }
            if let Some(need) = spec.range.check(p.start) {
                return bad(format!("start value of '{name}' {need}"));
            }
            transforms.push(Transform::choose(lo, hi, p.start));
            bounds.push((lo, hi));
            logarithmic.push(lo >= 0.0);
        }
        let (m, n) = (problem.data.len(), problem.parameters.len());
        if m <= n {
            return Err(FitError::BadData(format!(
                "{m} measured points for {n} parameters: a fit needs more points than parameters"
            )));
        }
        for (k, d) in problem.data.iter().enumerate() {
            let ok = match problem.residuals {
                ResidualForm::Log => d.mu > 0.0 && d.mu.is_finite(),
                ResidualForm::Linear => d.mu.is_finite(),
            };
            if !ok {
                return Err(FitError::ModelFailure {
                    point: Some(k),
                    message: format!(
                        "measured mu = {} cannot be fitted{}",
                        d.mu,
                        if problem.residuals == ResidualForm::Log {
                            " in log residuals (it must be positive and finite)"
                        } else {
                            " (it must be finite)"
                        }
                    ),
                });
            }
        }
        Ok(Self {
            problem,
            transforms,
            bounds,
            logarithmic,
            builder: entry.builder(problem.compound, problem.surface),
        })
    }

    fn x_of(&self, u: &[f64]) -> Vec<f64> {
        self.transforms
            .iter()
            .zip(u)
            .map(|(t, &u)| t.to_x(u))
            .collect()
    }

    /// The model prepared with parameters `x`.
    fn model(&self, x: &[f64]) -> Result<Box<dyn FrictionModel>, Failure> {
        let mut options = self.problem.fixed.clone();
        for (p, &v) in self.problem.parameters.iter().zip(x) {
            options.set(p.name.clone(), OptionValue::Number(v));
        }
        self.builder.build(&options).map_err(|e| Failure {
            point: None,
            reason: e.to_string(),
        })
    }

    /// μ at `conditions` with parameters `x`.
    fn predict(
        &self,
        x: &[f64],
        conditions: &[Conditions],
        groups: &Groups,
    ) -> Result<Vec<f64>, Failure> {
        let model = self.model(x)?;
        let mut mu = vec![f64::NAN; conditions.len()];
        for (template, indices, velocities) in &groups.sweeps {
            let sweep = Sweep {
                velocities,
                temperature: template.temperature,
                pressure: template.pressure,
                standstill_time: template.standstill_time,
            };
            for (&k, outcome) in indices.iter().zip(model.evaluate_sweep(&sweep)) {
                match outcome {
                    Ok(r) if r.mu.is_finite() => mu[k] = r.mu,
                    Ok(r) => {
                        return Err(Failure {
                            point: Some(k),
                            reason: format!("mu = {}", r.mu),
                        })
                    }
                    Err(e) => {
                        return Err(Failure {
                            point: Some(k),
                            reason: e.to_string(),
                        })
                    }
                }
            }
        }
        Ok(mu)
    }

    fn residuals_of(&self, mu: &[f64]) -> Vec<f64> {
        mu.iter()
            .zip(self.problem.data)
            .map(|(&m, d)| match self.problem.residuals {
                ResidualForm::Log => m.ln() - d.mu.ln(),
                ResidualForm::Linear => m - d.mu,
            })
            .collect()
    }
}

/// The Jacobian of `f(predict(x))` in the natural coordinates at `x`, by central
/// differences (one-sided next to a bound), one column per parameter, in parallel.
fn natural_jacobian<P>(
    setup: &Setup<'_>,
    x: &[f64],
    predict: &P,
    f: impl Fn(f64) -> f64 + Sync,
) -> Result<DMatrix<f64>, Failure>
where
    P: Fn(&[f64]) -> Result<Vec<f64>, Failure> + Sync,
{
    let n = x.len();
    let columns: Vec<Result<Vec<f64>, Failure>> = (0..n)
        .into_par_iter()
        .map(|j| {
            let step = CentralStep::at(x[j], setup.bounds[j], setup.logarithmic[j]);
            let eval = |xj: f64| {
                let mut xs = x.to_vec();
                xs[j] = xj;
                predict(&xs).map(|mu| mu.into_iter().map(&f).collect::<Vec<f64>>())
            };
            let (minus, plus) = (eval(step.minus)?, eval(step.plus)?);
            Ok(plus
                .iter()
                .zip(&minus)
                .map(|(p, m)| (p - m) / step.span)
                .collect())
        })
        .collect();
    let m = columns
        .first()
        .and_then(|c| c.as_ref().ok())
        .map_or(0, Vec::len);
    let mut jacobian = DMatrix::zeros(m, n);
    for (j, column) in columns.into_iter().enumerate() {
        let column = column?;
        for (k, v) in column.into_iter().enumerate() {
            jacobian[(k, j)] = v;
        }
    }
    Ok(jacobian)
}

/// The optimiser's view of the problem (nalgebra 0.34 types at this interface only).
struct LmProblem<'s, 'a> {
    setup: &'s Setup<'a>,
    conditions: &'s [Conditions],
    groups: &'s Groups,
    u: lm::DVector<f64>,
    /// Residuals at `u`; `None` where the model gave no result.
    residuals: Option<Vec<f64>>,
    evaluations: usize,
    failed_trials: usize,
}

impl LmProblem<'_, '_> {
    fn residuals_at(&self, u: &[f64]) -> Option<Vec<f64>> {
        let x = self.setup.x_of(u);
        self.setup
            .predict(&x, self.conditions, self.groups)
            .ok()
            .map(|mu| self.setup.residuals_of(&mu))
    }
}

impl LeastSquaresProblem<f64, lm::Dyn, lm::Dyn> for LmProblem<'_, '_> {
    type ResidualStorage = lm::storage::Owned<f64, lm::Dyn>;
    type JacobianStorage = lm::storage::Owned<f64, lm::Dyn, lm::Dyn>;
    type ParameterStorage = lm::storage::Owned<f64, lm::Dyn>;

    fn set_params(&mut self, u: &lm::DVector<f64>) {
        self.u.copy_from(u);
        self.residuals = self.residuals_at(u.as_slice());
        self.evaluations += 1;
        if self.residuals.is_none() {
            self.failed_trials += 1;
        }
    }

    fn params(&self) -> lm::DVector<f64> {
        self.u.clone()
    }

    fn residuals(&self) -> Option<lm::DVector<f64>> {
        let m = self.conditions.len();
        Some(match &self.residuals {
            Some(r) => lm::DVector::from_column_slice(r),
            None => lm::DVector::from_element(m, FAILED_TRIAL_RESIDUAL),
        })
    }

    fn jacobian(&self) -> Option<lm::DMatrix<f64>> {
        let base = self.residuals.as_ref()?;
        let u = self.u.as_slice();
        let n = u.len();
        let columns: Vec<Option<Vec<f64>>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let h = FORWARD_STEP * u[j].abs().max(1.0);
                let step = |h: f64| {
                    let mut v = u.to_vec();
                    v[j] += h;
                    self.residuals_at(&v).map(|r| {
                        r.iter()
                            .zip(base)
                            .map(|(a, b)| (a - b) / h)
                            .collect::<Vec<f64>>()
                    })
                };
                step(h).or_else(|| step(-h))
            })
            .collect();
        let m = base.len();
        let mut jacobian = lm::DMatrix::zeros(m, n);
        for (j, column) in columns.into_iter().enumerate() {
            for (k, v) in column?.into_iter().enumerate() {
                jacobian[(k, j)] = v;
            }
        }
        Some(jacobian)
    }
}

/// Calibrates the free parameters of `problem` (module documentation).
pub fn fit_model(problem: &ModelFitProblem<'_>) -> Result<ModelFit, FitError> {
    let setup = Setup::new(problem)?;
    let conditions: Vec<Conditions> = problem.data.iter().map(|d| d.conditions).collect();
    let groups = Groups::new(&conditions);
    let start: Vec<f64> = problem.parameters.iter().map(|p| p.start).collect();
    setup
        .predict(&start, &conditions, &groups)
        .map_err(|f| f.into_error("at the start values the model", &conditions))?;

    let u0: Vec<f64> = setup
        .transforms
        .iter()
        .zip(&start)
        .map(|(t, &x)| t.to_u(x))
        .collect();
    let mut lm_problem = LmProblem {
        setup: &setup,
        conditions: &conditions,
        groups: &groups,
        u: lm::DVector::from_column_slice(&u0),
        residuals: None,
        evaluations: 0,
        failed_trials: 0,
    };
    lm_problem.set_params(&lm::DVector::from_column_slice(&u0));
    let (solved, report) = LevenbergMarquardt::new()
        .with_patience(200)
        .minimize(lm_problem);
    match &report.termination {
        t if t.was_successful() => {}
        // The relative tolerances cannot be met in floating point: the minimum is reached
        // as closely as the arithmetic allows.
        TerminationReason::NoImprovementPossible(_) => {}
        other => {
            return Err(FitError::Undetermined(format!(
                "the optimiser stopped without converging ({other:?}) after {} evaluations of the model",
                report.number_of_evaluations
            )))
        }
    }
    let x = setup.x_of(solved.u.as_slice());
    let (evaluations, failed_trials) = (solved.evaluations, solved.failed_trials);
    let predict = |x: &[f64]| setup.predict(x, &conditions, &groups);
    let mu = predict(&x).map_err(|f| f.into_error("the fitted model", &conditions))?;
    let residuals = setup.residuals_of(&mu);
    let (m, n) = (residuals.len(), x.len());
    let chi_square: f64 = residuals.iter().map(|r| r * r).sum();
    let degrees_of_freedom = m - n;
    let reduced_chi_square = chi_square / degrees_of_freedom as f64;

    let form = problem.residuals;
    let jacobian = natural_jacobian(&setup, &x, &predict, |v| match form {
        ResidualForm::Log => v.ln(),
        ResidualForm::Linear => v,
    })
    .map_err(|f| f.into_error("next to the fitted values the model", &conditions))?;
    let names: Vec<String> = problem.parameters.iter().map(|p| p.name.clone()).collect();
    let flat = flat_parameters(&jacobian, &names);
    let kept: Vec<usize> = (0..n).filter(|j| flat[*j].is_none()).collect();

    // C_w = s² (JᵀJ)⁻¹ over the identifiable parameters.
    let mut covariance = vec![vec![0.0; n]; n];
    if !kept.is_empty() {
        let reduced = DMatrix::from_fn(m, kept.len(), |k, j| jacobian[(k, kept[j])]);
        let normal = reduced.transpose() * &reduced;
        let inverse = normal.clone().try_inverse().ok_or_else(|| {
            FitError::Undetermined("the normal matrix JᵀJ cannot be inverted".into())
        })?;
        for (a, &i) in kept.iter().enumerate() {
            for (b, &j) in kept.iter().enumerate() {
                covariance[i][j] = reduced_chi_square * inverse[(a, b)];
            }
        }
    }
    let outcomes: Vec<ParameterOutcome> = (0..n)
        .map(|j| match &flat[j] {
            Some(reason) => ParameterOutcome::NotIdentifiable {
                reason: reason.clone(),
            },
            None => {
                let sd = covariance[j][j].max(0.0).sqrt();
                let (lo, hi) = setup.bounds[j];
                let near =
                    |b: f64| b.is_finite() && (x[j] - b).abs() <= 1e-6 * b.abs().max(x[j].abs());
                ParameterOutcome::Estimated {
                    value: x[j],
                    standard_error: if setup.logarithmic[j] { x[j] * sd } else { sd },
                    at_bound: near(lo) || near(hi),
                }
            }
        })
        .collect();
    let correlation = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    (flat[i].is_none() && flat[j].is_none())
                        .then(|| covariance[i][j] / (covariance[i][i] * covariance[j][j]).sqrt())
                })
                .collect()
        })
        .collect();
    Ok(ModelFit {
        names,
        values: x,
        outcomes,
        correlation,
        covariance,
        logarithmic: setup.logarithmic.clone(),
        fitted_mu: mu,
        rms_residual: (chi_square / m as f64).sqrt(),
        residuals,
        chi_square,
        degrees_of_freedom,
        reduced_chi_square,
        form,
        evaluations,
        failed_trials,
    })
}

/// For each parameter, why it is not identifiable (`None` if it is): a zero column of
/// the Jacobian, or a share in a flat direction of the column-normalised `JᵀJ`.
fn flat_parameters(jacobian: &DMatrix<f64>, names: &[String]) -> Vec<Option<String>> {
    let n = jacobian.ncols();
    let norms: Vec<f64> = (0..n).map(|j| jacobian.column(j).norm()).collect();
    let largest = norms.iter().copied().fold(0.0, f64::max);
    let mut flat: Vec<Option<String>> = norms
        .iter()
        .map(|&c| {
            (!(c > IDENTIFIABILITY_THRESHOLD * largest) || !c.is_finite()).then(|| {
                "the data do not depend on it (its column of the Jacobian is zero)".to_string()
            })
        })
        .collect();
    // Flat directions among the rest, one at a time, the smallest first.
    loop {
        let kept: Vec<usize> = (0..n).filter(|j| flat[*j].is_none()).collect();
        if kept.len() < 2 {
            return flat;
        }
        let normalised = DMatrix::from_fn(jacobian.nrows(), kept.len(), |k, j| {
            jacobian[(k, kept[j])] / norms[kept[j]]
        });
        let svd = normalised.svd(false, true);
        let Some(v_t) = svd.v_t else {
            return flat;
        };
        let s = &svd.singular_values;
        let (mut small, mut big) = (0, 0);
        for i in 0..s.len() {
            if s[i] < s[small] {
                small = i;
            }
            if s[i] > s[big] {
                big = i;
            }
        }
        if s[small] >= IDENTIFIABILITY_THRESHOLD * s[big] {
            return flat;
        }
        let direction: DVector<f64> = v_t.row(small).transpose();
        let mut involved: Vec<usize> = (0..kept.len())
            .filter(|&a| direction[a].abs() >= 0.1)
            .collect();
        if involved.is_empty() {
            // a unit vector has a component of at least 1/√n; this guards the loop only
            involved.push(direction.iamax());
        }
        let together = involved
            .iter()
            .map(|&a| names[kept[a]].as_str())
            .collect::<Vec<_>>()
            .join(", ");
        let reason = if involved.len() == 1 {
            "the data do not determine it (a flat direction of the residuals)".to_string()
        } else {
            format!(
                "the data determine only a combination of {together} (a flat direction of the residuals, relative singular value {:.1e})",
                s[small] / s[big]
            )
        };
        for &a in &involved {
            flat[kept[a]] = Some(reason.clone());
        }
    }
}

#[cfg(test)]
#[path = "model_fit_tests.rs"]
mod tests;
