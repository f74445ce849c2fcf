//! URDF loading: the real arms load, every malformed file gives its own clear error, and no
//! input of any kind makes the loader panic.

use freeswing_model::{
    JointKind, Kinematics, UrdfError, UrdfOptions, UrdfProblem, UrdfWarning, Vec3, load_urdf_file,
    parse_urdf,
};
use proptest::prelude::*;
use std::path::PathBuf;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn tip(t: &str) -> UrdfOptions {
    UrdfOptions {
        tip: Some(t.into()),
        ..Default::default()
    }
}

fn bad(name: &str) -> UrdfError {
    let path = fixtures().join("bad/urdf").join(format!("{name}.urdf"));
    let e = load_urdf_file(&path, &UrdfOptions::default()).expect_err(name);
    let msg = e.to_string();
    assert!(msg.contains(&format!("{name}.urdf")), "{msg}");
    assert!(!msg.contains('\n'), "{msg}");
    e
}

#[test]
fn the_real_arms_load() {
    let cases = [
        ("franka_panda/panda.urdf", Some("panda_hand_tcp"), 7),
        ("kuka_iiwa/model.urdf", None, 7),
        ("ur5/ur5_robot.urdf", Some("tool0"), 6),
        ("kinova/kinova.urdf", Some("j2s6s200_end_effector"), 6),
    ];
    for (file, tip_link, dof) in cases {
        let opts = UrdfOptions {
            tip: tip_link.map(String::from),
            ..Default::default()
        };
        let arm = load_urdf_file(&fixtures().join("urdf").join(file), &opts).unwrap();
        assert_eq!(arm.chain.dof(), dof, "{file}");
        assert_eq!(arm.joint_names.len(), dof);
        assert!(arm.chain.total_mass() > 1.0);
        assert_eq!(*arm.chain.gravity(), Vec3::new(0.0, 0.0, -9.81));
        for (j, name) in arm.chain.joints().iter().zip(&arm.joint_names) {
            assert_eq!(j.name(), Some(name.as_str()));
        }
    }
}

#[test]
fn panda_chain_details() {
    let arm = load_urdf_file(
        &fixtures().join("urdf/franka_panda/panda.urdf"),
        &tip("panda_hand_tcp"),
    )
    .unwrap();
    assert_eq!(arm.root_link, "panda_link0");
    assert_eq!(arm.tip_link, "panda_hand_tcp");
    let names: Vec<&str> = arm.joint_names.iter().map(String::as_str).collect();
    assert_eq!(
        names,
        [
            "panda_joint1",
            "panda_joint2",
            "panda_joint3",
            "panda_joint4",
            "panda_joint5",
            "panda_joint6",
            "panda_joint7"
        ]
    );
    // The fingers are lumped at 0; the mimic finger follows finger 1.
    assert_eq!(
        arm.branch_values,
        [
            ("panda_finger_joint1".to_string(), 0.0),
            ("panda_finger_joint2".to_string(), 0.0)
        ]
    );
    // Limits come from <limit>.
    let l = arm.chain.joints()[3].limits().unwrap();
    assert_eq!((l.lower, l.upper), (-3.0718, -0.0698));
    // At zero the Panda stands with the flange at x = 0.088, the TCP 0.107 + 0.1034 below it.
    let p = arm.chain.tip_position(&[0.0; 7]).unwrap();
    assert!(
        (p - Vec3::new(0.088, 0.0, 0.333 + 0.316 + 0.384 - 0.107 - 0.1034)).norm() < 1e-9,
        "{p}"
    );
}

#[test]
fn branch_values_move_the_lumped_mass() {
    let path = fixtures().join("urdf/franka_panda/panda.urdf");
    let closed = load_urdf_file(&path, &tip("panda_hand")).unwrap();
    let open = load_urdf_file(
        &path,
        &UrdfOptions {
            tip: Some("panda_hand".into()),
            branch_q: vec![("panda_finger_joint1".into(), 0.04)],
            gravity: None,
            freeze_mimic: false,
        },
    )
    .unwrap();
    // Same mass, centre of mass of the last body unchanged by symmetric fingers, but the lumped
    // inertia differs (the fingers moved apart).
    let (a, b) = (
        closed.chain.joints()[6].link(),
        open.chain.joints()[6].link(),
    );
    assert_eq!(a.mass, b.mass);
    assert!((a.com - b.com).norm() < 1e-12);
    assert!((a.inertia.unwrap() - b.inertia.unwrap()).norm() > 1e-6);
    // Clamped into the limits, and said so.
    let clamped = load_urdf_file(
        &path,
        &UrdfOptions {
            tip: Some("panda_hand".into()),
            branch_q: vec![("panda_finger_joint1".into(), 1.0)],
            gravity: None,
            freeze_mimic: false,
        },
    )
    .unwrap();
    assert!(clamped.warnings.iter().any(
        |w| matches!(w, UrdfWarning::BranchValueClamped { clamped, .. } if *clamped == 0.04)
            && w.to_string().contains("clamped")
    ));
    assert_eq!(clamped.branch_values[0].1, 0.04);
}

