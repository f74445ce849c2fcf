//! All isolated complex solutions of a square polynomial system with parameters, by homotopy
//! continuation (the method of Bertini and HomotopyContinuation.jl; Sommese & Wampler, *The
//! Numerical Solution of Systems of Polynomials*, 2005):
//!
//! 1. [`GenericSolutions::new`]: at random complex parameters `a0`, the linear-product start
//!    system of the system's multi-homogeneous [`Structure`] is deformed into `F(x; a0)` along
//!    `H = (1 - t) gamma G(x) + t F(x; a0)` with a random complex `gamma` (the gamma trick: no
//!    path meets a singularity before `t = 1`, with probability one). Paths are tracked in
//!    multi-projective space on a random chart, so that those going to infinity end too; the set
//!    is then checked by monodromy loops.
//! 2. [`solve_at`]: for parameters `a1`, the parameter homotopy `F(x; a0 + t (a1 - a0))` carries
//!    the generic solutions to all isolated solutions at `a1` (Morgan & Sommese's
//!    coefficient-parameter theorem), one path per generic solution.
//! 3. [`certify`]: each endpoint is certified by the interval Krawczyk test, in rectangular
//!    complex interval arithmetic over the very system tracked: a box holding exactly one true
//!    solution, which is real when the box is symmetric about the reals, and not real when the box
//!    misses them.
//!
//! Paths that end at singular solutions are estimated by the Cauchy endgame
//! ([`PathEnd::Singular`]); they cannot be certified, so a set with one is not complete.

mod interval;
mod krawczyk;
pub(crate) mod linear;
mod paired;
mod rng;
mod scalar;
mod start;
mod system;
mod track;

pub use interval::{CInterval, Interval};
pub use krawczyk::{Certificate, Nature, certify};
pub use scalar::{C64, Scalar};
pub use system::{
    BoxTest, Circle, MAX_EQUATION_DEGREE, MAX_VARIABLES, PolySystem, Structure, StructureError,
    evaluate_affine,
};
pub use track::{Path, PathEnd, TrackOptions};

use paired::{PairRow, affine_pairs};
use rayon::prelude::*;
use rng::Rng;
use start::{Chart, StartSystem};
use track::{Homotopy, Tracker, norm};

/// Clean loops (no new solution, no failed path) the monodromy check of a generic solution
/// set needs ...
const MONODROMY_LOOPS: usize = 2;
/// ... within this many loops.
const MONODROMY_ATTEMPTS: usize = 8;

/// What the k-th further generic solve mixes into the seed (times k).
const SECOND_SEED: u64 = 0x9e37_79b9_7f4a_7c15;

/// The most independent generic solves (the first included) that may be needed before two of
/// them find the whole set.
pub const MAX_GENERIC_SOLVES: usize = 4;

/// How many independent generic solves must each find every solution of the set.
const COVERING_SOLVES: usize = 2;

/// The most start paths a generic solve tracks.
pub const MAX_START_PATHS: u64 = 100_000;

/// Why a homotopy solve could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HomotopyError {
    /// The start system would have too many paths.
    #[error("the start system has {paths} paths, more than the {MAX_START_PATHS} allowed")]
    TooManyPaths {
        /// The Bezout number.
        paths: u64,
    },
    /// Parameters of the wrong length.
    #[error("{got} parameters given; the system has {expected}")]
    Parameters {
        /// The system's count.
        expected: usize,
        /// The count given.
        got: usize,
    },
    /// The system is larger than the solver's buffers.
    #[error("{0} variables: the solver takes at most {MAX_VARIABLES}")]
    Size(usize),
    /// Generic solutions of another system than the one to solve ([`solve_at`]).
    #[error(
        "the generic solutions were computed for another system ({what} differs): solve a generic instance of this one"
    )]
    OtherSystem {
        /// What differs: `"the structure"`, `"the parameter count"` or `"the identity"`.
        what: &'static str,
    },
}

/// The solutions of one generic instance `F(x; a0) = 0`, the start of every parameter
/// homotopy.
#[derive(Clone, Debug, PartialEq)]
pub struct GenericSolutions {
    /// What they were computed for: the system's structure and identity
    /// ([`PolySystem::identity`]).
    structure: Structure,
    identity: Option<u64>,
    parameters: Vec<C64>,
    chart: Chart,
    /// Projective points `(x, h)` on the chart.
    solutions: Vec<Vec<C64>>,
    start_paths: usize,
    failed: usize,
    from_start_paths: usize,
    agreed: bool,
    /// Distinct solutions the first solve found (start paths and its monodromy loops); the
    /// set may hold more, from the further solves.
    first: usize,
    /// For each further independent solve, how many of the set's solutions its own, carried to
    /// `a0`, reached (`None`: it was not complete by itself, or a path carrying one failed).
    others: Vec<Option<usize>>,
}

