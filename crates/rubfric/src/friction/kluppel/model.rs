//! The Klüppel-Heinrich friction model, from Klüppel, Müller, Le Gal, Heinrich 2003 (the
//! seed `002_8423ef0dfc928ded`, "the paper"), Sec. 2.4, Eqs. 18-23, on the contact layer of
//! [`crate::contact::kluppel`] (Eqs. 1-17; its doc comment lists each equation as read and
//! the symbols restored).
//!
//! ```text
//! μ   = μ_H + μ_A
//! μ_H = (1/2π) ⟨δ⟩/(σ₀ v) ∫_{ω_min}^{ω_max} ω E''(ω) S(ω) dω,   ⟨δ⟩ = b ⟨z_p⟩      (Eq. 23)
//!       ω_min = 2πv/ξ∥,  ω_max = 2πv/λ_min (Eq. 16)
//! μ_A = τ_s(v) (A_c/A₀)/σ₀,   A_c/A₀ of Eq. 17
//! ```
//!
//! **Eq. 23** is the energy balance of Eqs. 18-22 (dissipated power of a layer of thickness
//! `⟨δ⟩` over the nominal area, divided by `F_N v`). Restored: the `2` of `1/(2π)` (the seed
//! keeps the `π`; the review's Eq. 28 prints `1/2` with a spectrum that carries its own
//! `1/π` — the seed's form is used). `E''` is the Young's loss modulus, as printed.
//!
//! **The spectrum `S(ω)`** (Eqs. 2, 19-22): `S` is the spectrum of the roughness-induced
//! *strain* (Eq. 22), so it has units of time. Eq. 2 gives the height spectrum in the spatial
//! frequency `f`: `S(f) = k (f/f_min)^{−(7−2D)}` above `f_min = 1/ξ∥` with `k = (3−D) ξ⊥² ξ∥`
//! (restored `ξ⊥²` by units: then `∫_{f_min}^∞ S df = ξ⊥²/2 = σ̃²`, the profile's variance —
//! `spectrum_variance_is_the_profile_variance`). Sliding at `v` maps `f = ω/(2πv)`. The
//! strain is the height over the thickness of the excited layer, `ε = z/⟨δ⟩`: Sec. 2.4 starts
//! from "a one-dimensional deformation of a cylindrical rubber block" of thickness `⟨δ⟩`, and
//! the Conclusions say that KH comes closer to Persson (whose `μ` is the larger one there:
//! Persson's is lowered by a *smaller* `ζ`) with "a much larger ratio of penetrated rubber
//! volume to dynamically excited volume", i.e. a smaller `⟨δ⟩/⟨z_p⟩` raises `μ_H` — so
//! `μ_H ∝ 1/⟨δ⟩`, which this strain gives and a strain normalised by a descriptor (e.g.
//! `z/ξ∥`, `μ_H ∝ ⟨δ⟩`) would not. With `S = S_z/⟨δ⟩²`, Eq. 23 becomes
//!
//! ```text
//! μ_H = 1/(2π σ₀ v ⟨δ⟩) ∫_{ω_min}^{ω_max} ω E''(ω) S_z(ω) dω,
//! S_z(ω) = H(λ) C_z(λ)/ω,   λ = 2πv/ω,   H = (1/2) d ln C_z/d ln λ
//!        = (3−D) ξ⊥² ξ∥/(2πv) · (ω/ω_min)^{−(7−2D)}      (one regime; = S(f)/(2πv))
//! ```
//!
//! The first form of `S_z` also covers two regimes (the integral is split at `ω₂ = 2πv/λ₂`;
//! the `micro_hysteresis_fraction` diagnostic is the micro range's share).
//!
//! **`⟨δ⟩ = b ⟨z_p⟩`**: `⟨δ⟩` the thickness of the dynamically excited layer, `⟨z_p⟩` the mean
//! penetration depth; the paper gives their ratio in its captions: Fig. 6b "50" (the one
//! legible value), Figs. 5a, 6a, 7a an empty value (the extraction drops the digit `2`, so
//! "2", "22" or "2.2"), Fig. 10 3.3. Default `b = 50` ([`EXCITED_LAYER_RATIO`]): with it the
//! tread compound's μ_H on the paper's tracks is of the order of its Figs. 6-7
//! (validation.md). `⟨z_p⟩` here is the GW mean penetration of the summits in contact,
//! `⟨z_p⟩ = σ̃_s F₁(t_s)/F₀(t_s)` (Eqs. 3-4 per contact), so that the load enters through
//! `d_s` as the paper says below Eq. 17.
//!
//! **Open: the pairing of `⟨δ⟩` and `⟨z_p⟩`, and Fig. 6a.** The seed prints a `⟨z_p⟩` law,
//! Eq. 24, `⟨z_p⟩ = σ̃ F₁(d/σ̃)` with `F₁` of Eq. 25 (the profile's penetrated volume per
//! nominal area, no `1/F₀`), and Eq. 23 with `⟨δ⟩` in the numerator; the review's Eq. 29
//! gives `⟨z_p⟩ = π ξ∥ σ₀/E'(ω_min)`. Read that way, Eq. 23 needs a strain length `L` that
//! does not depend on the load (`ε = z/L`). Three pairings were measured against Figs. 6a/6b
//! (μ_H rising with load 0.1 → 0.6 MPa on the blunt track, falling on the sharp one;
//! 20 °C, 0.1 mm/s..1 m/s, s = 1.0-1.2, `z_max` = 2-5 σ̃; validation.md has the table):
//!
//! | reading | μ_H ∝ | μ_H(0.6 MPa)/μ_H(0.1 MPa), blunt | sharp |
//! |---|---|---|---|
//! | this model: strain `z/⟨δ⟩`, per-contact `⟨z_p⟩` | `J/(σ₀ ⟨z_p⟩)` | 0.08-0.10 | 0.07-0.09 |
//! | `⟨δ⟩` in the numerator, Eq. 24 | `J F₁(d/σ̃)/(E*(ω_min) F_{3/2}(d_s/σ̃_s))` | 0.78-1.14 | 0.79-1.19 |
//! | `⟨δ⟩` in the numerator, review Eq. 29 | `J/E'(ω_min)` | 1.01-1.08 | 1.02-1.13 |
//!
//! (`J = ∫ω E'' S_z dω`, which grows by 2-11 % over the sixfold load as `λ_min` falls;
//! `E*` the modulus norm.) The second rises only where it rises on both tracks (s = 1.2,
//! `z_max` = 5 σ̃); on a denser grid no setting makes the blunt track rise while the sharp
//! one falls. None gives the opposite signs of the two figures with Gaussian heights, so
//! none is adopted over the other on that ground; this model keeps the first, for the
//! Conclusions' remark above (`μ_H ∝ 1/⟨δ⟩`). The second is the only one in which the
//! track's height distribution sets the sign, as the paper says of its Eq. 5 and of
//! Figs. 6a/6b; with a measured `φ(z)` (its Fig. 3) instead of a Gaussian it could give
//! both — not available from three descriptors.
//!
//! **Adhesion**: [`ShearLaw::Kluppel`] with the compound's `[adhesion.kluppel]` parameters,
//! times the true contact area `A_c/A₀` of Eq. 17, over `σ₀` (review Eq. 31).
//!
//! **Range.** A point is outside the model, with a status that says why, when (a) the
//! summits' GW area (Eq. 4) reaches the nominal area: Sec. 2.2 needs independent asperities;
//! (b) Eq. 13 has no root below `ξ∥` (the load does not fill the largest asperities'
//! cavities) or the root lies below the atomic scale; (c) `A_c/A₀` of Eq. 17 exceeds 1;
//! (e, below) `μ_H` exceeds the profile's slope in contact; (d) the lowest excitation frequency `ω_min = 2πv/ξ∥` lies above the frequency of the
//! compound's `tan δ` maximum at that temperature (the reason gives the distance in decades).
//!
//! *Reading of (d), and why `ω_min`.* Above the `tan δ` maximum (the middle of the glass
//! transition on the frequency axis; the paper builds its master curves by making the
//! `tan δ` curves smooth, Sec. 3) the storage modulus climbs towards the glassy plateau and
//! the rubber no longer conforms as a rubber. Which end of the excited band
//! `[ω_min, ω_max]` to compare follows from where the paper's laws take the modulus: the
//! apparent stress (Eq. 8), hence `t_s`, the penetration `⟨z_p⟩` and the excited layer
//! `⟨δ⟩`, all use `|E*(ω_min)|` — the largest asperities, which carry the load, are met at
//! `ω_min`. The upper end `ω_max = 2πv/λ_min` is *inside* the paper's model when it reaches
//! the transition: its abstract takes the master curve "up to high frequencies in the glassy
//! zone", Eq. 13 with `|E*(ω_max)|` then raises `λ_min` (the upturn of its Fig. 8, which it
//! calls reasonable, "even the lower cut-off frequency" being in the transition there), and
//! its friction curves owe their maximum to the band's upper part crossing the loss peak.
//! So a status where `ω_max` passes the `tan δ` maximum would refuse what the paper
//! computes (with the built-in tread compound at 20 °C and 0.3 MPa on the sharp track:
//! every speed from 3.2 m/s), while one where `ω_min` passes it marks where Eq. 8 and
//! `⟨z_p⟩` would rest on a glassy modulus. The earlier limit at the `E''` maximum (1-2
//! decades further into the transition) let the linear law run there: `μ_H ∝ E''/σ₀`
//! reached 57 between the two maxima. Every result carries `glass_transition_decades`,
//! `log₁₀` of the `tan δ` maximum's frequency over `ω_min` (positive for every result).
//!
//! (e) `μ_H` of Eq. 23 exceeds the rms slope of the profile over the contact interval
//! `[λ_min, ξ∥]`, `(∫ (2πf)² S(f) df)^{1/2}` with Eq. 2 between `1/ξ∥` and `1/λ_min` (one
//! regime: `2π ξ⊥/ξ∥ [H((ξ∥/λ_min)^{2−2H} − 1)/(2−2H)]^{1/2}`). *Why.* Without adhesion
//! the road acts on the rubber through normal stress alone (Sec. 2.4: oscillating forces
//! transmitted by the asperities), and the hysteresis friction force is the tangential part
//! of that stress on the flanks it presses: `μ_H` is a pressure-weighted mean slope of the
//! surface in contact. Eq. 23 does not know this: it charges the dissipation of a layer
//! `⟨δ⟩` over the whole nominal area, whatever the load, while `⟨z_p⟩` per contact (and so
//! `⟨δ⟩`) changes little with it, so `μ_H` follows `1/σ₀` at low load (measured: from
//! 0.3 MPa to 1 kPa the spectrum integral changes by < 50 %, `⟨z_p⟩` by 2-4×, `σ₀` by
//! 300×; μ_H = 3.7·10⁵ at 1 Pa on the blunt track) and, near the transition, grows with
//! `E''` (13 at −20 °C, 0.1 mm/s, 0.1 MPa). A mean slope above the rms slope would need the
//! load to rest on the steepest front flanks only; the rms slope (3-6 on the paper's tracks)
//! is taken as the bound beyond which the number is not a prediction. The state carries it
//! as `contact_slope`.
//!
//! **Numerics.** Prepared once: `E''` and `|E|` of the compound at its reference temperature
//! on a uniform grid in `ln ω` (32 per decade over 10⁻¹⁶..10²² rad/s, cubic Hermite;
//! outside it the modulus is evaluated directly), `ln F₀`, `ln F₁`, `ln F_{3/2}` on a
//! uniform grid in `t` (`−8 ≤ t ≤ 12`, spacing 0.01), and the frequency of the `tan δ`
//! maximum (on the table's grid, 1/32 decade).
//! Per evaluation: the shift; `t_s` from the inverted `F_{3/2}` table; `λ_min` by Brent's
//! method on Eq. 13; the spectrum integral by Gauss-Legendre (8 nodes per decade of `ω`).
//! The reference path ([`KluppelHeinrichModel::evaluate_reference`]) runs the same formulas
//! on the direct modulus, the quadrature GW functions and adaptive quadrature.

