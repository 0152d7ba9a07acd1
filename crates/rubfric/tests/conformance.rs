//! The contract every model of the catalog keeps, checked over every entry of
//! [`Catalog::product`] (with the `toy-model` feature, which the test builds enable, the
//! closed-form toy model too). A new model gets these checks by its catalog line; its
//! entry's `example` fragment (compound, surface, options) is the setup.
//!
//! On a grid of extreme valid conditions (1e-10..1e3 m/s, -60..200 C, 1 kPa..20 MPa; with
//! standstill times for a model of static friction):
//! * a point has a result or a status with a reason, never both and never neither, and at
//!   ordinary conditions (20 C, 0.3 MPa) every speed of the grid up to 100 m/s has a result;
//!   the grid's faster speeds (316 and 1000 m/s) may carry a status for any model. 100 m/s
//!   is far beyond the sliding speed of any tire (a locked wheel slides at the vehicle's
//!   speed, below ~80 m/s) or seal, while at 1000 m/s the excitation of a road's finer scales
//!   (2 pi v/lambda up to ~1e10 rad/s) reaches a tread compound's glass transition even at
//!   20 C, where a model built on rubber-elastic contact may rightly say it has no answer;
//! * a result is finite, its contributions sum to `mu`, and `0 <= A/A0 <= 1` where given;
//! * the scenario runner gives the same table, byte for byte, on 1 and on 2 threads;
//! * every option's value written into a scenario (and given as `--option KEY=VALUE` text)
//!   reads back as the same value, and every such value prepares the model or is refused
//!   with an error (never a panic);
//! * an entry's builder (`ModelEntry::builder`, which keeps preparation between models of
//!   different options) gives, option set after option set, the models its `build` gives,
//!   to the last bit.

use rubfric::friction::{
    Catalog, Conditions, ModelEntry, OptionKind, OptionSpec, OptionValue, Range,
};
use rubfric::scenario::{parse_scenario, Plan, ResultsTable, Scenario};
use rubfric::surface::resolve_surface;
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// Extreme valid conditions: 27 speeds, 3 temperatures, 3 pressures.
const GRID: &str = r#"
[conditions]
velocities = "1e-10 m/s:1e3 m/s:27"
temperatures = ["-60 C", "20 C", "200 C"]
pressures = ["1 kPa", "0.3 MPa", "20 MPa"]
"#;

/// The fastest speed of the grid at which every model must give a result at ordinary
/// conditions (module docs), m/s.
const ORDINARY_SPEED_LIMIT: f64 = 100.0;

/// Standstill times added to the grid of a model of static friction.
const STANDSTILLS: &str = "standstill_times = [\"1 s\", \"10 h\"]\n";

fn scenario_of(entry: &ModelEntry, extra: &str) -> Scenario {
    let mut text = format!("{}\n{extra}{GRID}", entry.example);
    if entry.static_friction {
        text.push_str(STANDSTILLS);
    }
    parse_scenario(&text, Path::new("."), &Catalog::product())
        .unwrap_or_else(|e| panic!("{}: example scenario: {e}", entry.name))
}

/// The scenario's plan run on a pool of `threads`, as the results CSV, with the plan's
/// values.
fn run(scenario: &Scenario, threads: usize) -> (String, Plan, Vec<rubfric::scenario::ChunkValues>) {
    let catalog = Catalog::product();
    let compound = scenario.load_compound().unwrap();
    let surface = resolve_surface(&scenario.surface).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let plan = Plan::new(scenario, &catalog, &compound, &surface).unwrap();
        let all: Vec<usize> = (0..plan.chunks.len()).collect();
        let values = plan
            .run(&all, &AtomicBool::new(false), &|_, _| Ok(()))
            .unwrap();
        let csv = ResultsTable::new(&plan, &values).to_csv();
        (csv, plan, values)
    })
}

fn every_entry() -> Vec<ModelEntry> {
    let entries = Catalog::product().entries().to_vec();
    assert!(entries.len() >= 2, "the catalog lists the product models");
    entries
}

