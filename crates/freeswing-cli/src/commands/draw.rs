//! `freeswing draw ARM --q ... [--q ...] --out FILE`: arm poses as a picture.

use crate::arm;
use crate::cli::DrawArgs;
use crate::error::CliError;
use crate::output::{Outputs, print_text};
use freeswing::picture::plots::arms_scene;

pub(crate) fn run(args: &DrawArgs) -> Result<(), CliError> {
    let mut outputs = Outputs::check(Some(&args.out), None)?;
    let arm = arm::load(&args.arm)?;
    let chain = &arm.chain;
    let failed = args
        .failed_joint
        .map(|n| chain.joint_number(n))
        .transpose()?;
    let point = match args.at.as_ref().map(|v| v.0.as_slice()) {
        None => None,
        Some([x, y]) => Some([*x, *y]),
        Some(other) => {
            return Err(CliError::Usage(format!(
                "--at takes x,y; got {} numbers",
                other.len()
            )));
        }
    };
    let poses: Vec<Vec<f64>> = args.q.iter().map(|v| v.0.clone()).collect();
    for q in &poses {
        chain.check_configuration(q)?;
    }
    let title = match failed {
        Some(k) => format!(
            "{}: {} poses, joint {} failed",
            chain.name(),
            poses.len(),
            k.number()
        ),
        None => format!("{}: {} poses", chain.name(), poses.len()),
    };
    outputs.picture(|| Ok(arms_scene(chain, &poses, failed, point, &title)?))?;
    for p in outputs.commit()? {
        print_text(&format!("wrote {}\n", p.display()))?;
    }
    Ok(())
}
