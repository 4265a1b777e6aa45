//! The robot file's `[singularities]` table: the three ways det J vanishes, as geometry on the joints
//! (docs/singularities.md), checked as `codegen/model/robot.py` checks it.

use serde::Deserialize;

use super::error::{RobotError, invalid};

/// Where each singularity measure looks, by joint number 1 … n. a_j is joint j's unit axis and o_j the point
/// of joint j (the frame origin on that axis: a general joint's own frame, DH frame j−1), in the base frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingularityTable {
    /// s_w² = ‖a_i × a_j‖², signed s̃_w = (a_i × a_j)·a_k.
    pub wrist: WristSingularity,
    /// s_e = ((o_b − o_a) × (o_c − o_b))·a_k / L, L = ‖a_k × (o_b − o_a)‖ at q = 0.
    pub elbow: ElbowSingularity,
    /// s_s = (a_i × a_j)·(o_p − o_i).
    pub shoulder: ShoulderSingularity,
}

/// Two joints whose axes line up at the singularity, and the axis that signs it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WristSingularity {
    /// i, j.
    pub axes: [usize; 2],
    /// k.
    pub sign_axis: usize,
}

/// Three joints whose points become collinear, seen along a joint's axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElbowSingularity {
    /// a, b, c.
    pub points: [usize; 3],
    /// k.
    pub axis: usize,
}

/// A joint's point that enters the plane of two axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShoulderSingularity {
    /// i, j.
    pub axes: [usize; 2],
    /// p.
    pub point: usize,
}

impl SingularityTable {
    /// The anthropomorphic arm with a spherical wrist that a DH file without a table is taken to be (the
    /// PUMA-560's closed forms, docs/navigation.md): wrist axes 4, 6; elbow o₁, o₂, o₄ along z₁; shoulder
    /// (z₀ × z₁)·(o₄ − o₀).
    pub const ANTHROPOMORPHIC: SingularityTable = SingularityTable {
        wrist: WristSingularity {
            axes: [4, 6],
            sign_axis: 5,
        },
        elbow: ElbowSingularity {
            points: [2, 3, 5],
            axis: 2,
        },
        shoulder: ShoulderSingularity {
            axes: [1, 2],
            point: 5,
        },
    };

    /// Every number a joint 1 … `n`, the joints of each list different, and no measure that vanishes at
    /// every q (a sign axis among the wrist axes, the shoulder point on its first axis).
    pub(super) fn validate(&self, n: usize) -> Result<(), RobotError> {
        let joints = |key: &str, values: &[usize]| -> Result<(), RobotError> {
            let distinct = values
                .iter()
                .enumerate()
                .all(|(i, v)| !values[..i].contains(v));
            if values.iter().all(|v| (1..=n).contains(v)) && distinct {
                return Ok(());
            }
            let what = if values.len() == 1 {
                "a joint number".to_owned()
            } else {
                format!("{} different joint numbers", values.len())
            };
            let got = if values.len() == 1 {
                values[0].to_string()
            } else {
                format!("{values:?}")
            };
            Err(invalid(
                &format!("singularities.{key}"),
                format!("expected {what} 1 … {n}, got {got}"),
            ))
        };
        let (w, e, s) = (&self.wrist, &self.elbow, &self.shoulder);
        joints("wrist.axes", &w.axes)?;
        joints("wrist.sign_axis", &[w.sign_axis])?;
        joints("elbow.points", &e.points)?;
        joints("elbow.axis", &[e.axis])?;
        joints("shoulder.axes", &s.axes)?;
        joints("shoulder.point", &[s.point])?;
        if w.axes.contains(&w.sign_axis) {
            return Err(invalid(
                "singularities.wrist.sign_axis",
                format!("must be another joint than axes {:?}", w.axes),
            ));
        }
        if s.point == s.axes[0] {
            return Err(invalid(
                "singularities.shoulder.point",
                format!("must be another joint than axes[0] = {}", s.axes[0]),
            ));
        }
        Ok(())
    }
}