#[test]
fn every_point_has_a_finite_result_or_a_status() {
    for entry in every_entry() {
        let scenario = scenario_of(&entry, "");
        let (_, plan, values) = run(&scenario, 2);
        let (mut results, mut statuses, mut ordinary_results) = (0, 0, 0);
        for (chunk, chunk_values) in plan.chunks.iter().zip(&values) {
            let instance = &plan.instances[chunk.instance];
            // ordinary conditions, where every model must give a result at every speed up to
            // ORDINARY_SPEED_LIMIT
            let ordinary_state = scenario.conditions.temperatures[chunk.temperature] == 293.15
                && scenario.conditions.pressures[chunk.pressure] == 3e5;
            for (k, p) in chunk_values.points.iter().enumerate() {
                let ordinary = ordinary_state
                    && scenario.conditions.velocities[k] <= ORDINARY_SPEED_LIMIT * (1.0 + 1e-12);
                let at = format!(
                    "{}: v = {:e} m/s, T = {} K, p = {} Pa, standstill {:?}",
                    entry.name,
                    scenario.conditions.velocities[k],
                    scenario.conditions.temperatures[chunk.temperature],
                    scenario.conditions.pressures[chunk.pressure],
                    chunk
                        .standstill
                        .map(|s| scenario.conditions.standstill_times[s])
                );
                match &p.status {
                    Some(reason) => {
                        statuses += 1;
                        assert!(
                            !ordinary,
                            "{at}: no result at ordinary conditions: {reason}"
                        );
                        assert!(!reason.trim().is_empty(), "{at}: a status without a reason");
                        assert!(p.mu.is_nan(), "{at}: a status and a value {}", p.mu);
                    }
                    None => {
                        results += 1;
                        ordinary_results += usize::from(ordinary);
                        assert!(p.mu.is_finite(), "{at}: mu = {}", p.mu);
                        assert_eq!(
                            p.contributions.len(),
                            instance.contribution_names.len(),
                            "{at}"
                        );
                        let sum: f64 = p.contributions.iter().sum();
                        let scale: f64 = p.contributions.iter().map(|c| c.abs()).sum();
                        assert!(
                            p.contributions.iter().all(|c| c.is_finite()),
                            "{at}: contributions {:?}",
                            p.contributions
                        );
                        assert!(
                            (sum - p.mu).abs() <= 1e-12 * scale.max(p.mu.abs()),
                            "{at}: contributions sum to {sum}, mu = {}",
                            p.mu
                        );
                        // NaN: the model gives no area ratio.
                        assert!(
                            p.area_ratio.is_nan() || (0.0..=1.0).contains(&p.area_ratio),
                            "{at}: A/A0 = {}",
                            p.area_ratio
                        );
                        // NaN: a diagnostic that does not apply at this point.
                        assert!(
                            p.diagnostics.iter().all(|d| !d.is_infinite()),
                            "{at}: diagnostics {:?}",
                            p.diagnostics
                        );
                    }
                }
            }
        }
        assert!(results > 0, "{}: no result at all", entry.name);
        // 25 of the grid's 27 speeds lie at or below the limit; each has a result (once per
        // standstill time for a model of static friction)
        let ordinary_speeds = scenario
            .conditions
            .velocities
            .iter()
            .filter(|&&v| v <= ORDINARY_SPEED_LIMIT * (1.0 + 1e-12))
            .count();
        assert_eq!(ordinary_speeds, 25);
        assert!(
            ordinary_results >= ordinary_speeds,
            "{}: {ordinary_results} results at ordinary conditions",
            entry.name
        );
        eprintln!("{}: {results} results, {statuses} statuses", entry.name);
    }
}

#[test]
fn one_and_two_threads_give_the_same_table() {
    for entry in every_entry() {
        let scenario = scenario_of(&entry, "");
        let (one, _, _) = run(&scenario, 1);
        let (two, _, _) = run(&scenario, 2);
        assert_eq!(one, two, "{}", entry.name);
    }
}

#[test]
fn a_model_of_static_friction_takes_a_standstill_at_rest() {
    for entry in every_entry() {
        let scenario = scenario_of(&entry, "");
        let compound = scenario.load_compound().unwrap();
        let surface = resolve_surface(&scenario.surface).unwrap();
        let model = Catalog::product()
            .build(entry.name, &scenario.models[0].options, &compound, &surface)
            .unwrap();
        let at_rest = Conditions {
            standstill_time: Some(60.0),
            ..Conditions::new(0.0, 293.15, 3e5)
        };
        let result = model.evaluate(&at_rest);
        if entry.static_friction {
            let r = result.unwrap_or_else(|e| panic!("{}: at rest after 60 s: {e}", entry.name));
            assert!(r.mu.is_finite(), "{}", entry.name);
        } else {
            assert!(result.is_err(), "{}: v = 0 accepted", entry.name);
        }
        // v = 0 without a standstill time is no operating point of any model.
        assert!(
            model.evaluate(&Conditions::new(0.0, 293.15, 3e5)).is_err(),
            "{}",
            entry.name
        );
    }
}

/// Values of an option to try: inside its range, for every kind.
fn samples(spec: &OptionSpec) -> Vec<OptionValue> {
    let inside = |range: Range| -> Vec<f64> {
        match range {
            Range::Any => vec![-0.75, 0.0, 2.5],
            Range::Positive => vec![1e-3, 2.5],
            Range::Closed(a, b) => vec![a, a + 0.3 * (b - a), b],
            Range::Open(a, b) => vec![a + 0.3 * (b - a), a + 0.7 * (b - a)],
        }
    };
    match spec.kind {
        OptionKind::Quantity(_) | OptionKind::Number => inside(spec.range)
            .into_iter()
            .map(OptionValue::Number)
            .collect(),
        OptionKind::Integer => vec![OptionValue::Integer(1), OptionValue::Integer(3)],
        OptionKind::Bool => vec![OptionValue::Bool(true), OptionValue::Bool(false)],
        OptionKind::Choice(words) => words
            .iter()
            .map(|w| OptionValue::Text(w.to_string()))
            .collect(),
    }
}

