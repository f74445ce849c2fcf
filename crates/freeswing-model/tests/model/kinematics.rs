//! Kinematics on random chains: the Jacobian against differences of forward kinematics, its
//! derivatives against differences of the Jacobian, standard and modified D-H tables of the same
//! arm, and the paper's arms at hand-computed configurations.

use freeswing_model::testing::{arb_chain_and_configuration, arb_dh, arb_kind, arb_vec3};
use freeswing_model::{
    Chain, DhConvention, DhLink, DhParams, JacobianRows, JointIndex, Kinematics, LinkInertia,
    ModelError, Pose, Vec3, embedded,
};
use nalgebra::{DMatrix, Matrix3, Point3};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

const H: f64 = 1e-6;

fn tip_and_rotation(chain: &Chain, q: &[f64]) -> (Vec3, Matrix3<f64>) {
    let mut k = Kinematics::new(chain);
    k.update(q).unwrap();
    let last = JointIndex::new(chain.dof() - 1);
    (*k.tip(), *k.link_pose(last).unwrap().rotation.matrix())
}

fn shifted(q: &[f64], i: usize, h: f64) -> Vec<f64> {
    let mut q = q.to_vec();
    q[i] += h;
    q
}

fn close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64) -> Result<(), TestCaseError> {
    let scale = 1.0 + a.abs().max().max(b.abs().max());
    let err = (a - b).abs().max();
    prop_assert!(
        err <= tol * scale,
        "difference {err:e} (scale {scale})\n{a}\n{b}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// `within_distance` (summing until past the radius, wrapping only beyond pi) answers as
    /// `configuration_distance` does, near the radius too.
    #[test]
    fn within_distance_agrees_with_configuration_distance(
        (chain, q) in arb_chain_and_configuration(),
        shift in proptest::collection::vec(-8.0..8.0f64, 1..8),
        radius in 0.0..12.0f64,
    ) {
        let other: Vec<f64> = q.iter().enumerate().map(|(i, x)| x + shift[i % shift.len()]).collect();
        let d = chain.configuration_distance(&q, &other);
        prop_assert_eq!(chain.within_distance(&q, &other, radius), d < radius);
        prop_assert_eq!(chain.within_distance(&q, &other, d * (1.0 + 1e-12) + 1e-300), true);
        prop_assert!(!chain.within_distance(&q, &other[1..], 1e9));
    }

    #[test]
    fn jacobian_matches_differences_of_forward_kinematics((chain, q) in arb_chain_and_configuration()) {
        let mut k = Kinematics::new(&chain);
        k.update(&q).unwrap();
        let j = k.jacobian(JacobianRows::Full);
        let mut fd = DMatrix::zeros(6, chain.dof());
        for i in 0..chain.dof() {
            let (p1, r1) = tip_and_rotation(&chain, &shifted(&q, i, H));
            let (p0, r0) = tip_and_rotation(&chain, &shifted(&q, i, -H));
            let dp = (p1 - p0) / (2.0 * H);
            let (_, r) = tip_and_rotation(&chain, &q);
            let w = (r1 - r0) / (2.0 * H) * r.transpose(); // [omega]x
            let omega = Vec3::new(w[(2, 1)] - w[(1, 2)], w[(0, 2)] - w[(2, 0)], w[(1, 0)] - w[(0, 1)]) / 2.0;
            fd.view_mut((0, i), (3, 1)).copy_from(&dp);
            fd.view_mut((3, i), (3, 1)).copy_from(&omega);
        }
        close(&j, &fd, 1e-7)?;
        // The planar and position rows are the leading rows of the full Jacobian.
        let jp = k.jacobian(JacobianRows::Position);
        let jxy = k.jacobian(JacobianRows::PlanarXY);
        prop_assert_eq!(jp, j.rows(0, 3).into_owned());
        prop_assert_eq!(jxy, j.rows(0, 2).into_owned());
    }

    #[test]
    fn jacobian_derivatives_match_differences_of_the_jacobian((chain, q) in arb_chain_and_configuration()) {
        let mut k = Kinematics::new(&chain);
        k.update(&q).unwrap();
        let mut kp = Kinematics::new(&chain);
        let mut km = Kinematics::new(&chain);
        for kk in chain.joint_indices() {
            let analytic = k.jacobian_derivative(kk, JacobianRows::Full).unwrap();
            kp.update(&shifted(&q, kk.get(), H)).unwrap();
            km.update(&shifted(&q, kk.get(), -H)).unwrap();
            let fd = (kp.jacobian(JacobianRows::Full) - km.jacobian(JacobianRows::Full)) / (2.0 * H);
            close(&analytic, &fd, 1e-7)?;
            // Mixed partials commute: d(J_i)/dq_k = d(J_k)/dq_i for the linear rows (both are
            // the second derivative of the tip position).
            for i in chain.joint_indices() {
                let di = k.jacobian_derivative(i, JacobianRows::Position).unwrap();
                let dk = k.jacobian_derivative(kk, JacobianRows::Position).unwrap();
                let a = di.column(kk.get()).into_owned();
                let b = dk.column(i.get()).into_owned();
                prop_assert!((a - b).norm() <= 1e-12 * (1.0 + di.norm()));
            }
        }
    }

    #[test]
    fn contracted_jacobian_derivatives_are_the_derivatives_contracted(
        (chain, q) in arb_chain_and_configuration(),
        lambda in proptest::collection::vec(-2.0f64..2.0, 6),
    ) {
        let mut k = Kinematics::new(&chain);
        k.update(&q).unwrap();
        let n = chain.dof();
        for rows in [JacobianRows::PlanarXY, JacobianRows::Position, JacobianRows::Full] {
            let mut out = DMatrix::zeros(1, 1);
            k.contracted_jacobian_derivatives_into(rows, &lambda, &mut out);
            prop_assert_eq!(out.shape(), (n, n));
            for kk in chain.joint_indices() {
                let d = k.jacobian_derivative(kk, rows).unwrap();
                for i in 0..n {
                    let expected: f64 = (0..rows.count()).map(|r| lambda[r] * d[(r, i)]).sum();
                    prop_assert!(
                        (out[(i, kk.get())] - expected).abs() <= 1e-12 * (1.0 + d.norm()),
                        "{rows:?} ({i}, {}): {} against {expected}", kk.get(), out[(i, kk.get())]
                    );
                }
            }
        }
    }

    #[test]
    fn frames_centres_of_mass_and_tip_are_consistent((chain, q) in arb_chain_and_configuration()) {
        let mut k = Kinematics::new(&chain);
        k.update(&q).unwrap();
        let poses = k.link_poses();
        for (j, joint) in chain.joint_indices().zip(chain.joints()) {
            let com = poses[j.get()] * Point3::from(joint.link().com);
            prop_assert!((com.coords - k.com(j).unwrap()).norm() < 1e-12);
            // The frame follows the user's recursion L_i = L_{i-1} origin Motion(q) offset.
            let prev = if j.get() == 0 { Pose::identity() } else { poses[j.get() - 1] };
            let axis = joint.axis().into_inner();
            let motion = match joint.kind() {
                freeswing_model::JointKind::Revolute => Pose::from_parts(
                    nalgebra::Translation3::identity(),
                    nalgebra::Rotation3::from_axis_angle(joint.axis(), q[j.get()]),
                ),
                freeswing_model::JointKind::Prismatic => { let t = axis * q[j.get()]; Pose::translation(t.x, t.y, t.z) },
            };
            let expected = prev * joint.origin() * motion * joint.link_offset();
            prop_assert!((expected.to_homogeneous() - poses[j.get()].to_homogeneous()).norm() < 1e-12);
            let world_axis = (prev * joint.origin()).rotation * axis;
            prop_assert!((world_axis - k.axis(j).unwrap()).norm() < 1e-12);
        }
        let last = poses[chain.dof() - 1];
        prop_assert!(((last * Point3::from(*chain.tip())).coords - k.tip()).norm() < 1e-12);
        if let Some(reach) = chain.reach() {
            prop_assert!(k.tip().norm() <= reach + 1e-9);
        }
    }

    #[test]
    fn standard_and_modified_tables_of_one_arm_give_the_same_tip(
        rows in proptest::collection::vec((arb_dh(), arb_kind()), 2..=8),
        tip in arb_vec3(0.5),
        seed in proptest::collection::vec(-PI..PI, 8),
    ) {
        let std_rows: Vec<DhLink> = rows
            .iter()
            .map(|(p, kind)| DhLink {
                kind: *kind,
                ..DhLink::revolute(*p, 1.0, Vec3::new(-0.5, 0.0, 0.0))
            })
            .collect();
        // Modified row i carries a_{i-1}, alpha_{i-1}; the last a_n, alpha_n move into the tip.
        let mut mod_rows = Vec::new();
        let (mut a_prev, mut alpha_prev) = (0.0, 0.0);
        for (p, kind) in &rows {
            mod_rows.push(DhLink {
                kind: *kind,
                link: LinkInertia::point(1.0, Vec3::zeros()),
                ..DhLink::revolute(DhParams { a: a_prev, alpha: alpha_prev, d: p.d, theta: p.theta }, 1.0, Vec3::zeros())
            });
            a_prev = p.a;
            alpha_prev = p.alpha;
        }
        let mod_tip = Vec3::new(a_prev, 0.0, 0.0) + nalgebra::Rotation3::from_axis_angle(&Vec3::x_axis(), alpha_prev) * tip;
        let g = Vec3::new(0.0, 0.0, -9.81);
        let s = Chain::from_dh("std", DhConvention::Standard, std_rows, g, tip).unwrap();
        let m = Chain::from_dh("mod", DhConvention::Modified, mod_rows, g, mod_tip).unwrap();
        let q = &seed[..s.dof()];
        let (ps, pm) = (s.tip_position(q).unwrap(), m.tip_position(q).unwrap());
        prop_assert!((ps - pm).norm() < 1e-12, "{ps} vs {pm}");
    }
}

#[test]
fn paper_planar_arm_tips() {
    let arm = embedded::load("paper-planar").unwrap();
    let cases = [
        ([0.0, 0.0, 0.0], [3.0, 0.0]),
        ([FRAC_PI_2, -FRAC_PI_2, 0.0], [2.0, 1.0]),
        ([FRAC_PI_2, FRAC_PI_2, FRAC_PI_2], [-1.0, 0.0]),
        ([-FRAC_PI_2, 0.0, PI], [0.0, -1.0]),
    ];
    for (q, expected) in cases {
        let p = arm.tip_position(&q).unwrap();
        assert!(
            (p - Vec3::new(expected[0], expected[1], 0.0)).norm() < 1e-12,
            "{q:?}: {p}"
        );
    }
    // Centres of mass at the link middles.
    let mut k = Kinematics::new(&arm);
    k.update(&[FRAC_PI_2, -FRAC_PI_2, 0.0]).unwrap();
    let coms: Vec<Vec3> = k.coms().to_vec();
    assert!((coms[0] - Vec3::new(0.0, 0.5, 0.0)).norm() < 1e-12);
    assert!((coms[1] - Vec3::new(0.5, 1.0, 0.0)).norm() < 1e-12);
    assert!((coms[2] - Vec3::new(1.5, 1.0, 0.0)).norm() < 1e-12);
    assert_eq!(arm.reach(), Some(3.0));
}

#[test]
fn paper_offset_arm_centres_of_mass() {
    let arm = embedded::load("paper-planar-offset").unwrap();
    let mut k = Kinematics::new(&arm);
    k.update(&[0.0, 0.0, 0.0]).unwrap();
    // (-1/2, 1/4) in each link frame.
    for (i, c) in k.coms().iter().enumerate() {
        assert!((c - Vec3::new(i as f64 + 0.5, 0.25, 0.0)).norm() < 1e-12);
    }
}

#[test]
fn paper_spring_arm_has_its_spring_on_joint_two() {
    let arm = embedded::load("paper-planar-spring").unwrap();
    let springs: Vec<_> = arm.joints().iter().map(|j| j.spring().copied()).collect();
    assert!(springs[0].is_none() && springs[2].is_none());
    let s = springs[1].unwrap();
    assert_eq!((s.stiffness, s.rest), (9.81, 0.0));
    assert!((s.stiffness - arm.gravity().norm()).abs() < 1e-15);
}

#[test]
fn paper_spatial_arm_tips() {
    let arm = embedded::load("paper-spatial").unwrap();
    let cases = [
        ([0.0, 0.0, 0.0, 0.0], [4.0, 0.0, 0.0]),
        ([FRAC_PI_2, 0.0, 0.0, 0.0], [0.0, 4.0, 0.0]),
        ([0.0, FRAC_PI_2, 0.0, 0.0], [1.0, 0.0, 3.0]),
        ([0.0, 0.0, 0.0, FRAC_PI_2], [3.0, 0.0, -1.0]), // z_3 = +y, y_3 = -z
    ];
    for (q, e) in cases {
        let p = arm.tip_position(&q).unwrap();
        assert!(
            (p - Vec3::new(e[0], e[1], e[2])).norm() < 1e-12,
            "{q:?}: {p}"
        );
    }
    assert_eq!(arm.reach(), Some(4.0));
    assert_eq!(*arm.gravity(), Vec3::new(0.0, -9.81, 0.0));
}

#[test]
fn bad_configurations_are_refused() {
    let arm = embedded::load("paper-planar").unwrap();
    let mut k = Kinematics::new(&arm);
    assert_eq!(
        k.update(&[0.0, 0.0]),
        Err(ModelError::JointCount {
            expected: 3,
            got: 2
        })
    );
    assert!(matches!(
        k.update(&[0.0, f64::NAN, 0.0]),
        Err(ModelError::NonFiniteJointValue { joint, .. }) if joint.number() == 2
    ));
    assert!(matches!(
        k.update(&[f64::INFINITY, 0.0, 0.0]),
        Err(ModelError::NonFiniteJointValue { .. })
    ));
    assert!(matches!(
        k.jacobian_derivative(JointIndex::new(3), JacobianRows::PlanarXY),
        Err(ModelError::JointOutOfRange { number: 4, dof: 3 })
    ));
    assert!(arm.joint_number(0).is_err() && arm.joint_number(4).is_err());
    assert_eq!(arm.joint_number(3).unwrap().get(), 2);
    // A workspace computes only the chain it borrows: another arm's configuration is refused.
    assert!(matches!(
        k.update(&[0.0; 4]),
        Err(ModelError::JointCount {
            expected: 3,
            got: 4
        })
    ));
    assert!(k.axis(JointIndex::new(3)).is_none() && k.link_pose(JointIndex::new(3)).is_none());
}

#[test]
fn planarity_of_the_paper_arms() {
    for (name, planar) in [
        ("paper-planar", true),
        ("paper-planar-offset", true),
        ("paper-planar-spring", true),
        ("paper-spatial", false),
    ] {
        let arm = embedded::load(name).unwrap();
        assert_eq!(arm.is_planar(), planar, "{name}");
        let rows = if planar {
            JacobianRows::PlanarXY
        } else {
            JacobianRows::Position
        };
        assert_eq!(arm.task_rows(), rows);
    }
    // Gravity out of the plane makes a planar chain non-planar as a problem.
    let tilted = embedded::load("paper-planar")
        .unwrap()
        .with_gravity(Vec3::new(0.0, -9.0, -1.0))
        .unwrap();
    assert!(!tilted.is_planar());
}

proptest! {
    /// A chain with joint `k` locked at `q_k` ([`Chain::locked`]) is the healthy arm of one
    /// joint fewer: at the other joint values every remaining link frame and the tip are where
    /// the full chain has them, and the total mass is the full chain's less the first link's
    /// when the first joint is the one locked (its link then rests on the base).
    #[test]
    fn a_locked_joint_leaves_the_arm_of_one_joint_fewer(
        (chain, q) in arb_chain_and_configuration(),
        pick in 0usize..8,
    ) {
        prop_assume!(chain.dof() >= 2);
        let k = pick % chain.dof();
        let reduced = match chain.locked(JointIndex::new(k), q[k]) {
            Ok(r) => r,
            // A lock that leaves no mass on any joint is refused, never mis-built.
            Err(ModelError::ZeroTotalMass) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(e.to_string())),
        };
        prop_assert_eq!(reduced.dof(), chain.dof() - 1);
        let rest: Vec<f64> = q.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, v)| *v).collect();
        let (mut full, mut less) = (Kinematics::new(&chain), Kinematics::new(&reduced));
        full.update(&q).unwrap();
        less.update(&rest).unwrap();
        let scale = 1.0 + chain.reach().unwrap_or(1.0);
        prop_assert!((full.tip() - less.tip()).norm() < 1e-10 * scale);
        for (i, j) in (0..chain.dof()).filter(|i| *i != k).enumerate() {
            let (a, b) = (full.link_pose(JointIndex::new(j)).unwrap(), less.link_pose(JointIndex::new(i)).unwrap());
            prop_assert!((a.translation.vector - b.translation.vector).norm() < 1e-10 * scale);
            prop_assert!((a.rotation.matrix() - b.rotation.matrix()).norm() < 1e-10);
        }
        let dropped = if k == 0 { chain.joints()[0].link().mass } else { 0.0 };
        prop_assert!((reduced.total_mass() - (chain.total_mass() - dropped)).abs() < 1e-9 * (1.0 + chain.total_mass()));
    }
}

