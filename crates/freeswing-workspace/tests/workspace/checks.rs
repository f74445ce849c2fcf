//! The workspace against second methods: the paper's planar arm against the polynomial map's
//! stable cells, a healthy spatial arm against its closed-form shell, and determinism.

use freeswing_model::{Chain, Failure, LoadOptions, load};
use freeswing_regions::{Grid, solution_map};
use freeswing_rests::PlanarFailure;
use freeswing_workspace::{Bounds, Label, WorkspaceOptions, workspace};

fn embedded(name: &str) -> Chain {
    load(name, &LoadOptions::default()).unwrap().chain
}

/// The paper's planar arm, joints 1-3: the stable area of `workspace` (its estimate: the cells a
/// stable rest reaches, less half the boundary cells) within 1 % of the area of the polynomial
/// map's cells with a stable solution at their centre, on the same cells.
#[test]
fn planar_stable_area_matches_the_polynomial_map() {
    let arm = embedded("paper-planar");
    let reach = arm.reach().unwrap();
    let n = 400;
    let r = reach * 1.02;
    let step = 2.0 * r / n as f64;
    for joint in 1..=3 {
        let failure = Failure::from_number(&arm, joint).unwrap();
        let map = solution_map(
            &PlanarFailure::new(&failure).unwrap(),
            Grid::new(n, [-r, r, -r, r]).unwrap(),
            &|_, _| {},
        )
        .unwrap();
        let map_cells: usize = map
            .stable
            .iter()
            .map(|row| row.iter().filter(|&&c| c > 0).count())
            .sum();
        let map_area = map_cells as f64 * step * step;
        let opts = WorkspaceOptions {
            resolution: Some(step),
            bounds: Some(Bounds {
                min: [-r, -r, 0.0],
                max: [r, r, 0.0],
            }),
            ..Default::default()
        };
        let w = workspace(&failure, &opts, &|_, _| {}).unwrap();
        assert_eq!(w.failed.grid.dims(), [n, n, 1]);
        let area = w.failed.estimate(Label::Stable);
        let rel = (area - map_area).abs() / map_area;
        eprintln!(
            "joint {joint}: workspace {area:.4} m^2 (+- {:.4}), map {map_area:.4} m^2, {:.3} %, rounds {:?}",
            w.failed.error(Label::Stable),
            100.0 * rel,
            w.failed.rounds
        );
        assert!(w.failed.converged);
        assert!(rel < 0.01, "joint {joint}: {area} vs {map_area}");
    }
}

/// A spatial arm with a prismatic joint between two revolute ones.
const SLIDER: &str = r#"
name = "slider"
convention = "standard"
gravity = [0.0, 0.0, -9.81]
tip = [0.0, 0.0, 0.0]

[[links]]
joint = "revolute"
dh = { a = 0.3, alpha = "pi/2", d = 0.2, theta = 0.0 }
mass = 1.0
com = [-0.15, 0.0, 0.0]

[[links]]
joint = "prismatic"
dh = { a = 0.0, alpha = "-pi/2", d = 0.0, theta = "pi/2" }
mass = 1.0
com = [0.0, 0.0, -0.2]
limits = [0.2, 0.9]

[[links]]
joint = "revolute"
dh = { a = 0.6, alpha = 0.0, d = 0.0, theta = 0.0 }
mass = 1.0
com = [-0.3, 0.0, 0.0]
"#;

const SHELL: &str = r#"
name = "shell"
convention = "standard"
gravity = [0.0, 0.0, -9.81]
tip = [0.0, 0.0, 0.0]

[[links]]
joint = "revolute"
dh = { a = 0.0, alpha = "pi/2", d = 0.0, theta = 0.0 }
mass = 1.0
com = [0.0, 0.0, 0.0]

[[links]]
joint = "revolute"
dh = { a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }
mass = 1.0
com = [-0.5, 0.0, 0.0]

