//! # freeswing-regions
//!
//! The post-failure workspace as regions of constant solution count: solution-count maps on grids
//! of cell centres by the polynomial method (the paper's Figures 2 and 3), computed in parallel
//! and deterministically. The arrangement of traced boundaries and its labelled faces (Figure 9)
//! join here with the tracer.
//!
//! ```
//! use freeswing_regions::{Grid, solution_map};
//! let arm = freeswing_model::embedded::load("paper-planar").unwrap();
//! let planar = freeswing_polyroot::PlanarArm::from_chain(&arm).unwrap();
//! let grid = Grid::around_reach(20, arm.reach().unwrap()).unwrap();
//! let map = solution_map(&planar, arm.joint_number(2).unwrap(), grid, &|_| {}).unwrap();
//! assert_eq!(map.stable.len(), 20);
//! // Figure 3: stable counts 0, 2 and 4 only.
//! let h = map.stable_histogram();
//! assert!(h.iter().enumerate().all(|(c, &n)| n == 0 || c == 0 || c == 2 || c == 4));
//! ```

pub mod arrangement;
mod classify;
mod grid;
mod map;

pub use classify::{Evidence, Region, RegionOptions, Regions, classify};
pub use grid::{Grid, GridError, MAX_CELLS_PER_SIDE};
pub use map::{SolutionMap, solution_map};
