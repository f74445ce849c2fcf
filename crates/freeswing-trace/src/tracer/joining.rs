//! Joining curves at limits: when a curve meets a joint's limit (or the failed joint a stop),
//! the families it continues on (that joint held, or released) get seeds there, and rounds of
//! jobs trace them until no round adds a curve.

use super::*;

/// A step below this fraction of the largest step is slow ...
pub(super) const STALL_STEP: f64 = 2e-2;
/// ... and a curve that makes more slow steps in a row than this has stalled.
pub(super) const STALL_STEPS: usize = 400;
/// Families with a joint held at a limit get this share of the random starts.
pub(super) const LIMIT_START_SHARE: usize = 4;
/// Rounds of joining curve ends at joint limits (and of corners and releases) after the first:
/// five reach every corner of the sweep in docs/boundaries.md that eight reach.
pub(super) const MAX_JOIN_ROUNDS: usize = 5;
/// The most families a trace follows (the joining rounds stop there).
pub(super) const MAX_FAMILIES: usize = 512;

/// One family's work in a round: random starts, seeds (configurations near its curves), and
/// the curves it already has (a seed on one of them only counts for it).
pub(super) struct Job {
    pub(super) family: Family,
    pub(super) random: usize,
    pub(super) seeds: Vec<(Vec<f64>, Seed)>,
    pub(super) known: Vec<Curve>,
}

/// Two families with the same kind, rest, level and held limits.
pub(super) fn same_family(a: &Family, b: &Family) -> bool {
    a.kind == b.kind && a.rest == b.rest && a.level == b.level && a.limits == b.limits
}

