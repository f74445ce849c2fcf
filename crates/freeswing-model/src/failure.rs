//! The failure being analysed: which joint lost its actuator, how much torque it can still hold,
//! whether the chain's joint limits and the failed joint's hard stops count, and the task space
//! its post-failure workspace lives in.
//!
//! ## The rest model with limits (design notes, "Joint limits and hard stops")
//!
//! For a failed joint `K` with limits `[lo, hi]` and the torque `tau_K = g_K + spring` an
//! actuator would have to supply (`g_K = dU/dq_K`), a configuration whose other joints are within
//! their limits (bounds included) rests
//! - **free** when `lo < q_K < hi` and `|tau_K| <= T` (`tau_K = 0` for a free-swinging joint,
//!   `T = 0`); stable when `d tau_K / d q_K > 0` (eq. 24);
//! - **on the lower stop** when `q_K = lo` and `tau_K > T`: gravity's torque `-tau_K` pushes the
//!   joint into the stop, which holds it; always stable;
//! - **on the upper stop** when `q_K = hi` and `tau_K < -T`; always stable.
//!
//! A revolute joint's angle is physical modulo 2 pi: it satisfies `[lo, hi]` when some
//! `q + 2 pi n` lies within them, and that value is the one reported
//! ([`Limits::representative`]); limits spanning a full turn or more therefore limit nothing, and
//! such a joint has no stops. A failed joint without limits has no stops (the paper's model);
//! [`LimitPolicy::Ignore`] gives the paper's model for any chain (no limits, no stops). A failed
//! joint whose limits coincide is locked and cannot swing: [`Failure::new`] refuses it.
//!
//! Every analysis layer (gravity workspaces, the planar polynomial method, the numeric solver,
//! continuation, the tracer, the classifier, maps) takes one [`Failure`], validated once when it
//! is built, so that nothing downstream re-checks the joint or receives a task space that
//! contradicts the chain.

use crate::error::ModelError;
use crate::{Chain, FailureMode, JacobianRows, JointIndex, Limits};
use std::fmt;

/// The largest share of the failed joint's torque scale that turning a joint may change for the
/// joint to count as negligible ([`Failure::is_negligible`]).
pub const NEGLIGIBLE_SHARE: f64 = 2e-3;
/// Whether a failure's analysis uses the chain's joint limits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LimitPolicy {
    /// Actuated joints stay within their limits and the failed joint rests on its stops where
    /// gravity pushes it into them (the model of this module's documentation). The default.
    #[default]
    Respect,
    /// The paper's model: no limits and no stops, whatever the chain says.
    Ignore,
}

/// How a rest configuration holds the failed joint still.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RestKind {
    /// Between its limits, with gravity's torque balanced (`|tau_K| <= T`).
    Free,
    /// On its lower limit, pushed into the stop (`tau_K > T`).
    LowerStop,
    /// On its upper limit, pushed into the stop (`tau_K < -T`).
    UpperStop,
    /// Locked at its value ([`FailureMode::LockedAt`], docs/failure-modes.md): held there
    /// whatever the torque, as a stop that never lets go.
    Locked,
}

impl RestKind {
    /// `"free"`, `"lower_stop"`, `"upper_stop"` or `"locked"` (the JSON spelling).
    pub fn as_str(self) -> &'static str {
        match self {
            RestKind::Free => "free",
            RestKind::LowerStop => "lower_stop",
            RestKind::UpperStop => "upper_stop",
            RestKind::Locked => "locked",
        }
    }
    /// Whether the joint is held at a value: on a stop, or locked.
    #[inline]
    pub fn is_stop(self) -> bool {
        self != RestKind::Free
    }
}

impl fmt::Display for RestKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RestKind::Free => "free",
            RestKind::LowerStop => "lower stop",
            RestKind::UpperStop => "upper stop",
            RestKind::Locked => "locked",
        })
    }
}

