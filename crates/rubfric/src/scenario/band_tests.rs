//! Sensitivity bands against independent values: the toy model's closed-form derivatives
//! (linearised band), μ at the ends of a range (envelope), the fit's own prediction band
//! (Persson, from a fitted file), and the errors of bad input.

use super::*;
use crate::fit::{fit_model, FreeParameter, FrictionObservation, ModelFitProblem};
use crate::friction::{
    Conditions, Contribution, FrictionError, FrictionModel, FrictionResult, OptionValue,
};
use crate::scenario::{parse_scenario, ChunkValues, Plan, ResultsTable, Scenario};
use crate::surface::resolve_surface;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::StandardNormal;
use std::sync::atomic::AtomicBool;

const TOY: &str = r#"
compound = "builtin:sbr_tread"
[surface]
kluppel = { fractal_dimension = 2.14, xi_perp = "0.81 mm", xi_par = "3.87 mm" }
[conditions]
velocities = "1e-6 m/s:10 m/s:15"
temperatures = ["20 C", "40 C"]
pressures = [100000.0]
[models.toy]
amplitude = 0.8
shift_per_kelvin = 0.1
"#;

fn parse_with(text: &str, base: &Path, catalog: &Catalog) -> Result<Scenario, String> {
    parse_scenario(text, base, catalog).map_err(|e| e.to_string())
}

fn parse(text: &str) -> Result<Scenario, String> {
    parse_with(text, Path::new("."), &Catalog::product())
}

fn run_on(scenario: &Scenario, catalog: &Catalog, threads: usize) -> (Plan, Vec<ChunkValues>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let compound = scenario.load_compound().unwrap();
        let surface = resolve_surface(&scenario.surface).unwrap();
        let plan = Plan::new(scenario, catalog, &compound, &surface).unwrap();
        let all: Vec<usize> = (0..plan.chunks.len()).collect();
        let values = plan
            .run(&all, &AtomicBool::new(false), &|_, _| Ok(()))
            .unwrap();
        (plan, values)
    })
}

fn run(text: &str) -> (Plan, Vec<ChunkValues>) {
    run_on(&parse(text).unwrap(), &Catalog::product(), 2)
}

