//! The post-failure workspace of a serial arm as a volume: after joint `K` fails and swings
//! freely, which cells of a voxel grid over the arm's reach hold the tip of a *stable* rest,
//! which only of unstable ones, and which of none, against the healthy arm's workspace on the
//! same grid. The paper (English & Maciejewski, "Robotic Workspaces after a Free-Swinging
//! Failure") answers this slice by slice; here it is asked of the whole workspace.
//!
//! # Method
//!
//! 1. **Sample the rest set directly.** The actuated joints are drawn from a shifted Halton
//!    sequence over their limits (a full turn for a revolute joint without limits). For each
//!    draw, the failed joint's free rests are every root of `tau_K` over its range: for a
//!    revolute joint without a spring `tau_K = c0 + c1 cos q_K + c2 sin q_K` exactly (turning
//!    it turns what lies beyond about a fixed axis), so three torques give both roots in closed
//!    form, the torque on each stop, and one forward kinematics every rest's tip (the tip turned
//!    about the joint's axis); otherwise a scan of 64 values with each sign change bisected. A root counts
//!    strictly between the joint's stops; a stop rest counts where gravity pushes the joint
//!    into the stop (the rest model of `docs/limits.md`). Free rests are labelled by their
//!    stability (eq. 24; a neutral rest, with no restoring torque, is labelled neutral, not
//!    stable: an axis along gravity makes every rest of a joint neutral); stop rests
//!    are stable. Each rest's tip labels its cell; a better label replaces a worse one.
//!    For a partial failure (the joint still holds `|tau_K| <= T`) a rest is any value in the
//!    torque band: the roots, and the values of a 16-point scan of the range inside the band;
//!    inside the band the remaining torque holds the joint against a push, so those rests count
//!    as stable.
//! 2. **Refine.** A cell next to a better-labelled one gets a targeted solve from that cell's
//!    witness rest: minimum-norm Newton on `tip = centre, tau_K = 0` (the failed joint held on
//!    its stop for a stop rest), actuated joints clamped into their limits, the result
//!    labelled as a sampled rest is. Passes repeat while they label cells.
//! 3. **Rounds** of both repeat until the stable measure and the reachable measure each change by
//!    less than the tolerance (0.5 % by default) between rounds; every round is reported.
//!
//! The healthy arm's workspace is filled the same way, with every joint sampled and solves on the
//! tip alone. Planar arms give areas on a one-layer grid in their plane.
//!
//! Deterministic for a seed: samples are drawn in fixed chunks and merged in order, so the
//! threads (rayon) change nothing. The chunks also cut one workspace's work into parts for
//! separate processes ([`workspace_part`], [`merge_workspace`]: the same workspace exactly), and a
//! report cuts by joint ([`report_part`], [`merge`]).

mod braked;
mod error;
mod fill;
#[cfg(feature = "serde")]
mod forms;
mod grid;
mod halton;
mod label;
mod locked;
mod report;
mod rests;
mod shard;
mod subject;

pub use braked::{BrakedSweep, LOCKABLE_SAMPLES, Lockable, braked_workspace, lockable_values};
pub use error::{PartsError, WorkspaceError};
pub use fill::{Record, Round};
pub use freeswing_model::MAX_LOCK_VALUES;
pub use grid::{Bounds, MAX_CELLS, VoxelGrid};
pub use label::Label;
pub use locked::{LockSweep, lock_tolerant_workspace, locked_workspace};
pub use report::{
    BrakedSummary, Fill, HealthySummary, JointSummary, LockedSummary, Measure, ModeLine, Report,
    ReportLine, ReportModes, ReportPart, Retention, merge, report, report_part, report_part_with,
};
pub use shard::{
    MAX_SHARDS, PartField, PartIdentity, Shard, WorkspacePart, merge_workspace, workspace_part,
};

pub use subject::{GridSummary, Subject, Unit};

use fill::{FillPlan, Filled, boundary_error, fill};
use freeswing_model::{Chain, Failure, FailureMode};
use rests::{Healthy, Rests, ranges};

