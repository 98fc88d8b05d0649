//! tailsit-cli: not yet written.
