//! The real-root finder against polynomials built from known roots (clusters and multiple roots
//! included) and against a second method: eigenvalues of the balanced companion matrix
//! (nalgebra's real Schur form).

use freeswing_polyroot::{Poly, RootError, real_roots};
use proptest::prelude::*;

/// Real eigenvalues in `[lo, hi]` of the balanced companion matrix of `p`, with imaginary part
/// below `imag_tol`.
fn companion_real_roots(p: &Poly, lo: f64, hi: f64, imag_tol: f64) -> Vec<f64> {
    let c = p.coefficients();
    let n = c.len() - 1;
    let lead = c[n];
    let mut a = vec![vec![0.0; n]; n];
    for j in 0..n {
        a[0][j] = -c[n - 1 - j] / lead;
    }
    for i in 1..n {
        a[i][i - 1] = 1.0;
    }
    // Parlett-Reinsch balancing with powers of two.
    for _ in 0..100 {
        let mut done = true;
        for i in 0..n {
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| a[i][j].abs()).sum();
            let col: f64 = (0..n).filter(|&j| j != i).map(|j| a[j][i].abs()).sum();
            if r == 0.0 || col == 0.0 {
                continue;
            }
            let mut f = 1.0;
            let s = r + col;
            let (mut rr, mut cc) = (r, col);
            while cc < rr / 2.0 {
                f *= 2.0;
                cc *= 2.0;
                rr /= 2.0;
            }
            while cc >= rr * 2.0 {
                f /= 2.0;
                cc /= 2.0;
                rr *= 2.0;
            }
            if (rr + cc) < 0.95 * s {
                done = false;
                for j in 0..n {
                    a[i][j] /= f;
                    a[j][i] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
    let m = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| a[i][j]);
    let mut out: Vec<f64> = m
        .complex_eigenvalues()
        .iter()
        .filter(|z| z.im.abs() <= imag_tol && z.re >= lo && z.re <= hi)
        .map(|z| z.re)
        .collect();
    out.sort_by(f64::total_cmp);
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn separated_known_roots_are_found(
        start in -1.6f64..0.5,
        gaps in proptest::collection::vec(0.02f64..0.8, 0..=7),
        scale in prop_oneof![Just(1.0), Just(1e-8), Just(1e8), -10.0f64..10.0],
    ) {
        let mut sorted = vec![start];
        for g in gaps {
            let last = sorted[sorted.len() - 1];
            sorted.push(last + g);
        }
        prop_assume!(scale != 0.0);
        prop_assume!(sorted.iter().all(|r| (r.abs() - 1.0).abs() > 1e-6));
        let p = Poly::from_roots(&sorted).unwrap().scale(scale);
        let found = real_roots(&p, -1.0..=1.0).unwrap();
        let inside: Vec<f64> = sorted.iter().copied().filter(|r| r.abs() <= 1.0).collect();
        prop_assert_eq!(found.len(), inside.len(), "{:?} vs {:?}", found, inside);
        for (f, r) in found.as_slice().iter().zip(&inside) {
            prop_assert!(f.is_simple());
            // A root is determined only to its condition number in the monomial basis: rounding
            // of the coefficients, about eps * sum |c_i| |r|^i, moves it by that over |p'(r)|.
            let (_, mag) = p.eval_with_magnitude(*r);
            let slope = p.derivative().eval(*r).abs();
            let tol = 1e-12 + 1e3 * f64::EPSILON * mag / slope;
            prop_assert!((f.x - r).abs() < tol, "{} vs {} (tolerance {})", f.x, r, tol);
        }
    }

    #[test]
    fn clusters_give_neither_spurious_nor_odd_counts(
        centre in -0.9f64..0.9,
        exponent in 1.0f64..15.0,
        others in proptest::collection::vec(-3.0f64..3.0, 0..=4),
        complex in any::<bool>(),
    ) {
        let gap = 10f64.powf(-exponent);
        let mut p = if complex {
            // (x - c)^2 + gap^2: a complex pair just off the axis.
            Poly::quadratic(centre * centre + gap * gap, -2.0 * centre, 1.0)
        } else {
            Poly::from_roots(&[centre - gap / 2.0, centre + gap / 2.0]).unwrap()
        };
        let mut others = others;
        others.retain(|o| (o - centre).abs() > 0.2 && (o.abs() - 1.0).abs() > 1e-3);
        // The other roots are separated ones: a cluster among them is a case of its own (above).
        others.sort_by(f64::total_cmp);
        others.dedup_by(|a, b| (*a - *b).abs() < 1e-3);
        p = p.checked_mul(&Poly::from_roots(&others).unwrap()).unwrap();
        let found = real_roots(&p, -1.0..=1.0).unwrap();
        let near: usize = found
            .as_slice()
            .iter()
            .filter(|r| (r.x - centre).abs() < gap + 1e-3)
            .map(|r| r.multiplicity)
            .sum();
        if complex {
            prop_assert!(near == 0 || near == 2, "complex pair gave {near}: {found:?}");
        } else {
            prop_assert_eq!(near, 2, "pair gave {}: {:?}", near, found);
        }
        let far = found.as_slice().iter().filter(|r| (r.x - centre).abs() >= gap + 1e-3).count();
        prop_assert_eq!(far, others.iter().filter(|o| o.abs() <= 1.0).count());
    }

    #[test]
    fn agrees_with_companion_eigenvalues(coefs in proptest::collection::vec(-10.0f64..10.0, 3..=9)) {
        let p = Poly::new(&coefs).unwrap();
        prop_assume!(p.degree().unwrap_or(0) >= 2 && p.coefficient(p.degree().unwrap()).abs() > 1e-3);
        let eig = companion_real_roots(&p, -1.0, 1.0, 1e-7);
        // Compare only where both methods are unambiguous: roots well apart and away from the
        // ends, and no complex pair close to the real segment.
        let all_eig = companion_real_roots(&p, -1.2, 1.2, 1e-2);
        prop_assume!(all_eig.windows(2).all(|w| w[1] - w[0] > 1e-3));
        prop_assume!(all_eig.iter().all(|r| (r.abs() - 1.0).abs() > 1e-3));
        prop_assume!(all_eig.len() == companion_real_roots(&p, -1.2, 1.2, 1e-9).len());
        let found = real_roots(&p, -1.0..=1.0).unwrap();
        prop_assert_eq!(found.len(), eig.len(), "{:?} vs eigenvalues {:?}", found, eig);
        for (f, e) in found.as_slice().iter().zip(&eig) {
            prop_assert!((f.x - e).abs() < 1e-7, "{} vs {}", f.x, e);
        }
    }
}

#[test]
fn exact_multiple_roots() {
    // (x - 0.3)^2 (x + 0.6)^3 (x - 0.9)
    let p = Poly::from_roots(&[0.3, 0.3, -0.6, -0.6, -0.6, 0.9]).unwrap();
    let r = real_roots(&p, -1.0..=1.0).unwrap();
    let total: usize = r.count_with_multiplicity();
    assert!(total == 6 || total == 4, "{r:?}");
    let near = |c: f64| -> usize {
        r.as_slice()
            .iter()
            .filter(|x| (x.x - c).abs() < 1e-4)
            .map(|x| x.multiplicity)
            .sum()
    };
    assert_eq!(near(0.3), 2, "{r:?}");
    assert_eq!(near(0.9), 1, "{r:?}");
    assert!(near(-0.6) % 2 == 1, "a triple root crosses: odd, {r:?}");
}

#[test]
fn roots_at_the_interval_ends() {
    let p = Poly::from_roots(&[-1.0, 1.0, 0.0]).unwrap();
    let r = real_roots(&p, -1.0..=1.0).unwrap();
    assert_eq!(r.len(), 3, "{r:?}");
    assert!(r.as_slice().iter().all(|x| x.is_simple()));
}

#[test]
fn bad_input_is_an_error() {
    assert_eq!(
        real_roots(&Poly::ZERO, -1.0..=1.0),
        Err(RootError::ZeroPolynomial)
    );
    let p = Poly::linear(1.0, 1.0);
    assert!(matches!(
        real_roots(&p, 1.0..=-1.0),
        Err(RootError::BadInterval { .. })
    ));
    assert!(matches!(
        real_roots(&p, f64::NAN..=1.0),
        Err(RootError::BadInterval { .. })
    ));
    let nan = Poly::new(&[1.0, f64::NAN]).unwrap();
    assert_eq!(real_roots(&nan, -1.0..=1.0), Err(RootError::NonFinite));
    // A constant has no roots.
    assert!(
        real_roots(&Poly::constant(3.0), -1.0..=1.0)
            .unwrap()
            .is_empty()
    );
}

/// The stretch where the sign is untrusted: about a double root it holds the root and is narrow;
/// about a point of trusted sign it is the point; a flat polynomial, `(x - 0.9)^2 (x - 0.95)^2`
/// with a generous error bound, gives one stretch holding every root the finder reports there.
#[test]
fn the_untrusted_stretch_holds_what_a_cluster_may_hide() {
    use freeswing_polyroot::{real_roots_with_bound, untrusted_around};
    let double = Poly::from_roots(&[0.5, 0.5]).unwrap();
    let bound = double.abs_coefficients();
    let r = untrusted_around(&double, &bound, -1.0..=1.0, 1e-12, 0.5).unwrap();
    assert!(
        *r.start() < 0.5 && 0.5 < *r.end() && r.end() - r.start() < 1e-4,
        "{r:?}"
    );
    let r = untrusted_around(&double, &bound, -1.0..=1.0, 1e-12, -0.5).unwrap();
    assert_eq!(r, -0.5..=-0.5);
    let flat = Poly::from_roots(&[0.9, 0.9, 0.95, 0.95]).unwrap();
    let generous = Poly::from_array([1.0; 5]);
    let r = untrusted_around(&flat, &generous, -1.0..=1.0, 1e-7, 0.925).unwrap();
    assert!(*r.start() < 0.9 && 0.95 < *r.end(), "{r:?}");
    let roots = real_roots_with_bound(&flat, &generous, -1.0..=1.0, 1e-7).unwrap();
    assert!(!roots.as_slice().is_empty());
    assert!(
        roots.as_slice().iter().all(|x| r.contains(&x.x)),
        "{roots:?} vs {r:?}"
    );
    assert!(untrusted_around(&flat, &generous, 1.0..=-1.0, 1e-7, 0.0).is_err());
    assert!(untrusted_around(&flat, &generous, -1.0..=1.0, f64::NAN, 0.0).is_err());
}
