//! tailsit-py: not yet written.
