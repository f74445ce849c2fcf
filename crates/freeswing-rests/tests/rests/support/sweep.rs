//! An independent brute-force solver for planar three-link arms, to check the polynomial method.
//!
//! `q1` is sampled densely over a full turn. For each sample, links 2-3 reach the point in closed
//! form (both elbows), computed from the chain's own kinematics rather than the paper's
//! quantities; the failed joint's torque comes from the general gravity model
//! (`freeswing-gravity`). Sign changes along each elbow branch are bracketed and refined by
//! bisection; stability is the general model's. Nothing of the polynomial method is used.
//!
//! With limits ([`sweep_with_limits`]), the free rests are those with every joint within its
//! limits (windings tried one by one) and the failed joint strictly inside; the rests on a stop
//! are the configurations of the same branches where the failed joint's value crosses the stop
//! (for joint 1, the branches at `q1` = the stop directly), kept when the general model's torque
//! pushes the joint into the stop.
#![allow(unreachable_pub, missing_docs)]

use freeswing_gravity::{GravityWorkspace, Stability};
use freeswing_model::{Chain, JointIndex, Kinematics, Limits, ModelError, Vec3, wrap_angle};
use std::f64::consts::PI;

/// A configuration found by the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSolution {
    /// Joint values.
    pub q: [f64; 3],
    /// The general model's stability.
    pub stability: Stability,
}

/// How a configuration found by [`sweep_with_limits`] rests.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SweepRest {
    Free,
    Lower,
    Upper,
}

/// A rest configuration found by [`sweep_with_limits`].
#[derive(Clone, Debug, PartialEq)]
pub struct LimitedSweepSolution {
    pub q: [f64; 3],
    pub rest: SweepRest,
    /// Free rests: the general model's stability; stop rests: stable.
    pub stable: bool,
    /// The failed joint's torque (the general model's).
    pub tau: f64,
}

/// Link geometry of links 2-3 relative to joint 2, read from the chain at `q = 0`.
struct TwoLink {
    l2: f64,
    l3: f64,
    /// Angle of link 3 relative to link 2 at q3 = 0.
    gamma: f64,
    s2: f64,
    s3: f64,
}

fn angle(v: &Vec3) -> f64 {
    v.y.atan2(v.x)
}

/// The arm, the point and the closed-form reach of links 2-3.
struct Branches<'c> {
    kin: Kinematics<'c>,
    geo: TwoLink,
    p: [f64; 2],
    samples: usize,
}

impl<'c> Branches<'c> {
    fn new(chain: &'c Chain, p: [f64; 2], samples: usize) -> Result<Self, ModelError> {
        if chain.dof() != 3 || !chain.is_planar() {
            return Err(ModelError::JointCount {
                expected: 3,
                got: chain.dof(),
            });
        }
        let kin = Kinematics::new(chain);
        let o = kin.joint_origins().to_vec();
        let tip = *kin.tip();
        let axes = kin.axes().to_vec();
        let (u2, u3) = (o[2] - o[1], tip - o[2]);
        let geo = TwoLink {
            l2: u2.norm(),
            l3: u3.norm(),
            gamma: angle(&u3) - angle(&u2),
            s2: axes[1].z.signum(),
            s3: axes[2].z.signum(),
        };
        Ok(Branches {
            kin,
            geo,
            p,
            samples: samples.max(16),
        })
    }

    /// Joint values of links 2-3 placing the tip at `p` for joint value `q1`, one elbow
    /// (`elbow` = +1 or -1), or `None` when out of reach.
    fn ik(&mut self, q1: f64, elbow: f64) -> Option<[f64; 3]> {
        let (geo, p) = (&self.geo, self.p);
        self.kin.update(&[q1, 0.0, 0.0]).ok()?;
        let o2 = *self.kin.joint_origin(JointIndex::new(1))?;
        let r = Vec3::new(p[0] - o2.x, p[1] - o2.y, 0.0);
        let rho2 = r.norm_squared();
        let c = (rho2 - geo.l2 * geo.l2 - geo.l3 * geo.l3) / (2.0 * geo.l2 * geo.l3);
        if !(-1.0..=1.0).contains(&c) {
            return None;
        }
        // Relative angle between link 2 and link 3 directions.
        let rel = elbow * c.acos();
        let q3 = geo.s3 * (rel - geo.gamma);
        // Direction of link 2 so that the tip lands on r.
        let link2_dir = angle(&r) - (geo.l3 * rel.sin()).atan2(geo.l2 + geo.l3 * rel.cos());
        // At q2 = 0 (after q1) link 2 points along the current o3 - o2; q2 turns it by s2 q2.
        let o3 = *self.kin.joint_origin(JointIndex::new(2))?;
        let current = angle(&(o3 - o2));
        let q2 = geo.s2 * (link2_dir - current);
        Some([wrap_angle(q1), wrap_angle(q2), wrap_angle(q3)])
    }

