//! `freeswing solve ARM --failed-joint K --at X,Y`: every zero-torque configuration.

use crate::arm;
use crate::cli::SolveArgs;
use crate::error::CliError;
use crate::output::{Outputs, finish};
use freeswing::model::LimitPolicy;
use freeswing::regions::Rest;
use freeswing::{Method, MethodChoice, PointSolver, SolveOptions, Stability};
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Serialize)]
struct SolutionOut {
    q: Vec<f64>,
    psi: Option<[f64; 3]>,
    /// `"free"`, `"lower_stop"` or `"upper_stop"`.
    rest: &'static str,
    /// The torque an actuator would need on the failed joint (pressing it into a stop).
    torque: f64,
    stable: bool,
    /// `"stable"`, `"unstable"` or `"neutral"`.
    stability: &'static str,
    margin: f64,
    residual: f64,
    within_limits: bool,
    multiplicity: usize,
}

#[derive(Serialize)]
struct Solve {
    arm: String,
    failed_joint: usize,
    point: Vec<f64>,
    method: &'static str,
    /// Numeric method: random starts tried and converged.
    starts: Option<usize>,
    converged: Option<usize>,
    /// Numeric method: converged starts dropped (outside the limits, or on a stop gravity pulls
    /// away from).
    dropped: Option<usize>,
    /// Whether joint limits and stops count (`--ignore-limits` turns them off).
    limits: bool,
    /// Numeric method on a redundant arm: more joints than the task needs.
    redundant: Option<bool>,
    /// The rests found form a family (a continuum): `solutions` are witnesses, not a count.
    family: bool,
    /// The family's largest dimension (0 when the rests are isolated).
    family_dimension: usize,
    /// `"stable"`, `"unstable_only"` or `"none_found"`: whether the point is reachable with a
    /// stable rest.
    reachable: &'static str,
    infinite: bool,
    /// Counts: null for a family.
    n_stable: Option<usize>,
    n_neutral: Option<usize>,
    n_all: Option<usize>,
    /// Of them, rests on a stop of the failed joint.
    n_on_stop: Option<usize>,
    solutions: Vec<SolutionOut>,
}

/// Witnesses shown for a family.
const WITNESSES: usize = 5;

fn out(r: &Rest) -> SolutionOut {
    SolutionOut {
        q: r.q.clone(),
        psi: r.psi,
        rest: r.rest.as_str(),
        torque: r.torque,
        stable: r.stability == Stability::Stable,
        stability: r.stability.as_str(),
        margin: r.margin,
        residual: r.residual,
        within_limits: r.within_limits,
        multiplicity: r.multiplicity,
    }
}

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
    let numeric = found.method == Method::Numeric;
    let family = found.is_family();
    let count = |v: usize| (!family).then_some(v);
    let shown: Vec<&Rest> = if family {
        found.witnesses(chain, WITNESSES)
    } else {
        found.rests.iter().collect()
    };
    let result = Solve {
        arm: chain.name().into(),
        failed_joint: failure.joint().number(),
        point: args.at.0.clone(),
        method: found.method.as_str(),
        starts: found.starts.map(|s| s.0),
        converged: found.starts.map(|s| s.1),
        dropped: found.dropped,
        limits: failure.limit_policy() == LimitPolicy::Respect && failure.has_limits(),
        redundant: numeric.then_some(found.redundant),
        family,
        family_dimension: found.family_dimension,
        reachable: found.reach().as_str(),
        infinite: found.infinite,
        n_stable: count(found.stable_count()),
        n_neutral: count(found.neutral_count()),
        n_all: count(found.count()),
        n_on_stop: count(found.on_stop_count()),
        solutions: shown.into_iter().map(out).collect(),
    };
    finish(outputs, args.json.as_deref(), &result, || text(&result))
}

fn text(result: &Solve) -> String {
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
