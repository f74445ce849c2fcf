//! The planar arrangement of polylines: every segment intersection (robust to touching and
//! nearly parallel segments by snapping within a tolerance), the planar graph, its faces by
//! half-edge traversal, holes assigned to the faces that contain them, and for every bounded face
//! its area and a sample point far from its edges.

use crate::error::RegionsError;
use rayon::prelude::*;
use std::collections::HashMap;

/// A point in the plane.
pub type P2 = [f64; 2];

/// One bounded face of the arrangement.
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// The outer boundary, counter-clockwise.
    pub boundary: Vec<P2>,
    /// Boundaries of holes (other components inside this face), clockwise.
    pub holes: Vec<Vec<P2>>,
    /// Area (outer minus holes).
    pub area: f64,
    /// A point inside, as far from every edge as a search over the face finds.
    pub sample: P2,
    /// Distance from the sample to the nearest edge.
    pub clearance: f64,
    /// Indices of the faces across each boundary edge (neighbours), without repeats.
    pub neighbours: Vec<usize>,
}

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}
fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn dist(a: P2, b: P2) -> f64 {
    let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
    (dx * dx + dy * dy).sqrt()
}

/// The distance from `p` to the segment `a`-`b` (to `a` when the segment has no length).
pub fn point_segment_distance(p: P2, a: P2, b: P2) -> f64 {
    point_segment_distance_squared(p, a, b).sqrt()
}

/// The squared distance from `p` to the segment `a`-`b`: what searches compare (no square root).
pub(crate) fn point_segment_distance_squared(p: P2, a: P2, b: P2) -> f64 {
    let ab = sub(b, a);
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (dx, dy) = (p[0] - a[0] - t * ab[0], p[1] - a[1] - t * ab[1]);
    dx * dx + dy * dy
}

/// Signed area of a closed polygon (positive counter-clockwise).
pub fn signed_area(poly: &[P2]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| cross(poly[i], poly[(i + 1) % n]))
        .sum::<f64>()
        / 2.0
}

/// Whether `p` is inside the closed polygon (even-odd rule); never for fewer than three vertices.
pub fn inside(poly: &[P2], p: P2) -> bool {
    ring_crossings(poly, p[1]).filter(|&x| p[0] < x).count() % 2 == 1
}

/// The abscissae where the edges of the closed polygon `poly` cross the horizontal line at
/// height `y` (an edge counts when its ends lie on either side, the lower end included): none
/// for fewer than three vertices.
fn ring_crossings(poly: &[P2], y: f64) -> impl Iterator<Item = f64> + '_ {
    let n = if poly.len() < 3 { 0 } else { poly.len() };
    (0..n).filter_map(move |i| {
        let (a, b) = (poly[i], poly[(i + n - 1) % n]);
        ((a[1] > y) != (b[1] > y)).then(|| a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
    })
}

/// The smallest box `(lo, hi)` holding the points (infinite bounds, lo above hi, for none).
fn bounds<'a>(points: impl IntoIterator<Item = &'a P2>) -> (P2, P2) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in points {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    (lo, hi)
}

/// Vertices merged within `tol` through a hash grid.
struct Snapper {
    tol: f64,
    cells: HashMap<(i64, i64), Vec<usize>>,
    points: Vec<P2>,
}

impl Snapper {
    fn key(&self, p: P2) -> (i64, i64) {
        (
            (p[0] / self.tol).floor() as i64,
            (p[1] / self.tol).floor() as i64,
        )
    }
    /// The nearest vertex within `tol` of `p`, or a new one at `p`.
    fn id(&mut self, p: P2) -> usize {
        let (kx, ky) = self.key(p);
        let mut best: Option<(usize, f64)> = None;
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(ids) = self.cells.get(&(kx + dx, ky + dy)) {
                    for &i in ids {
                        let d = dist(self.points[i], p);
                        if d <= self.tol && best.is_none_or(|(_, b)| d < b) {
                            best = Some((i, d));
                        }
                    }
                }
            }
        }
        if let Some((i, _)) = best {
            return i;
        }
        let i = self.points.len();
        self.points.push(p);
        self.cells.entry((kx, ky)).or_default().push(i);
        i
    }
}

/// The largest ratio of coordinate magnitude to snapping tolerance: the vertex hash grid indexes
/// cells by `i64`, and far below this its keys and their neighbours are exact.
const MAX_EXTENT_PER_TOLERANCE: f64 = 1e15;

/// The bounded faces cut out by `polylines` (each closed if its flag is set). `tol` is the
/// snapping distance: intersections and endpoints closer than it are one vertex, and segments
/// that pass within it of a vertex go through it. Refused: a tolerance that is not positive and
/// finite or too small for the coordinates, a point that is not finite.
pub fn faces(polylines: &[(Vec<P2>, bool)], tol: f64) -> Result<Vec<Face>, RegionsError> {
    if !(tol.is_finite() && tol > 0.0) {
        return Err(RegionsError::BadTolerance(tol));
    }
    let mut extent: f64 = 0.0;
    for (i, (pts, _)) in polylines.iter().enumerate() {
        for (j, p) in pts.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(RegionsError::NonFinitePoint {
                    polyline: i,
                    point: j,
                });
            }
            extent = extent.max(p[0].abs()).max(p[1].abs());
        }
    }
    if extent > freeswing_model::MAX_MAGNITUDE {
        return Err(RegionsError::ToleranceTooSmall {
            tolerance: tol,
            extent,
        });
    }
    if extent / tol > MAX_EXTENT_PER_TOLERANCE {
        return Err(RegionsError::ToleranceTooSmall {
            tolerance: tol,
            extent,
        });
    }
    build_faces(polylines, tol)
}

