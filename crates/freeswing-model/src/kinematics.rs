//! Forward kinematics, the geometric Jacobian and its partial derivatives.
//!
//! [`Kinematics`] is the reusable per-configuration workspace (like Pinocchio's `Data`): build it
//! once for a chain, then [`Kinematics::update`] it for each configuration without allocating.
//! It borrows the chain it was built for, so a workspace can never be fed another arm's data.

use crate::JointIndex;
use crate::chain::Chain;
use crate::error::ModelError;
use crate::joint::JointKind;
use crate::spatial::{Pose, Vec3, compose, post_rot_z, post_trans_z};
use nalgebra::{DMatrix, Point3};

/// Which rows of the Jacobian to produce.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JacobianRows {
    /// The tip's base-frame x and y velocity (2 rows): the task space of planar arms.
    PlanarXY,
    /// The tip's linear velocity (3 rows).
    Position,
    /// Linear velocity then angular velocity of the last frame (6 rows).
    Full,
}

impl JacobianRows {
    /// The number of rows.
    pub fn count(self) -> usize {
        match self {
            JacobianRows::PlanarXY => 2,
            JacobianRows::Position => 3,
            JacobianRows::Full => 6,
        }
    }
}

/// Kinematic quantities of one configuration of one chain, all in the base frame.
///
/// ```
/// use freeswing_model::{JacobianRows, Kinematics, embedded};
/// let arm = embedded::load("paper-planar")?;
/// let mut kin = Kinematics::new(&arm);
/// kin.update(&[std::f64::consts::FRAC_PI_2, 0.0, 0.0])?;
/// assert!((kin.tip().y - 3.0).abs() < 1e-12);
/// assert_eq!(kin.jacobian(JacobianRows::Full).shape(), (6, 3));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Kinematics<'c> {
    chain: &'c Chain,
    q: Vec<f64>,
    /// Motion frames `B_i` (canonical form).
    motion: Vec<Pose>,
    /// Unit joint axes `z_{i-1}` in the paper's notation.
    axis: Vec<Vec3>,
    /// Points on the joint axes (joint frame origins before the joint's own motion).
    origin: Vec<Vec3>,
    /// Link centres of mass.
    com: Vec<Vec3>,
    tip: Vec3,
}

impl<'c> Kinematics<'c> {
    /// A workspace for `chain`, set to the zero configuration.
    pub fn new(chain: &'c Chain) -> Self {
        let n = chain.dof();
        let mut k = Self {
            chain,
            q: vec![0.0; n],
            motion: vec![Pose::identity(); n],
            axis: vec![Vec3::z(); n],
            origin: vec![Vec3::zeros(); n],
            com: vec![Vec3::zeros(); n],
            tip: Vec3::zeros(),
        };
        k.compute();
        k
    }

