//! The numeric solver's Levenberg-Marquardt steps allocate nothing (issue 17): at a point within
//! the reach of `paper-spatial` with joint 2 failed and no rest there, every start runs its steps
//! to the iteration cap or its stall test, and the allocations per start stay a small constant
//! (the start's configuration) however many steps it takes.
#![allow(missing_docs, clippy::unwrap_used)]

use freeswing_model::{Failure, embedded};
use freeswing_rests::{SolveOptions, solve_zero_torque};

/// Allocations made on this thread while `f` runs (the counting allocator is
/// `allocation-counter`'s).
fn allocations(f: impl FnOnce()) -> u64 {
    allocation_counter::measure(f).count_total
}

#[test]
fn levenberg_marquardt_steps_allocate_nothing() {
    let arm = embedded::load("paper-spatial").unwrap();
    let failure = Failure::from_number(&arm, 2).unwrap();
    let point = [-2.0, -2.0, 1.5];
    let run = |starts: usize, max_iterations: usize| {
        let opts = SolveOptions {
            starts,
            max_iterations,
            ..SolveOptions::default()
        };
        let mut solutions = 0;
        let count = allocations(|| {
            solutions = solve_zero_torque(&failure, &point, &opts)
                .unwrap()
                .solutions
                .len();
        });
        assert_eq!(solutions, 0, "the point has no rest");
        count
    };
    run(1, 1);
    let (few, many) = (run(20, 100), run(60, 100));
    let per_start = (many - few) as f64 / 40.0;
    // A start draws its configuration (one vector); its steps (tens of them, to the cap or the
    // stall test) add nothing.
    assert!(per_start <= 2.0, "{per_start} allocations per start");
    // And a longer budget costs no allocation either.
    assert_eq!(run(20, 100), run(20, 400));
}
