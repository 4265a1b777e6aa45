//! φ and ∇φ in the factored form, computed in an inner dual arithmetic from γ and β split into their values
//! and first derivatives (module documentation of the navigator).

use crate::autodiff::scalar::{Scalar, abs, powf};

/// A second-order dual split into first-order duals: the value and each ∂/∂x_i, each carrying its own
/// derivatives along the second-order lanes (the directions of ε₂, or every x_j for a Hessian), as
/// [`HyperDual::split`](crate::autodiff::dual::HyperDual::split) gives them.
pub(super) type Split<I, const K: usize> = (I, [I; K]);

/// φ and ∇φ assembled from γ and β in the factored form, each an inner scalar.
#[derive(Debug, Clone, Copy)]
pub(super) struct Assembled<I, const K: usize> {
    pub(super) phi: I,
    pub(super) grad: [I; K],
}

/// φ = γ/(γ^κ + β)^(1/κ) and ∇φ = (γ^κ + β)^(−1/κ−1)·(β∇γ − (γ/κ)∇β) (eq. 4, eq. 9; the κ-th powers cancel).
///
/// `gamma` and `beta` are split into their value and K first derivatives; everything is computed in the inner
/// scalar `I`, so its lanes are the derivatives of this very form. With t = (γ^κ + β)^(−1/κ), φ = γ·t and the
/// outer power is t/(γ^κ + β): two powers in all.
pub(super) fn navigation<I: Scalar, const K: usize>(
    gamma: &Split<I, K>,
    beta: &Split<I, K>,
    kappa: f64,
) -> Assembled<I, K> {
    let ((gamma, d_gamma), (beta, d_beta)) = (gamma, beta);
    let inverse_kappa = 1.0 / kappa;
    let s = powf(*gamma, kappa) + *beta;
    let t = powf(s, -inverse_kappa);
    let outer = t / s;
    let weight_beta = *gamma * (-inverse_kappa);
    Assembled {
        phi: *gamma * t,
        grad: std::array::from_fn(|i| (d_gamma[i] * *beta + d_beta[i] * weight_beta) * outer),
    }
}

/// σ(x) = x/(1 + |x|) (§V-B).
pub(super) fn sigma<T: Scalar>(x: T) -> T {
    x / (abs(x) + 1.0)
}
