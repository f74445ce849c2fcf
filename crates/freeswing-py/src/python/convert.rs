//! Arguments in: configurations as NumPy arrays (or anything `numpy.asarray` takes), joint
//! numbers, points.

use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Configurations given as one `(dof,)` array or an `(N, dof)` batch.
pub(crate) struct Rows {
    /// The values, row after row (C order).
    pub(crate) values: Vec<f64>,
    /// `None` for a single configuration, `Some(N)` for a batch.
    pub(crate) batch: Option<usize>,
}

/// The most configurations one batch call takes (the results of a larger one would not fit
/// comfortably in memory: 7 joints x 8 bytes x this = 5.6 GB of torques).
pub(crate) const MAX_ROWS: usize = 100_000_000;

/// `q` as configurations of `dof` joint values: a `(dof,)` array or an `(N, dof)` batch.
pub(crate) fn rows(q: &PyArrayLikeDyn<'_, f64, AllowTypeChange>, dof: usize) -> PyResult<Rows> {
    let shape = q.shape().to_vec();
    let batch = match shape.as_slice() {
        [n] if *n == dof => None,
        [n, m] if *m == dof => Some(*n),
        _ => {
            return Err(PyValueError::new_err(format!(
                "q has shape {shape:?}: give {dof} joint values, or an (N, {dof}) array of them"
            )));
        }
    };
    if batch.is_some_and(|n| n > MAX_ROWS) {
        return Err(PyValueError::new_err(format!(
            "{shape:?}: at most {MAX_ROWS} configurations in one call"
        )));
    }
    let view = q.as_array();
    let values = match view.as_slice() {
        Some(s) => s.to_vec(),
        None => view.iter().copied().collect(),
    };
    Ok(Rows { values, batch })
}
