//! The two pieces of Newton's method for an underdetermined system `F(x) = 0` that the tracer's
//! corrector and the extremes' restoration share: how far a point is from the solution set, and
//! the minimum-norm step towards it.

use nalgebra::{DMatrix, DVector};

use crate::small::solve_symmetric_in_place;

/// The largest `|f_i| / |grad f_i|` over the equations: each equation's distance from its
/// level set in joint space to first order (0 for a satisfied equation, infinite for an
/// unsatisfied one with a zero gradient).
#[inline]
pub fn distance(f: &DVector<f64>, df: &DMatrix<f64>) -> f64 {
    (0..f.len())
        .map(|i| {
            let g = df.row(i).norm();
            if f[i] == 0.0 {
                0.0
            } else if g > 0.0 {
                f[i].abs() / g
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

/// Gram systems up to this many rows are solved on the stack; larger ones (arms of more than
/// about eight joints on the extended systems) by a heap LU.
const STACK_ROWS: usize = 16;

/// Solves `(DF DF^T) y = b` in place (`b` becomes `y`, one entry per row of `df`): the Gram
/// matrix is symmetric, positive definite where `DF` has full row rank, so by Cholesky (LU
/// where rounding spoils definiteness, see `small::solve_symmetric_in_place`); `false` when it is singular or
/// the solution is not finite, with `b` then unspecified.
#[inline]
pub fn gram_solve(df: &DMatrix<f64>, b: &mut [f64]) -> bool {
    debug_assert_eq!(b.len(), df.nrows());
    match df.nrows() {
        0 => true,
        k if k <= 8 => gram_solve_on_stack::<8>(df, b),
        k if k <= 12 => gram_solve_on_stack::<12>(df, b),
        k if k <= STACK_ROWS => gram_solve_on_stack::<STACK_ROWS>(df, b),
        _ => match (df * df.transpose())
            .lu()
            .solve(&DVector::from_column_slice(b))
        {
            Some(y) if y.iter().all(|v| v.is_finite()) => {
                b.copy_from_slice(y.as_slice());
                true
            }
            _ => false,
        },
    }
}

fn gram_solve_on_stack<const N: usize>(df: &DMatrix<f64>, b: &mut [f64]) -> bool {
    let k = df.nrows();
    let mut gram = [[0.0; N]; N];
    // Column by column (the storage order), the lower triangle, mirrored after.
    for col in df.as_slice().chunks_exact(k) {
        for (i, &ci) in col.iter().enumerate() {
            for (g, &cj) in gram[i][..=i].iter_mut().zip(&col[..=i]) {
                *g += ci * cj;
            }
        }
    }
    for i in 0..k {
        for j in 0..i {
            gram[j][i] = gram[i][j];
        }
    }
    let mut y = [0.0; N];
    y[..k].copy_from_slice(b);
    if !solve_symmetric_in_place(&mut gram, k, &mut y) || !y[..k].iter().all(|v| v.is_finite()) {
        return false;
    }
    b.copy_from_slice(&y[..k]);
    true
}

/// Adds to `x` the Newton step `-DF^+ F` (`DF^+` the pseudo-inverse), shortened to `max_move`:
/// the minimum-norm step `-DF^T (DF DF^T)^-1 F` when there are no more equations than
/// unknowns, the least-squares step `-(DF^T DF)^-1 DF^T F` when there are more (a targeted
/// solve that holds some joints still); `false` (and `x` unchanged) when the Gram matrix is
/// singular or the step is not finite. Allocates nothing for up to 16 equations and 32
/// unknowns, no more equations than unknowns.
#[inline]
pub fn min_norm_step_into(
    f: &DVector<f64>,
    df: &DMatrix<f64>,
    max_move: f64,
    x: &mut DVector<f64>,
) -> bool {
    let (rows, cols) = df.shape();
    if rows > cols {
        return add_least_squares_step(f, df, max_move, x);
    }
    if rows <= STACK_ROWS && cols <= 2 * STACK_ROWS {
        let (mut y, mut step) = ([0.0; STACK_ROWS], [0.0; 2 * STACK_ROWS]);
        add_step(f, df, max_move, &mut y[..rows], &mut step[..cols], x)
    } else {
        add_step(
            f,
            df,
            max_move,
            &mut vec![0.0; rows],
            &mut vec![0.0; cols],
            x,
        )
    }
}

/// The Newton step `-DF^+ F` of [`min_norm_step_into`], shortened to `max_move`; `None` when
/// the Gram matrix is singular or the step is not finite.
#[inline]
pub fn min_norm_step(f: &DVector<f64>, df: &DMatrix<f64>, max_move: f64) -> Option<DVector<f64>> {
    let mut step = DVector::zeros(df.ncols());
    min_norm_step_into(f, df, max_move, &mut step).then_some(step)
}

/// [`min_norm_step_into`] with its scratch: `y` one entry per equation, `step` one per unknown.
fn add_step(
    f: &DVector<f64>,
    df: &DMatrix<f64>,
    max_move: f64,
    y: &mut [f64],
    step: &mut [f64],
    x: &mut DVector<f64>,
) -> bool {
    let rows = y.len();
    if rows == 0 {
        return true;
    }
    y.copy_from_slice(f.as_slice());
    if !gram_solve(df, y) {
        return false;
    }
    for (s, col) in step.iter_mut().zip(df.as_slice().chunks_exact(rows)) {
        *s = -col.iter().zip(y.iter()).map(|(a, b)| a * b).sum::<f64>();
    }
    add_capped(step, 1.0, max_move, x)
}

/// Adds `sign * step` to `x`, shortened to `max_move`; `false` (and `x` unchanged) when the
/// step is not finite.
fn add_capped(step: &[f64], sign: f64, max_move: f64, x: &mut DVector<f64>) -> bool {
    let norm = step.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !norm.is_finite() {
        return false;
    }
    let scale = if norm > max_move {
        sign * max_move / norm
    } else {
        sign
    };
    for (xi, s) in x.iter_mut().zip(step.iter()) {
        *xi += scale * s;
    }
    true
}

/// The least-squares step `-(DF^T DF)^-1 DF^T F` of an overdetermined system, added to `x`.
fn add_least_squares_step(
    f: &DVector<f64>,
    df: &DMatrix<f64>,
    max_move: f64,
    x: &mut DVector<f64>,
) -> bool {
    let dft = df.transpose();
    let mut y = (&dft * f).as_slice().to_vec();
    gram_solve(&dft, &mut y) && add_capped(&y, -1.0, max_move, x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step is the pseudo-inverse's, `DF^+ F` solving `DF s = -F` exactly when it can and in
    /// least squares otherwise, for wide, square and tall systems.
    #[test]
    fn the_step_is_the_pseudo_inverse_step() {
        let mut rng = freeswing_polyroot::rng::SplitMix64::new(9);
        for (rows, cols) in [(2, 5), (3, 3), (5, 2), (20, 30)] {
            let df = DMatrix::from_fn(rows, cols, |_, _| rng.uniform(-1.0, 1.0));
            let f = DVector::from_fn(rows, |_, _| rng.uniform(-1.0, 1.0));
            let step = min_norm_step(&f, &df, f64::INFINITY).unwrap();
            let pinv = df.clone().pseudo_inverse(1e-14).unwrap();
            let expected = -(pinv * &f);
            assert!(
                (&step - &expected).norm() <= 1e-9 * expected.norm().max(1.0),
                "{rows} x {cols}"
            );
            let capped = min_norm_step(&f, &df, 0.1).unwrap();
            assert!((capped.norm() - expected.norm().min(0.1)).abs() < 1e-12);
        }
    }

    #[test]
    fn a_singular_gram_matrix_gives_no_step() {
        let df = DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0]);
        let f = DVector::from_row_slice(&[1.0, 0.0]);
        assert!(min_norm_step(&f, &df, 1.0).is_none());
        let mut x = DVector::from_row_slice(&[1.0, 1.0, 1.0]);
        assert!(!min_norm_step_into(&f, &df, 1.0, &mut x));
        assert_eq!(x, DVector::from_row_slice(&[1.0, 1.0, 1.0]));
    }
}
