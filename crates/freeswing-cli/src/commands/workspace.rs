//! `freeswing workspace ARM --failed-joint K`: the post-failure workspace as a voxel volume,
//! against the healthy arm's, as a table, JSON and a NumPy label grid.

use crate::arm::ArmSpec;
use crate::cli::{MergeArgs, Values, VolumeArgs, WorkspaceArgs};
use crate::commands::parts::{PartText, WORKSPACE_PART, parse_shard};
use crate::error::CliError;
use crate::output::{Outputs, finish, number};
use crate::progress::Progress;
use freeswing::picture::volume::workspace_scene;
use freeswing::workspace::{
    Bounds, FailureDoc, Label, LabelGrid, VoxelGrid, WorkspacePart, WorkspaceSummary,
    merge_workspace, workspace, workspace_part,
};
use freeswing::{Chain, Failure, WorkspaceOptions};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// The options `--resolution`, `--samples`, `--rounds` and `--seed` give, the rest at their
/// defaults.
pub(crate) fn options(v: &VolumeArgs) -> WorkspaceOptions {
    WorkspaceOptions {
        resolution: v.resolution,
        samples_per_round: v.samples,
        max_rounds: v.rounds,
        seed: v.seed,
        ..WorkspaceOptions::default()
    }
}

/// The workspace document: the library's summary and the run's seconds.
#[derive(Serialize)]
struct WorkspaceOut {
    #[serde(flatten)]
    summary: WorkspaceSummary,
    seconds: f64,
}

/// The centre of the stably reachable cells (of the reached ones when none is stable).
pub(crate) fn centroid(g: &LabelGrid) -> Option<[f64; 3]> {
    for at_least in [Label::Stable, Label::Unstable] {
        let mut sum = [0.0; 3];
        let mut n = 0usize;
        for (cell, &b) in g.labels.iter().enumerate() {
            if b >= at_least as u8 {
                let c = g.grid.centre(cell);
                for a in 0..3 {
                    sum[a] += c[a];
                }
                n += 1;
            }
        }
        if n > 0 {
            return Some(sum.map(|v| v / n as f64));
        }
    }
    None
}

/// The label grid as a NumPy `.npy` file (format 1.0): `uint8`, C order, shape `(nz, ny, nx)`
/// or `(ny, nx)` for a planar grid (x varies fastest, as the labels are stored).
pub(crate) fn npy(grid: &VoxelGrid, labels: &[u8]) -> Vec<u8> {
    let [nx, ny, nz] = grid.dims();
    let shape = if grid.is_planar() {
        format!("({ny}, {nx})")
    } else {
        format!("({nz}, {ny}, {nx})")
    };
    let mut header = format!("{{'descr': '|u1', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (6) + version (2) + length (2) + header + newline: a multiple of 64.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + labels.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    let len = u16::try_from(header.len()).unwrap_or(u16::MAX);
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(labels);
    out
}

fn bounds(values: &[f64], planar: bool) -> Result<Bounds, CliError> {
    match (values, planar) {
        ([a, b, c, d], true) => Ok(Bounds {
            min: [*a, *c, 0.0],
            max: [*b, *d, 0.0],
        }),
        ([a, b, c, d, e, f], false) => Ok(Bounds {
            min: [*a, *c, *e],
            max: [*b, *d, *f],
        }),
        _ => Err(CliError::Usage(format!(
            "--bounds takes xmin,xmax,ymin,ymax{}; got {} numbers",
            if planar {
                " for a planar arm"
            } else {
                ",zmin,zmax"
            },
            values.len()
        ))),
    }
}

/// How the joint failed, for a summary line or a title: "failed", "locked at A", "locked at any
/// of N values", "braked (N bins)".
fn how(failure: &FailureDoc) -> String {
    match (failure.mode.as_str(), failure.angle, failure.values) {
        ("braked", _, Some(n)) => format!("braked (lockable values sought in {n} bins)"),
        (_, Some(a), _) => format!("locked at {}", number(a, 4)),
        (_, None, Some(n)) => format!("locked at any of {n} values"),
        _ => "failed".to_string(),
    }
}

fn summary(out: &WorkspaceOut) -> String {
    let mut s = String::new();
    let w = &out.summary;
    let g = &w.subject.grid;
    let [nx, ny, nz] = g.dims;
    let size = if g.planar {
        format!("{nx} x {ny}")
    } else {
        format!("{nx} x {ny} x {nz}")
    };
    let _ = writeln!(
        s,
        "{}: joint {} {}, {} m cells ({size}), {:.1} s",
        w.subject.arm,
        w.failed_joint,
        how(&w.failure),
        number(g.resolution, 4),
        out.seconds
    );
    let unit = w.subject.unit.as_str();
    let h = w.healthy.estimate;
    let share = |v: f64| {
        if h > 0.0 {
            format!("{:5.1} %", 100.0 * v / h)
        } else {
            "    -".into()
        }
    };
    let _ = writeln!(
        s,
        "                          {unit:>16}         +-   of healthy"
    );
    let r = &w.retention;
    for (name, m) in [
        ("healthy arm", &w.healthy),
        ("stably reachable", &r.stable),
        ("reachable at all", &r.reachable),
    ] {
        let _ = writeln!(
            s,
            "  {name:<28} {:>10} {:>10}   {}",
            number(m.estimate, 4),
            number(m.error, 4),
            share(m.estimate)
        );
    }
    for (name, v) in [
        ("at best with a neutral rest", r.neutral_only),
        ("reachable only unstably", r.unstable_only),
    ] {
        let _ = writeln!(
            s,
            "  {name:<28} {:>10} {:>10}   {}",
            number(v, 4),
            "",
            share(v)
        );
    }
    for (name, fill) in [("failed", &w.failed_fill), ("healthy", &w.healthy_fill)] {
        let _ = writeln!(
            s,
            "  {name} arm: {} rounds, {}",
            fill.rounds.len(),
            if fill.converged {
                "converged (the last changed each measure by < 0.5 %)"
            } else {
                "NOT converged: raise --rounds or --samples"
            }
        );
        for (i, r) in fill.rounds.iter().enumerate() {
            let _ = writeln!(
                s,
                "    {:>2}: {:>10} samples, {:>8} solves ({} labelled): stable {} {unit}, neutral {} {unit}, only unstable {} {unit}",
                i + 1,
                r.samples,
                r.solves,
                r.solved,
                number(r.stable, 4),
                number(r.neutral, 4),
                number(r.unstable, 4)
            );
        }
    }
    s
}

/// A workspace part file: its kind, how the arm was named and loaded (for the merge, which
/// needs the arm), and the library's part.
#[derive(Serialize, Deserialize, Debug)]
struct PartFile {
    kind: String,
    load: ArmSpec,
    #[serde(flatten)]
    part: WorkspacePart,
}

/// Where a workspace's results go: `--json`, `--out`, `--npy`, `--at`.
struct Targets<'a> {
    json: Option<&'a Path>,
    out: Option<&'a Path>,
    npy: Option<&'a Path>,
    at: Option<&'a Values>,
}

