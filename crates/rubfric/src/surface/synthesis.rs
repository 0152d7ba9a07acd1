//! Random self-affine surfaces by Fourier filtering.
//!
//! The Fourier coefficients of the heights are drawn with the variance that the target PSD
//! prescribes and transformed back (a periodic map or profile, the standard method, e.g.
//! Persson et al., J. Phys.: Condens. Matter 17, R1 (2005), §2; Jacobs, Junge, Pastewka,
//! Surf. Topogr. Metrol. Prop. 5, 013001 (2017), §4). With the estimator of [`super::psd`],
//! `E|H_k|² = (2π)² N² C(q_k)/A` in 2-D and `2π n² C_1D(q_k)/L` in 1-D, so that the
//! expected PSD of the result is the target on every grid point.
//!
//! * Amplitudes ([`Amplitudes`]): complex Gaussian `H_k` (a Gaussian random surface: the
//!   default), or exactly `|H_k|` with a uniformly random phase (the PSD of the result then
//!   equals the target on every grid point, useful for tests and benchmarks).
//! * The target is the self-affine spectrum of physics.md §1.2 with a plateau
//!   (`q_r = 2π/L ≤ q < q₀ = 2π/λ_r`) and a short-wavelength cut-off `q₁ = 2π/λ_s`
//!   (default: the Nyquist wavevector of the coarser direction). Profiles use the 1-D form
//!   `C_1D ∝ (q/q₀)^{−(1+2H)}` above `q₀`, constant below.
//! * Anisotropy `s` (ratio of the correlation lengths along x and y, e.g. a ground surface
//!   with its lay along x): `C(qx, qy) = C_iso(√(s qx² + qy²/s))`.
//! * **Exact rms height**: after the inverse transform the heights are shifted to zero
//!   mean and scaled by one factor so that their rms equals the requested value exactly
//!   (to rounding). The realised spectrum is therefore the random realisation's, rescaled.
//! * Reproducible: the random stream is ChaCha20 seeded with the user's seed (`rand_chacha`),
//!   drawn in a fixed order (row `ky`, then column `kx`, independent modes only). The same
//!   seed gives the same surface on every platform for a given rubfric version.

use super::fourier::{inverse, FourierError, HalfSpectrum};
use super::spectrum::{IsotropicPsd, SelfAffinePsd, SpectrumError};
use super::topography::{Topography, TopographyError, TopographyInfo};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::StandardNormal;
use rustfft::num_complex::Complex;
use std::f64::consts::PI;
use thiserror::Error;

/// How the Fourier amplitudes are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Amplitudes {
    /// Complex Gaussian coefficients (Gaussian random surface).
    #[default]
    Gaussian,
    /// Exact amplitude, random phase.
    RandomPhase,
}

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthesisOptions {
    /// Points along x.
    pub nx: usize,
    /// Points along y (1 for a profile).
    pub ny: usize,
    /// Size along x, m.
    pub size_x: f64,
    /// Size along y, m (ignored for a profile).
    pub size_y: f64,
    /// Hurst exponent, 0 < H < 1.
    pub hurst: f64,
    /// rms height, m (exact in the result).
    pub rms_height: f64,
    /// Roll-off wavelength `λ_r` (start of the power law), m; `None`: no plateau.
    pub rolloff_wavelength: Option<f64>,
    /// Short-wavelength cut-off `λ_s`, m; `None`: the Nyquist wavelength.
    pub short_wavelength: Option<f64>,
    /// Correlation-length ratio x/y (1 = isotropic).
    pub anisotropy: f64,
    /// Amplitude statistics.
    pub amplitudes: Amplitudes,
    /// Seed of the random stream.
    pub seed: u64,
}

impl SynthesisOptions {
    /// An isotropic square map of `n × n` points and size `size`, Gaussian amplitudes.
    pub fn square(n: usize, size: f64, hurst: f64, rms_height: f64, seed: u64) -> Self {
        Self {
            nx: n,
            ny: n,
            size_x: size,
            size_y: size,
            hurst,
            rms_height,
            rolloff_wavelength: None,
            short_wavelength: None,
            anisotropy: 1.0,
            amplitudes: Amplitudes::Gaussian,
            seed,
        }
    }

    /// A profile of `n` points and length `size`.
    pub fn profile(n: usize, size: f64, hurst: f64, rms_height: f64, seed: u64) -> Self {
        Self {
            ny: 1,
            size_y: size / n as f64,
            ..Self::square(n, size, hurst, rms_height, seed)
        }
    }

    fn is_profile(&self) -> bool {
        self.ny == 1
    }

