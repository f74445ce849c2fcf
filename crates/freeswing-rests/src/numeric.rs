//! The general rest solver: damped Newton (Levenberg-Marquardt) on
//! `[f(q) - p; tau_k(q) - level] = 0` from seeded random starts, with bounded iterations, a
//! convergence status per start, and solutions deduplicated (angles compared modulo 2 pi).
//!
//! With the failure's limits in force (the model in [`freeswing_model::Failure`]'s module):
//! starts are drawn within the limits, converged configurations outside them are dropped (and
//! counted), and the rests on each stop of the failed joint come from the reduced arm: the same
//! iteration on `f(q) - p = 0` alone with `q_K` held on the stop, kept when `tau_K` pushes the
//! joint into it.

use crate::error::{MAX_POINT_SCALE, RestsError};
use crate::rest::Rest;
use crate::small::{MAX_SMALL, solve_symmetric};
use crate::starts::random_configuration;
use freeswing_gravity::{FailureWorkspace, Stability};
use freeswing_model::OptionProblem;
use freeswing_model::{Failure, Level, RestKind};
use freeswing_polyroot::rng::SplitMix64;
use nalgebra::{DMatrix, DVector};

/// Choices for the numeric solver.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveOptions {
    /// Random starting configurations (per torque level of the failure).
    pub starts: usize,
    /// Seed of the starts.
    pub seed: u64,
    /// Most iterations per start.
    pub max_iterations: usize,
    /// Stop at the first stable rest found: enough to answer whether a point is reachable with
    /// a stable rest when the rests form families (the solutions are then not all there is; for
    /// isolated rests leave it off).
    pub until_stable: bool,
}

/// A step that keeps more than this fraction of the residual barely lowers it ...
const CREEP_RATIO: f64 = 0.999;
/// ... when the residual is above this (scaled: metres over the reach, torque over its scale) ...
const CREEP_FLOOR: f64 = 1e-6;
/// ... and this many such steps in a row end the start.
const CREEP_STEPS: usize = 8;

/// The most random starts per torque level the solver accepts.
pub const MAX_SOLVE_STARTS: usize = 100_000;
/// The most Levenberg-Marquardt iterations per start the solver accepts.
pub const MAX_SOLVE_ITERATIONS: usize = 10_000;
/// The most steps a continuation accepts.
pub const MAX_CONTINUATION_STEPS: usize = 100_000;

impl SolveOptions {
    /// Checks every choice: `starts` in 1..=[`MAX_SOLVE_STARTS`], `max_iterations` in
    /// 1..=[`MAX_SOLVE_ITERATIONS`].
    pub fn validate(&self) -> Result<(), RestsError> {
        let bad = |option| move |problem| RestsError::BadOption { option, problem };
        OptionProblem::count(self.starts, 1, MAX_SOLVE_STARTS).map_err(bad("starts"))?;
        OptionProblem::count(self.max_iterations, 1, MAX_SOLVE_ITERATIONS)
            .map_err(bad("max_iterations"))?;
        Ok(())
    }
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            starts: 200,
            seed: 1,
            max_iterations: 100,
            until_stable: false,
        }
    }
}

/// What the solver found.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericSolve {
    /// Distinct configurations.
    pub solutions: Vec<Rest>,
    /// Starts tried.
    pub starts: usize,
    /// Starts that converged.
    pub converged: usize,
    /// Of them, the ones that converged to a configuration outside the limits in force, or to
    /// one on a stop that gravity pulls away from (dropped).
    pub dropped: usize,
    /// The arm has more joints than the task dimension plus one: the zero-torque configurations
    /// reaching a point form a family, of which these are samples.
    pub redundant: bool,
    /// The largest [`Rest::family_dimension`] found (0 when every solution is
    /// isolated, or none was found).
    pub family_dimension: usize,
}

/// A straight path in task space, walked in `steps` equal steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment<'a> {
    /// Where the walk starts (task coordinates).
    pub from: &'a [f64],
    /// Where it ends.
    pub to: &'a [f64],
    /// Number of steps (at least one is taken; at most [`MAX_CONTINUATION_STEPS`]).
    pub steps: usize,
}

/// Which equations the iteration solves.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Equations {
    /// The tip at the point and `tau_K` at the level: a free rest.
    Rest(Level),
    /// The tip at the point with the failed joint held where it is: a stop rest.
    Stopped,
}

