//! The polynomials in `c1` whose roots are the solutions: eq. 15 (eqs. 9-14 on the way) and the
//! degree-8 circle polynomial of the `m^_3 = 0` case, each with a bound on its coefficients'
//! rounding errors.
//!
//! They are built in fixed-size coefficient arrays whose sizes the types carry, so that a product
//! of the wrong degree does not compile and nothing is copied or looped over beyond the degrees
//! eq. 15 has.

use super::PointProblem;
use freeswing_polyroot::Poly;

/// Relative rounding per unit of the tracked magnitude: the constructions below take a few dozen
/// operations.
pub(crate) const CONSTRUCTION_TOLERANCE: f64 = 64.0 * f64::EPSILON;

/// A polynomial with a bound on its coefficients' rounding errors: `m` (non-negative) bounds, up
/// to a few units in the last place, what each coefficient of `p` may be off by, propagated
/// through the construction (`m(a +- b) = m(a) + m(b)`, `m(ab) = m(a) m(b)`). `N` coefficients,
/// lowest degree first.
#[derive(Clone, Copy)]
struct Tracked<const N: usize> {
    p: [f64; N],
    m: [f64; N],
}

impl<const N: usize> Tracked<N> {
    /// Exact coefficients (each rounded once at most).
    fn of(p: [f64; N]) -> Self {
        Tracked {
            p,
            m: p.map(f64::abs),
        }
    }
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> [f64; N] {
        std::array::from_fn(|i| f(self.p[i], o.p[i]))
    }
    fn add(self, o: Self) -> Self {
        Tracked {
            p: self.zip(o, |a, b| a + b),
            m: std::array::from_fn(|i| self.m[i] + o.m[i]),
        }
    }
    fn sub(self, o: Self) -> Self {
        Tracked {
            p: self.zip(o, |a, b| a - b),
            m: std::array::from_fn(|i| self.m[i] + o.m[i]),
        }
    }
    fn scale(self, s: f64) -> Self {
        Tracked {
            p: self.p.map(|a| a * s),
            m: self.m.map(|a| a * s.abs()),
        }
    }
    /// The product, `K = N + M - 1` coefficients.
    fn mul<const M: usize, const K: usize>(self, o: Tracked<M>) -> Tracked<K> {
        const { assert!(K == N + M - 1) };
        let mut t = Tracked {
            p: [0.0; K],
            m: [0.0; K],
        };
        for i in 0..N {
            for j in 0..M {
                t.p[i + j] += self.p[i] * o.p[j];
                t.m[i + j] += self.m[i] * o.m[j];
            }
        }
        t
    }
    fn sq<const K: usize>(self) -> Tracked<K> {
        self.mul(self)
    }
    /// The same polynomial with `K >= N` coefficients.
    fn widen<const K: usize>(self) -> Tracked<K> {
        const { assert!(K >= N) };
        let mut t = Tracked {
            p: [0.0; K],
            m: [0.0; K],
        };
        t.p[..N].copy_from_slice(&self.p);
        t.m[..N].copy_from_slice(&self.m);
        t
    }
    /// The polynomial and its error bound as [`Poly`] values.
    fn done(self) -> Construction {
        Construction {
            p: Poly::from_array(self.p),
            m: Poly::from_array(self.m),
        }
    }
}

fn constant(a: f64) -> Tracked<3> {
    Tracked::of([a, 0.0, 0.0])
}

/// A constructed polynomial in `c1` and the magnitudes bounding its coefficients' errors (to be
/// multiplied by [`CONSTRUCTION_TOLERANCE`]).
#[derive(Clone, Copy, Debug)]
pub(super) struct Construction {
    pub(super) p: Poly,
    pub(super) m: Poly,
}

/// Eq. 15 as a polynomial in `c1` with its error bound, and whether it is the factor `F` of the
/// `p_y = 0` case (each root standing for a double root).
pub(super) fn eq15(pr: &PointProblem) -> (Construction, bool) {
    let [l1, l2, l3] = pr.l;
    let [m1, m2, m3] = pr.mh;
    let (px, py) = (pr.px, pr.py);
    let lin = |a: f64, b: f64| Tracked::of([a, b]);
    let a = constant(m2 * m2 * l3 * l3).sub(lin(px * (m2 + m3), l1 * m1).sq()); // eq. 9
    let b = Tracked::of([m2 * m2 * l1 * l1, 0.0, -m2 * m2 * l1 * l1]); // eq. 10
    let cc = constant(m2 * m2 * l2 * l2).sub(lin(px * m3, l1 * (m1 + m2)).sq()); // eq. 11
    let d = m2 * py; // eq. 12
    let d2 = d * d;
    let e = a.sub(b).sub(cc).sub(constant(d2)).scale(0.5); // eq. 13
    let f: Tracked<5> = e
        .sq()
        .add(cc.scale(d2).widen())
        .sub(b.mul(cc))
        .sub(b.scale(d2).widen()); // eq. 14
    // The c1^4 terms of E^2 and BC are equal (both l1^4 m2^2 (m1 + m2)^2): F is a cubic, exactly.
    let f = Tracked::<4> {
        p: [f.p[0], f.p[1], f.p[2], f.p[3]],
        m: [f.m[0], f.m[1], f.m[2], f.m[3]],
    };
    if py == 0.0 {
        return (f.done(), true);
    }
    let t: Tracked<7> = b.add(e).sq::<5>().mul(cc).scale(4.0 * d2);
    (f.sq::<7>().sub(t).done(), false) // eq. 15
}

/// The `m^_3 = 0` case: `c2 = alpha c1` (eq. 4), and link 3's circle condition squared free of
/// the sines, a polynomial of degree 8 in `c1`; with the `p_y = 0` flag as for [`eq15`].
pub(super) fn circle_polynomial(pr: &PointProblem) -> (Construction, bool) {
    let [l1, l2, l3] = pr.l;
    let (px, py) = (pr.px, pr.py);
    let alpha = -pr.big_m[0] * l1 / (pr.mh[1] * l2);
    // K = |p|^2 + l1^2 + l2^2 - l3^2 - 2 l1 px c1 - 2 l2 px c2 + 2 l1 l2 c1 c2
    let k = Tracked::of([
        px * px + py * py + l1 * l1 + l2 * l2 - l3 * l3,
        -2.0 * l1 * px - 2.0 * l2 * px * alpha,
        2.0 * l1 * l2 * alpha,
    ]);
    let s1sq = Tracked::of([1.0, 0.0, -1.0]);
    let s2sq = Tracked::of([1.0, 0.0, -alpha * alpha]);
    // K - 2 l1 py S1 = S2 (2 l2 py - 2 l1 l2 S1), squared and split by powers of S1.
    let p0: Tracked<5> = k
        .sq()
        .add(s1sq.scale(4.0 * l1 * l1 * py * py).widen())
        .sub(s2sq.mul(constant(4.0 * l2 * l2 * py * py).add(s1sq.scale(4.0 * l1 * l1 * l2 * l2))));
    if py == 0.0 {
        return (p0.done(), true);
    }
    let p1 = k
        .scale(4.0 * l1 * py)
        .sub(s2sq.scale(8.0 * l1 * l2 * l2 * py));
    let s1p1: Tracked<7> = s1sq.mul(p1.sq::<5>());
    (p0.sq::<9>().sub(s1p1.widen()).done(), false)
}
