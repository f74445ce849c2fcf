//! The zero-torque system of an arm in polynomial form, for the homotopy solver: each revolute
//! joint `j` becomes a pair `(c_j, s_j)` with `c_j^2 + s_j^2 = 1`, each prismatic joint its
//! (scaled) displacement, and the equations are the tip rows `f(q) = p` and the failed joint's
//! rest condition `tau_K(q) = level` (eq. 4 with eq. 24's torque; `tau_K` is the torque an
//! actuator would supply against gravity). In the canonical form `B_i = B_{i-1} F_i Z(q_i)` every
//! one of them is multilinear: of degree at most one in each joint's variables.
//!
//! A spring on the failed joint adds `k (q_K - q_0)`, which is not polynomial in `(c_K, s_K)`:
//! such failures are refused ([`ZeroTorqueError::Spring`]), and the numeric solver answers
//! them. On a stop the failed joint is held at the stop's value and the system is the tip rows
//! alone in the other joints.

use fixed::FixedPose;
use freeswing_polyroot::homotopy::{
    BoxTest, Circle, Interval, MAX_VARIABLES, PolySystem, Scalar, Structure, StructureError,
};

mod fixed;

/// The most joints a zero-torque system has (a square system: task rows plus one, at most
/// six rows and one failed joint).
const MAX_JOINTS: usize = 8;
use freeswing_model::{Failure, JointKind};

/// Why an arm's rest set has no polynomial system here.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ZeroTorqueError {
    /// More or fewer joints than task rows plus one (a redundant arm's rests form families; too
    /// few joints make the system overdetermined).
    #[error("the arm has {dof} joints for {rows} task rows: the rest equations are square only with {} joints", rows + 1)]
    NotSquare {
        /// Joints.
        dof: usize,
        /// Task rows.
        rows: usize,
    },
    /// A spring on the failed joint makes `tau_K` transcendental in the joint angle.
    #[error("joint {joint} has a spring: its torque is not polynomial in cos and sin of the angle")]
    Spring {
        /// The failed joint (1-based).
        joint: usize,
    },
    /// The system's structure is malformed (a bug: the groups are built to partition the
    /// variables, one equation per variable).
    #[error(transparent)]
    Structure(#[from] StructureError),
    /// More variables than the solver takes.
    #[error("{0} polynomial variables: the homotopy solver takes at most {max}", max = MAX_VARIABLES)]
    TooLarge(usize),
}

/// A rigid transform with a weight: `(R, t, w)` acts on homogeneous points `(v, u)` as
/// `(R v + t u, w u)`. Joint motions have `w = 1`; their derivatives `w = 0`.
#[derive(Clone, Copy, Debug)]
struct Aff<T> {
    r: [[T; 3]; 3],
    t: [T; 3],
    w: T,
}

impl<T: Scalar> Aff<T> {
    fn identity() -> Self {
        let (o, z) = (T::one(), T::zero());
        Aff {
            r: [[o, z, z], [z, o, z], [z, z, o]],
            t: [z; 3],
            w: o,
        }
    }
    /// Applied to the homogeneous point `(v, u)`.
    fn apply(&self, v: &[T; 3], u: T) -> ([T; 3], T) {
        let mut o = [T::zero(); 3];
        for i in 0..3 {
            o[i] = self.r[i][0] * v[0] + self.r[i][1] * v[1] + self.r[i][2] * v[2] + self.t[i] * u;
        }
        (o, self.w * u)
    }
}

/// A joint's homogenised motion `Z(q_j)` by its pattern, so that products with it skip its
/// zeros: a revolute joint `[[c, -s, 0], [s, c, 0], [0, 0, w]]` with weight `w`; a prismatic
/// one `w I` with translation `(0, 0, d)` and weight `w` (a held joint has real values, `w = 1`).
#[derive(Clone, Copy, Debug)]
enum Motion<T> {
    Revolute { c: T, s: T, w: Weight<T> },
    Prismatic { w: Weight<T>, d: T },
}

/// A homogenising weight, or none where it is exactly one (a held joint, an affine
/// evaluation): no product then, which in interval arithmetic also means no outward rounding.
type Weight<T> = Option<T>;

/// `w v`.
#[inline]
fn weighted<T: Scalar>(w: Weight<T>, v: T) -> T {
    match w {
        Some(w) => w * v,
        None => v,
    }
}

impl<T: Scalar> Motion<T> {
    /// Applied to the homogeneous point `(v, u)`.
    fn apply(&self, v: &[T; 3], u: T) -> ([T; 3], T) {
        match *self {
            Motion::Revolute { c, s, w } => (
                [c * v[0] - s * v[1], s * v[0] + c * v[1], weighted(w, v[2])],
                weighted(w, u),
            ),
            Motion::Prismatic { w, d } => (
                [
                    weighted(w, v[0]),
                    weighted(w, v[1]),
                    weighted(w, v[2]) + d * u,
                ],
                weighted(w, u),
            ),
        }
    }
    /// Its rotation part applied to `v`.
    fn rotate(&self, v: &[T; 3]) -> [T; 3] {
        match *self {
            Motion::Revolute { c, s, w } => {
                [c * v[0] - s * v[1], s * v[0] + c * v[1], weighted(w, v[2])]
            }
            Motion::Prismatic { w, .. } => v.map(|e| weighted(w, e)),
        }
    }
    /// Its rotation part, transposed, applied to `v`.
    fn rotate_back(&self, v: &[T; 3]) -> [T; 3] {
        match *self {
            Motion::Revolute { c, s, w } => {
                [c * v[0] + s * v[1], c * v[1] - s * v[0], weighted(w, v[2])]
            }
            Motion::Prismatic { w, .. } => v.map(|e| weighted(w, e)),
        }
    }
}

