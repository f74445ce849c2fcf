//! `freeswing report ARM`: the failure-tolerance report (every joint's failure, against the
//! healthy workspace), its shards (`--shard I/N`) and `freeswing merge`, which joins the shards'
//! part files into exactly the report the unsharded run writes.

use crate::arm;
use crate::cli::{MergeArgs, ReportArgs, ReportMode};
use crate::commands::parts::{PartText, parse_shard};
use crate::commands::workspace::{centroid, options};
use crate::error::CliError;
use crate::output::{Outputs, finish, number};
use crate::progress::Progress;
use freeswing::model::LimitPolicy;
use freeswing::picture::volume::workspace_scene;
use freeswing::workspace::{
    LabelGrid, Report, ReportModes, ReportPart, Shard, merge as merge_parts, report_part_with,
};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

fn table(out: &Report) -> String {
    let mut s = String::new();
    let unit = out.subject.unit;
    let _ = writeln!(
        s,
        "{}: failure tolerance, {} m cells, healthy workspace {} +- {} {unit}",
        out.subject.arm,
        number(out.subject.grid.resolution, 4),
        number(out.healthy.measure.estimate, 4),
        number(out.healthy.measure.error, 4)
    );
    let _ = writeln!(
        s,
        "  joint   stable ({unit})        +-   retained   neutral at best   only unstably   converged"
    );
    for j in &out.joints {
        let _ = writeln!(
            s,
            "  {:>5} {:>14} {:>9}   {:>6.1} %   {:>15}   {:>13}   {}",
            j.joint,
            number(j.retention.stable.estimate, 4),
            number(j.retention.stable.error, 4),
            100.0 * j.retention.retained,
            number(j.retention.neutral_only, 4),
            number(j.retention.unstable_only, 4),
            if j.fill.converged { "yes" } else { "NO" }
        );
    }
    if out
        .joints
        .iter()
        .any(|j| j.retention.neutral_only > j.retention.stable.estimate)
    {
        let _ = writeln!(
            s,
            "  (neutral: gravity leaves the failed joint where it is, with no restoring torque, as \
             when its axis lies along gravity; the paper counts such rests as not stable)"
        );
    }
    if let Some(w) = out.worst_joint {
        let _ = writeln!(
            s,
            "  worst: joint {w} (its failure leaves the least reachable with a stable or neutral rest)"
        );
    }
    s.push_str(&modes_table(out));
    s
}

/// One row per joint and mode other than free swinging: joint, mode, reached measure, its
/// error, retained share, details; the table and report.md print the same rows.
fn mode_rows(out: &Report) -> Vec<[String; 6]> {
    let mut rows = Vec::new();
    for j in &out.joints {
        if let Some(l) = &j.locked {
            let m = &l.summary;
            rows.push([
                j.joint.to_string(),
                "locked (any)".to_string(),
                number(m.tolerant.estimate, 4),
                number(m.tolerant.error, 4),
                format!("{:.1} %", 100.0 * l.retained),
                format!(
                    "worst lock {} ({}), median lock {} ({}), {} values{}",
                    number(m.worst_value, 4),
                    number(m.worst.estimate, 4),
                    number(m.median_value, 4),
                    number(m.median.estimate, 4),
                    m.values,
                    if m.converged { "" } else { ", NOT converged" }
                ),
            ]);
        }
        if let Some(b) = &j.braked {
            let m = &b.summary;
            rows.push([
                j.joint.to_string(),
                "braked".to_string(),
                number(m.reached.estimate, 4),
                number(m.reached.error, 4),
                format!("{:.1} %", 100.0 * b.retained),
                format!(
                    "{}{}",
                    if m.immobile {
                        "gravity does not move it: held where it fails (as locked at any value)"
                            .to_string()
                    } else {
                        format!("lockable in {} of {} bins", m.lockable, m.bins)
                    },
                    if m.converged { "" } else { ", NOT converged" }
                ),
            ]);
        }
    }
    rows
}

/// The worst joint of each mode other than free swinging, in words.
fn mode_worst(out: &Report) -> Vec<String> {
    let mut lines = Vec::new();
    if let Some(w) = out.worst_joint_locked {
        lines.push(format!(
            "worst locked: joint {w} (the least reached at every lock value)"
        ));
    }
    if let Some(w) = out.worst_joint_braked {
        lines.push(format!("worst braked: joint {w}"));
    }
    lines
}

