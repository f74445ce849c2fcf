//! # freeswing-regions
//!
//! The post-failure workspace as regions of constant solution count: solution-count maps on grids
//! of cell centres by the polynomial method (the paper's Figures 2 and 3), computed in parallel
//! and deterministically; and the arrangement of traced boundaries and its labelled faces
//! (Figure 9), each face's count found at a sample point by `freeswing_rests::PointSolver`, the
//! one method policy every caller shares.
//!
//! ```
//! use freeswing_model::{Failure, embedded};
//! use freeswing_rests::PlanarFailure;
//! use freeswing_regions::{Grid, solution_map};
//! let arm = embedded::load("paper-planar")?;
//! let failure = Failure::from_number(&arm, 2)?;
//! let planar = PlanarFailure::new(&failure)?;
//! let grid = Grid::around_reach(20, arm.reach().unwrap_or(1.0))?;
//! let map = solution_map(&planar, grid, &|_, _| {})?;
//! assert_eq!(map.stable.len(), 20);
//! // Figure 3: stable counts 0, 2 and 4 only.
//! let h = map.stable_histogram();
//! assert!(h.iter().enumerate().all(|(c, &n)| n == 0 || c == 0 || c == 2 || c == 4));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod arrangement;
mod classify;
mod error;
mod grid;
mod map;

pub use classify::{
    Evidence, Piece, Region, RegionOptions, Regions, classify, classify_with_progress,
    slice_coordinates,
};
pub use error::{RegionsError, Unmappable};
pub use grid::{Grid, GridError, MAX_CELLS_PER_SIDE, MAX_EXTENT};
pub use map::{SolutionMap, numeric_map, solution_map};