/// The Newton iteration of one failure for one kind of rest, with its scales and scratch (every
/// buffer sized once: a Levenberg-Marquardt step allocates nothing).
struct Newton<'c> {
    ws: FailureWorkspace<'c>,
    equations: Equations,
    reach: f64,
    torque_scale: f64,
    jac: DMatrix<f64>,
    grad: DVector<f64>,
    /// The scaled equations' Jacobian (`rows x n`; the failed joint's column zero on a stop).
    scaled: DMatrix<f64>,
    /// The trial configuration of a step.
    trial: Vec<f64>,
}

impl<'c> Newton<'c> {
    fn new(failure: &Failure<'c>, equations: Equations) -> Self {
        let chain = failure.chain();
        let (m, n) = (failure.task().count(), chain.dof());
        let reach = chain.reach().unwrap_or(1.0).max(1e-9);
        let rows = match equations {
            Equations::Rest(_) => m + 1,
            Equations::Stopped => m,
        };
        Newton {
            ws: FailureWorkspace::new(failure),
            equations,
            reach,
            torque_scale: chain.total_mass() * chain.gravity().norm() * reach + 1e-300,
            jac: DMatrix::zeros(m, n),
            grad: DVector::zeros(n),
            scaled: DMatrix::zeros(rows, n),
            trial: vec![0.0; n],
        }
    }

    /// The scaled residuals at the workspace's configuration into `r`: the tip rows over the
    /// reach, then `tau_K` minus the level over the torque scale for a free rest.
    fn residual(&self, point: &[f64], r: &mut [f64; MAX_SMALL]) {
        let m = point.len();
        let tip = self.ws.gravity().kinematics().tip();
        for i in 0..m {
            r[i] = (tip[i] - point[i]) / self.reach;
        }
        if let Equations::Rest(level) = self.equations {
            r[m] = self.ws.residual(level) / self.torque_scale;
        }
    }

    /// Levenberg-Marquardt steps from `q`; `Some(q)` when it converges within `max_iterations`.
    fn converge(
        &mut self,
        point: &[f64],
        mut q: Vec<f64>,
        max_iterations: usize,
    ) -> Result<Option<Vec<f64>>, RestsError> {
        let task = self.ws.failure().task();
        let (m, n) = (task.count(), q.len());
        let rows = self.scaled.nrows();
        // The failed joint's column, when it is held on its stop.
        let held = match self.equations {
            Equations::Rest(_) => None,
            Equations::Stopped => Some(self.ws.failure().joint().get()),
        };
        let amax = |r: &[f64; MAX_SMALL]| r[..rows].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let norm = |r: &[f64; MAX_SMALL]| r[..rows].iter().map(|v| v * v).sum::<f64>().sqrt();
        self.ws.update(&q)?;
        let mut r = [0.0; MAX_SMALL];
        self.residual(point, &mut r);
        let mut mu = 1e-3;
        // Accepted steps in a row that barely lower the residual: a start stuck at a non-zero
        // minimum (a point out of its reach) stops there rather than creeping to the budget.
        let mut creeping = 0;
        for _ in 0..max_iterations {
            if amax(&r) <= 1e-13 {
                return Ok(Some(q));
            }
            self.ws
                .gravity()
                .kinematics()
                .jacobian_into(task, &mut self.jac);
            let j = &mut self.scaled;
            for c in 0..n {
                for i in 0..m {
                    // A zero column for a joint held on its stop: (J^T J + mu I) gives it no
                    // step.
                    j[(i, c)] = if held == Some(c) {
                        0.0
                    } else {
                        self.jac[(i, c)] / self.reach
                    };
                }
            }
            if held.is_none() {
                self.ws.tau_gradient_into(&mut self.grad);
                for c in 0..n {
                    j[(m, c)] = self.grad[c] / self.torque_scale;
                }
            }
            // Levenberg-Marquardt: (J^T J + mu I) d = -J^T r, solved in the smaller of its two
            // equal forms (d = -J^T (J J^T + mu I)^-1 r when J has fewer rows than columns, as
            // for a redundant arm), of size at most the rows: on the stack.
            let mut a = [[0.0; MAX_SMALL]; MAX_SMALL];
            let mut y = [0.0; MAX_SMALL];
            let solved = if rows < n {
                for i in 0..rows {
                    for l in 0..=i {
                        let v: f64 = (0..n).map(|c| j[(i, c)] * j[(l, c)]).sum();
                        a[i][l] = v;
                        a[l][i] = v;
                    }
                    a[i][i] += mu;
                }
                y[..rows].copy_from_slice(&r[..rows]);
                solve_symmetric(&a, rows, &mut y)
            } else {
                for c in 0..n {
                    for d in 0..=c {
                        let v: f64 = (0..rows).map(|i| j[(i, c)] * j[(i, d)]).sum();
                        a[c][d] = v;
                        a[d][c] = v;
                    }
                    a[c][c] += mu;
                    y[c] = (0..rows).map(|i| j[(i, c)] * r[i]).sum();
                }
                solve_symmetric(&a, n, &mut y)
            };
            if !solved {
                break;
            }
            for c in 0..n {
                let step = if rows < n {
                    -(0..rows).map(|i| j[(i, c)] * y[i]).sum::<f64>()
                } else {
                    -y[c]
                };
                self.trial[c] = q[c] + step;
            }
            // A diverging start (a point far out of reach) ends here, not in an error.
            if !self
                .trial
                .iter()
                .all(|v| v.abs() <= freeswing_model::MAX_MAGNITUDE)
            {
                break;
            }
            self.ws.update(&self.trial)?;
            let mut rt = [0.0; MAX_SMALL];
            self.residual(point, &mut rt);
            let (now, before) = (norm(&rt), norm(&r));
            if now < before {
                if now > CREEP_RATIO * before && now > CREEP_FLOOR {
                    creeping += 1;
                } else {
                    creeping = 0;
                }
                std::mem::swap(&mut q, &mut self.trial);
                r = rt;
                mu = (mu * 0.3).max(1e-15);
                if creeping >= CREEP_STEPS {
                    break;
                }
            } else {
                self.ws.update(&q)?;
                mu *= 10.0;
                if mu > 1e8 {
                    break;
                }
            }
        }
        Ok((amax(&r) <= 1e-13).then_some(q))
    }
}

