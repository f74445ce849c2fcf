//! The path tracker: an adaptive fourth-order Runge-Kutta predictor on the Davidenko equation
//! `H_x dx/dt = -H_t`, a Newton corrector at the new `t` (to a looser tolerance along the path
//! than at its end), step halving on failure and step lengths aimed at a predictor error after
//! success; and the Cauchy endgame for paths that end at a singular solution.

use super::paired::{PairRow, PairedLu};
use super::scalar::C64;
use std::f64::consts::TAU;

/// A homotopy `H(x, t)` from a start system at `t = 0` to a target at `t = 1`.
pub(crate) trait Homotopy {
    /// `H`, `dH/dx` (row-major) and `dH/dt` at `(x, t)`; `t` may be complex (the endgame
    /// loops around `t = 1`).
    fn eval(&mut self, x: &[C64], t: C64, h: &mut [C64], hx: &mut [C64], ht: &mut [C64]);
    /// How near `x` is to infinity: the smallest homogenising coordinate relative to its
    /// group (zero at infinity).
    fn finiteness(&self, x: &[C64]) -> f64;
}

/// Bounds and tolerances of path tracking.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackOptions {
    /// The most predictor-corrector steps on one path (the endgame included).
    pub max_steps: usize,
    /// The largest step in `t` from the start system (its paths turn sharply near where they
    /// go to infinity) ...
    pub max_step: f64,
    /// ... and in a parameter homotopy (smooth paths between nearby instances).
    pub max_parameter_step: f64,
    /// A step below this ends the path as failed.
    pub min_step: f64,
    /// Newton's relative tolerance at endpoints and in the endgame (whose loops compare
    /// points to `1e-8`) ...
    pub tolerance: f64,
    /// ... and at each step before it, where a point only needs to be near enough the path
    /// for the next prediction (`1e-5`, Bertini's default tracking tolerance before its
    /// endgame; the endpoint is refined to `tolerance` all the same). Over 400 points of
    /// `paper-spatial` `1e-5` took 5 % fewer evaluations than `1e-6` and 10 % fewer than
    /// `1e-7`, with the same solutions.
    pub step_tolerance: f64,
    /// A path whose largest coordinate exceeds this goes to infinity (the system's variables
    /// are scaled so that real solutions are of size about one).
    pub divergence: f64,
    /// Where the endgame begins: `t = 1 - endgame`.
    pub endgame: f64,
}

impl Default for TrackOptions {
    fn default() -> Self {
        TrackOptions {
            max_steps: 20_000,
            max_step: 0.05,
            max_parameter_step: 0.2,
            min_step: 1e-13,
            tolerance: 1e-10,
            step_tolerance: 1e-5,
            divergence: 1e8,
            endgame: 0.02,
        }
    }
}

/// How a path ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathEnd {
    /// At a nonsingular solution of the target (Newton at `t = 1` converges quadratically).
    Regular,
    /// At a singular solution, estimated by the Cauchy endgame; `winding` paths meet there in
    /// one cycle.
    Singular {
        /// The winding number of the cycle of paths.
        winding: usize,
    },
    /// The path left every bound (no finite solution at its end).
    AtInfinity,
    /// Tracking failed (step below the minimum, the step limit reached, or the endgame did not
    /// settle): a solution may be missed.
    Failed,
}

/// One tracked path.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// How it ended.
    pub end: PathEnd,
    /// The endpoint (or the last point reached).
    pub x: Vec<C64>,
    /// Steps taken.
    pub steps: usize,
}

pub(crate) fn norm(x: &[C64]) -> f64 {
    x.iter()
        .fold(0.0f64, |m, v| m.max(v.re.abs().max(v.im.abs())))
}

