//! Tests of the Klüppel-Heinrich model against its paper (Klüppel, Müller, Le Gal, Heinrich
//! 2003; issue "Klüppel-Heinrich from its paper"): closed forms, the fast path against the
//! reference path, the published trends of Figs. 6-9 and the magnitude.

use super::model::{KluppelHeinrichModel, KluppelOptions, KluppelState};
use crate::contact::kluppel::KluppelRoughness;
use crate::friction::{Conditions, FrictionError, FrictionModel};
use crate::material::{
    builtin, AdhesionParameters, ComplexModulus, Compound, KluppelAdhesion, ModulusModel, Wlf,
};
use crate::numerics::quadrature::{adaptive, AdaptiveOptions};
use crate::numerics::tolerance::close;
use crate::surface::kluppel::{descriptors_from_psd, hdc_from_psd};
use crate::surface::spectrum::hdc_power_law_integral;
use crate::surface::SelfAffinePsd;
use std::f64::consts::PI;
use std::sync::Arc;

/// The paper's reference temperature (captions of Figs. 5a-7a: "T_ref = 20 C").
const T_REF: f64 = 293.15;

/// The paper's tracks: blunt asphalt (Fig. 6a) and sharp asphalt (Figs. 6b-9a).
fn blunt() -> KluppelRoughness {
    KluppelRoughness::new(2.11, 1.1e-3, 3.59e-3).unwrap()
}
fn sharp() -> KluppelRoughness {
    KluppelRoughness::new(2.14, 0.81e-3, 3.87e-3).unwrap()
}

fn tread() -> Compound {
    builtin::compound("sbr_tread").unwrap()
}

fn model(road: KluppelRoughness, options: KluppelOptions) -> KluppelHeinrichModel {
    KluppelHeinrichModel::new(tread(), road, options).unwrap()
}

/// Velocities of the trend tests: one per decade, 1 µm/s..1 m/s.
fn speeds() -> Vec<f64> {
    (-6..=0).map(|k| 10f64.powi(k)).collect()
}

/// A modulus with constant `E'` and `E''` (not Kramers-Kronig consistent; a test device
/// that makes the spectrum integral a closed form).
#[derive(Debug)]
struct ConstantModulus {
    storage: f64,
    loss: f64,
}

impl ModulusModel for ConstantModulus {
    fn modulus(&self, _omega: f64) -> ComplexModulus {
        ComplexModulus {
            storage: self.storage,
            loss: self.loss,
        }
    }
    fn relaxed_modulus(&self) -> f64 {
        self.storage
    }
    fn unrelaxed_modulus(&self) -> f64 {
        self.storage
    }
    fn describe(&self) -> String {
        "constant".into()
    }
}

fn constant_compound() -> Compound {
    Compound::new(
        "constant",
        Arc::new(ConstantModulus {
            storage: 1e7,
            loss: 3e6,
        }),
        Arc::new(Wlf::new(8.86, 101.6, T_REF).unwrap()),
        0.5,
    )
    .unwrap()
}

/// Eq. 2 as restored, `S(f) = (3−D) ξ⊥² ξ∥ (f ξ∥)^{−(7−2D)}` above `f_min = 1/ξ∥`, carries
/// the profile's variance `σ̃² = C_z(∞)/2` (Eq. 1): quadrature against the HDC's plateau.
#[test]
fn spectrum_variance_is_the_profile_variance() {
    for r in [blunt(), sharp()] {
        let d = r.fractal_dimension();
        let k = (3.0 - d) * r.xi_perp.powi(2) * r.xi_par;
        // f = f_min e^u
        let variance = adaptive(
            |u: f64| k * (-(7.0 - 2.0 * d) * u).exp() * u.exp() / r.xi_par,
            0.0,
            200.0,
            AdaptiveOptions::default(),
        )
        .unwrap()
        .value;
        assert!(close(variance, r.hdc(1.0) / 2.0, 1e-9), "{variance}");
        assert!(close(variance, r.profile_std().powi(2), 1e-9));
    }
}

