//! A joint locked at a value (docs/failure-modes.md, `locked=A`: held as on a stop that never
//! lets go, `RestKind::Locked`) through the one point solver, against an independent second
//! method on random spatial four-joint arms: Newton's method from many random starts on the tip
//! rows of the arm of one joint fewer that `Chain::locked` writes out (its own kinematics, not
//! the polynomial system's); and against the closed form of the paper's planar arm locked at its
//! elbow (a two-link arm: two configurations inside its annulus, none outside).

use freeswing_gravity::Stability;
use freeswing_model::RestKind;
use freeswing_model::testing::{arb_chain_with, arb_configuration, arb_kind};
use freeswing_model::{
    Chain, Failure, FailureMode, JacobianRows, JointKind, Kinematics, ModelError, embedded,
};
use freeswing_polyroot::rng::SplitMix64;
use freeswing_rests::{Method, MethodChoice, PointSolver, RestsError, SolveOptions};
use proptest::prelude::*;

use crate::point_solver::same_pose;

/// `q` less its entry `k`.
fn without(q: &[f64], k: usize) -> Vec<f64> {
    q.iter()
        .enumerate()
        .filter(|(i, _)| *i != k)
        .map(|(_, v)| *v)
        .collect()
}

/// The tip of `chain` at `q`.
fn tip(chain: &Chain, q: &[f64]) -> [f64; 3] {
    let mut kin = Kinematics::new(chain);
    kin.update(q).unwrap();
    let t = kin.tip();
    [t.x, t.y, t.z]
}

/// Newton's method on `tip(q) = p` for the three-joint `arm` from `starts` random starts
/// (revolute joints over a turn, prismatic ones over +-2 length scales): the converged
/// configurations (residual below 1e-10 of the scale).
fn newton_configurations(arm: &Chain, p: &[f64; 3], starts: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    let scale = arm.length_scale();
    let mut kin = Kinematics::new(arm);
    let mut found = Vec::new();
    for _ in 0..starts {
        let mut q: Vec<f64> = arm
            .joints()
            .iter()
            .map(|j| match j.kind() {
                JointKind::Revolute => std::f64::consts::PI * (2.0 * rng.unit() - 1.0),
                JointKind::Prismatic => 2.0 * scale * (2.0 * rng.unit() - 1.0),
            })
            .collect();
        for _ in 0..60 {
            kin.update(&q).unwrap();
            let t = kin.tip();
            let r = nalgebra::Vector3::new(p[0] - t.x, p[1] - t.y, p[2] - t.z);
            if r.norm() < 1e-12 * scale {
                break;
            }
            let j = kin.jacobian(JacobianRows::Position);
            let j3 = nalgebra::Matrix3::from_fn(|a, b| j[(a, b)]);
            let Some(step) = j3.lu().solve(&r) else {
                break;
            };
            let len = step.norm();
            let s = if len > 0.5 { 0.5 / len } else { 1.0 };
            for (v, d) in q.iter_mut().zip(step.iter()) {
                *v += s * d;
            }
        }
        kin.update(&q).unwrap();
        let t = kin.tip();
        let res = ((p[0] - t.x).powi(2) + (p[1] - t.y).powi(2) + (p[2] - t.z).powi(2)).sqrt();
        if res < 1e-10 * scale {
            found.push(q);
        }
    }
    found
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10, ..ProptestConfig::default() })]

    #[test]
    fn locked_configurations_are_those_of_the_arm_of_one_joint_fewer(
        (chain, q0, k) in arb_chain_with(4..=4, arb_kind())
            .prop_flat_map(|c| { let q = arb_configuration(&c); (Just(c), q, 0usize..4) })
    ) {
        let value = q0[k];
        let failure = Failure::with_policy(&chain, chain.joint_number(k + 1).unwrap(),
            freeswing_model::LimitPolicy::Ignore).unwrap()
            .with_mode(FailureMode::LockedAt(value)).unwrap();
        let solver = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
        prop_assume!(solver.method() == Method::Homotopy);
        let reduced = chain.locked(chain.joint_number(k + 1).unwrap(), value).unwrap();
        let p = tip(&chain, &q0);
        let s = solver.solve(&p).unwrap();
        let scale = chain.length_scale();
        prop_assert!(s.rests.iter().all(|r| r.rest == RestKind::Locked && r.stability == Stability::Stable));
        let configurations: Vec<&Vec<f64>> = s.rests.iter().map(|r| &r.q).collect();
        for q in &configurations {
            prop_assert_eq!(q[k], value);
            // Every configuration puts the reduced arm's tip (its own kinematics) on the point.
            let t = tip(&reduced, &without(q, k));
            let err = (0..3).map(|i| (t[i] - p[i]).abs()).fold(0.0, f64::max);
            prop_assert!(err < 1e-7 * scale, "tip {t:?} against {p:?}");
        }
        prop_assume!(s.complete);
        prop_assert!(
            configurations.iter().any(|q| same_pose(&chain, q, &q0, 1e-6)),
            "the configuration the point came from, {q0:?}, is not among {configurations:?}"
        );
        // Newton on the reduced arm finds nothing the complete set lacks (an isolated
        // configuration of it; a singular one Newton only creeps towards is left out).
        for q in newton_configurations(&reduced, &p, 300, 7) {
            let mut full = q.clone();
            full.insert(k, value);
            prop_assert!(
                configurations.iter().any(|c| same_pose(&chain, c, &full, 1e-5)),
                "Newton's {full:?} is not among the point solver's {configurations:?}"
            );
        }
    }
}

