//! The scalar the navigation functions are written in: `f64`, or a forward-mode dual number whose derivative
//! parts carry the gradients, Hessian-vector products and time derivatives that the control laws need. One
//! implementation of every formula serves all of them.
//!
//! The navigator evaluates them in the fixed-size dual numbers of [`dual`](super::dual); in the tests, the
//! dual numbers of num-dual are [`Scalar`]s too, the independent reference those are checked against.
//!
//! The functions beyond the four operations are applied by their first two derivatives at the real part
//! ([`Scalar::chain`]), so each has one formula for every scalar:
//! - [`tanh`]: tanh(x) with derivative 1 − tanh²(x), CasADi's rule, exactly 1 with derivative 0 once tanh
//!   rounds to 1 (num-dual's is sinh/cosh, which is ∞/∞ = NaN beyond |x| ≈ 710, where an obstacle far away,
//!   a large clearance over a small scale, puts its factor);
//! - [`powf`]: finite with its derivatives at x = 0 for n ≥ 2 (num-dual's forms x^(n−3)·x³, which is
//!   ∞·0 = NaN at x = 0 for n < 3, and γ = 0 at the target);
//! - [`floor_at`] and [`abs`]: branches on the real part, as CasADi differentiates fmax and fabs almost
//!   everywhere.

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A real scalar or a forward-mode dual number over `f64` with derivatives up to second order.
pub trait Scalar:
    Copy
    + Debug
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// The highest order of the derivatives carried: 0 for `f64`.
    const NDERIV: usize;

    /// The real part.
    fn re(&self) -> f64;

    /// f(x) from f and its first two derivatives at the real part x₀: f₀ + f₁·d + ½f₂·d² with d = x − x₀,
    /// exact for dual numbers of order ≤ 2 (d³ = 0). For `f64` only f₀ is used, so an infinite derivative
    /// at x₀ (pow at 0) does not turn the value into NaN.
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self;

    /// 0.
    #[inline(always)]
    fn zero() -> Self {
        Self::from(0.0)
    }

    /// 1.
    #[inline(always)]
    fn one() -> Self {
        Self::from(1.0)
    }

    /// √x, with √′ = 1/(2√x) and √″ = −√′/(2x).
    #[inline(always)]
    fn sqrt(self) -> Self {
        let x0 = self.re();
        let f0 = x0.sqrt();
        let f1 = 0.5 / f0;
        self.chain(f0, f1, -0.5 * f1 / x0)
    }

    /// (sin x, cos x).
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = self.re().sin_cos();
        (self.chain(s, c, -s), self.chain(c, -s, -c))
    }
}

/// The real scalar: the value only.
impl Scalar for f64 {
    const NDERIV: usize = 0;

    #[inline(always)]
    fn re(&self) -> f64 {
        *self
    }

    #[inline(always)]
    fn chain(self, f0: f64, _f1: f64, _f2: f64) -> Self {
        f0
    }

    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }

    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
}

/// num-dual's dual numbers over `f64` (a test-only dependency): the independent reference the tests evaluate
/// the same formulas in, with num-dual's own sqrt and sin_cos.
#[cfg(test)]
mod num_dual_reference {
    use nalgebra::Const;
    use num_dual::{Dual, Dual2Vec, DualNum, DualVec, HyperDualVec};

    use super::Scalar;

    macro_rules! scalar_by_num_dual {
        () => {
            const NDERIV: usize = <Self as DualNum>::NDERIV;

            fn re(&self) -> f64 {
                num_dual::DualStruct::re(self)
            }

            fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
                const {
                    assert!(
                        <Self as DualNum>::NDERIV <= 2,
                        "chain() is exact up to second derivatives"
                    )
                };
                let d = self - Scalar::re(&self);
                match <Self as DualNum>::NDERIV {
                    1 => d * f1 + f0,
                    _ => d * (d * (0.5 * f2) + f1) + f0,
                }
            }

            fn sqrt(self) -> Self {
                DualNum::sqrt(&self)
            }

            fn sin_cos(self) -> (Self, Self) {
                DualNum::sin_cos(&self)
            }
        };
    }

    impl<T> Scalar for Dual<T>
    where
        Self: DualNum<Primitive = f64> + Copy,
    {
        scalar_by_num_dual!();
    }

    impl<T: nalgebra::Scalar, const N: usize> Scalar for DualVec<T, Const<N>>
    where
        Self: DualNum<Primitive = f64> + Copy,
    {
        scalar_by_num_dual!();
    }

    impl<T: nalgebra::Scalar, const N: usize> Scalar for Dual2Vec<T, Const<N>>
    where
        Self: DualNum<Primitive = f64> + Copy,
    {
        scalar_by_num_dual!();
    }

    impl<T: nalgebra::Scalar, const M: usize, const N: usize> Scalar
        for HyperDualVec<T, Const<M>, Const<N>>
    where
        Self: DualNum<Primitive = f64> + Copy,
    {
        scalar_by_num_dual!();
    }
}

/// A 3-vector of scalars.
pub type Vec3<T> = [T; 3];

/// tanh(x), with tanh′ = 1 − tanh² and tanh″ = −2·tanh·tanh′.
#[inline(always)]
pub(crate) fn tanh<T: Scalar>(x: T) -> T {
    let f0 = x.re().tanh();
    let f1 = 1.0 - f0 * f0;
    x.chain(f0, f1, -2.0 * f0 * f1)
}

