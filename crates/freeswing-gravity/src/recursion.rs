//! Gravity torques alone by the paper's local-frame recursion (eqs. 25-26), for callers that
//! need `g` many times without derivatives (root finders, sweeps).
//!
//! A forward pass carries gravity into each motion frame (`gamma_i = R_i^T gamma_{i-1}`); a
//! backward pass accumulates the outboard first moment about each joint in that joint's frame,
//! `sigma_i = m_i c_i + R_{i+1} sigma_{i+1} + M_{i+1} t_{i+1}` (eq. 26 with `M` from eq. 25). Then
//! `g_i = gamma_x sigma_y - gamma_y sigma_x` for a revolute joint (eq. 22 with the axis as local z)
//! and `g_i = -M_i gamma_z` for a prismatic one (eq. 23). It needs no base-frame positions at all.

use freeswing_model::{Chain, JointKind, ModelError, Vec3};

/// Allocation-free evaluator of the gravity torques of one chain.
///
/// ```
/// use freeswing_gravity::GravityTorques;
/// let arm = freeswing_model::embedded::load("paper-planar")?;
/// let mut eval = GravityTorques::new(&arm);
/// let g = eval.torques(&[0.0, 0.0, 0.0])?;
/// assert!((g[2] - 9.81 * 0.5).abs() < 1e-12);
/// # Ok::<(), freeswing_gravity::GravityError>(())
/// ```
#[derive(Clone, Debug)]
pub struct GravityTorques<'c> {
    chain: &'c Chain,
    /// `(cos q_i, sin q_i)` of the revolute joints, from the forward pass.
    motion: Vec<(f64, f64)>,
    gravity_local: Vec<Vec3>,
    g: Vec<f64>,
}

impl<'c> GravityTorques<'c> {
    /// An evaluator for `chain`.
    pub fn new(chain: &'c Chain) -> Self {
        let n = chain.dof();
        Self {
            chain,
            motion: vec![(1.0, 0.0); n],
            gravity_local: vec![Vec3::zeros(); n],
            g: vec![0.0; n],
        }
    }

    /// The chain.
    pub fn chain(&self) -> &'c Chain {
        self.chain
    }

    /// The gravity torques `g_i` at `q` (the same values as [`crate::GravityWorkspace::g`]).
    pub fn torques(&mut self, q: &[f64]) -> Result<&[f64], ModelError> {
        let chain = self.chain;
        chain.check_configuration(q)?;
        let n = chain.dof();
        let canonical = chain.canonical();
        // Joint i's transform is X_i = F_i Z(q_i). Neither pass builds it: the forward pass
        // takes gravity through F_i^T and then the z-rotation by -q_i; the backward pass rotates
        // by q_i and then by F_i (a z-translation moves the origin along F_i's z instead).
        // Slices of one length, so that the loops below carry no bounds checks.
        let fixed = &canonical.fixed()[..n];
        let coms = &canonical.coms()[..n];
        let (q, kinds, mass, composite) = (
            &q[..n],
            &canonical.kinds()[..n],
            &canonical.masses()[..n],
            &canonical.composite_masses()[..n],
        );
        let (motion, gravity_local, g) = (
            &mut self.motion[..n],
            &mut self.gravity_local[..n],
            &mut self.g[..n],
        );
        let mut gamma = *chain.gravity();
        for i in 0..n {
            let u = fixed[i].rotation.inverse_transform_vector(&gamma);
            gamma = match kinds[i] {
                JointKind::Revolute => {
                    let (s, c) = q[i].sin_cos();
                    motion[i] = (c, s);
                    Vec3::new(c * u.x + s * u.y, c * u.y - s * u.x, u.z)
                }
                JointKind::Prismatic => u,
            };
            gravity_local[i] = gamma;
        }
        let mut sigma = Vec3::zeros();
        for i in (0..n).rev() {
            let mut s = coms[i] * mass[i];
            if i + 1 < n {
                let f = &fixed[i + 1];
                let (rotated, t) = match kinds[i + 1] {
                    JointKind::Revolute => {
                        let (c, sn) = motion[i + 1];
                        (
                            Vec3::new(
                                c * sigma.x - sn * sigma.y,
                                sn * sigma.x + c * sigma.y,
                                sigma.z,
                            ),
                            f.translation.vector,
                        )
                    }
                    JointKind::Prismatic => (
                        sigma,
                        f.translation.vector + f.rotation.matrix().column(2) * q[i + 1],
                    ),
                };
                s += f.rotation * rotated + t * composite[i + 1];
            }
            sigma = s;
            let gm = &gravity_local[i];
            g[i] = match kinds[i] {
                JointKind::Revolute => gm.x * sigma.y - gm.y * sigma.x,
                JointKind::Prismatic => -composite[i] * gm.z,
            };
        }
        Ok(&self.g)
    }
}
