//! A torque below any friction is no torque: a base joint whose axis is a hair off gravity
//! (an `rpy="3.1416 ..."` in a URDF, 7e-6 rad from pi) bears a gravity torque thousands of times
//! below anything a geared joint's friction would let move. Analysed exactly, its failure has two
//! rests per pose, one of them stable, and the arm looks as if it could hardly survive the
//! failure; physically the joint stays where it failed: it is neutral. [`Chain::aligned_gravity`]
//! turns gravity onto such an axis (by the tilt, a few microradians), so that every method sees
//! the neutral joint it is.

use crate::chain::Chain;
use crate::index::JointIndex;
use crate::joint::JointKind;
use crate::kinematics::Kinematics;
use crate::spatial::Vec3;

/// The relative bound on a negligible torque: a base joint whose gravity torque is at most this
/// share of the arm's torque scale (`|gravity|` times the total mass times the length scale) in
/// every configuration counts as bearing none. At 1e-4 it is far below the friction of a geared
/// joint, and the turn of gravity that makes the torque vanish (the axis' tilt) changes every
/// other joint's torque by less than the same share.
pub const NEGLIGIBLE_TORQUE: f64 = 1e-4;

/// A base joint's torque below this share of the torque scale is rounding (an axis given with
/// pi to sixteen digits): the layers treat it as none already, and gravity is left as it is.
const ROUNDING: f64 = 1e-12;

/// How [`Chain::aligned_gravity`] turned gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GravityAlignment {
    /// The base joint whose axis gravity was turned onto.
    pub joint: JointIndex,
    /// The angle between the axis and gravity before (radians).
    pub tilt: f64,
    /// A bound on that joint's gravity torque before, in every configuration (N m).
    pub torque_bound: f64,
    /// The arm's torque scale (N m) the bound is compared with.
    pub torque_scale: f64,
    /// The gravity before and after.
    pub from: Vec3,
    /// The gravity after: the same magnitude, along the axis.
    pub to: Vec3,
}

impl std::fmt::Display for GravityAlignment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}'s axis is {:.1e} rad from vertical: its gravity torque is at most {:.1e} N m, {:.1e} of the arm's torque scale, below any friction, so it is treated as bearing none (gravity turned onto the axis by that angle; neutral wherever it fails); the exact model keeps the tilt",
            self.joint,
            self.tilt,
            self.torque_bound,
            self.torque_bound / self.torque_scale,
        )
    }
}

impl Chain {
    /// This chain with gravity turned onto the first joint's axis, when that axis is so nearly
    /// along gravity that the joint's gravity torque is negligible ([`NEGLIGIBLE_TORQUE`] of the
    /// torque scale) in every configuration but above rounding (1e-12 of the scale); `None`
    /// otherwise (an axis along gravity to rounding needs no turn, one farther off bears a real
    /// torque).
    ///
    /// The first joint's axis is fixed in the base frame, and the torque on a revolute joint
    /// about a fixed axis `w` is `(gravity x w) . s` for the first moment `s` of the masses after
    /// it, so `|tau_1| <= |gravity| sin(tilt) * 2 lever_moment(1)` (twice [`Chain::lever_moment`],
    /// which is the largest of three configurations' moments). A joint with a spring is never
    /// turned onto (its torque is the spring's).
    pub fn aligned_gravity(&self) -> Option<(Chain, GravityAlignment)> {
        let first = self.joints().first()?;
        if first.kind() != JointKind::Revolute || first.spring().is_some_and(|s| s.stiffness != 0.0)
        {
            return None;
        }
        let gravity = *self.gravity();
        let g = gravity.norm();
        if g == 0.0 {
            return None;
        }
        let mut kin = Kinematics::new(self);
        kin.update(&vec![0.0; self.dof()]).ok()?;
        let w = kin.axis(JointIndex::new(0))?.normalize();
        let sin = gravity.cross(&w).norm() / g;
        let torque_bound = g * sin * 2.0 * self.lever_moment(JointIndex::new(0));
        let torque_scale = g * self.total_mass() * self.length_scale();
        // Below rounding (a file's pi to sixteen digits) the other layers see no torque already.
        if !(torque_bound > ROUNDING * torque_scale
            && torque_bound <= NEGLIGIBLE_TORQUE * torque_scale)
        {
            return None;
        }
        let to = w * (g * gravity.dot(&w).signum());
        let turned = self.clone().with_gravity(to).ok()?;
        Some((
            turned,
            GravityAlignment {
                joint: JointIndex::new(0),
                tilt: sin.asin(),
                torque_bound,
                torque_scale,
                from: gravity,
                to,
            },
        ))
    }
}
