//! `freeswing info ARM`: the joint table, masses, total mass, reach and gravity.

use crate::arm;
use crate::cli::InfoArgs;
use crate::error::CliError;
use crate::output::{Outputs, finish, short_number};
use freeswing::documents::InfoDoc;
use std::fmt::Write as _;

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

fn table(info: &InfoDoc) -> String {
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
    let info = InfoDoc::of(&file);
    finish(outputs, args.json.as_deref(), &info, || table(&info))
}
