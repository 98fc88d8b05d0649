//! The exception tree and one mapping per error variant of the library crates.
//!
//! `TailsitError` is the base; `VehicleFileError` (a vehicle file or table is
//! missing, malformed or out of range), `InputError` (an argument is invalid) and
//! `SolverError` (a trim, optimisation or simulation did not succeed) derive from it.
//! An interrupted run raises `KeyboardInterrupt`; a file that cannot be written,
//! `OSError`. Every library error reaches Python through [`py_err`], which picks the
//! class from the error's variant, never from the call site.
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt, PyOSError};
use pyo3::PyErr;
use tailsit_aero::AeroError;
use tailsit_dynamics::DynamicsError;
use tailsit_fly::FlyError;
use tailsit_io::mcap_log::McapLogError;
use tailsit_io::plot::PlotError;
use tailsit_io::vehicle_files::VehicleFilesError;
use tailsit_linear::LinearError;
use tailsit_transition::problem::TransitionError;
use tailsit_trim::GridError;

create_exception!(
    _tailsit,
    TailsitError,
    PyException,
    "Base class of every tailsit error."
);
create_exception!(
    _tailsit,
    VehicleFileError,
    TailsitError,
    "A vehicle file or table is missing, malformed or out of range."
);
create_exception!(
    _tailsit,
    InputError,
    TailsitError,
    "An argument is invalid (shape, dtype, NaN, range)."
);
create_exception!(
    _tailsit,
    SolverError,
    TailsitError,
    "A trim, optimisation or simulation did not succeed."
);

/// An argument error raised by the wheel's own checks (shapes, dtypes, names).
pub(crate) fn input_err(e: impl std::fmt::Display) -> PyErr {
    InputError::new_err(e.to_string())
}

/// A library error as the Python exception of its variant.
pub(crate) fn py_err<E: ToPyErr>(e: E) -> PyErr {
    e.to_py_err()
}

/// The Python exception of an error, chosen per variant.
pub(crate) trait ToPyErr: std::fmt::Display {
    /// The exception.
    fn to_py_err(self) -> PyErr;
}

impl ToPyErr for AeroError {
    fn to_py_err(self) -> PyErr {
        let m = self.to_string();
        match self {
            AeroError::Io { .. } | AeroError::Table { .. } | AeroError::Parameter { .. } => {
                VehicleFileError::new_err(m)
            }
            AeroError::Numerical { .. } => SolverError::new_err(m),
            _ => TailsitError::new_err(m),
        }
    }
}

impl ToPyErr for DynamicsError {
    fn to_py_err(self) -> PyErr {
        let m = self.to_string();
        match self {
            DynamicsError::Aero(e) => e.to_py_err(),
            DynamicsError::Referenced { .. }
            | DynamicsError::Io { .. }
            | DynamicsError::Parse { .. }
            | DynamicsError::Invalid { .. } => VehicleFileError::new_err(m),
            DynamicsError::Input(_) => InputError::new_err(m),
            DynamicsError::NonFinite { .. } => SolverError::new_err(m),
            DynamicsError::Interrupted { .. } => PyKeyboardInterrupt::new_err(m),
            _ => TailsitError::new_err(m),
        }
    }
}

impl ToPyErr for FlyError {
    fn to_py_err(self) -> PyErr {
        let m = self.to_string();
        match self {
            FlyError::Input(_) => InputError::new_err(m),
            FlyError::Cancelled => PyKeyboardInterrupt::new_err(m),
            FlyError::Linear(e) => e.to_py_err(),
            FlyError::Dynamics(e) => e.to_py_err(),
            FlyError::Schedule(_) => SolverError::new_err(m),
            _ => TailsitError::new_err(m),
        }
    }
}

impl ToPyErr for LinearError {
    fn to_py_err(self) -> PyErr {
        let m = self.to_string();
        match self {
            LinearError::Grid(e) => e.to_py_err(),
            LinearError::Input(_) => InputError::new_err(m),
            LinearError::NotTrimmed { .. }
            | LinearError::NonFinite { .. }
            | LinearError::Eigen
            | LinearError::Riccati(_) => SolverError::new_err(m),
            _ => TailsitError::new_err(m),
        }
    }
}

impl ToPyErr for tailsit_dynamics::parallel::PoolError {
    fn to_py_err(self) -> PyErr {
        let m = self.to_string();
        match self {
            tailsit_dynamics::parallel::PoolError::TooMany { .. } => InputError::new_err(m),
            _ => SolverError::new_err(m),
        }
    }
}

impl ToPyErr for GridError {
    fn to_py_err(self) -> PyErr {
        let m = self.to_string();
        match self {
            GridError::Settings(_) => InputError::new_err(m),
            GridError::Threads(_) => SolverError::new_err(m),
            GridError::Cancelled => PyKeyboardInterrupt::new_err(m),
            GridError::Output(_) | GridError::Write { .. } => PyOSError::new_err(m),
            _ => TailsitError::new_err(m),
        }
    }
}

impl ToPyErr for TransitionError {
    fn to_py_err(self) -> PyErr {
        let m = self.to_string();
        match self {
            TransitionError::Settings(_) => InputError::new_err(m),
            TransitionError::NoTrim { .. } | TransitionError::InfeasibleBoundary { .. } => {
                SolverError::new_err(m)
            }
            _ => TailsitError::new_err(m),
        }
    }
}

impl ToPyErr for McapLogError {
    fn to_py_err(self) -> PyErr {
        PyOSError::new_err(self.to_string())
    }
}

impl ToPyErr for PlotError {
    fn to_py_err(self) -> PyErr {
        PyOSError::new_err(self.to_string())
    }
}

impl ToPyErr for VehicleFilesError {
    fn to_py_err(self) -> PyErr {
        let m = self.to_string();
        match self {
            VehicleFilesError::Exists(_) => InputError::new_err(m),
            _ => PyOSError::new_err(m),
        }
    }
}

impl ToPyErr for std::io::Error {
    fn to_py_err(self) -> PyErr {
        PyOSError::new_err(self.to_string())
    }
}
