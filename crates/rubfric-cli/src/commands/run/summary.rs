//! `summary.json`: the run's inputs, peaks, points without a result, timing, and the
//! sensitivity bands of its models.

use super::{Failure, Source};
use crate::output::json_number;
use rubfric::fit::ResidualForm;
use rubfric::friction::OptionValue;
use rubfric::scenario::{BandRule, ChunkValues, Plan, Scenario, Spread};
use serde_json::json;

/// Points listed one by one in `summary.json` (all are counted).
const LISTED_FAILURES: usize = 100;

pub(super) struct Timing {
    pub wall_seconds: f64,
    pub compute_seconds: f64,
    pub threads: usize,
    pub computed: usize,
    pub resumed: usize,
}

pub(super) fn summary_json(
    scenario: &Scenario,
    source: &Source,
    plan: &Plan,
    peak_list: &[rubfric::scenario::Peak],
    failures: &[Failure],
    files: &[String],
    t: Timing,
) -> serde_json::Value {
    let numbers = |v: &[f64]| v.iter().map(|&x| json_number(x)).collect::<Vec<_>>();
    let option_json = |v: &OptionValue| match v {
        OptionValue::Number(x) => json_number(*x),
        OptionValue::Integer(i) => json!(i),
        OptionValue::Bool(b) => json!(b),
        OptionValue::Text(s) => json!(s),
    };
    let failed: Vec<_> = failures
        .iter()
        .take(LISTED_FAILURES)
        .map(|f| {
            json!({
                "model": f.model,
                "velocity_m_per_s": json_number(f.velocity),
                "temperature_k": json_number(f.temperature),
                "pressure_pa": json_number(f.pressure),
                "standstill_time_s": f.standstill_time.map(json_number),
                "status": f.reason,
            })
        })
        .collect();
    let models: Vec<_> = scenario
        .models
        .iter()
        .map(|m| {
            let options: serde_json::Map<String, serde_json::Value> = m
                .options
                .iter()
                .map(|(k, v)| (k.to_string(), option_json(v)))
                .collect();
            json!({ "name": m.name, "options": options })
        })
        .collect();
    let sweep: Vec<_> = scenario
        .sweep
        .iter()
        .map(|a| json!({ "parameter": a.parameter, "column": a.spec.column_name(), "values": a.values.iter().map(option_json).collect::<Vec<_>>(), "models": a.models }))
        .collect();
    let peaks: Vec<_> = peak_list
        .iter()
        .map(|p| {
            let inst = &plan.instances[p.instance];
            let parameters: serde_json::Map<String, serde_json::Value> = plan
                .sweep
                .iter()
                .zip(&inst.parameters)
                .filter_map(|(a, v)| v.as_ref().map(|v| (a.spec.column_name(), option_json(v))))
                .collect();
            json!({
                "model": inst.model,
                "label": inst.label,
                "parameters": parameters,
                "temperature_k": json_number(p.temperature),
                "pressure_pa": json_number(p.pressure),
                "standstill_time_s": p.standstill_time.map(json_number),
                "mu_max": json_number(p.mu),
                "velocity_at_max_m_per_s": json_number(p.velocity),
            })
        })
        .collect();
    json!({
        "rubfric_version": env!("CARGO_PKG_VERSION"),
        "scenario": {
            "source": source.name,
            "title": scenario.title,
            "compound": scenario.compound,
            "surface": scenario.surface.describe(),
            "velocities_m_per_s": numbers(&plan.velocities),
            "temperatures_k": numbers(&plan.temperatures),
            "pressures_pa": numbers(&plan.pressures),
            "standstill_times_s": numbers(&plan.standstill_times),
            "models": models,
            "sweep": sweep,
            "text": scenario.text,
        },
        "points": plan.point_count(),
        "complete": failures.is_empty(),
        "points_without_result": failures.len(),
        "failed_points": failed,
        "chunks": plan.chunks.len(),
        "peaks": peaks,
        "timing": {
            "wall_seconds": json_number(t.wall_seconds),
            "compute_seconds": json_number(t.compute_seconds),
            "threads": t.threads,
            "chunks_computed": t.computed,
            "chunks_from_journal": t.resumed,
        },
        "files": files,
    })
}

/// The bands of a run's models: how many points of each model's instances have none, and
/// the first reason.
pub(crate) struct BandCount {
    pub model: String,
    pub points_without_band: usize,
    pub first_reason: Option<String>,
}

/// One [`BandCount`] per model with an uncertainty, in scenario order.
pub(crate) fn band_counts(
    scenario: &Scenario,
    plan: &Plan,
    values: &[ChunkValues],
) -> Vec<BandCount> {
    scenario
        .models
        .iter()
        .filter(|m| m.uncertainty.is_some())
        .map(|m| {
            let mut count = BandCount {
                model: m.name.clone(),
                points_without_band: 0,
                first_reason: None,
            };
            for (chunk, v) in plan.chunks.iter().zip(values) {
                if plan.instances[chunk.instance].model != m.name {
                    continue;
                }
                for b in v.bands.iter().flatten() {
                    if let Some(reason) = &b.status {
                        count.points_without_band += 1;
                        count.first_reason.get_or_insert_with(|| reason.clone());
                    }
                }
            }
            count
        })
        .collect()
}

/// The `bands` entry of `summary.json`: per model, the rule, its inputs and the points
/// without a band.
pub(super) fn bands_json(scenario: &Scenario, counts: &[BandCount]) -> serde_json::Value {
    let list: Vec<_> = counts
        .iter()
        .filter_map(|c| {
            let m = scenario.models.iter().find(|m| m.name == c.model)?;
            let u = m.uncertainty.as_ref()?;
            let options: Vec<_> = u
                .options
                .iter()
                .map(|o| {
                    let mut entry = json!({
                        "name": o.spec.name,
                        "column": o.spec.column_name(),
                        "value": json_number(o.value),
                    });
                    if let Some(map) = entry.as_object_mut() {
                        match o.spread {
                            Spread::StandardError(s) => {
                                map.insert("standard_error".into(), json_number(s));
                            }
                            Spread::Range(low, high) => {
                                map.insert("low".into(), json_number(low));
                                map.insert("high".into(), json_number(high));
                            }
                        }
                    }
                    entry
                })
                .collect();
            let mut entry = json!({
                "model": m.name,
                "rule": u.rule_name(),
                "description": u.description(),
                "options": options,
                "perturbed_models_per_instance": u.perturbations().len(),
                "points_without_band": c.points_without_band,
                "first_reason_without_band": c.first_reason,
                "fitted_file": u.fitted_file.as_ref().map(|(p, _)| p.display().to_string()),
            });
            if let (
                Some(map),
                BandRule::Linearised {
                    correlation,
                    quantile,
                    degrees_of_freedom,
                    form,
                    ..
                },
            ) = (entry.as_object_mut(), &u.rule)
            {
                map.insert("level".into(), json!(0.95));
                map.insert("quantile".into(), json_number(*quantile));
                map.insert("degrees_of_freedom".into(), json!(degrees_of_freedom));
                map.insert(
                    "scale".into(),
                    json!(match form {
                        ResidualForm::Log => "log",
                        ResidualForm::Linear => "linear",
                    }),
                );
                map.insert(
                    "correlation".into(),
                    json!(correlation
                        .iter()
                        .map(|r| r.iter().map(|&x| json_number(x)).collect::<Vec<_>>())
                        .collect::<Vec<_>>()),
                );
            }
            Some(entry)
        })
        .collect();
    json!(list)
}
