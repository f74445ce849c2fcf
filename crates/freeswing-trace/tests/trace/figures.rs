//! The traces of the paper's figures: Figures 7, 8 and 9 traced, a redundant URDF arm (the Panda)
//! in a plane through its base. (Figures 5 and 6 against the polynomial method's maps are in the
//! regions crate's tests, where the maps are.)

use freeswing_gravity::FailureWorkspace;
use freeswing_model::{Chain, Failure, UrdfOptions, Vec3, embedded, load_urdf_file};
use freeswing_trace::{CurveKind, CurveStatus, Plane, Trace, TraceOptions, trace};

fn traced(arm: &Chain, k: usize, plane: Option<Plane>, opts: &TraceOptions) -> Trace {
    trace(&Failure::from_number(arm, k).unwrap(), plane, opts).unwrap()
}

fn stable_tips(t: &Trace) -> Vec<[f64; 2]> {
    t.curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| p.stable)
        .map(|p| [p.tip[0], p.tip[1]])
        .collect()
}

#[test]
fn figure_7_offset_centres_of_mass_traced() {
    let arm = embedded::load("paper-planar-offset").unwrap();
    let t = traced(&arm, 1, None, &TraceOptions::default());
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
    let t = traced(&arm, 2, None, &TraceOptions::default());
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
    let plane = Plane::new(Vec3::z(), 1.0).unwrap();
    let t = traced(&arm, 1, Some(plane), &TraceOptions::default());
    let folds = t
        .curves
        .iter()
        .filter(|c| c.kind == CurveKind::Fold)
        .count();
    assert!(folds >= 6, "{folds} fold curves");
    for c in &t.curves {
        // The self-motion circles over (0, +-1, 1) with joint 3 at pi are fold "curves" that
        // are one point of the slice; along them the system's Jacobian has rank 1 (of 3), so
        // whether the corrector follows them all the way round is a matter of rounding. Every
        // curve that moves in the slice closes; the others must be such points.
        let spread = c
            .points
            .iter()
            .map(|p| (p.tip[0] - c.points[0].tip[0]).hypot(p.tip[1] - c.points[0].tip[1]))
            .fold(0.0, f64::max);
        if spread < 1e-6 {
            let at = c.points[0].tip;
            assert!(
                at[0].abs() < 1e-6 && (at[1].abs() - 1.0).abs() < 1e-6,
                "a curve that does not move in the slice, at {at:?}"
            );
        } else {
            assert_eq!(c.status, CurveStatus::Closed);
        }
        for p in &c.points {
            assert!((p.tip[2] - 1.0).abs() < 1e-9);
            // docs/conventions.md: the slice has solutions only for |x| < 1.47 and |y| < 3.83.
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
    let plane = Plane::new(Vec3::y(), 0.0).unwrap();
    let opts = TraceOptions {
        starts: 24,
        kinds: vec![CurveKind::Fold],
        max_steps: 4000,
        ..Default::default()
    };
    let failure = Failure::from_number(&arm, 2).unwrap();
    let t = trace(&failure, Some(plane), &opts).unwrap();
    assert!(
        !t.curves.is_empty(),
        "no curve found from {} converged starts",
        t.starts_converged
    );
    let mut ws = FailureWorkspace::new(&failure);
    let scale = arm.total_mass() * 9.81 * arm.reach().unwrap();
    for c in &t.curves {
        for p in c.points.iter().step_by(10) {
            ws.update(&p.q).unwrap();
            assert!(ws.tau().abs() < 1e-9 * scale);
            assert!(p.tip[1].abs() < 1e-9);
            // A fold of the joints the tracer moves (all but negligible ones, none here: the
            // Panda's joint 7 keeps the tip on its axis and changes tau_2 by 0.13 % of its
            // scale, but it has limits); over every joint within the negligible share.
            let free = free_columns(&failure);
            let sigma = restricted_sigma_min(&ws, &free);
            assert!(
                sigma < 1e-8 * scale,
                "sigma_min {sigma} over joints {free:?}"
            );
            let whole = ws.boundary_specifier().unwrap();
            assert!(
                whole < freeswing_model::NEGLIGIBLE_SHARE * scale,
                "sigma_min {whole}"
            );
            assert!(
                arm.joints()
                    .iter()
                    .zip(&p.q)
                    .all(|(j, q)| j.limits().is_none_or(|l| l.contains(*q)))
            );
        }
    }
}

/// The joints the tracer moves for `failure`: neither inert nor negligible.
fn free_columns(failure: &Failure<'_>) -> Vec<usize> {
    let chain = failure.chain();
    chain
        .joint_indices()
        .filter(|&j| !chain.is_inert(j) && !failure.is_negligible(j))
        .map(|j| j.get())
        .collect()
}

/// The smallest singular value of `[J; grad tau_K]` (position rows) over the columns `free`.
fn restricted_sigma_min(ws: &FailureWorkspace<'_>, free: &[usize]) -> f64 {
    use freeswing_model::JacobianRows;
    use freeswing_model::nalgebra::{DMatrix, DVector};
    let j = ws.gravity().kinematics().jacobian(JacobianRows::Position);
    let mut grad = DVector::zeros(j.ncols());
    ws.tau_gradient_into(&mut grad);
    let m = DMatrix::from_fn(4, free.len(), |r, c| {
        if r < 3 {
            j[(r, free[c])]
        } else {
            grad[free[c]]
        }
    });
    m.singular_values().min()
}
