//! `freeswing trace` and the numeric `solve` end to end.

use crate::common::*;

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

/// `freeswing solve paper-spatial --failed-joint K --at AT --json EXTRA...`'s document.
fn spatial_solve(joint: &str, at: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "solve",
        "paper-spatial",
        "--failed-joint",
        joint,
        "--at",
        at,
        "--json",
    ];
    args.extend_from_slice(extra);
    json_of(&args)
}

/// The same configurations, in the same order, each angle within `tol`.
fn same_poses(a: &[Vec<f64>], b: &[Vec<f64>], tol: f64) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (p, q) in a.iter().zip(b) {
        assert!(
            p.iter().zip(q).all(|(x, y)| (x - y).abs() < tol),
            "{p:?} vs {q:?}"
        );
    }
}

/// A solve document's configurations, sorted.
fn poses(v: &serde_json::Value) -> Vec<Vec<f64>> {
    let mut qs: Vec<Vec<f64>> = v["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            s["q"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect();
    qs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    qs
}

#[test]
fn homotopy_and_numeric_solves_for_arms_the_polynomial_cannot_take() {
    let solve = |extra: &[&str]| spatial_solve("1", "0.9,-2.6,1.0", extra);
    let configurations = |v: &serde_json::Value| {
        let sols = v["solutions"].as_array().unwrap();
        assert!(
            sols.iter()
                .all(|s| s["stable"] == true && s["q"].as_array().unwrap().len() == 4)
        );
        poses(v)
    };
    // Figure 10's point: homotopy by default, complete; the numeric solver agrees.
    let h = solve(&[]);
    assert_eq!(h["method"], "homotopy");
    assert_eq!(h["complete"], true);
    assert_eq!(h["uncertain_paths"], 0);
    assert!(h["paths"].as_u64().unwrap() > 0);
    assert_eq!(h["starts"], serde_json::Value::Null);
    let n = solve(&["--numeric"]);
    assert_eq!(n["method"], "numeric");
    assert_eq!(n["complete"], false);
    assert_eq!(n["starts"], 200);
    let (hq, nq) = (configurations(&h), configurations(&n));
    assert_eq!(hq.len(), 2);
    same_poses(&hq, &nq, 1e-8);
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
        json_of(&args)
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

#[test]
fn batch_solve_answers_each_point_as_a_single_solve_would() {
    let file = tmp("batch", "points.txt");
    std::fs::write(
        &file,
        "# three points of Figure 9's slice\n0.9,-2.6,1.0\n\n 0.2, 1.5, 1.0\n-0.5,0.5,1.0\n",
    )
    .unwrap();
    // By default (homotopy) and with --intervals: each result is the single solve's document.
    for (extra, method) in [(None, "homotopy"), (Some("--intervals"), "intervals")] {
        let mut args = vec![
            "solve",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--points",
            file.to_str().unwrap(),
            "--json",
        ];
        args.extend(extra);
        let batch = json_of(&args);
        assert_eq!(batch["method"], method);
        let results = batch["results"].as_array().unwrap();
        assert_eq!(results.len(), 3);
        for (r, at) in results
            .iter()
            .zip(["0.9,-2.6,1.0", "0.2,1.5,1.0", "-0.5,0.5,1.0"])
        {
            let mut v = spatial_solve("1", at, &extra.into_iter().collect::<Vec<_>>());
            v.as_object_mut().unwrap().remove("schema");
            assert_eq!(r, &v, "point {at}");
            assert_eq!(r["method"], method, "point {at}");
        }
        assert_eq!(
            batch["complete"],
            results.iter().all(|r| r["complete"] == true)
        );
    }
    // Refused with the line named: a point of the wrong size, a bad number, no point at all,
    // both --at and --points.
    for (text, needle) in [
        ("0.9,-2.6,1.0\n1,2\n", "line 2"),
        ("0.9,-2.6,x\n", "line 1"),
        ("# nothing\n\n", "holds no point"),
    ] {
        std::fs::write(&file, text).unwrap();
        let out = freeswing(&[
            "solve",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--points",
            file.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{needle:?} not in {err}");
    }
    let out = freeswing(&[
        "solve",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--points",
        file.to_str().unwrap(),
        "--at",
        "1,1,1",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn solve_by_the_interval_search_first() {
    let solve = |extra: &[&str]| spatial_solve("2", "1.2,0.4,0.9", extra);
    let i = solve(&["--intervals"]);
    assert_eq!(i["method"], "intervals");
    assert_eq!(i["complete"], true);
    assert!(i["boxes"].as_u64().unwrap() > 0);
    assert_eq!(i["paths"], serde_json::Value::Null);
    let h = solve(&[]);
    assert_eq!(h["method"], "homotopy");
    assert_eq!(h["boxes"], serde_json::Value::Null);
    for key in ["n_all", "n_stable", "n_neutral"] {
        assert_eq!(i[key], h[key], "{key}");
    }
    assert_eq!(i["n_all"], 6);
    same_poses(&poses(&i), &poses(&h), 1e-9);
    // The table says which method ran; two methods at once are refused.
    let table = |extra: &[&str]| {
        let mut args = vec![
            "solve",
            "paper-spatial",
            "--failed-joint",
            "2",
            "--at",
            "1.2,0.4,0.9",
            "--intervals",
        ];
        args.extend_from_slice(extra);
        freeswing(&args)
    };
    assert!(String::from_utf8_lossy(&table(&[]).stdout).contains("interval search"));
    assert_eq!(table(&["--numeric"]).status.code(), Some(2));
}
