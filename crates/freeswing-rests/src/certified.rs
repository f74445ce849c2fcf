//! The homotopy method of one failure: every isolated rest reaching a point, certified, for the
//! arms whose rest equations are square polynomials (as many effective joints as task rows plus
//! one, no spring on the failed joint): [`freeswing_polyroot::homotopy`] on
//! [`ZeroTorqueSystem`]s, one generic solution set per kind of rest, solved once.

use crate::error::RestsError;
use crate::numeric::{check_point, record_rest};
use crate::rest::Rest;
use crate::zero_torque::{ZeroTorqueError, ZeroTorqueSystem};
use freeswing_gravity::FailureWorkspace;
use freeswing_model::{Failure, JointKind, Level, RestKind};
use freeswing_polyroot::homotopy::{GenericSolutions, HomotopyError, TrackOptions, solve_at};
use freeswing_polyroot::interval_search::{SearchOptions, SearchOutcome, search_real};

/// Why the homotopy method does not apply to a failure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Unavailable {
    /// The rest equations have no polynomial system here.
    #[error(transparent)]
    System(#[from] ZeroTorqueError),
    /// The generic solve was refused.
    #[error(transparent)]
    Solver(#[from] HomotopyError),
    /// The generic solve did not give evidence that its solution set is complete.
    #[error("the generic solve of the {rest} rests was not complete: {why}")]
    Incomplete {
        /// `"free"` or the stop.
        rest: &'static str,
        /// What the evidence lacked.
        why: Shortfall,
    },
}

/// What a generic solve's evidence of completeness lacked ([`Unavailable::Incomplete`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Shortfall {
    /// Start paths failed or ended singular.
    FailedPaths {
        /// Failed start paths.
        failed: usize,
        /// Start paths.
        paths: usize,
    },
    /// Every start path ended, but the monodromy loops found solutions they had missed, and
    /// then did not close twice in a row within their budget.
    MonodromyFoundMore {
        /// Distinct solutions the start paths found.
        from_paths: usize,
        /// Solutions after the monodromy loops.
        found: usize,
        /// Start paths.
        paths: usize,
    },
    /// Every start path ended, none at a regular solution: for generic parameters the system
    /// has no isolated solution (its solutions form families, or there are none), and nothing
    /// shows it complete.
    NoRegularSolution {
        /// Start paths.
        paths: usize,
    },
    /// Every start path ended and the monodromy loops found nothing new, but they did not close
    /// twice in a row (paths on them failed).
    MonodromyUnchecked {
        /// Distinct solutions the start paths found.
        found: usize,
        /// Start paths.
        paths: usize,
    },
    /// The first solve was complete by itself, but within
    /// [`freeswing_polyroot::homotopy::MAX_GENERIC_SOLVES`] independent solves (other seeds) fewer
    /// than two found every solution the solves found together
    /// ([`GenericSolutions::independent_counts`]).
    SolvesDisagree {
        /// Distinct solutions the first solve found.
        first: usize,
        /// Distinct solutions all the solves found together.
        found: usize,
        /// Independent solves made (the first included).
        solves: usize,
        /// Start paths of each.
        paths: usize,
    },
}

impl std::fmt::Display for Shortfall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Shortfall::FailedPaths { failed, paths } => {
                write!(
                    f,
                    "{failed} of {paths} start paths failed or ended singular"
                )
            }
            Shortfall::MonodromyFoundMore {
                from_paths,
                found,
                paths,
            } => write!(
                f,
                "its {paths} start paths all ended, at {from_paths} distinct solutions, but monodromy loops found {found} in all, so the start paths had missed some"
            ),
            Shortfall::NoRegularSolution { paths } => write!(
                f,
                "none of its {paths} start paths ended at a regular solution (for generic points the rests are not isolated, or there are none)"
            ),
            Shortfall::SolvesDisagree {
                first,
                found,
                solves,
                paths,
            } => write!(
                f,
                "its {paths} start paths found {first} distinct solutions, {solves} independent generic solves (other seeds) {found} together, and fewer than two of them found every one"
            ),
            Shortfall::MonodromyUnchecked { found, paths } => write!(
                f,
                "its {paths} start paths all ended, at {found} distinct solutions, but the monodromy loops could not confirm the set (paths on them failed)"
            ),
        }
    }
}

