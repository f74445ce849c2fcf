//! One error type for everything the toolkit can refuse, so that an embedder's `?` works across
//! the layers.

use crate::picture::PictureError;
use freeswing_gravity::GravityError;
use freeswing_model::{ArmFileError, LoadError, ModelError, UrdfError};
use freeswing_regions::{GridError, RegionsError};
use freeswing_rests::{PlanarError, RestsError};
use freeswing_trace::TraceError;

/// Any error of the freeswing layers, with its type kept.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A chain or an evaluation on it.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Loading an arm.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// Gravity torques and the boundary specifier.
    #[error(transparent)]
    Gravity(#[from] GravityError),
    /// The polynomial method.
    #[error(transparent)]
    Planar(#[from] PlanarError),
    /// The rests at a point: every method and the policy.
    #[error(transparent)]
    Rests(#[from] RestsError),
    /// The tracer.
    #[error(transparent)]
    Trace(#[from] TraceError),
    /// Maps, regions and point solves.
    #[error(transparent)]
    Regions(#[from] RegionsError),
    /// Writing a picture.
    #[error(transparent)]
    Picture(#[from] PictureError),
    /// The voxel workspace.
    #[error(transparent)]
    Workspace(#[from] freeswing_workspace::WorkspaceError),
    /// A task study's input.
    #[error(transparent)]
    Task(#[from] crate::task::TaskError),
}

impl From<ArmFileError> for Error {
    fn from(e: ArmFileError) -> Self {
        Error::Load(e.into())
    }
}

impl From<UrdfError> for Error {
    fn from(e: UrdfError) -> Self {
        Error::Load(e.into())
    }
}

impl From<GridError> for Error {
    fn from(e: GridError) -> Self {
        Error::Regions(e.into())
    }
}
