//! DMA tables: master curves as CSV/TSV with a header naming columns and units.
//!
//! ```text
//! # any comment lines first (#, %, //, !)
//! frequency [Hz], E' [MPa], E'' [MPa]
//! 0.01, 8.1, 0.52
//! ...
//! ```
//!
//! * **Columns** (case-insensitive; the unit in `[..]` or `(..)` after the name, or as a
//!   suffix such as `_hz`, `_pa`, `_mpa`): a frequency (`frequency`, `freq`, `f`: needs a
//!   unit, `Hz` or `rad/s`; `omega`/`angular frequency`: rad/s unless stated), and one of
//!   these modulus sets: `E'` and `E''`; `E'` and `tan δ`; `E''` and `tan δ`; `|E*|` and
//!   `tan δ`; or the same with shear moduli `G'`, `G''`, `|G*|` (converted with
//!   `E = 2(1 + ν)G`). Names understood: `E'`/`storage modulus`/`storage_modulus`/`E1`,
//!   `E''`/`E"`/`loss modulus`/`loss_modulus`/`E2`, `tan delta`/`tan_delta`/`tan δ`/`tand`/
//!   `loss factor`, `|E*|`/`E*`/`complex modulus`. Other columns (temperature, strain, ...)
//!   are ignored. Moduli without a unit are in Pa (SI).
//! * **Delimiters**: comma, semicolon, tab or whitespace, detected from the header (in that
//!   order of precedence: tab, semicolon, comma, whitespace). With a semicolon, tab or
//!   whitespace delimiter a decimal comma (`1,5e6`) is accepted.
//! * **Quirks handled**: UTF-8 byte-order mark, comment lines, blank lines anywhere
//!   (trailing ones included), quoted cells (`"E' [MPa]"`, `"1,5"`; a delimiter inside
//!   the quotes belongs to the cell), Windows line ends. The file is read as CSV by the
//!   `csv` crate (`io::delimited`).
//!
//! Rows must have strictly increasing frequencies and positive finite moduli; errors name
//! the line.
//!
//! **Temperature sweeps** ([`parse_temperature_sweep`]) are the same tables with a
//! temperature column ([`temperature_column`]: `temperature`, `temp`, `T`, with the unit
//! required, `[C]`/`[K]` or the suffix `_c`/`_k`) in place of the frequency, e.g.
//! `temperature [C], E' [MPa], E'' [MPa]`: one row per temperature, all at the one frequency
//! the compound file states; rows must have strictly increasing temperatures. A frequency
//! column in such a sweep, and a temperature column in a master curve, are ignored.

use super::delimited::{csv_text, Delimiter, Dialect, Record, SyntaxError, Table};
use super::text::{decode, TextError};
use crate::material::{shear_to_young, ComplexModulus, MasterCurve, MaterialError};
use crate::units::{unit_factor, Kind};
use std::f64::consts::TAU;
use std::marker::PhantomData;
use thiserror::Error;

/// Why a DMA table cannot be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DmaError {
    /// File-level problem (empty, binary, too large).
    #[error(transparent)]
    Text(#[from] TextError),
    /// No header line.
    #[error("no header line naming the columns")]
    NoHeader,
    /// A needed column is missing.
    #[error("line {line}: header has no {what} column (found: {found})")]
    MissingColumn {
        line: usize,
        what: String,
        found: String,
    },
    /// Two columns mean the same thing.
    #[error("line {line}: columns '{first}' and '{second}' are both {what}")]
    DuplicateColumn {
        line: usize,
        what: String,
        first: String,
        second: String,
    },
    /// Young's and shear moduli mixed.
    #[error("line {line}: header mixes Young's (E) and shear (G) moduli")]
    MixedModuli { line: usize },
    /// A frequency column without a unit.
    #[error("line {line}: frequency column '{column}' needs a unit: write '{column} [Hz]' or '{column} [rad/s]'")]
    FrequencyUnit { line: usize, column: String },
    /// A temperature column without a unit.
    #[error("line {line}: temperature column '{column}' needs a unit: write '{column} [C]' or '{column} [K]'")]
    TemperatureUnit { line: usize, column: String },
    /// A unit that is unknown or of the wrong dimension.
    #[error("line {line}: column '{column}': {reason}")]
    BadUnit {
        line: usize,
        column: String,
        reason: String,
    },
    /// A line that cannot be split into fields (an unclosed quote).
    #[error("line {line}: {reason}")]
    Syntax { line: usize, reason: String },
    /// A row with too few fields.
    #[error("line {line}: expected at least {expected} fields, found {found}")]
    FieldCount {
        line: usize,
        expected: usize,
        found: usize,
    },
    /// A cell that is not a number.
    #[error("line {line}: column '{column}': '{text}' is not a number")]
    BadNumber {
        line: usize,
        column: String,
        text: String,
    },
    /// A value that is not acceptable (negative, NaN, unsorted).
    #[error("line {line}: {reason}")]
    BadValue { line: usize, reason: String },
    /// Fewer than two data rows.
    #[error("table has {found} data rows; at least 2 are needed")]
    TooFewRows { found: usize },
    /// The Poisson ratio needed for a shear conversion is invalid.
    #[error("Poisson ratio {0} is invalid for converting shear to Young's moduli")]
    BadPoissonRatio(f64),
}

