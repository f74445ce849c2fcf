//! `freeswing map ARM --failed-joint K`: solution counts over a grid, as a picture and JSON.

use crate::arm;
use crate::cli::{CountKind, MapArgs};
use crate::error::CliError;
use crate::output::number;
use crate::output::{Outputs, finish};
use crate::progress::Progress;
use freeswing::picture::plots::map_scene;
use freeswing::regions::GridError;
use freeswing::rests::PlanarFailure;
use freeswing::workspace::FailureDoc;
use freeswing::{
    Grid, MethodChoice, SolutionMap, SolveOptions, count_map, default_map_grid, healthy_annulus,
};
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

#[derive(Serialize)]
struct GridOut {
    n: usize,
    extent: [f64; 4],
    cells: &'static str,
}

#[derive(Serialize)]
struct MapOut<'a> {
    arm: &'a str,
    failed_joint: usize,
    failure: FailureDoc,
    method: &'static str,
    grid: GridOut,
    /// Rows bottom first.
    stable_counts: &'a [Vec<u8>],
    all_counts: &'a [Vec<u8>],
    infinite_cells: &'a [(usize, usize)],
    /// Cells whose count is not known complete (a locked joint's map).
    incomplete_cells: &'a [(usize, usize)],
    stable_histogram: Vec<usize>,
    all_histogram: Vec<usize>,
    seconds: f64,
}

impl<'a> MapOut<'a> {
    /// The document of `map`, counted for `chain` in the mode `failure` by `method`.
    fn of(
        chain: &'a freeswing::Chain,
        failure: FailureDoc,
        method: &'static str,
        map: &'a SolutionMap,
        seconds: f64,
    ) -> MapOut<'a> {
        let grid = map.grid;
        MapOut {
            arm: chain.name(),
            failed_joint: map.failed_joint.number(),
            failure,
            method,
            grid: GridOut {
                n: grid.n(),
                extent: grid.extent(),
                cells: "centers",
            },
            stable_counts: &map.stable,
            all_counts: &map.all,
            infinite_cells: &map.infinite,
            incomplete_cells: &map.incomplete,
            stable_histogram: map.stable_histogram(),
            all_histogram: map.all_histogram(),
            seconds,
        }
    }
}

fn summary(map: &SolutionMap, chain: &freeswing::Chain, method: &str, seconds: f64) -> String {
    let mut s = String::new();
    let g = map.grid;
    let e = g.extent();
    let _ = writeln!(
        s,
        "{}: joint {} failed, {} x {} cells over [{}, {}] x [{}, {}] m, {method}, {:.3} s",
        chain.name(),
        map.failed_joint.number(),
        g.n(),
        g.n(),
        number(e[0], 3),
        number(e[1], 3),
        number(e[2], 3),
        number(e[3], 3),
        seconds
    );
    let cell = g.dx() * g.dy();
    let area = |rows: &[Vec<u8>]| rows.iter().flatten().filter(|c| **c > 0).count() as f64 * cell;
    let (stable, all) = (area(&map.stable), area(&map.all));
    let share = |a: f64| match healthy_annulus(chain) {
        Some(h) => format!(
            ", {:.1} % of the healthy workspace{} ({:.3} m^2)",
            100.0 * a / h.area(),
            if h.exact { "" } else { " bound" },
            h.area()
        ),
        None => String::new(),
    };
    let _ = writeln!(
        s,
        "  reachable with a stable rest: {stable:.3} m^2{}",
        share(stable)
    );
    let _ = writeln!(
        s,
        "  reachable only with unstable rests: {:.3} m^2",
        all - stable
    );
    let cells = (g.n() * g.n()) as f64;
    for (label, meaning, h) in [
        (
            "stable",
            "rests the failed joint comes back to after a push",
            map.stable_histogram(),
        ),
        (
            "all",
            "every zero-torque configuration reaching the cell, stable or not",
            map.all_histogram(),
        ),
    ] {
        let parts: Vec<String> = h
            .iter()
            .enumerate()
            .filter(|(_, n)| **n > 0)
            .map(|(c, n)| format!("{c}: {n} ({:.1}%)", 100.0 * *n as f64 / cells))
            .collect();
        let _ = writeln!(s, "  {label} counts ({meaning}), cells with each count:");
        let _ = writeln!(s, "      {}", parts.join(", "));
    }
    if !map.infinite.is_empty() {
        let _ = writeln!(
            s,
            "  {} cells with infinitely many solutions",
            map.infinite.len()
        );
    }
    s
}

