//! Every zero-torque inverse-kinematic solution of a planar three-link arm (paper Section 2).
//!
//! For a tip point `p` and a failed joint `k`, the paper maps the arm onto the "specific case" of
//! point pseudomasses at the joints (eqs. 16-19), eliminates `c3` and `c2` (eqs. 6-7) and squares
//! away the sines (eqs. 8-14) to get a degree-6 polynomial in `c1 = cos(psi_1)` (eq. 15). Every
//! real root in `[-1, 1]` gives cosines for all three absolute angles; all sign choices of the sines
//! are tried, kept when they satisfy every row of eq. 4, polished by Newton steps on eq. 4, and
//! deduplicated; stability is eq. 5. The special cases have paths of their own:
//!
//! * `m^_2 = 0`: eq. 4 gives `c1 = -m^_3 p_x / (l1 m^_1)` directly; links 2-3 then solve a two-link
//!   problem (both elbows);
//! * `m^_3 = 0`: `c2` is proportional to `c1`, and the circle condition on link 3 squares out to a
//!   polynomial of degree 8 in `c1`;
//! * `p_y = 0`: `D = 0` makes eq. 15 `F^2 = 0`, every root double: the roots of `F` are solved;
//! * a polynomial that vanishes identically (or zero gravity): infinitely many solutions, reported
//!   as such.
//!
//! Gravity may point anywhere in the plane: the problem is solved in a frame rotated so that
//! gravity is along `-y`, and angles are mapped back. Joint angle offsets, axis signs and a base
//! away from the origin are read from the general chain.
//!
//! ## Joint limits and hard stops
//!
//! With the failure's limits in force ([`Failure::limits`]), free rests are kept only when every
//! actuated joint is within its limits and the failed joint strictly between its stops. Rests on
//! a stop come from the reduced arm, the failed joint fixed at the stop: two links move, and a
//! planar two-link arm reaches a point in at most two ways, in closed form. With joint 1 on its
//! stop, links 2-3 reach from joint 2; with joint 2 on its stop, links 1 and 2 are one rigid link
//! from joint 1 to joint 3 (length `|l1 + l2 e^(i delta)|`, `delta` the fixed angle between
//! them); with joint 3 on its stop, links 2 and 3 are one. Each such configuration is kept when
//! the torque `tau_K = g s_K sum_i M_i l_i cos psi_i` (the third row of eq. 4 times gravity and
//! the axis sign) pushes the joint into that stop ([`Failure::torque_holds`]) and the actuated
//! joints are within their limits; stop rests are always stable.

use construction::{CONSTRUCTION_TOLERANCE, Construction, circle_polynomial, eq15};
use freeswing_model::{Chain, Failure, JointIndex, JointKind, Kinematics, RestKind, wrap_angle};
use freeswing_polyroot::Poly;
use freeswing_polyroot::{real_roots_with_bound, untrusted_around};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

mod construction;

/// Why an arm cannot be solved by the polynomial method.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanarError {
    /// Not three joints.
    #[error("the polynomial method takes three-joint arms; this one has {0} joints")]
    NotThreeJoints(usize),
    /// A prismatic joint.
    #[error("joint {0} is prismatic; the polynomial method takes three revolute joints")]
    Prismatic(usize),
    /// Not planar.
    #[error(
        "the arm is not planar in the base x-y plane with gravity in that plane (all axes along z, everything in z = 0)"
    )]
    NotPlanar,
    /// A link of zero length.
    #[error("link {0} has zero length; the polynomial method needs non-zero link lengths")]
    ZeroLength(usize),
    /// A centre of mass off its link line.
    #[error(
        "the centre of mass of link {joint} is {offset:e} m off the line of the link; the polynomial method needs centres of mass on the link lines (use the numeric solver)"
    )]
    ComOffLine {
        /// One-based link number.
        joint: usize,
        /// Distance from the line.
        offset: f64,
    },
    /// A spring on the failed joint.
    #[error(
        "joint {0} has a spring; the polynomial method covers gravity torque only (use the numeric solver)"
    )]
    Spring(usize),
    /// The joint does not swing freely ([`freeswing_model::Failure::mode`]): the polynomial is
    /// that of its rests.
    #[error("the polynomial method solves a free-swinging joint; this one is {0}")]
    NotFree(String),
    /// The failed joint is not one of the three.
    #[error("failed joint {0} is not one of joints 1 to 3")]
    FailedJoint(usize),
    /// The failure is partial (the joint still holds some torque): the polynomial is the
    /// free-swinging case `tau_K = 0`.
    #[error(
        "the polynomial method solves the free-swinging case; joint {joint} still holds |tau| <= {bound} (use the numeric solver)"
    )]
    PartialFailure {
        /// One-based joint number.
        joint: usize,
        /// The torque bound.
        bound: f64,
    },
    /// The point is not finite.
    #[error("the point ({0}, {1}) is not finite")]
    NonFinitePoint(f64, f64),
}

