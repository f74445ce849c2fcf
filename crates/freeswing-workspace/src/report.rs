//! The failure-tolerance report of an arm: for every joint in turn, what its failure leaves of
//! the healthy workspace; and its shards, parts of that work that merge into the same report.

use crate::label::Label;
use crate::shard::{PartIdentity, Shard, check_identity, check_parts};
use crate::{
    LabelGrid, Round, WorkspaceError, WorkspaceOptions, failed_workspace, healthy_workspace,
};
use freeswing_model::{Chain, Failure, LimitPolicy};

/// A measure with its error ([`LabelGrid::estimate`], [`LabelGrid::error`]) and the covered
/// measure and cell count behind it.
#[derive(Clone, Debug, PartialEq)]
pub struct Measure {
    /// The estimate (cells whose centre the set holds).
    pub estimate: f64,
    /// Half the measure of the boundary cells.
    pub error: f64,
    /// Every cell some rest's tip lies in.
    pub covered: f64,
    /// How many of those.
    pub cells: usize,
}

impl Measure {
    /// The measure of the cells of `grid` labelled `at_least` or better.
    pub fn of(grid: &LabelGrid, at_least: Label) -> Measure {
        Measure {
            estimate: grid.estimate(at_least),
            error: grid.error(at_least),
            covered: grid.covered(at_least),
            cells: grid.labels.iter().filter(|&&b| b >= at_least as u8).count(),
        }
    }
}

/// How a grid was filled: the rounds and whether they settled.
#[derive(Clone, Debug, PartialEq)]
pub struct Fill {
    /// Whether the last round changed both measures by less than the tolerance.
    pub converged: bool,
    /// The rounds.
    pub rounds: Vec<Round>,
}

impl Fill {
    fn of(grid: &LabelGrid) -> Fill {
        Fill {
            converged: grid.converged,
            rounds: grid.rounds.clone(),
        }
    }
}

/// The healthy arm's line of a report.
#[derive(Clone, Debug, PartialEq)]
pub struct HealthySummary {
    /// Its workspace's measure.
    pub measure: Measure,
    /// How it was filled.
    pub fill: Fill,
}

/// One joint's line of a report.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSummary {
    /// The failed joint, numbered from 1.
    pub joint: usize,
    /// Reachable with a stable rest.
    pub stable: Measure,
    /// Reachable with a stable or a neutral rest (one gravity does not move the joint from).
    pub held: Measure,
    /// Reachable with any rest.
    pub reachable: Measure,
    /// How its grid was filled.
    pub fill: Fill,
}

/// The failure-tolerance report: the healthy workspace and each joint's failure.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The healthy arm.
    pub healthy: HealthySummary,
    /// Per joint, base first.
    pub joints: Vec<JointSummary>,
}

impl Report {
    /// The share of the healthy workspace joint `j`'s failure leaves stably reachable.
    pub fn retained(&self, j: &JointSummary) -> f64 {
        let h = self.healthy.measure.estimate;
        if h > 0.0 { j.stable.estimate / h } else { 0.0 }
    }
    /// The joint whose failure leaves the least reachable with a rest gravity does not move the
    /// joint from, stable or neutral (the first of equals). Neutral rests count here: a joint
    /// whose axis lies along gravity (a floor-mounted arm's base joint) bears no torque and
    /// stays where it is left; it has no stable rest, but its failure is not the one that makes
    /// the arm fall.
    pub fn worst(&self) -> Option<&JointSummary> {
        self.joints
            .iter()
            .fold(None, |worst: Option<&JointSummary>, j| match worst {
                Some(w) if w.held.estimate <= j.held.estimate => Some(w),
                _ => Some(j),
            })
    }
}

/// One shard's share of a report.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportPart {
    /// Which part.
    pub shard: Shard,
    /// What it was computed for.
    pub identity: PartIdentity,
    /// The healthy arm (part 1 only).
    pub healthy: Option<HealthySummary>,
    /// Its joints' lines.
    pub joints: Vec<JointSummary>,
}