    fn pixel(&self) -> (f64, f64) {
        let dx = self.size_x / self.nx as f64;
        let dy = if self.is_profile() {
            dx
        } else {
            self.size_y / self.ny as f64
        };
        (dx, dy)
    }

    /// The target spectrum's `(q_r, q₀, q₁)`, rad/m.
    pub fn wavevectors(&self) -> (f64, f64, f64) {
        let (dx, dy) = self.pixel();
        let q_lo = if self.is_profile() {
            2.0 * PI / self.size_x
        } else {
            (2.0 * PI / self.size_x).min(2.0 * PI / self.size_y)
        };
        let q_nyquist = if self.is_profile() {
            PI / dx
        } else {
            (PI / dx).min(PI / dy)
        };
        let q0 = self.rolloff_wavelength.map_or(q_lo, |l| 2.0 * PI / l);
        let q1 = self.short_wavelength.map_or(q_nyquist, |l| 2.0 * PI / l);
        // The plateau starts a hair below the smallest grid wavevector so that it is included.
        (q_lo * (1.0 - 1e-9), q0, q1)
    }

    /// The isotropic target spectrum (2-D), normalised to the requested rms height over its
    /// continuous support (the synthesis rescales the realisation anyway).
    pub fn target(&self) -> Result<SelfAffinePsd, SynthesisError> {
        let (q_r, q0, q1) = self.wavevectors();
        Ok(SelfAffinePsd::with_rms_height(
            self.rms_height,
            Some(q_r.min(q0)),
            q0,
            q1,
            self.hurst,
        )?)
    }

    fn validate(&self) -> Result<(), SynthesisError> {
        let bad = |name, value: f64, reason| {
            Err(SynthesisError::BadParameter {
                name,
                value,
                reason,
            })
        };
        if self.nx < 2 || self.ny < 1 || self.nx.saturating_mul(self.ny) > 1 << 28 {
            return bad(
                "points",
                (self.nx * self.ny.max(1)) as f64,
                "need 2 to 2^28 points (nx ≥ 2)",
            );
        }
        for (name, v) in [
            ("size_x", self.size_x),
            ("size_y", self.size_y),
            ("rms_height", self.rms_height),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return bad(name, v, "must be positive and finite");
            }
        }
        if !(self.anisotropy > 0.0 && self.anisotropy.is_finite()) {
            return bad("anisotropy", self.anisotropy, "must be positive");
        }
        if !(self.hurst > 0.0 && self.hurst < 1.0) {
            return bad("hurst", self.hurst, "must lie in (0, 1)");
        }
        let (q_r, q0, q1) = self.wavevectors();
        if !(q0 >= q_r && q0.is_finite()) {
            return bad(
                "rolloff_wavelength",
                2.0 * PI / q0,
                "must not exceed the surface size",
            );
        }
        if !(q1 > q0 && q1.is_finite()) {
            return bad(
                "short_wavelength",
                2.0 * PI / q1,
                "must be shorter than the roll-off wavelength and the size",
            );
        }
        Ok(())
    }
}

