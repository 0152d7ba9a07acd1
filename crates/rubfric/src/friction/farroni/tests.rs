//! Tests of the Farroni-Russo-Timpone model against independent values: Hertz and
//! Westergaard limits, quadratures of the Westergaard pressure, the periodic-Flamant field of
//! `contact::westergaard`, closed forms of the energy balance, the literal volume grid, and
//! the seed's trends.

use super::field::{
    cached_table, gammas_direct, harmonic_square_sum, mean_square_pressure, plane_stress,
    pressure_harmonics, FieldSetup, GammaTable, LateralMean, MAX_HARMONICS, RHO_MIN,
};
use super::model::{Evaluation, FarroniModel, FarroniOptions, ModulusRule};
use super::reference::{DepthNodes, VolumeGrid};
use crate::contact::westergaard::{SlidingWavyField, WavySurface};
use crate::friction::{Conditions, FrictionError, FrictionModel};
use crate::material::{ComplexModulus, Compound, KelvinPerDecade, ModulusModel};
use crate::numerics::quadrature::{adaptive, AdaptiveOptions};
use std::f64::consts::PI;
use std::sync::Arc;

/// A modulus independent of frequency (`E'`, `E''` fixed): the closed forms' setting.
#[derive(Debug)]
struct Flat(ComplexModulus);

impl ModulusModel for Flat {
    fn modulus(&self, _omega: f64) -> ComplexModulus {
        self.0
    }
    fn relaxed_modulus(&self) -> f64 {
        self.0.storage
    }
    fn unrelaxed_modulus(&self) -> f64 {
        self.0.storage
    }
    fn describe(&self) -> String {
        "flat".into()
    }
}

fn flat_compound(storage: f64, loss: f64) -> Compound {
    Compound::new(
        "flat",
        Arc::new(Flat(ComplexModulus::new(storage, loss))),
        Arc::new(KelvinPerDecade::new(8.0, 313.15).unwrap()),
        0.5,
    )
    .unwrap()
}

const LAMBDA: f64 = 5e-3;
const AMPLITUDE: f64 = 1e-4;
const T40: f64 = 313.15;

fn model(compound: Compound, options: FarroniOptions) -> FarroniModel {
    FarroniModel::new(compound, LAMBDA, AMPLITUDE, options).unwrap()
}

/// `p*` of the flat compound (ν = 0.5).
fn p_star(storage: f64, loss: f64) -> f64 {
    let e = (storage * storage + loss * loss).sqrt();
    PI * e / 0.75 * AMPLITUDE / LAMBDA
}

/// Eq. 9 at small load is Hertz's line contact `N² = 4pλR/(πE_c)` (relative difference
/// `P/6` from `arcsin`), and `N = λ/2` from `p*` on; Fig. 12: N grows as √F, concave,
/// saturating at λ/2.
#[test]
fn half_length_has_the_hertz_limit_and_saturates_at_half_the_wavelength() {
    let m = model(flat_compound(1e7, 2e6), FarroniOptions::default());
    let e = (1e14f64 + 4e12).sqrt();
    let ps = p_star(1e7, 2e6);
    let e_c = e / 0.75;
    let r = m.apex_radius();
    assert!((r - LAMBDA * LAMBDA / (4.0 * PI * PI * AMPLITUDE)).abs() < 1e-15);
    for ratio in [1e-8, 1e-6, 1e-4] {
        let p = ratio * ps;
        let n = m.contact(e, p).unwrap().half_width;
        let hertz = (4.0 * p * LAMBDA * r / (PI * e_c)).sqrt();
        assert!(
            (n / hertz - 1.0).abs() < ratio,
            "P = {ratio}: {n} vs {hertz}"
        );
    }
    for ratio in [1.0, 1.5, 4.0] {
        let c = m.contact(e, ratio * ps).unwrap();
        assert_eq!(c.half_width, 0.5 * LAMBDA);
        assert_eq!(c.contact_fraction, 1.0);
    }
    // Fig. 12: load F = p λ²; N(4F)/N(F) → 2 at small loads (N ∝ √F), N rising with F and
    // reaching λ/2 at p* (Westergaard's N = (λ/π) arcsin √(p/p*) rises slightly faster than
    // √F before it closes)
    let n_at = |ratio: f64| m.contact(e, ratio * ps).unwrap().half_width;
    assert!((n_at(4e-6) / n_at(1e-6) - 2.0).abs() < 1e-5);
    let mut previous = 0.0;
    for ratio in [1e-4, 0.01, 0.05, 0.15, 0.25, 0.6, 0.9, 0.999, 1.0] {
        let n = n_at(ratio);
        assert!(n > previous && n <= 0.5 * LAMBDA, "{ratio}: {n}");
        previous = n;
    }
    assert_eq!(previous, 0.5 * LAMBDA);
}

