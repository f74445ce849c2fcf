//! `freeswing trace ARM --failed-joint K`: boundary curves by continuation.

use crate::arm;
use crate::cli::TraceArgs;
use crate::error::CliError;
use crate::output::{Outputs, finish};
use crate::progress::Progress;
use freeswing::documents::TraceDoc;
use freeswing::picture::plots::trace_scene;
use freeswing::regions::solution_map;
use freeswing::rests::PlanarFailure;
use freeswing::trace::{
    Curve, ExtremeOptions, HeldReason, TRACE_EXTREME_STARTS, held_reason, trace_with_progress,
};
use freeswing::{Grid, Plane, TraceOptions};
use std::fmt::Write as _;
use std::time::Instant;

/// The human note on the joints held for tracing ([`held_reason`]), empty without any.
pub(crate) fn held_note(failure: &freeswing::Failure<'_>) -> String {
    let mut s = String::new();
    let held = failure
        .chain()
        .joint_indices()
        .filter_map(|j| held_reason(failure, j).map(|why| (j.number(), why)));
    for (joint, why) in held {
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

/// The `--aimed N` argument: the extremes searched in `N` directions (with the library's default
/// trace's runs per direction, [`TRACE_EXTREME_STARTS`]), none for 0.
pub(crate) fn aimed_options(directions: usize, seed: u64) -> Option<ExtremeOptions> {
    (directions > 0).then(|| ExtremeOptions {
        directions,
        seed,
        starts: TRACE_EXTREME_STARTS,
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
    let failure = arm::in_mode(
        arm::failure(chain, &args.arm, args.failed_joint)?,
        &args.mode,
    )?;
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
        let title = format!("{}: boundary traces, {}", chain.name(), arm::how(&failure));
        let refs: Vec<&Curve> = curves.iter().collect();
        Ok(trace_scene(chain, &refs, plane, map.as_ref(), &title))
    })?;
    let out = TraceDoc::of(&failure, &t, args.starts, args.seed, seconds);
    finish(outputs, args.json.as_deref(), &out, || {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {}, {} curves from {} starts ({} converged), {:.3} s",
            chain.name(),
            arm::how(&failure),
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
            if c.rest == freeswing::model::RestKind::Locked {
                what.push(format!("{k} locked"));
            } else if c.rest.is_stop() {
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