use crate::contact::greenwood_williamson::gw_function;
use crate::contact::kluppel::{
    lambda_min, KluppelRoughness, KluppelSurface, AFFINE_FACTOR, MAX_HEIGHT_IN_RMS,
};
use crate::contact::ContactError;
use crate::friction::shear::ShearLaw;
use crate::friction::{
    Conditions, Contribution, Diagnostic, FrictionError, FrictionModel, FrictionResult,
    PointResult, Sweep,
};
use crate::material::{Compound, ModulusModel, TemperatureShift};
use crate::numerics::interpolation::{Pchip, UniformHermite, UniformHermitePair};
use crate::numerics::quadrature::{adaptive, AdaptiveOptions, GaussLegendre};
use crate::numerics::roots::brent;
use std::f64::consts::{LN_10, PI};

/// Default `b = ⟨δ⟩/⟨z_p⟩`: 50, the ratio of the caption of Fig. 6b (module docs).
pub const EXCITED_LAYER_RATIO: f64 = 50.0;

/// Options of the Klüppel-Heinrich model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KluppelOptions {
    /// `b` of `⟨δ⟩ = b⟨z_p⟩` (default [`EXCITED_LAYER_RATIO`]).
    pub penetration_factor: f64,
    /// Affine scaling factor `s ≥ 1` of Eq. 6 (default [`AFFINE_FACTOR`] = 1.1).
    pub affine_factor: f64,
    /// `z_max − ⟨z⟩` of Eq. 7 in units of the profile's rms height (default 3).
    pub max_height: f64,
    /// A fixed `λ_min` (m, below `ξ∥`) instead of Eq. 16, for sensitivity studies (Fig. 7a).
    pub fixed_lambda_min: Option<f64>,
    /// Adhesive term from the compound's `[adhesion.kluppel]` (default `false`).
    pub adhesion: bool,
    /// Gauss-Legendre nodes per decade of `ω` in the spectrum integral (default 8).
    pub nodes_per_decade: usize,
}

