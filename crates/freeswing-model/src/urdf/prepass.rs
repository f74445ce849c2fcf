//! A light pre-pass over the raw URDF text, before anything recursive runs: size and nesting
//! caps, the root element, and every attribute the chain is built from (names, numbers, counts,
//! signs). urdf-rs accepts too much (`xyz="0 0 abc 0.1"` as `[0, 0, 0.1]`, NaN, negative masses, a
//! non-`<robot>` root) and overflows its stack on deep nesting, so it only sees files that passed.

use super::error::{UrdfError, UrdfProblem};
use super::{MAX_URDF_BYTES, MAX_URDF_DEPTH};
use roxmltree::{Document, Node, ParsingOptions};

/// The URDF joint types.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum UrdfJointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Spherical,
}

impl UrdfJointType {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "revolute" => Self::Revolute,
            "continuous" => Self::Continuous,
            "prismatic" => Self::Prismatic,
            "fixed" => Self::Fixed,
            "floating" => Self::Floating,
            "planar" => Self::Planar,
            "spherical" => Self::Spherical,
            _ => return None,
        })
    }
    pub(crate) fn is_movable_1dof(self) -> bool {
        matches!(self, Self::Revolute | Self::Continuous | Self::Prismatic)
    }
}

/// What the pre-pass learnt of a link.
#[derive(Clone, Debug)]
pub(crate) struct LinkInfo {
    pub(crate) name: String,
    pub(crate) pos: (usize, usize),
    pub(crate) has_inertial: bool,
}

/// A `<mimic>` element.
#[derive(Clone, Debug)]
pub(crate) struct MimicInfo {
    pub(crate) joint: String,
    pub(crate) multiplier: f64,
    pub(crate) offset: f64,
}

/// What the pre-pass learnt of a joint.
#[derive(Clone, Debug)]
pub(crate) struct JointInfo {
    pub(crate) name: String,
    pub(crate) pos: (usize, usize),
    pub(crate) kind: UrdfJointType,
    pub(crate) parent: String,
    pub(crate) child: String,
    pub(crate) mimic: Option<MimicInfo>,
    /// `(lower, upper)` when the joint has a `<limit>` element.
    pub(crate) limits: Option<(f64, f64)>,
}

/// The checked outline of a URDF file.
#[derive(Clone, Debug)]
pub(crate) struct Outline {
    pub(crate) links: Vec<LinkInfo>,
    pub(crate) joints: Vec<JointInfo>,
    /// Byte ranges of appearance content (`<visual>`, `<collision>`, materials) that gravity
    /// torques do not use: blanked before the text goes to urdf-rs, so that nothing in them can
    /// make a file unloadable.
    pub(crate) appearance: Vec<std::ops::Range<usize>>,
    /// Lines of `<texture>` elements without a `filename` (ignored, with a warning).
    pub(crate) bare_textures: Vec<usize>,
}

/// Line and column of byte offsets in O(log n) each (roxmltree's own `text_pos_at` scans from
/// the start, which made loading quadratic in the number of elements).
struct LineIndex<'t> {
    text: &'t str,
    starts: Vec<usize>,
}

impl<'t> LineIndex<'t> {
    fn new(text: &'t str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Self { text, starts }
    }

    /// One-based line and column (in characters) of byte offset `at`.
    fn pos(&self, at: usize) -> (usize, usize) {
        let line = self.starts.partition_point(|&s| s <= at).max(1);
        let start = self.starts[line - 1];
        let col = self.text.get(start..at).map_or(0, |s| s.chars().count());
        (line, col + 1)
    }
}

struct Ctx<'a> {
    origin: &'a str,
    lines: LineIndex<'a>,
}

