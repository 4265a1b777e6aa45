//! What the runtime computes around the navigation functions: the dissipative term F_T of eq. (6), an input of
//! every field, and the saddle-point test of the set P₁ (§V-B), which gates the start of tracking.

#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use nalgebra::{ComplexField, RealField};
use nalgebra::{SMatrix, SVector};

/// F_T of eq. (6) (§V-A): −q̇·tanh(‖q̇‖)/‖q̇‖ in I′ (h ≤ δ + ε⊥), 0 elsewhere (docs/navigation.md, "Fields and
/// laws"). At q̇ = 0 the ratio tanh(‖q̇‖)/‖q̇‖ is its limit 1, so F_T = −q̇ = 0 there.
///
/// `qd`: joint rates (rad/s); `h`: the belt distance (m); `delta`, `eps_perp`: δ and ε⊥ (m).
pub fn dissipative_force<const N: usize>(
    qd: &SVector<f64, N>,
    h: f64,
    delta: f64,
    eps_perp: f64,
) -> SVector<f64, N> {
    if h > delta + eps_perp {
        return SVector::zeros();
    }
    let speed = qd.norm();
    // tanh(x)/x rounds to 1 below x ≈ 2·10⁻⁸ and is 0/0 only at x = 0.
    let ratio = if speed > 0.0 {
        speed.tanh() / speed
    } else {
        1.0
    };
    -qd * ratio
}

/// ∂F_T/∂q̇ in I′, the Jacobian of [`dissipative_force`]: F_T = −∇Ψ(q̇) for Ψ = ln cosh ‖q̇‖, so
///
/// ∂F_T/∂q̇ = −(ψ(r) I + (ψ′(r)/r) q̇ q̇ᵀ),  ψ(r) = tanh(r)/r,  ψ′(r)/r = (r sech²r − tanh r)/r³,  r = ‖q̇‖,
///
/// symmetric and negative definite (Ψ is convex), −I at q̇ = 0; zero outside I′. Below r = 10⁻³ ψ and ψ′/r
/// are their series 1 − r²/3 and −2/3 + 8r²/15 (the closed form cancels to r³ there).
pub fn dissipative_jacobian<const N: usize>(
    qd: &SVector<f64, N>,
    h: f64,
    delta: f64,
    eps_perp: f64,
) -> SMatrix<f64, N, N> {
    Dissipation::at(qd, h, delta, eps_perp).map_or_else(SMatrix::zeros, |d| d.matrix())
}

/// [`dissipative_jacobian`] in I′ as its two scalars: ∂F_T/∂q̇ = −(ψ I + c q̇ q̇ᵀ), c = ψ′(r)/r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dissipation<const N: usize> {
    qd: SVector<f64, N>,
    psi: f64,
    c: f64,
}

impl<const N: usize> Dissipation<N> {
    /// ∂F_T/∂q̇ at `qd` in I′ (h ≤ δ + ε⊥), `None` outside it (where it is zero).
    pub fn at(qd: &SVector<f64, N>, h: f64, delta: f64, eps_perp: f64) -> Option<Self> {
        if h > delta + eps_perp {
            return None;
        }
        let r = qd.norm();
        let (psi, c) = if r < 1e-3 {
            (1.0 - r * r / 3.0, -2.0 / 3.0 + 8.0 * r * r / 15.0)
        } else {
            let t = r.tanh();
            (t / r, (r * (1.0 - t * t) - t) / (r * r * r))
        };
        Some(Dissipation { qd: *qd, psi, c })
    }

    /// The matrix −(ψ I + c q̇ q̇ᵀ).
    pub fn matrix(&self) -> SMatrix<f64, N, N> {
        -(SMatrix::identity() * self.psi + self.qd * self.qd.transpose() * self.c)
    }

    /// M⁻¹y for M = I − k ∂F_T/∂q̇ = a I + k c q̇ q̇ᵀ, a = 1 + kψ (k ≥ 0), by Sherman–Morrison:
    ///
    /// M⁻¹y = (y − (k c / (a + k c r²)) (q̇·y) q̇) / a,  a + k c r² = 1 + k sech²r > 0,
    ///
    /// since ψ + r ψ′ = (r ψ)′ = sech² r. No factorisation: M is the identity plus a rank-one term.
    pub fn solve(&self, k: f64, y: &SVector<f64, N>) -> SVector<f64, N> {
        let a = 1.0 + k * self.psi;
        let kc = k * self.c;
        let denominator = a + kc * self.qd.norm_squared();
        (y - self.qd * (kc / denominator * self.qd.dot(y))) / a
    }
}

