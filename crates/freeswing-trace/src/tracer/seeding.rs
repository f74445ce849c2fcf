//! Where curves start: random configurations corrected onto a family, the families to trace,
//! and starts aimed at the boundary (the tip's extremes over the rests in the slice).

use super::*;

pub(super) fn random_start(
    sys: &mut System<'_>,
    rng: &mut SplitMix64,
) -> Result<DVector<f64>, TraceError> {
    let q = random_configuration(sys.ws.failure(), rng);
    start_at(sys, &q)
}

/// The families of curves of `failure` for the kinds asked for: per torque level the folds,
/// stability changes and joint-limit curves of free rests; per stop the stop, stop-limit and
/// release curves. Families whose sets are not curves in the task are left out.
pub(super) fn families(failure: &Failure<'_>, kinds: &[CurveKind]) -> Vec<Family> {
    let n = failure.chain().dof();
    let k = failure.joint().get();
    let wanted = |kind| kinds.contains(&kind);
    let limits: Vec<Held> = (0..n)
        .filter(|&j| j != k)
        .filter_map(|j| failure.limits(JointIndex::new(j)).map(|l| (j, l)))
        .flat_map(|(j, l)| {
            let both = [l.lower, l.upper];
            let values: &[f64] = if l.is_locked() { &both[..1] } else { &both };
            values
                .iter()
                .map(|&value| Held { joint: j, value })
                .collect::<Vec<_>>()
        })
        .collect();
    let mut out = Vec::new();
    if wanted(CurveKind::Neutral) {
        out.extend(Family::new(
            failure,
            CurveKind::Neutral,
            None,
            RestKind::Free,
            Vec::new(),
        ));
    }
    for &level in failure.levels() {
        for kind in [CurveKind::Fold, CurveKind::Stability] {
            if wanted(kind) {
                out.extend(Family::new(
                    failure,
                    kind,
                    Some(level),
                    RestKind::Free,
                    Vec::new(),
                ));
            }
        }
        if wanted(CurveKind::JointLimit) {
            for h in &limits {
                out.extend(Family::new(
                    failure,
                    CurveKind::JointLimit,
                    Some(level),
                    RestKind::Free,
                    vec![*h],
                ));
            }
        }
    }
    for &rest in failure.rests().iter().filter(|r| r.is_stop()) {
        if wanted(CurveKind::Stop) {
            out.extend(Family::new(
                failure,
                CurveKind::Stop,
                None,
                rest,
                Vec::new(),
            ));
        }
        if wanted(CurveKind::StopLimit) {
            for h in &limits {
                out.extend(Family::new(
                    failure,
                    CurveKind::StopLimit,
                    None,
                    rest,
                    vec![*h],
                ));
            }
        }
        // A lock never lets go: no release curve.
        if wanted(CurveKind::Release) && rest != RestKind::Locked {
            // The edge of the band next to the stop: tau_K = +T pushes into the lower stop.
            let level = match (rest, failure.is_partial()) {
                (_, false) => Level::Free,
                (RestKind::LowerStop, true) => Level::Upper,
                (_, true) => Level::Lower,
            };
            out.extend(Family::new(
                failure,
                CurveKind::Release,
                Some(level),
                rest,
                Vec::new(),
            ));
        }
    }
    out
}

/// Whether the extreme `e` lies on a curve of `family`: the family's held limits are exactly
/// the extreme's active ones, and it is a stability boundary exactly when the extreme holds the
/// margin at zero (a fold point with nothing active, a point of a joint-limit curve, of the
/// stability boundary, or of a curve where several of these hold together). Extremes with the
/// failed joint on a stop bound stop curves, which are seeded at random.
pub(super) fn lies_on(family: &Family, e: &Extreme, failed: JointIndex) -> bool {
    let level = if e.neutral { None } else { Some(e.level) };
    if family.rest != RestKind::Free
        || family.level != level
        || e.bounds.iter().any(|b| b.joint == failed)
        || family.kind != extreme_kind(e)
        || family.limits.len() != e.bounds.len()
    {
        return false;
    }
    family.limits.iter().zip(&e.bounds).all(|(h, b)| {
        h.joint == b.joint.get() && (h.value - b.value).abs() <= 1e-12 * (1.0 + h.value.abs())
    })
}

