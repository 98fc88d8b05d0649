//! One variant's analyses and its row of results.
use crate::file::{Analysis, GridChoice, StudyFile};
use crate::variant::Variant;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use tailsit_aero::HldConfig;
use tailsit_dynamics::{Vehicle, VehicleSpec};
use tailsit_transition::findings as tf;
use tailsit_transition::problem::TransitionError;
use tailsit_transition::{
    solve_transition_with_cancel, SqpSettings, TransitionResult, TransitionSettings,
};
use tailsit_trim::findings::{self, Judged};
use tailsit_trim::grid::{GridSettings, TrimGrid};

/// One variant's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Index in the study.
    pub index: usize,
    /// The variant's key (SHA-256 of its resolved vehicle file and the settings).
    pub key: String,
    /// `ok`, `invalid` (the loader refused the vehicle) or `failed` (an analysis failed).
    pub status: String,
    /// The loader's or the analysis' message (empty when ok).
    pub message: String,
    /// Parameter values by name.
    pub parameters: BTreeMap<String, f64>,
    /// Metrics by name (`<configuration>.<metric>`; NaN where undefined, written as
    /// `null` in JSON and read back as NaN).
    #[serde(deserialize_with = "nan_map")]
    pub metrics: BTreeMap<String, f64>,
    /// Text results: the verdicts of the paper's findings by name (`finding1` ..) and
    /// their measures (`finding1.measured`); the transitions' solver statuses
    /// (`<configuration>.<transition>.status`) and messages.
    pub verdicts: BTreeMap<String, String>,
    /// Wall time of the variant's analyses, s (not part of a result's identity).
    pub seconds: f64,
}

/// A map of numbers whose NaN entries JSON wrote as `null`.
fn nan_map<'de, D: serde::Deserializer<'de>>(d: D) -> Result<BTreeMap<String, f64>, D::Error> {
    let m: BTreeMap<String, Option<f64>> = Deserialize::deserialize(d)?;
    Ok(m.into_iter()
        .map(|(k, v)| (k, v.unwrap_or(f64::NAN)))
        .collect())
}

fn grid_settings(g: GridChoice) -> GridSettings {
    match g {
        GridChoice::Coarse => GridSettings {
            airspeed_step_m_s: 1.0,
            gamma_step_deg: 5.0,
            threads: 1,
            ..Default::default()
        },
        GridChoice::Default => GridSettings {
            threads: 1,
            ..Default::default()
        },
    }
}

fn verdict_name(v: findings::Verdict) -> String {
    match v {
        findings::Verdict::Reproduced => "reproduced",
        findings::Verdict::Partly => "partly",
        findings::Verdict::NotReproduced => "not_reproduced",
    }
    .to_string()
}

/// Runs the study's analyses on one variant (never panics: a failure is the row's
/// status).
pub fn analyse_variant(study: &StudyFile, v: &Variant) -> Row {
    // without a cancel flag nothing interrupts it; the fallback is never taken
    analyse_variant_with_cancel(study, v, None).unwrap_or_else(|| Row {
        index: v.index,
        key: v.key.clone(),
        status: "failed".into(),
        message: "interrupted".into(),
        parameters: BTreeMap::new(),
        metrics: BTreeMap::new(),
        verdicts: BTreeMap::new(),
        seconds: 0.0,
    })
}

/// The analysis was stopped by the cancel flag.
struct Interrupted;

