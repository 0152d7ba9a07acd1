//! The run journal: what lets an interrupted run continue where it stopped, and what tells
//! rubfric's files in the run directory from the user's.
//!
//! ```text
//! DIR/.rubfric/manifest.txt        fingerprint of the inputs, chunk count, state, outputs
//! DIR/.rubfric/lock                held (flock) by the run writing DIR; holds its PID
//! DIR/.rubfric/chunks/000012.txt   one file per finished chunk (exact f64 bits, checksum)
//! DIR/.rubfric/staging/            the new outputs, rendered before any is installed
//! ```
//!
//! Every journal file is written whole or not at all (temporary file then rename), so a
//! run killed at any instant leaves only complete chunk files; `--resume` reads them,
//! computes the rest and writes the final outputs. Each chunk file repeats the fingerprint
//! and its shape, and ends with a checksum of everything above it and an `end` line; a file
//! that does not match (truncated, edited, of other inputs) is ignored and its chunk
//! recomputed. Values are stored as the hexadecimal bits of each `f64`, so a resumed run
//! gives the same `results.csv`, byte for byte, as an uninterrupted one; a point without a
//! result is a line `! REASON` (the reason on one line). A chunk of a model with an
//! uncertainty adds a line `bands` and one line per point: the bits of `mu_low` and
//! `mu_high` (NaN where the central point has no result), or `! REASON` where a perturbed
//! model has none.
//!
//! The manifest lists, as `output PATH` lines, the files of the run directory that rubfric
//! wrote: `--force` replaces exactly those, and nothing else in the directory is touched.
//! It stays after the run (state `complete`) so that `--resume` on a finished directory can
//! tell "nothing left to do" from "a different scenario".

use crate::error::{fail, CliResult, Context};
use crate::output::write_atomic;
use rubfric::scenario::{BandValues, ChunkValues, Plan, PointValues};
use std::path::{Path, PathBuf};

/// Name of the journal folder inside the run directory.
pub const JOURNAL_DIR: &str = ".rubfric";

/// First line of a chunk file.
const CHUNK_FORMAT: &str = "rubfric-chunk v3";

/// Bytes a chunk file takes: its header and checksum, and 17 per value (16 hex digits and a
/// separator). For the estimate of the journal's size before a run.
pub fn chunk_bytes(values: u64) -> u64 {
    const HEADER_AND_CHECKSUM: u64 = 128;
    HEADER_AND_CHECKSUM + 17 * values
}

/// 64-bit FNV-1a (Fowler-Noll-Vo), written out here because it is six lines: a stable
/// fingerprint of the run's inputs across processes and Rust versions (std's hasher
/// promises neither). Not a security measure.
pub fn fnv1a(data: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for part in data {
        for &b in *part {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        // separator, so that ("ab", "c") and ("a", "bc") differ
        h ^= 0xff;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Where a run directory's run stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunState {
    /// Computing: chunks are being journaled (or the run was interrupted).
    Running,
    /// The new outputs are rendered in `staging/` and being moved into place; a crash here
    /// is finished by `--resume` (the chunks are still journaled).
    Installing,
    /// Every output is written.
    Complete,
}

impl RunState {
    fn word(self) -> &'static str {
        match self {
            RunState::Running => "running",
            RunState::Installing => "installing",
            RunState::Complete => "complete",
        }
    }
}

/// State of a run directory's journal.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Manifest {
    /// Fingerprint of the inputs (scenario text, referenced files, rubfric version).
    pub fingerprint: u64,
    /// Number of chunks of the plan.
    pub chunks: usize,
    pub state: RunState,
    /// Scenario path (absolute) or `builtin-example`.
    pub scenario: String,
    /// Files of the run directory that rubfric wrote (paths relative to it, `/`-separated):
    /// while installing, those of the previous run and of the new one.
    pub outputs: Vec<String>,
}

/// First line of a manifest.
const MANIFEST_FORMAT: &str = "rubfric-run v2";

/// The journal of one run directory.
pub struct Journal {
    dir: PathBuf,
}

