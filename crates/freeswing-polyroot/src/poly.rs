//! Dense real polynomials of degree at most [`MAX_DEGREE`], stored inline (no allocation).

use std::ops::{Add, Mul, Neg, Sub};

/// The largest degree a [`Poly`] can hold: what the method needs (eq. 15 has degree 6, the
/// `m^_3 = 0` circle polynomial 8) and no more, so that a `Poly` (72 bytes of coefficients) is
/// cheap to copy.
pub const MAX_DEGREE: usize = 8;

/// An operation would give a polynomial of degree above [`MAX_DEGREE`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("a polynomial of degree {degree} was asked for; at most {max} is held", max = MAX_DEGREE)]
pub struct DegreeOverflow {
    /// The degree the operation would have produced.
    pub degree: usize,
}

/// A real polynomial `c[0] + c[1] x + ... + c[deg] x^deg`, stored inline.
///
/// Sums, differences and scalings cannot exceed [`MAX_DEGREE`]; products and coefficient
/// updates that would are refused with [`DegreeOverflow`] ([`Poly::checked_mul`],
/// [`Poly::set_coefficient`]).
///
/// ```
/// use freeswing_polyroot::Poly;
/// let p = Poly::linear(-1.0, 1.0).checked_mul(&Poly::linear(1.0, 1.0))?;
/// assert_eq!(p.coefficients(), &[-1.0, 0.0, 1.0]);
/// let high = Poly::new(&[1.0; 6]).unwrap();
/// assert!(high.checked_mul(&high).is_err()); // degree 10
/// # Ok::<(), freeswing_polyroot::DegreeOverflow>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poly {
    c: [f64; MAX_DEGREE + 1],
    len: usize,
}

impl Poly {
    /// The zero polynomial.
    pub const ZERO: Poly = Poly {
        c: [0.0; MAX_DEGREE + 1],
        len: 0,
    };

    /// From coefficients, lowest degree first. Returns `None` for more than `MAX_DEGREE + 1`.
    pub fn new(coefficients: &[f64]) -> Option<Poly> {
        if coefficients.len() > MAX_DEGREE + 1 {
            return None;
        }
        let mut p = Poly::ZERO;
        p.c[..coefficients.len()].copy_from_slice(coefficients);
        p.len = coefficients.len();
        Some(p.trimmed())
    }

    /// From a fixed number of coefficients, lowest degree first; `N > MAX_DEGREE + 1` does not
    /// compile.
    ///
    /// ```
    /// use freeswing_polyroot::Poly;
    /// assert_eq!(Poly::from_array([1.0, 2.0, 0.0]).degree(), Some(1));
    /// ```
    pub fn from_array<const N: usize>(coefficients: [f64; N]) -> Poly {
        const { assert!(N <= MAX_DEGREE + 1) };
        let mut p = Poly::ZERO;
        p.c[..N].copy_from_slice(&coefficients);
        p.len = N;
        p.trimmed()
    }

    /// A constant.
    pub fn constant(a: f64) -> Poly {
        let mut p = Poly::ZERO;
        p.c[0] = a;
        p.len = 1;
        p.trimmed()
    }

    /// `a + b x`.
    pub fn linear(a: f64, b: f64) -> Poly {
        let mut p = Poly::ZERO;
        p.c[0] = a;
        p.c[1] = b;
        p.len = 2;
        p.trimmed()
    }

    /// `a + b x + c x^2`.
    pub fn quadratic(a: f64, b: f64, c: f64) -> Poly {
        let mut p = Poly::ZERO;
        p.c[..3].copy_from_slice(&[a, b, c]);
        p.len = 3;
        p.trimmed()
    }

    /// The monic polynomial with the given roots, `prod (x - r)`.
    pub fn from_roots(roots: &[f64]) -> Option<Poly> {
        if roots.len() > MAX_DEGREE {
            return None;
        }
        let mut p = Poly::constant(1.0);
        for &r in roots {
            p = p.checked_mul(&Poly::linear(-r, 1.0)).ok()?;
        }
        Some(p)
    }

    fn trimmed(mut self) -> Poly {
        self.trim();
        self
    }

    /// Drops trailing zero coefficients, in place.
    fn trim(&mut self) {
        while self.len > 0 && self.c[self.len - 1] == 0.0 {
            self.len -= 1;
        }
    }

    /// The coefficients, lowest degree first (empty for the zero polynomial).
    pub fn coefficients(&self) -> &[f64] {
        &self.c[..self.len]
    }

