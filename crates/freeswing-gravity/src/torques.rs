//! Gravity torques and their first and second derivatives (paper Section 3).
//!
//! With `w_i` the unit axis of joint `i`, `o_i` a point on it, `c_l` the centre of mass of link `l`
//! and `gravity` the physical (downward) acceleration, all in the base frame:
//!
//! * composite mass `M_i = sum_{l >= i} m_l` (eq. 25) and composite first moment about the axis
//!   point `s*_i = sum_{l >= i} m_l (c_l - o_i)` (eq. 26, expressed in the base frame);
//! * `v_i = w_i x s*_i` for a revolute joint, `v_i = M_i w_i` for a prismatic one;
//! * the gravity torque `g_i = -gravity . v_i`, which is eq. 22 (revolute) and eq. 23 (prismatic)
//!   with the paper's upward `g = -gravity`, and equals `dU/dq_i` for the potential energy
//!   `U = -sum_l m_l gravity . c_l` (docs/conventions.md; Pinocchio's `computeGeneralizedGravity`).
//!
//! Differentiating with eqs. 31-34 (a revolute joint `a` rotates everything outboard of it
//! rigidly about its axis; a prismatic joint translates it, which changes no direction and no
//! relative position), and writing `e_a = w_a x gravity`:
//!
//! * `dg_b/dq_c = dg_c/dq_b = e_a . v_c` with `a = b <= c` when joint `b` is revolute, else 0
//!   (eqs. 29-34; symmetric, since it is the Hessian of `U`);
//! * `d^2 g_i / dq_j dq_k = e_a . (w_b x v_c)` for the sorted indices `a <= b <= c` of `(i, j, k)`
//!   when joints `a` and `b` are revolute, else 0 (eqs. 38-45; fully symmetric in `i, j, k`).
//!
//! These closed forms are what eqs. 29-45 reduce to once the cases of eqs. 31-34 and 40-45 are
//! substituted; the tests check them against the paper's case-by-case formulas, against finite
//! differences of `U`, and against Pinocchio's values.

use freeswing_model::{Chain, JointIndex, JointKind, Kinematics, ModelError, Vec3};
use nalgebra::{DMatrix, DVector};

/// Reusable per-configuration workspace for gravity torques and their derivatives (like
/// Pinocchio's `Data`): build once per chain with [`GravityWorkspace::new`], then
/// [`GravityWorkspace::update`] for each configuration. Updating allocates nothing. The workspace
/// borrows its chain and reads every model quantity (masses, springs, gravity) from it.
///
/// ```
/// use freeswing_gravity::GravityWorkspace;
/// let arm = freeswing_model::embedded::load("paper-planar")?;
/// let mut ws = GravityWorkspace::new(&arm);
/// ws.update(&[0.0, 0.0, 0.0])?;
/// // Stretched out along x: joint 1 holds the whole arm's first moment, 9.81 * (0.5 + 1.5 + 2.5).
/// assert!((ws.g()[0] - 9.81 * 4.5).abs() < 1e-12);
/// # Ok::<(), freeswing_gravity::GravityError>(())
/// ```
#[derive(Clone, Debug)]
pub struct GravityWorkspace<'c> {
    kin: Kinematics<'c>,
    /// The chain's joint kinds (borrowed, for the inner loops).
    kinds: &'c [JointKind],
    /// `s*_i` about the axis point of joint i.
    first_moment: Vec<Vec3>,
    /// `v_i` (see the module docs).
    v: Vec<Vec3>,
    /// `e_i = w_i x gravity`.
    e: Vec<Vec3>,
    g: Vec<f64>,
}

impl<'c> GravityWorkspace<'c> {
    /// A workspace for `chain`, set to the zero configuration.
    pub fn new(chain: &'c Chain) -> Self {
        let n = chain.dof();
        let mut ws = Self {
            kin: Kinematics::new(chain),
            kinds: chain.canonical().kinds(),
            first_moment: vec![Vec3::zeros(); n],
            v: vec![Vec3::zeros(); n],
            e: vec![Vec3::zeros(); n],
            g: vec![0.0; n],
        };
        ws.refresh();
        ws
    }

    /// Recomputes kinematics and gravity quantities at configuration `q` (refused: a `q` of the
    /// wrong length or with a non-finite value).
    pub fn update(&mut self, q: &[f64]) -> Result<(), ModelError> {
        self.kin.update(q)?;
        self.refresh();
        Ok(())
    }

    /// Recomputes the gravity quantities from the current kinematics: O(n).
    fn refresh(&mut self) {
        let chain = self.kin.chain();
        let canonical = chain.canonical();
        let (mass, composite, kinds) = (
            canonical.masses(),
            canonical.composite_masses(),
            canonical.kinds(),
        );
        let gravity = *chain.gravity();
        let n = self.g.len();
        let coms = self.kin.coms();
        let axes = self.kin.axes();
        let origins = self.kin.joint_origins();
        // S_i = sum_{l >= i} m_l c_l, then s*_i = S_i - M_i o_i.
        let mut s = Vec3::zeros();
        for i in (0..n).rev() {
            s += coms[i] * mass[i];
            self.first_moment[i] = s - origins[i] * composite[i];
            let w = axes[i];
            self.v[i] = match kinds[i] {
                JointKind::Revolute => w.cross(&self.first_moment[i]),
                JointKind::Prismatic => w * composite[i],
            };
            self.e[i] = w.cross(&gravity);
            self.g[i] = -gravity.dot(&self.v[i]);
        }
    }

