//! The homotopy solver and the zero-torque system in polynomial form: the system against the
//! arm's kinematics and gravity layer (values, derivatives by finite differences, Euler's
//! identity for the homogenisation), the solver against the paper's polynomial method on random
//! planar arms, and certified solutions on random spatial arms (true solutions, distinct, the
//! configuration the point was made from among them), and the interval search
//! ([`freeswing_polyroot::interval_search`]) against it: the same certified real solutions.

use freeswing_gravity::GravityWorkspace;
use freeswing_model::testing::{arb_chain_with, arb_configuration, arb_kind};
use freeswing_model::{Chain, Failure, JointIndex, JointKind, Kinematics, Vec3, embedded};
use freeswing_polyroot::homotopy::{
    BoxTest, C64, GenericSolutions, Interval, Nature, PathEnd, PolySystem, Solutions, TrackOptions,
    evaluate_affine, solve_at,
};
use freeswing_polyroot::interval_search::{SearchOptions, SearchOutcome, Undecided, search_real};
use freeswing_rests::{
    ChainMemo, PlanarArm, PlanarFailure, SolutionSet, ZeroTorqueError, ZeroTorqueSystem,
};
use proptest::prelude::*;

use crate::support::chain;

fn c(v: &[f64]) -> Vec<C64> {
    v.iter().map(|x| C64::new(*x, 0.0)).collect()
}

/// The tip (task rows) and `tau_K` of `chain` at `q`.
fn tip_and_torque(chain: &Chain, k: JointIndex, q: &[f64], rows: usize) -> (Vec<f64>, f64) {
    let mut ws = GravityWorkspace::new(chain);
    ws.update(q).unwrap();
    let tip = *ws.kinematics().tip();
    let spring = chain.joints()[k.get()]
        .spring()
        .map_or(0.0, |s| s.stiffness * (q[k.get()] - s.rest));
    (
        tip.iter().take(rows).copied().collect(),
        ws.g()[k.get()] + spring,
    )
}

