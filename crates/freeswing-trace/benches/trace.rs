//! Whole traces of the paper's figures (targets: Figure 6 under 0.5 s, Figure 9 under 5 s) and
//! of real arms in a slice (target: a 7-joint URDF arm under 2 s, every boundary found).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_model::{Chain, Failure, LoadOptions, Vec3, embedded};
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
    let mut real = c.benchmark_group("trace_real_arms");
    real.sample_size(10);
    for (name, file, tip, joint, plane) in [
        ("ur10_joint_3_z03", "ur10/ur10_robot.urdf", "tool0", 3, 0.3),
        (
            "panda_joint_4_z05",
            "franka_panda/panda.urdf",
            "panda_hand_tcp",
            4,
            0.5,
        ),
        (
            "iiwa_joint_4_z05",
            "kuka_iiwa/model.urdf",
            "lbr_iiwa_link_7",
            4,
            0.5,
        ),
    ] {
        let arm = urdf(file, tip);
        let failure = Failure::from_number(&arm, joint).unwrap();
        let slice = Some(Plane::new(Vec3::z(), plane).unwrap());
        real.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    trace(&failure, slice, &TraceOptions::default())
                        .unwrap()
                        .curves
                        .len(),
                )
            })
        });
    }
    real.finish();
}

fn urdf(file: &str, tip: &str) -> Chain {
    let path = format!("{}/../../fixtures/urdf/{file}", env!("CARGO_MANIFEST_DIR"));
    let opts = LoadOptions {
        tip: Some(tip.into()),
        ..LoadOptions::default()
    };
    freeswing_model::load(&path, &opts).unwrap().chain
}

criterion_group!(benches, bench);
criterion_main!(benches);
