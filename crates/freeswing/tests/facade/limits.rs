//! Joint limits and hard stops on a real arm and on bad input: the Panda with joint 4 failed
//! (configurations within its limits only, a point reached only with the joint on a stop), a
//! locked failed joint, a locked actuated joint, limits that leave a point unreachable, and a
//! prismatic joint that gravity pushes into its lower stop.

use freeswing::model::{
    ChainSpec, JointKind, JointSpec, Limits, LinkInertia, ModelError, Pose, embedded,
};
use freeswing::{
    Chain, Failure, GravityWorkspace, JointIndex, LimitPolicy, LoadOptions, MethodChoice,
    PointSolver, RestKind, SolveOptions, Stability, Vec3,
};
use std::path::Path;

fn panda() -> Chain {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/urdf/franka_panda/panda.urdf");
    let opts = LoadOptions {
        tip: Some("panda_hand_tcp".into()),
        ..Default::default()
    };
    freeswing::load(path.to_str().unwrap(), &opts)
        .unwrap()
        .chain
}

fn numeric<'c>(failure: &Failure<'c>, starts: usize) -> PointSolver<'c> {
    let opts = SolveOptions {
        starts,
        ..SolveOptions::default()
    };
    PointSolver::new(failure, MethodChoice::Numeric, opts)
}

/// A small deterministic generator of numbers in [0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn panda_joint_4_rests_lie_within_its_limits() {
    let arm = panda();
    let failure = Failure::from_number(&arm, 4).unwrap();
    let s = numeric(&failure, 200).solve(&[0.5, 0.0, 0.4]).unwrap();
    assert!(s.count() > 0);
    assert!(s.redundant);
    let mut ws = GravityWorkspace::new(&arm);
    for r in &s.rests {
        assert!(arm.within_limits(&r.q), "{:?} outside the limits", r.q);
        assert!(r.within_limits);
        ws.update(&r.q).unwrap();
        let tau = ws.tau(failure.joint()).unwrap();
        assert!((tau - r.torque).abs() < 1e-9, "{tau} vs {}", r.torque);
        match failure.stop_value(r.rest) {
            Some(stop) => {
                assert_eq!(r.q[3], stop);
                assert!(failure.torque_holds(r.rest, tau), "{r:?}");
                assert_eq!(r.stability, Stability::Stable);
            }
            None => {
                assert!(tau.abs() < 1e-9, "{tau}");
                let l = arm.joints()[3].limits().unwrap();
                assert!(l.lower < r.q[3] && r.q[3] < l.upper);
            }
        }
    }
    // Ignoring limits, the solver finds configurations outside them.
    let ignored = failure.with_limit_policy(LimitPolicy::Ignore).unwrap();
    let free = numeric(&ignored, 200).solve(&[0.5, 0.0, 0.4]).unwrap();
    assert!(free.rests.iter().all(|r| r.rest == RestKind::Free));
    assert!(free.rests.iter().any(|r| !r.within_limits));
}

#[test]
fn panda_joint_4_has_points_reached_only_on_a_stop() {
    // Configurations with joint 4 on a stop that gravity pushes it into give the points; at
    // some of them no start converges to a free rest within the limits (samples of a redundant
    // arm: none found, not none proven).
    let arm = panda();
    let failure = Failure::from_number(&arm, 4).unwrap();
    let solver = numeric(&failure, 100);
    let stops = *failure.stops().unwrap();
    let mut ws = GravityWorkspace::new(&arm);
    let mut rng = Lcg(12345);
    let mut found = None;
    for trial in 0..200 {
        let mut q: Vec<f64> = arm
            .joints()
            .iter()
            .map(|j| {
                let l = j.limits().unwrap();
                l.lower + (l.upper - l.lower) * rng.next()
            })
            .collect();
        let rest = if trial % 2 == 0 {
            RestKind::LowerStop
        } else {
            RestKind::UpperStop
        };
        q[3] = failure.stop_value(rest).unwrap();
        ws.update(&q).unwrap();
        if !failure.torque_holds(rest, ws.tau(failure.joint()).unwrap()) {
            continue;
        }
        let t = *ws.kinematics().tip();
        let s = solver.solve(&[t.x, t.y, t.z]).unwrap();
        if !s.rests.is_empty() && s.rests.iter().all(|r| r.rest.is_stop()) {
            found = Some((t, s));
            break;
        }
    }
    let (t, s) = found.expect("no point reached only on a stop");
    assert!(s.on_stop_count() == s.count());
    for r in &s.rests {
        assert!(
            r.q[3] == stops.lower || r.q[3] == stops.upper,
            "{t} {:?}",
            r.q
        );
    }
}