/// The system vanishes at a configuration with the parameters it gives, its Jacobian matches
/// central differences, and the homogenisation satisfies Euler's identity
/// `sum_{v in g} x_v dF/dx_v + h_g dF/dh_g = d_eg F` at a random complex point.
fn check_system(sys: &ZeroTorqueSystem, point: &[f64], level: f64, q: &[f64]) {
    let a = sys.parameters(point, level);
    let x = sys.variables(q);
    let n = sys.size();
    let mut f = vec![C64::new(0.0, 0.0); n];
    let mut j = vec![C64::new(0.0, 0.0); n * n];
    evaluate_affine(sys, &c(&x), &c(&a), &mut f, Some(&mut j));
    for v in &f {
        assert!(v.norm() < 1e-9, "residual {f:?}");
    }
    let h = 1e-6;
    for v in 0..n {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[v] += h;
        xm[v] -= h;
        let mut fp = vec![C64::new(0.0, 0.0); n];
        let mut fm = vec![C64::new(0.0, 0.0); n];
        evaluate_affine(sys, &c(&xp), &c(&a), &mut fp, None);
        evaluate_affine(sys, &c(&xm), &c(&a), &mut fm, None);
        for e in 0..n {
            let fd = (fp[e] - fm[e]) / (2.0 * h);
            let an = j[e * n + v];
            assert!(
                (fd - an).norm() < 1e-6 * (1.0 + an.norm()),
                "d f{e} / d x{v}: {fd} vs {an}"
            );
        }
    }
    let back = sys.configuration(&x);
    for (b, qv) in back.iter().zip(q) {
        assert!(
            (freeswing_model::wrap_angle(b - qv)).abs() < 1e-9 || (b - qv).abs() < 1e-9,
            "{back:?} vs {q:?}"
        );
    }
    // Euler's identity at a complex point.
    let structure = sys.structure();
    let groups = structure.groups().len();
    let xc: Vec<C64> = (0..n)
        .map(|i| C64::new(0.3 + 0.1 * i as f64, -0.7 + 0.05 * i as f64))
        .collect();
    let hc: Vec<C64> = (0..groups)
        .map(|g| C64::new(0.9 - 0.1 * g as f64, 0.4))
        .collect();
    let ac: Vec<C64> = a.iter().map(|v| C64::new(*v, 0.2)).collect();
    let w = n + groups;
    let mut fc = vec![C64::new(0.0, 0.0); n];
    let mut jc = vec![C64::new(0.0, 0.0); n * w];
    sys.evaluate(&xc, &hc, &ac, &mut fc, Some(&mut jc));
    for e in 0..n {
        for (g, vars) in structure.groups().iter().enumerate() {
            let mut s = hc[g] * jc[e * w + n + g];
            for &v in vars {
                s += xc[v] * jc[e * w + v];
            }
            let d = f64::from(structure.degree(e, g));
            assert!(
                (s - fc[e] * d).norm() < 1e-9 * (1.0 + fc[e].norm()),
                "Euler's identity, equation {e}, group {g}: {s} vs {}",
                fc[e] * d
            );
        }
    }
    // The leading rows and the rest, evaluated apart (the interval search's first test), are
    // the whole evaluation's.
    let split = sys.leading_rows();
    assert!(split <= n);
    let mut whole = vec![C64::new(0.0, 0.0); n];
    evaluate_affine(sys, &xc, &ac, &mut whole, None);
    let nan = C64::new(f64::NAN, f64::NAN);
    for rows in [0..split, split..n] {
        let mut part = vec![nan; n];
        sys.evaluate_rows_affine(&xc, &ac, &mut part, rows.clone());
        for e in rows {
            assert!(
                (part[e] - whole[e]).norm() <= 1e-12 * (1.0 + whole[e].norm()),
                "row {e} apart: {} vs {}",
                part[e],
                whole[e]
            );
        }
    }
    // The affine evaluation (which skips the h columns) is the homogeneous one at h = 1.
    let ones = vec![C64::new(1.0, 0.0); groups];
    sys.evaluate(&xc, &ones, &ac, &mut fc, Some(&mut jc));
    let mut fa = vec![C64::new(0.0, 0.0); n];
    let mut ja = vec![C64::new(0.0, 0.0); n * n];
    evaluate_affine(sys, &xc, &ac, &mut fa, Some(&mut ja));
    for e in 0..n {
        assert!((fa[e] - fc[e]).norm() <= 1e-12 * (1.0 + fc[e].norm()));
        for v in 0..n {
            let (a, h) = (ja[e * n + v], jc[e * w + v]);
            assert!(
                (a - h).norm() <= 1e-12 * (1.0 + h.norm()),
                "d f{e} / d x{v}: {a} vs {h}"
            );
        }
    }
}

#[test]
fn the_system_is_the_arm_paper_spatial() {
    let arm = embedded::load("paper-spatial").unwrap();
    let q = [0.3, -1.1, 2.0, 0.7];
    for kn in 1..=4 {
        let failure = Failure::from_number(&arm, kn).unwrap();
        let (tip, tau) = tip_and_torque(&arm, failure.joint(), &q, 3);
        check_system(&ZeroTorqueSystem::free(&failure).unwrap(), &tip, tau, &q);
        let held = ZeroTorqueSystem::held(&failure, q[kn - 1]).unwrap();
        assert_eq!(held.size(), 6);
        check_system(&held, &tip, 0.0, &q);
    }
}

#[test]
fn systems_that_do_not_apply_are_refused() {
    let arm = embedded::load("paper-planar-spring").unwrap();
    let sprung = (1..=3)
        .map(|k| Failure::from_number(&arm, k).unwrap())
        .find(|f| arm.joints()[f.joint().get()].spring().is_some())
        .unwrap();
    assert!(matches!(
        ZeroTorqueSystem::free(&sprung),
        Err(ZeroTorqueError::Spring { .. })
    ));
    // On a stop the spring is a constant: the tip rows alone are polynomial.
    assert!(ZeroTorqueSystem::held(&sprung, 0.1).is_ok());
    let seven = freeswing_model::testing::seven_joint_chain();
    let f = Failure::from_number(&seven, 2).unwrap();
    assert!(matches!(
        ZeroTorqueSystem::free(&f),
        Err(ZeroTorqueError::NotSquare { dof: 7, rows: 3 })
    ));
}

