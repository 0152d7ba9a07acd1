//! `rubfric run [SCENARIO.toml] [--out DIR] [--threads N] [--resume] [--force]`: the main
//! job. Runs a scenario (or the embedded example) and writes into the run directory:
//!
//! ```text
//! results.csv        every point of every model (see rubfric::scenario::results)
//! summary.json       inputs, version, peak μ per model/temperature/pressure, timing
//! plots/*.svg|png    μ(v) per temperature with contributions, A/A₀(v), model comparison, μ(v, T) map, μ(v, p) map
//! index.html         self-contained report (inline SVG)
//! .rubfric/          the journal that lets `--resume` continue an interrupted run
//! ```
//!
//! Every file is written whole or not at all (temporary file, then rename). Finished chunks
//! are journaled as they complete, so a run stopped by Ctrl-C or killed loses at most the
//! chunks in flight and `--resume` continues it. The final outputs are rendered at the end
//! into `.rubfric/staging/` and only then moved into place, replacing exactly the files the
//! manifest says an earlier run wrote: a run that fails leaves the earlier results as they
//! were, and a file of the user's is never removed or overwritten. A lock keeps a second
//! run out of a directory in use (see `journal`).

mod journal;
pub(super) mod plots;
mod report;

use crate::error::{fail, CliError, CliResult, Context};
use crate::output::{json_number, write_atomic};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use journal::{chunk_bytes, fnv1a, Journal, Manifest, RunLock, RunState};
use rubfric::fit::ResidualForm;
use rubfric::friction::{Catalog, OptionValue};
use rubfric::io::files::{InputFile, InputFiles};
use rubfric::scenario::{
    parse_scenario, peaks, BandRule, ChunkValues, ImageFormat, Plan, PlanSize, ResultsTable,
    RunError, Scenario, Spread,
};
use rubfric::surface::resolve_surface_with;
use serde_json::json;
use std::io::IsTerminal;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The default example scenario (a tread compound on a road surface).
pub const EXAMPLE: &str = include_str!("run/example.toml");

/// Default run directory.
pub const DEFAULT_OUT: &str = "rubfric-out";

/// Points (rows of `results.csv`) a run may have unless `--max-points` raises the limit:
/// a typo in a grid (a range of 10^5 velocities, a long sweep) is refused before any work
/// instead of running for days. Its journal takes at most about 17 bytes per value.
pub const DEFAULT_MAX_POINTS: u64 = 1_000_000;

/// Above this estimate of the journal's size a note says so before the run starts.
const LARGE_JOURNAL_BYTES: u64 = 256 << 20;

#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Scenario TOML file; without it the embedded example runs (see --print-example).
    pub scenario: Option<PathBuf>,
    /// Run directory [default: the scenario's output.directory, else rubfric-out].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: one per core; at most one per core]; results do not depend
    /// on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Largest number of points (rows of results.csv) to run; a larger grid is refused
    /// before any work.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_MAX_POINTS)]
    pub max_points: u64,
    /// Continue an interrupted run in the run directory (same scenario and inputs).
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Replace the outputs of an earlier run in the run directory (only the files that run
    /// wrote; a directory that never held a run is refused).
    #[arg(long)]
    pub force: bool,
    /// Print the embedded example scenario and exit.
    #[arg(long)]
    pub print_example: bool,
    /// Stop at the first point a model cannot give (default: give it a status and go on).
    #[arg(long)]
    pub strict: bool,
    /// Scenario text and the directory its relative paths are read from, in place of a
    /// file (the Python package's scenarios given as dicts; not a command-line flag). The
    /// manifest records it as `python-scenario`.
    #[arg(skip)]
    pub scenario_text: Option<(String, PathBuf)>,
}

/// What [`run_directory`] did.
#[derive(Debug)]
pub struct RunReport {
    /// The lines `rubfric run` prints at the end (where the outputs are, peaks, failures).
    pub lines: Vec<String>,
    /// Points a model could not give (they have a status in `results.csv`).
    pub failed_points: usize,
    /// The results table written as `results.csv`; `None` where a `--resume` found the
    /// run complete and wrote nothing.
    pub table: Option<ResultsTable>,
}

/// `rubfric run` without a terminal: no progress bar, no Ctrl-C handler, nothing printed
/// but the compound's warnings (stderr, as the CLI prints them). The run directory is the
/// one `rubfric run --out` writes, by the same code (the Python package's `rubfric.run`
/// with `out`).
pub fn run_directory(args: &RunArgs) -> CliResult<RunReport> {
    let cancel = AtomicBool::new(false);
    let outcome = execute(args, &Catalog::product(), &cancel, &Hooks::default())?;
    Ok(RunReport {
        lines: outcome.lines,
        failed_points: outcome.failed_points,
        table: outcome.table,
    })
}

