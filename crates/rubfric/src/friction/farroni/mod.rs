//! The Farroni-Russo-Timpone model of hysteretic friction: a rubber block sliding on a
//! rigid periodic row of sinusoidal asperities, the plane stress fields of Kuznetsov's
//! periodic indenter extended to three dimensions by scaling functions, and the friction
//! from the energy dissipated in the tread volume. Seed 000: F. Farroni, R. Russo,
//! F. Timpone, "Theoretical and experimental estimation of the hysteretic component of
//! friction for a visco-elastic material sliding on a rigid rough surface", IREMOS 6(3),
//! 1023-1030 (2013), Eqs. 1-13, Figs. 1-17.
//!
//! # The model in the order of computation
//!
//! Symbols: macro-texture `h(x) = Ra cos(kx)`, `k = 2π/λ`; mean pressure `p` on the nominal
//! area `A₀ = λ²` (Eq. 5); tread thickness `t`; Kuznetsov's friction coefficient `K`;
//! tension positive, `z ≥ 0` into the rubber. Internally `ζ = kz` and stresses in `p*`.
//!
//! 1. **Excitation frequency and modulus** (Eqs. 1, 2). `f = v/λ`, `ω = 2πf`; the modulus at
//!    `(ω, T)` is the compound's own, through its shift (`E(ω, T) = b_T E(a_T ω, T_ref)`):
//!    the seed's simplified rule "a decade of frequency is ΔT ≈ 8 K of temperature, higher
//!    frequency ≙ colder rubber" is the shift `per_decade` (`material::KelvinPerDecade`),
//!    WLF the shift `wlf`.
//! 2. **Apex radius and contact half-length** (Eqs. 8, 9). `R = λ²/(4π² Ra)`; with
//!    `E_c = |E(ω)|/(1 − ν²)` the full-contact pressure is `p* = π E_c Ra/λ` and
//!    `sin²(πN/λ) = 4π(1 − ν²) p R/(λ|E|) = p/p*` (`N = λ/2` for `p ≥ p*`): Westergaard's
//!    solution, [`crate::contact::westergaard::WavySurface`].
//! 3. **Plane fields** (Kuznetsov, x-z plane with `K`, y-z plane with `K = 0`). The
//!    Westergaard pressure `p(x) = p + Σ_n P_n cos(nkx)` with the traction `K p(x)` (for an
//!    incompressible body a tangential traction does not move the surface normally, so the
//!    pressure is Westergaard's for any `K`). The harmonics are
//!    `P_n = (p*/2)(D_n + D_{n−1})`, `D_0 = 1 − c`, `D_m = (L_{m−1}(c) − L_{m+1}(c))/(2m + 1)`,
//!    `c = cos(2πN/λ) = 1 − 2P`, `P = p/p*`, with `L_m` the Legendre polynomials. (Derived
//!    here: with `ψ = kx`, `p = √2 p* cos(ψ/2) √(cos ψ − c)`, and the Mehler-Dirichlet
//!    integral `∫_0^A cos((m + ½)ψ)/√(cos ψ − cos A) dψ = (π/√2) L_m(cos A)`, integrated over
//!    `A`, gives `∫_0^A cos((m + ½)ψ) √(cos ψ − cos A) dψ = (π/(2√2)) D_m`.) It reproduces
//!    `P_1 = p(2 − P)`, `P_2 = 2p(1 − P)²`, `P_3 = p(1 − P)²(2 − 5P)` and, in full contact,
//!    `P_1 = p*`, `P_n≥2 = 0`. Each harmonic loads the half-plane exactly (`u = nkz`):
//!    `σ_xx = −p̄_x − Σ P_n e^{−u}[(1−u) cos nkx + K(2−u) sin nkx]`,
//!    `σ_zz = −p − Σ P_n e^{−u}[(1+u) cos nkx + K u sin nkx]` (and `σ_xz`, dropped below);
//!    the y-z plane is the same with `K = 0`: `σ_yy^{yz}(y, z) = σ_xx(y, z; K = 0)`.
//!    `p̄_x` is the uniform lateral stress: `p` (`lateral_mean = "confined"`, default, the
//!    incompressible half-plane of [`crate::contact::westergaard::SlidingWavyField`]) or 0
//!    (`"free"`); the seed does not say.
//! 4. **Three-dimensional extension** (Eqs. 10, 11). Per depth `z`,
//!    `SF_y(y, z) = σ_yy^{yz}(y, z)/σ_yy^{yz}(y*, z)` with `y*` the maximum of `|σ_yy^{yz}|`,
//!    and `SF_x(x, z)` likewise from `σ_xx^{xz}`; then `σ_x = σ_xx^{xz}(x, z) SF_y`,
//!    `σ_z = σ_zz^{xz}(x, z) SF_y`, `σ_y = σ_yy^{yz}(y, z) SF_x` over `x, y ∈ [−λ/2, λ/2)`,
//!    `z ∈ [0, t]`; shear stresses are dropped (seed: an order of magnitude smaller).
//! 5. **Strain rate and energy balance** (Eqs. 3-7, 12, 13). Each component strains as
//!    `ε_j = σ_j/E`; the field moves with the indenter, so `d/dt = −v ∂/∂x` (Eq. 13) and the
//!    cycle of Eq. 4 is a period in x. A linear viscoelastic solid strains each harmonic with
//!    its own lag, and harmonic `n` of amplitude `|ĉ_n|` dissipates `(nω/2)|ĉ_n|² E''/|E|²`
//!    at `nω`. Eq. 7 (`μ p A₀ v = ∫_V ⟨σ_j dε_j/dt⟩ dV`) becomes
//!    `μ = (π/(p λ²)) Σ_n n (E''/|E|²)(nω) Σ_j ∫∫ |ĉ_{j,n}(y, z)|² dy dz`. The scaling
//!    functions separate the y integral: with `j(ζ) = (1/λ)∫ (σ_yy^{yz})² dy / p*²` and the
//!    maxima `m_x, m_y` (in `p*`),
//!    `μ = (p*²/2p) Σ_n n g_n π_n² γ_n`, `g_n = (E''/|E|²)(nω)`, `π_n = P_n/p*`,
//!    `γ_n = ∫_0^{kt} e^{−2nζ}[A_n j/m_y² + B_n j/m_x²] dζ`,
//!    `A_n = (1−u)² + K²(2−u)² + (1+u)² + K²u²`, `B_n = (1−u)² + K²(2−u)²`, `u = nζ`.
//!    The plane value (`SF ≡ 1`, `σ_x`, `σ_z` only) is
//!    `μ_plane = (p*²/2p) Σ g_n π_n² G(nkt)` with `G(U) = ∫_0^U e^{−2u} A(u) du` in closed
//!    form, `G(∞) = 3(1 + K²)/2`: `μ_plane = 3(1 + K²)/(4p) Σ P_n² E''(nω)/|E(nω)|²`.
//!
//! # Readings of garbled or open passages (the seed is the authority)
//!
//! * **Eq. 8** is printed as tokens; read `R = (λ/2π)²/Ra`, the crest curvature of
//!   `Ra cos(2πx/λ)` (GrETA's Eq. 4, same group): `Ra` is the amplitude of the sinusoid.
//! * **Eq. 9** is printed as tokens; read Westergaard's `sin²(πN/λ) = 4π(1 − ν²) pR/(λ|E|)`:
//!   it depends only on `p, R, E, λ, ν` as the text says, is Hertz's line contact
//!   `N² = 4pλR/(πE_c)` at small load and gives `N = λ/2` at `p = p*`.
//! * **Eq. 10** prints `max abs`; read `SF = σ/σ(y*)` with `y*` the position of the largest
//!   `|σ|` at that depth (a plain division by `max|σ|` flips compressive stresses; the
//!   dissipation needs only `SF²`, so the two agree there).
//! * **Eq. 11 companions** ("σz along y and σx along x"): `σ_z` is scaled by `SF_y`; the
//!   extension "along x" is read as `σ_y` scaled by `SF_x`, the only component not yet
//!   extended in x.
//! * **Eqs. 12-13**: the seed differentiates `ε = σ/E` numerically. With an in-phase strain
//!   `σ dε/dt = ∂_t(σ²)/(2E)` and the cycle integral vanishes: the printed scheme
//!   dissipates nothing. What the physics requires, and what is implemented, is the lag of
//!   a linear solid acting per harmonic (the phase `δ(nω)` of each harmonic); the time step
//!   criterion of Eq. 13 becomes the x resolution. The sign follows from the strain lagging
//!   behind the stress, and `μ ≥ 0` term by term.
//! * **Modulus**: the seed takes `E` at `f = v/λ`; the default `modulus = "harmonic"` takes
//!   harmonic `n` at `nω` (a linear solid), `"fundamental"` every harmonic at `ω` (the factor
//!   `n` of the time derivative stays). `p*` and `N` use `|E(ω)|` in both.
//! * **Mean lateral stress**: not stated; `"confined"` by default (see 3).
//! * **Eq. 5**: `A₀ = λ²` (nomenclature); the shear of the plane field is dropped as the
//!   seed says.
//! * **ν**: the plane fields and the closed forms are those of an incompressible body
//!   (ν = 0.5, rubber); `E_c` of Eq. 9 uses the compound's ν.
//! * **Real area**: the seed gives only `N`; `area_ratio = (2N/λ)²`, the square that carries
//!   the model's own surface pressure `p(x) SF_y(y, 0)` (option `area = "disc"`: `πN²/λ²`).
//!
//! # Range
//!
//! A contact half-length below `N/λ = 0.01` ([`field::RHO_MIN`]) is outside the model's
//! range (an `OutOfRange` status naming `N/λ` and `p/p*`): the narrow strip needs more than
//! [`field::MAX_HARMONICS`] harmonics for the tail rule below.
//!
//! # Paths
//!
//! `grid = "fast"` (default): `π_n` from the Legendre recurrence at each point; `γ_n`
//! tabulated once per setup (`K`, `kt`, lateral mean) on nodes uniform in `ln(πN/λ)`
//! ([`field::GammaTable`]): at each node the fields are synthesised at every depth by FFT
//! and their maxima refined, and the depth integrals run on Gauss-Legendre panels growing
//! by `2^{1/4}` from `ζ = 10⁻⁴` (narrow, because the normalising maximum jumps from the
//! crest to the trough at some depths, a kink in the integrand). Harmonics are summed while
//! the square sum left over, known from Parseval, exceeds `3·10⁻⁴` of the whole
//! ([`field::TAIL`]); that rest is added with the last harmonic's depth weights and the loss
//! compliance at `e^{1/2} n_h` (far harmonics fall as `π_n² ∝ n⁻³`). `E''/|E|²` is
//! tabulated against the reduced frequency. The weights `n g_n γ_n` and `g_n G_n` are smooth
//! in `n` while `π_n²` oscillates (a narrow strip's spectrum), so the series is summed by
//! product integration ([`HarmonicSum::Blocked`]): the weights at nodes (every harmonic up to
//! 8, then spaced by an eighth of `n`), quadratic in `n` between them, against the exact
//! block sums of `(n − n_j)^k π_n²`; the sum over every harmonic ([`HarmonicSum::Every`]) is
//! its reference. Full contact is one harmonic with maxima in
//! closed form, integrated on panels with an edge at the kink `ζ = 1`.
//! `grid = "paper"`: the seed's 200 × 200 × 50 volume ([`reference`]), the plane fields from
//! [`crate::contact::westergaard::SlidingWavyField`]; the reference and test oracle.

pub mod entry;
pub mod field;
pub mod model;
pub mod reference;
#[cfg(test)]
mod tests;

pub use field::LateralMean;
pub use model::{
    AreaRule, Evaluation, FarroniModel, FarroniOptions, HarmonicSum, ModulusRule, PointState,
};
pub use reference::{DepthNodes, VolumeGrid};
