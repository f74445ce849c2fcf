//! The `freeswing` command-line tool.

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(freeswing_cli::run(std::env::args_os()))
}