/// Runs a job: returns the family, all its curves, where the new ones start, and how many
/// starts converged.
pub(super) fn run_job(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    job: Job,
    opts: &TraceOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<(Family, Vec<Curve>, usize, usize), TraceError> {
    let Job {
        family,
        random,
        seeds,
        known,
    } = job;
    // Each family draws the same starts, so that its curves do not depend on the others.
    let mut rng = SplitMix64::new(opts.seed);
    let mut sys = System::new(failure, family, plane);
    let mut starts = Vec::with_capacity(random + seeds.len());
    for _ in 0..random {
        starts.push((random_start(&mut sys, &mut rng)?, Seed::Random));
    }
    for (q, seed) in &seeds {
        starts.push((start_at(&mut sys, q)?, *seed));
    }
    let mut curves = known;
    let new_from = curves.len();
    let mut converged = 0;
    for (x0, seed) in starts {
        tick();
        if let Some(curve) = follow_start(&mut sys, &x0, seed, &mut curves, opts)? {
            converged += 1;
            curves.extend(curve);
        }
    }
    Ok((sys.family, curves, new_from, converged))
}

/// The kind of curve that continues a curve of `kind` past a joint limit (the same boundary
/// with that joint held too); `None` for release curves, whose continuation is not traced.
pub(super) fn held_kind(kind: CurveKind) -> Option<CurveKind> {
    match kind {
        CurveKind::Fold | CurveKind::JointLimit => Some(CurveKind::JointLimit),
        CurveKind::Stop | CurveKind::StopLimit => Some(CurveKind::StopLimit),
        CurveKind::Stability => Some(CurveKind::Stability),
        CurveKind::Neutral => Some(CurveKind::Neutral),
        CurveKind::Release => None,
    }
}

/// The kind of curve a curve of `kind` continues on where one of its held limits releases
/// (the same boundary with that joint free again; `none_left`: no limit stays held); `None`
/// for release curves.
pub(super) fn released_kind(kind: CurveKind, none_left: bool) -> Option<CurveKind> {
    match (kind, none_left) {
        (CurveKind::Fold | CurveKind::JointLimit, true) => Some(CurveKind::Fold),
        (CurveKind::Fold | CurveKind::JointLimit, false) => Some(CurveKind::JointLimit),
        (CurveKind::Stop | CurveKind::StopLimit, true) => Some(CurveKind::Stop),
        (CurveKind::Stop | CurveKind::StopLimit, false) => Some(CurveKind::StopLimit),
        (CurveKind::Stability, _) => Some(CurveKind::Stability),
        (CurveKind::Neutral, _) => Some(CurveKind::Neutral),
        (CurveKind::Release, _) => None,
    }
}

/// Whether the restricted Jacobian of `family` loses rank twice at `q` (its left null vector is
/// not defined there: [`System::release_measures`] reads nothing).
pub(super) fn double_null(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    family: &Family,
    q: &[f64],
) -> Result<bool, TraceError> {
    let mut sys = System::new(failure, family.clone(), plane);
    Ok(sys.release_measures(q, None)?.is_none() && sys.has_null_vector())
}

/// The most release points read per held limit of one curve.
pub(super) const MAX_RELEASES_PER_LIMIT: usize = 8;
/// Releases are read on curves with more limits held than this, so that the released family
/// holds at least two: the families holding fewer draw random starts of their own, and
/// releasing into them mostly finds inner curves, traced at length for nothing.
pub(super) const RELEASED_LEAST_HELD: usize = 2;

/// The family of `family` with its held limit `i` released, when it is one of `kinds` and a
/// curve.
pub(super) fn released_family(
    failure: &Failure<'_>,
    kinds: &[CurveKind],
    family: &Family,
    i: usize,
) -> Option<Family> {
    let mut limits = family.limits.clone();
    limits.remove(i);
    let kind = released_kind(family.kind, limits.is_empty())?;
    if !kinds.contains(&kind) {
        return None;
    }
    Family::new(failure, kind, family.level, family.rest, limits)
}

/// Whether releases are read on the curves of `family`: folds and joint-limit curves of free
/// rests holding more than [`RELEASED_LEAST_HELD`] limits.
pub(super) fn releases_read(family: &Family) -> bool {
    family.limits.len() > RELEASED_LEAST_HELD
        && matches!(family.kind, CurveKind::Fold | CurveKind::JointLimit)
        && family.rest == RestKind::Free
}

/// Starts for the curves that leave `curve` (of `family`) where one of its held limits
/// releases ([`System::release_measures`] changes sign between two neighbouring points): per
/// such point the family with that limit released and the point nearer the change. The
/// boundary runs along the curve up to such a point and continues there on the released
/// family's curve, which ends at this curve (at the limit); the joining rounds follow a curve
/// from its end at a limit onto the curve with the joint held, and these starts follow the
/// boundary the other way, so that a face whose boundary turns at corners both ways closes
/// from either side. Read only on folds and joint-limit curves of free rests holding more than
/// [`RELEASED_LEAST_HELD`] limits, and kept only where [`System::may_bound`] says the boundary
/// can run through the point.
pub(super) fn release_seeds(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    kinds: &[CurveKind],
    family: &Family,
    curve: &Curve,
) -> Result<Vec<(Family, Vec<f64>)>, TraceError> {
    if !releases_read(family) {
        return Ok(Vec::new());
    }
    let released: Vec<Option<Family>> = (0..family.limits.len())
        .map(|i| released_family(failure, kinds, family, i))
        .collect();
    if released.iter().all(Option::is_none) {
        return Ok(Vec::new());
    }
    let mut sys = System::new(failure, family.clone(), plane);
    let mut out = Vec::new();
    let mut candidates = Vec::new();
    let mut found = vec![0; family.limits.len()];
    let mut prev: Option<(DVector<f64>, Vec<f64>, &TracePoint)> = None;
    for p in &curve.points {
        let here = sys.release_measures(&p.q, prev.as_ref().map(|(l, _, _)| l))?;
        let Some(ReleaseMeasures { lambda, measures }) = here else {
            prev = None;
            continue;
        };
        if let Some((_, before, q)) = &prev {
            for (i, (a, b)) in before.iter().zip(&measures).enumerate() {
                if released[i].is_none() || a * b >= 0.0 || found[i] >= MAX_RELEASES_PER_LIMIT {
                    continue;
                }
                let nearer = if a.abs() < b.abs() { &q.q } else { &p.q };
                candidates.push((i, nearer.clone()));
                found[i] += 1;
            }
        }
        prev = Some((lambda, measures, p));
    }
    // Only where the boundary can run: from a point inside the reach no boundary continues.
    for (i, q) in candidates {
        if sys.may_bound(&q, Some(i))? == Some(true)
            && let Some(next) = &released[i]
        {
            out.push((next.clone(), q));
        }
    }
    Ok(out)
}

/// Seeds where a curve holding a joint `j` at a limit, a joint that keeps the tip in place
/// ([`freeswing_model::Chain::keeps_tip`]) but swings mass, gives way to the fold of the family
/// with `j` released. With the others held where the curve has them, `tau_K` is
/// `c0 + c1 cos q_j + c2 sin q_j` in `q_j` (turning about `j`'s axis turns the masses after it,
/// and the torque is linear in their positions); `j`'s column of `A_F` is `(0, d tau_K / d q_j)`,
/// so the released family's restricted Jacobian is singular wherever `d tau_K / d q_j = 0`:
/// at `q_j = atan2(c2, c1)` and half a turn on. Those rests are the edge of the sheet the curves
/// holding `j` at each of its values sweep (the Panda's joint 7, whose hand hangs a little off
/// its axis, puts the edge 1.45 mm beyond the curves at its limits: a release that no sign
/// change along them shows). The seed is a point of the curve (the middle, else a quarter
/// from either end) where moving `j` off its limit moves the tip out of a reach the point can
/// otherwise bound ([`System::release_moves_out`]), with `q_j` at the first root met moving
/// from the limit into the range (if within it); the tracer's corrector brings `tau_K` back to
/// zero.
pub(super) fn envelope_seeds(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    kinds: &[CurveKind],
    family: &Family,
    curve: &Curve,
) -> Result<Vec<(Family, Vec<f64>)>, TraceError> {
    let chain = failure.chain();
    let swung = |h: &Held| {
        let j = JointIndex::new(h.joint);
        chain.keeps_tip(j) && !chain.is_inert(j) && chain.swung_moment(j) > 0.0
    };
    // Most curves hold no such joint: nothing is built for them.
    if !releases_read(family) || !family.limits.iter().any(swung) {
        return Ok(Vec::new());
    }
    let mut ws = freeswing_gravity::FailureWorkspace::new(failure);
    let mut sys = System::new(failure, family.clone(), plane);
    let mut out = Vec::new();
    for (i, h) in family.limits.iter().enumerate() {
        if !swung(h) {
            continue;
        }
        let Some(range) = failure.limits(JointIndex::new(h.joint)) else {
            continue;
        };
        let Some(released) = released_family(failure, kinds, family, i) else {
            continue;
        };
        // From a point where the curve may bound but for `j`'s own multiplier, and moving `j`
        // off its limit moves the tip out: where it lies inside the reach for another reason,
        // so does the edge a hair's breadth from it, and where `j` pulls against its limit the
        // edge outside (if any) starts from the curve at `j`'s other limit.
        let n = curve.points.len();
        let mut mid = None;
        for p in [n / 2, n / 4, 3 * n / 4]
            .iter()
            .filter_map(|&k| curve.points.get(k))
        {
            if sys.release_moves_out(&p.q, i)? == Some(true) {
                mid = Some(p);
                break;
            }
        }
        let Some(mid) = mid else {
            continue;
        };
        let Some(root) = first_torque_turn(&mut ws, &mid.q, h, range)? else {
            continue;
        };
        let mut seed = mid.q.clone();
        seed[h.joint] = root;
        out.push((released, seed));
    }
    Ok(out)
}

/// The first value met, moving joint `h.joint` from its limit `h.value` into `range` with the
/// other joints where `q` has them, at which `d tau_K / d q_j` vanishes; `None` when none lies
/// strictly within the range or `tau_K` does not depend on `q_j`. For a revolute joint `tau_K`
/// is `c0 + c1 cos q_j + c2 sin q_j` (turning about its axis turns what lies beyond it, and the
/// torque is linear in the rotation), so three values give it, and its turning points are
/// `atan2(c2, c1)` and half a turn on; between the limit and the first of them `tau_K` is
/// monotonic in `q_j`.
pub(super) fn first_torque_turn(
    ws: &mut freeswing_gravity::FailureWorkspace<'_>,
    q: &[f64],
    h: &Held,
    range: &freeswing_model::Limits,
) -> Result<Option<f64>, TraceError> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let mut x = q.to_vec();
    let mut tau_at = |v: f64| -> Result<f64, TraceError> {
        x[h.joint] = v;
        ws.update(&x)?;
        Ok(ws.tau())
    };
    let (t0, t1, t2) = (tau_at(0.0)?, tau_at(FRAC_PI_2)?, tau_at(PI)?);
    let (c1, c2) = ((t0 - t2) / 2.0, t1 - (t0 + t2) / 2.0);
    if c1.hypot(c2) <= 1e-12 * (t0.abs() + t1.abs() + t2.abs()) {
        return Ok(None);
    }
    let phase = c2.atan2(c1);
    let from_upper = (h.value - range.upper).abs() <= (h.value - range.lower).abs();
    let root = if from_upper {
        h.value - (h.value - phase).rem_euclid(PI)
    } else {
        h.value + (phase - h.value).rem_euclid(PI)
    };
    Ok((root > range.lower && root < range.upper).then_some(root))
}

