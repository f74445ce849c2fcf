//! `freeswing solve`, `map` and `draw` end to end.

use crate::common::*;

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

/// Joint limits from the command line: rests on a stop in `solve` (JSON and table), every
/// command taking `--ignore-limits`, a locked failed joint refused with exit 2.
#[test]
fn limits_and_stops_on_the_command_line() {
    // (sqrt 2, -1) is reached with joint 2 on its lower stop (-pi/2).
    let at = "1.41421356237,-1";
    let v = json_of(&[
        "solve",
        "paper-planar-limited",
        "--failed-joint",
        "2",
        "--at",
        at,
        "--json",
    ]);
    assert_eq!(v["limits"], true);
    let sols = v["solutions"].as_array().unwrap();
    let on_stop: Vec<_> = sols.iter().filter(|s| s["rest"] == "lower_stop").collect();
    assert!(!on_stop.is_empty(), "{v}");
    for s in &on_stop {
        assert_eq!(s["q"][1].as_f64().unwrap(), -std::f64::consts::FRAC_PI_2);
        assert!(s["torque"].as_f64().unwrap() > 0.0);
        assert_eq!(s["stable"], true);
    }
    assert_eq!(v["n_on_stop"].as_u64().unwrap() as usize, on_stop.len());
    for s in sols {
        assert_eq!(s["within_limits"], true);
        assert!(["free", "lower_stop", "upper_stop"].contains(&s["rest"].as_str().unwrap()));
    }
    let table = freeswing(&[
        "solve",
        "paper-planar-limited",
        "--failed-joint",
        "2",
        "--at",
        at,
    ]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("within the joint limits"), "{text}");
    assert!(text.contains("on the lower stop"), "{text}");
    // The paper's model: no stop rests.
    let w = json_of(&[
        "solve",
        "paper-planar-limited",
        "--ignore-limits",
        "--failed-joint",
        "2",
        "--at",
        at,
        "--json",
    ]);
    assert_eq!(w["limits"], false);
    assert!(
        w["solutions"]
            .as_array()
            .unwrap()
            .iter()
            .all(|s| s["rest"] == "free")
    );
    // Every command takes --ignore-limits.
    for args in [
        &["info", "paper-planar-limited"][..],
        &[
            "torque",
            "paper-planar-limited",
            "--q",
            "0,0,0",
            "--failed-joint",
            "2",
        ],
        &[
            "map",
            "paper-planar-limited",
            "--failed-joint",
            "2",
            "--grid",
            "20",
            "--quiet",
        ],
        &[
            "trace",
            "paper-planar-limited",
            "--failed-joint",
            "2",
            "--quiet",
        ],
        &[
            "regions",
            "paper-planar-limited",
            "--failed-joint",
            "2",
            "--quiet",
        ],
    ] {
        let mut a: Vec<&str> = args.to_vec();
        a.push("--ignore-limits");
        let out = freeswing(&a);
        assert!(
            out.status.success(),
            "{a:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // Trace JSON names the new kinds, with rest, held joint and ends.
    let tv = json_of(&[
        "trace",
        "paper-planar-limited",
        "--failed-joint",
        "2",
        "--quiet",
        "--json",
    ]);
    let kinds: Vec<&str> = tv["curves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["kind"].as_str().unwrap())
        .collect();
    for k in ["fold", "joint_limit", "stop", "stop_limit", "release"] {
        assert!(kinds.contains(&k), "{kinds:?}");
    }
    for c in tv["curves"].as_array().unwrap() {
        assert_eq!(c["ends"].as_array().unwrap().len(), 2);
        match c["kind"].as_str().unwrap() {
            "stop" | "stop_limit" => assert!(c["alpha"].is_null() && c["rest"] != "free"),
            "joint_limit" => assert!(c["at_limit"]["joint"].is_u64()),
            _ => {}
        }
    }
    // A locked failed joint: exit 2 and a message.
    let dir = tmp("locked", "x");
    let path = dir.with_file_name("locked.toml");
    // The paper's arm with joint 2's limits both 0.3.
    let text = std::fs::read_to_string(fixture("../crates/freeswing-model/arms/paper-planar.toml"))
        .unwrap()
        .replace(
        "joint = \"revolute\"\ndh = { a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n\n[[links]]\njoint = \"revolute\"\ndh = { a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n",
        "joint = \"revolute\"\ndh = { a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n\n[[links]]\njoint = \"revolute\"\ndh = { a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\nlimits = [0.3, 0.3]\n",
    );
    assert!(text.contains("limits = [0.3, 0.3]"));
    std::fs::write(&path, text).unwrap();
    let p = path.to_str().unwrap();
    let locked = freeswing(&["solve", p, "--failed-joint", "2", "--at", "1,1"]);
    assert_eq!(locked.status.code(), Some(2));
    let err = String::from_utf8_lossy(&locked.stderr);
    assert!(err.contains("locked"), "{err}");
    let fine = freeswing(&[
        "solve",
        p,
        "--failed-joint",
        "2",
        "--at",
        "1,1",
        "--ignore-limits",
    ]);
    assert!(
        fine.status.success(),
        "{}",
        String::from_utf8_lossy(&fine.stderr)
    );
}

/// A redundant arm's rests form a family: `solve` answers reachability with witnesses, and no
/// counts; an arm with isolated rests keeps its counts.
#[test]
fn families_are_answered_with_reachability() {
    let panda = fixture("urdf/franka_panda/panda.urdf");
    let v = json_of(&[
        "solve",
        &panda,
        "--tip",
        "panda_hand_tcp",
        "--failed-joint",
        "4",
        "--at",
        "0.5,0,0.4",
        "--json",
    ]);
    assert_eq!(v["family"], true);
    assert_eq!(v["family_dimension"], 3);
    assert_eq!(v["reachable"], "stable");
    assert!(v["n_all"].is_null() && v["n_stable"].is_null());
    let w = v["solutions"].as_array().unwrap();
    assert!(!w.is_empty() && w.len() <= 5);
    assert_eq!(w[0]["stable"], true);
    let planar = json_of(&[
        "solve",
        "paper-planar",
        "--failed-joint",
        "2",
        "--at",
        "0.41,-1.01",
        "--json",
    ]);
    assert_eq!(planar["family"], false);
    assert_eq!(planar["family_dimension"], 0);
    assert_eq!(planar["n_stable"], 2);
    let spatial = json_of(&[
        "solve",
        "paper-spatial",
        "--failed-joint",
        "1",
        "--at",
        "1,1,1",
        "--json",
    ]);
    assert_eq!(spatial["family"], false);
    assert!(spatial["n_all"].as_u64().unwrap() >= 1);
    // The Panda cut at link 4 has four joints for three task rows (not redundant by count), but
    // its tip lies on joint 4's axis, so its task Jacobian is deficient everywhere: a family.
    let cut = json_of(&[
        "solve",
        &panda,
        "--tip",
        "panda_link4",
        "--failed-joint",
        "3",
        "--at",
        "0.20767654060535556,0.0813983710181253,0.5715519014340228",
        "--json",
    ]);
    assert_eq!(cut["redundant"], false);
    assert_eq!(cut["family"], true, "{cut}");
    assert!(cut["family_dimension"].as_u64().unwrap() >= 1);
}

/// docs/failure-modes.md: a joint locked at a value on `solve`, `map`, `trace` and `regions` (the
/// locked arm's configurations, held as on a stop that never lets go; the planar arm's elbow
/// locked at A leaves links of 1 and L = 2|cos(A/2)|: two configurations inside their annulus,
/// its two circles the boundary, its regions the inner disc and the annulus of area 4 pi L), and
/// the sweeps the pointwise methods refuse.
#[test]
fn a_locked_joint_on_solve_map_trace_and_regions() {
    let s = json_of(&[
        "solve",
        "paper-planar",
        "--failed-joint",
        "3",
        "--failure",
        "locked=0",
        "--at",
        "2,0.5",
        "--json",
        "-",
    ]);
    assert_eq!(s["failure"]["mode"], "locked");
    assert_eq!(s["failure"]["angle"], 0.0);
    assert_eq!(s["complete"], true);
    assert_eq!(s["n_all"], 2);
    assert_eq!(s["n_stable"], 2);
    for c in s["solutions"].as_array().unwrap() {
        assert_eq!(c["q"][2], 0.0);
        assert_eq!(c["rest"], "locked");
        assert!(c["residual"].as_f64().unwrap() < 1e-9);
    }
    let free = json_of(&[
        "solve",
        "paper-planar",
        "--failed-joint",
        "2",
        "--at",
        "0.41,-1.01",
        "--json",
        "-",
    ]);
    assert_eq!(free["failure"]["mode"], "free");
    // The map's reached area against the annulus's 4 pi L, L = 2 cos(0.35).
    let l = 2.0 * 0.35f64.cos();
    let want = 4.0 * std::f64::consts::PI * l;
    let m = json_of(&[
        "map",
        "paper-planar",
        "--failed-joint",
        "3",
        "--failure",
        "locked=0.7",
        "--grid",
        "60",
        "--json",
        "-",
    ]);
    assert_eq!(m["failure"]["angle"], 0.7);
    assert_eq!(m["method"], "homotopy");
    assert_eq!(m["incomplete_cells"].as_array().unwrap().len(), 0);
    let e: Vec<f64> = m["grid"]["extent"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let cell = (e[1] - e[0]) * (e[3] - e[2]) / 3600.0;
    let h: Vec<u64> = m["all_histogram"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(
        h.len(),
        3,
        "counts 0 and 2 only (1 on the boundary circles): {h:?}"
    );
    let area = (h[1] + h[2]) as f64 * cell;
    assert!((area - want).abs() < 0.03 * want, "{area} against {want}");
    assert_eq!(m["stable_counts"], m["all_counts"]);
    // The boundary: the circles of radius 1 + L and 1 - L, traced with the joint held.
    let t = json_of(&[
        "trace",
        "paper-planar",
        "--failed-joint",
        "3",
        "--failure",
        "locked=0.7",
        "--json",
        "-",
    ]);
    assert_eq!(t["failure"]["angle"], 0.7);
    let curves = t["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 2, "{curves:?}");
    let mut radii: Vec<f64> = curves
        .iter()
        .map(|c| {
            assert_eq!(c["closed"], true);
            let r: Vec<f64> = c["points"]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| {
                    p["tip"][0]
                        .as_f64()
                        .unwrap()
                        .hypot(p["tip"][1].as_f64().unwrap())
                })
                .collect();
            let (lo, hi) = r
                .iter()
                .fold((f64::MAX, 0.0f64), |a, &v| (a.0.min(v), a.1.max(v)));
            assert!(hi - lo < 1e-6, "a circle: {lo} to {hi}");
            lo
        })
        .collect();
    radii.sort_by(f64::total_cmp);
    assert!(
        (radii[0] - (l - 1.0)).abs() < 1e-6 && (radii[1] - (l + 1.0)).abs() < 1e-6,
        "{radii:?}"
    );
    let r = json_of(&[
        "regions",
        "paper-planar",
        "--failed-joint",
        "3",
        "--failure",
        "locked=0.7",
        "--json",
        "-",
    ]);
    let regions = r["regions"].as_array().unwrap();
    let annulus = regions.iter().find(|g| g["all"] == 2).unwrap();
    assert_eq!(annulus["stable"], 2);
    assert_eq!(annulus["certain"], true);
    assert!((annulus["area"].as_f64().unwrap() - want).abs() < 1e-3 * want);
    let disc = regions.iter().find(|g| g["all"] == 0).unwrap();
    let inner = std::f64::consts::PI * (l - 1.0).powi(2);
    assert!((disc["area"].as_f64().unwrap() - inner).abs() < 1e-3 * inner);
    for (args, says) in [
        (
            vec![
                "regions",
                "paper-planar",
                "--failed-joint",
                "2",
                "--failure",
                "braked",
            ],
            "does not compute the braked failure mode",
        ),
        (
            vec![
                "solve",
                "paper-planar",
                "--failed-joint",
                "2",
                "--failure",
                "locked",
                "--at",
                "1,1",
            ],
            "one lock value",
        ),
        (
            vec![
                "trace",
                "paper-planar",
                "--failed-joint",
                "2",
                "--failure",
                "locked",
            ],
            "does not compute the locked failure mode",
        ),
    ] {
        let out = freeswing(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// `freeswing task` (docs/tasks.md): a targets file, the verdicts per joint, the probability, the
/// table, and bad rates refused with exit 2.
#[test]
fn a_task_study_of_the_planar_arm() {
    let file = tmp("task", "targets.txt");
    std::fs::write(
        &file,
        "# two targets and one out of reach\n0.41,-1.01\n\n1.5,1.5\n5,0\n",
    )
    .unwrap();
    let f = file.to_str().unwrap();
    let s = json_of(&[
        "task",
        "paper-planar",
        "--targets",
        f,
        "--rates",
        "0.1,0.2,0.3",
        "--json",
        "-",
    ]);
    let targets = s["targets"].as_array().unwrap();
    assert_eq!(targets.len(), 3);
    assert_eq!(targets[0]["joints"][1]["reachable"], "stable");
    assert_eq!(targets[2]["healthy"]["evidence"], "beyond_reach");
    assert_eq!(targets[2]["probability"], 0.0);
    // (0.41, -1.01): P = 0.4 h + the rates of the joints that keep it stably.
    let kept: f64 = targets[0]["joints"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|j| j["reachable"] == "stable")
        .map(|j| [0.1, 0.2, 0.3][j["joint"].as_u64().unwrap() as usize - 1])
        .sum();
    assert!((targets[0]["probability"].as_f64().unwrap() - (0.4 + kept)).abs() < 1e-12);
    assert_eq!(s["healthy_reached"], 2);
    let out = freeswing(&["task", "paper-planar", "--targets", f, "--joints", "2"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("3 targets, 2 reached by the healthy arm"),
        "{text}"
    );
    assert!(text.contains("worst: joint 2"), "{text}");
    // Base placement: from x = 3 the targets beyond the reach at the origin come within it.
    let poses = tmp("task", "poses.txt");
    std::fs::write(&poses, "0,0,0,0\n3,0,0,0\n").unwrap();
    let far = tmp("task", "far.txt");
    std::fs::write(&far, "4,0\n4.5,0.5\n").unwrap();
    let p = json_of(&[
        "task",
        "paper-planar",
        "--targets",
        far.to_str().unwrap(),
        "--base-poses",
        poses.to_str().unwrap(),
        "--json",
        "-",
    ]);
    assert_eq!(p["best"], 1);
    assert_eq!(p["ranking"][0], 1);
    assert_eq!(p["candidates"][0]["healthy_reached"], 0);
    assert_eq!(p["candidates"][1]["healthy_reached"], 2);
    assert_eq!(p["study"]["targets"][0]["point"][0], 4.0);
    // Mesh targets, thinned.
    let obj = tmp("task", "targets.obj");
    std::fs::write(&obj, "v 1 0.5 1\nv 1.2 0.3 0.9\nv 0.4 1 1.5\nf 1 2 3\n").unwrap();
    let m = json_of(&[
        "task",
        "paper-spatial",
        "--targets",
        obj.to_str().unwrap(),
        "--max-targets",
        "2",
        "--json",
        "-",
    ]);
    assert_eq!(m["targets"].as_array().unwrap().len(), 2);
    assert_eq!(m["targets"][0]["point"], serde_json::json!([1.0, 0.5, 1.0]));
    let tilted = tmp("task", "tilted.txt");
    std::fs::write(&tilted, "0,0,0,0,0.1,0\n").unwrap();
    for (extra, says) in [
        (vec!["--rates", "0.5,0.5,0.5"], "summing to at most 1"),
        (vec!["--joints", "4"], "each one of 1 to 3"),
        (
            vec!["--base-poses", tilted.to_str().unwrap()],
            "for a planar arm x, y and yaw only",
        ),
    ] {
        let mut args = vec!["task", "paper-planar", "--targets", f];
        args.extend(extra);
        let out = freeswing(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(says));
    }
}
