//! The three modes: φ, ∇φ, the field and its derivatives of modes Φ and B (one `HyperDual<6, 1>` pass) and
//! of tracking (one `HyperDual<7, 2>` pass), φ alone in `f64`, and the γ, β and h all of
//! them stand on (module documentation of the navigator).

use nalgebra::{SVector, Vector3};

use super::factored::{navigation, sigma};
use super::{NQ, NavOutput, Navigator, TrackingOutput};
use crate::autodiff::dual::{Dual, HyperDual};
use crate::autodiff::scalar::{Scalar, Vec3, floor_at, norm2, powf, sub};
use crate::navigation::scene::Mode;

/// γ, β and h of one mode at one configuration.
#[derive(Debug, Clone, Copy)]
pub(super) struct Terms<T> {
    pub(super) gamma: T,
    pub(super) beta: T,
    /// h (m): an output of every mode, differentiated only where γ and β use it (modes B and tracking).
    pub(super) h: f64,
}

impl Navigator {
    /// Mode Φ (§III-C, §V-A): φ_Φ of eq. (4) with γ_Φ = ‖p − p_d1‖² + w_R·e_R(R_d1) and β = β₀·β_O·β_s·β_J, its
    /// gradient, the field f_Φ = −K_Φ(∇φ_Φ − F_T) of eq. (6) and (∂f_Φ/∂q)q̇ of law (8).
    ///
    /// `q`: joint angles (rad), `qd`: joint rates (rad/s), `f_t`: the dissipative term F_T
    /// ([`dissipative_force`](crate::navigation::dissipative_force)).
    pub fn approach(
        &self,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
        f_t: &SVector<f64, NQ>,
    ) -> NavOutput {
        self.field(Mode::Approach, &self.target_approach_position, q, qd, f_t)
    }

    /// Mode B (§IV-B, §V-A): φ_B of eq. (4) with γ_B = ‖p − p_d2‖² + w_h(h − δ)² + w_R·e_R(R_d2) of eq. (5) and
    /// β = β⊥·β_O·β_s·β_J, its gradient, f_B = −K_B(∇φ_B − F_T) of eq. (6) and (∂f_B/∂q)q̇ of law (8).
    pub fn surface(
        &self,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
        f_t: &SVector<f64, NQ>,
    ) -> NavOutput {
        self.field(Mode::Surface, &self.target_surface_position, q, qd, f_t)
    }

    /// Tracking (§V-B): φ_tr of eq. (9) along the reference p_d(t) (γ of eq. (5) with p_d(t) and R_tr), its
    /// gradient, φ_t, f_tr = −K_tr·g − φ_t·g/D with g = ∇φ_tr − F_T, D = sw(‖g‖², ε²) − ε²σ(φ_t)σ(‖g‖²),
    /// sw = max, σ(x) = x/(1 + |x|), and (∂f_tr/∂q)q̇ and ∂f_tr/∂t of law (10).
    ///
    /// `p_d`, `v_d`, `a_d`: the reference's position (m), velocity (m/s) and acceleration (m/s²).
    pub fn tracking(
        &self,
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
        f_t: &SVector<f64, NQ>,
        p_d: &Vector3<f64>,
        v_d: &Vector3<f64>,
        a_d: &Vector3<f64>,
    ) -> TrackingOutput {
        // Lanes of ε₁: q₁ … q₆, τ. Lanes of ε₂: along q̇, along τ.
        type X = HyperDual<7, 2>;
        let x: [X; NQ] = std::array::from_fn(|i| X::variable(q[i], i, [qd[i], 0.0]));
        let p_d: [X; 3] = std::array::from_fn(|k| {
            let mut p = X::constant(p_d[k]);
            p.eps1[NQ] = v_d[k];
            p.eps2[1] = v_d[k];
            p.eps1eps2[NQ][1] = a_d[k];
            p
        });
        let terms = self.terms(Mode::Tracking, &x, &p_d);
        let nav = navigation(
            &terms.gamma.split(),
            &terms.beta.split(),
            self.kappa.tracking,
        );
        type Inner = Dual<2>;
        let phi_t = nav.grad[NQ];
        let g: [Inner; NQ] = std::array::from_fn(|i| nav.grad[i] - f_t[i]);
        let g2 = g.iter().fold(Inner::from(0.0), |sum, &g_i| sum + g_i * g_i);
        let e2 = self.epsilon_tracking * self.epsilon_tracking;
        let d = floor_at(g2, e2) - sigma(phi_t) * e2 * sigma(g2);
        let c = phi_t / d;
        let gain = self.gain.tracking;
        let f: [Inner; NQ] = std::array::from_fn(|i| g[i] * (-gain) - c * g[i]);

        TrackingOutput {
            phi: nav.phi.re,
            grad: SVector::from_fn(|i, _| nav.grad[i].re),
            phi_t: phi_t.re,
            f: SVector::from_fn(|i, _| f[i].re),
            df_dq_qd: SVector::from_fn(|i, _| f[i].eps[0]),
            df_dt: SVector::from_fn(|i, _| f[i].eps[1]),
            h: terms.h,
        }
    }

