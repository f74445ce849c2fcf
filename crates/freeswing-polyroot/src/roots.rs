//! Every real root of a polynomial in an interval, with a certified count.
//!
//! On an interval around zero, most of the work is done by Descartes' rule of signs in the
//! Bernstein basis (`bernstein`): pieces whose coefficients have certain signs with no change
//! hold no root, with one change exactly one; the rest are halved. What that cannot decide (a
//! multiple root, a cluster, a root where pieces meet) goes to the derivative recursion on the
//! smallest such piece, and the recursion answers alone on other intervals.
//!
//! The derivative recursion: the real roots of `p'` (found the same way, down to degree 1) cut
//! the interval into pieces on which `p` is monotonic, so each piece holds at most one root, and
//! holds exactly one when `p` has strictly opposite signs at its ends. Signs are taken as certain
//! only when `|p(x)|` exceeds a rounding bound, `tolerance * sum |c_i| |x|^i`; a critical point
//! where `|p|` is within the bound is a multiple root, or a pair (or triple) of roots too close
//! to separate in floating point: it is reported once, with its multiplicity (2 when `p` keeps
//! its sign on both sides, 3 when it crosses), never as one root and never as a spurious extra.
//! Each simple root is polished by safeguarded Halley steps (Newton's far from the root) inside
//! its bracket. The work is bounded: at most `degree` levels, 14 halvings, 100 steps per root.

use crate::poly::{MAX_DEGREE, Poly};
use std::ops::RangeInclusive;

mod bernstein;

/// Relative size of evaluation error below which a polynomial's sign counts as unknown: a few
/// hundred units in the last place of `sum |c_i| |x|^i`.
pub const DEFAULT_TOLERANCE: f64 = 256.0 * f64::EPSILON;

/// One real root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Root {
    /// Where.
    pub x: f64,
    /// 1 for a simple root (certified by a sign change); 2 or 3 for a multiple root or a cluster
    /// closer than floating point can separate.
    pub multiplicity: usize,
}

impl Root {
    /// Whether the root is simple and certified by a strict sign change.
    pub fn is_simple(&self) -> bool {
        self.multiplicity == 1
    }
}

/// Why roots could not be found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RootError {
    /// The polynomial is identically zero: every point is a root.
    #[error("the polynomial is identically zero")]
    ZeroPolynomial,
    /// The interval is empty or not finite.
    #[error("the interval [{lo}, {hi}] is empty or not finite")]
    BadInterval {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// A coefficient is NaN or infinite.
    #[error("a coefficient is not finite")]
    NonFinite,
    /// A sign tolerance that is negative or not finite.
    #[error("the sign tolerance must be finite and non-negative, got {0}")]
    BadTolerance(f64),
}

/// Up to [`MAX_DEGREE`] roots, stored inline, in increasing order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roots {
    r: [Root; MAX_DEGREE],
    len: usize,
}

impl Roots {
    const EMPTY: Roots = Roots {
        r: [Root {
            x: 0.0,
            multiplicity: 0,
        }; MAX_DEGREE],
        len: 0,
    };

    fn push(&mut self, root: Root) {
        if self.len < MAX_DEGREE {
            self.r[self.len] = root;
            self.len += 1;
        }
    }

    /// The roots, increasing.
    pub fn as_slice(&self) -> &[Root] {
        &self.r[..self.len]
    }

    /// Number of distinct roots found.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Number of roots counted with multiplicity.
    pub fn count_with_multiplicity(&self) -> usize {
        self.as_slice().iter().map(|r| r.multiplicity).sum()
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Sign {
    Neg,
    Zero,
    Pos,
}

/// An interval `[a, b]` with the values of `p` at its ends, of strictly opposite signs.
#[derive(Clone, Copy)]
struct Bracket {
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
}

/// `p(x)`, `p'(x)`, `p''(x) / 2` and `sum |c_i| |x|^i`, by one Horner pass.
fn value_slope_curvature(p: &Poly, x: f64) -> (f64, f64, f64, f64) {
    let ax = x.abs();
    let (mut y, mut d, mut h, mut m) = (0.0, 0.0, 0.0, 0.0);
    for &a in p.coefficients().iter().rev() {
        h = h * x + d;
        d = d * x + y;
        y = y * x + a;
        m = m * ax + a.abs();
    }
    (y, d, h, m)
}

/// One root search: the polynomial, the bound on its coefficients' errors, the sign tolerance
/// and the relative Newton step at which a root counts as converged.
#[derive(Clone, Copy)]
struct Search<'a> {
    p: &'a Poly,
    bound: &'a Poly,
    tol: f64,
    rel_step: f64,
}

impl<'a> Search<'a> {
    /// A search of `p` (normalised) against `bound` to full precision.
    fn at_full_precision(p: &'a Poly, bound: &'a Poly, tol: f64) -> Search<'a> {
        Search {
            p,
            bound,
            tol,
            rel_step: 2.0 * f64::EPSILON,
        }
    }

