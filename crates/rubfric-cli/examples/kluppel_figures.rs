//! The cases of Figs. 6a, 6b, 7a, 8 and 9a of Klüppel, Müller, Le Gal, Heinrich 2003 (the
//! seed of the Klüppel-Heinrich model) recomputed with rubfric's model and the built-in
//! tread compound, drawn as PNG into `docs/validation/` (or the folder given as argument):
//!
//! ```text
//! cargo run --release -p rubfric-cli --example kluppel_figures [-- OUT_DIR]
//! ```
//!
//! Every case uses the caption's track, load, `s = 1.1` and reference temperature 20 °C;
//! points outside the model's range (a status) are left out of the curves, and listed on
//! standard output with their reason.

use plotters::prelude::*;
use rubfric::contact::kluppel::KluppelRoughness;
use rubfric::friction::kluppel::model::{
    KluppelContact, KluppelHeinrichModel, KluppelOptions, KluppelState,
};
use rubfric::friction::Conditions;
use rubfric::material::builtin;
use std::error::Error;
use std::path::{Path, PathBuf};

const SIZE: (u32, u32) = (900, 600);
static FONT_BYTES: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const PALETTE: [RGBColor; 4] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
];
const CELSIUS: f64 = 273.15;

/// One curve: label and points (x, y).
type Series = (String, Vec<(f64, f64)>);

fn blunt() -> KluppelRoughness {
    KluppelRoughness::new(2.11, 1.1e-3, 3.59e-3).expect("Fig. 6a track")
}

fn sharp() -> KluppelRoughness {
    KluppelRoughness::new(2.14, 0.81e-3, 3.87e-3).expect("Fig. 6b track")
}

fn model(road: KluppelRoughness, options: KluppelOptions) -> KluppelHeinrichModel {
    let tread = builtin::compound("sbr_tread").expect("built-in tread compound");
    KluppelHeinrichModel::new(tread, road, options).expect("model")
}

/// `(log10 v, y(state))` over `10^lo..10^hi` m/s, 10 points per decade; statuses printed.
fn curve(
    m: &KluppelHeinrichModel,
    case: &str,
    temperature: f64,
    pressure: f64,
    y: impl Fn(&KluppelState) -> f64,
) -> Vec<(f64, f64)> {
    let mut points = Vec::new();
    for k in -80..=30 {
        let lv = f64::from(k) / 10.0;
        match m.state(&Conditions::new(10f64.powf(lv), temperature, pressure)) {
            Ok(s) => points.push((lv, y(&s))),
            Err(e) => println!("{case}: log v = {lv:.1}: {e}"),
        }
    }
    points
}

/// As [`curve`] for the contact layer alone (Figs. 8, 9a: into the glass transition).
fn contact_curve(
    m: &KluppelHeinrichModel,
    case: &str,
    temperature: f64,
    pressure: f64,
    y: impl Fn(&KluppelContact) -> f64,
) -> Vec<(f64, f64)> {
    let mut points = Vec::new();
    for k in -80..=30 {
        let lv = f64::from(k) / 10.0;
        match m.contact(&Conditions::new(10f64.powf(lv), temperature, pressure)) {
            Ok(s) => points.push((lv, y(&s))),
            Err(e) => println!("{case}: log v = {lv:.1}: {e}"),
        }
    }
    points
}

/// Prints each curve at log v = -6, -4, -2, 0, 2 (where it has a point) for validation.md.
fn print_table(title: &str, series: &[Series]) {
    println!("{title}");
    for (label, points) in series {
        let cells: Vec<String> = [-6.0, -4.0, -2.0, 0.0, 2.0]
            .iter()
            .map(|&x: &f64| {
                points
                    .iter()
                    .find(|p| (p.0 - x).abs() < 1e-9)
                    .map_or("status".into(), |p| format!("{:.4}", p.1))
            })
            .collect();
        println!("  {label}: {}", cells.join(" | "));
    }
}

