//! The dynamics crate's error type.
use std::path::PathBuf;

/// Errors of the vehicle loader, the model and the simulator.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// An aero model failed to load or build.
    #[error(transparent)]
    Aero(#[from] tailsit_aero::AeroError),
    /// A table a vehicle file refers to could not be loaded (the table's own error,
    /// prefixed with the vehicle file and the field that names the table).
    #[error("{path}: field '{field}': {cause}")]
    Referenced {
        /// The vehicle file.
        path: PathBuf,
        /// The field naming the table (e.g. `propulsion.blade`).
        field: String,
        /// The table's error (it names the table file, line and column).
        cause: Box<tailsit_aero::AeroError>,
    },
    /// A vehicle file could not be read.
    #[error("{path}: cannot read: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
    /// A vehicle file is not valid TOML or has a missing, unknown or mistyped field.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message (it names the field and line).
        message: String,
    },
    /// A vehicle parameter is out of range.
    #[error("{path}: field '{field}' = {value}: {message}")]
    Invalid {
        /// The file (or `<built-in>`).
        path: PathBuf,
        /// Dotted field name.
        field: String,
        /// The value.
        value: String,
        /// Why it is refused.
        message: String,
    },
    /// An input to the model or the simulator is not finite or out of range.
    #[error("bad input: {0}")]
    Input(String),
    /// A model evaluation produced a non-finite number.
    #[error("non-finite model output at t = {time_s} s, state {state}: {what}")]
    NonFinite {
        /// Simulation time, s.
        time_s: f64,
        /// The state that produced it.
        state: String,
        /// Which quantity.
        what: String,
    },
    /// The caller's cancel flag stopped a simulation.
    #[error("interrupted at t = {time_s} s")]
    Interrupted {
        /// Simulation time reached, s.
        time_s: f64,
    },
}

#[cfg(test)]
mod tests {
    #[test]
    fn error_is_send_sync() {
        fn f<T: Send + Sync>() {}
        f::<super::DynamicsError>();
    }
}
