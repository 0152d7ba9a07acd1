//! The results of a run as one table (`results.csv`) and its peaks.
//!
//! Columns: `model,velocity_m_per_s,temperature_k,pressure_pa`, `standstill_time_s` when
//! the scenario has standstill times, one column per swept parameter (name with unit
//! suffix, e.g. `q1_rad_per_m`), `mu`, one `mu_<contribution>` per contribution name of any
//! model (in order of first appearance), `area_ratio`, then every diagnostic name of any
//! model (in order of first appearance), and `status`. When a model of the run has an
//! uncertainty (`[uncertainty.NAME]`, [`super::band`]), `mu_low` and `mu_high` (the band)
//! follow `mu` and `band_status` (why a point has no band) follows `status`; a run
//! without has neither. A cell a model does not have is
//! empty; a point the model could not give has no numbers and the reason in `status`
//! (empty for a result). Numbers are
//! written in Rust's shortest round-trip form, so reading the file gives the computed `f64`
//! bit for bit.

use super::plan::{ChunkValues, Instance, Plan, PointValues};
use crate::friction::Conditions;
use crate::friction::OptionValue;
use std::borrow::Cow;

/// One cell of the results table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Nothing (the model has no such column, or the value is not finite).
    Empty,
    /// A number.
    Number(f64),
    /// A word (model name, a word option).
    Text(String),
}

impl Cell {
    /// The cell's text before CSV quoting.
    fn text(&self) -> Cow<'_, str> {
        match self {
            Cell::Empty => Cow::Borrowed(""),
            Cell::Number(x) => Cow::Owned(format_number(*x)),
            Cell::Text(s) => Cow::Borrowed(s),
        }
    }
}

/// Shortest round-trip text of a finite number (`0.3`, `1e-6`, `293.15`, `1e16`); empty
/// for NaN and infinities, which a CSV reader could not take for numbers.
pub fn format_number(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        String::new()
    }
}

fn number(x: f64) -> Cell {
    if x.is_finite() {
        Cell::Number(x)
    } else {
        Cell::Empty
    }
}

/// The results table.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultsTable {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows, in plan order (chunk by chunk, velocity fastest).
    pub rows: Vec<Vec<Cell>>,
}

fn union(lists: impl Iterator<Item = Vec<&'static str>>) -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for list in lists {
        for name in list {
            if !out.contains(&name) {
                out.push(name);
            }
        }
    }
    out
}

/// The columns of a point's values: `mu`, `mu_<contribution>`, `area_ratio`, the
/// diagnostics, `status`.
fn value_columns(contributions: &[&str], diagnostics: &[&str]) -> Vec<String> {
    let mut columns = vec!["mu".to_string()];
    columns.extend(contributions.iter().map(|c| format!("mu_{c}")));
    columns.push("area_ratio".into());
    columns.extend(diagnostics.iter().map(|d| d.to_string()));
    columns.push("status".into());
    columns
}

/// The cells of [`value_columns`] for one point of `instance` (empty where the instance has
/// no such contribution or diagnostic).
fn point_cells(
    instance: &Instance,
    contributions: &[&str],
    diagnostics: &[&str],
    point: &PointValues,
) -> Vec<Cell> {
    let mut row = vec![number(point.mu)];
    row.extend(contributions.iter().map(|name| {
        instance
            .contribution_names
            .iter()
            .position(|n| n == name)
            .map_or(Cell::Empty, |k| number(point.contributions[k]))
    }));
    row.push(number(point.area_ratio));
    row.extend(diagnostics.iter().map(|name| {
        instance
            .diagnostic_names
            .iter()
            .position(|n| n == name)
            .map_or(Cell::Empty, |k| number(point.diagnostics[k]))
    }));
    row.push(match &point.status {
        Some(reason) => Cell::Text(reason.clone()),
        None => Cell::Empty,
    });
    row
}