/// The torque level a rest configuration of the failed joint sits at: the equation
/// `tau_K = level` (docs/conventions.md; the paper's Section 4.A.2 for partial failures).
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
/// hold (`|tau_K| <= T`; 0 for the free-swinging case), whether joint limits and stops count
/// ([`LimitPolicy`]; respected unless asked otherwise) and the task rows of the chain's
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
/// // The paper's arms have no limits: no stops, only free rests.
/// assert_eq!(failure.rests(), &[freeswing_model::RestKind::Free]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Failure<'c> {
    chain: &'c Chain,
    joint: JointIndex,
    torque_bound: f64,
    policy: LimitPolicy,
    mode: FailureMode,
}

impl<'c> Failure<'c> {
    /// A free-swinging failure of joint `joint` of `chain`, with the chain's limits respected;
    /// refused when the joint is not one of the chain's, or when its limits coincide (a locked
    /// joint cannot swing: analyse the arm without it, or ignore limits with
    /// [`Failure::with_limit_policy`]).
    pub fn new(chain: &'c Chain, joint: JointIndex) -> Result<Self, ModelError> {
        Self::with_policy(chain, joint, LimitPolicy::Respect)
    }

    /// A free-swinging failure of joint `joint` of `chain` with limits respected or ignored
    /// (respecting them refuses a failed joint whose limits coincide).
    pub fn with_policy(
        chain: &'c Chain,
        joint: JointIndex,
        policy: LimitPolicy,
    ) -> Result<Self, ModelError> {
        Self {
            chain,
            joint: chain.check_joint(joint)?,
            torque_bound: 0.0,
            policy,
            mode: FailureMode::Free,
        }
        .checked()
    }

    fn checked(self) -> Result<Self, ModelError> {
        self.check_mode()?;
        if self.policy == LimitPolicy::Respect
            && let Some(l) = self.chain.joints()[self.joint.get()].limits()
            && l.is_locked()
        {
            return Err(ModelError::LockedJoint {
                joint: self.joint,
                value: l.lower,
            });
        }
        Ok(self)
    }

    /// The same failure with joint limits and stops respected or ignored. Respecting them
    /// refuses a failed joint whose limits coincide.
    pub fn with_limit_policy(self, policy: LimitPolicy) -> Result<Self, ModelError> {
        Self { policy, ..self }.checked()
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
        let f = Self {
            torque_bound: bound,
            ..self
        };
        f.check_mode()?;
        Ok(f)
    }

