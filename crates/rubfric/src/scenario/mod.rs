//! Scenarios: what `rubfric run` computes.
//!
//! A scenario names a compound, a surface, a grid of operating conditions, the friction
//! models with their options and an optional sweep over model parameters. The runner
//! evaluates every model at every combination and writes one table, a summary, plots and a
//! report.
//!
//! # Scenario TOML
//!
//! ```toml
//! title = "SBR tread on sharp asphalt"     # optional
//! compound = "builtin:sbr_tread"           # or a compound TOML file (relative to this file)
//!
//! surface = "road.csv"                     # builtin:NAME | PSD CSV | surface TOML | topography
//! # or an inline table (see `surface::input`):
//! # [surface]
//! # kluppel = { fractal_dimension = 2.14, xi_perp = "0.81 mm", xi_par = "3.87 mm" }
//! # self_affine = { hurst = 0.86, rms_height = "0.57 mm", q0 = "1.6e3 1/m", q1 = "1e6 1/m" }
//!
//! [conditions]
//! velocities = "1e-6 m/s:10 m/s:71"        # FROM:TO:N, N log-spaced points; or a list
//! temperatures = ["0 C", "20 C", "40 C"]   # a unit is required (C or K)
//! pressures = ["0.3 MPa"]                  # bare numbers are Pa
//! standstill_times = ["1 s", "100 s"]      # optional, for models of static friction
//!
//! [models.persson]                         # one table per model (an empty table: defaults)
//! q1 = "1e6 1/m"                           # options are checked against the model's list
//! [models.kluppel-heinrich]                # without any [models.*], every model of the build
//!
//! [sweep]                                  # optional: the cartesian product is run for
//! q1 = ["1e5 1/m", "1e6 1/m", "1e7 1/m"]   # every model that has the option
//!
//! [uncertainty.persson]                    # optional: the band of mu it implies is drawn
//! from = "fitted.toml"                     # a `rubfric fit --out` file's standard errors and
//!                                          # correlation (the values must be [models.persson]'s)
//! # or standard errors of options given in [models.NAME] (units of the option, or "10 %"):
//! # q1 = { standard_error = "2e4 1/m" }
//! # correlation = [[1, 0.3], [0.3, 1]]     # optional, rows in the order of the options above
//! # or ranges (the envelope over the corners):
//! # q1 = ["1e5 1/m", "3e5 1/m"]            # or q1 = { plus_minus = "20 %" }
//!
//! [output]                                 # optional
//! directory = "rubfric-out"                # relative to this file; --out overrides
//! plots = ["mu_velocity", "area_ratio", "comparison", "map"]   # default; also "map_pressure"
//! formats = ["svg", "png"]                 # default: both
//! report = true                            # index.html (default: true)
//! ```
//!
//! See [`band`] for the rules of the bands. Every key is checked: an unknown key, a wrong
//! type, a value with the wrong unit, a bare
//! temperature, an empty list or range, an unknown model or option and a missing file are
//! errors naming the key and its line (the caller adds the file).
//!
//! # Use
//!
//! [`parse_scenario`] (or [`load_scenario`]) validates the file against a
//! [`Catalog`](crate::friction::Catalog); [`Scenario::load_compound`] and [`resolve_surface`](crate::surface::resolve_surface) read the
//! inputs; [`plan::Plan::new`] prepares the models; [`plan::Plan::run`] computes the chunks
//! on the current rayon pool; [`results::ResultsTable`] lays them out.

pub mod band;
pub mod file;
pub mod plan;
pub mod results;

pub use band::{BandRule, Spread, UncertainOption, Uncertainty};
pub use file::{
    load_scenario, parse_scenario, velocity_range, ConditionGrid, ImageFormat, ModelChoice,
    OutputSpec, PlotKind, Scenario, ScenarioError, SweepAxis,
};
pub use plan::{
    BandValues, Chunk, ChunkValues, Instance, Plan, PlanError, PlanSize, PointValues, RunError,
    POINTS_PER_SWEEP,
};
pub use results::{peaks, Peak, ResultsTable};