/// The most segments an arrangement takes (after thinning).
pub const MAX_SEGMENTS: usize = 2_000_000;
/// The most segment pairs an arrangement tests for crossings.
pub const MAX_PAIR_TESTS: usize = 100_000_000;
/// The most grid entries the search for coinciding curves makes.
const MAX_COVER_ENTRIES: usize = 20_000_000;

fn build_faces(polylines: &[(Vec<P2>, bool)], tol: f64) -> Result<Vec<Face>, RegionsError> {
    // Segments.
    // Points within the snapping distance of the previous one would be snapped together anyway:
    // dropping them first keeps the work proportional to the geometry, not to how densely a
    // tracer sampled it.
    let thin: Vec<(Vec<P2>, bool)> = polylines
        .iter()
        .map(|(pts, closed)| (thinned(pts, tol), *closed))
        .collect();
    let mut segs: Vec<(P2, P2)> = Vec::new();
    for (pts, closed) in uncovered(&thin, tol) {
        let n = pts.len();
        if n < 2 {
            continue;
        }
        for i in 0..n - 1 {
            segs.push((pts[i], pts[i + 1]));
        }
        if *closed {
            segs.push((pts[n - 1], pts[0]));
        }
    }
    segs.retain(|(a, b)| dist(*a, *b) > 0.0);
    // Snapping moves vertices by up to `tol`, which can make two edges cross where neither has
    // a vertex: the graph is then not planar, and its face cycles run across one another (two
    // faces come out as one, an outside as a hole). Each round intersects the snapped edges
    // again, until Euler's formula says every connected component is planar.
    let mut graph = snapped_graph(&segs, tol)?;
    for _ in 1..SNAP_ROUNDS {
        if graph.planar() {
            break;
        }
        let snapped: Vec<(P2, P2)> = graph
            .edges
            .iter()
            .map(|&(u, v)| (graph.pts[u], graph.pts[v]))
            .collect();
        graph = snapped_graph(&snapped, tol)?;
    }
    if !graph.planar() {
        return Err(RegionsError::NotPlanar {
            rounds: SNAP_ROUNDS,
            tolerance: tol,
        });
    }
    let Graph {
        pts,
        edges,
        cycles,
        face_of,
        component,
    } = graph;
    let he_from = |h: usize| he_from(&edges, h);
    let polys: Vec<Vec<P2>> = cycles
        .iter()
        .map(|c| c.iter().map(|&h| pts[he_from(h)]).collect())
        .collect();
    let areas: Vec<f64> = polys.iter().map(|p| signed_area(p)).collect();
    // Bounded faces: counter-clockwise cycles. Clockwise ones are outer boundaries of connected
    // components: each is a hole of the smallest bounded face containing it.
    let bounded: Vec<usize> = (0..cycles.len())
        .filter(|&c| areas[c] > tol * tol)
        .collect();
    // Each clockwise cycle's host: the smallest bounded face that contains one of its vertices
    // and does not share it. Faces are tried smallest first, each after a bounding-box test, so
    // the first that holds the probe is the host.
    let mut by_area = bounded.clone();
    by_area.sort_by(|&x, &y| areas[x].total_cmp(&areas[y]));
    // Per face in that order: its bounding box and its vertices.
    let boxes: Vec<[f64; 4]> = by_area
        .iter()
        .map(|&f| {
            let (lo, hi) = bounds(&polys[f]);
            [lo[0], hi[0], lo[1], hi[1]]
        })
        .collect();
    let vertices: Vec<std::collections::HashSet<usize>> = by_area
        .iter()
        .map(|&f| cycles[f].iter().map(|&h| he_from(h)).collect())
        .collect();
    // Connected components of the graph (union-find over its edges): a clockwise cycle is a
    // hole only of a face of another component (within one component a face cannot hold its
    // own outer boundary; the point test alone, at a vertex within rounding of an edge, could
    // find it does).
    let component_of = |c: usize| component[he_from(cycles[c][0])];
    let face_components: Vec<usize> = by_area.iter().map(|&f| component_of(f)).collect();
    let hosts: Vec<(usize, usize)> = (0..cycles.len())
        .into_par_iter()
        .filter(|&c| areas[c] < 0.0)
        .filter_map(|c| {
            // A vertex of the component is inside the face that contains the component unless
            // it lies on that face's boundary, which does not happen for disjoint components.
            let probe = polys[c][0];
            let vertex = he_from(cycles[c][0]);
            let own = component_of(c);
            (0..by_area.len())
                .find(|&i| {
                    let b = &boxes[i];
                    face_components[i] != own
                        && probe[0] >= b[0]
                        && probe[0] <= b[1]
                        && probe[1] >= b[2]
                        && probe[1] <= b[3]
                        && !vertices[i].contains(&vertex)
                        && inside(&polys[by_area[i]], probe)
                })
                .map(|i| (by_area[i], c))
        })
        .collect();
    let mut holes: HashMap<usize, Vec<usize>> = HashMap::new();
    for (f, c) in hosts {
        holes.entry(f).or_default().push(c);
    }
    let index_of: HashMap<usize, usize> =
        bounded.iter().enumerate().map(|(i, &c)| (c, i)).collect();
    // Each face's sample point is a search of its own: in parallel, gathered in order.
    Ok(bounded
        .par_iter()
        .map(|&c| {
            let hole_ids = holes.get(&c).cloned().unwrap_or_default();
            let hole_polys: Vec<Vec<P2>> = hole_ids.iter().map(|&h| polys[h].clone()).collect();
            let area = areas[c] + hole_ids.iter().map(|&h| areas[h]).sum::<f64>();
            let mut all_edges: Vec<usize> = cycles[c].clone();
            for &h in &hole_ids {
                all_edges.extend(&cycles[h]);
            }
            let (sample, clearance) = sample_point(&polys[c], &hole_polys);
            let mut neighbours: Vec<usize> = all_edges
                .iter()
                .filter_map(|&h| index_of.get(&face_of[h ^ 1]).copied())
                .filter(|&n| n != index_of[&c])
                .collect();
            neighbours.sort_unstable();
            neighbours.dedup();
            Face {
                boundary: polys[c].clone(),
                holes: hole_polys,
                area,
                sample,
                clearance,
                neighbours,
            }
        })
        .collect())
}