/// With constant `E''` the hysteresis integral of Eq. 23 is a closed form: for one regime
/// `∫ω S_z dω = S₀ ω_min² (X^{2−β} − 1)/(2−β)` with `S₀ = (3−D) ξ⊥² ξ∥/(2πv)` (Eq. 2 over
/// `2πv`), `β = 7 − 2D`, `X = ω_max/ω_min`; for two regimes the same on each range with
/// the micro range's spectrum continuous in variance. `μ_H = E'' ∫ω S_z dω/(2πσ₀v b⟨z_p⟩)`.
#[test]
fn constant_loss_modulus_gives_the_closed_form() {
    let (d, xp, xl) = (2.14, 0.81e-3, 3.87e-3);
    let lambda = 3.87e-6;
    let e2 = 3e6;
    for road in [sharp(), sharp().with_micro_regime(2.4, 1e-4).unwrap()] {
        let options = KluppelOptions {
            fixed_lambda_min: Some(lambda),
            ..KluppelOptions::default()
        };
        let m = KluppelHeinrichModel::new(constant_compound(), road, options).unwrap();
        for v in [1e-3, 0.3, 10.0] {
            let s = m.state(&Conditions::new(v, T_REF, 2e5)).unwrap();
            let (w_min, w_max) = (2.0 * PI * v / xl, 2.0 * PI * v / lambda);
            let range = |s0: f64, w0: f64, beta: f64, a: f64, b: f64| {
                s0 * w0.powf(beta) * (b.powf(2.0 - beta) - a.powf(2.0 - beta)) / (2.0 - beta)
            };
            let s0 = (3.0 - d) / (2.0 * PI) * xp * xp * xl / v;
            let beta = 7.0 - 2.0 * d;
            let (total, micro) = match road.micro {
                None => (range(s0, w_min, beta, w_min, w_max), 0.0),
                Some((lc, hm)) => {
                    let w_c = 2.0 * PI * v / lc;
                    let macro_part = range(s0, w_min, beta, w_min, w_c);
                    let cz_c = xp * xp * (lc / xl).powf(2.0 * (3.0 - d));
                    let s0m = hm * cz_c / w_c;
                    let micro = range(s0m, w_c, 1.0 + 2.0 * hm, w_c, w_max);
                    (macro_part + micro, micro)
                }
            };
            let prefactor = 1.0 / (2.0 * PI * 2e5 * v * 50.0 * s.contact.mean_penetration);
            assert!(
                close(s.mu_hysteresis, prefactor * e2 * total, 1e-9),
                "v={v}: {} vs {}",
                s.mu_hysteresis,
                prefactor * e2 * total
            );
            assert!(close(s.mu_hysteresis_micro, prefactor * e2 * micro, 1e-9) || micro == 0.0);
        }
    }
}

/// `⟨z_p⟩ = σ̃_s F₁(t_s)/F₀(t_s)`: the mean of `z − d_s` over the summits in contact, by
/// quadrature of the truncated Gaussian; and Eq. 8 round-trips: the stress rebuilt from the
/// state's `t_s` is the load.
#[test]
fn penetration_and_stress_round_trip() {
    let m = model(sharp(), KluppelOptions::default());
    for (v, p) in [(1e-4, 1e5), (1e-2, 3e5), (1.0, 6e5)] {
        let s = m.state(&Conditions::new(v, T_REF, p)).unwrap().contact;
        let sd = m.surface().summit_height_std;
        let d = s.summit_separation * sd;
        let phi = |z: f64| (-(z / sd).powi(2) / 2.0).exp();
        let o = AdaptiveOptions::default();
        let num = adaptive(|z| (z - d) * phi(z), d, 14.0 * sd, o)
            .unwrap()
            .value;
        let den = adaptive(phi, d, 14.0 * sd, o).unwrap().value;
        assert!(close(s.mean_penetration, num / den, 1e-6));
        let at = tread().at_temperature(T_REF).unwrap().modulus(s.omega_min);
        let e_star = at.storage.hypot(at.loss) / 0.75;
        let f32 =
            crate::contact::greenwood_williamson::gw_function(1.5, s.summit_separation).unwrap();
        assert!(close(
            m.surface().stress_prefactor() * e_star * f32,
            p,
            1e-6
        ));
    }
}

/// The fast path (tables, Gauss-Legendre) agrees with the reference path (direct modulus,
/// quadrature GW functions, adaptive quadrature) for the tread compound on both tracks.
#[test]
fn fast_path_matches_reference() {
    for road in [
        blunt(),
        sharp(),
        sharp().with_micro_regime(2.35, 2e-4).unwrap(),
    ] {
        let m = model(road, KluppelOptions::default());
        for (v, t, p) in [
            (1e-4, 273.15, 1e5),
            (1e-2, T_REF, 3e5),
            (1.0, T_REF, 6e5),
            (1.0, 313.15, 3e5),
        ] {
            let c = Conditions::new(v, t, p);
            let fast = m.state(&c).unwrap();
            let slow = m.evaluate_reference(&c).unwrap();
            for (name, a, b) in [
                ("mu_H", fast.mu_hysteresis, slow.mu_hysteresis),
                (
                    "lambda_min",
                    fast.contact.lambda_min,
                    slow.contact.lambda_min,
                ),
                ("area", fast.contact.area_ratio, slow.contact.area_ratio),
                (
                    "z_p",
                    fast.contact.mean_penetration,
                    slow.contact.mean_penetration,
                ),
                ("slope", fast.contact_slope, slow.contact_slope),
            ] {
                assert!(close(a, b, 2e-5), "{name} at v={v} T={t} p={p}: {a} vs {b}");
            }
        }
    }
}

