//! Homotopy continuation against the numeric solver with many starts on random spatial
//! four-joint arms (revolute and prismatic joints, random gravity), through the one policy
//! that picks the method: every rest the starts find is among the homotopy's, and where the
//! homotopy says its set is complete the two agree on the count unless the starts missed some.

use freeswing_model::testing::{arb_chain_with, arb_configuration, arb_kind};
use freeswing_model::{Chain, Failure, JointKind, Kinematics, wrap_angle};
use freeswing_rests::SolveOptions;
use freeswing_rests::{Method, MethodChoice, PointSolver};
use proptest::prelude::*;

/// The same pose: revolute joints compared modulo 2 pi even when sprung (a spring on a joint
/// other than the failed one does not enter `tau_K`, so a rest is a rest at every winding of it;
/// the numeric solver may report any winding).
pub(crate) fn same_pose(chain: &Chain, a: &[f64], b: &[f64], tol: f64) -> bool {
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
        assert!(
            near.paths.is_some_and(|p| p.0 > 0)
                || near.starts.is_some_and(|s| s.0 > 0)
                || near.boxes.is_some_and(|b| b > 0)
        );
    }
}

/// With limits and stops (`paper-spatial` with every joint limited to [-2, 2]) and with a torque
/// bound: the rests on each stop (the held systems) and at both edges of the band, against the
/// numeric solver's, through the same policy.
#[test]
fn stops_and_torque_bands_by_homotopy_hold_every_rest_the_starts_find() {
    let mut arm = freeswing_model::embedded::load("paper-spatial").unwrap();
    for j in 1..=4 {
        let k = arm.joint_number(j).unwrap();
        arm = arm
            .with_limits(
                k,
                Some(freeswing_model::Limits {
                    lower: -2.0,
                    upper: 2.0,
                }),
            )
            .unwrap();
    }
    let limited = Failure::from_number(&arm, 2).unwrap();
    let banded = Failure::from_number(&arm, 3)
        .unwrap()
        .with_torque_bound(2.0)
        .unwrap();
    for failure in [limited, banded] {
        let h = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
        assert_eq!(h.method(), Method::Homotopy, "{:?}", h.homotopy_note());
        let n = PointSolver::new(
            &failure,
            MethodChoice::Numeric,
            SolveOptions {
                starts: 3000,
                ..SolveOptions::default()
            },
        );
        let i = PointSolver::new(
            &failure,
            MethodChoice::IntervalsFirst,
            SolveOptions::default(),
        );
        assert_eq!(i.method(), Method::Intervals);
        let mut kinds = std::collections::BTreeSet::new();
        for p in [[1.2, 0.4, 0.9], [0.5, -1.5, 1.0], [-0.8, 1.1, 0.2]] {
            let hs = h.solve(&p).unwrap();
            let ns = n.solve(&p).unwrap();
            assert!(hs.complete, "{p:?}");
            // The interval search certifies the same rests, stops and band edges included.
            let is = i.solve(&p).unwrap();
            assert_eq!(is.method, Method::Intervals, "{p:?}");
            assert!(is.complete && is.boxes.unwrap() > 0 && is.paths.is_none());
            assert_eq!(same_rests(&arm, &is.rests, &hs.rests), Ok(()), "{p:?}");
            for r in &ns.rests {
                assert!(
                    hs.rests.iter().any(|s| s.rest == r.rest
                        && s.level == r.level
                        && same_pose(&arm, &s.q, &r.q, 1e-6)),
                    "{p:?}: numeric {:?} {:?} {:?} not found by homotopy",
                    r.q,
                    r.rest,
                    r.level
                );
            }
            for s in &hs.rests {
                assert!(arm.within_limits(&s.q), "{:?}", s.q);
                kinds.insert((s.rest.as_str(), s.level.map(|l| format!("{l:?}"))));
            }
        }
        // Both kinds of rest are exercised: stop rests for the limited failure, both band edges
        // for the banded one.
        assert!(kinds.len() >= 2, "{kinds:?}");
    }
}

