//! End-to-end tests of `rubfric surface ...`: the binary as a user runs it.

mod common;

use common::{json, ok, one_line_error, rubfric};
use rubfric::numerics::tolerance::{close, rounds_to_significant, INDEPENDENT_READING};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// The keys interface.md promises in the JSON of `rubfric surface stats FILE`.
const INTERFACE_STATS_KEYS: [&str; 9] = [
    "rms_height_m",
    "mean_abs_height_m",
    "skewness",
    "kurtosis",
    "rms_slope",
    "rms_slope_fd",
    "rms_curvature_per_m",
    "size_m",
    "points",
];

/// Every interface key is present with the right type: `points` two positive integers,
/// `size_m` two positive lengths, the others numbers (or null where a value does not exist,
/// e.g. the skewness of a constant profile, as JSON has no NaN).
fn assert_interface_keys(s: &serde_json::Value, file: &str) {
    for key in INTERFACE_STATS_KEYS {
        assert!(s.get(key).is_some(), "{file}: key {key} missing in {s}");
    }
    let points: Vec<u64> = s["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert!(
        points.len() == 2 && points.iter().all(|&n| n >= 1),
        "{file}"
    );
    let size: Vec<f64> = s["size_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(size.len() == 2 && size.iter().all(|&l| l > 0.0), "{file}");
    for key in &INTERFACE_STATS_KEYS[..7] {
        assert!(
            s[key].is_number() || s[key].is_null(),
            "{file}: {key} = {}",
            s[key]
        );
    }
    assert!(s["rms_height_m"].as_f64().unwrap() >= 0.0, "{file}");
}

fn generate(dir: &Path, extra: &[&str]) -> String {
    let file = dir.join(if extra.contains(&"--profile") {
        "profile.txt"
    } else {
        "map.txt"
    });
    let f = file.to_str().unwrap().to_string();
    let mut args = vec![
        "surface",
        "generate",
        "--size",
        "1 mm",
        "--hurst",
        "0.8",
        "--rms-height",
        "1 um",
        "--seed",
        "3",
        "--out",
        &f,
    ];
    args.extend_from_slice(extra);
    ok(&rubfric(&args));
    f
}

fn read_csv(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn generate_then_stats_psd_fit_hdc() {
    let dir = tempfile::tempdir().unwrap();
    let map = generate(
        dir.path(),
        &["--points", "256", "--rolloff-wavelength", "250 um"],
    );
    // The rms height is exact after synthesis and survives the text round trip.
    let s = json(&rubfric(&["surface", "stats", &map, "--json"]));
    assert_interface_keys(&s, &map);
    assert!((s["rms_height_m"].as_f64().unwrap() / 1e-6 - 1.0).abs() < 1e-12);
    assert_eq!(s["points"], serde_json::json!([256, 256]));
    assert!((s["size_m"][0].as_f64().unwrap() - 1e-3).abs() < 1e-15);
    assert_eq!(s["periodic"], true);
    for key in &INTERFACE_STATS_KEYS[1..7] {
        assert!(s[key].as_f64().unwrap().is_finite(), "{key}");
    }
    // A periodic unwindowed map: the PSD's sum rule gives the rms height exactly.
    assert!((s["spectral_rms_height_m"].as_f64().unwrap() / 1e-6 - 1.0).abs() < 1e-12);

    // Radial PSD in both conventions: JJP = (2π)² Persson.
    let (persson, jjp) = (dir.path().join("p.csv"), dir.path().join("j.csv"));
    ok(&rubfric(&[
        "surface",
        "psd",
        &map,
        "--out",
        persson.to_str().unwrap(),
    ]));
    ok(&rubfric(&[
        "surface",
        "psd",
        &map,
        "--convention",
        "jjp",
        "--out",
        jjp.to_str().unwrap(),
    ]));
    let ((h1, r1), (h2, r2)) = (read_csv(&persson), read_csv(&jjp));
    assert_eq!(h1, "q_rad_per_m,psd_m4");
    assert_eq!(h2, h1);
    for (a, b) in r1.iter().zip(&r2) {
        assert_eq!(a[0], b[0]);
        assert!((b[1] / a[1] / (2.0 * PI).powi(2) - 1.0).abs() < 1e-12);
    }

    // Fit of the topography: H within 0.02 (the synthesis had H = 0.8); Klüppel's ξ⊥ = √2 σ.
    let f = json(&rubfric(&["surface", "fit", &map, "--json"]));
    assert!((f["hurst"].as_f64().unwrap() - 0.8).abs() <= 0.02, "{f}");
    assert!((f["fractal_dimension"].as_f64().unwrap() - 2.2).abs() <= 0.02);
    assert!((f["xi_perp_m"].as_f64().unwrap() / (2f64.sqrt() * 1e-6) - 1.0).abs() < 1e-12);
    for key in ["q0_rad_per_m", "q1_rad_per_m", "c0_m4", "xi_par_m"] {
        assert!(f[key].as_f64().unwrap() > 0.0, "{key}");
    }
    // Fit of the PSD CSV it wrote (no counts in the file, so only the systematic scatter).
    let g = json(&rubfric(&[
        "surface",
        "fit",
        persson.to_str().unwrap(),
        "--json",
    ]));
    assert!((g["hurst"].as_f64().unwrap() - 0.8).abs() <= 0.02, "{g}");

    // HDC: lags from one pixel to half the map.
    let hdc = dir.path().join("hdc.csv");
    ok(&rubfric(&[
        "surface",
        "hdc",
        &map,
        "--out",
        hdc.to_str().unwrap(),
    ]));
    let (header, rows) = read_csv(&hdc);
    assert_eq!(header, "distance_m,hdc_m2");
    assert_eq!(rows.len(), 128);
    assert!((rows[0][0] - 1e-3 / 256.0).abs() < 1e-18);
}

#[test]
fn profiles_default_to_the_1d_psd() {
    let dir = tempfile::tempdir().unwrap();
    let p = generate(dir.path(), &["--points", "2048", "--profile"]);
    let out = dir.path().join("p.csv");
    ok(&rubfric(&[
        "surface",
        "psd",
        &p,
        "--out",
        out.to_str().unwrap(),
    ]));
    assert_eq!(read_csv(&out).0, "q_rad_per_m,psd_m3");
    let s = json(&rubfric(&["surface", "stats", &p, "--json"]));
    assert_eq!(s["points"], serde_json::json!([2048, 1]));
    assert!((s["rms_height_m"].as_f64().unwrap() / 1e-6 - 1.0).abs() < 1e-12);
}

#[test]
fn bad_input_is_reported_with_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.txt");
    std::fs::write(&bad, "# pixel_size = 1 um\n1 2 3\n4 x 6\n").unwrap();
    let e = one_line_error(&rubfric(&["surface", "stats", bad.to_str().unwrap()]));
    assert!(
        e.contains("bad.txt: ") && e.contains("line 3") && e.contains("'x'"),
        "{e}"
    );

    let ragged = dir.path().join("ragged.txt");
    std::fs::write(&ragged, "# pixel_size = 1 um\n1 2 3\n4 5\n").unwrap();
    let e = one_line_error(&rubfric(&["surface", "stats", ragged.to_str().unwrap()]));
    assert!(e.contains("ragged.txt: ") && e.contains("line 3"), "{e}");

    let no_pixel = dir.path().join("nopixel.txt");
    // (four columns: a three-column table of this size would be read as x y z columns)
    std::fs::write(&no_pixel, "1 2 3 4\n4 5 6 7\n7 8 9 1\n").unwrap();
    let e = one_line_error(&rubfric(&["surface", "stats", no_pixel.to_str().unwrap()]));
    assert!(
        e.contains("pixel size") && e.contains("--pixel-size"),
        "{e}"
    );
    // ... and with --pixel-size it works.
    ok(&rubfric(&[
        "surface",
        "stats",
        no_pixel.to_str().unwrap(),
        "--pixel-size",
        "2 um",
    ]));

    let e = String::from_utf8_lossy(
        &rubfric(&[
            "surface",
            "psd",
            no_pixel.to_str().unwrap(),
            "--pixel-size",
            "1 um",
            "--window",
            "kaiser",
        ])
        .stderr,
    )
    .into_owned();
    assert!(e.contains("--window"), "{e}");

    let psd = dir.path().join("psd.csv");
    std::fs::write(&psd, "q_rad_per_m,psd_m4\n1e3,1e-20\n5e2,1e-21\n").unwrap();
    let e = one_line_error(&rubfric(&["surface", "fit", psd.to_str().unwrap()]));
    assert!(e.contains("psd.csv:3"), "{e}");
    // A PSD table is not a topography.
    std::fs::write(
        &psd,
        "q_rad_per_m,psd_m4\n1e3,1e-20\n2e3,1e-21\n4e3,1e-22\n",
    )
    .unwrap();
    let e = one_line_error(&rubfric(&["surface", "stats", psd.to_str().unwrap()]));
    assert!(e.contains("psd.csv: a PSD table"), "{e}");

    let o = rubfric(&[
        "surface",
        "generate",
        "--size",
        "1 mm",
        "--points",
        "64",
        "--hurst",
        "1.5",
        "--rms-height",
        "1 um",
        "--seed",
        "1",
        "--out",
        dir.path().join("g.txt").to_str().unwrap(),
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("hurst"));
}

/// What `rubfric surface stats FILE --json` must do with a shared instrument file.
enum Expect {
    /// Success; `rms` is the independent reading of the data folder's README (rms about the
    /// mean over the defined points), with the grid and size where the README gives them.
    Reads {
        points: (u64, u64),
        rms: Option<f64>,
        size: Option<(f64, f64)>,
    },
    /// A one-line error containing `message`; with `flags` added the file then reads.
    Refused {
        message: &'static str,
        flags: &'static [&'static str],
        then: Option<(u64, u64)>,
        rms: Option<f64>,
    },
    /// A map with undefined points: it reads, filled harmonically for the spectral values
    /// with the count said (`undefined`, when the README gives it); `--no-fill` refuses it
    /// with a one-line error naming the number of undefined points.
    Fills {
        points: (u64, u64),
        rms: Option<f64>,
        undefined: Option<u64>,
    },
    /// A one-line error containing `message`, whatever the flags.
    Fails(&'static str),
}

/// Reads, with this grid and no reference reading.
fn grid(nx: u64, ny: u64) -> Expect {
    Expect::Reads {
        points: (nx, ny),
        rms: None,
        size: None,
    }
}

fn expectation(name: &str) -> Option<Expect> {
    use Expect::*;
    // Readings from crates/rubfric/tests/data/topography/README.md (an independent
    // reader, SurfaceTopography); grid sizes from its table.
    Some(match name {
        "x3p-2.x3p" => Reads {
            points: (650, 650),
            rms: Some(7.728033273597876e-08),
            size: Some((8.29767313942749e-05, 2.044783737930349e-04)),
        },
        // sur-2: 272375 defined points (README).
        "sur-2.sur" => Fills {
            points: (563, 484),
            rms: Some(1.751788124358818e-08),
            undefined: Some(563 * 484 - 272375),
        },
        "opd-1.opd" => Fills {
            points: (640, 480),
            rms: None,
            undefined: None,
        },
        "xyz-2.txt" => Fills {
            points: (4, 4),
            rms: None,
            undefined: None,
        },
        "dektak-1.csv" => Reads {
            points: (9600, 1),
            rms: Some(4.764232930211046e-06),
            size: None,
        },
        "metropro-1.dat" => grid(640, 480),
        "plu-1.plu" => grid(768, 576),
        "di-1.di" => grid(512, 512),
        "xyz-1.txt" => grid(4, 4),
        // (grid not checked: 0 x 0)
        "gwyddion-export-english.txt" | "csv-1.csv" | "csv-2.csv" | "sidecar/matrix-5.txt" => {
            grid(0, 0)
        }
        // Non-uniform, and without a unit: read in metres its spacing is 1.43 m.
        "xy-1.txt" => Refused {
            message: "--resample",
            flags: &["--resample", "--lateral-unit", "um"],
            then: None,
            rms: None,
        },
        "matrix-5.txt" => Refused {
            message: "--pixel-size",
            flags: &["--pixel-size", "1 um"],
            then: Some((10, 10)),
            rms: None,
        },
        "nonsense_txt_file.txt" => Fails("not a recognised topography file"),
        "di_corrupted.di" => Fails("truncated Nanoscope DI file"),
        "sidecar/unknown-key.txt" => Fails("unknown key 'pixel_sise'"),
        _ => return None,
    })
}

fn stats_json(file: &Path, flags: &[&str]) -> serde_json::Value {
    let mut args = vec!["surface", "stats", file.to_str().unwrap(), "--json"];
    args.extend_from_slice(flags);
    let s = json(&rubfric(&args));
    assert_interface_keys(&s, &file.display().to_string());
    s
}

fn check_reading(s: &serde_json::Value, name: &str, points: (u64, u64), rms: Option<f64>) {
    if points != (0, 0) {
        assert_eq!(
            s["points"],
            serde_json::json!([points.0, points.1]),
            "{name}"
        );
    }
    if let Some(rms) = rms {
        let got = s["rms_height_m"].as_f64().unwrap();
        assert!(
            close(got, rms, INDEPENDENT_READING),
            "{name}: rms {got} vs {rms}"
        );
    }
}

/// Every file of the shared instrument data set, as a user would run it: it reads (with the
/// README's independent rms height, grid and size where given), or it fails with one line
/// naming the file and what to do, never a panic. A file added to the folder without an
/// expectation here fails the test, so the loop stays complete.
#[test]
fn every_shared_instrument_file_reads_or_fails_cleanly() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../rubfric/tests/data/topography");
    let mut files = Vec::new();
    for dir in [root.clone(), root.join("sidecar")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            if path.is_file() && ext != "md" && ext != "toml" {
                files.push(path);
            }
        }
    }
    assert!(files.len() >= 18, "{files:?}");
    for path in files {
        let name = path
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let shown = path.display().to_string();
        let expect = expectation(&name).unwrap_or_else(|| panic!("no expectation for {name}"));
        match expect {
            Expect::Reads { points, rms, size } => {
                let s = stats_json(&path, &[]);
                check_reading(&s, &name, points, rms);
                if let Some((lx, ly)) = size {
                    assert!(close(
                        s["size_m"][0].as_f64().unwrap(),
                        lx,
                        INDEPENDENT_READING
                    ));
                    assert!(close(
                        s["size_m"][1].as_f64().unwrap(),
                        ly,
                        INDEPENDENT_READING
                    ));
                }
                assert_eq!(s["undefined_points"], 0, "{name}");
            }
            Expect::Refused {
                message,
                flags,
                then,
                rms,
            } => {
                let e = one_line_error(&rubfric(&["surface", "stats", &shown, "--json"]));
                assert!(e.contains(&format!("{shown}: ")), "{e}");
                assert!(e.contains(message), "{name}: {e}");
                let s = stats_json(&path, flags);
                check_reading(&s, &name, then.unwrap_or((0, 0)), rms);
            }
            Expect::Fills {
                points,
                rms,
                undefined,
            } => {
                let s = stats_json(&path, &[]);
                check_reading(&s, &name, points, rms);
                let count = s["undefined_points"].as_u64().unwrap();
                assert!(count > 0, "{name}");
                if let Some(expected) = undefined {
                    assert_eq!(count, expected, "{name}");
                }
                assert_eq!(s["filled"], "harmonic", "{name}");
                assert_eq!(s["filled_points"], count, "{name}");
                assert!(s["rms_slope"].as_f64().unwrap() > 0.0, "{name}");
                let e = one_line_error(&rubfric(&["surface", "stats", &shown, "--no-fill"]));
                assert!(
                    e.contains(&format!(
                        "{shown}: {count} of {} points are undefined",
                        points.0 * points.1
                    )) && e.contains("--no-fill"),
                    "{e}"
                );
            }
            Expect::Fails(message) => {
                for flags in [&[][..], &["--fill", "--resample"][..]] {
                    let mut args = vec!["surface", "stats", &shown];
                    args.extend_from_slice(flags);
                    let e = one_line_error(&rubfric(&args));
                    assert!(e.contains(&format!("{shown}: ")), "{e}");
                    assert!(e.contains(message), "{name}: {e}");
                }
            }
        }
    }
    // The README's Dektak reading: 9600 points over 1.4998e-03 m (quoted to 5 digits), i.e.
    // a spacing of 1.4998e-3/9599 (the size is n dx, interface of `Topography`).
    let s = stats_json(&root.join("dektak-1.csv"), &[]);
    let span = s["pixel_size_m"][0].as_f64().unwrap() * 9599.0;
    assert!(rounds_to_significant(span, 1.4998e-3, 5), "{span}");
    // --fill is still accepted by stats (it is the default), not with --no-fill.
    let s = stats_json(&root.join("sur-2.sur"), &["--fill"]);
    assert_eq!(s["filled_points"], 563 * 484 - 272375);
    let o = rubfric(&[
        "surface",
        "stats",
        root.join("sur-2.sur").to_str().unwrap(),
        "--fill",
        "--no-fill",
    ]);
    assert!(!o.status.success());
}

