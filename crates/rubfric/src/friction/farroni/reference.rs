//! The reference path (`grid = "paper"`): the seed's elementary volume discretised literally
//! (§IV: 200 nodes along x and y, 50 along z), the plane fields taken from
//! [`SlidingWavyField`] (quadrature of periodic Flamant kernels over the Westergaard
//! pressure, independent of the harmonic series of the fast path), the three-dimensional
//! stresses assembled node by node with the scaling functions of Eqs. 10-11, the strain of
//! every x line lagging per harmonic, and the energy balance of Eq. 7 summed over the
//! nodes. It is the oracle of the fast path and slow (tenths of a second per point).

use super::field::LateralMean;
use crate::contact::westergaard::{SlidingWavyField, WavyContact};
use crate::friction::FrictionError;
use crate::material::ComplexModulus;
use crate::numerics::quadrature::GaussLegendre;
use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;
use std::f64::consts::PI;

/// How the depth of the volume is discretised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DepthNodes {
    /// `nz` equally spaced nodes from the surface to the tread thickness, trapezoidal
    /// weights (the seed's grid).
    Uniform(usize),
    /// Gauss-Legendre panels of order `order` on edges growing geometrically from
    /// `2·10⁻⁵ λ` to the tread thickness, `per_octave` panels per doubling of depth (a
    /// refined reference that resolves the surface layer).
    Graded {
        /// Nodes per panel.
        order: usize,
        /// Panels per doubling of depth.
        per_octave: usize,
    },
}

/// The node counts of the reference volume.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VolumeGrid {
    /// Nodes along x (sliding direction), periodic over `λ`.
    pub nx: usize,
    /// Nodes along y, periodic over `λ`.
    pub ny: usize,
    /// Depth nodes.
    pub depth: DepthNodes,
}

impl VolumeGrid {
    /// The seed's grid: 200 × 200 × 50 (§IV).
    pub const PAPER: VolumeGrid = VolumeGrid {
        nx: 200,
        ny: 200,
        depth: DepthNodes::Uniform(50),
    };
}

/// The friction of the reference path: 3-D and plane values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridFriction {
    /// `μ_hys` of Eq. 7 over the volume.
    pub mu: f64,
    /// The plane value: `σ_x`, `σ_z` of the x-z plane alone (scaling functions ≡ 1).
    pub mu_plane: f64,
}

/// Depth nodes and weights, m.
fn depth_nodes(depth: DepthNodes, thickness: f64, wavelength: f64) -> (Vec<f64>, Vec<f64>) {
    match depth {
        DepthNodes::Uniform(nz) => {
            let nz = nz.max(2);
            let h = thickness / (nz - 1) as f64;
            let z = (0..nz).map(|k| h * k as f64).collect();
            let w = (0..nz)
                .map(|k| if k == 0 || k == nz - 1 { 0.5 * h } else { h })
                .collect();
            (z, w)
        }
        DepthNodes::Graded { order, per_octave } => {
            let ratio = 2f64.powf(1.0 / per_octave.max(1) as f64);
            let mut edges = vec![0.0];
            let mut e = (2e-5 * wavelength).min(0.5 * thickness);
            while e < thickness {
                edges.push(e);
                e *= ratio;
            }
            edges.push(thickness);
            let g = GaussLegendre::new(order).grid(&edges);
            (g.points, g.weights)
        }
    }
}

/// The signed value of the largest `|f|` on the nodes (1 where the field vanishes).
fn signed_peak(f: &[f64]) -> f64 {
    let peak = f
        .iter()
        .copied()
        .fold(0.0_f64, |a, b| if b.abs() > a.abs() { b } else { a });
    if peak == 0.0 {
        1.0
    } else {
        peak
    }
}

/// The x-periodic line operator: the mean over a period of `σ dε/dt` with the strain of
/// each harmonic lagging by its own phase, `ε̂_m = σ̂_m / E(mω)`, and `d/dt = −v ∂/∂x`
/// (Eq. 13, the frozen field of an indenter moving in +x).
struct LineDissipation {
    forward: std::sync::Arc<dyn rustfft::Fft<f64>>,
    inverse: std::sync::Arc<dyn rustfft::Fft<f64>>,
    /// Multiplier of `σ̂` giving `dε/dt` at each DFT index.
    rate: Vec<Complex64>,
    buffer: Vec<Complex64>,
    scratch: Vec<Complex64>,
}