/// Points the interval search cannot decide within its budget fall back to homotopy, whose
/// generic solve is made at the first of them; solved in parallel (the generic solve's own
/// tasks may take up other points' tasks that need it too), every answer is homotopy's.
#[test]
fn undecided_points_fall_back_to_homotopy_in_parallel() {
    use rayon::prelude::*;
    let arm = freeswing_model::embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let tight = freeswing_polyroot::interval_search::SearchOptions {
        max_boxes: 20,
        ..Default::default()
    };
    let first = PointSolver::new(
        &failure,
        MethodChoice::IntervalsFirst,
        SolveOptions::default(),
    )
    .with_search(tight)
    .unwrap();
    assert!(first.homotopy().is_none());
    let points: Vec<[f64; 3]> = (0..8)
        .map(|i| [1.2 - 0.1 * f64::from(i), 0.4, 0.9])
        .collect();
    let answers: Vec<_> = points.par_iter().map(|p| first.solve(p).unwrap()).collect();
    let automatic = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
    for (p, a) in points.iter().zip(&answers) {
        assert_eq!(a.method, Method::Homotopy, "{p:?}");
        // The same answer as the default policy's, saying why homotopy gave it.
        let by_default = automatic.solve(p).unwrap();
        assert_eq!(by_default.answered, freeswing_rests::Answered::Chosen);
        let expected = freeswing_rests::PointSolutions {
            answered: freeswing_rests::Answered::IntervalsUndecided,
            ..by_default
        };
        assert_eq!(a, &expected, "{p:?}");
    }
    assert!(first.homotopy().is_some());
    let bad = freeswing_polyroot::interval_search::SearchOptions {
        max_boxes: 0,
        ..Default::default()
    };
    assert!(
        PointSolver::new(
            &failure,
            MethodChoice::IntervalsFirst,
            SolveOptions::default()
        )
        .with_search(bad)
        .is_err()
    );
}

/// Whether two answers hold the same rests (kind, level, pose).
fn same_rests(
    chain: &Chain,
    a: &[freeswing_rests::Rest],
    b: &[freeswing_rests::Rest],
) -> Result<(), String> {
    if a.len() != b.len() {
        return Err(format!("{} rests against {}", a.len(), b.len()));
    }
    for r in a {
        if !b
            .iter()
            .any(|s| s.rest == r.rest && s.level == r.level && same_pose(chain, &s.q, &r.q, 1e-9))
        {
            return Err(format!("{:?} {:?} {:?} only in one", r.q, r.rest, r.level));
        }
    }
    Ok(())
}

/// A real arm made square: the UR10 of `fixtures/urdf` cut at `wrist_1_link` (four joints,
/// every one with the wide range [-2 pi, 2 pi], limits and stops in force). At the tip of a
/// configuration where `tau_2` vanishes (found by bisection on the gravity layer's torque, an
/// independent route to a rest), homotopy is complete, holds that configuration, and holds every
/// rest the numeric solver finds; the vertical base joint (torque identically zero) is refused
/// and answered numerically.
#[test]
fn a_four_joint_cut_of_the_ur10_by_homotopy() {
    use freeswing_gravity::GravityWorkspace;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/ur10/ur10_robot.urdf"
    );
    let opts = freeswing_model::LoadOptions {
        tip: Some("wrist_1_link".into()),
        ..Default::default()
    };
    let arm = freeswing_model::load(path, &opts).unwrap().chain;
    assert_eq!(arm.dof(), 4);
    let base = Failure::from_number(&arm, 1).unwrap();
    let solver = PointSolver::new(&base, MethodChoice::Automatic, SolveOptions::default());
    assert_eq!(solver.method(), Method::Numeric);
    assert!(solver.homotopy_note().is_some());
    // The interval search cannot decide there either (the rests form families: no box proves
    // one alone), and the answer falls through homotopy, refused, to the numeric solver.
    let first = PointSolver::new(&base, MethodChoice::IntervalsFirst, SolveOptions::default());
    assert_eq!(first.method(), Method::Intervals);
    assert!(first.homotopy().is_none() && first.homotopy_note().is_none());
    let fallen = first.solve(&[0.3, 0.4, 0.5]).unwrap();
    assert_eq!(fallen.method, Method::Numeric);
    assert!(!fallen.complete && first.homotopy_note().is_some());
    for kn in [2, 3] {
        let failure = Failure::from_number(&arm, kn).unwrap();
        let k = failure.joint().get();
        // tau_K along q_K from -pi to pi at q = (0.4, -1.2, -1.0, 0.5): a sign change, bisected.
        let mut ws = GravityWorkspace::new(&arm);
        let mut tau = |v: f64| {
            let mut q = vec![0.4, -1.2, -1.0, 0.5];
            q[k] = v;
            ws.update(&q).unwrap();
            ws.g()[k]
        };
        let grid: Vec<f64> = (0..=72)
            .map(|i| -std::f64::consts::PI + f64::from(i) * std::f64::consts::PI / 36.0)
            .collect();
        let (mut lo, mut hi) = grid
            .windows(2)
            .map(|w| (w[0], w[1]))
            .find(|&(a, b)| (tau(a) < 0.0) != (tau(b) < 0.0))
            .unwrap();
        let negative_at_lo = tau(lo) < 0.0;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if (tau(mid) < 0.0) == negative_at_lo {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut q0 = vec![0.4, -1.2, -1.0, 0.5];
        q0[k] = 0.5 * (lo + hi);
        let mut kin = Kinematics::new(&arm);
        kin.update(&q0).unwrap();
        let p = [kin.tip().x, kin.tip().y, kin.tip().z];
        let h = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
        assert_eq!(h.method(), Method::Homotopy, "{:?}", h.homotopy_note());
        let hs = h.solve(&p).unwrap();
        assert!(hs.complete, "joint {kn}");
        let is = PointSolver::new(
            &failure,
            MethodChoice::IntervalsFirst,
            SolveOptions::default(),
        )
        .solve(&p)
        .unwrap();
        assert_eq!(is.method, Method::Intervals, "joint {kn}");
        assert_eq!(same_rests(&arm, &is.rests, &hs.rests), Ok(()), "joint {kn}");
        assert!(
            hs.rests.iter().any(|r| same_pose(&arm, &r.q, &q0, 1e-6)),
            "joint {kn}: {q0:?} not among {:?}",
            hs.rests.iter().map(|r| &r.q).collect::<Vec<_>>()
        );
        let numeric = PointSolver::new(
            &failure,
            MethodChoice::Numeric,
            SolveOptions {
                starts: 3000,
                ..SolveOptions::default()
            },
        );
        for r in &numeric.solve(&p).unwrap().rests {
            assert!(
                hs.rests
                    .iter()
                    .any(|s| s.rest == r.rest && same_pose(&arm, &s.q, &r.q, 1e-6)),
                "joint {kn}: numeric {:?} not among the homotopy's",
                r.q
            );
        }
    }
}

