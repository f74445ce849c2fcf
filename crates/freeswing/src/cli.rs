//! Command-line arguments.

use clap::{Args, Parser, Subcommand};

/// What a robot arm can still reach, and how, after one joint loses its actuator torque and
/// swings freely under gravity (English & Maciejewski, "Robotic Workspaces after a Free-Swinging
/// Failure").
///
/// ARM is a path to an arm file (TOML, docs/arm-format.md) or the name of an embedded arm:
/// paper-planar, paper-planar-offset, paper-planar-spring, paper-spatial.
#[derive(Debug, Parser)]
#[command(name = "freeswing", version, about, long_about)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Show an arm: its joint table, masses, total mass, reach and gravity.
    Info(InfoArgs),
}

/// The arm to work on.
#[derive(Debug, Args)]
pub(crate) struct ArmArg {
    /// Arm file (TOML) or embedded arm name.
    #[arg(value_name = "ARM")]
    pub(crate) arm: String,
}

#[derive(Debug, Args)]
pub(crate) struct InfoArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// Print machine-readable JSON on stdout instead of the table.
    #[arg(long)]
    pub(crate) json: bool,
}
