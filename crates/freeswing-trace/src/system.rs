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

/// Which kind of curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CurveKind {
    /// `aleph_k = 0`: a fold of the free rests, where solution counts change by two.
    Fold,
    /// The stability margin through zero while `tau_k` is at its level.
    Stability,
    /// Free rests with an actuated joint at one of its limits (a fold of the arm with that joint
    /// held, or the set itself): rests cross out of the limits there.
    JointLimit,
    /// The failed joint on a stop, at a fold of the reduced arm (the arm with that joint held),
    /// where `tau_K` pushes it into the stop: two stop rests meet there.
    Stop,
    /// The failed joint on a stop and an actuated joint at a limit: a stop rest crosses out of
    /// the limits there.
    StopLimit,
    /// The failed joint on a stop with `tau_K` at the edge of the band (`0` for a free-swinging
    /// joint): where a stop rest turns into a free rest.
    Release,
    /// The failed (revolute) joint's axis parallel to gravity: there `tau_K` vanishes whatever
    /// the joints after it do, so every such configuration is a (neutral) rest; for a redundant
    /// arm these rests reach a whole area of the slice, and the curve is where that area ends
    /// (a fold of the set `{z_K x g = 0}`). Stable rests lie arbitrarily close to them, so the
    /// stable reach can end there too.
    Neutral,
}

impl CurveKind {
    /// Every kind.
    pub const ALL: [CurveKind; 7] = [
        CurveKind::Fold,
        CurveKind::Stability,
        CurveKind::JointLimit,
        CurveKind::Stop,
        CurveKind::StopLimit,
        CurveKind::Release,
        CurveKind::Neutral,
    ];
    /// The kinds across which the number of rests can change: all but [`CurveKind::Stability`]
    /// (across which only the number of stable ones changes). Across a neutral curve the rests
    /// go from finitely many to a continuum (the failed axis along gravity).
    pub const COUNT_BOUNDARIES: [CurveKind; 6] = [
        CurveKind::Fold,
        CurveKind::JointLimit,
        CurveKind::Stop,
        CurveKind::StopLimit,
        CurveKind::Release,
        CurveKind::Neutral,
    ];

    /// `"fold"`, `"stability"`, `"joint_limit"`, `"stop"`, `"stop_limit"`, `"release"` or
    /// `"neutral"`.
    pub fn as_str(self) -> &'static str {
        match self {
            CurveKind::Fold => "fold",
            CurveKind::Stability => "stability",
            CurveKind::JointLimit => "joint_limit",
            CurveKind::Stop => "stop",
            CurveKind::StopLimit => "stop_limit",
            CurveKind::Release => "release",
            CurveKind::Neutral => "neutral",
        }
    }

    /// The kind called `name` ([`CurveKind::as_str`]).
    pub fn from_name(name: &str) -> Option<CurveKind> {
        CurveKind::ALL.into_iter().find(|k| k.as_str() == name)
    }
}

/// A joint held at a value during a trace: an actuated joint at a limit or the failed joint on
/// a stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Held {
    /// Zero-based joint index.
    pub(crate) joint: usize,
    /// The value it is held at.
    pub(crate) value: f64,
}

/// What makes a family's set a curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Condition {
    /// The set itself is a curve.
    Set,
    /// `det J_A = 0` (the whole arm, square augmented Jacobian).
    Determinant,
    /// The extended system with a null vector `lambda`.
    Extended,
    /// The stability margin through zero.
    Stability,
    /// The margin through zero and the extended system on `[J; grad tau_K; grad margin]`:
    /// the stability boundary of a redundant arm.
    StabilityExtended,
}

/// One family of curves: its kind, how the failed joint rests on it, the torque equation, the
/// held joints and the condition.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Family {
    pub(crate) kind: CurveKind,
    pub(crate) rest: RestKind,
    pub(crate) level: Option<Level>,
    /// The actuated joints held at a limit (at most one for the families traced from random
    /// starts; several where an extreme of the tip finds them held together), by joint.
    pub(crate) limits: Vec<Held>,
    /// The failed joint held on its stop, if any.
    pub(crate) stop: Option<Held>,
    /// Inert actuated joints ([`freeswing_model::Chain::is_inert`]), held at a value within their
    /// limits (0 where it can be): they move nothing, so their value is a free parameter of the
    /// curve, and left free they would make the curve equations singular everywhere.
    pub(crate) inert: Vec<Held>,
    /// Neutral families: how the failed axis tilts away from gravity.
    pub(crate) tilt: Option<Tilt>,
    pub(crate) condition: Condition,
}

