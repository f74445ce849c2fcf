//! The voxel workspace against the tracer and classifier: `paper-spatial`'s stable volume after
//! a joint-4 failure against the stable regions' areas summed over a stack of slices.

use freeswing::regions::RegionOptions;
use freeswing::trace::CurveKind;
use freeswing::workspace::{Label, WorkspaceOptions, failed_workspace};
use freeswing::{Chain, Failure, LoadOptions, Plane, RegionsOptions, load, regions_of};

fn spatial_arm() -> Chain {
    load("paper-spatial", &LoadOptions::default())
        .unwrap()
        .chain
}

/// The default trace, and regions bounded by the stability curves too (so that a region's stable
/// count is constant).
fn regions_options(failure: &Failure<'_>) -> RegionsOptions {
    let mut classify = RegionOptions::for_failure(failure);
    classify.kinds.push(CurveKind::Stability);
    RegionsOptions {
        trace: Default::default(),
        classify,
    }
}

/// Slices z = -3.8, -3.4, ..., 3.8 (midpoint rule, dz = 0.4), each traced and classified with
/// the stability curves bounding regions (so a region's stable count is constant), against the
/// workspace's estimate at 0.1 m: within 2 % for the stable volume and for the reachable one.
#[test]
fn spatial_volume_agrees_with_a_stack_of_slices() {
    let arm = spatial_arm();
    let failure = Failure::from_number(&arm, 4).unwrap();
    let opts = regions_options(&failure);
    let dz = 0.4;
    let (mut stable, mut reachable) = (0.0, 0.0);
    for i in 0..20 {
        let z = -3.8 + dz * f64::from(i);
        let plane: Plane = format!("z={z}").parse().unwrap();
        let (_, regions) = regions_of(&failure, Some(plane), &opts, &|_, _, _| {}).unwrap();
        for r in &regions.regions {
            if r.stable > 0 {
                stable += r.area * dz;
            }
            if r.all > 0 {
                reachable += r.area * dz;
            }
        }
    }
    let w = failed_workspace(
        &failure,
        &WorkspaceOptions {
            resolution: Some(0.1),
            ..Default::default()
        },
        &|_, _| {},
    )
    .unwrap();
    let (vs, vr) = (w.estimate(Label::Stable), w.estimate(Label::Unstable));
    eprintln!("slices: stable {stable:.3}, reachable {reachable:.3}; voxels: {vs:.3}, {vr:.3}");
    assert!((vs - stable).abs() < 0.02 * stable, "{vs} vs {stable}");
    assert!(
        (vr - reachable).abs() < 0.02 * reachable,
        "{vr} vs {reachable}"
    );
}

/// The slices of the stack whose regions once came out wrong, against certified counts at a grid
/// of points: at z = 0.2 (the two outer crescents, unstable at +y and stable at -y, split only
/// by a stability curve along the x axis whose tip reaches the outer fold within the snapping
/// distance) and z = -2.6 (two fold circles, one of whose crossings with a stability curve was
/// snapped so that two edges crossed without a vertex, leaving 3 regions for 6). Every point
/// 0.02 m clear of every boundary has the counts of the innermost region holding it.
#[test]
fn spatial_regions_agree_with_certified_counts_where_they_once_merged() {
    use freeswing::{MethodChoice, PointSolver, SolveOptions};
    let arm = spatial_arm();
    let failure = Failure::from_number(&arm, 4).unwrap();
    let opts = regions_options(&failure);
    let solver = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
    for z in [0.2, -2.6] {
        let plane: Plane = format!("z={z}").parse().unwrap();
        let (_, r) = regions_of(&failure, Some(plane), &opts, &|_, _, _| {}).unwrap();
        let (mut checked, mut wrong) = (0, Vec::new());
        for i in 0..24 {
            for j in 0..24 {
                let c = [
                    4.0 * (2.0 * (f64::from(i) + 0.41) / 24.0 - 1.0),
                    4.0 * (2.0 * (f64::from(j) + 0.59) / 24.0 - 1.0),
                ];
                if r.clearance(c) < 0.02 {
                    continue;
                }
                let s = solver.solve(&[c[0], c[1], z]).unwrap();
                assert!(s.complete, "{c:?}: the count is not complete");
                let expected = r.holding(c).map_or((0, 0), |g| (g.all, g.stable));
                checked += 1;
                if (s.count(), s.stable_count()) != expected {
                    wrong.push(format!(
                        "{c:?}: region says {expected:?}, the solve ({}, {})",
                        s.count(),
                        s.stable_count()
                    ));
                }
            }
        }
        assert!(checked > 300, "z = {z}: {checked} points");
        assert!(
            wrong.is_empty(),
            "z = {z}: {} of {checked}:\n{}",
            wrong.len(),
            wrong.join("\n")
        );
    }
}
