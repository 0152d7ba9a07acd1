//! Two-dimensional real Fourier transforms on the half plane, shared by the PSD, the
//! correlation functions and the synthesis.
//!
//! A real `nx × ny` map has a Hermitian spectrum, `H(−k) = H(k)*`, so only the half plane
//! `kx = 0 … nx/2` is stored: `ny × (nx/2 + 1)` complex values, row-major by `ky`. The
//! forward transform is a real-to-complex FFT of each row (`realfft`) followed by complex
//! FFTs of the columns (`rustfft`), done in blocks of [`BLOCK`] columns gathered into a
//! contiguous buffer so that memory is read row by row. Peak memory of a forward transform
//! is the half-plane spectrum (one map's worth of `f64` for even `nx`) plus one block.
//!
//! Sign conventions: forward `H_k = Σ_x h_x e^{−i q_k·x}`; inverse `h_x = Σ_k H_k e^{+i q_k·x}`
//! (unnormalised: the caller divides by `nx ny`).

use realfft::RealFftPlanner;
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftDirection, FftPlanner};
use std::sync::Arc;
use thiserror::Error;

/// Columns transformed together.
pub const BLOCK: usize = 16;

/// A failure inside the FFT library (buffer sizes: an internal error, reported instead of
/// panicking).
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("FFT failed: {0}")]
pub struct FourierError(pub String);

/// Half-plane spectrum of a real map.
#[derive(Debug, Clone)]
pub struct HalfSpectrum {
    /// Points along x of the real map.
    pub nx: usize,
    /// Points along y.
    pub ny: usize,
    /// `nx/2 + 1`.
    pub ncols: usize,
    /// `data[ky * ncols + kx]`.
    pub data: Vec<Complex<f64>>,
}

/// Signed frequency index of FFT bin `k` of an `n`-point transform: `k` for `k ≤ n/2`,
/// `k − n` above (the Nyquist bin of an even `n` is `+n/2`).
pub fn signed_index(k: usize, n: usize) -> i64 {
    if k <= n / 2 {
        k as i64
    } else {
        k as i64 - n as i64
    }
}

/// Multiplicity of half-plane column `kx` in the full plane: 1 for `kx = 0` and for the
/// Nyquist column of an even `nx` (their conjugates are in the same column), else 2.
pub fn column_multiplicity(kx: usize, nx: usize) -> f64 {
    if kx == 0 || (nx.is_multiple_of(2) && kx == nx / 2) {
        1.0
    } else {
        2.0
    }
}

/// Forward transform of the real map whose row `iy` is written by `fill_row(iy, row)`.
/// Calls `column(kx, values)` with each transformed column (`ny` values, index `ky`) and
/// discards it, so a caller that only needs, e.g., `|H|²` never holds the whole complex
/// spectrum after the row pass.
pub fn forward_columns(
    nx: usize,
    ny: usize,
    mut fill_row: impl FnMut(usize, &mut [f64]),
    mut column: impl FnMut(usize, &[Complex<f64>]),
) -> Result<(), FourierError> {
    let rows = forward_rows(nx, ny, &mut fill_row)?;
    let fft = FftPlanner::<f64>::new().plan_fft(ny, FftDirection::Forward);
    let ncols = rows.ncols;
    let mut block = vec![Complex::new(0.0, 0.0); BLOCK * ny];
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    for c0 in (0..ncols).step_by(BLOCK) {
        let b = BLOCK.min(ncols - c0);
        gather(&rows.data, ncols, ny, c0, b, &mut block);
        fft.process_with_scratch(&mut block[..b * ny], &mut scratch);
        for j in 0..b {
            column(c0 + j, &block[j * ny..(j + 1) * ny]);
        }
    }
    Ok(())
}

/// Forward transform into a stored half-plane spectrum.
pub fn forward(
    nx: usize,
    ny: usize,
    mut fill_row: impl FnMut(usize, &mut [f64]),
) -> Result<HalfSpectrum, FourierError> {
    let mut spectrum = forward_rows(nx, ny, &mut fill_row)?;
    let fft = FftPlanner::<f64>::new().plan_fft(ny, FftDirection::Forward);
    transform_columns(&mut spectrum, &fft);
    Ok(spectrum)
}

/// Inverse transform of a half-plane spectrum into a real map (row-major, unnormalised:
/// the result is `Σ_k H_k e^{+iq·x}`). The spectrum must be Hermitian in the self-conjugate
/// columns (`kx = 0` and the Nyquist column); their imaginary rounding residue is dropped.
pub fn inverse(mut spectrum: HalfSpectrum) -> Result<Vec<f64>, FourierError> {
    let (nx, ny, ncols) = (spectrum.nx, spectrum.ny, spectrum.ncols);
    let fft = FftPlanner::<f64>::new().plan_fft(ny, FftDirection::Inverse);
    transform_columns(&mut spectrum, &fft);
    let c2r = RealFftPlanner::<f64>::new().plan_fft_inverse(nx);
    let mut out = vec![0.0; nx * ny];
    let mut scratch = c2r.make_scratch_vec();
    for (iy, row) in out.chunks_mut(nx).enumerate() {
        let input = &mut spectrum.data[iy * ncols..(iy + 1) * ncols];
        input[0].im = 0.0;
        if nx % 2 == 0 {
            input[ncols - 1].im = 0.0;
        }
        c2r.process_with_scratch(input, row, &mut scratch)
            .map_err(|e| FourierError(e.to_string()))?;
    }
    Ok(out)
}

