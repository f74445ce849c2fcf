//! Pictures of voxel workspaces: sections through a point and a top view of column heights,
//! the failed arm beside the healthy one; and the failure-tolerance report's bar chart.

use super::{Anchor, Item, Rgb, Scene};
use freeswing_workspace::{Label, LabelGrid, Report};

/// Cells a stable rest reaches.
pub const STABLE: Rgb = Rgb(60, 120, 190);
/// Cells a neutral rest reaches, no stable one.
pub const NEUTRAL: Rgb = Rgb(120, 195, 170);
/// Cells only unstable rests reach.
pub const UNSTABLE: Rgb = Rgb(245, 170, 80);
/// Cells the healthy arm reaches.
pub const HEALTHY: Rgb = Rgb(150, 150, 150);
/// A locked joint's failure-tolerant share (the report's bars beside each joint's).
pub const LOCKED: Rgb = Rgb(200, 90, 90);
/// A braked joint's share.
pub const BRAKED: Rgb = Rgb(140, 100, 180);

const PANEL: f64 = 300.0;
const GAP: f64 = 60.0;
const TOP: f64 = 70.0;

/// A section of the grid: the two axes shown (0 x, 1 y, 2 z) and the fixed index on the third.
#[derive(Clone, Copy)]
struct Section {
    across: usize,
    up: usize,
    fixed: Option<(usize, usize)>,
}

fn axis_name(a: usize) -> &'static str {
    ["x", "y", "z"][a]
}

/// The cell index of the grid `g` at coordinates `c`.
fn index(g: &LabelGrid, c: [usize; 3]) -> usize {
    let [nx, ny, _] = g.grid.dims();
    c[0] + nx * (c[1] + ny * c[2])
}

/// Draws `section` of `g` into the square at `(x0, y0)`: each cell's colour from `colour`
/// (None: not drawn), runs along a row merged into one rectangle.
fn panel(
    items: &mut Vec<Item>,
    g: &LabelGrid,
    section: Section,
    origin: (f64, f64),
    colour: &dyn Fn(u8) -> Option<Rgb>,
    title: &str,
) {
    let dims = g.grid.dims();
    let (na, nu) = (dims[section.across], dims[section.up]);
    let cell = PANEL / na.max(nu) as f64;
    let (x0, y0) = origin;
    items.push(Item::Rect(x0, y0, PANEL, PANEL, Rgb::WHITE));
    for v in 0..nu {
        let mut a = 0;
        while a < na {
            let value = |a: usize| {
                let mut c = [0usize; 3];
                c[section.across] = a;
                c[section.up] = v;
                if let Some((axis, k)) = section.fixed {
                    c[axis] = k;
                }
                g.labels[index(g, c)]
            };
            let b = value(a);
            let start = a;
            while a < na && value(a) == b {
                a += 1;
            }
            if let Some(rgb) = colour(b) {
                let px = x0 + start as f64 * cell;
                let py = y0 + PANEL - (v + 1) as f64 * cell;
                items.push(Item::Rect(px, py, (a - start) as f64 * cell, cell, rgb));
            }
        }
    }
    let frame = vec![
        (x0, y0),
        (x0 + PANEL, y0),
        (x0 + PANEL, y0 + PANEL),
        (x0, y0 + PANEL),
        (x0, y0),
    ];
    items.push(Item::Line(frame, Rgb(80, 80, 80), 1.0));
    items.push(Item::Text(
        (x0 + PANEL / 2.0, y0 - 10.0),
        title.into(),
        13.0,
        Rgb::BLACK,
        Anchor::Middle,
    ));
    let lo = g.grid.origin();
    let step = g.grid.step();
    let span = |axis: usize| {
        let a = lo[axis];
        (a, a + dims[axis] as f64 * step)
    };
    let (a0, a1) = span(section.across);
    let (u0, u1) = span(section.up);
    let small = |items: &mut Vec<Item>, at: (f64, f64), t: String, anchor: Anchor| {
        items.push(Item::Text(at, t, 11.0, Rgb(60, 60, 60), anchor));
    };
    let axis = axis_name(section.across);
    let up = axis_name(section.up);
    small(
        items,
        (x0, y0 + PANEL + 14.0),
        format!("{a0:.2}"),
        Anchor::Start,
    );
    small(
        items,
        (x0 + PANEL, y0 + PANEL + 14.0),
        format!("{a1:.2} m"),
        Anchor::End,
    );
    small(
        items,
        (x0 + PANEL / 2.0, y0 + PANEL + 14.0),
        format!("{axis} ->"),
        Anchor::Middle,
    );
    small(
        items,
        (x0 - 4.0, y0 + PANEL),
        format!("{u0:.2}"),
        Anchor::End,
    );
    small(
        items,
        (x0 - 4.0, y0 + 10.0),
        format!("{u1:.2}"),
        Anchor::End,
    );
    small(
        items,
        (x0 - 4.0, y0 + PANEL / 2.0),
        format!("{up} ^"),
        Anchor::End,
    );
}

