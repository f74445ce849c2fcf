//! The equations whose solution set is a boundary curve, with their Jacobian.
//!
//! * **Fold curves** (the boundary condition, eqs. 21, 28, 35): `tau_k = alpha` and `aleph_k = 0`.
//!   For a square augmented Jacobian (`n = m + 1`) the unknowns are `q` and the equations
//!   `[tau_k - alpha, det J_A]` with gradients from eq. 36. For a redundant arm (`n > m + 1`) the
//!   determinant does not exist and the smallest singular value is not smooth at zero, so the
//!   extended system is used: unknowns `(q, lambda)` with `lambda` a left null vector of `J_A`,
//!   equations `[J_A^T lambda, |lambda|^2 - 1, tau_k - alpha]`.
//! * **Stability-change curves**: `tau_k = alpha` and `d tau_k / d q_k = 0` (the margin of eq. 24
//!   through zero), gradient from the Hessian of `tau_k`.
//!
//! Spatial arms add the slice `v . f(q) = c` (eq. 48).

use crate::tracer::TraceError;
use freeswing_gravity::{BoundaryWorkspace, GravityWorkspace};
use freeswing_model::{Chain, JacobianRows, JointIndex, Vec3};
use nalgebra::{DMatrix, DVector};

/// Which kind of curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CurveKind {
    /// `aleph_k = 0`: a fold of the zero-torque set, where solution counts change by two.
    Fold,
    /// The stability margin through zero while `tau_k = alpha`.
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

/// The slice plane `normal . p = offset` for spatial arms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: Vec3,
    /// Offset along the normal.
    pub offset: f64,
}

impl Plane {
    /// Two orthonormal directions in the plane `(u, v)`, with `u x v` along the normal; for a
    /// plane normal to z they are x and y.
    pub fn axes(&self) -> (Vec3, Vec3) {
        let n = self.normal;
        let u = if n.z.abs() > 0.9 {
            Vec3::x() - n * n.x
        } else {
            Vec3::z().cross(&n)
        };
        let u = u.normalize();
        (u, n.cross(&u))
    }

    /// The point of the plane closest to the origin.
    pub fn origin(&self) -> Vec3 {
        self.normal * self.offset
    }

    /// In-plane coordinates of a point.
    pub fn project(&self, p: &Vec3) -> [f64; 2] {
        let (u, v) = self.axes();
        let d = p - self.origin();
        [d.dot(&u), d.dot(&v)]
    }

    /// The point with in-plane coordinates `c`.
    pub fn lift(&self, c: [f64; 2]) -> Vec3 {
        let (u, v) = self.axes();
        self.origin() + u * c[0] + v * c[1]
    }
}

/// The problem being traced.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The failed joint.
    pub failed: JointIndex,
    /// The torque the failed joint can still hold (0 for a full failure).
    pub alpha: f64,
    /// The task rows (`PlanarXY` for planar arms, `Position` for spatial ones).
    pub task: JacobianRows,
    /// The slice plane for spatial arms.
    pub plane: Option<Plane>,
}

/// Evaluates the curve equations; owns the per-point workspaces.
pub(crate) struct System<'a> {
    chain: &'a Chain,
    pub(crate) problem: Problem,
    pub(crate) kind: CurveKind,
    /// Whether the unknowns include the null vector `lambda` (redundant arms, fold curves).
    pub(crate) extended: bool,
    pub(crate) ws: GravityWorkspace,
    bw: BoundaryWorkspace,
    jac: DMatrix<f64>,
    djac: DMatrix<f64>,
    hess: DMatrix<f64>,
    grad: DVector<f64>,
}

impl<'a> System<'a> {
    pub(crate) fn new(chain: &'a Chain, problem: Problem, kind: CurveKind) -> System<'a> {
        let n = chain.dof();
        let m = problem.task.count();
        System {
            chain,
            extended: kind == CurveKind::Fold && n > m + 1,
            kind,
            ws: GravityWorkspace::new(chain),
            bw: BoundaryWorkspace::new(n, problem.task),
            jac: DMatrix::zeros(m, n),
            djac: DMatrix::zeros(m, n),
            hess: DMatrix::zeros(n, n),
            grad: DVector::zeros(n),
            problem,
        }
    }

    pub(crate) fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// Number of unknowns.
    pub(crate) fn dim(&self) -> usize {
        let n = self.dof();
        if self.extended {
            n + self.problem.task.count() + 1
        } else {
            n
        }
    }

    pub(crate) fn chain(&self) -> &'a Chain {
        self.chain
    }

