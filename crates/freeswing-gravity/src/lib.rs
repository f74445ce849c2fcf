//! # freeswing-gravity
//!
//! The differential core of free-swinging failure analysis (English & Maciejewski, Section 3):
//! the torque gravity puts on each joint of a serial chain, its gradient and Hessian (analytic,
//! eqs. 22-45), the torque model with joint springs, the stability of a configuration for a
//! failed joint (eq. 24), and the augmented Jacobian with the boundary specifier and its gradient
//! (eqs. 27, 35-37).
//!
//! * [`GravityWorkspace`]: `g`, its gradient and Hessians for any chain (borrowed, so the data
//!   always belong to the chain it was built for).
//! * [`FailureWorkspace`]: everything about one [`freeswing_model::Failure`] at a configuration:
//!   `tau_K`, its derivatives, stability and the boundary specifier.
//! * [`GravityTorques`]: `g` alone by the paper's local-frame recursion, the fast path.
//!
//! Sign convention (docs/conventions.md): `g_i = dU/dq_i` with `U = -sum m gravity . c`, the generalized
//! force the actuator must supply to hold the arm still; this is Pinocchio's
//! `computeGeneralizedGravity`. A free-swinging joint `k` can rest only where
//! `tau_k = g_k + stiffness_k (q_k - rest_k) = 0`.
//!
//! ```
//! use freeswing_gravity::{FailureWorkspace, GravityError};
//! use freeswing_model::{Failure, embedded};
//! let arm = embedded::load("paper-spatial")?;
//! let failure = Failure::from_number(&arm, 1)?;
//! let mut ws = FailureWorkspace::new(&failure);
//! ws.update(&[0.3, -0.7, 1.1, 0.4])?;
//! let aleph = ws.boundary_specifier()?;
//! assert!(aleph.is_finite() && ws.specifier_gradient().len() == 4);
//! # Ok::<(), GravityError>(())
//! ```

mod adjugate;
mod boundary;
mod error;
mod jacobi_svd;
mod recursion;
mod stability;
mod torques;

/// The linear-algebra crate whose matrices this API returns, re-exported so that callers use
/// the matching version.
pub use nalgebra;

pub use boundary::{FailureWorkspace, SingularTriplet, SpecifierKind};
pub use error::GravityError;
pub use jacobi_svd::singular_values;
pub use recursion::GravityTorques;
pub use stability::{NEUTRAL_TOLERANCE, NeutralReason, Stability, StabilityReport};
pub use torques::GravityWorkspace;
