//! TOML arm files (format: `docs/arm-format.md`).
//!
//! Parsing is strict: unknown keys, missing fields, wrong types and non-finite numbers are errors
//! that name the file, the line and the field.

use crate::chain::{Chain, ChainSpec};
use crate::dh::{DhConvention, DhParams};
use crate::error::{Field, ModelError};
use crate::joint::{JointKind, JointSpec, Limits, LinkInertia, Spring};
use crate::read::{ReadFailure, read_bounded};
use crate::spatial::{Vec3, from_xyz_rpy};
use nalgebra::Matrix3;
use serde::Deserialize;
use serde::de::{self, Deserializer, Visitor};
use std::fmt;
use std::ops::Range;
use std::path::Path;
use toml::Spanned;

/// Largest arm file accepted, in bytes.
pub const MAX_ARM_FILE_BYTES: usize = 1 << 20;

/// Why an arm file could not be loaded. Every variant names where the arm came from (`origin`: a
/// path, or `embedded arm NAME`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ArmFileError {
    /// The file could not be read.
    #[error("{origin}: cannot read the arm file: {error}")]
    Read {
        /// Where the arm came from.
        origin: String,
        /// The I/O error.
        error: std::io::Error,
    },
    /// The file is larger than [`MAX_ARM_FILE_BYTES`].
    #[error("{origin}: the arm file is larger than the {max} bytes accepted", max = MAX_ARM_FILE_BYTES)]
    TooLarge {
        /// Where the arm came from.
        origin: String,
    },
    /// Not a regular file (a FIFO, a device, a directory).
    #[error("{origin}: not a regular file; an arm file is read from a regular file")]
    NotAFile {
        /// Where the arm came from.
        origin: String,
    },
    /// TOML syntax, an unknown key, a missing field or a value of the wrong type.
    #[error("{origin}:{line}:{column}: {message}")]
    Syntax {
        /// Where the arm came from.
        origin: String,
        /// One-based line.
        line: usize,
        /// One-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The keys of one `[[links]]` entry do not describe one joint.
    #[error("{origin}:{line}: joint {joint}: {message}")]
    Layout {
        /// Where the arm came from.
        origin: String,
        /// One-based line of the entry.
        line: usize,
        /// One-based joint number.
        joint: usize,
        /// What is wrong.
        message: String,
    },
    /// The values are well-formed but do not describe a valid chain.
    #[error("{origin}{}: {error}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// Where the arm came from.
        origin: String,
        /// One-based line of the offending value, where known.
        line: Option<usize>,
        /// The chain validation error (it names the joint and field).
        error: ModelError,
    },
}

impl ArmFileError {
    /// The chain validation error, for [`ArmFileError::Invalid`].
    pub fn model_error(&self) -> Option<&ModelError> {
        match self {
            ArmFileError::Invalid { error, .. } => Some(error),
            _ => None,
        }
    }
    /// The one-based line the error points at, where known.
    pub fn line(&self) -> Option<usize> {
        match self {
            ArmFileError::Syntax { line, .. } | ArmFileError::Layout { line, .. } => Some(*line),
            ArmFileError::Invalid { line, .. } => *line,
            _ => None,
        }
    }
}

/// An arm loaded from a file, with what the file said beyond the chain itself.
#[derive(Clone, Debug)]
pub struct ArmFile {
    /// The chain.
    pub chain: Chain,
    /// Where it came from (a path, or `embedded arm NAME`).
    pub origin: String,
    /// The file's D-H convention.
    pub convention: DhConvention,
    /// Each joint's D-H row, where the joint was given as one.
    pub dh: Vec<Option<DhParams>>,
}

/// A real number: a TOML float or integer.
#[derive(Clone, Copy, Debug, Default)]
struct Real(f64);

