//! The equations whose solution set is a boundary curve, with their Jacobian.
//!
//! A curve belongs to a [`Family`]: which joints are held at a limit (an actuated joint at one
//! of its limits, the failed joint on one of its stops), whether `tau_K` sits at a level, and
//! which condition makes the set a curve in the task space (the slice for a spatial arm):
//!
//! * **the set itself**, when it already has the task's dimension minus one (the joints left
//!   free number `m - 1` plus the equations on them): a joint-limit curve of a planar three-link
//!   arm is the set `{q_j = limit, tau_K = 0}`, one-dimensional;
//! * **a fold** of the map from the set to the task, when the set has at least the task's
//!   dimension: the augmented Jacobian restricted to the free joints loses rank. For the whole
//!   arm with a square augmented Jacobian (`n = m + 1`) that is `det J_A = 0` with gradients
//!   from eq. 36 (the paper's boundary condition, eqs. 21, 28, 35); otherwise the extended
//!   system is used, unknowns `(q, lambda)` with `lambda` a left null vector of the restricted
//!   Jacobian: `[A_F^T lambda, |lambda|^2 - 1]` with `A = [J; grad tau_K]` (or `J` alone when
//!   no torque equation) and `A_F` its columns of the free joints;
//! * **a stability change**: `d tau_K / d q_K = 0` (the margin of eq. 24 through zero) while
//!   `tau_K` is at its level, gradient from the Hessian of `tau_K`; for a redundant arm, whose
//!   set of rests with a zero margin is wider than a curve, the boundary of the stable rests is
//!   where that set folds: the extended system with `A = [J; grad tau_K; grad margin]`, whose
//!   derivatives need the third derivatives of `tau_K`, taken by forward differences of the
//!   analytic Hessian (they only steer Newton's method and the tangent; every residual is exact).
//!
//! Held joints are equations `q_j - limit = 0` (their columns drop out of the fold condition).
//! Spatial arms add the slice `v . f(q) = c` (eq. 48).

use crate::error::TraceError;
use crate::plane::Plane;
use freeswing_gravity::FailureWorkspace;
use freeswing_model::{Chain, Failure, JacobianRows, JointIndex, JointKind, Level, RestKind, Vec3};
use nalgebra::{DMatrix, DVector};

mod family;
mod sides;

use family::across_gravity;
pub(crate) use family::{Condition, Family, Held, Tilt};
pub use family::{CurveKind, HeldReason, held_reason};
pub(crate) use sides::ReleaseMeasures;

/// Evaluates the curve equations of one family; owns the per-point workspace.
pub(crate) struct System<'c> {
    pub(crate) ws: FailureWorkspace<'c>,
    pub(crate) family: Family,
    plane: Option<Plane>,
    jac: DMatrix<f64>,
    djac: Vec<DMatrix<f64>>,
    /// `sum_r lambda_r dJ[r, i]/dq_j` for the task rows' multipliers (extended systems).
    contracted: DMatrix<f64>,
    hess: DMatrix<f64>,
    grad: DVector<f64>,
    /// Derivatives of the margin's gradient (stability boundary of a redundant arm).
    third: Vec<DVector<f64>>,
    /// A second workspace and Hessian for the differences that give `third`, so that the main
    /// workspace stays at the configuration being evaluated (stability boundary only).
    probe: Option<(FailureWorkspace<'c>, DMatrix<f64>)>,
    /// The failed axis across gravity (neutral families): values, gradients, Hessians.
    across: [AxisTerm; 2],
    a: DMatrix<f64>,
    /// The joint values the workspace is at, when `current`.
    q: Vec<f64>,
    /// Whether the workspace holds the configuration `q` (false after a failed update).
    current: bool,
    /// The residual and Jacobian of the last [`System::eval`], sized once per family.
    f: DVector<f64>,
    df: DMatrix<f64>,
}