/// A planar three-link arm in the paper's terms, with what is needed to map back to the chain.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarArm {
    /// Link lengths `l_i` (joint to joint, the last to the tip).
    l: [f64; 3],
    /// Link masses `m_i`.
    m: [f64; 3],
    /// Centre-of-mass distances `d_i` from joint `i` along link `i`.
    d: [f64; 3],
    /// Joint 1's position in the base frame.
    base: [f64; 2],
    /// Rotation taking the base frame to the gravity-aligned frame (gravity along -y).
    beta: f64,
    /// Absolute link angles at `q = 0` in the gravity-aligned frame.
    phi: [f64; 3],
    /// `+1` for axes along `+z`, `-1` along `-z`.
    axis_sign: [f64; 3],
    gravity: f64,
    springs: [bool; 3],
}

/// One rest configuration: a zero-torque one, or one on a stop of the failed joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarSolution {
    /// Relative joint values of the chain: periodic ones wrapped to `[-pi, pi)`, or, for a joint
    /// with limits in force, the value within them ([`freeswing_model::Limits::representative`];
    /// exactly the stop for the failed joint on a stop).
    pub q: [f64; 3],
    /// Absolute link angles `psi` in the gravity-aligned frame (the paper's, eq. 2).
    pub psi: [f64; 3],
    /// How the failed joint rests.
    pub rest: RestKind,
    /// Stable: eq. 5 (the outboard centre of mass strictly below the failed joint) for a free
    /// rest; always for a stop rest.
    pub stable: bool,
    /// `d tau_k / d q_k` (positive when a free rest is stable), as the general model's margin.
    pub margin: f64,
    /// The torque `tau_K` an actuator would have to supply there: 0 for a free rest, the torque
    /// pressing the joint into its stop otherwise (positive on the lower stop, negative on the
    /// upper one).
    pub torque: f64,
    /// The largest residual of eq. 4 (free rests, after polishing; the moment row scaled by mass)
    /// or of the tip position (stop rests), in metres.
    pub residual: f64,
    /// Whether all three joint values lie within the chain's limits, whether or not the failure
    /// respects them (always true when it does).
    pub within_limits: bool,
    /// 1, or 2 when the configuration sits on a multiplicity boundary (a fold, where two
    /// solutions meet): it then counts twice, so counts stay even across the fold.
    pub multiplicity: usize,
}

/// All zero-torque configurations reaching a point.
#[derive(Clone, Debug, PartialEq)]
pub enum SolutionSet {
    /// Finitely many.
    Finite(Vec<PlanarSolution>),
    /// Infinitely many (the polynomial vanishes identically, or gravity is zero).
    Infinite,
}

/// Solution counts at a point (with multiplicity), free and stop rests together.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Counts {
    /// Stable solutions (every stop rest is one).
    pub stable: usize,
    /// All solutions.
    pub all: usize,
    /// Of them, rests on a stop of the failed joint.
    pub on_stop: usize,
    /// Infinitely many solutions.
    pub infinite: bool,
}

/// Distinct configurations at one point: at most two per root of a degree-8 polynomial.
const MAX_SOLUTIONS: usize = 16;

fn angle_close(a: f64, b: f64, tol: f64) -> bool {
    wrap_angle(a - b).abs() <= tol
}

/// A solution as the solver keeps it (compact, so that the per-point buffer stays small).
#[derive(Clone, Copy, Debug, Default)]
struct Kept {
    psi: [f64; 3],
    residual: f64,
    y_moment: f64,
    multiplicity: u8,
}

/// Inline storage for the solutions of one point.
struct Found {
    s: [Kept; MAX_SOLUTIONS],
    len: usize,
}

impl Found {
    fn new() -> Self {
        Self {
            s: [Kept::default(); MAX_SOLUTIONS],
            len: 0,
        }
    }
    fn as_slice(&self) -> &[Kept] {
        &self.s[..self.len]
    }
}

/// The problem at one point in the gravity-aligned frame.
struct PointProblem {
    l: [f64; 3],
    mh: [f64; 3],
    big_m: [f64; 3],
    px: f64,
    py: f64,
}

impl PointProblem {
    /// Eq. 4's residual from the sines and cosines of the absolute angles.
    fn residual_sc(&self, s: &Vec3a, c: &Vec3a) -> Vector3<f64> {
        let l = &self.l;
        Vector3::new(
            l[0] * c[0] + l[1] * c[1] + l[2] * c[2] - self.px,
            l[0] * s[0] + l[1] * s[1] + l[2] * s[2] - self.py,
            self.big_m[0] * l[0] * c[0] + self.big_m[1] * l[1] * c[1] + self.big_m[2] * l[2] * c[2],
        )
    }

    fn mass_scale(&self) -> f64 {
        self.big_m
            .iter()
            .chain(&self.mh)
            .fold(0.0f64, |a, m| a.max(m.abs()))
            .max(f64::MIN_POSITIVE)
    }