/// Checks a task-space point for `failure`: as many coordinates as task rows, all finite and
/// within [`MAX_POINT_SCALE`] length scales of the origin (every
/// point solver's first step, whichever method answers).
pub fn check_point(failure: &Failure<'_>, point: &[f64]) -> Result<(), RestsError> {
    failure.require_pointwise("the rest solvers")?;
    let m = failure.task().count();
    if point.len() != m {
        return Err(RestsError::PointDimension {
            expected: m,
            got: point.len(),
        });
    }
    if point.iter().any(|v| !v.is_finite()) {
        return Err(RestsError::NonFinitePoint {
            point: point.to_vec(),
        });
    }
    let bound = MAX_POINT_SCALE * failure.chain().length_scale().max(1.0);
    if point.iter().any(|v| v.abs() > bound) {
        return Err(RestsError::PointTooFar {
            point: point.to_vec(),
            bound,
        });
    }
    Ok(())
}

/// Continues a free rest configuration `q` at `level` along `segment`, correcting at each step;
/// `None` when the configuration is lost on the way (it meets a fold: it merges with another and
/// both vanish) or ends outside the limits in force (it crossed a joint-limit curve). The result
/// is placed as [`Failure::place`] reports configurations.
pub fn continue_solution(
    failure: &Failure<'_>,
    level: Level,
    q: &[f64],
    segment: &Segment<'_>,
) -> Result<Option<Vec<f64>>, RestsError> {
    continue_along(failure, Equations::Rest(level), RestKind::Free, q, segment)
}

/// Continues a configuration `q` resting on the failed joint's stop `rest` (the joint held there)
/// along `segment`; `None` when it is lost on the way (a fold of the reduced arm), ends outside
/// the limits, or ends where gravity no longer pushes the joint into the stop. Refused: a free
/// `rest`, or a failure without stops.
pub fn continue_stop_rest(
    failure: &Failure<'_>,
    rest: RestKind,
    q: &[f64],
    segment: &Segment<'_>,
) -> Result<Option<Vec<f64>>, RestsError> {
    let Some(stop) = failure.stop_value(rest) else {
        return Err(RestsError::BadOption {
            option: "rest",
            problem: OptionProblem::NotAStop { rest },
        });
    };
    failure.chain().check_configuration(q)?;
    let mut q = q.to_vec();
    q[failure.joint().get()] = stop;
    continue_along(failure, Equations::Stopped, rest, &q, segment)
}

