//! Command-line arguments.

use clap::{Args, Parser, Subcommand};

/// What a robot arm can still reach, and how, after one joint loses its actuator torque and
/// swings freely under gravity (English & Maciejewski, "Robotic Workspaces after a Free-Swinging
/// Failure").
///
/// ARM is a path to an arm file (TOML, docs/arm-format.md, or URDF) or the name of an embedded arm:
/// paper-planar, paper-planar-offset, paper-planar-spring, paper-planar-ends, paper-spatial.
#[derive(Debug, Parser)]
#[command(name = "freeswing", version, about, long_about)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Show an arm: its joint table, masses, total mass, reach and gravity.
    Info(InfoArgs),
    /// Gravity torques at a configuration, their gradient, and for a failed joint the Hessian of
    /// its torque, the stability, and the boundary specifier with its gradient.
    Torque(TorqueArgs),
    /// Every zero-torque configuration reaching a point, with its stability.
    Solve(SolveArgs),
    /// The map of solution counts over a grid (the paper's Figures 2 and 3).
    Map(MapArgs),
    /// Draw arm poses (the paper's Figure 4).
    Draw(DrawArgs),
    /// Trace the post-failure workspace boundary by continuation (the paper's Figures 5-9).
    Trace(TraceArgs),
    /// The regions between the traced curves, labelled with their solution counts (Figure 9).
    Regions(RegionsArgs),
    /// The post-failure workspace as a volume: which voxels a stable rest reaches, which only
    /// unstable rests, which none, against the healthy arm's workspace.
    Workspace(WorkspaceArgs),
    /// The failure-tolerance report: for every joint in turn, the stable post-failure volume, its
    /// share of the healthy volume, the volume reachable only unstably, and the worst joint.
    /// The command to run first on an arm of your own.
    Report(ReportArgs),
    /// Merge the part files of `report --shard I/N` or `workspace --shard I/N` into the result
    /// the unsharded run writes.
    Merge(MergeArgs),
    /// A task study: which of your targets the arm still reaches after each joint fails (with a
    /// stable rest, only unstably, or not), with witnesses, and with failure rates how likely
    /// each target is still reachable at the end of a mission (docs/tasks.md).
    Task(TaskArgs),
}

#[derive(Debug, Args)]
pub(crate) struct TaskArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// The targets: one point a line, comma-separated (x,y for a planar arm, x,y,z otherwise, in
    /// metres; blank lines and lines starting with # are skipped), or the vertices of a mesh or
    /// point cloud, by the extension: .stl, .obj, .ply.
    #[arg(long, value_name = "FILE")]
    pub(crate) targets: std::path::PathBuf,
    /// Keep one target per cube of this edge (metres), the first in the file.
    #[arg(long, value_name = "D")]
    pub(crate) spacing: Option<f64>,
    /// Keep at most N targets, evenly spread over the file's order.
    #[arg(long, value_name = "N")]
    pub(crate) max_targets: Option<usize>,
    /// The joints whose failure is studied, comma-separated, from 1 [default: every joint].
    #[arg(long, value_name = "J1,J2,...", value_delimiter = ',')]
    pub(crate) joints: Option<Vec<usize>>,
    /// The probability that each joint fails over the mission, one per joint of the arm,
    /// comma-separated, summing to at most 1 (at most one joint fails).
    #[arg(long, value_name = "P1,P2,...", value_parser = parse_values)]
    pub(crate) rates: Option<Values>,
    /// Candidate base poses, one a line: x,y,z,yaw[,roll,pitch] (metres, radians; the base frame
    /// turned by Rz(yaw) Ry(pitch) Rx(roll) and moved to x,y,z in the world the targets are in).
    /// Each is studied and they are ranked by the expected share of targets reachable (with
    /// --rates), then by the share the worst joint keeps.
    #[arg(long, value_name = "FILE")]
    pub(crate) base_poses: Option<std::path::PathBuf>,
    /// Random starts of the numeric solver per target and joint (arms neither the polynomial
    /// method nor homotopy takes); they stop at the first stable rest.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub(crate) starts: usize,
    /// Seed of the numeric solver's starts (each target adds its index).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub(crate) seed: u64,
    /// Write the study as JSON (docs/json.md) to FILE; on stdout without FILE or with "-".
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}

