//! The serial chain: validated joints and links, gravity, tip, and the canonical form used by the
//! kinematics.

use crate::error::{Field, ModelError};
use crate::joint::{Joint, JointKind, JointSpec, Limits, LinkInertia};
use crate::spatial::{Pose, Vec3, rotation_z_to};
use crate::{JacobianRows, JointIndex, MAX_JOINTS};
use nalgebra::{Isometry, Matrix3, Unit};

/// Everything needed to build a [`Chain`]; [`Chain::new`] validates it.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainSpec {
    /// A name for messages and output.
    pub name: String,
    /// Joints from the base outwards.
    pub joints: Vec<JointSpec>,
    /// Physical gravitational acceleration in the base frame, pointing down (m/s^2), e.g.
    /// `[0, 0, -9.81]`. The paper's `g` is its negative.
    pub gravity: Vec3,
    /// The tip (tool point) in the last link frame.
    pub tip: Vec3,
}

/// A validated serial chain of revolute and prismatic joints with link masses, springs, limits,
/// gravity and a tip point.
///
/// Internally every joint is brought into a canonical form, "fixed transform, then a rotation
/// about or translation along the local z axis", so that the kinematics needs one composition and
/// one cheap z-motion per joint whatever convention the chain came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    name: String,
    joints: Vec<Joint>,
    gravity: Vec3,
    tip: Vec3,
    canonical: CanonicalForm,
    /// Derived once: the reach bound (`None` with an unlimited prismatic joint).
    reach: Option<f64>,
    /// Derived once (and again when gravity changes): planar or spatial task rows.
    task: JacobianRows,
    /// Derived once: which joints are inert ([`Chain::is_inert`]).
    inert: Vec<bool>,
    /// Derived once: which joints leave the tip in place ([`Chain::keeps_tip`]).
    keeps_tip: Vec<bool>,
    /// Derived once: per joint, the first moments of the masses after it about its axis
    /// ([`Chain::swung_moment`], [`Chain::lever_moment`]).
    moments: Vec<(f64, f64)>,
}

/// The canonical form every chain is brought into, part of the API for layers that evaluate a
/// chain without [`crate::Kinematics`] (the gravity crate's local-frame recursion): motion frame
/// `B_i = B_{i-1} F_i Z(q_i)`, `B_0` the base frame, where `Z(q)` is a rotation about
/// (revolute) or a translation along (prismatic) the local z axis, and `F_i` is
/// [`CanonicalForm::fixed`]. Joint `i`'s axis is the z axis of `B_{i-1} F_i` through its origin.
/// Link data are re-expressed in the motion frames.
#[derive(Clone, Debug, PartialEq)]
pub struct CanonicalForm {
    pub(crate) kinds: Vec<JointKind>,
    pub(crate) fixed: Vec<Pose>,
    /// Transform from motion frame i to link frame i.
    pub(crate) motion_to_link: Vec<Pose>,
    /// Centre of mass of link i in motion frame i.
    pub(crate) com: Vec<Vec3>,
    pub(crate) mass: Vec<f64>,
    /// `M_i = sum_{l >= i} m_l` (eq. 25).
    pub(crate) composite_mass: Vec<f64>,
    /// The tip in the last motion frame.
    pub(crate) tip: Vec3,
}

impl CanonicalForm {
    /// The joint kinds, base first.
    #[inline]
    pub fn kinds(&self) -> &[JointKind] {
        &self.kinds
    }
    /// The fixed transforms `F_i`, base first.
    #[inline]
    pub fn fixed(&self) -> &[Pose] {
        &self.fixed
    }
    /// Link centres of mass in the motion frames `B_i`.
    #[inline]
    pub fn coms(&self) -> &[Vec3] {
        &self.com
    }
    /// Link masses, base first.
    #[inline]
    pub fn masses(&self) -> &[f64] {
        &self.mass
    }
    /// Composite masses `M_i = sum_{l >= i} m_l` of the links outboard of each joint (eq. 25).
    #[inline]
    pub fn composite_masses(&self) -> &[f64] {
        &self.composite_mass
    }
    /// The tip in the last motion frame.
    #[inline]
    pub fn tip(&self) -> &Vec3 {
        &self.tip
    }
}

fn check_vec(field: Field, v: &Vec3) -> Result<(), ModelError> {
    v.iter().try_for_each(|&x| check_scalar(field, x))
}

