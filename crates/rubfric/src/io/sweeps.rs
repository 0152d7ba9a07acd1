//! Isothermal DMA frequency sweeps: one table, one row per (temperature, frequency).
//!
//! ```text
//! temperature_k,frequency_hz,storage_modulus_pa,loss_modulus_pa
//! 253.15,0.1,1.2e9,3.1e8
//! ...
//! ```
//!
//! * **Columns**: a temperature (`temperature`, `temp`, `T`; the unit `C` or `K` is
//!   required, in brackets `T [C]` or as the suffix `_k`/`_c`: a bare temperature is not
//!   guessed), and the frequency and modulus columns of a DMA table, with the same names,
//!   units, delimiters and quirks ([`super::dma`]): `E'` and `E''`, or `E'` with `tan δ`, and
//!   so on, `frequency [Hz]`, `E' [MPa]`. Other columns are ignored.
//! * **Sweeps**: rows with the same temperature value form one isothermal sweep (write the
//!   set temperature, not a drifting measured one); rows may come in any order, a sweep's
//!   frequencies are sorted and must not repeat. Each sweep needs at least 2 frequencies,
//!   the table at least 2 temperatures.
//!
//! Errors name the line (and the column).

use super::delimited::{Record, Table};
use super::dma::{
    check_positive_moduli, column_names, header_cells, read_temperature, temperature_column,
    DmaError, FrequencyColumn, ModulusColumns, DIALECT,
};
use super::text::{decode, TextError};
use crate::fit::IsothermalSweep;
use thiserror::Error;

/// Why a sweep table cannot be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SweepError {
    /// A problem of the DMA columns (frequency, moduli) or of the file.
    #[error(transparent)]
    Dma(#[from] DmaError),
    /// No temperature column.
    #[error("line {line}: header has no temperature column (found: {found}); add e.g. 'temperature [C]'")]
    MissingTemperature { line: usize, found: String },
    /// A row's value is unusable.
    #[error("line {line}: {reason}")]
    BadValue { line: usize, reason: String },
    /// Too few temperatures.
    #[error("{found} temperature(s) in the table; a master curve needs isothermal sweeps at 2 or more temperatures")]
    TooFewTemperatures { found: usize },
}

/// The sweeps of a table, in increasing temperature, with the source lines of their rows.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepTable {
    /// One sweep per temperature.
    pub sweeps: Vec<IsothermalSweep>,
    /// The 1-based source lines of each sweep's rows, in the sweep's frequency order.
    pub lines: Vec<Vec<usize>>,
    /// `true` if the file gave shear moduli (converted with `E = 2(1+ν)G`).
    pub from_shear: bool,
}

/// One row of a sweep: ω (rad/s), E' and E'' (Pa), source line.
type Row = (f64, f64, f64, usize);

/// Parses a sweep table. `poisson_ratio` converts shear moduli to Young's.
pub fn parse_sweeps(text: &str, poisson_ratio: f64) -> Result<SweepTable, SweepError> {
    let table = Table::open(text, DIALECT)
        .map_err(DmaError::from)?
        .ok_or(DmaError::NoHeader)?;
    let header_line = table.header.line;
    let delimiter = table.delimiter;
    let cells = header_cells(&table)?;
    let found = column_names(&cells);
    let (t_index, t_unit) =
        temperature_column(&table, &cells)?.ok_or(SweepError::MissingTemperature {
            line: header_line,
            found,
        })?;
    let t_column = cells[t_index].0.clone();
    let columns = ModulusColumns::from_header(
        cells,
        header_line,
        delimiter,
        poisson_ratio,
        FrequencyColumn::Required,
    )?;
    let from_shear = columns.from_shear;

    // (temperature, rows), in order of first appearance
    let mut groups: Vec<(f64, Vec<Row>)> = Vec::new();
    for row in table {
        let Record { line, fields } = row.map_err(DmaError::from)?;
        let kelvin = read_temperature(&fields, line, (t_index, &t_unit), &t_column, delimiter)?;
        let (omega, modulus) = columns.read_row(&fields, line)?;
        let bad = |reason: String| Err(SweepError::BadValue { line, reason });
        if !(omega > 0.0 && omega.is_finite()) {
            return bad(format!(
                "frequency {omega} rad/s must be positive and finite"
            ));
        }
        check_positive_moduli(&modulus, line)?;
        let point = (omega, modulus.storage, modulus.loss, line);
        match groups.iter_mut().find(|(t, _)| *t == kelvin) {
            Some((_, rows)) => rows.push(point),
            None => groups.push((kelvin, vec![point])),
        }
    }
    if groups.len() < 2 {
        return Err(SweepError::TooFewTemperatures {
            found: groups.len(),
        });
    }
    groups.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut table = SweepTable {
        sweeps: Vec::with_capacity(groups.len()),
        lines: Vec::with_capacity(groups.len()),
        from_shear,
    };
    for (kelvin, mut rows) in groups {
        if rows.len() < 2 {
            return Err(SweepError::BadValue {
                line: rows[0].3,
                reason: format!(
                    "the sweep at {kelvin} K has this one row; a sweep needs at least 2 frequencies"
                ),
            });
        }
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in rows.windows(2) {
            if w[0].0 == w[1].0 {
                return Err(SweepError::BadValue {
                    line: w[1].3,
                    reason: format!(
                        "frequency {} rad/s at {kelvin} K repeats line {}",
                        w[1].0, w[0].3
                    ),
                });
            }
        }
        let sweep = IsothermalSweep::new(
            kelvin,
            rows.iter().map(|r| r.0).collect(),
            rows.iter().map(|r| r.1).collect(),
            rows.iter().map(|r| r.2).collect(),
        )
        .map_err(|e| SweepError::BadValue {
            line: rows[0].3,
            reason: e.to_string(),
        })?;
        table.sweeps.push(sweep);
        table.lines.push(rows.iter().map(|r| r.3).collect());
    }
    Ok(table)
}