    /// The degree, or `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.len.checked_sub(1)
    }

    /// Whether every coefficient is zero.
    pub fn is_zero(&self) -> bool {
        self.len == 0
    }

    /// Coefficient `i` (zero beyond the degree).
    pub fn coefficient(&self, i: usize) -> f64 {
        if i < self.len { self.c[i] } else { 0.0 }
    }

    /// Sets coefficient `i`; refused for `i > MAX_DEGREE`.
    pub fn set_coefficient(&mut self, i: usize, v: f64) -> Result<(), DegreeOverflow> {
        if i > MAX_DEGREE {
            return Err(DegreeOverflow { degree: i });
        }
        self.c[i] = v;
        if i >= self.len {
            self.len = i + 1;
        }
        *self = self.trimmed();
        Ok(())
    }

    /// The product, or [`DegreeOverflow`] when its degree would exceed [`MAX_DEGREE`].
    pub fn checked_mul(&self, o: &Poly) -> Result<Poly, DegreeOverflow> {
        let mut p = Poly::ZERO;
        if self.mul_into(o, &mut p) {
            Ok(p)
        } else {
            Err(DegreeOverflow {
                degree: self.len + o.len - 2,
            })
        }
    }

    /// The product written into `out`; `false` (and `out` zero) when its degree would exceed
    /// [`MAX_DEGREE`]. For constructions that check once at the end instead of at every product.
    pub(crate) fn mul_into(&self, o: &Poly, out: &mut Poly) -> bool {
        // Coefficients beyond `len` are zero (the invariant), so only those below are cleared.
        out.c[..out.len].fill(0.0);
        out.len = 0;
        if self.len == 0 || o.len == 0 {
            return true;
        }
        let len = self.len + o.len - 1;
        if len > MAX_DEGREE + 1 {
            return false;
        }
        out.len = len;
        for i in 0..self.len {
            for j in 0..o.len {
                out.c[i + j] += self.c[i] * o.c[j];
            }
        }
        out.trim();
        true
    }

    /// The value at `x` (Horner).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let mut y = 0.0;
        for &a in self.c[..self.len].iter().rev() {
            y = y * x + a;
        }
        y
    }

    /// The value at `x` and `sum |c_i| |x|^i`, the magnitude that bounds the rounding error of
    /// the evaluation (and of coefficients computed with relative rounding errors).
    #[inline]
    pub fn eval_with_magnitude(&self, x: f64) -> (f64, f64) {
        let ax = x.abs();
        let (mut y, mut m) = (0.0, 0.0);
        for &a in self.c[..self.len].iter().rev() {
            y = y * x + a;
            m = m * ax + a.abs();
        }
        (y, m)
    }

    /// The value and the derivative at `x`.
    #[inline]
    pub fn eval_with_derivative(&self, x: f64) -> (f64, f64) {
        let (mut y, mut d) = (0.0, 0.0);
        for &a in self.c[..self.len].iter().rev() {
            d = d * x + y;
            y = y * x + a;
        }
        (y, d)
    }

    /// The value, the derivative and `sum |c_i| |x|^i` at `x`, in one pass.
    #[inline]
    pub fn eval_all(&self, x: f64) -> (f64, f64, f64) {
        let ax = x.abs();
        let (mut y, mut d, mut m) = (0.0, 0.0, 0.0);
        for &a in self.c[..self.len].iter().rev() {
            d = d * x + y;
            y = y * x + a;
            m = m * ax + a.abs();
        }
        (y, d, m)
    }

    /// The derivative.
    pub fn derivative(&self) -> Poly {
        let mut p = Poly::ZERO;
        for i in 1..self.len {
            p.c[i - 1] = self.c[i] * i as f64;
        }
        p.len = self.len.saturating_sub(1);
        p.trimmed()
    }

    /// Multiplies every coefficient by `s`.
    pub fn scale(&self, s: f64) -> Poly {
        let mut p = *self;
        for a in &mut p.c[..p.len] {
            *a *= s;
        }
        p.trimmed()
    }

    /// The polynomial of the coefficients' absolute values.
    pub fn abs_coefficients(&self) -> Poly {
        let mut p = *self;
        for a in &mut p.c[..p.len] {
            *a = a.abs();
        }
        p
    }

    /// The largest coefficient magnitude.
    pub fn max_abs_coefficient(&self) -> f64 {
        self.c[..self.len].iter().fold(0.0, |m, a| m.max(a.abs()))
    }
}

impl Add for Poly {
    type Output = Poly;
    fn add(self, o: Poly) -> Poly {
        let mut p = Poly::ZERO;
        p.len = self.len.max(o.len);
        for i in 0..p.len {
            p.c[i] = self.c[i] + o.c[i];
        }
        p.trimmed()
    }
}

impl Sub for Poly {
    type Output = Poly;
    fn sub(self, o: Poly) -> Poly {
        self + (-o)
    }
}

impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

impl Mul<f64> for Poly {
    type Output = Poly;
    fn mul(self, s: f64) -> Poly {
        self.scale(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic() {
        let a = Poly::quadratic(1.0, 2.0, 3.0);
        let b = Poly::linear(-1.0, 1.0);
        let p = a.checked_mul(&b).unwrap();
        assert_eq!(p.coefficients(), &[-1.0, -1.0, -1.0, 3.0]);
        assert_eq!((p - p).degree(), None);
        assert_eq!(p.derivative().coefficients(), &[-1.0, -2.0, 9.0]);
        let (y, d) = p.eval_with_derivative(2.0);
        assert_eq!(y, p.eval(2.0));
        assert_eq!(d, p.derivative().eval(2.0));
        let r = Poly::from_roots(&[1.0, -2.0, 0.5]).unwrap();
        for x in [1.0, -2.0, 0.5] {
            assert!(r.eval(x).abs() < 1e-15);
        }
        assert!(Poly::new(&[0.0; MAX_DEGREE + 2]).is_none());
        assert!(Poly::new(&[1.0, 0.0, 0.0]).unwrap().degree() == Some(0));
        // Degree 5 times degree 5 does not fit: refused, not folded into the top coefficient.
        let five = Poly::new(&[1.0; 6]).unwrap();
        assert_eq!(five.checked_mul(&five), Err(DegreeOverflow { degree: 10 }));
        let four = Poly::new(&[1.0; 5]).unwrap();
        assert_eq!(four.checked_mul(&four).unwrap().degree(), Some(MAX_DEGREE));
        assert!(four.checked_mul(&five).is_err());
        let mut q = Poly::ZERO;
        assert!(q.set_coefficient(MAX_DEGREE + 1, 1.0).is_err() && q.is_zero());
        assert!(q.set_coefficient(MAX_DEGREE, 1.0).is_ok() && q.degree() == Some(MAX_DEGREE));
    }
}