    /// Scaled residual: position rows in metres, the moment row divided by the mass scale.
    fn scaled(&self, r: &Vector3<f64>) -> f64 {
        r.x.abs().max(r.y.abs()).max(r.z.abs() / self.mass_scale())
    }

    /// The Jacobian of eq. 4's left side with respect to the absolute angles.
    #[rustfmt::skip]
    fn jacobian_sc(&self, s: &Vec3a, c: &Vec3a) -> Matrix3<f64> {
        let l = &self.l;
        let m = &self.big_m;
        Matrix3::new(
            -l[0] * s[0], -l[1] * s[1], -l[2] * s[2],
            l[0] * c[0], l[1] * c[1], l[2] * c[2],
            -m[0] * l[0] * s[0], -m[1] * l[1] * s[1], -m[2] * l[2] * s[2],
        )
    }

    /// Newton steps on eq. 4 from `start`; the polished angles and their scaled residual. One set
    /// of sines and cosines per step serves the residual, its check, the Jacobian and the caller.
    fn polish(&self, start: Angles) -> (Angles, f64) {
        let tiny = 1e-15 * self.l.iter().sum::<f64>();
        let mut at = start;
        let mut r = self.residual_sc(&at.s, &at.c);
        let mut best = (at, self.scaled(&r));
        for _ in 0..30 {
            if best.1 < tiny {
                break;
            }
            // The closed-form 3 x 3 inverse: a fraction of an LU's work.
            let Some(inverse) = self.jacobian_sc(&at.s, &at.c).try_inverse() else {
                break;
            };
            let step = -(inverse * r);
            if !step.iter().all(|x| x.is_finite()) {
                break;
            }
            at = at.advanced([step[0], step[1], step[2]]);
            r = self.residual_sc(&at.s, &at.c);
            let res = self.scaled(&r);
            if res < best.1 {
                best = (at, res);
            }
            if step.amax() < 1e-15 {
                break;
            }
        }
        best
    }

    /// `|det J| / (|J_1| |J_2| |J_3|)` for the Jacobian of eq. 4 in the absolute angles (rows
    /// normalised): zero exactly at a fold of the zero-torque set.
    fn singularity(&self, psi: &[f64; 3]) -> f64 {
        let (s, c) = sc(psi);
        let j = self.jacobian_sc(&s, &c);
        let norms: f64 = (0..3).map(|r| j.row(r).norm()).product();
        if norms == 0.0 {
            0.0
        } else {
            (j.determinant() / norms).abs()
        }
    }

    /// Eq. 5's left side (negative when stable).
    fn y_moment(&self, psi: &[f64; 3]) -> f64 {
        self.y_moment_s(&sc(psi).0)
    }

    /// Eq. 5's left side from the sines of the absolute angles.
    fn y_moment_s(&self, s: &Vec3a) -> f64 {
        (0..3).map(|i| self.big_m[i] * self.l[i] * s[i]).sum()
    }
}

type Vec3a = [f64; 3];

/// Absolute angles with their sines and cosines.
#[derive(Clone, Copy)]
struct Angles {
    psi: [f64; 3],
    s: Vec3a,
    c: Vec3a,
}

impl Angles {
    fn new(psi: [f64; 3]) -> Angles {
        let (s, c) = sc(&psi);
        Angles { psi, s, c }
    }

    /// The angles moved by `step`. A polishing step is tiny: below `1e-6` the sines and cosines
    /// are rotated by the step's (`sin d = d - d^3 / 6`, `cos d = 1 - d^2 / 2`, both exact to
    /// rounding there) instead of being computed afresh.
    fn advanced(&self, step: [f64; 3]) -> Angles {
        let psi = std::array::from_fn(|i| self.psi[i] + step[i]);
        if step.iter().any(|d| d.abs() > 1e-6) {
            return Angles::new(psi);
        }
        let mut s = self.s;
        let mut c = self.c;
        for i in 0..3 {
            let d = step[i];
            let (sd, cd) = (d - d * d * d / 6.0, 1.0 - 0.5 * d * d);
            s[i] = self.s[i] * cd + self.c[i] * sd;
            c[i] = self.c[i] * cd - self.s[i] * sd;
        }
        Angles { psi, s, c }
    }

    /// From the cosines and sines (each pair of unit length to rounding), taking the angles by
    /// `atan2`.
    fn from_unit(c: Vec3a, s: Vec3a) -> Angles {
        Angles {
            psi: std::array::from_fn(|i| s[i].atan2(c[i])),
            s,
            c,
        }
    }
}

fn sc(psi: &[f64; 3]) -> (Vec3a, Vec3a) {
    let (s0, c0) = psi[0].sin_cos();
    let (s1, c1) = psi[1].sin_cos();
    let (s2, c2) = psi[2].sin_cos();
    ([s0, s1, s2], [c0, c1, c2])
}

/// The square root of `1 - c^2`, for a cosine that may stray slightly outside `[-1, 1]`.
fn sine_of(c: f64) -> f64 {
    (1.0 - c * c).max(0.0).sqrt()
}

