//! # freeswing-polyroot
//!
//! The method of English & Maciejewski's Section 2 that *guarantees* all solutions: every
//! zero-torque inverse-kinematic configuration of a planar three-link arm with centres of mass on
//! its link lines, from the real roots of a degree-6 polynomial in `c1 = cos(psi_1)` (eq. 15).
//!
//! * [`Poly`] and [`real_roots`]: low-degree polynomials and all their real roots in an interval,
//!   isolated by the derivative recursion with certified signs (multiple roots and unresolvable
//!   clusters reported with their multiplicity).
//! * [`PlanarArm`]: eligibility from a general chain, pseudomasses (eqs. 16-19), the polynomial,
//!   and [`PlanarArm::solve`] / [`PlanarArm::count`].
//! * [`sweep`]: an independent brute-force solver (dense sampling of `psi_1`, two-link inverse
//!   kinematics in closed form, sign changes of the failed joint's torque from the general gravity
//!   model), used to check the polynomial method.

mod planar;
mod poly;
mod roots;
pub mod sweep;

pub use planar::{Counts, PlanarArm, PlanarError, PlanarSolution, SolutionSet};
pub use poly::{MAX_DEGREE, Poly};
pub use roots::{
    DEFAULT_TOLERANCE, Root, RootError, Roots, real_roots, real_roots_with_bound,
    real_roots_with_tolerance,
};
