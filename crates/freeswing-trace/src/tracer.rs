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
use freeswing_model::{Failure, JointIndex, Level, RestKind};
use freeswing_polyroot::rng::SplitMix64;
use freeswing_rests::newton;
use freeswing_rests::starts::random_configuration;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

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
    /// too, which the tracer follows from this end ([`FoundBy::ends`]).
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
}

/// Where a start came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Seed {
    Random,
    Extreme,
    End,
    Release,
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

fn bad(option: &'static str, problem: String) -> TraceError {
    TraceError::BadOption { option, problem }
}

impl TraceOptions {
    /// Checks every choice: `starts` in 1..=[`MAX_TRACE_STARTS`], `max_steps` in
    /// 1..=[`MAX_TRACE_STEPS`], positive finite step bounds, at least one kind of curve.
    pub fn validate(&self) -> Result<(), TraceError> {
        if !(1..=MAX_TRACE_STARTS).contains(&self.starts) {
            return Err(bad(
                "starts",
                format!("{}: give 1 to {MAX_TRACE_STARTS}", self.starts),
            ));
        }
        if !(1..=MAX_TRACE_STEPS).contains(&self.max_steps) {
            return Err(bad(
                "max_steps",
                format!("{}: give 1 to {MAX_TRACE_STEPS}", self.max_steps),
            ));
        }
        for (name, v) in [
            ("max_step", self.max_step),
            ("max_tip_step", self.max_tip_step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(name, format!("{v}: give a positive finite number")));
            }
        }
        if self.kinds.is_empty() {
            return Err(bad("kinds", "no kind of curve to trace".into()));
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

/// Converged when every equation is within `CONVERGED` of its level set, measured as
/// `|f_i| / |grad f_i|` (a distance in joint space).
const CONVERGED: f64 = 1e-12;

struct Corrected {
    x: DVector<f64>,
    df: DMatrix<f64>,
    iterations: usize,
}

/// Newton's method with minimum-norm steps for the underdetermined system `F(x) = 0`.
fn correct(
    sys: &mut System<'_>,
    x0: &DVector<f64>,
    max_iter: usize,
    max_move: f64,
) -> Result<Option<Corrected>, TraceError> {
    let mut x = x0.clone();
    for it in 0..=max_iter {
        let (f, df) = sys.eval(&x)?;
        let worst = newton::distance(f, df);
        if worst <= CONVERGED {
            return Ok(Some(Corrected {
                x,
                df: df.clone(),
                iterations: it,
            }));
        }
        if it == max_iter || !worst.is_finite() {
            return Ok(None);
        }
        if !newton::min_norm_step_into(f, df, max_move, &mut x) {
            return Ok(None);
        }
    }
    Ok(None)
}

/// The unit tangent nearest the previous one `prev`: `prev` projected onto the null space of
/// `DF` (one solve with the Gram matrix, where the signed minors of [`null_vector`] take `d`
/// determinants), falling back to the minors when the projection is short (the tangent turned
/// by more than about 85 degrees, which the step control then rejects anyway).
fn tangent_near(df: &DMatrix<f64>, prev: &DVector<f64>) -> Option<DVector<f64>> {
    let mut y = df * prev;
    let projected = newton::gram_solve(df, y.as_mut_slice()).then(|| prev - df.transpose() * y);
    match projected {
        Some(v) if v.norm() > 0.1 && v.norm().is_finite() => {
            let n = v.norm();
            Some(v / n)
        }
        _ => unit_tangent(df).map(|t| if t.dot(prev) < 0.0 { -t } else { t }),
    }
}

fn unit_tangent(df: &DMatrix<f64>) -> Option<DVector<f64>> {
    let t = null_vector(df);
    let n = t.norm();
    (n > 0.0 && n.is_finite()).then(|| t / n)
}

fn point(sys: &mut System<'_>, x: &DVector<f64>) -> Result<TracePoint, TraceError> {
    sys.set(x)?;
    let tip = *sys.ws.gravity().kinematics().tip();
    let stability = sys.ws.stability().stability;
    let stable = match sys.family.kind {
        CurveKind::Stop | CurveKind::StopLimit | CurveKind::Stability | CurveKind::Neutral => true,
        CurveKind::Release => stability == Stability::Unstable,
        _ => stability == Stability::Stable,
    };
    let mut q = reported(sys.ws.failure(), sys.ws.q());
    for h in sys.family.held() {
        q[h.joint] = h.value;
    }
    Ok(TracePoint {
        q,
        tip: [tip.x, tip.y, tip.z],
        stable,
    })
}

/// Joint values as reported: within the limits in force where they are (to rounding), wrapped
/// where periodic otherwise.
fn reported(failure: &Failure<'_>, q: &[f64]) -> Vec<f64> {
    q.iter()
        .zip(failure.chain().joints())
        .enumerate()
        .map(|(i, (v, j))| {
            let periodic = j.is_periodic();
            failure
                .limits(JointIndex::new(i))
                .and_then(|l| l.representative(*v, periodic, false))
                .unwrap_or(if periodic {
                    freeswing_model::wrap_angle(*v)
                } else {
                    *v
                })
        })
        .collect()
}

/// How a curve left its family's domain: the status, and for [`CurveStatus::JointLimit`] the
/// joint and the limit it reached.
#[derive(Clone, Copy, Debug)]
struct Exit {
    status: CurveStatus,
    limit: Option<Held>,
}

impl Exit {
    fn plain(status: CurveStatus) -> Exit {
        Exit {
            status,
            limit: None,
        }
    }
}

/// The limit of `l` that `q` went past: the nearer one (over whole turns for a periodic joint).
fn passed_limit(l: &freeswing_model::Limits, q: f64, periodic: bool) -> f64 {
    let gap = |v: f64| {
        if periodic {
            freeswing_model::wrap_angle(q - v).abs()
        } else {
            (q - v).abs()
        }
    };
    if gap(l.lower) <= gap(l.upper) {
        l.lower
    } else {
        l.upper
    }
}

/// Where the configuration at the current workspace leaves the domain of its family, and how:
/// an actuated joint not held outside its limits, the failed joint of a free rest on or past a
/// stop, a stop rest that gravity pulls off its stop. `None` inside.
fn outside(sys: &System<'_>) -> Option<Exit> {
    let failure = sys.ws.failure();
    let q = sys.ws.q();
    let k = failure.joint().get();
    let family = &sys.family;
    for (i, joint) in failure.chain().joints().iter().enumerate() {
        if i == k || family.held().any(|h| h.joint == i) {
            continue;
        }
        if let Some(l) = failure.limits(JointIndex::new(i))
            && l.representative(q[i], joint.is_periodic(), false).is_none()
        {
            return Some(Exit {
                status: CurveStatus::JointLimit,
                limit: Some(Held {
                    joint: i,
                    value: passed_limit(l, q[i], joint.is_periodic()),
                }),
            });
        }
    }
    let periodic = failure.chain().joints()[k].is_periodic();
    match family.rest {
        RestKind::Free => {
            if let Some(l) = failure.stops()
                && l.representative(q[k], periodic, true).is_none()
            {
                return Some(Exit::plain(CurveStatus::Stop));
            }
        }
        rest => {
            if family.level.is_none() && !failure.torque_holds(rest, sys.ws.tau()) {
                return Some(Exit::plain(CurveStatus::Release));
            }
        }
    }
    None
}

/// The tip at the joint values of `x`.
fn tip_at(sys: &mut System<'_>, x: &DVector<f64>) -> Result<freeswing_model::Vec3, TraceError> {
    sys.set(x)?;
    Ok(*sys.ws.gravity().kinematics().tip())
}

/// Follows the curve from `x0` along `t0`; returns the points after `x0` and how it ended.
fn follow(
    sys: &mut System<'_>,
    x0: &DVector<f64>,
    t0: &DVector<f64>,
    opts: &TraceOptions,
    reach: f64,
) -> Result<(Vec<DVector<f64>>, Exit), TraceError> {
    let n = sys.dof();
    let chain = sys.chain();
    let start_q: Vec<f64> = x0.rows(0, n).iter().copied().collect();
    let reach_scale = reach;
    let mut x = x0.clone();
    let mut t = t0.clone();
    let mut h = opts.max_step / 4.0;
    let h_min = 1e-9;
    let mut out = Vec::new();
    let mut tip = tip_at(sys, x0)?;
    let mut travelled = 0.0;
    let mut jumped = false;
    let mut slow = 0;
    for _ in 0..opts.max_steps {
        let mut pred = &x + &t * h;
        // Near a branch point (where a fold meets the healthy arm's own singularity, for
        // example) the corrector slows down and the tangent swings: there a longer step over the
        // point is tried once, with a looser check, before the curve counts as lost. For the
        // extended system the null vector is taken afresh at the predicted configuration (at the
        // branch point it turns within a plane, so extrapolating it is no guide).
        let (max_iter, max_turn) = if jumped { (12, 0.5) } else { (4, 0.9) };
        if jumped && sys.extended() {
            let qp: Vec<f64> = pred.rows(0, n).iter().copied().collect();
            let mut l = sys.initial_lambda(&qp)?;
            let prev = x.rows(n, l.len()).into_owned();
            if l.dot(&prev) < 0.0 {
                l = -l;
            }
            for i in 0..l.len() {
                pred[n + i] = l[i];
            }
        }
        let c = correct(sys, &pred, max_iter + 2, h.max(opts.max_step / 4.0))?;
        let accepted = match c {
            Some(c) if c.iterations <= max_iter => {
                let tip_new = tip_at(sys, &c.x)?;
                let chord = (tip_new - tip).norm();
                match tangent_near(&c.df, &t) {
                    Some(mut tn)
                        if chord <= opts.max_tip_step * reach * if jumped { 4.0 } else { 1.0 } =>
                    {
                        if tn.dot(&t) < 0.0 {
                            tn = -tn;
                        }
                        // Too sharp a turn: the step skipped part of the curve.
                        if tn.dot(&t) < max_turn {
                            None
                        } else {
                            Some((c.x, tn, tip_new, c.iterations, chord))
                        }
                    }
                    _ => None,
                }
            }
            _ => None,
        };
        let Some((xn, tn, tip_new, iterations, _chord)) = accepted else {
            if jumped {
                return Ok((out, Exit::plain(CurveStatus::Lost)));
            }
            h /= 2.0;
            if h < h_min {
                jumped = true;
                h = opts.max_step / 2.0;
            }
            continue;
        };
        jumped = false;
        let qn: Vec<f64> = xn.rows(0, n).iter().copied().collect();
        sys.set(&xn)?;
        if let Some(exit) = outside(sys) {
            // End on the limit itself, not a step before it.
            if let Some(last) = refine_end(sys, &x, &t, h, opts, reach_scale)? {
                out.push(last);
            }
            return Ok((out, exit));
        }
        travelled += h;
        // Closed: back within one step of the start after having gone somewhere.
        let back = chain.configuration_distance(&qn, &start_q);
        x = xn;
        t = tn;
        tip = tip_new;
        out.push(x.clone());
        if travelled > 4.0 * opts.max_step && back < 1.5 * h.max(opts.max_step / 4.0) {
            return Ok((out, Exit::plain(CurveStatus::Closed)));
        }
        if iterations <= 2 {
            h = (h * 1.5).min(opts.max_step);
        }
        // Stalled: a long run of tiny steps means the curve runs into a set where its
        // equations are degenerate (where J itself loses rank along a whole set, say, as when
        // two roll axes line up); it counts as lost there rather than spending the budget.
        if h < STALL_STEP * opts.max_step {
            slow += 1;
            if slow > STALL_STEPS {
                return Ok((out, Exit::plain(CurveStatus::Lost)));
            }
        } else {
            slow = 0;
        }
    }
    Ok((out, Exit::plain(CurveStatus::BudgetSpent)))
}

/// The last point inside the family's domain between `x` (inside) and the step `h` along `t`
/// that left it, by bisection on the step length; `None` when none is found.
fn refine_end(
    sys: &mut System<'_>,
    x: &DVector<f64>,
    t: &DVector<f64>,
    h: f64,
    opts: &TraceOptions,
    reach: f64,
) -> Result<Option<DVector<f64>>, TraceError> {
    let (mut lo, mut hi) = (0.0, h);
    let mut best = None;
    sys.set(x)?;
    let tip0 = *sys.ws.gravity().kinematics().tip();
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        let pred = x + t * mid;
        let Some(c) = correct(sys, &pred, 8, h.max(opts.max_step / 4.0))? else {
            hi = mid;
            continue;
        };
        sys.set(&c.x)?;
        let tip = *sys.ws.gravity().kinematics().tip();
        if (tip - tip0).norm() > 2.0 * opts.max_tip_step * reach {
            hi = mid;
            continue;
        }
        if outside(sys).is_none() {
            lo = mid;
            best = Some(c.x);
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 {
            break;
        }
    }
    Ok(best)
}

fn random_start(sys: &mut System<'_>, rng: &mut SplitMix64) -> Result<DVector<f64>, TraceError> {
    let q = random_configuration(sys.ws.failure(), rng);
    start_at(sys, &q)
}

/// The families of curves of `failure` for the kinds asked for: per torque level the folds,
/// stability changes and joint-limit curves of free rests; per stop the stop, stop-limit and
/// release curves. Families whose sets are not curves in the task are left out.
fn families(failure: &Failure<'_>, kinds: &[CurveKind]) -> Vec<Family> {
    let n = failure.chain().dof();
    let k = failure.joint().get();
    let wanted = |kind| kinds.contains(&kind);
    let limits: Vec<Held> = (0..n)
        .filter(|&j| j != k)
        .filter_map(|j| failure.limits(JointIndex::new(j)).map(|l| (j, l)))
        .flat_map(|(j, l)| {
            let both = [l.lower, l.upper];
            let values: &[f64] = if l.is_locked() { &both[..1] } else { &both };
            values
                .iter()
                .map(|&value| Held { joint: j, value })
                .collect::<Vec<_>>()
        })
        .collect();
    let mut out = Vec::new();
    if wanted(CurveKind::Neutral) {
        out.extend(Family::new(
            failure,
            CurveKind::Neutral,
            None,
            RestKind::Free,
            Vec::new(),
        ));
    }
    for &level in failure.levels() {
        for kind in [CurveKind::Fold, CurveKind::Stability] {
            if wanted(kind) {
                out.extend(Family::new(
                    failure,
                    kind,
                    Some(level),
                    RestKind::Free,
                    Vec::new(),
                ));
            }
        }
        if wanted(CurveKind::JointLimit) {
            for h in &limits {
                out.extend(Family::new(
                    failure,
                    CurveKind::JointLimit,
                    Some(level),
                    RestKind::Free,
                    vec![*h],
                ));
            }
        }
    }
    for &rest in failure.rests().iter().filter(|r| r.is_stop()) {
        if wanted(CurveKind::Stop) {
            out.extend(Family::new(
                failure,
                CurveKind::Stop,
                None,
                rest,
                Vec::new(),
            ));
        }
        if wanted(CurveKind::StopLimit) {
            for h in &limits {
                out.extend(Family::new(
                    failure,
                    CurveKind::StopLimit,
                    None,
                    rest,
                    vec![*h],
                ));
            }
        }
        if wanted(CurveKind::Release) {
            // The edge of the band next to the stop: tau_K = +T pushes into the lower stop.
            let level = match (rest, failure.is_partial()) {
                (_, false) => Level::Free,
                (RestKind::LowerStop, true) => Level::Upper,
                (_, true) => Level::Lower,
            };
            out.extend(Family::new(
                failure,
                CurveKind::Release,
                Some(level),
                rest,
                Vec::new(),
            ));
        }
    }
    out
}

/// Whether the extreme `e` lies on a curve of `family`: the family's held limits are exactly
/// the extreme's active ones, and it is a stability boundary exactly when the extreme holds the
/// margin at zero (a fold point with nothing active, a point of a joint-limit curve, of the
/// stability boundary, or of a curve where several of these hold together). Extremes with the
/// failed joint on a stop bound stop curves, which are seeded at random.
fn lies_on(family: &Family, e: &Extreme, failed: JointIndex) -> bool {
    let level = if e.neutral { None } else { Some(e.level) };
    if family.rest != RestKind::Free
        || family.level != level
        || e.bounds.iter().any(|b| b.joint == failed)
        || family.kind != extreme_kind(e)
        || family.limits.len() != e.bounds.len()
    {
        return false;
    }
    family.limits.iter().zip(&e.bounds).all(|(h, b)| {
        h.joint == b.joint.get() && (h.value - b.value).abs() <= 1e-12 * (1.0 + h.value.abs())
    })
}

/// The families the extremes lie on that `families` does not list (several joints at limits, a
/// stability boundary with joints at limits), once each, for the kinds asked for.
fn aimed_families(
    failure: &Failure<'_>,
    kinds: &[CurveKind],
    listed: &[Family],
    aimed: &[Extreme],
) -> Vec<Family> {
    let mut out: Vec<Family> = Vec::new();
    for e in aimed {
        if e.bounds.iter().any(|b| b.joint == failure.joint()) {
            continue;
        }
        let kind = extreme_kind(e);
        if !kinds.contains(&kind) {
            continue;
        }
        let known = |f: &Family| lies_on(f, e, failure.joint());
        if listed.iter().any(known) || out.iter().any(known) {
            continue;
        }
        let limits = e
            .bounds
            .iter()
            .map(|b| Held {
                joint: b.joint.get(),
                value: b.value,
            })
            .collect();
        let level = (kind != CurveKind::Neutral).then_some(e.level);
        out.extend(Family::new(failure, kind, level, RestKind::Free, limits));
    }
    out
}

/// The kind of curve an extreme lies on: neutral where the failed axis is along gravity, a
/// stability boundary where the margin is held at zero, a fold with nothing active, a
/// joint-limit curve with joints at limits.
fn extreme_kind(e: &Extreme) -> CurveKind {
    match (e.neutral, e.on_margin, e.bounds.is_empty()) {
        (true, _, _) => CurveKind::Neutral,
        (false, true, _) => CurveKind::Stability,
        (false, false, true) => CurveKind::Fold,
        (false, false, false) => CurveKind::JointLimit,
    }
}

/// A start at the configuration `q` (random, an extreme, a curve end): the family's held joints
/// set, and for the extended system the null vector of the restricted Jacobian there.
fn start_at(sys: &mut System<'_>, q: &[f64]) -> Result<DVector<f64>, TraceError> {
    let n = sys.dof();
    let mut q = q.to_vec();
    for h in sys.family.held() {
        q[h.joint] = h.value;
    }
    let mut x = DVector::zeros(sys.dim());
    for i in 0..n {
        x[i] = q[i];
    }
    if sys.extended() {
        let l = sys.initial_lambda(&q)?;
        for i in 0..l.len() {
            x[n + i] = l[i];
        }
    }
    Ok(x)
}

/// Corrects the start `x0` onto a curve of the system's family and traces that curve unless one
/// already traced (in `known`) passes there (then that one counts the start). `None` when the
/// start does not converge; `Some(None)` when it converged onto a known curve or outside the
/// family's domain.
fn follow_start(
    sys: &mut System<'_>,
    x0: &DVector<f64>,
    seed: Seed,
    known: &mut [Curve],
    opts: &TraceOptions,
) -> Result<Option<Option<Curve>>, TraceError> {
    let failure = *sys.ws.failure();
    let chain = failure.chain();
    let reach = chain.reach().unwrap_or(1.0).max(1e-9);
    let Some(c) = correct(sys, x0, 60, 0.3)? else {
        return Ok(None);
    };
    sys.set(&c.x)?;
    if outside(sys).is_some() {
        return Ok(Some(None));
    }
    let q0 = reported(&failure, sys.ws.q());
    // Already on a traced curve of this family?
    if let Some(cv) = known.iter_mut().find(|cv| {
        cv.points
            .iter()
            .any(|p| chain.within_distance(&p.q, &q0, 2.0 * opts.max_step))
    }) {
        cv.starts += 1;
        cv.found_by.add(seed);
        return Ok(Some(None));
    }
    let Some(t0) = unit_tangent(&c.df) else {
        return Ok(Some(None));
    };
    let (fwd, exit) = follow(sys, &c.x, &t0, opts, reach)?;
    let (mut xs, exits) = if exit.status == CurveStatus::Closed {
        let mut xs = vec![c.x.clone()];
        xs.extend(fwd);
        (xs, [exit, exit])
    } else {
        let (back, exit_back) = follow(sys, &c.x, &(-&t0), opts, reach)?;
        let mut xs: Vec<DVector<f64>> = back.into_iter().rev().collect();
        xs.push(c.x.clone());
        xs.extend(fwd);
        (xs, [exit_back, exit])
    };
    let ends = exits.map(|e| e.status);
    let points = xs
        .drain(..)
        .map(|x| point(sys, &x))
        .collect::<Result<Vec<_>, _>>()?;
    let family = &sys.family;
    let at_limit = |h: &Held| AtLimit {
        joint: JointIndex::new(h.joint),
        value: h.value,
    };
    Ok(Some(Some(Curve {
        kind: family.kind,
        rest: family.rest,
        level: family.level,
        torque: family.level.map(|l| failure.torque_at(l)),
        at_limits: family.limits.iter().map(at_limit).collect(),
        end_limits: exits.map(|e| e.limit.as_ref().map(at_limit)),
        // The worse of the two ends describes the curve.
        status: ends[0].max(ends[1]),
        ends,
        starts: 1,
        found_by: FoundBy::one(seed),
        points,
    })))
}

/// A step below this fraction of the largest step is slow ...
const STALL_STEP: f64 = 2e-2;
/// ... and a curve that makes more slow steps in a row than this has stalled.
const STALL_STEPS: usize = 400;
/// Families with a joint held at a limit get this share of the random starts.
const LIMIT_START_SHARE: usize = 4;
/// Rounds of joining curve ends at joint limits (and of corners and releases) after the first:
/// five reach every corner of the sweep in docs/boundaries.md that eight reach.
const MAX_JOIN_ROUNDS: usize = 5;
/// The most families a trace follows (the joining rounds stop there).
const MAX_FAMILIES: usize = 512;

/// One family's work in a round: random starts, seeds (configurations near its curves), and
/// the curves it already has (a seed on one of them only counts for it).
struct Job {
    family: Family,
    random: usize,
    seeds: Vec<(Vec<f64>, Seed)>,
    known: Vec<Curve>,
}

/// Two families with the same kind, rest, level and held limits.
fn same_family(a: &Family, b: &Family) -> bool {
    a.kind == b.kind && a.rest == b.rest && a.level == b.level && a.limits == b.limits
}

/// Runs a job: returns the family, all its curves, where the new ones start, and how many
/// starts converged.
fn run_job(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    job: Job,
    opts: &TraceOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<(Family, Vec<Curve>, usize, usize), TraceError> {
    let Job {
        family,
        random,
        seeds,
        known,
    } = job;
    // Each family draws the same starts, so that its curves do not depend on the others.
    let mut rng = SplitMix64::new(opts.seed);
    let mut sys = System::new(failure, family, plane);
    let mut starts = Vec::with_capacity(random + seeds.len());
    for _ in 0..random {
        starts.push((random_start(&mut sys, &mut rng)?, Seed::Random));
    }
    for (q, seed) in &seeds {
        starts.push((start_at(&mut sys, q)?, *seed));
    }
    let mut curves = known;
    let new_from = curves.len();
    let mut converged = 0;
    for (x0, seed) in starts {
        tick();
        if let Some(curve) = follow_start(&mut sys, &x0, seed, &mut curves, opts)? {
            converged += 1;
            curves.extend(curve);
        }
    }
    Ok((sys.family, curves, new_from, converged))
}

/// The kind of curve that continues a curve of `kind` past a joint limit (the same boundary
/// with that joint held too); `None` for release curves, whose continuation is not traced.
fn held_kind(kind: CurveKind) -> Option<CurveKind> {
    match kind {
        CurveKind::Fold | CurveKind::JointLimit => Some(CurveKind::JointLimit),
        CurveKind::Stop | CurveKind::StopLimit => Some(CurveKind::StopLimit),
        CurveKind::Stability => Some(CurveKind::Stability),
        CurveKind::Neutral => Some(CurveKind::Neutral),
        CurveKind::Release => None,
    }
}

/// The kind of curve a curve of `kind` continues on where one of its held limits releases
/// (the same boundary with that joint free again; `none_left`: no limit stays held); `None`
/// for release curves.
fn released_kind(kind: CurveKind, none_left: bool) -> Option<CurveKind> {
    match (kind, none_left) {
        (CurveKind::Fold | CurveKind::JointLimit, true) => Some(CurveKind::Fold),
        (CurveKind::Fold | CurveKind::JointLimit, false) => Some(CurveKind::JointLimit),
        (CurveKind::Stop | CurveKind::StopLimit, true) => Some(CurveKind::Stop),
        (CurveKind::Stop | CurveKind::StopLimit, false) => Some(CurveKind::StopLimit),
        (CurveKind::Stability, _) => Some(CurveKind::Stability),
        (CurveKind::Neutral, _) => Some(CurveKind::Neutral),
        (CurveKind::Release, _) => None,
    }
}

/// Whether the restricted Jacobian of `family` loses rank twice at `q` (its left null vector is
/// not defined there: [`System::release_measures`] reads nothing).
fn double_null(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    family: &Family,
    q: &[f64],
) -> Result<bool, TraceError> {
    let mut sys = System::new(failure, family.clone(), plane);
    Ok(sys.release_measures(q, None)?.is_none() && sys.has_null_vector())
}

/// The most release points read per held limit of one curve.
const MAX_RELEASES_PER_LIMIT: usize = 8;
/// Releases are read on curves with more limits held than this, so that the released family
/// holds at least two: the families holding fewer draw random starts of their own, and
/// releasing into them mostly finds inner curves, traced at length for nothing.
const RELEASED_LEAST_HELD: usize = 2;

/// The family of `family` with its held limit `i` released, when it is one of `kinds` and a
/// curve.
fn released_family(
    failure: &Failure<'_>,
    kinds: &[CurveKind],
    family: &Family,
    i: usize,
) -> Option<Family> {
    let mut limits = family.limits.clone();
    limits.remove(i);
    let kind = released_kind(family.kind, limits.is_empty())?;
    if !kinds.contains(&kind) {
        return None;
    }
    Family::new(failure, kind, family.level, family.rest, limits)
}

/// Whether releases are read on the curves of `family`: folds and joint-limit curves of free
/// rests holding more than [`RELEASED_LEAST_HELD`] limits.
fn releases_read(family: &Family) -> bool {
    family.limits.len() > RELEASED_LEAST_HELD
        && matches!(family.kind, CurveKind::Fold | CurveKind::JointLimit)
        && family.rest == RestKind::Free
}

/// Starts for the curves that leave `curve` (of `family`) where one of its held limits
/// releases ([`System::release_measures`] changes sign between two neighbouring points): per
/// such point the family with that limit released and the point nearer the change. The
/// boundary runs along the curve up to such a point and continues there on the released
/// family's curve, which ends at this curve (at the limit); the joining rounds follow a curve
/// from its end at a limit onto the curve with the joint held, and these starts follow the
/// boundary the other way, so that a face whose boundary turns at corners both ways closes
/// from either side. Read only on folds and joint-limit curves of free rests holding more than
/// [`RELEASED_LEAST_HELD`] limits, and kept only where [`System::may_bound`] says the boundary
/// can run through the point.
fn release_seeds(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    kinds: &[CurveKind],
    family: &Family,
    curve: &Curve,
) -> Result<Vec<(Family, Vec<f64>)>, TraceError> {
    if !releases_read(family) {
        return Ok(Vec::new());
    }
    let released: Vec<Option<Family>> = (0..family.limits.len())
        .map(|i| released_family(failure, kinds, family, i))
        .collect();
    if released.iter().all(Option::is_none) {
        return Ok(Vec::new());
    }
    let mut sys = System::new(failure, family.clone(), plane);
    let mut out = Vec::new();
    let mut candidates = Vec::new();
    let mut found = vec![0; family.limits.len()];
    let mut prev: Option<(DVector<f64>, Vec<f64>, &TracePoint)> = None;
    for p in &curve.points {
        let here = sys.release_measures(&p.q, prev.as_ref().map(|(l, _, _)| l))?;
        let Some(ReleaseMeasures { lambda, measures }) = here else {
            prev = None;
            continue;
        };
        if let Some((_, before, q)) = &prev {
            for (i, (a, b)) in before.iter().zip(&measures).enumerate() {
                if released[i].is_none() || a * b >= 0.0 || found[i] >= MAX_RELEASES_PER_LIMIT {
                    continue;
                }
                let nearer = if a.abs() < b.abs() { &q.q } else { &p.q };
                candidates.push((i, nearer.clone()));
                found[i] += 1;
            }
        }
        prev = Some((lambda, measures, p));
    }
    // Only where the boundary can run: from a point inside the reach no boundary continues.
    for (i, q) in candidates {
        if sys.may_bound(&q, Some(i))? == Some(true)
            && let Some(next) = &released[i]
        {
            out.push((next.clone(), q));
        }
    }
    Ok(out)
}

/// Seeds where a curve holding a joint `j` at a limit, a joint that keeps the tip in place
/// ([`freeswing_model::Chain::keeps_tip`]) but swings mass, gives way to the fold of the family
/// with `j` released. With the others held where the curve has them, `tau_K` is
/// `c0 + c1 cos q_j + c2 sin q_j` in `q_j` (turning about `j`'s axis turns the masses after it,
/// and the torque is linear in their positions); `j`'s column of `A_F` is `(0, d tau_K / d q_j)`,
/// so the released family's restricted Jacobian is singular wherever `d tau_K / d q_j = 0`:
/// at `q_j = atan2(c2, c1)` and half a turn on. Those rests are the edge of the sheet the curves
/// holding `j` at each of its values sweep (the Panda's joint 7, whose hand hangs a little off
/// its axis, puts the edge 1.45 mm beyond the curves at its limits: a release that no sign
/// change along them shows). The seed is a point of the curve (the middle, else a quarter
/// from either end) where moving `j` off its limit moves the tip out of a reach the point can
/// otherwise bound ([`System::release_moves_out`]), with `q_j` at the first root met moving
/// from the limit into the range (if within it); the tracer's corrector brings `tau_K` back to
/// zero.
fn envelope_seeds(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    kinds: &[CurveKind],
    family: &Family,
    curve: &Curve,
) -> Result<Vec<(Family, Vec<f64>)>, TraceError> {
    let chain = failure.chain();
    let swung = |h: &Held| {
        let j = JointIndex::new(h.joint);
        chain.keeps_tip(j) && !chain.is_inert(j) && chain.swung_moment(j) > 0.0
    };
    // Most curves hold no such joint: nothing is built for them.
    if !releases_read(family) || !family.limits.iter().any(swung) {
        return Ok(Vec::new());
    }
    let mut ws = freeswing_gravity::FailureWorkspace::new(failure);
    let mut sys = System::new(failure, family.clone(), plane);
    let mut out = Vec::new();
    for (i, h) in family.limits.iter().enumerate() {
        if !swung(h) {
            continue;
        }
        let Some(range) = failure.limits(JointIndex::new(h.joint)) else {
            continue;
        };
        let Some(released) = released_family(failure, kinds, family, i) else {
            continue;
        };
        // From a point where the curve may bound but for `j`'s own multiplier, and moving `j`
        // off its limit moves the tip out: where it lies inside the reach for another reason,
        // so does the edge a hair's breadth from it, and where `j` pulls against its limit the
        // edge outside (if any) starts from the curve at `j`'s other limit.
        let n = curve.points.len();
        let mut mid = None;
        for p in [n / 2, n / 4, 3 * n / 4]
            .iter()
            .filter_map(|&k| curve.points.get(k))
        {
            if sys.release_moves_out(&p.q, i)? == Some(true) {
                mid = Some(p);
                break;
            }
        }
        let Some(mid) = mid else {
            continue;
        };
        let Some(root) = first_torque_turn(&mut ws, &mid.q, h, range)? else {
            continue;
        };
        let mut seed = mid.q.clone();
        seed[h.joint] = root;
        out.push((released, seed));
    }
    Ok(out)
}

/// The first value met, moving joint `h.joint` from its limit `h.value` into `range` with the
/// other joints where `q` has them, at which `d tau_K / d q_j` vanishes; `None` when none lies
/// strictly within the range or `tau_K` does not depend on `q_j`. For a revolute joint `tau_K`
/// is `c0 + c1 cos q_j + c2 sin q_j` (turning about its axis turns what lies beyond it, and the
/// torque is linear in the rotation), so three values give it, and its turning points are
/// `atan2(c2, c1)` and half a turn on; between the limit and the first of them `tau_K` is
/// monotonic in `q_j`.
fn first_torque_turn(
    ws: &mut freeswing_gravity::FailureWorkspace<'_>,
    q: &[f64],
    h: &Held,
    range: &freeswing_model::Limits,
) -> Result<Option<f64>, TraceError> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let mut x = q.to_vec();
    let mut tau_at = |v: f64| -> Result<f64, TraceError> {
        x[h.joint] = v;
        ws.update(&x)?;
        Ok(ws.tau())
    };
    let (t0, t1, t2) = (tau_at(0.0)?, tau_at(FRAC_PI_2)?, tau_at(PI)?);
    let (c1, c2) = ((t0 - t2) / 2.0, t1 - (t0 + t2) / 2.0);
    if c1.hypot(c2) <= 1e-12 * (t0.abs() + t1.abs() + t2.abs()) {
        return Ok(None);
    }
    let phase = c2.atan2(c1);
    let from_upper = (h.value - range.upper).abs() <= (h.value - range.lower).abs();
    let root = if from_upper {
        h.value - (h.value - phase).rem_euclid(PI)
    } else {
        h.value + (phase - h.value).rem_euclid(PI)
    };
    Ok((root > range.lower && root < range.upper).then_some(root))
}

/// The joint whose turning maps the slice's rests onto rests in the slice: the first joint, when
/// it is revolute, not the failed one, and its axis (fixed in the base) lies along gravity and
/// along the slice's normal. Turning it changes no gravity torque, no stability and no other
/// joint's limit, and turns the tip about that axis within the slice, so that the curves holding
/// it at one limit are the curves holding it at the other, turned.
fn turning_joint(failure: &Failure<'_>, plane: Option<Plane>) -> Option<usize> {
    let chain = failure.chain();
    let plane = plane?;
    let first = chain.joints().first()?;
    if failure.joint().get() == 0
        || first.kind() != freeswing_model::JointKind::Revolute
        || failure.limits(JointIndex::new(0)).is_none()
    {
        return None;
    }
    let mut kin = freeswing_model::Kinematics::new(chain);
    kin.update(&vec![0.0; chain.dof()]).ok()?;
    let axis = kin.axes()[0];
    let g = chain.gravity();
    let along = |v: &freeswing_model::Vec3| axis.cross(v).norm() <= 1e-12 * v.norm();
    (g.norm() > 0.0 && along(g) && along(&plane.normal())).then_some(0)
}

/// The jobs that continue the `fresh` curves (indices into `traced`) past their ends at joint
/// limits: per family with that joint held too, the end configurations as seeds. Families
/// whose set is no curve (too many joints held) are skipped: the end is a corner. With a
/// turning joint ([`turning_joint`]) held at one limit, a curve also seeds its turned twin, the
/// family with that joint at the other limit.
fn joining_jobs(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    kinds: &[CurveKind],
    traced: &mut [(Family, Vec<Curve>)],
    fresh: &[(usize, usize)],
    turning: Option<usize>,
) -> Result<Vec<Job>, TraceError> {
    // Redundant arms only: there the regions are labelled by reachability, whose boundary these
    // follow; for the others every curve counts, and each is found from its own seeds.
    let redundant = failure.redundancy() > 0;
    let releases = if redundant {
        fresh
            .par_iter()
            .map(|&(f, c)| {
                let (family, curve) = (&traced[f].0, &traced[f].1[c]);
                let mut seeds = release_seeds(failure, plane, kinds, family, curve)?;
                seeds.extend(envelope_seeds(failure, plane, kinds, family, curve)?);
                Ok(seeds)
            })
            .collect::<Result<Vec<_>, TraceError>>()?
    } else {
        Vec::new()
    };
    let mut jobs: Vec<Job> = Vec::new();
    let add = |jobs: &mut Vec<Job>, next: Family, q: Vec<f64>, seed: Seed| match jobs
        .iter_mut()
        .find(|j| same_family(&j.family, &next))
    {
        Some(job) => job.seeds.push((q, seed)),
        None => jobs.push(Job {
            family: next,
            random: 0,
            seeds: vec![(q, seed)],
            known: Vec::new(),
        }),
    };
    for (family, q) in releases.into_iter().flatten() {
        add(&mut jobs, family, q, Seed::Release);
    }
    for &(f, c) in fresh {
        let (family, curves) = &traced[f];
        let curve = &curves[c];
        if let (Some(t), Some(first)) = (turning, curve.points.first())
            && let Some(h) = family.limits.iter().find(|h| h.joint == t)
            && let Some(l) = failure.limits(JointIndex::new(t))
        {
            let other = if (h.value - l.lower).abs() <= (h.value - l.upper).abs() {
                l.upper
            } else {
                l.lower
            };
            let mut limits = family.limits.clone();
            for x in &mut limits {
                if x.joint == t {
                    x.value = other;
                }
            }
            if let Some(twin) = Family::new(failure, family.kind, family.level, family.rest, limits)
            {
                let mut q = first.q.clone();
                q[t] = other;
                add(&mut jobs, twin, q, Seed::End);
            }
        }
        let Some(kind) = held_kind(family.kind).filter(|k| kinds.contains(k)) else {
            continue;
        };
        let ends = [curve.points.first(), curve.points.last()];
        for (end, limit) in ends.into_iter().zip(curve.end_limits) {
            let (Some(end), Some(limit)) = (end, limit) else {
                continue;
            };
            let mut limits = family.limits.clone();
            limits.push(Held {
                joint: limit.joint.get(),
                value: limit.value,
            });
            limits.sort_by_key(|h| h.joint);
            let mut q = end.q.clone();
            q[limit.joint.get()] = limit.value;
            let next = Family::new(failure, kind, family.level, family.rest, limits.clone());
            let corner = match next {
                Some(next) => {
                    let double = redundant && double_null(failure, plane, &next, &q)?;
                    add(&mut jobs, next, q.clone(), Seed::End);
                    double
                }
                None => redundant,
            };
            if !corner {
                continue;
            }
            // A corner: the boundary turns here onto a curve where one of the joints held
            // before leaves its limit (the family with that one released and the new one held).
            // So it must where the set with the new joint held too is no curve; and where it is
            // one but its restricted Jacobian loses rank twice here, the releases along it
            // cannot be read here (its null vector is not defined), and curves of several
            // families end here together.
            for h in &family.limits {
                let swapped: Vec<Held> = limits.iter().filter(|x| x != &h).copied().collect();
                let Some(kind) = released_kind(kind, false).filter(|k| kinds.contains(k)) else {
                    continue;
                };
                if let Some(next) = Family::new(failure, kind, family.level, family.rest, swapped) {
                    add(&mut jobs, next, q.clone(), Seed::End);
                }
            }
        }
    }
    // Families already traced keep their curves: a seed on one of them only counts there.
    for job in &mut jobs {
        if let Some((_, curves)) = traced.iter_mut().find(|(f, _)| same_family(f, &job.family)) {
            job.known = std::mem::take(curves);
        }
    }
    Ok(jobs)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `first_torque_turn` on the Panda's joint 7 (its hand a little off its axis, the tip on
    /// it) for a joint-4 failure, at random configurations from either limit: the analytic
    /// gradient of `tau_K` vanishes at the value found, and `tau_K` is monotonic from the limit
    /// to it (sampled, no three-value formula).
    #[test]
    fn the_first_torque_turn_is_where_the_gradient_vanishes() {
        let path = format!(
            "{}/../../fixtures/urdf/franka_panda/panda.urdf",
            env!("CARGO_MANIFEST_DIR")
        );
        let opts = freeswing_model::LoadOptions {
            tip: Some("panda_hand_tcp".into()),
            ..Default::default()
        };
        let chain = freeswing_model::load(&path, &opts).unwrap().chain;
        let failure = Failure::from_number(&chain, 4).unwrap();
        let j = JointIndex::new(6);
        assert!(chain.keeps_tip(j) && !chain.is_inert(j));
        let range = failure.limits(j).unwrap();
        let mut ws = freeswing_gravity::FailureWorkspace::new(&failure);
        let mut grad = DVector::zeros(chain.dof());
        let mut rng = SplitMix64::new(3);
        let (mut found, mut none) = (0, 0);
        for _ in 0..200 {
            let q = random_configuration(&failure, &mut rng);
            for value in [range.lower, range.upper] {
                let h = Held { joint: 6, value };
                let Some(root) = first_torque_turn(&mut ws, &q, &h, range).unwrap() else {
                    none += 1;
                    continue;
                };
                found += 1;
                let mut x = q.clone();
                x[6] = root;
                ws.update(&x).unwrap();
                ws.tau_gradient_into(&mut grad);
                let scale = 2.0 * chain.swung_moment(j) * chain.gravity().norm();
                assert!(grad[6].abs() <= 1e-9 * scale, "{} at {root}", grad[6]);
                let taus: Vec<f64> = (0..=32)
                    .map(|k| {
                        x[6] = value + (root - value) * f64::from(k) / 32.0;
                        ws.update(&x).unwrap();
                        ws.tau()
                    })
                    .collect();
                let rising = taus.windows(2).all(|w| w[1] >= w[0] - 1e-12);
                let falling = taus.windows(2).all(|w| w[1] <= w[0] + 1e-12);
                assert!(rising || falling, "{taus:?}");
            }
        }
        // Joint 7 turns through all but 28 degrees: from nearly every limit a turn lies within.
        assert!(found >= 300, "{found} found, {none} none");
    }
}
