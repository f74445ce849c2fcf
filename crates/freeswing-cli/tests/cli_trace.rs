//! `freeswing trace` and the numeric `solve` end to end.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;
use common::*;

#[test]
fn trace_json_contract() {
    let out = freeswing(&[
        "trace",
        "paper-planar",
        "--failed-joint",
        "2",
        "--json",
        "-",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 4);
    for c in curves {
        assert_eq!(c["kind"], "fold");
        assert_eq!(c["closed"], true);
        assert_eq!(c["status"], "closed");
        assert!(c["starts"].as_u64().unwrap() >= 1);
        let p = &c["points"][0];
        assert_eq!(p["q"].as_array().unwrap().len(), 3);
        assert_eq!(p["tip"].as_array().unwrap().len(), 3);
        assert!(p["stable"].is_boolean());
    }
    // Deterministic for a seed.
    let again = freeswing(&[
        "trace",
        "paper-planar",
        "--failed-joint",
        "2",
        "--json",
        "-",
    ]);
    let w: serde_json::Value = serde_json::from_slice(&again.stdout).unwrap();
    assert_eq!(v["curves"], w["curves"]);
}

#[test]
fn trace_spatial_slice_partial_failure_and_pictures() {
    let png = tmp("trace", "fig9.png");
    let out = freeswing(&[
        "trace",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--plane",
        "z=1",
        "--out",
        png.to_str().unwrap(),
        "--json",
        "-",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let kinds: Vec<&str> = v["curves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["kind"].as_str().unwrap())
        .collect();
    assert!(
        kinds.contains(&"fold") && kinds.contains(&"stability"),
        "{kinds:?}"
    );
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
    let out = freeswing(&[
        "trace",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--plane",
        "0,0,2,2",
        "--torque-bound",
        "1.5",
        "--json",
        "-",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let alphas: Vec<f64> = v["curves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["alpha"].as_f64().unwrap())
        .collect();
    assert!(alphas.contains(&1.5) && alphas.contains(&-1.5));
    assert_eq!(v["plane"], serde_json::json!([0.0, 0.0, 1.0, 1.0]));
    let svg = tmp("trace", "fig6.svg");
    let out = freeswing(&[
        "trace",
        "paper-planar",
        "--failed-joint",
        "2",
        "--over-map",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<polyline"));
}

#[test]
fn trace_errors() {
    for args in [
        &["trace", "paper-spatial", "--failed-joint", "1"][..],
        &[
            "trace",
            "paper-planar",
            "--failed-joint",
            "1",
            "--plane",
            "z=1",
        ],
        &[
            "trace",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--plane",
            "w=1",
        ],
        &[
            "trace",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--plane",
            "0,0,0,1",
        ],
        &[
            "trace",
            "paper-spatial",
            "--failed-joint",
            "5",
            "--plane",
            "z=1",
        ],
        &[
            "trace",
            "paper-planar",
            "--failed-joint",
            "1",
            "--torque-bound",
            "-1",
        ],
        &[
            "trace",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--plane",
            "z=1",
            "--over-map",
            "--out",
            "x.svg",
        ],
    ] {
        let out = freeswing(args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn numeric_solve_for_arms_the_polynomial_cannot_take() {
    let out = freeswing(&[
        "solve",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--at",
        "0.9,-2.6,1.0",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["method"], "numeric");
    assert_eq!(v["starts"], 200);
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 2);
    assert!(
        sols.iter()
            .all(|s| s["stable"] == true && s["q"].as_array().unwrap().len() == 4)
    );
    let out = freeswing(&[
        "solve",
        "paper-planar-spring",
        "--failed-joint",
        "2",
        "--at",
        "1.5,0.5",
        "--starts",
        "50",
        "--seed",
        "7",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["method"], "numeric");
    assert_eq!(v["starts"], 50);
    let out = freeswing(&[
        "solve",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--at",
        "0.9,-2.6",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn trace_json_says_how_each_curve_was_found() {
    let arm = fixture("urdf/ur10/ur10_robot.urdf");
    let json = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec![
            "trace",
            arm.as_str(),
            "--tip",
            "tool0",
            "--failed-joint",
            "3",
            "--plane",
            "z=0.3",
            "--json",
            "-",
        ];
        args.extend_from_slice(extra);
        let out = freeswing(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let aimed = json(&[]);
    // tool0 lies on wrist 3's axis, as do the wrist masses: the tracer holds it, and says so.
    assert_eq!(
        aimed["held_joints"],
        serde_json::json!([{"joint": 6, "why": "inert"}])
    );
    let curves = aimed["curves"].as_array().unwrap();
    assert!(!curves.is_empty());
    let mut from_extremes = 0;
    for c in curves {
        let f = &c["found_by"];
        let sum: u64 = ["random", "extremes", "ends", "releases"]
            .iter()
            .map(|k| f[k].as_u64().unwrap())
            .sum();
        assert_eq!(sum, c["starts"].as_u64().unwrap(), "{f}");
        from_extremes += f["extremes"].as_u64().unwrap();
        assert!(c["at_limits"].is_array());
        assert_eq!(c["end_limits"].as_array().unwrap().len(), 2);
    }
    assert!(from_extremes > 0, "no curve found from an extreme");
    // --aimed 0: random starts only.
    let random = json(&["--aimed", "0"]);
    for c in random["curves"].as_array().unwrap() {
        assert_eq!(c["found_by"]["extremes"], 0);
    }
}
