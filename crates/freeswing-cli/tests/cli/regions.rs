//! `freeswing regions` end to end.

use crate::common::*;

#[test]
fn regions_json_contract_for_figure_9() {
    let out = freeswing(&[
        "regions",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--plane",
        "z=1",
        "--json",
        "-",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let regions = v["regions"].as_array().unwrap();
    assert_eq!(regions.len(), 16);
    assert_eq!(regions[0]["label"], "a");
    for r in regions {
        assert!(r["all"].is_u64() && r["stable"].is_u64() && r["area"].is_f64());
        assert_eq!(r["sample"].as_array().unwrap().len(), 3);
        assert_eq!(r["certain"], true);
    }
    let pairs = v["equal_neighbours"].as_array().unwrap();
    assert_eq!(pairs.len(), 2);
    assert_eq!(pairs[0].as_array().unwrap().len(), 2);
    let merged = freeswing(&[
        "regions",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--plane",
        "z=1",
        "--merge-equal",
        "--json",
        "-",
    ]);
    let m: serde_json::Value = serde_json::from_slice(&merged.stdout).unwrap();
    assert_eq!(m["regions"].as_array().unwrap().len(), 14);
}

#[test]
fn regions_of_a_planar_arm_with_a_picture() {
    let path = std::env::temp_dir().join(format!("freeswing-regions-{}.svg", std::process::id()));
    let out = freeswing(&[
        "regions",
        "paper-planar",
        "--failed-joint",
        "2",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("polyroot"), "{text}");
    assert!(std::fs::read_to_string(&path).unwrap().contains("<polygon"));
    let out = freeswing(&["regions", "paper-spatial", "--failed-joint", "1"]);
    assert_eq!(out.status.code(), Some(2));
}
