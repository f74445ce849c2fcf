//! The rests of the failed joint for given actuated joints, the healthy arm's configurations,
//! and the targeted solves that reach one cell's centre.

use crate::label::Label;
use freeswing_gravity::{FailureWorkspace, GravityTorques, Stability};
use freeswing_model::{Failure, JacobianRows, JointIndex, Kinematics, RestKind};
use freeswing_rests::newton::min_norm_step;
use nalgebra::{DMatrix, DVector};

/// Values scanned over the failed joint's range when its torque is not a sinusoid (a spring, a
/// prismatic joint): each sign change between neighbours is bisected.
const SCAN: usize = 64;
/// Values scanned over the failed joint's range for rests inside a partial failure's torque
/// band.
const BAND_SCAN: usize = 16;
/// Bisection steps per bracketed root.
const BISECTIONS: usize = 60;
/// Newton iterations of a targeted solve.
const SOLVE_ITERATIONS: usize = 40;

/// One rest (or, for the healthy arm, one configuration): its label and joint values.
#[derive(Clone, Debug)]
pub(crate) struct Found {
    pub(crate) label: Label,
    pub(crate) tip: [f64; 3],
    pub(crate) q: Vec<f64>,
}

/// What samples and solves: the post-failure rests or the healthy arm's configurations.
pub(crate) trait Source: Sync {
    /// Dimensions of the sample cube.
    fn dims(&self) -> usize;
    /// A per-thread worker.
    fn worker(&self) -> Box<dyn Worker + '_>;
}

/// A per-thread sampler and solver.
pub(crate) trait Worker {
    /// Every rest whose sampled joints are `u` (in the unit cube), into `out`.
    fn sample(
        &mut self,
        u: &[f64],
        out: &mut Vec<Found>,
    ) -> Result<(), freeswing_model::ModelError>;
    /// A rest with its tip at `target`, from the rest `from`, labelled; `None` when the solve
    /// does not converge within the limits.
    fn solve(&mut self, target: &[f64; 3], from: &[f64]) -> Option<Found>;
}

/// A joint's sampling range: its limits in force, else a full turn for a revolute joint.
pub(crate) fn range(failure: &Failure<'_>, j: usize) -> Option<(f64, f64)> {
    match failure.limits(JointIndex::new(j)) {
        Some(l) => Some((l.lower, l.upper)),
        None => (failure.chain().joints()[j].kind() == freeswing_model::JointKind::Revolute)
            .then_some((-std::f64::consts::PI, std::f64::consts::PI)),
    }
}

/// Every joint's range, or the first (zero-based) joint that has none.
pub(crate) fn ranges(failure: &Failure<'_>) -> Result<Vec<(f64, f64)>, usize> {
    (0..failure.chain().dof())
        .map(|j| range(failure, j).ok_or(j))
        .collect()
}

/// A point turned about a joint's axis (Rodrigues' formula), the turn's parts computed once so
/// that many angles cost a few products each: the sampled tip at `q_K = 0` turned by `q_K`
/// (the workspace's rests, and every value of a lock sweep).
pub(crate) struct Turn {
    centre: freeswing_model::Vec3,
    radial: freeswing_model::Vec3,
    across: freeswing_model::Vec3,
}

impl Turn {
    /// The turn of `point` about the axis through `origin` along the unit `axis`.
    pub(crate) fn new(
        point: &freeswing_model::Vec3,
        origin: &freeswing_model::Vec3,
        axis: &freeswing_model::Vec3,
    ) -> Turn {
        let arm = point - origin;
        let along = axis * axis.dot(&arm);
        Turn {
            centre: origin + along,
            radial: arm - along,
            across: axis.cross(&arm),
        }
    }
    /// The point turned by the angle whose sine and cosine are `(s, c)`.
    pub(crate) fn by(&self, (s, c): (f64, f64)) -> [f64; 3] {
        let t = self.centre + self.radial * c + self.across * s;
        [t.x, t.y, t.z]
    }
}

fn tip_of(kin: &Kinematics<'_>) -> [f64; 3] {
    let t = kin.tip();
    [t.x, t.y, t.z]
}

/// Most a targeted solve moves the joints per step (radians or metres, the step's norm).
const MAX_MOVE: f64 = 0.5;

