//! The fast path of root isolation: Descartes' rule of signs in the Bernstein basis.
//!
//! On an interval `[a, b]` a polynomial of degree `n` is `sum_j b_j B_j,n(t)`, `x = a + (b - a) t`;
//! the number of its roots inside is at most the number of sign changes of `b_0, ..., b_n`, and of
//! the same parity. So no change proves the interval root-free, one change (with `b_0 = p(a)` and
//! `b_n = p(b)` of opposite signs) proves exactly one simple root there, and anything else is cut
//! in two by de Casteljau's algorithm. A bisection tree of depth 4 or 5 separates the roots of a
//! typical eq. 15, far cheaper than finding the critical points of every derivative.
//!
//! Rigour: every Bernstein coefficient carries a bound on its error (the input coefficients'
//! `tolerance * bound`, the conversion's rounding, each cut's rounding), and a sign counts only
//! beyond that bound. Whatever this path cannot decide within [`MAX_DEPTH`] cuts (a multiple root, a
//! cluster, a root on a cut) goes to the derivative recursion, on the smallest interval around it
//! whose ends have certain signs; so the answers, multiplicities included, are the recursion's.

use super::{Bracket, Root, Roots, Search};
use crate::poly::MAX_DEGREE;

/// Cuts of one interval before the derivative recursion takes it (widths down to `2^-14` of the
/// half-domain).
const MAX_DEPTH: u32 = 14;

/// Where an interval is cut, in order of preference: the middle, then dyadic points whose cuts
/// round no worse, for when the middle's sign is uncertain.
const CUTS: [f64; 5] = [0.5, 0.375, 0.625, 0.25, 0.75];

/// `binomial(n, i)` for `n <= MAX_DEGREE`: Pascal's triangle, exact in `f64`.
const BINOMIAL: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1] = {
    let mut t = [[0.0; MAX_DEGREE + 1]; MAX_DEGREE + 1];
    let mut n = 0;
    while n <= MAX_DEGREE {
        t[n][0] = 1.0;
        let mut i = 1;
        while i <= n {
            t[n][i] = t[n - 1][i - 1] + t[n - 1][i];
            i += 1;
        }
        n += 1;
    }
    t
};

/// A polynomial on an interval in the Bernstein basis, with a bound on its coefficients' errors.
#[derive(Clone, Copy)]
struct Piece {
    /// Coefficients `b_0..=b_n`, `b_0 = p(lo)`, `b_n = p(hi)`.
    b: [f64; MAX_DEGREE + 1],
    /// Every `|b_j - exact b_j| <= error`.
    error: f64,
    lo: f64,
    hi: f64,
    depth: u32,
}

/// What the signs of a piece's coefficients prove.
enum Verdict {
    NoRoot,
    OneRoot,
    Unknown,
}

impl Piece {
    /// The piece of `search.p` on `[0, s]` (`s > 0`) or, for `s < 0`, on `[s, 0]`; `None` when
    /// a coefficient overflows.
    fn from_origin(search: &Search, n: usize, s: f64) -> Option<Piece> {
        let q = search.p;
        // a_i = q_i s^i / binomial(n, i); then b_j = sum_{i <= j} binomial(j, i) a_i.
        let mut a = [0.0; MAX_DEGREE + 1];
        let mut power = 1.0;
        for (i, ai) in a.iter_mut().enumerate().take(n + 1) {
            *ai = q.coefficient(i) * power / BINOMIAL[n][i];
            power *= s;
        }
        let mut b = [0.0; MAX_DEGREE + 1];
        for (j, bj) in b.iter_mut().enumerate().take(n + 1) {
            *bj = (0..=j).map(|i| BINOMIAL[j][i] * a[i]).sum();
        }
        // x^i on [0, s] has Bernstein coefficients within [0, |s|^i]: an error e_i in q_i moves
        // every b_j by at most sum e_i |s|^i, the bound polynomial at |s|. Conversion rounding:
        // at most 2n + 4 roundings on terms of total size sum |q_i| |s|^i <= bound(|s|).
        let at_s = search.bound.eval(s.abs());
        let error = (search.tol + (2 * n + 4) as f64 * f64::EPSILON) * at_s * (1.0 + 1e-9);
        let (lo, hi) = if s > 0.0 {
            (0.0, s)
        } else {
            // x = s t runs from 0 down to s: reversing the coefficients runs it upwards.
            b[..=n].reverse();
            (s, 0.0)
        };
        let piece = Piece {
            b,
            error,
            lo,
            hi,
            depth: 0,
        };
        (error.is_finite() && b.iter().all(|c| c.is_finite())).then_some(piece)
    }

    /// Where the control polygon `(j / n, b_j)` crosses zero (one sign change): close to the
    /// root, a better first guess than the secant through the ends.
    fn crossing(&self, n: usize) -> f64 {
        let j = (0..n)
            .find(|&j| (self.b[j] > 0.0) != (self.b[j + 1] > 0.0))
            .unwrap_or(0);
        let t = (j as f64 + self.b[j] / (self.b[j] - self.b[j + 1])) / n as f64;
        self.lo + t * (self.hi - self.lo)
    }

