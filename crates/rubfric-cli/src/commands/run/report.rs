//! `index.html`: a self-contained report of a run (inputs, peaks, every plot inline as SVG).

use super::plots::{celsius_label, pressure_label};
use rubfric::scenario::{Peak, Plan, Scenario};

/// HTML-escapes text.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The report page. `figures` are (title, SVG text) pairs.
pub fn html(
    scenario: &Scenario,
    scenario_name: &str,
    plan: &Plan,
    peaks: &[Peak],
    failures: &[super::Failure],
    bands: &[super::BandCount],
    figures: &[(String, String)],
) -> String {
    let title = scenario
        .title
        .clone()
        .unwrap_or_else(|| "rubfric run".into());
    let mut s = String::new();
    s.push_str(&format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>\n\
         body {{ font-family: 'DejaVu Sans', Arial, sans-serif; margin: 2em auto; max-width: 1150px; color: #222; }}\n\
         table {{ border-collapse: collapse; margin: 1em 0; }}\n\
         td, th {{ border: 1px solid #ccc; padding: 0.3em 0.7em; text-align: right; }}\n\
         th {{ background: #f0f0f0; }} td.l, th.l {{ text-align: left; }}\n\
         pre {{ background: #f7f7f7; padding: 1em; overflow-x: auto; }}\n\
         figure {{ margin: 2em 0; }} figure svg {{ max-width: 100%; height: auto; }}\n\
         </style>\n</head>\n<body>\n<h1>{}</h1>\n",
        escape(&title),
        escape(&title)
    ));
    s.push_str(&format!(
        "<p>rubfric {} &middot; scenario: {}</p>\n<h2>Inputs</h2>\n<table>\n",
        env!("CARGO_PKG_VERSION"),
        escape(scenario_name)
    ));
    let row = |k: &str, v: String| {
        format!(
            "<tr><th class=\"l\">{}</th><td class=\"l\">{}</td></tr>\n",
            escape(k),
            escape(&v)
        )
    };
    s.push_str(&row("compound", scenario.compound.clone()));
    s.push_str(&row("surface", scenario.surface.describe()));
    let v = &plan.velocities;
    s.push_str(&row(
        "velocities",
        format!(
            "{} values from {:e} to {:e} m/s",
            v.len(),
            v.first().unwrap_or(&0.0),
            v.last().unwrap_or(&0.0)
        ),
    ));
    s.push_str(&row(
        "temperatures",
        plan.temperatures
            .iter()
            .map(|&t| celsius_label(t))
            .collect::<Vec<_>>()
            .join(", "),
    ));
    s.push_str(&row(
        "pressures",
        plan.pressures
            .iter()
            .map(|&p| pressure_label(p))
            .collect::<Vec<_>>()
            .join(", "),
    ));
    if !plan.standstill_times.is_empty() {
        s.push_str(&row(
            "standstill times",
            plan.standstill_times
                .iter()
                .map(|t| format!("{t} s"))
                .collect::<Vec<_>>()
                .join(", "),
        ));
    }
    for m in &scenario.models {
        let options: Vec<String> = m
            .options
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect();
        s.push_str(&row(
            &format!("model {}", m.name),
            if options.is_empty() {
                "defaults".into()
            } else {
                options.join(", ")
            },
        ));
    }
    for a in &scenario.sweep {
        s.push_str(&row(
            &format!("sweep {}", a.parameter),
            format!(
                "{} (SI) for {}",
                a.values
                    .iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                a.models.join(", ")
            ),
        ));
    }
    s.push_str("</table>\n");
    if !bands.is_empty() {
        s.push_str("<h2>Sensitivity bands</h2>\n<p>The μ(v) plots shade the band of μ that the uncertainty of these options implies; <a href=\"results.csv\">results.csv</a> has it as <code>mu_low</code>, <code>mu_high</code> (and <code>band_status</code> where a point has none).</p>\n<table>\n<tr><th class=\"l\">model</th><th class=\"l\">band</th><th>points without band</th></tr>\n");
        for b in bands {
            let description = scenario
                .models
                .iter()
                .find(|m| m.name == b.model)
                .and_then(|m| m.uncertainty.as_ref())
                .map(|u| u.description())
                .unwrap_or_default();
            s.push_str(&format!(
                "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{}{}</td></tr>\n",
                escape(&b.model),
                escape(&description),
                b.points_without_band,
                b.first_reason
                    .as_ref()
                    .map(|r| format!(" (e.g. {})", escape(r)))
                    .unwrap_or_default()
            ));
        }
        s.push_str("</table>\n");
    }
    s.push_str(
        "<h2>Peak friction</h2>\n<table>\n<tr><th class=\"l\">model</th><th>T</th><th>p</th>",
    );
    let standstill = !plan.standstill_times.is_empty();
    if standstill {
        s.push_str("<th>standstill (s)</th>");
    }
    s.push_str("<th>μ<sub>max</sub></th><th>at v (m/s)</th></tr>\n");
    for p in peaks {
        s.push_str(&format!(
            "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td>",
            escape(&plan.instances[p.instance].label),
            escape(&celsius_label(p.temperature)),
            escape(&pressure_label(p.pressure))
        ));
        if standstill {
            s.push_str(&format!(
                "<td>{}</td>",
                p.standstill_time.unwrap_or(f64::NAN)
            ));
        }
        s.push_str(&format!(
            "<td>{:.4}</td><td>{:.3e}</td></tr>\n",
            p.mu, p.velocity
        ));
    }
    s.push_str("</table>\n<p>Peaks are the largest values on the velocity grid; the full table is <a href=\"results.csv\">results.csv</a>, the summary <a href=\"summary.json\">summary.json</a>.</p>\n");
    if !failures.is_empty() {
        s.push_str(&format!(
            "<h2>Points without a result</h2>\n<p>{} of {} points: the models cannot give them (their row in results.csv has an empty mu and the reason in its status column).</p>\n<table>\n<tr><th class=\"l\">point</th><th class=\"l\">reason</th></tr>\n",
            failures.len(),
            plan.point_count()
        ));
        for f in failures.iter().take(50) {
            s.push_str(&format!(
                "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>\n",
                escape(&f.point),
                escape(&f.reason)
            ));
        }
        if failures.len() > 50 {
            s.push_str(&format!(
                "<tr><td class=\"l\" colspan=\"2\">... and {} more</td></tr>\n",
                failures.len() - 50
            ));
        }
        s.push_str("</table>\n");
    }
    s.push_str("<h2>Plots</h2>\n");
    for (caption, svg) in figures {
        let svg = match svg.find("<svg") {
            Some(i) => &svg[i..],
            None => svg.as_str(),
        };
        s.push_str(&format!(
            "<figure>\n{svg}\n<figcaption>{}</figcaption>\n</figure>\n",
            escape(caption)
        ));
    }
    s.push_str(&format!(
        "<h2>Scenario</h2>\n<pre>{}</pre>\n</body>\n</html>\n",
        escape(&scenario.text)
    ));
    s
}