#[test]
fn toy_covariance_band_is_the_analytic_propagation() {
    let text = format!(
        "{TOY}[uncertainty.toy]\namplitude = {{ standard_error = 0.05 }}\nshift_per_kelvin = {{ standard_error = \"10 %\" }}\ncorrelation = [[1, 0.4], [0.4, 1]]\n"
    );
    let (plan, values) = run(&text);
    let (a, k) = (0.8, 0.1);
    // natural coordinates ln a, ln k (both options are positive)
    let (sa, sk) = (0.05 / a, 0.01 / k);
    let rho = 0.4;
    let z = normal_975();
    assert!((z - 1.959964).abs() < 1e-6, "{z}");
    let mut checked = 0;
    for (chunk, v) in plan.chunks.iter().zip(&values) {
        let t = plan.temperatures[chunk.temperature];
        let bands = v.bands.as_ref().unwrap();
        for ((&vel, point), band) in plan.velocities.iter().zip(&v.points).zip(bands) {
            // μ = a e^(−x²/8) + c, x = log10 v + k (T − 293.15) + 2
            let x = vel.log10() + k * (t - 293.15) + 2.0;
            let h = a * (-x * x / 8.0).exp();
            let mu = h + 0.2;
            assert!((point.mu - mu).abs() < 1e-14, "{} {mu}", point.mu);
            let g_a = h / mu; // ∂ln μ/∂ln a
            let g_k = k * h * (-x / 4.0) * (t - 293.15) / mu; // ∂ln μ/∂ln k
            let var = g_a * g_a * sa * sa + g_k * g_k * sk * sk + 2.0 * rho * g_a * g_k * sa * sk;
            let half = z * var.sqrt();
            let (low, high) = (mu * (-half).exp(), mu * half.exp());
            assert!(band.status.is_none());
            assert!(
                (band.low - low).abs() <= 1e-7 * low && (band.high - high).abs() <= 1e-7 * high,
                "v = {vel}, T = {t}: band [{}, {}], analytic [{low}, {high}]",
                band.low,
                band.high
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 30);
}

#[test]
fn central_mu_is_the_run_without_uncertainty_bit_for_bit() {
    let (plan, values) = run(&format!("{TOY}[uncertainty.toy]\namplitude = [0.6, 0.9]\n"));
    let (plain_plan, plain) = run(TOY);
    let with = ResultsTable::new(&plan, &values);
    let without = ResultsTable::new(&plain_plan, &plain);
    assert_eq!(
        with.columns.join(","),
        "model,velocity_m_per_s,temperature_k,pressure_pa,mu,mu_low,mu_high,mu_hysteresis,mu_adhesion,mu_breakloose,area_ratio,shift_decades,status,band_status"
    );
    assert!(!without.columns.iter().any(|c| c.contains("low")));
    let stripped = with
        .without_column("mu_low")
        .without_column("mu_high")
        .without_column("band_status");
    assert_eq!(stripped.to_csv(), without.to_csv());
}

#[test]
fn range_band_on_a_monotone_option_is_mu_at_the_ends() {
    // μ rises with the amplitude: the envelope is μ at a = 0.6 and at a = 0.9, bit for bit
    let (plan, values) = run(&format!("{TOY}[uncertainty.toy]\namplitude = [0.6, 0.9]\n"));
    let (_, low) = run(&TOY.replace("amplitude = 0.8", "amplitude = 0.6"));
    let (_, high) = run(&TOY.replace("amplitude = 0.8", "amplitude = 0.9"));
    for ((v, lo), hi) in values.iter().zip(&low).zip(&high) {
        for ((b, l), h) in v
            .bands
            .as_ref()
            .unwrap()
            .iter()
            .zip(&lo.points)
            .zip(&hi.points)
        {
            assert_eq!((b.low, b.high), (l.mu, h.mu));
        }
    }
    // plus_minus is the same range written around the central value
    let (_, pm) = run(&format!(
        "{TOY}[uncertainty.toy]\namplitude = {{ plus_minus = 0.1 }}\n"
    ));
    let (_, lo) = run(&TOY.replace("amplitude = 0.8", "amplitude = 0.7000000000000001"));
    assert_eq!(pm[0].bands.as_ref().unwrap()[3].low, lo[0].points[3].mu);
    assert_eq!(
        plan.instances[0].uncertainty().unwrap().rule,
        BandRule::Envelope
    );
}

#[test]
fn two_ranges_take_the_corners() {
    // the shift moves the bump along log v: μ is not monotone in k at every v, but over a
    // box this narrow the corners hold the extremes; the envelope contains μ at the centre
    // and at every corner, and equals the extreme corner
    let (_, values) = run(&format!(
        "{TOY}[uncertainty.toy]\namplitude = [0.7, 0.9]\nshift_per_kelvin = [0.09, 0.11]\n"
    ));
    let corners: Vec<Vec<ChunkValues>> = [(0.7, 0.09), (0.9, 0.09), (0.7, 0.11), (0.9, 0.11)]
        .iter()
        .map(|(a, k)| {
            run(&TOY
                .replace("amplitude = 0.8", &format!("amplitude = {a}"))
                .replace("shift_per_kelvin = 0.1", &format!("shift_per_kelvin = {k}")))
            .1
        })
        .collect();
    for (c, v) in values.iter().enumerate() {
        for (k, b) in v.bands.as_ref().unwrap().iter().enumerate() {
            let mus: Vec<f64> = corners.iter().map(|r| r[c].points[k].mu).collect();
            let lo = mus.iter().copied().fold(v.points[k].mu, f64::min);
            let hi = mus.iter().copied().fold(v.points[k].mu, f64::max);
            assert_eq!((b.low, b.high), (lo, hi));
        }
    }
}

#[test]
fn bands_do_not_depend_on_the_thread_count() {
    for extra in [
        "[uncertainty.toy]\namplitude = { standard_error = 0.05 }\nshift_per_kelvin = { standard_error = 0.01 }\n",
        "[uncertainty.toy]\namplitude = [0.6, 0.9]\nshift_per_kelvin = [0.05, 0.2]\n",
    ] {
        let scenario = parse(&format!("{TOY}{extra}")).unwrap();
        let (p1, v1) = run_on(&scenario, &Catalog::product(), 1);
        let (p2, v2) = run_on(&scenario, &Catalog::product(), 2);
        assert_eq!(
            ResultsTable::new(&p1, &v1).to_csv(),
            ResultsTable::new(&p2, &v2).to_csv()
        );
    }
}

/// A test model that gives no result above its option `v_max` (m/s): μ = 0.3 + 0.01 v_max.
struct Limited {
    v_max: f64,
}

impl FrictionModel for Limited {
    fn name(&self) -> &'static str {
        "limited"
    }
    fn contribution_names(&self) -> Vec<&'static str> {
        vec!["coulomb"]
    }
    fn diagnostic_names(&self) -> Vec<&'static str> {
        Vec::new()
    }
    fn evaluate(&self, c: &Conditions) -> Result<FrictionResult, FrictionError> {
        if c.velocity > self.v_max {
            return Err(FrictionError::OutOfRange(format!(
                "v above v_max = {}",
                self.v_max
            )));
        }
        let mu = 0.3 + 0.01 * self.v_max;
        Ok(FrictionResult {
            mu,
            contributions: vec![Contribution {
                name: "coulomb",
                value: mu,
            }],
            area_ratio: None,
            diagnostics: Vec::new(),
        })
    }
}

