//! What the controller does with the generated fields of modes Φ and B before law (8) uses them, and with
//! the torque after it: the speed-bounded field and the torque scaled as a whole (docs/navigation.md,
//! "Speed-bounded fields" and "Torque limits").

use nalgebra::SVector;
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::{ComplexField, RealField};

use super::laws::Dissipation;

/// P, ∇P, f₀ and (∂f₀/∂q)q̇ on the barrier.
type Barrier<const N: usize> = (f64, SVector<f64, N>, SVector<f64, N>, SVector<f64, N>);

/// The logarithmic barrier P = −ln(1 − φ) of a navigation function φ, with ∇P and the generated field and
/// its directional derivative rebuilt on it: f₀ = −K(∇P − f_t) and
///
/// (∂f₀/∂q)q̇ = −K(Ψ′ ∇²φ q̇ + Ψ″ (∇φ·q̇) ∇φ),  Ψ′ = 1/(1 − φ), Ψ″ = 1/(1 − φ)²,
///
/// from φ, ∇φ and the generated (∂f/∂q)q̇ = −K ∇²φ q̇. P has φ's critical points (Ψ is increasing), equals φ
/// to first order at the target, and is infinite where φ = 1 (on every obstacle, joint limit and singularity,
/// and the belt's edges in mode B): V = P + ½‖q̇ − f‖² is finite at any start and non-increasing, so P, hence
/// φ < 1 and β > 0, is kept from every start, not only those with V(0) < 1. Far from the target, where φ ≈ 1,
/// ∇P ≈ ∇ ln(γ^κ/β) is of order κ/√γ instead of φ's vanishing gradient. `None` where φ ≥ 1.
pub(crate) fn log_barrier<const N: usize>(
    phi: f64,
    grad: &SVector<f64, N>,
    df0: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    f_t: &SVector<f64, N>,
    gain: f64,
) -> Option<Barrier<N>> {
    let gap = 1.0 - phi;
    if gap.is_nan() || gap <= 0.0 {
        return None;
    }
    let d1 = 1.0 / gap;
    let grad_p = grad * d1;
    let f0 = (grad_p - f_t) * (-gain);
    let df0 = df0 * d1 - grad * (gain * d1 * d1 * grad.dot(qd));
    Some((-gap.ln(), grad_p, f0, df0))
}

/// The speed-bounded field f = −K·k(‖∇φ‖)·g with k(n) = (1 + (K n / v)²)^(−1/2), and its directional
/// derivative (∂f/∂q)q̇, from the generated field f₀ = −K·g and (∂f₀/∂q)q̇ = −K·∇²φ·q̇.
///
/// ‖K k ∇φ‖ < v everywhere, and k → 1 where K‖∇φ‖ ≪ v (near the target, where the field is the paper's).
/// k depends on q through ‖∇φ‖ alone, n ṅ = ∇φ·∇²φ q̇ = −∇φ·(∂f₀/∂q)q̇ / K, so that
///
/// (∂f/∂q)q̇ = k (∂f₀/∂q)q̇ + (K/v²) k³ (∇φ·(∂f₀/∂q)q̇) f₀
///
/// exactly, with no division by ‖∇φ‖. Law (8) with this f and the same −g keeps
/// V̇ = −c‖q̇ − f‖² − K k ‖g‖² + q̇·F_T/K ≤ 0. v = ∞ returns f₀ unchanged (k = 1). Returns (f, (∂f/∂q)q̇, k).
pub(crate) fn speed_bounded<const N: usize>(
    grad: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    df0: &SVector<f64, N>,
    gain: f64,
    limit: f64,
) -> (SVector<f64, N>, SVector<f64, N>, f64) {
    if !limit.is_finite() {
        return (*f0, *df0, 1.0);
    }
    let r = gain * grad.norm() / limit;
    let k = 1.0 / (1.0 + r * r).sqrt();
    let f = f0 * k;
    let df = df0 * k + f0 * (gain / (limit * limit) * k * k * k * grad.dot(df0));
    (f, df, k)
}

