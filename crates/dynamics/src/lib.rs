//! # tailsit-dynamics
//!
//! The whole-vehicle longitudinal model of a twin-propeller tail-sitter (Section
//! III of the paper) on top of `tailsit-aero`: the vehicle description ([`spec`],
//! the vehicle file), the built vehicle ([`vehicle`]), the force and moment build-up
//! ([`forces`]), the equations of motion ([`eom`]), the model interface every solver
//! uses ([`model`]: the [`Dynamics`] trait), state, control and state-derivative
//! types ([`state`]), Runge-Kutta integration ([`integrate`]) and simulation
//! ([`sim`]).
//!
//! This crate owns the model; it must not hold solvers (trim, optimisation), file
//! formats beyond the vehicle file, or anything of a front end.
//!
//! The equations of motion, (1)-(7) of the paper:
//!
//! ```text
//! U'     = -Q W - g sin(theta) + X_a / m
//! W'     =  Q U + g cos(theta) + Z_a / (m + m_v)
//! theta' =  Q
//! Q'     =  M_a / J_Y
//! X'     =  U cos(theta) + W sin(theta)
//! H'     =  U sin(theta) - W cos(theta)
//! omega' = (T_m - Q_p) / J_pm
//! ```
//!
//! ```no_run
//! use tailsit_dynamics::{model::{Dynamics, Vehicle}, state::{State, Control}};
//! use tailsit_aero::HldConfig;
//! let v = Vehicle::reference(HldConfig::Slats).unwrap();
//! let (xdot, diag) = v.derivative(&State::new(10.0, 1.0, 0.1, 0.0, 0.0, 0.0, 600.0), &Control::new(0.0, 7.0));
//! println!("U' = {} m/s^2, thrust {} N", xdot.u_dot_m_s2(), diag.thrust_n);
//! ```
#![warn(missing_docs)]

pub mod eom;
mod error;
pub mod forces;
pub mod integrate;
pub mod model;
pub mod sim;
pub mod spec;
pub mod state;
pub mod vehicle;

pub use error::DynamicsError;
pub use model::{
    Diagnostics, Dual1, Dual2, Dual4, Dynamics, FlightLimits, Jacobians, ModelScalar, ModelScales,
    ModelSwitches, NDIR,
};
pub use spec::VehicleSpec;
pub use state::{Control, State, StateDerivative};
pub use vehicle::Vehicle;