/// The Legendre form of the pressure harmonics against the published closed forms of the
/// first three, against quadrature of the Westergaard pressure of `contact::westergaard`,
/// and Parseval's identity against the quadrature of `p²`.
#[test]
fn pressure_series_matches_closed_forms_quadrature_and_parseval() {
    let surface = WavySurface::new(1e7, 1.0, 0.01).unwrap();
    let ps = surface.full_contact_pressure();
    for ratio in [0.001, 0.0955, 0.3, 0.5, 0.8, 0.999] {
        let pis = pressure_harmonics(ratio, 3);
        let closed = [
            ratio * (2.0 - ratio),
            2.0 * ratio * (1.0 - ratio).powi(2),
            ratio * (1.0 - ratio).powi(2) * (2.0 - 5.0 * ratio),
        ];
        for (n, (a, b)) in pis.iter().zip(closed).enumerate() {
            assert!(
                (a - b).abs() < 1e-13,
                "P = {ratio}, n = {}: {a} vs {b}",
                n + 1
            );
        }
        let c = surface.contact(ratio * ps).unwrap();
        let pis = pressure_harmonics(ratio, 24);
        let options = AdaptiveOptions {
            absolute: 1e-13 * ps,
            relative: 1e-12,
            max_intervals: 4000,
        };
        for n in [1, 2, 5, 11, 24] {
            let k = 2.0 * PI * n as f64;
            let direct = 2.0
                * adaptive(
                    |x| c.pressure(x) * (k * x).cos(),
                    -c.half_width,
                    c.half_width,
                    options,
                )
                .unwrap()
                .value;
            assert!(
                (pis[n - 1] * ps - direct).abs() < 1e-9 * ps,
                "P = {ratio}, n = {n}: {} vs {direct}",
                pis[n - 1] * ps
            );
        }
        // Parseval: Σ π_n² = 2(⟨p²⟩ − p²)/p*², ⟨p²⟩ by quadrature and in closed form
        let mean_sq = adaptive(
            |x| c.pressure(x).powi(2),
            -c.half_width,
            c.half_width,
            options,
        )
        .unwrap()
        .value;
        let alpha = ratio.sqrt().asin();
        assert!((mean_square_pressure(alpha) * ps * ps - mean_sq).abs() < 1e-10 * ps * ps);
        let parseval = 2.0 * (mean_sq / (ps * ps) - ratio * ratio);
        let sum: f64 = pressure_harmonics(ratio, 200_000)
            .iter()
            .map(|x| x * x)
            .sum();
        assert!(
            (sum - parseval).abs() < 1e-6 * parseval,
            "P = {ratio}: {sum} vs {parseval}"
        );
        assert!((harmonic_square_sum(ratio) - parseval).abs() < 1e-10 * parseval);
    }
    // at P = 1/2: Σ π_n² = 2/π; in full contact π_1 = 1, the rest 0
    assert!((harmonic_square_sum(0.5) - 2.0 / PI).abs() < 1e-14);
    assert_eq!(pressure_harmonics(1.5, 3), vec![1.0, 0.0, 0.0]);
}

