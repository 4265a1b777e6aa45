//! What the controller reports of each period: its [`LoggedMode`] and the [`FaultSet`] of its measurement.

/// The controller's mode during one control period (paper §V).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize),
    serde(rename_all = "kebab-case")
)]
pub enum LoggedMode {
    /// Mode Φ: approach the surface.
    Approach,
    /// Mode B: on the surface, towards p_d2.
    Surface,
    /// Tracking the reference on the surface.
    Tracking,
    /// A safe fallback (gravity compensation and damping) after an invalid measurement.
    Fault,
}

impl LoggedMode {
    /// A short name for tables, CSV files and legends.
    pub fn name(self) -> &'static str {
        match self {
            LoggedMode::Approach => "approach",
            LoggedMode::Surface => "surface",
            LoggedMode::Tracking => "tracking",
            LoggedMode::Fault => "fault",
        }
    }
}

/// The faults of one control period, a set of [`FaultSet::KINDS`] (`crate::control`, "Faults").
///
/// # Example
/// ```
/// use surfnav_core::control::FaultSet;
/// let seen = FaultSet::NON_FINITE | FaultSet::WRENCH_DROPOUT;
/// assert!(seen.contains(FaultSet::WRENCH_DROPOUT) && !seen.contains(FaultSet::OUT_OF_RANGE));
/// assert_eq!(seen.names().collect::<Vec<_>>(), ["non-finite", "wrench-dropout"]);
/// assert!(FaultSet::NONE.is_empty());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct FaultSet(u8);

impl FaultSet {
    /// No fault.
    pub const NONE: FaultSet = FaultSet(0);
    /// A measured t, q, q̇ or wrench component was NaN or infinite: the safe torque.
    pub const NON_FINITE: FaultSet = FaultSet(1);
    /// A measured q, q̇ or wrench was outside its sensor's valid range (`[sensors]` of the scenario): the
    /// safe torque.
    pub const OUT_OF_RANGE: FaultSet = FaultSet(1 << 1);
    /// The force sensor gave no sample: the controller held the last valid wrench and kept its law.
    pub const WRENCH_DROPOUT: FaultSet = FaultSet(1 << 2);
    /// The navigation function or the law was not finite at a valid measurement (the state left the
    /// domain of φ, β < 0): the safe torque.
    pub const NAVIGATION: FaultSet = FaultSet(1 << 3);
    /// An actuator delivered less than the controller asked: the plant clipped the torque at a limit below
    /// the robot file's `tau_max` (a drive's current limit).
    pub const TORQUE_LIMIT: FaultSet = FaultSet(1 << 4);
    /// Every kind with its name, in order.
    pub const KINDS: [(FaultSet, &'static str); 5] = [
        (FaultSet::NON_FINITE, "non-finite"),
        (FaultSet::OUT_OF_RANGE, "out-of-range"),
        (FaultSet::WRENCH_DROPOUT, "wrench-dropout"),
        (FaultSet::NAVIGATION, "navigation"),
        (FaultSet::TORQUE_LIMIT, "torque-limit"),
    ];

    /// Whether every kind of `other` is in the set.
    pub fn contains(self, other: FaultSet) -> bool {
        self.0 & other.0 == other.0
    }

    /// Whether the set has no fault.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The names of the kinds in the set, in the order of [`FaultSet::KINDS`].
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        FaultSet::KINDS
            .into_iter()
            .filter(move |(kind, _)| self.contains(*kind))
            .map(|(_, name)| name)
    }
}

impl FaultSet {
    /// These faults but `other`'s.
    pub(super) fn without(self, other: FaultSet) -> FaultSet {
        FaultSet(self.0 & !other.0)
    }
}

impl core::ops::BitOr for FaultSet {
    type Output = FaultSet;
    fn bitor(self, other: FaultSet) -> FaultSet {
        FaultSet(self.0 | other.0)
    }
}

impl core::ops::BitOrAssign for FaultSet {
    fn bitor_assign(&mut self, other: FaultSet) {
        self.0 |= other.0;
    }
}

/// As the list of its kinds' names (`["non-finite", "wrench-dropout"]`).
#[cfg(feature = "serde")]
impl serde::Serialize for FaultSet {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(self.names())
    }
}
