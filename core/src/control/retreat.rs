//! The retreat of a navigation fault: the safe torque's damping about a motion out of what was violated
//! instead of about rest (module documentation of [`crate::control`], "Faults"; docs/navigation.md, "The
//! real loop"). Whatever brought the state there (a delay, saturation, a fault), a navigation fault means
//! it has left φ's domain: some factor β < 0. Held still, the arm stays inside what it must leave.
//!
//! Which factors are negative is read off the generated `nav_factors` at the held angles:
//! - a link in an obstacle or in the surface, a joint beyond its limit, a singular wall crossed or the
//!   workspace left: q̇ is damped towards q̇_r = v_q ∇_q β/‖∇_q β‖, up the gradient of the sum of the
//!   violated families' products (central differences of `nav_factors`), at [`RETREAT_JOINT_SPEED`]: the
//!   fastest way back into the domain in joint space, in any mode;
//! - otherwise (the end effector in a bad region or outside the belt; in mode Φ too, where the switching
//!   may have handed a lifted end effector back), the contact is let go (no JᵀF, so the surface's own
//!   reaction pushes the end effector out) and q̇ is damped towards the rates of the end effector moving
//!   along the surface's outward normal N(p) at [`RETREAT_SPEED`] without turning: J(q) q̇_r = [v_r N; 0].
//!
//! Any other fault keeps the safe torque of a held contact, which bridges a short sensor fault without
//! losing the surface; the held wrench's force is at most F^d (`held_wrench`).

use nalgebra::{SMatrix, SVector, Vector3};

use super::controller::Controller;
use super::functions::{ControlFunctions, DynamicsView, GeneratedRobot, NavFactors};
use super::{FaultSet, JointVector, Mode};

/// The end effector's speed along the normal while it retreats, m/s: slow enough for the damping to follow
/// (c ≥ 4/s in the shipped scenarios), fast enough to leave a bad region of a few cm in a second.
pub const RETREAT_SPEED: f64 = 0.02;

/// The joint speed of the retreat up a violated factor's gradient, rad/s: about 2–5 cm/s at the tool of
/// the shipped arms, well within every qd_max.
pub const RETREAT_JOINT_SPEED: f64 = 0.1;

/// What the safe torque damps about and the wrench it compensates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SafeTarget<const NQ: usize> {
    /// The joint rates q̇ is damped towards (zeros: rest).
    pub(super) qd: JointVector<NQ>,
    /// The wrench of the JᵀF term (zeros: the contact let go).
    pub(super) wrench: SVector<f64, 6>,
}

impl<F: ControlFunctions<NQ, NP>, const NQ: usize, const NP: usize> Controller<F, NQ, NP> {
    /// The safe torque's target under `faults` with `dynamics` at the held angles `q`: for a navigation
    /// fault the retreat (module documentation), else rest with the held wrench.
    pub(super) fn safe_target(
        &self,
        faults: FaultSet,
        q: &JointVector<NQ>,
        dynamics: &F::Dynamics,
    ) -> SafeTarget<NQ> {
        let hold = SafeTarget {
            qd: JointVector::<NQ>::zeros(),
            wrench: self.held_wrench(),
        };
        if !faults.contains(FaultSet::NAVIGATION) {
            return hold;
        }
        let q: [f64; NQ] = (*q).into();
        let factors = |q: &[f64; NQ]| {
            families(
                &<F::Robot as GeneratedRobot<NQ, NP>>::nav_factors(q, &self.params),
                self.mode,
            )
        };
        let violated = factors(&q).map(|b| b <= 0.0);
        if violated.iter().any(|v| *v) {
            // Up the gradient of the violated families' sum, the same families at every difference.
            let value = |q: &[f64; NQ]| {
                factors(q)
                    .iter()
                    .zip(violated)
                    .filter(|(_, v)| *v)
                    .map(|(b, _)| b)
                    .sum::<f64>()
            };
            return gradient_rates(&q, value).map_or(hold, |qd| SafeTarget {
                qd,
                wrench: SVector::zeros(),
            });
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

    /// The wrench a held contact compensates: the last valid one, scaled down to a force of at most the
    /// task's F^d. Held as read, a reading near the sensor's range (an impact's peak, the last before
    /// the wrench went out of range) would press the end effector in with that force for as long as the
    /// fault lasts, and keep the reading out of range: a fault that sustains itself.
    fn held_wrench(&self) -> SVector<f64, 6> {
        let wrench = self.last_good_wrench;
        let desired = self.status.desired_force;
        let limit = if desired.is_finite() && desired > 0.0 {
            desired
        } else {
            self.force
        };
        let force = wrench.fixed_rows::<3>(0).norm();
        if force > limit && limit >= 0.0 {
            wrench * (limit / force)
        } else {
            wrench
        }
    }
}

/// The factor families the joint-space retreat climbs, at `f`: obstacles, surface, joint limits,
/// singularities, and the workspace β₀ in mode Φ (1 elsewhere: not a wall there). A bad region or the belt
/// (the end effector's own factors in contact) are left to the lift along the normal, which takes the end
/// effector out of both: out of the ball, then back into the belt by the law.
fn families(f: &NavFactors, mode: Mode) -> [f64; 5] {
    let workspace = if mode == Mode::Approach {
        f.beta_0
    } else {
        1.0
    };
    [
        f.beta_obstacles,
        f.beta_surface,
        f.beta_joint_limits,
        f.beta_singular,
        workspace,
    ]
}

/// q̇_r = [`RETREAT_JOINT_SPEED`]·∇β/‖∇β‖ for `value` = β(q), its gradient by central differences of step
/// [`GRADIENT_STEP`]; `None` if it is not finite or vanishes.
fn gradient_rates<const NQ: usize>(
    q: &[f64; NQ],
    value: impl Fn(&[f64; NQ]) -> f64,
) -> Option<JointVector<NQ>> {
    let mut gradient = JointVector::<NQ>::zeros();
    for i in 0..NQ {
        let (mut plus, mut minus) = (*q, *q);
        plus[i] += GRADIENT_STEP;
        minus[i] -= GRADIENT_STEP;
        gradient[i] = (value(&plus) - value(&minus)) / (2.0 * GRADIENT_STEP);
    }
    let norm = gradient.norm();
    (norm.is_finite() && norm > 0.0).then(|| gradient * (RETREAT_JOINT_SPEED / norm))
}

/// The step of [`gradient_rates`]' differences, rad: the factors are smooth on this scale (their scales
/// are centimetres and tenths of a radian), and it is far above rounding.
const GRADIENT_STEP: f64 = 1e-6;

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
    fn the_gradient_retreat_climbs_the_violated_factor_at_its_speed() {
        // β(q) = tanh(a·q − 1) with a of mixed signs, inside (β < 0) at q = 0: q̇_r ∥ ∇β = sech²(a·q − 1)·a.
        let a = [0.3, -0.2, 0.5, 0.0, 0.1, -0.4];
        let beta = |q: &[f64; 6]| (q.iter().zip(a).map(|(x, w)| x * w).sum::<f64>() - 1.0).tanh();
        let qd = gradient_rates(&[0.0; 6], beta).unwrap();
        let direction = JointVector::<6>::from(a).normalize();
        assert!((qd.norm() - RETREAT_JOINT_SPEED).abs() < 1e-12);
        assert!((qd.normalize() - direction).norm() < 1e-8, "{qd}");
        // A flat or non-finite β gives no retreat (the caller holds).
        assert_eq!(gradient_rates(&[0.0; 6], |_| -0.5), None);
        assert_eq!(gradient_rates(&[0.0; 6], |_| f64::NAN), None);
    }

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
