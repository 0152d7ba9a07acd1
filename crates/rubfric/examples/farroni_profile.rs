//! Profiling harness of the Farroni fast path (benches/farroni.rs):
//! `valgrind --tool=callgrind --toggle-collect='*farroni_profile::repeat*'
//! target/release/examples/farroni_profile SUM PRESSURE N [PAUSE_S]`, SUM `every` (the
//! reference sum over every harmonic) or `blocked` (the fast path's default), PRESSURE in Pa
//! (sbr_tread, 40 C, 1 cm/s, sinusoid 5 mm / 0.1 mm, the bench's points), N repetitions.
//! Only the repetitions are counted (the depth table is built before), so the instructions
//! of one μ point are the collected total divided by N. The table takes minutes under
//! callgrind; with `--instr-atstart=no` and a pause, the harness prints `ready` once the
//! model is prepared and waits PAUSE_S seconds for `callgrind_control -i on PID`.
use rubfric::friction::farroni::{FarroniModel, FarroniOptions, HarmonicSum};
use rubfric::friction::Conditions;
use rubfric::material::builtin;
use std::hint::black_box;

#[inline(never)]
fn repeat(m: &FarroniModel, c: &Conditions, sum: HarmonicSum, count: usize) -> f64 {
    (0..count)
        .map(|_| m.state_summed(black_box(c), sum).unwrap().mu)
        .sum::<f64>()
        / count.max(1) as f64
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: farroni_profile every|blocked PRESSURE_PA N";
    let sum = match args.get(1).map(String::as_str) {
        Some("every") => HarmonicSum::Every,
        Some("blocked") => HarmonicSum::Blocked,
        _ => panic!("{usage}"),
    };
    let pressure: f64 = args.get(2).and_then(|s| s.parse().ok()).expect(usage);
    let count: usize = args.get(3).and_then(|s| s.parse().ok()).expect(usage);
    let compound = builtin::compound("sbr_tread").unwrap();
    let m = FarroniModel::new(compound, 5e-3, 1e-4, FarroniOptions::default()).unwrap();
    let c = Conditions::new(0.01, 313.15, pressure);
    let s = m.state_summed(&c, sum).unwrap();
    if let Some(pause) = args.get(4).and_then(|s| s.parse::<f64>().ok()) {
        println!("ready");
        std::thread::sleep(std::time::Duration::from_secs_f64(pause));
    }
    let mu = repeat(&m, &c, sum, count);
    println!(
        "{sum:?} p {pressure} Pa: mu {mu:.10e}, N/lambda {:.4}, {} harmonics",
        s.contact.half_width / 5e-3,
        s.harmonics
    );
}
