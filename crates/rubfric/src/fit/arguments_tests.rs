//! A stated fit into its parameters and observations: start values come from the options
//! and leave them, bounds are read in SI from text with units or numbers, each refusal
//! names its parameter or condition.

use super::*;
use crate::fit::{fit_model, FitError, ModelFitProblem, ResidualForm};
use crate::friction::Catalog;
use crate::io::friction_data::parse_friction_data;

fn entry(name: &str) -> ModelEntry {
    Catalog::product().get(name).copied().unwrap()
}

fn options(pairs: &[(&str, OptionValue)]) -> ModelOptions {
    let mut o = ModelOptions::new();
    for (k, v) in pairs {
        o.set(*k, v.clone());
    }
    o
}

fn number(x: f64) -> OptionValue {
    OptionValue::Number(x)
}

#[test]
fn starts_come_from_the_options_and_leave_them() {
    let toy = entry("toy");
    let mut o = options(&[
        ("amplitude", number(2.0)),
        ("shift_per_kelvin", number(0.3)),
    ]);
    let p = free_parameters(&toy, &[" amplitude "], &mut o, &[]).unwrap();
    assert_eq!(p, vec![FreeParameter::new("amplitude", 2.0)]);
    assert_eq!(p[0].lower, f64::NEG_INFINITY);
    assert_eq!(o.get("amplitude"), None);
    assert_eq!(o.number("shift_per_kelvin"), Some(0.3));
}

#[test]
fn bounds_are_read_in_si_from_text_with_units_or_numbers() {
    let persson = entry("persson");
    let mut o = options(&[("q1", number(5e5)), ("adhesion_width", number(0.08))]);
    let bounds = [
        StatedBound {
            key: "q1",
            low: BoundValue::Text("1e4 1/m"),
            high: BoundValue::Text(" 10 1/um"),
        },
        StatedBound {
            key: "adhesion_width",
            low: BoundValue::Number(0.01),
            high: BoundValue::Text("0.5"),
        },
    ];
    let p = free_parameters(&persson, &["q1", "adhesion_width"], &mut o, &bounds).unwrap();
    // 10 1/µm = 1e7 1/m
    assert_eq!(
        p,
        vec![
            FreeParameter::new("q1", 5e5).within(1e4, 1e7),
            FreeParameter::new("adhesion_width", 0.08).within(0.01, 0.5),
        ]
    );
    assert!(o.get("q1").is_none() && o.get("adhesion_width").is_none());
}

#[test]
fn each_refusal_names_its_parameter() {
    let persson = entry("persson");
    let stated = |names: &[&str], bounds: &[StatedBound<'_>]| {
        let mut o = options(&[
            ("q1", number(5e5)),
            ("correction", OptionValue::Text("linear".into())),
        ]);
        free_parameters(&persson, names, &mut o, bounds).unwrap_err()
    };
    let bound = |key, low, high| StatedBound { key, low, high };
    let text = BoundValue::Text;

    assert_eq!(stated(&[], &[]), FitArgumentError::NoParameters);
    assert_eq!(stated(&["q1", " "], &[]), FitArgumentError::EmptyName);
    let e = stated(&["adhesion_width"], &[]);
    assert_eq!(
        e,
        FitArgumentError::MissingStart {
            name: "adhesion_width".into(),
            unit: None
        }
    );
    assert_eq!(
        stated(&["rms_slope", "q1"], &[]).to_string(),
        "give the start value of rms_slope as the option rms_slope=VALUE"
    );
    let e = stated(&["q1", "gamma"], &[]);
    assert!(
        matches!(e, FitArgumentError::MissingStart { ref name, unit: None } if name == "gamma"),
        "{e:?}"
    );
    // a quantity: the hint gives its SI unit
    let mut no_q1 = ModelOptions::new();
    let e = free_parameters(&persson, &["q1"], &mut no_q1, &[]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "give the start value of q1 as the option q1=VALUE (with a unit, e.g. 1/m)"
    );

    let e = stated(&["q1"], &[bound("gamma", text("0"), text("1"))]);
    assert_eq!(e.to_string(), "'gamma' is not among the parameters (q1)");
    assert_eq!(e.bound_key(), Some("gamma"));
    let e = stated(&["q1", "q2"], &[bound("q2", text("0"), text("1"))]);
    assert_eq!(e.to_string(), "model 'persson' has no option 'q2'");
    assert_eq!(e.bound_key(), Some("q2"));
    let e = stated(&["q1"], &[bound("q1", text("1e4 m/s"), text("1e6 1/m"))]);
    assert!(
        matches!(&e, FitArgumentError::BoundValue { key, message } if key == "q1" && message.contains("m/s")),
        "{e:?}"
    );
    let e = stated(
        &["q1", "correction"],
        &[bound("correction", text("0"), text("1"))],
    );
    assert_eq!(
        e.to_string(),
        "option 'correction' is not a number, so it has no bounds"
    );
    let e = stated(
        &["q1"],
        &[bound("q1", text(" 1e6 1/m"), BoundValue::Number(1e4))],
    );
    assert_eq!(
        e.to_string(),
        "the bounds are inverted: low 1e6 1/m is not below high 10000"
    );
    assert_eq!(e.bound_key(), Some("q1"));
    let e = stated(
        &["q1"],
        &[bound("q1", BoundValue::Number(f64::NAN), text("1e6 1/m"))],
    );
    assert!(
        matches!(e, FitArgumentError::BoundsInverted { .. }),
        "{e:?}"
    );
    assert_eq!(FitArgumentError::NoParameters.bound_key(), None);
}

