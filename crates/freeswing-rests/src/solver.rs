//! Every rest configuration reaching a point, by the best method that applies: the one policy
//! that the command-line `solve`, the classifier and embedders share.

use crate::certified::{HomotopyFailure, HomotopySolve, IntervalFailure, Unavailable};
use crate::error::RestsError;
use crate::numeric::{SolveOptions, solve_zero_torque};
use crate::planar::{PlanarFailure, SolutionSet};
use crate::rest::Rest;
use freeswing_gravity::Stability;
use freeswing_model::{Failure, Level};
use freeswing_polyroot::interval_search::SearchOptions;
use std::sync::OnceLock;

/// Which method found a point's solutions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Method {
    /// The paper's polynomial (eqs. 1-19): certified, every solution.
    Polynomial,
    /// Homotopy continuation on the rest equations in polynomial form: every isolated solution,
    /// each real one certified (complete when [`PointSolutions::complete`] says so).
    Homotopy,
    /// Interval branch and bound on the same equations: every real solution, each proved
    /// unique in its box, the rest of the domain proved empty (always complete; a point it
    /// cannot decide is answered by homotopy).
    Intervals,
    /// The numeric solver from seeded starts: what the starts find.
    Numeric,
}

impl Method {
    /// `"polyroot"`, `"homotopy"`, `"intervals"` or `"numeric"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Polynomial => "polyroot",
            Method::Homotopy => "homotopy",
            Method::Intervals => "intervals",
            Method::Numeric => "numeric",
        }
    }
}

/// How to choose the method.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum MethodChoice {
    /// The polynomial method where it applies (a free-swinging failure of an eligible planar
    /// three-link arm with no spring on the failed joint); else homotopy continuation where it
    /// applies (as many joints as task rows plus one, no spring on the failed joint, and a
    /// generic solve shown complete); the numeric solver otherwise.
    #[default]
    Automatic,
    /// As [`MethodChoice::Automatic`], but where homotopy would run, the interval search first
    /// at each point ([`Method::Intervals`]: no generic solve, so that one point costs
    /// milliseconds where the generic solve costs about a second), homotopy where it does not
    /// decide (its generic solve made then, once): the faster choice for a few points, slower
    /// for many (a search takes about a millisecond at a point with no rest and tens of them at
    /// a point with rests; a homotopy solve after the generic one, about two).
    IntervalsFirst,
    /// The numeric solver always.
    Numeric,
}

/// Everything found at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointSolutions {
    /// The method used.
    pub method: Method,
    /// Why that method answered: the one chosen for the failure, or another after it was not
    /// complete or did not decide at this point.
    pub answered: Answered,
    /// Infinitely many solutions (the polynomial vanishes identically, or zero gravity).
    pub infinite: bool,
    /// The solutions found.
    pub rests: Vec<Rest>,
    /// Numeric method: starts tried and converged.
    pub starts: Option<(usize, usize)>,
    /// Homotopy: paths tracked, and of them the ones that failed or ended at a solution that
    /// could not be certified and may be real.
    pub paths: Option<(usize, usize)>,
    /// The interval search: boxes examined.
    pub boxes: Option<usize>,
    /// Every solution is there, certified: always for the polynomial method (unless infinite)
    /// and the interval search, for homotopy when every path ended and every real solution was
    /// certified, for any method at a point beyond the chain's reach (no solution, by that
    /// bound), else never for the numeric solver.
    pub complete: bool,
    /// Numeric method and homotopy: solutions dropped, outside the limits in force or on a stop
    /// that gravity pulls away from.
    pub dropped: Option<usize>,
    /// More joints than the task dimension plus one: the rests reaching a point form a family,
    /// of which these are samples.
    pub redundant: bool,
    /// The largest dimension of a family of rests found (0: every rest is isolated, and the
    /// rests are a count). With a family the rests are samples, and the answer is whether the
    /// point is reachable ([`PointSolutions::reach`]), with witnesses.
    pub family_dimension: usize,
}

/// Whether a point is reachable after the failure, for an arm whose rests form families.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Reach {
    /// Some rest found is stable.
    Stable,
    /// Rests were found, none stable.
    UnstableOnly,
    /// No rest was found (for the numeric method: from its starts, not a proof).
    NoneFound,
}

