//! `freeswing report ARM`: the failure-tolerance report (every joint's failure, against the
//! healthy workspace), its shards (`--shard I/N`) and `freeswing merge`, which joins the shards'
//! part files into exactly the report the unsharded run writes.

use crate::arm;
use crate::cli::{MergeArgs, ReportArgs};
use crate::commands::parts::{PartText, parse_shard};
use crate::commands::workspace::{GridOut, MeasureOut, RoundOut, centroid, options, options_of};
use crate::error::CliError;
use crate::output::{Outputs, finish, number};
use crate::progress::Progress;
use freeswing::model::LimitPolicy;
use freeswing::picture::volume::workspace_scene;
use freeswing::workspace::{
    Fill, HealthySummary, JointSummary, LabelGrid, PartIdentity, Report, ReportPart, Shard,
    grid_for, merge as merge_parts, report_part_with,
};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// What every part of one report must share: the arm, the grid, the options.
#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
struct Setup {
    arm: String,
    dof: usize,
    /// The chain's fingerprint (`Chain::fingerprint`): parts of different arms of one name differ.
    fingerprint: String,
    unit: String,
    grid: serde_json::Value,
    resolution: Option<f64>,
    samples: Option<usize>,
    rounds: usize,
    seed: u64,
    ignore_limits: bool,
}

impl Setup {
    /// The identity of a part computed with this setup, as the library's merge checks it.
    fn identity(&self, shown: &str) -> Result<PartIdentity, CliError> {
        Ok(PartIdentity {
            fingerprint: self.fingerprint.parse().map_err(|_| {
                CliError::Usage(format!(
                    "{shown}: the fingerprint {:?} is not 16 hex digits",
                    self.fingerprint
                ))
            })?,
            policy: if self.ignore_limits {
                LimitPolicy::Ignore
            } else {
                LimitPolicy::Respect
            },
            options: options_of(self.resolution, self.samples, self.rounds, self.seed),
        })
    }
}

#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
struct FillOut {
    converged: bool,
    rounds: Vec<RoundOut>,
}

#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
struct HealthyOut {
    measure: MeasureOut,
    fill: FillOut,
}

#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
struct JointOut {
    joint: usize,
    stable: MeasureOut,
    held: MeasureOut,
    reachable: MeasureOut,
    fill: FillOut,
}

/// A part file (the schema tag is written by the document, read back here).
#[derive(Serialize, Deserialize, Debug)]
struct PartOut {
    part: [usize; 2],
    setup: Setup,
    healthy: Option<HealthyOut>,
    joints: Vec<JointOut>,
}

/// One joint's line of the report as written.
#[derive(Serialize)]
struct LineOut<'a> {
    joint: usize,
    stable: &'a MeasureOut,
    held: &'a MeasureOut,
    reachable: &'a MeasureOut,
    neutral_only: f64,
    unstable_only: f64,
    retained: f64,
    fill: &'a FillOut,
}

#[derive(Serialize)]
struct ReportOut<'a> {
    #[serde(flatten)]
    setup: &'a Setup,
    healthy: &'a HealthyOut,
    joints: Vec<LineOut<'a>>,
    worst_joint: Option<usize>,
}

fn fill_out(f: &Fill) -> FillOut {
    FillOut {
        converged: f.converged,
        rounds: f.rounds.iter().map(RoundOut::of).collect(),
    }
}
fn fill_in(f: &FillOut) -> Fill {
    Fill {
        converged: f.converged,
        rounds: f.rounds.iter().map(RoundOut::to_round).collect(),
    }
}
fn joint_out(j: &JointSummary) -> JointOut {
    JointOut {
        joint: j.joint,
        stable: MeasureOut::of(&j.stable),
        held: MeasureOut::of(&j.held),
        reachable: MeasureOut::of(&j.reachable),
        fill: fill_out(&j.fill),
    }
}
fn joint_in(j: &JointOut) -> JointSummary {
    JointSummary {
        joint: j.joint,
        stable: j.stable.to_measure(),
        held: j.held.to_measure(),
        reachable: j.reachable.to_measure(),
        fill: fill_in(&j.fill),
    }
}

