//! The augmented Jacobian and the boundary specifier (paper eqs. 27-28, 35-37).
//!
//! The post-failure workspace boundary lies where some zero-torque configuration has an augmented
//! Jacobian `J_A = [J; grad tau_k^T]` (eq. 27) of rank at most `m`, the task dimension (eq. 28).
//! The boundary specifier `aleph_k` is a scalar that vanishes exactly there:
//!
//! * square `J_A` (`n = m + 1`: the paper's three-joint planar and four-joint spatial arms):
//!   `aleph_k = det J_A` (eq. 35), with gradient `d aleph_k / d q_j = trace(dJ_A/dq_j adj J_A)`
//!   (eq. 36), the adjugate computed by cofactors so that it stays exact at `det J_A = 0`, and
//!   `dJ_A/dq_j = [dJ/dq_j; row j of the Hessian of tau_k]` (eq. 37);
//! * wide `J_A` (`n > m + 1`, redundant arms): `aleph_k = sigma_min(J_A)`, the smallest singular
//!   value (one-sided Jacobi, accurate for small values), with gradient `u^T (dJ_A/dq_j) v` for its
//!   singular vectors `u, v`. It is zero exactly at
//!   rank loss and its gradient is defined wherever `sigma_min` is a simple singular value; at a
//!   simple boundary point it has a non-zero one-sided gradient (unlike `det(J_A J_A^T)`, whose
//!   gradient vanishes there). It is non-negative, so it touches zero rather than changing sign:
//!   a curve tracer for redundant arms should solve the extended system `J_A^T lambda = 0`,
//!   `|lambda| = 1` instead of `aleph = 0` (issue 6); this specifier is the scalar for reporting and
//!   for detecting rank loss.
//!
//! An arm with fewer joints than `m + 1` has no full-rank `J_A` at all: every zero-torque
//! configuration is critical, and [`BoundaryError::TooFewJoints`] says so.

use crate::adjugate::det_and_adjugate;
use crate::jacobi_svd::{JacobiScratch, smallest_singular_triplet};
use crate::torques::GravityWorkspace;
use freeswing_model::{JacobianRows, JointIndex, ModelError};
use nalgebra::{DMatrix, DVector};

/// Why the boundary specifier could not be evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum BoundaryError {
    /// A joint index or configuration problem.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The arm has too few joints for its task space.
    #[error(
        "the arm has {dof} joints but the task space has {task_dim} dimensions: the augmented Jacobian ({rows} x {dof}) never has full row rank, so every zero-torque configuration lies on the boundary",
        rows = task_dim + 1
    )]
    TooFewJoints {
        /// Number of joints.
        dof: usize,
        /// Task-space dimension `m`.
        task_dim: usize,
    },
    /// The Jacobi sweeps for the smallest singular value did not converge.
    #[error("the singular value decomposition of the augmented Jacobian did not converge")]
    SvdFailed,
}

/// Which scalar the specifier is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecifierKind {
    /// `det J_A` (eq. 35), for square `J_A`.
    Determinant,
    /// The smallest singular value of `J_A`, for wide `J_A` (redundant arms).
    SmallestSingularValue,
}

impl SpecifierKind {
    /// `"determinant"` or `"smallest_singular_value"`.
    pub fn as_str(self) -> &'static str {
        match self {
            SpecifierKind::Determinant => "determinant",
            SpecifierKind::SmallestSingularValue => "smallest_singular_value",
        }
    }
}

/// Scratch space and results of the augmented Jacobian and the boundary specifier for one task
/// space. Evaluating the specifier allocates nothing once the workspace exists.
#[derive(Clone, Debug)]
pub struct BoundaryWorkspace {
    task: JacobianRows,
    ja: DMatrix<f64>,
    jac: DMatrix<f64>,
    djac: DMatrix<f64>,
    hess: DMatrix<f64>,
    grad_tau: DVector<f64>,
    adj: DMatrix<f64>,
    scratch: Vec<f64>,
    gradient: DVector<f64>,
    value: f64,
    kind: SpecifierKind,
    jacobi: JacobiScratch,
    u: Vec<f64>,
    v: Vec<f64>,
}