/// Law (8) for V = λP + ½‖q̇ − f‖² with the field's dependence on q̇ kept: f holds k·F_T(q̇), so
/// ḟ = (∂f/∂q)q̇ + k (∂F_T/∂q̇) q̈, and the paper's law, which drops the second term, lets V rise while the
/// arm decelerates in I′. With M = I − k ∂F_T/∂q̇ (symmetric, M ≥ I: −∂F_T/∂q̇ is the Hessian of the convex
/// ln cosh ‖q̇‖),
///
/// u = M⁻¹ ((∂f/∂q)q̇ − λg) − c (q̇ − f)
///
/// gives q̈ − ḟ = −λg − c M (q̇ − f), so V̇ = λq̇·F_T/K − λKk‖g‖² − c (q̇ − f)·M(q̇ − f) ≤ 0 exactly. Only
/// the terms that ḟ's q̈ multiplies are divided by M: the damping −c(q̇ − f) is the paper's, so the law's
/// stiffness at rest (which sets mode B's offset under a model error) is the paper's to within λ.
/// `dissipation` is ∂F_T/∂q̇ (`None` outside I′, where it is zero and the law is the paper's); M⁻¹ is its
/// closed form ([`Dissipation::solve`]).
pub(crate) fn law_through_dissipation<const N: usize>(
    df: &SVector<f64, N>,
    g: &SVector<f64, N>,
    s: &SVector<f64, N>,
    k: f64,
    dissipation: Option<&Dissipation<N>>,
    lambda: f64,
    c: f64,
) -> SVector<f64, N> {
    let drive = df - g * lambda;
    match dissipation {
        None => drive - s * c,
        Some(d) => d.solve(k, &drive) - s * c,
    }
}

