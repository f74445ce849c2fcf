//! Resolving the ARM argument: a TOML arm file, a URDF file, or an embedded arm.

use crate::cli::ArmArg;
use crate::error::CliError;
use freeswing_model::{
    ArmFile, Chain, DhConvention, DhParams, UrdfArm, UrdfOptions, Vec3, embedded, load_arm_file,
    load_urdf_file,
};
use std::path::Path;

/// An arm ready for analysis, with what its source said beyond the chain.
pub(crate) struct LoadedArm {
    pub(crate) chain: Chain,
    pub(crate) origin: String,
    pub(crate) format: &'static str,
    pub(crate) convention: Option<DhConvention>,
    pub(crate) dh: Vec<Option<DhParams>>,
    pub(crate) root_link: Option<String>,
    pub(crate) tip_link: Option<String>,
    pub(crate) branch_values: Vec<(String, f64)>,
    pub(crate) warnings: Vec<String>,
}

impl From<ArmFile> for LoadedArm {
    fn from(f: ArmFile) -> Self {
        Self {
            chain: f.chain,
            origin: f.origin,
            format: "toml",
            convention: Some(f.convention),
            dh: f.dh,
            root_link: None,
            tip_link: None,
            branch_values: Vec::new(),
            warnings: Vec::new(),
        }
    }
}

impl From<UrdfArm> for LoadedArm {
    fn from(u: UrdfArm) -> Self {
        let n = u.chain.dof();
        Self {
            chain: u.chain,
            origin: u.origin,
            format: "urdf",
            convention: None,
            dh: vec![None; n],
            root_link: Some(u.root_link),
            tip_link: Some(u.tip_link),
            branch_values: u.branch_values,
            warnings: u.warnings,
        }
    }
}

fn is_urdf(path: &Path) -> bool {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if matches!(ext.as_deref(), Some("urdf" | "xml")) {
        return true;
    }
    if matches!(ext.as_deref(), Some("toml")) {
        return false;
    }
    // Sniff: XML starts with '<' after optional whitespace or a byte-order mark.
    std::fs::read(path).ok().and_then(|b| {
        b.iter()
            .copied()
            .find(|c| !c.is_ascii_whitespace() && ![0xEF, 0xBB, 0xBF].contains(c))
    }) == Some(b'<')
}

fn parse_gravity(v: &[f64]) -> Result<Vec3, CliError> {
    match v {
        [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
        _ => Err(CliError::Usage(format!(
            "--gravity takes three numbers x,y,z; got {}",
            v.len()
        ))),
    }
}

/// Loads the arm named by `arg`: an existing file path (URDF by extension or content, else TOML),
/// else an embedded arm name.
pub(crate) fn load(arg: &ArmArg) -> Result<LoadedArm, CliError> {
    let path = Path::new(&arg.arm);
    let gravity = arg
        .gravity
        .as_ref()
        .map(|g| parse_gravity(&g.0))
        .transpose()?;
    let urdf = path.is_file() && is_urdf(path);
    if !urdf && (arg.tip.is_some() || !arg.branch_q.is_empty()) {
        return Err(CliError::Usage(
            "--tip and --branch-q apply to URDF arms only".into(),
        ));
    }
    let mut loaded: LoadedArm = if urdf {
        let opts = UrdfOptions {
            tip: arg.tip.clone(),
            branch_q: arg.branch_q.iter().map(|b| (b.0.clone(), b.1)).collect(),
            gravity,
        };
        return Ok(load_urdf_file(path, &opts)?.into());
    } else if path.is_file() {
        load_arm_file(path)?.into()
    } else {
        match embedded::load_file(&arg.arm) {
            Some(r) => r?.into(),
            None if path.exists()
                || arg.arm.contains(std::path::MAIN_SEPARATOR)
                || arg.arm.ends_with(".toml")
                || arg.arm.ends_with(".urdf") =>
            {
                // Let the loader report what is wrong with the path.
                load_arm_file(path)?.into()
            }
            None => {
                return Err(CliError::UnknownArm {
                    name: arg.arm.clone(),
                    known: embedded::names().collect::<Vec<_>>().join(", "),
                });
            }
        }
    };
    if let Some(g) = gravity {
        loaded.chain = loaded.chain.with_gravity(g)?;
    }
    Ok(loaded)
}