/// The harmonic plane field against the periodic-Flamant quadrature of
/// `contact::westergaard::SlidingWavyField` (an independent construction), with and
/// without friction, below the surface layer.
#[test]
fn plane_field_matches_the_westergaard_sliding_field() {
    let surface = WavySurface::new(1e7, 1.0, 0.01).unwrap();
    let ps = surface.full_contact_pressure();
    for (ratio, friction) in [(0.0955, 0.0), (0.3, 0.5), (0.7, 0.3), (1.4, 0.5)] {
        let c = surface.contact(ratio * ps).unwrap();
        let field = SlidingWavyField::new(c, friction).unwrap();
        let pis = pressure_harmonics(ratio, 6000);
        for (x, z) in [
            (0.0, 0.02),
            (0.07, 0.05),
            (-0.21, 0.011),
            (0.43, 0.3),
            (-0.05, 0.15),
        ] {
            let k = 2.0 * PI;
            let (xx, zz) = plane_stress(&pis, ratio, LateralMean::Confined, friction, k * x, k * z);
            let s = field.stress(x, z).unwrap();
            assert!(
                (xx * ps - s.xx).abs() < 1e-6 * ps && (zz * ps - s.zz).abs() < 1e-6 * ps,
                "P = {ratio}, K = {friction}, ({x}, {z}): ({xx}, {zz}) p* vs ({}, {}) p*",
                s.xx / ps,
                s.zz / ps
            );
        }
    }
}

/// The 2-D energy balance: the literal grid's plane value (fields from the Flamant
/// quadrature, Eq. 7 summed on nodes) and the fast path against
/// `μ_plane = 3(1+K²)/(4p) Σ P_n² E''/|E|²` (flat modulus), and in full contact the exact
/// viscoelastic friction of a rigid sinusoid `(k Ra)² E''/(4(1−ν²)p)`.
#[test]
fn plane_energy_balance_matches_the_closed_forms() {
    let (e1, e2) = (1e7, 3e6);
    let g = e2 / (e1 * e1 + e2 * e2);
    let ps = p_star(e1, e2);
    let deep = 3.0 * LAMBDA; // e^{−2kt} = 4e-17
    let k = 2.0 * PI / LAMBDA;
    for (ratio, friction) in [(0.3, 0.0), (0.5, 0.5), (2.0, 0.0), (2.0, 0.5)] {
        let p = ratio * ps;
        let closed = if ratio >= 1.0 {
            3.0 * (1.0 + friction * friction) / (4.0 * p) * ps * ps * g
        } else {
            3.0 * (1.0 + friction * friction) / (4.0 * p) * harmonic_square_sum(ratio) * ps * ps * g
        };
        if ratio >= 1.0 && friction == 0.0 {
            let exact = (k * AMPLITUDE).powi(2) * e2 / (4.0 * 0.75 * p);
            assert!((closed / exact - 1.0).abs() < 1e-12, "{closed} vs {exact}");
        }
        let c = Conditions::new(0.1, T40, p);
        let fast = model(
            flat_compound(e1, e2),
            FarroniOptions {
                tread_thickness: deep,
                kuznetsov_k: friction,
                ..FarroniOptions::default()
            },
        )
        .state(&c)
        .unwrap();
        assert!(
            (fast.mu_plane / closed - 1.0).abs() < 1e-12,
            "fast P = {ratio} K = {friction}: {} vs {closed}",
            fast.mu_plane
        );
        let grid = model(
            flat_compound(e1, e2),
            FarroniOptions {
                tread_thickness: deep,
                kuznetsov_k: friction,
                evaluation: Evaluation::Grid(VolumeGrid {
                    nx: 256,
                    ny: 16,
                    depth: DepthNodes::Graded {
                        order: 6,
                        per_octave: 1,
                    },
                }),
                ..FarroniOptions::default()
            },
        )
        .state(&c)
        .unwrap();
        let error = grid.mu_plane / closed - 1.0;
        eprintln!("plane energy balance P = {ratio}, K = {friction}: grid {error:.2e}");
        assert!(
            error.abs() < 1e-4,
            "grid P = {ratio} K = {friction}: {error:e}"
        );
    }
}

/// No loss, no friction; any loss, positive friction.
#[test]
fn an_elastic_compound_dissipates_nothing() {
    let c = Conditions::new(0.1, T40, 0.2 * p_star(1e7, 0.0));
    let elastic = model(flat_compound(1e7, 0.0), FarroniOptions::default())
        .state(&c)
        .unwrap();
    assert_eq!((elastic.mu, elastic.mu_plane), (0.0, 0.0));
    let lossy = model(flat_compound(1e7, 1e5), FarroniOptions::default())
        .state(&c)
        .unwrap();
    assert!(lossy.mu > 0.0 && lossy.mu_plane > 0.0);
}

