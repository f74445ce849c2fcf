//! The `freeswing` command-line tool as a library: the binary's `main` is [`run`]; [`parse`]
//! checks arguments without running anything (for the argument fuzzer).

mod arm;
mod cli;
mod commands;
mod error;
mod output;
mod progress;

use clap::Parser;
use std::ffi::OsString;

/// Parses and runs one command line (`args` including the program name); returns the exit code
/// (0 success, 1 failure, 2 bad input; clap's own code for `--help` and usage errors), having
/// printed the result or the error.
pub fn run(args: impl IntoIterator<Item = OsString>) -> u8 {
    let cli = match cli::Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = e.exit_code();
            let _ = e.print();
            return u8::try_from(code).unwrap_or(error::EXIT_BAD_INPUT);
        }
    };
    match commands::run(cli) {
        Ok(()) => 0,
        Err(e) if e.is_broken_pipe() => e.exit_code(),
        Err(e) => {
            eprintln!("error: {}", output::terminal_safe(&e.to_string()));
            e.exit_code()
        }
    }
}

/// Parses a command line and the values inside it (numbers, angles, planes) without loading an
/// arm or writing anything; `Err` with the message a user would see.
pub fn parse(args: impl IntoIterator<Item = OsString>) -> Result<(), String> {
    let cli = cli::Cli::try_parse_from(args).map_err(|e| e.to_string())?;
    commands::check_values(&cli).map_err(|e| e.to_string())
}
