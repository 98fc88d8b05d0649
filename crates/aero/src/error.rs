//! The aero crate's error type.
use std::path::PathBuf;

/// Everything that can go wrong while loading or building an aero model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AeroError {
    /// A file could not be read.
    #[error("{path}: cannot read: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        cause: std::io::Error,
    },
    /// A table file is malformed.
    #[error("{path}:{line}: column '{column}': {message}")]
    Table {
        /// The file.
        path: PathBuf,
        /// 1-based line number (0 when the problem is the file as a whole).
        line: usize,
        /// Column name (or `-` when not column-specific).
        column: String,
        /// What is wrong.
        message: String,
    },
    /// A model parameter is out of its physical range.
    #[error("invalid parameter '{name}' = {value}: {message}")]
    Parameter {
        /// Parameter name with unit.
        name: String,
        /// The rejected value.
        value: f64,
        /// Why it is rejected.
        message: String,
    },
    /// A numerical procedure failed.
    #[error("numerical failure in {what}: {message}")]
    Numerical {
        /// Which procedure.
        what: String,
        /// Details.
        message: String,
    },
}

impl AeroError {
    pub(crate) fn param(name: &str, value: f64, message: &str) -> Self {
        AeroError::Parameter {
            name: name.to_string(),
            value,
            message: message.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn error_is_send_sync() {
        fn assert_send_sync<T: Send + Sync>() {}
        assert_send_sync::<super::AeroError>();
    }
}