/// The saddle-point test of §V-B at one configuration: the extreme eigenvalues of ∇²φ and the projection of
/// ∇φ on the eigenvector of the smallest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaddleTest {
    /// λ_min of ∇²φ.
    pub lambda_min: f64,
    /// λ_max of ∇²φ.
    pub lambda_max: f64,
    /// |v̂_min · ∇φ|, with v̂_min the unit eigenvector of λ_min.
    pub projection: f64,
    /// Whether the configuration is in P₁: λ_min < 0 < λ_max and |v̂_min · ∇φ| ≤ ε₁.
    pub in_p1: bool,
}

/// Whether (∇φ, ∇²φ) = (`grad`, `hessian`) is in P₁ = {λ_min < 0 < λ_max, |v̂_min · ∇φ| ≤ ε₁} (§V-B), the thin
/// set around the initial conditions that lead to saddle points; ε₁ = `eps_1`.
pub fn saddle_set_p1<const N: usize>(
    hessian: &SMatrix<f64, N, N>,
    grad: &SVector<f64, N>,
    eps_1: f64,
) -> SaddleTest {
    let (values, vectors) = symmetric_eigen(hessian);
    let (mut min, mut max) = (0, 0);
    for (k, value) in values.iter().enumerate() {
        if *value < values[min] {
            min = k;
        }
        if *value > values[max] {
            max = k;
        }
    }
    let (lambda_min, lambda_max) = (values[min], values[max]);
    let projection = vectors.column(min).dot(grad).abs();
    SaddleTest {
        lambda_min,
        lambda_max,
        projection,
        in_p1: lambda_min < 0.0 && lambda_max > 0.0 && projection <= eps_1,
    }
}

