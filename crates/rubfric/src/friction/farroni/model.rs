//! The prepared Farroni-Russo-Timpone model and one evaluation in the order of the seed
//! (see the module documentation of `friction::farroni` for the equations and readings).

use super::field::{
    cached_table, full_contact_grid, gamma_full_contact, harmonic_square_sum, plane_depth_integral,
    plane_depth_integral_with, FieldSetup, GammaTable, LateralMean, PressureHarmonics,
    MAX_HARMONICS, RHO_MIN, TAIL,
};
use super::reference::{grid_friction, GridPoint, VolumeGrid};
use crate::contact::westergaard::{WavyContact, WavySurface};
use crate::friction::{
    Conditions, Contribution, Diagnostic, FrictionError, FrictionModel, FrictionResult,
};
use crate::material::{Compound, ModulusAtTemperature};
use crate::numerics::interpolation::UniformHermite;
use crate::numerics::quadrature::QuadratureGrid;
use std::f64::consts::PI;
use std::sync::Arc;

/// At which frequency each harmonic takes the modulus.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModulusRule {
    /// Harmonic `n` at `n ω` (a linear solid; default).
    Harmonic,
    /// Every harmonic at the fundamental `ω = 2π v/λ` (the seed's single frequency of Eq. 2).
    Fundamental,
}

/// How the energy balance is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Evaluation {
    /// Depth integrals tabulated against the contact size, harmonics summed (fast path).
    Fast,
    /// The seed's discretised volume ([`super::reference`]), with this grid.
    Grid(VolumeGrid),
}

/// The real-area rule (the seed gives only the half-length `N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AreaRule {
    /// `(2N/λ)²`: the support of the model's own surface pressure `p(x) SF_y(y, 0)`, a
    /// square `|x|, |y| ≤ N` (default).
    Square,
    /// `πN²/λ²`: a round patch of radius `N` (at most `π/4`).
    Disc,
}

/// Options of the model (defaults: [`Default`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FarroniOptions {
    /// Tread thickness `t`, m: the depth of the elementary volume (default 8 mm; the seed
    /// prints none).
    pub tread_thickness: f64,
    /// Kuznetsov's friction coefficient `K` of the x-z plane (default 0, the wet tests of
    /// the seed's §V).
    pub kuznetsov_k: f64,
    /// Modulus per harmonic (default [`ModulusRule::Harmonic`]).
    pub modulus: ModulusRule,
    /// Uniform lateral stress of the plane fields (default [`LateralMean::Confined`]).
    pub lateral_mean: LateralMean,
    /// Fast path or the seed's grid (default fast).
    pub evaluation: Evaluation,
    /// Real-area rule (default [`AreaRule::Square`]).
    pub area: AreaRule,
}

impl Default for FarroniOptions {
    fn default() -> Self {
        Self {
            tread_thickness: 8e-3,
            kuznetsov_k: 0.0,
            modulus: ModulusRule::Harmonic,
            lateral_mean: LateralMean::Confined,
            evaluation: Evaluation::Fast,
            area: AreaRule::Square,
        }
    }
}

/// How the fast path sums the harmonic series `Σ_n w_n π_n²` of `μ` and `μ_plane`, whose
/// weights `w_n = n g_n γ_n` and `g_n G_n` vary smoothly with `n` while `π_n²` oscillates
/// (a narrow strip's spectrum, with zeros spaced by about `λ/(2N)` harmonics).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HarmonicSum {
    /// Every harmonic with its own weights: the reference of [`HarmonicSum::Blocked`].
    Every,
    /// Product integration (default): the weights evaluated at nodes `n_j`, every harmonic
    /// up to [`BLOCK_DIVISOR`] and then spaced by `⌊n_j/BLOCK_DIVISOR⌋`; over the block
    /// `n_j < n ≤ n_{j+1}` they are the quadratic in `n` through the nodes `n_{j−1}`, `n_j`,
    /// `n_{j+1}`, and `π_n²` enters exactly, through the block sums `Σ (n − n_j)^k π_n²`,
    /// `k = 0, 1, 2`. The last node is the last harmonic kept, so the tail term is that of
    /// [`HarmonicSum::Every`].
    Blocked,
}

/// Node spacing of [`HarmonicSum::Blocked`]: `n_{j+1} = n_j + max(1, ⌊n_j/BLOCK_DIVISOR⌋)`,
/// relative spacing `1/BLOCK_DIVISOR` in `n` beyond `n = BLOCK_DIVISOR`.
pub const BLOCK_DIVISOR: usize = 8;