/// How the failed axis `z_K` can tilt away from gravity, which decides the equations of the
/// neutral set `{z_K parallel to g}`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Tilt {
    /// Two joints before `K` tilt it independently: both components of `z_K` across gravity
    /// vanish (two equations).
    Both,
    /// Joint `t` tilts it, alone or with joints whose axes stay parallel to its own (the joints
    /// before `K` other than those have axes along gravity at every configuration, as a
    /// floor-mounted arm's first joint), within the plane of `g` orthogonal to `z_t`: one
    /// equation, `g . (z_K x z_t) = 0`.
    Along(usize),
}

impl Tilt {
    /// The equations of the neutral set: two, or one.
    fn equations(self) -> usize {
        match self {
            Tilt::Both => 2,
            Tilt::Along(_) => 1,
        }
    }
}

/// Why the tracer holds a joint that the failure leaves actuated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeldReason {
    /// It moves neither the tip nor any mass ([`freeswing_model::Chain::is_inert`]).
    Inert,
    /// It keeps the tip in place and hardly changes the failed joint's torque
    /// ([`Failure::is_negligible`]).
    Negligible,
}

impl HeldReason {
    /// `"inert"` or `"negligible"`.
    pub fn as_str(self) -> &'static str {
        match self {
            HeldReason::Inert => "inert",
            HeldReason::Negligible => "negligible",
        }
    }
}

/// Why the tracer holds joint `j` of `failure` at 0 (within its limits) on every curve, or
/// `None` when it does not (solves and regions keep every joint free).
///
/// ```
/// use freeswing_model::{Failure, JointIndex, embedded};
/// use freeswing_trace::held_reason;
/// let arm = embedded::load("paper-spatial")?;
/// let failure = Failure::from_number(&arm, 1)?;
/// assert!(arm.joint_indices().all(|j| held_reason(&failure, j).is_none()));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn held_reason(failure: &Failure<'_>, j: JointIndex) -> Option<HeldReason> {
    if failure.chain().is_inert(j) {
        Some(HeldReason::Inert)
    } else if failure.is_negligible(j) {
        Some(HeldReason::Negligible)
    } else {
        None
    }
}

impl Family {
    /// The family of `kind` with these held joints, or `None` when its set is not a curve in the
    /// task (fewer free joints than that needs).
    pub(crate) fn new(
        failure: &Failure<'_>,
        kind: CurveKind,
        level: Option<Level>,
        rest: RestKind,
        limits: Vec<Held>,
    ) -> Option<Family> {
        let n = failure.chain().dof();
        let m = failure.task().count();
        let stop = match rest {
            RestKind::Free => None,
            r => Some(Held {
                joint: failure.joint().get(),
                value: failure.stop_value(r)?,
            }),
        };
        let k = failure.joint().get();
        if limits
            .iter()
            .any(|h| held_reason(failure, JointIndex::new(h.joint)).is_some())
        {
            // Holding an inert (or negligible, held anyway) joint at a limit changes nothing:
            // no curve of its own.
            return None;
        }
        // On the neutral set nothing after the failed joint matters but the tip: there the
        // joints after it that keep the tip in place are inert too.
        let neutral = kind == CurveKind::Neutral;
        let chain = failure.chain();
        let inert: Vec<Held> = chain
            .joint_indices()
            .filter(|j| j.get() != k && !limits.iter().any(|h| h.joint == j.get()))
            .filter(|&j| {
                held_reason(failure, j).is_some() || (neutral && j.get() > k && chain.keeps_tip(j))
            })
            .map(|j| Held {
                joint: j.get(),
                value: failure.limits(j).map_or(0.0, |l| l.clamp(0.0)),
            })
            .collect();
        let held = limits.len() + usize::from(stop.is_some()) + inert.len();
        let tilt = if kind == CurveKind::Neutral {
            Some(neutral_tilt(failure, level, rest)?)
        } else {
            None
        };
        let equations = usize::from(level.is_some()) + tilt.map_or(0, Tilt::equations);
        let set_dimension = n.checked_sub(held + equations)?;
        let condition = if kind == CurveKind::Neutral {
            // Only where the neutral rests reach an area of the slice (a redundant arm); for
            // an arm that is not, they reach a curve or points, not traced.
            if set_dimension >= m {
                Condition::Extended
            } else {
                return None;
            }
        } else if kind == CurveKind::Stability {
            // The margin is one more equation; its set is a curve in the task when it has the
            // task's dimension minus one. For a redundant arm it is wider, and its fold (where
            // the stable rests end) is the curve.
            if set_dimension == m {
                Condition::Stability
            } else if set_dimension > m && level.is_some() && stop.is_none() {
                Condition::StabilityExtended
            } else {
                return None;
            }
        } else if set_dimension + 1 == m {
            Condition::Set
        } else if set_dimension >= m {
            if held == 0 && level.is_some() && n == m + 1 {
                Condition::Determinant
            } else {
                Condition::Extended
            }
        } else {
            return None;
        };
        Some(Family {
            kind,
            rest,
            level,
            limits,
            stop,
            inert,
            tilt,
            condition,
        })
    }

