//! From the checked outline and urdf-rs's values to a serial chain: topology checks, the tip,
//! fixed joints merged, branches lumped rigidly at their joint values.

use super::error::{UrdfError, UrdfProblem, UrdfWarning, name_list};
use super::prepass::{Outline, UrdfJointType};
use super::{UrdfArm, UrdfOptions};
use crate::MAX_JOINTS;
use crate::chain::{Chain, ChainSpec, inertia_problem};
use crate::joint::{JointKind, JointSpec, Limits, LinkInertia};
use crate::spatial::{Pose, Vec3, from_xyz_rpy, translation};
use nalgebra::{Matrix3, Point3, Rotation3, Translation3, Unit};
use std::collections::{HashMap, VecDeque};

fn v3(v: &urdf_rs::Vec3) -> Vec3 {
    Vec3::new(v.0[0], v.0[1], v.0[2])
}

fn pose(p: &urdf_rs::Pose) -> Pose {
    from_xyz_rpy(v3(&p.xyz), v3(&p.rpy))
}

/// Topology: unique names, existing links, one parent per link, one root, no cycle. Returns the
/// root link's index and, per link, the index of the joint whose child it is.
/// The tree of a URDF model: its root link, the joint above each link, and the joints below each
/// link (all found in one pass over the joints).
struct Topology {
    root: usize,
    parent_joint: Vec<Option<usize>>,
    child_joints: Vec<Vec<usize>>,
}

fn topology(origin: &str, o: &Outline) -> Result<Topology, UrdfError> {
    if o.links.is_empty() {
        return Err(UrdfError::new(origin, UrdfProblem::NoLinks));
    }
    let mut by_name = HashMap::new();
    for (i, l) in o.links.iter().enumerate() {
        if by_name.insert(l.name.as_str(), i).is_some() {
            return Err(UrdfError::at(
                origin,
                Some(l.pos),
                UrdfProblem::DuplicateName {
                    what: "link",
                    name: l.name.clone(),
                },
            ));
        }
    }
    let mut joint_names = HashMap::new();
    for j in &o.joints {
        if joint_names.insert(j.name.as_str(), ()).is_some() {
            return Err(UrdfError::at(
                origin,
                Some(j.pos),
                UrdfProblem::DuplicateName {
                    what: "joint",
                    name: j.name.clone(),
                },
            ));
        }
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; o.links.len()];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); o.links.len()];
    for (ji, j) in o.joints.iter().enumerate() {
        for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !by_name.contains_key(link.as_str()) {
                return Err(UrdfError::at(
                    origin,
                    Some(j.pos),
                    UrdfProblem::MissingLink {
                        joint: j.name.clone(),
                        role,
                        link: link.clone(),
                    },
                ));
            }
        }
        let c = by_name[j.child.as_str()];
        if let Some(first) = parent_joint[c] {
            return Err(UrdfError::at(
                origin,
                Some(j.pos),
                UrdfProblem::TwoParents {
                    link: j.child.clone(),
                    first: o.joints[first].name.clone(),
                    second: j.name.clone(),
                },
            ));
        }
        parent_joint[c] = Some(ji);
        child_joints[by_name[j.parent.as_str()]].push(ji);
    }
    let roots: Vec<usize> = (0..o.links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    let list = |ids: &[usize]| {
        name_list(
            &ids.iter()
                .map(|&i| o.links[i].name.clone())
                .collect::<Vec<_>>(),
        )
    };
    // Each link has at most one parent, so a component without a root is a cycle.
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            let all: Vec<usize> = (0..o.links.len()).collect();
            return Err(UrdfError::new(origin, UrdfProblem::Cycle(list(&all))));
        }
        many => {
            return Err(UrdfError::new(
                origin,
                UrdfProblem::SeveralRoots(many.len(), list(many)),
            ));
        }
    };
    let mut seen = vec![false; o.links.len()];
    seen[root] = true;
    let mut queue = VecDeque::from([root]);
    while let Some(l) = queue.pop_front() {
        for &ji in &child_joints[l] {
            let c = by_name[o.joints[ji].child.as_str()];
            if !seen[c] {
                seen[c] = true;
                queue.push_back(c);
            }
        }
    }
    let unreached: Vec<usize> = (0..o.links.len()).filter(|&i| !seen[i]).collect();
    if !unreached.is_empty() {
        return Err(UrdfError::new(origin, UrdfProblem::Cycle(list(&unreached))));
    }
    Ok(Topology {
        root,
        parent_joint,
        child_joints,
    })
}

