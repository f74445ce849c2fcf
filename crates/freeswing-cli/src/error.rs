//! Errors of the command-line tool and their exit codes.

use freeswing::model::{LoadError, UrdfProblem};
use freeswing::picture::PictureError;
use freeswing::trace::TraceError;

/// Exit code for bad input: a bad arm file, a bad argument value.
pub(crate) const EXIT_BAD_INPUT: u8 = 2;
/// Exit code for a failure that is not the input's fault (writing output).
pub(crate) const EXIT_FAILURE: u8 = 1;

#[derive(Debug, thiserror::Error)]
pub(crate) enum CliError {
    /// Anything the library refused.
    #[error("{}{}", .0, hint(.0))]
    Lib(freeswing::Error),
    #[error("{0}")]
    Usage(String),
    #[error("cannot write {path}: {error}")]
    WriteFile { path: String, error: std::io::Error },
    #[error("cannot write output: {0}")]
    Output(std::io::Error),
}

/// Writing to stdout or stderr failed (the message prints the cause; it is not also a source).
impl From<std::io::Error> for CliError {
    fn from(e: std::io::Error) -> Self {
        CliError::Output(e)
    }
}

/// Every library error converts (through [`freeswing::Error`]).
macro_rules! from_library {
    ($($t:ty),*) => {$(
        impl From<$t> for CliError {
            fn from(e: $t) -> Self {
                CliError::Lib(e.into())
            }
        }
    )*};
}

from_library!(
    freeswing::Error,
    freeswing::model::ModelError,
    freeswing::model::LoadError,
    freeswing::gravity::GravityError,
    freeswing::rests::PlanarError,
    freeswing::rests::RestsError,
    freeswing::trace::TraceError,
    freeswing::regions::RegionsError,
    freeswing::regions::GridError,
    freeswing::workspace::WorkspaceError,
    PictureError
);

/// The command-line spelling of what a library message names as an option.
fn hint(e: &freeswing::Error) -> &'static str {
    match e {
        freeswing::Error::Load(LoadError::Urdf(u)) => match &*u.problem {
            UrdfProblem::SeveralLeaves { .. } | UrdfProblem::NoMovableJoint { .. } => {
                " (choose it with --tip LINK)"
            }
            UrdfProblem::UnknownBranchJoint(_)
            | UrdfProblem::NotABranchJoint { .. }
            | UrdfProblem::NonFiniteBranchValue { .. } => " (--branch-q NAME=VALUE)",
            UrdfProblem::MimicOfChainJoint { .. } => {
                " (on the command line: --freeze-mimic, --branch-q NAME=VALUE, --tip LINK)"
            }
            _ => "",
        },
        freeswing::Error::Load(LoadError::UrdfOptionsForToml { .. }) => {
            " (--tip and --branch-q are for URDF files)"
        }
        freeswing::Error::Trace(TraceError::SliceRequired) => " (e.g. --plane z=1)",
        freeswing::Error::Trace(TraceError::SliceNotAllowed) => " (drop --plane)",
        freeswing::Error::Workspace(freeswing::workspace::WorkspaceError::TooManyCells {
            ..
        }) => " (set them with --resolution and --bounds)",
        _ => "",
    }
}

impl CliError {
    /// Whether the error is only that the reader of stdout went away (`freeswing ... | head`):
    /// then the tool stops quietly.
    pub(crate) fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Output(e) if e.kind() == std::io::ErrorKind::BrokenPipe)
    }

    pub(crate) fn exit_code(&self) -> u8 {
        match self {
            CliError::Lib(freeswing::Error::Picture(
                PictureError::Write { .. } | PictureError::Encode(_),
            ))
            | CliError::Output(_)
            | CliError::WriteFile { .. } => EXIT_FAILURE,
            CliError::Lib(_) | CliError::Usage(_) => EXIT_BAD_INPUT,
        }
    }
}