/// [`analyse_variant`], stopping a long analysis (a transition's SQP) when `cancel` is
/// set: `None` then, and the variant is not finished (a resumed study computes it).
pub fn analyse_variant_with_cancel(
    study: &StudyFile,
    v: &Variant,
    cancel: Option<&AtomicBool>,
) -> Option<Row> {
    let t0 = std::time::Instant::now();
    let mut row = Row {
        index: v.index,
        key: v.key.clone(),
        status: "ok".into(),
        message: String::new(),
        parameters: study
            .parameters
            .iter()
            .zip(&v.values)
            .map(|(p, x)| (p.name.clone(), *x))
            .collect(),
        metrics: BTreeMap::new(),
        verdicts: BTreeMap::new(),
        seconds: 0.0,
    };
    let vehicle = match &v.vehicle_toml {
        Err(e) => Err(e.clone()),
        Ok(text) => VehicleSpec::from_toml_str(text, &v.base_path)
            .and_then(|spec| Vehicle::build(spec, &v.base_path))
            .map_err(|e| e.to_string()),
    };
    let vehicle = match vehicle {
        Ok(x) => x,
        Err(e) => {
            row.status = "invalid".into();
            row.message = e;
            row.seconds = t0.elapsed().as_secs_f64();
            return Some(row);
        }
    };
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        analyses(study, &vehicle, &mut row.metrics, &mut row.verdicts, cancel)
    }));
    match r {
        Ok(Ok(Ok(()))) => {}
        Ok(Ok(Err(Interrupted))) => return None,
        Ok(Err(e)) => {
            row.status = "failed".into();
            row.message = e;
        }
        Err(_) => {
            row.status = "failed".into();
            row.message = "an analysis panicked (a bug: please report the study file)".into();
        }
    }
    row.seconds = t0.elapsed().as_secs_f64();
    Some(row)
}

/// How one transition of the analysis came out.
enum Case {
    /// A usable optimum.
    Solved(Box<TransitionResult>),
    /// No feasible transition exists (a boundary trim violates Table 2): a result.
    NoTransition(String),
    /// The solve failed (its status is in the row).
    Failed,
}

/// Solves one transition and puts its metrics (`<c>.<label>.t_f_s`, `objective`,
/// `max_altitude_change_m`, `max_climb_m`, `mean_throttle_v`, `iterations` and
/// `seconds`, the last two summed over the multi-start's starts) and its status (`<c>.<label>.status`: the SQP's status name, `no_transition` or `error`,
/// with `<c>.<label>.message` for the last two) in the row.
fn transition(
    v: &Vehicle,
    settings: TransitionSettings,
    sqp: SqpSettings,
    label: &str,
    m: &mut BTreeMap<String, f64>,
    texts: &mut BTreeMap<String, String>,
    cancel: Option<&AtomicBool>,
) -> Result<Case, Interrupted> {
    let c = v.hld().name();
    let r = solve_transition_with_cancel(v, settings, sqp, &mut |_| {}, cancel);
    if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
        return Err(Interrupted);
    }
    let (status, case) = match r {
        Ok(r) => {
            for (k, x) in [
                ("t_f_s", r.t_f_s),
                ("objective", r.objective),
                ("max_altitude_change_m", r.max_altitude_change_m()),
                ("max_climb_m", r.max_climb_m()),
                ("mean_throttle_v", r.mean_throttle_v()),
                ("iterations", r.iterations as f64),
                ("seconds", r.time_s),
            ] {
                m.insert(format!("{c}.{label}.{k}"), x);
            }
            let name = r.status.name().to_string();
            if r.status.success() {
                (name, Case::Solved(Box::new(r)))
            } else {
                (name, Case::Failed)
            }
        }
        Err(e @ TransitionError::InfeasibleBoundary { .. }) => {
            texts.insert(format!("{c}.{label}.message"), e.to_string());
            (
                "no_transition".to_string(),
                Case::NoTransition(e.to_string()),
            )
        }
        Err(e) => {
            texts.insert(format!("{c}.{label}.message"), e.to_string());
            ("error".to_string(), Case::Failed)
        }
    };
    texts.insert(format!("{c}.{label}.status"), status);
    Ok(case)
}