/// The most samples per round a run accepts.
pub const MAX_SAMPLES_PER_ROUND: usize = 100_000_000;
/// The most rounds a run accepts.
pub const MAX_ROUNDS: usize = 1_000;

/// How to compute a workspace. In documents (feature `serde`) `samples_per_round` is written
/// `samples` and `max_rounds` `rounds`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WorkspaceOptions {
    /// The cell edge in metres; `None`: the reach over 40 (over 100 for a planar arm).
    pub resolution: Option<f64>,
    /// The box to cover; `None`: the cube of half-width the reach about the base, padded.
    pub bounds: Option<Bounds>,
    /// Samples per round; `None`: 4 per cell of the ball (disc) inscribed in the box (where the
    /// reach lies), at least 20,000.
    #[cfg_attr(feature = "serde", serde(rename = "samples"))]
    pub samples_per_round: Option<usize>,
    /// The most rounds.
    #[cfg_attr(feature = "serde", serde(rename = "rounds"))]
    pub max_rounds: usize,
    /// Rounds stop when both measures change by less than this share.
    pub tolerance: f64,
    /// Seed of the sample sequence's shift.
    pub seed: u64,
    /// Whether to run the targeted solves (off: samples only).
    pub refine: bool,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        WorkspaceOptions {
            resolution: None,
            bounds: None,
            samples_per_round: None,
            max_rounds: 12,
            tolerance: 0.005,
            seed: 1,
            refine: true,
        }
    }
}

/// A labelled grid with its measures.
#[derive(Clone, Debug, PartialEq)]
pub struct LabelGrid {
    /// The grid.
    pub grid: VoxelGrid,
    /// One byte per cell ([`Label`] as `u8`), x fastest, then y, then z: the best rest whose
    /// tip lies anywhere in the cell.
    pub labels: Vec<u8>,
    /// The same for each cell's centre: the cell's own label where every face neighbour is as
    /// good, else that of a targeted solve at the centre (what the measures count).
    pub centres: Vec<u8>,
    /// Per round, the work and the measures after it.
    pub rounds: Vec<Round>,
    /// Whether the last round changed both measures by less than the tolerance.
    pub converged: bool,
}

impl LabelGrid {
    fn of(grid: VoxelGrid, filled: Filled) -> LabelGrid {
        LabelGrid {
            grid,
            labels: filled.labels,
            centres: filled.centres,
            rounds: filled.rounds,
            converged: filled.converged,
        }
    }
    /// The label of a cell.
    pub fn label(&self, cell: usize) -> Label {
        Label::from_byte(self.labels.get(cell).copied().unwrap_or(0))
    }
    /// How many cells carry `label`.
    pub fn count(&self, label: Label) -> usize {
        self.labels.iter().filter(|&&b| b == label as u8).count()
    }
    /// The measure (m^3, or m^2 for a planar grid) of the cells carrying `label`.
    pub fn measure(&self, label: Label) -> f64 {
        self.count(label) as f64 * self.grid.cell_measure()
    }
    /// The measure of the cells carrying `at_least` or better: every cell some rest's tip lies
    /// in, so the boundary cells, which the set covers only in part, count whole.
    pub fn covered(&self, at_least: Label) -> f64 {
        self.labels.iter().filter(|&&b| b >= at_least as u8).count() as f64
            * self.grid.cell_measure()
    }
    /// The estimated measure of the set labelled `at_least` or better: the measure of the cells
    /// whose centre it holds ([`LabelGrid::centres`]), as a map of cell centres counts. Give it
    /// with [`LabelGrid::error`].
    pub fn estimate(&self, at_least: Label) -> f64 {
        self.centres
            .iter()
            .filter(|&&b| b >= at_least as u8)
            .count() as f64
            * self.grid.cell_measure()
    }
    /// The error estimate of [`LabelGrid::estimate`]: half the measure of the boundary cells
    /// (those of `at_least` or better sharing a face with a worse one), the most by which
    /// counting centres can err where the boundary crosses each such cell once.
    pub fn error(&self, at_least: Label) -> f64 {
        boundary_error(&self.grid, &self.labels, at_least)
    }
}

