//! Predictor-corrector continuation of boundary curves (the paper's Section 3 and 4.A.2): start
//! points from seeded random configurations, an Euler predictor along the tangent (the null
//! vector of the stacked gradients, eqs. 46 and 48, oriented consistently), a Newton corrector back
//! onto the curve (the paper's feedback correction), step control by the corrector's behaviour and
//! a bound on the chord in tip space, closure detection, and a status for every curve.

use crate::error::TraceError;
use crate::extremes::{Extreme, ExtremeOptions, extremes};
use crate::plane::Plane;
use crate::system::{CurveKind, Family, Held, ReleaseMeasures, System, null_vector};
use freeswing_gravity::Stability;
use freeswing_model::OptionProblem;
use freeswing_model::{Failure, JointIndex, Level, RestKind};
use freeswing_polyroot::rng::SplitMix64;
use freeswing_rests::newton;
use freeswing_rests::starts::random_configuration;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

mod ends;
mod follow;
mod joining;
mod seeding;

use ends::*;
use follow::*;
use joining::*;
use seeding::*;

/// Reports work done: called with (steps done, steps in all), possibly from several threads,
/// after each step and, where steps run in parallel, before each as well. A caller that must
/// stop the work early (the Python bindings, on Ctrl-C) may unwind from it: the computation
/// holds no shared state an unwinding leaves broken, and it ends once the steps under way end.
pub type ProgressFn<'a> = dyn Fn(usize, usize) + Sync + 'a;

/// How a traced curve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CurveStatus {
    /// It returned to its start.
    Closed,
    /// An actuated joint reached one of its limits: the curve meets a joint-limit (or
    /// stop-limit) curve there.
    JointLimit,
    /// The failed joint reached one of its stops: the curve meets a release or stop curve.
    Stop,
    /// On a stop, the torque stopped pushing the joint into it: the curve meets a release curve.
    Release,
    /// The step budget ran out.
    BudgetSpent,
    /// The corrector failed at the smallest step.
    Lost,
}

impl CurveStatus {
    /// `"closed"`, `"joint_limit"`, `"stop"`, `"release"`, `"budget_spent"` or `"lost"`.
    pub fn as_str(self) -> &'static str {
        match self {
            CurveStatus::Closed => "closed",
            CurveStatus::JointLimit => "joint_limit",
            CurveStatus::Stop => "stop",
            CurveStatus::Release => "release",
            CurveStatus::BudgetSpent => "budget_spent",
            CurveStatus::Lost => "lost",
        }
    }

    /// Whether the curve ended on a limit of the model (a joint limit, a stop, a release): it
    /// ends where it meets another curve, as it should.
    pub fn meets_limit(self) -> bool {
        matches!(
            self,
            CurveStatus::JointLimit | CurveStatus::Stop | CurveStatus::Release
        )
    }
}

/// One point of a traced curve.
#[derive(Clone, Debug, PartialEq)]
pub struct TracePoint {
    /// Joint values (revolute ones wrapped to `[-pi, pi)`, or within their limits where limits
    /// are in force).
    pub q: Vec<f64>,
    /// The tip in the base frame.
    pub tip: [f64; 3],
    /// Whether the number of stable rests changes across the curve here: the rests that appear
    /// or vanish on crossing it include stable ones. On a fold, a joint-limit or a stability
    /// curve, the free rest on the curve is stable (eq. 24); stop and stop-limit curves always
    /// (stop rests are stable); a release curve where its free rest is unstable (a stop rest and
    /// that free rest appear together; where the free rest is stable, the stop rest turns into
    /// it and no count changes).
    pub stable: bool,
}

/// An actuated joint held at one of its limits along a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AtLimit {
    /// The joint.
    pub joint: JointIndex,
    /// The limit it is held at.
    pub value: f64,
}

