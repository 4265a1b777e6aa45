//! What a real joint's drive does to the commanded torque: viscous and Coulomb friction, and a torque
//! ripple (the cogging and commutation ripple of a motor, periodic in the joint angle). The paper's plant
//! has none of them; a scenario's `[disturbances.friction]` and `[disturbances.torque_ripple]` switch them
//! on (docs/scenarios.md).
//!
//! The torque that reaches the link is τ_link,i = τ_i·(1 + a_i·sin(n·q_i)) − b_i·q̇_i − c_i·tanh(q̇_i/v_s):
//! the ripple scales the commanded torque, friction opposes the joint's rate. Coulomb friction is smoothed
//! below [`JOINT_FRICTION_SMOOTHING_SPEED`] so that RK4 integrates it (a true sign jump would make the
//! acceleration discontinuous at every reversal); the smoothed friction still opposes the rate, so
//! q̇ᵀ·τ_friction ≥ 0: friction only ever takes energy out of the arm.

use nalgebra::SVector;

/// v_s of the Coulomb term's tanh(q̇/v_s), rad/s: below it the friction ramps to zero. 0.01 rad/s (0.6°/s)
/// keeps the friction's slope c/v_s (≤ 2·10² N·m·s/rad for c = 2 N·m) an order of magnitude below what an
/// explicit 1 ms RK4 step integrates stably on the PUMA's lightest joint.
pub const JOINT_FRICTION_SMOOTHING_SPEED: f64 = 0.01;

/// Friction and ripple of each joint's drive (none: [`JointLosses::NONE`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLosses<const N: usize> {
    /// b_i, N·m·s/rad (≥ 0).
    pub viscous: SVector<f64, N>,
    /// c_i, N·m (≥ 0).
    pub coulomb: SVector<f64, N>,
    /// a_i, the ripple's amplitude relative to the commanded torque (0 ≤ a_i < 1).
    pub ripple: SVector<f64, N>,
    /// n, the ripple's cycles per radian of joint angle.
    pub ripple_cycles_per_rad: f64,
}

impl<const N: usize> JointLosses<N> {
    /// No friction, no ripple: the torque reaches the links as commanded.
    pub const NONE: Self = JointLosses {
        viscous: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1])),
        coulomb: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1])),
        ripple: SVector::from_array_storage(nalgebra::ArrayStorage([[0.0; N]; 1])),
        ripple_cycles_per_rad: 0.0,
    };

    /// Whether the losses change anything.
    pub fn is_none(&self) -> bool {
        self.viscous
            .iter()
            .chain(&self.coulomb)
            .chain(&self.ripple)
            .all(|&x| x == 0.0)
    }

    /// The friction torque τ_f,i = b_i·q̇_i + c_i·tanh(q̇_i/v_s) the joints lose at rate `qd`, N·m.
    pub fn friction(&self, qd: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| {
            self.viscous[i] * qd[i]
                + self.coulomb[i] * (qd[i] / JOINT_FRICTION_SMOOTHING_SPEED).tanh()
        })
    }

    /// The torque reaching the links at state (`q`, `qd`) under the commanded `tau`: ripple, then friction.
    pub fn link_torque(
        &self,
        tau: &SVector<f64, N>,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let n = self.ripple_cycles_per_rad;
        SVector::from_fn(|i, _| tau[i] * (1.0 + self.ripple[i] * (n * q[i]).sin()))
            - self.friction(qd)
    }

    /// Why the losses are no physical ones: the first negative or non-finite value, or a ripple of 1 or
    /// more (the drive would reverse the torque).
    pub(crate) fn check(&self) -> Result<(), String> {
        for (name, values) in [("viscous", &self.viscous), ("coulomb", &self.coulomb)] {
            if let Some((i, v)) = values
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
            {
                return Err(format!(
                    "joint {} {name} friction must be finite and >= 0, got {v}",
                    i + 1
                ));
            }
        }
        if let Some((i, v)) = self
            .ripple
            .iter()
            .enumerate()
            .find(|(_, v)| !(**v >= 0.0 && **v < 1.0))
        {
            return Err(format!(
                "joint {} torque ripple must be in [0, 1), got {v}",
                i + 1
            ));
        }
        if !self.ripple_cycles_per_rad.is_finite() {
            return Err(format!(
                "torque ripple cycles must be finite, got {}",
                self.ripple_cycles_per_rad
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_opposes_the_rate_and_vanishes_at_rest() {
        let losses = JointLosses::<3> {
            viscous: SVector::from([0.1, 0.0, 0.5]),
            coulomb: SVector::from([2.0, 1.0, 0.0]),
            ..JointLosses::NONE
        };
        assert_eq!(
            losses.friction(&SVector::zeros()),
            SVector::<f64, 3>::zeros()
        );
        for rate in [-3.0, -0.02, -1e-4, 1e-4, 0.005, 2.0] {
            let qd = SVector::from([rate, -rate, 2.0 * rate]);
            let f = losses.friction(&qd);
            // The power the joints lose, q̇ᵀτ_f, is positive at any nonzero rate.
            assert!(qd.dot(&f) > 0.0, "{rate}: {f}");
        }
        // Well above v_s the Coulomb term is c·sign(q̇) to within 1e-8.
        let f = losses.friction(&SVector::from([1.0, -1.0, 1.0]));
        assert!(
            (f[0] - 2.1).abs() < 1e-8 && (f[1] + 1.0).abs() < 1e-8 && (f[2] - 0.5).abs() < 1e-12
        );
    }

    #[test]
    fn ripple_scales_the_commanded_torque() {
        let losses = JointLosses::<2> {
            ripple: SVector::from([0.05, 0.0]),
            ripple_cycles_per_rad: 3.0,
            ..JointLosses::NONE
        };
        let tau = SVector::from([10.0, -4.0]);
        let q = SVector::from([std::f64::consts::PI / 6.0, 1.0]);
        let out = losses.link_torque(&tau, &q, &SVector::zeros());
        // sin(3·π/6) = 1: the full +5 %.
        assert!((out[0] - 10.5).abs() < 1e-12 && out[1] == -4.0);
        assert!(JointLosses::<2>::NONE.is_none() && !losses.is_none());
        let bad = JointLosses::<2> {
            ripple: SVector::from([1.0, 0.0]),
            ..losses
        };
        assert!(bad.check().unwrap_err().contains("joint 1 torque ripple"));
    }
}
