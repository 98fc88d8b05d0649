//! tailsit-transition: not yet written (see the issue tracker).
