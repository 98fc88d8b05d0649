//! Variants: the sampled parameter values applied to the base vehicle file.
use crate::file::{Sampling, StudyFile};
use sha2::{Digest, Sha256};
use std::path::PathBuf;

/// The special parameter that moves the CG forward (m): every x position of the
/// vehicle file (wing, tail, fins, propeller mounts), measured from the CG, decreases
/// by it. It is applied after every other parameter, so x positions that a study
/// sets move with the CG too.
pub const CG_FORWARD: &str = "cg_forward_m";

/// Numeric fields a vehicle file may leave out (their default comes from elsewhere:
/// the propeller's dimensions from its blade table); a study may still vary them.
pub const OPTIONAL_NUMBERS: [&str; 2] = ["propulsion.diameter_m", "propulsion.pitch_m"];

/// The base vehicle file's text and path.
pub fn base_text(s: &StudyFile) -> Result<(String, PathBuf), String> {
    let path = match s.base.as_deref() {
        None | Some("reference") => tailsit_dynamics::model::reference_vehicle_path(),
        Some(p) => s.dir.join(p),
    };
    let text =
        tailsit_aero::table::read_text(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((text, path))
}

fn walk<'a>(t: &'a toml::Table, name: &str) -> Option<&'a toml::Value> {
    let mut parts = name.split('.');
    let mut cur = t.get(parts.next()?)?;
    for p in parts {
        cur = match cur {
            toml::Value::Table(t) => t.get(p)?,
            toml::Value::Array(a) => a.get(p.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(cur)
}

fn walk_mut<'a>(t: &'a mut toml::Table, name: &str) -> Option<&'a mut toml::Value> {
    let mut parts = name.split('.');
    let mut cur = t.get_mut(parts.next()?)?;
    for p in parts {
        cur = match cur {
            toml::Value::Table(t) => t.get_mut(p)?,
            toml::Value::Array(a) => a.get_mut(p.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// The number at a dotted name, if it is one.
pub fn lookup_number(t: &toml::Table, name: &str) -> Option<f64> {
    match walk(t, name)? {
        toml::Value::Float(v) => Some(*v),
        toml::Value::Integer(v) => Some(*v as f64),
        _ => None,
    }
}

/// Sets the number at a dotted name (an integer field takes only integral values); one
/// of [`OPTIONAL_NUMBERS`] that the file leaves out is added.
fn set_number(t: &mut toml::Table, name: &str, v: f64) -> Result<(), String> {
    if walk(t, name).is_none() && OPTIONAL_NUMBERS.contains(&name) {
        if let Some((parent, leaf)) = name.rsplit_once('.') {
            // (its table, `propulsion`, is required in every vehicle file)
            if let Some(toml::Value::Table(p)) = walk_mut(t, parent) {
                p.insert(leaf.to_string(), toml::Value::Float(v));
                return Ok(());
            }
        }
    }
    let slot = walk_mut(t, name).ok_or_else(|| format!("{name}: no such field"))?;
    *slot = match slot {
        toml::Value::Integer(_) => {
            if v.fract() != 0.0 || !v.is_finite() {
                return Err(format!("{name} = {v}: the field is an integer"));
            }
            toml::Value::Integer(v as i64)
        }
        toml::Value::Float(_) => toml::Value::Float(v),
        _ => return Err(format!("{name}: not a number")),
    };
    Ok(())
}

/// One variant: its index, parameter values and resolved vehicle file.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Index in the study.
    pub index: usize,
    /// Parameter values, in the study's parameter order.
    pub values: Vec<f64>,
    /// The resolved vehicle file (TOML), or why it could not be made.
    pub vehicle_toml: Result<String, String>,
    /// SHA-256 (hex) of the resolved vehicle file, the contents of the files it refers
    /// to, the analysis settings and [`ANALYSIS_VERSION`].
    pub key: String,
    /// The base vehicle file's path (relative tables resolve against its folder).
    pub base_path: PathBuf,
}

/// The sampled points, one vector of parameter values per variant.
pub fn samples(s: &StudyFile) -> Vec<Vec<f64>> {
    let ps = &s.parameters;
    match s.sampling {
        Sampling::List => {
            let n = ps
                .first()
                .and_then(|p| p.values.as_ref())
                .map_or(0, Vec::len);
            (0..n)
                .map(|i| {
                    ps.iter()
                        .map(|p| p.values.as_ref().map_or(f64::NAN, |v| v[i]))
                        .collect()
                })
                .collect()
        }
        Sampling::Grid => {
            let axes: Vec<Vec<f64>> = ps
                .iter()
                .map(|p| {
                    let r = p.range.unwrap_or([0.0, 0.0]);
                    let n = p.steps.unwrap_or(1);
                    if n == 1 {
                        vec![0.5 * (r[0] + r[1])]
                    } else {
                        (0..n)
                            .map(|k| r[0] + (r[1] - r[0]) * k as f64 / (n - 1) as f64)
                            .collect()
                    }
                })
                .collect();
            let total: usize = axes.iter().map(Vec::len).product();
            (0..total)
                .map(|mut i| {
                    // the first parameter varies fastest
                    axes.iter()
                        .map(|a| {
                            let v = a[i % a.len()];
                            i /= a.len();
                            v
                        })
                        .collect()
                })
                .collect()
        }
        Sampling::LatinHypercube => {
            // tailsit-aero's seeded Latin hypercube in up to 8 dimensions
            let d = ps.len();
            let unit = lhs(s.samples, d, s.seed);
            unit.iter()
                .map(|u| {
                    ps.iter()
                        .zip(u)
                        .map(|(p, x)| {
                            let r = p.range.unwrap_or([0.0, 0.0]);
                            r[0] + x * (r[1] - r[0])
                        })
                        .collect()
                })
                .collect()
        }
    }
}

/// A seeded Latin hypercube in `d` dimensions: each axis split into `n` strata, one
/// point per stratum at its centre, strata permuted per axis by a SplitMix64-driven
/// Fisher-Yates shuffle (the same numbers on every machine).
fn lhs(n: usize, d: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut state = seed ^ 0x5DEE_CE66_D1CE_4E5B;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut out = vec![vec![0.0; d]; n];
    for k in 0..d {
        let mut perm: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = (next() % (i as u64 + 1)) as usize;
            perm.swap(i, j);
        }
        for (i, row) in out.iter_mut().enumerate() {
            row[k] = (perm[i] as f64 + 0.5) / n as f64;
        }
    }
    out
}

/// The version of the analyses' results: part of every variant's key, so that a
/// journal written before a change of what the analyses compute is not reused. Bump
/// it whenever a metric is added, removed or computed differently (3: the CG shift
/// applied after the other parameters).
pub const ANALYSIS_VERSION: u32 = 3;

/// SHA-256 input of the files the base vehicle refers to (airfoil tables, the blade
/// and its airfoil): a changed table changes every key, though the vehicle file's
/// text is the same.
fn referenced_files(base: &toml::Table, base_path: &std::path::Path) -> Vec<u8> {
    let dir = base_path.parent().unwrap_or(std::path::Path::new("."));
    let mut out = Vec::new();
    // adds a file's path and contents, and returns the contents
    let mut add = |p: std::path::PathBuf| {
        out.extend_from_slice(p.to_string_lossy().as_bytes());
        // (the loaders' one reader: built-in files included)
        let text = tailsit_aero::table::read_text(&p);
        match &text {
            Ok(b) => out.extend_from_slice(b.as_bytes()),
            // (the loader reports a missing file as the variant's error)
            Err(e) => out.extend_from_slice(e.to_string().as_bytes()),
        }
        text.ok()
    };
    for field in ["wing.airfoil", "tail.airfoil"] {
        if let Some(toml::Value::String(f)) = walk(base, field) {
            add(dir.join(f));
        }
    }
    if let Some(toml::Value::String(f)) = walk(base, "propulsion.blade") {
        let blade = dir.join(f);
        let foil = add(blade.clone()).and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("# airfoil:").map(|x| x.trim().to_string()))
        });
        if let Some(foil) = foil {
            add(blade
                .parent()
                .unwrap_or(std::path::Path::new("."))
                .join(foil));
        }
    }
    out
}

