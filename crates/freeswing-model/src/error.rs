//! Errors of chain construction and evaluation.

use crate::JointIndex;
use std::fmt;

/// The part of a chain description a [`ModelError`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// The gravity vector.
    Gravity,
    /// The tip offset in the last frame.
    Tip,
    /// The fixed transform from the previous link frame to a joint.
    Origin(JointIndex),
    /// A joint's axis.
    Axis(JointIndex),
    /// The fixed transform from a joint's moving frame to its link frame.
    LinkOffset(JointIndex),
    /// A link's mass.
    Mass(JointIndex),
    /// A link's centre of mass.
    CentreOfMass(JointIndex),
    /// A link's inertia tensor.
    Inertia(JointIndex),
    /// A joint's spring.
    Spring(JointIndex),
    /// A joint's limits.
    Limits(JointIndex),
}

impl Field {
    /// The joint the field belongs to, if any.
    pub fn joint(self) -> Option<JointIndex> {
        match self {
            Field::Gravity | Field::Tip => None,
            Field::Origin(j)
            | Field::Axis(j)
            | Field::LinkOffset(j)
            | Field::Mass(j)
            | Field::CentreOfMass(j)
            | Field::Inertia(j)
            | Field::Spring(j)
            | Field::Limits(j) => Some(j),
        }
    }

    /// The field's name as it is written in an arm file.
    pub fn key(self) -> &'static str {
        match self {
            Field::Gravity => "gravity",
            Field::Tip => "tip",
            Field::Origin(_) => "origin",
            Field::Axis(_) => "axis",
            Field::LinkOffset(_) => "dh",
            Field::Mass(_) => "mass",
            Field::CentreOfMass(_) => "com",
            Field::Inertia(_) => "inertia",
            Field::Spring(_) => "spring",
            Field::Limits(_) => "limits",
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.joint() {
            Some(j) => write!(f, "{j}, `{}`", self.key()),
            None => write!(f, "`{}`", self.key()),
        }
    }
}

