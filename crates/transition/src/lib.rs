//! # tailsit-transition
//!
//! Optimal outbound (hover to forward flight) and inbound transitions (Section V of
//! the paper): an SQP solver over Clarabel ([`sqp`], [`qp`]) for any [`nlp::Nlp`],
//! and the transcription of the transition problem ([`problem`]), the solve with its
//! result and margins ([`solve`]) and the verdicts of the paper's transition findings
//! ([`findings`]).
//!
//! It takes the model only through `tailsit_dynamics::Dynamics` and keeps Clarabel
//! behind its own status types; it must not write files or know of front ends.
#![warn(missing_docs)]

pub mod findings;
pub mod nlp;
pub mod qp;
pub mod sqp;

pub use nlp::Nlp;
pub use sqp::{Sqp, SqpResult, SqpSettings, SqpStatus};
pub mod problem;
pub use problem::{Direction, TransitionNlp, TransitionSettings, Weights};
pub mod solve;
pub use solve::{
    solve_transition, solve_transition_coarse_to_fine, solve_transition_from,
    solve_transition_starts, solve_transition_with_cancel, NodeMargins, Start, StartOutcome,
    TransitionMargins, TransitionResult,
};