#[test]
fn fixed_joints_merge_like_a_single_joint() {
    // A link welded in the middle of a chain, carrying mass, is the same as its mass folded into
    // the previous link.
    let welded = r#"<robot name="w">
      <link name="base"/>
      <link name="a"><inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <link name="w"><inertial><origin xyz="0 0.2 0"/><mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <link name="b"><inertial><origin xyz="0.5 0 0"/><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
      <joint name="weld" type="fixed"><parent link="a"/><child link="w"/><origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/></joint>
      <joint name="j2" type="continuous"><parent link="w"/><child link="b"/><axis xyz="0 0 1"/></joint>
    </robot>"#;
    let arm = parse_urdf(welded, "welded", &UrdfOptions::default()).unwrap();
    assert_eq!(arm.chain.dof(), 2);
    assert_eq!(arm.joint_names, ["j1", "j2"]);
    let l1 = arm.chain.joints()[0].link();
    assert_eq!(l1.mass, 3.0);
    // (1*(0.5,0) + 2*((1,0) + Rz(90)(0,0.2)))/3 = (0.5 + 2*(1 - 0.2), 0)/3
    assert!(
        (l1.com - Vec3::new((0.5 + 2.0 * 0.8) / 3.0, 0.0, 0.0)).norm() < 1e-12,
        "{}",
        l1.com
    );
    assert!(
        arm.chain
            .joints()
            .iter()
            .all(|j| j.kind() == JointKind::Revolute && j.limits().is_none())
    );
    let mut k = Kinematics::new(&arm.chain);
    k.update(&[0.0, 0.0]).unwrap();
    // Link b starts at (1, 0) and points along +y after the weld's 90 degree turn.
    assert!(
        (k.coms()[1] - Vec3::new(1.0, 0.5, 0.0)).norm() < 1e-12,
        "{}",
        k.coms()[1]
    );
}

#[test]
fn tip_choice_errors() {
    let path = fixtures().join("urdf/franka_panda/panda.urdf");
    let e = load_urdf_file(&path, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(&*e.problem, UrdfProblem::SeveralLeaves { leaves } if leaves.iter().any(|l| l == "panda_leftfinger"))
            && e.to_string().contains("panda_leftfinger"),
        "{e}"
    );
    let e = load_urdf_file(&path, &tip("no_such_link")).unwrap_err();
    assert!(
        matches!(&*e.problem, UrdfProblem::TipNotFound { tip, .. } if tip == "no_such_link")
            && e.to_string().contains("no_such_link"),
        "{e}"
    );
    let e = load_urdf_file(&path, &tip("panda_link0")).unwrap_err();
    assert!(
        matches!(*e.problem, UrdfProblem::NoMovableJoint { .. }),
        "{e}"
    );
    let e = load_urdf_file(
        &path,
        &UrdfOptions {
            tip: Some("panda_hand".into()),
            branch_q: vec![("panda_joint3".into(), 0.1)],
            gravity: None,
            freeze_mimic: false,
        },
    )
    .unwrap_err();
    assert!(
        matches!(&*e.problem, UrdfProblem::NotABranchJoint { why, .. } if why.contains("on the analysed chain")),
        "{e}"
    );
    let e = load_urdf_file(
        &path,
        &UrdfOptions {
            tip: Some("panda_hand".into()),
            branch_q: vec![("nope".into(), 0.1)],
            gravity: None,
            freeze_mimic: false,
        },
    )
    .unwrap_err();
    assert!(
        matches!(&*e.problem, UrdfProblem::UnknownBranchJoint(n) if n == "nope"),
        "{e}"
    );
}

