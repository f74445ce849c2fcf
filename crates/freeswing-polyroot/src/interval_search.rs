//! Every real solution of a square polynomial system in a bounded domain, by interval branch
//! and bound (Moore, Kearfott & Cloud, *Introduction to Interval Analysis*, 2009, Sections 8.1
//! and 8.2): a second way to a complete and certified real solution set, independent of the
//! homotopy and needing no generic solve (a proof that a point has none costs about a third of
//! one parameter homotopy; a point with rests costs it several times more).
//!
//! The search runs in *search coordinates*: an angle `theta` in `[-pi, pi]` for each
//! cosine-sine pair of the system ([`PolySystem::circles`]), and each other variable within its
//! real bound ([`PolySystem::real_bound`]; a variable without one makes the domain unbounded,
//! and the search declines). The circle equations hold identically there and are left out, so
//! that `m` equations remain in `m` coordinates. A box `U` of the domain is
//! - discarded when the system's own test says so ([`PolySystem::test_box`]: for an arm, the
//!   tip rows, the conditions each joint's turn cannot change, and the torque, from chains
//!   kept for the box's halves, [`PolySystem::BoxMemo`]), when one equation's range over `U`
//!   (the system evaluated in interval arithmetic at `cos U`, `sin U`; the system's leading
//!   rows first and alone, [`PolySystem::leading_rows`], unless its own test took them)
//!   misses zero, or when the Krawczyk image
//!   `K(U) = m - Y F(m) + (I - Y J(U)) (U - m)` misses `U` (every solution in `U` lies in
//!   `K(U)`, for any matrix `Y`);
//! - proved to hold exactly one solution when `K(U)` lies in the interior of `U`, or when the
//!   box `V` around a Newton point that covers `U` passes that test;
//! - bisected otherwise, through the coordinate of largest smear (its width times the summed
//!   magnitudes of the equations' derivatives along it at the box's centre; Kearfott's rule;
//!   a box's halves take their parent's derivatives, so that they are evaluated every other
//!   level).
//!
//! Boxes inside a proved one are discarded (they can hold only its solution); two proved boxes
//! hold distinct solutions when their Krawczyk images are disjoint and the same one when either
//! image lies in the other box (angles compared modulo `2 pi`). The work is bounded: a box
//! narrower than [`SearchOptions::min_width`] that is still undecided (a singular solution or a
//! tangency), or more than [`SearchOptions::max_boxes`] boxes, ends the search
//! [`Undecided`], and the caller answers by another method.
//!
//! The domain is cut once through each of its first four coordinates and the parts searched in
//! parallel (rayon) within one box budget; their proved boxes are then merged by the same rules.
//! A complete outcome is the same whichever thread searched which part; where parts end
//! undecided for different reasons, the reason reported is one of theirs, and on a budget the
//! boxes counted may differ from run to run.

use crate::homotopy::linear::Lu;
use crate::homotopy::{BoxTest, C64, Interval, MAX_VARIABLES, PolySystem, Scalar, evaluate_affine};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The work a search may do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchOptions {
    /// The most boxes examined.
    pub max_boxes: usize,
    /// The narrowest box (widest coordinate) bisected further.
    pub min_width: f64,
    /// Boxes at most this wide (widest coordinate) are tested by the Krawczyk operator; wider
    /// ones by their ranges alone (the operator rarely decides a wide box).
    pub krawczyk_width: f64,
}

/// The most boxes a search may be allowed ([`SearchOptions::max_boxes`]).
pub const MAX_BOXES: usize = 100_000_000;

impl SearchOptions {
    /// Refuses options that would not bound the work: no boxes or more than [`MAX_BOXES`], a
    /// minimum width that is not a positive number of at least `1e-15` (a box that narrow cannot
    /// be halved in floats), a Krawczyk width that is negative or not finite.
    pub fn validate(&self) -> Result<(), SearchError> {
        if self.max_boxes == 0 || self.max_boxes > MAX_BOXES {
            return Err(SearchError::Options(format!(
                "max_boxes is {}: give 1 to {MAX_BOXES}",
                self.max_boxes
            )));
        }
        if !(self.min_width >= 1e-15 && self.min_width.is_finite()) {
            return Err(SearchError::Options(format!(
                "min_width is {}: give a finite number of at least 1e-15",
                self.min_width
            )));
        }
        if !(self.krawczyk_width >= 0.0 && self.krawczyk_width.is_finite()) {
            return Err(SearchError::Options(format!(
                "krawczyk_width is {}: give a finite number of at least 0",
                self.krawczyk_width
            )));
        }
        Ok(())
    }
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            max_boxes: 50_000,
            min_width: 1e-7,
            krawczyk_width: 0.25,
        }
    }
}

/// Why a search could not be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SearchError {
    /// Options that would not bound the work ([`SearchOptions::validate`]).
    #[error("bad search options: {0}")]
    Options(String),
    /// The system's cosine-sine pairs ([`PolySystem::circles`]) name a variable or an equation
    /// out of range, or one twice.
    #[error("the system's cosine-sine pairs are malformed: {0}")]
    Circles(String),
    /// The parameters do not match the system.
    #[error("the system has {expected} parameters, {got} given")]
    Parameters {
        /// The system's parameter count.
        expected: usize,
        /// Given.
        got: usize,
    },
}

/// Why a search ended without a decision.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Undecided {
    /// Variable `var` is neither half of a cosine-sine pair nor bounded at real solutions.
    Unbounded {
        /// The variable.
        var: usize,
    },
    /// The box budget ran out.
    Budget,
    /// A box narrower than the minimum width was neither discarded nor proved to hold one
    /// solution (a singular solution, or a tangency of the equations' zero sets).
    SmallBox,
    /// Two proved boxes could not be told the same solution or distinct ones.
    Ambiguous,
}

