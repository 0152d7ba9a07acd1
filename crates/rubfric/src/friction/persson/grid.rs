//! The wavevector grid of the Persson integrals.
//!
//! With a sharp lower cut-off `q_L` of the power spectrum, `G(q_L) = 0` and `P(q_L) = 1`,
//! and when `|E|/σ₀` is large (glassy rubber at high speed) `P` falls from 1 to ~10⁻⁴
//! within `Δq/q_L ~ 10⁻⁸` (physics.md §2.7, note 1); a plain log-q grid then overestimates
//! `μ` by tens of percent. The grid therefore has a **near-cut-off segment** uniform in
//! `ln(q − q_L)` (from `q − q_L = 10⁻¹³ q_L` to `q_L`) followed by segments uniform in `ln q`
//! up to `q₁`, split at the spectrum's breakpoints (kinks). Each segment is integrated with
//! the fourth-order uniform rules of [`crate::numerics::quadrature::uniform`] in its own
//! variable `u` (`dq = J du`, `J = q − q_L` or `q`).

use crate::numerics::quadrature::uniform;

/// Options of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridOptions {
    /// Points per decade of `q` in the `ln q` segments.
    pub points_per_decade: f64,
    /// Points per decade of `q − q_L` in the coarse part of the near-cut-off segment (the
    /// decades below `0.1 q_L`, where only the drop of `P(q)` happens; the last decade uses
    /// `points_per_decade`). 8 keeps μ within 4e-5 of the reference at 100 m/s on a glassy
    /// compound (5 gave 1.3e-4).
    pub near_points_per_decade: f64,
    /// Smallest `(q − q_L)/q_L` resolved (the segment starts there).
    pub near_start: f64,
}