impl From<SyntaxError> for DmaError {
    fn from(e: SyntaxError) -> Self {
        DmaError::Syntax {
            line: e.line,
            reason: e.reason,
        }
    }
}

/// Young's moduli read from a DMA table, one row per value of the abscissa `A` that orders
/// the table: [`AngularFrequency`] for a master curve ([`DmaTable`], [`parse_dma`]),
/// [`Temperature`] for a sweep at one frequency ([`TemperatureSweepTable`],
/// [`parse_temperature_sweep`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ModulusTable<A> {
    /// The abscissa of each row in SI, strictly increasing: angular frequency ω in rad/s
    /// ([`DmaTable::omega`]) or temperature in K ([`TemperatureSweepTable::temperature`]).
    pub abscissa: Vec<f64>,
    /// Storage moduli E', Pa.
    pub storage: Vec<f64>,
    /// Loss moduli E'', Pa.
    pub loss: Vec<f64>,
    /// 1-based source line of each row.
    pub lines: Vec<usize>,
    /// `true` if the file gave shear moduli (converted with `E = 2(1+ν)G`).
    pub from_shear: bool,
    ordered_by: PhantomData<A>,
}

/// The abscissa of a master curve: angular frequency ω, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngularFrequency {}

/// The abscissa of a sweep at one frequency: temperature, K.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Temperature {}

/// A master curve read from a DMA table, in Young's moduli at angular frequencies.
pub type DmaTable = ModulusTable<AngularFrequency>;

/// A temperature sweep at one frequency read from a table (module documentation, the
/// same columns with a temperature in place of the frequency), in Young's moduli.
pub type TemperatureSweepTable = ModulusTable<Temperature>;

impl DmaTable {
    /// Angular frequencies ω, rad/s.
    pub fn omega(&self) -> &[f64] {
        &self.abscissa
    }

    /// The table as a [`MasterCurve`] (PCHIP in log-log), mapping a bad point back to its
    /// source line.
    pub fn to_master_curve(&self) -> Result<MasterCurve, DmaError> {
        MasterCurve::new(
            self.abscissa.clone(),
            self.storage.clone(),
            self.loss.clone(),
        )
        .map_err(|e| match e {
            MaterialError::BadPoint { index, reason } => DmaError::BadValue {
                line: self.lines.get(index).copied().unwrap_or(0),
                reason,
            },
            other => DmaError::BadValue {
                line: 0,
                reason: other.to_string(),
            },
        })
    }
}

impl TemperatureSweepTable {
    /// Temperatures, K.
    pub fn temperature(&self) -> &[f64] {
        &self.abscissa
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Frequency { angular_default: bool },
    Storage { shear: bool },
    Loss { shear: bool },
    Magnitude { shear: bool },
    TanDelta,
}

/// Splits a header cell into (name, unit).
pub(crate) fn split_unit(cell: &str) -> (String, Option<String>) {
    let cell = cell.trim().trim_matches('"').trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if cell.ends_with(close) {
            if let Some(pos) = cell.rfind(open) {
                let unit = cell[pos + 1..cell.len() - 1].trim().to_string();
                return (cell[..pos].trim().to_string(), Some(unit));
            }
        }
    }
    // snake-case suffixes as written by rubfric itself
    let lower = cell.to_ascii_lowercase();
    for (suffix, unit) in [
        ("_rad_per_s", "rad/s"),
        ("_hz", "Hz"),
        ("_gpa", "GPa"),
        ("_mpa", "MPa"),
        ("_kpa", "kPa"),
        ("_pa", "Pa"),
    ] {
        if lower.ends_with(suffix) && lower.len() > suffix.len() {
            return (
                cell[..cell.len() - suffix.len()].to_string(),
                Some(unit.to_string()),
            );
        }
    }
    (cell.to_string(), None)
}

