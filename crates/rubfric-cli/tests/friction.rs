//! End-to-end tests of `rubfric friction`.

use std::process::{Command, Output};

fn rubfric(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rubfric"))
        .args(args)
        .output()
        .expect("run rubfric")
}

/// The numeric columns of a CSV; a last column `status` must be empty (every point has a
/// result) and is dropped.
fn table(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let mut header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let with_status = header.last().map(String::as_str) == Some("status");
    if with_status {
        header.pop();
    }
    let rows = lines
        .map(|l| {
            let numbers = match l.rsplit_once(',') {
                Some((numbers, status)) if with_status => {
                    assert_eq!(status, "", "{l}");
                    numbers
                }
                _ => l,
            };
            numbers.split(',').map(|x| x.parse().unwrap()).collect()
        })
        .collect();
    (header, rows)
}

const BASE: [&str; 10] = [
    "friction",
    "--model",
    "persson",
    "--compound",
    "builtin:sbr_tread",
    "--surface",
    "builtin:asphalt_sharp",
    "--pressure",
    "0.3 MPa",
    "--json",
];

#[test]
fn time_temperature_superposition_through_the_command_line() {
    // Without flash heating μ(v, T) = μ(a_T v, T_ref): the warm run at v must equal the
    // reference-temperature run at a_T v, with a_T from `rubfric material shift`.
    let dir = tempfile::tempdir().unwrap();
    let shift = rubfric(&["material", "shift", "builtin:sbr_tread", "-t", "50C"]);
    let log_at: f64 = String::from_utf8_lossy(&shift.stdout)
        .trim()
        .parse()
        .unwrap();
    let warm = dir.path().join("warm.csv");
    let o = rubfric(
        &[
            &BASE[..9],
            &[
                "-t",
                "50C",
                "--velocity",
                "0.1",
                "--out",
                warm.to_str().unwrap(),
            ],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let reduced = format!("{:e}", 0.1 * 10f64.powf(log_at));
    let cold = dir.path().join("cold.csv");
    let o = rubfric(
        &[
            &BASE[..9],
            &[
                "-t",
                "20C",
                "--velocity",
                &reduced,
                "--out",
                cold.to_str().unwrap(),
            ],
        ]
        .concat(),
    );
    assert!(o.status.success());
    let (header, warm_rows) = table(&warm);
    let (_, cold_rows) = table(&cold);
    assert_eq!(
        header,
        [
            "velocity_m_per_s",
            "temperature_k",
            "pressure_pa",
            "mu",
            "mu_hysteresis",
            "mu_adhesion",
            "area_ratio",
            "flash_temperature_k"
        ]
    );
    let (a, b) = (warm_rows[0][3], cold_rows[0][3]);
    assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
    assert!((warm_rows[0][6] / cold_rows[0][6] - 1.0).abs() < 1e-9);
}

#[test]
fn sweep_profile_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("profile.csv");
    let o = rubfric(
        &[
            &BASE[..],
            &[
                "-t",
                "20C",
                "--velocities",
                "1e-4:1:5",
                "--flash",
                "--profile",
                profile.to_str().unwrap(),
            ],
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = json.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    // the contributions add up to μ
    for r in rows {
        let sum = r["mu_hysteresis"].as_f64().unwrap() + r["mu_adhesion"].as_f64().unwrap();
        assert!((sum - r["mu"].as_f64().unwrap()).abs() < 1e-15);
    }
    // the profile's last area ratio is the first point's A/A0, and its temperature the flash temperature
    let (header, scale_rows) = table(&profile);
    assert_eq!(
        header,
        [
            "q_rad_per_m",
            "g",
            "area_ratio",
            "temperature_k",
            "dmu_dlnq"
        ]
    );
    // (the profile marches every scale; the point's fast path skips the near-cut-off scales
    // where P = 1, which the engine bounds at 1e-7 relative: measured 1.2e-13 here)
    let last = scale_rows.last().unwrap();
    assert!((last[2] / rows[0]["area_ratio"].as_f64().unwrap() - 1.0).abs() < 1e-7);
    assert!((last[3] - rows[0]["flash_temperature_k"].as_f64().unwrap()).abs() < 1e-12);
    assert!(
        scale_rows
            .windows(2)
            .all(|w| w[1][0] > w[0][0] && w[1][1] >= w[0][1]),
        "q and G increase"
    );
}

#[test]
fn errors_are_one_line_and_name_the_flag() {
    let cases: &[(&[&str], &str)] = &[
        (&["-t", "20C"], "give --velocity"),
        (&["-t", "20", "--velocity", "1"], "--temperature"),
        (&["-t", "20C", "--velocity", "1 Pa"], "--velocity"),
        (
            &["-t", "20C", "--velocities", "1:0.1:5"],
            "must be below TO",
        ),
        (
            &["-t", "20C", "--velocity", "1", "--option", "colour=red"],
            "no option 'colour'",
        ),
        (
            &["-t", "20C", "--velocity", "1", "--correction", "cubic"],
            "correction",
        ),
        (
            &["-t", "20C", "--velocity", "1", "--adhesion", "persson"],
            "[adhesion.persson]",
        ),
    ];
    for (extra, expected) in cases {
        let o = rubfric(&[&BASE[..9], extra].concat());
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{extra:?}");
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(e.contains(expected), "{extra:?}: {e}");
    }
    let o = rubfric(&[
        "friction",
        "--model",
        "nope",
        "--compound",
        "builtin:sbr_tread",
        "--surface",
        "builtin:asphalt_sharp",
        "--pressure",
        "1 MPa",
        "-t",
        "20C",
        "--velocity",
        "1",
    ]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown model 'nope'"));
}

/// Options that contradict each other, a list with an empty item and negative numbers are
/// rubfric's own one-line errors (exit status 1) naming the option, never a value silently
/// dropped or the argument parser's message.
#[test]
fn contradictory_options_and_negative_values_are_errors_naming_the_option() {
    let at_one_point = ["-t", "20C", "--velocity", "1"];
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--q1", "1e6 1/m", "--option", "q1=1e7 1/m"],
            &["--option q1", "already given by --q1"],
        ),
        (
            &["--option", "flash=true", "--option", "flash=false"],
            &["--option flash", "already given by --option flash"],
        ),
        (
            &["--correction", "none", "--gamma", "0.3"],
            &["--gamma", "no effect", "correction = \"none\""],
        ),
        (
            &["--correction", "wang-muser", "--option", "gamma=0.3"],
            &["--option gamma", "no effect", "correction = \"wang-muser\""],
        ),
        (
            &["--flash", "--no-flash"],
            &["--flash", "--no-flash", "contradict"],
        ),
        (
            &["--no-flash", "--flash"],
            &["--flash", "--no-flash", "contradict"],
        ),
        (
            &["--gamma", "-0.5"],
            &["--gamma", "gamma must lie between 0 and 1"],
        ),
        (&["--q1", "-1e6"], &["--q1", "must be positive"]),
    ];
    for (extra, expected) in cases {
        let o = rubfric(&[&BASE[..9], &at_one_point, extra].concat());
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{extra:?}: {e}");
        for x in *expected {
            assert!(e.contains(x), "{extra:?}: '{x}' not in {e}");
        }
    }
    // lists with an empty item, negative conditions
    let conditions: &[(&[&str], &[&str])] = &[
        (
            &[
                "--pressure",
                "0.3 MPa,,1 MPa",
                "-t",
                "20C",
                "--velocity",
                "1",
            ],
            &["--pressure", "empty item"],
        ),
        (
            &["--pressure", "0.3 MPa", "-t", "20C,", "--velocity", "1"],
            &["--temperature", "empty item"],
        ),
        (
            &["--pressure", "0.3 MPa", "-t", "20C", "--velocity", "-1"],
            &["--velocity", "must be positive"],
        ),
        (
            &["--pressure", "-0.3 MPa", "-t", "20C", "--velocity", "1"],
            &["--pressure", "must be positive"],
        ),
    ];
    for (extra, expected) in conditions {
        let o = rubfric(&[&BASE[..7], extra].concat());
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {e}");
        assert_eq!(e.trim_end().lines().count(), 1, "{extra:?}: {e}");
        for x in *expected {
            assert!(e.contains(x), "{extra:?}: '{x}' not in {e}");
        }
    }
}

/// A number in a message is printed short (not the 300 digits of Rust's `{}` for 1e-300)
/// and, where the user wrote a unit, as the user wrote it.
#[test]
fn numbers_in_messages_are_short_and_in_the_users_unit() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["-t", "20C", "--velocity", "-2 mm/s"],
            "--velocity: '-2 mm/s' must be positive",
        ),
        (
            &["-t", "20C", "--velocity", "1", "--gamma", "1e300"],
            "gamma must lie between 0 and 1, got 1e300",
        ),
        (
            &["-t", "20C", "--velocity", "1", "--q1", "-1e-300"],
            "got -1e-300",
        ),
    ];
    for (extra, expected) in cases {
        let o = rubfric(&[&BASE[..9], extra].concat());
        let e = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {e}");
        assert!(e.contains(expected), "{extra:?}: '{expected}' not in {e}");
        assert!(e.len() < 200, "{extra:?}: {} characters: {e}", e.len());
    }
    let o = rubfric(&[
        "contact",
        "hertz",
        "--radius",
        "-1e-300",
        "--load",
        "1 N",
        "--modulus",
        "1 MPa",
    ]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("radius = -1e-300") && e.len() < 200, "{e}");
}