    /// The same failure in another mode (docs/failure-modes.md): free-swinging (the default),
    /// locked at a value, locked at a value nobody chooses, or braked. Refused: a lock value that
    /// is not finite or (with limits respected) outside the joint's limits (a revolute angle is
    /// taken modulo a turn), a sweep of fewer than 2 or more than [`crate::MAX_LOCK_VALUES`]
    /// values, a locking mode of the chain's only joint, and a locking mode with a torque bound.
    ///
    /// ```
    /// use freeswing_model::{Failure, FailureMode, embedded};
    /// let arm = embedded::load("paper-planar-limited")?;
    /// let failure = Failure::from_number(&arm, 3)?.with_mode(FailureMode::LockedAt(0.5))?;
    /// assert_eq!(failure.mode(), FailureMode::LockedAt(0.5));
    /// assert!(failure.with_mode(FailureMode::LockedAt(3.0)).is_err()); // beyond +-pi/2
    /// assert!(failure.with_torque_bound(1.0).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_mode(self, mode: FailureMode) -> Result<Self, ModelError> {
        let f = Self { mode, ..self };
        f.check_mode()?;
        Ok(f)
    }

    fn check_mode(&self) -> Result<(), ModelError> {
        if self.mode.is_free() {
            return Ok(());
        }
        if self.is_partial() {
            return Err(ModelError::ModeWithTorqueBound {
                mode: self.mode.to_string(),
            });
        }
        if self.chain.dof() == 1 {
            return Err(ModelError::LockLeavesNoJoint { joint: self.joint });
        }
        if let Some(count) = self.mode.lock_values()
            && !(2..=crate::MAX_LOCK_VALUES).contains(&count)
        {
            return Err(ModelError::LockValues { count });
        }
        if let FailureMode::LockedAt(value) = self.mode {
            if !value.is_finite() || value.abs() > crate::MAX_MAGNITUDE {
                return Err(ModelError::NonFiniteJointValue {
                    joint: self.joint,
                    value,
                });
            }
            let joint = &self.chain.joints()[self.joint.get()];
            if let Some(l) = self.limits(self.joint)
                && l.representative(value, joint.is_periodic(), false)
                    .is_none()
            {
                return Err(ModelError::LockOutsideLimits {
                    joint: self.joint,
                    value,
                    lower: l.lower,
                    upper: l.upper,
                });
            }
        }
        Ok(())
    }

    /// How the joint fails ([`Failure::with_mode`]).
    #[inline]
    pub fn mode(&self) -> FailureMode {
        self.mode
    }

    /// `Ok` for a free-swinging failure; for another mode the error that `method` does not
    /// compute it ([`ModelError::ModeNotAvailable`]), for the methods that answer only the
    /// free-swinging failure.
    pub fn require_free(&self, method: &'static str) -> Result<(), ModelError> {
        if self.mode.is_free() {
            Ok(())
        } else {
            Err(ModelError::ModeNotAvailable {
                mode: self.mode.to_string(),
                method,
            })
        }
    }

    /// `Ok` for the modes whose configurations at a point are one set (free swinging, and locked
    /// at a value: there the failed joint is held as on a stop, [`RestKind::Locked`]); for a
    /// sweep of lock values (`locked` at any value, `braked`) the error that `method` does not
    /// compute it. The rest solvers, the tracer and the classifier take these two.
    pub fn require_pointwise(&self, method: &'static str) -> Result<(), ModelError> {
        match self.mode {
            FailureMode::Free | FailureMode::LockedAt(_) => Ok(()),
            _ => Err(ModelError::ModeNotAvailable {
                mode: self.mode.to_string(),
                method,
            }),
        }
    }

    /// The same failure swinging freely (its mode set back to [`FailureMode::Free`]).
    pub fn free(&self) -> Failure<'c> {
        Self {
            mode: FailureMode::Free,
            ..*self
        }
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

    /// How redundant the arm is after the failure: the dimension of the set of free rests
    /// reaching a generic point, the joints that move something ([`Chain::is_inert`]) less the
    /// task rows less the torque equation (0 for the paper's arms, 1 for a UR arm with its
    /// tool on the last axis, 3 for a 7-joint arm). Where it is positive, rests come in families
    /// and the answer at a point is whether it is reachable, not a count.
    pub fn redundancy(&self) -> usize {
        let effective = self
            .chain
            .joint_indices()
            .filter(|&j| !self.chain.is_inert(j))
            .count();
        effective.saturating_sub(self.task().count() + 1)
    }
    /// Whether gravity puts no torque on the failed joint in any configuration: a revolute joint
    /// without a spring whose outboard masses all lie on its axis (`Chain::lever_moment` zero to
    /// rounding, as the wrist 2 of the UR URDFs, whose wrist masses sit on its axis). Then every
    /// configuration is a neutral rest: nothing is stable, nothing bounds the
    /// post-failure workspace but the healthy arm's own reach, and there is nothing to trace.
    pub fn bears_no_torque(&self) -> bool {
        let joint = &self.chain.joints()[self.joint.get()];
        let unsprung = joint.spring().is_none_or(|s| s.stiffness == 0.0);
        let scale = self.chain.total_mass() * self.chain.length_scale();
        let balanced = self.chain.lever_moment(self.joint) <= 1e-12 * scale;
        joint.kind() == crate::JointKind::Revolute && unsprung && balanced
    }

    /// Whether joint `j` hardly matters to this failure: a joint after the failed one, without
    /// limits in force (a joint that can rest at a limit has its largest effect there: holding
    /// the Panda's joint 7 at 0 moved a corner of its joint-2 failure's slice by 6.9 mm), not
    /// inert, that keeps the tip in place ([`Chain::keeps_tip`]) and swings so little mass off
    /// its axis that turning it changes `tau_K` by at most [`NEGLIGIBLE_SHARE`] of `tau_K`'s
    /// scale: `2 swung_moment(j) <= NEGLIGIBLE_SHARE lever_moment(K)` ([`Chain::swung_moment`],
    /// [`Chain::lever_moment`]). A Kinova Jaco's last joint, whose tip lies on its axis and
    /// whose two fingers nearly balance, changes `tau_5` by 0.1 % of its scale. Every answer
    /// keeps such a joint free (its rests still form a family through it); the tracer holds it
    /// at 0, which moves the traced boundaries by about that share of the arm's size, because
    /// the curves through it are so ill-conditioned that they are otherwise lost.
    pub fn is_negligible(&self, j: JointIndex) -> bool {
        let k = self.joint;
        j.get() > k.get()
            && j.get() < self.chain.dof()
            && self.limits(j).is_none()
            && !self.chain.is_inert(j)
            && self.chain.keeps_tip(j)
            && 2.0 * self.chain.swung_moment(j) <= NEGLIGIBLE_SHARE * self.chain.lever_moment(k)
    }

    /// The joints of [`Failure::is_negligible`], base first.
    pub fn negligible_joints(&self) -> Vec<JointIndex> {
        self.chain
            .joint_indices()
            .filter(|&j| self.is_negligible(j))
            .collect()
    }

    /// The levels whose rests bound the post-failure workspace: `[Free]` for a free-swinging
    /// joint, `[Upper, Lower]` for a partial failure.
    #[inline]
    pub fn levels(&self) -> &'static [Level] {
        if let FailureMode::LockedAt(_) = self.mode {
            // A locked joint has no torque equation: no free rests.
            &[]
        } else if self.is_partial() {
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

    /// Whether limits and stops count.
    #[inline]
    pub fn limit_policy(&self) -> LimitPolicy {
        self.policy
    }

    /// The limits in force on joint `j`: the chain's, unless they are ignored; `None` for a joint
    /// without limits or not of the chain, and for a revolute joint (without a spring) whose
    /// limits span a full turn or more: every angle lies within them, and an angle known modulo
    /// 2 pi has no winding to put it on a stop (UR arms' `[-2 pi, 2 pi]`).
    #[inline]
    pub fn limits(&self, j: JointIndex) -> Option<&'c Limits> {
        match self.policy {
            LimitPolicy::Respect => {
                let joint = self.chain.joints().get(j.get())?;
                let l = joint.limits()?;
                let full_turn =
                    joint.is_periodic() && l.upper - l.lower >= 2.0 * std::f64::consts::PI;
                (!full_turn).then_some(l)
            }
            LimitPolicy::Ignore => None,
        }
    }

    /// Whether some joint has limits in force.
    pub fn has_limits(&self) -> bool {
        (0..self.chain.dof()).any(|j| self.limits(JointIndex::new(j)).is_some())
    }

    /// The failed joint's stops (its limits, when in force).
    #[inline]
    pub fn stops(&self) -> Option<&'c Limits> {
        self.limits(self.joint)
    }

    /// The ways the failed joint can rest: `[Free]` without stops, `[Free, LowerStop, UpperStop]`
    /// with them, `[Locked]` for a joint locked at a value (held there whatever the torque; its
    /// stops do not matter).
    #[inline]
    pub fn rests(&self) -> &'static [RestKind] {
        if let FailureMode::LockedAt(_) = self.mode {
            &[RestKind::Locked]
        } else if self.stops().is_some() {
            &[RestKind::Free, RestKind::LowerStop, RestKind::UpperStop]
        } else {
            &[RestKind::Free]
        }
    }

    /// The value the failed joint is held at for a rest of kind `rest`: a stop's, `lo` or `hi`,
    /// or the lock value for [`RestKind::Locked`]; `None` for [`RestKind::Free`], without stops,
    /// or for a kind of rest the failure does not have ([`Failure::rests`]).
    #[inline]
    pub fn stop_value(&self, rest: RestKind) -> Option<f64> {
        match (self.mode, rest) {
            (FailureMode::LockedAt(a), RestKind::Locked) => Some(a),
            (FailureMode::LockedAt(_), _) | (_, RestKind::Locked) => None,
            (_, RestKind::Free) => None,
            (_, RestKind::LowerStop) => Some(self.stops()?.lower),
            (_, RestKind::UpperStop) => Some(self.stops()?.upper),
        }
    }

    /// The stop the failed joint is on in configuration `q` (its value on a stop to within
    /// [`crate::LIMIT_SLACK`], a revolute angle modulo 2 pi), or `None`: between its stops,
    /// without stops, or a `q` that is not of this chain.
    pub fn stop_at(&self, q: &[f64]) -> Option<RestKind> {
        let v = *q.get(self.joint.get())?;
        if q.len() != self.chain.dof() {
            return None;
        }
        let periodic = self.chain.joints()[self.joint.get()].is_periodic();
        [RestKind::LowerStop, RestKind::UpperStop, RestKind::Locked]
            .into_iter()
            .find(|&r| {
                self.stop_value(r).is_some_and(|stop| {
                    Limits {
                        lower: stop,
                        upper: stop,
                    }
                    .representative(v, periodic, false)
                    .is_some()
                })
            })
    }

    /// Whether the failed joint's torque `tau_K` keeps a rest of kind `rest`: `|tau_K| <= T` for a
    /// free rest (at the level the solver used, up to its rounding), `tau_K > T` against the lower
    /// stop, `tau_K < -T` against the upper one.
    #[inline]
    pub fn torque_holds(&self, rest: RestKind, tau: f64) -> bool {
        match rest {
            RestKind::Free => tau.abs() <= self.torque_bound * (1.0 + 1e-12),
            RestKind::LowerStop => tau > self.torque_bound,
            RestKind::UpperStop => tau < -self.torque_bound,
            // A lock holds the joint whatever the torque.
            RestKind::Locked => matches!(self.mode, FailureMode::LockedAt(_)),
        }
    }

    /// Moves the configuration `q` onto the values this failure reports and says whether it is
    /// one of its configurations for a rest of kind `rest`: every actuated joint within its
    /// limits in force (bounds included; revolute angles as the representative of
    /// [`Limits::representative`], joints without limits in force wrapped as
    /// [`Chain::wrap_configuration`] does), the failed joint strictly between its stops for a
    /// free rest, or set exactly onto the stop for a stop rest (its value must be within rounding
    /// of it). The torque condition is not checked here ([`Failure::torque_holds`]). `false`
    /// (with `q` partly moved) for a `q` of another length, not finite, or outside the limits.
    pub fn place(&self, q: &mut [f64], rest: RestKind) -> bool {
        let joints = self.chain.joints();
        if q.len() != joints.len() {
            return false;
        }
        let k = self.joint.get();
        for (i, (v, joint)) in q.iter_mut().zip(joints).enumerate() {
            let periodic = joint.is_periodic();
            let limits = self.limits(JointIndex::new(i));
            if !v.is_finite() {
                return false;
            }
            let placed = if i == k && rest.is_stop() {
                // Held at a stop's value or the lock value: within rounding of it.
                let Some(held) = self.stop_value(rest) else {
                    return false;
                };
                let on = Limits {
                    lower: held,
                    upper: held,
                };
                match on.representative(*v, periodic, false) {
                    Some(_) => held,
                    None => return false,
                }
            } else if i == k && !self.mode.is_free() {
                // A locked joint has no free rest.
                return false;
            } else {
                match limits {
                    None if periodic => crate::wrap_angle(*v),
                    None => *v,
                    // The failed joint of a free rest strictly between its stops.
                    Some(l) => match l.representative(*v, periodic, i == k) {
                        Some(r) => r,
                        None => return false,
                    },
                }
            };
            *v = placed;
        }
        true
    }
}

