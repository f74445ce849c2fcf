//! # freeswing-polyroot
//!
//! The method of English & Maciejewski's Section 2 that *guarantees* all solutions: every
//! zero-torque inverse-kinematic configuration of a planar three-link arm with centres of mass on
//! its link lines, from the real roots of a degree-6 polynomial in `c1 = cos(psi_1)` (eq. 15).
//!
//! * [`Poly`] and [`real_roots`]: low-degree polynomials and all their real roots in an interval,
//!   isolated by the derivative recursion with certified signs (multiple roots and unresolvable
//!   clusters reported with their multiplicity).
//! * [`PlanarArm`]: eligibility from a general chain and the paper's parameters; pseudomasses
//!   (eqs. 16-19).
//! * [`PlanarFailure`]: the method for one [`freeswing_model::Failure`]: the polynomial,
//!   [`PlanarFailure::solve`] and the allocation-free [`PlanarFailure::count`].
//!
//! The polynomial and root-isolation modules ([`Poly`], [`real_roots`]) know nothing of robots;
//! only the planar module reads a chain. An independent brute-force sweep that checks the method
//! lives in the tests (`tests/support/sweep.rs`), with the gravity crate as a test dependency
//! only.

pub mod homotopy;
pub mod interval_search;
mod planar;
mod poly;
mod roots;
mod zero_torque;

pub use planar::{Counts, PlanarArm, PlanarError, PlanarFailure, PlanarSolution, SolutionSet};
pub use poly::{DegreeOverflow, MAX_DEGREE, Poly};
pub use roots::{
    DEFAULT_TOLERANCE, Root, RootError, Roots, real_roots, real_roots_with_bound,
    real_roots_with_tolerance,
};
pub use zero_torque::{ChainMemo, ZeroTorqueError, ZeroTorqueSystem};
