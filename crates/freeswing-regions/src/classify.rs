//! Regions between the traced curves, labelled with their solution counts (the paper's Figure 9).
//!
//! The boundary curves of a trace (folds, and with limits in force the joint-limit, stop,
//! stop-limit and release curves), in the slice plane's coordinates, cut the plane into faces
//! ([`crate::arrangement`]); inside each bounded face the number of rest configurations (free
//! and on a stop) is constant. Each face is counted at its sample point by the [`PointSolver`]: the polynomial
//! method where it applies (certified), otherwise the numeric solver made trustworthy: many
//! seeded starts, plus the continuation of every solution of each neighbouring face into this one
//! (a solution deforms continuously across a curve that is not a true boundary), plus a second
//! sample point in the face that must give the same count. The evidence is reported with the
//! count; a face whose evidence disagrees is marked uncertain.
//!
//! The steps: [`project`] the curves, [`faces_without_slivers`], [`count_at_samples`],
//! [`confirm`] each count, [`merge`] equal neighbours on request, and [`in_reading_order`].

use crate::arrangement::{
    Face, P2, faces, inside, point_segment_distance, point_segment_distance_squared, signed_area,
};
use crate::error::RegionsError;
use freeswing_gravity::{FailureWorkspace, Stability};
use freeswing_model::{Chain, Failure, JacobianRows, Level, RestKind, Vec3};
use freeswing_rests::{Method, MethodChoice, PointSolver, Reach};
use freeswing_rests::{Segment, SolveOptions, continue_solution, continue_stop_rest};
use freeswing_trace::{CurveKind, Plane, ProgressFn, Trace};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Choices for the classification.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionOptions {
    /// The kinds of curves that bound regions (by default [`CurveKind::COUNT_BOUNDARIES`]:
    /// folds, and with limits in force joint-limit, stop, stop-limit and release curves; the
    /// numbers of rests change only across them).
    pub kinds: Vec<CurveKind>,
    /// Numeric solver starts per sample point.
    pub starts: usize,
    /// Seed of the numeric solver.
    pub seed: u64,
    /// Merge neighbouring regions with equal counts.
    pub merge_equal: bool,
    /// The most regions to count: more is refused before any counting, as a sign of curves
    /// that wander (each region costs two solves).
    pub max_regions: usize,
}

impl RegionOptions {
    /// The defaults for `failure`: the curves across which its answer changes bound regions.
    /// For an arm that is not redundant those are [`CurveKind::COUNT_BOUNDARIES`]; for a
    /// redundant one ([`Failure::redundancy`]), whose regions say whether a stable rest reaches
    /// them, the stability curves too, so that each region's answer can be `certain`.
    ///
    /// ```
    /// use freeswing_model::{Failure, embedded};
    /// use freeswing_regions::RegionOptions;
    /// use freeswing_trace::CurveKind;
    /// let arm = embedded::load("paper-spatial")?;
    /// let opts = RegionOptions::for_failure(&Failure::from_number(&arm, 1)?);
    /// assert!(!opts.kinds.contains(&CurveKind::Stability));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn for_failure(failure: &Failure<'_>) -> RegionOptions {
        let mut opts = RegionOptions::default();
        if failure.redundancy() > 0 {
            opts.kinds.push(CurveKind::Stability);
        }
        opts
    }
}

impl Default for RegionOptions {
    fn default() -> Self {
        RegionOptions {
            kinds: CurveKind::COUNT_BOUNDARIES.to_vec(),
            starts: 200,
            seed: 1,
            merge_equal: false,
            max_regions: 2000,
        }
    }
}

fn reach_of(found: &Found) -> Reach {
    reach_from(found.len(), stable_in(found))
}

fn reach_from(all: usize, stable: usize) -> Reach {
    if stable > 0 {
        Reach::Stable
    } else if all > 0 {
        Reach::UnstableOnly
    } else {
        Reach::NoneFound
    }
}

/// How a region's count was established.
#[derive(Clone, Debug, PartialEq)]
pub struct Evidence {
    /// The method that counted.
    pub method: Method,
    /// (all, stable) found at the first sample point by the method alone.
    pub at_sample: (usize, usize),
    /// (all, stable) at the second sample point (for the numeric method: starts and
    /// continuation from the first).
    pub at_second_sample: (usize, usize),
    /// (all, stable) at more points spread over the region (2 to 8, more for a large or long
    /// one), where its counts are certified (isolated rests, the polynomial method, homotopy or
    /// the interval search; none otherwise): a region is `certain` (and `stable_certain`) only
    /// when every one agrees, so that a curve the trace missed inside it shows.
    pub spread: Vec<(usize, usize)>,
    /// Solutions added at the first sample by continuation from neighbouring regions.
    pub continued: usize,
    /// Numeric starts per sample (0 for the polynomial method and homotopy).
    pub starts: usize,
    /// Both samples' solution sets complete and certified (the polynomial method; homotopy when
    /// every path at both ended and every real solution was certified; never the numeric
    /// solver).
    pub complete: bool,
}