/// Why a chain could not be built, or why a call on it was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The chain has no joints.
    #[error("the chain has no joints: at least one is needed")]
    NoJoints,
    /// The chain has more joints than supported.
    #[error("the chain has {count} joints; at most {max} are supported", max = crate::MAX_JOINTS)]
    TooManyJoints {
        /// How many joints were given.
        count: usize,
    },
    /// A number is NaN or infinite.
    #[error("{field}: every number must be finite, found {value}")]
    NonFinite {
        /// Where.
        field: Field,
        /// The offending value.
        value: f64,
    },
    /// A link mass is negative.
    #[error("{field}: a mass must be non-negative, found {mass}", field = Field::Mass(*joint))]
    NegativeMass {
        /// Which link.
        joint: JointIndex,
        /// The mass given.
        mass: f64,
    },
    /// All link masses are zero.
    #[error("the total mass of the links is zero: gravity would put no torque on any joint")]
    ZeroTotalMass,
    /// A joint axis has zero length.
    #[error("{field}: the joint axis has zero length", field = Field::Axis(*joint))]
    ZeroAxis {
        /// Which joint.
        joint: JointIndex,
    },
    /// A lower joint limit is above the upper one.
    #[error("{field}: lower limit {lower} is above upper limit {upper}", field = Field::Limits(*joint))]
    LimitsReversed {
        /// Which joint.
        joint: JointIndex,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A spring stiffness is negative.
    #[error("{field}: spring stiffness must be non-negative, found {stiffness}", field = Field::Spring(*joint))]
    NegativeStiffness {
        /// Which joint.
        joint: JointIndex,
        /// The stiffness given.
        stiffness: f64,
    },
    /// An inertia tensor is not a physical one.
    #[error("{field}: {reason}", field = Field::Inertia(*joint))]
    InvalidInertia {
        /// Which link.
        joint: JointIndex,
        /// What is wrong with it.
        reason: String,
    },
    /// A configuration has the wrong number of joint values.
    #[error("expected {expected} joint values, got {got}")]
    JointCount {
        /// The chain's number of joints.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A joint value is NaN or infinite.
    #[error("the value of {joint} is {value:e}: joint values must be finite and at most {max:e} in magnitude", max = crate::MAX_MAGNITUDE)]
    NonFiniteJointValue {
        /// Which joint.
        joint: JointIndex,
        /// The value given.
        value: f64,
    },
    /// A number larger than [`crate::MAX_MAGNITUDE`]: sums and products of such numbers (total
    /// mass, reach, torque scale) would overflow.
    #[error("{field}: {value:e} is too large to compute with (at most {max:e} in magnitude)", max = crate::MAX_MAGNITUDE)]
    TooLarge {
        /// Where.
        field: Field,
        /// The offending value.
        value: f64,
    },
    /// The failed joint's limits coincide: it is locked and cannot swing.
    #[error(
        "{joint} is locked: its lower and upper limits are both {value}, so it cannot swing after a failure (analyse the arm with that joint fixed, or ignore limits)"
    )]
    LockedJoint {
        /// The failed joint.
        joint: JointIndex,
        /// Its only value.
        value: f64,
    },
    /// A torque bound that is negative or not finite.
    #[error("the torque bound of a partial failure must be finite and non-negative, found {value}")]
    TorqueBound {
        /// The bound given.
        value: f64,
    },
    /// A joint locked at a value outside its limits ([`crate::Chain::locked`]).
    #[error(
        "{joint} cannot be locked at {value}: its limits are {lower} to {upper} (a revolute joint's angle is taken modulo a turn)"
    )]
    LockOutsideLimits {
        /// The locked joint.
        joint: JointIndex,
        /// The value asked for.
        value: f64,
        /// Its lower limit.
        lower: f64,
        /// Its upper limit.
        upper: f64,
    },
    /// A sweep of lock values of another size than 2 to [`crate::MAX_LOCK_VALUES`].
    #[error("{count} lock values: a sweep takes between 2 and {max}", max = crate::MAX_LOCK_VALUES)]
    LockValues {
        /// The number asked for.
        count: usize,
    },
    /// A torque bound (a partial failure) with a mode that locks the joint, which holds it
    /// whatever the torque.
    #[error(
        "the {mode} failure mode locks the joint, which then holds itself: a torque bound means nothing there"
    )]
    ModeWithTorqueBound {
        /// The mode.
        mode: String,
    },
    /// A method asked for a failure mode it does not compute.
    #[error(
        "{method} does not compute the {mode} failure mode (docs/failure-modes.md says which methods do)"
    )]
    ModeNotAvailable {
        /// The mode.
        mode: String,
        /// The method.
        method: &'static str,
    },
    /// Locking the chain's only joint leaves nothing to move.
    #[error("{joint} is the chain's only joint: locked, it leaves no arm to move")]
    LockLeavesNoJoint {
        /// The joint.
        joint: JointIndex,
    },
    /// A joint number is outside the chain.
    #[error("joint number {number} is out of range: the chain has joints 1 to {dof}")]
    JointOutOfRange {
        /// The one-based number given.
        number: usize,
        /// The chain's number of joints.
        dof: usize,
    },
}

impl ModelError {
    /// The field the error is about, where it is about one.
    pub fn field(&self) -> Option<Field> {
        match self {
            ModelError::NonFinite { field, .. } => Some(*field),
            ModelError::NegativeMass { joint, .. } => Some(Field::Mass(*joint)),
            ModelError::ZeroAxis { joint } => Some(Field::Axis(*joint)),
            ModelError::LimitsReversed { joint, .. } => Some(Field::Limits(*joint)),
            ModelError::NegativeStiffness { joint, .. } => Some(Field::Spring(*joint)),
            ModelError::InvalidInertia { joint, .. } => Some(Field::Inertia(*joint)),
            ModelError::TooLarge { field, .. } => Some(*field),
            ModelError::LockedJoint { joint, .. } => Some(Field::Limits(*joint)),
            ModelError::LockOutsideLimits { joint, .. } => Some(Field::Limits(*joint)),
            _ => None,
        }
    }
}
