//! Linear solves with the circle rows eliminated first: in the affine Jacobian of a system with
//! cosine-sine pairs, the row of a circle equation `c^2 + s^2 - 1` has exactly two nonzero
//! entries, `2c` and `2s`. Each such row is used to eliminate the variable of its larger entry
//! (pivoting within the row, so that the multiplier is at most one in magnitude), and the dense
//! LU runs on the remaining `(n - pairs)`-square Schur complement: for `paper-spatial`'s eight
//! variables and four circles a 4 x 4 factorisation instead of an 8 x 8 one. This is Gaussian
//! elimination in another pivot order, so the solution is the dense one's up to rounding.

use super::linear::Lu;
use super::scalar::C64;
use super::system::{Circle, PolySystem};

/// A row with (at most) two nonzero entries, at columns `cols`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PairRow {
    pub(crate) row: usize,
    pub(crate) cols: [usize; 2],
}

impl From<Circle> for PairRow {
    /// A circle equation's row in the affine Jacobian: `2c` and `2s` alone.
    fn from(c: Circle) -> PairRow {
        PairRow {
            row: c.equation,
            cols: [c.cos, c.sin],
        }
    }
}

/// The pair rows of `system`'s affine Jacobian: its circle equations' rows.
pub(crate) fn affine_pairs<S: PolySystem>(system: &S) -> Vec<PairRow> {
    system.circles().into_iter().map(PairRow::from).collect()
}

/// One pair row's elimination in the last factorisation.
#[derive(Clone, Copy, Debug)]
struct Pivot {
    /// The eliminated column and the one kept in the Schur complement.
    eliminated: usize,
    kept: usize,
    /// `1 / pivot` and `other / pivot`.
    inverse: C64,
    ratio: C64,
}

/// An LU solver of `n x n` complex matrices that eliminates declared pair rows first, and
/// falls back to the dense factorisation for a matrix whose pair rows have other nonzero
/// entries (or when the pairs declared are malformed).
#[derive(Clone, Debug)]
pub(crate) struct PairedLu {
    n: usize,
    pairs: Vec<PairRow>,
    /// The rows that are not pair rows, and the columns no pair touches (the Schur
    /// complement's rows; its columns are each pair's kept column, then these).
    rest_rows: Vec<usize>,
    free_cols: Vec<usize>,
    /// The entries (row-major indices) of the pair rows that must be zero.
    zeros: Vec<usize>,
    pivots: Vec<Pivot>,
    /// Entries of the eliminated columns in the rest rows (row-major, `rest x pairs`).
    eliminated: Vec<C64>,
    /// The Schur complement's right-hand side and its solve's work space.
    rhs: Vec<C64>,
    rhs_work: Vec<C64>,
    schur: Vec<C64>,
    inner: Lu,
    dense: Lu,
    /// Whether the last factorisation was the dense one.
    used_dense: bool,
    work: Vec<C64>,
}

impl PairedLu {
    /// A solver for `n x n` matrices whose rows `pairs[i].row` have nonzero entries only at
    /// `pairs[i].cols`. Pairs that name a row or column out of range or twice are ignored
    /// altogether (every solve is then dense).
    pub(crate) fn new(n: usize, pairs: &[PairRow]) -> PairedLu {
        let mut rows = vec![false; n];
        let mut cols = vec![false; n];
        let mark = |used: &mut [bool], i: usize| i < n && !std::mem::replace(&mut used[i], true);
        let valid = pairs.iter().all(|p| {
            mark(&mut rows, p.row) && mark(&mut cols, p.cols[0]) && mark(&mut cols, p.cols[1])
        });
        let pairs: Vec<PairRow> = if valid { pairs.to_vec() } else { Vec::new() };
        let row_used: Vec<bool> = (0..n).map(|r| pairs.iter().any(|p| p.row == r)).collect();
        let col_used: Vec<bool> = (0..n)
            .map(|c| pairs.iter().any(|p| p.cols.contains(&c)))
            .collect();
        let rest_rows: Vec<usize> = (0..n).filter(|&r| !row_used[r]).collect();
        let free_cols: Vec<usize> = (0..n).filter(|&c| !col_used[c]).collect();
        let k = n - pairs.len();
        let zeros = pairs
            .iter()
            .flat_map(|p| {
                (0..n)
                    .filter(|c| !p.cols.contains(c))
                    .map(move |c| p.row * n + c)
            })
            .collect();
        let zero = C64::new(0.0, 0.0);
        PairedLu {
            zeros,
            n,
            pivots: Vec::with_capacity(pairs.len()),
            eliminated: vec![zero; rest_rows.len() * pairs.len()],
            schur: vec![zero; k * k],
            inner: Lu::new(k),
            dense: Lu::new(n),
            used_dense: pairs.is_empty(),
            work: vec![zero; n],
            rhs: vec![zero; k],
            rhs_work: vec![zero; k],
            pairs,
            rest_rows,
            free_cols,
        }
    }

