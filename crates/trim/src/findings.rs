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

/// Smallest over airspeeds in `v_from..=v_to` (m/s, 1e-9 m/s slack) of the largest
/// feasible descent rate (m/s), and where; an airspeed with no feasible trim counts as
/// minus infinity.
pub fn min_descent_between(g: &TrimGrid, v_from: f64, v_to: f64) -> (f64, f64) {
    let mut best = (f64::INFINITY, f64::NAN);
    for r in g
        .envelope()
        .iter()
        .filter(|r| r.airspeed_m_s >= v_from - 1e-9 && r.airspeed_m_s <= v_to + 1e-9)
    {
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

/// A verdict on one of the paper's findings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The vehicle shows it.
    Reproduced,
    /// Some of it.
    Partly,
    /// Not shown.
    NotReproduced,
}

impl Verdict {
    /// The verdict as written in reports.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Partly => "partly reproduced",
            Verdict::NotReproduced => "not reproduced",
        }
    }
}

/// A finding judged: the verdict and the measured figure it rests on.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// The verdict.
    pub verdict: Verdict,
    /// What was measured, in words with units.
    pub measured: String,
}

/// The paper's words for the eight findings, in short (finding `n` is `PAPER[n - 1]`).
pub const PAPER: [&str; 8] = [
    "clean: feasible trims continuous from hover to horizontal flight",
    "clean: for V of about 4 to 8 m/s a positive flight-path angle is needed to avoid immersed-wing stall",
    "flaps: a small improvement only",
    "slats, flaps+slats: a descent rate over 2 m/s feasible over the entire airspeed region",
    "flaps+slats: about the same as slats",
    "outbound, fastest: a level transition at high throttle without high-lift devices",
    "inbound, fastest: the vehicle pitches up and climbs",
    "inbound, flat: clean and flaps climb (less than fastest), slats and flaps+slats need not",
];

// The verdict rules below were written from the paper's words (quoted in each doc
// comment) before the corrected models of issue 16 were run, and are not to be
// changed to make a result pass.

/// Airspeeds (m/s, V > 0) at which trims are feasible but only with a positive
/// flight-path angle (no feasible level flight or descent at any gamma): the band of
/// Fig. 2 where "a positive value of gamma is needed".
pub fn positive_gamma_band(g: &TrimGrid) -> Vec<f64> {
    g.envelope()
        .iter()
        .filter(|r| r.airspeed_m_s > 0.0 && r.gamma_min_deg > 0.0)
        .map(|r| r.airspeed_m_s)
        .collect()
}

/// Finding 1, "feasible trimmed flight conditions exist continuously from hover to
/// horizontal flight": reproduced when the feasible set connects hover to level
/// flight at 16 m/s (the forward-flight speed of the transitions).
pub fn finding1_continuous_from_hover(clean: &TrimGrid) -> Judged {
    let ok = connected_hover_to_level(clean, 16.0);
    Judged {
        verdict: if ok {
            Verdict::Reproduced
        } else {
            Verdict::NotReproduced
        },
        measured: format!(
            "feasible set connects hover to level flight at 16 m/s: {}",
            if ok { "yes" } else { "no" }
        ),
    }
}

/// Finding 2, "if V ranges from approximately 4 to 8 m/s, a positive value of gamma is
/// needed to avoid stalling the immersed wing": the [`positive_gamma_band`] of the
/// clean grid. Reproduced when it exists, its ends lie within 1 m/s of 4 and 8 m/s,
/// and immersed-wing stall limits the lowest feasible gamma at no fewer than half of
/// its airspeeds; partly when such a stall-limited band exists with other ends; not
/// reproduced otherwise.
pub fn finding2_stall_band(clean: &TrimGrid) -> Judged {
    let band = positive_gamma_band(clean);
    if band.is_empty() {
        return Judged {
            verdict: Verdict::NotReproduced,
            measured: "level flight or descent is feasible at every airspeed".into(),
        };
    }
    let (lo, hi) = (band[0], band[band.len() - 1]);
    let env = clean.envelope();
    let stalled = env
        .iter()
        .filter(|r| band.contains(&r.airspeed_m_s))
        .filter(|r| r.limiting_low == Some(crate::ConstraintKind::ImmersedWingStall))
        .count();
    let stall_limited = 2 * stalled >= band.len();
    let ends = (lo - 4.0).abs() <= 1.0 && (hi - 8.0).abs() <= 1.0;
    Judged {
        verdict: match (stall_limited, ends) {
            (true, true) => Verdict::Reproduced,
            (true, false) => Verdict::Partly,
            _ => Verdict::NotReproduced,
        },
        measured: format!(
            "a positive flight-path angle is needed for V = {lo}..{hi} m/s ({} airspeeds; immersed-wing stall limits {stalled} of them)",
            band.len()
        ),
    }
}

