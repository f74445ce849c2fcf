//! Task studies (docs/tasks.md) against second methods: the point solver's verdict at each
//! target, targets made as the tips of stable rests the workspace layer samples, targets beyond
//! the reach, the probability against a hand computation, a real arm's targets deep inside its
//! stable voxels, and refused inputs.

use freeswing::polyroot::rng::SplitMix64;
use freeswing::task::{HealthyVerdict, TaskError, TaskOptions, Verdict, study};
use freeswing::workspace::{Label, WorkspaceOptions, lockable_values, workspace};
use freeswing::{
    Error, Failure, LimitPolicy, LoadOptions, MethodChoice, PointSolver, SolveOptions, load,
};

fn arm(name: &str) -> freeswing::Chain {
    load(name, &LoadOptions::default()).unwrap().chain
}

fn tip(chain: &freeswing::Chain, q: &[f64]) -> Vec<f64> {
    let mut kin = freeswing::model::Kinematics::new(chain);
    kin.update(q).unwrap();
    let t = kin.tip();
    let rows = chain.task_rows().count();
    [t.x, t.y, t.z][..rows].to_vec()
}

/// On `paper-spatial` and the planar arms (complete methods), every target's verdict per joint
/// is the point solver's at that point, and a witness reaches the target.
#[test]
fn verdicts_are_the_point_solver_s() {
    let mut rng = SplitMix64::new(5);
    for name in ["paper-spatial", "paper-planar", "paper-planar-limited"] {
        let chain = arm(name);
        let r = chain.reach().unwrap();
        let rows = chain.task_rows().count();
        let targets: Vec<Vec<f64>> = (0..24)
            .map(|_| (0..rows).map(|_| r * (2.0 * rng.unit() - 1.0)).collect())
            .collect();
        let s = study(
            &chain,
            LimitPolicy::Respect,
            &targets,
            &TaskOptions::default(),
            &|_, _| {},
        )
        .unwrap();
        assert_eq!(s.targets.len(), targets.len());
        let failures: Vec<Failure<'_>> = (1..=chain.dof())
            .map(|k| Failure::from_number(&chain, k).unwrap())
            .collect();
        let solvers: Vec<PointSolver<'_>> = failures
            .iter()
            .map(|f| PointSolver::new(f, MethodChoice::Automatic, SolveOptions::default()))
            .collect();
        for t in &s.targets {
            for v in &t.joints {
                let found = solvers[v.joint - 1].solve(&t.point).unwrap();
                assert!(v.complete, "{name} joint {} at {:?}", v.joint, t.point);
                let want = match found.reach() {
                    freeswing::rests::Reach::Stable => Verdict::Stable,
                    freeswing::rests::Reach::UnstableOnly if found.neutral_count() > 0 => {
                        Verdict::Neutral
                    }
                    freeswing::rests::Reach::UnstableOnly => Verdict::UnstableOnly,
                    _ => Verdict::None,
                };
                assert_eq!(v.verdict, want, "{name} joint {} at {:?}", v.joint, t.point);
                if let Some(q) = &v.witness {
                    let at = tip(&chain, q);
                    assert!(at.iter().zip(&t.point).all(|(a, b)| (a - b).abs() < 1e-7));
                }
            }
            if let Some(q) = &t.healthy.witness {
                let at = tip(&chain, q);
                assert!(at.iter().zip(&t.point).all(|(a, b)| (a - b).abs() < 1e-7));
            }
        }
    }
}

