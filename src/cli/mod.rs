//! The command line's argument definitions and handlers (the binary's own modules).

pub mod args;
pub mod fit;
pub mod io;
pub mod pipeline;
pub mod progress;
pub mod simulate;
