//! Singular values by one-sided Jacobi rotations (Hestenes): the smallest of a small wide matrix
//! with its singular vectors, and every one of any matrix. Jacobi is accurate to high relative
//! precision even for the small singular values that matter here (the boundary is where the
//! smallest one vanishes; a family's dimension is how many vanish), needs no allocation beyond
//! reusable scratch for the triplet, and its work is bounded by a sweep limit.

use nalgebra::DMatrix;

/// Most sweeps before giving up (convergence is quadratic; a handful suffice in practice).
const MAX_SWEEPS: usize = 100;

/// Scratch for [`smallest_singular_triplet`].
#[derive(Clone, Debug, Default)]
pub(crate) struct JacobiScratch {
    /// Columns of `A^T` being orthogonalised (n x p, column-major).
    w: Vec<f64>,
    /// Accumulated rotations (p x p, column-major).
    v: Vec<f64>,
}

/// The smallest singular value `sigma` of the `p x n` matrix `a` (`p <= n`), with a left singular
/// vector `u` (length p) and right singular vector `v` (length n) such that `u^T a v = sigma`.
/// Returns `None` if the sweeps do not converge.
pub(crate) fn smallest_singular_triplet(
    a: &DMatrix<f64>,
    scratch: &mut JacobiScratch,
    u_out: &mut Vec<f64>,
    v_out: &mut Vec<f64>,
) -> Option<f64> {
    let (p, n) = a.shape();
    debug_assert!(p <= n);
    scratch.w.clear();
    // Column i of W is row i of A.
    for i in 0..p {
        scratch.w.extend((0..n).map(|c| a[(i, c)]));
    }
    scratch.v.clear();
    scratch.v.resize(p * p, 0.0);
    for i in 0..p {
        scratch.v[i * p + i] = 1.0;
    }
    let w = &mut scratch.w;
    let v = &mut scratch.v;
    if !orthogonalise(w, p, n, Some(v)) {
        return None;
    }
    let norm = |i: usize| {
        (0..n)
            .map(|r| w[i * n + r] * w[i * n + r])
            .sum::<f64>()
            .sqrt()
    };
    let (idx, sigma) = (0..p)
        .map(|i| (i, norm(i)))
        .fold((0, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b });
    u_out.clear();
    u_out.extend((0..p).map(|r| v[idx * p + r]));
    v_out.clear();
    if sigma > 0.0 {
        v_out.extend((0..n).map(|r| w[idx * n + r] / sigma));
    } else {
        // Exactly rank deficient: any unit vector orthogonal to the other columns' span serves;
        // the gradient formula is one-sided there anyway. Use the null direction of A, found as a
        // unit vector orthogonal to all non-zero columns of W (Gram-Schmidt on the basis vectors).
        let mut best = vec![0.0; n];
        for e in 0..n {
            let mut x = vec![0.0; n];
            x[e] = 1.0;
            for i in (0..p).filter(|&i| i != idx) {
                let ni = norm(i);
                if ni > 0.0 {
                    let d: f64 = (0..n).map(|r| x[r] * w[i * n + r]).sum::<f64>() / (ni * ni);
                    for r in 0..n {
                        x[r] -= d * w[i * n + r];
                    }
                }
            }
            let nx = x.iter().map(|y| y * y).sum::<f64>().sqrt();
            if nx > 0.5 {
                best = x.iter().map(|y| y / nx).collect();
                break;
            }
        }
        v_out.extend(best);
    }
    Some(sigma)
}

/// One-sided Jacobi: rotates the `count` vectors of length `len` held in `w` (vector `i` at
/// `w[i * len..]`) until every pair is orthogonal to rounding, accumulating the rotations in `v`
/// (`count x count`, column-major) when given. `false` if the sweeps do not converge.
fn orthogonalise(w: &mut [f64], count: usize, len: usize, mut v: Option<&mut Vec<f64>>) -> bool {
    let (p, n) = (count, len);
    // Vectors below rounding of the largest one are numerically zero: rotating them against the
    // others only stirs rounding noise.
    let frob2: f64 = w.iter().map(|x| x * x).sum();
    let negligible = (f64::EPSILON * f64::EPSILON) * frob2;
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for i in 0..p {
            for j in i + 1..p {
                let (mut alpha, mut beta, mut gamma) = (0.0, 0.0, 0.0);
                for r in 0..n {
                    let (x, y) = (w[i * n + r], w[j * n + r]);
                    alpha += x * x;
                    beta += y * y;
                    gamma += x * y;
                }
                // Orthogonal to rounding: a few units in the last place relative to the norms
                // (a threshold of one unit lets rounding recreate what a rotation removed, and
                // the sweeps never end).
                if gamma == 0.0
                    || alpha.min(beta) <= negligible
                    || gamma.abs() <= 4.0 * n as f64 * f64::EPSILON * (alpha * beta).sqrt()
                {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let t = if zeta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for r in 0..n {
                    let (x, y) = (w[i * n + r], w[j * n + r]);
                    w[i * n + r] = c * x - s * y;
                    w[j * n + r] = s * x + c * y;
                }
                if let Some(v) = v.as_deref_mut() {
                    for r in 0..p {
                        let (x, y) = (v[i * p + r], v[j * p + r]);
                        v[i * p + r] = c * x - s * y;
                        v[j * p + r] = s * x + c * y;
                    }
                }
            }
        }
        if !rotated {
            return true;
        }
    }
    false
}