/// The tips of stable rests (the configurations `lockable_values` samples: each a stable rest of
/// the failed joint) are `stable` targets for that joint; points beyond the reach are `none` for
/// every joint and beyond the healthy arm's reach too.
#[test]
fn tips_of_stable_rests_are_stable_and_points_beyond_the_reach_are_not() {
    for (name, joint) in [
        ("paper-spatial", 2),
        ("paper-spatial", 4),
        ("paper-planar", 1),
    ] {
        let chain = arm(name);
        let failure = Failure::from_number(&chain, joint).unwrap();
        let rests = lockable_values(&failure, 8, 3).unwrap();
        assert!(!rests.configurations.is_empty());
        let mut targets: Vec<Vec<f64>> = rests
            .configurations
            .iter()
            .map(|q| tip(&chain, q))
            .collect();
        let far = chain.reach().unwrap() * 1.5;
        targets.push(vec![far; chain.task_rows().count()]);
        let opts = TaskOptions {
            joints: Some(vec![joint]),
            ..Default::default()
        };
        let s = study(&chain, LimitPolicy::Respect, &targets, &opts, &|_, _| {}).unwrap();
        let (last, rest) = s.targets.split_last().unwrap();
        for t in rest {
            assert_eq!(
                t.joints[0].verdict,
                Verdict::Stable,
                "{name} {joint} {:?}",
                t.point
            );
            assert!(t.healthy.reachable);
        }
        assert_eq!(last.joints[0].verdict, Verdict::None);
        assert!(last.joints[0].complete);
        assert_eq!(
            last.healthy,
            HealthyVerdict {
                reachable: false,
                witness: None,
                evidence: "beyond_reach"
            }
        );
    }
}

/// `P = (1 - sum p) h + sum_k p_k s_k`, by hand from the study's own verdicts on the planar arm,
/// and the expected share is their mean; the shares count what the verdicts say.
#[test]
fn the_probability_is_the_formula_by_hand() {
    let chain = arm("paper-planar");
    let targets = vec![
        vec![0.41, -1.01],
        vec![1.5, 1.5],
        vec![0.0, -2.9],
        vec![2.5, 0.3],
        vec![5.0, 0.0],
    ];
    let rates = vec![0.05, 0.15, 0.3];
    let opts = TaskOptions {
        rates: Some(rates.clone()),
        ..Default::default()
    };
    let s = study(&chain, LimitPolicy::Respect, &targets, &opts, &|_, _| {}).unwrap();
    let mut sum = 0.0;
    for t in &s.targets {
        let h = if t.healthy.reachable { 1.0 } else { 0.0 };
        let mut p = 0.5 * h;
        for v in &t.joints {
            if v.verdict == Verdict::Stable {
                p += rates[v.joint - 1];
            }
        }
        assert!((t.probability.unwrap() - p).abs() < 1e-12, "{:?}", t.point);
        sum += p;
    }
    assert!((s.expected_share.unwrap() - sum / 5.0).abs() < 1e-12);
    // (0.41, -1.01): joint 2 keeps it stably (docs/conventions.md).
    assert_eq!(s.targets[0].joints[1].verdict, Verdict::Stable);
    for share in &s.shares {
        let c = share.joint - 1;
        let stable = s
            .targets
            .iter()
            .filter(|t| t.joints[c].verdict == Verdict::Stable)
            .count();
        assert_eq!(share.stable, stable);
        assert_eq!(
            share.stable + share.neutral + share.unstable_only + share.none,
            5
        );
    }
    assert_eq!(s.healthy_reached, 4);
}

/// A real arm: the Panda's targets at the centres of voxels its joint-4 workspace labels stable
/// two voxels clear of any other label are `stable` after joint 4 fails (the numeric solver's
/// starts find a stable rest there).
#[test]
fn a_real_arm_s_deep_stable_voxels_are_stable_targets() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/urdf/franka_panda/panda.urdf"
    );
    let opts = LoadOptions {
        tip: Some("panda_hand_tcp".into()),
        ..Default::default()
    };
    let chain = load(path, &opts).unwrap().chain;
    let failure = Failure::from_number(&chain, 4).unwrap();
    let w = workspace(
        &failure,
        &WorkspaceOptions {
            resolution: Some(0.1),
            ..Default::default()
        },
        &|_, _| {},
    )
    .unwrap();
    let g = &w.failed.grid;
    let [nx, ny, nz] = g.dims();
    let stable =
        |i: usize, j: usize, k: usize| w.failed.label(i + nx * (j + ny * k)) == Label::Stable;
    let mut targets = Vec::new();
    'cells: for k in 2..nz.saturating_sub(2) {
        for j in 2..ny - 2 {
            for i in 2..nx - 2 {
                let deep = (0..5).all(|a| {
                    (0..5).all(|b| (0..5).all(|c| stable(i + a - 2, j + b - 2, k + c - 2)))
                });
                if deep && (i + j + k) % 7 == 0 {
                    let c = g.centre(i + nx * (j + ny * k));
                    targets.push(c.to_vec());
                    if targets.len() == 12 {
                        break 'cells;
                    }
                }
            }
        }
    }
    assert!(targets.len() >= 6, "{} deep stable cells", targets.len());
    let s = study(
        &chain,
        LimitPolicy::Respect,
        &targets,
        &TaskOptions {
            joints: Some(vec![4]),
            ..Default::default()
        },
        &|_, _| {},
    )
    .unwrap();
    for t in &s.targets {
        assert_eq!(t.joints[0].verdict, Verdict::Stable, "{:?}", t.point);
        assert!(t.healthy.reachable);
    }
}