fn limited_catalog() -> Catalog {
    const OPTIONS: &[OptionSpec] = &[OptionSpec::quantity("v_max", Kind::Velocity, "limit")];
    Catalog::from_entries(vec![ModelEntry {
        name: "limited",
        summary: "test model",
        requires: &[],
        contributions: &["coulomb"],
        diagnostics: &[],
        static_friction: false,
        options: OPTIONS,
        example: "",
        builder: None,
        build: |o, _, _| {
            Ok(Box::new(Limited {
                v_max: o.number("v_max").unwrap_or(1.0),
            }))
        },
    }])
}

#[test]
fn a_point_where_a_perturbed_model_fails_has_no_band_and_says_why() {
    let text = format!(
        "{}[models.limited]\nv_max = \"1 m/s\"\n[uncertainty.limited]\nv_max = [\"0.5 m/s\", \"2 m/s\"]\n",
        TOY.split("[models.toy]").next().unwrap()
    )
    .replace("\"1e-6 m/s:10 m/s:15\"", "[\"0.1 m/s\", \"0.7 m/s\", \"1.5 m/s\"]");
    let catalog = limited_catalog();
    let scenario = parse_with(&text, Path::new("."), &catalog).unwrap();
    let (plan, values) = run_on(&scenario, &catalog, 2);
    let bands = values[0].bands.as_ref().unwrap();
    // 0.1 m/s: every corner gives a result: [0.305, 0.32]
    assert_eq!(
        (bands[0].low, bands[0].high),
        (0.3 + 0.01 * 0.5, 0.3 + 0.01 * 2.0)
    );
    // 0.7 m/s: the central model gives 0.31, the lower corner none
    assert!(values[0].points[1].is_ok());
    assert!(bands[1].low.is_nan() && bands[1].high.is_nan());
    let reason = bands[1].status.as_deref().unwrap();
    assert!(
        reason.contains("v_max = 0.5 m/s") && reason.contains("v above v_max = 0.5"),
        "{reason}"
    );
    // 1.5 m/s: no central result, so no band and no band status (the status says why)
    assert!(!values[0].points[2].is_ok());
    assert!(bands[2].low.is_nan() && bands[2].high.is_nan() && bands[2].status.is_none());
    let csv = ResultsTable::new(&plan, &values).to_csv();
    let row: Vec<&str> = csv.lines().nth(2).unwrap().split(',').collect();
    assert_eq!((row[5], row[6]), ("", ""));
    assert!(row.last().unwrap().starts_with("no band"), "{csv}");
}

fn err(extra: &str) -> String {
    parse(&format!("{TOY}{extra}")).unwrap_err()
}