/// One real solution, proved to be the only solution in its box.
#[derive(Clone, Debug, PartialEq)]
pub struct RealRoot {
    /// The system's variables at the refined solution (cosines and sines of its angles).
    pub x: Vec<f64>,
    /// The solution's enclosure in search coordinates (angles, then the other variables, in
    /// the order of [`PolySystem::circles`] and the remaining variables).
    pub enclosure: Vec<Interval>,
}

/// What a search found.
#[derive(Clone, Debug, PartialEq)]
pub enum SearchOutcome {
    /// Every real solution in the domain, each in a box proved to hold it alone, pairwise
    /// distinct (none, when every box was discarded).
    Complete(Vec<RealRoot>),
    /// The search ended without a decision.
    Undecided(Undecided),
}

/// The outcome and the work it took.
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    /// What was found.
    pub outcome: SearchOutcome,
    /// Boxes examined.
    pub boxes: usize,
}

/// `2^-50`: more than the error of `f64::cos` and `f64::sin` on values of size at most one.
const TRIG_ERROR: f64 = 8.881_784_197_001_252e-16;
/// `pi` rounded up: the domain `[-PI_UP, PI_UP]` covers the circle (its two ends overlap by
/// a few units in the last place; solutions there are told apart modulo `2 pi`).
const PI_UP: f64 = 3.141_592_653_589_793_6;
const TAU: f64 = std::f64::consts::TAU;

/// A search coordinate.
#[derive(Clone, Copy, Debug)]
enum Coord {
    Angle { cos: usize, sin: usize },
    Raw { var: usize },
}

/// The search coordinates and the equations other than the circles.
struct Layout {
    coords: Vec<Coord>,
    rows: Vec<usize>,
    domain: Vec<Interval>,
}

impl Layout {
    /// The layout of `system`: `Err(Ok(why))` where the search declines, `Err(Err(..))` where
    /// the system's pairs are malformed.
    fn of<S: PolySystem>(system: &S) -> Result<Layout, Result<Undecided, SearchError>> {
        let n = system.size().min(MAX_VARIABLES);
        let mut paired = [false; MAX_VARIABLES];
        let mut circle_row = [false; MAX_VARIABLES];
        let mut coords = Vec::with_capacity(n);
        let mut domain = Vec::with_capacity(n);
        for c in system.circles() {
            let bad = |what: &str, i: usize| {
                Err(Err(SearchError::Circles(format!(
                    "{what} {i} of {n} is out of range or named twice"
                ))))
            };
            for v in [c.cos, c.sin] {
                if v >= n || std::mem::replace(&mut paired[v], true) {
                    return bad("variable", v);
                }
            }
            if c.equation >= n || std::mem::replace(&mut circle_row[c.equation], true) {
                return bad("equation", c.equation);
            }
            coords.push(Coord::Angle {
                cos: c.cos,
                sin: c.sin,
            });
            domain.push(Interval::new(-PI_UP, PI_UP));
        }
        for (var, _) in paired.iter().enumerate().take(n).filter(|(_, p)| !**p) {
            let Some(b) = system.real_bound(var) else {
                return Err(Ok(Undecided::Unbounded { var }));
            };
            coords.push(Coord::Raw { var });
            domain.push(Interval::new(-b, b));
        }
        let rows = (0..n).filter(|&e| !circle_row[e]).collect();
        Ok(Layout {
            coords,
            rows,
            domain,
        })
    }

    fn m(&self) -> usize {
        self.coords.len()
    }

    /// The system's variables over the box `u` (cosines and sines of its angles).
    fn variables(&self, u: &[Interval], x: &mut [Interval]) {
        for (k, uk) in u.iter().enumerate() {
            self.variable(k, *uk, x);
        }
    }

    /// The variables of search coordinate `k` over `uk` (the others in `x` left as they are:
    /// a bisected box's halves share them).
    fn variable(&self, k: usize, uk: Interval, x: &mut [Interval]) {
        match self.coords[k] {
            Coord::Angle { cos, sin } => {
                x[cos] = cos_of(uk);
                x[sin] = sin_of(uk);
            }
            Coord::Raw { var } => x[var] = uk,
        }
    }

    /// The Jacobian in search coordinates (`m x m`, row-major, into `out`) from the system's
    /// (`n x n`) at variables `x`: `d/dtheta = -sin d/dc + cos d/ds` for an angle.
    fn reduced_jacobian<T: Scalar>(&self, jac: &[T], x: &[T], n: usize, out: &mut [T]) {
        let m = self.m();
        for (r, &e) in self.rows.iter().enumerate() {
            for (k, c) in self.coords.iter().enumerate() {
                out[r * m + k] = match *c {
                    Coord::Angle { cos, sin } => {
                        jac[e * n + sin] * x[cos] - jac[e * n + cos] * x[sin]
                    }
                    Coord::Raw { var } => jac[e * n + var],
                };
            }
        }
    }

    /// The system's variables of search coordinate `k` (into `out`).
    fn variables_of<'v>(&self, k: usize, out: &'v mut [usize; 2]) -> &'v [usize] {
        match self.coords[k] {
            Coord::Angle { cos, sin } => {
                *out = [cos, sin];
                &out[..]
            }
            Coord::Raw { var } => {
                out[0] = var;
                &out[..1]
            }
        }
    }

    /// The system's variables at the point `t` (floats).
    fn point(&self, t: &[f64], x: &mut [f64]) {
        for (k, c) in self.coords.iter().enumerate() {
            match *c {
                Coord::Angle { cos, sin } => {
                    let (s, co) = t[k].sin_cos();
                    x[cos] = co;
                    x[sin] = s;
                }
                Coord::Raw { var } => x[var] = t[k],
            }
        }
    }
}

/// An enclosure of `cos t` over the interval `t`.
fn cos_of(t: Interval) -> Interval {
    trig_of(t, 0.0, f64::cos)
}

/// An enclosure of `sin t` over the interval `t` (`cos(t - pi/2)`: its maxima at `pi/2`).
fn sin_of(t: Interval) -> Interval {
    trig_of(t, std::f64::consts::FRAC_PI_2, f64::sin)
}