#[test]
fn bad_studies_are_refused_by_name() {
    let chain = arm("paper-planar");
    let run = |targets: &[Vec<f64>], opts: &TaskOptions| {
        study(&chain, LimitPolicy::Respect, targets, opts, &|_, _| {})
    };
    let ok = vec![vec![1.0, 1.0]];
    let with = |rates: Vec<f64>| TaskOptions {
        rates: Some(rates),
        ..Default::default()
    };
    for rates in [
        vec![0.5, 0.4, 0.3],
        vec![-0.1, 0.0, 0.0],
        vec![0.1, 0.1],
        vec![f64::NAN, 0.0, 0.0],
    ] {
        assert!(matches!(
            run(&ok, &with(rates)),
            Err(Error::Task(TaskError::BadRates { .. }))
        ));
    }
    for joints in [vec![0], vec![4], vec![2, 2], vec![]] {
        let o = TaskOptions {
            joints: Some(joints),
            ..Default::default()
        };
        assert!(matches!(
            run(&ok, &o),
            Err(Error::Task(TaskError::BadJoints { .. }))
        ));
    }
    assert!(matches!(
        run(&[], &TaskOptions::default()),
        Err(Error::Task(TaskError::NoTargets))
    ));
    assert!(matches!(
        run(&[vec![1.0, 2.0, 3.0]], &TaskOptions::default()),
        Err(Error::Task(TaskError::BadTarget { index: 1, .. }))
    ));
    assert!(matches!(
        run(&[vec![1.0, f64::INFINITY]], &TaskOptions::default()),
        Err(Error::Task(TaskError::BadTarget { .. }))
    ));
}

/// Base placement: turning the base about gravity and moving it moves the verdicts exactly as
/// moving the targets the other way does (the paper's spatial arm with gravity along -z, targets
/// placed from the base frame into the world by the pose), and the best pose is the one that
/// keeps the most.
#[test]
fn moving_the_base_moves_the_verdicts_as_moving_the_targets_the_other_way() {
    use freeswing::task::{BasePose, place_base};
    let chain = arm("paper-spatial")
        .with_gravity(freeswing::Vec3::new(0.0, 0.0, -9.81))
        .unwrap();
    let mut rng = SplitMix64::new(11);
    let local: Vec<Vec<f64>> = (0..16)
        .map(|_| (0..3).map(|_| 3.0 * (2.0 * rng.unit() - 1.0)).collect())
        .collect();
    let pose = BasePose {
        x: 0.7,
        y: -0.4,
        z: 0.2,
        yaw: 0.9,
        ..Default::default()
    };
    let (s, c) = (pose.yaw.sin(), pose.yaw.cos());
    let world: Vec<Vec<f64>> = local
        .iter()
        .map(|p| {
            vec![
                c * p[0] - s * p[1] + pose.x,
                s * p[0] + c * p[1] + pose.y,
                p[2] + pose.z,
            ]
        })
        .collect();
    let opts = TaskOptions {
        rates: Some(vec![0.1; 4]),
        ..Default::default()
    };
    let here = study(&chain, LimitPolicy::Respect, &local, &opts, &|_, _| {}).unwrap();
    let far = BasePose {
        x: 20.0,
        ..Default::default()
    };
    let p = place_base(
        &chain,
        LimitPolicy::Respect,
        &world,
        &[far, pose],
        &opts,
        &|_, _| {},
    )
    .unwrap();
    assert_eq!(p.best, 1);
    assert_eq!(p.ranking, vec![1, 0]);
    assert_eq!(p.candidates[0].healthy_reached, 0);
    let moved = &p.study;
    for (a, b) in here.targets.iter().zip(&moved.targets) {
        for (u, v) in a.joints.iter().zip(&b.joints) {
            assert_eq!(u.verdict, v.verdict, "{:?}", a.point);
        }
        assert_eq!(a.probability, b.probability);
    }
    assert_eq!(p.candidates[1].expected_share, here.expected_share);
    // A planar arm's base stays in its plane.
    let planar = arm("paper-planar");
    let tilted = BasePose {
        roll: 0.1,
        ..Default::default()
    };
    assert!(matches!(
        place_base(
            &planar,
            LimitPolicy::Respect,
            &[vec![1.0, 1.0]],
            &[tilted],
            &opts,
            &|_, _| {}
        ),
        Err(Error::Task(TaskError::BadPose { .. }))
    ));
}