fn role_of(name: &str) -> Option<Role> {
    let n: String = name
        .to_lowercase()
        .replace(['_', '-'], " ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    let n = n.replace(['’', '′'], "'").replace('″', "''");
    let role = match n.as_str() {
        "frequency" | "freq" | "f" | "frequency hz" => Role::Frequency {
            angular_default: false,
        },
        "omega" | "ω" | "angular frequency" | "w" => Role::Frequency {
            angular_default: true,
        },
        "e'" | "e1" | "storage modulus" | "estorage" | "e storage" | "young's storage modulus" => {
            Role::Storage { shear: false }
        }
        "e''" | "e\"" | "e2" | "loss modulus" | "eloss" | "e loss" | "young's loss modulus" => {
            Role::Loss { shear: false }
        }
        "|e*|" | "e*" | "complex modulus" | "|e|" | "dynamic modulus" => {
            Role::Magnitude { shear: false }
        }
        "g'" | "g1" | "shear storage modulus" | "storage shear modulus" => {
            Role::Storage { shear: true }
        }
        "g''" | "g\"" | "g2" | "shear loss modulus" | "loss shear modulus" => {
            Role::Loss { shear: true }
        }
        "|g*|" | "g*" | "complex shear modulus" | "|g|" => Role::Magnitude { shear: true },
        "tan delta" | "tan δ" | "tanδ" | "tand" | "tan d" | "loss factor" | "loss tangent"
        | "tan(delta)" => Role::TanDelta,
        _ => return None,
    };
    Some(role)
}

/// Comment prefixes and delimiters of DMA tables (see the module documentation).
pub(crate) const DIALECT: Dialect = Dialect {
    comments: &["#", "%", "//", "!"],
    delimiters: &[
        Delimiter::Tab,
        Delimiter::Semicolon,
        Delimiter::Comma,
        Delimiter::Whitespace,
    ],
};

fn parse_cell(cell: &str, delimiter: Delimiter) -> Option<f64> {
    let t = cell.trim().trim_matches('"').trim();
    if t.is_empty() {
        return None;
    }
    delimiter.number_text(t).parse::<f64>().ok()
}

/// The columns of a DMA header that give the frequency and the moduli, and how to read a
/// row through them: shared by [`parse_dma`] and the sweep reader (`io::sweeps`).
#[derive(Debug, Clone)]
pub(crate) struct ModulusColumns {
    /// Header cells as (name, unit).
    pub cells: Vec<(String, Option<String>)>,
    /// `None` where the table is ordered by another column ([`FrequencyColumn::Ignored`]).
    frequency: Option<(usize, Role, f64)>,
    storage: Option<(usize, Role, f64)>,
    loss: Option<(usize, Role, f64)>,
    magnitude: Option<(usize, Role, f64)>,
    tan: Option<(usize, Role, f64)>,
    set: ModulusSet,
    delimiter: Delimiter,
    poisson_ratio: f64,
    /// `true` if the header names shear moduli.
    pub from_shear: bool,
    /// Fields a row needs (one past the last column used).
    pub needed: usize,
}

/// Whether a table needs a frequency column or ignores one (a temperature sweep at the one
/// frequency its compound file states).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FrequencyColumn {
    Required,
    Ignored,
}

#[derive(Debug, Clone, Copy)]
enum ModulusSet {
    StorageLoss,
    StorageTan,
    LossTan,
    MagnitudeTan,
}

/// The header cells of `table` split into (name, unit), refusing a header of numbers.
pub(crate) fn header_cells(table: &Table) -> Result<Vec<(String, Option<String>)>, DmaError> {
    let cells: Vec<(String, Option<String>)> =
        table.header.fields.iter().map(|c| split_unit(c)).collect();
    // If the "header" is all numbers, the file has no header.
    if cells.iter().all(|(n, _)| n.trim().parse::<f64>().is_ok()) {
        return Err(DmaError::NoHeader);
    }
    Ok(cells)
}

/// The names of a header's cells, for an error that lists them.
pub(crate) fn column_names(cells: &[(String, Option<String>)]) -> String {
    let names: Vec<&str> = cells.iter().map(|c| c.0.as_str()).collect();
    names.join(", ")
}

