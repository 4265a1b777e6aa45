//! The fixed-size dual numbers against num-dual's, operation by operation and composed, on random parts.

use nalgebra::{Const, SMatrix, U1};
use num_dual::{Derivative, DualVec, HyperDualVec};
use proptest::prelude::*;

use super::{Dual, HyperDual};
use crate::autodiff::scalar::{Scalar, powf, tanh};

const M: usize = 3;
const N: usize = 2;
type Reference = HyperDualVec<f64, Const<M>, Const<N>>;
type ReferenceDual = DualVec<f64, Const<M>>;

fn reference(x: &HyperDual<M, N>) -> Reference {
    Reference::new(
        x.re,
        Derivative::some(SMatrix::<f64, M, 1>::from_column_slice(&x.eps1)),
        Derivative::some(SMatrix::<f64, 1, N>::from_row_slice(&x.eps2)),
        Derivative::some(SMatrix::<f64, M, N>::from_fn(|i, j| x.eps1eps2[i][j])),
    )
}

fn reference_dual(x: &Dual<M>) -> ReferenceDual {
    ReferenceDual::new(
        x.re,
        Derivative::some(SMatrix::<f64, M, 1>::from_column_slice(&x.eps)),
    )
}

/// Every part of `x` and of the reference `y` in one list, in the same order.
fn parts(x: &HyperDual<M, N>, y: &Reference) -> Vec<(f64, f64)> {
    let eps1 = y.eps1.unwrap_generic(Const::<M>, U1);
    let eps2 = y.eps2.unwrap_generic(U1, Const::<N>);
    let mixed = y.eps1eps2.unwrap_generic(Const::<M>, Const::<N>);
    let mut all = vec![(x.re, y.re)];
    all.extend((0..M).map(|i| (x.eps1[i], eps1[i])));
    all.extend((0..N).map(|j| (x.eps2[j], eps2[j])));
    all.extend(
        (0..M)
            .flat_map(|i| (0..N).map(move |j| (i, j)))
            .map(|(i, j)| (x.eps1eps2[i][j], mixed[(i, j)])),
    );
    all
}

fn assert_close(what: &str, pairs: &[(f64, f64)]) -> Result<(), TestCaseError> {
    let scale = pairs.iter().fold(1.0_f64, |m, (_, b)| m.max(b.abs()));
    for (k, (a, b)) in pairs.iter().enumerate() {
        prop_assert!(a.is_finite(), "{what}: part {k} is {a}");
        prop_assert!(
            (a - b).abs() <= 1e-13 * scale,
            "{what}: part {k}: {a} vs num-dual {b}"
        );
    }
    Ok(())
}

fn hyper(positive: bool) -> impl Strategy<Value = HyperDual<M, N>> {
    let re = if positive { 0.3..3.0 } else { -3.0..3.0 };
    (
        re,
        prop::array::uniform3(-2.0..2.0),
        prop::array::uniform2(-2.0..2.0),
        prop::array::uniform3(prop::array::uniform2(-2.0..2.0)),
    )
        .prop_map(|(re, eps1, eps2, eps1eps2)| HyperDual {
            re,
            eps1,
            eps2,
            eps1eps2,
        })
}

fn dual(positive: bool) -> impl Strategy<Value = Dual<M>> {
    let re = if positive { 0.3..3.0 } else { -3.0..3.0 };
    (re, prop::array::uniform3(-2.0..2.0)).prop_map(|(re, eps)| Dual { re, eps })
}

proptest! {
    #[test]
    fn hyper_dual_operations_match_num_dual(a in hyper(false), b in hyper(true), c in 0.2..4.0_f64) {
        let (ra, rb) = (reference(&a), reference(&b));
        let cases: [(&str, HyperDual<M, N>, Reference); 12] = [
            ("a + b", a + b, ra + rb),
            ("a − b", a - b, ra - rb),
            ("a·b", a * b, ra * rb),
            ("a/b", a / b, ra / rb),
            ("−a", -a, -ra),
            ("a + c", a + c, ra + c),
            ("a − c", a - c, ra - c),
            ("a·c", a * c, ra * c),
            ("a/c", a / c, ra / c),
            ("√b", b.sqrt(), rb.sqrt()),
            ("tanh a", tanh(a), tanh(ra)),
            ("b^2.5", powf(b, 2.5), powf(rb, 2.5)),
        ];
        for (what, x, y) in &cases {
            assert_close(what, &parts(x, y))?;
        }
        let ((s, co), (rs, rc)) = (a.sin_cos(), ra.sin_cos());
        assert_close("sin a", &parts(&s, &rs))?;
        assert_close("cos a", &parts(&co, &rc))?;
        let mut x = a;
        x *= b;
        x /= b.sqrt() + 1.0;
        x += a;
        x -= b;
        let mut y = ra;
        y *= rb;
        y /= rb.sqrt() + 1.0;
        y += ra;
        y -= rb;
        assert_close("composed", &parts(&tanh(x), &tanh(y)))?;
    }

    #[test]
    fn dual_operations_match_num_dual(a in dual(false), b in dual(true), c in 0.2..4.0_f64) {
        let (ra, rb) = (reference_dual(&a), reference_dual(&b));
        let cases: [(&str, Dual<M>, ReferenceDual); 10] = [
            ("a + b", a + b, ra + rb),
            ("a − b", a - b, ra - rb),
            ("a·b", a * b, ra * rb),
            ("a/b", a / b, ra / rb),
            ("−a", -a, -ra),
            ("a + c", a + c, ra + c),
            ("a/c", a / c, ra / c),
            ("√b", b.sqrt(), rb.sqrt()),
            ("tanh a", tanh(a), tanh(ra)),
            ("b^2.5 · sin a", powf(b, 2.5) * a.sin_cos().0, powf(rb, 2.5) * ra.sin_cos().0),
        ];
        for (what, x, y) in &cases {
            let eps = y.eps.unwrap_generic(Const::<M>, U1);
            let mut pairs = vec![(x.re, y.re)];
            pairs.extend((0..M).map(|i| (x.eps[i], eps[i])));
            assert_close(what, &pairs)?;
        }
    }
}

#[test]
fn split_gives_value_and_first_derivatives_along_eps2() {
    let x = HyperDual::<2, 1> {
        re: 1.5,
        eps1: [2.0, 3.0],
        eps2: [4.0],
        eps1eps2: [[5.0], [6.0]],
    };
    let (value, first) = x.split();
    assert_eq!(
        value,
        Dual {
            re: 1.5,
            eps: [4.0]
        }
    );
    assert_eq!(
        first,
        [
            Dual {
                re: 2.0,
                eps: [5.0]
            },
            Dual {
                re: 3.0,
                eps: [6.0]
            }
        ]
    );
    let v = HyperDual::<3, 2>::variable(0.5, 1, [0.25, -1.0]);
    assert_eq!(
        (v.eps1, v.eps2, v.eps1eps2),
        ([0.0, 1.0, 0.0], [0.25, -1.0], [[0.0; 2]; 3])
    );
}

#[test]
fn real_parts_are_those_of_f64_arithmetic() {
    let (a, b) = (
        HyperDual::<2, 1>::variable(0.1, 0, [1.0]),
        HyperDual::<2, 1>::variable(0.3, 1, [2.0]),
    );
    assert_eq!((a / b).re, 0.1 / 0.3);
    assert_eq!((a / 0.3).re, 0.1 / 0.3);
    assert_eq!((Dual::<1>::from(0.1) / Dual::from(0.3)).re, 0.1 / 0.3);
}
