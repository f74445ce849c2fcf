//! One module per subcommand.

mod info;
mod torque;

use crate::cli::{Cli, Command};
use crate::error::CliError;

pub(crate) fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Info(a) => info::run(&a),
        Command::Torque(a) => torque::run(&a),
    }
}
