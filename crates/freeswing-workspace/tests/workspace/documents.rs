//! The documents: the derived numbers of a report and a workspace against their measures, the
//! merge's typed refusals, and every document through JSON and back (what a part file carries
//! between machines), with damaged documents refused when read.

use freeswing_model::{Failure, LimitPolicy, LoadOptions, load};
use freeswing_workspace::{
    Label, Measure, PartsError, Report, ReportPart, Shard, Unit, WorkspaceError, WorkspaceOptions,
    WorkspacePart, merge, merge_workspace, report_part, workspace, workspace_part,
};

fn coarse() -> WorkspaceOptions {
    WorkspaceOptions {
        resolution: Some(0.5),
        samples_per_round: Some(4_000),
        max_rounds: 2,
        ..Default::default()
    }
}

fn parts(n: usize) -> Vec<ReportPart> {
    let arm = load("paper-spatial", &LoadOptions::default())
        .unwrap()
        .chain;
    (1..=n)
        .map(|i| {
            report_part(
                &arm,
                LimitPolicy::Respect,
                Shard::new(i, n).unwrap(),
                &coarse(),
                &Default::default(),
                &|_, _| {},
            )
            .unwrap()
        })
        .collect()
}

/// Each line's numbers follow from its measures and the healthy one, and the worst joint is
/// the one of least `held` estimate.
#[test]
fn a_reports_derived_numbers_follow_from_its_measures() {
    let report = merge(parts(2)).unwrap();
    let h = report.healthy.measure.estimate;
    assert!(h > 0.0);
    for line in &report.joints {
        let r = &line.retention;
        assert_eq!(r.neutral_only, r.held.estimate - r.stable.estimate);
        assert_eq!(r.unstable_only, r.reachable.estimate - r.held.estimate);
        assert_eq!(r.retained, r.stable.estimate / h);
        assert!(r.stable.estimate <= r.held.estimate && r.held.estimate <= r.reachable.estimate);
    }
    let least = report
        .joints
        .iter()
        .map(|j| j.retention.held.estimate)
        .fold(f64::INFINITY, f64::min);
    let worst = report.worst().unwrap();
    assert_eq!(worst.retention.held.estimate, least);
    assert_eq!(report.worst_joint, Some(worst.joint));
    assert_eq!(report.subject.dof, 4);
    assert_eq!(report.subject.unit, Unit::CubicMetres);
    assert_eq!(report.subject.arm, "paper-spatial");
}

/// Missing, repeated and mislabelled parts are refused with what is wrong.
#[test]
fn the_merge_says_which_part_is_wrong() {
    let all = parts(3);
    let e = merge(vec![all[0].clone(), all[2].clone()]).unwrap_err();
    assert!(
        matches!(
            e,
            WorkspaceError::Parts(PartsError::Missing {
                index: 2,
                count: 3,
                given: 2
            })
        ),
        "{e}"
    );
    let e = merge(vec![all[0].clone(), all[0].clone(), all[1].clone()]).unwrap_err();
    assert!(
        matches!(
            e,
            WorkspaceError::Parts(PartsError::Repeated { index: 1, .. })
        ),
        "{e}"
    );
    let mut short = all.clone();
    short[1].joints.clear();
    let e = merge(short).unwrap_err();
    assert!(
        matches!(&e, WorkspaceError::Parts(PartsError::Joints { index: 2, expected, got, .. })
            if *expected == vec![2] && got.is_empty()),
        "{e}"
    );
    let mut no_healthy = all.clone();
    no_healthy[0].healthy = None;
    let e = merge(no_healthy).unwrap_err();
    assert!(e.to_string().contains("and the healthy arm"), "{e}");
    assert!(matches!(
        merge(Vec::new()),
        Err(WorkspaceError::Parts(PartsError::Empty))
    ));
}

