//! `freeswing workspace` end to end: the JSON contract, the NumPy file, bad input.

use crate::common::*;

#[test]
fn workspace_json_and_npy_agree() {
    let npy = tmp("workspace", "labels.npy");
    let npy_arg = npy.display().to_string();
    let v = json_of(&[
        "workspace",
        "paper-spatial",
        "--failed-joint",
        "4",
        "--resolution",
        "0.3",
        "--json",
        "-",
        "--npy",
        &npy_arg,
    ]);
    assert_eq!(v["schema"], "freeswing/2");
    assert_eq!(v["failed_joint"], 4);
    assert_eq!(v["unit"], "m^3");
    let dims: Vec<u64> = v["grid"]["dims"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d.as_u64().unwrap())
        .collect();
    let cells: u64 = dims.iter().product();
    // The run lengths cover the grid, and their stable cells are the JSON's count.
    let rle = v["failed_fill"]["labels_rle"].as_array().unwrap();
    let total: u64 = rle.iter().map(|p| p[1].as_u64().unwrap()).sum();
    assert_eq!(total, cells);
    let stable_cells: u64 = rle
        .iter()
        .filter(|p| p[0] == 3)
        .map(|p| p[1].as_u64().unwrap())
        .sum();
    assert_eq!(stable_cells, v["stable"]["cells"].as_u64().unwrap());
    let (stable, reach, healthy) = (
        v["stable"]["estimate"].as_f64().unwrap(),
        v["reachable"]["estimate"].as_f64().unwrap(),
        v["healthy"]["estimate"].as_f64().unwrap(),
    );
    assert!(0.0 < stable && stable <= reach && reach <= healthy * 1.05);
    assert!((v["retained"].as_f64().unwrap() - stable / healthy).abs() < 1e-12);
    assert!(v["failed_fill"]["rounds"].as_array().unwrap().len() >= 2);
    // The .npy: header, then one byte per cell in the same order as the run lengths.
    let bytes = std::fs::read(&npy).unwrap();
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
    let len = usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
    let header = std::str::from_utf8(&bytes[10..10 + len]).unwrap();
    assert!(
        header.contains(&format!("'shape': ({}, {}, {})", dims[2], dims[1], dims[0])),
        "{header}"
    );
    let data = &bytes[10 + len..];
    assert_eq!(data.len() as u64, cells);
    let mut at = 0usize;
    for p in rle {
        let (label, run) = (
            p[0].as_u64().unwrap() as u8,
            p[1].as_u64().unwrap() as usize,
        );
        assert!(data[at..at + run].iter().all(|&b| b == label));
        at += run;
    }
}

