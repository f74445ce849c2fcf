//! The ARM argument and its options, loaded by the library's one loader.

use crate::cli::ArmArg;
use crate::error::CliError;
use freeswing::model::LimitPolicy;
use freeswing::{Chain, Failure, LoadOptions, LoadedArm, Vec3};

fn parse_gravity(v: &[f64]) -> Result<Vec3, CliError> {
    match v {
        [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
        _ => Err(CliError::Usage(format!(
            "--gravity takes three numbers x,y,z; got {}",
            v.len()
        ))),
    }
}

/// Loads the arm named by `arg` ([`freeswing::load`]: a URDF or TOML file, else an embedded arm).
pub(crate) fn load(arg: &ArmArg) -> Result<LoadedArm, CliError> {
    let opts = LoadOptions {
        tip: arg.tip.clone(),
        branch_q: arg.branch_q.iter().map(|b| (b.0.clone(), b.1)).collect(),
        gravity: arg
            .gravity
            .as_ref()
            .map(|g| parse_gravity(&g.0))
            .transpose()?,
        freeze_mimic: arg.freeze_mimic,
    };
    Ok(freeswing::load(&arg.arm, &opts)?)
}

/// The failure of joint `number` (one-based) of `chain`, with limits respected unless
/// `--ignore-limits` was given.
pub(crate) fn failure<'c>(
    chain: &'c Chain,
    arg: &ArmArg,
    number: usize,
) -> Result<Failure<'c>, CliError> {
    let policy = if arg.ignore_limits {
        LimitPolicy::Ignore
    } else {
        LimitPolicy::Respect
    };
    Ok(Failure::with_policy(
        chain,
        chain.joint_number(number)?,
        policy,
    )?)
}
