//! Hover and vertical descent over a point in a steady wind.
//!
//! The model's states are air-relative, so a steady uniform wind changes only the
//! ground track (see `tailsit_dynamics::wind`): to hover over a point in a headwind
//! `w` the vehicle trims at airspeed `w` in level flight; to descend vertically over
//! the ground at `d` m/s it trims at airspeed `sqrt(w^2 + d^2)` and flight-path angle
//! `-atan2(d, w)`. The vehicle turns into the wind (longitudinal model: the headwind
//! is the only horizontal case). The paper's claim for slats is about exactly this:
//! "wind speeds greater than 4 m/s are not rare", so the vehicle must hover and
//! descend in wind.
use crate::constraints::{ConstraintKind, Margins};
use crate::grid::trim_from_hover;
use crate::solver::TrimSettings;
use serde::{Deserialize, Serialize};
use tailsit_dynamics::Dynamics;

/// Hover or vertical descent in one steady headwind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindPoint {
    /// Headwind, m/s.
    pub headwind_m_s: f64,
    /// Descent rate over the ground, m/s (0 = hover).
    pub descent_rate_m_s: f64,
    /// The air-relative airspeed of the trim, m/s.
    pub airspeed_m_s: f64,
    /// The air-relative flight-path angle, deg.
    pub gamma_deg: f64,
    /// Whether the trim converged and is feasible.
    pub feasible: bool,
    /// The limiting constraint (the most violated when infeasible).
    pub limiting: Option<ConstraintKind>,
}

/// The trim that holds position (or descends vertically at `descent_rate_m_s`) in a
/// steady headwind, and whether it is feasible.
pub fn hover_in_wind(
    model: &dyn Dynamics,
    headwind_m_s: f64,
    descent_rate_m_s: f64,
    ts: &TrimSettings,
) -> WindPoint {
    let v = headwind_m_s.hypot(descent_rate_m_s);
    let g = if descent_rate_m_s == 0.0 {
        0.0
    } else {
        -(descent_rate_m_s.atan2(headwind_m_s))
    };
    let p = trim_from_hover(model, v, g, ts);
    let m = Margins::at(model, &p);
    WindPoint {
        headwind_m_s,
        descent_rate_m_s,
        airspeed_m_s: v,
        gamma_deg: g.to_degrees(),
        feasible: p.converged() && m.feasible(),
        limiting: p.converged().then(|| m.limiting()),
    }
}

/// The largest steady headwind up to which hover (or vertical descent) stays feasible.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindLimit {
    /// Descent rate over the ground, m/s (0 = hover).
    pub descent_rate_m_s: f64,
    /// Largest headwind of the step grid up to which every step is feasible, m/s (NaN if
    /// not even calm air is).
    pub largest_wind_m_s: f64,
    /// The constraint that ends it (None if it holds up to the searched maximum).
    pub limited_by: Option<ConstraintKind>,
    /// Bands of infeasible winds inside the searched range, m/s (first and last step).
    pub infeasible_bands_m_s: Vec<[f64; 2]>,
    /// Every point.
    pub points: Vec<WindPoint>,
}

/// [`WindLimit`] for each descent rate, headwinds `0, step, ..., max_wind_m_s`.
pub fn wind_limits(
    model: &dyn Dynamics,
    descent_rates_m_s: &[f64],
    max_wind_m_s: f64,
    step_m_s: f64,
    ts: &TrimSettings,
) -> Vec<WindLimit> {
    use rayon::prelude::*;
    let n = if step_m_s > 0.0 && max_wind_m_s.is_finite() && max_wind_m_s >= 0.0 {
        (max_wind_m_s / step_m_s).round() as usize
    } else {
        0
    };
    descent_rates_m_s
        .iter()
        .map(|&d| {
            let points: Vec<WindPoint> = (0..=n)
                .into_par_iter()
                .map(|k| hover_in_wind(model, k as f64 * step_m_s, d, ts))
                .collect();
            let first_bad = points.iter().position(|p| !p.feasible);
            let largest = match first_bad {
                Some(0) => f64::NAN,
                Some(i) => points[i - 1].headwind_m_s,
                None => points.last().map(|p| p.headwind_m_s).unwrap_or(f64::NAN),
            };
            let mut bands: Vec<[f64; 2]> = Vec::new();
            for p in points.iter().filter(|p| !p.feasible) {
                match bands.last_mut() {
                    Some(b) if (p.headwind_m_s - b[1] - step_m_s).abs() < 1e-9 => {
                        b[1] = p.headwind_m_s
                    }
                    _ => bands.push([p.headwind_m_s; 2]),
                }
            }
            WindLimit {
                descent_rate_m_s: d,
                largest_wind_m_s: largest,
                limited_by: first_bad.and_then(|i| points[i].limiting),
                infeasible_bands_m_s: bands,
                points,
            }
        })
        .collect()
}