/// Moves the joints `free` of `q` by `step` (one entry each), each clamped into its limits in
/// force.
fn clamped_move(
    failure: &Failure<'_>,
    ranges: &[(f64, f64)],
    q: &mut [f64],
    free: &[usize],
    step: &DVector<f64>,
) {
    for (c, &j) in free.iter().enumerate() {
        let v = q[j] + step[c];
        q[j] = if failure.limits(JointIndex::new(j)).is_some() {
            v.clamp(ranges[j].0, ranges[j].1)
        } else {
            v
        };
    }
}

/// The failed arm: actuated joints sampled, the failed joint at every rest.
pub(crate) struct Rests<'a, 'c> {
    pub(crate) failure: &'a Failure<'c>,
    pub(crate) ranges: Vec<(f64, f64)>,
}

impl Source for Rests<'_, '_> {
    fn dims(&self) -> usize {
        self.ranges.len() - 1
    }
    fn worker(&self) -> Box<dyn Worker + '_> {
        let chain = self.failure.chain();
        let n = chain.dof();
        Box::new(RestWorker {
            failure: self.failure,
            ranges: &self.ranges,
            ws: FailureWorkspace::new(self.failure),
            torques: GravityTorques::new(chain),
            kin: Kinematics::new(chain),
            q: vec![0.0; n],
            grad: DVector::zeros(n),
            jac: DMatrix::zeros(chain.task_rows().count(), n),
            scale: torque_scale(self.failure),
        })
    }
}

/// `|g|` times the lever moment of the failed joint (at least a tiny positive number): the
/// torque that counts as large.
fn torque_scale(failure: &Failure<'_>) -> f64 {
    let chain = failure.chain();
    (chain.gravity().norm() * chain.lever_moment(failure.joint())).max(1e-300)
}

struct RestWorker<'a, 'c> {
    failure: &'a Failure<'c>,
    ranges: &'a [(f64, f64)],
    ws: FailureWorkspace<'c>,
    /// Gravity torques alone (no derivatives), for the sampling's many torque evaluations.
    torques: GravityTorques<'c>,
    kin: Kinematics<'c>,
    q: Vec<f64>,
    grad: DVector<f64>,
    jac: DMatrix<f64>,
    scale: f64,
}

impl RestWorker<'_, '_> {
    fn k(&self) -> usize {
        self.failure.joint().get()
    }

    /// `tau_K` with the failed joint at `v` and the others where `q` has them: the gravity
    /// torque and the joint's spring, without derivatives.
    fn tau_at(&mut self, v: f64) -> Result<f64, freeswing_model::ModelError> {
        let k = self.k();
        self.q[k] = v;
        let g = self.torques.torques(&self.q)?[k];
        let spring = self.failure.chain().joints()[k]
            .spring()
            .map_or(0.0, |s| s.stiffness * (v - s.rest));
        Ok(g + spring)
    }

    /// The rest at the current `q` with the failed joint at `v`, if it is one: within the limits
    /// for `rest`, its torque holding it, labelled `label`, or by its stability when `None`
    /// (stop rests are stable).
    fn accept(
        &mut self,
        v: f64,
        rest: RestKind,
        label: Option<Label>,
        out: &mut Vec<Found>,
    ) -> Result<(), freeswing_model::ModelError> {
        let tau = self.tau_at(v)?;
        let partial = self.failure.is_partial();
        let holds = match rest {
            RestKind::Free if partial => self.failure.torque_holds(rest, tau),
            RestKind::Free => tau.abs() <= 1e-9 * self.scale,
            _ => self.failure.torque_holds(rest, tau),
        };
        if !holds {
            return Ok(());
        }
        let mut q = self.q.clone();
        if !self.failure.place(&mut q, rest) {
            return Ok(());
        }
        let label = match (rest, label) {
            // Within the torque band the joint's remaining torque holds it against a push
            // (at the band's edge it cannot: there it is the stop-like rest of the level).
            (RestKind::Free, _) if partial => {
                if tau.abs() < self.failure.torque_bound() {
                    Label::Stable
                } else {
                    Label::Unstable
                }
            }
            (RestKind::Free, Some(l)) => l,
            (RestKind::Free, None) => {
                self.ws.update(&q)?;
                match self.ws.stability().stability {
                    Stability::Stable => Label::Stable,
                    Stability::Neutral => Label::Neutral,
                    Stability::Unstable => Label::Unstable,
                }
            }
            _ => Label::Stable,
        };
        self.kin.update(&q)?;
        out.push(Found {
            label,
            tip: tip_of(&self.kin),
            q,
        });
        Ok(())
    }