/// A joint motion's derivative applied to a homogeneous point `(v, u)`, by its pattern: what
/// a transform applied to it has to multiply.
#[derive(Clone, Copy, Debug)]
enum Derivative<T> {
    /// `((a, b, 0), 0)`: a revolute joint's, by its cosine or sine.
    Planar(T, T),
    /// `((0, 0, c), u)` (`u` zero when `None`): by a revolute joint's weight, or a prismatic
    /// joint's displacement.
    Axial(T, Option<T>),
    /// Any `(v, u)`.
    Full([T; 3], T),
    Zero,
}

impl<T: Scalar> Aff<T> {
    /// The vector part of `self` applied to a derivative: `R v + t u`, without the products by
    /// the derivative's zeros.
    fn apply_derivative(&self, d: Derivative<T>) -> [T; 3] {
        let (r, t) = (&self.r, &self.t);
        let mut o = [T::zero(); 3];
        match d {
            Derivative::Planar(a, b) => {
                for i in 0..3 {
                    o[i] = r[i][0] * a + r[i][1] * b;
                }
            }
            Derivative::Axial(c, None) => {
                for i in 0..3 {
                    o[i] = r[i][2] * c;
                }
            }
            Derivative::Axial(c, Some(u)) => {
                for i in 0..3 {
                    o[i] = r[i][2] * c + t[i] * u;
                }
            }
            Derivative::Full(v, u) => o = self.apply(&v, u).0,
            Derivative::Zero => {}
        }
        o
    }

    /// `self` then the motion `m` (the composition `self * Z`).
    fn then_motion(&self, m: &Motion<T>) -> Aff<T> {
        // Written out entry by entry: `array::map` here did not compile to straight-line code
        // (its drain guard was a sixth of the homotopy's point solve).
        let r = &self.r;
        let mut out = *self;
        match *m {
            Motion::Revolute { c, s, w } => {
                for i in 0..3 {
                    out.r[i][0] = r[i][0] * c + r[i][1] * s;
                    out.r[i][1] = r[i][1] * c - r[i][0] * s;
                    out.r[i][2] = weighted(w, r[i][2]);
                    out.t[i] = weighted(w, self.t[i]);
                }
            }
            Motion::Prismatic { w, d } => {
                for i in 0..3 {
                    for j in 0..3 {
                        out.r[i][j] = weighted(w, r[i][j]);
                    }
                    out.t[i] = r[i][2] * d + weighted(w, self.t[i]);
                }
            }
        }
        let (Motion::Revolute { w, .. } | Motion::Prismatic { w, .. }) = *m;
        out.w = weighted(w, self.w);
        out
    }
}

/// What the zero-torque system's box test keeps of a box ([`PolySystem::test_box`]): the
/// tip in each joint's frame (`s[j]` for `j >= s_from`, from the joints after `j`) and the
/// point brought back before each joint (`p[j]`, `j < p_len`, from the joints before it).
#[derive(Clone, Copy, Debug)]
pub struct ChainMemo {
    s: [[Interval; 3]; POSITION_JOINTS],
    s_from: usize,
    p: [[Interval; 3]; POSITION_JOINTS],
    p_len: usize,
    /// Gravity in the frame after `F_j` (`j < g_len`), and the first moment of links `j..` in
    /// the frame after `Z_j` with their mass (`j >= q_from`): the torque's two chains.
    g: [[Interval; 3]; POSITION_JOINTS],
    g_len: usize,
    q: [([Interval; 3], Interval); POSITION_JOINTS],
    q_from: usize,
}

/// The joints of a square system for a position task (three tip rows and the torque).
const POSITION_JOINTS: usize = 4;

impl Default for ChainMemo {
    fn default() -> Self {
        let zero = [Interval::point(0.0); 3];
        ChainMemo {
            s: [zero; POSITION_JOINTS],
            s_from: POSITION_JOINTS,
            p: [zero; POSITION_JOINTS],
            p_len: 0,
            g: [zero; POSITION_JOINTS],
            g_len: 0,
            q: [(zero, Interval::point(0.0)); POSITION_JOINTS],
            q_from: POSITION_JOINTS,
        }
    }
}

/// One joint's place in the system.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Role {
    /// Variables `(c, s)` at this index, in this group.
    Revolute(usize, usize),
    /// The scaled displacement `u = d / L` at this index, in this group.
    Prismatic(usize, usize),
    /// Held at a value (the failed joint on a stop): `(cos, sin)` or `(L u)`.
    HeldRevolute(f64, f64),
    HeldPrismatic(f64),
}

/// The rest equations of one failure in polynomial form.
///
/// Variables are scaled so that real solutions are of size about one (revolute `c, s` in
/// `[-1, 1]`, prismatic `u = d / L` with `L` the chain's length scale), equations so that their
/// terms are too (tip rows over `L`, the torque over its bound `|g|` times the failed joint's
/// lever moment). The parameters are the point over `L` and, for a free rest, the torque level
/// over that bound ([`ZeroTorqueSystem::parameters`]).
#[derive(Clone, Debug)]
pub struct ZeroTorqueSystem {
    /// Fixed transforms `F_i` as rotation rows and translation.
    fixed: Vec<FixedPose>,
    roles: Vec<Role>,
    coms: Vec<[f64; 3]>,
    masses: Vec<f64>,
    tip: [f64; 3],
    gravity: [f64; 3],
    rows: usize,
    /// The failed joint, and whether the torque equation is in (free rest) or not (stop).
    k: usize,
    free: bool,
    length: f64,
    torque_scale: f64,
    size: usize,
    /// The revolute joints' `(c index, group)`: the circle equations, in order.
    circles: Vec<(usize, usize)>,
    structure: Structure,
    /// The chain's fingerprint, the failed joint and the stop held, mixed
    /// ([`PolySystem::identity`]): the system is a function of these.
    identity: u64,
}

