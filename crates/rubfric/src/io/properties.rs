//! Property tests of the table readers and writers.
//!
//! * A valid table written by rubfric (`write_psd_csv`, `write_dma`, `csv_text`) reads back
//!   to the numbers it was written from.
//! * A valid table as a person or an instrument writes it (any accepted delimiter, decimal
//!   commas, padding, quotes, comment and blank lines, CRLF, a byte-order mark) reads back
//!   to the same numbers, each row naming the line the generator put it on.
//! * Arbitrary text gives a table or an error, never a panic, and an error names a line of
//!   the text.

use super::delimited::{csv_text, Delimiter, Dialect, Table};
use super::dma::{parse_dma, write_dma};
use super::psd::{parse_psd_csv, write_psd_csv};
use crate::material::ComplexModulus;
use crate::numerics::tolerance::{close, ROUND_TRIP};
use crate::surface::psd::{Convention, PsdKind};
use proptest::prelude::*;

/// A positive number anywhere from 1e-30 to 1e12, with a random mantissa.
fn positive() -> impl Strategy<Value = f64> {
    (-30i32..12, 1.0f64..10.0).prop_map(|(e, m)| m * 10f64.powi(e))
}

/// Strictly increasing positive values (a start and ratios above 1), `rows` of them.
fn increasing(rows: std::ops::Range<usize>) -> impl Strategy<Value = Vec<f64>> {
    (positive(), prop::collection::vec(1.001f64..10.0, rows)).prop_map(|(start, ratios)| {
        ratios
            .iter()
            .scan(start, |x, r| {
                let v = *x;
                *x *= r;
                Some(v)
            })
            .collect()
    })
}

/// Rows of `(ω, E', E'')` with strictly increasing ω and positive moduli.
fn dma_rows() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    increasing(2..30).prop_flat_map(|omega| {
        let n = omega.len();
        (
            Just(omega),
            prop::collection::vec(positive(), n),
            prop::collection::vec(positive(), n),
        )
            .prop_map(|(w, s, l)| {
                w.into_iter()
                    .zip(s)
                    .zip(l)
                    .map(|((w, s), l)| (w, s, l))
                    .collect()
            })
    })
}

/// How a generated DMA file is laid out.
#[derive(Debug, Clone)]
struct Layout {
    delimiter: Delimiter,
    decimal_comma: bool,
    crlf: bool,
    bom: bool,
    /// Per field: spaces before and after, and whether it is quoted.
    padding: Vec<(usize, usize, bool)>,
    /// Lines (comments or blank) before each row and after the last, as text.
    extra: Vec<Vec<String>>,
}

fn comment_or_blank(prefixes: &'static [&'static str]) -> impl Strategy<Value = String> {
    prop_oneof![
        Just(String::new()),
        Just("  \t ".to_string()),
        (
            prop::sample::select(prefixes),
            " {0,2}",
            "[a-z0-9 ,;\"'\t]{0,12}"
        )
            .prop_map(|(p, lead, body)| format!("{lead}{p}{body}")),
    ]
}

fn layout(fields: usize, rows: usize) -> impl Strategy<Value = Layout> {
    (
        prop::sample::select(vec![
            Delimiter::Comma,
            Delimiter::Semicolon,
            Delimiter::Tab,
            Delimiter::Whitespace,
        ]),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
        prop::collection::vec((0usize..3, 0usize..3, any::<bool>()), fields),
        prop::collection::vec(
            prop::collection::vec(comment_or_blank(&["#", "%", "//", "!"]), 0..3),
            rows + 2,
        ),
    )
        .prop_map(
            |(delimiter, decimal_comma, crlf, bom, padding, extra)| Layout {
                decimal_comma: decimal_comma && delimiter.allows_decimal_comma(),
                delimiter,
                crlf,
                bom,
                padding,
                extra,
            },
        )
}

