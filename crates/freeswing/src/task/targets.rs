//! Reading a study's targets (docs/tasks.md): points one a line, or the vertices of a mesh or
//! point cloud (STL by `stl_io`, OBJ by `tobj`, PLY by `ply-rs-bw`), thinned on request.

use super::{MAX_TARGETS, TaskError};
use std::collections::HashSet;
use std::path::Path;

/// The largest targets file read (bytes).
pub const MAX_TARGETS_FILE: u64 = 2 * 1024 * 1024 * 1024;

/// How to thin the vertices of a mesh or point cloud (or the points of a list).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Thinning {
    /// Keep one target per cube of this edge (m; the first in file order): neighbouring
    /// vertices of a dense mesh say the same.
    pub spacing: Option<f64>,
    /// Keep at most this many, evenly spread over the file's order.
    pub max_targets: Option<usize>,
}

/// The targets in `path` for an arm whose targets have `rows` coordinates (2: planar, in its
/// `z = 0` plane; 3 otherwise): by the file's extension, an STL, OBJ or PLY file's vertices
/// (exact repeats dropped; a planar arm's must lie in `z = 0`), else one point a line,
/// comma-separated (blank lines and `#` comments skipped); then thinned by `thinning`.
///
/// Refused with the file and the problem named: a file that cannot be read or parsed, larger
/// than [`MAX_TARGETS_FILE`], with no target, with more than [`MAX_TARGETS`] targets after
/// thinning, or a target of the wrong size or not finite.
pub fn read_targets(
    path: &Path,
    rows: usize,
    thinning: &Thinning,
) -> Result<Vec<Vec<f64>>, TaskError> {
    let problem = |p: String| TaskError::TargetsFile {
        path: path.display().to_string(),
        problem: p,
    };
    if let Some(d) = thinning.spacing
        && !(d.is_finite() && d > 0.0)
    {
        return Err(problem(format!("spacing {d}: a positive length")));
    }
    if thinning.max_targets == Some(0) {
        return Err(problem("at most 0 targets: keep at least one".into()));
    }
    let size = std::fs::metadata(path)
        .map_err(|e| problem(e.to_string()))?
        .len();
    if size > MAX_TARGETS_FILE {
        return Err(problem(format!(
            "{size} bytes, more than the {MAX_TARGETS_FILE} read"
        )));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let points: Vec<Vec<f64>> = match ext.as_deref() {
        Some("stl") => {
            let mut file = std::fs::File::open(path).map_err(|e| problem(e.to_string()))?;
            let mesh = stl_io::read_stl(&mut file).map_err(|e| problem(format!("STL: {e}")))?;
            vertices(
                mesh.vertices
                    .iter()
                    .map(|v| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])]),
                rows,
            )
            .map_err(problem)?
        }
        Some("obj") => {
            let (models, _) = tobj::load_obj(path, &tobj::LoadOptions::default())
                .map_err(|e| problem(format!("OBJ: {e}")))?;
            let all = models
                .iter()
                .flat_map(|m| m.mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
            vertices(all, rows).map_err(problem)?
        }
        Some("ply") => {
            let mut file = std::io::BufReader::new(
                std::fs::File::open(path).map_err(|e| problem(e.to_string()))?,
            );
            let parser = ply_rs_bw::parser::Parser::<ply_rs_bw::ply::DefaultElement>::new();
            let ply = parser
                .read_ply(&mut file)
                .map_err(|e| problem(format!("PLY: {e}")))?;
            let Some(list) = ply.payload.get("vertex") else {
                return Err(problem("PLY: no \"vertex\" element".into()));
            };
            let coordinate = |e: &ply_rs_bw::ply::DefaultElement, name: &str| {
                use ply_rs_bw::ply::Property as P;
                match e.get(name) {
                    Some(P::Float(v)) => Some(f64::from(*v)),
                    Some(P::Double(v)) => Some(*v),
                    Some(P::Int(v)) => Some(f64::from(*v)),
                    Some(P::UInt(v)) => Some(f64::from(*v)),
                    Some(P::Short(v)) => Some(f64::from(*v)),
                    Some(P::UShort(v)) => Some(f64::from(*v)),
                    Some(P::Char(v)) => Some(f64::from(*v)),
                    Some(P::UChar(v)) => Some(f64::from(*v)),
                    _ => None,
                }
            };
            let mut all = Vec::with_capacity(list.len());
            for (i, e) in list.iter().enumerate() {
                match (coordinate(e, "x"), coordinate(e, "y"), coordinate(e, "z")) {
                    (Some(x), Some(y), Some(z)) => all.push([x, y, z]),
                    _ => {
                        return Err(problem(format!(
                            "PLY: vertex {} has no scalar x, y and z",
                            i + 1
                        )));
                    }
                }
            }
            vertices(all.into_iter(), rows).map_err(problem)?
        }
        _ => points_list(path, rows).map_err(problem)?,
    };
    let points = thin(points, thinning);
    if points.is_empty() {
        return Err(problem("no target".into()));
    }
    if points.len() > MAX_TARGETS {
        return Err(problem(format!(
            "{} targets, more than the {MAX_TARGETS} a study takes (thin them: a spacing or a \
             largest count)",
            points.len()
        )));
    }
    Ok(points)
}

