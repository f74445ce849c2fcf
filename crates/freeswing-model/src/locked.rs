//! A joint locked at a value: the healthy arm of one joint fewer (docs/failure-modes.md).
//!
//! Locking joint `k` at `A` fixes link `k` to link `k - 1` by
//! `T = origin_k * Motion(axis_k, A) * link_offset_k` (the chain's pose recursion, see
//! [`crate::JointSpec`]): the next joint's origin becomes `T * origin_{k+1}`, or, for the last
//! joint, the tip becomes `T * tip`; link `k`'s mass joins link `k - 1`'s (combined centre of
//! mass, and the inertia about it by the parallel-axis theorem). Locking the first joint fixes
//! its link to the base, where its mass bears on no joint and is dropped.

use crate::error::ModelError;
use crate::index::JointIndex;
use crate::joint::{Joint, JointKind, JointSpec, LinkInertia};
use crate::spatial::{Pose, Vec3, translation};
use crate::{Chain, ChainSpec};
use nalgebra::{Matrix3, Rotation3, Translation3, Unit};

/// The motion of a joint of `kind` about or along the unit `axis` by `q`.
fn motion(kind: JointKind, axis: &Unit<Vec3>, q: f64) -> Pose {
    match kind {
        JointKind::Revolute => Pose::from_parts(
            Translation3::identity(),
            Rotation3::from_axis_angle(axis, q),
        ),
        JointKind::Prismatic => translation(axis.into_inner() * q),
    }
}

