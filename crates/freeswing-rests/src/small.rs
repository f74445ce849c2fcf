//! Dense solves of small symmetric systems on the stack: the Levenberg-Marquardt steps of the
//! numeric solver (solved in the smaller of their two forms, at most the number of rest
//! equations: six task rows and the torque) and the Gram systems `DF DF^T` of the tracer's
//! minimum-norm Newton steps and tangents.

/// The largest Levenberg-Marquardt system: six task rows and the failed joint's torque.
pub(crate) const MAX_SMALL: usize = 7;

/// A `k x k` matrix, `k <= N`, row-major in a fixed array.
pub(crate) type SmallMatrix<const N: usize = MAX_SMALL> = [[f64; N]; N];

/// Solves `a x = b` for the symmetric `k x k` matrix `a` (in place: `b` becomes `x`): by
/// Cholesky, or by LU with partial pivoting when rounding spoils positive definiteness; `false`
/// when `a` is singular (a zero or non-finite pivot), with `b` then unspecified.
pub(crate) fn solve_symmetric<const N: usize>(
    a: &SmallMatrix<N>,
    k: usize,
    b: &mut [f64; N],
) -> bool {
    let mut work = *a;
    solve_symmetric_in_place(&mut work, k, b)
}

/// [`solve_symmetric`] on a matrix it may overwrite (its contents are unspecified afterwards):
/// Cholesky works in its lower triangle; where it fails, the matrix is restored from its upper
/// triangle and the diagonal for the LU fallback.
pub(crate) fn solve_symmetric_in_place<const N: usize>(
    a: &mut SmallMatrix<N>,
    k: usize,
    b: &mut [f64; N],
) -> bool {
    let mut diagonal = [0.0; N];
    for (i, d) in diagonal[..k].iter_mut().enumerate() {
        *d = a[i][i];
    }
    if cholesky_in_place(a, k, b) {
        return true;
    }
    for i in 0..k {
        a[i][i] = diagonal[i];
        for j in 0..i {
            a[i][j] = a[j][i];
        }
    }
    lu_solve(a, k, b)
}

/// Cholesky `a = L L^T` with `L` written over the lower triangle of `a` (the upper triangle
/// untouched), then the two triangular solves on `b`; `false` at a pivot that is not positive
/// and finite (with `b` unchanged).
fn cholesky_in_place<const N: usize>(l: &mut SmallMatrix<N>, k: usize, b: &mut [f64; N]) -> bool {
    for i in 0..k {
        let (done, rest) = l.split_at_mut(i);
        let row = &mut rest[0];
        for (j, lj) in done.iter().enumerate() {
            row[j] = (row[j] - dot(&row[..j], &lj[..j])) / lj[j];
        }
        let s = row[i] - dot(&row[..i], &row[..i]);
        if !(s > 0.0 && s.is_finite()) {
            return false;
        }
        row[i] = s.sqrt();
    }
    let mut y = *b;
    for i in 0..k {
        y[i] = (y[i] - dot(&l[i][..i], &y[..i])) / l[i][i];
    }
    for i in (0..k).rev() {
        y[i] = (y[i] - (i + 1..k).map(|p| l[p][i] * y[p]).sum::<f64>()) / l[i][i];
    }
    *b = y;
    true
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn lu_solve<const N: usize>(a: &SmallMatrix<N>, k: usize, b: &mut [f64; N]) -> bool {
    let mut m = *a;
    let mut x = *b;
    for col in 0..k {
        let pivot = (col..k)
            .max_by(|&r, &s| m[r][col].abs().total_cmp(&m[s][col].abs()))
            .unwrap_or(col);
        let p = m[pivot][col];
        if p == 0.0 || !p.is_finite() {
            return false;
        }
        m.swap(col, pivot);
        x.swap(col, pivot);
        for r in col + 1..k {
            let f = m[r][col] / p;
            for c in col..k {
                m[r][c] -= f * m[col][c];
            }
            x[r] -= f * x[col];
        }
    }
    for i in (0..k).rev() {
        x[i] = (x[i] - (i + 1..k).map(|c| m[i][c] * x[c]).sum::<f64>()) / m[i][i];
    }
    if x[..k].iter().all(|v| v.is_finite()) {
        *b = x;
        true
    } else {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn product(a: &SmallMatrix, k: usize, x: &[f64; MAX_SMALL]) -> [f64; MAX_SMALL] {
        let mut out = [0.0; MAX_SMALL];
        for i in 0..k {
            out[i] = (0..k).map(|j| a[i][j] * x[j]).sum();
        }
        out
    }

    #[test]
    fn positive_definite_indefinite_and_singular_systems() {
        // J J^T + mu I for a 3 x 5 J: positive definite, by Cholesky.
        let j = [
            [1.0, -0.5, 2.0, 0.25, 0.0],
            [0.0, 1.5, -1.0, 0.5, 3.0],
            [2.0, 0.0, 0.5, -1.0, 1.0],
        ];
        let mut a = [[0.0; MAX_SMALL]; MAX_SMALL];
        for r in 0..3 {
            for c in 0..3 {
                a[r][c] = (0..5).map(|i| j[r][i] * j[c][i]).sum::<f64>()
                    + if r == c { 1e-3 } else { 0.0 };
            }
        }
        let x = [0.5, -2.0, 1.25, 0.0, 0.0, 0.0, 0.0];
        let mut b = product(&a, 3, &x);
        assert!(solve_symmetric(&a, 3, &mut b));
        assert!((0..3).all(|i| (b[i] - x[i]).abs() < 1e-12), "{b:?}");
        // Symmetric but indefinite: Cholesky refuses, LU solves.
        let mut s = [[0.0; MAX_SMALL]; MAX_SMALL];
        s[0][1] = 1.0;
        s[1][0] = 1.0;
        s[2][2] = -2.0;
        let mut b = product(&s, 3, &x);
        assert!(!cholesky_in_place(&mut s.clone(), 3, &mut b.clone()));
        assert!(solve_symmetric(&s, 3, &mut b));
        assert!((0..3).all(|i| (b[i] - x[i]).abs() < 1e-14), "{b:?}");
        // Singular: refused.
        let mut z = [[0.0; MAX_SMALL]; MAX_SMALL];
        z[0][0] = 1.0;
        z[1][1] = 1.0;
        let mut b = [1.0; MAX_SMALL];
        assert!(!solve_symmetric(&z, 3, &mut b));
        // The largest size.
        let mut big = [[0.0; MAX_SMALL]; MAX_SMALL];
        for (i, row) in big.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = 1.0 / (1.0 + i as f64 + c as f64) + if i == c { 1.0 } else { 0.0 };
            }
        }
        let x = [1.0, -1.0, 2.0, -2.0, 0.5, 0.25, -3.0];
        let mut b = product(&big, MAX_SMALL, &x);
        assert!(solve_symmetric(&big, MAX_SMALL, &mut b));
        assert!((0..MAX_SMALL).all(|i| (b[i] - x[i]).abs() < 1e-12), "{b:?}");
    }
}