/// The post-failure workspace and the healthy one on the same grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Workspace {
    /// What it was computed for.
    pub subject: Subject,
    /// The failed joint, numbered from 1.
    pub failed_joint: usize,
    /// The failure's torque bound (0 for a free-swinging joint).
    pub torque_bound: f64,
    /// How the joint failed (docs/failure-modes.md); for a locked joint `failed` labels
    /// [`Label::Stable`] what the locked arm reaches (a lock holds its joint).
    pub failure: FailureMode,
    /// Post-failure labels: stable, only unstable, unreachable.
    pub failed: LabelGrid,
    /// The healthy arm's (all joints actuated, within limits): [`Label::Stable`] for reached.
    pub healthy: LabelGrid,
}

impl Workspace {
    /// What the failure leaves of the healthy workspace ([`Retention`]).
    pub fn retention(&self) -> Retention {
        Retention::of(&self.failed, &self.healthy)
    }
    /// The stably reachable share of the healthy workspace, of the estimates (0 when the healthy
    /// one is empty): [`Retention::retained`].
    pub fn retained(&self) -> f64 {
        self.retention().retained
    }
    /// The workspace as its document states it ([`WorkspaceSummary`]).
    pub fn summary(&self) -> WorkspaceSummary {
        WorkspaceSummary {
            subject: self.subject.clone(),
            failed_joint: self.failed_joint,
            torque_bound: self.torque_bound,
            failure: FailureDoc::of(self.failure),
            healthy: Measure::of(&self.healthy, Label::Stable),
            retention: self.retention(),
            failed_fill: FillSummary::of(&self.failed),
            healthy_fill: FillSummary::of(&self.healthy),
        }
    }
}

/// A [`FailureMode`] as documents state it: `{"mode": "free"}`, `{"mode": "locked", "angle": A}`
/// (the value a joint is locked at, radians or metres), `{"mode": "locked", "values": N}` (a
/// joint that locks at a value nobody chooses, `N` values swept over its limits) or
/// `{"mode": "braked", "values": N}` (a braked joint, its lockable values sought in `N` bins).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FailureDoc {
    /// `"free"`, `"locked"` or `"braked"`.
    pub mode: String,
    /// The lock value of `locked=A`.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub angle: Option<f64>,
    /// The lock values swept for `locked` at any value, or the bins of `braked`.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub values: Option<usize>,
}

impl Default for FailureDoc {
    fn default() -> Self {
        FailureDoc::of(FailureMode::Free)
    }
}

impl FailureDoc {
    /// The document of `mode`.
    pub fn of(mode: FailureMode) -> FailureDoc {
        let (angle, values) = match mode {
            FailureMode::Free => (None, None),
            FailureMode::LockedAt(a) => (Some(a), None),
            FailureMode::Locked { values } | FailureMode::Braked { values } => (None, Some(values)),
        };
        FailureDoc {
            mode: mode.name().to_string(),
            angle,
            values,
        }
    }
}

/// A label grid's fill as a document states it: whether it converged, its rounds, and the
/// labels in cell order as `[label, run]` pairs.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FillSummary {
    /// Whether the last round changed both measures by less than the tolerance.
    pub converged: bool,
    /// The rounds.
    pub rounds: Vec<Round>,
    /// The label grid ([`LabelGrid::labels`]) run-length encoded: `[label, run]` pairs.
    pub labels_rle: Vec<[u64; 2]>,
}

impl FillSummary {
    /// The fill of `grid`.
    pub fn of(grid: &LabelGrid) -> FillSummary {
        let mut runs: Vec<[u64; 2]> = Vec::new();
        for &b in &grid.labels {
            match runs.last_mut() {
                Some(last) if last[0] == u64::from(b) => last[1] += 1,
                _ => runs.push([u64::from(b), 1]),
            }
        }
        FillSummary {
            converged: grid.converged,
            rounds: grid.rounds.clone(),
            labels_rle: runs,
        }
    }
}

