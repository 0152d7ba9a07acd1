//! `rubfric material build SWEEPS.csv --reference-temperature 20C --out compound.toml`:
//! a compound from isothermal DMA sweeps by time-temperature superposition.
//!
//! The construction is [`rubfric::fit::build_master_curve`], the files'
//! text [`rubfric::io::calibrated`]. Writes the compound TOML and, beside it, the master curve as a DMA table
//! (`<stem>.master.csv`) and, for `--shift free`, the measured shift table
//! (`<stem>.shift.csv`). Every file is written whole (`write_atomic`), the TOML last, and
//! none replaces an existing file without `--force`.

use crate::error::{fail, CliError, CliResult, Context};
use crate::output::{json_number, write_atomic};
use clap::{Args, ValueEnum};
use rubfric::fit::{
    build_master_curve, BuiltShift, FitError, MasterCurveBuild, SuperpositionOptions,
    VerticalShiftRule, DEFAULT_PHASE_TOLERANCE_DEG,
};
use rubfric::io::calibrated::{compound_toml, master_curve_csv, shift_table_csv};
use rubfric::io::sweeps::read_sweeps;
use rubfric::material::PronyFitOptions;
use rubfric::units::{self, Kind, ELECTRON_VOLT, ZERO_CELSIUS};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct BuildArgs {
    /// Isothermal sweeps: CSV with temperature, frequency and modulus columns, e.g.
    /// temperature_k,frequency_hz,storage_modulus_pa,loss_modulus_pa (units in the header).
    pub sweeps: PathBuf,
    /// Reference temperature of the master curve, with unit, e.g. 20C.
    #[arg(long, allow_hyphen_values = true)]
    pub reference_temperature: String,
    /// The shift law fitted to the measured shifts (free: the measured shifts as a table).
    #[arg(long, value_enum, default_value_t = ShiftLaw::Wlf)]
    pub shift: ShiftLaw,
    /// Vertical shift: none, or density (b_T = T/T_ref, the entropic rubber scaling).
    #[arg(long, value_enum, default_value_t = VerticalArg::None)]
    pub vertical_shift: VerticalArg,
    /// Grid points per decade of the master curve.
    #[arg(long, default_value_t = 10)]
    pub points_per_decade: usize,
    /// Tolerance of the van Gurp-Palmen check: RMS phase-angle difference of neighbouring
    /// branches, degrees.
    #[arg(long, default_value_t = DEFAULT_PHASE_TOLERANCE_DEG)]
    pub phase_tolerance: f64,
    /// Smooth the master curve by a Prony-series fit to all shifted points (default: the
    /// average of the shifted sweeps).
    #[arg(long)]
    pub smooth: bool,
    /// Poisson ratio of the compound (converts shear moduli G to E = 2(1+ν)G).
    #[arg(long, default_value_t = 0.5)]
    pub poisson_ratio: f64,
    /// Name of the compound (default: the stem of --out).
    #[arg(long)]
    pub name: Option<String>,
    /// The compound TOML to write; the tables go beside it.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
    /// Print the result as JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ShiftLaw {
    /// Williams-Landel-Ferry: log10 aT = -C1 (T - Tref)/(C2 + T - Tref).
    Wlf,
    /// Arrhenius: ln aT = (Ea/kB)(1/T - 1/Tref).
    Arrhenius,
    /// The measured shifts, tabulated (interpolated by PCHIP; no extrapolation).
    Free,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum VerticalArg {
    /// b_T = 1.
    None,
    /// b_T = T/T_ref.
    Density,
}

/// The stem of `path` (`compound` where it has none).
fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "compound".into())
}

/// The last component of `path` ("" where it has none).
fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// `<stem>.<suffix>` beside `out`.
fn beside(out: &Path, suffix: &str) -> PathBuf {
    out.with_file_name(format!("{}.{suffix}", stem(out)))
}

