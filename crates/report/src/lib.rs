//! # tailsit-report
//!
//! `tailsit reproduce`: the paper's analysis end to end on one vehicle, with figures,
//! data files and a findings table (`report.md`), as a library function that the
//! CLI calls (and that a study or a notebook can call too).
//!
//! Stages ([`stages`]): trim envelopes for the four configurations (Fig. 2, 3), the
//! fastest outbound (Fig. 4) and inbound (Fig. 5) transitions without high-lift
//! devices, the flat inbound transitions for the four configurations (Fig. 6), and
//! the propeller, motor and airfoil maps the model uses. A stage that fails is
//! reported as failed, with its error, and the remaining stages still run. The
//! findings table ([`findings`]) takes its verdicts from the libraries that own them
//! (`tailsit_trim::findings`, `tailsit_transition::findings`); [`report`] writes the
//! markdown. Figures are SVG, data are CSV and JSON, transitions also MCAP (all
//! through `tailsit-io`).
//!
//! This crate orchestrates; it must not hold physics, solver logic or verdict rules
//! of its own.
#![warn(missing_docs)]

use std::path::PathBuf;
pub use tailsit_dynamics::spec::ModelSet;

pub mod findings;
pub mod report;
pub mod stages;

pub use findings::{Finding, Verdict};
pub use report::describe;
pub use stages::{run, run_with_cancel};

/// Settings of a reproduction run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReproduceSettings {
    /// Coarse grids and fewer nodes (for tests and quick looks): trim 1 m/s x 5 deg, 40 nodes
    /// (at 20-24 nodes the flat inbound with flaps fails in the QP).
    pub coarse: bool,
    /// Shooting intervals of the transitions (default 80; coarse 20).
    pub nodes: usize,
    /// Judge with this model set instead of the vehicle file's choices (`--models`).
    pub models: Option<ModelSet>,
    /// Judge the findings with this model set as well (`--compare-models`): the trim
    /// grids and the transitions of the findings again, the verdicts in a second
    /// column of the report's findings table.
    pub compare_models: Option<ModelSet>,
}

impl ReproduceSettings {
    /// Checks the settings: 4..400 shooting intervals (the transition's range).
    pub fn validate(&self) -> Result<(), String> {
        if !(4..=400).contains(&self.nodes) {
            return Err(format!("nodes {} must be within 4..400", self.nodes));
        }
        Ok(())
    }
}

impl Default for ReproduceSettings {
    fn default() -> Self {
        ReproduceSettings {
            coarse: false,
            nodes: 80,
            models: None,
            compare_models: None,
        }
    }
}

/// Errors that stop a run (a failing stage does not: it is reported in the
/// [`Report`] and the other stages still run).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// Invalid settings.
    #[error("{0}")]
    Settings(String),
    /// The vehicle file could not be loaded.
    #[error(transparent)]
    Vehicle(#[from] tailsit_dynamics::DynamicsError),
    /// The output folder or the report could not be written.
    #[error("{path}: {cause}")]
    Write {
        /// The folder or file.
        path: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
    /// Ctrl-C: the finished stages keep their files, no report is written.
    #[error("interrupted; finished stages ({}) keep their files in {}, no report written", if finished.is_empty() { "none".to_string() } else { finished.join("; ") }, out.display())]
    Interrupted {
        /// The stages that finished.
        finished: Vec<String>,
        /// The output folder.
        out: PathBuf,
    },
}

/// One stage's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Name.
    pub name: &'static str,
    /// Error, if it failed.
    pub error: Option<String>,
    /// Wall time, s.
    pub seconds: f64,
    /// Files written (relative to the output folder).
    pub files: Vec<String>,
}

/// Everything a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Stages in order.
    pub stages: Vec<Stage>,
    /// The eight findings.
    pub findings: Vec<Finding>,
    /// The model set the findings were judged with (`None`: the vehicle file's fields
    /// make up no set).
    pub models: Option<ModelSet>,
    /// The findings judged with a second model set (`--compare-models`).
    pub compared: Option<(ModelSet, Vec<Finding>)>,
}

impl Report {
    /// Whether every stage succeeded.
    pub fn ok(&self) -> bool {
        self.stages.iter().all(|s| s.error.is_none())
    }
}

/// Files written by a stage (relative to the output folder).
pub(crate) type Files = Vec<String>;

pub(crate) fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}