/// Test hooks: progress display and an interruption after N chunks.
#[derive(Debug, Clone, Default)]
pub(crate) struct Hooks {
    /// Draw a progress bar on stderr.
    pub progress: bool,
    /// Raise the cancellation flag after this many chunks (tests of resumption).
    pub cancel_after: Option<usize>,
    /// Stop the install after moving this many files, as a crash would (tests of `--resume`
    /// finishing an install).
    pub crash_install_after: Option<usize>,
}

/// What a finished run did, for the human summary.
#[derive(Debug)]
pub(crate) struct Outcome {
    pub lines: Vec<String>,
    /// Points a model could not give (they have a status in `results.csv`).
    pub failed_points: usize,
    /// The table written as `results.csv` (`None`: nothing was written).
    pub table: Option<ResultsTable>,
}

pub fn run(args: RunArgs) -> CliResult<Completion> {
    if args.print_example {
        print!("{EXAMPLE}");
        return Ok(Completion::Complete);
    }
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let cancel = Arc::clone(&cancel);
        // First Ctrl-C: finish the chunks in flight, journal them and stop. A second one
        // exits at once, which is safe too: every file is written whole, and the journal
        // keeps what was done. (If the handler cannot be installed, Ctrl-C kills the
        // process, which the journal survives as well.)
        let _ = ctrlc::set_handler(move || {
            if cancel.swap(true, Ordering::SeqCst) {
                eprintln!(
                    "rubfric: stopped; finished chunks are journaled (continue with --resume)"
                );
                std::process::exit(130);
            }
            eprintln!("rubfric: finishing the chunks in flight (Ctrl-C again to stop now)");
        });
    }
    let hooks = Hooks {
        progress: std::io::stderr().is_terminal(),
        cancel_after: None,
        crash_install_after: None,
    };
    let outcome = execute(&args, &Catalog::product(), &cancel, &hooks)?;
    for line in outcome.lines {
        println!("{line}");
    }
    Ok(Completion::of(outcome.failed_points))
}

/// Where the scenario comes from.
struct Source {
    text: String,
    base: PathBuf,
    /// Shown in messages; `builtin example` or the path.
    name: String,
    /// Recorded in the manifest: the absolute path or `builtin-example`.
    id: String,
}

fn source_from_path(path: &Path) -> CliResult<Source> {
    let text = rubfric::io::text::read_text(path).context(path.display())?;
    let absolute = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    Ok(Source {
        text,
        base: path.parent().map(Path::to_path_buf).unwrap_or_default(),
        name: path.display().to_string(),
        id: absolute.display().to_string(),
    })
}

fn example_source() -> Source {
    Source {
        text: EXAMPLE.to_string(),
        base: PathBuf::from("."),
        name: "builtin example".into(),
        id: "builtin-example".into(),
    }
}

/// Whether `dir` is absent or holds nothing but a journal folder without a manifest (what a
/// run leaves that stopped between taking the lock and starting its journal).
fn is_empty_dir(dir: &Path) -> CliResult<bool> {
    match std::fs::read_dir(dir) {
        Ok(entries) => Ok(entries
            .flatten()
            .all(|e| e.file_name() == journal::JOURNAL_DIR)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(true),
        Err(e) => fail(format!("{}: {e}", dir.display())),
    }
}

pub(crate) fn execute(
    args: &RunArgs,
    catalog: &Catalog,
    cancel: &AtomicBool,
    hooks: &Hooks,
) -> CliResult<Outcome> {
    let threads = worker_threads(args.threads)?;
    let source = scenario_source(args)?;
    let scenario = parse_scenario(&source.text, &source.base, catalog).context(&source.name)?;
    check_size(PlanSize::of(&scenario, catalog), args.max_points, &source)?;
    let started = Instant::now();
    // every file the scenario names, and those they name, read once: the fingerprint of
    // the run is taken from the bytes loaded
    let files = InputFiles::new();
    let compound = scenario.load_compound_with(&files).context(&source.name)?;
    super::material::warn_about(&scenario.compound, &compound);
    let surface = resolve_surface_with(&scenario.surface, &files)
        .map_err(|e| CliError(format!("{}: surface: {e}", source.name)))?;
    // the fitted files of the bands count among the inputs (their text was read with the
    // scenario)
    let mut inputs = files.files();
    inputs.extend(scenario.models.iter().filter_map(|m| {
        let (path, text) = m.uncertainty.as_ref()?.fitted_file.as_ref()?;
        Some(InputFile {
            path: path.clone(),
            bytes: Some(text.as_bytes().into()),
        })
    }));
    let mut run_dir = match RunDirectory::open(args, &scenario, &source, &inputs)? {
        Opened::Ready(d) => d,
        Opened::AlreadyComplete(line) => {
            return Ok(Outcome {
                lines: vec![line],
                failed_points: 0,
                table: None,
            })
        }
    };

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| CliError(format!("cannot start worker threads: {e}")))?;
    let plan = pool
        .install(|| Plan::new(&scenario, catalog, &compound, &surface))
        .map_err(|e| CliError(format!("{}: {e}", source.name)))?;
    // Nothing is written into the directory before this point.
    let _lock = run_dir.claim(args, &scenario, &plan, &source)?;
    run_dir.crash_install_after = hooks.crash_install_after;
    let computed = compute(args, &run_dir, &plan, &pool, cancel, hooks, &source)?;
    // wall_seconds is taken when the outputs are written
    let timing = Timing {
        wall_seconds: 0.0,
        compute_seconds: started.elapsed().as_secs_f64(),
        threads: pool.current_num_threads(),
        computed: computed.computed,
        resumed: computed.resumed,
    };
    let written = write_outputs(
        &run_dir,
        &scenario,
        &source,
        &plan,
        &computed.values,
        timing,
        started,
    )?;
    Ok(Outcome {
        lines: console_lines(&run_dir.dir, &scenario, &source, &plan, &written),
        failed_points: written.failures.len(),
        table: Some(written.table),
    })
}

