//! Predictor-corrector continuation of boundary curves (the paper's Section 3 and 4.A.2): start
//! points from seeded random configurations, an Euler predictor along the tangent (the null
//! vector of the stacked gradients, eqs. 46 and 48, oriented consistently), a Newton corrector back
//! onto the curve (the paper's feedback correction), step control by the corrector's behaviour and
//! a bound on the chord in tip space, closure detection, and a status for every curve.

use crate::rng::Rng;
use crate::system::{CurveKind, Problem, System, null_vector};
use freeswing_gravity::Stability;
use freeswing_model::{Chain, JointKind, ModelError, wrap_angle};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// How a traced curve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurveStatus {
    /// It returned to its start.
    Closed,
    /// It reached a joint limit (both directions traced up to the limits).
    JointLimit,
    /// The corrector failed at the smallest step.
    Lost,
    /// The step budget ran out.
    BudgetSpent,
}

impl CurveStatus {
    /// `"closed"`, `"joint_limit"`, `"lost"` or `"budget_spent"`.
    pub fn as_str(self) -> &'static str {
        match self {
            CurveStatus::Closed => "closed",
            CurveStatus::JointLimit => "joint_limit",
            CurveStatus::Lost => "lost",
            CurveStatus::BudgetSpent => "budget_spent",
        }
    }
}

/// One point of a traced curve.
#[derive(Clone, Debug, PartialEq)]
pub struct TracePoint {
    /// Joint values (revolute ones without a spring wrapped to `[-pi, pi)`).
    pub q: Vec<f64>,
    /// The tip in the base frame.
    pub tip: [f64; 3],
    /// Whether this zero-torque configuration is stable (eq. 24).
    pub stable: bool,
}

/// One traced curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Fold or stability change.
    pub kind: CurveKind,
    /// How it ended.
    pub status: CurveStatus,
    /// How many random starts converged onto it.
    pub starts: usize,
    /// Its points, in order.
    pub points: Vec<TracePoint>,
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
}

impl Default for TraceOptions {
    fn default() -> Self {
        TraceOptions {
            starts: 64,
            seed: 1,
            max_steps: 20_000,
            max_step: 0.05,
            max_tip_step: 0.01,
            kinds: vec![CurveKind::Fold, CurveKind::Stability],
        }
    }
}

/// A whole trace: every curve found, with how many starts were tried and converged.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// The curves.
    pub curves: Vec<Curve>,
    /// Starts tried.
    pub starts_tried: usize,
    /// Starts whose corrector converged onto a curve.
    pub starts_converged: usize,
}

/// Why a trace could not run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TraceError {
    /// A model error.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The boundary specifier could not be evaluated (for example its SVD did not converge).
    #[error(transparent)]
    Boundary(#[from] freeswing_gravity::BoundaryError),
    /// The problem is ill-posed.
    #[error("{0}")]
    Problem(String),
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
        let mut worst: f64 = 0.0;
        for i in 0..f.len() {
            let g = df.row(i).norm();
            let d = if g > 0.0 {
                f[i].abs() / g
            } else if f[i] == 0.0 {
                0.0
            } else {
                f64::INFINITY
            };
            worst = worst.max(d);
        }
        if worst <= CONVERGED {
            return Ok(Some(Corrected {
                x,
                df,
                iterations: it,
            }));
        }
        if it == max_iter || !worst.is_finite() {
            return Ok(None);
        }
        let gram = &df * df.transpose();
        let Some(y) = gram.lu().solve(&f) else {
            return Ok(None);
        };
        let mut step = -(df.transpose() * y);
        let norm = step.norm();
        if !norm.is_finite() {
            return Ok(None);
        }
        if norm > max_move {
            step *= max_move / norm;
        }
        x += step;
    }
    Ok(None)
}

fn q_distance(sys: &System<'_>, a: &[f64], b: &[f64]) -> f64 {
    let kinds = sys.chain().joints();
    a.iter()
        .zip(b)
        .zip(kinds)
        .map(|((x, y), j)| {
            if j.is_periodic() {
                wrap_angle(x - y).powi(2)
            } else {
                (x - y).powi(2)
            }
        })
        .sum::<f64>()
        .sqrt()
}

