//! The plots of a run, as SVG and PNG, drawn with plotters' pure-Rust backends and the
//! bundled DejaVu Sans (`assets/fonts`, Bitstream Vera licence beside it).
//!
//! * `mu_velocity`: μ against log v, one colour per temperature; the total solid, each
//!   contribution in its own dash pattern. One figure per model instance and pressure.
//! * `area_ratio`: A/A₀ against v on log-log axes, one colour per temperature and one dash
//!   pattern per pressure. One figure per instance.
//! * `comparison`: every instance side by side, one panel per temperature. One figure per
//!   pressure.
//! * `map`: μ(v, T) as a heat map over log v and T with a colour bar. One figure per
//!   instance and pressure.
//! * `map_pressure`: μ(v, p) as a heat map over log v and p (the friction map of the
//!   Farroni-Russo-Timpone seed's Fig. 17). One figure per instance and temperature, drawn
//!   where the run has more than one pressure; not among the default plots.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use rubfric::scenario::{ChunkValues, ImageFormat, Plan, PlotKind};
use std::error::Error;
use std::sync::Once;

type DrawResult = Result<(), Box<dyn Error>>;

const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");
const SIZE: (u32, u32) = (1100, 720);

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are the bundled font, checked by the test `font_is_valid`.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// Colours of curves: Okabe-Ito's colour-blind-safe palette (Okabe & Ito, "Color Universal
/// Design", 2008), black last.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Dash patterns (dash, gap) in pixels for contributions or pressures; `None` is solid.
const DASHES: [Option<(u32, u32)>; 5] = [
    None,
    Some((14, 7)),
    Some((4, 5)),
    Some((20, 6)),
    Some((8, 4)),
];

/// One drawn figure with its file stem.
pub struct Figure {
    /// File name without extension.
    pub stem: String,
    /// Title (also the report caption).
    pub title: String,
    kind: FigureKind,
}

enum FigureKind {
    MuVelocity {
        instance: usize,
        pressure: usize,
        standstill: Option<usize>,
    },
    AreaRatio {
        instance: usize,
        standstill: Option<usize>,
    },
    Comparison {
        pressure: usize,
        standstill: Option<usize>,
    },
    Map {
        instance: usize,
        pressure: usize,
        standstill: Option<usize>,
    },
    MapPressure {
        instance: usize,
        temperature: usize,
        standstill: Option<usize>,
    },
}

/// The second axis of a heat map.
#[derive(Clone, Copy, PartialEq)]
enum MapAxis {
    /// Rows are the run's temperatures, at one pressure.
    Temperature { pressure: usize },
    /// Rows are the run's pressures, at one temperature.
    Pressure { temperature: usize },
}

/// `0.3 MPa`, `50 kPa`.
pub fn pressure_label(p: f64) -> String {
    if p >= 1e5 {
        format!("{} MPa", trim(p / 1e6, 6))
    } else if p >= 1e2 {
        format!("{} kPa", trim(p / 1e3, 6))
    } else {
        format!("{} Pa", trim(p, 6))
    }
}

/// `20 °C`.
pub fn celsius_label(t: f64) -> String {
    format!("{} °C", trim(t - 273.15, 2))
}

/// A number with at most `decimals` decimals, trailing zeros removed (`0.3`, `20`).
fn trim(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn standstill_label(plan: &Plan, s: Option<usize>) -> String {
    s.map(|s| format!(", standstill {} s", trim(plan.standstill_times[s], 6)))
        .unwrap_or_default()
}

/// File-name-safe text.
fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect::<String>()
        .replace("__", "_")
}

/// The standstill-time indices of the chunks of a model: every standstill time for a model
/// of static friction, none for the others.
fn standstills(plan: &Plan, static_friction: bool) -> Vec<Option<usize>> {
    if plan.standstill_times.is_empty() || !static_friction {
        vec![None]
    } else {
        (0..plan.standstill_times.len()).map(Some).collect()
    }
}