/// A report, its parts and a workspace part survive JSON unchanged, and merge as before.
#[test]
fn documents_travel_through_json_unchanged() {
    let all = parts(2);
    let texts: Vec<String> = all
        .iter()
        .map(|p| serde_json::to_string(p).unwrap())
        .collect();
    let back: Vec<ReportPart> = texts
        .iter()
        .map(|t| serde_json::from_str(t).unwrap())
        .collect();
    assert_eq!(back, all);
    let report = merge(back).unwrap();
    let text = serde_json::to_string(&report).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    // The documented keys (docs/json.md).
    for key in [
        "arm",
        "dof",
        "unit",
        "grid",
        "fingerprint",
        "ignore_limits",
        "resolution",
        "samples",
        "rounds",
        "seed",
        "healthy",
        "joints",
        "worst_joint",
    ] {
        assert!(v.get(key).is_some(), "report without {key}: {text}");
    }
    for key in [
        "joint",
        "stable",
        "held",
        "reachable",
        "neutral_only",
        "unstable_only",
        "retained",
        "fill",
    ] {
        assert!(v["joints"][0].get(key).is_some(), "line without {key}");
    }
    assert_eq!(v["unit"], "m^3");
    assert_eq!(serde_json::from_str::<Report>(&text).unwrap(), report);

    let arm = load("paper-planar-limited", &LoadOptions::default())
        .unwrap()
        .chain;
    let failure = Failure::from_number(&arm, 2).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.1),
        ..coarse()
    };
    let ws: Vec<WorkspacePart> = (1..=2)
        .map(|i| workspace_part(&failure, &opts, Shard::new(i, 2).unwrap(), &|_, _| {}).unwrap())
        .collect();
    let back: Vec<WorkspacePart> = ws
        .iter()
        .map(|p| serde_json::from_str(&serde_json::to_string(p).unwrap()).unwrap())
        .collect();
    assert_eq!(back, ws);
    let merged = merge_workspace(&failure, &opts, back, &|_, _| {}).unwrap();
    let whole = workspace(&failure, &opts, &|_, _| {}).unwrap();
    assert_eq!(merged, whole);
    let summary = whole.summary();
    assert_eq!(summary.retention, whole.retention());
    assert_eq!(summary.subject.unit, Unit::SquareMetres);
    // The labels' run lengths spell the grid out.
    let spelled: Vec<u8> = summary
        .failed_fill
        .labels_rle
        .iter()
        .flat_map(|&[label, run]| std::iter::repeat_n(label as u8, run as usize))
        .collect();
    assert_eq!(spelled, whole.failed.labels);
    assert!(
        summary
            .failed_fill
            .labels_rle
            .windows(2)
            .all(|w| w[0][0] != w[1][0])
    );
    assert_eq!(summary.healthy, Measure::of(&whole.healthy, Label::Stable));
}

/// What a damaged document says when read: a shard outside its count, columns of different
/// lengths, a label that is not one, a fingerprint that is not one.
#[test]
fn damaged_documents_are_refused_when_read() {
    let arm = load("paper-planar", &LoadOptions::default()).unwrap().chain;
    let failure = Failure::from_number(&arm, 2).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.2),
        ..coarse()
    };
    let part = workspace_part(&failure, &opts, Shard::new(1, 2).unwrap(), &|_, _| {}).unwrap();
    let good = serde_json::to_value(&part).unwrap();
    assert!(!good["failed"][0]["cells"].as_array().unwrap().is_empty());
    let refused = |edit: &dyn Fn(&mut serde_json::Value), needle: &str| {
        let mut v = good.clone();
        edit(&mut v);
        let e = serde_json::from_value::<WorkspacePart>(v)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{needle}: {e}");
    };
    refused(&|v| v["part"] = serde_json::json!([3, 2]), "I/N");
    refused(
        &|v| {
            v["failed"][0]["labels"].as_array_mut().unwrap().pop();
        },
        "differ in length",
    );
    refused(
        &|v| v["failed"][0]["labels"][0] = serde_json::json!(7),
        "label 7",
    );
    refused(
        &|v| v["failed"][0]["labels"][0] = serde_json::json!(0),
        "label 0",
    );
    refused(
        &|v| v["setup"]["fingerprint"] = serde_json::json!("xyz"),
        "fingerprint",
    );
}
