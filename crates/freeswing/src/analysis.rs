//! The calls that combine layers: a map with its default grid, a trace with its regions, a solve
//! at a point by the method the one policy chooses.

use crate::error::Error;
use freeswing_model::Failure;
use freeswing_regions::{
    Grid, RegionOptions, Regions, SolutionMap, classify_with_progress, numeric_map, solution_map,
};
use freeswing_rests::PlanarFailure;
use freeswing_rests::SolveOptions;
use freeswing_rests::{Method, MethodChoice, PointSolutions, PointSolver};
use freeswing_trace::{Plane, ProgressFn, Trace, TraceOptions, trace_with_progress};

/// Every rest configuration of `failure` reaching `point` (x, y for planar arms; x, y, z for
/// spatial ones), by the polynomial method where it applies, else homotopy continuation where
/// it applies, else the numeric solver (`choice`, [`MethodChoice`]); the answer says which
/// method ran and whether its set is complete. The numeric options are checked whichever
/// method runs.
pub fn solve_at(
    failure: &Failure<'_>,
    point: &[f64],
    choice: MethodChoice,
    numeric: &SolveOptions,
) -> Result<PointSolutions, Error> {
    numeric.validate()?;
    Ok(PointSolver::new(failure, choice, numeric.clone()).solve(point)?)
}

/// Choices for [`map`].
#[derive(Clone, Debug, PartialEq)]
pub struct MapOptions {
    /// Cells per side.
    pub cells: usize,
    /// The mapped rectangle `[xmin, xmax, ymin, ymax]`; by default the square around the arm's
    /// base that holds its reach ([`default_map_grid`]).
    pub extent: Option<[f64; 4]>,
}

impl Default for MapOptions {
    fn default() -> Self {
        MapOptions {
            cells: 160,
            extent: None,
        }
    }
}

/// The square of `cells` per side around the arm's base (joint 1's origin), 2 % wider than its
/// reach.
pub fn default_map_grid(failure: &Failure<'_>, cells: usize) -> Result<Grid, Error> {
    let chain = failure.chain();
    let kin = freeswing_model::Kinematics::new(chain);
    let base = kin.joint_origins()[0];
    let r = chain.length_scale() * 1.02;
    Ok(Grid::new(
        cells,
        [base.x - r, base.x + r, base.y - r, base.y + r],
    )?)
}

/// The solution-count map of a failure of a planar three-link arm by the polynomial method
/// (Figures 2 and 3). `progress` is called with (rows done, rows in all), from worker threads.
///
/// ```
/// let arm = freeswing::load("paper-planar", &Default::default())?;
/// let failure = freeswing::Failure::from_number(&arm.chain, 2)?;
/// let opts = freeswing::MapOptions { cells: 40, extent: None };
/// let map = freeswing::map(&failure, &opts, &|_, _| {})?;
/// assert_eq!(map.stable.len(), 40);
/// # Ok::<(), freeswing::Error>(())
/// ```
pub fn map(
    failure: &Failure<'_>,
    opts: &MapOptions,
    progress: &ProgressFn<'_>,
) -> Result<SolutionMap, Error> {
    let planar = PlanarFailure::new(failure)?;
    let grid = match opts.extent {
        Some(e) => Grid::new(opts.cells, e)?,
        None => default_map_grid(failure, opts.cells)?,
    };
    Ok(solution_map(&planar, grid, progress)?)
}

/// Numeric starts per cell (per torque level and per stop) of a map by the numeric solver: fewer
/// than a single solve's default, since neighbouring cells check one another by eye.
pub const MAP_STARTS: usize = 32;

/// The solution-count map of `failure` over `grid` by the method `choice` picks: for
/// [`MethodChoice::Automatic`] the paper's polynomial where it applies ([`map`]), else the
/// numeric solver from `numeric`'s seeded starts at every cell centre (its counts are what the
/// starts find). Either way a map is of a planar arm in its plane and not redundant; other arms
/// are refused (trace a slice and count regions). A joint locked at a value
/// ([`freeswing_model::FailureMode::LockedAt`]) is mapped by `choice`'s method for its
/// configurations (homotopy for a planar three-joint arm; every one held, so its stable counts
/// are its counts).
/// Returns the map and the method that ran.
///
/// ```
/// use freeswing::{Failure, Grid, MethodChoice, count_map, load};
/// let arm = load("paper-planar-spring", &Default::default())?;
/// let failure = Failure::from_number(&arm.chain, 2)?;
/// let grid = Grid::new(8, [-3.0, 3.0, -3.0, 3.0])?;
/// let (map, method) =
///     count_map(&failure, grid, MethodChoice::Automatic, &Default::default(), &|_, _| {})?;
/// assert_eq!(map.stable.len(), 8);
/// assert_eq!(method.as_str(), "numeric"); // a spring on the failed joint: no polynomial
/// # Ok::<(), freeswing::Error>(())
/// ```
pub fn count_map(
    failure: &Failure<'_>,
    grid: Grid,
    choice: MethodChoice,
    numeric: &SolveOptions,
    progress: &ProgressFn<'_>,
) -> Result<(SolutionMap, Method), Error> {
    if let freeswing_model::FailureMode::LockedAt(_) = failure.mode() {
        // The locked arm's configurations (held as on a stop): homotopy where the arm is square.
        let solver = PointSolver::new(failure, choice, numeric.clone());
        let method = solver.method();
        return Ok((numeric_map(&solver, grid, progress)?, method));
    }
    if choice == MethodChoice::Automatic
        && let Ok(planar) = PlanarFailure::new(failure)
    {
        return Ok((solution_map(&planar, grid, progress)?, Method::Polynomial));
    }
    numeric.validate()?;
    let solver = PointSolver::new(failure, MethodChoice::Numeric, numeric.clone());
    Ok((numeric_map(&solver, grid, progress)?, Method::Numeric))
}

