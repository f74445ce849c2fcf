//! The failure-tolerance report of an arm: for every joint in turn, what its failure leaves of
//! the healthy workspace; and its shards, parts of that work that merge into the same report.

use crate::error::PartsError;
use crate::label::Label;
use crate::shard::{Shard, check_identity, check_parts};
use crate::subject::Subject;
use crate::{
    LabelGrid, Round, WorkspaceError, WorkspaceOptions, failed_workspace, healthy_workspace,
};
use freeswing_model::{Chain, Failure, LimitPolicy};

/// A measure with its error ([`LabelGrid::estimate`], [`LabelGrid::error`]) and the covered
/// measure and cell count behind it.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HealthySummary {
    /// Its workspace's measure.
    pub measure: Measure,
    /// How it was filled.
    pub fill: Fill,
}

/// One joint's line of a report.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

/// What a failure leaves of the healthy workspace: the post-failure set's three measures and
/// the numbers that follow from them, computed here once for every document and table.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Retention {
    /// Reachable with a stable rest.
    pub stable: Measure,
    /// Reachable with a stable or a neutral rest.
    pub held: Measure,
    /// Reachable with any rest.
    pub reachable: Measure,
    /// Reachable at best with a neutral rest: `held.estimate - stable.estimate`.
    pub neutral_only: f64,
    /// Reachable only with unstable rests: `reachable.estimate - held.estimate`.
    pub unstable_only: f64,
    /// The stably reachable share of the healthy workspace: `stable.estimate` over the healthy
    /// estimate (0 when the healthy workspace is empty).
    pub retained: f64,
}

impl Retention {
    /// The retention of the three measures against the healthy workspace's.
    pub fn new(stable: Measure, held: Measure, reachable: Measure, healthy: &Measure) -> Retention {
        let h = healthy.estimate;
        Retention {
            neutral_only: held.estimate - stable.estimate,
            unstable_only: reachable.estimate - held.estimate,
            retained: if h > 0.0 { stable.estimate / h } else { 0.0 },
            stable,
            held,
            reachable,
        }
    }
    /// The retention of a post-failure grid against the healthy one.
    pub fn of(failed: &LabelGrid, healthy: &LabelGrid) -> Retention {
        Retention::new(
            Measure::of(failed, Label::Stable),
            Measure::of(failed, Label::Neutral),
            Measure::of(failed, Label::Unstable),
            &Measure::of(healthy, Label::Stable),
        )
    }
}

/// One joint's line of a report: its failure's [`Retention`] and how its grid was filled.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ReportLine {
    /// The failed joint, numbered from 1.
    pub joint: usize,
    /// What its failure leaves.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub retention: Retention,
    /// How its grid was filled.
    pub fill: Fill,
}

/// The failure-tolerance report: the healthy workspace and each joint's failure. With the
/// `serde` feature it is the report document (docs/json.md): the [`Subject`]'s fields, then
/// `healthy`, `joints`, `worst_joint`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Report {
    /// What it was computed for.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub subject: Subject,
    /// The healthy arm.
    pub healthy: HealthySummary,
    /// Per joint, base first.
    pub joints: Vec<ReportLine>,
    /// The joint whose failure leaves the least reachable with a rest gravity does not move the
    /// joint from, stable or neutral (the first of equals; [`Report::worst`]).
    pub worst_joint: Option<usize>,
}

impl Report {
    /// The line of [`Report::worst_joint`]. Neutral rests count here: a joint whose axis lies
    /// along gravity (a floor-mounted arm's base joint) bears no torque and stays where it is
    /// left; it has no stable rest, but its failure is not the one that makes the arm fall.
    pub fn worst(&self) -> Option<&ReportLine> {
        let joint = self.worst_joint?;
        self.joints.iter().find(|j| j.joint == joint)
    }
}

/// The first line of least `held` estimate.
fn worst_of(lines: &[ReportLine]) -> Option<usize> {
    lines
        .iter()
        .fold(None, |worst: Option<&ReportLine>, j| match worst {
            Some(w) if w.retention.held.estimate <= j.retention.held.estimate => Some(w),
            _ => Some(j),
        })
        .map(|j| j.joint)
}

/// One shard's share of a report. With the `serde` feature it is the part document: `part`
/// (`[I, N]`), `setup` (the [`Subject`]), `healthy` (part 1 only) and `joints`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ReportPart {
    /// Which part.
    #[cfg_attr(feature = "serde", serde(rename = "part"))]
    pub shard: Shard,
    /// What it was computed for (its identity is what the merge checks).
    #[cfg_attr(feature = "serde", serde(rename = "setup"))]
    pub subject: Subject,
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
    let subject = Subject::of(chain, policy, opts)?;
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
        subject,
        healthy,
        joints: lines,
    })
}

/// The report the parts make together: every shard of one count exactly once, each holding
/// the lines of its joints ([`Shard::joints`]), the healthy line from part 1, the joints in
/// order. Errors name what is missing or repeated ([`crate::PartsError`]), and a part of another
/// arm, limit policy or options than the others ([`WorkspaceError::PartMismatch`]).
pub fn merge(mut parts: Vec<ReportPart>) -> Result<Report, WorkspaceError> {
    parts.sort_by_key(|p| p.shard.index());
    check_parts(&parts.iter().map(|p| p.shard).collect::<Vec<_>>())?;
    let first = &parts[0].subject;
    check_identity(
        &first.identity,
        parts.iter().map(|p| (p.shard, &p.subject.identity)),
    )?;
    for p in &parts {
        let expected = p.shard.joints(first.dof);
        let got: Vec<usize> = p.joints.iter().map(|j| j.joint).collect();
        if got != expected || p.healthy.is_some() != (p.shard.index() == 1) {
            return Err(PartsError::Joints {
                index: p.shard.index(),
                count: p.shard.count(),
                expected,
                got,
                healthy: p.healthy.is_some(),
            }
            .into());
        }
    }
    let subject = first.clone();
    let healthy = parts[0].healthy.clone().ok_or(PartsError::Joints {
        index: 1,
        count: parts[0].shard.count(),
        expected: parts[0].shard.joints(subject.dof),
        got: parts[0].joints.iter().map(|j| j.joint).collect(),
        healthy: false,
    })?;
    let mut summaries: Vec<JointSummary> = parts.into_iter().flat_map(|p| p.joints).collect();
    summaries.sort_by_key(|j| j.joint);
    let joints: Vec<ReportLine> = summaries
        .into_iter()
        .map(|j| ReportLine {
            joint: j.joint,
            retention: Retention::new(j.stable, j.held, j.reachable, &healthy.measure),
            fill: j.fill,
        })
        .collect();
    Ok(Report {
        worst_joint: worst_of(&joints),
        subject,
        healthy,
        joints,
    })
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
