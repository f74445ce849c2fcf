//! Whole traces of the paper's figures (targets: Figure 6 under 0.5 s, Figure 9 under 5 s).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_model::{Failure, Vec3, embedded};
use freeswing_trace::{Plane, TraceOptions, trace};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("trace");
    group.sample_size(20);
    let planar = embedded::load("paper-planar").unwrap();
    let p6 = Failure::from_number(&planar, 2).unwrap();
    group.bench_function("figure_6_all_curves", |b| {
        b.iter(|| {
            black_box(
                trace(&p6, None, &TraceOptions::default())
                    .unwrap()
                    .curves
                    .len(),
            )
        })
    });
    let limited = embedded::load("paper-planar-limited").unwrap();
    let pl = Failure::from_number(&limited, 2).unwrap();
    group.bench_function("limits_joint_2_all_curves", |b| {
        b.iter(|| {
            black_box(
                trace(&pl, None, &TraceOptions::default())
                    .unwrap()
                    .curves
                    .len(),
            )
        })
    });
    let spatial = embedded::load("paper-spatial").unwrap();
    let p9 = Failure::from_number(&spatial, 1).unwrap();
    let z1 = Some(Plane::new(Vec3::z(), 1.0).unwrap());
    group.bench_function("figure_9_all_curves", |b| {
        b.iter(|| {
            black_box(
                trace(&p9, z1, &TraceOptions::default())
                    .unwrap()
                    .curves
                    .len(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
