//! ∇²φ of each mode, for the saddle-point set P₁ of §V-B: one `HyperDual<6, 6>` pass, ε₁ and ε₂ both seeded
//! by q, so that the mixed part of φ is its Hessian.

use nalgebra::{SMatrix, SVector, Vector3};

use super::factored::navigation;
use super::{NQ, Navigator};
use crate::autodiff::dual::{HyperDual, unit};
use crate::navigation::scene::Mode;

impl Navigator {
    /// The Hessian ∇²φ of `mode` (1/rad²), for the saddle-point set P₁ of §V-B
    /// ([`saddle_set_p1`](crate::navigation::saddle_set_p1)); `p_d` is the tracking reference (m), read only
    /// in [`Mode::Tracking`]. Symmetric: the lower triangle mirrored, as the generated `nav_<mode>_hessian`.
    pub fn hessian(
        &self,
        mode: Mode,
        q: &SVector<f64, NQ>,
        p_d: &Vector3<f64>,
    ) -> SMatrix<f64, NQ, NQ> {
        type X = HyperDual<NQ, NQ>;
        let x: [X; NQ] = std::array::from_fn(|i| X::variable(q[i], i, unit(i)));
        let target = self.target_position(mode, p_d).map(X::from);
        let terms = self.terms(mode, &x, &target);
        let nav = navigation(
            &terms.gamma.split(),
            &terms.beta.split(),
            self.kappa.get(mode),
        );
        SMatrix::from_fn(|i, j| nav.grad[i.max(j)].eps[i.min(j)])
    }
}