/// The variants of a study.
pub fn variants(s: &StudyFile) -> Result<Vec<Variant>, String> {
    let (text, base_path) = base_text(s)?;
    let base: toml::Table = toml::from_str(&text).map_err(|e| e.to_string())?;
    let mut settings = format!(
        "tailsit-study {ANALYSIS_VERSION} (tailsit {})\nanalyses {:?}\nconfigurations {:?}\ngrid {:?}\n",
        env!("CARGO_PKG_VERSION"),
        s.analyses,
        s.configurations,
        s.grid
    );
    if s.analyses.contains(&crate::file::Analysis::Transitions) {
        // (only then: the keys of studies without transitions stay as they were)
        settings.push_str(&format!(
            "transition_nodes {}\ntransition_max_time_s {}\ntransitions {:?}\n",
            s.transition_nodes,
            s.transition_max_time_s,
            s.resolve_transitions()
        ));
        // (only when not the default: the keys of earlier journals stay as they were)
        if s.transition_retime_rounds != tailsit_transition::SqpSettings::default().retime_rounds {
            settings.push_str(&format!(
                "transition_retime_rounds {}\n",
                s.transition_retime_rounds
            ));
        }
    }
    let files: String = Sha256::digest(referenced_files(&base, &base_path))
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    settings.push_str(&format!("referenced files {files}\n"));
    Ok(samples(s)
        .into_iter()
        .enumerate()
        .map(|(index, values)| {
            let mut t = base.clone();
            let mut r: Result<(), String> = Ok(());
            // the CG shift last, so that it moves every x position, those set by
            // other parameters (a propeller mount's x_m, the tail's) included, whatever
            // the parameters' order in the file
            let mut order: Vec<(&crate::file::Parameter, &f64)> =
                s.parameters.iter().zip(&values).collect();
            order.sort_by_key(|(p, _)| p.name == CG_FORWARD);
            for (p, v) in order {
                if r.is_err() {
                    break;
                }
                r = if p.name == CG_FORWARD {
                    let mut names =
                        vec!["wing.x_m".to_string(), "tail.x_m".into(), "fins.x_m".into()];
                    let mounts = walk(&t, "propulsion.mounts")
                        .and_then(|m| m.as_array())
                        .map_or(0, Vec::len);
                    names.extend((0..mounts).map(|i| format!("propulsion.mounts.{i}.x_m")));
                    names.iter().try_for_each(|n| {
                        let x =
                            lookup_number(&t, n).ok_or_else(|| format!("{n}: no such field"))?;
                        set_number(&mut t, n, x - v)
                    })
                } else {
                    set_number(&mut t, &p.name, *v)
                };
            }
            let vehicle_toml = r.and_then(|_| toml::to_string(&t).map_err(|e| e.to_string()));
            let mut h = Sha256::new();
            h.update(settings.as_bytes());
            h.update(vehicle_toml.as_deref().unwrap_or("invalid").as_bytes());
            h.update(format!("{values:?}").as_bytes());
            let key = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
            Variant {
                index,
                values,
                vehicle_toml,
                key,
                base_path: base_path.clone(),
            }
        })
        .collect())
}