/// A number of a chain: finite, and at most [`crate::MAX_MAGNITUDE`] in size, so that no sum,
/// product or square of the derived quantities (total mass, reach, torque scale) overflows.
fn check_scalar(field: Field, value: f64) -> Result<(), ModelError> {
    if !value.is_finite() {
        Err(ModelError::NonFinite { field, value })
    } else if value.abs() > crate::MAX_MAGNITUDE {
        Err(ModelError::TooLarge { field, value })
    } else {
        Ok(())
    }
}

fn check_pose(field: Field, p: &Pose) -> Result<(), ModelError> {
    check_vec(field, &p.translation.vector)?;
    p.rotation
        .matrix()
        .iter()
        .try_for_each(|&x| check_scalar(field, x))
}

/// Why an inertia tensor is not a physical one (not symmetric, not positive semi-definite, or its
/// principal moments break the triangle inequality), or `None` when it is.
pub(crate) fn inertia_problem(m: &Matrix3<f64>) -> Option<String> {
    let scale = m.abs().max().max(f64::MIN_POSITIVE);
    if (m - m.transpose()).abs().max() > 1e-9 * scale {
        return Some("the inertia tensor is not symmetric".into());
    }
    let eig = m.symmetric_eigenvalues();
    let min = eig.min();
    if min < -1e-9 * scale {
        return Some(format!(
            "the inertia tensor is not positive semi-definite (smallest eigenvalue {min:e})"
        ));
    }
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    let tol = 1e-9 * scale;
    if a > b + c + tol || b > a + c + tol || c > a + b + tol {
        return Some(format!(
            "the principal moments ({a:e}, {b:e}, {c:e}) break the triangle inequality"
        ));
    }
    None
}

fn check_inertia(joint: JointIndex, m: &Matrix3<f64>) -> Result<(), ModelError> {
    m.iter()
        .try_for_each(|&x| check_scalar(Field::Inertia(joint), x))?;
    match inertia_problem(m) {
        Some(reason) => Err(ModelError::InvalidInertia { joint, reason }),
        None => Ok(()),
    }
}

/// Finite, not too large, lower at most upper.
fn check_limits(j: JointIndex, l: &Limits) -> Result<(), ModelError> {
    check_scalar(Field::Limits(j), l.lower)?;
    check_scalar(Field::Limits(j), l.upper)?;
    if l.lower > l.upper {
        return Err(ModelError::LimitsReversed {
            joint: j,
            lower: l.lower,
            upper: l.upper,
        });
    }
    Ok(())
}

fn validate_joint(j: JointIndex, spec: JointSpec) -> Result<Joint, ModelError> {
    check_pose(Field::Origin(j), &spec.origin)?;
    check_vec(Field::Axis(j), &spec.axis)?;
    check_pose(Field::LinkOffset(j), &spec.link_offset)?;
    check_scalar(Field::Mass(j), spec.link.mass)?;
    check_vec(Field::CentreOfMass(j), &spec.link.com)?;
    if spec.link.mass < 0.0 {
        return Err(ModelError::NegativeMass {
            joint: j,
            mass: spec.link.mass,
        });
    }
    if let Some(inertia) = &spec.link.inertia {
        check_inertia(j, inertia)?;
    }
    let norm = spec.axis.norm();
    if norm <= 1e-12 {
        return Err(ModelError::ZeroAxis { joint: j });
    }
    let axis = Unit::new_unchecked(spec.axis / norm);
    if let Some(s) = &spec.spring {
        check_scalar(Field::Spring(j), s.stiffness)?;
        check_scalar(Field::Spring(j), s.rest)?;
        if s.stiffness < 0.0 {
            return Err(ModelError::NegativeStiffness {
                joint: j,
                stiffness: s.stiffness,
            });
        }
    }
    if let Some(l) = &spec.limits {
        check_limits(j, l)?;
    }
    Ok(Joint {
        name: spec.name,
        kind: spec.kind,
        origin: spec.origin,
        axis,
        link_offset: spec.link_offset,
        link: spec.link,
        spring: spec.spring,
        limits: spec.limits,
    })
}