impl ModulusColumns {
    /// The frequency and modulus columns of a header (line `header_line`).
    pub(crate) fn from_header(
        cells: Vec<(String, Option<String>)>,
        header_line: usize,
        delimiter: Delimiter,
        poisson_ratio: f64,
        frequency_column: FrequencyColumn,
    ) -> Result<Self, DmaError> {
        let mut columns: Vec<(usize, Role, f64)> = Vec::new(); // (index, role, SI factor)
        for (index, (name, unit)) in cells.iter().enumerate() {
            let Some(role) = role_of(name) else { continue };
            if frequency_column == FrequencyColumn::Ignored
                && matches!(role, Role::Frequency { .. })
            {
                continue;
            }
            let display = match unit {
                Some(u) => format!("{name} [{u}]"),
                None => name.clone(),
            };
            if let Some((prev, _, _)) = columns.iter().find(|(_, r, _)| same_kind(*r, role)) {
                let first = cells[*prev].0.clone();
                return Err(DmaError::DuplicateColumn {
                    line: header_line,
                    what: describe(role).to_string(),
                    first,
                    second: display,
                });
            }
            let factor = match role {
                Role::TanDelta => match unit.as_deref() {
                    None | Some("") | Some("-") | Some("1") => 1.0,
                    Some(u) => {
                        unit_factor(u, Kind::Dimensionless).map_err(|e| DmaError::BadUnit {
                            line: header_line,
                            column: display.clone(),
                            reason: e.to_string(),
                        })?
                    }
                },
                Role::Frequency { angular_default } => match unit.as_deref() {
                    None if angular_default => 1.0,
                    None => {
                        return Err(DmaError::FrequencyUnit {
                            line: header_line,
                            column: name.clone(),
                        })
                    }
                    Some(u) => {
                        unit_factor(u, Kind::AngularFrequency).map_err(|e| DmaError::BadUnit {
                            line: header_line,
                            column: display.clone(),
                            reason: e.to_string(),
                        })?
                    }
                },
                _ => match unit.as_deref() {
                    None => 1.0,
                    Some(u) => unit_factor(u, Kind::Pressure).map_err(|e| DmaError::BadUnit {
                        line: header_line,
                        column: display.clone(),
                        reason: e.to_string(),
                    })?,
                },
            };
            columns.push((index, role, factor));
        }
        let find = |pred: fn(Role) -> bool| columns.iter().find(|(_, r, _)| pred(*r)).copied();
        let found = column_names(&cells);
        let frequency = find(|r| matches!(r, Role::Frequency { .. }));
        if frequency.is_none() && frequency_column == FrequencyColumn::Required {
            return Err(DmaError::MissingColumn {
                line: header_line,
                what: "frequency".into(),
                found: found.clone(),
            });
        }
        let storage = find(|r| matches!(r, Role::Storage { .. }));
        let loss = find(|r| matches!(r, Role::Loss { .. }));
        let magnitude = find(|r| matches!(r, Role::Magnitude { .. }));
        let tan = find(|r| matches!(r, Role::TanDelta));
        let shear_flags: Vec<bool> = [storage, loss, magnitude]
            .iter()
            .flatten()
            .map(|(_, r, _)| {
                matches!(
                    r,
                    Role::Storage { shear: true }
                        | Role::Loss { shear: true }
                        | Role::Magnitude { shear: true }
                )
            })
            .collect();
        if shear_flags.iter().any(|&s| s) && shear_flags.iter().any(|&s| !s) {
            return Err(DmaError::MixedModuli { line: header_line });
        }
        let from_shear = shear_flags.first().copied().unwrap_or(false);
        let set = match (storage, loss, magnitude, tan) {
            (Some(_), Some(_), _, _) => ModulusSet::StorageLoss,
            (Some(_), None, _, Some(_)) => ModulusSet::StorageTan,
            (None, Some(_), _, Some(_)) => ModulusSet::LossTan,
            (None, None, Some(_), Some(_)) => ModulusSet::MagnitudeTan,
            _ => {
                return Err(DmaError::MissingColumn {
                    line: header_line,
                    what: "modulus (need E' and E'', or one of E', E'', |E*| with tan delta; or the G versions)".into(),
                    found,
                })
            }
        };
        if from_shear && !(poisson_ratio > -1.0 && poisson_ratio <= 0.5) {
            return Err(DmaError::BadPoissonRatio(poisson_ratio));
        }
        let needed = columns.iter().map(|c| c.0).max().unwrap_or(0) + 1;
        Ok(Self {
            cells,
            frequency,
            storage,
            loss,
            magnitude,
            tan,
            set,
            delimiter,
            poisson_ratio,
            from_shear,
            needed,
        })
    }

    /// The angular frequency (rad/s) and Young's modulus (Pa) of a row at `line`, for a
    /// table built with [`FrequencyColumn::Required`].
    pub(crate) fn read_row(
        &self,
        fields: &[String],
        line: usize,
    ) -> Result<(f64, ComplexModulus), DmaError> {
        let modulus = self.read_modulus(fields, line)?;
        let (index, _, factor) = self.frequency.ok_or_else(|| DmaError::MissingColumn {
            line,
            what: "frequency".into(),
            found: column_names(&self.cells),
        })?;
        let omega = self.cell(fields, line, index, factor)?;
        Ok((omega, modulus))
    }

    /// The number in column `index` of a row, times `factor` (to SI).
    fn cell(
        &self,
        fields: &[String],
        line: usize,
        index: usize,
        factor: f64,
    ) -> Result<f64, DmaError> {
        parse_cell(&fields[index], self.delimiter)
            .map(|v| v * factor)
            .ok_or_else(|| DmaError::BadNumber {
                line,
                column: self.cells[index].0.clone(),
                text: fields[index].clone(),
            })
    }

    /// Young's modulus (Pa) of a row at `line`.
    pub(crate) fn read_modulus(
        &self,
        fields: &[String],
        line: usize,
    ) -> Result<ComplexModulus, DmaError> {
        if fields.len() < self.needed {
            return Err(DmaError::FieldCount {
                line,
                expected: self.needed,
                found: fields.len(),
            });
        }
        let value = |col: Option<(usize, Role, f64)>| -> Result<f64, DmaError> {
            let (index, _, factor) = col.expect("column checked in from_header");
            self.cell(fields, line, index, factor)
        };
        let tan_delta = self.tan.map(|col| value(Some(col))).transpose()?;
        if let Some(t) = tan_delta {
            if !(t.is_finite() && t > 0.0) {
                return Err(DmaError::BadValue {
                    line,
                    reason: format!("tan delta {t} must be positive and finite"),
                });
            }
        }
        let t = tan_delta.unwrap_or(f64::NAN);
        let modulus = match self.set {
            ModulusSet::StorageLoss => ComplexModulus::new(value(self.storage)?, value(self.loss)?),
            ModulusSet::StorageTan => ComplexModulus::from_tan_delta(value(self.storage)?, t),
            ModulusSet::LossTan => {
                let e2 = value(self.loss)?;
                ComplexModulus::new(e2 / t, e2)
            }
            ModulusSet::MagnitudeTan => {
                let storage = value(self.magnitude)? / (1.0 + t * t).sqrt();
                ComplexModulus::new(storage, storage * t)
            }
        };
        let modulus = if self.from_shear {
            shear_to_young(modulus, self.poisson_ratio)
        } else {
            modulus
        };
        Ok(modulus)
    }
}

