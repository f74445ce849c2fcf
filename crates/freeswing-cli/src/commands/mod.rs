//! One module per subcommand.

mod draw;
mod info;
mod map;
mod parts;
mod regions;
mod report;
mod solve;
mod task;
mod torque;
mod trace;
pub(crate) mod workspace;

use crate::cli::{Cli, Command};
use crate::error::CliError;

pub(crate) fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Info(a) => info::run(&a),
        Command::Torque(a) => torque::run(&a),
        Command::Solve(a) => solve::run(&a),
        Command::Map(a) => map::run(&a),
        Command::Draw(a) => draw::run(&a),
        Command::Trace(a) => trace::run(&a),
        Command::Regions(a) => regions::run(&a),
        Command::Workspace(a) => workspace::run(&a),
        Command::Report(a) => report::run(&a),
        Command::Merge(a) => parts::merge(&a),
        Command::Task(a) => task::run(&a),
    }
}

/// The values a command line holds beyond what clap checks (the slice plane), checked without
/// loading an arm.
pub(crate) fn check_values(cli: &Cli) -> Result<(), CliError> {
    let plane = match &cli.command {
        Command::Trace(a) => a.plane.as_deref(),
        Command::Regions(a) => a.plane.as_deref(),
        _ => None,
    };
    trace::plane_arg(plane)?;
    Ok(())
}