/// How many rounds of intersecting and snapping an arrangement takes at most before it is
/// refused as not planar (see `Graph::planar`): the real arms' slices take up to three.
pub const SNAP_ROUNDS: usize = 6;

/// The planar graph of snapped segments with its face cycles (half-edges `2e` and `2e + 1` are
/// the two directions of edge `e`).
struct Graph {
    pts: Vec<P2>,
    edges: Vec<(usize, usize)>,
    /// Each cycle of half-edges, the face on its left.
    cycles: Vec<Vec<usize>>,
    /// The cycle of each half-edge.
    face_of: Vec<usize>,
    /// The connected component of each vertex (a representative vertex).
    component: Vec<usize>,
}

fn he_from(edges: &[(usize, usize)], h: usize) -> usize {
    if h.is_multiple_of(2) {
        edges[h / 2].0
    } else {
        edges[h / 2].1
    }
}

fn he_to(edges: &[(usize, usize)], h: usize) -> usize {
    if h.is_multiple_of(2) {
        edges[h / 2].1
    } else {
        edges[h / 2].0
    }
}

impl Graph {
    /// The graph of `edges` between `pts` with its face cycles: at each vertex the outgoing
    /// half-edges sorted by angle, each cycle followed by turning to the next one clockwise.
    fn new(pts: Vec<P2>, edges: Vec<(usize, usize)>) -> Graph {
        // Half-edges: 2e and 2e+1 are the two directions of edge e.
        let he_from = |h: usize| he_from(&edges, h);
        let he_to = |h: usize| he_to(&edges, h);
        let mut out_of: Vec<Vec<usize>> = vec![Vec::new(); pts.len()];
        for h in 0..2 * edges.len() {
            out_of[he_from(h)].push(h);
        }
        let angle = |h: usize| {
            let d = sub(pts[he_to(h)], pts[he_from(h)]);
            d[1].atan2(d[0])
        };
        for list in &mut out_of {
            list.sort_by(|&x, &y| angle(x).total_cmp(&angle(y)));
        }
        // next(h): at h's head, the outgoing half-edge just clockwise of the reverse of h, which
        // keeps the face on the left: faces traverse counter-clockwise.
        let next = |h: usize| -> usize {
            let v = he_to(h);
            let list = &out_of[v];
            let twin = h ^ 1;
            let pos = list.iter().position(|&x| x == twin).unwrap_or(0);
            list[(pos + list.len() - 1) % list.len()]
        };
        let mut face_of = vec![usize::MAX; 2 * edges.len()];
        let mut cycles: Vec<Vec<usize>> = Vec::new();
        for h0 in 0..2 * edges.len() {
            if face_of[h0] != usize::MAX {
                continue;
            }
            let id = cycles.len();
            let mut cyc = Vec::new();
            let mut h = h0;
            for _ in 0..=2 * edges.len() {
                face_of[h] = id;
                cyc.push(h);
                h = next(h);
                if h == h0 {
                    break;
                }
            }
            cycles.push(cyc);
        }
        let component = components(pts.len(), &edges);
        Graph {
            pts,
            edges,
            cycles,
            face_of,
            component,
        }
    }

    /// Whether every connected component satisfies Euler's formula for the plane, `V - E + F =
    /// 2` (its face cycles, the outer one included): a component whose edges cross without a
    /// vertex embeds only on a surface of higher genus and has fewer cycles.
    fn planar(&self) -> bool {
        // V - E + F per component, indexed by its representative vertex.
        let mut chi = vec![0i64; self.pts.len()];
        let mut seen = vec![false; self.pts.len()];
        for &(u, v) in &self.edges {
            for w in [u, v] {
                if !seen[w] {
                    seen[w] = true;
                    chi[self.component[w]] += 1;
                }
            }
            chi[self.component[u]] -= 1;
        }
        for c in &self.cycles {
            chi[self.component[he_from(&self.edges, c[0])]] += 1;
        }
        (0..self.pts.len())
            .filter(|&v| seen[v] && self.component[v] == v)
            .all(|v| chi[v] == 2)
    }
}