    /// Factors the row-major matrix `m`; `false` when it is singular (a pivot exactly zero or
    /// not finite).
    pub(crate) fn factor(&mut self, m: &[C64]) -> bool {
        let n = self.n;
        let zero = C64::new(0.0, 0.0);
        let sparse = !self.pairs.is_empty() && self.zeros.iter().all(|&i| m[i] == zero);
        self.used_dense = !sparse;
        if !sparse {
            return self.dense.factor(m);
        }
        self.pivots.clear();
        for p in &self.pairs {
            let (a, b) = (m[p.row * n + p.cols[0]], m[p.row * n + p.cols[1]]);
            let (eliminated, kept, pivot, other) = if a.norm_sqr() >= b.norm_sqr() {
                (p.cols[0], p.cols[1], a, b)
            } else {
                (p.cols[1], p.cols[0], b, a)
            };
            let mag = pivot.norm_sqr();
            if !(mag > 0.0 && mag.is_finite()) {
                return false;
            }
            let inverse = pivot.inv();
            self.pivots.push(Pivot {
                eliminated,
                kept,
                inverse,
                ratio: other * inverse,
            });
        }
        let (np, k) = (self.pairs.len(), n - self.pairs.len());
        for (r, &row) in self.rest_rows.iter().enumerate() {
            let src = &m[row * n..(row + 1) * n];
            let dst = &mut self.schur[r * k..(r + 1) * k];
            for (q, pv) in self.pivots.iter().enumerate() {
                let g = src[pv.eliminated];
                self.eliminated[r * np + q] = g;
                dst[q] = src[pv.kept] - pv.ratio * g;
            }
            for (q, &col) in self.free_cols.iter().enumerate() {
                dst[np + q] = src[col];
            }
        }
        self.inner.factor(&self.schur)
    }

    /// The ratio of the largest to the smallest pivot of the last factorisation (the pair
    /// rows' and the Schur complement's): a lower bound on the condition number.
    pub(crate) fn pivot_ratio(&self) -> f64 {
        if self.used_dense {
            return self.dense.pivot_ratio();
        }
        let (big, small) = self
            .pivots
            .iter()
            .fold(self.inner.pivot_range(), |(b, s), p| {
                let mag = 1.0 / p.inverse.norm();
                (b.max(mag), s.min(mag))
            });
        big / small
    }