/// The figures a run draws for the requested plot kinds.
pub fn figures(plan: &Plan, kinds: &[PlotKind]) -> Vec<Figure> {
    let any_static = plan.instances.iter().any(|i| i.static_friction);
    let suffix = |s: Option<usize>| s.map(|s| format!("-standstill{s}")).unwrap_or_default();
    let mut out = Vec::new();
    for &kind in kinds {
        for &s in &standstills(plan, any_static) {
            let of_instance =
                |i: &rubfric::scenario::Instance| standstills(plan, i.static_friction).contains(&s);
            match kind {
                PlotKind::MuVelocity | PlotKind::Map => {
                    for (i, inst) in plan.instances.iter().enumerate() {
                        if !of_instance(inst) {
                            continue;
                        }
                        for (k, &p) in plan.pressures.iter().enumerate() {
                            let what = if kind == PlotKind::Map {
                                "μ(v, T) map"
                            } else {
                                "Friction"
                            };
                            out.push(Figure {
                                stem: slug(&format!(
                                    "{}-{}-{}{}",
                                    kind.name(),
                                    inst.label,
                                    pressure_label(p),
                                    suffix(s)
                                )),
                                title: format!(
                                    "{what}: {}, p = {}{}",
                                    inst.label,
                                    pressure_label(p),
                                    standstill_label(plan, s)
                                ),
                                kind: if kind == PlotKind::Map {
                                    FigureKind::Map {
                                        instance: i,
                                        pressure: k,
                                        standstill: s,
                                    }
                                } else {
                                    FigureKind::MuVelocity {
                                        instance: i,
                                        pressure: k,
                                        standstill: s,
                                    }
                                },
                            });
                        }
                    }
                }
                PlotKind::MapPressure => {
                    if plan.pressures.len() < 2 {
                        continue;
                    }
                    for (i, inst) in plan.instances.iter().enumerate() {
                        if !of_instance(inst) {
                            continue;
                        }
                        for (t, &temperature) in plan.temperatures.iter().enumerate() {
                            out.push(Figure {
                                stem: slug(&format!(
                                    "map_pressure-{}-{}{}",
                                    inst.label,
                                    celsius_label(temperature),
                                    suffix(s)
                                )),
                                title: format!(
                                    "μ(v, p) map: {}, T = {}{}",
                                    inst.label,
                                    celsius_label(temperature),
                                    standstill_label(plan, s)
                                ),
                                kind: FigureKind::MapPressure {
                                    instance: i,
                                    temperature: t,
                                    standstill: s,
                                },
                            });
                        }
                    }
                }
                PlotKind::AreaRatio => {
                    for (i, inst) in plan.instances.iter().enumerate() {
                        if !of_instance(inst) {
                            continue;
                        }
                        out.push(Figure {
                            stem: slug(&format!("area_ratio-{}{}", inst.label, suffix(s))),
                            title: format!(
                                "Real contact area: {}{}",
                                inst.label,
                                standstill_label(plan, s)
                            ),
                            kind: FigureKind::AreaRatio {
                                instance: i,
                                standstill: s,
                            },
                        });
                    }
                }
                PlotKind::Comparison => {
                    for (k, &p) in plan.pressures.iter().enumerate() {
                        out.push(Figure {
                            stem: slug(&format!("comparison-{}{}", pressure_label(p), suffix(s))),
                            title: format!(
                                "Model comparison, p = {}{}",
                                pressure_label(p),
                                standstill_label(plan, s)
                            ),
                            kind: FigureKind::Comparison {
                                pressure: k,
                                standstill: s,
                            },
                        });
                    }
                }
            }
        }
    }
    out
}