#[test]
fn malformed_corpus() {
    assert!(matches!(*bad("truncated").problem, UrdfProblem::Xml(_)));
    assert!(bad("truncated").line.is_some());
    assert!(
        matches!(*bad("missing-attribute").problem, UrdfProblem::MissingAttribute { ref attribute, .. } if attribute == "type")
    );
    assert!(
        matches!(*bad("missing-inertia").problem, UrdfProblem::MissingElement { ref child, .. } if child == "inertia")
    );
    assert!(
        matches!(*bad("nan-mass").problem, UrdfProblem::BadNumber { ref value, .. } if value == "nan")
    );
    assert!(
        matches!(*bad("infinite-origin").problem, UrdfProblem::BadNumber { ref value, .. } if value == "1 inf 0")
    );
    assert!(
        matches!(*bad("bad-number").problem, UrdfProblem::BadNumber { ref value, ref problem, .. } if value == "1 abc 2" && problem.contains("abc"))
    );
    assert!(
        matches!(*bad("wrong-count").problem, UrdfProblem::BadNumber { ref problem, .. } if problem.contains("expected 3"))
    );
    assert!(
        matches!(*bad("negative-mass").problem, UrdfProblem::NegativeMass { mass, .. } if mass == -2.0)
    );
    assert_eq!(bad("negative-mass").line, Some(15));
    assert!(
        matches!(*bad("cycle").problem, UrdfProblem::Cycle(ref l) if l.contains("`a`") && l.contains("`b`"))
    );
    assert!(
        matches!(*bad("two-roots").problem, UrdfProblem::SeveralRoots(2, ref l) if l.contains("stray"))
    );
    assert!(
        matches!(*bad("two-parents").problem, UrdfProblem::TwoParents { ref link, .. } if link == "lower")
    );
    assert!(
        matches!(*bad("missing-link").problem, UrdfProblem::MissingLink { ref link, .. } if link == "forearm")
    );
    assert!(
        matches!(*bad("mimic-on-chain").problem, UrdfProblem::UnsupportedOnChain { ref what, .. } if what.contains("mimic"))
    );
    assert!(
        matches!(*bad("floating-on-chain").problem, UrdfProblem::UnsupportedOnChain { ref what, .. } if what.contains("floating"))
    );
    assert!(
        matches!(*bad("planar-on-chain").problem, UrdfProblem::UnsupportedOnChain { ref what, .. } if what.contains("planar"))
    );
    assert!(matches!(*bad("not-robot").problem, UrdfProblem::NotRobot(ref t) if t == "model"));
    assert!(matches!(*bad("zero-axis").problem, UrdfProblem::ZeroAxis(ref j) if j == "elbow"));
    assert!(matches!(
        *bad("duplicate-link").problem,
        UrdfProblem::DuplicateName { what: "link", .. }
    ));
    assert!(matches!(
        *bad("limits-reversed").problem,
        UrdfProblem::LimitsReversed { .. }
    ));
    assert!(
        matches!(*bad("unknown-joint-type").problem, UrdfProblem::UnknownJointType { ref kind, .. } if kind == "ball")
    );
    assert!(matches!(*bad("no-links").problem, UrdfProblem::NoLinks));
    assert!(matches!(
        *bad("deep-nesting").problem,
        UrdfProblem::TooDeep(_)
    ));
    assert!(matches!(
        *bad("only-fixed").problem,
        UrdfProblem::NoMovableJoint { .. }
    ));
}

#[test]
fn every_bad_urdf_is_refused() {
    let mut n = 0;
    for entry in std::fs::read_dir(fixtures().join("bad/urdf")).unwrap() {
        let path = entry.unwrap().path();
        assert!(
            load_urdf_file(&path, &UrdfOptions::default()).is_err(),
            "{} loaded",
            path.display()
        );
        n += 1;
    }
    assert!(n >= 20);
}

#[test]
fn massive_nesting_does_not_overflow_the_stack() {
    // About 10,000 nested elements overflow urdf-rs's recursive parser; ours refuses them first.
    for depth in [10_000usize, 200_000] {
        let text = format!(
            "<robot name=\"deep\"><link name=\"x\">{}{}</link></robot>",
            "<a>".repeat(depth),
            "</a>".repeat(depth)
        );
        let e = parse_urdf(&text, "deep", &UrdfOptions::default()).unwrap_err();
        assert!(matches!(*e.problem, UrdfProblem::TooDeep(_)), "{e}");
    }
}