impl Default for KluppelOptions {
    fn default() -> Self {
        Self {
            penetration_factor: EXCITED_LAYER_RATIO,
            affine_factor: AFFINE_FACTOR,
            max_height: MAX_HEIGHT_IN_RMS,
            fixed_lambda_min: None,
            adhesion: false,
            nodes_per_decade: 8,
        }
    }
}

/// Modulus table range and density (rad/s at the reference temperature).
const TABLE_OMEGA: (f64, f64) = (1e-16, 1e22);
const TABLE_POINTS_PER_DECADE: f64 = 32.0;
/// GW-function table: `t` from, to, spacing.
const GW_TABLE: (f64, f64, f64) = (-8.0, 12.0, 0.01);

fn numerics(e: impl std::fmt::Display) -> FrictionError {
    FrictionError::Numerics(e.to_string())
}

fn contact(e: ContactError) -> FrictionError {
    match e {
        ContactError::BadParameter {
            name,
            value,
            reason,
        } => FrictionError::BadParameter {
            name: name.to_string(),
            value,
            reason: reason.to_string(),
        },
        ContactError::NoSolution(why) => FrictionError::OutOfRange(why),
        other => FrictionError::Numerics(other.to_string()),
    }
}

fn bad(name: &str, value: f64, reason: &str) -> FrictionError {
    FrictionError::BadParameter {
        name: name.to_string(),
        value,
        reason: reason.to_string(),
    }
}

