//! `freeswing report`, its shards and `freeswing merge` end to end.

use crate::common::*;

const COARSE: [&str; 2] = ["--resolution", "0.3"];

fn report(extra: &[&str]) -> std::process::Output {
    let mut args = vec!["report", "paper-spatial"];
    args.extend_from_slice(&COARSE);
    args.extend_from_slice(extra);
    args.push("--quiet");
    freeswing(&args)
}

/// Four shards merged give the unsharded report's JSON byte for byte, whatever the order the
/// parts are named in; report.md and report.json land in --out.
#[test]
fn four_shards_merge_into_the_unsharded_report() {
    let whole = tmp("report", "whole.json");
    let dir = tmp("report", "out");
    let out = report(&[
        "--json",
        whole.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut parts = Vec::new();
    for i in 1..=4 {
        let p = tmp("report", &format!("part{i}.json"));
        let shard = format!("{i}/4");
        let out = report(&["--shard", &shard, "--json", p.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        parts.push(p.display().to_string());
    }
    let merged = tmp("report", "merged.json");
    let mut args = vec!["merge"];
    // Named out of order.
    args.extend([&parts[2], &parts[0], &parts[3], &parts[1]].map(String::as_str));
    args.extend(["--json", merged.to_str().unwrap()]);
    let out = freeswing(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (a, b) = (
        std::fs::read(&whole).unwrap(),
        std::fs::read(&merged).unwrap(),
    );
    assert_eq!(a, b, "merged and unsharded reports differ");
    assert_eq!(std::fs::read(dir.join("report.json")).unwrap(), a);
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("| 4 |") && md.contains("Worst: joint"), "{md}");
    for j in 1..=4 {
        let png = std::fs::read(dir.join(format!("joint-{j}.png"))).unwrap();
        assert_eq!(&png[..4], b"\x89PNG", "joint-{j}.png");
    }
    let bars = std::fs::read_to_string(dir.join("bars.svg")).unwrap();
    assert!(bars.contains("(worst)"), "{bars}");
    let v: serde_json::Value = serde_json::from_slice(&a).unwrap();
    assert_eq!(v["joints"].as_array().unwrap().len(), 4);
    let worst = v["worst_joint"].as_u64().unwrap();
    let least = v["joints"]
        .as_array()
        .unwrap()
        .iter()
        .min_by(|x, y| {
            x["held"]["estimate"]
                .as_f64()
                .unwrap()
                .total_cmp(&y["held"]["estimate"].as_f64().unwrap())
        })
        .unwrap()["joint"]
        .as_u64()
        .unwrap();
    assert_eq!(worst, least);

    // Missing, repeated and foreign parts are refused with exit 2.
    for (names, needle) in [
        (
            vec![parts[0].clone(), parts[1].clone(), parts[2].clone()],
            "3 of 4",
        ),
        (
            vec![
                parts[0].clone(),
                parts[0].clone(),
                parts[2].clone(),
                parts[3].clone(),
            ],
            "repeated",
        ),
    ] {
        let mut args = vec!["merge".to_string()];
        args.extend(names);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = freeswing(&refs);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{err}");
    }
    let other = tmp("report", "other.json");
    let out = freeswing(&[
        "report",
        "paper-spatial",
        "--resolution",
        "0.35",
        "--shard",
        "2/4",
        "--json",
        other.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(out.status.success());
    let out = freeswing(&[
        "merge",
        &parts[0],
        other.to_str().unwrap(),
        &parts[2],
        &parts[3],
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("other options"));
}

#[test]
fn bad_shards_are_refused() {
    for (shard, needle) in [
        ("0/4", "I/N"),
        ("5/4", "I/N"),
        ("2", "I/N"),
        ("a/4", "not a count"),
    ] {
        let p = tmp("report", "bad.json");
        let out = report(&["--shard", shard, "--json", p.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{shard}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{shard}: {err}");
    }
    let out = report(&["--shard", "1/2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--json FILE"));
}

/// `report --failure free,locked,braked`: every joint's rows per mode in the JSON, the table,
/// report.md and the bars (docs/failure-modes.md).
#[test]
fn the_report_covers_locked_and_braked_joints() {
    let dir = tmp("report", "modes");
    let _ = std::fs::remove_dir_all(&dir);
    let out = freeswing(&[
        "report",
        "paper-planar",
        "--resolution",
        "0.15",
        "--failure",
        "free,locked,braked",
        "--lock-values",
        "4",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for needle in [
        "locked (any)",
        "braked",
        "worst locked: joint",
        "worst braked: joint 1",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(doc["modes"]["locked"], 4);
    assert_eq!(doc["modes"]["braked"], 4);
    for j in doc["joints"].as_array().unwrap() {
        assert!(j["locked"]["tolerant"]["estimate"].is_number());
        assert!(j["locked"]["worst_value"].is_number());
        assert!(j["braked"]["retained"].is_number());
    }
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("## Locked and braked joints"));
    let bars = std::fs::read_to_string(dir.join("bars.svg")).unwrap();
    assert!(bars.contains("locked at any value") && bars.contains("braked"));
    let out = freeswing(&["report", "paper-planar", "--lock-values", "4"]);
    assert_eq!(out.status.code(), Some(2));
}
