//! Following one curve: the Newton corrector onto it, the unit tangent (the null vector of
//! the stacked gradients, eqs. 46 and 48), the Euler predictor with step control by the
//! corrector and the tip chord, and a curve made of a start's two directions.

use super::*;

/// Converged when every equation is within `CONVERGED` of its level set, measured as
/// `|f_i| / |grad f_i|` (a distance in joint space).
pub(super) const CONVERGED: f64 = 1e-12;

pub(super) struct Corrected {
    pub(super) x: DVector<f64>,
    pub(super) df: DMatrix<f64>,
    pub(super) iterations: usize,
}

/// Newton's method with minimum-norm steps for the underdetermined system `F(x) = 0`.
pub(super) fn correct(
    sys: &mut System<'_>,
    x0: &DVector<f64>,
    max_iter: usize,
    max_move: f64,
) -> Result<Option<Corrected>, TraceError> {
    let mut x = x0.clone();
    for it in 0..=max_iter {
        let (f, df) = sys.eval(&x)?;
        let worst = newton::distance(f, df);
        if worst <= CONVERGED {
            return Ok(Some(Corrected {
                x,
                df: df.clone(),
                iterations: it,
            }));
        }
        if it == max_iter || !worst.is_finite() {
            return Ok(None);
        }
        if !newton::min_norm_step_into(f, df, max_move, &mut x) {
            return Ok(None);
        }
    }
    Ok(None)
}

/// The unit tangent nearest the previous one `prev`: `prev` projected onto the null space of
/// `DF` (one solve with the Gram matrix, where the signed minors of [`null_vector`] take `d`
/// determinants), falling back to the minors when the projection is short (the tangent turned
/// by more than about 85 degrees, which the step control then rejects anyway).
pub(super) fn tangent_near(df: &DMatrix<f64>, prev: &DVector<f64>) -> Option<DVector<f64>> {
    let mut y = df * prev;
    let projected = newton::gram_solve(df, y.as_mut_slice()).then(|| prev - df.transpose() * y);
    match projected {
        Some(v) if v.norm() > 0.1 && v.norm().is_finite() => {
            let n = v.norm();
            Some(v / n)
        }
        _ => unit_tangent(df).map(|t| if t.dot(prev) < 0.0 { -t } else { t }),
    }
}

pub(super) fn unit_tangent(df: &DMatrix<f64>) -> Option<DVector<f64>> {
    let t = null_vector(df);
    let n = t.norm();
    (n > 0.0 && n.is_finite()).then(|| t / n)
}

pub(super) fn point(sys: &mut System<'_>, x: &DVector<f64>) -> Result<TracePoint, TraceError> {
    sys.set(x)?;
    let tip = *sys.ws.gravity().kinematics().tip();
    let stability = sys.ws.stability().stability;
    let stable = match sys.family.kind {
        CurveKind::Stop | CurveKind::StopLimit | CurveKind::Stability | CurveKind::Neutral => true,
        CurveKind::Release => stability == Stability::Unstable,
        _ => stability == Stability::Stable,
    };
    let mut q = reported(sys.ws.failure(), sys.ws.q());
    for h in sys.family.held() {
        q[h.joint] = h.value;
    }
    Ok(TracePoint {
        q,
        tip: [tip.x, tip.y, tip.z],
        stable,
    })
}

/// Joint values as reported: within the limits in force where they are (to rounding), wrapped
/// where periodic otherwise.
pub(super) fn reported(failure: &Failure<'_>, q: &[f64]) -> Vec<f64> {
    q.iter()
        .zip(failure.chain().joints())
        .enumerate()
        .map(|(i, (v, j))| {
            let periodic = j.is_periodic();
            failure
                .limits(JointIndex::new(i))
                .and_then(|l| l.representative(*v, periodic, false))
                .unwrap_or(if periodic {
                    freeswing_model::wrap_angle(*v)
                } else {
                    *v
                })
        })
        .collect()
}

/// The tip at the joint values of `x`.
pub(super) fn tip_at(
    sys: &mut System<'_>,
    x: &DVector<f64>,
) -> Result<freeswing_model::Vec3, TraceError> {
    sys.set(x)?;
    Ok(*sys.ws.gravity().kinematics().tip())
}