    /// Every held joint: the one at a limit, the failed one on its stop, the inert ones.
    pub(crate) fn held(&self) -> impl Iterator<Item = &Held> {
        self.limits
            .iter()
            .chain(self.stop.iter())
            .chain(self.inert.iter())
    }

    fn is_held(&self, j: usize) -> bool {
        self.held().any(|h| h.joint == j)
    }

    /// Rows of `A` (task rows plus the torque row when the family has a torque equation, plus
    /// the margin row for the stability boundary of a redundant arm).
    fn a_rows(&self, m: usize) -> usize {
        m + usize::from(self.level.is_some())
            + usize::from(self.has_margin_row())
            + self.axis_rows()
    }

    fn has_margin_row(&self) -> bool {
        self.condition == Condition::StabilityExtended
    }

    /// The two rows of the axis across gravity (neutral families).
    fn axis_rows(&self) -> usize {
        self.tilt.map_or(0, Tilt::equations)
    }
}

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

    /// A starting null vector `lambda` for the extended system at `q`: the left singular vector
    /// of the smallest singular value of the restricted Jacobian `A_F`.
    pub(crate) fn initial_lambda(&mut self, q: &[f64]) -> Result<DVector<f64>, TraceError> {
        Ok(self.left_null(q)?.0)
    }

    /// The left singular vector `lambda` of the smallest singular value of the restricted
    /// Jacobian `A_F` at `q` (`A` left in `self.a`), with the ratio of the second smallest
    /// squared singular value to the largest (near 0 where `lambda` is not defined by `A_F`: a
    /// double rank loss).
    fn left_null(&mut self, q: &[f64]) -> Result<(DVector<f64>, f64), TraceError> {
        self.move_to(q)?;
        self.ws.tau_gradient_into(&mut self.grad);
        if self.family.has_margin_row() {
            self.ws.tau_hessian_into(&mut self.hess);
        }
        if self.family.axis_rows() > 0 {
            self.axis_terms();
        }
        self.fill_a();
        let free: Vec<usize> = (0..self.dof())
            .filter(|&i| !self.family.is_held(i))
            .collect();
        let a_f = self.a.select_columns(&free);
        // Left singular vectors of A_F are the eigenvectors of A_F A_F^T.
        let eig = (&a_f * a_f.transpose()).symmetric_eigen();
        let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let next = order
            .get(1)
            .map_or(f64::INFINITY, |&i| eig.eigenvalues[i].max(0.0));
        let largest = order.last().map_or(0.0, |&i| eig.eigenvalues[i].max(0.0));
        let ratio = if largest > 0.0 { next / largest } else { 0.0 };
        Ok((eig.eigenvectors.column(order[0]).into_owned(), ratio))
    }

    /// Whether the point `q` of one of the family's curves can lie on the boundary of the set
    /// the tip reaches over the free rests in the slice (the second-order Karush-Kuhn-Tucker
    /// condition for an extreme of the tip along the curve's normal), leaving out the held
    /// limit `except` (a limit being released there). With `lambda = (lambda_p, lambda_tau)`
    /// the left null vector of `A_F = [J_F; grad_F tau_K]`, `L = lambda_p . f + lambda_tau
    /// tau_K` is stationary over the free joints, and on the rests it is the tip's extent along
    /// `lambda_p`. Over the directions that move the tip not at all to first order (the right
    /// null space of `A_F`) its Hessian is negative semi-definite where the rests reach no
    /// further along `+lambda_p` nearby (the family's reach lies on one side: a fold), positive
    /// where they reach no further along `-lambda_p`, and indefinite where they reach both ways
    /// (an inner fold: the point is inside). For a set curve (no such directions) both sides
    /// remain. The point is on the boundary only if, for the side found, every held joint's
    /// multiplier `lambda . a_i` pulls against its limit (moving that joint off its limit moves
    /// the tip inwards); else it is inside the reach (and, a stable rest, inside the stable
    /// reach). Families of folds and joint-limit curves of free rests only (`None` for the
    /// others, and where `lambda` is not defined).
    pub(crate) fn may_bound(
        &mut self,
        q: &[f64],
        except: Option<usize>,
    ) -> Result<Option<bool>, TraceError> {
        Ok(self.sides(q, except)?.map(|s| s.max || s.min))
    }

    /// Whether moving the held limit `i` (an index into `Family::limits`) off its limit at `q`
    /// moves the tip out of the reach, to first order, on a side where the point can bound
    /// otherwise ([`System::may_bound`] leaving `i` out): then the curve is not the boundary
    /// there, and the boundary lies beyond it, on rests with that joint released. `None` where
    /// `may_bound` reads nothing.
    pub(crate) fn release_moves_out(
        &mut self,
        q: &[f64],
        i: usize,
    ) -> Result<Option<bool>, TraceError> {
        let Some(sides) = self.sides(q, Some(i))? else {
            return Ok(None);
        };
        let Some(h) = self.family.limits.get(i) else {
            return Ok(None);
        };
        let Some(m) = self.multiplier(&sides.lambda, h) else {
            return Ok(Some(false));
        };
        let o = m * limit_side(self.ws.failure(), h);
        Ok(Some(
            (sides.max && o < -RELEASE_SIGN_TOLERANCE) || (sides.min && o > RELEASE_SIGN_TOLERANCE),
        ))
    }

    /// The multiplier of the held limit `h` along `lambda`: `lambda . a_i / |a_i|` with `a_i`
    /// its column of `A` (filled for the point last read); `None` for a zero column.
    fn multiplier(&self, lambda: &DVector<f64>, h: &Held) -> Option<f64> {
        let column = self.a.column(h.joint);
        let norm = column.norm();
        (norm > 0.0).then(|| lambda.dot(&column) / norm)
    }

    /// The sides of [`System::may_bound`], with the left null vector they are read along.
    fn sides(&mut self, q: &[f64], except: Option<usize>) -> Result<Option<Sides>, TraceError> {
        if !matches!(self.family.kind, CurveKind::Fold | CurveKind::JointLimit)
            || self.family.rest != RestKind::Free
            || self.family.level.is_none()
            || !self.has_null_vector()
        {
            return Ok(None);
        }
        let (lambda, ratio) = self.left_null(q)?;
        if ratio < RELEASE_AMBIGUOUS {
            return Ok(None);
        }
        let m = self.task().count();
        let n = self.dof();
        let free: Vec<usize> = (0..n).filter(|&i| !self.family.is_held(i)).collect();
        let rows = self.family.a_rows(m);
        // Which sides the reach may lie on: +lambda_p (max), -lambda_p (min).
        let (mut max, mut min) = (true, true);
        if free.len() >= rows {
            self.ws.tau_hessian_into(&mut self.hess);
            self.ws
                .gravity()
                .kinematics()
                .jacobian_derivatives_into(self.task(), &mut self.djac);
            let f = free.len();
            let mut h = DMatrix::zeros(f, f);
            for (a, &i) in free.iter().enumerate() {
                for (b, &j) in free.iter().enumerate() {
                    let mut v = lambda[m] * self.hess[(i, j)];
                    for r in 0..m {
                        v += lambda[r] * self.djac[j][(r, i)];
                    }
                    h[(a, b)] = v;
                }
            }
            let h = (&h + h.transpose()) * 0.5;
            let a_f = self.a.select_columns(&free);
            // The right null space of A_F (rank rows - 1 on the curve): the right singular
            // vectors of its f - rows + 1 smallest singular values.
            let eig = (a_f.transpose() * &a_f).symmetric_eigen();
            let mut order: Vec<usize> = (0..f).collect();
            order.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
            let z = DMatrix::from_fn(f, f + 1 - rows, |r, c| eig.eigenvectors[(r, order[c])]);
            let reduced = z.transpose() * &h * &z;
            // Where the arm can move through the boundary's rests without moving the tip (a
            // self-motion that stays on it: a redundant arm at its reach), that direction lies
            // among these too, with no curvature at all: zero but for the rounding of the basis
            // and of the point. Curvatures that small beside the largest count as zero (which
            // keeps the point as a possible boundary, the safe side).
            let curvatures = reduced.symmetric_eigen().eigenvalues;
            let largest = curvatures.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            let zero = CURVATURE_TOLERANCE * largest.max(h.norm());
            for v in curvatures.iter() {
                if *v > zero {
                    max = false;
                }
                if *v < -zero {
                    min = false;
                }
            }
        }
        let failure = self.ws.failure();
        for (k, hld) in self.family.limits.iter().enumerate() {
            if Some(k) == except {
                continue;
            }
            let Some(m) = self.multiplier(&lambda, hld) else {
                continue;
            };
            let o = m * limit_side(failure, hld);
            if o < -RELEASE_SIGN_TOLERANCE {
                max = false;
            }
            if o > RELEASE_SIGN_TOLERANCE {
                min = false;
            }
        }
        Ok(Some(Sides { max, min, lambda }))
    }

    /// Whether the family's condition gives its points a left null vector of `A_F` (the
    /// extended systems, and sets whose `A_F` has fewer columns than rows).
    pub(crate) fn has_null_vector(&self) -> bool {
        matches!(
            self.family.condition,
            Condition::Extended | Condition::StabilityExtended | Condition::Set
        )
    }

    /// Where the family's curve touches the boundary of the family with one limit released
    /// (the same curve kind with that joint free): at `q` on the curve, for each joint held at
    /// a limit (`Family::limits`, in order), `lambda . a_i / |a_i|`, with `lambda` the left null
    /// vector of `A_F` and `a_i` the joint's column of `A`. Where it vanishes, `lambda` is a left
    /// null vector of `A` over the free joints and that joint too: the released family's
    /// condition holds there with the joint at its limit, so its curve passes through this
    /// point (and ends there, at the limit). Along the curve the measure changes sign there;
    /// its sign is the sign of the joint's Lagrange multiplier (which side of the limit the
    /// boundary lies on), up to the sign of `lambda`, which the caller keeps continuous by
    /// passing the previous point's `lambda` as `prev`. `None` where `lambda` is not defined
    /// (two singular values near zero) or for families without a null vector (no extended
    /// system and no set condition).
    pub(crate) fn release_measures(
        &mut self,
        q: &[f64],
        prev: Option<&DVector<f64>>,
    ) -> Result<Option<ReleaseMeasures>, TraceError> {
        if !self.has_null_vector() || self.family.limits.is_empty() {
            return Ok(None);
        }
        let (mut lambda, ratio) = self.left_null(q)?;
        if ratio < RELEASE_AMBIGUOUS {
            return Ok(None);
        }
        if prev.is_some_and(|p| p.dot(&lambda) < 0.0) {
            lambda.neg_mut();
        }
        let measures = self
            .family
            .limits
            .iter()
            .map(|h| self.multiplier(&lambda, h).unwrap_or(0.0))
            .collect();
        Ok(Some(ReleaseMeasures { lambda, measures }))
    }
}

