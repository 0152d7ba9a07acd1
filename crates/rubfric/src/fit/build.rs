//! The whole master-curve construction of `rubfric material build` (and of
//! `rubfric.build_master_curve` in Python): the van Gurp-Palmen check, the pairwise
//! horizontal shifts, the shift law fitted to them (or the measured shifts themselves,
//! anchored at `T_ref`), the superposed curve and the warnings where superposition may not
//! hold. One function, so that every front end builds the same compound from the same
//! sweeps; the files it leads to are written by [`crate::io::calibrated`].

use super::{
    check_van_gurp_palmen, fit_arrhenius, fit_wlf, pairwise_shifts, superpose, ArrheniusFit,
    FitError, HorizontalShifts, IsothermalSweep, PhaseAngleCheck, SuperposedCurve,
    SuperpositionOptions, WlfFit,
};
use crate::material::ShiftFactor;
use crate::numerics::interpolation::Pchip;
use crate::units::ZERO_CELSIUS;

/// The law of the horizontal shift written into the compound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShiftLaw {
    /// Williams-Landel-Ferry fitted to the shifts ([`fit_wlf`]).
    Wlf,
    /// Arrhenius fitted to the shifts ([`fit_arrhenius`]).
    Arrhenius,
    /// The measured (chained) shifts as a table, anchored at `T_ref` by the PCHIP the
    /// table is read with; `T_ref` must lie inside the measured temperatures.
    Free,
}

/// The shift law as built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BuiltShift {
    Wlf(WlfFit),
    Arrhenius(ArrheniusFit),
    /// The measured shifts ([`MasterCurveBuild::log10_shift_factor`]) are the law.
    Free,
}

/// A master curve built from isothermal sweeps.
#[derive(Debug, Clone, PartialEq)]
pub struct MasterCurveBuild {
    /// The options it was built with (reference temperature, vertical shift, grid, ...).
    pub options: SuperpositionOptions,
    /// The measured pairwise shifts and their chained sum.
    pub shifts: HorizontalShifts,
    /// The law (with its standard errors) fitted to them.
    pub law: BuiltShift,
    /// `log₁₀ a_T` applied to each sweep (at `shifts.temperatures`): the law's value, or
    /// the anchored measured shift for [`ShiftLaw::Free`].
    pub log10_shift_factor: Vec<f64>,
    /// The master curve at `T_ref`.
    pub curve: SuperposedCurve,
    /// The van Gurp-Palmen comparison of neighbouring branches.
    pub checks: Vec<PhaseAngleCheck>,
    /// Temperatures (K) whose branch is off its neighbours'.
    pub flagged: Vec<f64>,
    /// Where time-temperature superposition may not hold, in words (one line each).
    pub warnings: Vec<String>,
}

/// Builds the master curve of `sweeps` at `options.reference_temperature` with the shift
/// `law`. Errors: [`FitError::BadParameter`] for options it cannot take (a reference
/// temperature that is not a positive temperature or lies outside the measured ones for a
/// free shift, a phase tolerance that is not a positive number of degrees, a grid of
/// other than 1 to 1000 points per decade); the others as [`pairwise_shifts`], the law's
/// fit and [`superpose`] give them.
pub fn build_master_curve(
    sweeps: &[IsothermalSweep],
    options: &SuperpositionOptions,
    law: ShiftLaw,
) -> Result<MasterCurveBuild, FitError> {
    let reference = options.reference_temperature;
    if !(reference > 0.0 && reference.is_finite()) {
        return Err(FitError::BadParameter(format!(
            "the reference temperature must be a positive absolute temperature, got {reference} K"
        )));
    }
    if !(options.phase_tolerance_deg > 0.0 && options.phase_tolerance_deg.is_finite()) {
        return Err(FitError::BadParameter(
            "the phase tolerance must be a positive number of degrees".into(),
        ));
    }
    if options.points_per_decade == 0 || options.points_per_decade > 1000 {
        return Err(FitError::BadParameter(
            "the points per decade must lie between 1 and 1000".into(),
        ));
    }
    let (checks, flagged) = check_van_gurp_palmen(sweeps, options)?;
    let shifts = pairwise_shifts(sweeps, options)?;
    let temperatures = &shifts.temperatures;
    let at_temperatures = |f: &dyn ShiftFactor| {
        temperatures
            .iter()
            .map(|&t| f.log10_shift_factor(t))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| FitError::BadData(e.to_string()))
    };
    let (built, applied) = match law {
        ShiftLaw::Wlf => {
            let f = fit_wlf(&shifts.all_pairs, reference)?;
            let applied = at_temperatures(&f.wlf)?;
            (BuiltShift::Wlf(f), applied)
        }
        ShiftLaw::Arrhenius => {
            let f = fit_arrhenius(&shifts.all_pairs, reference)?;
            let applied = at_temperatures(&f.arrhenius)?;
            (BuiltShift::Arrhenius(f), applied)
        }
        ShiftLaw::Free => {
            let (lo, hi) = (temperatures[0], temperatures[temperatures.len() - 1]);
            if reference < lo || reference > hi {
                return Err(FitError::BadParameter(format!(
                    "a free (tabulated) shift needs the reference inside the measured temperatures ({:.2} C to {:.2} C)",
                    lo - ZERO_CELSIUS, hi - ZERO_CELSIUS
                )));
            }
            // anchor the chained shifts at T_ref by the same PCHIP the table is read with
            let chain = Pchip::new(temperatures.clone(), shifts.chained.clone())
                .map_err(|e| FitError::BadData(e.to_string()))?;
            let offset = chain.eval(reference);
            let applied: Vec<f64> = shifts.chained.iter().map(|a| a - offset).collect();
            (BuiltShift::Free, applied)
        }
    };
    let curve = superpose(sweeps, &applied, options)?;

    let mut warnings = Vec::new();
    for c in checks.iter().filter(|c| !c.passes) {
        warnings.push(match c.rms_difference_deg {
            Some(d) => format!(
                "van Gurp-Palmen: the phase-angle branches at {:.2} C and {:.2} C differ by {d:.2} deg rms ({} points; tolerance {} deg): time-temperature superposition may not hold there",
                c.lower_temperature - ZERO_CELSIUS, c.upper_temperature - ZERO_CELSIUS, c.compared, options.phase_tolerance_deg
            ),
            None => format!(
                "van Gurp-Palmen: the phase-angle branches at {:.2} C and {:.2} C do not overlap in |E*|: superposition between them is not checked",
                c.lower_temperature - ZERO_CELSIUS, c.upper_temperature - ZERO_CELSIUS
            ),
        });
    }
    for t in &flagged {
        warnings.push(format!(
            "van Gurp-Palmen: the sweep at {:.2} C is off the branches of its neighbours; check it (or leave it out)",
            t - ZERO_CELSIUS
        ));
    }
    Ok(MasterCurveBuild {
        options: *options,
        shifts,
        law: built,
        log10_shift_factor: applied,
        curve,
        checks,
        flagged,
        warnings,
    })
}