fn report_json<'a>(
    setup: &'a Setup,
    report: &Report,
    healthy: &'a HealthyOut,
    lines: &'a [JointOut],
) -> ReportOut<'a> {
    let h = healthy.measure.estimate();
    ReportOut {
        setup,
        healthy,
        joints: lines
            .iter()
            .map(|j| LineOut {
                joint: j.joint,
                stable: &j.stable,
                held: &j.held,
                reachable: &j.reachable,
                neutral_only: j.held.estimate() - j.stable.estimate(),
                unstable_only: j.reachable.estimate() - j.held.estimate(),
                retained: if h > 0.0 {
                    j.stable.estimate() / h
                } else {
                    0.0
                },
                fill: &j.fill,
            })
            .collect(),
        worst_joint: report.worst().map(|j| j.joint),
    }
}

fn table(out: &ReportOut<'_>) -> String {
    let mut s = String::new();
    let unit = &out.setup.unit;
    let _ = writeln!(
        s,
        "{}: failure tolerance, {} m cells, healthy workspace {} +- {} {unit}",
        out.setup.arm,
        number(grid_step(out.setup), 4),
        number(out.healthy.measure.estimate(), 4),
        number(out.healthy.measure.error(), 4)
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
            number(j.stable.estimate(), 4),
            number(j.stable.error(), 4),
            100.0 * j.retained,
            number(j.neutral_only, 4),
            number(j.unstable_only, 4),
            if j.fill.converged { "yes" } else { "NO" }
        );
    }
    if out
        .joints
        .iter()
        .any(|j| j.neutral_only > j.stable.estimate())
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
    s
}

fn grid_step(setup: &Setup) -> f64 {
    setup.grid["resolution"].as_f64().unwrap_or(f64::NAN)
}

fn markdown(out: &ReportOut<'_>) -> String {
    let mut s = String::new();
    let unit = &out.setup.unit;
    let _ = writeln!(s, "# Failure tolerance of {}\n", out.setup.arm);
    let _ = writeln!(
        s,
        "Each joint in turn swings freely under gravity (the others actuated within their \
         limits{}); voxels of {} m over the reach. Healthy workspace: {} +- {} {unit}.\n",
        if out.setup.ignore_limits {
            ", limits ignored"
        } else {
            ""
        },
        number(grid_step(out.setup), 4),
        number(out.healthy.measure.estimate(), 4),
        number(out.healthy.measure.error(), 4)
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
            number(j.stable.estimate(), 4),
            number(j.stable.error(), 4),
            100.0 * j.retained,
            number(j.neutral_only, 4),
            number(j.unstable_only, 4),
            if j.fill.converged { "yes" } else { "no" }
        );
    }
    if let Some(w) = out.worst_joint {
        let _ = writeln!(
            s,
            "\nWorst: joint {w} (its failure leaves the least reachable with a stable or neutral rest)."
        );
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
        out.setup.seed
    );
    s
}

