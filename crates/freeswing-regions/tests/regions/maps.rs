//! Solution-count maps of the paper's arm: the facts of Figures 2 and 3, determinism, and
//! agreement with the point solver cell by cell.

use freeswing_model::{Failure, embedded};
use freeswing_regions::{Grid, solution_map};
use freeswing_rests::{PlanarError, PlanarFailure};

#[test]
fn figures_2_and_3_stable_counts_are_0_2_or_4_with_regions_of_2_and_4() {
    let arm = embedded::load("paper-planar").unwrap();
    let grid = Grid::around_reach(160, arm.reach().unwrap()).unwrap();
    for k in [1, 2] {
        let planar = PlanarFailure::new(&Failure::from_number(&arm, k).unwrap()).unwrap();
        let map = solution_map(&planar, grid, &|_, _| {}).unwrap();
        let h = map.stable_histogram();
        for (c, n) in h.iter().enumerate() {
            assert!(
                *n == 0 || [0, 2, 4].contains(&c),
                "joint {k}: {c} stable solutions in {n} cells"
            );
        }
        assert!(h[2] > 1000 && h[4] > 10, "joint {k}: {h:?}");
        assert!(map.infinite.is_empty());
    }
}

#[test]
fn maps_are_deterministic_and_match_the_point_solver() {
    let arm = embedded::load("paper-planar").unwrap();
    let planar = PlanarFailure::new(&Failure::from_number(&arm, 2).unwrap()).unwrap();
    let grid = Grid::new(37, [-2.5, 2.0, -3.0, 1.5]).unwrap();
    let a = solution_map(&planar, grid, &|_, _| {}).unwrap();
    let b = solution_map(&planar, grid, &|_, _| {}).unwrap();
    assert_eq!(a, b);
    for j in (0..37).step_by(5) {
        for i in (0..37).step_by(3) {
            let c = planar.count([grid.x(i), grid.y(j)]).unwrap();
            assert_eq!(a.stable[j][i] as usize, c.stable);
            assert_eq!(a.all[j][i] as usize, c.all);
        }
    }
    // Progress comes before and after every row (ProgressFn's contract), and reaches (37, 37).
    use std::sync::atomic::{AtomicUsize, Ordering};
    let (calls, most) = (AtomicUsize::new(0), AtomicUsize::new(0));
    solution_map(&planar, grid, &|done, total| {
        assert_eq!(total, 37);
        calls.fetch_add(1, Ordering::Relaxed);
        most.fetch_max(done, Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(calls.into_inner(), 2 * 37);
    assert_eq!(most.into_inner(), 37);
}

#[test]
fn ineligible_failed_joint_is_an_error() {
    let arm = embedded::load("paper-planar-spring").unwrap();
    let grid = Grid::new(4, [-1.0, 1.0, -1.0, 1.0]).unwrap();
    // The spring on joint 2 takes the polynomial method away from joint 2's failure only.
    assert_eq!(
        PlanarFailure::new(&Failure::from_number(&arm, 2).unwrap()),
        Err(PlanarError::Spring(2))
    );
    let joint1 = PlanarFailure::new(&Failure::from_number(&arm, 1).unwrap()).unwrap();
    assert!(solution_map(&joint1, grid, &|_, _| {}).is_ok());
}

/// With limits and stops, the numeric solver against the polynomial method: the same rests (kind
/// and configuration) at points away from borders, and numeric maps that agree with polynomial
/// maps but for cells on a border.
#[test]
fn numeric_and_polynomial_agree_with_limits_and_stops() {
    use freeswing_model::wrap_angle;
    use freeswing_regions::numeric_map;
    use freeswing_rests::SolveOptions;
    use freeswing_rests::{MethodChoice, PointSolver};
    let arm = embedded::load("paper-planar-limited").unwrap();
    let grid = Grid::around_reach(17, arm.reach().unwrap()).unwrap();
    for k in 1..=3 {
        let failure = Failure::from_number(&arm, k).unwrap();
        let planar = PlanarFailure::new(&failure).unwrap();
        let opts = SolveOptions {
            starts: 48,
            ..SolveOptions::default()
        };
        let numeric = PointSolver::new(&failure, MethodChoice::Numeric, opts);
        let poly = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
        let a = solution_map(&planar, grid, &|_, _| {}).unwrap();
        let b = numeric_map(&numeric, grid, &|_, _| {}).unwrap();
        let n = grid.n();
        let border = |m: &[Vec<u8>], i: usize, j: usize| {
            [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(di, dj)| {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    (0..n as i64).contains(&ii)
                        && (0..n as i64).contains(&jj)
                        && m[jj as usize][ii as usize] != m[j][i]
                })
        };
        let mut differ = 0;
        let mut with_stops = 0;
        for j in 0..n {
            for i in 0..n {
                let p = [grid.x(i), grid.y(j)];
                if a.all[j][i] != b.all[j][i] || a.stable[j][i] != b.stable[j][i] {
                    differ += 1;
                    assert!(
                        border(&a.all, i, j) || border(&a.stable, i, j),
                        "joint {k}: cell {p:?} away from a border differs: polynomial {}/{}, numeric {}/{}",
                        a.stable[j][i],
                        a.all[j][i],
                        b.stable[j][i],
                        b.all[j][i]
                    );
                    continue;
                }
                if border(&a.all, i, j) || border(&a.stable, i, j) {
                    continue;
                }
                // The same rests, kind by kind.
                let (x, y) = (poly.solve(&p).unwrap(), numeric.solve(&p).unwrap());
                assert_eq!(x.count(), y.count(), "joint {k} at {p:?}");
                for r in &x.rests {
                    with_stops += usize::from(r.rest.is_stop());
                    let m = y.rests.iter().find(|s| {
                        s.rest == r.rest
                            && s.q
                                .iter()
                                .zip(&r.q)
                                .all(|(u, v)| wrap_angle(u - v).abs() < 1e-6)
                    });
                    assert!(
                        m.is_some(),
                        "joint {k} at {p:?}: {r:?} not found numerically"
                    );
                    assert_eq!(m.unwrap().stability, r.stability);
                }
            }
        }
        assert!(
            differ * 20 <= n * n,
            "joint {k}: {differ} of {} cells differ",
            n * n
        );
        assert!(with_stops > 0, "joint {k}: no stop rests compared");
    }
}
