//! # freeswing-gravity
//!
//! The differential core of free-swinging failure analysis (English & Maciejewski, Section 3):
//! the torque gravity puts on each joint of a serial chain, its gradient and Hessian (analytic,
//! eqs. 22-45), the torque model with joint springs, the stability of a configuration for a
//! failed joint (eq. 24), and the augmented Jacobian with the boundary specifier and its gradient
//! (eqs. 27, 35-37).
//!
//! Sign convention (design.md): `g_i = dU/dq_i` with `U = -sum m gravity . c`, the generalized
//! force the actuator must supply to hold the arm still; this is Pinocchio's
//! `computeGeneralizedGravity`. A free-swinging joint `k` can rest only where
//! `tau_k = g_k + stiffness_k (q_k - rest_k) = 0`.
//!
//! ```
//! use freeswing_gravity::{BoundaryWorkspace, GravityWorkspace, Stability};
//! use freeswing_model::{JacobianRows, embedded};
//! let arm = embedded::load("paper-planar").unwrap();
//! let k = arm.joint_number(2)?;
//! let mut ws = GravityWorkspace::new(&arm);
//! // Link 1 horizontal, links 2 and 3 hanging straight down from joint 2: zero torque on joint 2.
//! let q = [0.0, -std::f64::consts::FRAC_PI_2, 0.0];
//! ws.update(&arm, &q)?;
//! assert!(ws.tau(k)?.abs() < 1e-12);
//! assert_eq!(ws.stability(k)?.stability, Stability::Stable);
//! let mut b = BoundaryWorkspace::new(arm.dof(), JacobianRows::PlanarXY);
//! let aleph = b.evaluate(&ws, k).unwrap();
//! assert!(aleph.is_finite() && b.gradient().len() == 3);
//! # Ok::<(), freeswing_model::ModelError>(())
//! ```

mod adjugate;
mod boundary;
mod jacobi_svd;
mod recursion;
mod stability;
mod torques;

pub use boundary::{BoundaryError, BoundaryWorkspace, SpecifierKind};
pub use recursion::GravityTorques;
pub use stability::{NEUTRAL_TOLERANCE, NeutralReason, Stability, StabilityReport};
pub use torques::GravityWorkspace;