/// Buffers of one tracker, reused from path to path (no allocation per step).
pub(crate) struct Tracker {
    n: usize,
    lu: PairedLu,
    h: Vec<C64>,
    hx: Vec<C64>,
    ht: Vec<C64>,
    k: [Vec<C64>; 4],
    y: Vec<C64>,
    steps: usize,
    /// The last two-correction Newton step's contraction `dx_1 / dx_0^2` on this path.
    contraction: Option<f64>,
    /// Newton's tolerance in the segment being tracked.
    segment_tolerance: f64,
    /// The last accepted step length in `t`, where the next segment starts (a path's steps
    /// change smoothly from segment to segment; a fresh path starts small).
    step_hint: f64,
    /// The last corrector's first correction relative to the point: the predictor's error.
    first_correction: f64,
    /// `dx/dt` at the last accepted point `(cached_x, cached_t)`, from the corrector's last
    /// factorisation (one correction away, at most the predictor's error): the next step's
    /// first RK4 stage, and a rejected step's retry, need no evaluation of their own.
    cached_v: Vec<C64>,
    cached_x: Vec<C64>,
    cached_t: Option<C64>,
    opts: TrackOptions,
}

/// A fresh path's first step, as a fraction of the largest.
const FIRST_STEP: f64 = 0.1;
/// The relative predictor error (the corrector's first correction) that step lengths aim at:
/// a third of the most a step may have (`1e-2`, beyond which it is rejected), where Newton
/// still reaches the step tolerance in about two corrections. Of `1e-3`, `3e-3`, `5e-3` and
/// `1e-2`, the fewest evaluations over 400 points of `paper-spatial` (every joint failed).
const TARGET_ERROR: f64 = 3e-3;
/// A step's length is at most this many times the last one's ...
const MAX_GROWTH: f64 = 4.0;
/// ... at least this fraction of it (an accepted step with a large error) ...
const MIN_GROWTH: f64 = 0.7;
/// ... and aimed a little short of the target.
const SAFETY: f64 = 0.9;

enum Step {
    Done,
    Diverged,
    Failed,
}

impl Tracker {
    pub(crate) fn new(n: usize, opts: TrackOptions) -> Tracker {
        Tracker::with_pairs(n, &[], opts)
    }

    /// A tracker whose Jacobians have the rows `pairs` with two nonzero entries each (the circle
    /// equations of an affine homotopy): its linear solves eliminate them first.
    pub(crate) fn with_pairs(n: usize, pairs: &[PairRow], opts: TrackOptions) -> Tracker {
        let z = || vec![C64::new(0.0, 0.0); n];
        Tracker {
            n,
            lu: PairedLu::new(n, pairs),
            h: z(),
            hx: vec![C64::new(0.0, 0.0); n * n],
            ht: z(),
            k: [z(), z(), z(), z()],
            y: z(),
            steps: 0,
            segment_tolerance: opts.tolerance,
            contraction: None,
            step_hint: FIRST_STEP * opts.max_step,
            first_correction: 0.0,
            cached_v: z(),
            cached_x: z(),
            cached_t: None,
            opts,
        }
    }

    /// `dx/dtau` along the segment `t = t0 + tau dt` into `self.k[slot]`.
    fn velocity<H: Homotopy>(
        &mut self,
        hom: &mut H,
        x: &[C64],
        t: C64,
        dt: C64,
        slot: usize,
    ) -> bool {
        if self.cached_t == Some(t) && self.cached_x[..] == x[..self.n] {
            for i in 0..self.n {
                self.k[slot][i] = self.cached_v[i] * dt;
            }
            return true;
        }
        hom.eval(x, t, &mut self.h, &mut self.hx, &mut self.ht);
        if !self.lu.factor(&self.hx) {
            return false;
        }
        let out = &mut self.k[slot];
        for i in 0..self.n {
            out[i] = -self.ht[i] * dt;
        }
        self.lu.solve(out);
        out.iter().all(|v| v.re.is_finite() && v.im.is_finite())
    }