impl GenericSolutions {
    /// Solves a generic instance of `system` (random complex parameters from `seed`) from the
    /// linear-product start system (its paths in parallel), then checks the set by monodromy:
    /// carried around random loops in parameter space it must map onto itself. Monodromy cannot
    /// reach a solution of another component, and a start path declared at infinity may have been
    /// heading for a finite solution: further independent solves (other seeds, up to
    /// [`MAX_GENERIC_SOLVES`] in all) are carried to the first's parameters and their solutions
    /// joined to the set, until two solves, each complete by itself, have each found every
    /// solution of it ([`GenericSolutions::independent_counts`]). Only then is the set complete.
    pub fn new<S: PolySystem>(
        system: &S,
        seed: u64,
        opts: &TrackOptions,
    ) -> Result<GenericSolutions, HomotopyError> {
        let mut g = Self::solve(system, seed, opts)?;
        if !g.complete_alone() {
            return Ok(g);
        }
        for k in 1..MAX_GENERIC_SOLVES as u64 {
            if g.covering() >= COVERING_SOLVES {
                break;
            }
            let other = Self::solve(system, seed ^ SECOND_SEED.wrapping_mul(k), opts)?;
            let reached = g.join(system, &other, opts);
            g.others.push(reached.filter(|_| other.complete_alone()));
        }
        Ok(g)
    }

    /// Carries `other`'s solutions (another generic solve of the same system) to this set's
    /// parameters and joins those it lacks; how many distinct solutions of the set they reached,
    /// `None` when a carried path did not end regular.
    fn join<S: PolySystem>(
        &mut self,
        system: &S,
        other: &GenericSolutions,
        opts: &TrackOptions,
    ) -> Option<usize> {
        let n = system.size();
        let groups = system.structure().groups();
        let ends = track_parameters(
            system,
            &other.chart,
            &other.parameters,
            &self.parameters,
            &other.solutions,
            opts,
        );
        let mut reached = vec![false; self.solutions.len()];
        let mut clean = true;
        for path in ends {
            let lifted = (path.end == PathEnd::Regular)
                .then(|| self.chart.lift(groups, &affine(system, &path.x), n))
                .flatten();
            let Some(y) = lifted else {
                clean = false;
                continue;
            };
            match self.solutions.iter().position(|x| same_point(x, &y)) {
                Some(i) => reached[i] = true,
                None => {
                    self.solutions.push(y);
                    reached.push(true);
                }
            }
        }
        clean.then(|| reached.iter().filter(|r| **r).count())
    }

    /// Whether this solve by itself ended every start path and closed its monodromy loops.
    fn complete_alone(&self) -> bool {
        self.agreed && self.failed == 0 && !self.solutions.is_empty()
    }

    /// How many independent solves found every solution of the set.
    fn covering(&self) -> usize {
        let whole = self.count();
        usize::from(self.complete_alone() && self.first == whole)
            + self.others.iter().filter(|c| **c == Some(whole)).count()
    }

