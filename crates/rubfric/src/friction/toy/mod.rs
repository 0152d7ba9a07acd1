//! A closed-form toy model, compiled only with the `toy-model` feature (the test builds of
//! the workspace enable it). It exists to show, and to test, that a model is one folder
//! and one catalog line: the scenario runner, `rubfric friction` and the conformance suite
//! pick it up without any other change. It is not a friction model of the product.
//!
//! μ(v, T, p) = a exp(−x²/8) + 0.2 (p / 0.1 MPa)^(−1/3), x = log10 v + k (T − 293.15 K) + 2,
//! with a = `amplitude` and k = `shift_per_kelvin` (decades per kelvin); A/A₀ = p/(p + 1 MPa).
//! It declares static friction: at a standstill time t_s the breakloose term
//! 0.1 log10(1 + t_s / 1 s) is added, and v = 0 is accepted with a standstill time. Points
//! above 1 km/s are outside its range (an error, so the runner gives them a status).

use super::catalog::ModelEntry;
use super::options::{OptionSpec, Range};
use super::{Conditions, Contribution, Diagnostic, FrictionError, FrictionModel, FrictionResult};

/// The toy's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToyModel {
    /// Height of the hysteresis bump.
    pub amplitude: f64,
    /// Shift of the bump, decades of velocity per kelvin.
    pub shift_per_kelvin: f64,
}

impl ToyModel {
    /// The bump at `v` (m/s) and `t` (K).
    pub fn hysteresis(&self, v: f64, t: f64) -> f64 {
        if v == 0.0 {
            return 0.0;
        }
        let x = v.log10() + self.shift_per_kelvin * (t - 293.15) + 2.0;
        self.amplitude * (-x * x / 8.0).exp()
    }

    /// The pressure term at `p` (Pa).
    pub fn adhesion(p: f64) -> f64 {
        0.2 * (p / 1e5).powf(-1.0 / 3.0)
    }

    /// The breakloose term after a standstill of `t` (s).
    pub fn breakloose(t: Option<f64>) -> f64 {
        t.map_or(0.0, |t| 0.1 * (1.0 + t).log10())
    }
}

impl FrictionModel for ToyModel {
    fn name(&self) -> &'static str {
        "toy"
    }
    fn contribution_names(&self) -> Vec<&'static str> {
        vec!["hysteresis", "adhesion", "breakloose"]
    }
    fn diagnostic_names(&self) -> Vec<&'static str> {
        vec!["shift_decades"]
    }
    fn evaluate(&self, c: &Conditions) -> Result<FrictionResult, FrictionError> {
        c.validate_static()?;
        if c.velocity > 1e3 {
            return Err(FrictionError::OutOfRange(format!(
                "v = {} m/s: the toy model is defined up to 1 km/s",
                c.velocity
            )));
        }
        let h = self.hysteresis(c.velocity, c.temperature);
        let a = Self::adhesion(c.pressure);
        let b = Self::breakloose(c.standstill_time);
        let contribution = |name, value| Contribution { name, value };
        Ok(FrictionResult {
            mu: h + a + b,
            contributions: vec![
                contribution("hysteresis", h),
                contribution("adhesion", a),
                contribution("breakloose", b),
            ],
            area_ratio: Some(c.pressure / (c.pressure + 1e6)),
            diagnostics: vec![Diagnostic {
                name: "shift_decades",
                value: self.shift_per_kelvin * (c.temperature - 293.15),
            }],
        })
    }
}

const OPTIONS: &[OptionSpec] = &[
    OptionSpec::number("amplitude", "height of the hysteresis bump (default 1)"),
    OptionSpec::number(
        "shift_per_kelvin",
        "decades of velocity the bump moves per kelvin (default 0.1)",
    )
    .within(Range::Closed(0.0, 1.0)),
];

/// The catalog entry of `toy`.
pub fn entry() -> ModelEntry {
    ModelEntry {
        name: "toy",
        summary: "closed-form toy model of the conformance tests (feature toy-model)",
        requires: &[],
        contributions: &["hysteresis", "adhesion", "breakloose"],
        diagnostics: &["shift_decades"],
        static_friction: true,
        options: OPTIONS,
        example: r#"
compound = "builtin:sbr_tread"
[surface]
kluppel = { fractal_dimension = 2.14, xi_perp = "0.81 mm", xi_par = "3.87 mm" }
[models.toy]
amplitude = 0.8
"#,
        builder: None,
        build: |o, _, _| {
            Ok(Box::new(ToyModel {
                amplitude: o.number("amplitude").unwrap_or(1.0),
                shift_per_kelvin: o.number("shift_per_kelvin").unwrap_or(0.1),
            }))
        },
    }
}
