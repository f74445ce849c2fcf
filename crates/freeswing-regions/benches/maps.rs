//! Solution-count maps of the paper's arm (targets: 160 x 160 under 30 ms, 1000 x 1000 under 2 s;
//! with limits and stops at most 1.3 times the map without).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use freeswing_model::{Failure, embedded};
use freeswing_regions::{Grid, solution_map};
use freeswing_rests::PlanarFailure;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let arm = embedded::load("paper-planar").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let planar = PlanarFailure::new(&failure).unwrap();
    let g160 = Grid::around_reach(160, arm.reach().unwrap()).unwrap();
    c.bench_function("map_160_joint2", |b| {
        b.iter(|| {
            black_box(
                solution_map(&planar, g160, &|_, _| {})
                    .unwrap()
                    .stable
                    .len(),
            )
        })
    });
    let limited = embedded::load("paper-planar-limited").unwrap();
    let limited_failure = Failure::from_number(&limited, 2).unwrap();
    let limited_planar = PlanarFailure::new(&limited_failure).unwrap();
    c.bench_function("map_160_joint2_with_limits", |b| {
        b.iter(|| {
            black_box(
                solution_map(&limited_planar, g160, &|_, _| {})
                    .unwrap()
                    .stable
                    .len(),
            )
        })
    });
    let mut group = c.benchmark_group("large");
    group.sample_size(10);
    let g1000 = Grid::around_reach(1000, arm.reach().unwrap()).unwrap();
    group.bench_function("map_1000_joint2", |b| {
        b.iter(|| {
            black_box(
                solution_map(&planar, g1000, &|_, _| {})
                    .unwrap()
                    .stable
                    .len(),
            )
        })
    });
    let spatial = embedded::load("paper-spatial").unwrap();
    let failure9 = Failure::from_number(&spatial, 1).unwrap();
    let z1 = Some(freeswing_trace::Plane::new(freeswing_model::Vec3::z(), 1.0).unwrap());
    group.bench_function("figure_9_trace_and_regions", |b| {
        b.iter(|| {
            let t =
                freeswing_trace::trace(&failure9, z1, &freeswing_trace::TraceOptions::default())
                    .unwrap();
            let r = freeswing_regions::classify(
                &failure9,
                &t,
                &freeswing_regions::RegionOptions::default(),
            )
            .unwrap();
            black_box(r.regions.len())
        })
    });
    // A redundant real arm: UR10, elbow failed, slice z = 0.3, its regions bounded by the
    // stability and neutral curves too (as the CLI does for redundant arms).
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/ur10/ur10_robot.urdf"
    );
    let opts = freeswing_model::LoadOptions {
        tip: Some("tool0".into()),
        ..Default::default()
    };
    let ur10 = freeswing_model::load(path, &opts).unwrap().chain;
    let elbow = Failure::from_number(&ur10, 3).unwrap();
    let z03 = Some(freeswing_trace::Plane::new(freeswing_model::Vec3::z(), 0.3).unwrap());
    let mut kinds = freeswing_trace::CurveKind::COUNT_BOUNDARIES.to_vec();
    kinds.push(freeswing_trace::CurveKind::Stability);
    let region_opts = freeswing_regions::RegionOptions {
        kinds,
        ..Default::default()
    };
    group.bench_function("ur10_joint_3_trace_and_regions", |b| {
        b.iter(|| {
            let t = freeswing_trace::trace(&elbow, z03, &freeswing_trace::TraceOptions::default())
                .unwrap();
            let r = freeswing_regions::classify(&elbow, &t, &region_opts).unwrap();
            black_box(r.regions.len())
        })
    });
    group.finish();
}

criterion_group!(benches, bench, point_solves);
criterion_main!(benches);

/// Point solves of `paper-spatial` (joint 2) through the method policy: by homotopy (complete and
/// certified), by the numeric solver, and at a point beyond the reach (issue 17: a point with no
/// solution under 0.5 ms by any method).
fn point_solves(c: &mut Criterion) {
    use freeswing_rests::SolveOptions;
    use freeswing_rests::{MethodChoice, PointSolver};
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let homotopy = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
    let numeric = PointSolver::new(&failure, MethodChoice::Numeric, SolveOptions::default());
    c.bench_function("point_solver_homotopy_paper_spatial", |b| {
        b.iter(|| black_box(homotopy.solve(black_box(&[1.2, 0.4, 0.9])).unwrap().count()))
    });
    c.bench_function("point_solver_numeric_paper_spatial", |b| {
        b.iter(|| black_box(numeric.solve(black_box(&[1.2, 0.4, 0.9])).unwrap().count()))
    });
    c.bench_function("point_solver_numeric_no_solution_within_reach", |b| {
        b.iter(|| {
            black_box(
                numeric
                    .solve(black_box(&[-2.0, -2.0, 1.5]))
                    .unwrap()
                    .count(),
            )
        })
    });
    c.bench_function("point_solver_beyond_reach_any_method", |b| {
        b.iter(|| {
            black_box(homotopy.solve(black_box(&[3.0, 3.0, 0.3])).unwrap().count())
                + black_box(numeric.solve(black_box(&[3.0, 3.0, 0.3])).unwrap().count())
        })
    });
}