impl Targets<'_> {
    /// The files checked before any work is done, and the section point.
    fn check(&self) -> Result<(Outputs, Option<[f64; 3]>), CliError> {
        let mut outputs = Outputs::check(self.out, self.json)?;
        let at = match self.at.map(|v| v.0.as_slice()) {
            None => None,
            Some([x, y, z]) => Some([*x, *y, *z]),
            Some(other) => {
                return Err(CliError::Usage(format!(
                    "--at takes x,y,z; got {} numbers",
                    other.len()
                )));
            }
        };
        if let Some(p) = self.npy {
            outputs.also(p)?;
        }
        Ok((outputs, at))
    }
}

/// Writes a computed (or merged) workspace: the label grid, the picture, the JSON or the table.
fn write(
    targets: &Targets<'_>,
    (mut outputs, at): (Outputs, Option<[f64; 3]>),
    w: &freeswing::Workspace,
    seconds: f64,
) -> Result<(), CliError> {
    if let Some(p) = targets.npy {
        outputs.stage(p, npy(&w.failed.grid, &w.failed.labels));
    }
    outputs.picture(|| {
        let at = at.unwrap_or_else(|| centroid(&w.failed).unwrap_or([0.0; 3]));
        let title = format!(
            "{}: joint {} {}, {} m voxels",
            w.subject.arm,
            w.failed_joint,
            how(&FailureDoc::of(w.failure)),
            number(w.failed.grid.step(), 3)
        );
        Ok(workspace_scene(
            &w.failed, &w.healthy, at, &title, w.failure,
        ))
    })?;
    let out = WorkspaceOut {
        summary: w.summary(),
        seconds,
    };
    finish(outputs, targets.json, &out, || summary(&out))
}

/// The failure and the options `args` name for `chain`.
fn problem<'c>(
    args: &WorkspaceArgs,
    spec: &ArmSpec,
    chain: &'c Chain,
) -> Result<(Failure<'c>, WorkspaceOptions), CliError> {
    let mut failure = spec.failure(chain, args.failed_joint)?;
    if let Some(t) = args.torque_bound {
        failure = failure.with_torque_bound(t)?;
    }
    let failure = crate::arm::in_mode(failure, &args.mode)?;
    let opts = WorkspaceOptions {
        bounds: args
            .bounds
            .as_ref()
            .map(|v| bounds(&v.0, chain.is_planar()))
            .transpose()?,
        ..options(&args.volume)
    };
    Ok((failure, opts))
}

