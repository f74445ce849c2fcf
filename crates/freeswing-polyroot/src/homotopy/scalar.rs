//! The arithmetic a polynomial system is evaluated in: complex numbers for path tracking,
//! rectangular complex intervals for certification. One evaluation routine, generic over
//! [`Scalar`], serves both, so the system certified is the system tracked.

use super::interval::{CInterval, Interval};
use nalgebra::Complex;
use std::ops::{Add, Mul, Neg, Sub};

/// Complex numbers in double precision.
pub type C64 = Complex<f64>;

/// A commutative ring with the real constants embedded: all a polynomial needs.
pub trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// The real constant `v` (an interval type encloses it exactly).
    fn real(v: f64) -> Self;
    /// `0`.
    fn zero() -> Self {
        Self::real(0.0)
    }
    /// `1`.
    fn one() -> Self {
        Self::real(1.0)
    }
    /// `v * self` for a real constant.
    fn scale(self, v: f64) -> Self {
        Self::real(v) * self
    }
    /// Whether a product costs more than its floating-point operations (outward rounding, sign
    /// cases): constant matrices are then applied by their nonzero entries, else densely (which
    /// the compiler vectorises).
    const COSTLY_PRODUCTS: bool = false;
    /// `self * self` (an interval type gives the tighter range of a square: never below 0).
    fn square(self) -> Self {
        self * self
    }
}

impl Scalar for C64 {
    #[inline]
    fn real(v: f64) -> Self {
        Complex::new(v, 0.0)
    }
    #[inline]
    fn scale(self, v: f64) -> Self {
        Complex::new(self.re * v, self.im * v)
    }
}

impl Scalar for f64 {
    #[inline]
    fn real(v: f64) -> Self {
        v
    }
    #[inline]
    fn scale(self, v: f64) -> Self {
        self * v
    }
}

impl Scalar for Interval {
    const COSTLY_PRODUCTS: bool = true;
    #[inline]
    fn real(v: f64) -> Self {
        Interval::point(v)
    }
    #[inline]
    fn scale(self, v: f64) -> Self {
        self.times(v)
    }
    #[inline]
    fn square(self) -> Self {
        self.squared()
    }
}

impl Scalar for CInterval {
    const COSTLY_PRODUCTS: bool = true;
    #[inline]
    fn real(v: f64) -> Self {
        CInterval::new(Interval::point(v), Interval::point(0.0))
    }
    #[inline]
    fn scale(self, v: f64) -> Self {
        CInterval::new(self.re.times(v), self.im.times(v))
    }
}