    /// The chain.
    pub fn chain(&self) -> &'c Chain {
        self.kin.chain()
    }
    /// The kinematics of the current configuration.
    pub fn kinematics(&self) -> &Kinematics<'c> {
        &self.kin
    }
    /// The current configuration.
    pub fn q(&self) -> &[f64] {
        self.kin.q()
    }
    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.g.len()
    }
    /// Physical gravity used (base frame).
    pub fn gravity(&self) -> &'c Vec3 {
        self.chain().gravity()
    }
    /// The joint kinds.
    #[inline]
    pub fn kinds(&self) -> &'c [JointKind] {
        self.kinds
    }

    fn check(&self, j: JointIndex) -> Result<usize, ModelError> {
        Ok(self.chain().check_joint(j)?.get())
    }

    /// Composite mass `M_j` of links `j..n` (eq. 25).
    pub fn composite_mass(&self, j: JointIndex) -> Result<f64, ModelError> {
        Ok(self.composite(self.check(j)?))
    }
    /// Composite first moment `s*` of links `j..n` about the point on joint `j`'s axis, in the
    /// base frame (eq. 26; the paper's `s*_{j-1}`).
    pub fn first_moment(&self, j: JointIndex) -> Result<Vec3, ModelError> {
        Ok(self.first_moment[self.check(j)?])
    }

    /// Gravity torques `g_i` of all joints (eqs. 22-23), the generalized forces the actuators
    /// must supply to hold the arm still against gravity.
    pub fn g(&self) -> &[f64] {
        &self.g
    }

    /// The potential energy `U = -sum m_l gravity . c_l` of the current configuration (gravity
    /// only, springs excluded), relative to the base origin.
    pub fn potential_energy(&self) -> f64 {
        let gravity = self.gravity();
        self.kin
            .coms()
            .iter()
            .zip(self.chain().canonical().masses())
            .map(|(c, m)| -m * gravity.dot(c))
            .sum()
    }

    /// `dg_b/dq_c` for any `b, c` (0-based positions): symmetric.
    #[inline]
    pub(crate) fn dg(&self, b: usize, c: usize) -> f64 {
        let (a, c) = if b <= c { (b, c) } else { (c, b) };
        match self.kinds()[a] {
            JointKind::Revolute => self.e[a].dot(&self.v[c]),
            JointKind::Prismatic => 0.0,
        }
    }

    /// `d^2 g_i / dq_j dq_k` for any three positions.
    #[inline]
    fn d2g(&self, i: usize, j: usize, k: usize) -> f64 {
        let (a, b, c) = sort3(i, j, k);
        let kinds = self.kinds();
        if kinds[a] == JointKind::Prismatic || kinds[b] == JointKind::Prismatic {
            return 0.0;
        }
        let wb = &self.kin.axes()[b];
        self.e[a].dot(&wb.cross(&self.v[c]))
    }

    /// The gradient of the gravity torques, `out[(i, j)] = dg_i/dq_j` (eqs. 29-34), O(n^2).
    /// `out` is resized if its shape is wrong; otherwise nothing is allocated.
    pub fn g_gradient_into(&self, out: &mut DMatrix<f64>) {
        let n = self.dof();
        if out.shape() != (n, n) {
            *out = DMatrix::zeros(n, n);
        }
        for c in 0..n {
            for b in 0..=c {
                let v = self.dg(b, c);
                out[(b, c)] = v;
                out[(c, b)] = v;
            }
        }
    }

    /// The gradient of the gravity torques (allocating).
    pub fn g_gradient(&self) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(self.dof(), self.dof());
        self.g_gradient_into(&mut m);
        m
    }

    /// The Hessian of `g_k` at a position already checked, into `out` (resized if needed).
    pub(crate) fn hessian_at(&self, k: usize, out: &mut DMatrix<f64>) {
        let n = self.dof();
        if out.shape() != (n, n) {
            *out = DMatrix::zeros(n, n);
        }
        for j in 0..n {
            for i in 0..=j {
                let v = self.d2g(k, i, j);
                out[(i, j)] = v;
                out[(j, i)] = v;
            }
        }
    }

    /// The Hessian of `g_k`: `out[(i, j)] = d^2 g_k / dq_i dq_j` (eqs. 38-45), O(n^2).
    pub fn g_hessian_into(&self, k: JointIndex, out: &mut DMatrix<f64>) -> Result<(), ModelError> {
        self.hessian_at(self.check(k)?, out);
        Ok(())
    }

    /// The Hessian of `g_k` (allocating).
    pub fn g_hessian(&self, k: JointIndex) -> Result<DMatrix<f64>, ModelError> {
        let mut m = DMatrix::zeros(self.dof(), self.dof());
        self.g_hessian_into(k, &mut m)?;
        Ok(m)
    }

    /// The Hessians of every `g_k`, base first: `result[k][(i, j)] = d^2 g_k / dq_i dq_j`, O(n^3).
    pub fn g_hessians(&self) -> Vec<DMatrix<f64>> {
        let n = self.dof();
        let mut all = vec![DMatrix::zeros(n, n); n];
        for c in 0..n {
            for b in 0..=c {
                for a in 0..=b {
                    let v = self.d2g(a, b, c);
                    for (x, y, z) in permutations(a, b, c) {
                        all[x][(y, z)] = v;
                    }
                }
            }
        }
        all
    }

    /// `tau_k` at a position already checked.
    #[inline]
    pub(crate) fn tau_at(&self, k: usize) -> f64 {
        self.g[k] + self.stiffness_at(k) * (self.kin.q()[k] - self.rest_at(k))
    }

    /// The torque the actuator of joint `k` must supply: `tau_k = g_k + stiffness (q_k - rest)`
    /// (docs/conventions.md; eq. 47 for the paper's spring).
    pub fn tau(&self, k: JointIndex) -> Result<f64, ModelError> {
        Ok(self.tau_at(self.check(k)?))
    }

    /// The gradient of `tau_k` at a position already checked.
    pub(crate) fn tau_gradient_at(&self, k: usize, out: &mut DVector<f64>) {
        let n = self.dof();
        if out.len() != n {
            *out = DVector::zeros(n);
        }
        for j in 0..n {
            out[j] = self.dg(k, j);
        }
        out[k] += self.stiffness_at(k);
    }

    /// The gradient of `tau_k` (row `k` of the gravity gradient plus the spring's stiffness on the
    /// diagonal), into `out` (resized if its length is wrong).
    pub fn tau_gradient_into(
        &self,
        k: JointIndex,
        out: &mut DVector<f64>,
    ) -> Result<(), ModelError> {
        self.tau_gradient_at(self.check(k)?, out);
        Ok(())
    }

    /// The gradient of `tau_k` (allocating).
    pub fn tau_gradient(&self, k: JointIndex) -> Result<DVector<f64>, ModelError> {
        let mut v = DVector::zeros(self.dof());
        self.tau_gradient_into(k, &mut v)?;
        Ok(v)
    }

    /// The Hessian of `tau_k`: that of `g_k`, since a linear spring adds no curvature.
    pub fn tau_hessian_into(
        &self,
        k: JointIndex,
        out: &mut DMatrix<f64>,
    ) -> Result<(), ModelError> {
        self.g_hessian_into(k, out)
    }

    /// The spring stiffness of joint `k` (0 without a spring).
    pub fn stiffness(&self, k: JointIndex) -> Result<f64, ModelError> {
        Ok(self.stiffness_at(self.check(k)?))
    }

    /// The length used to make tolerances relative ([`Chain::length_scale`]).
    pub fn length_scale(&self) -> f64 {
        self.chain().length_scale()
    }
    pub(crate) fn e(&self, k: usize) -> &Vec3 {
        &self.e[k]
    }
    pub(crate) fn composite(&self, k: usize) -> f64 {
        self.chain().canonical().composite_masses()[k]
    }
    pub(crate) fn moment(&self, k: usize) -> &Vec3 {
        &self.first_moment[k]
    }
    #[inline]
    pub(crate) fn stiffness_at(&self, k: usize) -> f64 {
        self.chain().joints()[k]
            .spring()
            .map_or(0.0, |s| s.stiffness)
    }
    #[inline]
    fn rest_at(&self, k: usize) -> f64 {
        self.chain().joints()[k].spring().map_or(0.0, |s| s.rest)
    }
}

fn sort3(i: usize, j: usize, k: usize) -> (usize, usize, usize) {
    let (a, b) = if i <= j { (i, j) } else { (j, i) };
    if k >= b {
        (a, b, k)
    } else if k >= a {
        (a, k, b)
    } else {
        (k, a, b)
    }
}

/// The distinct orderings of `(a, b, c)`.
fn permutations(a: usize, b: usize, c: usize) -> impl Iterator<Item = (usize, usize, usize)> {
    let all = [
        (a, b, c),
        (a, c, b),
        (b, a, c),
        (b, c, a),
        (c, a, b),
        (c, b, a),
    ];
    all.into_iter()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sort3_sorts() {
        for (i, j, k) in [
            (0, 1, 2),
            (2, 1, 0),
            (1, 2, 0),
            (1, 0, 2),
            (0, 2, 1),
            (2, 0, 1),
            (1, 1, 0),
            (0, 0, 0),
        ] {
            let (a, b, c) = sort3(i, j, k);
            assert!(a <= b && b <= c);
            let mut v = [i, j, k];
            v.sort();
            assert_eq!([a, b, c], v);
        }
    }
}