[[links]]
joint = "revolute"
dh = { a = 0.6, alpha = 0.0, d = 0.0, theta = 0.0 }
mass = 1.0
com = [-0.3, 0.0, 0.0]
"#;

/// A healthy two-link spatial arm (yaw and pitch at the shoulder, an elbow; links 1.0 and
/// 0.6 m, no limits): its workspace is the shell between radii 0.4 and 1.6 m, of volume
/// 4/3 pi (1.6^3 - 0.4^3). Within 1 %.
#[test]
fn healthy_two_link_arm_fills_its_shell() {
    let arm = freeswing_model::parse_arm(SHELL, "shell.toml")
        .unwrap()
        .chain;
    let failure = Failure::from_number(&arm, 3).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.04),
        samples_per_round: Some(400_000),
        ..Default::default()
    };
    let h = freeswing_workspace::healthy_workspace(&failure, &opts, &|_, _| {}).unwrap();
    let exact = 4.0 / 3.0 * std::f64::consts::PI * (1.6f64.powi(3) - 0.4f64.powi(3));
    let v = h.estimate(Label::Stable);
    let rel = (v - exact).abs() / exact;
    eprintln!(
        "shell: {v:.4} m^3 +- {:.4}, exact {exact:.4}, {:.3} %, rounds {:?}",
        h.error(Label::Stable),
        100.0 * rel,
        h.rounds
    );
    assert!(h.converged);
    assert!(rel < 0.01, "{v} vs {exact}");
    assert!(
        (v - exact).abs() <= h.error(Label::Stable),
        "the error bound holds the truth"
    );
}

/// The same labels on one thread as on two (chunks merge in order), and the same again.
#[test]
fn labels_do_not_depend_on_the_threads() {
    let arm = embedded("paper-spatial");
    let failure = Failure::from_number(&arm, 4).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.25),
        samples_per_round: Some(30_000),
        max_rounds: 3,
        ..Default::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| workspace(&failure, &opts, &|_, _| {}).unwrap())
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one, two);
    assert!(one.failed.count(Label::Stable) > 0 && one.failed.count(Label::Unstable) > 0);
    // Another seed draws other samples (and may label a few cells otherwise).
    let other = workspace(
        &failure,
        &WorkspaceOptions {
            seed: 9,
            ..opts.clone()
        },
        &|_, _| {},
    );
    assert_ne!(other.unwrap().failed.rounds, one.failed.rounds);
}

/// Shards cover every joint once, and merged parts (in any order) are the whole report.
#[test]
fn merged_shards_are_the_whole_report() {
    use freeswing_model::LimitPolicy;
    use freeswing_workspace::{Shard, merge, report, report_part};
    for dof in 1..=9 {
        for n in 1..=5 {
            let mut all: Vec<usize> = (1..=n)
                .flat_map(|i| Shard::new(i, n).unwrap().joints(dof))
                .collect();
            all.sort_unstable();
            assert_eq!(all, (1..=dof).collect::<Vec<_>>());
        }
    }
    let arm = embedded("paper-spatial");
    let opts = WorkspaceOptions {
        resolution: Some(0.5),
        ..Default::default()
    };
    let free = freeswing_workspace::ReportModes::default();
    let whole = report(&arm, LimitPolicy::Respect, &opts, &free, &|_, _| {}).unwrap();
    let mut parts: Vec<_> = (1..=3)
        .map(|i| {
            report_part(
                &arm,
                LimitPolicy::Respect,
                Shard::new(i, 3).unwrap(),
                &opts,
                &free,
                &|_, _| {},
            )
            .unwrap()
        })
        .collect();
    parts.reverse();
    assert_eq!(merge(parts.clone()).unwrap(), whole);
    assert_eq!(whole.joints.len(), 4);
    assert!(whole.worst().is_some());
    // A part of another arm, limit policy or options is refused by name.
    use freeswing_workspace::{PartField, WorkspaceError};
    let mismatch = |parts: Vec<_>| match merge(parts) {
        Err(WorkspaceError::PartMismatch { field, .. }) => field,
        other => panic!("merged parts that differ: {other:?}"),
    };
    let other_arm = embedded("paper-spatial")
        .with_gravity(freeswing_model::Vec3::new(-9.81, 0.0, 0.0))
        .unwrap();
    let mut mixed = parts.clone();
    mixed[0].subject.identity.fingerprint = other_arm.fingerprint();
    assert_eq!(mismatch(mixed), PartField::Arm);
    let mut mixed = parts.clone();
    mixed[1].subject.identity.policy = LimitPolicy::Ignore;
    assert_eq!(mismatch(mixed), PartField::LimitPolicy);
    let mut mixed = parts.clone();
    mixed[2].subject.identity.options.seed += 1;
    let e = mismatch(mixed);
    assert_eq!(e, PartField::Options);
    assert!(e.to_string().contains("other options"));
    let mut mixed = parts.clone();
    mixed[1].modes.locked = Some(3);
    assert_eq!(mismatch(mixed), PartField::Modes);
    parts.pop();
    assert!(merge(parts).is_err());
    assert!(Shard::new(0, 3).is_err() && Shard::new(4, 3).is_err());
}