/// The worker threads for `--threads`: at least 1, at most one per core (more threads only
/// compete for the same cores, and results do not depend on the count: `--threads 100000`
/// would start 100000 threads). 0 leaves the choice to rayon (one per core).
fn worker_threads(requested: Option<usize>) -> CliResult<usize> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    match requested {
        Some(0) => fail("--threads must be at least 1"),
        Some(n) if n > cores => {
            eprintln!(
                "rubfric: note: --threads {n} is more than the {cores} cores of this machine; using {cores}"
            );
            Ok(cores)
        }
        Some(n) => Ok(n),
        None => Ok(0),
    }
}

/// Refuses a grid of more than `max_points` points before any model is prepared, with the
/// count it would need and the journal it would write; notes a large journal. (The
/// estimate counts every point as numbers; a point without a result takes the length of
/// its reason instead.)
fn check_size(size: PlanSize, max_points: u64, source: &Source) -> CliResult<()> {
    let journal = size
        .chunks
        .saturating_mul(chunk_bytes(0))
        .saturating_add(size.values.saturating_mul(chunk_bytes(1) - chunk_bytes(0)));
    if size.points > max_points {
        return fail(format!(
            "{}: the scenario has {} points ({} chunks of {} velocities), more than the limit of {max_points} points; its journal would take about {}; to run it anyway, raise the limit with --max-points {}",
            source.name,
            size.points,
            size.chunks,
            size.velocities,
            byte_size(journal),
            size.points
        ));
    }
    if journal > LARGE_JOURNAL_BYTES {
        eprintln!(
            "rubfric: note: the journal of this run takes about {} in the run directory's .rubfric/ (removed when the run completes)",
            byte_size(journal)
        );
    }
    Ok(())
}

/// A size in bytes for messages: `512 B`, `3.4 MB`, `1.2 GB` (decimal units, 2 digits).
fn byte_size(bytes: u64) -> String {
    let b = bytes as f64;
    match bytes {
        0..1_000 => format!("{bytes} B"),
        1_000..1_000_000 => format!("{:.1} kB", b / 1e3),
        1_000_000..1_000_000_000 => format!("{:.1} MB", b / 1e6),
        _ => format!("{:.1} GB", b / 1e9),
    }
}

/// The scenario given, the one of the run being resumed, or the embedded example.
fn scenario_source(args: &RunArgs) -> CliResult<Source> {
    let default_dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_OUT));
    if let Some((text, base)) = &args.scenario_text {
        return Ok(Source {
            text: text.clone(),
            base: base.clone(),
            name: "scenario".into(),
            id: "python-scenario".into(),
        });
    }
    match &args.scenario {
        Some(path) => source_from_path(path),
        None if args.resume => match Journal::new(&default_dir).manifest()? {
            Some(m) if m.scenario != "builtin-example" => source_from_path(Path::new(&m.scenario)),
            _ => Ok(example_source()),
        },
        None => Ok(example_source()),
    }
}