#[test]
fn workspace_table_names_the_measures_and_pictures_are_written() {
    let png = tmp("workspace", "sections.png");
    let svg = tmp("workspace", "sections.svg");
    let out = freeswing(&[
        "workspace",
        "paper-spatial",
        "--failed-joint",
        "4",
        "--resolution",
        "0.4",
        "--out",
        png.to_str().unwrap(),
        "--at",
        "0,0.5,0",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let out = freeswing(&[
        "workspace",
        "paper-planar",
        "--failed-joint",
        "2",
        "--resolution",
        "0.1",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg") && text.contains("after the failure"),
        "{}",
        &text[..200]
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in ["m^2", "healthy arm", "stably reachable", "converged"] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
}

#[test]
fn bad_workspace_input_exits_2_with_a_message() {
    for (args, needle) in [
        (vec!["--resolution", "0"], "resolution"),
        (vec!["--resolution", "1e-5"], "cells"),
        (vec!["--bounds", "0,1,0,1"], "--bounds"),
        (vec!["--rounds", "0"], "rounds"),
        (vec!["--samples", "0"], "samples"),
    ] {
        let mut all = vec!["workspace", "paper-spatial", "--failed-joint", "4"];
        all.extend(args.iter().copied());
        let out = freeswing(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{all:?}: {err}");
    }
}

#[test]
fn a_torque_bound_enlarges_the_stable_area() {
    let area = |extra: &[&str]| {
        let mut args = vec![
            "workspace",
            "paper-planar",
            "--failed-joint",
            "2",
            "--resolution",
            "0.1",
            "--json",
        ];
        args.extend_from_slice(extra);
        json_of(&args)["stable"]["estimate"].as_f64().unwrap()
    };
    let (free, held) = (area(&[]), area(&["--torque-bound", "2"]));
    assert!(held > free * 1.2, "{held} vs {free}");
}

fn run_ok(args: &[&str]) {
    let out = freeswing(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn refused(args: &[&str], needle: &str) {
    let out = freeswing(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
}

/// `workspace --shard I/N` parts merged (named in any order) give the unsharded run's JSON (all
/// but its own `seconds`) and its NumPy file byte for byte; broken sets are refused.
#[test]
fn four_workspace_shards_merge_into_the_unsharded_workspace() {
    let common = [
        "workspace",
        "paper-spatial",
        "--failed-joint",
        "4",
        "--resolution",
        "0.3",
        "--samples",
        "20000",
        "--rounds",
        "3",
        "--quiet",
    ];
    let path = |name: &str| tmp("workspace-shards", name).display().to_string();
    let (whole, whole_npy) = (path("whole.json"), path("whole.npy"));
    let mut args = common.to_vec();
    args.extend(["--json", &whole, "--npy", &whole_npy]);
    run_ok(&args);
    let parts: Vec<String> = (1..=4).map(|i| path(&format!("part{i}.json"))).collect();
    for (i, p) in parts.iter().enumerate() {
        let shard = format!("{}/4", i + 1);
        let mut args = common.to_vec();
        args.extend(["--shard", &shard, "--json", p]);
        run_ok(&args);
    }
    let (merged, merged_npy) = (path("merged.json"), path("merged.npy"));
    run_ok(&[
        "merge",
        &parts[3],
        &parts[1],
        &parts[0],
        &parts[2],
        "--json",
        &merged,
        "--npy",
        &merged_npy,
        "--quiet",
    ]);
    let read = |p: &str| -> serde_json::Value {
        let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap();
        assert!(v["seconds"].as_f64().unwrap() >= 0.0);
        v.as_object_mut().unwrap().remove("seconds");
        v
    };
    assert_eq!(read(&whole), read(&merged), "merged and unsharded differ");
    assert_eq!(
        std::fs::read(&whole_npy).unwrap(),
        std::fs::read(&merged_npy).unwrap()
    );

    // A part missing; a report's part among them; a part of other options; a tampered record.
    refused(&["merge", &parts[0], &parts[1], &parts[2]], "3 of 4");
    let report_part = path("report-part.json");
    run_ok(&[
        "report",
        "paper-spatial",
        "--resolution",
        "0.5",
        "--shard",
        "1/1",
        "--json",
        &report_part,
        "--quiet",
    ]);
    refused(&["merge", &parts[0], &report_part], "mix");
    let other = path("other.json");
    let mut args = common.to_vec();
    args[5] = "0.35";
    args.extend(["--shard", "2/4", "--json", &other]);
    run_ok(&args);
    refused(
        &["merge", &parts[0], &other, &parts[2], &parts[3]],
        "other options",
    );
    let mut v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&parts[1]).unwrap()).unwrap();
    v["failed"][0]["rests"][0] = serde_json::json!(99);
    let tampered = path("tampered.json");
    std::fs::write(&tampered, serde_json::to_vec(&v).unwrap()).unwrap();
    refused(
        &["merge", &parts[0], &tampered, &parts[2], &parts[3]],
        "has no",
    );
    // --shard needs a part file, and writes nothing else.
    let mut args = common.to_vec();
    args.extend(["--shard", "1/4"]);
    refused(&args, "--json FILE");
    let mut args = common.to_vec();
    args.extend(["--shard", "1/4", "--json", &other, "--npy", &whole_npy]);
    refused(&args, "--json FILE");
}

/// The merge loads the arm the parts recorded, or the file `--arm` names when it moved, which
/// must be the same arm.
#[test]
fn a_workspace_merge_finds_its_arm() {
    let dir = tmp("workspace-arm", "x").parent().unwrap().to_path_buf();
    let moved = dir.join("moved.toml");
    let original = std::fs::read_to_string(fixture("arms/planar-four.toml")).unwrap();
    std::fs::write(&moved, &original).unwrap();
    let part = dir.join("part.json").display().to_string();
    let moved_s = moved.display().to_string();
    run_ok(&[
        "workspace",
        &moved_s,
        "--failed-joint",
        "2",
        "--resolution",
        "0.1",
        "--rounds",
        "2",
        "--shard",
        "1/1",
        "--json",
        &part,
        "--quiet",
    ]);
    std::fs::remove_file(&moved).unwrap();
    refused(&["merge", &part], "moved.toml");
    let merged = dir.join("merged.json").display().to_string();
    let fixture_s = fixture("arms/planar-four.toml");
    run_ok(&[
        "merge", &part, "--arm", &fixture_s, "--json", &merged, "--quiet",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&merged).unwrap()).unwrap();
    assert_eq!(v["failed_joint"], 2);
    assert_eq!(v["unit"], "m^2");
    // Another arm under --arm is refused by its fingerprint.
    refused(&["merge", &part, "--arm", "paper-planar"], "another arm");
}

/// `--failure locked=A` (docs/failure-modes.md): the paper's planar arm with joint 3 locked
/// straight is a two-link arm of links 1 and 2, the annulus between radii 1 and 3 (8 pi); the
/// document says how the joint failed, and a lock holds its joint, so `stable` is `reachable`.
/// `--failure locked` sweeps lock values; bad modes and misplaced options exit 2 with a reason.
#[test]
fn locked_failure_modes_are_their_workspaces() {
    let v = json_of(&[
        "workspace",
        "paper-planar",
        "--failed-joint",
        "3",
        "--failure",
        "locked=0",
        "--resolution",
        "0.05",
        "--json",
        "-",
    ]);
    assert_eq!(v["failure"]["mode"], "locked");
    assert_eq!(v["failure"]["angle"], 0.0);
    let stable = v["stable"]["estimate"].as_f64().unwrap();
    let error = v["stable"]["error"].as_f64().unwrap();
    let exact = 8.0 * std::f64::consts::PI;
    assert!(
        (stable - exact).abs() <= error + 0.01 * exact,
        "{stable} +- {error}"
    );
    assert_eq!(v["stable"], v["reachable"]);
    assert_eq!(v["unstable_only"], 0.0);
    // A free-swinging run says so.
    let free = json_of(&[
        "workspace",
        "paper-planar",
        "--failed-joint",
        "3",
        "--resolution",
        "0.1",
        "--json",
        "-",
    ]);
    assert_eq!(free["failure"]["mode"], "free");
    assert!(free["failure"].get("angle").is_none());
    // Any lock value over joint 3's limits [-pi/2, pi/2] of the limited arm: a sweep.
    let any = json_of(&[
        "workspace",
        "paper-planar-limited",
        "--failed-joint",
        "3",
        "--failure",
        "locked",
        "--lock-values",
        "3",
        "--resolution",
        "0.1",
        "--json",
        "-",
    ]);
    assert_eq!(any["failure"]["values"], 3);
    // The picture says the joint is locked, with a legend of what that reaches (no stability).
    let svg = tmp("workspace", "locked.svg");
    let out = freeswing(&[
        "workspace",
        "paper-planar",
        "--failed-joint",
        "3",
        "--failure",
        "locked=0.5",
        "--resolution",
        "0.1",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    for needle in [
        "joint 3 locked at 0.5",
        "with the joint locked",
        "reachable with the joint locked",
        "reached by the healthy arm",
    ] {
        assert!(text.contains(needle), "{needle}");
    }
    assert!(!text.contains("stable rest"));
    for (args, says) in [
        (
            vec!["--failure", "locked", "--lock-values", "1"],
            "1 lock values",
        ),
        (vec!["--failure", "stuck"], "unknown failure mode"),
        (
            vec!["--lock-values", "3"],
            "goes with --failure locked or braked",
        ),
        (vec!["--failure", "locked=2"], "cannot be locked at 2"),
        (
            vec!["--failure", "locked=0", "--torque-bound", "1"],
            "torque bound",
        ),
    ] {
        let mut all = vec!["workspace", "paper-planar-limited", "--failed-joint", "3"];
        all.extend(args);
        let out = freeswing(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{all:?}: {err}");
    }
}
