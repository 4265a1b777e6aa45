//! What goes wrong with a robot file: one-line errors naming the file and the field.

use std::path::PathBuf;

use crate::validate::{FieldError, TomlError};

/// A robot file that could not be read, parsed or accepted; its message is one line naming the field.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The file could not be read.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        error: std::io::Error,
    },
    /// The file is not UTF-8 text.
    #[error("{}: not UTF-8 text ({error})", path.display())]
    NotUtf8 {
        /// The file.
        path: PathBuf,
        /// Where the first invalid byte is.
        error: std::str::Utf8Error,
    },
    /// The text is not TOML, or does not have the robot file's keys and types (an unknown key included).
    #[error(transparent)]
    Parse(#[from] TomlError),
    /// A value is out of its range.
    #[error("{field}: {message}")]
    Invalid {
        /// The field, as a path into the file (`links[2].mass`).
        field: String,
        /// What is wrong with it, and the value found.
        message: String,
    },
    /// A [`crate::robot::arm::SerialArm`] of `expected` joints was asked for a robot with `found` links.
    #[error("links: the robot file has {found} links, SerialArm<{expected}> needs {expected}")]
    LinkCount {
        /// The arm's number of joints `N`.
        expected: usize,
        /// The number of `[[links]]` in the file.
        found: usize,
    },
    /// The robot has no singularity model: no `[singularities]` table and not a DH anthropomorphic arm with
    /// a spherical wrist, or a table whose elbow length is 0 (docs/singularities.md).
    #[error("{0}")]
    NoSingularityModel(String),
    /// An error in a robot file, with the file's path.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The file.
        path: PathBuf,
        /// The error.
        error: Box<RobotError>,
    },
}

impl From<FieldError> for RobotError {
    fn from(error: FieldError) -> Self {
        RobotError::Invalid {
            field: error.field,
            message: error.message,
        }
    }
}

pub(crate) fn invalid(field: &str, message: impl Into<String>) -> RobotError {
    FieldError::new(field, message).into()
}
