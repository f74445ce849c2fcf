//! Task studies (docs/tasks.md): which of the user's own targets the arm still reaches after each
//! joint's failure, with a witness configuration and the method's evidence, and with per-joint
//! failure probabilities how likely each target is still reachable at the end of a mission.

mod targets;

pub use targets::{MAX_TARGETS_FILE, Thinning, read_targets};

use crate::error::Error;
use freeswing_model::{Chain, Failure, JointIndex, Kinematics, LimitPolicy};
use freeswing_polyroot::rng::SplitMix64;
use freeswing_rests::{Method, MethodChoice, PointSolver, Reach, SolveOptions};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The most targets one study takes.
pub const MAX_TARGETS: usize = 10_000_000;

/// Random starts of the healthy arm's search for a target no failure's rest reaches.
pub const HEALTHY_STARTS: usize = 64;

/// Why a task study was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TaskError {
    /// No target.
    #[error("the study has no target")]
    NoTargets,
    /// More targets than [`MAX_TARGETS`].
    #[error("{0} targets: a study takes at most {MAX_TARGETS}")]
    TooManyTargets(usize),
    /// A target of the wrong size or not finite.
    #[error("target {index} is {point:?}: this arm's targets are {rows} finite coordinates")]
    BadTarget {
        /// Its place in the list, from 1.
        index: usize,
        /// What was given.
        point: Vec<f64>,
        /// The coordinates a target of this arm has.
        rows: usize,
    },
    /// A joint that is not the arm's, or named twice.
    #[error("joints {joints:?}: each one of 1 to {dof}, once")]
    BadJoints {
        /// The joints asked for.
        joints: Vec<usize>,
        /// The arm's joints.
        dof: usize,
    },
    /// A targets file that cannot be read or holds no usable target.
    #[error("targets file {path}: {problem}")]
    TargetsFile {
        /// The file.
        path: String,
        /// What is wrong.
        problem: String,
    },
    /// No candidate base pose, or more than [`MAX_BASE_POSES`].
    #[error("{0} base poses: a placement study takes 1 to {MAX_BASE_POSES}")]
    BasePoses(usize),
    /// A base pose not finite, or off a planar arm's plane.
    #[error(
        "base pose {index} is {pose:?}: finite values, and for a planar arm x, y and yaw only (z, pitch and roll zero)"
    )]
    BadPose {
        /// Its place in the list, from 1.
        index: usize,
        /// What was given.
        pose: BasePose,
    },
    /// Failure probabilities of the wrong count, outside 0 to 1, or summing above 1.
    #[error(
        "failure rates {rates:?}: one per joint of the arm ({dof}), each between 0 and 1, summing to at most 1 (at most one joint fails)"
    )]
    BadRates {
        /// The rates given.
        rates: Vec<f64>,
        /// The arm's joints.
        dof: usize,
    },
}

/// How a study is made.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskOptions {
    /// The joints whose failure is studied, numbered from 1; `None`: every joint.
    pub joints: Option<Vec<usize>>,
    /// The probability that each joint fails over the mission (one per joint of the arm, at
    /// most one joint failing, so they sum to at most 1); `None`: no probabilities.
    pub rates: Option<Vec<f64>>,
    /// The numeric solver's options, where it answers (a redundant arm): its starts stop at the
    /// first stable rest.
    pub numeric: SolveOptions,
}

impl Default for TaskOptions {
    fn default() -> Self {
        TaskOptions {
            joints: None,
            rates: None,
            numeric: SolveOptions {
                until_stable: true,
                ..SolveOptions::default()
            },
        }
    }
}

/// Whether a failed arm reaches a target, and how ([`JointVerdict`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Verdict {
    /// With a stable rest (one on a stop counts): the arm can hold it there.
    Stable,
    /// At best with a neutral rest: gravity leaves the joint where it is (its axis along
    /// gravity, or its outboard masses on it) but nothing brings it back.
    Neutral,
    /// Only with unstable rests.
    UnstableOnly,
    /// With no rest found (none exists where the method is complete).
    None,
}

