//! The homotopy method of one failure: every isolated rest reaching a point, certified, for the
//! arms whose rest equations are square polynomials (as many effective joints as task rows plus
//! one, no spring on the failed joint): [`freeswing_polyroot::homotopy`] on
//! [`ZeroTorqueSystem`]s, one generic solution set per kind of rest, solved once.

use crate::error::RegionsError;
use freeswing_gravity::FailureWorkspace;
use freeswing_model::{Failure, Level, RestKind};
use freeswing_polyroot::homotopy::{GenericSolutions, HomotopyError, TrackOptions, solve_at};
use freeswing_polyroot::{ZeroTorqueError, ZeroTorqueSystem};
use freeswing_trace::{NumericSolution, check_point, record_rest};

/// Why the homotopy method does not apply to a failure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Unavailable {
    /// The rest equations have no polynomial system here.
    #[error(transparent)]
    System(#[from] ZeroTorqueError),
    /// The generic solve was refused.
    #[error(transparent)]
    Solver(#[from] HomotopyError),
    /// The generic solve did not give evidence that its solution set is complete (a start path
    /// failed or ended singular, or the monodromy loops found more).
    #[error(
        "the generic solve of the {rest} rests was not complete ({failed} of {paths} start paths failed or ended singular)"
    )]
    Incomplete {
        /// `"free"` or the stop.
        rest: &'static str,
        /// Failed start paths.
        failed: usize,
        /// Start paths.
        paths: usize,
    },
}

/// One kind of rest: its system and generic solutions.
#[derive(Clone, Debug)]
struct Kind {
    rest: RestKind,
    system: ZeroTorqueSystem,
    generic: GenericSolutions,
}

/// The homotopy method of one failure, its generic solution sets solved (once; a few seconds
/// for a four-joint spatial arm).
#[derive(Clone, Debug)]
pub struct HomotopyFailure<'c> {
    failure: Failure<'c>,
    kinds: Vec<Kind>,
    options: TrackOptions,
}

/// The rests at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct HomotopySolve {
    /// The rests within the limits in force (certified isolated solutions, so
    /// `family_dimension` is 0).
    pub rests: Vec<NumericSolution>,
    /// Every path of every kind of rest ended, and every real solution is certified.
    pub complete: bool,
    /// Paths tracked (all kinds and levels).
    pub paths: usize,
    /// Paths that failed or ended at an uncertified solution that may be real.
    pub uncertain: usize,
    /// Certified real solutions dropped: outside the limits in force, or on a stop that
    /// gravity pulls away from.
    pub dropped: usize,
}

impl<'c> HomotopyFailure<'c> {
    /// Builds the systems of `failure`'s rests (free, and on each stop in force) and solves
    /// their generic instances (random parameters from `seed`); refused where the method does
    /// not apply or a generic set is not shown complete.
    pub fn new(failure: &Failure<'c>, seed: u64) -> Result<Self, Unavailable> {
        let options = TrackOptions::default();
        let mut kinds = Vec::new();
        for &rest in failure.rests() {
            let system = match failure.stop_value(rest) {
                Some(stop) if rest.is_stop() => ZeroTorqueSystem::held(failure, stop)?,
                _ => ZeroTorqueSystem::free(failure)?,
            };
            let generic = GenericSolutions::new(&system, seed, &options)?;
            if !generic.is_complete() {
                return Err(Unavailable::Incomplete {
                    rest: rest.as_str(),
                    failed: generic.failed(),
                    paths: generic.start_paths(),
                });
            }
            kinds.push(Kind {
                rest,
                system,
                generic,
            });
        }
        Ok(HomotopyFailure {
            failure: *failure,
            kinds,
            options,
        })
    }

    /// The failure.
    pub fn failure(&self) -> &Failure<'c> {
        &self.failure
    }

    /// Paths per point: the generic solutions of every kind of rest, per torque level for free
    /// rests.
    pub fn paths(&self) -> usize {
        self.kinds
            .iter()
            .map(|k| {
                let levels = if k.rest.is_stop() {
                    1
                } else {
                    self.failure.levels().len()
                };
                k.generic.count() * levels
            })
            .sum()
    }

    /// Every rest reaching `point` (task coordinates).
    pub fn solve(&self, point: &[f64]) -> Result<HomotopySolve, RegionsError> {
        check_point(&self.failure, point)?;
        let mut ws = FailureWorkspace::new(&self.failure);
        let mut out = HomotopySolve {
            rests: Vec::new(),
            complete: true,
            paths: 0,
            uncertain: 0,
            dropped: 0,
        };
        for kind in &self.kinds {
            let levels: Vec<Option<Level>> = if kind.rest.is_stop() {
                vec![None]
            } else {
                self.failure.levels().iter().map(|l| Some(*l)).collect()
            };
            for level in levels {
                let torque = level.map_or(0.0, |l| self.failure.torque_at(l));
                let a = kind.system.parameters(point, torque);
                let s = solve_at(&kind.system, &kind.generic, &a, &self.options)?;
                out.paths += s.endpoints.len();
                out.uncertain += s.uncertain().count();
                out.complete &= s.complete;
                for c in s.real() {
                    let q = kind.system.configuration(&c.real_parts());
                    match record_rest(&mut ws, point, q, kind.rest, level)? {
                        Some(r) => out.rests.push(r),
                        None => out.dropped += 1,
                    }
                }
            }
        }
        out.rests.sort_by(|a, b| {
            (a.rest, a.level)
                .cmp(&(b.rest, b.level))
                .then(a.q.partial_cmp(&b.q).unwrap_or(std::cmp::Ordering::Equal))
        });
        Ok(out)
    }
}
