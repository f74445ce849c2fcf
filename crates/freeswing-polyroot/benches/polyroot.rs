//! Real roots of a degree-6 polynomial (the paper's eq. 15 has degree 6); the planar method,
//! homotopy and interval-search benchmarks on arms are in `freeswing-rests`.
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_polyroot::{Poly, real_roots};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let p = Poly::from_roots(&[-0.9, -0.3, 0.1, 0.5, 0.8, 1.7]).unwrap();
    c.bench_function("real_roots_degree6", |b| {
        b.iter(|| black_box(real_roots(black_box(&p), -1.0..=1.0).unwrap().len()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
