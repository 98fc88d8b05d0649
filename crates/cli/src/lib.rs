//! # tailsit-cli
//!
//! The formats and files of the `tailsit` command (and of the Python wheel):
//! atomic output files ([`atomic`]), CSV columns ([`output`]), MCAP logs for
//! Foxglove ([`mcap_log`]) and the figures ([`plot`]). The physics and the solvers
//! live in the library crates; this crate only formats and writes.
#![warn(missing_docs)]

pub mod atomic;
pub mod interrupt;
pub mod mcap_log;
pub mod output;
pub mod plot;
pub mod reproduce;