    /// Solves `A x = b` in place with the last factorisation.
    pub(crate) fn solve(&mut self, b: &mut [C64]) {
        if self.used_dense {
            self.dense.solve(b, &mut self.work);
            return;
        }
        let np = self.pairs.len();
        // The eliminated unknowns' parts fixed by their pair rows: `x_e = beta - ratio x_kept`.
        let betas = &mut self.work[..np];
        for ((beta, p), pv) in betas.iter_mut().zip(&self.pairs).zip(&self.pivots) {
            *beta = b[p.row] * pv.inverse;
        }
        for (r, &row) in self.rest_rows.iter().enumerate() {
            let g = &self.eliminated[r * np..(r + 1) * np];
            self.rhs[r] = g
                .iter()
                .zip(betas.iter())
                .fold(b[row], |s, (g, beta)| s - g * beta);
        }
        self.inner.solve(&mut self.rhs, &mut self.rhs_work);
        let y = &self.rhs;
        for (q, pv) in self.pivots.iter().enumerate() {
            b[pv.kept] = y[q];
            b[pv.eliminated] = betas[q] - pv.ratio * y[q];
        }
        for (q, &col) in self.free_cols.iter().enumerate() {
            b[col] = y[np + q];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::homotopy::rng::Rng;
    use crate::homotopy::{Circle as PairCircle, Scalar, Structure};

    fn pair(row: usize, cols: [usize; 2]) -> PairRow {
        PairRow { row, cols }
    }

    /// A random `n x n` matrix whose `pairs` rows are `2c, 2s` at their columns (a circle
    /// row at a random complex point), everything else random.
    fn matrix(n: usize, pairs: &[PairRow], rng: &mut Rng) -> Vec<C64> {
        let mut m: Vec<C64> = (0..n * n).map(|_| rng.complex()).collect();
        for p in pairs {
            m[p.row * n..(p.row + 1) * n].fill(C64::new(0.0, 0.0));
            let c = rng.complex();
            let s = (C64::new(1.0, 0.0) - c * c).sqrt();
            m[p.row * n + p.cols[0]] = c * 2.0;
            m[p.row * n + p.cols[1]] = s * 2.0;
        }
        m
    }

    fn residual(m: &[C64], x: &[C64], b: &[C64]) -> f64 {
        let n = x.len();
        (0..n)
            .map(|r| {
                let s = (0..n).fold(C64::new(0.0, 0.0), |s, c| s + m[r * n + c] * x[c]);
                (s - b[r]).norm()
            })
            .fold(0.0, f64::max)
    }

    fn solves_like_dense(
        n: usize,
        pairs: &[PairRow],
        m: &[C64],
        dense_expected: bool,
        rng: &mut Rng,
    ) {
        let b: Vec<C64> = (0..n).map(|_| rng.complex()).collect();
        let mut paired = PairedLu::new(n, pairs);
        let mut dense = Lu::new(n);
        assert!(paired.factor(m) && dense.factor(m));
        assert_eq!(paired.used_dense, dense_expected);
        let (mut x, mut y) = (b.clone(), b.clone());
        let mut s = vec![C64::new(0.0, 0.0); n];
        paired.solve(&mut x);
        dense.solve(&mut y, &mut s);
        let scale = 1.0 + y.iter().map(|v| v.norm()).fold(0.0, f64::max);
        assert!(residual(m, &x, &b) < 1e-10 * scale, "residual");
        for (a, d) in x.iter().zip(&y) {
            assert!((a - d).norm() < 1e-9 * scale, "{a} against {d}");
        }
        let ratio = paired.pivot_ratio();
        assert!(ratio.is_finite() && ratio >= 1.0);
    }

    #[test]
    fn eliminating_circle_rows_solves_like_the_dense_lu() {
        let mut rng = Rng::new(7);
        // Circle rows first (as a zero-torque system has them), interleaved, and one whose
        // columns are not adjacent; with and without unpaired columns.
        let cases: Vec<(usize, Vec<PairRow>)> = vec![
            (8, (0..4).map(|i| pair(i, [2 * i, 2 * i + 1])).collect()),
            (5, vec![pair(3, [4, 0]), pair(1, [2, 3])]),
            (2, vec![pair(0, [0, 1])]),
        ];
        for (n, pairs) in &cases {
            for _ in 0..50 {
                let m = matrix(*n, pairs, &mut rng);
                solves_like_dense(*n, pairs, &m, false, &mut rng);
            }
        }
        // A circle at `c = 0` (one entry zero) and at `s = 0`: the pivot is the other.
        let pairs = &cases[0].1;
        for zeroed in [0, 1] {
            let mut m = matrix(8, pairs, &mut rng);
            m[pairs[2].row * 8 + pairs[2].cols[zeroed]] = C64::new(0.0, 0.0);
            solves_like_dense(8, pairs, &m, false, &mut rng);
        }
    }

    #[test]
    fn a_pair_row_with_other_entries_or_malformed_pairs_fall_back_to_the_dense_lu() {
        let mut rng = Rng::new(11);
        let pairs = [pair(0, [0, 1]), pair(1, [2, 3])];
        let mut m = matrix(4, &pairs, &mut rng);
        m[3] = C64::new(0.5, 0.0);
        solves_like_dense(4, &pairs, &m, true, &mut rng);
        for bad in [
            vec![pair(4, [0, 1])],
            vec![pair(0, [0, 1]), pair(1, [1, 2])],
        ] {
            let m = matrix(4, &[], &mut rng);
            solves_like_dense(4, &bad, &m, true, &mut rng);
        }
    }

    #[test]
    fn a_singular_matrix_is_refused() {
        let pairs = [pair(0, [0, 1])];
        let z = C64::new(0.0, 0.0);
        let one = C64::new(1.0, 0.0);
        // A zero circle row, then a Schur complement that is singular.
        let mut lu = PairedLu::new(2, &pairs);
        assert!(!lu.factor(&[z, z, one, one]));
        assert!(!lu.factor(&[one, one, one, one]));
        assert!(lu.factor(&[one, one, one, -one]));
    }

    /// Two angles' cosines and sines `(c1, s1, c2, s2)` with their circle rows, coupled by two
    /// bilinear rows (the shape of an arm's rest equations, with no arm).
    struct TwoAngles(Structure);

    impl crate::homotopy::PolySystem for TwoAngles {
        type BoxMemo = ();
        fn size(&self) -> usize {
            4
        }
        fn parameter_count(&self) -> usize {
            6
        }
        fn structure(&self) -> &Structure {
            &self.0
        }
        fn evaluate<T: Scalar>(
            &self,
            x: &[T],
            h: &[T],
            a: &[T],
            f: &mut [T],
            jac: Option<&mut [T]>,
        ) {
            let (c1, s1, c2, s2, h1, h2) = (x[0], x[1], x[2], x[3], h[0], h[1]);
            f[0] = c1 * c1 + s1 * s1 - h1 * h1;
            f[1] = a[0] * c1 * c2 + a[1] * s1 * h2 + a[2] * s2 * h1 - a[3] * h1 * h2;
            f[2] = c2 * c2 + s2 * s2 - h2 * h2;
            f[3] = a[4] * c1 * h2 + s1 * s2 - a[5] * h1 * h2;
            if let Some(j) = jac {
                let z = T::zero();
                // Row-major 4 x 6: by c1, s1, c2, s2, then h1, h2.
                let rows = [
                    [c1.scale(2.0), s1.scale(2.0), z, z, -h1.scale(2.0), z],
                    [
                        a[0] * c2,
                        a[1] * h2,
                        a[0] * c1,
                        a[2] * h1,
                        a[2] * s2 - a[3] * h2,
                        a[1] * s1 - a[3] * h1,
                    ],
                    [z, z, c2.scale(2.0), s2.scale(2.0), z, -h2.scale(2.0)],
                    [a[4] * h2, s2, z, s1, -(a[5] * h2), a[4] * c1 - a[5] * h1],
                ];
                for (r, row) in rows.iter().enumerate() {
                    j[r * 6..(r + 1) * 6].copy_from_slice(row);
                }
            }
        }
        fn parameter_derivative<T: Scalar>(
            &self,
            x: &[T],
            h: &[T],
            _: &[T],
            da: &[T],
            out: &mut [T],
        ) {
            let (c1, s1, c2, s2, h1, h2) = (x[0], x[1], x[2], x[3], h[0], h[1]);
            out[0] = T::zero();
            out[1] = da[0] * c1 * c2 + da[1] * s1 * h2 + da[2] * s2 * h1 - da[3] * h1 * h2;
            out[2] = T::zero();
            out[3] = da[4] * c1 * h2 - da[5] * h1 * h2;
        }
        fn circles(&self) -> Vec<PairCircle> {
            vec![
                PairCircle {
                    cos: 0,
                    sin: 1,
                    equation: 0,
                },
                PairCircle {
                    cos: 2,
                    sin: 3,
                    equation: 2,
                },
            ]
        }
    }

    #[test]
    fn a_systems_declared_circle_rows_are_eliminated() {
        use crate::homotopy::PolySystem;
        let structure = Structure::new(
            vec![vec![0, 1], vec![2, 3]],
            vec![vec![2, 0], vec![1, 1], vec![0, 2], vec![1, 1]],
        )
        .unwrap();
        let system = TwoAngles(structure);
        let n = system.size();
        let pairs = affine_pairs(&system);
        assert_eq!(pairs.len(), 2);
        let mut rng = Rng::new(3);
        let x: Vec<C64> = (0..n).map(|_| rng.complex()).collect();
        let a: Vec<C64> = (0..system.parameter_count())
            .map(|_| rng.complex())
            .collect();
        let (mut f, mut jac) = (vec![C64::new(0.0, 0.0); n], vec![C64::new(0.0, 0.0); n * n]);
        system.evaluate_affine(&x, &a, &mut f, Some(&mut jac));
        solves_like_dense(n, &pairs, &jac, false, &mut rng);
    }
}