impl Verdict {
    /// The verdict of a point solve.
    pub fn of(found: &freeswing_rests::PointSolutions) -> Verdict {
        match found.reach() {
            Reach::Stable => Verdict::Stable,
            Reach::UnstableOnly if found.neutral_count() > 0 => Verdict::Neutral,
            Reach::UnstableOnly => Verdict::UnstableOnly,
            _ => Verdict::None,
        }
    }
    /// `"stable"`, `"neutral"`, `"unstable_only"` or `"none"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Stable => "stable",
            Verdict::Neutral => "neutral",
            Verdict::UnstableOnly => "unstable_only",
            Verdict::None => "none",
        }
    }
}

/// One joint's failure at one target.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct JointVerdict {
    /// The failed joint, numbered from 1.
    pub joint: usize,
    /// The failure mode (`"free"`: the joint swings freely).
    pub mode: &'static str,
    /// Whether and how the failed arm reaches the target.
    #[cfg_attr(feature = "serde", serde(rename = "reachable"))]
    pub verdict: Verdict,
    /// A configuration reaching it (a stable one where there is one), or `None`.
    pub witness: Option<Vec<f64>>,
    /// The method that answered.
    pub method: &'static str,
    /// Whether the answer is complete (every rest found, so `none` means none exists).
    pub complete: bool,
}

/// Whether the healthy arm reaches a target.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HealthyVerdict {
    /// Whether a configuration within the limits puts the tip on the target.
    pub reachable: bool,
    /// Such a configuration.
    pub witness: Option<Vec<f64>>,
    /// How it was decided: `"rest"` (a failure's rest reaches it, and a rest is a configuration
    /// of the healthy arm), `"search"` (Newton's method from seeded starts found one),
    /// `"beyond_reach"` (farther than the arm's reach: complete), or `"not_found"` (the search
    /// found none: not a proof).
    pub evidence: &'static str,
}

/// One target of a study.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Target {
    /// The point (task coordinates, m).
    pub point: Vec<f64>,
    /// The healthy arm.
    pub healthy: HealthyVerdict,
    /// Each studied joint's failure.
    pub joints: Vec<JointVerdict>,
    /// With failure rates: the probability the target is still reachable with a stable rest at
    /// the end of the mission (docs/tasks.md).
    pub probability: Option<f64>,
}

/// One joint's line of a study's summary.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct JointShare {
    /// The failed joint, from 1.
    pub joint: usize,
    /// The mode.
    pub mode: &'static str,
    /// Targets reached with a stable rest after its failure.
    pub stable: usize,
    /// Targets reached at best with a neutral rest.
    pub neutral: usize,
    /// Targets reached only unstably.
    pub unstable_only: usize,
    /// Targets not reached.
    pub none: usize,
    /// `stable` over the targets the healthy arm reaches (0 when it reaches none).
    pub kept: f64,
    /// Targets whose answer was not complete.
    pub incomplete: usize,
}

/// A task study: every target's verdicts and the summary.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TaskStudy {
    /// The arm's name.
    pub arm: String,
    /// Its joints.
    pub dof: usize,
    /// Whether limits and stops were ignored.
    pub ignore_limits: bool,
    /// The failure rates, when given.
    pub rates: Option<Vec<f64>>,
    /// Targets the healthy arm reaches.
    pub healthy_reached: usize,
    /// Per studied joint.
    pub shares: Vec<JointShare>,
    /// The joint whose failure keeps the fewest targets with a stable or neutral rest (one gravity
    /// does not move the joint from; the first of equals), as the report chooses its worst joint.
    pub worst_joint: Option<usize>,
    /// With rates: the expected share of the targets reachable at the end of the mission (the
    /// mean of the targets' probabilities).
    pub expected_share: Option<f64>,
    /// Every target.
    pub targets: Vec<Target>,
}