    /// One start-system solve with its monodromy loops.
    fn solve<S: PolySystem>(
        system: &S,
        seed: u64,
        opts: &TrackOptions,
    ) -> Result<GenericSolutions, HomotopyError> {
        let n = system.size();
        if n > MAX_VARIABLES {
            return Err(HomotopyError::Size(n));
        }
        let paths = system.structure().bezout();
        if paths > MAX_START_PATHS {
            return Err(HomotopyError::TooManyPaths { paths });
        }
        let mut rng = Rng::new(seed);
        let parameters: Vec<C64> = (0..system.parameter_count())
            .map(|_| rng.complex())
            .collect();
        let chart = Chart::new(system.structure(), &mut rng);
        let groups = system.structure().groups().len();
        let start = StartSystem::new(system.structure(), &mut rng);
        let gamma = rng.unit_complex();
        let starts = start.solutions(n, &chart);
        let paths_ended: Vec<Path> = starts
            .par_iter()
            .map_init(
                || {
                    (
                        StartHomotopy::new(system, &start, &chart, gamma, &parameters),
                        Tracker::new(n + groups, *opts),
                    )
                },
                |(hom, tracker), y0| {
                    let mut path = tracker.track(hom, y0);
                    if path.end == PathEnd::Failed {
                        // Far-out generic solutions are ordinary (cosines of complex angles
                        // in the thousands were found), and a path to one may fail at the
                        // default steps: it is tracked again, carefully, before it is
                        // classified (and perhaps taken to have crept to infinity).
                        path = Tracker::new(n + groups, careful(opts)).track(hom, y0);
                    }
                    path.end = classify(system, &path);
                    path
                },
            )
            .collect();
        let mut failed = 0;
        let mut solutions: Vec<Vec<C64>> = Vec::new();
        for path in paths_ended {
            match path.end {
                PathEnd::Regular => {
                    if !solutions.iter().any(|y| same_point(y, &path.x)) {
                        solutions.push(path.x);
                    }
                }
                PathEnd::AtInfinity => {}
                PathEnd::Singular { .. } | PathEnd::Failed => failed += 1,
            }
        }
        let from_start_paths = solutions.len();
        // Monodromy check: carried around loops in parameter space, the solutions must map onto
        // themselves. A solution outside the set means the set was incomplete (it is added, and
        // the count of clean loops starts again); a loop on which a path fails proves nothing
        // and is replaced by another.
        let mut clean = 0;
        for _ in 0..MONODROMY_ATTEMPTS {
            if clean == MONODROMY_LOOPS || solutions.is_empty() {
                break;
            }
            let via: Vec<Vec<C64>> = (0..2)
                .map(|_| parameters.iter().map(|_| rng.complex()).collect())
                .collect();
            let mut points = solutions.clone();
            let mut lost = false;
            for (from, to) in [
                (&parameters, &via[0]),
                (&via[0], &via[1]),
                (&via[1], &parameters),
            ] {
                let ends = track_parameters(system, &chart, from, to, &points, opts);
                lost |= ends.iter().any(|p| p.end != PathEnd::Regular);
                points = ends.into_iter().map(|p| p.x).collect();
            }
            if lost {
                continue;
            }
            let mut new = false;
            for y in points {
                if !solutions.iter().any(|x| same_point(x, &y)) {
                    new = true;
                    solutions.push(y);
                }
            }
            clean = if new { 0 } else { clean + 1 };
        }
        let agreed = clean == MONODROMY_LOOPS;
        let first = solutions.len();
        Ok(GenericSolutions {
            structure: system.structure().clone(),
            identity: system.identity(),
            parameters,
            chart,
            solutions,
            start_paths: paths as usize,
            failed,
            from_start_paths,
            agreed,
            first,
            others: Vec::new(),
        })
    }
    /// Whether these are solutions of `system`: the same structure and parameter count, and
    /// the same identity where the system has one; [`HomotopyError::OtherSystem`] otherwise.
    pub fn check_system<S: PolySystem>(&self, system: &S) -> Result<(), HomotopyError> {
        let what = if self.structure != *system.structure() {
            "the structure"
        } else if self.parameters.len() != system.parameter_count() {
            "the parameter count"
        } else if self.identity != system.identity() {
            "the identity"
        } else {
            return Ok(());
        };
        Err(HomotopyError::OtherSystem { what })
    }
    /// The generic complex parameters `a0`.
    pub fn parameters(&self) -> &[C64] {
        &self.parameters
    }
    /// The number of distinct regular (finite, nonsingular) solutions at `a0`: the paths of
    /// every parameter homotopy.
    pub fn count(&self) -> usize {
        self.solutions.len()
    }
    /// Paths per start system (the multi-homogeneous Bezout number).
    pub fn start_paths(&self) -> usize {
        self.start_paths
    }
    /// Start paths that failed or ended singular.
    pub fn failed(&self) -> usize {
        self.failed
    }
    /// Distinct regular solutions the start paths found (before the monodromy loops added any
    /// they missed).
    pub fn from_start_paths(&self) -> usize {
        self.from_start_paths
    }
    /// Whether two monodromy loops in a row mapped the set onto itself.
    pub fn monodromy_agreed(&self) -> bool {
        self.agreed
    }
    /// The evidence that the generic solution set is complete: no start path of the first solve
    /// failed or ended singular, two of its monodromy loops in a row mapped the set onto itself
    /// (an empty set never passes), and two independent solves (each complete by itself in the
    /// same sense) each found every solution of the set.
    pub fn is_complete(&self) -> bool {
        self.complete_alone() && self.covering() >= COVERING_SOLVES
    }
    /// Distinct solutions the first solve found by itself (its start paths and monodromy loops);
    /// [`GenericSolutions::count`] is more when a further solve found solutions it had missed.
    pub fn first_count(&self) -> usize {
        self.first
    }
    /// For each further independent solve (another seed), how many of the set's solutions its
    /// own reached once carried to `a0` (`None`: it was not complete by itself, or a path
    /// carrying one failed). Empty when the first solve was not complete by itself.
    pub fn independent_counts(&self) -> &[Option<usize>] {
        &self.others
    }
}

/// The options of a start path tracked again after it failed: steps a tenth as long, the
/// path followed to the endgame's tolerance, and ten times the steps.
fn careful(opts: &TrackOptions) -> TrackOptions {
    TrackOptions {
        max_step: opts.max_step / 10.0,
        step_tolerance: opts.step_tolerance.min(1e-8),
        max_steps: opts.max_steps.saturating_mul(10),
        ..*opts
    }
}

/// Whether two solutions are the same (relative tolerance `1e-7`).
fn same_point(a: &[C64], b: &[C64]) -> bool {
    let scale = 1.0 + norm(a).max(norm(b));
    a.iter().zip(b).all(|(x, y)| (x - y).norm() <= 1e-7 * scale)
}

/// The smallest homogenising coordinate of `y` relative to the largest coordinate of its group.
fn finiteness<S: PolySystem>(system: &S, y: &[C64]) -> f64 {
    let n = system.size();
    system
        .structure()
        .groups()
        .iter()
        .enumerate()
        .map(|(g, vars)| {
            let big = vars
                .iter()
                .fold(y[n + g].norm(), |m, &v| m.max(y[v].norm()));
            y[n + g].norm() / big.max(f64::MIN_POSITIVE)
        })
        .fold(f64::INFINITY, f64::min)
}

