//! `freeswing regions ARM --failed-joint K`: the regions between the traced curves with their
//! solution counts (Figure 9).

use super::trace::plane_arg;
use crate::arm;
use crate::cli::RegionsArgs;
use crate::error::CliError;
use crate::output::{Outputs, finish};
use crate::progress::Progress;
use freeswing::documents::RegionsDoc;
use freeswing::picture::plots::regions_scene;
use freeswing::regions::RegionOptions;
use freeswing::rests::Reach;
use freeswing::trace::{Curve, CurveKind};
use freeswing::{Plane, RegionsOptions, TraceOptions, regions_of};
use std::fmt::Write as _;
use std::time::Instant;

pub(crate) fn run(args: &RegionsArgs) -> Result<(), CliError> {
    let mut outputs = Outputs::check(args.out.as_deref(), args.json.as_deref())?;
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let failure = arm::in_mode(
        arm::failure(chain, &args.arm, args.failed_joint)?,
        &args.mode,
    )?;
    let plane = Plane::check_for(&failure, plane_arg(args.plane.as_deref())?)?;
    let start = Instant::now();
    // For a redundant arm the regions say whether a stable rest reaches them, so the stability
    // curves bound regions too (RegionOptions::for_failure).
    let mut kinds = RegionOptions::for_failure(&failure).kinds;
    if args.with_stability && !kinds.contains(&CurveKind::Stability) {
        kinds.push(CurveKind::Stability);
    }

    let opts = RegionsOptions {
        trace: TraceOptions {
            starts: args.trace_starts,
            seed: args.seed,
            extremes: super::trace::aimed_options(args.aimed, args.seed),
            ..TraceOptions::default()
        },
        classify: RegionOptions {
            kinds: kinds.clone(),
            starts: args.starts,
            seed: args.seed,
            merge_equal: args.merge_equal,
            max_regions: args.max_regions,
        },
    };
    let progress = Progress::new(args.quiet);
    let (t, r) = regions_of(&failure, plane, &opts, &|stage, done, total| {
        progress.set(stage.as_str(), done, total)
    })?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    outputs.picture(|| {
        let title = format!("{}: regions, {}", chain.name(), arm::how(&failure));
        let curves: Vec<&Curve> = t
            .curves
            .iter()
            .filter(|c| kinds.contains(&c.kind))
            .collect();
        Ok(regions_scene(chain, &r, &curves, plane, &title))
    })?;
    let out = RegionsDoc::of(&failure, plane, &r, seconds);
    finish(outputs, args.json.as_deref(), &out, || {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: {}, {} regions, {:.2} s",
            chain.name(),
            arm::how(&failure),
            r.regions.len(),
            seconds
        );
        s.push_str(&super::trace::held_note(&failure));
        if r.regions.iter().any(|g| g.family_dimension > 0) {
            let _ = writeln!(
                s,
                "  the rests form families (a continuum at each point): each region says whether it is reachable"
            );
            let _ = writeln!(
                s,
                "  label   reachable                 area m^2  sample [m]                 evidence"
            );
            for g in &r.regions {
                let _ = writeln!(
                    s,
                    "  {:<5} {:<24} {:>9.4}  ({:>7.3}, {:>7.3}, {:>6.3})  {}{}",
                    g.label,
                    match g.reach {
                        Reach::Stable => "with a stable rest",
                        Reach::UnstableOnly => "only with unstable rests",
                        _ => "no rest found",
                    },
                    g.area,
                    g.sample[0],
                    g.sample[1],
                    g.sample[2],
                    g.evidence.method.as_str(),
                    if g.certain { "" } else { ", UNCERTAIN" }
                );
            }
            return s;
        }
        let _ = writeln!(
            s,
            "  label   all  stable  neutral  on stop  area m^2  sample [m]                 evidence"
        );
        for g in &r.regions {
            let _ = writeln!(
                s,
                "  {:<5} {:>5} {:>7} {:>8} {:>8} {:>9.4}  ({:>7.3}, {:>7.3}, {:>6.3})  {}{}",
                g.label,
                g.all,
                g.stable,
                g.neutral,
                g.on_stop,
                g.area,
                g.sample[0],
                g.sample[1],
                g.sample[2],
                g.evidence.method.as_str(),
                if g.certain { "" } else { ", UNCERTAIN" }
            );
        }
        if !r.equal_neighbours.is_empty() {
            let pairs: Vec<String> = r
                .equal_neighbours
                .iter()
                .map(|(a, b)| format!("{a}/{b}"))
                .collect();
            let _ = writeln!(
                s,
                "  neighbours with equal counts (their common curve changes no count): {}",
                pairs.join(", ")
            );
        }
        s
    })
}
