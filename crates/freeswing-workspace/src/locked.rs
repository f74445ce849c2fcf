//! The workspace of an arm with its failed joint locked (docs/failure-modes.md, `locked=A`).

use crate::rests::{Healthy, range, ranges};
use crate::{LabelGrid, WorkspaceError, WorkspaceOptions, fill, grid_for, plan};
use freeswing_model::{Chain, Failure, JointIndex, LimitPolicy};

/// The reduced arm of `failure` locked at `value` ([`Chain::locked`]); with limits ignored the
/// locked joint's own limits do not bound `value` either.
fn reduced(failure: &Failure<'_>, value: f64) -> Result<Chain, WorkspaceError> {
    let chain = failure.chain();
    let j = failure.joint();
    let arm = match failure.limit_policy() {
        LimitPolicy::Respect => chain.locked(j, value)?,
        LimitPolicy::Ignore => chain.clone().with_limits(j, None)?.locked(j, value)?,
    };
    Ok(arm)
}

/// The points `failure`'s arm reaches with its failed joint locked at `value` (an angle or a
/// displacement; docs/failure-modes.md, `locked=A`): the healthy workspace of the arm of one
/// joint fewer ([`Chain::locked`]), every other joint actuated within the limits `failure`
/// keeps in force, labelled [`crate::Label::Stable`] where reached (a lock holds its joint
/// whatever the torque). The grid is the full arm's for `opts` ([`grid_for`]), so that lock
/// values can be compared cell by cell and with the free-swinging workspace. `progress(round,
/// rounds)`.
///
/// Refused: a value outside the joint's limits (where they are respected), and what
/// [`crate::healthy_workspace`] refuses.
pub fn locked_workspace(
    failure: &Failure<'_>,
    value: f64,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<LabelGrid, WorkspaceError> {
    let grid = grid_for(failure.chain(), opts)?;
    let plan = plan(opts, &grid)?;
    let arm = reduced(failure, value)?;
    // The remaining arm as a "failure" only for the limits in force: any joint will do whose
    // limits leave it travel (one whose limits coincide is refused as a failed joint).
    let policy = failure.limit_policy();
    let mut first_error = None;
    let rest = (0..arm.dof())
        .find_map(
            |j| match Failure::with_policy(&arm, JointIndex::new(j), policy) {
                Ok(f) => Some(f),
                Err(e) => {
                    first_error.get_or_insert(e);
                    None
                }
            },
        )
        .ok_or_else(|| {
            first_error.map_or(
                WorkspaceError::Option {
                    field: "arm",
                    problem: "no joint is left to move".into(),
                },
                WorkspaceError::from,
            )
        })?;
    let ranges = ranges(&rest).map_err(|j| WorkspaceError::UnboundedJoint { joint: j + 1 })?;
    let source = Healthy {
        failure: &rest,
        ranges,
    };
    let filled = fill(&source, &grid, &plan, progress)?;
    Ok(LabelGrid::of(grid, filled))
}

/// The workspaces of one joint locked at each of a sweep of values, and what they have in common
/// ([`lock_tolerant_workspace`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LockSweep {
    /// The lock values, in order.
    pub values: Vec<f64>,
    /// The measure reached at each value.
    pub measures: Vec<crate::Measure>,
    /// The failure-tolerant workspace: the cells reached at every value (docs/failure-modes.md,
    /// `locked`); its `rounds` are empty (each value's fill has its own) and it is `converged`
    /// when every value's was.
    pub tolerant: LabelGrid,
    /// The index of the value whose workspace is the smallest (the worst lock).
    pub worst: usize,
}

/// The failure-tolerant workspace of `failure`'s joint locking at a value nobody chooses
/// (docs/failure-modes.md, `locked`): the cells [`locked_workspace`] reaches at every one of
/// `count` values spread evenly over the joint's limits in force, both ends included (over a turn,
/// `-pi` included, for a revolute joint without them). Each cell's label and centre label are the
/// worst over the values, so the measures count what every lock value reaches. A finite sweep can
/// only over-state the intersection over every angle; it is exact where the extremes of each
/// cell's reachability fall on swept values (the ends, for a workspace that shrinks monotonically
/// towards them). `progress(done, count)` after each value.
///
/// Refused: fewer than 2 or more than [`crate::MAX_LOCK_VALUES`] values, a prismatic joint without
/// limits in force.
pub fn lock_tolerant_workspace(
    failure: &Failure<'_>,
    count: usize,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<LockSweep, WorkspaceError> {
    if !(2..=crate::MAX_LOCK_VALUES).contains(&count) {
        return Err(WorkspaceError::Option {
            field: "lock values",
            problem: format!("{count}: between 2 and {}", crate::MAX_LOCK_VALUES),
        });
    }
    let j = failure.joint();
    // The joint's sampling range (its limits in force, else a turn), as every fill takes it.
    let (lo, hi) =
        range(failure, j.get()).ok_or(WorkspaceError::UnboundedJoint { joint: j.number() })?;
    let ends = failure.limits(j).is_some();
    // Both ends of a range of limits; a turn's end is its start again.
    let spans = if ends { count - 1 } else { count };
    let values: Vec<f64> = (0..count)
        .map(|i| lo + (hi - lo) * i as f64 / spans as f64)
        .collect();
    let mut measures = Vec::with_capacity(count);
    let mut tolerant: Option<LabelGrid> = None;
    for (i, &v) in values.iter().enumerate() {
        let g = locked_workspace(failure, v, opts, &|_, _| {})?;
        measures.push(crate::Measure::of(&g, crate::Label::Stable));
        tolerant = Some(match tolerant {
            None => g,
            Some(mut t) => {
                for (a, b) in t.labels.iter_mut().zip(&g.labels) {
                    *a = (*a).min(*b);
                }
                for (a, b) in t.centres.iter_mut().zip(&g.centres) {
                    *a = (*a).min(*b);
                }
                t.converged &= g.converged;
                t
            }
        });
        progress(i + 1, count);
    }
    let worst = measures
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.estimate.total_cmp(&b.1.estimate))
        .map_or(0, |(i, _)| i);
    let mut tolerant = tolerant.ok_or_else(|| WorkspaceError::Option {
        field: "lock values",
        problem: "none swept".into(),
    })?;
    tolerant.rounds.clear();
    Ok(LockSweep {
        values,
        measures,
        tolerant,
        worst,
    })
}
