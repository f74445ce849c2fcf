//! Homotopy continuation against the numeric solver with many starts on random spatial
//! four-joint arms (revolute and prismatic joints, random gravity), through the one policy
//! that picks the method: every rest the starts find is among the homotopy's, and where the
//! homotopy says its set is complete the two agree on the count unless the starts missed some.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use freeswing_model::testing::{arb_chain_with, arb_configuration, arb_kind};
use freeswing_model::{Chain, Failure, JointKind, Kinematics, wrap_angle};
use freeswing_regions::{Method, MethodChoice, PointSolver};
use freeswing_trace::SolveOptions;
use proptest::prelude::*;

/// The same pose: revolute joints compared modulo 2 pi even when sprung (a spring on a joint
/// other than the failed one does not enter `tau_K`, so a rest is a rest at every winding of it;
/// the numeric solver may report any winding).
fn same_pose(chain: &Chain, a: &[f64], b: &[f64], tol: f64) -> bool {
    chain
        .joints()
        .iter()
        .zip(a.iter().zip(b))
        .all(|(j, (x, y))| match j.kind() {
            JointKind::Revolute => wrap_angle(x - y).abs() <= tol,
            JointKind::Prismatic => (x - y).abs() <= tol,
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn homotopy_holds_every_rest_the_starts_find(
        (chain, q0, kn) in arb_chain_with(4..=4, arb_kind())
            .prop_flat_map(|c| { let q = arb_configuration(&c); (Just(c), q, 1usize..=4) })
    ) {
        let failure = Failure::from_number(&chain, kn).unwrap();
        let automatic = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
        prop_assume!(automatic.method() == Method::Homotopy);
        let numeric = PointSolver::new(
            &failure,
            MethodChoice::Numeric,
            SolveOptions { starts: 3000, ..SolveOptions::default() },
        );
        // A point the arm reaches (the tip of a random configuration), and one beside it.
        let mut kin = Kinematics::new(&chain);
        kin.update(&q0).unwrap();
        let tip = *kin.tip();
        let scale = chain.length_scale();
        for p in [[tip.x, tip.y, tip.z], [tip.x + 0.1 * scale, tip.y, tip.z - 0.05 * scale]] {
            let h = automatic.solve(&p).unwrap();
            let n = numeric.solve(&p).unwrap();
            prop_assert!(h.rests.iter().all(|r| r.family_dimension == 0));
            for r in &n.rests {
                prop_assume!(r.family_dimension == 0);
                prop_assert!(
                    h.rests.iter().any(|s| s.rest == r.rest && same_pose(&chain, &s.q, &r.q, 1e-6)),
                    "numeric rest {:?} ({:?}) not among the homotopy's {:?} (complete {})",
                    r.q, r.rest, h.rests.iter().map(|s| &s.q).collect::<Vec<_>>(), h.complete
                );
            }
            if h.complete {
                for (i, a) in h.rests.iter().enumerate() {
                    for b in &h.rests[..i] {
                        prop_assert!(!(a.rest == b.rest && same_pose(&chain, &a.q, &b.q, 1e-9)));
                    }
                }
            }
        }
    }
}

/// A point beyond the reach has no rest, by the reach bound alone: every method answers at once,
/// complete; a point just inside is solved.
#[test]
fn beyond_the_reach_nothing_is_solved_and_the_answer_is_complete() {
    let arm = freeswing_model::embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let reach = arm.reach().unwrap();
    for choice in [MethodChoice::Automatic, MethodChoice::Numeric] {
        let solver = PointSolver::new(&failure, choice, SolveOptions::default());
        let far = solver
            .solve(&[reach * 0.8, reach * 0.6 + 1e-6, 0.0])
            .unwrap();
        assert!(far.rests.is_empty() && far.complete, "{choice:?}");
        assert!(far.starts.is_none_or(|s| s == (0, 0)));
        let near = solver.solve(&[0.0, reach * 0.999, 0.0]).unwrap();
        assert!(near.paths.is_some_and(|p| p.0 > 0) || near.starts.is_some_and(|s| s.0 > 0));
    }
}
