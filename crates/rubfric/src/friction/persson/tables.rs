//! Tabulated angular integrals of the Persson theory.
//!
//! Both Persson integrands contain an integral over the direction `φ` of the wavevector
//! relative to the sliding direction (physics.md §2.1-2.2):
//!
//! ```text
//! A_loss(ω) = ∫₀^{2π} cos φ E''(ω cos φ) dφ          A_mod(ω) = ∫₀^{2π} |E(ω cos φ)|² dφ
//! ```
//!
//! at `ω = q v a_T`. At the reference temperature they are functions of `ω` alone, and the
//! time-temperature shift only moves and scales them: `A_loss(ω; T) = b_T A_loss(a_T ω)`,
//! `A_mod(ω; T) = b_T² A_mod(a_T ω)`. So they are computed once per compound (with
//! [`AngularQuadrature`], accurate for peaked integrands) on a uniform grid in `ln ω` and
//! interpolated by cubic Hermite polynomials with fourth-order slopes in O(1): the heart of
//! the model's speed. Outside the table (rare: beyond 10⁻¹⁶..10²² rad/s) they are evaluated
//! directly.

use crate::contact::persson::AngularQuadrature;
use crate::friction::FrictionError;
use crate::material::ModulusModel;
use crate::numerics::interpolation::UniformHermitePair;

/// Table range and density.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableOptions {
    /// Lowest tabulated `ω`, rad/s.
    pub omega_min: f64,
    /// Highest tabulated `ω`, rad/s.
    pub omega_max: f64,
    /// Points per decade of `ω`.
    pub points_per_decade: f64,
}

impl Default for TableOptions {
    fn default() -> Self {
        Self {
            omega_min: 1e-16,
            omega_max: 1e22,
            points_per_decade: 32.0,
        }
    }
}

/// The angular integrals at the reference temperature, tabulated in `ln ω`.
#[derive(Debug, Clone)]
pub struct AngularTables {
    /// `(A_loss, A_mod)`.
    integrals: UniformHermitePair,
    ln_range: (f64, f64),
    quadrature: AngularQuadrature,
}

fn numerics(e: impl std::fmt::Display) -> FrictionError {
    FrictionError::Numerics(e.to_string())
}

impl AngularTables {
    /// Tabulates both integrals for `model` (the compound at its reference temperature).
    pub fn new(model: &dyn ModulusModel, options: TableOptions) -> Result<Self, FrictionError> {
        let quadrature = AngularQuadrature::default();
        let (u0, u1) = (options.omega_min.ln(), options.omega_max.ln());
        let n = ((u1 - u0) / std::f64::consts::LN_10 * options.points_per_decade).ceil() as usize;
        let h = (u1 - u0) / n as f64;
        let mut loss = Vec::with_capacity(n + 1);
        let mut squared = Vec::with_capacity(n + 1);
        let modulus = |w: f64| {
            let m = model.modulus(w);
            (m.storage, m.loss)
        };
        for k in 0..=n {
            let omega = (u0 + h * k as f64).exp();
            let (l, s) = quadrature
                .loss_and_modulus_squared(omega, &modulus)
                .map_err(numerics)?;
            loss.push(l);
            squared.push(s);
        }
        Ok(Self {
            integrals: UniformHermitePair::smooth(u0, h, loss, squared).map_err(numerics)?,
            ln_range: (u0, u1),
            quadrature,
        })
    }

    /// `(A_loss, A_mod)` at the reference temperature for `ln ω`; `model` is used outside
    /// the table.
    #[inline(always)]
    pub fn at_ln_omega(
        &self,
        ln_omega: f64,
        model: &dyn ModulusModel,
    ) -> Result<(f64, f64), FrictionError> {
        if self.covers(ln_omega, ln_omega) {
            Ok(self.inside(ln_omega))
        } else {
            self.outside(ln_omega, model)
        }
    }

    /// Whether `[lo, hi]` (in `ln ω`) lies inside the table, so that a loop over it can use
    /// [`Self::inside`].
    #[inline]
    pub fn covers(&self, lo: f64, hi: f64) -> bool {
        lo >= self.ln_range.0 && hi <= self.ln_range.1
    }

