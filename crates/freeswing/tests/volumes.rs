//! The voxel workspace against the tracer and classifier: `paper-spatial`'s stable volume after
//! a joint-4 failure against the stable regions' areas summed over a stack of slices.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use freeswing::regions::RegionOptions;
use freeswing::trace::CurveKind;
use freeswing::workspace::{Label, WorkspaceOptions, failed_workspace};
use freeswing::{Failure, LoadOptions, Plane, RegionsOptions, load, regions_of};

/// Slices z = -3.8, -3.4, ..., 3.8 (midpoint rule, dz = 0.4), each traced and classified with
/// the stability curves bounding regions (so a region's stable count is constant), against the
/// workspace's estimate at 0.1 m: within 2 % for the stable volume and for the reachable one.
#[test]
fn spatial_volume_agrees_with_a_stack_of_slices() {
    let arm = load("paper-spatial", &LoadOptions::default())
        .unwrap()
        .chain;
    let failure = Failure::from_number(&arm, 4).unwrap();
    let mut classify = RegionOptions::for_failure(&failure);
    classify.kinds.push(CurveKind::Stability);
    let opts = RegionsOptions {
        trace: Default::default(),
        classify,
    };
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