/// The shift law's report line and its JSON.
fn law_report(built: &MasterCurveBuild, shift_path: &Path) -> (String, serde_json::Value) {
    let reference = built.options.reference_temperature;
    match &built.law {
        BuiltShift::Wlf(f) => (
            format!(
                "WLF          C1 = {:.4} ± {:.4}, C2 = {:.3} ± {:.3} K at Tref = {:.2} C (correlation {:.3}, reduced chi-square {:.3}, rms residual {:.4} decades)",
                f.wlf.c1, f.c1_standard_error, f.wlf.c2, f.c2_standard_error,
                reference - ZERO_CELSIUS, f.correlation, f.reduced_chi_square, f.rms_residual
            ),
            serde_json::json!({
                "law": "wlf",
                "c1": json_number(f.wlf.c1),
                "c1_standard_error": json_number(f.c1_standard_error),
                "c2_k": json_number(f.wlf.c2),
                "c2_standard_error_k": json_number(f.c2_standard_error),
                "correlation": json_number(f.correlation),
                "reduced_chi_square": json_number(f.reduced_chi_square),
                "rms_residual_decades": json_number(f.rms_residual),
            }),
        ),
        BuiltShift::Arrhenius(f) => {
            let (e, s) = (
                f.arrhenius.activation_energy,
                f.activation_energy_standard_error,
            );
            (
                format!(
                    "Arrhenius    Ea = {:.4} ± {:.4} eV ({:.2} ± {:.2} kJ/mol) at Tref = {:.2} C (reduced chi-square {:.3}, rms residual {:.4} decades)",
                    e / ELECTRON_VOLT, s / ELECTRON_VOLT,
                    e * units::AVOGADRO / 1e3, s * units::AVOGADRO / 1e3,
                    reference - ZERO_CELSIUS, f.reduced_chi_square, f.rms_residual
                ),
                serde_json::json!({
                    "law": "arrhenius",
                    "activation_energy_j": json_number(e),
                    "activation_energy_standard_error_j": json_number(s),
                    "reduced_chi_square": json_number(f.reduced_chi_square),
                    "rms_residual_decades": json_number(f.rms_residual),
                }),
            )
        }
        BuiltShift::Free => (
            format!(
                "free shift   {} measured log10 aT, anchored at Tref = {:.2} C, in {}",
                built.shifts.temperatures.len(),
                reference - ZERO_CELSIUS,
                shift_path.display()
            ),
            serde_json::json!({ "law": "free", "table": shift_path.display().to_string() }),
        ),
    }
}

