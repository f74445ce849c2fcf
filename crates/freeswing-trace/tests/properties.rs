//! Traced points on random arms satisfy the curve equations: `tau_k` at the curve's level and
//! `aleph_k = 0` (or the margin zero on stability curves) to 1e-9, and lie on the slice plane.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use freeswing_gravity::FailureWorkspace;
use freeswing_model::testing::{arb_chain_with, arb_kind};
use freeswing_model::{Chain, DhConvention, DhLink, DhParams, Failure, Vec3};
use freeswing_trace::{CurveKind, Plane, TraceOptions, trace};
use proptest::prelude::*;

fn check(failure: &Failure<'_>, plane: Option<Plane>) -> Result<(), TestCaseError> {
    let chain = failure.chain();
    let opts = TraceOptions {
        starts: 6,
        max_steps: 1500,
        ..Default::default()
    };
    let t = trace(failure, plane, &opts).unwrap();
    let mut ws = FailureWorkspace::new(failure);
    let torque_scale =
        chain.total_mass() * chain.gravity().norm() * chain.reach().unwrap_or(1.0) + 1.0;
    for c in &t.curves {
        prop_assert_eq!(c.torque, failure.torque_at(c.level));
        for p in c.points.iter().step_by(7) {
            ws.update(&p.q).unwrap();
            let tau = ws.tau();
            prop_assert!(
                (tau - c.torque).abs() <= 1e-9 * torque_scale,
                "tau {tau} level {}",
                c.torque
            );
            match c.kind {
                CurveKind::Fold => {
                    let aleph = ws.boundary_specifier().unwrap();
                    let ja = ws.augmented_jacobian();
                    let scale: f64 =
                        (0..ja.nrows()).map(|r| ja.row(r).norm()).product::<f64>() + 1e-300;
                    prop_assert!(aleph.abs() <= 1e-9 * scale, "aleph {aleph} scale {scale}");
                }
                CurveKind::Stability => {
                    let m = ws.stability().margin;
                    prop_assert!(m.abs() <= 1e-9 * torque_scale, "margin {m}");
                }
            }
            if let Some(plane) = plane {
                let tip = Vec3::new(p.tip[0], p.tip[1], p.tip[2]);
                prop_assert!((plane.normal().dot(&tip) - plane.offset()).abs() <= 1e-9);
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn planar_arms_with_partial_failures(
        l in proptest::array::uniform3(0.3f64..1.5),
        m in proptest::array::uniform3(0.2f64..2.0),
        com in proptest::array::uniform3((-1.0f64..0.0, -0.3f64..0.3)),
        spring in proptest::option::of(0.0f64..10.0),
        k in 1usize..=3,
        bound in prop_oneof![Just(0.0), 0.0f64..2.0],
    ) {
        let rows: Vec<DhLink> = (0..3)
            .map(|i| {
                let mut r = DhLink::revolute(DhParams { a: l[i], ..Default::default() }, m[i], Vec3::new(com[i].0 * l[i], com[i].1, 0.0));
                if i == 1 {
                    r.spring = spring.map(|s| freeswing_model::Spring { stiffness: s, rest: 0.0 });
                }
                r
            })
            .collect();
        let chain = Chain::from_dh("random", DhConvention::Standard, rows, Vec3::new(0.0, -9.81, 0.0), Vec3::zeros()).unwrap();
        let failure = Failure::from_number(&chain, k).unwrap().with_torque_bound(bound).unwrap();
        check(&failure, None)?;
    }

    #[test]
    fn spatial_arms_in_a_slice(
        chain in arb_chain_with(4..=4, arb_kind()),
        k in 1usize..=4,
        offset in -0.5f64..0.5,
        normal in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
    ) {
        let n = Vec3::new(normal.0, normal.1, normal.2);
        prop_assume!(n.norm() > 0.2);
        prop_assume!(!chain.is_planar());
        let plane = Plane::new(n, offset * n.norm()).unwrap();
        let failure = Failure::from_number(&chain, k).unwrap();
        check(&failure, Some(plane))?;
    }
}
