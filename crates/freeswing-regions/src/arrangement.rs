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
    let n = poly.len();
    if n < 3 {
        return false;
    }
    let mut c = false;
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                c = !c;
            }
        }
        j = i;
    }
    c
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
    fn id(&mut self, p: P2) -> usize {
        let (kx, ky) = self.key(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(ids) = self.cells.get(&(kx + dx, ky + dy)) {
                    for &i in ids {
                        if dist(self.points[i], p) <= self.tol {
                            return i;
                        }
                    }
                }
            }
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

fn build_faces(polylines: &[(Vec<P2>, bool)], tol: f64) -> Result<Vec<Face>, RegionsError> {
    // Segments.
    // Points within the snapping distance of the previous one would be snapped together anyway:
    // dropping them first keeps the work proportional to the geometry, not to how densely a
    // tracer sampled it.
    let mut segs: Vec<(P2, P2)> = Vec::new();
    for (pts, closed) in polylines {
        let pts = thinned(pts, tol);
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
    if segs.len() > MAX_SEGMENTS {
        return Err(RegionsError::ArrangementTooLarge {
            segments: segs.len(),
            pair_tests: 0,
        });
    }
    // Intersections: parameters along each segment, found through a uniform grid of buckets
    // about as many as there are segments.
    let mut params: Vec<Vec<f64>> = vec![vec![0.0, 1.0]; segs.len()];
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (a, b) in &segs {
        for p in [a, b] {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
    }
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
                intersect(&segs, (i.min(j), i.max(j)), tol, &mut params);
            }
        }
    }
    // Planar graph.
    let mut snap = Snapper {
        tol,
        cells: HashMap::new(),
        points: Vec::new(),
    };
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for (k, (a, b)) in segs.iter().enumerate() {
        let ps = &mut params[k];
        ps.sort_by(f64::total_cmp);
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
    let pts = snap.points;
    // Half-edges: 2e and 2e+1 are the two directions of edge e.
    let he_from = |h: usize| {
        if h.is_multiple_of(2) {
            edges[h / 2].0
        } else {
            edges[h / 2].1
        }
    };
    let he_to = |h: usize| {
        if h.is_multiple_of(2) {
            edges[h / 2].1
        } else {
            edges[h / 2].0
        }
    };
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
            let mut b = [
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ];
            for p in &polys[f] {
                b = [
                    b[0].min(p[0]),
                    b[1].max(p[0]),
                    b[2].min(p[1]),
                    b[3].max(p[1]),
                ];
            }
            b
        })
        .collect();
    let vertices: Vec<std::collections::HashSet<usize>> = by_area
        .iter()
        .map(|&f| cycles[f].iter().map(|&h| he_from(h)).collect())
        .collect();
    let hosts: Vec<(usize, usize)> = (0..cycles.len())
        .into_par_iter()
        .filter(|&c| areas[c] < 0.0)
        .filter_map(|c| {
            // A vertex of the component is inside the face that contains the component unless
            // it lies on that face's boundary, which does not happen for disjoint components.
            let probe = polys[c][0];
            let vertex = he_from(cycles[c][0]);
            (0..by_area.len())
                .find(|&i| {
                    let b = &boxes[i];
                    probe[0] >= b[0]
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
            let (sample, clearance) =
                sample_point(&polys[c], &hole_polys, &all_edges, &pts, &he_from, &he_to);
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
    for &p in pts {
        match out.last() {
            Some(&q) if dist(p, q) <= tol => {}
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

/// The point of a face farthest from its edges, by a coarse grid search and one refinement.
fn sample_point(
    outer: &[P2],
    holes: &[Vec<P2>],
    edges: &[usize],
    pts: &[P2],
    from: &dyn Fn(usize) -> usize,
    to: &dyn Fn(usize) -> usize,
) -> (P2, f64) {
    let inside_face = |p: P2| inside(outer, p) && !holes.iter().any(|h| inside(h, p));
    // The squared clearance of `p` when it exceeds `beat`, else `None` (a candidate stops being
    // measured as soon as one edge is closer than the best found so far).
    let clearance_above = |p: P2, beat: f64| {
        let mut min = f64::INFINITY;
        for &h in edges {
            let d = point_segment_distance_squared(p, pts[from(h)], pts[to(h)]);
            if d <= beat {
                return None;
            }
            min = min.min(d);
        }
        Some(min)
    };
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in outer {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    // (point, squared clearance); -1 until a point inside is found.
    let mut best = (outer[0], -1.0);
    let search = |lo: P2, hi: P2, n: usize, best: &mut (P2, f64)| {
        for i in 0..n {
            for j in 0..n {
                let p = [
                    lo[0] + (i as f64 + 0.5) * (hi[0] - lo[0]) / n as f64,
                    lo[1] + (j as f64 + 0.5) * (hi[1] - lo[1]) / n as f64,
                ];
                if let Some(c) = clearance_above(p, best.1)
                    && inside_face(p)
                {
                    *best = (p, c);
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