impl Ctx<'_> {
    fn pos(&self, node: Node<'_, '_>) -> (usize, usize) {
        self.lines.pos(node.range().start)
    }

    fn err(&self, node: Node<'_, '_>, problem: UrdfProblem) -> UrdfError {
        UrdfError::at(self.origin, Some(self.pos(node)), problem)
    }

    fn attr<'n>(&self, node: Node<'n, '_>, what: &str, name: &str) -> Result<&'n str, UrdfError> {
        node.attribute(name).ok_or_else(|| {
            self.err(
                node,
                UrdfProblem::MissingAttribute {
                    element: what.into(),
                    attribute: name.into(),
                },
            )
        })
    }

    /// `count` finite numbers from attribute `name`; `default` when it is absent (or an error).
    fn numbers<const N: usize>(
        &self,
        node: Node<'_, '_>,
        what: &str,
        name: &str,
        default: Option<[f64; N]>,
    ) -> Result<[f64; N], UrdfError> {
        let Some(text) = node.attribute(name) else {
            return default.ok_or_else(|| {
                self.err(
                    node,
                    UrdfProblem::MissingAttribute {
                        element: what.into(),
                        attribute: name.into(),
                    },
                )
            });
        };
        let bad = |problem: String| {
            self.err(
                node,
                UrdfProblem::BadNumber {
                    element: what.into(),
                    attribute: name.into(),
                    value: text.into(),
                    problem,
                },
            )
        };
        let tokens: Vec<&str> = text.split_whitespace().collect();
        if tokens.len() != N {
            return Err(bad(format!(
                "expected {N} number{}, found {}",
                if N == 1 { "" } else { "s" },
                tokens.len()
            )));
        }
        let mut out = [0.0; N];
        for (o, t) in out.iter_mut().zip(&tokens) {
            let v: f64 = t
                .parse()
                .map_err(|_| bad(format!("{t:?} is not a number")))?;
            if !v.is_finite() {
                return Err(bad(format!("{t:?} is not finite")));
            }
            *o = v;
        }
        Ok(out)
    }

    fn one(
        &self,
        node: Node<'_, '_>,
        what: &str,
        name: &str,
        default: Option<f64>,
    ) -> Result<f64, UrdfError> {
        self.numbers::<1>(node, what, name, default.map(|d| [d]))
            .map(|v| v[0])
    }

    fn only_child<'n, 'i>(
        &self,
        node: Node<'n, 'i>,
        what: &str,
        tag: &str,
    ) -> Result<Option<Node<'n, 'i>>, UrdfError> {
        let mut it = node.children().filter(|c| c.has_tag_name(tag));
        let first = it.next();
        if let Some(second) = it.next() {
            return Err(self.err(
                second,
                UrdfProblem::Xml(format!("{what} has more than one <{tag}>")),
            ));
        }
        Ok(first)
    }

    fn origin(&self, parent: Node<'_, '_>, what: &str) -> Result<(), UrdfError> {
        if let Some(o) = self.only_child(parent, what, "origin")? {
            let w = format!("{what} <origin>");
            self.numbers::<3>(o, &w, "xyz", Some([0.0; 3]))?;
            self.numbers::<3>(o, &w, "rpy", Some([0.0; 3]))?;
        }
        Ok(())
    }
}

fn check_depth(ctx: &Ctx<'_>, doc: &Document<'_>) -> Result<(), UrdfError> {
    // Pre-order traversal visits parents before children, so one pass fills the depths.
    let mut depth: Vec<usize> = Vec::new();
    for n in doc.root().descendants() {
        let id = n.id().get_usize();
        let d = n.parent().map_or(0, |p| {
            depth.get(p.id().get_usize()).copied().unwrap_or(0) + 1
        });
        if depth.len() <= id {
            depth.resize(id + 1, 0);
        }
        depth[id] = d;
        if n.is_element() && d > MAX_URDF_DEPTH {
            return Err(ctx.err(n, UrdfProblem::TooDeep(d)));
        }
    }
    Ok(())
}

