//! Angular integrals for anisotropic surfaces.
//!
//! With an anisotropic spectrum the angular integrals of [`super::tables`] carry `C(q, φ)`
//! (Carbone, Lorenz, Persson, Eur. Phys. J. E 29, 275 (2009); see
//! [`crate::surface::anisotropic`]):
//!
//! ```text
//! B_loss(q) = ∫₀^{2π} dφ cos φ C(q, θ + φ) E''(q v cos φ)      B_mod(q) = ∫₀^{2π} dφ C(q, θ + φ) |E(q v cos φ)|²
//! ```
//!
//! They depend on `q` and `qv` separately, so they cannot be tabulated in one variable; they
//! are summed over the nodes of the angular rule at every `q`, with the modulus itself
//! tabulated (E' and E'' in `ln ω` at the reference temperature). The rule's nodes
//! `φ = ±(π/2 − s)` keep the logarithmic clustering at `cos φ → 0` that resolves the loss peak
//! at high speed; `C(q, φ + π) = C(q, φ)` and `E(−ω) = conj E(ω)` fold `[π/2, 3π/2]` onto
//! `[−π/2, π/2]`. For `C(q, φ) = C(q)` the sums reduce to `C(q)` times the isotropic
//! integrals (tested).

#[cfg(doc)]
use crate::contact::persson::AngularQuadrature;
use crate::friction::FrictionError;
use crate::material::ModulusModel;
use crate::numerics::interpolation::UniformHermitePair;
use crate::numerics::quadrature::GaussLegendre;
use crate::surface::anisotropic::AnisotropicPsd;
use std::f64::consts::{FRAC_PI_2, PI};

/// The complex modulus at the reference temperature tabulated in `ln ω`.
#[derive(Debug, Clone)]
pub struct ModulusTable {
    /// `(E', E'')`.
    modulus: UniformHermitePair,
    ln_range: (f64, f64),
}

impl ModulusTable {
    /// Tabulates `E'` and `E''` of `model` from 10⁻¹⁶ to 10²² rad/s, 32 points per decade
    /// (the range and density of the angular tables).
    pub fn new(model: &dyn ModulusModel) -> Result<Self, FrictionError> {
        let (u0, u1) = (1e-16f64.ln(), 1e22f64.ln());
        let n = ((u1 - u0) / std::f64::consts::LN_10 * 32.0).ceil() as usize;
        let h = (u1 - u0) / n as f64;
        let (storage, loss): (Vec<f64>, Vec<f64>) = (0..=n)
            .map(|k| model.modulus((u0 + h * k as f64).exp()))
            .map(|m| (m.storage, m.loss))
            .unzip();
        let numerics = |e: crate::numerics::NumericsError| FrictionError::Numerics(e.to_string());
        Ok(Self {
            modulus: UniformHermitePair::smooth(u0, h, storage, loss).map_err(numerics)?,
            ln_range: (u0, u1),
        })
    }

    /// `(E', E'')` at `ln ω` (`model` outside the table).
    #[inline]
    pub fn at_ln_omega(&self, ln_omega: f64, model: &dyn ModulusModel) -> (f64, f64) {
        if ln_omega >= self.ln_range.0 && ln_omega <= self.ln_range.1 {
            self.modulus.eval_inside(ln_omega)
        } else {
            let m = model.modulus(ln_omega.exp());
            (m.storage, m.loss)
        }
    }
}

/// Density of the angular rule of [`DirectionalIntegrals`]: Gauss-Legendre with 8 points per
/// panel in `ln s`, `s = π/2 − |φ|`, from `s_min` to `π/2` at `points_per_decade`, plus the
/// strip `[0, s_min]` by its midpoint (the rule of [`AngularQuadrature::new`], applied on each
/// side of the sliding direction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngularRule {
    /// Points per decade of `s`.
    pub points_per_decade: f64,
    /// Smallest resolved `s`.
    pub s_min: f64,
}