/// The range of a sinusoid with maxima at `peak + 2 k pi` and minima half a turn on, over `t`:
/// the values at the ends widened by the function's rounding error, and `1` or `-1` where an
/// extremum lies within (decided with a margin, so that one at an end is never missed).
fn trig_of(t: Interval, peak: f64, f: fn(f64) -> f64) -> Interval {
    let (lo, hi) = (t.lo(), t.hi());
    // A NaN end, or a turn or nearly one: the whole range.
    if hi - lo >= 6.0 || lo.is_nan() || hi.is_nan() {
        return Interval::new(-1.0, 1.0);
    }
    let (a, b) = (f(lo), f(hi));
    let mut l = a.min(b) - TRIG_ERROR;
    let mut h = a.max(b) + TRIG_ERROR;
    let holds = |p: f64| {
        let k = ((lo - p) / TAU - 1e-9).ceil();
        p + k * TAU <= hi + 1e-9
    };
    if holds(peak) {
        h = 1.0;
    }
    if holds(peak + std::f64::consts::PI) {
        l = -1.0;
    }
    Interval::new(l.max(-1.0), h.min(1.0))
}

/// A box proved to hold exactly one solution, with its Krawczyk image (which holds it).
struct Proved {
    cover: Vec<Interval>,
    image: Vec<Interval>,
    x: Vec<f64>,
}

/// Interval `a` shifted by `turns` whole turns when coordinate `k` is an angle.
fn shifted(layout: &Layout, k: usize, a: Interval, turns: f64) -> Interval {
    match layout.coords[k] {
        Coord::Angle { .. } if turns != 0.0 => {
            Interval::new(a.lo() + turns * TAU, a.hi() + turns * TAU)
                .widened(4.0 * f64::EPSILON * (1.0 + a.mag()))
        }
        _ => a,
    }
}

/// Whether box `a` lies in box `b` (each angle modulo `2 pi`).
fn within(layout: &Layout, a: &[Interval], b: &[Interval]) -> bool {
    (0..layout.m()).all(|k| {
        [0.0, -1.0, 1.0].iter().any(|&t| {
            let s = shifted(layout, k, a[k], t);
            b[k].lo() <= s.lo() && s.hi() <= b[k].hi()
        })
    })
}

/// Whether boxes `a` and `b` share a point (each angle modulo `2 pi`).
fn meet(layout: &Layout, a: &[Interval], b: &[Interval]) -> bool {
    (0..layout.m()).all(|k| {
        [0.0, -1.0, 1.0]
            .iter()
            .any(|&t| shifted(layout, k, a[k], t).meets(b[k]))
    })
}

/// Box `u` cut in two at the middle of coordinate `k`.
fn halves(u: Vec<Interval>, k: usize) -> (Vec<Interval>, Vec<Interval>) {
    let c = u[k].mid();
    let mut right = u.clone();
    right[k] = Interval::new(c, u[k].hi());
    let mut left = u;
    left[k] = Interval::new(left[k].lo(), c);
    (left, right)
}

/// The widest coordinate of a box and its width.
fn widest(u: &[Interval]) -> (usize, f64) {
    u.iter()
        .enumerate()
        .map(|(k, v)| (k, v.width()))
        .fold((0, -1.0), |best, c| if c.1 > best.1 { c } else { best })
}

/// Buffers of one search (sized once: no allocation per box but the boxes themselves).
struct Scratch {
    n: usize,
    m: usize,
    /// The system's variables, values and Jacobian over a box, in intervals.
    x: Vec<Interval>,
    f: Vec<Interval>,
    jac: Vec<Interval>,
    a: Vec<Interval>,
    /// The Jacobian in search coordinates over a box, and its midpoint.
    ju: Vec<Interval>,
    mid: Vec<f64>,
    /// An approximate inverse, and the LU (complex, with zero imaginary parts) that makes it
    /// and the Newton steps: its matrix, right-hand side and work space.
    y: Vec<f64>,
    lu: Lu,
    cm: Vec<C64>,
    cb: Vec<C64>,
    cs: Vec<C64>,
    /// A box's midpoint, as floats and as point intervals.
    t: Vec<f64>,
    tp: Vec<Interval>,
    /// The system at a point, in floats, and its Jacobian in search coordinates.
    af: Vec<f64>,
    cx: Vec<f64>,
    cf: Vec<f64>,
    cj: Vec<f64>,
    jt: Vec<f64>,
}

/// What the Krawczyk test made of a box.
enum Test {
    /// No solution in the box.
    Empty,
    /// Exactly one, in the image.
    One(Vec<Interval>),
    /// Undecided; the box intersected with the image (which holds every solution in it).
    Narrowed(Vec<Interval>),
}

impl Scratch {
    fn new(n: usize, m: usize, a: &[f64]) -> Scratch {
        let zero = Interval::point(0.0);
        Scratch {
            n,
            m,
            x: vec![zero; n],
            f: vec![zero; n],
            jac: vec![zero; n * n],
            a: a.iter().map(|v| Interval::point(*v)).collect(),
            ju: vec![zero; m * m],
            mid: vec![0.0; m * m],
            y: vec![0.0; m * m],
            lu: Lu::new(m),
            cm: vec![C64::new(0.0, 0.0); m * m],
            cb: vec![C64::new(0.0, 0.0); m],
            cs: vec![C64::new(0.0, 0.0); m],
            t: vec![0.0; m],
            tp: vec![zero; m],
            af: a.to_vec(),
            cx: vec![0.0; n],
            cf: vec![0.0; n],
            cj: vec![0.0; n * n],
            jt: vec![0.0; m * m],
        }
    }

