//! The workspace of an arm whose failed joint carries a brake (docs/failure-modes.md,
//! `braked`): released, gravity swings the joint to a rest of the configuration the other joints
//! hold; braked there, the arm is the healthy arm of one joint fewer locked at that value.

use crate::halton::Halton;
use crate::locked::{lock_tolerant_workspace, locked_grids};
use crate::rests::{Found, Rests, Source, range, ranges};
use crate::{Label, LabelGrid, Measure, WorkspaceError, WorkspaceOptions, failed_workspace};
use freeswing_model::Failure;

/// Configurations of the other joints sampled for the values a brake can lock the joint at.
pub const LOCKABLE_SAMPLES: usize = 20_000;

/// The values a braked joint can be locked at, found by sampling ([`lockable_values`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Lockable {
    /// One value per bin of the joint's range that holds a stable rest (free or on a stop) of a
    /// sampled configuration of the other joints: that rest's value (the one nearest the bin's
    /// middle), in increasing order. Each is a rest gravity brings the joint to and holds.
    pub values: Vec<f64>,
    /// For each value, the configuration of the whole arm whose rest it is (the joint at the
    /// value, the others where the sampling drew them).
    pub configurations: Vec<Vec<f64>>,
    /// The bins the range was cut into.
    pub bins: usize,
    /// Configurations of the other joints sampled.
    pub samples: usize,
}

/// The values `failure`'s joint can be braked at (docs/failure-modes.md, `braked`): released
/// with the other joints at a configuration within their limits, gravity brings it to a stable
/// rest (eq. 24; a stop rest counts where gravity presses the joint into the stop, as in
/// docs/limits.md), where the brake can hold it. The other joints are drawn from
/// [`LOCKABLE_SAMPLES`] points of the workspace fill's shifted Halton sequence for `seed`, each
/// draw's rests found as the fill finds them (every root of `tau_K` over the range, and the
/// stops); the joint's range (its limits in force, else a turn) is cut into `bins` equal bins
/// and each bin holding a stable rest gives one. Sampling can only miss values (the list
/// under-states the set); every value listed is a rest of a configuration the sampling drew.
/// An empty list means no stable rest was found: gravity does not move the joint (its axis
/// along gravity, or its outboard masses on the axis) or holds it nowhere.
///
/// Refused: `bins` outside 2 to [`crate::MAX_LOCK_VALUES`], a joint without a range (a
/// prismatic joint without limits), and a torque bound (a brake holds the joint whatever the
/// torque).
///
/// ```
/// use freeswing_model::{Failure, embedded};
/// use freeswing_workspace::lockable_values;
/// let arm = embedded::load("paper-planar")?;
/// // Joint 2 can be brought to rest at every angle (link 1 turns its axis anywhere).
/// let elbow = lockable_values(&Failure::from_number(&arm, 2)?, 12, 1)?;
/// assert_eq!(elbow.values.len(), 12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn lockable_values(
    failure: &Failure<'_>,
    bins: usize,
    seed: u64,
) -> Result<Lockable, WorkspaceError> {
    if !(2..=crate::MAX_LOCK_VALUES).contains(&bins) {
        return Err(freeswing_model::ModelError::LockValues { count: bins }.into());
    }
    if failure.is_partial() {
        return Err(freeswing_model::ModelError::ModeWithTorqueBound {
            mode: "braked".into(),
        }
        .into());
    }
    let free = failure.free();
    let k = free.joint().get();
    let (lo, hi) = range(&free, k).ok_or(WorkspaceError::UnboundedJoint { joint: k + 1 })?;
    let source = Rests {
        failure: &free,
        ranges: ranges(&free).map_err(|j| WorkspaceError::UnboundedJoint { joint: j + 1 })?,
    };
    let mut worker = source.worker();
    let halton = Halton::new(source.dims(), seed);
    let width = (hi - lo) / bins as f64;
    // Per bin, the stable rest value nearest its middle.
    let mut best: Vec<Option<(f64, Vec<f64>)>> = vec![None; bins];
    let mut found: Vec<Found> = Vec::new();
    let mut error = None;
    halton.for_range(0, LOCKABLE_SAMPLES as u64, |u| {
        if error.is_some() {
            return;
        }
        found.clear();
        if let Err(e) = worker.sample(u, &mut found) {
            error = Some(e);
            return;
        }
        for f in found.iter().filter(|f| f.label == Label::Stable) {
            let v = f.q[k];
            let bin = (((v - lo) / width).floor().max(0.0) as usize).min(bins - 1);
            let middle = lo + width * (bin as f64 + 0.5);
            let slot = &mut best[bin];
            if slot
                .as_ref()
                .is_none_or(|(b, _)| (v - middle).abs() < (b - middle).abs())
            {
                *slot = Some((v, f.q.clone()));
            }
        }
    });
    if let Some(e) = error {
        return Err(e.into());
    }
    let (values, configurations) = best.into_iter().flatten().unzip();
    Ok(Lockable {
        values,
        configurations,
        bins,
        samples: LOCKABLE_SAMPLES,
    })
}