/// Renders a figure in a format: SVG text or PNG bytes.
pub fn render(
    fig: &Figure,
    plan: &Plan,
    values: &[ChunkValues],
    format: ImageFormat,
) -> Result<Vec<u8>, String> {
    register_font();
    let data = Data { plan, values };
    match format {
        ImageFormat::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
                data.draw(fig, &root)
                    .map_err(|e| format!("{}: {e}", fig.stem))?;
                root.present().map_err(|e| format!("{}: {e}", fig.stem))?;
            }
            Ok(svg.into_bytes())
        }
        ImageFormat::Png => {
            let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
                data.draw(fig, &root)
                    .map_err(|e| format!("{}: {e}", fig.stem))?;
                root.present().map_err(|e| format!("{}: {e}", fig.stem))?;
            }
            encode_png(&rgb, SIZE).map_err(|e| format!("{}: {e}", fig.stem))
        }
    }
}

fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header()?;
        writer.write_image_data(rgb)?;
    }
    Ok(out)
}

struct Data<'a> {
    plan: &'a Plan,
    values: &'a [ChunkValues],
}

/// A curve: points (x, y) with its style.
struct Curve {
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    dash: Option<(u32, u32)>,
    width: u32,
}

/// Legend entries: label, colour, dash.
type Legend = Vec<(String, RGBColor, Option<(u32, u32)>)>;

fn log_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo > hi {
        return None;
    }
    let (lo, hi) = (
        10f64.powf(lo.log10().floor()),
        10f64.powf(hi.log10().ceil()),
    );
    let (lo, hi) = if lo == hi {
        (lo / 10.0, hi * 10.0)
    } else {
        (lo, hi)
    };
    // A little beyond the end decades, so that their ticks (and labels) are drawn.
    Some((lo / 1.12, hi * 1.12))
}