impl Journal {
    /// The journal of run directory `run_dir` (nothing is created yet).
    pub fn new(run_dir: &Path) -> Self {
        Self {
            dir: run_dir.join(JOURNAL_DIR),
        }
    }

    fn manifest_path(&self) -> PathBuf {
        self.dir.join("manifest.txt")
    }

    fn chunks_dir(&self) -> PathBuf {
        self.dir.join("chunks")
    }

    /// Where the outputs of a run are rendered before they are installed.
    pub fn staging_dir(&self) -> PathBuf {
        self.dir.join("staging")
    }

    /// Reads the manifest, if there is one.
    pub fn manifest(&self) -> CliResult<Option<Manifest>> {
        let path = self.manifest_path();
        if !path.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&path).context(path.display())?;
        let bad = |why: &str| {
            fail(format!(
                "{}: not a rubfric run manifest ({why}); if no run of this rubfric wrote the directory, choose another --out",
                path.display()
            ))
        };
        let mut lines = text.lines();
        match lines.next() {
            Some(MANIFEST_FORMAT) => {}
            Some(first) if first.starts_with("rubfric-run ") => {
                return bad(&format!(
                    "'{first}' is the journal of another rubfric version"
                ))
            }
            _ => return bad(&format!("its first line is not '{MANIFEST_FORMAT}'")),
        }
        let (mut fingerprint, mut chunks, mut state) = (None, None, None);
        let mut m = Manifest {
            fingerprint: 0,
            chunks: 0,
            state: RunState::Running,
            scenario: String::new(),
            outputs: Vec::new(),
        };
        for line in lines {
            let Some((key, value)) = line.split_once(' ') else {
                return bad(&format!("line '{line}'"));
            };
            match key {
                "fingerprint" => fingerprint = u64::from_str_radix(value, 16).ok(),
                "chunks" => chunks = value.parse().ok(),
                "state" => {
                    state = [RunState::Running, RunState::Installing, RunState::Complete]
                        .into_iter()
                        .find(|s| s.word() == value)
                }
                "scenario" => m.scenario = value.to_string(),
                "output" => m.outputs.push(value.to_string()),
                _ => return bad(&format!("line '{line}'")),
            }
        }
        match (fingerprint, chunks, state) {
            (Some(f), Some(c), Some(s)) => {
                (m.fingerprint, m.chunks, m.state) = (f, c, s);
                Ok(Some(m))
            }
            _ => bad("fingerprint, chunks or state missing"),
        }
    }

    /// Writes the manifest (atomically).
    pub fn write_manifest(&self, m: &Manifest) -> CliResult<()> {
        std::fs::create_dir_all(&self.dir).context(self.dir.display())?;
        let mut text = format!(
            "{MANIFEST_FORMAT}\nfingerprint {:016x}\nchunks {}\nstate {}\nscenario {}\n",
            m.fingerprint,
            m.chunks,
            m.state.word(),
            m.scenario
        );
        for output in &m.outputs {
            text.push_str(&format!("output {output}\n"));
        }
        write_atomic(&self.manifest_path(), text.as_bytes())
    }

    /// Takes the run directory's lock, held until the [`RunLock`] is dropped or the process
    /// ends (however it ends: the operating system releases it).
    pub fn lock(&self) -> CliResult<RunLock> {
        std::fs::create_dir_all(&self.dir).context(self.dir.display())?;
        RunLock::take(&self.dir.join("lock"))
    }

    fn chunk_path(&self, index: usize) -> PathBuf {
        self.chunks_dir().join(format!("{index:06}.txt"))
    }

    /// Records a finished chunk (atomically), with the checksum of its text.
    pub fn write_chunk(
        &self,
        fingerprint: u64,
        index: usize,
        values: &ChunkValues,
    ) -> CliResult<()> {
        let width = values.points.first().map_or(0, point_width);
        let mut text = format!(
            "{CHUNK_FORMAT}\nfingerprint {fingerprint:016x}\nchunk {index}\npoints {} width {width}\n",
            values.points.len()
        );
        for p in &values.points {
            if let Some(reason) = &p.status {
                let one_line: Vec<&str> = reason.split_whitespace().collect();
                text.push_str(&format!("! {}\n", one_line.join(" ")));
                continue;
            }
            let mut fields = vec![p.mu, p.area_ratio];
            fields.extend(&p.contributions);
            fields.extend(&p.diagnostics);
            let hex: Vec<String> = fields
                .iter()
                .map(|x| format!("{:016x}", x.to_bits()))
                .collect();
            text.push_str(&hex.join(" "));
            text.push('\n');
        }
        if let Some(bands) = &values.bands {
            text.push_str("bands\n");
            for b in bands {
                match &b.status {
                    Some(reason) => {
                        let one_line: Vec<&str> = reason.split_whitespace().collect();
                        text.push_str(&format!("! {}\n", one_line.join(" ")));
                    }
                    None => text.push_str(&format!(
                        "{:016x} {:016x}\n",
                        b.low.to_bits(),
                        b.high.to_bits()
                    )),
                }
            }
        }
        text.push_str(&format!(
            "checksum {:016x}\nend\n",
            fnv1a(&[text.as_bytes()])
        ));
        std::fs::create_dir_all(self.chunks_dir()).context(self.chunks_dir().display())?;
        write_atomic(&self.chunk_path(index), text.as_bytes())
    }

    /// Every valid recorded chunk of `plan` (by index); invalid files are skipped.
    pub fn read_chunks(&self, plan: &Plan, fingerprint: u64) -> Vec<Option<ChunkValues>> {
        (0..plan.chunks.len())
            .map(|i| self.read_chunk(plan, fingerprint, i))
            .collect()
    }

    fn read_chunk(&self, plan: &Plan, fingerprint: u64, index: usize) -> Option<ChunkValues> {
        let text = std::fs::read_to_string(self.chunk_path(index)).ok()?;
        // the checksum line covers every byte above it
        let (body, tail) = text.rsplit_once("checksum ")?;
        if tail != format!("{:016x}\nend\n", fnv1a(&[body.as_bytes()])) {
            return None;
        }
        let instance = &plan.instances[plan.chunks[index].instance];
        let (nc, nd) = (
            instance.contribution_names.len(),
            instance.diagnostic_names.len(),
        );
        let mut lines = text.lines();
        let expect = [
            CHUNK_FORMAT.to_string(),
            format!("fingerprint {fingerprint:016x}"),
            format!("chunk {index}"),
            format!("points {} width {}", plan.velocities.len(), 2 + nc + nd),
        ];
        for e in &expect {
            if lines.next()? != e {
                return None;
            }
        }
        let mut points = Vec::with_capacity(plan.velocities.len());
        for _ in 0..plan.velocities.len() {
            let line = lines.next()?;
            if let Some(reason) = line.strip_prefix("! ") {
                points.push(PointValues::failed(reason, nc, nd));
                continue;
            }
            let fields: Vec<f64> = line
                .split(' ')
                .map(|h| u64::from_str_radix(h, 16).ok().map(f64::from_bits))
                .collect::<Option<_>>()?;
            if fields.len() != 2 + nc + nd {
                return None;
            }
            points.push(PointValues {
                mu: fields[0],
                area_ratio: fields[1],
                contributions: fields[2..2 + nc].to_vec(),
                diagnostics: fields[2 + nc..].to_vec(),
                status: None,
            });
        }
        let bands = match instance.uncertainty() {
            None => None,
            Some(_) => {
                if lines.next()? != "bands" {
                    return None;
                }
                let mut bands = Vec::with_capacity(points.len());
                for _ in 0..points.len() {
                    let line = lines.next()?;
                    if let Some(reason) = line.strip_prefix("! ") {
                        bands.push(BandValues::missing(reason));
                        continue;
                    }
                    let (low, high) = line.split_once(' ')?;
                    let bits = |h: &str| u64::from_str_radix(h, 16).ok().map(f64::from_bits);
                    bands.push(BandValues {
                        low: bits(low)?,
                        high: bits(high)?,
                        status: None,
                    });
                }
                Some(bands)
            }
        };
        lines
            .next()?
            .starts_with("checksum ")
            .then_some(ChunkValues { points, bands })
    }

    /// Removes the chunk files (after the final outputs are written).
    pub fn remove_chunks(&self) -> CliResult<()> {
        remove_tree(&self.chunks_dir())
    }

    /// Removes the rendered outputs of an unfinished install.
    pub fn remove_staging(&self) -> CliResult<()> {
        remove_tree(&self.staging_dir())
    }
}