    /// The sign of `p(x)`, `Zero` when `|p(x)| <= tol * bound(|x|)`; `bound` has non-negative
    /// coefficients bounding the absolute error of each coefficient of `p` (relative to `tol`).
    fn sign(self, x: f64) -> (Sign, f64) {
        let y = self.p.eval(x);
        let m = self.bound.eval(x.abs());
        let s = if y.abs() <= self.tol * m {
            Sign::Zero
        } else if y > 0.0 {
            Sign::Pos
        } else {
            Sign::Neg
        };
        (s, y)
    }

    /// The root in a bracket that holds exactly one (where `p` is monotonic, or one Descartes'
    /// rule proved): safeguarded Halley steps from the secant point, kept inside the shrinking
    /// bracket, falling back to bisection.
    fn refine(self, bracket: Bracket) -> f64 {
        let Bracket { a, b, fa, fb } = bracket;
        self.refine_from(bracket, a - fa * (b - a) / (fb - fa))
    }

    /// [`Search::refine`] from a first guess `x` (the middle when it is not inside).
    fn refine_from(self, bracket: Bracket, mut x: f64) -> f64 {
        let Bracket {
            mut a, mut b, fa, ..
        } = bracket;
        let p = self.p;
        let fa_pos = fa > 0.0;
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        for _ in 0..100 {
            let (y, d, half_dd, m) = value_slope_curvature(p, x);
            if y.abs() <= self.tol * m * 0.25 {
                // Within the sign tolerance; the Newton step already at hand still removes what
                // of the error lies above plain rounding.
                let last = x - y / d;
                return if d != 0.0 && last > a && last < b {
                    last
                } else {
                    x
                };
            }
            if (y > 0.0) == fa_pos {
                a = x;
            } else {
                b = x;
            }
            // Halley's step (cubic convergence: two close roots slow Newton's for several
            // steps), Newton's where the correction would not be small.
            let newton_step = y / d;
            let denominator = d - newton_step * half_dd;
            let step = if (newton_step * half_dd).abs() <= 0.5 * d.abs() {
                y / denominator
            } else {
                newton_step
            };
            let newton = x - step;
            if d != 0.0 && newton > a && newton < b {
                if step.abs() <= self.rel_step * x.abs().max(1e-3) {
                    return newton;
                }
                x = newton;
            } else {
                x = 0.5 * (a + b);
            }
            if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE) {
                return x;
            }
        }
        x
    }

    /// Every root in `[lo, hi]`, by the derivative recursion.
    fn isolate(self, lo: f64, hi: f64) -> Roots {
        let p = self.p;
        let mut out = Roots::EMPTY;
        match p.degree() {
            None | Some(0) => return out,
            Some(1) => {
                let x = -p.coefficient(0) / p.coefficient(1);
                if x >= lo && x <= hi {
                    out.push(Root { x, multiplicity: 1 });
                } else {
                    // A root just outside the interval within rounding counts at the end.
                    for end in [lo, hi] {
                        if self.sign(end).0 == Sign::Zero {
                            out.push(Root {
                                x: end,
                                multiplicity: 1,
                            });
                            break;
                        }
                    }
                }
                return out;
            }
            Some(_) => {}
        }
        // The critical points, the roots of the derivative, need less precision: an error `e` in
        // one changes `p` there only by `O(e^2)`.
        let (dp, dbound) = (p.derivative(), self.bound.derivative());
        let crit = Search {
            p: &dp,
            bound: &dbound,
            tol: self.tol,
            rel_step: 1e-9,
        }
        .isolate(lo, hi);
        // Points: lo, the critical points strictly inside, hi.
        let mut pts = [0.0; MAX_DEGREE + 2];
        let mut n = 0;
        pts[n] = lo;
        n += 1;
        for r in crit.as_slice() {
            if r.x > lo && r.x < hi && r.x > pts[n - 1] {
                pts[n] = r.x;
                n += 1;
            }
        }
        pts[n] = hi;
        n += 1;
        let mut signs = [Sign::Zero; MAX_DEGREE + 2];
        let mut vals = [0.0; MAX_DEGREE + 2];
        for i in 0..n {
            (signs[i], vals[i]) = self.sign(pts[i]);
        }
        for i in 0..n {
            if signs[i] == Sign::Zero {
                let interior = i > 0 && i + 1 < n;
                let multiplicity = if interior {
                    // Look past neighbouring points that are themselves (near) zero.
                    let left = (0..i).rev().map(|j| signs[j]).find(|s| *s != Sign::Zero);
                    let right = (i + 1..n).map(|j| signs[j]).find(|s| *s != Sign::Zero);
                    match (left, right) {
                        (Some(l), Some(r)) if l != r => 3,
                        _ => 2,
                    }
                } else {
                    1
                };
                // Merge with a previous zero at (nearly) the same place.
                let close = out.len > 0 && {
                    let last = out.r[out.len - 1];
                    (pts[i] - last.x).abs() <= 1e-12 * (1.0 + pts[i].abs())
                };
                if close {
                    let last = &mut out.r[out.len - 1];
                    last.multiplicity = last.multiplicity.max(multiplicity);
                } else {
                    out.push(Root {
                        x: pts[i],
                        multiplicity,
                    });
                }
            }
            if i + 1 < n {
                let (a, b) = (signs[i], signs[i + 1]);
                if (a == Sign::Neg && b == Sign::Pos) || (a == Sign::Pos && b == Sign::Neg) {
                    out.push(Root {
                        x: self.refine(Bracket {
                            a: pts[i],
                            b: pts[i + 1],
                            fa: vals[i],
                            fb: vals[i + 1],
                        }),
                        multiplicity: 1,
                    });
                }
            }
        }
        out
    }
}

