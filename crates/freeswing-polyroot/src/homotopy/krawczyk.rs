//! Certification by the interval Krawczyk test (Krawczyk 1969; Moore, Kearfott & Cloud,
//! *Introduction to Interval Analysis*, 2009, Section 8.2), in rectangular complex interval
//! arithmetic: for a box `X` around `x~` and `Y ~ J(x~)^-1`, if
//! `K(X) = x~ - Y F(x~) + (I - Y J(X)) (X - x~)` lies in the interior of `X`, then `X` holds
//! exactly one solution of `F = 0`, and it is nonsingular. A box whose imaginary parts miss zero
//! in some coordinate holds a non-real one. A real point of a real system is tested in real
//! interval arithmetic (a quarter of the work): a real box passing the test holds exactly one
//! real solution, nonsingular (its complex Jacobian is the real one), so disjoint real boxes hold
//! distinct real solutions and none of them is in a box that misses the reals.

use super::interval::{CInterval, Interval};
use super::paired::{PairedLu, affine_pairs};
use super::scalar::C64;
use super::scalar::Scalar;
use super::system::{PolySystem, evaluate_affine};
use super::track::norm;

/// Whether a certified solution is real.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Nature {
    /// Real: a real box (imaginary parts zero) holding exactly one real solution.
    Real,
    /// Not real: the box misses the reals.
    NonReal,
}

/// A box proved to hold exactly one solution (a real box: exactly one real solution).
#[derive(Clone, Debug, PartialEq)]
pub struct Certificate {
    /// The box's centre: the refined solution (imaginary parts exactly zero for a real one).
    pub center: Vec<C64>,
    /// The box's relative half-width: coordinate `i`'s real and imaginary parts lie within
    /// `radius (1 + |center_i|)` of the centre's (the imaginary parts are zero in a real box).
    pub radius: f64,
    /// Real or not.
    pub nature: Nature,
}

impl Certificate {
    /// Whether two boxes share a point (then they may hold the same solution).
    pub fn meets(&self, other: &Certificate) -> bool {
        self.center.iter().zip(&other.center).all(|(a, b)| {
            let r = self.radius * (1.0 + a.norm()) + other.radius * (1.0 + b.norm());
            (a.re - b.re).abs() <= r && (a.im - b.im).abs() <= r
        })
    }
    /// The mirror image of the box in the real axis (of a real system at real parameters: the
    /// box of the conjugate solution).
    pub fn conjugate(&self) -> Certificate {
        Certificate {
            center: self.center.iter().map(|v| v.conj()).collect(),
            radius: self.radius,
            nature: self.nature,
        }
    }
    /// Whether the point `x` lies in the box.
    pub fn holds(&self, x: &[C64]) -> bool {
        self.center.iter().zip(x).all(|(c, v)| {
            let r = self.radius * (1.0 + c.norm());
            (v.re - c.re).abs() <= r && (v.im - c.im).abs() <= r
        })
    }
    /// The real parts of the centre.
    pub fn real_parts(&self) -> Vec<f64> {
        self.center.iter().map(|v| v.re).collect()
    }
}

/// Refines `x` by Newton on `F(.; a) = 0` and certifies it: `None` when no box around it
/// passes the test (a singular or near-singular solution, or not a solution).
pub fn certify<S: PolySystem>(system: &S, a: &[f64], x: &[C64]) -> Option<Certificate> {
    let x = refine(system, a, x)?;
    let ac: Vec<C64> = a.iter().map(|v| C64::new(*v, 0.0)).collect();
    let scale = 1.0 + norm(&x);
    let nearly_real = x.iter().all(|v| v.im.abs() <= 1e-7 * scale);
    if nearly_real {
        let mut r: Vec<C64> = x.iter().map(|v| C64::new(v.re, 0.0)).collect();
        if newton(system, &ac, &mut r, 3).is_some() {
            // Real arithmetic on a real system keeps the imaginary parts exactly zero.
            for v in r.iter_mut() {
                v.im = 0.0;
            }
            // A real box around a real point of the real system: real interval arithmetic.
            if let Some(radius) = krawczyk::<S, Interval>(system, a, &r) {
                return Some(Certificate {
                    center: r,
                    radius,
                    nature: Nature::Real,
                });
            }
        }
    }
    let radius = krawczyk::<S, CInterval>(system, a, &x)?;
    let misses_reals = x.iter().any(|v| v.im.abs() > radius * (1.0 + v.norm()));
    misses_reals.then_some(Certificate {
        center: x,
        radius,
        nature: Nature::NonReal,
    })
}

