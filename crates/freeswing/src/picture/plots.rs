//! The figures: solution-count maps in the paper's style (Figures 2 and 3) and arm poses
//! (Figure 4), with axes in metres.

use super::{Anchor, Item, Rgb, Scene};
use freeswing_model::{Chain, JointIndex, Kinematics, Vec3};
use freeswing_regions::SolutionMap;
use freeswing_regions::arrangement::inside;
use freeswing_rests::Reach;
use freeswing_trace::Plane;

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
        let (xl, yl) = std::mem::take(&mut self.labels);
        self.push(Item::Text(
            (LEFT + SIDE / 2.0, TOP + SIDE + 42.0),
            xl,
            14.0,
            Rgb::BLACK,
            Anchor::Middle,
        ));
        self.push(Item::Text(
            (LEFT - 10.0, TOP - 14.0),
            yl,
            14.0,
            Rgb::BLACK,
            Anchor::Start,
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

    /// A legend entry with a line sample.
    pub fn legend_line(&mut self, row: usize, colour: Rgb, text: &str) {
        let y = TOP + 20.0 + row as f64 * 26.0;
        let x = LEFT + SIDE + 20.0;
        self.push(Item::Line(vec![(x, y), (x + 18.0, y)], colour, 2.0));
        self.legend_text(x, y, text);
    }

    /// A legend entry with a disk sample.
    pub fn legend_disk(&mut self, row: usize, fill: Rgb, outline: Option<Rgb>, text: &str) {
        let y = TOP + 20.0 + row as f64 * 26.0;
        let x = LEFT + SIDE + 20.0;
        self.push(Item::Disk((x + 9.0, y), 6.0, fill, outline));
        self.legend_text(x, y, text);
    }

    /// A legend entry with a cross.
    pub fn legend_cross(&mut self, row: usize, text: &str) {
        let y = TOP + 20.0 + row as f64 * 26.0;
        let x = LEFT + SIDE + 20.0;
        self.push(Item::Line(
            vec![(x + 3.0, y - 6.0), (x + 15.0, y + 6.0)],
            Rgb::BLACK,
            2.0,
        ));
        self.push(Item::Line(
            vec![(x + 3.0, y + 6.0), (x + 15.0, y - 6.0)],
            Rgb::BLACK,
            2.0,
        ));
        self.legend_text(x, y, text);
    }

    fn legend_text(&mut self, x: f64, y: f64, text: &str) {
        self.push(Item::Text(
            (x + 26.0, y),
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

/// The healthy arm's workspace in the picture's plane, for comparison with the post-failure one:
/// for a planar arm of revolute joints without limits, exactly the annulus its links sweep around
/// joint 1; otherwise the circle where the reach bound (a sphere about the base) meets the plane,
/// an outer bound. Returns the legend text, or `None` when nothing was drawn.
fn healthy_outline(plot: &mut Plot, chain: &Chain, plane: Option<Plane>) -> Option<&'static str> {
    let colour = Rgb(40, 110, 200);
    let circle = |plot: &mut Plot, c: (f64, f64), r: f64| {
        let pts: Vec<(f64, f64)> = (0..=180)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 180.0;
                (c.0 + r * a.cos(), c.1 + r * a.sin())
            })
            .collect();
        plot.line(&pts, colour, 1.2);
    };
    let reach = chain.reach()?;
    match plane {
        None => {
            let a = crate::healthy_annulus(chain)?;
            let centre = (a.centre[0], a.centre[1]);
            circle(plot, centre, a.outer);
            if a.inner > 1e-9 * a.outer {
                circle(plot, centre, a.inner);
            }
            Some(if a.exact {
                "healthy workspace"
            } else {
                "healthy reach (a bound)"
            })
        }
        Some(p) => {
            let d = p.offset().abs();
            if d >= reach {
                return None;
            }
            let c = p.project(&Vec3::zeros());
            circle(plot, (c[0], c[1]), (reach * reach - d * d).sqrt());
            Some("healthy reach (a bound)")
        }
    }
}

/// A solution-count map (stable or all counts) in the paper's style, with the healthy arm's
/// workspace outlined and a legend of the counts that occur.
pub fn map_scene(map: &SolutionMap, chain: &Chain, stable: bool, title: &str) -> Scene {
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
    let outline = healthy_outline(&mut plot, chain, None);
    let mut present: Vec<u8> = counts.iter().flatten().copied().collect();
    present.sort_unstable();
    present.dedup();
    plot.heading(if stable {
        "stable solutions"
    } else {
        "solutions"
    });
    let mut row = 1;
    for c in &present {
        plot.legend(row, count_colour(*c), &c.to_string());
        row += 1;
    }
    if let Some(text) = outline {
        plot.legend_line(row, Rgb(40, 110, 200), text);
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

/// Which base-frame plane an arm is drawn in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// From above: x to the right, y up (a planar arm's own plane).
    Top,
    /// From the front: x to the right, z up.
    Front,
    /// From the side: y to the right, z up.
    Side,
}

impl View {
    /// The view that shows a chain: its own plane for a planar arm, the front for a spatial one
    /// (gravity, usually along -z, points down the picture).
    pub fn for_chain(chain: &Chain) -> View {
        if chain.is_planar() {
            View::Top
        } else {
            View::Front
        }
    }
    fn project(self, p: &Vec3) -> (f64, f64) {
        match self {
            View::Top => (p.x, p.y),
            View::Front => (p.x, p.z),
            View::Side => (p.y, p.z),
        }
    }
    fn labels(self) -> (&'static str, &'static str) {
        match self {
            View::Top => ("x [m]", "y [m]"),
            View::Front => ("x [m]", "z [m]"),
            View::Side => ("y [m]", "z [m]"),
        }
    }
    /// `"top"`, `"front"` or `"side"`.
    pub fn as_str(self) -> &'static str {
        match self {
            View::Top => "top",
            View::Front => "front",
            View::Side => "side",
        }
    }
}

/// What [`arms_scene`] marks besides the poses.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marks {
    /// The failed joint, ringed in red.
    pub failed: Option<JointIndex>,
    /// A target point (base frame), crossed.
    pub target: Option<Vec3>,
    /// The joints resting on a stop, by pose: drawn as red squares.
    pub on_stop: Vec<bool>,
}

/// The square that holds every drawn point (the base, the joints and tips of every pose, the
/// target) with a margin, and at least a fifth of the reach wide: poses folded near the base are
/// drawn large enough to read.
fn pose_extent(
    chain: &Chain,
    kin: &mut Kinematics<'_>,
    poses: &[Vec<f64>],
    marks: &Marks,
    view: View,
) -> Result<[f64; 4], freeswing_model::ModelError> {
    let mut pts = vec![(0.0, 0.0)];
    for q in poses {
        kin.update(q)?;
        pts.extend(kin.joint_origins().iter().map(|o| view.project(o)));
        pts.push(view.project(kin.tip()));
    }
    if let Some(t) = &marks.target {
        pts.push(view.project(t));
    }
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for (x, y) in &pts {
        lo = (lo.0.min(*x), lo.1.min(*y));
        hi = (hi.0.max(*x), hi.1.max(*y));
    }
    let centre = ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0);
    let half = ((hi.0 - lo.0).max(hi.1 - lo.1) / 2.0 * 1.15)
        .max(chain.length_scale() * 0.1)
        .max(1e-9);
    Ok([
        centre.0 - half,
        centre.0 + half,
        centre.1 - half,
        centre.1 + half,
    ])
}