/// The real certified solutions' configurations.
fn real_configurations(sys: &ZeroTorqueSystem, s: &Solutions) -> Vec<Vec<f64>> {
    s.real()
        .map(|c| sys.configuration(&c.real_parts()))
        .collect()
}

fn same_configuration(chain: &Chain, a: &[f64], b: &[f64]) -> bool {
    chain.same_configuration(a, b, 1e-7)
}

#[test]
fn paper_spatial_point_is_complete_and_certified() {
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let sys = ZeroTorqueSystem::free(&failure).unwrap();
    let generic = GenericSolutions::new(&sys, 1, &TrackOptions::default()).unwrap();
    assert!(generic.is_complete());
    assert_eq!(generic.start_paths(), 384);
    // A second, independent solve found every solution too, and nothing was joined.
    assert_eq!(generic.independent_counts(), [Some(generic.count())]);
    assert_eq!(generic.first_count(), generic.count());
    // Generic solutions are of their system: another joint's, a stop's, or another arm's system
    // of the same structure is refused, never tracked from (or panicked on).
    let other = |s: &ZeroTorqueSystem, point: &[f64]| match solve_at(
        s,
        &generic,
        &s.parameters(point, 0.0),
        &TrackOptions::default(),
    ) {
        Err(e @ freeswing_polyroot::homotopy::HomotopyError::OtherSystem { .. }) => e.to_string(),
        other => panic!(
            "solved from another system's generic solutions: {:?}",
            other.map(|s| s.complete)
        ),
    };
    let third = Failure::from_number(&arm, 3).unwrap();
    assert!(other(&ZeroTorqueSystem::free(&third).unwrap(), &[1.2, 0.4, 0.9]).contains("differs"));
    let held = ZeroTorqueSystem::held(&failure, 0.3).unwrap();
    assert!(other(&held, &[1.2, 0.4, 0.9]).contains("the structure"));
    let tilted = arm
        .clone()
        .with_gravity(Vec3::new(-9.81, 0.0, 0.0))
        .unwrap();
    assert_ne!(tilted.fingerprint(), arm.fingerprint());
    let tilted_failure = Failure::from_number(&tilted, 2).unwrap();
    let tilted_sys = ZeroTorqueSystem::free(&tilted_failure).unwrap();
    assert_eq!(tilted_sys.structure(), sys.structure());
    assert!(other(&tilted_sys, &[1.2, 0.4, 0.9]).contains("the identity"));
    assert!(generic.check_system(&sys).is_ok());
    let mut kin = Kinematics::new(&arm);
    // A zero-torque configuration of joint 2 (found by the homotopy at a first point), whose
    // tip is the next point.
    let s = solve_at(
        &sys,
        &generic,
        &sys.parameters(&[1.2, 0.4, 0.9], 0.0),
        &TrackOptions::default(),
    )
    .unwrap();
    assert!(s.complete);
    let found = real_configurations(&sys, &s);
    for q in &found {
        kin.update(q).unwrap();
        let t = kin.tip();
        assert!((t - Vec3::new(1.2, 0.4, 0.9)).norm() < 1e-10);
        let (_, tau) = tip_and_torque(&arm, failure.joint(), q, 3);
        assert!(tau.abs() < 1e-9);
    }
    for (i, a) in found.iter().enumerate() {
        for b in &found[..i] {
            assert!(!same_configuration(&arm, a, b));
        }
    }
}

/// The configurations of an interval search that decided, or why it did not.
fn searched(sys: &ZeroTorqueSystem, a: &[f64]) -> Result<Vec<Vec<f64>>, Undecided> {
    let search = search_real(
        sys,
        a,
        &SearchOptions {
            max_boxes: 200_000,
            ..SearchOptions::default()
        },
    )
    .unwrap();
    match search.outcome {
        SearchOutcome::Complete(roots) => {
            Ok(roots.iter().map(|r| sys.configuration(&r.x)).collect())
        }
        SearchOutcome::Undecided(why) => Err(why),
    }
}

/// Two lists of configurations hold the same ones.
fn same_sets(chain: &Chain, a: &[Vec<f64>], b: &[Vec<f64>]) -> bool {
    a.len() == b.len()
        && a.iter()
            .all(|p| b.iter().any(|q| same_configuration(chain, p, q)))
}