impl<'de> Deserialize<'de> for Real {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Real;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Real, E> {
                Ok(Real(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Real, E> {
                Ok(Real(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Real, E> {
                Ok(Real(v as f64))
            }
        }
        d.deserialize_any(V)
    }
}

/// An angle: a number in radians, or a string such as `"pi/2"`, `"-3*pi/4"`, `"90deg"`.
#[derive(Clone, Copy, Debug, Default)]
struct Angle(f64);

/// Parses the angle strings arm files accept: `[sign][coefficient[*]]pi[/divisor]` or
/// `NUMBER deg`.
pub fn parse_angle(text: &str) -> Option<f64> {
    let t: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    if let Some(num) = t.strip_suffix("deg") {
        let v: f64 = num.parse().ok()?;
        return v.is_finite().then(|| v.to_radians());
    }
    let pos = t.find("pi")?;
    let (before, after) = (&t[..pos], &t[pos + 2..]);
    let coef = match before.trim_end_matches('*') {
        "" | "+" => 1.0,
        "-" => -1.0,
        c if before.len() - c.len() <= 1 => c.parse::<f64>().ok()?,
        _ => return None,
    };
    let div = match after {
        "" => 1.0,
        a => a.strip_prefix('/')?.parse::<f64>().ok()?,
    };
    let v = coef * std::f64::consts::PI / div;
    (v.is_finite() && div != 0.0).then_some(v)
}

impl<'de> Deserialize<'de> for Angle {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Angle;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an angle: a number in radians or a string like \"pi/2\" or \"90deg\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Angle, E> {
                Ok(Angle(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Angle, E> {
                Ok(Angle(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Angle, E> {
                Ok(Angle(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Angle, E> {
                parse_angle(v).map(Angle).ok_or_else(|| {
                    E::custom(format!(
                        "cannot read {v:?} as an angle: write radians, \"pi/2\", \"-3*pi/4\" or \"90deg\""
                    ))
                })
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Deserialize, Default, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawConvention {
    #[default]
    Standard,
    Modified,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawKind {
    Revolute,
    Prismatic,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawArm {
    name: Option<String>,
    #[serde(default)]
    convention: RawConvention,
    gravity: Spanned<[Real; 3]>,
    tip: Option<Spanned<[Real; 3]>>,
    #[serde(default)]
    links: Vec<Spanned<RawLink>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLink {
    name: Option<String>,
    joint: RawKind,
    dh: Option<Spanned<RawDh>>,
    origin: Option<Spanned<RawOrigin>>,
    axis: Option<Spanned<[Real; 3]>>,
    mass: Spanned<Real>,
    com: Spanned<[Real; 3]>,
    inertia: Option<Spanned<RawInertia>>,
    spring: Option<Spanned<RawSpring>>,
    limits: Option<Spanned<[Angle; 2]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDh {
    #[serde(default)]
    a: Real,
    #[serde(default)]
    alpha: Angle,
    #[serde(default)]
    d: Real,
    #[serde(default)]
    theta: Angle,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOrigin {
    #[serde(default)]
    xyz: [Real; 3],
    #[serde(default)]
    rpy: [Angle; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInertia {
    ixx: Real,
    #[serde(default)]
    ixy: Real,
    #[serde(default)]
    ixz: Real,
    iyy: Real,
    #[serde(default)]
    iyz: Real,
    izz: Real,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpring {
    stiffness: Real,
    #[serde(default)]
    rest: Angle,
}

fn vec3(v: &[Real; 3]) -> Vec3 {
    Vec3::new(v[0].0, v[1].0, v[2].0)
}

/// One-based line and column of byte `offset` in `text`.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.as_bytes().get(..offset).unwrap_or_default();
    let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
    let col = before.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
    (line, col)
}

/// Spans of the values that validation can complain about, for error lines.
struct Spans {
    gravity: Range<usize>,
    tip: Option<Range<usize>>,
    links: Vec<LinkSpans>,
}

struct LinkSpans {
    whole: Range<usize>,
    shape: Option<Range<usize>>,
    axis: Option<Range<usize>>,
    mass: Range<usize>,
    com: Range<usize>,
    inertia: Option<Range<usize>>,
    spring: Option<Range<usize>>,
    limits: Option<Range<usize>>,
}

impl Spans {
    fn of(&self, field: Option<Field>) -> Option<Range<usize>> {
        let field = field?;
        let link = field.joint().and_then(|j| self.links.get(j.get()));
        match field {
            Field::Gravity => Some(self.gravity.clone()),
            Field::Tip => self.tip.clone(),
            Field::Origin(_) | Field::LinkOffset(_) => link.and_then(|l| l.shape.clone()),
            Field::Axis(_) => link.and_then(|l| l.axis.clone().or_else(|| l.shape.clone())),
            Field::Mass(_) => link.map(|l| l.mass.clone()),
            Field::CentreOfMass(_) => link.map(|l| l.com.clone()),
            Field::Inertia(_) => link.and_then(|l| l.inertia.clone()),
            Field::Spring(_) => link.and_then(|l| l.spring.clone()),
            Field::Limits(_) => link.and_then(|l| l.limits.clone()),
        }
        .or_else(|| link.map(|l| l.whole.clone()))
    }
}

/// Parses an arm file's text. `origin` names the file in error messages.
///
/// ```
/// let text = r#"
/// name = "one-link"
/// gravity = [0.0, -9.81, 0.0]
/// [[links]]
/// joint = "revolute"
/// dh = { a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }
/// mass = 1.0
/// com = [-0.5, 0.0, 0.0]
/// "#;
/// let arm = freeswing_model::parse_arm(text, "inline")?;
/// assert_eq!(arm.chain.dof(), 1);
/// # Ok::<(), freeswing_model::ArmFileError>(())
/// ```
pub fn parse_arm(text: &str, origin: &str) -> Result<ArmFile, ArmFileError> {
    if text.len() > MAX_ARM_FILE_BYTES {
        return Err(ArmFileError::TooLarge {
            origin: origin.into(),
        });
    }
    let raw: RawArm = toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map(|s| line_col(text, s.start)).unwrap_or((1, 1));
        ArmFileError::Syntax {
            origin: origin.into(),
            line,
            column,
            message: e.message().trim().to_string(),
        }
    })?;
    let convention = match raw.convention {
        RawConvention::Standard => DhConvention::Standard,
        RawConvention::Modified => DhConvention::Modified,
    };
    let mut joints = Vec::with_capacity(raw.links.len());
    let mut dh_rows = Vec::with_capacity(raw.links.len());
    let mut link_spans = Vec::with_capacity(raw.links.len());
    for (i, spanned) in raw.links.iter().enumerate() {
        let whole = spanned.span();
        let l = spanned.get_ref();
        let layout = |message: &str| ArmFileError::Layout {
            origin: origin.into(),
            line: line_col(text, whole.start).0,
            joint: i + 1,
            message: message.into(),
        };
        let kind = match l.joint {
            RawKind::Revolute => JointKind::Revolute,
            RawKind::Prismatic => JointKind::Prismatic,
        };
        let (origin_pose, axis, link_offset, dh, shape_span) = match (&l.dh, &l.origin) {
            (Some(_), Some(_)) => {
                return Err(layout(
                    "give either `dh` or `origin` (with `axis`), not both",
                ));
            }
            (None, None) => {
                return Err(layout(
                    "missing the joint geometry: give `dh = { a, alpha, d, theta }` or `origin = { xyz, rpy }` with `axis`",
                ));
            }
            (Some(dh), None) => {
                if l.axis.is_some() {
                    return Err(layout(
                        "`axis` goes with `origin`; a D-H joint moves about its z axis",
                    ));
                }
                let r = dh.get_ref();
                let p = DhParams {
                    a: r.a.0,
                    alpha: r.alpha.0,
                    d: r.d.0,
                    theta: r.theta.0,
                };
                let (o, off) = p.transforms(convention);
                (o, Vec3::z(), off, Some(p), dh.span())
            }
            (None, Some(o)) => {
                let r = o.get_ref();
                let rpy = Vec3::new(r.rpy[0].0, r.rpy[1].0, r.rpy[2].0);
                let axis = l
                    .axis
                    .as_ref()
                    .map(|a| vec3(a.get_ref()))
                    .unwrap_or(Vec3::z());
                (
                    from_xyz_rpy(vec3(&r.xyz), rpy),
                    axis,
                    crate::spatial::identity(),
                    None,
                    o.span(),
                )
            }
        };
        let inertia = l.inertia.as_ref().map(|s| {
            let r = s.get_ref();
            Matrix3::new(
                r.ixx.0, r.ixy.0, r.ixz.0, r.ixy.0, r.iyy.0, r.iyz.0, r.ixz.0, r.iyz.0, r.izz.0,
            )
        });
        joints.push(JointSpec {
            name: l.name.clone(),
            kind,
            origin: origin_pose,
            axis,
            link_offset,
            link: LinkInertia {
                mass: l.mass.get_ref().0,
                com: vec3(l.com.get_ref()),
                inertia,
            },
            spring: l.spring.as_ref().map(|s| Spring {
                stiffness: s.get_ref().stiffness.0,
                rest: s.get_ref().rest.0,
            }),
            limits: l.limits.as_ref().map(|s| Limits {
                lower: s.get_ref()[0].0,
                upper: s.get_ref()[1].0,
            }),
        });
        dh_rows.push(dh);
        link_spans.push(LinkSpans {
            whole,
            shape: Some(shape_span),
            axis: l.axis.as_ref().map(|a| a.span()),
            mass: l.mass.span(),
            com: l.com.span(),
            inertia: l.inertia.as_ref().map(|s| s.span()),
            spring: l.spring.as_ref().map(|s| s.span()),
            limits: l.limits.as_ref().map(|s| s.span()),
        });
    }
    let spans = Spans {
        gravity: raw.gravity.span(),
        tip: raw.tip.as_ref().map(|t| t.span()),
        links: link_spans,
    };
    let name = raw.name.clone().unwrap_or_else(|| {
        Path::new(origin)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "arm".into())
    });
    let spec = ChainSpec {
        name,
        joints,
        gravity: vec3(raw.gravity.get_ref()),
        tip: raw
            .tip
            .as_ref()
            .map(|t| vec3(t.get_ref()))
            .unwrap_or_default(),
    };
    let chain = Chain::new(spec).map_err(|e| ArmFileError::Invalid {
        origin: origin.into(),
        line: spans.of(e.field()).map(|s| line_col(text, s.start).0),
        error: e,
    })?;
    Ok(ArmFile {
        chain,
        origin: origin.into(),
        convention,
        dh: dh_rows,
    })
}

/// Reads and parses an arm file.
pub fn load_arm_file(path: &Path) -> Result<ArmFile, ArmFileError> {
    let origin = path.display().to_string();
    let bytes = read_bounded(path, MAX_ARM_FILE_BYTES).map_err(|f| match f {
        ReadFailure::Io(error) => ArmFileError::Read {
            origin: origin.clone(),
            error,
        },
        ReadFailure::NotRegular => ArmFileError::NotAFile {
            origin: origin.clone(),
        },
        ReadFailure::TooLarge => ArmFileError::TooLarge {
            origin: origin.clone(),
        },
    })?;
    let text = String::from_utf8(bytes).map_err(|e| ArmFileError::Read {
        origin: origin.clone(),
        error: std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()),
    })?;
    parse_arm(&text, &origin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn angles() {
        let cases = [
            ("pi", PI),
            ("-pi", -PI),
            ("pi/2", PI / 2.0),
            ("-pi/4", -PI / 4.0),
            ("3pi/4", 3.0 * PI / 4.0),
            ("3*pi/4", 3.0 * PI / 4.0),
            ("-0.5 * pi", -PI / 2.0),
            ("90deg", PI / 2.0),
            ("-45 deg", -PI / 4.0),
        ];
        for (t, v) in cases {
            let got = parse_angle(t).unwrap_or(f64::NAN);
            assert!((got - v).abs() < 1e-15, "{t}: {got} != {v}");
        }
        for bad in [
            "", "p", "pi/0", "pi/", "2**pi", "xpi", "pi*2", "nan deg", "inf deg", "1e400deg",
        ] {
            assert!(parse_angle(bad).is_none(), "{bad} accepted");
        }
    }

    #[test]
    fn line_col_counts_from_one() {
        let t = "ab\ncd\nef";
        assert_eq!(line_col(t, 0), (1, 1));
        assert_eq!(line_col(t, 4), (2, 2));
        assert_eq!(line_col(t, 100), (3, 3));
    }
}
