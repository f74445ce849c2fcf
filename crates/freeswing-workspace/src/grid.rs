//! The voxel grid: cubes of one edge length over a box, or squares over a rectangle for a
//! planar arm.

use crate::WorkspaceError;

/// The most cells a grid may have (one byte of label each, and a witness per reached cell).
pub const MAX_CELLS: usize = 64_000_000;

/// An axis-aligned box in the base frame, `min` to `max` in metres per axis.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Bounds {
    /// The low corner.
    pub min: [f64; 3],
    /// The high corner.
    pub max: [f64; 3],
}

/// Cells of edge `step` covering `bounds`: `dims[a]` cells along axis `a`, cell `(i, j, k)` the
/// cube from `origin + (i, j, k) step` to one step further. A planar grid has one layer
/// (`dims[2] = 1`) and measures areas; indices run x fastest, then y, then z.
#[derive(Clone, Debug, PartialEq)]
pub struct VoxelGrid {
    origin: [f64; 3],
    step: f64,
    dims: [usize; 3],
    planar: bool,
}

impl VoxelGrid {
    /// The grid of edge `step` over `bounds` (its far faces rounded out to whole cells); for a
    /// planar grid the z range is ignored. Errors for a step or box that is not finite and
    /// positive, and for more than [`MAX_CELLS`] cells.
    pub fn new(bounds: Bounds, step: f64, planar: bool) -> Result<VoxelGrid, WorkspaceError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(WorkspaceError::Option {
                field: "resolution",
                problem: format!("{step} is not a positive length"),
            });
        }
        let axes = if planar { 2 } else { 3 };
        let mut dims = [1usize; 3];
        let mut cells: u128 = 1;
        for a in 0..axes {
            let (lo, hi) = (bounds.min[a], bounds.max[a]);
            if !(lo.is_finite() && hi.is_finite() && hi > lo) {
                return Err(WorkspaceError::Option {
                    field: "bounds",
                    problem: format!("axis {a}: {lo} to {hi} is not an interval"),
                });
            }
            let n = ((hi - lo) / step).ceil();
            if n > MAX_CELLS as f64 {
                return Err(WorkspaceError::TooManyCells {
                    dims: [usize::MAX; 3],
                    cells: u128::MAX,
                    max: MAX_CELLS,
                });
            }
            dims[a] = (n as usize).max(1);
            cells *= dims[a] as u128;
        }
        if cells > MAX_CELLS as u128 {
            return Err(WorkspaceError::TooManyCells {
                dims,
                cells,
                max: MAX_CELLS,
            });
        }
        let mut origin = bounds.min;
        if planar {
            origin[2] = -step / 2.0;
        }
        Ok(VoxelGrid {
            origin,
            step,
            dims,
            planar,
        })
    }

    /// The grid of edge `step` over the cube (square, for a planar arm) of half-width `reach`
    /// about the base origin, padded by one cell.
    pub fn around(reach: f64, step: f64, planar: bool) -> Result<VoxelGrid, WorkspaceError> {
        let r = reach + step;
        VoxelGrid::new(
            Bounds {
                min: [-r; 3],
                max: [r; 3],
            },
            step,
            planar,
        )
    }

    /// Cells per axis.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }
    /// The low corner of cell 0.
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }
    /// The edge length.
    pub fn step(&self) -> f64 {
        self.step
    }
    /// Whether this is a one-layer grid of squares (areas, not volumes).
    pub fn is_planar(&self) -> bool {
        self.planar
    }
    /// How many cells.
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }
    /// Whether the grid has no cells (never, for a grid built by [`VoxelGrid::new`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The measure of one cell: `step^3` (m^3), or `step^2` (m^2) for a planar grid.
    pub fn cell_measure(&self) -> f64 {
        if self.planar {
            self.step * self.step
        } else {
            self.step * self.step * self.step
        }
    }

    /// The index of the cell holding `p` (x, y and, unless planar, z), if the grid covers it.
    pub fn cell_of(&self, p: &[f64; 3]) -> Option<usize> {
        let axes = if self.planar { 2 } else { 3 };
        let mut index = 0;
        let mut stride = 1;
        for a in 0..axes {
            let t = (p[a] - self.origin[a]) / self.step;
            if !(t >= 0.0 && t < self.dims[a] as f64) {
                return None;
            }
            index += (t as usize).min(self.dims[a] - 1) * stride;
            stride *= self.dims[a];
        }
        Some(index)
    }

    /// The cell `(i, j, k)` of index `index`.
    pub fn coordinates(&self, index: usize) -> [usize; 3] {
        let [nx, ny, _] = self.dims;
        [index % nx, (index / nx) % ny, index / (nx * ny)]
    }

    /// The centre of cell `index` (z = 0 for a planar grid).
    pub fn centre(&self, index: usize) -> [f64; 3] {
        let c = self.coordinates(index);
        let mut p = [0.0; 3];
        for a in 0..3 {
            p[a] = self.origin[a] + (c[a] as f64 + 0.5) * self.step;
        }
        if self.planar {
            p[2] = 0.0;
        }
        p
    }

    /// The cells sharing a face with cell `index` (4 in a planar grid, 6 in a volume, fewer at
    /// the grid's edge), into `out`.
    pub fn neighbours(&self, index: usize, out: &mut Vec<usize>) {
        out.clear();
        let c = self.coordinates(index);
        let mut stride = 1;
        let axes = if self.planar { 2 } else { 3 };
        for a in 0..axes {
            if c[a] > 0 {
                out.push(index - stride);
            }
            if c[a] + 1 < self.dims[a] {
                out.push(index + stride);
            }
            stride *= self.dims[a];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_and_centres_agree() {
        let g = VoxelGrid::around(1.0, 0.1, false).unwrap();
        assert_eq!(g.dims(), [22, 22, 22]);
        for index in [0, 1, 22, 484, g.len() - 1, 5000] {
            assert_eq!(g.cell_of(&g.centre(index)), Some(index));
            let mut n = Vec::new();
            g.neighbours(index, &mut n);
            for m in n {
                let (a, b) = (g.centre(index), g.centre(m));
                let d: f64 = (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
                assert!((d - 0.1).abs() < 1e-12);
            }
        }
        assert_eq!(g.cell_of(&[5.0, 0.0, 0.0]), None);
        assert_eq!(g.cell_of(&[f64::NAN, 0.0, 0.0]), None);
        let p = VoxelGrid::around(1.0, 0.1, true).unwrap();
        assert_eq!(p.dims(), [22, 22, 1]);
        assert_eq!(p.cell_of(&[0.05, 0.05, 7.0]), p.cell_of(&[0.05, 0.05, 0.0]));
    }

    #[test]
    fn bad_grids_are_refused() {
        assert!(VoxelGrid::around(1.0, 0.0, false).is_err());
        assert!(VoxelGrid::around(1.0, f64::NAN, false).is_err());
        assert!(matches!(
            VoxelGrid::around(1.0, 1e-4, false),
            Err(WorkspaceError::TooManyCells { .. })
        ));
        assert!(matches!(
            VoxelGrid::around(1.0, 1e-300, false),
            Err(WorkspaceError::TooManyCells { .. })
        ));
    }
}