/// Velocity enters only through `ω`: `μ(v, T) = μ(a_T v, T_ref)` (sbr_tread, no vertical
/// shift), and with a flat modulus the fundamental and harmonic rules agree.
#[test]
fn friction_obeys_time_temperature_superposition() {
    let compound = crate::material::builtin::compound("sbr_tread").unwrap();
    let t_ref = compound.reference_temperature();
    let m = FarroniModel::new(
        compound.clone(),
        LAMBDA,
        AMPLITUDE,
        FarroniOptions::default(),
    )
    .unwrap();
    for (v, t) in [(1e-3, T40), (0.3, 273.15), (1e-2, 353.15)] {
        let mt = compound.at_temperature(t).unwrap();
        assert_eq!(mt.vertical_factor(), 1.0);
        let a_t = mt.shift_factor();
        let here = m.evaluate(&Conditions::new(v, t, 2e5)).unwrap();
        let there = m.evaluate(&Conditions::new(a_t * v, t_ref, 2e5)).unwrap();
        assert!(
            (here.mu / there.mu - 1.0).abs() < 1e-9,
            "v {v} T {t}: {} vs {}",
            here.mu,
            there.mu
        );
    }
    let c = Conditions::new(0.1, T40, 0.3 * p_star(1e7, 2e6));
    let harmonic = model(flat_compound(1e7, 2e6), FarroniOptions::default())
        .state(&c)
        .unwrap();
    let fundamental = model(
        flat_compound(1e7, 2e6),
        FarroniOptions {
            modulus: ModulusRule::Fundamental,
            ..FarroniOptions::default()
        },
    )
    .state(&c)
    .unwrap();
    assert!((harmonic.mu / fundamental.mu - 1.0).abs() < 1e-12);
}

/// The fast path's rows of the depth table (one cell located for every harmonic) give each
/// harmonic's own interpolant bit for bit, across the table and at its ends.
#[test]
fn depth_table_rows_equal_the_per_harmonic_interpolants() {
    let setup = FieldSetup {
        friction: 0.0,
        depth: 2.0 * PI * 8e-3 / LAMBDA,
        lateral: LateralMean::Confined,
    };
    let table = cached_table(&setup).unwrap();
    let (lo, hi) = ((PI * RHO_MIN).ln(), (0.5 * PI).ln());
    for i in 0..=400 {
        let ln_alpha = lo + (hi - lo) * i as f64 / 400.0;
        let row = table.row(ln_alpha).unwrap();
        for n in 1..=MAX_HARMONICS {
            assert_eq!(
                row.gamma(n),
                table.gamma(n, ln_alpha),
                "n = {n}, ln α = {ln_alpha}"
            );
        }
    }
    assert!(table.row(lo - 1e-12).is_none() && table.row(hi + 1e-12).is_none());
}

