//! Verdicts on the paper's transition findings (6 to 8), the counterpart of
//! `tailsit_trim::findings`: one function per finding, used by the findings tests,
//! `tailsit reproduce` and studies alike.
use crate::solve::TransitionResult;
pub use tailsit_trim::findings::{Judged, Verdict};

// The verdict rules below were written from the paper's words (quoted in each doc
// comment) before the corrected models of issue 16 were run, and are not to be
// changed to make a result pass.

/// Finding 6 (outbound, clean, fastest): "the vehicle is able to transition from hover
/// to forward-flight without altitude changes. Because the outbound transition is an
/// accelerating flight, the throttle settings are high." Level: the largest altitude
/// change under 2 % of the distance flown; high throttle: the mean throttle above the
/// hover trim's. Both: reproduced; one: partly.
pub fn finding6_outbound_level(r: &TransitionResult) -> Judged {
    let dx = r.nodes.last().map(|n| n.state.x_m()).unwrap_or(1.0);
    let level = r.max_altitude_change_m().abs() < 0.02 * dx.abs();
    let hover = r
        .nodes
        .first()
        .map(|n| n.control.throttle_v())
        .unwrap_or(f64::NAN);
    let high = r.mean_throttle_v() > hover;
    Judged {
        verdict: match (level, high) {
            (true, true) => Verdict::Reproduced,
            (false, false) => Verdict::NotReproduced,
            _ => Verdict::Partly,
        },
        measured: format!(
            "t_f {:.2} s, altitude change {:.2} m over {:.1} m, mean throttle {:.2} V (hover {:.2} V)",
            r.t_f_s,
            r.max_altitude_change_m(),
            dx,
            r.mean_throttle_v(),
            hover
        ),
    }
}

/// Finding 7 (inbound, clean, fastest): "the fastest inbound transition ... is during
/// climbing flight ... Pitching up and climbing are needed to rapidly reduce the
/// speed." Climbing: the highest point more than 1 m above the start; pitching up: the
/// largest pitch angle at least 5 deg above the final (hover) attitude. Both:
/// reproduced; one: partly.
pub fn finding7_inbound_climbs(r: &TransitionResult) -> Judged {
    let climb = r.max_climb_m();
    let max_theta = r
        .nodes
        .iter()
        .map(|n| n.state.theta_rad().to_degrees())
        .fold(f64::NEG_INFINITY, f64::max);
    let end_theta = r
        .nodes
        .last()
        .map(|n| n.state.theta_rad().to_degrees())
        .unwrap_or(f64::NAN);
    let (climbs, pitches) = (climb > 1.0, max_theta >= end_theta + 5.0);
    Judged {
        verdict: match (climbs, pitches) {
            (true, true) => Verdict::Reproduced,
            (false, false) => Verdict::NotReproduced,
            _ => Verdict::Partly,
        },
        measured: format!(
            "t_f {:.2} s, climbs {climb:.2} m, pitches to {max_theta:.1} deg (hover {end_theta:.1} deg)",
            r.t_f_s
        ),
    }
}

/// Finding 8 (inbound, flat weights; clean, flaps, slats, flaps+slats in that order):
/// "without HLDs and with flaps, the flight paths become flatter than that in Fig. 5,
/// but the vehicle cannot avoid climbing ... with slats and with flaps and slats, the
/// vehicle can transition without climbing". First half: clean and flaps climb more
/// than 0.5 m but less than the fastest clean inbound (`fastest`, Fig. 5); second half:
/// slats and flaps+slats climb less than 0.5 m. Both: reproduced; one: partly.
///
/// A case given as `Err(reason)` has no transition to judge (for instance its start,
/// level flight at the forward speed, violates a limit of Table 2): the half it
/// belongs to is then not shown, and the reason is part of the measured text.
pub fn finding8_flat_inbound(
    flat: [Result<&TransitionResult, &str>; 4],
    fastest: &TransitionResult,
) -> Judged {
    let c: Vec<Option<f64>> = flat
        .iter()
        .map(|r| r.as_ref().ok().map(|r| r.max_climb_m()))
        .collect();
    let top = fastest.max_climb_m();
    let no_hld_climb = (0..2).all(|k| c[k].is_some_and(|c| c > 0.5 && c < top));
    let slats_level = (2..4).all(|k| c[k].is_some_and(|c| c < 0.5));
    let show = |k: usize| match &flat[k] {
        Ok(r) => format!("{:.2} m", r.max_climb_m()),
        Err(e) => format!("no transition ({e})"),
    };
    Judged {
        verdict: match (no_hld_climb, slats_level) {
            (true, true) => Verdict::Reproduced,
            (true, false) | (false, true) => Verdict::Partly,
            _ => Verdict::NotReproduced,
        },
        measured: format!(
            "highest climb: clean {}, flaps {}, slats {}, flaps+slats {} (fastest clean {top:.2} m)",
            show(0),
            show(1),
            show(2),
            show(3)
        ),
    }
}