/// Which sides of a point the reach may lie on ([`System::may_bound`]).
struct Sides {
    /// Along `+lambda_p`: the point is a local maximum of the tip's extent along it.
    max: bool,
    /// Along `-lambda_p`.
    min: bool,
    /// The left null vector of `A_F` at the point.
    lambda: DVector<f64>,
}

/// The release measures at a point of a curve ([`System::release_measures`]).
pub(crate) struct ReleaseMeasures {
    /// The left null vector of `A_F`, its sign kept continuous along the curve.
    pub(crate) lambda: DVector<f64>,
    /// Per held limit (`Family::limits`, in order), `lambda . a_i / |a_i|`.
    pub(crate) measures: Vec<f64>,
}

/// `+1` for a joint held at its upper limit (it may only move down), `-1` at its lower limit,
/// `0` for a locked joint.
pub(crate) fn limit_side(failure: &Failure<'_>, h: &Held) -> f64 {
    match failure.limits(JointIndex::new(h.joint)) {
        Some(l) if !l.is_locked() => {
            if (h.value - l.upper).abs() <= (h.value - l.lower).abs() {
                1.0
            } else {
                -1.0
            }
        }
        _ => 0.0,
    }
}

/// Multipliers (cosines of unit vectors' angles) below this are taken as zero by
/// [`System::may_bound`].
const RELEASE_SIGN_TOLERANCE: f64 = 1e-4;
/// Curvatures across the curve below this share of the largest, or of the Hessian's norm, are
/// taken as zero by [`System::may_bound`] (those of self-motions, zero but for rounding).
const CURVATURE_TOLERANCE: f64 = 1e-3;