    fn certain(&self, v: f64) -> bool {
        v.abs() > self.error
    }

    fn verdict(&self, n: usize) -> Verdict {
        let b = &self.b[..=n];
        if !b.iter().all(|&c| self.certain(c)) {
            return Verdict::Unknown;
        }
        let changes = b
            .windows(2)
            .filter(|w| (w[0] > 0.0) != (w[1] > 0.0))
            .count();
        match changes {
            0 => Verdict::NoRoot,
            1 => Verdict::OneRoot,
            _ => Verdict::Unknown,
        }
    }

    /// The two halves at `t` (de Casteljau), when the value there has a certain sign.
    fn cut(&self, n: usize, t: f64) -> Option<(Piece, Piece)> {
        let mut w = self.b;
        let mut left = self.b;
        let mut right = self.b;
        left[0] = w[0];
        right[n] = w[n];
        let u = 1.0 - t;
        for level in 1..=n {
            if t == 0.5 {
                for j in 0..=n - level {
                    w[j] = 0.5 * (w[j] + w[j + 1]);
                }
            } else {
                for j in 0..=n - level {
                    w[j] = u * w[j] + t * w[j + 1];
                }
            }
            left[level] = w[0];
            right[n - level] = w[n - level];
        }
        // Each level rounds a convex combination twice.
        let largest = self.b[..=n].iter().fold(0.0f64, |m, c| m.max(c.abs()));
        let error = self.error + (2 * n) as f64 * f64::EPSILON * largest;
        let mid = self.lo + t * (self.hi - self.lo);
        let piece = |b, lo, hi| Piece {
            b,
            error,
            lo,
            hi,
            depth: self.depth + 1,
        };
        let (l, r) = (piece(left, self.lo, mid), piece(right, mid, self.hi));
        (mid > self.lo && mid < self.hi && l.certain(left[n])).then_some((l, r))
    }
}

/// Every root of `search.p` in `[lo, hi]` (`lo < 0 < hi`), or `None` when the signs at `lo`, `0`
/// or `hi` are uncertain or the coefficients overflow (the caller then runs the recursion on the
/// whole interval).
pub(super) fn isolate(search: Search, lo: f64, hi: f64) -> Option<Roots> {
    let n = search.p.degree()?;
    let left = Piece::from_origin(&search, n, lo)?;
    let right = Piece::from_origin(&search, n, hi)?;
    let ends = [left.b[0], left.b[n], right.b[0], right.b[n]];
    if !ends.iter().all(|&v| left.certain(v) && right.certain(v)) {
        return None;
    }
    let mut out = Roots::EMPTY;
    // Left before right, so the roots come out increasing.
    visit(&search, n, &left, &mut out);
    visit(&search, n, &right, &mut out);
    Some(out)
}