fn states(m: &KluppelHeinrichModel, v: f64, t: f64, loads: &[f64]) -> Vec<KluppelState> {
    loads
        .iter()
        .map(|&p| m.state(&Conditions::new(v, t, p)).unwrap())
        .collect()
}

/// Fig. 6a: on the blunt asphalt the paper's μ_H *rises* with load 0.1 → 0.3 → 0.6 MPa.
/// **Not obtained**: with Gaussian heights (all that D, ξ⊥, ξ∥ carry) μ_H falls with load on
/// this track as on the sharp one. Asserted here is what is measured and why: the spectrum
/// integral `J = 2π μ_H σ₀ v ⟨δ⟩` does rise with load (λ_min falls, the band widens), but
/// less than `σ₀ ⟨z_p⟩`, so μ_H falls. The paper ties the sign of the load dependence to the
/// shape of the measured height distribution (its Eq. 5 and the text below it: Gaussian
/// heights give a nearly load-independent GW friction, other shapes either sign); the
/// blunt track's distribution (its Fig. 3) is not among the descriptors. The two other
/// readings of Eqs. 23-25: `no_reading_of_eqs_23_to_25_gives_opposite_signs_with_gaussian_heights`.
#[test]
fn fig6a_rise_with_load_is_not_obtained_with_gaussian_heights() {
    let m = model(blunt(), KluppelOptions::default());
    let loads = [1e5, 3e5, 6e5];
    for v in [1e-4, 1e-3, 1e-2, 1e-1, 1.0] {
        let s = states(&m, v, T_REF, &loads);
        let mu: Vec<f64> = s.iter().map(|s| s.mu_hysteresis).collect();
        let j: Vec<f64> = s
            .iter()
            .zip(loads)
            .map(|(s, p)| 2.0 * PI * s.mu_hysteresis * p * v * 50.0 * s.contact.mean_penetration)
            .collect();
        let load: Vec<f64> = s
            .iter()
            .zip(loads)
            .map(|(s, p)| p * s.contact.mean_penetration)
            .collect();
        eprintln!(
            "blunt v {v}: mu_H {mu:.4?}, J ratio {:.3}, sigma0 z_p ratio {:.3}",
            j[2] / j[0],
            load[2] / load[0]
        );
        assert!(mu[1] < mu[0] && mu[2] < mu[1], "v = {v}: {mu:?}");
        assert!(j[1] > j[0] && j[2] > j[1], "v = {v}: {j:?}");
        assert!(j[2] / j[0] < load[2] / load[0]);
    }
    // the affine factor (Fig. 8 also uses s = 1.2) and z_max do not change the sign
    for (s, h) in [(1.0, 3.0), (1.2, 3.0), (1.1, 2.0), (1.1, 5.0)] {
        let m = model(
            blunt(),
            KluppelOptions {
                affine_factor: s,
                max_height: h,
                ..KluppelOptions::default()
            },
        );
        let mu: Vec<f64> = states(&m, 1e-2, T_REF, &loads)
            .iter()
            .map(|s| s.mu_hysteresis)
            .collect();
        eprintln!("blunt s {s} z_max {h} sigma: mu_H {mu:.4?}");
        assert!(mu[2] < mu[0], "s {s}, z_max {h}: {mu:?}");
    }
}