/// The ratio of the second smallest squared singular value of `A_F` to the largest below which
/// its left null vector is taken as undefined (a double rank loss), and no release is read there.
const RELEASE_AMBIGUOUS: f64 = 1e-12;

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

/// Two unit vectors across gravity `g` (orthogonal to it and to each other): the failed axis is
/// parallel to gravity exactly where both its components along them vanish.
fn across_gravity(g: &freeswing_model::Vec3) -> [freeswing_model::Vec3; 2] {
    let down = g.normalize();
    let least = [
        freeswing_model::Vec3::x(),
        freeswing_model::Vec3::y(),
        freeswing_model::Vec3::z(),
    ]
    .into_iter()
    .min_by(|a, b| down.dot(a).abs().total_cmp(&down.dot(b).abs()))
    .unwrap_or_else(freeswing_model::Vec3::x);
    let e1 = down.cross(&least).normalize();
    [e1, down.cross(&e1)]
}

/// How the failed axis tilts away from gravity, when the neutral set (the failed axis along
/// gravity, every configuration of the joints after it a rest) is a family's set: a
/// free-swinging revolute joint without a spring, free rests, gravity non-zero, and a joint
/// before it that tilts its axis. Decided from the structure at three irregular
/// configurations; `None` also when tilting joints with parallel axes do not keep the axis in a
/// plane through gravity (then the set is not traced).
fn neutral_tilt(failure: &Failure<'_>, level: Option<Level>, rest: RestKind) -> Option<Tilt> {
    let chain = failure.chain();
    let k = failure.joint().get();
    let joint = &chain.joints()[k];
    let g = chain.gravity();
    let applies = level.is_none()
        && rest == RestKind::Free
        && !failure.is_partial()
        && joint.kind() == JointKind::Revolute
        && joint.spring().is_none_or(|s| s.stiffness == 0.0)
        && g.norm() > 0.0;
    if !applies {
        return None;
    }
    let g = g.normalize();
    let tol = 1e-9;
    let n = chain.dof();
    let mut kin = freeswing_model::Kinematics::new(chain);
    let mut tilting = vec![false; k];
    let mut configurations = Vec::new();
    for pass in 0..3 {
        let q: Vec<f64> = (0..n)
            .map(|i| (0.3 + 1.7 * i as f64 * (pass + 1) as f64).sin() * 2.5)
            .collect();
        kin.update(&q).ok()?;
        for (i, t) in tilting.iter_mut().enumerate() {
            if chain.joints()[i].kind() == JointKind::Revolute
                && kin.axes()[i].cross(&g).norm() > tol
            {
                *t = true;
            }
        }
        configurations.push(q);
    }
    let tilting: Vec<usize> = (0..k).filter(|&i| tilting[i]).collect();
    let &t = tilting.first()?;
    // Tilting joints whose axes stay parallel (a UR arm's shoulder lift, elbow and wrist 1 tilt
    // its wrist 2 about one direction) tilt the axis about that direction only: one equation,
    // when the axis stays orthogonal to that direction and the direction across gravity.
    let (mut parallel, mut in_plane) = (true, true);
    for q in &configurations {
        kin.update(q).ok()?;
        let (zt, zk) = (kin.axes()[t], kin.axes()[k]);
        parallel &= tilting
            .iter()
            .all(|&i| kin.axes()[i].cross(&zt).norm() <= tol);
        in_plane &= zt.dot(&zk).abs() <= tol && zt.dot(&g).abs() <= tol;
    }
    match (parallel, in_plane) {
        (false, _) => Some(Tilt::Both),
        (true, true) => Some(Tilt::Along(t)),
        (true, false) => None,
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

#[cfg(test)]
mod tests {
    use super::*;
    use freeswing_model::{LoadOptions, load};

    /// A fixture arm (`fixtures/urdf/<file>`) with its chain ending at `tip`.
    fn fixture(file: &str, tip: &str) -> freeswing_model::Chain {
        let path = format!("{}/../../fixtures/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
        let opts = LoadOptions {
            tip: Some(tip.into()),
            ..Default::default()
        };
        load(&path, &opts).unwrap().chain
    }

    /// The tip's moves across the curve at `q` (normal `normal` in the slice) when the rest is
    /// moved by `delta` and corrected back onto the rests in the slice over the joints `free`
    /// (minimum-norm Newton steps on `tau_K = 0` and the slice): forward kinematics and the
    /// torque only, no multiplier and no Hessian. `None` when the correction fails or leaves the
    /// limits.
    fn moved_across(
        ws: &mut FailureWorkspace<'_>,
        plane: &Plane,
        q: &[f64],
        delta: &[f64],
        free: &[usize],
        normal: &Vec3,
    ) -> Option<f64> {
        let chain = ws.failure().chain();
        ws.update(q).ok()?;
        let tip0 = *ws.gravity().kinematics().tip();
        let mut x: Vec<f64> = q.iter().zip(delta).map(|(a, b)| a + b).collect();
        let n = x.len();
        let mut grad = DVector::zeros(n);
        let mut jac = DMatrix::zeros(3, n);
        for _ in 0..30 {
            ws.update(&x).ok()?;
            let tau = ws.residual(Level::Free);
            ws.tau_gradient_into(&mut grad);
            let mut dplane = vec![0.0; n];
            let off =
                plane.equation_into(ws.gravity().kinematics(), &mut jac, |j, g| dplane[j] = g);
            if tau.abs() < 1e-13 && off.abs() < 1e-14 {
                break;
            }
            let df = DMatrix::from_fn(2, free.len(), |r, c| {
                if r == 0 {
                    grad[free[c]]
                } else {
                    dplane[free[c]]
                }
            });
            let f = DVector::from_vec(vec![tau, off]);
            let step = freeswing_rests::newton::min_norm_step(&f, &df, 0.1)?;
            for (c, &j) in free.iter().enumerate() {
                x[j] += step[c];
            }
        }
        ws.update(&x).ok()?;
        let converged = ws.residual(Level::Free).abs() < 1e-12;
        (converged && chain.within_limits(&x))
            .then(|| normal.dot(&(*ws.gravity().kinematics().tip() - tip0)))
    }

    #[test]
    fn points_called_inside_the_reach_are_inside_it() {
        // The Panda with joint 4 failed, slice z = 0.5: at points of the traced joint-limit
        // curves holding two or more limits, `may_bound` is checked by moving the rest and
        // correcting it back (independently of the multipliers and Hessians it uses): each held
        // joint off its limit alone (first order across the curve), and the free joints along
        // the directions that move the tip not at all to first order (second order). A point
        // called inside must see the tip move across the curve both ways; a point that may
        // bound, one way only (but for a few whose curvature across is too small to tell).
        let arm = fixture("franka_panda/panda.urdf", "panda_hand_tcp");
        let failure = Failure::from_number(&arm, 4).unwrap();
        let plane: Plane = "z=0.5".parse().unwrap();
        let t = crate::trace(&failure, Some(plane), &crate::TraceOptions::default()).unwrap();
        let mut ws = FailureWorkspace::new(&failure);
        let mut rng = freeswing_polyroot::rng::SplitMix64::new(5);
        let (mut inside, mut bounding, mut kept_inside) = (0, 0, 0);
        for c in t.curves.iter().filter(|c| {
            c.kind == CurveKind::JointLimit && c.rest == RestKind::Free && c.at_limits.len() >= 2
        }) {
            let limits: Vec<Held> = c
                .at_limits
                .iter()
                .map(|l| Held {
                    joint: l.joint.get(),
                    value: l.value,
                })
                .collect();
            let family =
                Family::new(&failure, c.kind, c.level, RestKind::Free, limits.clone()).unwrap();
            let free: Vec<usize> = (0..arm.dof()).filter(|&j| !family.is_held(j)).collect();
            let mut sys = System::new(&failure, family, Some(plane));
            for i in (1..c.points.len().saturating_sub(1)).step_by(37) {
                let q = &c.points[i].q;
                let Some(verdict) = sys.may_bound(q, None).unwrap() else {
                    continue;
                };
                let along = Vec3::from(c.points[i + 1].tip) - Vec3::from(c.points[i - 1].tip);
                let normal = plane.normal().cross(&along).normalize();
                let eps = 1e-3;
                // Each held joint off its limit: the first-order rate across the curve (two
                // steps, Richardson), which decides; too small a rate decides nothing.
                let mut moves = Vec::new();
                let mut unclear = false;
                for h in &limits {
                    let mut d = vec![0.0; arm.dof()];
                    d[h.joint] = -limit_side(&failure, h) * eps;
                    let whole = moved_across(&mut ws, &plane, q, &d, &free, &normal);
                    d[h.joint] *= 0.5;
                    let half = moved_across(&mut ws, &plane, q, &d, &free, &normal);
                    let (Some(whole), Some(half)) = (whole, half) else {
                        unclear = true;
                        continue;
                    };
                    let rate = (4.0 * half - whole) / eps;
                    unclear |= rate.abs() < 1e-2;
                    moves.push(rate * eps);
                }
                if unclear {
                    continue;
                }
                // The right null space of A_F at q.
                sys.left_null(q).unwrap();
                let a_f = sys.a.select_columns(&free);
                let svd = a_f.clone().svd(false, true);
                let v_t = svd.v_t.unwrap();
                let rank = svd.singular_values.iter().filter(|s| **s > 1e-9).count();
                // The free joints along the null space: second order across the curve; moves
                // too small to tell from rounding (a self-motion) decide nothing.
                for _ in 0..24 {
                    let mut d = vec![0.0; arm.dof()];
                    for r in rank..v_t.nrows().min(free.len()) {
                        let w = rng.uniform(-1.0, 1.0);
                        for (cix, &j) in free.iter().enumerate() {
                            d[j] += 30.0 * eps * w * v_t[(r, cix)];
                        }
                    }
                    moves.extend(
                        moved_across(&mut ws, &plane, q, &d, &free, &normal)
                            .filter(|w| w.abs() > 1e-8),
                    );
                }
                let seen = moves.len();
                if rank < free.len() && seen == limits.len() {
                    // No second-order move large enough to read.
                    continue;
                }
                let out = moves.iter().any(|w| *w > 0.0);
                let back = moves.iter().any(|w| *w < 0.0);
                if verdict {
                    // The safe side: a point kept that is inside (by curvatures too small for
                    // the test's tolerance) costs time, not a boundary.
                    bounding += 1;
                    if out && back {
                        kept_inside += 1;
                    }
                } else {
                    inside += 1;
                    assert!(
                        out && back,
                        "inside at {:?}, moves {moves:?}",
                        c.points[i].tip
                    );
                }
            }
        }
        eprintln!("{inside} inside, {bounding} bounding, {kept_inside} of them inside");
        assert!(
            inside >= 10 && bounding >= 10,
            "{inside} inside, {bounding} bounding"
        );
        assert!(
            kept_inside * 3 <= bounding,
            "{kept_inside} of {bounding} points kept as a possible boundary are inside"
        );
    }

    #[test]
    fn parallel_tilting_joints_tilt_the_axis_about_one_direction() {
        // UR5: shoulder lift, elbow and wrist 1 (axes parallel) tilt wrist 2's axis: one
        // equation, about the first of them. The Panda's joint 4 is tilted by joints 2 and 3,
        // whose axes are not parallel: two.
        let arm = fixture("ur5/ur5_robot.urdf", "tool0");
        let failure = Failure::from_number(&arm, 5).unwrap();
        assert_eq!(
            neutral_tilt(&failure, None, RestKind::Free),
            Some(Tilt::Along(1))
        );
        let arm = fixture("franka_panda/panda.urdf", "panda_hand_tcp");
        let failure = Failure::from_number(&arm, 4).unwrap();
        assert_eq!(
            neutral_tilt(&failure, None, RestKind::Free),
            Some(Tilt::Both)
        );
    }
}