/// One labelled region.
#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    /// `a`, `b`, ... in reading order of the sample points (top row first, left to right).
    pub label: String,
    /// All zero-torque configurations.
    pub all: usize,
    /// Stable ones.
    pub stable: usize,
    /// Neutral ones (no restoring torque to first order: an axis along gravity, for example).
    pub neutral: usize,
    /// Rests on a stop of the failed joint (all stable, counted in `all` and `stable`).
    pub on_stop: usize,
    /// The dimension of the family the rests at the sample belong to (0: isolated, and the
    /// counts are counts; otherwise they are samples, and [`Region::reach`] is the answer).
    pub family_dimension: usize,
    /// Whether the region is reachable with a stable rest, only with unstable ones, or with none
    /// found, at its sample.
    pub reach: Reach,
    /// A configuration reaching the sample: a stable one when there is one.
    pub witness: Option<Vec<f64>>,
    /// Area in the slice (m^2).
    pub area: f64,
    /// The sample point in the base frame.
    pub sample: [f64; 3],
    /// The sample point in slice coordinates.
    pub sample_2d: [f64; 2],
    /// Whether the evidence agrees on the count of all solutions (for a family: on
    /// reachability, with the stability and neutral curves among the region boundaries).
    pub certain: bool,
    /// Whether the stable count is known for the whole region: the evidence agrees on it and
    /// stability-change curves bound regions (by default they do not, and one may cross the
    /// region; for a family, as `certain`).
    pub stable_certain: bool,
    /// The evidence.
    pub evidence: Evidence,
    /// Indices of neighbouring regions.
    pub neighbours: Vec<usize>,
    /// The region's outer boundary in slice coordinates (counter-clockwise; of a merged
    /// region, its largest piece's).
    pub boundary: Vec<[f64; 2]>,
    /// The region as the faces it is made of: one, or each face merged into it. The region
    /// is their union.
    pub pieces: Vec<Piece>,
}

/// One face of a region: its outer boundary and its holes, in slice coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct Piece {
    /// The outer boundary, counter-clockwise.
    pub boundary: Vec<[f64; 2]>,
    /// The holes' boundaries (the regions inside the face), clockwise.
    pub holes: Vec<Vec<[f64; 2]>>,
}

impl Piece {
    /// Whether the slice point `c` lies in the face: inside its boundary and in none of its
    /// holes.
    pub fn holds(&self, c: [f64; 2]) -> bool {
        inside(&self.boundary, c) && !self.holes.iter().any(|h| inside(h, c))
    }
}

/// All regions of a trace.
#[derive(Clone, Debug, PartialEq)]
pub struct Regions {
    /// The regions, in label order.
    pub regions: Vec<Region>,
    /// Pairs of neighbouring regions with equal counts (their common curves are not
    /// multiplicity boundaries, like the paper's f/i and k/m).
    pub equal_neighbours: Vec<(String, String)>,
    /// The slice plane (spatial arms): slice coordinates `(u, v)` are the point
    /// [`Plane::lift`] gives.
    pub plane: Option<Plane>,
}

