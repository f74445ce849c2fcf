//! Slice planes for spatial arms (eq. 48): the boundary surface of a spatial arm's post-failure
//! workspace is traced where it meets a plane.

use crate::error::TraceError;
use freeswing_model::OptionProblem;
use freeswing_model::{Failure, JacobianRows, Vec3};
use std::str::FromStr;

/// The slice plane `normal . p = offset`, with a unit normal.
///
/// ```
/// use freeswing_trace::Plane;
/// let p: Plane = "z=1".parse()?;
/// assert_eq!(p.offset(), 1.0);
/// let q = Plane::new(freeswing_model::Vec3::new(0.0, 0.0, 2.0), 2.0)?;
/// assert_eq!(p, q);
/// assert!(Plane::new(freeswing_model::Vec3::zeros(), 1.0).is_err());
/// # Ok::<(), freeswing_trace::TraceError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    normal: Vec3,
    offset: f64,
}

impl Plane {
    /// The plane `normal . p = offset`; `normal` is normalised (and `offset` with it). Refused: a
    /// zero or non-finite normal, a non-finite offset.
    pub fn new(normal: Vec3, offset: f64) -> Result<Plane, TraceError> {
        let len = normal.norm();
        if !(len.is_finite()
            && len > 0.0
            && offset.is_finite()
            && normal.iter().all(|v| v.is_finite()))
        {
            return Err(TraceError::BadPlane {
                normal: [normal.x, normal.y, normal.z],
                offset,
            });
        }
        Ok(Plane {
            normal: normal / len,
            offset: offset / len,
        })
    }

    /// The unit normal.
    pub fn normal(&self) -> Vec3 {
        self.normal
    }
    /// The offset along the normal.
    pub fn offset(&self) -> f64 {
        self.offset
    }
    /// The slice equation (eq. 48) at `kin`'s configuration: its residual `v . f(q) - c` and its
    /// gradient `v^T J` written into `gradient` (one entry per joint); `jac` is scratch for the
    /// position Jacobian.
    pub(crate) fn equation_into(
        &self,
        kin: &freeswing_model::Kinematics<'_>,
        jac: &mut nalgebra::DMatrix<f64>,
        mut gradient: impl FnMut(usize, f64),
    ) -> f64 {
        kin.jacobian_into(freeswing_model::JacobianRows::Position, jac);
        let v = self.normal;
        for j in 0..jac.ncols() {
            gradient(j, v.x * jac[(0, j)] + v.y * jac[(1, j)] + v.z * jac[(2, j)]);
        }
        v.dot(kin.tip()) - self.offset
    }

    /// `[nx, ny, nz, c]`.
    pub fn to_array(&self) -> [f64; 4] {
        [self.normal.x, self.normal.y, self.normal.z, self.offset]
    }

    /// Two orthonormal directions in the plane `(u, v)`, as a picture shows them: for a plane
    /// normal to z, x and y; for a vertical plane, `u` horizontal (its largest component
    /// positive, so the slice `y = 0` is seen with x to the right) and `v` up, as nearly along z
    /// as the plane allows.
    pub fn axes(&self) -> (Vec3, Vec3) {
        let n = self.normal;
        if n.z.abs() > 0.9 {
            let u = (Vec3::x() - n * n.x).normalize();
            return (u, n.cross(&u));
        }
        let u = Vec3::z().cross(&n).normalize();
        let v = n.cross(&u);
        let dominant = if u.x.abs() >= u.y.abs() { u.x } else { u.y };
        (if dominant < 0.0 { -u } else { u }, v)
    }

    /// A short name of an in-plane direction for an axis label: `x`, `-y`, ... when it is a base
    /// axis, else its components.
    pub fn axis_name(direction: &Vec3) -> String {
        for (i, name) in ["x", "y", "z"].iter().enumerate() {
            if (direction[i].abs() - 1.0).abs() < 1e-9 {
                return if direction[i] > 0.0 {
                    (*name).to_string()
                } else {
                    format!("-{name}")
                };
            }
        }
        format!(
            "({:.2}, {:.2}, {:.2})",
            direction.x, direction.y, direction.z
        )
    }

    /// The point of the plane closest to the origin.
    pub fn origin(&self) -> Vec3 {
        self.normal * self.offset
    }

    /// In-plane coordinates of a point.
    pub fn project(&self, p: &Vec3) -> [f64; 2] {
        let (u, v) = self.axes();
        let d = p - self.origin();
        [d.dot(&u), d.dot(&v)]
    }

    /// The point with in-plane coordinates `c`.
    pub fn lift(&self, c: [f64; 2]) -> Vec3 {
        let (u, v) = self.axes();
        self.origin() + u * c[0] + v * c[1]
    }

    /// The slice for `failure`'s arm: none for a planar arm (refused if given), required for a
    /// spatial one.
    pub fn check_for(
        failure: &Failure<'_>,
        plane: Option<Plane>,
    ) -> Result<Option<Plane>, TraceError> {
        match (failure.task(), plane) {
            (JacobianRows::PlanarXY, Some(_)) => Err(TraceError::SliceNotAllowed),
            (JacobianRows::PlanarXY, None) => Ok(None),
            (_, None) => Err(TraceError::SliceRequired),
            (_, Some(p)) => Ok(Some(p)),
        }
    }
}

/// `"z=1"` (also `x=`, `y=`) or `"nx,ny,nz,c"` for `n . p = c`.
impl FromStr for Plane {
    type Err = TraceError;
    fn from_str(s: &str) -> Result<Plane, TraceError> {
        let bad = || TraceError::BadOption {
            option: "plane",
            problem: OptionProblem::Unreadable {
                text: s.to_string(),
                form: "z=1 (or x=, y=) or nx,ny,nz,c",
            },
        };
        if let Some((axis, value)) = s.split_once('=') {
            let c: f64 = value.trim().parse().map_err(|_| bad())?;
            let normal = match axis.trim() {
                "x" => Vec3::x(),
                "y" => Vec3::y(),
                "z" => Vec3::z(),
                _ => return Err(bad()),
            };
            return Plane::new(normal, c);
        }
        let v: Vec<f64> = s
            .split(',')
            .map(|t| t.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad())?;
        match v.as_slice() {
            [a, b, c, d] => Plane::new(Vec3::new(*a, *b, *c), *d),
            _ => Err(bad()),
        }
    }
}
