//! Extremes of the tip over the rest configurations in the slice: where the post-failure
//! workspace ends in a given direction, found by optimisation rather than by chance.
//!
//! For an in-plane direction `d` the tip's extent `d . f(q)` is maximised over the free rests
//! `tau_K(q) = tau` (the failure's torque level, eq. 11) in the slice `v . f(q) = c` (eq. 48),
//! with every actuated joint within its limits and the failed joint within its stops, and
//! optionally over the stable rests alone (the margin of eq. 24 non-negative). At a maximum the
//! direction lies in the row space of the active constraints' gradients (Lagrange): with no
//! limit and no margin active that is a rank loss of `[J; grad tau_K]` restricted to the slice,
//! a point of a fold (eqs. 21, 28, 35); with a joint at a limit, a point of its joint-limit curve;
//! with the margin active, a point of the stability boundary. Each is a start for the tracer
//! aimed at a boundary that random starts may never hit (a small link, a wide joint range).
//!
//! The method is gradient projection with an active set: step along the objective's gradient
//! projected onto the tangent of the active constraints, restore the constraints by minimum-norm
//! Newton steps, clamp at limits (activating them), release a limit or the margin when its
//! multiplier says the objective pulls away from it. Work is bounded by
//! [`ExtremeOptions::max_iterations`] per run.

use crate::error::TraceError;
use crate::plane::Plane;
use freeswing_gravity::{FailureWorkspace, NeutralReason, Stability};
use freeswing_model::OptionProblem;
use freeswing_model::{Failure, JacobianRows, JointIndex, Level, Vec3};
use freeswing_polyroot::rng::SplitMix64;
use freeswing_rests::newton;
use freeswing_rests::starts::random_configuration;
use nalgebra::{DMatrix, DVector};

/// Choices for the search of extremes.
#[derive(Clone, Debug, PartialEq)]
pub struct ExtremeOptions {
    /// In-plane directions, evenly spread over the full turn.
    pub directions: usize,
    /// Runs per direction, torque level and rest set (all rests, stable rests), each from its
    /// own random rest.
    pub starts: usize,
    /// Seed of the starting rests.
    pub seed: u64,
    /// Most gradient-projection iterations per run.
    pub max_iterations: usize,
}

/// The most directions a search accepts.
pub const MAX_EXTREME_DIRECTIONS: usize = 4096;
/// The most runs per direction a search accepts.
pub const MAX_EXTREME_STARTS: usize = 1024;
/// The most iterations per run a search accepts.
pub const MAX_EXTREME_ITERATIONS: usize = 100_000;

impl Default for ExtremeOptions {
    /// 16 directions, 3 runs each, seed 1, 300 iterations per run.
    fn default() -> Self {
        ExtremeOptions {
            directions: 16,
            starts: 3,
            seed: 1,
            max_iterations: 1000,
        }
    }
}

impl ExtremeOptions {
    /// Checks every choice against its bound (each at least 1).
    pub fn validate(&self) -> Result<(), TraceError> {
        for (option, v, most) in [
            (
                "extreme directions",
                self.directions,
                MAX_EXTREME_DIRECTIONS,
            ),
            ("extreme starts", self.starts, MAX_EXTREME_STARTS),
            (
                "extreme iterations",
                self.max_iterations,
                MAX_EXTREME_ITERATIONS,
            ),
        ] {
            OptionProblem::count(v, 1, most)
                .map_err(|problem| TraceError::BadOption { option, problem })?;
        }
        Ok(())
    }
}

/// A joint held at a limit (an actuated joint) or a stop (the failed joint) at an extreme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    /// The joint.
    pub joint: JointIndex,
    /// The limit's value.
    pub value: f64,
}

