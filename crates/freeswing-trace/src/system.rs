//! The equations whose solution set is a boundary curve, with their Jacobian.
//!
//! * **Fold curves** (the boundary condition, eqs. 21, 28, 35): `tau_k = level` and
//!   `aleph_k = 0`. For a square augmented Jacobian (`n = m + 1`) the unknowns are `q` and the
//!   equations `[tau_k - level, det J_A]` with gradients from eq. 36. For a redundant arm
//!   (`n > m + 1`) the determinant does not exist and the smallest singular value is not smooth at
//!   zero, so the extended system is used: unknowns `(q, lambda)` with `lambda` a left null vector
//!   of `J_A`, equations `[J_A^T lambda, |lambda|^2 - 1, tau_k - level]`.
//! * **Stability-change curves**: `tau_k = level` and `d tau_k / d q_k = 0` (the margin of eq. 24
//!   through zero), gradient from the Hessian of `tau_k`.
//!
//! Spatial arms add the slice `v . f(q) = c` (eq. 48).

use crate::error::TraceError;
use crate::plane::Plane;
use freeswing_gravity::FailureWorkspace;
use freeswing_model::{Chain, Failure, JacobianRows, Level};
use nalgebra::{DMatrix, DVector};

/// Which kind of curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurveKind {
    /// `aleph_k = 0`: a fold of the zero-torque set, where solution counts change by two.
    Fold,
    /// The stability margin through zero while `tau_k` is at its level.
    Stability,
}

impl CurveKind {
    /// `"fold"` or `"stability"`.
    pub fn as_str(self) -> &'static str {
        match self {
            CurveKind::Fold => "fold",
            CurveKind::Stability => "stability",
        }
    }
}

/// Evaluates the curve equations of one kind at one torque level; owns the per-point workspace.
pub(crate) struct System<'c> {
    pub(crate) ws: FailureWorkspace<'c>,
    level: Level,
    plane: Option<Plane>,
    pub(crate) kind: CurveKind,
    /// Whether the unknowns include the null vector `lambda` (redundant arms, fold curves).
    pub(crate) extended: bool,
    jac: DMatrix<f64>,
    djac: Vec<DMatrix<f64>>,
    hess: DMatrix<f64>,
    grad: DVector<f64>,
    q: Vec<f64>,
}