fn remove_tree(dir: &Path) -> CliResult<()> {
    match std::fs::remove_dir_all(dir) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => fail(format!("{}: {e}", dir.display())),
    }
}

/// The lock of a run directory: two runs (or two `--resume`) never write one directory.
///
/// An exclusive lock on `DIR/.rubfric/lock` through the standard library's
/// [`std::fs::File::try_lock`] (`flock` on Unix, `LockFileEx` on Windows), which the
/// operating system releases when the process ends, however it ends: a killed run leaves no
/// stale lock, and `--resume` continues it at once. The file holds the PID of the holder,
/// for the message of a refused run (where the platform lets another process read a locked
/// file); it is left in place (removing a locked file would let a third run lock a new file
/// while a second still waits on the old one).
pub struct RunLock {
    /// Kept open: closing it releases the lock.
    _file: std::fs::File,
}

impl RunLock {
    fn take(path: &Path) -> CliResult<RunLock> {
        use std::io::{Read, Seek, Write};
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .context(path.display())?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                return fail(format!(
                    "{}: another rubfric run{} is writing this directory; wait for it to end, or choose another --out",
                    run_dir_of(path).display(),
                    match holder.trim() {
                        "" => String::new(),
                        pid => format!(" (process {pid})"),
                    }
                ));
            }
            Err(std::fs::TryLockError::Error(error)) => {
                return fail(format!("{}: cannot lock: {error}", path.display()));
            }
        }
        file.set_len(0).context(path.display())?;
        file.rewind().context(path.display())?;
        writeln!(file, "{}", std::process::id()).context(path.display())?;
        Ok(RunLock { _file: file })
    }
}

