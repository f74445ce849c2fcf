//! Gravity torques and their derivatives on random arms (revolute and prismatic joints, springs):
//! against finite differences of the potential energy, against the paper's case-by-case
//! formulas (eqs. 29-34), and the boundary specifier's gradient against its differences.

use freeswing_gravity::{FailureWorkspace, GravityError, GravityWorkspace, SpecifierKind};
use freeswing_model::testing::{
    arb_chain_and_configuration, arb_chain_with, arb_configuration, arb_kind, arb_planar_chain,
};
use freeswing_model::{Chain, Failure, JointIndex, JointKind, Vec3};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

const H: f64 = 1e-6;

fn shifted(q: &[f64], i: usize, h: f64) -> Vec<f64> {
    let mut q = q.to_vec();
    q[i] += h;
    q
}

fn at<'c>(chain: &'c Chain, q: &[f64]) -> GravityWorkspace<'c> {
    let mut ws = GravityWorkspace::new(chain);
    ws.update(q).unwrap();
    ws
}

fn assert_close(a: f64, b: f64, scale: f64, what: &str) -> Result<(), TestCaseError> {
    prop_assert!(
        (a - b).abs() <= 1e-6 * (1.0 + scale),
        "{what}: {a} vs {b} (scale {scale})"
    );
    Ok(())
}

