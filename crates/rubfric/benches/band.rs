//! Sensitivity-band benchmarks: `cargo bench --workspace --bench band`.
//!
//! A Persson scenario (sbr_tread on the self-affine road of the fit's round trip, no
//! flash heating, Persson's shear law) with a linearised band on q1 and τ_f0 (four
//! perturbed models beside the central one), 20 velocities × 3 temperatures at 0.3 MPa:
//! the preparation of the plan (central and perturbed models) and the whole computation
//! (preparation and every chunk with its band), through the entries' builders (the
//! product catalog) and with every model prepared from scratch (the same catalog with
//! the builders removed: how the plan prepared its models before it used them).

use criterion::{criterion_group, criterion_main, Criterion};
use rubfric::friction::{Catalog, ModelEntry};
use rubfric::scenario::{parse_scenario, Plan};
use rubfric::surface::resolve_surface;
use std::hint::black_box;
use std::path::Path;
use std::sync::atomic::AtomicBool;

const SCENARIO: &str = r#"
compound = "builtin:sbr_tread"
[surface]
self_affine = { hurst = 0.86, c0 = "6.75e-16 m^4", q0 = "1.62e3 1/m", q1 = "1e6 1/m" }
[conditions]
velocities = "1e-7 m/s:1 m/s:20"
temperatures = ["0 C", "20 C", "40 C"]
pressures = [300000.0]
[models.persson]
flash = false
adhesion = "persson"
q1 = "2e5 1/m"
adhesion_peak_shear_stress = "4 MPa"
adhesion_peak_velocity = "1e-3 m/s"
adhesion_width = 0.08
[uncertainty.persson]
q1 = { standard_error = "10 %" }
adhesion_peak_shear_stress = { standard_error = "0.5 MPa" }
"#;

fn benches(c: &mut Criterion) {
    let product = Catalog::product();
    let from_scratch = Catalog::from_entries(
        product
            .entries()
            .iter()
            .map(|e| ModelEntry {
                builder: None,
                ..*e
            })
            .collect(),
    );
    let scenario = parse_scenario(SCENARIO, Path::new("."), &product).unwrap();
    let compound = scenario.load_compound().unwrap();
    let surface = resolve_surface(&scenario.surface).unwrap();
    let mut group = c.benchmark_group("slow");
    group.sample_size(10);
    for (name, catalog) in [("builder", &product), ("from scratch", &from_scratch)] {
        group.bench_function(format!("persson band plan, {name}"), |b| {
            b.iter(|| {
                black_box(
                    Plan::new(&scenario, catalog, &compound, &surface)
                        .unwrap()
                        .chunks
                        .len(),
                )
            })
        });
        group.bench_function(format!("persson band run, {name}"), |b| {
            b.iter(|| {
                let plan = Plan::new(&scenario, catalog, &compound, &surface).unwrap();
                let all: Vec<usize> = (0..plan.chunks.len()).collect();
                let values = plan
                    .run(&all, &AtomicBool::new(false), &|_, _| Ok(()))
                    .unwrap();
                black_box(values.len())
            })
        });
    }
    group.finish();
}

criterion_group!(band, benches);
criterion_main!(band);
