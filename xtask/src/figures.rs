//! `cargo xtask figures`: regenerate the paper's Figures 2-10, check the facts of docs/conventions.md and
//! the agreement between the methods, compare with golden files, and write a report.

use crate::golden::{approx, check};
use freeswing::model::{Chain, Failure, Vec3, embedded};
use freeswing::picture::Scene;
use freeswing::picture::plots::{Marks, View, arms_scene, map_scene, regions_scene, trace_scene};
use freeswing::regions::arrangement::{inside, point_segment_distance};
use freeswing::regions::{Grid, RegionOptions, Regions, SolutionMap, classify, solution_map};
use freeswing::rests::{Method, MethodChoice, PointSolver};
use freeswing::rests::{PlanarFailure, SolutionSet};
use freeswing::rests::{SolveOptions, solve_zero_torque};
use freeswing::trace::{Curve, CurveKind, Plane, Trace, TraceOptions, trace};
use serde::Serialize;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One checked statement.
#[derive(Serialize)]
struct Check {
    what: String,
    found: String,
    pass: bool,
}

/// One figure's report.
#[derive(Serialize)]
struct Figure {
    id: String,
    paper: String,
    checks: Vec<Check>,
    pictures: Vec<String>,
    seconds: f64,
}

impl Figure {
    fn new(id: &str, paper: &str) -> Figure {
        Figure {
            id: id.into(),
            paper: paper.into(),
            checks: Vec::new(),
            pictures: Vec::new(),
            seconds: 0.0,
        }
    }
    fn check(&mut self, what: &str, found: String, pass: bool) {
        self.checks.push(Check {
            what: what.into(),
            found,
            pass,
        });
    }
    fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }
}

struct Ctx {
    quick: bool,
    bless: bool,
    out: PathBuf,
    golden: PathBuf,
    blessed: Vec<String>,
}

impl Ctx {
    fn grid_n(&self) -> usize {
        if self.quick { 80 } else { 160 }
    }
    fn starts(&self) -> usize {
        if self.quick { 64 } else { 128 }
    }
    fn picture(&self, fig: &mut Figure, name: &str, scene: &Scene) -> Result<(), String> {
        for ext in ["svg", "png"] {
            let path = self.out.join(format!("{name}.{ext}"));
            scene
                .write(&path)
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        fig.pictures.push(format!("{name}.png"));
        Ok(())
    }
    fn golden(&mut self, fig: &mut Figure, name: &str, value: &Value) -> Result<(), String> {
        let path = self
            .golden
            .join(if self.quick { "quick" } else { "full" })
            .join(format!("{name}.json"));
        let diffs = check(&path, value, self.bless)?;
        if self.bless {
            for d in &diffs {
                self.blessed.push(format!("{name}: {d}"));
            }
        } else {
            let found = if diffs.is_empty() {
                "matches".to_string()
            } else {
                diffs.join("; ")
            };
            let mode = if self.quick { "quick" } else { "full" };
            fig.check(
                &format!("numbers match fixtures/golden/{mode}/{name}.json"),
                found,
                diffs.is_empty(),
            );
        }
        Ok(())
    }
}

fn arm(name: &str) -> Result<Chain, String> {
    embedded::load(name).map_err(|e| e.to_string())
}

fn failure(c: &Chain, k: usize) -> Result<Failure<'_>, String> {
    Failure::from_number(c, k).map_err(|e| e.to_string())
}

fn planar<'c>(f: &Failure<'c>) -> Result<PlanarFailure<'c>, String> {
    PlanarFailure::new(f).map_err(|e| e.to_string())
}

fn rows(m: &[Vec<u8>]) -> Value {
    Value::Array(
        m.iter()
            .map(|r| Value::String(r.iter().map(|c| char::from(b'0' + (*c).min(9))).collect()))
            .collect(),
    )
}

fn map_of(f: &Failure<'_>, n: usize) -> Result<SolutionMap, String> {
    let reach = f.chain().reach().unwrap_or(1.0);
    let grid = Grid::around_reach(n, reach).map_err(|e| e.to_string())?;
    solution_map(&planar(f)?, grid, &|_, _| {}).map_err(|e| e.to_string())
}

fn trace_of(f: &Failure<'_>, plane: Option<Plane>, starts: usize) -> Result<Trace, String> {
    trace(
        f,
        plane,
        &TraceOptions {
            starts,
            ..TraceOptions::default()
        },
    )
    .map_err(|e| e.to_string())
}

fn curve_length(c: &Curve) -> f64 {
    c.points
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0].tip, w[1].tip);
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        })
        .sum()
}

/// Curves shorter than this in the slice (m) are points of it: self-motions of the arm over
/// one tip position (on `paper-spatial`, joint 1 failed, the circles over (0, +-1, 1) with
/// joint 3 at pi), along which the system's Jacobian has lost rank, so that how far the
/// corrector follows them, and whether they close, is a matter of rounding. The golden records
/// them by kind alone.
const POINT_CURVE: f64 = 1e-6;

