//! Loading the Panda URDF and building its chain (issue target: under 2 ms).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_model::{UrdfOptions, parse_urdf};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/franka_panda/panda.urdf"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let opts = UrdfOptions {
        tip: Some("panda_hand_tcp".into()),
        ..Default::default()
    };
    c.bench_function("urdf_panda_parse_and_build", |b| {
        b.iter(|| {
            black_box(
                parse_urdf(black_box(&text), "panda", &opts)
                    .unwrap()
                    .chain
                    .dof(),
            )
        })
    });
    c.bench_function("urdf_panda_read_parse_and_build", |b| {
        b.iter(|| {
            black_box(
                freeswing_model::load_urdf_file(std::path::Path::new(path), &opts)
                    .unwrap()
                    .chain
                    .dof(),
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