fn draw(
    path: &Path,
    title: &str,
    y_label: &str,
    legend: SeriesLabelPosition,
    series: &[Series],
) -> Result<(), Box<dyn Error>> {
    print_table(title, series);
    let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
        root.fill(&WHITE)?;
        let all = series.iter().flat_map(|(_, p)| p.iter());
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &(_, y) in all {
            lo = lo.min(y);
            hi = hi.max(y);
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return Err(format!("{title}: no point to draw").into());
        }
        let pad = 0.05 * (hi - lo).max(1e-3);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(-8.0..3.0, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .x_desc("log₁₀ v (m/s)")
            .y_desc(y_label)
            .label_style(("sans-serif", 16))
            .draw()?;
        for (i, (label, points)) in series.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(points.iter().copied(), c.stroke_width(3)))?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 25, y)], c.stroke_width(3))
                });
        }
        chart
            .configure_series_labels()
            .position(legend)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 16))
            .draw()?;
        root.present()?;
    }
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, SIZE.0, SIZE.1);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.write_header()?.write_image_data(&rgb)?;
    }
    std::fs::write(path, out)?;
    println!("wrote {}", path.display());
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_BYTES)
        .map_err(|_| "the bundled font could not be read")?;
    let out = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("docs/validation"));
    std::fs::create_dir_all(&out)?;
    let t_ref = 20.0 + CELSIUS;
    let loads = [1e5, 3e5, 6e5];
    for (stem, road, title) in [
        (
            "kh_fig6a_blunt_load",
            blunt(),
            "Fig. 6a case: blunt asphalt (D = 2.11, ξ⊥ = 1.1 mm, ξ∥ = 3.59 mm), 20 °C",
        ),
        (
            "kh_fig6b_sharp_load",
            sharp(),
            "Fig. 6b case: sharp asphalt (D = 2.14, ξ⊥ = 0.81 mm, ξ∥ = 3.87 mm), 20 °C",
        ),
    ] {
        let m = model(road, KluppelOptions::default());
        let series: Vec<Series> = loads
            .iter()
            .map(|&p| {
                let label = format!("{:.1} MPa", p / 1e6);
                (
                    label,
                    curve(&m, stem, t_ref, p, |s| s.mu_hysteresis.log10()),
                )
            })
            .collect();
        draw(
            &out.join(format!("{stem}.png")),
            title,
            "log₁₀ μ_H",
            SeriesLabelPosition::UpperLeft,
            &series,
        )?;
    }
    let series: Vec<Series> = [1.3e-6, 1.9e-6, 3.9e-6, 7.8e-6]
        .iter()
        .map(|&l| {
            let m = model(
                sharp(),
                KluppelOptions {
                    fixed_lambda_min: Some(l),
                    ..KluppelOptions::default()
                },
            );
            let label = format!("λ_min = {:.1} µm", l * 1e6);
            (
                label,
                curve(&m, "kh_fig7a", t_ref, 3e5, |s| s.mu_hysteresis.log10()),
            )
        })
        .collect();
    draw(
        &out.join("kh_fig7a_lambda_min.png"),
        "Fig. 7a case: sharp asphalt, 0.3 MPa, 20 °C, fixed λ_min",
        "log₁₀ μ_H",
        SeriesLabelPosition::UpperLeft,
        &series,
    )?;
    let m = model(sharp(), KluppelOptions::default());
    let temperatures = [0.0, 20.0, 40.0, 60.0];
    for (stem, title, y_label, legend, y) in [
        (
            "kh_fig8_lambda_min",
            "Fig. 8 case: λ_min (Eq. 16), sharp asphalt, 0.3 MPa",
            "log₁₀ λ_min (m)",
            SeriesLabelPosition::UpperLeft,
            (|s: &KluppelContact| s.lambda_min.log10()) as fn(&KluppelContact) -> f64,
        ),
        (
            "kh_fig9a_contact_area",
            "Fig. 9a case: A_c/A₀ (Eq. 17), sharp asphalt, 0.3 MPa",
            "log₁₀ A_c/A₀",
            SeriesLabelPosition::LowerLeft,
            |s: &KluppelContact| s.area_ratio.log10(),
        ),
    ] {
        let series: Vec<Series> = temperatures
            .iter()
            .map(|&t| {
                (
                    format!("T = {t:.0} °C"),
                    contact_curve(&m, stem, t + CELSIUS, 3e5, y),
                )
            })
            .collect();
        draw(
            &out.join(format!("{stem}.png")),
            title,
            y_label,
            legend,
            &series,
        )?;
    }
    // the bench's case (benches/kluppel.rs): a 100-velocity curve, 1e-6..10 m/s, 20 C,
    // 0.3 MPa, sharp asphalt; the best of 20 runs in this build's profile
    let velocities: Vec<f64> = (0..100)
        .map(|k| 10f64.powf(-6.0 + 7.0 * f64::from(k) / 99.0))
        .collect();
    let best = (0..20)
        .map(|_| {
            let start = std::time::Instant::now();
            let n = m
                .evaluate_velocities(&velocities, t_ref, 3e5)
                .map_or(0, |r| r.len());
            (start.elapsed().as_secs_f64(), n)
        })
        .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
    println!(
        "100-velocity curve: {:.3} ms ({} points)",
        best.0 * 1e3,
        best.1
    );
    Ok(())
}