impl PlanarArm {
    /// Reads the paper's parameters from a general chain, or says why it is not eligible: three
    /// revolute joints, planar in the base x-y plane with gravity in the plane, non-zero link
    /// lengths, centres of mass on the link lines (relative tolerance `1e-9`).
    pub fn from_chain(chain: &Chain) -> Result<PlanarArm, PlanarError> {
        if chain.dof() != 3 {
            return Err(PlanarError::NotThreeJoints(chain.dof()));
        }
        for (i, j) in chain.joints().iter().enumerate() {
            if j.kind() == JointKind::Prismatic {
                return Err(PlanarError::Prismatic(i + 1));
            }
        }
        if !chain.is_planar() {
            return Err(PlanarError::NotPlanar);
        }
        let kin = Kinematics::new(chain);
        let o = kin.joint_origins();
        let ends = [o[1], o[2], *kin.tip()];
        let reach = chain.reach().unwrap_or(1.0).max(f64::MIN_POSITIVE);
        let g = chain.gravity();
        let gravity = g.norm();
        let beta = if gravity > 0.0 {
            -PI / 2.0 - g.y.atan2(g.x)
        } else {
            0.0
        };
        let (sb, cb) = beta.sin_cos();
        let mut l = [0.0; 3];
        let mut d = [0.0; 3];
        let mut m = [0.0; 3];
        let mut phi = [0.0; 3];
        let mut axis_sign = [1.0; 3];
        for i in 0..3 {
            let v = ends[i] - o[i];
            l[i] = v.norm();
            if l[i] <= 1e-12 * reach {
                return Err(PlanarError::ZeroLength(i + 1));
            }
            let u = v / l[i];
            let rel = kin.coms()[i] - o[i];
            d[i] = rel.dot(&u);
            let off = (rel - u * d[i]).norm();
            m[i] = chain.joints()[i].link().mass;
            if off > 1e-9 * reach && m[i] > 0.0 {
                return Err(PlanarError::ComOffLine {
                    joint: i + 1,
                    offset: off,
                });
            }
            // Angle of the link in the gravity-aligned frame at q = 0.
            phi[i] = (sb * u.x + cb * u.y).atan2(cb * u.x - sb * u.y);
            axis_sign[i] = kin.axes()[i].z.signum();
        }
        let joints = chain.joints();
        Ok(PlanarArm {
            l,
            m,
            d,
            base: [o[0].x, o[0].y],
            beta,
            phi,
            axis_sign,
            gravity,
            springs: [0, 1, 2].map(|i| joints[i].spring().is_some_and(|s| s.stiffness != 0.0)),
        })
    }

    /// The pseudomasses `m^_i` for a failure of joint `k` (eqs. 16-19).
    pub fn pseudomasses(&self, k: JointIndex) -> Result<[f64; 3], PlanarError> {
        let (l, m, d) = (&self.l, &self.m, &self.d);
        // eq. 16, with m_4 = 0
        let eq16 = |i: usize| {
            let next = if i + 1 < 3 {
                (l[i + 1] - d[i + 1]) / l[i + 1] * m[i + 1]
            } else {
                0.0
            };
            d[i] * m[i] / l[i] + next
        };
        match k.get() {
            0 => Ok([eq16(0), eq16(1), eq16(2)]),
            1 => {
                let (m2, m3) = (eq16(1), eq16(2));
                Ok([-m2 - m3, m2, m3]) // eq. 17
            }
            2 => {
                let m3 = eq16(2);
                Ok([0.0, -m3, m3]) // eqs. 18-19
            }
            _ => Err(PlanarError::FailedJoint(k.number())),
        }
    }