/// The top view: per column (x, y), how many cells of at least `at_least` it holds, as a grey
/// level (darker is taller), into a new label-like grid drawn with `panel`.
fn column_heights(g: &LabelGrid, at_least: Label) -> (LabelGrid, usize) {
    let [nx, ny, nz] = g.grid.dims();
    let mut heights = vec![0usize; nx * ny];
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                if g.labels[index(g, [i, j, k])] >= at_least as u8 {
                    heights[i + nx * j] += 1;
                }
            }
        }
    }
    let top = heights.iter().copied().max().unwrap_or(0).max(1);
    // 1..=255 levels by height (0 stays empty).
    let labels: Vec<u8> = heights
        .iter()
        .map(|&h| {
            if h == 0 {
                0
            } else {
                (1 + (h * 254) / top).min(255) as u8
            }
        })
        .collect();
    let mut out = g.clone();
    out.labels = labels;
    // A one-layer view: index() with k = 0 reads the first nx * ny bytes.
    (out, top)
}

fn grey(level: u8) -> Option<Rgb> {
    (level > 0).then(|| {
        let v = 235 - (u32::from(level) * 200 / 255) as u8;
        Rgb(v, v, v)
    })
}

/// The failed arm's workspace (top row) beside the healthy arm's (bottom row): sections x-y at
/// `at.z`, x-z at `at.y` and y-z at `at.x`, and the top view of column heights (how much of
/// each vertical column is reached, darker taller). A planar grid is one panel per arm. For a
/// locked joint (`mode`, docs/failure-modes.md) the failed arm's panels and the legend say what
/// the locked arm reaches (there is no stability to tell).
pub fn workspace_scene(
    failed: &LabelGrid,
    healthy: &LabelGrid,
    at: [f64; 3],
    title: &str,
    mode: crate::FailureMode,
) -> Scene {
    let locked = mode != crate::FailureMode::Free;
    let braked = matches!(mode, crate::FailureMode::Braked { .. });
    let g = &failed.grid;
    let planar = g.is_planar();
    let cols = if planar { 2 } else { 4 };
    let rows = if planar { 1 } else { 2 };
    let width = (GAP + cols as f64 * (PANEL + GAP)) as u32;
    let height = (TOP + rows as f64 * (PANEL + GAP) + 60.0) as u32;
    let mut scene = Scene::new(width, height);
    scene.items.push(Item::Text(
        (f64::from(width) / 2.0, 28.0),
        title.into(),
        16.0,
        Rgb::BLACK,
        Anchor::Middle,
    ));
    let failed_colour = |b: u8| match Label::from_byte(b) {
        Label::Stable => Some(STABLE),
        Label::Neutral => Some(NEUTRAL),
        Label::Unstable => Some(UNSTABLE),
        Label::Unreachable => None,
    };
    let healthy_colour = |b: u8| (b > 0).then_some(HEALTHY);
    let cell_at = |axis: usize| {
        let k = ((at[axis] - g.origin()[axis]) / g.step()).floor();
        (k.max(0.0) as usize).min(g.dims()[axis] - 1)
    };
    if planar {
        let s = Section {
            across: 0,
            up: 1,
            fixed: None,
        };
        panel(
            &mut scene.items,
            failed,
            s,
            (GAP, TOP),
            &failed_colour,
            if braked {
                "with the joint braked"
            } else if locked {
                "with the joint locked"
            } else {
                "after the failure"
            },
        );
        panel(
            &mut scene.items,
            healthy,
            s,
            (GAP + PANEL + GAP, TOP),
            &healthy_colour,
            "healthy arm",
        );
    } else {
        let sections = [
            (
                Section {
                    across: 0,
                    up: 1,
                    fixed: Some((2, cell_at(2))),
                },
                format!("z = {:.2} m", at[2]),
            ),
            (
                Section {
                    across: 0,
                    up: 2,
                    fixed: Some((1, cell_at(1))),
                },
                format!("y = {:.2} m", at[1]),
            ),
            (
                Section {
                    across: 1,
                    up: 2,
                    fixed: Some((0, cell_at(0))),
                },
                format!("x = {:.2} m", at[0]),
            ),
        ];
        for (row, (grid, colour, name)) in [
            (
                failed,
                &failed_colour as &dyn Fn(u8) -> Option<Rgb>,
                "failed",
            ),
            (
                healthy,
                &healthy_colour as &dyn Fn(u8) -> Option<Rgb>,
                "healthy",
            ),
        ]
        .into_iter()
        .enumerate()
        {
            let y = TOP + row as f64 * (PANEL + GAP);
            for (c, (s, t)) in sections.iter().enumerate() {
                let x = GAP + c as f64 * (PANEL + GAP);
                panel(
                    &mut scene.items,
                    grid,
                    *s,
                    (x, y),
                    colour,
                    &format!("{name}: section {t}"),
                );
            }
            let (heights, top) = column_heights(grid, Label::Stable);
            let top_view = Section {
                across: 0,
                up: 1,
                fixed: Some((2, 0)),
            };
            panel(
                &mut scene.items,
                &heights,
                top_view,
                (GAP + 3.0 * (PANEL + GAP), y),
                &grey,
                &format!(
                    "{name}: {} column height (up to {:.2} m)",
                    if row == 0 { "stable" } else { "reached" },
                    top as f64 * g.step()
                ),
            );
        }
    }
    let legend_y = f64::from(height) - 30.0;
    let entries: &[(Rgb, &str)] = if braked {
        &[
            (STABLE, "reachable with the joint braked"),
            (HEALTHY, "reached by the healthy arm"),
        ]
    } else if locked {
        &[
            (STABLE, "reachable with the joint locked"),
            (HEALTHY, "reached by the healthy arm"),
        ]
    } else {
        &[
            (STABLE, "reachable with a stable rest"),
            (NEUTRAL, "at best with a neutral rest"),
            (UNSTABLE, "only with unstable rests"),
            (HEALTHY, "reached by the healthy arm"),
        ]
    };
    // The entries share the width (four did not fit a planar arm's two panels).
    let spacing = (f64::from(width) - 2.0 * GAP) / entries.len() as f64;
    let mut x = GAP;
    for &(rgb, text) in entries {
        scene
            .items
            .push(Item::Rect(x, legend_y - 11.0, 14.0, 14.0, rgb));
        scene.items.push(Item::Text(
            (x + 20.0, legend_y),
            text.into(),
            12.0,
            Rgb::BLACK,
            Anchor::Start,
        ));
        x += spacing;
    }
    scene
}