/// One traced curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Which kind of boundary.
    pub kind: CurveKind,
    /// How the failed joint rests along it: free, or on a stop (stop, stop-limit and release
    /// curves).
    pub rest: RestKind,
    /// The torque level of its torque equation ([`Level::Free`] for a free-swinging joint);
    /// `None` for stop, stop-limit and neutral curves, which have none.
    pub level: Option<Level>,
    /// `tau_K` at that level (0, `+T` or `-T`).
    pub torque: Option<f64>,
    /// The actuated joints held at a limit (joint-limit and stop-limit curves, and curves of any
    /// kind found from an extreme of the tip with several joints at limits), by joint.
    pub at_limits: Vec<AtLimit>,
    /// How it ended: the worse of its two ends ([`Curve::ends`]).
    pub status: CurveStatus,
    /// How each end ended (both [`CurveStatus::Closed`] for a closed curve).
    pub ends: [CurveStatus; 2],
    /// At an end where an actuated joint reached a limit ([`CurveStatus::JointLimit`]): that
    /// joint and limit. The curve meets there the curve of the same kind with that joint held
    /// too, which the tracer follows from this end (`FoundBy::ends`).
    pub end_limits: [Option<AtLimit>; 2],
    /// How many starts converged onto it (random and aimed: [`Curve::found_by`]).
    pub starts: usize,
    /// How it was found: how many random starts and how many extremes of the tip
    /// ([`crate::extremes`]) converged onto it.
    pub found_by: FoundBy,
    /// Its points, in order.
    pub points: Vec<TracePoint>,
}

/// How a curve was found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FoundBy {
    /// Random starts that converged onto it.
    pub random: usize,
    /// Extremes of the tip over the rests in the slice (aimed starts) that converged onto it.
    pub extremes: usize,
    /// Ends of other curves at a joint limit ([`Curve::end_limits`]) that converged onto it.
    pub ends: usize,
    /// Points of curves with one more joint held where that joint's limit releases (the
    /// boundary leaves the limit there and continues on this curve; for a joint that keeps the
    /// tip in place, such a point with the joint turned to where `tau_K` stops changing with
    /// it) that converged onto it.
    pub releases: usize,
    /// Points of folds where their rests change stability (a stability curve crosses or ends
    /// on the fold there) that converged onto it.
    pub fold_crossings: usize,
}

/// Where a start came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Seed {
    Random,
    Extreme,
    End,
    Release,
    FoldCrossing,
}

impl FoundBy {
    fn one(seed: Seed) -> FoundBy {
        let mut f = FoundBy::default();
        f.add(seed);
        f
    }

    fn add(&mut self, seed: Seed) {
        match seed {
            Seed::Random => self.random += 1,
            Seed::Extreme => self.extremes += 1,
            Seed::End => self.ends += 1,
            Seed::Release => self.releases += 1,
            Seed::FoldCrossing => self.fold_crossings += 1,
        }
    }
}

impl Curve {
    /// Whether it closed on itself.
    pub fn closed(&self) -> bool {
        self.status == CurveStatus::Closed
    }
}

/// Choices for a trace.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceOptions {
    /// Random starting configurations per curve kind.
    pub starts: usize,
    /// Seed of the starting configurations.
    pub seed: u64,
    /// Most continuation steps per curve (each direction).
    pub max_steps: usize,
    /// Largest step along the curve in joint space (radians or metres).
    pub max_step: f64,
    /// Largest tip movement per step, as a fraction of the reach.
    pub max_tip_step: f64,
    /// Which kinds of curves to trace.
    pub kinds: Vec<CurveKind>,
    /// Starts aimed at the boundary: extremes of the tip over the rests in the slice
    /// ([`crate::extremes()`]), each a start for the families it lies on; `None` for random
    /// starts only.
    pub extremes: Option<ExtremeOptions>,
}

/// The most random starts per curve kind and torque level a trace accepts.
pub const MAX_TRACE_STARTS: usize = 100_000;
/// The most continuation steps per curve and direction a trace accepts.
pub const MAX_TRACE_STEPS: usize = 1_000_000;

fn bad(option: &'static str) -> impl FnOnce(OptionProblem) -> TraceError {
    move |problem| TraceError::BadOption { option, problem }
}