/// The arm to work on.
#[derive(Debug, Args)]
pub(crate) struct ArmArg {
    /// Arm file (TOML or URDF) or embedded arm name.
    #[arg(value_name = "ARM")]
    pub(crate) arm: String,
    /// URDF arms: the link at the chain's tip (default: the single leaf link).
    #[arg(long, value_name = "LINK")]
    pub(crate) tip: Option<String>,
    /// URDF arms: the value of a movable joint off the chain (a finger, a gripper), lumped rigidly
    /// at that value; repeatable. Default 0, clamped into the joint's limits.
    #[arg(long = "branch-q", value_name = "NAME=VALUE", value_parser = parse_branch)]
    pub(crate) branch_q: Vec<Branch>,
    /// URDF arms: accept a mimic joint off the chain that follows a joint on the chain (a PR2
    /// gripper's), frozen at its value with its master at 0. Refused by default: frozen, its
    /// links do not follow their master.
    #[arg(long)]
    pub(crate) freeze_mimic: bool,
    /// Physical gravity in the base frame, x,y,z in m/s^2 (default: the arm file's; [0,0,-9.81]
    /// for URDF arms).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_values)]
    pub(crate) gravity: Option<Values>,
    /// The paper's model: ignore joint limits and the failed joint's hard stops. By default
    /// actuated joints stay within their limits and the failed joint rests on a stop where gravity
    /// pushes it into one.
    #[arg(long)]
    pub(crate) ignore_limits: bool,
    /// Keep the exact model where a base joint's axis is a hair off gravity: by default, when
    /// its gravity torque is below 1e-4 of the arm's torque scale everywhere (far below any
    /// friction), gravity is turned onto its axis (by that hair) and the joint is neutral.
    #[arg(long)]
    pub(crate) exact_torque: bool,
}

/// A `NAME=VALUE` pair.
#[derive(Debug, Clone)]
pub(crate) struct Branch(pub(crate) String, pub(crate) f64);

fn parse_branch(s: &str) -> Result<Branch, String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("{s:?} is not NAME=VALUE"))?;
    let v = parse_values(value)?;
    match v.0.as_slice() {
        [x] => Ok(Branch(name.trim().to_string(), *x)),
        _ => Err(format!("{s:?}: give one value")),
    }
}

#[derive(Debug, Args)]
pub(crate) struct InfoArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// Print JSON (docs/json.md) on stdout instead of the table, or write it to FILE.
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
}

#[derive(Debug, Args)]
pub(crate) struct TorqueArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// Joint values, base first, comma-separated: radians (or "pi/2", "90deg") for revolute
    /// joints, metres for prismatic ones.
    #[arg(long = "q", value_name = "V1,V2,...", allow_hyphen_values = true, value_parser = parse_values)]
    pub(crate) q: Values,
    /// The free-swinging joint, numbered from 1 at the base.
    #[arg(long, value_name = "K")]
    pub(crate) failed_joint: Option<usize>,
    /// Print JSON (docs/json.md) on stdout instead of the table, or write it to FILE.
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
}

/// A comma-separated list of numbers.
#[derive(Debug, Clone)]
pub(crate) struct Values(pub(crate) Vec<f64>);

pub(crate) fn parse_values(s: &str) -> Result<Values, String> {
    s.split(',')
        .map(|t| {
            let t = t.trim();
            t.parse::<f64>()
                .ok()
                .or_else(|| freeswing::model::parse_angle(t))
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{t:?} is not a finite number or angle (like 0.5, -1e-3, \"pi/2\", \"90deg\")"))
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Values)
}

/// A failure mode a report covers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ReportMode {
    /// The joint swings freely.
    Free,
    /// It locks at a value nobody chooses.
    Locked,
    /// It carries a brake.
    Braked,
}

/// How the failed joint fails (`--failure`, `--lock-values`).
#[derive(Debug, Args)]
pub(crate) struct ModeArgs {
    /// How the joint fails (docs/failure-modes.md): free (it swings freely), locked=A (held at
    /// A: radians or metres, or an angle such as pi/2 or 30deg), locked (at a value nobody
    /// chooses: what the arm reaches at every lock value over the joint's limits) or braked
    /// (released to swing and braked again where gravity brings it to rest).
    #[arg(
        long,
        value_name = "MODE",
        default_value = "free",
        allow_hyphen_values = true
    )]
    pub(crate) failure: freeswing::FailureMode,
    /// Lock values swept with --failure locked (evenly over the limits, ends included), or bins
    /// of the joint's range searched for lockable values with --failure braked [default: 36].
    #[arg(long, value_name = "N")]
    pub(crate) lock_values: Option<usize>,
}

