//! Joints and links: what one step of a serial chain is made of.

use crate::spatial::{Pose, Vec3};
use nalgebra::{Matrix3, Unit};

/// How a joint moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the joint axis; the joint value is an angle in radians.
    Revolute,
    /// Translation along the joint axis; the joint value is a distance in metres.
    Prismatic,
}

impl JointKind {
    /// `"revolute"` or `"prismatic"`.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// A linear joint spring: it adds `stiffness * (q - rest)` to the torque the actuator must supply
/// (docs/conventions.md; the paper's eq. 47 uses `stiffness = |gravity|`, `rest = 0`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// Stiffness in N m/rad (revolute) or N/m (prismatic), non-negative.
    pub stiffness: f64,
    /// The joint value at which the spring exerts no torque.
    pub rest: f64,
}

impl Spring {
    /// The spring's contribution to the holding torque at joint value `q`.
    #[inline]
    pub fn torque(&self, q: f64) -> f64 {
        self.stiffness * (q - self.rest)
    }
}

/// Joint travel limits, `lower <= q <= upper`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lowest joint value.
    pub lower: f64,
    /// Highest joint value.
    pub upper: f64,
}

impl Limits {
    /// Whether `q` lies within the limits (bounds included).
    #[inline]
    pub fn contains(&self, q: f64) -> bool {
        self.lower <= q && q <= self.upper
    }

    /// `q` moved into the limits (never panics: with reversed limits the upper one wins, and a
    /// NaN `q` comes out as a limit).
    #[inline]
    pub fn clamp(&self, q: f64) -> f64 {
        q.max(self.lower).min(self.upper)
    }

    /// Whether the limits leave the joint no travel (`lower == upper`): a locked joint.
    #[inline]
    pub fn is_locked(&self) -> bool {
        self.lower == self.upper
    }

    /// The value of the physical joint position `q` that these limits accept, or `None`.
    ///
    /// For a `periodic` joint (a revolute one, whose angle is physical modulo 2 pi), that is some
    /// `q + 2 pi n`: the one nearest to `q` wrapped to `[-pi, pi)`, so that every winding of the
    /// same angle gives the same answer. Otherwise it is `q` itself. A value within rounding
    /// ([`LIMIT_SLACK`] relative to the bound) of a limit counts as on it and is moved onto it.
    /// With `strict`, only values strictly between the limits are accepted (the free rest of a
    /// failed joint, which on a limit rests on its stop).
    ///
    /// ```
    /// use freeswing_model::Limits;
    /// use std::f64::consts::PI;
    /// let l = Limits { lower: 0.5, upper: 4.0 };
    /// assert_eq!(l.representative(3.5, true, false), Some(3.5));
    /// let r = l.representative(3.5 - 2.0 * PI, true, false).unwrap();
    /// assert!((r - 3.5).abs() < 1e-12);
    /// assert_eq!(l.representative(0.2, true, false), None);
    /// assert_eq!(l.representative(0.5, true, true), None); // on the stop
    /// assert_eq!(l.representative(4.5, false, false), None); // prismatic: no winding
    /// ```
    pub fn representative(&self, q: f64, periodic: bool, strict: bool) -> Option<f64> {
        if !q.is_finite() {
            return None;
        }
        let slack = |b: f64| LIMIT_SLACK * (1.0 + b.abs());
        let (lo, hi) = if strict {
            (
                self.lower + slack(self.lower),
                self.upper - slack(self.upper),
            )
        } else {
            (
                self.lower - slack(self.lower),
                self.upper + slack(self.upper),
            )
        };
        let v = if periodic {
            let tau = 2.0 * std::f64::consts::PI;
            let w = wrap_angle(q);
            if w < lo {
                w + tau * ((lo - w) / tau).ceil()
            } else if w > hi {
                w - tau * ((w - hi) / tau).ceil()
            } else {
                w
            }
        } else {
            q
        };
        if strict {
            (lo < v && v < hi).then_some(v)
        } else {
            (lo <= v && v <= hi).then(|| self.clamp(v))
        }
    }
}

/// How close to a limit, relative to `1 + |limit|`, a joint value counts as on it: a few hundred
/// rounding units, far below any mechanical tolerance.
pub const LIMIT_SLACK: f64 = 1e-13;