/// A workspace cut into parts and merged is the unsharded workspace exactly (labels, centres,
/// every round's numbers), for any count and order of parts, on a spatial arm, a planar arm with
/// stops, a spring arm and a partial failure; broken part sets are refused with a reason.
#[test]
fn merged_workspace_parts_are_the_whole_workspace() {
    use freeswing_workspace::{Shard, merge_workspace, workspace_part};
    let cases: Vec<(&str, usize, Option<f64>, f64)> = vec![
        ("paper-spatial", 4, None, 0.25),
        ("paper-planar-limited", 2, None, 0.05),
        ("paper-planar-spring", 1, None, 0.05),
        ("paper-spatial", 2, Some(3.0), 0.3),
    ];
    for (name, joint, bound, step) in cases {
        let arm = embedded(name);
        let mut failure = Failure::from_number(&arm, joint).unwrap();
        if let Some(t) = bound {
            failure = failure.with_torque_bound(t).unwrap();
        }
        let opts = WorkspaceOptions {
            resolution: Some(step),
            samples_per_round: Some(15_000),
            max_rounds: 4,
            ..Default::default()
        };
        let whole = workspace(&failure, &opts, &|_, _| {}).unwrap();
        assert!(whole.failed.count(Label::Stable) > 0, "{name}");
        for n in [1, 3, 4] {
            let mut parts: Vec<_> = (1..=n)
                .map(|i| workspace_part(&failure, &opts, Shard::new(i, n).unwrap(), &|_, _| {}))
                .collect::<Result<_, _>>()
                .unwrap();
            parts.reverse();
            let merged = merge_workspace(&failure, &opts, parts, &|_, _| {}).unwrap();
            assert_eq!(merged, whole, "{name} joint {joint}, {n} parts");
        }
    }
    // Broken sets: a part missing, a part of another joint, a record naming no such rest.
    let arm = embedded("paper-spatial");
    let failure = Failure::from_number(&arm, 4).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.3),
        samples_per_round: Some(10_000),
        max_rounds: 2,
        ..Default::default()
    };
    let parts: Vec<_> = (1..=2)
        .map(|i| workspace_part(&failure, &opts, Shard::new(i, 2).unwrap(), &|_, _| {}).unwrap())
        .collect();
    let err = |parts: Vec<_>| {
        merge_workspace(&failure, &opts, parts, &|_, _| {})
            .unwrap_err()
            .to_string()
    };
    assert!(err(parts[..1].to_vec()).contains("1 of 2 parts"));
    let other = Failure::from_number(&arm, 3).unwrap();
    let e = merge_workspace(&other, &opts, parts.clone(), &|_, _| {}).unwrap_err();
    assert!(e.to_string().contains("joint 4"), "{e}");
    let mut bad = parts.clone();
    bad[1].failed[0][0].rest += 7;
    assert!(err(bad).contains("has no"));
    let mut bad = parts.clone();
    bad[0].failed[1][0].sample = 0; // chunk 0 of round 1 belongs to part 1, not round 2
    assert!(err(bad).contains("share"));
    // Parts computed with other options, another arm or a torque bound than the merge's.
    let other = WorkspaceOptions {
        seed: 2,
        ..opts.clone()
    };
    let e = merge_workspace(&failure, &other, parts.clone(), &|_, _| {}).unwrap_err();
    assert!(e.to_string().contains("other options"), "{e}");
    let heavier = arm
        .clone()
        .with_gravity(freeswing_model::Vec3::new(0.0, 0.0, -20.0))
        .unwrap();
    let f = Failure::from_number(&heavier, 4).unwrap();
    let e = merge_workspace(&f, &opts, parts.clone(), &|_, _| {}).unwrap_err();
    assert!(e.to_string().contains("another arm"), "{e}");
    let banded = failure.with_torque_bound(0.5).unwrap();
    let e = merge_workspace(&banded, &opts, parts, &|_, _| {}).unwrap_err();
    assert!(e.to_string().contains("torque bound"), "{e}");
}