    fn reachable(&mut self, q1: f64) -> bool {
        self.ik(q1, 1.0).is_some()
    }

    /// The configurations on either elbow branch where `f` changes sign, refined by bisection in
    /// `q1` and kept when `|f| <= accept` there (a sign change across a jump of `f` is not a
    /// root).
    fn roots(
        &mut self,
        f: &mut impl FnMut(&[f64; 3]) -> Option<f64>,
        accept: f64,
    ) -> Vec<[f64; 3]> {
        let n = self.samples;
        let mut out: Vec<[f64; 3]> = Vec::new();
        let q1_at = |i: usize| -PI + 2.0 * PI * i as f64 / n as f64;
        let mut prev: Option<(f64, [Option<f64>; 2])> = None;
        for i in 0..=n {
            let q1 = q1_at(i);
            let cur = [self.value(f, q1, 1.0), self.value(f, q1, -1.0)];
            if let Some((a, pv)) = prev {
                let (da, db) = (pv[0].is_some(), cur[0].is_some());
                if da && db {
                    for (bi, elbow) in [1.0, -1.0].into_iter().enumerate() {
                        if let (Some(ta), Some(tb)) = (pv[bi], cur[bi])
                            && ((ta < 0.0) != (tb < 0.0) || tb == 0.0)
                        {
                            let x = self.bisect(f, a, q1, ta, elbow);
                            self.push(f, x, elbow, accept, &mut out);
                        }
                    }
                } else if da != db {
                    // The branches meet at the end of a reachable interval: find it, and look
                    // for a zero between the last sample and the junction on either branch.
                    let (mut inside, mut outside) = if da { (a, q1) } else { (q1, a) };
                    for _ in 0..60 {
                        let mid = 0.5 * (inside + outside);
                        if self.reachable(mid) {
                            inside = mid;
                        } else {
                            outside = mid;
                        }
                    }
                    let junction = inside;
                    let sample = if da { a } else { q1 };
                    let sample_vals = if da { pv } else { cur };
                    if let Some(tj) = self.value(f, junction, 1.0) {
                        for (bi, elbow) in [1.0, -1.0].into_iter().enumerate() {
                            if let Some(ts) = sample_vals[bi]
                                && ((ts < 0.0) != (tj < 0.0) || tj == 0.0)
                            {
                                let x = self.bisect(f, sample, junction, ts, elbow);
                                self.push(f, x, elbow, accept, &mut out);
                            }
                        }
                    }
                }
            }
            prev = Some((q1, cur));
        }
        out
    }

    fn value(
        &mut self,
        f: &mut impl FnMut(&[f64; 3]) -> Option<f64>,
        q1: f64,
        elbow: f64,
    ) -> Option<f64> {
        self.ik(q1, elbow).and_then(|q| f(&q))
    }

    fn push(
        &mut self,
        f: &mut impl FnMut(&[f64; 3]) -> Option<f64>,
        q1: f64,
        elbow: f64,
        accept: f64,
        out: &mut Vec<[f64; 3]>,
    ) {
        let Some(q) = self.ik(q1, elbow) else {
            return;
        };
        if f(&q).is_none_or(|v| v.abs() > accept) {
            return;
        }
        if !out
            .iter()
            .any(|s| (0..3).all(|j| wrap_angle(s[j] - q[j]).abs() < 1e-6))
        {
            out.push(q);
        }
    }

    /// Bisection for a sign change of the branch `elbow` between q1 = a and q1 = b.
    fn bisect(
        &mut self,
        f: &mut impl FnMut(&[f64; 3]) -> Option<f64>,
        mut a: f64,
        mut b: f64,
        ta: f64,
        elbow: f64,
    ) -> f64 {
        for _ in 0..60 {
            let mid = 0.5 * (a + b);
            let Some(tm) = self.value(f, mid, elbow) else {
                break;
            };
            if (tm < 0.0) == (ta < 0.0) && tm != 0.0 {
                a = mid;
            } else {
                b = mid;
            }
        }
        0.5 * (a + b)
    }
}

