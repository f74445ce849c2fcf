//! Traced points on random arms satisfy the curve equations: `tau_k = alpha` and `aleph_k = 0`
//! (or the margin zero on stability curves) to 1e-9, and lie on the slice plane.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use freeswing_gravity::{BoundaryWorkspace, GravityWorkspace};
use freeswing_model::testing::{arb_chain_with, arb_kind};
use freeswing_model::{Chain, DhConvention, DhLink, DhParams, JacobianRows, Vec3};
use freeswing_trace::{CurveKind, Plane, Problem, TraceOptions, trace};
use proptest::prelude::*;

fn check(chain: &Chain, problem: &Problem) -> Result<(), TestCaseError> {
    let opts = TraceOptions {
        starts: 6,
        max_steps: 1500,
        ..Default::default()
    };
    let t = trace(chain, problem, &opts).unwrap();
    let mut ws = GravityWorkspace::new(chain);
    let mut b = BoundaryWorkspace::new(chain.dof(), problem.task);
    let torque_scale =
        chain.total_mass() * chain.gravity().norm() * chain.reach().unwrap_or(1.0) + 1.0;
    for c in &t.curves {
        for p in c.points.iter().step_by(7) {
            ws.update(chain, &p.q).unwrap();
            let tau = ws.tau(problem.failed).unwrap();
            prop_assert!(
                (tau - problem.alpha).abs() <= 1e-9 * torque_scale,
                "tau {tau} alpha {}",
                problem.alpha
            );
            match c.kind {
                CurveKind::Fold => {
                    let aleph = b.evaluate(&ws, problem.failed).unwrap();
                    let ja = b.augmented_jacobian(&ws, problem.failed).unwrap();
                    let scale: f64 =
                        (0..ja.nrows()).map(|r| ja.row(r).norm()).product::<f64>() + 1e-300;
                    prop_assert!(aleph.abs() <= 1e-9 * scale, "aleph {aleph} scale {scale}");
                }
                CurveKind::Stability => {
                    let m = ws.stability(problem.failed).unwrap().margin;
                    prop_assert!(m.abs() <= 1e-9 * torque_scale, "margin {m}");
                }
            }
            if let Some(plane) = problem.plane {
                let tip = Vec3::new(p.tip[0], p.tip[1], p.tip[2]);
                prop_assert!((plane.normal.dot(&tip) - plane.offset).abs() <= 1e-9);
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
        alpha in prop_oneof![Just(0.0), -2.0f64..2.0],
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
        let problem = Problem { failed: chain.joint_number(k).unwrap(), alpha, task: JacobianRows::PlanarXY, plane: None };
        check(&chain, &problem)?;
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
        let plane = Plane { normal: n.normalize(), offset };
        let problem = Problem { failed: chain.joint_number(k).unwrap(), alpha: 0.0, task: JacobianRows::Position, plane: Some(plane) };
        check(&chain, &problem)?;
    }
}