/// `generate` writes files the readers read back: a plain-text matrix (periodic in its
/// header) and X3P (no periodicity, hence --periodic), giving the same statistics, since both
/// hold the heights exactly; the reader options are accepted by every subcommand.
#[test]
fn generated_surfaces_round_trip_through_text_and_x3p() {
    let dir = tempfile::tempdir().unwrap();
    let mut values = Vec::new();
    for (name, read_flags) in [("g.txt", &[][..]), ("g.x3p", &["--periodic"][..])] {
        let out = dir.path().join(name);
        ok(&rubfric(&[
            "surface",
            "generate",
            "--size",
            "0.5 mm",
            "--points",
            "64",
            "--hurst",
            "0.7",
            "--rms-height",
            "2 um",
            "--seed",
            "11",
            "--out",
            out.to_str().unwrap(),
        ]));
        let s = stats_json(&out, read_flags);
        assert_eq!(s["periodic"], true, "{name}");
        assert_eq!(
            s["format"],
            if name.ends_with("x3p") {
                "x3p"
            } else {
                "matrix"
            }
        );
        assert!(
            close(s["rms_height_m"].as_f64().unwrap(), 2e-6, 1e-12),
            "{name}"
        );
        values.push(s);
        for sub in ["psd", "hdc", "fit"] {
            let mut args = vec!["surface", sub, out.to_str().unwrap(), "--json"];
            args.extend_from_slice(read_flags);
            args.extend_from_slice(&["--channel", "0"]);
            ok(&rubfric(&args));
        }
    }
    for key in [
        "rms_height_m",
        "rms_slope",
        "rms_slope_fd",
        "rms_curvature_per_m",
        "kurtosis",
    ] {
        assert_eq!(values[0][key], values[1][key], "{key}");
    }
    assert_eq!(values[0]["size_m"], values[1]["size_m"]);
}