/// The fast path's blocked harmonic sum (weights at nodes, quadratic between, `π_n²` exact)
/// against the plain sum over every harmonic, over the whole partial-contact range (from
/// the range's edge `N/λ = RHO_MIN`, 1 kPa and below on sbr_tread, to `P → 1`) and in full
/// contact, for both moduli rules, with and without friction and lateral mean; the same
/// harmonic count (to one), and `μ`, `μ_plane` within 1e-4, a tenth of the fast path's contract
/// against the volume grid (worst measured: see docs/validation.md).
#[test]
fn blocked_harmonic_sum_matches_every_harmonic() {
    use super::model::HarmonicSum;
    let sbr = crate::material::builtin::compound("sbr_tread").unwrap();
    let (mut worst, mut worst_at, mut points) = (0.0, String::new(), 0);
    for (friction, lateral, modulus) in [
        (0.0, LateralMean::Confined, ModulusRule::Harmonic),
        (0.5, LateralMean::Free, ModulusRule::Harmonic),
        (0.3, LateralMean::Confined, ModulusRule::Fundamental),
    ] {
        let m = model(
            sbr.clone(),
            FarroniOptions {
                kuznetsov_k: friction,
                lateral_mean: lateral,
                modulus,
                ..FarroniOptions::default()
            },
        );
        for (v, t) in [(0.01, T40), (1e-4, 293.15), (3.0, 353.15), (0.1, 263.15)] {
            let mt = sbr.at_temperature(t).unwrap();
            let e = mt.modulus(2.0 * PI * v / LAMBDA).magnitude();
            let ps = m.contact(e, 1.0).unwrap().full_contact_pressure;
            // N/λ from just inside the range's edge to 0.4999 (log-spaced), then full contact
            let mut ratios: Vec<f64> = (0..=48)
                .map(|i| {
                    let rho = RHO_MIN * (1.0 + 1e-9) * (0.4999 / RHO_MIN).powf(i as f64 / 48.0);
                    (PI * rho).sin().powi(2)
                })
                .collect();
            ratios.extend([1.0, 2.5]);
            for ratio in ratios {
                let c = Conditions::new(v, t, ratio * ps);
                let every = m.state_summed(&c, HarmonicSum::Every).unwrap();
                let blocked = m.state_summed(&c, HarmonicSum::Blocked).unwrap();
                // the recurrence's coefficients are tabulated on the blocked path, so its
                // rounding may move the stop of the square sum by one harmonic
                assert!(
                    every.harmonics.abs_diff(blocked.harmonics) <= 1,
                    "P = {ratio}: {} vs {} harmonics",
                    every.harmonics,
                    blocked.harmonics
                );
                let error = (blocked.mu / every.mu - 1.0)
                    .abs()
                    .max((blocked.mu_plane / every.mu_plane - 1.0).abs());
                if error > worst {
                    worst = error;
                    worst_at = format!(
                        "K {friction} {lateral:?} {modulus:?} v {v} T {t} P {ratio:.3e} \
                         (N/lambda {:.4}, {} harmonics): mu {:e} vs {:e}, plane {:e} vs {:e}",
                        every.contact.half_width / LAMBDA,
                        every.harmonics,
                        blocked.mu,
                        every.mu,
                        blocked.mu_plane,
                        every.mu_plane
                    );
                }
                points += 1;
            }
        }
    }
    eprintln!("blocked vs every harmonic: worst {worst:.2e} over {points} points, at {worst_at}");
    assert!(worst < 1e-4, "{worst:e} at {worst_at}");
    // the 1 kPa point of the bench (40 C, 1 cm/s) is inside the range covered above
    let m = model(sbr, FarroniOptions::default());
    let c = Conditions::new(0.01, T40, 1e3);
    let every = m.state_summed(&c, HarmonicSum::Every).unwrap();
    let blocked = m.state(&c).unwrap();
    assert!(every.contact.half_width / LAMBDA < 0.013 && every.harmonics > 400);
    let error = (blocked.mu / every.mu - 1.0).abs();
    assert!(error < 1e-4, "1 kPa: {error:e}");
    eprintln!(
        "blocked vs every harmonic at 1 kPa (N/lambda {:.4}, {} harmonics): {error:.2e}",
        every.contact.half_width / LAMBDA,
        every.harmonics
    );
}

/// The depth-integral table against the direct integrals between its nodes.
#[test]
fn depth_table_matches_the_direct_integrals() {
    let setup = FieldSetup {
        friction: 0.3,
        depth: 2.0 * PI * 8e-3 / LAMBDA,
        lateral: LateralMean::Confined,
    };
    let table = GammaTable::build(&setup).unwrap();
    let mut worst: f64 = 0.0;
    for rho in [0.013, 0.047, 0.123, 0.31, 0.47] {
        let alpha = PI * rho;
        let ratio = alpha.sin().powi(2);
        let direct = gammas_direct(ratio, &setup, MAX_HARMONICS);
        // weighted as in μ: n π_n² γ_n over the harmonics the point keeps
        let pis = pressure_harmonics(ratio, MAX_HARMONICS);
        let (mut a, mut b) = (0.0, 0.0);
        for n in 1..=MAX_HARMONICS {
            let w = n as f64 * pis[n - 1].powi(2);
            a += w * table.gamma(n, alpha.ln());
            b += w * direct[n - 1];
        }
        let error = (a / b - 1.0).abs();
        worst = worst.max(error);
        eprintln!("depth table N/lambda = {rho}: weighted sum error {error:.2e}");
    }
    assert!(worst < 2e-4, "{worst}");
}

