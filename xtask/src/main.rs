//! `cargo xtask`: project tasks for freeswing.
//!
//! * `figures [--quick] [--bless]`: the paper-figure regression suite: Figures 2-10 regenerated
//!   into `target/figures/` (SVG and PNG), the facts of design.md and the agreement between the
//!   methods checked, numbers compared with `fixtures/golden/`, `report.md` and `report.json`.
//! * `bench`: the criterion benchmarks, with the table in `docs/performance.md` rewritten.
//! * `check`: the same checks as `.ci/run`.

mod bench;
mod figures;
mod golden;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::{Command, ExitCode};

/// Project tasks for freeswing (run as `cargo xtask TASK`).
#[derive(Debug, Parser)]
#[command(name = "cargo xtask", version, about)]
struct Xtask {
    #[command(subcommand)]
    task: Task,
}

#[derive(Debug, Subcommand)]
enum Task {
    /// Run the checks CI runs: formatting, clippy with warnings denied, the tests, the quick
    /// figure suite.
    Check,
    /// Regenerate the paper's Figures 2-10 and check them (exit code 1 on any failure).
    Figures {
        /// Coarse version (80 x 80 maps, fewer starts), as CI runs it.
        #[arg(long)]
        quick: bool,
        /// Rewrite the golden files after an intended change and list what changed.
        #[arg(long)]
        bless: bool,
    },
    /// Run the criterion benchmarks and rewrite the table in docs/performance.md.
    Bench,
}

fn root() -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    p.canonicalize().unwrap_or(p)
}

fn cargo(args: &[&str]) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("xtask: cargo {}", args.join(" "));
    let status = Command::new(&cargo)
        .current_dir(root())
        .args(args)
        .status()
        .map_err(|e| format!("cannot run {cargo}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`cargo {}` failed ({status})", args.join(" ")))
    }
}

fn check() -> Result<(), String> {
    cargo(&["fmt", "--all", "--check"])?;
    cargo(&[
        "clippy",
        "--workspace",
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ])?;
    cargo(&["test", "--workspace", "--release"])?;
    match figures::run(true, false, &root())? {
        true => Ok(()),
        false => Err("the figure suite failed".into()),
    }
}

fn main() -> ExitCode {
    let result = match Xtask::parse().task {
        Task::Check => check(),
        Task::Figures { quick, bless } => match figures::run(quick, bless, &root()) {
            Ok(true) => Ok(()),
            Ok(false) => Err(
                "some figure checks failed (see the list above and target/figures/report.md)"
                    .into(),
            ),
            Err(e) => Err(e),
        },
        Task::Bench => bench::run(&root()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
