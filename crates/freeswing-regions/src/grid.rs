//! Grids of cell centres (docs/conventions.md): for `n` cells over `[xmin, xmax]`,
//! `x_i = xmin + (i + 0.5) (xmax - xmin) / n`; rows run bottom to top.

/// Why a grid is not valid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// Zero cells.
    #[error("a grid needs at least one cell per side")]
    Empty,
    /// Too many cells.
    #[error("{0} cells per side is more than the {max} supported", max = MAX_CELLS_PER_SIDE)]
    TooLarge(usize),
    /// An extent that is not finite or has no width.
    #[error("the extent [{0}, {1}] x [{2}, {3}] must be finite with xmin < xmax and ymin < ymax")]
    BadExtent(f64, f64, f64, f64),
    /// An extent with a coordinate beyond [`MAX_EXTENT`] in magnitude (its width would
    /// overflow, or its cells lose every digit).
    #[error(
        "the extent [{0:e}, {1:e}] x [{2:e}, {3:e}] is too large: its coordinates must be at most {max:e} m in magnitude",
        max = MAX_EXTENT
    )]
    ExtentTooLarge(f64, f64, f64, f64),
}

/// The largest coordinate magnitude of a grid's extent, in metres (a million kilometres: far
/// beyond any arm, and far within the range where widths and cell centres stay exact enough).
pub const MAX_EXTENT: f64 = 1e9;

/// The largest number of cells per side (16 million cells; a map of them takes about half a
/// minute on two cores).
pub const MAX_CELLS_PER_SIDE: usize = 4_000;

/// A square grid of `n x n` cells over a rectangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    n: usize,
    extent: [f64; 4],
}

impl Grid {
    /// `n x n` cells over `[xmin, xmax] x [ymin, ymax]` (`extent = [xmin, xmax, ymin, ymax]`).
    pub fn new(n: usize, extent: [f64; 4]) -> Result<Grid, GridError> {
        if n == 0 {
            return Err(GridError::Empty);
        }
        if n > MAX_CELLS_PER_SIDE {
            return Err(GridError::TooLarge(n));
        }
        let [a, b, c, d] = extent;
        if !(extent.iter().all(|v| v.is_finite()) && a < b && c < d) {
            return Err(GridError::BadExtent(a, b, c, d));
        }
        if extent.iter().any(|v| v.abs() > MAX_EXTENT) {
            return Err(GridError::ExtentTooLarge(a, b, c, d));
        }
        Ok(Grid { n, extent })
    }

    /// The square `[-r, r]^2` around the origin holding a reach of `r` (with a margin of 2 %).
    pub fn around_reach(n: usize, reach: f64) -> Result<Grid, GridError> {
        let r = reach * 1.02;
        Grid::new(n, [-r, r, -r, r])
    }

    /// Cells per side.
    pub fn n(&self) -> usize {
        self.n
    }
    /// `[xmin, xmax, ymin, ymax]`.
    pub fn extent(&self) -> [f64; 4] {
        self.extent
    }
    /// The centre x of column `i`.
    pub fn x(&self, i: usize) -> f64 {
        let [a, b, _, _] = self.extent;
        a + (i as f64 + 0.5) * (b - a) / self.n as f64
    }
    /// The centre y of row `j` (row 0 at the bottom).
    pub fn y(&self, j: usize) -> f64 {
        let [_, _, c, d] = self.extent;
        c + (j as f64 + 0.5) * (d - c) / self.n as f64
    }
    /// Cell width.
    pub fn dx(&self) -> f64 {
        (self.extent[1] - self.extent[0]) / self.n as f64
    }
    /// Cell height.
    pub fn dy(&self) -> f64 {
        (self.extent[3] - self.extent[2]) / self.n as f64
    }
    /// The cell holding point `(x, y)`, if inside.
    pub fn cell_of(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let [a, b, c, d] = self.extent;
        if !(x >= a && x < b && y >= c && y < d) {
            return None;
        }
        let i = (((x - a) / self.dx()) as usize).min(self.n - 1);
        let j = (((y - c) / self.dy()) as usize).min(self.n - 1);
        Some((i, j))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_centres_follow_the_convention() {
        let g = Grid::new(4, [0.0, 4.0, -2.0, 2.0]).unwrap();
        assert_eq!(g.x(0), 0.5);
        assert_eq!(g.x(3), 3.5);
        assert_eq!(g.y(0), -1.5);
        assert_eq!(g.cell_of(3.9, 1.9), Some((3, 3)));
        assert_eq!(g.cell_of(4.0, 0.0), None);
        assert!(Grid::new(0, [0.0, 1.0, 0.0, 1.0]).is_err());
        assert!(Grid::new(4, [1.0, 1.0, 0.0, 1.0]).is_err());
        assert!(Grid::new(4, [0.0, f64::NAN, 0.0, 1.0]).is_err());
    }
}
