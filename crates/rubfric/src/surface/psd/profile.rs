//! The 1-D PSD of a profile, or averaged over all the profiles of a map along x or y.
//!
//! Persson's two-sided convention (physics.md §1.3): per profile of `n` points and length
//! `L`, `C_1D(q_k) = L |H_k|²/(2π n²)` with `H_k = Σ_j h_j e^{−i q_k x_j}`, `q_k = 2πk/L`; the
//! map's spectrum is the mean over its profiles. The trend is fitted over the whole map
//! (for a single profile: over the profile), the window is 1-D along each profile,
//! normalised to `⟨w²⟩ = 1`.
//!
//! Averaging over the rows of a map gives, exactly, the 2-D PSD summed over `qy`:
//! `C_1D(qx) = Σ_{qy} C(qx, qy) Δqy` (Parseval along y), the discrete form of
//! `C_1D(qx) = ∫ C(qx, qy) dqy` (physics.md §1.3).

use super::binning::{BinnedPsd, LogBinner};
use super::{Prepared, PsdError, PsdKind, PsdOptions};
use crate::surface::detrend::fit_trend;
use crate::surface::topography::Topography;
use crate::surface::window::WindowWeights;
use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// Direction of the profiles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Axis {
    /// Along x (the rows; the only choice for a profile).
    #[default]
    X,
    /// Along y (the columns of a map).
    Y,
}

impl Axis {
    /// Parses `x` or `y`.
    pub fn parse(text: &str) -> Option<Self> {
        match text.trim().to_ascii_lowercase().as_str() {
            "x" => Some(Self::X),
            "y" => Some(Self::Y),
            _ => None,
        }
    }
}

/// 1-D PSD on the FFT grid `q_k = 2πk/L`, `k = 0 … n/2` (Persson convention, m³).
#[derive(Debug, Clone, PartialEq)]
pub struct Psd1d {
    axis: Axis,
    n: usize,
    spacing: f64,
    profiles: usize,
    c: Vec<f64>,
}

impl Psd1d {
    /// The 1-D PSD of a complete topography along `axis`, after `options`.
    pub fn from_topography(
        topography: &Topography,
        axis: Axis,
        options: PsdOptions,
    ) -> Result<Self, PsdError> {
        let (nx, ny) = (topography.nx(), topography.ny());
        let (n, profiles, spacing) = match axis {
            Axis::X => (nx, ny, topography.dx()),
            Axis::Y => {
                if topography.is_profile() {
                    return Err(PsdError::NeedsMap { nx });
                }
                (ny, nx, topography.dy())
            }
        };
        if n < 2 {
            return Err(PsdError::Empty {
                what: "profile of fewer than 2 points",
            });
        }
        let window = WindowWeights::new(options.window, n, 1);
        if window.is_zero() {
            return Err(PsdError::ZeroWindow {
                window: options.window,
                nx: n,
                ny: 1,
            });
        }
        let r2c = RealFftPlanner::<f64>::new().plan_fft_forward(n);
        let mut input = r2c.make_input_vec();
        let mut output = r2c.make_output_vec();
        let mut scratch = r2c.make_scratch_vec();
        let mut sum = vec![0.0; n / 2 + 1];
        let mut transform = |profile: &mut [f64]| -> Result<(), PsdError> {
            window.apply_row(0, profile);
            r2c.process_with_scratch(profile, &mut output, &mut scratch)
                .map_err(|e| crate::surface::fourier::FourierError(e.to_string()))?;
            for (s, h) in sum.iter_mut().zip(&output) {
                *s += h.norm_sqr();
            }
            Ok(())
        };
        match axis {
            Axis::X => {
                let prepared = Prepared::new(topography, options, false)?;
                for iy in 0..ny {
                    prepared.fill_row(iy, &mut input);
                    transform(&mut input)?;
                }
            }
            Axis::Y => {
                topography.require_complete()?;
                let trend = fit_trend(topography, options.detrend)?;
                for ix in 0..nx {
                    for (iy, v) in input.iter_mut().enumerate() {
                        *v = topography.height(ix, iy) - trend.value(ix, iy);
                    }
                    transform(&mut input)?;
                }
            }
        }
        let length = n as f64 * spacing;
        let norm = length / (2.0 * PI * (n * n) as f64 * profiles as f64);
        let c = sum.into_iter().map(|s| s * norm).collect();
        Ok(Self {
            axis,
            n,
            spacing,
            profiles,
            c,
        })
    }

    /// Direction of the profiles.
    pub fn axis(&self) -> Axis {
        self.axis
    }

    /// Number of profiles averaged.
    pub fn profiles(&self) -> usize {
        self.profiles
    }

    /// Grid spacing `Δq = 2π/L`, rad/m.
    pub fn dq(&self) -> f64 {
        2.0 * PI / (self.n as f64 * self.spacing)
    }

    /// Wavevector of bin `k`, rad/m.
    pub fn q(&self, k: usize) -> f64 {
        k as f64 * self.dq()
    }