fn superscript(n: i32) -> String {
    let digits = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if n < 0 {
        s.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        s.push(digits[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// Log-axis tick label: `10⁻³` at powers of ten, empty elsewhere (plotters also proposes
/// 2×, 5× ticks on short ranges).
fn decade_label(v: &f64) -> String {
    let e = v.log10();
    if (e - e.round()).abs() < 1e-6 {
        format!("10{}", superscript(e.round() as i32))
    } else {
        String::new()
    }
}

impl Data<'_> {
    fn chunk_index(
        &self,
        instance: usize,
        temperature: usize,
        pressure: usize,
        standstill: Option<usize>,
    ) -> usize {
        // a model of sliding friction has one chunk for every standstill time
        let standstill = standstill.filter(|_| self.plan.instances[instance].static_friction);
        self.plan
            .chunks
            .iter()
            .position(|c| {
                c.instance == instance
                    && c.temperature == temperature
                    && c.pressure == pressure
                    && c.standstill == standstill
            })
            .unwrap_or(0)
    }

    fn draw<DB: DrawingBackend>(&self, fig: &Figure, root: &DrawingArea<DB, Shift>) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let (title_area, body) = root.split_vertically(56);
        title_area.titled(&fig.title, (FONT, 26).into_font())?;
        let v = &self.plan.velocities;
        match fig.kind {
            FigureKind::MuVelocity {
                instance,
                pressure,
                standstill,
            } => {
                let inst = &self.plan.instances[instance];
                let mut curves = Vec::new();
                let mut bands = Vec::new();
                let mut legend = Legend::new();
                for t in 0..self.plan.temperatures.len() {
                    let c = &self.values[self.chunk_index(instance, t, pressure, standstill)];
                    let col = colour(t);
                    let (curve, band) = mu_series(v, c, col, None);
                    curves.push(curve);
                    bands.extend(band);
                    for (k, _) in inst.contribution_names.iter().enumerate() {
                        curves.push(Curve {
                            points: v
                                .iter()
                                .zip(&c.points)
                                .map(|(&v, p)| (v, p.contributions[k]))
                                .collect(),
                            colour: col,
                            dash: DASHES[(k + 1) % DASHES.len()],
                            width: 2,
                        });
                    }
                    legend.push((celsius_label(self.plan.temperatures[t]), col, None));
                }
                if !inst.contribution_names.is_empty() {
                    legend.push(("total μ".into(), BLACK, None));
                    for (k, name) in inst.contribution_names.iter().enumerate() {
                        legend.push((format!("μ {name}"), BLACK, DASHES[(k + 1) % DASHES.len()]));
                    }
                }
                if let Some(u) = inst.uncertainty() {
                    legend.push((band_legend(u), RGBColor(170, 170, 170), None));
                }
                let plot = with_legend(&body, &legend)?;
                linear_mu_chart(&plot, v, &curves, &bands, "friction coefficient μ")
            }
            FigureKind::Comparison {
                pressure,
                standstill,
            } => {
                let n = self.plan.temperatures.len();
                let cols = if n == 1 { 1 } else { 2 };
                let rows = n.div_ceil(cols);
                let legend: Legend = self
                    .plan
                    .instances
                    .iter()
                    .enumerate()
                    .map(|(i, inst)| {
                        (
                            inst.label.clone(),
                            colour(i),
                            DASHES[(i / PALETTE.len()) % DASHES.len()],
                        )
                    })
                    .collect();
                let plot = with_legend(&body, &legend)?;
                let panels = plot.split_evenly((rows, cols));
                for (t, panel) in panels.iter().enumerate().take(n) {
                    let mut curves = Vec::new();
                    let mut bands = Vec::new();
                    for i in 0..self.plan.instances.len() {
                        let c = &self.values[self.chunk_index(i, t, pressure, standstill)];
                        let dash = DASHES[(i / PALETTE.len()) % DASHES.len()];
                        let (curve, band) = mu_series(v, c, colour(i), dash);
                        curves.push(curve);
                        bands.extend(band);
                    }
                    let panel = panel.titled(
                        &format!("T = {}", celsius_label(self.plan.temperatures[t])),
                        (FONT, 20).into_font(),
                    )?;
                    linear_mu_chart(&panel, v, &curves, &bands, "μ")?;
                }
                Ok(())
            }
            FigureKind::AreaRatio {
                instance,
                standstill,
            } => {
                let mut curves = Vec::new();
                let mut legend = Legend::new();
                for t in 0..self.plan.temperatures.len() {
                    for (k, &p) in self.plan.pressures.iter().enumerate() {
                        let c = &self.values[self.chunk_index(instance, t, k, standstill)];
                        let dash = DASHES[k % DASHES.len()];
                        curves.push(Curve {
                            points: v
                                .iter()
                                .zip(&c.points)
                                .map(|(&v, p)| (v, p.area_ratio))
                                .collect(),
                            colour: colour(t),
                            dash,
                            width: 3,
                        });
                        let label = if self.plan.pressures.len() > 1 {
                            format!(
                                "{}, {}",
                                celsius_label(self.plan.temperatures[t]),
                                pressure_label(p)
                            )
                        } else {
                            celsius_label(self.plan.temperatures[t])
                        };
                        legend.push((label, colour(t), dash));
                    }
                }
                let plot = with_legend(&body, &legend)?;
                log_log_chart(&plot, v, &curves, "real contact area A/A₀")
            }
            FigureKind::Map {
                instance,
                pressure,
                standstill,
            } => self.heat_map(
                &body,
                instance,
                MapAxis::Temperature { pressure },
                standstill,
            ),
            FigureKind::MapPressure {
                instance,
                temperature,
                standstill,
            } => self.heat_map(
                &body,
                instance,
                MapAxis::Pressure { temperature },
                standstill,
            ),
        }
    }

    fn heat_map<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        instance: usize,
        axis: MapAxis,
        standstill: Option<usize>,
    ) -> DrawResult
    where
        DB::ErrorType: 'static,
    {
        let v = &self.plan.velocities;
        // rows: temperatures in °C or pressures in MPa
        let (temps, y_desc): (Vec<f64>, &str) = match axis {
            MapAxis::Temperature { .. } => (
                self.plan.temperatures.iter().map(|t| t - 273.15).collect(),
                "temperature T (°C)",
            ),
            MapAxis::Pressure { .. } => (
                self.plan.pressures.iter().map(|p| p * 1e-6).collect(),
                "pressure p (MPa)",
            ),
        };
        let grid: Vec<Vec<f64>> = (0..temps.len())
            .map(|row| {
                let chunk = match axis {
                    MapAxis::Temperature { pressure } => {
                        self.chunk_index(instance, row, pressure, standstill)
                    }
                    MapAxis::Pressure { temperature } => {
                        self.chunk_index(instance, temperature, row, standstill)
                    }
                };
                self.values[chunk].points.iter().map(|p| p.mu).collect()
            })
            .collect();
        let (lo, hi) = grid
            .iter()
            .flatten()
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let lo = if lo.is_finite() { lo } else { 0.0 };
        let hi = if hi > lo { hi } else { lo + 1.0 };
        // Cell edges: midpoints in log v and in T, extended by half a step at the ends.
        let edges = |xs: &[f64], log: bool| -> Vec<f64> {
            let f = |x: f64| if log { x.log10() } else { x };
            let g = |x: f64| if log { 10f64.powf(x) } else { x };
            let n = xs.len();
            let mut e = Vec::with_capacity(n + 1);
            let step = if n > 1 { f(xs[1]) - f(xs[0]) } else { 1.0 };
            let last = if n > 1 {
                f(xs[n - 1]) - f(xs[n - 2])
            } else {
                1.0
            };
            e.push(g(f(xs[0]) - step / 2.0));
            for w in xs.windows(2) {
                e.push(g((f(w[0]) + f(w[1])) / 2.0));
            }
            e.push(g(f(xs[n - 1]) + last / 2.0));
            e
        };
        let mut order: Vec<usize> = (0..temps.len()).collect();
        order.sort_by(|&a, &b| temps[a].total_cmp(&temps[b]));
        let sorted_t: Vec<f64> = order.iter().map(|&i| temps[i]).collect();
        let (ve, te) = (edges(v, true), edges(&sorted_t, false));
        let (vlo, vhi) = (ve[0].min(ve[ve.len() - 1]), ve[0].max(ve[ve.len() - 1]));
        let (map_area, bar_area) = area.split_horizontally(area.dim_in_pixel().0 as i32 - 150);
        let mut chart = ChartBuilder::on(&map_area)
            .margin(16)
            .x_label_area_size(64)
            .y_label_area_size(90)
            .build_cartesian_2d((vlo..vhi).log_scale(), te[0]..te[te.len() - 1])?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("sliding velocity v (m/s)")
            .y_desc(y_desc)
            .x_label_formatter(&decade_label)
            .y_label_formatter(&|t| trim(*t, 3))
            .label_style((FONT, 18))
            .axis_desc_style((FONT, 22))
            .draw()?;
        for (row, &ti) in order.iter().enumerate() {
            for (k, &mu) in grid[ti].iter().enumerate() {
                if !mu.is_finite() {
                    continue; // a point without a result stays blank
                }
                let (x0, x1) = (ve[k].min(ve[k + 1]), ve[k].max(ve[k + 1]));
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x0, te[row]), (x1, te[row + 1])],
                    viridis((mu - lo) / (hi - lo)).filled(),
                )))?;
            }
        }
        // Colour bar.
        let mut bar = ChartBuilder::on(&bar_area)
            .margin_top(16)
            .margin_bottom(80)
            .margin_right(8)
            .y_label_area_size(70)
            .caption("μ", (FONT, 22))
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        bar.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_formatter(&|m| {
                // small friction values (hysteresis alone) need significant digits
                if hi.abs() < 0.1 {
                    format!("{m:.1e}")
                } else {
                    trim(*m, 2)
                }
            })
            .label_style((FONT, 16))
            .draw()?;
        let steps = 100;
        bar.draw_series((0..steps).map(|i| {
            let (a, b) = (
                lo + (hi - lo) * i as f64 / steps as f64,
                lo + (hi - lo) * (i + 1) as f64 / steps as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                viridis((i as f64 + 0.5) / steps as f64).filled(),
            )
        }))?;
        Ok(())
    }
}