/// The paper's eq. 29-34, case by case, as a second method for the gradient.
fn paper_gradient(ws: &GravityWorkspace) -> DMatrix<f64> {
    let n = ws.dof();
    let kin = ws.kinematics();
    let up = -ws.gravity();
    let w = |i: usize| *kin.axis(JointIndex::new(i)).unwrap();
    let s = |i: usize| ws.first_moment(JointIndex::new(i)).unwrap();
    let m = |i: usize| ws.composite_mass(JointIndex::new(i)).unwrap();
    let kinds = ws.kinds();
    // eq. 31 / 33: d w_i / d q_j
    let dw = |i: usize, j: usize| -> Vec3 {
        if kinds[j] == JointKind::Revolute && j < i {
            w(j).cross(&w(i))
        } else {
            Vec3::zeros()
        }
    };
    // eq. 32 / 34: d s*_i / d q_j
    let ds = |i: usize, j: usize| -> Vec3 {
        match (kinds[j], j < i) {
            (JointKind::Revolute, true) => w(j).cross(&s(i)),
            (JointKind::Revolute, false) => w(j).cross(&s(j)),
            (JointKind::Prismatic, true) => Vec3::zeros(),
            (JointKind::Prismatic, false) => w(j) * m(j),
        }
    };
    DMatrix::from_fn(n, n, |i, j| match kinds[i] {
        JointKind::Revolute => (dw(i, j).cross(&s(i)) + w(i).cross(&ds(i, j))).dot(&up), // eq. 29
        JointKind::Prismatic => m(i) * dw(i, j).dot(&up),                                // eq. 30
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn g_is_the_gradient_of_the_potential_energy((chain, q) in arb_chain_and_configuration()) {
        let ws = at(&chain, &q);
        let scale = ws.g().iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..chain.dof() {
            let up = at(&chain, &shifted(&q, i, H)).potential_energy();
            let down = at(&chain, &shifted(&q, i, -H)).potential_energy();
            assert_close(ws.g()[i], (up - down) / (2.0 * H), scale, "g")?;
        }
    }

    #[test]
    fn local_frame_recursion_matches_the_base_frame_torques((chain, q) in arb_chain_and_configuration()) {
        let ws = at(&chain, &q);
        let mut eval = freeswing_gravity::GravityTorques::new(&chain);
        let g = eval.torques(&q).unwrap();
        let scale = ws.g().iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for (a, b) in g.iter().zip(ws.g()) {
            prop_assert!((a - b).abs() <= 1e-12 * (1.0 + scale), "{a} vs {b}");
        }
    }

    #[test]
    fn gradient_is_symmetric_matches_the_paper_and_differences((chain, q) in arb_chain_and_configuration()) {
        let ws = at(&chain, &q);
        let grad = ws.g_gradient();
        let scale = grad.abs().max();
        // Symmetric (it is the Hessian of U) and equal to the paper's non-symmetric-looking form.
        let paper = paper_gradient(&ws);
        prop_assert!((&paper - paper.transpose()).abs().max() <= 1e-10 * (1.0 + scale), "paper form not symmetric");
        prop_assert!((&grad - &paper).abs().max() <= 1e-10 * (1.0 + scale), "\n{grad}\n{paper}");
        for j in 0..chain.dof() {
            let up = at(&chain, &shifted(&q, j, H));
            let down = at(&chain, &shifted(&q, j, -H));
            for i in 0..chain.dof() {
                assert_close(grad[(i, j)], (up.g()[i] - down.g()[i]) / (2.0 * H), scale, "dg")?;
            }
        }
    }

    #[test]
    fn hessians_match_differences_of_the_gradient((chain, q) in arb_chain_and_configuration()) {
        let ws = at(&chain, &q);
        let all = ws.g_hessians();
        let n = chain.dof();
        let mut grads_up = Vec::new();
        let mut grads_down = Vec::new();
        for j in 0..n {
            grads_up.push(at(&chain, &shifted(&q, j, H)).g_gradient());
            grads_down.push(at(&chain, &shifted(&q, j, -H)).g_gradient());
        }
        for k in chain.joint_indices() {
            let hk = ws.g_hessian(k).unwrap();
            prop_assert_eq!(&hk, &all[k.get()]);
            let scale = hk.abs().max();
            for i in 0..n {
                for j in 0..n {
                    let fd = (grads_up[j][(k.get(), i)] - grads_down[j][(k.get(), i)]) / (2.0 * H);
                    assert_close(hk[(i, j)], fd, scale, "d2g")?;
                    // Third derivatives of U are symmetric in all three indices.
                    prop_assert!((hk[(i, j)] - all[i][(k.get(), j)]).abs() <= 1e-12 * (1.0 + scale));
                }
            }
        }
    }

    #[test]
    fn torque_with_springs_and_its_gradient((chain, q) in arb_chain_and_configuration()) {
        let ws = at(&chain, &q);
        for k in chain.joint_indices() {
            let tau = ws.tau(k).unwrap();
            let expected = ws.g()[k.get()] + chain.joints()[k.get()].spring().map_or(0.0, |s| s.torque(q[k.get()]));
            prop_assert!((tau - expected).abs() <= 1e-12 * (1.0 + tau.abs()));
            let grad = ws.tau_gradient(k).unwrap();
            let scale = grad.abs().max();
            for j in 0..chain.dof() {
                let up = at(&chain, &shifted(&q, j, H)).tau(k).unwrap();
                let down = at(&chain, &shifted(&q, j, -H)).tau(k).unwrap();
                assert_close(grad[j], (up - down) / (2.0 * H), scale, "dtau")?;
            }
            // The stability margin is d tau_k / d q_k.
            let report = ws.stability(k).unwrap();
            prop_assert!((report.margin - grad[k.get()]).abs() <= 1e-9 * (1.0 + scale) || report.neutral_reason.is_some());
        }
    }

    #[test]
    fn square_specifier_gradient_matches_differences(
        (chain, q) in prop_oneof![arb_planar_chain(3..=3), arb_chain_with(4..=4, arb_kind())]
            .prop_filter("a square augmented Jacobian", |c| c.dof() == c.task_rows().count() + 1)
            .prop_flat_map(|c| { let q = arb_configuration(&c); (Just(c), q) })
    ) {
        for k in chain.joint_indices() {
            let failure = Failure::new(&chain, k).unwrap();
            let mut b = FailureWorkspace::new(&failure);
            b.update(&q).unwrap();
            let value = b.boundary_specifier().unwrap();
            prop_assert_eq!(b.specifier_kind(), SpecifierKind::Determinant);
            let ja = b.augmented_jacobian().clone();
            prop_assert!((value - ja.determinant()).abs() <= 1e-9 * (1.0 + value.abs()));
            let grad = b.specifier_gradient().clone();
            let scale = grad.abs().max().max(value.abs());
            for j in 0..chain.dof() {
                let mut bu = FailureWorkspace::new(&failure);
                bu.update(&shifted(&q, j, H)).unwrap();
                let up = bu.boundary_specifier().unwrap();
                bu.update(&shifted(&q, j, -H)).unwrap();
                let down = bu.boundary_specifier().unwrap();
                assert_close(grad[j], (up - down) / (2.0 * H), scale, "daleph")?;
            }
        }
    }

    #[test]
    fn wide_specifier_is_the_smallest_singular_value_with_its_gradient(
        (chain, q) in arb_chain_with(5..=7, arb_kind()).prop_flat_map(|c| { let q = arb_configuration(&c); (Just(c), q) })
    ) {
        let failure = Failure::new(&chain, JointIndex::new(1)).unwrap();
        prop_assume!(chain.dof() > failure.task().count() + 1);
        let mut b = FailureWorkspace::new(&failure);
        b.update(&q).unwrap();
        let sigma = b.boundary_specifier().unwrap();
        prop_assert_eq!(b.specifier_kind(), SpecifierKind::SmallestSingularValue);
        let ja = b.augmented_jacobian().clone();
        let sv = ja.clone().singular_values();
        let mut sorted: Vec<f64> = sv.iter().copied().collect();
        sorted.sort_by(f64::total_cmp);
        prop_assert!((sigma - sorted[0]).abs() <= 1e-10 * (1.0 + sorted[3]));
        // Away from zero and from a repeated smallest value, the gradient is the derivative.
        if !(sorted[0] > 1e-3 * sorted[3] && sorted[1] - sorted[0] > 1e-3 * sorted[3]) {
            return Ok(());
        }
        let grad = b.specifier_gradient().clone();
        let scale = grad.abs().max().max(sigma);
        for j in 0..chain.dof() {
            let mut bu = FailureWorkspace::new(&failure);
            bu.update(&shifted(&q, j, H)).unwrap();
            let up = bu.boundary_specifier().unwrap();
            bu.update(&shifted(&q, j, -H)).unwrap();
            let down = bu.boundary_specifier().unwrap();
            prop_assert!((grad[j] - (up - down) / (2.0 * H)).abs() <= 1e-5 * (1.0 + scale), "j={} {} vs {}", j, grad[j], (up - down) / (2.0 * H));
        }
    }
}

#[test]
fn too_few_joints_is_an_error_not_a_number() {
    // The paper's spatial arm cut after two joints: a position task needs at least four.
    let arm = freeswing_model::embedded::load("paper-spatial").unwrap();
    let short = Chain::new(freeswing_model::ChainSpec {
        name: "two joints".into(),
        joints: arm.joints()[..2]
            .iter()
            .map(|jt| freeswing_model::JointSpec {
                name: None,
                kind: jt.kind(),
                origin: *jt.origin(),
                axis: jt.axis().into_inner(),
                link_offset: *jt.link_offset(),
                link: jt.link().clone(),
                spring: None,
                limits: None,
            })
            .collect(),
        gravity: *arm.gravity(),
        tip: Vec3::new(1.0, 0.0, 0.0),
    })
    .unwrap();
    let failure = Failure::new(&short, JointIndex::new(0)).unwrap();
    let mut b = FailureWorkspace::new(&failure);
    b.update(&[0.1, 0.2]).unwrap();
    assert!(matches!(
        b.boundary_specifier(),
        Err(GravityError::TooFewJoints {
            dof: 2,
            task_dim: 3
        })
    ));
    let arm = freeswing_model::embedded::load("paper-planar").unwrap();
    let ws = at(&arm, &[0.1, 0.2, 0.3]);
    assert!(ws.tau(JointIndex::new(3)).is_err());
    assert!(ws.g_hessian(JointIndex::new(7)).is_err());
    let mut v = DVector::zeros(0);
    assert!(ws.tau_gradient_into(JointIndex::new(3), &mut v).is_err());
}

proptest! {
    /// Locking joint `k` at `q_k` ([`Chain::locked`]) changes no other joint's gravity torque
    /// (springs included) at the same configuration: the locked link's mass rides on its
    /// parent, or on the base.
    #[test]
    fn a_locked_joint_leaves_every_other_gravity_torque_unchanged(
        (chain, q) in arb_chain_and_configuration(),
        pick in 0usize..8,
    ) {
        prop_assume!(chain.dof() >= 2);
        let k = pick % chain.dof();
        let Ok(reduced) = chain.locked(JointIndex::new(k), q[k]) else {
            return Ok(());
        };
        let rest: Vec<f64> = q.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, v)| *v).collect();
        let (full, less) = (at(&chain, &q), at(&reduced, &rest));
        let scale = 1.0 + full.g().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, j) in (0..chain.dof()).filter(|i| *i != k).enumerate() {
            prop_assert!((full.g()[j] - less.g()[i]).abs() < 1e-9 * scale, "joint {} of {}: {} vs {}", j + 1, chain.dof(), full.g()[j], less.g()[i]);
        }
    }
}
