//! The (robot part, scene object) pairs that the proximity factors of β and the collision monitor both
//! enumerate, and name the same way.
//!
//! Numbering is 0-based, as in the robot file's `spheres[i]` and the scenario's obstacle and bad-region
//! lists; links are DH frame numbers 1 … n.

use std::fmt;

/// A part of the robot's volume.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// The robot file's `spheres[index]`, fixed to DH frame `link`.
    Sphere {
        /// Index in the robot file's spheres, 0-based.
        index: usize,
        /// DH frame it is fixed to, 1 … n.
        link: usize,
    },
    /// The end effector, a point.
    EndEffector,
}

/// What a part keeps clear of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Target {
    /// Workspace obstacle `i` (0-based).
    Obstacle(usize),
    /// The surface g (for link spheres only).
    Surface,
    /// Bad region `i` (0-based; for the end effector only).
    BadRegion(usize),
}

/// A (part, target) pair: one proximity factor, one monitored clearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Pair {
    /// The robot part.
    pub part: Part,
    /// What it must not touch.
    pub target: Target,
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Part::Sphere { index, link } => write!(f, "sphere {index} (link {link})"),
            Part::EndEffector => write!(f, "end effector"),
        }
    }
}

impl fmt::Display for Target {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Target::Obstacle(i) => write!(f, "obstacle {i}"),
            Target::Surface => write!(f, "surface"),
            Target::BadRegion(i) => write!(f, "bad region {i}"),
        }
    }
}

/// `sphere 2 (link 3) – obstacle 1`.
impl fmt::Display for Pair {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} – {}", self.part, self.target)
    }
}