/// How a tracked path ended, in the system's own terms: a regular or singular end whose
/// homogenising coordinates vanish (relative to the point) is at infinity, as is a failed path
/// that was heading there.
fn classify<S: PolySystem>(system: &S, path: &Path) -> PathEnd {
    let ratio = finiteness(system, &path.x);
    match path.end {
        PathEnd::Regular if ratio < 1e-8 => PathEnd::AtInfinity,
        // A path that ends singular or fails this far out (coordinates a hundred times the
        // homogenising one) is taken to creep to infinity where every variable is bounded at
        // real solutions (`PolySystem::real_bound`: cosines and sines): a real solution is
        // never there, and a generic one lost this way would have to be missed by the
        // monodromy loops too. Where a variable is unbounded (a prismatic joint's displacement)
        // solutions far out are ordinary: such a path counts as failed, and the set is not
        // shown complete (random arms with a prismatic joint had a rest missing from answers
        // marked complete).
        PathEnd::Singular { .. } | PathEnd::Failed if ratio < 1e-2 && bounded(system) => {
            PathEnd::AtInfinity
        }
        end => end,
    }
}

/// Whether every variable of `system` is bounded at real solutions.
fn bounded<S: PolySystem>(system: &S) -> bool {
    (0..system.size()).all(|v| system.real_bound(v).is_some())
}

/// The affine point `x = x / h` of a projective one.
fn affine<S: PolySystem>(system: &S, y: &[C64]) -> Vec<C64> {
    let n = system.size();
    let mut x = y[..n].to_vec();
    for (g, vars) in system.structure().groups().iter().enumerate() {
        for &v in vars {
            x[v] = y[v] / y[n + g];
        }
    }
    x
}

/// `H = (1 - t) gamma G(x, h) + t F(x, h; a0)` with the chart equations.
struct StartHomotopy<'a, S> {
    system: &'a S,
    start: &'a StartSystem,
    chart: &'a Chart,
    gamma: C64,
    parameters: &'a [C64],
    g: Vec<C64>,
    gx: Vec<C64>,
}

impl<'a, S: PolySystem> StartHomotopy<'a, S> {
    fn new(
        system: &'a S,
        start: &'a StartSystem,
        chart: &'a Chart,
        gamma: C64,
        parameters: &'a [C64],
    ) -> Self {
        let w = system.size() + system.structure().groups().len();
        StartHomotopy {
            system,
            start,
            chart,
            gamma,
            parameters,
            g: vec![C64::new(0.0, 0.0); w],
            gx: vec![C64::new(0.0, 0.0); w * w],
        }
    }
}

impl<S: PolySystem> Homotopy for StartHomotopy<'_, S> {
    fn eval(&mut self, y: &[C64], t: C64, h: &mut [C64], hx: &mut [C64], ht: &mut [C64]) {
        let n = self.system.size();
        let w = y.len();
        let (x, hh) = y.split_at(n);
        self.start.evaluate(y, n, &mut self.g, &mut self.gx);
        self.system.evaluate(x, hh, self.parameters, h, Some(hx));
        let s = (C64::new(1.0, 0.0) - t) * self.gamma;
        for i in 0..n {
            let gg = self.gamma * self.g[i];
            ht[i] = h[i] - gg;
            h[i] = s * self.g[i] + t * h[i];
        }
        for (f, g) in hx.iter_mut().zip(&self.gx).take(n * w) {
            *f = s * g + t * *f;
        }
        self.chart
            .evaluate(self.system.structure().groups(), y, n, h, hx);
        ht[n..w].fill(C64::new(0.0, 0.0));
    }
    fn finiteness(&self, y: &[C64]) -> f64 {
        finiteness(self.system, y)
    }
}

/// `H = F(x, h; a0 + t (a1 - a0))` with the chart equations.
struct ParameterHomotopy<'a, S> {
    system: &'a S,
    chart: &'a Chart,
    from: &'a [C64],
    direction: Vec<C64>,
    at: Vec<C64>,
}

impl<S: PolySystem> Homotopy for ParameterHomotopy<'_, S> {
    fn eval(&mut self, y: &[C64], t: C64, h: &mut [C64], hx: &mut [C64], ht: &mut [C64]) {
        let n = self.system.size();
        let w = y.len();
        let (x, hh) = y.split_at(n);
        for ((a, f), d) in self.at.iter_mut().zip(self.from).zip(&self.direction) {
            *a = f + t * d;
        }
        self.system.evaluate(x, hh, &self.at, h, Some(hx));
        self.system
            .parameter_derivative(x, hh, &self.at, &self.direction, ht);
        self.chart
            .evaluate(self.system.structure().groups(), y, n, h, hx);
        ht[n..w].fill(C64::new(0.0, 0.0));
    }
    fn finiteness(&self, y: &[C64]) -> f64 {
        finiteness(self.system, y)
    }
}

