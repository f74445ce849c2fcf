//! An arm's description as a dict with the keys of `freeswing info --json` (docs/json.md).

use freeswing::{LoadedArm, Vec3};
use pyo3::prelude::*;

fn arr3(v: &Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

#[derive(IntoPyObject)]
pub(crate) struct DhOut {
    a: f64,
    alpha: f64,
    d: f64,
    theta: f64,
}

#[derive(IntoPyObject)]
pub(crate) struct OriginOut {
    xyz: [f64; 3],
    rpy: [f64; 3],
}

#[derive(IntoPyObject)]
pub(crate) struct SpringOut {
    stiffness: f64,
    rest: f64,
}

#[derive(IntoPyObject)]
pub(crate) struct JointOut {
    number: usize,
    name: Option<String>,
    kind: &'static str,
    dh: Option<DhOut>,
    origin: OriginOut,
    axis: [f64; 3],
    mass: f64,
    com: [f64; 3],
    spring: Option<SpringOut>,
    limits: Option<[f64; 2]>,
}

#[derive(IntoPyObject)]
pub(crate) struct InfoOut {
    name: String,
    origin: String,
    format: &'static str,
    convention: Option<&'static str>,
    root_link: Option<String>,
    tip_link: Option<String>,
    branch_values: Vec<(String, f64)>,
    dof: usize,
    gravity: [f64; 3],
    tip: [f64; 3],
    total_mass: f64,
    reach: Option<f64>,
    joints: Vec<JointOut>,
    warnings: Vec<String>,
}

impl InfoOut {
    pub(crate) fn of(file: &LoadedArm) -> InfoOut {
        let chain = &file.chain;
        let joints = chain
            .joint_indices()
            .zip(chain.joints())
            .map(|(j, joint)| {
                let (r, p, y) = joint.origin().rotation.euler_angles();
                JointOut {
                    number: j.number(),
                    name: joint.name().map(str::to_owned),
                    kind: joint.kind().as_str(),
                    dh: file.dh.get(j.get()).copied().flatten().map(|d| DhOut {
                        a: d.a,
                        alpha: d.alpha,
                        d: d.d,
                        theta: d.theta,
                    }),
                    origin: OriginOut {
                        xyz: arr3(&joint.origin().translation.vector),
                        rpy: [r, p, y],
                    },
                    axis: arr3(&joint.axis().into_inner()),
                    mass: joint.link().mass,
                    com: arr3(&joint.link().com),
                    spring: joint.spring().map(|s| SpringOut {
                        stiffness: s.stiffness,
                        rest: s.rest,
                    }),
                    limits: joint.limits().map(|l| [l.lower, l.upper]),
                }
            })
            .collect();
        InfoOut {
            name: chain.name().into(),
            origin: file.origin.clone(),
            format: file.format.as_str(),
            convention: file.convention.map(|c| c.as_str()),
            root_link: file.urdf.as_ref().map(|u| u.root_link.clone()),
            tip_link: file.urdf.as_ref().map(|u| u.tip_link.clone()),
            branch_values: file
                .urdf
                .as_ref()
                .map(|u| u.branch_values.clone())
                .unwrap_or_default(),
            dof: chain.dof(),
            gravity: arr3(chain.gravity()),
            tip: arr3(chain.tip()),
            total_mass: chain.total_mass(),
            reach: chain.reach(),
            joints,
            warnings: file.notes(),
        }
    }
}