/// xⁿ for x ≥ 0 and a real n > 0, finite with its derivatives at x = 0 for n ≥ 2 (0ⁿ = 0).
#[inline(always)]
pub(crate) fn powf<T: Scalar>(x: T, n: f64) -> T {
    let x0 = x.re();
    if T::NDERIV == 0 {
        return T::from(x0.powf(n));
    }
    let f1 = n * x0.powf(n - 1.0);
    let f2 = if T::NDERIV == 2 {
        n * (n - 1.0) * x0.powf(n - 2.0)
    } else {
        0.0
    };
    x.chain(x0.powf(n), f1, f2)
}

/// max(x, floor) with the floor a constant: `x` where its real part is ≥ floor, the constant floor elsewhere
/// (so a NaN real part gives the floor, as f64::max).
#[inline(always)]
pub(crate) fn floor_at<T: Scalar>(x: T, floor: f64) -> T {
    if x.re() >= floor { x } else { T::from(floor) }
}

/// |x|: `x` where its real part is ≥ 0, −x elsewhere.
#[inline(always)]
pub(crate) fn abs<T: Scalar>(x: T) -> T {
    if x.re() >= 0.0 { x } else { -x }
}

/// a · b.
#[inline(always)]
pub(crate) fn dot<T: Scalar>(a: &Vec3<T>, b: &Vec3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a × b.
#[inline(always)]
pub(crate) fn cross<T: Scalar>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a − b.
#[inline(always)]
pub(crate) fn sub<T: Scalar>(a: &Vec3<T>, b: &Vec3<T>) -> Vec3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// a − b with b constant.
#[inline(always)]
pub(crate) fn sub_const<T: Scalar>(a: &Vec3<T>, b: &[f64; 3]) -> Vec3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// ‖a‖².
#[inline(always)]
pub(crate) fn norm2<T: Scalar>(a: &Vec3<T>) -> T {
    dot(a, a)
}

/// m·v with m constant, given by its rows.
#[inline(always)]
pub(crate) fn mat_vec_const<T: Scalar>(rows: &[[f64; 3]; 3], v: &Vec3<T>) -> Vec3<T> {
    rows.map(|row| v[0] * row[0] + v[1] * row[1] + v[2] * row[2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Const, SVector};
    use num_dual::{Derivative, Dual64, DualVec};

    type Hyper = DualVec<DualVec<f64, Const<1>>, Const<1>>;

    /// x as a second-order dual: value, first derivative 1 in both levels, so the mixed part is f″(x).
    fn second_order(x: f64) -> Hyper {
        let inner = DualVec::new(x, Derivative::some(SVector::from([1.0])));
        DualVec::new(
            inner,
            Derivative::some(SVector::from([DualVec::from_re(1.0)])),
        )
    }

    fn parts(y: Hyper) -> [f64; 3] {
        let inner_eps = y.re.eps.unwrap_generic(Const::<1>, Const::<1>)[0];
        let outer = y.eps.unwrap_generic(Const::<1>, Const::<1>)[0];
        [
            y.re.re,
            inner_eps,
            outer.eps.unwrap_generic(Const::<1>, Const::<1>)[0],
        ]
    }

    #[test]
    fn tanh_derivatives_match_closed_forms_and_saturate() {
        for x in [-3.0, -0.4, 0.0, 1e-9, 0.7, 5.0] {
            let [f0, f1, f2] = parts(tanh(second_order(x)));
            let sech2 = 1.0 / x.cosh().powi(2);
            assert!((f0 - x.tanh()).abs() < 1e-16);
            assert!((f1 - sech2).abs() < 1e-15, "{x}: {f1} vs {sech2}");
            assert!((f2 + 2.0 * x.tanh() * sech2).abs() < 1e-15);
        }
        // num-dual's own tanh is sinh/cosh = ∞/∞ here.
        let [f0, f1, f2] = parts(tanh(second_order(1000.0)));
        assert_eq!([f0, f1, f2], [1.0, 0.0, 0.0]);
        assert_eq!(tanh(Dual64::new(-800.0, 1.0)).eps, 0.0);
    }

    #[test]
    fn powf_is_finite_at_zero_and_matches_elsewhere() {
        let [f0, f1, f2] = parts(powf(second_order(0.0), 2.5));
        assert_eq!([f0, f1, f2], [0.0, 0.0, 0.0]);
        let [f0, f1, f2] = parts(powf(second_order(0.0), 2.0));
        assert_eq!([f0, f1, f2], [0.0, 0.0, 2.0]);
        let x = 0.37_f64;
        let [f0, f1, f2] = parts(powf(second_order(x), 3.7));
        assert!((f0 - x.powf(3.7)).abs() < 1e-16);
        assert!((f1 - 3.7 * x.powf(2.7)).abs() < 1e-15);
        assert!((f2 - 3.7 * 2.7 * x.powf(1.7)).abs() < 1e-14);
        assert_eq!(powf(0.0_f64, 0.5), 0.0);
    }

    #[test]
    fn branches_follow_the_real_part() {
        assert_eq!(floor_at(f64::NAN, -1.0), -1.0);
        assert_eq!(floor_at(Dual64::new(-2.0, 3.0), -1.0).eps, 0.0);
        assert_eq!(floor_at(Dual64::new(0.5, 3.0), -1.0).eps, 3.0);
        assert_eq!(abs(Dual64::new(-2.0, 3.0)).eps, -3.0);
        assert_eq!(abs(Dual64::new(2.0, 3.0)).eps, 3.0);
    }
}