    /// Solves; `Ok(false)` for infinitely many solutions.
    fn solve_into(&self, pr: &PointProblem, found: &mut Found) -> bool {
        // Out of reach: no configuration at all (the annulus of the three links).
        let l = pr.l;
        let r = pr.px.hypot(pr.py);
        let max_reach = l[0] + l[1] + l[2];
        let min_reach = (l[0] - l[1] - l[2])
            .max(l[1] - l[0] - l[2])
            .max(l[2] - l[0] - l[1])
            .max(0.0);
        if r > max_reach * (1.0 + 1e-12) || r < min_reach * (1.0 - 1e-12) {
            return true;
        }
        if self.gravity == 0.0 {
            return false;
        }
        let scale_m = pr.mass_scale();
        let tiny = 1e-12 * scale_m;
        let (m1, m2, m3) = (pr.mh[0], pr.mh[1], pr.mh[2]);
        if m2.abs() <= tiny {
            // m^_2 = 0: eq. 4 gives c1 directly (the first and third rows combined).
            if m1.abs() <= tiny {
                if (m3 * pr.px).abs() <= tiny * l.iter().sum::<f64>() {
                    return false;
                }
                return true;
            }
            let c1 = -m3 * pr.px / (l[0] * m1);
            if c1.abs() <= 1.0 + 1e-12 {
                let c1 = c1.clamp(-1.0, 1.0);
                for s1 in [sine_of(c1), -sine_of(c1)] {
                    let psi1 = s1.atan2(c1);
                    self.two_link_candidates(pr, psi1, found, 1);
                }
            }
            return true;
        }
        let (tracked, factor) = if m3.abs() <= tiny {
            circle_polynomial(pr)
        } else {
            eq15(pr)
        };
        // Identically zero (to within its construction's rounding): infinitely many solutions.
        if tracked.p.max_abs_coefficient()
            <= 1e3 * CONSTRUCTION_TOLERANCE * tracked.m.max_abs_coefficient()
        {
            return false;
        }
        let Ok(roots) =
            real_roots_with_bound(&tracked.p, &tracked.m, -1.0..=1.0, CONSTRUCTION_TOLERANCE)
        else {
            return false;
        };
        for root in roots.as_slice() {
            let before = found.len;
            let mult = root.multiplicity.max(if factor { 2 } else { 1 });
            // A cluster is where the polynomial's sign cannot be trusted: a double root there,
            // or two simple roots the construction's rounding hides (a polynomial flat over a
            // stretch: a random arm of the property test had roots at c1 = 0.936 and 0.9998 reported as
            // one double root at 0.988). Candidates come from across that stretch.
            self.candidates_at(pr, root.x, mult, found);
            if root.multiplicity >= 2
                && let Some((a, b)) = cluster_stretch(&tracked, root.x)
            {
                for i in 0..=8 {
                    self.candidates_at(pr, a + (b - a) * f64::from(i) / 8.0, mult, found);
                }
            }
            // A multiple root that gave a single configuration where eq. 4's Jacobian is singular is
            // a fold (two solutions meeting): count it twice. A cluster can also be two distinct
            // configurations sharing `c1`, or a genuine root beside a spurious one: those are not
            // singular there and count once.
            if mult >= 2 && found.len == before + 1 && pr.singularity(&found.s[before].psi) < 1e-5 {
                found.s[before].multiplicity = 2;
            }
        }
        true
    }

    /// The configurations eq. 4 gives from a root (or a seed) `c1` of the tracked polynomial:
    /// `c2` from eq. 7 (or the `m^_3 = 0` relation), every sign pattern of the sines that closes
    /// link 3 (all of them near `c = +-1` and for a multiple root), each polished by Newton and
    /// kept when it solves eq. 4 and is new.
    fn candidates_at(&self, pr: &PointProblem, c1: f64, mult: usize, found: &mut Found) {
        let l = pr.l;
        let tiny = 1e-12 * pr.mass_scale();
        let (m2, m3) = (pr.mh[1], pr.mh[2]);
        let c1 = c1.clamp(-1.0, 1.0);
        let c2 = if m3.abs() <= tiny {
            -pr.big_m[0] * l[0] * c1 / (m2 * l[1])
        } else {
            // eq. 7
            (c1 * (m3 * l[0] - pr.big_m[0] * l[0]) - m3 * pr.px) / (m2 * l[1])
        };
        if c2.abs() > 1.0 + 1e-6 {
            return;
        }
        let c2 = c2.clamp(-1.0, 1.0);
        // Near c = +-1 a sine is very sensitive to its cosine (a root at 1 - 2e-9 read as 1
        // moves the sine by 6e-5), so the pre-filter is looser there and Newton decides.
        // The same holds at a cluster (two roots closer than the construction's rounding lets
        // the root finder separate): candidates from its middle are off by half the gap.
        let near_end = 1.0 - c1.abs() < 1e-4 || 1.0 - c2.abs() < 1e-4;
        // There every sign pattern goes to Newton, which keeps only true solutions.
        let filter = if near_end || mult >= 2 {
            f64::INFINITY
        } else {
            1e-4
        };
        for s1 in [sine_of(c1), -sine_of(c1)] {
            for s2 in [sine_of(c2), -sine_of(c2)] {
                // Link 3 closes the position (eq. 4, rows 1-2).
                let cx = (pr.px - l[0] * c1 - l[1] * c2) / l[2];
                let sy = (pr.py - l[0] * s1 - l[1] * s2) / l[2];
                if (cx * cx + sy * sy - 1.0).abs() > filter {
                    continue;
                }
                // The closing direction, normalised: the candidate's sines and cosines
                // need no recomputation.
                let h = (cx * cx + sy * sy).sqrt();
                let start = if h > 0.0 {
                    Angles::from_unit([c1, c2, cx / h], [s1, s2, sy / h])
                } else {
                    Angles::new([s1.atan2(c1), s2.atan2(c2), 0.0])
                };
                self.accept(pr, start, found);
            }
        }
    }