/// The Klüppel-Heinrich reproduction of issue #23 (`--pressure "10 kPa" --temperature 20C
/// --velocities 1e-6:10:8` on the built-in sharp asphalt; there μ = 0 at 1-100 Pa and a
/// failure at 1 MPa), on both built-in asphalts and at 1 Pa, 100 Pa, 10 kPa and 1 MPa:
/// the command completes (exit 0) or completes with statuses (exit 3); every row of the
/// CSV is either a positive finite μ whose contributions sum to it with an empty status,
/// or an empty μ with a reason; no `inf`, `NaN` or `0` is written as a result.
#[test]
fn kluppel_heinrich_gives_a_prediction_or_a_status_at_every_load() {
    let dir = tempfile::tempdir().unwrap();
    for surface in ["builtin:asphalt_sharp", "builtin:asphalt_blunt"] {
        for pressure in ["1 Pa", "100 Pa", "10 kPa", "1 MPa"] {
            let out = dir.path().join("kh.csv");
            let o = rubfric(&[
                "friction",
                "--model",
                "kluppel-heinrich",
                "--compound",
                "builtin:sbr_tread",
                "--surface",
                surface,
                "--pressure",
                pressure,
                "--temperature",
                "20C",
                "--velocities",
                "1e-6:10:8",
                "--out",
                out.to_str().unwrap(),
            ]);
            let what = format!("{surface}, {pressure}");
            let stderr = String::from_utf8_lossy(&o.stderr);
            assert!(
                matches!(o.status.code(), Some(0) | Some(3)),
                "{what}: {:?} {stderr}",
                o.status
            );
            let text = std::fs::read_to_string(&out).unwrap();
            let mut lines = text.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            let column = |name: &str| header.iter().position(|c| *c == name).unwrap();
            let (mu, hysteresis, adhesion, status) = (
                column("mu"),
                column("mu_hysteresis"),
                column("mu_adhesion"),
                column("status"),
            );
            let (mut results, mut statuses) = (0, 0);
            for line in lines {
                // a reason may hold commas: the numeric columns come first
                let cells: Vec<&str> = line.splitn(header.len(), ',').collect();
                let reason = cells[status].trim_matches('"');
                if reason.is_empty() {
                    let value = |k: usize| -> f64 {
                        cells[k]
                            .parse()
                            .unwrap_or_else(|_| panic!("{what}: {line}"))
                    };
                    let total = value(mu);
                    assert!(total.is_finite() && total > 0.0, "{what}: {line}");
                    let sum = value(hysteresis) + value(adhesion);
                    assert!((sum - total).abs() <= 1e-12 * total, "{what}: {line}");
                    results += 1;
                } else {
                    assert!(cells[mu].is_empty(), "{what}: a status and a value: {line}");
                    statuses += 1;
                }
            }
            assert_eq!(results + statuses, 8, "{what}: {text}");
            assert_eq!(o.status.code() == Some(3), statuses > 0, "{what}: {stderr}");
            eprintln!("{what}: {results} results, {statuses} statuses");
        }
    }
}