/// The joint whose turning maps the slice's rests onto rests in the slice: the first joint, when
/// it is revolute, not the failed one, and its axis (fixed in the base) lies along gravity and
/// along the slice's normal. Turning it changes no gravity torque, no stability and no other
/// joint's limit, and turns the tip about that axis within the slice, so that the curves holding
/// it at one limit are the curves holding it at the other, turned.
pub(super) fn turning_joint(failure: &Failure<'_>, plane: Option<Plane>) -> Option<usize> {
    let chain = failure.chain();
    let plane = plane?;
    let first = chain.joints().first()?;
    if failure.joint().get() == 0
        || first.kind() != freeswing_model::JointKind::Revolute
        || failure.limits(JointIndex::new(0)).is_none()
    {
        return None;
    }
    let mut kin = freeswing_model::Kinematics::new(chain);
    kin.update(&vec![0.0; chain.dof()]).ok()?;
    let axis = kin.axes()[0];
    let g = chain.gravity();
    let along = |v: &freeswing_model::Vec3| axis.cross(v).norm() <= 1e-12 * v.norm();
    (g.norm() > 0.0 && along(g) && along(&plane.normal())).then_some(0)
}

/// The jobs that continue the `fresh` curves (indices into `traced`) past their ends at joint
/// limits: per family with that joint held too, the end configurations as seeds. Families
/// whose set is no curve (too many joints held) are skipped: the end is a corner. With a
/// turning joint ([`turning_joint`]) held at one limit, a curve also seeds its turned twin, the
/// family with that joint at the other limit.
/// Starts for stability curves where the folds' rests change stability: a stability curve
/// crosses the fold there (or ends on it), so a start at the nearer of the two points on either
/// side finds it. A closed stability curve inside a face, which the random starts can miss (on
/// `paper-spatial`, joint 3 failed, slice z = 1, a loop crossing a fold was found by 256 random
/// starts and not by 64), is found from the first fold it crosses. Per fold curve, at most
/// [`MAX_FOLD_CROSSINGS`] such points.
pub(super) fn fold_crossing_seeds(
    failure: &Failure<'_>,
    kinds: &[CurveKind],
    traced: &[(Family, Vec<Curve>)],
    fresh: &[(usize, usize)],
) -> Vec<(Family, Vec<f64>)> {
    if !kinds.contains(&CurveKind::Stability) {
        return Vec::new();
    }
    let mut out = Vec::new();
    for &(f, c) in fresh {
        let (family, curves) = &traced[f];
        if family.kind != CurveKind::Fold {
            continue;
        }
        let Some(stability) = Family::new(
            failure,
            CurveKind::Stability,
            family.level,
            family.rest,
            family.limits.clone(),
        ) else {
            continue;
        };
        let crossings = curves[c]
            .points
            .windows(2)
            .filter(|w| w[0].stable != w[1].stable)
            .take(MAX_FOLD_CROSSINGS);
        for w in crossings {
            out.push((stability.clone(), w[0].q.clone()));
        }
    }
    out
}

