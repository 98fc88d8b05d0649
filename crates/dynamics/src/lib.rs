//! # tailsit-dynamics
//!
//! The whole-vehicle longitudinal model of a twin-propeller tail-sitter (Section
//! III of the paper) on top of `tailsit-aero`: the vehicle description ([`spec`],
//! the vehicle file), the built vehicle ([`vehicle`]), the force and moment build-up
//! ([`forces`]), the equations of motion ([`eom`]), the model interface every solver
//! uses ([`model`]: the [`Dynamics`] trait), state, control and state-derivative
//! types ([`state`]), Runge-Kutta integration ([`integrate`]), simulation
//! ([`sim`]) and the wind field with the equations of motion in it ([`wind`]).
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
//! ## Exact derivatives
//!
//! The force build-up and the equations of motion are written once, generic over the
//! model's scalar ([`tailsit_aero::Real`]): `f64` for values, num-dual's dual numbers
//! for derivatives ([`Dynamics::jacobians`], [`Dynamics::derivative_dual`],
//! [`Dynamics::derivative_dual4`], [`Dynamics::derivative_dual2`]). We chose forward
//! dual numbers over hand-written derivatives because one source then gives every
//! derivative order of every piece (the wing and high-lift blends, the slipstream,
//! the immersed widths, BEMT through the implicit-function theorem), and a second
//! implementation kept in step by hand is what goes wrong. Where a piece is a smooth
//! function of few inputs its derivatives are computed in `f64` and composed by the
//! chain rule (the metamodel's Gaussian sum; the table curves, a function of one
//! angle, by a Taylor lift), which keeps the dual arithmetic to the force build-up.
//!
//! Measured cost of one evaluation at a wing-borne state (criterion, `cargo bench -p
//! tailsit-dynamics -- derivative`, one core of the 2-core development machine):
//! value alone 1.2 us; first derivatives along four directions (the trim's unknowns)
//! 3.2 us; the full 7 x 7 and 7 x 2 Jacobians with every diagnostic's gradient (12
//! directions carried) 6.8 us, against 10.4 us for the nine extra evaluations of
//! forward differences; gradients and Hessians over 12 directions 145 us in that
//! session, and, measured alternately in a later (slower) phase of the machine, 323 us
//! evaluated directly in twelve directions against 80 us (92 us with curved inputs, as
//! at RK4's later stages) through the force build-up's six inputs and the
//! second-order chain rule ([`Dynamics::derivative_dual2`]'s method). The
//! first-order duals ([`Dual4`], [`Dual1`] and the lift's six directions) store their
//! derivative parts always ([`tailsit_aero::dense_dual`]: num-dual's arithmetic without
//! its optional parts), measured in session 24 at 16 778 instructions per
//! four-direction and 20 838 per twelve-direction state derivative, against 18 423 and
//! 24 414 with num-dual's types (about 2.0 and 3.4..4.4 us). The values
//! of a first-order dual evaluation are those of the plain one bit for bit with the
//! metamodel propeller (the helpers of [`tailsit_aero::real`] keep division, `atan2`
//! and `hypot` correctly rounded; the direct BEMT evaluates all azimuths when carrying
//! derivatives, equal to rounding at `W_p = 0`; second-order duals divide through
//! reciprocals internally, equal to rounding).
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
pub mod parallel;
pub mod sim;
pub mod spec;
pub mod state;
pub mod vehicle;
pub mod wind;

pub use error::DynamicsError;
pub use model::{
    Counted, Diagnostics, Dual1, Dual2, Dual4, Dynamics, FlightLimits, Jacobians, ModelScalar,
    ModelScales, ModelSwitches, NDIR, NDIR2,
};
pub use spec::VehicleSpec;
pub use state::{Control, State, StateDerivative};
pub use vehicle::Vehicle;
