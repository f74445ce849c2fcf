//! Everything about one failure at one configuration: the failed joint's torque, its gradient and
//! Hessian, stability, the augmented Jacobian and the boundary specifier (paper eqs. 24, 27-28,
//! 35-37).
//!
//! The post-failure workspace boundary lies where some rest configuration has an augmented
//! Jacobian `J_A = [J; grad tau_k^T]` (eq. 27) of rank at most `m`, the task dimension (eq. 28).
//! The boundary specifier `aleph_k` is a scalar that vanishes exactly there:
//!
//! * square `J_A` (`n = m + 1`: the paper's three-joint planar and four-joint spatial arms):
//!   `aleph_k = det J_A` (eq. 35), with gradient `d aleph_k / d q_j = trace(dJ_A/dq_j adj J_A)`
//!   (eq. 36), the adjugate computed by cofactors so that it stays exact at `det J_A = 0`, and
//!   `dJ_A/dq_j = [dJ/dq_j; row j of the Hessian of tau_k]` (eq. 37);
//! * wide `J_A` (`n > m + 1`, redundant arms): `aleph_k = sigma_min(J_A)`, the smallest singular
//!   value (one-sided Jacobi, accurate for small values), with gradient `u^T (dJ_A/dq_j) v` for its
//!   singular vectors `u, v`. It is zero exactly at rank loss and its gradient is defined wherever
//!   `sigma_min` is a simple singular value. It is non-negative, so it touches zero rather than
//!   changing sign: a curve tracer for redundant arms solves the extended system
//!   `J_A^T lambda = 0`, `|lambda| = 1` instead, starting from the left singular vector `u` that
//!   [`FailureWorkspace::smallest_singular_triplet`] gives.
//!
//! An arm with fewer joints than `m + 1` has no full-rank `J_A` at all: every zero-torque
//! configuration is critical, and [`GravityError::TooFewJoints`] says so.

use crate::adjugate::det_and_adjugate;
use crate::error::GravityError;
use crate::jacobi_svd::{JacobiScratch, smallest_singular_triplet};
use crate::stability::StabilityReport;
use crate::torques::GravityWorkspace;
use freeswing_model::{Failure, Level, ModelError};
use nalgebra::{DMatrix, DVector};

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

/// The smallest singular value of `J_A` with its singular vectors: `u^T J_A v = sigma`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularTriplet<'a> {
    /// The smallest singular value.
    pub sigma: f64,
    /// A left singular vector (length `m + 1`), unit.
    pub u: &'a [f64],
    /// A right singular vector (length `n`), unit.
    pub v: &'a [f64],
}

/// The workspace of one [`Failure`]: gravity torques of its chain plus the failed joint's torque
/// model and the boundary specifier, for one configuration at a time. Build it once per failure
/// (and thread), [`FailureWorkspace::update`] it per configuration; evaluating allocates nothing.
/// The failed joint was checked when the failure was built, so nothing here re-checks it.
///
/// ```
/// use freeswing_gravity::{FailureWorkspace, GravityError, Stability};
/// use freeswing_model::{Failure, embedded};
/// let arm = embedded::load("paper-planar")?;
/// let failure = Failure::from_number(&arm, 2)?;
/// let mut ws = FailureWorkspace::new(&failure);
/// // Link 1 horizontal, links 2 and 3 hanging straight down from joint 2: zero torque on joint 2.
/// ws.update(&[0.0, -std::f64::consts::FRAC_PI_2, 0.0])?;
/// assert!(ws.tau().abs() < 1e-12);
/// assert_eq!(ws.stability().stability, Stability::Stable);
/// let aleph = ws.boundary_specifier()?;
/// assert!(aleph.is_finite() && ws.specifier_gradient().len() == 3);
/// # Ok::<(), GravityError>(())
/// ```
#[derive(Clone, Debug)]
pub struct FailureWorkspace<'c> {
    failure: Failure<'c>,
    ws: GravityWorkspace<'c>,
    ja: DMatrix<f64>,
    jac: DMatrix<f64>,
    djac: Vec<DMatrix<f64>>,
    hess: DMatrix<f64>,
    grad_tau: DVector<f64>,
    adj: DMatrix<f64>,
    scratch: Vec<f64>,
    gradient: DVector<f64>,
    kind: SpecifierKind,
    jacobi: JacobiScratch,
    u: Vec<f64>,
    v: Vec<f64>,
}

