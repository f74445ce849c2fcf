//! The region classifier: Figure 9's sixteen regions and their counts, and agreement with the
//! grid maps for planar arms (Figures 2 and 3).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use freeswing_model::{Failure, Vec3, embedded};
use freeswing_polyroot::PlanarFailure;
use freeswing_regions::arrangement::inside;
use freeswing_regions::{Grid, Method, RegionOptions, classify, solution_map};
use freeswing_trace::{Plane, TraceOptions, trace};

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
    // design.md: a has 2; b, d, o have 4; eight regions have 6; f, i, k, m have 8.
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