/// The run directory, checked for a new run or a resumption, with its journal.
struct RunDirectory {
    dir: PathBuf,
    journal: Journal,
    /// Of the inputs: the rubfric version, the scenario text and the files it names.
    fingerprint: u64,
    /// The command that resumes this run, for messages.
    resume_hint: String,
    /// What the directory holds, as found by `open` (and checked again under the lock).
    found: Found,
    /// [`Hooks::crash_install_after`].
    crash_install_after: Option<usize>,
}

enum Opened {
    Ready(RunDirectory),
    /// `--resume` of a complete run: nothing to do (the line says so).
    AlreadyComplete(String),
}

/// What a run directory holds, for the run about to use it.
#[derive(Debug, Clone, PartialEq)]
enum Found {
    /// Nothing (absent or empty): a new run.
    Nothing,
    /// An earlier run, to be replaced (`--force`) or continued (`--resume`).
    Run(Manifest),
    /// `--resume` of a run that is complete.
    Complete,
}

impl Found {
    /// The files an earlier run wrote into the directory (which this run may replace).
    fn previous_outputs(&self) -> &[String] {
        match self {
            Found::Run(m) => &m.outputs,
            _ => &[],
        }
    }
}

/// The files every run writes whatever its plots: checked before any work, so that a
/// user's file of one of these names stops the run at once (plots are checked at the end).
fn fixed_outputs(scenario: &Scenario) -> Vec<&'static str> {
    let mut names = vec!["results.csv", "summary.json"];
    if scenario.output.report {
        names.push("index.html");
    }
    names
}

impl RunDirectory {
    /// Chooses the directory (`--out`, the scenario's `[output] directory`, or the default)
    /// and checks it, writing nothing: empty or absent for a new run, an earlier run's
    /// directory for `--force`, an interrupted run of the same inputs for `--resume`. The
    /// fingerprint is taken from the scenario text and `inputs`, the files loaded for it.
    fn open(
        args: &RunArgs,
        scenario: &Scenario,
        source: &Source,
        inputs: &[InputFile],
    ) -> CliResult<Opened> {
        let dir = args
            .out
            .clone()
            .or_else(|| scenario.output.directory.clone())
            .unwrap_or_else(|| PathBuf::from(DEFAULT_OUT));
        check_creatable(&dir)?;
        let paths: Vec<String> = inputs
            .iter()
            .map(|f| f.path.display().to_string())
            .collect();
        let mut parts: Vec<&[u8]> =
            vec![env!("CARGO_PKG_VERSION").as_bytes(), source.text.as_bytes()];
        for (file, path) in inputs.iter().zip(&paths) {
            // an absent optional file (a sidecar) counts: its appearance changes the inputs
            parts.push(path.as_bytes());
            parts.push(file.bytes.as_deref().unwrap_or(b"\0absent"));
        }
        let fingerprint = fnv1a(&parts);
        let resume_hint = format!(
            "rubfric run{} --out {} --resume",
            args.scenario
                .as_ref()
                .map(|p| format!(" {}", p.display()))
                .unwrap_or_default(),
            dir.display()
        );
        let journal = Journal::new(&dir);
        let found = inspect(&dir, &journal, args, fingerprint, &fixed_outputs(scenario))?;
        if found == Found::Complete {
            return Ok(Opened::AlreadyComplete(format!(
                "{}: the run is already complete; nothing to resume",
                dir.display()
            )));
        }
        Ok(Opened::Ready(RunDirectory {
            dir,
            journal,
            fingerprint,
            resume_hint,
            found,
            crash_install_after: None,
        }))
    }

    /// Takes the directory for this run: creates it, locks it, checks again under the lock
    /// that it holds what `open` found, and starts the journal (for `--force`, without the
    /// earlier run's chunks; the earlier outputs stay until the new ones are installed).
    fn claim(
        &self,
        args: &RunArgs,
        scenario: &Scenario,
        plan: &Plan,
        source: &Source,
    ) -> CliResult<RunLock> {
        std::fs::create_dir_all(&self.dir).context(self.dir.display())?;
        let lock = self.journal.lock()?;
        let now = inspect(
            &self.dir,
            &self.journal,
            args,
            self.fingerprint,
            &fixed_outputs(scenario),
        )?;
        if now != self.found {
            return fail(format!(
                "{}: changed while this run was preparing (another run?); run again",
                self.dir.display()
            ));
        }
        if !args.resume {
            self.journal.remove_chunks()?;
        }
        self.journal.remove_staging()?;
        self.journal.write_manifest(&self.manifest(
            plan,
            source,
            RunState::Running,
            self.found.previous_outputs(),
        ))?;
        Ok(lock)
    }

