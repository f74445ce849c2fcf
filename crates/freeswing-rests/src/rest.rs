//! One rest of the failed arm at a point, whichever method found it: the record every solver
//! here returns (the polynomial method, homotopy, the interval search and the numeric solver).

use freeswing_gravity::Stability;
use freeswing_model::{Level, RestKind};

/// One rest configuration at a point.
#[derive(Clone, Debug, PartialEq)]
pub struct Rest {
    /// Joint values: periodic ones wrapped to `[-pi, pi)`, or within their limits where limits
    /// are in force (exactly the stop for the failed joint on a stop).
    pub q: Vec<f64>,
    /// How the failed joint rests: free, or on one of its stops.
    pub rest: RestKind,
    /// For a free rest, the torque level it sits at; `None` for a stop rest.
    pub level: Option<Level>,
    /// The torque `tau_K` an actuator would have to supply there (the level's torque for a free
    /// rest, the torque pressing the joint into its stop for a stop rest).
    pub torque: f64,
    /// Stability for the failed joint (eq. 24 / eq. 5; a stop rest is stable).
    pub stability: Stability,
    /// `d tau_K / d q_K`.
    pub margin: f64,
    /// Tip error of the solution (m; the polynomial method's eq. 4 residual).
    pub residual: f64,
    /// Whether every joint value lies within the chain's limits, whether or not the failure
    /// respects them (always, when it does).
    pub within_limits: bool,
    /// 1, or 2 on a fold (where two solutions meet), so that counts stay even.
    pub multiplicity: usize,
    /// The dimension of the set of rests of this kind reaching the point, near this one: the
    /// joints free to move (all, or all but the failed joint on a stop) minus the rank of the
    /// equations' Jacobian (`[J; grad tau_K]`, or `J` without the failed joint's column on a
    /// stop), rows scaled to one unit. 0 for an isolated rest; more for a redundant arm, or a
    /// chain whose task Jacobian is deficient everywhere (a tip on a joint axis).
    pub family_dimension: usize,
    /// The polynomial method's absolute link angles in the gravity-aligned frame (eq. 2).
    pub psi: Option<[f64; 3]>,
}