/// The study of `targets` (task coordinates: x, y for a planar arm, x, y, z otherwise) for
/// `chain` with limits by `policy` (docs/tasks.md): per target whether the healthy arm reaches
/// it, and for each studied joint whether the arm with that joint swinging freely reaches it
/// with a stable rest, only unstably, or not, with a witness and the method's evidence (the one
/// point solver's policy: complete where the polynomial method, homotopy or the interval search
/// applies). With `rates`, each target's probability `(1 - sum p_k) h + sum_k p_k s_k` (`h`:
/// the healthy arm reaches it; `s_k`: it is reachable stably after joint `k` fails; a joint not
/// studied counts as keeping nothing) and their mean. Targets in parallel; `progress(done,
/// total)`.
///
/// ```
/// use freeswing::task::{TaskOptions, Verdict, study};
/// let arm = freeswing::load("paper-planar", &Default::default())?.chain;
/// let opts = TaskOptions { rates: Some(vec![0.1, 0.1, 0.1]), ..Default::default() };
/// let s = study(&arm, freeswing::LimitPolicy::Respect, &[vec![0.41, -1.01], vec![9.0, 0.0]], &opts, &|_, _| {})?;
/// // docs/conventions.md: joint 2's failure leaves two stable rests at (0.41, -1.01).
/// assert_eq!(s.targets[0].joints[1].verdict, Verdict::Stable);
/// assert!(!s.targets[1].healthy.reachable); // beyond the reach of 3 m
/// # Ok::<(), freeswing::Error>(())
/// ```
pub fn study(
    chain: &Chain,
    policy: LimitPolicy,
    targets: &[Vec<f64>],
    opts: &TaskOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<TaskStudy, Error> {
    let dof = chain.dof();
    if targets.is_empty() {
        return Err(TaskError::NoTargets.into());
    }
    if targets.len() > MAX_TARGETS {
        return Err(TaskError::TooManyTargets(targets.len()).into());
    }
    let rows = chain.task_rows().count();
    for (i, t) in targets.iter().enumerate() {
        if t.len() != rows || t.iter().any(|v| !v.is_finite()) {
            return Err(TaskError::BadTarget {
                index: i + 1,
                point: t.clone(),
                rows,
            }
            .into());
        }
    }
    let joints = match &opts.joints {
        None => (1..=dof).collect::<Vec<_>>(),
        Some(j) => {
            let mut sorted = j.clone();
            sorted.sort_unstable();
            sorted.dedup();
            if j.is_empty() || sorted.len() != j.len() || j.iter().any(|&k| k == 0 || k > dof) {
                return Err(TaskError::BadJoints {
                    joints: j.clone(),
                    dof,
                }
                .into());
            }
            j.clone()
        }
    };
    if let Some(r) = &opts.rates {
        let sum: f64 = r.iter().sum();
        if r.len() != dof
            || r.iter()
                .any(|p| !(p.is_finite() && (0.0..=1.0).contains(p)))
            || sum > 1.0 + 1e-12
        {
            return Err(TaskError::BadRates {
                rates: r.clone(),
                dof,
            }
            .into());
        }
    }
    opts.numeric.validate()?;
    let failures: Vec<Failure<'_>> = joints
        .iter()
        .map(|&k| Failure::with_policy(chain, chain.joint_number(k)?, policy))
        .collect::<Result<_, _>>()?;
    let solvers: Vec<PointSolver<'_>> = failures
        .iter()
        .map(|f| PointSolver::new(f, MethodChoice::Automatic, opts.numeric.clone()))
        .collect();
    let done = AtomicUsize::new(0);
    let total = targets.len();
    let out: Vec<Target> = targets
        .par_iter()
        .enumerate()
        .map(|(i, p)| {
            let seed = opts.numeric.seed.wrapping_add(i as u64);
            // Where the numeric solver answers a failure (a redundant arm), the healthy arm is
            // searched first: a target it is not found to reach is not searched again for each
            // failure (a rest is a configuration of the healthy arm, and the healthy search is
            // the wider one).
            let searched = if solvers.iter().any(|s| s.method() == Method::Numeric) {
                Some(healthy_verdict(chain, policy, p, &[], opts.numeric.seed)?)
            } else {
                None
            };
            let unreached = searched.as_ref().filter(|h| !h.reachable);
            let mut verdicts = Vec::with_capacity(solvers.len());
            for (s, &k) in solvers.iter().zip(&joints) {
                if let (Method::Numeric, Some(h)) = (s.method(), unreached) {
                    verdicts.push(JointVerdict {
                        joint: k,
                        mode: "free",
                        verdict: Verdict::None,
                        witness: None,
                        method: "healthy_search",
                        complete: h.evidence == "beyond_reach",
                    });
                    continue;
                }
                let found = s.solve_with_seed(p, seed)?;
                let verdict = Verdict::of(&found);
                let witness = found
                    .rests
                    .iter()
                    .find(|r| r.stability == freeswing_gravity::Stability::Stable)
                    .or(found.rests.first())
                    .map(|r| r.q.clone());
                verdicts.push(JointVerdict {
                    joint: k,
                    mode: "free",
                    verdict,
                    witness,
                    method: found.method.as_str(),
                    complete: found.complete && found.method != Method::Numeric,
                });
            }
            let healthy = match searched {
                Some(h) if h.reachable || unreached.is_some() => h,
                _ => healthy_verdict(chain, policy, p, &verdicts, opts.numeric.seed)?,
            };
            let probability = opts.rates.as_ref().map(|r| {
                let h = f64::from(u8::from(healthy.reachable));
                let none: f64 = 1.0 - r.iter().sum::<f64>();
                let kept: f64 = verdicts
                    .iter()
                    .filter(|v| v.verdict == Verdict::Stable)
                    .map(|v| r[v.joint - 1])
                    .sum();
                none.max(0.0) * h + kept
            });
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
            Ok(Target {
                point: p.clone(),
                healthy,
                joints: verdicts,
                probability,
            })
        })
        .collect::<Result<_, Error>>()?;
    let healthy_reached = out.iter().filter(|t| t.healthy.reachable).count();
    let shares: Vec<JointShare> = joints
        .iter()
        .enumerate()
        .map(|(c, &k)| {
            let count = |v: Verdict| out.iter().filter(|t| t.joints[c].verdict == v).count();
            let stable = count(Verdict::Stable);
            JointShare {
                joint: k,
                mode: "free",
                stable,
                neutral: count(Verdict::Neutral),
                unstable_only: count(Verdict::UnstableOnly),
                none: count(Verdict::None),
                kept: if healthy_reached > 0 {
                    stable as f64 / healthy_reached as f64
                } else {
                    0.0
                },
                incomplete: out.iter().filter(|t| !t.joints[c].complete).count(),
            }
        })
        .collect();
    let worst_joint = shares
        .iter()
        .fold(None, |w: Option<&JointShare>, s| match w {
            Some(w) if w.stable + w.neutral <= s.stable + s.neutral => Some(w),
            _ => Some(s),
        })
        .map(|s| s.joint);
    let expected_share = opts
        .rates
        .as_ref()
        .map(|_| out.iter().filter_map(|t| t.probability).sum::<f64>() / out.len() as f64);
    Ok(TaskStudy {
        arm: chain.name().to_string(),
        dof,
        ignore_limits: policy == LimitPolicy::Ignore,
        rates: opts.rates.clone(),
        healthy_reached,
        shares,
        worst_joint,
        expected_share,
        targets: out,
    })
}

/// Whether the healthy arm reaches `p`: a rest of a studied failure that reaches it is a
/// configuration of the healthy arm; beyond the chain's reach nothing does; otherwise Newton's
/// method on the tip from [`HEALTHY_STARTS`] seeded starts within the limits.
fn healthy_verdict(
    chain: &Chain,
    policy: LimitPolicy,
    p: &[f64],
    verdicts: &[JointVerdict],
    seed: u64,
) -> Result<HealthyVerdict, Error> {
    if let Some(v) = verdicts.iter().find(|v| v.witness.is_some()) {
        return Ok(HealthyVerdict {
            reachable: true,
            witness: v.witness.clone(),
            evidence: "rest",
        });
    }
    if let Some(reach) = chain.reach() {
        let d2: f64 = p.iter().map(|v| v * v).sum();
        let bound = reach * (1.0 + 1e-9) + 1e-12;
        if d2 > bound * bound {
            return Ok(HealthyVerdict {
                reachable: false,
                witness: None,
                evidence: "beyond_reach",
            });
        }
    }
    // Any joint's failure gives the limits in force (each joint's own limits, by the policy):
    // the first joint whose limits leave it travel (one whose limits coincide is refused as a
    // failed joint).
    let not_found = HealthyVerdict {
        reachable: false,
        witness: None,
        evidence: "not_found",
    };
    let Some(failure) = chain
        .joint_indices()
        .find_map(|j| Failure::with_policy(chain, j, policy).ok())
    else {
        // Every joint's limits coincide: nothing moves.
        return Ok(not_found);
    };
    let task = chain.task_rows();
    let rows = task.count();
    let scale = chain.length_scale().max(1e-9);
    let mut kin = Kinematics::new(chain);
    let mut rng = SplitMix64::new(seed ^ 0x7461_736b);
    let limits: Vec<Option<(f64, f64)>> = (0..chain.dof())
        .map(|j| {
            failure
                .limits(JointIndex::new(j))
                .map(|l| (l.lower, l.upper))
        })
        .collect();
    for _ in 0..HEALTHY_STARTS {
        let mut q = freeswing_rests::starts::random_configuration(&failure, &mut rng);
        for _ in 0..40 {
            kin.update(&q)?;
            let tip = kin.tip();
            let f = crate::nalgebra::DVector::from_fn(rows, |r, _| tip[r] - p[r]);
            if f.amax() <= 1e-10 * scale {
                return Ok(HealthyVerdict {
                    reachable: true,
                    witness: Some(q),
                    evidence: "search",
                });
            }
            let jac = kin.jacobian(task);
            let Some(step) = freeswing_rests::newton::min_norm_step(&f, &jac, 0.5) else {
                break;
            };
            for (j, v) in q.iter_mut().enumerate() {
                *v += step[j];
                if let Some((lo, hi)) = limits[j] {
                    *v = v.clamp(lo, hi);
                }
            }
        }
    }
    Ok(not_found)
}

/// The most candidate base poses one placement study takes.
pub const MAX_BASE_POSES: usize = 10_000;

/// Where the arm's base stands in the world (docs/tasks.md): its origin at `(x, y, z)` and its
/// frame turned by `R = Rz(yaw) Ry(pitch) Rx(roll)` (radians). The targets are in the world; the
/// identity pose is the arm's own base frame, in which its gravity is given.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct BasePose {
    /// The base origin, m.
    pub x: f64,
    /// The base origin, m.
    pub y: f64,
    /// The base origin, m.
    pub z: f64,
    /// The turn about the world's z, radians.
    pub yaw: f64,
    /// The turn about y, radians (applied before the yaw).
    pub pitch: f64,
    /// The turn about x, radians (applied first).
    pub roll: f64,
}

