//! # tailsit
//!
//! Flight analysis of propeller-driven tail-sitter VTOL UAVs: this umbrella crate
//! re-exports the library crates so that the cross-crate tests in `tests/` run
//! with `cargo test` at the workspace root.
//!
//! * [`aero`]: airfoil tables, high-lift devices, BEMT propeller, RBF metamodel,
//!   motor, slipstream.
//! * [`dynamics`]: vehicle description, force and moment build-up, equations of
//!   motion, RK4, simulation.
//! * [`trim`]: trim solver and the parallel envelope grid.
//! * [`transition`]: optimal transitions (SQP over Clarabel).
#![warn(missing_docs)]

pub use tailsit_aero as aero;
pub use tailsit_dynamics as dynamics;
pub use tailsit_transition as transition;
pub use tailsit_trim as trim;
