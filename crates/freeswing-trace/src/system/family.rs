//! Families of curves: the kinds, the joints held, the condition that makes a family's set a
//! curve in the task, and how the failed axis tilts from gravity (the neutral set's equations).

use super::*;

/// Which kind of curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CurveKind {
    /// `aleph_k = 0`: a fold of the free rests, where solution counts change by two.
    Fold,
    /// The stability margin through zero while `tau_k` is at its level.
    Stability,
    /// Free rests with an actuated joint at one of its limits (a fold of the arm with that joint
    /// held, or the set itself): rests cross out of the limits there.
    JointLimit,
    /// The failed joint on a stop, at a fold of the reduced arm (the arm with that joint held),
    /// where `tau_K` pushes it into the stop: two stop rests meet there.
    Stop,
    /// The failed joint on a stop and an actuated joint at a limit: a stop rest crosses out of
    /// the limits there.
    StopLimit,
    /// The failed joint on a stop with `tau_K` at the edge of the band (`0` for a free-swinging
    /// joint): where a stop rest turns into a free rest.
    Release,
    /// The failed (revolute) joint's axis parallel to gravity: there `tau_K` vanishes whatever
    /// the joints after it do, so every such configuration is a (neutral) rest; for a redundant
    /// arm these rests reach a whole area of the slice, and the curve is where that area ends
    /// (a fold of the set `{z_K x g = 0}`). Stable rests lie arbitrarily close to them, so the
    /// stable reach can end there too.
    Neutral,
}

impl CurveKind {
    /// Every kind.
    pub const ALL: [CurveKind; 7] = [
        CurveKind::Fold,
        CurveKind::Stability,
        CurveKind::JointLimit,
        CurveKind::Stop,
        CurveKind::StopLimit,
        CurveKind::Release,
        CurveKind::Neutral,
    ];
    /// The kinds across which the number of rests can change: all but [`CurveKind::Stability`]
    /// (across which only the number of stable ones changes). Across a neutral curve the rests
    /// go from finitely many to a continuum (the failed axis along gravity).
    pub const COUNT_BOUNDARIES: [CurveKind; 6] = [
        CurveKind::Fold,
        CurveKind::JointLimit,
        CurveKind::Stop,
        CurveKind::StopLimit,
        CurveKind::Release,
        CurveKind::Neutral,
    ];

    /// `"fold"`, `"stability"`, `"joint_limit"`, `"stop"`, `"stop_limit"`, `"release"` or
    /// `"neutral"`.
    pub fn as_str(self) -> &'static str {
        match self {
            CurveKind::Fold => "fold",
            CurveKind::Stability => "stability",
            CurveKind::JointLimit => "joint_limit",
            CurveKind::Stop => "stop",
            CurveKind::StopLimit => "stop_limit",
            CurveKind::Release => "release",
            CurveKind::Neutral => "neutral",
        }
    }

    /// The kind called `name` ([`CurveKind::as_str`]).
    pub fn from_name(name: &str) -> Option<CurveKind> {
        CurveKind::ALL.into_iter().find(|k| k.as_str() == name)
    }
}

/// A joint held at a value during a trace: an actuated joint at a limit or the failed joint on
/// a stop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Held {
    /// Zero-based joint index.
    pub(crate) joint: usize,
    /// The value it is held at.
    pub(crate) value: f64,
}

/// What makes a family's set a curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Condition {
    /// The set itself is a curve.
    Set,
    /// `det J_A = 0` (the whole arm, square augmented Jacobian).
    Determinant,
    /// The extended system with a null vector `lambda`.
    Extended,
    /// The stability margin through zero.
    Stability,
    /// The margin through zero and the extended system on `[J; grad tau_K; grad margin]`:
    /// the stability boundary of a redundant arm.
    StabilityExtended,
}

/// One family of curves: its kind, how the failed joint rests on it, the torque equation, the
/// held joints and the condition.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Family {
    pub(crate) kind: CurveKind,
    pub(crate) rest: RestKind,
    pub(crate) level: Option<Level>,
    /// The actuated joints held at a limit (at most one for the families traced from random
    /// starts; several where an extreme of the tip finds them held together), by joint.
    pub(crate) limits: Vec<Held>,
    /// The failed joint held on its stop, if any.
    pub(crate) stop: Option<Held>,
    /// Inert actuated joints ([`freeswing_model::Chain::is_inert`]), held at a value within their
    /// limits (0 where it can be): they move nothing, so their value is a free parameter of the
    /// curve, and left free they would make the curve equations singular everywhere.
    pub(crate) inert: Vec<Held>,
    /// Neutral families: how the failed axis tilts away from gravity.
    pub(crate) tilt: Option<Tilt>,
    pub(crate) condition: Condition,
}

/// How the failed axis `z_K` can tilt away from gravity, which decides the equations of the
/// neutral set `{z_K parallel to g}`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Tilt {
    /// Two joints before `K` tilt it independently: both components of `z_K` across gravity
    /// vanish (two equations).
    Both,
    /// Joint `t` tilts it, alone or with joints whose axes stay parallel to its own (the joints
    /// before `K` other than those have axes along gravity at every configuration, as a
    /// floor-mounted arm's first joint), within the plane of `g` orthogonal to `z_t`: one
    /// equation, `g . (z_K x z_t) = 0`.
    Along(usize),
}