/// The inertia about its own centre of mass of a point mass `m` at `d` from a centre, about
/// that centre (parallel-axis term `m (|d|^2 E - d d^T)`).
fn parallel_axis(m: f64, d: &Vec3) -> Matrix3<f64> {
    (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
}

/// Link `b` (in link `a`'s frame by `to_a`) joined to link `a`: one rigid body.
fn joined(a: &LinkInertia, b: &LinkInertia, to_a: &Pose) -> LinkInertia {
    let mass = a.mass + b.mass;
    let b_com = (to_a * nalgebra::Point3::from(b.com)).coords;
    let com = if mass > 0.0 {
        (a.com * a.mass + b_com * b.mass) / mass
    } else {
        a.com
    };
    // Rotational inertia only where one of the two carries it (a point mass has none about its
    // own centre); each about the joined centre by the parallel-axis theorem.
    let inertia = (a.inertia.is_some() || b.inertia.is_some()).then(|| {
        let r = to_a.rotation.matrix();
        let ia = a.inertia.unwrap_or_else(Matrix3::zeros);
        let ib = r * b.inertia.unwrap_or_else(Matrix3::zeros) * r.transpose();
        ia + parallel_axis(a.mass, &(a.com - com)) + ib + parallel_axis(b.mass, &(b_com - com))
    });
    LinkInertia { mass, com, inertia }
}

/// The specification of a validated joint (its axis already unit).
fn spec_of(joint: &Joint) -> JointSpec {
    JointSpec {
        name: joint.name.clone(),
        kind: joint.kind,
        origin: joint.origin,
        axis: joint.axis.into_inner(),
        link_offset: joint.link_offset,
        link: joint.link.clone(),
        spring: joint.spring,
        limits: joint.limits,
    }
}

impl Chain {
    /// The healthy arm of one joint fewer that this chain becomes with joint `j` locked at
    /// `value` (an angle in radians, a displacement in metres): the other joints keep their
    /// order, names, springs and limits; gravity is the same. With the remaining joint values
    /// `q'` (this chain's `q` less `q_j`) its links are where this chain's are at `q` with
    /// `q_j = value`, and so are the tip and every centre of mass.
    ///
    /// Refused: a joint outside the chain, a value that is not finite or lies outside the
    /// joint's limits ([`ModelError::LockOutsideLimits`]; a revolute joint's angle is accepted
    /// modulo a turn), the chain's only joint ([`ModelError::LockLeavesNoJoint`]), and a lock
    /// that leaves no mass on any joint ([`ModelError::ZeroTotalMass`]).
    ///
    /// ```
    /// use freeswing_model::{embedded, JointIndex, Kinematics};
    /// let arm = embedded::load("paper-planar")?;
    /// let two_link = arm.locked(JointIndex::new(2), 0.5)?;
    /// assert_eq!(two_link.dof(), 2);
    /// let (mut full, mut reduced) = (Kinematics::new(&arm), Kinematics::new(&two_link));
    /// full.update(&[0.3, -0.7, 0.5])?;
    /// reduced.update(&[0.3, -0.7])?;
    /// assert!((full.tip() - reduced.tip()).norm() < 1e-12);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn locked(&self, j: JointIndex, value: f64) -> Result<Chain, ModelError> {
        let j = self.check_joint(j)?;
        let joint = &self.joints()[j.get()];
        if !value.is_finite() || value.abs() > crate::MAX_MAGNITUDE {
            return Err(ModelError::NonFiniteJointValue { joint: j, value });
        }
        if let Some(l) = &joint.limits
            && l.representative(value, joint.is_periodic(), false)
                .is_none()
        {
            return Err(ModelError::LockOutsideLimits {
                joint: j,
                value,
                lower: l.lower,
                upper: l.upper,
            });
        }
        if self.dof() == 1 {
            return Err(ModelError::LockLeavesNoJoint { joint: j });
        }
        let fixed = joint.origin * motion(joint.kind, &joint.axis, value) * joint.link_offset;
        let k = j.get();
        let mut joints: Vec<JointSpec> = self.joints().iter().map(spec_of).collect();
        let locked = joints.remove(k);
        let mut tip = *self.tip();
        if k > 0 {
            let parent = &mut joints[k - 1];
            parent.link = joined(&parent.link, &locked.link, &fixed);
        }
        match joints.get_mut(k) {
            Some(next) => next.origin = fixed * next.origin,
            None => tip = (fixed * nalgebra::Point3::from(*self.tip())).coords,
        }
        Chain::new(ChainSpec {
            name: self.name().to_string(),
            joints,
            gravity: *self.gravity(),
            tip,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two bodies joined: the mass adds, the centre is the weighted mean, and the inertia about
    /// it is each body's own (turned into the first frame) plus `m d^2` terms; for point masses
    /// on a line that is `m1 m2 / (m1 + m2) * l^2` about the perpendicular axes.
    #[test]
    fn joined_links_add_mass_centre_and_inertia() {
        let a = LinkInertia {
            mass: 1.0,
            com: Vec3::zeros(),
            inertia: Some(Matrix3::zeros()),
        };
        let b = LinkInertia::point(3.0, Vec3::zeros());
        let to_a = translation(Vec3::new(2.0, 0.0, 0.0));
        let j = joined(&a, &b, &to_a);
        assert_eq!(j.mass, 4.0);
        assert!((j.com - Vec3::new(1.5, 0.0, 0.0)).norm() < 1e-15);
        let i = j.inertia.unwrap();
        let reduced = 1.0 * 3.0 / 4.0 * 4.0;
        assert!((i[(1, 1)] - reduced).abs() < 1e-12 && (i[(2, 2)] - reduced).abs() < 1e-12);
        assert!(i[(0, 0)].abs() < 1e-12);
        // A body's own inertia turns with it: a rod along x in b's frame, b turned a quarter
        // turn about z, lies along y in a's frame.
        let rod = LinkInertia {
            mass: 1.0,
            com: Vec3::zeros(),
            inertia: Some(Matrix3::from_diagonal(&Vec3::new(0.0, 1.0, 1.0))),
        };
        let massless = LinkInertia::point(0.0, Vec3::zeros());
        let turned = Pose::from_parts(
            Translation3::identity(),
            Rotation3::from_axis_angle(&Vec3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        let r = joined(&massless, &rod, &turned).inertia.unwrap();
        assert!((r - Matrix3::from_diagonal(&Vec3::new(1.0, 0.0, 1.0))).norm() < 1e-12);
        // Point masses alone carry no rotational inertia of their own.
        assert!(joined(&b, &b, &to_a).inertia.is_none());
    }
}
