//! Shards: parts of a report's or a workspace's work that separate processes (or machines)
//! compute, and that merge into exactly the unsharded result.
//!
//! A report shards by joint ([`Shard::joints`]). One workspace shards by samples: each round's
//! samples come in chunks of a fixed size, and part `I` of `N` draws the chunks `c` with
//! `c mod N = I - 1` of every round ([`workspace_part`]). A part cannot know where the rounds
//! stop (that depends on every part), so it samples all the rounds the options allow, and
//! keeps, per round and cell, only which sample put the best rest there ([`Record`]); the merge
//! ([`merge_workspace`]) replays the rounds: per cell the best record of all parts, its rest
//! drawn again from that one sample, then the targeted solves and the stopping rule of the
//! unsharded fill. Sampling is most of a fill's time (about nine tenths on the Panda), so the
//! parts carry the weight and the merge, which needs the arm, is the short step.

use crate::error::PartsError;
use crate::fill::{Record, fill_from_parts, fill_part};
use crate::rests::Source;
use crate::subject::Subject;
use crate::{LabelGrid, Setup, Workspace, WorkspaceError, WorkspaceOptions};
use freeswing_model::{Chain, Failure, Fingerprint, LimitPolicy};

/// What a part was computed for (in its [`crate::Subject`]):
/// the merge refuses parts that differ in any of it, or (for a workspace) differ from the
/// failure and options it is given.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PartIdentity {
    /// The arm's [`Chain::fingerprint`].
    pub fingerprint: Fingerprint,
    /// Whether limits and stops were in force (written as `ignore_limits`).
    #[cfg_attr(
        feature = "serde",
        serde(rename = "ignore_limits", with = "crate::forms::ignore_limits")
    )]
    pub policy: LimitPolicy,
    /// The options the part was computed with (the grid follows from them and the arm).
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub options: WorkspaceOptions,
}

impl PartIdentity {
    /// The identity of a part of `chain`'s work with `policy` and `opts`.
    pub fn of(chain: &Chain, policy: LimitPolicy, opts: &WorkspaceOptions) -> PartIdentity {
        PartIdentity {
            fingerprint: chain.fingerprint(),
            policy,
            options: opts.clone(),
        }
    }

    /// Which field of `self` differs from `other`, if any.
    pub(crate) fn differs(&self, other: &PartIdentity) -> Option<PartField> {
        if self.fingerprint != other.fingerprint {
            Some(PartField::Arm)
        } else if self.policy != other.policy {
            Some(PartField::LimitPolicy)
        } else if self.options != other.options {
            Some(PartField::Options)
        } else {
            None
        }
    }
}

/// What differs between parts that do not merge ([`WorkspaceError::PartMismatch`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum PartField {
    /// The arm (its fingerprint).
    Arm,
    /// Whether limits and stops were in force.
    LimitPolicy,
    /// The options (resolution, bounds, samples, rounds, tolerance, seed, refinement).
    Options,
    /// The failure's torque bound (a partial failure's band).
    TorqueBound,
    /// The failure modes a report covers.
    Modes,
}

impl std::fmt::Display for PartField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PartField::Arm => "another arm (its fingerprint differs)",
            PartField::LimitPolicy => "another limit policy",
            PartField::Options => "other options",
            PartField::TorqueBound => "another torque bound",
            PartField::Modes => "other failure modes",
        })
    }
}

/// The first part (in `parts`' order) whose identity differs from `expected`, as an error.
pub(crate) fn check_identity<'a>(
    expected: &PartIdentity,
    parts: impl IntoIterator<Item = (Shard, &'a PartIdentity)>,
) -> Result<(), WorkspaceError> {
    for (shard, identity) in parts {
        if let Some(field) = identity.differs(expected) {
            return Err(WorkspaceError::PartMismatch {
                part: shard.index(),
                count: shard.count(),
                field,
            });
        }
    }
    Ok(())
}

/// Part `index` (from 1) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

/// The most shards a report or a workspace is cut into.
pub const MAX_SHARDS: usize = 4096;

impl Shard {
    /// Shard `index` of `count` (`1 <= index <= count <= MAX_SHARDS`).
    pub fn new(index: usize, count: usize) -> Result<Shard, WorkspaceError> {
        if count == 0 || count > MAX_SHARDS || index == 0 || index > count {
            return Err(WorkspaceError::Option {
                field: "shard",
                problem: format!("{index}/{count}: I/N with 1 <= I <= N <= {MAX_SHARDS}"),
            });
        }
        Ok(Shard { index, count })
    }
    /// The whole work as one part.
    pub fn whole() -> Shard {
        Shard { index: 1, count: 1 }
    }
    /// The part's number, from 1.
    pub fn index(self) -> usize {
        self.index
    }
    /// How many parts.
    pub fn count(self) -> usize {
        self.count
    }
    /// The joints (from 1) of a `dof`-joint arm this part of a report computes: those `j` with
    /// `(j - 1) mod count = index - 1` (and part 1 the healthy arm too).
    pub fn joints(self, dof: usize) -> Vec<usize> {
        (1..=dof)
            .filter(|j| (j - 1) % self.count == self.index - 1)
            .collect()
    }
    /// Whether this part of a workspace draws chunk `c` (from 0) of a round's samples.
    pub fn owns(self, chunk: usize) -> bool {
        chunk % self.count == self.index - 1
    }
}