impl fmt::Display for Failure<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} failed", self.joint)?;
        match self.mode {
            FailureMode::Free => {}
            FailureMode::LockedAt(a) => write!(f, " (locked at {a})")?,
            FailureMode::Locked { .. } => write!(f, " (locked at any value)")?,
            FailureMode::Braked { .. } => write!(f, " (braked)")?,
        }
        if self.is_partial() {
            write!(f, " (holding |tau| <= {})", self.torque_bound)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;
    use crate::{embedded, wrap_angle};
    use proptest::prelude::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn limited(lower: f64, upper: f64) -> Chain {
        let arm = embedded::load("paper-planar").unwrap();
        let l = Some(Limits { lower, upper });
        (0..3).fold(arm, |a, j| a.with_limits(JointIndex::new(j), l).unwrap())
    }

    #[test]
    fn a_locked_failed_joint_is_refused_unless_limits_are_ignored() {
        let arm = limited(0.5, 0.5);
        let err = Failure::from_number(&arm, 2).unwrap_err();
        assert!(matches!(err, ModelError::LockedJoint { value, .. } if value == 0.5));
        assert!(err.to_string().contains("locked"), "{err}");
        let ignored = Failure::new(&arm, JointIndex::new(1));
        assert!(ignored.is_err());
        let f = Failure::with_policy(&arm, JointIndex::new(1), LimitPolicy::Ignore).unwrap();
        assert_eq!(f.rests(), &[RestKind::Free]);
        assert!(f.with_limit_policy(LimitPolicy::Respect).is_err());
    }

    #[test]
    fn stops_and_torque_conditions_follow_the_model() {
        let arm = limited(-FRAC_PI_2, FRAC_PI_2);
        let f = Failure::from_number(&arm, 2).unwrap();
        assert_eq!(f.rests().len(), 3);
        assert_eq!(f.stop_value(RestKind::LowerStop), Some(-FRAC_PI_2));
        assert_eq!(f.stop_value(RestKind::UpperStop), Some(FRAC_PI_2));
        assert_eq!(f.stop_value(RestKind::Free), None);
        assert!(f.torque_holds(RestKind::LowerStop, 0.1));
        assert!(!f.torque_holds(RestKind::LowerStop, -0.1));
        assert!(f.torque_holds(RestKind::UpperStop, -0.1));
        assert!(!f.torque_holds(RestKind::UpperStop, 0.0));
        let p = f.with_torque_bound(1.0).unwrap();
        assert!(!p.torque_holds(RestKind::LowerStop, 0.5));
        assert!(p.torque_holds(RestKind::LowerStop, 1.5));
        assert!(p.torque_holds(RestKind::Free, -0.9));
        assert!(!p.torque_holds(RestKind::Free, -1.1));
        let ignored = f.with_limit_policy(LimitPolicy::Ignore).unwrap();
        assert_eq!(ignored.stops(), None);
        assert!(!ignored.has_limits());
        assert!(f.has_limits());
    }

    #[test]
    fn place_reports_representatives_and_refuses_outside_values() {
        let arm = limited(-FRAC_PI_2, FRAC_PI_2);
        let f = Failure::from_number(&arm, 2).unwrap();
        let mut q = [0.3 + 2.0 * PI, -0.2, 1.0 - 4.0 * PI];
        assert!(f.place(&mut q, RestKind::Free));
        for (a, b) in q.iter().zip([0.3, -0.2, 1.0]) {
            assert!((a - b).abs() < 1e-12, "{q:?}");
        }
        // An actuated joint outside its limits.
        assert!(!f.place(&mut [2.0, 0.0, 0.0], RestKind::Free));
        // An actuated joint on its limit is within them.
        let mut on = [FRAC_PI_2, 0.0, -FRAC_PI_2];
        assert!(f.place(&mut on, RestKind::Free));
        // The failed joint on its limit is not a free rest, but is one on that stop only.
        assert!(!f.place(&mut [0.0, FRAC_PI_2, 0.0], RestKind::Free));
        let mut s = [0.0, FRAC_PI_2 + 1e-15 - 2.0 * PI, 0.0];
        assert!(f.place(&mut s, RestKind::UpperStop));
        assert_eq!(s[1], FRAC_PI_2);
        assert!(!f.place(&mut [0.0, FRAC_PI_2, 0.0], RestKind::LowerStop));
        assert_eq!(f.stop_at(&[0.0, FRAC_PI_2, 0.0]), Some(RestKind::UpperStop));
        assert_eq!(
            f.stop_at(&[0.0, -FRAC_PI_2 + 2.0 * PI, 0.0]),
            Some(RestKind::LowerStop)
        );
        assert_eq!(f.stop_at(&[0.0, 0.3, 0.0]), None);
        assert_eq!(f.stop_at(&[0.0, FRAC_PI_2]), None);
        // Without limits in force, angles are wrapped and nothing is refused.
        let ignored = f.with_limit_policy(LimitPolicy::Ignore).unwrap();
        let mut w = [3.0 * PI / 2.0, 0.0, 0.0];
        assert!(ignored.place(&mut w, RestKind::Free));
        assert!((w[0] + FRAC_PI_2).abs() < 1e-12);
        assert!(!ignored.place(&mut w, RestKind::LowerStop));
        assert!(!f.place(&mut [0.0, 0.0], RestKind::Free));
        assert!(!f.place(&mut [f64::NAN, 0.0, 0.0], RestKind::Free));
    }

    #[test]
    fn limits_wider_than_a_turn_or_off_centre_mean_what_users_mean() {
        let l = Limits {
            lower: 0.5,
            upper: 4.0,
        };
        // -2.5 rad is 3.78 rad, inside [0.5, 4.0].
        let r = l.representative(-2.5, true, false).unwrap();
        assert!((r - (-2.5 + 2.0 * PI)).abs() < 1e-12);
        let wide = Limits {
            lower: -2.0 * PI,
            upper: 2.0 * PI,
        };
        for q in [-7.0, -3.0, 0.0, 3.0, 7.0, 100.0] {
            let r = wide.representative(q, true, true).unwrap();
            assert!((-PI..PI).contains(&r), "{q} -> {r}");
        }
        // A prismatic (non-periodic) value is taken as it is.
        let metres = Limits {
            lower: 0.0,
            upper: 0.3,
        };
        assert_eq!(metres.representative(0.1, false, false), Some(0.1));
        assert_eq!(metres.representative(0.1 + 2.0 * PI, false, false), None);
        assert_eq!(metres.representative(-1e-16, false, false), Some(0.0));
        assert_eq!(metres.representative(f64::INFINITY, false, false), None);
    }

    proptest! {
        #[test]
        fn a_representative_is_the_same_angle_within_the_limits(
            lower in -7.0f64..7.0, width in 0.0f64..8.0, q in -20.0f64..20.0, strict: bool,
        ) {
            let l = Limits { lower, upper: lower + width };
            let found = l.representative(q, true, strict);
            // Brute force over windings.
            let any = (-6..=6).map(|n| q + 2.0 * PI * n as f64).any(|v| {
                if strict { lower + 1e-9 < v && v < lower + width - 1e-9 }
                else { lower - 1e-9 <= v && v <= lower + width + 1e-9 }
            });
            let sure = (-6..=6).map(|n| q + 2.0 * PI * n as f64).any(|v| {
                if strict { lower + 1e-6 < v && v < lower + width - 1e-6 }
                else { lower <= v && v <= lower + width }
            });
            if let Some(r) = found {
                prop_assert!(l.lower <= r && r <= l.upper);
                prop_assert!(wrap_angle(r - q).abs() < 1e-9);
                prop_assert!(any);
                prop_assert_eq!(l.representative(q + 2.0 * PI, true, strict).map(|v| (v * 1e6).round()), Some((r * 1e6).round()));
            } else {
                prop_assert!(!sure);
            }
        }
    }
}