/// `p` and its error bound scaled so that the largest coefficient of `p` is one (in two steps
/// when its reciprocal would overflow), the bound widened by Horner's own rounding; the inputs
/// checked as [`real_roots_with_bound`] documents.
fn normalised(
    p: &Poly,
    bound: &Poly,
    lo: f64,
    hi: f64,
    tolerance: f64,
) -> Result<(Poly, Poly), RootError> {
    if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
        return Err(RootError::BadInterval { lo, hi });
    }
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(RootError::BadTolerance(tolerance));
    }
    let (pc, bc) = (p.coefficients(), bound.coefficients());
    if pc.iter().chain(bc).any(|c| !c.is_finite()) {
        return Err(RootError::NonFinite);
    }
    if p.is_zero() {
        return Err(RootError::ZeroPolynomial);
    }
    // Normalise so that tolerances and steps are scale-free (in two steps when the largest
    // coefficient is so small that its reciprocal would overflow), in one pass over fixed arrays.
    let largest = p.max_abs_coefficient();
    let pre = if largest < 1e-300 { 1e300 } else { 1.0 };
    let s = 1.0 / (largest * pre);
    let mut qa = [0.0; MAX_DEGREE + 1];
    let mut ba = [0.0; MAX_DEGREE + 1];
    for (i, c) in pc.iter().enumerate() {
        qa[i] = c * pre * s;
    }
    for i in 0..=MAX_DEGREE {
        // Horner's own rounding on top of the coefficient errors.
        ba[i] = bc.get(i).map_or(0.0, |c| c.abs() * pre * s) + qa[i].abs();
    }
    Ok((Poly::from_array(qa), Poly::from_array(ba)))
}