/// `x` refined by Newton on `F(.; a) = 0`, when it settles.
pub(crate) fn refine<S: PolySystem>(system: &S, a: &[f64], x: &[C64]) -> Option<Vec<C64>> {
    let ac: Vec<C64> = a.iter().map(|v| C64::new(*v, 0.0)).collect();
    let mut x = x.to_vec();
    newton(system, &ac, &mut x, 4)?;
    Some(x)
}

/// The linear solver of the system's affine Jacobians (circle rows eliminated first).
fn affine_lu<S: PolySystem>(system: &S) -> PairedLu {
    PairedLu::new(system.size(), &affine_pairs(system))
}

/// Newton's method in complex floats; `Some(())` when it settles to rounding.
fn newton<S: PolySystem>(system: &S, a: &[C64], x: &mut [C64], iterations: usize) -> Option<()> {
    let n = system.size();
    let mut f = vec![C64::new(0.0, 0.0); n];
    let mut j = vec![C64::new(0.0, 0.0); n * n];
    let mut lu = affine_lu(system);
    let mut last = f64::INFINITY;
    for _ in 0..iterations {
        evaluate_affine(system, x, a, &mut f, Some(&mut j));
        if !lu.factor(&j) {
            return None;
        }
        for v in f.iter_mut() {
            *v = -*v;
        }
        lu.solve(&mut f);
        let d = norm(&f);
        if !d.is_finite() {
            return None;
        }
        for (xi, di) in x.iter_mut().zip(&f) {
            *xi += *di;
        }
        last = d;
        if d <= 1e-15 * (1.0 + norm(x)) {
            break;
        }
    }
    (last <= 1e-6 * (1.0 + norm(x))).then_some(())
}

/// The interval types a Krawczyk test runs in: real intervals (a real box around a real point
/// of a real system) or complex rectangles.
trait Enclosure: Scalar {
    /// The number `v` exactly (its real part for a real interval).
    fn exactly(v: C64) -> Self;
    /// The box of half-width `r` around `v` (the real part alone for a real interval).
    fn around(v: C64, r: f64) -> Self;
    /// `[-r, r]` (in both parts for a rectangle).
    fn symmetric(r: f64) -> Self;
    /// `y * self` for a number `y` (its real part for a real interval).
    fn times(self, y: C64) -> Self;
    /// The largest absolute value of a part.
    fn magnitude(self) -> f64;
    /// Whether `self` lies strictly inside `other`.
    fn inside(self, other: Self) -> bool;
}

impl Enclosure for Interval {
    fn exactly(v: C64) -> Self {
        Interval::point(v.re)
    }
    fn around(v: C64, r: f64) -> Self {
        Interval::around(v.re, r)
    }
    fn symmetric(r: f64) -> Self {
        Interval::new(-r, r)
    }
    fn times(self, y: C64) -> Self {
        Interval::times(self, y.re)
    }
    fn magnitude(self) -> f64 {
        self.mag()
    }
    fn inside(self, other: Self) -> bool {
        self.strictly_inside(other)
    }
}