impl BasePose {
    fn rotation(&self) -> crate::nalgebra::Rotation3<f64> {
        crate::nalgebra::Rotation3::from_euler_angles(self.roll, self.pitch, self.yaw)
    }
    /// The world point `p` in the base frame: `R^T (p - t)`.
    pub fn to_base(&self, p: &[f64]) -> Vec<f64> {
        let w = crate::Vec3::new(p[0], p[1], p.get(2).copied().unwrap_or(0.0));
        let b = self.rotation().inverse() * (w - crate::Vec3::new(self.x, self.y, self.z));
        [b.x, b.y, b.z][..p.len()].to_vec()
    }
}

/// One candidate base pose's figures ([`place_base`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Candidate {
    /// The pose.
    pub pose: BasePose,
    /// Targets the healthy arm reaches from there.
    pub healthy_reached: usize,
    /// With rates: the expected share of the targets reachable at the end of the mission.
    pub expected_share: Option<f64>,
    /// The worst joint there ([`TaskStudy::worst_joint`]).
    pub worst_joint: Option<usize>,
    /// The worst joint's targets kept with a stable or neutral rest, over all the targets.
    pub worst_share: f64,
    /// Per studied joint.
    pub shares: Vec<JointShare>,
}

/// A base placement study: every candidate's figures, the best, and the best one's full study.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Placement {
    /// Every candidate, in the order given.
    pub candidates: Vec<Candidate>,
    /// The index of the best: the highest expected share (with rates), then the highest worst
    /// joint's share, then the most targets the healthy arm reaches, then the first.
    pub best: usize,
    /// Every candidate's index, best first (ties in the order given).
    pub ranking: Vec<usize>,
    /// The study from the best pose (targets as given, in the world).
    pub study: TaskStudy,
}

