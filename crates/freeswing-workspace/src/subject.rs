//! What a volume's documents say they were computed for: the arm (its name, joints and
//! fingerprint), the unit of the measures, the grid, the limit policy and the options. Every
//! part of one report or workspace carries the same [`Subject`], and the merges check it.

use crate::grid::VoxelGrid;
use crate::shard::PartIdentity;
use crate::{WorkspaceError, WorkspaceOptions, grid_for};
use freeswing_model::{Chain, LimitPolicy};

/// The unit of a volume's measures: cubic metres, or square metres for a planar arm (areas on
/// a one-layer grid in its plane).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Unit {
    /// m^3.
    #[cfg_attr(feature = "serde", serde(rename = "m^3"))]
    CubicMetres,
    /// m^2 (a planar arm).
    #[cfg_attr(feature = "serde", serde(rename = "m^2"))]
    SquareMetres,
}

impl Unit {
    /// The unit of `grid`'s measures.
    pub fn of(grid: &VoxelGrid) -> Unit {
        if grid.is_planar() {
            Unit::SquareMetres
        } else {
            Unit::CubicMetres
        }
    }
    /// `"m^3"` or `"m^2"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Unit::CubicMetres => "m^3",
            Unit::SquareMetres => "m^2",
        }
    }
}

impl std::fmt::Display for Unit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How a grid lays out its cells (cell `i + nx (j + ny k)` is the cube from
/// `origin + (i, j, k) resolution`), as a document describes it.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GridSummary {
    /// The low corner of cell 0 (m).
    pub origin: [f64; 3],
    /// The cell edge (m).
    pub resolution: f64,
    /// Cells per axis (`nz = 1` for a planar grid).
    pub dims: [usize; 3],
    /// Whether it is one layer in the arm's plane.
    pub planar: bool,
    /// The cell order, in words.
    pub cells: String,
}

impl GridSummary {
    /// The layout of `grid`.
    pub fn of(grid: &VoxelGrid) -> GridSummary {
        GridSummary {
            origin: grid.origin(),
            resolution: grid.step(),
            dims: grid.dims(),
            planar: grid.is_planar(),
            cells: "x fastest, then y, then z; each cell from origin + index * resolution".into(),
        }
    }
}

/// What a report, a workspace or one of their parts was computed for.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Subject {
    /// The arm's name.
    pub arm: String,
    /// Its joints.
    pub dof: usize,
    /// The unit of the measures.
    pub unit: Unit,
    /// The grid the options give for the arm.
    pub grid: GridSummary,
    /// The arm's fingerprint, the limit policy and the options: what every part must share.
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub identity: PartIdentity,
}

impl Subject {
    /// The subject of `chain`'s work with `policy` and `opts` (refused where the options give
    /// no grid for the arm).
    pub fn of(
        chain: &Chain,
        policy: LimitPolicy,
        opts: &WorkspaceOptions,
    ) -> Result<Subject, WorkspaceError> {
        let grid = grid_for(chain, opts)?;
        Ok(Subject {
            arm: chain.name().to_string(),
            dof: chain.dof(),
            unit: Unit::of(&grid),
            grid: GridSummary::of(&grid),
            identity: PartIdentity::of(chain, policy, opts),
        })
    }
}