/// `F(x; a0 + t (a1 - a0))` in the system's own (affine) coordinates: every `h_g = 1`, so the
/// tracker solves with `n x n` Jacobians instead of `(n + groups)` square ones. A path going to
/// infinity cannot end here (it diverges, or the endgame sees it go): the projective homotopy
/// tracks it again.
struct AffineHomotopy<'a, S> {
    system: &'a S,
    from: &'a [C64],
    direction: &'a [C64],
    ones: Vec<C64>,
    at: Vec<C64>,
}

impl<'a, S: PolySystem> AffineHomotopy<'a, S> {
    fn new(system: &'a S, from: &'a [C64], direction: &'a [C64]) -> Self {
        AffineHomotopy {
            system,
            from,
            direction,
            ones: vec![C64::new(1.0, 0.0); system.structure().groups().len()],
            at: vec![C64::new(0.0, 0.0); from.len()],
        }
    }
}

impl<S: PolySystem> Homotopy for AffineHomotopy<'_, S> {
    fn eval(&mut self, x: &[C64], t: C64, h: &mut [C64], hx: &mut [C64], ht: &mut [C64]) {
        for ((a, f), d) in self.at.iter_mut().zip(self.from).zip(self.direction) {
            *a = f + t * d;
        }
        self.system.evaluate_affine(x, &self.at, h, Some(hx));
        self.system
            .parameter_derivative(x, &self.ones, &self.at, self.direction, ht);
    }
    /// `1 / (1 + |x|)`: the homogenising coordinate a chart `h = 1 / (1 + |x|)` would give, so
    /// that the tracker's tests for paths going to infinity apply (and such a path is then
    /// tracked again projectively).
    fn finiteness(&self, x: &[C64]) -> f64 {
        1.0 / (1.0 + norm(x))
    }
}

/// One endpoint at the target parameters, with its certificate.
#[derive(Clone, Debug, PartialEq)]
pub struct Endpoint {
    /// The path (in projective coordinates on the solver's chart), with its end classified.
    pub path: Path,
    /// The endpoint in the system's own variables (meaningless at infinity).
    pub x: Vec<C64>,
    /// The Krawczyk certificate of a regular endpoint, when the test succeeded.
    pub certificate: Option<Certificate>,
    /// A finite endpoint without a certificate that is not real all the same: a variable is
    /// more than [`BEYOND_REAL`] times its bound at real solutions ([`PolySystem::real_bound`];
    /// from the converged estimate, not a box).
    pub beyond_reals: bool,
}

/// How far beyond its real bound a variable of an uncertified endpoint must be for the endpoint
/// to count as not real.
pub const BEYOND_REAL: f64 = 1.5;

/// All isolated solutions at one set of parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Solutions {
    /// One endpoint per generic solution.
    pub endpoints: Vec<Endpoint>,
    /// Whether the real solutions are complete and certified: the generic set was complete, no
    /// path failed, every finite end was certified or lies beyond the reals, and the certified
    /// boxes are pairwise disjoint (distinct solutions).
    pub complete: bool,
}

impl Solutions {
    /// The certified real solutions (box centres, refined).
    pub fn real(&self) -> impl Iterator<Item = &Certificate> {
        self.endpoints
            .iter()
            .filter_map(|e| e.certificate.as_ref())
            .filter(|c| c.nature == Nature::Real)
    }
    /// Endpoints that are finite but not certified (singular, or the test failed), with
    /// [`PathEnd::Failed`] paths: what makes a set incomplete.
    pub fn uncertain(&self) -> impl Iterator<Item = &Endpoint> {
        self.endpoints.iter().filter(|e| {
            e.certificate.is_none() && !e.beyond_reals && !matches!(e.path.end, PathEnd::AtInfinity)
        })
    }
}

/// `H = F(x, h; a0 + t (a1 - a0))` between two parameter points, with the projective tracker.
fn parameter_homotopy<'a, S: PolySystem>(
    system: &'a S,
    chart: &'a Chart,
    from: &'a [C64],
    to: &[C64],
) -> ParameterHomotopy<'a, S> {
    ParameterHomotopy {
        system,
        chart,
        from,
        direction: direction(from, to),
        at: vec![C64::new(0.0, 0.0); from.len()],
    }
}

/// `to - from`.
fn direction(from: &[C64], to: &[C64]) -> Vec<C64> {
    to.iter().zip(from).map(|(t, a)| t - a).collect()
}

/// The projective tracker of parameter homotopies.
fn parameter_tracker<S: PolySystem>(system: &S, opts: &TrackOptions) -> Tracker {
    parameter_tracker_of(system.size() + system.structure().groups().len(), &[], opts)
}

/// The affine tracker of parameter homotopies: in the system's own coordinates a circle
/// equation's Jacobian row is `2c, 2s` alone, so its linear solves eliminate those rows first.
fn affine_tracker<S: PolySystem>(system: &S, opts: &TrackOptions) -> Tracker {
    parameter_tracker_of(system.size(), &affine_pairs(system), opts)
}

