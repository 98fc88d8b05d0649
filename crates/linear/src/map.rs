//! The stability map over a trim grid, and the eigenvalues along the level-flight line.
use crate::linearize::linearize;
use crate::modes::{modes, Mode, ModeKind, Regime};
use crate::LinearError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use tailsit_dynamics::Dynamics;
use tailsit_trim::grid::GridPoint;
use tailsit_trim::{trim_family, Margins, TrimGrid, TrimSettings};

/// The least stable mode at one grid point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StabilityPoint {
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Flight-path angle, deg.
    pub gamma_deg: f64,
    /// Whether the trim is feasible (only feasible points are linearised).
    pub feasible: bool,
    /// Largest real part over the modes (the neutral altitude mode left out), 1/s; NaN
    /// where not linearised.
    pub max_real_1_s: f64,
    /// Imaginary part of that eigenvalue, rad/s (0 for a real mode; NaN where not
    /// linearised).
    pub least_stable_imag_rad_s: f64,
    /// The kind of the least stable mode.
    pub least_stable: Option<ModeKind>,
    /// Number of unstable modes (a pair counted once).
    pub unstable_modes: usize,
    /// The regime the modes were named in.
    pub regime: Option<Regime>,
}

impl StabilityPoint {
    fn empty(p: &GridPoint) -> Self {
        StabilityPoint {
            airspeed_m_s: p.trim.airspeed_m_s,
            gamma_deg: p.trim.gamma_rad.to_degrees(),
            feasible: p.feasible(),
            max_real_1_s: f64::NAN,
            least_stable_imag_rad_s: f64::NAN,
            least_stable: None,
            unstable_modes: 0,
            regime: None,
        }
    }
}

/// The least stable mode (the neutral altitude integrator left out).
pub fn least_stable(ms: &[Mode]) -> Option<&Mode> {
    ms.iter()
        .filter(|m| m.kind != ModeKind::AltitudeNeutral)
        .max_by(|a, b| a.real_1_s.total_cmp(&b.real_1_s))
}

/// A stability map: one [`StabilityPoint`] per grid point, row-major as the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityMap {
    /// Points in the grid's order.
    pub points: Vec<StabilityPoint>,
    /// Feasible points whose linearisation or eigen-decomposition failed.
    pub failed: usize,
}

impl StabilityMap {
    /// Linearised points.
    pub fn linearised(&self) -> impl Iterator<Item = &StabilityPoint> {
        self.points.iter().filter(|p| p.max_real_1_s.is_finite())
    }
    /// Linearised points with at least one unstable mode.
    pub fn unstable_count(&self) -> usize {
        self.linearised().filter(|p| p.unstable_modes > 0).count()
    }
}

/// Linearises every feasible point of a solved grid (in parallel) and keeps its least
/// stable mode.
pub fn stability_map(model: &dyn Dynamics, grid: &TrimGrid) -> StabilityMap {
    let points: Vec<(StabilityPoint, bool)> = grid
        .points
        .par_iter()
        .map(|gp| {
            let mut sp = StabilityPoint::empty(gp);
            if !gp.feasible() {
                return (sp, false);
            }
            let Ok(ms) = linearize(model, &gp.trim).and_then(|lm| {
                let r = Regime::of(&lm);
                modes(&lm).map(|m| (m, r))
            }) else {
                return (sp, true);
            };
            let (ms, regime) = ms;
            if let Some(l) = least_stable(&ms) {
                sp.max_real_1_s = l.real_1_s;
                sp.least_stable_imag_rad_s = l.imag_rad_s;
                sp.least_stable = Some(l.kind);
            }
            sp.unstable_modes = ms
                .iter()
                .filter(|m| m.kind != ModeKind::AltitudeNeutral && m.unstable())
                .count();
            sp.regime = Some(regime);
            (sp, false)
        })
        .collect();
    let failed = points.iter().filter(|p| p.1).count();
    StabilityMap {
        points: points.into_iter().map(|p| p.0).collect(),
        failed,
    }
}

/// One point of the level-flight line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LocusPoint {
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Whether the level trim converged and is feasible.
    pub feasible: bool,
    /// The regime.
    pub regime: Option<Regime>,
    /// The modes (empty where the trim failed).
    pub modes: Vec<Mode>,
}

/// The modes along the level-flight line (gamma = 0) from hover to `airspeed_max_m_s`,
/// on the trim family's steps (`tailsit_trim::grid::CONTINUATION_STEP_M_S`).
pub fn level_locus(
    model: &dyn Dynamics,
    airspeed_max_m_s: f64,
    ts: &TrimSettings,
) -> Result<Vec<LocusPoint>, LinearError> {
    if !(0.0..=100.0).contains(&airspeed_max_m_s) {
        return Err(LinearError::Input(format!(
            "the level-flight line's top airspeed {airspeed_max_m_s} m/s must be in 0..100"
        )));
    }
    let family = trim_family(model, airspeed_max_m_s, 0.0, ts);
    Ok(family
        .par_iter()
        .map(|p| {
            let feasible = p.converged() && Margins::at(model, p).feasible();
            let lm = linearize(model, p).ok();
            let regime = lm.as_ref().map(Regime::of);
            let ms = lm.and_then(|m| modes(&m).ok()).unwrap_or_default();
            LocusPoint {
                airspeed_m_s: p.airspeed_m_s,
                feasible,
                regime,
                modes: ms,
            }
        })
        .collect())
}
