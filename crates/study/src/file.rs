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
//! transition_nodes = 80         # nodes of the transitions analysis (analyses = [..., "transitions"])
//! transition_retime_rounds = 4  # the default solve's re-timed searches; 0: none (~0.4 x the time)
//!
//! [[transition]]                # optional: without any, the paper's transitions (findings 6-8)
//! direction = "inbound"
//! weights = [0.1, 1.0, 0.1, 1e-5]   # or "fastest" / "flat"
//! configurations = ["slats"]    # default: the study's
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

fn direction_name(d: tailsit_transition::Direction) -> &'static str {
    match d {
        tailsit_transition::Direction::Outbound => "outbound",
        tailsit_transition::Direction::Inbound => "inbound",
    }
}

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
    /// The paper's optimal transitions and the verdicts of findings 6-8: the fastest
    /// outbound and inbound transitions without HLDs (when `none` is in the study) and
    /// the flat inbound transition of every configuration, each the library's solve
    /// (`tailsit_transition::solve_transition`, its multi-start included) at
    /// `transition_nodes` nodes. About 10..60 s of one core per configuration with
    /// the default re-timed searches (`transition_retime_rounds`): a cluster job for
    /// large studies.
    Transitions,
}

/// One parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Dotted name of a numeric field of the vehicle file (`wing.chord_m`,
    /// `propulsion.mounts.0.x_m`), `cg_forward_m`, or one of the propeller's
    /// dimensions `propulsion.diameter_m` / `propulsion.pitch_m` (which the vehicle
    /// file may leave to its blade table).
    pub name: String,
    /// Range (grid and Latin hypercube).
    pub range: Option<[f64; 2]>,
    /// Steps over the range (grid).
    pub steps: Option<usize>,
    /// Values (list).
    pub values: Option<Vec<f64>>,
}

/// A transition's weights in a study file: `"fastest"`, `"flat"` or four numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum WeightsSpec {
    /// `fastest` or `flat` (the paper's sets).
    Name(String),
    /// (w1, w2, w3, w4) of objective (11).
    Values([f64; 4]),
}

/// One transition of the transitions analysis (`[[transition]]`; without any, the
/// paper's: outbound and inbound fastest without HLDs, inbound flat per
/// configuration).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransitionCase {
    /// `outbound` or `inbound`.
    pub direction: String,
    /// Weights of objective (11).
    pub weights: WeightsSpec,
    /// Configurations (default: the study's).
    #[serde(default)]
    pub configurations: Option<Vec<String>>,
    /// Column label (default `<direction>_<fastest|flat>`, or `<direction>_weights<k>`
    /// for numbers, k the entry's index).
    #[serde(default)]
    pub label: Option<String>,
}

/// A transition case resolved: what the analysis solves, and its column label.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolvedTransition {
    /// Direction.
    pub direction: tailsit_transition::Direction,
    /// Weights.
    pub weights: tailsit_transition::Weights,
    /// Configurations.
    pub configurations: Vec<HldConfig>,
    /// Column label (`<configuration>.<label>.<metric>`).
    pub label: String,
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

