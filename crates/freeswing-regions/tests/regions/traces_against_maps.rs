//! Figures 5 and 6: the traces of the paper's planar arm against the polynomial method's maps
//! (Figures 2 and 3), both ways.

use freeswing_model::{Failure, embedded};
use freeswing_regions::{Grid, solution_map};
use freeswing_rests::PlanarFailure;
use freeswing_trace::{CurveKind, Trace, TraceOptions, trace};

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
    let failure = Failure::from_number(&arm, k).unwrap();
    let t = trace(&failure, None, &TraceOptions::default()).unwrap();
    assert!(
        t.curves.iter().all(|c| c.closed()),
        "{:?}",
        t.curves.iter().map(|c| c.status).collect::<Vec<_>>()
    );
    // The paper's planar arm has no stability changes.
    assert!(t.curves.iter().all(|c| c.kind == CurveKind::Fold));
    let planar = PlanarFailure::new(&failure).unwrap();
    let tips = stable_tips(&t);
    assert!(tips.len() > 200);
    // Near the cusps the region of four is a sliver, so look at several radii.
    for p in tips.iter().step_by(3) {
        let on_border = [1e-6, 1e-5, 1e-4, 1e-3].iter().any(|eps| {
            let mut seen = Vec::new();
            for i in 0..8 {
                let a = i as f64 * std::f64::consts::FRAC_PI_4;
                let c = planar
                    .count([p[0] + eps * a.cos(), p[1] + eps * a.sin()])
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
    let map = solution_map(&planar, grid, &|_, _| {}).unwrap();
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