    fn manifest(
        &self,
        plan: &Plan,
        source: &Source,
        state: RunState,
        outputs: &[String],
    ) -> Manifest {
        Manifest {
            fingerprint: self.fingerprint,
            chunks: plan.chunks.len(),
            state,
            scenario: source.id.clone(),
            outputs: outputs.to_vec(),
        }
    }
}

/// Refuses a run directory that is a file, or a path that goes up (`..`) out of a folder
/// that does not exist: creating it would leave that folder behind (`--out a/../b` would
/// create `a/`). The directory itself and missing folders above it are created.
fn check_creatable(dir: &Path) -> CliResult<()> {
    if dir.exists() && !dir.is_dir() {
        return fail(format!("{}: exists and is not a directory", dir.display()));
    }
    let mut prefix = PathBuf::new();
    for part in dir.components() {
        if part == Component::ParentDir && !prefix.as_os_str().is_empty() && !prefix.is_dir() {
            return fail(format!(
                "{}: {} does not exist, and rubfric does not create a folder only to leave it by '..'; give the path without it",
                dir.display(),
                prefix.display()
            ));
        }
        prefix.push(part);
    }
    Ok(())
}

/// What `dir` holds, and whether this run (new, `--force` or `--resume`) may use it.
fn inspect(
    dir: &Path,
    journal: &Journal,
    args: &RunArgs,
    fingerprint: u64,
    fixed_outputs: &[&str],
) -> CliResult<Found> {
    let manifest = if dir.is_dir() {
        journal.manifest()?
    } else {
        None
    };
    let found = match manifest {
        None if is_empty_dir(dir)? => return Ok(Found::Nothing),
        None if args.resume => {
            return fail(format!(
                "{}: no interrupted rubfric run to resume there",
                dir.display()
            ))
        }
        None if args.force => {
            return fail(format!(
                "{}: holds no rubfric run (no {}/manifest.txt), so --force has nothing to replace; its files are not rubfric's: choose another --out",
                dir.display(),
                journal::JOURNAL_DIR
            ))
        }
        Some(m) if args.resume && m.fingerprint != fingerprint => {
            return fail(format!(
                "{}: cannot resume: the run there was started from other inputs (the scenario, a file it names, or the rubfric version changed); use --force to start over",
                dir.display()
            ))
        }
        Some(m) if args.resume && m.state == RunState::Complete => return Ok(Found::Complete),
        Some(m) if args.resume || args.force => Found::Run(m),
        _ => {
            return fail(format!(
                "{}: exists and is not empty; use --force to replace the earlier run, or --resume to continue an interrupted one",
                dir.display()
            ))
        }
    };
    for name in fixed_outputs {
        if dir.join(name).symlink_metadata().is_ok()
            && !found.previous_outputs().iter().any(|o| o == name)
        {
            return fail(format!(
                "{}: rubfric did not write this file and does not replace it; move it away and run again",
                dir.join(name).display()
            ));
        }
    }
    Ok(found)
}

/// Every chunk's values, from the journal or computed now.
struct Computed {
    values: Vec<ChunkValues>,
    /// Chunks computed by this call.
    computed: usize,
    /// Chunks taken from the journal.
    resumed: usize,
}

/// Computes the chunks the journal does not hold, journaling each as it finishes (with a
/// progress bar on a terminal); `--strict` stops at the first point without a result.
fn compute(
    args: &RunArgs,
    run_dir: &RunDirectory,
    plan: &Plan,
    pool: &rayon::ThreadPool,
    cancel: &AtomicBool,
    hooks: &Hooks,
    source: &Source,
) -> CliResult<Computed> {
    let (journal, fingerprint) = (&run_dir.journal, run_dir.fingerprint);
    let mut slots: Vec<Option<ChunkValues>> = if args.resume {
        journal.read_chunks(plan, fingerprint)
    } else {
        vec![None; plan.chunks.len()]
    };
    let resumed = slots.iter().filter(|s| s.is_some()).count();
    let pending: Vec<usize> = (0..plan.chunks.len())
        .filter(|&i| slots[i].is_none())
        .collect();

    let bar = if hooks.progress && !pending.is_empty() {
        let bar =
            ProgressBar::with_draw_target(Some(pending.len() as u64), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} chunks, ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar
    } else {
        ProgressBar::hidden()
    };
    let done = AtomicUsize::new(0);
    let journal_error = Mutex::new(None::<String>);
    let on_chunk = |index: usize, values: &ChunkValues| -> Result<(), String> {
        if args.strict {
            if let Some((k, reason)) = values.failures().next() {
                return Err(format!(
                    "--strict: {}: {reason}",
                    point_label(plan, index, plan.velocities[k])
                ));
            }
        }
        journal
            .write_chunk(fingerprint, index, values)
            .map_err(|e| {
                let message = e.to_string();
                if let Ok(mut slot) = journal_error.lock() {
                    *slot = Some(message.clone());
                }
                message
            })?;
        bar.inc(1);
        let n = done.fetch_add(1, Ordering::SeqCst) + 1;
        if hooks.cancel_after.is_some_and(|k| n >= k) {
            cancel.store(true, Ordering::SeqCst);
        }
        Ok(())
    };
    let computed = pool.install(|| plan.run(&pending, cancel, &on_chunk));
    bar.finish_and_clear();
    let computed = match computed {
        Ok(v) => v,
        Err(RunError::Cancelled { completed, .. }) => {
            return fail(format!(
                "interrupted: {} of {} chunks are done and journaled in {}; continue with: {}",
                resumed + completed,
                plan.chunks.len(),
                run_dir.dir.display(),
                run_dir.resume_hint
            ))
        }
        Err(e) => return fail(format!("{}: {e}", source.name)),
    };
    for (i, v) in pending.iter().zip(computed) {
        slots[*i] = Some(v);
    }
    Ok(Computed {
        values: slots
            .into_iter()
            .map(|s| {
                s.unwrap_or(ChunkValues {
                    points: Vec::new(),
                    bands: None,
                })
            })
            .collect(),
        computed: pending.len(),
        resumed,
    })
}

