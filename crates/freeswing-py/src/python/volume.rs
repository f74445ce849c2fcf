//! The voxel workspace and the failure-tolerance report as Python objects: the library's
//! documents (`freeswing::workspace`'s `WorkspaceSummary`, `Report`, `ReportPart`,
//! `WorkspacePart`) as the dicts their JSON reads as (docs/json.md), with a workspace's label
//! grids as NumPy arrays; parts are plain data (they pickle and travel between processes, as
//! Dask hands them back), read back into the library's types for its merges.

use super::document;
use freeswing::workspace::{LabelGrid, Workspace, WorkspaceSummary};
use numpy::IntoPyArray;
use numpy::ndarray::Array3;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The workspace document with the run's seconds.
#[derive(serde::Serialize)]
struct WorkspaceOut {
    #[serde(flatten)]
    summary: WorkspaceSummary,
    seconds: f64,
}

/// A workspace as `freeswing workspace --json`'s document, each fill's `labels_rle` replaced by
/// `labels`, its label grid as a `uint8` array of shape `(nz, ny, nx)` (`(ny, nx)` for a planar
/// grid): 0 unreachable, 1 only unstably, 2 at best neutrally, 3 stably (for the healthy arm 3
/// is reached).
pub(crate) fn workspace_dict<'py>(
    py: Python<'py>,
    w: &Workspace,
    seconds: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let out = WorkspaceOut {
        summary: w.summary(),
        seconds,
    };
    let d = document(py, &out)?;
    for (key, grid) in [("failed_fill", &w.failed), ("healthy_fill", &w.healthy)] {
        let fill = d.get_item(key)?.cast_into::<PyDict>()?;
        fill.del_item("labels_rle")?;
        fill.set_item("labels", labels(py, grid)?)?;
    }
    Ok(d)
}

/// A label grid as a NumPy array.
fn labels<'py>(py: Python<'py>, g: &LabelGrid) -> PyResult<Bound<'py, PyAny>> {
    let [nx, ny, nz] = g.grid.dims();
    let a = Array3::from_shape_vec((nz, ny, nx), g.labels.clone())
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(if g.grid.is_planar() {
        a.into_shape_with_order((ny, nx))
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .into_pyarray(py)
            .into_any()
    } else {
        a.into_pyarray(py).into_any()
    })
}

/// A document (a dict as `document` made it) read back as the library's `T`, refused with a
/// `ValueError` naming `what` when it is not one.
pub(crate) fn from_document<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    value: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<T> {
    let text: String = py
        .import("json")?
        .call_method1("dumps", (value,))
        .map_err(|e| PyValueError::new_err(format!("a {what} is plain data: {e}")))?
        .extract()
        .map_err(|e: PyErr| PyRuntimeError::new_err(e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| PyValueError::new_err(format!("not a {what}: {e}")))
}

/// The parts of a regions document (`Failure.regions`' dict) that locating a point needs.
#[derive(serde::Deserialize)]
struct RegionsShape {
    plane: Option<[f64; 4]>,
    regions: Vec<RegionShape>,
}

#[derive(serde::Deserialize)]
struct RegionShape {
    label: String,
    pieces: Vec<PieceShape>,
}

#[derive(serde::Deserialize)]
struct PieceShape {
    boundary: Vec<[f64; 2]>,
    holes: Vec<Vec<[f64; 2]>>,
}

/// The label of the region of `regions` (the dict `Failure.regions` returns) holding `point`
/// (x, y for a planar arm; x, y, z in the slice for a spatial one), or `None` outside every
/// region: the library's `Regions::locate` on the document's `pieces`. Raises `ValueError` for a
/// point with the wrong number of coordinates, not finite, or off the slice plane.
#[pyfunction]
pub(crate) fn locate(
    py: Python<'_>,
    regions: Bound<'_, PyAny>,
    point: Vec<f64>,
) -> PyResult<Option<String>> {
    let doc: RegionsShape = from_document(py, &regions, "regions document")?;
    let plane = doc
        .plane
        .map(|[x, y, z, c]| freeswing::Plane::new(freeswing::Vec3::new(x, y, z), c))
        .transpose()
        .map_err(|e| super::to_py(e.into()))?;
    let c =
        freeswing::regions::slice_coordinates(plane, &point).map_err(|e| super::to_py(e.into()))?;
    for r in doc.regions {
        let holds = r.pieces.into_iter().any(|p| {
            freeswing::regions::Piece {
                boundary: p.boundary,
                holes: p.holes,
            }
            .holds(c)
        });
        if holds {
            return Ok(Some(r.label));
        }
    }
    Ok(None)
}