#[test]
fn bad_uncertainties_are_named_with_key_and_line() {
    let cases: &[(&str, &[&str])] = &[
        (
            "[uncertainty.toy]\nwidth = [1, 2]\n",
            &["uncertainty.toy.width", "unknown option", "amplitude, shift_per_kelvin"],
        ),
        (
            "[uncertainty.toy]\nshift_per_kelvin = [0.05, 1.5]\n",
            &["uncertainty.toy.shift_per_kelvin", "HIGH", "between 0 and 1"],
        ),
        (
            "[uncertainty.toy]\namplitude = [0.9, 1.2]\n",
            &["uncertainty.toy.amplitude", "does not hold the central value 0.8"],
        ),
        (
            "[uncertainty.toy]\namplitude = [0.9, 0.6]\n",
            &["uncertainty.toy.amplitude", "empty"],
        ),
        (
            "[uncertainty.toy]\namplitude = { plus_minus = \"200 %\" }\n",
            &["uncertainty.toy.amplitude", "must be positive"],
        ),
        (
            "[uncertainty.toy]\namplitude = { standard_error = -1 }\n",
            &["uncertainty.toy.amplitude", "positive"],
        ),
        (
            "[uncertainty.toy]\namplitude = { sigma = 1 }\n",
            &["uncertainty.toy.amplitude", "unknown key 'sigma'"],
        ),
        (
            "[uncertainty.toy]\namplitude = \"big\"\n",
            &["uncertainty.toy.amplitude", "expected a range"],
        ),
        (
            "[uncertainty.toy]\namplitude = [0.6, 0.9]\nshift_per_kelvin = { standard_error = 0.01 }\n",
            &["uncertainty.toy", "mixes ranges with standard errors"],
        ),
        (
            "[uncertainty.toy]\namplitude = { standard_error = 0.05 }\nshift_per_kelvin = { standard_error = 0.01 }\ncorrelation = [[1, 1.2], [1.2, 1]]\n",
            &["uncertainty.toy.correlation", "outside [-1, 1]"],
        ),
        (
            "[uncertainty.toy]\namplitude = { standard_error = 0.05 }\nshift_per_kelvin = { standard_error = 0.01 }\ncorrelation = [[1, 0.3], [0.2, 1]]\n",
            &["uncertainty.toy.correlation", "not symmetric"],
        ),
        (
            "[uncertainty.toy]\namplitude = { standard_error = 0.05 }\ncorrelation = [[1, 0], [0, 1]]\n",
            &["uncertainty.toy.correlation", "1 x 1 matrix"],
        ),
        (
            "[uncertainty.toy]\nfrom = \"no-such-fit.toml\"\n",
            &["uncertainty.toy.from", "no-such-fit.toml"],
        ),
        ("[uncertainty.toy]\n", &["uncertainty.toy", "no uncertainty given"]),
        (
            "[uncertainty.persson]\nq1 = [1, 2]\n",
            &["uncertainty.persson", "not among the scenario's models (toy)"],
        ),
    ];
    for (extra, needles) in cases {
        let text = format!("{TOY}{extra}");
        let e = err(extra);
        // the line of the key named in the message (searched in the [uncertainty] section)
        let section = text.find("[uncertainty").unwrap();
        let key = e.split(": ").nth(1).unwrap_or_default();
        let last = key.rsplit('.').next().unwrap_or_default();
        let at = match text[section..].find(&format!("\n{last} =")) {
            Some(i) => section + i + 1,
            None => section,
        };
        assert!(
            e.starts_with(&format!("line {}: ", line_of(&text, at))),
            "{extra}: {e}"
        );
        for n in *needles {
            assert!(e.contains(n), "{extra}: '{n}' not in: {e}");
        }
    }
    // no central value, a swept option, a word option (Persson's correction)
    let e = parse(&format!(
        "{}[uncertainty.toy]\nshift_per_kelvin = [0.05, 0.2]\n",
        TOY.replace("shift_per_kelvin = 0.1\n", "")
    ))
    .unwrap_err();
    assert!(e.contains("has no value in [models.toy]"), "{e}");
    let e = parse(&format!(
        "{}[sweep]\nshift_per_kelvin = [0.05, 0.1]\n[uncertainty.toy]\nshift_per_kelvin = [0.05, 0.2]\n",
        TOY.replace("shift_per_kelvin = 0.1\n", "")
    ))
    .unwrap_err();
    assert!(e.contains("is swept"), "{e}");
    let persson = "compound = \"builtin:sbr_tread\"\nsurface = \"builtin:asphalt_sharp\"\n[conditions]\nvelocities = [\"1 m/s\"]\ntemperatures = [\"20 C\"]\npressures = [\"0.3 MPa\"]\n[models.persson]\ncorrection = \"linear\"\n[uncertainty.persson]\ncorrection = [1, 2]\n";
    let e = parse(persson).unwrap_err();
    assert!(
        e.contains("uncertainty.persson.correction") && e.contains("is not a number"),
        "{e}"
    );
}