/// The identity of the system of `chain` (its fingerprint) with joint `k` failed, held at `stop`.
fn identity_of(fingerprint: u64, k: usize, stop: Option<f64>) -> u64 {
    [fingerprint, k as u64, stop.map_or(u64::MAX, f64::to_bits)]
        .iter()
        .fold(0xcbf2_9ce4_8422_2325_u64, |h, v| {
            (h ^ v).wrapping_mul(0x0000_0100_0000_01b3).rotate_left(29)
        })
}

impl ZeroTorqueSystem {
    /// The free rests of `failure`: the tip rows and `tau_K = level`.
    pub fn free(failure: &Failure<'_>) -> Result<ZeroTorqueSystem, ZeroTorqueError> {
        Self::build(failure, None)
    }
    /// The rests with the failed joint held at `stop` (a stop's value): the tip rows alone.
    pub fn held(failure: &Failure<'_>, stop: f64) -> Result<ZeroTorqueSystem, ZeroTorqueError> {
        Self::build(failure, Some(stop))
    }

    fn build(
        failure: &Failure<'_>,
        stop: Option<f64>,
    ) -> Result<ZeroTorqueSystem, ZeroTorqueError> {
        let chain = failure.chain();
        let (n, rows) = (chain.dof(), failure.task().count());
        if n != rows + 1 || n > MAX_JOINTS {
            return Err(ZeroTorqueError::NotSquare { dof: n, rows });
        }
        let k = failure.joint().get();
        if stop.is_none()
            && chain.joints()[k]
                .spring()
                .is_some_and(|s| s.stiffness > 0.0)
        {
            return Err(ZeroTorqueError::Spring { joint: k + 1 });
        }
        let canonical = chain.canonical();
        let length = chain.length_scale();
        let mut roles = Vec::with_capacity(n);
        let mut next = 0;
        let mut groups = Vec::new();
        let mut circles = Vec::new();
        for (j, kind) in canonical.kinds().iter().enumerate() {
            let role = match (stop, j == k, kind) {
                (Some(v), true, JointKind::Revolute) => Role::HeldRevolute(v.cos(), v.sin()),
                (Some(v), true, JointKind::Prismatic) => Role::HeldPrismatic(v),
                (_, _, JointKind::Revolute) => {
                    groups.push(vec![next, next + 1]);
                    circles.push(groups.len() - 1);
                    next += 2;
                    Role::Revolute(next - 2, groups.len() - 1)
                }
                (_, _, JointKind::Prismatic) => {
                    groups.push(vec![next]);
                    next += 1;
                    Role::Prismatic(next - 1, groups.len() - 1)
                }
            };
            roles.push(role);
        }
        let size = next;
        let circle_rows: Vec<(usize, usize)> = roles
            .iter()
            .filter_map(|r| match *r {
                Role::Revolute(i, g) => Some((i, g)),
                _ => None,
            })
            .collect();
        if size > MAX_VARIABLES {
            return Err(ZeroTorqueError::TooLarge(size));
        }
        // Equations: the circles, then the tip rows, then the torque for a free rest.
        let mut degrees = Vec::with_capacity(size);
        for &g in &circles {
            let mut d = vec![0; groups.len()];
            d[g] = 2;
            degrees.push(d);
        }
        while degrees.len() < size {
            degrees.push(vec![1; groups.len()]);
        }
        let structure = Structure::new(groups, degrees)?;
        let fixed = canonical
            .fixed()
            .iter()
            .map(|f| {
                let m = f.rotation.matrix();
                let t = f.translation.vector;
                FixedPose::new(
                    [
                        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
                    ],
                    [t.x, t.y, t.z],
                    length,
                )
            })
            .collect();
        let g = chain.gravity();
        // The torque's own scale, so that real levels are parameters of size at most one (the
        // generic complex parameters are drawn there): |g| times the lever moment bounds a
        // revolute joint's gravity torque, |g| times the outboard mass a prismatic one's force.
        let own = match canonical.kinds()[k] {
            JointKind::Revolute => g.norm() * chain.lever_moment(failure.joint()),
            JointKind::Prismatic => g.norm() * canonical.composite_masses()[k],
        };
        let torque_scale = if own > 0.0 {
            own
        } else {
            (g.norm() * chain.total_mass() * length).max(f64::MIN_POSITIVE)
        };
        Ok(ZeroTorqueSystem {
            fixed,
            roles,
            coms: canonical.coms().iter().map(|c| [c.x, c.y, c.z]).collect(),
            masses: canonical.masses().to_vec(),
            tip: [canonical.tip().x, canonical.tip().y, canonical.tip().z],
            gravity: [g.x, g.y, g.z],
            rows,
            k,
            free: stop.is_none(),
            length,
            torque_scale,
            size,
            circles: circle_rows,
            structure,
            identity: identity_of(chain.fingerprint().0, k, stop),
        })
    }

    /// The system's parameters for the tip at `point` (task coordinates) and, for a free rest,
    /// the torque `level` (ignored on a stop).
    pub fn parameters(&self, point: &[f64], level: f64) -> Vec<f64> {
        let mut a: Vec<f64> = point.iter().map(|v| v / self.length).collect();
        if self.free {
            a.push(level / self.torque_scale);
        }
        a
    }

    /// The joint values of a real solution `x` (angles by `atan2(s, c)`, in `(-pi, pi]`).
    pub fn configuration(&self, x: &[f64]) -> Vec<f64> {
        self.roles
            .iter()
            .map(|r| match *r {
                Role::Revolute(i, _) => x[i + 1].atan2(x[i]),
                Role::Prismatic(i, _) => x[i] * self.length,
                Role::HeldRevolute(c, s) => s.atan2(c),
                Role::HeldPrismatic(v) => v,
            })
            .collect()
    }