impl Layout {
    /// The text of `header` and `rows` in this layout, and the line of each row.
    fn write(&self, header: &[&str], rows: &[Vec<f64>]) -> (String, Vec<usize>) {
        let separator = match self.delimiter {
            Delimiter::Comma => ",",
            Delimiter::Semicolon => ";",
            Delimiter::Tab => "\t",
            Delimiter::Whitespace => " ",
        };
        let line_of = |cells: Vec<String>| -> String {
            cells
                .iter()
                .zip(&self.padding)
                .map(|(cell, &(before, after, quoted))| {
                    let cell = if quoted {
                        format!("\"{cell}\"")
                    } else {
                        cell.clone()
                    };
                    format!("{}{cell}{}", " ".repeat(before), " ".repeat(after))
                })
                .collect::<Vec<_>>()
                .join(separator)
        };
        let number = |x: f64| {
            let t = format!("{x:e}");
            if self.decimal_comma {
                t.replace('.', ",")
            } else {
                t
            }
        };
        let mut lines: Vec<String> = self.extra[0].clone();
        lines.push(line_of(header.iter().map(|h| h.to_string()).collect()));
        let mut at = Vec::new();
        for (row, extra) in rows.iter().zip(&self.extra[1..]) {
            lines.extend(extra.iter().cloned());
            lines.push(line_of(row.iter().map(|&x| number(x)).collect()));
            at.push(lines.len());
        }
        lines.extend(self.extra[rows.len() + 1].iter().cloned());
        let end = if self.crlf { "\r\n" } else { "\n" };
        let bom = if self.bom { "\u{feff}" } else { "" };
        (format!("{bom}{}{end}", lines.join(end)), at)
    }
}

/// The number in an error message `line N: ...`, if it starts so.
fn line_named(message: &str) -> Option<usize> {
    message
        .strip_prefix("line ")?
        .split(':')
        .next()?
        .parse()
        .ok()
}

