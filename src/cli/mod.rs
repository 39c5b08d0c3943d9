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
pub mod fit;
pub mod io;
pub mod pipeline;
pub mod progress;
pub mod simulate;
