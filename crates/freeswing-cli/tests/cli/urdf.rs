//! URDF arms through the command line.

use crate::common::*;

#[test]
fn info_on_a_urdf_arm_shows_joint_names() {
    let panda = fixture("urdf/franka_panda/panda.urdf");
    let out = freeswing(&["info", &panda, "--tip", "panda_hand_tcp", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["format"], "urdf");
    assert_eq!(v["dof"], 7);
    assert_eq!(v["tip_link"], "panda_hand_tcp");
    assert_eq!(v["joints"][0]["name"], "panda_joint1");
    assert_eq!(v["joints"][6]["name"], "panda_joint7");
    let text =
        String::from_utf8(freeswing(&["info", &panda, "--tip", "panda_hand_tcp"]).stdout).unwrap();
    assert!(
        text.contains("panda_joint4") && text.contains("panda_link0 -> panda_hand_tcp"),
        "{text}"
    );
}

#[test]
fn several_leaves_need_a_tip() {
    let out = freeswing(&["info", &fixture("urdf/ur5/ur5_robot.urdf")]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("tool0") && err.contains("--tip"), "{err}");
}

#[test]
fn torque_on_a_urdf_arm_and_gravity_override() {
    let iiwa = fixture("urdf/kuka_iiwa/model.urdf");
    let out = freeswing(&[
        "torque",
        &iiwa,
        "--q",
        "0,0.5,0,-1,0,0.5,0",
        "--failed-joint",
        "2",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["g"].as_array().unwrap().len(), 7);
    assert_eq!(v["specifier"], "smallest_singular_value");
    assert_eq!(v["joint_names"][1], "lbr_iiwa_joint_2");
    let g2 = v["g"][1].as_f64().unwrap();
    let out = freeswing(&[
        "torque",
        &iiwa,
        "--q",
        "0,0.5,0,-1,0,0.5,0",
        "--gravity",
        "0,0,-19.62",
        "--json",
    ]);
    let w: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((w["g"][1].as_f64().unwrap() - 2.0 * g2).abs() < 1e-9);
}

#[test]
fn bad_urdf_files_exit_with_code_2() {
    for name in [
        "truncated",
        "negative-mass",
        "cycle",
        "mimic-on-chain",
        "deep-nesting",
    ] {
        let out = freeswing(&["info", &fixture(&format!("bad/urdf/{name}.urdf"))]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains(&format!("{name}.urdf")), "{err}");
    }
    // URDF-only options on a TOML arm are refused.
    let out = freeswing(&["info", "paper-planar", "--tip", "x"]);
    assert_eq!(out.status.code(), Some(2));
}

/// A finger off the chain mimicking a chain joint: the library's message names its options, and
/// the command line adds the flags that set them.
#[test]
fn a_mimic_of_a_chain_joint_names_the_flags_that_resolve_it() {
    let link = |name: &str, mass: f64| {
        format!(
            r#"<link name="{name}"><inertial><mass value="{mass}"/><origin xyz="0.5 0 0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, extra: &str| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="1 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>{extra}</joint>"#
        )
    };
    let urdf = format!(
        r#"<robot name="mimic"><link name="base"/>{}{}{}{}{}{}</robot>"#,
        link("l1", 1.0),
        link("l2", 1.0),
        link("finger", 0.2),
        joint("j1", "base", "l1", ""),
        joint("j2", "l1", "l2", ""),
        joint(
            "finger_joint",
            "l1",
            "finger",
            r#"<mimic joint="j1" multiplier="0.5" offset="0.25"/>"#
        ),
    );
    let path = tmp("mimic", "mimic.urdf");
    std::fs::write(&path, urdf).unwrap();
    let out = freeswing(&["info", path.to_str().unwrap(), "--tip", "l2"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("`freeze_mimic`") && err.contains("--freeze-mimic") && err.contains("mimics"),
        "{err}"
    );
    let frozen = freeswing(&[
        "info",
        path.to_str().unwrap(),
        "--tip",
        "l2",
        "--freeze-mimic",
    ]);
    assert!(frozen.status.success());
}

/// Kinova's Gen3 URDF, whose base axis is 7.3e-6 rad off vertical: `info` says the joint is
/// treated as bearing no torque, a failure of it leaves only neutral rests, and
/// `--exact-torque` keeps the tilt (and says nothing).
#[test]
fn a_negligible_base_torque_is_no_torque_unless_the_exact_model_is_asked_for() {
    let gen3 = fixture("urdf/kinova_gen3/GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf");
    let out = freeswing(&["info", &gen3]);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let said = format!("{}{err}", String::from_utf8_lossy(&out.stdout));
    assert!(
        said.contains("from vertical") && said.contains("below any friction"),
        "{said}"
    );
    let exact = freeswing(&["info", &gen3, "--exact-torque"]);
    let said = format!(
        "{}{}",
        String::from_utf8_lossy(&exact.stdout),
        String::from_utf8_lossy(&exact.stderr)
    );
    assert!(!said.contains("from vertical"), "{said}");
    let doc = json_of(&[
        "solve",
        &gen3,
        "--failed-joint",
        "1",
        "--at",
        "0.3,0.2,0.6",
        "--json",
        "-",
    ]);
    let solutions = doc["solutions"].as_array().unwrap();
    assert!(!solutions.is_empty());
    assert!(
        solutions.iter().all(|s| s["stability"] == "neutral"),
        "{solutions:?}"
    );
}