    /// The variables of configuration `q` (the inverse of [`ZeroTorqueSystem::configuration`]).
    pub fn variables(&self, q: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.size];
        for (r, v) in self.roles.iter().zip(q) {
            match *r {
                Role::Revolute(i, _) => {
                    x[i] = v.cos();
                    x[i + 1] = v.sin();
                }
                Role::Prismatic(i, _) => x[i] = v / self.length,
                _ => {}
            }
        }
        x
    }

    /// The torque row's `tau_K` over a box (over its bound, affine), from the memo's chains and
    /// those of its parts that joint `k` and later changed (as [`ZeroTorqueSystem::torque`]
    /// computes it: gravity into the failed joint's frame, the outboard links' first moment
    /// out to it); `None` where the box test leaves the torque to the equations (a stop, a
    /// prismatic failed joint, a system of another size).
    fn box_torque(&self, x: &[Interval], memo: &mut ChainMemo, k: usize) -> Option<Interval> {
        let n = self.roles.len();
        let kf = self.k;
        if !self.free || n != POSITION_JOINTS || !matches!(self.roles[kf], Role::Revolute(..)) {
            return None;
        }
        // G_j for j <= k kept (the joints before j unchanged).
        memo.g_len = memo.g_len.min(k + 1);
        for j in memo.g_len..=kf {
            let before = match j {
                0 => self.gravity.map(Interval::point),
                _ => memo.g[j - 1],
            };
            memo.g[j] = self.gravity_out(j, x, None, &before);
        }
        memo.g_len = memo.g_len.max(kf + 1);
        // Q_j for j >= k kept (the joints after j unchanged).
        if memo.q_from >= n {
            memo.q[n - 1] = self.own_moment(n - 1, None);
            memo.q_from = n - 1;
        }
        let from = memo.q_from.max(k.min(n - 1));
        for j in (kf..from).rev() {
            let (v, u) = self.link(j + 1, x, None, memo.q[j + 1]);
            let (c, m) = self.own_moment(j, None);
            memo.q[j] = ([v[0] + c[0], v[1] + c[1], v[2] + c[2]], u + m);
        }
        memo.q_from = memo.q_from.min(kf);
        let (v, u) = memo.q[kf];
        let mu = self.motion(kf, x, None).apply(&v, u).0;
        let g = memo.g[kf];
        Some((-(mu[0] * g[1] - mu[1] * g[0])).scale(1.0 / self.torque_scale))
    }

    /// Whether any of `vars` is one of joint `j`'s variables.
    fn joint_has(&self, j: usize, vars: &[usize]) -> bool {
        match self.roles[j] {
            Role::Revolute(i, _) => vars.iter().any(|&v| v == i || v == i + 1),
            Role::Prismatic(i, _) => vars.contains(&i),
            _ => false,
        }
    }

    /// Whether the failed joint's torque equation is in (a free rest) or not (held on a stop).
    pub fn is_free(&self) -> bool {
        self.free
    }

    /// Joint `j`'s homogenised motion `Z(q_j)` (its derivatives are applied without being
    /// formed: [`ZeroTorqueSystem::motion_derivative_apply`]).
    fn motion<T: Scalar>(&self, j: usize, x: &[T], h: Option<&[T]>) -> Motion<T> {
        match self.roles[j] {
            Role::Revolute(i, g) => Motion::Revolute {
                c: x[i],
                s: x[i + 1],
                w: h.map(|h| h[g]),
            },
            Role::Prismatic(i, g) => Motion::Prismatic {
                w: h.map(|h| h[g]),
                d: x[i].scale(self.length),
            },
            Role::HeldRevolute(c, s) => Motion::Revolute {
                c: T::real(c),
                s: T::real(s),
                w: None,
            },
            Role::HeldPrismatic(v) => Motion::Prismatic {
                w: None,
                d: T::real(v),
            },
        }
    }

    /// `dZ_j/d var` applied to the homogeneous point `(v, u)`, from the derivative's pattern
    /// (of `Z = [[c, -s, 0], [s, c, 0], [0, 0, h]]` with weight `h`, or `h I` with translation
    /// `(0, 0, L u)`: each derivative is zeros and ones, so no products), kept in its pattern
    /// so that a transform applied to it skips the zeros.
    fn motion_derivative_apply<T: Scalar>(
        &self,
        j: usize,
        var: Var,
        v: &[T; 3],
        u: T,
    ) -> Derivative<T> {
        match (self.roles[j], var) {
            (Role::Revolute(i, _), Var::X(w)) if w == i => Derivative::Planar(v[0], v[1]),
            (Role::Revolute(i, _), Var::X(w)) if w == i + 1 => Derivative::Planar(-v[1], v[0]),
            (Role::Revolute(_, g), Var::H(w)) if w == g => Derivative::Axial(v[2], Some(u)),
            (Role::Prismatic(i, _), Var::X(w)) if w == i => {
                Derivative::Axial(u.scale(self.length), None)
            }
            (Role::Prismatic(_, g), Var::H(w)) if w == g => Derivative::Full(*v, u),
            _ => Derivative::Zero,
        }
    }

    /// The rotation part of `dZ_j/d var`, transposed, applied to `g`.
    fn motion_derivative_rotate_back<T: Scalar>(&self, j: usize, var: Var, g: &[T; 3]) -> [T; 3] {
        let z = T::zero();
        match (self.roles[j], var) {
            (Role::Revolute(i, _), Var::X(w)) if w == i => [g[0], g[1], z],
            (Role::Revolute(i, _), Var::X(w)) if w == i + 1 => [g[1], -g[0], z],
            (Role::Revolute(_, g2), Var::H(w)) if w == g2 => [z, z, g[2]],
            (Role::Prismatic(_, g2), Var::H(w)) if w == g2 => *g,
            _ => [z; 3],
        }
    }

    /// Joint `j`'s homogenising factor `h_g` (1 for a held joint).
    fn weight<T: Scalar>(&self, j: usize, h: &[T]) -> T {
        self.weight_of(j, Some(h)).unwrap_or(T::one())
    }

    /// Joint `j`'s homogenising factor, `None` where it is one (a held joint, or `h = None`:
    /// an affine evaluation).
    fn weight_of<T: Scalar>(&self, j: usize, h: Option<&[T]>) -> Weight<T> {
        match self.roles[j] {
            Role::Revolute(_, g) | Role::Prismatic(_, g) => h.map(|h| h[g]),
            _ => None,
        }
    }

    /// The homogenised tip (over `L`) and torque (over its bound, when free): the values alone,
    /// for an evaluation without derivatives ([`ZeroTorqueSystem::gradients`] gives both); `h`
    /// `None` for an affine one (every weight one).
    fn tip_and_torque<T: Scalar>(&self, x: &[T], h: Option<&[T]>) -> ([T; 3], T) {
        let torque = if self.free {
            self.torque(x, h)
        } else {
            T::zero()
        };
        (self.tip(x, h), torque)
    }

    /// The homogenised tip over `L`: `F_1 Z_1 ... F_n Z_n (tip, 1)`.
    fn tip<T: Scalar>(&self, x: &[T], h: Option<&[T]>) -> [T; 3] {
        let mut chainv: ([T; 3], T) = (self.tip.map(T::real), T::one());
        for j in (0..self.roles.len()).rev() {
            chainv = self.link(j, x, h, chainv);
        }
        let inv_l = 1.0 / self.length;
        chainv.0.map(|v| v.scale(inv_l))
    }

    /// One link toward the base: `F_j Z_j (v, u)` (a step of the tip's chain and of the
    /// outboard moment's).
    #[inline]
    fn link<T: Scalar>(&self, j: usize, x: &[T], h: Option<&[T]>, vu: ([T; 3], T)) -> ([T; 3], T) {
        let (v, u) = self.motion(j, x, h).apply(&vu.0, vu.1);
        self.fixed[j].apply(&v, u)
    }

    /// Gravity one frame outward: `g` in the frame after `F_{j-1}` taken to the frame after
    /// `F_j` (`F_j^T Z_{j-1}^T g`; for `j = 0` gravity in the base frame, `F_0^T g`).
    #[inline]
    fn gravity_out<T: Scalar>(&self, j: usize, x: &[T], h: Option<&[T]>, g: &[T; 3]) -> [T; 3] {
        let g = if j == 0 {
            *g
        } else {
            self.motion(j - 1, x, h).rotate_back(g)
        };
        self.fixed[j].rotate_back(&g)
    }

    /// Link `j`'s first moment and mass `(m_j c_j, m_j)`, times the weight `p` (none: one).
    #[inline]
    fn own_moment<T: Scalar>(&self, j: usize, p: Weight<T>) -> ([T; 3], T) {
        let m = self.masses[j];
        let times = |v: f64| match p {
            Some(p) => p.scale(v),
            None => T::real(v),
        };
        (self.coms[j].map(|c| times(m * c)), times(m))
    }

    /// The homogenised torque `tau_K` over its bound (a free rest's system only).
    fn torque<T: Scalar>(&self, x: &[T], h: Option<&[T]>) -> T {
        let n = self.roles.len();
        let mo = |j: usize| self.motion(j, x, h);
        let wt = |j: usize| self.weight_of(j, h);
        let k = self.k;
        // Gravity in the frame after F_K: R(F_1 Z_1 ... F_K)^T g.
        let mut g: [T; 3] = self.gravity.map(T::real);
        for j in 0..=k {
            g = self.gravity_out(j, x, h, &g);
        }
        let inv_t = 1.0 / self.torque_scale;
        let torque = match self.roles[k] {
            Role::Revolute(..) | Role::HeldRevolute(..) => {
                // First moment of links K..n about joint K's origin, in the frame after F_K:
                // Q_n = (m_n c_n, m_n), Q_j = (m_j c_j, m_j) P_j + F_{j+1} Z_{j+1} Q_{j+1} with
                // P_j = h_{j+1} ... h_n homogenising the constant, then Z_K.
                let mut p: Weight<T> = None;
                let mut q = self.own_moment(n - 1, p);
                for j in (k..n - 1).rev() {
                    let (v, u) = self.link(j + 1, x, h, q);
                    p = match (wt(j + 1), p) {
                        (Some(w), Some(p)) => Some(w * p),
                        (w, None) => w,
                        (None, p) => p,
                    };
                    let (c, m) = self.own_moment(j, p);
                    q = ([v[0] + c[0], v[1] + c[1], v[2] + c[2]], u + m);
                }
                let mu = mo(k).apply(&q.0, q.1).0;
                // tau = -e_z . (mu x g): the torque an actuator supplies against gravity.
                -(mu[0] * g[1] - mu[1] * g[0])
            }
            Role::Prismatic(..) | Role::HeldPrismatic(_) => {
                let m: f64 = self.masses[k..].iter().sum();
                let p = (k..n).fold(T::one(), |p, j| weighted(wt(j), p));
                -(g[2] * p).scale(m)
            }
        };
        torque.scale(inv_t)
    }

    /// The variables of joint `j` with their Jacobian columns: `(column, variable)`, the
    /// homogenising one only when `homogeneous`.
    fn columns(&self, j: usize, homogeneous: bool) -> ([(usize, Var); 3], usize) {
        let n = self.size;
        let none = (0, Var::X(0));
        let h = usize::from(homogeneous);
        match self.roles[j] {
            Role::Revolute(i, g) => (
                [(i, Var::X(i)), (i + 1, Var::X(i + 1)), (n + g, Var::H(g))],
                2 + h,
            ),
            Role::Prismatic(i, g) => ([(i, Var::X(i)), (n + g, Var::H(g)), none], 1 + h),
            _ => ([none; 3], 0),
        }
    }

    /// The homogenised tip and torque (scaled as in [`ZeroTorqueSystem::tip_and_torque`]) and
    /// their derivatives by every variable (and by each `h` when `homogeneous`) into `dtip` and
    /// `dtau` (`n + groups` entries), from prefix and suffix products: each derivative replaces
    /// one factor of a product whose other factors are computed once. Every buffer is on the
    /// stack (at most [`MAX_JOINTS`] joints).
    fn gradients<T: Scalar>(
        &self,
        x: &[T],
        h: &[T],
        homogeneous: bool,
        dtip: &mut [[T; 3]],
        dtau: &mut [T],
    ) -> ([T; 3], T) {
        let nj = self.roles.len();
        let (one, zero) = (T::one(), T::zero());
        let mut z = [Motion::Prismatic { w: None, d: zero }; MAX_JOINTS];
        let mut wt = [one; MAX_JOINTS];
        for j in 0..nj {
            z[j] = self.motion(j, x, homogeneous.then_some(h));
            wt[j] = self.weight(j, h);
        }
        let f = &self.fixed;
        let inv_l = 1.0 / self.length;
        // Tip = A_j Z_j S_j with A_j = F_0 Z_0 ... F_j and S_j = F_{j+1} Z_{j+1} ... (tip, 1).
        let mut suffix = [(self.tip.map(T::real), one); MAX_JOINTS];
        for j in (0..nj.saturating_sub(1)).rev() {
            let (v, u) = z[j + 1].apply(&suffix[j + 1].0, suffix[j + 1].1);
            suffix[j] = f[j + 1].apply(&v, u);
        }
        let mut prefix = Aff::identity().then_fixed(&f[0]);
        let mut tip = [zero; 3];
        for j in 0..nj {
            if j > 0 {
                prefix = prefix.then_motion(&z[j - 1]).then_fixed(&f[j]);
            }
            let (cols, count) = self.columns(j, homogeneous);
            for &(col, var) in &cols[..count] {
                let d = self.motion_derivative_apply(j, var, &suffix[j].0, suffix[j].1);
                dtip[col] = prefix.apply_derivative(d).map(|e| e.scale(inv_l));
            }
            if j + 1 == nj {
                let (v, u) = z[j].apply(&suffix[j].0, suffix[j].1);
                tip = prefix.apply(&v, u).0.map(|e| e.scale(inv_l));
            }
        }
        if !self.free {
            return (tip, zero);
        }
        let k = self.k;
        let inv_t = 1.0 / self.torque_scale;
        // Gravity in the frame after F_j (before Z_j), j = 0..=K.
        let mut u = [[zero; 3]; MAX_JOINTS];
        u[0] = f[0].rotate_back(&self.gravity.map(T::real));
        for j in 1..=k {
            let prev = z[j - 1].rotate_back(&u[j - 1]);
            u[j] = f[j].rotate_back(&prev);
        }
        let g = u[k];
        let revolute = matches!(self.roles[k], Role::Revolute(..) | Role::HeldRevolute(..));
        // tau = omega . g_loc; for the links' terms, tau = gamma . mu.
        let (torque, omega) = if revolute {
            // Q_j = c_j P_j + F_{j+1} Z_{j+1} Q_{j+1}, P_j = w_{j+1} ... w_n.
            let mut q = [([zero; 3], zero); MAX_JOINTS];
            let mut p = [one; MAX_JOINTS];
            for j in (k..nj).rev() {
                let mut acc = ([zero; 3], zero);
                if j + 1 < nj {
                    p[j] = p[j + 1] * wt[j + 1];
                    let (v, w) = z[j + 1].apply(&q[j + 1].0, q[j + 1].1);
                    acc = f[j + 1].apply(&v, w);
                }
                let m = self.masses[j];
                for i in 0..3 {
                    acc.0[i] = acc.0[i] + p[j].scale(m * self.coms[j][i]);
                }
                acc.1 = acc.1 + p[j].scale(m);
                q[j] = acc;
            }
            let mu = z[k].apply(&q[k].0, q[k].1).0;
            let gamma = [-g[1], g[0], zero];
            let tau = mu[1] * g[0] - mu[0] * g[1];
            // D_j c_j with D_j = Z_K F_{K+1} ... F_j Z_j: link j's moment in the frame after
            // F_K, without its homogenising weight.
            let mut moments = [[zero; 3]; MAX_JOINTS];
            if homogeneous {
                let mut dj = Aff::identity();
                for j in k..nj {
                    if j > k {
                        dj = dj.then_fixed(&f[j]);
                    }
                    dj = dj.then_motion(&z[j]);
                    let m = self.masses[j];
                    let cj = self.coms[j].map(|e| T::real(m * e));
                    moments[j - k] = dj.apply(&cj, T::real(m)).0;
                }
            }
            // Joints K.. : C_d = Z_K F_{K+1} ... Z_{d-1} F_d (C_K the identity).
            let mut c = Aff::identity();
            for d in k..nj {
                if d > k {
                    c = c.then_motion(&z[d - 1]).then_fixed(&f[d]);
                }
                let (cols, count) = self.columns(d, homogeneous);
                for &(col, var) in &cols[..count] {
                    let mut dmu =
                        c.apply_derivative(self.motion_derivative_apply(d, var, &q[d].0, q[d].1));
                    if let (Var::H(_), true) = (var, d > k) {
                        // The homogenising weights P_j (j < d) hold h_d once.
                        for j in k..d {
                            let pj = ((j + 1)..nj)
                                .filter(|&i| i != d)
                                .fold(one, |acc, i| acc * wt[i]);
                            for i in 0..3 {
                                dmu[i] = dmu[i] + moments[j - k][i] * pj;
                            }
                        }
                    }
                    dtau[col] = (gamma[0] * dmu[0] + gamma[1] * dmu[1]).scale(inv_t);
                }
            }
            (tau, [mu[1], -mu[0], zero])
        } else {
            let m: f64 = self.masses[k..].iter().sum();
            let wk = (k..nj).fold(one, |acc, i| acc * wt[i]);
            for d in k..nj {
                let (cols, count) = self.columns(d, homogeneous);
                for &(col, var) in &cols[..count] {
                    if let Var::H(_) = var {
                        let others = (k..nj).filter(|&i| i != d).fold(one, |acc, i| acc * wt[i]);
                        dtau[col] = -(g[2] * others).scale(m * inv_t);
                    }
                }
            }
            (-(g[2] * wk).scale(m), [zero, zero, -wk.scale(m)])
        };
        // Joints before K turn gravity: d tau = rho_d . (dZ_d^T u_d), rho_{K-1} = R(F_K) omega,
        // rho_{d-1} = R(F_d) Z_d rho_d.
        if k > 0 {
            let mut rho = f[k].rotate(&omega);
            for d in (0..k).rev() {
                let (cols, count) = self.columns(d, homogeneous);
                for &(col, var) in &cols[..count] {
                    let dg = self.motion_derivative_rotate_back(d, var, &u[d]);
                    dtau[col] = (rho[0] * dg[0] + rho[1] * dg[1] + rho[2] * dg[2]).scale(inv_t);
                }
                if d > 0 {
                    rho = f[d].rotate(&z[d].rotate(&rho));
                }
            }
        }
        (tip, torque.scale(inv_t))
    }

    /// The system at `(x, h)` into `f` and, when given, its Jacobian into `jac`: row-major
    /// `n x (n + groups)` (by the variables, then each `h_g`) when `homogeneous`, else
    /// `n x n` (by the variables alone; `h` is then all ones).
    fn fill<T: Scalar>(
        &self,
        x: &[T],
        h: &[T],
        a: &[T],
        f: &mut [T],
        jac: Option<&mut [T]>,
        homogeneous: bool,
    ) {
        let n = self.size;
        let groups = self.structure.groups().len();
        let w = if homogeneous { n + groups } else { n };
        let circles = &self.circles;
        let nc = circles.len();
        for (e, &(i, g)) in circles.iter().enumerate() {
            f[e] = x[i] * x[i] + x[i + 1] * x[i + 1] - h[g] * h[g];
        }
        let hall = Self::all_weights(h, None);
        let equations = self.rows + usize::from(self.free);
        let (tip, torque) = match jac {
            None => self.tip_and_torque(x, homogeneous.then_some(h)),
            Some(jac) => {
                for v in jac.iter_mut().take(n * w) {
                    *v = T::zero();
                }
                for (e, &(i, g)) in circles.iter().enumerate() {
                    jac[e * w + i] = x[i].scale(2.0);
                    jac[e * w + i + 1] = x[i + 1].scale(2.0);
                    if homogeneous {
                        jac[e * w + n + g] = h[g].scale(-2.0);
                    }
                }
                let mut dtip = [[T::zero(); 3]; 2 * MAX_VARIABLES];
                let mut dtau = [T::zero(); 2 * MAX_VARIABLES];
                let values = self.gradients(x, h, homogeneous, &mut dtip, &mut dtau);
                for col in 0..w {
                    let dh = (col >= n).then(|| Self::all_weights(h, Some(col - n)));
                    for r in 0..equations {
                        let mut v = if r < self.rows {
                            dtip[col][r]
                        } else {
                            dtau[col]
                        };
                        if let Some(dh) = dh {
                            v = v - a[r] * dh;
                        }
                        jac[(nc + r) * w + col] = v;
                    }
                }
                values
            }
        };
        for r in 0..self.rows {
            f[nc + r] = tip[r] - a[r] * hall;
        }
        if self.free {
            f[nc + self.rows] = torque - a[self.rows] * hall;
        }
    }

    /// `h_1 ... h_G`, or its derivative by `h_g`.
    fn all_weights<T: Scalar>(h: &[T], by: Option<usize>) -> T {
        h.iter()
            .enumerate()
            .fold(T::one(), |p, (g, v)| if by == Some(g) { p } else { p * *v })
    }
}