impl Chain {
    /// Validates `spec` and builds the chain.
    ///
    /// Refused, with the field named: no joints, more than [`MAX_JOINTS`] joints, any non-finite
    /// number, a negative mass, a zero total mass, a zero-length axis, a negative spring stiffness,
    /// a lower limit above the upper one, an inertia tensor that is not symmetric positive
    /// semi-definite with principal moments obeying the triangle inequality.
    pub fn new(spec: ChainSpec) -> Result<Self, ModelError> {
        let ChainSpec {
            name,
            joints,
            gravity,
            tip,
        } = spec;
        if joints.is_empty() {
            return Err(ModelError::NoJoints);
        }
        if joints.len() > MAX_JOINTS {
            return Err(ModelError::TooManyJoints {
                count: joints.len(),
            });
        }
        check_vec(Field::Gravity, &gravity)?;
        check_vec(Field::Tip, &tip)?;
        let joints = joints
            .into_iter()
            .enumerate()
            .map(|(i, s)| validate_joint(JointIndex::new(i), s))
            .collect::<Result<Vec<_>, _>>()?;
        let total: f64 = joints.iter().map(|j| j.link.mass).sum();
        if total <= 0.0 {
            return Err(ModelError::ZeroTotalMass);
        }
        let canonical = CanonicalForm::build(&joints, &tip);
        let mut chain = Self {
            name,
            joints,
            gravity,
            tip,
            canonical,
            reach: None,
            task: JacobianRows::Position,
            inert: Vec::new(),
            keeps_tip: Vec::new(),
            moments: Vec::new(),
        };
        chain.reach = chain.compute_reach();
        chain.task = chain.compute_task();
        (chain.inert, chain.keeps_tip, chain.moments) = chain.compute_inert();
        Ok(chain)
    }

    /// The chain's name.
    #[inline]
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of joints (degrees of freedom).
    #[inline]
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
    /// All joints, base first.
    #[inline]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// One joint.
    #[inline]
    pub fn joint(&self, j: JointIndex) -> Option<&Joint> {
        self.joints.get(j.get())
    }
    /// Indices of all joints, base first.
    #[inline]
    pub fn joint_indices(&self) -> impl DoubleEndedIterator<Item = JointIndex> + ExactSizeIterator {
        JointIndex::all(self.dof())
    }
    /// The joint at `j`, or [`ModelError::JointOutOfRange`] when it is not one of this chain's.
    pub fn check_joint(&self, j: JointIndex) -> Result<JointIndex, ModelError> {
        if j.get() < self.dof() {
            Ok(j)
        } else {
            Err(ModelError::JointOutOfRange {
                number: j.number(),
                dof: self.dof(),
            })
        }
    }
    /// The joint with one-based number `number`, or [`ModelError::JointOutOfRange`].
    pub fn joint_number(&self, number: usize) -> Result<JointIndex, ModelError> {
        JointIndex::from_number(number, self.dof()).ok_or(ModelError::JointOutOfRange {
            number,
            dof: self.dof(),
        })
    }
    /// The chain's [`crate::Fingerprint`]: 64 bits of everything that enters the physics
    /// (joints, links, springs, limits, gravity, tip; not the names), the same on every
    /// platform, so that results computed apart can be checked to be of one arm.
    ///
    /// ```
    /// use freeswing_model::embedded;
    /// let arm = embedded::load("paper-planar")?;
    /// let print = arm.fingerprint();
    /// assert_eq!(print, embedded::load("paper-planar")?.fingerprint());
    /// assert_ne!(print, embedded::load("paper-spatial")?.fingerprint());
    /// assert_eq!(print.to_string().len(), 16); // hex digits
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn fingerprint(&self) -> crate::Fingerprint {
        crate::fingerprint::fingerprint(self)
    }
    /// Physical gravitational acceleration in the base frame (points down).
    #[inline]
    pub fn gravity(&self) -> &Vec3 {
        &self.gravity
    }
    /// The tip point in the last link frame.
    #[inline]
    pub fn tip(&self) -> &Vec3 {
        &self.tip
    }
    /// Sum of all link masses.
    #[inline]
    pub fn total_mass(&self) -> f64 {
        self.canonical.composite_mass[0]
    }
    /// The same chain under another gravity vector (it must be finite, and so must the torque
    /// scale it gives).
    pub fn with_gravity(mut self, gravity: Vec3) -> Result<Self, ModelError> {
        check_vec(Field::Gravity, &gravity)?;
        self.gravity = gravity;
        self.task = self.compute_task();
        Ok(self)
    }