/// The shell arm's base joint turns about gravity: it bears no torque anywhere, so every rest of
/// its failure is neutral (none stable), and the neutral volume is the healthy shell.
#[test]
fn an_axis_along_gravity_leaves_only_neutral_rests() {
    let arm = freeswing_model::parse_arm(SHELL, "shell.toml")
        .unwrap()
        .chain;
    let failure = Failure::from_number(&arm, 1).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.1),
        samples_per_round: Some(100_000),
        ..Default::default()
    };
    let w = workspace(&failure, &opts, &|_, _| {}).unwrap();
    assert_eq!(w.failed.count(Label::Stable), 0);
    assert_eq!(w.failed.count(Label::Unstable), 0);
    let (neutral, healthy) = (
        w.failed.estimate(Label::Neutral),
        w.healthy.estimate(Label::Stable),
    );
    assert!(
        (neutral - healthy).abs() < 0.01 * healthy,
        "{neutral} vs {healthy}"
    );
}

/// A partial failure (the joint keeps |tau| <= T): with T above every torque the joint could
/// need, the failed arm holds every configuration and its stable area is the healthy arm's;
/// with a small T it holds at least what the free-swinging joint rests stably at.
#[test]
fn a_torque_bound_holds_the_band() {
    let arm = embedded("paper-planar");
    let free = Failure::from_number(&arm, 2).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.05),
        ..Default::default()
    };
    let swinging = workspace(&free, &opts, &|_, _| {}).unwrap();
    let strong = free.with_torque_bound(1e6).unwrap();
    let held = workspace(&strong, &opts, &|_, _| {}).unwrap();
    let (h, all) = (
        held.failed.estimate(Label::Stable),
        held.healthy.estimate(Label::Stable),
    );
    assert!((h - all).abs() < 0.01 * all, "{h} vs {all}");
    let weak = free.with_torque_bound(2.0).unwrap();
    let some = workspace(&weak, &opts, &|_, _| {}).unwrap();
    let (s0, s1) = (
        swinging.failed.estimate(Label::Stable),
        some.failed.estimate(Label::Stable),
    );
    eprintln!("stable: free-swinging {s0:.3}, T = 2: {s1:.3}, T = 1e6: {h:.3}, healthy {all:.3}");
    assert!(s1 > s0 && s1 < all, "{s0} {s1} {all}");
}

