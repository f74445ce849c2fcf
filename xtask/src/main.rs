//! `cargo xtask`: project tasks for freeswing.
//!
//! * `figures [--quick] [--bless]`: the paper-figure regression suite: Figures 2-10 regenerated
//!   into `target/figures/` (SVG and PNG), the facts of docs/conventions.md and the agreement between the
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
    /// Run the checks CI runs (`.ci/run`): formatting, clippy with warnings denied, the tests,
    /// the quick figure suite, the examples, packaging.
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

/// Runs `.ci/run`, so that the task and CI can never disagree.
fn check() -> Result<(), String> {
    eprintln!("xtask: bash .ci/run");
    let status = Command::new("bash")
        .current_dir(root())
        .arg(".ci/run")
        .status()
        .map_err(|e| format!("cannot run bash: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!(".ci/run failed ({status})"))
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

#[cfg(test)]
mod tests {
    /// The quick paper-figure regression (`cargo xtask figures --quick`), run by the test
    /// command (`cargo test --workspace --release`), so that CI builds the suite once, with the
    /// tests, instead of again with the xtask binary's own features.
    #[test]
    fn the_quick_paper_figure_regression_passes() {
        let passed = super::figures::run(true, false, &super::root()).unwrap();
        assert!(
            passed,
            "some figure checks failed (see the list above and target/figures/report.md)"
        );
    }
}