impl ResultsTable {
    /// Builds the table from the values of every chunk, in plan order.
    pub fn new(plan: &Plan, chunks: &[ChunkValues]) -> Self {
        let contributions = union(plan.instances.iter().map(|i| i.contribution_names.clone()));
        let diagnostics = union(plan.instances.iter().map(|i| i.diagnostic_names.clone()));
        let mut columns: Vec<String> =
            ["model", "velocity_m_per_s", "temperature_k", "pressure_pa"]
                .map(String::from)
                .into();
        let with_standstill = !plan.standstill_times.is_empty();
        if with_standstill {
            columns.push("standstill_time_s".into());
        }
        columns.extend(plan.sweep.iter().map(|a| a.spec.column_name()));
        let mu_column = columns.len();
        columns.extend(value_columns(&contributions, &diagnostics));
        let with_band = plan.instances.iter().any(|i| i.uncertainty().is_some());
        if with_band {
            columns.splice(
                mu_column + 1..mu_column + 1,
                ["mu_low".to_string(), "mu_high".to_string()],
            );
            columns.push("band_status".into());
        }

        let mut rows = Vec::with_capacity(plan.point_count());
        for (chunk, values) in plan.chunks.iter().zip(chunks) {
            let instance = &plan.instances[chunk.instance];
            for (k, (&v, point)) in plan.velocities.iter().zip(&values.points).enumerate() {
                let mut row = vec![
                    Cell::Text(instance.model.clone()),
                    Cell::Number(v),
                    Cell::Number(plan.temperatures[chunk.temperature]),
                    Cell::Number(plan.pressures[chunk.pressure]),
                ];
                if with_standstill {
                    row.push(match chunk.standstill {
                        Some(s) => Cell::Number(plan.standstill_times[s]),
                        None => Cell::Empty,
                    });
                }
                row.extend(instance.parameters.iter().map(|p| match p {
                    None => Cell::Empty,
                    Some(OptionValue::Number(x)) => number(*x),
                    Some(OptionValue::Integer(i)) => Cell::Number(*i as f64),
                    Some(other) => Cell::Text(other.to_string()),
                }));
                row.extend(point_cells(instance, &contributions, &diagnostics, point));
                if with_band {
                    let band = values.bands.as_ref().map(|b| &b[k]);
                    let (low, high) = band.map_or((Cell::Empty, Cell::Empty), |b| {
                        (number(b.low), number(b.high))
                    });
                    row.splice(mu_column + 1..mu_column + 1, [low, high]);
                    row.push(match band.and_then(|b| b.status.as_ref()) {
                        Some(reason) => Cell::Text(reason.clone()),
                        None => Cell::Empty,
                    });
                }
                rows.push(row);
            }
        }
        Self { columns, rows }
    }

    /// The table of one model at any list of points ([`Instance::evaluate_points`]): the
    /// columns of a one-model run without `model` (`rubfric friction`'s table), one row per
    /// point in their order; `standstill_time_s` when a point has a standstill time.
    pub fn for_points(instance: &Instance, points: &[Conditions], values: &[PointValues]) -> Self {
        let with_standstill = points.iter().any(|c| c.standstill_time.is_some());
        let mut columns: Vec<String> = ["velocity_m_per_s", "temperature_k", "pressure_pa"]
            .map(String::from)
            .into();
        if with_standstill {
            columns.push("standstill_time_s".into());
        }
        let (contributions, diagnostics) =
            (&instance.contribution_names, &instance.diagnostic_names);
        columns.extend(value_columns(contributions, diagnostics));
        let rows = points
            .iter()
            .zip(values)
            .map(|(c, point)| {
                let mut row = vec![
                    Cell::Number(c.velocity),
                    Cell::Number(c.temperature),
                    Cell::Number(c.pressure),
                ];
                if with_standstill {
                    row.push(c.standstill_time.map_or(Cell::Empty, Cell::Number));
                }
                row.extend(point_cells(instance, contributions, diagnostics, point));
                row
            })
            .collect();
        Self { columns, rows }
    }

    /// The table without the column `name` (e.g. `model` for a one-model table).
    pub fn without_column(mut self, name: &str) -> Self {
        if let Some(k) = self.columns.iter().position(|c| c == name) {
            self.columns.remove(k);
            for row in &mut self.rows {
                row.remove(k);
            }
        }
        self
    }

    /// CSV text (header line, then one line per row; [`crate::io::csv_text`]).
    pub fn to_csv(&self) -> String {
        let header: Vec<Cow<'_, str>> = self.columns.iter().map(|c| c.as_str().into()).collect();
        let rows = self
            .rows
            .iter()
            .map(|row| row.iter().map(Cell::text).collect());
        crate::io::csv_text(std::iter::once(header).chain(rows))
    }
}

/// The largest μ of one velocity sweep (on the velocity grid).
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    /// Index into [`Plan::instances`].
    pub instance: usize,
    /// Temperature, K.
    pub temperature: f64,
    /// Pressure, Pa.
    pub pressure: f64,
    /// Standstill time, s, if any.
    pub standstill_time: Option<f64>,
    /// The largest μ.
    pub mu: f64,
    /// The velocity where it occurs, m/s (the first, if several).
    pub velocity: f64,
}

