//! The workspace of an arm with its failed joint locked (docs/failure-modes.md, `locked=A`).

use crate::fill::{SweepSampler, SweepSource, fill_sweep};
use crate::rests::{Healthy, Source, Turn, range, ranges};
use crate::{LabelGrid, WorkspaceError, WorkspaceOptions, fill, grid_for, plan};
use freeswing_model::{Chain, Failure, JointIndex, JointKind, Kinematics, LimitPolicy};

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
    let rest = remaining(&arm, failure.limit_policy())?;
    let source = healthy(&rest)?;
    let filled = fill(&source, &grid, &plan, progress)?;
    Ok(LabelGrid::of(grid, filled))
}

/// The remaining arm `arm` as a "failure" only for the limits `policy` keeps in force: any joint
/// will do whose limits leave it travel (one whose limits coincide is refused as a failed
/// joint).
fn remaining(arm: &Chain, policy: LimitPolicy) -> Result<Failure<'_>, WorkspaceError> {
    let mut first_error = None;
    (0..arm.dof())
        .find_map(
            |j| match Failure::with_policy(arm, JointIndex::new(j), policy) {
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
        })
}

/// The healthy-arm source of the remaining arm `rest`.
fn healthy<'a, 'c>(rest: &'a Failure<'c>) -> Result<Healthy<'a, 'c>, WorkspaceError> {
    let ranges = ranges(rest).map_err(|j| WorkspaceError::UnboundedJoint { joint: j + 1 })?;
    Ok(Healthy {
        failure: rest,
        ranges,
    })
}

/// The workspaces of `failure`'s joint locked at each of `values` ([`locked_workspace`]'s, on the
/// same grid), filled together with their samples shared ([`crate::fill::fill_sweep`]): each
/// draw of the other joints gives every lock value its tip, from one forward kinematics of the
/// whole arm (the tip at `q_K = v` is the tip at `q_K = 0` turned by `v` about the joint's axis,
/// or moved by `v` along it for a prismatic joint), and each value then takes its own targeted
/// solves on its own reduced arm. `progress(round, rounds)`.
pub(crate) fn locked_grids(
    failure: &Failure<'_>,
    values: &[f64],
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<LabelGrid>, WorkspaceError> {
    let grid = grid_for(failure.chain(), opts)?;
    let plan = plan(opts, &grid)?;
    let policy = failure.limit_policy();
    let arms: Vec<Chain> = values
        .iter()
        .map(|&v| reduced(failure, v))
        .collect::<Result<_, _>>()?;
    let rests: Vec<Failure<'_>> = arms
        .iter()
        .map(|a| remaining(a, policy))
        .collect::<Result<_, _>>()?;
    let sources: Vec<Healthy<'_, '_>> = rests.iter().map(healthy).collect::<Result<_, _>>()?;
    let k = failure.joint().get();
    let others: Vec<(f64, f64)> = (0..failure.chain().dof())
        .filter(|&j| j != k)
        .map(|j| range(failure, j).ok_or(WorkspaceError::UnboundedJoint { joint: j + 1 }))
        .collect::<Result<_, _>>()?;
    let shared = LockSweepSource {
        failure,
        values,
        turns: values.iter().map(|v| v.sin_cos()).collect(),
        others,
    };
    let refs: Vec<&dyn Source> = sources.iter().map(|s| s as &dyn Source).collect();
    let filled = fill_sweep(&shared, &refs, &grid, &plan, progress)?;
    Ok(filled
        .into_iter()
        .map(|f| LabelGrid::of(grid.clone(), f))
        .collect())
}

/// The shared samples of a lock sweep: the other joints drawn over their ranges, the tip at each
/// lock value.
struct LockSweepSource<'a, 'c> {
    failure: &'a Failure<'c>,
    values: &'a [f64],
    /// `(sin v, cos v)` of each value, for a revolute joint's turns.
    turns: Vec<(f64, f64)>,
    others: Vec<(f64, f64)>,
}

impl SweepSource for LockSweepSource<'_, '_> {
    fn dims(&self) -> usize {
        self.others.len()
    }
    fn sampler(&self) -> Box<dyn SweepSampler + '_> {
        let chain = self.failure.chain();
        Box::new(LockSweepSampler {
            source: self,
            kin: Kinematics::new(chain),
            q: vec![0.0; chain.dof()],
        })
    }
}

struct LockSweepSampler<'s, 'a, 'c> {
    source: &'s LockSweepSource<'a, 'c>,
    kin: Kinematics<'c>,
    q: Vec<f64>,
}

impl SweepSampler for LockSweepSampler<'_, '_, '_> {
    fn sample(
        &mut self,
        u: &[f64],
        tips: &mut Vec<Option<[f64; 3]>>,
    ) -> Result<Vec<f64>, freeswing_model::ModelError> {
        let failure = self.source.failure;
        let k = failure.joint().get();
        let mut others = Vec::with_capacity(self.source.others.len());
        let mut c = 0;
        for j in 0..self.q.len() {
            if j == k {
                self.q[j] = 0.0;
                continue;
            }
            let (lo, hi) = self.source.others[c];
            self.q[j] = lo + (hi - lo) * u[c];
            others.push(self.q[j]);
            c += 1;
        }
        self.kin.update(&self.q)?;
        let joint = JointIndex::new(k);
        let (Some(&axis), Some(&origin)) = (self.kin.axis(joint), self.kin.joint_origin(joint))
        else {
            tips.extend(self.source.values.iter().map(|_| None));
            return Ok(others);
        };
        let tip = *self.kin.tip();
        let revolute = failure.chain().joints()[k].kind() == JointKind::Revolute;
        let turn = Turn::new(&tip, &origin, &axis);
        for (&v, &sc) in self.source.values.iter().zip(&self.source.turns) {
            tips.push(Some(if revolute {
                turn.by(sc)
            } else {
                let t = tip + axis * v;
                [t.x, t.y, t.z]
            }));
        }
        Ok(others)
    }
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
    let grids = locked_grids(failure, &values, opts, &|d, n| {
        progress(d * count / n.max(1), count)
    })?;
    for (i, g) in grids.into_iter().enumerate() {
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