/// The most stability changes read per fold curve for [`fold_crossing_seeds`].
pub(super) const MAX_FOLD_CROSSINGS: usize = 16;

pub(super) fn joining_jobs(
    failure: &Failure<'_>,
    plane: Option<Plane>,
    kinds: &[CurveKind],
    traced: &mut [(Family, Vec<Curve>)],
    fresh: &[(usize, usize)],
    turning: Option<usize>,
) -> Result<Vec<Job>, TraceError> {
    // Redundant arms only: there the regions are labelled by reachability, whose boundary these
    // follow; for the others every curve counts, and each is found from its own seeds.
    let redundant = failure.redundancy() > 0;
    let releases = if redundant {
        fresh
            .par_iter()
            .map(|&(f, c)| {
                let (family, curve) = (&traced[f].0, &traced[f].1[c]);
                let mut seeds = release_seeds(failure, plane, kinds, family, curve)?;
                seeds.extend(envelope_seeds(failure, plane, kinds, family, curve)?);
                Ok(seeds)
            })
            .collect::<Result<Vec<_>, TraceError>>()?
    } else {
        Vec::new()
    };
    let mut jobs: Vec<Job> = Vec::new();
    let add = |jobs: &mut Vec<Job>, next: Family, q: Vec<f64>, seed: Seed| match jobs
        .iter_mut()
        .find(|j| same_family(&j.family, &next))
    {
        Some(job) => job.seeds.push((q, seed)),
        None => jobs.push(Job {
            family: next,
            random: 0,
            seeds: vec![(q, seed)],
            known: Vec::new(),
        }),
    };
    for (family, q) in releases.into_iter().flatten() {
        add(&mut jobs, family, q, Seed::Release);
    }
    for &(f, c) in fresh {
        let (family, curves) = &traced[f];
        let curve = &curves[c];
        if let (Some(t), Some(first)) = (turning, curve.points.first())
            && let Some(h) = family.limits.iter().find(|h| h.joint == t)
            && let Some(l) = failure.limits(JointIndex::new(t))
        {
            let other = if (h.value - l.lower).abs() <= (h.value - l.upper).abs() {
                l.upper
            } else {
                l.lower
            };
            let mut limits = family.limits.clone();
            for x in &mut limits {
                if x.joint == t {
                    x.value = other;
                }
            }
            if let Some(twin) = Family::new(failure, family.kind, family.level, family.rest, limits)
            {
                let mut q = first.q.clone();
                q[t] = other;
                add(&mut jobs, twin, q, Seed::End);
            }
        }
        let Some(kind) = held_kind(family.kind).filter(|k| kinds.contains(k)) else {
            continue;
        };
        let ends = [curve.points.first(), curve.points.last()];
        for (end, limit) in ends.into_iter().zip(curve.end_limits) {
            let (Some(end), Some(limit)) = (end, limit) else {
                continue;
            };
            let mut limits = family.limits.clone();
            limits.push(Held {
                joint: limit.joint.get(),
                value: limit.value,
            });
            limits.sort_by_key(|h| h.joint);
            let mut q = end.q.clone();
            q[limit.joint.get()] = limit.value;
            let next = Family::new(failure, kind, family.level, family.rest, limits.clone());
            let corner = match next {
                Some(next) => {
                    let double = redundant && double_null(failure, plane, &next, &q)?;
                    add(&mut jobs, next, q.clone(), Seed::End);
                    double
                }
                None => redundant,
            };
            if !corner {
                continue;
            }
            // A corner: the boundary turns here onto a curve where one of the joints held
            // before leaves its limit (the family with that one released and the new one held).
            // So it must where the set with the new joint held too is no curve; and where it is
            // one but its restricted Jacobian loses rank twice here, the releases along it
            // cannot be read here (its null vector is not defined), and curves of several
            // families end here together.
            for h in &family.limits {
                let swapped: Vec<Held> = limits.iter().filter(|x| x != &h).copied().collect();
                let Some(kind) = released_kind(kind, false).filter(|k| kinds.contains(k)) else {
                    continue;
                };
                if let Some(next) = Family::new(failure, kind, family.level, family.rest, swapped) {
                    add(&mut jobs, next, q.clone(), Seed::End);
                }
            }
        }
    }
    for (family, q) in fold_crossing_seeds(failure, kinds, traced, fresh) {
        add(&mut jobs, family, q, Seed::FoldCrossing);
    }
    // Families already traced keep their curves: a seed on one of them only counts there.
    for job in &mut jobs {
        if let Some((_, curves)) = traced.iter_mut().find(|(f, _)| same_family(f, &job.family)) {
            job.known = std::mem::take(curves);
        }
    }
    Ok(jobs)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `first_torque_turn` on the Panda's joint 7 (its hand a little off its axis, the tip on
    /// it) for a joint-4 failure, at random configurations from either limit: the analytic
    /// gradient of `tau_K` vanishes at the value found, and `tau_K` is monotonic from the limit
    /// to it (sampled, no three-value formula).
    #[test]
    fn the_first_torque_turn_is_where_the_gradient_vanishes() {
        let chain = crate::system::fixture("franka_panda/panda.urdf", "panda_hand_tcp");
        let failure = Failure::from_number(&chain, 4).unwrap();
        let j = JointIndex::new(6);
        assert!(chain.keeps_tip(j) && !chain.is_inert(j));
        let range = failure.limits(j).unwrap();
        let mut ws = freeswing_gravity::FailureWorkspace::new(&failure);
        let mut grad = DVector::zeros(chain.dof());
        let mut rng = SplitMix64::new(3);
        let (mut found, mut none) = (0, 0);
        for _ in 0..200 {
            let q = random_configuration(&failure, &mut rng);
            for value in [range.lower, range.upper] {
                let h = Held { joint: 6, value };
                let Some(root) = first_torque_turn(&mut ws, &q, &h, range).unwrap() else {
                    none += 1;
                    continue;
                };
                found += 1;
                let mut x = q.clone();
                x[6] = root;
                ws.update(&x).unwrap();
                ws.tau_gradient_into(&mut grad);
                let scale = 2.0 * chain.swung_moment(j) * chain.gravity().norm();
                assert!(grad[6].abs() <= 1e-9 * scale, "{} at {root}", grad[6]);
                let taus: Vec<f64> = (0..=32)
                    .map(|k| {
                        x[6] = value + (root - value) * f64::from(k) / 32.0;
                        ws.update(&x).unwrap();
                        ws.tau()
                    })
                    .collect();
                let rising = taus.windows(2).all(|w| w[1] >= w[0] - 1e-12);
                let falling = taus.windows(2).all(|w| w[1] <= w[0] + 1e-12);
                assert!(rising || falling, "{taus:?}");
            }
        }
        // Joint 7 turns through all but 28 degrees: from nearly every limit a turn lies within.
        assert!(found >= 300, "{found} found, {none} none");
    }

    /// Release and envelope seeds, read on the Panda's curves (joint 4 failed, slice z = 0.5)
    /// that hold more than [`RELEASED_LEAST_HELD`] limits: each seed names the family with one
    /// of the curve's limits released, and lies at a point of the curve (a release seed) or
    /// there with the released joint turned to where `tau_K` turns (an envelope seed); the
    /// released family's corrector converges from nine in ten at least (all 424 when written).
    #[test]
    fn release_and_envelope_seeds_start_the_released_families() {
        let chain = crate::system::fixture("franka_panda/panda.urdf", "panda_hand_tcp");
        let failure = Failure::from_number(&chain, 4).unwrap();
        let plane = Some(Plane::new(freeswing_model::Vec3::z(), 0.5).unwrap());
        let kinds = vec![CurveKind::Fold, CurveKind::JointLimit];
        let t = trace(
            &failure,
            plane,
            &TraceOptions {
                starts: 8,
                kinds: kinds.clone(),
                ..TraceOptions::default()
            },
        )
        .unwrap();
        let (mut release, mut envelope, mut converged) = (0, 0, 0);
        for c in t
            .curves
            .iter()
            .filter(|c| c.at_limits.len() > RELEASED_LEAST_HELD)
        {
            let held: Vec<Held> = c
                .at_limits
                .iter()
                .map(|a| Held {
                    joint: a.joint.get(),
                    value: a.value,
                })
                .collect();
            let family = Family::new(&failure, c.kind, c.level, c.rest, held).unwrap();
            let released_one = |f: &Family| {
                f.limits.len() + 1 == family.limits.len()
                    && f.limits.iter().all(|h| family.limits.contains(h))
            };
            let mut start = |f: Family, q: &[f64]| {
                let mut sys = System::new(&failure, f, plane);
                let x0 = seeding::start_at(&mut sys, q).unwrap();
                if follow::correct(&mut sys, &x0, 60, 0.3).unwrap().is_some() {
                    converged += 1;
                }
            };
            for (f, q) in release_seeds(&failure, plane, &kinds, &family, c).unwrap() {
                assert!(released_one(&f), "{:?} from {:?}", f.limits, family.limits);
                assert!(
                    c.points.iter().any(|p| p.q == q),
                    "a release seed off its curve"
                );
                release += 1;
                start(f, &q);
            }
            for (f, q) in envelope_seeds(&failure, plane, &kinds, &family, c).unwrap() {
                assert!(released_one(&f), "{:?} from {:?}", f.limits, family.limits);
                let j = family
                    .limits
                    .iter()
                    .find(|h| !f.limits.contains(h))
                    .unwrap()
                    .joint;
                assert!(
                    c.points
                        .iter()
                        .any(|p| (0..q.len()).all(|i| i == j || p.q[i] == q[i])),
                    "an envelope seed is a curve point with joint {} turned",
                    j + 1
                );
                envelope += 1;
                start(f, &q);
            }
        }
        assert!(
            release > 0 && envelope > 0,
            "{release} release, {envelope} envelope seeds"
        );
        assert!(
            10 * converged >= 9 * (release + envelope),
            "{converged} of {} seeds converged ({release} release, {envelope} envelope)",
            release + envelope
        );
    }

    /// Fold-crossing seeds on `paper-spatial` (joint 3 failed, slice z = 1): one per change of
    /// stability along each fold, each for the stability family of the fold's level and held
    /// joints, and the corrector brings most onto it (the fold point is next to where the
    /// margin vanishes).
    #[test]
    fn fold_crossing_seeds_start_stability_curves() {
        let arm = freeswing_model::embedded::load("paper-spatial").unwrap();
        let failure = Failure::from_number(&arm, 3).unwrap();
        let plane = Some(Plane::new(freeswing_model::Vec3::z(), 1.0).unwrap());
        let kinds = vec![CurveKind::Fold, CurveKind::Stability];
        let t = trace(
            &failure,
            plane,
            &TraceOptions {
                kinds: vec![CurveKind::Fold],
                ..TraceOptions::default()
            },
        )
        .unwrap();
        let fold = Family::new(
            &failure,
            CurveKind::Fold,
            Some(Level::Free),
            RestKind::Free,
            Vec::new(),
        )
        .unwrap();
        let traced = vec![(fold, t.curves.clone())];
        let fresh: Vec<(usize, usize)> = (0..t.curves.len()).map(|c| (0, c)).collect();
        let changes: usize = t
            .curves
            .iter()
            .map(|c| {
                c.points
                    .windows(2)
                    .filter(|w| w[0].stable != w[1].stable)
                    .count()
                    .min(MAX_FOLD_CROSSINGS)
            })
            .sum();
        let seeds = fold_crossing_seeds(&failure, &kinds, &traced, &fresh);
        assert!(
            changes > 0 && seeds.len() == changes,
            "{} seeds, {changes} changes",
            seeds.len()
        );
        assert!(fold_crossing_seeds(&failure, &[CurveKind::Fold], &traced, &fresh).is_empty());
        let mut converged = 0;
        for (family, q) in &seeds {
            assert_eq!(family.kind, CurveKind::Stability);
            let mut sys = System::new(&failure, family.clone(), plane);
            let x0 = seeding::start_at(&mut sys, q).unwrap();
            if follow::correct(&mut sys, &x0, 60, 0.3).unwrap().is_some() {
                converged += 1;
            }
        }
        assert!(
            2 * converged >= seeds.len(),
            "{converged} of {} converged",
            seeds.len()
        );
    }
}
