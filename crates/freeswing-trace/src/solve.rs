//! The general zero-torque solver: damped Newton (Levenberg-Marquardt) on
//! `[f(q) - p; tau_k(q) - alpha] = 0` from seeded random starts, with bounded iterations, a
//! convergence status per start, and solutions deduplicated (angles compared modulo 2 pi).

use crate::rng::Rng;
use crate::tracer::TraceError;
use freeswing_gravity::{GravityWorkspace, Stability};
use freeswing_model::{Chain, JacobianRows, JointIndex, JointKind, wrap_angle};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Choices for the numeric solver.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveOptions {
    /// Random starting configurations.
    pub starts: usize,
    /// Seed of the starts.
    pub seed: u64,
    /// The torque the failed joint still holds (0 for a full failure).
    pub alpha: f64,
    /// Most iterations per start.
    pub max_iterations: usize,
}

impl Default for SolveOptions {
    fn default() -> Self {
        SolveOptions {
            starts: 200,
            seed: 1,
            alpha: 0.0,
            max_iterations: 100,
        }
    }
}

/// One configuration found.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericSolution {
    /// Joint values (periodic ones wrapped to `[-pi, pi)`).
    pub q: Vec<f64>,
    /// Stability for the failed joint.
    pub stability: Stability,
    /// The stability margin `d tau_k / d q_k`.
    pub margin: f64,
    /// Tip position error (m).
    pub residual: f64,
    /// Within the joint limits.
    pub within_limits: bool,
    /// How many starts converged to it.
    pub starts: usize,
}

/// What the solver found.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericSolve {
    /// Distinct configurations.
    pub solutions: Vec<NumericSolution>,
    /// Starts tried.
    pub starts: usize,
    /// Starts that converged.
    pub converged: usize,
    /// The arm has more joints than the task dimension plus one: the zero-torque configurations
    /// reaching a point form a family, of which these are samples.
    pub redundant: bool,
}

/// Newton steps on `[f(q) - p; tau_k - alpha] = 0` from `q` (Levenberg-Marquardt damped);
/// `Some(q)` when it converges within `max_iterations`.
#[allow(clippy::too_many_arguments)]
fn converge(
    chain: &Chain,
    ws: &mut GravityWorkspace,
    k: JointIndex,
    task: JacobianRows,
    alpha: f64,
    point: &[f64],
    mut q: Vec<f64>,
    max_iterations: usize,
) -> Result<Option<Vec<f64>>, TraceError> {
    let n = chain.dof();
    let m = task.count();
    let reach = chain.reach().unwrap_or(1.0).max(1e-9);
    let torque_scale = chain.total_mass() * chain.gravity().norm() * reach + 1e-300;
    let mut jac = DMatrix::zeros(m, n);
    let mut grad = DVector::zeros(n);
    let residual = |ws: &GravityWorkspace| -> DVector<f64> {
        let tip = ws.kinematics().tip();
        let mut r = DVector::zeros(m + 1);
        for i in 0..m {
            r[i] = (tip[i] - point[i]) / reach;
        }
        r[m] = (ws.tau(k).unwrap_or(f64::NAN) - alpha) / torque_scale;
        r
    };
    ws.update(chain, &q)?;
    let mut r = residual(ws);
    let mut mu = 1e-3;
    for _ in 0..max_iterations {
        if r.amax() <= 1e-13 {
            return Ok(Some(q));
        }
        ws.kinematics().jacobian_into(task, &mut jac);
        ws.tau_gradient_into(k, &mut grad)?;
        let mut j = DMatrix::zeros(m + 1, n);
        for c in 0..n {
            for i in 0..m {
                j[(i, c)] = jac[(i, c)] / reach;
            }
            j[(m, c)] = grad[c] / torque_scale;
        }
        // Levenberg-Marquardt in the form that suits both shapes: (J^T J + mu I) d = -J^T r.
        let a = j.transpose() * &j + DMatrix::identity(n, n) * mu;
        let Some(step) = a.lu().solve(&(-(j.transpose() * &r))) else {
            break;
        };
        let trial: Vec<f64> = q.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
        ws.update(chain, &trial)?;
        let rt = residual(ws);
        if rt.norm() < r.norm() {
            q = trial;
            r = rt;
            mu = (mu * 0.3).max(1e-15);
        } else {
            ws.update(chain, &q)?;
            mu *= 10.0;
            if mu > 1e8 {
                break;
            }
        }
    }
    Ok((r.amax() <= 1e-13).then_some(q))
}