/// The transitions analysis: every case of [`StudyFile::resolve_transitions`] (the
/// paper's fastest transitions without HLDs and the flat inbound per configuration by
/// default), and the verdicts of findings 6-8 where their cases came out (a failed
/// solve leaves its finding unjudged, as in `tailsit reproduce`).
fn transitions(
    study: &StudyFile,
    base: &Vehicle,
    m: &mut BTreeMap<String, f64>,
    texts: &mut BTreeMap<String, String>,
    cancel: Option<&AtomicBool>,
) -> Result<(), Interrupted> {
    let sqp = SqpSettings {
        max_time_s: study.transition_max_time_s,
        retime_rounds: study.transition_retime_rounds,
        ..Default::default()
    };
    // (checked when the file was read)
    let cases = study.resolve_transitions().unwrap_or_default();
    let mut solved: BTreeMap<String, Case> = BTreeMap::new();
    for t in &cases {
        for h in &t.configurations {
            let v = base.clone().with_hld(*h);
            let settings = TransitionSettings {
                direction: t.direction,
                weights: t.weights,
                nodes: study.transition_nodes,
                ..Default::default()
            };
            let case = transition(&v, settings, sqp, &t.label, m, texts, cancel)?;
            solved.insert(format!("{}.{}", h.name(), t.label), case);
        }
    }
    let ok = |k: &str| match solved.get(k) {
        Some(Case::Solved(r)) => Some(&**r),
        _ => None,
    };
    let put = |texts: &mut BTreeMap<String, String>, k: usize, j: Judged| {
        texts.insert(format!("finding{k}"), verdict_name(j.verdict));
        texts.insert(format!("finding{k}.measured"), j.measured);
    };
    if let Some(r) = ok("none.outbound_fastest") {
        put(texts, 6, tf::finding6_outbound_level(r));
    }
    if let Some(r) = ok("none.inbound_fastest") {
        put(texts, 7, tf::finding7_inbound_climbs(r));
    }
    let flat = |h: HldConfig| -> Option<Result<&TransitionResult, &str>> {
        match solved.get(&format!("{}.inbound_flat", h.name()))? {
            Case::Solved(r) => Some(Ok(r)),
            Case::NoTransition(e) => Some(Err(e.as_str())),
            Case::Failed => None,
        }
    };
    if let (Some(fast), Some(a), Some(b), Some(c), Some(d)) = (
        ok("none.inbound_fastest"),
        flat(HldConfig::None),
        flat(HldConfig::Flaps),
        flat(HldConfig::Slats),
        flat(HldConfig::FlapsSlats),
    ) {
        put(texts, 8, tf::finding8_flat_inbound([a, b, c, d], fast));
    }
    Ok(())
}