    /// Links 2-3 reaching `p - l1 e1` in closed form (both elbows), for a fixed `psi1`.
    fn two_link_candidates(&self, pr: &PointProblem, psi1: f64, found: &mut Found, _mult: usize) {
        let l = pr.l;
        let (rx, ry) = (pr.px - l[0] * psi1.cos(), pr.py - l[0] * psi1.sin());
        let rho2 = rx * rx + ry * ry;
        let c = (rho2 - l[1] * l[1] - l[2] * l[2]) / (2.0 * l[1] * l[2]);
        if c.abs() > 1.0 + 1e-9 {
            return;
        }
        let c = c.clamp(-1.0, 1.0);
        for s in [sine_of(c), -sine_of(c)] {
            let rel = s.atan2(c);
            let psi2 = ry.atan2(rx) - (l[2] * s).atan2(l[1] + l[2] * c);
            self.accept(pr, Angles::new([psi1, psi2, psi2 + rel]), found);
        }
    }

    /// Polishes a candidate, and keeps it if it solves eq. 4 and is new.
    fn accept(&self, pr: &PointProblem, start: Angles, found: &mut Found) {
        let (at, res) = pr.polish(start);
        let scale = pr.l.iter().sum::<f64>();
        if res.is_nan() || res > 1e-9 * scale {
            return;
        }
        let psi = at.psi.map(wrap_angle);
        if found
            .as_slice()
            .iter()
            .any(|s| (0..3).all(|i| angle_close(s.psi[i], psi[i], 1e-7)))
        {
            return;
        }
        if found.len >= MAX_SOLUTIONS {
            return;
        }
        found.s[found.len] = Kept {
            psi,
            residual: res,
            y_moment: pr.y_moment_s(&at.s),
            multiplicity: 1,
        };
        found.len += 1;
    }

    /// The two-link arm left when joint `k` is fixed at `q` (`k` is one of the three).
    fn reduced(&self, k: JointIndex, q: f64) -> ReducedGeometry {
        // psi_i - phi_i = sum over j <= i of s_j q_j: fixing q_k fixes psi_k - psi_(k-1).
        let composite = |i: usize| {
            let delta = self.phi[i] - self.phi[i - 1] + self.axis_sign[i] * q;
            let (l0, l1) = (self.l[i - 1], self.l[i]);
            let (x, y) = (l0 + l1 * delta.cos(), l1 * delta.sin());
            (delta, x.hypot(y), y.atan2(x))
        };
        match k.get() {
            0 => ReducedGeometry::First {
                psi1: self.phi[0] + self.axis_sign[0] * q,
            },
            1 => {
                let (delta, length, offset) = composite(1);
                ReducedGeometry::Second {
                    delta,
                    length,
                    offset,
                }
            }
            _ => {
                let (delta, length, offset) = composite(2);
                ReducedGeometry::Third {
                    delta,
                    length,
                    offset,
                }
            }
        }
    }

    /// Chain joint values from absolute angles in the gravity-aligned frame.
    pub fn joint_values(&self, psi: &[f64; 3]) -> [f64; 3] {
        let mut q = [0.0; 3];
        let mut prev = 0.0;
        for i in 0..3 {
            let abs = psi[i] - self.phi[i];
            q[i] = wrap_angle(self.axis_sign[i] * (abs - prev));
            prev = abs;
        }
        q
    }
}

impl PlanarArm {
    /// Link lengths `l_i` (joint to joint, the last to the tip).
    pub fn link_lengths(&self) -> [f64; 3] {
        self.l
    }
    /// Link masses `m_i`.
    pub fn masses(&self) -> [f64; 3] {
        self.m
    }
    /// Centre-of-mass distances `d_i` from joint `i` along link `i`.
    pub fn com_distances(&self) -> [f64; 3] {
        self.d
    }
    /// Joint 1's position in the base frame.
    pub fn base(&self) -> [f64; 2] {
        self.base
    }
}

/// The polynomial method for one failure of a planar three-link arm: the arm's parameters and the
/// failed joint's pseudomasses (eqs. 16-19), checked and computed once; then any number of points.
///
/// ```
/// use freeswing_model::{Failure, embedded};
/// use freeswing_rests::{PlanarFailure, SolutionSet};
/// let arm = embedded::load("paper-planar")?;
/// let failure = Failure::from_number(&arm, 2)?;
/// let planar = PlanarFailure::new(&failure)?;
/// let SolutionSet::Finite(sols) = planar.solve([0.41, -1.01])? else { unreachable!() };
/// // docs/conventions.md: two stable configurations at (0.41, -1.01) for the arm as stated.
/// assert_eq!(sols.iter().filter(|s| s.stable).count(), 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarFailure<'c> {
    arm: PlanarArm,
    failure: Failure<'c>,
    /// Pseudomasses `m^_i` (eqs. 16-19).
    mh: [f64; 3],
    /// `M_i` of eq. 3.
    big_m: [f64; 3],
    /// `(sin beta, cos beta)` of the rotation into the gravity-aligned frame.
    rotation: (f64, f64),
    /// Whether any limit is in force (else the filters are skipped).
    limited: bool,
    /// The reduced arm on each stop (lower, upper), when the failed joint has stops.
    stops: Option<[Reduced; 2]>,
}