/// A tracker of parameter homotopies in `size` coordinates.
fn parameter_tracker_of(size: usize, pairs: &[PairRow], opts: &TrackOptions) -> Tracker {
    Tracker::with_pairs(
        size,
        pairs,
        TrackOptions {
            max_step: opts.max_parameter_step,
            ..*opts
        },
    )
}

/// Tracks `starts` (projective points on `chart`) from parameters `from` to `to` along the
/// straight segment, each end classified.
fn track_parameters<S: PolySystem>(
    system: &S,
    chart: &Chart,
    from: &[C64],
    to: &[C64],
    starts: &[Vec<C64>],
    opts: &TrackOptions,
) -> Vec<Path> {
    let mut hom = parameter_homotopy(system, chart, from, to);
    let mut tracker = parameter_tracker(system, opts);
    starts
        .iter()
        .map(|y0| tracked(system, &mut tracker, &mut hom, y0))
        .collect()
}

/// One path tracked from `y0` with its end classified in the system's terms.
fn tracked<S: PolySystem, H: Homotopy>(
    system: &S,
    tracker: &mut Tracker,
    hom: &mut H,
    y0: &[C64],
) -> Path {
    let mut path = tracker.track(hom, y0);
    path.end = classify(system, &path);
    path
}

/// For each certificate, whether its box meets another's (they may hold the same solution).
fn meeting(certificates: &[Option<&Certificate>]) -> Vec<bool> {
    let mut meets = vec![false; certificates.len()];
    for i in 0..certificates.len() {
        for j in 0..i {
            if let (Some(a), Some(b)) = (certificates[i], certificates[j])
                && a.meets(b)
            {
                meets[i] = true;
                meets[j] = true;
            }
        }
    }
    meets
}

/// The endpoint of a projectively tracked path, certified when regular.
fn endpoint<S: PolySystem>(system: &S, target: &[f64], path: Path) -> Endpoint {
    let x = affine(system, &path.x);
    let certificate = match path.end {
        PathEnd::Regular => certify(system, target, &x),
        _ => None,
    };
    let beyond_reals = certificate.is_none()
        && matches!(path.end, PathEnd::Regular | PathEnd::Singular { .. })
        && x.iter().enumerate().any(|(v, xv)| {
            system
                .real_bound(v)
                .is_some_and(|b| xv.norm() > BEYOND_REAL * b)
        });
    Endpoint {
        path,
        x,
        certificate,
        beyond_reals,
    }
}

/// Whether a point lies in the lower half of complex space: its first clearly non-real
/// coordinate has a negative imaginary part.
fn in_lower_half(x: &[C64]) -> bool {
    let scale = 1.0 + norm(x);
    x.iter()
        .find(|v| v.im.abs() > 1e-7 * scale)
        .is_some_and(|v| v.im < 0.0)
}

/// The mirror image of an upper certificate that holds `x` refined by Newton (at real
/// parameters `a`: the conjugate of its solution, alone in the mirrored box), if one does.
fn mirrored<S: PolySystem>(
    system: &S,
    a: &[f64],
    x: &[C64],
    upper: &[Option<Certificate>],
) -> Option<Certificate> {
    let refined = krawczyk::refine(system, a, x)?;
    upper.iter().flatten().find_map(|c| {
        let m = c.conjugate();
        (c.nature == Nature::NonReal && m.holds(&refined)).then_some(m)
    })
}

