//! Measures three readings of Klüppel-Heinrich Eqs. 23-25 on the paper's two asphalts
//! (issue #17, Figs. 6a/6b: μ_H should rise with load on the blunt track and fall on the
//! sharp one): μ_H at 0.1, 0.3, 0.6 MPa, 20 °C, 0.1 mm/s..1 m/s, and the sign of its load
//! dependence, with the tread compound and Gaussian heights.
//!
//! ```text
//! cargo run --release -p rubfric --example kluppel_readings
//! ```
//!
//! The three share the contact layer (Eqs. 7-17) and the spectrum integral
//! `J = ∫ω E'' S_z dω` over `[2πv/ξ∥, 2πv/λ_min]` (recovered from the model's μ_H); they
//! differ in `⟨δ⟩ = b⟨z_p⟩` and the strain normalisation:
//!
//! * (A) the model's: `μ = J/(2π σ₀ v ⟨δ⟩)` (strain `z/⟨δ⟩`), `⟨z_p⟩ = σ̃_s F₁(t_s)/F₀(t_s)`;
//! * (B) Eq. 23 as printed with Eq. 24: `μ = ⟨δ⟩ J/(2π σ₀ v L²)`, `⟨z_p⟩ = σ̃ F₁(d/σ̃)`;
//! * (C) the same with the review's Eq. 29: `⟨z_p⟩ = π ξ∥ σ₀/E'(ω_min)`.
//!
//! B and C need a load-independent strain length `L`; the sign does not depend on it
//! (`L = ξ⊥` in the tables, the magnitude is also given for `L = ξ∥`).

use rubfric::contact::greenwood_williamson::gw_function;
use rubfric::contact::kluppel::KluppelRoughness;
use rubfric::friction::kluppel::model::{KluppelHeinrichModel, KluppelOptions};
use rubfric::friction::Conditions;
use rubfric::material::{builtin, Compound};
use std::f64::consts::PI;

const T: f64 = 293.15;
const LOADS: [f64; 3] = [1e5, 3e5, 6e5];
const SPEEDS: [f64; 5] = [1e-4, 1e-3, 1e-2, 1e-1, 1.0];

/// μ_H of readings A, B, C (B and C with `L = ξ⊥`) at one point, and `J`.
fn readings(
    m: &KluppelHeinrichModel,
    tread: &Compound,
    road: &KluppelRoughness,
    v: f64,
    p: f64,
) -> Option<([f64; 3], f64)> {
    let st = m.state(&Conditions::new(v, T, p)).ok()?;
    let c = st.contact;
    let b = rubfric::friction::kluppel::model::EXCITED_LAYER_RATIO;
    let j = 2.0 * PI * st.mu_hysteresis * p * v * b * c.mean_penetration;
    let l2 = road.xi_perp.powi(2);
    let zp_b = road.profile_std() * gw_function(1.0, c.profile_separation).ok()?;
    let storage = tread.at_temperature(T).ok()?.modulus(c.omega_min).storage;
    let zp_c = PI * road.xi_par * p / storage;
    Some((
        [
            st.mu_hysteresis,
            b * zp_b * j / (2.0 * PI * p * v * l2),
            b * zp_c * j / (2.0 * PI * p * v * l2),
        ],
        j,
    ))
}

fn sign(r: [f64; 3]) -> &'static str {
    if r[0] < r[1] && r[1] < r[2] {
        "rise"
    } else if r[0] > r[1] && r[1] > r[2] {
        "fall"
    } else {
        "mixed"
    }
}

