//! `freeswing task ARM --targets FILE`: which targets survive each joint's failure
//! (docs/tasks.md), as a table and JSON; the library's `freeswing::task::study` computes it.

use crate::arm::ArmSpec;
use crate::cli::TaskArgs;
use crate::commands::solve::read_points;
use crate::error::CliError;
use crate::output::{Outputs, finish};
use crate::progress::Progress;
use freeswing::SolveOptions;
use freeswing::task::{TaskOptions, TaskStudy, study};
use std::fmt::Write as _;

pub(crate) fn run(args: &TaskArgs) -> Result<(), CliError> {
    let outputs = Outputs::check(None, args.json.as_deref())?;
    let spec = ArmSpec::of(&args.arm)?;
    let arm = spec.load()?;
    let chain = &arm.chain;
    let m = chain.task_rows().count();
    let coordinates = if m == 2 { "x,y" } else { "x,y,z" };
    let targets = read_points(&args.targets, m, coordinates)?;
    let opts = TaskOptions {
        joints: args.joints.clone(),
        rates: args.rates.as_ref().map(|v| v.0.clone()),
        numeric: SolveOptions {
            starts: args.starts,
            seed: args.seed,
            until_stable: true,
            ..SolveOptions::default()
        },
    };
    let progress = Progress::new(args.quiet);
    let start = std::time::Instant::now();
    let s = study(chain, spec.policy(), &targets, &opts, &|d, t| {
        progress.set("task", d, t)
    })?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    finish(outputs, args.json.as_deref(), &s, || table(&s, seconds))
}

fn table(s: &TaskStudy, seconds: f64) -> String {
    let mut t = String::new();
    let n = s.targets.len();
    let _ = writeln!(
        t,
        "{}: {n} targets, {} reached by the healthy arm, {seconds:.1} s",
        s.arm, s.healthy_reached
    );
    let _ = writeln!(
        t,
        "  joint  mode    stable  neutral  only unstably    none   kept   not complete"
    );
    for j in &s.shares {
        let _ = writeln!(
            t,
            "  {:>5}  {:<5} {:>7} {:>8} {:>14} {:>7} {:>5.1} % {:>14}",
            j.joint,
            j.mode,
            j.stable,
            j.neutral,
            j.unstable_only,
            j.none,
            100.0 * j.kept,
            j.incomplete
        );
    }
    if let Some(w) = s.worst_joint {
        let _ = writeln!(
            t,
            "  worst: joint {w} (its failure keeps the fewest targets with a stable or neutral rest)"
        );
    }
    if let Some(e) = s.expected_share {
        let _ = writeln!(
            t,
            "  expected share of the targets reachable at the end of the mission: {:.1} %",
            100.0 * e
        );
    }
    let _ = writeln!(
        t,
        "  (kept: stably reached over the targets the healthy arm reaches; \"not complete\": found by search, so \"none\" is not a proof there)"
    );
    t
}
