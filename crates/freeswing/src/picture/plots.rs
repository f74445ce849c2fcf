//! The figures: solution-count maps in the paper's style (Figures 2 and 3) and arm poses
//! (Figure 4), with axes in metres.

use super::{Anchor, Item, Rgb, Scene};
use freeswing_model::{Chain, JointIndex, Kinematics};
use freeswing_regions::SolutionMap;

const LEFT: f64 = 70.0;
const TOP: f64 = 40.0;
const SIDE: f64 = 640.0;
const RIGHT: f64 = 240.0;
const BOTTOM: f64 = 60.0;

/// A square plot area mapping a world rectangle to pixels.
pub struct Plot {
    extent: [f64; 4],
    scene: Scene,
    labels: (String, String),
}

/// The paper's shades: white for 0, light grey for 2, dark grey for 4; colours for other counts.
pub fn count_colour(c: u8) -> Rgb {
    match c {
        0 => Rgb::WHITE,
        2 => Rgb(200, 200, 200),
        4 => Rgb(110, 110, 110),
        1 => Rgb(250, 200, 120),
        3 => Rgb(120, 170, 230),
        5 => Rgb(230, 120, 120),
        6 => Rgb(120, 200, 140),
        8 => Rgb(170, 120, 210),
        _ => Rgb(60, 60, 160),
    }
}

fn nice_step(span: f64) -> f64 {
    let raw = span / 8.0;
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag)
}

fn label(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" { "0".into() } else { s }
}

impl Plot {
    /// A plot of `extent = [xmin, xmax, ymin, ymax]` (drawn square) with a title.
    pub fn new(extent: [f64; 4], title: &str) -> Plot {
        let mut scene = Scene::new((LEFT + SIDE + RIGHT) as u32, (TOP + SIDE + BOTTOM) as u32);
        scene.items.push(Item::Text(
            (LEFT + SIDE / 2.0, TOP / 2.0),
            title.into(),
            16.0,
            Rgb::BLACK,
            Anchor::Middle,
        ));
        Plot {
            extent,
            scene,
            labels: ("x [m]".into(), "y [m]".into()),
        }
    }

    /// Replaces the axis labels (default `x [m]`, `y [m]`).
    pub fn axis_labels(&mut self, x: &str, y: &str) {
        self.labels = (x.into(), y.into());
    }

    /// World to pixel coordinates.
    pub fn px(&self, x: f64, y: f64) -> (f64, f64) {
        let [a, b, c, d] = self.extent;
        (
            LEFT + (x - a) / (b - a) * SIDE,
            TOP + SIDE - (y - c) / (d - c) * SIDE,
        )
    }

    /// Pixels per metre along x.
    pub fn scale(&self) -> f64 {
        SIDE / (self.extent[1] - self.extent[0])
    }

    /// Adds an item.
    pub fn push(&mut self, item: Item) {
        self.scene.items.push(item);
    }

    /// A world-coordinate polyline.
    pub fn line(&mut self, pts: &[(f64, f64)], colour: Rgb, width: f64) {
        let p = pts.iter().map(|&(x, y)| self.px(x, y)).collect();
        self.push(Item::Line(p, colour, width));
    }

    /// A world-coordinate filled polygon.
    pub fn polygon(&mut self, pts: &[(f64, f64)], colour: Rgb) {
        let p = pts.iter().map(|&(x, y)| self.px(x, y)).collect();
        self.push(Item::Polygon(p, colour));
    }

    /// A world-coordinate text.
    pub fn text(&mut self, at: (f64, f64), text: &str, size: f64) {
        let p = self.px(at.0, at.1);
        self.push(Item::Text(p, text.into(), size, Rgb::BLACK, Anchor::Middle));
    }