/// Every crossing of `segs` (found through a uniform grid of buckets about as many as there are
/// segments), the segments split there and their ends snapped within `tol`, and the face cycles.
fn snapped_graph(segs: &[(P2, P2)], tol: f64) -> Result<Graph, RegionsError> {
    if segs.len() > MAX_SEGMENTS {
        return Err(RegionsError::ArrangementTooLarge {
            segments: segs.len(),
            pair_tests: 0,
        });
    }
    // Intersections: parameters along each segment, found through a uniform grid of buckets
    // about as many as there are segments.
    let mut params: Vec<Vec<f64>> = vec![vec![0.0, 1.0]; segs.len()];
    let (lo, hi) = bounds(segs.iter().flat_map(|(a, b)| [a, b]));
    let per_side = (segs.len() as f64).sqrt().ceil().max(1.0);
    let cell = ((hi[0] - lo[0]).max(hi[1] - lo[1]) / per_side)
        .max(tol * 4.0)
        .max(1e-12);
    let mut buckets: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let mut ranges: Vec<[i64; 4]> = Vec::with_capacity(segs.len());
    for (i, (a, b)) in segs.iter().enumerate() {
        let (x0, x1) = (a[0].min(b[0]) - tol, a[0].max(b[0]) + tol);
        let (y0, y1) = (a[1].min(b[1]) - tol, a[1].max(b[1]) + tol);
        let r = [
            ((x0 - lo[0]) / cell).floor() as i64,
            ((x1 - lo[0]) / cell).floor() as i64,
            ((y0 - lo[1]) / cell).floor() as i64,
            ((y1 - lo[1]) / cell).floor() as i64,
        ];
        for cx in r[0]..=r[1] {
            for cy in r[2]..=r[3] {
                buckets.entry((cx, cy)).or_default().push(i);
            }
        }
        ranges.push(r);
    }
    // Each pair is tested once, in the first bucket (lowest corner) the two share: no list of
    // pairs is kept.
    let mut pair_tests = 0usize;
    for (&(bx, by), ids) in &buckets {
        for (x, &i) in ids.iter().enumerate() {
            for &j in &ids[x + 1..] {
                let (ri, rj) = (&ranges[i], &ranges[j]);
                if ri[0].max(rj[0]) != bx || ri[2].max(rj[2]) != by {
                    continue;
                }
                pair_tests += 1;
                if pair_tests > MAX_PAIR_TESTS {
                    return Err(RegionsError::ArrangementTooLarge {
                        segments: segs.len(),
                        pair_tests,
                    });
                }
                intersect(segs, (i.min(j), i.max(j)), tol, &mut params);
            }
        }
    }
    // Planar graph.
    let mut snap = Snapper {
        tol,
        cells: HashMap::new(),
        points: Vec::new(),
    };
    // The segments' ends first, so that a crossing or touching point snaps to the nearest of
    // them whatever the order of the segments.
    for (a, b) in segs {
        snap.id(*a);
        snap.id(*b);
    }
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for (k, (a, b)) in segs.iter().enumerate() {
        let ps = &mut params[k];
        ps.sort_by(f64::total_cmp);
        ps.dedup();
        let mut prev: Option<usize> = None;
        for &t in ps.iter() {
            let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            let v = snap.id(p);
            if let Some(u) = prev
                && u != v
            {
                edges.push((u.min(v), u.max(v)));
            }
            prev = Some(v);
        }
    }
    edges.sort_unstable();
    edges.dedup();
    Ok(Graph::new(snap.points, edges))
}

