//! Random starting configurations, drawn the same way by the tracer and the numeric solver.

use freeswing_model::{Failure, JointIndex, JointKind};
use freeswing_polyroot::rng::SplitMix64;
use std::f64::consts::PI;

/// A configuration drawn uniformly: within a joint's limits where they are in force, else over a
/// full turn for a revolute joint and over `[-L, L]` for a prismatic one (`L` the chain's length
/// scale).
#[inline]
pub fn random_configuration(failure: &Failure<'_>, rng: &mut SplitMix64) -> Vec<f64> {
    let chain = failure.chain();
    let reach = chain.length_scale();
    chain
        .joints()
        .iter()
        .enumerate()
        .map(
            |(i, j)| match (j.kind(), failure.limits(JointIndex::new(i))) {
                (_, Some(l)) => rng.uniform(l.lower, l.upper),
                (JointKind::Revolute, None) => rng.uniform(-PI, PI),
                (JointKind::Prismatic, None) => rng.uniform(-reach, reach),
            },
        )
        .collect()
}
