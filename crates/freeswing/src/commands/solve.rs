//! `freeswing solve ARM --failed-joint K --at X,Y`: every zero-torque configuration.

use crate::arm;
use crate::cli::SolveArgs;
use crate::error::CliError;
use crate::output::{print_json, print_text};
use freeswing_gravity::Stability;
use freeswing_model::JacobianRows;
use freeswing_polyroot::{PlanarArm, PlanarSolution, SolutionSet};
use freeswing_trace::{SolveOptions, solve_zero_torque};
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Serialize)]
struct SolutionOut {
    q: Vec<f64>,
    psi: Option<[f64; 3]>,
    stable: bool,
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
    n_all: usize,
    solutions: Vec<SolutionOut>,
}

fn out(s: &PlanarSolution) -> SolutionOut {
    SolutionOut {
        q: s.q.to_vec(),
        psi: Some(s.psi),
        stable: s.stable,
        margin: s.margin,
        residual: s.residual,
        within_limits: s.within_limits,
        multiplicity: s.multiplicity,
    }
}

fn numeric(args: &SolveArgs, chain: &freeswing_model::Chain) -> Result<Solve, CliError> {
    let k = chain.joint_number(args.failed_joint)?;
    let task = chain.task_rows();
    if args.at.0.len() != task.count() {
        return Err(CliError::Usage(format!(
            "--at takes {} coordinates for this arm; got {}",
            task.count(),
            args.at.0.len()
        )));
    }
    let opts = SolveOptions {
        starts: args.starts,
        seed: args.seed,
        ..SolveOptions::default()
    };
    let r = solve_zero_torque(chain, k, &args.at.0, task, &opts)?;
    let sols: Vec<SolutionOut> = r
        .solutions
        .iter()
        .map(|s| SolutionOut {
            q: s.q.clone(),
            psi: None,
            stable: s.stability == Stability::Stable,
            margin: s.margin,
            residual: s.residual,
            within_limits: s.within_limits,
            multiplicity: 1,
        })
        .collect();
    let _ = JacobianRows::Position;
    Ok(Solve {
        arm: chain.name().into(),
        failed_joint: k.number(),
        point: args.at.0.clone(),
        method: "numeric",
        starts: Some(r.starts),
        converged: Some(r.converged),
        redundant: Some(r.redundant),
        infinite: false,
        n_stable: sols.iter().filter(|s| s.stable).count(),
        n_all: sols.len(),
        solutions: sols,
    })
}

pub(crate) fn run(args: &SolveArgs) -> Result<(), CliError> {
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let k = chain.joint_number(args.failed_joint)?;
    let planar = match PlanarArm::from_chain(chain) {
        Ok(p) if !args.numeric => p,
        _ => {
            let result = numeric(args, chain)?;
            return report(args, &result);
        }
    };
    let point = match args.at.0.as_slice() {
        [x, y] => [*x, *y],
        other => {
            return Err(CliError::Usage(format!(
                "--at takes x,y for a planar arm; got {} numbers",
                other.len()
            )));
        }
    };
    let set = match planar.solve(k, point) {
        Ok(s) => s,
        // A spring on the failed joint: the polynomial method does not apply.
        Err(freeswing_polyroot::PlanarError::Spring(_)) => {
            let result = numeric(args, chain)?;
            return report(args, &result);
        }
        Err(e) => return Err(e.into()),
    };
    let (infinite, sols) = match set {
        SolutionSet::Infinite => (true, Vec::new()),
        SolutionSet::Finite(s) => (false, s),
    };
    let result = Solve {
        arm: chain.name().into(),
        failed_joint: k.number(),
        point: point.to_vec(),
        method: "polyroot",
        starts: None,
        converged: None,
        redundant: None,
        infinite,
        n_stable: sols
            .iter()
            .filter(|s| s.stable)
            .map(|s| s.multiplicity)
            .sum(),
        n_all: sols.iter().map(|s| s.multiplicity).sum(),
        solutions: sols.iter().map(out).collect(),
    };
    report(args, &result)
}

fn report(args: &SolveArgs, result: &Solve) -> Result<(), CliError> {
    if args.json {
        return print_json(result);
    }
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
            "{} zero-torque configurations, {} stable",
            result.n_all, result.n_stable
        );
        for (i, s) in result.solutions.iter().enumerate() {
            let q: Vec<String> = s.q.iter().map(|v| format!("{v:>9.6}")).collect();
            let _ = writeln!(
                t,
                "  {}. q = ({})  {}{}{}  residual {:.1e}",
                i + 1,
                q.join(", "),
                if s.stable { "stable  " } else { "unstable" },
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
    print_text(&t)
}