    /// Frame, ticks and labels in metres, and the base marker at the origin.
    pub fn finish(mut self) -> Scene {
        let [a, b, c, d] = self.extent;
        let grey = Rgb(80, 80, 80);
        let frame = vec![
            (LEFT, TOP),
            (LEFT + SIDE, TOP),
            (LEFT + SIDE, TOP + SIDE),
            (LEFT, TOP + SIDE),
            (LEFT, TOP),
        ];
        self.push(Item::Line(frame, grey, 1.0));
        let step = nice_step(b - a);
        let mut t = (a / step).ceil() * step;
        while t <= b + 1e-9 {
            let (x, _) = self.px(t, c);
            self.push(Item::Line(
                vec![(x, TOP + SIDE), (x, TOP + SIDE + 6.0)],
                grey,
                1.0,
            ));
            self.push(Item::Text(
                (x, TOP + SIDE + 18.0),
                label(t),
                12.0,
                Rgb::BLACK,
                Anchor::Middle,
            ));
            t += step;
        }
        let step = nice_step(d - c);
        let mut t = (c / step).ceil() * step;
        while t <= d + 1e-9 {
            let (_, y) = self.px(a, t);
            self.push(Item::Line(vec![(LEFT - 6.0, y), (LEFT, y)], grey, 1.0));
            self.push(Item::Text(
                (LEFT - 10.0, y),
                label(t),
                12.0,
                Rgb::BLACK,
                Anchor::End,
            ));
            t += step;
        }
        self.push(Item::Text(
            (LEFT + SIDE / 2.0, TOP + SIDE + 42.0),
            "x [m]".into(),
            14.0,
            Rgb::BLACK,
            Anchor::Middle,
        ));
        self.push(Item::Text(
            (LEFT - 10.0, TOP - 14.0),
            "y [m]".into(),
            14.0,
            Rgb::BLACK,
            Anchor::Middle,
        ));
        // The base.
        if a < 0.0 && b > 0.0 && c < 0.0 && d > 0.0 {
            let (x, y) = self.px(0.0, 0.0);
            self.push(Item::Rect(x - 5.0, y - 5.0, 10.0, 10.0, Rgb::BLACK));
            self.push(Item::Text(
                (x + 9.0, y + 12.0),
                "base".into(),
                11.0,
                Rgb::BLACK,
                Anchor::Start,
            ));
        }
        self.scene
    }

    /// A heading over the legend.
    pub fn heading(&mut self, text: &str) {
        let (x, y) = (LEFT + SIDE + 20.0, TOP + 20.0);
        self.push(Item::Text(
            (x, y),
            text.into(),
            12.0,
            Rgb::BLACK,
            Anchor::Start,
        ));
    }

    /// A legend entry (swatch and text) in the right margin, `row` from the top.
    pub fn legend(&mut self, row: usize, colour: Rgb, text: &str) {
        let y = TOP + 20.0 + row as f64 * 26.0;
        let x = LEFT + SIDE + 20.0;
        self.push(Item::Rect(x, y - 8.0, 18.0, 16.0, Rgb(60, 60, 60)));
        self.push(Item::Rect(x + 1.0, y - 7.0, 16.0, 14.0, colour));
        self.push(Item::Text(
            (x + 26.0, y),
            text.into(),
            12.0,
            Rgb::BLACK,
            Anchor::Start,
        ));
    }
}

/// A solution-count map (stable or all counts) in the paper's style, with a legend of the counts
/// that occur.
pub fn map_scene(map: &SolutionMap, stable: bool, title: &str) -> Scene {
    let mut plot = Plot::new(map.grid.extent(), title);
    let g = map.grid;
    let counts = if stable { &map.stable } else { &map.all };
    let (dx, dy) = (g.dx(), g.dy());
    for (j, row) in counts.iter().enumerate() {
        let y0 = g.y(j) - dy / 2.0;
        let mut i = 0;
        while i < row.len() {
            let c = row[i];
            let start = i;
            while i < row.len() && row[i] == c {
                i += 1;
            }
            if c == 0 {
                continue;
            }
            let x0 = g.x(start) - dx / 2.0;
            let (px0, py1) = plot.px(x0, y0);
            let (px1, py0) = plot.px(x0 + dx * (i - start) as f64, y0 + dy);
            plot.push(Item::Rect(px0, py0, px1 - px0, py1 - py0, count_colour(c)));
        }
    }
    let mut present: Vec<u8> = counts.iter().flatten().copied().collect();
    present.sort_unstable();
    present.dedup();
    plot.heading(if stable {
        "stable solutions"
    } else {
        "solutions"
    });
    for (n, c) in present.iter().enumerate() {
        plot.legend(n + 1, count_colour(*c), &c.to_string());
    }
    plot.finish()
}