#[derive(Debug, Args)]
pub(crate) struct SolveArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// The free-swinging joint, numbered from 1 at the base.
    #[arg(long, value_name = "K")]
    pub(crate) failed_joint: usize,
    #[command(flatten)]
    pub(crate) mode: ModeArgs,
    /// The tip point: x,y for planar arms, x,y,z for spatial ones, in metres.
    #[arg(long, value_name = "X,Y[,Z]", allow_hyphen_values = true, value_parser = parse_values, required_unless_present = "points", conflicts_with = "points")]
    pub(crate) at: Option<Values>,
    /// Solve many points in one run, in parallel: FILE holds one point a line, comma-separated
    /// like --at (blank lines and lines starting with # are skipped); the JSON holds "results",
    /// one document per point in input order.
    #[arg(long, value_name = "FILE")]
    pub(crate) points: Option<std::path::PathBuf>,
    /// Random starts of the numeric solver (used for arms neither the polynomial method nor
    /// homotopy continuation can take).
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub(crate) starts: usize,
    /// Seed of the numeric solver's starts and of the homotopy's generic instance.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub(crate) seed: u64,
    /// Use the numeric solver even where the polynomial method or homotopy continuation applies.
    #[arg(long, conflicts_with = "intervals")]
    pub(crate) numeric: bool,
    /// Where homotopy would run, try the interval search first ("method": "intervals": every
    /// real rest proved, no generic solve, so one point takes milliseconds instead of
    /// about a second); homotopy answers a point the search cannot decide. For a few points; a
    /// large --points file is faster by homotopy, whose generic solve the points share.
    #[arg(long)]
    pub(crate) intervals: bool,
    /// Print JSON (docs/json.md) on stdout instead of the table, or write it to FILE.
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
    /// No progress bar (batch mode).
    #[arg(long)]
    pub(crate) quiet: bool,
}

/// Which counts a map picture shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum CountKind {
    /// Stable solutions (the post-failure workspace, as in the paper's figures).
    Stable,
    /// All zero-torque solutions, stable or not.
    All,
}

#[derive(Debug, Args)]
pub(crate) struct MapArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// The free-swinging joint, numbered from 1 at the base.
    #[arg(long, value_name = "K")]
    pub(crate) failed_joint: usize,
    #[command(flatten)]
    pub(crate) mode: ModeArgs,
    /// Cells per side.
    #[arg(long, value_name = "N", default_value_t = 160)]
    pub(crate) grid: usize,
    /// The mapped rectangle, xmin,xmax,ymin,ymax in metres (default: the square holding the reach).
    #[arg(long, value_name = "XMIN,XMAX,YMIN,YMAX", allow_hyphen_values = true, value_parser = parse_values)]
    pub(crate) extent: Option<Values>,
    /// Write the map as a picture (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<std::path::PathBuf>,
    /// Which counts the picture shows.
    #[arg(long, value_enum, default_value_t = CountKind::Stable)]
    pub(crate) counts: CountKind,
    /// Count with the numeric solver even where the polynomial method applies (it is used
    /// anyway for a planar three-joint arm the polynomial method cannot take). Much slower.
    #[arg(long)]
    pub(crate) numeric: bool,
    /// Random starts of the numeric solver per cell, per torque level and per stop.
    #[arg(long, value_name = "N", default_value_t = freeswing::MAP_STARTS)]
    pub(crate) starts: usize,
    /// Seed of the numeric solver's starts (each cell adds its index).
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub(crate) seed: u64,
    /// Write the counts as JSON (docs/json.md) to FILE; on stdout without FILE or with "-".
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}

#[derive(Debug, Args)]
pub(crate) struct WorkspaceArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// The free-swinging joint, numbered from 1 at the base.
    #[arg(long, value_name = "K")]
    pub(crate) failed_joint: usize,
    #[command(flatten)]
    pub(crate) volume: VolumeArgs,
    /// Compute part I of N of the work (the chunks c of each round's samples with c mod N =
    /// I - 1, every round up to --rounds) and write it with --json FILE, for `freeswing merge`.
    #[arg(long, value_name = "I/N")]
    pub(crate) shard: Option<String>,
    /// Partial failure: the joint still holds |tau| <= T (N m or N); a rest is any value in
    /// that band, held (stable) inside it.
    #[arg(long, value_name = "T")]
    pub(crate) torque_bound: Option<f64>,
    #[command(flatten)]
    pub(crate) mode: ModeArgs,
    /// The box to cover, xmin,xmax,ymin,ymax[,zmin,zmax] in metres (default: the cube around the
    /// base holding the reach).
    #[arg(long, value_name = "XMIN,XMAX,YMIN,YMAX[,ZMIN,ZMAX]", allow_hyphen_values = true, value_parser = parse_values)]
    pub(crate) bounds: Option<Values>,
    /// Write the result as JSON (docs/json.md) to FILE; on stdout without FILE or with "-".
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
    /// Write a picture (.svg or .png): sections through --at and a top view of column heights,
    /// the failed arm beside the healthy one (for a planar arm, the two areas).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<std::path::PathBuf>,
    /// The point the picture's sections pass through, x,y,z in metres (default: the centroid of
    /// the stably reachable cells).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_values)]
    pub(crate) at: Option<Values>,
    /// Write the post-failure label grid as a NumPy .npy array (uint8, shape (nz, ny, nx), or
    /// (ny, nx) for a planar arm; 0 unreachable, 1 only unstable, 2 at best neutral, 3 stable).
    #[arg(long, value_name = "FILE")]
    pub(crate) npy: Option<std::path::PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}