/// Continues a zero-torque configuration `q` reaching `from` along the straight path to `to`
/// in `steps` steps, correcting at each; `None` when the configuration is lost on the way (it
/// meets a fold: it merges with another and both vanish).
#[allow(clippy::too_many_arguments)]
pub fn continue_solution(
    chain: &Chain,
    k: JointIndex,
    task: JacobianRows,
    alpha: f64,
    q: &[f64],
    from: &[f64],
    to: &[f64],
    steps: usize,
) -> Result<Option<Vec<f64>>, TraceError> {
    let m = task.count();
    if from.len() != m || to.len() != m {
        return Err(TraceError::Problem(format!("points need {m} coordinates")));
    }
    let mut ws = GravityWorkspace::new(chain);
    let mut q = q.to_vec();
    let steps = steps.max(1);
    for s in 1..=steps {
        let t = s as f64 / steps as f64;
        let p: Vec<f64> = from.iter().zip(to).map(|(a, b)| a + t * (b - a)).collect();
        match converge(chain, &mut ws, k, task, alpha, &p, q.clone(), 30)? {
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
    Ok(Some(q))
}

/// Every zero-torque configuration of joint `k` reaching `point` (task coordinates: x, y for
/// `PlanarXY`, x, y, z for `Position`) that the starts find.
pub fn solve_zero_torque(
    chain: &Chain,
    k: JointIndex,
    point: &[f64],
    task: JacobianRows,
    opts: &SolveOptions,
) -> Result<NumericSolve, TraceError> {
    let n = chain.dof();
    let m = task.count();
    if point.len() != m || point.iter().any(|v| !v.is_finite()) {
        return Err(TraceError::Problem(format!(
            "the point needs {m} finite coordinates, got {point:?}"
        )));
    }
    if k.get() >= n {
        return Err(freeswing_model::ModelError::JointOutOfRange {
            number: k.number(),
            dof: n,
        }
        .into());
    }
    let reach = chain.reach().unwrap_or(1.0).max(1e-9);
    let mut ws = GravityWorkspace::new(chain);
    let mut rng = Rng::new(opts.seed);
    let mut found: Vec<NumericSolution> = Vec::new();
    let mut converged = 0;
    for _ in 0..opts.starts {
        let q: Vec<f64> = chain
            .joints()
            .iter()
            .map(|j| match (j.kind(), j.limits()) {
                (_, Some(l)) => rng.uniform(l.lower, l.upper),
                (JointKind::Revolute, None) => rng.uniform(-PI, PI),
                (JointKind::Prismatic, None) => rng.uniform(-reach, reach),
            })
            .collect();
        let Some(q) = converge(
            chain,
            &mut ws,
            k,
            task,
            opts.alpha,
            point,
            q,
            opts.max_iterations,
        )?
        else {
            continue;
        };

        converged += 1;
        let qw: Vec<f64> = q
            .iter()
            .zip(chain.joints())
            .map(|(v, j)| if j.is_periodic() { wrap_angle(*v) } else { *v })
            .collect();
        if let Some(s) = found.iter_mut().find(|s| {
            s.q.iter().zip(&qw).zip(chain.joints()).all(|((a, b), j)| {
                let d = if j.is_periodic() {
                    wrap_angle(a - b)
                } else {
                    a - b
                };
                d.abs() < 1e-6
            })
        }) {
            s.starts += 1;
            continue;
        }
        ws.update(chain, &qw)?;
        let st = ws.stability(k)?;
        let tip = ws.kinematics().tip();
        let residual = (0..m)
            .map(|i| (tip[i] - point[i]).abs())
            .fold(0.0, f64::max);
        found.push(NumericSolution {
            within_limits: chain
                .joints()
                .iter()
                .zip(&qw)
                .all(|(j, v)| j.limits().is_none_or(|l| l.contains(*v))),
            q: qw,
            stability: st.stability,
            margin: st.margin,
            residual,
            starts: 1,
        });
    }
    found.sort_by(|a, b| a.q.partial_cmp(&b.q).unwrap_or(std::cmp::Ordering::Equal));
    Ok(NumericSolve {
        solutions: found,
        starts: opts.starts,
        converged,
        redundant: n > m + 1,
    })
}
