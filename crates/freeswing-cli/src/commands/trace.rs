//! `freeswing trace ARM --failed-joint K`: boundary curves by continuation.

use crate::arm;
use crate::cli::TraceArgs;
use crate::error::CliError;
use crate::output::{Outputs, finish};
use crate::progress::Progress;
use freeswing::picture::plots::trace_scene;
use freeswing::polyroot::PlanarFailure;
use freeswing::regions::solution_map;
use freeswing::trace::{
    AtLimit, Curve, ExtremeOptions, HeldReason, held_reason, trace_with_progress,
};
use freeswing::{Grid, Plane, TraceOptions};
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

#[derive(Serialize)]
struct PointOut<'a> {
    q: &'a [f64],
    tip: [f64; 3],
    stable: bool,
}

#[derive(Serialize)]
struct LimitOut {
    joint: usize,
    value: f64,
}

fn limit_out(l: &AtLimit) -> LimitOut {
    LimitOut {
        joint: l.joint.number(),
        value: l.value,
    }
}

#[derive(Serialize)]
struct CurveOut<'a> {
    kind: &'static str,
    /// `"free"`, `"lower_stop"` or `"upper_stop"`: how the failed joint rests along the curve.
    rest: &'static str,
    /// The torque level of the curve's torque equation; null for stop and stop-limit curves.
    alpha: Option<f64>,
    /// The first of `at_limits` (kept for readers of freeswing/2 before `at_limits`).
    at_limit: Option<LimitOut>,
    /// The actuated joints held at a limit (joint-limit and stop-limit curves, and curves found
    /// from an extreme with several joints at limits).
    at_limits: Vec<LimitOut>,
    closed: bool,
    status: &'static str,
    /// How each end ended.
    ends: [&'static str; 2],
    /// At each end where an actuated joint reached a limit: that joint and limit (else null).
    end_limits: [Option<LimitOut>; 2],
    starts: usize,
    /// How many starts of each origin converged onto it.
    found_by: FoundByOut,
    points: Vec<PointOut<'a>>,
}

#[derive(Serialize)]
struct FoundByOut {
    random: usize,
    extremes: usize,
    ends: usize,
    releases: usize,
}

/// A joint the tracer holds, and why ([`HeldReason`]: `"inert"` or `"negligible"`).
#[derive(Serialize)]
pub(crate) struct HeldOut {
    joint: usize,
    why: &'static str,
}

/// The joints the tracer holds for `failure`, base first.
fn held_joints(failure: &freeswing::Failure<'_>) -> Vec<(usize, HeldReason)> {
    failure
        .chain()
        .joint_indices()
        .filter_map(|j| held_reason(failure, j).map(|why| (j.number(), why)))
        .collect()
}

/// The human note on the joints held for tracing ([`held_reason`]), empty without any.
pub(crate) fn held_note(failure: &freeswing::Failure<'_>) -> String {
    let mut s = String::new();
    for (joint, why) in held_joints(failure) {
        let what = match why {
            HeldReason::Inert => "it moves neither the tip nor any mass".to_string(),
            HeldReason::Negligible => format!(
                "it keeps the tip in place and changes tau_{} by at most {} % of its scale \
                 (the boundaries move by about that share)",
                failure.joint().number(),
                freeswing::model::NEGLIGIBLE_SHARE * 100.0
            ),
        };
        let _ = writeln!(s, "  joint {joint} held while tracing: {what}");
    }
    s
}

#[derive(Serialize)]
struct TraceOut<'a> {
    arm: &'a str,
    failed_joint: usize,
    plane: Option<[f64; 4]>,
    held_joints: Vec<HeldOut>,
    starts: usize,
    seed: u64,
    starts_converged: usize,
    seconds: f64,
    curves: Vec<CurveOut<'a>>,
}

/// The `--aimed N` argument: the extremes searched in `N` directions, none for 0.
pub(crate) fn aimed_options(directions: usize, seed: u64) -> Option<ExtremeOptions> {
    (directions > 0).then(|| ExtremeOptions {
        directions,
        seed,
        ..ExtremeOptions::default()
    })
}

/// The `--plane` argument parsed ([`Plane`]'s `z=1` or `nx,ny,nz,c`).
pub(crate) fn plane_arg(arg: Option<&str>) -> Result<Option<Plane>, CliError> {
    Ok(arg.map(str::parse::<Plane>).transpose()?)
}