/// A workspace's numbers: what it was computed for, the healthy arm's measure, what the failure
/// leaves of it, and both fills. With the `serde` feature it is the `workspace` document
/// (docs/json.md).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WorkspaceSummary {
    /// What it was computed for.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub subject: Subject,
    /// The failed joint, numbered from 1.
    pub failed_joint: usize,
    /// The failure's torque bound (0 for a free-swinging joint).
    pub torque_bound: f64,
    /// How the joint failed (free when a document has no such field).
    #[cfg_attr(feature = "serde", serde(default))]
    pub failure: FailureDoc,
    /// The healthy arm's workspace.
    pub healthy: Measure,
    /// What the failure leaves of it.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub retention: Retention,
    /// How the post-failure grid was filled.
    pub failed_fill: FillSummary,
    /// How the healthy grid was filled.
    pub healthy_fill: FillSummary,
}

/// The grid `opts` describe for `chain`.
pub fn grid_for(chain: &Chain, opts: &WorkspaceOptions) -> Result<VoxelGrid, WorkspaceError> {
    let planar = chain.is_planar();
    let reach = chain.reach().ok_or(WorkspaceError::Option {
        field: "arm",
        problem: "it has a prismatic joint without limits: no reach to cover".into(),
    })?;
    let step = opts
        .resolution
        .unwrap_or(reach.max(1e-6) / if planar { 100.0 } else { 40.0 });
    match opts.bounds {
        Some(b) => VoxelGrid::new(b, step, planar),
        None => VoxelGrid::around(reach, step, planar),
    }
}

pub(crate) fn plan(opts: &WorkspaceOptions, grid: &VoxelGrid) -> Result<FillPlan, WorkspaceError> {
    // Four per cell of the ball (disc) the box holds: the reach's share of the box.
    let share = if grid.is_planar() {
        std::f64::consts::FRAC_PI_4
    } else {
        std::f64::consts::PI / 6.0
    };
    let samples = opts
        .samples_per_round
        .unwrap_or_else(|| ((4.0 * share * grid.len() as f64) as usize).max(20_000));
    if samples == 0 || samples > MAX_SAMPLES_PER_ROUND {
        return Err(WorkspaceError::Option {
            field: "samples",
            problem: format!("{samples} per round: between 1 and {MAX_SAMPLES_PER_ROUND}"),
        });
    }
    if opts.max_rounds == 0 || opts.max_rounds > MAX_ROUNDS {
        return Err(WorkspaceError::Option {
            field: "rounds",
            problem: format!("{}: between 1 and {MAX_ROUNDS}", opts.max_rounds),
        });
    }
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0 && opts.tolerance < 1.0) {
        return Err(WorkspaceError::Option {
            field: "tolerance",
            problem: format!("{}: a share between 0 and 1", opts.tolerance),
        });
    }
    Ok(FillPlan {
        samples_per_round: samples,
        max_rounds: opts.max_rounds,
        tolerance: opts.tolerance,
        seed: opts.seed,
        refine: opts.refine,
    })
}