/// The families the extremes lie on that `families` does not list (several joints at limits, a
/// stability boundary with joints at limits), once each, for the kinds asked for.
pub(super) fn aimed_families(
    failure: &Failure<'_>,
    kinds: &[CurveKind],
    listed: &[Family],
    aimed: &[Extreme],
) -> Vec<Family> {
    let mut out: Vec<Family> = Vec::new();
    for e in aimed {
        if e.bounds.iter().any(|b| b.joint == failure.joint()) {
            continue;
        }
        let kind = extreme_kind(e);
        if !kinds.contains(&kind) {
            continue;
        }
        let known = |f: &Family| lies_on(f, e, failure.joint());
        if listed.iter().any(known) || out.iter().any(known) {
            continue;
        }
        let limits = e
            .bounds
            .iter()
            .map(|b| Held {
                joint: b.joint.get(),
                value: b.value,
            })
            .collect();
        let level = (kind != CurveKind::Neutral).then_some(e.level);
        out.extend(Family::new(failure, kind, level, RestKind::Free, limits));
    }
    out
}

/// The kind of curve an extreme lies on: neutral where the failed axis is along gravity, a
/// stability boundary where the margin is held at zero, a fold with nothing active, a
/// joint-limit curve with joints at limits.
pub(super) fn extreme_kind(e: &Extreme) -> CurveKind {
    match (e.neutral, e.on_margin, e.bounds.is_empty()) {
        (true, _, _) => CurveKind::Neutral,
        (false, true, _) => CurveKind::Stability,
        (false, false, true) => CurveKind::Fold,
        (false, false, false) => CurveKind::JointLimit,
    }
}

