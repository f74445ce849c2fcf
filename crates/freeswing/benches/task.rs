//! Task studies (docs/tasks.md): 1,000 targets on the Panda, all seven joints free-swinging
//! (issue 34's target is 10,000 in at most 60 s on two cores).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing::polyroot::rng::SplitMix64;
use freeswing::task::{TaskOptions, study};
use freeswing::{LimitPolicy, LoadOptions, load};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("task");
    group.sample_size(10);
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/franka_panda/panda.urdf"
    );
    let opts = LoadOptions {
        tip: Some("panda_hand_tcp".into()),
        ..Default::default()
    };
    let panda = load(path, &opts).unwrap().chain;
    // Targets spread over the box the Panda's reach fills: x, y in [-0.8, 0.8], z in [0, 1.2].
    let mut rng = SplitMix64::new(2);
    let targets: Vec<Vec<f64>> = (0..1000)
        .map(|_| {
            vec![
                rng.uniform(-0.8, 0.8),
                rng.uniform(-0.8, 0.8),
                rng.uniform(0.0, 1.2),
            ]
        })
        .collect();
    let task = TaskOptions::default();
    group.bench_function("panda_1000_targets_all_joints", |b| {
        b.iter(|| {
            black_box(study(&panda, LimitPolicy::Respect, &targets, &task, &|_, _| {}).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
