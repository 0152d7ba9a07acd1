//! Reading and writing users' files.
//!
//! * [`dma`]: DMA tables (CSV/TSV master curves) with units in the header.
//! * [`compound`]: compound TOML files.
//! * [`calibrated`]: the files of `rubfric material build` and `rubfric fit` (a built
//!   compound's TOML and tables, the fitted `[models.NAME]` table), as text.
//! * [`sweeps`]: isothermal DMA frequency sweeps at several temperatures (the input of
//!   master-curve construction, [`crate::fit`]).
//! * [`friction_data`]: measured friction coefficients `μ(v, T[, p][, t_s])` (the input of
//!   `rubfric fit`, [`crate::fit::model_fit`]).
//! * [`psd`]: PSD tables (`q_rad_per_m,psd_m4` or `psd_m3`) in either convention, and
//!   their isotropic 2-D spectrum for the models.
//! * [`topography`]: instrument height maps and profiles (plain text, XYZ, profiles,
//!   Gwyddion text export, ISO 25178-72 X3P, Digital Surf SUR, Wyko OPD, Zygo MetroPro,
//!   Sensofar PLU, Bruker Dektak CSV, Nanoscope DI), recognised by content, and writers
//!   for plain text and X3P.
//! * [`files`]: the input files of one computation, each read once and recorded (the run's
//!   resume fingerprint is computed from them).
//! * [`text`]: shared helpers for text input (size limits, encodings, TOML spans).
//! * `delimited` (crate-internal): the CSV layer (`csv` crate) under the DMA, PSD and
//!   shift-factor table readers, and [`csv_text`], the writer of every CSV table.
//!
//! Readers take the file's text (or bytes) and return errors that name the line or key; the
//! path is added by the caller (the CLI), which knows it. Nothing here prints. (The
//! topography readers, which also read sidecar files from disk, name the file themselves.)

pub mod calibrated;
pub mod compound;
mod delimited;
pub use delimited::csv_text;
pub mod dma;
pub mod files;
pub mod friction_data;
#[cfg(test)]
mod properties;
pub mod psd;
pub mod sweeps;
pub mod text;
pub mod topography;
