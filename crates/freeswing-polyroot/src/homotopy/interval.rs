//! Interval arithmetic with outward rounding, real and rectangular complex: each operation
//! computes its bounds in round-to-nearest and widens them by one or two units in the last place,
//! which encloses the exact result (round-to-nearest errs by at most half a unit).

use super::scalar::C64;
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
    /// `[lo - r, hi + r]` (rounded outward) for `r >= 0`.
    pub fn widened(self, r: f64) -> Interval {
        Interval::outward(self.lo - r.abs(), self.hi + r.abs())
    }
    /// The lower bound.
    pub fn lo(self) -> f64 {
        self.lo
    }
    /// The upper bound.
    pub fn hi(self) -> f64 {
        self.hi
    }
    /// `(lo + hi) / 2` (rounded to nearest; inside the interval).
    pub fn mid(self) -> f64 {
        0.5 * self.lo + 0.5 * self.hi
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
    /// `v * self` for a number `v`: two products, ordered by the sign of `v` (zero times
    /// anything is zero, as in the product of intervals).
    #[inline]
    pub fn times(self, v: f64) -> Interval {
        if v > 0.0 {
            Interval::outward(v * self.lo, v * self.hi)
        } else if v < 0.0 {
            Interval::outward(v * self.hi, v * self.lo)
        } else if v == 0.0 {
            Interval::point(0.0)
        } else {
            Interval::outward(f64::NAN, f64::NAN)
        }
    }
    /// `{x^2 : x in self}` (rounded outward, never below 0): tighter than `self * self` for an
    /// interval holding zero, whose product bound is `lo * hi < 0`.
    #[inline]
    pub fn squared(self) -> Interval {
        if self.lo == 0.0 && self.hi == 0.0 {
            return Interval::point(0.0);
        }
        let (a, b) = (self.lo * self.lo, self.hi * self.hi);
        let r = if self.lo >= 0.0 {
            Interval::outward(a, b)
        } else if self.hi <= 0.0 {
            Interval::outward(b, a)
        } else if a.is_nan() || b.is_nan() {
            Interval::outward(f64::NAN, f64::NAN)
        } else {
            Interval::outward(0.0, a.max(b))
        };
        Interval {
            lo: r.lo.max(0.0),
            hi: r.hi,
        }
    }
    /// Bounds computed in round-to-nearest, widened to enclose the exact ones: each moves by
    /// `|x| 2^-52 + 2^-1074`, more than the half unit in the last place a rounding can err by,
    /// so that the result is at least the neighbouring float (`next_down`/`next_up`, which this
    /// replaces: four operations and no branches instead of a dozen with several). A NaN bound
    /// (or an infinity met from the wrong side) gives the unbounded interval.
    #[inline]
    fn outward(lo: f64, hi: f64) -> Interval {
        const SMALLEST: f64 = f64::from_bits(1); // 2^-1074
        let lo = lo - (lo.abs() * f64::EPSILON + SMALLEST);
        let hi = hi + (hi.abs() * f64::EPSILON + SMALLEST);
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Interval {
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
            }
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
    /// By the signs of the bounds (two products unless both straddle zero; a NaN bound falls
    /// through to a product that is NaN, and the outward rounding makes it unbounded).
    #[inline]
    fn mul(self, o: Interval) -> Interval {
        if self.lo == self.hi && self.lo == 0.0 || o.lo == o.hi && o.lo == 0.0 {
            return Interval::point(0.0);
        }
        let (a, b, c, d) = (self.lo, self.hi, o.lo, o.hi);
        let (lo, hi) = if a >= 0.0 {
            if c >= 0.0 {
                (a * c, b * d)
            } else if d <= 0.0 {
                (b * c, a * d)
            } else {
                (b * c, b * d)
            }
        } else if b <= 0.0 {
            if c >= 0.0 {
                (a * d, b * c)
            } else if d <= 0.0 {
                (b * d, a * c)
            } else {
                (a * d, a * c)
            }
        } else if c >= 0.0 {
            (a * d, b * d)
        } else if d <= 0.0 {
            (b * c, a * c)
        } else {
            let (p, q, r, s) = (a * d, b * c, a * c, b * d);
            // Either product may be NaN (an infinite bound times zero): then the bound is.
            (
                if p.is_nan() || q.is_nan() {
                    f64::NAN
                } else {
                    p.min(q)
                },
                if r.is_nan() || s.is_nan() {
                    f64::NAN
                } else {
                    r.max(s)
                },
            )
        };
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
    /// `y * self` for a complex number `y` (products of numbers and intervals, half the work of
    /// a product of two rectangles).
    #[inline]
    pub fn times(self, y: C64) -> CInterval {
        CInterval::new(
            self.re.times(y.re) - self.im.times(y.im),
            self.im.times(y.re) + self.re.times(y.im),
        )
    }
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

    #[test]
    fn squares_enclose_every_square_and_never_go_below_zero() {
        for (lo, hi) in [
            (-1.5, 2.0),
            (-3.0, 0.5),
            (0.25, 0.5),
            (-0.5, -0.25),
            (0.0, 0.0),
        ] {
            let sq = Interval::new(lo, hi).squared();
            assert!(sq.lo() >= 0.0, "{lo} {hi}: {sq:?}");
            for i in 0..=100 {
                let x: f64 = lo + (hi - lo) * f64::from(i) / 100.0;
                assert!(sq.lo() <= x * x && x * x <= sq.hi(), "{x}: {sq:?}");
            }
            // No wider than the product, and tighter where the interval holds zero.
            let p = Interval::new(lo, hi) * Interval::new(lo, hi);
            assert!(p.lo() <= sq.lo() && sq.hi() <= p.hi());
        }
        assert_eq!(Interval::new(-1.0, 2.0).squared().lo(), 0.0);
        assert!(Interval::new(-1.0, f64::NAN).squared().hi().is_infinite());
    }

    #[test]
    fn outward_rounding_encloses_the_exact_sum_and_product() {
        // The exact result is the rounded one plus its error, found exactly (Knuth's two-sum,
        // the fused multiply-add for products): the widened bounds must lie beyond it, across
        // magnitudes from subnormal to huge, powers of two included.
        let mut rng = crate::rng::SplitMix64::new(1);
        let mut next = || {
            let state = rng.next_u64();
            let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64;
            let exponent = ((state >> 3) % 600) as i32 - 300;
            let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
            match state % 7 {
                0 => sign * 2f64.powi(exponent),
                1 => sign * f64::from_bits(state % 4096),
                _ => sign * (1.0 + mantissa) * 2f64.powi(exponent),
            }
        };
        for _ in 0..20_000 {
            let (a, b) = (next(), next());
            let sum = Interval::point(a) + Interval::point(b);
            let s = a + b;
            let bb = s - a;
            let err = (a - (s - bb)) + (b - bb);
            assert!(sum.lo() - s <= err && err <= sum.hi() - s, "{a:e} + {b:e}");
            assert!(sum.lo() < s || s == f64::NEG_INFINITY);
            let product = Interval::point(a) * Interval::point(b);
            let p = a * b;
            if p.is_finite() && p.abs() > 1e-290 {
                let err = a.mul_add(b, -p);
                assert!(
                    product.lo() - p <= err && err <= product.hi() - p,
                    "{a:e} * {b:e}"
                );
            } else {
                assert!(product.lo() <= p && p <= product.hi(), "{a:e} * {b:e}");
            }
        }
    }

    #[test]
    fn products_by_sign_enclose_every_corner() {
        // Every sign pattern of the two factors, against the four corner products.
        let bounds = [
            (-3.0, -0.5),
            (-2.0, 0.0),
            (-1.5, 2.5),
            (0.0, 1.25),
            (0.75, 4.0),
            (2.0, 2.0),
        ];
        for &(a, b) in &bounds {
            for &(c, d) in &bounds {
                let p = Interval::new(a, b) * Interval::new(c, d);
                let corners = [a * c, a * d, b * c, b * d];
                let lo = corners.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = corners.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                assert!(p.lo() <= lo && hi <= p.hi(), "{a} {b} x {c} {d}");
                assert!(p.lo() >= lo.next_down().next_down() && p.hi() <= hi.next_up().next_up());
            }
        }
        // A number times an interval agrees with the product of intervals.
        for &(a, b) in &bounds {
            for v in [-2.5, -0.0, 0.0, 0.75] {
                let i = Interval::new(a, b);
                let (p, q) = (i.times(v), i * Interval::point(v));
                assert!(p.lo() <= (v * a).min(v * b) && (v * a).max(v * b) <= p.hi());
                assert!(p.lo() >= q.lo().next_down() && p.hi() <= q.hi().next_up());
            }
        }
        let y = C64::new(0.5, -2.0);
        let z = CInterval::new(Interval::new(-1.0, 2.0), Interval::new(0.25, 0.5));
        let (p, q) = (
            z.times(y),
            z * CInterval::new(Interval::point(0.5), Interval::point(-2.0)),
        );
        assert!(p.re.lo() <= q.re.lo() + 1e-15 && p.re.hi() >= q.re.hi() - 1e-15);
        assert!(p.im.lo() <= q.im.lo() + 1e-15 && p.im.hi() >= q.im.hi() - 1e-15);
        assert!(Interval::new(1.0, 2.0).times(f64::NAN).hi() == f64::INFINITY);
        // An infinite bound is carried (never multiplied by zero on these branches) ...
        let half = Interval::new(-1.0, f64::INFINITY) * Interval::new(-1.0, 0.0);
        assert!(half.lo() == f64::NEG_INFINITY && half.hi() >= 1.0 && half.hi().is_finite());
        // ... and a NaN bound makes the product unbounded.
        let nan = Interval::new(f64::NAN, 1.0) * Interval::new(-1.0, 2.0);
        assert!(nan.lo() == f64::NEG_INFINITY && nan.hi() == f64::INFINITY);
    }
}
