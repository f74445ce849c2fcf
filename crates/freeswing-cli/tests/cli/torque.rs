//! The `freeswing torque` command end to end.

use crate::common::*;

fn json(args: &[&str]) -> serde_json::Value {
    let out = freeswing(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn torque_json_without_failed_joint() {
    let v = json(&["torque", "paper-planar", "--q", "0,0,0", "--json"]);
    let g: Vec<f64> = serde_json::from_value(v["g"].clone()).unwrap();
    let expected = [9.81 * 4.5, 9.81 * 2.0, 9.81 * 0.5];
    for (a, b) in g.iter().zip(expected) {
        assert!((a - b).abs() < 1e-12);
    }
    let dg: Vec<Vec<f64>> = serde_json::from_value(v["dg_dq"].clone()).unwrap();
    assert_eq!(dg.len(), 3);
    assert!(dg.iter().all(|r| r.len() == 3));
    assert!(v.get("hessian").is_none() && v.get("aleph").is_none());
}

#[test]
fn torque_json_with_failed_joint() {
    let v = json(&[
        "torque",
        "paper-planar",
        "--q",
        "0,-pi/2,0",
        "--failed-joint",
        "2",
        "--json",
    ]);
    assert_eq!(v["failed_joint"], 2);
    assert_eq!(v["stability"], "stable");
    assert!((v["margin"].as_f64().unwrap() - 19.62).abs() < 1e-12);
    assert_eq!(v["specifier"], "determinant");
    assert!(v["aleph"].as_f64().unwrap().is_finite());
    assert_eq!(v["aleph_gradient"].as_array().unwrap().len(), 3);
    assert_eq!(v["hessian"].as_array().unwrap().len(), 3);
    // The spatial arm with a negative leading value (allow_hyphen_values).
    let v = json(&[
        "torque",
        "paper-spatial",
        "--q",
        "-0.3,-0.7,1.1,0.4",
        "--failed-joint",
        "1",
        "--json",
    ]);
    assert_eq!(v["task"], "position");
    assert_eq!(v["aleph_gradient"].as_array().unwrap().len(), 4);
}

#[test]
fn torque_errors_exit_with_code_2() {
    for args in [
        &["torque", "paper-planar", "--q", "0,1"][..],
        &["torque", "paper-planar", "--q", "0,1,2,3"],
        &[
            "torque",
            "paper-planar",
            "--q",
            "0,1,2",
            "--failed-joint",
            "4",
        ],
        &[
            "torque",
            "paper-planar",
            "--q",
            "0,1,2",
            "--failed-joint",
            "0",
        ],
        &["torque", "paper-planar", "--q", "0,nan,2"],
        &["torque", "paper-planar", "--q", "0,x,2"],
        &["torque", "paper-planar"],
    ] {
        let out = freeswing(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty());
        assert!(!out.stderr.is_empty());
    }
    let err =
        String::from_utf8(freeswing(&["torque", "paper-planar", "--q", "0,1"]).stderr).unwrap();
    assert!(err.contains("expected 3 joint values, got 2"), "{err}");
    let err = String::from_utf8(
        freeswing(&[
            "torque",
            "paper-planar",
            "--q",
            "0,1,2",
            "--failed-joint",
            "4",
        ])
        .stderr,
    )
    .unwrap();
    assert!(err.contains("joint number 4 is out of range"), "{err}");
}

#[test]
fn torque_text_output() {
    let out = freeswing(&[
        "torque",
        "paper-spatial",
        "--q",
        "0,0,0,0",
        "--failed-joint",
        "2",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("neutral (axis along gravity)"), "{text}");
}
