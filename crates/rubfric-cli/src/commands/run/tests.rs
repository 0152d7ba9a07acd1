//! The runner end to end, in process, with a closed-form test model (test-only: it is
//! not a friction model of the product).
use super::*;
use rubfric::friction::{
    Conditions, Contribution, Diagnostic, FrictionError, FrictionModel, FrictionResult,
};
use rubfric::friction::{ModelEntry, OptionSpec};
use rubfric::units::Kind;

struct ClosedForm {
    q1: f64,
}

impl FrictionModel for ClosedForm {
    fn name(&self) -> &'static str {
        "closed-form"
    }
    fn contribution_names(&self) -> Vec<&'static str> {
        vec!["hysteresis", "adhesion"]
    }
    fn diagnostic_names(&self) -> Vec<&'static str> {
        vec!["shift_decades"]
    }
    fn evaluate(&self, c: &Conditions) -> Result<FrictionResult, FrictionError> {
        c.validate()?;
        let x = c.velocity.log10() + 0.1 * (c.temperature - 293.15) + 2.0;
        let h = (-x * x / 8.0).exp() * (self.q1 / 1e6).powf(0.1);
        let a = 0.2 * (c.pressure / 1e5).powf(-1.0 / 3.0) / (1.0 + (c.velocity / 0.1).powi(2));
        Ok(FrictionResult {
            mu: h + a,
            contributions: vec![
                Contribution {
                    name: "hysteresis",
                    value: h,
                },
                Contribution {
                    name: "adhesion",
                    value: a,
                },
            ],
            area_ratio: Some(0.05 * (c.pressure / 3e5) / (1.0 + c.velocity.sqrt())),
            diagnostics: vec![Diagnostic {
                name: "shift_decades",
                value: 0.1 * (c.temperature - 293.15),
            }],
        })
    }
}

fn catalog() -> Catalog {
    const OPTIONS: &[OptionSpec] = &[OptionSpec::quantity("q1", Kind::Wavevector, "cut-off")];
    Catalog::from_entries(vec![ModelEntry {
        name: "closed-form",
        summary: "test model",
        requires: &[],
        contributions: &["hysteresis", "adhesion"],
        diagnostics: &["shift_decades"],
        static_friction: false,
        options: OPTIONS,
        example: "",
        builder: None,
        build: |o, _, _| {
            Ok(Box::new(ClosedForm {
                q1: o.number("q1").unwrap_or(1e6),
            }))
        },
    }])
}

const SCENARIO: &str = r#"
title = "runner test"
compound = "builtin:sbr_tread"
[surface]
kluppel = { fractal_dimension = 2.14, xi_perp = "0.81 mm", xi_par = "3.87 mm" }
[conditions]
velocities = "1e-6 m/s:10 m/s:36"
temperatures = ["0 C", "20 C", "40 C", "60 C"]
pressures = ["0.1 MPa", "0.3 MPa"]
[models.closed-form]
[sweep]
q1 = ["1e5 1/m", "1e7 1/m"]
"#;

struct Setup {
    _tmp: tempfile::TempDir,
    scenario: PathBuf,
    root: PathBuf,
}

fn setup(text: &str) -> Setup {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = tmp.path().join("scenario.toml");
    std::fs::write(&scenario, text).unwrap();
    let root = tmp.path().to_path_buf();
    Setup {
        _tmp: tmp,
        scenario,
        root,
    }
}

fn args(s: &Setup, out: &str) -> RunArgs {
    RunArgs {
        scenario: Some(s.scenario.clone()),
        out: Some(s.root.join(out)),
        threads: Some(2),
        max_points: DEFAULT_MAX_POINTS,
        resume: false,
        force: false,
        strict: false,
        print_example: false,
        scenario_text: None,
    }
}