/// One extreme of the tip over the rests in the slice.
#[derive(Clone, Debug, PartialEq)]
pub struct Extreme {
    /// The unit direction `d` in the base frame (in the slice plane).
    pub direction: [f64; 3],
    /// The torque level of the rests.
    pub level: Level,
    /// Whether the maximum was taken over stable rests only.
    pub stable_only: bool,
    /// The configuration.
    pub q: Vec<f64>,
    /// Its tip.
    pub tip: [f64; 3],
    /// Its stability.
    pub stability: Stability,
    /// The joints at a limit there.
    pub bounds: Vec<Bound>,
    /// Whether the stability margin is held at zero there (the stable rests end).
    pub on_margin: bool,
    /// Whether the failed axis is parallel to gravity there (a neutral rest whatever the joints
    /// after it do: the extreme lies on a neutral curve, [`crate::CurveKind::Neutral`]).
    pub neutral: bool,
    /// Whether the projected gradient fell below its tolerance (else the run stopped at its
    /// iteration budget or could not step further; the point is still a rest, just not known to
    /// be extreme).
    pub converged: bool,
    /// Iterations used.
    pub iterations: usize,
}

impl Extreme {
    /// What kind of boundary point it is: a fold point (nothing active), a point of one
    /// joint-limit curve, a point of the stability boundary, or a corner where several meet.
    pub fn is_fold(&self) -> bool {
        self.bounds.is_empty() && !self.on_margin && !self.neutral
    }
}

/// What constrains a run: which joints are at a bound, whether the margin is held.
#[derive(Clone, Debug, Default)]
struct Active {
    bounds: Vec<Bound>,
    margin: bool,
}

struct Runner<'c> {
    ws: FailureWorkspace<'c>,
    plane: Option<Plane>,
    level: Level,
    jac: DMatrix<f64>,
    grad: DVector<f64>,
    hess: DMatrix<f64>,
    /// Bounds per joint: limits of actuated joints, stops of the failed joint.
    boxes: Vec<Option<(f64, f64)>>,
}

/// Constraint residuals are converged within this distance in joint space.
const RESTORED: f64 = 1e-12;

impl<'c> Runner<'c> {
    fn set(&mut self, q: &[f64]) -> Result<(), TraceError> {
        self.ws.update(q)?;
        Ok(())
    }

    fn tip(&self) -> Vec3 {
        *self.ws.gravity().kinematics().tip()
    }

    /// Equality rows (residual, gradient) of the active set at the current configuration:
    /// the torque level, the slice, the margin when active, the bounds.
    fn rows(&mut self, active: &Active) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.ws.q().len();
        let k = self.ws.failure().joint().get();
        let count = 1
            + usize::from(self.plane.is_some())
            + usize::from(active.margin)
            + active.bounds.len();
        let mut r = DVector::zeros(count);
        let mut c = DMatrix::zeros(count, n);
        self.ws.tau_gradient_into(&mut self.grad);
        r[0] = self.ws.residual(self.level);
        c.row_mut(0).copy_from(&self.grad.transpose());
        let mut row = 1;
        if let Some(plane) = self.plane {
            let kin = self.ws.gravity().kinematics();
            r[row] = plane.equation_into(kin, &mut self.jac, |j, g| c[(row, j)] = g);
            row += 1;
        }
        if active.margin {
            self.ws.tau_hessian_into(&mut self.hess);
            r[row] = self.ws.margin();
            c.row_mut(row).copy_from(&self.hess.row(k));
            row += 1;
        }
        for b in &active.bounds {
            r[row] = self.ws.q()[b.joint.get()] - b.value;
            c[(row, b.joint.get())] = 1.0;
            row += 1;
        }
        (r, c)
    }

    /// Minimum-norm Newton steps onto the active constraints from `q`; `None` when they do not
    /// converge in 30 iterations.
    fn restore(&mut self, q: &[f64], active: &Active) -> Result<Option<Vec<f64>>, TraceError> {
        let mut x = q.to_vec();
        for _ in 0..30 {
            self.set(&x)?;
            let (r, c) = self.rows(active);
            let worst = newton::distance(&r, &c);
            if worst <= RESTORED {
                return Ok(Some(x));
            }
            if !worst.is_finite() {
                return Ok(None);
            }
            let Some(step) = newton::min_norm_step(&r, &c, 0.3) else {
                return Ok(None);
            };
            for (xi, s) in x.iter_mut().zip(step.iter()) {
                *xi += s;
            }
        }
        Ok(None)
    }

    /// Restores `q` onto the active constraints, then clamps any joint that left its bounds
    /// (activating it) and restores again, a few times; `None` when that fails.
    fn feasible(&mut self, q: &[f64], active: &mut Active) -> Result<Option<Vec<f64>>, TraceError> {
        let mut x = q.to_vec();
        for _ in 0..4 {
            let Some(y) = self.restore(&x, active)? else {
                return Ok(None);
            };
            let mut clamped = false;
            x = y;
            for (j, b) in self.boxes.iter().enumerate() {
                let Some((lo, hi)) = *b else { continue };
                if active.bounds.iter().any(|h| h.joint.get() == j) {
                    continue;
                }
                let v = if x[j] < lo {
                    lo
                } else if x[j] > hi {
                    hi
                } else {
                    continue;
                };
                x[j] = v;
                active.bounds.push(Bound {
                    joint: JointIndex::new(j),
                    value: v,
                });
                clamped = true;
            }
            if !clamped {
                return Ok(Some(x));
            }
        }
        Ok(None)
    }
}