/// The roots in one piece: decided by its signs, or by its halves (at most [`MAX_DEPTH`] levels
/// of recursion), or by the derivative recursion.
fn visit(search: &Search, n: usize, piece: &Piece, out: &mut Roots) {
    match piece.verdict(n) {
        Verdict::NoRoot => {}
        Verdict::OneRoot => out.push(Root {
            x: search.refine_from(
                Bracket {
                    a: piece.lo,
                    b: piece.hi,
                    fa: piece.b[0],
                    fb: piece.b[n],
                },
                piece.crossing(n),
            ),
            multiplicity: 1,
        }),
        Verdict::Unknown => {
            let halves = if piece.depth < MAX_DEPTH {
                CUTS.iter().find_map(|&t| piece.cut(n, t))
            } else {
                None
            };
            if let Some((l, r)) = halves {
                visit(search, n, &l, out);
                visit(search, n, &r, out);
                return;
            }
            for root in search.isolate(piece.lo, piece.hi).as_slice() {
                // Two undecided pieces sharing an end whose sign the recursion reads as zero
                // both report it: once.
                match out.len.checked_sub(1).map(|i| &mut out.r[i]) {
                    Some(last) if (root.x - last.x).abs() <= 1e-12 * (1.0 + root.x.abs()) => {
                        last.multiplicity = last.multiplicity.max(root.multiplicity);
                    }
                    _ => out.push(*root),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::poly::Poly;
    use crate::roots::DEFAULT_TOLERANCE;
    use proptest::prelude::*;

    /// Both isolations of `p` on `[-1, 1]`, as `real_roots_with_bound` prepares them: this path
    /// (`None` when it hands the whole interval over) and the derivative recursion alone.
    fn both(p: &Poly) -> (Option<Roots>, Roots) {
        let s = 1.0 / p.max_abs_coefficient();
        let q = p.scale(s);
        let b = q.abs_coefficients() + q.abs_coefficients();
        let search = Search {
            p: &q,
            bound: &b,
            tol: DEFAULT_TOLERANCE,
            rel_step: 2.0 * f64::EPSILON,
        };
        (isolate(search, -1.0, 1.0), search.isolate(-1.0, 1.0))
    }

    fn xs(r: &Roots) -> Vec<f64> {
        r.as_slice().iter().map(|r| r.x).collect()
    }

    #[test]
    fn separated_roots_are_found_without_the_recursion_and_agree_with_it() {
        let p = Poly::from_roots(&[-0.9, -0.3, 0.1, 0.5, 0.8, 1.7]).unwrap();
        let (fast, slow) = both(&p);
        let fast = fast.unwrap();
        assert_eq!(fast.len(), 5);
        assert!(fast.as_slice().iter().all(Root::is_simple));
        for (a, b) in xs(&fast).iter().zip(xs(&slow)) {
            assert!((a - b).abs() < 1e-14, "{a} {b}");
        }
    }

    #[test]
    fn a_root_at_a_piece_end_is_handed_to_the_recursion() {
        // At 0 (where the halves meet) and at the interval's end.
        for r in [[0.0, 0.4, -0.7], [1.0, 0.2, -0.5]] {
            let p = Poly::from_roots(&r).unwrap();
            assert!(both(&p).0.is_none(), "{r:?}");
        }
    }

    #[test]
    fn a_double_root_on_a_cut_keeps_its_multiplicity() {
        // 0.5 is the first cut of [0, 1]; the cut moves to 3/8, and the double root ends in the
        // recursion on a small interval around it.
        let p = Poly::from_roots(&[0.5, 0.5, -0.6, 0.9]).unwrap();
        let fast = both(&p).0.unwrap();
        let m: Vec<usize> = fast.as_slice().iter().map(|r| r.multiplicity).collect();
        assert_eq!(m, [1, 2, 1]);
        assert!((fast.as_slice()[1].x - 0.5).abs() < 1e-7);
    }

    #[test]
    fn eight_roots_fill_the_capacity() {
        let r = [-0.95, -0.7, -0.45, -0.2, 0.15, 0.4, 0.65, 0.9];
        let fast = both(&Poly::from_roots(&r).unwrap()).0.unwrap();
        assert_eq!(fast.len(), 8);
        for (a, b) in xs(&fast).iter().zip(r) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    fn polynomial() -> impl Strategy<Value = Poly> {
        // Real roots at least 1e-3 apart or exactly double, complex pairs at least 1e-2 off the
        // axis: cases where the two methods must agree exactly (no cluster either could read
        // differently).
        (
            prop::collection::vec(-1.2f64..1.2, 0..=4),
            any::<bool>(),
            prop::collection::vec((-1.2f64..1.2, 1e-2f64..1.0), 0..=2),
            0.01f64..100.0,
        )
            .prop_filter_map("roots too close", |(mut real, double, pairs, scale)| {
                real.sort_by(f64::total_cmp);
                if real.windows(2).any(|w| w[1] - w[0] < 1e-3)
                    || real
                        .iter()
                        .any(|r| (r.abs() - 1.0).abs() < 1e-6 || r.abs() < 1e-6)
                {
                    return None;
                }
                let mut p = Poly::constant(scale);
                for &r in &real {
                    p = p.checked_mul(&Poly::linear(-r, 1.0)).ok()?;
                }
                if double && !real.is_empty() {
                    p = p.checked_mul(&Poly::linear(-real[0], 1.0)).ok()?;
                }
                for (re, im) in pairs {
                    let q = Poly::quadratic(re * re + im * im, -2.0 * re, 1.0);
                    p = p.checked_mul(&q).ok()?;
                }
                (p.degree()? >= 1).then_some(p)
            })
    }

    proptest! {
        #[test]
        fn agrees_with_the_derivative_recursion(p in polynomial()) {
            let (fast, slow) = both(&p);
            let fast = fast.unwrap_or(slow);
            prop_assert_eq!(fast.count_with_multiplicity(), slow.count_with_multiplicity());
            prop_assert_eq!(fast.len(), slow.len());
            // Both stop refining once |p| is within its sign tolerance: a simple root is known
            // only to that tolerance over the slope (ill-conditioned beside a near pair).
            let q = p.scale(1.0 / p.max_abs_coefficient());
            for (a, b) in fast.as_slice().iter().zip(slow.as_slice()) {
                prop_assert_eq!(a.multiplicity, b.multiplicity);
                let (_, slope, size) = q.eval_all(a.x);
                let tol = if a.is_simple() {
                    8.0 * DEFAULT_TOLERANCE * size / slope.abs() + 1e-12
                } else {
                    1e-6
                };
                prop_assert!((a.x - b.x).abs() < tol, "{} {} (tolerance {:e})", a.x, b.x, tol);
            }
        }
    }
}
