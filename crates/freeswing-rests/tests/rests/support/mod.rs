//! Test support shared by the polynomial-method tests: the independent brute-force sweep, and a
//! convenience that runs the method for any failed joint of one chain.
#![allow(dead_code, unreachable_pub, clippy::unwrap_used)]

pub mod sweep;

use freeswing_model::{Chain, DhConvention, DhLink, DhParams, Failure, JointIndex, Vec3};
use freeswing_rests::{Counts, PlanarArm, PlanarError, PlanarFailure, SolutionSet};

/// The polynomial method of one eligible chain, for any failed joint.
pub struct Planar<'c>(pub &'c Chain);

impl<'c> Planar<'c> {
    /// Checks eligibility ([`PlanarArm::from_chain`]).
    pub fn from_chain(chain: &'c Chain) -> Result<Self, PlanarError> {
        PlanarArm::from_chain(chain)?;
        Ok(Planar(chain))
    }
    /// The method for joint `k` failed (the joint must be one of the chain's).
    pub fn at(&self, k: JointIndex) -> Result<PlanarFailure<'c>, PlanarError> {
        PlanarFailure::new(&Failure::new(self.0, k).unwrap())
    }
    pub fn count(&self, k: JointIndex, p: [f64; 2]) -> Result<Counts, PlanarError> {
        self.at(k)?.count(p)
    }
    pub fn solve(&self, k: JointIndex, p: [f64; 2]) -> Result<SolutionSet, PlanarError> {
        self.at(k)?.solve(p)
    }
    pub fn pseudomasses(&self, k: JointIndex) -> Result<[f64; 3], PlanarError> {
        PlanarArm::from_chain(self.0)?.pseudomasses(k)
    }
}

/// A planar three-link arm with its centres of mass on the link lines (the paper's model):
/// lengths `l`, masses `m`, centres `d` from the joints, D-H offsets `theta`, `gravity`.
pub fn chain(l: [f64; 3], m: [f64; 3], d: [f64; 3], theta: [f64; 3], gravity: Vec3) -> Chain {
    let rows = (0..3)
        .map(|i| {
            DhLink::revolute(
                DhParams {
                    a: l[i],
                    theta: theta[i],
                    ..Default::default()
                },
                m[i],
                Vec3::new(d[i] - l[i], 0.0, 0.0),
            )
        })
        .collect();
    Chain::from_dh(
        "random",
        DhConvention::Standard,
        rows,
        gravity,
        Vec3::zeros(),
    )
    .unwrap()
}