/// The directions: `count` unit vectors evenly spread in the slice plane (the base x-y plane for
/// a planar arm).
fn directions(plane: Option<Plane>, count: usize) -> Vec<Vec3> {
    let (u, v) = plane.map_or((Vec3::x(), Vec3::y()), |p| p.axes());
    (0..count)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / count as f64;
            u * a.cos() + v * a.sin()
        })
        .collect()
}

/// One run: from a random rest (stable when `stable_only`), gradient projection towards `d`.
fn run(
    runner: &mut Runner<'_>,
    d: &Vec3,
    stable_only: bool,
    rng: &mut SplitMix64,
    max_iterations: usize,
) -> Result<Option<Extreme>, TraceError> {
    let failure = *runner.ws.failure();
    // A starting rest: a few random configurations restored onto the rest set.
    let mut start = None;
    for _ in 0..24 {
        let q0: Vec<f64> = random_configuration(&failure, rng);
        let mut active = Active::default();
        if let Some(q) = runner.feasible(&q0, &mut active)? {
            runner.set(&q)?;
            if !stable_only || runner.ws.margin() > 0.0 {
                start = Some((q, active));
                break;
            }
        }
    }
    let Some((mut q, mut active)) = start else {
        return Ok(None);
    };
    let objective = |r: &mut Runner<'_>, q: &[f64]| -> Result<f64, TraceError> {
        r.set(q)?;
        Ok(d.dot(&r.tip()))
    };
    let mut f = objective(runner, &q)?;
    let mut alpha = 0.05;
    let mut converged = false;
    let mut iterations = 0;
    while iterations < max_iterations {
        iterations += 1;
        runner.set(&q)?;
        runner
            .ws
            .gravity()
            .kinematics()
            .jacobian_into(JacobianRows::Position, &mut runner.jac);
        let g = runner.jac.transpose() * DVector::from_column_slice(d.as_slice());
        // Project onto the tangent of the active set; release the worst wrongly signed one.
        let p = loop {
            let (_, c) = runner.rows(&active);
            let Some(mu) = (&c * c.transpose()).lu().solve(&(&c * &g)) else {
                return Ok(None);
            };
            let p = &g - c.transpose() * &mu;
            let first = 1 + usize::from(runner.plane.is_some());
            let mut worst: Option<(usize, f64)> = None;
            let mut row = first;
            let mut consider = |idx: usize, wrong: f64| {
                if wrong > 1e-12 * g.norm().max(1e-300) && worst.is_none_or(|(_, w)| wrong > w) {
                    worst = Some((idx, wrong));
                }
            };
            if active.margin {
                // margin >= 0 kept: the objective must pull towards smaller margins (mu <= 0).
                consider(usize::MAX, mu[row]);
                row += 1;
            }
            for (i, b) in active.bounds.iter().enumerate() {
                let upper = runner.boxes[b.joint.get()]
                    .is_some_and(|(lo, hi)| (b.value - hi).abs() <= (b.value - lo).abs());
                let m = mu[row + i];
                consider(i, if upper { -m } else { m });
            }
            match worst {
                Some((usize::MAX, _)) => active.margin = false,
                Some((i, _)) => {
                    active.bounds.remove(i);
                }
                None => break p,
            }
        };
        let pn = p.norm();
        if pn <= 1e-6 * g.norm() || pn <= 1e-14 {
            converged = true;
            break;
        }
        // A step along p, restored; halved until the objective rises.
        let mut stepped = false;
        while alpha > 1e-12 {
            let trial: Vec<f64> = q
                .iter()
                .zip(p.iter())
                .map(|(a, b)| a + alpha * b / pn)
                .collect();
            let mut next_active = active.clone();
            let mut candidate = runner.feasible(&trial, &mut next_active)?;
            if stable_only && let Some(c) = &candidate {
                runner.set(c)?;
                if runner.ws.margin() < 0.0 {
                    // The stable rests end on the way: land on the margin's zero.
                    next_active.margin = true;
                    candidate = runner.feasible(c, &mut next_active)?;
                }
            }
            if let Some(c) = candidate {
                let fc = objective(runner, &c)?;
                if fc > f {
                    q = c;
                    f = fc;
                    active = next_active;
                    alpha = (alpha * 1.5).min(0.3);
                    stepped = true;
                    break;
                }
            }
            alpha *= 0.5;
        }
        if !stepped {
            break;
        }
    }
    runner.set(&q)?;
    let tip = runner.tip();
    let report = runner.ws.stability();
    let stability = report.stability;
    let neutral = report.neutral_reason == Some(NeutralReason::AxisAlongGravity);
    let mut bounds = active.bounds.clone();
    bounds.sort_by_key(|b| b.joint);
    Ok(Some(Extreme {
        direction: [d.x, d.y, d.z],
        level: runner.level,
        stable_only,
        q,
        tip: [tip.x, tip.y, tip.z],
        stability,
        bounds,
        on_margin: active.margin,
        neutral,
        converged,
        iterations,
    }))
}