impl<'c> FailureWorkspace<'c> {
    /// A workspace for `failure`, at the zero configuration.
    pub fn new(failure: &Failure<'c>) -> Self {
        let chain = failure.chain();
        let n = chain.dof();
        let m = failure.task().count();
        Self {
            failure: *failure,
            ws: GravityWorkspace::new(chain),
            ja: DMatrix::zeros(m + 1, n),
            jac: DMatrix::zeros(m, n),
            djac: Vec::with_capacity(n),
            hess: DMatrix::zeros(n, n),
            grad_tau: DVector::zeros(n),
            adj: DMatrix::zeros(m + 1, m + 1),
            scratch: Vec::with_capacity(n * n),
            gradient: DVector::zeros(n),
            kind: if n == m + 1 {
                SpecifierKind::Determinant
            } else {
                SpecifierKind::SmallestSingularValue
            },
            jacobi: JacobiScratch::default(),
            u: Vec::with_capacity(m + 1),
            v: Vec::with_capacity(n),
        }
    }

    /// Moves to configuration `q` (refused: a `q` of the wrong length or with a non-finite value).
    pub fn update(&mut self, q: &[f64]) -> Result<(), ModelError> {
        self.ws.update(q)
    }

    /// The failure.
    pub fn failure(&self) -> &Failure<'c> {
        &self.failure
    }
    /// The gravity torques and kinematics of the current configuration.
    pub fn gravity(&self) -> &GravityWorkspace<'c> {
        &self.ws
    }
    /// The current configuration.
    pub fn q(&self) -> &[f64] {
        self.ws.q()
    }

    fn k(&self) -> usize {
        self.failure.joint().get()
    }

    /// The torque on the failed joint, `tau_K = g_K + spring` (docs/conventions.md; eq. 47 for the paper's
    /// spring): zero at a free rest.
    pub fn tau(&self) -> f64 {
        self.ws.tau_at(self.k())
    }
    /// `tau_K` minus the torque of `level`: zero where the joint rests at that level.
    pub fn residual(&self, level: Level) -> f64 {
        self.tau() - self.failure.torque_at(level)
    }
    /// The gradient of `tau_K` into `out` (resized if its length is wrong).
    pub fn tau_gradient_into(&self, out: &mut DVector<f64>) {
        self.ws.tau_gradient_at(self.k(), out);
    }
    /// The Hessian of `tau_K` into `out` (resized if its shape is wrong).
    pub fn tau_hessian_into(&self, out: &mut DMatrix<f64>) {
        self.ws.hessian_at(self.k(), out);
    }
    /// The stability of the current configuration for the failed joint (eq. 24).
    pub fn stability(&self) -> StabilityReport {
        self.ws.stability_at(self.k())
    }
    /// The stability margin `d tau_K / d q_K` (eq. 24 plus any spring's stiffness).
    pub fn margin(&self) -> f64 {
        self.ws.dg(self.k(), self.k()) + self.ws.stiffness_at(self.k())
    }

    /// Fills `J_A = [J; grad tau_K^T]` (eq. 27) at the current configuration and returns it.
    pub fn augmented_jacobian(&mut self) -> &DMatrix<f64> {
        let task = self.failure.task();
        let m = task.count();
        let n = self.ws.dof();
        self.ws.kinematics().jacobian_into(task, &mut self.jac);
        self.ws.tau_gradient_at(self.k(), &mut self.grad_tau);
        for c in 0..n {
            for r in 0..m {
                self.ja[(r, c)] = self.jac[(r, c)];
            }
            self.ja[(m, c)] = self.grad_tau[c];
        }
        &self.ja
    }

    fn check_joint_count(&self) -> Result<(), GravityError> {
        let m = self.failure.task().count();
        let n = self.ws.dof();
        if n < m + 1 {
            return Err(GravityError::TooFewJoints {
                dof: n,
                task_dim: m,
            });
        }
        Ok(())
    }

    /// The smallest singular value of `J_A` with its singular vectors, by one-sided Jacobi (the
    /// routine behind the redundant arms' specifier). Refused for an arm with too few joints.
    pub fn smallest_singular_triplet(&mut self) -> Result<SingularTriplet<'_>, GravityError> {
        self.check_joint_count()?;
        self.augmented_jacobian();
        let sigma = smallest_singular_triplet(&self.ja, &mut self.jacobi, &mut self.u, &mut self.v)
            .ok_or(GravityError::SvdFailed)?;
        Ok(SingularTriplet {
            sigma,
            u: &self.u,
            v: &self.v,
        })
    }

    /// Evaluates the boundary specifier `aleph_K` and its gradient at the current configuration;
    /// returns the value (the gradient is in [`FailureWorkspace::specifier_gradient`]).
    pub fn boundary_specifier(&mut self) -> Result<f64, GravityError> {
        self.check_joint_count()?;
        let task = self.failure.task();
        let m = task.count();
        let n = self.ws.dof();
        self.augmented_jacobian();
        self.ws.hessian_at(self.k(), &mut self.hess);
        self.ws
            .kinematics()
            .jacobian_derivatives_into(task, &mut self.djac);
        let value = match self.kind {
            SpecifierKind::Determinant => {
                let det = det_and_adjugate(&self.ja, &mut self.adj, &mut self.scratch);
                for j in 0..n {
                    let djac = &self.djac[j];
                    // trace(dJ_A adj) = sum_{r, c} dJ_A[r, c] adj[c, r]   (eq. 36)
                    let mut t = 0.0;
                    for c in 0..n {
                        for r in 0..m {
                            t += djac[(r, c)] * self.adj[(c, r)];
                        }
                        t += self.hess[(j, c)] * self.adj[(c, m)];
                    }
                    self.gradient[j] = t;
                }
                det
            }
            SpecifierKind::SmallestSingularValue => {
                let sigma =
                    smallest_singular_triplet(&self.ja, &mut self.jacobi, &mut self.u, &mut self.v)
                        .ok_or(GravityError::SvdFailed)?;
                let (u, v) = (&self.u, &self.v);
                for j in 0..n {
                    let djac = &self.djac[j];
                    let mut t = 0.0;
                    for c in 0..n {
                        let mut col = 0.0;
                        for r in 0..m {
                            col += u[r] * djac[(r, c)];
                        }
                        col += u[m] * self.hess[(j, c)];
                        t += col * v[c];
                    }
                    self.gradient[j] = t;
                }
                sigma
            }
        };
        Ok(value)
    }

    /// The specifier's gradient from the last [`FailureWorkspace::boundary_specifier`].
    pub fn specifier_gradient(&self) -> &DVector<f64> {
        &self.gradient
    }
    /// Which scalar the specifier is for this failure's chain.
    pub fn specifier_kind(&self) -> SpecifierKind {
        self.kind
    }
    /// The gradient of `tau_K` from the last [`FailureWorkspace::augmented_jacobian`] or
    /// [`FailureWorkspace::boundary_specifier`] (the last row of `J_A`).
    pub fn last_tau_gradient(&self) -> &DVector<f64> {
        &self.grad_tau
    }
    /// The Hessian of `tau_K` from the last [`FailureWorkspace::boundary_specifier`].
    pub fn last_tau_hessian(&self) -> &DMatrix<f64> {
        &self.hess
    }
}