/// Figs. 6a and 6b together under the two other readings of Eqs. 23-25 (model.rs, "Open"),
/// computed here from the model's contact state and its spectrum integral `J`: with `⟨δ⟩`
/// in Eq. 23's numerator, as printed, and a load-independent strain length `L` (`ε = z/L`;
/// the sign does not depend on `L`, here `ξ⊥`),
/// (B) Eq. 24's `⟨z_p⟩ = σ̃ F₁(d/σ̃)` gives `μ_H ∝ F₁(d/σ̃) J/(|E*(ω_min)| F_{3/2}(d_s/σ̃_s))`,
/// Eq. 5's ratio: it *falls* slightly with load on both tracks (Gaussian heights);
/// (C) the review's Eq. 29, `⟨z_p⟩ = π ξ∥ σ₀/E'(ω_min)`, gives `μ_H ∝ J/E'(ω_min)`, which
/// *rises* with `J` on both. No reading gives the figures' opposite signs with the
/// Gaussian heights that three descriptors imply (validation.md, table of the readings).
#[test]
fn no_reading_of_eqs_23_to_25_gives_opposite_signs_with_gaussian_heights() {
    use crate::contact::greenwood_williamson::gw_function;
    let loads = [1e5, 3e5, 6e5];
    let b = 50.0;
    for (name, road) in [("blunt", blunt()), ("sharp", sharp())] {
        let m = model(road, KluppelOptions::default());
        let storage = |w: f64| tread().at_temperature(T_REF).unwrap().modulus(w).storage;
        for v in [1e-4, 1e-3, 1e-2, 1e-1, 1.0] {
            let (mut eq24, mut eq29) = (Vec::new(), Vec::new());
            for (s, p) in states(&m, v, T_REF, &loads).iter().zip(loads) {
                let c = s.contact;
                let j = 2.0 * PI * s.mu_hysteresis * p * v * b * c.mean_penetration;
                let per_strain = j / (2.0 * PI * p * v * road.xi_perp.powi(2));
                let zp_24 = road.profile_std() * gw_function(1.0, c.profile_separation).unwrap();
                let zp_29 = PI * road.xi_par * p / storage(c.omega_min);
                eq24.push(b * zp_24 * per_strain);
                eq29.push(b * zp_29 * per_strain);
            }
            eprintln!("{name} v {v}: (B) Eq. 24 {eq24:.4?}, (C) Eq. 29 {eq29:.4?}");
            assert!(
                eq24[1] < eq24[0] && eq24[2] < eq24[1],
                "{name} v {v}: {eq24:?}"
            );
            assert!(
                eq29[1] > eq29[0] && eq29[2] > eq29[1],
                "{name} v {v}: {eq29:?}"
            );
            // (B) stays within 20 % over the sixfold load: Eq. 5's Gaussian near-constancy
            assert!(eq24[2] / eq24[0] > 0.8, "{name} v {v}: {eq24:?}");
        }
    }
}

/// Fig. 6b: on the sharp asphalt μ_H falls with load ("while on the sharp track it
/// decreases with increasing load").
#[test]
fn fig6b_sharp_asphalt_falls_with_load() {
    let m = model(sharp(), KluppelOptions::default());
    for v in speeds() {
        let s = states(&m, v, T_REF, &[1e5, 3e5, 6e5]);
        let mu: Vec<f64> = s.iter().map(|s| s.mu_hysteresis).collect();
        assert!(mu[1] < mu[0] && mu[2] < mu[1], "v = {v}: {mu:?}");
    }
}

/// Fig. 7a: with λ_min fixed at the four values of its legend (1.3, 1.9, 3.9, 7.8 µm, all
/// 2.7-3.5 decades below ξ∥ = 3.87 mm) μ_H is "nearly unchanged" on the sharp asphalt at
/// 0.3 MPa: the four curves lie within 15 % of each other at every speed.
#[test]
fn fig7a_mu_nearly_unchanged_with_lambda_min_far_below_xi() {
    let mu = |lambda: f64, v: f64| {
        let options = KluppelOptions {
            fixed_lambda_min: Some(lambda),
            ..KluppelOptions::default()
        };
        model(sharp(), options)
            .state(&Conditions::new(v, T_REF, 3e5))
            .unwrap()
            .mu_hysteresis
    };
    for v in speeds() {
        let values: Vec<f64> = [1.3e-6, 1.9e-6, 3.9e-6, 7.8e-6]
            .iter()
            .map(|&l| mu(l, v))
            .collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(hi / lo < 1.15, "v = {v}: {values:?}");
    }
}

/// Fig. 8: λ_min (Eq. 16) on the sharp asphalt at 0.3 MPa falls with rising temperature
/// (0, 20, 40, 60 °C) and with falling speed ("the higher the temperature and the lower
/// the velocity, the smaller structures can contribute").
#[test]
fn fig8_lambda_min_falls_with_temperature_and_with_falling_speed() {
    let m = model(sharp(), KluppelOptions::default());
    let temperatures = [273.15, 293.15, 313.15, 333.15];
    for v in speeds() {
        let l: Vec<f64> = temperatures
            .iter()
            .map(|&t| m.contact(&Conditions::new(v, t, 3e5)).unwrap().lambda_min)
            .collect();
        assert!(l.windows(2).all(|w| w[1] < w[0]), "v = {v}: {l:?}");
    }
    for t in temperatures {
        let l: Vec<f64> = speeds()
            .iter()
            .map(|&v| m.contact(&Conditions::new(v, t, 3e5)).unwrap().lambda_min)
            .collect();
        assert!(l.windows(2).all(|w| w[1] > w[0]), "T = {t}: {l:?}");
    }
    // "the opposite effect at high velocities": at 0 °C λ_min passes a maximum and falls
    // again once 2πv/ξ∥ itself enters the glass transition
    let at = |v: f64| m.contact(&Conditions::new(v, 273.15, 3e5)).unwrap();
    let (a, b, c) = (at(1.0), at(10.0), at(100.0));
    assert!(
        a.lambda_min > b.lambda_min && b.lambda_min > c.lambda_min,
        "{} {} {}",
        a.lambda_min,
        b.lambda_min,
        c.lambda_min
    );
    assert!(a.glass_transition_decades > 0.0 && c.glass_transition_decades < 0.0);
}

