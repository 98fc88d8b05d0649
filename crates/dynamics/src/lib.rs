//! tailsit-dynamics: not yet written.