impl<'c> System<'c> {
    pub(crate) fn new(
        failure: &Failure<'c>,
        level: Level,
        plane: Option<Plane>,
        kind: CurveKind,
    ) -> System<'c> {
        let n = failure.chain().dof();
        let m = failure.task().count();
        System {
            ws: FailureWorkspace::new(failure),
            level,
            plane,
            extended: kind == CurveKind::Fold && n > m + 1,
            kind,
            jac: DMatrix::zeros(m, n),
            djac: Vec::with_capacity(n),
            hess: DMatrix::zeros(n, n),
            grad: DVector::zeros(n),
            q: vec![0.0; n],
        }
    }

    pub(crate) fn chain(&self) -> &'c Chain {
        self.ws.failure().chain()
    }

    pub(crate) fn dof(&self) -> usize {
        self.q.len()
    }

    fn task(&self) -> JacobianRows {
        self.ws.failure().task()
    }

    /// Number of unknowns.
    pub(crate) fn dim(&self) -> usize {
        let n = self.dof();
        if self.extended {
            n + self.task().count() + 1
        } else {
            n
        }
    }

    /// Moves the workspace to the joint values in the first `n` entries of `x`.
    pub(crate) fn set(&mut self, x: &DVector<f64>) -> Result<(), TraceError> {
        let n = self.dof();
        for (q, v) in self.q.iter_mut().zip(x.rows(0, n).iter()) {
            *q = *v;
        }
        self.ws.update(&self.q)?;
        Ok(())
    }

    /// Residual `F(x)` and Jacobian `DF(x)` (`dim - 1` rows).
    pub(crate) fn eval(
        &mut self,
        x: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), TraceError> {
        let n = self.dof();
        let task = self.task();
        let m = task.count();
        self.set(x)?;
        let rows = self.dim() - 1;
        let cols = self.dim();
        let mut f = DVector::zeros(rows);
        let mut df = DMatrix::zeros(rows, cols);
        let residual = self.ws.residual(self.level);
        self.ws.tau_gradient_into(&mut self.grad);
        let k = self.ws.failure().joint().get();
        let mut r = 0;
        if self.extended {
            let lambda = x.rows(n, m + 1).into_owned();
            let ja = self.ws.augmented_jacobian().clone();
            // J_A^T lambda = 0
            let jtl = ja.transpose() * &lambda;
            self.ws.tau_hessian_into(&mut self.hess);
            for i in 0..n {
                f[r + i] = jtl[i];
            }
            self.ws
                .gravity()
                .kinematics()
                .jacobian_derivatives_into(task, &mut self.djac);
            for j in 0..n {
                let djac = &self.djac[j];
                // d/dq_j (J_A^T lambda)_i = sum_r lambda_r dJ_A[r, i]/dq_j
                for i in 0..n {
                    let mut v = 0.0;
                    for rr in 0..m {
                        v += lambda[rr] * djac[(rr, i)];
                    }
                    v += lambda[m] * self.hess[(j, i)];
                    df[(r + i, j)] = v;
                }
            }
            for i in 0..n {
                for rr in 0..=m {
                    df[(r + i, n + rr)] = ja[(rr, i)];
                }
            }
            r += n;
            f[r] = lambda.norm_squared() - 1.0;
            for rr in 0..=m {
                df[(r, n + rr)] = 2.0 * lambda[rr];
            }
            r += 1;
            f[r] = residual;
            for j in 0..n {
                df[(r, j)] = self.grad[j];
            }
            r += 1;
        } else {
            f[r] = residual;
            for j in 0..n {
                df[(r, j)] = self.grad[j];
            }
            r += 1;
            match self.kind {
                CurveKind::Fold => {
                    let v = self.ws.boundary_specifier()?;
                    f[r] = v;
                    for j in 0..n {
                        df[(r, j)] = self.ws.specifier_gradient()[j];
                    }
                }
                CurveKind::Stability => {
                    // The margin d tau_k / d q_k and its gradient (row k of the Hessian).
                    self.ws.tau_hessian_into(&mut self.hess);
                    f[r] = self.grad[k];
                    for j in 0..n {
                        df[(r, j)] = self.hess[(k, j)];
                    }
                }
            }
            r += 1;
        }
        if let Some(plane) = self.plane {
            let kin = self.ws.gravity().kinematics();
            kin.jacobian_into(JacobianRows::Position, &mut self.jac);
            let normal = plane.normal();
            f[r] = normal.dot(kin.tip()) - plane.offset();
            for j in 0..n {
                df[(r, j)] = normal.x * self.jac[(0, j)]
                    + normal.y * self.jac[(1, j)]
                    + normal.z * self.jac[(2, j)];
            }
        }
        Ok((f, df))
    }

    /// A starting null vector `lambda` for the extended system at `q`: the left singular vector of
    /// the smallest singular value of `J_A`.
    pub(crate) fn initial_lambda(&mut self, q: &[f64]) -> Result<DVector<f64>, TraceError> {
        self.ws.update(q)?;
        let triplet = self.ws.smallest_singular_triplet()?;
        Ok(DVector::from_column_slice(triplet.u))
    }
}

/// The null vector of a `(d - 1) x d` matrix by signed minors (the generalised cross product; for
/// `d = 3` it is eq. 46's cross product of the two gradients). Zero when the rows are dependent.
pub(crate) fn null_vector(df: &DMatrix<f64>) -> DVector<f64> {
    let (r, d) = df.shape();
    debug_assert_eq!(r + 1, d);
    let mut t = DVector::zeros(d);
    for i in 0..d {
        let minor = df.clone().remove_column(i);
        let det = if r == 0 { 1.0 } else { minor.determinant() };
        t[i] = if i % 2 == 0 { det } else { -det };
    }
    t
}