impl LineDissipation {
    fn new(
        nx: usize,
        wavelength: f64,
        velocity: f64,
        modulus: &dyn Fn(usize) -> ComplexModulus,
    ) -> Self {
        let mut planner = FftPlanner::new();
        let forward = planner.plan_fft_forward(nx);
        let inverse = planner.plan_fft_inverse(nx);
        let k = 2.0 * PI / wavelength;
        let rate = (0..nx)
            .map(|n| {
                let m = if n <= nx / 2 {
                    n as i64
                } else {
                    n as i64 - nx as i64
                };
                if m == 0 || (nx.is_multiple_of(2) && n == nx / 2) {
                    return Complex64::new(0.0, 0.0);
                }
                let e = modulus(m.unsigned_abs() as usize);
                // e^{+imk(x − vt)} oscillates at −mω: its strain is σ̂/conj(E) for m > 0
                let e = if m > 0 {
                    Complex64::new(e.storage, -e.loss)
                } else {
                    Complex64::new(e.storage, e.loss)
                };
                // dε/dt = −v ∂ε/∂x, and the inverse DFT's 1/nx
                Complex64::new(0.0, -velocity * m as f64 * k) / e / nx as f64
            })
            .collect();
        let scratch_len = forward
            .get_inplace_scratch_len()
            .max(inverse.get_inplace_scratch_len());
        Self {
            forward,
            inverse,
            rate,
            buffer: vec![Complex64::new(0.0, 0.0); nx],
            scratch: vec![Complex64::new(0.0, 0.0); scratch_len],
        }
    }

    /// `⟨σ dε/dt⟩` over the line `sigma(i)`, W/m³.
    fn mean_power(&mut self, sigma: impl Fn(usize) -> f64) -> f64 {
        let nx = self.buffer.len();
        for (i, b) in self.buffer.iter_mut().enumerate() {
            *b = Complex64::new(sigma(i), 0.0);
        }
        self.forward
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        for (b, r) in self.buffer.iter_mut().zip(&self.rate) {
            *b *= r;
        }
        self.inverse
            .process_with_scratch(&mut self.buffer, &mut self.scratch);
        (0..nx).map(|i| sigma(i) * self.buffer[i].re).sum::<f64>() / nx as f64
    }
}

/// Inputs of one reference evaluation.
pub struct GridPoint<'a> {
    /// The Westergaard contact (pressure, `p*`, half-length).
    pub contact: WavyContact,
    /// Kuznetsov's `K` of the x-z plane.
    pub friction: f64,
    /// Uniform lateral stress.
    pub lateral: LateralMean,
    /// Tread thickness, m.
    pub thickness: f64,
    /// Sliding velocity, m/s.
    pub velocity: f64,
    /// The modulus of harmonic `m ≥ 1`.
    pub modulus: &'a dyn Fn(usize) -> ComplexModulus,
    /// Node counts.
    pub grid: VolumeGrid,
}

/// `μ_hys` of Eq. 7 on the reference volume.
pub fn grid_friction(point: &GridPoint<'_>) -> Result<GridFriction, FrictionError> {
    let c = &point.contact;
    let lambda = c.wavelength;
    let p = c.mean_pressure;
    let g = point.grid;
    let (nx, ny) = (g.nx.max(4), g.ny.max(4));
    let numerics = |e: crate::contact::ContactError| FrictionError::Numerics(e.to_string());
    let xz = SlidingWavyField::new(*c, point.friction).map_err(numerics)?;
    let yz = SlidingWavyField::new(*c, 0.0).map_err(numerics)?;
    let unconfine = match point.lateral {
        LateralMean::Confined => 0.0,
        LateralMean::Free => p,
    };
    let (z, wz) = depth_nodes(g.depth, point.thickness, lambda);
    let node = |i: usize, n: usize| -0.5 * lambda + lambda * i as f64 / n as f64;
    let mut line = LineDissipation::new(nx, lambda, point.velocity, point.modulus);
    let (mut power, mut plane) = (0.0, 0.0);
    for (&zk, &wk) in z.iter().zip(&wz) {
        let mut sxx = Vec::with_capacity(nx);
        let mut szz = Vec::with_capacity(nx);
        for i in 0..nx {
            let s = xz.stress(node(i, nx), zk).map_err(numerics)?;
            sxx.push(s.xx + unconfine);
            szz.push(s.zz);
        }
        let mut syy = Vec::with_capacity(ny);
        for j in 0..ny {
            syy.push(yz.stress(node(j, ny), zk).map_err(numerics)?.xx + unconfine);
        }
        // scaling functions of Eq. 10, normalised at each depth by the signed peak
        let (peak_x, peak_y) = (signed_peak(&sxx), signed_peak(&syy));
        let sf_x: Vec<f64> = sxx.iter().map(|s| s / peak_x).collect();
        let sf_y: Vec<f64> = syy.iter().map(|s| s / peak_y).collect();
        plane += wk * (line.mean_power(|i| sxx[i]) + line.mean_power(|i| szz[i]));
        let mut layer = 0.0;
        for j in 0..ny {
            // Eq. 11 and its companions: σ_x, σ_z scaled along y, σ_y along x
            let sy = sf_y[j];
            layer += line.mean_power(|i| sxx[i] * sy)
                + line.mean_power(|i| szz[i] * sy)
                + line.mean_power(|i| syy[j] * sf_x[i]);
        }
        power += wk * layer * lambda / ny as f64 * lambda;
    }
    let v = point.velocity;
    Ok(GridFriction {
        mu: power / (p * lambda * lambda * v),
        mu_plane: plane / (p * v),
    })
}