pub(crate) fn run(args: &WorkspaceArgs) -> Result<(), CliError> {
    let shard = args.shard.as_deref().map(parse_shard).transpose()?;
    if shard.is_some()
        && (args.json.as_deref().is_none_or(|p| p.as_os_str() == "-")
            || args.out.is_some()
            || args.npy.is_some()
            || args.at.is_some())
    {
        return Err(CliError::Usage(
            "--shard writes a part file: give --json FILE (and no --out, --npy or --at); join \
             the parts with `freeswing merge PARTS... --json FILE` (and --out, --npy there)"
                .into(),
        ));
    }
    if shard.is_some() && !args.mode.failure.is_free() {
        return Err(CliError::Usage(
            "--shard splits a free-swinging workspace; a locked or braked one runs whole".into(),
        ));
    }
    let targets = Targets {
        json: args.json.as_deref(),
        out: args.out.as_deref(),
        npy: args.npy.as_deref(),
        at: args.at.as_ref(),
    };
    let checked = targets.check()?;
    let spec = ArmSpec::of(&args.arm)?;
    let arm = spec.load()?;
    let chain = &arm.chain;
    let (failure, opts) = problem(args, &spec, chain)?;
    let progress = Progress::new(args.quiet);
    let start = Instant::now();
    let tick = |d, t| progress.set("volume", d, t);
    let Some(sh) = shard else {
        let w = workspace(&failure, &opts, &tick)?;
        progress.finish();
        return write(&targets, checked, &w, start.elapsed().as_secs_f64());
    };
    let part = workspace_part(&failure, &opts, sh, &tick)?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    let records: usize = part.failed.iter().chain(&part.healthy).map(Vec::len).sum();
    let file = PartFile {
        kind: WORKSPACE_PART.into(),
        load: spec,
        part,
    };
    finish(checked.0, args.json.as_deref(), &file, || {
        format!(
            "{}: joint {} failed, part {} of {} ({} rounds of samples, {records} records), \
             {seconds:.1} s\n",
            file.part.subject.arm,
            file.part.failed_joint,
            sh.index(),
            sh.count(),
            file.part.failed.len()
        )
    })
}

/// Merges the texts of workspace part files (`freeswing merge`) into the workspace the
/// unsharded run computes, and writes it as that run does. The arm is loaded as the first part
/// names it (or from `--arm`); the library's merge checks every part against it.
pub(crate) fn merge(texts: Vec<PartText>, args: &MergeArgs) -> Result<(), CliError> {
    let targets = Targets {
        json: args.json.as_deref(),
        out: args.out.as_deref(),
        npy: args.npy.as_deref(),
        at: args.at.as_ref(),
    };
    let checked = targets.check()?;
    let files = texts
        .iter()
        .map(|t| t.parse::<PartFile>("workspace --shard"))
        .collect::<Result<Vec<_>, _>>()?;
    let first = files
        .first()
        .ok_or_else(|| CliError::Usage("no part files given".into()))?;
    let mut spec = first.load.clone();
    if let Some(a) = &args.arm {
        spec.source.clone_from(a);
    }
    let arm = spec.load()?;
    let chain = &arm.chain;
    let recorded = first.part.subject.identity.fingerprint;
    if chain.fingerprint() != recorded {
        return Err(CliError::Usage(format!(
            "{}: loads as another arm than the parts were computed for (fingerprint {}, \
             the parts' {recorded}): give the same file with --arm",
            spec.source,
            chain.fingerprint()
        )));
    }
    let mut failure = spec.failure(chain, first.part.failed_joint)?;
    if first.part.torque_bound > 0.0 {
        failure = failure.with_torque_bound(first.part.torque_bound)?;
    }
    let opts = first.part.subject.identity.options.clone();
    let parts: Vec<WorkspacePart> = files.into_iter().map(|f| f.part).collect();
    let progress = Progress::new(args.quiet);
    let start = Instant::now();
    let w = merge_workspace(&failure, &opts, parts, &|d, t| {
        progress.set("merge", d, t);
    })?;
    progress.finish();
    write(&targets, checked, &w, start.elapsed().as_secs_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_headers_are_aligned() {
        let g = VoxelGrid::around(1.0, 0.5, false).unwrap_or_else(|e| panic!("{e}"));
        let labels = vec![0u8; g.len()];
        let bytes = npy(&g, &labels);
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let len = usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
        assert_eq!((10 + len) % 64, 0);
        assert_eq!(bytes.len(), 10 + len + g.len());
    }
}
