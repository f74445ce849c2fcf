//! `freeswing workspace ARM --failed-joint K`: the post-failure workspace as a voxel volume,
//! against the healthy arm's, as a table, JSON and a NumPy label grid.

use crate::arm::{self, ArmSpec};
use crate::cli::{MergeArgs, Values, VolumeArgs, WorkspaceArgs};
use crate::commands::parts::{PartText, WORKSPACE_PART, parse_shard};
use crate::error::CliError;
use crate::output::{Outputs, finish, number};
use crate::progress::Progress;
use freeswing::picture::volume::workspace_scene;
use freeswing::workspace::{
    Bounds, Label, LabelGrid, Measure, PartIdentity, Record, Round, Shard, VoxelGrid,
    WorkspacePart, grid_for, merge_workspace, workspace, workspace_part,
};
use freeswing::{Chain, Failure, WorkspaceOptions};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// The options `--resolution`, `--samples`, `--rounds` and `--seed` give.
pub(crate) fn options(v: &VolumeArgs) -> WorkspaceOptions {
    options_of(v.resolution, v.samples, v.rounds, v.seed)
}

/// The workspace options of a resolution, samples per round, rounds and seed (from the command
/// line, or from a part file's setup), the rest at their defaults.
pub(crate) fn options_of(
    resolution: Option<f64>,
    samples: Option<usize>,
    rounds: usize,
    seed: u64,
) -> WorkspaceOptions {
    WorkspaceOptions {
        resolution,
        samples_per_round: samples,
        max_rounds: rounds,
        seed,
        ..WorkspaceOptions::default()
    }
}

#[derive(Serialize, Deserialize, Clone, PartialEq, Debug, Default)]
pub(crate) struct GridOut {
    origin: [f64; 3],
    resolution: f64,
    dims: [usize; 3],
    planar: bool,
    cells: String,
}

impl GridOut {
    pub(crate) fn of(g: &VoxelGrid) -> GridOut {
        GridOut {
            origin: g.origin(),
            resolution: g.step(),
            dims: g.dims(),
            planar: g.is_planar(),
            cells: "x fastest, then y, then z; each cell from origin + index * resolution".into(),
        }
    }
}

/// A measure as JSON ([`freeswing::workspace::Measure`]); `report` and `merge` read it back.
#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
pub(crate) struct MeasureOut {
    estimate: f64,
    error: f64,
    covered: f64,
    cells: usize,
}

impl MeasureOut {
    pub(crate) fn of(m: &Measure) -> MeasureOut {
        MeasureOut {
            estimate: m.estimate,
            error: m.error,
            covered: m.covered,
            cells: m.cells,
        }
    }
    pub(crate) fn to_measure(&self) -> Measure {
        Measure {
            estimate: self.estimate,
            error: self.error,
            covered: self.covered,
            cells: self.cells,
        }
    }
    pub(crate) fn estimate(&self) -> f64 {
        self.estimate
    }
    pub(crate) fn error(&self) -> f64 {
        self.error
    }
}

/// A round as JSON ([`Round`]).
#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
pub(crate) struct RoundOut {
    samples: u64,
    solves: u64,
    solved: u64,
    stable: f64,
    neutral: f64,
    unstable: f64,
}

impl RoundOut {
    pub(crate) fn of(r: &Round) -> RoundOut {
        RoundOut {
            samples: r.samples,
            solves: r.solves,
            solved: r.solved,
            stable: r.stable,
            neutral: r.neutral,
            unstable: r.unstable,
        }
    }
    pub(crate) fn to_round(&self) -> Round {
        Round {
            samples: self.samples,
            solves: self.solves,
            solved: self.solved,
            stable: self.stable,
            neutral: self.neutral,
            unstable: self.unstable,
        }
    }
}

#[derive(Serialize)]
struct FillOut {
    converged: bool,
    rounds: Vec<RoundOut>,
    /// Run-length encoding of the label grid, cells x fastest: `[label, run]` pairs.
    labels_rle: Vec<[u64; 2]>,
}