fn analyses(
    study: &StudyFile,
    base: &Vehicle,
    m: &mut BTreeMap<String, f64>,
    verdicts: &mut BTreeMap<String, String>,
    cancel: Option<&AtomicBool>,
) -> Result<Result<(), Interrupted>, String> {
    let want = |a: Analysis| study.analyses.contains(&a);
    let mut grids: BTreeMap<&'static str, TrimGrid> = BTreeMap::new();
    for h in study.hld() {
        let v = base.clone().with_hld(h);
        let c = h.name();
        if want(Analysis::Design) || want(Analysis::Stability) {
            let d = tailsit_linear::design_summary(&v, &Default::default())
                .map_err(|e| e.to_string())?;
            if want(Analysis::Design) {
                let sm16 = d
                    .static_margin
                    .iter()
                    .min_by(|a, b| {
                        (a.airspeed_m_s - 16.0)
                            .abs()
                            .total_cmp(&(b.airspeed_m_s - 16.0).abs())
                    })
                    .map_or(f64::NAN, |s| s.static_margin);
                let gap = d.level_gaps_m_s.first().copied().unwrap_or([f64::NAN; 2]);
                for (k, x) in [
                    ("static_margin_16", sm16),
                    ("thrust_to_weight", d.thrust_to_weight),
                    ("hover_throttle_v", d.hover_throttle_v),
                    ("free_wing_stall_speed_m_s", d.free_wing_stall_speed_m_s),
                    ("best_glide_ratio", d.best_glide_ratio),
                    ("level_gap_low_m_s", gap[0]),
                    ("level_gap_high_m_s", gap[1]),
                    ("tail_volume", d.tail_volume),
                    ("wing_loading_n_m2", d.wing_loading_n_m2),
                ] {
                    m.insert(format!("{c}.{k}"), x);
                }
            }
            if want(Analysis::Stability) {
                let worst = |ms: &[tailsit_linear::Mode]| {
                    tailsit_linear::map::least_stable(ms).map_or(f64::NAN, |x| x.real_1_s)
                };
                m.insert(format!("{c}.hover_max_real_1_s"), worst(&d.hover_modes));
                m.insert(format!("{c}.cruise_max_real_1_s"), worst(&d.cruise_modes));
            }
        }
        if want(Analysis::Envelope) || want(Analysis::Stability) {
            let g = TrimGrid::solve(&v, &grid_settings(study.grid)).map_err(|e| e.to_string())?;
            let n = g.points.len().max(1) as f64;
            let feasible = g.points.iter().filter(|p| p.feasible()).count();
            if want(Analysis::Envelope) {
                let band = findings::positive_gamma_band(&g);
                m.insert(format!("{c}.feasible_fraction"), feasible as f64 / n);
                m.insert(
                    format!("{c}.band_low_m_s"),
                    band.first().copied().unwrap_or(f64::NAN),
                );
                m.insert(
                    format!("{c}.band_high_m_s"),
                    band.last().copied().unwrap_or(f64::NAN),
                );
                let descent = g
                    .envelope()
                    .iter()
                    .map(|r| r.max_descent_rate_m_s)
                    .filter(|x| x.is_finite())
                    .fold(f64::NAN, f64::max);
                m.insert(format!("{c}.max_descent_rate_m_s"), descent);
                // finding 4's measure: the descent rate feasible at every airspeed
                // from 2 m/s to the top level speed, and where it is smallest
                let (everywhere, at) = findings::descent_over_speed_range(&g);
                m.insert(format!("{c}.descent_everywhere_m_s"), everywhere);
                m.insert(format!("{c}.descent_everywhere_at_m_s"), at);
                // the lowest feasible flight-path angle per 5 m/s airspeed band
                for lo in [0, 5, 10, 15] {
                    let low = g
                        .envelope()
                        .iter()
                        .filter(|r| {
                            let (a, b) = (lo as f64, lo as f64 + 5.0);
                            // [0, 5), [5, 10), [10, 15), [15, 20]
                            r.airspeed_m_s >= a
                                && (r.airspeed_m_s < b || (lo == 15 && r.airspeed_m_s <= b))
                        })
                        .map(|r| r.gamma_min_deg)
                        .filter(|x| x.is_finite())
                        .fold(f64::NAN, f64::min);
                    m.insert(format!("{c}.min_gamma_deg_{lo}_to_{}_m_s", lo + 5), low);
                }
            }
            if want(Analysis::Stability) {
                let map = tailsit_linear::stability_map(&v, &g);
                let lin = map.linearised().count().max(1) as f64;
                m.insert(
                    format!("{c}.envelope_max_real_1_s"),
                    map.linearised()
                        .map(|p| p.max_real_1_s)
                        .fold(f64::NAN, f64::max),
                );
                m.insert(
                    format!("{c}.unstable_fraction"),
                    map.unstable_count() as f64 / lin,
                );
            }
            grids.insert(c, g);
        }
    }
    if want(Analysis::Envelope) {
        let g = |h: HldConfig| grids.get(h.name());
        let mut put = |k: usize, j: Option<findings::Judged>| {
            if let Some(j) = j {
                verdicts.insert(format!("finding{k}"), verdict_name(j.verdict));
                verdicts.insert(format!("finding{k}.measured"), j.measured);
            }
        };
        let (clean, flaps, slats, both) = (
            g(HldConfig::None),
            g(HldConfig::Flaps),
            g(HldConfig::Slats),
            g(HldConfig::FlapsSlats),
        );
        put(1, clean.map(findings::finding1_continuous_from_hover));
        put(2, clean.map(findings::finding2_stall_band));
        put(
            3,
            match (clean, flaps, slats) {
                (Some(a), Some(b), Some(s)) => Some(findings::finding3_flaps_small(a, b, s)),
                _ => None,
            },
        );
        put(
            4,
            match (slats, both) {
                (Some(a), Some(b)) => Some(findings::finding4_slats_descent(a, b)),
                _ => None,
            },
        );
        put(
            5,
            match (clean, slats, both) {
                (Some(a), Some(b), Some(s)) => {
                    Some(findings::finding5_flaps_slats_like_slats(a, b, s))
                }
                _ => None,
            },
        );
    }
    if want(Analysis::Transitions) {
        return Ok(transitions(study, base, m, verdicts, cancel));
    }
    Ok(Ok(()))
}
