//! # freeswing-model
//!
//! Serial-chain robot models for the analysis of free-swinging joint failures (English &
//! Maciejewski, "Robotic Workspaces after a Free-Swinging Failure").
//!
//! A [`Chain`] holds revolute and prismatic joints with link masses and centres of mass, optional
//! joint springs and limits, the gravity vector and a tip point. It is built from a
//! Denavit-Hartenberg table ([`Chain::from_dh`], standard or modified convention), from a TOML arm
//! file ([`parse_arm`], [`load_arm_file`]; format in `docs/arm-format.md`), from a URDF file
//! ([`parse_urdf`], [`load_urdf_file`]: fixed joints merged, branches such as grippers lumped),
//! from one of the paper's arms ([`embedded`]), or from general joints ([`Chain::new`]);
//! [`load`] takes any of them by one name. [`Kinematics`] computes frame poses, the tip, the
//! geometric Jacobian and its partial derivatives for a configuration. A [`Failure`] names the
//! joint that lost its actuator and the torque it can still hold; every analysis layer takes one.
//!
//! Conventions (docs/conventions.md): SI units and radians; joints numbered from 1 at the base wherever a
//! person reads them, [`JointIndex`] inside the code; gravity is the physical acceleration (pointing
//! down) in the base frame. A [`JointIndex`] is a position, not tied to a chain: every function
//! that takes one checks it against its chain and answers `None` or an error when it is not one
//! of the chain's joints.
//!
//! ```
//! use freeswing_model::{JacobianRows, Kinematics, embedded};
//! let arm = embedded::load("paper-planar")?;
//! let mut kin = Kinematics::new(&arm);
//! kin.update(&[0.0, 0.0, 0.0])?;
//! assert!((kin.tip().x - 3.0).abs() < 1e-12);
//! let j = kin.jacobian(JacobianRows::PlanarXY);
//! assert_eq!(j.shape(), (2, 3));
//! assert!((j[(1, 0)] - 3.0).abs() < 1e-12); // joint 1 moves the tip along +y at unit rate
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod alignment;
mod arm_file;
mod chain;
mod dh;
pub mod embedded;
mod error;
mod failure;
mod fingerprint;
mod index;
mod joint;
mod kinematics;
mod load;
mod locked;
mod mode;
mod option;
mod read;
mod spatial;
#[cfg(feature = "proptest")]
pub mod testing;
mod urdf;

/// The linear-algebra crate whose types this API returns (`Vec3`, `Pose`, `DMatrix`), re-exported
/// so that callers use the matching version.
pub use nalgebra;

pub use alignment::{GravityAlignment, NEGLIGIBLE_TORQUE};
pub use arm_file::{
    ArmFile, ArmFileError, MAX_ARM_FILE_BYTES, load_arm_file, parse_angle, parse_arm,
};
pub use chain::{CanonicalForm, Chain, ChainSpec};
pub use dh::{DhConvention, DhLink, DhParams};
pub use error::{Field, ModelError};
pub use failure::{Failure, Level, LimitPolicy, NEGLIGIBLE_SHARE, RestKind};
pub use fingerprint::{Fingerprint, NotAFingerprint};
pub use index::JointIndex;
pub use joint::{
    Joint, JointKind, JointSpec, LIMIT_SLACK, Limits, LinkInertia, Spring, wrap_angle,
};
pub use kinematics::{JacobianRows, Kinematics};
pub use load::{ArmFormat, LoadError, LoadOptions, LoadedArm, UrdfDetails, load};
pub use mode::{DEFAULT_LOCK_VALUES, FailureMode, FailureModeError, MAX_LOCK_VALUES};
pub use option::OptionProblem;
pub use spatial::{Pose, Vec3};
pub use urdf::{
    MAX_URDF_BYTES, MAX_URDF_DEPTH, UrdfArm, UrdfError, UrdfOptions, UrdfProblem, UrdfWarning,
    load_urdf_file, parse_urdf,
};

/// The largest number of joints a chain may have.
pub const MAX_JOINTS: usize = 64;

/// The largest magnitude of any number of a chain (lengths, masses, gravity, stiffness, limits,
/// inertias) and of a joint value. With at most [`MAX_JOINTS`] joints, every derived quantity
/// (total mass, reach, the torque scale `M |gravity| L`, squared distances) stays finite.
pub const MAX_MAGNITUDE: f64 = 1e100;