/// docs/failure-modes.md, `locked=A`, against closed forms on the paper's planar arm (unit links,
/// no limits): joint 2 or 3 locked at `A` leaves a two-link arm with links 1 and
/// `L = |1 + e^{iA}| = 2 |cos(A / 2)|`, whose workspace is the annulus between `|1 - L|` and
/// `1 + L`, of area `4 pi L`; joint 1 locked leaves links 2 and 3 on a fixed shoulder, the disc of
/// radius 2, `4 pi`. Each estimate within its boundary error and 1 % of the closed form.
#[test]
fn locked_planar_workspaces_are_their_closed_form_annuli() {
    use freeswing_workspace::{Measure, locked_workspace};
    let arm = embedded("paper-planar");
    let opts = WorkspaceOptions {
        resolution: Some(0.03),
        ..WorkspaceOptions::default()
    };
    for (joint, a) in [(3, 0.0), (3, 1.2), (2, 2.5), (2, -0.4), (1, 0.9)] {
        let failure = Failure::from_number(&arm, joint).unwrap();
        let g = locked_workspace(&failure, a, &opts, &|_, _| {}).unwrap();
        let m = Measure::of(&g, Label::Stable);
        let exact = if joint == 1 {
            4.0 * std::f64::consts::PI
        } else {
            4.0 * std::f64::consts::PI * 2.0 * (a / 2.0).cos().abs()
        };
        assert!(
            (m.estimate - exact).abs() <= m.error + 0.01 * exact,
            "joint {joint} locked at {a}: {} +- {} against {exact}",
            m.estimate,
            m.error
        );
    }
    // Locked outside its limits, a joint is refused with them named.
    let limited = embedded("paper-planar-limited");
    let failure = Failure::from_number(&limited, 2).unwrap();
    let upper = failure.limits(failure.joint()).unwrap().upper;
    let err = locked_workspace(&failure, upper + 0.2, &opts, &|_, _| {}).unwrap_err();
    assert!(err.to_string().contains("cannot be locked"), "{err}");
}

/// docs/failure-modes.md, `locked` (any angle), against its closed form: the paper's planar arm
/// with joint 3 limited to `[-pi/2, pi/2]` (the others free). Locked at `A` it is the annulus
/// between `L - 1` and `L + 1`, `L = 2 cos(A / 2)` in `[sqrt 2, 2]`; every lock reaches the annulus
/// between the largest inner radius (1, at `A = 0`) and the smallest outer one (`1 + sqrt 2`, at
/// the limits), of area `pi ((1 + sqrt 2)^2 - 1)`; the worst lock is at a limit (`4 pi sqrt 2`).
#[test]
fn the_lock_tolerant_planar_workspace_is_its_closed_form_annulus() {
    use freeswing_model::{JointIndex, Limits};
    use freeswing_workspace::{Measure, lock_tolerant_workspace};
    use std::f64::consts::{FRAC_PI_2, PI, SQRT_2};
    let arm = embedded("paper-planar")
        .with_limits(
            JointIndex::new(2),
            Some(Limits {
                lower: -FRAC_PI_2,
                upper: FRAC_PI_2,
            }),
        )
        .unwrap();
    let failure = Failure::from_number(&arm, 3).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.03),
        ..WorkspaceOptions::default()
    };
    let sweep = lock_tolerant_workspace(&failure, 5, &opts, &|_, _| {}).unwrap();
    assert_eq!(sweep.values.len(), 5);
    assert!((sweep.values[0] + FRAC_PI_2).abs() < 1e-15 && sweep.values[2].abs() < 1e-15);
    let m = Measure::of(&sweep.tolerant, Label::Stable);
    let exact = PI * ((1.0 + SQRT_2).powi(2) - 1.0);
    assert!(
        (m.estimate - exact).abs() <= m.error + 0.01 * exact,
        "{} +- {} against {exact}",
        m.estimate,
        m.error
    );
    assert!(
        [0, 4].contains(&sweep.worst),
        "worst at {}",
        sweep.values[sweep.worst]
    );
    let worst = &sweep.measures[sweep.worst];
    let at_limit = 4.0 * PI * SQRT_2;
    assert!((worst.estimate - at_limit).abs() <= worst.error + 0.01 * at_limit);
    // Every value's workspace holds the tolerant one.
    assert!(sweep.measures.iter().all(|v| v.estimate >= m.estimate));
    assert!(lock_tolerant_workspace(&failure, 1, &opts, &|_, _| {}).is_err());
}