/// Every singular value of `a` (any shape), largest first, by the same one-sided Jacobi
/// rotations (on the rows of a wide matrix, the columns of a tall one): accurate to high
/// relative precision, so that a rank read off them (values against the largest) is not spoiled
/// by an absolute error as a bidiagonalising SVD's can be. `None` if the sweeps do not converge.
///
/// ```
/// use freeswing_gravity::singular_values;
/// use freeswing_model::nalgebra::DMatrix;
/// let a = DMatrix::from_row_slice(2, 3, &[3.0, 0.0, 0.0, 0.0, 4.0, 0.0]);
/// assert_eq!(singular_values(&a), Some(vec![4.0, 3.0]));
/// ```
pub fn singular_values(a: &DMatrix<f64>) -> Option<Vec<f64>> {
    let (rows, cols) = a.shape();
    let (count, len) = (rows.min(cols), rows.max(cols));
    let mut w = Vec::with_capacity(count * len);
    if rows <= cols {
        for i in 0..rows {
            w.extend((0..cols).map(|c| a[(i, c)]));
        }
    } else {
        w.extend_from_slice(a.as_slice());
    }
    if !orthogonalise(&mut w, count, len, None) {
        return None;
    }
    let mut values: Vec<f64> = w
        .chunks_exact(len.max(1))
        .take(count)
        .map(|x| x.iter().map(|y| y * y).sum::<f64>().sqrt())
        .collect();
    values.sort_by(|x, y| y.total_cmp(x));
    Some(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_smallest_singular_value_and_pairs_the_vectors() {
        for (p, n) in [(1, 3), (2, 2), (3, 5), (4, 7), (4, 4)] {
            let a = DMatrix::from_fn(p, n, |r, c| {
                ((r * 7 + c * 3 + 1) as f64).sin() * if r == p - 1 { 40.0 } else { 1.0 }
            });
            let mut s = JacobiScratch::default();
            let (mut u, mut v) = (Vec::new(), Vec::new());
            let sigma = smallest_singular_triplet(&a, &mut s, &mut u, &mut v).unwrap();
            let reference = a.clone().singular_values().min();
            assert!(
                (sigma - reference).abs() <= 1e-12 * a.norm(),
                "{p}x{n}: {sigma} {reference}"
            );
            let u = nalgebra::DVector::from_vec(u);
            let v = nalgebra::DVector::from_vec(v);
            assert!(((u.transpose() * &a * &v)[(0, 0)] - sigma).abs() < 1e-12 * a.norm());
            assert!((u.norm() - 1.0).abs() < 1e-12 && (v.norm() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn repeated_columns_converge() {
        // Two pairs of equal columns and a torque row along one axis (a random arm with
        // coincident joint axes once made the sweeps go on for ever).
        let a = DMatrix::from_row_slice(
            4,
            5,
            &[
                0.6972234912118114,
                0.357078534802444,
                0.357078534802444,
                -1.022010761806919,
                -1.022010761806919,
                -1.0208185492243533,
                -0.8593129386938951,
                -0.8593129386938951,
                -0.642396557211478,
                -0.642396557211478,
                0.9279862603510931,
                0.3661641617862158,
                0.3661641617862158,
                -0.1252654819187805,
                -0.1252654819187805,
                30.203319072410494,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        );
        let mut s = JacobiScratch::default();
        let (mut u, mut v) = (Vec::new(), Vec::new());
        let sigma = smallest_singular_triplet(&a, &mut s, &mut u, &mut v).unwrap();
        assert!(sigma < 1e-12, "{sigma}");
    }

    #[test]
    fn rank_deficient_matrix_has_zero_smallest_value() {
        let a = DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0]);
        let mut s = JacobiScratch::default();
        let (mut u, mut v) = (Vec::new(), Vec::new());
        let sigma = smallest_singular_triplet(&a, &mut s, &mut u, &mut v).unwrap();
        assert!(sigma < 1e-14);
        assert_eq!(v.len(), 3);
        assert!(u.iter().chain(&v).all(|x| x.is_finite()));
    }

    /// The smallest singular value of a 2 x n matrix to full relative accuracy, independently of
    /// any SVD: by Cauchy-Binet, `sigma_1 sigma_2 = sqrt(sum of squared 2 x 2 minors)`, and
    /// `sigma_1` (the larger) from the 2 x 2 Gram matrix without cancellation.
    fn two_row_sigma_min(a: &DMatrix<f64>) -> f64 {
        let n = a.ncols();
        let mut minors = 0.0;
        for i in 0..n {
            for j in i + 1..n {
                let m = a[(0, i)] * a[(1, j)] - a[(0, j)] * a[(1, i)];
                minors += m * m;
            }
        }
        let (r0, r1) = (a.row(0), a.row(1));
        let (p, q, r) = (r0.dot(&r0), r1.dot(&r1), r0.dot(&r1));
        let max2 = 0.5 * (p + q) + (0.25 * (p - q) * (p - q) + r * r).sqrt();
        minors.sqrt() / max2.sqrt()
    }

    /// Graded matrices (rows and columns of very different sizes, as the augmented Jacobian's
    /// torque row is `M g L` times its position rows and joints near the tip move it little):
    /// one-sided Jacobi keeps the smallest singular value to full relative accuracy where a
    /// bidiagonalising SVD (nalgebra's) loses it completely (it returns 0); and near rank loss
    /// (a fold) with a heavy torque row Jacobi is at least as accurate. This is why the specifier
    /// and the tracer use this routine.
    #[test]
    fn graded_matrices_keep_relative_accuracy_where_nalgebra_does_not() {
        let b = DMatrix::from_fn(2, 5, |r, c| {
            ((14 + r * 7 + c * 3) as f64).sin() + if r == c { 1.5 } else { 0.0 }
        });
        let sigma = |a: &DMatrix<f64>| {
            let mut s = JacobiScratch::default();
            let (mut u, mut v) = (Vec::new(), Vec::new());
            let jacobi = smallest_singular_triplet(a, &mut s, &mut u, &mut v).unwrap();
            (jacobi, a.clone().singular_values().min())
        };
        for scale in [1e-12, 1e-14] {
            // Row 2 and the later columns graded down.
            let a = DMatrix::from_fn(2, 5, |r, c| {
                b[(r, c)] * if r == 1 { scale } else { 1.0 } * scale.powf(c as f64 / 4.0)
            });
            let reference = two_row_sigma_min(&a);
            let (jacobi, nalgebra) = sigma(&a);
            assert!(
                (jacobi - reference).abs() <= 1e-14 * reference,
                "{scale:e}: Jacobi {jacobi:e} vs {reference:e}"
            );
            assert!(
                (nalgebra - reference).abs() > 0.5 * reference,
                "{scale:e}: nalgebra {nalgebra:e} vs {reference:e} (the advantage is gone)"
            );
        }
        for scale in [1e-6, 1e-9, 1e-12] {
            // A torque row 100 times the position row and nearly parallel to it.
            let a = DMatrix::from_fn(2, 5, |r, c| {
                if r == 0 {
                    b[(0, c)]
                } else {
                    100.0 * (b[(0, c)] + scale * b[(1, c)])
                }
            });
            let reference = two_row_sigma_min(&a);
            let (jacobi, nalgebra) = sigma(&a);
            let (ej, en) = (
                (jacobi - reference).abs() / reference,
                (nalgebra - reference).abs() / reference,
            );
            assert!(
                ej <= en.max(1e-15),
                "{scale:e}: Jacobi {ej:e}, nalgebra {en:e}"
            );
        }
    }

    #[test]
    fn every_singular_value_matches_nalgebras_on_random_matrices_of_any_shape() {
        let mut seed = 11u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for (r, c) in [(1, 1), (2, 5), (4, 4), (7, 3), (5, 8), (8, 2)] {
            let a = DMatrix::from_fn(r, c, |_, _| next());
            let got = super::singular_values(&a).unwrap();
            let mut want: Vec<f64> = a.singular_values().iter().copied().collect();
            want.sort_by(|x, y| y.total_cmp(x));
            assert_eq!(got.len(), r.min(c));
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).abs() <= 1e-12 * want[0],
                    "{r} x {c}: {got:?} vs {want:?}"
                );
            }
        }
        // A rank-deficient matrix: its last value is zero to rounding.
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0]);
        let sv = super::singular_values(&a).unwrap();
        assert!(sv[2] <= 1e-14 * sv[0], "{sv:?}");
    }
}
