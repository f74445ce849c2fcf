//! Typed joint numbering.
//!
//! Inside the code joints are counted from zero; everywhere a person reads them (the CLI, arm files,
//! error messages) they are counted from one at the base, as in the paper. [`JointIndex`] keeps the
//! two apart: it stores the zero-based position and prints the one-based number.

use std::fmt;

/// The position of a joint in a serial chain, counted from the base.
///
/// Construct it from a one-based joint number (as a user writes it) with
/// [`JointIndex::from_number`], or from a zero-based position with [`JointIndex::new`].
///
/// ```
/// use freeswing_model::JointIndex;
/// let k = JointIndex::from_number(2, 3).unwrap();
/// assert_eq!(k.get(), 1);
/// assert_eq!(k.number(), 2);
/// assert_eq!(k.to_string(), "joint 2");
/// assert!(JointIndex::from_number(4, 3).is_none());
/// assert!(JointIndex::from_number(0, 3).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct JointIndex(usize);

impl JointIndex {
    /// The joint at zero-based position `i`.
    pub const fn new(i: usize) -> Self {
        Self(i)
    }

    /// The joint with one-based number `number` in a chain of `dof` joints, or `None` when the
    /// number is 0 or larger than `dof`.
    pub fn from_number(number: usize, dof: usize) -> Option<Self> {
        (1..=dof).contains(&number).then(|| Self(number - 1))
    }

    /// The zero-based position.
    pub const fn get(self) -> usize {
        self.0
    }

    /// The one-based joint number, as in the paper.
    pub const fn number(self) -> usize {
        self.0 + 1
    }

    /// All joints of a chain with `dof` joints, base first.
    pub fn all(dof: usize) -> impl DoubleEndedIterator<Item = JointIndex> + ExactSizeIterator {
        (0..dof).map(JointIndex)
    }
}

impl fmt::Display for JointIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "joint {}", self.number())
    }
}