/// Colours for successive poses.
const POSE_COLOURS: [Rgb; 6] = [
    Rgb(30, 90, 180),
    Rgb(200, 60, 40),
    Rgb(40, 140, 60),
    Rgb(150, 60, 170),
    Rgb(210, 140, 20),
    Rgb(40, 150, 160),
];

/// Arm poses of a planar (or any, projected on x-y) chain: links as lines, centres of mass as
/// shaded disks, the failed joint ringed, and an optional target point.
pub fn arms_scene(
    chain: &Chain,
    poses: &[Vec<f64>],
    failed: Option<JointIndex>,
    point: Option<[f64; 2]>,
    title: &str,
) -> Result<Scene, freeswing_model::ModelError> {
    let r = chain.reach().unwrap_or(1.0) * 1.1;
    let mut plot = Plot::new([-r, r, -r, r], title);
    let mut kin = Kinematics::new(chain);
    for (n, q) in poses.iter().enumerate() {
        kin.update(q)?;
        let colour = POSE_COLOURS[n % POSE_COLOURS.len()];
        let mut pts: Vec<(f64, f64)> = kin.joint_origins().iter().map(|o| (o.x, o.y)).collect();
        pts.push((kin.tip().x, kin.tip().y));
        plot.line(&pts, colour, 3.0);
        let s = plot.scale();
        for (i, c) in kin.coms().iter().enumerate() {
            let m = chain.joints()[i].link().mass;
            if m > 0.0 {
                let p = plot.px(c.x, c.y);
                plot.push(Item::Disk(
                    p,
                    (0.06 * s).clamp(3.0, 9.0),
                    Rgb(150, 150, 150),
                    Some(colour),
                ));
            }
        }
        for (i, o) in kin.joint_origins().iter().enumerate() {
            let p = plot.px(o.x, o.y);
            if failed.is_some_and(|k| k.get() == i) {
                plot.push(Item::Disk(p, 7.0, Rgb::WHITE, Some(Rgb(220, 0, 0))));
            } else {
                plot.push(Item::Disk(p, 3.0, colour, None));
            }
        }
        plot.legend(n, colour, &format!("pose {}", n + 1));
    }
    if let Some([x, y]) = point {
        let (px, py) = plot.px(x, y);
        plot.push(Item::Line(
            vec![(px - 7.0, py - 7.0), (px + 7.0, py + 7.0)],
            Rgb::BLACK,
            2.0,
        ));
        plot.push(Item::Line(
            vec![(px - 7.0, py + 7.0), (px + 7.0, py - 7.0)],
            Rgb::BLACK,
            2.0,
        ));
    }
    if let Some(k) = failed {
        plot.legend(
            poses.len(),
            Rgb::WHITE,
            &format!("failed joint {}", k.number()),
        );
    }
    Ok(plot.finish())
}

/// In-plane coordinates of a tip: the slice's for spatial arms, x and y for planar ones.
fn slice_xy(plane: Option<freeswing_trace::Plane>, tip: &[f64; 3]) -> (f64, f64) {
    let v = freeswing_model::Vec3::new(tip[0], tip[1], tip[2]);
    match plane {
        Some(pl) => {
            let c = pl.project(&v);
            (c[0], c[1])
        }
        None => (v.x, v.y),
    }
}

fn slice_labels(plot: &mut Plot, plane: Option<freeswing_trace::Plane>) {
    if let Some(p) = plane
        && p.normal().z.abs() < 0.9
    {
        let (u, v) = p.axes();
        let name = |a: &freeswing_model::Vec3| format!("({:.2}, {:.2}, {:.2}) [m]", a.x, a.y, a.z);
        plot.axis_labels(
            &format!("along {}", name(&u)),
            &format!("along {}", name(&v)),
        );
    }
}

fn curve_points(
    c: &freeswing_trace::Curve,
    plane: Option<freeswing_trace::Plane>,
) -> Vec<((f64, f64), bool)> {
    let mut pts: Vec<((f64, f64), bool)> = c
        .points
        .iter()
        .map(|p| (slice_xy(plane, &p.tip), p.stable))
        .collect();
    if c.closed()
        && let Some(&f) = pts.first()
    {
        pts.push(f);
    }
    pts
}

