//! `rubfric`: rubber friction on rough surfaces, from the command line.
//!
//! Subcommands live in the library's `commands/` (`lib.rs`), one module per group; each returns a [`CliResult`] and
//! never prints errors itself: `main` prints one line to stderr and exits non-zero.

use clap::{Parser, Subcommand};
use rubfric_cli::commands;
use rubfric_cli::commands::run::Completion;
use rubfric_cli::error::CliResult;
use std::ffi::OsString;
use std::process::ExitCode;

/// Rubber friction on rough, hard surfaces: compounds, surfaces, contact and friction.
#[derive(Debug, Parser)]
#[command(name = "rubfric", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Viscoelastic compounds: built-in list, master curves, shift factors.
    #[command(subcommand)]
    Material(commands::material::MaterialCommand),
    /// Contact mechanics: Hertz, JKR, DMT, Maugis-Dugdale, Westergaard, Persson.
    #[command(subcommand)]
    Contact(commands::contact::ContactCommand),
    /// Surfaces: statistics, power spectra, self-affine and Klüppel fits, HDC, synthesis.
    #[command(subcommand)]
    Surface(commands::surface::SurfaceCommand),
    /// The main job: run a scenario (or the embedded example) and write results.csv,
    /// summary.json, plots and an HTML report into the run directory.
    Run(commands::run::RunArgs),
    /// Friction coefficient and its contributions along a velocity sweep (one model).
    Friction(Box<commands::friction::FrictionArgs>),
    /// Calibrate named options of a model to measured friction (Levenberg-Marquardt), with
    /// standard errors, correlations and the fitted options as a [models.NAME] table.
    Fit(Box<commands::fit::FitArgs>),
}

fn run(cli: Cli) -> CliResult<Completion> {
    let done = |r: CliResult<()>| r.map(|()| Completion::Complete);
    match cli.command {
        Command::Material(c) => done(commands::material::run(c)),
        Command::Contact(c) => done(commands::contact::run(c)),
        Command::Surface(c) => done(commands::surface::run(c)),
        Command::Run(args) => commands::run::run(args),
        Command::Friction(args) => commands::friction::run(*args),
        Command::Fit(args) => done(commands::fit::run(*args)),
    }
}

/// Exit status of a run whose outputs are written but some of whose points have no
/// result (they carry a status); 1 is an error, where nothing was computed.
const EXIT_PARTIAL: u8 = 3;

/// Restores the default action of SIGPIPE, so that `rubfric ... | head` ends quietly when the
/// reader closes the pipe instead of panicking in `println!` (Rust ignores SIGPIPE by
/// default). The conventional fix for command-line tools on Unix.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called once at start-up, before any other thread exists; installs the
    // default disposition, which touches no Rust state.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Gives a value that starts with a minus sign and a digit (`-1`, `-1e-300`, `-.5`,
/// `"-2 mm/s"`) to the long option before it, as `--q1=-1e-300`, so that the option's own
/// check answers ("must be positive", naming the option) instead of the argument parser
/// ("unexpected argument '-1'"). No option of rubfric starts with a digit, so nothing else
/// changes meaning; after `--` nothing is rewritten.
fn join_negative_values(args: impl IntoIterator<Item = OsString>) -> Vec<OsString> {
    let mut out: Vec<OsString> = Vec::new();
    let mut options_ended = false;
    for arg in args {
        let text = arg.to_str().unwrap_or_default();
        let negative_number = text.len() > 1
            && text.starts_with('-')
            && text[1..].starts_with(|c: char| c.is_ascii_digit() || c == '.');
        let after_long_option = out.last().and_then(|a| a.to_str()).filter(|previous| {
            previous.starts_with("--") && previous.len() > 2 && !previous.contains('=')
        });
        match after_long_option {
            Some(option) if negative_number && !options_ended => {
                let joined = format!("{option}={text}");
                if let Some(last) = out.last_mut() {
                    *last = joined.into();
                }
            }
            _ => {
                options_ended |= text == "--";
                out.push(arg);
            }
        }
    }
    out
}

fn main() -> ExitCode {
    restore_sigpipe();
    let cli = Cli::parse_from(join_negative_values(std::env::args_os()));
    match run(cli) {
        Ok(Completion::Complete) => ExitCode::SUCCESS,
        Ok(Completion::Partial(n)) => {
            eprintln!("rubfric: partial: {n} points have no result (see the status column)");
            ExitCode::from(EXIT_PARTIAL)
        }
        Err(e) => {
            eprintln!("rubfric: error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::join_negative_values;
    use std::ffi::OsString;

    fn joined(args: &[&str]) -> Vec<String> {
        join_negative_values(args.iter().map(OsString::from))
            .into_iter()
            .map(|a| a.into_string().unwrap())
            .collect()
    }

    #[test]
    fn a_negative_number_goes_to_the_option_before_it() {
        assert_eq!(
            joined(&[
                "rubfric",
                "friction",
                "--q1",
                "-1e-300",
                "--velocity",
                "-2 mm/s"
            ]),
            ["rubfric", "friction", "--q1=-1e-300", "--velocity=-2 mm/s"]
        );
        assert_eq!(joined(&["r", "--gamma", "-.5"]), ["r", "--gamma=-.5"]);
        // an option, a value given with '=', a short option and anything after `--` stay
        for unchanged in [
            &["r", "--velocity", "--json"][..],
            &["r", "--gamma=0.3", "-1"],
            &["r", "-t", "-5 C"],
            &["r", "--", "--x", "-1"],
            &["r", "--x", "-"],
        ] {
            assert_eq!(joined(unchanged), unchanged);
        }
    }
}