/// The default policy is complete where a complete method applies: at this point of the paper's
/// spatial arm (joint 1 failed) one homotopy path fails near two nearly coincident rests, and
/// the interval search, asked then, proves all 8. Whichever method answers by default, the
/// answer is complete, has the 8 rests the interval search proves, and says why it came from
/// the method it came from.
#[test]
fn the_default_answer_is_complete_where_homotopy_is_not() {
    use freeswing_rests::{Answered, HomotopyFailure};
    let arm = freeswing_model::embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 1).unwrap();
    let point = [0.1440263402588351, -0.9828762556868167, 1.0];
    let by_default = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default())
        .solve(&point)
        .unwrap();
    let proved = PointSolver::new(
        &failure,
        MethodChoice::IntervalsFirst,
        SolveOptions::default(),
    )
    .solve(&point)
    .unwrap();
    assert_eq!(proved.method, Method::Intervals);
    assert!(proved.complete);
    assert_eq!(proved.count(), 8);
    assert!(by_default.complete, "{:?}", by_default.answered);
    assert_eq!(by_default.count(), 8);
    let homotopy = HomotopyFailure::new(&failure, SolveOptions::default().seed)
        .unwrap()
        .solve(&point)
        .unwrap();
    if homotopy.complete {
        assert_eq!(by_default.method, Method::Homotopy);
        assert_eq!(by_default.answered, Answered::Chosen);
    } else {
        assert_eq!(by_default.method, Method::Intervals);
        assert_eq!(
            by_default.answered,
            Answered::HomotopyIncomplete {
                paths: homotopy.paths,
                uncertain: homotopy.uncertain
            }
        );
        let said = by_default.answered.to_string();
        assert!(said.contains("interval search answered"), "{said}");
    }
    for (a, b) in by_default.rests.iter().zip(&proved.rests) {
        assert!(same_pose(arm_chain(&failure), &a.q, &b.q, 1e-9));
    }
}

fn arm_chain<'c>(failure: &Failure<'c>) -> &'c Chain {
    failure.chain()
}

/// A generic solve that is not complete says what it lacked, and never that paths failed when
/// none did: the Panda cut at `panda_link4` ends every one of its 384 start paths, none at a
/// regular solution.
#[test]
fn an_incomplete_generic_solve_says_what_it_lacked() {
    use freeswing_rests::{HomotopyFailure, Shortfall, Unavailable};
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/franka_panda/panda.urdf"
    );
    let opts = freeswing_model::LoadOptions {
        tip: Some("panda_link4".into()),
        ..Default::default()
    };
    let arm = freeswing_model::load(path, &opts).unwrap().chain;
    let failure = Failure::from_number(&arm, 2).unwrap();
    match HomotopyFailure::new(&failure, 1) {
        Err(Unavailable::Incomplete { why, .. }) => {
            assert_eq!(why, Shortfall::NoRegularSolution { paths: 384 });
            let said = why.to_string();
            assert!(!said.contains("failed"), "{said}");
        }
        other => panic!("expected an incomplete generic solve, got {other:?}"),
    }
    let failed = Shortfall::FailedPaths {
        failed: 3,
        paths: 16,
    };
    assert!(failed.to_string().contains("3 of 16 start paths failed"));
    let more = Shortfall::MonodromyFoundMore {
        from_paths: 4,
        found: 6,
        paths: 16,
    };
    assert!(!more.to_string().contains("failed"), "{more}");
}
