//! The navigator's own dual numbers against num-dual's: the same generic formulas (`terms`, the factored
//! form, the fields) evaluated in num-dual's hyper-dual and second-order types, the independent reference,
//! give the outputs of the three modes and the Hessian. The test that compares them on the paper's scene is
//! the scenario layer's (`scenario/navigator_reference.rs`), which can build that scene.

use nalgebra::{Const, SMatrix, SVector, U1, Vector3};
use num_dual::{Derivative, Dual2Vec, DualVec, HyperDualVec};

use super::factored::{Split, navigation, sigma};
use super::{NQ, Navigator};
use crate::autodiff::scalar::floor_at;
use crate::navigation::scene::Mode;

/// (value, ∂/∂x_i) of a num-dual hyper-dual number, each with its derivatives along the lanes of ε₂.
fn split<const M: usize, const N: usize>(
    x: &HyperDualVec<f64, Const<M>, Const<N>>,
) -> Split<DualVec<f64, Const<N>>, M> {
    let first = x.eps1.unwrap_generic(Const::<M>, U1);
    let mixed = x.eps1eps2.unwrap_generic(Const::<M>, Const::<N>);
    (
        DualVec::new(x.re, Derivative::new(x.eps2.0.map(|row| row.transpose()))),
        std::array::from_fn(|i| DualVec::new(first[i], Derivative::some(mixed.row(i).transpose()))),
    )
}

/// (value, ∂/∂x_i) of a num-dual second-order number, each with its derivatives along every x_j.
fn split_second<const K: usize>(x: &Dual2Vec<f64, Const<K>>) -> Split<DualVec<f64, Const<K>>, K> {
    let first = x.v1.unwrap_generic(U1, Const::<K>);
    let second = x.v2.unwrap_generic(Const::<K>, Const::<K>);
    (
        DualVec::new(x.re, Derivative::some(first.transpose())),
        std::array::from_fn(|i| {
            DualVec::new(first[i], Derivative::some(second.row(i).transpose()))
        }),
    )
}

fn lane<const N: usize>(v: &DualVec<f64, Const<N>>, k: usize) -> f64 {
    v.eps.0.map_or(0.0, |e| e[k])
}

/// Mode Φ or B in `HyperDualVec<f64, 6, 1>`: φ, ∇φ, f, (∂f/∂q)q̇ in one list.
pub(crate) fn field(
    navigator: &Navigator,
    mode: Mode,
    q: &SVector<f64, NQ>,
    qd: &SVector<f64, NQ>,
    f_t: &SVector<f64, NQ>,
) -> Vec<f64> {
    type X = HyperDualVec<f64, Const<NQ>, Const<1>>;
    let x: [X; NQ] = std::array::from_fn(|i| {
        X::new(
            q[i],
            Derivative::derivative_generic(Const::<NQ>, U1, i),
            Derivative::some(SMatrix::from([[qd[i]]])),
            Derivative::none(),
        )
    });
    let target = navigator
        .target_position(mode, &Vector3::zeros())
        .map(X::from);
    let terms = navigator.terms(mode, &x, &target);
    let nav = navigation(
        &split(&terms.gamma),
        &split(&terms.beta),
        navigator.kappa.get(mode),
    );
    let f: [DualVec<f64, Const<1>>; NQ] =
        std::array::from_fn(|i| (nav.grad[i] - f_t[i]) * (-navigator.gain.get(mode)));
    let mut all = vec![nav.phi.re, terms.h];
    all.extend(nav.grad.iter().map(|g| g.re));
    all.extend(f.iter().map(|f| f.re));
    all.extend(f.iter().map(|f| lane(f, 0)));
    all
}

/// Tracking in `HyperDualVec<f64, 7, 2>`: φ, h, ∇φ, φ_t, f, (∂f/∂q)q̇, ∂f/∂t in one list.
pub(crate) fn tracking(
    navigator: &Navigator,
    q: &SVector<f64, NQ>,
    qd: &SVector<f64, NQ>,
    f_t: &SVector<f64, NQ>,
    [p_d, v_d, a_d]: [Vector3<f64>; 3],
) -> Vec<f64> {
    type X = HyperDualVec<f64, Const<7>, Const<2>>;
    let x: [X; NQ] = std::array::from_fn(|i| {
        X::new(
            q[i],
            Derivative::derivative_generic(Const::<7>, U1, i),
            Derivative::some(SMatrix::from([[qd[i]], [0.0]])),
            Derivative::none(),
        )
    });
    let p_d: [X; 3] = std::array::from_fn(|k| {
        let mut curvature = SMatrix::<f64, 7, 2>::zeros();
        curvature[(NQ, 1)] = a_d[k];
        X::new(
            p_d[k],
            Derivative::some(SVector::from_fn(|i, _| if i == NQ { v_d[k] } else { 0.0 })),
            Derivative::some(SMatrix::from([[0.0], [v_d[k]]])),
            Derivative::some(curvature),
        )
    });
    let terms = navigator.terms(Mode::Tracking, &x, &p_d);
    let nav = navigation(
        &split(&terms.gamma),
        &split(&terms.beta),
        navigator.kappa.tracking,
    );
    type Inner = DualVec<f64, Const<2>>;
    let phi_t = nav.grad[NQ];
    let g: [Inner; NQ] = std::array::from_fn(|i| nav.grad[i] - f_t[i]);
    let g2 = g.iter().fold(Inner::from(0.0), |sum, &g_i| sum + g_i * g_i);
    let e2 = navigator.epsilon_tracking * navigator.epsilon_tracking;
    let d = floor_at(g2, e2) - sigma(phi_t) * e2 * sigma(g2);
    let c = phi_t / d;
    let f: [Inner; NQ] = std::array::from_fn(|i| g[i] * (-navigator.gain.tracking) - c * g[i]);
    let mut all = vec![nav.phi.re, terms.h, phi_t.re];
    all.extend(nav.grad[..NQ].iter().map(|g| g.re));
    all.extend(f.iter().map(|f| f.re));
    all.extend(f.iter().map(|f| lane(f, 0)));
    all.extend(f.iter().map(|f| lane(f, 1)));
    all
}

/// ∇²φ in `Dual2Vec<f64, 6>`, row by row.
pub(crate) fn hessian(
    navigator: &Navigator,
    mode: Mode,
    q: &SVector<f64, NQ>,
    p_d: &Vector3<f64>,
) -> Vec<f64> {
    type X = Dual2Vec<f64, Const<NQ>>;
    let x: [X; NQ] = std::array::from_fn(|i| {
        X::new(
            q[i],
            Derivative::derivative_generic(U1, Const::<NQ>, i),
            Derivative::none(),
        )
    });
    let target = navigator.target_position(mode, p_d).map(X::from);
    let terms = navigator.terms(mode, &x, &target);
    let nav = navigation(
        &split_second(&terms.gamma),
        &split_second(&terms.beta),
        navigator.kappa.get(mode),
    );
    (0..NQ * NQ)
        .map(|k| lane(&nav.grad[(k / NQ).max(k % NQ)], (k / NQ).min(k % NQ)))
        .collect()
}

pub(crate) fn assert_close(what: &str, got: &[f64], reference: &[f64]) {
    assert_eq!(got.len(), reference.len());
    let scale = reference.iter().fold(1.0_f64, |m, r| m.max(r.abs()));
    for (k, (g, r)) in got.iter().zip(reference).enumerate() {
        assert!(g.is_finite(), "{what}: output {k} is {g}");
        assert!(
            (g - r).abs() <= 1e-13 * scale,
            "{what}: output {k}: {g} vs num-dual {r} (scale {scale})"
        );
    }
}