/// The node after `n` (capped at [`MAX_HARMONICS`]).
#[inline]
fn next_node(n: usize) -> usize {
    (n + (n / BLOCK_DIVISOR).max(1)).min(MAX_HARMONICS)
}

/// Range of `log₁₀` of the reduced angular frequency of the loss-compliance table.
const LOG_OMEGA_RANGE: (f64, f64) = (-40.0, 40.0);
/// Nodes per decade of the loss-compliance table.
const LOG_OMEGA_PER_DECADE: f64 = 20.0;

/// The diagnostics, in result order.
pub const DIAGNOSTICS: &[&str] = &[
    "contact_half_length_m",
    "contact_fraction",
    "full_contact_pressure_pa",
    "excitation_frequency_hz",
    "apex_radius_m",
    "mu_plane",
    "harmonics",
    "log10_shift",
];

/// The state of one point (for diagnostics and tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointState {
    /// The Westergaard contact at the point's modulus (Eq. 9).
    pub contact: WavyContact,
    /// `μ_hys` of the 3-D volume.
    pub mu: f64,
    /// `μ` of the plane x-z field alone.
    pub mu_plane: f64,
    /// Harmonics summed (before the tail term).
    pub harmonics: usize,
    /// `ω = 2π v/λ`, rad/s.
    pub omega: f64,
}

/// The model prepared for one compound on one macro-texture.
#[derive(Debug, Clone)]
pub struct FarroniModel {
    compound: Compound,
    options: FarroniOptions,
    wavelength: f64,
    amplitude: f64,
    setup: FieldSetup,
    depth: QuadratureGrid,
    table: Option<Arc<GammaTable>>,
    /// `(E''/|E|²)(ω)` at the reference temperature against `log₁₀ ω`, 1/Pa.
    loss_compliance: UniformHermite,
    /// `log₁₀ n`, `n = 1..=MAX_HARMONICS`.
    log10_harmonic: Vec<f64>,
    /// The Legendre recurrence at step `m = 1..=MAX_HARMONICS`:
    /// `[1/(2m + 1), (2m + 3)/(m + 2), (m + 1)/(m + 2)]`, for `D_m = (L_{m−1} − L_{m+1})/(2m + 1)`
    /// and `L_{m+2} = ((2m + 3) c L_{m+1} − (m + 1) L_m)/(m + 2)`.
    legendre_steps: Vec<[f64; 3]>,
}

fn bad(name: &str, value: f64, reason: impl Into<String>) -> FrictionError {
    FrictionError::BadParameter {
        name: name.into(),
        value,
        reason: reason.into(),
    }
}