pub(crate) fn run(args: &MapArgs) -> Result<(), CliError> {
    let mut outputs = Outputs::check(args.out.as_deref(), args.json.as_deref())?;
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let failure = arm::in_mode(
        arm::failure(chain, &args.arm, args.failed_joint)?,
        &args.mode,
    )?;
    let locked = !failure.mode().is_free();
    let planar = if args.numeric || locked {
        None
    } else {
        match PlanarFailure::new(&failure) {
            Ok(p) => Some(p),
            // A planar three-joint arm the polynomial method cannot take: the numeric solver.
            Err(_) if chain.is_planar() && chain.dof() == 3 => None,
            Err(e) => {
                return Err(CliError::Usage(format!(
                    "{e}. Maps are of planar three-joint arms; for another arm trace its boundary \
                     in a slice and count the regions: \
                     `freeswing regions ARM --failed-joint K --plane z=0.5`"
                )));
            }
        }
    };
    let k = failure.joint();
    let grid = match &args.extent {
        Some(v) => match v.0.as_slice() {
            [a, b, c, d] => Grid::new(args.grid, [*a, *b, *c, *d]).map_err(|e| match e {
                GridError::BadExtent(..) | GridError::ExtentTooLarge(..) => {
                    CliError::Usage(format!("--extent: {e}"))
                }
                other => other.into(),
            })?,
            other => {
                return Err(CliError::Usage(format!(
                    "--extent takes xmin,xmax,ymin,ymax; got {} numbers",
                    other.len()
                )));
            }
        },
        None => default_map_grid(&failure, args.grid)?,
    };
    let progress = Progress::new(args.quiet);
    let start = Instant::now();
    let report = |done, total| progress.set("map", done, total);
    if locked {
        return run_locked(args, &failure, grid, outputs, &report, &progress, start);
    }
    let opts = SolveOptions {
        starts: args.starts,
        seed: args.seed,
        ..SolveOptions::default()
    };
    let choice = if planar.is_some() {
        MethodChoice::Automatic
    } else {
        MethodChoice::Numeric
    };
    let (map, method) = count_map(&failure, grid, choice, &opts, &report)?;
    let method = method.as_str();
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    outputs.picture(|| {
        let title = format!(
            "{}: {} solutions, joint {} failed",
            chain.name(),
            if args.counts == CountKind::Stable {
                "stable"
            } else {
                "all"
            },
            k.number()
        );
        Ok(map_scene(
            &map,
            chain,
            args.counts == CountKind::Stable,
            &title,
        ))
    })?;
    let json = MapOut::of(chain, FailureDoc::of(failure.mode()), method, &map, seconds);
    finish(outputs, args.json.as_deref(), &json, || {
        summary(
            &map,
            chain,
            if method == "numeric" {
                "numeric solver (counts are what the starts find)"
            } else {
                "polynomial method"
            },
            seconds,
        )
    })
}

/// `map --failure locked=A`: the locked arm's configuration counts ([`count_map`]).
fn run_locked(
    args: &MapArgs,
    failure: &freeswing::Failure<'_>,
    grid: Grid,
    mut outputs: Outputs,
    report: &(dyn Fn(usize, usize) + Sync),
    progress: &Progress,
    start: Instant,
) -> Result<(), CliError> {
    let chain = failure.chain();
    let opts = SolveOptions {
        starts: args.starts,
        seed: args.seed,
        ..SolveOptions::default()
    };
    // Homotopy (the interval search where it is not complete), or the numeric solver.
    let choice = if args.numeric {
        MethodChoice::Numeric
    } else {
        MethodChoice::Automatic
    };
    let (map, method) = count_map(failure, grid, choice, &opts, report)?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    let doc = FailureDoc::of(failure.mode());
    let angle = number(doc.angle.unwrap_or(f64::NAN), 4);
    outputs.picture(|| {
        let title = format!(
            "{}: configurations, joint {} locked at {angle}",
            chain.name(),
            failure.joint().number()
        );
        Ok(map_scene(&map, chain, false, &title))
    })?;
    let json = MapOut::of(chain, doc, method.as_str(), &map, seconds);
    finish(outputs, args.json.as_deref(), &json, || {
        let mut s = String::new();
        let g = map.grid;
        let cell = g.dx() * g.dy();
        let reached = map.all.iter().flatten().filter(|c| **c > 0).count() as f64 * cell;
        let _ = writeln!(
            s,
            "{}: joint {} locked at {angle}, {} x {} cells, {}, {:.3} s",
            chain.name(),
            failure.joint().number(),
            g.n(),
            g.n(),
            if method == freeswing::Method::Numeric {
                "numeric solver (counts are what the starts find)"
            } else {
                "homotopy continuation (the interval search where it was not complete)"
            },
            seconds
        );
        let _ = writeln!(s, "  reachable by the locked arm: {reached:.3} m^2");
        let cells = (g.n() * g.n()) as f64;
        let parts: Vec<String> = map
            .all_histogram()
            .iter()
            .enumerate()
            .filter(|(_, n)| **n > 0)
            .map(|(c, n)| format!("{c}: {n} ({:.1}%)", 100.0 * *n as f64 / cells))
            .collect();
        let _ = writeln!(
            s,
            "  configurations reaching the cell, cells with each count:"
        );
        let _ = writeln!(s, "      {}", parts.join(", "));
        if !map.incomplete.is_empty() {
            let _ = writeln!(
                s,
                "  {} cells NOT known complete (homotopy and the interval search undecided)",
                map.incomplete.len()
            );
        }
        s
    })
}