impl Tilt {
    /// The equations of the neutral set: two, or one.
    pub(super) fn equations(self) -> usize {
        match self {
            Tilt::Both => 2,
            Tilt::Along(_) => 1,
        }
    }
}

/// Why the tracer holds a joint that the failure leaves actuated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeldReason {
    /// It moves neither the tip nor any mass ([`freeswing_model::Chain::is_inert`]).
    Inert,
    /// It keeps the tip in place and hardly changes the failed joint's torque
    /// ([`Failure::is_negligible`]).
    Negligible,
}

impl HeldReason {
    /// `"inert"` or `"negligible"`.
    pub fn as_str(self) -> &'static str {
        match self {
            HeldReason::Inert => "inert",
            HeldReason::Negligible => "negligible",
        }
    }
}

/// Why the tracer holds joint `j` of `failure` at 0 (within its limits) on every curve, or
/// `None` when it does not (solves and regions keep every joint free).
///
/// ```
/// use freeswing_model::{Failure, JointIndex, embedded};
/// use freeswing_trace::held_reason;
/// let arm = embedded::load("paper-spatial")?;
/// let failure = Failure::from_number(&arm, 1)?;
/// assert!(arm.joint_indices().all(|j| held_reason(&failure, j).is_none()));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn held_reason(failure: &Failure<'_>, j: JointIndex) -> Option<HeldReason> {
    if failure.chain().is_inert(j) {
        Some(HeldReason::Inert)
    } else if failure.is_negligible(j) {
        Some(HeldReason::Negligible)
    } else {
        None
    }
}

impl Family {
    /// The family of `kind` with these held joints, or `None` when its set is not a curve in the
    /// task (fewer free joints than that needs).
    pub(crate) fn new(
        failure: &Failure<'_>,
        kind: CurveKind,
        level: Option<Level>,
        rest: RestKind,
        limits: Vec<Held>,
    ) -> Option<Family> {
        let n = failure.chain().dof();
        let m = failure.task().count();
        let stop = match rest {
            RestKind::Free => None,
            r => Some(Held {
                joint: failure.joint().get(),
                value: failure.stop_value(r)?,
            }),
        };
        let k = failure.joint().get();
        if limits
            .iter()
            .any(|h| held_reason(failure, JointIndex::new(h.joint)).is_some())
        {
            // Holding an inert (or negligible, held anyway) joint at a limit changes nothing:
            // no curve of its own.
            return None;
        }
        // On the neutral set nothing after the failed joint matters but the tip: there the
        // joints after it that keep the tip in place are inert too.
        let neutral = kind == CurveKind::Neutral;
        let chain = failure.chain();
        let inert: Vec<Held> = chain
            .joint_indices()
            .filter(|j| j.get() != k && !limits.iter().any(|h| h.joint == j.get()))
            .filter(|&j| {
                held_reason(failure, j).is_some() || (neutral && j.get() > k && chain.keeps_tip(j))
            })
            .map(|j| Held {
                joint: j.get(),
                value: failure.limits(j).map_or(0.0, |l| l.clamp(0.0)),
            })
            .collect();
        let held = limits.len() + usize::from(stop.is_some()) + inert.len();
        let tilt = if kind == CurveKind::Neutral {
            Some(neutral_tilt(failure, level, rest)?)
        } else {
            None
        };
        let equations = usize::from(level.is_some()) + tilt.map_or(0, Tilt::equations);
        let set_dimension = n.checked_sub(held + equations)?;
        let condition = if kind == CurveKind::Neutral {
            // Only where the neutral rests reach an area of the slice (a redundant arm); for
            // an arm that is not, they reach a curve or points, not traced.
            if set_dimension >= m {
                Condition::Extended
            } else {
                return None;
            }
        } else if kind == CurveKind::Stability {
            // The margin is one more equation; its set is a curve in the task when it has the
            // task's dimension minus one. For a redundant arm it is wider, and its fold (where
            // the stable rests end) is the curve.
            if set_dimension == m {
                Condition::Stability
            } else if set_dimension > m && level.is_some() && stop.is_none() {
                Condition::StabilityExtended
            } else {
                return None;
            }
        } else if set_dimension + 1 == m {
            Condition::Set
        } else if set_dimension >= m {
            if held == 0 && level.is_some() && n == m + 1 {
                Condition::Determinant
            } else {
                Condition::Extended
            }
        } else {
            return None;
        };
        Some(Family {
            kind,
            rest,
            level,
            limits,
            stop,
            inert,
            tilt,
            condition,
        })
    }

    /// Every held joint: the one at a limit, the failed one on its stop, the inert ones.
    pub(crate) fn held(&self) -> impl Iterator<Item = &Held> {
        self.limits
            .iter()
            .chain(self.stop.iter())
            .chain(self.inert.iter())
    }

