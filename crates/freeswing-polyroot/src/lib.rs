//! # freeswing-polyroot
//!
//! The robot-free mathematics under freeswing's rest solvers: nothing here knows an arm.
//!
//! * [`Poly`] and [`real_roots`]: low-degree polynomials and all their real roots in an interval,
//!   isolated by the derivative recursion with certified signs (multiple roots and unresolvable
//!   clusters reported with their multiplicity); the paper's eq. 15 is such a polynomial.
//! * [`homotopy`]: every isolated solution of a square polynomial system with parameters
//!   ([`homotopy::PolySystem`]), by a generic solve once and parameter homotopy per instance,
//!   each solution certified by Krawczyk's test in complex interval arithmetic.
//! * [`interval_search`]: every real solution of such a system in a bounded domain, by bisection
//!   and exclusion with outward-rounded intervals, each proved unique in its box.
//! * [`rng`]: the toolkit's one seeded random-number generator.
//!
//! The systems of a failed arm's rests, and the policy that picks a method for a point, are in
//! the `freeswing-rests` crate, which builds on this one.

pub mod homotopy;
pub mod interval_search;
mod poly;
pub mod rng;
mod roots;

pub use poly::{DegreeOverflow, MAX_DEGREE, Poly};
pub use roots::{
    DEFAULT_TOLERANCE, Root, RootError, Roots, real_roots, real_roots_with_bound,
    real_roots_with_tolerance, untrusted_around,
};