impl Reach {
    /// `"stable"`, `"unstable_only"` or `"none_found"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Reach::Stable => "stable",
            Reach::UnstableOnly => "unstable_only",
            Reach::NoneFound => "none_found",
        }
    }
}

/// Why the method that answered a point did ([`PointSolutions::answered`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Answered {
    /// The method chosen for the failure answered ([`PointSolver::method`]).
    Chosen,
    /// Homotopy's answer was not complete at this point (`uncertain` of its `paths` failed or
    /// ended at a solution it could not certify), so the interval search was asked, and it
    /// decided: the answer is complete.
    HomotopyIncomplete {
        /// Paths homotopy tracked.
        paths: usize,
        /// Of them, the ones that failed or ended uncertified and possibly real.
        uncertain: usize,
    },
    /// The interval search, tried first, did not decide within its budget, and the method
    /// after it answered (homotopy, or the numeric solver where homotopy does not apply).
    IntervalsUndecided,
    /// Neither certified method was complete here: homotopy's answer (not complete) is given,
    /// the interval search having not decided within its budget.
    NeitherComplete {
        /// Paths homotopy tracked.
        paths: usize,
        /// Of them, the ones that failed or ended uncertified and possibly real.
        uncertain: usize,
    },
}

impl Answered {
    /// `"chosen"`, `"homotopy_incomplete"`, `"intervals_undecided"` or `"neither_complete"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Answered::Chosen => "chosen",
            Answered::HomotopyIncomplete { .. } => "homotopy_incomplete",
            Answered::IntervalsUndecided => "intervals_undecided",
            Answered::NeitherComplete { .. } => "neither_complete",
        }
    }
}

impl std::fmt::Display for Answered {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Answered::Chosen => write!(f, "the method chosen for this failure"),
            Answered::HomotopyIncomplete { paths, uncertain } => write!(
                f,
                "homotopy was not complete here ({uncertain} of {paths} paths failed or ended uncertified), so the interval search answered, completely"
            ),
            Answered::IntervalsUndecided => write!(
                f,
                "the interval search, tried first, did not decide within its budget"
            ),
            Answered::NeitherComplete { paths, uncertain } => write!(
                f,
                "homotopy was not complete here ({uncertain} of {paths} paths failed or ended uncertified) and the interval search did not decide within its budget"
            ),
        }
    }
}

impl PointSolutions {
    /// Whether the rests found form a family (so that they are samples, not a count).
    pub fn is_family(&self) -> bool {
        self.family_dimension > 0
    }
    /// Whether the point is reachable with a stable rest, only with unstable ones, or with none
    /// found.
    pub fn reach(&self) -> Reach {
        if self.rests.iter().any(|r| r.stability == Stability::Stable) {
            Reach::Stable
        } else if self.rests.is_empty() {
            Reach::NoneFound
        } else {
            Reach::UnstableOnly
        }
    }
    /// Up to `most` rests as different from one another as the set allows: stable ones first,
    /// each next the one farthest (in joint space, angles modulo 2 pi) from those chosen.
    pub fn witnesses(&self, chain: &freeswing_model::Chain, most: usize) -> Vec<&Rest> {
        let stable: Vec<&Rest> = self
            .rests
            .iter()
            .filter(|r| r.stability == Stability::Stable)
            .collect();
        let others: Vec<&Rest> = self
            .rests
            .iter()
            .filter(|r| r.stability != Stability::Stable)
            .collect();
        let mut chosen: Vec<&Rest> = Vec::new();
        for pool in [stable, others] {
            let mut pool = pool;
            while chosen.len() < most && !pool.is_empty() {
                let pick = if chosen.is_empty() {
                    0
                } else {
                    let spread = |r: &Rest| {
                        chosen
                            .iter()
                            .map(|c| chain.configuration_distance(&c.q, &r.q))
                            .fold(f64::INFINITY, f64::min)
                    };
                    (0..pool.len())
                        .max_by(|&a, &b| spread(pool[a]).total_cmp(&spread(pool[b])))
                        .unwrap_or(0)
                };
                chosen.push(pool.swap_remove(pick));
            }
        }
        chosen
    }
    /// The number of solutions, folds counted twice.
    pub fn count(&self) -> usize {
        self.rests.iter().map(|r| r.multiplicity).sum()
    }
    /// The number of solutions on a stop of the failed joint, folds counted twice.
    pub fn on_stop_count(&self) -> usize {
        self.rests
            .iter()
            .filter(|r| r.rest.is_stop())
            .map(|r| r.multiplicity)
            .sum()
    }
    /// The number of stable solutions, folds counted twice.
    pub fn stable_count(&self) -> usize {
        self.count_of(Stability::Stable)
    }
    /// The number of neutral solutions (no restoring torque to first order), folds counted
    /// twice.
    pub fn neutral_count(&self) -> usize {
        self.count_of(Stability::Neutral)
    }
    fn count_of(&self, stability: Stability) -> usize {
        self.rests
            .iter()
            .filter(|r| r.stability == stability)
            .map(|r| r.multiplicity)
            .sum()
    }
}

