//! The traces of the paper's figures: Figures 5 and 6 against the polynomial method's maps,
//! Figures 7, 8 and 9 traced, a redundant URDF arm (the Panda) in a plane through its base.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use freeswing_gravity::{BoundaryWorkspace, GravityWorkspace};
use freeswing_model::{Chain, JacobianRows, UrdfOptions, Vec3, embedded, load_urdf_file};
use freeswing_polyroot::PlanarArm;
use freeswing_regions::{Grid, solution_map};
use freeswing_trace::{CurveKind, CurveStatus, Plane, Problem, Trace, TraceOptions, trace};

fn problem(arm: &Chain, k: usize, plane: Option<Plane>) -> Problem {
    Problem {
        failed: arm.joint_number(k).unwrap(),
        alpha: 0.0,
        task: arm.task_rows(),
        plane,
    }
}

fn stable_tips(t: &Trace) -> Vec<[f64; 2]> {
    t.curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| p.stable)
        .map(|p| [p.tip[0], p.tip[1]])
        .collect()
}

/// Figures 5 and 6: every stable traced point lies on a border between different stable counts
/// of the polynomial map, and every border cell of the 160 x 160 map lies within two cells of a
/// stable traced point.
fn check_against_map(k: usize) {
    let arm = embedded::load("paper-planar").unwrap();
    let t = trace(&arm, &problem(&arm, k, None), &TraceOptions::default()).unwrap();
    assert!(
        t.curves.iter().all(|c| c.closed()),
        "{:?}",
        t.curves.iter().map(|c| c.status).collect::<Vec<_>>()
    );
    // The paper's planar arm has no stability changes.
    assert!(t.curves.iter().all(|c| c.kind == CurveKind::Fold));
    let planar = PlanarArm::from_chain(&arm).unwrap();
    let kk = arm.joint_number(k).unwrap();
    let tips = stable_tips(&t);
    assert!(tips.len() > 200);
    // Near the cusps the region of four is a sliver, so look at several radii.
    for p in tips.iter().step_by(3) {
        let on_border = [1e-6, 1e-5, 1e-4, 1e-3].iter().any(|eps| {
            let mut seen = Vec::new();
            for i in 0..8 {
                let a = i as f64 * std::f64::consts::FRAC_PI_4;
                let c = planar
                    .count(kk, [p[0] + eps * a.cos(), p[1] + eps * a.sin()])
                    .unwrap()
                    .stable;
                if !seen.contains(&c) {
                    seen.push(c);
                }
            }
            seen.len() >= 2
        });
        assert!(
            on_border,
            "joint {k}: traced point {p:?} is not on a border"
        );
    }
    let grid = Grid::around_reach(160, arm.reach().unwrap()).unwrap();
    let map = solution_map(&planar, kk, grid, &|_| {}).unwrap();
    let n = grid.n();
    let mut border = 0;
    for j in 0..n {
        for i in 0..n {
            let c = map.stable[j][i];
            let differs = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(di, dj)| {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    ii >= 0
                        && jj >= 0
                        && (ii as usize) < n
                        && (jj as usize) < n
                        && map.stable[jj as usize][ii as usize] != c
                });
            if differs {
                border += 1;
                let (x, y) = (grid.x(i), grid.y(j));
                let d = tips
                    .iter()
                    .map(|p| (p[0] - x).hypot(p[1] - y))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d <= 2.0 * grid.dx(),
                    "joint {k}: border cell ({x}, {y}) is {d} from the trace"
                );
            }
        }
    }
    assert!(border > 100);
}

#[test]
fn figure_5_joint_1_agrees_with_figure_2() {
    check_against_map(1);
}

#[test]
fn figure_6_joint_2_agrees_with_figure_3() {
    check_against_map(2);
}

#[test]
fn figure_7_offset_centres_of_mass_traced() {
    let arm = embedded::load("paper-planar-offset").unwrap();
    let t = trace(&arm, &problem(&arm, 1, None), &TraceOptions::default()).unwrap();
    assert!(
        t.curves
            .iter()
            .filter(|c| c.kind == CurveKind::Fold)
            .count()
            >= 2
    );
    assert!(t.curves.iter().all(|c| c.closed()));
    assert!(stable_tips(&t).len() > 100);
}