/// The gravity torques of many configurations at once: `qs` holds configurations of
/// `chain.dof()` values one after another (a row-major `(N, dof)` array), the result the torques
/// in the same layout (eqs. 22-23, [`freeswing_gravity::GravityTorques`]). Rows are shared among
/// threads (rayon), each with its own evaluator. Errors for a length that is not a whole number
/// of rows and for a row that is not a configuration (a value not finite).
///
/// ```
/// let arm = freeswing::load("paper-planar", &Default::default())?;
/// let g = freeswing::gravity_rows(&arm.chain, &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0])?;
/// assert_eq!(g.len(), 6);
/// assert!((g[2] - 9.81 * 0.5).abs() < 1e-12);
/// # Ok::<(), freeswing::Error>(())
/// ```
pub fn gravity_rows(chain: &freeswing_model::Chain, qs: &[f64]) -> Result<Vec<f64>, Error> {
    use rayon::prelude::*;
    let n = chain.dof();
    if n == 0 || !qs.len().is_multiple_of(n) {
        // The last row is short.
        return Err(freeswing_model::ModelError::JointCount {
            expected: n,
            got: qs.len() % n.max(1),
        }
        .into());
    }
    let mut out = vec![0.0; qs.len()];
    // Rows per task: enough to amortise the evaluator, few enough to share among threads.
    const ROWS: usize = 4096;
    out.par_chunks_mut(ROWS * n)
        .zip(qs.par_chunks(ROWS * n))
        .try_for_each(|(o, q)| -> Result<(), Error> {
            let mut eval = freeswing_gravity::GravityTorques::new(chain);
            for (orow, qrow) in o.chunks_exact_mut(n).zip(q.chunks_exact(n)) {
                orow.copy_from_slice(eval.torques(qrow)?);
            }
            Ok(())
        })?;
    Ok(out)
}

/// Choices for [`regions_of`]: the trace's and the classifier's.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RegionsOptions {
    /// The tracer's choices.
    pub trace: TraceOptions,
    /// The classifier's choices.
    pub classify: RegionOptions,
}

/// The boundary curves of `failure` (in `plane` for a spatial arm) and the regions between them,
/// labelled with their solution counts (Figure 9). Only the kinds of curve that bound the regions
/// (`opts.classify.kinds`) are traced; `opts.trace.kinds` is not used. `progress` is called with
/// (steps done, steps in all) of the current stage, `Stage::Trace` then `Stage::Count`.
pub fn regions_of(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    opts: &RegionsOptions,
    progress: &(dyn Fn(Stage, usize, usize) + Sync),
) -> Result<(Trace, Regions), Error> {
    // Only the kinds of curve that bound regions are traced.
    let traced = TraceOptions {
        kinds: opts.classify.kinds.clone(),
        ..opts.trace.clone()
    };
    let t = trace_with_progress(failure, plane, &traced, &|done, total| {
        progress(Stage::Trace, done, total)
    })?;
    let r = classify_with_progress(failure, &t, &opts.classify, &|done, total| {
        progress(Stage::Count, done, total)
    })?;
    Ok((t, r))
}

/// The stages of a long computation, for progress reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Tracing the boundary curves.
    Trace,
    /// Counting the rest configurations of each region.
    Count,
}

impl Stage {
    /// `"trace"` or `"count"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Stage::Trace => "trace",
            Stage::Count => "count",
        }
    }
}

/// The healthy arm's workspace of a planar arm: the annulus its links sweep about joint 1. Exact
/// for revolute joints without limits; for others the outer circle is the reach bound and the
/// annulus an outer bound of the workspace.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Annulus {
    /// Joint 1's position in the base frame (x, y).
    pub centre: [f64; 2],
    /// Inner radius (0 when the arm can fold back onto joint 1).
    pub inner: f64,
    /// Outer radius.
    pub outer: f64,
    /// Whether it is the workspace itself rather than a bound of it.
    pub exact: bool,
}

impl Annulus {
    /// Its area, m^2.
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * (self.outer * self.outer - self.inner * self.inner)
    }
}

/// The healthy workspace of a planar arm ([`Annulus`]); `None` for a spatial arm or an unlimited
/// prismatic joint.
pub fn healthy_annulus(chain: &freeswing_model::Chain) -> Option<Annulus> {
    use freeswing_model::JointKind;
    if !chain.is_planar() {
        return None;
    }
    let reach = chain.reach()?;
    let kin = freeswing_model::Kinematics::new(chain);
    let o = kin.joint_origins();
    let exact = chain
        .joints()
        .iter()
        .all(|j| j.kind() == JointKind::Revolute && j.limits().is_none());
    let ends = o.iter().skip(1).chain(std::iter::once(kin.tip()));
    let lengths: Vec<f64> = o.iter().zip(ends).map(|(a, b)| (b - a).norm()).collect();
    let outer: f64 = lengths.iter().sum();
    let longest = lengths.iter().copied().fold(0.0, f64::max);
    Some(Annulus {
        centre: [o[0].x, o[0].y],
        inner: if exact {
            (2.0 * longest - outer).max(0.0)
        } else {
            0.0
        },
        outer: if exact { outer } else { reach },
        exact,
    })
}
