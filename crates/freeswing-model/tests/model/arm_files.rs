//! Arm files: the paper's arms load, and every kind of bad file gives its own clear error.

use freeswing_model::{ArmFileError, JointIndex, ModelError, embedded, load_arm_file};
use std::path::PathBuf;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn bad(name: &str) -> (ArmFileError, String) {
    let path = fixtures().join("bad").join(format!("{name}.toml"));
    match load_arm_file(&path) {
        Ok(_) => panic!("{name} loaded"),
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains(&format!("{name}.toml")), "{msg}: no file name");
            assert!(!msg.contains('\n'), "{msg}: not one line");
            (e, msg)
        }
    }
}

fn j(n: usize) -> JointIndex {
    JointIndex::from_number(n, 64).unwrap()
}

#[test]
fn fixture_arms_load_and_match_the_embedded_ones() {
    for name in embedded::names() {
        let file = load_arm_file(
            &PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("arms")
                .join(format!("{name}.toml")),
        )
        .unwrap();
        let emb = embedded::load_file(name).unwrap().unwrap();
        assert_eq!(file.chain, emb.chain, "{name}");
        assert_eq!(file.chain.name(), name);
    }
    assert!(matches!(
        embedded::load("no-such-arm"),
        Err(freeswing_model::LoadError::UnknownArm { .. })
    ));
}

#[test]
fn unknown_key() {
    let (e, msg) = bad("unknown-key");
    assert!(matches!(e, ArmFileError::Syntax { line: 16, .. }), "{msg}");
    assert!(msg.contains("colour"), "{msg}");
}

#[test]
fn missing_field() {
    let (e, msg) = bad("missing-field");
    assert!(matches!(e, ArmFileError::Syntax { .. }), "{msg}");
    assert!(msg.contains("missing field `mass`"), "{msg}");
}

#[test]
fn wrong_type() {
    let (e, msg) = bad("wrong-type");
    assert!(matches!(e, ArmFileError::Syntax { line: 14, .. }), "{msg}");
    assert!(msg.contains("a number"), "{msg}");
}

#[test]
fn wrong_length() {
    let (e, msg) = bad("wrong-length");
    assert!(matches!(e, ArmFileError::Syntax { line: 3, .. }), "{msg}");
    assert!(msg.contains("length"), "{msg}");
}

#[test]
fn syntax_error() {
    let (e, msg) = bad("syntax-error");
    assert!(matches!(e, ArmFileError::Syntax { .. }), "{msg}");
}

#[test]
fn bad_angle() {
    let (e, msg) = bad("bad-angle");
    assert!(matches!(e, ArmFileError::Syntax { .. }), "{msg}");
    assert!(msg.contains("pie/2"), "{msg}");
}

#[test]
fn unknown_convention_and_joint_type() {
    let (e, msg) = bad("unknown-convention");
    assert!(matches!(e, ArmFileError::Syntax { line: 4, .. }), "{msg}");
    assert!(msg.contains("craig"), "{msg}");
    let (e, msg) = bad("unknown-joint-type");
    assert!(matches!(e, ArmFileError::Syntax { .. }), "{msg}");
    assert!(msg.contains("spherical"), "{msg}");
}

#[test]
fn nan_mass() {
    let (e, msg) = bad("nan-mass");
    assert!(
        matches!(e.model_error(), Some(ModelError::NonFinite { field, .. }) if *field == freeswing_model::Field::Mass(j(2))),
        "{msg}"
    );
    assert_eq!(e.line(), Some(14), "{msg}");
    assert!(msg.contains("joint 2, `mass`"), "{msg}");
}

#[test]
fn infinite_com() {
    let (e, msg) = bad("infinite-com");
    assert!(
        matches!(e.model_error(), Some(ModelError::NonFinite { field, .. }) if *field == freeswing_model::Field::CentreOfMass(j(2))),
        "{msg}"
    );
    assert_eq!(e.line(), Some(15), "{msg}");
}

#[test]
fn non_finite_gravity() {
    let (e, msg) = bad("non-finite-gravity");
    assert!(
        matches!(e.model_error(), Some(ModelError::NonFinite { field, .. }) if *field == freeswing_model::Field::Gravity),
        "{msg}"
    );
    assert_eq!(e.line(), Some(3), "{msg}");
}

#[test]
fn negative_mass() {
    let (e, msg) = bad("negative-mass");
    assert!(
        matches!(e.model_error(), Some(ModelError::NegativeMass { joint, mass }) if *joint == j(2) && *mass == -1.0),
        "{msg}"
    );
    assert_eq!(e.line(), Some(14), "{msg}");
    assert!(
        msg.contains("negative-mass.toml:14: joint 2, `mass`"),
        "{msg}"
    );
}