/// The rows of the modes other than free swinging, when the report covers any.
fn modes_table(out: &Report) -> String {
    let mut s = String::new();
    if out.modes.free_only() {
        return s;
    }
    let unit = out.subject.unit;
    let _ = writeln!(
        s,
        "  joint   mode          reached ({unit})        +-   retained   details"
    );
    for [joint, mode, reached, error, retained, details] in mode_rows(out) {
        let _ = writeln!(
            s,
            "  {joint:>5}   {mode:<12} {reached:>14} {error:>9}   {retained:>8}   {details}"
        );
    }
    for line in mode_worst(out) {
        let _ = writeln!(s, "  {line}");
    }
    s
}

fn markdown(out: &Report) -> String {
    let mut s = String::new();
    let unit = out.subject.unit;
    let _ = writeln!(s, "# Failure tolerance of {}\n", out.subject.arm);
    let _ = writeln!(
        s,
        "Each joint in turn swings freely under gravity (the others actuated within their \
         limits{}); voxels of {} m over the reach. Healthy workspace: {} +- {} {unit}.\n",
        if out.subject.identity.policy == LimitPolicy::Ignore {
            ", limits ignored"
        } else {
            ""
        },
        number(out.subject.grid.resolution, 4),
        number(out.healthy.measure.estimate, 4),
        number(out.healthy.measure.error, 4)
    );
    let _ = writeln!(
        s,
        "| joint | stably reachable ({unit}) | +- | retained | at best neutrally ({unit}) | only unstably ({unit}) | converged |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for j in &out.joints {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} % | {} | {} | {} |",
            j.joint,
            number(j.retention.stable.estimate, 4),
            number(j.retention.stable.error, 4),
            100.0 * j.retention.retained,
            number(j.retention.neutral_only, 4),
            number(j.retention.unstable_only, 4),
            if j.fill.converged { "yes" } else { "no" }
        );
    }
    if let Some(w) = out.worst_joint {
        let _ = writeln!(
            s,
            "\nWorst: joint {w} (its failure leaves the least reachable with a stable or neutral rest)."
        );
    }
    if !out.modes.free_only() {
        let _ = writeln!(
            s,
            "\n## Locked and braked joints\n\nA joint that locks at a value nobody chooses leaves what the arm reaches at every lock value (the failure-tolerant volume); a braked joint can be released, swung by gravity to a stable rest and locked there (docs/failure-modes.md).\n"
        );
        let _ = writeln!(
            s,
            "| joint | mode | reached ({unit}) | +- | retained | details |\n|---|---|---|---|---|---|"
        );
        for row in mode_rows(out) {
            let _ = writeln!(s, "| {} |", row.join(" | "));
        }
        for line in mode_worst(out) {
            let _ = writeln!(s, "\n{}{}.", line[..1].to_uppercase(), &line[1..]);
        }
    }
    let _ = writeln!(
        s,
        "\nA neutral rest has no restoring torque (the failed joint's axis along gravity, or its \
         outboard masses on the axis): gravity leaves the joint where it is, but nothing brings it \
         back; the paper does not count it as stable."
    );
    let _ = writeln!(
        s,
        "\nMade by `freeswing report` (seed {}); the numbers and their rounds are in report.json.",
        out.subject.identity.options.seed
    );
    s
}

/// Writes the report's JSON (to `--json`) and, with `--out DIR`, report.md and report.json.
fn write_report(
    parts: Vec<ReportPart>,
    json: Option<&Path>,
    dir: Option<&Path>,
    seconds: Option<f64>,
    pictures: Vec<(std::path::PathBuf, Vec<u8>)>,
) -> Result<(), CliError> {
    let report = merge_parts(parts)?;
    let mut outputs = Outputs::check(None, json)?;
    if let Some(d) = dir {
        std::fs::create_dir_all(d).map_err(|error| CliError::WriteFile {
            path: d.display().to_string(),
            error,
        })?;
        let md = d.join("report.md");
        let js = d.join("report.json");
        let bars = d.join("bars.svg");
        outputs.also(&md)?;
        outputs.also(&js)?;
        outputs.also(&bars)?;
        outputs.stage(&md, markdown(&report).into_bytes());
        outputs.stage(&js, crate::output::document(&report)?);
        let scene = freeswing::picture::volume::report_scene(&report);
        outputs.stage(&bars, scene.encode(&bars)?);
        for (path, bytes) in pictures {
            outputs.also(&path)?;
            outputs.stage(&path, bytes);
        }
    }
    finish(outputs, json, &report, || {
        let mut t = table(&report);
        if let Some(sec) = seconds {
            let _ = writeln!(t, "  {sec:.1} s");
        }
        t
    })
}