fn continue_along(
    failure: &Failure<'_>,
    equations: Equations,
    rest: RestKind,
    q: &[f64],
    segment: &Segment<'_>,
) -> Result<Option<Vec<f64>>, RestsError> {
    check_point(failure, segment.from)?;
    check_point(failure, segment.to)?;
    failure.chain().check_configuration(q)?;
    OptionProblem::count(segment.steps, 0, MAX_CONTINUATION_STEPS).map_err(|problem| {
        RestsError::BadOption {
            option: "steps",
            problem,
        }
    })?;
    let mut newton = Newton::new(failure, equations);
    let mut q = q.to_vec();
    let steps = segment.steps.max(1);
    for s in 1..=steps {
        let t = s as f64 / steps as f64;
        let p: Vec<f64> = segment
            .from
            .iter()
            .zip(segment.to)
            .map(|(a, b)| a + t * (b - a))
            .collect();
        match newton.converge(&p, q.clone(), 30)? {
            Some(next) => {
                // A jump to another branch is a loss of this one.
                let moved: f64 = next
                    .iter()
                    .zip(&q)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    .sqrt();
                if moved > 0.5 {
                    return Ok(None);
                }
                q = next;
            }
            None => return Ok(None),
        }
    }
    if !failure.place(&mut q, rest) {
        return Ok(None);
    }
    if rest.is_stop() {
        newton.ws.update(&q)?;
        if !failure.torque_holds(rest, newton.ws.tau()) {
            return Ok(None);
        }
    }
    Ok(Some(q))
}

/// Every rest configuration of `failure` reaching `point` (task coordinates: x, y for planar
/// arms, x, y, z for spatial ones) that the starts find: free rests at each of the failure's
/// levels ([`Failure::levels`]: `tau_K = 0` for a free-swinging joint; `tau_K = +T` and `-T`,
/// the edges of the band of rests, for a partial failure), within the limits in force, and the
/// rests on each stop of the failed joint ([`Failure::rests`]), with `opts.starts` starts for
/// each level and each stop.
pub fn solve_zero_torque(
    failure: &Failure<'_>,
    point: &[f64],
    opts: &SolveOptions,
) -> Result<NumericSolve, RestsError> {
    check_point(failure, point)?;
    opts.validate()?;
    let chain = failure.chain();
    let (n, m) = (chain.dof(), failure.task().count());
    let mut rng = SplitMix64::new(opts.seed);
    let mut found = Found {
        failure,
        point,
        solutions: Vec::new(),
        converged: 0,
        dropped: 0,
    };
    let mut tried = 0;
    let k = failure.joint().get();
    for &level in failure.levels() {
        let mut newton = Newton::new(failure, Equations::Rest(level));
        for _ in 0..opts.starts {
            if opts.until_stable && found.has_stable() {
                break;
            }
            tried += 1;
            let q = random_configuration(failure, &mut rng);
            if let Some(q) = newton.converge(point, q, opts.max_iterations)? {
                found.add(&mut newton, q, RestKind::Free, Some(level))?;
            }
        }
    }
    for &rest in failure.rests().iter().filter(|r| r.is_stop()) {
        let Some(stop) = failure.stop_value(rest) else {
            continue;
        };
        let mut newton = Newton::new(failure, Equations::Stopped);
        for _ in 0..opts.starts {
            if opts.until_stable && found.has_stable() {
                break;
            }
            tried += 1;
            let mut q = random_configuration(failure, &mut rng);
            q[k] = stop;
            if let Some(q) = newton.converge(point, q, opts.max_iterations)? {
                found.add(&mut newton, q, rest, None)?;
            }
        }
    }
    let Found {
        mut solutions,
        converged,
        dropped,
        ..
    } = found;
    solutions.sort_by(|a, b| {
        (a.rest, a.level)
            .cmp(&(b.rest, b.level))
            .then(a.q.partial_cmp(&b.q).unwrap_or(std::cmp::Ordering::Equal))
    });
    Ok(NumericSolve {
        family_dimension: solutions
            .iter()
            .map(|s| s.family_dimension)
            .max()
            .unwrap_or(0),
        solutions,
        starts: tried,
        converged,
        dropped,
        redundant: n > m + 1,
    })
}