    /// The same chain with joint `j`'s limits replaced (`None` removes them); checked as
    /// [`Chain::new`] checks limits.
    pub fn with_limits(
        mut self,
        j: JointIndex,
        limits: Option<Limits>,
    ) -> Result<Self, ModelError> {
        let j = self.check_joint(j)?;
        if let Some(l) = &limits {
            check_limits(j, l)?;
        }
        self.joints[j.get()].limits = limits;
        self.reach = self.compute_reach();
        self.task = self.compute_task();
        Ok(self)
    }

    /// Whether `q` is a configuration of this chain with every joint value within its joint's
    /// limits (bounds included, to within [`crate::LIMIT_SLACK`]; a revolute angle when some
    /// `q + 2 pi n` is, [`Limits::representative`]; joints without limits always are). `false`
    /// for a `q` of another length or with a value that is not finite.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.dof()
            && self.joints.iter().zip(q).all(|(j, v)| {
                v.is_finite()
                    && j.limits
                        .is_none_or(|l| l.representative(*v, j.is_periodic(), false).is_some())
            })
    }

    /// The Euclidean distance between two configurations in joint space, periodic joints
    /// ([`Joint::is_periodic`]) compared modulo 2 pi; infinite when either is not a configuration
    /// of this chain (another length).
    pub fn configuration_distance(&self, a: &[f64], b: &[f64]) -> f64 {
        if a.len() != self.dof() || b.len() != self.dof() {
            return f64::INFINITY;
        }
        a.iter()
            .zip(b)
            .zip(&self.joints)
            .map(|((x, y), j)| {
                let d = if j.is_periodic() {
                    crate::wrap_angle(x - y)
                } else {
                    x - y
                };
                d * d
            })
            .sum::<f64>()
            .sqrt()
    }

    /// Whether [`Chain::configuration_distance`] between `a` and `b` is below `radius`, summing
    /// only until it is not (the tracer asks this of every point of every traced curve).
    pub fn within_distance(&self, a: &[f64], b: &[f64], radius: f64) -> bool {
        if a.len() != self.dof() || b.len() != self.dof() {
            return false;
        }
        let limit = radius * radius;
        let mut sum = 0.0;
        for ((x, y), j) in a.iter().zip(b).zip(&self.joints) {
            let mut d = x - y;
            if j.is_periodic() && d.abs() > std::f64::consts::PI {
                d = crate::wrap_angle(d);
            }
            sum += d * d;
            if sum >= limit {
                return false;
            }
        }
        sum < limit
    }

    /// Whether two configurations of this chain agree joint by joint to within `tol` (periodic
    /// joints modulo 2 pi); `false` when either has another length.
    pub fn same_configuration(&self, a: &[f64], b: &[f64], tol: f64) -> bool {
        if a.len() != self.dof() || b.len() != self.dof() {
            return false;
        }
        a.iter().zip(b).zip(&self.joints).all(|((x, y), j)| {
            let d = if j.is_periodic() {
                crate::wrap_angle(x - y)
            } else {
                x - y
            };
            d.abs() < tol
        })
    }

    /// `q` with the values of periodic joints wrapped to `[-pi, pi)` (docs/conventions.md's reporting
    /// convention); other values unchanged. Refused: a `q` of the wrong length or not finite.
    pub fn wrap_configuration(&self, q: &[f64]) -> Result<Vec<f64>, ModelError> {
        self.check_configuration(q)?;
        Ok(q.iter()
            .zip(&self.joints)
            .map(|(v, j)| {
                if j.is_periodic() {
                    crate::wrap_angle(*v)
                } else {
                    *v
                }
            })
            .collect())
    }

    /// An upper bound on the distance from the base origin to the tip over all configurations:
    /// the sum of the fixed distances between consecutive joint origins and from the last joint
    /// to the tip, plus the largest travel of each prismatic joint. `None` when a prismatic joint
    /// has no limits. For planar revolute chains without limits (the paper's arms) the bound is
    /// reached with the arm stretched out.
    #[inline]
    pub fn reach(&self) -> Option<f64> {
        self.reach
    }

    /// [`Chain::reach`], or 1 m when the chain has no bound (an unlimited prismatic joint) or a
    /// zero one: the length that makes tolerances relative.
    #[inline]
    pub fn length_scale(&self) -> f64 {
        self.reach.filter(|r| *r > 0.0).unwrap_or(1.0)
    }

    fn compute_reach(&self) -> Option<f64> {
        let c = &self.canonical;
        let mut sum: f64 = c.fixed.iter().map(|f| f.translation.vector.norm()).sum();
        sum += c.tip.norm();
        for j in &self.joints {
            if j.kind == JointKind::Prismatic {
                let l = j.limits?;
                sum += l.lower.abs().max(l.upper.abs());
            }
        }
        Some(sum)
    }

    /// Whether the chain is a planar arm in the base x-y plane (docs/conventions.md): every revolute axis
    /// along +-z, every prismatic axis in the plane, every joint origin, centre of mass and the tip
    /// in `z = 0`, and gravity in the plane (tolerance `1e-12` relative to the reach). Checked at
    /// the zero configuration, which suffices: rotations about z and translations in the plane
    /// keep all of these in the plane.
    #[inline]
    pub fn is_planar(&self) -> bool {
        self.task == JacobianRows::PlanarXY
    }

    fn compute_planar(&self) -> bool {
        let k = crate::Kinematics::new(self);
        let len = self.reach().unwrap_or(1.0).max(1e-300);
        let tol = 1e-12;
        let axes_ok = k
            .axes()
            .iter()
            .zip(self.joints())
            .all(|(w, j)| match j.kind {
                JointKind::Revolute => w.x.abs() <= tol && w.y.abs() <= tol,
                JointKind::Prismatic => w.z.abs() <= tol,
            });
        let in_plane = |v: &Vec3| v.z.abs() <= tol * len;
        axes_ok
            && k.joint_origins().iter().all(in_plane)
            && k.coms().iter().all(in_plane)
            && in_plane(k.tip())
            && self.gravity.z.abs() <= tol * self.gravity.norm()
    }

    /// The task-space rows of this chain's Jacobian: the base x-y plane for planar arms, the tip
    /// position otherwise.
    #[inline]
    pub fn task_rows(&self) -> JacobianRows {
        self.task
    }

    /// Whether joint `j` is inert: a revolute joint whose motion moves neither the tip nor any
    /// massive link after it (the tip and every such centre of mass on its axis, as with the
    /// last joint of a UR arm whose tool frame lies on the flange axis). Its value changes
    /// nothing a failure analysis sees: no torque, no tip position; it is a free parameter of
    /// every solution. Out-of-range indices are not inert.
    #[inline]
    pub fn is_inert(&self, j: JointIndex) -> bool {
        self.inert.get(j.get()).copied().unwrap_or(false)
    }

    /// Whether joint `j`'s motion leaves the tip where it is: a revolute joint with the tip on
    /// its axis at every configuration (the masses after it may still move). Every inert joint
    /// keeps the tip. Out-of-range indices do not.
    #[inline]
    pub fn keeps_tip(&self, j: JointIndex) -> bool {
        self.keeps_tip.get(j.get()).copied().unwrap_or(false)
    }

    /// The net first moment (kg m) of the masses after joint `j` off its axis: the length of
    /// `sum m_i (c_i - its projection on the axis)`, the largest at three configurations. Joint
    /// `j`'s own motion turns this vector about the axis, so it changes any gravity torque of a
    /// joint before it by at most `2 |g|` times this. Zero for an inert joint (and for prismatic
    /// joints and out-of-range indices, which turn nothing).
    #[inline]
    pub fn swung_moment(&self, j: JointIndex) -> f64 {
        self.moments.get(j.get()).map_or(0.0, |m| m.0)
    }

    /// The sum over the masses after joint `j` of `m_i` times their distance from its axis (kg
    /// m), the largest at three configurations: `|g|` times this bounds the gravity torque on the
    /// joint, its scale.
    #[inline]
    pub fn lever_moment(&self, j: JointIndex) -> f64 {
        self.moments.get(j.get()).map_or(0.0, |m| m.1)
    }

    /// The inert joints ([`Chain::is_inert`]), base first.
    pub fn inert_joints(&self) -> Vec<JointIndex> {
        self.joint_indices().filter(|&j| self.is_inert(j)).collect()
    }

    /// Inertness at three configurations (zero and two fixed irregular ones), tolerance `1e-12`
    /// relative to the length scale: whether a point lies on an axis can depend on the joints
    /// after it, so one configuration is not enough; three irregular ones leave no room for a
    /// coincidence short of a structural property.
    #[allow(clippy::type_complexity)]
    fn compute_inert(&self) -> (Vec<bool>, Vec<bool>, Vec<(f64, f64)>) {
        let n = self.dof();
        let tol = 1e-12 * self.length_scale();
        let mut k = crate::Kinematics::new(self);
        let mut inert = vec![true; n];
        let mut keeps_tip = vec![true; n];
        let mut moments = vec![(0.0f64, 0.0f64); n];
        for pass in 0..3 {
            if pass > 0 {
                let q: Vec<f64> = (0..n)
                    .map(|i| (0.7 + 1.3 * i as f64 * pass as f64).sin() * 2.0)
                    .collect();
                if k.update(&q).is_err() {
                    return (vec![false; n], vec![false; n], vec![(0.0, 0.0); n]);
                }
            }
            for j in 0..n {
                if self.joints[j].kind != JointKind::Revolute {
                    inert[j] = false;
                    keeps_tip[j] = false;
                    continue;
                }
                let (axis, origin) = (k.axes()[j], k.joint_origins()[j]);
                // Each mass after the joint: its offset across the axis, which decides both
                // whether the joint moves it and the moments it swings.
                let (mut net, mut lever, mut moved_mass) = (Vec3::zeros(), 0.0, false);
                for i in j..n {
                    let m = self.joints[i].link.mass;
                    let across = axis.cross(&(k.coms()[i] - origin));
                    net += across * m;
                    lever += m * across.norm();
                    moved_mass |= m > 0.0 && across.norm() > tol;
                }
                moments[j].0 = moments[j].0.max(net.norm());
                moments[j].1 = moments[j].1.max(lever);
                if axis.cross(&(k.tip() - origin)).norm() > tol {
                    keeps_tip[j] = false;
                    inert[j] = false;
                }
                if moved_mass {
                    inert[j] = false;
                }
            }
        }
        for j in 0..n {
            if inert[j] {
                moments[j].0 = 0.0;
            }
        }
        (inert, keeps_tip, moments)
    }

    fn compute_task(&self) -> JacobianRows {
        if self.compute_planar() {
            JacobianRows::PlanarXY
        } else {
            JacobianRows::Position
        }
    }

    /// Checks a configuration: the right length and every value finite.
    #[inline]
    pub fn check_configuration(&self, q: &[f64]) -> Result<(), ModelError> {
        if q.len() != self.dof() {
            return Err(ModelError::JointCount {
                expected: self.dof(),
                got: q.len(),
            });
        }
        match q
            .iter()
            .position(|x| !x.is_finite() || x.abs() > crate::MAX_MAGNITUDE)
        {
            Some(i) => Err(ModelError::NonFiniteJointValue {
                joint: JointIndex::new(i),
                value: q[i],
            }),
            None => Ok(()),
        }
    }

    /// The canonical form (see [`CanonicalForm`]).
    #[inline]
    pub fn canonical(&self) -> &CanonicalForm {
        &self.canonical
    }
}