/// Text made of the characters tables are made of, with some of anything.
fn garbage() -> impl Strategy<Value = String> {
    prop_oneof![
        "[0-9eE.,;\t \"#%!/+\\-\r\nqa-z_\\[\\]']{0,200}",
        "(q_rad_per_m,psd_m[34]|frequency \\[Hz\\], E' \\[MPa\\], E'' \\[MPa\\])\n[0-9eE.,;\t \"#+\\-\r\n]{0,200}",
        any::<String>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn psd_tables_written_read_back_bit_for_bit(
        q in increasing(2..40),
        c in prop::collection::vec(positive(), 40),
        counts in prop::option::of(prop::collection::vec(0usize..100_000, 40)),
        one_d in any::<bool>(),
    ) {
        let n = q.len();
        let kind = if one_d { PsdKind::OneD } else { PsdKind::Isotropic2d };
        let counts = counts.map(|k| k[..n].to_vec());
        let text = write_psd_csv(kind, &q, &c[..n], counts.as_deref(), Convention::Persson);
        let table = parse_psd_csv(&text, Convention::Persson).unwrap();
        prop_assert_eq!(table.kind, kind);
        prop_assert_eq!(&table.q, &q);
        prop_assert_eq!(&table.c[..], &c[..n]);
        prop_assert_eq!(table.counts, counts);
    }

    #[test]
    fn dma_tables_written_read_back(rows in dma_rows()) {
        let omega: Vec<f64> = rows.iter().map(|r| r.0).collect();
        let moduli: Vec<ComplexModulus> = rows
            .iter()
            .map(|&(_, storage, loss)| ComplexModulus { storage, loss })
            .collect();
        let table = parse_dma(&write_dma(&omega, &moduli), 0.5).unwrap();
        // Moduli in Pa are read bit for bit; ω goes through Hz (ω/2π, then 2π f).
        prop_assert_eq!(&table.storage, &rows.iter().map(|r| r.1).collect::<Vec<_>>());
        prop_assert_eq!(&table.loss, &rows.iter().map(|r| r.2).collect::<Vec<_>>());
        for (read, written) in table.omega().iter().zip(&omega) {
            prop_assert!(close(*read, *written, ROUND_TRIP), "{} vs {}", read, written);
        }
        prop_assert!(!table.from_shear);
    }

    #[test]
    fn dma_tables_in_any_layout_read_back_bit_for_bit(
        (rows, layout) in dma_rows().prop_flat_map(|rows| {
            let n = rows.len();
            (Just(rows), layout(3, n))
        }),
    ) {
        let header = ["omega[rad/s]", "E'[Pa]", "E''[Pa]"];
        let cells: Vec<Vec<f64>> = rows.iter().map(|&(w, s, l)| vec![w, s, l]).collect();
        let (text, at) = layout.write(&header, &cells);
        let table = parse_dma(&text, 0.5).unwrap();
        prop_assert_eq!(table.omega(), &rows.iter().map(|r| r.0).collect::<Vec<_>>());
        prop_assert_eq!(&table.storage, &rows.iter().map(|r| r.1).collect::<Vec<_>>());
        prop_assert_eq!(&table.loss, &rows.iter().map(|r| r.2).collect::<Vec<_>>());
        prop_assert_eq!(&table.lines, &at);
    }

    #[test]
    fn psd_tables_with_comments_and_padding_read_back_bit_for_bit(
        (q, c, layout) in increasing(2..30).prop_flat_map(|q| {
            let n = q.len();
            (
                Just(q),
                prop::collection::vec(positive(), n),
                layout(2, n).prop_map(|mut l| {
                    // PSD tables are comma-delimited with `#` comments.
                    l.delimiter = Delimiter::Comma;
                    l.decimal_comma = false;
                    for extra in &mut l.extra {
                        for line in extra.iter_mut() {
                            if !line.trim().is_empty() {
                                *line = format!("# {line}");
                            }
                        }
                    }
                    l
                }),
            )
        }),
    ) {
        let cells: Vec<Vec<f64>> = q.iter().zip(&c).map(|(&q, &c)| vec![q, c]).collect();
        let (text, _) = layout.write(&["q_rad_per_m", "psd_m4"], &cells);
        let table = parse_psd_csv(&text, Convention::Persson).unwrap();
        prop_assert_eq!(table.q, q);
        prop_assert_eq!(table.c, c);
    }

    #[test]
    fn written_fields_read_back(
        records in prop::collection::vec(
            prop::collection::vec("([a-z0-9,;\"']([a-z0-9 ,;\"']{0,6}[a-z0-9,;\"'])?)?", 1..5),
            1..10,
        ),
    ) {
        let comma = Dialect { comments: &["#"], delimiters: &[Delimiter::Comma] };
        let text = csv_text(records.iter());
        let table = Table::open(&text, comma).unwrap().unwrap();
        prop_assert_eq!(table.delimiter, Delimiter::Comma);
        prop_assert_eq!(table.header.line, 1);
        prop_assert_eq!(&table.header.fields, &records[0]);
        let mut read = 1;
        for (k, row) in table.enumerate() {
            let row = row.unwrap();
            prop_assert_eq!(row.line, k + 2);
            prop_assert_eq!(&row.fields, &records[k + 1]);
            read += 1;
        }
        prop_assert_eq!(read, records.len());
    }

    #[test]
    fn garbage_gives_an_error_at_a_line_of_the_text_never_a_panic(text in garbage()) {
        let lines = text.split('\n').count();
        if let Err(e) = parse_psd_csv(&text, Convention::Persson) {
            prop_assert!(e.line <= lines, "{} in {:?}", e, text);
            let _ = e.to_string();
        }
        if let Err(e) = parse_dma(&text, 0.5) {
            let message = e.to_string();
            if let Some(line) = line_named(&message) {
                prop_assert!(line >= 1 && line <= lines, "{} in {:?}", message, text);
            }
        }
    }
}