    /// Values at `k = 0 … n/2` (the `k = 0` value is the squared mean of the prepared
    /// profiles, zero after mean removal), m³.
    pub fn values(&self) -> &[f64] {
        &self.c
    }

    /// `(q_k, C_1D(q_k))` for `k = 1 … n/2`.
    pub fn positive(&self) -> (Vec<f64>, Vec<f64>) {
        (1..self.c.len()).map(|k| (self.q(k), self.c[k])).unzip()
    }

    /// `Σ_k f(|q_k|) C_1D(q_k) Δq` over the two-sided grid (`k` and `−k` both, the Nyquist
    /// bin of an even `n` and `k = 0` once).
    pub fn sum(&self, f: impl Fn(f64) -> f64) -> f64 {
        let mut total = 0.0;
        for (k, &c) in self.c.iter().enumerate() {
            let m = if k == 0 || (self.n.is_multiple_of(2) && k == self.n / 2) {
                1.0
            } else {
                2.0
            };
            total += m * f(self.q(k)) * c;
        }
        total * self.dq()
    }

    /// Two-sided moment `Σ |q|ⁿ C_1D Δq`: `n = 0` gives ⟨h²⟩, `n = 2` ⟨h'²⟩, `n = 4` ⟨h''²⟩.
    pub fn moment(&self, n: i32) -> f64 {
        self.sum(|q| if n == 0 { 1.0 } else { q.powi(n) })
    }

    /// Logarithmically binned (mean `q` per bin), `k ≥ 1`.
    pub fn binned(&self, bins_per_decade: f64) -> Result<BinnedPsd, PsdError> {
        let q_hi = self.q(self.c.len() - 1);
        let mut binner = LogBinner::new(self.dq(), q_hi * (1.0 + 1e-12), bins_per_decade)?;
        for k in 1..self.c.len() {
            binner.add(self.q(k), self.c[k], self.profiles as f64);
        }
        Ok(binner.finish(PsdKind::OneD))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::tolerance::{close, ALGEBRA};
    use crate::surface::detrend::Detrend;
    use crate::surface::psd::map::Psd2d;
    use crate::surface::psd::Convention;
    use crate::surface::window::Window;

    fn map() -> Topography {
        let (nx, ny) = (30usize, 20usize);
        let h = (0..nx * ny)
            .map(|i| ((i as f64 * 0.37).sin() + (i as f64 * 0.011).cos() * 0.3) * 1e-6)
            .collect();
        Topography::new_map(nx, ny, 1e-6, 2e-6, h).unwrap()
    }

    const NONE: PsdOptions = PsdOptions {
        detrend: Detrend::Mean,
        window: Window::None,
    };

    #[test]
    fn sum_rules_of_a_profile() {
        // Parseval for one profile, both conventions (JJP: h_rms² = (1/π) ∫₀^∞ C1D_JJP dq).
        let h: Vec<f64> = (0..101).map(|i| ((i * i) % 17) as f64 * 1e-7).collect();
        let t = Topography::new_profile(1e-5, h).unwrap();
        let p = Psd1d::from_topography(&t, Axis::X, NONE).unwrap();
        let ms = t.rms_height().powi(2);
        assert!(close(p.moment(0), ms, ALGEBRA));
        let jjp = p.sum(|_| Convention::Jjp.factor(PsdKind::OneD));
        assert!(close(jjp / (2.0 * PI), ms, ALGEBRA));
        // Finite-difference identity (periodic wrap): ⟨(Δh/dx)²⟩ = Σ (2 sin(q dx/2)/dx)² C Δq.
        let dx = t.dx();
        let n = t.nx();
        let fd: f64 = (0..n)
            .map(|i| ((t.height((i + 1) % n, 0) - t.height(i, 0)) / dx).powi(2))
            .sum::<f64>()
            / n as f64;
        assert!(close(
            p.sum(|q| (2.0 * (q * dx / 2.0).sin() / dx).powi(2)),
            fd,
            ALGEBRA
        ));
    }

    #[test]
    fn row_average_is_the_2d_psd_summed_over_qy() {
        let t = map();
        let p1 = Psd1d::from_topography(&t, Axis::X, NONE).unwrap();
        let p2 = Psd2d::from_topography(&t, NONE).unwrap();
        let (_, ny) = p2.grid();
        let dqy = 2.0 * PI / (ny as f64 * t.dy());
        for k in 0..p1.values().len() {
            let s: f64 = (0..ny).map(|ky| p2.value(k, ky)).sum::<f64>() * dqy;
            assert!(close(p1.values()[k], s, ALGEBRA), "k = {k}");
        }
        // Along y, likewise summed over qx (both signs).
        let py = Psd1d::from_topography(&t, Axis::Y, NONE).unwrap();
        let (nx, _) = p2.grid();
        let dqx = 2.0 * PI / (nx as f64 * t.dx());
        for k in 0..py.values().len() {
            let s: f64 = (0..nx as i64).map(|kx| p2.at(kx, k as i64)).sum::<f64>() * dqx;
            assert!(close(py.values()[k], s, ALGEBRA), "k = {k}");
        }
    }
}