#[test]
fn locking_is_refused_outside_the_limits_and_for_the_only_joint() {
    let arm = embedded::load("paper-planar-limited").unwrap();
    let j = JointIndex::new(1);
    let limits = *arm.joints()[1]
        .limits()
        .expect("the limited arm has limits");
    // Within the limits (and the same angle a turn away) it locks; outside, the error names
    // the joint, the value and the limits.
    assert!(arm.locked(j, 0.5 * (limits.lower + limits.upper)).is_ok());
    let outside = limits.upper + 0.1;
    let err = arm.locked(j, outside).unwrap_err();
    assert!(
        matches!(err, ModelError::LockOutsideLimits { value, .. } if value == outside),
        "{err}"
    );
    assert!(err.to_string().contains("joint 2"), "{err}");
    assert!(matches!(
        arm.locked(j, f64::NAN),
        Err(ModelError::NonFiniteJointValue { .. })
    ));
    assert!(matches!(
        arm.locked(JointIndex::new(7), 0.0),
        Err(ModelError::JointOutOfRange { .. })
    ));
    let one = arm
        .locked(JointIndex::new(0), 0.0)
        .unwrap()
        .locked(JointIndex::new(0), 0.0)
        .unwrap();
    assert!(matches!(
        one.locked(JointIndex::new(0), 0.0),
        Err(ModelError::LockLeavesNoJoint { .. })
    ));
}

