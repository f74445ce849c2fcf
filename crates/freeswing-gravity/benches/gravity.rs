//! Gravity torques and derivatives on a 7-joint arm, and the boundary specifier on the paper's
//! 4-joint spatial arm (targets in docs/performance.md).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_gravity::{FailureWorkspace, GravityWorkspace};
use freeswing_model::{Chain, Failure, JointIndex, embedded};
use nalgebra::DMatrix;
use std::hint::black_box;

fn seven_joint() -> Chain {
    freeswing_model::testing::seven_joint_chain()
}

fn bench(c: &mut Criterion) {
    let arm = seven_joint();
    let q = [0.1, -0.4, 0.3, -1.8, 0.2, 1.4, 0.6];
    let mut ws = GravityWorkspace::new(&arm);
    ws.update(&q).unwrap();
    c.bench_function("g_all_7dof_with_fk", |b| {
        b.iter(|| {
            ws.update(black_box(&q)).unwrap();
            black_box(ws.g()[3])
        })
    });
    let mut eval = freeswing_gravity::GravityTorques::new(&arm);
    c.bench_function("g_all_7dof_recursion", |b| {
        b.iter(|| black_box(eval.torques(black_box(&q)).unwrap()[3]))
    });
    let mut grad = DMatrix::zeros(7, 7);
    c.bench_function("g_gradient_7dof_given_update", |b| {
        b.iter(|| {
            ws.g_gradient_into(&mut grad);
            black_box(grad[(2, 3)])
        })
    });
    c.bench_function("g_and_gradient_7dof_with_fk", |b| {
        b.iter(|| {
            ws.update(black_box(&q)).unwrap();
            ws.g_gradient_into(&mut grad);
            black_box(grad[(2, 3)])
        })
    });
    let mut hess = DMatrix::zeros(7, 7);
    c.bench_function("g_hessian_one_k_7dof_given_update", |b| {
        b.iter(|| {
            ws.g_hessian_into(JointIndex::new(black_box(2)), &mut hess)
                .unwrap();
            black_box(hess[(2, 3)])
        })
    });

    let spatial = embedded::load("paper-spatial").unwrap();
    let qs = [0.3, -0.7, 1.1, 0.4];
    let failure4 = Failure::new(&spatial, JointIndex::new(0)).unwrap();
    let mut bw = FailureWorkspace::new(&failure4);
    c.bench_function("aleph_and_gradient_spatial4_with_fk", |b| {
        b.iter(|| {
            bw.update(black_box(&qs)).unwrap();
            black_box(bw.boundary_specifier().unwrap())
        })
    });
    let failure7 = Failure::new(&arm, JointIndex::new(1)).unwrap();
    let mut bw7 = FailureWorkspace::new(&failure7);
    c.bench_function("aleph_sigma_min_and_gradient_7dof_with_fk", |b| {
        b.iter(|| {
            bw7.update(black_box(&q)).unwrap();
            black_box(bw7.boundary_specifier().unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
