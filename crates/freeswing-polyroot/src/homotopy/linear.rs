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
            for r in col..n {
                let v = a[r * n + col].norm_sqr();
                if v > best {
                    best = v;
                    row = r;
                }
            }
            if best.is_nan() || best <= 0.0 || best.is_infinite() {
                return false;
            }
            if row != col {
                for c in 0..n {
                    a.swap(row * n + c, col * n + c);
                }
                self.perm.swap(row, col);
            }
            let piv = a[col * n + col];
            let mag = best.sqrt();
            big = big.max(mag);
            small = small.min(mag);
            let inv = piv.inv();
            for r in col + 1..n {
                let f = a[r * n + col] * inv;
                a[r * n + col] = f;
                if f.re == 0.0 && f.im == 0.0 {
                    continue;
                }
                for c in col + 1..n {
                    let v = a[col * n + c];
                    a[r * n + c] -= f * v;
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

    /// Solves `A x = b` in place (`b` becomes `x`), with the factorisation of `A`.
    pub(crate) fn solve(&self, b: &mut [C64], scratch: &mut [C64]) {
        let n = self.n;
        let a = &self.a;
        for i in 0..n {
            scratch[i] = b[self.perm[i]];
        }
        for i in 0..n {
            let mut s = scratch[i];
            for j in 0..i {
                s -= a[i * n + j] * scratch[j];
            }
            scratch[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = scratch[i];
            for j in i + 1..n {
                s -= a[i * n + j] * scratch[j];
            }
            scratch[i] = s / a[i * n + i];
        }
        b[..n].copy_from_slice(&scratch[..n]);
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