/// Viridis (van der Walt & Smith, matplotlib 2.0 default colour map), linearly
/// interpolated between nine of its tabulated colours; `x` in [0, 1].
fn viridis(x: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let x = if x.is_finite() {
        x.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = x * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

fn draw_curves<'a, DB: DrawingBackend + 'a, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    curves: &[Curve],
) -> DrawResult
where
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for c in curves {
        let pts: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|(_, y)| y.is_finite())
            .collect();
        let style = c.colour.stroke_width(c.width);
        match c.dash {
            None => {
                chart.draw_series(LineSeries::new(pts, style))?;
            }
            Some((d, g)) => {
                chart.draw_series(DashedLineSeries::new(pts, d, g, style))?;
            }
        }
    }
    Ok(())
}

/// Splits off a strip on the right of `area` and draws the legend there, outside the
/// curves; returns the area left for the chart.
fn with_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    legend: &Legend,
) -> Result<DrawingArea<DB, Shift>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    if legend.is_empty() {
        return Ok(area.clone());
    }
    let longest = legend
        .iter()
        .map(|(l, _, _)| l.chars().count())
        .max()
        .unwrap_or(0) as i32;
    let width = (70 + 10 * longest).clamp(150, 380);
    let (plot, strip) = area.split_horizontally(area.dim_in_pixel().0 as i32 - width);
    for (i, (label, col, dash)) in legend.iter().enumerate() {
        let y = 40 + 28 * i as i32;
        let pts = vec![(8, y), (48, y)];
        match dash {
            None => strip.draw(&PathElement::new(pts, col.stroke_width(3)))?,
            Some((d, g)) => {
                strip.draw(&DashedPathElement::new(pts, *d, *g, col.stroke_width(3)))?
            }
        }
        strip.draw(&Text::new(
            label.clone(),
            (56, y - 9),
            (FONT, 17).into_font(),
        ))?;
    }
    Ok(plot)
}