#[derive(Serialize)]
struct WorkspaceOut<'a> {
    arm: &'a str,
    failed_joint: usize,
    unit: &'static str,
    grid: GridOut,
    healthy: MeasureOut,
    stable: MeasureOut,
    held: MeasureOut,
    reachable: MeasureOut,
    neutral_only: f64,
    unstable_only: f64,
    retained: f64,
    failed_fill: FillOut,
    healthy_fill: FillOut,
    seconds: f64,
}

fn measure(g: &LabelGrid, at_least: Label) -> MeasureOut {
    MeasureOut::of(&Measure::of(g, at_least))
}

/// `[label, run]` pairs of `labels` in order.
fn run_lengths(labels: &[u8]) -> Vec<[u64; 2]> {
    let mut out: Vec<[u64; 2]> = Vec::new();
    for &b in labels {
        match out.last_mut() {
            Some(last) if last[0] == u64::from(b) => last[1] += 1,
            _ => out.push([u64::from(b), 1]),
        }
    }
    out
}

fn fill_out(g: &LabelGrid) -> FillOut {
    FillOut {
        converged: g.converged,
        rounds: g.rounds.iter().map(RoundOut::of).collect(),
        labels_rle: run_lengths(&g.labels),
    }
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

fn summary(out: &WorkspaceOut<'_>, w: &freeswing::Workspace) -> String {
    let mut s = String::new();
    let g = &w.failed.grid;
    let [nx, ny, nz] = g.dims();
    let size = if g.is_planar() {
        format!("{nx} x {ny}")
    } else {
        format!("{nx} x {ny} x {nz}")
    };
    let _ = writeln!(
        s,
        "{}: joint {} failed, {} m cells ({size}), {:.1} s",
        out.arm,
        out.failed_joint,
        number(g.step(), 4),
        out.seconds
    );
    let unit = out.unit;
    let h = out.healthy.estimate;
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
    for (name, m) in [
        ("healthy arm", &out.healthy),
        ("stably reachable", &out.stable),
        ("reachable at all", &out.reachable),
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
        ("at best with a neutral rest", out.neutral_only),
        ("reachable only unstably", out.unstable_only),
    ] {
        let _ = writeln!(
            s,
            "  {name:<28} {:>10} {:>10}   {}",
            number(v, 4),
            "",
            share(v)
        );
    }
    for (name, fill) in [("failed", &out.failed_fill), ("healthy", &out.healthy_fill)] {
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

/// What every part of one workspace shares, and what `merge` needs to compute the same
/// workspace again: the arm as it was named and loaded, its fingerprint, the options.
#[derive(Serialize, Deserialize, Clone, PartialEq, Debug)]
struct Setup {
    arm: ArmSpec,
    name: String,
    fingerprint: String,
    failed_joint: usize,
    torque_bound: Option<f64>,
    bounds: Option<Vec<f64>>,
    resolution: Option<f64>,
    samples: Option<usize>,
    rounds: usize,
    seed: u64,
    grid: GridOut,
}

impl Setup {
    fn of(args: &WorkspaceArgs, spec: ArmSpec, chain: &Chain) -> Result<Setup, CliError> {
        let mut setup = Setup {
            arm: spec,
            name: chain.name().to_string(),
            fingerprint: arm::fingerprint(chain),
            failed_joint: args.failed_joint,
            torque_bound: args.torque_bound,
            bounds: args.bounds.as_ref().map(|v| v.0.clone()),
            resolution: args.volume.resolution,
            samples: args.volume.samples,
            rounds: args.volume.rounds,
            seed: args.volume.seed,
            grid: GridOut::default(),
        };
        let (_, opts) = setup.problem(chain)?;
        setup.grid = GridOut::of(&grid_for(chain, &opts)?);
        Ok(setup)
    }

    /// The failure and the options of this setup, for `chain`.
    fn problem<'c>(&self, chain: &'c Chain) -> Result<(Failure<'c>, WorkspaceOptions), CliError> {
        let mut failure = self.arm.failure(chain, self.failed_joint)?;
        if let Some(t) = self.torque_bound {
            failure = failure.with_torque_bound(t)?;
        }
        let opts = WorkspaceOptions {
            bounds: self
                .bounds
                .as_deref()
                .map(|v| bounds(v, chain.is_planar()))
                .transpose()?,
            ..options_of(self.resolution, self.samples, self.rounds, self.seed)
        };
        Ok((failure, opts))
    }
}

/// One round's records as columns ([`Record`]): the cells, their labels, the samples and the
/// rests' places among each sample's rests.
#[derive(Serialize, Deserialize, Debug)]
struct RecordsOut {
    cells: Vec<usize>,
    labels: Vec<u8>,
    samples: Vec<u64>,
    rests: Vec<u32>,
}

impl RecordsOut {
    fn of(records: &[Record]) -> RecordsOut {
        RecordsOut {
            cells: records.iter().map(|r| r.cell).collect(),
            labels: records.iter().map(|r| r.label as u8).collect(),
            samples: records.iter().map(|r| r.sample).collect(),
            rests: records.iter().map(|r| r.rest).collect(),
        }
    }
    fn to_records(&self, shown: &str) -> Result<Vec<Record>, CliError> {
        let n = self.cells.len();
        if self.labels.len() != n || self.samples.len() != n || self.rests.len() != n {
            return Err(CliError::Usage(format!(
                "{shown}: a round's cells, labels, samples and rests differ in length"
            )));
        }
        (0..n)
            .map(|i| {
                let label = Label::from_byte(self.labels[i]);
                if label == Label::Unreachable || label as u8 != self.labels[i] {
                    return Err(CliError::Usage(format!(
                        "{shown}: label {} is not 1, 2 or 3",
                        self.labels[i]
                    )));
                }
                Ok(Record {
                    cell: self.cells[i],
                    label,
                    sample: self.samples[i],
                    rest: self.rests[i],
                })
            })
            .collect()
    }
}

/// A workspace part file.
#[derive(Serialize, Deserialize, Debug)]
struct PartOut {
    kind: String,
    part: [usize; 2],
    setup: Setup,
    failed: Vec<RecordsOut>,
    healthy: Vec<RecordsOut>,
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
    chain: &Chain,
    w: &freeswing::Workspace,
    seconds: f64,
) -> Result<(), CliError> {
    if let Some(p) = targets.npy {
        outputs.stage(p, npy(&w.failed.grid, &w.failed.labels));
    }
    outputs.picture(|| {
        let at = at.unwrap_or_else(|| centroid(&w.failed).unwrap_or([0.0; 3]));
        let title = format!(
            "{}: joint {} failed, {} m voxels",
            chain.name(),
            w.failed_joint,
            number(w.failed.grid.step(), 3)
        );
        Ok(workspace_scene(&w.failed, &w.healthy, at, &title))
    })?;
    let g = &w.failed.grid;
    let stable = measure(&w.failed, Label::Stable);
    let held = measure(&w.failed, Label::Neutral);
    let reachable = measure(&w.failed, Label::Unstable);
    let out = WorkspaceOut {
        arm: chain.name(),
        failed_joint: w.failed_joint,
        unit: if chain.is_planar() { "m^2" } else { "m^3" },
        grid: GridOut::of(g),
        healthy: measure(&w.healthy, Label::Stable),
        neutral_only: held.estimate - stable.estimate,
        unstable_only: reachable.estimate - held.estimate,
        stable,
        held,
        reachable,
        retained: w.retained(),
        failed_fill: fill_out(&w.failed),
        healthy_fill: fill_out(&w.healthy),
        seconds,
    };
    finish(outputs, targets.json, &out, || summary(&out, w))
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
    let setup = Setup::of(args, spec, chain)?;
    let (failure, opts) = setup.problem(chain)?;
    let progress = Progress::new(args.quiet);
    let start = Instant::now();
    let tick = |d, t| progress.set("volume", d, t);
    let Some(sh) = shard else {
        let w = workspace(&failure, &opts, &tick)?;
        progress.finish();
        return write(&targets, checked, chain, &w, start.elapsed().as_secs_f64());
    };
    let part = workspace_part(&failure, &opts, sh, &tick)?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    let file = PartOut {
        kind: WORKSPACE_PART.into(),
        part: [sh.index(), sh.count()],
        setup,
        failed: part.failed.iter().map(|r| RecordsOut::of(r)).collect(),
        healthy: part.healthy.iter().map(|r| RecordsOut::of(r)).collect(),
    };
    let records: usize = file
        .failed
        .iter()
        .chain(&file.healthy)
        .map(|r| r.cells.len())
        .sum();
    finish(checked.0, args.json.as_deref(), &file, || {
        format!(
            "{}: joint {} failed, part {} of {} ({} rounds of samples, {records} records), \
             {seconds:.1} s\n",
            file.setup.name,
            file.setup.failed_joint,
            sh.index(),
            sh.count(),
            file.setup.rounds
        )
    })
}

/// Merges the texts of workspace part files (`freeswing merge`) into the workspace the
/// unsharded run computes, and writes it as that run does.
pub(crate) fn merge(texts: Vec<PartText>, args: &MergeArgs) -> Result<(), CliError> {
    let targets = Targets {
        json: args.json.as_deref(),
        out: args.out.as_deref(),
        npy: args.npy.as_deref(),
        at: args.at.as_ref(),
    };
    let checked = targets.check()?;
    let mut setup: Option<(String, Setup)> = None;
    let mut parts = Vec::with_capacity(texts.len());
    for t in texts {
        let part: PartOut = t.parse("workspace --shard")?;
        let shown = t.shown;
        match &setup {
            None => setup = Some((shown.clone(), part.setup.clone())),
            Some((first, s)) if *s != part.setup => {
                return Err(CliError::Usage(format!(
                    "{shown}: another arm or other options than {first} (arm {:?} {}, joint {} \
                     vs {:?} {}, joint {})",
                    part.setup.name,
                    part.setup.fingerprint,
                    part.setup.failed_joint,
                    s.name,
                    s.fingerprint,
                    s.failed_joint
                )));
            }
            Some(_) => {}
        }
        let records = |rounds: &[RecordsOut]| -> Result<Vec<Vec<Record>>, CliError> {
            rounds.iter().map(|r| r.to_records(&shown)).collect()
        };
        let fingerprint = part.setup.fingerprint.parse().map_err(|_| {
            CliError::Usage(format!(
                "{shown}: the fingerprint {:?} is not 16 hex digits",
                part.setup.fingerprint
            ))
        })?;
        let shard = Shard::new(part.part[0], part.part[1])
            .map_err(|e| CliError::Usage(format!("{shown}: {e}")))?;
        parts.push((
            fingerprint,
            shard,
            records(&part.failed)?,
            records(&part.healthy)?,
        ));
    }
    let (_, setup) = setup.ok_or_else(|| CliError::Usage("no part files given".into()))?;
    let mut spec = setup.arm.clone();
    if let Some(a) = &args.arm {
        spec.source.clone_from(a);
    }
    let arm = spec.load()?;
    let chain = &arm.chain;
    let print = arm::fingerprint(chain);
    if print != setup.fingerprint {
        return Err(CliError::Usage(format!(
            "{}: loads as another arm than the parts were computed for (fingerprint {print}, \
             the parts' {}): give the same file with --arm",
            spec.source, setup.fingerprint
        )));
    }
    let (failure, opts) = setup.problem(chain)?;
    // Each part as its file describes it: the library's merge checks them against the failure.
    let parts: Vec<WorkspacePart> = parts
        .into_iter()
        .map(|(fingerprint, shard, failed, healthy)| WorkspacePart {
            shard,
            identity: PartIdentity {
                fingerprint,
                policy: failure.limit_policy(),
                options: opts.clone(),
            },
            failed_joint: setup.failed_joint,
            torque_bound: setup.torque_bound.unwrap_or(0.0),
            failed,
            healthy,
        })
        .collect();
    let progress = Progress::new(args.quiet);
    let start = Instant::now();
    let w = merge_workspace(&failure, &opts, parts, &|d, t| {
        progress.set("merge", d, t);
    })?;
    progress.finish();
    write(&targets, checked, chain, &w, start.elapsed().as_secs_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_headers_are_aligned_and_run_lengths_add_up() {
        let g = VoxelGrid::around(1.0, 0.5, false).unwrap_or_else(|e| panic!("{e}"));
        let labels = vec![0u8; g.len()];
        let bytes = npy(&g, &labels);
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let len = usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
        assert_eq!((10 + len) % 64, 0);
        assert_eq!(bytes.len(), 10 + len + g.len());
        let rle = run_lengths(&[0, 0, 2, 2, 2, 1, 0]);
        assert_eq!(rle, vec![[0, 2], [2, 3], [1, 1], [0, 1]]);
    }
}