fn link(ctx: &Ctx<'_>, node: Node<'_, '_>) -> Result<LinkInfo, UrdfError> {
    let name = ctx.attr(node, "<link>", "name")?.to_string();
    let what = format!("link `{name}`");
    let inertial = ctx.only_child(node, &what, "inertial")?;
    if let Some(inertial) = inertial {
        let w = format!("{what} <inertial>");
        ctx.origin(inertial, &w)?;
        let mass = ctx.only_child(inertial, &w, "mass")?.ok_or_else(|| {
            ctx.err(
                inertial,
                UrdfProblem::MissingElement {
                    element: w.clone(),
                    child: "mass".into(),
                },
            )
        })?;
        let m = ctx.one(mass, &format!("{w} <mass>"), "value", None)?;
        if m < 0.0 {
            return Err(ctx.err(
                mass,
                UrdfProblem::NegativeMass {
                    link: name,
                    mass: m,
                },
            ));
        }
        let inertia = ctx.only_child(inertial, &w, "inertia")?.ok_or_else(|| {
            ctx.err(
                inertial,
                UrdfProblem::MissingElement {
                    element: w.clone(),
                    child: "inertia".into(),
                },
            )
        })?;
        let wi = format!("{w} <inertia>");
        for a in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
            ctx.one(inertia, &wi, a, None)?;
        }
    }
    Ok(LinkInfo {
        name,
        pos: ctx.pos(node),
        has_inertial: inertial.is_some(),
    })
}

fn joint(ctx: &Ctx<'_>, node: Node<'_, '_>) -> Result<JointInfo, UrdfError> {
    let name = ctx.attr(node, "<joint>", "name")?.to_string();
    let what = format!("joint `{name}`");
    let kind_text = ctx.attr(node, &what, "type")?;
    let kind = UrdfJointType::parse(kind_text).ok_or_else(|| {
        ctx.err(
            node,
            UrdfProblem::UnknownJointType {
                joint: name.clone(),
                kind: kind_text.into(),
            },
        )
    })?;
    let link_of = |tag: &str| -> Result<String, UrdfError> {
        let el = ctx.only_child(node, &what, tag)?.ok_or_else(|| {
            ctx.err(
                node,
                UrdfProblem::MissingElement {
                    element: what.clone(),
                    child: tag.into(),
                },
            )
        })?;
        Ok(ctx
            .attr(el, &format!("{what} <{tag}>"), "link")?
            .to_string())
    };
    let parent = link_of("parent")?;
    let child = link_of("child")?;
    ctx.origin(node, &what)?;
    if let Some(axis) = ctx.only_child(node, &what, "axis")? {
        let xyz = ctx.numbers::<3>(axis, &format!("{what} <axis>"), "xyz", None)?;
        let norm = (xyz[0] * xyz[0] + xyz[1] * xyz[1] + xyz[2] * xyz[2]).sqrt();
        if norm <= 1e-12 && kind != UrdfJointType::Fixed {
            return Err(ctx.err(axis, UrdfProblem::ZeroAxis(name)));
        }
    }
    let mut limits = None;
    if let Some(limit) = ctx.only_child(node, &what, "limit")? {
        let w = format!("{what} <limit>");
        let lower = ctx.one(limit, &w, "lower", Some(0.0))?;
        let upper = ctx.one(limit, &w, "upper", Some(0.0))?;
        ctx.one(limit, &w, "effort", Some(0.0))?;
        ctx.one(limit, &w, "velocity", None)?;
        if matches!(kind, UrdfJointType::Revolute | UrdfJointType::Prismatic) && lower > upper {
            return Err(ctx.err(
                limit,
                UrdfProblem::LimitsReversed {
                    joint: name,
                    lower,
                    upper,
                },
            ));
        }
        limits = Some((lower, upper));
    }
    let mimic = match ctx.only_child(node, &what, "mimic")? {
        Some(m) => {
            let w = format!("{what} <mimic>");
            Some(MimicInfo {
                joint: ctx.attr(m, &w, "joint")?.to_string(),
                multiplier: ctx.one(m, &w, "multiplier", Some(1.0))?,
                offset: ctx.one(m, &w, "offset", Some(0.0))?,
            })
        }
        None => None,
    };
    Ok(JointInfo {
        name,
        pos: ctx.pos(node),
        kind,
        parent,
        child,
        mimic,
        limits,
    })
}