    /// Whether the system's own test ([`PolySystem::test_box`]) or some equation's range over
    /// a box misses zero (`xu` the system's variables over it). The system's leading rows (for
    /// an arm, the tip) are tested first, alone (unless the system's test did): most boxes far
    /// from the point miss it, and the rest (the torque) is then not evaluated.
    fn excluded<S: PolySystem>(
        &mut self,
        system: &S,
        layout: &Layout,
        xu: &[Interval],
        memo: &mut Memo<S::BoxMemo>,
    ) -> bool {
        let (n, split) = (self.n, system.leading_rows().min(self.n));
        let misses = |f: &[Interval], range: std::ops::Range<usize>| {
            layout
                .rows
                .iter()
                .any(|e| range.contains(e) && !f[*e].contains_zero())
        };
        let mut vars = [0; 2];
        let changed = memo.changed.map(|k| layout.variables_of(k, &mut vars));
        match system.test_box(xu, &self.a, &mut memo.kept, changed) {
            BoxTest::Excluded => return true,
            BoxTest::AllRowsHold => return false,
            BoxTest::LeadingRowsHold => {}
            BoxTest::Untested => {
                system.evaluate_rows_affine(xu, &self.a, &mut self.f, 0..split);
                if misses(&self.f, 0..split) {
                    return true;
                }
            }
        }
        if split == n {
            return false;
        }
        system.evaluate_rows_affine(xu, &self.a, &mut self.f, split..n);
        misses(&self.f, split..n)
    }

    /// The Krawczyk test of box `u` in search coordinates (`m` equations and coordinates; `xu`
    /// the system's variables over it).
    fn krawczyk<S: PolySystem>(
        &mut self,
        system: &S,
        layout: &Layout,
        u: &[Interval],
        xu: &[Interval],
    ) -> Option<Test> {
        let (n, m) = (self.n, self.m);
        self.x.copy_from_slice(xu);
        evaluate_affine(system, &self.x, &self.a, &mut self.f, Some(&mut self.jac));
        if layout.rows.iter().any(|&e| !self.f[e].contains_zero()) {
            return Some(Test::Empty);
        }
        layout.reduced_jacobian(&self.jac, &self.x, n, &mut self.ju);
        for (mid, v) in self.mid.iter_mut().zip(&self.ju) {
            *mid = v.mid();
        }
        if !self.invert() {
            return None;
        }
        // F at the midpoint, enclosed.
        for (k, v) in u.iter().enumerate() {
            self.t[k] = v.mid();
            self.tp[k] = Interval::point(self.t[k]);
        }
        layout.variables(&self.tp, &mut self.x);
        evaluate_affine(system, &self.x, &self.a, &mut self.f, None);
        let (y, ju, t) = (&self.y, &self.ju, &self.t);
        let mut image = Vec::with_capacity(m);
        let mut inside = true;
        for r in 0..m {
            let mut k = Interval::point(t[r]);
            for (c, &e) in layout.rows.iter().enumerate() {
                k = k - self.f[e].times(y[r * m + c]);
            }
            for c in 0..m {
                let mut g = (0..m).fold(Interval::point(0.0), |s, q| {
                    s + ju[q * m + c].times(y[r * m + q])
                });
                g = -g;
                if r == c {
                    g = g + Interval::point(1.0);
                }
                k = k + g * (u[c] - Interval::point(t[c]));
            }
            if !k.meets(u[r]) {
                return Some(Test::Empty);
            }
            inside &= k.strictly_inside(u[r]);
            image.push(k);
        }
        if inside {
            return Some(Test::One(image));
        }
        let narrowed = image
            .iter()
            .zip(u)
            .map(|(k, v)| Interval::new(k.lo().max(v.lo()), k.hi().min(v.hi())))
            .collect();
        Some(Test::Narrowed(narrowed))
    }

    /// `Y = mid^-1` into `y`, by the homotopy's LU (`false` when a pivot vanishes or is not
    /// finite; any `Y` serves the Krawczyk test, a good one makes it decide).
    fn invert(&mut self) -> bool {
        let m = self.m;
        if !factor_real(&mut self.lu, &mut self.cm, &self.mid) {
            return false;
        }
        for col in 0..m {
            self.cb.fill(C64::new(0.0, 0.0));
            self.cb[col] = C64::new(1.0, 0.0);
            self.lu.solve(&mut self.cb, &mut self.cs);
            for r in 0..m {
                self.y[r * m + col] = self.cb[r].re;
            }
        }
        true
    }

    /// The system at the point `t` in floats, and its Jacobian in search coordinates into
    /// `jt`.
    fn at_point<S: PolySystem>(&mut self, system: &S, layout: &Layout, t: &[f64]) {
        layout.point(t, &mut self.cx);
        evaluate_affine(system, &self.cx, &self.af, &mut self.cf, Some(&mut self.cj));
        layout.reduced_jacobian(&self.cj, &self.cx, self.n, &mut self.jt);
    }

    /// `sum_r |dF_r/du_k|` for each search coordinate `k`, the derivatives at the centre of box
    /// `u`: what the smear rule weighs the widths by.
    fn derivative_sums<S: PolySystem>(
        &mut self,
        system: &S,
        layout: &Layout,
        u: &[Interval],
    ) -> Sums {
        let m = self.m;
        let mut t = [0.0; MAX_VARIABLES];
        for (tk, v) in t.iter_mut().zip(u) {
            *tk = v.mid();
        }
        self.at_point(system, layout, &t[..m]);
        let mut d = [0.0; MAX_VARIABLES];
        for (k, dk) in d.iter_mut().enumerate().take(m) {
            *dk = (0..m).map(|r| self.jt[r * m + k].abs()).sum();
        }
        d
    }

    /// Newton's method in search coordinates from `t`, in floats: the refined point, when it
    /// settles.
    fn newton<S: PolySystem>(
        &mut self,
        system: &S,
        layout: &Layout,
        t: &[f64],
    ) -> Option<Vec<f64>> {
        let mut t = t.to_vec();
        for _ in 0..8 {
            self.at_point(system, layout, &t);
            if !factor_real(&mut self.lu, &mut self.cm, &self.jt) {
                return None;
            }
            for (b, &e) in self.cb.iter_mut().zip(&layout.rows) {
                *b = C64::new(self.cf[e], 0.0);
            }
            self.lu.solve(&mut self.cb, &mut self.cs);
            let mut step = 0.0f64;
            for (tk, d) in t.iter_mut().zip(&self.cb) {
                *tk -= d.re;
                step = step.max(d.re.abs());
            }
            if !step.is_finite() {
                return None;
            }
            if step <= 1e-15 * (1.0 + t.iter().fold(0.0f64, |a, v| a.max(v.abs()))) {
                break;
            }
        }
        Some(t)
    }
}

