//! # tailsit-trim
//!
//! Steady trimmed flight of the tail-sitter from hover to horizontal flight
//! (Section IV of the paper): the trim solver ([`solver`]), the constraints of
//! Fig. 2 and 3 ([`constraints`]) and the rayon-parallel envelope grid with its
//! constraint lines ([`grid`], which also holds the one continuation from hover,
//! [`trim_from_hover`]), the streamed grid summary ([`summary`]) and the measures and
//! verdicts of the paper's trim findings ([`findings`]), and hover and vertical
//! descent over a point in a steady wind ([`wind`]).
//!
//! It takes the model only through `tailsit_dynamics::Dynamics`; it must not read
//! vehicle files, write files or know of front ends.
#![warn(missing_docs)]

pub mod constraints;
pub mod findings;
pub mod grid;
pub mod solver;
pub mod stability;
pub mod summary;
pub mod wind;

pub use constraints::{ConstraintKind, Margins};
pub use grid::{
    trim_family, trim_from_hover, validate_point, GridError, GridSettings, RunControl, TrimGrid,
};
pub use solver::{solve_trim, TrimPoint, TrimSettings, TrimStatus};
pub use stability::static_margin;
pub use summary::GridSummary;
pub use wind::{hover_in_wind, wind_limits, WindLimit, WindPoint};