#[test]
fn zero_total_mass() {
    let (e, msg) = bad("zero-total-mass");
    assert!(
        matches!(e.model_error(), Some(ModelError::ZeroTotalMass)),
        "{msg}"
    );
}

#[test]
fn zero_axis() {
    let (e, msg) = bad("zero-axis");
    assert!(
        matches!(e.model_error(), Some(ModelError::ZeroAxis { joint }) if *joint == j(2)),
        "{msg}"
    );
    assert_eq!(e.line(), Some(14), "{msg}");
}

#[test]
fn limits_reversed() {
    let (e, msg) = bad("limits-reversed");
    assert!(
        matches!(e.model_error(), Some(ModelError::LimitsReversed { joint, .. }) if *joint == j(2)),
        "{msg}"
    );
    assert_eq!(e.line(), Some(16), "{msg}");
}

#[test]
fn negative_stiffness() {
    let (e, msg) = bad("negative-stiffness");
    assert!(
        matches!(e.model_error(), Some(ModelError::NegativeStiffness { joint, .. }) if *joint == j(2)),
        "{msg}"
    );
}

#[test]
fn bad_inertia() {
    let (e, msg) = bad("bad-inertia");
    assert!(
        matches!(e.model_error(), Some(ModelError::InvalidInertia { joint, .. }) if *joint == j(2)),
        "{msg}"
    );
    assert!(msg.contains("triangle"), "{msg}");
}

#[test]
fn no_joints() {
    let (e, msg) = bad("no-joints");
    assert!(
        matches!(e.model_error(), Some(ModelError::NoJoints)),
        "{msg}"
    );
}

#[test]
fn too_many_joints() {
    let (e, msg) = bad("too-many-joints");
    assert!(
        matches!(
            e.model_error(),
            Some(ModelError::TooManyJoints { count: 65 })
        ),
        "{msg}"
    );
}

#[test]
fn dh_and_origin_or_neither() {
    let (e, msg) = bad("dh-and-origin");
    assert!(matches!(e, ArmFileError::Layout { joint: 2, .. }), "{msg}");
    let (e, msg) = bad("no-geometry");
    assert!(matches!(e, ArmFileError::Layout { joint: 2, .. }), "{msg}");
}

#[test]
fn missing_file_is_a_read_error() {
    let e = load_arm_file(&fixtures().join("bad/does-not-exist.toml")).unwrap_err();
    assert!(matches!(e, ArmFileError::Read { .. }), "{e}");
    assert!(e.to_string().contains("does-not-exist.toml"));
}

#[test]
fn every_bad_fixture_is_refused() {
    // No bad file may slip through, including ones added later without a dedicated test.
    let mut n = 0;
    for entry in std::fs::read_dir(fixtures().join("bad")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            assert!(load_arm_file(&path).is_err(), "{} loaded", path.display());
            n += 1;
        }
    }
    assert!(n >= 20);
}

#[test]
fn integers_angles_and_general_joints_are_accepted() {
    let text = r#"
name = "mixed"
gravity = [0, 0, -9.81]
tip = [0, 0, 0.1]
[[links]]
joint = "revolute"
dh = { a = 1, alpha = "pi/2" }
mass = 2
com = [0, 0, 0]
limits = ["-pi", "pi"]
inertia = { ixx = 0.1, iyy = 0.1, izz = 0.05 }
[[links]]
name = "slider"
joint = "prismatic"
origin = { xyz = [0.0, 0.1, 0.0], rpy = [0.0, "90deg", 0.0] }
axis = [0, 0, 2]
mass = 1.5
com = [0.0, 0.0, 0.2]
limits = [0.0, 0.5]
spring = { stiffness = 3.0, rest = 0.25 }
"#;
    let arm = freeswing_model::parse_arm(text, "inline").unwrap();
    let c = &arm.chain;
    assert_eq!(c.dof(), 2);
    assert_eq!(c.joints()[1].name(), Some("slider"));
    assert!((c.joints()[1].axis().norm() - 1.0).abs() < 1e-15);
    assert!((c.joints()[0].limits().unwrap().lower + std::f64::consts::PI).abs() < 1e-15);
    assert!((c.total_mass() - 3.5).abs() < 1e-15);
    // reach: |a| of joint 1 is the distance to joint 2's origin (0.1 further), tip 0.1, travel 0.5
    let reach = c.reach().unwrap();
    assert!(
        (reach - (1.0f64.hypot(0.1) + 0.1 + 0.5)).abs() < 1e-12,
        "{reach}"
    );
    assert!(arm.dh[0].is_some() && arm.dh[1].is_none());
}
