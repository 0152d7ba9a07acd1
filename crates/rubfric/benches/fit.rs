//! Fitting benchmarks: `cargo bench --workspace --bench fit`.
//!
//! Target (issue "From raw measurements to calibrated models"): a Persson fit of 3
//! parameters to 60 data points in under 2 s. The data are those of the engine's Persson
//! round-trip test ([`rubfric::fit::synthetic::PerssonRoundTrip`], noise seed 4: sbr_tread
//! on the self-affine road, no flash heating, Persson's shear law, 20 velocities × 3
//! temperatures, 3 % noise); the fit starts at q1 = 5e5 1/m (true 2e5), τ_f0 = 1 MPa (true
//! 4 MPa), v0 = 1e-2 m/s (true 1e-3 m/s).

use criterion::{criterion_group, criterion_main, Criterion};
use rubfric::fit::synthetic::PerssonRoundTrip;
use rubfric::fit::{fit_model, ModelFitProblem, ResidualForm};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let example = PerssonRoundTrip::new(4).unwrap();
    let (fixed, parameters) = example.three_parameters();
    let problem = ModelFitProblem {
        entry: &example.entry,
        fixed: &fixed,
        compound: &example.compound,
        surface: &example.surface,
        data: &example.data,
        parameters: &parameters,
        residuals: ResidualForm::Log,
    };
    let fit = fit_model(&problem).unwrap();
    println!(
        "persson 3-parameter fit: {} model evaluations, values {:?}",
        fit.evaluations, fit.values
    );
    let mut group = c.benchmark_group("slow");
    group.sample_size(10);
    group.bench_function("persson fit, 3 parameters, 60 points", |b| {
        b.iter(|| black_box(fit_model(black_box(&problem)).unwrap().chi_square))
    });
    group.finish();
}

criterion_group!(fit, benches);
criterion_main!(fit);