/// The interval about `x` (within `interval`) over which the sign of `p` is not trusted: where
/// `|p| <= tolerance * bound`, as [`real_roots_with_bound`] judges it, extended from `x` outwards
/// until the sign is trusted again (to a relative `1e-12`). A root [`real_roots_with_bound`]
/// reports with multiplicity 2 or 3 is somewhere in this interval, and so may be a second
/// simple root: a polynomial that is very flat over a stretch (its roots there closer to each
/// other, in value, than its construction's rounding) shows them only as one cluster, however
/// far apart they lie. Inputs refused as by [`real_roots_with_bound`].
pub fn untrusted_around(
    p: &Poly,
    bound: &Poly,
    interval: RangeInclusive<f64>,
    tolerance: f64,
    x: f64,
) -> Result<RangeInclusive<f64>, RootError> {
    let (lo, hi) = interval.into_inner();
    let (q, b) = normalised(p, bound, lo, hi, tolerance)?;
    let search = Search::at_full_precision(&q, &b, tolerance);
    let x = x.clamp(lo, hi);
    let untrusted = |v: f64| search.sign(v).0 == Sign::Zero;
    // Outwards in doubling steps while the sign stays untrusted, then bisect to its edge.
    let edge = |towards: f64| -> f64 {
        let mut inside = x;
        let mut step = 1e-12 * (1.0 + x.abs());
        loop {
            let next = x + (towards - x).signum() * step;
            let next = if (towards - x) * (next - towards) >= 0.0 {
                towards
            } else {
                next
            };
            if !untrusted(next) {
                let mut outside = next;
                while (outside - inside).abs() > 1e-12 * (1.0 + x.abs()) {
                    let mid = 0.5 * (inside + outside);
                    if untrusted(mid) {
                        inside = mid;
                    } else {
                        outside = mid;
                    }
                }
                return inside;
            }
            inside = next;
            if next == towards {
                return towards;
            }
            step *= 2.0;
        }
    };
    if !untrusted(x) {
        return Ok(x..=x);
    }
    Ok(edge(lo)..=edge(hi))
}

/// Every real root of `p` in `interval` (`lo..=hi`), increasing, with multiplicities (see the
/// module docs), using [`DEFAULT_TOLERANCE`].
///
/// ```
/// use freeswing_polyroot::{Poly, real_roots};
/// // (x - 0.5)^2 (x + 0.25): a double root and a simple one.
/// let p = Poly::from_roots(&[0.5, 0.5, -0.25]).unwrap();
/// let roots = real_roots(&p, -1.0..=1.0).unwrap();
/// assert_eq!(roots.len(), 2);
/// assert_eq!(roots.count_with_multiplicity(), 3);
/// assert!((roots.as_slice()[0].x + 0.25).abs() < 1e-15);
/// assert_eq!(roots.as_slice()[1].multiplicity, 2);
/// ```
pub fn real_roots(p: &Poly, interval: RangeInclusive<f64>) -> Result<Roots, RootError> {
    real_roots_with_tolerance(p, interval, DEFAULT_TOLERANCE)
}

/// [`real_roots`] with a chosen relative sign tolerance (use a larger one when the coefficients
/// carry more than rounding error).
pub fn real_roots_with_tolerance(
    p: &Poly,
    interval: RangeInclusive<f64>,
    tolerance: f64,
) -> Result<Roots, RootError> {
    let bound = p.abs_coefficients();
    real_roots_with_bound(p, &bound, interval, tolerance)
}

/// [`real_roots`] where the coefficients of `p` carry absolute errors up to `tolerance` times the
/// coefficients of `bound` (non-negative): a polynomial computed as a difference of larger terms
/// passes the magnitudes of those terms, so that signs are trusted only beyond what its
/// construction could have rounded away. Refused: an empty or infinite interval, a tolerance that
/// is negative or not finite, a coefficient that is not finite, the zero polynomial.
pub fn real_roots_with_bound(
    p: &Poly,
    bound: &Poly,
    interval: RangeInclusive<f64>,
    tolerance: f64,
) -> Result<Roots, RootError> {
    let (lo, hi) = interval.into_inner();
    let (q, b) = normalised(p, bound, lo, hi, tolerance)?;
    let search = Search::at_full_precision(&q, &b, tolerance);
    // Descartes' rule in the Bernstein basis decides most intervals at a fraction of the cost;
    // what it leaves, the derivative recursion decides.
    let fast = (lo < 0.0 && hi > 0.0)
        .then(|| bernstein::isolate(search, lo, hi))
        .flatten();
    Ok(fast.unwrap_or_else(|| search.isolate(lo, hi)))
}