/// The solutions gathered from the starts.
struct Found<'a, 'c> {
    failure: &'a Failure<'c>,
    point: &'a [f64],
    solutions: Vec<Rest>,
    converged: usize,
    dropped: usize,
}

impl Found<'_, '_> {
    fn has_stable(&self) -> bool {
        self.solutions
            .iter()
            .any(|s| s.stability == Stability::Stable)
    }

    /// Adds the converged configuration `q` of a rest of kind `rest`: placed within the limits
    /// (or dropped), checked for the torque condition of a stop (or dropped), merged with an
    /// equal one found before.
    fn add(
        &mut self,
        newton: &mut Newton<'_>,
        mut q: Vec<f64>,
        rest: RestKind,
        level: Option<Level>,
    ) -> Result<(), RestsError> {
        self.converged += 1;
        let chain = self.failure.chain();
        if !self.failure.place(&mut q, rest) {
            self.dropped += 1;
            return Ok(());
        }
        if self
            .solutions
            .iter()
            .any(|s| s.rest == rest && s.level == level && chain.same_configuration(&s.q, &q, 1e-6))
        {
            return Ok(());
        }
        let Some(mut s) = record_rest(&mut newton.ws, self.point, q, rest, level)? else {
            self.dropped += 1;
            return Ok(());
        };
        s.family_dimension = local_dimension(newton, rest);
        self.solutions.push(s);
        Ok(())
    }
}

/// The record of a configuration `q` that rests (of kind `rest`, at `level` for a free rest)
/// with the tip at `point`, however it was found: placed within the limits in force, with its
/// torque, stability, margin and tip residual. `None` when it is not one of the failure's rests:
/// outside the limits in force, or on a stop that gravity pulls away from. The record's
/// `family_dimension` is 0 (the numeric solver sets its own) and its multiplicity 1.
pub fn record_rest(
    ws: &mut FailureWorkspace<'_>,
    point: &[f64],
    mut q: Vec<f64>,
    rest: RestKind,
    level: Option<Level>,
) -> Result<Option<Rest>, RestsError> {
    let failure = *ws.failure();
    let chain = failure.chain();
    if !failure.place(&mut q, rest) {
        return Ok(None);
    }
    ws.update(&q)?;
    let torque = ws.tau();
    if rest.is_stop() && !failure.torque_holds(rest, torque) {
        return Ok(None);
    }
    let st = ws.stability();
    let tip = ws.gravity().kinematics().tip();
    let residual = (0..point.len())
        .map(|i| (tip[i] - point[i]).abs())
        .fold(0.0, f64::max);
    Ok(Some(Rest {
        within_limits: chain.within_limits(&q),
        q,
        rest,
        level,
        torque,
        stability: if rest.is_stop() {
            Stability::Stable
        } else {
            st.stability
        },
        margin: st.margin,
        residual,
        multiplicity: 1,
        family_dimension: 0,
        psi: None,
    }))
}

/// Relative size below which a singular value of the scaled equations' Jacobian counts as zero.
const RANK_TOLERANCE: f64 = 1e-8;

/// The local dimension of the rest set of kind `rest` at the workspace's configuration (see
/// [`Rest::family_dimension`]).
fn local_dimension(newton: &mut Newton<'_>, rest: RestKind) -> usize {
    let k = newton.ws.failure().joint().get();
    let (reach, torque_scale) = (newton.reach, newton.torque_scale);
    let ja = newton.ws.augmented_jacobian();
    let (rows, n) = ja.shape();
    let m = rows - 1;
    let free: Vec<usize> = (0..n).filter(|&c| !(rest.is_stop() && c == k)).collect();
    let used = if rest.is_stop() { m } else { m + 1 };
    let a = DMatrix::from_fn(used, free.len(), |r, c| {
        let scale = if r < m { reach } else { torque_scale };
        ja[(r, free[c])] / scale
    });
    // One-sided Jacobi (the gravity crate's): small singular values to high relative accuracy.
    // Should its sweeps not converge, the count is taken as of full rank (isolated).
    let Some(sv) = freeswing_gravity::singular_values(&a) else {
        return free.len().saturating_sub(used.min(free.len()));
    };
    let top = sv.first().copied().unwrap_or(0.0);
    let rank = sv.iter().filter(|v| **v > RANK_TOLERANCE * top).count();
    free.len().saturating_sub(rank)
}