/// Arm poses seen in `view`: links as lines, centres of mass as shaded disks, the failed joint
/// ringed, a target crossed, every mark explained in the legend.
pub fn arms_scene(
    chain: &Chain,
    poses: &[Vec<f64>],
    marks: &Marks,
    view: View,
    title: &str,
) -> Result<Scene, freeswing_model::ModelError> {
    let mut kin = Kinematics::new(chain);
    let mut plot = Plot::new(pose_extent(chain, &mut kin, poses, marks, view)?, title);
    let (xl, yl) = view.labels();
    plot.axis_labels(xl, yl);
    let mut row = 0;
    for (n, q) in poses.iter().enumerate() {
        kin.update(q)?;
        let colour = POSE_COLOURS[n % POSE_COLOURS.len()];
        let mut pts: Vec<(f64, f64)> = kin
            .joint_origins()
            .iter()
            .map(|o| view.project(o))
            .collect();
        pts.push(view.project(kin.tip()));
        plot.line(&pts, colour, 3.0);
        let s = plot.scale();
        for (i, c) in kin.coms().iter().enumerate() {
            let m = chain.joints()[i].link().mass;
            if m > 0.0 {
                let (x, y) = view.project(c);
                let p = plot.px(x, y);
                plot.push(Item::Disk(
                    p,
                    (0.06 * s).clamp(3.0, 9.0),
                    Rgb(150, 150, 150),
                    Some(colour),
                ));
            }
        }
        for (i, o) in kin.joint_origins().iter().enumerate() {
            let (x, y) = view.project(o);
            let p = plot.px(x, y);
            if marks.failed.is_some_and(|k| k.get() == i) {
                if marks.on_stop.get(n).copied().unwrap_or(false) {
                    plot.push(Item::Rect(p.0 - 7.0, p.1 - 7.0, 14.0, 14.0, Rgb(220, 0, 0)));
                    plot.push(Item::Rect(p.0 - 4.0, p.1 - 4.0, 8.0, 8.0, Rgb::WHITE));
                } else {
                    plot.push(Item::Disk(p, 7.0, Rgb::WHITE, Some(Rgb(220, 0, 0))));
                }
            } else {
                plot.push(Item::Disk(p, 3.0, colour, None));
            }
        }
        plot.legend(row, colour, &format!("pose {}", n + 1));
        row += 1;
    }
    plot.legend_disk(
        row,
        Rgb(150, 150, 150),
        Some(Rgb(60, 60, 60)),
        "centre of mass",
    );
    row += 1;
    if let Some(t) = &marks.target {
        let (x, y) = view.project(t);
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
        plot.legend_cross(row, "target point");
        row += 1;
    }
    if let Some(k) = marks.failed {
        plot.legend_disk(
            row,
            Rgb::WHITE,
            Some(Rgb(220, 0, 0)),
            &format!("failed joint {}", k.number()),
        );
        row += 1;
        if marks.on_stop.iter().any(|s| *s) {
            plot.legend(
                row,
                Rgb(220, 0, 0),
                &format!("joint {} on a stop", k.number()),
            );
        }
    }
    Ok(plot.finish())
}