impl Enclosure for CInterval {
    fn exactly(v: C64) -> Self {
        CInterval::new(Interval::point(v.re), Interval::point(v.im))
    }
    fn around(v: C64, r: f64) -> Self {
        CInterval::new(Interval::around(v.re, r), Interval::around(v.im, r))
    }
    fn symmetric(r: f64) -> Self {
        CInterval::new(Interval::new(-r, r), Interval::new(-r, r))
    }
    fn times(self, y: C64) -> Self {
        CInterval::times(self, y)
    }
    fn magnitude(self) -> f64 {
        self.re.mag().max(self.im.mag())
    }
    fn inside(self, other: Self) -> bool {
        self.strictly_inside(other)
    }
}

/// The smallest tried relative radius `r` for which the box of half-widths `r (1 + |x_i|)`
/// around `x` passes the Krawczyk test, in the arithmetic `I` (real intervals: `x` real and the
/// box real; complex rectangles otherwise).
fn krawczyk<S: PolySystem, I: Enclosure>(system: &S, a: &[f64], x: &[C64]) -> Option<f64> {
    let n = system.size();
    let ac: Vec<C64> = a.iter().map(|v| C64::new(*v, 0.0)).collect();
    let ai: Vec<I> = a.iter().map(|v| I::real(*v)).collect();
    // Y = J(x)^-1 in floats (any Y serves; a good one makes I - Y J(X) small).
    let mut f = vec![C64::new(0.0, 0.0); n];
    let mut j = vec![C64::new(0.0, 0.0); n * n];
    evaluate_affine(system, x, &ac, &mut f, Some(&mut j));
    let mut lu = affine_lu(system);
    if !lu.factor(&j) {
        return None;
    }
    let mut y = vec![C64::new(0.0, 0.0); n * n];
    let mut col = vec![C64::new(0.0, 0.0); n];
    for c in 0..n {
        col.fill(C64::new(0.0, 0.0));
        col[c] = C64::new(1.0, 0.0);
        lu.solve(&mut col);
        for r in 0..n {
            y[r * n + c] = col[r];
        }
    }
    // F(x) enclosed.
    let xi: Vec<I> = x.iter().map(|v| I::exactly(*v)).collect();
    let mut fi = vec![I::zero(); n];
    evaluate_affine(system, &xi, &ai, &mut fi, None);
    let yf: Vec<I> = (0..n)
        .map(|r| (0..n).fold(I::zero(), |acc, c| acc + fi[c].times(y[r * n + c])))
        .collect();
    // Box half-widths relative to each coordinate's size, so that a solution far out (large
    // cos and sin of a complex angle) gets a box of its own shape.
    let weight: Vec<f64> = x.iter().map(|v| 1.0 + v.norm()).collect();
    let rel_step = yf
        .iter()
        .zip(&weight)
        .fold(0.0f64, |m, (v, w)| m.max(v.magnitude() / w));
    let mut r = (4.0 * rel_step).max(1e-14);
    let mut jx = vec![I::zero(); n * n];
    let mut fx = vec![I::zero(); n];
    for _ in 0..8 {
        let boxed: Vec<I> = x
            .iter()
            .zip(&weight)
            .map(|(v, w)| I::around(*v, r * w))
            .collect();
        evaluate_affine(system, &boxed, &ai, &mut fx, Some(&mut jx));
        let mut inside = true;
        for row in 0..n {
            // (I - Y J(X)) (X - x).
            let mut acc = I::zero();
            for c in 0..n {
                let mut m = (0..n).fold(I::zero(), |s, k| s + jx[k * n + c].times(y[row * n + k]));
                m = -m;
                if row == c {
                    m = m + I::one();
                }
                acc = acc + m * I::symmetric(r * weight[c]);
            }
            let k = I::exactly(x[row]) - yf[row] + acc;
            if !k.inside(boxed[row]) {
                inside = false;
                break;
            }
        }
        if inside {
            return Some(r);
        }
        r *= 8.0;
        if r > 1e-3 {
            break;
        }
    }
    None
}