/// docs/failure-modes.md, `braked`, on the paper's planar arm (no limits): the elbow and the
/// wrist can each be brought to rest at every angle (link 1 turns their axis anywhere), so every
/// bin holds a lockable value and the braked arm reaches the healthy workspace; the base joint
/// rests only with the arm's centre of mass below it, which with unit links and masses is at
/// most `asin(2 / 2.5)` off the first link's line, so its lockable values lie in
/// `-pi/2 +- asin(0.8)` (and fill it), and braked it reaches less than the healthy arm. Every
/// lockable value is a stable rest of the configuration given with it (the gravity layer's
/// torque and eq. 24's margin), and the braked workspace holds the free-swinging stable set and
/// each lockable value's locked workspace, cell by cell.
#[test]
fn braked_planar_workspaces_reach_what_gravity_can_lock() {
    use freeswing_gravity::{GravityWorkspace, Stability};
    use freeswing_model::{FailureMode, JointIndex};
    use freeswing_workspace::{
        braked_workspace, failed_workspace, lockable_values, locked_workspace,
    };
    use std::f64::consts::{FRAC_PI_2, PI};
    let arm = embedded("paper-planar");
    let opts = WorkspaceOptions {
        resolution: Some(0.06),
        ..WorkspaceOptions::default()
    };
    let bins = 12;
    for joint in 1..=3 {
        let failure = Failure::from_number(&arm, joint).unwrap();
        let lockable = lockable_values(&failure, bins, 1).unwrap();
        let mut ws = GravityWorkspace::new(&arm);
        for (v, q) in lockable.values.iter().zip(&lockable.configurations) {
            assert_eq!(q[joint - 1], *v);
            ws.update(q).unwrap();
            let k = JointIndex::new(joint - 1);
            assert!(ws.tau(k).unwrap().abs() < 1e-9 * 9.81 * 3.0 * 3.0, "{q:?}");
            assert_eq!(
                ws.stability(k).unwrap().stability,
                Stability::Stable,
                "{q:?}"
            );
        }
        let braked = failure
            .with_mode(FailureMode::Braked { values: bins })
            .unwrap();
        let w = workspace(&braked, &opts, &|_, _| {}).unwrap();
        let (b, h) = (
            w.failed.estimate(Label::Stable),
            w.healthy.estimate(Label::Stable),
        );
        if joint == 1 {
            let arc = (0.8f64).asin();
            assert!(
                lockable
                    .values
                    .iter()
                    .all(|v| (v + FRAC_PI_2).abs() <= arc + 1e-9),
                "{:?}",
                lockable.values
            );
            // The arc's 2 asin(0.8) of a turn, in bins of a twelfth: 3 or 4 of them.
            let width = 2.0 * PI / bins as f64;
            assert!(lockable.values.len() as f64 >= (2.0 * arc / width).floor());
            assert!(b < 0.95 * h, "joint 1 braked {b} against healthy {h}");
        } else {
            assert_eq!(lockable.values.len(), bins, "joint {joint}");
            assert!(
                (b - h).abs() <= w.failed.error(Label::Stable) + 0.01 * h,
                "joint {joint} braked {b} against healthy {h}"
            );
        }
        // It holds the free-swinging stable set and each locked workspace, cell by cell.
        let sweep = braked_workspace(&failure, bins, &opts, &|_, _| {}).unwrap();
        assert_eq!(sweep.reached.labels, w.failed.labels);
        assert!(!sweep.immobile);
        let free = failed_workspace(&failure, &opts, &|_, _| {}).unwrap();
        let locked = locked_workspace(&failure, lockable.values[0], &opts, &|_, _| {}).unwrap();
        for (i, &l) in sweep.reached.labels.iter().enumerate() {
            if free.labels[i] == Label::Stable as u8 || locked.labels[i] == Label::Stable as u8 {
                assert_eq!(l, Label::Stable as u8, "cell {i}");
            }
        }
    }
}