pub(crate) fn run(args: &TraceArgs) -> Result<(), CliError> {
    let mut outputs = Outputs::check(args.out.as_deref(), args.json.as_deref())?;
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let failure = arm::failure(chain, &args.arm, args.failed_joint)?;
    let k = failure.joint();
    let failure = match args.torque_bound {
        None => failure,
        Some(t) if t.is_finite() && t > 0.0 => failure.with_torque_bound(t)?,
        Some(t) => {
            return Err(CliError::Usage(format!(
                "--torque-bound {t}: give a positive torque"
            )));
        }
    };
    let plane = Plane::check_for(&failure, plane_arg(args.plane.as_deref())?)?;
    let opts = TraceOptions {
        starts: args.starts,
        seed: args.seed,
        extremes: aimed_options(args.aimed, args.seed),
        ..TraceOptions::default()
    };
    let start = Instant::now();
    let progress = Progress::new(args.quiet);
    let t = trace_with_progress(&failure, plane, &opts, &|done, total| {
        progress.set("trace", done, total)
    })?;
    progress.finish();
    let converged = t.starts_converged;
    let curves = &t.curves;
    let seconds = start.elapsed().as_secs_f64();
    outputs.picture(|| {
        let map = if args.over_map {
            // The free-swinging map (with the same limits) under a partial failure's bands.
            let free = arm::failure(chain, &args.arm, k.number())?;
            let planar = PlanarFailure::new(&free)
                .map_err(|e| CliError::Usage(format!("--over-map: {e}")))?;
            let r = chain.reach().unwrap_or(1.0) * 1.02;
            let grid = Grid::new(160, [-r, r, -r, r])?;
            Some(solution_map(&planar, grid, &|_, _| {})?)
        } else {
            None
        };
        let title = format!(
            "{}: boundary traces, joint {} failed",
            chain.name(),
            k.number()
        );
        let refs: Vec<&Curve> = curves.iter().collect();
        Ok(trace_scene(chain, &refs, plane, map.as_ref(), &title))
    })?;
    let out = TraceOut {
        arm: chain.name(),
        failed_joint: k.number(),
        plane: plane.map(|p| p.to_array()),
        held_joints: held_joints(&failure)
            .into_iter()
            .map(|(joint, why)| HeldOut {
                joint,
                why: why.as_str(),
            })
            .collect(),
        starts: args.starts,
        seed: args.seed,
        starts_converged: converged,
        seconds,
        curves: curves
            .iter()
            .map(|c| CurveOut {
                kind: c.kind.as_str(),
                rest: c.rest.as_str(),
                alpha: c.torque,
                at_limit: c.at_limits.first().map(limit_out),
                at_limits: c.at_limits.iter().map(limit_out).collect(),
                closed: c.closed(),
                status: c.status.as_str(),
                ends: c.ends.map(|e| e.as_str()),
                end_limits: c.end_limits.map(|l| l.as_ref().map(limit_out)),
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
                        q: &p.q,
                        tip: p.tip,
                        stable: p.stable,
                    })
                    .collect(),
            })
            .collect(),
    };
    finish(outputs, args.json.as_deref(), &out, || {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: joint {} failed, {} curves from {} starts ({} converged), {:.3} s",
            chain.name(),
            k.number(),
            curves.len(),
            t.starts_tried,
            converged,
            seconds
        );
        s.push_str(&held_note(&failure));
        for (i, c) in curves.iter().enumerate() {
            let mut what: Vec<String> = Vec::new();
            if let Some(a) = c.torque {
                what.push(format!("tau = {a}"));
            }
            if c.rest.is_stop() {
                what.push(format!("{k} on its {}", c.rest));
            }
            for l in &c.at_limits {
                what.push(format!("{} at {:.4}", l.joint, l.value));
            }
            let what = what.join(", ");
            let stable = c.points.iter().filter(|p| p.stable).count();
            let ends = if c.closed() {
                "closed".to_string()
            } else {
                format!("{}/{}", c.ends[0].as_str(), c.ends[1].as_str())
            };
            let _ = writeln!(
                s,
                "  {:>2}. {:<11} {what}: {ends}, {} points ({stable} changing the stable count), found by {} starts ({} aimed, {} from curve ends, {} from releases)",
                i + 1,
                c.kind.as_str(),
                c.points.len(),
                c.starts,
                c.found_by.extremes,
                c.found_by.ends,
                c.found_by.releases
            );
        }
        s
    })
}
