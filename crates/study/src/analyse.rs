//! One variant's analyses and its row of results.
use crate::file::{Analysis, GridChoice, StudyFile};
use crate::variant::Variant;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use tailsit_aero::HldConfig;
use tailsit_dynamics::{Vehicle, VehicleSpec};
use tailsit_trim::findings;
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
    /// Verdicts of the paper's findings by name (`finding1` ..), and their measures
    /// (`finding1.measured`).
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
            return row;
        }
    };
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        analyses(study, &vehicle, &mut row.metrics, &mut row.verdicts)
    }));
    match r {
        Ok(Ok(())) => {}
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
    row
}

fn analyses(
    study: &StudyFile,
    base: &Vehicle,
    m: &mut BTreeMap<String, f64>,
    verdicts: &mut BTreeMap<String, String>,
) -> Result<(), String> {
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
    Ok(())
}
