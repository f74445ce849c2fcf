//! The failure-tolerance report of an arm: for every joint in turn, what its failure leaves of
//! the healthy workspace; and its shards, parts of that work that merge into the same report.

use crate::error::PartsError;
use crate::label::Label;
use crate::shard::{Shard, check_identity, check_parts};
use crate::subject::Subject;
use crate::{
    LabelGrid, Round, WorkspaceError, WorkspaceOptions, failed_workspace, healthy_workspace,
};
use freeswing_model::{Chain, Failure, FailureMode, LimitPolicy};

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

/// The failure modes a report covers beside the free-swinging one, which it always covers
/// (docs/failure-modes.md). In documents: `{"locked": N, "braked": N}`, each field absent when
/// the mode is not covered.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ReportModes {
    /// `locked` (at a value nobody chooses): the lock values swept per joint.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub locked: Option<usize>,
    /// `braked`: the bins of each joint's range searched for lockable values.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub braked: Option<usize>,
}

impl ReportModes {
    /// Whether only the free-swinging failure is covered.
    pub fn free_only(&self) -> bool {
        self.locked.is_none() && self.braked.is_none()
    }
}

/// A joint locking at a value nobody chooses, in a report: the failure-tolerant measure (what
/// every lock value reaches), the worst lock value's and the median one's
/// ([`crate::lock_tolerant_workspace`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LockedSummary {
    /// The lock values swept.
    pub values: usize,
    /// Reachable at every lock value.
    pub tolerant: Measure,
    /// The lock value whose workspace is the smallest.
    pub worst_value: f64,
    /// Its measure.
    pub worst: Measure,
    /// The lock value of the median measure (the lower median of an even count).
    pub median_value: f64,
    /// Its measure.
    pub median: Measure,
    /// Whether every value's fill converged.
    pub converged: bool,
}

/// A braked joint in a report ([`crate::braked_workspace`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BrakedSummary {
    /// The bins searched for lockable values.
    pub bins: usize,
    /// Lockable values found.
    pub lockable: usize,
    /// Whether none was found (gravity does not move the joint): `reached` is then the
    /// failure-tolerant measure of the joint locking where it failed.
    pub immobile: bool,
    /// Reachable by the braked arm.
    pub reached: Measure,
    /// Whether every fill converged.
    pub converged: bool,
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
    /// Locking at any value, when the report covers it.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub locked: Option<LockedSummary>,
    /// Braked, when the report covers it.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub braked: Option<BrakedSummary>,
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
    /// Locking at any value, when the report covers it; `retained` is its tolerant share of the
    /// healthy workspace.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub locked: Option<ModeLine<LockedSummary>>,
    /// Braked, when the report covers it; `retained` is its reached share.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub braked: Option<ModeLine<BrakedSummary>>,
}

/// A mode's numbers in a report line and the share of the healthy workspace they keep.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ModeLine<T> {
    /// The mode's numbers.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub summary: T,
    /// The share of the healthy workspace kept (0 when that is empty).
    pub retained: f64,
}