/// Eigenvalues and unit eigenvectors (columns) of the symmetric part of `a`, by cyclic Jacobi rotations
/// (Golub & Van Loan, §8.5): for any `N`, where nalgebra's `SymmetricEigen` needs the dimension's
/// type-level arithmetic that a const-generic controller cannot name. Sweeps until the off-diagonal part
/// is below 10⁻³⁰ of the norm (quadratic convergence: a handful of sweeps at N = 6), at most 50.
pub fn symmetric_eigen<const N: usize>(
    a: &SMatrix<f64, N, N>,
) -> (SVector<f64, N>, SMatrix<f64, N, N>) {
    let mut a = (a + a.transpose()) * 0.5;
    let mut v = SMatrix::<f64, N, N>::identity();
    let scale = a.norm_squared();
    for _ in 0..50 {
        let off: f64 = (0..N)
            .flat_map(|p| (0..N).filter(move |&q| q != p).map(move |q| (p, q)))
            .map(|(p, q)| a[(p, q)] * a[(p, q)])
            .sum();
        // NaN entries end the sweeps too (`off <= …` is false for NaN, so test the converse).
        if off.is_nan() || off <= 1e-30 * scale {
            break;
        }
        for p in 0..N {
            for q in p + 1..N {
                if a[(p, q)] == 0.0 {
                    continue;
                }
                // The rotation that zeroes a_pq: tan θ = t, the smaller root of t² + 2τt − 1 = 0.
                let tau = (a[(q, q)] - a[(p, p)]) / (2.0 * a[(p, q)]);
                let t = tau.signum() / (tau.abs() + (1.0 + tau * tau).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = t * c;
                for k in 0..N {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..N {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
                for k in 0..N {
                    let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                    v[(k, p)] = c * vkp - s * vkq;
                    v[(k, q)] = s * vkp + c * vkq;
                }
            }
        }
    }
    (a.diagonal(), v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::{Matrix6, Vector6};

    #[test]
    fn dissipative_force_is_the_doc_formula_in_i_prime_only() {
        let qd = Vector6::new(0.3, -1.2, 0.5, 0.0, 2.0, -0.1);
        let (delta, eps) = (0.02, 0.005);
        let inside = dissipative_force(&qd, delta + eps, delta, eps);
        assert_relative_eq!(inside.norm(), qd.norm().tanh(), epsilon = 1e-15);
        assert_relative_eq!(
            inside.dot(&qd),
            -qd.norm() * qd.norm().tanh(),
            epsilon = 1e-14
        );
        assert_eq!(
            dissipative_force(&qd, delta + eps + 1e-12, delta, eps),
            Vector6::zeros()
        );
        assert_eq!(
            dissipative_force(&Vector6::zeros(), 0.0, delta, eps),
            Vector6::zeros()
        );
        let slow = Vector6::repeat(1e-12);
        assert_eq!(dissipative_force(&slow, 0.0, delta, eps), -slow);
    }

    #[test]
    fn dissipative_jacobian_matches_differences_and_is_negative_definite() {
        let (delta, eps) = (0.02, 0.005);
        let d = 1e-6;
        // Both sides of the series' threshold, and fast.
        for scale in [1e-5, 9e-4, 1.1e-3, 0.3, 2.0] {
            let qd = Vector6::new(0.3, -1.2, 0.5, 0.0, 2.0, -0.1) * scale;
            let a = dissipative_jacobian(&qd, 0.0, delta, eps);
            let numeric = Matrix6::from_fn(|i, j| {
                let e = Vector6::from_fn(|k, _| if k == j { d * scale } else { 0.0 });
                (dissipative_force(&(qd + e), 0.0, delta, eps)[i]
                    - dissipative_force(&(qd - e), 0.0, delta, eps)[i])
                    / (2.0 * d * scale)
            });
            assert!((a - numeric).norm() < 1e-7, "{scale}: {a} vs {numeric}");
            assert_eq!(a, a.transpose());
            let eigen = a.symmetric_eigenvalues();
            assert!(eigen.iter().all(|&l| (-1.0..0.0).contains(&l)), "{eigen}");
        }
        assert_eq!(
            dissipative_jacobian(&Vector6::repeat(0.1), delta + eps + 1e-12, delta, eps),
            Matrix6::zeros()
        );
        assert_eq!(
            dissipative_jacobian(&Vector6::zeros(), 0.0, delta, eps),
            -Matrix6::identity()
        );
    }

    #[test]
    fn p1_needs_a_saddle_and_a_small_projection() {
        // A rotated diagonal: eigenvalues known, v̂_min the rotated e₂.
        let rotation = nalgebra::Rotation3::from_euler_angles(0.3, -0.2, 0.9);
        let mut q = Matrix6::identity();
        q.fixed_view_mut::<3, 3>(0, 0).copy_from(rotation.matrix());
        let hessian = q
            * Matrix6::from_diagonal(&Vector6::new(2.0, 1.0, -3.0, 0.5, 4.0, 1.5))
            * q.transpose();
        let v_min = q.column(2).into_owned();
        let tangent = q.column(0).into_owned();
        let test = saddle_set_p1(&hessian, &(tangent + v_min * 1e-4), 1e-3);
        assert_relative_eq!(test.lambda_min, -3.0, epsilon = 1e-13);
        assert_relative_eq!(test.lambda_max, 4.0, epsilon = 1e-13);
        assert_relative_eq!(test.projection, 1e-4, epsilon = 1e-13);
        assert!(test.in_p1);
        assert!(!saddle_set_p1(&hessian, &(tangent + v_min * 1e-2), 1e-3).in_p1);
        // A minimum is never in P₁.
        let minimum = hessian + Matrix6::identity() * 3.5;
        assert!(!saddle_set_p1(&minimum, &tangent, 1e-3).in_p1);
    }

    #[test]
    fn jacobi_agrees_with_nalgebra_symmetric_eigen() {
        for seed in 0..20u32 {
            let x = |i: usize, j: usize| {
                let v = f64::from(seed) * 0.37 + (i * 7 + j * 3) as f64 * 0.61;
                v.sin() * 3.0
            };
            let m = Matrix6::from_fn(|i, j| x(i.min(j), i.max(j)));
            let (values, vectors) = symmetric_eigen(&m);
            let reference = nalgebra::SymmetricEigen::new(m);
            let mut ours: Vec<f64> = values.iter().copied().collect();
            let mut theirs: Vec<f64> = reference.eigenvalues.iter().copied().collect();
            ours.sort_by(f64::total_cmp);
            theirs.sort_by(f64::total_cmp);
            for (a, b) in ours.iter().zip(&theirs) {
                assert_relative_eq!(a, b, epsilon = 1e-12 * m.norm());
            }
            // A V = V Λ with V orthonormal.
            assert_relative_eq!(
                m * vectors,
                vectors * Matrix6::from_diagonal(&values),
                epsilon = 1e-11 * m.norm()
            );
            assert_relative_eq!(
                vectors.transpose() * vectors,
                Matrix6::identity(),
                epsilon = 1e-12
            );
        }
    }
}