impl Default for AngularRule {
    /// The density of [`AngularQuadrature::default`].
    fn default() -> Self {
        Self {
            points_per_decade: 16.0,
            s_min: 1e-12,
        }
    }
}

impl AngularRule {
    /// `(s, w)` nodes for `∫₀^{π/2} f ds`, with panel edges also at `extra` (in `(s_min, π/2)`)
    /// and no panel wider than `max_width` in `s`.
    fn nodes(&self, extra: &[f64], max_width: f64) -> Vec<(f64, f64)> {
        let decades = (FRAC_PI_2 / self.s_min).log10();
        let panels = (decades * self.points_per_decade / 8.0).ceil().max(1.0) as usize;
        let mut edges: Vec<f64> = (0..=panels)
            .map(|k| self.s_min * (FRAC_PI_2 / self.s_min).powf(k as f64 / panels as f64))
            .collect();
        edges.extend(extra.iter().filter(|&&e| e > self.s_min && e < FRAC_PI_2));
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        let mut split = Vec::with_capacity(edges.len());
        for w in edges.windows(2) {
            let n = ((w[1] - w[0]) / max_width).ceil().max(1.0) as usize;
            split.extend((0..n).map(|k| w[0] + (w[1] - w[0]) * k as f64 / n as f64));
        }
        split.push(FRAC_PI_2);
        let edges = split;
        let grid = GaussLegendre::new(8).log_grid_on(&edges);
        std::iter::once((0.5 * self.s_min, self.s_min))
            .chain(grid.points.into_iter().zip(grid.weights))
            .collect()
    }
}

/// The angular integrals `B_loss`, `B_mod` of one sliding direction at the nodes of a
/// wavevector grid.
///
/// With `φ` measured from the sliding direction θ, `C(q, φ + π) = C(q, φ)` and
/// `E(−ω) = conj E(ω)` fold the circle onto `φ ∈ [−π/2, π/2]`:
/// `B = 2 ∫_{−π/2}^{π/2} dφ C(q, θ + φ) f(cos φ)`. Each half is integrated in
/// `s = π/2 − |φ|` by the log-clustered rule of [`AngularRule`], which resolves the loss peak
/// at `cos φ → 0`, with panels no wider than half the spectrum's
/// [`AnisotropicPsd::angular_resolution`] (a stretched spectrum is peaked across its ridges);
/// where the spectrum has a jump or kink in direction at this `q`
/// ([`AnisotropicPsd::angular_breakpoints`], e.g. where a cut-off crosses the circle), that
/// angle becomes a panel edge, so the rule never straddles a discontinuity. The nodes and
/// weights `W_ij = 2 w_j C(q_i, θ ± φ_j)` of every grid node are computed once, when the
/// model is prepared: they depend on the surface and the direction but not on speed or
/// temperature. Nodes with `W = 0` are dropped; without breakpoints the two halves share
/// their nodes (and their modulus lookups, `cos(−φ) = cos φ`).
#[derive(Debug, Clone)]
pub struct DirectionalIntegrals {
    /// The tabulated modulus, or `None` to evaluate the compound's model directly (the
    /// reference path).
    table: Option<ModulusTable>,
    /// `(cos φ, ln cos φ, W)` of all grid nodes, concatenated.
    nodes: Vec<(f64, f64, f64)>,
    /// Start of grid node `i`'s nodes in `nodes` (`len + 1` entries).
    offsets: Vec<usize>,
}

