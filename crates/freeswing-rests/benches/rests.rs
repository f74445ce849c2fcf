//! One point of the planar zero-torque inverse kinematics (issue target: under 2 us), and
//! homotopy and the interval search at a point of the paper's spatial arm.
#![allow(missing_docs, clippy::unwrap_used, clippy::panic)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_model::{Failure, embedded};
use freeswing_rests::PlanarFailure;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let arm = embedded::load("paper-planar").unwrap();
    let planar = PlanarFailure::new(&Failure::from_number(&arm, 2).unwrap()).unwrap();
    let joint1 = PlanarFailure::new(&Failure::from_number(&arm, 1).unwrap()).unwrap();
    c.bench_function("planar_count_one_point_joint2", |b| {
        b.iter(|| black_box(planar.count(black_box([0.41, -1.01])).unwrap()))
    });
    c.bench_function("planar_count_one_point_joint1", |b| {
        b.iter(|| black_box(joint1.count(black_box([0.8, -1.3])).unwrap()))
    });
    c.bench_function("planar_count_unreachable_point", |b| {
        b.iter(|| black_box(planar.count(black_box([2.9, 1.5])).unwrap()))
    });
    c.bench_function("planar_solve_one_point_joint2", |b| {
        b.iter(|| black_box(planar.solve(black_box([0.41, -1.01])).unwrap()))
    });
}

criterion_group!(benches, bench, homotopy);
criterion_main!(benches);

/// Homotopy continuation and the interval search on the paper's spatial arm, joint 2 failed
/// (issue 17 targets: a complete certified count under 1 ms; a point with no solution under
/// 0.5 ms).
fn homotopy(c: &mut Criterion) {
    use freeswing_polyroot::homotopy::{GenericSolutions, TrackOptions, solve_at};
    use freeswing_rests::ZeroTorqueSystem;
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let sys = ZeroTorqueSystem::free(&failure).unwrap();
    let opts = TrackOptions::default();
    let generic = GenericSolutions::new(&sys, 1, &opts).unwrap();
    let six = sys.parameters(&[1.2, 0.4, 0.9], 0.0);
    let none = sys.parameters(&[-2.0, -2.0, 1.5], 0.0);
    c.bench_function("homotopy_paper_spatial_certified_count", |b| {
        b.iter(|| {
            let s = solve_at(&sys, &generic, black_box(&six), &opts).unwrap();
            black_box((s.complete, s.real().count()))
        })
    });
    c.bench_function("homotopy_paper_spatial_no_solution", |b| {
        b.iter(|| {
            let s = solve_at(&sys, &generic, black_box(&none), &opts).unwrap();
            black_box((s.complete, s.real().count()))
        })
    });
    // The interval search at the same points: no generic solve, its domain's parts in parallel.
    use freeswing_polyroot::interval_search::{SearchOptions, SearchOutcome, search_real};
    let search = SearchOptions::default();
    for (name, a, rests) in [
        ("interval_search_paper_spatial_certified_count", &six, 6),
        ("interval_search_paper_spatial_no_solution", &none, 0),
    ] {
        c.bench_function(name, |b| {
            b.iter(|| {
                let s = search_real(&sys, black_box(a), &search).unwrap();
                match s.outcome {
                    SearchOutcome::Complete(r) => assert_eq!(r.len(), rests),
                    SearchOutcome::Undecided(why) => panic!("undecided: {why:?}"),
                }
                black_box(s.boxes)
            })
        });
    }
    let mut group = c.benchmark_group("homotopy_generic");
    group.sample_size(10);
    group.bench_function("paper_spatial_generic_solve", |b| {
        b.iter(|| black_box(GenericSolutions::new(&sys, 1, &opts).unwrap().count()))
    });
    group.finish();
}
