//! Gravity torques `g` and their Jacobian `dg/dq` of real URDF arms against Pinocchio 4.1.0
//! (`fixtures/reference/urdf-gravity.json`): every value to 1e-9 relative or 1e-12 absolute, for
//! the joints of the chain, with the branch joints (fingers) at the reference's values. The
//! Hessians (Pinocchio's by finite differences of its analytic derivative, error about 1e-10) to
//! a tolerance set by that error estimate.

use freeswing_gravity::GravityWorkspace;
use freeswing_model::{UrdfOptions, load_urdf_file};
use serde_json::Value;
use std::path::PathBuf;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn reference() -> Value {
    let text = std::fs::read_to_string(fixtures().join("reference/urdf-gravity.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn close(ours: f64, theirs: f64, rel: f64, abs: f64) -> bool {
    (ours - theirs).abs() <= abs.max(rel * theirs.abs())
}

fn check_robot(key: &str, tip: Option<&str>) {
    let r = reference();
    assert_eq!(r["gravity"], serde_json::json!([0.0, 0.0, -9.81]));
    let robot = &r["robots"][key];
    let path = fixtures()
        .join("reference")
        .join(robot["urdf"].as_str().unwrap());
    let names: Vec<String> = robot["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    let configs = robot["configs"].as_array().unwrap();
    assert_eq!(configs.len(), 20);
    let hessian_err = f(&robot["error_levels"]["hessian_fd_error_est"]);
    let mut checked = 0;
    for config in configs {
        let theta: Vec<f64> = config["theta"].as_array().unwrap().iter().map(f).collect();
        // Joints not on the chain take the reference's values as branch values.
        let probe = load_urdf_file(
            &path,
            &UrdfOptions {
                tip: tip.map(String::from),
                ..Default::default()
            },
        )
        .unwrap();
        let branch_q: Vec<(String, f64)> = names
            .iter()
            .zip(&theta)
            .filter(|(n, _)| !probe.joint_names.contains(n))
            .map(|(n, v)| (n.clone(), *v))
            .collect();
        let arm = load_urdf_file(
            &path,
            &UrdfOptions {
                tip: tip.map(String::from),
                branch_q,
                gravity: None,
                freeze_mimic: false,
            },
        )
        .unwrap();
        // Reference index of each chain joint.
        let idx: Vec<usize> = arm
            .joint_names
            .iter()
            .map(|n| names.iter().position(|m| m == n).unwrap())
            .collect();
        let q: Vec<f64> = idx.iter().map(|&i| theta[i]).collect();
        let mut ws = GravityWorkspace::new(&arm.chain);
        ws.update(&q).unwrap();
        let grad = ws.g_gradient();
        let hessians = ws.g_hessians();
        for (a, &ia) in idx.iter().enumerate() {
            let g_ref = f(&config["g"][ia]);
            assert!(
                close(ws.g()[a], g_ref, 1e-9, 1e-12),
                "{key} g[{}]: {} vs pinocchio {}",
                names[ia],
                ws.g()[a],
                g_ref
            );
            for (b, &ib) in idx.iter().enumerate() {
                let d_ref = f(&config["dg_dq"][ia][ib]);
                assert!(
                    close(grad[(a, b)], d_ref, 1e-9, 1e-12),
                    "{key} dg[{}]/dq[{}]: {} vs pinocchio {}",
                    names[ia],
                    names[ib],
                    grad[(a, b)],
                    d_ref
                );
                for (c, &ic) in idx.iter().enumerate() {
                    let h_ref = f(&config["hessian"][ia][ib][ic]);
                    assert!(
                        close(hessians[a][(b, c)], h_ref, 1e-7, 10.0 * hessian_err + 1e-9),
                        "{key} d2g[{}]/dq[{}]dq[{}]: {} vs pinocchio {}",
                        names[ia],
                        names[ib],
                        names[ic],
                        hessians[a][(b, c)],
                        h_ref
                    );
                }
            }
        }
        checked += 1;
    }
    assert_eq!(checked, 20);
}

#[test]
fn franka_panda_matches_pinocchio() {
    check_robot("franka_panda", Some("panda_hand_tcp"));
}

#[test]
fn kuka_iiwa_matches_pinocchio() {
    check_robot("kuka_iiwa", None);
}

#[test]
fn ur5_matches_pinocchio() {
    check_robot("ur5", Some("tool0"));
}

#[test]
fn kinova_matches_pinocchio() {
    check_robot("kinova", Some("j2s6s200_end_effector"));
}

#[test]
fn sign_anchor_matches_pinocchio() {
    // One link of unit mass at x = 1 on a joint about +y, under gravity -z: gravity's own torque
    // about +y is +9.81 N m, the holding torque g is its negative.
    let r = reference();
    let anchor = &r["sign_anchor"];
    let arm = freeswing_model::parse_urdf(
        anchor["urdf_xml"].as_str().unwrap(),
        "anchor",
        &UrdfOptions::default(),
    )
    .unwrap();
    let mut ws = GravityWorkspace::new(&arm.chain);
    ws.update(&[0.0]).unwrap();
    assert!(
        close(ws.g()[0], f(&anchor["g"][0]), 1e-12, 1e-12),
        "{}",
        ws.g()[0]
    );
}

#[test]
fn a_wrong_model_is_caught() {
    // The comparison is not vacuous: the iiwa's first reference configuration under a slightly
    // different gravity does not match.
    let r = reference();
    let robot = &r["robots"]["kuka_iiwa"];
    let path = fixtures()
        .join("reference")
        .join(robot["urdf"].as_str().unwrap());
    let theta: Vec<f64> = robot["configs"][0]["theta"]
        .as_array()
        .unwrap()
        .iter()
        .map(f)
        .collect();
    let arm = load_urdf_file(
        &path,
        &UrdfOptions {
            gravity: Some(freeswing_model::Vec3::new(0.0, 0.0, -9.80)),
            ..Default::default()
        },
    )
    .unwrap();
    let mut ws = GravityWorkspace::new(&arm.chain);
    ws.update(&theta).unwrap();
    let mismatches = (0..7)
        .filter(|&i| !close(ws.g()[i], f(&robot["configs"][0]["g"][i]), 1e-9, 1e-12))
        .count();
    assert!(mismatches >= 5, "{mismatches}");
}