#[test]
fn a_link_without_inertial_is_massless_with_a_warning() {
    let text = r#"<robot name="r"><link name="base"/><link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint></robot>"#;
    let arm = parse_urdf(text, "r", &UrdfOptions::default()).unwrap();
    assert_eq!(arm.chain.joints()[0].link().mass, 0.0);
    assert_eq!(arm.chain.joints()[1].kind(), JointKind::Prismatic);
    assert!(arm.warnings.iter().any(
        |w| matches!(w, UrdfWarning::NoInertial { link } if link == "a")
            && w.to_string().contains("no <inertial>")
    ));
}

fn panda_text() -> String {
    std::fs::read_to_string(fixtures().join("urdf/franka_panda/panda.urdf")).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_urdf(&text, "random", &UrdfOptions::default());
        let _ = parse_urdf(&format!("<robot name=\"r\">{text}</robot>"), "random", &UrdfOptions::default());
    }

    #[test]
    fn mutations_of_a_valid_urdf_never_panic(
        edits in proptest::collection::vec((any::<proptest::sample::Index>(), 0u8..4, proptest::sample::select(vec!["<", ">", "/", "\"", "=", " ", "0", "-1", "nan", "1e309", "abc", "<a>", "</link>", "joint", "link", ""])), 1..6),
        cut in proptest::option::of(any::<proptest::sample::Index>()),
    ) {
        let mut text = panda_text();
        for (at, op, s) in edits {
            let mut i = at.index(text.len().max(1));
            while !text.is_char_boundary(i) { i -= 1; }
            match op {
                0 => text.insert_str(i, s),
                1 => { let mut j = (i + s.len().max(1)).min(text.len()); while !text.is_char_boundary(j) { j += 1; } text.replace_range(i..j, s); }
                2 => { let mut j = (i + 7).min(text.len()); while !text.is_char_boundary(j) { j += 1; } text.replace_range(i..j, ""); }
                _ => text.insert_str(i, "<x>"),
            }
        }
        if let Some(c) = cut {
            let mut i = c.index(text.len().max(1));
            while !text.is_char_boundary(i) { i -= 1; }
            text.truncate(i);
        }
        let _ = parse_urdf(&text, "mutated", &tip("panda_hand_tcp"));
    }
}

#[test]
fn a_reserved_namespace_prefix_is_refused_not_panicked_on() {
    // Found by the urdf fuzz target: urdf-rs's XML layer panicked on it.
    let e = bad("reserved-namespace");
    assert!(matches!(*e.problem, UrdfProblem::Xml(_)), "{e}");
    assert!(e.to_string().contains("reserved"), "{e}");
}

#[test]
fn appearance_never_makes_a_file_unloadable() {
    // iCub's URDF has materials with a <texture/> and no filename; urdfdom and Pinocchio ignore
    // them, and so does the loader (with a warning naming the line).
    let text = r#"<robot name="skin">
  <material name="skin"><texture/></material>
  <link name="base">
    <visual><geometry><mesh filename="missing.stl"/></geometry>
      <material name="m"><texture/></material></visual>
    <collision><geometry><box size="1 1 1"/></geometry></collision>
  </link>
  <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;
    let arm = parse_urdf(text, "skin", &UrdfOptions::default()).unwrap();
    assert_eq!(arm.chain.dof(), 1);
    let lines: Vec<usize> = arm
        .warnings
        .iter()
        .filter_map(|w| match w {
            freeswing_model::UrdfWarning::TextureWithoutFile { line } => Some(*line),
            _ => None,
        })
        .collect();
    assert_eq!(lines, [2, 5]);
    // Positions after blanked appearance are unchanged: an error on line 11 is reported there.
    let bad = text.replace("lower=\"-1\"", "lower=\"x\"");
    let e = parse_urdf(&bad, "skin", &UrdfOptions::default()).unwrap_err();
    assert!(e.to_string().contains("skin:11:"), "{e}");
}

/// A two-joint arm whose gripper finger (off the chain, at the end of link 1) mimics joint 1,
/// as a PR2 gripper's fingers follow its gripper joint.
const MIMIC_OF_CHAIN: &str = r#"<robot name="mimic">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><origin xyz="0.5 0 0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><origin xyz="0.5 0 0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="finger"><inertial><mass value="0.2"/><origin xyz="0.1 0 0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="finger_joint" type="revolute"><parent link="l1"/><child link="finger"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="0.5" offset="0.25"/></joint>
</robot>"#;

