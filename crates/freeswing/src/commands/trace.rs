//! `freeswing trace ARM --failed-joint K`: boundary curves by continuation.

use crate::arm;
use crate::cli::TraceArgs;
use crate::error::CliError;
use crate::output::{check_picture_path, print_text, write_json_to};
use freeswing::picture::plots::trace_scene;
use freeswing_model::{JacobianRows, Vec3};
use freeswing_polyroot::PlanarArm;
use freeswing_regions::{Grid, solution_map};
use freeswing_trace::{Curve, Plane, Problem, TraceOptions, trace};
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
struct CurveOut<'a> {
    kind: &'static str,
    alpha: f64,
    closed: bool,
    status: &'static str,
    starts: usize,
    points: Vec<PointOut<'a>>,
}

#[derive(Serialize)]
struct TraceOut<'a> {
    arm: &'a str,
    failed_joint: usize,
    plane: Option<[f64; 4]>,
    starts: usize,
    seed: u64,
    starts_converged: usize,
    seconds: f64,
    curves: Vec<CurveOut<'a>>,
}

/// Parses "z=1", "x=-0.5" or "nx,ny,nz,c".
/// The slice for an arm's task space: none for planar arms (refused if given), required for
/// spatial ones.
pub(crate) fn slice_for(task: JacobianRows, arg: Option<&str>) -> Result<Option<Plane>, CliError> {
    let plane = arg.map(parse_plane).transpose()?;
    match (task, plane) {
        (JacobianRows::PlanarXY, Some(_)) => Err(CliError::Usage(
            "a planar arm's boundary lies in its plane: drop --plane".into(),
        )),
        (JacobianRows::Position, None) => Err(CliError::Usage(
            "a spatial arm's boundary is a surface: give a slice with --plane (e.g. --plane z=1)"
                .into(),
        )),
        _ => Ok(plane),
    }
}

fn parse_plane(s: &str) -> Result<Plane, CliError> {
    let bad = || {
        CliError::Usage(format!(
            "--plane {s:?}: write z=1 (or x=, y=) or nx,ny,nz,c"
        ))
    };
    if let Some((axis, value)) = s.split_once('=') {
        let c: f64 = value.trim().parse().map_err(|_| bad())?;
        let normal = match axis.trim() {
            "x" => Vec3::x(),
            "y" => Vec3::y(),
            "z" => Vec3::z(),
            _ => return Err(bad()),
        };
        if !c.is_finite() {
            return Err(bad());
        }
        return Ok(Plane { normal, offset: c });
    }
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    match v.as_slice() {
        [a, b, c, d] if v.iter().all(|x| x.is_finite()) => {
            let n = Vec3::new(*a, *b, *c);
            let len = n.norm();
            if len == 0.0 {
                return Err(bad());
            }
            Ok(Plane {
                normal: n / len,
                offset: d / len,
            })
        }
        _ => Err(bad()),
    }
}

pub(crate) fn run(args: &TraceArgs) -> Result<(), CliError> {
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let k = chain.joint_number(args.failed_joint)?;
    check_picture_path(args.out.as_deref())?;
    let task = chain.task_rows();
    let plane = slice_for(task, args.plane.as_deref())?;
    let alphas: Vec<f64> = match args.torque_bound {
        None => vec![0.0],
        Some(t) if t.is_finite() && t > 0.0 => vec![t, -t],
        Some(t) => {
            return Err(CliError::Usage(format!(
                "--torque-bound {t}: give a positive torque"
            )));
        }
    };
    let opts = TraceOptions {
        starts: args.starts,
        seed: args.seed,
        ..TraceOptions::default()
    };
    let start = Instant::now();
    let mut curves: Vec<(f64, Curve)> = Vec::new();
    let mut converged = 0;
    for &alpha in &alphas {
        let problem = Problem {
            failed: k,
            alpha,
            task,
            plane,
        };
        let t = trace(chain, &problem, &opts)?;
        converged += t.starts_converged;
        curves.extend(t.curves.into_iter().map(|c| (alpha, c)));
    }
    let seconds = start.elapsed().as_secs_f64();
    if let Some(path) = &args.out {
        let map = if args.over_map {
            let planar = PlanarArm::from_chain(chain)
                .map_err(|e| CliError::Usage(format!("--over-map: {e}")))?;
            let r = chain.reach().unwrap_or(1.0) * 1.02;
            let grid = Grid::new(160, [-r, r, -r, r])?;
            Some(solution_map(&planar, k, grid, &|_| {})?)
        } else {
            None
        };
        let title = format!(
            "{}: boundary traces, joint {} failed",
            chain.name(),
            k.number()
        );
        let refs: Vec<&Curve> = curves.iter().map(|(_, c)| c).collect();
        trace_scene(
            chain.reach().unwrap_or(1.0),
            &refs,
            plane,
            map.as_ref(),
            &title,
        )
        .write(path)
        .map_err(|source| CliError::WriteFile {
            path: path.display().to_string(),
            source,
        })?;
    }
    let out = TraceOut {
        arm: chain.name(),
        failed_joint: k.number(),
        plane: plane.map(|p| [p.normal.x, p.normal.y, p.normal.z, p.offset]),
        starts: args.starts,
        seed: args.seed,
        starts_converged: converged,
        seconds,
        curves: curves
            .iter()
            .map(|(alpha, c)| CurveOut {
                kind: c.kind.as_str(),
                alpha: *alpha,
                closed: c.closed(),
                status: c.status.as_str(),
                starts: c.starts,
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
    if write_json_to(args.json.as_deref(), &out)? {
        return Ok(());
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: joint {} failed, {} curves from {} starts ({} converged), {:.3} s",
        chain.name(),
        k.number(),
        curves.len(),
        args.starts * alphas.len() * 2,
        converged,
        seconds
    );
    for (i, (alpha, c)) in curves.iter().enumerate() {
        let stable = c.points.iter().filter(|p| p.stable).count();
        let _ = writeln!(
            s,
            "  {:>2}. {:<9} tau={alpha:<6} {:<12} {:>5} points ({stable} stable), found by {} starts",
            i + 1,
            c.kind.as_str(),
            c.status.as_str(),
            c.points.len(),
            c.starts
        );
    }
    print_text(&s)
}
