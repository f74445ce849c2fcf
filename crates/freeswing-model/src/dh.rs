//! Constructors from Denavit-Hartenberg tables, standard (Paul) and modified (Craig).

use crate::chain::{Chain, ChainSpec};
use crate::error::ModelError;
use crate::joint::{JointKind, JointSpec, Limits, LinkInertia, Spring};
use crate::spatial::{Pose, Vec3, rot_x, rot_z, translation};

/// Which Denavit-Hartenberg convention a table follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DhConvention {
    /// Paul's standard convention, the paper's:
    /// `T_i = Rot_z(theta_i + q_i) Trans_z(d_i) Trans_x(a_i) Rot_x(alpha_i)`. Frame `i` sits at the
    /// far end of link `i`, so `(-a_i/2, 0, 0)` is the middle of a link.
    #[default]
    Standard,
    /// Craig's modified convention:
    /// `T_i = Rot_x(alpha_{i-1}) Trans_x(a_{i-1}) Rot_z(theta_i + q_i) Trans_z(d_i)`. Row `i` holds
    /// `a_{i-1}` and `alpha_{i-1}`; frame `i` sits on joint `i`'s axis.
    Modified,
}

impl DhConvention {
    /// `"standard"` or `"modified"`.
    pub fn as_str(self) -> &'static str {
        match self {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        }
    }
}

/// The four Denavit-Hartenberg parameters of one row. For a prismatic joint the joint value is
/// added to `d`, for a revolute one to `theta`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DhParams {
    /// Link length (m).
    pub a: f64,
    /// Link twist (rad).
    pub alpha: f64,
    /// Link offset (m).
    pub d: f64,
    /// Joint angle offset (rad).
    pub theta: f64,
}

impl DhParams {
    /// The joint origin and link offset transforms of a row in convention `conv`, so that the
    /// row's transform is `origin * Motion_z(q) * link_offset`.
    pub fn transforms(&self, conv: DhConvention) -> (Pose, Pose) {
        match conv {
            DhConvention::Standard => (
                Pose::identity(),
                rot_z(self.theta)
                    * translation(Vec3::new(0.0, 0.0, self.d))
                    * translation(Vec3::new(self.a, 0.0, 0.0))
                    * rot_x(self.alpha),
            ),
            DhConvention::Modified => (
                rot_x(self.alpha) * translation(Vec3::new(self.a, 0.0, 0.0)) * rot_z(self.theta),
                translation(Vec3::new(0.0, 0.0, self.d)),
            ),
        }
    }
}

/// One row of a D-H table with the link it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct DhLink {
    /// Optional name.
    pub name: Option<String>,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The row's D-H parameters.
    pub dh: DhParams,
    /// Mass and centre of mass in this link's D-H frame.
    pub link: LinkInertia,
    /// Optional joint spring.
    pub spring: Option<Spring>,
    /// Optional joint limits.
    pub limits: Option<Limits>,
}

impl DhLink {
    /// A revolute row with a point mass, no spring and no limits.
    pub fn revolute(dh: DhParams, mass: f64, com: Vec3) -> Self {
        Self {
            name: None,
            kind: JointKind::Revolute,
            dh,
            link: LinkInertia::point(mass, com),
            spring: None,
            limits: None,
        }
    }

    /// This row as a general joint in convention `conv`.
    pub fn to_joint_spec(&self, conv: DhConvention) -> JointSpec {
        let (origin, link_offset) = self.dh.transforms(conv);
        JointSpec {
            name: self.name.clone(),
            kind: self.kind,
            origin,
            axis: Vec3::z(),
            link_offset,
            link: self.link.clone(),
            spring: self.spring,
            limits: self.limits,
        }
    }
}

impl Chain {
    /// Builds a chain from a D-H table.
    ///
    /// ```
    /// use freeswing_model::{Chain, DhConvention, DhLink, DhParams, Vec3};
    /// // The paper's planar arm (Section 4.A): unit links, unit masses at the link middles.
    /// let row = DhLink::revolute(DhParams { a: 1.0, ..Default::default() }, 1.0, Vec3::new(-0.5, 0.0, 0.0));
    /// let arm = Chain::from_dh(
    ///     "planar",
    ///     DhConvention::Standard,
    ///     vec![row.clone(), row.clone(), row],
    ///     Vec3::new(0.0, -9.81, 0.0),
    ///     Vec3::zeros(),
    /// )?;
    /// assert_eq!(arm.dof(), 3);
    /// assert!((arm.reach().unwrap() - 3.0).abs() < 1e-12);
    /// # Ok::<(), freeswing_model::ModelError>(())
    /// ```
    pub fn from_dh(
        name: impl Into<String>,
        convention: DhConvention,
        rows: Vec<DhLink>,
        gravity: Vec3,
        tip: Vec3,
    ) -> Result<Self, ModelError> {
        Chain::new(ChainSpec {
            name: name.into(),
            joints: rows.iter().map(|r| r.to_joint_spec(convention)).collect(),
            gravity,
            tip,
        })
    }
}
