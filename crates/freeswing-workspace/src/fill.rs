//! Filling a grid: rounds of quasi-random samples, each followed by targeted solves at the
//! unreached neighbours of reached cells, until the volume settles.

use crate::WorkspaceError;
use crate::grid::VoxelGrid;
use crate::halton::Halton;
use crate::label::Label;
use crate::rests::{Found, Source, Worker};
use crate::shard::Shard;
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
    fn offer(&mut self, cell: usize, label: Label, q: Vec<f64>) -> bool {
        let label = label as u8;
        if label <= self.labels[cell] {
            return false;
        }
        self.labels[cell] = label;
        let w = self.witness[cell];
        if w == u32::MAX {
            self.witness[cell] = u32::try_from(self.witnesses.len()).unwrap_or(u32::MAX - 1);
            self.witnesses.push(q);
        } else {
            self.witnesses[w as usize] = q;
        }
        true
    }

    fn measure(&self, grid: &VoxelGrid, label: Label) -> f64 {
        self.labels.iter().filter(|&&b| b == label as u8).count() as f64 * grid.cell_measure()
    }
}

/// A rest a sample put in a cell, named by where it comes from: the sample's index in the
/// sequence and the rest's place among that sample's rests. The records of a shard of a fill
/// ([`crate::WorkspacePart`]) are these; the witness itself is drawn again from them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Record {
    /// The cell (index into the grid, x fastest).
    pub cell: usize,
    /// The rest's label.
    pub label: Label,
    /// The sample's index in the sequence (from 0, over all rounds).
    pub sample: u64,
    /// The rest's place among the sample's rests (from 0).
    pub rest: u32,
}

/// The samples of round `round`: `(start, end)` index ranges of CHUNK samples, numbered by
/// their place in the round (what a shard picks from).
fn round_chunks(plan: &FillPlan, round: usize) -> Vec<(u64, u64)> {
    let start = (round * plan.samples_per_round) as u64;
    let end = start + plan.samples_per_round as u64;
    (start..end)
        .step_by(CHUNK)
        .map(|a| (a, (a + CHUNK as u64).min(end)))
        .collect()
}

/// Every rest of the samples of `chunks` whose cell's `floor` label it betters, per chunk in
/// sample order, each with its sample index and its place among that sample's rests.
fn sample_chunks(
    source: &dyn Source,
    grid: &VoxelGrid,
    halton: &Halton,
    chunks: &[(u64, u64)],
    floor: &[u8],
) -> Result<Vec<Vec<(Record, Found)>>, WorkspaceError> {
    chunks
        .par_iter()
        .map(|&(a, b)| {
            let mut worker = source.worker();
            let mut out = Vec::new();
            let mut best = Vec::new();
            let mut failed = None;
            let mut sample = a;
            halton.for_range(a, b, |u| {
                if failed.is_some() {
                    return;
                }
                out.clear();
                if let Err(e) = worker.sample(u, &mut out) {
                    failed = Some(e);
                    return;
                }
                for (rest, f) in out.drain(..).enumerate() {
                    if let Some(cell) = grid.cell_of(&f.tip)
                        && (f.label as u8) > floor[cell]
                    {
                        let record = Record {
                            cell,
                            label: f.label,
                            sample,
                            rest: u32::try_from(rest).unwrap_or(u32::MAX),
                        };
                        best.push((record, f));
                    }
                }
                sample += 1;
            });
            match failed {
                Some(e) => Err(e.into()),
                None => Ok(best),
            }
        })
        .collect()
}

