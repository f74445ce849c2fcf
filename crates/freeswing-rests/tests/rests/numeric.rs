//! The numeric zero-torque solver against the polynomial method (planar) and the paper's Figure
//! 10 (spatial).

use freeswing_gravity::Stability;
use freeswing_model::{Failure, embedded};
use freeswing_rests::RestsError;
use freeswing_rests::{PlanarFailure, SolutionSet};
use freeswing_rests::{SolveOptions, solve_zero_torque};

#[test]
fn numeric_solver_finds_every_polynomial_solution_on_the_paper_arm() {
    let arm = embedded::load("paper-planar").unwrap();
    for k in 1..=3 {
        let failure = Failure::from_number(&arm, k).unwrap();
        let planar = PlanarFailure::new(&failure).unwrap();
        for p in [
            [0.41, -1.01],
            [1.2, -0.8],
            [-0.5, -2.1],
            [0.3, 0.4],
            [2.0, -1.5],
        ] {
            let SolutionSet::Finite(exact) = planar.solve(p).unwrap() else {
                panic!()
            };
            let num = solve_zero_torque(&failure, &p, &SolveOptions::default()).unwrap();
            assert_eq!(num.solutions.len(), exact.len(), "k={k} p={p:?}");
            for e in &exact {
                let hit = num.solutions.iter().find(|s| {
                    s.q.iter().zip(&e.q).all(|(a, b)| {
                        ((a - b + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                            - std::f64::consts::PI)
                            .abs()
                            < 1e-6
                    })
                });
                let hit = hit.unwrap_or_else(|| panic!("k={k} p={p:?}: {e:?} not found"));
                assert_eq!(hit.stability == Stability::Stable, e.stable);
                assert!(hit.residual < 1e-9);
            }
        }
    }
}

#[test]
fn figure_10_two_stable_configurations_at_the_letter_a() {
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 1).unwrap();
    let num = solve_zero_torque(&failure, &[0.9, -2.6, 1.0], &SolveOptions::default()).unwrap();
    assert_eq!(num.solutions.len(), 2, "{:?}", num.solutions);
    assert!(
        num.solutions
            .iter()
            .all(|s| s.stability == Stability::Stable)
    );
    assert!(!num.redundant);
}

#[test]
fn bad_points_are_errors() {
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 1).unwrap();
    assert!(matches!(
        solve_zero_torque(&failure, &[0.9, -2.6], &SolveOptions::default()),
        Err(RestsError::PointDimension {
            expected: 3,
            got: 2
        })
    ));
    assert!(matches!(
        solve_zero_torque(&failure, &[0.9, f64::NAN, 1.0], &SolveOptions::default()),
        Err(RestsError::NonFinitePoint { .. })
    ));
}
