//! tailsit-trim: not yet written (see the issue tracker).
