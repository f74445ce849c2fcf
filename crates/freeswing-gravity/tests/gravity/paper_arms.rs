//! The paper's arms at fixed configurations against hand-derived values, and degenerate cases
//! with defined answers and no NaN.

use freeswing_gravity::{FailureWorkspace, GravityWorkspace, NeutralReason, Stability};
use freeswing_model::{Chain, ChainSpec, JointIndex, Vec3, embedded};
use std::f64::consts::{FRAC_PI_2, PI};

const G: f64 = 9.81;

fn at<'c>(chain: &'c Chain, q: &[f64]) -> GravityWorkspace<'c> {
    let mut ws = GravityWorkspace::new(chain);
    ws.update(q).unwrap();
    ws
}

fn j(n: usize) -> JointIndex {
    JointIndex::from_number(n, 8).unwrap()
}

fn close(a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() < 1e-12, "{a:?} vs {b:?}");
    }
}

#[test]
fn planar_arm_stretched_out_and_hanging() {
    let arm = embedded::load("paper-planar").unwrap();
    close(at(&arm, &[0.0, 0.0, 0.0]).g(), &[G * 4.5, G * 2.0, G * 0.5]);
    close(at(&arm, &[FRAC_PI_2, 0.0, 0.0]).g(), &[0.0, 0.0, 0.0]);
    close(at(&arm, &[-FRAC_PI_2, 0.0, 0.0]).g(), &[0.0, 0.0, 0.0]);
    // Link 1 along +x, links 2 and 3 straight up from (1, 0).
    close(at(&arm, &[0.0, FRAC_PI_2, 0.0]).g(), &[G * 2.5, 0.0, 0.0]);
}

#[test]
fn planar_g1_is_gravity_times_the_x_first_moment_of_the_whole_arm() {
    let arm = embedded::load("paper-planar").unwrap();
    for q in [[0.3, -1.2, 2.0], [2.9, 0.4, -0.8], [-1.0, -1.0, -1.0]] {
        let ws = at(&arm, &q);
        let moment_x: f64 = ws.kinematics().coms().iter().map(|c| c.x).sum();
        assert!((ws.g()[0] - G * moment_x).abs() < 1e-12);
        // And joint 2 holds the first moment of links 2-3 about its own axis.
        let o2 = ws.kinematics().joint_origin(j(2)).unwrap().x;
        let m2: f64 = ws.kinematics().coms()[1..].iter().map(|c| c.x - o2).sum();
        assert!((ws.g()[1] - G * m2).abs() < 1e-12);
    }
}

#[test]
fn planar_stability_below_and_above_the_failed_joint() {
    let arm = embedded::load("paper-planar").unwrap();
    let hanging = at(&arm, &[0.0, -FRAC_PI_2, 0.0]);
    assert!(hanging.tau(j(2)).unwrap().abs() < 1e-12);
    let s = hanging.stability(j(2)).unwrap();
    assert_eq!(s.stability, Stability::Stable);
    // eq. 24: (s* x z).(z x g_up) with s* = (0, -2, 0), z = (0, 0, 1), g_up = (0, 9.81, 0).
    assert!((s.margin - 2.0 * G).abs() < 1e-12);
    let upright = at(&arm, &[0.0, FRAC_PI_2, 0.0]);
    let s = upright.stability(j(2)).unwrap();
    assert_eq!(s.stability, Stability::Unstable);
    assert!((s.margin + 2.0 * G).abs() < 1e-12);
    // The whole arm hanging from joint 1.
    let s = at(&arm, &[-FRAC_PI_2, 0.0, 0.0]).stability(j(1)).unwrap();
    assert_eq!(s.stability, Stability::Stable);
    assert!((s.margin - 4.5 * G).abs() < 1e-12);
}

#[test]
fn spring_arm_torque_is_eq_47() {
    let arm = embedded::load("paper-planar-spring").unwrap();
    let q = [0.4, -0.9, 0.2];
    let plain_arm = embedded::load("paper-planar").unwrap();
    let plain = at(&plain_arm, &q);
    let ws = at(&arm, &q);
    assert!((ws.tau(j(2)).unwrap() - (plain.g()[1] + G * q[1])).abs() < 1e-12);
    assert!((ws.tau(j(1)).unwrap() - plain.g()[0]).abs() < 1e-12);
    let grad = ws.tau_gradient(j(2)).unwrap();
    let plain_grad = plain.tau_gradient(j(2)).unwrap();
    assert!((grad[1] - plain_grad[1] - G).abs() < 1e-12);
    assert!((grad[0] - plain_grad[0]).abs() < 1e-12);
}

