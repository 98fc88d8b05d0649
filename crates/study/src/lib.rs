//! # tailsit-study
//!
//! Design studies: a study file ([`mod@file`]) names a base vehicle, the parameters to vary
//! (any numeric field of the vehicle file by its dotted name, or a CG shift), their
//! sampling (grid, Latin hypercube with a seed, or lists), the configurations and the
//! analyses. [`mod@variant`] turns it into resolved vehicle files, each keyed by a SHA-256
//! of its resolved description and the analysis settings; [`mod@analyse`] computes one
//! variant's row of metrics (design summary, envelope measures and the trim findings'
//! verdicts, stability, the transitions and findings 6-8); [`mod@run`] runs a study in parallel, appending every finished
//! row to a journal so that an interrupted or killed study restarts where it stopped,
//! and writes CSV or Parquet.
//!
//! An invalid variant (one the vehicle loader refuses) is a row with status
//! `invalid` and the loader's message; a variant whose analysis fails is a row with
//! status `failed`: never dropped, never a panic.
#![warn(missing_docs)]

pub mod analyse;
pub mod file;
pub mod run;
pub mod sensitivity;
pub mod variant;

pub use analyse::{analyse_variant, analyse_variant_with_cancel, Row};
pub use file::{
    Analysis, Parameter, ResolvedTransition, Sampling, StudyFile, TransitionCase, WeightsSpec,
};
pub use run::{run_study, write_rows, RunOptions, StudyOutcome};
pub use sensitivity::{sensitivity, FindingSensitivity};
pub use variant::{variants, Variant};

/// Errors of a study.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// The study file is malformed; the message names the line.
    #[error("{path}: {message}")]
    File {
        /// The study file.
        path: String,
        /// What is wrong, with the line.
        message: String,
    },
    /// The base vehicle cannot be loaded.
    #[error("base vehicle: {0}")]
    Base(String),
    /// Reading or writing a file.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// Writing Parquet.
    #[error("parquet: {0}")]
    Parquet(String),
    /// Stopped by the caller (finished variants are in the journal).
    #[error("interrupted after {done} of {total} variants (the journal keeps them; run again to resume)")]
    Cancelled {
        /// Variants finished (including earlier runs).
        done: usize,
        /// Variants in the study.
        total: usize,
    },
}

#[cfg(test)]
mod send_sync {
    fn is_send_sync<T: Send + Sync>() {}
    #[test]
    fn error_is_send_sync() {
        is_send_sync::<super::StudyError>();
    }
}