    /// Newton at fixed `t` from `x` (in place), at most `iterations` corrections: converged
    /// when a correction is within the tolerance, or when the next one, estimated from the
    /// contraction of the last two (`dx_k^2 / dx_(k-1)`, an overestimate once convergence is
    /// quadratic), would be. `along_path`: a corrector step of a path, where after the first
    /// correction the next is estimated from the last step's contraction (`kappa dx_0^2`, the
    /// path's Newton constant changing slowly), so that one correction may do; an endpoint's
    /// refinement is never accepted on that estimate.
    fn correct<H: Homotopy>(
        &mut self,
        hom: &mut H,
        x: &mut [C64],
        t: C64,
        iterations: usize,
        tolerance: f64,
        along_path: bool,
    ) -> bool {
        let mut last = f64::INFINITY;
        for it in 0..iterations {
            hom.eval(x, t, &mut self.h, &mut self.hx, &mut self.ht);
            if !self.lu.factor(&self.hx) {
                return false;
            }
            for v in self.h.iter_mut() {
                *v = -*v;
            }
            self.lu.solve(&mut self.h);
            let scale = 1.0 + norm(x);
            let dx = norm(&self.h);
            if !dx.is_finite() || (it == 0 && dx > 1e-2 * scale) || (it > 0 && dx >= last) {
                return false;
            }
            if it == 0 {
                self.first_correction = dx / scale;
            }
            for (xi, d) in x.iter_mut().zip(&self.h) {
                *xi += *d;
            }
            let tol = tolerance * scale;
            if it == 1 && along_path {
                self.contraction = Some(dx / (last * last));
            }
            // The next correction's size: from this one's contraction, or after the first
            // correction along a path from the last step's (Newton's `dx_1 ~ kappa dx_0^2`).
            let guess = match (it, self.contraction) {
                (0, Some(kappa)) if along_path => kappa * dx * dx,
                (0, _) => f64::INFINITY,
                _ => dx * (dx / last),
            };
            if dx <= tol || guess <= tol {
                return true;
            }
            last = dx;
        }
        false
    }

    /// Tracks `x` (in place) along the straight segment from `t0` to `t1`.
    fn segment<H: Homotopy>(&mut self, hom: &mut H, x: &mut [C64], t0: C64, t1: C64) -> Step {
        let n = self.n;
        let dt = t1 - t0;
        let length = dt.norm();
        let (mut tau, mut h) = (
            0.0f64,
            (self.step_hint.min(self.opts.max_step) / length).min(1.0),
        );
        let mut retried = false;
        while tau < 1.0 {
            if self.steps >= self.opts.max_steps {
                return Step::Failed;
            }
            self.steps += 1;
            h = h.min(1.0 - tau);
            let t = t0 + dt * tau;
            let ok = self.rk4(hom, x, t, dt, h);
            let mut accepted = false;
            if ok {
                let tn = if tau + h >= 1.0 {
                    t1
                } else {
                    t0 + dt * (tau + h)
                };
                let mut y = std::mem::take(&mut self.y);
                accepted = self.correct(hom, &mut y, tn, 3, self.segment_tolerance, true);
                if accepted {
                    x.copy_from_slice(&y[..n]);
                    // The tangent at the new point, from the corrector's last factorisation.
                    for i in 0..n {
                        self.cached_v[i] = -self.ht[i];
                    }
                    self.lu.solve(&mut self.cached_v);
                    self.cached_x.copy_from_slice(&x[..n]);
                    self.cached_t = Some(tn);
                }
                self.y = y;
            }
            if accepted {
                tau += h;
                self.step_hint = h * length;
                // The next step from this one's predictor error: fourth order, so the error
                // scales as `h^5`; aimed at `TARGET_ERROR`, growing at most `MAX_GROWTH` times
                // (not at all just after a rejection), shrinking at most to `MIN_GROWTH`.
                let aim = SAFETY
                    * (TARGET_ERROR / self.first_correction.max(f64::MIN_POSITIVE)).powf(0.2);
                let growth = aim.clamp(MIN_GROWTH, if retried { 1.0 } else { MAX_GROWTH });
                h = (h * growth).min(self.opts.max_step / length);
                retried = false;
                if norm(x) > self.opts.divergence {
                    return Step::Diverged;
                }
            } else {
                h *= 0.5;
                retried = true;
                if h * length < self.opts.min_step {
                    return if norm(x) > self.opts.divergence.sqrt() {
                        Step::Diverged
                    } else {
                        Step::Failed
                    };
                }
            }
        }
        Step::Done
    }

