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
    /// Numeric method on a redundant arm: the solutions are samples of a family.
    redundant: Option<bool>,
    infinite: bool,
    n_stable: usize,
    n_neutral: usize,
    n_all: usize,
    /// Of them, rests on a stop of the failed joint.
    n_on_stop: usize,
    solutions: Vec<SolutionOut>,
}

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
        infinite: found.infinite,
        n_stable: found.stable_count(),
        n_neutral: found
            .rests
            .iter()
            .filter(|r| r.stability == Stability::Neutral)
            .map(|r| r.multiplicity)
            .sum(),
        n_all: found.count(),
        n_on_stop: found.on_stop_count(),
        solutions: found.rests.iter().map(out).collect(),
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
    if result.redundant == Some(true) {
        let _ = writeln!(
            t,
            "the arm is redundant: these are samples of a family of configurations"
        );
    }
    if result.infinite {
        let _ = writeln!(
            t,
            "infinitely many zero-torque configurations reach this point"
        );
    } else {
        let _ = writeln!(
            t,
            "{} rest configurations{}, {} stable{}{}",
            result.n_all,
            if result.limits {
                " within the joint limits"
            } else {
                ""
            },
            result.n_stable,
            if result.n_neutral > 0 {
                format!(", {} neutral", result.n_neutral)
            } else {
                String::new()
            },
            if result.n_on_stop > 0 {
                format!(
                    ", {} on a stop of joint {}",
                    result.n_on_stop, result.failed_joint
                )
            } else {
                String::new()
            }
        );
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