#[test]
fn an_unknown_or_non_number_parameter_is_left_to_the_fit_to_name() {
    // passed on with a NaN start; the fit's refusal names the option and the model's list
    let toy = entry("toy");
    let mut o = ModelOptions::new();
    let p = free_parameters(&toy, &["height"], &mut o, &[]).unwrap();
    assert_eq!(p.len(), 1);
    assert!(p[0].start.is_nan());
    let (_, compound, surface) = crate::fit::synthetic::catalog_example(&toy, "").unwrap();
    let table =
        parse_friction_data("v [m/s], T [C], p [MPa], mu\n1, 20, 0.3, 0.5\n2, 20, 0.3, 0.6\n")
            .unwrap();
    let data = observations(&table, None, None).unwrap();
    let e = fit_model(&ModelFitProblem {
        entry: &toy,
        fixed: &o,
        compound: &compound,
        surface: &surface,
        data: &data,
        parameters: &p,
        residuals: ResidualForm::Log,
    })
    .unwrap_err();
    assert!(
        matches!(&e, FitError::BadParameter(m) if m.contains("no option 'height'") && m.contains("amplitude")),
        "{e:?}"
    );
}

#[test]
fn conditions_come_from_the_table_or_the_arguments_never_both() {
    let with_columns =
        parse_friction_data("v [mm/s], T [C], p [MPa], mu\n1, 20, 0.3, 0.5\n2, 40, 0.5, 0.6\n")
            .unwrap();
    let data = observations(&with_columns, None, None).unwrap();
    assert_eq!(data.len(), 2);
    assert_eq!(data[1].conditions.velocity, 2e-3);
    assert_eq!(data[1].conditions.temperature, 313.15);
    assert_eq!(data[1].conditions.pressure, 5e5);
    assert_eq!(data[1].mu, 0.6);
    assert_eq!(
        observations(&with_columns, Some(300.0), None).unwrap_err(),
        FitArgumentError::ConditionTwice(Condition::Temperature)
    );
    assert_eq!(
        observations(&with_columns, None, Some(1e5))
            .unwrap_err()
            .to_string(),
        "the table has a pressure column; give one or the other"
    );

    let bare = parse_friction_data("velocity_m_per_s,mu\n1e-3,0.5\n1e-2,0.7\n").unwrap();
    let data = observations(&bare, Some(293.15), Some(3e5)).unwrap();
    for d in &data {
        assert_eq!(
            (d.conditions.temperature, d.conditions.pressure),
            (293.15, 3e5)
        );
    }
    assert_eq!(
        observations(&bare, None, Some(3e5)).unwrap_err(),
        FitArgumentError::ConditionMissing(Condition::Temperature)
    );
    assert_eq!(
        observations(&bare, Some(293.15), None)
            .unwrap_err()
            .to_string(),
        "the table has no pressure column; add one or give the pressure of every point"
    );
}