/// All zero-torque configurations of a planar three-link arm at `p` (no limits, the paper's
/// model), by sampling `q1` at `samples` points. Refuses arms that are not three-joint planar
/// ones.
pub fn sweep(
    chain: &Chain,
    k: JointIndex,
    p: [f64; 2],
    samples: usize,
) -> Result<Vec<SweepSolution>, ModelError> {
    let mut branches = Branches::new(chain, p, samples)?;
    let mut ws = GravityWorkspace::new(chain);
    let mut tau = |q: &[f64; 3]| -> Option<f64> {
        ws.update(q).ok()?;
        ws.tau(k).ok()
    };
    let roots = branches.roots(&mut tau, f64::INFINITY);
    let mut ws = GravityWorkspace::new(chain);
    roots
        .into_iter()
        .map(|q| {
            ws.update(&q)?;
            let stability = ws.stability(k)?.stability;
            Ok(SweepSolution { q, stability })
        })
        .collect()
}

/// Whether the angle `v` lies within `l` for some winding `v + 2 pi n` (`strict`: strictly
/// inside), tried winding by winding.
fn within(l: &Limits, v: f64, strict: bool) -> bool {
    (-4..=4).map(|n| v + 2.0 * PI * n as f64).any(|w| {
        if strict {
            l.lower < w && w < l.upper
        } else {
            l.lower - 1e-12 <= w && w <= l.upper + 1e-12
        }
    })
}

/// Every rest of joint `k` at `p` with the chain's limits respected and the failed joint resting
/// on its stops where gravity pushes it into them (the module documentation).
pub fn sweep_with_limits(
    chain: &Chain,
    k: JointIndex,
    p: [f64; 2],
    samples: usize,
) -> Result<Vec<LimitedSweepSolution>, ModelError> {
    // Limits spanning a full turn or more limit nothing (every angle lies within them) and give
    // no stops (docs/limits.md).
    let limits: Vec<Option<Limits>> = chain
        .joints()
        .iter()
        .map(|j| j.limits().copied().filter(|l| l.upper - l.lower < 2.0 * PI))
        .collect();
    let kk = k.get();
    let others_within = |q: &[f64; 3]| {
        (0..3)
            .filter(|&i| i != kk)
            .all(|i| limits[i].is_none_or(|l| within(&l, q[i], false)))
    };
    let mut out = Vec::new();
    let mut ws = GravityWorkspace::new(chain);
    for s in sweep(chain, k, p, samples)? {
        if others_within(&s.q) && limits[kk].is_none_or(|l| within(&l, s.q[kk], true)) {
            out.push(LimitedSweepSolution {
                q: s.q,
                rest: SweepRest::Free,
                stable: s.stability == Stability::Stable,
                tau: 0.0,
            });
        }
    }
    let Some(stops) = limits[kk] else {
        return Ok(out);
    };
    for (rest, stop) in [
        (SweepRest::Lower, stops.lower),
        (SweepRest::Upper, stops.upper),
    ] {
        let mut branches = Branches::new(chain, p, samples)?;
        let on_stop: Vec<[f64; 3]> = if kk == 0 {
            [1.0, -1.0]
                .into_iter()
                .filter_map(|elbow| branches.ik(stop, elbow))
                .fold(Vec::new(), |mut v, q| {
                    if !v
                        .iter()
                        .any(|s: &[f64; 3]| (0..3).all(|j| wrap_angle(s[j] - q[j]).abs() < 1e-9))
                    {
                        v.push(q);
                    }
                    v
                })
        } else {
            let mut offset = |q: &[f64; 3]| Some(wrap_angle(q[kk] - stop));
            branches.roots(&mut offset, 1e-6)
        };
        for mut q in on_stop {
            q[kk] = stop;
            ws.update(&q)?;
            let tau = ws.tau(k)?;
            let pushed = match rest {
                SweepRest::Lower => tau > 0.0,
                _ => tau < 0.0,
            };
            if pushed && others_within(&q) {
                out.push(LimitedSweepSolution {
                    q,
                    rest,
                    stable: true,
                    tau,
                });
            }
        }
    }
    Ok(out)
}
