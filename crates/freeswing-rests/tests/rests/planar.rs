//! The polynomial method against the brute-force sweep on random arms and points, its special
//! cases, and the paper's Figure 4 point.

use freeswing_gravity::{GravityWorkspace, Stability};
use freeswing_model::{Chain, Failure, JointIndex, Limits, RestKind, Vec3, embedded, wrap_angle};

use crate::support::sweep::{LimitedSweepSolution, SweepRest, sweep, sweep_with_limits};
use crate::support::{Planar, chain};
use freeswing_rests::{PlanarArm, PlanarError, PlanarFailure, PlanarSolution, SolutionSet};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

fn counts(planar: &Planar, k: JointIndex, p: [f64; 2]) -> Option<(usize, usize)> {
    let c = planar.count(k, p).unwrap();
    (!c.infinite).then_some((c.stable, c.all))
}

/// Every solution reported satisfies the general model: the tip at p, zero torque on k, and the
/// general model's stability.
fn check_against_general_model(chain: &Chain, planar: &Planar, k: JointIndex, p: [f64; 2]) {
    let SolutionSet::Finite(sols) = planar.solve(k, p).unwrap() else {
        return;
    };
    let mut ws = GravityWorkspace::new(chain);
    for s in &sols {
        ws.update(&s.q).unwrap();
        let tip = ws.kinematics().tip();
        assert!(
            (tip.x - p[0]).abs() < 1e-9 && (tip.y - p[1]).abs() < 1e-9,
            "{tip} vs {p:?}"
        );
        let scale = chain.total_mass() * chain.gravity().norm() * chain.reach().unwrap();
        assert!(
            ws.tau(k).unwrap().abs() < 1e-9 * scale,
            "tau = {}",
            ws.tau(k).unwrap()
        );
        let st = ws.stability(k).unwrap();
        assert_eq!(
            s.stable,
            st.stability == Stability::Stable,
            "{s:?} vs {st:?}"
        );
        assert!(
            (s.margin - st.margin).abs() < 1e-8 * scale,
            "{} vs {}",
            s.margin,
            st.margin
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(120))]

    #[test]
    fn polynomial_and_sweep_agree_on_random_arms(
        l in proptest::array::uniform3(0.3f64..2.0),
        m in proptest::array::uniform3(0.1f64..3.0),
        frac in proptest::array::uniform3(0.0f64..1.0),
        theta in proptest::array::uniform3(-PI..PI),
        gravity_angle in prop_oneof![Just(-PI / 2.0), -PI..PI],
        k in 1usize..=3,
        radius in 0.0f64..1.0,
        angle in -PI..PI,
    ) {
        let d = [l[0] * frac[0], l[1] * frac[1], l[2] * frac[2]];
        let g = Vec3::new(gravity_angle.cos(), gravity_angle.sin(), 0.0) * 9.81;
        let c = chain(l, m, d, theta, g);
        let planar = Planar::from_chain(&c).unwrap();
        let k = c.joint_number(k).unwrap();
        let reach = l.iter().sum::<f64>();
        let p = [radius * reach * angle.cos(), radius * reach * angle.sin()];
        let here = counts(&planar, k, p);
        prop_assume!(here.is_some());
        // Skip points within 1e-5 of a multiplicity boundary (the counts nearby differ).
        let h = 1e-5;
        for (dx, dy) in [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)] {
            prop_assume!(counts(&planar, k, [p[0] + dx, p[1] + dy]) == here);
        }
        let (stable, all) = here.unwrap();
        let brute = sweep(&c, k, p, 20_000).unwrap();
        let brute_stable = brute.iter().filter(|s| s.stability == Stability::Stable).count();
        prop_assert_eq!(all, brute.len(), "all: polynomial {} vs sweep {:?}", all, brute);
        prop_assert_eq!(stable, brute_stable, "stable");
        check_against_general_model(&c, &planar, k, p);
    }
}