/// Follows the curve from `x0` along `t0`; returns the points after `x0` and how it ended.
pub(super) fn follow(
    sys: &mut System<'_>,
    x0: &DVector<f64>,
    t0: &DVector<f64>,
    opts: &TraceOptions,
    reach: f64,
) -> Result<(Vec<DVector<f64>>, Exit), TraceError> {
    let n = sys.dof();
    let chain = sys.chain();
    let start_q: Vec<f64> = x0.rows(0, n).iter().copied().collect();
    let reach_scale = reach;
    let mut x = x0.clone();
    let mut t = t0.clone();
    let mut h = opts.max_step / 4.0;
    let h_min = 1e-9;
    let mut out = Vec::new();
    let mut tip = tip_at(sys, x0)?;
    let mut travelled = 0.0;
    let mut jumped = false;
    let mut slow = 0;
    for _ in 0..opts.max_steps {
        let mut pred = &x + &t * h;
        // Near a branch point (where a fold meets the healthy arm's own singularity, for
        // example) the corrector slows down and the tangent swings: there a longer step over the
        // point is tried once, with a looser check, before the curve counts as lost. For the
        // extended system the null vector is taken afresh at the predicted configuration (at the
        // branch point it turns within a plane, so extrapolating it is no guide).
        let (max_iter, max_turn) = if jumped { (12, 0.5) } else { (4, 0.9) };
        if jumped && sys.extended() {
            let qp: Vec<f64> = pred.rows(0, n).iter().copied().collect();
            let mut l = sys.initial_lambda(&qp)?;
            let prev = x.rows(n, l.len()).into_owned();
            if l.dot(&prev) < 0.0 {
                l = -l;
            }
            for i in 0..l.len() {
                pred[n + i] = l[i];
            }
        }
        let c = correct(sys, &pred, max_iter + 2, h.max(opts.max_step / 4.0))?;
        let accepted = match c {
            Some(c) if c.iterations <= max_iter => {
                let tip_new = tip_at(sys, &c.x)?;
                let chord = (tip_new - tip).norm();
                match tangent_near(&c.df, &t) {
                    Some(mut tn)
                        if chord <= opts.max_tip_step * reach * if jumped { 4.0 } else { 1.0 } =>
                    {
                        if tn.dot(&t) < 0.0 {
                            tn = -tn;
                        }
                        // Too sharp a turn: the step skipped part of the curve.
                        if tn.dot(&t) < max_turn {
                            None
                        } else {
                            Some((c.x, tn, tip_new, c.iterations, chord))
                        }
                    }
                    _ => None,
                }
            }
            _ => None,
        };
        let Some((xn, tn, tip_new, iterations, _chord)) = accepted else {
            if jumped {
                return Ok((out, Exit::plain(CurveStatus::Lost)));
            }
            h /= 2.0;
            if h < h_min {
                jumped = true;
                h = opts.max_step / 2.0;
            }
            continue;
        };
        jumped = false;
        let qn: Vec<f64> = xn.rows(0, n).iter().copied().collect();
        sys.set(&xn)?;
        if let Some(exit) = outside(sys) {
            // End on the limit itself, not a step before it.
            if let Some(last) = refine_end(sys, &x, &t, h, opts, reach_scale)? {
                out.push(last);
            }
            return Ok((out, exit));
        }
        travelled += h;
        // Closed: back within one step of the start after having gone somewhere.
        let back = chain.configuration_distance(&qn, &start_q);
        x = xn;
        t = tn;
        tip = tip_new;
        out.push(x.clone());
        if travelled > 4.0 * opts.max_step && back < 1.5 * h.max(opts.max_step / 4.0) {
            return Ok((out, Exit::plain(CurveStatus::Closed)));
        }
        if iterations <= 2 {
            h = (h * 1.5).min(opts.max_step);
        }
        // Stalled: a long run of tiny steps means the curve runs into a set where its
        // equations are degenerate (where J itself loses rank along a whole set, say, as when
        // two roll axes line up); it counts as lost there rather than spending the budget.
        if h < STALL_STEP * opts.max_step {
            slow += 1;
            if slow > STALL_STEPS {
                return Ok((out, Exit::plain(CurveStatus::Lost)));
            }
        } else {
            slow = 0;
        }
    }
    Ok((out, Exit::plain(CurveStatus::BudgetSpent)))
}

/// Corrects the start `x0` onto a curve of the system's family and traces that curve unless one
/// already traced (in `known`) passes there (then that one counts the start). `None` when the
/// start does not converge; `Some(None)` when it converged onto a known curve or outside the
/// family's domain.
pub(super) fn follow_start(
    sys: &mut System<'_>,
    x0: &DVector<f64>,
    seed: Seed,
    known: &mut [Curve],
    opts: &TraceOptions,
) -> Result<Option<Option<Curve>>, TraceError> {
    let failure = *sys.ws.failure();
    let chain = failure.chain();
    let reach = chain.reach().unwrap_or(1.0).max(1e-9);
    let Some(c) = correct(sys, x0, 60, 0.3)? else {
        return Ok(None);
    };
    sys.set(&c.x)?;
    if outside(sys).is_some() {
        return Ok(Some(None));
    }
    let q0 = reported(&failure, sys.ws.q());
    // Already on a traced curve of this family?
    if let Some(cv) = known.iter_mut().find(|cv| {
        cv.points
            .iter()
            .any(|p| chain.within_distance(&p.q, &q0, 2.0 * opts.max_step))
    }) {
        cv.starts += 1;
        cv.found_by.add(seed);
        return Ok(Some(None));
    }
    let Some(t0) = unit_tangent(&c.df) else {
        return Ok(Some(None));
    };
    let (fwd, exit) = follow(sys, &c.x, &t0, opts, reach)?;
    let (mut xs, exits) = if exit.status == CurveStatus::Closed {
        let mut xs = vec![c.x.clone()];
        xs.extend(fwd);
        (xs, [exit, exit])
    } else {
        let (back, exit_back) = follow(sys, &c.x, &(-&t0), opts, reach)?;
        let mut xs: Vec<DVector<f64>> = back.into_iter().rev().collect();
        xs.push(c.x.clone());
        xs.extend(fwd);
        (xs, [exit_back, exit])
    };
    let ends = exits.map(|e| e.status);
    let points = xs
        .drain(..)
        .map(|x| point(sys, &x))
        .collect::<Result<Vec<_>, _>>()?;
    let family = &sys.family;
    let at_limit = |h: &Held| AtLimit {
        joint: JointIndex::new(h.joint),
        value: h.value,
    };
    Ok(Some(Some(Curve {
        kind: family.kind,
        rest: family.rest,
        level: family.level,
        torque: family.level.map(|l| failure.torque_at(l)),
        at_limits: family.limits.iter().map(at_limit).collect(),
        end_limits: exits.map(|e| e.limit.as_ref().map(at_limit)),
        // The worse of the two ends describes the curve.
        status: ends[0].max(ends[1]),
        ends,
        starts: 1,
        found_by: FoundBy::one(seed),
        points,
    })))
}
