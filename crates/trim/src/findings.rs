//! Measures of the paper's trim findings on a solved grid (used by the findings
//! tests and by `tailsit reproduce`).
use crate::grid::TrimGrid;

/// Lowest feasible gamma within [-30, 0] deg per airspeed (None: no shallow descent or
/// level trim at that airspeed).
pub fn shallow_gamma_min(g: &TrimGrid) -> Vec<(f64, Option<f64>)> {
    let s = g.settings;
    (0..s.n_airspeed())
        .map(|i| {
            let gm = (0..s.n_gamma())
                .filter(|&j| (-30.0..=0.0).contains(&s.gamma(j)) && g.at(i, j).feasible())
                .map(|j| s.gamma(j))
                .next();
            (s.airspeed(i), gm)
        })
        .collect()
}

/// Airspeeds (m/s) at which neither level flight nor any descent down to -30 deg is feasible:
/// the stall band of Fig. 2.
pub fn stall_band(g: &TrimGrid) -> Vec<f64> {
    shallow_gamma_min(g)
        .into_iter()
        .filter(|(_, gm)| gm.is_none())
        .map(|(v, _)| v)
        .collect()
}

/// Mean over the airspeeds of `band` of the lowest feasible gamma (deg) of a grid: the
/// lowest one >= -30 deg, else the lowest positive one, else 90. Lower is better; the
/// difference between two configurations measures how far the stall line moved.
pub fn band_score(g: &TrimGrid, band: &[f64]) -> f64 {
    let m = shallow_gamma_min(g);
    let s = g.settings;
    let vals: Vec<f64> = band
        .iter()
        .filter_map(|v| m.iter().position(|(vv, _)| (vv - v).abs() < 1e-9))
        .map(|i| {
            m[i].1.unwrap_or_else(|| {
                (0..s.n_gamma())
                    .filter(|&j| s.gamma(j) > 0.0 && g.at(i, j).feasible())
                    .map(|j| s.gamma(j))
                    .next()
                    .unwrap_or(90.0)
            })
        })
        .collect();
    vals.iter().sum::<f64>() / vals.len().max(1) as f64
}

/// Smallest over airspeeds >= `v_from` of the largest feasible descent rate (m/s), and
/// where; an airspeed with no feasible trim counts as minus infinity.
pub fn min_descent_from(g: &TrimGrid, v_from: f64) -> (f64, f64) {
    let mut best = (f64::INFINITY, f64::NAN);
    for r in g.envelope().iter().filter(|r| r.airspeed_m_s >= v_from) {
        let rate = if r.max_descent_rate_m_s.is_nan() {
            f64::NEG_INFINITY
        } else {
            r.max_descent_rate_m_s
        };
        if rate < best.0 {
            best = (rate, r.airspeed_m_s);
        }
    }
    best
}

/// Whether the feasible set connects hover (airspeed row 0) to level flight at `speed`.
pub fn connected_hover_to_level(g: &TrimGrid, speed: f64) -> bool {
    let s = g.settings;
    let (nv, ng) = (s.n_airspeed(), s.n_gamma());
    let mut seen = vec![false; nv * ng];
    let mut stack: Vec<(usize, usize)> = (0..ng)
        .filter(|&j| g.at(0, j).feasible())
        .map(|j| (0, j))
        .collect();
    while let Some((i, j)) = stack.pop() {
        if seen[i * ng + j] {
            continue;
        }
        seen[i * ng + j] = true;
        for (a, b) in [
            (i.wrapping_sub(1), j),
            (i + 1, j),
            (i, j.wrapping_sub(1)),
            (i, j + 1),
        ] {
            if a < nv && b < ng && !seen[a * ng + b] && g.at(a, b).feasible() {
                stack.push((a, b));
            }
        }
    }
    let i = ((speed - s.airspeed_m_s[0]) / s.airspeed_step_m_s).round() as usize;
    let j = (0..ng)
        .min_by(|a, b| s.gamma(*a).abs().total_cmp(&s.gamma(*b).abs()))
        .unwrap_or(0);
    i < nv && seen[i * ng + j]
}