/// The grid and sampling options `workspace` and `report` share.
#[derive(Debug, Args)]
pub(crate) struct VolumeArgs {
    /// The voxel edge in metres (default: the reach over 40; over 100 for a planar arm).
    #[arg(long, value_name = "M")]
    pub(crate) resolution: Option<f64>,
    /// Samples per round (default: 4 per voxel of the ball the box holds, at least 20,000).
    #[arg(long, value_name = "N")]
    pub(crate) samples: Option<usize>,
    /// The most rounds of samples and targeted solves.
    #[arg(long, value_name = "N", default_value_t = 12)]
    pub(crate) rounds: usize,
    /// Seed of the sample sequence.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub(crate) seed: u64,
}

#[derive(Debug, Args)]
pub(crate) struct ReportArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    #[command(flatten)]
    pub(crate) volume: VolumeArgs,
    /// The failure modes reported for each joint, comma-separated (docs/failure-modes.md): free
    /// (always reported), locked (at a value nobody chooses: the failure-tolerant volume, the
    /// worst and the median lock value), braked.
    #[arg(
        long,
        value_name = "MODES",
        value_enum,
        value_delimiter = ',',
        default_value = "free"
    )]
    pub(crate) failure: Vec<ReportMode>,
    /// Lock values swept per joint for locked, bins searched for lockable values for braked
    /// [default: 36].
    #[arg(long, value_name = "N")]
    pub(crate) lock_values: Option<usize>,
    /// Compute part I of N (joints j with (j - 1) mod N = I - 1; the healthy arm in part 1) and
    /// write it with --json FILE, for `freeswing merge`.
    #[arg(long, value_name = "I/N")]
    pub(crate) shard: Option<String>,
    /// Write the report (or, with --shard, the part) as JSON (docs/json.md) to FILE; on stdout
    /// without FILE or with "-".
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
    /// Write report.md, report.json, bars.svg (the retained shares) and joint-J.png (each
    /// joint's sections beside the healthy arm's) into the folder DIR (created if missing).
    #[arg(long, value_name = "DIR")]
    pub(crate) out: Option<std::path::PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}

#[derive(Debug, Args)]
pub(crate) struct MergeArgs {
    /// The part files `report --shard I/N --json FILE` or `workspace --shard I/N --json FILE`
    /// wrote, every part of one N once.
    #[arg(value_name = "PARTS", required = true)]
    pub(crate) parts: Vec<std::path::PathBuf>,
    /// Write the merged result as JSON to FILE; on stdout without FILE or with "-".
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
    /// Report parts: write report.md, report.json and bars.svg into the folder DIR (the parts
    /// keep no grids: the per-joint pictures come from an unsharded `report --out`). Workspace
    /// parts: write the picture `workspace --out FILE` writes (.svg or .png).
    #[arg(long, value_name = "DIR|FILE")]
    pub(crate) out: Option<std::path::PathBuf>,
    /// Workspace parts: write the label grid as `workspace --npy FILE` does.
    #[arg(long, value_name = "FILE")]
    pub(crate) npy: Option<std::path::PathBuf>,
    /// Workspace parts: the point the picture's sections pass through, x,y,z in metres.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_values)]
    pub(crate) at: Option<Values>,
    /// Workspace parts: load the arm from ARM instead of the file or name the parts recorded
    /// (its other options come from the parts; it must be the same arm, by fingerprint). The
    /// merge loads the arm to run the targeted solves.
    #[arg(long, value_name = "ARM")]
    pub(crate) arm: Option<String>,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}