/// In-plane coordinates of a tip: the slice's for spatial arms, x and y for planar ones.
fn slice_xy(plane: Option<Plane>, tip: &[f64; 3]) -> (f64, f64) {
    let v = Vec3::new(tip[0], tip[1], tip[2]);
    match plane {
        Some(pl) => {
            let c = pl.project(&v);
            (c[0], c[1])
        }
        None => (v.x, v.y),
    }
}

/// Axis labels of a slice: the in-plane directions (x and y for planar arms).
fn slice_labels(plot: &mut Plot, plane: Option<Plane>) {
    if let Some(p) = plane {
        let (u, v) = p.axes();
        let name = Plane::axis_name;
        plot.axis_labels(&format!("{} [m]", name(&u)), &format!("{} [m]", name(&v)));
    }
}

fn curve_points(c: &freeswing_trace::Curve, plane: Option<Plane>) -> Vec<((f64, f64), bool)> {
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

/// The extent of a slice picture: the square holding the arm's reach about the base's projection.
fn slice_extent(chain: &Chain, plane: Option<Plane>) -> [f64; 4] {
    let r = chain.reach().unwrap_or(1.0) * 1.02;
    let c = match plane {
        Some(p) => p.project(&Vec3::zeros()),
        None => [0.0, 0.0],
    };
    [c[0] - r, c[0] + r, c[1] - r, c[1] + r]
}

/// How a traced curve is drawn: colour, width and legend text by kind and by whether the stable
/// count changes across it there.
fn curve_style(kind: freeswing_trace::CurveKind, stable: bool) -> (Rgb, f64, &'static str) {
    use freeswing_trace::CurveKind as K;
    match (kind, stable) {
        (K::Fold, true) => (Rgb(20, 20, 20), 2.5, "fold, stable rests"),
        (K::Fold, false) => (Rgb(150, 150, 220), 1.2, "fold, unstable rests"),
        (K::Stability, _) => (Rgb(220, 120, 20), 1.8, "stability change"),
        (K::JointLimit, true) => (Rgb(0, 130, 60), 2.2, "joint at a limit, stable rests"),
        (K::JointLimit, false) => (Rgb(140, 200, 160), 1.2, "joint at a limit, unstable rests"),
        (K::Stop, _) => (Rgb(200, 0, 0), 2.2, "failed joint on a stop (fold)"),
        (K::StopLimit, _) => (Rgb(170, 0, 170), 2.0, "on a stop, joint at a limit"),
        (K::Release, true) => (Rgb(0, 150, 170), 2.0, "release from a stop"),
        (K::Release, false) => (Rgb(120, 200, 210), 1.2, "release, into a stable free rest"),
        (K::Neutral, _) => (Rgb(120, 80, 20), 1.6, "failed axis along gravity (neutral)"),
    }
}

/// Traced curves in their plane, each kind in its own colour (stable parts thick, unstable parts
/// thin and light; for a release curve, thick where a stable count changes), optionally over a
/// map of stable counts (Figures 5-9); the healthy arm's workspace outlined; every style present
/// in the legend.
pub fn trace_scene(
    chain: &Chain,
    curves: &[&freeswing_trace::Curve],
    plane: Option<Plane>,
    map: Option<&SolutionMap>,
    title: &str,
) -> Scene {
    let mut plot = Plot::new(slice_extent(chain, plane), title);
    slice_labels(&mut plot, plane);
    let mut counts_shown = Vec::new();
    if let Some(map) = map {
        let g = map.grid;
        for (j, row) in map.stable.iter().enumerate() {
            for (i, &c) in row.iter().enumerate() {
                if c > 0 {
                    let (x0, y1) = plot.px(g.x(i) - g.dx() / 2.0, g.y(j) - g.dy() / 2.0);
                    let (x1, y0) = plot.px(g.x(i) + g.dx() / 2.0, g.y(j) + g.dy() / 2.0);
                    plot.push(Item::Rect(x0, y0, x1 - x0, y1 - y0, count_colour(c)));
                    if !counts_shown.contains(&c) {
                        counts_shown.push(c);
                    }
                }
            }
        }
    }
    let outline = healthy_outline(&mut plot, chain, plane);
    let mut styles: Vec<(freeswing_trace::CurveKind, bool)> = Vec::new();
    for c in curves {
        let pts = curve_points(c, plane);
        let mut run: Vec<(f64, f64)> = Vec::new();
        let mut run_stable = pts.first().map(|p| p.1).unwrap_or(false);
        let mut draw = |run: &[(f64, f64)], stable: bool, plot: &mut Plot| {
            let (colour, width, _) = curve_style(c.kind, stable);
            plot.line(run, colour, width);
            if !styles.contains(&(c.kind, stable)) {
                styles.push((c.kind, stable));
            }
        };
        for (p, stable) in pts {
            if stable != run_stable {
                if let Some(&last) = run.last() {
                    draw(&run, run_stable, &mut plot);
                    run = vec![last];
                }
                run_stable = stable;
            }
            run.push(p);
        }
        if run.len() >= 2 {
            draw(&run, run_stable, &mut plot);
        }
    }
    styles.sort_by_key(|(k, s)| (*k, !*s));
    let mut row = 0;
    for (kind, stable) in styles {
        let (colour, _, text) = curve_style(kind, stable);
        plot.legend_line(row, colour, text);
        row += 1;
    }
    counts_shown.sort_unstable();
    for c in counts_shown {
        plot.legend(row, count_colour(c), &format!("map: {c} stable"));
        row += 1;
    }
    if let Some(text) = outline {
        plot.legend_line(row, Rgb(40, 110, 200), text);
    }
    plot.finish()
}

/// The fill of a region of a family arm by its reachability.
fn reach_colour(reach: Reach) -> Rgb {
    match reach {
        Reach::Stable => count_colour(1),
        Reach::UnstableOnly => Rgb(200, 200, 215),
        _ => Rgb::WHITE,
    }
}

/// Where a region's letter goes: its sample point, or the nearest point of the region (on a
/// spiral around the sample) whose letter box meets neither a letter already placed nor the
/// base marker.
fn letter_position(
    plot: &Plot,
    region: &freeswing_regions::Region,
    taken: &[(f64, f64, f64, f64)],
) -> (f64, f64) {
    let (w, h) = (8.0 * region.label.chars().count() as f64 + 4.0, 16.0);
    let free = |p: (f64, f64)| {
        let (x, y) = plot.px(p.0, p.1);
        let b = (x - w / 2.0, y - h / 2.0, x + w / 2.0, y + h / 2.0);
        taken
            .iter()
            .all(|t| b.2 < t.0 || b.0 > t.2 || b.3 < t.1 || b.1 > t.3)
    };
    let s = region.sample_2d;
    let first = (s[0], s[1]);
    if free(first) {
        return first;
    }
    let step = 4.0 / plot.scale();
    for k in 1..400 {
        let a = k as f64 * 0.5;
        let r = step * (k as f64).sqrt() * 2.0;
        let p = (s[0] + r * a.cos(), s[1] + r * a.sin());
        if inside(&region.boundary, [p.0, p.1]) && free(p) {
            return p;
        }
    }
    first
}

/// Regions filled by their number of stable rests (the post-failure workspace), their bounding
/// curves, the healthy arm's workspace outlined, and their letters placed apart (Figure 9).
pub fn regions_scene(
    chain: &Chain,
    regions: &freeswing_regions::Regions,
    curves: &[&freeswing_trace::Curve],
    plane: Option<Plane>,
    title: &str,
) -> Scene {
    let mut plot = Plot::new(slice_extent(chain, plane), title);
    slice_labels(&mut plot, plane);
    let mut order: Vec<usize> = (0..regions.regions.len()).collect();
    order.sort_by(|&a, &b| regions.regions[b].area.total_cmp(&regions.regions[a].area));
    // A family's regions are coloured by reachability, others by their stable counts.
    let family = regions.regions.iter().any(|g| g.family_dimension > 0);
    let fill = |g: &freeswing_regions::Region| {
        if family {
            reach_colour(g.reach)
        } else {
            count_colour(u8::try_from(g.stable).unwrap_or(u8::MAX))
        }
    };
    for &i in &order {
        let g = &regions.regions[i];
        let pts: Vec<(f64, f64)> = g.boundary.iter().map(|p| (p[0], p[1])).collect();
        plot.polygon(&pts, fill(g));
    }
    for c in curves {
        let pts: Vec<(f64, f64)> = curve_points(c, plane).into_iter().map(|p| p.0).collect();
        plot.line(&pts, Rgb(30, 30, 30), 1.2);
    }
    let outline = healthy_outline(&mut plot, chain, plane);
    // Letters: the base marker's box is taken, then each letter's, smallest regions first (they
    // have the least room).
    let (bx, by) = plot.px(0.0, 0.0);
    let mut taken = vec![(bx - 8.0, by - 8.0, bx + 40.0, by + 20.0)];
    for &i in order.iter().rev() {
        let g = &regions.regions[i];
        let (x, y) = letter_position(&plot, g, &taken);
        let (px, py) = plot.px(x, y);
        let w = 8.0 * g.label.chars().count() as f64 + 4.0;
        taken.push((px - w / 2.0, py - 8.0, px + w / 2.0, py + 8.0));
        plot.text((x, y), &g.label, 13.0);
    }
    let mut row = 1;
    if family {
        plot.heading("reachable (rests form families)");
        for (reach, text) in [
            (Reach::Stable, "with a stable rest"),
            (Reach::UnstableOnly, "only with unstable rests"),
            (Reach::NoneFound, "no rest found"),
        ] {
            if regions.regions.iter().any(|g| g.reach == reach) {
                plot.legend(row, reach_colour(reach), text);
                row += 1;
            }
        }
    } else {
        let mut present: Vec<usize> = regions.regions.iter().map(|g| g.stable).collect();
        present.sort_unstable();
        present.dedup();
        plot.heading("stable solutions");
        for c in &present {
            plot.legend(
                row,
                count_colour(u8::try_from(*c).unwrap_or(u8::MAX)),
                &c.to_string(),
            );
            row += 1;
        }
    }
    plot.legend_line(row, Rgb(30, 30, 30), "boundary curves");
    row += 1;
    if let Some(text) = outline {
        plot.legend_line(row, Rgb(40, 110, 200), text);
    }
    plot.finish()
}