/// Computes part `shard` of the report of `chain` (limits by `policy`) on the grid of `opts`.
/// Each joint's line is computed the same way in whichever part it falls, so that [`merge`]
/// gives the whole report exactly. `progress(done, total)` counts fills.
pub fn report_part(
    chain: &Chain,
    policy: LimitPolicy,
    shard: Shard,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<ReportPart, WorkspaceError> {
    report_part_with(chain, policy, shard, opts, progress, &mut |_, _| {})
}

/// [`report_part`], handing each label grid to `grids` as it is made: `(None, healthy)` first
/// (part 1), then `(Some(joint), failed)` per joint, for pictures of each (the report itself
/// keeps only the measures).
pub fn report_part_with(
    chain: &Chain,
    policy: LimitPolicy,
    shard: Shard,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
    grids: &mut dyn FnMut(Option<usize>, &LabelGrid),
) -> Result<ReportPart, WorkspaceError> {
    let joints = shard.joints(chain.dof());
    let with_healthy = shard.index() == 1;
    let total = joints.len() + usize::from(with_healthy);
    let mut done = 0;
    let failure_of = |j: usize| -> Result<Failure<'_>, WorkspaceError> {
        Ok(Failure::with_policy(chain, chain.joint_number(j)?, policy)?)
    };
    let healthy = if with_healthy {
        let failure = failure_of(1)?;
        // The fills report too (with the fills done so far), so that a caller can stop one.
        let g = healthy_workspace(&failure, opts, &|_, _| progress(done, total))?;
        grids(None, &g);
        done += 1;
        progress(done, total);
        Some(HealthySummary {
            measure: Measure::of(&g, Label::Stable),
            fill: Fill::of(&g),
        })
    } else {
        None
    };
    let mut lines = Vec::with_capacity(joints.len());
    for j in joints {
        let failure = failure_of(j)?;
        let g = failed_workspace(&failure, opts, &|_, _| progress(done, total))?;
        grids(Some(j), &g);
        lines.push(JointSummary {
            joint: j,
            stable: Measure::of(&g, Label::Stable),
            held: Measure::of(&g, Label::Neutral),
            reachable: Measure::of(&g, Label::Unstable),
            fill: Fill::of(&g),
        });
        done += 1;
        progress(done, total);
    }
    Ok(ReportPart {
        shard,
        identity: PartIdentity::of(chain, policy, opts),
        healthy,
        joints: lines,
    })
}

/// The report the parts make together: every shard of one count exactly once, the healthy
/// line from part 1, the joints in order. Errors name what is missing or repeated, and a part
/// of another arm, limit policy or options than the others ([`WorkspaceError::PartMismatch`]).
pub fn merge(mut parts: Vec<ReportPart>) -> Result<Report, WorkspaceError> {
    let bad = |problem: String| WorkspaceError::Option {
        field: "parts",
        problem,
    };
    parts.sort_by_key(|p| p.shard.index());
    check_parts(&parts.iter().map(|p| p.shard).collect::<Vec<_>>())?;
    check_identity(
        &parts[0].identity,
        parts.iter().map(|p| (p.shard, &p.identity)),
    )?;
    let healthy = parts[0]
        .healthy
        .clone()
        .ok_or_else(|| bad("part 1 has no healthy workspace".into()))?;
    let mut joints: Vec<JointSummary> = parts.into_iter().flat_map(|p| p.joints).collect();
    joints.sort_by_key(|j| j.joint);
    if joints.windows(2).any(|w| w[0].joint == w[1].joint) {
        return Err(bad("a joint appears in two parts".into()));
    }
    Ok(Report { healthy, joints })
}

/// The whole report at once: [`report_part`] of [`Shard::whole`], merged.
pub fn report(
    chain: &Chain,
    policy: LimitPolicy,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Report, WorkspaceError> {
    merge(vec![report_part(
        chain,
        policy,
        Shard::whole(),
        opts,
        progress,
    )?])
}
