//! Interval arithmetic with outward rounding, real and rectangular complex: each operation
//! computes its bounds in round-to-nearest and widens them by one unit in the last place, which
//! encloses the exact result (round-to-nearest errs by at most half a unit).

use std::ops::{Add, Mul, Neg, Sub};

/// A closed real interval `[lo, hi]`, `lo <= hi`, both finite (an operation that overflows
/// gives an unbounded interval, which certifies nothing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    lo: f64,
    hi: f64,
}

impl Interval {
    /// The interval from `lo` to `hi` (swapped if given in the wrong order).
    pub fn new(lo: f64, hi: f64) -> Interval {
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Interval { lo: hi, hi: lo }
        }
    }
    /// The single number `v`.
    pub fn point(v: f64) -> Interval {
        Interval { lo: v, hi: v }
    }
    /// The interval `[m - r, m + r]` (rounded outward).
    pub fn around(m: f64, r: f64) -> Interval {
        let r = r.abs();
        Interval {
            lo: (m - r).next_down(),
            hi: (m + r).next_up(),
        }
    }
    /// The lower bound.
    pub fn lo(self) -> f64 {
        self.lo
    }
    /// The upper bound.
    pub fn hi(self) -> f64 {
        self.hi
    }
    /// `hi - lo` (rounded up).
    pub fn width(self) -> f64 {
        (self.hi - self.lo).next_up()
    }
    /// The largest absolute value in the interval.
    pub fn mag(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }
    /// Whether `self` lies strictly inside `other`.
    pub fn strictly_inside(self, other: Interval) -> bool {
        other.lo < self.lo && self.hi < other.hi
    }
    /// Whether the two intervals share a point.
    pub fn meets(self, other: Interval) -> bool {
        self.lo <= other.hi && other.lo <= self.hi
    }
    /// Whether `0` lies in the interval.
    pub fn contains_zero(self) -> bool {
        self.lo <= 0.0 && 0.0 <= self.hi
    }
    fn outward(lo: f64, hi: f64) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            return Interval {
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
            };
        }
        Interval {
            lo: lo.next_down(),
            hi: hi.next_up(),
        }
    }
}

impl Add for Interval {
    type Output = Interval;
    #[inline]
    fn add(self, o: Interval) -> Interval {
        Interval::outward(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Interval {
    type Output = Interval;
    #[inline]
    fn sub(self, o: Interval) -> Interval {
        Interval::outward(self.lo - o.hi, self.hi - o.lo)
    }
}

impl Neg for Interval {
    type Output = Interval;
    #[inline]
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Mul for Interval {
    type Output = Interval;
    #[inline]
    fn mul(self, o: Interval) -> Interval {
        if self.lo == self.hi && self.lo == 0.0 || o.lo == o.hi && o.lo == 0.0 {
            return Interval::point(0.0);
        }
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::outward(lo, hi)
    }
}

/// A rectangle `re + i im` of the complex plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CInterval {
    /// The real parts.
    pub re: Interval,
    /// The imaginary parts.
    pub im: Interval,
}

impl CInterval {
    /// The rectangle `re x im`.
    pub fn new(re: Interval, im: Interval) -> CInterval {
        CInterval { re, im }
    }
    /// Whether `self` lies strictly inside `other`.
    pub fn strictly_inside(self, other: CInterval) -> bool {
        self.re.strictly_inside(other.re) && self.im.strictly_inside(other.im)
    }
    /// Whether the rectangles share a point.
    pub fn meets(self, other: CInterval) -> bool {
        self.re.meets(other.re) && self.im.meets(other.im)
    }
}

impl Add for CInterval {
    type Output = CInterval;
    #[inline]
    fn add(self, o: CInterval) -> CInterval {
        CInterval::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for CInterval {
    type Output = CInterval;
    #[inline]
    fn sub(self, o: CInterval) -> CInterval {
        CInterval::new(self.re - o.re, self.im - o.im)
    }
}

impl Neg for CInterval {
    type Output = CInterval;
    #[inline]
    fn neg(self) -> CInterval {
        CInterval::new(-self.re, -self.im)
    }
}

impl Mul for CInterval {
    type Output = CInterval;
    #[inline]
    fn mul(self, o: CInterval) -> CInterval {
        CInterval::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl CInterval {
    /// `0`.
    pub fn real_zero() -> CInterval {
        CInterval::new(Interval::point(0.0), Interval::point(0.0))
    }
    /// `1`.
    pub fn real_one() -> CInterval {
        CInterval::new(Interval::point(1.0), Interval::point(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn operations_enclose_the_exact_results() {
        let a = Interval::new(-1.5, 2.0);
        let b = Interval::new(0.1, 0.3);
        let p = a * b;
        assert!(p.lo() <= -0.45 && p.hi() >= 0.6);
        let s = a - b;
        assert!(s.lo() <= -1.8 && s.hi() >= 1.9);
        // 0.1 + 0.2 is not 0.3 in floating point: the sum encloses the true 0.3 anyway.
        let t = Interval::point(0.1) + Interval::point(0.2);
        assert!(t.lo() <= 0.3 && 0.3 <= t.hi() && t.lo() < t.hi());
        let c = CInterval::new(Interval::point(1.0), Interval::point(2.0));
        let d = c * c; // (1 + 2i)^2 = -3 + 4i
        assert!(d.re.lo() <= -3.0 && d.re.hi() >= -3.0 && d.im.lo() <= 4.0 && d.im.hi() >= 4.0);
        assert!(Interval::point(1.0).strictly_inside(Interval::around(1.0, 1e-12)));
        assert!(!Interval::new(0.0, 1.0).strictly_inside(Interval::new(0.0, 2.0)));
    }
}