/// Joint limits drawn for one joint: none, an ordinary range, one wider than a turn, or one off
/// centre past pi.
fn arb_limits() -> impl Strategy<Value = Option<Limits>> {
    prop_oneof![
        1 => Just(None),
        4 => (-PI..PI, 0.3f64..(2.0 * PI)).prop_map(|(lower, w)| Some(Limits { lower, upper: lower + w })),
        1 => (0.0f64..1.0).prop_map(|x| Some(Limits { lower: -2.0 * PI + x, upper: 2.0 * PI })),
        1 => (0.3f64..1.5).prop_map(|lower| Some(Limits { lower, upper: lower + 3.5 })),
    ]
}

fn rest_of(s: &PlanarSolution) -> SweepRest {
    match s.rest {
        RestKind::Free => SweepRest::Free,
        RestKind::LowerStop => SweepRest::Lower,
        RestKind::UpperStop => SweepRest::Upper,
        RestKind::Locked => panic!("the polynomial method solves free-swinging joints only"),
    }
}

/// Every configuration of `ours` is one of `brute` of the same rest kind and stability, and
/// the other way round (angles compared modulo 2 pi).
fn same_rests(
    ours: &[PlanarSolution],
    brute: &[LimitedSweepSolution],
) -> Result<(), TestCaseError> {
    let close = |a: &[f64; 3], b: &[f64; 3]| (0..3).all(|i| wrap_angle(a[i] - b[i]).abs() < 1e-6);
    let total: usize = ours.iter().map(|s| s.multiplicity).sum();
    prop_assert_eq!(
        total,
        brute.len(),
        "polynomial {:?}\nsweep {:?}",
        ours,
        brute
    );
    for s in ours {
        let m = brute.iter().find(|b| close(&b.q, &s.q));
        prop_assert!(m.is_some(), "{:?} not in the sweep {:?}", s, brute);
        let m = m.unwrap();
        prop_assert_eq!(rest_of(s), m.rest, "{:?} vs {:?}", s, m);
        prop_assert_eq!(s.stable, m.stable, "{:?} vs {:?}", s, m);
        if s.rest.is_stop() {
            prop_assert!(
                (s.torque - m.tau).abs() < 1e-8 * (1.0 + m.tau.abs()),
                "{:?} vs {:?}",
                s,
                m
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The polynomial method with limits and stops against the sweep with limits (the
    /// independent check of issue 13) on random arms with random limits.
    #[test]
    fn limited_polynomial_and_limited_sweep_agree_on_random_arms(
        l in proptest::array::uniform3(0.3f64..2.0),
        m in proptest::array::uniform3(0.1f64..3.0),
        frac in proptest::array::uniform3(0.0f64..1.0),
        theta in proptest::array::uniform3(-PI..PI),
        gravity_angle in prop_oneof![Just(-PI / 2.0), -PI..PI],
        limits in proptest::array::uniform3(arb_limits()),
        k in 1usize..=3,
        radius in 0.0f64..1.0,
        angle in -PI..PI,
    ) {
        let d = [l[0] * frac[0], l[1] * frac[1], l[2] * frac[2]];
        let g = Vec3::new(gravity_angle.cos(), gravity_angle.sin(), 0.0) * 9.81;
        let c = (0..3).fold(chain(l, m, d, theta, g), |c, j| {
            c.with_limits(JointIndex::new(j), limits[j]).unwrap()
        });
        let failure = Failure::from_number(&c, k).unwrap();
        let planar = PlanarFailure::new(&failure).unwrap();
        let reach = l.iter().sum::<f64>();
        let p = [radius * reach * angle.cos(), radius * reach * angle.sin()];
        let here = planar.count(p).unwrap();
        prop_assume!(!here.infinite);
        // Skip points within 1e-5 of a boundary of any kind (the counts nearby differ).
        let h = 1e-5;
        for (dx, dy) in [(h, 0.0), (-h, 0.0), (0.0, h), (0.0, -h)] {
            prop_assume!(planar.count([p[0] + dx, p[1] + dy]).unwrap() == here);
        }
        let SolutionSet::Finite(ours) = planar.solve(p).unwrap() else { unreachable!() };
        let brute = sweep_with_limits(&c, failure.joint(), p, 20_000).unwrap();
        same_rests(&ours, &brute)?;
        // No configuration outside the limits, every stop rest pushed into its stop.
        for s in &ours {
            prop_assert!(c.within_limits(&s.q), "{:?}", s);
            prop_assert!(s.within_limits);
            if let Some(v) = failure.stop_value(s.rest) {
                prop_assert_eq!(s.q[failure.joint().get()], v);
                prop_assert!(failure.torque_holds(s.rest, s.torque));
            }
        }
        prop_assert_eq!(here.on_stop, ours.iter().filter(|s| s.rest.is_stop()).map(|s| s.multiplicity).sum::<usize>());
    }
}

fn limited_paper_arm() -> Chain {
    embedded::load("paper-planar-limited").unwrap()
}

#[test]
fn stop_rests_of_the_limited_paper_arm() {
    // Joint 2 on its lower stop (-pi/2): links 1 and 2 form one rigid link of length sqrt 2 from
    // joint 1 to joint 3, so a point reachable only that way is found in closed form.
    let arm = limited_paper_arm();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let planar = PlanarFailure::new(&failure).unwrap();
    // q = (pi/4, -pi/2, -pi/4): link 1 at 45 deg, link 2 at -45 deg, link 3 at -90 deg.
    let q = [PI / 4.0, -FRAC_PI_2, -PI / 4.0];
    let h = 0.5f64.sqrt();
    let p = [2.0 * h, -1.0];
    let SolutionSet::Finite(sols) = planar.solve(p).unwrap() else {
        panic!("infinite")
    };
    let hit = sols
        .iter()
        .find(|s| (0..3).all(|i| (s.q[i] - q[i]).abs() < 1e-9))
        .unwrap_or_else(|| panic!("{q:?} not among {sols:?}"));
    // The centres of mass of links 2-3 lie right of joint 2 (at x = h): links 2 and 3 at x
    // h + h/2 and 2h, so tau_2 = g (2 h + 2 h - 2 h) > 0 ... pushes into the lower stop.
    assert_eq!(hit.rest, RestKind::LowerStop);
    assert!(hit.stable && hit.torque > 0.0, "{hit:?}");
    let mut ws = freeswing_gravity::GravityWorkspace::new(&arm);
    ws.update(&hit.q).unwrap();
    assert!((ws.tau(failure.joint()).unwrap() - hit.torque).abs() < 1e-12);
    // Ignoring limits, the same point has no stop rest and no configuration there.
    let ignored = PlanarFailure::new(
        &failure
            .with_limit_policy(freeswing_model::LimitPolicy::Ignore)
            .unwrap(),
    )
    .unwrap();
    let SolutionSet::Finite(free) = ignored.solve(p).unwrap() else {
        panic!("infinite")
    };
    assert!(free.iter().all(|s| s.rest == RestKind::Free));
    assert!(
        free.iter()
            .all(|s| (0..3).any(|i| (s.q[i] - q[i]).abs() > 1e-6))
    );
}

#[test]
fn limits_filter_free_rests_on_a_grid_of_the_limited_paper_arm() {
    // Every free rest of the limited arm is a free rest of the unlimited one within the limits,
    // and every such one is kept.
    let limited = limited_paper_arm();
    let plain = embedded::load("paper-planar").unwrap();
    for k in 1..=3 {
        let a = PlanarFailure::new(&Failure::from_number(&limited, k).unwrap()).unwrap();
        let b = PlanarFailure::new(&Failure::from_number(&plain, k).unwrap()).unwrap();
        for i in 0..13 {
            for j in 0..13 {
                let p = [-3.0 + 0.5 * i as f64 + 0.013, -3.0 + 0.5 * j as f64 + 0.007];
                let (SolutionSet::Finite(sa), SolutionSet::Finite(sb)) =
                    (a.solve(p).unwrap(), b.solve(p).unwrap())
                else {
                    panic!("infinite")
                };
                let inside = |q: &[f64; 3]| {
                    q.iter().all(|v| v.abs() <= FRAC_PI_2) && q[k - 1].abs() < FRAC_PI_2
                };
                let expect: Vec<_> = sb.iter().filter(|s| inside(&s.q)).collect();
                let free: Vec<_> = sa.iter().filter(|s| s.rest == RestKind::Free).collect();
                assert_eq!(free.len(), expect.len(), "joint {k} at {p:?}");
                for (x, y) in free.iter().zip(&expect) {
                    assert_eq!(x.q, y.q);
                    assert_eq!(x.stable, y.stable);
                }
            }
        }
    }
}

#[test]
fn paper_arm_general_model_agreement_on_a_grid() {
    let arm = embedded::load("paper-planar").unwrap();
    let planar = Planar::from_chain(&arm).unwrap();
    for k in 1..=3 {
        let k = arm.joint_number(k).unwrap();
        for i in 0..15 {
            for j in 0..15 {
                let p = [-3.0 + 0.4 * i as f64 + 0.013, -3.0 + 0.4 * j as f64 + 0.007];
                check_against_general_model(&arm, &planar, k, p);
            }
        }
    }
}

#[test]
fn figure_4_point_for_both_readings() {
    // docs/conventions.md: at (0.41, -1.01) the stated arm (d = 1/2) has two stable configurations with
    // joint 2 failed; with the masses at the link ends (d = 1) it has four.
    let k = JointIndex::new(1);
    let stated_arm = embedded::load("paper-planar").unwrap();
    let stated = Planar::from_chain(&stated_arm).unwrap();
    let c = stated.count(k, [0.41, -1.01]).unwrap();
    assert_eq!(c.stable, 2, "{c:?}");
    let ends = chain(
        [1.0; 3],
        [1.0; 3],
        [1.0; 3],
        [0.0; 3],
        Vec3::new(0.0, -9.81, 0.0),
    );
    let c = Planar::from_chain(&ends)
        .unwrap()
        .count(k, [0.41, -1.01])
        .unwrap();
    assert_eq!(c.stable, 4, "{c:?}");
    // Along y = -1.01 the four-solution band of the stated arm spans roughly x = 0.11..0.34.
    let four: Vec<f64> = (0..200)
        .map(|i| i as f64 * 0.005)
        .filter(|&x| stated.count(k, [x, -1.01]).unwrap().stable == 4)
        .collect();
    assert!(!four.is_empty());
    let (lo, hi) = (four[0], four[four.len() - 1]);
    assert!(
        (lo - 0.11).abs() < 0.02 && (hi - 0.34).abs() < 0.02,
        "{lo}..{hi}"
    );
}

#[test]
fn py_zero_solves_the_factor_and_finds_mirror_pairs() {
    let arm = embedded::load("paper-planar").unwrap();
    let planar = Planar::from_chain(&arm).unwrap();
    for k in 1..=3 {
        let k = arm.joint_number(k).unwrap();
        for x in [0.3, 1.1, 1.7, 2.5, -0.8, -2.2] {
            let SolutionSet::Finite(sols) = planar.solve(k, [x, 0.0]).unwrap() else {
                panic!()
            };
            // Mirror symmetry about the x axis: (psi) -> (-psi).
            for s in &sols {
                let mirrored = sols.iter().any(|t| {
                    (0..3).all(|i| {
                        ((t.psi[i] + s.psi[i] + PI).rem_euclid(2.0 * PI) - PI).abs() < 1e-7
                    })
                });
                assert!(mirrored, "k={k} x={x}: {s:?} has no mirror in {sols:?}");
            }
            // And the counts agree with nearby points off the axis (no fold at y = 0 here).
            let c0 = planar.count(k, [x, 0.0]).unwrap();
            let c1 = planar.count(k, [x, 1e-7]).unwrap();
            assert_eq!(c0.all, c1.all, "k={k} x={x}");
        }
    }
}

/// The special path against the general model and the sweep at `points`, finding something.
fn agrees_with_the_sweep(c: &Chain, planar: &Planar, k: JointIndex, points: &[(f64, f64)]) {
    let mut any = 0;
    for &(x, y) in points {
        let SolutionSet::Finite(sols) = planar.solve(k, [x, y]).unwrap() else {
            panic!("infinite at ({x}, {y})")
        };
        any += sols.len();
        check_against_general_model(c, planar, k, [x, y]);
        let brute = sweep(c, k, [x, y], 20_000).unwrap();
        assert_eq!(sols.len(), brute.len(), "({x}, {y}): {sols:?} vs {brute:?}");
    }
    assert!(any > 0);
}

#[test]
fn zero_pseudomass_cases_have_their_own_path() {
    // m^_3 = 0 for a joint-1 failure: link 3 massless and link 2's mass at joint 2 (d2 = 0 gives
    // no share to joint 3).
    let c = chain(
        [1.0, 0.8, 0.6],
        [1.0, 1.0, 0.0],
        [0.5, 0.0, 0.3],
        [0.0; 3],
        Vec3::new(0.0, -9.81, 0.0),
    );
    let planar = Planar::from_chain(&c).unwrap();
    let k = JointIndex::new(0);
    assert_eq!(planar.pseudomasses(k).unwrap()[2], 0.0);
    agrees_with_the_sweep(
        &c,
        &planar,
        k,
        &[
            (0.4, -0.9),
            (0.9, 0.7),
            (-0.5, -1.3),
            (1.5, -0.2),
            (0.1, 1.6),
        ],
    );
    // m^_2 = 0 for a joint-1 failure: d2 m2 / l2 + (l3 - d3)/l3 m3 = 0 with d2 = 0 and d3 = l3.
    let c = chain(
        [1.0, 0.8, 0.6],
        [1.0, 1.0, 1.0],
        [0.5, 0.0, 0.6],
        [0.0; 3],
        Vec3::new(0.0, -9.81, 0.0),
    );
    let planar = Planar::from_chain(&c).unwrap();
    assert_eq!(planar.pseudomasses(k).unwrap()[1], 0.0);
    agrees_with_the_sweep(
        &c,
        &planar,
        k,
        &[(0.4, -0.9), (0.9, 0.7), (-0.5, -1.3), (1.5, -0.2)],
    );
}

#[test]
fn infinitely_many_solutions_are_reported_as_such() {
    // Zero gravity: every configuration is torque-free.
    let zero_g = embedded::load("paper-planar")
        .unwrap()
        .with_gravity(Vec3::zeros())
        .unwrap();
    let planar = Planar::from_chain(&zero_g).unwrap();
    assert_eq!(
        planar.solve(JointIndex::new(1), [1.0, 0.5]).unwrap(),
        SolutionSet::Infinite
    );
    // Joint 3 failed with a massless link 3: its torque vanishes in every configuration.
    let c = chain(
        [1.0; 3],
        [1.0, 1.0, 0.0],
        [0.5; 3],
        [0.0; 3],
        Vec3::new(0.0, -9.81, 0.0),
    );
    let planar = Planar::from_chain(&c).unwrap();
    assert!(
        planar
            .count(JointIndex::new(2), [1.0, 0.5])
            .unwrap()
            .infinite
    );
}

#[test]
fn ineligible_arms_are_refused_with_a_reason() {
    let spatial = embedded::load("paper-spatial").unwrap();
    assert_eq!(
        PlanarArm::from_chain(&spatial),
        Err(PlanarError::NotThreeJoints(4))
    );
    let offset = embedded::load("paper-planar-offset").unwrap();
    assert!(matches!(
        PlanarArm::from_chain(&offset),
        Err(PlanarError::ComOffLine { joint: 1, .. })
    ));
    let spring = embedded::load("paper-planar-spring").unwrap();
    let planar = Planar::from_chain(&spring).unwrap();
    assert_eq!(
        planar.solve(JointIndex::new(1), [1.0, 0.0]),
        Err(PlanarError::Spring(2))
    );
    // The spring on joint 2 does not matter when joint 1 fails.
    assert!(planar.solve(JointIndex::new(0), [1.0, 0.0]).is_ok());
    let paper = embedded::load("paper-planar").unwrap();
    let arm = Planar::from_chain(&paper).unwrap();
    // Joint 4 is no joint of the arm: refused once, where the failure is built.
    assert!(matches!(
        freeswing_model::Failure::new(&paper, JointIndex::new(3)),
        Err(freeswing_model::ModelError::JointOutOfRange { number: 4, dof: 3 })
    ));
    assert_eq!(
        arm.pseudomasses(JointIndex::new(3)),
        Err(PlanarError::FailedJoint(4))
    );
    // A partial failure is not the polynomial's case.
    let partial = freeswing_model::Failure::new(&paper, JointIndex::new(1))
        .unwrap()
        .with_torque_bound(1.0)
        .unwrap();
    assert!(matches!(
        freeswing_rests::PlanarFailure::new(&partial),
        Err(PlanarError::PartialFailure { joint: 2, .. })
    ));
    assert!(matches!(
        arm.solve(JointIndex::new(0), [f64::NAN, 0.0]),
        Err(PlanarError::NonFinitePoint(..))
    ));
    let tilted = embedded::load("paper-planar")
        .unwrap()
        .with_gravity(Vec3::new(0.0, -9.0, -1.0))
        .unwrap();
    assert_eq!(PlanarArm::from_chain(&tilted), Err(PlanarError::NotPlanar));
}

#[test]
fn counts_are_even_everywhere_on_a_fine_grid_of_the_paper_arm() {
    // Points that once gave odd counts (roots next to c1 = 1, clusters of two configurations
    // sharing c1, a genuine root beside a spurious one), then a whole fine grid.
    let arm = embedded::load("paper-planar").unwrap();
    let planar = Planar::from_chain(&arm).unwrap();
    let cases = [
        (2, [0.9455399999999998, 0.0030600000000000627], 4, 2),
        (3, [-0.21726, -0.97614], 4, 2),
        (3, [0.9883799999999998, -0.021419999999999995], 4, 2),
        (3, [0.10709999999999997, -0.9944999999999999], 4, 2),
    ];
    for (k, p, all, stable) in cases {
        let c = planar.count(arm.joint_number(k).unwrap(), p).unwrap();
        assert_eq!((c.all, c.stable), (all, stable), "k={k} p={p:?}");
    }
    let n = 500;
    for k in 1..=3 {
        let k = arm.joint_number(k).unwrap();
        for j in 0..n {
            for i in 0..n {
                let p = [
                    -3.06 + (i as f64 + 0.5) * 6.12 / n as f64,
                    -3.06 + (j as f64 + 0.5) * 6.12 / n as f64,
                ];
                let c = planar.count(k, p).unwrap();
                assert!(
                    c.all.is_multiple_of(2) && c.stable.is_multiple_of(2),
                    "k={k} p={p:?}: {c:?}"
                );
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    /// Zero-torque configurations appear and vanish in pairs at folds, where one counts twice: the
    /// number of all solutions is even everywhere, boundaries included. (Stable counts can change
    /// by one where the outboard centre of mass passes through the failed joint, so only the
    /// count of all solutions is asserted.)
    #[test]
    fn counts_are_even_on_random_arms_anywhere(
        l in proptest::array::uniform3(0.3f64..2.0),
        m in proptest::array::uniform3(0.1f64..3.0),
        frac in proptest::array::uniform3(0.05f64..0.95),
        k in 1usize..=3,
        radius in 0.0f64..1.0,
        angle in -PI..PI,
    ) {
        let d = [l[0] * frac[0], l[1] * frac[1], l[2] * frac[2]];
        let c = chain(l, m, d, [0.0; 3], Vec3::new(0.0, -9.81, 0.0));
        let planar = Planar::from_chain(&c).unwrap();
        let k = c.joint_number(k).unwrap();
        let reach = l.iter().sum::<f64>();
        let p = [radius * reach * angle.cos(), radius * reach * angle.sin()];
        let counts = planar.count(k, p).unwrap();
        prop_assert!(counts.all.is_multiple_of(2), "{:?}", counts);
    }
}

#[test]
fn shared_c1_pair_inside_a_wide_cluster() {
    // A light arm with a heavy last link: two configurations with nearly the same c1 that the
    // root finder cannot separate; both must be found (once a stray count of 1).
    let l = [1.9079810271216462, 0.3, 0.6590688377849034];
    let m = [0.1, 0.1, 2.816188705633291];
    let f = [0.05, 0.05, 0.8555277329973636];
    let c = chain(
        l,
        m,
        [l[0] * f[0], l[1] * f[1], l[2] * f[2]],
        [0.0; 3],
        Vec3::new(0.0, -9.81, 0.0),
    );
    let planar = Planar::from_chain(&c).unwrap();
    let k = c.joint_number(2).unwrap();
    for y in [0.01951703368030422, 0.03] {
        let p = [-1.7819655644023478, y];
        let counts = planar.count(k, p).unwrap();
        assert_eq!((counts.all, counts.stable), (4, 2), "y = {y}");
        check_against_general_model(&c, &planar, k, p);
        assert_eq!(sweep(&c, k, p, 20_000).unwrap().len(), 4);
    }
}

/// A random arm of the property test (joint 2 failed) whose eliminated polynomial is so flat near
/// `c1 = 1` that its two roots there (0.936 and 0.9998) are one cluster to the root finder: both
/// rests are found (the sweep's two), each solving the general model.
#[test]
fn a_flat_polynomial_hides_no_second_rest() {
    let l = [0.5205022898577283, 0.8118756428067769, 0.6658888632601512];
    let m = [0.1, 1.0243743776841367, 2.791287915057072];
    let frac = [0.0, 0.04070096989640534, 0.9797457742159615];
    let d = [l[0] * frac[0], l[1] * frac[1], l[2] * frac[2]];
    let c = chain(
        l,
        m,
        d,
        [-2.6260056527263353, 0.0, 0.0],
        Vec3::new(0.0, -9.81, 0.0),
    );
    let planar = Planar::from_chain(&c).unwrap();
    let k = c.joint_number(2).unwrap();
    let (radius, angle) = (
        0.2698689340002432 * l.iter().sum::<f64>(),
        -0.332627648627269f64,
    );
    let p = [radius * angle.cos(), radius * angle.sin()];
    let brute = sweep(&c, k, p, 20_000).unwrap();
    assert_eq!(brute.len(), 2);
    assert_eq!(counts(&planar, k, p), Some((2, 2)));
    let SolutionSet::Finite(sols) = planar.solve(k, p).unwrap() else {
        panic!("finitely many rests")
    };
    for b in &brute {
        assert!(
            sols.iter().any(|s| c.same_configuration(&s.q, &b.q, 1e-7)),
            "{:?} missing from {:?}",
            b.q,
            sols.iter().map(|s| s.q).collect::<Vec<_>>()
        );
    }
    check_against_general_model(&c, &planar, k, p);
}