    /// `(A_loss, A_mod)` for an `ln ω` that [`Self::covers`] vouched for.
    #[inline(always)]
    pub fn inside(&self, ln_omega: f64) -> (f64, f64) {
        self.integrals.eval_inside(ln_omega)
    }

    /// The table position of `ln ω` (cell units), for [`Self::inside_at`]; the position of
    /// `ln ω + d` is `position(ln ω) + d ·` [`Self::cells_per_unit`].
    pub fn position(&self, ln_omega: f64) -> f64 {
        self.integrals.position(ln_omega)
    }

    /// Table cells per unit of `ln ω`.
    pub fn cells_per_unit(&self) -> f64 {
        self.integrals.inverse_spacing()
    }

    /// [`Self::inside`] at a table position ([`Self::position`]).
    #[inline(always)]
    pub fn inside_at(&self, position: f64) -> (f64, f64) {
        self.integrals.eval_at_position(position)
    }

    /// The rare evaluation outside the table, kept out of the hot loops.
    #[cold]
    #[inline(never)]
    fn outside(
        &self,
        ln_omega: f64,
        model: &dyn ModulusModel,
    ) -> Result<(f64, f64), FrictionError> {
        Self::direct(&self.quadrature, ln_omega.exp(), model)
    }

    /// The integrals by direct quadrature (no table).
    pub fn direct(
        quadrature: &AngularQuadrature,
        omega: f64,
        model: &dyn ModulusModel,
    ) -> Result<(f64, f64), FrictionError> {
        let modulus = |w: f64| {
            let m = model.modulus(w);
            (m.storage, m.loss)
        };
        quadrature
            .loss_and_modulus_squared(omega, &modulus)
            .map_err(numerics)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{builtin, HavriliakNegami, Zener};

    #[test]
    fn table_matches_direct_quadrature() {
        let hn = HavriliakNegami::new(8e6, 2.5e9, 3e-8, 0.55, 0.25).unwrap();
        let z = Zener::new(3e6, 3e9, 1e-4).unwrap();
        let tread = builtin::compound("fkm_seal").unwrap();
        let models: [&dyn ModulusModel; 3] = [&hn, &z, tread.modulus_model()];
        // Fourth-order tables at 32 points per decade: better than 1e-5 (the model targets
        // 1e-4 on μ), even where |E|² turns from flat to ∝ ω² within a decade.
        let fine = AngularQuadrature::new(48, 1e-14).unwrap();
        for model in models {
            let tables = AngularTables::new(model, TableOptions::default()).unwrap();
            for k in 0..200 {
                let ln_omega = (1e-12f64).ln() + k as f64 * 0.2371;
                let (a, b) = tables.at_ln_omega(ln_omega, model).unwrap();
                let (c, d) = AngularTables::direct(&fine, ln_omega.exp(), model).unwrap();
                assert!(
                    (a / c - 1.0).abs() < 1e-5,
                    "loss at ω = {:e}: {a} vs {c}",
                    ln_omega.exp()
                );
                assert!(
                    (b / d - 1.0).abs() < 1e-5,
                    "|E|² at ω = {:e}: {b} vs {d} ({})",
                    ln_omega.exp(),
                    model.describe()
                );
            }
        }
    }

    #[test]
    fn elastic_limit_is_two_pi_e_squared() {
        // Far below the transition a Zener solid is elastic with E = E₀: A_mod = 2π E₀²,
        // and A_loss = 4∫cos φ E''(ω cos φ) dφ with E'' ≈ ΔE ωτ cos φ ⇒ A_loss = π ΔE ω τ.
        let z = Zener::new(3e6, 3e9, 1e-4).unwrap();
        let tables = AngularTables::new(&z, TableOptions::default()).unwrap();
        let omega: f64 = 1e-6;
        let (loss, squared) = tables.at_ln_omega(omega.ln(), &z).unwrap();
        assert!((squared / (2.0 * std::f64::consts::PI * 9e12) - 1.0).abs() < 1e-9);
        assert!((loss / (std::f64::consts::PI * (3e9 - 3e6) * omega * 1e-4) - 1.0).abs() < 1e-7);
    }
}
