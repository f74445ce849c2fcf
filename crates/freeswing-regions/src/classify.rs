//! Regions between the traced curves, labelled with their solution counts (the paper's Figure 9).
//!
//! The fold curves of a trace, in the slice plane's coordinates, cut the plane into faces
//! ([`crate::arrangement`]); inside each bounded face the number of zero-torque configurations is
//! constant. Each face is counted at its sample point: by the polynomial method where it applies
//! (certified), otherwise by the numeric solver made trustworthy: many seeded starts, plus the
//! continuation of every solution of each neighbouring face into this one (a solution deforms
//! continuously across a curve that is not a true boundary), plus a second sample point in the
//! face that must give the same count. The evidence is reported with the count; a face whose
//! evidence disagrees is marked uncertain.

use crate::arrangement::{P2, faces, inside};
use freeswing_gravity::Stability;
use freeswing_model::{Chain, JacobianRows, Vec3, wrap_angle};
use freeswing_polyroot::{PlanarArm, SolutionSet};
use freeswing_trace::{
    CurveKind, Problem, SolveOptions, Trace, TraceError, continue_solution, solve_zero_torque,
};

/// Choices for the classification.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionOptions {
    /// The kinds of curves that bound regions (folds by default: solution counts change only
    /// across folds).
    pub kinds: Vec<CurveKind>,
    /// Numeric solver starts per sample point.
    pub starts: usize,
    /// Seed of the numeric solver.
    pub seed: u64,
    /// Merge neighbouring regions with equal counts.
    pub merge_equal: bool,
}

impl Default for RegionOptions {
    fn default() -> Self {
        RegionOptions {
            kinds: vec![CurveKind::Fold],
            starts: 200,
            seed: 1,
            merge_equal: false,
        }
    }
}

/// How a region's count was established.
#[derive(Clone, Debug, PartialEq)]
pub struct Evidence {
    /// `"polyroot"` (certified) or `"numeric"`.
    pub method: &'static str,
    /// (all, stable) found at the first sample point by the starts alone.
    pub at_sample: (usize, usize),
    /// (all, stable) at the second sample point (starts and continuation from the first).
    pub at_second_sample: (usize, usize),
    /// Solutions added at the first sample by continuation from neighbouring regions.
    pub continued: usize,
    /// Numeric starts per sample.
    pub starts: usize,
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
    /// Area in the slice (m^2).
    pub area: f64,
    /// The sample point in the base frame.
    pub sample: [f64; 3],
    /// The sample point in slice coordinates.
    pub sample_2d: [f64; 2],
    /// Whether the evidence agrees on the count of all solutions.
    pub certain: bool,
    /// Whether it agrees on the stable count too (it may not when a stability-change curve, not
    /// one of the region boundaries by default, crosses the region).
    pub stable_certain: bool,
    /// The evidence.
    pub evidence: Evidence,
    /// Indices of neighbouring regions.
    pub neighbours: Vec<usize>,
    /// The region's outer boundary in slice coordinates.
    pub boundary: Vec<[f64; 2]>,
}

/// All regions of a trace.
#[derive(Clone, Debug, PartialEq)]
pub struct Regions {
    /// The regions, in label order.
    pub regions: Vec<Region>,
    /// Pairs of neighbouring regions with equal counts (their common curves are not
    /// multiplicity boundaries, like the paper's f/i and k/m).
    pub equal_neighbours: Vec<(String, String)>,
}

fn label(i: usize) -> String {
    let letters = b"abcdefghijklmnopqrstuvwxyz";
    if i < 26 {
        (letters[i] as char).to_string()
    } else {
        format!("{}{}", label(i / 26 - 1), letters[i % 26] as char)
    }
}

fn same_q(chain: &Chain, a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).zip(chain.joints()).all(|((x, y), j)| {
        let d = if j.is_periodic() {
            wrap_angle(x - y)
        } else {
            x - y
        };
        d.abs() < 1e-6
    })
}