/// Mass properties of one link, in the link's own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkInertia {
    /// Mass in kg, non-negative.
    pub mass: f64,
    /// Centre of mass in the link frame, metres.
    pub com: Vec3,
    /// Rotational inertia about the centre of mass, in the link frame's axes (kg m^2). Gravity
    /// torques do not need it; it is carried for later dynamic analyses.
    pub inertia: Option<Matrix3<f64>>,
}

impl LinkInertia {
    /// A point mass at `com`.
    pub fn point(mass: f64, com: Vec3) -> Self {
        Self {
            mass,
            com,
            inertia: None,
        }
    }
}

/// One joint with the link it moves, as given by a constructor, before validation.
///
/// The pose of link frame `i` is
/// `L_i = L_{i-1} * origin_i * Motion(axis_i, q_i) * link_offset_i`, with `L_0` the base frame and
/// `Motion` a rotation about (revolute) or a translation along (prismatic) the axis through the
/// joint frame's origin. Standard D-H rows have `origin = I`, `axis = z` and
/// `link_offset = Rz(theta) Tz(d) Tx(a) Rx(alpha)`; URDF joints have `link_offset = I`.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpec {
    /// An optional name (URDF joint name, or the arm file's `name` of the link).
    pub name: Option<String>,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Fixed transform from the previous link frame to the joint frame.
    pub origin: Pose,
    /// The joint axis in the joint frame; any non-zero length (it is normalised).
    pub axis: Vec3,
    /// Fixed transform from the moved joint frame to this link's frame.
    pub link_offset: Pose,
    /// The link's mass properties in its own frame.
    pub link: LinkInertia,
    /// An optional joint spring.
    pub spring: Option<Spring>,
    /// Optional joint limits.
    pub limits: Option<Limits>,
}

/// A validated joint of a [`crate::Chain`].
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub(crate) name: Option<String>,
    pub(crate) kind: JointKind,
    pub(crate) origin: Pose,
    pub(crate) axis: Unit<Vec3>,
    pub(crate) link_offset: Pose,
    pub(crate) link: LinkInertia,
    pub(crate) spring: Option<Spring>,
    pub(crate) limits: Option<Limits>,
}

impl Joint {
    /// The joint's name, if it has one.
    #[inline]
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }
    /// Revolute or prismatic.
    #[inline]
    pub fn kind(&self) -> JointKind {
        self.kind
    }
    /// Fixed transform from the previous link frame to the joint frame.
    #[inline]
    pub fn origin(&self) -> &Pose {
        &self.origin
    }
    /// The unit joint axis in the joint frame.
    #[inline]
    pub fn axis(&self) -> &Unit<Vec3> {
        &self.axis
    }
    /// Fixed transform from the moved joint frame to the link frame.
    #[inline]
    pub fn link_offset(&self) -> &Pose {
        &self.link_offset
    }
    /// The mass properties of the link this joint moves.
    #[inline]
    pub fn link(&self) -> &LinkInertia {
        &self.link
    }
    /// The joint spring, if any.
    #[inline]
    pub fn spring(&self) -> Option<&Spring> {
        self.spring.as_ref()
    }
    /// The joint limits, if any.
    #[inline]
    pub fn limits(&self) -> Option<&Limits> {
        self.limits.as_ref()
    }
    /// Whether the joint's value is an angle modulo 2 pi: a revolute joint without a spring (a
    /// spring's torque tells `q` from `q + 2 pi`). Such values are compared and reported wrapped.
    #[inline]
    pub fn is_periodic(&self) -> bool {
        self.kind == JointKind::Revolute && self.spring.is_none_or(|s| s.stiffness == 0.0)
    }
}

/// An angle wrapped to `[-pi, pi)` (docs/conventions.md's convention for reported joint angles).
///
/// ```
/// use freeswing_model::wrap_angle;
/// assert_eq!(wrap_angle(std::f64::consts::PI), -std::f64::consts::PI);
/// assert!((wrap_angle(7.0) - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
/// assert_eq!(wrap_angle(0.1), 0.1); // an angle already in range is returned unchanged
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::PI;
    if (-PI..PI).contains(&a) {
        return a;
    }
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w >= PI { w - 2.0 * PI } else { w }
}
