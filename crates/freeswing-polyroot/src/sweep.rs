//! An independent brute-force solver for planar three-link arms, to check the polynomial method.
//!
//! `q1` is sampled densely over a full turn. For each sample, links 2-3 reach the point in closed
//! form (both elbows), computed from the chain's own kinematics rather than the paper's
//! quantities; the failed joint's torque comes from the general gravity model
//! (`freeswing-gravity`). Sign changes along each elbow branch are bracketed and refined by
//! bisection; stability is the general model's. Nothing of the polynomial method is used.

use freeswing_gravity::{GravityWorkspace, Stability};
use freeswing_model::{Chain, JointIndex, Kinematics, ModelError, Vec3};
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
fn ik(
    kin: &mut Kinematics,
    chain: &Chain,
    geo: &TwoLink,
    q1: f64,
    p: [f64; 2],
    elbow: f64,
) -> Option<[f64; 3]> {
    kin.update(chain, &[q1, 0.0, 0.0]).ok()?;
    let o2 = kin.joint_origin(JointIndex::new(1));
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
    let o3 = kin.joint_origin(JointIndex::new(2));
    let current = angle(&(o3 - o2));
    let q2 = geo.s2 * (link2_dir - current);
    let wrap = |a: f64| (a + PI).rem_euclid(2.0 * PI) - PI;
    Some([wrap(q1), wrap(q2), wrap(q3)])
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
        ws.update(chain, q).ok()?;
        ws.tau(k).ok()
    };
    let mut out: Vec<SweepSolution> = Vec::new();
    let n = samples.max(16);
    for elbow in [1.0, -1.0] {
        let q1_at = |i: usize| -PI + 2.0 * PI * i as f64 / n as f64;
        let mut prev: Option<(f64, f64)> = None;
        for i in 0..=n {
            let q1 = q1_at(i);
            let cur = ik(&mut kin, chain, &geo, q1, p, elbow)
                .and_then(|q| tau(&mut ws, &q))
                .map(|t| (q1, t));
            if let (Some((a, ta)), Some((b, tb))) = (prev, cur) {
                if (ta < 0.0) != (tb < 0.0) || tb == 0.0 {
                    // Bisect on q1 along this elbow branch.
                    let (mut lo, mut hi, mut tlo) = (a, b, ta);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        let Some(tm) =
                            ik(&mut kin, chain, &geo, mid, p, elbow).and_then(|q| tau(&mut ws, &q))
                        else {
                            break;
                        };
                        if (tm < 0.0) == (tlo < 0.0) && tm != 0.0 {
                            lo = mid;
                            tlo = tm;
                        } else {
                            hi = mid;
                        }
                    }
                    if let Some(q) = ik(&mut kin, chain, &geo, 0.5 * (lo + hi), p, elbow) {
                        let dup = out.iter().any(|s| {
                            (0..3).all(|j| {
                                ((s.q[j] - q[j] + PI).rem_euclid(2.0 * PI) - PI).abs() < 1e-6
                            })
                        });
                        if !dup {
                            ws.update(chain, &q)?;
                            let stability = ws.stability(k)?.stability;
                            out.push(SweepSolution { q, stability });
                        }
                    }
                }
            }
            prev = cur;
        }
    }
    Ok(out)
}
