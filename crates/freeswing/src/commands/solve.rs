//! `freeswing solve ARM --failed-joint K --at X,Y`: every zero-torque configuration.

use crate::arm;
use crate::cli::SolveArgs;
use crate::error::CliError;
use crate::output::{print_json, print_text};
use freeswing_polyroot::{PlanarArm, PlanarSolution, SolutionSet};
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Serialize)]
struct SolutionOut {
    q: [f64; 3],
    psi: [f64; 3],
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
    point: [f64; 2],
    method: &'static str,
    infinite: bool,
    n_stable: usize,
    n_all: usize,
    solutions: Vec<SolutionOut>,
}

fn out(s: &PlanarSolution) -> SolutionOut {
    SolutionOut {
        q: s.q,
        psi: s.psi,
        stable: s.stable,
        margin: s.margin,
        residual: s.residual,
        within_limits: s.within_limits,
        multiplicity: s.multiplicity,
    }
}

pub(crate) fn run(args: &SolveArgs) -> Result<(), CliError> {
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let k = chain.joint_number(args.failed_joint)?;
    let point = match args.at.0.as_slice() {
        [x, y] => [*x, *y],
        other => {
            return Err(CliError::Usage(format!(
                "--at takes x,y for a planar arm; got {} numbers",
                other.len()
            )));
        }
    };
    let planar = PlanarArm::from_chain(chain).map_err(|e| {
        CliError::Usage(format!(
            "{e}. The polynomial method is the only solver so far; the general numeric solver comes with the tracer"
        ))
    })?;
    let set = planar.solve(k, point)?;
    let (infinite, sols) = match set {
        SolutionSet::Infinite => (true, Vec::new()),
        SolutionSet::Finite(s) => (false, s),
    };
    let result = Solve {
        arm: chain.name().into(),
        failed_joint: k.number(),
        point,
        method: "polyroot",
        infinite,
        n_stable: sols
            .iter()
            .filter(|s| s.stable)
            .map(|s| s.multiplicity)
            .sum(),
        n_all: sols.iter().map(|s| s.multiplicity).sum(),
        solutions: sols.iter().map(out).collect(),
    };
    if args.json {
        return print_json(&result);
    }
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{}: joint {} failed, tip at ({}, {}), polynomial method",
        result.arm, result.failed_joint, point[0], point[1]
    );
    if infinite {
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
            let _ = writeln!(
                t,
                "  {}. q = ({:>9.6}, {:>9.6}, {:>9.6})  {}{}{}  residual {:.1e}",
                i + 1,
                s.q[0],
                s.q[1],
                s.q[2],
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