    /// The chain this workspace computes.
    #[inline]
    pub fn chain(&self) -> &'c Chain {
        self.chain
    }

    /// Recomputes every frame for configuration `q` (joint values, base first). Refuses a `q` of
    /// the wrong length or with a non-finite value.
    pub fn update(&mut self, q: &[f64]) -> Result<(), ModelError> {
        self.chain.check_configuration(q)?;
        self.q.copy_from_slice(q);
        self.compute();
        Ok(())
    }

    fn compute(&mut self) {
        let c = self.chain.canonical();
        let mut prev = Pose::identity();
        let frames = self
            .motion
            .iter_mut()
            .zip(self.axis.iter_mut())
            .zip(self.origin.iter_mut())
            .zip(self.com.iter_mut());
        let data = c.fixed.iter().zip(&c.kinds).zip(&c.com).zip(&self.q);
        for ((((motion, axis), origin), com), (((fixed, kind), local_com), &q)) in frames.zip(data)
        {
            // B_i = B_{i-1} * (F_i * Z(q_i)): the z-motion is applied to the fixed transform
            // first, which is cheaper than composing full poses twice.
            let b = match kind {
                JointKind::Revolute => {
                    let (s, co) = q.sin_cos();
                    compose(&prev, &post_rot_z(fixed, co, s))
                }
                JointKind::Prismatic => compose(&prev, &post_trans_z(fixed, q)),
            };
            *axis = b.rotation.matrix().column(2).into_owned();
            *origin = match kind {
                JointKind::Revolute => b.translation.vector,
                JointKind::Prismatic => b.translation.vector - *axis * q,
            };
            *com = (b * Point3::from(*local_com)).coords;
            *motion = b;
            prev = b;
        }
        self.tip = (prev * Point3::from(c.tip)).coords;
    }

    /// The number of joints.
    #[inline]
    pub fn dof(&self) -> usize {
        self.q.len()
    }
    /// The configuration last computed.
    #[inline]
    pub fn q(&self) -> &[f64] {
        &self.q
    }
    /// The tip position.
    #[inline]
    pub fn tip(&self) -> &Vec3 {
        &self.tip
    }
    /// The unit axis of joint `j` (the paper's `z_{j-1}`), or `None` when `j` is not a joint of
    /// this chain (like every accessor taking a [`JointIndex`]).
    #[inline]
    pub fn axis(&self, j: JointIndex) -> Option<&Vec3> {
        self.axis.get(j.get())
    }
    /// All joint axes, base first.
    #[inline]
    pub fn axes(&self) -> &[Vec3] {
        &self.axis
    }
    /// A point on the axis of joint `j`: the origin of its frame.
    #[inline]
    pub fn joint_origin(&self, j: JointIndex) -> Option<&Vec3> {
        self.origin.get(j.get())
    }
    /// All joint origins, base first.
    #[inline]
    pub fn joint_origins(&self) -> &[Vec3] {
        &self.origin
    }
    /// The centre of mass of link `j`.
    #[inline]
    pub fn com(&self, j: JointIndex) -> Option<&Vec3> {
        self.com.get(j.get())
    }
    /// All link centres of mass, base first.
    #[inline]
    pub fn coms(&self) -> &[Vec3] {
        &self.com
    }
    /// The joint kinds, base first.
    #[inline]
    pub fn kinds(&self) -> &'c [JointKind] {
        &self.chain.canonical().kinds
    }
    /// The pose of link frame `j` (the frame its centre of mass is given in; D-H frame `j`).
    #[inline]
    pub fn link_pose(&self, j: JointIndex) -> Option<Pose> {
        let m2l = self.chain.canonical().motion_to_link.get(j.get())?;
        Some(self.motion[j.get()] * m2l)
    }
    /// The poses of all link frames, base first.
    pub fn link_poses(&self) -> Vec<Pose> {
        let c = self.chain.canonical();
        self.motion
            .iter()
            .zip(&c.motion_to_link)
            .map(|(m, l)| m * l)
            .collect()
    }

    /// Column `i` of the Jacobian: (linear part, angular part).
    fn column(&self, i: usize) -> (Vec3, Vec3) {
        let w = self.axis[i];
        match self.kinds()[i] {
            JointKind::Revolute => (w.cross(&(self.tip - self.origin[i])), w),
            JointKind::Prismatic => (w, Vec3::zeros()),
        }
    }

    fn shape(rows: JacobianRows, out: &mut DMatrix<f64>, n: usize) {
        if out.nrows() != rows.count() || out.ncols() != n {
            *out = DMatrix::zeros(rows.count(), n);
        }
    }

    fn write_column(rows: JacobianRows, out: &mut DMatrix<f64>, i: usize, lin: &Vec3, ang: &Vec3) {
        let r = rows.count().min(3);
        for k in 0..r {
            out[(k, i)] = lin[k];
        }
        if rows == JacobianRows::Full {
            for k in 0..3 {
                out[(3 + k, i)] = ang[k];
            }
        }
    }

    /// The geometric Jacobian of the tip into `out` (resized if it has the wrong shape; no
    /// allocation otherwise). Column `i` is `[z_i x (p - o_i); z_i]` for a revolute joint and
    /// `[z_i; 0]` for a prismatic one.
    pub fn jacobian_into(&self, rows: JacobianRows, out: &mut DMatrix<f64>) {
        let n = self.dof();
        Self::shape(rows, out, n);
        for i in 0..n {
            let (lin, ang) = self.column(i);
            Self::write_column(rows, out, i, &lin, &ang);
        }
    }

    /// The geometric Jacobian of the tip (allocating).
    pub fn jacobian(&self, rows: JacobianRows) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(rows.count(), self.dof());
        self.jacobian_into(rows, &mut m);
        m
    }

    /// The partial derivative of the Jacobian with respect to joint value `q_k`, into `out`.
    ///
    /// With `w` the axes and `J_i` the columns: for `k < i` and joint `k` revolute,
    /// `dJ_i/dq_k = w_k x J_i` (both parts); for `k >= i`, the linear part is `w_i x J_k^lin` when
    /// joint `i` is revolute; every other entry is zero.
    ///
    /// Refuses a `k` that is not a joint of this chain.
    pub fn jacobian_derivative_into(
        &self,
        k: JointIndex,
        rows: JacobianRows,
        out: &mut DMatrix<f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        if k.get() >= n {
            return Err(ModelError::JointOutOfRange {
                number: k.number(),
                dof: n,
            });
        }
        self.derivative_into(k.get(), rows, out);
        Ok(())
    }

    /// Every `dJ/dq_k`, `out[k]` for `k = 0..n`, into reused matrices (the vector and its
    /// matrices are resized when their shapes are wrong; nothing is allocated otherwise).
    pub fn jacobian_derivatives_into(&self, rows: JacobianRows, out: &mut Vec<DMatrix<f64>>) {
        let n = self.dof();
        out.resize_with(n, || DMatrix::zeros(rows.count(), n));
        for (k, m) in out.iter_mut().enumerate() {
            self.derivative_into(k, rows, m);
        }
    }

    fn derivative_into(&self, k: usize, rows: JacobianRows, out: &mut DMatrix<f64>) {
        let n = self.dof();
        Self::shape(rows, out, n);
        let kinds = self.kinds();
        let (lin_k, _) = self.column(k);
        let wk = self.axis[k];
        for i in 0..n {
            let (lin, ang) = if k < i {
                match kinds[k] {
                    JointKind::Revolute => {
                        let (li, ai) = self.column(i);
                        (wk.cross(&li), wk.cross(&ai))
                    }
                    JointKind::Prismatic => (Vec3::zeros(), Vec3::zeros()),
                }
            } else {
                match kinds[i] {
                    JointKind::Revolute => (self.axis[i].cross(&lin_k), Vec3::zeros()),
                    JointKind::Prismatic => (Vec3::zeros(), Vec3::zeros()),
                }
            };
            Self::write_column(rows, out, i, &lin, &ang);
        }
    }

    /// The derivatives of the Jacobian contracted with a row weighting `lambda` (one entry per
    /// row of `rows`): `out[(i, k)] = sum_r lambda_r dJ[r, i]/dq_k`, the Hessian of
    /// `lambda . x(q)` for the task coordinates `x` (symmetric in its linear rows), into `out`
    /// (resized if it is not `n x n`; nothing allocated otherwise). The same numbers as
    /// [`Kinematics::jacobian_derivatives_into`] contracted by hand, in `O(n^2)` dot products
    /// instead of `n^2` cross products: with `c_k = lambda_lin x z_k`, `d_k = lambda_ang x z_k`
    /// and column `i` of the Jacobian `(l_i, a_i)`, the entry is `c_k . l_i + d_k . a_i` for a
    /// revolute `k < i` and `c_i . l_k` for a revolute `i <= k` (zero at prismatic joints
    /// otherwise), because `lambda . (z x v) = (lambda x z) . v`.
    ///
    /// # Panics
    /// If `lambda` has fewer entries than `rows` has rows.
    pub fn contracted_jacobian_derivatives_into(
        &self,
        rows: JacobianRows,
        lambda: &[f64],
        out: &mut DMatrix<f64>,
    ) {
        let n = self.dof();
        if out.shape() != (n, n) {
            *out = DMatrix::zeros(n, n);
        }
        let count = rows.count();
        let lin = Vec3::new(
            lambda[0],
            lambda[1],
            if count >= 3 { lambda[2] } else { 0.0 },
        );
        let ang = if rows == JacobianRows::Full {
            Vec3::new(lambda[3], lambda[4], lambda[5])
        } else {
            Vec3::zeros()
        };
        // Per joint: its Jacobian column (l, a) and c = lambda_lin x z, d = lambda_ang x z
        // (zero for a prismatic joint, whose column does not turn), cached for up to 16 joints.
        let terms = |i: usize| {
            let (l, a) = self.column(i);
            match self.kinds()[i] {
                JointKind::Revolute => [l, a, lin.cross(&self.axis[i]), ang.cross(&self.axis[i])],
                JointKind::Prismatic => [l, a, Vec3::zeros(), Vec3::zeros()],
            }
        };
        const CACHED: usize = 16;
        let mut cache = [[Vec3::zeros(); 4]; CACHED];
        if n <= CACHED {
            for (i, t) in cache.iter_mut().enumerate().take(n) {
                *t = terms(i);
            }
        }
        let get = |i: usize| if n <= CACHED { cache[i] } else { terms(i) };
        for k in 0..n {
            let [l_k, _, c_k, d_k] = get(k);
            for i in 0..n {
                let [l_i, a_i, c_i, _] = get(i);
                out[(i, k)] = if k < i {
                    c_k.dot(&l_i) + d_k.dot(&a_i)
                } else {
                    c_i.dot(&l_k)
                };
            }
        }
    }

    /// The partial derivative of the Jacobian with respect to `q_k` (allocating).
    pub fn jacobian_derivative(
        &self,
        k: JointIndex,
        rows: JacobianRows,
    ) -> Result<DMatrix<f64>, ModelError> {
        let mut m = DMatrix::zeros(rows.count(), self.dof());
        self.jacobian_derivative_into(k, rows, &mut m)?;
        Ok(m)
    }
}

impl Chain {
    /// The tip position at configuration `q` (convenience; allocates a [`Kinematics`]).
    ///
    /// ```
    /// let arm = freeswing_model::embedded::load("paper-planar")?;
    /// let tip = arm.tip_position(&[std::f64::consts::FRAC_PI_2, 0.0, 0.0])?;
    /// assert!((tip - freeswing_model::Vec3::new(0.0, 3.0, 0.0)).norm() < 1e-12);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn tip_position(&self, q: &[f64]) -> Result<Vec3, ModelError> {
        let mut k = Kinematics::new(self);
        k.update(q)?;
        Ok(k.tip)
    }
}