/// A map with holes: `surface psd` refuses it by default naming the count (`--fill` fills
/// it); `surface stats` fills it by default and says how many points it filled (`--no-fill`
/// refuses it): the height statistics are those of the defined points (recomputed here
/// from the file's numbers) and the spectral values exist (the fill itself is tested in
/// `rubfric::surface::fill`).
#[test]
fn undefined_points_are_refused_then_filled() {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full.txt");
    ok(&rubfric(&[
        "surface",
        "generate",
        "--size",
        "1 mm",
        "--points",
        "48",
        "--hurst",
        "0.8",
        "--rms-height",
        "1 um",
        "--seed",
        "5",
        "--out",
        full.to_str().unwrap(),
    ]));
    let text = std::fs::read_to_string(&full).unwrap();
    let mut defined = Vec::new();
    let mut holes = 0;
    let mut out = String::new();
    let mut k = 0usize;
    for line in text.lines() {
        if line.starts_with('#') {
            out += line;
            out.push('\n');
            continue;
        }
        let cells: Vec<String> = line
            .split_whitespace()
            .map(|c| {
                k += 1;
                if k.is_multiple_of(37) || (900..905).contains(&k) {
                    holes += 1;
                    "NaN".to_string()
                } else {
                    defined.push(c.parse::<f64>().unwrap());
                    c.to_string()
                }
            })
            .collect();
        out += &cells.join(" ");
        out.push('\n');
    }
    let holed = dir.path().join("holes.txt");
    std::fs::write(&holed, out).unwrap();
    let e = one_line_error(&rubfric(&[
        "surface",
        "stats",
        holed.to_str().unwrap(),
        "--no-fill",
    ]));
    assert!(
        e.contains(&format!("{holes} of 2304 points are undefined")) && e.contains("--no-fill"),
        "{e}"
    );
    let e = one_line_error(&rubfric(&["surface", "psd", holed.to_str().unwrap()]));
    assert!(e.contains("--fill"), "{e}");
    let summary = ok(&rubfric(&["surface", "stats", holed.to_str().unwrap()]));
    assert!(
        summary.contains(&format!(
            "undefined      {holes} points, filled harmonically for the spectral values"
        )),
        "{summary}"
    );
    let s = stats_json(&holed, &[]);
    assert_eq!(s["undefined_points"], holes);
    assert_eq!(
        (&s["filled"], &s["filled_points"]),
        (&serde_json::json!("harmonic"), &serde_json::json!(holes))
    );
    let n = defined.len() as f64;
    let mean = defined.iter().sum::<f64>() / n;
    let rms = (defined.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / n).sqrt();
    let sa = defined.iter().map(|h| (h - mean).abs()).sum::<f64>() / n;
    assert!(close(s["rms_height_m"].as_f64().unwrap(), rms, 1e-12));
    assert!(close(s["mean_abs_height_m"].as_f64().unwrap(), sa, 1e-12));
    for key in ["rms_slope", "rms_curvature_per_m", "spectral_rms_height_m"] {
        assert!(s[key].as_f64().unwrap() > 0.0, "{key}");
    }
    // The HDC uses the defined pairs only: no --fill needed.
    ok(&rubfric(&["surface", "hdc", holed.to_str().unwrap()]));
}