pub fn build(args: BuildArgs) -> CliResult<()> {
    let sweeps_name = args.sweeps.display().to_string();
    let reference = units::parse(&args.reference_temperature, Kind::Temperature)
        .context("--reference-temperature")?;
    if !(args.phase_tolerance > 0.0 && args.phase_tolerance.is_finite()) {
        return fail("--phase-tolerance must be a positive number of degrees");
    }
    if args.points_per_decade == 0 || args.points_per_decade > 1000 {
        return fail("--points-per-decade must lie between 1 and 1000");
    }
    let master_path = beside(&args.out, "master.csv");
    let shift_path = beside(&args.out, "shift.csv");
    let mut outputs = vec![args.out.clone(), master_path.clone()];
    if args.shift == ShiftLaw::Free {
        outputs.push(shift_path.clone());
    }
    if !args.force {
        if let Some(p) = outputs.iter().find(|p| p.exists()) {
            return fail(format!(
                "{}: exists; use --force to replace it (or choose another --out)",
                p.display()
            ));
        }
    }

    let bytes = std::fs::read(&args.sweeps).context(&sweeps_name)?;
    let table = read_sweeps(&bytes, args.poisson_ratio).context(&sweeps_name)?;
    let options = SuperpositionOptions {
        reference_temperature: reference,
        vertical: match args.vertical_shift {
            VerticalArg::None => VerticalShiftRule::None,
            VerticalArg::Density => VerticalShiftRule::Density,
        },
        points_per_decade: args.points_per_decade,
        phase_tolerance_deg: args.phase_tolerance,
        smoothing: args.smooth.then(PronyFitOptions::default),
    };
    let law = match args.shift {
        ShiftLaw::Wlf => rubfric::fit::ShiftLaw::Wlf,
        ShiftLaw::Arrhenius => rubfric::fit::ShiftLaw::Arrhenius,
        ShiftLaw::Free => rubfric::fit::ShiftLaw::Free,
    };
    let built = build_master_curve(&table.sweeps, &options, law).map_err(|e| match e {
        FitError::BadParameter(m) => CliError(format!("--reference-temperature: {m}")),
        other => CliError(format!("{sweeps_name}: {other}")),
    })?;
    let shifts = &built.shifts;
    let temperatures = &shifts.temperatures;
    let applied = &built.log10_shift_factor;
    let curve = &built.curve;
    let omega = &curve.omega;
    let warnings = &built.warnings;
    let (law_line, law_json) = law_report(&built, &shift_path);

    // Files: the tables first, the TOML that names them last.
    write_atomic(&master_path, master_curve_csv(&built).as_bytes())?;
    if args.shift == ShiftLaw::Free {
        write_atomic(&shift_path, shift_table_csv(&built).as_bytes())?;
    }
    let name = args.name.clone().unwrap_or_else(|| stem(&args.out));
    let toml_text = compound_toml(
        &built,
        &name,
        &file_name(&args.sweeps),
        args.poisson_ratio,
        &file_name(&master_path),
        &file_name(&shift_path),
    );
    write_atomic(&args.out, toml_text.as_bytes())?;

    if args.json {
        let pairs: Vec<_> = shifts
            .pairs
            .iter()
            .map(|p| {
                serde_json::json!({
                    "lower_temperature_k": json_number(p.lower_temperature),
                    "upper_temperature_k": json_number(p.upper_temperature),
                    "log10_increment": json_number(p.log10_increment),
                    "standard_error": json_number(p.standard_error),
                    "rms_mismatch_decades": json_number(p.rms_mismatch),
                })
            })
            .collect();
        let v = serde_json::json!({
            "compound": args.out.display().to_string(),
            "master_curve": master_path.display().to_string(),
            "reference_temperature_k": json_number(reference),
            "temperatures_k": temperatures.iter().map(|&t| json_number(t)).collect::<Vec<_>>(),
            "log10_shift_factor": applied.iter().map(|&a| json_number(a)).collect::<Vec<_>>(),
            "pairs": pairs,
            "shift": law_json,
            "smoothing_rms_relative_residual": curve.smoothing_rms_residual.map(json_number),
            "warnings": warnings,
        });
        println!("{v}");
        return Ok(());
    }
    for w in warnings {
        eprintln!("warning: {w}");
    }
    println!(
        "sweeps       {} ({} temperatures, {:.2} C to {:.2} C)",
        sweeps_name,
        temperatures.len(),
        temperatures[0] - ZERO_CELSIUS,
        temperatures[temperatures.len() - 1] - ZERO_CELSIUS
    );
    println!("{law_line}");
    println!();
    println!(
        "{:>10} {:>14} {:>18} {:>12}",
        "T_C", "log10_aT", "pair_increment", "std_error"
    );
    for (i, t) in temperatures.iter().enumerate() {
        match shifts.pairs.get(i) {
            Some(p) => println!(
                "{:>10.2} {:>14.4} {:>18.4} {:>12.4}",
                t - ZERO_CELSIUS,
                applied[i] + 0.0,
                p.log10_increment,
                p.standard_error
            ),
            None => println!("{:>10.2} {:>14.4}", t - ZERO_CELSIUS, applied[i] + 0.0),
        }
    }
    println!(
        "\nmaster curve {} points, {:.3e} to {:.3e} Hz at Tref, in {}",
        omega.len(),
        omega[0] / std::f64::consts::TAU,
        omega[omega.len() - 1] / std::f64::consts::TAU,
        master_path.display()
    );
    if let Some(r) = curve.smoothing_rms_residual {
        println!(
            "smoothing    Prony fit to all shifted points, rms relative residual {:.2} %",
            100.0 * r
        );
    }
    println!("compound     {}", args.out.display());
    Ok(())
}
