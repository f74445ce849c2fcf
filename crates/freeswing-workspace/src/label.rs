//! What a cell is: reached by a stable rest, only by unstable ones, or not at all.

/// The label of one cell, ordered: a better label replaces a worse one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Label {
    /// No rest found with its tip in the cell.
    Unreachable = 0,
    /// Only unstable rests reach it (the failed joint falls away from them).
    Unstable = 1,
    /// A neutral rest reaches it, no stable one: gravity puts no restoring torque on the failed
    /// joint there to first order (its axis along gravity, or its outboard masses on the axis),
    /// so it stays where it is left but nothing brings it back (docs/conventions.md: not stable).
    Neutral = 2,
    /// A stable rest reaches it (a stop rest counts as stable). For the healthy arm: reached.
    Stable = 3,
}

impl Label {
    /// The label of byte `b` of a label grid (0, 1, 2, 3; anything else is unreachable).
    pub fn from_byte(b: u8) -> Label {
        match b {
            3 => Label::Stable,
            2 => Label::Neutral,
            1 => Label::Unstable,
            _ => Label::Unreachable,
        }
    }

    /// The name used in JSON and tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Label::Unreachable => "unreachable",
            Label::Unstable => "unstable_only",
            Label::Neutral => "neutral",
            Label::Stable => "stable",
        }
    }
}