/// `ln F₀`, `ln F₁`, `ln F_{3/2}` on a uniform grid in `t`, and the inverse `t(−ln F_{3/2})`
/// (PCHIP through the same nodes, polished by Newton steps on the forward table).
#[derive(Debug, Clone)]
struct GwTables {
    ln_f0: UniformHermite,
    ln_f1: UniformHermite,
    ln_f32: UniformHermite,
    inverse: Pchip,
}

impl GwTables {
    fn new() -> Result<Self, FrictionError> {
        let (t0, t1, h) = GW_TABLE;
        let n = ((t1 - t0) / h).round() as usize;
        let column = |order: f64| -> Result<Vec<f64>, FrictionError> {
            (0..=n)
                .map(|k| gw_function(order, t0 + h * k as f64).map(f64::ln))
                .collect::<Result<Vec<_>, _>>()
                .map_err(contact)
        };
        let f32 = column(1.5)?;
        let inverse = Pchip::new(
            f32.iter().map(|y| -y).collect(),
            (0..=n).map(|k| t0 + h * k as f64).collect(),
        )
        .map_err(numerics)?;
        let table = |y: Vec<f64>| UniformHermite::smooth(t0, h, y).map_err(numerics);
        Ok(Self {
            ln_f0: table(column(0.0)?)?,
            ln_f1: table(column(1.0)?)?,
            ln_f32: table(f32)?,
            inverse,
        })
    }

    /// `t` at which `ln F_{3/2}(t) = target`, `None` outside the table.
    fn separation(&self, target: f64) -> Option<f64> {
        let (x0, x1) = self.inverse.domain();
        if !(-target >= x0 && -target <= x1) {
            return None;
        }
        let (mut t, _) = self.inverse.eval_with_derivative(-target);
        for _ in 0..2 {
            let (_, slope) = self.inverse.eval_with_derivative(-self.ln_f32.eval(t));
            t -= (target - self.ln_f32.eval(t)) * slope;
        }
        Some(t)
    }
}

/// The compound's `E''` and `|E|` at the reference temperature, tabulated in `ln ω`.
#[derive(Debug, Clone)]
struct ModulusTables {
    /// `(E'', |E|)`.
    modulus: UniformHermitePair,
    ln_range: (f64, f64),
    /// `ln ω` of the largest `tan δ` on the table's grid (reference temperature).
    ln_tan_delta_peak: f64,
}

impl ModulusTables {
    fn new(model: &dyn ModulusModel) -> Result<Self, FrictionError> {
        let (u0, u1) = (TABLE_OMEGA.0.ln(), TABLE_OMEGA.1.ln());
        let n = ((u1 - u0) / LN_10 * TABLE_POINTS_PER_DECADE).ceil() as usize;
        let h = (u1 - u0) / n as f64;
        let (mut loss, mut magnitude) = (Vec::with_capacity(n + 1), Vec::with_capacity(n + 1));
        let mut tan_delta = Vec::with_capacity(n + 1);
        for k in 0..=n {
            let m = model.modulus((u0 + h * k as f64).exp());
            loss.push(m.loss);
            magnitude.push(m.storage.hypot(m.loss));
            tan_delta.push(m.loss / m.storage);
        }
        // a flat tan δ (no glass transition, e.g. a test modulus) has no glassy flank
        let peak = if tan_delta.iter().all(|&x| x == tan_delta[0]) {
            n
        } else {
            (0..=n).fold(0, |best, k| {
                if tan_delta[k] > tan_delta[best] {
                    k
                } else {
                    best
                }
            })
        };
        Ok(Self {
            ln_tan_delta_peak: u0 + h * peak as f64,
            modulus: UniformHermitePair::smooth(u0, h, loss, magnitude).map_err(numerics)?,
            ln_range: (u0, u1),
        })
    }