/// The post-failure workspace of `failure` and the healthy arm's on the grid of `opts`, in the
/// failure's mode ([`Failure::mode`], docs/failure-modes.md): free-swinging, the rests'
/// labels ([`failed_workspace`]); locked at a value, [`locked_workspace`]'s; locked at a value
/// nobody chooses, [`lock_tolerant_workspace`]'s cells reached at every value; braked,
/// [`braked_workspace`]'s. A locked or braked grid labels [`Label::Stable`] what the arm reaches
/// (a lock holds its joint). The healthy grid is the same in every mode.
/// `progress(done, total)` counts rounds of both fills.
///
/// ```
/// use freeswing_model::{Failure, FailureMode, LoadOptions, load};
/// use freeswing_workspace::{Label, WorkspaceOptions, workspace};
///
/// let arm = load("paper-planar", &LoadOptions::default()).unwrap().chain;
/// let failure = Failure::from_number(&arm, 2).unwrap();
/// let opts = WorkspaceOptions { resolution: Some(0.1), ..Default::default() };
/// let w = workspace(&failure, &opts, &|_, _| {}).unwrap();
/// assert!(w.failed.estimate(Label::Stable) > 0.0);
/// assert!(w.retained() < 1.0);
/// // Locked straight, the elbow leaves links of 1 and 2: the annulus between 1 and 3, 8 pi.
/// let straight = failure.with_mode(FailureMode::LockedAt(0.0)).unwrap();
/// let w = workspace(&straight, &opts, &|_, _| {}).unwrap();
/// let area = w.failed.estimate(Label::Stable);
/// assert!((area - 8.0 * std::f64::consts::PI).abs() < 0.02 * area);
/// ```
pub fn workspace(
    failure: &Failure<'_>,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Workspace, WorkspaceError> {
    let rounds = opts.max_rounds;
    let first = &|d, n: usize| progress(d * rounds / n.max(1), 2 * rounds);
    let failed = match failure.mode() {
        FailureMode::Free => failed_workspace(failure, opts, first)?,
        FailureMode::LockedAt(a) => locked_workspace(failure, a, opts, first)?,
        FailureMode::Locked { values } => {
            lock_tolerant_workspace(failure, values, opts, first)?.tolerant
        }
        FailureMode::Braked { values } => braked_workspace(failure, values, opts, first)?.reached,
    };
    let healthy = healthy_workspace(failure, opts, &|d, _| progress(rounds + d, 2 * rounds))?;
    Ok(Workspace {
        subject: Subject::of(failure.chain(), failure.limit_policy(), opts)?,
        failed_joint: failure.joint().get() + 1,
        torque_bound: failure.torque_bound(),
        failure: failure.mode(),
        failed,
        healthy,
    })
}

/// What every fill of `failure` on the grid of `opts` starts from: the grid, the plan, and the
/// two sources (the failure's rests, the healthy arm's configurations).
pub(crate) struct Setup<'f, 'c> {
    pub(crate) grid: VoxelGrid,
    pub(crate) plan: FillPlan,
    pub(crate) rests: Rests<'f, 'c>,
    pub(crate) healthy: Healthy<'f, 'c>,
}

impl<'f, 'c> Setup<'f, 'c> {
    /// The setup of `failure` and `opts`, checked.
    pub(crate) fn new(
        failure: &'f Failure<'c>,
        opts: &WorkspaceOptions,
    ) -> Result<Setup<'f, 'c>, WorkspaceError> {
        let grid = grid_for(failure.chain(), opts)?;
        let plan = plan(opts, &grid)?;
        let ranges =
            ranges(failure).map_err(|j| WorkspaceError::UnboundedJoint { joint: j + 1 })?;
        Ok(Setup {
            grid,
            plan,
            rests: Rests {
                failure,
                ranges: ranges.clone(),
            },
            healthy: Healthy { failure, ranges },
        })
    }
}

/// The post-failure labels alone of a free-swinging failure ([`workspace`]'s `failed`).
/// `progress(round, rounds)`. Refused for another mode ([`workspace`] computes every mode).
pub fn failed_workspace(
    failure: &Failure<'_>,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<LabelGrid, WorkspaceError> {
    failure.require_free("failed_workspace")?;
    let s = Setup::new(failure, opts)?;
    let filled = fill(&s.rests, &s.grid, &s.plan, progress)?;
    Ok(LabelGrid::of(s.grid, filled))
}

/// The healthy arm's workspace on the same grid ([`workspace`]'s `healthy`): every joint
/// actuated within the limits `failure` keeps in force ([`Label::Stable`] for a reached cell).
/// `progress(round, rounds)`.
pub fn healthy_workspace(
    failure: &Failure<'_>,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<LabelGrid, WorkspaceError> {
    let s = Setup::new(failure, opts)?;
    let filled = fill(&s.healthy, &s.grid, &s.plan, progress)?;
    Ok(LabelGrid::of(s.grid, filled))
}