/// The fast path against the literal volume (fields from the Flamant quadrature, 3-D
/// stresses node by node, per-harmonic lag per x line) on a refined grid within 1e-3; the
/// seed's 200 × 200 × 50 grid's own error is reported.
#[test]
fn fast_path_matches_the_reference_volume() {
    let compound = crate::material::builtin::compound("sbr_tread").unwrap();
    let refined = VolumeGrid {
        nx: 512,
        ny: 256,
        depth: DepthNodes::Graded {
            order: 6,
            per_octave: 6,
        },
    };
    let half = VolumeGrid {
        nx: 256,
        ny: 128,
        depth: DepthNodes::Graded {
            order: 6,
            per_octave: 3,
        },
    };
    for (v, p, friction, lateral) in [
        (0.01, 2e5, 0.0, LateralMean::Confined),
        (1.0, 4e5, 0.5, LateralMean::Free),
        (1e-4, 3e6, 0.0, LateralMean::Confined),
        (0.03, 1e6, 0.3, LateralMean::Confined),
    ] {
        let options = FarroniOptions {
            kuznetsov_k: friction,
            lateral_mean: lateral,
            ..FarroniOptions::default()
        };
        let at = |evaluation| {
            FarroniModel::new(
                compound.clone(),
                LAMBDA,
                AMPLITUDE,
                FarroniOptions {
                    evaluation,
                    ..options
                },
            )
            .unwrap()
            .state(&Conditions::new(v, T40, p))
            .unwrap()
        };
        let fast = at(Evaluation::Fast);
        let reference = at(Evaluation::Grid(refined));
        let paper = at(Evaluation::Grid(VolumeGrid::PAPER));
        let coarser = at(Evaluation::Grid(half));
        let error = fast.mu / reference.mu - 1.0;
        let plane = fast.mu_plane / reference.mu_plane - 1.0;
        eprintln!(
            "v {v} p {p} K {friction} {lateral:?}: N/lambda {:.4}, mu {:.5e}, plane {:.5e}; \
             fast vs refined {error:.2e} (plane {plane:.2e}); half-refined grid vs refined {:.2e}; \
             paper grid vs refined {:.2e} (plane {:.2e})",
            fast.contact.half_width / LAMBDA,
            fast.mu,
            fast.mu_plane,
            coarser.mu / reference.mu - 1.0,
            paper.mu / reference.mu - 1.0,
            paper.mu_plane / reference.mu_plane - 1.0
        );
        assert!(
            error.abs() < 1e-3 && plane.abs() < 1e-3,
            "{error:e} {plane:e}"
        );
    }
}

