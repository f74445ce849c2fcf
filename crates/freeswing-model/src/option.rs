//! What can be wrong with an option's value: the problem the layers' `BadOption` errors name
//! beside the option, one type for all of them.

use crate::RestKind;

/// What is wrong with an option's value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptionProblem {
    /// A count outside `min..=max`.
    #[error("{value}: give {min} to {max}")]
    Count {
        /// The count given.
        value: usize,
        /// The fewest accepted.
        min: usize,
        /// The most accepted.
        max: usize,
    },
    /// A number that must be positive and finite.
    #[error("{value}: give a positive finite number")]
    NotPositive {
        /// The number given.
        value: f64,
    },
    /// A text that does not read as the option's value.
    #[error("{text:?}: write {form}")]
    Unreadable {
        /// The text given.
        text: String,
        /// How the value is written.
        form: &'static str,
    },
    /// A list given empty that needs an entry.
    #[error("none given: {needs}")]
    Empty {
        /// What it needs.
        needs: &'static str,
    },
    /// A kind of rest the failure does not have (a stop of a joint without one).
    #[error("{rest} is not a stop of this failure")]
    NotAStop {
        /// The kind asked for.
        rest: RestKind,
    },
}

impl OptionProblem {
    /// `value` checked to lie in `min..=max`.
    pub fn count(value: usize, min: usize, max: usize) -> Result<usize, OptionProblem> {
        if (min..=max).contains(&value) {
            Ok(value)
        } else {
            Err(OptionProblem::Count { value, min, max })
        }
    }
    /// `value` checked to be positive and finite.
    pub fn positive(value: f64) -> Result<f64, OptionProblem> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(OptionProblem::NotPositive { value })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn problems_say_what_to_give() {
        assert_eq!(OptionProblem::count(3, 1, 5), Ok(3));
        let e = OptionProblem::count(0, 1, 5).unwrap_err();
        assert_eq!(e.to_string(), "0: give 1 to 5");
        assert!(OptionProblem::positive(f64::NAN).is_err());
        assert!(OptionProblem::positive(-1.0).is_err());
        assert_eq!(OptionProblem::positive(0.5), Ok(0.5));
        let e = OptionProblem::NotAStop {
            rest: RestKind::Free,
        };
        assert!(e.to_string().contains("is not a stop"), "{e}");
    }
}