#[test]
fn correlation_matrices_are_checked() {
    assert!(check_correlation(&identity(3)).is_ok());
    assert!(check_correlation(&[vec![1.0, 0.95], vec![0.95, 1.0]]).is_ok());
    // each entry within [-1, 1] and symmetric, but no three variables correlate so
    let not_psd = [
        vec![1.0, 0.9, 0.9],
        vec![0.9, 1.0, -0.9],
        vec![0.9, -0.9, 1.0],
    ];
    let e = check_correlation(&not_psd).unwrap_err();
    assert!(e.contains("not positive semi-definite"), "{e}");
    let e = check_correlation(&[vec![2.0, 0.0], vec![0.0, 1.0]]).unwrap_err();
    assert!(e.contains("diagonal"), "{e}");
    let e = check_correlation(&[vec![1.0, 0.0], vec![0.0]]).unwrap_err();
    assert!(e.contains("square"), "{e}");
}

/// A `rubfric fit --out` file for `fit` (the layout of `docs/interface.md`: quantities
/// as strings in SI units, standard errors in the same units, one correlation row per
/// identified parameter).
fn fitted_file(model: &str, fixed: &str, fit: &crate::fit::ModelFit, entry: &ModelEntry) -> String {
    let mut models = String::from(fixed);
    let mut errors = String::new();
    let mut rows = String::new();
    for (i, name) in fit.names.iter().enumerate() {
        let spec = entry.option(name).unwrap();
        let (x, se) = fit.estimate(name).unwrap();
        models.push_str(&format!(
            "{name} = {}\n",
            spec.to_toml(&OptionValue::Number(x))
        ));
        errors.push_str(&format!(
            "{name} = {}\n",
            spec.to_toml(&OptionValue::Number(se))
        ));
        let row: Vec<String> = fit.correlation[i]
            .iter()
            .map(|c| format!("{:?}", c.unwrap()))
            .collect();
        rows.push_str(&format!("{name} = [{}]\n", row.join(", ")));
    }
    let order: Vec<String> = fit.names.iter().map(|n| format!("\"{n}\"")).collect();
    format!(
        "[models.{model}]\n{models}\n[fit]\nresiduals = \"log\"\ndegrees_of_freedom = {}\ncorrelation_order = [{}]\n[fit.standard_errors]\n{errors}[fit.correlation]\n{rows}",
        fit.degrees_of_freedom,
        order.join(", ")
    )
}

