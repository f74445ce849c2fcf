//! proptest strategies for random chains and configurations (feature `proptest`).
//!
//! Downstream crates use them in their property tests, so every layer is exercised on the same
//! kinds of random arms: 2-8 joints, revolute and prismatic, joints given as standard D-H,
//! modified D-H or general (origin, axis) rows, random masses and centres of mass, optional
//! springs, random gravity.

use crate::chain::{Chain, ChainSpec};
use crate::dh::{DhConvention, DhParams};
use crate::joint::{JointKind, JointSpec, LinkInertia, Spring};
use crate::spatial::{Vec3, from_xyz_rpy, identity};
use proptest::prelude::*;
use std::f64::consts::PI;

/// A vector with entries in `[-r, r]`.
pub fn arb_vec3(r: f64) -> impl Strategy<Value = Vec3> {
    (-r..=r, -r..=r, -r..=r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A unit-ish direction: a vector of length between 0.2 and 1.7, not normalised.
pub fn arb_axis() -> impl Strategy<Value = Vec3> {
    arb_vec3(1.0).prop_filter("axis too short", |v| v.norm() > 0.2)
}

/// D-H parameters with lengths in `[-1, 1]` and angles in `[-pi, pi]`.
pub fn arb_dh() -> impl Strategy<Value = DhParams> {
    (-1.0..=1.0, -PI..=PI, -1.0..=1.0, -PI..=PI).prop_map(|(a, alpha, d, theta)| DhParams {
        a,
        alpha,
        d,
        theta,
    })
}

/// Revolute (three times in four) or prismatic.
pub fn arb_kind() -> impl Strategy<Value = JointKind> + Clone {
    prop_oneof![3 => Just(JointKind::Revolute), 1 => Just(JointKind::Prismatic)]
}

/// A joint in one of the three forms (standard D-H, modified D-H, general).
pub fn arb_joint(kind: impl Strategy<Value = JointKind>) -> impl Strategy<Value = JointSpec> {
    let geometry = prop_oneof![
        arb_dh().prop_map(|p| {
            let (o, l) = p.transforms(DhConvention::Standard);
            (o, Vec3::z(), l)
        }),
        arb_dh().prop_map(|p| {
            let (o, l) = p.transforms(DhConvention::Modified);
            (o, Vec3::z(), l)
        }),
        (arb_vec3(1.0), arb_vec3(PI), arb_axis()).prop_map(|(xyz, rpy, axis)| (
            from_xyz_rpy(xyz, rpy),
            axis,
            identity()
        )),
    ];
    let spring = proptest::option::weighted(0.3, (0.0..20.0, -1.0..1.0));
    (kind, geometry, 0.0..3.0, arb_vec3(1.0), spring).prop_map(
        |(kind, (origin, axis, link_offset), mass, com, spring)| JointSpec {
            name: None,
            kind,
            origin,
            axis,
            link_offset,
            link: LinkInertia::point(mass, com),
            spring: spring.map(|(stiffness, rest)| Spring { stiffness, rest }),
            limits: None,
        },
    )
}

/// Physical gravity: the usual `-9.81 z`, `-9.81 y`, or a random vector.
pub fn arb_gravity() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        Just(Vec3::new(0.0, 0.0, -9.81)),
        Just(Vec3::new(0.0, -9.81, 0.0)),
        arb_vec3(10.0),
    ]
}

/// A random valid chain with a number of joints in `dof` whose joints are drawn from `kind`.
pub fn arb_chain_with(
    dof: std::ops::RangeInclusive<usize>,
    kind: impl Strategy<Value = JointKind>,
) -> impl Strategy<Value = Chain> {
    (
        proptest::collection::vec(arb_joint(kind), dof),
        arb_gravity(),
        arb_vec3(0.5),
    )
        .prop_filter_map("zero total mass", |(joints, gravity, tip)| {
            Chain::new(ChainSpec {
                name: "random".into(),
                joints,
                gravity,
                tip,
            })
            .ok()
        })
}