impl FarroniModel {
    /// Prepares the model for `compound` on the sinusoid of wavelength `wavelength` and
    /// amplitude `amplitude` (m), tabulating the depth integrals on the fast path.
    pub fn new(
        compound: Compound,
        wavelength: f64,
        amplitude: f64,
        options: FarroniOptions,
    ) -> Result<Self, FrictionError> {
        for (name, v) in [
            ("wavelength", wavelength),
            ("amplitude", amplitude),
            ("tread_thickness", options.tread_thickness),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(bad(name, v, "must be positive and finite"));
            }
        }
        if !(amplitude < wavelength) {
            return Err(bad(
                "amplitude",
                amplitude,
                format!("must be smaller than the wavelength {wavelength:e} m"),
            ));
        }
        if !(options.kuznetsov_k >= 0.0 && options.kuznetsov_k.is_finite()) {
            return Err(bad(
                "kuznetsov_k",
                options.kuznetsov_k,
                "must be non-negative",
            ));
        }
        if let Evaluation::Grid(g) = options.evaluation {
            if g.nx < 8 || g.ny < 8 {
                return Err(bad("grid", g.nx.min(g.ny) as f64, "needs at least 8 nodes"));
            }
        }
        let k = 2.0 * PI / wavelength;
        let setup = FieldSetup {
            friction: options.kuznetsov_k,
            depth: k * options.tread_thickness,
            lateral: options.lateral_mean,
        };
        let table = match options.evaluation {
            Evaluation::Fast => Some(cached_table(&setup).map_err(FrictionError::Numerics)?),
            Evaluation::Grid(_) => None,
        };
        let model = compound.modulus_model();
        let (lo, hi) = LOG_OMEGA_RANGE;
        let count = ((hi - lo) * LOG_OMEGA_PER_DECADE) as usize + 1;
        let step = 1.0 / LOG_OMEGA_PER_DECADE;
        let values: Vec<f64> = (0..count)
            .map(|i| {
                let e = model.modulus(10f64.powf(lo + step * i as f64));
                e.loss / e.norm_sqr()
            })
            .collect();
        let loss_compliance = UniformHermite::smooth(lo, step, values)
            .map_err(|e| FrictionError::Numerics(format!("loss-compliance table: {e}")))?;
        Ok(Self {
            compound,
            options,
            wavelength,
            amplitude,
            setup,
            depth: full_contact_grid(setup.depth),
            table,
            loss_compliance,
            log10_harmonic: (1..=MAX_HARMONICS).map(|n| (n as f64).log10()).collect(),
            legendre_steps: (1..=MAX_HARMONICS)
                .map(|m| {
                    let m = m as f64;
                    [
                        1.0 / (2.0 * m + 1.0),
                        (2.0 * m + 3.0) / (m + 2.0),
                        (m + 1.0) / (m + 2.0),
                    ]
                })
                .collect(),
        })
    }

    /// Wavelength `λ`, m.
    pub fn wavelength(&self) -> f64 {
        self.wavelength
    }

    /// Amplitude `A` (the seed's `Ra`), m.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// Apex radius `R = λ²/(4π² Ra)` (Eq. 8), m.
    pub fn apex_radius(&self) -> f64 {
        self.wavelength * self.wavelength / (4.0 * PI * PI * self.amplitude)
    }

    /// The options.
    pub fn options(&self) -> &FarroniOptions {
        &self.options
    }

    /// The contact of Eq. 9 at the modulus `|E|` (Westergaard, `E_c = |E|/(1 − ν²)`).
    pub fn contact(&self, modulus: f64, pressure: f64) -> Result<WavyContact, FrictionError> {
        let nu = self.compound.poisson_ratio();
        WavySurface::new(modulus / (1.0 - nu * nu), self.wavelength, self.amplitude)
            .and_then(|s| s.contact(pressure))
            .map_err(|e| FrictionError::Numerics(e.to_string()))
    }

    /// `(E''/|E|²)(ω)` at the temperature of `mt`: the table inside its range, else the
    /// compound itself.
    fn loss_compliance(&self, omega: f64, mt: &ModulusAtTemperature<'_>) -> f64 {
        self.loss_compliance_at(omega, (omega * mt.shift_factor()).log10(), mt)
    }

    /// [`Self::loss_compliance`] with `log₁₀(a_T ω)` given.
    #[inline]
    fn loss_compliance_at(
        &self,
        omega: f64,
        log_reduced: f64,
        mt: &ModulusAtTemperature<'_>,
    ) -> f64 {
        let (lo, hi) = LOG_OMEGA_RANGE;
        if log_reduced >= lo && log_reduced <= hi {
            self.loss_compliance.eval(log_reduced) / mt.vertical_factor()
        } else {
            let e = mt.modulus(omega);
            e.loss / e.norm_sqr()
        }
    }

    /// The point's state: contact, 3-D and plane friction.
    pub fn state(&self, c: &Conditions) -> Result<PointState, FrictionError> {
        self.state_summed(c, HarmonicSum::Blocked)
    }

    /// [`Self::state`] with the fast path's harmonic series summed as `sum` (the grid
    /// evaluation has no such series and ignores it).
    pub fn state_summed(
        &self,
        c: &Conditions,
        sum: HarmonicSum,
    ) -> Result<PointState, FrictionError> {
        c.validate()?;
        let mt = self.compound.at_temperature(c.temperature)?;
        let omega = 2.0 * PI * c.velocity / self.wavelength; // Eq. 2 with f = v/λ
        let e = mt.modulus(omega);
        let contact = self.contact(e.magnitude(), c.pressure)?;
        let rho = contact.half_width / self.wavelength;
        if rho < RHO_MIN {
            return Err(FrictionError::OutOfRange(format!(
                "contact half-length N/lambda = {rho:.2e} below {RHO_MIN} (the rubber is too \
                 stiff or the load too light for the periodic indenter: |E| = {:.3e} Pa, \
                 p/p* = {:.2e})",
                e.magnitude(),
                c.pressure / contact.full_contact_pressure
            )));
        }
        let (mu, mu_plane, harmonics) = match self.options.evaluation {
            Evaluation::Fast => self.fast_sums(&contact, omega, &mt, sum)?,
            Evaluation::Grid(grid) => {
                let modulus = |n: usize| match self.options.modulus {
                    ModulusRule::Harmonic => mt.modulus(n as f64 * omega),
                    ModulusRule::Fundamental => e,
                };
                let r = grid_friction(&GridPoint {
                    contact,
                    friction: self.options.kuznetsov_k,
                    lateral: self.options.lateral_mean,
                    thickness: self.options.tread_thickness,
                    velocity: c.velocity,
                    modulus: &modulus,
                    grid,
                })?;
                (r.mu, r.mu_plane, grid.nx / 2 - 1)
            }
        };
        if !(mu.is_finite() && mu_plane.is_finite()) {
            return Err(FrictionError::Numerics(format!(
                "friction {mu} (plane {mu_plane}) is not finite"
            )));
        }
        Ok(PointState {
            contact,
            mu,
            mu_plane,
            harmonics,
            omega,
        })
    }

    /// `μ = (p*²/2p) Σ n g_n π_n² γ_n` and `μ_plane = (p*²/2p) Σ g_n π_n² G(n k t)`, with the
    /// tail of the harmonic series added at the last harmonic kept; the series summed as
    /// `sum` says.
    fn fast_sums(
        &self,
        contact: &WavyContact,
        omega: f64,
        mt: &ModulusAtTemperature<'_>,
        sum: HarmonicSum,
    ) -> Result<(f64, f64, usize), FrictionError> {
        let p_star = contact.full_contact_pressure;
        let ratio = contact.mean_pressure / p_star;
        let kt = self.setup.depth;
        let friction = self.setup.friction;
        let log_reduced = (omega * mt.shift_factor()).log10();
        let g_fundamental = self.loss_compliance_at(omega, log_reduced, mt);
        let g = |n: usize| match self.options.modulus {
            ModulusRule::Harmonic if n > 1 => self.loss_compliance_at(
                n as f64 * omega,
                log_reduced + self.log10_harmonic[n - 1],
                mt,
            ),
            _ => g_fundamental,
        };
        let prefactor = p_star * p_star / (2.0 * contact.mean_pressure);
        if ratio >= 1.0 {
            // full contact: one harmonic, π_1 = 1
            let gamma = gamma_full_contact(&self.depth, ratio, &self.setup);
            let plane = plane_depth_integral(kt, friction);
            return Ok((
                prefactor * g_fundamental * gamma,
                prefactor * g_fundamental * plane,
                1,
            ));
        }
        let table = self
            .table
            .as_ref()
            .ok_or_else(|| FrictionError::Numerics("the fast path has no depth table".into()))?;
        let ln_alpha = ratio.sqrt().asin().ln();
        // one cell for every harmonic; a contact size a rounding outside the table (at
        // N/λ = RHO_MIN or P → 1) takes each harmonic's own interpolant, which holds its end
        let row = table.row(ln_alpha);
        let gamma_of = |n: usize| match &row {
            Some(row) => row.gamma(n),
            None => table.gamma(n, ln_alpha),
        };
        let total = harmonic_square_sum(ratio);
        let (mut volume, mut plane, squares, last) = match sum {
            HarmonicSum::Every => {
                let (mut volume, mut plane, mut squares) = (0.0, 0.0, 0.0);
                let mut last = (1, 0.0, 0.0, 0.0); // (n, g_n, γ_n, G_n)
                let step = (-2.0 * kt).exp();
                let mut decay = 1.0; // e^{−2nkt}
                for (k, pi_n) in PressureHarmonics::new(ratio)
                    .take(MAX_HARMONICS)
                    .enumerate()
                {
                    let n = k + 1;
                    let g_n = g(n);
                    let gamma = gamma_of(n);
                    decay *= step;
                    let plane_n = plane_depth_integral_with(n as f64 * kt, decay, friction);
                    let w = pi_n * pi_n;
                    volume += n as f64 * g_n * w * gamma;
                    plane += g_n * w * plane_n;
                    squares += w;
                    last = (n, g_n, gamma, plane_n);
                    if total - squares <= TAIL * total {
                        break;
                    }
                }
                (volume, plane, squares, last)
            }
            HarmonicSum::Blocked => {
                // the smooth weights n g_n γ_n and g_n G_n at the nodes
                let node = |n: usize, decay: f64| {
                    let (g_n, gamma) = (g(n), gamma_of(n));
                    let plane_n = plane_depth_integral_with(n as f64 * kt, decay, friction);
                    (n, g_n, gamma, plane_n)
                };
                let step = (-2.0 * kt).exp();
                let mut decay = 1.0; // e^{−2nkt}
                                     // the Legendre recurrence of `PressureHarmonics` with its coefficients
                                     // tabulated (no division in the loop): L_{m−1}, L_m, L_{m+1} and D_{m−1}
                let c = 1.0 - 2.0 * ratio;
                let mut legendre = [1.0, c, 0.5 * (3.0 * c * c - 1.0)];
                let mut d_prev = 1.0 - c;
                let tail_limit = TAIL * total;
                let (mut volume, mut plane, mut squares) = (0.0, 0.0, 0.0);
                // the weights (n g_n γ_n, g_n G_n) at the two nodes before the block, a − h₀
                // and a (none before n = 1: a unit block takes only its right node, whatever
                // the others hold)
                let mut before = (0.0, 0.0);
                let mut left = (0.0, 0.0);
                let (mut a, mut h0) = (0, 1.0);
                loop {
                    let b = next_node(a);
                    // Σ x^k π_n², k = 0, 1, 2, over the block (a, n], x = n − a
                    let (mut s0, mut s1, mut s2, mut x) = (0.0, 0.0, 0.0, 0.0);
                    let mut n = a;
                    let mut converged = false;
                    while n < b {
                        n += 1;
                        x += 1.0;
                        let [inv_odd, rise, fall] = self.legendre_steps[n - 1];
                        let [l_prev, l_cur, l_next] = legendre;
                        let d = (l_prev - l_next) * inv_odd;
                        let pi_n = 0.5 * (d + d_prev);
                        d_prev = d;
                        legendre = [l_cur, l_next, rise * c * l_next - fall * l_cur];
                        let w = pi_n * pi_n;
                        s0 += w;
                        s1 += x * w;
                        s2 += x * x * w;
                        squares += w;
                        decay *= step;
                        if total - squares <= tail_limit {
                            converged = true;
                            break;
                        }
                    }
                    let right = node(n, decay);
                    let (_, g_n, gamma, plane_n) = right;
                    let weights = (n as f64 * g_n * gamma, g_n * plane_n);
                    // the block's sum with the weights quadratic in x through the nodes
                    // x = −h₀, 0, h: Σ L_j(x) π_n² for the Lagrange basis L_j of each node
                    let h = x;
                    let c_right = (s2 + h0 * s1) / ((h + h0) * h);
                    let c_left = (h0 * h * s0 - s2 - (h0 - h) * s1) / (h0 * h);
                    let c_before = (s2 - h * s1) / (h0 * (h0 + h));
                    volume += c_before * before.0 + c_left * left.0 + c_right * weights.0;
                    plane += c_before * before.1 + c_left * left.1 + c_right * weights.1;
                    if converged || n >= MAX_HARMONICS {
                        break (volume, plane, squares, right);
                    }
                    before = left;
                    left = weights;
                    h0 = h;
                    a = n;
                }
            }
        };
        // The tail Σ_{n>n_h} π_n², known from Parseval, with the last harmonic's depth
        // weights (n γ_n and G_n tend to constants as n grows) and the loss compliance at
        // n_t = e^{1/2} n_h: far harmonics fall as π_n² ∝ n⁻³ (the tail of the square sum
        // falls as n_h⁻²), whose mean of ln(n/n_h) over n > n_h is 1/2.
        let rest = (total - squares).max(0.0);
        let (n, g_n, gamma, plane_n) = last;
        let g_tail = if rest > 0.0 && self.options.modulus == ModulusRule::Harmonic {
            self.loss_compliance(std::f64::consts::E.sqrt() * n as f64 * omega, mt)
        } else {
            g_n
        };
        volume += rest * n as f64 * g_tail * gamma;
        plane += rest * g_tail * plane_n;
        Ok((prefactor * volume, prefactor * plane, n))
    }
}

