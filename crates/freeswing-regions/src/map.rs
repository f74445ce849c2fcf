//! Solution-count maps: the numbers of stable and of all rest configurations (free and, with
//! limits in force, on a stop) at every cell centre of a grid, by the polynomial method (the
//! paper's Figures 2 and 3) or by the numeric solver.

use crate::error::{RegionsError, Unmappable};
use crate::grid::Grid;
use freeswing_model::{JacobianRows, JointIndex};
use freeswing_rests::{Method, PointSolver};
use freeswing_rests::{PlanarError, PlanarFailure};
use freeswing_trace::ProgressFn;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Counts at every cell of a grid, rows bottom to top.
#[derive(Clone, Debug, PartialEq)]
pub struct SolutionMap {
    /// The grid.
    pub grid: Grid,
    /// The failed joint.
    pub failed_joint: JointIndex,
    /// Stable solutions per cell, `stable[row][column]`.
    pub stable: Vec<Vec<u8>>,
    /// All solutions per cell.
    pub all: Vec<Vec<u8>>,
    /// Cells with infinitely many solutions.
    pub infinite: Vec<(usize, usize)>,
    /// Cells whose count a certified method (homotopy, the interval search) could not show
    /// complete, `(row, column)`: the polynomial method always is, and the numeric solver never
    /// claims to be.
    pub incomplete: Vec<(usize, usize)>,
}

impl SolutionMap {
    /// How many cells hold each stable count: `histogram[c]` cells have `c` stable solutions.
    pub fn stable_histogram(&self) -> Vec<usize> {
        histogram(&self.stable)
    }
    /// How many cells hold each count of all solutions.
    pub fn all_histogram(&self) -> Vec<usize> {
        histogram(&self.all)
    }
}

fn histogram(rows: &[Vec<u8>]) -> Vec<usize> {
    let mut h = Vec::new();
    for &c in rows.iter().flatten() {
        let c = c as usize;
        if h.len() <= c {
            h.resize(c + 1, 0);
        }
        h[c] += 1;
    }
    h
}

/// One row of counts: stable, all.
type CountRow = (Vec<u8>, Vec<u8>);

/// One row of a map: stable counts, all counts, columns with infinitely many solutions.
type Row = (Vec<u8>, Vec<u8>, Vec<usize>);

/// The solution-count map of a failure of a planar arm over `grid`, by the polynomial method, rows
/// in parallel (rayon). Deterministic: each cell is computed on its own. `progress` is called
/// with (rows done, rows in all), from the worker threads.
pub fn solution_map(
    arm: &PlanarFailure<'_>,
    grid: Grid,
    progress: &ProgressFn<'_>,
) -> Result<SolutionMap, PlanarError> {
    let done = AtomicUsize::new(0);
    let rows: Vec<Result<Row, PlanarError>> = (0..grid.n())
        .into_par_iter()
        .map(|j| {
            // Reported before each row too, so that a caller stopping the work (by unwinding
            // from `progress`) stops it before the next row, not after every row has run.
            progress(done.load(Ordering::Relaxed), grid.n());
            let y = grid.y(j);
            let mut stable = Vec::with_capacity(grid.n());
            let mut all = Vec::with_capacity(grid.n());
            let mut inf = Vec::new();
            for i in 0..grid.n() {
                let c = arm.count([grid.x(i), y])?;
                if c.infinite {
                    inf.push(i);
                }
                stable.push(u8::try_from(c.stable).unwrap_or(u8::MAX));
                all.push(u8::try_from(c.all).unwrap_or(u8::MAX));
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, grid.n());
            Ok((stable, all, inf))
        })
        .collect();
    let mut map = SolutionMap {
        grid,
        failed_joint: arm.failure().joint(),
        stable: Vec::with_capacity(grid.n()),
        all: Vec::with_capacity(grid.n()),
        infinite: Vec::new(),
        incomplete: Vec::new(),
    };
    for (j, r) in rows.into_iter().enumerate() {
        let (s, a, inf) = r?;
        map.stable.push(s);
        map.all.push(a);
        map.infinite.extend(inf.into_iter().map(|i| (i, j)));
    }
    Ok(map)
}

/// The solution-count map of a failure of a planar arm over `grid` by `solver`'s method, rows in
/// parallel (a joint locked at a value: its configurations, held as on a stop). With the numeric
/// method each cell is solved from its own seeded starts (the
/// solver's seed plus the cell's index), so the map is deterministic; counts are what the starts
/// find, and a map of the polynomial method is [`solution_map`]'s, much faster. Refused: a task
/// other than the base x-y plane (spatial arms: trace a slice and count regions), and a
/// redundant arm (its rests reaching a point form a family, not a count).
pub fn numeric_map(
    solver: &PointSolver<'_>,
    grid: Grid,
    progress: &ProgressFn<'_>,
) -> Result<SolutionMap, RegionsError> {
    let failure = solver.failure();
    if failure.task() != JacobianRows::PlanarXY {
        return Err(RegionsError::NotMappable(Unmappable::Spatial));
    }
    let dof = failure.chain().dof();
    if dof != 3 {
        return Err(RegionsError::NotMappable(Unmappable::Joints { dof }));
    }
    let done = AtomicUsize::new(0);
    let n = grid.n();
    let rows: Vec<Result<(CountRow, Vec<usize>), RegionsError>> = (0..n)
        .into_par_iter()
        .map(|j| {
            progress(done.load(Ordering::Relaxed), n);
            let y = grid.y(j);
            let mut stable = Vec::with_capacity(n);
            let mut all = Vec::with_capacity(n);
            let mut incomplete = Vec::new();
            for i in 0..n {
                let seed = solver.seed().wrapping_add((j * n + i) as u64);
                let s = solver.solve_with_seed(&[grid.x(i), y], seed)?;
                stable.push(u8::try_from(s.stable_count()).unwrap_or(u8::MAX));
                all.push(u8::try_from(s.count()).unwrap_or(u8::MAX));
                if s.method != Method::Numeric && !s.complete {
                    incomplete.push(i);
                }
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, n);
            Ok(((stable, all), incomplete))
        })
        .collect();
    let mut map = SolutionMap {
        grid,
        failed_joint: failure.joint(),
        stable: Vec::with_capacity(n),
        all: Vec::with_capacity(n),
        infinite: Vec::new(),
        incomplete: Vec::new(),
    };
    for (j, r) in rows.into_iter().enumerate() {
        let ((s, a), incomplete) = r?;
        map.stable.push(s);
        map.all.push(a);
        map.incomplete
            .extend(incomplete.into_iter().map(|i| (j, i)));
    }
    Ok(map)
}
