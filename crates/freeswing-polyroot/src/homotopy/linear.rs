//! Dense complex linear solves for the small square systems of path tracking: Gaussian
//! elimination with partial pivoting in caller-owned buffers (no allocation per solve).

use super::scalar::C64;

/// An LU factorisation of an `n x n` complex matrix, rows permuted, in reusable storage.
#[derive(Clone, Debug, Default)]
pub(crate) struct Lu {
    n: usize,
    a: Vec<C64>,
    perm: Vec<usize>,
    /// Largest and smallest pivot magnitudes: their ratio is a cheap lower bound on the
    /// condition number.
    pivots: (f64, f64),
}

impl Lu {
    pub(crate) fn new(n: usize) -> Lu {
        Lu {
            n,
            a: vec![C64::new(0.0, 0.0); n * n],
            perm: (0..n).collect(),
            pivots: (0.0, 0.0),
        }
    }

    /// Factors the row-major matrix `m`; `false` when a pivot is exactly zero or not finite.
    /// Rows are worked on as slices (no index checks in the elimination's inner loop).
    pub(crate) fn factor(&mut self, m: &[C64]) -> bool {
        let n = self.n;
        self.a.copy_from_slice(&m[..n * n]);
        for (i, p) in self.perm.iter_mut().enumerate() {
            *p = i;
        }
        let (mut big, mut small) = (0.0f64, f64::INFINITY);
        let a = &mut self.a;
        for col in 0..n {
            let (mut best, mut row) = (-1.0, col);
            for (r, v) in a[col * n..].chunks_exact(n).enumerate() {
                let v = v[col].norm_sqr();
                if v > best {
                    best = v;
                    row = col + r;
                }
            }
            if best.is_nan() || best <= 0.0 || best.is_infinite() {
                return false;
            }
            if row != col {
                let (upper, lower) = a.split_at_mut(row * n);
                upper[col * n..(col + 1) * n].swap_with_slice(&mut lower[..n]);
                self.perm.swap(row, col);
            }
            let mag = best.sqrt();
            big = big.max(mag);
            small = small.min(mag);
            let (upper, lower) = a.split_at_mut((col + 1) * n);
            let pivot_row = &upper[col * n..];
            let inv = pivot_row[col].inv();
            let pivot_tail = &pivot_row[col + 1..];
            for row in lower.chunks_exact_mut(n) {
                let f = row[col] * inv;
                row[col] = f;
                if f.re == 0.0 && f.im == 0.0 {
                    continue;
                }
                for (x, p) in row[col + 1..].iter_mut().zip(pivot_tail) {
                    *x -= f * p;
                }
            }
        }
        self.pivots = (big, small);
        true
    }

    /// The ratio of the largest to the smallest pivot (a lower bound on the condition number).
    pub(crate) fn pivot_ratio(&self) -> f64 {
        self.pivots.0 / self.pivots.1
    }

    /// The largest and smallest pivot magnitudes.
    pub(crate) fn pivot_range(&self) -> (f64, f64) {
        self.pivots
    }

    /// Solves `A x = b` in place (`b` becomes `x`), with the factorisation of `A`.
    pub(crate) fn solve(&self, b: &mut [C64], scratch: &mut [C64]) {
        let n = self.n;
        let y = &mut scratch[..n];
        for (yi, &p) in y.iter_mut().zip(&self.perm) {
            *yi = b[p];
        }
        for (i, row) in self.a.chunks_exact(n).enumerate() {
            let s = row[..i]
                .iter()
                .zip(&y[..i])
                .fold(y[i], |s, (l, v)| s - l * v);
            y[i] = s;
        }
        for (i, row) in self.a.chunks_exact(n).enumerate().rev() {
            let s = row[i + 1..]
                .iter()
                .zip(&y[i + 1..])
                .fold(y[i], |s, (u, v)| s - u * v);
            y[i] = s / row[i];
        }
        b[..n].copy_from_slice(y);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_permuted_system() {
        let c = |re: f64, im: f64| C64::new(re, im);
        // A zero in the top-left corner forces a row exchange.
        let m = [c(0.0, 0.0), c(2.0, 1.0), c(1.0, -1.0), c(3.0, 0.0)];
        let x = [c(0.5, 2.0), c(-1.0, 0.25)];
        let mut b = [m[0] * x[0] + m[1] * x[1], m[2] * x[0] + m[3] * x[1]];
        let mut lu = Lu::new(2);
        assert!(lu.factor(&m));
        let mut s = [c(0.0, 0.0); 2];
        lu.solve(&mut b, &mut s);
        for i in 0..2 {
            assert!((b[i] - x[i]).norm() < 1e-14);
        }
        assert!(
            !lu.factor(&[c(1.0, 0.0), c(2.0, 0.0), c(2.0, 0.0), c(4.0, 0.0)])
                || lu.pivot_ratio() > 1e15
        );
    }
}
