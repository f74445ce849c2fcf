//! Stability of a configuration for a failed joint (paper eq. 24).

use crate::torques::GravityWorkspace;
use freeswing_model::{JointIndex, JointKind, ModelError};

/// Relative tolerance below which a stability margin counts as zero ([`Stability::Neutral`]).
pub const NEUTRAL_TOLERANCE: f64 = 1e-9;

/// How a free-swinging joint responds to a small push at a configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stability {
    /// A restoring torque: the pose is a local minimum of the potential along the failed joint.
    Stable,
    /// The joint falls away from the pose.
    Unstable,
    /// No restoring torque to first order: the joint axis is parallel to gravity, the outboard
    /// centre of mass lies on the axis, or (a prismatic joint without spring) gravity's force does
    /// not depend on the joint value.
    Neutral,
}

impl Stability {
    /// `"stable"`, `"unstable"` or `"neutral"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Unstable => "unstable",
            Stability::Neutral => "neutral",
        }
    }
}

/// Why a configuration is [`Stability::Neutral`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NeutralReason {
    /// The failed joint's axis is parallel to gravity (or gravity is zero): gravity puts no torque
    /// on it in any configuration.
    AxisAlongGravity,
    /// The composite centre of mass of the outboard links lies on the failed joint's axis (or
    /// they are massless).
    CentreOfMassOnAxis,
    /// A prismatic joint without spring: the gravity force along it does not change with the
    /// joint value.
    PrismaticWithoutSpring,
    /// The margin is zero to within [`NEUTRAL_TOLERANCE`] for another reason.
    ZeroMargin,
}

impl NeutralReason {
    /// The reason in a word: `"axis_along_gravity"`, `"centre_of_mass_on_axis"`,
    /// `"prismatic_without_spring"` or `"zero_margin"`.
    pub fn as_str(self) -> &'static str {
        match self {
            NeutralReason::AxisAlongGravity => "axis_along_gravity",
            NeutralReason::CentreOfMassOnAxis => "centre_of_mass_on_axis",
            NeutralReason::PrismaticWithoutSpring => "prismatic_without_spring",
            NeutralReason::ZeroMargin => "zero_margin",
        }
    }
    /// The reason for a person: `"axis along gravity"`, ...
    pub fn describe(self) -> &'static str {
        match self {
            NeutralReason::AxisAlongGravity => "axis along gravity",
            NeutralReason::CentreOfMassOnAxis => "centre of mass on the axis",
            NeutralReason::PrismaticWithoutSpring => "prismatic joint without a spring",
            NeutralReason::ZeroMargin => "zero margin",
        }
    }
}

/// The stability of a configuration for a failed joint, with its signed margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityReport {
    /// Stable, unstable or neutral.
    pub stability: Stability,
    /// `d tau_k / d q_k`: positive for a restoring torque. Without a spring on the failed
    /// revolute joint this is eq. 24's `(s* x z) . (z x g)`, which is positive when the outboard
    /// centre of mass lies below the axis; a spring adds its stiffness.
    pub margin: f64,
    /// Why the configuration is neutral, when it is.
    pub neutral_reason: Option<NeutralReason>,
}

impl GravityWorkspace<'_> {
    /// The stability of the current configuration when joint `k` swings freely (eq. 24).
    ///
    /// The margin is `d tau_k / d q_k`. A configuration is [`Stability::Neutral`] when the axis is
    /// parallel to gravity (`|z x gravity| <= tol |gravity|`), when the outboard first moment
    /// about the axis vanishes (`|z x s*| <= tol M_k L`, with `L` the chain's reach bound or 1 m),
    /// for a prismatic joint without spring, or when `|margin| <= tol (|gravity| M_k L + k)`,
    /// with `tol` = [`NEUTRAL_TOLERANCE`]. The sign of the margin decides otherwise. Meaningful at
    /// zero-torque configurations; defined everywhere.
    pub fn stability(&self, k: JointIndex) -> Result<StabilityReport, ModelError> {
        Ok(self.stability_at(self.chain().check_joint(k)?.get()))
    }

    /// [`GravityWorkspace::stability`] at a position already checked.
    pub(crate) fn stability_at(&self, i: usize) -> StabilityReport {
        let tol = NEUTRAL_TOLERANCE;
        let gravity = self.gravity().norm();
        let stiffness = self.stiffness_at(i);
        let mass = self.composite(i);
        let axis = &self.kinematics().axes()[i];
        let len = self.length_scale();
        let structural = if self.kinds()[i] == JointKind::Prismatic {
            Some(NeutralReason::PrismaticWithoutSpring)
        } else if self.e(i).norm() <= tol * gravity || gravity == 0.0 {
            Some(NeutralReason::AxisAlongGravity)
        } else if axis.cross(self.moment(i)).norm() <= tol * mass * len {
            Some(NeutralReason::CentreOfMassOnAxis)
        } else {
            None
        };
        let gravity_part = if structural.is_some() {
            0.0
        } else {
            self.dg(i, i)
        };
        let margin = gravity_part + stiffness;
        let scale = gravity * mass * len + stiffness;
        let (stability, neutral_reason) = if margin.abs() <= tol * scale || margin == 0.0 {
            (
                Stability::Neutral,
                Some(structural.unwrap_or(NeutralReason::ZeroMargin)),
            )
        } else if margin > 0.0 {
            (Stability::Stable, None)
        } else {
            (Stability::Unstable, None)
        };
        StabilityReport {
            stability,
            margin,
            neutral_reason,
        }
    }
}
