//! The retreat of a navigation fault in contact: the safe torque's damping about a motion off the surface
//! instead of about rest (module documentation of [`crate::control`], "Faults").
//!
//! A navigation fault in modes B and tracking means the state has left φ's domain (β < 0) at the surface:
//! gravity compensation, damping and JᵀF there hold the end effector pressed where it is, inside what
//! it must leave. The retreat lets the contact go (no JᵀF, so the surface's own reaction pushes the end
//! effector out) and damps q̇ towards q̇_r, the joint rates of the end effector moving along the surface's
//! outward normal N(p) at [`RETREAT_SPEED`] without turning: J(q) q̇_r = [v_r N; 0]. Any other fault keeps
//! the safe torque of a held contact, which bridges a short sensor fault without losing the surface.

use nalgebra::{SMatrix, SVector, Vector3};

use super::controller::Controller;
use super::functions::{ControlFunctions, DynamicsView};
use super::{FaultSet, JointVector};

/// The end effector's speed along the normal while it retreats, m/s: slow enough for the damping to follow
/// (c ≥ 4/s in the shipped scenarios), fast enough to leave a bad region of a few cm in a second.
pub const RETREAT_SPEED: f64 = 0.02;

/// What the safe torque damps about and the wrench it compensates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SafeTarget<const NQ: usize> {
    /// The joint rates q̇ is damped towards (zeros: rest).
    pub(super) qd: JointVector<NQ>,
    /// The wrench of the JᵀF term (zeros: the contact let go).
    pub(super) wrench: SVector<f64, 6>,
}

impl<F: ControlFunctions<NQ, NP>, const NQ: usize, const NP: usize> Controller<F, NQ, NP> {
    /// The safe torque's target under `faults` with `dynamics` at the held state: the retreat for a
    /// navigation fault in modes B and tracking (module documentation), else rest with the held wrench.
    pub(super) fn safe_target(&self, faults: FaultSet, dynamics: &F::Dynamics) -> SafeTarget<NQ> {
        let hold = SafeTarget {
            qd: JointVector::<NQ>::zeros(),
            wrench: self.last_good_wrench,
        };
        if !faults.contains(FaultSet::NAVIGATION) {
            return hold;
        }
        let t = dynamics.t_ee();
        let p = Vector3::new(t[12], t[13], t[14]);
        let Some(normal) = self.surface.normal_at(&p) else {
            return hold;
        };
        let twist = SVector::<f64, 6>::from_iterator(
            (normal * RETREAT_SPEED).iter().copied().chain([0.0; 3]),
        );
        retreat_rates(dynamics.j(), &twist).map_or(hold, |qd| SafeTarget {
            qd,
            wrench: SVector::zeros(),
        })
    }
}

/// q̇ with J q̇ = `twist` for the geometric Jacobian `j` (column-major, rows [v; ω]): the damped least
/// squares q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ twist with λ = [`DAMPING`] (exact to O(λ²) away from a singularity, bounded
/// at one); `None` if it is not finite.
fn retreat_rates<const NQ: usize>(j: &[f64], twist: &SVector<f64, 6>) -> Option<JointVector<NQ>> {
    let j = SMatrix::<f64, 6, NQ>::from_column_slice(j);
    let jjt = j * j.transpose() + SMatrix::<f64, 6, 6>::identity() * (DAMPING * DAMPING);
    let y = jjt.cholesky()?.solve(twist);
    let qd = j.tr_mul(&y);
    qd.iter().all(|x| x.is_finite()).then_some(qd)
}

/// λ of [`retreat_rates`], m: small against the arms' Jacobians (their columns are 0.1–1 m).
const DAMPING: f64 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_retreat_rates_move_the_end_effector_along_the_twist() {
        // A well-conditioned 6×6 J: J q̇_r reproduces the twist.
        let j = SMatrix::<f64, 6, 6>::from_fn(|r, c| {
            if r == c {
                1.0 + r as f64 * 0.1
            } else {
                0.05 * (r + 2 * c) as f64
            }
        });
        let twist = SVector::<f64, 6>::from_column_slice(&[0.0, 0.0, 0.02, 0.0, 0.0, 0.0]);
        let qd = retreat_rates::<6>(j.as_slice(), &twist).unwrap();
        assert!(
            (j * qd - twist).norm() < 1e-7,
            "{}",
            (j * qd - twist).norm()
        );
        // A non-finite J gives no retreat (the caller holds).
        let mut bad = j;
        bad[(0, 0)] = f64::NAN;
        assert_eq!(retreat_rates::<6>(bad.as_slice(), &twist), None);
    }
}