pub(crate) fn run(args: &ReportArgs) -> Result<(), CliError> {
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    if shard.is_some() && (args.json.is_none() || args.out.is_some()) {
        return Err(CliError::Usage(
            "--shard writes a part file: give --json FILE (and no --out); join the parts with \
             `freeswing merge PARTS... --out DIR`"
                .into(),
        ));
    }
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let policy = if args.arm.ignore_limits {
        LimitPolicy::Ignore
    } else {
        LimitPolicy::Respect
    };
    let opts = options(&args.volume);
    let values = args
        .lock_values
        .unwrap_or(freeswing::model::DEFAULT_LOCK_VALUES);
    if args.lock_values.is_some() && args.failure.iter().all(|m| *m == ReportMode::Free) {
        return Err(CliError::Usage(
            "--lock-values goes with --failure locked or braked".into(),
        ));
    }
    let modes = ReportModes {
        locked: args.failure.contains(&ReportMode::Locked).then_some(values),
        braked: args.failure.contains(&ReportMode::Braked).then_some(values),
    };
    let progress = Progress::new(args.quiet);
    let start = Instant::now();
    // With --out (and no shard), each joint's sections beside the healthy arm's, as
    // DIR/joint-J.png: the grids are drawn as they are made, not kept.
    let mut healthy_grid: Option<LabelGrid> = None;
    let mut pictures: Vec<(std::path::PathBuf, Vec<u8>)> = Vec::new();
    let mut picture_error: Option<CliError> = None;
    let part = report_part_with(
        chain,
        policy,
        shard.unwrap_or_else(Shard::whole),
        &opts,
        &modes,
        &|d, t| progress.set("report", d, t),
        &mut |joint, grid| {
            let Some(dir) = args.out.as_deref() else {
                return;
            };
            match (joint, &healthy_grid) {
                (None, _) => healthy_grid = Some(grid.clone()),
                (Some(j), Some(h)) => {
                    let path = dir.join(format!("joint-{j}.png"));
                    let title = format!("{}: joint {j} failed", chain.name());
                    let at = centroid(grid).unwrap_or([0.0; 3]);
                    match workspace_scene(grid, h, at, &title, freeswing::FailureMode::Free)
                        .encode(&path)
                    {
                        Ok(bytes) => pictures.push((path, bytes)),
                        Err(e) => picture_error = Some(e.into()),
                    }
                }
                (Some(_), None) => {}
            }
        },
    )?;
    if let Some(e) = picture_error {
        return Err(e);
    }
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    match shard {
        Some(sh) => {
            let outputs = Outputs::check(None, args.json.as_deref())?;
            finish(outputs, args.json.as_deref(), &part, || {
                format!(
                    "{}: part {} of {} (joints {:?}{}), {seconds:.1} s\n",
                    part.subject.arm,
                    sh.index(),
                    sh.count(),
                    part.joints.iter().map(|j| j.joint).collect::<Vec<_>>(),
                    if part.healthy.is_some() {
                        " and the healthy arm"
                    } else {
                        ""
                    }
                )
            })
        }
        None => write_report(
            vec![part],
            args.json.as_deref(),
            args.out.as_deref(),
            Some(seconds),
            pictures,
        ),
    }
}

/// Merges the texts of report part files (`freeswing merge`): the library's merge checks that
/// they are every part of one report.
pub(crate) fn merge(texts: Vec<PartText>, args: &MergeArgs) -> Result<(), CliError> {
    let parts = texts
        .iter()
        .map(|t| t.parse::<ReportPart>("report --shard"))
        .collect::<Result<Vec<_>, _>>()?;
    write_report(
        parts,
        args.json.as_deref(),
        args.out.as_deref(),
        None,
        Vec::new(),
    )
}