#[test]
fn figure_8_spring_on_joint_2_has_a_central_void() {
    let arm = embedded::load("paper-planar-spring").unwrap();
    let t = trace(&arm, &problem(&arm, 2, None), &TraceOptions::default()).unwrap();
    assert!(t.curves.iter().all(|c| c.closed()));
    // Two fold curves carry stable configurations: the outer boundary and the tear-drop void
    // around the base; the void's stable curve winds around a point near the base.
    let stable_curves: Vec<_> = t
        .curves
        .iter()
        .filter(|c| c.kind == CurveKind::Fold && c.points.iter().any(|p| p.stable))
        .collect();
    assert!(stable_curves.len() >= 2, "{}", stable_curves.len());
    let winds = |c: &freeswing_trace::Curve, x0: f64, y0: f64| -> f64 {
        let mut w = 0.0;
        let pts: Vec<_> = c
            .points
            .iter()
            .map(|p| (p.tip[0] - x0, p.tip[1] - y0))
            .collect();
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            let mut d = b.1.atan2(b.0) - a.1.atan2(a.0);
            if d > std::f64::consts::PI {
                d -= 2.0 * std::f64::consts::PI;
            }
            if d < -std::f64::consts::PI {
                d += 2.0 * std::f64::consts::PI;
            }
            w += d;
        }
        w / (2.0 * std::f64::consts::PI)
    };
    assert!(
        stable_curves
            .iter()
            .any(|c| winds(c, 0.0, -0.2).abs() > 0.5),
        "no stable curve encloses the base region"
    );
}

#[test]
fn figure_9_spatial_arm_in_the_plane_z_1() {
    let arm = embedded::load("paper-spatial").unwrap();
    let plane = Plane {
        normal: Vec3::z(),
        offset: 1.0,
    };
    let t = trace(
        &arm,
        &problem(&arm, 1, Some(plane)),
        &TraceOptions::default(),
    )
    .unwrap();
    let folds = t
        .curves
        .iter()
        .filter(|c| c.kind == CurveKind::Fold)
        .count();
    assert!(folds >= 6, "{folds} fold curves");
    for c in &t.curves {
        assert_eq!(c.status, CurveStatus::Closed);
        for p in &c.points {
            assert!((p.tip[2] - 1.0).abs() < 1e-9);
            // design.md: the slice has solutions only for |x| < 1.47 and |y| < 3.83.
            assert!(
                p.tip[0].abs() < 1.47 + 1e-6 && p.tip[1].abs() < 3.83 + 1e-6,
                "{:?}",
                p.tip
            );
        }
    }
}

#[test]
fn panda_traced_in_a_plane_through_its_base() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/franka_panda/panda.urdf"
    );
    let arm = load_urdf_file(
        std::path::Path::new(path),
        &UrdfOptions {
            tip: Some("panda_hand_tcp".into()),
            ..Default::default()
        },
    )
    .unwrap()
    .chain;
    let plane = Plane {
        normal: Vec3::y(),
        offset: 0.0,
    };
    let opts = TraceOptions {
        starts: 24,
        kinds: vec![CurveKind::Fold],
        max_steps: 4000,
        ..Default::default()
    };
    let pr = problem(&arm, 2, Some(plane));
    let t = trace(&arm, &pr, &opts).unwrap();
    assert!(
        !t.curves.is_empty(),
        "no curve found from {} converged starts",
        t.starts_converged
    );
    let mut ws = GravityWorkspace::new(&arm);
    let mut b = BoundaryWorkspace::new(7, JacobianRows::Position);
    let scale = arm.total_mass() * 9.81 * arm.reach().unwrap();
    for c in &t.curves {
        for p in c.points.iter().step_by(10) {
            ws.update(&arm, &p.q).unwrap();
            assert!(ws.tau(pr.failed).unwrap().abs() < 1e-9 * scale);
            assert!(p.tip[1].abs() < 1e-9);
            let sigma = b.evaluate(&ws, pr.failed).unwrap();
            assert!(sigma < 1e-8 * scale, "sigma_min {sigma}");
            assert!(
                arm.joints()
                    .iter()
                    .zip(&p.q)
                    .all(|(j, q)| j.limits().is_none_or(|l| l.contains(*q)))
            );
        }
    }
}