impl Regions {
    /// The region holding the task-space point `point` (x, y for a planar arm; x, y, z in the
    /// slice plane for a spatial one), or `None` outside every region. Refused: a point with the
    /// wrong number of coordinates or not finite, and a point off the slice plane by more than
    /// `1e-9` of its size (its projection would hold a different answer).
    ///
    /// ```
    /// use freeswing_model::{Failure, embedded};
    /// use freeswing_regions::{RegionOptions, classify};
    /// use freeswing_trace::{TraceOptions, trace};
    /// let arm = embedded::load("paper-planar")?;
    /// let failure = Failure::from_number(&arm, 2)?;
    /// let t = trace(&failure, None, &TraceOptions::default())?;
    /// let r = classify(&failure, &t, &RegionOptions::default())?;
    /// let s = r.regions[0].sample;
    /// assert_eq!(r.locate(&[s[0], s[1]])?.map(|g| &g.label), Some(&r.regions[0].label));
    /// assert!(r.locate(&[1.0]).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn locate(&self, point: &[f64]) -> Result<Option<&Region>, RegionsError> {
        let c = slice_coordinates(self.plane, point)?;
        Ok(self
            .regions
            .iter()
            .find(|g| g.pieces.iter().any(|piece| piece.holds(c))))
    }

    /// The innermost region holding the slice point `p` (regions nest: of those whose outer
    /// boundary encloses `p`, the one enclosing the least area), or `None` outside every region.
    ///
    /// ```
    /// use freeswing_model::{Failure, embedded};
    /// use freeswing_regions::{RegionOptions, classify};
    /// use freeswing_trace::{TraceOptions, trace};
    /// let arm = embedded::load("paper-planar")?;
    /// let failure = Failure::from_number(&arm, 2)?;
    /// let t = trace(&failure, None, &TraceOptions::default())?;
    /// let r = classify(&failure, &t, &RegionOptions::default())?;
    /// let g = r.holding(r.regions[0].sample_2d).unwrap();
    /// assert!(g.area <= r.regions[0].area);
    /// assert!(r.holding([100.0, 100.0]).is_none());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn holding(&self, p: [f64; 2]) -> Option<&Region> {
        self.regions
            .iter()
            .filter(|g| inside(&g.boundary, p))
            .min_by(|a, b| {
                signed_area(&a.boundary)
                    .abs()
                    .total_cmp(&signed_area(&b.boundary).abs())
            })
    }

    /// The distance from the slice point `p` to the nearest region boundary (outer boundaries;
    /// infinite without regions).
    pub fn clearance(&self, p: [f64; 2]) -> f64 {
        self.regions
            .iter()
            .flat_map(|g| {
                let b = &g.boundary;
                (0..b.len()).map(move |k| point_segment_distance(p, b[k], b[(k + 1) % b.len()]))
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// The slice coordinates of the task-space point `point` (x, y for a planar arm, `plane`
/// `None`; x, y, z in `plane` for a spatial one): what [`Regions::locate`] looks up. Refused: a
/// point with the wrong number of coordinates or not finite, and one off the plane by more
/// than `1e-9` of its size.
pub fn slice_coordinates(plane: Option<Plane>, point: &[f64]) -> Result<[f64; 2], RegionsError> {
    if point.iter().any(|v| !v.is_finite()) {
        return Err(RegionsError::BadPoint {
            point: point.to_vec(),
            problem: "a coordinate is not finite",
        });
    }
    let c = match (plane, point) {
        (None, [x, y]) => [*x, *y],
        (Some(pl), [x, y, z]) => {
            let p = Vec3::new(*x, *y, *z);
            let c = pl.project(&p);
            let off = (pl.lift(c) - p).norm();
            if off > 1e-9 * (1.0 + p.norm()) {
                return Err(RegionsError::BadPoint {
                    point: point.to_vec(),
                    problem: "it is off the slice plane",
                });
            }
            c
        }
        (None, _) => {
            return Err(RegionsError::BadPoint {
                point: point.to_vec(),
                problem: "a planar arm's point has two coordinates, x and y",
            });
        }
        (Some(_), _) => {
            return Err(RegionsError::BadPoint {
                point: point.to_vec(),
                problem: "a spatial arm's point has three coordinates, x, y and z",
            });
        }
    };
    Ok(c)
}

/// The map between slice coordinates and task-space points.
#[derive(Clone, Copy, Debug)]
struct Slice {
    plane: Option<Plane>,
    task: JacobianRows,
}

impl Slice {
    fn in_slice(&self, tip: &[f64; 3]) -> P2 {
        match self.plane {
            Some(pl) => pl.project(&Vec3::new(tip[0], tip[1], tip[2])),
            None => [tip[0], tip[1]],
        }
    }
    fn lifted(&self, c: P2) -> Vec<f64> {
        match (self.plane, self.task) {
            (Some(pl), _) => {
                let p = pl.lift(c);
                vec![p.x, p.y, p.z]
            }
            (None, JacobianRows::PlanarXY) => vec![c[0], c[1]],
            (None, _) => vec![c[0], c[1], 0.0],
        }
    }
}

fn label(i: usize) -> String {
    let letters = b"abcdefghijklmnopqrstuvwxyz";
    if i < 26 {
        (letters[i] as char).to_string()
    } else {
        format!("{}{}", label(i / 26 - 1), letters[i % 26] as char)
    }
}

/// The traced curves of the bounding kinds, as polylines in slice coordinates.
/// Lost curve ends closer than this fraction of the reach meet (half the tracer's default tip
/// chord: closer than the tracer resolves).
const LOST_JOIN: f64 = 5e-3;

fn project(trace: &Trace, kinds: &[CurveKind], slice: &Slice, join: f64) -> Vec<(Vec<P2>, bool)> {
    let curves: Vec<&freeswing_trace::Curve> = trace
        .curves
        .iter()
        .filter(|c| kinds.contains(&c.kind))
        .collect();
    let mut lines: Vec<(Vec<P2>, bool)> = curves
        .iter()
        .map(|c| {
            (
                c.points.iter().map(|p| slice.in_slice(&p.tip)).collect(),
                c.closed(),
            )
        })
        .collect();
    join_lost_ends(&curves, &mut lines, join);
    lines
}

/// Curves that end `lost` stop a little short of the special point where they meet (a branch
/// point, where `J` itself is singular, where the failed axis turns parallel to gravity), so
/// their faces would not close. Lost ends within `join` of one another (single linkage) are
/// taken to meet: each is extended to their centroid, the estimate of the special point. A lost
/// end with no other nearby is left as it is.
fn join_lost_ends(curves: &[&freeswing_trace::Curve], lines: &mut [(Vec<P2>, bool)], join: f64) {
    use freeswing_trace::CurveStatus;
    // (line, which end: 0 first, 1 last)
    let ends: Vec<(usize, usize)> = curves
        .iter()
        .enumerate()
        .filter(|(i, _)| !lines[*i].0.is_empty())
        .flat_map(|(i, c)| {
            (0..2)
                .filter(move |&e| c.ends[e] == CurveStatus::Lost)
                .map(move |e| (i, e))
        })
        .collect();
    let at = |lines: &[(Vec<P2>, bool)], (i, e): (usize, usize)| -> P2 {
        let l = &lines[i].0;
        if e == 0 { l[0] } else { l[l.len() - 1] }
    };
    let mut cluster: Vec<usize> = (0..ends.len()).collect();
    let root = |cluster: &mut Vec<usize>, mut x: usize| {
        while cluster[x] != x {
            cluster[x] = cluster[cluster[x]];
            x = cluster[x];
        }
        x
    };
    for a in 0..ends.len() {
        for b in a + 1..ends.len() {
            let (pa, pb) = (at(lines, ends[a]), at(lines, ends[b]));
            let (dx, dy) = (pa[0] - pb[0], pa[1] - pb[1]);
            if dx * dx + dy * dy <= join * join {
                let (ra, rb) = (root(&mut cluster, a), root(&mut cluster, b));
                cluster[ra] = rb;
            }
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for a in 0..ends.len() {
        let r = root(&mut cluster, a);
        groups.entry(r).or_default().push(a);
    }
    for members in groups.values().filter(|m| m.len() >= 2) {
        let n = members.len() as f64;
        let centre = members.iter().fold([0.0, 0.0], |acc, &a| {
            let p = at(lines, ends[a]);
            [acc[0] + p[0] / n, acc[1] + p[1] / n]
        });
        for &a in members {
            let (i, e) = ends[a];
            if e == 0 {
                lines[i].0.insert(0, centre);
            } else {
                lines[i].0.push(centre);
            }
        }
    }
}

/// The faces of the arrangement with slivers dropped and their neighbours joined across them.
///
/// Two traces of one task-space curve (different configuration branches over the same arc, like
/// the paper's f/i arcs) are polylines whose chords differ by up to about L^2 / 8R: vertices are
/// snapped within `snap`, and faces thinner than that (slivers between coincident traces) are
/// dropped.
fn faces_without_slivers(
    polylines: &[(Vec<P2>, bool)],
    snap: f64,
) -> Result<Vec<Face>, RegionsError> {
    let all_faces = faces(polylines, snap)?;
    let sliver = |f: &Face| f.clearance < 2.0 * snap || f.area < (20.0 * snap).powi(2);
    let keep: Vec<usize> = (0..all_faces.len())
        .filter(|&i| !sliver(&all_faces[i]))
        .collect();
    let new_index: HashMap<usize, usize> = keep.iter().enumerate().map(|(n, &o)| (o, n)).collect();
    Ok(keep
        .iter()
        .map(|&o| {
            let mut f = all_faces[o].clone();
            // Neighbours, through any chain of dropped slivers.
            let mut seen = vec![false; all_faces.len()];
            let mut stack = all_faces[o].neighbours.clone();
            let mut nb = Vec::new();
            seen[o] = true;
            while let Some(x) = stack.pop() {
                if seen[x] {
                    continue;
                }
                seen[x] = true;
                match new_index.get(&x) {
                    Some(&n) => nb.push(n),
                    None => stack.extend(all_faces[x].neighbours.iter().copied()),
                }
            }
            nb.sort_unstable();
            nb.dedup();
            f.neighbours = nb;
            f
        })
        .collect())
}

/// Interior points of a face on a 40 x 40 grid over its bounding box, each with its squared
/// clearance (distance to the nearest edge).
fn interior_points(boundary: &[P2], holes: &[Vec<P2>]) -> Vec<(P2, f64)> {
    let inside_face = |p: P2| inside(boundary, p) && !holes.iter().any(|h| inside(h, p));
    let edges: Vec<(P2, P2)> = std::iter::once(boundary)
        .chain(holes.iter().map(|h| h.as_slice()))
        .flat_map(|poly| (0..poly.len()).map(move |i| (poly[i], poly[(i + 1) % poly.len()])))
        .collect();
    // The squared clearance: the candidates are compared, never measured.
    let clear = |p: P2| {
        edges
            .iter()
            .map(|(a, b)| point_segment_distance_squared(p, *a, *b))
            .fold(f64::INFINITY, f64::min)
    };
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in boundary {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let mut candidates: Vec<(P2, f64)> = Vec::new();
    for i in 0..40 {
        for j in 0..40 {
            let p = [
                lo[0] + (i as f64 + 0.5) * (hi[0] - lo[0]) / 40.0,
                lo[1] + (j as f64 + 0.5) * (hi[1] - lo[1]) / 40.0,
            ];
            if inside_face(p) {
                candidates.push((p, clear(p)));
            }
        }
    }
    candidates
}

/// The clear ones of `points` (squared clearance at least a quarter of the clearest's).
fn clearest_quarter(mut points: Vec<(P2, f64)>) -> Vec<(P2, f64)> {
    let clearest = points.iter().map(|c| c.1).fold(0.0, f64::max);
    points.retain(|c| c.1 > 0.0 && c.1 >= 0.25 * clearest);
    points
}

/// A second interior point of a face, far from its edges and from the first sample: of the
/// clear points (away from the first sample by three quarters of its clearance), the farthest
/// from it. A face that wrongly joins two regions (a boundary the trace or the arrangement lost)
/// then shows it more often, its two samples in different parts disagreeing.
fn second_of(mut away: Vec<(P2, f64)>, first: P2, clearance: f64) -> P2 {
    let near = 0.75 * clearance;
    let d2 = |p: P2| (p[0] - first[0]) * (p[0] - first[0]) + (p[1] - first[1]) * (p[1] - first[1]);
    away.retain(|c| d2(c.0) >= near * near);
    clearest_quarter(away)
        .into_iter()
        .max_by(|a, b| d2(a.0).total_cmp(&d2(b.0)))
        .map_or(first, |c| c.0)
}

/// More interior points of a face, spread over it: each the clear point farthest from those
/// taken so far (`taken`: the two samples), `count` of them. They are where a curve the trace
/// missed would show inside a face: a count there that differs from the samples'.
fn spread_samples(interior: Vec<(P2, f64)>, taken: &[P2], count: usize) -> Vec<P2> {
    let candidates = clearest_quarter(interior);
    let mut chosen: Vec<P2> = taken.to_vec();
    let mut out = Vec::with_capacity(count);
    let d2 = |a: P2, b: P2| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
    for _ in 0..count {
        let far = candidates
            .iter()
            .map(|c| {
                (
                    c.0,
                    chosen
                        .iter()
                        .map(|&t| d2(c.0, t))
                        .fold(f64::INFINITY, f64::min),
                )
            })
            .filter(|c| c.1 > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((p, _)) = far else {
            break;
        };
        chosen.push(p);
        out.push(p);
    }
    out
}

/// How many spread samples a face gets: more for a large or long one (its area over that of
/// the disc of its clearance), from 2 to 8.
fn spread_count(area: f64, clearance: f64) -> usize {
    let disc = std::f64::consts::PI * clearance * clearance;
    if disc > 0.0 {
        ((2.0 * area / disc).ceil() as usize).clamp(2, 8)
    } else {
        2
    }
}

/// A configuration with its stability and how it rests: what the passes carry between faces.
type Found = Vec<(Vec<f64>, Stability, RestKind)>;

fn stable_in(found: &Found) -> usize {
    found.iter().filter(|s| s.1 == Stability::Stable).count()
}

/// The solutions at a point by the solver's method, folds repeated by their multiplicity, and the
/// dimension of the family they belong to (0: isolated).
/// The solutions at one sample point, the largest family dimension among them, and whether the
/// method showed them complete.
#[derive(Clone, Debug)]
struct Sampled {
    found: Found,
    dimension: usize,
    complete: bool,
}

fn solutions_at(solver: &PointSolver<'_>, p: &[f64], seed: u64) -> Result<Sampled, RegionsError> {
    let s = solver.solve_with_seed(p, seed)?;
    Ok(Sampled {
        dimension: s.family_dimension,
        complete: s.complete,
        found: s
            .rests
            .into_iter()
            .flat_map(|r| std::iter::repeat_n((r.q, r.stability, r.rest), r.multiplicity))
            .collect(),
    })
}

/// Pass 1: the solutions at each face's sample by the method alone, with their family
/// dimensions.
fn count_at_samples(
    solver: &PointSolver<'_>,
    fs: &[Face],
    slice: &Slice,
    seed: u64,
    done: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Sampled>, RegionsError> {
    // Faces are independent (each its own seed): in parallel, gathered in order.
    let count = AtomicUsize::new(0);
    fs.par_iter()
        .enumerate()
        .map(|(i, f)| {
            done(count.fetch_add(1, Ordering::Relaxed));
            solutions_at(solver, &slice.lifted(f.sample), seed.wrapping_add(i as u64))
        })
        .collect()
}

/// The configurations of `from_sols` continued from `from` to `to`, those not yet in `into`
/// added with their stability; returns how many were added.
fn continue_into(
    failure: &Failure<'_>,
    ws: &mut FailureWorkspace<'_>,
    from_sols: &Found,
    segment: &Segment<'_>,
    into: &mut Found,
) -> Result<usize, RegionsError> {
    let chain: &Chain = failure.chain();
    let mut added = 0;
    for (q, _, rest) in from_sols {
        let continued = match rest {
            RestKind::Free => continue_solution(failure, Level::Free, q, segment)?,
            stop => continue_stop_rest(failure, *stop, q, segment)?,
        };
        if let Some(qc) = continued
            && !into
                .iter()
                .any(|(s, _, r)| r == rest && chain.same_configuration(s, &qc, 1e-6))
        {
            ws.update(&qc)?;
            let stability = if rest.is_stop() {
                Stability::Stable
            } else {
                ws.stability().stability
            };
            into.push((qc, stability, *rest));
            added += 1;
        }
    }
    Ok(added)
}

/// Pass 2: each face's count confirmed. The polynomial method counts a second sample; the numeric
/// method adds the neighbours' solutions continued into the face, then counts a second sample by
/// starts plus continuation from the first.
fn confirm(
    solver: &PointSolver<'_>,
    fs: &[Face],
    first: &[Sampled],
    slice: &Slice,
    opts: &RegionOptions,
    done: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Region>, RegionsError> {
    let failure = solver.failure();
    let count = AtomicUsize::new(0);
    let faces = Faces { fs, first, slice };
    // Faces are independent (each its own seeds; continuation reads the neighbours' first
    // solutions only): in parallel, one workspace per worker, gathered in order.
    (0..fs.len())
        .into_par_iter()
        .map_init(
            || FailureWorkspace::new(failure),
            |ws, i| {
                done(count.fetch_add(1, Ordering::Relaxed));
                confirm_face(solver, &faces, i, opts, ws)
            },
        )
        .collect()
}

/// The faces with their first solutions, in slice coordinates: what a face's confirmation reads.
struct Faces<'a> {
    fs: &'a [Face],
    first: &'a [Sampled],
    slice: &'a Slice,
}

/// [`confirm`] for face `i`.
fn confirm_face(
    solver: &PointSolver<'_>,
    faces: &Faces<'_>,
    i: usize,
    opts: &RegionOptions,
    ws: &mut FailureWorkspace<'_>,
) -> Result<Region, RegionsError> {
    let Faces { fs, first, slice } = *faces;
    let f = &fs[i];
    let failure = solver.failure();
    let stability_bounds = opts.kinds.contains(&CurveKind::Stability);
    let bounds_stable_reach = stability_bounds && opts.kinds.contains(&CurveKind::Neutral);
    let p = slice.lifted(f.sample);
    // The face's interior points, once: the second sample and the spread ones are drawn from them.
    let interior = interior_points(&f.boundary, &f.holes);
    let s2_flat = second_of(interior.clone(), f.sample, f.clearance);
    let s2 = slice.lifted(s2_flat);
    let Sampled {
        found: mut sols,
        dimension: family_dimension,
        complete: first_complete,
    } = first[i].clone();
    let mut second_complete = false;
    let at_sample = (sols.len(), stable_in(&sols));
    let mut continued = 0;
    let at_second = match solver.planar() {
        Some(pa) => {
            let c = pa.count([s2[0], s2[1]])?;
            (c.all, c.stable)
        }
        // A family's answer is reachability, which the starts at two samples give;
        // continuing every sample of the neighbours' families would only add samples.
        None if family_dimension > 0 => {
            let at2 = solutions_at(solver, &s2, opts.seed.wrapping_add(7919 + i as u64))?.found;
            (at2.len(), stable_in(&at2))
        }
        // Homotopy counts are complete or say they are not: a second sample, no continuation.
        None if matches!(solver.method(), Method::Homotopy | Method::Intervals) => {
            let at2 = solutions_at(solver, &s2, opts.seed.wrapping_add(7919 + i as u64))?;
            second_complete = at2.complete;
            (at2.found.len(), stable_in(&at2.found))
        }
        None => {
            for &nb in &f.neighbours {
                let from = slice.lifted(fs[nb].sample);
                let segment = Segment {
                    from: &from,
                    to: &p,
                    steps: 50,
                };
                continued += continue_into(failure, ws, &first[nb].found, &segment, &mut sols)?;
            }
            let mut at2 = solutions_at(solver, &s2, opts.seed.wrapping_add(7919 + i as u64))?.found;
            let segment = Segment {
                from: &p,
                to: &s2,
                steps: 50,
            };
            continue_into(failure, ws, &sols, &segment, &mut at2)?;
            (at2.len(), stable_in(&at2))
        }
    };
    let method = solver.method();
    let all = sols.len();
    let stable = stable_in(&sols);
    // Where the counts are certified (isolated rests, a complete method), more samples spread
    // over the face: a curve the trace missed shows as a count there that differs.
    let certified_method = matches!(
        method,
        Method::Polynomial | Method::Homotopy | Method::Intervals
    );
    let mut spread = Vec::new();
    let mut spread_complete = true;
    if family_dimension == 0 && certified_method {
        let taken = [f.sample, [s2_flat[0], s2_flat[1]]];
        let points = spread_samples(interior, &taken, spread_count(f.area, f.clearance));
        for (k, q) in points.into_iter().enumerate() {
            let at = slice.lifted(q);
            spread.push(match solver.planar() {
                Some(pa) => {
                    let c = pa.count([at[0], at[1]])?;
                    (c.all, c.stable)
                }
                None => {
                    let seed = opts.seed.wrapping_add(104_729 * (k as u64 + 1) + i as u64);
                    let got = solutions_at(solver, &at, seed)?;
                    spread_complete &= got.complete;
                    (got.found.len(), stable_in(&got.found))
                }
            });
        }
    }
    let spread_all = spread_complete && spread.iter().all(|c| c.0 == all);
    let spread_stable = spread.iter().all(|c| c.1 == stable);
    let neutral = sols.iter().filter(|s| s.1 == Stability::Neutral).count();
    let on_stop = sols.iter().filter(|s| s.2.is_stop()).count();
    let reach = reach_of(&sols);
    let witness = sols
        .iter()
        .find(|s| s.1 == Stability::Stable)
        .or(sols.first())
        .map(|s| s.0.clone());
    // For a family the counts are samples: the evidence is whether both samples agree on
    // reachability, and the answer is one for the whole region only when the curves where
    // the stable rests end (stability, neutral) bound regions. A stable count is one for the
    // whole region only when stability curves bound regions: two samples agreeing do not
    // show that none crosses it.
    let certain = if family_dimension > 0 {
        reach_from(at_second.0, at_second.1) == reach && bounds_stable_reach
    } else {
        at_second.0 == all
            && spread_all
            && match method {
                Method::Polynomial => true,
                // Both samples' counts complete and certified.
                Method::Homotopy | Method::Intervals => first_complete && second_complete,
                Method::Numeric => at_sample.0 + continued == all,
                // A method this classifier does not know certifies nothing here.
                _ => false,
            }
    };
    let stable_certain = if family_dimension > 0 {
        certain
    } else {
        at_second.1 == stable && spread_stable && stability_bounds
    };
    Ok(Region {
        label: String::new(),
        all,
        stable,
        neutral,
        on_stop,
        family_dimension,
        reach,
        witness,
        area: f.area,
        sample: [p[0], p[1], p.get(2).copied().unwrap_or(0.0)],
        sample_2d: f.sample,
        certain,
        stable_certain,
        evidence: Evidence {
            method,
            at_sample,
            at_second_sample: at_second,
            spread,
            continued,
            starts: if method == Method::Numeric {
                opts.starts
            } else {
                0
            },
            complete: match method {
                Method::Polynomial => true,
                Method::Homotopy | Method::Intervals => first_complete && second_complete,
                Method::Numeric => false,
                _ => false,
            },
        },
        neighbours: f.neighbours.clone(),
        boundary: f.boundary.clone(),
        pieces: vec![Piece {
            boundary: f.boundary.clone(),
            holes: f.holes.clone(),
        }],
    })
}

/// The regions relabelled in reading order (rows of a twentieth of the reach, top first, then
/// left to right), neighbour indices following, and the pairs of equal neighbours.
fn in_reading_order(regions: Vec<Region>, reach: f64, plane: Option<Plane>) -> Regions {
    let row = reach / 20.0;
    let mut order: Vec<usize> = (0..regions.len()).collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (regions[a].sample_2d, regions[b].sample_2d);
        let (ra, rb) = ((-pa[1] / row).floor(), (-pb[1] / row).floor());
        ra.total_cmp(&rb).then(pa[0].total_cmp(&pb[0]))
    });
    let mut rank = vec![0; regions.len()];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    let mut sorted: Vec<Region> = order.iter().map(|&i| regions[i].clone()).collect();
    for (r, reg) in sorted.iter_mut().enumerate() {
        reg.label = label(r);
        reg.neighbours = reg.neighbours.iter().map(|&n| rank[n]).collect();
        reg.neighbours.sort_unstable();
    }
    let mut equal = Vec::new();
    for (i, r) in sorted.iter().enumerate() {
        for &n in &r.neighbours {
            if n > i && same_answer(&sorted[n], r) {
                equal.push((r.label.clone(), sorted[n].label.clone()));
            }
        }
    }
    Regions {
        regions: sorted,
        equal_neighbours: equal,
        plane,
    }
}

/// Classifies the regions of `trace`, which must have been made for `failure` (a free-swinging
/// one: region counts are counts of rests at `tau_K = 0`).
pub fn classify(
    failure: &Failure<'_>,
    trace: &Trace,
    opts: &RegionOptions,
) -> Result<Regions, RegionsError> {
    classify_with_progress(failure, trace, opts, &|_, _| {})
}

/// [`classify`], reporting progress: `progress(counts done, counts in all)`, two per region (its
/// sample, then its confirmation).
pub fn classify_with_progress(
    failure: &Failure<'_>,
    trace: &Trace,
    opts: &RegionOptions,
    progress: &ProgressFn<'_>,
) -> Result<Regions, RegionsError> {
    failure.require_pointwise("the region classifier")?;
    if trace.fingerprint != failure.chain().fingerprint() {
        return Err(RegionsError::TraceOfAnotherArm {
            traced: trace.fingerprint,
            arm: failure.chain().fingerprint(),
        });
    }
    if trace.limit_policy != failure.limit_policy() {
        return Err(RegionsError::TraceLimitPolicy {
            traced: trace.limit_policy,
            policy: failure.limit_policy(),
        });
    }
    if trace.failed_joint != failure.joint() || trace.torque_bound != failure.torque_bound() {
        return Err(RegionsError::TraceMismatch {
            traced: trace.failed_joint.number(),
            traced_bound: trace.torque_bound,
            joint: failure.joint().number(),
            bound: failure.torque_bound(),
        });
    }
    if failure.is_partial() {
        return Err(RegionsError::PartialFailure {
            joint: failure.joint().number(),
            bound: failure.torque_bound(),
        });
    }
    if opts.kinds.is_empty() {
        return Err(freeswing_trace::TraceError::BadOption {
            option: "kinds",
            problem: freeswing_model::OptionProblem::Empty {
                needs: "a kind of curve to bound the regions",
            },
        }
        .into());
    }
    let numeric = SolveOptions {
        starts: opts.starts,
        seed: opts.seed,
        // A redundant arm's regions say whether a stable rest reaches them: the first one
        // found answers that.
        until_stable: failure.redundancy() > 0,
        ..SolveOptions::default()
    };
    numeric.validate()?;
    let slice = Slice {
        plane: Plane::check_for(failure, trace.plane)?,
        task: failure.task(),
    };
    let reach = failure.chain().reach().unwrap_or(1.0);
    let polylines = project(trace, &opts.kinds, &slice, LOST_JOIN * reach);
    let fs = faces_without_slivers(&polylines, 2e-4 * reach)?;
    let solver = PointSolver::new(failure, MethodChoice::Automatic, numeric);
    if fs.len() > opts.max_regions {
        return Err(RegionsError::TooManyRegions {
            found: fs.len(),
            max: opts.max_regions,
        });
    }
    let total = 2 * fs.len();
    let first = count_at_samples(&solver, &fs, &slice, opts.seed, &|done| {
        progress(done, total)
    })?;
    let mut regions = confirm(&solver, &fs, &first, &slice, opts, &|done| {
        progress(fs.len() + done, total)
    })?;
    progress(total, total);
    if opts.merge_equal {
        regions = merge(regions);
    }
    Ok(in_reading_order(regions, reach, slice.plane))
}

/// Whether two regions give the same answer: equal counts, or for families the same
/// reachability.
fn same_answer(a: &Region, b: &Region) -> bool {
    if a.family_dimension > 0 || b.family_dimension > 0 {
        a.reach == b.reach
    } else {
        a.all == b.all && a.stable == b.stable
    }
}

/// Merges neighbouring regions with equal counts (union-find); the merged region keeps the
/// sample of its largest part.
fn merge(regions: Vec<Region>) -> Vec<Region> {
    let n = regions.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while p[r] != r {
            r = p[r];
        }
        let mut j = i;
        while p[j] != r {
            let next = p[j];
            p[j] = r;
            j = next;
        }
        r
    }
    for i in 0..n {
        for &j in &regions[i].neighbours {
            if same_answer(&regions[i], &regions[j]) {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                if a != b {
                    parent[a] = b;
                }
            }
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> =
        std::collections::BTreeMap::new();
    for i in 0..n {
        let r = find(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    let root_index: HashMap<usize, usize> =
        groups.keys().enumerate().map(|(k, r)| (*r, k)).collect();
    groups
        .values()
        .map(|members| {
            let largest = members
                .iter()
                .copied()
                .max_by(|&a, &b| regions[a].area.total_cmp(&regions[b].area))
                .unwrap_or(members[0]);
            let mut r = regions[largest].clone();
            r.area = members.iter().map(|&m| regions[m].area).sum();
            r.pieces = members
                .iter()
                .flat_map(|&m| regions[m].pieces.iter().cloned())
                .collect();
            r.certain = members.iter().all(|&m| regions[m].certain);
            r.stable_certain = members.iter().all(|&m| regions[m].stable_certain);
            let mut nb: Vec<usize> = members
                .iter()
                .flat_map(|&m| {
                    regions[m]
                        .neighbours
                        .iter()
                        .map(|&x| root_index[&find(&mut parent.clone(), x)])
                })
                .collect();
            let me = root_index[&find(&mut parent.clone(), largest)];
            nb.retain(|&x| x != me);
            nb.sort_unstable();
            nb.dedup();
            r.neighbours = nb;
            r
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_second_sample_goes_to_the_far_lobe_of_a_face_that_joins_two() {
        // A 2 x 2 square and a 0.6 x 0.6 one joined by a corridor 0.1 wide: a face that should
        // have been two (a boundary lost across the corridor). The first sample is at the big
        // lobe's centre. The clearest candidate away from it is still in the big lobe (about
        // 0.47 clear, on a diagonal; the small lobe's centre 0.3); the farthest of those at
        // least half as clear is in the small lobe, where a second count would show the join.
        let boundary = [
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 0.95],
            [2.5, 0.95],
            [2.5, 0.7],
            [3.1, 0.7],
            [3.1, 1.3],
            [2.5, 1.3],
            [2.5, 1.05],
            [2.0, 1.05],
            [2.0, 2.0],
            [0.0, 2.0],
        ];
        let s = second_of(interior_points(&boundary, &[]), [1.0, 1.0], 1.0);
        assert!(
            s[0] > 2.6 && s[0] < 3.0 && s[1] > 0.8 && s[1] < 1.2,
            "{s:?}"
        );
        // A face wholly within the first sample's neighbourhood keeps the first.
        let tiny = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]];
        assert_eq!(
            second_of(interior_points(&tiny, &[]), [0.05, 0.05], 0.5),
            [0.05, 0.05]
        );
    }
}