/// Fig. 9a: A_c/A₀ (Eq. 17) falls with falling temperature and with rising speed "over the
/// whole range".
#[test]
fn fig9a_contact_area_falls_with_falling_temperature_and_rising_speed() {
    let m = model(sharp(), KluppelOptions::default());
    let temperatures = [273.15, 293.15, 313.15, 333.15];
    for v in speeds() {
        let a: Vec<f64> = temperatures
            .iter()
            .map(|&t| m.contact(&Conditions::new(v, t, 3e5)).unwrap().area_ratio)
            .collect();
        assert!(a.windows(2).all(|w| w[1] > w[0]), "v = {v}: {a:?}");
    }
    for t in temperatures {
        let a: Vec<f64> = speeds()
            .iter()
            .map(|&v| m.contact(&Conditions::new(v, t, 3e5)).unwrap().area_ratio)
            .collect();
        assert!(a.windows(2).all(|w| w[1] < w[0]), "T = {t}: {a:?}");
    }
}

/// Magnitude (issue, Must show): μ_H of the tread compound on the paper's tracks at 20 °C
/// and 0.3 MPa is of the order of the paper's curves (Figs. 6-7a: μ_H of order 0.1-1 over
/// its speed range), and rubfric's Persson on the same road (the built-in sharp asphalt's
/// spectrum) is about an order of magnitude above it at low and moderate speeds, as the
/// paper remarks of its own parameters (Sec. 4 on Figs. 5a-b; Conclusions).
#[test]
fn magnitude_and_persson_comparison() {
    use crate::friction::catalog::build_model;
    use crate::friction::ModelOptions;
    use crate::surface::input::{resolve_surface, SurfaceSpec};
    let kh = model(sharp(), KluppelOptions::default());
    let road = resolve_surface(&SurfaceSpec::Builtin("asphalt_sharp".into())).unwrap();
    let persson = build_model("persson", &ModelOptions::new(), &tread(), &road).unwrap();
    let mut lines = Vec::new();
    for v in [1e-4, 1e-2, 1.0] {
        let c = Conditions::new(v, T_REF, 3e5);
        let (k, p) = (
            kh.state(&c).unwrap().mu_hysteresis,
            persson
                .evaluate(&c)
                .unwrap()
                .contribution("hysteresis")
                .unwrap(),
        );
        lines.push(format!(
            "v {v}: KH {k:.4} Persson {p:.4} ratio {:.1}",
            p / k
        ));
        assert!(p / k > 3.0 && p / k < 100.0, "{lines:?}");
    }
    let top = kh
        .state(&Conditions::new(10.0, T_REF, 3e5))
        .unwrap()
        .mu_hysteresis;
    assert!(top > 0.1 && top < 3.0, "{top} {lines:?}");
    eprintln!("{lines:?}, KH at 10 m/s {top:.3}");
}

/// Points outside the theory get a status with a reason, never a number: the glassy flank
/// (−20 °C at 10 m/s: ω_min = 1.6e4 rad/s lies above the compound's tan δ maximum), a load whose
/// summit contacts cover the nominal area, and on the range grid (both tracks, −20..60 °C,
/// 1 kPa..1 MPa, 17 speeds 1e-6..100 m/s) every point is a finite μ at or below the slope
/// bound of range (e) with ω_min below the tan δ maximum, or an out-of-range status; the
/// counts and the largest μ are printed (validation.md, Range).
#[test]
fn points_outside_the_theory_get_a_status() {
    let m = model(sharp(), KluppelOptions::default());
    let glassy = m.state(&Conditions::new(10.0, 253.15, 3e5));
    assert!(
        matches!(&glassy, Err(FrictionError::OutOfRange(r)) if r.contains("glass")),
        "{glassy:?}"
    );
    let crushed = m.state(&Conditions::new(1e-3, T_REF, 5e7));
    assert!(
        matches!(crushed, Err(FrictionError::OutOfRange(_))),
        "{crushed:?}"
    );
    let (mut ok, mut out, mut above_two) = (0, 0, 0);
    let mut largest = (0.0f64, String::new());
    for (name, road) in [("sharp", sharp()), ("blunt", blunt())] {
        let m = model(road, KluppelOptions::default());
        for t in [253.15, 273.15, 293.15, 313.15, 333.15] {
            for p in [1e3, 1e4, 1e5, 3e5, 1e6] {
                for k in -12..=4 {
                    let v = 10f64.powf(f64::from(k) / 2.0);
                    let at = format!("{name} T {t} v {v:.1e} p {p}");
                    match m.state(&Conditions::new(v, t, p)) {
                        Ok(s) => {
                            let mu = s.mu_hysteresis + s.mu_adhesion;
                            assert!(mu.is_finite() && mu > 0.0, "{at}: {mu}");
                            assert!(s.mu_hysteresis <= s.contact_slope, "{at}");
                            assert!(s.contact.glass_transition_decades >= 0.0, "{at}");
                            above_two += usize::from(mu > 2.0);
                            if mu > largest.0 {
                                largest = (mu, at);
                            }
                            ok += 1;
                        }
                        Err(FrictionError::OutOfRange(reason)) => {
                            assert!(!reason.is_empty());
                            out += 1;
                        }
                        Err(e) => panic!("{at}: {e}"),
                    }
                }
            }
        }
    }
    eprintln!("{ok} results ({above_two} above 2), {out} statuses, largest mu {largest:?}");
    assert!(ok > 0 && out > 0);
}