fn trace_golden(t: &Trace) -> Value {
    let mut curves: Vec<(String, String, f64)> = t
        .curves
        .iter()
        .map(|c| {
            (
                c.kind.as_str().to_string(),
                c.status.as_str().to_string(),
                curve_length(c),
            )
        })
        .collect();
    curves.sort_by(|a, b| a.0.cmp(&b.0).then(a.2.total_cmp(&b.2)));
    json!({
        "curves": curves
            .iter()
            .map(|(k, s, l)| {
                if *l < POINT_CURVE {
                    json!({"kind": k, "point": true})
                } else {
                    json!({"kind": k, "status": s, "length": approx(*l, 0.01)})
                }
            })
            .collect::<Vec<_>>()
    })
}

fn histogram_text(h: &[usize]) -> String {
    h.iter()
        .enumerate()
        .filter(|(_, n)| **n > 0)
        .map(|(c, n)| format!("{c}: {n}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Figures 2 and 3: the polynomial method's maps.
fn map_figure(
    ctx: &mut Ctx,
    id: &str,
    k: usize,
    paper: &str,
) -> Result<(Figure, SolutionMap), String> {
    let t0 = Instant::now();
    let mut fig = Figure::new(id, paper);
    let c = arm("paper-planar")?;
    let map = map_of(&failure(&c, k)?, ctx.grid_n())?;
    let h = map.stable_histogram();
    let only = h
        .iter()
        .enumerate()
        .all(|(c, n)| *n == 0 || [0, 2, 4].contains(&c));
    fig.check("stable counts are 0, 2 or 4", histogram_text(&h), only);
    fig.check(
        "there are regions of 2 and of 4",
        format!(
            "{} cells of 2, {} of 4",
            h.get(2).unwrap_or(&0),
            h.get(4).unwrap_or(&0)
        ),
        h.get(2).is_some_and(|n| *n > 0) && h.get(4).is_some_and(|n| *n > 0),
    );
    let odd = map.all.iter().flatten().filter(|c| *c % 2 == 1).count();
    fig.check(
        "counts of all solutions are even (folds count twice)",
        format!("{odd} odd cells"),
        odd == 0,
    );
    ctx.picture(
        &mut fig,
        id,
        &map_scene(&map, &c, true, &format!("{id}: stable, joint {k} failed")),
    )?;
    ctx.golden(
        &mut fig,
        id,
        &json!({"n": map.grid.n(), "stable": rows(&map.stable), "all": rows(&map.all)}),
    )?;
    fig.seconds = t0.elapsed().as_secs_f64();
    Ok((fig, map))
}

/// The tips of the traced points, only those changing the stable count when `stable`, without
/// the two end points of each open curve when `!ends` (an open curve ends where it meets another
/// at a limit, where the two can be tangent and a count change sits in a wedge of zero angle).
fn traced_tips(t: &Trace, stable: bool, ends: bool) -> Vec<[f64; 2]> {
    t.curves
        .iter()
        .flat_map(|c| {
            let n = c.points.len();
            let cut = usize::from(!ends && !c.closed());
            c.points.iter().take(n.saturating_sub(cut)).skip(cut)
        })
        .filter(|p| p.stable || !stable)
        .map(|p| [p.tip[0], p.tip[1]])
        .collect()
}

/// How many of every third of `tips` lie on no border of the polynomial method's counts (stable
/// ones when `stable`, else all): no two different counts among 32 points around it at any of
/// four distances from 1e-6 to 1e-3 m (where curves meet at a limit, a count may change only in
/// a narrow wedge).
fn off_border(planar: &PlanarFailure<'_>, tips: &[[f64; 2]], stable: bool) -> usize {
    let mut off = 0;
    for p in tips.iter().step_by(3) {
        let on = [1e-6, 1e-5, 1e-4, 1e-3].iter().any(|eps| {
            let mut seen = Vec::new();
            for i in 0..32 {
                let a = i as f64 * std::f64::consts::PI / 16.0;
                if let Ok(cnt) = planar.count([p[0] + eps * a.cos(), p[1] + eps * a.sin()]) {
                    let v = if stable { cnt.stable } else { cnt.all };
                    if !seen.contains(&v) {
                        seen.push(v);
                    }
                }
            }
            seen.len() >= 2
        });
        if !on {
            off += 1;
        }
    }
    off
}

/// The border cells of `counts` (a cell with a different 4-neighbour) and how many of them lie
/// farther than two cells from every point of `tips`.
fn far_border_cells(map: &SolutionMap, counts: &[Vec<u8>], tips: &[[f64; 2]]) -> (usize, usize) {
    let g = map.grid;
    let (mut border, mut far) = (0, 0);
    for j in 0..g.n() {
        for i in 0..g.n() {
            let cnt = counts[j][i];
            let differs = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
                .iter()
                .any(|(di, dj)| {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    ii >= 0
                        && jj >= 0
                        && (ii as usize) < g.n()
                        && (jj as usize) < g.n()
                        && counts[jj as usize][ii as usize] != cnt
                });
            if differs {
                border += 1;
                let d = tips
                    .iter()
                    .map(|p| (p[0] - g.x(i)).hypot(p[1] - g.y(j)))
                    .fold(f64::INFINITY, f64::min);
                if d > 2.0 * g.dx() {
                    far += 1;
                }
            }
        }
    }
    (border, far)
}

/// Cells whose centre lies inside exactly one region (or none), and how many of them have counts
/// other than that region's (or, outside every region, a non-zero count). Centres within
/// [`ON_BORDER`] of a region's boundary lie on a border at the map's resolution (the traced
/// polylines are chords of the curves, off them by up to about 1e-4 m) and are left out.
fn regions_against_map(regions: &Regions, map: &SolutionMap) -> (usize, usize, usize) {
    let g = map.grid;
    let near_border = |p: [f64; 2]| {
        regions.regions.iter().any(|r| {
            let b = &r.boundary;
            (0..b.len()).any(|i| point_segment_distance(p, b[i], b[(i + 1) % b.len()]) < ON_BORDER)
        })
    };
    let (mut cells, mut wrong, mut on_border) = (0, 0, 0);
    for j in 0..g.n() {
        for i in 0..g.n() {
            let p = [g.x(i), g.y(j)];
            let holders: Vec<_> = regions
                .regions
                .iter()
                .filter(|r| inside(&r.boundary, p))
                .collect();
            let expected = match holders.as_slice() {
                [] => None,
                [r] => Some(r),
                _ => continue,
            };
            let differs = match expected {
                None => map.all[j][i] != 0,
                Some(r) => map.all[j][i] as usize != r.all || map.stable[j][i] as usize != r.stable,
            };
            if differs && near_border(p) {
                on_border += 1;
                continue;
            }
            cells += 1;
            if differs {
                wrong += 1;
            }
        }
    }
    (cells, wrong, on_border)
}

/// The check that the regions carry the map's counts.
fn check_regions_against_map(fig: &mut Figure, regions: &Regions, map: &SolutionMap) {
    let (cells, wrong, on_border) = regions_against_map(regions, map);
    fig.check(
        "the regions between the traces carry the map's counts (cells inside one region)",
        format!(
            "{} regions; {wrong} of {cells} cells differ ({on_border} centres on a border)",
            regions.regions.len()
        ),
        wrong == 0 && cells > 0,
    );
}

/// Distance (m) from a region's boundary within which a cell centre counts as on it.
const ON_BORDER: f64 = 1e-3;

/// Figures 5 and 6: the traces against the maps, both ways.
fn trace_figure(
    ctx: &mut Ctx,
    id: &str,
    k: usize,
    map: &SolutionMap,
    paper: &str,
) -> Result<Figure, String> {
    let t0 = Instant::now();
    let mut fig = Figure::new(id, paper);
    let c = arm("paper-planar")?;
    let fk = failure(&c, k)?;
    let t = trace_of(&fk, None, ctx.starts())?;
    let planar = planar(&fk)?;
    let closed = t.curves.iter().all(|c| c.closed());
    fig.check(
        "every curve closes",
        format!("{} curves", t.curves.len()),
        closed,
    );
    let stability = t
        .curves
        .iter()
        .filter(|c| c.kind == CurveKind::Stability)
        .count();
    fig.check(
        "no stability changes on the paper's planar arm",
        format!("{stability} stability-change curves"),
        stability == 0,
    );
    let tips = traced_tips(&t, true, true);
    let off = off_border(&planar, &tips, true);
    fig.check(
        "every stable traced point lies on a border of the map's stable counts",
        format!("{off} of {} points off a border", tips.len().div_ceil(3)),
        off == 0 && !tips.is_empty(),
    );
    let (border, far) = far_border_cells(map, &map.stable, &tips);
    fig.check(
        "every border cell of the map lies within two cells of the trace",
        format!("{far} of {border} border cells farther"),
        far == 0 && border > 0,
    );
    // Regions against the map: every cell centre inside exactly one region has its counts.
    let regions = classify(&fk, &t, &RegionOptions::default()).map_err(|e| e.to_string())?;
    check_regions_against_map(&mut fig, &regions, map);
    let curves: Vec<&Curve> = t.curves.iter().collect();
    ctx.picture(
        &mut fig,
        id,
        &trace_scene(
            &c,
            &curves,
            None,
            Some(map),
            &format!("{id}: traces, joint {k} failed"),
        ),
    )?;
    ctx.golden(&mut fig, id, &trace_golden(&t))?;
    fig.seconds = t0.elapsed().as_secs_f64();
    Ok(fig)
}

fn winding(c: &Curve, x0: f64, y0: f64) -> f64 {
    let pts: Vec<(f64, f64)> = c
        .points
        .iter()
        .map(|p| (p.tip[0] - x0, p.tip[1] - y0))
        .collect();
    let mut w = 0.0;
    for i in 0..pts.len() {
        let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
        let d = (b.1.atan2(b.0) - a.1.atan2(a.0) + std::f64::consts::PI)
            .rem_euclid(2.0 * std::f64::consts::PI)
            - std::f64::consts::PI;
        w += d;
    }
    w / (2.0 * std::f64::consts::PI)
}

pub(crate) fn run(quick: bool, bless: bool, root: &Path) -> Result<bool, String> {
    let out = root.join("target/figures");
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut ctx = Ctx {
        quick,
        bless,
        out: out.clone(),
        golden: root.join("fixtures/golden"),
        blessed: Vec::new(),
    };
    let start = Instant::now();
    let mut figs = Vec::new();

    let (f2, map2) = map_figure(
        &mut ctx,
        "figure-2",
        1,
        "Grid map, joint 1 failed: the numbers of stable solutions are 0, 2 or 4, with regions of 2 (light grey) and of 4 (dark grey).",
    )?;
    figs.push(f2);
    let (f3, map3) = map_figure(
        &mut ctx,
        "figure-3",
        2,
        "Grid map, joint 2 failed: stable counts 0, 2 or 4, with regions of 2 and of 4.",
    )?;
    figs.push(f3);

    // Figure 4.
    let t0 = Instant::now();
    let mut f4 = Figure::new(
        "figure-4",
        "Four stable configurations reach (0.41, -1.01) with joint 2 failed, for the arm with centres of mass at the link middles.",
    );
    let p4 = [0.41, -1.01];
    let mut poses = Vec::new();
    for (name, expected, reading) in [
        ("paper-planar", 2, "the stated arm (d = 1/2)"),
        ("paper-planar-ends", 4, "masses at the link ends (d = 1)"),
    ] {
        let c = arm(name)?;
        let f2 = failure(&c, 2)?;
        let k = f2.joint();
        let SolutionSet::Finite(s) = planar(&f2)?.solve(p4).map_err(|e| e.to_string())? else {
            return Err("infinite at Figure 4's point".into());
        };
        let stable: Vec<_> = s.iter().filter(|x| x.stable).collect();
        f4.check(
            &format!("{reading}: docs/conventions.md says {expected} stable"),
            format!("{} stable of {}", stable.len(), s.len()),
            stable.len() == expected,
        );
        let qs: Vec<Vec<f64>> = stable.iter().map(|x| x.q.to_vec()).collect();
        let marks = Marks {
            failed: Some(k),
            target: Some(Vec3::new(p4[0], p4[1], 0.0)),
            on_stop: Vec::new(),
        };
        let scene = arms_scene(
            &c,
            &qs,
            &marks,
            View::Top,
            &format!(
                "figure-4: {}",
                if name == "paper-planar" {
                    "d = 1/2"
                } else {
                    "d = 1"
                }
            ),
        )
        .map_err(|e| e.to_string())?;
        ctx.picture(&mut f4, &format!("figure-4-{name}"), &scene)?;
        poses.push(json!({"arm": name, "stable": stable.len(), "all": s.len()}));
    }
    // Along y = -1.01 the four-solution band of the stated arm.
    let c = arm("paper-planar")?;
    let planar = planar(&failure(&c, 2)?)?;
    let band: Vec<f64> = (0..400)
        .map(|i| i as f64 * 0.0025)
        .filter(|&x| planar.count([x, -1.01]).is_ok_and(|n| n.stable == 4))
        .collect();
    let (lo, hi) = (
        band.first().copied().unwrap_or(f64::NAN),
        band.last().copied().unwrap_or(f64::NAN),
    );
    f4.check(
        "along y = -1.01 the four-solution band spans roughly x = 0.11..0.34 (docs/conventions.md)",
        format!("x = {lo:.3}..{hi:.3}"),
        (lo - 0.11).abs() < 0.02 && (hi - 0.34).abs() < 0.02,
    );
    ctx.golden(
        &mut f4,
        "figure-4",
        &json!({"readings": poses, "band": [approx(lo, 0.02), approx(hi, 0.02)]}),
    )?;
    f4.seconds = t0.elapsed().as_secs_f64();
    figs.push(f4);

    figs.push(trace_figure(
        &mut ctx,
        "figure-5",
        1,
        &map2,
        "Traced stable boundary, joint 1 failed: agrees with Figure 2.",
    )?);
    figs.push(trace_figure(
        &mut ctx,
        "figure-6",
        2,
        &map3,
        "Traced stable boundary, joint 2 failed: agrees with Figure 3.",
    )?);

    // Figures 7 and 8.
    for (id, name, k, paper) in [
        (
            "figure-7",
            "paper-planar-offset",
            1,
            "Traced boundary, joint 1 failed, centres of mass at (-1/2, 1/4) in each link frame: similar to Figure 5.",
        ),
        (
            "figure-8",
            "paper-planar-spring",
            2,
            "Traced boundary, joint 2 failed, spring tau_2 = g_2 + |g| q_2: a central tear-drop void; the region between the curves is reachable only along paths.",
        ),
    ] {
        let t0 = Instant::now();
        let mut f = Figure::new(id, paper);
        let c = arm(name)?;
        let t = trace_of(&failure(&c, k)?, None, ctx.starts())?;
        let folds = t
            .curves
            .iter()
            .filter(|c| c.kind == CurveKind::Fold)
            .count();
        f.check(
            "fold curves traced, every curve closed",
            format!("{folds} fold curves, {} curves", t.curves.len()),
            folds >= 2 && t.curves.iter().all(|c| c.closed()),
        );
        if id == "figure-8" {
            let void = t
                .curves
                .iter()
                .filter(|c| c.kind == CurveKind::Fold && c.points.iter().any(|p| p.stable))
                .any(|c| winding(c, 0.0, -0.2).abs() > 0.5);
            f.check(
                "a stable boundary curve encloses the region around the base (the void)",
                format!("{void}"),
                void,
            );
        }
        let curves: Vec<&Curve> = t.curves.iter().collect();
        ctx.picture(
            &mut f,
            id,
            &trace_scene(
                &c,
                &curves,
                None,
                None,
                &format!("{id}: traces, joint {k} failed"),
            ),
        )?;
        ctx.golden(&mut f, id, &trace_golden(&t))?;
        f.seconds = t0.elapsed().as_secs_f64();
        figs.push(f);
    }

    // Figure 9.
    let t0 = Instant::now();
    let mut f9 = Figure::new(
        "figure-9",
        "Spatial arm, joint 1 failed, slice z = 1: 16 regions a..p; a has 2 solutions; b, d, o have 4; c, e, g, h, j, l, n, p have 6; f, i, k, m have 8; the traces f/i and k/m do not change the count.",
    );
    let spatial = arm("paper-spatial")?;
    let plane = Plane::new(Vec3::z(), 1.0).map_err(|e| e.to_string())?;
    let f1 = failure(&spatial, 1)?;
    let t9 = trace_of(&f1, Some(plane), ctx.starts())?;
    let regions = classify(&f1, &t9, &RegionOptions::default()).map_err(|e| e.to_string())?;
    let mut counts: Vec<usize> = regions.regions.iter().map(|g| g.all).collect();
    counts.sort_unstable();
    f9.check(
        "16 regions",
        format!("{} regions", regions.regions.len()),
        regions.regions.len() == 16,
    );
    f9.check(
        "one region of 2, three of 4, eight of 6, four of 8",
        format!("{counts:?}"),
        counts == [2, 4, 4, 4, 6, 6, 6, 6, 6, 6, 6, 6, 8, 8, 8, 8],
    );
    let pairs_ok = regions.equal_neighbours.len() == 2
        && regions.equal_neighbours.iter().all(|(a, b)| {
            let cnt = |l: &str| regions.regions.iter().find(|g| g.label == l).map(|g| g.all);
            cnt(a) == Some(8) && cnt(b) == Some(8)
        });
    f9.check("exactly two traces separate equal counts, both between regions of 8 (the paper's f/i, k/m)", format!("{:?}", regions.equal_neighbours), pairs_ok);
    let certain = regions.regions.iter().filter(|g| !g.certain).count();
    f9.check(
        "every count's evidence agrees",
        format!("{certain} uncertain"),
        certain == 0,
    );
    let by_homotopy = regions
        .regions
        .iter()
        .filter(|g| g.evidence.method == Method::Homotopy && g.evidence.complete)
        .count();
    f9.check(
        "every count by homotopy continuation, complete and certified at both samples",
        format!("{by_homotopy} of {} regions", regions.regions.len()),
        by_homotopy == regions.regions.len(),
    );
    let inside_box = t9
        .curves
        .iter()
        .flat_map(|c| c.points.iter())
        .all(|p| p.tip[0].abs() < 1.47 + 1e-6 && p.tip[1].abs() < 3.83 + 1e-6);
    f9.check(
        "the slice has solutions only for |x| < 1.47 and |y| < 3.83 (docs/conventions.md)",
        format!("{inside_box}"),
        inside_box,
    );
    let folds: Vec<&Curve> = t9
        .curves
        .iter()
        .filter(|c| c.kind == CurveKind::Fold)
        .collect();
    ctx.picture(
        &mut f9,
        "figure-9",
        &regions_scene(
            &spatial,
            &regions,
            &folds,
            Some(plane),
            "figure-9: regions, z = 1",
        ),
    )?;
    let all_curves: Vec<&Curve> = t9.curves.iter().collect();
    ctx.picture(
        &mut f9,
        "figure-9-traces",
        &trace_scene(
            &spatial,
            &all_curves,
            Some(plane),
            None,
            "figure-9: traces, z = 1",
        ),
    )?;
    ctx.golden(&mut f9, "figure-9", &json!({
        "regions": regions.regions.iter().map(|g| json!({"label": g.label, "all": g.all, "stable": g.stable, "area": approx(g.area, 0.02)})).collect::<Vec<_>>(),
        "curves": trace_golden(&t9)["curves"].clone(),
    }))?;
    f9.seconds = t0.elapsed().as_secs_f64();
    figs.push(f9);

    // Figure 10.
    let t0 = Instant::now();
    let mut f10 = Figure::new(
        "figure-10",
        "Two zero-torque configurations of the spatial arm reach (0.9, -2.6, 1.0) with joint 1 failed (the letter a of Figure 9); both are stable.",
    );
    let at = [0.9, -2.6, 1.0];
    let solver = PointSolver::new(&f1, MethodChoice::Automatic, SolveOptions::default());
    let h = solver.solve(&at).map_err(|e| e.to_string())?;
    let stable = h.stable_count();
    f10.check(
        "two configurations, both stable, by homotopy continuation: complete and certified",
        format!(
            "{} configurations, {stable} stable ({}, {} paths, complete {})",
            h.rests.len(),
            h.method.as_str(),
            h.paths.map_or(0, |p| p.0),
            h.complete
        ),
        h.rests.len() == 2 && stable == 2 && h.method == Method::Homotopy && h.complete,
    );
    let s = solve_zero_torque(&f1, &at, &SolveOptions::default()).map_err(|e| e.to_string())?;
    let agree = s.solutions.len() == h.rests.len()
        && h.rests.iter().all(|r| {
            s.solutions
                .iter()
                .any(|n| spatial.same_configuration(&n.q, &r.q, 1e-7))
        });
    f10.check(
        "the numeric solver finds the same two",
        format!(
            "{} configurations ({} of {} starts converged)",
            s.solutions.len(),
            s.converged,
            s.starts
        ),
        agree,
    );
    let point_region = regions
        .regions
        .iter()
        .find(|g| inside(&g.boundary, [0.9, -2.6]))
        .map(|g| g.all);
    f10.check(
        "the point lies in the region of 2 solutions",
        format!("{point_region:?}"),
        point_region == Some(2),
    );
    let qs: Vec<Vec<f64>> = h.rests.iter().map(|x| x.q.clone()).collect();
    let marks = Marks {
        failed: Some(f1.joint()),
        target: Some(Vec3::new(0.9, -2.6, 1.0)),
        on_stop: Vec::new(),
    };
    let scene = arms_scene(
        &spatial,
        &qs,
        &marks,
        View::Top,
        "figure-10: x-y projection",
    )
    .map_err(|e| e.to_string())?;
    ctx.picture(&mut f10, "figure-10", &scene)?;
    ctx.golden(
        &mut f10,
        "figure-10",
        &json!({"solutions": h.rests.len(), "stable": stable}),
    )?;
    f10.seconds = t0.elapsed().as_secs_f64();
    figs.push(f10);

    for k in [2, 1] {
        figs.push(limits_figure(&mut ctx, k)?);
    }
    figs.push(panda_stop_figure(&mut ctx, root)?);

    let seconds = start.elapsed().as_secs_f64();
    let pass = figs.iter().all(Figure::pass);
    // Reports.
    let report = json!({ "mode": if quick { "quick" } else { "full" }, "pass": pass, "seconds": seconds, "figures": figs });
    std::fs::write(
        out.join("report.json"),
        serde_json::to_string_pretty(&report).map_err(|e| e.to_string())? + "\n",
    )
    .map_err(|e| e.to_string())?;
    let mut md = format!(
        "# Paper-figure regression ({} mode)\n\n{} in {seconds:.1} s.\n\n",
        if quick { "quick" } else { "full" },
        if pass {
            "All checks pass"
        } else {
            "SOME CHECKS FAIL"
        }
    );
    for f in &figs {
        md.push_str(&format!(
            "## {} ({})\n\n**Paper:** {}\n\n| check | found | |\n|---|---|---|\n",
            f.id,
            if f.pass() { "pass" } else { "FAIL" },
            f.paper
        ));
        for c in &f.checks {
            md.push_str(&format!(
                "| {} | {} | {} |\n",
                c.what,
                c.found.replace('|', "/"),
                if c.pass { "pass" } else { "**FAIL**" }
            ));
        }
        md.push('\n');
        for p in &f.pictures {
            md.push_str(&format!("![{p}]({p})\n"));
        }
        md.push('\n');
    }
    std::fs::write(out.join("report.md"), md).map_err(|e| e.to_string())?;
    if bless {
        if ctx.blessed.is_empty() {
            eprintln!("xtask figures: golden files unchanged");
        } else {
            eprintln!("xtask figures: golden files rewritten; what changed:");
            for b in &ctx.blessed {
                eprintln!("  {b}");
            }
        }
    }
    eprintln!(
        "xtask figures: report in {} ({seconds:.1} s)",
        out.join("report.md").display()
    );
    if !pass {
        eprintln!("xtask figures: failed:");
        for f in &figs {
            for c in f.checks.iter().filter(|c| !c.pass) {
                eprintln!("  {}: {} (found {})", f.id, c.what, c.found);
            }
        }
    }
    Ok(pass)
}

/// Joint limits and hard stops (not in the paper): the paper's planar arm with limits
/// `[-pi/2, pi/2]` on every joint, joint `k` failed: the map, the traces over it both ways and
/// the regions against it, with the model's conditions checked on the map's solutions.
fn limits_figure(ctx: &mut Ctx, k: usize) -> Result<Figure, String> {
    let t0 = Instant::now();
    let id = format!("limits-joint-{k}");
    let mut fig = Figure::new(
        &id,
        "Not in the paper (which assumes no limits): the paper's planar arm with limits [-pi/2, pi/2] on every joint. The failed joint rests freely between its stops or on a stop that gravity pushes it into; the trace has fold, joint-limit, stop, stop-limit and release curves and bounds the map's counts; the regions carry them.",
    );
    let c = arm("paper-planar-limited")?;
    let fk = failure(&c, k)?;
    let pf = planar(&fk)?;
    let map = map_of(&fk, ctx.grid_n())?;
    // The model's conditions on the solutions of every fourth cell.
    let (mut outside, mut wrong_sign, mut free, mut stops, mut only_stop) = (0, 0, 0, 0, None);
    let g = map.grid;
    for j in (0..g.n()).step_by(4) {
        for i in (0..g.n()).step_by(4) {
            let p = [g.x(i), g.y(j)];
            let SolutionSet::Finite(sols) = pf.solve(p).map_err(|e| e.to_string())? else {
                return Err(format!("infinitely many rests at {p:?}"));
            };
            for s in &sols {
                if !c.within_limits(&s.q) {
                    outside += 1;
                }
                if s.rest.is_stop() {
                    stops += 1;
                    if !fk.torque_holds(s.rest, s.torque) || !s.stable {
                        wrong_sign += 1;
                    }
                } else {
                    free += 1;
                }
            }
            if only_stop.is_none() && !sols.is_empty() && sols.iter().all(|s| s.rest.is_stop()) {
                only_stop = Some((p, sols));
            }
        }
    }
    fig.check(
        "no rest outside the limits; every stop rest stable and pushed into its stop",
        format!("{free} free and {stops} stop rests: {outside} outside, {wrong_sign} not pushed"),
        outside == 0 && wrong_sign == 0 && free > 0 && stops > 0,
    );
    fig.check(
        "points whose only rests are on a stop exist",
        match &only_stop {
            Some((p, s)) => format!(
                "({:.3}, {:.3}): {} rests, all on a stop",
                p[0],
                p[1],
                s.len()
            ),
            None => "none".into(),
        },
        only_stop.is_some(),
    );
    ctx.picture(
        &mut fig,
        &format!("{id}-map"),
        &map_scene(
            &map,
            &c,
            true,
            &format!("{id}: stable rests, joint {k} failed"),
        ),
    )?;
    if let Some((p, sols)) = &only_stop {
        let qs: Vec<Vec<f64>> = sols.iter().map(|s| s.q.to_vec()).collect();
        let marks = Marks {
            failed: Some(fk.joint()),
            target: Some(Vec3::new(p[0], p[1], 0.0)),
            on_stop: sols.iter().map(|s| s.rest.is_stop()).collect(),
        };
        let scene = arms_scene(
            &c,
            &qs,
            &marks,
            View::Top,
            &format!("{id}: rests on a stop"),
        )
        .map_err(|e| e.to_string())?;
        ctx.picture(&mut fig, &format!("{id}-stop-rests"), &scene)?;
    }
    let t = trace_of(&fk, None, ctx.starts())?;
    let kinds: std::collections::BTreeSet<&str> =
        t.curves.iter().map(|c| c.kind.as_str()).collect();
    let ended = t
        .curves
        .iter()
        .all(|c| c.closed() || (c.ends[0].meets_limit() && c.ends[1].meets_limit()));
    fig.check(
        "every curve closes or ends where it meets a limit, a stop or a release",
        format!("{} curves of kinds {kinds:?}", t.curves.len()),
        ended
            && ["fold", "joint_limit", "stop", "stop_limit", "release"]
                .iter()
                .all(|k| kinds.contains(k)),
    );
    let inner_tips = traced_tips(&t, true, false);
    let off = off_border(&pf, &inner_tips, true);
    fig.check(
        "every traced point changing the stable count (but the ends, where curves meet) lies on a border of the map's stable counts",
        format!("{off} of {} points off a border", inner_tips.len().div_ceil(3)),
        off == 0 && !inner_tips.is_empty(),
    );
    let stable_tips = traced_tips(&t, true, true);
    let all_tips = traced_tips(&t, false, true);
    for (what, counts, tips) in [
        ("stable", &map.stable, &stable_tips),
        ("all", &map.all, &all_tips),
    ] {
        let (border, far) = far_border_cells(&map, counts, tips);
        fig.check(
            &format!("every border cell of the map of {what} counts lies within two cells of a traced curve"),
            format!("{far} of {border} border cells farther"),
            far == 0 && border > 0,
        );
    }
    let regions = classify(&fk, &t, &RegionOptions::default()).map_err(|e| e.to_string())?;
    check_regions_against_map(&mut fig, &regions, &map);
    let curves: Vec<&Curve> = t.curves.iter().collect();
    ctx.picture(
        &mut fig,
        &format!("{id}-trace"),
        &trace_scene(
            &c,
            &curves,
            None,
            Some(&map),
            &format!("{id}: traces, joint {k} failed"),
        ),
    )?;
    ctx.picture(
        &mut fig,
        &format!("{id}-regions"),
        &regions_scene(
            &c,
            &regions,
            &curves,
            None,
            &format!("{id}: regions, joint {k} failed"),
        ),
    )?;
    let mut region_counts: Vec<(usize, usize, usize)> = regions
        .regions
        .iter()
        .map(|r| (r.all, r.stable, r.on_stop))
        .collect();
    region_counts.sort_unstable();
    ctx.golden(
        &mut fig,
        &id,
        &json!({
            "n": map.grid.n(),
            "stable": rows(&map.stable),
            "all": rows(&map.all),
            "trace": trace_golden(&t),
            "regions": region_counts,
        }),
    )?;
    fig.seconds = t0.elapsed().as_secs_f64();
    Ok(fig)
}

/// A real arm with limits: the Panda with joint 4 (the elbow) failed. Its rests at a point lie
/// within its limits, and a point reached only with the elbow on a stop is found and drawn.
fn panda_stop_figure(ctx: &mut Ctx, root: &Path) -> Result<Figure, String> {
    use freeswing::gravity::GravityWorkspace;
    use freeswing::model::{LoadOptions, RestKind};
    use freeswing::rests::{MethodChoice, PointSolver};
    let t0 = Instant::now();
    let mut fig = Figure::new(
        "limits-panda-joint-4",
        "Not in the paper: the Franka Panda (fixtures/urdf/franka_panda) with joint 4 failed. Every rest found lies within the arm's limits, and at some points the only rests found hold the elbow on a stop (the arm is redundant: rests are samples of families).",
    );
    let path = root.join("fixtures/urdf/franka_panda/panda.urdf");
    let opts = LoadOptions {
        tip: Some("panda_hand_tcp".into()),
        ..Default::default()
    };
    let arm = freeswing::model::load(&path.to_string_lossy(), &opts)
        .map_err(|e| e.to_string())?
        .chain;
    let fk = failure(&arm, 4)?;
    let solver = PointSolver::new(
        &fk,
        MethodChoice::Numeric,
        SolveOptions {
            starts: 100,
            ..SolveOptions::default()
        },
    );
    let stops = *fk.stops().ok_or("the Panda's joint 4 has no limits")?;
    let mut ws = GravityWorkspace::new(&arm);
    // Configurations with the elbow on a stop that gravity pushes it into, drawn uniformly
    // within the limits by a fixed generator, give the candidate points.
    let mut state: u64 = 12345;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut outside, mut solved, mut found) = (0, 0, None);
    for trial in 0..200 {
        let mut q: Vec<f64> = arm
            .joints()
            .iter()
            .map(|j| {
                j.limits()
                    .map_or(0.0, |l| l.lower + (l.upper - l.lower) * uniform())
            })
            .collect();
        let rest = if trial % 2 == 0 {
            RestKind::LowerStop
        } else {
            RestKind::UpperStop
        };
        q[3] = if rest == RestKind::LowerStop {
            stops.lower
        } else {
            stops.upper
        };
        ws.update(&q).map_err(|e| e.to_string())?;
        if !fk.torque_holds(rest, ws.tau(fk.joint()).map_err(|e| e.to_string())?) {
            continue;
        }
        let t = *ws.kinematics().tip();
        let s = solver.solve(&[t.x, t.y, t.z]).map_err(|e| e.to_string())?;
        solved += 1;
        outside += s.rests.iter().filter(|r| !arm.within_limits(&r.q)).count();
        if !s.rests.is_empty() && s.rests.iter().all(|r| r.rest.is_stop()) {
            found = Some((t, s));
            break;
        }
    }
    fig.check(
        "every rest found lies within the Panda's limits",
        format!("{outside} outside, at {solved} points"),
        outside == 0 && solved > 0,
    );
    fig.check(
        "a point whose only rests found hold joint 4 on a stop",
        match &found {
            Some((t, s)) => format!(
                "({:.4}, {:.4}, {:.4}): {} rests, all on a stop",
                t.x,
                t.y,
                t.z,
                s.count()
            ),
            None => "none".into(),
        },
        found.is_some(),
    );
    if let Some((t, s)) = &found {
        let shown: Vec<_> = s.rests.iter().take(2).collect();
        let qs: Vec<Vec<f64>> = shown.iter().map(|r| r.q.clone()).collect();
        let marks = Marks {
            failed: Some(fk.joint()),
            target: Some(*t),
            on_stop: shown.iter().map(|r| r.rest.is_stop()).collect(),
        };
        let scene = arms_scene(
            &arm,
            &qs,
            &marks,
            View::Front,
            "limits-panda-joint-4: elbow on a stop",
        )
        .map_err(|e| e.to_string())?;
        ctx.picture(&mut fig, "limits-panda-joint-4", &scene)?;
        ctx.golden(
            &mut fig,
            "limits-panda-joint-4",
            &json!({"point": [approx(t.x, 1e-6), approx(t.y, 1e-6), approx(t.z, 1e-6)], "points_solved": solved}),
        )?;
    }
    fig.seconds = t0.elapsed().as_secs_f64();
    Ok(fig)
}
