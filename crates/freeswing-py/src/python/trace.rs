//! A trace as a dict with the keys of `freeswing trace --json` (docs/json.md).

use freeswing::Failure;
use freeswing::trace::{AtLimit, Curve, Trace, held_reason};
use pyo3::prelude::*;

#[derive(IntoPyObject)]
struct PointOut {
    q: Vec<f64>,
    tip: [f64; 3],
    stable: bool,
}

#[derive(IntoPyObject)]
struct LimitOut {
    joint: usize,
    value: f64,
}

impl LimitOut {
    fn of(l: &AtLimit) -> LimitOut {
        LimitOut {
            joint: l.joint.number(),
            value: l.value,
        }
    }
}

#[derive(IntoPyObject)]
struct FoundByOut {
    random: usize,
    extremes: usize,
    ends: usize,
    releases: usize,
}

#[derive(IntoPyObject)]
struct CurveOut {
    kind: &'static str,
    rest: &'static str,
    alpha: Option<f64>,
    at_limit: Option<LimitOut>,
    at_limits: Vec<LimitOut>,
    closed: bool,
    status: &'static str,
    ends: [&'static str; 2],
    end_limits: [Option<LimitOut>; 2],
    starts: usize,
    found_by: FoundByOut,
    points: Vec<PointOut>,
}

impl CurveOut {
    fn of(c: &Curve) -> CurveOut {
        CurveOut {
            kind: c.kind.as_str(),
            rest: c.rest.as_str(),
            alpha: c.torque,
            at_limit: c.at_limits.first().map(LimitOut::of),
            at_limits: c.at_limits.iter().map(LimitOut::of).collect(),
            closed: c.closed(),
            status: c.status.as_str(),
            ends: c.ends.map(|e| e.as_str()),
            end_limits: c.end_limits.map(|l| l.as_ref().map(LimitOut::of)),
            starts: c.starts,
            found_by: FoundByOut {
                random: c.found_by.random,
                extremes: c.found_by.extremes,
                ends: c.found_by.ends,
                releases: c.found_by.releases,
            },
            points: c
                .points
                .iter()
                .map(|p| PointOut {
                    q: p.q.clone(),
                    tip: p.tip,
                    stable: p.stable,
                })
                .collect(),
        }
    }
}

#[derive(IntoPyObject)]
struct HeldOut {
    joint: usize,
    why: &'static str,
}

/// A trace's document.
#[derive(IntoPyObject)]
pub(crate) struct TraceOut {
    arm: String,
    failed_joint: usize,
    plane: Option<[f64; 4]>,
    held_joints: Vec<HeldOut>,
    starts: usize,
    seed: u64,
    starts_converged: usize,
    seconds: f64,
    curves: Vec<CurveOut>,
}

impl TraceOut {
    /// The document of `t`, traced for `failure` with `starts` random starts of `seed`.
    pub(crate) fn of(
        failure: &Failure<'_>,
        t: &Trace,
        starts: usize,
        seed: u64,
        seconds: f64,
    ) -> TraceOut {
        let chain = failure.chain();
        TraceOut {
            arm: chain.name().into(),
            failed_joint: failure.joint().number(),
            plane: t.plane.map(|p| p.to_array()),
            held_joints: chain
                .joint_indices()
                .filter_map(|j| {
                    held_reason(failure, j).map(|why| HeldOut {
                        joint: j.number(),
                        why: why.as_str(),
                    })
                })
                .collect(),
            starts,
            seed,
            starts_converged: t.starts_converged,
            seconds,
            curves: t.curves.iter().map(CurveOut::of).collect(),
        }
    }
}
