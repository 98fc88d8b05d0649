//! # tailsit-linear
//!
//! Linearised longitudinal dynamics of the tail-sitter at its trim points, and what a
//! flight-control engineer reads off them.
//!
//! At a converged trim `(x*, u*)` of equations (1)-(7) of the paper the small
//! perturbations `dx = x - x*`, `du = u - u*` obey
//!
//! ```text
//! d(dx)/dt = A dx + B du,    A = df/dx (x*, u*),   B = df/du (x*, u*)
//! ```
//!
//! with the states `(U, W, theta, Q, H, omega)` and the inputs
//! `(delta_e, delta_thr)`. `A` and `B` are the model's exact Jacobians
//! (`Dynamics::jacobians`, dual numbers through the whole force build-up), not finite
//! differences. The horizontal position `X` is left out: nothing in the model depends
//! on it (no column of the full Jacobian is non-zero for it), so it only adds a zero
//! eigenvalue and an uncontrollable-by-definition integrator of the ground speed. The
//! altitude `H` is kept, as the issue of the linearisation asks: its column is zero as
//! well (constant air density, no ground effect), so it contributes one exactly zero
//! eigenvalue, the neutral altitude mode, which the stability measures leave out.
//!
//! - [`mod@linearize`]: the [`LinearModel`] at a trim point, and its motor-residualised
//!   form (`omega` eliminated quasi-statically: `A_r = A_11 - a_12 a_21^T / a_22`).
//! - [`mod@modes`]: eigenvalues and eigenvectors, natural frequency, damping, time to
//!   double or halve, dominant states and names where the physics makes the name clear.
//! - [`control`]: controllability (rank, smallest singular value of the scaled
//!   controllability matrix, and the Popov-Belevitch-Hautus measure of every mode) and
//!   the LQR gain (Hamiltonian sign-function method refined by Newton-Kleinman steps,
//!   tested against closed-form solutions).
//! - [`map`]: the stability map over a trim grid and the eigenvalues along the
//!   level-flight line.
//! - [`design`]: the one-screen design summary of a vehicle.
//!
//! It takes the model through `tailsit_dynamics::Dynamics` (the design summary also
//! reads the vehicle's geometry); it writes no files and knows no front end.
#![warn(missing_docs)]

pub mod control;
pub mod design;
pub mod linearize;
pub mod map;
pub mod modes;

pub use control::{controllability, lqi_model, lqr, lqr_model, Controllability, Lqr, LqrWeights};
pub use design::{
    design_summary, margin_check, most_aft_cg, DesignSettings, DesignSummary, MarginAt,
    MarginCheck, MarginRule,
};
pub use linearize::{linearize, linearize_at, LinearModel, INPUT_NAMES, STATE_NAMES};
pub use map::{level_locus, stability_map, LocusPoint, StabilityMap, StabilityPoint};
pub use modes::{
    eigen_decomposition, eigenvalues, modes, EigenDecomposition, Mode, ModeKind, Regime,
};

/// Errors of the linear analysis.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LinearError {
    /// The point to linearise about is not a converged trim.
    #[error("no trim at V = {airspeed_m_s} m/s, gamma = {gamma_deg} deg ({status}): nothing to linearise about")]
    NotTrimmed {
        /// Airspeed, m/s.
        airspeed_m_s: f64,
        /// Flight-path angle, deg.
        gamma_deg: f64,
        /// The trim status.
        status: &'static str,
    },
    /// The Jacobians contain a non-finite entry.
    #[error("the linear model at V = {airspeed_m_s} m/s, gamma = {gamma_deg} deg is not finite")]
    NonFinite {
        /// Airspeed, m/s.
        airspeed_m_s: f64,
        /// Flight-path angle, deg.
        gamma_deg: f64,
    },
    /// The eigenvalue decomposition did not converge.
    #[error("the eigenvalue decomposition of A did not converge")]
    Eigen,
    /// The Riccati equation of the LQR has no stabilising solution (or it was not found).
    #[error("lqr: {0}")]
    Riccati(String),
    /// Bad input (weights, dimensions, ranges).
    #[error("invalid input: {0}")]
    Input(String),
    /// The trim grid under a stability map failed or was stopped.
    #[error(transparent)]
    Grid(#[from] tailsit_trim::GridError),
}

#[cfg(test)]
mod send_sync {
    fn is_send_sync<T: Send + Sync>() {}
    #[test]
    fn error_is_send_sync() {
        is_send_sync::<super::LinearError>();
    }
}