/// What the outputs step wrote, for the console.
struct Written {
    table: ResultsTable,
    failures: Vec<Failure>,
    peaks: Vec<rubfric::scenario::Peak>,
    /// Number of figures (each in every format of `[output] formats`).
    figures: usize,
    wall_seconds: f64,
    threads: usize,
    resumed: usize,
    bands: Vec<BandCount>,
}

/// Renders the final outputs into the staging folder, `results.csv`, the plots, `index.html`,
/// `summary.json`, then installs them (see [`install`]).
fn write_outputs(
    run_dir: &RunDirectory,
    scenario: &Scenario,
    source: &Source,
    plan: &Plan,
    values: &[ChunkValues],
    timing: Timing,
    started: Instant,
) -> CliResult<Written> {
    let dir = &run_dir.journal.staging_dir();
    run_dir.journal.remove_staging()?;
    std::fs::create_dir_all(dir).context(dir.display())?;
    let failures = failure_list(plan, values);
    let band_list = band_counts(scenario, plan, values);
    let mut files = Vec::new();
    let table = ResultsTable::new(plan, values);
    write_atomic(&dir.join("results.csv"), table.to_csv().as_bytes())?;
    files.push("results.csv".to_string());
    let figures = plots::figures(plan, &scenario.output.plots);
    let mut report_figures = Vec::new();
    if !figures.is_empty() && (!scenario.output.formats.is_empty() || scenario.output.report) {
        std::fs::create_dir_all(dir.join("plots")).context(dir.join("plots").display())?;
    }
    for fig in &figures {
        let mut svg_for_report = None;
        for &format in &scenario.output.formats {
            let bytes = plots::render(fig, plan, values, format).map_err(CliError)?;
            let name = format!("plots/{}.{}", fig.stem, format.extension());
            write_atomic(&dir.join(&name), &bytes)?;
            files.push(name);
            if format == ImageFormat::Svg {
                svg_for_report = Some(String::from_utf8_lossy(&bytes).into_owned());
            }
        }
        if scenario.output.report {
            let svg = match svg_for_report {
                Some(s) => s,
                None => String::from_utf8_lossy(
                    &plots::render(fig, plan, values, ImageFormat::Svg).map_err(CliError)?,
                )
                .into_owned(),
            };
            report_figures.push((fig.title.clone(), svg));
        }
    }
    let peak_list = peaks(plan, values);
    if scenario.output.report {
        write_atomic(
            &dir.join("index.html"),
            report::html(
                scenario,
                &source.name,
                plan,
                &peak_list,
                &failures,
                &band_list,
                &report_figures,
            )
            .as_bytes(),
        )?;
        files.push("index.html".to_string());
    }
    files.push("summary.json".to_string());
    let timing = Timing {
        wall_seconds: started.elapsed().as_secs_f64(),
        ..timing
    };
    let (wall_seconds, threads, resumed) = (timing.wall_seconds, timing.threads, timing.resumed);
    let mut summary = summary_json(
        scenario, source, plan, &peak_list, &failures, &files, timing,
    );
    if let (Some(map), false) = (summary.as_object_mut(), band_list.is_empty()) {
        map.insert("bands".into(), bands_json(scenario, &band_list));
    }
    let mut summary_text =
        serde_json::to_string_pretty(&summary).map_err(|e| CliError(e.to_string()))?;
    summary_text.push('\n');
    write_atomic(&dir.join("summary.json"), summary_text.as_bytes())?;
    install(run_dir, plan, source, &files)?;
    Ok(Written {
        table,
        failures,
        peaks: peak_list,
        figures: figures.len(),
        wall_seconds,
        threads,
        resumed,
        bands: band_list,
    })
}

