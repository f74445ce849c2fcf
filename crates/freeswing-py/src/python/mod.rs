//! The `freeswing._freeswing` extension module: [`arm::Arm`], `load`, and the error and
//! threading conventions every call follows.

mod arm;
mod convert;
mod detach;
mod failure;
mod volume;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// A library error as a Python exception: bad input (a file, a field, a joint, a value) is a
/// `ValueError` with the library's message; writing a picture is a `RuntimeError`.
pub(crate) fn to_py(e: freeswing::Error) -> PyErr {
    match e {
        freeswing::Error::Picture(_) => PyRuntimeError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A result document of the library (`freeswing::documents`) as the Python objects its JSON
/// reads as: the same keys and values as the command line's `--json` (docs/json.md).
pub(crate) fn document<'py>(
    py: Python<'py>,
    doc: &impl serde::Serialize,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(doc).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Loads an arm: `source` is a path to a TOML or URDF arm file, or the name of an embedded arm
/// (`freeswing.embedded_arms()`); `tip`, `branch_q` and `gravity` as the command line's
/// `--tip`, `--branch-q NAME=VALUE` and `--gravity x,y,z`; `exact_torque` keeps the exact model
/// of a base joint whose gravity torque is negligible (`LoadOptions::exact_torque`).
#[pyfunction]
#[pyo3(signature = (source, tip=None, branch_q=None, gravity=None, freeze_mimic=false, exact_torque=false))]
fn load(
    py: Python<'_>,
    source: std::path::PathBuf,
    tip: Option<String>,
    branch_q: Option<std::collections::BTreeMap<String, f64>>,
    gravity: Option<[f64; 3]>,
    freeze_mimic: bool,
    exact_torque: bool,
) -> PyResult<arm::Arm> {
    let source = source.to_string_lossy().into_owned();
    let opts = freeswing::LoadOptions {
        tip,
        branch_q: branch_q.unwrap_or_default().into_iter().collect(),
        gravity: gravity.map(|[x, y, z]| freeswing::Vec3::new(x, y, z)),
        freeze_mimic,
        exact_torque,
    };
    let loaded = py
        .detach(|| freeswing::load(&source, &opts))
        .map_err(|e| to_py(e.into()))?;
    Ok(arm::Arm::new(loaded))
}

/// The names of the arms built into the library, for `load`.
#[pyfunction]
fn embedded_arms() -> Vec<&'static str> {
    freeswing::model::embedded::names().collect()
}

/// The targets of a task study in `path` (docs/tasks.md, the library's
/// `freeswing::task::read_targets`): one point a line, or by the extension the vertices of an
/// STL, OBJ or PLY mesh or point cloud, for an arm whose targets have `rows` coordinates (2 for a
/// planar arm, 3 otherwise); `spacing` keeps one per cube of that edge, `max_targets` at most
/// that many. A list of points, for `Arm.task`.
#[pyfunction]
#[pyo3(signature = (path, rows=3, spacing=None, max_targets=None))]
fn read_targets(
    path: std::path::PathBuf,
    rows: usize,
    spacing: Option<f64>,
    max_targets: Option<usize>,
) -> PyResult<Vec<Vec<f64>>> {
    freeswing::task::read_targets(
        &path,
        rows,
        &freeswing::task::Thinning {
            spacing,
            max_targets,
        },
    )
    .map_err(|e| to_py(e.into()))
}

#[pymodule]
#[pyo3(name = "_freeswing")]
fn freeswing_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<arm::Arm>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(embedded_arms, m)?)?;
    m.add_class::<failure::Failure>()?;
    m.add_function(wrap_pyfunction!(arm::merge, m)?)?;
    m.add_function(wrap_pyfunction!(volume::locate, m)?)?;
    m.add_function(wrap_pyfunction!(read_targets, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