/// Fig. 17 along p (flat modulus): μ rises as √p in partial contact (the plane value tends
/// to the Hertz-cylinder limit `(2/π) sin δ (N/R)/(1 − ν²)`, with the first correction
/// `−(3π/16) α`, `α = πN/λ`, from the `−p²` of Parseval's sum), peaks below p* and falls in
/// full contact (the plane value exactly as 1/p).
#[test]
fn friction_over_pressure_rises_peaks_below_full_contact_and_falls() {
    let (e1, e2) = (1e7, 2e6);
    let ps = p_star(e1, e2);
    let m = model(flat_compound(e1, e2), FarroniOptions::default());
    let at = |ratio: f64| m.state(&Conditions::new(0.1, T40, ratio * ps)).unwrap();
    let small = at(0.001);
    let sin_delta = e2 / (e1 * e1 + e2 * e2).sqrt();
    let hertz = 2.0 / PI * sin_delta * small.contact.half_width / m.apex_radius() / 0.75;
    let alpha = PI * small.contact.half_width / LAMBDA;
    let first_order = 1.0 - 3.0 * PI / 16.0 * alpha;
    assert!(
        (small.mu_plane / hertz - first_order).abs() < 2.0 * alpha * alpha,
        "{} vs {hertz} (alpha {alpha})",
        small.mu_plane
    );
    // N ∝ √p: the plane value doubles from P to 4P (less its first correction); the 3-D
    // value rises faster, as its scaling functions narrow with the contact
    let (plane_growth, growth) = (at(0.004).mu_plane / small.mu_plane, at(0.004).mu / small.mu);
    let expected = 2.0 * (1.0 - 3.0 * PI / 16.0 * 2.0 * alpha) / (1.0 - 3.0 * PI / 16.0 * alpha);
    eprintln!("P 0.001 to 0.004: mu_plane x {plane_growth:.4}, mu x {growth:.4}");
    assert!(
        (plane_growth / expected - 1.0).abs() < 8.0 * alpha * alpha,
        "{plane_growth}"
    );
    assert!(growth > plane_growth, "mu(4p)/mu(p) = {growth}");
    let ratios: Vec<f64> = (1..=60).map(|i| 0.025 * i as f64).collect();
    let mus: Vec<f64> = ratios.iter().map(|&r| at(r).mu).collect();
    let planes: Vec<f64> = ratios.iter().map(|&r| at(r).mu_plane).collect();
    let argmax = |v: &[f64]| {
        v.iter()
            .enumerate()
            .fold((0, f64::MIN), |b, (i, &x)| if x > b.1 { (i, x) } else { b })
            .0
    };
    let (peak, peak_plane) = (ratios[argmax(&mus)], ratios[argmax(&planes)]);
    eprintln!("flat modulus: mu peaks at p/p* = {peak}, mu_plane at {peak_plane}");
    assert!(peak > 0.1 && peak < 1.0 && peak_plane > 0.1 && peak_plane < 1.0);
    assert!((at(2.0).mu_plane / at(4.0).mu_plane - 2.0).abs() < 1e-12);
    assert!(at(2.0).mu > at(3.0).mu && at(3.0).mu > at(4.0).mu);
}

/// Figs. 6-8 and 11: σ_x concentrated under the crest and decaying with depth over about
/// λ/2π; with K > 0 asymmetric, with tension at the trailing edge `σ_xx(−N, 0) =
/// +2Kp* sin(2πN/λ)` and compression at the leading edge.
#[test]
fn stress_is_concentrated_under_the_crest_with_trailing_edge_tension() {
    let ratio = 0.15;
    let pis = pressure_harmonics(ratio, 20_000);
    let alpha = ratio.sqrt().asin();
    let xi_edge = 2.0 * alpha; // kN
    let field = |friction: f64, xi: f64, zeta: f64| {
        plane_stress(&pis, ratio, LateralMean::Confined, friction, xi, zeta).0
    };
    // K = 0: the deviation from the far field peaks at the crest and decays with depth
    for zeta in [0.05, 0.3, 1.0] {
        let crest = (field(0.0, 0.0, zeta) + ratio).abs();
        for xi in [0.3, 0.8, 1.6, 3.0] {
            assert!(
                (field(0.0, xi, zeta) + ratio).abs() < crest,
                "zeta {zeta}, xi {xi}"
            );
        }
    }
    assert!((field(0.0, 0.0, 2.0) + ratio).abs() < 0.3 * (field(0.0, 0.0, 0.3) + ratio).abs());
    // K = 0.5 at a shallow depth: tension behind the contact, compression ahead
    let friction = 0.5;
    let zeta = 2e-4;
    let expected = 2.0 * friction * xi_edge.sin();
    let trailing = field(friction, -xi_edge, zeta);
    let leading = field(friction, xi_edge, zeta);
    assert!(
        (trailing - expected).abs() < 0.05 * expected,
        "trailing edge {trailing} p* vs {expected}"
    );
    assert!(leading < -0.9 * expected, "leading edge {leading}");
    assert!((field(0.0, -xi_edge, zeta) - field(0.0, xi_edge, zeta)).abs() < 1e-9);
}