    /// `(E'', |E|)` at the reference temperature at `ln ω`.
    #[inline]
    fn at(&self, ln_omega: f64, model: &dyn ModulusModel) -> (f64, f64) {
        if ln_omega >= self.ln_range.0 && ln_omega <= self.ln_range.1 {
            self.modulus.eval_inside(ln_omega)
        } else {
            let m = model.modulus(ln_omega.exp());
            (m.loss, m.storage.hypot(m.loss))
        }
    }
}

/// Tables and Gauss-Legendre (fast) or direct evaluations and adaptive quadrature
/// (reference): the same formulas run on either.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Path {
    Fast,
    Reference,
}

/// The Klüppel-Heinrich model prepared for one compound and one road.
#[derive(Debug, Clone)]
pub struct KluppelHeinrichModel {
    compound: Compound,
    surface: KluppelSurface,
    options: KluppelOptions,
    moduli: ModulusTables,
    gw: GwTables,
    shear: ShearLaw,
    rule: GaussLegendre,
}

/// The contact state of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KluppelContact {
    /// Nominal stress `σ₀`, Pa.
    pub nominal_stress: f64,
    /// Reduced summit separation `t_s = d_s/σ̃_s` (Eq. 8).
    pub summit_separation: f64,
    /// Reduced profile separation `t = d/σ̃` (Eq. 7).
    pub profile_separation: f64,
    /// The summits' GW area fraction (Eq. 4).
    pub summit_area_ratio: f64,
    /// Mean penetration depth `⟨z_p⟩`, m.
    pub mean_penetration: f64,
    /// Smallest length scale in contact `λ_min`, m (Eq. 16).
    pub lambda_min: f64,
    /// True contact area fraction `A_c/A₀` (Eq. 17).
    pub area_ratio: f64,
    /// `ω_min = 2πv/ξ∥`, rad/s.
    pub omega_min: f64,
    /// `ω_max = 2πv/λ_min`, rad/s.
    pub omega_max: f64,
    /// `log₁₀` of the `tan δ` maximum's frequency over `ω_min`: how many decades the slowest
    /// excitation lies below the glass transition (negative: above the `tan δ` maximum, where
    /// the friction gives a status, range (d); the contact layer alone is given there).
    pub glass_transition_decades: f64,
}

/// Everything one evaluation computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KluppelState {
    /// The contact layer.
    pub contact: KluppelContact,
    /// `μ_H` (Eq. 23).
    pub mu_hysteresis: f64,
    /// The part of `μ_H` from below the crossover `λ₂` (0 for one regime).
    pub mu_hysteresis_micro: f64,
    /// `μ_A`.
    pub mu_adhesion: f64,
    /// The profile's rms slope over the contact interval `[λ_min, ξ∥]`, the bound of range
    /// (e) on `μ_H`.
    pub contact_slope: f64,
}

