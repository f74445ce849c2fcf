//! Filling a grid: rounds of quasi-random samples, each followed by targeted solves at the
//! unreached neighbours of reached cells, until the volume settles.

use crate::WorkspaceError;
use crate::grid::VoxelGrid;
use crate::halton::Halton;
use crate::label::Label;
use crate::rests::{Found, Source, Worker};
use rayon::prelude::*;

/// Samples per parallel chunk (results merge in chunk order, so the outcome does not depend on
/// the threads).
const CHUNK: usize = 2048;
/// Chunks per batch: their rests are merged before the next batch is drawn.
const BATCH: usize = 64;
/// Passes of targeted solves per round (each grows the reached set by up to one cell).
pub(crate) const MAX_PASSES: usize = 64;

/// How a grid is filled.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FillPlan {
    pub(crate) samples_per_round: usize,
    pub(crate) max_rounds: usize,
    pub(crate) tolerance: f64,
    pub(crate) seed: u64,
    pub(crate) refine: bool,
}

/// One round's outcome: how much work, and the measures after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Round {
    /// Samples drawn so far (all rounds).
    pub samples: u64,
    /// Targeted solves tried so far (all rounds).
    pub solves: u64,
    /// Of them, converged onto a cell they labelled better.
    pub solved: u64,
    /// Measure (m^3, or m^2 for a planar arm) of the stable cells after the round.
    pub stable: f64,
    /// Measure of the cells reached with a neutral rest at best.
    pub neutral: f64,
    /// Measure of the cells reached only unstably.
    pub unstable: f64,
}

/// A filled grid.
pub(crate) struct Filled {
    pub(crate) labels: Vec<u8>,
    pub(crate) centres: Vec<u8>,
    pub(crate) rounds: Vec<Round>,
    pub(crate) converged: bool,
}

struct State {
    labels: Vec<u8>,
    /// Per cell, the index of its witness in `witnesses` (u32::MAX: none).
    witness: Vec<u32>,
    witnesses: Vec<Vec<f64>>,
}

impl State {
    fn offer(&mut self, cell: usize, found: Found) -> bool {
        let label = found.label as u8;
        if label <= self.labels[cell] {
            return false;
        }
        self.labels[cell] = label;
        let w = self.witness[cell];
        if w == u32::MAX {
            self.witness[cell] = u32::try_from(self.witnesses.len()).unwrap_or(u32::MAX - 1);
            self.witnesses.push(found.q);
        } else {
            self.witnesses[w as usize] = found.q;
        }
        true
    }

    fn measure(&self, grid: &VoxelGrid, label: Label) -> f64 {
        self.labels.iter().filter(|&&b| b == label as u8).count() as f64 * grid.cell_measure()
    }
}