    /// The RK4 prediction from `x` at `t` by `h` (fraction of the segment `dt`), into `self.y`.
    fn rk4<H: Homotopy>(&mut self, hom: &mut H, x: &[C64], t: C64, dt: C64, h: f64) -> bool {
        let n = self.n;
        let mut y = std::mem::take(&mut self.y);
        let half = C64::new(0.5 * h, 0.0);
        let ok = (|| {
            if !self.velocity(hom, x, t, dt, 0) {
                return false;
            }
            for i in 0..n {
                y[i] = x[i] + self.k[0][i] * half;
            }
            if !self.velocity(hom, &y, t + dt * (0.5 * h), dt, 1) {
                return false;
            }
            for i in 0..n {
                y[i] = x[i] + self.k[1][i] * half;
            }
            if !self.velocity(hom, &y, t + dt * (0.5 * h), dt, 2) {
                return false;
            }
            for i in 0..n {
                y[i] = x[i] + self.k[2][i] * h;
            }
            if !self.velocity(hom, &y, t + dt * h, dt, 3) {
                return false;
            }
            for i in 0..n {
                y[i] = x[i]
                    + (self.k[0][i] + self.k[1][i] * 2.0 + self.k[2][i] * 2.0 + self.k[3][i])
                        * (h / 6.0);
            }
            true
        })();
        self.y = y;
        ok
    }

    /// A fresh path's state: no steps, a small first step, no tangent or contraction from
    /// another path, the step tolerance.
    fn begin_path(&mut self) {
        self.steps = 0;
        self.step_hint = FIRST_STEP * self.opts.max_step;
        self.cached_t = None;
        self.contraction = None;
        self.segment_tolerance = self.opts.step_tolerance;
    }

    /// Tracks one path from `x0` at `t = 0` straight to `t = 1`, no endgame, and refines its
    /// end by Newton: [`PathEnd::Regular`] when both succeed (the end is then only presumed
    /// nonsingular: a caller certifies it, and tracks the path again with [`Tracker::track`]
    /// where that fails), [`PathEnd::Failed`] otherwise. The fast way for paths expected to end
    /// regular, as a parameter homotopy's between generic points do.
    pub(crate) fn track_direct<H: Homotopy>(&mut self, hom: &mut H, x0: &[C64]) -> Path {
        self.begin_path();
        let mut x = x0.to_vec();
        let one = C64::new(1.0, 0.0);
        let done = matches!(
            self.segment(hom, &mut x, C64::new(0.0, 0.0), one),
            Step::Done
        );
        let end = if done && self.correct(hom, &mut x, one, 4, self.opts.tolerance, false) {
            PathEnd::Regular
        } else {
            PathEnd::Failed
        };
        Path {
            end,
            x,
            steps: self.steps,
        }
    }

    /// Tracks one path from `x0` at `t = 0` to its end at `t = 1`.
    pub(crate) fn track<H: Homotopy>(&mut self, hom: &mut H, x0: &[C64]) -> Path {
        self.begin_path();
        let mut x = x0.to_vec();
        let one = C64::new(1.0, 0.0);
        let s0 = self.opts.endgame;
        let end = (|| {
            match self.segment(hom, &mut x, C64::new(0.0, 0.0), C64::new(1.0 - s0, 0.0)) {
                Step::Done => {}
                Step::Diverged | Step::Failed => return PathEnd::Failed,
            }
            // First the direct way: a regular endpoint needs no endgame (not tried for a path
            // already heading to infinity, nor for long: a singular end takes the endgame).
            if hom.finiteness(&x) > 1e-2 {
                let mut direct = x.clone();
                let (mark, budget) = (self.steps, self.opts.max_steps);
                self.opts.max_steps = (mark + 200).min(budget);
                let done = matches!(
                    self.segment(hom, &mut direct, C64::new(1.0 - s0, 0.0), one),
                    Step::Done
                );
                self.opts.max_steps = budget;
                if done && self.regular_at(hom, &mut direct, one) {
                    x = direct;
                    return PathEnd::Regular;
                }
            }
            self.segment_tolerance = self.opts.tolerance;
            self.cauchy(hom, &mut x, s0)
        })();
        Path {
            end,
            x,
            steps: self.steps,
        }
    }

