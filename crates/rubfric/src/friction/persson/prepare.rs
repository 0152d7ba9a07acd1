//! Preparing the Persson model: the options checked, the cut-offs, the wavevector grid,
//! `q³C(q)` at its nodes and the angular tables or integrals of the spectrum.

use super::anisotropic::{AngularRule, DirectionalIntegrals};
use super::flash_march::FlashPlan;
use super::grid::ScaleGrid;
use super::isothermal::{isothermal_heads, IsothermalGrid};
use super::model::{FastPath, PerssonModel, Spectrum};
use super::options::{AdhesionChoice, Correction, PerssonOptions, UpperCutoff};
use super::tables::{AngularTables, TableOptions};
use crate::friction::shear::ShearLaw;
use crate::friction::FrictionError;
use crate::material::{Compound, ModulusModel, ThermalProperties};
use crate::surface::anisotropic::{AngularMean, AnisotropicPsd};
use crate::surface::IsotropicPsd;
use std::sync::Arc;

/// Grid density factor of [`PerssonModel::anisotropic`]: the directional integrals vary
/// faster with `q` than the isotropic ones (the jumps of `C(q, φ)` in angle move with `q`).
pub const ANISOTROPIC_GRID_FACTOR: f64 = 2.0;

fn bad(name: &str, value: f64, reason: &str) -> FrictionError {
    FrictionError::BadParameter {
        name: name.to_string(),
        value,
        reason: reason.to_string(),
    }
}

/// What both constructors share: validated options, the grid, the cut-off, the shear law.
pub(super) struct Prepared {
    grid: ScaleGrid,
    upper_cutoff: f64,
    shear: ShearLaw,
    thermal: Option<ThermalProperties>,
    flash_plan: Option<FlashPlan>,
}

impl Prepared {
    /// Validates `options` for `compound` and builds the grid on the support of `psd` (the
    /// spectrum or its angular mean), with segment edges at `breakpoints`.
    fn new(
        compound: &Compound,
        psd: &dyn IsotropicPsd,
        options: &PerssonOptions,
        breakpoints: &[f64],
    ) -> Result<Self, FrictionError> {
        let (mut q_low, q_high) = psd.support();
        if let Some(q0) = options.lower_cutoff {
            if !(q0 > 0.0 && q0 < q_high) {
                return Err(bad(
                    "q0",
                    q0,
                    "must be positive and below the spectrum's last wavevector",
                ));
            }
            q_low = q_low.max(q0);
        }
        let upper_cutoff = match options.upper_cutoff {
            UpperCutoff::Spectrum => q_high,
            UpperCutoff::Wavevector(q1) => {
                if !(q1 > q_low && q1 <= q_high * (1.0 + 1e-12)) {
                    return Err(bad(
                        "q1",
                        q1,
                        &format!("must lie in the spectrum's range ({q_low:e}, {q_high:e}] rad/m"),
                    ));
                }
                q1.min(q_high)
            }
            UpperCutoff::RmsSlope(slope) => {
                if !(slope > 0.0 && slope.is_finite()) {
                    return Err(bad("rms slope", slope, "must be positive"));
                }
                let total = psd.moment_between(2, q_low, q_high).sqrt();
                if total < slope {
                    return Err(bad(
                        "rms slope",
                        slope,
                        &format!(
                            "exceeds the rms slope {total:.4} of the whole spectrum; give q1 or a spectrum that extends further"
                        ),
                    ));
                }
                let f = |q1: f64| psd.moment_between(2, q_low, q1).sqrt() - slope;
                crate::numerics::roots::brent_log(f, q_low * (1.0 + 1e-9), q_high, 0)
                    .map_err(|e| FrictionError::Numerics(format!("rms-slope cut-off: {e}")))?
            }
        };
        if let Correction::Linear { gamma } = options.correction {
            if !(gamma > 0.0 && gamma <= 1.0) {
                return Err(bad("gamma", gamma, "must lie in (0, 1]"));
            }
        }
        let thermal = compound.thermal().copied();
        if let Some(f) = options.flash {
            if thermal.is_none() {
                return Err(FrictionError::MissingInput(format!(
                    "flash heating needs the compound's [thermal] constants (compound '{}')",
                    compound.name()
                )));
            }
            if !(f.dwell_factor > 0.0 && f.tolerance > 0.0) {
                return Err(bad(
                    "dwell factor",
                    f.dwell_factor,
                    "and tolerance must be positive",
                ));
            }
        }
        let shear = match options.adhesion {
            AdhesionChoice::None => ShearLaw::None,
            AdhesionChoice::Persson => {
                ShearLaw::Persson(compound.adhesion().persson.ok_or_else(|| {
                    FrictionError::MissingInput(format!(
                        "adhesion 'persson' needs [adhesion.persson] in compound '{}'",
                        compound.name()
                    ))
                })?)
            }
            AdhesionChoice::Kluppel => ShearLaw::kluppel(
                compound.adhesion().kluppel.ok_or_else(|| {
                    FrictionError::MissingInput(format!(
                        "adhesion 'kluppel' needs [adhesion.kluppel] in compound '{}'",
                        compound.name()
                    ))
                })?,
                compound,
            ),
        };
        let grid = ScaleGrid::new(q_low, upper_cutoff, breakpoints, options.grid);
        let flash_plan = options.flash.map(|_| FlashPlan::new(&grid));
        Ok(Self {
            grid,
            upper_cutoff,
            shear,
            thermal,
            flash_plan,
        })
    }

