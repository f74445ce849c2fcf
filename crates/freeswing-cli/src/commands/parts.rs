//! Shards and part files: `--shard I/N` on `workspace` and `report`, and `freeswing merge`,
//! which reads the part files and hands them to the command that wrote them.

use crate::cli::MergeArgs;
use crate::commands::{report, workspace};
use crate::error::CliError;
use freeswing::workspace::Shard;
use serde::Deserialize;

/// The most bytes of a report's part file read (a few lines of numbers per joint).
const MAX_REPORT_PART_BYTES: u64 = 64 << 20;
/// The most bytes of a workspace's part file read (about 30 bytes per record: one per reached
/// cell and round in which the part's samples bettered it).
const MAX_WORKSPACE_PART_BYTES: u64 = 1 << 30;

/// The part kind a workspace part file names (report part files name none).
pub(crate) const WORKSPACE_PART: &str = "workspace-part";

/// `I/N` of `--shard`.
pub(crate) fn parse_shard(s: &str) -> Result<Shard, CliError> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| CliError::Usage(format!("--shard {s:?}: give I/N, as 2/4")))?;
    let parse = |t: &str| {
        t.trim()
            .parse::<usize>()
            .map_err(|_| CliError::Usage(format!("--shard {s:?}: {t:?} is not a count")))
    };
    Ok(Shard::new(parse(i)?, parse(n)?)?)
}

/// A part file read: its name as given, and its text.
pub(crate) struct PartText {
    pub(crate) shown: String,
    pub(crate) text: String,
}

/// What every part file starts with: its schema, and (workspace parts) its kind.
#[derive(Deserialize)]
struct Kind {
    #[serde(default)]
    schema: Option<String>,
    #[serde(default)]
    kind: Option<String>,
}

impl PartText {
    /// The part as `T`; `what` names the command that writes such parts, for the error.
    pub(crate) fn parse<T: serde::de::DeserializeOwned>(&self, what: &str) -> Result<T, CliError> {
        serde_json::from_str(&self.text).map_err(|e| {
            CliError::Usage(format!("{}: not a part file of `{what}` ({e})", self.shown))
        })
    }
}

fn read(path: &std::path::Path) -> Result<(PartText, bool), CliError> {
    let shown = path.display().to_string();
    let size = std::fs::metadata(path)
        .map_err(|e| CliError::Usage(format!("{shown}: {e}")))?
        .len();
    if size > MAX_WORKSPACE_PART_BYTES {
        return Err(CliError::Usage(format!(
            "{shown}: {size} bytes, more than a part file holds ({MAX_WORKSPACE_PART_BYTES})"
        )));
    }
    let text =
        std::fs::read_to_string(path).map_err(|e| CliError::Usage(format!("{shown}: {e}")))?;
    let kind: Kind = serde_json::from_str(&text).map_err(|e| {
        CliError::Usage(format!(
            "{shown}: not a part file of `report --shard` or `workspace --shard` ({e})"
        ))
    })?;
    if kind.schema.as_deref() != Some(crate::output::SCHEMA) {
        return Err(CliError::Usage(format!(
            "{shown}: schema {:?}, this tool reads {:?}",
            kind.schema,
            crate::output::SCHEMA
        )));
    }
    let is_workspace = kind.kind.as_deref() == Some(WORKSPACE_PART);
    if !is_workspace && size > MAX_REPORT_PART_BYTES {
        return Err(CliError::Usage(format!(
            "{shown}: {size} bytes, more than a report's part file holds ({MAX_REPORT_PART_BYTES})"
        )));
    }
    Ok((PartText { shown, text }, is_workspace))
}

/// `freeswing merge PARTS...`: every part of one kind, handed to the command that wrote them.
pub(crate) fn merge(args: &MergeArgs) -> Result<(), CliError> {
    let mut texts = Vec::with_capacity(args.parts.len());
    let mut kinds = Vec::with_capacity(args.parts.len());
    for path in &args.parts {
        let (t, w) = read(path)?;
        texts.push(t);
        kinds.push(w);
    }
    match (kinds.iter().all(|&w| w), kinds.iter().any(|&w| w)) {
        (true, _) => workspace::merge(texts, args),
        (false, false) => {
            if args.npy.is_some() || args.at.is_some() || args.arm.is_some() {
                return Err(CliError::Usage(
                    "--npy, --at and --arm are for the parts of `workspace --shard`; these are \
                     parts of `report --shard`"
                        .into(),
                ));
            }
            report::merge(texts, args)
        }
        (false, true) => Err(CliError::Usage(
            "the parts mix `report --shard` and `workspace --shard` files".into(),
        )),
    }
}
