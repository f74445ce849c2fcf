//! How the failed joint fails: free, locked at a value, or locked at a value nobody chooses
//! (docs/failure-modes.md).

use crate::arm_file::parse_angle;

/// Lock values a [`FailureMode::Locked`] or [`FailureMode::Braked`] sweep takes by default.
pub const DEFAULT_LOCK_VALUES: usize = 36;

/// The most lock values a sweep takes.
pub const MAX_LOCK_VALUES: usize = 720;

/// How the failed joint fails (docs/failure-modes.md).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum FailureMode {
    /// It swings freely (the paper's model).
    #[default]
    Free,
    /// It is locked at this value (radians or metres), within its limits.
    LockedAt(f64),
    /// It locks at a value nobody chooses: what the arm reaches at every one of `values` lock
    /// values spread over the joint's limits (the failure-tolerant workspace).
    Locked {
        /// How many lock values are swept.
        values: usize,
    },
    /// It carries a brake: it can be released to swing under gravity and locked again where it
    /// comes to rest, so it can be locked at any value that is a stable rest of some
    /// configuration of the other joints; what the arm reaches at one of those values (found
    /// over `values` bins of the joint's range), or with the joint swinging freely and stable.
    Braked {
        /// How many bins of the joint's range the lockable values are sought in.
        values: usize,
    },
}

/// Why a failure mode could not be read ([`FailureMode`]'s `FromStr`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FailureModeError {
    /// Not one of the modes.
    #[error(
        "unknown failure mode {0:?}: expected free, locked=A (A in radians or metres, or an angle such as pi/2 or 30deg), locked or braked"
    )]
    Unknown(String),
    /// `locked=` followed by something that is not a value.
    #[error("locked={0:?}: not a number or an angle (for example 0.5, -pi/4 or 30deg)")]
    BadValue(String),
    /// A number of lock values for a mode that sweeps none.
    #[error(
        "a number of lock values goes with the locked mode at any value (a sweep of lock values), not with {0}"
    )]
    LockValuesWithoutSweep(String),
}

impl std::str::FromStr for FailureMode {
    type Err = FailureModeError;
    /// `free`, `locked=A`, `locked` or `braked` (with [`DEFAULT_LOCK_VALUES`] values).
    ///
    /// ```
    /// use freeswing_model::FailureMode;
    /// assert_eq!("free".parse::<FailureMode>()?, FailureMode::Free);
    /// assert_eq!("locked=0.5".parse::<FailureMode>()?, FailureMode::LockedAt(0.5));
    /// assert!(matches!("locked".parse::<FailureMode>()?, FailureMode::Locked { .. }));
    /// assert!(matches!("braked".parse::<FailureMode>()?, FailureMode::Braked { .. }));
    /// assert!("swinging".parse::<FailureMode>().is_err());
    /// # Ok::<(), freeswing_model::FailureModeError>(())
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        match s {
            "free" => Ok(FailureMode::Free),
            "locked" => Ok(FailureMode::Locked {
                values: DEFAULT_LOCK_VALUES,
            }),
            "braked" => Ok(FailureMode::Braked {
                values: DEFAULT_LOCK_VALUES,
            }),
            _ => match s.strip_prefix("locked=") {
                Some(v) => v
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .or_else(|| parse_angle(v.trim()))
                    .filter(|a| a.is_finite())
                    .map(FailureMode::LockedAt)
                    .ok_or_else(|| FailureModeError::BadValue(v.to_string())),
                None => Err(FailureModeError::Unknown(s.to_string())),
            },
        }
    }
}

impl std::fmt::Display for FailureMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FailureMode::Free => write!(f, "free"),
            FailureMode::LockedAt(a) => write!(f, "locked={a}"),
            FailureMode::Locked { .. } => write!(f, "locked"),
            FailureMode::Braked { .. } => write!(f, "braked"),
        }
    }
}

impl FailureMode {
    /// This mode with the sweep's number of lock values set where `values` is given; refused
    /// for a mode that sweeps none ([`FailureModeError::LockValuesWithoutSweep`]).
    pub fn with_lock_values(self, values: Option<usize>) -> Result<Self, FailureModeError> {
        match (self, values) {
            (mode, None) => Ok(mode),
            (FailureMode::Locked { .. }, Some(values)) => Ok(FailureMode::Locked { values }),
            (FailureMode::Braked { .. }, Some(values)) => Ok(FailureMode::Braked { values }),
            (mode, Some(_)) => Err(FailureModeError::LockValuesWithoutSweep(mode.to_string())),
        }
    }
    /// The mode's name in documents: `"free"`, `"locked"` or `"braked"`.
    pub fn name(&self) -> &'static str {
        match self {
            FailureMode::Free => "free",
            FailureMode::LockedAt(_) | FailureMode::Locked { .. } => "locked",
            FailureMode::Braked { .. } => "braked",
        }
    }
    /// Whether the joint swings freely.
    pub fn is_free(&self) -> bool {
        *self == FailureMode::Free
    }
    /// The number of lock values swept, for the modes that sweep them.
    pub fn lock_values(&self) -> Option<usize> {
        match *self {
            FailureMode::Locked { values } | FailureMode::Braked { values } => Some(values),
            FailureMode::Free | FailureMode::LockedAt(_) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modes_read_back_what_they_print_and_refuse_the_rest() {
        for m in [FailureMode::Free, FailureMode::LockedAt(-0.25)] {
            assert_eq!(m.to_string().parse::<FailureMode>().unwrap(), m);
        }
        assert_eq!(
            "locked=pi/2".parse::<FailureMode>().unwrap(),
            FailureMode::LockedAt(std::f64::consts::FRAC_PI_2)
        );
        assert!(matches!(
            "locked=abc".parse::<FailureMode>(),
            Err(FailureModeError::BadValue(_))
        ));
        assert!(matches!(
            "locked=inf".parse::<FailureMode>(),
            Err(FailureModeError::BadValue(_))
        ));
        assert_eq!(
            "braked".parse::<FailureMode>(),
            Ok(FailureMode::Braked {
                values: DEFAULT_LOCK_VALUES
            })
        );
        assert_eq!(
            FailureMode::Braked { values: 3 }.with_lock_values(Some(9)),
            Ok(FailureMode::Braked { values: 9 })
        );
        assert!(matches!(
            "stuck".parse::<FailureMode>(),
            Err(FailureModeError::Unknown(_))
        ));
        let any = FailureMode::Locked { values: 36 };
        assert_eq!(
            any.with_lock_values(Some(5)),
            Ok(FailureMode::Locked { values: 5 })
        );
        assert_eq!(any.with_lock_values(None), Ok(any));
        assert!(matches!(
            FailureMode::LockedAt(0.5).with_lock_values(Some(5)),
            Err(FailureModeError::LockValuesWithoutSweep(_))
        ));
    }
}
