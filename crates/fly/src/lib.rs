//! # tailsit-fly
//!
//! Closed-loop flight of the tail-sitter in wind (the paper's future work: "practical
//! controllers for transitional flight remain an area for future work").
//!
//! - [`schedule`]: the gain schedule, LQR gains of the linear models
//!   (`tailsit-linear`) along the level trim family from hover to the forward speed.
//! - [`mod@reference`]: what the controller tracks: a hover, a ramp along the trim family
//!   (feed-forward from trims), or an optimal transition (feed-forward from the SQP).
//! - [`controller`]: the gain-scheduled LQR `u = u_ref - K(V_ref) (x - x_ref)` with
//!   the limits of Table 2, and a PX4-style baseline (pitch ramp, then airspeed and
//!   altitude hold by PI loops).
//! - [`flight`]: the closed-loop simulation in a [`tailsit_dynamics::wind::Wind`]
//!   field (RK4, controller at every step), its samples and its verdict; and the
//!   Monte Carlo over turbulence seeds and gust timings (rayon; bit-identical for a
//!   seed on any thread count).
//! - [`plan`]: a flight described by settings ([`FlightPlan`]), the one builder of the
//!   CLI's `tailsit fly` and the wheel's `tailsit.fly`.
#![warn(missing_docs)]

pub mod controller;
pub mod flight;
pub mod plan;
pub mod reference;
pub mod schedule;

pub use controller::{Baseline, BaselineSettings, Controller, ControllerKind};
pub use flight::{
    fly, monte_carlo, FlightResult, FlySample, FlySettings, MonteCarloSummary, Verdict,
};
pub use plan::{
    fly_plan, monte_carlo_plan, Feedforward, FlightPlan, Manoeuvre, Prepared, WindSettings,
};
pub use reference::Reference;
pub use schedule::GainSchedule;

/// Errors of closed-loop flight.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FlyError {
    /// Bad settings.
    #[error("invalid input: {0}")]
    Input(String),
    /// The gain schedule could not be built.
    #[error("gain schedule: {0}")]
    Schedule(String),
    /// A linear-model error.
    #[error(transparent)]
    Linear(#[from] tailsit_linear::LinearError),
    /// A model error (non-finite state, interrupted).
    #[error(transparent)]
    Dynamics(#[from] tailsit_dynamics::DynamicsError),
    /// Stopped by the caller.
    #[error("interrupted")]
    Cancelled,
}

#[cfg(test)]
mod send_sync {
    fn is_send_sync<T: Send + Sync>() {}
    #[test]
    fn error_is_send_sync() {
        is_send_sync::<super::FlyError>();
    }
}