impl DirectionalIntegrals {
    /// Prepares the integrals on `wavevectors` (rad/m) for sliding at angle `direction`
    /// (rad, from the surface's x axis), with the modulus tabulated (`tabulate`) or evaluated
    /// directly.
    pub fn new(
        rule: AngularRule,
        psd: &dyn AnisotropicPsd,
        direction: f64,
        wavevectors: &[f64],
        model: &dyn ModulusModel,
        tabulate: bool,
    ) -> Result<Self, FrictionError> {
        if !direction.is_finite() {
            return Err(FrictionError::BadParameter {
                name: "direction".into(),
                value: direction,
                reason: "must be a finite angle".into(),
            });
        }
        // panels no wider than half the narrowest angular feature of the spectrum
        let max_width = 0.5 * psd.angular_resolution().clamp(1e-4, FRAC_PI_2);
        let shared = rule.nodes(&[], max_width);
        let mut nodes = Vec::new();
        let mut offsets = vec![0];
        for &q in wavevectors {
            // breakpoints as s = π/2 − |φ| on each side of the sliding direction
            let (mut ahead, mut behind) = (Vec::new(), Vec::new());
            for b in psd.angular_breakpoints(q) {
                let phi = (b - direction).rem_euclid(PI); // in [0, π)
                let phi = if phi > FRAC_PI_2 { phi - PI } else { phi };
                if phi >= 0.0 {
                    ahead.push(FRAC_PI_2 - phi);
                } else {
                    behind.push(FRAC_PI_2 + phi);
                }
            }
            let mut push = |s: f64, weight: f64| -> Result<(), FrictionError> {
                if !(weight.is_finite() && weight >= 0.0) {
                    return Err(FrictionError::BadParameter {
                        name: "psd".into(),
                        value: weight,
                        reason: format!(
                            "the anisotropic spectrum must be finite and non-negative (q = {q:e} rad/m)"
                        ),
                    });
                }
                if weight > 0.0 {
                    let c = s.sin();
                    nodes.push((c, c.ln(), weight));
                }
                Ok(())
            };
            let c_at = |s: f64, side: f64| psd.psd(q, direction + side * (FRAC_PI_2 - s));
            if ahead.is_empty() && behind.is_empty() {
                for &(s, w) in &shared {
                    push(s, 2.0 * w * (c_at(s, 1.0) + c_at(s, -1.0)))?;
                }
            } else {
                for (side, extra) in [(1.0, &ahead), (-1.0, &behind)] {
                    for (s, w) in rule.nodes(extra, max_width) {
                        push(s, 2.0 * w * c_at(s, side))?;
                    }
                }
            }
            offsets.push(nodes.len());
        }
        Ok(Self {
            table: if tabulate {
                Some(ModulusTable::new(model)?)
            } else {
                None
            },
            nodes,
            offsets,
        })
    }

