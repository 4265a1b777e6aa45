//! The one error of the control core: a configuration the controller cannot run, named by its field.

use core::fmt;

/// Why a configuration cannot be used: one line, naming the field or the capacity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConfigError {
    /// More of something than the generated code's fixed capacity.
    Capacity {
        /// What overflowed (`bad regions`, `force-profile points`).
        what: &'static str,
        /// The robot file's key that sets the capacity.
        key: &'static str,
        /// How many were given.
        found: usize,
        /// How many the generated code holds.
        capacity: usize,
    },
    /// A value outside its range.
    Invalid {
        /// The field, as `ControllerConfig`'s (`c.surface`, `tau_max[2]`).
        field: &'static str,
        /// The rule it breaks.
        rule: &'static str,
        /// The value found.
        value: f64,
    },
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::Capacity {
                what,
                key,
                found,
                capacity,
            } => write!(
                f,
                "{found} {what}, but the generated controller holds {capacity}: raise \
                 `codegen.{key}` in the robot file and run `make codegen`"
            ),
            ConfigError::Invalid { field, rule, value } => {
                write!(f, "{field}: must be {rule}, got {value}")
            }
        }
    }
}

impl core::error::Error for ConfigError {}
