//! The `freeswing info` command end to end: exit codes, JSON, errors.

use crate::common::*;

#[test]
fn info_on_every_embedded_arm_succeeds() {
    for name in [
        "paper-planar",
        "paper-planar-offset",
        "paper-planar-spring",
        "paper-spatial",
    ] {
        let out = freeswing(&["info", name]);
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains(name) && text.contains("total mass"), "{text}");
    }
}

#[test]
fn info_json_has_the_documented_fields() {
    let out = freeswing(&["info", "paper-spatial", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["name"], "paper-spatial");
    assert_eq!(v["dof"], 4);
    assert_eq!(v["total_mass"], 4.0);
    assert_eq!(v["reach"], 4.0);
    assert_eq!(v["gravity"], serde_json::json!([0.0, -9.81, 0.0]));
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 4);
    assert_eq!(joints[0]["number"], 1);
    assert_eq!(joints[0]["kind"], "revolute");
    assert!(
        (joints[2]["dh"]["alpha"].as_f64().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15
    );
    assert_eq!(joints[3]["com"], serde_json::json!([-0.5, 0.0, 0.0]));
}

#[test]
fn info_reads_a_file() {
    let out = freeswing(&[
        "info",
        &format!(
            "{}/../freeswing-model/arms/paper-planar-spring.toml",
            env!("CARGO_MANIFEST_DIR")
        ),
        "--json",
    ]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["joints"][1]["spring"]["stiffness"], 9.81);
    assert!(v["joints"][0]["spring"].is_null());
}

#[test]
fn a_bad_file_is_one_paragraph_on_stderr_with_exit_code_2() {
    let out = freeswing(&["info", &fixture("bad/negative-mass.toml")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("negative-mass.toml:14"), "{err}");
    assert!(err.contains("joint 2") && err.contains("mass"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
}

#[test]
fn unknown_arms_and_missing_files_are_errors_with_exit_code_2() {
    let out = freeswing(&["info", "no-such-arm"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("paper-planar"),
        "lists the embedded arms: {err}"
    );
    let out = freeswing(&["info", "missing/arm.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("missing/arm.toml")
    );
}

#[test]
fn help_and_usage_errors() {
    let out = freeswing(&["--help"]);
    assert!(out.status.success());
    assert!(String::from_utf8(out.stdout).unwrap().contains("info"));
    let out = freeswing(&["info"]);
    assert_eq!(out.status.code(), Some(2));
    let out = freeswing(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
}
