//! # freeswing-rests
//!
//! Every rest of a failed arm whose tip reaches a point: the job the rest of freeswing grows on
//! (maps, region labels, traced boundaries' seeds, volumes). A rest is a configuration in which
//! the failed joint `K` is at rest under gravity, `tau_K(q) = 0` (eq. 1; the edges
//! `tau_K = +-T` of a partial failure's band), or pressed into one of its stops, with the tip
//! at the point (`f(q) = p`, eq. 4).
//!
//! * [`PointSolver`]: the one method policy every caller uses. It picks the paper's polynomial
//!   where it applies, else the certified methods on the rest equations in polynomial form
//!   (homotopy, the interval search), else the numeric solver, and says which answered and
//!   whether the answer is complete ([`PointSolutions`]).
//! * [`PlanarFailure`]: the paper's Section 2 method for planar three-link arms: the degree-6
//!   polynomial in `c1 = cos(psi_1)` (eq. 15) and its real roots, with pseudomasses
//!   (eqs. 16-19).
//! * [`ZeroTorqueSystem`]: the rest equations of any non-redundant arm as a square polynomial
//!   system in cosines and sines, for [`freeswing_polyroot::homotopy`] and
//!   [`freeswing_polyroot::interval_search`]; [`HomotopyFailure`] and [`IntervalFailure`] solve
//!   them at a point and turn the solutions back into rests.
//! * [`solve_zero_torque`]: damped Newton from seeded random starts, for any arm (redundant ones
//!   too), with [`continue_solution`] and [`continue_stop_rest`] to follow a rest along a path.
//! * [`Rest`]: one rest, whichever method found it.
//! * [`newton`] and [`starts`]: the minimum-norm Newton step and the random starting
//!   configurations the tracer and the volume sampler share.
//!
//! ```
//! use freeswing_model::{Failure, embedded};
//! use freeswing_rests::{Method, MethodChoice, PointSolver};
//! let arm = embedded::load("paper-spatial")?;
//! let failure = Failure::from_number(&arm, 2)?;
//! let solver = PointSolver::new(&failure, MethodChoice::Automatic, Default::default());
//! let found = solver.solve(&[1.2, 0.4, 0.9])?;
//! assert_eq!(found.method, Method::Homotopy);
//! assert!(found.complete);
//! assert_eq!(found.count(), 6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod certified;
mod error;
pub mod newton;
mod numeric;
mod planar;
mod rest;
mod small;
mod solver;
pub mod starts;
mod zero_torque;

pub use certified::{
    HomotopyFailure, HomotopySolve, IntervalFailure, IntervalUnavailable, Shortfall, Unavailable,
};
pub use error::{MAX_POINT_SCALE, RestsError};
pub use numeric::{
    MAX_CONTINUATION_STEPS, MAX_SOLVE_ITERATIONS, MAX_SOLVE_STARTS, NumericSolve, Segment,
    SolveOptions, check_point, continue_solution, continue_stop_rest, record_rest,
    solve_zero_torque,
};
pub use planar::{Counts, PlanarArm, PlanarError, PlanarFailure, PlanarSolution, SolutionSet};
pub use rest::Rest;
pub use solver::{Answered, Method, MethodChoice, PointSolutions, PointSolver, Reach};
pub use zero_torque::{ChainMemo, ZeroTorqueError, ZeroTorqueSystem};
