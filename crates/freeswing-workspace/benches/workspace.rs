//! Voxel workspaces: the paper's spatial arm (failed and healthy; and its joint 4 locked at any of
//! 9 values, issue 33's speed target against the free-swinging one) and the Panda's joint 4.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_model::FailureMode;
use freeswing_model::{Failure, LoadOptions, load};
use freeswing_workspace::{WorkspaceOptions, workspace};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("workspace");
    group.sample_size(10);
    let spatial = load("paper-spatial", &LoadOptions::default())
        .unwrap()
        .chain;
    let failure = Failure::from_number(&spatial, 4).unwrap();
    let coarse = WorkspaceOptions {
        resolution: Some(0.2),
        ..Default::default()
    };
    group.bench_function("paper_spatial_joint_4_at_0_2", |b| {
        b.iter(|| black_box(workspace(&failure, &coarse, &|_, _| {}).unwrap()))
    });
    // docs/failure-modes.md: the failure-tolerant workspace of a joint that locks at any of 9
    // values over a turn, with the healthy one, on the same grid.
    let any = failure
        .with_mode(FailureMode::Locked { values: 9 })
        .unwrap();
    group.bench_function("paper_spatial_joint_4_locked_any_of_9_at_0_2", |b| {
        b.iter(|| black_box(workspace(&any, &coarse, &|_, _| {}).unwrap()))
    });
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/franka_panda/panda.urdf"
    );
    let opts = LoadOptions {
        tip: Some("panda_hand_tcp".into()),
        ..Default::default()
    };
    let panda = load(path, &opts).unwrap().chain;
    let failure = Failure::from_number(&panda, 4).unwrap();
    let five_cm = WorkspaceOptions {
        resolution: Some(0.05),
        ..Default::default()
    };
    group.bench_function("panda_joint_4_at_5cm", |b| {
        b.iter(|| black_box(workspace(&failure, &five_cm, &|_, _| {}).unwrap()))
    });
    // Issue 33's target: the failure-tolerant workspace of a seven-joint arm's joint locking at
    // any of the default 36 values, at the default resolution, in at most three times the
    // free-swinging workspace's time (both with the healthy workspace, as the CLI runs them).
    let default = WorkspaceOptions::default();
    group.bench_function("panda_joint_4_default", |b| {
        b.iter(|| black_box(workspace(&failure, &default, &|_, _| {}).unwrap()))
    });
    let any36 = failure
        .with_mode(FailureMode::Locked {
            values: freeswing_model::DEFAULT_LOCK_VALUES,
        })
        .unwrap();
    group.bench_function("panda_joint_4_locked_any_of_36_default", |b| {
        b.iter(|| black_box(workspace(&any36, &default, &|_, _| {}).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