/// Moves the staged outputs `new` into the run directory. First every one is checked: a
/// file of that name that no earlier run wrote (a user's) stops the install before anything
/// moves, with the journal kept so that `--resume` finishes once it is moved away. Then the
/// manifest lists the earlier and the new outputs (state `installing`), the earlier
/// `summary.json` is removed first and the new one moved in last (a `summary.json` always
/// sits beside the `results.csv` it describes), earlier outputs the new run does not write
/// are removed, and the manifest then lists exactly the new outputs (state `complete`).
fn install(run_dir: &RunDirectory, plan: &Plan, source: &Source, new: &[String]) -> CliResult<()> {
    let (dir, staging) = (&run_dir.dir, run_dir.journal.staging_dir());
    let previous = run_dir.found.previous_outputs();
    let not_ours = |path: &Path, what: &str| {
        fail(format!(
            "{}: {what}rubfric did not write it and does not replace it; move it away and continue with: {}",
            path.display(),
            run_dir.resume_hint
        ))
    };
    for name in new {
        let target = dir.join(name);
        if let Some(parent) = target.parent().filter(|p| p != dir) {
            if parent.symlink_metadata().is_ok_and(|m| !m.is_dir()) {
                return not_ours(parent, "exists and is not a directory; ");
            }
        }
        if target.symlink_metadata().is_ok() && !previous.contains(name) {
            return not_ours(&target, "");
        }
    }
    let mut both: Vec<String> = previous.to_vec();
    both.extend(new.iter().filter(|n| !previous.contains(n)).cloned());
    let journal = &run_dir.journal;
    journal.write_manifest(&run_dir.manifest(plan, source, RunState::Installing, &both))?;
    let remove = |name: &str| match std::fs::remove_file(dir.join(name)) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => fail(format!("{}: {e}", dir.join(name).display())),
    };
    const SUMMARY: &str = "summary.json";
    if previous.iter().any(|n| n == SUMMARY) {
        remove(SUMMARY)?;
    }
    for old in previous.iter().filter(|o| !new.contains(o)) {
        remove(old)?;
    }
    let summary_last = new
        .iter()
        .filter(|n| *n != SUMMARY)
        .chain(new.iter().filter(|n| *n == SUMMARY));
    for (moved, name) in summary_last.enumerate() {
        if run_dir.crash_install_after == Some(moved) {
            return fail(format!("test hook: install stopped after {moved} files"));
        }
        let target = dir.join(name);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).context(parent.display())?;
        }
        std::fs::rename(staging.join(name), &target).context(target.display())?;
    }
    // the plots folder of an earlier run, if this run has no plots and nothing else is in it
    let in_plots = |n: &String| n.starts_with("plots/");
    if previous.iter().any(in_plots) && !new.iter().any(in_plots) {
        let _ = std::fs::remove_dir(dir.join("plots"));
    }
    journal.write_manifest(&run_dir.manifest(plan, source, RunState::Complete, new))?;
    journal.remove_chunks()?;
    journal.remove_staging()
}

