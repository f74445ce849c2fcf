//! Real arms traced completely, and their regions, on UR3, UR5, UR10, the Panda, the iiwa and
//! the Kinova Jaco (fixtures/urdf, licences in SOURCES.md). In a slice, every extreme of the tip
//! over the rests in the slice that an independent search finds (a different seed from the one
//! that aimed the trace's starts) lies within 1e-3 x reach of a traced curve, for the stable rests
//! and for all of them. Extremes with the failed joint on a stop are left out: there a free rest
//! meets a stop rest, and the set of rests goes on past it (such points bound nothing). Every
//! arm's regions say what independent solves find at grid points clear of their boundaries, and
//! hold every rest a brute-force sampler (no solver, no tracer) finds near the slice.

use freeswing::trace::{Extreme, ExtremeOptions, extremes};
use freeswing::{Chain, Failure, LoadOptions, Plane, Trace, TraceOptions};
use std::path::Path;

fn load(dir_file: &str, tip: &str) -> Chain {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/urdf")
        .join(dir_file);
    let opts = LoadOptions {
        tip: Some(tip.into()),
        ..Default::default()
    };
    freeswing::load(path.to_str().unwrap(), &opts)
        .unwrap()
        .chain
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(a: &[f64; 3], b: &[f64; 3], p: &[f64; 3]) -> f64 {
    let ab: Vec<f64> = (0..3).map(|i| b[i] - a[i]).collect();
    let ap: Vec<f64> = (0..3).map(|i| p[i] - a[i]).collect();
    let l2: f64 = ab.iter().map(|x| x * x).sum();
    let t = if l2 > 0.0 {
        (ab.iter().zip(&ap).map(|(x, y)| x * y).sum::<f64>() / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (0..3)
        .map(|i| (ap[i] - t * ab[i]).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn distance_to_trace(t: &Trace, p: &[f64; 3]) -> f64 {
    t.curves
        .iter()
        .flat_map(|c| c.points.windows(2))
        .map(|w| segment_distance(&w[0].tip, &w[1].tip, p))
        .fold(f64::INFINITY, f64::min)
}

/// Traces `failure` in `plane` and checks every converged extreme of an independent search.
/// Returns (extremes checked, of them stable-only) for the caller's expectations.
fn traced_boundary_holds_every_extreme(chain: &Chain, joint: usize, plane: &str) -> (usize, usize) {
    let failure = Failure::from_number(chain, joint).unwrap();
    let plane: Plane = plane.parse().unwrap();
    let t = freeswing::trace::trace(&failure, Some(plane), &TraceOptions::default()).unwrap();
    // The independent search: another seed, and the defaults of this test's writing (not
    // whatever the tracer's defaults become).
    let check = ExtremeOptions {
        directions: 16,
        starts: 3,
        seed: 7,
        max_iterations: 1000,
    };
    let found = extremes(&failure, Some(plane), &check).unwrap();
    let reach = chain.reach().unwrap();
    let counted: Vec<&Extreme> = found
        .iter()
        .filter(|e| e.converged && e.bounds.iter().all(|b| b.joint != failure.joint()))
        .collect();
    let mut far = Vec::new();
    for e in &counted {
        // Each is a rest in the slice within the limits.
        assert!(chain.within_limits(&e.q), "{:?}", e.q);
        let tip = freeswing::Vec3::from(e.tip);
        assert!((plane.normal().dot(&tip) - plane.offset()).abs() < 1e-9);
        let d = distance_to_trace(&t, &e.tip);
        if d > 1e-3 * reach {
            far.push(format!(
                "the extreme at {:?} (stable only: {}, {:?}, bounds {:?}, on the margin: {}, \
                 q {:?}) is {d:.2e} m from every traced curve",
                e.tip, e.stable_only, e.stability, e.bounds, e.on_margin, e.q
            ));
        }
    }
    assert!(
        far.is_empty(),
        "{} joint {joint} {plane:?}: {} of {} extremes off the trace:\n{}",
        chain.name(),
        far.len(),
        counted.len(),
        far.join("\n")
    );
    let stable = counted.iter().filter(|e| e.stable_only).count();
    (counted.len(), stable)
}

/// [`traced_boundary_holds_every_extreme`] for the arm in `file` with `tip`, with at least
/// `least` extremes converged, `least_stable` of them over the stable rests only.
fn boundary_holds_every_extreme(
    file: &str,
    tip: &str,
    joint: usize,
    plane: &str,
    least: usize,
    least_stable: usize,
) {
    let arm = load(file, tip);
    let (checked, stable) = traced_boundary_holds_every_extreme(&arm, joint, plane);
    assert!(checked >= least, "only {checked} extremes converged");
    assert!(stable >= least_stable, "only {stable} stable extremes");
}

#[test]
fn ur10_shoulder_failure_boundary_is_complete() {
    let arm = load("ur10/ur10_robot.urdf", "tool0");
    // The last joint moves nothing (tool0 on its axis): inert, and held by the tracer.
    assert_eq!(
        arm.inert_joints()
            .iter()
            .map(|j| j.number())
            .collect::<Vec<_>>(),
        vec![6]
    );
    boundary_holds_every_extreme("ur10/ur10_robot.urdf", "tool0", 2, "z=0.5", 16, 0);
}

#[test]
fn ur10_elbow_failure_boundary_is_complete() {
    boundary_holds_every_extreme("ur10/ur10_robot.urdf", "tool0", 3, "z=0.3", 16, 1);
}

#[test]
fn ur3_elbow_failure_boundary_is_complete() {
    boundary_holds_every_extreme("ur3/ur3_robot.urdf", "tool0", 3, "z=0.2", 16, 1);
}

#[test]
fn ur5_wrist_2_failure_bears_no_torque_and_says_so() {
    // The UR URDFs put the wrist masses on wrist 2's axis: gravity puts no torque on it in any
    // configuration, every configuration is a neutral rest, and there is nothing to trace (the
    // fold equations hold everywhere: traced, 36 "fold" curves of 36,000 points each wandered
    // all over the slice and spent their budgets, 17 s).
    let arm = load("ur5/ur5_robot.urdf", "tool0");
    let failure = Failure::from_number(&arm, 5).unwrap();
    assert!(failure.bears_no_torque());
    // Independently: the gravity torque on wrist 2 vanishes to rounding at irregular
    // configurations, while wrist 1's does not.
    let mut ws = freeswing::FailureWorkspace::new(&failure);
    let wrist_1 = Failure::from_number(&arm, 4).unwrap();
    let mut ws1 = freeswing::FailureWorkspace::new(&wrist_1);
    let mut largest_1: f64 = 0.0;
    for s in 0..50 {
        let q: Vec<f64> = (0..6)
            .map(|i| (0.37 + 1.91 * (s * 6 + i) as f64).sin() * 3.0)
            .collect();
        ws.update(&q).unwrap();
        assert!(ws.tau().abs() < 1e-12, "tau_5 {} at {q:?}", ws.tau());
        ws1.update(&q).unwrap();
        largest_1 = largest_1.max(ws1.tau().abs());
    }
    assert!(largest_1 > 0.1, "tau_4 at most {largest_1}");
    let e = freeswing::trace::trace(&failure, "x=0.3".parse().ok(), &TraceOptions::default())
        .unwrap_err();
    assert!(
        matches!(e, freeswing::trace::TraceError::NoTorque { joint: 5 }),
        "{e}"
    );
    assert!(e.to_string().contains("joint 5 bears no gravity torque"));
    // Every other joint of the arm bears torque.
    for k in [1, 2, 3, 4] {
        assert!(!Failure::from_number(&arm, k).unwrap().bears_no_torque());
    }
}

#[test]
fn iiwa_elbow_failure_boundary_is_complete() {
    boundary_holds_every_extreme("kuka_iiwa/model.urdf", "lbr_iiwa_link_7", 3, "z=0.5", 32, 8);
}

#[test]
fn iiwa_elbow_failure_boundary_is_complete_at_its_corners() {
    // Low slice: an extreme holds joints 1, 3 and 6 at limits; with joint 7 held (negligible)
    // the set with joint 5 at its limit too is no curve, and the boundary turns there onto the
    // curve with joint 5 released and 6 held (traced only since corners are turned).
    boundary_holds_every_extreme(
        "kuka_iiwa/model.urdf",
        "lbr_iiwa_link_7",
        4,
        "z=0.2",
        40,
        20,
    );
}

#[test]
fn panda_upper_arm_failure_boundary_is_complete_at_its_corners() {
    // Joint 3 failed, low slice: an extreme holds joints 1, 2, 4 and 6 at limits, on a curve
    // reached only where a curve holding more limits releases one (traced only since releases
    // are read).
    boundary_holds_every_extreme(
        "franka_panda/panda.urdf",
        "panda_hand_tcp",
        3,
        "z=0.2",
        30,
        10,
    );
}

#[test]
fn iiwa_elbow_failure_boundary_is_complete_in_a_vertical_slice() {
    // Its corner extreme with joints 1 and 2 on their limits (q1 = +170 degrees) is found by
    // the trace's own extreme search only with six runs per direction (TRACE_EXTREME_STARTS).
    boundary_holds_every_extreme(
        "kuka_iiwa/model.urdf",
        "lbr_iiwa_link_7",
        4,
        "x=0.3",
        64,
        32,
    );
}

#[test]
fn iiwa_shoulder_failure_boundary_is_complete() {
    // One extreme holds joint 1 at its upper limit; the trace finds the curves holding it at the
    // lower one, and turns them (joint 1's axis is along gravity and the slice's normal).
    boundary_holds_every_extreme("kuka_iiwa/model.urdf", "lbr_iiwa_link_7", 2, "z=0.5", 32, 0);
}

#[test]
fn kinova_wrist_failure_boundary_is_complete() {
    // The outer boundary is the nearly straight arm's fold (19 of 68 extremes lay off the trace
    // before the negligible last joint was held).
    boundary_holds_every_extreme(
        "kinova/kinova.urdf",
        "j2s6s200_end_effector",
        5,
        "x=0.3",
        32,
        8,
    );
}

#[test]
fn panda_elbow_failure_boundary_is_complete() {
    // The outer boundary of the stable rests at z = 0.5 is a stability boundary (the margin
    // reaches zero while J has full rank), at r = 0.8747 m.
    boundary_holds_every_extreme(
        "franka_panda/panda.urdf",
        "panda_hand_tcp",
        4,
        "z=0.5",
        32,
        16,
    );
}

#[test]
fn panda_elbow_failure_boundary_is_complete_at_its_wrist_edge() {
    // Vertical slice: an extreme holds joints 1, 3 and 6 at limits with joint 7 (the tip on its
    // axis, the hand a little off it) inside its range, where d tau_4 / d q_7 = 0: the edge of
    // the sheet swept by the curves holding joint 7 at each value, 1.45 mm beyond those at its
    // limits (traced only since those curves seed that edge).
    boundary_holds_every_extreme(
        "franka_panda/panda.urdf",
        "panda_hand_tcp",
        4,
        "x=0.3",
        50,
        25,
    );
}

#[test]
fn ur10_regions_are_labelled_as_independent_solves_find() {
    let arm = load("ur10/ur10_robot.urdf", "tool0");
    regions_agree_with_independent_solves(&arm, 3, "z=0.3", 0.8);
}

#[test]
fn ur3_regions_are_labelled_as_independent_solves_find() {
    let arm = load("ur3/ur3_robot.urdf", "tool0");
    regions_agree_with_independent_solves(&arm, 3, "z=0.2", 0.5);
}

#[test]
fn panda_regions_are_labelled_as_independent_solves_find() {
    let arm = load("franka_panda/panda.urdf", "panda_hand_tcp");
    regions_agree_with_independent_solves(&arm, 4, "z=0.5", 0.9);
}

#[test]
fn kinova_regions_are_labelled_as_independent_solves_find() {
    // Joint 6 keeps the tip on its axis and its fingers nearly balance: it changes tau_5 by
    // 0.1 % of its scale, and the tracer holds it (the curves through it are lost otherwise:
    // 580 of 794 sampled rests then lay outside every region).
    let arm = load("kinova/kinova.urdf", "j2s6s200_end_effector");
    let failure = Failure::from_number(&arm, 5).unwrap();
    assert!(arm.inert_joints().is_empty());
    assert_eq!(
        failure
            .negligible_joints()
            .iter()
            .map(|j| j.number())
            .collect::<Vec<_>>(),
        vec![6]
    );
    regions_agree_with_independent_solves(&arm, 5, "x=0.3", 0.9);
}

#[test]
fn iiwa_regions_are_labelled_as_independent_solves_find() {
    let arm = load("kuka_iiwa/model.urdf", "lbr_iiwa_link_7");
    regions_agree_with_independent_solves(&arm, 4, "z=0.5", 0.9);
}

/// The regions of `joint`'s failure in `plane` (bounded by the stability curves too, as the CLI
/// does for a redundant arm) against independent 300-start solves on an 18 x 18 grid over
/// `[-half, half]^2`: at every point 0.01 m clear of every boundary the innermost region's
/// reachability (or, outside every region, none found) is what the solve finds.
fn regions_agree_with_independent_solves(arm: &Chain, joint: usize, plane: &str, half: f64) {
    use freeswing::rests::Reach;
    use freeswing::trace::CurveKind;
    use freeswing::{MethodChoice, PointSolver, RegionOptions, RegionsOptions, SolveOptions};
    let failure = Failure::from_number(arm, joint).unwrap();
    assert!(failure.redundancy() > 0);
    let plane: Plane = plane.parse().unwrap();
    let opts = RegionsOptions {
        trace: TraceOptions::default(),
        classify: RegionOptions::for_failure(&failure),
    };
    assert!(opts.classify.kinds.contains(&CurveKind::Stability));
    let (_, r) = freeswing::regions_of(&failure, Some(plane), &opts, &|_, _, _| {}).unwrap();
    assert!(r.regions.iter().any(|g| g.reach == Reach::Stable));
    assert!(r.regions.iter().any(|g| g.reach == Reach::UnstableOnly));
    let (sampled, stable, outside) =
        sampled_rests_lie_in_their_regions(&failure, plane, &r, 60_000);
    assert!(
        sampled > 200 && stable > 50,
        "only {sampled} sampled rests near the slice ({stable} stable)"
    );
    assert!(
        outside.is_empty(),
        "{} of {sampled} sampled rests are where no region says they are:\n{}",
        outside.len(),
        outside.join("\n")
    );
    let solver = PointSolver::new(
        &failure,
        MethodChoice::Numeric,
        SolveOptions {
            starts: 300,
            seed: 99,
            ..SolveOptions::default()
        },
    );
    let mut checked = 0;
    let mut disagreements = Vec::new();
    for i in 0..20 {
        for j in 0..20 {
            let c = [
                half * (2.0 * (i as f64 + 0.37) / 20.0 - 1.0),
                half * (2.0 * (j as f64 + 0.61) / 20.0 - 1.0),
            ];
            // The innermost region holding the point, kept 0.01 m from every boundary.
            let holder = r.holding(c);
            if r.clearance(c) < 0.01 {
                continue;
            }
            let expected = holder.map_or(Reach::NoneFound, |g| g.reach);
            let p = plane.lift(c);
            let found = solver.solve(&[p.x, p.y, p.z]).unwrap().reach();
            checked += 1;
            if found != expected {
                let label = holder.map_or("-", |g| g.label.as_str());
                disagreements.push(format!(
                    "{c:?}: region {label} says {expected:?}, a solve {found:?}"
                ));
            }
        }
    }
    assert!(checked > 150, "{checked} points");
    assert!(
        disagreements.is_empty(),
        "{} of {checked}:\n{}",
        disagreements.len(),
        disagreements.join("\n")
    );
}

/// A brute-force second method, independent of every solver and of the tracer: configurations
/// drawn uniformly within the limits for the actuated joints, the failed joint at every root of
/// `tau_K` over its range (a scan of 48 values, each sign change bisected) and on each stop that
/// holds; the rests whose tip lies within 5 mm of the slice are projected into it. Each one more
/// than 15 mm from every region boundary must lie in a region that says it is reachable, and a
/// stable one in a region that says so with a stable rest. Returns the rests checked, of them
/// stable, and the disagreements.
fn sampled_rests_lie_in_their_regions(
    failure: &Failure<'_>,
    plane: Plane,
    r: &freeswing::regions::Regions,
    samples: usize,
) -> (usize, usize, Vec<String>) {
    use freeswing::rests::Reach;
    use freeswing::{FailureWorkspace, Stability};
    let chain = failure.chain();
    let k = failure.joint().get();
    let range = |j: usize| {
        failure
            .limits(freeswing::JointIndex::new(j))
            .map_or((-std::f64::consts::PI, std::f64::consts::PI), |l| {
                (l.lower, l.upper)
            })
    };
    let mut rng = freeswing::polyroot::rng::SplitMix64::new(0);
    let mut uniform = || rng.unit();
    let mut ws = FailureWorkspace::new(failure);
    let mut rests: Vec<([f64; 2], bool)> = Vec::new();
    let mut near_slice = |ws: &mut FailureWorkspace<'_>, q: &[f64], stable: bool| {
        ws.update(q).unwrap();
        let tip = *ws.gravity().kinematics().tip();
        if (plane.normal().dot(&tip) - plane.offset()).abs() < 5e-3 {
            rests.push((plane.project(&tip), stable));
        }
    };
    let (lo, hi) = range(k);
    let grid = 48;
    for _ in 0..samples {
        let mut q: Vec<f64> = (0..chain.dof())
            .map(|j| {
                let (a, b) = range(j);
                a + (b - a) * uniform()
            })
            .collect();
        let tau_at = |ws: &mut FailureWorkspace<'_>, q: &mut Vec<f64>, v: f64| {
            q[k] = v;
            ws.update(q).unwrap();
            ws.tau()
        };
        let mut prev = (lo, tau_at(&mut ws, &mut q, lo));
        for i in 1..=grid {
            let v = lo + (hi - lo) * i as f64 / grid as f64;
            let t = tau_at(&mut ws, &mut q, v);
            if prev.1.signum() != t.signum() {
                let (mut a, mut fa, mut b) = (prev.0, prev.1, v);
                for _ in 0..40 {
                    let m = 0.5 * (a + b);
                    let fm = tau_at(&mut ws, &mut q, m);
                    if fm.signum() == fa.signum() {
                        (a, fa) = (m, fm);
                    } else {
                        b = m;
                    }
                }
                q[k] = 0.5 * (a + b);
                ws.update(&q).unwrap();
                let stable = ws.stability().stability == Stability::Stable;
                near_slice(&mut ws, &q.clone(), stable);
            }
            prev = (v, t);
        }
        for &rest in failure.rests().iter().filter(|r| r.is_stop()) {
            let v = failure.stop_value(rest).unwrap();
            let t = tau_at(&mut ws, &mut q, v);
            if failure.torque_holds(rest, t) {
                near_slice(&mut ws, &q.clone(), true);
            }
        }
    }
    let mut checked = 0;
    let mut stable_checked = 0;
    let mut outside = Vec::new();
    for (c, stable) in rests {
        if r.clearance(c) < 0.015 {
            continue;
        }
        checked += 1;
        stable_checked += usize::from(stable);
        let holder = r.holding(c);
        let reach = holder.map_or(Reach::NoneFound, |g| g.reach);
        let fits = matches!(
            (stable, reach),
            (true, Reach::Stable) | (false, Reach::Stable | Reach::UnstableOnly)
        );
        if !fits {
            let label = holder.map_or("-", |g| g.label.as_str());
            let kind = if stable { "stable" } else { "unstable" };
            outside.push(format!(
                "a {kind} rest at {c:?} lies in region {label} ({reach:?})"
            ));
        }
    }
    (checked, stable_checked, outside)
}

/// The sweep behind docs/boundaries.md ("What is not promised"): the Panda and the iiwa with
/// joints 2, 3 and 4 failed in z = 0.2, z = 0.5 and x = 0.3, each slice's traced boundary against
/// the independent extremes; every slice is run and the misses are listed together. Slow (a
/// minute and a half on two cores): `cargo test --release -p freeswing --test facade -- --ignored
/// sweep_of_the_panda`.
#[test]
#[ignore = "slow: the 18-slice sweep of docs/boundaries.md"]
fn sweep_of_the_panda_and_iiwa_boundaries_holds_every_extreme() {
    let mut misses = Vec::new();
    for (file, tip) in [
        ("franka_panda/panda.urdf", "panda_hand_tcp"),
        ("kuka_iiwa/model.urdf", "lbr_iiwa_link_7"),
    ] {
        let arm = load(file, tip);
        for joint in 2..=4 {
            for plane in ["z=0.2", "z=0.5", "x=0.3"] {
                let run = std::panic::catch_unwind(|| {
                    traced_boundary_holds_every_extreme(&arm, joint, plane)
                });
                match run {
                    Ok((checked, stable)) => {
                        eprintln!(
                            "{file} joint {joint} {plane}: {checked} extremes ({stable} stable only), all on the trace"
                        );
                    }
                    Err(e) => {
                        let why = e
                            .downcast_ref::<String>()
                            .cloned()
                            .unwrap_or_else(|| "panicked".into());
                        misses.push(format!("{file} joint {joint} {plane}: {why}"));
                    }
                }
            }
        }
    }
    assert!(misses.is_empty(), "{}", misses.join("\n"));
}

/// What a slice's stable counts looked like against independent solves
/// ([`stable_counts_against_solves`]).
struct StableSweep {
    /// Grid points in a region, clear of every boundary, whose solve was complete.
    checked: usize,
    /// Of them, in a region marked `stable_certain`.
    certain: usize,
    /// Points whose region's stable count (or number of rests) differs from the solve's, in a
    /// region not marked certain for it: allowed, reported.
    uncertain_wrong: usize,
    /// Points where a region marked certain is wrong: never allowed.
    wrong: Vec<String>,
}

/// The stability sweep of issue 32 (docs/json.md): the regions of `joint`'s failure in
/// `plane`, bounded by the stability curves too, against independent solves on an `n x n` grid
/// over the reach: at every point clear of every boundary by 1 % of the reach and inside a
/// region, a region marked `certain` must have the solve's number of rests and one marked
/// `stable_certain` its number of stable rests. Points whose solve is not complete are left out.
fn stable_counts_against_solves(arm: &Chain, joint: usize, plane: &str, n: usize) -> StableSweep {
    use freeswing::gravity::Stability;
    use freeswing::trace::CurveKind;
    use freeswing::{MethodChoice, PointSolver, RegionOptions, RegionsOptions, SolveOptions};
    let failure = Failure::from_number(arm, joint).unwrap();
    let plane: Plane = plane.parse().unwrap();
    let mut classify = RegionOptions::for_failure(&failure);
    if !classify.kinds.contains(&CurveKind::Stability) {
        classify.kinds.push(CurveKind::Stability);
    }
    let opts = RegionsOptions {
        trace: TraceOptions::default(),
        classify,
    };
    let (_, r) = freeswing::regions_of(&failure, Some(plane), &opts, &|_, _, _| {}).unwrap();
    let solver = PointSolver::new(&failure, MethodChoice::Automatic, SolveOptions::default());
    let reach = arm.reach().unwrap();
    let mut sweep = StableSweep {
        checked: 0,
        certain: 0,
        uncertain_wrong: 0,
        wrong: Vec::new(),
    };
    for i in 0..n {
        for j in 0..n {
            let c = [
                reach * (2.0 * (i as f64 + 0.5) / n as f64 - 1.0),
                reach * (2.0 * (j as f64 + 0.5) / n as f64 - 1.0),
            ];
            if r.clearance(c) < 0.01 * reach {
                continue;
            }
            let Some(g) = r.holding(c) else { continue };
            let p = plane.lift(c);
            let s = solver.solve(&[p.x, p.y, p.z]).unwrap();
            if !s.complete {
                continue;
            }
            let stable = s
                .rests
                .iter()
                .filter(|x| x.stability == Stability::Stable)
                .count();
            sweep.checked += 1;
            sweep.certain += usize::from(g.stable_certain);
            let all_wrong = s.rests.len() != g.all;
            let stable_wrong = stable != g.stable;
            if (g.certain && all_wrong) || (g.stable_certain && stable_wrong) {
                sweep.wrong.push(format!(
                    "{:?}: region {} says {} rests, {} stable; a solve finds {}, {stable}",
                    [p.x, p.y, p.z],
                    g.label,
                    g.all,
                    g.stable,
                    s.rests.len()
                ));
            } else if all_wrong || stable_wrong {
                sweep.uncertain_wrong += 1;
            }
        }
    }
    sweep
}

/// The URDF arm `file` cut at `tip`, with `gravity` (a floor mount: `[0, 0, -9.81]`).
fn load_mounted(file: &str, tip: &str, gravity: [f64; 3]) -> Chain {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/urdf")
        .join(file);
    let opts = LoadOptions {
        tip: Some(tip.into()),
        gravity: Some(freeswing::Vec3::new(gravity[0], gravity[1], gravity[2])),
        ..Default::default()
    };
    freeswing::load(path.to_str().unwrap(), &opts)
        .unwrap()
        .chain
}

/// The stability sweep behind docs/json.md ("What `certain` guarantees"): `paper-spatial` with
/// joints 1, 3 and 4 failed in z = 0.5, 1 and 1.5 and the tilted plane `0.6,0,0.8,1`, and
/// four-joint cuts of real arms with their limits (the UR10, UR5 and UR3 to `wrist_1_link`,
/// joints 2 and 3: cuts whose rests are isolated, so that solves are complete), on the floor and on a wall (gravity along the base's
/// x), each slice's regions against independent solves on a 30 x 30 grid; every slice is run
/// and the wrong certain labels are listed together. Slow (about two minutes on two cores):
/// `cargo test --release -p freeswing --test facade -- --ignored stability_sweep --nocapture`.
#[test]
#[ignore = "slow: the stability sweep of docs/json.md"]
fn stability_sweep_finds_no_wrong_certain_label() {
    let floor = [0.0, 0.0, -9.81];
    let wall = [9.81, 0.0, 0.0];
    let mut cases: Vec<(String, Chain, usize, &str)> = Vec::new();
    let spatial = freeswing::model::embedded::load("paper-spatial").unwrap();
    for joint in [1, 3, 4] {
        for plane in ["z=0.5", "z=1", "z=1.5", "0.6,0,0.8,1"] {
            cases.push(("paper-spatial".into(), spatial.clone(), joint, plane));
        }
    }
    for (file, tip, joints, planes) in [
        (
            "ur10/ur10_robot.urdf",
            "wrist_1_link",
            [2, 3],
            ["z=0.3", "x=0.4"],
        ),
        (
            "ur5/ur5_robot.urdf",
            "wrist_1_link",
            [2, 3],
            ["z=0.2", "x=0.3"],
        ),
        (
            "ur3/ur3_robot.urdf",
            "wrist_1_link",
            [2, 3],
            ["z=0.15", "x=0.2"],
        ),
    ] {
        for (mount, gravity) in [("floor", floor), ("wall", wall)] {
            let arm = load_mounted(file, tip, gravity);
            for joint in joints {
                for plane in planes {
                    cases.push((format!("{file} ({mount})"), arm.clone(), joint, plane));
                }
            }
        }
    }
    let (mut wrong, mut checked, mut certain) = (Vec::new(), 0, 0);
    for (name, arm, joint, plane) in &cases {
        let s = stable_counts_against_solves(arm, *joint, plane, 30);
        eprintln!(
            "{name} joint {joint} {plane}: {} points, {} in stable-certain regions, {} wrong where not certain, {} wrong where certain",
            s.checked,
            s.certain,
            s.uncertain_wrong,
            s.wrong.len()
        );
        checked += s.checked;
        certain += s.certain;
        wrong.extend(
            s.wrong
                .into_iter()
                .map(|w| format!("{name} joint {joint} {plane}: {w}")),
        );
    }
    eprintln!(
        "{} slices: {checked} points, {certain} in stable-certain regions, {} wrong certain labels",
        cases.len(),
        wrong.len()
    );
    assert!(checked > 5_000, "only {checked} points checked");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