    /// Whether `x` is a nonsingular solution at `t` (Newton refines it in place, and the
    /// Jacobian's pivots stay within a ratio of `1e8`, relative to the point's scale).
    fn regular_at<H: Homotopy>(&mut self, hom: &mut H, x: &mut [C64], t: C64) -> bool {
        self.correct(hom, x, t, 4, self.opts.tolerance, false) && {
            hom.eval(x, t, &mut self.h, &mut self.hx, &mut self.ht);
            // A point far out on the chart (small homogenising coordinates) has a Jacobian
            // scaled by them: the bound on the pivot ratio grows with that scale.
            let f = hom.finiteness(x).clamp(1e-6, 1.0);
            self.lu.factor(&self.hx) && self.lu.pivot_ratio() < 1e8 / (f * f)
        }
    }

    /// The endgame from `x` at `t = 1 - s`: at radii shrinking by four, a path whose
    /// homogenising coordinate falls with the radius (`h ~ s^v`, `v > 0`) goes to infinity;
    /// otherwise a loop around `t = 1` (the Cauchy endgame) averages `x` over the loop (the
    /// trapezoid rule), and estimates at two radii agreeing end the path.
    fn cauchy<H: Homotopy>(&mut self, hom: &mut H, x: &mut Vec<C64>, mut s: f64) -> PathEnd {
        const CHORDS: usize = 16;
        const MOST_WINDING: usize = 8;
        const RADII: usize = 12;
        let n = self.n;
        let mut previous: Option<Vec<C64>> = None;
        let mut ratios: Vec<f64> = vec![hom.finiteness(x)];
        for _ in 0..RADII {
            // Closer to t = 1 first, watching the homogenising coordinates.
            let next = s / 4.0;
            match self.segment(hom, x, C64::new(1.0 - s, 0.0), C64::new(1.0 - next, 0.0)) {
                Step::Done => {}
                Step::Diverged | Step::Failed => return PathEnd::Failed,
            }
            s = next;
            let r = hom.finiteness(x);
            ratios.push(r);
            let k = ratios.len();
            let falling = r < 0.9 * ratios[k - 2];
            if r < 1e-10 || (k >= 3 && r < 1e-3 && falling && ratios[k - 2] < 0.9 * ratios[k - 3]) {
                return PathEnd::AtInfinity;
            }
            if falling {
                // Heading for infinity, perhaps: no loop until that is settled.
                previous = None;
                continue;
            }
            let start = x.clone();
            let mut sum = vec![C64::new(0.0, 0.0); n];
            let mut winding = 0;
            let mut closed = false;
            let mut vertex = 0usize;
            let mut y = x.clone();
            while winding < MOST_WINDING {
                for (a, v) in sum.iter_mut().zip(y.iter()) {
                    *a += *v;
                }
                let at = |j: usize| {
                    let th = TAU * j as f64 / CHORDS as f64;
                    C64::new(1.0 - s * th.cos(), -s * th.sin())
                };
                match self.segment(hom, &mut y, at(vertex), at(vertex + 1)) {
                    Step::Done => {}
                    Step::Diverged | Step::Failed => return PathEnd::Failed,
                }
                vertex += 1;
                if vertex.is_multiple_of(CHORDS) {
                    winding += 1;
                    let d: Vec<C64> = y.iter().zip(&start).map(|(a, b)| a - b).collect();
                    if norm(&d) <= 1e-6 * (1.0 + norm(&start)) {
                        closed = true;
                        break;
                    }
                }
            }
            if !closed {
                // Too many paths in one cycle to loop here: closer to t = 1.
                previous = None;
                continue;
            }
            let count = (winding * CHORDS) as f64;
            let estimate: Vec<C64> = sum.iter().map(|v| v / count).collect();
            if let Some(p) = &previous {
                let d: Vec<C64> = estimate.iter().zip(p).map(|(a, b)| a - b).collect();
                if norm(&d) <= 1e-8 * (1.0 + norm(&estimate)) {
                    let mut refined = estimate.clone();
                    if winding == 1 && self.regular_at(hom, &mut refined, C64::new(1.0, 0.0)) {
                        *x = refined;
                        return PathEnd::Regular;
                    }
                    // A singular estimate far out (a small homogenising coordinate) may be a
                    // path creeping to infinity: that is settled closer to t = 1.
                    if hom.finiteness(&estimate) > 1e-2 {
                        *x = estimate;
                        return PathEnd::Singular { winding };
                    }
                }
            }
            previous = Some(estimate);
        }
        PathEnd::Failed
    }
}