/// The workspace of a braked joint ([`braked_workspace`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BrakedSweep {
    /// The values the brake can lock the joint at that were found ([`lockable_values`]).
    pub lockable: Lockable,
    /// The measure reached locked at each lockable value (empty when none was found).
    pub measures: Vec<Measure>,
    /// The stable measure of the free-swinging failure.
    pub free_stable: Measure,
    /// Whether no lockable value was found, so that `reached` is the failure-tolerant workspace
    /// of the joint locking where it failed (docs/failure-modes.md).
    pub immobile: bool,
    /// The cells the braked arm reaches, labelled [`Label::Stable`]; its `rounds` are empty and
    /// it is `converged` when every fill was.
    pub reached: LabelGrid,
}

/// The workspace of `failure`'s joint with a brake (docs/failure-modes.md, `braked`): the cells
/// reached with the joint locked at one of the values gravity can bring it to
/// ([`lockable_values`], `bins` bins), or swinging freely at a stable rest. The value the joint
/// failed at is lockable too (the brake holds it there at once) but nobody chooses it: the
/// workspace at every failure value is the union above joined with the failure-tolerant one
/// (what every lock value reaches), which the union already contains when a lockable value was
/// found (the intersection over all values lies inside each one's workspace). Where none was
/// found (gravity does not move the joint), the workspace is the failure-tolerant one,
/// [`lock_tolerant_workspace`] over `bins` values. `progress(done, total)`.
///
/// Refused: what [`lockable_values`] and [`crate::locked_workspace`] refuse.
pub fn braked_workspace(
    failure: &Failure<'_>,
    bins: usize,
    opts: &WorkspaceOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<BrakedSweep, WorkspaceError> {
    let free = failure.free();
    let free_grid = failed_workspace(&free, opts, &|_, _| {})?;
    braked_with(failure, bins, opts, free_grid, progress)
}

/// [`braked_workspace`] from the free-swinging failure's grid `free` (already made for `opts`).
pub(crate) fn braked_from(
    failure: &Failure<'_>,
    bins: usize,
    opts: &WorkspaceOptions,
    free: &LabelGrid,
) -> Result<BrakedSweep, WorkspaceError> {
    braked_with(failure, bins, opts, free.clone(), &|_, _| {})
}

fn braked_with(
    failure: &Failure<'_>,
    bins: usize,
    opts: &WorkspaceOptions,
    mut reached: LabelGrid,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<BrakedSweep, WorkspaceError> {
    let lockable = lockable_values(failure, bins, opts.seed)?;
    let free = failure.free();
    let free_stable = Measure::of(&reached, Label::Stable);
    if lockable.values.is_empty() {
        let sweep = lock_tolerant_workspace(&free, bins, opts, progress)?;
        return Ok(BrakedSweep {
            lockable,
            measures: Vec::new(),
            free_stable,
            immobile: true,
            reached: sweep.tolerant,
        });
    }
    let total = lockable.values.len() + 1;
    // Of the free-swinging failure only its stable rests count: the arm cannot hold the others.
    for b in reached.labels.iter_mut().chain(reached.centres.iter_mut()) {
        if *b != Label::Stable as u8 {
            *b = Label::Unreachable as u8;
        }
    }
    reached.rounds.clear();
    progress(1, total);
    let mut measures = Vec::with_capacity(lockable.values.len());
    let grids = locked_grids(&free, &lockable.values, opts, &|d, n| {
        progress(1 + d * (total - 1) / n.max(1), total)
    })?;
    for g in grids {
        measures.push(Measure::of(&g, Label::Stable));
        for (a, b) in reached.labels.iter_mut().zip(&g.labels) {
            *a = (*a).max(*b);
        }
        for (a, b) in reached.centres.iter_mut().zip(&g.centres) {
            *a = (*a).max(*b);
        }
        reached.converged &= g.converged;
    }
    progress(total, total);
    Ok(BrakedSweep {
        lockable,
        measures,
        free_stable,
        immobile: false,
        reached,
    })
}
