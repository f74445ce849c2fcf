//! The failure being analysed: which joint lost its actuator, how much torque it can still hold,
//! and the task space its post-failure workspace lives in.
//!
//! Every analysis layer (gravity workspaces, the planar polynomial method, the numeric solver,
//! continuation, the tracer, the classifier, maps) takes one [`Failure`], validated once when it
//! is built, so that nothing downstream re-checks the joint or receives a task space that
//! contradicts the chain.

use crate::error::ModelError;
use crate::{Chain, JacobianRows, JointIndex};
use std::fmt;

/// The torque level a rest configuration of the failed joint sits at: the equation
/// `tau_K = level` (design.md; the paper's Section 4.A.2 for partial failures).
///
/// A full (free-swinging) failure has one level, [`Level::Free`]. A partial failure whose joint
/// still holds `|tau_K| <= T` has a band of rests; its boundary comes from the two edges
/// [`Level::Upper`] (`tau_K = +T`) and [`Level::Lower`] (`tau_K = -T`). Levels are typed so that
/// no equation can ask for a torque the failure does not have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Level {
    /// `tau_K = 0`: the joint needs no torque at all.
    Free,
    /// `tau_K = +T`: the joint holds its full bound one way.
    Upper,
    /// `tau_K = -T`: the joint holds its full bound the other way.
    Lower,
}

/// One validated failure of one chain: the failed joint `K`, the torque bound `T` it can still
/// hold (`|tau_K| <= T`; 0 for the free-swinging case) and the task rows of the chain's
/// post-failure workspace (derived from the chain: the base x-y plane for planar arms, the tip
/// position otherwise).
///
/// It borrows the chain, so every layer that takes a `Failure` evaluates exactly that chain.
///
/// ```
/// use freeswing_model::{Failure, JacobianRows, Level, embedded};
/// let arm = embedded::load("paper-planar")?;
/// let failure = Failure::new(&arm, arm.joint_number(2)?)?;
/// assert_eq!(failure.joint().number(), 2);
/// assert_eq!(failure.task(), JacobianRows::PlanarXY);
/// assert_eq!(failure.levels(), &[Level::Free]);
/// let partial = failure.with_torque_bound(1.5)?;
/// assert_eq!(partial.torque_at(Level::Lower), -1.5);
/// assert!(Failure::new(&arm, freeswing_model::JointIndex::new(3)).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Failure<'c> {
    chain: &'c Chain,
    joint: JointIndex,
    torque_bound: f64,
}

impl<'c> Failure<'c> {
    /// A free-swinging failure of joint `joint` of `chain`; refused when the joint is not one of
    /// the chain's.
    pub fn new(chain: &'c Chain, joint: JointIndex) -> Result<Self, ModelError> {
        Ok(Self {
            chain,
            joint: chain.check_joint(joint)?,
            torque_bound: 0.0,
        })
    }

    /// A free-swinging failure of the joint with one-based number `number`.
    pub fn from_number(chain: &'c Chain, number: usize) -> Result<Self, ModelError> {
        Self::new(chain, chain.joint_number(number)?)
    }

    /// The same failure as a partial one: the joint still holds `|tau_K| <= bound` (N m for a
    /// revolute joint, N for a prismatic one). `0` is the free-swinging case; a negative or
    /// non-finite bound is refused.
    pub fn with_torque_bound(self, bound: f64) -> Result<Self, ModelError> {
        if !(bound.is_finite() && bound >= 0.0) {
            return Err(ModelError::TorqueBound { value: bound });
        }
        Ok(Self {
            torque_bound: bound,
            ..self
        })
    }

    /// The chain.
    #[inline]
    pub fn chain(&self) -> &'c Chain {
        self.chain
    }
    /// The failed joint.
    #[inline]
    pub fn joint(&self) -> JointIndex {
        self.joint
    }
    /// The torque the failed joint can still hold (0 when it swings freely).
    #[inline]
    pub fn torque_bound(&self) -> f64 {
        self.torque_bound
    }
    /// Whether the joint still holds some torque.
    #[inline]
    pub fn is_partial(&self) -> bool {
        self.torque_bound > 0.0
    }
    /// The task rows of the post-failure workspace (from [`Chain::task_rows`]).
    #[inline]
    pub fn task(&self) -> JacobianRows {
        self.chain.task_rows()
    }
    /// The levels whose rests bound the post-failure workspace: `[Free]` for a free-swinging
    /// joint, `[Upper, Lower]` for a partial failure.
    #[inline]
    pub fn levels(&self) -> &'static [Level] {
        if self.is_partial() {
            &[Level::Upper, Level::Lower]
        } else {
            &[Level::Free]
        }
    }
    /// The torque `tau_K` at a level: 0, `+T` or `-T`.
    #[inline]
    pub fn torque_at(&self, level: Level) -> f64 {
        match level {
            Level::Free => 0.0,
            Level::Upper => self.torque_bound,
            Level::Lower => -self.torque_bound,
        }
    }
}

impl fmt::Display for Failure<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} failed", self.joint)?;
        if self.is_partial() {
            write!(f, " (holding |tau| <= {})", self.torque_bound)?;
        }
        Ok(())
    }
}
