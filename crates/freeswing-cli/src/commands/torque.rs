//! `freeswing torque ARM --q ... [--failed-joint K]`: gravity torques and their derivatives.

use crate::arm;
use crate::cli::TorqueArgs;
use crate::error::CliError;
use crate::output::{Outputs, arr3, finish, number};
use freeswing::gravity::GravityError;
use freeswing::nalgebra::{DMatrix, DVector};
use freeswing::{FailureWorkspace, GravityWorkspace, JacobianRows};
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Serialize)]
struct Torque {
    arm: String,
    /// Joint names where the arm has them (URDF), base first.
    joint_names: Vec<Option<String>>,
    q: Vec<f64>,
    tip: [f64; 3],
    /// Gravity torques (N m or N), the holding torques `dU/dq`.
    g: Vec<f64>,
    /// `dg_dq[i][j] = d g_i / d q_j`.
    dg_dq: Vec<Vec<f64>>,
    #[serde(flatten)]
    failed: Option<Failed>,
}

#[derive(Serialize)]
struct Failed {
    failed_joint: usize,
    /// `tau_K = g_K + spring`.
    tau: f64,
    tau_gradient: Vec<f64>,
    /// Hessian of `tau_K`.
    hessian: Vec<Vec<f64>>,
    stability: &'static str,
    margin: f64,
    neutral_reason: Option<&'static str>,
    task: &'static str,
    specifier: Option<&'static str>,
    aleph: Option<f64>,
    aleph_gradient: Option<Vec<f64>>,
    aleph_note: Option<String>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|r| m.row(r).iter().copied().collect())
        .collect()
}

fn compute(args: &TorqueArgs) -> Result<Torque, CliError> {
    let file = arm::load(&args.arm)?;
    let chain = &file.chain;
    let q = &args.q.0;
    // Validate the joint number before the (cheap) computation so that both errors are reported
    // the same way.
    let failure = args
        .failed_joint
        .map(|n| arm::failure(chain, &args.arm, n))
        .transpose()?;
    let mut ws = GravityWorkspace::new(chain);
    ws.update(q)?;
    let failed = match failure {
        None => None,
        Some(failure) => {
            let mut fw = FailureWorkspace::new(&failure);
            fw.update(q)?;
            let report = fw.stability();
            let (specifier, aleph, aleph_gradient, aleph_note) = match fw.boundary_specifier() {
                Ok(v) => (
                    Some(fw.specifier_kind().as_str()),
                    Some(v),
                    Some(fw.specifier_gradient().iter().copied().collect()),
                    None,
                ),
                Err(e @ GravityError::TooFewJoints { .. }) => {
                    (None, None, None, Some(e.to_string()))
                }
                Err(e) => return Err(e.into()),
            };
            let mut grad = DVector::zeros(chain.dof());
            fw.tau_gradient_into(&mut grad);
            let mut hess = DMatrix::zeros(chain.dof(), chain.dof());
            fw.tau_hessian_into(&mut hess);
            Some(Failed {
                failed_joint: failure.joint().number(),
                tau: fw.tau(),
                tau_gradient: grad.iter().copied().collect(),
                hessian: rows(&hess),
                stability: report.stability.as_str(),
                margin: report.margin,
                neutral_reason: report.neutral_reason.map(|r| r.as_str()),
                task: match failure.task() {
                    JacobianRows::PlanarXY => "planar-xy",
                    JacobianRows::Position => "position",
                    JacobianRows::Full => "full",
                },
                specifier,
                aleph,
                aleph_gradient,
                aleph_note,
            })
        }
    };
    Ok(Torque {
        arm: chain.name().into(),
        joint_names: chain
            .joints()
            .iter()
            .map(|j| j.name().map(str::to_owned))
            .collect(),
        q: q.clone(),
        tip: arr3(ws.kinematics().tip()),
        g: ws.g().to_vec(),
        dg_dq: rows(&ws.g_gradient()),
        failed,
    })
}

fn vector(v: &[f64]) -> String {
    // Print values that round to zero as 0, not -0.
    let parts: Vec<String> = v
        .iter()
        .map(|&x| format!("{:>12}", number(if x.abs() < 5e-7 { 0.0 } else { x }, 6)))
        .collect();
    format!("[{}]", parts.join(" "))
}

fn text(t: &Torque) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "arm    {}", t.arm);
    if t.joint_names.iter().any(Option::is_some) {
        let names: Vec<String> = t
            .joint_names
            .iter()
            .enumerate()
            .map(|(i, n)| format!("{}={}", i + 1, n.as_deref().unwrap_or("-")))
            .collect();
        let _ = writeln!(s, "joints {}", names.join(" "));
    }
    let _ = writeln!(s, "q      {}", vector(&t.q));
    let _ = writeln!(s, "tip    {} m", vector(&t.tip));
    let _ = writeln!(s, "g      {} (N m, N for prismatic joints)", vector(&t.g));
    let _ = writeln!(s, "dg/dq");
    for r in &t.dg_dq {
        let _ = writeln!(s, "       {}", vector(r));
    }
    if let Some(f) = &t.failed {
        let _ = writeln!(s, "failed joint {}", f.failed_joint);
        let _ = writeln!(s, "tau    {} (N m or N)", number(f.tau, 6));
        let _ = writeln!(s, "grad tau {}", vector(&f.tau_gradient));
        let _ = writeln!(s, "hessian of tau");
        for r in &f.hessian {
            let _ = writeln!(s, "       {}", vector(r));
        }
        let reason = f
            .neutral_reason
            .map(|r| format!(" ({})", r.replace('_', " ")))
            .unwrap_or_default();
        let _ = writeln!(
            s,
            "stability {}{reason}, margin {} (N m/rad or N/m)",
            f.stability,
            number(f.margin, 6)
        );
        match (&f.aleph, &f.aleph_gradient, f.specifier) {
            (Some(a), Some(g), Some(kind)) => {
                let _ = writeln!(s, "aleph  {a:.6} ({kind}, task {})", f.task);
                let _ = writeln!(s, "grad aleph {}", vector(g));
            }
            _ => {
                let _ = writeln!(
                    s,
                    "aleph  undefined: {}",
                    f.aleph_note.as_deref().unwrap_or("")
                );
            }
        }
    }
    s
}

pub(crate) fn run(args: &TorqueArgs) -> Result<(), CliError> {
    let outputs = Outputs::check(None, args.json.as_deref())?;
    let t = compute(args)?;
    finish(outputs, args.json.as_deref(), &t, || text(&t))
}
