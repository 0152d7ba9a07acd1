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
mod summary;

use crate::error::{fail, CliError, CliResult, Context};
use crate::output::write_atomic;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use journal::{chunk_bytes, fnv1a, Journal, Manifest, RunLock, RunState};
use rubfric::friction::Catalog;
use rubfric::io::files::{InputFile, InputFiles};
use rubfric::scenario::{
    parse_scenario, peaks, ChunkValues, ImageFormat, Plan, PlanSize, ResultsTable, RunError,
    Scenario,
};
use rubfric::surface::resolve_surface_with;
use std::io::IsTerminal;
use std::path::{Component, Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;
use summary::{band_counts, bands_json, summary_json, BandCount, Timing};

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

#[cfg(test)]
mod tests;
