//! Where a curve ends: outside a joint's limits (passed, with the limit it met), and the end
//! refined onto the limit itself.

use super::*;

/// How a curve left its family's domain: the status, and for [`CurveStatus::JointLimit`] the
/// joint and the limit it reached.
#[derive(Clone, Copy, Debug)]
pub(super) struct Exit {
    pub(super) status: CurveStatus,
    pub(super) limit: Option<Held>,
}

impl Exit {
    pub(super) fn plain(status: CurveStatus) -> Exit {
        Exit {
            status,
            limit: None,
        }
    }
}

/// The limit of `l` that `q` went past: the nearer one (over whole turns for a periodic joint).
pub(super) fn passed_limit(l: &freeswing_model::Limits, q: f64, periodic: bool) -> f64 {
    let gap = |v: f64| {
        if periodic {
            freeswing_model::wrap_angle(q - v).abs()
        } else {
            (q - v).abs()
        }
    };
    if gap(l.lower) <= gap(l.upper) {
        l.lower
    } else {
        l.upper
    }
}

/// Where the configuration at the current workspace leaves the domain of its family, and how:
/// an actuated joint not held outside its limits, the failed joint of a free rest on or past a
/// stop, a stop rest that gravity pulls off its stop. `None` inside.
pub(super) fn outside(sys: &System<'_>) -> Option<Exit> {
    let failure = sys.ws.failure();
    let q = sys.ws.q();
    let k = failure.joint().get();
    let family = &sys.family;
    for (i, joint) in failure.chain().joints().iter().enumerate() {
        if i == k || family.held().any(|h| h.joint == i) {
            continue;
        }
        if let Some(l) = failure.limits(JointIndex::new(i))
            && l.representative(q[i], joint.is_periodic(), false).is_none()
        {
            return Some(Exit {
                status: CurveStatus::JointLimit,
                limit: Some(Held {
                    joint: i,
                    value: passed_limit(l, q[i], joint.is_periodic()),
                }),
            });
        }
    }
    let periodic = failure.chain().joints()[k].is_periodic();
    match family.rest {
        RestKind::Free => {
            if let Some(l) = failure.stops()
                && l.representative(q[k], periodic, true).is_none()
            {
                return Some(Exit::plain(CurveStatus::Stop));
            }
        }
        rest => {
            if family.level.is_none() && !failure.torque_holds(rest, sys.ws.tau()) {
                return Some(Exit::plain(CurveStatus::Release));
            }
        }
    }
    None
}

/// The last point inside the family's domain between `x` (inside) and the step `h` along `t`
/// that left it, by bisection on the step length; `None` when none is found.
pub(super) fn refine_end(
    sys: &mut System<'_>,
    x: &DVector<f64>,
    t: &DVector<f64>,
    h: f64,
    opts: &TraceOptions,
    reach: f64,
) -> Result<Option<DVector<f64>>, TraceError> {
    let (mut lo, mut hi) = (0.0, h);
    let mut best = None;
    sys.set(x)?;
    let tip0 = *sys.ws.gravity().kinematics().tip();
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        let pred = x + t * mid;
        let Some(c) = correct(sys, &pred, 8, h.max(opts.max_step / 4.0))? else {
            hi = mid;
            continue;
        };
        sys.set(&c.x)?;
        let tip = *sys.ws.gravity().kinematics().tip();
        if (tip - tip0).norm() > 2.0 * opts.max_tip_step * reach {
            hi = mid;
            continue;
        }
        if outside(sys).is_none() {
            lo = mid;
            best = Some(c.x);
        } else {
            hi = mid;
        }
        if hi - lo < 1e-12 {
            break;
        }
    }
    Ok(best)
}