impl KluppelHeinrichModel {
    /// Prepares the model: the modulus and GW tables and the adhesion law.
    pub fn new(
        compound: Compound,
        roughness: KluppelRoughness,
        options: KluppelOptions,
    ) -> Result<Self, FrictionError> {
        for (name, value) in [
            ("b", options.penetration_factor),
            ("affine_factor", options.affine_factor),
            ("max_height", options.max_height),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(bad(name, value, "must be positive and finite"));
            }
        }
        if let Some(l) = options.fixed_lambda_min {
            if !(l > 0.0 && l < roughness.xi_par) {
                return Err(bad("lambda_min", l, "must lie in (0, xi_par)"));
            }
        }
        if options.nodes_per_decade == 0 {
            return Err(bad("nodes_per_decade", 0.0, "must be at least 1"));
        }
        let surface = KluppelSurface::new(roughness, options.affine_factor, options.max_height)
            .map_err(contact)?;
        let shear = if options.adhesion {
            ShearLaw::kluppel(
                compound.adhesion().kluppel.ok_or_else(|| {
                    FrictionError::MissingInput(format!(
                        "adhesion 'kluppel' needs [adhesion.kluppel] in compound '{}'",
                        compound.name()
                    ))
                })?,
                &compound,
            )
        } else {
            ShearLaw::None
        };
        Ok(Self {
            moduli: ModulusTables::new(compound.modulus_model())?,
            gw: GwTables::new()?,
            compound,
            surface,
            options,
            shear,
            rule: GaussLegendre::new(options.nodes_per_decade),
        })
    }

    /// The road with its summit ensemble.
    pub fn surface(&self) -> &KluppelSurface {
        &self.surface
    }

    /// The compound.
    pub fn compound(&self) -> &Compound {
        &self.compound
    }

    /// `(E'', |E|)` at the temperature of `shift`, at `ln ω`.
    fn modulus(&self, path: Path, shift: &TemperatureShift, ln_omega: f64) -> (f64, f64) {
        let model = self.compound.modulus_model();
        let (loss, abs) = match path {
            Path::Fast => self.moduli.at(ln_omega + shift.ln_a, model),
            Path::Reference => {
                let m = model.modulus((ln_omega + shift.ln_a).exp());
                (m.loss, m.storage.hypot(m.loss))
            }
        };
        (shift.vertical * loss, shift.vertical * abs)
    }

    /// `F_n(t)` for `n` = 0, 1, 3/2.
    fn gw_function(&self, path: Path, order: f64, t: f64) -> Result<f64, FrictionError> {
        match path {
            Path::Fast => {
                let table = if order == 0.0 {
                    &self.gw.ln_f0
                } else if order == 1.0 {
                    &self.gw.ln_f1
                } else {
                    &self.gw.ln_f32
                };
                Ok(table.eval(t).exp())
            }
            Path::Reference => gw_function(order, t).map_err(contact),
        }
    }

    /// `t_s` with `F_{3/2}(t_s) = target`.
    fn summit_separation(&self, path: Path, target: f64) -> Option<f64> {
        let (t0, t1, _) = GW_TABLE;
        match path {
            Path::Fast => self.gw.separation(target.ln()),
            Path::Reference => {
                let g = |t: f64| gw_function(1.5, t).map(f64::ln).unwrap_or(f64::NAN) - target.ln();
                if g(t0) < 0.0 || g(t1) > 0.0 {
                    return None;
                }
                brent(g, t0, t1, 1e-13).ok()
            }
        }
    }

    fn integrate(
        &self,
        path: Path,
        a: f64,
        b: f64,
        f: &dyn Fn(f64) -> f64,
    ) -> Result<f64, FrictionError> {
        match path {
            Path::Fast => {
                let panels = ((b - a) / LN_10).ceil().max(1.0) as usize;
                let h = (b - a) / panels as f64;
                Ok((0..panels)
                    .map(|k| {
                        self.rule
                            .integrate(a + h * k as f64, a + h * (k + 1) as f64, f)
                    })
                    .sum())
            }
            Path::Reference => {
                let options = AdaptiveOptions {
                    absolute: 0.0,
                    relative: 1e-10,
                    max_intervals: 4000,
                };
                adaptive(f, a, b, options)
                    .map(|i| i.value)
                    .map_err(numerics)
            }
        }
    }

    /// The profile's rms slope over the contact interval `[λ_min, ξ∥]`: `(∫ (ω/v)² S_z(ω)
    /// dω)^{1/2}` over `[ω_min, ω_max]` (the height spectrum of Eq. 2 weighted by `(2πf)²`),
    /// by the same quadrature as the hysteresis integral.
    fn contact_slope(
        &self,
        path: Path,
        velocity: f64,
        omega_min: f64,
        omega_max: f64,
    ) -> Result<f64, FrictionError> {
        let r = &self.surface.roughness;
        // (ω/v)² S_z dω = (ω/v)² H C_z d ln ω,  λ = 2πv/ω
        let integrand = |ln_omega: f64| {
            let omega = ln_omega.exp();
            let lambda = 2.0 * PI * velocity / omega;
            (omega / velocity).powi(2) * r.local_hurst(lambda) * r.hdc(lambda)
        };
        let (a, b) = (omega_min.ln(), omega_max.ln());
        if b <= a {
            return Ok(0.0);
        }
        let crossover = r
            .micro
            .map(|(lc, _)| (2.0 * PI * velocity / lc).ln())
            .filter(|&c| c > a && c < b);
        let square = match crossover {
            Some(c) => {
                self.integrate(path, a, c, &integrand)? + self.integrate(path, c, b, &integrand)?
            }
            None => self.integrate(path, a, b, &integrand)?,
        };
        Ok(square.sqrt())
    }

    /// `∫ ω E''(ω) S(ω) dω` over `[ω_min, ω_max]` split at `ω₂`, as `(total, micro part)`.
    fn spectrum_integral(
        &self,
        path: Path,
        shift: &TemperatureShift,
        velocity: f64,
        omega_min: f64,
        omega_max: f64,
    ) -> Result<(f64, f64), FrictionError> {
        let r = &self.surface.roughness;
        // ω E'' S_z dω = E'' H C_z ω d ln ω,  λ = 2πv/ω
        let integrand = |ln_omega: f64| {
            let omega = ln_omega.exp();
            let lambda = 2.0 * PI * velocity / omega;
            self.modulus(path, shift, ln_omega).0 * r.local_hurst(lambda) * r.hdc(lambda) * omega
        };
        let (a, b) = (omega_min.ln(), omega_max.ln());
        if b <= a {
            return Ok((0.0, 0.0));
        }
        let crossover = r
            .micro
            .map(|(lc, _)| (2.0 * PI * velocity / lc).ln())
            .filter(|&c| c > a && c < b);
        match crossover {
            Some(c) => {
                let macro_part = self.integrate(path, a, c, &integrand)?;
                let micro = self.integrate(path, c, b, &integrand)?;
                Ok((macro_part + micro, micro))
            }
            None => Ok((self.integrate(path, a, b, &integrand)?, 0.0)),
        }
    }

    /// The full state at `conditions` (fast path).
    pub fn state(&self, conditions: &Conditions) -> Result<KluppelState, FrictionError> {
        conditions.validate()?;
        let shift = self.compound.shift_at(conditions.temperature)?;
        self.state_at(Path::Fast, &shift, conditions.velocity, conditions.pressure)
    }

    /// The same formulas on the direct modulus, quadrature GW functions and adaptive
    /// quadrature at relative tolerance 10⁻¹⁰ (slow; for the tests).
    pub fn evaluate_reference(
        &self,
        conditions: &Conditions,
    ) -> Result<KluppelState, FrictionError> {
        conditions.validate()?;
        let shift = self.compound.shift_at(conditions.temperature)?;
        self.state_at(
            Path::Reference,
            &shift,
            conditions.velocity,
            conditions.pressure,
        )
    }

    /// The contact layer alone (Eqs. 7-17) at `conditions`, with the contact's own range
    /// checks (a)-(c) but not the friction's (d): Fig. 8 and 9a of the paper show λ_min
    /// and A_c/A₀ into the glass transition.
    pub fn contact(&self, conditions: &Conditions) -> Result<KluppelContact, FrictionError> {
        conditions.validate()?;
        let shift = self.compound.shift_at(conditions.temperature)?;
        self.contact_at(Path::Fast, &shift, conditions.velocity, conditions.pressure)
    }

    /// `log₁₀(ω_tanδ,max/ω_min)` at the temperature of `shift`.
    fn glass_transition_decades(&self, shift: &TemperatureShift, omega_min: f64) -> f64 {
        (self.moduli.ln_tan_delta_peak - shift.ln_a - omega_min.ln()) / LN_10
    }

    fn contact_at(
        &self,
        path: Path,
        shift: &TemperatureShift,
        velocity: f64,
        pressure: f64,
    ) -> Result<KluppelContact, FrictionError> {
        let surface = &self.surface;
        let r = surface.roughness;
        let abs_modulus = |omega: f64| -> Result<f64, ContactError> {
            let e = self.modulus(path, shift, omega.ln()).1;
            if e > 0.0 && e.is_finite() {
                Ok(e)
            } else {
                Err(ContactError::BadParameter {
                    name: "modulus",
                    value: e,
                    reason: "must be positive and finite",
                })
            }
        };
        let omega_min = 2.0 * PI * velocity / r.xi_par;
        let e_top = abs_modulus(omega_min).map_err(contact)?;
        // Eq. 8 inverted for t_s
        let target =
            pressure / (surface.stress_prefactor() * e_top * self.compound.plane_strain_factor());
        let t_s = self.summit_separation(path, target).ok_or_else(|| {
            FrictionError::OutOfRange(format!(
                "nominal stress {pressure:.3e} Pa puts the summits outside the \
                 Greenwood-Williamson range -8 <= d_s/sigma_s <= 12 for this road and compound"
            ))
        })?;
        let f1_s = self.gw_function(path, 1.0, t_s)?;
        let summit_area = surface.macro_area_prefactor() * f1_s;
        if !(summit_area < 1.0) {
            return Err(FrictionError::OutOfRange(format!(
                "the summits' contact area (Eq. 4) is {summit_area:.3} of the nominal area: \
                 the asperities no longer act independently (Sec. 2.2)"
            )));
        }
        let mean_penetration =
            surface.summit_height_std * f1_s / self.gw_function(path, 0.0, t_s)?;
        let t = surface.profile_separation(t_s);
        let f0 = self.gw_function(path, 0.0, t)?;
        let lambda = match self.options.fixed_lambda_min {
            Some(l) => l,
            None => lambda_min(surface, pressure, f0, velocity, abs_modulus).map_err(contact)?,
        };
        let area = surface.area_ratio(f0, lambda);
        if !(area <= 1.0) {
            return Err(FrictionError::OutOfRange(format!(
                "the true contact area of Eq. 17 is {area:.3} of the nominal area"
            )));
        }
        let omega_max = 2.0 * PI * velocity / lambda;
        Ok(KluppelContact {
            nominal_stress: pressure,
            summit_separation: t_s,
            profile_separation: t,
            summit_area_ratio: summit_area,
            mean_penetration,
            lambda_min: lambda,
            area_ratio: area,
            omega_min,
            omega_max,
            glass_transition_decades: self.glass_transition_decades(shift, omega_min),
        })
    }

    fn state_at(
        &self,
        path: Path,
        shift: &TemperatureShift,
        velocity: f64,
        pressure: f64,
    ) -> Result<KluppelState, FrictionError> {
        let omega_min = 2.0 * PI * velocity / self.surface.roughness.xi_par;
        // (d) the glassy flank: ω_min above the tan δ maximum at this temperature
        let decades = self.glass_transition_decades(shift, omega_min);
        if decades < 0.0 {
            return Err(FrictionError::OutOfRange(format!(
                "the lowest excitation frequency 2 pi v/xi_par = {omega_min:.3e} rad/s lies \
                 {:.2} decades above the compound's tan delta maximum ({:.3e} rad/s at this \
                 temperature): the largest asperities, which carry the load (Eq. 8), meet \
                 the rubber on the glassy flank of its glass transition, outside the \
                 rubber-elastic contact and penetration laws of the theory",
                -decades,
                (self.moduli.ln_tan_delta_peak - shift.ln_a).exp()
            )));
        }
        let contact = self.contact_at(path, shift, velocity, pressure)?;
        let (integral, micro) =
            self.spectrum_integral(path, shift, velocity, omega_min, contact.omega_max)?;
        let excited_layer = self.options.penetration_factor * contact.mean_penetration;
        let factor = 1.0 / (2.0 * PI * pressure * velocity * excited_layer);
        // (e) μ_H above the rms slope of the profile in contact
        let slope = self.contact_slope(path, velocity, omega_min, contact.omega_max)?;
        if factor * integral > slope {
            return Err(FrictionError::OutOfRange(format!(
                "Eq. 23 gives mu_H = {:.3}, above the rms slope {slope:.3} of the profile over \
                 the contact interval [lambda_min, xi_par] = [{:.3e}, {:.3e}] m: hysteresis \
                 friction is the tangential part of the normal stress on the asperities' \
                 flanks and cannot exceed their slope; at this load ({pressure:.3e} Pa) the \
                 theory's dissipation over the whole nominal area is not balanced by the load",
                factor * integral,
                contact.lambda_min,
                self.surface.roughness.xi_par
            )));
        }
        let tau = self.shear.shear_stress(velocity, shift.log10_a);
        Ok(KluppelState {
            contact,
            mu_hysteresis: factor * integral,
            mu_hysteresis_micro: factor * micro,
            mu_adhesion: tau * contact.area_ratio / pressure,
            contact_slope: slope,
        })
    }

    fn result(state: KluppelState) -> FrictionResult {
        let h = state.mu_hysteresis;
        FrictionResult {
            mu: h + state.mu_adhesion,
            contributions: vec![
                Contribution {
                    name: "hysteresis",
                    value: h,
                },
                Contribution {
                    name: "adhesion",
                    value: state.mu_adhesion,
                },
            ],
            area_ratio: Some(state.contact.area_ratio),
            diagnostics: DIAGNOSTICS
                .iter()
                .zip([
                    state.contact.lambda_min,
                    state.contact.mean_penetration,
                    if h > 0.0 {
                        state.mu_hysteresis_micro / h
                    } else {
                        0.0
                    },
                    state.contact.summit_area_ratio,
                    state.contact.summit_separation,
                    state.contact.glass_transition_decades,
                ])
                .map(|(&name, value)| Diagnostic { name, value })
                .collect(),
        }
    }
}