/// Parses the text of a DMA table. `poisson_ratio` converts shear moduli to Young's.
pub fn parse_dma(text: &str, poisson_ratio: f64) -> Result<DmaTable, DmaError> {
    let curve = parse_table(text, poisson_ratio, RowOrder::Frequency)?;
    // Value checks with line numbers (the same rules as MasterCurve::new).
    curve.to_master_curve()?;
    Ok(curve)
}

/// Reads a DMA table from bytes (checks for binary data, empty input and size first).
pub fn read_dma(bytes: &[u8], poisson_ratio: f64) -> Result<DmaTable, DmaError> {
    parse_dma(&decode(bytes)?, poisson_ratio)
}

/// Parses the text of a temperature sweep: a temperature column ([`temperature_column`],
/// required) and the modulus columns of a DMA table; a frequency column, if any, is ignored
/// (the sweep's frequency is stated by the compound file). Temperatures must increase
/// strictly and moduli be positive and finite; errors name the line.
pub fn parse_temperature_sweep(
    text: &str,
    poisson_ratio: f64,
) -> Result<TemperatureSweepTable, DmaError> {
    parse_table(text, poisson_ratio, RowOrder::Temperature)
}

/// Reads a temperature sweep from bytes (checks for binary data, empty input and size
/// first).
pub fn read_temperature_sweep(
    bytes: &[u8],
    poisson_ratio: f64,
) -> Result<TemperatureSweepTable, DmaError> {
    parse_temperature_sweep(&decode(bytes)?, poisson_ratio)
}

/// The column that orders the rows of a table read by [`parse_table`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RowOrder {
    /// A frequency column: a master curve, whose values [`parse_dma`] checks afterwards.
    Frequency,
    /// A temperature column, a frequency column being ignored: a sweep at one frequency,
    /// its moduli and the order of its temperatures checked row by row.
    Temperature,
}

/// The one reader of [`parse_dma`] and [`parse_temperature_sweep`]: the header, then each
/// row's abscissa and Young's modulus, with at least two rows.
fn parse_table<A>(
    text: &str,
    poisson_ratio: f64,
    order: RowOrder,
) -> Result<ModulusTable<A>, DmaError> {
    let table = Table::open(text, DIALECT)?.ok_or(DmaError::NoHeader)?;
    let cells = header_cells(&table)?;
    let delimiter = table.delimiter;
    // a sweep's temperature column: (index, unit, name)
    let (temperature, frequency_column) = match order {
        RowOrder::Frequency => (None, FrequencyColumn::Required),
        RowOrder::Temperature => {
            let (index, unit) =
                temperature_column(&table, &cells)?.ok_or_else(|| DmaError::MissingColumn {
                    line: table.header.line,
                    what: "temperature".into(),
                    found: column_names(&cells),
                })?;
            let name = cells[index].0.clone();
            (Some((index, unit, name)), FrequencyColumn::Ignored)
        }
    };
    let columns = ModulusColumns::from_header(
        cells,
        table.header.line,
        delimiter,
        poisson_ratio,
        frequency_column,
    )?;
    let mut rows = ModulusTable {
        abscissa: vec![],
        storage: vec![],
        loss: vec![],
        lines: vec![],
        from_shear: columns.from_shear,
        ordered_by: PhantomData,
    };
    for row in table {
        let Record { line, fields } = row?;
        let (abscissa, modulus) = match &temperature {
            None => columns.read_row(&fields, line)?,
            Some((index, unit, name)) => {
                let modulus = columns.read_modulus(&fields, line)?;
                let t = read_temperature(&fields, line, (*index, unit), name, delimiter)?;
                check_positive_moduli(&modulus, line)?;
                if let Some(&previous) = rows.abscissa.last() {
                    if t <= previous {
                        let what = if t == previous { "repeats" } else { "is below" };
                        return Err(DmaError::BadValue {
                            line,
                            reason: format!(
                                "temperature {t} K {what} the previous one ({previous} K); sort \
                                 the sweep by increasing temperature"
                            ),
                        });
                    }
                }
                (t, modulus)
            }
        };
        rows.abscissa.push(abscissa);
        rows.storage.push(modulus.storage);
        rows.loss.push(modulus.loss);
        rows.lines.push(line);
    }
    if rows.abscissa.len() < 2 {
        return Err(DmaError::TooFewRows {
            found: rows.abscissa.len(),
        });
    }
    Ok(rows)
}

/// Whether a header name is a temperature, and the unit its snake-case suffix gives.
fn temperature_name(name: &str) -> Option<Option<&'static str>> {
    let n = name.trim().to_lowercase();
    match n.as_str() {
        "temperature" | "temp" | "t" => Some(None),
        "temperature_k" | "temp_k" | "t_k" => Some(Some("K")),
        "temperature_c" | "temp_c" | "t_c" => Some(Some("C")),
        _ => None,
    }
}