impl BoundaryWorkspace {
    /// Scratch space for a chain with `dof` joints and task rows `task` (e.g.
    /// `JacobianRows::PlanarXY` for planar arms, `JacobianRows::Position` for spatial ones).
    pub fn new(dof: usize, task: JacobianRows) -> Self {
        let m = task.count();
        Self {
            task,
            ja: DMatrix::zeros(m + 1, dof),
            jac: DMatrix::zeros(m, dof),
            djac: DMatrix::zeros(m, dof),
            hess: DMatrix::zeros(dof, dof),
            grad_tau: DVector::zeros(dof),
            adj: DMatrix::zeros(m + 1, m + 1),
            scratch: Vec::with_capacity(dof * dof),
            gradient: DVector::zeros(dof),
            value: f64::NAN,
            kind: SpecifierKind::Determinant,
            jacobi: JacobiScratch::default(),
            u: Vec::with_capacity(m + 1),
            v: Vec::with_capacity(dof),
        }
    }

    /// The task rows.
    pub fn task(&self) -> JacobianRows {
        self.task
    }

    /// Fills `J_A = [J; grad tau_k^T]` (eq. 27) at the workspace's configuration and returns it.
    pub fn augmented_jacobian(
        &mut self,
        ws: &GravityWorkspace,
        k: JointIndex,
    ) -> Result<&DMatrix<f64>, BoundaryError> {
        let m = self.task.count();
        let n = ws.dof();
        if self.ja.shape() != (m + 1, n) {
            *self = Self::new(n, self.task);
        }
        ws.kinematics().jacobian_into(self.task, &mut self.jac);
        ws.tau_gradient_into(k, &mut self.grad_tau)?;
        for c in 0..n {
            for r in 0..m {
                self.ja[(r, c)] = self.jac[(r, c)];
            }
            self.ja[(m, c)] = self.grad_tau[c];
        }
        Ok(&self.ja)
    }

    /// Evaluates the boundary specifier `aleph_k` and its gradient at the workspace's
    /// configuration; returns the value (the gradient is in [`BoundaryWorkspace::gradient`]).
    pub fn evaluate(&mut self, ws: &GravityWorkspace, k: JointIndex) -> Result<f64, BoundaryError> {
        let m = self.task.count();
        let n = ws.dof();
        if n < m + 1 {
            return Err(BoundaryError::TooFewJoints {
                dof: n,
                task_dim: m,
            });
        }
        self.augmented_jacobian(ws, k)?;
        ws.tau_hessian_into(k, &mut self.hess)?;
        if self.gradient.len() != n {
            self.gradient = DVector::zeros(n);
        }
        let kin = ws.kinematics();
        if n == m + 1 {
            self.kind = SpecifierKind::Determinant;
            self.value = det_and_adjugate(&self.ja, &mut self.adj, &mut self.scratch);
            for j in 0..n {
                kin.jacobian_derivative_into(JointIndex::new(j), self.task, &mut self.djac)?;
                // trace(dJ_A adj) = sum_{r, c} dJ_A[r, c] adj[c, r]   (eq. 36)
                let mut t = 0.0;
                for c in 0..n {
                    for r in 0..m {
                        t += self.djac[(r, c)] * self.adj[(c, r)];
                    }
                    t += self.hess[(j, c)] * self.adj[(c, m)];
                }
                self.gradient[j] = t;
            }
        } else {
            self.kind = SpecifierKind::SmallestSingularValue;
            let sigma =
                smallest_singular_triplet(&self.ja, &mut self.jacobi, &mut self.u, &mut self.v)
                    .ok_or(BoundaryError::SvdFailed)?;
            let (u, v) = (&self.u, &self.v);
            self.value = sigma;
            for j in 0..n {
                kin.jacobian_derivative_into(JointIndex::new(j), self.task, &mut self.djac)?;
                let mut t = 0.0;
                for c in 0..n {
                    let mut col = 0.0;
                    for r in 0..m {
                        col += u[r] * self.djac[(r, c)];
                    }
                    col += u[m] * self.hess[(j, c)];
                    t += col * v[c];
                }
                self.gradient[j] = t;
            }
        }
        Ok(self.value)
    }

    /// The specifier's value from the last [`BoundaryWorkspace::evaluate`].
    pub fn value(&self) -> f64 {
        self.value
    }
    /// The specifier's gradient from the last [`BoundaryWorkspace::evaluate`].
    pub fn gradient(&self) -> &DVector<f64> {
        &self.gradient
    }
    /// Which scalar the last evaluation used.
    pub fn kind(&self) -> SpecifierKind {
        self.kind
    }
    /// The gradient of `tau_k` from the last evaluation (the last row of `J_A`).
    pub fn tau_gradient(&self) -> &DVector<f64> {
        &self.grad_tau
    }
    /// The Hessian of `tau_k` from the last evaluation.
    pub fn tau_hessian(&self) -> &DMatrix<f64> {
        &self.hess
    }
}