#[test]
fn spatial_arm_joint_two_axis_along_gravity_when_q1_is_zero_or_pi() {
    let arm = embedded::load("paper-spatial").unwrap();
    for q1 in [0.0, PI] {
        for rest in [[0.3, -1.1, 0.7], [2.0, 0.5, -2.5]] {
            let ws = at(&arm, &[q1, rest[0], rest[1], rest[2]]);
            assert!(ws.g()[1].abs() < 1e-12, "g_2 = {}", ws.g()[1]);
            let s = ws.stability(j(2)).unwrap();
            assert_eq!(s.stability, Stability::Neutral);
            assert_eq!(s.neutral_reason, Some(NeutralReason::AxisAlongGravity));
        }
    }
    // Away from q1 = 0, pi joint 2 carries a torque.
    assert!(at(&arm, &[0.7, 0.3, -1.1, 0.7]).g()[1].abs() > 0.1);
}

#[test]
fn spatial_arm_stretched_out() {
    // q = 0: the arm lies along +x; gravity along -y; joint 1 axis is z.
    let arm = embedded::load("paper-spatial").unwrap();
    let ws = at(&arm, &[0.0; 4]);
    // Joint 1: first moment of all links about the origin, x = 0.5 + 1.5 + 2.5 + 3.5 = 8.
    assert!((ws.g()[0] - G * 8.0).abs() < 1e-12);
    // Joint 2's axis is z_1 = -y, along gravity: no torque.
    assert!(ws.g()[1].abs() < 1e-12);
}

fn planar_with_gravity(gravity: Vec3) -> Chain {
    embedded::load("paper-planar")
        .unwrap()
        .with_gravity(gravity)
        .unwrap()
}

#[test]
fn axis_parallel_to_gravity_gives_zero_torque_and_neutral() {
    let arm = planar_with_gravity(Vec3::new(0.0, 0.0, -G));
    let ws = at(&arm, &[0.3, 1.2, -0.4]);
    close(ws.g(), &[0.0, 0.0, 0.0]);
    assert!(ws.g_gradient().iter().all(|x| *x == 0.0));
    for k in 1..=3 {
        let s = ws.stability(j(k)).unwrap();
        assert_eq!(s.stability, Stability::Neutral);
        assert_eq!(s.neutral_reason, Some(NeutralReason::AxisAlongGravity));
        assert!(
            ws.g_hessian(j(k))
                .unwrap()
                .iter()
                .all(|x| x.is_finite() && *x == 0.0)
        );
    }
}

#[test]
fn zero_gravity_is_defined_everywhere() {
    let arm = planar_with_gravity(Vec3::zeros());
    let ws = at(&arm, &[0.3, 1.2, -0.4]);
    close(ws.g(), &[0.0, 0.0, 0.0]);
    let s = ws.stability(j(2)).unwrap();
    assert_eq!(s.stability, Stability::Neutral);
    assert!(s.margin == 0.0);
    let aleph = specifier(&arm, 2, ws.q());
    // grad tau = 0, so J_A has a zero row and loses rank everywhere.
    assert_eq!(aleph.0, 0.0);
    assert!(aleph.1);
}

#[test]
fn massless_outboard_links() {
    let base = embedded::load("paper-planar").unwrap();
    let mut joints: Vec<_> = base
        .joints()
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
        .collect();
    joints[2].link.mass = 0.0;
    let arm = Chain::new(ChainSpec {
        name: "massless-tip".into(),
        joints,
        gravity: *base.gravity(),
        tip: Vec3::zeros(),
    })
    .unwrap();
    let ws = at(&arm, &[0.2, -0.3, 1.0]);
    assert_eq!(ws.g()[2], 0.0);
    let s = ws.stability(j(3)).unwrap();
    assert_eq!(s.stability, Stability::Neutral);
    assert_eq!(s.neutral_reason, Some(NeutralReason::CentreOfMassOnAxis));
    assert!(ws.g_hessian(j(3)).unwrap().iter().all(|x| *x == 0.0));
}