/// Finding 3, flaps: "the constraint line for the stall shifts slightly toward the
/// negative direction of gamma ... the improvement is not significant", against slats
/// whose line "shifts considerably". Shift = fall of the mean lowest feasible gamma
/// over the clean band ([`band_score`]). Reproduced when the flaps' shift is positive
/// and less than half of the slats'; partly when positive but not that small; not
/// reproduced when flaps do not move the line down.
pub fn finding3_flaps_small(clean: &TrimGrid, flaps: &TrimGrid, slats: &TrimGrid) -> Judged {
    let band = positive_gamma_band(clean);
    let (sc, sf, ss) = (
        band_score(clean, &band),
        band_score(flaps, &band),
        band_score(slats, &band),
    );
    let (shift_f, shift_s) = (sc - sf, sc - ss);
    Judged {
        verdict: if shift_f > 0.0 && shift_f < 0.5 * shift_s {
            Verdict::Reproduced
        } else if shift_f > 0.0 {
            Verdict::Partly
        } else {
            Verdict::NotReproduced
        },
        measured: format!(
            "stall line moves {shift_f:.1} deg with flaps, {shift_s:.1} deg with slats (mean over the clean band)"
        ),
    }
}

/// Largest feasible descent rate (m/s) over airspeeds from 2 m/s up to the fastest
/// feasible level flight: its smallest value and where (an airspeed with no feasible
/// trim counts as minus infinity).
pub fn descent_over_speed_range(g: &TrimGrid) -> (f64, f64) {
    let top = g
        .envelope()
        .iter()
        .filter(|r| r.level_feasible)
        .map(|r| r.airspeed_m_s)
        .fold(f64::NEG_INFINITY, f64::max);
    min_descent_between(g, 2.0, top)
}

/// Finding 4, "in Figs. 3b and 3c [slats, flaps + slats], a descent rate over 2 m/s is
/// possible over the entire airspeed region": at every airspeed from 2 m/s (below it a
/// 2 m/s descent is impossible) to the fastest feasible level flight, a feasible
/// descent of at least 2 m/s. Reproduced for both configurations; partly for one.
pub fn finding4_slats_descent(slats: &TrimGrid, flaps_slats: &TrimGrid) -> Judged {
    let (rs, vs) = descent_over_speed_range(slats);
    let (rf, vf) = descent_over_speed_range(flaps_slats);
    let n = (rs >= 2.0) as usize + (rf >= 2.0) as usize;
    Judged {
        verdict: match n {
            2 => Verdict::Reproduced,
            1 => Verdict::Partly,
            _ => Verdict::NotReproduced,
        },
        measured: format!(
            "smallest largest descent rate from 2 m/s to the top level speed: slats {rs:.2} m/s at {vs} m/s, flaps+slats {rf:.2} m/s at {vf} m/s"
        ),
    }
}

/// Finding 5, flaps + slats: "the constraint line for the stall is almost similar to
/// that obtained in Fig. 3b; there is very small improvement over Fig. 3b".
/// Reproduced when the mean lowest feasible gamma over the clean band with flaps +
/// slats lies between 2 deg below and 0.5 deg above that with slats.
pub fn finding5_flaps_slats_like_slats(
    clean: &TrimGrid,
    slats: &TrimGrid,
    flaps_slats: &TrimGrid,
) -> Judged {
    let band = positive_gamma_band(clean);
    let (ss, sfs) = (band_score(slats, &band), band_score(flaps_slats, &band));
    let d = sfs - ss;
    Judged {
        verdict: if (-2.0..=0.5).contains(&d) {
            Verdict::Reproduced
        } else {
            Verdict::NotReproduced
        },
        measured: format!(
            "mean lowest feasible gamma on the clean band: slats {ss:.1} deg, flaps+slats {sfs:.1} deg"
        ),
    }
}
