//! # tailsit-aero
//!
//! The aerodynamic and propulsion models of a propeller-driven tail-sitter
//! (Sections III.B to III.F of Kubo & Suzuki's transitional-flight paper; see
//! `../shared/paper/`):
//!
//! * [`airfoil`]: full-circle section tables (`cl`, `cd`, `cm` over -180..+180 deg)
//!   with C1, periodic interpolation;
//! * [`wing`]: finite-wing curves (Helmbold lift slope, induced drag) and the
//!   high-lift devices of Table 1 (plain flap, leading-edge slat);
//! * [`propeller`]: blade-element / momentum theory with Glauert's hypothesis
//!   for inflow at any angle, giving thrust, torque, in-plane force and the
//!   induced velocity `v0` from `T = 2 rho A v0 sqrt((U_p + v0)^2 + W_p^2)`;
//! * [`slipstream`]: `v = k_s v0`, `k_s = 1 + s/sqrt(s^2 + R^2)` and the
//!   stream-tube diameter from continuity;
//! * [`rbf`] and [`metamodel`]: Gaussian RBF networks trained on Latin-hypercube
//!   samples with orthogonal-least-squares centre selection;
//! * [`motor`]: the brushless motor of equation (8),
//!   `T_m = K_t (V_e/R_m - I_0)(1 - (K_t/V_e) omega)`.
//!
//! * [`metamodel_cache`]: trained metamodels cached on disk;
//! * [`bundle`]: the built-in reference vehicle's data files.
//!
//! SI units inside; angles in radians except where a name ends in `_deg`.
//!
//! This crate owns the component models; it must not know the whole vehicle (that
//! is `tailsit-dynamics`), solvers or front ends.
//!
//! ```
//! use tailsit_aero::motor::Motor;
//! let m = Motor::default(); // K_V 985 rpm/V, R_m 0.04 ohm, I_0 2 A
//! let out = m.eval(9.5, 600.0);
//! assert!(out.torque_nm > 0.0 && out.current_a > 2.0);
//! ```
#![warn(missing_docs)]

pub mod airfoil;
pub mod bundle;
pub mod dense_dual;
mod error;
pub mod metamodel;
pub mod metamodel_cache;
pub mod motor;
pub mod propeller;
pub mod rbf;
pub mod real;
pub mod slipstream;
pub mod table;
pub mod wing;

pub use airfoil::{SectionCoeffs, SectionData};
pub use error::AeroError;
pub use metamodel::{MetamodelSettings, PropellerMetamodel};
pub use metamodel_cache::{CacheOutcome, MetamodelCache};
pub use motor::Motor;
pub use propeller::{Propeller, PropellerOutput};
pub use real::Real;
pub use wing::{HldConfig, HldParams, WingCurves};
