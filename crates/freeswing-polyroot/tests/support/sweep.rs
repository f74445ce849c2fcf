//! An independent brute-force solver for planar three-link arms, to check the polynomial method.
//!
//! `q1` is sampled densely over a full turn. For each sample, links 2-3 reach the point in closed
//! form (both elbows), computed from the chain's own kinematics rather than the paper's
//! quantities; the failed joint's torque comes from the general gravity model
//! (`freeswing-gravity`). Sign changes along each elbow branch are bracketed and refined by
//! bisection; stability is the general model's. Nothing of the polynomial method is used.
#![allow(unreachable_pub, missing_docs)]

use freeswing_gravity::{GravityWorkspace, Stability};
use freeswing_model::{Chain, JointIndex, Kinematics, ModelError, Vec3, wrap_angle};
use std::f64::consts::PI;

/// A configuration found by the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSolution {
    /// Joint values.
    pub q: [f64; 3],
    /// The general model's stability.
    pub stability: Stability,
}

/// Link geometry of links 2-3 relative to joint 2, read from the chain at `q = 0`.
struct TwoLink {
    l2: f64,
    l3: f64,
    /// Angle of link 2 (joint 2 to joint 3) at q2 = 0, relative to the chain's frame after q1.
    a2: f64,
    /// Angle of link 3 relative to link 2 at q3 = 0.
    gamma: f64,
    s2: f64,
    s3: f64,
}

fn angle(v: &Vec3) -> f64 {
    v.y.atan2(v.x)
}

/// Joint values of links 2-3 placing the tip at `p` for joint value `q1`, one elbow (`elbow` =
/// +1 or -1), or `None` when out of reach.
fn ik(kin: &mut Kinematics, geo: &TwoLink, q1: f64, p: [f64; 2], elbow: f64) -> Option<[f64; 3]> {
    kin.update(&[q1, 0.0, 0.0]).ok()?;
    let o2 = *kin.joint_origin(JointIndex::new(1))?;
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
    // At q2 = 0 (after q1) link 2 points along a2 + q1 * s1; the rotation q2 turns it by s2 q2.
    let o3 = *kin.joint_origin(JointIndex::new(2))?;
    let current = angle(&(o3 - o2));
    let q2 = geo.s2 * (link2_dir - current);
    Some([wrap_angle(q1), wrap_angle(q2), wrap_angle(q3)])
}

/// All zero-torque configurations of a planar three-link arm at `p`, by sampling `q1` at
/// `samples` points. Refuses arms that are not three-joint planar ones.
pub fn sweep(
    chain: &Chain,
    k: JointIndex,
    p: [f64; 2],
    samples: usize,
) -> Result<Vec<SweepSolution>, ModelError> {
    if chain.dof() != 3 || !chain.is_planar() {
        return Err(ModelError::JointCount {
            expected: 3,
            got: chain.dof(),
        });
    }
    let mut kin = Kinematics::new(chain);
    let o = kin.joint_origins().to_vec();
    let tip = *kin.tip();
    let axes = kin.axes().to_vec();
    let (u2, u3) = (o[2] - o[1], tip - o[2]);
    let geo = TwoLink {
        l2: u2.norm(),
        l3: u3.norm(),
        a2: angle(&u2),
        gamma: angle(&u3) - angle(&u2),
        s2: axes[1].z.signum(),
        s3: axes[2].z.signum(),
    };
    let _ = geo.a2;
    let mut ws = GravityWorkspace::new(chain);
    let tau = |ws: &mut GravityWorkspace, q: &[f64; 3]| -> Option<f64> {
        ws.update(q).ok()?;
        ws.tau(k).ok()
    };
    let mut out: Vec<SweepSolution> = Vec::new();
    let n = samples.max(16);
    let q1_at = |i: usize| -PI + 2.0 * PI * i as f64 / n as f64;
    // Torque along one elbow branch at q1, where the point is reachable.
    let value = |kin: &mut Kinematics, ws: &mut GravityWorkspace, q1: f64, elbow: f64| {
        ik(kin, &geo, q1, p, elbow).and_then(|q| tau(ws, &q))
    };
    let reachable = |kin: &mut Kinematics, q1: f64| ik(kin, &geo, q1, p, 1.0).is_some();
    let push = |kin: &mut Kinematics,
                ws: &mut GravityWorkspace,
                q1: f64,
                elbow: f64,
                out: &mut Vec<SweepSolution>|
     -> Result<(), ModelError> {
        if let Some(q) = ik(kin, &geo, q1, p, elbow) {
            let dup = out
                .iter()
                .any(|s| (0..3).all(|j| wrap_angle(s.q[j] - q[j]).abs() < 1e-6));
            if !dup {
                ws.update(&q)?;
                let stability = ws.stability(k)?.stability;
                out.push(SweepSolution { q, stability });
            }
        }
        Ok(())
    };
    // Bisection for a sign change of the branch `elbow` between q1 = a and q1 = b.
    let bisect = |kin: &mut Kinematics,
                  ws: &mut GravityWorkspace,
                  mut a: f64,
                  mut b: f64,
                  ta: f64,
                  elbow: f64|
     -> f64 {
        for _ in 0..60 {
            let mid = 0.5 * (a + b);
            let Some(tm) = value(kin, ws, mid, elbow) else {
                break;
            };
            if (tm < 0.0) == (ta < 0.0) && tm != 0.0 {
                a = mid;
            } else {
                b = mid;
            }
        }
        0.5 * (a + b)
    };
    let mut prev: Option<(f64, [Option<f64>; 2])> = None;
    for i in 0..=n {
        let q1 = q1_at(i);
        let cur = [
            value(&mut kin, &mut ws, q1, 1.0),
            value(&mut kin, &mut ws, q1, -1.0),
        ];
        if let Some((a, pv)) = prev {
            let (da, db) = (pv[0].is_some(), cur[0].is_some());
            if da && db {
                for (bi, elbow) in [1.0, -1.0].into_iter().enumerate() {
                    if let (Some(ta), Some(tb)) = (pv[bi], cur[bi])
                        && ((ta < 0.0) != (tb < 0.0) || tb == 0.0)
                    {
                        let x = bisect(&mut kin, &mut ws, a, q1, ta, elbow);
                        push(&mut kin, &mut ws, x, elbow, &mut out)?;
                    }
                }
            } else if da != db {
                // The branches meet at the end of a reachable interval: find it, and look for a
                // zero between the last sample and the junction on either branch.
                let (mut inside, mut outside) = if da { (a, q1) } else { (q1, a) };
                for _ in 0..60 {
                    let mid = 0.5 * (inside + outside);
                    if reachable(&mut kin, mid) {
                        inside = mid;
                    } else {
                        outside = mid;
                    }
                }
                let junction = inside;
                let sample = if da { a } else { q1 };
                let sample_vals = if da { pv } else { cur };
                if let Some(tj) = value(&mut kin, &mut ws, junction, 1.0) {
                    for (bi, elbow) in [1.0, -1.0].into_iter().enumerate() {
                        if let Some(ts) = sample_vals[bi]
                            && ((ts < 0.0) != (tj < 0.0) || tj == 0.0)
                        {
                            let x = bisect(&mut kin, &mut ws, sample, junction, ts, elbow);
                            push(&mut kin, &mut ws, x, elbow, &mut out)?;
                        }
                    }
                }
            }
        }
        prev = Some((q1, cur));
    }
    Ok(out)
}