/// The solver of one failure at any number of points, with its method chosen once.
///
/// ```
/// use freeswing_model::{Failure, embedded};
/// use freeswing_rests::{Method, MethodChoice, PointSolver};
/// let arm = embedded::load("paper-planar")?;
/// let failure = Failure::from_number(&arm, 2)?;
/// let solver = PointSolver::new(&failure, MethodChoice::Automatic, Default::default());
/// assert_eq!(solver.method(), Method::Polynomial);
/// let s = solver.solve(&[0.41, -1.01])?;
/// assert_eq!(s.stable_count(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct PointSolver<'c> {
    failure: Failure<'c>,
    planar: Option<PlanarFailure<'c>>,
    intervals: Option<IntervalFailure<'c>>,
    /// Whether homotopy is to be tried (not the numeric choice, and the polynomial method does
    /// not apply).
    homotopy_wanted: bool,
    /// Homotopy, its generic solve made in [`PointSolver::new`] or at the first point the
    /// interval search leaves undecided; `Err`: why it does not apply.
    homotopy: OnceLock<Result<HomotopyFailure<'c>, Unavailable>>,
    /// The interval search asked at a point where homotopy is not complete (where it applies
    /// and homotopy is wanted, for [`MethodChoice::Automatic`]).
    fallback: Option<IntervalFailure<'c>>,
    numeric: SolveOptions,
}

impl<'c> PointSolver<'c> {
    /// The solver of `failure`: `numeric` are the numeric solver's options (starts, seed), used
    /// when the numeric method is chosen.
    /// Choosing homotopy solves the generic instances first (a few seconds for a four-joint
    /// spatial arm, once); with [`MethodChoice::IntervalsFirst`] that waits for the first point
    /// the interval search leaves undecided.
    pub fn new(failure: &Failure<'c>, choice: MethodChoice, numeric: SolveOptions) -> Self {
        let planar = match choice {
            MethodChoice::Automatic | MethodChoice::IntervalsFirst => {
                PlanarFailure::new(failure).ok()
            }
            MethodChoice::Numeric => None,
        };
        let intervals = match (choice, &planar) {
            (MethodChoice::IntervalsFirst, None) => IntervalFailure::new(failure).ok(),
            _ => None,
        };
        let fallback = match (choice, &planar) {
            (MethodChoice::Automatic, None) => IntervalFailure::new(failure).ok(),
            _ => None,
        };
        let solver = Self {
            failure: *failure,
            homotopy_wanted: choice != MethodChoice::Numeric && planar.is_none(),
            planar,
            intervals,
            homotopy: OnceLock::new(),
            fallback,
            numeric,
        };
        if solver.intervals.is_none() {
            // Homotopy (if wanted) from the start: the method is then known at once.
            solver.homotopy_failure();
        }
        solver
    }

    /// The interval search's budget (by default [`SearchOptions::default`]), for
    /// [`MethodChoice::IntervalsFirst`] and for the search asked where homotopy is not complete;
    /// refused when it would not bound the work.
    pub fn with_search(mut self, options: SearchOptions) -> Result<Self, RestsError> {
        options.validate()?;
        if let Some(i) = self.intervals.take() {
            self.intervals = Some(i.with_options(options));
        }
        if let Some(i) = self.fallback.take() {
            self.fallback = Some(i.with_options(options));
        }
        Ok(self)
    }