    /// φ of `mode` at q alone (one `f64` pass): eq. (4), or eq. (9) at the reference `p_d` (m, read only in
    /// [`Mode::Tracking`]).
    pub fn phi(&self, mode: Mode, q: &SVector<f64, NQ>, p_d: &Vector3<f64>) -> f64 {
        let terms = self.terms(
            mode,
            &<[f64; NQ]>::from(*q),
            &self.target_position(mode, p_d),
        );
        let s = powf(terms.gamma, self.kappa.get(mode)) + terms.beta;
        terms.gamma * powf(s, -1.0 / self.kappa.get(mode))
    }

    /// The position target of `mode`: p_d1, p_d2 or the tracking reference.
    pub(crate) fn target_position(&self, mode: Mode, p_d: &Vector3<f64>) -> [f64; 3] {
        match mode {
            Mode::Approach => self.target_approach_position,
            Mode::Surface => self.target_surface_position,
            Mode::Tracking => (*p_d).into(),
        }
    }

    /// Modes Φ and B: one pass in `HyperDual<6, 1>` (∂/∂q_i, and along q̇).
    fn field(
        &self,
        mode: Mode,
        target: &[f64; 3],
        q: &SVector<f64, NQ>,
        qd: &SVector<f64, NQ>,
        f_t: &SVector<f64, NQ>,
    ) -> NavOutput {
        type X = HyperDual<NQ, 1>;
        let x: [X; NQ] = std::array::from_fn(|i| X::variable(q[i], i, [qd[i]]));
        let terms = self.terms(mode, &x, &target.map(X::from));
        let nav = navigation(
            &terms.gamma.split(),
            &terms.beta.split(),
            self.kappa.get(mode),
        );
        let gain = self.gain.get(mode);
        let f: [Dual<1>; NQ] = std::array::from_fn(|i| (nav.grad[i] - f_t[i]) * (-gain));
        NavOutput {
            phi: nav.phi.re,
            grad: SVector::from_fn(|i, _| nav.grad[i].re),
            f: SVector::from_fn(|i, _| f[i].re),
            df_dq_qd: SVector::from_fn(|i, _| f[i].eps[0]),
            h: terms.h,
        }
    }

    /// γ, β and h of `mode` at q with the position target `target` (docs/navigation.md, "Workspace functions"
    /// and "Distance to the goal").
    pub(super) fn terms<T: Scalar>(&self, mode: Mode, q: &[T; NQ], target: &Vec3<T>) -> Terms<T> {
        let poses = self.arm.poses(q);
        let products = self.factor_products(&poses, q);
        let e = &poses.end_effector;
        let p = e.origin;
        // e_R = ½‖R − R_d‖²_F (= 3 − tr(R_dᵀR) for rotations, but ≥ 0 in floating point and exactly 0 with
        // its gradient at R = R_d), column by column.
        let rd = &self.target_rotation.get(mode);
        let mut squares = T::zero();
        for (j, column) in [&e.x, &e.y, &e.z].into_iter().enumerate() {
            for (i, r) in column.iter().enumerate() {
                let d = *r - rd[(i, j)];
                squares += d * d;
            }
        }
        let orientation = squares * 0.5 * self.weight_orientation;
        let position = norm2(&sub(&p, target));
        let common = products.common();
        // Σ w_q,i (q_i − q*_i)² (docs/navigation.md, "Distance to the goal"); none while tracking.
        let joint = |weights: &[f64; NQ]| {
            let mut total = T::zero();
            for i in 0..NQ {
                let d = q[i] - self.joint.target[i];
                total += d * d * weights[i];
            }
            total
        };
        match mode {
            Mode::Approach => Terms {
                gamma: position + orientation + joint(&self.joint.approach),
                beta: self.beta_0(&p) * common,
                h: self.belt_h(&p.map(|c| c.re())),
            },
            Mode::Surface | Mode::Tracking => {
                let h = self.belt_h(&p);
                let normal = h - self.delta;
                let joint = if mode == Mode::Surface {
                    joint(&self.joint.surface)
                } else {
                    T::zero()
                };
                Terms {
                    gamma: position + normal * normal * self.weight_normal + orientation + joint,
                    beta: self.beta_perp(h) * common,
                    h: h.re(),
                }
            }
        }
    }
}
