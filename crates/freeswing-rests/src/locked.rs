//! The configurations reaching a point with the failed joint locked at a value
//! (docs/failure-modes.md, `locked=A`): the inverse kinematics of the healthy arm of one joint
//! fewer, complete and certified where its equations are square polynomials.

use crate::certified::{Shortfall, Unavailable};
use crate::error::RestsError;
use crate::solver::Method;
use crate::zero_torque::ZeroTorqueSystem;
use freeswing_model::{Failure, FailureMode, JointIndex, JointKind, ModelError};
use freeswing_polyroot::homotopy::{GenericSolutions, TrackOptions, solve_at};
use freeswing_polyroot::interval_search::{SearchOptions, SearchOutcome, search_real};

/// The solver of one locked failure at any number of points: the tip rows of the arm with the
/// failed joint held at its lock value, in the zero-torque system's polynomial form
/// ([`ZeroTorqueSystem::held`], the system of a rest on a stop), solved by homotopy
/// continuation from one generic solve, and where homotopy is not complete at a point by the
/// interval search (every joint revolute). It applies where the held system is square: as many
/// joints as task rows plus one (a planar three-joint arm, a spatial four-joint one), so that
/// the locked arm's configurations at a point are isolated.
///
/// ```
/// use freeswing_model::{Failure, FailureMode, embedded};
/// use freeswing_rests::LockedSolver;
/// let arm = embedded::load("paper-planar")?;
/// // Joint 3 locked straight: a two-link arm of links 1 and 2, two elbows at a point inside
/// // its annulus, none outside.
/// let failure = Failure::from_number(&arm, 3)?.with_mode(FailureMode::LockedAt(0.0))?;
/// let solver = LockedSolver::new(&failure, 1)?;
/// let inside = solver.solve(&[2.0, 0.5])?;
/// assert!(inside.complete);
/// assert_eq!(inside.configurations.len(), 2);
/// assert!(solver.solve(&[0.5, 0.0])?.configurations.is_empty());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct LockedSolver<'c> {
    failure: Failure<'c>,
    value: f64,
    system: ZeroTorqueSystem,
    generic: GenericSolutions,
    options: TrackOptions,
    /// The interval search's budget, where every joint is revolute.
    search: Option<SearchOptions>,
}

/// The configurations reaching one point with the joint locked ([`LockedSolver::solve`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LockedSolutions {
    /// Each configuration of the whole arm (the locked joint at its value), the other joints
    /// within the limits in force, in increasing order.
    pub configurations: Vec<Vec<f64>>,
    /// Whether every configuration is known to be found: every path ended and every real
    /// solution was certified (homotopy), or the interval search decided.
    pub complete: bool,
    /// [`Method::Homotopy`] or, where homotopy was not complete, [`Method::Intervals`].
    pub method: Method,
    /// Paths tracked (homotopy) or boxes examined (interval search).
    pub work: usize,
    /// Certified real solutions outside the limits in force.
    pub dropped: usize,
}

impl<'c> LockedSolver<'c> {
    /// The solver of `failure`, which must be locked at a value ([`FailureMode::LockedAt`]),
    /// its generic solve made with `seed`. Refused: another mode
    /// ([`ModelError::ModeNotAvailable`]), and where the method does not apply (not square, a
    /// generic solve not shown complete: [`Unavailable`] inside [`RestsError::Locked`]).
    pub fn new(failure: &Failure<'c>, seed: u64) -> Result<Self, RestsError> {
        let FailureMode::LockedAt(value) = failure.mode() else {
            return Err(ModelError::ModeNotAvailable {
                mode: failure.mode().to_string(),
                method: "the locked solver (LockedSolver; it takes locked=A)",
            }
            .into());
        };
        let system = ZeroTorqueSystem::held(failure, value)
            .map_err(|e| RestsError::Locked(Unavailable::System(e)))?;
        let options = TrackOptions::default();
        let generic = GenericSolutions::new(&system, seed, &options)
            .map_err(|e| RestsError::Locked(Unavailable::Solver(e)))?;
        if let Some(why) = Shortfall::of(&generic) {
            return Err(RestsError::Locked(Unavailable::Incomplete {
                rest: "locked",
                why,
            }));
        }
        let revolute = failure
            .chain()
            .canonical()
            .kinds()
            .iter()
            .all(|k| *k == JointKind::Revolute);
        Ok(LockedSolver {
            failure: *failure,
            value,
            system,
            generic,
            options,
            search: revolute.then(SearchOptions::default),
        })
    }

    /// The failure.
    pub fn failure(&self) -> &Failure<'c> {
        &self.failure
    }

    /// Every configuration with the tip at `point` (task coordinates) and the failed joint at
    /// its lock value.
    pub fn solve(&self, point: &[f64]) -> Result<LockedSolutions, RestsError> {
        crate::numeric::check_point(&self.failure.free(), point)?;
        let a = self.system.parameters(point, 0.0);
        let s = solve_at(&self.system, &self.generic, &a, &self.options)?;
        let (real, complete, method, work): (Vec<Vec<f64>>, bool, Method, usize) = if s.complete {
            (
                s.real().map(|c| c.real_parts()).collect(),
                true,
                Method::Homotopy,
                s.endpoints.len(),
            )
        } else {
            match &self.search {
                Some(opts) => {
                    let search = search_real(&self.system, &a, opts)?;
                    match search.outcome {
                        SearchOutcome::Complete(roots) => (
                            roots.into_iter().map(|r| r.x).collect(),
                            true,
                            Method::Intervals,
                            search.boxes,
                        ),
                        SearchOutcome::Undecided(_) => (
                            s.real().map(|c| c.real_parts()).collect(),
                            false,
                            Method::Homotopy,
                            s.endpoints.len(),
                        ),
                    }
                }
                None => (
                    s.real().map(|c| c.real_parts()).collect(),
                    false,
                    Method::Homotopy,
                    s.endpoints.len(),
                ),
            }
        };
        let mut out = LockedSolutions {
            configurations: Vec::new(),
            complete,
            method,
            work,
            dropped: 0,
        };
        for x in &real {
            let mut q = self.system.configuration(x);
            q[self.failure.joint().get()] = self.value;
            match self.placed(q) {
                Some(q) => out.configurations.push(q),
                None => out.dropped += 1,
            }
        }
        out.configurations
            .sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        Ok(out)
    }

    /// `q` with every joint but the locked one moved within its limits in force (a revolute
    /// angle as its representative there, one without limits wrapped), or `None` outside them.
    fn placed(&self, mut q: Vec<f64>) -> Option<Vec<f64>> {
        let k = self.failure.joint().get();
        for (i, (v, joint)) in q.iter_mut().zip(self.failure.chain().joints()).enumerate() {
            if i == k {
                continue;
            }
            let periodic = joint.is_periodic();
            *v = match self.failure.limits(JointIndex::new(i)) {
                Some(l) => l.representative(*v, periodic, false)?,
                None if periodic => freeswing_model::wrap_angle(*v),
                None => *v,
            };
        }
        Some(q)
    }
}