/// The paper's planar arm with joint 3 locked at `A` against the two-link arm written out by
/// hand as an arm file: link 2 carries link 3 (unit length, unit mass, its centre half way)
/// turned by `A`, so its mass is 2, its centre of mass the mean of the two links' centres in
/// frame 2, and the tip `(cos A, sin A)` in that frame.
#[test]
fn the_paper_arm_locked_at_its_last_joint_is_the_two_link_arm_written_by_hand() {
    let arm = embedded::load("paper-planar").unwrap();
    for a in [0.0, 0.7, -2.5] {
        let (c, s) = (f64::cos(a), f64::sin(a));
        let text = format!(
            "name = \"two-link\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\n\
             tip = [{c:e}, {s:e}, 0.0]\n\
             [[links]]\njoint = \"revolute\"\ndh = {{ a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }}\n\
             mass = 1.0\ncom = [-0.5, 0.0, 0.0]\n\
             [[links]]\njoint = \"revolute\"\ndh = {{ a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }}\n\
             mass = 2.0\ncom = [{:e}, {:e}, 0.0]\n",
            (-0.5 + 0.5 * c) / 2.0,
            0.5 * s / 2.0
        );
        let by_hand = freeswing_model::parse_arm(&text, "two-link.toml")
            .unwrap()
            .chain;
        let locked = arm.locked(JointIndex::new(2), a).unwrap();
        for (x, y) in by_hand.joints().iter().zip(locked.joints()) {
            assert!((x.link().mass - y.link().mass).abs() < 1e-12);
        }
        for q in [[0.0, 0.0], [0.4, -1.1], [2.0, 0.3]] {
            let (mut h, mut l) = (Kinematics::new(&by_hand), Kinematics::new(&locked));
            h.update(&q).unwrap();
            l.update(&q).unwrap();
            assert!((h.tip() - l.tip()).norm() < 1e-12, "{a} {q:?}");
            // The links' centres of mass in the base frame agree too.
            for j in 0..2 {
                let jj = JointIndex::new(j);
                let (ph, pl) = (h.link_pose(jj).unwrap(), l.link_pose(jj).unwrap());
                let ch = ph * Point3::from(by_hand.joints()[j].link().com);
                let cl = pl * Point3::from(locked.joints()[j].link().com);
                assert!((ch - cl).norm() < 1e-12, "{a} {q:?} link {}", j + 1);
            }
        }
    }
}