/// The peak of every chunk, in plan order, over the points with a result (a chunk without
/// any has no peak).
pub fn peaks(plan: &Plan, chunks: &[ChunkValues]) -> Vec<Peak> {
    plan.chunks
        .iter()
        .zip(chunks)
        .filter_map(|(chunk, values)| {
            let ok = values.points.iter().enumerate().filter(|(_, p)| p.is_ok());
            let (k, point) = ok.fold(
                None::<(usize, &super::plan::PointValues)>,
                |best, (k, p)| match best {
                    Some((_, b)) if b.mu >= p.mu => best,
                    _ => Some((k, p)),
                },
            )?;
            Some(Peak {
                instance: chunk.instance,
                temperature: plan.temperatures[chunk.temperature],
                pressure: plan.pressures[chunk.pressure],
                standstill_time: chunk.standstill.map(|s| plan.standstill_times[s]),
                mu: point.mu,
                velocity: plan.velocities[k],
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::plan::tests::{plan, ClosedForm, SCENARIO};
    use std::sync::atomic::AtomicBool;

    fn run(text: &str) -> (Plan, Vec<ChunkValues>) {
        let p = plan(text);
        let all: Vec<usize> = (0..p.chunks.len()).collect();
        let v = p
            .run(&all, &AtomicBool::new(false), &|_, _| Ok(()))
            .unwrap();
        (p, v)
    }

    #[test]
    fn columns_are_the_union_with_empty_cells() {
        let (p, v) = run(SCENARIO);
        let t = ResultsTable::new(&p, &v);
        assert_eq!(
            t.columns.join(","),
            "model,velocity_m_per_s,temperature_k,pressure_pa,q1_rad_per_m,mu,mu_hysteresis,\
             mu_adhesion,mu_coulomb,area_ratio,shifted_log10_velocity,status"
        );
        let csv = t.to_csv();
        let constant = csv.lines().find(|l| l.starts_with("constant,")).unwrap();
        let cells: Vec<&str> = constant.split(',').collect();
        assert_eq!(cells.len(), t.columns.len());
        // constant has no q1, no hysteresis/adhesion, no diagnostic
        assert_eq!(
            (cells[4], cells[6], cells[7], cells[8], cells[10]),
            ("", "", "", "0.5", "")
        );
    }

    #[test]
    fn numbers_read_back_bit_for_bit() {
        let (p, v) = run(SCENARIO);
        let csv = ResultsTable::new(&p, &v).to_csv();
        let row: Vec<&str> = csv.lines().nth(8).unwrap().split(',').collect();
        let (vel, temp, pr, q1): (f64, f64, f64, f64) = (
            row[1].parse().unwrap(),
            row[2].parse().unwrap(),
            row[3].parse().unwrap(),
            row[4].parse().unwrap(),
        );
        assert_eq!(vel, p.velocities[7]);
        let m = ClosedForm { q1, amplitude: 1.5 };
        let mu: f64 = row[5].parse().unwrap();
        assert_eq!(mu, m.hysteresis(vel, temp) + ClosedForm::adhesion(pr));
        assert_eq!(format_number(1e-6), "1e-6");
        assert_eq!(format_number(293.15), "293.15");
        assert_eq!(format_number(f64::NAN), "");
    }

    #[test]
    fn peak_is_the_grid_maximum() {
        let (p, v) = run(SCENARIO);
        for (peak, (chunk, values)) in peaks(&p, &v).iter().zip(p.chunks.iter().zip(&v)) {
            let max = values.points.iter().map(|x| x.mu).fold(f64::MIN, f64::max);
            assert_eq!(peak.mu, max);
            let k = p
                .velocities
                .iter()
                .position(|&x| x == peak.velocity)
                .unwrap();
            assert_eq!(values.points[k].mu, max);
            assert_eq!(peak.temperature, p.temperatures[chunk.temperature]);
        }
        // The bump of the closed form peaks where log10 v + 0.1 (T - 293.15) + 2 = 0: at
        // 20 C, v = 1e-2 m/s, which is on the grid (1e-6..10, 36 points = 5 per decade).
        let at_20c = peaks(&p, &v)
            .into_iter()
            .find(|k| k.instance == 0 && k.temperature == 293.15)
            .unwrap();
        assert!(
            (at_20c.velocity.log10() + 2.0).abs() < 1e-9,
            "{}",
            at_20c.velocity
        );
    }

    #[test]
    fn points_table_is_the_one_model_run_in_any_order() {
        // one model, no sweep: the table of its points in plan order is the run's table
        // less `model`; in another order (reversed, across sweeps) the same rows reversed
        let text = SCENARIO.replace("[models.constant]\n", "").replace(
            "[sweep]\nq1 = [\"1e5 1/m\", \"1e6 1/m\", \"1e7 1/m\"]\n",
            "",
        );
        let (p, v) = run(&text);
        assert_eq!(p.instances.len(), 1);
        let reference = ResultsTable::new(&p, &v).without_column("model");
        let mut points = Vec::new();
        for chunk in &p.chunks {
            for &velocity in &p.velocities {
                points.push(Conditions::new(
                    velocity,
                    p.temperatures[chunk.temperature],
                    p.pressures[chunk.pressure],
                ));
            }
        }
        let instance = &p.instances[0];
        let values = instance.evaluate_points(&points).unwrap();
        assert_eq!(
            ResultsTable::for_points(instance, &points, &values),
            reference
        );
        points.reverse();
        let values = instance.evaluate_points(&points).unwrap();
        let reversed = ResultsTable::for_points(instance, &points, &values);
        assert_eq!(reversed.columns, reference.columns);
        let mut rows = reference.rows.clone();
        rows.reverse();
        assert_eq!(reversed.rows, rows);
        assert!(points.len() > super::super::plan::POINTS_PER_SWEEP * 2);
    }
}