/// The diagnostics of every result, in order.
pub const DIAGNOSTICS: &[&str] = &[
    "lambda_min_m",
    "penetration_depth_m",
    "micro_hysteresis_fraction",
    "summit_area_ratio",
    "summit_separation",
    "glass_transition_decades",
];

impl FrictionModel for KluppelHeinrichModel {
    fn name(&self) -> &'static str {
        "kluppel-heinrich"
    }

    fn contribution_names(&self) -> Vec<&'static str> {
        vec!["hysteresis", "adhesion"]
    }

    fn diagnostic_names(&self) -> Vec<&'static str> {
        DIAGNOSTICS.to_vec()
    }

    fn evaluate(&self, conditions: &Conditions) -> Result<FrictionResult, FrictionError> {
        self.state(conditions).map(Self::result)
    }

    /// Shifts once for the temperature.
    fn evaluate_sweep(&self, sweep: &Sweep<'_>) -> Vec<PointResult> {
        let shift = self.compound.shift_at(sweep.temperature);
        sweep
            .velocities
            .iter()
            .map(|&v| {
                sweep.at(v).validate()?;
                self.state_at(Path::Fast, &shift.clone()?, v, sweep.pressure)
                    .map(Self::result)
            })
            .collect()
    }
}

impl KluppelHeinrichModel {
    /// Friction along a velocity sweep at one temperature and pressure, failing at the
    /// first point that fails ([`FrictionModel::evaluate_sweep`] collected).
    pub fn evaluate_velocities(
        &self,
        velocities: &[f64],
        temperature: f64,
        pressure: f64,
    ) -> Result<Vec<FrictionResult>, FrictionError> {
        self.evaluate_sweep(&Sweep::sliding(velocities, temperature, pressure))
            .into_iter()
            .collect()
    }
}