    /// `(B_loss, B_mod)` at grid node `i` for `ln ω = ln(q_i v a_T)`, at the reference
    /// temperature (the caller applies the vertical shift `b_T`, `b_T²`). Not inlined: a
    /// loop over the node's angular rule, whose call costs nothing beside it, and which would
    /// otherwise swell the isotropic march it shares a closure with.
    #[inline(never)]
    pub fn at(&self, i: usize, ln_omega: f64, model: &dyn ModulusModel) -> (f64, f64) {
        let (mut loss, mut squared) = (0.0, 0.0);
        for &(c, ln_c, weight) in &self.nodes[self.offsets[i]..self.offsets[i + 1]] {
            let (e1, e2) = match &self.table {
                Some(table) => table.at_ln_omega(ln_omega + ln_c, model),
                None => {
                    let e = model.modulus((ln_omega + ln_c).exp());
                    (e.storage, e.loss)
                }
            };
            loss += weight * c * e2;
            squared += weight * (e1 * e1 + e2 * e2);
        }
        (loss, squared)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::persson::tables::{AngularTables, TableOptions};
    use crate::material::builtin;
    use crate::surface::anisotropic::StretchedPsd;
    use crate::surface::{IsotropicPsd, SelfAffinePsd};
    use std::sync::Arc;

    #[test]
    fn isotropic_limit_is_c_times_the_isotropic_integrals() {
        let tread = builtin::compound("sbr_tread").unwrap();
        let model = tread.modulus_model();
        let base: Arc<dyn IsotropicPsd> =
            Arc::new(SelfAffinePsd::with_rms_height(1e-4, None, 1e3, 1e7, 0.8).unwrap());
        let flat = StretchedPsd::new(base.clone(), 1.0).unwrap();
        let rule = AngularRule::default();
        let tables = AngularTables::new(model, TableOptions::default()).unwrap();
        let cases = [(2e3, 1e-6), (1e5, 1e-2), (3e6, 10.0)];
        let q: Vec<f64> = cases.iter().map(|c| c.0).collect();
        for tabulate in [true, false] {
            let directional =
                DirectionalIntegrals::new(rule, &flat, 0.3, &q, model, tabulate).unwrap();
            for (i, (q, v)) in cases.into_iter().enumerate() {
                let ln_omega = (q * v).ln();
                let (bl, bm) = directional.at(i, ln_omega, model);
                let (al, am) = tables.at_ln_omega(ln_omega, model).unwrap();
                let c = base.psd(q);
                assert!(
                    (bl / (c * al) - 1.0).abs() < 1e-5,
                    "loss at q = {q}: {bl} vs {}",
                    c * al
                );
                assert!((bm / (c * am) - 1.0).abs() < 1e-5, "|E|² at q = {q}");
            }
        }
    }

    #[test]
    fn integrals_resolve_cut_offs_that_cross_the_circle() {
        // At ω → 0 the modulus is E(0) at every node, so B_mod = E(0)² ∫₀^{2π} C(q, φ) dφ =
        // 2π E(0)² C̄(q), with C̄ by the spectrum's own (independent) Gauss-Legendre mean.
        // At these q the stretched spectrum's cut-offs cross the circle (C jumps to 0 in
        // some directions), which a rule without panel edges there gets wrong at ~1e-3.
        let tread = builtin::compound("sbr_tread").unwrap();
        let model = tread.modulus_model();
        let base: Arc<dyn IsotropicPsd> =
            Arc::new(SelfAffinePsd::with_rms_height(1e-4, None, 1e3, 1e6, 0.8).unwrap());
        let ridges = StretchedPsd::new(base, 9.0).unwrap();
        let e0 = model.modulus(1e-30).storage;
        let qs = [5e2, 1e3, 2e3, 4e5, 1e6, 2.5e6];
        for theta in [0.0, 0.3, 2.0] {
            let integrals =
                DirectionalIntegrals::new(AngularRule::default(), &ridges, theta, &qs, model, true)
                    .unwrap();
            for (i, &q) in qs.iter().enumerate() {
                assert!(!ridges.angular_breakpoints(q).is_empty(), "q = {q}");
                let (_, bm) = integrals.at(i, 1e-30f64.ln(), model);
                let expected = 2.0 * std::f64::consts::PI * e0 * e0 * ridges.angular_mean(q);
                assert!(
                    (bm / expected - 1.0).abs() < 1e-7,
                    "θ = {theta}, q = {q}: {bm} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn sliding_across_the_ridges_excites_more_than_along_them() {
        // γ = 10: ridges along x. Sliding along x (θ = 0) sees the long correlation length,
        // sliding along y (θ = π/2) the short one: at the same q, the second has more
        // roughness power in the sliding direction, hence more loss (cos φ weights the
        // direction of sliding).
        let tread = builtin::compound("sbr_tread").unwrap();
        let model = tread.modulus_model();
        let base: Arc<dyn IsotropicPsd> =
            Arc::new(SelfAffinePsd::with_rms_height(1e-6, None, 1e5, 1e8, 0.8).unwrap());
        let ridges = StretchedPsd::new(base, 10.0).unwrap();
        let rule = AngularRule::default();
        let q = 1e6;
        let ln_omega = (q * 1e-2f64).ln();
        let loss = |theta: f64| {
            DirectionalIntegrals::new(rule, &ridges, theta, &[q], model, true)
                .unwrap()
                .at(0, ln_omega, model)
                .0
        };
        let (along, across) = (loss(0.0), loss(FRAC_PI_2));
        assert!(across > along, "{across} vs {along}");
    }
}