/// Range (d) sits at the compound's `tan δ` maximum: located here independently (golden
/// section on the compound's own modulus at −20 °C, not the model's table), the speed whose
/// `ω_min = 2πv/ξ∥` lies 0.1 decade below it gives a result (1 MPa) with `glass_transition_decades`
/// 0.1 (to the table's 1/32 decade), 0.1 decade above it a status whose reason names the
/// distance in decades. The point of the former limit's gap (−20 °C, 1 cm/s, 0.1 MPa:
/// 1.8 decades above the `tan δ` maximum, below the `E''` maximum, μ_H = 57 before) is a
/// status.
#[test]
fn glassy_flank_status_is_at_the_tan_delta_maximum() {
    let t = 253.15;
    let compound = tread();
    let at = compound.at_temperature(t).unwrap();
    let tan_delta = |lw: f64| {
        let m = at.modulus(10f64.powf(lw));
        m.loss / m.storage
    };
    // coarse scan, then golden section on log10 ω
    let (mut a, mut b) = {
        let best = (-400..=400)
            .map(|k| f64::from(k) * 0.05)
            .fold(
                0.0,
                |x: f64, y| if tan_delta(y) > tan_delta(x) { y } else { x },
            );
        (best - 0.05, best + 0.05)
    };
    let g = (5f64.sqrt() - 1.0) / 2.0;
    while b - a > 1e-6 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if tan_delta(c) > tan_delta(d) {
            b = d
        } else {
            a = c
        }
    }
    let log_peak = (a + b) / 2.0;
    let m = model(sharp(), KluppelOptions::default());
    let speed = |decades: f64| 10f64.powf(log_peak + decades) * 3.87e-3 / (2.0 * PI);
    // at 1 MPa, where μ_H stays below the slope bound (e) up to the limit
    let below = m.evaluate(&Conditions::new(speed(-0.1), t, 1e6)).unwrap();
    let gap = below.diagnostic("glass_transition_decades").unwrap();
    assert!((gap - 0.1).abs() < 1.0 / 32.0, "{gap}");
    let reason = match m.evaluate(&Conditions::new(speed(0.1), t, 1e6)) {
        Err(FrictionError::OutOfRange(r)) => r,
        other => panic!("0.1 decade above the tan delta maximum: {other:?}"),
    };
    let named: f64 = reason
        .split(" decades above")
        .next()
        .and_then(|head| head.rsplit(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no distance in decades: {reason}"));
    assert!((named - 0.1).abs() < 1.0 / 32.0, "{reason}");
    assert!(reason.contains("tan delta maximum"), "{reason}");
    let former_gap = m.evaluate(&Conditions::new(1e-2, t, 1e5));
    assert!(
        matches!(&former_gap, Err(FrictionError::OutOfRange(r)) if r.contains("decades above")),
        "{former_gap:?}"
    );
}

/// Range (e): the bound is the rms slope of Eq. 2's profile over `[λ_min, ξ∥]`, in closed
/// form `2π ξ⊥/ξ∥ [H((ξ∥/λ_min)^{2−2H} − 1)/(2−2H)]^{1/2}` for one regime (against the
/// model's quadrature at a result), and the points where Eq. 23 exceeds it get a status
/// naming both numbers: the reproduction of issue #23 at 1 Pa on the blunt track (μ_H was
/// 115-3.7e5 there), 10 kPa at 10 m/s on the sharp track (24), and −20 °C, 0.1 mm/s,
/// 0.1 MPa near the transition (13.2).
#[test]
fn mu_above_the_slope_in_contact_is_a_status() {
    for (road, v, t, p) in [
        (sharp(), 1e-2, T_REF, 3e5),
        (blunt(), 1.0, T_REF, 1e5),
        (sharp(), 10.0, T_REF, 3e5),
    ] {
        let s = model(road, KluppelOptions::default())
            .state(&Conditions::new(v, t, p))
            .unwrap();
        let h = road.hurst;
        let x = (road.xi_par / s.contact.lambda_min).powf(2.0 - 2.0 * h);
        let closed =
            2.0 * PI * road.xi_perp / road.xi_par * (h * (x - 1.0) / (2.0 - 2.0 * h)).sqrt();
        assert!(
            close(s.contact_slope, closed, 1e-8),
            "{} vs {closed}",
            s.contact_slope
        );
        assert!(s.mu_hysteresis < s.contact_slope);
    }
    for (road, v, t, p) in [
        (blunt(), 1e-6, T_REF, 1.0),
        (blunt(), 10.0, T_REF, 1.0),
        (sharp(), 10.0, T_REF, 1e4),
        (sharp(), 1e-4, 253.15, 1e5),
    ] {
        match model(road, KluppelOptions::default()).state(&Conditions::new(v, t, p)) {
            Err(FrictionError::OutOfRange(r)) => assert!(r.contains("rms slope"), "{r}"),
            other => panic!("v {v} T {t} p {p}: {other:?}"),
        }
    }
}

/// Adhesion: μ_A = τ_s(v a_T) A_c/A₀/σ₀ with Klüppel's τ_s law written out here.
#[test]
fn adhesion_term() {
    let k = KluppelAdhesion {
        shear_stress: 0.02e6,
        crossover_velocity: 1e-3,
        exponent: 0.4,
        modulus_ratio: Some(100.0),
    };
    let compound = tread().with_adhesion(AdhesionParameters {
        persson: None,
        kluppel: Some(k),
    });
    let options = KluppelOptions {
        adhesion: true,
        ..KluppelOptions::default()
    };
    let m = KluppelHeinrichModel::new(compound.clone(), sharp(), options).unwrap();
    for (v, t) in [(1e-3, T_REF), (0.1, 283.15)] {
        let r = m.evaluate(&Conditions::new(v, t, 2e5)).unwrap();
        let shift = 10f64.powf(compound.log10_shift_factor(t).unwrap());
        let tau = 0.02e6 * (1.0 + 100.0 / (1.0 + 1e-3 / (v * shift)).powf(0.4));
        let expected = tau * r.area_ratio.unwrap() / 2e5;
        assert!(close(r.contribution("adhesion").unwrap(), expected, 1e-12));
        assert!(close(
            r.mu,
            r.contribution("hysteresis").unwrap() + expected,
            1e-12
        ));
    }
    // asked for without parameters: a clear error
    assert!(KluppelHeinrichModel::new(tread(), sharp(), options).is_err());
}

/// The HDC of an isotropic spectrum: `2m₀` at large lags, and between the cut-offs the
/// power law `4π A I(H) λ^{2H}` (spectrum.rs, `A = C₀ q₀^{2+2H}`) less the missing range
/// below `q₀`, `4π A ∫₀^{q₀} q^{−1−2H}(1 − J₀(qλ)) dq`, by the series `1 − J₀(x) = x²/4 −
/// x⁴/64 + …` (two terms; `q₀λ ≤ 0.02` here) and the range above `q₁`. The missing range
/// below `q₀` is 12 % at λ = 10 µm: `2 − 2H` is small for road-like `H`.
#[test]
fn hdc_of_a_spectrum() {
    let psd = SelfAffinePsd::from_kluppel(2.14, 0.81e-3, 3.87e-3, 1e7).unwrap();
    let m0 = psd.closed_form_moment(0);
    assert!(close(hdc_from_psd(&psd, 10.0), 2.0 * m0, 1e-3));
    let h = psd.hurst;
    for lag in [1e-5f64, 1e-4] {
        let (a, q0) = (psd.c0 * psd.q0.powf(2.0 + 2.0 * h), psd.q0);
        let missing = lag.powi(2) * q0.powf(2.0 - 2.0 * h) / (4.0 * (2.0 - 2.0 * h))
            - lag.powi(4) * q0.powf(4.0 - 2.0 * h) / (64.0 * (4.0 - 2.0 * h));
        // and the range above q₁: ∫_{q₁}^∞ q^{−1−2H} dq (its J₀ part, of relative size
        // (q₁λ)^{−1/2} of this, is left out: below 2e-5 of the total here)
        let above = psd.q1.powf(-2.0 * h) / (2.0 * h);
        let expected =
            4.0 * PI * a * (hdc_power_law_integral(h) * lag.powf(2.0 * h) - missing - above);
        assert!(
            close(hdc_from_psd(&psd, lag), expected, 1e-4),
            "lag {lag}: {} vs {expected}",
            hdc_from_psd(&psd, lag)
        );
    }
}

/// Same μ from the same descriptors given directly or fitted: (a) from the exact Klüppel
/// HDC of those descriptors (sampled at 20 lags per decade), the fit recovers them to 10⁻³
/// and μ agrees to 1 %; (b) from the spectrum synthesised with them
/// ([`SelfAffinePsd::from_kluppel`]), whose HDC is not the sharp Klüppel form (the missing
/// range below q₀, 12 % at 10 µm and varying as (q₀λ)^{2−2H}, tilts the log-log slope;
/// `hdc_of_a_spectrum`), the fit recovers D within 0.03 and ξ∥ within 30 % (ξ⊥ = √2 σ
/// exactly) — μ then moves by what those deviations imply (validation.md: μ is steep in ξ∥).
#[test]
fn same_mu_from_given_and_fitted_descriptors() {
    use crate::surface::fit::BandOptions;
    use crate::surface::kluppel::{kluppel_descriptors, KluppelDescriptors};
    let (d, xp, xl) = (2.14, 0.81e-3, 3.87e-3);
    let mu = |k: (f64, f64, f64)| {
        model(
            KluppelRoughness::new(k.0, k.1, k.2).unwrap(),
            KluppelOptions::default(),
        )
        .evaluate(&Conditions::new(1e-2, T_REF, 2e5))
        .unwrap()
        .mu
    };
    let exact = KluppelDescriptors {
        fractal_dimension: d,
        xi_perp: xp,
        xi_par: xl,
    };
    let lags = crate::numerics::grid::logspace(1e-7, 1e-1, 121);
    let hdc: Vec<f64> = lags.iter().map(|&l| exact.hdc(l)).collect();
    let fit = kluppel_descriptors(&lags, &hdc, None, xp / 2f64.sqrt(), BandOptions::default())
        .unwrap()
        .descriptors;
    assert!((fit.fractal_dimension - d).abs() < 1e-3 && close(fit.xi_par, xl, 1e-3));
    let (given, fitted) = (
        mu((d, xp, xl)),
        mu((fit.fractal_dimension, fit.xi_perp, fit.xi_par)),
    );
    assert!(close(fitted, given, 1e-2), "given {given}, fitted {fitted}");

    let psd = SelfAffinePsd::from_kluppel(d, xp, xl, 1e7).unwrap();
    let fit = descriptors_from_psd(&psd).unwrap();
    assert!((fit.fractal_dimension - d).abs() < 0.03, "{fit:?}");
    assert!(close(fit.xi_perp, xp, 1e-6), "{fit:?}");
    assert!(close(fit.xi_par, xl, 0.3), "{fit:?}");
}

/// The model through the registry, with the default options, reports the documented
/// columns.
#[test]
fn registry_builds_the_model_with_its_columns() {
    use crate::friction::catalog::build_model;
    use crate::friction::ModelOptions;
    use crate::surface::input::{KluppelDescriptors, Surface};
    let surface = Surface {
        description: "sharp asphalt".into(),
        psd: None,
        kluppel: Some(KluppelDescriptors {
            fractal_dimension: 2.14,
            xi_perp: 0.81e-3,
            xi_par: 3.87e-3,
        }),
        greta: None,
        wavy: None,
        anisotropic: None,
    };
    let m = build_model("kluppel-heinrich", &ModelOptions::new(), &tread(), &surface).unwrap();
    assert_eq!(m.name(), "kluppel-heinrich");
    let r = m.evaluate(&Conditions::new(1e-2, T_REF, 2e5)).unwrap();
    assert!(
        r.diagnostic("lambda_min_m").is_some() && r.diagnostic("penetration_depth_m").is_some()
    );
    assert!(r.contribution("hysteresis").unwrap() > 0.0);
    assert_eq!(r.contribution("adhesion"), Some(0.0));
    // no descriptors and no spectrum: the error says what to add
    let empty = Surface {
        description: "nothing".into(),
        psd: None,
        kluppel: None,
        greta: None,
        wavy: None,
        anisotropic: None,
    };
    let e = build_model("kluppel-heinrich", &ModelOptions::new(), &tread(), &empty)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("kluppel"), "{e}");
}

#[test]
fn rejects_bad_input() {
    let m = model(sharp(), KluppelOptions::default());
    assert!(m.evaluate(&Conditions::new(-1.0, T_REF, 2e5)).is_err());
    assert!(m.evaluate(&Conditions::new(1.0, T_REF, 0.0)).is_err());
    for bad in [
        KluppelOptions {
            penetration_factor: 0.0,
            ..KluppelOptions::default()
        },
        KluppelOptions {
            fixed_lambda_min: Some(1.0),
            ..KluppelOptions::default()
        },
        KluppelOptions {
            affine_factor: 0.9,
            ..KluppelOptions::default()
        },
        KluppelOptions {
            max_height: f64::NAN,
            ..KluppelOptions::default()
        },
    ] {
        assert!(KluppelHeinrichModel::new(tread(), sharp(), bad).is_err());
    }
}
