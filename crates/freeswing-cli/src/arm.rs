//! The ARM argument and its options, loaded by the library's one loader.

use crate::cli::ArmArg;
use crate::error::CliError;
use freeswing::model::LimitPolicy;
use freeswing::{Chain, Failure, LoadOptions, LoadedArm, Vec3};
use serde::{Deserialize, Serialize};

/// The arm as the command line named it: where it comes from and the options it was loaded
/// with. A workspace part file holds it, so that `freeswing merge` loads the same arm again.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub(crate) struct ArmSpec {
    /// The ARM argument: a TOML or URDF file, or an embedded arm's name.
    pub(crate) source: String,
    pub(crate) tip: Option<String>,
    pub(crate) branch_q: Vec<(String, f64)>,
    pub(crate) gravity: Option<[f64; 3]>,
    pub(crate) freeze_mimic: bool,
    pub(crate) ignore_limits: bool,
    /// `--exact-torque` (absent in part files written before it: off).
    #[serde(default)]
    pub(crate) exact_torque: bool,
}

impl ArmSpec {
    /// The spec `arg` gives.
    pub(crate) fn of(arg: &ArmArg) -> Result<ArmSpec, CliError> {
        let gravity = match arg.gravity.as_ref().map(|g| g.0.as_slice()) {
            None => None,
            Some([x, y, z]) => Some([*x, *y, *z]),
            Some(other) => {
                return Err(CliError::Usage(format!(
                    "--gravity takes three numbers x,y,z; got {}",
                    other.len()
                )));
            }
        };
        Ok(ArmSpec {
            source: arg.arm.clone(),
            tip: arg.tip.clone(),
            branch_q: arg.branch_q.iter().map(|b| (b.0.clone(), b.1)).collect(),
            gravity,
            freeze_mimic: arg.freeze_mimic,
            ignore_limits: arg.ignore_limits,
            exact_torque: arg.exact_torque,
        })
    }

    /// Loads the arm ([`freeswing::load`]: a URDF or TOML file, else an embedded arm).
    pub(crate) fn load(&self) -> Result<LoadedArm, CliError> {
        let opts = LoadOptions {
            tip: self.tip.clone(),
            branch_q: self.branch_q.clone(),
            gravity: self.gravity.map(|[x, y, z]| Vec3::new(x, y, z)),
            freeze_mimic: self.freeze_mimic,
            exact_torque: self.exact_torque,
        };
        Ok(freeswing::load(&self.source, &opts)?)
    }

    /// How limits are treated (`--ignore-limits`).
    pub(crate) fn policy(&self) -> LimitPolicy {
        if self.ignore_limits {
            LimitPolicy::Ignore
        } else {
            LimitPolicy::Respect
        }
    }

    /// The failure of joint `number` (one-based) of `chain` under [`ArmSpec::policy`].
    pub(crate) fn failure<'c>(
        &self,
        chain: &'c Chain,
        number: usize,
    ) -> Result<Failure<'c>, CliError> {
        Ok(Failure::with_policy(
            chain,
            chain.joint_number(number)?,
            self.policy(),
        )?)
    }
}

/// How `failure`'s joint failed, for titles and summaries: "joint K failed" or "joint K locked
/// at A".
pub(crate) fn how(failure: &Failure<'_>) -> String {
    let k = failure.joint().number();
    match failure.mode() {
        freeswing::FailureMode::LockedAt(a) => {
            format!("joint {k} locked at {}", crate::output::number(a, 4))
        }
        _ => format!("joint {k} failed"),
    }
}

/// `failure` in the mode `mode` names (`--failure`, `--lock-values`).
pub(crate) fn in_mode<'c>(
    failure: Failure<'c>,
    mode: &crate::cli::ModeArgs,
) -> Result<Failure<'c>, CliError> {
    let m = mode
        .failure
        .with_lock_values(mode.lock_values)
        .map_err(|_| {
            CliError::Usage(
                "--lock-values goes with --failure locked or braked (a sweep of lock values)"
                    .into(),
            )
        })?;
    Ok(failure.with_mode(m)?)
}

/// Loads the arm named by `arg`.
pub(crate) fn load(arg: &ArmArg) -> Result<LoadedArm, CliError> {
    ArmSpec::of(arg)?.load()
}

/// The failure of joint `number` (one-based) of `chain`, with limits respected unless
/// `--ignore-limits` was given.
pub(crate) fn failure<'c>(
    chain: &'c Chain,
    arg: &ArmArg,
    number: usize,
) -> Result<Failure<'c>, CliError> {
    ArmSpec::of(arg)?.failure(chain, number)
}