/// A band to shade: `(v, low, high)` per velocity and its colour.
type ShadedBand = (Vec<(f64, f64, f64)>, RGBColor);

/// The μ(v) curve of a chunk, drawn 3 px wide, and in the same colour its band as
/// `(v, low, high)` per velocity (NaN where a point has none) if its instance has one.
fn mu_series(
    v: &[f64],
    c: &ChunkValues,
    colour: RGBColor,
    dash: Option<(u32, u32)>,
) -> (Curve, Option<ShadedBand>) {
    let curve = Curve {
        points: v.iter().zip(&c.points).map(|(&v, p)| (v, p.mu)).collect(),
        colour,
        dash,
        width: 3,
    };
    let band = c.bands.as_ref().map(|bands| {
        let edges = v.iter().zip(bands).map(|(&v, b)| (v, b.low, b.high));
        (edges.collect(), colour)
    });
    (curve, band)
}

/// The outline of a band `(v, low, high)`: its upper edge forward, then its lower edge
/// back.
fn band_outline(band: &[(f64, f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    let upper = band.iter().map(|q| (q.0, q.2));
    upper.chain(band.iter().rev().map(|q| (q.0, q.1)))
}

/// The legend line of a shaded band.
fn band_legend(u: &rubfric::scenario::Uncertainty) -> String {
    match u.rule {
        rubfric::scenario::BandRule::Linearised { .. } => "band: 95 % (linearised)".into(),
        rubfric::scenario::BandRule::Envelope => "band: envelope of ranges".into(),
    }
}

/// Draws each band as shaded polygons, one per run of consecutive points that have a
/// band (a point without one leaves a gap rather than a guessed edge).
fn draw_bands<'a, DB: DrawingBackend + 'a, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    bands: &[ShadedBand],
) -> DrawResult
where
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (band, colour) in bands {
        let runs = band.split(|q| !(q.1.is_finite() && q.2.is_finite()));
        for run in runs.filter(|r| r.len() >= 2) {
            let outline: Vec<(f64, f64)> = band_outline(run).collect();
            chart.draw_series(std::iter::once(Polygon::new(
                outline,
                colour.mix(0.2).filled(),
            )))?;
        }
    }
    Ok(())
}

