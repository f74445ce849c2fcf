//! Solution-count maps of the paper's arm: the facts of Figures 2 and 3, determinism, and
//! agreement with the point solver cell by cell.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use freeswing_model::{Failure, embedded};
use freeswing_polyroot::{PlanarError, PlanarFailure};
use freeswing_regions::{Grid, solution_map};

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
    let rows = std::sync::atomic::AtomicUsize::new(0);
    solution_map(&planar, grid, &|_, _| {
        rows.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(rows.into_inner(), 37);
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
