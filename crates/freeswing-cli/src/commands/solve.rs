//! `freeswing solve ARM --failed-joint K --at X,Y`: every zero-torque configuration.

use crate::arm;
use crate::cli::SolveArgs;
use crate::error::CliError;
use crate::output::{Outputs, finish};
use freeswing::regions::Rest;
use freeswing::{Failure, Method, MethodChoice, PointSolver, SolveOptions, Stability};
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Serialize)]
struct SolutionOut {
    q: Vec<f64>,
    psi: Option<[f64; 3]>,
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
    /// Numeric method on a redundant arm: the solutions are samples of a family.
    redundant: Option<bool>,
    infinite: bool,
    n_stable: usize,
    n_neutral: usize,
    n_all: usize,
    solutions: Vec<SolutionOut>,
}

fn out(r: &Rest) -> SolutionOut {
    SolutionOut {
        q: r.q.clone(),
        psi: r.psi,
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
    let failure = Failure::from_number(chain, args.failed_joint)?;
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
        solutions: found.rests.iter().map(out).collect(),
    };
    finish(outputs, args.json.as_deref(), &result, || text(&result))
}

fn text(result: &Solve) -> String {
    let mut t = String::new();
    let at: Vec<String> = result.point.iter().map(|v| v.to_string()).collect();
    let method = match result.method {
        "numeric" => format!(
            "numeric solver, {} of {} starts converged",
            result.converged.unwrap_or(0),
            result.starts.unwrap_or(0)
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
            "{} zero-torque configurations, {} stable{}",
            result.n_all,
            result.n_stable,
            if result.n_neutral > 0 {
                format!(", {} neutral", result.n_neutral)
            } else {
                String::new()
            }
        );
        for (i, s) in result.solutions.iter().enumerate() {
            let q: Vec<String> = s.q.iter().map(|v| format!("{v:>9.6}")).collect();
            let _ = writeln!(
                t,
                "  {}. q = ({})  {:<8}{}{}  residual {:.1e}",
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
