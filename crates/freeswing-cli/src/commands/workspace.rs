//! `freeswing workspace ARM --failed-joint K`: the post-failure workspace as a voxel volume,
//! against the healthy arm's, as a table, JSON and a NumPy label grid.

use crate::arm;
use crate::cli::{VolumeArgs, WorkspaceArgs};
use crate::error::CliError;
use crate::output::{Outputs, finish, number};
use crate::progress::Progress;
use freeswing::WorkspaceOptions;
use freeswing::picture::volume::workspace_scene;
use freeswing::workspace::{Bounds, Label, LabelGrid, Measure, Round, VoxelGrid, workspace};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::time::Instant;

/// The options `--resolution`, `--samples`, `--rounds` and `--seed` give.
pub(crate) fn options(v: &VolumeArgs) -> WorkspaceOptions {
    WorkspaceOptions {
        resolution: v.resolution,
        samples_per_round: v.samples,
        max_rounds: v.rounds,
        seed: v.seed,
        ..WorkspaceOptions::default()
    }
}

#[derive(Serialize)]
pub(crate) struct GridOut {
    origin: [f64; 3],
    resolution: f64,
    dims: [usize; 3],
    planar: bool,
    cells: &'static str,
}

impl GridOut {
    pub(crate) fn of(g: &VoxelGrid) -> GridOut {
        GridOut {
            origin: g.origin(),
            resolution: g.step(),
            dims: g.dims(),
            planar: g.is_planar(),
            cells: "x fastest, then y, then z; each cell from origin + index * resolution",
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

pub(crate) fn run(args: &WorkspaceArgs) -> Result<(), CliError> {
    let mut outputs = Outputs::check(args.out.as_deref(), args.json.as_deref())?;
    let at = match args.at.as_ref().map(|v| v.0.as_slice()) {
        None => None,
        Some([x, y, z]) => Some([*x, *y, *z]),
        Some(other) => {
            return Err(CliError::Usage(format!(
                "--at takes x,y,z; got {} numbers",
                other.len()
            )));
        }
    };
    if let Some(p) = &args.npy {
        outputs.also(p)?;
    }
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let mut failure = arm::failure(chain, &args.arm, args.failed_joint)?;
    if let Some(t) = args.torque_bound {
        failure = failure.with_torque_bound(t)?;
    }
    let planar = chain.is_planar();
    let opts = WorkspaceOptions {
        bounds: args
            .bounds
            .as_ref()
            .map(|v| bounds(&v.0, planar))
            .transpose()?,
        ..options(&args.volume)
    };
    let progress = Progress::new(args.quiet);
    let start = Instant::now();
    let w = workspace(&failure, &opts, &|d, t| progress.set("volume", d, t))?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    if let Some(p) = &args.npy {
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
        unit: if planar { "m^2" } else { "m^3" },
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
    finish(outputs, args.json.as_deref(), &out, || summary(&out, &w))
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