/// A mesh's vertices as targets: finite, exact repeats dropped, in the plane `z = 0` for a
/// planar arm (`rows == 2`).
fn vertices(all: impl Iterator<Item = [f64; 3]>, rows: usize) -> Result<Vec<Vec<f64>>, String> {
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    for (i, v) in all.enumerate() {
        if v.iter().any(|c| !c.is_finite()) {
            return Err(format!("vertex {} is {v:?}: not finite", i + 1));
        }
        if rows == 2 && v[2] != 0.0 {
            return Err(format!(
                "vertex {} is {v:?}: a planar arm's targets lie in its plane, z = 0",
                i + 1
            ));
        }
        if out.len() > MAX_TARGETS.saturating_mul(4) {
            return Err(format!(
                "more than {} vertices",
                MAX_TARGETS.saturating_mul(4)
            ));
        }
        if seen.insert(v.map(f64::to_bits)) {
            out.push(v[..rows].to_vec());
        }
    }
    Ok(out)
}

/// One point a line, comma-separated.
fn points_list(path: &Path, rows: usize) -> Result<Vec<Vec<f64>>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let v: Result<Vec<f64>, _> = line.split(',').map(|t| t.trim().parse::<f64>()).collect();
        match v {
            Ok(v) if v.len() == rows && v.iter().all(|c| c.is_finite()) => out.push(v),
            _ => {
                return Err(format!(
                    "line {}: {line:?} is not {rows} comma-separated finite numbers (x,y{})",
                    i + 1,
                    if rows == 3 { ",z" } else { "" }
                ));
            }
        }
        if out.len() > MAX_TARGETS.saturating_mul(4) {
            return Err(format!("more than {} lines", MAX_TARGETS.saturating_mul(4)));
        }
    }
    Ok(out)
}

/// `points` thinned: one per cube of the spacing (the first), then at most the largest count,
/// evenly over the order.
fn thin(points: Vec<Vec<f64>>, thinning: &Thinning) -> Vec<Vec<f64>> {
    let points = match thinning.spacing {
        Some(d) => {
            let mut seen = HashSet::new();
            points
                .into_iter()
                .filter(|p| {
                    let key: Vec<i64> = p.iter().map(|c| (c / d).floor() as i64).collect();
                    seen.insert(key)
                })
                .collect()
        }
        None => points,
    };
    match thinning.max_targets {
        Some(n) if points.len() > n => {
            let len = points.len();
            (0..n).map(|i| points[i * len / n].clone()).collect()
        }
        _ => points,
    }
}