/// Ranks the base poses `poses` for the world targets `targets` (docs/tasks.md): from each pose
/// the targets are taken into the base frame (`R^T (p - t)`) and gravity too (`R^T g`, `g` the
/// arm's gravity at the identity pose), and studied as [`study`] does; the best pose has the
/// highest expected share of targets reachable (with rates), then the highest share its worst
/// joint keeps. A planar arm takes poses in its plane only (`z`, `roll` and `pitch` zero).
/// `progress(done, total)` counts targets over every candidate.
///
/// ```
/// use freeswing::task::{BasePose, TaskOptions, place_base};
/// let arm = freeswing::load("paper-planar", &Default::default())?.chain;
/// let targets = vec![vec![4.0, 0.0], vec![4.5, 0.5]];
/// let poses = [BasePose::default(), BasePose { x: 3.0, ..Default::default() }];
/// let p = place_base(&arm, freeswing::LimitPolicy::Respect, &targets, &poses, &TaskOptions::default(), &|_, _| {})?;
/// assert_eq!(p.best, 1); // from x = 3 the targets are within reach
/// # Ok::<(), freeswing::Error>(())
/// ```
pub fn place_base(
    chain: &Chain,
    policy: LimitPolicy,
    targets: &[Vec<f64>],
    poses: &[BasePose],
    opts: &TaskOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Placement, Error> {
    if poses.is_empty() || poses.len() > MAX_BASE_POSES {
        return Err(TaskError::BasePoses(poses.len()).into());
    }
    let planar = chain.task_rows().count() == 2;
    for (i, pose) in poses.iter().enumerate() {
        let values = [pose.x, pose.y, pose.z, pose.yaw, pose.pitch, pose.roll];
        if values.iter().any(|v| !v.is_finite())
            || (planar && (pose.z != 0.0 || pose.pitch != 0.0 || pose.roll != 0.0))
        {
            return Err(TaskError::BadPose {
                index: i + 1,
                pose: *pose,
            }
            .into());
        }
    }
    let mut studies = Vec::with_capacity(poses.len());
    for (i, pose) in poses.iter().enumerate() {
        let g = pose.rotation().inverse() * chain.gravity();
        let moved = chain.clone().with_gravity(g)?;
        let local: Vec<Vec<f64>> = targets
            .iter()
            .map(|p| {
                if p.len() == chain.task_rows().count() {
                    pose.to_base(p)
                } else {
                    p.clone()
                }
            })
            .collect();
        let total = poses.len() * targets.len();
        let mut s = study(&moved, policy, &local, opts, &|d, _| {
            progress(i * targets.len() + d, total)
        })?;
        for (t, w) in s.targets.iter_mut().zip(targets) {
            t.point = w.clone();
        }
        studies.push(s);
    }
    let candidates: Vec<Candidate> = poses
        .iter()
        .zip(&studies)
        .map(|(pose, s)| {
            let worst = s
                .worst_joint
                .and_then(|w| s.shares.iter().find(|j| j.joint == w));
            Candidate {
                pose: *pose,
                healthy_reached: s.healthy_reached,
                expected_share: s.expected_share,
                worst_joint: s.worst_joint,
                worst_share: worst.map_or(0.0, |j| {
                    (j.stable + j.neutral) as f64 / s.targets.len() as f64
                }),
                shares: s.shares.clone(),
            }
        })
        .collect();
    let key = |c: &Candidate| {
        (
            c.expected_share.unwrap_or(0.0),
            c.worst_share,
            c.healthy_reached as f64,
        )
    };
    let mut ranking: Vec<usize> = (0..candidates.len()).collect();
    ranking.sort_by(|&a, &b| {
        key(&candidates[b])
            .partial_cmp(&key(&candidates[a]))
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    let best = ranking[0];
    let study = studies.swap_remove(best);
    Ok(Placement {
        candidates,
        best,
        ranking,
        study,
    })
}