/// A random valid planar chain (docs/conventions.md: every revolute axis along +-z, everything in `z = 0`,
/// gravity in the plane) of revolute joints, standard D-H rows with `alpha` 0 or pi and `d = 0`.
pub fn arb_planar_chain(dof: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Chain> {
    let joint = (
        0.2f64..1.5,
        -PI..PI,
        prop_oneof![3 => Just(0.0), 1 => Just(PI)],
        0.1f64..3.0,
        (-1.2f64..1.2, -0.4f64..0.4),
    )
        .prop_map(|(a, theta, alpha, mass, (cx, cy))| {
            DhParams {
                a,
                alpha,
                d: 0.0,
                theta,
            }
            .into_planar_joint(mass, Vec3::new(cx * a, cy, 0.0))
        });
    (proptest::collection::vec(joint, dof), -PI..PI, 5.0f64..15.0).prop_filter_map(
        "not planar",
        |(joints, dir, g)| {
            Chain::new(ChainSpec {
                name: "random-planar".into(),
                joints,
                gravity: Vec3::new(g * dir.cos(), g * dir.sin(), 0.0),
                tip: Vec3::zeros(),
            })
            .ok()
            .filter(Chain::is_planar)
        },
    )
}

impl DhParams {
    fn into_planar_joint(self, mass: f64, com: Vec3) -> JointSpec {
        crate::dh::DhLink::revolute(self, mass, com).to_joint_spec(crate::DhConvention::Standard)
    }
}

/// A random valid chain with 2 to 8 revolute and prismatic joints.
pub fn arb_chain() -> impl Strategy<Value = Chain> {
    arb_chain_with(2..=8, arb_kind())
}

/// A configuration of `chain`: angles in `[-pi, pi]`, prismatic values in `[-1, 1]`.
pub fn arb_configuration(chain: &Chain) -> impl Strategy<Value = Vec<f64>> + use<> {
    chain
        .joints()
        .iter()
        .map(|j| match j.kind() {
            JointKind::Revolute => (-PI..=PI).boxed(),
            JointKind::Prismatic => (-1.0..=1.0).boxed(),
        })
        .collect::<Vec<_>>()
}

/// A random chain together with a configuration of it.
pub fn arb_chain_and_configuration() -> impl Strategy<Value = (Chain, Vec<f64>)> {
    arb_chain().prop_flat_map(|c| {
        let q = arb_configuration(&c);
        (Just(c), q)
    })
}

/// A Panda-like seven-joint chain (modified D-H), for benchmarks.
pub fn seven_joint_chain() -> Chain {
    use crate::dh::DhLink;
    use std::f64::consts::FRAC_PI_2;
    let table = [
        (0.0, 0.0, 0.333),
        (0.0, -FRAC_PI_2, 0.0),
        (0.0, FRAC_PI_2, 0.316),
        (0.0825, FRAC_PI_2, 0.0),
        (-0.0825, -FRAC_PI_2, 0.384),
        (0.0, FRAC_PI_2, 0.0),
        (0.088, FRAC_PI_2, 0.0),
    ];
    let rows = table
        .iter()
        .map(|&(a, alpha, d)| {
            DhLink::revolute(
                DhParams {
                    a,
                    alpha,
                    d,
                    theta: 0.0,
                },
                1.5,
                Vec3::new(0.01, -0.02, 0.05),
            )
        })
        .collect();
    let chain = Chain::from_dh(
        "bench7",
        DhConvention::Modified,
        rows,
        Vec3::new(0.0, 0.0, -9.81),
        Vec3::new(0.0, 0.0, 0.107),
    );
    match chain {
        Ok(c) => c,
        Err(e) => unreachable!("the seven-joint table is valid: {e}"),
    }
}

/// Joint limits for one joint of `kind`: none (one time in four), or a range: for a revolute
/// joint starting anywhere in `[-pi, pi]` and up to a turn and a half wide, for a prismatic one
/// within `[-1, 1]` m.
pub fn arb_limits(kind: JointKind) -> impl Strategy<Value = Option<crate::Limits>> {
    let range = match kind {
        JointKind::Revolute => (-PI..PI, 0.3f64..(3.0 * PI)).boxed(),
        JointKind::Prismatic => (-1.0f64..0.5, 0.1f64..1.5).boxed(),
    };
    proptest::option::weighted(
        0.75,
        range.prop_map(|(lower, width)| crate::Limits {
            lower,
            upper: lower + width,
        }),
    )
}

/// `chain` with random limits ([`arb_limits`]) on its joints.
pub fn arb_limits_on(chain: Chain) -> impl Strategy<Value = Chain> {
    let kinds: Vec<JointKind> = chain.joints().iter().map(|j| j.kind()).collect();
    let limits: Vec<_> = kinds.into_iter().map(arb_limits).collect();
    limits.prop_map(move |ls| {
        ls.into_iter()
            .enumerate()
            .try_fold(chain.clone(), |c, (j, l)| {
                c.with_limits(crate::JointIndex::new(j), l)
            })
            .unwrap_or_else(|_| chain.clone())
    })
}