    /// The free rests over the failed joint's range at the current actuated joints: every root
    /// of `tau_K`, and for a partial failure (`|tau_K| <= T` holds the joint) also every value
    /// of a scan over the range inside the band (the roots make sure a narrow band is met).
    /// Returns whether the stop rests were found too ([`RestWorker::turned_rests`]).
    fn free_rests(&mut self, out: &mut Vec<Found>) -> Result<bool, freeswing_model::ModelError> {
        let stops_done = self.zero_torque_rests(out)?;
        if self.failure.is_partial() {
            let (lo, hi) = self.ranges[self.k()];
            for i in 0..BAND_SCAN {
                let v = lo + (hi - lo) * (i as f64 + 0.5) / BAND_SCAN as f64;
                self.accept(v, RestKind::Free, None, out)?;
            }
        }
        Ok(stops_done)
    }

    /// The roots of `tau_K` over the failed joint's range at the current actuated joints (and,
    /// for a full failure of a joint without a spring, the stop rests: the return value).
    fn zero_torque_rests(
        &mut self,
        out: &mut Vec<Found>,
    ) -> Result<bool, freeswing_model::ModelError> {
        let k = self.k();
        let (lo, hi) = self.ranges[k];
        if self.failure.chain().joints()[k].is_periodic() {
            // tau_K = c0 + c1 cos q_K + c2 sin q_K: turning the joint turns everything after it
            // about its fixed axis, and the torque is linear in the rotation. Its derivative,
            // the stability margin (eq. 24), is -c1 sin q_K + c2 cos q_K.
            use std::f64::consts::{FRAC_PI_2, PI};
            let (t0, t1, t2) = (self.tau_at(0.0)?, self.tau_at(FRAC_PI_2)?, self.tau_at(PI)?);
            let c0 = (t0 + t2) / 2.0;
            let (c1, c2) = ((t0 - t2) / 2.0, t1 - c0);
            let a = c1.hypot(c2);
            let tiny = 1e-9 * self.scale;
            if a <= 1e-3 * tiny {
                // No torque for any value (an axis along gravity): a neutral rest everywhere.
                if c0.abs() <= tiny {
                    for i in 0..8 {
                        let v = lo + (hi - lo) * (f64::from(i) + 0.5) / 8.0;
                        self.accept(v, RestKind::Free, Some(Label::Neutral), out)?;
                    }
                }
                return Ok(false);
            }
            let mut rests: Vec<(f64, RestKind, Label)> = Vec::with_capacity(4);
            if c0.abs() <= a {
                let phase = c2.atan2(c1);
                let half = (-c0 / a).acos();
                for root in [phase + half, phase - half] {
                    let lifted = lo + (root - lo).rem_euclid(2.0 * PI);
                    if lifted < hi {
                        let margin = -c1 * lifted.sin() + c2 * lifted.cos();
                        let label = if margin > tiny {
                            Label::Stable
                        } else if margin < -tiny {
                            Label::Unstable
                        } else {
                            Label::Neutral
                        };
                        rests.push((lifted, RestKind::Free, label));
                    }
                }
            }
            if self.failure.is_partial() {
                for (v, rest, label) in rests {
                    self.accept(v, rest, Some(label), out)?;
                }
                return Ok(false);
            }
            self.turned_rests([c0, c1, c2], rests, out)?;
            return Ok(true);
        }
        let mut prev = (lo, self.tau_at(lo)?);
        for i in 1..=SCAN {
            let v = lo + (hi - lo) * i as f64 / SCAN as f64;
            let t = self.tau_at(v)?;
            if prev.1 == 0.0 {
                self.accept(prev.0, RestKind::Free, None, out)?;
            } else if prev.1 * t < 0.0 {
                let (mut a, mut b, ta) = (prev.0, v, prev.1);
                for _ in 0..BISECTIONS {
                    let m = 0.5 * (a + b);
                    let tm = self.tau_at(m)?;
                    if (tm < 0.0) == (ta < 0.0) {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                self.accept(0.5 * (a + b), RestKind::Free, None, out)?;
            }
            prev = (v, t);
        }
        Ok(false)
    }

    /// The rests of a full failure of a joint without a spring from its torque sinusoid
    /// `c = [c0, c1, c2]` at the current actuated joints: the roots `free` (labelled by the
    /// sinusoid's derivative) and the stops gravity pushes the joint into (the torque there from
    /// the sinusoid too). The tips come from one forward kinematics with the joint at 0: the tip
    /// at `q_K = v` is the tip at 0 turned by `v` about the joint's axis (Rodrigues' formula).
    fn turned_rests(
        &mut self,
        [c0, c1, c2]: [f64; 3],
        mut rests: Vec<(f64, RestKind, Label)>,
        out: &mut Vec<Found>,
    ) -> Result<(), freeswing_model::ModelError> {
        for rest in [RestKind::LowerStop, RestKind::UpperStop] {
            if let Some(v) = self.failure.stop_value(rest) {
                let tau = c0 + c1 * v.cos() + c2 * v.sin();
                if self.failure.torque_holds(rest, tau) {
                    rests.push((v, rest, Label::Stable));
                }
            }
        }
        if rests.is_empty() {
            return Ok(());
        }
        let k = self.k();
        self.q[k] = 0.0;
        self.kin.update(&self.q)?;
        let joint = JointIndex::new(k);
        let (Some(&axis), Some(&origin)) = (self.kin.axis(joint), self.kin.joint_origin(joint))
        else {
            return Ok(());
        };
        let turn = Turn::new(self.kin.tip(), &origin, &axis);
        for (v, rest, label) in rests {
            let mut q = self.q.clone();
            q[k] = v;
            if !self.failure.place(&mut q, rest) {
                continue;
            }
            let tip = turn.by(q[k].sin_cos());
            out.push(Found { label, tip, q });
        }
        Ok(())
    }
}

impl Worker for RestWorker<'_, '_> {
    fn sample(
        &mut self,
        u: &[f64],
        out: &mut Vec<Found>,
    ) -> Result<(), freeswing_model::ModelError> {
        let k = self.k();
        let mut c = 0;
        for j in 0..self.q.len() {
            if j == k {
                continue;
            }
            let (lo, hi) = self.ranges[j];
            self.q[j] = lo + (hi - lo) * u[c];
            c += 1;
        }
        if !self.free_rests(out)? {
            for rest in [RestKind::LowerStop, RestKind::UpperStop] {
                if let Some(v) = self.failure.stop_value(rest) {
                    self.accept(v, rest, None, out)?;
                }
            }
        }
        Ok(())
    }

    fn solve(&mut self, target: &[f64; 3], from: &[f64]) -> Option<Found> {
        let k = self.k();
        let rest = self.failure.stop_at(from).unwrap_or(RestKind::Free);
        let chain = self.failure.chain();
        let task = chain.task_rows();
        let m = task.count();
        let n = chain.dof();
        let reach = chain.reach().unwrap_or(1.0).max(1e-9);
        let free: Vec<usize> = (0..n)
            .filter(|&j| rest == RestKind::Free || j != k)
            .collect();
        // A free rest of a free-swinging joint needs tau_K = 0; in a partial failure's band the
        // torque only has to stay within the bound, checked at the end; a joint that bears no
        // torque anywhere rests wherever it is (its torque row would be zero).
        let torque_row =
            rest == RestKind::Free && !self.failure.is_partial() && !self.failure.bears_no_torque();
        let rows = if torque_row { m + 1 } else { m };
        self.q.copy_from_slice(from);
        for _ in 0..SOLVE_ITERATIONS {
            self.ws.update(&self.q).ok()?;
            let kin = self.ws.gravity().kinematics();
            let tip = tip_of(kin);
            kin.jacobian_into(task, &mut self.jac);
            let mut f = DVector::zeros(rows);
            for r in 0..m {
                f[r] = tip[r] - target[r];
            }
            let tau = self.ws.tau();
            if torque_row {
                f[m] = tau / self.scale * reach;
            }
            let err = (0..m).map(|r| f[r].abs()).fold(0.0, f64::max);
            if err <= 1e-10 * reach && (!torque_row || tau.abs() <= 1e-9 * self.scale) {
                let mut found = Vec::with_capacity(1);
                self.accept(self.q[k], rest, None, &mut found).ok()?;
                return found
                    .pop()
                    .filter(|fd| (0..m).all(|r| (fd.tip[r] - target[r]).abs() <= 1e-9 * reach));
            }
            self.ws.tau_gradient_into(&mut self.grad);
            let a = DMatrix::from_fn(rows, free.len(), |r, c| {
                if r < m {
                    self.jac[(r, free[c])]
                } else {
                    self.grad[free[c]] / self.scale * reach
                }
            });
            let step = min_norm_step(&f, &a, MAX_MOVE)?;
            clamped_move(self.failure, self.ranges, &mut self.q, &free, &step);
        }
        None
    }
}

/// The healthy arm: every joint sampled within its limits, each configuration reaching its tip.
pub(crate) struct Healthy<'a, 'c> {
    pub(crate) failure: &'a Failure<'c>,
    pub(crate) ranges: Vec<(f64, f64)>,
}

impl Source for Healthy<'_, '_> {
    fn dims(&self) -> usize {
        self.ranges.len()
    }
    fn worker(&self) -> Box<dyn Worker + '_> {
        let chain = self.failure.chain();
        let n = chain.dof();
        Box::new(HealthyWorker {
            source: self,
            kin: Kinematics::new(chain),
            q: vec![0.0; n],
            jac: DMatrix::zeros(chain.task_rows().count(), n),
        })
    }
}

struct HealthyWorker<'s, 'a, 'c> {
    source: &'s Healthy<'a, 'c>,
    kin: Kinematics<'c>,
    q: Vec<f64>,
    jac: DMatrix<f64>,
}