impl<T> ModeLine<T> {
    fn of(summary: T, measure: &Measure, healthy: &Measure) -> ModeLine<T> {
        ModeLine {
            retained: if healthy.estimate > 0.0 {
                measure.estimate / healthy.estimate
            } else {
                0.0
            },
            summary,
        }
    }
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
    /// The modes covered beside the free-swinging one.
    #[cfg_attr(feature = "serde", serde(default))]
    pub modes: ReportModes,
    /// Locking at any value: the joint of the least failure-tolerant measure.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub worst_joint_locked: Option<usize>,
    /// Braked: the joint of the least reached measure.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub worst_joint_braked: Option<usize>,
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

/// The joint of the first line of least `measure` (lines without it left out).
fn worst_of(lines: &[ReportLine], measure: impl Fn(&ReportLine) -> Option<f64>) -> Option<usize> {
    lines
        .iter()
        .filter_map(|j| measure(j).map(|m| (j.joint, m)))
        .fold(None, |worst: Option<(usize, f64)>, (j, m)| match worst {
            Some(w) if w.1 <= m => Some(w),
            _ => Some((j, m)),
        })
        .map(|w| w.0)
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
    /// The modes covered beside the free-swinging one (every part of a report the same).
    #[cfg_attr(feature = "serde", serde(default))]
    pub modes: ReportModes,
}

/// Computes part `shard` of the report of `chain` (limits by `policy`) on the grid of `opts`,
/// each joint's free-swinging failure and the modes `modes` names. Each joint's line is computed
/// the same way in whichever part it falls, so that [`merge`] gives the whole report exactly.
/// `progress(done, total)` counts joints' lines (and the healthy arm's).
///
/// Refused: a sweep of lock values or bins outside 2 to [`crate::MAX_LOCK_VALUES`], and what
/// the workspaces refuse.
pub fn report_part(
    chain: &Chain,
    policy: LimitPolicy,
    shard: Shard,
    opts: &WorkspaceOptions,
    modes: &ReportModes,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<ReportPart, WorkspaceError> {
    report_part_with(chain, policy, shard, opts, modes, progress, &mut |_, _| {})
}

/// [`report_part`], handing each label grid to `grids` as it is made: `(None, healthy)` first
/// (part 1), then `(Some(joint), failed)` per joint (its free-swinging grid), for pictures of
/// each (the report itself keeps only the measures).
pub fn report_part_with(
    chain: &Chain,
    policy: LimitPolicy,
    shard: Shard,
    opts: &WorkspaceOptions,
    modes: &ReportModes,
    progress: &(dyn Fn(usize, usize) + Sync),
    grids: &mut dyn FnMut(Option<usize>, &LabelGrid),
) -> Result<ReportPart, WorkspaceError> {
    for count in [modes.locked, modes.braked].into_iter().flatten() {
        if !(2..=crate::MAX_LOCK_VALUES).contains(&count) {
            return Err(freeswing_model::ModelError::LockValues { count }.into());
        }
    }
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
        let locked = match modes.locked {
            Some(values) => {
                let any = failure.with_mode(FailureMode::Locked { values })?;
                let sweep = crate::lock_tolerant_workspace(&any, values, opts, &|_, _| {})?;
                Some(LockedSummary::of(&sweep))
            }
            None => None,
        };
        let braked = match modes.braked {
            Some(bins) => {
                let b = crate::braked::braked_from(&failure, bins, opts, &g)?;
                Some(BrakedSummary {
                    bins,
                    lockable: b.lockable.values.len(),
                    immobile: b.immobile,
                    reached: Measure::of(&b.reached, Label::Stable),
                    converged: b.reached.converged,
                })
            }
            None => None,
        };
        lines.push(JointSummary {
            joint: j,
            stable: Measure::of(&g, Label::Stable),
            held: Measure::of(&g, Label::Neutral),
            reachable: Measure::of(&g, Label::Unstable),
            fill: Fill::of(&g),
            locked,
            braked,
        });
        done += 1;
        progress(done, total);
    }
    Ok(ReportPart {
        shard,
        subject,
        healthy,
        joints: lines,
        modes: *modes,
    })
}

impl LockedSummary {
    /// The summary of a lock sweep.
    pub fn of(sweep: &crate::LockSweep) -> LockedSummary {
        let mut order: Vec<usize> = (0..sweep.values.len()).collect();
        order.sort_by(|&a, &b| {
            sweep.measures[a]
                .estimate
                .total_cmp(&sweep.measures[b].estimate)
        });
        let median = order[(order.len() - 1) / 2];
        LockedSummary {
            values: sweep.values.len(),
            tolerant: Measure::of(&sweep.tolerant, Label::Stable),
            worst_value: sweep.values[sweep.worst],
            worst: sweep.measures[sweep.worst].clone(),
            median_value: sweep.values[median],
            median: sweep.measures[median].clone(),
            converged: sweep.tolerant.converged,
        }
    }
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
    let modes = parts[0].modes;
    if let Some(p) = parts.iter().find(|p| p.modes != modes) {
        return Err(WorkspaceError::PartMismatch {
            part: p.shard.index(),
            count: p.shard.count(),
            field: crate::PartField::Modes,
        });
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
            locked: j
                .locked
                .map(|l| ModeLine::of(l.clone(), &l.tolerant, &healthy.measure)),
            braked: j
                .braked
                .map(|b| ModeLine::of(b.clone(), &b.reached, &healthy.measure)),
            retention: Retention::new(j.stable, j.held, j.reachable, &healthy.measure),
            fill: j.fill,
        })
        .collect();
    Ok(Report {
        worst_joint: worst_of(&joints, |j| Some(j.retention.held.estimate)),
        worst_joint_locked: worst_of(&joints, |j| {
            j.locked.as_ref().map(|l| l.summary.tolerant.estimate)
        }),
        worst_joint_braked: worst_of(&joints, |j| {
            j.braked.as_ref().map(|b| b.summary.reached.estimate)
        }),
        modes,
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
    modes: &ReportModes,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Report, WorkspaceError> {
    merge(vec![report_part(
        chain,
        policy,
        Shard::whole(),
        opts,
        modes,
        progress,
    )?])
}