impl Default for GridOptions {
    fn default() -> Self {
        Self {
            points_per_decade: 32.0,
            near_points_per_decade: 8.0,
            near_start: 1e-12,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Segment {
    /// Index of the first node.
    start: usize,
    /// Index of the last node (shared with the next segment's first).
    end: usize,
    /// Uniform spacing in the segment's variable.
    h: f64,
}

/// Nodes `q_k` and the integration rules over them.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaleGrid {
    q: Vec<f64>,
    ln_q: Vec<f64>,
    /// `dq/du` at each node, per segment (a shared node belongs to two segments).
    jacobian: Vec<Vec<f64>>,
    segments: Vec<Segment>,
    /// Segment of each node for marching (a shared node counts as the end of the earlier one).
    segment_of: Vec<usize>,
    /// Precomputed [`ScaleGrid::march_step`] weights of the samples `f[i−3..=i]` at node `i`
    /// (zero for the samples outside the rule's window; `march[0]` unused; at `i < 3` the
    /// weight of `f[k]` is `march[i][k + 3 − i]`).
    march: Vec<[f64; 4]>,
    /// `Σ_i` of the [`ScaleGrid::march_step`] weights of `f[k]` over every step `i ≥ 1` that
    /// reads it (`i = k..=k + 3`): the weight of `f[k]` in [`ScaleGrid::integral_from`].
    march_total: Vec<f64>,
    cutoff: f64,
}

impl ScaleGrid {
    /// The grid from the lower cut-off `q_low` to `q_high`, with extra segment boundaries
    /// at `breakpoints` (ignored outside the range).
    pub fn new(q_low: f64, q_high: f64, breakpoints: &[f64], options: GridOptions) -> Self {
        let near_end = q_low.min(0.5 * (q_high - q_low));
        let mut q = vec![q_low + options.near_start * q_low];
        let mut jacobian = Vec::new();
        let mut segments = Vec::new();
        // Appends a segment uniform in u from the last node to `end`, where q = q(u) and
        // J = dq/du are given by `map` and `u_of` inverts it.
        let mut push = |q: &mut Vec<f64>, end_q: f64, ppd: f64, near: bool| {
            let start_q = *q.last().unwrap_or(&q_low);
            let u_of = |x: f64| if near { (x - q_low).ln() } else { x.ln() };
            let (u0, u1) = (u_of(start_q), u_of(end_q));
            let n = (((u1 - u0) / std::f64::consts::LN_10) * ppd)
                .ceil()
                .max(4.0) as usize;
            let h = (u1 - u0) / n as f64;
            let start = q.len() - 1;
            let mut jac = Vec::with_capacity(n + 1);
            for k in 0..=n {
                let x = if k == 0 {
                    start_q
                } else if k == n {
                    end_q
                } else if near {
                    q_low + (u0 + h * k as f64).exp()
                } else {
                    (u0 + h * k as f64).exp()
                };
                if k > 0 {
                    q.push(x);
                }
                jac.push(if near { x - q_low } else { x });
            }
            segments.push(Segment {
                start,
                end: start + n,
                h,
            });
            jacobian.push(jac);
        };
        // Near the cut-off, in u = ln(q − q_L): coarse over the many decades where P(q) may
        // drop, fine over the last decade where the integrands carry weight.
        push(
            &mut q,
            q_low + 0.1 * near_end,
            options.near_points_per_decade,
            true,
        );
        push(&mut q, q_low + near_end, options.points_per_decade, true);
        // ln q segments split at breakpoints
        let start_q = q_low + near_end;
        let mut inner: Vec<f64> = breakpoints
            .iter()
            .copied()
            .filter(|&b| b > start_q * (1.0 + 1e-6) && b < q_high * (1.0 - 1e-6))
            .collect();
        inner.sort_by(f64::total_cmp);
        inner.dedup_by(|a, b| *a <= *b * (1.0 + 1e-6));
        inner.push(q_high);
        for end_q in inner {
            push(&mut q, end_q, options.points_per_decade, false);
        }
        let mut segment_of = vec![0; q.len()];
        for (s, seg) in segments.iter().enumerate() {
            segment_of[seg.start + 1..=seg.end].fill(s);
        }
        let ln_q = q.iter().map(|x| x.ln()).collect();
        let mut grid = Self {
            q,
            ln_q,
            jacobian,
            segments,
            segment_of,
            march: Vec::new(),
            march_total: Vec::new(),
            cutoff: q_low,
        };
        // Precompute the backward rule's weights at every node (applying it to unit vectors).
        let mut march = vec![[0.0; 4]];
        let mut basis = vec![0.0; grid.len()];
        for i in 1..grid.len() {
            let (first, count) = grid.march_window(i);
            let mut weights = [0.0; 4];
            for (m, w) in weights.iter_mut().enumerate().take(count) {
                basis[first + m] = 1.0;
                *w = grid.march_step_generic(&basis, i);
                basis[first + m] = 0.0;
            }
            // right-aligned: the sample first + m sits at slot first + m + 3 − i
            let mut aligned = [0.0; 4];
            for (m, w) in weights.iter().enumerate().take(count) {
                aligned[first + m + 3 - i] = *w;
            }
            march.push(aligned);
        }
        let n = grid.len();
        grid.march_total = (0..n)
            .map(|k| (k.max(1)..n.min(k + 4)).map(|i| march[i][k + 3 - i]).sum())
            .collect();
        grid.march = march;
        grid
    }

    /// The nodes `q_k`, rad/m.
    pub fn wavevectors(&self) -> &[f64] {
        &self.q
    }

    /// `ln q_k`.
    pub fn ln_wavevectors(&self) -> &[f64] {
        &self.ln_q
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.q.len()
    }

    /// Never empty.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }

    /// The lower cut-off `q_L` (the grid starts just above it).
    pub fn cutoff(&self) -> f64 {
        self.cutoff
    }

    /// `∫_{q_{i−1}}^{q_i} f dq` from samples `f[0..=i]` only (the backward-looking fourth-order
    /// rule in the segment's variable): the step of a march up the grid. `i ≥ 1`.
    #[inline]
    pub fn march_step(&self, f: &[f64], i: usize) -> f64 {
        let (before, own) = self.march_step_split(f, i);
        before + own * f[i]
    }

    /// [`Self::march_step`] split into the part from the samples before node `i` and the
    /// weight of `f[i]`, `(Σ_{k<i} w_k f_k, w_i)`: for a march whose sample at node `i` is
    /// still being solved for. `i ≥ 1`.
    #[inline]
    pub fn march_step_split(&self, f: &[f64], i: usize) -> (f64, f64) {
        let w = &self.march[i];
        let before = if i >= 3 {
            let x = &f[i - 3..i];
            (x[0] * w[0] + x[1] * w[1]) + x[2] * w[2]
        } else {
            (0..i).map(|k| f[k] * w[k + 3 - i]).sum()
        };
        (before, w[3])
    }

    /// First sample index and count of the backward rule's window at node `i`.
    fn march_window(&self, i: usize) -> (usize, usize) {
        let seg = &self.segments[self.segment_of[i]];
        let local = i - seg.start;
        let first = local.saturating_sub(3);
        (seg.start + first, local - first + 1)
    }

    /// The backward rule evaluated from its definition (used to precompute the weights).
    fn march_step_generic(&self, f: &[f64], i: usize) -> f64 {
        let s = self.segment_of[i];
        let seg = &self.segments[s];
        let jac = &self.jacobian[s];
        let local = i - seg.start;
        // at most four samples are needed: the rule looks back three intervals
        let first = local.saturating_sub(3);
        let mut g = [0.0; 4];
        let count = local - first + 1;
        for (slot, k) in (first..=local).enumerate() {
            g[slot] = f[seg.start + k] * jac[k];
        }
        uniform::interval(&g[..count], count - 2, seg.h)
    }

    /// The running integral of the march from node `start`: `out[start] = initial`,
    /// `out[i] = out[i − 1] + march_step(f, i)` for `i > start` (reads `f[start − 3..]`).
    pub fn cumulative_from(&self, f: &[f64], start: usize, initial: f64, out: &mut [f64]) {
        let n = self.len();
        out[start] = initial;
        let mut total = initial;
        // the steps that look back fewer than three samples
        let direct = (start + 1..n.min(3)).len();
        for (i, o) in (start + 1..).zip(&mut out[start + 1..start + 1 + direct]) {
            total += self.march_step(f, i);
            *o = total;
        }
        // then every step reads the window f[i − 3..=i]: one zip, no index checks
        let first = start + 1 + direct;
        if first < n {
            let steps = f[first - 3..n].windows(4).zip(&self.march[first..n]);
            for (o, (x, w)) in out[first..n].iter_mut().zip(steps) {
                total += ((x[0] * w[0] + x[1] * w[1]) + x[2] * w[2]) + x[3] * w[3];
                *o = total;
            }
        }
    }

    /// `∫ f dq` over the whole grid from samples at every node.
    pub fn integral(&self, f: &[f64]) -> f64 {
        self.integral_from(f, 0)
    }

    /// `Σ_{i > start} march_step(f, i)`, `∫_{q_start} f dq` by the march's rule, from the
    /// samples `f[start − 3..]` (those below `start` that the first steps read), as one
    /// weighted sum: the precomputed total weight of every sample above `start` and the
    /// partial weights of the (at most four) samples at and below it.
    pub fn integral_from(&self, f: &[f64], start: usize) -> f64 {
        let n = self.len();
        // four interleaved partial sums: independent additions (a single running sum would
        // be a chain of dependent additions, one per node)
        let (f_above, w_above) = (&f[start + 1..n], &self.march_total[start + 1..n]);
        let mut lanes = [0.0; 4];
        for (f4, w4) in f_above.chunks_exact(4).zip(w_above.chunks_exact(4)) {
            for l in 0..4 {
                lanes[l] += f4[l] * w4[l];
            }
        }
        let rest = f_above.len() / 4 * 4;
        let tail: f64 = f_above[rest..]
            .iter()
            .zip(&w_above[rest..])
            .map(|(f, w)| f * w)
            .sum();
        let above = (lanes[0] + lanes[2]) + (lanes[1] + lanes[3]) + tail;
        let boundary: f64 = (start.saturating_sub(3)..=start)
            .map(|k| {
                let weight: f64 = (start + 1..n.min(k + 4))
                    .map(|i| self.march[i][k + 3 - i])
                    .sum();
                weight * f[k]
            })
            .sum();
        above + boundary
    }

    /// Calls `visit(k, w_k)` with weights such that `Σ w_k f_k ≈ ∫_{q₀}^{q_i} f dq`, the
    /// composite fourth-order rule over each segment up to node `i` (for integrals whose
    /// integrand depends on `i`, like the flash-temperature kernel).
    pub fn partial_weights(&self, i: usize, mut visit: impl FnMut(usize, f64)) {
        for (s, seg) in self.segments.iter().enumerate() {
            if seg.start >= i {
                break;
            }
            let last = seg.end.min(i);
            let n = last - seg.start;
            for local in 0..=n {
                let w = uniform::weight(n, local) * seg.h * self.jacobian[s][local];
                visit(seg.start + local, w);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::tolerance::close;

    /// Integrand with a known antiderivative: a power law plus the steep drop of the contact
    /// area just above the cut-off, `P = erf(c/√(q − q_L))` (the shape of
    /// `erf(1/(2√G))` with `G ∝ q − q_L`), `f = q^{-1.6} + 1e-3 P`.
    fn integrand(q: f64, q_low: f64, c: f64) -> f64 {
        q.powf(-1.6) + 1e-3 * libm::erf(c / (q - q_low).sqrt())
    }

    /// `∫₀^x erf(c/√y) dy = x erf(c/√x) + (2c/√π)√x e^{−c²/x} − 2c² erfc(c/√x)` (by parts).
    fn antiderivative(q: f64, q_low: f64, c: f64) -> f64 {
        let x = q - q_low;
        let r = c / x.sqrt();
        let erf_part = x * libm::erf(r)
            + 2.0 * c / std::f64::consts::PI.sqrt() * x.sqrt() * (-r * r).exp()
            - 2.0 * c * c * libm::erfc(r);
        -q.powf(-0.6) / 0.6 + 1e-3 * erf_part
    }

    #[test]
    fn march_and_partial_weights_integrate_to_fourth_order_accuracy() {
        let (q_low, c) = (1e3, 1e-2); // P drops at q − q_L ~ 1e-4, i.e. 1e-7 q_L
        let grid = ScaleGrid::new(q_low, 1e7, &[5e4], GridOptions::default());
        let q = grid.wavevectors();
        let f: Vec<f64> = q.iter().map(|&x| integrand(x, q_low, c)).collect();
        // Errors relative to the whole integral: the first steps (trapezoid, quadratic) carry
        // a larger relative error on their own tiny values, which is harmless.
        let total = antiderivative(1e7, q_low, c) - antiderivative(q[0], q_low, c);
        let mut march = 0.0;
        for i in 1..grid.len() {
            let (before, own) = grid.march_step_split(&f, i);
            assert!((before + own * f[i] - grid.march_step(&f, i)).abs() <= 1e-14 * total);
            march += grid.march_step(&f, i);
            let exact = antiderivative(q[i], q_low, c) - antiderivative(q[0], q_low, c);
            assert!(
                (march - exact).abs() < 1e-5 * total,
                "march to node {i}: {march} vs {exact}"
            );
            let mut partial = 0.0;
            grid.partial_weights(i, |k, w| partial += w * f[k]);
            assert!(
                (partial - exact).abs() < 1e-5 * total,
                "weights to node {i}: {partial} vs {exact}"
            );
        }
        assert!(close(march, total, 1e-5), "{march} vs {total}");
        // the weighted sum and the running sum from any node are the march's steps from it
        let mut running = vec![0.0; grid.len()];
        for start in [0, 1, 2, 3, 10, 57, grid.len() - 2] {
            let steps: f64 = (start + 1..grid.len())
                .map(|i| grid.march_step(&f, i))
                .sum();
            let from = grid.integral_from(&f, start);
            assert!(
                (from - steps).abs() <= 1e-13 * total,
                "from {start}: {from} vs {steps}"
            );
            grid.cumulative_from(&f, start, 1.5, &mut running);
            let mut expected = 1.5;
            for (i, running) in running.iter().enumerate().skip(start + 1) {
                expected += grid.march_step(&f, i);
                assert!((running - expected).abs() <= 1e-13 * total, "{start}, {i}");
            }
        }
    }

    #[test]
    fn errors_shrink_at_fourth_order() {
        let (q_low, c) = (1e3, 1e-2); // P drops at q − q_L ~ 1e-4, i.e. 1e-7 q_L
        let error = |ppd: f64| {
            let options = GridOptions {
                points_per_decade: ppd,
                near_points_per_decade: ppd / 4.0,
                ..Default::default()
            };
            let grid = ScaleGrid::new(q_low, 1e7, &[], options);
            let f: Vec<f64> = grid
                .wavevectors()
                .iter()
                .map(|&x| integrand(x, q_low, c))
                .collect();
            let exact =
                antiderivative(1e7, q_low, c) - antiderivative(grid.wavevectors()[0], q_low, c);
            (grid.integral(&f) / exact - 1.0).abs()
        };
        let (e1, e2) = (error(16.0), error(32.0));
        assert!(e1 / e2 > 10.0, "errors {e1} and {e2}");
    }
}