impl Shortfall {
    /// What `g` lacked, when it is not complete.
    fn of(g: &GenericSolutions) -> Option<Shortfall> {
        let paths = g.start_paths();
        if g.is_complete() {
            None
        } else if g.failed() > 0 {
            Some(Shortfall::FailedPaths {
                failed: g.failed(),
                paths,
            })
        } else if g.count() == 0 {
            Some(Shortfall::NoRegularSolution { paths })
        } else if g.monodromy_agreed() && !g.independent_counts().is_empty() {
            Some(Shortfall::SolvesDisagree {
                first: g.first_count(),
                found: g.count(),
                solves: 1 + g.independent_counts().len(),
                paths,
            })
        } else if g.first_count() > g.from_start_paths() {
            Some(Shortfall::MonodromyFoundMore {
                from_paths: g.from_start_paths(),
                found: g.first_count(),
                paths,
            })
        } else {
            Some(Shortfall::MonodromyUnchecked {
                found: g.count(),
                paths,
            })
        }
    }
}

/// The polynomial systems of a failure's rests: free, and on each stop in force.
fn systems(failure: &Failure<'_>) -> Result<Vec<(RestKind, ZeroTorqueSystem)>, ZeroTorqueError> {
    failure
        .rests()
        .iter()
        .map(|&rest| {
            let system = match failure.stop_value(rest) {
                Some(stop) if rest.is_stop() => ZeroTorqueSystem::held(failure, stop)?,
                _ => ZeroTorqueSystem::free(failure)?,
            };
            Ok((rest, system))
        })
        .collect()
}

/// One system to solve at a point: a kind of rest (its index), at a torque level for a free
/// rest, with the system's parameters.
struct Job {
    kind: usize,
    level: Option<Level>,
    parameters: Vec<f64>,
}

/// What one method made of one job.
struct Answer {
    /// The certified real solutions (the system's variables).
    real: Vec<Vec<f64>>,
    /// Paths tracked (homotopy) or boxes examined (interval search).
    work: usize,
    /// Paths that failed or ended uncertified and possibly real.
    uncertain: usize,
    complete: bool,
}

/// The systems to solve at `point`: every kind of rest, at each torque level for free rests.
fn jobs(
    failure: &Failure<'_>,
    kinds: &[(RestKind, ZeroTorqueSystem)],
    point: &[f64],
) -> Result<Vec<Job>, RestsError> {
    check_point(failure, point)?;
    let mut out = Vec::new();
    for (kind, (rest, system)) in kinds.iter().enumerate() {
        let levels: Vec<Option<Level>> = if rest.is_stop() {
            vec![None]
        } else {
            failure.levels().iter().map(|l| Some(*l)).collect()
        };
        for level in levels {
            let torque = level.map_or(0.0, |l| failure.torque_at(l));
            out.push(Job {
                kind,
                level,
                parameters: system.parameters(point, torque),
            });
        }
    }
    Ok(out)
}

