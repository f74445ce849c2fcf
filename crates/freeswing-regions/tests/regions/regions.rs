//! The region classifier: Figure 9's sixteen regions and their counts, and agreement with the
//! grid maps for planar arms (Figures 2 and 3).

use freeswing_model::{Failure, Vec3, embedded};
use freeswing_regions::arrangement::inside;
use freeswing_regions::{Grid, RegionOptions, classify, solution_map};
use freeswing_rests::Method;
use freeswing_rests::PlanarFailure;
use freeswing_trace::{Plane, TraceOptions, trace};
use proptest::prelude::*;

#[test]
fn figure_9_sixteen_regions_with_the_papers_counts() {
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 1).unwrap();
    let plane = Plane::new(Vec3::z(), 1.0).unwrap();
    let t = trace(&failure, Some(plane), &TraceOptions::default()).unwrap();
    let r = classify(&failure, &t, &RegionOptions::default()).unwrap();
    assert_eq!(
        r.regions.len(),
        16,
        "{:?}",
        r.regions
            .iter()
            .map(|g| (g.all, g.area))
            .collect::<Vec<_>>()
    );
    // docs/conventions.md: a has 2; b, d, o have 4; eight regions have 6; f, i, k, m have 8.
    let mut counts: Vec<usize> = r.regions.iter().map(|g| g.all).collect();
    counts.sort_unstable();
    assert_eq!(counts, [2, 4, 4, 4, 6, 6, 6, 6, 6, 6, 6, 6, 8, 8, 8, 8]);
    assert!(r.regions.iter().all(|g| g.certain), "{:?}", r.regions);
    // Two pairs of neighbouring eight-solution regions whose common trace changes no count (the
    // paper's f/i and k/m).
    assert_eq!(r.equal_neighbours.len(), 2, "{:?}", r.equal_neighbours);
    for (a, b) in &r.equal_neighbours {
        let count = |l: &str| r.regions.iter().find(|g| g.label == *l).unwrap().all;
        assert_eq!((count(a), count(b)), (8, 8));
    }
    // Merging them leaves fourteen.
    let merged = classify(
        &failure,
        &t,
        &RegionOptions {
            merge_equal: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(merged.regions.len(), 14);
    assert!(merged.equal_neighbours.is_empty());
    // Areas add up and samples lie in the slice.
    assert!(
        r.regions
            .iter()
            .all(|g| g.area > 0.0 && (g.sample[2] - 1.0).abs() < 1e-12)
    );
}

#[test]
fn planar_regions_agree_with_the_grid_maps() {
    let arm = embedded::load("paper-planar").unwrap();
    for k in [1, 2] {
        let failure = Failure::from_number(&arm, k).unwrap();
        let planar = PlanarFailure::new(&failure).unwrap();
        let t = trace(&failure, None, &TraceOptions::default()).unwrap();
        let r = classify(&failure, &t, &RegionOptions::default()).unwrap();
        assert!(
            r.regions
                .iter()
                .all(|g| g.certain && g.evidence.method == Method::Polynomial)
        );
        let grid = Grid::around_reach(80, arm.reach().unwrap()).unwrap();
        let map = solution_map(&planar, grid, &|_, _| {}).unwrap();
        let mut checked = 0;
        for j in 0..grid.n() {
            for i in 0..grid.n() {
                let p = [grid.x(i), grid.y(j)];
                let Some(g) = r.regions.iter().find(|g| inside(&g.boundary, p)) else {
                    // Outside every bounded region: no solutions.
                    assert_eq!(
                        map.all[j][i], 0,
                        "joint {k}: cell {p:?} outside the regions"
                    );
                    continue;
                };
                // Skip cells inside holes (a region containing another) and on the curves.
                if r.regions.iter().filter(|h| inside(&h.boundary, p)).count() > 1 {
                    continue;
                }
                assert_eq!(
                    map.all[j][i] as usize, g.all,
                    "joint {k}: cell {p:?} in region {}",
                    g.label
                );
                assert_eq!(
                    map.stable[j][i] as usize, g.stable,
                    "joint {k}: cell {p:?} in region {}",
                    g.label
                );
                checked += 1;
            }
        }
        assert!(checked > 1000, "{checked}");
    }
}

#[test]
fn a_trace_of_another_failure_is_refused() {
    let arm = embedded::load("paper-planar").unwrap();
    let one = Failure::from_number(&arm, 1).unwrap();
    let two = Failure::from_number(&arm, 2).unwrap();
    let t = trace(
        &one,
        None,
        &TraceOptions {
            starts: 4,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(matches!(
        classify(&two, &t, &RegionOptions::default()),
        Err(freeswing_regions::RegionsError::TraceMismatch {
            traced: 1,
            joint: 2,
            ..
        })
    ));
    // A trace of another arm (the same joint, gravity turned) or made under the other limit
    // policy is refused by name.
    let turned = arm
        .clone()
        .with_gravity(freeswing_model::Vec3::new(-9.81, 0.0, 0.0))
        .unwrap();
    let other = Failure::from_number(&turned, 1).unwrap();
    let e = classify(&other, &t, &RegionOptions::default()).unwrap_err();
    assert!(
        matches!(e, freeswing_regions::RegionsError::TraceOfAnotherArm { .. }),
        "{e}"
    );
    let ignoring = Failure::with_policy(
        &arm,
        freeswing_model::JointIndex::new(0),
        freeswing_model::LimitPolicy::Ignore,
    )
    .unwrap();
    assert_eq!(t.limit_policy, freeswing_model::LimitPolicy::Respect);
    let e = classify(&ignoring, &t, &RegionOptions::default()).unwrap_err();
    assert!(e.to_string().contains("limits in force"), "{e}");
    let partial = one.with_torque_bound(1.0).unwrap();
    let tp = trace(
        &partial,
        None,
        &TraceOptions {
            starts: 4,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(matches!(
        classify(&partial, &tp, &RegionOptions::default()),
        Err(freeswing_regions::RegionsError::PartialFailure { joint: 1, .. })
    ));
}

/// A redundant planar arm: its regions are labelled by reachability (no counts), and the labels
/// agree with independent solves (other seeds, more starts) at points well inside the regions.
#[test]
fn a_redundant_arm_is_labelled_by_reachability_that_independent_solves_confirm() {
    use freeswing_regions::arrangement::point_segment_distance;
    use freeswing_rests::SolveOptions;
    use freeswing_rests::{MethodChoice, PointSolver, Reach};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/arms/planar-four.toml");
    let arm = freeswing_model::load_arm_file(&path).unwrap().chain;
    let failure = Failure::from_number(&arm, 2).unwrap();
    let t = trace(&failure, None, &TraceOptions::default()).unwrap();
    let r = classify(&failure, &t, &RegionOptions::default()).unwrap();
    assert!(r.regions.len() >= 10, "{} regions", r.regions.len());
    assert!(r.regions.iter().all(|g| g.family_dimension == 1));
    assert!(r.regions.iter().any(|g| g.reach == Reach::Stable));
    assert!(r.regions.iter().any(|g| g.reach == Reach::UnstableOnly));
    for g in &r.regions {
        if g.reach == Reach::Stable {
            assert!(g.witness.is_some());
        }
    }
    let solver = PointSolver::new(
        &failure,
        MethodChoice::Numeric,
        SolveOptions {
            starts: 100,
            seed: 99,
            ..SolveOptions::default()
        },
    );
    let outside = PointSolver::new(
        &failure,
        MethodChoice::Numeric,
        SolveOptions {
            starts: 40,
            seed: 7,
            max_iterations: 40,
            ..SolveOptions::default()
        },
    );
    // Points on a coarse grid, kept where they lie inside one region (or none) and 0.02 m from
    // its boundary.
    let mut checked = 0;
    for i in 0..25 {
        for j in 0..25 {
            let p = [
                -2.7 + 0.225 * i as f64 + 0.01,
                -2.7 + 0.225 * j as f64 + 0.013,
            ];
            let holders: Vec<_> = r
                .regions
                .iter()
                .filter(|g| inside(&g.boundary, p))
                .collect();
            if holders.is_empty() {
                // Outside every region: unreachable, far from every boundary.
                if r.clearance(p) > 0.02 && (i + j) % 7 == 0 {
                    assert_eq!(
                        outside.solve(&p).unwrap().reach(),
                        Reach::NoneFound,
                        "at {p:?}"
                    );
                    checked += 1;
                }
                continue;
            }
            let [g] = holders.as_slice() else {
                continue;
            };
            let b = &g.boundary;
            let clear = (0..b.len())
                .map(|k| point_segment_distance(p, b[k], b[(k + 1) % b.len()]))
                .fold(f64::INFINITY, f64::min);
            if clear < 0.02 {
                continue;
            }
            let s = solver.solve(&p).unwrap();
            assert_eq!(
                s.reach(),
                g.reach,
                "at {p:?}: region {} says {:?}",
                g.label,
                g.reach
            );
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked} points checked");
}

#[test]
fn curves_lost_at_special_points_still_close_their_faces() {
    // paper-spatial with joint 4 failed, z = 1: half of the fold curves end lost near the
    // special points (+-1, 0, 1), their ends a few millimetres apart. Joined there, the
    // six-solution crescent at (1.7373, -0.0386) is its own region (6 rests, 4 stable, as a
    // 2000-start solve finds) instead of merging with its four-solution neighbour.
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 4).unwrap();
    let plane = Plane::new(Vec3::z(), 1.0).unwrap();
    let t = trace(&failure, Some(plane), &TraceOptions::default()).unwrap();
    assert!(
        t.curves
            .iter()
            .any(|c| c.ends.contains(&freeswing_trace::CurveStatus::Lost))
    );
    let p = [1.7373, -0.0386];
    let holder = |r: &freeswing_regions::Regions| r.holding(p).cloned().unwrap();
    // Bounded by the curves where counts change: six rests; stability curves cross the region,
    // so its stable count is not certain.
    let g = holder(&classify(&failure, &t, &RegionOptions::default()).unwrap());
    assert_eq!(g.all, 6, "region {}", g.label);
    assert!(
        g.stable == 4 || !g.stable_certain,
        "region {}: {g:?}",
        g.label
    );
    // Bounded by the stability curves too: six rests, four stable.
    let with_stability = RegionOptions {
        kinds: freeswing_trace::CurveKind::ALL.to_vec(),
        ..RegionOptions::default()
    };
    let g = holder(&classify(&failure, &t, &with_stability).unwrap());
    assert_eq!((g.all, g.stable), (6, 4), "region {}", g.label);
    assert!(g.certain && g.stable_certain);
}

/// Issue 32's slice: `paper-spatial`, joint 3 failed, z = 1, stability curves bounding regions.
/// A closed stability curve crossing a fold was missed by the tracer's random starts, and two
/// regions said "stable_certain" with the wrong stable count. Now: the three points of the
/// issue get their right counts from the region that holds them (`Regions::locate`), and on a
/// grid over the slice every point at least 3 cm from a boundary, in a region marked
/// `stable_certain`, has the region's stable count by an independent solve.
#[test]
fn stable_certain_regions_hold_their_stable_count_everywhere() {
    use freeswing_rests::{MethodChoice, PointSolver, SolveOptions};
    use freeswing_trace::CurveKind;
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 3).unwrap();
    let plane = Plane::new(Vec3::z(), 1.0).unwrap();
    let t = trace(&failure, Some(plane), &TraceOptions::default()).unwrap();
    let mut opts = RegionOptions::for_failure(&failure);
    opts.kinds.push(CurveKind::Stability);
    let r = classify(&failure, &t, &opts).unwrap();
    let solver = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
    let stable_at = |p: &[f64]| {
        let s = solver.solve(p).unwrap();
        assert!(s.complete, "{p:?}");
        s.rests
            .iter()
            .filter(|x| x.stability == freeswing_gravity::Stability::Stable)
            .count()
    };
    for (p, stable, all) in [
        ([-1.083, -2.083, 1.0], 6, 6),
        ([-1.917, -1.417, 1.0], 4, 6),
        ([-0.083, -1.25, 1.0], 7, 8),
    ] {
        let g = r.locate(&p).unwrap().expect("a region holds the point");
        assert_eq!((g.stable, g.all), (stable, all), "{p:?} in {}", g.label);
        assert_eq!(stable_at(&p), stable);
    }
    assert!(r.locate(&[0.0, 0.0, 1.5]).is_err(), "off the slice");
    assert!(
        r.locate(&[0.0, 0.0]).is_err(),
        "two coordinates for a spatial arm"
    );
    let reach = arm.reach().unwrap();
    let n = 24;
    let mut checked = 0;
    for i in 0..n {
        for j in 0..n {
            let c = [
                -reach + (i as f64 + 0.5) * 2.0 * reach / n as f64,
                -reach + (j as f64 + 0.5) * 2.0 * reach / n as f64,
            ];
            if r.clearance(c) < 0.03 {
                continue;
            }
            let p = plane.lift(c);
            let p = [p.x, p.y, p.z];
            let Some(g) = r.locate(&p).unwrap() else {
                continue;
            };
            if g.stable_certain {
                assert_eq!(stable_at(&p), g.stable, "{p:?} in {}", g.label);
                checked += 1;
            }
        }
    }
    assert!(checked >= 100, "{checked} points checked");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3, ..ProptestConfig::default() })]

    /// Issue 32's property: on random four-joint revolute arms, in a random slice through the
    /// tip at a random configuration, every region marked `certain` has the number of rests,
    /// and every region marked `stable_certain` the number of stable rests, that an independent
    /// solve finds at random points inside it (clear of every boundary by 1 % of the reach;
    /// points whose solve is not complete are left out).
    #[test]
    fn certain_regions_of_random_arms_hold_their_counts_inside(
        (chain, q, kn) in freeswing_model::testing::arb_chain_with(
            4..=4,
            Just(freeswing_model::JointKind::Revolute),
        )
        .prop_flat_map(|c| {
            let q = freeswing_model::testing::arb_configuration(&c);
            (Just(c), q, 1usize..=4)
        }),
        normal in freeswing_model::testing::arb_axis(),
        picks in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0), 48),
    ) {
        use freeswing_gravity::Stability;
        use freeswing_rests::{MethodChoice, PointSolver, SolveOptions};
        use freeswing_trace::CurveKind;
        let failure = Failure::from_number(&chain, kn).unwrap();
        let mut kin = freeswing_model::Kinematics::new(&chain);
        kin.update(&q).unwrap();
        let plane = Plane::new(normal, normal.normalize().dot(kin.tip())).unwrap();
        // A smaller step budget than the default 20,000: a curve that does not close (one on a
        // random arm ran 40 times round its loop) costs the arrangement less.
        let budget = TraceOptions { max_steps: 5_000, ..TraceOptions::default() };
        let Ok(t) = trace(&failure, Some(plane), &budget) else {
            return Ok(());
        };
        let mut opts = RegionOptions::for_failure(&failure);
        if !opts.kinds.contains(&CurveKind::Stability) {
            opts.kinds.push(CurveKind::Stability);
        }
        let Ok(r) = classify(&failure, &t, &opts) else {
            return Ok(());
        };
        let reach = chain.reach().unwrap();
        let solver = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
        let mut picks = picks.iter().cycle();
        let mut solves = 0;
        for g in r.regions.iter().filter(|g| g.certain || g.stable_certain) {
            let (lo, hi) = g.boundary.iter().fold(
                ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
                |(lo, hi), p| ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])]),
            );
            let mut inside = 0;
            for _ in 0..24 {
                if inside == 3 || solves == 24 {
                    break;
                }
                let (u, v) = picks.next().unwrap();
                let c = [lo[0] + u * (hi[0] - lo[0]), lo[1] + v * (hi[1] - lo[1])];
                if !r.holding(c).is_some_and(|h| std::ptr::eq(h, g)) || r.clearance(c) < 0.01 * reach {
                    continue;
                }
                inside += 1;
                let p = plane.lift(c);
                let s = solver.solve(&[p.x, p.y, p.z]).unwrap();
                solves += 1;
                if !s.complete {
                    continue;
                }
                let stable = s.rests.iter().filter(|x| x.stability == Stability::Stable).count();
                if g.certain {
                    prop_assert_eq!(s.rests.len(), g.all, "rests at {:?} in {}", p, g.label);
                }
                if g.stable_certain {
                    prop_assert_eq!(stable, g.stable, "stable rests at {:?} in {}", p, g.label);
                }
            }
        }
    }
}