fn default_transition_nodes() -> usize {
    80
}
fn default_transition_max_time_s() -> f64 {
    tailsit_transition::SqpSettings::default().max_time_s
}
fn default_transition_retime_rounds() -> usize {
    tailsit_transition::SqpSettings::default().retime_rounds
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
    /// Collocation nodes of the transitions analysis (default 80, the paper's
    /// figures; 4..400).
    #[serde(default = "default_transition_nodes")]
    pub transition_nodes: usize,
    /// Wall-time limit of each transition's SQP, s (default 600, the solver's: see
    /// `SqpSettings::max_time_s`; a solve stopped by it is a row with status
    /// `time_limit`).
    #[serde(default = "default_transition_max_time_s")]
    pub transition_max_time_s: f64,
    /// Rounds of the default solve's re-timed local search on the coarse mesh
    /// (`SqpSettings::retime_rounds`; default `tailsit_transition::solve::RETIME_ROUNDS`,
    /// 4); 0 turns off both re-timed searches, the coarse one and the one on the
    /// solve's own mesh. The searches find the lower optima the global-quality check
    /// asks for, at a price: the 48 variants of `studies/reconstruction_transitions.toml`
    /// took 2 964 s on two cores with them (session 34) against 1 077 s without
    /// (session 31), finding 8 judged reproduced / partly / not in 1 / 22 / 25 against
    /// 0 / 28 / 20. A screening study may take 0 and re-run its interesting variants
    /// with the default.
    #[serde(default = "default_transition_retime_rounds")]
    pub transition_retime_rounds: usize,
    /// The transitions (default: the paper's; see [`TransitionCase`]).
    #[serde(default, rename = "transition")]
    pub transitions: Vec<TransitionCase>,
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

/// The line (1-based) of the `k`-th (0-based) table header `header` (e.g.
/// `[[parameter]]`), or of the last one if there are fewer; 0 if none.
fn nth_header(text: &str, header: &str, k: usize) -> usize {
    let mut line = 0;
    for _ in 0..=k {
        match line_of(text, header, line) {
            Some(l) => line = l,
            None => break,
        }
    }
    line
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
        let header = |k: usize| nth_header(text, "[[parameter]]", k);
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
        if !(4..=400).contains(&s.transition_nodes) {
            let l = line_of(text, "transition_nodes", 0).unwrap_or(0);
            return Err(bad(format!(
                "line {l}: transition_nodes = {} must be in 4..400",
                s.transition_nodes
            )));
        }
        if !(s.transition_max_time_s.is_finite() && s.transition_max_time_s > 0.0) {
            let l = line_of(text, "transition_max_time_s", 0).unwrap_or(0);
            return Err(bad(format!(
                "line {l}: transition_max_time_s = {} must be a positive number of seconds",
                s.transition_max_time_s
            )));
        }
        if let Err((k, e)) = s.resolve_transitions() {
            let l = nth_header(text, "[[transition]]", k);
            return Err(bad(format!("line {l}: transition {}: {e}", k + 1)));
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
            if p.name == crate::variant::CG_FORWARD
                || crate::variant::OPTIONAL_NUMBERS.contains(&p.name.as_str())
            {
                continue;
            }
            if crate::variant::lookup_number(&table, &p.name).is_none() {
                let l = line_of(text, &p.name, header(k).saturating_sub(1)).unwrap_or(header(k));
                return Err(bad(format!(
                    "line {l}: unknown parameter '{}': not a numeric field of the base vehicle (dotted, e.g. wing.chord_m, propulsion.mounts.0.x_m) nor cg_forward_m, propulsion.diameter_m or propulsion.pitch_m",
                    p.name
                )));
            }
        }
        Ok(s)
    }

    /// The transitions analysis' cases (the paper's when the file gives none), or the
    /// index of the first bad entry and why.
    pub fn resolve_transitions(&self) -> Result<Vec<ResolvedTransition>, (usize, String)> {
        use tailsit_transition::{Direction, Weights};
        if self.transitions.is_empty() {
            let mut out = Vec::new();
            if self.hld().contains(&HldConfig::None) {
                for d in [Direction::Outbound, Direction::Inbound] {
                    out.push(ResolvedTransition {
                        direction: d,
                        weights: Weights::FASTEST,
                        configurations: vec![HldConfig::None],
                        label: format!("{}_fastest", direction_name(d)),
                    });
                }
            }
            out.push(ResolvedTransition {
                direction: Direction::Inbound,
                weights: Weights::FLAT,
                configurations: self.hld(),
                label: "inbound_flat".into(),
            });
            return Ok(out);
        }
        let mut labels = std::collections::BTreeSet::new();
        self.transitions
            .iter()
            .enumerate()
            .map(|(k, t)| {
                let direction: Direction = t.direction.parse().map_err(|e| (k, e))?;
                let (weights, name) = match &t.weights {
                    WeightsSpec::Name(n) if n == "fastest" || n == "flat" => {
                        (n.parse::<Weights>().map_err(|e| (k, e))?, n.clone())
                    }
                    WeightsSpec::Name(n) => {
                        return Err((k, format!("weights '{n}': expected \"fastest\", \"flat\" or [w1, w2, w3, w4]")))
                    }
                    WeightsSpec::Values(v) => {
                        let text = v.map(|x| x.to_string()).join(",");
                        (text.parse::<Weights>().map_err(|e| (k, e))?, format!("weights{k}"))
                    }
                };
                let configurations = match &t.configurations {
                    None => self.hld(),
                    Some(c) => c
                        .iter()
                        .map(|c| {
                            c.parse::<HldConfig>().map_err(|_| {
                                (k, format!("unknown configuration '{c}' (none, flaps, slats or flaps+slats)"))
                            })
                        })
                        .collect::<Result<_, _>>()?,
                };
                let label = t
                    .label
                    .clone()
                    .unwrap_or_else(|| format!("{}_{name}", direction_name(direction)));
                if label.is_empty() || label.contains(['.', ',', '"']) {
                    return Err((k, format!("label '{label}' must be non-empty, without '.', ',' or '\"'")));
                }
                if !labels.insert(label.clone()) {
                    return Err((k, format!("label '{label}' used twice")));
                }
                Ok(ResolvedTransition {
                    direction,
                    weights,
                    configurations,
                    label,
                })
            })
            .collect()
    }

    /// The configurations, parsed.
    pub fn hld(&self) -> Vec<HldConfig> {
        self.configurations
            .iter()
            .filter_map(|c| c.parse().ok())
            .collect()
    }
}