/// Factors the real `m x m` matrix `a` (row-major) by the homotopy's complex LU, through its
/// matrix buffer `cm`; `false` when a pivot vanishes or is not finite.
fn factor_real(lu: &mut Lu, cm: &mut [C64], a: &[f64]) -> bool {
    for (c, v) in cm.iter_mut().zip(a) {
        *c = C64::new(*v, 0.0);
    }
    lu.factor(cm)
}

/// Every real solution of `F(x; a) = 0` in the domain (angles of the cosine-sine pairs in
/// `[-pi, pi]`, other variables within their real bounds), each proved unique in its box; or
/// why the search could not decide within `opts`. A system of one's own searched both ways is
/// in [`PolySystem`]'s example; the rests of a failed arm are searched through
/// `freeswing_rests::IntervalFailure`.
pub fn search_real<S: PolySystem>(
    system: &S,
    a: &[f64],
    opts: &SearchOptions,
) -> Result<Search, SearchError> {
    opts.validate()?;
    let p = system.parameter_count();
    if a.len() != p {
        return Err(SearchError::Parameters {
            expected: p,
            got: a.len(),
        });
    }
    let undecided = |why, boxes| {
        Ok(Search {
            outcome: SearchOutcome::Undecided(why),
            boxes,
        })
    };
    let layout = match Layout::of(system) {
        Ok(l) => l,
        Err(Ok(why)) => return undecided(why, 0),
        Err(Err(e)) => return Err(e),
    };
    // The domain cut once through each of its first coordinates (at most 16 parts), the
    // parts searched in parallel with one budget; their proofs merged as within one part.
    let mut parts = vec![layout.domain.clone()];
    for k in 0..layout.m().min(4) {
        parts = parts
            .into_iter()
            .flat_map(|u| {
                let (left, right) = halves(u, k);
                [left, right]
            })
            .collect();
    }
    let work = Work {
        boxes: AtomicUsize::new(0),
        stop: AtomicBool::new(false),
    };
    let found: Vec<Result<Vec<Proved>, Option<Undecided>>> = parts
        .into_par_iter()
        .map(|part| explore(system, &layout, a, opts, part, &work))
        .collect();
    let boxes = work.boxes.load(Ordering::Relaxed).min(opts.max_boxes);
    if let Some(why) = found
        .iter()
        .find_map(|f| f.as_ref().err().copied().flatten())
    {
        return undecided(why, boxes);
    }
    let mut proved: Vec<Proved> = Vec::new();
    for p in found.into_iter().flatten().flatten() {
        if let Err(why) = admit(&layout, &mut proved, p.cover, p.image, p.x) {
            return undecided(why, boxes);
        }
    }
    let mut roots: Vec<RealRoot> = proved
        .into_iter()
        .map(|p| RealRoot {
            x: p.x,
            enclosure: p.image,
        })
        .collect();
    roots.sort_by(|a, b| {
        a.x.iter()
            .zip(&b.x)
            .map(|(p, q)| p.total_cmp(q))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    Ok(Search {
        outcome: SearchOutcome::Complete(roots),
        boxes,
    })
}

/// Per search coordinate, the summed derivative magnitudes at a box's centre.
type Sums = [f64; MAX_VARIABLES];

/// The coordinate of box `u` along which the equations change most over it: the largest smear
/// `w_k sum_r |dF_r/du_k|` (Kearfott's rule), from the derivative sums `d`.
fn smeared(u: &[Interval], d: &Sums) -> usize {
    let mut best = (widest(u).0, -1.0);
    for (k, v) in u.iter().enumerate() {
        let smear = d[k] * v.width();
        if smear > best.1 {
            best = (k, smear);
        }
    }
    best.0
}

/// The work shared by the parts of one search: boxes examined, and whether a part has ended
/// undecided (the others then stop).
struct Work {
    boxes: AtomicUsize,
    stop: AtomicBool,
}

/// The proved boxes of one part of the domain, or why it ended undecided (`None`: stopped
/// because another part did).
fn explore<S: PolySystem>(
    system: &S,
    layout: &Layout,
    a: &[f64],
    opts: &SearchOptions,
    part: Vec<Interval>,
    work: &Work,
) -> Result<Vec<Proved>, Option<Undecided>> {
    let fail = |why| {
        work.stop.store(true, Ordering::Relaxed);
        Err(Some(why))
    };
    let mut scratch = Scratch::new(system.size(), layout.m(), a);
    let mut proved: Vec<Proved> = Vec::new();
    let mut x0 = vec![Interval::point(0.0); system.size()];
    layout.variables(&part, &mut x0);
    // Boxes with the system's variables over them, the derivative sums a parent leaves its
    // halves (each box's own are taken every other level: the bisection rule is a heuristic,
    // and the derivatives at the parent's centre are half the cost of an evaluation away), and
    // what the system's own test kept of the parent (the halves share all but one coordinate:
    // for an arm, most of the chain).
    let mut stack = vec![Pending {
        u: part,
        xu: x0,
        sums: None,
        memo: Memo {
            kept: S::BoxMemo::default(),
            changed: None,
        },
    }];
    while let Some(Pending {
        u,
        xu,
        sums: inherited,
        mut memo,
    }) = stack.pop()
    {
        if work.stop.load(Ordering::Relaxed) {
            return Err(None);
        }
        if work.boxes.fetch_add(1, Ordering::Relaxed) >= opts.max_boxes {
            return fail(Undecided::Budget);
        }
        if proved.iter().any(|p| within(layout, &u, &p.cover)) {
            continue;
        }
        let (u, mut xu, narrowed) = match scratch.decide(system, layout, opts, u, xu, &mut memo) {
            Verdict::Empty => continue,
            Verdict::One { cover, image, x } => match admit(layout, &mut proved, cover, image, x) {
                Ok(()) => continue,
                Err(why) => return fail(why),
            },
            Verdict::Open(u, xu, narrowed) => (u, xu, narrowed),
        };
        if widest(&u).1 < opts.min_width {
            return fail(Undecided::SmallBox);
        }
        let (k, passed) = match inherited {
            Some(d) => (smeared(&u, &d), None),
            None => {
                let d = scratch.derivative_sums(system, layout, &u);
                (smeared(&u, &d), Some(d))
            }
        };
        let (left, right) = halves(u, k);
        let mut xr = xu.clone();
        layout.variable(k, right[k], &mut xr);
        layout.variable(k, left[k], &mut xu);
        // What the test kept is of this box, which the halves differ from in coordinate `k`
        // alone; unless the tests narrowed it in every coordinate (the halves' tests then
        // start afresh: what was kept would be sound for them, but looser).
        let memo = Memo {
            kept: memo.kept,
            changed: (!narrowed).then_some(k),
        };
        stack.push(Pending {
            u: right,
            xu: xr,
            sums: passed,
            memo: memo.clone(),
        });
        stack.push(Pending {
            u: left,
            xu,
            sums: passed,
            memo,
        });
    }
    Ok(proved)
}

/// A box still to examine: its search coordinates, the system's variables over it, the
/// derivative sums its parent left it, and what the system's test kept of its parent.
struct Pending<M> {
    u: Vec<Interval>,
    xu: Vec<Interval>,
    sums: Option<Sums>,
    memo: Memo<M>,
}

/// What a system's box test kept of a box's parent, and the search coordinate the box differs
/// from it in (`None`: nothing of it kept, or the parent narrowed since).
#[derive(Clone)]
struct Memo<M> {
    kept: M,
    changed: Option<usize>,
}

/// What the tests made of one box.
enum Verdict {
    /// No solution in it.
    Empty,
    /// At most one, in `cover` (which holds the box) and its image, at variables `x`.
    One {
        cover: Vec<Interval>,
        image: Vec<Interval>,
        x: Vec<f64>,
    },
    /// Undecided: the box (narrowed where the Krawczyk image allowed: then `true`) and its
    /// variables.
    Open(Vec<Interval>, Vec<Interval>, bool),
}

impl Scratch {
    /// Box `u` (with its variables `xu`) tested: by its ranges first (the direct evaluation,
    /// tighter than the one that comes with the interval Jacobian: at a point with six rests
    /// 11,626 -> 10,998 boxes), then, when no wider than the Krawczyk width, by the Krawczyk
    /// operator on the box and, where that contracted the box (a solution is likely near), on
    /// the box around a Newton point that covers it.
    fn decide<S: PolySystem>(
        &mut self,
        system: &S,
        layout: &Layout,
        opts: &SearchOptions,
        mut u: Vec<Interval>,
        mut xu: Vec<Interval>,
        memo: &mut Memo<S::BoxMemo>,
    ) -> Verdict {
        let width = widest(&u).1;
        if self.excluded(system, layout, &xu, memo) {
            return Verdict::Empty;
        }
        if width > opts.krawczyk_width {
            return Verdict::Open(u, xu, false);
        }
        let mut narrowed = false;
        match self.krawczyk(system, layout, &u, &xu) {
            Some(Test::Empty) => return Verdict::Empty,
            Some(Test::One(image)) => {
                let t: Vec<f64> = image.iter().map(|v| v.mid()).collect();
                let x = refined(system, layout, self, &t);
                return Verdict::One { cover: u, image, x };
            }
            Some(Test::Narrowed(v)) => {
                u = v;
                layout.variables(&u, &mut xu);
                narrowed = true;
            }
            None => {}
        }
        if widest(&u).1 > 0.5 * width {
            return Verdict::Open(u, xu, narrowed);
        }
        let t: Vec<f64> = u.iter().map(|v| v.mid()).collect();
        let Some(c) = self.newton(system, layout, &t) else {
            return Verdict::Open(u, xu, narrowed);
        };
        let cover: Vec<Interval> = c
            .iter()
            .zip(&u)
            .map(|(ci, v)| {
                let r = (ci - v.lo()).abs().max((v.hi() - ci).abs());
                Interval::around(*ci, 1.0625 * r + 1e-12 * (1.0 + ci.abs()))
            })
            .collect();
        if widest(&cover).1 > 4.0 * width.max(opts.min_width) {
            return Verdict::Open(u, xu, narrowed);
        }
        let mut xc = vec![Interval::point(0.0); system.size()];
        layout.variables(&cover, &mut xc);
        match self.krawczyk(system, layout, &cover, &xc) {
            Some(Test::One(image)) => {
                let x = refined(system, layout, self, &c);
                Verdict::One { cover, image, x }
            }
            _ => Verdict::Open(u, xu, narrowed),
        }
    }
}

/// The system's variables at search point `t`, refined by Newton where it settles.
fn refined<S: PolySystem>(
    system: &S,
    layout: &Layout,
    scratch: &mut Scratch,
    t: &[f64],
) -> Vec<f64> {
    let t = scratch
        .newton(system, layout, t)
        .unwrap_or_else(|| t.to_vec());
    let mut x = vec![0.0; system.size()];
    layout.point(&t, &mut x);
    x
}

/// Adds a proved box unless it holds a solution already proved; refuses one that cannot be
/// told apart from a proved box it meets.
fn admit(
    layout: &Layout,
    proved: &mut Vec<Proved>,
    cover: Vec<Interval>,
    image: Vec<Interval>,
    x: Vec<f64>,
) -> Result<(), Undecided> {
    for p in proved.iter() {
        if !meet(layout, &image, &p.image) {
            continue;
        }
        if within(layout, &image, &p.cover) || within(layout, &p.image, &cover) {
            return Ok(());
        }
        return Err(Undecided::Ambiguous);
    }
    proved.push(Proved { cover, image, x });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::homotopy::{Circle, Scalar, Structure};

    /// `x^2 = a`, homogenised `x^2 - a h^2`, with `|x| <= bound` at real solutions (or no
    /// bound).
    struct Square {
        structure: Structure,
        bound: Option<f64>,
    }

    impl Square {
        fn new(bound: Option<f64>) -> Square {
            Square {
                structure: Structure::new(vec![vec![0]], vec![vec![2]]).unwrap(),
                bound,
            }
        }
    }

    impl PolySystem for Square {
        type BoxMemo = ();
        fn size(&self) -> usize {
            1
        }
        fn parameter_count(&self) -> usize {
            1
        }
        fn structure(&self) -> &Structure {
            &self.structure
        }
        fn evaluate<T: Scalar>(
            &self,
            x: &[T],
            h: &[T],
            a: &[T],
            f: &mut [T],
            jac: Option<&mut [T]>,
        ) {
            f[0] = x[0] * x[0] - a[0] * h[0] * h[0];
            if let Some(j) = jac {
                j[0] = x[0].scale(2.0);
                j[1] = -(a[0] * h[0]).scale(2.0);
            }
        }
        fn parameter_derivative<T: Scalar>(
            &self,
            _x: &[T],
            h: &[T],
            _a: &[T],
            da: &[T],
            out: &mut [T],
        ) {
            out[0] = -(da[0] * h[0] * h[0]);
        }
        fn real_bound(&self, _v: usize) -> Option<f64> {
            self.bound
        }
    }

    /// `u cos theta + v sin theta = a` as the pair `(c, s)` on the unit circle:
    /// `c^2 + s^2 = h^2`, `u c + v s = a h`.
    struct Cosine {
        structure: Structure,
        circles: [Circle; 1],
        u: f64,
        v: f64,
    }

    impl Cosine {
        fn new() -> Cosine {
            Cosine::along(1.0, 0.0)
        }
        fn along(u: f64, v: f64) -> Cosine {
            Cosine {
                u,
                v,
                structure: Structure::new(vec![vec![0, 1]], vec![vec![2], vec![1]]).unwrap(),
                circles: [Circle {
                    cos: 0,
                    sin: 1,
                    equation: 0,
                }],
            }
        }
    }

    impl PolySystem for Cosine {
        type BoxMemo = ();
        fn size(&self) -> usize {
            2
        }
        fn parameter_count(&self) -> usize {
            1
        }
        fn structure(&self) -> &Structure {
            &self.structure
        }
        fn evaluate<T: Scalar>(
            &self,
            x: &[T],
            h: &[T],
            a: &[T],
            f: &mut [T],
            jac: Option<&mut [T]>,
        ) {
            f[0] = x[0] * x[0] + x[1] * x[1] - h[0] * h[0];
            f[1] = x[0].scale(self.u) + x[1].scale(self.v) - a[0] * h[0];
            if let Some(j) = jac {
                j[0] = x[0].scale(2.0);
                j[1] = x[1].scale(2.0);
                j[2] = -h[0].scale(2.0);
                j[3] = T::real(self.u);
                j[4] = T::real(self.v);
                j[5] = -a[0];
            }
        }
        fn parameter_derivative<T: Scalar>(
            &self,
            _x: &[T],
            h: &[T],
            _a: &[T],
            da: &[T],
            out: &mut [T],
        ) {
            out[0] = T::zero();
            out[1] = -(da[0] * h[0]);
        }
        fn circles(&self) -> Vec<Circle> {
            self.circles.to_vec()
        }
    }

    /// A system whose pairs name a variable twice or an equation out of range is refused.
    #[test]
    fn malformed_pairs_are_refused() {
        let opts = SearchOptions::default();
        for circles in [
            [Circle {
                cos: 0,
                sin: 0,
                equation: 0,
            }],
            [Circle {
                cos: 0,
                sin: 1,
                equation: 2,
            }],
            [Circle {
                cos: 0,
                sin: 7,
                equation: 0,
            }],
        ] {
            let system = Cosine {
                circles,
                ..Cosine::new()
            };
            let e = search_real(&system, &[0.5], &opts).unwrap_err();
            assert!(matches!(e, SearchError::Circles(_)), "{e}");
        }
    }

    fn roots(outcome: SearchOutcome) -> Vec<Vec<f64>> {
        match outcome {
            SearchOutcome::Complete(r) => r.into_iter().map(|r| r.x).collect(),
            SearchOutcome::Undecided(why) => panic!("undecided: {why:?}"),
        }
    }

    #[test]
    fn bounded_variables_are_searched_and_unbounded_ones_declined() {
        let opts = SearchOptions::default();
        let found = roots(
            search_real(&Square::new(Some(3.0)), &[2.0], &opts)
                .unwrap()
                .outcome,
        );
        assert_eq!(found.len(), 2);
        assert!(
            (found[0][0] + 2f64.sqrt()).abs() < 1e-15 && (found[1][0] - 2f64.sqrt()).abs() < 1e-15
        );
        // No real root: every box discarded.
        assert!(
            roots(
                search_real(&Square::new(Some(3.0)), &[-1.0], &opts)
                    .unwrap()
                    .outcome
            )
            .is_empty()
        );
        // Roots beyond the bound are outside the domain.
        assert!(
            roots(
                search_real(&Square::new(Some(1.0)), &[4.0], &opts)
                    .unwrap()
                    .outcome
            )
            .is_empty()
        );
        let s = search_real(&Square::new(None), &[2.0], &opts).unwrap();
        assert_eq!(
            s.outcome,
            SearchOutcome::Undecided(Undecided::Unbounded { var: 0 })
        );
        assert!(search_real(&Square::new(None), &[1.0, 2.0], &opts).is_err());
        // Options that would not bound the work are refused, naming the field.
        for (bad, field) in [
            (
                SearchOptions {
                    max_boxes: 0,
                    ..opts
                },
                "max_boxes",
            ),
            (
                SearchOptions {
                    max_boxes: MAX_BOXES + 1,
                    ..opts
                },
                "max_boxes",
            ),
            (
                SearchOptions {
                    min_width: 0.0,
                    ..opts
                },
                "min_width",
            ),
            (
                SearchOptions {
                    min_width: f64::NAN,
                    ..opts
                },
                "min_width",
            ),
            (
                SearchOptions {
                    krawczyk_width: f64::INFINITY,
                    ..opts
                },
                "krawczyk_width",
            ),
            (
                SearchOptions {
                    krawczyk_width: -1.0,
                    ..opts
                },
                "krawczyk_width",
            ),
        ] {
            let e = search_real(&Square::new(Some(3.0)), &[2.0], &bad).unwrap_err();
            assert!(e.to_string().contains(field), "{e}");
        }
    }

    #[test]
    fn angles_are_searched_round_the_circle() {
        let opts = SearchOptions::default();
        let found = roots(search_real(&Cosine::new(), &[0.5], &opts).unwrap().outcome);
        assert_eq!(found.len(), 2, "{found:?}");
        for x in &found {
            assert!((x[0] - 0.5).abs() < 1e-15 && (x[1].abs() - 0.75f64.sqrt()).abs() < 1e-15);
        }
        // sin theta = 0 at theta = 0 and at theta = pi, where the domain's two ends meet and
        // overlap: two roots, not three.
        let sine = Cosine::along(0.0, 1.0);
        let found = roots(search_real(&sine, &[0.0], &opts).unwrap().outcome);
        assert_eq!(found.len(), 2, "{found:?}");
        assert!((found[0][0] + 1.0).abs() < 1e-15 && (found[1][0] - 1.0).abs() < 1e-15);
        // Two roots either side of pi, 9e-5 apart.
        let found = roots(
            search_real(&Cosine::new(), &[-1.0 + 1e-9], &opts)
                .unwrap()
                .outcome,
        );
        assert_eq!(found.len(), 2);
        // cos theta = 1 is a double root (the line touches the circle): no box can prove it
        // alone, and the search says so instead of counting it.
        let s = search_real(&Cosine::new(), &[1.0], &opts).unwrap();
        assert_eq!(s.outcome, SearchOutcome::Undecided(Undecided::SmallBox));
        // A budget too small to decide.
        let tight = SearchOptions {
            max_boxes: 3,
            ..opts
        };
        let s = search_real(&Cosine::new(), &[0.5], &tight).unwrap();
        assert_eq!(s.outcome, SearchOutcome::Undecided(Undecided::Budget));
        assert_eq!(s.boxes, 3);
    }

    fn rng(g: &mut crate::rng::SplitMix64) -> f64 {
        g.unit()
    }

    /// The trigonometric enclosures hold the function at points sampled in the interval and at
    /// its ends, for intervals anywhere in a few turns, narrow and wide, across extrema.
    #[test]
    fn cosine_and_sine_enclosures_hold_their_values() {
        let mut seed = crate::rng::SplitMix64::new(0);
        for i in 0..20_000 {
            let lo = -8.0 + 16.0 * rng(&mut seed);
            let w = if i % 3 == 0 {
                1e-9
            } else {
                7.0 * rng(&mut seed) * rng(&mut seed)
            };
            let t = Interval::new(lo, lo + w);
            let (c, s) = (cos_of(t), sin_of(t));
            for k in 0..=8 {
                let v = t.lo() + (t.hi() - t.lo()) * k as f64 / 8.0;
                assert!(
                    c.lo() <= v.cos() && v.cos() <= c.hi(),
                    "cos {v} in {t:?}: {c:?}"
                );
                assert!(
                    s.lo() <= v.sin() && v.sin() <= s.hi(),
                    "sin {v} in {t:?}: {s:?}"
                );
            }
        }
        // Extrema inside, and at the ends.
        let pi = std::f64::consts::PI;
        assert_eq!(cos_of(Interval::new(-0.1, 0.1)).hi(), 1.0);
        assert_eq!(cos_of(Interval::new(3.0, 3.2)).lo(), -1.0);
        assert_eq!(cos_of(Interval::new(pi, 3.5)).lo(), -1.0);
        assert_eq!(sin_of(Interval::new(-pi / 2.0, -1.0)).lo(), -1.0);
        assert_eq!(sin_of(Interval::new(7.0, 8.0)).hi(), 1.0);
        assert!(cos_of(Interval::new(0.5, 1.0)).hi() < 0.9);
    }

    #[test]
    fn angles_compare_modulo_a_turn() {
        let layout = Layout {
            coords: vec![Coord::Angle { cos: 0, sin: 1 }, Coord::Raw { var: 2 }],
            rows: vec![1, 2],
            domain: vec![],
        };
        let pi = std::f64::consts::PI;
        let near_pi = [Interval::new(pi - 1e-3, pi + 1e-3), Interval::new(0.0, 1.0)];
        let near_minus_pi = [
            Interval::new(-pi - 1e-4, -pi + 1e-4),
            Interval::new(0.2, 0.3),
        ];
        assert!(within(&layout, &near_minus_pi, &near_pi));
        assert!(meet(&layout, &near_pi, &near_minus_pi));
        // The raw coordinate is not periodic.
        let shifted_raw = [
            Interval::new(-pi - 1e-4, -pi + 1e-4),
            Interval::new(0.2 + TAU, 0.3 + TAU),
        ];
        assert!(!within(&layout, &shifted_raw, &near_pi));
        assert!(!meet(&layout, &shifted_raw, &near_pi));
        let apart = [Interval::new(0.0, 1.0), Interval::new(0.0, 1.0)];
        assert!(!meet(&layout, &apart, &near_pi));
    }
}
