//! `freeswing solve ARM --failed-joint K --at X,Y`: every zero-torque configuration.

use crate::arm;
use crate::cli::{SolveArgs, parse_values};
use crate::error::CliError;
use crate::output::{Outputs, finish, number};
use crate::progress::Progress;
use freeswing::documents::SolveDoc;
use freeswing::{FailureMode, MethodChoice, PointSolver, SolveOptions};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Witnesses shown of a family of rests.
const WITNESSES: usize = 5;

/// The most points a `--points` file may hold.
pub(crate) const MAX_POINTS: usize = 1_000_000;
/// The largest `--points` file read (bytes).
const MAX_POINTS_FILE: u64 = 256 * 1024 * 1024;

/// The batch document: one solve document per input point, in input order.
#[derive(serde::Serialize)]
struct Batch {
    arm: String,
    failed_joint: usize,
    method: &'static str,
    complete: bool,
    results: Vec<SolveDoc>,
}

pub(crate) fn run(args: &SolveArgs) -> Result<(), CliError> {
    let outputs = Outputs::check(None, args.json.as_deref())?;
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let failure = arm::in_mode(
        arm::failure(chain, &args.arm, args.failed_joint)?,
        &args.mode,
    )?;
    let m = failure.task().count();
    let coordinates = if m == 2 { "x,y" } else { "x,y,z" };
    // The points first: a bad file is refused before any solving.
    let points: Vec<Vec<f64>> = match (&args.at, &args.points) {
        (Some(at), _) => {
            if at.0.len() != m {
                return Err(CliError::Usage(format!(
                    "--at takes {m} coordinates for this arm ({coordinates}); got {}",
                    at.0.len()
                )));
            }
            vec![at.0.clone()]
        }
        (None, Some(file)) => read_points(file, m, coordinates)?,
        (None, None) => {
            return Err(CliError::Usage("give --at X,Y[,Z] or --points FILE".into()));
        }
    };
    match failure.mode() {
        FailureMode::Free | FailureMode::LockedAt(_) => {}
        mode => {
            return Err(CliError::Usage(format!(
                "solve answers a joint that swings freely or is locked at a value (--failure free or locked=A), not {mode}: the configurations at a point belong to one lock value"
            )));
        }
    }
    let choice = if args.numeric {
        MethodChoice::Numeric
    } else if args.intervals {
        MethodChoice::IntervalsFirst
    } else {
        MethodChoice::Automatic
    };
    let numeric = SolveOptions {
        starts: args.starts,
        seed: args.seed,
        ..SolveOptions::default()
    };
    // Checked whichever method answers: a bad option is an error, not ignored.
    numeric.validate()?;
    let solver = PointSolver::new(&failure, choice, numeric);
    if args.points.is_none() {
        let found = solver.solve(&points[0])?;
        let result = SolveDoc::of(&failure, points[0].clone(), &found, WITNESSES);
        return finish(outputs, args.json.as_deref(), &result, || {
            text(&result, solver.homotopy_note())
        });
    }
    let progress = Progress::new(args.quiet);
    let done = AtomicUsize::new(0);
    let total = points.len();
    let results: Vec<SolveDoc> = points
        .par_iter()
        .map(|p| {
            let found = solver.solve(p)?;
            progress.set("solve", done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(SolveDoc::of(&failure, p.clone(), &found, WITNESSES))
        })
        .collect::<Result<_, CliError>>()?;
    progress.finish();
    let batch = Batch {
        arm: chain.name().into(),
        failed_joint: failure.joint().number(),
        method: solver.method().as_str(),
        complete: results.iter().all(|r| r.complete),
        results,
    };
    finish(outputs, args.json.as_deref(), &batch, || batch_text(&batch))
}

/// The points of a `--points` file: one a line, `m` comma-separated coordinates each.
fn read_points(
    file: &std::path::Path,
    m: usize,
    coordinates: &str,
) -> Result<Vec<Vec<f64>>, CliError> {
    let shown = file.display();
    let size = std::fs::metadata(file)
        .map_err(|e| CliError::Usage(format!("cannot read the points file {shown}: {e}")))?
        .len();
    if size > MAX_POINTS_FILE {
        return Err(CliError::Usage(format!(
            "the points file {shown} is {size} bytes, more than the {MAX_POINTS_FILE} read"
        )));
    }
    let text = std::fs::read_to_string(file)
        .map_err(|e| CliError::Usage(format!("cannot read the points file {shown}: {e}")))?;
    let mut points = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let v = parse_values(line)
            .map_err(|e| CliError::Usage(format!("{shown}, line {}: {e}", i + 1)))?;
        if v.0.len() != m {
            return Err(CliError::Usage(format!(
                "{shown}, line {}: a point of this arm has {m} coordinates ({coordinates}); got {}",
                i + 1,
                v.0.len()
            )));
        }
        if points.len() == MAX_POINTS {
            return Err(CliError::Usage(format!(
                "{shown} holds more than {MAX_POINTS} points"
            )));
        }
        points.push(v.0);
    }
    if points.is_empty() {
        return Err(CliError::Usage(format!("{shown} holds no point")));
    }
    Ok(points)
}