/// The report's bar chart: per joint, the share of the healthy workspace still reachable with a
/// stable rest (dark) and only unstably (light), the worst joint marked.
pub fn report_scene(report: &Report) -> Scene {
    let arm = &report.subject.arm;
    let n = report.joints.len().max(1);
    let bar = 48.0;
    // Beside each joint's free-swinging bar, one narrow bar per other mode covered.
    let extra: Vec<(Rgb, &str)> = [
        (report.modes.locked.is_some(), LOCKED, "locked at any value"),
        (report.modes.braked.is_some(), BRAKED, "braked"),
    ]
    .into_iter()
    .filter(|m| m.0)
    .map(|m| (m.1, m.2))
    .collect();
    let narrow = 22.0;
    let group = bar + extra.len() as f64 * (narrow + 3.0);
    let left = 70.0;
    let height = if extra.is_empty() { 420.0 } else { 445.0 };
    let base = 360.0;
    let width =
        (left + n as f64 * (group + 24.0) + 40.0).max(if extra.is_empty() { 420.0 } else { 560.0 });
    let mut scene = Scene::new(width as u32, height as u32);
    scene.items.push(Item::Text(
        (width / 2.0, 28.0),
        if extra.is_empty() {
            format!("{arm}: workspace left after each joint fails")
        } else {
            format!(
                "{arm}: workspace left after each joint fails: swinging freely, {}",
                extra.iter().map(|e| e.1).collect::<Vec<_>>().join(", ")
            )
        },
        15.0,
        Rgb::BLACK,
        Anchor::Middle,
    ));
    let h = report.healthy.measure.estimate;
    let scale = base - 60.0;
    for pct in [0, 25, 50, 75, 100] {
        let y = base - scale * f64::from(pct) / 100.0;
        scene.items.push(Item::Line(
            vec![(left - 5.0, y), (width - 20.0, y)],
            Rgb(220, 220, 220),
            1.0,
        ));
        scene.items.push(Item::Text(
            (left - 8.0, y + 4.0),
            format!("{pct} %"),
            11.0,
            Rgb(60, 60, 60),
            Anchor::End,
        ));
    }
    let worst = report.worst_joint;
    for (i, j) in report.joints.iter().enumerate() {
        let x = left + 12.0 + i as f64 * (group + 24.0);
        let share = |v: f64| {
            if h > 0.0 {
                (v / h).clamp(0.0, 1.0)
            } else {
                0.0
            }
        };
        let s = share(j.retention.stable.estimate);
        let n = share(j.retention.held.estimate).max(s);
        let r = share(j.retention.reachable.estimate).max(n);
        for (top, bottom, rgb) in [(r, n, UNSTABLE), (n, s, NEUTRAL)] {
            scene.items.push(Item::Rect(
                x,
                base - scale * top,
                bar,
                scale * (top - bottom),
                rgb,
            ));
        }
        scene
            .items
            .push(Item::Rect(x, base - scale * s, bar, scale * s, STABLE));
        scene.items.push(Item::Text(
            (x + bar / 2.0, base - scale * s - 6.0),
            format!("{:.0} %", 100.0 * s),
            11.0,
            Rgb::BLACK,
            Anchor::Middle,
        ));
        let shares = [
            j.locked.as_ref().map(|l| l.retained),
            j.braked.as_ref().map(|b| b.retained),
        ];
        for (m, v) in shares.into_iter().flatten().enumerate() {
            let v = v.clamp(0.0, 1.0);
            let xm = x + bar + 3.0 + m as f64 * (narrow + 3.0);
            scene.items.push(Item::Rect(
                xm,
                base - scale * v,
                narrow,
                scale * v,
                extra[m].0,
            ));
            scene.items.push(Item::Text(
                (xm + narrow / 2.0, base - scale * v - 6.0),
                format!("{:.0}", 100.0 * v),
                9.0,
                Rgb::BLACK,
                Anchor::Middle,
            ));
        }
        let name = if worst == Some(j.joint) {
            format!("joint {} (worst)", j.joint)
        } else {
            format!("joint {}", j.joint)
        };
        scene.items.push(Item::Text(
            (x + group / 2.0, base + 18.0),
            name,
            11.0,
            Rgb::BLACK,
            Anchor::Middle,
        ));
    }
    let y = if extra.is_empty() {
        height - 20.0
    } else {
        height - 40.0
    };
    // A swatch and its name per entry: the free-swinging labels on one line, the other modes
    // below.
    let mut entry = |x: f64, y: f64, rgb: Rgb, name: &str| {
        scene.items.push(Item::Rect(x, y - 11.0, 14.0, 14.0, rgb));
        scene.items.push(Item::Text(
            (x + 20.0, y),
            name.into(),
            12.0,
            Rgb::BLACK,
            Anchor::Start,
        ));
    };
    entry(left, y, STABLE, "stable");
    entry(left + 80.0, y, NEUTRAL, "neutral");
    entry(
        left + 170.0,
        y,
        UNSTABLE,
        "only unstably (shares of the healthy volume)",
    );
    let mut xl = left;
    for (rgb, name) in &extra {
        entry(xl, y + 22.0, *rgb, name);
        xl += 40.0 + 7.0 * name.len() as f64;
    }
    scene
}