/// The interval search (branch and bound, no paths) and the homotopy certify the same real
/// solutions of `paper-spatial`, joint 2, at points with 0 to 6 rests.
#[test]
fn interval_search_equals_homotopy_on_paper_spatial() {
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let sys = ZeroTorqueSystem::free(&failure).unwrap();
    let opts = TrackOptions::default();
    let generic = GenericSolutions::new(&sys, 1, &opts).unwrap();
    let mut counts = Vec::new();
    for p in [
        [1.2, 0.4, 0.9],
        [-2.0, -2.0, 1.5],
        [0.5, 0.5, 0.5],
        [1.0, -1.0, 2.0],
        [0.0, 0.0, 1.0],
    ] {
        let a = sys.parameters(&p, 0.0);
        let s = solve_at(&sys, &generic, &a, &opts).unwrap();
        // On the base axis a path ends at infinity (the tip on joint 1's axis is a special
        // target): homotopy does not call that complete, and the search alone answers.
        let on_axis = p[0] == 0.0 && p[1] == 0.0;
        assert_eq!(s.complete, !on_axis, "{p:?}");
        let by_paths = real_configurations(&sys, &s);
        let by_boxes = searched(&sys, &a).expect("the search decides at a regular point");
        assert!(
            same_sets(&arm, &by_paths, &by_boxes),
            "{p:?}: {by_paths:?} vs {by_boxes:?}"
        );
        for q in &by_boxes {
            let (t, tau) = tip_and_torque(&arm, failure.joint(), q, 3);
            assert!(
                t.iter().zip(&p).all(|(u, v)| (u - v).abs() < 1e-10),
                "{t:?}"
            );
            assert!(tau.abs() < 1e-9);
        }
        counts.push(by_boxes.len());
    }
    assert_eq!(counts, [6, 0, 4, 2, 4]);
    // The wrong number of parameters is an error.
    assert!(search_real(&sys, &[0.0], &SearchOptions::default()).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    /// On random spatial four-joint revolute arms, at the tip and torque of a random
    /// configuration: where the interval search decides (within 200,000 boxes: about two thirds
    /// of these arms), it certifies the homotopy's set (when that is complete), with the
    /// configuration the point was made from among them.
    #[test]
    fn interval_search_equals_homotopy_on_random_arms(
        (chain, q0, kn) in arb_chain_with(4..=4, Just(JointKind::Revolute))
            .prop_flat_map(|c| { let q = arb_configuration(&c); (Just(c), q, 1usize..=4) })
    ) {
        let failure = Failure::from_number(&chain, kn).unwrap();
        let Ok(sys) = ZeroTorqueSystem::free(&failure) else { return Ok(()); };
        let (tip, tau) = tip_and_torque(&chain, failure.joint(), &q0, 3);
        let a = sys.parameters(&tip, tau);
        let by_boxes = searched(&sys, &a);
        let Ok(by_boxes) = by_boxes else { return Ok(()); };
        prop_assert!(by_boxes.iter().any(|q| same_configuration(&chain, q, &q0)), "{q0:?} not among {by_boxes:?}");
        let generic = GenericSolutions::new(&sys, 5, &TrackOptions::default()).unwrap();
        let s = solve_at(&sys, &generic, &a, &TrackOptions::default()).unwrap();
        if s.complete {
            let found = real_configurations(&sys, &s);
            prop_assert!(same_sets(&chain, &found, &by_boxes), "{found:?} vs {by_boxes:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The polynomial system of random arms (revolute and prismatic joints, springs, random
    /// gravity) is the arm: values, derivatives and homogenisation.
    #[test]
    fn random_systems_are_their_arms(
        (chain, q, kn) in arb_chain_with(4..=4, arb_kind())
            .prop_flat_map(|c| { let q = arb_configuration(&c); (Just(c), q, 1usize..=4) })
    ) {
        let failure = Failure::from_number(&chain, kn).unwrap();
        let (tip, tau) = tip_and_torque(&chain, failure.joint(), &q, 3);
        match ZeroTorqueSystem::free(&failure) {
            Ok(sys) => check_system(&sys, &tip, tau, &q),
            Err(ZeroTorqueError::Spring { .. }) => {}
            Err(e) => panic!("{e}"),
        }
        check_system(&ZeroTorqueSystem::held(&failure, q[kn - 1]).unwrap(), &tip, 0.0, &q);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// On random eligible planar arms the homotopy finds exactly the polynomial method's
    /// solutions (eq. 15), and certifies every one; so does the interval search where it
    /// decides (it did at every point of these arms when this was written).
    #[test]
    fn homotopy_equals_the_planar_polynomial(
        (l, m, d, theta, dir, kn, px, py) in (
            proptest::array::uniform3(0.3f64..1.5),
            proptest::array::uniform3(0.1f64..3.0),
            proptest::array::uniform3(0.0f64..1.0),
            proptest::array::uniform3(-3.0f64..3.0),
            -3.0f64..3.0,
            1usize..=3,
            -1.0f64..1.0,
            -1.0f64..1.0,
        )
    ) {
        let gravity = Vec3::new(9.81 * dir.cos(), 9.81 * dir.sin(), 0.0);
        let chain = chain(l, m, [d[0] * l[0], d[1] * l[1], d[2] * l[2]], theta, gravity);
        prop_assert!(PlanarArm::from_chain(&chain).is_ok());
        let failure = Failure::from_number(&chain, kn).unwrap();
        let reach = chain.length_scale();
        let p = [px * reach, py * reach];
        let SolutionSet::Finite(planar) = PlanarFailure::new(&failure).unwrap().solve(p).unwrap() else {
            return Ok(());
        };
        // Folds (double roots) are where a certificate cannot exist: skip the rare point on one.
        prop_assume!(planar.iter().all(|s| s.multiplicity == 1));
        let sys = ZeroTorqueSystem::free(&failure).unwrap();
        let generic = GenericSolutions::new(&sys, 3, &TrackOptions::default()).unwrap();
        // A generic solve that cannot show its set complete (a start path that fails or ends
        // singular, as on a near-degenerate arm with its first two centres of mass on the joints)
        // is reported so and the policy falls back to the numeric solver: nothing to compare.
        prop_assume!(generic.is_complete());
        let s = solve_at(&sys, &generic, &sys.parameters(&p, 0.0), &TrackOptions::default()).unwrap();
        let ends: Vec<_> = s.endpoints.iter().map(|e| (e.path.end, e.certificate.as_ref().map(|c| c.nature), e.x.clone())).collect();
        let found = real_configurations(&sys, &s);
        if !s.complete {
            // A path that ends at infinity at the target makes a revolute arm's set not
            // complete (docs/homotopy.md: that is how a real rest was lost on paper-spatial);
            // a planar target (z = 0) is special, and CI found a random planar arm with a path
            // there and no rest to lose. That is the only way such a set may fall short, and
            // what it did find must still be the polynomial's.
            prop_assert!(
                s.endpoints.iter().any(|e| e.path.end == PathEnd::AtInfinity)
                    && s.uncertain().next().is_none(),
                "incomplete at {p:?}: {ends:?}; planar {planar:?}"
            );
            for q in &found {
                prop_assert!(planar.iter().any(|ps| same_configuration(&chain, q, &ps.q)), "{q:?} not the polynomial's {planar:?}");
            }
            return Ok(());
        }
        prop_assert!(s.complete, "incomplete at {p:?}: {ends:?}; planar {planar:?}");
        prop_assert_eq!(found.len(), planar.len(), "{:?} vs {:?}", found, planar);
        for ps in &planar {
            prop_assert!(found.iter().any(|q| same_configuration(&chain, q, &ps.q)), "{:?} missing from {:?}", ps.q, found);
        }
        // The interval search, a third method with neither polynomial nor paths, where it
        // decides: the same solutions.
        if let Ok(by_boxes) = searched(&sys, &sys.parameters(&p, 0.0)) {
            let planar_q: Vec<Vec<f64>> = planar.iter().map(|s| s.q.to_vec()).collect();
            prop_assert!(same_sets(&chain, &by_boxes, &planar_q), "{by_boxes:?} vs {planar_q:?}");
        }
    }
}

/// Boxes of variables around `x` (each entry within `[x - r (1 + f), x + r (1 - f)]` for
/// offsets `f` in `(-1, 1)`, so `x` is inside but not at the centre).
fn box_around(x: &[f64], r: f64, offsets: &[f64]) -> Vec<Interval> {
    x.iter()
        .zip(offsets.iter().cycle())
        .map(|(v, f)| Interval::new(v - r * (1.0 + f), v + r * (1.0 - f)))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// The system's own box test ([`PolySystem::test_box`]: the tip rows and the conditions a
    /// joint's turn cannot change) never excludes a box that holds a solution: on random arms
    /// (revolute and prismatic joints, random gravity), free and held on a stop, at the tip
    /// and torque of a random configuration, boxes of many widths around its variables. The
    /// box holds a solution for certain: the exact cosines and sines of the configuration's
    /// angles are within a unit in the last place of their floats (inside every box here),
    /// and the parameters are intervals around the floating-point tip and torque, wide
    /// enough to hold their exact values (a point box, or parameters taken as exact, would
    /// not: rounding alone can exclude them). What
    /// it keeps of a box serves a half of it as a fresh test would (the same verdict, a joint
    /// narrowed). And it is not vacuous: a narrow box is excluded once the point is moved
    /// away.
    #[test]
    fn the_box_test_keeps_every_box_with_a_solution(
        (chain, q, kn) in arb_chain_with(4..=4, arb_kind())
            .prop_flat_map(|c| { let q = arb_configuration(&c); (Just(c), q, 1usize..=4) }),
        offsets in proptest::collection::vec(-0.99f64..0.99, 8),
        narrowed in 0usize..8,
    ) {
        let failure = Failure::from_number(&chain, kn).unwrap();
        let (tip, tau) = tip_and_torque(&chain, failure.joint(), &q, 3);
        let mut systems = vec![(ZeroTorqueSystem::held(&failure, q[kn - 1]).unwrap(), 0.0)];
        if let Ok(free) = ZeroTorqueSystem::free(&failure) {
            systems.push((free, tau));
        }
        for (sys, level) in &systems {
            let around = |p: Vec<f64>| -> Vec<Interval> {
                p.iter().map(|v| Interval::around(*v, 1e-10 * (1.0 + v.abs()))).collect()
            };
            let a = around(sys.parameters(&tip, *level));
            let x = sys.variables(&q);
            for r in [1e-12, 1e-9, 1e-6, 1e-3, 0.05, 0.3, 1.0] {
                let u = box_around(&x, r, &offsets);
                let mut memo = ChainMemo::default();
                let verdict = sys.test_box(&u, &a, &mut memo, None);
                prop_assert_ne!(verdict, BoxTest::Excluded, "r = {}", r);
                // Halves: one variable (a cosine or sine, so one joint) narrowed to a point, at
                // the solution (the memo left must be the fresh test's, entry for entry) and
                // away from it (the same verdict: often excluded, where the parent's values
                // would not be).
                let v = narrowed % x.len();
                for (shift, whole) in [(0.0, true), (0.3 + r, false), (-0.3 - r, false)] {
                    let mut half = u.clone();
                    half[v] = Interval::point(x[v] + shift);
                    let mut fresh_memo = ChainMemo::default();
                    let mut kept_memo = memo;
                    let fresh = sys.test_box(&half, &a, &mut fresh_memo, None);
                    let kept = sys.test_box(&half, &a, &mut kept_memo, Some(&[v]));
                    prop_assert_eq!(fresh, kept, "r = {}, variable {}, shift {}", r, v, shift);
                    if whole {
                        prop_assert_eq!(format!("{fresh_memo:?}"), format!("{kept_memo:?}"));
                    }
                }
            }
            let far: Vec<f64> = tip.iter().map(|v| v + 3.0 * chain.length_scale()).collect();
            let af = around(sys.parameters(&far, *level));
            let narrow = box_around(&x, 1e-6, &offsets);
            prop_assert_eq!(
                sys.test_box(&narrow, &af, &mut ChainMemo::default(), None),
                BoxTest::Excluded
            );
            // Too few variables or parameters: no test (and no panic).
            let mut memo = ChainMemo::default();
            prop_assert_eq!(sys.test_box(&narrow[..1], &af, &mut memo, None), BoxTest::Untested);
            prop_assert_eq!(sys.test_box(&narrow, &af[..1], &mut memo, None), BoxTest::Untested);
        }
    }
}

/// The conditions a turn cannot change exclude what the tip rows alone do not: on
/// `paper-spatial`, a box whole in the first joint and narrow in the others, at a point moved
/// away from the first joint's axis (so that the tip rows, with the first angle anywhere,
/// still hold zero).
#[test]
fn a_first_joint_turn_cannot_reach_another_distance() {
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let sys = ZeroTorqueSystem::free(&failure).unwrap();
    let q = [0.3, -1.1, 2.0, 0.7];
    let (tip, tau) = tip_and_torque(&arm, failure.joint(), &q, 3);
    let x = sys.variables(&q);
    let mut u: Vec<Interval> = x.iter().map(|v| Interval::around(*v, 1e-9)).collect();
    u[0] = Interval::new(-1.0, 1.0);
    u[1] = Interval::new(-1.0, 1.0);
    let at = |p: &[f64]| -> Vec<Interval> {
        sys.parameters(p, tau)
            .iter()
            .map(|v| Interval::point(*v))
            .collect()
    };
    let test = |u: &[Interval], a: &[Interval]| sys.test_box(u, a, &mut ChainMemo::default(), None);
    assert_eq!(test(&u, &at(&tip)), BoxTest::AllRowsHold);
    // Joint 1 turns about the base z axis: a point 0.2 further from it is out of reach of
    // this box.
    let r = tip[0].hypot(tip[1]);
    let farther = [tip[0] * (r + 0.2) / r, tip[1] * (r + 0.2) / r, tip[2]];
    assert_eq!(test(&u, &at(&farther)), BoxTest::Excluded);
    // The tip rows alone (cosine and sine of the first angle anywhere in [-1, 1]) hold zero.
    let mut f = vec![Interval::point(0.0); sys.size()];
    let nc = sys.circles().len();
    sys.evaluate_rows_affine(&u, &at(&farther), &mut f, 0..sys.leading_rows());
    assert!(f[nc..nc + 3].iter().all(|v| v.contains_zero()), "{f:?}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// On random spatial four-joint arms, at the tip and torque of a random configuration: the
    /// certified real solutions satisfy the equations to rounding, are pairwise distinct, and
    /// (the set being complete) include the configuration the point was made from.
    #[test]
    fn certified_solutions_are_true_and_distinct(
        (chain, q0, kn) in arb_chain_with(4..=4, arb_kind())
            .prop_flat_map(|c| { let q = arb_configuration(&c); (Just(c), q, 1usize..=4) })
    ) {
        let failure = Failure::from_number(&chain, kn).unwrap();
        let Ok(sys) = ZeroTorqueSystem::free(&failure) else { return Ok(()); };
        let (tip, tau) = tip_and_torque(&chain, failure.joint(), &q0, 3);
        let generic = GenericSolutions::new(&sys, 5, &TrackOptions::default()).unwrap();
        let s = solve_at(&sys, &generic, &sys.parameters(&tip, tau), &TrackOptions::default()).unwrap();
        let found = real_configurations(&sys, &s);
        let scale = chain.length_scale();
        for q in &found {
            let (t, tq) = tip_and_torque(&chain, failure.joint(), q, 3);
            for r in 0..3 {
                prop_assert!((t[r] - tip[r]).abs() < 1e-9 * scale);
            }
            prop_assert!((tq - tau).abs() < 1e-8 * (1.0 + tau.abs()));
        }
        for (i, a) in found.iter().enumerate() {
            for b in &found[..i] {
                prop_assert!(!same_configuration(&chain, a, b));
            }
        }
        if s.complete {
            let ends: Vec<_> = s.endpoints.iter().map(|e| (e.path.end, e.certificate.as_ref().map(|c| c.nature), e.x.clone())).collect();
            prop_assert!(found.iter().any(|q| same_configuration(&chain, q, &q0)), "{q0:?} not among {found:?}: generic {} of {} paths, failed {}, joint {kn}, kinds {:?}, ends {:?}", generic.count(), generic.start_paths(), generic.failed(), chain.canonical().kinds(), ends);
        }
        for e in &s.endpoints {
            if let Some(cert) = &e.certificate {
                prop_assert!(cert.nature == Nature::Real || cert.center.iter().any(|v| v.im.abs() > cert.radius));
            }
        }
    }
}