/// Fills `grid` from `source`: see the crate docs for the method. `progress(round, rounds)`,
/// at each round's start and end and before each batch of samples and pass of solves: a caller
/// may unwind from it to stop the fill, which holds no state an unwinding leaves broken.
pub(crate) fn fill(
    source: &dyn Source,
    grid: &VoxelGrid,
    plan: &FillPlan,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Filled, WorkspaceError> {
    let halton = Halton::new(source.dims(), plan.seed);
    rounds(source, grid, plan, progress, &mut |round, state| {
        // This round's stretch of the sequence, in chunks, a batch of chunks at a time (so
        // that memory holds one batch's rests, not the round's).
        for batch in round_chunks(plan, round).chunks(BATCH) {
            progress(round, plan.max_rounds);
            for chunk in sample_chunks(source, grid, &halton, batch, &state.labels)? {
                for (r, f) in chunk {
                    state.offer(r.cell, f.label, f.q);
                }
            }
        }
        Ok(())
    })
}

/// The records of part `shard` of a fill: per round, for every cell its samples (the chunks
/// `c` of the round with `c mod N = I - 1`) put a better rest in than in the rounds before, the
/// best of the round (highest label, then earliest sample and rest). Every round of the plan is
/// sampled: where the fill stops depends on all parts together.
pub(crate) fn fill_part(
    source: &dyn Source,
    grid: &VoxelGrid,
    plan: &FillPlan,
    shard: Shard,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Vec<Record>>, WorkspaceError> {
    let halton = Halton::new(source.dims(), plan.seed);
    let mut floor = vec![0u8; grid.len()];
    let mut slot = vec![u32::MAX; grid.len()];
    let mut out = Vec::with_capacity(plan.max_rounds);
    for round in 0..plan.max_rounds {
        progress(round, plan.max_rounds);
        let mine: Vec<(u64, u64)> = round_chunks(plan, round)
            .into_iter()
            .enumerate()
            .filter(|(c, _)| shard.owns(*c))
            .map(|(_, r)| r)
            .collect();
        let mut records: Vec<Record> = Vec::new();
        for batch in mine.chunks(BATCH) {
            progress(round, plan.max_rounds);
            for chunk in sample_chunks(source, grid, &halton, batch, &floor)? {
                for (record, _) in chunk {
                    let cell = record.cell;
                    if (record.label as u8) <= floor[cell] {
                        continue;
                    }
                    floor[cell] = record.label as u8;
                    match slot[cell] {
                        u32::MAX => {
                            slot[cell] = u32::try_from(records.len()).unwrap_or(u32::MAX - 1);
                            records.push(record);
                        }
                        s => records[s as usize] = record,
                    }
                }
            }
        }
        for r in &records {
            slot[r.cell] = u32::MAX;
        }
        records.sort_by_key(|r| r.cell);
        out.push(records);
    }
    progress(plan.max_rounds, plan.max_rounds);
    Ok(out)
}

/// Fills `grid` from the records of every part of a sharded fill (`parts[p][round]`, as
/// [`fill_part`] made them): each round takes, per cell, the best record of all parts, draws its
/// rest again from the sample it names, and goes on as [`fill`] does (targeted solves, measures,
/// the stopping rule), so that the result is [`fill`]'s exactly. A record that does not name a
/// rest of its sample in its cell with its label is an error: the parts come from another arm,
/// options or version.
pub(crate) fn fill_from_parts(
    source: &dyn Source,
    grid: &VoxelGrid,
    plan: &FillPlan,
    parts: &[(Shard, &[Vec<Record>])],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Filled, WorkspaceError> {
    let halton = Halton::new(source.dims(), plan.seed);
    for (shard, rounds) in parts {
        if rounds.len() != plan.max_rounds {
            return Err(part_error(
                *shard,
                format!(
                    "{} rounds, the options give {}",
                    rounds.len(),
                    plan.max_rounds
                ),
            ));
        }
    }
    rounds(source, grid, plan, progress, &mut |round, state| {
        let chunks = round_chunks(plan, round);
        let mut all: Vec<Record> = Vec::new();
        for (shard, rounds) in parts {
            for r in &rounds[round] {
                let chunk = r
                    .sample
                    .checked_sub(chunks[0].0)
                    .map(|i| (i / CHUNK as u64) as usize)
                    .filter(|&c| c < chunks.len() && r.sample < chunks[c].1);
                if r.cell >= grid.len() || chunk.is_none_or(|c| !shard.owns(c)) {
                    return Err(part_error(
                        *shard,
                        format!(
                            "round {}: a record (cell {}, sample {}) outside its grid or its share of the \
                             round's samples",
                            round + 1,
                            r.cell,
                            r.sample
                        ),
                    ));
                }
                all.push(*r);
            }
        }
        // Per cell, the best: highest label, then earliest sample and rest.
        all.sort_by_key(|r| (r.cell, std::cmp::Reverse(r.label as u8), r.sample, r.rest));
        all.dedup_by_key(|r| r.cell);
        all.retain(|r| (r.label as u8) > state.labels[r.cell]);
        let drawn: Vec<Vec<Found>> = all
            .par_chunks(256)
            .map(|chunk| {
                let mut worker = source.worker();
                let mut out = Vec::new();
                chunk
                    .iter()
                    .map(|r| {
                        let mut failed = None;
                        halton.for_range(r.sample, r.sample + 1, |u| {
                            out.clear();
                            failed = worker.sample(u, &mut out).err();
                        });
                        if let Some(e) = failed {
                            return Err(e.into());
                        }
                        match out.get(r.rest as usize) {
                            Some(f)
                                if f.label == r.label && grid.cell_of(&f.tip) == Some(r.cell) =>
                            {
                                Ok(f.clone())
                            }
                            _ => Err(WorkspaceError::Option {
                                field: "parts",
                                problem: format!(
                                    "sample {} has no {} rest {} in cell {}: the parts come from \
                                     another arm, other options or another version",
                                    r.sample,
                                    r.label.as_str(),
                                    r.rest,
                                    r.cell
                                ),
                            }),
                        }
                    })
                    .collect::<Result<Vec<Found>, WorkspaceError>>()
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (r, f) in all.iter().zip(drawn.into_iter().flatten()) {
            state.offer(r.cell, f.label, f.q);
        }
        Ok(())
    })
}

fn part_error(shard: Shard, problem: String) -> WorkspaceError {
    WorkspaceError::Option {
        field: "parts",
        problem: format!("part {}/{}: {problem}", shard.index(), shard.count()),
    }
}

/// The rounds of a fill, each `sample(round, state)` followed by the targeted solves, until the
/// measures settle; then the centre labels.
fn rounds(
    source: &dyn Source,
    grid: &VoxelGrid,
    plan: &FillPlan,
    progress: &(dyn Fn(usize, usize) + Sync),
    sample: &mut dyn FnMut(usize, &mut State) -> Result<(), WorkspaceError>,
) -> Result<Filled, WorkspaceError> {
    let mut filling = Filling::new(grid);
    for round in 0..plan.max_rounds {
        progress(round, plan.max_rounds);
        sample(round, &mut filling.state)?;
        if filling.close_round(source, grid, plan, &|| progress(round, plan.max_rounds)) {
            break;
        }
    }
    progress(plan.max_rounds, plan.max_rounds);
    Ok(filling.finish(source, grid))
}

/// One fill in progress: its state and rounds, so that several fills can take their rounds in
/// step ([`fill_sweep`]).
struct Filling {
    state: State,
    rounds: Vec<Round>,
    samples: u64,
    solves: u64,
    solved: u64,
    converged: bool,
}

impl Filling {
    fn new(grid: &VoxelGrid) -> Filling {
        Filling {
            state: State {
                labels: vec![0; grid.len()],
                witness: vec![u32::MAX; grid.len()],
                witnesses: Vec::new(),
            },
            rounds: Vec::new(),
            samples: 0,
            solves: 0,
            solved: 0,
            converged: false,
        }
    }

    /// Ends a round whose samples were offered: the targeted solves, the measures, and whether
    /// they settled (the fill is then converged and takes no more rounds).
    fn close_round(
        &mut self,
        source: &dyn Source,
        grid: &VoxelGrid,
        plan: &FillPlan,
        tick: &dyn Fn(),
    ) -> bool {
        self.samples += plan.samples_per_round as u64;
        if plan.refine {
            let (tried, better) = refine(source, grid, &mut self.state, tick);
            self.solves += tried;
            self.solved += better;
        }
        let r = Round {
            samples: self.samples,
            solves: self.solves,
            solved: self.solved,
            stable: self.state.measure(grid, Label::Stable),
            neutral: self.state.measure(grid, Label::Neutral),
            unstable: self.state.measure(grid, Label::Unstable),
        };
        let settled = self.rounds.last().is_some_and(|p: &Round| {
            let change = |a: f64, b: f64| (a - b).abs() <= plan.tolerance * a.max(b);
            let reached = |x: &Round| x.stable + x.neutral + x.unstable;
            change(p.stable, r.stable) && change(reached(p), reached(&r))
        });
        self.rounds.push(r);
        self.converged = settled;
        settled
    }

    /// The filled grid, its centre labels found.
    fn finish(self, source: &dyn Source, grid: &VoxelGrid) -> Filled {
        let centres = centre_labels(source, grid, &self.state);
        Filled {
            centres,
            labels: self.state.labels,
            rounds: self.rounds,
            converged: self.converged,
        }
    }
}

/// What samples several fills at once: one draw of the sequence gives a configuration for each
/// of them ([`fill_sweep`]).
pub(crate) trait SweepSource: Sync {
    /// Dimensions of the sample cube.
    fn dims(&self) -> usize;
    /// A per-thread sampler.
    fn sampler(&self) -> Box<dyn SweepSampler + '_>;
}

/// A per-thread sampler of a [`SweepSource`].
pub(crate) trait SweepSampler {
    /// The configuration `u` draws (in the unit cube), and its tip in each fill: `tips[f]` for
    /// fill `f` (`None` where it has none).
    fn sample(
        &mut self,
        u: &[f64],
        tips: &mut Vec<Option<[f64; 3]>>,
    ) -> Result<Vec<f64>, freeswing_model::ModelError>;
}

/// Fills `grid` once per source of `sources` (each a healthy arm: its reached cells labelled
/// [`Label::Stable`]) with the rounds in step and the samples shared: each round's draws of
/// `shared`'s sequence give every fill still taking rounds its configuration and tip at once, and
/// then each fill takes its own targeted solves from its own `source` and stops when its measures
/// settle, as [`fill`] does. Deterministic for a seed, as [`fill`] is. `progress(round, rounds)`.
pub(crate) fn fill_sweep(
    shared: &dyn SweepSource,
    sources: &[&dyn Source],
    grid: &VoxelGrid,
    plan: &FillPlan,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Filled>, WorkspaceError> {
    let halton = Halton::new(shared.dims(), plan.seed);
    let count = sources.len();
    let mut fills: Vec<Filling> = (0..count).map(|_| Filling::new(grid)).collect();
    let mut active: Vec<bool> = vec![true; count];
    for round in 0..plan.max_rounds {
        if !active.iter().any(|a| *a) {
            break;
        }
        for batch in round_chunks(plan, round).chunks(BATCH) {
            progress(round, plan.max_rounds);
            // Per chunk, the configurations that reached an unreached cell of some fill, and
            // those offers (fill, cell, configuration), the first of each fill and cell only.
            type Offers = (Vec<Vec<f64>>, Vec<(usize, usize, usize)>);
            let offers: Vec<Result<Offers, WorkspaceError>> = batch
                .par_iter()
                .map_init(
                    || shared.sampler(),
                    |sampler, &(a, b)| {
                        let mut tips = Vec::with_capacity(count);
                        let mut configurations = Vec::new();
                        let mut out = Vec::new();
                        let mut failed = None;
                        halton.for_range(a, b, |u| {
                            if failed.is_some() {
                                return;
                            }
                            tips.clear();
                            let q = match sampler.sample(u, &mut tips) {
                                Ok(q) => q,
                                Err(e) => {
                                    failed = Some(e);
                                    return;
                                }
                            };
                            let mut used = false;
                            for (f, tip) in tips.iter().enumerate() {
                                if !active[f] {
                                    continue;
                                }
                                if let Some(cell) = tip.and_then(|t| grid.cell_of(&t))
                                    && fills[f].state.labels[cell] < Label::Stable as u8
                                {
                                    out.push((f, cell, configurations.len()));
                                    used = true;
                                }
                            }
                            if used {
                                configurations.push(q);
                            }
                        });
                        out.sort_unstable();
                        out.dedup_by_key(|o| (o.0, o.1));
                        match failed {
                            Some(e) => Err(e.into()),
                            None => Ok((configurations, out)),
                        }
                    },
                )
                .collect();
            for chunk in offers {
                let (configurations, out) = chunk?;
                for (f, cell, i) in out {
                    fills[f]
                        .state
                        .offer(cell, Label::Stable, configurations[i].clone());
                }
            }
        }
        for (f, filling) in fills.iter_mut().enumerate() {
            if active[f]
                && filling.close_round(sources[f], grid, plan, &|| progress(round, plan.max_rounds))
            {
                active[f] = false;
            }
        }
    }
    progress(plan.max_rounds, plan.max_rounds);
    Ok(fills
        .into_iter()
        .zip(sources)
        .map(|(filling, source)| filling.finish(*source, grid))
        .collect())
}

/// Targeted solves in passes: every cell with a better-labelled face neighbour is solved for
/// from that neighbour's witness (the first in neighbour order with the best label), once per
/// pass and neighbour label; a pass ends when none improves. Returns (tried, improved).
fn refine(source: &dyn Source, grid: &VoxelGrid, state: &mut State, tick: &dyn Fn()) -> (u64, u64) {
    let mut tried_at = vec![0u8; grid.len()];
    let (mut tried, mut improved) = (0u64, 0u64);
    let mut nb = Vec::new();
    // The first pass looks at every cell; later ones at the neighbours of the cells the pass
    // before improved.
    let mut candidates: Vec<usize> = (0..grid.len()).collect();
    let mut marked = vec![false; grid.len()];
    for _ in 0..MAX_PASSES {
        tick();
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
                && state.offer(cell, f.label, f.q)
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
