//! # freeswing-model
//!
//! Serial-chain robot models for the analysis of free-swinging joint failures (English &
//! Maciejewski, "Robotic Workspaces after a Free-Swinging Failure").
//!
//! A [`Chain`] holds revolute and prismatic joints with link masses and centres of mass, optional
//! joint springs and limits, the gravity vector and a tip point. It is built from a
//! Denavit-Hartenberg table ([`Chain::from_dh`], standard or modified convention), from a TOML arm
//! file ([`parse_arm`], [`load_arm_file`]; format in `docs/arm-format.md`), from one of the
//! paper's arms ([`embedded`]), or from general joints ([`Chain::new`]). [`Kinematics`] computes
//! frame poses, the tip, the geometric Jacobian and its partial derivatives for a configuration.
//!
//! Conventions (design.md): SI units and radians; joints numbered from 1 at the base wherever a
//! person reads them, [`JointIndex`] inside the code; gravity is the physical acceleration (pointing
//! down) in the base frame.
//!
//! ```
//! use freeswing_model::{JacobianRows, Kinematics, embedded};
//! let arm = embedded::load("paper-planar").unwrap();
//! let mut kin = Kinematics::new(&arm);
//! kin.update(&arm, &[0.0, 0.0, 0.0])?;
//! assert!((kin.tip().x - 3.0).abs() < 1e-12);
//! let j = kin.jacobian(JacobianRows::PlanarXY);
//! assert_eq!(j.shape(), (2, 3));
//! assert!((j[(1, 0)] - 3.0).abs() < 1e-12); // joint 1 moves the tip along +y at unit rate
//! # Ok::<(), freeswing_model::ModelError>(())
//! ```

mod arm_file;
mod chain;
mod dh;
pub mod embedded;
mod error;
mod index;
mod joint;
mod kinematics;
pub mod spatial;
#[cfg(feature = "proptest")]
pub mod testing;
mod urdf;

pub use arm_file::{
    ArmFile, ArmFileError, MAX_ARM_FILE_BYTES, load_arm_file, parse_angle, parse_arm,
};
pub use chain::{Chain, ChainSpec};
pub use dh::{DhConvention, DhLink, DhParams};
pub use error::{Field, ModelError};
pub use index::JointIndex;
pub use joint::{Joint, JointKind, JointSpec, Limits, LinkInertia, Spring, wrap_angle};
pub use kinematics::{JacobianRows, Kinematics};
pub use spatial::{Pose, Vec3};
pub use urdf::{
    MAX_URDF_BYTES, MAX_URDF_DEPTH, UrdfArm, UrdfError, UrdfOptions, UrdfProblem, load_urdf_file,
    parse_urdf,
};

/// The largest number of joints a chain may have.
pub const MAX_JOINTS: usize = 64;