impl TraceOptions {
    /// Checks every choice: `starts` in 1..=[`MAX_TRACE_STARTS`], `max_steps` in
    /// 1..=[`MAX_TRACE_STEPS`], positive finite step bounds, at least one kind of curve.
    pub fn validate(&self) -> Result<(), TraceError> {
        OptionProblem::count(self.starts, 1, MAX_TRACE_STARTS).map_err(bad("starts"))?;
        OptionProblem::count(self.max_steps, 1, MAX_TRACE_STEPS).map_err(bad("max_steps"))?;
        OptionProblem::positive(self.max_step).map_err(bad("max_step"))?;
        OptionProblem::positive(self.max_tip_step).map_err(bad("max_tip_step"))?;
        if self.kinds.is_empty() {
            return Err(bad("kinds")(OptionProblem::Empty {
                needs: "a kind of curve to trace",
            }));
        }
        if let Some(e) = &self.extremes {
            e.validate()?;
        }
        Ok(())
    }
}

/// Runs per direction, level and rest set of the extreme search that aims a default trace's
/// starts: twice [`ExtremeOptions::default`]'s three. With three, one corner extreme of the iiwa
/// (joint 4 failed, slice x = 0.3: joints 1 and 2 on their limits) was found by one seed in four
/// and missed by the trace; with six, every extreme of an 18-slice sweep (Panda and iiwa, joints
/// 2 to 4, slices z = 0.2, z = 0.5, x = 0.3) is traced, for 6-14 % more trace time.
pub const TRACE_EXTREME_STARTS: usize = 6;

impl Default for TraceOptions {
    /// 64 starts per family, seed 1, 20,000 steps, steps of 0.05 in joint space and 1% of the
    /// reach at the tip, every kind of curve ([`CurveKind::ALL`]; the kinds of limits and stops
    /// have no curves on an arm without limits), aimed starts from the extremes of
    /// [`ExtremeOptions::default`] with [`TRACE_EXTREME_STARTS`] runs per direction.
    fn default() -> Self {
        TraceOptions {
            starts: 64,
            seed: 1,
            max_steps: 20_000,
            max_step: 0.05,
            max_tip_step: 0.01,
            kinds: CurveKind::ALL.to_vec(),
            extremes: Some(ExtremeOptions {
                starts: TRACE_EXTREME_STARTS,
                ..ExtremeOptions::default()
            }),
        }
    }
}

/// A whole trace: every curve found, with how many starts were tried and converged, and what it
/// was traced for.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// The arm's fingerprint ([`freeswing_model::Chain::fingerprint`]).
    pub fingerprint: freeswing_model::Fingerprint,
    /// The failed joint.
    pub failed_joint: JointIndex,
    /// The failure's torque bound.
    pub torque_bound: f64,
    /// Whether the failure's limits and stops were in force.
    pub limit_policy: freeswing_model::LimitPolicy,
    /// The slice plane (spatial arms).
    pub plane: Option<Plane>,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Starts tried.
    pub starts_tried: usize,
    /// Starts whose corrector converged onto a curve.
    pub starts_converged: usize,
}

/// Traces the boundary curves of `failure` (in the slice `plane` for a spatial arm; none for a
/// planar one): for each family of curves ([`CurveKind`]: per torque level of the failure
/// ([`Failure::levels`]) its folds, stability changes and joint-limit curves; per stop of the
/// failed joint its stop, stop-limit and release curves) of the kinds in `opts.kinds`, every
/// curve that `opts.starts` seeded starts find. Curves end where they leave their family's
/// domain (a limit, a stop, a release) with that status. Refused: options out of their ranges
/// ([`TraceOptions::validate`]), a missing or superfluous slice, too few joints.
///
/// ```
/// use freeswing_model::{Failure, embedded};
/// use freeswing_trace::{CurveKind, TraceOptions, trace};
/// let arm = embedded::load("paper-planar")?;
/// let failure = Failure::from_number(&arm, 2)?;
/// let opts = TraceOptions { starts: 8, kinds: vec![CurveKind::Fold], ..Default::default() };
/// let t = trace(&failure, None, &opts)?;
/// assert!(!t.curves.is_empty());
/// assert!(t.curves.iter().all(|c| c.closed()));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn trace(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    opts: &TraceOptions,
) -> Result<Trace, TraceError> {
    trace_with_progress(failure, plane, opts, &|_, _| {})
}

