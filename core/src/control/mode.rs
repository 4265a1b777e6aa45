//! The controller's three modes (paper §V) and a value per mode.

/// The three modes of the controller (paper §V): each has its own navigation function, field and gain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Mode Φ (§III-C): approach the surface from W_ext, β_ws = β₀, target p_d1 inside the surface.
    Approach,
    /// Mode B (§IV-B): in the belt, β_ws = β⊥, target p_d2 on g′.
    Surface,
    /// Tracking (§V-B): in the belt, β_ws = β⊥, target the reference p_d(t).
    Tracking,
}

/// One value per [`Mode`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerMode<T> {
    /// Mode Φ.
    pub approach: T,
    /// Mode B.
    pub surface: T,
    /// Tracking.
    pub tracking: T,
}

impl<T: Copy> PerMode<T> {
    /// The same value for every mode.
    pub fn all(value: T) -> Self {
        PerMode {
            approach: value,
            surface: value,
            tracking: value,
        }
    }

    /// The value of `mode`.
    pub fn get(&self, mode: Mode) -> T {
        match mode {
            Mode::Approach => self.approach,
            Mode::Surface => self.surface,
            Mode::Tracking => self.tracking,
        }
    }
}