impl Worker for HealthyWorker<'_, '_, '_> {
    fn sample(
        &mut self,
        u: &[f64],
        out: &mut Vec<Found>,
    ) -> Result<(), freeswing_model::ModelError> {
        for (j, (lo, hi)) in self.source.ranges.iter().enumerate() {
            self.q[j] = lo + (hi - lo) * u[j];
        }
        self.kin.update(&self.q)?;
        out.push(Found {
            label: Label::Stable,
            tip: tip_of(&self.kin),
            q: self.q.clone(),
        });
        Ok(())
    }

    fn solve(&mut self, target: &[f64; 3], from: &[f64]) -> Option<Found> {
        let chain = self.source.failure.chain();
        let task: JacobianRows = chain.task_rows();
        let m = task.count();
        let reach = chain.reach().unwrap_or(1.0).max(1e-9);
        self.q.copy_from_slice(from);
        let all: Vec<usize> = (0..self.q.len()).collect();
        for _ in 0..SOLVE_ITERATIONS {
            self.kin.update(&self.q).ok()?;
            let tip = tip_of(&self.kin);
            let f = DVector::from_fn(m, |r, _| tip[r] - target[r]);
            if f.amax() <= 1e-10 * reach {
                return Some(Found {
                    label: Label::Stable,
                    tip,
                    q: self.q.clone(),
                });
            }
            self.kin.jacobian_into(task, &mut self.jac);
            let step = min_norm_step(&f, &self.jac, MAX_MOVE)?;
            clamped_move(
                self.source.failure,
                &self.source.ranges,
                &mut self.q,
                &all,
                &step,
            );
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use freeswing_model::{LoadOptions, load};

    /// A targeted solve from a sampled rest reaches a point a little away from its tip, and the
    /// result is a rest (zero torque) with its tip there.
    #[test]
    fn targeted_solves_reach_nearby_points() {
        for (name, joint) in [
            ("paper-planar", 2),
            ("paper-spatial", 2),
            ("paper-spatial", 4),
        ] {
            let arm = load(name, &LoadOptions::default()).unwrap().chain;
            let failure = Failure::from_number(&arm, joint).unwrap();
            let source = Rests {
                failure: &failure,
                ranges: ranges(&failure).unwrap(),
            };
            let mut w = source.worker();
            let mut check = FailureWorkspace::new(&failure);
            let h = crate::halton::Halton::new(source.dims(), 3);
            let mut u = vec![0.0; source.dims()];
            let (mut tried, mut reached) = (0, 0);
            for i in 0..200 {
                h.point(i, &mut u);
                let mut out = Vec::new();
                w.sample(&u, &mut out).unwrap();
                for f in out {
                    let mut target = f.tip;
                    target[0] += 0.01;
                    target[1] -= 0.01;
                    tried += 1;
                    if let Some(g) = w.solve(&target, &f.q) {
                        reached += 1;
                        for r in 0..arm.task_rows().count() {
                            assert!((g.tip[r] - target[r]).abs() < 1e-8);
                        }
                        // A rest: zero torque by the full workspace (not the sampler's torques).
                        check.update(&g.q).unwrap();
                        assert!(check.tau().abs() < 1e-8 * torque_scale(&failure));
                    }
                }
            }
            eprintln!("{name} joint {joint}: {reached} of {tried}");
            assert!(
                reached * 10 >= tried * 8,
                "{name} {joint}: {reached} of {tried}"
            );
        }
    }

    /// Every sampled rest is one, checked by independent means: its tip is the forward
    /// kinematics' (the sampler turns one tip about the joint's axis), a free rest has zero
    /// torque by the full workspace with the stability its label says, a stop rest sits on its
    /// stop with gravity pushing into it; on arms with and without stops, springs and limits.
    #[test]
    fn sampled_rests_are_rests() {
        let panda = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/urdf/franka_panda/panda.urdf"
        );
        let cases: Vec<(&str, Option<&str>, usize)> = vec![
            ("paper-spatial", None, 2),
            ("paper-spatial", None, 4),
            ("paper-planar-limited", None, 2),
            ("paper-planar-spring", None, 1),
            (panda, Some("panda_hand_tcp"), 2),
            (panda, Some("panda_hand_tcp"), 4),
            (panda, Some("panda_hand_tcp"), 6),
        ];
        for (name, tip, joint) in cases {
            let opts = LoadOptions {
                tip: tip.map(str::to_string),
                ..LoadOptions::default()
            };
            let arm = load(name, &opts).unwrap().chain;
            let failure = Failure::from_number(&arm, joint).unwrap();
            let source = Rests {
                failure: &failure,
                ranges: ranges(&failure).unwrap(),
            };
            let mut w = source.worker();
            let mut kin = Kinematics::new(&arm);
            let mut check = FailureWorkspace::new(&failure);
            let h = crate::halton::Halton::new(source.dims(), 11);
            let mut u = vec![0.0; source.dims()];
            let scale = torque_scale(&failure);
            let reach = arm.reach().unwrap();
            let mut counts = [0usize; 4];
            let mut on_stops = 0;
            for i in 0..400 {
                h.point(i, &mut u);
                let mut out = Vec::new();
                w.sample(&u, &mut out).unwrap();
                for f in out {
                    kin.update(&f.q).unwrap();
                    let t = kin.tip();
                    for (a, b) in f.tip.iter().zip([t.x, t.y, t.z]) {
                        assert!(
                            (a - b).abs() < 1e-12 * reach,
                            "{name} {joint}: tip {a} vs {b}"
                        );
                    }
                    check.update(&f.q).unwrap();
                    counts[f.label as usize] += 1;
                    match failure.stop_at(&f.q) {
                        Some(rest) => {
                            on_stops += 1;
                            assert_eq!(f.label, Label::Stable);
                            assert!(failure.torque_holds(rest, check.tau()), "{name} {joint}");
                        }
                        None => {
                            assert!(check.tau().abs() < 1e-9 * scale, "{name} {joint}");
                            let expected = match check.stability().stability {
                                Stability::Stable => Label::Stable,
                                Stability::Neutral => Label::Neutral,
                                Stability::Unstable => Label::Unstable,
                            };
                            assert_eq!(f.label, expected, "{name} {joint} at {:?}", f.q);
                        }
                    }
                }
            }
            eprintln!("{name} joint {joint}: labels {counts:?}, {on_stops} on stops");
            assert!(counts[Label::Stable as usize] > 0, "{name} {joint}");
            if failure.stops().is_some() {
                assert!(on_stops > 0, "{name} {joint}: no stop rest");
            }
        }
    }
}