/// The planar arm with the failed joint fixed on a stop: a two-link arm.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Reduced {
    rest: RestKind,
    geometry: ReducedGeometry,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum ReducedGeometry {
    /// Joint 1 fixed: link 1 at absolute angle `psi1`; links 2-3 reach from joint 2.
    First { psi1: f64 },
    /// Joint 2 fixed: links 1 and 2 one rigid link of length `length` at angle `offset` from
    /// link 1; `delta = psi2 - psi1`.
    Second {
        delta: f64,
        length: f64,
        offset: f64,
    },
    /// Joint 3 fixed: links 2 and 3 one rigid link; `delta = psi3 - psi2`.
    Third {
        delta: f64,
        length: f64,
        offset: f64,
    },
}

/// The absolute angles `(theta_a, theta_b)` of a two-link arm with lengths `a`, `b` reaching
/// `(x, y)` from its base: both elbows, or one (counted twice) at full stretch or fold.
fn two_link(a: f64, b: f64, x: f64, y: f64, mut emit: impl FnMut(f64, f64, u8)) {
    let rho2 = x * x + y * y;
    let c = (rho2 - a * a - b * b) / (2.0 * a * b);
    if c.is_nan() || c.abs() > 1.0 + 1e-9 {
        return;
    }
    let at_edge = c.abs() >= 1.0 - 1e-15;
    let c = c.clamp(-1.0, 1.0);
    let sines: &[f64] = if at_edge { &[0.0] } else { &[1.0, -1.0] };
    for sign in sines {
        let s = sign * sine_of(c);
        let rel = s.atan2(c);
        let ta = y.atan2(x) - (b * s).atan2(a + b * c);
        emit(ta, ta + rel, if at_edge { 2 } else { 1 });
    }
}

impl<'c> PlanarFailure<'c> {
    /// The polynomial method for `failure`, or why it does not apply: the arm is not an eligible
    /// planar three-link arm ([`PlanarArm::from_chain`]), the failed joint has a spring, or the
    /// failure is partial.
    pub fn new(failure: &Failure<'c>) -> Result<Self, PlanarError> {
        if !failure.mode().is_free() {
            return Err(PlanarError::NotFree(failure.mode().to_string()));
        }
        let arm = PlanarArm::from_chain(failure.chain())?;
        let k = failure.joint();
        if arm.springs[k.get()] {
            return Err(PlanarError::Spring(k.number()));
        }
        if failure.is_partial() {
            return Err(PlanarError::PartialFailure {
                joint: k.number(),
                bound: failure.torque_bound(),
            });
        }
        let mh = arm.pseudomasses(k)?;
        let big_m = [mh[0] + mh[1] + mh[2], mh[1] + mh[2], mh[2]]; // eq. 3
        let rotation = arm.beta.sin_cos();
        let stops = failure.stops().map(|l| {
            [
                (RestKind::LowerStop, l.lower),
                (RestKind::UpperStop, l.upper),
            ]
            .map(|(rest, q)| Reduced {
                rest,
                geometry: arm.reduced(k, q),
            })
        });
        Ok(Self {
            arm,
            failure: *failure,
            mh,
            big_m,
            rotation,
            limited: failure.has_limits(),
            stops,
        })
    }