#[test]
fn the_planar_arm_locked_at_its_elbow_is_a_two_link_arm() {
    let arm = embedded::load("paper-planar").unwrap();
    let mut rng = SplitMix64::new(3);
    for a in [0.0, 0.7, -2.0] {
        let failure = Failure::from_number(&arm, 3)
            .unwrap()
            .with_mode(FailureMode::LockedAt(a))
            .unwrap();
        let solver = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
        assert_eq!(solver.method(), Method::Homotopy);
        // Links 1 and L = 2 |cos(a / 2)|: the annulus between |1 - L| and 1 + L.
        let l = 2.0 * (a / 2.0_f64).cos().abs();
        let (inner, outer) = ((1.0 - l).abs(), 1.0 + l);
        for _ in 0..40 {
            let r = 3.2 * rng.unit();
            let t = std::f64::consts::TAU * rng.unit();
            if (r - inner).abs() < 1e-3 || (r - outer).abs() < 1e-3 {
                continue;
            }
            let s = solver.solve(&[r * t.cos(), r * t.sin()]).unwrap();
            assert!(s.complete);
            let want = if r > inner && r < outer { 2 } else { 0 };
            assert_eq!(s.count(), want, "a = {a}, r = {r}");
            assert_eq!(s.stable_count(), want);
        }
    }
}

#[test]
fn sweeps_are_refused_and_a_redundant_locked_arm_gives_a_family() {
    let arm = embedded::load("paper-spatial").unwrap();
    let free = Failure::from_number(&arm, 2).unwrap();
    let any = free.with_mode(FailureMode::Locked { values: 9 }).unwrap();
    let solver = PointSolver::new(&any, MethodChoice::Automatic, SolveOptions::default());
    assert!(matches!(
        solver.solve(&[1.0, 0.5, 1.0]),
        Err(RestsError::Model(ModelError::ModeNotAvailable { .. }))
    ));
    // A seven-joint arm locked leaves six joints for three rows: its configurations at a point
    // form a family, which the numeric solver samples.
    let seven = freeswing_model::testing::seven_joint_chain();
    let q0 = vec![0.3, 0.5, -0.2, 0.2, 0.4, -0.3, 0.1];
    let f = Failure::from_number(&seven, 4)
        .unwrap()
        .with_mode(FailureMode::LockedAt(q0[3]))
        .unwrap();
    let solver = PointSolver::new(&f, MethodChoice::Automatic, SolveOptions::default());
    assert_eq!(solver.method(), Method::Numeric);
    let s = solver.solve(&tip(&seven, &q0)).unwrap();
    assert!(s.is_family() && !s.rests.is_empty());
    assert!(
        s.rests
            .iter()
            .all(|r| r.rest == RestKind::Locked && r.q[3] == q0[3])
    );
}