/// Writes the report's JSON (to `--json`) and, with `--out DIR`, report.md and report.json.
fn write_report(
    setup: &Setup,
    parts: Vec<ReportPart>,
    json: Option<&Path>,
    dir: Option<&Path>,
    seconds: Option<f64>,
    pictures: Vec<(std::path::PathBuf, Vec<u8>)>,
) -> Result<(), CliError> {
    let report = merge_parts(parts)?;
    let healthy = HealthyOut {
        measure: MeasureOut::of(&report.healthy.measure),
        fill: fill_out(&report.healthy.fill),
    };
    let lines: Vec<JointOut> = report.joints.iter().map(joint_out).collect();
    let out = report_json(setup, &report, &healthy, &lines);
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
        outputs.stage(&md, markdown(&out).into_bytes());
        outputs.stage(&js, crate::output::document(&out)?);
        let scene = freeswing::picture::volume::report_scene(&report, &setup.arm);
        outputs.stage(&bars, scene.encode(&bars)?);
        for (path, bytes) in pictures {
            outputs.also(&path)?;
            outputs.stage(&path, bytes);
        }
    }
    finish(outputs, json, &out, || {
        let mut t = table(&out);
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
    let grid = grid_for(chain, &opts)?;
    let setup = Setup {
        arm: chain.name().to_string(),
        dof: chain.dof(),
        fingerprint: arm::fingerprint(chain),
        unit: if chain.is_planar() { "m^2" } else { "m^3" }.into(),
        grid: serde_json::to_value(GridOut::of(&grid)).map_err(std::io::Error::from)?,
        resolution: args.volume.resolution,
        samples: args.volume.samples,
        rounds: args.volume.rounds,
        seed: args.volume.seed,
        ignore_limits: args.arm.ignore_limits,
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
                    match workspace_scene(grid, h, at, &title).encode(&path) {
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
            let file = PartOut {
                part: [sh.index(), sh.count()],
                setup,
                healthy: part.healthy.as_ref().map(|h| HealthyOut {
                    measure: MeasureOut::of(&h.measure),
                    fill: fill_out(&h.fill),
                }),
                joints: part.joints.iter().map(joint_out).collect(),
            };
            let outputs = Outputs::check(None, args.json.as_deref())?;
            finish(outputs, args.json.as_deref(), &file, || {
                format!(
                    "{}: part {} of {} (joints {:?}{}), {seconds:.1} s\n",
                    file.setup.arm,
                    sh.index(),
                    sh.count(),
                    file.joints.iter().map(|j| j.joint).collect::<Vec<_>>(),
                    if file.healthy.is_some() {
                        " and the healthy arm"
                    } else {
                        ""
                    }
                )
            })
        }
        None => write_report(
            &setup,
            vec![part],
            args.json.as_deref(),
            args.out.as_deref(),
            Some(seconds),
            pictures,
        ),
    }
}

/// Merges the texts of report part files (`freeswing merge`).
pub(crate) fn merge(texts: Vec<PartText>, args: &MergeArgs) -> Result<(), CliError> {
    let mut setup: Option<Setup> = None;
    let mut parts = Vec::new();
    for t in texts {
        let part: PartOut = t.parse("report --shard")?;
        let shown = t.shown;
        match &setup {
            None => setup = Some(part.setup.clone()),
            Some(s) if *s != part.setup => {
                return Err(CliError::Usage(format!(
                    "{shown}: another arm or other options than {} (arm {:?} {} vs {:?} {})",
                    args.parts[0].display(),
                    part.setup.arm,
                    part.setup.fingerprint,
                    s.arm,
                    s.fingerprint
                )));
            }
            Some(_) => {}
        }
        let shard = Shard::new(part.part[0], part.part[1])
            .map_err(|e| CliError::Usage(format!("{shown}: {e}")))?;
        let expected = shard.joints(part.setup.dof);
        let got: Vec<usize> = part.joints.iter().map(|j| j.joint).collect();
        if got != expected || part.healthy.is_some() != (shard.index() == 1) {
            return Err(CliError::Usage(format!(
                "{shown}: part {}/{} should hold joints {expected:?}{}; it holds {got:?}",
                shard.index(),
                shard.count(),
                if shard.index() == 1 {
                    " and the healthy arm"
                } else {
                    ""
                }
            )));
        }
        parts.push(ReportPart {
            shard,
            identity: part.setup.identity(&shown)?,
            healthy: part.healthy.as_ref().map(|h| HealthySummary {
                measure: h.measure.to_measure(),
                fill: fill_in(&h.fill),
            }),
            joints: part.joints.iter().map(joint_in).collect(),
        });
    }
    let setup = setup.ok_or_else(|| CliError::Usage("no part files given".into()))?;
    write_report(
        &setup,
        parts,
        args.json.as_deref(),
        args.out.as_deref(),
        None,
        Vec::new(),
    )
}