impl<'c> System<'c> {
    pub(crate) fn new(failure: &Failure<'c>, family: Family, plane: Option<Plane>) -> System<'c> {
        let n = failure.chain().dof();
        let m = failure.task().count();
        System {
            ws: FailureWorkspace::new(failure),
            a: DMatrix::zeros(family.a_rows(m), n),
            family,
            plane,
            jac: DMatrix::zeros(m, n),
            djac: Vec::with_capacity(n),
            contracted: DMatrix::zeros(n, n),
            hess: DMatrix::zeros(n, n),
            grad: DVector::zeros(n),
            third: Vec::new(),
            probe: None,
            across: [AxisTerm::new(n), AxisTerm::new(n)],
            q: vec![0.0; n],
            current: false,
            f: DVector::zeros(0),
            df: DMatrix::zeros(0, 0),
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

    /// Whether the unknowns include the null vector `lambda`.
    pub(crate) fn extended(&self) -> bool {
        matches!(
            self.family.condition,
            Condition::Extended | Condition::StabilityExtended
        )
    }

    /// Number of unknowns.
    pub(crate) fn dim(&self) -> usize {
        let n = self.dof();
        if self.extended() {
            n + self.family.a_rows(self.task().count())
        } else {
            n
        }
    }

    /// Moves the workspace to the joint values in the first `n` entries of `x`.
    pub(crate) fn set(&mut self, x: &DVector<f64>) -> Result<(), TraceError> {
        let n = self.dof();
        self.move_to(&x.as_slice()[..n])
    }

    /// Moves the workspace to the joint values `q`: nothing to do when it is there already (the
    /// tracer asks for the tip and the domain at the point its corrector just evaluated).
    fn move_to(&mut self, q: &[f64]) -> Result<(), TraceError> {
        if self.current && self.q == q {
            return Ok(());
        }
        self.current = false;
        self.q.copy_from_slice(q);
        self.ws.update(&self.q)?;
        self.current = true;
        Ok(())
    }

    /// Fills `A = [J; grad tau_K]` (or `J`; with the margin's gradient, row `K` of the Hessian
    /// in `hess`, for the stability boundary; with the axis rows for a neutral family) at the
    /// current configuration; the torque gradient must be in `grad`.
    ///
    /// `hess` must hold the Hessian of `tau_K` when the family has a margin row, and the axis
    /// terms must be current when it has axis rows (each computed once per evaluation).
    fn fill_a(&mut self) {
        let k = self.ws.failure().joint().get();
        let task = self.task();
        let m = task.count();
        let n = self.dof();
        self.ws
            .gravity()
            .kinematics()
            .jacobian_into(task, &mut self.jac);
        for c in 0..n {
            for r in 0..m {
                self.a[(r, c)] = self.jac[(r, c)];
            }
            if self.family.level.is_some() {
                self.a[(m, c)] = self.grad[c];
            }
            if self.family.has_margin_row() {
                self.a[(m + 1, c)] = self.hess[(k, c)];
            }
            for (a, term) in self.across.iter().enumerate().take(self.family.axis_rows()) {
                self.a[(m + a, c)] = term.gradient[c];
            }
        }
    }

    /// The components of the failed joint's axis across gravity at the current configuration,
    /// with gradients and Hessians: `d z_K / d q_i = z_i x z_K` for a revolute joint `i < K`,
    /// and `d/dq_j (z_i x z_K) = (d z_i / d q_j) x z_K + z_i x (z_j x z_K)` with
    /// `d z_i / d q_j = z_j x z_i` for a revolute `j < i`.
    fn axis_terms(&mut self) {
        let kin = self.ws.gravity().kinematics();
        let (axes, kinds) = (kin.axes(), kin.kinds());
        let k = self.ws.failure().joint().get();
        let n = self.dof();
        let revolute = |i: usize| kinds[i] == JointKind::Revolute;
        // d z_a / d q_i and d^2 z_a / d q_i d q_j for the axis of joint `a`.
        let d1 = |a: usize, i: usize| {
            if i < a && revolute(i) {
                axes[i].cross(&axes[a])
            } else {
                Vec3::zeros()
            }
        };
        let d2 = |a: usize, i: usize, j: usize| {
            if i < a && j < a && revolute(i) && revolute(j) {
                let dzi = if j < i {
                    axes[j].cross(&axes[i])
                } else {
                    Vec3::zeros()
                };
                dzi.cross(&axes[a]) + axes[i].cross(&axes[j].cross(&axes[a]))
            } else {
                Vec3::zeros()
            }
        };
        let g = self.chain().gravity().normalize();
        match self.family.tilt {
            Some(Tilt::Both) => {
                let across = across_gravity(self.chain().gravity());
                for (term, e) in self.across.iter_mut().zip(across) {
                    term.value = e.dot(&axes[k]);
                    for i in 0..n {
                        term.gradient[i] = e.dot(&d1(k, i));
                        for j in 0..n {
                            term.hessian[(i, j)] = e.dot(&d2(k, i, j));
                        }
                    }
                }
            }
            Some(Tilt::Along(t)) => {
                // a = g . (z_K x z_t)
                let term = &mut self.across[0];
                term.value = g.dot(&axes[k].cross(&axes[t]));
                for i in 0..n {
                    term.gradient[i] =
                        g.dot(&(d1(k, i).cross(&axes[t]) + axes[k].cross(&d1(t, i))));
                    for j in 0..n {
                        term.hessian[(i, j)] = g.dot(
                            &(d2(k, i, j).cross(&axes[t])
                                + d1(k, i).cross(&d1(t, j))
                                + d1(k, j).cross(&d1(t, i))
                                + axes[k].cross(&d2(t, i, j))),
                        );
                    }
                }
            }
            None => {}
        }
    }

    /// `d/dq_j` of row `K` of the Hessian of `tau_K` (the margin's gradient), by forward
    /// differences of the analytic Hessian (in `hess` at the current configuration) taken in a
    /// second workspace, into `third[j]`. They
    /// only steer Newton's method and the tangent (every residual is exact), so one-sided
    /// differences (relative error about 1e-7) serve, at half the cost of central ones.
    fn margin_gradient_derivatives(&mut self) -> Result<(), TraceError> {
        let n = self.dof();
        let k = self.ws.failure().joint().get();
        let step = 1e-7;
        self.third.resize(n, DVector::zeros(n));
        let (probe, probe_hess) = self.probe.get_or_insert_with(|| {
            (
                FailureWorkspace::new(self.ws.failure()),
                DMatrix::zeros(n, n),
            )
        });
        let mut moved = self.q.clone();
        for j in 0..n {
            moved[j] = self.q[j] + step;
            probe.update(&moved)?;
            probe.tau_hessian_into(probe_hess);
            for i in 0..n {
                self.third[j][i] = (probe_hess[(k, i)] - self.hess[(k, i)]) / step;
            }
            moved[j] = self.q[j];
        }
        Ok(())
    }

    /// Residual `F(x)` and Jacobian `DF(x)` (`dim - 1` rows).
    pub(crate) fn eval(
        &mut self,
        x: &DVector<f64>,
    ) -> Result<(&DVector<f64>, &DMatrix<f64>), TraceError> {
        let n = self.dof();
        let task = self.task();
        let m = task.count();
        self.set(x)?;
        let rows = self.dim() - 1;
        let cols = self.dim();
        // The buffers are taken out for the evaluation (an error drops them: they are sized
        // again on the next call) and put back at the end.
        let mut f = std::mem::replace(&mut self.f, DVector::zeros(0));
        let mut df = std::mem::replace(&mut self.df, DMatrix::zeros(0, 0));
        if f.len() == rows && df.shape() == (rows, cols) {
            f.as_mut_slice().fill(0.0);
            df.as_mut_slice().fill(0.0);
        } else {
            f = DVector::zeros(rows);
            df = DMatrix::zeros(rows, cols);
        }
        self.ws.tau_gradient_into(&mut self.grad);
        let k = self.ws.failure().joint().get();
        let mut r = 0;
        for h in self.family.held() {
            f[r] = x[h.joint] - h.value;
            df[(r, h.joint)] = 1.0;
            r += 1;
        }
        if let Some(level) = self.family.level {
            f[r] = self.ws.residual(level);
            for j in 0..n {
                df[(r, j)] = self.grad[j];
            }
            r += 1;
        }
        if self.family.axis_rows() > 0 {
            self.axis_terms();
            for term in self.across.iter().take(self.family.axis_rows()) {
                f[r] = term.value;
                for j in 0..n {
                    df[(r, j)] = term.gradient[j];
                }
                r += 1;
            }
        }
        match self.family.condition {
            Condition::Set => {}
            Condition::Determinant => {
                let v = self.ws.boundary_specifier()?;
                f[r] = v;
                for j in 0..n {
                    df[(r, j)] = self.ws.specifier_gradient()[j];
                }
                r += 1;
            }
            Condition::Stability => {
                // The margin d tau_k / d q_k and its gradient (row k of the Hessian).
                self.ws.tau_hessian_into(&mut self.hess);
                f[r] = self.grad[k];
                for j in 0..n {
                    df[(r, j)] = self.hess[(k, j)];
                }
                r += 1;
            }
            Condition::Extended | Condition::StabilityExtended => {
                let ra = self.family.a_rows(m);
                let lambda = x.rows(n, ra);
                let margin_row = self.family.has_margin_row();
                let axis_rows = self.family.axis_rows();
                let torque_row = self.family.level.is_some();
                // The Hessian of tau_K, once: the margin row, its differences and the torque
                // row's derivatives all read it.
                if margin_row || torque_row {
                    self.ws.tau_hessian_into(&mut self.hess);
                }
                if margin_row {
                    self.margin_gradient_derivatives()?;
                    f[r] = self.grad[k];
                    for j in 0..n {
                        df[(r, j)] = self.hess[(k, j)];
                    }
                    r += 1;
                }
                self.fill_a();
                self.ws
                    .gravity()
                    .kinematics()
                    .contracted_jacobian_derivatives_into(
                        task,
                        &x.as_slice()[n..n + m],
                        &mut self.contracted,
                    );
                for i in (0..n).filter(|&i| !self.family.is_held(i)) {
                    // (A^T lambda)_i = sum_r lambda_r A[r, i]
                    let mut v = 0.0;
                    for rr in 0..ra {
                        v += lambda[rr] * self.a[(rr, i)];
                        df[(r, n + rr)] = self.a[(rr, i)];
                    }
                    f[r] = v;
                    // d/dq_j (A^T lambda)_i = sum_r lambda_r dA[r, i]/dq_j
                    for j in 0..n {
                        let mut d = self.contracted[(i, j)];
                        if torque_row {
                            d += lambda[m] * self.hess[(j, i)];
                        }
                        if margin_row {
                            d += lambda[m + 1] * self.third[j][i];
                        }
                        for (a, term) in self.across.iter().enumerate().take(axis_rows) {
                            d += lambda[m + a] * term.hessian[(i, j)];
                        }
                        df[(r, j)] = d;
                    }
                    r += 1;
                }
                f[r] = lambda.norm_squared() - 1.0;
                for rr in 0..ra {
                    df[(r, n + rr)] = 2.0 * lambda[rr];
                }
                r += 1;
            }
        }
        if let Some(plane) = self.plane {
            let kin = self.ws.gravity().kinematics();
            f[r] = plane.equation_into(kin, &mut self.jac, |j, g| df[(r, j)] = g);
            r += 1;
        }
        debug_assert_eq!(r, rows, "{:?}", self.family);
        self.f = f;
        self.df = df;
        Ok((&self.f, &self.df))
    }
}

/// One component of the failed axis across gravity, with its derivatives.
struct AxisTerm {
    value: f64,
    gradient: DVector<f64>,
    hessian: DMatrix<f64>,
}

impl AxisTerm {
    fn new(n: usize) -> AxisTerm {
        AxisTerm {
            value: 0.0,
            gradient: DVector::zeros(n),
            hessian: DMatrix::zeros(n, n),
        }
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

/// A fixture arm (`fixtures/urdf/<file>`) with its chain ending at `tip`, for the unit tests.
#[cfg(test)]
pub(crate) fn fixture(file: &str, tip: &str) -> freeswing_model::Chain {
    let path = format!("{}/../../fixtures/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let opts = freeswing_model::LoadOptions {
        tip: Some(tip.into()),
        ..Default::default()
    };
    freeswing_model::load(&path, &opts).unwrap().chain
}