/// τ = α·B u + (C q̇ + g + JᵀF) with the largest α ∈ [0, 1] that keeps every joint within `tau_max`: the
/// acceleration is shortened, never turned (per-joint clipping turns B u, and with it the direction the
/// law steers in). Where no α does (the rest alone beyond a joint's limit), α is the largest that keeps
/// the joints B u pushes past their limits within them, and what is still beyond is clipped. Whether the
/// torque was limited.
pub(crate) fn scale_to_limits<const N: usize>(
    bu: &SVector<f64, N>,
    rest: &SVector<f64, N>,
    tau_max: &[f64; N],
) -> (SVector<f64, N>, bool) {
    // |α a + b| ≤ L is an interval of α: intersect them all with [0, 1].
    let (mut lo, mut hi): (f64, f64) = (0.0, 1.0);
    // The fallback: the smallest upper end over the joints that exceed at α = 1.
    let mut upper: f64 = 1.0;
    for i in 0..N {
        let (a, b, limit) = (bu[i], rest[i], tau_max[i]);
        if a == 0.0 {
            if b.abs() > limit {
                lo = f64::INFINITY;
            }
            continue;
        }
        let (e1, e2) = ((-limit - b) / a, (limit - b) / a);
        let (low, high) = (e1.min(e2), e1.max(e2));
        lo = lo.max(low);
        hi = hi.min(high);
        if (a + b).abs() > limit {
            upper = upper.min(high.max(0.0));
        }
    }
    let alpha = if lo <= hi { hi } else { upper };
    let tau = SVector::<f64, N>::from_fn(|i, _| {
        let limit = tau_max[i];
        (alpha * bu[i] + rest[i]).clamp(-limit, limit)
    });
    let limited = alpha < 1.0 || (0..N).any(|i| (alpha * bu[i] + rest[i]).abs() > tau_max[i]);
    (tau, limited)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SMatrix;

    const NQ: usize = 6;
    type Vec6 = SVector<f64, NQ>;

    #[test]
    fn the_bounded_field_is_below_its_limit_and_its_derivative_matches_differences() {
        // f₀(q) = −K∇φ for φ = ½ qᵀ A q: ∇φ = A q, (∂f₀/∂q)q̇ = −K A q̇.
        let a = nalgebra::SMatrix::<f64, NQ, NQ>::from_fn(|i, j| {
            if i == j {
                2.0 + i as f64
            } else {
                0.1 * (i + j) as f64
            }
        });
        let (gain, limit) = (30.0, 1.5);
        let qd = Vec6::from([0.3, -0.2, 0.5, 0.1, -0.4, 0.2]);
        let field = |q: &Vec6| {
            let grad = a * q;
            let (f, df, _) = speed_bounded(&grad, &(-gain * grad), &(-gain * a * qd), gain, limit);
            (f, df)
        };
        for scale in [1e-3, 0.05, 1.0] {
            let q = Vec6::from([0.2, -0.1, 0.4, 0.3, -0.2, 0.1]) * scale;
            let (f, df) = field(&q);
            assert!(f.norm() < limit);
            let h = 1e-6;
            let numeric = (field(&(q + qd * h)).0 - field(&(q - qd * h)).0) / (2.0 * h);
            assert!(
                (df - numeric).norm() < 1e-6 * (1.0 + df.norm()),
                "{df} vs {numeric}"
            );
        }
        // Near the target the field is the paper's.
        let q = Vec6::repeat(1e-6);
        let (f, _) = field(&q);
        assert!((f + gain * a * q).norm() < 1e-7 * f.norm());
    }

    #[test]
    fn the_barrier_field_is_the_field_of_minus_log_one_minus_phi() {
        // φ(q) = ½ qᵀ A q < 1 near 0: P = −ln(1 − φ), ∇P = A q/(1 − φ); check (∂f₀/∂q)q̇ by differences.
        let a = nalgebra::SMatrix::<f64, NQ, NQ>::from_fn(|i, j| {
            if i == j { 1.0 + 0.3 * i as f64 } else { 0.05 }
        });
        let (gain, qd, f_t) = (
            3.0,
            Vec6::from([0.3, -0.2, 0.5, 0.1, -0.4, 0.2]),
            Vec6::repeat(0.01),
        );
        let at = |q: &Vec6| {
            let phi = 0.5 * q.dot(&(a * q));
            log_barrier(phi, &(a * q), &(-gain * a * qd), &qd, &f_t, gain).unwrap()
        };
        let q = Vec6::from([0.2, -0.1, 0.4, 0.3, -0.2, 0.1]);
        let (p, grad_p, f0, df0) = at(&q);
        let phi = 0.5 * q.dot(&(a * q));
        assert!((p + (1.0 - phi).ln()).abs() < 1e-15);
        assert!((f0 + gain * (grad_p - f_t)).norm() < 1e-14);
        let h = 1e-6;
        let numeric = (at(&(q + qd * h)).2 - at(&(q - qd * h)).2) / (2.0 * h);
        assert!(
            (df0 - numeric).norm() < 1e-7 * df0.norm(),
            "{df0} vs {numeric}"
        );
        let numeric_grad = Vec6::from_fn(|i, _| {
            let e = Vec6::from_fn(|j, _| if i == j { h } else { 0.0 });
            (at(&(q + e)).0 - at(&(q - e)).0) / (2.0 * h)
        });
        assert!((grad_p - numeric_grad).norm() < 1e-8);
        assert!(log_barrier(1.0, &q, &q, &qd, &f_t, gain).is_none());
    }

    #[test]
    fn the_closed_form_inverse_of_m_equals_a_cholesky_solve() {
        // M = I − k ∂F_T/∂q̇ solved by Cholesky on the explicit matrix, at slow (series branch), usual and
        // fast joint rates.
        let (drive, s) = (
            Vec6::from([0.4, -1.2, 0.3, 2.0, -0.7, 0.05]),
            Vec6::from([0.1, 0.2, -0.3, 0.0, 0.5, -0.1]),
        );
        for (scale, k) in [(1e-4, 1.0), (0.3, 0.7), (1.0, 1.0), (8.0, 0.2)] {
            let qd = Vec6::from([0.3, -0.2, 0.5, 0.1, -0.4, 0.2]) * scale;
            let d = Dissipation::at(&qd, 0.0, 0.01, 0.005).unwrap();
            let m = SMatrix::<f64, NQ, NQ>::identity() - d.matrix() * k;
            let expected = m.cholesky().unwrap().solve(&(drive * 1.0)) - s * 3.0;
            let u = law_through_dissipation(&drive, &Vec6::zeros(), &s, k, Some(&d), 0.1, 3.0);
            assert!(
                (u - expected).norm() < 1e-14 * expected.norm(),
                "{u} vs {expected}"
            );
        }
        assert!(Dissipation::at(&Vec6::repeat(0.1), 0.02, 0.01, 0.005).is_none());
    }

    #[test]
    fn scaling_keeps_the_direction_and_the_limits() {
        let tau_max = [10.0; NQ];
        let bu = Vec6::from([30.0, -5.0, 0.0, 2.0, 0.0, 1.0]);
        let rest = Vec6::from([1.0, 0.0, 3.0, 0.0, 0.0, 0.0]);
        let (tau, scaled) = scale_to_limits(&bu, &rest, &tau_max);
        assert!(scaled);
        assert!((tau[0] - 10.0).abs() < 1e-12);
        let alpha = (tau[0] - rest[0]) / bu[0];
        assert!((tau - (bu * alpha + rest)).norm() < 1e-12);
        let (tau, scaled) = scale_to_limits(&(bu * 0.1), &rest, &tau_max);
        assert!(!scaled);
        assert_eq!(tau, bu * 0.1 + rest);
        // Gravity beyond joint 2's limit, which B u lowers only for α ≥ 0.4 while joint 1 needs α ≤ 1/3:
        // no α fits, joint 1 is kept within its limit and joint 2 is clipped.
        let rest = Vec6::from([0.0, 12.0, 0.0, 0.0, 0.0, 0.0]);
        let (tau, scaled) = scale_to_limits(&bu, &rest, &tau_max);
        assert!(scaled);
        assert!((tau[0] - 10.0).abs() < 1e-12 && tau[1] == 10.0);
        assert!(tau.iter().zip(&tau_max).all(|(t, l)| t.abs() <= *l));
        // Where an α ≥ 0.4 fits, the largest is taken: B u brings joint 2 back within its limit.
        let bu = Vec6::from([0.0, -5.0, 0.0, 0.0, 0.0, 0.0]);
        let (tau, scaled) = scale_to_limits(&bu, &rest, &tau_max);
        assert!(!scaled);
        assert_eq!(tau, bu + rest);
    }
}