/// Targets from meshes and point clouds: the same three vertices read from an ASCII STL (each
/// triangle repeats them: exact repeats dropped), an OBJ and an ASCII PLY, and from a list; a
/// spacing and a largest count thin them; a planar arm's vertices must lie in z = 0; broken
/// files are refused with the file named.
#[test]
fn targets_are_read_from_lists_meshes_and_point_clouds() {
    use freeswing::task::{Thinning, read_targets};
    let dir = std::env::temp_dir().join(format!("freeswing-task-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let stl = write(
        "t.stl",
        "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0.5 0 0.25\nvertex 0 0.5 0.25\nvertex 0.5 0.5 1\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0.5 0 0.25\nvertex 0.5 0.5 1\nvertex 0 0.5 0.25\nendloop\nendfacet\nendsolid t\n",
    );
    let obj = write(
        "t.obj",
        "v 0.5 0 0.25\nv 0 0.5 0.25\nv 0.5 0.5 1\nf 1 2 3\n",
    );
    let ply = write(
        "t.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0.5 0 0.25\n0 0.5 0.25\n0.5 0.5 1\n",
    );
    let list = write("t.txt", "# three\n0.5,0,0.25\n0,0.5,0.25\n\n0.5,0.5,1\n");
    let want = vec![
        vec![0.5, 0.0, 0.25],
        vec![0.0, 0.5, 0.25],
        vec![0.5, 0.5, 1.0],
    ];
    let all = Thinning::default();
    for p in [&stl, &obj, &ply, &list] {
        let mut got = read_targets(p, 3, &all).unwrap();
        got.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let mut w = want.clone();
        w.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(got, w, "{}", p.display());
    }
    // One per cube of 1 m: the first two share one; at most 2 evenly.
    let spaced = Thinning {
        spacing: Some(1.0),
        max_targets: None,
    };
    assert_eq!(read_targets(&list, 3, &spaced).unwrap().len(), 2);
    let two = Thinning {
        spacing: None,
        max_targets: Some(2),
    };
    assert_eq!(
        read_targets(&list, 3, &two).unwrap(),
        vec![want[0].clone(), want[1].clone()]
    );
    for (p, rows, says) in [
        (&obj, 2, "z = 0"),
        (
            &write(
                "bad.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
            ),
            3,
            "no scalar x, y and z",
        ),
        (&write("bad.txt", "1,2\n"), 3, "line 1"),
        (&write("empty.txt", "# nothing\n"), 3, "no target"),
        (&dir.join("missing.obj"), 3, "missing.obj"),
    ] {
        let e = read_targets(p, rows, &all).unwrap_err();
        assert!(e.to_string().contains(says), "{}: {e}", p.display());
        assert!(e.to_string().contains("targets file"), "{e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
