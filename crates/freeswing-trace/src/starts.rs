//! Random starting configurations, drawn the same way by the tracer and the numeric solver.

use crate::rng::Rng;
use freeswing_model::{Chain, JointKind};
use std::f64::consts::PI;

/// A configuration drawn uniformly: within a joint's limits where it has them, else over a full
/// turn for a revolute joint and over `[-L, L]` for a prismatic one (`L` the chain's length
/// scale).
pub(crate) fn random_configuration(chain: &Chain, rng: &mut Rng) -> Vec<f64> {
    let reach = chain.length_scale();
    chain
        .joints()
        .iter()
        .map(|j| match (j.kind(), j.limits()) {
            (_, Some(l)) => rng.uniform(l.lower, l.upper),
            (JointKind::Revolute, None) => rng.uniform(-PI, PI),
            (JointKind::Prismatic, None) => rng.uniform(-reach, reach),
        })
        .collect()
}