/// Refuses namespace declarations that the Namespaces in XML recommendation forbids: the prefix
/// `xmlns` declared, or `xml` bound to another name. urdf-rs's XML layer panics on them (it
/// finds no prefix for the attribute when it writes the element back out).
fn check_namespaces(ctx: &Ctx<'_>, doc: &Document<'_>) -> Result<(), UrdfError> {
    const XML: &str = "http://www.w3.org/XML/1998/namespace";
    for node in doc.descendants().filter(Node::is_element) {
        for ns in node.namespaces() {
            let reserved = match ns.name() {
                Some("xmlns") => true,
                Some("xml") => ns.uri() != XML,
                _ => ns.uri() == XML || ns.uri() == "http://www.w3.org/2000/xmlns/",
            };
            if reserved {
                return Err(ctx.err(
                    node,
                    UrdfProblem::Xml(format!(
                        "the namespace declaration of {:?} for {:?} is reserved by XML and not allowed",
                        ns.name().unwrap_or(""),
                        ns.uri()
                    )),
                ));
            }
        }
    }
    Ok(())
}

/// `text` with the byte ranges in `blank` replaced by spaces, line breaks kept (so that
/// positions in the rest stay where they were).
pub(crate) fn blanked(text: &str, blank: &[std::ops::Range<usize>]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for r in blank {
        for b in &mut bytes[r.clone()] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
    }
    // Only ASCII bytes of whole elements were replaced by ASCII: still UTF-8.
    String::from_utf8(bytes).unwrap_or_else(|_| text.to_string())
}

/// Runs the pre-pass over `text`.
pub(crate) fn check(text: &str, origin: &str) -> Result<Outline, UrdfError> {
    if text.len() > MAX_URDF_BYTES {
        return Err(UrdfError::new(origin, UrdfProblem::TooLarge));
    }
    let opts = ParsingOptions {
        allow_dtd: false,
        nodes_limit: 2_000_000,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(text, opts).map_err(|e| {
        let p = match e {
            // roxmltree reports the start; the problem is where the text stops.
            roxmltree::Error::UnexpectedEndOfStream => {
                let line = text.lines().count().max(1);
                let col = text.lines().last().map_or(0, |l| l.chars().count()) + 1;
                roxmltree::TextPos::new(line as u32, col as u32)
            }
            _ => e.pos(),
        };
        UrdfError::at(
            origin,
            Some((p.row as usize, p.col as usize)),
            UrdfProblem::Xml(e.to_string()),
        )
    })?;
    let ctx = Ctx {
        origin,
        lines: LineIndex::new(text),
    };
    check_depth(&ctx, &doc)?;
    check_namespaces(&ctx, &doc)?;
    let robot = doc.root_element();
    if !robot.has_tag_name("robot") {
        return Err(ctx.err(
            robot,
            UrdfProblem::NotRobot(robot.tag_name().name().to_string()),
        ));
    }
    let mut links = Vec::new();
    let mut joints = Vec::new();
    let mut appearance = Vec::new();
    for child in robot.children().filter(Node::is_element) {
        match child.tag_name().name() {
            "link" => {
                links.push(link(&ctx, child)?);
                appearance.extend(
                    child
                        .children()
                        .filter(|n| n.has_tag_name("visual") || n.has_tag_name("collision"))
                        .map(|n| n.range()),
                );
            }
            "joint" => joints.push(joint(&ctx, child)?),
            "material" => appearance.push(child.range()),
            _ => {}
        }
    }
    let bare_textures = doc
        .descendants()
        .filter(|n| n.has_tag_name("texture") && n.attribute("filename").is_none())
        .map(|n| ctx.pos(n).0)
        .collect();
    Ok(Outline {
        links,
        joints,
        appearance,
        bare_textures,
    })
}