/// Traced curves in their plane: stable parts thick and dark, unstable parts thin and light,
/// stability-change curves orange; optionally over a map of stable counts (Figures 5-9).
pub fn trace_scene(
    reach: f64,
    curves: &[&freeswing_trace::Curve],
    plane: Option<freeswing_trace::Plane>,
    map: Option<&SolutionMap>,
    title: &str,
) -> Scene {
    let r = reach * 1.02;
    let mut plot = Plot::new([-r, r, -r, r], title);
    slice_labels(&mut plot, plane);
    if let Some(map) = map {
        let g = map.grid;
        for (j, row) in map.stable.iter().enumerate() {
            for (i, &c) in row.iter().enumerate() {
                if c > 0 {
                    let (x0, y1) = plot.px(g.x(i) - g.dx() / 2.0, g.y(j) - g.dy() / 2.0);
                    let (x1, y0) = plot.px(g.x(i) + g.dx() / 2.0, g.y(j) + g.dy() / 2.0);
                    plot.push(Item::Rect(x0, y0, x1 - x0, y1 - y0, count_colour(c)));
                }
            }
        }
    }
    for c in curves {
        let stability_curve = c.kind == freeswing_trace::CurveKind::Stability;
        let style = |stable: bool| {
            if stability_curve {
                (Rgb(220, 120, 20), 1.8)
            } else if stable {
                (Rgb(20, 20, 20), 2.5)
            } else {
                (Rgb(150, 150, 220), 1.2)
            }
        };
        let pts = curve_points(c, plane);
        let mut run: Vec<(f64, f64)> = Vec::new();
        let mut run_stable = pts.first().map(|p| p.1).unwrap_or(false);
        for (p, stable) in pts {
            if stable != run_stable {
                if let Some(&last) = run.last() {
                    let (colour, width) = style(run_stable);
                    plot.line(&run, colour, width);
                    run = vec![last];
                }
                run_stable = stable;
            }
            run.push(p);
        }
        if run.len() >= 2 {
            let (colour, width) = style(run_stable);
            plot.line(&run, colour, width);
        }
    }
    plot.legend(0, Rgb(20, 20, 20), "stable");
    plot.legend(1, Rgb(150, 150, 220), "unstable");
    plot.legend(2, Rgb(220, 120, 20), "stability change");
    plot.finish()
}

/// Regions filled by their count of all solutions, their bounding curves, and their letters
/// (Figure 9).
pub fn regions_scene(
    reach: f64,
    regions: &freeswing_regions::Regions,
    curves: &[&freeswing_trace::Curve],
    plane: Option<freeswing_trace::Plane>,
    title: &str,
) -> Scene {
    let r = reach * 1.02;
    let mut plot = Plot::new([-r, r, -r, r], title);
    slice_labels(&mut plot, plane);
    let mut order: Vec<usize> = (0..regions.regions.len()).collect();
    order.sort_by(|&a, &b| regions.regions[b].area.total_cmp(&regions.regions[a].area));
    for &i in &order {
        let g = &regions.regions[i];
        let pts: Vec<(f64, f64)> = g.boundary.iter().map(|p| (p[0], p[1])).collect();
        plot.polygon(&pts, count_colour(u8::try_from(g.all).unwrap_or(u8::MAX)));
    }
    for c in curves {
        let pts: Vec<(f64, f64)> = curve_points(c, plane).into_iter().map(|p| p.0).collect();
        plot.line(&pts, Rgb(30, 30, 30), 1.2);
    }
    for g in &regions.regions {
        plot.text((g.sample_2d[0], g.sample_2d[1]), &g.label, 12.0);
    }
    let mut present: Vec<usize> = regions.regions.iter().map(|g| g.all).collect();
    present.sort_unstable();
    present.dedup();
    plot.heading("solutions");
    for (n, c) in present.iter().enumerate() {
        plot.legend(
            n + 1,
            count_colour(u8::try_from(*c).unwrap_or(u8::MAX)),
            &c.to_string(),
        );
    }
    plot.finish()
}
