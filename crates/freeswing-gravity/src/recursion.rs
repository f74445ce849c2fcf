//! Gravity torques alone by the paper's local-frame recursion (eqs. 25-26), for callers that
//! need `g` many times without derivatives (root finders, sweeps).
//!
//! A forward pass carries gravity into each motion frame (`gamma_i = R_i^T gamma_{i-1}`); a
//! backward pass accumulates the outboard first moment about each joint in that joint's frame,
//! `sigma_i = m_i c_i + R_{i+1} sigma_{i+1} + M_{i+1} t_{i+1}` (eq. 26 with `M` from eq. 25). Then
//! `g_i = gamma_x sigma_y - gamma_y sigma_x` for a revolute joint (eq. 22 with the axis as local z)
//! and `g_i = -M_i gamma_z` for a prismatic one (eq. 23). It needs no base-frame positions at all.

use freeswing_model::spatial::{post_rot_z, post_trans_z};
use freeswing_model::{Chain, JointKind, ModelError, Pose, Vec3};

/// Allocation-free evaluator of the gravity torques of one chain.
///
/// ```
/// use freeswing_gravity::GravityTorques;
/// let arm = freeswing_model::embedded::load("paper-planar").unwrap();
/// let mut eval = GravityTorques::new(&arm);
/// let g = eval.torques(&arm, &[0.0, 0.0, 0.0])?;
/// assert!((g[2] - 9.81 * 0.5).abs() < 1e-12);
/// # Ok::<(), freeswing_model::ModelError>(())
/// ```
#[derive(Clone, Debug)]
pub struct GravityTorques {
    kinds: Vec<JointKind>,
    mass: Vec<f64>,
    composite_mass: Vec<f64>,
    transforms: Vec<Pose>,
    gravity_local: Vec<Vec3>,
    g: Vec<f64>,
}

impl GravityTorques {
    /// An evaluator for `chain`.
    pub fn new(chain: &Chain) -> Self {
        let n = chain.dof();
        let mut composite_mass = vec![0.0; n];
        let mut acc = 0.0;
        for (i, j) in chain.joints().iter().enumerate().rev() {
            acc += j.link().mass;
            composite_mass[i] = acc;
        }
        Self {
            kinds: chain.joints().iter().map(|j| j.kind()).collect(),
            mass: chain.joints().iter().map(|j| j.link().mass).collect(),
            composite_mass,
            transforms: vec![Pose::identity(); n],
            gravity_local: vec![Vec3::zeros(); n],
            g: vec![0.0; n],
        }
    }

    /// The gravity torques `g_i` at `q` (the same values as [`crate::GravityWorkspace::g`]).
    pub fn torques(&mut self, chain: &Chain, q: &[f64]) -> Result<&[f64], ModelError> {
        chain.check_configuration(q)?;
        let n = chain.dof();
        if n != self.g.len() {
            return Err(ModelError::JointCount {
                expected: self.g.len(),
                got: n,
            });
        }
        let fixed = chain.canonical_fixed();
        let mut gamma = *chain.gravity();
        for i in 0..n {
            let x = match self.kinds[i] {
                JointKind::Revolute => {
                    let (s, c) = q[i].sin_cos();
                    post_rot_z(&fixed[i], c, s)
                }
                JointKind::Prismatic => post_trans_z(&fixed[i], q[i]),
            };
            gamma = x.rotation.inverse_transform_vector(&gamma);
            self.gravity_local[i] = gamma;
            self.transforms[i] = x;
        }
        let coms = chain.canonical_coms();
        let mut sigma = Vec3::zeros();
        for i in (0..n).rev() {
            let m = self.mass[i];
            let mut s = coms[i] * m;
            if i + 1 < n {
                let x = &self.transforms[i + 1];
                s += x.rotation * sigma + x.translation.vector * self.composite_mass[i + 1];
            }
            sigma = s;
            let gm = &self.gravity_local[i];
            self.g[i] = match self.kinds[i] {
                JointKind::Revolute => gm.x * sigma.y - gm.y * sigma.x,
                JointKind::Prismatic => -self.composite_mass[i] * gm.z,
            };
        }
        Ok(&self.g)
    }
}
