//! The `stallfit` command line: parses arguments, dispatches to one handler per command
//! (`cli::<command>::run`), and maps errors to exit codes. The library does the work.

use clap::Parser;
use std::process::ExitCode;

mod cli;
use cli::io::StdoutError;

/// The error and its causes, once each: a cause whose text its parent already shows (the OS
/// error inside an error that names the file) is not repeated.
fn error_chain(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let c = cause.to_string();
        if !text.contains(&c) {
            if !text.is_empty() {
                text += ": ";
            }
            text += &c;
        }
    }
    text
}

fn main() -> ExitCode {
    match cli::args::Cli::parse().command.run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if e.downcast_ref::<StdoutError>()
                .is_some_and(StdoutError::is_closed_pipe)
            {
                // The reader went away (`| head`): end quietly, as Unix tools do.
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {}", error_chain(&e));
            ExitCode::FAILURE
        }
    }
}