/// The temperature column of a header, if any: its index and its unit (from `[..]`, `(..)`
/// or the suffix `_k`/`_c`; a temperature without a unit is an error, not a guess). Shared by
/// the temperature sweep and the isothermal sweeps reader (`io::sweeps`).
pub(crate) fn temperature_column(
    table: &Table,
    cells: &[(String, Option<String>)],
) -> Result<Option<(usize, String)>, DmaError> {
    let header_line = table.header.line;
    let mut temperature: Option<(usize, String)> = None;
    for (index, raw) in table.header.fields.iter().enumerate() {
        let (name, unit) = split_unit(raw);
        let Some(suffix_unit) = temperature_name(&name) else {
            continue;
        };
        if let Some((first, _)) = &temperature {
            return Err(DmaError::DuplicateColumn {
                line: header_line,
                what: "a temperature".into(),
                first: cells[*first].0.clone(),
                second: raw.clone(),
            });
        }
        let unit = match (unit, suffix_unit) {
            (Some(u), _) => u,
            (None, Some(u)) => u.to_string(),
            (None, None) => {
                return Err(DmaError::TemperatureUnit {
                    line: header_line,
                    column: name,
                })
            }
        };
        // the unit must be a temperature's: checked on a sample value
        if crate::units::parse(&format!("300 {unit}"), Kind::Temperature).is_err() {
            return Err(DmaError::BadUnit {
                line: header_line,
                column: raw.clone(),
                reason: format!("'{unit}' is not a temperature unit (C or K)"),
            });
        }
        temperature = Some((index, unit));
    }
    Ok(temperature)
}

/// A row's moduli must be positive and finite (a table of sweeps, unlike a master curve,
/// has no later check that would name the line).
pub(crate) fn check_positive_moduli(modulus: &ComplexModulus, line: usize) -> Result<(), DmaError> {
    for (what, value) in [("storage", modulus.storage), ("loss", modulus.loss)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(DmaError::BadValue {
                line,
                reason: format!("{what} modulus {value} Pa must be positive and finite"),
            });
        }
    }
    Ok(())
}

/// The temperature (K) in column `index` of a row whose column unit is `unit`.
pub(crate) fn read_temperature(
    fields: &[String],
    line: usize,
    (index, unit): (usize, &str),
    column: &str,
    delimiter: Delimiter,
) -> Result<f64, DmaError> {
    let text = fields.get(index).ok_or(DmaError::FieldCount {
        line,
        expected: index + 1,
        found: fields.len(),
    })?;
    let value = parse_cell(text, delimiter).ok_or_else(|| DmaError::BadNumber {
        line,
        column: column.to_string(),
        text: text.clone(),
    })?;
    crate::units::parse(&format!("{value} {unit}"), Kind::Temperature).map_err(|e| {
        DmaError::BadValue {
            line,
            reason: format!("column '{column}': {e}"),
        }
    })
}

fn same_kind(a: Role, b: Role) -> bool {
    std::mem::discriminant(&a) == std::mem::discriminant(&b)
}

fn describe(role: Role) -> &'static str {
    match role {
        Role::Frequency { .. } => "a frequency",
        Role::Storage { .. } => "a storage modulus",
        Role::Loss { .. } => "a loss modulus",
        Role::Magnitude { .. } => "a modulus magnitude",
        Role::TanDelta => "tan delta",
    }
}