/// Why a surface cannot be generated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SynthesisError {
    /// A parameter is out of range.
    #[error("{name} = {} is invalid: {reason}", crate::units::shown(.value))]
    BadParameter {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// Spectrum construction failed.
    #[error(transparent)]
    Spectrum(#[from] SpectrumError),
    /// FFT failure.
    #[error(transparent)]
    Fourier(#[from] FourierError),
    /// Topography construction failed.
    #[error(transparent)]
    Topography(#[from] TopographyError),
    /// Every Fourier amplitude is zero (cut-offs leave no grid wavevector).
    #[error("no grid wavevector lies inside the spectrum's support; widen the cut-offs")]
    EmptySpectrum,
}

/// Generates the periodic surface described by `options`.
///
/// ```
/// use rubfric::surface::synthesis::{synthesize, SynthesisOptions};
/// let t = synthesize(&SynthesisOptions::square(64, 1e-3, 0.8, 1e-6, 7)).unwrap();
/// assert!((t.rms_height() / 1e-6 - 1.0).abs() < 1e-12);
/// assert!(t.is_periodic());
/// ```
pub fn synthesize(options: &SynthesisOptions) -> Result<Topography, SynthesisError> {
    options.validate()?;
    let target = options.target()?;
    let (dx, dy) = options.pixel();
    let mut rng = ChaCha20Rng::seed_from_u64(options.seed);
    let heights = if options.is_profile() {
        let (_, q0, _) = options.wavevectors();
        let hurst = options.hurst;
        let (q_r, q1) = target.support();
        let c1d = move |q: f64| {
            if q < q_r || q > q1 {
                0.0
            } else if q < q0 {
                1.0
            } else {
                (q / q0).powf(-(1.0 + 2.0 * hurst))
            }
        };
        filter_profile(
            options.nx,
            options.size_x,
            &c1d,
            options.amplitudes,
            &mut rng,
        )?
    } else {
        let s = options.anisotropy.sqrt();
        let c2d = |qx: f64, qy: f64| target.psd((s * qx).hypot(qy / s));
        filter_map(
            options.nx,
            options.ny,
            options.size_x,
            options.size_y,
            &c2d,
            options.amplitudes,
            &mut rng,
        )?
    };
    let mut heights = heights;
    let n = heights.len() as f64;
    let mean = heights.iter().sum::<f64>() / n;
    let rms = (heights.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / n).sqrt();
    if rms.is_nan() || rms <= 0.0 {
        return Err(SynthesisError::EmptySpectrum);
    }
    let scale = options.rms_height / rms;
    heights.iter_mut().for_each(|h| *h = (*h - mean) * scale);
    let info = TopographyInfo {
        format: "synthetic".into(),
        channel: None,
        notes: vec![
            ("hurst".into(), options.hurst.to_string()),
            ("seed".into(), options.seed.to_string()),
            ("rms_height_m".into(), options.rms_height.to_string()),
        ],
    };
    Ok(
        Topography::new_map(options.nx, options.ny, dx, dy, heights)?
            .with_periodic(true)
            .with_info(info),
    )
}

/// One coefficient with `E|H|² = variance` (complex), or a real one for self-conjugate modes.
fn draw(rng: &mut ChaCha20Rng, variance: f64, amplitudes: Amplitudes, real: bool) -> Complex<f64> {
    let sd = variance.sqrt();
    match (amplitudes, real) {
        (Amplitudes::Gaussian, true) => {
            Complex::new(sd * rng.sample::<f64, _>(StandardNormal), 0.0)
        }
        (Amplitudes::Gaussian, false) => {
            let a: f64 = rng.sample(StandardNormal);
            let b: f64 = rng.sample(StandardNormal);
            Complex::new(a, b) * (sd / 2f64.sqrt())
        }
        (Amplitudes::RandomPhase, true) => {
            Complex::new(if rng.random::<bool>() { sd } else { -sd }, 0.0)
        }
        (Amplitudes::RandomPhase, false) => Complex::from_polar(sd, 2.0 * PI * rng.random::<f64>()),
    }
}

/// Heights (row-major, unscaled) of a periodic map whose expected PSD is `c(qx, qy)` (any
/// normalisation; zero mean mode).
pub fn filter_map(
    nx: usize,
    ny: usize,
    lx: f64,
    ly: f64,
    c: &dyn Fn(f64, f64) -> f64,
    amplitudes: Amplitudes,
    rng: &mut ChaCha20Rng,
) -> Result<Vec<f64>, SynthesisError> {
    let ncols = nx / 2 + 1;
    let n = (nx * ny) as f64;
    let norm = (2.0 * PI).powi(2) * n * n / (lx * ly);
    let mut data = vec![Complex::new(0.0, 0.0); ny * ncols];
    let q = |kx: usize, ky: usize| {
        let ky = super::fourier::signed_index(ky, ny) as f64;
        (2.0 * PI * kx as f64 / lx, 2.0 * PI * ky / ly)
    };
    let mut any = false;
    for ky in 0..ny {
        for kx in 0..ncols {
            if kx == 0 && ky == 0 {
                continue;
            }
            let self_conjugate_column = kx == 0 || (nx.is_multiple_of(2) && kx == nx / 2);
            let partner = (ny - ky) % ny;
            if self_conjugate_column && partner < ky {
                // Set, as the conjugate of its partner, when the partner was drawn.
                continue;
            }
            let (qx, qy) = q(kx, ky);
            let variance = norm * c(qx, qy);
            if variance <= 0.0 || !variance.is_finite() {
                continue;
            }
            any = true;
            let real = self_conjugate_column && partner == ky;
            let value = draw(rng, variance, amplitudes, real);
            data[ky * ncols + kx] = value;
            if self_conjugate_column && partner != ky {
                data[partner * ncols + kx] = value.conj();
            }
        }
    }
    if !any {
        return Err(SynthesisError::EmptySpectrum);
    }
    let h = inverse(HalfSpectrum {
        nx,
        ny,
        ncols,
        data,
    })?;
    Ok(h.into_iter().map(|v| v / n).collect())
}

/// Heights (unscaled) of a periodic profile whose expected two-sided 1-D PSD is `c(q)`.
pub fn filter_profile(
    n: usize,
    length: f64,
    c: &dyn Fn(f64) -> f64,
    amplitudes: Amplitudes,
    rng: &mut ChaCha20Rng,
) -> Result<Vec<f64>, SynthesisError> {
    let ncols = n / 2 + 1;
    let norm = 2.0 * PI * (n * n) as f64 / length;
    let mut data = vec![Complex::new(0.0, 0.0); ncols];
    let mut any = false;
    for (k, d) in data.iter_mut().enumerate().skip(1) {
        let variance = norm * c(2.0 * PI * k as f64 / length);
        if variance <= 0.0 || !variance.is_finite() {
            continue;
        }
        any = true;
        *d = draw(rng, variance, amplitudes, n.is_multiple_of(2) && k == n / 2);
    }
    if !any {
        return Err(SynthesisError::EmptySpectrum);
    }
    let h = inverse(HalfSpectrum {
        nx: n,
        ny: 1,
        ncols,
        data,
    })?;
    Ok(h.into_iter().map(|v| v / n as f64).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::tolerance::{close, ALGEBRA, ROUND_TRIP};
    use crate::surface::detrend::Detrend;
    use crate::surface::psd::{Psd2d, PsdOptions};
    use crate::surface::window::Window;

    #[test]
    fn rms_height_is_exact_and_seed_reproducible() {
        let mut o = SynthesisOptions::square(64, 1e-3, 0.7, 3e-6, 42);
        o.rolloff_wavelength = Some(2.5e-4);
        o.short_wavelength = Some(4e-5);
        let a = synthesize(&o).unwrap();
        assert!(close(a.rms_height(), 3e-6, ALGEBRA));
        assert!(a.mean_height().abs() < 1e-12 * 3e-6);
        assert_eq!(a, synthesize(&o).unwrap());
        let b = synthesize(&SynthesisOptions { seed: 43, ..o }).unwrap();
        assert_ne!(a.heights(), b.heights());
        let p = synthesize(&SynthesisOptions::profile(1000, 1e-2, 0.5, 1e-6, 1)).unwrap();
        assert!(p.is_profile() && close(p.rms_height(), 1e-6, ALGEBRA));
    }

    #[test]
    fn random_phase_realises_the_target_shape_exactly() {
        // With exact amplitudes the realised PSD is the target up to the single rescaling
        // factor: C_realised/C_target is the same on every grid point inside the support
        // (odd and even sizes, so the self-conjugate columns and rows are covered), and zero
        // outside.
        for (nx, ny) in [(48usize, 40usize), (33, 35)] {
            let mut o = SynthesisOptions::square(nx, 1e-3, 0.8, 1e-6, 5);
            o.ny = ny;
            o.size_y = 1.2e-3;
            o.amplitudes = Amplitudes::RandomPhase;
            o.short_wavelength = Some(1e-4);
            o.anisotropy = 2.0;
            let t = synthesize(&o).unwrap();
            let psd = Psd2d::from_topography(
                &t,
                PsdOptions {
                    detrend: Detrend::None,
                    window: Window::None,
                },
            )
            .unwrap();
            let target = o.target().unwrap();
            let s = 2f64.sqrt();
            // FFT round-trip error is relative to the largest mode, hence the absolute bound.
            let largest = psd.values().iter().cloned().fold(0.0, f64::max);
            let mut ratio = None;
            for ky in 0..ny {
                for kx in 0..psd.half_columns() {
                    let (qx, qy) = psd.wavevector(kx, ky);
                    let c = target.psd((s * qx).hypot(qy / s));
                    let measured = psd.value(kx, ky);
                    if c == 0.0 || (kx == 0 && ky == 0) {
                        assert!(
                            measured <= ROUND_TRIP * largest,
                            "({kx},{ky}) outside the support"
                        );
                        continue;
                    }
                    let r0 = *ratio.get_or_insert(measured / c);
                    assert!(
                        (measured - r0 * c).abs() <= ROUND_TRIP * largest,
                        "({kx},{ky})"
                    );
                }
            }
            assert!(ratio.is_some());
        }
    }

    #[test]
    fn bad_parameters_are_reported() {
        let o = SynthesisOptions::square(64, 1e-3, 0.8, 1e-6, 1);
        assert!(synthesize(&SynthesisOptions { hurst: 1.2, ..o }).is_err());
        assert!(synthesize(&SynthesisOptions {
            rolloff_wavelength: Some(2e-3),
            ..o
        })
        .is_err());
        assert!(synthesize(&SynthesisOptions {
            short_wavelength: Some(2e-3),
            ..o
        })
        .is_err());
        assert!(synthesize(&SynthesisOptions {
            rms_height: -1.0,
            ..o
        })
        .is_err());
    }
}