impl CanonicalForm {
    fn build(joints: &[Joint], tip: &Vec3) -> Self {
        let n = joints.len();
        let mut fixed = Vec::with_capacity(n);
        let mut motion_to_link = Vec::with_capacity(n);
        let mut com = Vec::with_capacity(n);
        // Transform from the previous motion frame to the previous link frame.
        let mut prev_to_link = Pose::identity();
        for j in joints {
            let q = rotation_z_to(&j.axis);
            let q_pose: Pose = Isometry::from_parts(nalgebra::Translation3::identity(), q);
            fixed.push(prev_to_link * j.origin * q_pose);
            let m2l = q_pose.inverse() * j.link_offset;
            com.push((m2l * nalgebra::Point3::from(j.link.com)).coords);
            motion_to_link.push(m2l);
            prev_to_link = m2l;
        }
        let tip = (prev_to_link * nalgebra::Point3::from(*tip)).coords;
        let mass: Vec<f64> = joints.iter().map(|j| j.link.mass).collect();
        let mut composite_mass = vec![0.0; n];
        let mut acc = 0.0;
        for i in (0..n).rev() {
            acc += mass[i];
            composite_mass[i] = acc; // eq. 25
        }
        CanonicalForm {
            kinds: joints.iter().map(|j| j.kind).collect(),
            fixed,
            motion_to_link,
            com,
            mass,
            composite_mass,
            tip,
        }
    }
}

impl LinkInertia {
    /// Whether the link has no mass.
    #[inline]
    pub fn is_massless(&self) -> bool {
        self.mass == 0.0
    }
}