/// Fig. 17 along v: at small contacts `μ ∝ sin δ/√|E|` (the Hertz limit), so μ(v) follows
/// the sign of `d ln(sin δ) − ½ d ln|E|` over a doubling of v. With sbr_tread (WLF) at 40 C
/// this is positive on the whole rubbery side (μ rises with v, unlike the seed's compound
/// C1); on the glassy side of the loss peak (−20 C, 1 cm/s to 2 m/s) it is negative and μ
/// falls with v, the seed's trend.
#[test]
fn friction_along_velocity_follows_the_loss_angle_and_stiffening() {
    let compound = crate::material::builtin::compound("sbr_tread").unwrap();
    let m = FarroniModel::new(
        compound.clone(),
        LAMBDA,
        AMPLITUDE,
        FarroniOptions::default(),
    )
    .unwrap();
    let mut falling = 0;
    for (t, p, v) in [
        (T40, 1e5, 1e-5),
        (T40, 1e5, 1e-4),
        (T40, 1e5, 1e-3),
        (T40, 1e5, 1e-2),
        (T40, 1e5, 0.1),
        (T40, 1e5, 1.0),
        (253.15, 1e6, 1e-2),
        (253.15, 1e6, 0.1),
        (253.15, 1e6, 1.0),
    ] {
        let mt = compound.at_temperature(t).unwrap();
        let s0 = m.state(&Conditions::new(v, t, p)).unwrap();
        let s1 = m.state(&Conditions::new(2.0 * v, t, p)).unwrap();
        let omega = 2.0 * PI * v / LAMBDA;
        let (e0, e1) = (mt.modulus(omega), mt.modulus(2.0 * omega));
        let sin = |e: ComplexModulus| e.loss / e.magnitude();
        let drive = (sin(e1) / sin(e0)).ln() - 0.5 * (e1.magnitude() / e0.magnitude()).ln();
        let change = (s1.mu / s0.mu).ln();
        eprintln!(
            "T {t} K, p {p} Pa, v {v}: mu {:.4e}, N/lambda {:.4}, d ln mu over 2v {change:.3}, \
             drive {drive:.3}",
            s0.mu,
            s0.contact.half_width / LAMBDA
        );
        if drive.abs() > 0.02 {
            assert_eq!(
                change > 0.0,
                drive > 0.0,
                "T {t} v {v}: {change} vs {drive}"
            );
        }
        if t == T40 {
            assert!(change > 0.0, "40 C, v {v}: {change}");
        } else if change < 0.0 {
            falling += 1;
        }
    }
    assert!(falling > 0, "no falling branch on the glassy side");
}

/// A contact narrower than the model's range is a status with its reason, not a number.
#[test]
fn a_too_narrow_contact_is_out_of_range() {
    let m = model(flat_compound(3e9, 1e8), FarroniOptions::default());
    match m.evaluate(&Conditions::new(0.1, T40, 1e3)) {
        Err(FrictionError::OutOfRange(reason)) => {
            assert!(reason.contains("N/lambda"), "{reason}")
        }
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

/// The macro-texture comes from the options, the surface's wavy table, a GrETA macro
/// level or a spectrum, and its absence is named.
#[test]
fn texture_rules_of_the_entry() {
    use super::entry::{surface_texture, TextureSource};
    use crate::surface::input::{resolve_surface, SurfaceSpec};
    let greta = resolve_surface(&SurfaceSpec::Builtin("greta_asphalt_b".into())).unwrap();
    let (l, a, src) = surface_texture(&greta).unwrap();
    // seed 001, Table 1, asphalt B: λ_macro = 4.20 mm, Ra = 0.799 mm
    assert_eq!(src, TextureSource::GretaMacro);
    assert!((l - 4.20e-3).abs() < 1e-12 && (a - 0.799e-3).abs() < 1e-12);
    let spectrum = resolve_surface(&SurfaceSpec::Builtin("asphalt_sharp".into())).unwrap();
    let (l, a, src) = surface_texture(&spectrum).unwrap();
    assert_eq!(src, TextureSource::Spectrum);
    let d =
        crate::surface::greta::greta_descriptors(spectrum.require_psd().unwrap().as_ref(), 10.0)
            .unwrap();
    assert_eq!(l, d.macro_wavelength);
    assert!((a - 2f64.sqrt() * d.levels[0].rms_height).abs() < 1e-15);
    let mut none = spectrum.clone();
    none.psd = None;
    none.kluppel = None;
    let e = surface_texture(&none).unwrap_err().to_string();
    assert!(e.contains("wavy"), "{e}");
}