    /// The homotopy method, its generic solve made on first use; `None` where it is not wanted
    /// or does not apply.
    fn homotopy_failure(&self) -> Option<&HomotopyFailure<'c>> {
        if !self.homotopy_wanted {
            return None;
        }
        if self.homotopy.get().is_none() {
            // Not `get_or_init`: the generic solve runs rayon tasks, and a thread waiting for
            // them may take up another point's task that needs this cell (a reentrant
            // initialisation would deadlock). Threads that race each make the solve; it is
            // deterministic, so the one kept is the same whichever it is.
            let made = HomotopyFailure::new(&self.failure, self.numeric.seed);
            let _ = self.homotopy.set(made);
        }
        self.homotopy.get().and_then(|h| h.as_ref().ok())
    }

    /// Why homotopy continuation is not the method (it does not apply, or its generic solve was
    /// not shown complete), when the numeric solver was chosen automatically.
    pub fn homotopy_note(&self) -> Option<&Unavailable> {
        match self.homotopy.get() {
            Some(Err(e)) => Some(e),
            _ => None,
        }
    }

    /// The homotopy method, when it was chosen and its generic solve has been made.
    pub fn homotopy(&self) -> Option<&HomotopyFailure<'c>> {
        self.homotopy.get().and_then(|h| h.as_ref().ok())
    }

    /// The failure.
    pub fn failure(&self) -> &Failure<'c> {
        &self.failure
    }
    /// The numeric solver's seed.
    pub fn seed(&self) -> u64 {
        self.numeric.seed
    }
    /// The method chosen (the one tried first: a point the interval search leaves undecided is
    /// answered by homotopy, as its [`PointSolutions::method`] says).
    pub fn method(&self) -> Method {
        if self.planar.is_some() {
            Method::Polynomial
        } else if self.intervals.is_some() {
            Method::Intervals
        } else if self.homotopy().is_some() {
            Method::Homotopy
        } else {
            Method::Numeric
        }
    }
    /// The polynomial method, when it was chosen (for allocation-free counts).
    pub fn planar(&self) -> Option<&PlanarFailure<'c>> {
        self.planar.as_ref()
    }

    /// The empty answer for a point farther from the base than the chain's reach (no
    /// configuration's tip is: the reach bounds it, [`freeswing_model::Chain::reach`]): complete,
    /// by that bound, whatever the method; `None` for any other point (checked already).
    fn beyond_reach(&self, point: &[f64], redundant: bool) -> Option<PointSolutions> {
        let reach = self.failure.chain().reach()?;
        let d2: f64 = point.iter().map(|v| v * v).sum();
        let bound = reach * (1.0 + 1e-9) + 1e-12;
        if d2 <= bound * bound {
            return None;
        }
        let method = self.method();
        Some(PointSolutions {
            method,
            answered: Answered::Chosen,
            infinite: false,
            rests: Vec::new(),
            starts: (method == Method::Numeric).then_some((0, 0)),
            paths: (method == Method::Homotopy).then_some((0, 0)),
            boxes: (method == Method::Intervals).then_some(0),
            complete: true,
            dropped: (method != Method::Polynomial).then_some(0),
            redundant,
            family_dimension: 0,
        })
    }

    /// Every rest reaching `point` (task coordinates) that the method finds.
    pub fn solve(&self, point: &[f64]) -> Result<PointSolutions, RestsError> {
        self.solve_with_seed(point, self.numeric.seed)
    }

    /// [`PointSolver::solve`] with the numeric solver's seed replaced (the classifier seeds each
    /// sample point differently).
    pub fn solve_with_seed(&self, point: &[f64], seed: u64) -> Result<PointSolutions, RestsError> {
        // A free-swinging joint's rests, or a locked one's configurations (held as on a stop).
        self.failure
            .require_pointwise("the point solver (PointSolver)")?;
        let redundant = {
            let chain = self.failure.chain();
            chain.dof() > self.failure.task().count() + 1
        };
        // Refused before any method: a point of the wrong size or with a non-finite coordinate.
        crate::numeric::check_point(&self.failure, point)?;
        if let Some(empty) = self.beyond_reach(point, redundant) {
            return Ok(empty);
        }
        let certified = |method: Method, h: HomotopySolve, answered: Answered| PointSolutions {
            method,
            answered,
            infinite: false,
            rests: h.rests,
            starts: None,
            paths: (method == Method::Homotopy).then_some((h.paths, h.uncertain)),
            boxes: (method == Method::Intervals).then_some(h.paths),
            complete: h.complete,
            dropped: Some(h.dropped),
            redundant,
            family_dimension: 0,
        };
        let mut undecided = false;
        if let Some(i) = &self.intervals {
            match i.solve(point)? {
                Some(found) => return Ok(certified(Method::Intervals, found, Answered::Chosen)),
                None => undecided = true,
            }
        }
        if let Some(h) = self.homotopy_failure() {
            let found = h.solve(point)?;
            if found.complete {
                let answered = if undecided {
                    Answered::IntervalsUndecided
                } else {
                    Answered::Chosen
                };
                return Ok(certified(Method::Homotopy, found, answered));
            }
            // Not complete here (a path failed, or ended at a solution it could not
            // certify): the interval search decides where it applies.
            let (paths, uncertain) = (found.paths, found.uncertain);
            let mut answered = if undecided {
                Answered::NeitherComplete { paths, uncertain }
            } else {
                Answered::Chosen
            };
            if let Some(i) = &self.fallback {
                match i.solve(point)? {
                    Some(proved) => {
                        let why = Answered::HomotopyIncomplete { paths, uncertain };
                        return Ok(certified(Method::Intervals, proved, why));
                    }
                    None => answered = Answered::NeitherComplete { paths, uncertain },
                }
            }
            return Ok(certified(Method::Homotopy, found, answered));
        }
        match &self.planar {
            Some(pf) => {
                let p = match point {
                    [x, y] => [*x, *y],
                    _ => {
                        return Err(RestsError::PointDimension {
                            expected: 2,
                            got: point.len(),
                        });
                    }
                };
                // The gravity layer's relative tolerance for a zero margin (eq. 24).
                let chain = self.failure.chain();
                let neutral_margin = freeswing_gravity::NEUTRAL_TOLERANCE
                    * chain.gravity().norm()
                    * chain.total_mass()
                    * chain.length_scale();
                let (infinite, rests) = match pf.solve(p)? {
                    SolutionSet::Infinite => (true, Vec::new()),
                    SolutionSet::Finite(s) => (
                        false,
                        s.into_iter()
                            .map(|s| Rest {
                                q: s.q.to_vec(),
                                rest: s.rest,
                                level: (!s.rest.is_stop()).then_some(Level::Free),
                                torque: s.torque,
                                stability: if s.stable {
                                    Stability::Stable
                                } else if s.margin.abs() <= neutral_margin {
                                    Stability::Neutral
                                } else {
                                    Stability::Unstable
                                },
                                margin: s.margin,
                                residual: s.residual,
                                within_limits: s.within_limits,
                                multiplicity: s.multiplicity,
                                family_dimension: 0,
                                psi: Some(s.psi),
                            })
                            .collect(),
                    ),
                };
                Ok(PointSolutions {
                    method: Method::Polynomial,
                    answered: Answered::Chosen,
                    complete: !infinite,
                    infinite,
                    rests,
                    starts: None,
                    paths: None,
                    boxes: None,
                    dropped: None,
                    redundant,
                    family_dimension: 0,
                })
            }
            None => {
                let opts = SolveOptions {
                    seed,
                    ..self.numeric.clone()
                };
                let r = solve_zero_torque(&self.failure, point, &opts)?;
                Ok(PointSolutions {
                    method: Method::Numeric,
                    answered: if undecided {
                        Answered::IntervalsUndecided
                    } else {
                        Answered::Chosen
                    },
                    infinite: false,
                    rests: r.solutions,
                    starts: Some((r.starts, r.converged)),
                    paths: None,
                    boxes: None,
                    complete: false,
                    dropped: Some(r.dropped),
                    redundant: r.redundant,
                    family_dimension: r.family_dimension,
                })
            }
        }
    }
}