fn main() {
    let tread = builtin::compound("sbr_tread").unwrap();
    let tracks = [
        (
            "blunt",
            KluppelRoughness::new(2.11, 1.1e-3, 3.59e-3).unwrap(),
        ),
        (
            "sharp",
            KluppelRoughness::new(2.14, 0.81e-3, 3.87e-3).unwrap(),
        ),
    ];
    let model = |road: KluppelRoughness, s: f64, h: f64| {
        let options = KluppelOptions {
            affine_factor: s,
            max_height: h,
            ..KluppelOptions::default()
        };
        KluppelHeinrichModel::new(tread.clone(), road, options).unwrap()
    };
    println!("## Defaults (s = 1.1, z_max = 3 sigma, b = 50, L = xi_perp), 20 C");
    println!("| track | v (m/s) | A: 0.1/0.3/0.6 MPa | B | C | J(0.6)/J(0.1) |");
    for (name, road) in tracks {
        let m = model(road, 1.1, 3.0);
        for v in SPEEDS {
            let rows: Vec<_> = LOADS
                .iter()
                .map(|&p| readings(&m, &tread, &road, v, p).expect("result"))
                .collect();
            let col = |k: usize| {
                let r = [rows[0].0[k], rows[1].0[k], rows[2].0[k]];
                format!("{:.4}, {:.4}, {:.4} ({})", r[0], r[1], r[2], sign(r))
            };
            println!(
                "| {name} | {v:.0e} | {} | {} | {} | {:.3} |",
                col(0),
                col(1),
                col(2),
                rows[2].1 / rows[0].1
            );
        }
    }
    println!("\n## Signs over s = 1.0, 1.1, 1.2 x z_max = 2, 3, 5 sigma x 5 speeds");
    for (name, road) in tracks {
        let mut counts = [[0usize; 3]; 3];
        // range of μ(0.6 MPa)/μ(0.1 MPa) per reading
        let mut span = [(f64::INFINITY, 0.0f64); 3];
        for s in [1.0, 1.1, 1.2] {
            for h in [2.0, 3.0, 5.0] {
                let m = model(road, s, h);
                for v in SPEEDS {
                    let rows: Vec<_> = LOADS
                        .iter()
                        .map(|&p| readings(&m, &tread, &road, v, p).expect("result").0)
                        .collect();
                    for (k, count) in counts.iter_mut().enumerate() {
                        let r = [rows[0][k], rows[1][k], rows[2][k]];
                        span[k] = (span[k].0.min(r[2] / r[0]), span[k].1.max(r[2] / r[0]));
                        let i = match sign(r) {
                            "rise" => 0,
                            "fall" => 1,
                            _ => 2,
                        };
                        count[i] += 1;
                        if k == 1 && i != 1 {
                            println!("  {name} B {} at s {s}, z_max {h}, v {v:.0e}", sign(r));
                        }
                    }
                }
            }
        }
        for (k, label) in ["A", "B", "C"].iter().enumerate() {
            println!(
                "{name} {label}: rise {}, fall {}, mixed {} (of 45); mu(0.6)/mu(0.1) {:.3}..{:.3}",
                counts[k][0], counts[k][1], counts[k][2], span[k].0, span[k].1
            );
        }
    }
    println!("\n## B: any (s, z_max, v) with the blunt track rising and the sharp one falling?");
    let mut found = 0;
    let mut cases = 0;
    for ks in 0..=10 {
        let s = 1.0 + 0.05 * f64::from(ks);
        for kh in 0..=8 {
            let h = 2.0 + 0.5 * f64::from(kh);
            let (mb, ms) = (model(tracks[0].1, s, h), model(tracks[1].1, s, h));
            for v in SPEEDS {
                let r = |m: &KluppelHeinrichModel, road: &KluppelRoughness| -> Option<[f64; 3]> {
                    let mut out = [0.0; 3];
                    for (k, &p) in LOADS.iter().enumerate() {
                        out[k] = readings(m, &tread, road, v, p)?.0[1];
                    }
                    Some(out)
                };
                if let (Some(b), Some(sh)) = (r(&mb, &tracks[0].1), r(&ms, &tracks[1].1)) {
                    cases += 1;
                    if sign(b) == "rise" && sign(sh) == "fall" {
                        found += 1;
                        println!("  s {s:.2} z_max {h:.1} v {v:.0e}: blunt {b:.4?} sharp {sh:.4?}");
                    }
                }
            }
        }
    }
    println!("  {found} of {cases} cases (s 1.0..1.5 by 0.05, z_max 2..6 sigma by 0.5)");
    println!("\n## Magnitude, sharp track, 0.3 MPa, 20 C, b = 50");
    let (_, road) = tracks[1];
    let m = model(road, 1.1, 3.0);
    let ratio = (road.xi_perp / road.xi_par).powi(2);
    for v in [1e-4, 1e-2, 1.0, 10.0] {
        if let Some((r, _)) = readings(&m, &tread, &road, v, 3e5) {
            let slope = m.state(&Conditions::new(v, T, 3e5)).unwrap().contact_slope;
            println!(
                "v {v:.0e}: A {:.4} | B L=xi_perp {:.3}, L=xi_par {:.4} | C L=xi_perp {:.3}, L=xi_par {:.4} | rms slope {slope:.2}",
                r[0],
                r[1],
                r[1] * ratio,
                r[2],
                r[2] * ratio
            );
        }
    }
}