fn linear_mu_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    v: &[f64],
    curves: &[Curve],
    bands: &[ShadedBand],
    y_desc: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let velocities = log_range(v.iter().copied()).unwrap_or((1e-6, 10.0));
    let ys = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .chain(
            bands
                .iter()
                .flat_map(|(b, _)| b.iter().flat_map(|q| [q.1, q.2])),
        );
    let mut chart = linear_chart(area, velocities, linear_range(ys), y_desc, 22)?;
    draw_bands(&mut chart, bands)?;
    draw_curves(&mut chart, curves)
}

/// The range of a linear axis over `ys` (the finite ones) and 0: from the least to 8 %
/// above the greatest, or to 1 above the least where that is not above it.
fn linear_range(ys: impl Iterator<Item = f64>) -> (f64, f64) {
    let finite = ys.filter(|y| y.is_finite());
    let (ymin, ymax) = finite.fold((0.0, 0.0), |(lo, hi), y| (f64::min(lo, y), f64::max(hi, y)));
    let ymax = if ymax > ymin { ymax * 1.08 } else { ymin + 1.0 };
    (ymin, ymax)
}

/// The chart of μ (linear, `y`) against log v (`v`) of the run's μ(v) plots and the fit's,
/// its axes drawn with `y_desc`, in `desc_size` pt.
fn linear_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    (vlo, vhi): (f64, f64),
    (ymin, ymax): (f64, f64),
    y_desc: &str,
    desc_size: u32,
) -> Result<LinearChart<'a, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .margin_right(30)
        .x_label_area_size(60)
        .y_label_area_size(80)
        .build_cartesian_2d((vlo..vhi).log_scale(), ymin..ymax)?;
    chart
        .configure_mesh()
        .x_desc("sliding velocity v (m/s)")
        .y_desc(y_desc)
        .x_label_formatter(&decade_label)
        .y_label_formatter(&|y| trim(*y, 2))
        .label_style((FONT, 18))
        .axis_desc_style((FONT, desc_size))
        .light_line_style(BLACK.mix(0.05))
        .bold_line_style(BLACK.mix(0.15))
        .draw()?;
    Ok(chart)
}

/// A chart of [`linear_chart`]: linear y against log x.
type LinearChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<LogCoord<f64>, RangedCoordf64>>;

fn log_log_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    v: &[f64],
    curves: &[Curve],
    y_desc: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (vlo, vhi) = log_range(v.iter().copied()).unwrap_or((1e-6, 10.0));
    let (ylo, yhi) =
        log_range(curves.iter().flat_map(|c| c.points.iter().map(|p| p.1))).unwrap_or((1e-3, 1.0));
    let mut chart = ChartBuilder::on(area)
        .margin(16)
        .margin_right(30)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d((vlo..vhi).log_scale(), (ylo..yhi).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("sliding velocity v (m/s)")
        .y_desc(y_desc)
        .x_label_formatter(&decade_label)
        .y_label_formatter(&|y| {
            let l = decade_label(y);
            if l.is_empty() {
                trim(*y, 3)
            } else {
                l
            }
        })
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 22))
        .light_line_style(BLACK.mix(0.05))
        .bold_line_style(BLACK.mix(0.15))
        .draw()?;
    let positive: Vec<Curve> = curves
        .iter()
        .map(|c| Curve {
            points: c.points.iter().copied().filter(|p| p.1 > 0.0).collect(),
            colour: c.colour,
            dash: c.dash,
            width: c.width,
        })
        .collect();
    draw_curves(&mut chart, &positive)
}