/// Accumulates link masses of one rigid body in the body's frame.
#[derive(Default)]
struct Lump {
    mass: f64,
    moment: Vec3,
    /// (mass, centre of mass, rotated inertia) of each part, for the parallel-axis sum.
    parts: Vec<(f64, Vec3, Matrix3<f64>)>,
    any: bool,
}

impl Lump {
    fn add(&mut self, mass: f64, com: Vec3, inertia: Matrix3<f64>) {
        self.mass += mass;
        self.moment += com * mass;
        self.parts.push((mass, com, inertia));
        self.any = true;
    }

    fn finish(&self) -> (LinkInertia, Option<String>) {
        let com = if self.mass > 0.0 {
            self.moment / self.mass
        } else {
            Vec3::zeros()
        };
        let mut inertia = Matrix3::zeros();
        for (m, c, i) in &self.parts {
            let d = c - com;
            inertia += i + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * *m;
        }
        let problem = if self.any {
            inertia_problem(&inertia)
        } else {
            None
        };
        let inertia = (self.any && problem.is_none()).then_some(inertia);
        (
            LinkInertia {
                mass: self.mass,
                com,
                inertia,
            },
            problem,
        )
    }
}

fn motion(kind: UrdfJointType, axis: &Unit<Vec3>, q: f64) -> Pose {
    match kind {
        UrdfJointType::Revolute | UrdfJointType::Continuous => Pose::from_parts(
            Translation3::identity(),
            Rotation3::from_axis_angle(axis, q),
        ),
        UrdfJointType::Prismatic => translation(axis.into_inner() * q),
        _ => Pose::identity(),
    }
}

fn unit_axis(j: &urdf_rs::Joint) -> Unit<Vec3> {
    let a = v3(&j.axis.xyz);
    Unit::try_new(a, 1e-12).unwrap_or(Vec3::x_axis())
}