/// The console summary of a finished run: inputs, peaks, points without a result, files.
fn console_lines(
    dir: &Path,
    scenario: &Scenario,
    source: &Source,
    plan: &Plan,
    w: &Written,
) -> Vec<String> {
    let mut lines = vec![
        format!(
            "rubfric run: {}",
            scenario
                .title
                .clone()
                .unwrap_or_else(|| source.name.clone())
        ),
        format!("compound     {}", scenario.compound),
        format!("surface      {}", scenario.surface.describe()),
        format!(
            "points       {} ({} models x {} temperatures x {} pressures x {} velocities{})",
            plan.point_count(),
            plan.instances.len(),
            plan.temperatures.len(),
            plan.pressures.len(),
            plan.velocities.len(),
            if w.resumed > 0 {
                format!(
                    "; {} of {} chunks from the journal",
                    w.resumed,
                    plan.chunks.len()
                )
            } else {
                String::new()
            }
        ),
        format!(
            "time         {:.2} s on {} threads",
            w.wall_seconds, w.threads
        ),
        String::new(),
        format!(
            "{:<28} {:>8} {:>10} {:>8} {:>12}",
            "model", "T", "p", "mu_max", "at v (m/s)"
        ),
    ];
    for p in &w.peaks {
        lines.push(format!(
            "{:<28} {:>8} {:>10} {:>8.4} {:>12.3e}",
            plan.instances[p.instance].label,
            plots::celsius_label(p.temperature),
            plots::pressure_label(p.pressure),
            p.mu,
            p.velocity
        ));
    }
    lines.push(String::new());
    for b in &w.bands {
        if let Some(u) = scenario
            .models
            .iter()
            .find(|m| m.name == b.model)
            .and_then(|m| m.uncertainty.as_ref())
        {
            lines.push(format!("band         {}: {}", b.model, u.description()));
        }
        if b.points_without_band > 0 {
            lines.push(format!(
                "             {} points have no band (band_status column of results.csv), e.g.: {}",
                b.points_without_band,
                b.first_reason.as_deref().unwrap_or_default()
            ));
        }
    }
    if !w.bands.is_empty() {
        lines.push(String::new());
    }
    if !w.failures.is_empty() {
        lines.push(format!(
            "partial      {} of {} points have no result (status column of results.csv):",
            w.failures.len(),
            plan.point_count()
        ));
        for f in w.failures.iter().take(5) {
            lines.push(format!("  {}: {}", f.point, f.reason));
        }
        if w.failures.len() > 5 {
            lines.push(format!(
                "  ... and {} more (see summary.json)",
                w.failures.len() - 5
            ));
        }
        lines.push(String::new());
    }
    lines.push(format!(
        "written to {}: results.csv, summary.json{}{}",
        dir.display(),
        if scenario.output.report {
            ", index.html"
        } else {
            ""
        },
        if w.figures == 0 || scenario.output.formats.is_empty() {
            String::new()
        } else {
            format!(
                ", {} plots in plots/",
                w.figures * scenario.output.formats.len()
            )
        }
    ));
    lines
}

/// How a run or a friction command ended: every point computed, or some without a result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Completion {
    /// Every point has a result.
    Complete,
    /// Outputs are written, but this many points have a status instead of a result.
    Partial(usize),
}

impl Completion {
    /// `Partial` when some points failed.
    pub fn of(failed_points: usize) -> Self {
        if failed_points == 0 {
            Completion::Complete
        } else {
            Completion::Partial(failed_points)
        }
    }
}

/// A point without a result: where, and why.
pub(crate) struct Failure {
    /// Model label and conditions, as a user reads them.
    pub point: String,
    /// The model's reason.
    pub reason: String,
    pub model: String,
    pub velocity: f64,
    pub temperature: f64,
    pub pressure: f64,
    pub standstill_time: Option<f64>,
}

/// The model and conditions of the point at `velocity` of chunk `index`, for messages.
pub(crate) fn point_label(plan: &Plan, index: usize, velocity: f64) -> String {
    let c = plan.chunks[index];
    format!(
        "{} at v = {velocity:e} m/s, T = {}, p = {}{}",
        plan.instances[c.instance].label,
        plots::celsius_label(plan.temperatures[c.temperature]),
        plots::pressure_label(plan.pressures[c.pressure]),
        c.standstill
            .map(|s| format!(", standstill {} s", plan.standstill_times[s]))
            .unwrap_or_default()
    )
}

/// Every point without a result, in plan order.
pub(crate) fn failure_list(plan: &Plan, values: &[ChunkValues]) -> Vec<Failure> {
    let mut out = Vec::new();
    for (index, chunk_values) in values.iter().enumerate() {
        let c = plan.chunks[index];
        for (k, reason) in chunk_values.failures() {
            let v = plan.velocities[k];
            out.push(Failure {
                point: point_label(plan, index, v),
                reason: reason.to_string(),
                model: plan.instances[c.instance].label.clone(),
                velocity: v,
                temperature: plan.temperatures[c.temperature],
                pressure: plan.pressures[c.pressure],
                standstill_time: c.standstill.map(|s| plan.standstill_times[s]),
            });
        }
    }
    out
}

/// Points listed one by one in `summary.json` (all are counted).
const LISTED_FAILURES: usize = 100;

struct Timing {
    wall_seconds: f64,
    compute_seconds: f64,
    threads: usize,
    computed: usize,
    resumed: usize,
}

fn summary_json(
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
fn bands_json(scenario: &Scenario, counts: &[BandCount]) -> serde_json::Value {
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

#[cfg(test)]
mod tests {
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
            e.contains("another rubfric run")
                && e.contains(&format!("process {}", std::process::id())),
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
        let summary: serde_json::Value =
            serde_json::from_str(&read(run.join("summary.json"))).unwrap();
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
}
