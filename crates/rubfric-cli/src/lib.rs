//! The commands of the `rubfric` command line, as a library: the binary (`main.rs`) parses
//! the arguments and calls them, and the Python package (`crates/rubfric-py`) calls
//! [`commands::run::run_directory`], so that `rubfric.run(scenario, out=...)` writes the
//! run directory `rubfric run --out` writes (results, summary, plots, report, journal and
//! manifest) by the same code. The physics is the engine's (`rubfric`); this crate holds
//! the command line's edge: arguments, files, progress, plots and the run directory.

pub mod commands;
pub mod error;
mod output;