#[test]
fn a_mimic_of_a_chain_joint_is_refused_unless_frozen() {
    let opts = tip("l2");
    let e = parse_urdf(MIMIC_OF_CHAIN, "mimic.urdf", &opts).unwrap_err();
    match *e.problem {
        UrdfProblem::MimicOfChainJoint {
            ref joint,
            ref master,
            line,
        } => {
            assert_eq!(
                (joint.as_str(), master.as_str(), line),
                ("finger_joint", "j1", 8)
            );
        }
        ref other => panic!("{other:?}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("freeze_mimic") && msg.contains("finger_joint") && !msg.contains("--"),
        "{msg}"
    );
    // Frozen on request: the finger sits at its value with j1 at 0 (offset 0.25), with a warning.
    let frozen = UrdfOptions {
        freeze_mimic: true,
        ..tip("l2")
    };
    let arm = parse_urdf(MIMIC_OF_CHAIN, "mimic.urdf", &frozen).unwrap();
    assert_eq!(arm.chain.dof(), 2);
    assert!(arm.warnings.iter().any(|w| matches!(w,
        UrdfWarning::MimicOfChainJoint { joint, master } if joint == "finger_joint" && master == "j1")));
    // An explicit value is a choice too.
    let given = UrdfOptions {
        branch_q: vec![("finger_joint".into(), 0.1)],
        ..tip("l2")
    };
    assert!(parse_urdf(MIMIC_OF_CHAIN, "mimic.urdf", &given).is_ok());
    // The finger's mass is lumped into link 1: the total mass counts it.
    assert!((arm.chain.total_mass() - 2.2).abs() < 1e-12);
}

/// A shoulder and an elbow about y, then a roll about the forearm's x axis with the tip on it;
/// the hand's centre of mass `off` metres off the roll axis; the roll continuous, or limited to
/// +-3 rad.
fn roll_wrist_arm(off: f64, limited: bool) -> freeswing_model::Chain {
    let roll = if limited {
        r#"type="revolute"><parent link="fore"/><child link="hand"/>
    <origin xyz="0.25 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>"#
    } else {
        r#"type="continuous"><parent link="fore"/><child link="hand"/>
    <origin xyz="0.25 0 0"/><axis xyz="1 0 0"/>"#
    };
    let text = format!(
        r#"<robot name="roll">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.15 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.125 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="hand"><inertial><origin xyz="0.05 {off} 0"/><mass value="0.1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="roll" {roll}</joint>
  <joint name="tool" type="fixed"><parent link="hand"/><child link="tip"/>
    <origin xyz="0.1 0 0"/></joint>
</robot>"#
    );
    parse_urdf(&text, "roll.urdf", &tip("tip")).unwrap().chain
}

#[test]
fn a_nearly_balanced_roll_joint_is_negligible_for_the_joints_before_it() {
    use freeswing_model::{Failure, JointIndex};
    let roll = JointIndex::new(2);
    // On the axis: inert, nothing swung.
    let arm = roll_wrist_arm(0.0, false);
    assert!(arm.is_inert(roll) && arm.keeps_tip(roll));
    assert_eq!(arm.swung_moment(roll), 0.0);
    // 0.1 mm off: the swung moment is m d, the elbow's lever about 1 kg x 0.125 m plus the
    // hand's 0.1 kg x 0.3 m (the arm's joints are parallel, so every configuration has them).
    let arm = roll_wrist_arm(1e-4, false);
    assert!(!arm.is_inert(roll) && arm.keeps_tip(roll));
    assert!((arm.swung_moment(roll) - 0.1 * 1e-4).abs() < 1e-12);
    let lever = arm.lever_moment(JointIndex::new(1));
    assert!((lever - (0.125 + 0.1 * 0.3)).abs() < 1e-9, "{lever}");
    let elbow = Failure::from_number(&arm, 2).unwrap();
    assert_eq!(elbow.negligible_joints(), vec![roll]);
    // A joint is negligible only for joints before it.
    assert!(
        Failure::from_number(&arm, 3)
            .unwrap()
            .negligible_joints()
            .is_empty()
    );
    // 5 cm off: 0.005 kg m swung against 0.155 kg m: not negligible.
    let arm = roll_wrist_arm(0.05, false);
    assert!(
        Failure::from_number(&arm, 2)
            .unwrap()
            .negligible_joints()
            .is_empty()
    );
}

/// Kinova's own Gen3 URDF: joint 1's axis is 7.3e-6 rad off vertical (`rpy="3.1416 ..."`), so
/// its gravity torque is at most about 2e-4 N m where joint 2 bears 15 N m. The loader turns
/// gravity onto that axis (and says so); the exact model keeps the tilt. No other fixture's base
/// joint is turned onto, on a floor, a wall or a ceiling.
#[test]
fn a_base_axis_a_hair_off_gravity_is_treated_as_vertical() {
    use freeswing_model::{
        GravityAlignment, JointIndex, Kinematics, LoadOptions, NEGLIGIBLE_TORQUE,
    };
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/kinova_gen3/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf"
    );
    let turned = freeswing_model::load(path, &LoadOptions::default()).unwrap();
    let GravityAlignment {
        joint,
        tilt,
        torque_bound,
        torque_scale,
        to,
        ..
    } = turned.aligned.unwrap();
    assert_eq!(joint, JointIndex::new(0));
    assert!((tilt - 7.35e-6).abs() < 0.1e-6, "{tilt}");
    assert!(torque_bound > 0.0 && torque_bound <= NEGLIGIBLE_TORQUE * torque_scale);
    assert!((to.norm() - 9.81).abs() < 1e-12);
    assert!(turned.notes().iter().any(|n| n.contains("from vertical")));
    // Joint 1's torque now vanishes to rounding in any configuration; joint 2's is as before.
    let exact = freeswing_model::load(
        path,
        &LoadOptions {
            exact_torque: true,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(exact.aligned.is_none());
    let q = [0.3, 0.7, -0.4, 1.1, 0.2, -0.9, 0.5];
    let torque = |chain: &freeswing_model::Chain, j: usize| {
        let mut kin = Kinematics::new(chain);
        kin.update(&q).unwrap();
        // tau_j = -gravity . (w_j x s*_j), summed over the links after j.
        let (w, o) = (
            kin.axes()[j],
            *kin.joint_origin(JointIndex::new(j)).unwrap(),
        );
        let mut s = freeswing_model::Vec3::zeros();
        for l in j..chain.dof() {
            let m = chain.joints()[l].link().mass;
            s += (kin.com(JointIndex::new(l)).unwrap() - o) * m;
        }
        -chain.gravity().dot(&w.cross(&s))
    };
    assert!(
        torque(&turned.chain, 0).abs() < 1e-12,
        "{}",
        torque(&turned.chain, 0)
    );
    let before = torque(&exact.chain, 0).abs();
    assert!(before > 1e-6 && before <= torque_bound, "{before}");
    let (t2, e2) = (torque(&turned.chain, 1), torque(&exact.chain, 1));
    assert!(
        t2.abs() > 1.0 && ((t2 - e2) / e2).abs() < 1e-4,
        "{t2} vs {e2}"
    );
    // The other fixtures, on a floor, a wall and a ceiling: no turn.
    for (arm, tip) in [
        ("ur3/ur3_robot.urdf", "tool0"),
        ("ur5/ur5_robot.urdf", "tool0"),
        ("ur10/ur10_robot.urdf", "tool0"),
        ("franka_panda/panda.urdf", "panda_hand_tcp"),
        ("kuka_iiwa/model.urdf", "lbr_iiwa_link_7"),
        ("kinova/kinova.urdf", "j2s6s200_end_effector"),
    ] {
        for g in [[0.0, 0.0, -9.81], [9.81, 0.0, 0.0], [0.0, 0.0, 9.81]] {
            let file = format!("{}/../../fixtures/urdf/{arm}", env!("CARGO_MANIFEST_DIR"));
            let opts = LoadOptions {
                tip: Some(tip.into()),
                gravity: Some(freeswing_model::Vec3::new(g[0], g[1], g[2])),
                ..Default::default()
            };
            let loaded = freeswing_model::load(&file, &opts).unwrap();
            assert!(loaded.aligned.is_none(), "{arm} with gravity {g:?}");
        }
    }
    // The Gen3 on a ceiling is turned onto too; on a wall its base joint bears a real torque.
    let ceiling = LoadOptions {
        gravity: Some(freeswing_model::Vec3::new(0.0, 0.0, 9.81)),
        ..Default::default()
    };
    assert!(
        freeswing_model::load(path, &ceiling)
            .unwrap()
            .aligned
            .is_some()
    );
    let wall = LoadOptions {
        gravity: Some(freeswing_model::Vec3::new(9.81, 0.0, 0.0)),
        ..Default::default()
    };
    assert!(
        freeswing_model::load(path, &wall)
            .unwrap()
            .aligned
            .is_none()
    );
}
