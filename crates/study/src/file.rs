//! The study file (TOML).
//!
//! ```toml
//! name = "wing and CG"
//! base = "reference"            # or a vehicle file, relative to the study file
//! sampling = "latin_hypercube"  # "grid" (steps per parameter) or "list" (values)
//! samples = 50                  # Latin hypercube size
//! seed = 1
//! configurations = ["none", "flaps", "slats", "flaps+slats"]
//! analyses = ["design", "envelope", "stability"]
//! grid = "coarse"               # trim grid of the envelope analysis: coarse (1 m/s x 5 deg) or default
//!
//! [[parameter]]
//! name = "wing.chord_m"         # a numeric field of the vehicle file, dotted
//! range = [0.22, 0.28]          # grid: with steps = 3; list: values = [...]
//!
//! [[parameter]]
//! name = "cg_forward_m"         # moves the CG forward: every x position decreases by it
//! range = [-0.02, 0.02]
//! ```
use crate::StudyError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use tailsit_aero::HldConfig;

/// How the parameters are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    /// The full grid of `steps` values per parameter over its range.
    Grid,
    /// A Latin hypercube of `samples` points (seeded).
    #[default]
    LatinHypercube,
    /// The i-th variant takes the i-th value of every parameter's `values` list.
    List,
}

/// An analysis run per variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Analysis {
    /// The design summary (static margin, thrust/weight, hover, level-flight gaps,
    /// free-wing stall speed, best glide).
    Design,
    /// The trim envelope per configuration and the verdicts of findings 1-5 (those
    /// whose configurations are in the study).
    Envelope,
    /// The least stable mode in hover, in fast level flight and over the feasible
    /// envelope.
    Stability,
}

/// One parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Dotted name of a numeric field of the vehicle file (`wing.chord_m`,
    /// `propulsion.mounts.0.x_m`), or `cg_forward_m`.
    pub name: String,
    /// Range (grid and Latin hypercube).
    pub range: Option<[f64; 2]>,
    /// Steps over the range (grid).
    pub steps: Option<usize>,
    /// Values (list).
    pub values: Option<Vec<f64>>,
}

/// Which trim grid the envelope analysis uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GridChoice {
    /// 1 m/s x 5 deg.
    #[default]
    Coarse,
    /// The paper's 0.25 m/s x 1 deg.
    Default,
}

fn default_samples() -> usize {
    50
}
fn default_configurations() -> Vec<String> {
    HldConfig::ALL
        .iter()
        .map(|h| h.name().to_string())
        .collect()
}
fn default_analyses() -> Vec<Analysis> {
    vec![Analysis::Design, Analysis::Envelope, Analysis::Stability]
}

/// A study file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// Name.
    pub name: String,
    /// Base vehicle file (relative to the study file) or `reference` (default).
    #[serde(default)]
    pub base: Option<String>,
    /// Sampling (default latin_hypercube).
    #[serde(default)]
    pub sampling: Sampling,
    /// Latin-hypercube size (default 50).
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Seed of the Latin hypercube (default 0).
    #[serde(default)]
    pub seed: u64,
    /// Configurations (default all four).
    #[serde(default = "default_configurations")]
    pub configurations: Vec<String>,
    /// Analyses (default design, envelope, stability).
    #[serde(default = "default_analyses")]
    pub analyses: Vec<Analysis>,
    /// Trim grid of the envelope analysis (default coarse).
    #[serde(default)]
    pub grid: GridChoice,
    /// The parameters.
    #[serde(default, rename = "parameter")]
    pub parameters: Vec<Parameter>,
    /// Where relative paths are resolved (the study file's folder; not in the file).
    #[serde(skip)]
    pub dir: PathBuf,
}

/// The line (1-based) of the first line of `text` containing `needle` after line
/// `from`, if any.
fn line_of(text: &str, needle: &str, from: usize) -> Option<usize> {
    text.lines()
        .enumerate()
        .skip(from)
        .find(|(_, l)| l.contains(needle))
        .map(|(i, _)| i + 1)
}

impl StudyFile {
    /// Reads and checks a study file.
    pub fn from_file(path: &Path) -> Result<Self, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|cause| StudyError::Io {
            path: path.display().to_string(),
            cause,
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_toml_str(&text, &path.display().to_string(), &dir)
    }