#[test]
fn persson_band_from_a_fitted_file_is_the_fits_prediction_band() {
    let catalog = Catalog::product();
    let entry = *catalog.get("persson").unwrap();
    let head = "compound = \"builtin:sbr_tread\"\n[surface]\nself_affine = { hurst = 0.86, c0 = \"6.75e-16 m^4\", q0 = \"1.62e3 1/m\", q1 = \"1e6 1/m\" }\n[conditions]\nvelocities = \"1e-7 m/s:1 m/s:20\"\ntemperatures = [\"0 C\", \"20 C\", \"40 C\"]\npressures = [300000.0]\n";
    let fixed = "flash = false\nadhesion = \"persson\"\nadhesion_peak_velocity = \"1e-3 m/s\"\nadhesion_width = 0.08\n";
    // synthetic measurements: q1 = 2e5 1/m, τ_f0 = 4 MPa, 3 % noise
    let truth = format!(
        "{head}[models.persson]\n{fixed}q1 = \"2e5 1/m\"\nadhesion_peak_shear_stress = \"4 MPa\"\n"
    );
    let truth = parse(&truth).unwrap();
    let compound = truth.load_compound().unwrap();
    let surface = resolve_surface(&truth.surface).unwrap();
    let (plan, values) = run_on(&truth, &catalog, 2);
    let mut rng = ChaCha20Rng::seed_from_u64(7);
    let mut data = Vec::new();
    let mut conditions = Vec::new();
    for (chunk, v) in plan.chunks.iter().zip(&values) {
        for (&vel, p) in plan.velocities.iter().zip(&v.points) {
            let c = Conditions::new(vel, plan.temperatures[chunk.temperature], 3e5);
            let n: f64 = rng.sample(StandardNormal);
            data.push(FrictionObservation {
                conditions: c,
                mu: p.mu * (1.0 + 0.03 * n),
            });
            conditions.push(c);
        }
    }
    let mut held = truth.models[0].options.clone();
    held.remove("q1");
    held.remove("adhesion_peak_shear_stress");
    let parameters = [
        FreeParameter::new("q1", 1e5).within(1e4, 1e6),
        FreeParameter::new("adhesion_peak_shear_stress", 2e6),
    ];
    let problem = ModelFitProblem {
        entry: &entry,
        fixed: &held,
        compound: &compound,
        surface: &surface,
        data: &data,
        parameters: &parameters,
        residuals: crate::fit::ResidualForm::Log,
    };
    let fit = fit_model(&problem).unwrap();
    assert!(fit.all_identified());
    let expected = fit.prediction_band(&problem, &conditions).unwrap();

    // the scenario takes [models.persson] from the fitted file and its [fit] as the band
    let dir = tempfile::tempdir().unwrap();
    let fitted = fitted_file("persson", fixed, &fit, &entry);
    std::fs::write(dir.path().join("fitted.toml"), &fitted).unwrap();
    let models_table = fitted.split("\n[fit]").next().unwrap();
    let text = format!("{head}{models_table}\n[uncertainty.persson]\nfrom = \"fitted.toml\"\n");
    let scenario = parse_with(&text, dir.path(), &catalog).unwrap();
    let (plan, values) = run_on(&scenario, &catalog, 2);
    let mut k = 0;
    let mut widest: f64 = 0.0;
    for v in &values {
        for (p, b) in v.points.iter().zip(v.bands.as_ref().unwrap()) {
            let (mu, low, high) = expected[k];
            assert_eq!(p.mu, mu, "point {k}: the fitted model's mu");
            assert!(
                (b.low - low).abs() <= 1e-9 * low && (b.high - high).abs() <= 1e-9 * high,
                "point {k}: band [{}, {}], the fit's [{low}, {high}]",
                b.low,
                b.high
            );
            widest = widest.max(high / mu);
            k += 1;
        }
    }
    assert_eq!(k, conditions.len());
    println!(
        "Persson fit: q1 {:?}, tau {:?}; band up to x{widest:.4} over {k} points",
        fit.estimate("q1"),
        fit.estimate("adhesion_peak_shear_stress")
    );
    assert!(widest > 1.0 && widest < 1.2, "{widest}");
    match &plan.instances[0].uncertainty().unwrap().rule {
        BandRule::Linearised {
            quantile,
            degrees_of_freedom,
            ..
        } => {
            assert_eq!(*degrees_of_freedom, Some(58));
            assert_eq!(*quantile, student_t_975(58));
        }
        other => panic!("{other:?}"),
    }

    // the fitted file's values must be the scenario's
    let shifted = text.replace(
        &models_table
            .lines()
            .find(|l| l.starts_with("q1 ="))
            .unwrap()
            .to_string(),
        "q1 = \"2.1e5 1/m\"",
    );
    let e = parse_with(&shifted, dir.path(), &catalog).unwrap_err();
    assert!(
        e.contains("uncertainty.persson.from")
            && e.contains("fitted.toml")
            && e.contains("differs from the scenario's"),
        "{e}"
    );
    // a broken correlation in the file is named with the file's line
    std::fs::write(
        dir.path().join("fitted.toml"),
        fitted.replacen("q1 = [1.0, ", "q1 = [1.5, ", 1),
    )
    .unwrap();
    let e = parse_with(&text, dir.path(), &catalog).unwrap_err();
    assert!(
        e.contains("fitted.toml") && e.contains("fit.correlation") && e.contains("diagonal"),
        "{e}"
    );
}