/// Writes a master curve as CSV with columns
/// `frequency_hz,storage_modulus_pa,loss_modulus_pa,tan_delta` (interface.md), numbers in
/// the shortest representation that reads back to the same `f64`.
pub fn write_dma(omega: &[f64], moduli: &[ComplexModulus]) -> String {
    let header = [
        "frequency_hz",
        "storage_modulus_pa",
        "loss_modulus_pa",
        "tan_delta",
    ]
    .map(String::from);
    let rows = omega
        .iter()
        .zip(moduli)
        .map(|(w, m)| [w / TAU, m.storage, m.loss, m.tan_delta()].map(|x| format!("{x:e}")));
    csv_text(std::iter::once(header).chain(rows))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::tolerance::{close, ROUND_TRIP};

    #[test]
    fn reads_units_and_converts() {
        let t = parse_dma(
            "frequency [Hz], E' [MPa], E'' [MPa]\n1, 8, 0.5\n10, 9, 0.7\n",
            0.5,
        )
        .unwrap();
        assert!(close(t.omega()[0], TAU, ROUND_TRIP));
        assert!(close(t.storage[1], 9e6, ROUND_TRIP));
        assert!(close(t.loss[0], 5e5, ROUND_TRIP));
        assert_eq!(t.lines, vec![2, 3]);
    }

    #[test]
    fn instrument_quirks() {
        // BOM, comments, semicolons with decimal commas, CRLF, blank trailing lines.
        let text = "\u{feff}# exported by DMA 2000\r\n% sample: tread\r\nFreq (rad/s);G' (kPa);tan delta\r\n1,5;1000;0,25\r\n\r\n15;1200,5;0,3\r\n\r\n\r\n";
        let t = parse_dma(text, 0.5).unwrap();
        assert!(t.from_shear);
        assert!(close(t.omega()[0], 1.5, ROUND_TRIP));
        // E = 2(1 + ν) G = 3 G for ν = 0.5
        assert!(close(t.storage[1], 3.0 * 1.2005e6, ROUND_TRIP));
        assert!(close(t.loss[1], 3.0 * 1.2005e6 * 0.3, ROUND_TRIP));
    }

    #[test]
    fn quoted_cells_keep_their_delimiters() {
        // An ignored column whose quoted name and values hold the delimiter must not shift
        // the columns after it.
        let text = "\"frequency [Hz]\",\"temperature, nominal [C]\",\"E' [MPa]\",E'' [MPa]\n\
                    1,\"20,0\",8,0.5\n10,20,9,0.7\n";
        let t = parse_dma(text, 0.5).unwrap();
        assert!(close(t.omega()[1], 10.0 * TAU, ROUND_TRIP));
        assert!(close(t.storage[0], 8e6, ROUND_TRIP) && close(t.loss[0], 5e5, ROUND_TRIP));
        // Quoted decimal-comma numbers in a semicolon table.
        let t = parse_dma(
            "\"f [Hz]\";\"E' [MPa]\";\"tan delta\"\n\"1,5\";\"8\";\"0,25\"\n3;9;0,5\n",
            0.5,
        )
        .unwrap();
        assert!(close(t.omega()[0], 1.5 * TAU, ROUND_TRIP));
        assert!(close(t.loss[0], 8e6 * 0.25, ROUND_TRIP));
        // In a comma table a quoted "1,000" is not guessed to be 1 or 1000.
        let e = parse_dma("f [Hz],E' [Pa],E'' [Pa]\n1,\"1,000\",5\n2,3,4\n", 0.5)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("line 2: column 'E'': '1,000' is not a number"),
            "{e}"
        );
    }

    #[test]
    fn whitespace_aligned_columns() {
        // Runs of spaces and tabs separate fields; units in brackets stick to the names.
        let text =
            "  freq[Hz]   E'[MPa]   E''[MPa]\n    1        8        0,5\n   10\t 9 \t 0.7  \n";
        let t = parse_dma(text, 0.5).unwrap();
        assert_eq!(t.lines, vec![2, 3]);
        assert!(close(t.loss[0], 5e5, ROUND_TRIP) && close(t.storage[1], 9e6, ROUND_TRIP));
    }

    #[test]
    fn ragged_rows_and_unclosed_quotes_name_their_source_line() {
        let h = "# exported\n\nfrequency [Hz], E' [MPa], E'' [MPa]\n";
        let err = |rows: &str| {
            parse_dma(&format!("{h}{rows}"), 0.5)
                .unwrap_err()
                .to_string()
        };
        // line 7: two comment/blank lines, the header, a row, a blank line and a comment
        let e = err("1, 8, 0.5\n\n% note\n2, 9\n3, 10, 0.8\n");
        assert_eq!(e, "line 7: expected at least 3 fields, found 2");
        let e = err("1, 8, 0.5\n\"2, 9, 0.7\n3, 10, 0.8\n");
        assert!(e.starts_with("line 5: a quoted field is not closed"), "{e}");
        // A longer row is accepted (extra cells ignored), as before.
        assert!(parse_dma(&format!("{h}1, 8, 0.5, x\n2, 9, 0.7\n"), 0.5).is_ok());
    }

    #[test]
    fn magnitude_and_tan_delta() {
        let t = parse_dma("omega\t|E*| [Pa]\ttan_delta\n1\t5\t0.75\n2\t6\t0.75\n", 0.5).unwrap();
        // |E*| = 5, tan δ = 3/4 ⇒ E' = 4, E'' = 3
        assert!(close(t.storage[0], 4.0, ROUND_TRIP) && close(t.loss[0], 3.0, ROUND_TRIP));
    }

    #[test]
    fn round_trip_through_writer() {
        let omega = vec![1e-3, 0.37, 12.5, 4.4e4, 9.9e8];
        let moduli: Vec<_> = omega
            .iter()
            .enumerate()
            .map(|(i, &w): (usize, &f64)| {
                ComplexModulus::new(
                    3e6 * (1.0 + w.ln().abs()) + i as f64,
                    1.234567890123e5 * (i + 1) as f64,
                )
            })
            .collect();
        let t = parse_dma(&write_dma(&omega, &moduli), 0.5).unwrap();
        for i in 0..omega.len() {
            assert!(close(t.omega()[i], omega[i], ROUND_TRIP));
            assert!(close(t.storage[i], moduli[i].storage, ROUND_TRIP));
            assert!(close(t.loss[i], moduli[i].loss, ROUND_TRIP));
        }
    }

    #[test]
    fn bad_input_names_the_line() {
        let err = |text: &str| parse_dma(text, 0.5).unwrap_err().to_string();
        let h = "frequency [Hz], E' [MPa], E'' [MPa]\n";
        assert!(err(&format!("{h}1, 8, 0.5\n2, -9, 0.7\n")).starts_with("line 3: storage modulus"));
        assert!(err(&format!("{h}1, 8, 0.5\n2, NaN, 0.7\n")).starts_with("line 3:"));
        assert!(err(&format!("{h}2, 8, 0.5\n1, 9, 0.7\n")).contains("line 3: frequency 6.28"));
        assert!(err(&format!("{h}1, 8, 0.5\n1, 9, 0.7\n")).contains("repeats"));
        assert!(err(&format!("{h}1, 8, 0.5\n")).contains("at least 2"));
        assert!(err(&format!("{h}1, 8, 0.5\n2, abc, 0.7\n")).contains("line 3: column 'E''"));
        assert!(
            err(&format!("{h}1, 8\n2, 9, 0.7\n")).contains("line 2: expected at least 3 fields")
        );
        assert!(
            err("frequency [Hz], E' [furlongs], E'' [MPa]\n1,1,1\n2,2,2\n")
                .contains("unknown unit")
        );
        assert!(err("frequency [Hz], E' [m/s], E'' [MPa]\n1,1,1\n2,2,2\n")
            .contains("is not a pressure"));
        assert!(err("frequency, E' [MPa], E'' [MPa]\n1,1,1\n2,2,2\n").contains("needs a unit"));
        assert!(err("frequency [Hz], E' [MPa]\n1,1\n2,2\n").contains("no modulus (need"));
        assert!(err("E' [MPa], E'' [MPa]\n1,1\n2,2\n").contains("no frequency column"));
        assert!(err("frequency [Hz], E' [MPa], G'' [MPa]\n1,1,1\n2,2,2\n").contains("mixes"));
        assert!(err("1, 2, 3\n4, 5, 6\n").contains("no header"));
        assert!(matches!(
            read_dma(b"", 0.5),
            Err(DmaError::Text(TextError::Empty))
        ));
        assert!(matches!(
            read_dma(&[0x50, 0x4b, 0x03, 0x04, 0xff, 0x00], 0.5),
            Err(DmaError::Text(_))
        ));
    }

    #[test]
    fn sweeps_read_temperatures_in_either_unit() {
        let t = parse_temperature_sweep(
            "temperature [C], E' [MPa], E'' [MPa], frequency [Hz]\n-20, 800, 300, 1\n20, 9, 0.7, 1\n",
            0.5,
        )
        .unwrap();
        // −20 + 273.15 in binary: one rounding
        assert!(
            close(t.temperature()[0], 253.15, ROUND_TRIP)
                && close(t.temperature()[1], 293.15, ROUND_TRIP)
        );
        assert!(close(t.storage[0], 8e8, ROUND_TRIP) && close(t.loss[1], 7e5, ROUND_TRIP));
        assert_eq!(t.lines, vec![2, 3]);
        // kelvin, semicolons with decimal commas, shear moduli with tan delta
        let t = parse_temperature_sweep(
            "T [K];G' [MPa];tan delta\n253,15;100;0,5\n293,15;3;0,1\n",
            0.5,
        )
        .unwrap();
        assert!(t.from_shear);
        assert!(close(t.temperature()[0], 253.15, ROUND_TRIP));
        assert!(close(t.loss[1], 3.0 * 3e6 * 0.1, ROUND_TRIP));
    }

    #[test]
    fn bad_sweeps_name_the_line() {
        let err = |text: &str| parse_temperature_sweep(text, 0.5).unwrap_err().to_string();
        let h = "temperature [C], E' [MPa], E'' [MPa]\n";
        let e = err(&format!("{h}0, 80, 30\n20, 9, 0.7\n10, 20, 5\n"));
        assert!(
            e.starts_with("line 4: temperature 283.15 K is below") && e.contains("sort"),
            "{e}"
        );
        let e = err(&format!("{h}0, 80, 30\n0, 9, 0.7\n"));
        assert!(e.starts_with("line 3:") && e.contains("repeats"), "{e}");
        let e = err(&format!("{h}0, 80, 30\n20, -9, 0.7\n"));
        assert!(e.starts_with("line 3: storage modulus"), "{e}");
        let e = err(&format!("{h}0, 80, 30\nwarm, 9, 0.7\n"));
        assert!(e.starts_with("line 3: column 'temperature'"), "{e}");
        let e = err("temperature, E' [MPa], E'' [MPa]\n0,1,1\n20,2,2\n");
        assert!(e.contains("line 1") && e.contains("needs a unit"), "{e}");
        let e = err("temperature [MPa], E' [MPa], E'' [MPa]\n0,1,1\n20,2,2\n");
        assert!(e.contains("not a temperature unit"), "{e}");
        // a master curve is not a sweep, and the other way round
        let e = err("frequency [Hz], E' [MPa], E'' [MPa]\n1,1,1\n2,2,2\n");
        assert!(e.contains("no temperature column"), "{e}");
        let e = parse_dma(&format!("{h}0, 80, 30\n20, 9, 0.7\n"), 0.5).unwrap_err();
        assert!(e.to_string().contains("no frequency column"), "{e}");
    }
}
