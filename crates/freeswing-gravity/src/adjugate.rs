//! Determinants and adjugates of small square matrices, robust at singular matrices (where the
//! adjugate is still defined and the boundary specifier's gradient needs it, eq. 36).

use nalgebra::DMatrix;

/// The determinant of the `n x n` column-major matrix in `a` (destroyed), by Gaussian elimination
/// with partial pivoting; closed forms for `n <= 3`.
pub(crate) fn det_in_place(a: &mut [f64], n: usize) -> f64 {
    match n {
        0 => 1.0,
        1 => a[0],
        2 => a[0] * a[3] - a[2] * a[1],
        3 => {
            // columns: a[0..3], a[3..6], a[6..9]; entry (r, c) = a[c * 3 + r]
            a[0] * (a[4] * a[8] - a[7] * a[5]) - a[3] * (a[1] * a[8] - a[7] * a[2])
                + a[6] * (a[1] * a[5] - a[4] * a[2])
        }
        _ => {
            let mut det = 1.0;
            for col in 0..n {
                let mut p = col;
                let mut best = a[col * n + col].abs();
                for r in col + 1..n {
                    let v = a[col * n + r].abs();
                    if v > best {
                        best = v;
                        p = r;
                    }
                }
                if best == 0.0 {
                    return 0.0;
                }
                if p != col {
                    for c in col..n {
                        a.swap(c * n + p, c * n + col);
                    }
                    det = -det;
                }
                let pivot = a[col * n + col];
                det *= pivot;
                for r in col + 1..n {
                    let f = a[col * n + r] / pivot;
                    if f != 0.0 {
                        for c in col + 1..n {
                            a[c * n + r] -= f * a[c * n + col];
                        }
                    }
                }
            }
            det
        }
    }
}

/// The determinant of `m` and its adjugate (`adj(m) m = det(m) I`) into `adj`, by cofactors, with
/// `scratch` holding at least `(n-1)^2` values. Exact for singular matrices too.
pub(crate) fn det_and_adjugate(
    m: &DMatrix<f64>,
    adj: &mut DMatrix<f64>,
    scratch: &mut Vec<f64>,
) -> f64 {
    let n = m.nrows();
    if adj.shape() != (n, n) {
        *adj = DMatrix::zeros(n, n);
    }
    if n == 1 {
        adj[(0, 0)] = 1.0;
        return m[(0, 0)];
    }
    let k = n - 1;
    scratch.resize(k * k, 0.0);
    let mut det = 0.0;
    for r in 0..n {
        for c in 0..n {
            // Minor without row r and column c, column-major.
            let mut idx = 0;
            for cc in (0..n).filter(|&x| x != c) {
                for rr in (0..n).filter(|&x| x != r) {
                    scratch[idx] = m[(rr, cc)];
                    idx += 1;
                }
            }
            let minor = det_in_place(scratch, k);
            let cof = if (r + c) % 2 == 0 { minor } else { -minor };
            adj[(c, r)] = cof;
            if r == 0 {
                det += m[(0, c)] * cof;
            }
        }
    }
    det
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(m: DMatrix<f64>) {
        let n = m.nrows();
        let mut adj = DMatrix::zeros(n, n);
        let mut s = Vec::new();
        let det = det_and_adjugate(&m, &mut adj, &mut s);
        let reference = m.clone().determinant();
        assert!(
            (det - reference).abs() < 1e-12 * (1.0 + reference.abs()),
            "{det} {reference}"
        );
        let prod = &adj * &m;
        let expected = DMatrix::identity(n, n) * det;
        assert!((prod - expected).abs().max() < 1e-11, "{m}");
        let mut buf: Vec<f64> = m.as_slice().to_vec();
        assert!((det_in_place(&mut buf, n) - reference).abs() < 1e-12 * (1.0 + reference.abs()));
    }

    #[test]
    fn adjugate_identity_holds_for_regular_and_singular_matrices() {
        for n in 1..=7 {
            let m = DMatrix::from_fn(n, n, |r, c| {
                ((r * 7 + c * 3) as f64).sin() + if r == c { 0.5 } else { 0.0 }
            });
            check(m.clone());
            // Singular: repeat a column.
            if n >= 2 {
                let mut s = m.clone();
                let col = s.column(0).into_owned();
                s.set_column(n - 1, &col);
                check(s);
            }
        }
        // Rank n-1 matrix: the adjugate is non-zero (rank one).
        let m = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        let mut adj = DMatrix::zeros(3, 3);
        let det = det_and_adjugate(&m, &mut adj, &mut Vec::new());
        assert!(det.abs() < 1e-12);
        assert!(adj.abs().max() > 1.0);
    }
}
