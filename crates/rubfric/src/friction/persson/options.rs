//! The options of the Persson model ([`super::model::PerssonModel`]).

use super::grid::GridOptions;
use super::tables::TableOptions;
use crate::contact::persson::{linear_factor, wang_muser_factor};
use crate::friction::options::ModelOptions;
use crate::friction::FrictionError;

/// The correction factor `S(q)` of the friction integral (physics.md §2.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Correction {
    /// `S = 1`: Persson's original theory.
    None,
    /// `S = γ + (1 − γ) P²` (Persson's friction papers use γ ≈ 0.5; physics.md §2.3).
    Linear {
        /// γ in (0, 1].
        gamma: f64,
    },
    /// Wang and Müser's quartic correction (Tribol. Lett. 65, 103 (2017); physics.md §2.3):
    /// `S = 5/9 − (2/9) P² + (2/3) P⁴`, applied both to the pressure variance — the contact
    /// area follows the recursion `G_i = G_{i−1} + S(P_i) ΔG_i`, evaluated in its limit of
    /// vanishing steps `dG/dĜ = S(P(G))` ([`crate::contact::persson::WangMuserTable`], as the
    /// plain reference does) — and, as the linear form, to the friction integrand. (The paper corrects the contact area; applying the same
    /// factor to μ is this implementation's choice, for consistency with the linear form.)
    WangMuser,
}

impl Correction {
    /// `S(P)`.
    #[inline]
    pub fn factor(&self, p: f64) -> f64 {
        match *self {
            Correction::None => 1.0,
            Correction::Linear { gamma } => linear_factor(gamma, p).0,
            Correction::WangMuser => wang_muser_factor(p).0,
        }
    }

    /// `(s₀, s₂)` with `S = s₀ + s₂ P²` for the corrections of that form (`None`, `Linear`);
    /// `None` for Wang-Müser's, which also enters the contact area.
    pub(super) fn quadratic_coefficients(&self) -> Option<(f64, f64)> {
        match *self {
            Correction::None => Some((1.0, 0.0)),
            Correction::Linear { gamma } => Some((gamma, 1.0 - gamma)),
            Correction::WangMuser => None,
        }
    }
}

/// Where the roughness spectrum is cut off at short wavelengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UpperCutoff {
    /// The spectrum's own last wavevector.
    Spectrum,
    /// A given `q₁`, rad/m (at most the spectrum's last wavevector).
    Wavevector(f64),
    /// The `q₁` at which the rms slope of the roughness up to `q₁` reaches the given value
    /// (physics.md §2.4: `2π ∫_{q_L}^{q₁} q³ C dq = ξ_c²`, ξ_c ≈ 1).
    RmsSlope(f64),
}

impl UpperCutoff {
    /// The cut-off a model's options name: `q1` or `rms_slope` (not both), else the
    /// spectrum's own end. Shared by every model that uses Persson's contact mechanics.
    pub fn from_options(o: &ModelOptions) -> Result<Self, FrictionError> {
        match (o.number("q1"), o.number("rms_slope")) {
            (Some(_), Some(slope)) => Err(FrictionError::BadParameter {
                name: "rms_slope".into(),
                value: slope,
                reason: "give q1 or rms_slope, not both".into(),
            }),
            (Some(q1), None) => Ok(UpperCutoff::Wavevector(q1)),
            (None, Some(slope)) => Ok(UpperCutoff::RmsSlope(slope)),
            (None, None) => Ok(UpperCutoff::Spectrum),
        }
    }
}

/// Which shear law gives the adhesive term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdhesionChoice {
    /// No adhesive term.
    None,
    /// Persson's `τ_f(v, T)` with the compound's `[adhesion.persson]` parameters.
    Persson,
    /// Klüppel's `τ_s(v)` with the compound's `[adhesion.kluppel]` parameters.
    Kluppel,
}

/// Options of flash heating (see [`super::flash`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlashOptions {
    /// Heat loss out of the contact regions sideways, with the lateral wavevector `λ = q`
    /// (default `true`).
    pub lateral_loss: bool,
    /// Dwell time `t(q) = dwell_factor · π/(q v)`: the time a rubber element spends crossing
    /// a contact region of diameter `π/q` (half a wavelength) at speed `v`.
    pub dwell_factor: f64,
    /// Convergence tolerance of the temperature at each scale, K: `|F(T) − T|` of the
    /// fixed point. Default 1e-5 K: tighter tolerances move μ by less than 1e-7 (relative),
    /// and at this one the extrapolated guess satisfies it at the first evaluation on nearly
    /// every scale.
    pub tolerance: f64,
}

impl Default for FlashOptions {
    fn default() -> Self {
        Self {
            lateral_loss: true,
            dwell_factor: 1.0,
            tolerance: 1e-5,
        }
    }
}

/// Options of the Persson model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerssonOptions {
    /// Correction factor `S(q)` (default linear, γ = 0.5).
    pub correction: Correction,
    /// Short-wavelength cut-off `q₁`.
    pub upper_cutoff: UpperCutoff,
    /// Long-wavelength cut-off: the spectrum is used from `max(q_low, lower_cutoff)`.
    pub lower_cutoff: Option<f64>,
    /// Flash heating (`None`: the rubber stays at `T₀` at every scale).
    pub flash: Option<FlashOptions>,
    /// Adhesive term.
    pub adhesion: AdhesionChoice,
    /// Wavevector grid.
    pub grid: GridOptions,
    /// Angular-integral tables.
    pub tables: TableOptions,
}

impl Default for PerssonOptions {
    fn default() -> Self {
        Self {
            correction: Correction::Linear { gamma: 0.5 },
            upper_cutoff: UpperCutoff::Spectrum,
            lower_cutoff: None,
            flash: None,
            adhesion: AdhesionChoice::None,
            grid: GridOptions::default(),
            tables: TableOptions::default(),
        }
    }
}

/// Quantities at each scale of one evaluation (for `--profile`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScaleProfile {
    /// Wavevectors `q`, rad/m.
    pub wavevector: Vec<f64>,
    /// `G(q)`.
    pub g: Vec<f64>,
    /// `P(q) = A(q)/A₀`.
    pub area_ratio: Vec<f64>,
    /// `T_q`, K.
    pub temperature: Vec<f64>,
    /// `dμ_visc/d ln q`.
    pub dmu_dlnq: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::OptionValue;

    #[test]
    fn the_upper_cutoff_is_q1_or_the_rms_slope_never_both() {
        let mut o = ModelOptions::new();
        assert_eq!(
            UpperCutoff::from_options(&o).unwrap(),
            UpperCutoff::Spectrum
        );
        o.set("q1", OptionValue::Number(2e5));
        assert_eq!(
            UpperCutoff::from_options(&o).unwrap(),
            UpperCutoff::Wavevector(2e5)
        );
        o.set("rms_slope", OptionValue::Number(1.0));
        match UpperCutoff::from_options(&o) {
            Err(FrictionError::BadParameter { name, reason, .. }) => {
                assert_eq!(name, "rms_slope");
                assert!(reason.contains("not both"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
        o.remove("q1");
        assert_eq!(
            UpperCutoff::from_options(&o).unwrap(),
            UpperCutoff::RmsSlope(1.0)
        );
    }
}