pub(crate) fn build(
    origin: &str,
    outline: &Outline,
    robot: &urdf_rs::Robot,
    opts: &UrdfOptions,
) -> Result<UrdfArm, UrdfError> {
    let Topology {
        root,
        parent_joint,
        child_joints,
    } = topology(origin, outline)?;
    let link_index: HashMap<&str, usize> = outline
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let mut warnings = Vec::new();

    // The tip: given, or the single leaf.
    let has_child: Vec<bool> = child_joints.iter().map(|c| !c.is_empty()).collect();
    let tip = match &opts.tip {
        Some(t) => *link_index.get(t.as_str()).ok_or_else(|| {
            UrdfError::new(
                origin,
                UrdfProblem::TipNotFound {
                    tip: t.clone(),
                    links: outline.links.iter().map(|l| l.name.clone()).collect(),
                },
            )
        })?,
        None => {
            let leaves: Vec<usize> = (0..outline.links.len())
                .filter(|&i| !has_child[i])
                .collect();
            match leaves.as_slice() {
                [l] => *l,
                many => {
                    return Err(UrdfError::new(
                        origin,
                        UrdfProblem::SeveralLeaves {
                            leaves: many
                                .iter()
                                .map(|&i| outline.links[i].name.clone())
                                .collect(),
                        },
                    ));
                }
            }
        }
    };

    // The path of joints from the root to the tip.
    let mut path = Vec::new();
    let mut at = tip;
    let mut movable = 0;
    while let Some(j) = parent_joint[at] {
        path.push(j);
        if outline.joints[j].kind.is_movable_1dof() {
            movable += 1;
            if movable > MAX_JOINTS {
                return Err(UrdfError::new(
                    origin,
                    UrdfProblem::TooManyJoints {
                        tip: outline.links[tip].name.clone(),
                    },
                ));
            }
        }
        at = link_index[outline.joints[j].parent.as_str()];
    }
    path.reverse();
    let mut on_path = vec![false; outline.joints.len()];
    for &j in &path {
        on_path[j] = true;
    }
    for &j in &path {
        let info = &outline.joints[j];
        let what = match info.kind {
            UrdfJointType::Floating => Some("a floating joint"),
            UrdfJointType::Planar => Some("a planar joint"),
            UrdfJointType::Spherical => Some("a spherical joint"),
            _ if info.mimic.is_some() && info.kind.is_movable_1dof() => Some("a mimic joint"),
            _ => None,
        };
        if let Some(what) = what {
            return Err(UrdfError::at(
                origin,
                Some(info.pos),
                UrdfProblem::UnsupportedOnChain {
                    joint: info.name.clone(),
                    what: what.into(),
                },
            ));
        }
    }
    let chain_joints: Vec<usize> = path
        .iter()
        .copied()
        .filter(|&j| outline.joints[j].kind.is_movable_1dof())
        .collect();
    if chain_joints.is_empty() {
        return Err(UrdfError::new(
            origin,
            UrdfProblem::NoMovableJoint {
                root: outline.links[root].name.clone(),
                tip: outline.links[tip].name.clone(),
            },
        ));
    }

    // urdf-rs's joints and links by name (the pre-pass guarantees they match the outline).
    let rjoint: HashMap<&str, &urdf_rs::Joint> =
        robot.joints.iter().map(|j| (j.name.as_str(), j)).collect();
    let rlink: HashMap<&str, &urdf_rs::Link> =
        robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
    let joint_of = |i: usize| -> Result<&urdf_rs::Joint, UrdfError> {
        rjoint
            .get(outline.joints[i].name.as_str())
            .copied()
            .ok_or_else(|| {
                UrdfError::new(
                    origin,
                    UrdfProblem::Parser(format!("joint `{}` is missing", outline.joints[i].name)),
                )
            })
    };

    // Branch joint values: given, mimicked, or 0; clamped into limits.
    let name_to_joint: HashMap<&str, usize> = outline
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    let mut given: HashMap<&str, f64> = HashMap::new();
    for (name, value) in &opts.branch_q {
        let Some(&ji) = name_to_joint.get(name.as_str()) else {
            return Err(UrdfError::new(
                origin,
                UrdfProblem::UnknownBranchJoint(name.clone()),
            ));
        };
        let info = &outline.joints[ji];
        if on_path[ji] || !info.kind.is_movable_1dof() {
            return Err(UrdfError::new(
                origin,
                UrdfProblem::NotABranchJoint {
                    joint: name.clone(),
                    why: if on_path[ji] {
                        "on the analysed chain"
                    } else {
                        "not a revolute, continuous or prismatic joint"
                    },
                },
            ));
        }
        if !value.is_finite() {
            return Err(UrdfError::new(
                origin,
                UrdfProblem::NonFiniteBranchValue {
                    joint: name.clone(),
                    value: *value,
                },
            ));
        }
        given.insert(name.as_str(), *value);
    }
    // A mimic joint off the chain whose master is on it would move its links with the master:
    // the rigid-link model cannot say that, so it is refused unless the caller accepts it frozen
    // (or gives its value).
    if !opts.freeze_mimic {
        for (ji, info) in outline.joints.iter().enumerate() {
            let Some(m) = &info.mimic else { continue };
            let master_on_chain = name_to_joint
                .get(m.joint.as_str())
                .is_some_and(|&mj| on_path[mj]);
            if !on_path[ji] && master_on_chain && !given.contains_key(info.name.as_str()) {
                return Err(UrdfError::new(
                    origin,
                    UrdfProblem::MimicOfChainJoint {
                        joint: info.name.clone(),
                        master: m.joint.clone(),
                        line: info.pos.0,
                    },
                ));
            }
        }
    }
    let mut branch_values = Vec::new();
    let mut branch_value = |ji: usize, warnings: &mut Vec<UrdfWarning>| -> f64 {
        let info = &outline.joints[ji];
        let mut v = match (given.get(info.name.as_str()), &info.mimic) {
            (Some(v), _) => *v,
            (None, Some(m)) => {
                let master = given.get(m.joint.as_str()).copied().unwrap_or(0.0);
                if name_to_joint
                    .get(m.joint.as_str())
                    .is_some_and(|&mj| on_path[mj])
                {
                    warnings.push(UrdfWarning::MimicOfChainJoint {
                        joint: info.name.clone(),
                        master: m.joint.clone(),
                    });
                }
                m.multiplier * master + m.offset
            }
            (None, None) => 0.0,
        };
        if let (Some((lo, hi)), false) = (info.limits, info.kind == UrdfJointType::Continuous) {
            let c = v.clamp(lo, hi);
            if c != v {
                warnings.push(UrdfWarning::BranchValueClamped {
                    joint: info.name.clone(),
                    value: v,
                    limits: (lo, hi),
                    clamped: c,
                });
                v = c;
            }
        }
        branch_values.push((info.name.clone(), v));
        v
    };

    let mut chain_index: Vec<Option<usize>> = vec![None; outline.joints.len()];
    for (b, &ji) in chain_joints.iter().enumerate() {
        chain_index[ji] = Some(b);
    }
    // Walk the tree from the root: each link gets a body (0 = base, b = child of chain joint b)
    // and its pose in that body's frame.
    let n = chain_joints.len();
    let mut body_of = vec![0usize; outline.links.len()];
    let mut pose_in_body = vec![Pose::identity(); outline.links.len()];
    let mut joint_origin_in_body = vec![Pose::identity(); n];
    let mut queue = VecDeque::from([root]);
    while let Some(l) = queue.pop_front() {
        for &ji in &child_joints[l] {
            let info = &outline.joints[ji];
            let c = link_index[info.child.as_str()];
            let rj = joint_of(ji)?;
            let to_joint = pose_in_body[l] * pose(&rj.origin);
            if let Some(b) = chain_index[ji] {
                joint_origin_in_body[b] = to_joint;
                body_of[c] = b + 1;
                pose_in_body[c] = Pose::identity();
            } else {
                let q = if on_path[ji] || !info.kind.is_movable_1dof() {
                    if !on_path[ji] && !matches!(info.kind, UrdfJointType::Fixed) {
                        warnings.push(UrdfWarning::BranchAtZeroPose {
                            joint: info.name.clone(),
                            kind: format!("{:?}", info.kind).to_lowercase(),
                        });
                    }
                    0.0
                } else {
                    branch_value(ji, &mut warnings)
                };
                body_of[c] = body_of[l];
                pose_in_body[c] = to_joint * motion(info.kind, &unit_axis(rj), q);
            }
            queue.push_back(c);
        }
    }

    // Lump masses per body.
    let mut lumps: Vec<Lump> = (0..=n).map(|_| Lump::default()).collect();
    for (li, info) in outline.links.iter().enumerate() {
        if !info.has_inertial {
            warnings.push(UrdfWarning::NoInertial {
                link: info.name.clone(),
            });
            continue;
        }
        let Some(rl) = rlink.get(info.name.as_str()) else {
            continue;
        };
        let inertial = &rl.inertial;
        let frame = pose_in_body[li] * pose(&inertial.origin);
        let i = &inertial.inertia;
        let local = Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        );
        if let Some(p) = inertia_problem(&local) {
            warnings.push(UrdfWarning::UnphysicalInertia {
                link: info.name.clone(),
                reason: p,
            });
        }
        let r = frame.rotation.matrix();
        let com = (frame * Point3::origin()).coords;
        lumps[body_of[li]].add(inertial.mass.value, com, r * local * r.transpose());
    }

    let mut joints = Vec::with_capacity(n);
    let mut names = Vec::with_capacity(n);
    for (b, &ji) in chain_joints.iter().enumerate() {
        let info = &outline.joints[ji];
        let rj = joint_of(ji)?;
        let (link, problem) = lumps[b + 1].finish();
        if let Some(p) = problem {
            warnings.push(UrdfWarning::LumpedInertiaDropped {
                joint: info.name.clone(),
                reason: p,
            });
        }
        let limits = match (info.kind, info.limits) {
            (UrdfJointType::Continuous, _) => None,
            (_, Some((lower, upper))) => Some(Limits { lower, upper }),
            (_, None) => {
                warnings.push(UrdfWarning::NoLimit {
                    joint: info.name.clone(),
                });
                None
            }
        };
        joints.push(JointSpec {
            name: Some(info.name.clone()),
            kind: if info.kind == UrdfJointType::Prismatic {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            },
            origin: joint_origin_in_body[b],
            axis: v3(&rj.axis.xyz),
            link_offset: Pose::identity(),
            link,
            spring: None,
            limits,
        });
        names.push(info.name.clone());
    }
    let tip_point = pose_in_body[tip].translation.vector;
    let gravity = opts.gravity.unwrap_or(Vec3::new(0.0, 0.0, -9.81));
    let name = if robot.name.is_empty() {
        "urdf".to_string()
    } else {
        robot.name.clone()
    };
    let chain = Chain::new(ChainSpec {
        name,
        joints,
        gravity,
        tip: tip_point,
    })
    .map_err(|e| {
        let context = e
            .field()
            .and_then(|f| f.joint())
            .and_then(|j| names.get(j.get()))
            .map(|n| format!("URDF joint `{n}`: "))
            .unwrap_or_default();
        UrdfError::new(origin, UrdfProblem::Chain { context, error: e })
    })?;
    Ok(UrdfArm {
        chain,
        origin: origin.into(),
        joint_names: names,
        root_link: outline.links[root].name.clone(),
        tip_link: outline.links[tip].name.clone(),
        branch_values,
        warnings,
    })
}
