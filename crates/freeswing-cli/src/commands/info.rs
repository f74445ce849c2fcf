//! `freeswing info ARM`: the joint table, masses, total mass, reach and gravity.

use crate::arm;
use crate::cli::InfoArgs;
use crate::error::CliError;
use crate::output::{Outputs, arr3, finish, short_number};
use freeswing::LoadedArm;
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Serialize)]
struct Info {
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
    /// Upper bound on the base-to-tip distance; null when a prismatic joint is unlimited.
    reach: Option<f64>,
    joints: Vec<JointInfo>,
    warnings: Vec<String>,
}

#[derive(Serialize)]
struct DhInfo {
    a: f64,
    alpha: f64,
    d: f64,
    theta: f64,
}

#[derive(Serialize)]
struct OriginInfo {
    xyz: [f64; 3],
    rpy: [f64; 3],
}

#[derive(Serialize)]
struct SpringInfo {
    stiffness: f64,
    rest: f64,
}

#[derive(Serialize)]
struct JointInfo {
    number: usize,
    name: Option<String>,
    kind: &'static str,
    dh: Option<DhInfo>,
    origin: OriginInfo,
    axis: [f64; 3],
    mass: f64,
    com: [f64; 3],
    spring: Option<SpringInfo>,
    limits: Option<[f64; 2]>,
}

fn collect(file: &LoadedArm) -> Info {
    let chain = &file.chain;
    let joints = chain
        .joint_indices()
        .zip(chain.joints())
        .map(|(j, joint)| {
            let (r, p, y) = joint.origin().rotation.euler_angles();
            JointInfo {
                number: j.number(),
                name: joint.name().map(str::to_owned),
                kind: joint.kind().as_str(),
                dh: file.dh.get(j.get()).copied().flatten().map(|d| DhInfo {
                    a: d.a,
                    alpha: d.alpha,
                    d: d.d,
                    theta: d.theta,
                }),
                origin: OriginInfo {
                    xyz: arr3(&joint.origin().translation.vector),
                    rpy: [r, p, y],
                },
                axis: arr3(&joint.axis().into_inner()),
                mass: joint.link().mass,
                com: arr3(&joint.link().com),
                spring: joint.spring().map(|s| SpringInfo {
                    stiffness: s.stiffness,
                    rest: s.rest,
                }),
                limits: joint.limits().map(|l| [l.lower, l.upper]),
            }
        })
        .collect();
    Info {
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

fn num(x: f64) -> String {
    short_number(x, 4)
}

fn v3(v: &[f64; 3]) -> String {
    format!("({}, {}, {})", num(v[0]), num(v[1]), num(v[2]))
}

/// One line of the joint table.
fn row(s: &mut String, c: [&str; 8]) {
    let _ = writeln!(
        s,
        "{:>3}  {:<20} {:<9}  {:<52}  {:>7}  {:<24}  {:<16}  {}",
        c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]
    );
}

fn table(info: &Info) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "arm        {} ({})", info.name, info.origin);
    let _ = writeln!(s, "joints     {}", info.dof);
    let _ = writeln!(s, "gravity    {} m/s^2", v3(&info.gravity));
    let _ = writeln!(s, "tip        {} m in the last frame", v3(&info.tip));
    let _ = writeln!(s, "total mass {} kg", num(info.total_mass));
    match info.reach {
        Some(r) => {
            let _ = writeln!(
                s,
                "reach      {} m (upper bound of the base-to-tip distance)",
                num(r)
            );
        }
        None => {
            let _ = writeln!(s, "reach      unbounded (a prismatic joint has no limits)");
        }
    }
    if let (Some(c), true) = (info.convention, info.joints.iter().any(|j| j.dh.is_some())) {
        let _ = writeln!(s, "D-H        {c} convention");
    }
    if let (Some(root), Some(tip)) = (&info.root_link, &info.tip_link) {
        let _ = writeln!(s, "chain      {root} -> {tip}");
    }
    for (name, v) in &info.branch_values {
        let _ = writeln!(s, "branch     {name} = {}", num(*v));
    }
    let _ = writeln!(s);
    row(
        &mut s,
        [
            "#",
            "name",
            "kind",
            "geometry [m, rad]",
            "mass kg",
            "com [m] (link frame)",
            "spring",
            "limits",
        ],
    );
    for j in &info.joints {
        let geometry = match &j.dh {
            Some(d) => format!(
                "a={} alpha={} d={} theta={}",
                num(d.a),
                num(d.alpha),
                num(d.d),
                num(d.theta)
            ),
            None => format!(
                "xyz={} rpy={} axis={}",
                v3(&j.origin.xyz),
                v3(&j.origin.rpy),
                v3(&j.axis)
            ),
        };
        let spring = j
            .spring
            .as_ref()
            .map(|sp| format!("k={} rest={}", num(sp.stiffness), num(sp.rest)))
            .unwrap_or_else(|| "-".into());
        let limits = j
            .limits
            .map(|l| format!("[{}, {}]", num(l[0]), num(l[1])))
            .unwrap_or_else(|| "-".into());
        row(
            &mut s,
            [
                &j.number.to_string(),
                j.name.as_deref().unwrap_or("-"),
                j.kind,
                &geometry,
                &num(j.mass),
                &v3(&j.com),
                &spring,
                &limits,
            ],
        );
    }
    for w in &info.warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    s
}

pub(crate) fn run(args: &InfoArgs) -> Result<(), CliError> {
    let outputs = Outputs::check(None, args.json.as_deref())?;
    let file = arm::load(&args.arm)?;
    let info = collect(&file);
    finish(outputs, args.json.as_deref(), &info, || table(&info))
}