fn batch_text(batch: &Batch) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{}: joint {} failed, {} points by {}{}",
        batch.arm,
        batch.failed_joint,
        batch.results.len(),
        batch.method,
        if batch.method == "numeric" {
            String::new()
        } else if batch.complete {
            ", every count complete and certified".to_string()
        } else {
            ", NOT every count complete (see the column)".to_string()
        }
    );
    let _ = writeln!(
        t,
        "{:>32}  {:>5}  {:>6}  complete",
        "point", "all", "stable"
    );
    for r in &batch.results {
        let p: Vec<String> = r.point.iter().map(|v| format!("{v:.4}")).collect();
        let count = |v: Option<usize>| v.map_or("-".to_string(), |v| v.to_string());
        let _ = writeln!(
            t,
            "{:>32}  {:>5}  {:>6}  {}",
            p.join(", "),
            if r.family {
                "family".to_string()
            } else {
                count(r.n_all)
            },
            if r.family {
                r.reachable.to_string()
            } else {
                count(r.n_stable)
            },
            r.complete
        );
    }
    t
}

fn text(result: &SolveDoc, homotopy_note: Option<&freeswing::rests::Unavailable>) -> String {
    let mut t = String::new();
    let at: Vec<String> = result.point.iter().map(|v| v.to_string()).collect();
    let method = match result.method {
        "numeric" => format!(
            "numeric solver, {} of {} starts converged{}{}",
            result.converged.unwrap_or(0),
            result.starts.unwrap_or(0),
            match result.dropped {
                Some(d) if d > 0 => format!(
                    " ({d} dropped: outside the limits, or on a stop gravity pulls away from)"
                ),
                _ => String::new(),
            },
            homotopy_note.map_or(String::new(), |n| format!(" (no homotopy: {n})"))
        ),
        "homotopy" => format!(
            "homotopy continuation, {} paths{}",
            result.paths.unwrap_or(0),
            if result.complete {
                ": complete, every real solution certified".to_string()
            } else {
                format!(
                    ": NOT complete ({} paths failed or ended at a solution that could not be certified)",
                    result.uncertain_paths.unwrap_or(0)
                )
            }
        ),
        "intervals" => format!(
            "interval search, {} boxes: complete, every real solution certified",
            result.boxes.unwrap_or(0)
        ),
        _ => "polynomial method".to_string(),
    };
    let locked = result.failure.angle;
    let how = match locked {
        Some(a) => format!("joint {} locked at {}", result.failed_joint, number(a, 4)),
        None => format!("joint {} failed", result.failed_joint),
    };
    let _ = writeln!(
        t,
        "{}: {how}, tip at ({}), {method}",
        result.arm,
        at.join(", ")
    );
    if let Some(note) = &result.answered_note {
        let _ = writeln!(t, "({note})");
    }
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
            if locked.is_some() {
                " (every one held by the lock)".to_string()
            } else if on_stop > 0 {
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
