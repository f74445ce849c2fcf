//! Whole traces of the paper's figures (targets: Figure 6 under 0.5 s, Figure 9 under 5 s).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_model::{Vec3, embedded};
use freeswing_trace::{Plane, Problem, TraceOptions, trace};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("trace");
    group.sample_size(20);
    let planar = embedded::load("paper-planar").unwrap();
    let p6 = Problem {
        failed: planar.joint_number(2).unwrap(),
        alpha: 0.0,
        task: planar.task_rows(),
        plane: None,
    };
    group.bench_function("figure_6_all_curves", |b| {
        b.iter(|| {
            black_box(
                trace(&planar, &p6, &TraceOptions::default())
                    .unwrap()
                    .curves
                    .len(),
            )
        })
    });
    let spatial = embedded::load("paper-spatial").unwrap();
    let p9 = Problem {
        failed: spatial.joint_number(1).unwrap(),
        alpha: 0.0,
        task: spatial.task_rows(),
        plane: Some(Plane {
            normal: Vec3::z(),
            offset: 1.0,
        }),
    };
    group.bench_function("figure_9_all_curves", |b| {
        b.iter(|| {
            black_box(
                trace(&spatial, &p9, &TraceOptions::default())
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