/// Reads a sweep table from bytes (checks for binary data, empty input and size first).
pub fn read_sweeps(bytes: &[u8], poisson_ratio: f64) -> Result<SweepTable, SweepError> {
    let text = decode(bytes).map_err(|e: TextError| SweepError::Dma(DmaError::Text(e)))?;
    parse_sweeps(&text, poisson_ratio)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::tolerance::{close, ROUND_TRIP};
    use std::f64::consts::TAU;

    #[test]
    fn canonical_columns_group_into_sweeps() {
        let text = "temperature_k,frequency_hz,storage_modulus_pa,loss_modulus_pa\n\
                    293.15,10,2e6,3e5\n273.15,1,5e6,1e6\n293.15,1,1e6,2e5\n273.15,10,8e6,2e6\n";
        let t = parse_sweeps(text, 0.5).unwrap();
        assert_eq!(t.sweeps.len(), 2);
        assert_eq!(t.sweeps[0].temperature(), 273.15);
        assert_eq!(t.lines, vec![vec![3, 5], vec![4, 2]]);
        assert!(close(t.sweeps[1].frequencies()[0], TAU, ROUND_TRIP));
        assert_eq!(t.sweeps[1].storage(), &[1e6, 2e6]);
    }

    #[test]
    fn other_units_and_tan_delta() {
        let text = "T [C]; f [Hz]; E' [MPa]; tan delta\n0; 1; 5; 0,2\n0; 10; 8; 0,25\n20; 1; 1; 0,2\n20; 10; 2; 0,15\n";
        let t = parse_sweeps(text, 0.5).unwrap();
        assert!(close(t.sweeps[0].temperature(), 273.15, ROUND_TRIP));
        assert!(close(t.sweeps[0].storage()[1], 8e6, ROUND_TRIP));
        assert!(close(t.sweeps[0].loss()[1], 8e6 * 0.25, ROUND_TRIP));
    }

    #[test]
    fn bad_input_names_the_line_or_column() {
        let err = |text: &str| parse_sweeps(text, 0.5).unwrap_err().to_string();
        let h = "temperature [C],frequency [Hz],E' [Pa],E'' [Pa]\n";
        assert!(err("frequency [Hz],E' [Pa],E'' [Pa]\n1,2,3\n")
            .starts_with("line 1: header has no temperature column"));
        assert!(
            err("temperature,frequency [Hz],E' [Pa],E'' [Pa]\n1,2,3,4\n")
                .contains("'temperature' needs a unit")
        );
        assert!(err("temperature [C],frequency [Hz],E' [Pa]\n1,2,3\n").contains("no modulus"));
        assert!(
            err(&format!("{h}0,1,5,1\n0,10,6,2\n")).starts_with("1 temperature(s) in the table")
        );
        assert_eq!(
            err(&format!("{h}0,1,5,1\n0,10,-6,2\n20,1,3,1\n20,10,4,1\n")),
            "line 3: storage modulus -6 Pa must be positive and finite"
        );
        assert!(err(&format!("{h}0,1,5,1\n0,10,6,0\n20,1,3,1\n20,10,4,1\n"))
            .starts_with("line 3: loss modulus 0 Pa"));
        assert!(err(&format!("{h}0,1,5,1\n0,1,6,2\n20,1,3,1\n20,10,4,1\n"))
            .starts_with("line 3: frequency 6.28"));
        assert!(err(&format!("{h}0,1,5,1\n20,1,3,1\n20,10,4,1\n"))
            .starts_with("line 2: the sweep at 273.15 K has this one row"));
        assert!(err(&format!("{h}x,1,5,1\n")).starts_with("line 2: column 'temperature'"));
        assert!(err(&format!("{h}-300,1,5,1\n")).starts_with("line 2: column"));
        assert!(
            err("temperature [m],frequency [Hz],E' [Pa],E'' [Pa]\n1,2,3,4\n")
                .starts_with("line 1: column 'temperature [m]'")
        );
    }
}