/// A start at the configuration `q` (random, an extreme, a curve end): the family's held joints
/// set, and for the extended system the null vector of the restricted Jacobian there.
pub(super) fn start_at(sys: &mut System<'_>, q: &[f64]) -> Result<DVector<f64>, TraceError> {
    let n = sys.dof();
    let mut q = q.to_vec();
    for h in sys.family.held() {
        q[h.joint] = h.value;
    }
    let mut x = DVector::zeros(sys.dim());
    for i in 0..n {
        x[i] = q[i];
    }
    if sys.extended() {
        let l = sys.initial_lambda(&q)?;
        for i in 0..l.len() {
            x[n + i] = l[i];
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use freeswing_model::{LoadOptions, load};

    fn arm(name: &str) -> freeswing_model::Chain {
        load(name, &LoadOptions::default()).unwrap().chain
    }

    /// Whether `x` satisfies `sys`'s equations, its held joints exactly at their values.
    fn on_family(sys: &mut System<'_>, x: &DVector<f64>) -> bool {
        let held: Vec<Held> = sys.family.held().copied().collect();
        let (f, df) = sys.eval(x).unwrap();
        newton::distance(f, df) <= CONVERGED && held.iter().all(|h| x[h.joint] == h.value)
    }

    /// The families asked for, and only those: per torque level a fold and a stability family,
    /// per actuated joint's limit value a joint-limit family, per stop its stop, stop-limit and
    /// release families.
    #[test]
    fn families_are_those_of_the_kinds_asked_for() {
        let chain = arm("paper-planar-limited");
        let failure = Failure::from_number(&chain, 2).unwrap();
        let all = families(&failure, &CurveKind::ALL);
        for kind in CurveKind::ALL {
            let only = families(&failure, &[kind]);
            assert!(only.iter().all(|f| f.kind == kind), "{kind:?}");
            assert_eq!(only.len(), all.iter().filter(|f| f.kind == kind).count());
        }
        let folds = families(&failure, &[CurveKind::Fold]);
        assert_eq!(folds.len(), failure.levels().len());
        let stops = failure.rests().iter().filter(|r| r.is_stop()).count();
        assert!(stops > 0, "the fixture has stops");
        let releases = families(&failure, &[CurveKind::Release]);
        assert_eq!(releases.len(), stops);
        assert!(releases.iter().all(|f| f.rest.is_stop()));
        // One joint-limit family per free level and actuated limit value.
        let values: usize = (0..chain.dof())
            .filter(|&j| j != 1)
            .filter_map(|j| failure.limits(JointIndex::new(j)))
            .map(|l| if l.is_locked() { 1 } else { 2 })
            .sum();
        let limits = families(&failure, &[CurveKind::JointLimit]);
        assert!(limits.len() <= values * failure.levels().len());
        assert!(limits.iter().all(|f| f.limits.len() == 1));
    }

    /// Random starts: a random configuration within the limits, the family's held joints set,
    /// corrected onto the family; every start that converges satisfies its equations, and the
    /// fold and stop families are found from a few starts.
    #[test]
    fn random_starts_correct_onto_their_family() {
        let chain = arm("paper-planar-limited");
        let failure = Failure::from_number(&chain, 2).unwrap();
        for family in families(&failure, &CurveKind::ALL) {
            let kind = family.kind;
            let mut sys = System::new(&failure, family, None);
            let mut rng = SplitMix64::new(7);
            let mut converged = 0;
            for _ in 0..64 {
                let x0 = random_start(&mut sys, &mut rng).unwrap();
                assert_eq!(x0.len(), sys.dim());
                assert!(sys.family.held().all(|h| x0[h.joint] == h.value));
                let Some(c) = follow::correct(&mut sys, &x0, 60, 0.3).unwrap() else {
                    continue;
                };
                assert!(on_family(&mut sys, &c.x), "{kind:?}");
                converged += 1;
            }
            if matches!(kind, CurveKind::Fold | CurveKind::Stop) {
                assert!(
                    converged >= 8,
                    "{kind:?}: {converged} of 64 starts converged"
                );
            }
        }
    }

    /// Aimed starts: every extreme of the tip over the rests lies on a family that `families` or
    /// `aimed_families` lists, and the start made there is already on it (the corrector barely
    /// moves it).
    #[test]
    fn aimed_starts_lie_on_the_families_of_their_extremes() {
        for (name, joint, plane) in [
            ("paper-planar-limited", 2, None),
            (
                "paper-spatial",
                2,
                Some(Plane::new(freeswing_model::Vec3::z(), 1.0).unwrap()),
            ),
        ] {
            let chain = arm(name);
            let failure = Failure::from_number(&chain, joint).unwrap();
            let listed = families(&failure, &CurveKind::ALL);
            let found = extremes(&failure, plane, &ExtremeOptions::default()).unwrap();
            let aimed = aimed_families(&failure, &CurveKind::ALL, &listed, &found);
            let (mut checked, mut missed) = (0, 0);
            for e in found.iter().filter(|e| e.converged) {
                if e.bounds.iter().any(|b| b.joint == failure.joint()) {
                    continue; // on a stop: stop curves are seeded at random
                }
                let Some(family) = listed
                    .iter()
                    .chain(&aimed)
                    .find(|f| lies_on(f, e, failure.joint()))
                    .cloned()
                else {
                    // Only an extreme whose family is not a curve in the task has none.
                    let kind = extreme_kind(e);
                    let limits = e
                        .bounds
                        .iter()
                        .map(|b| Held {
                            joint: b.joint.get(),
                            value: b.value,
                        })
                        .collect();
                    let level = (kind != CurveKind::Neutral).then_some(e.level);
                    assert!(
                        Family::new(&failure, kind, level, RestKind::Free, limits).is_none(),
                        "{name}: no family for the extreme at {:?}",
                        e.q
                    );
                    continue;
                };
                let mut sys = System::new(&failure, family, plane);
                let x0 = start_at(&mut sys, &e.q).unwrap();
                // A start at a singular point of its family (where curves cross) may not
                // converge: the tracer drops it. One that converges has not moved.
                let Some(c) = follow::correct(&mut sys, &x0, 60, 0.3).unwrap() else {
                    missed += 1;
                    continue;
                };
                let moved = (0..chain.dof())
                    .map(|i| (c.x[i] - e.q[i]).abs())
                    .fold(0.0, f64::max);
                assert!(moved < 1e-5, "{name}: moved {moved} from the extreme");
                checked += 1;
            }
            assert!(
                missed * 4 <= checked,
                "{name}: {missed} missed, {checked} converged"
            );
            assert!(checked >= 4, "{name}: {checked} extremes checked");
        }
    }
}