/// [`trace`], reporting progress: `progress(starts done, starts in all)` after every start.
pub fn trace_with_progress(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    opts: &TraceOptions,
    progress: &ProgressFn<'_>,
) -> Result<Trace, TraceError> {
    failure.require_pointwise("the tracer")?;
    opts.validate()?;
    let chain = failure.chain();
    let n = chain.dof();
    let m = failure.task().count();
    let plane = Plane::check_for(failure, plane)?;
    let sliced = plane.is_some();
    if n < m + usize::from(sliced) {
        return Err(TraceError::TooFewJoints {
            dof: n,
            task_dim: m,
            sliced,
        });
    }
    if failure.bears_no_torque() {
        return Err(TraceError::NoTorque {
            joint: failure.joint().number(),
        });
    }
    let aimed = match &opts.extremes {
        Some(e) => extremes(failure, plane, e)?,
        None => Vec::new(),
    };
    let listed = families(failure, &opts.kinds);
    let turning = turning_joint(failure, plane);
    let random = listed.len();
    let mut families = listed;
    let more = aimed_families(failure, &opts.kinds, &families, &aimed);
    families.extend(more);
    // Round 0: random starts for the listed families, extremes for the families they lie on
    // (the families only extremes found get only those). Later rounds: from every curve end at
    // a joint limit, the family with that joint held too, so that curves meeting there join.
    let mut traced: Vec<(Family, Vec<Curve>)> = Vec::new();
    let mut jobs: Vec<Job> = families
        .into_iter()
        .enumerate()
        .map(|(i, family)| {
            let seeds = aimed
                .iter()
                .filter(|e| lies_on(&family, e, failure.joint()))
                .map(|e| (e.q.clone(), Seed::Extreme))
                .collect();
            let random = if i >= random {
                0
            } else if family.limits.is_empty() {
                opts.starts
            } else {
                // Curves with a joint at a limit are mostly reached from the ends of the curves
                // they meet and from extremes; random starts find the closed ones.
                opts.starts.div_ceil(LIMIT_START_SHARE)
            };
            Job {
                family,
                random,
                seeds,
                known: Vec::new(),
            }
        })
        .collect();
    let tried = AtomicUsize::new(0);
    let mut total = 0;
    let mut converged = 0;
    for round in 0..=MAX_JOIN_ROUNDS {
        if jobs.is_empty() {
            break;
        }
        total += jobs.iter().map(|j| j.random + j.seeds.len()).sum::<usize>();
        let total_now = total;
        // Families are independent: traced in parallel, gathered in order (the result does not
        // depend on the number of threads).
        let done = jobs
            .into_par_iter()
            .map(|job| {
                run_job(failure, plane, job, opts, &|| {
                    progress(tried.fetch_add(1, Ordering::Relaxed), total_now)
                })
            })
            .collect::<Result<Vec<_>, TraceError>>()?;
        let mut fresh: Vec<(usize, usize)> = Vec::new();
        for (family, curves, new_from, n) in done {
            converged += n;
            let at = match traced.iter().position(|(f, _)| same_family(f, &family)) {
                Some(at) => {
                    traced[at].1 = curves;
                    at
                }
                None => {
                    traced.push((family, curves));
                    traced.len() - 1
                }
            };
            fresh.extend((new_from..traced[at].1.len()).map(|c| (at, c)));
        }
        if round == MAX_JOIN_ROUNDS || traced.len() >= MAX_FAMILIES {
            break;
        }
        jobs = joining_jobs(failure, plane, &opts.kinds, &mut traced, &fresh, turning)?;
    }
    let curves: Vec<Curve> = traced.into_iter().flat_map(|(_, c)| c).collect();
    let tried = tried.into_inner();
    progress(total, total);
    Ok(Trace {
        fingerprint: failure.chain().fingerprint(),
        failed_joint: failure.joint(),
        torque_bound: failure.torque_bound(),
        limit_policy: failure.limit_policy(),
        plane,
        curves,
        starts_tried: tried,
        starts_converged: converged,
    })
}
