//! `freeswing task ARM --targets FILE`: which targets survive each joint's failure
//! (docs/tasks.md), as a table and JSON; the library's `freeswing::task::study` computes it.

use crate::arm::ArmSpec;
use crate::cli::{TaskArgs, parse_values};
use crate::error::CliError;
use crate::output::{Outputs, finish};
use crate::progress::Progress;
use freeswing::SolveOptions;
use freeswing::task::{
    BasePose, MAX_BASE_POSES, Placement, TaskOptions, TaskStudy, Thinning, place_base,
    read_targets, study,
};
use std::fmt::Write as _;

pub(crate) fn run(args: &TaskArgs) -> Result<(), CliError> {
    let outputs = Outputs::check(None, args.json.as_deref())?;
    let spec = ArmSpec::of(&args.arm)?;
    let arm = spec.load()?;
    let chain = &arm.chain;
    let targets = read_targets(
        &args.targets,
        chain.task_rows().count(),
        &Thinning {
            spacing: args.spacing,
            max_targets: args.max_targets,
        },
    )
    .map_err(freeswing::Error::from)?;
    let opts = TaskOptions {
        joints: args.joints.clone(),
        rates: args.rates.as_ref().map(|v| v.0.clone()),
        numeric: SolveOptions {
            starts: args.starts,
            seed: args.seed,
            until_stable: true,
            ..SolveOptions::default()
        },
    };
    let progress = Progress::new(args.quiet);
    let start = std::time::Instant::now();
    if let Some(file) = &args.base_poses {
        let poses = read_poses(file)?;
        let p = place_base(chain, spec.policy(), &targets, &poses, &opts, &|d, t| {
            progress.set("task", d, t)
        })?;
        progress.finish();
        let seconds = start.elapsed().as_secs_f64();
        return finish(outputs, args.json.as_deref(), &p, || {
            let mut t = placement_table(&p);
            t.push_str(&table(&p.study, seconds));
            t
        });
    }
    let s = study(chain, spec.policy(), &targets, &opts, &|d, t| {
        progress.set("task", d, t)
    })?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    finish(outputs, args.json.as_deref(), &s, || table(&s, seconds))
}

/// The base poses of a `--base-poses` file: `x,y,z,yaw[,roll,pitch]` a line.
fn read_poses(file: &std::path::Path) -> Result<Vec<BasePose>, CliError> {
    let shown = file.display();
    let text = std::fs::read_to_string(file)
        .map_err(|e| CliError::Usage(format!("cannot read the base poses file {shown}: {e}")))?;
    let mut poses = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let v = parse_values(line)
            .map_err(|e| CliError::Usage(format!("{shown}, line {}: {e}", i + 1)))?
            .0;
        if !(v.len() == 4 || v.len() == 6) {
            return Err(CliError::Usage(format!(
                "{shown}, line {}: a base pose is x,y,z,yaw or x,y,z,yaw,roll,pitch; got {} numbers",
                i + 1,
                v.len()
            )));
        }
        if poses.len() == MAX_BASE_POSES {
            return Err(CliError::Usage(format!(
                "{shown} holds more than {MAX_BASE_POSES} base poses"
            )));
        }
        poses.push(BasePose {
            x: v[0],
            y: v[1],
            z: v[2],
            yaw: v[3],
            roll: v.get(4).copied().unwrap_or(0.0),
            pitch: v.get(5).copied().unwrap_or(0.0),
        });
    }
    Ok(poses)
}

fn placement_table(p: &Placement) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{} candidate base poses (x, y, z, yaw, roll, pitch), best first:",
        p.candidates.len()
    );
    let mut order: Vec<usize> = (0..p.candidates.len()).collect();
    let key = |c: &freeswing::task::Candidate| {
        (
            c.expected_share.unwrap_or(0.0),
            c.worst_share,
            c.healthy_reached as f64,
        )
    };
    order.sort_by(|&a, &b| {
        key(&p.candidates[b])
            .partial_cmp(&key(&p.candidates[a]))
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    for i in order {
        let c = &p.candidates[i];
        let q = c.pose;
        let _ = writeln!(
            t,
            "  {:>4}. ({:.3}, {:.3}, {:.3}, {:.3}, {:.3}, {:.3})  healthy {:>6}  worst joint {} keeps {:.1} %{}{}",
            i + 1,
            q.x,
            q.y,
            q.z,
            q.yaw,
            q.roll,
            q.pitch,
            c.healthy_reached,
            c.worst_joint.map_or("-".to_string(), |w| w.to_string()),
            100.0 * c.worst_share,
            c.expected_share
                .map_or(String::new(), |e| format!(", expected {:.1} %", 100.0 * e)),
            if i == p.best { "  <- best" } else { "" }
        );
    }
    let _ = writeln!(t, "from the best pose:");
    t
}

fn table(s: &TaskStudy, seconds: f64) -> String {
    let mut t = String::new();
    let n = s.targets.len();
    let _ = writeln!(
        t,
        "{}: {n} targets, {} reached by the healthy arm, {seconds:.1} s",
        s.arm, s.healthy_reached
    );
    let _ = writeln!(
        t,
        "  joint  mode    stable  neutral  only unstably    none   kept   not complete"
    );
    for j in &s.shares {
        let _ = writeln!(
            t,
            "  {:>5}  {:<5} {:>7} {:>8} {:>14} {:>7} {:>5.1} % {:>14}",
            j.joint,
            j.mode,
            j.stable,
            j.neutral,
            j.unstable_only,
            j.none,
            100.0 * j.kept,
            j.incomplete
        );
    }
    if let Some(w) = s.worst_joint {
        let _ = writeln!(
            t,
            "  worst: joint {w} (its failure keeps the fewest targets with a stable or neutral rest)"
        );
    }
    if let Some(e) = s.expected_share {
        let _ = writeln!(
            t,
            "  expected share of the targets reachable at the end of the mission: {:.1} %",
            100.0 * e
        );
    }
    let _ = writeln!(
        t,
        "  (kept: stably reached over the targets the healthy arm reaches; \"not complete\": found by search, so \"none\" is not a proof there)"
    );
    t
}