/// Degenerate inputs (#23): what a tiny or flat topography cannot define is "undefined
/// (reason)" in the summary and null with a reason in the JSON, never NaN; `surface psd`
/// refuses a window that is zero everywhere instead of writing NaN rows.
#[test]
fn degenerate_topographies_report_undefined_quantities_not_nan() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let constant = write(
        "constant.txt",
        "# pixel size: 1 um\n1e-9\n1e-9\n1e-9\n1e-9\n",
    );
    let two = write("two.txt", "# pixel size: 1 um\n0\n1e-9\n");
    let map = write("map.txt", "# pixel size: 1 um\n0 1e-9 3e-9\n2e-9 0 1e-9\n");

    let s = stats_json(Path::new(&constant), &[]);
    for key in ["skewness", "kurtosis"] {
        assert!(s[key].is_null(), "{s}");
        assert_eq!(s["undefined"][key], "constant heights (Sq = 0)", "{s}");
    }
    assert_eq!(s["rms_height_m"], 0.0);
    let summary = ok(&rubfric(&["surface", "stats", &constant]));
    assert!(
        summary.contains("skewness       undefined (constant heights (Sq = 0))"),
        "{summary}"
    );
    // A flat profile has no summit, hence no mean summit radius (not an infinite one).
    assert_eq!(s["summit_count"], 0);
    assert_eq!(s["undefined"]["mean_summit_radius_m"], "no summit", "{s}");
    assert!(
        summary.contains("mean radius undefined (no summit)"),
        "{summary}"
    );
    assert!(
        !summary.contains(" inf") && !summary.to_lowercase().contains("nan"),
        "{summary}"
    );

    for (file, grid) in [
        (&two, "a profile of 2 points"),
        (&map, "a map of 3 x 2 points"),
    ] {
        let reason = format!(
            "spectral slope and curvature undefined: {grid}; they need at least 3 points along \
             each axis"
        );
        let s = stats_json(Path::new(file), &[]);
        for key in ["rms_slope", "rms_curvature_per_m", "spectral_rms_height_m"] {
            assert!(s[key].is_null(), "{key}: {s}");
            assert_eq!(s["undefined"][key], reason.as_str(), "{s}");
        }
        assert!(s["rms_slope_fd"].as_f64().unwrap() > 0.0, "{s}");
        let summary = ok(&rubfric(&["surface", "stats", file]));
        assert!(
            summary.contains(&format!("rms curvature  undefined ({reason})")),
            "{summary}"
        );
        assert!(!summary.to_lowercase().contains("nan"), "{summary}");
        // The default Hann window is zero on 2 points: an error, not NaN rows.
        let e = one_line_error(&rubfric(&["surface", "psd", file]));
        assert!(
            e.contains("window on ") && e.contains("is zero at every point"),
            "{e}"
        );
        // Without a window the rows are numbers.
        let psd = ok(&rubfric(&["surface", "psd", file, "--window", "none"]));
        assert!(!psd.to_lowercase().contains("nan"), "{psd}");
    }
}
