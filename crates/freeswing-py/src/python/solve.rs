//! A point's rests as a dict with the keys of `freeswing solve --json` (docs/json.md).

use freeswing::model::LimitPolicy;
use freeswing::regions::Rest;
use freeswing::{Failure, Method, PointSolutions, Stability};
use pyo3::prelude::*;

/// One rest.
#[derive(IntoPyObject)]
pub(crate) struct SolutionOut {
    q: Vec<f64>,
    psi: Option<[f64; 3]>,
    rest: &'static str,
    torque: f64,
    stable: bool,
    stability: &'static str,
    margin: f64,
    residual: f64,
    within_limits: bool,
    multiplicity: usize,
}

impl SolutionOut {
    fn of(r: &Rest) -> SolutionOut {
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
}

/// A solve's answer (the counts `None` for a family, whose `solutions` are witnesses).
#[derive(IntoPyObject)]
pub(crate) struct SolveOut {
    arm: String,
    failed_joint: usize,
    point: Vec<f64>,
    method: &'static str,
    starts: Option<usize>,
    converged: Option<usize>,
    dropped: Option<usize>,
    limits: bool,
    redundant: Option<bool>,
    family: bool,
    family_dimension: usize,
    reachable: &'static str,
    infinite: bool,
    n_stable: Option<usize>,
    n_neutral: Option<usize>,
    n_all: Option<usize>,
    n_on_stop: Option<usize>,
    solutions: Vec<SolutionOut>,
}

impl SolveOut {
    /// The answer `found` at `point` for `failure`, with at most `witnesses` witnesses of a
    /// family.
    pub(crate) fn of(
        failure: &Failure<'_>,
        point: Vec<f64>,
        found: &PointSolutions,
        witnesses: usize,
    ) -> SolveOut {
        let chain = failure.chain();
        let family = found.is_family();
        let count = |v: usize| (!family).then_some(v);
        let shown: Vec<&Rest> = if family {
            found.witnesses(chain, witnesses)
        } else {
            found.rests.iter().collect()
        };
        SolveOut {
            arm: chain.name().into(),
            failed_joint: failure.joint().number(),
            point,
            method: found.method.as_str(),
            starts: found.starts.map(|s| s.0),
            converged: found.starts.map(|s| s.1),
            dropped: found.dropped,
            limits: failure.limit_policy() == LimitPolicy::Respect && failure.has_limits(),
            redundant: (found.method == Method::Numeric).then_some(found.redundant),
            family,
            family_dimension: found.family_dimension,
            reachable: found.reach().as_str(),
            infinite: found.infinite,
            n_stable: count(found.stable_count()),
            n_neutral: count(found.neutral_count()),
            n_all: count(found.count()),
            n_on_stop: count(found.on_stop_count()),
            solutions: shown.into_iter().map(SolutionOut::of).collect(),
        }
    }
}
