//! The command line's argument definitions and handlers (the binary's own modules).

/// `println!` that returns the write error (a closed pipe, a full disk) instead of panicking;
/// for a function returning `anyhow::Result`.
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($t)*).map_err($crate::cli::io::stdout_error)?
    }};
}

pub mod args;
pub mod deferred;
pub mod figures;
pub mod fit;
pub mod flutter;
pub mod harmonics;
pub mod io;
pub mod manifest;
pub mod model;
pub mod pipeline;
pub mod progress;
pub mod simulate;
pub mod tables;
pub mod validate;
