//! The singularity cells of the arm's joint space: the sign patterns of its three singularity measures, which
//! no run can leave (the navigation functions' singularity factors vanish on the cells' walls).

use std::fmt;

use nalgebra::{SVector, Vector3};

use super::arm::SerialArm;
use super::generated::NQ;

/// Which of the arm's eight singularity cells a configuration is in: the signs (shoulder, elbow, wrist) of
/// the three factors of det J (docs/navigation.md, "Proximity factors"), s_s = (z₀ × z₁)·(o₄ − o₀),
/// s_e = ((o₂ − o₁) × (o₄ − o₂))·z₁ and s̃_w = (z₃ × z₅)·z₄, `true` for positive.
///
/// The singularity factors of β vanish wherever one of them does, so no run leaves its cell: a start can
/// converge only if it is in the cell of the branch at p_d2 (the left or right arm, elbow up or down, wrist
/// flipped or not). A sweep reports which starts were.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SingularityCell(pub [bool; 3]);

impl SingularityCell {
    /// The cell of `q` (rad) for `arm`: the signs of its robot file's measures (s_s, s_e, s̃_w)
    /// (docs/singularities.md), or, for a robot without them, the anthropomorphic arm's closed forms.
    pub fn of(arm: &SerialArm<NQ>, q: &SVector<f64, NQ>) -> SingularityCell {
        SingularityCell(Self::measures(arm, q).map(|m| m > 0.0))
    }

    /// The measures whose signs are the cell, (s_s, s_e, s̃_w) at `q` ([`SingularityCell::of`]).
    pub fn measures(arm: &SerialArm<NQ>, q: &SVector<f64, NQ>) -> [f64; 3] {
        if let Some(singularities) = arm.singularities() {
            let m = singularities.measures(&arm.poses(&(*q).into()));
            return [m.shoulder, m.elbow, m.wrist];
        }
        let frames = arm.frames(q);
        let o = |i: usize| frames[i - 1].translation.vector;
        let z = |i: usize| {
            if i == 0 {
                Vector3::z()
            } else {
                frames[i - 1].rotation.matrix().column(2).into_owned()
            }
        };
        let shoulder = z(0).cross(&z(1)).dot(&o(4));
        let elbow = (o(2) - o(1)).cross(&(o(4) - o(2))).dot(&z(1));
        let wrist = z(3).cross(&z(5)).dot(&z(4));
        [shoulder, elbow, wrist]
    }
}

impl fmt::Display for SingularityCell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for positive in self.0 {
            f.write_str(if positive { "+" } else { "-" })?;
        }
        Ok(())
    }
}
