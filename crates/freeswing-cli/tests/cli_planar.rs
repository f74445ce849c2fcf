//! `freeswing solve`, `map` and `draw` end to end.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;
use common::*;

#[test]
fn solve_json_contract() {
    let out = freeswing(&[
        "solve",
        "paper-planar",
        "--failed-joint",
        "2",
        "--at",
        "0.41,-1.01",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["failed_joint"], 2);
    assert_eq!(v["point"], serde_json::json!([0.41, -1.01]));
    assert_eq!(v["method"], "polyroot");
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.iter().filter(|s| s["stable"] == true).count(), 2);
    for s in sols {
        assert_eq!(s["q"].as_array().unwrap().len(), 3);
        assert!(s["residual"].as_f64().unwrap() < 1e-9);
        for q in s["q"].as_array().unwrap() {
            let q = q.as_f64().unwrap();
            assert!((-std::f64::consts::PI..std::f64::consts::PI).contains(&q));
        }
    }
    let text = String::from_utf8(
        freeswing(&[
            "solve",
            "paper-planar",
            "--failed-joint",
            "2",
            "--at",
            "0.41,-1.01",
        ])
        .stdout,
    )
    .unwrap();
    assert!(text.contains("stable"), "{text}");
}

#[test]
fn solve_refuses_what_it_cannot_take() {
    // A spatial point needs three coordinates.
    let out = freeswing(&[
        "solve",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--at",
        "0.9,-2.6",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = freeswing(&[
        "solve",
        "paper-planar",
        "--failed-joint",
        "4",
        "--at",
        "1,1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let out = freeswing(&[
        "solve",
        "paper-planar",
        "--failed-joint",
        "1",
        "--at",
        "1,1,1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    // A spring on the failed joint: the numeric solver takes over.
    let out = freeswing(&[
        "solve",
        "paper-planar-spring",
        "--failed-joint",
        "2",
        "--at",
        "1,1",
        "--json",
    ]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["method"], "numeric");
}

#[test]
fn map_json_contract_and_pictures() {
    let json = tmp("cli", "map.json");
    let svg = tmp("cli", "map.svg");
    let out = freeswing(&[
        "map",
        "paper-planar",
        "--failed-joint",
        "2",
        "--grid",
        "40",
        "--json",
        json.to_str().unwrap(),
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["grid"]["n"], 40);
    assert_eq!(v["grid"]["cells"], "centers");
    let extent: Vec<f64> = serde_json::from_value(v["grid"]["extent"].clone()).unwrap();
    assert!((extent[0] + 3.06).abs() < 1e-12 && (extent[3] - 3.06).abs() < 1e-12);
    let stable: Vec<Vec<u8>> = serde_json::from_value(v["stable_counts"].clone()).unwrap();
    let all: Vec<Vec<u8>> = serde_json::from_value(v["all_counts"].clone()).unwrap();
    assert_eq!(stable.len(), 40);
    assert!(stable.iter().all(|r| r.len() == 40));
    // Figure 3: stable counts 0, 2 and 4 only, and never more stable than all.
    assert!(stable.iter().flatten().all(|c| [0, 2, 4].contains(c)));
    for (rs, ra) in stable.iter().zip(&all) {
        assert!(rs.iter().zip(ra).all(|(s, a)| s <= a));
    }
    // Rows run bottom to top: the arm hangs, so the stable workspace reaches y = -3 but not y = +3.
    let bottom: usize = stable[1].iter().map(|c| *c as usize).sum();
    let top: usize = stable[38].iter().map(|c| *c as usize).sum();
    assert!(bottom > 0 && top == 0, "bottom {bottom}, top {top}");
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<svg") && svg_text.contains("<rect"));
    let png = tmp("cli", "map.png");
    let out = freeswing(&[
        "map",
        "paper-planar",
        "--failed-joint",
        "1",
        "--grid",
        "30",
        "--out",
        png.to_str().unwrap(),
        "--counts",
        "all",
    ]);
    assert!(out.status.success());
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    // JSON on stdout.
    let out = freeswing(&[
        "map",
        "paper-planar",
        "--failed-joint",
        "3",
        "--grid",
        "10",
        "--extent",
        "-1,1,-2,0",
        "--json",
        "-",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        v["grid"]["extent"],
        serde_json::json!([-1.0, 1.0, -2.0, 0.0])
    );
}

#[test]
fn map_errors() {
    for args in [
        &["map", "paper-spatial", "--failed-joint", "1"][..],
        &["map", "paper-planar", "--failed-joint", "1", "--grid", "0"],
        &[
            "map",
            "paper-planar",
            "--failed-joint",
            "1",
            "--extent",
            "1,0,0,1",
        ],
        &[
            "map",
            "paper-planar",
            "--failed-joint",
            "1",
            "--extent",
            "1,2,3",
        ],
        &[
            "map",
            "paper-planar",
            "--failed-joint",
            "1",
            "--out",
            "map.jpg",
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
fn draw_writes_pictures() {
    let svg = tmp("cli", "draw.svg");
    let out = freeswing(&[
        "draw",
        "paper-planar",
        "--q",
        "0,-pi/2,0",
        "--q",
        "0.5,-2.5,1",
        "--failed-joint",
        "2",
        "--at",
        "1,-2",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.matches("<polyline").count() >= 2);
    let out = freeswing(&[
        "draw",
        "paper-planar",
        "--q",
        "0,1",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
}
