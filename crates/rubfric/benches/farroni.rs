//! Farroni-Russo-Timpone benchmarks: `cargo bench -p rubfric --bench farroni`.
//!
//! Targets (issue #19): a μ point <= 10 µs on the fast path once the model is prepared (the
//! reference sum over every harmonic, `HarmonicSum::Every`, timed beside it); the
//! seed's 200 × 200 × 50 grid (`grid = "paper"`, the reference) and the preparation (the
//! depth table, built once per setup and shared in the process) are timed on their own.

use criterion::{criterion_group, criterion_main, Criterion};
use rubfric::friction::farroni::field::{FieldSetup, GammaTable, LateralMean};
use rubfric::friction::farroni::{
    Evaluation, FarroniModel, FarroniOptions, HarmonicSum, VolumeGrid,
};
use rubfric::friction::{Conditions, FrictionModel};
use rubfric::material::builtin;
use std::f64::consts::PI;
use std::hint::black_box;

const LAMBDA: f64 = 5e-3;
const AMPLITUDE: f64 = 1e-4;

fn model(evaluation: Evaluation) -> FarroniModel {
    let compound = builtin::compound("sbr_tread").unwrap();
    FarroniModel::new(
        compound,
        LAMBDA,
        AMPLITUDE,
        FarroniOptions {
            evaluation,
            ..FarroniOptions::default()
        },
    )
    .unwrap()
}

fn benches(c: &mut Criterion) {
    let fast = model(Evaluation::Fast);
    // 40 C, 1 cm/s: N/λ = 0.18 (0.2 MPa), 0.039 (10 kPa), 0.012 (1 kPa, near the range's
    // edge N/λ = 0.01, the most harmonics) and full contact (3 MPa)
    for (label, pressure) in [
        ("0.2 MPa", 2e5),
        ("10 kPa", 1e4),
        ("1 kPa", 1e3),
        ("3 MPa", 3e6),
    ] {
        let point = Conditions::new(0.01, 313.15, pressure);
        c.bench_function(&format!("farroni mu point (40 C, 1 cm/s, {label})"), |b| {
            b.iter(|| black_box(fast.evaluate(black_box(&point)).unwrap().mu))
        });
        // the reference sum over every harmonic (the fast path before its blocked sum),
        // timed right after the fast path
        if pressure < 1e6 {
            c.bench_function(
                &format!("farroni mu point, every harmonic summed (40 C, 1 cm/s, {label})"),
                |b| {
                    b.iter(|| {
                        black_box(
                            fast.state_summed(black_box(&point), HarmonicSum::Every)
                                .unwrap()
                                .mu,
                        )
                    })
                },
            );
        }
    }
    let mut group = c.benchmark_group("slow");
    group.sample_size(10);
    let paper = model(Evaluation::Grid(VolumeGrid::PAPER));
    let point = Conditions::new(0.01, 313.15, 2e5);
    group.bench_function(
        "farroni mu point, paper grid 200 x 200 x 50 (0.2 MPa)",
        |b| b.iter(|| black_box(paper.evaluate(black_box(&point)).unwrap().mu)),
    );
    let setup = FieldSetup {
        friction: 0.0,
        depth: 2.0 * PI * 8e-3 / LAMBDA,
        lateral: LateralMean::Confined,
    };
    group.bench_function(
        "farroni preparation: one depth table (default setup)",
        |b| b.iter(|| black_box(GammaTable::build(&setup).unwrap())),
    );
    group.finish();
}

criterion_group!(farroni, benches);
criterion_main!(farroni);
