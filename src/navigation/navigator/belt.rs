//! The belt distance h = d + δ + ε⊥ of §IV-B at the end effector, with its derivatives in closed form.

use nalgebra::{SVector, Vector3};

use super::{BeltDistance, NQ, Navigator};
use crate::autodiff::scalar::{Scalar, Vec3, mat_vec_const, sub_const};
use crate::surface::{CENTRE_REGULARISER, newton_foot};

impl Navigator {
    /// The belt distance h (§IV-B) at the end effector and its position: what the runtime needs before it can
    /// form F_T and pick the mode.
    pub fn belt_distance(&self, q: &SVector<f64, NQ>) -> BeltDistance {
        let p = self.arm.poses(&<[f64; NQ]>::from(*q)).end_effector.origin;
        BeltDistance {
            h: self.belt_h(&p),
            p: Vector3::from(p),
        }
    }

    /// h(p) = d(p) + δ + ε⊥ (§IV-B) with the Newton distance of `crate::surface`, and its derivatives in
    /// closed form (docs/navigation.md, "Workspace functions"), not through the unrolled iteration: with the
    /// final iterate t at the real part p₀, q_i = t + a_i², v = x/q, the second-order expansion
    /// h₀ + nᵀw + ½wᵀ∇²_x h w in w = Rᵀ(p − p₀), n = v/‖v‖, ∇²_x h = P(D⁻¹ + (t/W)uuᵀ)P/‖v‖ (P = I − nnᵀ,
    /// D = diag(q), u = v/q, W = Σa_i²v_i u_i), which is exact for dual numbers of order ≤ 2.
    pub(super) fn belt_h<T: Scalar>(&self, p: &Vec3<T>) -> T {
        let p0 = p.map(|c| c.re());
        let x = mat_vec_const(
            &self.surface_to_local,
            &sub_const(&p0, &self.surface_center),
        );
        let foot = newton_foot(&self.surface_axes, x);
        let h0 = foot.distance + self.delta + self.eps_perp;
        if T::NDERIV == 0 {
            return T::from(h0);
        }
        let t = foot.parameter;
        let a2 = self.surface_axes.map(|a| a * a);
        let q = a2.map(|a2_i| t + a2_i);
        let v = [x[0] / q[0], x[1] / q[1], x[2] / q[2]];
        let inverse_norm =
            1.0 / (v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + CENTRE_REGULARISER).sqrt();
        let n = v.map(|v_i| v_i * inverse_norm);
        // The local displacement w = Rᵀ(p − p₀): its real part is exactly 0.
        let w = mat_vec_const(&self.surface_to_local, &sub_const(p, &p0));
        let along = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
        if T::NDERIV == 1 {
            return along + h0;
        }
        let u = [v[0] / q[0], v[1] / q[1], v[2] / q[2]];
        let weight = a2[0] * v[0] * u[0] + a2[1] * v[1] * u[1] + a2[2] * v[2] * u[2];
        let z: Vec3<T> = std::array::from_fn(|i| w[i] - along * n[i]);
        let uz = z[0] * u[0] + z[1] * u[1] + z[2] * u[2];
        let quadratic =
            z[0] * z[0] / q[0] + z[1] * z[1] / q[1] + z[2] * z[2] / q[2] + uz * uz * (t / weight);
        quadratic * (0.5 * inverse_norm) + along + h0
    }
}
