//! Forward kinematics plus Jacobian of a 7-joint chain (issue target: under 200 ns).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_model::{Chain, JacobianRows, Kinematics};
use nalgebra::DMatrix;
use std::hint::black_box;

fn seven_joint() -> Chain {
    freeswing_model::testing::seven_joint_chain()
}

fn bench(c: &mut Criterion) {
    let arm = seven_joint();
    let mut kin = Kinematics::new(&arm);
    let mut jac = DMatrix::zeros(6, 7);
    let q = [0.1, -0.4, 0.3, -1.8, 0.2, 1.4, 0.6];
    c.bench_function("fk_jacobian_7dof_full", |b| {
        b.iter(|| {
            kin.update(black_box(&q)).unwrap();
            kin.jacobian_into(JacobianRows::Full, &mut jac);
            black_box(jac[(0, 0)])
        })
    });
    c.bench_function("fk_only_7dof", |b| {
        b.iter(|| {
            kin.update(black_box(&q)).unwrap();
            black_box(kin.tip().x)
        })
    });
    c.bench_function("sin_cos_7", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for x in black_box(&q) {
                let (s, c) = x.sin_cos();
                acc += s * c;
            }
            black_box(acc)
        })
    });
    c.bench_function("fk_jacobian_7dof_position", |b| {
        let mut jac3 = DMatrix::zeros(3, 7);
        b.iter(|| {
            kin.update(black_box(&q)).unwrap();
            kin.jacobian_into(JacobianRows::Position, &mut jac3);
            black_box(jac3[(0, 0)])
        })
    });
    c.bench_function("jacobian_derivatives_7dof_all_k", |b| {
        kin.update(&q).unwrap();
        let mut d = DMatrix::zeros(6, 7);
        b.iter(|| {
            for k in arm.joint_indices() {
                kin.jacobian_derivative_into(k, JacobianRows::Full, &mut d)
                    .unwrap();
                black_box(d[(0, 0)]);
            }
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