impl FrictionModel for FarroniModel {
    fn name(&self) -> &'static str {
        "farroni"
    }

    fn contribution_names(&self) -> Vec<&'static str> {
        vec!["hysteresis"]
    }

    fn diagnostic_names(&self) -> Vec<&'static str> {
        DIAGNOSTICS.to_vec()
    }

    fn evaluate(&self, c: &Conditions) -> Result<FrictionResult, FrictionError> {
        let s = self.state(c)?;
        let fraction = s.contact.contact_fraction;
        let area_ratio = match self.options.area {
            AreaRule::Square => fraction * fraction,
            AreaRule::Disc => 0.25 * PI * fraction * fraction,
        };
        let log10_shift = self.compound.log10_shift_factor(c.temperature)?;
        let values = [
            s.contact.half_width,
            fraction,
            s.contact.full_contact_pressure,
            c.velocity / self.wavelength,
            self.apex_radius(),
            s.mu_plane,
            s.harmonics as f64,
            log10_shift,
        ];
        Ok(FrictionResult {
            mu: s.mu,
            contributions: vec![Contribution {
                name: "hysteresis",
                value: s.mu,
            }],
            area_ratio: Some(area_ratio),
            diagnostics: DIAGNOSTICS
                .iter()
                .zip(values)
                .map(|(name, value)| Diagnostic { name, value })
                .collect(),
        })
    }
}