/// A variable of the homogenised system: an original one, or a group's `h`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Var {
    X(usize),
    H(usize),
}

impl PolySystem for ZeroTorqueSystem {
    fn size(&self) -> usize {
        self.size
    }
    fn parameter_count(&self) -> usize {
        self.rows + usize::from(self.free)
    }
    fn structure(&self) -> &Structure {
        &self.structure
    }
    fn identity(&self) -> Option<u64> {
        Some(self.identity)
    }
    fn evaluate<T: Scalar>(&self, x: &[T], h: &[T], a: &[T], f: &mut [T], jac: Option<&mut [T]>) {
        self.fill(x, h, a, f, jac, true);
    }
    fn evaluate_affine<T: Scalar>(&self, x: &[T], a: &[T], f: &mut [T], jac: Option<&mut [T]>) {
        let ones = [T::one(); MAX_VARIABLES];
        self.fill(x, &ones[..self.structure.groups().len()], a, f, jac, false);
    }
    /// The circles and the tip rows come before the torque: the torque's chain (gravity into
    /// the failed joint's frame, the outboard links' moment) is evaluated apart.
    fn leading_rows(&self) -> usize {
        self.circles.len() + self.rows
    }
    fn evaluate_rows_affine<T: Scalar>(
        &self,
        x: &[T],
        a: &[T],
        f: &mut [T],
        rows: std::ops::Range<usize>,
    ) {
        let nc = self.circles.len();
        for (e, &(i, _)) in self.circles.iter().enumerate() {
            if rows.contains(&e) {
                f[e] = x[i] * x[i] + x[i + 1] * x[i + 1] - T::one();
            }
        }
        if rows.start < nc + self.rows && rows.end > nc {
            let tip = self.tip(x, None);
            for r in 0..self.rows {
                f[nc + r] = tip[r] - a[r];
            }
        }
        if self.free && rows.contains(&(nc + self.rows)) {
            f[nc + self.rows] = self.torque(x, None) - a[self.rows];
        }
    }
    type BoxMemo = ChainMemo;
    /// For a position task: the tip rows, and at each revolute joint `j` reached through
    /// revolute joints alone the two conditions its turn cannot change. With `S_j` the tip in
    /// the frame after `Z_j` (from the joints after `j`) and `P_j` the point in the frame
    /// before it (the inverse transforms of the joints before `j` applied to the point), the
    /// tip rows say `Z_j S_j = P_j`; a turn about `z` keeps the height and the distance from
    /// the axis, so `S_j,z = P_j,z` and `S_j,x^2 + S_j,y^2 = P_j,x^2 + P_j,y^2`, in which
    /// joint `j`'s own interval (the widest source of overestimation in a chain) does not
    /// appear. The inverse of `Z_i` is `Z_i^T` for the true cosine and sine the intervals
    /// hold; a fixed transform's inverse is enclosed (its transpose, widened by how far it is
    /// from orthogonal). Then the torque row, for a free rest of a revolute joint. At
    /// `paper-spatial`'s point with no rest the search examines 810 boxes instead of 1,420.
    ///
    /// The memo keeps `S_j`, `P_j` and the torque's two chains: a box's halves differ in one
    /// joint `k`, and share `S_j` for `j >= k` and `P_j` for `j <= k` (likewise the outboard
    /// moment and gravity in the joints' frames).
    fn test_box(
        &self,
        x: &[Interval],
        a: &[Interval],
        memo: &mut ChainMemo,
        changed: Option<&[usize]>,
    ) -> BoxTest {
        let n = self.roles.len();
        let sized = x.len() >= self.size && a.len() >= self.parameter_count();
        if self.rows != 3 || n != POSITION_JOINTS || !sized {
            return BoxTest::Untested;
        }
        // The lowest joint whose variables changed (all of them when nothing was kept).
        let k = match changed {
            Some(vars) => (0..n).find(|&j| self.joint_has(j, vars)).unwrap_or(n),
            None => {
                memo.s_from = n;
                memo.p_len = 0;
                memo.g_len = 0;
                memo.q_from = n;
                0
            }
        };
        let one = Interval::point(1.0);
        // S_j, j = n-1 down to 0 (S_j for j >= k kept), and the tip F_0 Z_0 S_0.
        let s = &mut memo.s;
        if memo.s_from >= n {
            s[n - 1] = self.tip.map(Interval::point);
            memo.s_from = n - 1;
        }
        for j in (1..=memo.s_from.max(k.min(n - 1))).rev() {
            s[j - 1] = self.link(j, x, None, (s[j], one)).0;
        }
        memo.s_from = 0;
        let tip = self.link(0, x, None, (s[0], one)).0;
        let point: [Interval; 3] = [0, 1, 2].map(|i| a[i].scale(self.length));
        if (0..3).any(|i| !(tip[i] - point[i]).contains_zero()) {
            return BoxTest::Excluded;
        }
        // P_j for j <= k kept (as far as they were computed).
        memo.p_len = memo.p_len.min(k + 1);
        for j in 0..n {
            if j >= memo.p_len {
                let p = if j == 0 {
                    point
                } else {
                    // Only a revolute joint's inverse is its transpose.
                    let Role::Revolute(..) = self.roles[j - 1] else {
                        break;
                    };
                    self.motion(j - 1, x, None).rotate_back(&memo.p[j - 1])
                };
                memo.p[j] = self.fixed[j].unapply_enclosed(&p);
                memo.p_len = j + 1;
            }
            if let Role::Revolute(..) = self.roles[j] {
                let (sj, p) = (&memo.s[j], &memo.p[j]);
                let height = sj[2] - p[2];
                let radial = (sj[0].square() + sj[1].square()) - (p[0].square() + p[1].square());
                if !height.contains_zero() || !radial.contains_zero() {
                    return BoxTest::Excluded;
                }
            }
        }
        match self.box_torque(x, memo, k) {
            Some(tau) if !(tau - a[self.rows]).contains_zero() => BoxTest::Excluded,
            Some(_) => BoxTest::AllRowsHold,
            None => BoxTest::LeadingRowsHold,
        }
    }
    fn circles(&self) -> Vec<Circle> {
        self.circles
            .iter()
            .enumerate()
            .map(|(e, &(i, _))| Circle {
                cos: i,
                sin: i + 1,
                equation: e,
            })
            .collect()
    }
    fn real_bound(&self, v: usize) -> Option<f64> {
        self.roles.iter().find_map(|r| match *r {
            Role::Revolute(i, _) if v == i || v == i + 1 => Some(1.0),
            _ => None,
        })
    }
    fn parameter_derivative<T: Scalar>(
        &self,
        _x: &[T],
        h: &[T],
        _a: &[T],
        da: &[T],
        out: &mut [T],
    ) {
        let nc = self.size - self.rows - usize::from(self.free);
        for v in out.iter_mut().take(nc) {
            *v = T::zero();
        }
        let hall = Self::all_weights(h, None);
        for (r, d) in da.iter().enumerate() {
            out[nc + r] = -(*d * hall);
        }
    }
}
