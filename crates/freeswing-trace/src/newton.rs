//! The two pieces of Newton's method for an underdetermined system `F(x) = 0` that the tracer's
//! corrector and the extremes' restoration share: how far a point is from the solution set, and
//! the minimum-norm step towards it.

use nalgebra::{DMatrix, DVector};

/// The largest `|f_i| / |grad f_i|` over the equations: each equation's distance from its
/// level set in joint space to first order (0 for a satisfied equation, infinite for an
/// unsatisfied one with a zero gradient).
pub(crate) fn distance(f: &DVector<f64>, df: &DMatrix<f64>) -> f64 {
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

/// The minimum-norm Newton step `-DF^T (DF DF^T)^-1 F`, shortened to `max_move`; `None` when
/// the Gram matrix is singular or the step is not finite.
pub(crate) fn min_norm_step(
    f: &DVector<f64>,
    df: &DMatrix<f64>,
    max_move: f64,
) -> Option<DVector<f64>> {
    let y = (df * df.transpose()).lu().solve(f)?;
    let mut step = -(df.transpose() * y);
    let norm = step.norm();
    if !norm.is_finite() {
        return None;
    }
    if norm > max_move {
        step *= max_move / norm;
    }
    Some(step)
}