/// A braked joint gravity cannot move (the shell arm's base joint turns about gravity): no value
/// is lockable, so the braked workspace is the failure-tolerant one of the joint locking where
/// it failed (`locked` at any value).
#[test]
fn a_braked_joint_gravity_cannot_move_keeps_its_angle_at_failure() {
    use freeswing_model::FailureMode;
    use freeswing_workspace::braked_workspace;
    let arm = freeswing_model::parse_arm(SHELL, "shell.toml")
        .unwrap()
        .chain;
    let failure = Failure::from_number(&arm, 1).unwrap();
    let opts = WorkspaceOptions {
        resolution: Some(0.15),
        ..Default::default()
    };
    let sweep = braked_workspace(&failure, 4, &opts, &|_, _| {}).unwrap();
    assert!(sweep.immobile && sweep.lockable.values.is_empty());
    let w = workspace(
        &failure
            .with_mode(FailureMode::Locked { values: 4 })
            .unwrap(),
        &opts,
        &|_, _| {},
    )
    .unwrap();
    assert_eq!(sweep.reached.labels, w.failed.labels);
}

/// The report's rows per mode (docs/failure-modes.md) on the paper's planar arm: locked at any
/// value, joint 1 keeps a disc of radius 2 about a point of the unit circle at every angle (4 pi,
/// its worst and median measures; what all of them share is the unit disc) while joints 2 and 3 keep what every elbow angle reaches, nothing once the
/// sweep includes the folded-back value pi (L = 0: the circle of radius 1, measure zero); braked,
/// joints 2 and 3 keep the healthy workspace and joint 1 less; the worst joint of each mode;
/// sharded and merged, the same report.
#[test]
fn the_report_gives_every_joint_a_row_per_mode() {
    use freeswing_model::LimitPolicy;
    use freeswing_workspace::{ReportModes, Shard, merge, report, report_part};
    use std::f64::consts::PI;
    let arm = embedded("paper-planar");
    let opts = WorkspaceOptions {
        resolution: Some(0.1),
        ..Default::default()
    };
    let modes = ReportModes {
        locked: Some(4),
        braked: Some(8),
    };
    let r = report(&arm, LimitPolicy::Respect, &opts, &modes, &|_, _| {}).unwrap();
    assert_eq!(r.modes, modes);
    let h = r.healthy.measure.estimate;
    for j in &r.joints {
        let l = &j.locked.as_ref().unwrap().summary;
        let b = j.braked.as_ref().unwrap();
        assert_eq!(l.values, 4);
        assert!(l.tolerant.estimate <= l.worst.estimate + 1e-12);
        assert!(l.worst.estimate <= l.median.estimate + 1e-12);
        if j.joint == 1 {
            for m in [&l.worst, &l.median] {
                assert!(
                    (m.estimate - 4.0 * PI).abs() <= m.error + 0.02 * 4.0 * PI,
                    "{m:?}"
                );
            }
            // What every disc about a point of the unit circle holds is the unit disc; four
            // values over-state it (the sweep's intersection is of four discs only).
            let t = &l.tolerant;
            assert!(
                t.estimate + t.error >= PI && t.estimate < 0.5 * 4.0 * PI,
                "{t:?}"
            );
            assert!(b.retained < 0.95, "joint 1 braked keeps {}", b.retained);
        } else {
            // Four values over a turn: -pi, -pi/2, 0, pi/2; at -pi the elbow folds back.
            assert!(l.tolerant.estimate < 0.05 * h, "{:?}", l.tolerant);
            assert!((l.worst_value + PI).abs() < 1e-12);
            assert!((b.summary.reached.estimate - h).abs() <= b.summary.reached.error + 0.01 * h);
            assert_eq!(b.summary.lockable, 8);
        }
    }
    assert_ne!(r.worst_joint_locked, Some(1));
    assert_eq!(r.worst_joint_braked, Some(1));
    let parts: Vec<_> = (1..=2)
        .map(|i| {
            report_part(
                &arm,
                LimitPolicy::Respect,
                Shard::new(i, 2).unwrap(),
                &opts,
                &modes,
                &|_, _| {},
            )
            .unwrap()
        })
        .collect();
    assert_eq!(merge(parts).unwrap(), r);
    let bad = ReportModes {
        locked: Some(1),
        braked: None,
    };
    assert!(report(&arm, LimitPolicy::Respect, &opts, &bad, &|_, _| {}).is_err());
}

