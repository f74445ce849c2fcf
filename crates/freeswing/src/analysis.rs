//! The calls that combine layers: a map with its default grid, a trace with its regions, a solve
//! at a point by the method the one policy chooses.

use crate::error::Error;
use freeswing_model::Failure;
use freeswing_polyroot::PlanarFailure;
use freeswing_regions::{
    Grid, MethodChoice, PointSolutions, PointSolver, RegionOptions, Regions, SolutionMap,
    solution_map,
};
use freeswing_trace::{Plane, SolveOptions, Trace, TraceOptions, trace};

/// Every rest configuration of `failure` reaching `point` (x, y for planar arms; x, y, z for
/// spatial ones), by the polynomial method where it applies and the numeric solver otherwise
/// (`choice`); the answer says which method ran.
pub fn solve_at(
    failure: &Failure<'_>,
    point: &[f64],
    choice: MethodChoice,
    numeric: &SolveOptions,
) -> Result<PointSolutions, Error> {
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

/// The square of `cells` per side around the arm's base, 2 % wider than its reach.
pub fn default_map_grid(planar: &PlanarFailure<'_>, cells: usize) -> Result<Grid, Error> {
    let base = planar.arm().base();
    let r = planar.failure().chain().reach().unwrap_or(1.0) * 1.02;
    Ok(Grid::new(
        cells,
        [base[0] - r, base[0] + r, base[1] - r, base[1] + r],
    )?)
}

/// The solution-count map of a failure of a planar three-link arm by the polynomial method
/// (Figures 2 and 3). `progress` is called with the number of rows done, from worker threads.
///
/// ```
/// let arm = freeswing::load("paper-planar", &Default::default())?;
/// let failure = freeswing::Failure::from_number(&arm.chain, 2)?;
/// let opts = freeswing::MapOptions { cells: 40, extent: None };
/// let map = freeswing::map(&failure, &opts, &|_| {})?;
/// assert_eq!(map.stable.len(), 40);
/// # Ok::<(), freeswing::Error>(())
/// ```
pub fn map(
    failure: &Failure<'_>,
    opts: &MapOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<SolutionMap, Error> {
    let planar = PlanarFailure::new(failure)?;
    let grid = match opts.extent {
        Some(e) => Grid::new(opts.cells, e)?,
        None => default_map_grid(&planar, opts.cells)?,
    };
    Ok(solution_map(&planar, grid, progress)?)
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
/// labelled with their solution counts (Figure 9).
pub fn regions_of(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    opts: &RegionsOptions,
) -> Result<(Trace, Regions), Error> {
    let t = trace(failure, plane, &opts.trace)?;
    let r = freeswing_regions::classify(failure, &t, &opts.classify)?;
    Ok((t, r))
}