    /// Parses and checks a study file's text (`name` names it in errors, `dir` resolves
    /// relative paths).
    pub fn from_toml_str(text: &str, name: &str, dir: &Path) -> Result<Self, StudyError> {
        let bad = |message: String| StudyError::File {
            path: name.to_string(),
            message,
        };
        let mut s: StudyFile = toml::from_str(text).map_err(|e| {
            // toml's message starts with the line and column; keep it on one line
            bad(e
                .to_string()
                .lines()
                .filter(|l| !l.trim().is_empty())
                .collect::<Vec<_>>()
                .join(" "))
        })?;
        s.dir = dir.to_path_buf();
        // the header line of parameter k
        let header = |k: usize| {
            let mut from = 0;
            let mut line = 0;
            for _ in 0..=k {
                match line_of(text, "[[parameter]]", from) {
                    Some(l) => {
                        line = l;
                        from = l;
                    }
                    None => break,
                }
            }
            line
        };
        if s.parameters.is_empty() {
            return Err(bad("no [[parameter]]: nothing to vary".into()));
        }
        for c in &s.configurations {
            if c.parse::<HldConfig>().is_err() {
                let l = line_of(text, "configurations", 0).unwrap_or(0);
                return Err(bad(format!(
                    "line {l}: unknown configuration '{c}' (none, flaps, slats or flaps+slats)"
                )));
            }
        }
        if s.configurations.is_empty() {
            return Err(bad("configurations is empty".into()));
        }
        if s.sampling == Sampling::LatinHypercube && !(1..=1_000_000).contains(&s.samples) {
            let l = line_of(text, "samples", 0).unwrap_or(0);
            return Err(bad(format!(
                "line {l}: samples = {} must be in 1..1e6",
                s.samples
            )));
        }
        let mut list_len = None;
        for (k, p) in s.parameters.iter().enumerate() {
            let h = header(k);
            let at = |key: &str| line_of(text, key, h.saturating_sub(1)).unwrap_or(h);
            match s.sampling {
                Sampling::Grid | Sampling::LatinHypercube => {
                    let Some(r) = p.range else {
                        return Err(bad(format!(
                            "line {h}: parameter '{}' needs a range = [min, max]",
                            p.name
                        )));
                    };
                    if !(r[0].is_finite() && r[1].is_finite() && r[1] > r[0]) {
                        return Err(bad(format!(
                            "line {}: parameter '{}': empty or invalid range [{}, {}] (need min < max)",
                            at("range"), p.name, r[0], r[1]
                        )));
                    }
                    if s.sampling == Sampling::Grid {
                        match p.steps {
                            Some(n) if (1..=10_000).contains(&n) => {}
                            Some(n) => {
                                return Err(bad(format!(
                                    "line {}: parameter '{}': steps = {n} must be in 1..10000",
                                    at("steps"),
                                    p.name
                                )))
                            }
                            None => {
                                return Err(bad(format!(
                                    "line {h}: parameter '{}' needs steps for a grid",
                                    p.name
                                )))
                            }
                        }
                    }
                }
                Sampling::List => {
                    let Some(v) = &p.values else {
                        return Err(bad(format!(
                            "line {h}: parameter '{}' needs values = [...] for a list",
                            p.name
                        )));
                    };
                    if v.is_empty() || v.iter().any(|x| !x.is_finite()) {
                        return Err(bad(format!(
                            "line {}: parameter '{}': values must be a non-empty list of numbers",
                            at("values"),
                            p.name
                        )));
                    }
                    match list_len {
                        None => list_len = Some(v.len()),
                        Some(n) if n != v.len() => {
                            return Err(bad(format!(
                                "line {}: parameter '{}' has {} values, the first parameter {n}",
                                at("values"),
                                p.name,
                                v.len()
                            )))
                        }
                        _ => {}
                    }
                }
            }
        }
        // the names: resolved against the base vehicle
        let base = crate::variant::base_text(&s).map_err(StudyError::Base)?;
        let table: toml::Table =
            toml::from_str(&base.0).map_err(|e| StudyError::Base(e.to_string()))?;
        for (k, p) in s.parameters.iter().enumerate() {
            if p.name == crate::variant::CG_FORWARD {
                continue;
            }
            if crate::variant::lookup_number(&table, &p.name).is_none() {
                let l = line_of(text, &p.name, header(k).saturating_sub(1)).unwrap_or(header(k));
                return Err(bad(format!(
                    "line {l}: unknown parameter '{}': not a numeric field of the base vehicle (dotted, e.g. wing.chord_m, propulsion.mounts.0.x_m) nor cg_forward_m",
                    p.name
                )));
            }
        }
        Ok(s)
    }

    /// The configurations, parsed.
    pub fn hld(&self) -> Vec<HldConfig> {
        self.configurations
            .iter()
            .filter_map(|c| c.parse().ok())
            .collect()
    }
}