    /// Residual `F(x)` and Jacobian `DF(x)` (`dim - 1` rows).
    pub(crate) fn eval(
        &mut self,
        x: &DVector<f64>,
    ) -> Result<(DVector<f64>, DMatrix<f64>), TraceError> {
        let n = self.dof();
        let m = self.problem.task.count();
        let k = self.problem.failed;
        let q: Vec<f64> = x.rows(0, n).iter().copied().collect();
        self.ws.update(self.chain, &q)?;
        let rows = self.dim() - 1;
        let cols = self.dim();
        let mut f = DVector::zeros(rows);
        let mut df = DMatrix::zeros(rows, cols);
        let tau = self.ws.tau(k)?;
        self.ws.tau_gradient_into(k, &mut self.grad)?;
        let mut r = 0;
        if self.extended {
            let lambda = x.rows(n, m + 1).into_owned();
            let ja = self.bw.augmented_jacobian(&self.ws, k)?;
            let ja = ja.clone();
            // J_A^T lambda = 0
            let jtl = ja.transpose() * &lambda;
            self.ws.tau_hessian_into(k, &mut self.hess)?;
            for i in 0..n {
                f[r + i] = jtl[i];
            }
            for j in 0..n {
                self.ws.kinematics().jacobian_derivative_into(
                    JointIndex::new(j),
                    self.problem.task,
                    &mut self.djac,
                )?;
                // d/dq_j (J_A^T lambda)_i = sum_r lambda_r dJ_A[r, i]/dq_j
                for i in 0..n {
                    let mut v = 0.0;
                    for rr in 0..m {
                        v += lambda[rr] * self.djac[(rr, i)];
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
            f[r] = tau - self.problem.alpha;
            for j in 0..n {
                df[(r, j)] = self.grad[j];
            }
            r += 1;
        } else {
            f[r] = tau - self.problem.alpha;
            for j in 0..n {
                df[(r, j)] = self.grad[j];
            }
            r += 1;
            match self.kind {
                CurveKind::Fold => {
                    let v = self.bw.evaluate(&self.ws, k)?;
                    f[r] = v;
                    for j in 0..n {
                        df[(r, j)] = self.bw.gradient()[j];
                    }
                }
                CurveKind::Stability => {
                    // The margin d tau_k / d q_k and its gradient (row k of the Hessian).
                    self.ws.tau_hessian_into(k, &mut self.hess)?;
                    f[r] = self.grad[k.get()];
                    for j in 0..n {
                        df[(r, j)] = self.hess[(k.get(), j)];
                    }
                }
            }
            r += 1;
        }
        if let Some(plane) = self.problem.plane {
            self.ws
                .kinematics()
                .jacobian_into(JacobianRows::Position, &mut self.jac);
            f[r] = plane.normal.dot(self.ws.kinematics().tip()) - plane.offset;
            for j in 0..n {
                df[(r, j)] = plane.normal.x * self.jac[(0, j)]
                    + plane.normal.y * self.jac[(1, j)]
                    + plane.normal.z * self.jac[(2, j)];
            }
        }
        Ok((f, df))
    }

    /// A starting null vector `lambda` for the extended system at `q`: the left singular vector of
    /// the smallest singular value of `J_A`.
    pub(crate) fn initial_lambda(&mut self, q: &[f64]) -> Result<DVector<f64>, TraceError> {
        self.ws.update(self.chain, q)?;
        let ja = self
            .bw
            .augmented_jacobian(&self.ws, self.problem.failed)?
            .clone();
        let m1 = ja.nrows();
        // Eigenvector of J_A J_A^T for its smallest eigenvalue.
        let g = &ja * ja.transpose();
        let eig = g.symmetric_eigen();
        let (idx, _) = eig
            .eigenvalues
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |b, (i, v)| if *v < b.1 { (i, *v) } else { b },
            );
        let mut l = DVector::zeros(m1);
        for r in 0..m1 {
            l[r] = eig.eigenvectors[(r, idx)];
        }
        Ok(l)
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