/// Every number and status of a run, as bits, for comparisons to the last bit (NaN
/// included).
fn run_bits(plan: &Plan, values: &[ChunkValues]) -> (Vec<u64>, Vec<Option<String>>) {
    let mut bits = Vec::new();
    let mut statuses = Vec::new();
    for v in values {
        for p in &v.points {
            bits.push(p.mu.to_bits());
            bits.push(p.area_ratio.to_bits());
            bits.extend(
                p.contributions
                    .iter()
                    .chain(&p.diagnostics)
                    .map(|x| x.to_bits()),
            );
            statuses.push(p.status.clone());
        }
        for b in v.bands.iter().flatten() {
            bits.extend([b.low.to_bits(), b.high.to_bits()]);
            statuses.push(b.status.clone());
        }
    }
    assert_eq!(statuses.len(), 2 * plan.point_count());
    (bits, statuses)
}

#[test]
fn persson_bands_through_the_builder_are_those_prepared_from_scratch() {
    // Persson's entry has a builder (it keeps the angular tables between preparations);
    // the same catalog with the entry's builder removed prepares every swept and perturbed
    // model from scratch. Both give the same central values and bands, to the last bit.
    let product = Catalog::product();
    let entries: Vec<ModelEntry> = product
        .entries()
        .iter()
        .map(|e| ModelEntry {
            builder: None,
            ..*e
        })
        .collect();
    assert!(product.get("persson").unwrap().builder.is_some());
    let from_scratch = Catalog::from_entries(entries);
    let head = "compound = \"builtin:sbr_tread\"\n[surface]\nself_affine = { hurst = 0.86, c0 = \"6.75e-16 m^4\", q0 = \"1.62e3 1/m\", q1 = \"1e6 1/m\" }\n[conditions]\nvelocities = \"1e-6 m/s:1 m/s:7\"\ntemperatures = [\"20 C\", \"60 C\"]\npressures = [300000.0]\n[models.persson]\nflash = false\nadhesion = \"persson\"\nq1 = \"2e5 1/m\"\nadhesion_peak_shear_stress = \"4 MPa\"\nadhesion_peak_velocity = \"1e-3 m/s\"\nadhesion_width = 0.08\n[sweep]\ngamma = [0.4, 0.6]\n";
    for extra in [
        "[uncertainty.persson]\nq1 = { standard_error = \"10 %\" }\nadhesion_peak_shear_stress = { standard_error = \"0.5 MPa\" }\n",
        "[uncertainty.persson]\nq1 = [\"1.5e5 1/m\", \"3e5 1/m\"]\nadhesion_peak_velocity = { plus_minus = \"20 %\" }\n",
    ] {
        let text = format!("{head}{extra}");
        let (plan, kept) = run_on(&parse_with(&text, Path::new("."), &product).unwrap(), &product, 2);
        let (plain_plan, plain) = run_on(
            &parse_with(&text, Path::new("."), &from_scratch).unwrap(),
            &from_scratch,
            2,
        );
        assert_eq!(plan.instances.len(), 2);
        let (bits, statuses) = run_bits(&plan, &kept);
        assert_eq!((bits, statuses), run_bits(&plain_plan, &plain), "{extra}");
        let banded = kept
            .iter()
            .flat_map(|v| v.bands.iter().flatten())
            .filter(|b| b.status.is_none() && b.low < b.high)
            .count();
        assert_eq!(banded, plan.point_count(), "{extra}");
    }
}