/// The polylines less those that lie within `tol` of longer ones kept before them (every vertex
/// and every segment's midpoint): a curve traced twice, or two curves that coincide in the plane
/// (a singular set whose members differ only in a joint that does not move the tip), would add
/// nothing to the arrangement but a touching point for every pair of their vertices, work that
/// grows with the square of how many coincide.
fn uncovered(polylines: &[(Vec<P2>, bool)], tol: f64) -> Vec<&(Vec<P2>, bool)> {
    let length = |(pts, _): &(Vec<P2>, bool)| pts.windows(2).map(|w| dist(w[0], w[1])).sum::<f64>();
    let mut order: Vec<usize> = (0..polylines.len()).collect();
    let lengths: Vec<f64> = polylines.iter().map(length).collect();
    order.sort_by(|&a, &b| lengths[b].total_cmp(&lengths[a]));
    // Kept segments, each entered in the cells of points along it at half a cell's spacing:
    // a segment within `tol` of a point then has one of those points in the 3 x 3 cells
    // around the point's cell. Cells are at least a 1024th of the extent, so that a long
    // segment is entered in a few thousand cells at most.
    let (lo, hi) = bounds(polylines.iter().flat_map(|(pts, _)| pts));
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.0);
    let cell = (4.0 * tol).max(extent / 1024.0);
    // The grid's entries are about twice the total length in cells: past a bound (far past any
    // traced slice) the curves go to the arrangement as they are, which has bounds of its own.
    if 2.0 * lengths.iter().sum::<f64>() / cell > MAX_COVER_ENTRIES as f64 {
        return polylines.iter().collect();
    }
    let key = |p: P2| ((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<(P2, P2)>> = HashMap::new();
    let near = |grid: &HashMap<(i64, i64), Vec<(P2, P2)>>, p: P2| {
        let (kx, ky) = key(p);
        (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                grid.get(&(kx + dx, ky + dy)).is_some_and(|segs| {
                    segs.iter()
                        .any(|&(a, b)| point_segment_distance_squared(p, a, b) <= tol * tol)
                })
            })
        })
    };
    let mut keep = vec![false; polylines.len()];
    for &i in &order {
        let (pts, closed) = &polylines[i];
        let n = pts.len();
        let segments: Vec<(P2, P2)> = (0..n.saturating_sub(1))
            .map(|k| (pts[k], pts[k + 1]))
            .chain((*closed && n > 2).then(|| (pts[n - 1], pts[0])))
            .collect();
        let covered = !grid.is_empty()
            && pts.iter().all(|&p| near(&grid, p))
            && segments
                .iter()
                .all(|&(a, b)| near(&grid, [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]));
        if covered {
            continue;
        }
        keep[i] = true;
        for (a, b) in segments {
            let steps = (2.0 * dist(a, b) / cell).ceil().max(1.0) as usize;
            let mut last = None;
            for k in 0..=steps {
                let t = k as f64 / steps as f64;
                let c = key([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
                if last != Some(c) {
                    grid.entry(c).or_default().push((a, b));
                    last = Some(c);
                }
            }
        }
    }
    (0..polylines.len())
        .filter(|&i| keep[i])
        .map(|i| &polylines[i])
        .collect()
}

/// The connected component of each of `n` vertices joined by `edges` (union-find with path
/// halving): the representative vertex of its component.
fn components(n: usize, edges: &[(usize, usize)]) -> Vec<usize> {
    fn find(parent: &mut [usize], mut v: usize) -> usize {
        while parent[v] != v {
            parent[v] = parent[parent[v]];
            v = parent[v];
        }
        v
    }
    let mut parent: Vec<usize> = (0..n).collect();
    for &(u, v) in edges {
        let (a, b) = (find(&mut parent, u), find(&mut parent, v));
        if a != b {
            parent[a] = b;
        }
    }
    (0..n).map(|v| find(&mut parent, v)).collect()
}

/// Records where segments `i` and `j` cross or touch, as parameters along each.
fn intersect(segs: &[(P2, P2)], (i, j): (usize, usize), tol: f64, params: &mut [Vec<f64>]) {
    let (a, b) = segs[i];
    let (c, d) = segs[j];
    // Boxes (widened by the tolerance) apart: neither crossing nor touching.
    for axis in 0..2 {
        let (lo1, hi1) = (a[axis].min(b[axis]), a[axis].max(b[axis]));
        let (lo2, hi2) = (c[axis].min(d[axis]), c[axis].max(d[axis]));
        if lo1 > hi2 + tol || lo2 > hi1 + tol {
            return;
        }
    }
    let r = sub(b, a);
    let s = sub(d, c);
    let den = cross(r, s);
    let (lr2, ls2) = (r[0] * r[0] + r[1] * r[1], s[0] * s[0] + s[1] * s[1]);
    let tol2 = tol * tol;
    // Touching: an endpoint of one within tol of the other.
    for (p, k, other, len2) in [
        (c, i, (a, b), lr2),
        (d, i, (a, b), lr2),
        (a, j, (c, d), ls2),
        (b, j, (c, d), ls2),
    ] {
        if point_segment_distance_squared(p, other.0, other.1) <= tol2 {
            let rr = sub(other.1, other.0);
            let t = ((p[0] - other.0[0]) * rr[0] + (p[1] - other.0[1]) * rr[1]) / len2;
            params[k].push(t.clamp(0.0, 1.0));
        }
    }
    let (lr, ls) = (lr2.sqrt(), ls2.sqrt());
    // Proper crossings; nearly parallel pairs are covered by the touching test above.
    if den.abs() > 1e-12 * lr * ls {
        let ac = sub(c, a);
        let t = cross(ac, s) / den;
        let u = cross(ac, r) / den;
        if (-1e-12..=1.0 + 1e-12).contains(&t) && (-1e-12..=1.0 + 1e-12).contains(&u) {
            params[i].push(t.clamp(0.0, 1.0));
            params[j].push(u.clamp(0.0, 1.0));
        }
    }
}

/// `pts` without the points closer than `tol` to the last one kept (the last point of all is
/// kept in place of the last one kept, so that an open curve still ends where it ended).
fn thinned(pts: &[P2], tol: f64) -> Vec<P2> {
    let mut out: Vec<P2> = Vec::with_capacity(pts.len());
    for (i, &p) in pts.iter().enumerate() {
        // A point where the curve turns back (the tip of a curve traced out and back along
        // one line, a cusp) is kept however close to the last: dropping it would shorten the
        // curve, and its tip may be where it meets another.
        let turns_back =
            i > 0 && i + 1 < pts.len() && dot(sub(p, pts[i - 1]), sub(pts[i + 1], p)) < 0.0;
        match out.last() {
            Some(&q) if dist(p, q) <= tol && !turns_back => {}
            _ => out.push(p),
        }
    }
    if let (Some(&end), Some(&kept)) = (pts.last(), out.last())
        && end != kept
        && out.len() > 1
    {
        let n = out.len();
        out[n - 1] = end;
    }
    out
}

/// The segments of a face's rings bucketed in a uniform grid over its bounding box, so that the
/// clearance of a point (its distance to the nearest segment) looks at the cells around it, ring
/// by ring, instead of at every segment.
struct SegmentGrid {
    lo: P2,
    cell: P2,
    n: usize,
    /// Cell `c`'s segments are `ids[start[c]..start[c + 1]]` (cells row by row).
    start: Vec<usize>,
    ids: Vec<usize>,
    segs: Vec<(P2, P2)>,
}

impl SegmentGrid {
    fn new(segs: Vec<(P2, P2)>, lo: P2, hi: P2, n: usize) -> Self {
        let cell = [
            ((hi[0] - lo[0]) / n as f64).max(f64::MIN_POSITIVE),
            ((hi[1] - lo[1]) / n as f64).max(f64::MIN_POSITIVE),
        ];
        let mut grid = SegmentGrid {
            lo,
            cell,
            n,
            start: vec![0; n * n + 1],
            ids: Vec::new(),
            segs,
        };
        // Two passes: count each cell's segments, then place them.
        for pass in 0..2 {
            let mut fill = grid.start.clone();
            for (k, &(a, b)) in grid.segs.iter().enumerate() {
                let (i0, j0) = grid.cell_of([a[0].min(b[0]), a[1].min(b[1])]);
                let (i1, j1) = grid.cell_of([a[0].max(b[0]), a[1].max(b[1])]);
                for j in j0..=j1 {
                    for i in i0..=i1 {
                        let c = j * n + i;
                        if pass == 0 {
                            grid.start[c + 1] += 1;
                        } else {
                            grid.ids[fill[c]] = k;
                            fill[c] += 1;
                        }
                    }
                }
            }
            if pass == 0 {
                for c in 0..n * n {
                    grid.start[c + 1] += grid.start[c];
                }
                grid.ids = vec![0; grid.start[n * n]];
            }
        }
        grid
    }

    fn cell_of(&self, p: P2) -> (usize, usize) {
        let at = |d: usize| {
            let x = ((p[d] - self.lo[d]) / self.cell[d]).floor();
            // NaN and negatives go to cell 0, beyond the box to the last cell.
            if x >= 0.0 {
                (x as usize).min(self.n - 1)
            } else {
                0
            }
        };
        (at(0), at(1))
    }

    /// The squared clearance of `p` (inside the box) when it exceeds `beat`, else `None`: a
    /// candidate stops being measured as soon as one segment is closer than the best so far.
    fn clearance_above(&self, p: P2, beat: f64) -> Option<f64> {
        let (ci, cj) = self.cell_of(p);
        let step = self.cell[0].min(self.cell[1]);
        let n = self.n as isize;
        let mut min = f64::INFINITY;
        for r in 0..=n {
            // Every segment first met in ring r is at least (r - 1) cells away.
            if r >= 2 {
                let bound = (r - 1) as f64 * step;
                if bound * bound > min {
                    break;
                }
            }
            let (ci, cj) = (ci as isize, cj as isize);
            let mut visit = |i: isize, j: isize| -> bool {
                if i < 0 || j < 0 || i >= n || j >= n {
                    return true;
                }
                let c = j as usize * self.n + i as usize;
                for &k in &self.ids[self.start[c]..self.start[c + 1]] {
                    let (a, b) = self.segs[k];
                    let d = point_segment_distance_squared(p, a, b);
                    if d <= beat {
                        return false;
                    }
                    min = min.min(d);
                }
                true
            };
            // Ring r: the cells at Chebyshev distance r from p's, its two rows whole and the
            // two end cells of the rows between.
            for j in [cj - r, cj + r]
                .into_iter()
                .take(if r == 0 { 1 } else { 2 })
            {
                for i in ci - r..=ci + r {
                    if !visit(i, j) {
                        return None;
                    }
                }
            }
            for j in cj - r + 1..cj + r {
                if !visit(ci - r, j) || !visit(ci + r, j) {
                    return None;
                }
            }
        }
        Some(min)
    }
}

/// The abscissae where a ring's edges cross the horizontal line at height `y`, sorted: a point
/// `(x, y)` is inside the ring (even-odd rule, exactly as [`inside`] decides) when an odd number
/// of them exceed `x`.
fn crossings(poly: &[P2], y: f64) -> Vec<f64> {
    let mut xs: Vec<f64> = ring_crossings(poly, y).collect();
    xs.sort_by(f64::total_cmp);
    xs
}

/// Whether an odd number of the sorted `xs` exceed `x`.
fn odd_above(xs: &[f64], x: f64) -> bool {
    let above = xs.len() - xs.partition_point(|&v| v <= x);
    above % 2 == 1
}

/// The point of a face farthest from its edges, by a coarse grid search and one refinement:
/// candidates row by row, each row's inside test from the rings' crossings of it, each
/// candidate's clearance from the segment grid.
fn sample_point(outer: &[P2], holes: &[Vec<P2>]) -> (P2, f64) {
    let (lo, hi) = bounds(outer);
    let rings: Vec<&[P2]> = std::iter::once(outer)
        .chain(holes.iter().map(|h| h.as_slice()))
        .collect();
    let ring_y: Vec<(f64, f64)> = rings
        .iter()
        .map(|r| {
            let (lo, hi) = bounds(*r);
            (lo[1], hi[1])
        })
        .collect();
    let mut segs = Vec::new();
    for r in &rings {
        for i in 0..r.len() {
            segs.push((r[i], r[(i + 1) % r.len()]));
        }
    }
    let grid = SegmentGrid::new(segs, lo, hi, 48);
    // (point, squared clearance); -1 until a point inside is found.
    let mut best = (outer[0], -1.0);
    // Candidates column by column (the order decides ties: the first best is kept).
    let search = |lo: P2, hi: P2, n: usize, best: &mut (P2, f64)| {
        let ys: Vec<f64> = (0..n)
            .map(|j| lo[1] + (j as f64 + 0.5) * (hi[1] - lo[1]) / n as f64)
            .collect();
        // Per row, per ring: its crossings of the row.
        let rows: Vec<Vec<Vec<f64>>> = ys
            .iter()
            .map(|&y| {
                rings
                    .iter()
                    .zip(&ring_y)
                    .map(|(ring, &(y0, y1))| {
                        if y0 <= y && y <= y1 {
                            crossings(ring, y)
                        } else {
                            Vec::new()
                        }
                    })
                    .collect()
            })
            .collect();
        for i in 0..n {
            let x = lo[0] + (i as f64 + 0.5) * (hi[0] - lo[0]) / n as f64;
            for (j, &y) in ys.iter().enumerate() {
                let xs = &rows[j];
                let in_face = odd_above(&xs[0], x) && !xs[1..].iter().any(|h| odd_above(h, x));
                if in_face && let Some(c) = grid.clearance_above([x, y], best.1) {
                    *best = ([x, y], c);
                }
            }
        }
    };
    search(lo, hi, 48, &mut best);
    if best.1 > 0.0 {
        let w = [(hi[0] - lo[0]) / 24.0, (hi[1] - lo[1]) / 24.0];
        let c = best.0;
        search(
            [c[0] - w[0], c[1] - w[1]],
            [c[0] + w[0], c[1] + w[1]],
            24,
            &mut best,
        );
    }
    (best.0, if best.1 > 0.0 { best.1.sqrt() } else { best.1 })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(c: P2, r: f64) -> Vec<P2> {
        vec![
            [c[0] - r, c[1] - r],
            [c[0] + r, c[1] - r],
            [c[0] + r, c[1] + r],
            [c[0] - r, c[1] + r],
        ]
    }

    #[test]
    fn components_join_vertices_through_edges() {
        // 0-1-2 and 3-4 joined; 5 alone.
        let c = components(6, &[(0, 1), (2, 1), (3, 4)]);
        assert!(c[0] == c[1] && c[1] == c[2]);
        assert_eq!(c[3], c[4]);
        assert!(c[0] != c[3] && c[5] != c[0] && c[5] != c[3]);
        assert_eq!(c[5], 5);
    }

    #[test]
    fn two_overlapping_squares_make_three_faces() {
        let f = faces(
            &[
                (square([0.0, 0.0], 1.0), true),
                (square([1.0, 0.0], 1.0), true),
            ],
            1e-9,
        )
        .unwrap();
        assert_eq!(f.len(), 3, "{f:?}");
        let mut areas: Vec<f64> = f.iter().map(|x| x.area).collect();
        areas.sort_by(f64::total_cmp);
        for (a, e) in areas.iter().zip([2.0, 2.0, 2.0]) {
            assert!((a - e).abs() < 1e-9, "{areas:?}");
        }
        for face in &f {
            assert!(inside(&face.boundary, face.sample) && face.clearance > 0.3);
        }
    }

    #[test]
    fn a_square_inside_another_is_a_hole_and_a_face() {
        let f = faces(
            &[
                (square([0.0, 0.0], 2.0), true),
                (square([0.0, 0.0], 0.5), true),
            ],
            1e-9,
        )
        .unwrap();
        assert_eq!(f.len(), 2);
        let big = f.iter().find(|x| !x.holes.is_empty()).unwrap();
        assert!((big.area - (16.0 - 1.0)).abs() < 1e-9);
        assert!(!inside(&big.holes[0], big.sample));
        assert_eq!(big.neighbours.len(), 1);
    }

    #[test]
    fn touching_and_nearly_parallel_segments() {
        // A square and a line along its top edge offset by less than the tolerance, plus a line
        // that ends exactly on the left edge.
        let sq = square([0.0, 0.0], 1.0);
        let top = vec![[-1.0, 1.0 + 1e-12], [1.0, 1.0 - 1e-12]];
        let spur = vec![[-1.0, 0.0], [0.0, 0.0]];
        let f = faces(&[(sq, true), (top, false), (spur, false)], 1e-9).unwrap();
        assert_eq!(f.len(), 1, "{f:?}");
        assert!((f[0].area - 4.0).abs() < 1e-6);
        let cut = vec![[-1.0, 0.0], [1.0, 0.0]];
        let f = faces(&[(square([0.0, 0.0], 1.0), true), (cut, false)], 1e-9).unwrap();
        assert_eq!(f.len(), 2);
    }

    /// A closed circle of `n` points.
    fn circle(c: P2, r: f64, n: usize, phase: f64) -> Vec<P2> {
        (0..n)
            .map(|i| {
                let a = phase + i as f64 * std::f64::consts::TAU / n as f64;
                [c[0] + r * a.cos(), c[1] + r * a.sin()]
            })
            .collect()
    }

    #[test]
    fn curves_that_coincide_in_the_plane_add_nothing() {
        let tol = 1e-4;
        let base = vec![
            (circle([0.0, 0.0], 1.0, 400, 0.0), true),
            (circle([0.8, 0.0], 0.5, 300, 0.1), true),
        ];
        // The first circle again, sampled elsewhere and off by far less than the tolerance, and
        // an arc of the second: both lie within the tolerance of curves already there.
        let mut more = base.clone();
        more.push((circle([0.0, 0.0], 1.0 + 1e-7, 411, 0.013), true));
        more.push((circle([0.8, 0.0], 0.5, 300, 0.1)[40..120].to_vec(), false));
        // Longer than the curve it follows: it is the one kept, and the same faces follow.
        more.insert(0, (circle([0.0, 0.0], 1.0 - 2e-6, 2000, 0.3), true));
        let (a, b) = (faces(&base, tol).unwrap(), faces(&more, tol).unwrap());
        assert_eq!(a.len(), 3, "{a:?}");
        assert_eq!(b.len(), a.len());
        let areas = |f: &[Face]| {
            let mut v: Vec<f64> = f.iter().map(|x| x.area).collect();
            v.sort_by(f64::total_cmp);
            v
        };
        for (x, y) in areas(&a).iter().zip(areas(&b)) {
            assert!(
                (x - y).abs() < 1e-4,
                "{:?} against {:?}",
                areas(&a),
                areas(&b)
            );
        }
        // Only the copies are dropped: a circle crossing the others is kept.
        let thin: Vec<(Vec<P2>, bool)> = more.iter().map(|(p, c)| (thinned(p, tol), *c)).collect();
        assert_eq!(uncovered(&thin, tol).len(), 2);
        let mut crossing = thin.clone();
        crossing.push((circle([0.0, 0.9], 0.3, 200, 0.0), true));
        assert_eq!(uncovered(&crossing, tol).len(), 3);
    }

    #[test]
    fn the_segment_grid_finds_the_nearest_segment() {
        // Against every segment measured, for points in and around a box of random segments.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let segs: Vec<(P2, P2)> = (0..300)
            .map(|_| {
                let a = [uniform() * 2.0, uniform()];
                let len = if uniform() < 0.1 { 1.5 } else { 0.02 };
                (
                    a,
                    [
                        a[0] + len * (uniform() - 0.5),
                        a[1] + len * (uniform() - 0.5),
                    ],
                )
            })
            .collect();
        let grid = SegmentGrid::new(segs.clone(), [0.0, 0.0], [2.0, 1.0], 48);
        for _ in 0..2000 {
            let p = [uniform() * 2.0, uniform()];
            let brute = segs
                .iter()
                .map(|&(a, b)| point_segment_distance_squared(p, a, b))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(grid.clearance_above(p, -1.0), Some(brute), "at {p:?}");
            assert_eq!(grid.clearance_above(p, brute), None);
            assert_eq!(grid.clearance_above(p, brute * 0.99), Some(brute));
        }
    }

    #[test]
    fn a_crossing_snaps_to_the_nearest_end_and_the_graph_stays_planar() {
        // From paper-spatial's joint-4 slice at z = -2.6: the end of `a` lies 4.6e-4 from `b`,
        // whose own end is 7.8e-4 from that touching point. Snapped to the first point within
        // the tolerance (`b`'s end), `b` was split away from `a`'s end and the two crossed with no
        // vertex; snapped to the nearest (`a`'s end), they meet there.
        let tol = 8e-4;
        let a = ([7.837e-4, -4.633e-4], [4.234e-4, 2.6814e-2]);
        let b = ([0.0, 0.0], [1.5382e-2, 0.0]);
        for segs in [[a, b], [b, a]] {
            let g = snapped_graph(&segs, tol).unwrap();
            assert!(g.planar());
            // b is split at a's end: three edges meet there.
            let end = g.pts.iter().position(|p| dist(*p, a.0) < 1e-12).unwrap();
            assert_eq!(
                g.edges.iter().filter(|e| e.0 == end || e.1 == end).count(),
                3
            );
        }
        // Two crossing diagonals and a square around them: planar (6 faces' cycles with the
        // outer one: V 5, E 8, F 5), and Euler's formula counts per component.
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let mut segs: Vec<(P2, P2)> = (0..4).map(|i| (square[i], square[(i + 1) % 4])).collect();
        segs.push(([0.0, 0.0], [1.0, 1.0]));
        segs.push(([1.0, 0.0], [0.0, 1.0]));
        segs.push(([3.0, 0.0], [4.0, 0.0]));
        let g = snapped_graph(&segs, 1e-6).unwrap();
        assert!(g.planar());
        assert_eq!((g.pts.len(), g.edges.len(), g.cycles.len()), (7, 9, 6));
        // The square with its diagonals crossing where no vertex joins them: a plane drawing of
        // 4 vertices and 6 edges has 4 faces, and the cycles traced around this one are fewer.
        let crossing = Graph::new(
            square.to_vec(),
            vec![(0, 1), (1, 2), (2, 3), (0, 3), (0, 2), (1, 3)],
        );
        assert!(crossing.cycles.len() < 4);
        assert!(!crossing.planar());
        // Without one diagonal it is.
        assert!(
            Graph::new(
                square.to_vec(),
                vec![(0, 1), (1, 2), (2, 3), (0, 3), (0, 2)]
            )
            .planar()
        );
    }

    #[test]
    fn thinning_keeps_the_tip_of_a_curve_that_turns_back() {
        // Out along the x axis and back, the tip 5e-4 past the point before it.
        let pts = [
            [0.0, 0.0],
            [0.5, 0.0],
            [0.999, 0.0],
            [0.9995, 0.0],
            [0.999, 0.0],
            [0.5, 0.0],
        ];
        let thin = thinned(&pts, 1e-3);
        assert!(thin.contains(&[0.9995, 0.0]), "{thin:?}");
        // Points close together along a straight run are still dropped.
        let line = [[0.0, 0.0], [0.0004, 0.0], [0.0008, 0.0], [0.5, 0.0]];
        assert_eq!(thinned(&line, 1e-3), vec![[0.0, 0.0], [0.5, 0.0]]);
    }

    #[test]
    fn hostile_inputs_are_refused_not_panicked_on() {
        assert!(!inside(&[], [0.0, 0.0]));
        assert!(!inside(&[[0.0, 0.0], [1.0, 1.0]], [0.5, 0.5]));
        assert_eq!(signed_area(&[]), 0.0);
        let sq = square([0.0, 0.0], 1.0);
        for tol in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                faces(&[(sq.clone(), true)], tol),
                Err(RegionsError::BadTolerance(_))
            ));
        }
        assert!(matches!(
            faces(&[(sq.clone(), true)], 1e-300),
            Err(RegionsError::ToleranceTooSmall { .. })
        ));
        let mut bad = sq.clone();
        bad[2][1] = f64::NAN;
        assert!(matches!(
            faces(&[(sq, true), (bad, true)], 1e-9),
            Err(RegionsError::NonFinitePoint {
                polyline: 1,
                point: 2
            })
        ));
        assert!(faces(&[], 1e-9).unwrap().is_empty());
        assert!(
            faces(&[(vec![[0.0, 0.0]], false)], 1e-9)
                .unwrap()
                .is_empty()
        );
    }
}