#[test]
fn a_locked_failed_joint_is_an_error_and_a_locked_actuated_joint_is_held() {
    let arm = embedded::load("paper-planar").unwrap();
    let locked = arm
        .clone()
        .with_limits(
            JointIndex::new(1),
            Some(Limits {
                lower: 0.4,
                upper: 0.4,
            }),
        )
        .unwrap();
    let err = Failure::from_number(&locked, 2).unwrap_err();
    assert!(matches!(err, ModelError::LockedJoint { .. }), "{err}");
    assert!(err.to_string().contains("locked"), "{err}");
    // Ignoring limits, the paper's model.
    assert!(Failure::with_policy(&locked, JointIndex::new(1), LimitPolicy::Ignore).is_ok());
    // Joint 2 locked while joint 3 fails: every rest holds joint 2 at its value.
    let f3 = Failure::from_number(&locked, 3).unwrap();
    let s = freeswing::solve_at(
        &f3,
        &[1.5, -1.2],
        MethodChoice::Automatic,
        &SolveOptions::default(),
    )
    .unwrap();
    let n = numeric(&f3, 200).solve(&[1.5, -1.2]).unwrap();
    for r in s.rests.iter().chain(&n.rests) {
        assert!((r.q[1] - 0.4).abs() < 1e-12, "{:?}", r.q);
    }
    assert_eq!(s.count(), n.count());
}

#[test]
fn limits_that_exclude_a_point_leave_no_rest_there() {
    // Every joint within [0, 0.1] rad: the arm barely bends, so points off the stretched arm are
    // out of reach: no rest at all, the documented answer (not an error).
    let arm = embedded::load("paper-planar").unwrap();
    let narrow = (0..3).fold(arm, |a, j| {
        a.with_limits(
            JointIndex::new(j),
            Some(Limits {
                lower: 0.0,
                upper: 0.1,
            }),
        )
        .unwrap()
    });
    for k in 1..=3 {
        let f = Failure::from_number(&narrow, k).unwrap();
        for p in [[0.0, 1.0], [-2.0, 0.5], [0.5, -2.0]] {
            let s = freeswing::solve_at(&f, &p, MethodChoice::Automatic, &SolveOptions::default())
                .unwrap();
            assert_eq!(s.count(), 0, "joint {k} at {p:?}");
            let n = numeric(&f, 50).solve(&p).unwrap();
            assert_eq!(n.count(), 0, "joint {k} at {p:?}");
        }
    }
}

#[test]
fn a_vertical_slider_rests_on_its_lower_stop() {
    // Joint 1 slides along y (against gravity) within [0, 0.5] m; links 2 and 3 are revolute.
    // Raising the slider lifts everything: tau_1 = M g > 0 everywhere, so there is no free rest
    // and gravity pushes the slider into its lower stop.
    let link = |mass: f64| LinkInertia::point(mass, Vec3::new(0.5, 0.0, 0.0));
    let rev = |x: f64| JointSpec {
        name: None,
        kind: JointKind::Revolute,
        origin: Pose::translation(x, 0.0, 0.0),
        axis: Vec3::z(),
        link_offset: Pose::identity(),
        link: link(1.0),
        spring: None,
        limits: None,
    };
    let slider = JointSpec {
        name: Some("slider".into()),
        kind: JointKind::Prismatic,
        origin: Pose::identity(),
        axis: Vec3::y(),
        link_offset: Pose::identity(),
        link: LinkInertia::point(2.0, Vec3::zeros()),
        spring: None,
        limits: Some(Limits {
            lower: 0.0,
            upper: 0.5,
        }),
    };
    let chain = Chain::new(ChainSpec {
        name: "slider".into(),
        joints: vec![slider, rev(0.0), rev(1.0)],
        gravity: Vec3::new(0.0, -9.81, 0.0),
        tip: Vec3::new(1.0, 0.0, 0.0),
    })
    .unwrap();
    assert!(chain.is_planar());
    let f = Failure::from_number(&chain, 1).unwrap();
    let s = numeric(&f, 200).solve(&[1.2, 0.7]).unwrap();
    // Links 2-3 reach (1.2, 0.7) from (0, 0) in two ways.
    assert_eq!(s.count(), 2, "{s:?}");
    for r in &s.rests {
        assert_eq!(r.rest, RestKind::LowerStop);
        assert_eq!(r.q[0], 0.0);
        assert!((r.torque - 4.0 * 9.81).abs() < 1e-9, "{}", r.torque);
    }
    // Beyond the slider's travel plus the links' reach, nothing.
    assert_eq!(numeric(&f, 50).solve(&[0.0, 2.6]).unwrap().count(), 0);
}