/// The view of `draw`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum ViewArg {
    /// From above: x to the right, y up.
    Top,
    /// From the front: x to the right, z up.
    Front,
    /// From the side: y to the right, z up.
    Side,
}

#[derive(Debug, Args)]
pub(crate) struct DrawArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// A pose to draw, joint values comma-separated; repeat for several poses.
    #[arg(long = "q", value_name = "V1,V2,...", allow_hyphen_values = true, value_parser = parse_values, required = true)]
    pub(crate) q: Vec<Values>,
    /// Mark this joint as the failed one.
    #[arg(long, value_name = "K")]
    pub(crate) failed_joint: Option<usize>,
    /// Mark a target point: x,y (planar arms) or x,y,z.
    #[arg(long, value_name = "X,Y[,Z]", allow_hyphen_values = true, value_parser = parse_values)]
    pub(crate) at: Option<Values>,
    /// The view: top (x-y), front (x-z) or side (y-z); by default top for a planar arm, front for
    /// a spatial one.
    #[arg(long, value_enum)]
    pub(crate) view: Option<ViewArg>,
    /// The picture to write (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: std::path::PathBuf,
}

#[derive(Debug, Args)]
pub(crate) struct TraceArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// The free-swinging joint, numbered from 1 at the base.
    #[arg(long, value_name = "K")]
    pub(crate) failed_joint: usize,
    #[command(flatten)]
    pub(crate) mode: ModeArgs,
    /// The slice plane for spatial arms: "z=1" (also x=, y=) or "nx,ny,nz,c" for n . p = c.
    #[arg(long, value_name = "PLANE", allow_hyphen_values = true)]
    pub(crate) plane: Option<String>,
    /// Random starting configurations per kind of curve.
    #[arg(long, value_name = "N", default_value_t = 64)]
    pub(crate) starts: usize,
    /// Starts aimed at the boundary: the extremes of the tip over the rests in the slice in N
    /// in-plane directions (docs/limits.md); 0 for random starts only.
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub(crate) aimed: usize,
    /// Seed of the starting configurations.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub(crate) seed: u64,
    /// Partial failure: the joint still holds |tau| <= T; traces tau = +T and tau = -T.
    #[arg(long, value_name = "T")]
    pub(crate) torque_bound: Option<f64>,
    /// Write the curves as a picture (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<std::path::PathBuf>,
    /// Planar arms: draw the curves over the polynomial method's map of stable counts.
    #[arg(long)]
    pub(crate) over_map: bool,
    /// Write the curves as JSON (docs/json.md) to FILE; on stdout without FILE or with "-".
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}

#[derive(Debug, Args)]
pub(crate) struct RegionsArgs {
    #[command(flatten)]
    pub(crate) arm: ArmArg,
    /// The free-swinging joint, numbered from 1 at the base.
    #[arg(long, value_name = "K")]
    pub(crate) failed_joint: usize,
    #[command(flatten)]
    pub(crate) mode: ModeArgs,
    /// The slice plane for spatial arms: "z=1" (also x=, y=) or "nx,ny,nz,c".
    #[arg(long, value_name = "PLANE", allow_hyphen_values = true)]
    pub(crate) plane: Option<String>,
    /// Random starts of the tracer per kind of curve.
    #[arg(long, value_name = "N", default_value_t = 64)]
    pub(crate) trace_starts: usize,
    /// Starts of the tracer aimed at the boundary, in N in-plane directions (as for trace); 0
    /// for random starts only.
    #[arg(long, value_name = "N", default_value_t = 16)]
    pub(crate) aimed: usize,
    /// Random starts of the numeric solver per sample point.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub(crate) starts: usize,
    /// Seed of both.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub(crate) seed: u64,
    /// Stability-change curves bound regions too (then stable counts are constant per region).
    /// Always so for a redundant arm, whose regions say whether a stable rest reaches them.
    #[arg(long)]
    pub(crate) with_stability: bool,
    /// Merge neighbouring regions with equal counts.
    #[arg(long)]
    pub(crate) merge_equal: bool,
    /// Write the regions as a picture (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub(crate) out: Option<std::path::PathBuf>,
    /// Write the regions as JSON (docs/json.md) to FILE; on stdout without FILE or with "-".
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    pub(crate) json: Option<std::path::PathBuf>,
    /// The most regions to count (each costs two solves); more is refused as a sign of wandering
    /// curves.
    #[arg(long, value_name = "N", default_value_t = 2000)]
    pub(crate) max_regions: usize,
    /// No progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
}