/// One panel of `rubfric fit`'s plot: the measured points of one temperature, pressure
/// and standstill time, and the fitted curve `(v, μ, lower, upper)` with its band.
pub struct FitPanel {
    /// Legend label (temperature, pressure).
    pub label: String,
    /// Measured `(v, μ)`.
    pub data: Vec<(f64, f64)>,
    /// Fitted `(v, μ, band low, band high)`.
    pub curve: Vec<(f64, f64, f64, f64)>,
}

/// The plot of `rubfric fit`: μ against log v, per panel a colour: the measured points as
/// circles, the fitted curve solid and its 95 % confidence band shaded.
pub fn render_fit(
    title: &str,
    panels: &[FitPanel],
    format: ImageFormat,
) -> Result<Vec<u8>, String> {
    register_font();
    match format {
        ImageFormat::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
                draw_fit(&root, title, panels).map_err(|e| e.to_string())?;
                root.present().map_err(|e| e.to_string())?;
            }
            Ok(svg.into_bytes())
        }
        ImageFormat::Png => {
            let mut rgb = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, SIZE).into_drawing_area();
                draw_fit(&root, title, panels).map_err(|e| e.to_string())?;
                root.present().map_err(|e| e.to_string())?;
            }
            encode_png(&rgb, SIZE).map_err(|e| e.to_string())
        }
    }
}

fn draw_fit<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &[FitPanel],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let (title_area, body) = root.split_vertically(56);
    title_area.titled(title, (FONT, 24).into_font())?;
    let legend: Legend = panels
        .iter()
        .enumerate()
        .map(|(i, p)| (p.label.clone(), colour(i), None))
        .collect();
    let area = with_legend(&body, &legend)?;
    let velocities = panels.iter().flat_map(|p| {
        p.data
            .iter()
            .map(|d| d.0)
            .chain(p.curve.iter().map(|c| c.0))
    });
    let velocities = log_range(velocities).unwrap_or((1e-6, 10.0));
    let ys = panels.iter().flat_map(|p| {
        p.data
            .iter()
            .map(|d| d.1)
            .chain(p.curve.iter().flat_map(|c| [c.2, c.3]))
    });
    let y_desc = "friction coefficient μ (points: measured; line: fitted, band: 95 %)";
    let mut chart = linear_chart(&area, velocities, linear_range(ys), y_desc, 20)?;
    for (i, p) in panels.iter().enumerate() {
        let c = colour(i);
        let edges: Vec<(f64, f64, f64)> = p.curve.iter().map(|q| (q.0, q.2, q.3)).collect();
        // one polygon through the finite edge points (unlike draw_bands, which leaves gaps)
        let band: Vec<(f64, f64)> = band_outline(&edges).filter(|q| q.1.is_finite()).collect();
        if band.len() > 2 {
            chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.2).filled())))?;
        }
        let curve = Curve {
            points: p.curve.iter().map(|q| (q.0, q.1)).collect(),
            colour: c,
            dash: None,
            width: 3,
        };
        draw_curves(&mut chart, &[curve])?;
        chart.draw_series(
            p.data
                .iter()
                .filter(|d| d.0 > 0.0 && d.1.is_finite())
                .map(|&(v, mu)| Circle::new((v, mu), 4, c.stroke_width(2))),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn font_is_valid() {
        assert!(plotters::style::register_font("test-font", FontStyle::Normal, FONT_BYTES).is_ok());
    }

    #[test]
    fn labels() {
        assert_eq!(pressure_label(3e5), "0.3 MPa");
        assert_eq!(pressure_label(5e4), "50 kPa");
        assert_eq!(celsius_label(293.15), "20 °C");
        assert_eq!(celsius_label(273.15), "0 °C");
        assert_eq!(decade_label(&1e-3), "10⁻³");
        assert_eq!(decade_label(&2e-3), "");
        assert_eq!(
            slug("mu_velocity-persson q1=1e6-0.3 MPa"),
            "mu_velocity-persson_q1_1e6-0.3_MPa"
        );
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
    }
}