#[test]
fn singular_jacobian_gives_finite_specifier_and_gradient() {
    let arm = embedded::load("paper-planar").unwrap();
    // Stretched out: J (2 x 3) has rank 1.
    let ws = at(&arm, &[0.0, 0.0, 0.0]);
    for k in 1..=3 {
        let (aleph, finite) = specifier(&arm, k, ws.q());
        assert!(aleph.abs() < 1e-12, "{aleph}");
        assert!(finite);
        // The adjugate of a rank-2 3x3 matrix is non-zero, so the gradient is informative.
    }
    // The spatial arm folded onto itself.
    let spatial = embedded::load("paper-spatial").unwrap();
    let (aleph, finite) = specifier(&spatial, 1, &[0.0, PI, 0.0, PI]);
    assert!(aleph.is_finite() && finite);
}

/// The boundary specifier of joint `k` failed at `q`, and whether its gradient is finite.
fn specifier(chain: &Chain, k: usize, q: &[f64]) -> (f64, bool) {
    let failure = freeswing_model::Failure::from_number(chain, k).unwrap();
    let mut b = FailureWorkspace::new(&failure);
    b.update(q).unwrap();
    let aleph = b.boundary_specifier().unwrap();
    (aleph, b.specifier_gradient().iter().all(|x| x.is_finite()))
}

/// The paper's planar arm with every link's mass and length scaled.
fn scaled_paper_arm(mass: f64, length: f64) -> Chain {
    use freeswing_model::{DhConvention, DhLink, DhParams};
    let row = DhLink::revolute(
        DhParams {
            a: length,
            ..Default::default()
        },
        mass,
        Vec3::new(-0.5 * length, 0.0, 0.0),
    );
    Chain::from_dh(
        "scaled",
        DhConvention::Standard,
        vec![row.clone(), row.clone(), row],
        Vec3::new(0.0, -G, 0.0),
        Vec3::zeros(),
    )
    .unwrap()
}

/// A workspace built for one arm computes that arm, whatever other arm of the same size is in
/// use beside it (a workspace built for the unit-mass arm once returned its torques for a 5 kg
/// arm: g = (40.4, 17.0, 4.05) where 5 times that is right). Each workspace borrows its chain, so
/// there is no way to hand it another arm's data.
#[test]
fn each_workspace_computes_the_chain_it_borrows() {
    let unit = embedded::load("paper-planar").unwrap();
    let heavy = scaled_paper_arm(5.0, 1.0);
    let long = scaled_paper_arm(1.0, 2.0);
    let q = [0.3, -0.9, 0.4];
    // Kinematics: the tip of each arm, by hand (absolute angles 0.3, -0.6, -0.2).
    let mut kin_unit = freeswing_model::Kinematics::new(&unit);
    let mut kin_long = freeswing_model::Kinematics::new(&long);
    kin_unit.update(&q).unwrap();
    kin_long.update(&q).unwrap();
    let hand = |l: f64| {
        let psi = [0.3f64, -0.6, -0.2];
        Vec3::new(
            l * psi.iter().map(|p| p.cos()).sum::<f64>(),
            l * psi.iter().map(|p| p.sin()).sum::<f64>(),
            0.0,
        )
    };
    assert!((kin_unit.tip() - hand(1.0)).norm() < 1e-12);
    assert!((kin_long.tip() - hand(2.0)).norm() < 1e-12);
    // Gravity: both workspaces alive, each with its own masses: the heavy arm's torques are five
    // times the unit arm's, and match g_1 = 9.81 sum m_l x_l (the first moment about joint 1).
    let ws_unit = at(&unit, &q);
    let ws_heavy = at(&heavy, &q);
    for i in 0..3 {
        assert!((ws_heavy.g()[i] - 5.0 * ws_unit.g()[i]).abs() < 1e-12 * ws_heavy.g()[i].abs());
    }
    let com_x: f64 = ws_heavy.kinematics().coms().iter().map(|c| 5.0 * c.x).sum();
    assert!((ws_heavy.g()[0] - G * com_x).abs() < 1e-12);
    // The local-frame recursion and the failure workspace agree with the heavy arm's own torques.
    let mut rec = freeswing_gravity::GravityTorques::new(&heavy);
    let g = rec.torques(&q).unwrap().to_vec();
    close(&g, ws_heavy.g());
    let failure = freeswing_model::Failure::from_number(&heavy, 2).unwrap();
    let mut fw = FailureWorkspace::new(&failure);
    fw.update(&q).unwrap();
    assert_eq!(fw.tau(), ws_heavy.g()[1]);
    assert!(std::ptr::eq(fw.failure().chain(), &heavy));
    // A configuration of another arm's size is refused, not misread.
    let mut ws = GravityWorkspace::new(&heavy);
    assert!(ws.update(&[0.0; 4]).is_err());
}
