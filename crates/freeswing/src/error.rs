//! Errors of the command-line tool and their exit codes.

use freeswing_gravity::BoundaryError;
use freeswing_model::{ArmFileError, ModelError, UrdfError};

/// Exit code for bad input: a bad arm file, a bad argument value.
pub(crate) const EXIT_BAD_INPUT: u8 = 2;
/// Exit code for a failure that is not the input's fault (writing output).
pub(crate) const EXIT_FAILURE: u8 = 1;

#[derive(Debug, thiserror::Error)]
pub(crate) enum CliError {
    #[error(transparent)]
    ArmFile(#[from] ArmFileError),
    #[error("{0}")]
    Model(#[from] ModelError),
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    #[error("{0}")]
    Usage(String),
    #[error("{0}")]
    Planar(#[from] freeswing_polyroot::PlanarError),
    #[error("{0}")]
    Grid(#[from] freeswing_regions::GridError),
    #[error("{0}")]
    Trace(#[from] freeswing_trace::TraceError),
    #[error("cannot write {path}: {source}")]
    WriteFile {
        path: String,
        source: std::io::Error,
    },
    #[error("no arm file or embedded arm called {name:?}; the embedded arms are {known}")]
    UnknownArm { name: String, known: String },
    #[error("{0}")]
    Boundary(#[from] BoundaryError),
    #[error("cannot write output: {0}")]
    Output(#[from] std::io::Error),
}

impl CliError {
    /// Whether the error is only that the reader of stdout went away (`freeswing ... | head`):
    /// then the tool stops quietly.
    pub(crate) fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Output(e) if e.kind() == std::io::ErrorKind::BrokenPipe)
    }

    pub(crate) fn exit_code(&self) -> u8 {
        match self {
            CliError::ArmFile(_)
            | CliError::Model(_)
            | CliError::Boundary(_)
            | CliError::Urdf(_)
            | CliError::Usage(_)
            | CliError::Planar(_)
            | CliError::Grid(_)
            | CliError::Trace(_)
            | CliError::UnknownArm { .. } => EXIT_BAD_INPUT,
            CliError::Output(_) | CliError::WriteFile { .. } => EXIT_FAILURE,
        }
    }
}