    pub(super) fn is_held(&self, j: usize) -> bool {
        self.held().any(|h| h.joint == j)
    }

    /// Rows of `A` (task rows plus the torque row when the family has a torque equation, plus
    /// the margin row for the stability boundary of a redundant arm).
    pub(super) fn a_rows(&self, m: usize) -> usize {
        m + usize::from(self.level.is_some())
            + usize::from(self.has_margin_row())
            + self.axis_rows()
    }

    pub(super) fn has_margin_row(&self) -> bool {
        self.condition == Condition::StabilityExtended
    }

    /// The two rows of the axis across gravity (neutral families).
    pub(super) fn axis_rows(&self) -> usize {
        self.tilt.map_or(0, Tilt::equations)
    }
}

/// Two unit vectors across gravity `g` (orthogonal to it and to each other): the failed axis is
/// parallel to gravity exactly where both its components along them vanish.
pub(super) fn across_gravity(g: &freeswing_model::Vec3) -> [freeswing_model::Vec3; 2] {
    let down = g.normalize();
    let least = [
        freeswing_model::Vec3::x(),
        freeswing_model::Vec3::y(),
        freeswing_model::Vec3::z(),
    ]
    .into_iter()
    .min_by(|a, b| down.dot(a).abs().total_cmp(&down.dot(b).abs()))
    .unwrap_or_else(freeswing_model::Vec3::x);
    let e1 = down.cross(&least).normalize();
    [e1, down.cross(&e1)]
}

/// How the failed axis tilts away from gravity, when the neutral set (the failed axis along
/// gravity, every configuration of the joints after it a rest) is a family's set: a
/// free-swinging revolute joint without a spring, free rests, gravity non-zero, and a joint
/// before it that tilts its axis. Decided from the structure at three irregular
/// configurations; `None` also when tilting joints with parallel axes do not keep the axis in a
/// plane through gravity (then the set is not traced).
pub(super) fn neutral_tilt(
    failure: &Failure<'_>,
    level: Option<Level>,
    rest: RestKind,
) -> Option<Tilt> {
    let chain = failure.chain();
    let k = failure.joint().get();
    let joint = &chain.joints()[k];
    let g = chain.gravity();
    let applies = level.is_none()
        && rest == RestKind::Free
        && !failure.is_partial()
        && joint.kind() == JointKind::Revolute
        && joint.spring().is_none_or(|s| s.stiffness == 0.0)
        && g.norm() > 0.0;
    if !applies {
        return None;
    }
    let g = g.normalize();
    let tol = 1e-9;
    let n = chain.dof();
    let mut kin = freeswing_model::Kinematics::new(chain);
    let mut tilting = vec![false; k];
    let mut configurations = Vec::new();
    for pass in 0..3 {
        let q: Vec<f64> = (0..n)
            .map(|i| (0.3 + 1.7 * i as f64 * (pass + 1) as f64).sin() * 2.5)
            .collect();
        kin.update(&q).ok()?;
        for (i, t) in tilting.iter_mut().enumerate() {
            if chain.joints()[i].kind() == JointKind::Revolute
                && kin.axes()[i].cross(&g).norm() > tol
            {
                *t = true;
            }
        }
        configurations.push(q);
    }
    let tilting: Vec<usize> = (0..k).filter(|&i| tilting[i]).collect();
    let &t = tilting.first()?;
    // Tilting joints whose axes stay parallel (a UR arm's shoulder lift, elbow and wrist 1 tilt
    // its wrist 2 about one direction) tilt the axis about that direction only: one equation,
    // when the axis stays orthogonal to that direction and the direction across gravity.
    let (mut parallel, mut in_plane) = (true, true);
    for q in &configurations {
        kin.update(q).ok()?;
        let (zt, zk) = (kin.axes()[t], kin.axes()[k]);
        parallel &= tilting
            .iter()
            .all(|&i| kin.axes()[i].cross(&zt).norm() <= tol);
        in_plane &= zt.dot(&zk).abs() <= tol && zt.dot(&g).abs() <= tol;
    }
    match (parallel, in_plane) {
        (false, _) => Some(Tilt::Both),
        (true, true) => Some(Tilt::Along(t)),
        (true, false) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_tilting_joints_tilt_the_axis_about_one_direction() {
        // UR5: shoulder lift, elbow and wrist 1 (axes parallel) tilt wrist 2's axis: one
        // equation, about the first of them. The Panda's joint 4 is tilted by joints 2 and 3,
        // whose axes are not parallel: two.
        let arm = fixture("ur5/ur5_robot.urdf", "tool0");
        let failure = Failure::from_number(&arm, 5).unwrap();
        assert_eq!(
            neutral_tilt(&failure, None, RestKind::Free),
            Some(Tilt::Along(1))
        );
        let arm = fixture("franka_panda/panda.urdf", "panda_hand_tcp");
        let failure = Failure::from_number(&arm, 4).unwrap();
        assert_eq!(
            neutral_tilt(&failure, None, RestKind::Free),
            Some(Tilt::Both)
        );
    }
}
