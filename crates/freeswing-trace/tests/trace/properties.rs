//! Traced points on random arms satisfy the curve equations: `tau_k` at the curve's level and
//! `aleph_k = 0` (or the margin zero on stability curves) to 1e-9, and lie on the slice plane.

use freeswing_gravity::FailureWorkspace;
use freeswing_model::testing::{arb_chain_with, arb_kind, arb_limits_on, arb_planar_chain};
use freeswing_model::{Chain, DhConvention, DhLink, DhParams, Failure, Vec3};
use freeswing_trace::{CurveKind, Plane, TraceOptions, trace};
use proptest::prelude::*;

/// Every traced point satisfies its curve's equations and lies in its family's domain.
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
    let (n, m) = (chain.dof(), failure.task().count());
    let k = failure.joint().get();
    for c in &t.curves {
        prop_assert_eq!(c.torque, c.level.map(|l| failure.torque_at(l)));
        prop_assert_eq!(c.status, c.ends[0].max(c.ends[1]));
        let stop = failure.stop_value(c.rest);
        prop_assert_eq!(stop.is_some(), c.rest.is_stop());
        let held: Vec<usize> = c
            .at_limits
            .iter()
            .map(|l| l.joint.get())
            .chain(stop.map(|_| k))
            .collect();
        for p in c.points.iter().step_by(7) {
            ws.update(&p.q).unwrap();
            let tau = ws.tau();
            if let Some(level) = c.torque {
                prop_assert!(
                    (tau - level).abs() <= 1e-9 * torque_scale,
                    "tau {tau} level {level}"
                );
            }
            if let Some(v) = stop {
                prop_assert!((p.q[k] - v).abs() <= 1e-9, "{} on a stop at {v}", p.q[k]);
                if c.torque.is_none() {
                    prop_assert!(
                        failure.torque_holds(c.rest, tau + tau.signum() * 1e-9 * torque_scale),
                        "a stop rest pulled off its stop: tau {tau}"
                    );
                }
            }
            for l in &c.at_limits {
                prop_assert!((p.q[l.joint.get()] - l.value).abs() <= 1e-9);
            }
            // Within the limits in force (to the tracer's tolerance).
            for (i, joint) in chain.joints().iter().enumerate() {
                if let Some(l) = failure.limits(freeswing_model::JointIndex::new(i)) {
                    let widened = freeswing_model::Limits {
                        lower: l.lower - 1e-9,
                        upper: l.upper + 1e-9,
                    };
                    prop_assert!(
                        widened
                            .representative(p.q[i], joint.is_periodic(), false)
                            .is_some(),
                        "joint {} at {} outside {:?}",
                        i + 1,
                        p.q[i],
                        l
                    );
                }
            }
            let set_dimension = n - held.len() - usize::from(c.torque.is_some());
            match c.kind {
                CurveKind::Fold => {
                    let aleph = ws.boundary_specifier().unwrap();
                    // Within 1e-9 of the fold in joint space (aleph over its gradient, the
                    // corrector's own measure), or small against the rows' scale.
                    let distance = aleph.abs() / (ws.specifier_gradient().norm() + 1e-300);
                    let ja = ws.augmented_jacobian();
                    let scale: f64 =
                        (0..ja.nrows()).map(|r| ja.row(r).norm()).product::<f64>() + 1e-300;
                    prop_assert!(
                        aleph.abs() <= 1e-9 * scale || distance <= 1e-9,
                        "aleph {aleph} scale {scale} distance {distance}"
                    );
                }
                CurveKind::Stability => {
                    let margin = ws.stability().margin;
                    prop_assert!(margin.abs() <= 1e-9 * torque_scale, "margin {margin}");
                    if set_dimension > m {
                        // A redundant arm's stability boundary: [J; grad tau; grad margin]
                        // restricted to the free joints loses rank.
                        let mut hess = nalgebra::DMatrix::zeros(n, n);
                        ws.tau_hessian_into(&mut hess);
                        let ja = ws.augmented_jacobian().clone();
                        let mut a = nalgebra::DMatrix::zeros(ja.nrows() + 1, n);
                        a.rows_mut(0, ja.nrows()).copy_from(&ja);
                        a.row_mut(ja.nrows()).copy_from(&hess.row(k));
                        let free: Vec<usize> = (0..n).filter(|i| !held.contains(i)).collect();
                        let sv = a.select_columns(&free).singular_values();
                        prop_assert!(
                            sv.min() <= 1e-6 * (sv.max() + 1e-300),
                            "singular values {sv:?} on a stability boundary"
                        );
                    }
                }
                _ if set_dimension >= m => {
                    // A fold of the arm with the held joints fixed: the restricted Jacobian
                    // loses rank.
                    let mut a = if c.torque.is_some() {
                        ws.augmented_jacobian().clone()
                    } else {
                        ws.augmented_jacobian().rows(0, m).into_owned()
                    };
                    let free: Vec<usize> = (0..n).filter(|i| !held.contains(i)).collect();
                    a = a.select_columns(&free);
                    let sv = a.singular_values();
                    let (lo, hi) = (sv.min(), sv.max());
                    let rows = a.nrows().min(a.ncols());
                    prop_assert!(
                        sv.len() == rows && lo <= 1e-7 * (hi + 1e-300),
                        "singular values {sv:?} of the restricted Jacobian"
                    );
                }
                _ => {}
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

    #[test]
    fn planar_arms_with_random_limits(
        chain in arb_planar_chain(3..=4).prop_flat_map(arb_limits_on),
        k in 1usize..=4,
        bound in prop_oneof![3 => Just(0.0), 1 => 0.0f64..2.0],
    ) {
        prop_assume!(k <= chain.dof());
        let Ok(failure) = Failure::from_number(&chain, k) else {
            return Ok(());
        };
        check(&failure.with_torque_bound(bound).unwrap(), None)?;
    }

    #[test]
    fn spatial_arms_with_random_limits_in_a_slice(
        chain in arb_chain_with(4..=4, arb_kind()).prop_flat_map(arb_limits_on),
        k in 1usize..=4,
        offset in -0.5f64..0.5,
    ) {
        prop_assume!(!chain.is_planar());
        let plane = Plane::new(Vec3::new(0.0, 0.0, 1.0), offset).unwrap();
        let failure = Failure::from_number(&chain, k).unwrap();
        check(&failure, Some(plane))?;
    }
}