/// Checks that `shards` (sorted by index) are every part of one count, each once.
pub(crate) fn check_parts(shards: &[Shard]) -> Result<(), PartsError> {
    let count = shards.first().map(|p| p.count).ok_or(PartsError::Empty)?;
    for (i, p) in shards.iter().enumerate() {
        if p.count != count {
            return Err(PartsError::OtherCount {
                index: p.index,
                count: p.count,
                expected: count,
            });
        }
        if p.index != i + 1 {
            return Err(if p.index == i {
                PartsError::Repeated {
                    index: p.index,
                    count,
                }
            } else {
                PartsError::Missing {
                    index: i + 1,
                    count,
                    given: shards.len(),
                }
            });
        }
    }
    if shards.len() != count {
        return Err(PartsError::Missing {
            index: shards.len() + 1,
            count,
            given: shards.len(),
        });
    }
    Ok(())
}

/// One part of a workspace's work: per fill and round, the records of the samples it drew
/// (sorted by cell; see the module docs). With the `serde` feature it is the part document
/// (docs/json.md): `part` (`[I, N]`), `setup` (the [`Subject`]), `failed_joint`,
/// `torque_bound`, and each fill's rounds as four columns of one length (`cells`, `labels`,
/// `samples`, `rests`), checked when read.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WorkspacePart {
    /// Which part.
    #[cfg_attr(feature = "serde", serde(rename = "part"))]
    pub shard: Shard,
    /// What it was computed for (its identity is what the merge checks).
    #[cfg_attr(feature = "serde", serde(rename = "setup"))]
    pub subject: Subject,
    /// The failed joint, numbered from 1.
    pub failed_joint: usize,
    /// The failure's torque bound (0 for a free-swinging joint).
    pub torque_bound: f64,
    /// The post-failure fill's records, per round.
    #[cfg_attr(feature = "serde", serde(with = "crate::forms::record_columns"))]
    pub failed: Vec<Vec<Record>>,
    /// The healthy fill's records, per round.
    #[cfg_attr(feature = "serde", serde(with = "crate::forms::record_columns"))]
    pub healthy: Vec<Vec<Record>>,
}

/// Computes part `shard` of [`crate::workspace`]'s work for `failure` on the grid of `opts`:
/// every round's share of the samples of both fills. `progress(done, total)` counts rounds.
pub fn workspace_part(
    failure: &Failure<'_>,
    opts: &WorkspaceOptions,
    shard: Shard,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<WorkspacePart, WorkspaceError> {
    failure.require_free("a workspace part (--shard)")?;
    let s = Setup::new(failure, opts)?;
    let r = s.plan.max_rounds;
    let failed = fill_part(&s.rests, &s.grid, &s.plan, shard, &|d, _| {
        progress(d, 2 * r)
    })?;
    let healthy = fill_part(&s.healthy, &s.grid, &s.plan, shard, &|d, _| {
        progress(r + d, 2 * r)
    })?;
    Ok(WorkspacePart {
        shard,
        subject: Subject::of(failure.chain(), failure.limit_policy(), opts)?,
        failed_joint: failure.joint().get() + 1,
        torque_bound: failure.torque_bound(),
        failed,
        healthy,
    })
}

/// The workspace the parts make together: exactly what [`crate::workspace`] computes for the
/// same `failure` and `opts` (every part of one count once, computed with them). Errors name a
/// missing or repeated part, a part of another joint, a part of another arm, limit policy,
/// torque bound or options than `failure` and `opts` ([`WorkspaceError::PartMismatch`]), and a
/// record that does not name a rest of this arm's (parts from another version). `progress(done, total)` counts
/// rounds.
pub fn merge_workspace(
    failure: &Failure<'_>,
    opts: &WorkspaceOptions,
    mut parts: Vec<WorkspacePart>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Workspace, WorkspaceError> {
    parts.sort_by_key(|p| p.shard.index());
    check_parts(&parts.iter().map(|p| p.shard).collect::<Vec<_>>())?;
    let joint = failure.joint().get() + 1;
    if let Some(p) = parts.iter().find(|p| p.failed_joint != joint) {
        return Err(PartsError::OtherJoint {
            index: p.shard.index(),
            count: p.shard.count(),
            expected: joint,
            got: p.failed_joint,
        }
        .into());
    }
    let expected = PartIdentity::of(failure.chain(), failure.limit_policy(), opts);
    check_identity(
        &expected,
        parts.iter().map(|p| (p.shard, &p.subject.identity)),
    )?;
    if let Some(p) = parts
        .iter()
        .find(|p| p.torque_bound.to_bits() != failure.torque_bound().to_bits())
    {
        return Err(WorkspaceError::PartMismatch {
            part: p.shard.index(),
            count: p.shard.count(),
            field: PartField::TorqueBound,
        });
    }
    let s = Setup::new(failure, opts)?;
    let r = s.plan.max_rounds;
    let merged = |source: &dyn Source,
                  of: fn(&WorkspacePart) -> &[Vec<Record>],
                  progress: &(dyn Fn(usize, usize) + Sync)|
     -> Result<LabelGrid, WorkspaceError> {
        let records: Vec<_> = parts.iter().map(|p| (p.shard, of(p))).collect();
        let filled = fill_from_parts(source, &s.grid, &s.plan, &records, progress)?;
        Ok(LabelGrid::of(s.grid.clone(), filled))
    };
    let failed = merged(&s.rests, |p| &p.failed, &|d, _| progress(d, 2 * r))?;
    let healthy = merged(&s.healthy, |p| &p.healthy, &|d, _| progress(r + d, 2 * r))?;
    Ok(Workspace {
        subject: Subject::of(failure.chain(), failure.limit_policy(), opts)?,
        failed_joint: joint,
        torque_bound: failure.torque_bound(),
        failure: freeswing_model::FailureMode::Free,
        failed,
        healthy,
    })
}