/// Fills `grid` from `source`: see the crate docs for the method. `progress(round, rounds)`.
pub(crate) fn fill(
    source: &dyn Source,
    grid: &VoxelGrid,
    plan: &FillPlan,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Filled, WorkspaceError> {
    let halton = Halton::new(source.dims(), plan.seed);
    let mut state = State {
        labels: vec![0; grid.len()],
        witness: vec![u32::MAX; grid.len()],
        witnesses: Vec::new(),
    };
    let mut rounds: Vec<Round> = Vec::new();
    let (mut samples, mut solves, mut solved) = (0u64, 0u64, 0u64);
    let mut converged = false;
    for round in 0..plan.max_rounds {
        progress(round, plan.max_rounds);
        // Samples: this round's stretch of the sequence, in chunks, a batch of chunks at a
        // time (so that memory holds one batch's rests, not the round's).
        let start = (round * plan.samples_per_round) as u64;
        let end = start + plan.samples_per_round as u64;
        let chunks: Vec<(u64, u64)> = (start..end)
            .step_by(CHUNK)
            .map(|a| (a, (a + CHUNK as u64).min(end)))
            .collect();
        for batch in chunks.chunks(BATCH) {
            let found: Vec<Result<Vec<Found>, WorkspaceError>> = batch
                .par_iter()
                .map(|&(a, b)| {
                    let mut worker = source.worker();
                    let mut out = Vec::new();
                    let mut best: Vec<Found> = Vec::new();
                    let mut failed = None;
                    halton.for_range(a, b, |u| {
                        if failed.is_some() {
                            return;
                        }
                        out.clear();
                        if let Err(e) = worker.sample(u, &mut out) {
                            failed = Some(e);
                            return;
                        }
                        best.extend(out.drain(..).filter(|f| {
                            grid.cell_of(&f.tip)
                                .is_some_and(|c| (f.label as u8) > state.labels[c])
                        }));
                    });
                    match failed {
                        Some(e) => Err(e.into()),
                        None => Ok(best),
                    }
                })
                .collect();
            for chunk in found {
                for f in chunk? {
                    if let Some(cell) = grid.cell_of(&f.tip) {
                        state.offer(cell, f);
                    }
                }
            }
        }
        samples += plan.samples_per_round as u64;
        if plan.refine {
            let (tried, better) = refine(source, grid, &mut state);
            solves += tried;
            solved += better;
        }
        let r = Round {
            samples,
            solves,
            solved,
            stable: state.measure(grid, Label::Stable),
            neutral: state.measure(grid, Label::Neutral),
            unstable: state.measure(grid, Label::Unstable),
        };
        let settled = rounds.last().is_some_and(|p: &Round| {
            let change = |a: f64, b: f64| (a - b).abs() <= plan.tolerance * a.max(b);
            let reached = |x: &Round| x.stable + x.neutral + x.unstable;
            change(p.stable, r.stable) && change(reached(p), reached(&r))
        });
        rounds.push(r);
        if settled {
            converged = true;
            break;
        }
    }
    progress(plan.max_rounds, plan.max_rounds);
    let centres = centre_labels(source, grid, &state);
    Ok(Filled {
        centres,
        labels: state.labels,
        rounds,
        converged,
    })
}

/// Targeted solves in passes: every cell with a better-labelled face neighbour is solved for
/// from that neighbour's witness (the first in neighbour order with the best label), once per
/// pass and neighbour label; a pass ends when none improves. Returns (tried, improved).
fn refine(source: &dyn Source, grid: &VoxelGrid, state: &mut State) -> (u64, u64) {
    let mut tried_at = vec![0u8; grid.len()];
    let (mut tried, mut improved) = (0u64, 0u64);
    let mut nb = Vec::new();
    // The first pass looks at every cell; later ones at the neighbours of the cells the pass
    // before improved.
    let mut candidates: Vec<usize> = (0..grid.len()).collect();
    let mut marked = vec![false; grid.len()];
    for _ in 0..MAX_PASSES {
        let mut jobs: Vec<(usize, usize)> = Vec::new();
        for &cell in &candidates {
            let own = state.labels[cell];
            if own == Label::Stable as u8 {
                continue;
            }
            grid.neighbours(cell, &mut nb);
            let best = nb
                .iter()
                .copied()
                .filter(|&m| state.labels[m] > own)
                .max_by_key(|&m| (state.labels[m], std::cmp::Reverse(m)));
            if let Some(m) = best {
                let level = state.labels[m];
                if level > tried_at[cell] {
                    tried_at[cell] = level;
                    jobs.push((cell, m));
                }
            }
        }
        if jobs.is_empty() {
            break;
        }
        tried += jobs.len() as u64;
        let witnesses = &state.witnesses;
        let witness = &state.witness;
        let results: Vec<Vec<(usize, Option<Found>)>> = jobs
            .par_chunks(256)
            .map(|chunk| {
                let mut worker: Box<dyn Worker + '_> = source.worker();
                chunk
                    .iter()
                    .map(|&(cell, from)| {
                        let w = witness[from];
                        let out = (w != u32::MAX)
                            .then(|| worker.solve(&grid.centre(cell), &witnesses[w as usize]))
                            .flatten();
                        (cell, out)
                    })
                    .collect()
            })
            .collect();
        let mut next = Vec::new();
        for (cell, f) in results.into_iter().flatten() {
            if let Some(f) = f
                && grid.cell_of(&f.tip) == Some(cell)
                && state.offer(cell, f)
            {
                improved += 1;
                grid.neighbours(cell, &mut nb);
                for &m in &nb {
                    if !marked[m] {
                        marked[m] = true;
                        next.push(m);
                    }
                }
            }
        }
        for &m in &next {
            marked[m] = false;
        }
        if next.is_empty() {
            break;
        }
        candidates = next;
    }
    (tried, improved)
}

/// The label of each cell's centre: a cell all of whose face neighbours carry its label or
/// better keeps its own; a boundary cell (a worse neighbour) gets the label of a targeted solve
/// at its centre from its own witness (unreachable when the solve fails). Counting centres, as
/// the polynomial map does, makes the measure's error second order in the cell size where the
/// boundary is smooth; counting every cell some rest reaches makes it first order.
fn centre_labels(source: &dyn Source, grid: &VoxelGrid, state: &State) -> Vec<u8> {
    let mut nb = Vec::new();
    let boundary: Vec<usize> = (0..grid.len())
        .filter(|&cell| {
            let own = state.labels[cell];
            own > 0 && {
                grid.neighbours(cell, &mut nb);
                nb.iter().any(|&m| state.labels[m] < own)
            }
        })
        .collect();
    let solved: Vec<Vec<(usize, u8)>> = boundary
        .par_chunks(256)
        .map(|chunk| {
            let mut worker: Box<dyn Worker + '_> = source.worker();
            chunk
                .iter()
                .map(|&cell| {
                    let w = state.witness[cell];
                    let label = (w != u32::MAX)
                        .then(|| worker.solve(&grid.centre(cell), &state.witnesses[w as usize]))
                        .flatten()
                        .map_or(0, |f| (f.label as u8).min(state.labels[cell]));
                    (cell, label)
                })
                .collect()
        })
        .collect();
    let mut centres = state.labels.clone();
    for (cell, label) in solved.into_iter().flatten() {
        centres[cell] = label;
    }
    centres
}

/// The error estimate of a labelled measure: half the measure of the cells of at least `label`
/// that share a face with a cell below it (the boundary cells, which the set covers in part).
pub(crate) fn boundary_error(grid: &VoxelGrid, labels: &[u8], label: Label) -> f64 {
    let mut nb = Vec::new();
    let mut count = 0usize;
    for cell in 0..grid.len() {
        if labels[cell] < label as u8 {
            continue;
        }
        grid.neighbours(cell, &mut nb);
        if nb.iter().any(|&m| labels[m] < label as u8) {
            count += 1;
        }
    }
    0.5 * count as f64 * grid.cell_measure()
}
