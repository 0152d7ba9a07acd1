//! Timing harness of the Persson fit benchmark (benches/fit.rs):
//! `target/release/examples/fit_profile WAY N` runs the three-parameter fit of
//! [`PerssonRoundTrip`] N times, WAY `kept` (the entry's builder, which keeps the angular
//! tables between preparations) or `plain` (the model prepared from scratch at every
//! evaluation), and prints the model preparations per fit, the seconds of one fit and the
//! fitted values with their standard errors (to compare the two ways and two builds).
use rubfric::fit::synthetic::PerssonRoundTrip;
use rubfric::fit::{fit_model, ModelFitProblem, ResidualForm};
use rubfric::friction::{FrictionError, FrictionModel, ModelBuilder, ModelEntry, ModelOptions};
use rubfric::material::Compound;
use rubfric::surface::input::Surface;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

static PREPARATIONS: AtomicUsize = AtomicUsize::new(0);

fn persson() -> ModelEntry {
    rubfric::friction::persson::entry::entry()
}

/// A builder that counts its preparations.
struct Counting<'a>(Box<dyn ModelBuilder + 'a>);

impl ModelBuilder for Counting<'_> {
    fn build(&self, options: &ModelOptions) -> Result<Box<dyn FrictionModel>, FrictionError> {
        PREPARATIONS.fetch_add(1, Ordering::Relaxed);
        self.0.build(options)
    }
}

fn counted_plain(
    o: &ModelOptions,
    compound: &Compound,
    surface: &Surface,
) -> Result<Box<dyn FrictionModel>, FrictionError> {
    PREPARATIONS.fetch_add(1, Ordering::Relaxed);
    (persson().build)(o, compound, surface)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let way = args.get(1).map_or("kept", String::as_str);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    let example = PerssonRoundTrip::new(4).unwrap();
    let entry = match way {
        "kept" => ModelEntry {
            builder: Some(|c, s| Box::new(Counting((persson().builder.unwrap())(c, s)))),
            ..example.entry
        },
        "plain" => ModelEntry {
            build: counted_plain,
            builder: None,
            ..example.entry
        },
        other => panic!("unknown way {other}: kept or plain"),
    };
    let (fixed, parameters) = example.three_parameters();
    let problem = ModelFitProblem {
        entry: &entry,
        fixed: &fixed,
        compound: &example.compound,
        surface: &example.surface,
        data: &example.data,
        parameters: &parameters,
        residuals: ResidualForm::Log,
    };
    for _ in 0..n {
        PREPARATIONS.store(0, Ordering::Relaxed);
        let start = Instant::now();
        let fit = fit_model(&problem).unwrap();
        let seconds = start.elapsed().as_secs_f64();
        println!(
            "{way}: {:.4} s, {} preparations ({} optimiser evaluations)",
            seconds,
            PREPARATIONS.load(Ordering::Relaxed),
            fit.evaluations
        );
        for name in &fit.names {
            let (value, se) = fit.estimate(name).unwrap();
            println!("  {name} = {value:.17e} ± {se:.17e}");
        }
    }
}