fn unit_tangent(df: &DMatrix<f64>) -> Option<DVector<f64>> {
    let t = null_vector(df);
    let n = t.norm();
    (n > 0.0 && n.is_finite()).then(|| t / n)
}

fn within_limits(chain: &Chain, q: &[f64]) -> bool {
    chain
        .joints()
        .iter()
        .zip(q)
        .all(|(j, v)| j.limits().is_none_or(|l| l.contains(*v)))
}

fn point(sys: &mut System<'_>, x: &DVector<f64>) -> Result<TracePoint, TraceError> {
    let n = sys.dof();
    let q: Vec<f64> = x.rows(0, n).iter().copied().collect();
    sys.ws.update(sys.chain(), &q)?;
    let tip = *sys.ws.kinematics().tip();
    let stable = sys.ws.stability(sys.problem.failed)?.stability == Stability::Stable;
    let joints = sys.chain().joints();
    let q = q
        .iter()
        .zip(joints)
        .map(|(v, j)| if j.is_periodic() { wrap_angle(*v) } else { *v })
        .collect();
    Ok(TracePoint {
        q,
        tip: [tip.x, tip.y, tip.z],
        stable,
    })
}

/// Follows the curve from `x0` along `t0`; returns the points after `x0` and how it ended.
fn follow(
    sys: &mut System<'_>,
    x0: &DVector<f64>,
    t0: &DVector<f64>,
    opts: &TraceOptions,
    reach: f64,
) -> Result<(Vec<DVector<f64>>, CurveStatus), TraceError> {
    let n = sys.dof();
    let chain = sys.chain();
    let start_q: Vec<f64> = x0.rows(0, n).iter().copied().collect();
    let mut x = x0.clone();
    let mut t = t0.clone();
    let mut h = opts.max_step / 4.0;
    let h_min = 1e-9;
    let mut out = Vec::new();
    let mut tip = {
        sys.ws.update(chain, &start_q)?;
        *sys.ws.kinematics().tip()
    };
    let mut travelled = 0.0;
    let mut jumped = false;
    for _ in 0..opts.max_steps {
        let mut pred = &x + &t * h;
        // Near a branch point (where a fold meets the healthy arm's own singularity, for
        // example) the corrector slows down and the tangent swings: there a longer step over the
        // point is tried once, with a looser check, before the curve counts as lost. For the
        // extended system the null vector is taken afresh at the predicted configuration (at the
        // branch point it turns within a plane, so extrapolating it is no guide).
        let (max_iter, max_turn) = if jumped { (12, 0.5) } else { (4, 0.9) };
        if jumped && sys.extended {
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
                let qn: Vec<f64> = c.x.rows(0, n).iter().copied().collect();
                sys.ws.update(chain, &qn)?;
                let tip_new = *sys.ws.kinematics().tip();
                let chord = (tip_new - tip).norm();
                match unit_tangent(&c.df) {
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
                return Ok((out, CurveStatus::Lost));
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
        if !within_limits(chain, &qn) {
            return Ok((out, CurveStatus::JointLimit));
        }
        travelled += h;
        // Closed: back within one step of the start after having gone somewhere.
        let back = q_distance(sys, &qn, &start_q);
        x = xn;
        t = tn;
        tip = tip_new;
        out.push(x.clone());
        if travelled > 4.0 * opts.max_step && back < 1.5 * h.max(opts.max_step / 4.0) {
            return Ok((out, CurveStatus::Closed));
        }
        if iterations <= 2 {
            h = (h * 1.5).min(opts.max_step);
        }
    }
    Ok((out, CurveStatus::BudgetSpent))
}

fn random_start(sys: &mut System<'_>, rng: &mut Rng) -> Result<DVector<f64>, TraceError> {
    let n = sys.dof();
    let q: Vec<f64> = sys
        .chain()
        .joints()
        .iter()
        .map(|j| match (j.kind(), j.limits()) {
            (_, Some(l)) => rng.uniform(l.lower, l.upper),
            (JointKind::Revolute, None) => rng.uniform(-PI, PI),
            (JointKind::Prismatic, None) => rng.uniform(-1.0, 1.0),
        })
        .collect();
    let mut x = DVector::zeros(sys.dim());
    for i in 0..n {
        x[i] = q[i];
    }
    if sys.extended {
        let l = sys.initial_lambda(&q)?;
        for i in 0..l.len() {
            x[n + i] = l[i];
        }
    }
    Ok(x)
}

/// Traces the boundary curves of `problem` on `chain`.
pub fn trace(chain: &Chain, problem: &Problem, opts: &TraceOptions) -> Result<Trace, TraceError> {
    let n = chain.dof();
    let m = problem.task.count();
    let slice = usize::from(problem.plane.is_some());
    if n < m + slice {
        return Err(TraceError::Problem(format!(
            "{n} joints cannot trace a curve in a {m}-dimensional task space{}",
            if slice > 0 { " with a slice plane" } else { "" }
        )));
    }
    if problem.failed.get() >= n {
        return Err(ModelError::JointOutOfRange {
            number: problem.failed.number(),
            dof: n,
        }
        .into());
    }
    if m == 3 && problem.plane.is_none() {
        return Err(TraceError::Problem(
            "a spatial arm's boundary is a surface: give a slice plane (eq. 48)".into(),
        ));
    }
    let reach = chain.reach().unwrap_or(1.0).max(1e-9);
    let mut rng = Rng::new(opts.seed);
    let mut curves: Vec<Curve> = Vec::new();
    let mut tried = 0;
    let mut converged = 0;
    for &kind in &opts.kinds {
        let mut sys = System::new(chain, problem.clone(), kind);
        for _ in 0..opts.starts {
            tried += 1;
            let x0 = random_start(&mut sys, &mut rng)?;
            let Some(c) = correct(&mut sys, &x0, 60, 0.3)? else {
                continue;
            };
            converged += 1;
            let q0: Vec<f64> = c.x.rows(0, n).iter().copied().collect();
            if !within_limits(chain, &q0) {
                continue;
            }
            // Already on a traced curve?
            let near = curves.iter().position(|cv| {
                cv.kind == kind
                    && cv
                        .points
                        .iter()
                        .any(|p| q_distance(&sys, &p.q, &q0) < 2.0 * opts.max_step)
            });
            if let Some(i) = near {
                curves[i].starts += 1;
                continue;
            }
            let Some(t0) = unit_tangent(&c.df) else {
                continue;
            };
            let (fwd, status) = follow(&mut sys, &c.x, &t0, opts, reach)?;
            let (mut xs, status) = if status == CurveStatus::Closed {
                let mut xs = vec![c.x.clone()];
                xs.extend(fwd);
                (xs, status)
            } else {
                let (back, status_back) = follow(&mut sys, &c.x, &(-&t0), opts, reach)?;
                let mut xs: Vec<DVector<f64>> = back.into_iter().rev().collect();
                xs.push(c.x.clone());
                xs.extend(fwd);
                // The worse of the two ends describes the curve.
                let s = match (status, status_back) {
                    (CurveStatus::Lost, _) | (_, CurveStatus::Lost) => CurveStatus::Lost,
                    (CurveStatus::BudgetSpent, _) | (_, CurveStatus::BudgetSpent) => {
                        CurveStatus::BudgetSpent
                    }
                    _ => CurveStatus::JointLimit,
                };
                (xs, s)
            };
            let points = xs
                .drain(..)
                .map(|x| point(&mut sys, &x))
                .collect::<Result<Vec<_>, _>>()?;
            curves.push(Curve {
                kind,
                status,
                starts: 1,
                points,
            });
        }
    }
    Ok(Trace {
        curves,
        starts_tried: tried,
        starts_converged: converged,
    })
}
