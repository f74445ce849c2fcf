//! `freeswing draw ARM --q ... [--q ...] --out FILE`: arm poses as a picture.

use crate::arm;
use crate::cli::DrawArgs;
use crate::cli::ViewArg;
use crate::error::CliError;
use crate::output::{Outputs, print_text};
use freeswing::Vec3;
use freeswing::model::{RestKind, wrap_angle};
use freeswing::picture::plots::{Marks, View, arms_scene};

pub(crate) fn run(args: &DrawArgs) -> Result<(), CliError> {
    let mut outputs = Outputs::check(Some(&args.out), None)?;
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let failure = args
        .failed_joint
        .map(|n| arm::failure(chain, &args.arm, n))
        .transpose()?;
    let failed = failure.map(|f| f.joint());
    let target = match args.at.as_ref().map(|v| v.0.as_slice()) {
        None => None,
        Some([x, y]) if chain.is_planar() => Some(Vec3::new(*x, *y, 0.0)),
        Some([x, y, z]) if !chain.is_planar() => Some(Vec3::new(*x, *y, *z)),
        Some(other) => {
            return Err(CliError::Usage(format!(
                "--at takes {} for this arm; got {} numbers",
                if chain.is_planar() { "x,y" } else { "x,y,z" },
                other.len()
            )));
        }
    };
    let view = match args.view {
        None => View::for_chain(chain),
        Some(ViewArg::Top) => View::Top,
        Some(ViewArg::Front) => View::Front,
        Some(ViewArg::Side) => View::Side,
    };
    let poses: Vec<Vec<f64>> = args.q.iter().map(|v| v.0.clone()).collect();
    for q in &poses {
        chain.check_configuration(q)?;
    }
    let title = match failed {
        Some(k) => format!(
            "{}: {} poses, joint {} failed ({} view)",
            chain.name(),
            poses.len(),
            k.number(),
            view.as_str()
        ),
        None => format!(
            "{}: {} poses ({} view)",
            chain.name(),
            poses.len(),
            view.as_str()
        ),
    };
    // A pose whose failed joint sits on one of its stops (to the 1e-4 of a value typed with
    // four or five decimals) is marked so.
    let on_stop = |q: &[f64]| {
        failure.is_some_and(|f| {
            let k = f.joint().get();
            [RestKind::LowerStop, RestKind::UpperStop].iter().any(|&r| {
                f.stop_value(r).is_some_and(|stop| {
                    let d = q[k] - stop;
                    let d = if chain.joints()[k].is_periodic() {
                        wrap_angle(d)
                    } else {
                        d
                    };
                    d.abs() < 1e-4
                })
            })
        })
    };
    let marks = Marks {
        failed,
        target,
        on_stop: poses.iter().map(|q| on_stop(q)).collect(),
    };
    outputs.picture(|| Ok(arms_scene(chain, &poses, &marks, view, &title)?))?;
    for p in outputs.commit()? {
        print_text(&format!("wrote {}\n", p.display()))?;
    }
    Ok(())
}