/// The run directory of `DIR/.rubfric/lock`.
fn run_dir_of(lock: &Path) -> &Path {
    lock.parent().and_then(Path::parent).unwrap_or(lock)
}

fn point_width(p: &PointValues) -> usize {
    2 + p.contributions.len() + p.diagnostics.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fingerprint_separates_parts_and_is_stable() {
        assert_ne!(fnv1a(&[b"ab", b"c"]), fnv1a(&[b"a", b"bc"]));
        assert_eq!(fnv1a(&[b"x"]), fnv1a(&[b"x"]));
        // FNV-1a of the empty string is the offset basis (before the separator step).
        assert_eq!(fnv1a(&[]), 0xcbf2_9ce4_8422_2325);
    }

    #[test]
    fn manifest_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let j = Journal::new(dir.path());
        assert_eq!(j.manifest().unwrap(), None);
        let m = Manifest {
            fingerprint: 0xdead_beef,
            chunks: 12,
            state: RunState::Installing,
            scenario: "/a b/c.toml".into(),
            outputs: vec!["results.csv".into(), "plots/mu velocity.svg".into()],
        };
        j.write_manifest(&m).unwrap();
        assert_eq!(j.manifest().unwrap(), Some(m));
        std::fs::write(dir.path().join(".rubfric/manifest.txt"), "garbage").unwrap();
        assert!(j.manifest().is_err());
        // the journal of the previous format is named as such, not misread
        std::fs::write(
            dir.path().join(".rubfric/manifest.txt"),
            "rubfric-run v1\nfingerprint 1\nchunks 1\nstate complete\n",
        )
        .unwrap();
        let e = j.manifest().unwrap_err().to_string();
        assert!(e.contains("another rubfric version"), "{e}");
    }

    #[cfg(unix)]
    #[test]
    fn a_held_lock_refuses_a_second_run_until_released() {
        let dir = tempfile::tempdir().unwrap();
        let j = Journal::new(dir.path());
        let first = j.lock().unwrap();
        let e = j.lock().err().expect("second lock refused").to_string();
        assert!(
            e.contains("another rubfric run")
                && e.contains(&format!("process {}", std::process::id())),
            "{e}"
        );
        drop(first);
        j.lock().unwrap();
    }
}
