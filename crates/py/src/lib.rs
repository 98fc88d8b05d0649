//! # tailsit-py
//!
//! The `tailsit` Python module (`import tailsit`). This crate only converts types
//! (`conv.rs`), maps errors to the `tailsit.TailsitError` hierarchy (`errors.rs`) and
//! releases the GIL around every call that can take more than a moment
//! (`interrupt.rs`); the bindings are grouped by what they bind (`vehicle.rs`, `trim.rs`,
//! `transition.rs`, `simulate.rs`, `linear.rs`). The physics, the solvers and the file formats live
//! in the library crates; this crate depends on no CLI code.
#![warn(missing_docs)]
#![allow(clippy::useless_conversion)] // pyo3's PyResult conversions

mod conv;
mod errors;
mod fly;
mod interrupt;
mod linear;
mod prelude;
mod simulate;
mod study;
mod transition;
mod trim;
mod vehicle;

use errors::{InputError, SolverError, TailsitError, VehicleFileError};
use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _tailsit(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("TailsitError", m.py().get_type::<TailsitError>())?;
    m.add("VehicleFileError", m.py().get_type::<VehicleFileError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("SolverError", m.py().get_type::<SolverError>())?;
    m.add_class::<vehicle::Vehicle>()?;
    m.add_class::<transition::TransitionNlp>()?;
    // the final-time factors of a transition solve's starts (times t_f_guess_s)
    m.add(
        "START_FACTORS",
        tailsit_transition::solve::START_FACTORS.to_vec(),
    )?;
    // the intervals the starts are solved on when a solve has more
    m.add("COARSE_NODES", tailsit_transition::solve::COARSE_NODES)?;
    // the active-set tries of the second copy of each start (0: no copy)
    m.add(
        "COARSE_ACTIVE_SET_TRIES",
        tailsit_transition::solve::COARSE_ACTIVE_SET_TRIES,
    )?;
    m.add("RETIME_ROUNDS", tailsit_transition::solve::RETIME_ROUNDS)?;
    m.add(
        "FINE_RETIME_ROUNDS",
        tailsit_transition::solve::FINE_RETIME_ROUNDS,
    )?;
    // the KKT measure from which a multi-start's fine-mesh QPs, and a single solve's, are
    // refined (None: always)
    m.add(
        "FINE_QP_REFINEMENT_BELOW_KKT",
        tailsit_transition::solve::FINE_QP_REFINEMENT_BELOW_KKT,
    )?;
    // the KKT measure from which a single solve's QPs are first tried on predicted
    // active sets (None: never)
    m.add(
        "SINGLE_QP_ACTIVE_SET_BELOW_KKT",
        tailsit_transition::solve::SINGLE_QP_ACTIVE_SET_BELOW_KKT,
    )?;
    m.add_function(wrap_pyfunction!(vehicle::airfoil_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle::write_reference_vehicle, m)?)?;
    m.add_function(wrap_pyfunction!(trim::trim_point, m)?)?;
    m.add_function(wrap_pyfunction!(trim::trim_grid, m)?)?;
    m.add_function(wrap_pyfunction!(trim::trim_envelope, m)?)?;
    m.add_function(wrap_pyfunction!(trim::trim_residual, m)?)?;
    m.add_function(wrap_pyfunction!(transition::transition, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(linear::linearize, m)?)?;
    m.add_function(wrap_pyfunction!(linear::stability_grid, m)?)?;
    m.add_function(wrap_pyfunction!(fly::fly, m)?)?;
    m.add_function(wrap_pyfunction!(fly::wind_limits, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_size, m)?)?;
    m.add_function(wrap_pyfunction!(study::study_rows, m)?)?;
    Ok(())
}