/// The rests of the answers to `jobs` at `point`: each certified solution placed within the
/// limits in force and classified, or dropped.
fn rests_of(
    failure: &Failure<'_>,
    kinds: &[(RestKind, ZeroTorqueSystem)],
    point: &[f64],
    jobs: &[Job],
    answers: Vec<Answer>,
) -> Result<HomotopySolve, RestsError> {
    let mut ws = FailureWorkspace::new(failure);
    let mut out = HomotopySolve {
        rests: Vec::new(),
        complete: true,
        paths: 0,
        uncertain: 0,
        dropped: 0,
    };
    for (job, k) in jobs.iter().zip(answers) {
        let (rest, system) = &kinds[job.kind];
        out.paths += k.work;
        out.uncertain += k.uncertain;
        out.complete &= k.complete;
        for x in &k.real {
            let q = system.configuration(x);
            match record_rest(&mut ws, point, q, *rest, job.level)? {
                Some(r) => out.rests.push(r),
                None => out.dropped += 1,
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

/// The homotopy method of one failure, its generic solution sets solved (once; a few seconds
/// for a four-joint spatial arm).
#[derive(Clone, Debug)]
pub struct HomotopyFailure<'c> {
    failure: Failure<'c>,
    kinds: Vec<(RestKind, ZeroTorqueSystem)>,
    generic: Vec<GenericSolutions>,
    options: TrackOptions,
}

/// The rests at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct HomotopySolve {
    /// The rests within the limits in force (certified isolated solutions, so
    /// `family_dimension` is 0).
    pub rests: Vec<Rest>,
    /// Every path of every kind of rest ended, and every real solution is certified (always,
    /// for the interval search).
    pub complete: bool,
    /// Paths tracked (all kinds and levels); for the interval search, boxes examined.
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
        let kinds = systems(failure)?;
        let mut generic = Vec::with_capacity(kinds.len());
        for (rest, system) in &kinds {
            let g = GenericSolutions::new(system, seed, &options)?;
            if let Some(why) = Shortfall::of(&g) {
                return Err(Unavailable::Incomplete {
                    rest: rest.as_str(),
                    why,
                });
            }
            generic.push(g);
        }
        Ok(HomotopyFailure {
            failure: *failure,
            kinds,
            generic,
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
            .zip(&self.generic)
            .map(|((rest, _), g)| {
                let levels = if rest.is_stop() {
                    1
                } else {
                    self.failure.levels().len()
                };
                g.count() * levels
            })
            .sum()
    }

    /// Every rest reaching `point` (task coordinates).
    pub fn solve(&self, point: &[f64]) -> Result<HomotopySolve, RestsError> {
        let jobs = jobs(&self.failure, &self.kinds, point)?;
        let answers = jobs
            .iter()
            .map(|job| {
                let system = &self.kinds[job.kind].1;
                let s = solve_at(
                    system,
                    &self.generic[job.kind],
                    &job.parameters,
                    &self.options,
                )?;
                Ok(Answer {
                    real: s.real().map(|c| c.real_parts()).collect(),
                    work: s.endpoints.len(),
                    uncertain: s.uncertain().count(),
                    complete: s.complete,
                })
            })
            .collect::<Result<Vec<_>, RestsError>>()?;
        rests_of(&self.failure, &self.kinds, point, &jobs, answers)
    }
}

/// The interval search of one failure (branch and bound on the rest equations in polynomial
/// form, [`freeswing_polyroot::interval_search`]): every real rest reaching a point, each proved
/// unique in its box, with no generic solve; for arms whose joints are all revolute (a
/// prismatic variable has no bound to search within). A point where the search cannot decide
/// within its budget (a fold, or a hard arm) is answered by another method.
#[derive(Clone, Debug)]
pub struct IntervalFailure<'c> {
    failure: Failure<'c>,
    kinds: Vec<(RestKind, ZeroTorqueSystem)>,
    options: SearchOptions,
}

/// Why the interval search does not apply to a failure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntervalUnavailable {
    /// The rest equations have no polynomial system here.
    #[error(transparent)]
    System(#[from] ZeroTorqueError),
    /// A prismatic joint moves (its displacement has no bound to search within).
    #[error("joint {joint} is prismatic: the interval search needs every moving joint revolute")]
    Prismatic {
        /// The joint (1-based).
        joint: usize,
    },
}

impl<'c> IntervalFailure<'c> {
    /// The systems of `failure`'s rests, each search bounded by [`SearchOptions::default`]
    /// ([`IntervalFailure::with_options`] for others); refused where the search does not apply.
    pub fn new(failure: &Failure<'c>) -> Result<Self, IntervalUnavailable> {
        let kinds = systems(failure)?;
        if let Some(j) = failure
            .chain()
            .canonical()
            .kinds()
            .iter()
            .position(|k| *k == JointKind::Prismatic)
        {
            return Err(IntervalUnavailable::Prismatic { joint: j + 1 });
        }
        Ok(IntervalFailure {
            failure: *failure,
            kinds,
            options: SearchOptions::default(),
        })
    }

    /// The same with each search bounded by `options`.
    pub fn with_options(self, options: SearchOptions) -> Self {
        IntervalFailure { options, ..self }
    }

    /// Every rest reaching `point` (task coordinates), complete and certified; `None` where a
    /// search did not decide (the reason is not kept: the caller answers by another method).
    /// `paths` counts the boxes examined.
    pub fn solve(&self, point: &[f64]) -> Result<Option<HomotopySolve>, RestsError> {
        let jobs = jobs(&self.failure, &self.kinds, point)?;
        let mut answers = Vec::with_capacity(jobs.len());
        for job in &jobs {
            let search = search_real(&self.kinds[job.kind].1, &job.parameters, &self.options)?;
            match search.outcome {
                SearchOutcome::Complete(roots) => answers.push(Answer {
                    real: roots.into_iter().map(|r| r.x).collect(),
                    work: search.boxes,
                    uncertain: 0,
                    complete: true,
                }),
                SearchOutcome::Undecided(_) => return Ok(None),
            }
        }
        rests_of(&self.failure, &self.kinds, point, &jobs, answers).map(Some)
    }
}