    fn into_model(
        self,
        compound: Compound,
        options: PerssonOptions,
        q3c: Vec<f64>,
        spectrum: Spectrum,
    ) -> PerssonModel {
        PerssonModel {
            fast_path: FastPath::choose(&spectrum, &options),
            compound,
            options,
            grid: self.grid,
            q3c,
            spectrum,
            shear: self.shear,
            thermal: self.thermal,
            upper_cutoff: self.upper_cutoff,
            flash_plan: self.flash_plan,
        }
    }
}

/// Segment edges of the wavevector grid for an anisotropic spectrum: the breakpoints of its
/// angular mean, each with a geometric cluster `q_b (1 ± 4^{−k})`, k = 1..6, on both sides.
///
/// Where a cut-off of `C(q, φ)` crosses the circle `|q| = q_b` tangentially, directions enter
/// or leave the support as `√|q − q_b|`, so the integrands have square-root singularities in
/// their derivative there; a uniform grid then converges only as `h^{3/2}`, and the clusters
/// restore the rule's order.
pub(super) fn graded_breakpoints(psd: &dyn AnisotropicPsd) -> Vec<f64> {
    let mut edges = Vec::new();
    let (_, end) = psd.radial_support();
    for b in psd.breakpoints() {
        edges.push(b);
        for k in 1..=6 {
            let f = 4f64.powi(-k);
            edges.extend([b * (1.0 - f), b * (1.0 + f)]);
        }
    }
    // the far end of the support is a breakpoint of the same kind
    edges.extend((1..=6).map(|k| end * (1.0 - 4f64.powi(-k))));
    edges.sort_by(f64::total_cmp);
    edges
}

/// `q³ C(q)` at the nodes of `grid`, or `q³` without a spectrum.
pub(super) fn q3c(grid: &ScaleGrid, psd: Option<&dyn IsotropicPsd>) -> Vec<f64> {
    grid.wavevectors()
        .iter()
        .map(|&q| q * q * q * psd.map_or(1.0, |p| p.psd(q)))
        .collect()
}

impl PerssonModel {
    /// Prepares the model: the wavevector grid, `q³C(q)` at its nodes and the angular tables.
    pub fn new(
        compound: Compound,
        psd: Arc<dyn IsotropicPsd>,
        options: PerssonOptions,
    ) -> Result<Self, FrictionError> {
        Self::with_tables(compound, psd, options, AngularTables::new)
    }

    /// [`Self::new`] with the angular tables from `tables`, called once the options are
    /// checked, with the compound's modulus model and `options.tables` (the catalog entry's
    /// builder passes tables it keeps from an earlier preparation).
    pub(super) fn with_tables(
        compound: Compound,
        psd: Arc<dyn IsotropicPsd>,
        options: PerssonOptions,
        tables: impl FnOnce(&dyn ModulusModel, TableOptions) -> Result<AngularTables, FrictionError>,
    ) -> Result<Self, FrictionError> {
        let prepared = Prepared::new(&compound, psd.as_ref(), &options, &psd.breakpoints())?;
        let tables = tables(compound.modulus_model(), options.tables)?;
        let q3c = q3c(&prepared.grid, Some(psd.as_ref()));
        let isothermal = IsothermalGrid {
            heads: isothermal_heads(&prepared.grid, psd.as_ref()),
            positions: (prepared.grid.ln_wavevectors().iter())
                .map(|&ln_q| tables.position(ln_q))
                .collect(),
        };
        let spectrum = Spectrum::Isotropic {
            psd,
            tables,
            isothermal,
        };
        Ok(prepared.into_model(compound, options, q3c, spectrum))
    }

    /// Prepares the model for an anisotropic spectrum `C(q, φ)`, sliding at angle
    /// `direction` (rad) from the surface's x axis (Carbone, Lorenz, Persson, Eur. Phys. J. E
    /// 29, 275 (2009), Eqs. (3)-(6); [`super::anisotropic`]).
    ///
    /// The grid has [`ANISOTROPIC_GRID_FACTOR`] times the points per decade of
    /// `options.grid`, and extra segment edges clustered at the breakpoints of the angular
    /// mean (see `graded_breakpoints`).
    pub fn anisotropic(
        compound: Compound,
        psd: Arc<dyn AnisotropicPsd>,
        direction: f64,
        options: PerssonOptions,
    ) -> Result<Self, FrictionError> {
        let mean = AngularMean(psd.clone());
        let mut options = options;
        options.grid.points_per_decade *= ANISOTROPIC_GRID_FACTOR;
        let breakpoints = graded_breakpoints(psd.as_ref());
        let prepared = Prepared::new(&compound, &mean, &options, &breakpoints)?;
        let integrals = DirectionalIntegrals::new(
            AngularRule::default(),
            psd.as_ref(),
            direction,
            prepared.grid.wavevectors(),
            compound.modulus_model(),
            true,
        )?;
        let q3c = q3c(&prepared.grid, None);
        let spectrum = Spectrum::Anisotropic {
            psd,
            direction,
            integrals,
        };
        Ok(prepared.into_model(compound, options, q3c, spectrum))
    }
}