/// Every isolated solution of `F(x; a1) = 0` (real parameters), by the parameter homotopy from
/// `generic`, each regular one certified. `generic` must be of `system`
/// ([`GenericSolutions::check_system`]; another system's is an error).
pub fn solve_at<S: PolySystem>(
    system: &S,
    generic: &GenericSolutions,
    target: &[f64],
    opts: &TrackOptions,
) -> Result<Solutions, HomotopyError> {
    generic.check_system(system)?;
    let p = system.parameter_count();
    if target.len() != p {
        return Err(HomotopyError::Parameters {
            expected: p,
            got: target.len(),
        });
    }
    let to: Vec<C64> = target.iter().map(|t| C64::new(*t, 0.0)).collect();
    let from = &generic.parameters;
    let direction = direction(from, &to);
    let n = system.size();
    // The fast path first: each path in affine coordinates, its end certified. A path that
    // fails there (it may be going to infinity), an end not certified, or two ends in boxes that
    // meet (a path may have jumped onto another) are tracked again in projective space. The
    // paths are independent: in parallel (rayon), each ending the same whichever thread runs it.
    // At real parameters the system's coefficients are real (a `PolySystem` makes its constants
    // with `Scalar::real`), so solutions come in conjugate pairs and the mirror image of a box
    // proved to hold one solution holds exactly one too, its conjugate. The ends in the upper
    // half (the first clearly non-real coordinate with a positive imaginary part) and the
    // nearly real ones are certified as soon as their paths end (in the same parallel task);
    // an end in the lower half takes the mirror of an upper certificate when, refined by
    // Newton, it lies in that mirror, and is certified itself otherwise.
    let (ends, upper): (Vec<Option<Path>>, Vec<Option<Certificate>>) = generic
        .solutions
        .par_iter()
        .map_init(
            || {
                (
                    AffineHomotopy::new(system, from, &direction),
                    affine_tracker(system, opts),
                )
            },
            |(fast_hom, fast), y0| {
                let path = fast.track_direct(fast_hom, &affine(system, y0));
                if path.end != PathEnd::Regular {
                    return (None, None);
                }
                let certificate = if in_lower_half(&path.x) {
                    None
                } else {
                    certify(system, target, &path.x)
                };
                (Some(path), certificate)
            },
        )
        .unzip();
    let lower: Vec<Option<Certificate>> = ends
        .par_iter()
        .map(|e| match e {
            Some(path) if in_lower_half(&path.x) => mirrored(system, target, &path.x, &upper)
                .or_else(|| certify(system, target, &path.x)),
            _ => None,
        })
        .collect();
    let mut quick: Vec<Option<Endpoint>> = ends
        .into_iter()
        .zip(upper.into_iter().zip(lower))
        .map(|(e, (up, low))| {
            let path = e?;
            let certificate = Some(up.or(low)?);
            let y = generic
                .chart
                .lift(system.structure().groups(), &path.x, n)?;
            Some(Endpoint {
                x: path.x,
                path: Path { x: y, ..path },
                certificate,
                beyond_reals: false,
            })
        })
        .collect();
    let quick_boxes: Vec<Option<&Certificate>> = quick
        .iter()
        .map(|q| q.as_ref().and_then(|e| e.certificate.as_ref()))
        .collect();
    let meets = meeting(&quick_boxes);
    let mut hom = parameter_homotopy(system, &generic.chart, from, &to);
    let mut tracker = parameter_tracker(system, opts);
    let endpoints: Vec<Endpoint> = quick
        .iter_mut()
        .zip(&generic.solutions)
        .zip(meets)
        .map(|((q, y0), met)| match q.take() {
            Some(e) if !met => e,
            _ => endpoint(system, target, tracked(system, &mut tracker, &mut hom, y0)),
        })
        .collect();
    let boxes: Vec<Option<&Certificate>> =
        endpoints.iter().map(|e| e.certificate.as_ref()).collect();
    // Where every variable is bounded at real solutions, every generic solution is finite and
    // so, but for a set of targets of measure zero, is every solution at the target: a path
    // that ends at infinity there may have lost a real one (found on `paper-spatial`, joint 4,
    // at (-0.99, -3.61, 0.5): one of 6 paths ran off to 1e7 and a real rest went missing while
    // the set said complete; 1e-2 away all 6 end finite). Such a set is not complete.
    let bounded = bounded(system);
    let complete = generic.is_complete()
        && !meeting(&boxes).contains(&true)
        && endpoints.iter().all(|e| match e.path.end {
            PathEnd::Regular => e.certificate.is_some() || e.beyond_reals,
            PathEnd::Singular { .. } => e.beyond_reals,
            PathEnd::AtInfinity => !bounded,
            PathEnd::Failed => false,
        });
    Ok(Solutions {
        endpoints,
        complete,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `a x^2 + x - 1 = 0`, homogenised `a x^2 + x h - h^2`: two roots for `a != 0`; at
    /// `a = 0` one is `x = 1` and the other has gone to infinity.
    struct Quadratic {
        structure: Structure,
    }

    impl Quadratic {
        fn new() -> Quadratic {
            Quadratic {
                structure: Structure::new(vec![vec![0]], vec![vec![2]]).unwrap(),
            }
        }
    }

    impl PolySystem for Quadratic {
        type BoxMemo = ();
        fn size(&self) -> usize {
            1
        }
        fn parameter_count(&self) -> usize {
            1
        }
        fn structure(&self) -> &Structure {
            &self.structure
        }
        fn evaluate<T: Scalar>(
            &self,
            x: &[T],
            h: &[T],
            a: &[T],
            f: &mut [T],
            jac: Option<&mut [T]>,
        ) {
            let (x, h, a) = (x[0], h[0], a[0]);
            f[0] = a * x * x + x * h - h * h;
            if let Some(j) = jac {
                j[0] = a * x.scale(2.0) + h;
                j[1] = x - h.scale(2.0);
            }
        }
        fn parameter_derivative<T: Scalar>(
            &self,
            x: &[T],
            _h: &[T],
            _a: &[T],
            da: &[T],
            out: &mut [T],
        ) {
            out[0] = da[0] * x[0] * x[0];
        }
    }

    #[test]
    fn a_root_going_to_infinity_is_tracked_again_projectively() {
        let system = Quadratic::new();
        let opts = TrackOptions::default();
        let generic = GenericSolutions::new(&system, 7, &opts).unwrap();
        assert_eq!(generic.count(), 2);
        assert!(generic.is_complete());
        // a = 0.25: roots (-1 +- sqrt 2) / 0.5, both finite and real: the fast path.
        let s = solve_at(&system, &generic, &[0.25], &opts).unwrap();
        assert!(s.complete);
        let mut roots: Vec<f64> = s.real().map(|c| c.center[0].re).collect();
        roots.sort_by(f64::total_cmp);
        let r = 2.0f64.sqrt();
        assert!((roots[0] - (-1.0 - r) / 0.5).abs() < 1e-12, "{roots:?}");
        assert!((roots[1] - (-1.0 + r) / 0.5).abs() < 1e-12, "{roots:?}");
        // a = 0: the affine path of the second root diverges; the projective one ends at
        // infinity, and the count (one real root, x = 1) is complete.
        let s = solve_at(&system, &generic, &[0.0], &opts).unwrap();
        assert!(s.complete);
        let ends: Vec<PathEnd> = s.endpoints.iter().map(|e| e.path.end).collect();
        assert!(ends.contains(&PathEnd::AtInfinity), "{ends:?}");
        let real: Vec<f64> = s.real().map(|c| c.center[0].re).collect();
        assert_eq!(real.len(), 1);
        assert!((real[0] - 1.0).abs() < 1e-14);
    }

    /// `-x^2 + x - 1 = 0` (a = -1): the conjugate roots `(1 +- i sqrt 3) / 2`. The lower one
    /// takes the mirror of the upper one's certificate.
    #[test]
    fn a_lower_root_takes_the_mirror_of_the_upper_certificate() {
        let system = Quadratic::new();
        let opts = TrackOptions::default();
        let generic = GenericSolutions::new(&system, 7, &opts).unwrap();
        let s = solve_at(&system, &generic, &[-1.0], &opts).unwrap();
        assert!(s.complete);
        let certs: Vec<&Certificate> = s
            .endpoints
            .iter()
            .map(|e| e.certificate.as_ref().unwrap())
            .collect();
        assert!(certs.iter().all(|c| c.nature == Nature::NonReal));
        assert_eq!(s.real().count(), 0);
        let root = |sign: f64| C64::new(0.5, sign * 3f64.sqrt() / 2.0);
        let (up, down) = (root(1.0), root(-1.0));
        assert!(
            !in_lower_half(&[up])
                && in_lower_half(&[down])
                && !in_lower_half(&[C64::new(2.0, 1e-12)])
        );
        let upper = certs
            .iter()
            .find(|c| c.holds(&[up]))
            .copied()
            .unwrap()
            .clone();
        assert!(upper.conjugate().holds(&[down]) && !upper.holds(&[down]));
        let m = mirrored(&system, &[-1.0], &[down], &[Some(upper.clone()), None]).unwrap();
        assert_eq!(m, upper.conjugate());
        // The upper root itself is not in the mirror of its own box.
        assert!(mirrored(&system, &[-1.0], &[up], &[Some(upper)]).is_none());
    }

    /// A solve that missed a solution is not complete by itself, and another seed's solve,
    /// carried to its parameters, joins the missing one (and reaches every solution).
    #[test]
    fn a_further_solve_joins_what_the_first_missed() {
        let system = Quadratic::new();
        let opts = TrackOptions::default();
        let mut g = GenericSolutions::solve(&system, 3, &opts).unwrap();
        let whole = g.count();
        assert_eq!(whole, 2);
        let lost = g.solutions.pop().unwrap();
        g.first = g.solutions.len();
        let other = GenericSolutions::solve(&system, 4, &opts).unwrap();
        assert_eq!(g.join(&system, &other, &opts), Some(whole));
        assert_eq!(g.count(), whole);
        assert!(g.solutions.iter().any(|y| same_point(y, &lost)));
        assert_eq!(
            g.covering(),
            0,
            "the first solve does not cover the joined set"
        );
        g.others.push(Some(whole));
        // One solve (the further one) covers the set: not yet the two the set needs.
        assert!(!g.is_complete());
        let third = GenericSolutions::solve(&system, 5, &opts).unwrap();
        let reached = g.join(&system, &third, &opts);
        g.others.push(reached);
        assert!(g.is_complete());
        // Through `new`, a system's set is checked by a second solve.
        assert_eq!(
            GenericSolutions::new(&system, 3, &opts)
                .unwrap()
                .independent_counts(),
            [Some(whole)]
        );
    }

    #[test]
    fn lifting_onto_the_chart_inverts_the_affine_view() {
        let system = Quadratic::new();
        let generic = GenericSolutions::new(&system, 3, &TrackOptions::default()).unwrap();
        let x = [C64::new(0.3, -1.7)];
        let y = generic
            .chart
            .lift(system.structure().groups(), &x, 1)
            .unwrap();
        let (r, r0) = &generic.chart.rows[0];
        assert!((r[0] * y[0] + r0 * y[1] - C64::new(1.0, 0.0)).norm() < 1e-14);
        assert!((affine(&system, &y)[0] - x[0]).norm() < 1e-14);
    }
}