/// The extremes of the tip over the free rests of `failure` in the slice `plane` (none for a
/// planar arm): per torque level ([`Failure::levels`]), direction and rest set (all free rests,
/// then the stable ones) `opts.starts` runs from random rests. Runs that find no starting rest
/// are left out. Stop rests are not searched (their boundaries are the stop and release curves).
///
/// ```
/// use freeswing_model::{Failure, embedded};
/// use freeswing_trace::{ExtremeOptions, extremes};
/// let arm = embedded::load("paper-planar")?;
/// let failure = Failure::from_number(&arm, 2)?;
/// let opts = ExtremeOptions { directions: 4, starts: 1, ..Default::default() };
/// let found = extremes(&failure, None, &opts)?;
/// assert!(found.iter().any(|e| e.converged && e.is_fold()));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn extremes(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    opts: &ExtremeOptions,
) -> Result<Vec<Extreme>, TraceError> {
    opts.validate()?;
    let plane = Plane::check_for(failure, plane)?;
    let chain = failure.chain();
    let n = chain.dof();
    let k = failure.joint().get();
    let boxes = (0..n)
        .map(|j| {
            failure
                .limits(JointIndex::new(j))
                .filter(|_| j != k || failure.stops().is_some())
                .map(|l| (l.lower, l.upper))
        })
        .collect();
    let mut out = Vec::new();
    let mut rng = SplitMix64::new(opts.seed);
    for &level in failure.levels() {
        let mut runner = Runner {
            ws: FailureWorkspace::new(failure),
            plane,
            level,
            jac: DMatrix::zeros(3, n),
            grad: DVector::zeros(n),
            hess: DMatrix::zeros(n, n),
            boxes: Vec::clone(&boxes),
        };
        for d in directions(plane, opts.directions) {
            for stable_only in [false, true] {
                for _ in 0..opts.starts {
                    if let Some(e) =
                        run(&mut runner, &d, stable_only, &mut rng, opts.max_iterations)?
                    {
                        out.push(e);
                    }
                }
            }
        }
    }
    Ok(out)
}
