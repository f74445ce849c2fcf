//! `freeswing solve ARM --failed-joint K --at X,Y`: every zero-torque configuration.

use crate::arm;
use crate::cli::SolveArgs;
use crate::error::CliError;
use crate::output::{Outputs, finish};
use freeswing::documents::SolveDoc;
use freeswing::{MethodChoice, PointSolver, SolveOptions};
use std::fmt::Write as _;

/// Witnesses shown of a family of rests.
const WITNESSES: usize = 5;

pub(crate) fn run(args: &SolveArgs) -> Result<(), CliError> {
    let outputs = Outputs::check(None, args.json.as_deref())?;
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let failure = arm::failure(chain, &args.arm, args.failed_joint)?;
    let choice = if args.numeric {
        MethodChoice::Numeric
    } else {
        MethodChoice::Automatic
    };
    let numeric = SolveOptions {
        starts: args.starts,
        seed: args.seed,
        ..SolveOptions::default()
    };
    let solver = PointSolver::new(&failure, choice, numeric);
    let m = failure.task().count();
    if args.at.0.len() != m {
        return Err(CliError::Usage(format!(
            "--at takes {m} coordinates for this arm ({}); got {}",
            if m == 2 { "x,y" } else { "x,y,z" },
            args.at.0.len()
        )));
    }
    let found = solver.solve(&args.at.0)?;
    let result = SolveDoc::of(&failure, args.at.0.clone(), &found, WITNESSES);
    finish(outputs, args.json.as_deref(), &result, || text(&result))
}

fn text(result: &SolveDoc) -> String {
    let mut t = String::new();
    let at: Vec<String> = result.point.iter().map(|v| v.to_string()).collect();
    let method = match result.method {
        "numeric" => format!(
            "numeric solver, {} of {} starts converged{}",
            result.converged.unwrap_or(0),
            result.starts.unwrap_or(0),
            match result.dropped {
                Some(d) if d > 0 => format!(
                    " ({d} dropped: outside the limits, or on a stop gravity pulls away from)"
                ),
                _ => String::new(),
            }
        ),
        _ => "polynomial method".to_string(),
    };
    let _ = writeln!(
        t,
        "{}: joint {} failed, tip at ({}), {method}",
        result.arm,
        result.failed_joint,
        at.join(", ")
    );
    if result.family {
        let _ = writeln!(
            t,
            "the rests reaching this point form a family of dimension {} (a continuum, not a count): {}",
            result.family_dimension,
            match result.reachable {
                "stable" => "reachable with a stable rest",
                "unstable_only" => "reachable, but only with unstable rests found",
                _ => "no rest found",
            }
        );
        let _ = writeln!(
            t,
            "{} witnesses{}, as different as the starts found them, stable first:",
            result.solutions.len(),
            if result.limits {
                " within the joint limits"
            } else {
                ""
            }
        );
    } else if result.infinite {
        let _ = writeln!(
            t,
            "infinitely many zero-torque configurations reach this point"
        );
    } else {
        let (all, stable, neutral, on_stop) = (
            result.n_all.unwrap_or(0),
            result.n_stable.unwrap_or(0),
            result.n_neutral.unwrap_or(0),
            result.n_on_stop.unwrap_or(0),
        );
        let _ = writeln!(
            t,
            "{all} rest configurations{}, {stable} stable{}{}",
            if result.limits {
                " within the joint limits"
            } else {
                ""
            },
            if neutral > 0 {
                format!(", {neutral} neutral")
            } else {
                String::new()
            },
            if on_stop > 0 {
                format!(", {on_stop} on a stop of joint {}", result.failed_joint)
            } else {
                String::new()
            }
        );
    }
    if !result.infinite {
        for (i, s) in result.solutions.iter().enumerate() {
            let q: Vec<String> = s.q.iter().map(|v| format!("{v:>9.6}")).collect();
            let rest = match s.rest {
                "lower_stop" => format!("  on the lower stop (tau {:.4} N m)", s.torque),
                "upper_stop" => format!("  on the upper stop (tau {:.4} N m)", s.torque),
                _ => String::new(),
            };
            let _ = writeln!(
                t,
                "  {}. q = ({})  {:<8}{rest}{}{}  residual {:.1e}",
                i + 1,
                q.join(", "),
                s.stability,
                if s.within_limits {
                    ""
                } else {
                    "  outside limits"
                },
                if s.multiplicity > 1 {
                    "  on a fold (counts twice)"
                } else {
                    ""
                },
                s.residual
            );
        }
    }
    t
}