/// A lock sweep fills its values together from shared samples (each value's tip the shared tip
/// turned about the joint's axis, or moved along it): each value's workspace agrees with the one
/// filled on its own from `Chain::locked`'s arm (its own kinematics), on the paper's spatial arm
/// (a revolute joint in the middle and the last) and on an arm with a prismatic joint.
#[test]
fn a_shared_lock_sweep_is_each_value_filled_on_its_own() {
    use freeswing_workspace::{Measure, lock_tolerant_workspace, locked_workspace};
    let spatial = embedded("paper-spatial");
    let slider = freeswing_model::parse_arm(SLIDER, "slider.toml")
        .unwrap()
        .chain;
    let opts = WorkspaceOptions {
        resolution: Some(0.25),
        ..Default::default()
    };
    for (arm, joint) in [(&spatial, 2), (&spatial, 4), (&slider, 2)] {
        let failure = Failure::from_number(arm, joint).unwrap();
        let sweep = lock_tolerant_workspace(&failure, 3, &opts, &|_, _| {}).unwrap();
        for (v, m) in sweep.values.iter().zip(&sweep.measures) {
            let alone = Measure::of(
                &locked_workspace(&failure, *v, &opts, &|_, _| {}).unwrap(),
                Label::Stable,
            );
            assert!(
                (m.estimate - alone.estimate).abs()
                    <= m.error + alone.error + 0.01 * alone.estimate,
                "joint {joint} at {v}: shared {} +- {}, alone {} +- {}",
                m.estimate,
                m.error,
                alone.estimate,
                alone.error
            );
        }
    }
}

use proptest::strategy::Strategy as _;

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 6, ..Default::default() })]

    /// On random arms (revolute and prismatic joints, random gravity and limits as drawn): each
    /// value of a shared lock sweep (the whole arm's kinematics, the tip turned about the locked
    /// axis or moved along it) reaches what the arm of one joint fewer that `Chain::locked`
    /// writes out reaches, filled on its own (its own kinematics), within both boundary errors.
    #[test]
    fn random_arms_locked_reach_what_their_reduced_arms_reach(
        (chain, k) in freeswing_model::testing::arb_chain_with(3..=4, freeswing_model::testing::arb_kind())
            .prop_flat_map(|c| { let n = c.dof(); (proptest::prelude::Just(c), 0..n) })
    ) {
        use freeswing_workspace::{Measure, lock_tolerant_workspace, locked_workspace};
        let failure = Failure::from_number(&chain, k + 1);
        proptest::prop_assume!(failure.is_ok());
        let failure = failure.unwrap();
        let reach = chain.reach().unwrap_or(1.0);
        let opts = WorkspaceOptions {
            resolution: Some(reach / 12.0),
            max_rounds: 4,
            ..Default::default()
        };
        let sweep = lock_tolerant_workspace(&failure, 2, &opts, &|_, _| {});
        proptest::prop_assume!(sweep.is_ok());
        let sweep = sweep.unwrap();
        for (v, m) in sweep.values.iter().zip(&sweep.measures) {
            let alone = Measure::of(
                &locked_workspace(&failure, *v, &opts, &|_, _| {}).unwrap(),
                Label::Stable,
            );
            proptest::prop_assert!(
                (m.estimate - alone.estimate).abs()
                    <= m.error + alone.error + 0.02 * alone.estimate.max(m.estimate),
                "joint {} at {v}: shared {} +- {}, alone {} +- {}",
                k + 1, m.estimate, m.error, alone.estimate, alone.error
            );
        }
    }
}