/// A second interior point of a face, far from its edges and from the first sample.
fn second_sample(boundary: &[P2], holes: &[Vec<P2>], first: P2, clearance: f64) -> P2 {
    let inside_face = |p: P2| inside(boundary, p) && !holes.iter().any(|h| inside(h, p));
    let edges: Vec<(P2, P2)> = std::iter::once(boundary)
        .chain(holes.iter().map(|h| h.as_slice()))
        .flat_map(|poly| (0..poly.len()).map(move |i| (poly[i], poly[(i + 1) % poly.len()])))
        .collect();
    let clear = |p: P2| {
        edges
            .iter()
            .map(|(a, b)| {
                let ab = [b[0] - a[0], b[1] - a[1]];
                let l2 = ab[0] * ab[0] + ab[1] * ab[1];
                let t = if l2 > 0.0 {
                    (((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / l2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p[0] - a[0] - t * ab[0]).hypot(p[1] - a[1] - t * ab[1])
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in boundary {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let mut best = (first, -1.0);
    for i in 0..40 {
        for j in 0..40 {
            let p = [
                lo[0] + (i as f64 + 0.5) * (hi[0] - lo[0]) / 40.0,
                lo[1] + (j as f64 + 0.5) * (hi[1] - lo[1]) / 40.0,
            ];
            if (p[0] - first[0]).hypot(p[1] - first[1]) < 0.75 * clearance || !inside_face(p) {
                continue;
            }
            let c = clear(p);
            if c > best.1 {
                best = (p, c);
            }
        }
    }
    if best.1 > 0.0 { best.0 } else { first }
}

/// Classifies the regions of `trace` (made for `problem` on `chain`).
pub fn classify(
    chain: &Chain,
    problem: &Problem,
    trace: &Trace,
    opts: &RegionOptions,
) -> Result<Regions, TraceError> {
    let plane = problem.plane;
    let to_2d = |tip: &[f64; 3]| -> P2 {
        match plane {
            Some(pl) => pl.project(&Vec3::new(tip[0], tip[1], tip[2])),
            None => [tip[0], tip[1]],
        }
    };
    let to_task = |c: P2| -> Vec<f64> {
        match (plane, problem.task) {
            (Some(pl), _) => {
                let p = pl.lift(c);
                vec![p.x, p.y, p.z]
            }
            (None, JacobianRows::PlanarXY) => vec![c[0], c[1]],
            (None, _) => vec![c[0], c[1], 0.0],
        }
    };
    let polylines: Vec<(Vec<P2>, bool)> = trace
        .curves
        .iter()
        .filter(|c| opts.kinds.contains(&c.kind))
        .map(|c| (c.points.iter().map(|p| to_2d(&p.tip)).collect(), c.closed()))
        .collect();
    let reach = chain.reach().unwrap_or(1.0);
    // Two traces of one task-space curve (different configuration branches over the same arc,
    // like the paper's f/i arcs) are polylines whose chords differ by up to about L^2 / 8R: vertices
    // are snapped within a small fraction of the reach, and faces thinner than that (slivers
    // between coincident traces) are dropped, their neighbours joined across them.
    let snap = 2e-4 * reach;
    let all_faces = faces(&polylines, snap);
    let sliver =
        |f: &crate::arrangement::Face| f.clearance < 2.0 * snap || f.area < (20.0 * snap).powi(2);
    let keep: Vec<usize> = (0..all_faces.len())
        .filter(|&i| !sliver(&all_faces[i]))
        .collect();
    let new_index: std::collections::HashMap<usize, usize> =
        keep.iter().enumerate().map(|(n, &o)| (o, n)).collect();
    let fs: Vec<crate::arrangement::Face> = keep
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
        .collect();
    let planar = PlanarArm::from_chain(chain)
        .ok()
        .filter(|p| problem.alpha == 0.0 && p.count(problem.failed, [0.0, 0.0]).is_ok());
    let k = problem.failed;
    let solve_at = |p: &[f64], seed: u64| -> Result<Vec<(Vec<f64>, bool)>, TraceError> {
        let s = solve_zero_torque(
            chain,
            k,
            p,
            problem.task,
            &SolveOptions {
                starts: opts.starts,
                seed,
                alpha: problem.alpha,
                ..SolveOptions::default()
            },
        )?;
        Ok(s.solutions
            .into_iter()
            .map(|x| (x.q, x.stability == Stability::Stable))
            .collect())
    };
    // Pass 1: solutions at each face's sample by the starts (or the polynomial method).
    let mut first: Vec<Vec<(Vec<f64>, bool)>> = Vec::with_capacity(fs.len());
    let mut seconds: Vec<P2> = Vec::with_capacity(fs.len());
    for (i, f) in fs.iter().enumerate() {
        let p = to_task(f.sample);
        let sols = match &planar {
            Some(pa) => match pa
                .solve(k, [p[0], p[1]])
                .map_err(|e| TraceError::Problem(e.to_string()))?
            {
                SolutionSet::Finite(s) => s
                    .into_iter()
                    .flat_map(|x| std::iter::repeat_n((x.q.to_vec(), x.stable), x.multiplicity))
                    .collect(),
                SolutionSet::Infinite => Vec::new(),
            },
            None => solve_at(&p, opts.seed.wrapping_add(i as u64))?,
        };
        first.push(sols);
        seconds.push(second_sample(&f.boundary, &f.holes, f.sample, f.clearance));
    }
    // Pass 2: continuation from the neighbours, and the second sample.
    let mut regions = Vec::with_capacity(fs.len());
    for (i, f) in fs.iter().enumerate() {
        let p = to_task(f.sample);
        let mut sols = first[i].clone();
        let at_sample = (sols.len(), sols.iter().filter(|s| s.1).count());
        let mut continued = 0;
        let (at_second, method) = if let Some(pa) = &planar {
            let s2 = to_task(seconds[i]);
            let c = pa
                .count(k, [s2[0], s2[1]])
                .map_err(|e| TraceError::Problem(e.to_string()))?;
            ((c.all, c.stable), "polyroot")
        } else {
            for &nb in &f.neighbours {
                let from = to_task(fs[nb].sample);
                for (q, _) in &first[nb] {
                    if let Some(qc) =
                        continue_solution(chain, k, problem.task, problem.alpha, q, &from, &p, 50)?
                        && !sols.iter().any(|(s, _)| same_q(chain, s, &qc))
                    {
                        let mut ws = freeswing_gravity::GravityWorkspace::new(chain);
                        ws.update(chain, &qc)?;
                        let stable = ws.stability(k)?.stability == Stability::Stable;
                        sols.push((qc, stable));
                        continued += 1;
                    }
                }
            }
            let s2 = to_task(seconds[i]);
            let mut at2 = solve_at(&s2, opts.seed.wrapping_add(7919 + i as u64))?;
            for (q, _) in &sols {
                if let Some(qc) =
                    continue_solution(chain, k, problem.task, problem.alpha, q, &p, &s2, 50)?
                    && !at2.iter().any(|(s, _)| same_q(chain, s, &qc))
                {
                    let mut ws = freeswing_gravity::GravityWorkspace::new(chain);
                    ws.update(chain, &qc)?;
                    at2.push((qc.clone(), ws.stability(k)?.stability == Stability::Stable));
                }
            }
            ((at2.len(), at2.iter().filter(|s| s.1).count()), "numeric")
        };
        let all = sols.len();
        let stable = sols.iter().filter(|s| s.1).count();
        let sample3 = to_task(f.sample);
        regions.push(Region {
            label: String::new(),
            all,
            stable,
            area: f.area,
            sample: [
                sample3[0],
                sample3[1],
                sample3.get(2).copied().unwrap_or(0.0),
            ],
            sample_2d: f.sample,
            certain: at_second.0 == all && (method == "polyroot" || at_sample.0 + continued == all),
            stable_certain: at_second.1 == stable,
            evidence: Evidence {
                method,
                at_sample,
                at_second_sample: at_second,
                continued,
                starts: if method == "numeric" { opts.starts } else { 0 },
            },
            neighbours: f.neighbours.clone(),
            boundary: f.boundary.clone(),
        });
    }
    if opts.merge_equal {
        regions = merge(regions);
    }
    // Reading order: rows of a twentieth of the reach, top first, then left to right.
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
            if n > i && sorted[n].all == r.all && sorted[n].stable == r.stable {
                equal.push((r.label.clone(), sorted[n].label.clone()));
            }
        }
    }
    Ok(Regions {
        regions: sorted,
        equal_neighbours: equal,
    })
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
            if regions[i].all == regions[j].all && regions[i].stable == regions[j].stable {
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
    let root_index: std::collections::HashMap<usize, usize> =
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