    /// The arm's parameters.
    pub fn arm(&self) -> &PlanarArm {
        &self.arm
    }
    /// The failure.
    pub fn failure(&self) -> &Failure<'c> {
        &self.failure
    }

    fn problem(&self, p: [f64; 2]) -> Result<PointProblem, PlanarError> {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(PlanarError::NonFinitePoint(p[0], p[1]));
        }
        let base = self.arm.base;
        let (x, y) = (p[0] - base[0], p[1] - base[1]);
        let (sb, cb) = self.rotation;
        Ok(PointProblem {
            l: self.arm.l,
            mh: self.mh,
            big_m: self.big_m,
            px: cb * x - sb * y,
            py: sb * x + cb * y,
        })
    }

    /// The coefficients of eq. 15 at tip point `p` (base frame), lowest degree first: the
    /// degree-6 polynomial in `c1` (its degree-7 and -8 terms cancel exactly and are not formed).
    pub fn polynomial(&self, p: [f64; 2]) -> Result<Poly, PlanarError> {
        let pr = self.problem(p)?;
        Ok(eq15(&pr).0.p)
    }

    /// Every rest configuration reaching `p` (base frame): the zero-torque ones within the
    /// limits in force, and those on a stop of the failed joint (module documentation), sorted
    /// by rest kind and joint values.
    pub fn solve(&self, p: [f64; 2]) -> Result<SolutionSet, PlanarError> {
        let mut sols = Vec::new();
        if !self.rests(p, |s| sols.push(s))? {
            return Ok(SolutionSet::Infinite);
        }
        sols.sort_by(|a, b| {
            a.rest
                .cmp(&b.rest)
                .then(a.q.partial_cmp(&b.q).unwrap_or(std::cmp::Ordering::Equal))
        });
        Ok(SolutionSet::Finite(sols))
    }

    /// The numbers of stable and of all rests at `p` (with multiplicity), without allocating.
    pub fn count(&self, p: [f64; 2]) -> Result<Counts, PlanarError> {
        let mut c = Counts::default();
        let finite = self.rests(p, |s| {
            let n = s.multiplicity;
            c.all += n;
            if s.stable {
                c.stable += n;
            }
            if s.rest.is_stop() {
                c.on_stop += n;
            }
        })?;
        if !finite {
            return Ok(Counts {
                infinite: true,
                ..Counts::default()
            });
        }
        Ok(c)
    }

    /// Calls `emit` with every rest at `p`; `Ok(false)` for infinitely many free rests.
    fn rests(
        &self,
        p: [f64; 2],
        mut emit: impl FnMut(PlanarSolution),
    ) -> Result<bool, PlanarError> {
        let pr = self.problem(p)?;
        let mut found = Found::new();
        if !self.arm.solve_into(&pr, &mut found) {
            return Ok(false);
        }
        let scale = pr.mass_scale() * pr.l.iter().sum::<f64>();
        let arm = &self.arm;
        let chain = self.failure.chain();
        for k in found.as_slice() {
            let mut q = arm.joint_values(&k.psi);
            if self.limited && !self.failure.place(&mut q, RestKind::Free) {
                continue;
            }
            emit(PlanarSolution {
                q,
                psi: k.psi,
                rest: RestKind::Free,
                stable: k.y_moment < -1e-12 * scale,
                margin: -arm.gravity * k.y_moment,
                torque: 0.0,
                residual: k.residual,
                within_limits: chain.within_limits(&q),
                multiplicity: k.multiplicity as usize,
            });
        }
        if let Some(stops) = &self.stops {
            for reduced in stops {
                self.stop_rests(&pr, reduced, &mut emit);
            }
        }
        Ok(true)
    }

    /// The rests on one stop at the point of `pr`.
    fn stop_rests(
        &self,
        pr: &PointProblem,
        reduced: &Reduced,
        emit: &mut impl FnMut(PlanarSolution),
    ) {
        let l = pr.l;
        let mut candidate = |psi: [f64; 3], multiplicity: u8| {
            let (s, c) = sc(&psi);
            let arm = &self.arm;
            let mut q = arm.joint_values(&psi);
            if !self.failure.place(&mut q, reduced.rest) {
                return;
            }
            let k = self.failure.joint().get();
            let moment: f64 = (0..3).map(|i| pr.big_m[i] * l[i] * c[i]).sum();
            let torque = arm.gravity * arm.axis_sign[k] * moment;
            if !self.failure.torque_holds(reduced.rest, torque) {
                return;
            }
            let x = l[0] * c[0] + l[1] * c[1] + l[2] * c[2] - pr.px;
            let y = l[0] * s[0] + l[1] * s[1] + l[2] * s[2] - pr.py;
            emit(PlanarSolution {
                q,
                psi: psi.map(wrap_angle),
                rest: reduced.rest,
                stable: true,
                margin: -arm.gravity * pr.y_moment(&psi),
                torque,
                residual: x.abs().max(y.abs()),
                within_limits: true,
                multiplicity: multiplicity as usize,
            });
        };
        match reduced.geometry {
            ReducedGeometry::First { psi1 } => {
                let (s1, c1) = psi1.sin_cos();
                let (x, y) = (pr.px - l[0] * c1, pr.py - l[0] * s1);
                two_link(l[1], l[2], x, y, |a, b, m| candidate([psi1, a, b], m));
            }
            ReducedGeometry::Second {
                delta,
                length,
                offset,
            } => {
                if length <= 1e-12 * l[0].max(l[1]) {
                    return;
                }
                two_link(length, l[2], pr.px, pr.py, |a, b, m| {
                    let psi1 = a - offset;
                    candidate([psi1, psi1 + delta, b], m)
                });
            }
            ReducedGeometry::Third {
                delta,
                length,
                offset,
            } => {
                if length <= 1e-12 * l[1].max(l[2]) {
                    return;
                }
                two_link(l[0], length, pr.px, pr.py, |a, b, m| {
                    let psi2 = b - offset;
                    candidate([a, psi2, psi2 + delta], m)
                });
            }
        }
    }
}

/// The stretch of `[-1, 1]` about a cluster at `x` of `tracked` where the polynomial's sign is
/// not trusted, when it is wider than `1e-9`: candidates are seeded at nine points across it.
fn cluster_stretch(tracked: &Construction, x: f64) -> Option<(f64, f64)> {
    let stretch = untrusted_around(
        &tracked.p,
        &tracked.m,
        -1.0..=1.0,
        CONSTRUCTION_TOLERANCE,
        x,
    )
    .ok()?;
    let (a, b) = stretch.into_inner();
    (b - a > 1e-9).then_some((a, b))
}