fn go(a: &RunArgs, hooks: &Hooks) -> CliResult<Outcome> {
    execute(a, &catalog(), &AtomicBool::new(false), hooks)
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn one_and_two_threads_write_identical_results() {
    let s = setup(SCENARIO);
    let mut one = args(&s, "one");
    one.threads = Some(1);
    go(&one, &Hooks::default()).unwrap();
    go(&args(&s, "two"), &Hooks::default()).unwrap();
    let (a, b) = (
        read(s.root.join("one/results.csv")),
        read(s.root.join("two/results.csv")),
    );
    assert_eq!(a, b);
    // 2 q1 values x 4 temperatures x 2 pressures x 36 velocities, plus the header
    assert_eq!(a.lines().count(), 1 + 2 * 4 * 2 * 36);
    assert!(a.starts_with("model,velocity_m_per_s,temperature_k,pressure_pa,q1_rad_per_m,mu,mu_hysteresis,mu_adhesion,area_ratio,shift_decades,status\n"));
}

#[test]
fn interrupted_run_resumes_to_the_uninterrupted_result() {
    let s = setup(SCENARIO);
    go(&args(&s, "reference"), &Hooks::default()).unwrap();
    let interrupted = args(&s, "run");
    let e = go(
        &interrupted,
        &Hooks {
            progress: false,
            cancel_after: Some(3),
            ..Hooks::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("interrupted") && e.contains("--resume"), "{e}");
    let run = s.root.join("run");
    // Nothing final was written, and no temporary file is left.
    assert!(!run.join("results.csv").exists() && !run.join("summary.json").exists());
    let chunks: Vec<_> = std::fs::read_dir(run.join(".rubfric/chunks"))
        .unwrap()
        .flatten()
        .collect();
    assert!(chunks.len() >= 3 && chunks.len() < 16, "{}", chunks.len());
    assert!(chunks
        .iter()
        .all(|c| !c.file_name().to_string_lossy().ends_with(".tmp")));
    // A plain rerun refuses the directory; --resume finishes it.
    let e = go(&interrupted, &Hooks::default()).unwrap_err().to_string();
    assert!(e.contains("not empty") && e.contains("--resume"), "{e}");
    let mut resume = interrupted.clone();
    resume.resume = true;
    let out = go(&resume, &Hooks::default()).unwrap();
    assert!(
        out.lines
            .iter()
            .any(|l| l.contains("chunks from the journal")),
        "{:?}",
        out.lines
    );
    assert_eq!(
        read(run.join("results.csv")),
        read(s.root.join("reference/results.csv"))
    );
    assert!(!run.join(".rubfric/chunks").exists());
    // Resuming a finished run does nothing.
    let out = go(&resume, &Hooks::default()).unwrap();
    assert!(out.lines[0].contains("already complete"), "{:?}", out.lines);
}

const BAND_SCENARIO: &str = r#"
title = "band test"
compound = "builtin:sbr_tread"
[surface]
kluppel = { fractal_dimension = 2.14, xi_perp = "0.81 mm", xi_par = "3.87 mm" }
[conditions]
velocities = "1e-6 m/s:10 m/s:36"
temperatures = ["0 C", "20 C", "40 C", "60 C"]
pressures = ["0.1 MPa", "0.3 MPa"]
[models.closed-form]
q1 = "1e6 1/m"
[uncertainty.closed-form]
from = "fit.toml"
[output]
formats = ["svg"]
"#;

const FITTED: &str = "[models.closed-form]\nq1 = \"1000000.0 1/m\"\n[fit]\nresiduals = \"log\"\ndegrees_of_freedom = 10\ncorrelation_order = [\"q1\"]\n[fit.standard_errors]\nq1 = \"200000.0 1/m\"\n[fit.correlation]\nq1 = [1.0]\n";

/// A run with a band: `--resume` after an interruption gives the uninterrupted run's
/// files; the band is in results.csv (the closed form's μ = h + a with h ∝ q1^0.1, so
/// ∂ln μ/∂ln q1 = 0.1 h/μ), summary.json, the plots and the report; a changed fitted
/// file is a changed input.
#[test]
fn a_run_with_a_band_resumes_to_the_uninterrupted_result() {
    let s = setup(BAND_SCENARIO);
    std::fs::write(s.root.join("fit.toml"), FITTED).unwrap();
    go(&args(&s, "reference"), &Hooks::default()).unwrap();
    let interrupted = args(&s, "run");
    go(
        &interrupted,
        &Hooks {
            progress: false,
            cancel_after: Some(3),
            ..Hooks::default()
        },
    )
    .unwrap_err();
    let mut resume = interrupted.clone();
    resume.resume = true;
    let out = go(&resume, &Hooks::default()).unwrap();
    assert!(
        out.lines
            .iter()
            .any(|l| l.contains("chunks from the journal"))
            && out.lines.iter().any(|l| l.starts_with("band ")),
        "{:?}",
        out.lines
    );
    let csv = read(s.root.join("run/results.csv"));
    assert_eq!(csv, read(s.root.join("reference/results.csv")));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(&header[4..7], ["mu", "mu_low", "mu_high"]);
    assert_eq!(header.last(), Some(&"band_status"));
    // the band against its closed form: t(10) · 0.2 · 0.1 h/μ in ln μ
    let t = rubfric::fit::student_t_975(10);
    for line in csv.lines().skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let number = |i: usize| cells[i].parse::<f64>().unwrap();
        let (mu, low, high, h) = (number(4), number(5), number(6), number(7));
        let half = t * 0.2 * 0.1 * h / mu;
        assert!(
            (low - mu * (-half).exp()).abs() <= 1e-7 * mu
                && (high - mu * half.exp()).abs() <= 1e-7 * mu,
            "{line}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_str(&read(s.root.join("run/summary.json"))).unwrap();
    let band = &summary["bands"][0];
    assert_eq!(band["rule"], "linearised");
    assert_eq!(band["degrees_of_freedom"], 10);
    assert_eq!(band["options"][0]["standard_error"], 2e5);
    assert_eq!(band["points_without_band"], 0);
    assert!(read(s.root.join("run/index.html")).contains("Sensitivity bands"));
    let svg = read(s.root.join("run/plots/mu_velocity-closed-form-0.1_MPa.svg"));
    assert!(svg.contains("<polygon"), "the band is shaded");
    // a run without the band: no band columns, no polygon, no bands in the summary
    std::fs::write(
        &s.scenario,
        BAND_SCENARIO.replace("[uncertainty.closed-form]\nfrom = \"fit.toml\"\n", ""),
    )
    .unwrap();
    go(&args(&s, "plain"), &Hooks::default()).unwrap();
    let plain = read(s.root.join("plain/results.csv"));
    assert!(!plain.contains("mu_low"));
    assert!(!read(s.root.join("plain/summary.json")).contains("\"bands\""));
    assert!(!read(
        s.root
            .join("plain/plots/mu_velocity-closed-form-0.1_MPa.svg")
    )
    .contains("<polygon"));
    // the central mu is the plain run's, bit for bit
    let mu = |text: &str| -> Vec<String> {
        text.lines()
            .map(|l| l.split(',').nth(4).unwrap().to_string())
            .collect()
    };
    assert_eq!(mu(&csv)[1..], mu(&plain)[1..]);

    // an interrupted run whose fitted file changes is not resumed
    std::fs::write(&s.scenario, BAND_SCENARIO).unwrap();
    let again = args(&s, "again");
    go(
        &again,
        &Hooks {
            progress: false,
            cancel_after: Some(2),
            ..Hooks::default()
        },
    )
    .unwrap_err();
    std::fs::write(
        s.root.join("fit.toml"),
        FITTED.replace("200000.0", "300000.0"),
    )
    .unwrap();
    let mut resume = again.clone();
    resume.resume = true;
    let e = go(&resume, &Hooks::default()).unwrap_err().to_string();
    assert!(e.contains("cannot resume"), "{e}");
}

#[test]
fn resume_refuses_other_inputs() {
    let s = setup(SCENARIO);
    let a = args(&s, "run");
    go(
        &a,
        &Hooks {
            progress: false,
            cancel_after: Some(2),
            ..Hooks::default()
        },
    )
    .unwrap_err();
    std::fs::write(&s.scenario, SCENARIO.replace("\"0 C\", ", "")).unwrap();
    let mut resume = a.clone();
    resume.resume = true;
    let e = go(&resume, &Hooks::default()).unwrap_err().to_string();
    assert!(e.contains("other inputs") && e.contains("--force"), "{e}");
}

#[test]
fn resume_refuses_a_changed_file_named_by_a_named_file() {
    // the scenario names compound.toml, which names shift.csv: a change of shift.csv
    // alone (the scenario and compound.toml unchanged) makes the inputs other inputs
    let s = setup(&SCENARIO.replace("builtin:sbr_tread", "compound.toml"));
    std::fs::write(
        s.root.join("compound.toml"),
        "name = \"table-shifted\"\n[modulus]\nreference_temperature = \"20 C\"\n\
             zener = { relaxed = \"3 MPa\", unrelaxed = \"3 GPa\", relaxation_time = \"1e-3 s\" }\n\
             [shift]\ntable = \"shift.csv\"\n",
    )
    .unwrap();
    let shift = "temperature [C],log10_aT\n-20,4\n20,0\n80,-4\n";
    std::fs::write(s.root.join("shift.csv"), shift).unwrap();
    let a = args(&s, "run");
    go(
        &a,
        &Hooks {
            progress: false,
            cancel_after: Some(2),
            ..Hooks::default()
        },
    )
    .unwrap_err();
    let mut resume = a.clone();
    resume.resume = true;
    std::fs::write(s.root.join("shift.csv"), shift.replace("80,-4", "80,-5")).unwrap();
    let e = go(&resume, &Hooks::default()).unwrap_err().to_string();
    assert!(e.contains("other inputs") && e.contains("--force"), "{e}");
    // the same bytes again: the run resumes
    std::fs::write(s.root.join("shift.csv"), shift).unwrap();
    go(&resume, &Hooks::default()).unwrap();
    assert!(s.root.join("run/results.csv").exists());
}

#[test]
fn a_directory_that_holds_no_run_is_refused_even_with_force() {
    let s = setup(SCENARIO);
    let dir = s.root.join("taken");
    std::fs::create_dir_all(dir.join("plots")).unwrap();
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    std::fs::write(dir.join("plots/figure1.png"), "mine too").unwrap();
    let mut a = args(&s, "taken");
    let e = go(&a, &Hooks::default()).unwrap_err().to_string();
    assert!(
        e.contains("taken") && e.contains("not empty") && e.contains("--force"),
        "{e}"
    );
    a.force = true;
    let e = go(&a, &Hooks::default()).unwrap_err().to_string();
    assert!(e.contains("holds no rubfric run"), "{e}");
    // nothing written, nothing removed
    assert!(!dir.join("results.csv").exists() && !dir.join(".rubfric").exists());
    assert_eq!(read(dir.join("notes.txt")), "mine");
    assert_eq!(read(dir.join("plots/figure1.png")), "mine too");
    // --resume on a directory that is not a run is refused too.
    let mut r = args(&s, "taken");
    r.resume = true;
    let e = go(&r, &Hooks::default()).unwrap_err().to_string();
    assert!(e.contains("no interrupted rubfric run"), "{e}");
}

/// Names of the files under `dir` (recursively, `/`-separated), the journal excepted.
fn files_under(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        for e in std::fs::read_dir(dir.join(&rel)).unwrap().flatten() {
            let name = rel.join(e.file_name());
            if e.file_name() == journal::JOURNAL_DIR {
                continue;
            }
            if e.file_type().unwrap().is_dir() {
                stack.push(name);
            } else {
                out.push(name.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn force_replaces_exactly_what_the_earlier_run_wrote() {
    let s = setup(SCENARIO);
    let a = args(&s, "run");
    go(&a, &Hooks::default()).unwrap();
    let dir = s.root.join("run");
    let first = files_under(&dir);
    assert_eq!(first.len(), 3 + 24, "{first:?}");
    // the user's files beside the run, one with the extension of a plot
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    std::fs::write(dir.join("plots/figure1.png"), "mine too").unwrap();
    // the second run writes SVG only and no report
    std::fs::write(
        &s.scenario,
        format!("{SCENARIO}[output]\nformats = [\"svg\"]\nreport = false\n"),
    )
    .unwrap();
    let mut forced = a.clone();
    forced.force = true;
    go(&forced, &Hooks::default()).unwrap();
    let second = files_under(&dir);
    let expected: Vec<String> = first
        .iter()
        .filter(|n| !n.ends_with(".png") && *n != "index.html")
        .cloned()
        .chain(["notes.txt".to_string(), "plots/figure1.png".to_string()])
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    assert_eq!(second, expected);
    assert_eq!(read(dir.join("notes.txt")), "mine");
    assert_eq!(read(dir.join("plots/figure1.png")), "mine too");
    // nothing is left in the journal but the manifest and the lock file
    let mut journal: Vec<String> = std::fs::read_dir(dir.join(".rubfric"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    journal.sort();
    assert_eq!(journal, ["lock", "manifest.txt"]);
}

#[test]
fn a_forced_run_that_fails_leaves_the_earlier_results() {
    let s = setup(SCENARIO);
    let a = args(&s, "run");
    go(&a, &Hooks::default()).unwrap();
    let dir = s.root.join("run");
    let before: Vec<(String, Vec<u8>)> = files_under(&dir)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
        .collect();
    // a compound file that exists (the scenario parses) but is not a compound: the
    // forced run fails after it has taken the directory
    std::fs::write(s.root.join("broken.toml"), "name = 1\n").unwrap();
    std::fs::write(
        &s.scenario,
        SCENARIO.replace("builtin:sbr_tread", "broken.toml"),
    )
    .unwrap();
    let mut forced = a.clone();
    forced.force = true;
    go(&forced, &Hooks::default()).unwrap_err();
    // a forced run interrupted part-way keeps them too
    std::fs::write(&s.scenario, SCENARIO.replace("\"0 C\", ", "")).unwrap();
    let e = go(
        &forced,
        &Hooks {
            progress: false,
            cancel_after: Some(2),
            ..Hooks::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("interrupted"), "{e}");
    let after: Vec<(String, Vec<u8>)> = files_under(&dir)
        .into_iter()
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
        .collect();
    assert!(before == after, "the earlier outputs changed");
    // and --resume installs the new run in their place
    let mut resume = forced.clone();
    resume.force = false;
    resume.resume = true;
    go(&resume, &Hooks::default()).unwrap();
    let csv = read(dir.join("results.csv"));
    assert_eq!(csv.lines().count(), 1 + 2 * 3 * 2 * 36);
}

#[test]
fn a_file_of_the_user_where_an_output_goes_stops_the_install_and_resume_finishes() {
    let s = setup(SCENARIO);
    let a = args(&s, "run");
    go(
        &a,
        &Hooks {
            progress: false,
            cancel_after: Some(2),
            ..Hooks::default()
        },
    )
    .unwrap_err();
    let dir = s.root.join("run");
    // the user puts a file where the plots folder goes
    std::fs::write(dir.join("plots"), "mine").unwrap();
    let mut resume = a.clone();
    resume.resume = true;
    let e = go(&resume, &Hooks::default()).unwrap_err().to_string();
    assert!(
        e.contains("plots") && e.contains("did not write") && e.contains("--resume"),
        "{e}"
    );
    // both or neither: results.csv is not installed without summary.json
    assert!(!dir.join("results.csv").exists() && !dir.join("summary.json").exists());
    assert_eq!(read(dir.join("plots")), "mine");
    std::fs::remove_file(dir.join("plots")).unwrap();
    let out = go(&resume, &Hooks::default()).unwrap();
    assert!(
        out.lines
            .iter()
            .any(|l| l.contains("16 of 16 chunks from the journal")),
        "{:?}",
        out.lines
    );
    assert!(dir.join("results.csv").exists() && dir.join("summary.json").exists());
}

#[test]
fn a_run_stopped_while_installing_is_finished_by_resume() {
    let s = setup(SCENARIO);
    let b_text = format!("{SCENARIO}[output]\nformats = [\"svg\"]\nreport = false\n");
    // the outputs of run B alone, for comparison
    let b_alone = s.root.join("b_alone.toml");
    std::fs::write(&b_alone, &b_text).unwrap();
    let mut clean = args(&s, "clean");
    clean.scenario = Some(b_alone);
    go(&clean, &Hooks::default()).unwrap();
    // run A (SVG, PNG, report), a user's file, then B forced and stopped after the
    // first file it moves into place
    let a = args(&s, "run");
    go(&a, &Hooks::default()).unwrap();
    let dir = s.root.join("run");
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    std::fs::write(&s.scenario, &b_text).unwrap();
    let mut forced = a.clone();
    forced.force = true;
    let stopped = Hooks {
        crash_install_after: Some(1),
        ..Hooks::default()
    };
    go(&forced, &stopped).unwrap_err();
    // B's results.csv is in place, and A's summary.json is not left beside it
    assert_eq!(
        read(dir.join("results.csv")),
        read(s.root.join("clean/results.csv"))
    );
    assert!(!dir.join("summary.json").exists());
    assert!(read(dir.join(".rubfric/manifest.txt")).contains("state installing\n"));
    let mut resume = forced.clone();
    resume.force = false;
    resume.resume = true;
    go(&resume, &Hooks::default()).unwrap();
    let mut expected = files_under(&s.root.join("clean"));
    expected.push("notes.txt".into());
    expected.sort();
    assert_eq!(files_under(&dir), expected);
    assert_eq!(
        read(dir.join("results.csv")),
        read(s.root.join("clean/results.csv"))
    );
    assert_eq!(read(dir.join("notes.txt")), "mine");
}

#[test]
fn a_changed_chunk_is_recomputed() {
    let s = setup(SCENARIO);
    go(&args(&s, "reference"), &Hooks::default()).unwrap();
    let a = args(&s, "run");
    go(
        &a,
        &Hooks {
            progress: false,
            cancel_after: Some(3),
            ..Hooks::default()
        },
    )
    .unwrap_err();
    let chunks = s.root.join("run/.rubfric/chunks");
    let files: Vec<PathBuf> = std::fs::read_dir(&chunks)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    let journaled = files.len();
    assert!(journaled >= 3, "{journaled}");
    // change one hexadecimal digit of one value: still a well-formed chunk file
    let text = read(files[0].clone());
    let value_line = text.lines().nth(4).unwrap();
    let digit = value_line.chars().nth(5).unwrap();
    let changed_digit = if digit == '0' { '1' } else { '0' };
    let mut changed_line = value_line.to_string();
    changed_line.replace_range(5..6, &changed_digit.to_string());
    std::fs::write(&files[0], text.replacen(value_line, &changed_line, 1)).unwrap();
    let mut resume = a.clone();
    resume.resume = true;
    let out = go(&resume, &Hooks::default()).unwrap();
    let from_journal = format!("{} of 16 chunks from the journal", journaled - 1);
    assert!(
        out.lines.iter().any(|l| l.contains(&from_journal)),
        "{from_journal}: {:?}",
        out.lines
    );
    assert_eq!(
        read(s.root.join("run/results.csv")),
        read(s.root.join("reference/results.csv"))
    );
}

#[cfg(unix)]
#[test]
fn a_directory_another_run_holds_is_refused() {
    let s = setup(SCENARIO);
    let dir = s.root.join("run");
    std::fs::create_dir_all(&dir).unwrap();
    let held = Journal::new(&dir).lock().unwrap();
    let e = go(&args(&s, "run"), &Hooks::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("another rubfric run") && e.contains(&format!("process {}", std::process::id())),
        "{e}"
    );
    assert!(!dir.join("results.csv").exists() && !dir.join(".rubfric/chunks").exists());
    drop(held);
    go(&args(&s, "run"), &Hooks::default()).unwrap();
    assert!(dir.join("results.csv").exists());
}

#[test]
fn a_path_through_a_missing_folder_is_refused_and_creates_nothing() {
    let s = setup(SCENARIO);
    let mut a = args(&s, "a/../b");
    let e = go(&a, &Hooks::default()).unwrap_err().to_string();
    assert!(e.contains("does not exist") && e.contains("'..'"), "{e}");
    assert!(!s.root.join("a").exists() && !s.root.join("b").exists());
    // through a folder that exists it is an ordinary path
    std::fs::create_dir(s.root.join("a")).unwrap();
    go(&a, &Hooks::default()).unwrap();
    assert!(s.root.join("b/results.csv").exists());
    // missing folders above the run directory are created
    a.out = Some(s.root.join("c/d"));
    go(&a, &Hooks::default()).unwrap();
    assert!(s.root.join("c/d/summary.json").exists());
}

#[test]
fn a_grid_beyond_the_point_limit_is_refused_before_any_work() {
    let s = setup(SCENARIO);
    let mut a = args(&s, "run");
    // 2 q1 x 4 temperatures x 2 pressures x 36 velocities
    a.max_points = 575;
    let e = go(&a, &Hooks::default()).unwrap_err().to_string();
    assert!(
        e.contains("576 points")
                && e.contains("limit of 575")
                && e.contains("--max-points 576")
                // 576 points of 5 numbers (17 bytes each), 16 chunks of 128 bytes
                && e.contains("journal would take about 51.0 kB"),
        "{e}"
    );
    assert!(!s.root.join("run").exists());
    a.max_points = 576;
    go(&a, &Hooks::default()).unwrap();
}

/// `map_pressure` is drawn when asked for: one μ(v, p) map per instance and temperature.
#[test]
fn pressure_maps_are_drawn_on_request() {
    let s = setup(&SCENARIO.replace(
        "[sweep]",
        "[output]\nplots = [\"map_pressure\"]\nformats = [\"SVG\"]\nreport = false\n[sweep]",
    ));
    go(&args(&s, "run"), &Hooks::default()).unwrap();
    let mut names: Vec<String> = std::fs::read_dir(s.root.join("run").join("plots"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // 2 instances (q1 swept) × 4 temperatures
    assert_eq!(names.len(), 8, "{names:?}");
    assert!(names
        .iter()
        .all(|n| n.starts_with("map_pressure-") && n.ends_with(".svg")));
    assert!(names.contains(&"map_pressure-closed-form_q1_1e5-20_C.svg".to_string()));
    let svg = read(
        s.root
            .join("run/plots/map_pressure-closed-form_q1_1e5-20_C.svg"),
    );
    assert!(
        svg.contains("pressure p (MPa)"),
        "the pressure axis is labelled"
    );
}

#[test]
fn plots_report_and_summary_are_written() {
    let s = setup(SCENARIO);
    go(&args(&s, "run"), &Hooks::default()).unwrap();
    let run = s.root.join("run");
    let names: Vec<String> = std::fs::read_dir(run.join("plots"))
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    // per instance (2) and pressure (2): mu_velocity and map; per instance: area_ratio;
    // per pressure: comparison => (4 + 4 + 2 + 2) figures, each as SVG and PNG.
    assert_eq!(names.len(), 24, "{names:?}");
    for name in &names {
        let bytes = std::fs::read(run.join("plots").join(name)).unwrap();
        if name.ends_with(".png") {
            let decoder = png::Decoder::new(std::io::Cursor::new(&bytes));
            let mut reader = decoder.read_info().unwrap();
            let mut buf = vec![0; reader.output_buffer_size()];
            let info = reader.next_frame(&mut buf).unwrap();
            assert_eq!((info.width, info.height), SIZE_FOR_TESTS);
            // Drawn, not blank: many distinct colours (curves, text anti-aliasing).
            let mut colours: Vec<&[u8]> = buf.chunks(3).collect();
            colours.sort();
            colours.dedup();
            assert!(colours.len() > 50, "{name}: {} colours", colours.len());
        } else {
            let svg = String::from_utf8(bytes).unwrap();
            assert!(
                svg.contains("<svg") && svg.contains("sliding velocity v (m/s)"),
                "{name}"
            );
        }
    }
    let html = read(run.join("index.html"));
    assert_eq!(html.matches("<svg").count(), 12);
    assert!(html.contains("builtin:sbr_tread") && html.contains("runner test"));
    // summary.json: peaks agree with the maximum of results.csv, computed here again.
    let summary: serde_json::Value = serde_json::from_str(&read(run.join("summary.json"))).unwrap();
    let csv = read(run.join("results.csv"));
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| {
            // model, the numbers, and an empty status (every point has a result)
            let (numbers, status) = l.rsplit_once(',').unwrap();
            assert_eq!(status, "", "{l}");
            numbers
                .split(',')
                .skip(1)
                .map(|x| x.parse().unwrap())
                .collect()
        })
        .collect();
    let peaks = summary["peaks"].as_array().unwrap();
    assert_eq!(peaks.len(), 16);
    for p in peaks {
        let (t, pr, q1) = (
            p["temperature_k"].as_f64().unwrap(),
            p["pressure_pa"].as_f64().unwrap(),
            p["parameters"]["q1_rad_per_m"].as_f64().unwrap(),
        );
        let best = rows
            .iter()
            .filter(|r| r[1] == t && r[2] == pr && r[3] == q1)
            .map(|r| r[4])
            .fold(f64::MIN, f64::max);
        assert_eq!(p["mu_max"].as_f64().unwrap(), best);
    }
    assert_eq!(summary["rubfric_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(summary["points"], 576);
}

const SIZE_FOR_TESTS: (u32, u32) = (1100, 720);

#[test]
fn example_scenario_is_valid_for_any_registry() {
    let s = parse_scenario(EXAMPLE, Path::new("."), &Catalog::product()).unwrap();
    // The example runs the tread models of the catalog (a seal model needs a seal).
    let names: Vec<&str> = s.models.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["persson", "kluppel-heinrich"]);
    assert_eq!(s.compound, "builtin:sbr_tread");
    assert_eq!(
        s.conditions.temperatures,
        vec![283.15, 293.15, 313.15, 333.15]
    );
    assert_eq!(s.conditions.pressures, vec![3e5]);
    assert_eq!(s.conditions.velocities.len(), 71);
    let surface = rubfric::surface::resolve_surface(&s.surface).unwrap();
    let k = surface.kluppel.unwrap();
    use rubfric::numerics::tolerance::{close, ALGEBRA};
    assert_eq!(k.fractal_dimension, 2.14);
    assert!(close(k.xi_perp, 0.81e-3, ALGEBRA) && close(k.xi_par, 3.87e-3, ALGEBRA));
    // The self-affine PSD: H = 3 - D, and an rms slope below Persson's xi_c ~ 1
    // (physics.md 2.4): 0.728 from the closed-form m2 with C0 = 6.75e-16 m^4,
    // q0 = 1.62e3 1/m, q1 = 1e6 1/m (computed separately).
    let psd = surface.psd.unwrap();
    assert!(
        (psd.rms_slope() - 0.728).abs() < 0.005,
        "{}",
        psd.rms_slope()
    );
}