/// The `--option KEY=VALUE` text of a value (quantities in their SI unit).
fn command_line_text(spec: &OptionSpec, value: &OptionValue) -> String {
    match (spec.kind, value) {
        (OptionKind::Quantity(kind), OptionValue::Number(x)) => {
            format!("{x:e} {}", kind.si_unit())
        }
        (_, OptionValue::Number(x)) => format!("{x:e}"),
        (_, OptionValue::Integer(i)) => i.to_string(),
        (_, OptionValue::Bool(b)) => b.to_string(),
        (_, OptionValue::Text(s)) => s.clone(),
    }
}

#[test]
fn every_option_round_trips_through_a_scenario_and_the_command_line() {
    let catalog = Catalog::product();
    for entry in every_entry() {
        let base = scenario_of(&entry, "");
        let compound = base.load_compound().unwrap();
        let surface = resolve_surface(&base.surface).unwrap();
        for spec in entry.options {
            for value in samples(spec) {
                let what = format!("{}.{} = {value:?}", entry.name, spec.name);
                // A scenario with this value alone in the model's table.
                let fragment = format!(
                    "{}\n{} = {}\n",
                    header_of(entry.example),
                    spec.name,
                    spec.to_toml(&value)
                );
                let text = format!("{fragment}{GRID}");
                let s = parse_scenario(&text, Path::new("."), &catalog)
                    .unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
                let read = s.models[0].options.get(spec.name);
                assert_eq!(read, Some(&value), "{what}: scenario");
                // The same value as command-line text.
                let cli = command_line_text(spec, &value);
                let from_text = spec
                    .value_from_text(&cli)
                    .and_then(|v| spec.convert(&v))
                    .unwrap_or_else(|e| panic!("{what}: --option {}={cli}: {e}", spec.name));
                match (&from_text, &value) {
                    (OptionValue::Number(a), OptionValue::Number(b)) => assert!(
                        (a - b).abs() <= 1e-15 * b.abs(),
                        "{what}: --option gives {a}"
                    ),
                    _ => assert_eq!(from_text, value, "{what}: --option"),
                }
                // Preparing the model with it works or is refused with a reason.
                if let Err(e) = catalog.build(entry.name, &s.models[0].options, &compound, &surface)
                {
                    assert!(!e.to_string().trim().is_empty(), "{what}");
                }
            }
            // Outside its range (where it has one) the value is refused, naming the key.
            if let Some(outside) = match spec.range {
                Range::Positive => Some(-1.0),
                Range::Closed(_, b) | Range::Open(_, b) => Some(b + 1.0),
                Range::Any => None,
            } {
                if matches!(spec.kind, OptionKind::Quantity(_) | OptionKind::Number) {
                    let text = format!(
                        "{}\n{} = {}\n{GRID}",
                        header_of(entry.example),
                        spec.name,
                        spec.to_toml(&OptionValue::Number(outside))
                    );
                    let e = parse_scenario(&text, Path::new("."), &catalog)
                        .expect_err(&format!("{}.{} = {outside}", entry.name, spec.name))
                        .to_string();
                    let key = format!("models.{}.{}", entry.name, spec.name);
                    assert!(e.contains(&key) && e.contains("must"), "{e}");
                }
            }
        }
    }
}

#[test]
fn a_builder_gives_the_models_of_a_preparation_from_scratch() {
    let conditions = [
        Conditions::new(1e-6, 293.15, 3e5),
        Conditions::new(1e-2, 293.15, 3e5),
        Conditions::new(1.0, 333.15, 1e6),
    ];
    let mut checked = 0;
    for entry in every_entry().into_iter().filter(|e| e.builder.is_some()) {
        let base = scenario_of(&entry, "");
        let compound = base.load_compound().unwrap();
        let surface = resolve_surface(&base.surface).unwrap();
        // one builder for every option set, so that what it kept from the earlier ones is used
        let builder = entry.builder(&compound, &surface);
        let mut option_sets = vec![base.models[0].options.clone()];
        for spec in entry.options {
            for value in samples(spec) {
                let mut options = base.models[0].options.clone();
                options.set(spec.name, value);
                option_sets.push(options);
            }
        }
        for options in &option_sets {
            let what = format!("{} with {options:?}", entry.name);
            match (
                (entry.build)(options, &compound, &surface),
                builder.build(options),
            ) {
                (Ok(plain), Ok(kept)) => {
                    for c in &conditions {
                        let (a, b) = (plain.evaluate(c), kept.evaluate(c));
                        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{what} at {c:?}");
                    }
                    checked += 1;
                }
                (Err(a), Err(b)) => assert_eq!(a, b, "{what}"),
                (a, b) => panic!("{what}: from scratch {:?}, builder {:?}", a.err(), b.err()),
            }
        }
    }
    assert!(checked > 10, "{checked} option sets prepared");
}

/// The example fragment cut after its `[models.NAME]` header (its options dropped).
fn header_of(example: &str) -> String {
    let start = example
        .find("[models.")
        .expect("the example has a [models.NAME] table");
    let end = start + example[start..].find('\n').unwrap_or(example.len() - start);
    example[..end].to_string()
}
