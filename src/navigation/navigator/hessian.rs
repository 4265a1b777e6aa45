//! ∇²φ of each mode, for the saddle-point set P₁ of §V-B: one `Dual2Vec<f64, 6>` pass.

use nalgebra::{Const, SMatrix, SVector, U1, Vector3};
use num_dual::{Derivative, Dual2Vec};

use super::factored::{navigation, split_second};
use super::{NQ, Navigator};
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
        type X = Dual2Vec<f64, Const<NQ>>;
        let x: [X; NQ] = std::array::from_fn(|i| {
            X::new(
                q[i],
                Derivative::derivative_generic(U1, Const::<NQ>, i),
                Derivative::none(),
            )
        });
        let target = self.target_position(mode, p_d).map(X::from);
        let terms = self.terms(mode, &x, &target);
        let nav = navigation(
            &split_second(&terms.gamma),
            &split_second(&terms.beta),
            self.kappa.get(mode),
        );
        SMatrix::from_fn(|i, j| nav.grad[i.max(j)].eps.0.map_or(0.0, |row| row[i.min(j)]))
    }
}
