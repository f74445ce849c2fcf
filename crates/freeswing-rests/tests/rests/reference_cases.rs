//! The polynomial method against `fixtures/reference/planar-cases.json` (an independent planar
//! solver): numbers of stable and of all solutions exactly, the angles to 1e-6, the pseudomasses
//! and the coefficients of eq. 15; homotopy continuation and the interval search on the same
//! cases (numbers of solutions and the angles).

use freeswing_model::{Chain, DhConvention, DhLink, DhParams, Failure, Vec3};
use freeswing_rests::{PlanarArm, PlanarFailure, SolutionSet};
use serde_json::Value;
use std::f64::consts::PI;

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/reference/planar-cases.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn arr(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The reference's arm as a chain: link i of length l_i, mass m_i, centre of mass d_i from joint i.
pub(crate) fn chain(l: &[f64], m: &[f64], d: &[f64]) -> Chain {
    let rows = (0..3)
        .map(|i| {
            DhLink::revolute(
                DhParams {
                    a: l[i],
                    ..Default::default()
                },
                m[i],
                Vec3::new(d[i] - l[i], 0.0, 0.0),
            )
        })
        .collect();
    Chain::from_dh(
        "reference",
        DhConvention::Standard,
        rows,
        Vec3::new(0.0, -9.81, 0.0),
        Vec3::zeros(),
    )
    .unwrap()
}

fn wrapped_diff(a: f64, b: f64) -> f64 {
    ((a - b + PI).rem_euclid(2.0 * PI) - PI).abs()
}

#[test]
fn every_reference_case_matches() {
    let r = reference();
    let mut cases = 0;
    for arm in r["arms"].as_array().unwrap() {
        let (l, m, d) = (arr(&arm["l"]), arr(&arm["m"]), arr(&arm["d"]));
        let c = chain(&l, &m, &d);
        let planar = PlanarArm::from_chain(&c).unwrap();
        for (kname, fj) in arm["failed_joints"].as_object().unwrap() {
            let k = c.joint_number(kname.parse().unwrap()).unwrap();
            let pm = planar.pseudomasses(k).unwrap();
            let method = PlanarFailure::new(&Failure::new(&c, k).unwrap()).unwrap();
            for (a, b) in pm.iter().zip(arr(&fj["pseudomasses"])) {
                assert!(
                    (a - b).abs() < 1e-12,
                    "{} k={kname}: pseudomasses {pm:?}",
                    arm["name"]
                );
            }
            for case in fj["cases"].as_array().unwrap() {
                let p = arr(&case["p"]);
                let p = [p[0], p[1]];
                let label = format!("{} k={kname} p={p:?}", arm["name"]);
                // eq. 15's coefficients, c1^0 .. c1^6.
                let poly = method.polynomial(p).unwrap();
                let expected = arr(&case["poly_coef_c1"]);
                let scale = expected.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                for (i, e) in expected.iter().enumerate() {
                    assert!(
                        (poly.coefficient(i) - e).abs() <= 1e-9 * scale,
                        "{label}: coefficient {i}: {} vs {e}",
                        poly.coefficient(i)
                    );
                }
                assert!(poly.degree().unwrap_or(0) <= 6);
                let SolutionSet::Finite(sols) = method.solve(p).unwrap() else {
                    panic!("{label}: infinite")
                };
                let n_all: usize = sols.iter().map(|s| s.multiplicity).sum();
                let n_stable: usize = sols
                    .iter()
                    .filter(|s| s.stable)
                    .map(|s| s.multiplicity)
                    .sum();
                assert_eq!(
                    n_all,
                    case["n_all"].as_u64().unwrap() as usize,
                    "{label}: all {sols:?}"
                );
                assert_eq!(
                    n_stable,
                    case["n_stable"].as_u64().unwrap() as usize,
                    "{label}: stable"
                );
                let counts = method.count(p).unwrap();
                assert_eq!((counts.all, counts.stable), (n_all, n_stable));
                for e in case["solutions"].as_array().unwrap() {
                    let q = arr(&e["q"]);
                    let stable = e["stable"].as_bool().unwrap();
                    let hit = sols
                        .iter()
                        .find(|s| (0..3).all(|i| wrapped_diff(s.q[i], q[i]) < 1e-6));
                    let hit = hit.unwrap_or_else(|| {
                        panic!("{label}: reference solution {q:?} not found in {sols:?}")
                    });
                    assert_eq!(hit.stable, stable, "{label}");
                    assert!(hit.residual < 1e-9);
                }
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 72);
}

/// The reference's number of solutions at `case`, and each of its configurations among `found`
/// (angles to 1e-6).
fn check_found(label: &str, case: &Value, found: &[Vec<f64>]) {
    assert_eq!(
        found.len(),
        case["n_all"].as_u64().unwrap() as usize,
        "{label}: {found:?}"
    );
    for e in case["solutions"].as_array().unwrap() {
        let q = arr(&e["q"]);
        assert!(
            found
                .iter()
                .any(|f| (0..3).all(|i| wrapped_diff(f[i], q[i]) < 1e-6)),
            "{label}: reference solution {q:?} not among {found:?}"
        );
    }
}

/// Homotopy continuation on the same cases: the reference's number of solutions, each of its
/// configurations among the certified ones (the reference counts a fold's double root twice;
/// a certificate needs a simple root, so such a case must be reported incomplete instead).
#[test]
fn every_reference_case_matches_by_homotopy() {
    use freeswing_polyroot::homotopy::{GenericSolutions, TrackOptions, solve_at};
    use freeswing_rests::ZeroTorqueSystem;
    let r = reference();
    let (mut cases, mut complete) = (0, 0);
    let opts = TrackOptions::default();
    for arm in r["arms"].as_array().unwrap() {
        let (l, m, d) = (arr(&arm["l"]), arr(&arm["m"]), arr(&arm["d"]));
        let c = chain(&l, &m, &d);
        for (kname, fj) in arm["failed_joints"].as_object().unwrap() {
            let k = c.joint_number(kname.parse().unwrap()).unwrap();
            let failure = Failure::new(&c, k).unwrap();
            let sys = ZeroTorqueSystem::free(&failure).unwrap();
            let generic = GenericSolutions::new(&sys, 11, &opts).unwrap();
            assert!(generic.is_complete(), "{} k={kname}", arm["name"]);
            for case in fj["cases"].as_array().unwrap() {
                let p = arr(&case["p"]);
                let label = format!("{} k={kname} p={p:?}", arm["name"]);
                let s = solve_at(&sys, &generic, &sys.parameters(&p, 0.0), &opts).unwrap();
                let found: Vec<Vec<f64>> = s
                    .real()
                    .map(|cert| sys.configuration(&cert.real_parts()))
                    .collect();
                cases += 1;
                if !s.complete {
                    continue;
                }
                complete += 1;
                check_found(&label, case, &found);
            }
        }
    }
    assert_eq!(cases, 72);
    // Folds are measure zero: the reference's points are generic.
    assert_eq!(complete, cases);
}

/// The interval search on the same cases: at each it decides, with the reference's number of
/// solutions and each of its configurations among the proved ones.
#[test]
fn every_reference_case_matches_by_the_interval_search() {
    use freeswing_polyroot::interval_search::{SearchOptions, SearchOutcome, search_real};
    use freeswing_rests::ZeroTorqueSystem;
    let r = reference();
    let mut cases = 0;
    for arm in r["arms"].as_array().unwrap() {
        let (l, m, d) = (arr(&arm["l"]), arr(&arm["m"]), arr(&arm["d"]));
        let c = chain(&l, &m, &d);
        for (kname, fj) in arm["failed_joints"].as_object().unwrap() {
            let k = c.joint_number(kname.parse().unwrap()).unwrap();
            let sys = ZeroTorqueSystem::free(&Failure::new(&c, k).unwrap()).unwrap();
            for case in fj["cases"].as_array().unwrap() {
                let p = arr(&case["p"]);
                let label = format!("{} k={kname} p={p:?}", arm["name"]);
                let search =
                    search_real(&sys, &sys.parameters(&p, 0.0), &SearchOptions::default()).unwrap();
                let SearchOutcome::Complete(roots) = search.outcome else {
                    panic!("{label}: undecided, {:?}", search.outcome)
                };
                let found: Vec<Vec<f64>> = roots.iter().map(|r| sys.configuration(&r.x)).collect();
                check_found(&label, case, &found);
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 72);
}