fn forward_rows(
    nx: usize,
    ny: usize,
    fill_row: &mut impl FnMut(usize, &mut [f64]),
) -> Result<HalfSpectrum, FourierError> {
    let r2c = RealFftPlanner::<f64>::new().plan_fft_forward(nx);
    let ncols = nx / 2 + 1;
    let mut data = vec![Complex::new(0.0, 0.0); ny * ncols];
    let mut row = r2c.make_input_vec();
    let mut scratch = r2c.make_scratch_vec();
    for (iy, out) in data.chunks_mut(ncols).enumerate() {
        row.iter_mut().for_each(|h| *h = 0.0);
        fill_row(iy, &mut row);
        r2c.process_with_scratch(&mut row, out, &mut scratch)
            .map_err(|e| FourierError(e.to_string()))?;
    }
    Ok(HalfSpectrum {
        nx,
        ny,
        ncols,
        data,
    })
}

fn gather(
    data: &[Complex<f64>],
    ncols: usize,
    ny: usize,
    c0: usize,
    b: usize,
    block: &mut [Complex<f64>],
) {
    for iy in 0..ny {
        let row = &data[iy * ncols + c0..iy * ncols + c0 + b];
        for (j, v) in row.iter().enumerate() {
            block[j * ny + iy] = *v;
        }
    }
}

fn transform_columns(spectrum: &mut HalfSpectrum, fft: &Arc<dyn Fft<f64>>) {
    let (ny, ncols) = (spectrum.ny, spectrum.ncols);
    if ny == 1 {
        return;
    }
    let mut block = vec![Complex::new(0.0, 0.0); BLOCK * ny];
    let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
    for c0 in (0..ncols).step_by(BLOCK) {
        let b = BLOCK.min(ncols - c0);
        gather(&spectrum.data, ncols, ny, c0, b, &mut block);
        fft.process_with_scratch(&mut block[..b * ny], &mut scratch);
        for iy in 0..ny {
            let row = &mut spectrum.data[iy * ncols + c0..iy * ncols + c0 + b];
            for (j, v) in row.iter_mut().enumerate() {
                *v = block[j * ny + iy];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::tolerance::ROUND_TRIP;
    use std::f64::consts::PI;

    #[test]
    fn matches_direct_dft_and_round_trips() {
        // Direct O(N²) DFT of a small map with odd and even sizes.
        for (nx, ny) in [(6usize, 5usize), (5, 4), (8, 8)] {
            let h: Vec<f64> = (0..nx * ny)
                .map(|i| ((i * 7919) % 13) as f64 - 6.0 + 0.1 * i as f64)
                .collect();
            let spec = forward(nx, ny, |iy, row| {
                row.copy_from_slice(&h[iy * nx..(iy + 1) * nx])
            })
            .unwrap();
            let scale = h.iter().map(|v| v.abs()).sum::<f64>();
            for ky in 0..ny {
                for kx in 0..spec.ncols {
                    let mut s = Complex::new(0.0, 0.0);
                    for iy in 0..ny {
                        for ix in 0..nx {
                            let phase = -2.0
                                * PI
                                * (kx as f64 * ix as f64 / nx as f64
                                    + ky as f64 * iy as f64 / ny as f64);
                            s += h[iy * nx + ix] * Complex::new(phase.cos(), phase.sin());
                        }
                    }
                    let d = (s - spec.data[ky * spec.ncols + kx]).norm();
                    assert!(d < ROUND_TRIP * scale, "({nx},{ny}) bin ({kx},{ky}): {d}");
                }
            }
            let mut columns_seen = 0;
            forward_columns(
                nx,
                ny,
                |iy, row| row.copy_from_slice(&h[iy * nx..(iy + 1) * nx]),
                |kx, col| {
                    for (ky, v) in col.iter().enumerate() {
                        assert!((v - spec.data[ky * spec.ncols + kx]).norm() < ROUND_TRIP * scale);
                    }
                    columns_seen += 1;
                },
            )
            .unwrap();
            assert_eq!(columns_seen, spec.ncols);
            let back = inverse(spec).unwrap();
            for (a, b) in back.iter().zip(&h) {
                assert!((a / (nx * ny) as f64 - b).abs() < ROUND_TRIP * scale);
            }
        }
    }
}
