//! What a cell is: reached by a stable rest, only by unstable ones, or not at all.

/// The label of one cell, ordered: a better label replaces a worse one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Label {
    /// No rest found with its tip in the cell.
    Unreachable = 0,
    /// Only rests that are unstable (or neutral: no restoring torque) reach it.
    Unstable = 1,
    /// A stable rest reaches it (a stop rest counts as stable). For the healthy arm: reached.
    Stable = 2,
}

impl Label {
    /// The label of byte `b` of a label grid (0, 1, 2; anything else is unreachable).
    pub fn from_byte(b: u8) -> Label {
        match b {
            2 => Label::Stable,
            1 => Label::Unstable,
            _ => Label::Unreachable,
        }
    }

    /// The name used in JSON and tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Label::Unreachable => "unreachable",
            Label::Unstable => "unstable_only",
            Label::Stable => "stable",
        }
    }
}
