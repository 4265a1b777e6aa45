//! Fixed-size forward-mode dual numbers on plain arrays: the scalars the hand-written navigation functions
//! are evaluated in (module documentation of the navigator).
//!
//! - [`Dual<N>`]: a value and N first derivatives (ε_i ε_j = 0).
//! - [`HyperDual<M, N>`]: a value, M first derivatives along ε₁, N along ε₂ and the M×N mixed second
//!   derivatives along ε₁ε₂ (ε₁² = ε₂² = 0): with ε₁ seeded by the variables and ε₂ by a direction v, its
//!   parts are f, ∇f, ∇f·v and ∇²f·v in one pass.
//!
//! Every part is always present: an operation is straight-line arithmetic on arrays, which the compiler
//! unrolls and vectorises (num-dual's types, the reference for correctness, hold each part as an `Option`
//! of a nalgebra matrix tested at every operation). Real parts are those of `f64` arithmetic: a quotient's
//! is a/b, not a·(1/b).

use core::array;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use super::scalar::Scalar;

/// A value and N first derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub re: f64,
    /// ∂/∂x_i.
    pub eps: [f64; N],
}

/// A value, M first derivatives along ε₁, N along ε₂ and the mixed second derivatives along ε₁ε₂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperDual<const M: usize, const N: usize> {
    /// The value.
    pub re: f64,
    /// Derivatives along ε₁.
    pub eps1: [f64; M],
    /// Derivatives along ε₂.
    pub eps2: [f64; N],
    /// Mixed second derivatives: row i along ε₁ lane i, column j along ε₂ lane j.
    pub eps1eps2: [[f64; N]; M],
}

/// a·x + b·y lane by lane.
#[inline(always)]
fn combine<const N: usize>(a: f64, x: &[f64; N], b: f64, y: &[f64; N]) -> [f64; N] {
    array::from_fn(|i| a * x[i] + b * y[i])
}

/// a·x lane by lane.
#[inline(always)]
fn scale<const N: usize>(a: f64, x: &[f64; N]) -> [f64; N] {
    x.map(|x_i| a * x_i)
}

/// The seed of variable `i` among N: 1 in lane `i`, 0 elsewhere.
#[inline(always)]
pub fn unit<const N: usize>(i: usize) -> [f64; N] {
    array::from_fn(|k| if k == i { 1.0 } else { 0.0 })
}

impl<const N: usize> Dual<N> {
    /// A constant: every derivative 0.
    pub const fn constant(re: f64) -> Self {
        Dual { re, eps: [0.0; N] }
    }
}

impl<const M: usize, const N: usize> HyperDual<M, N> {
    /// A constant: every derivative 0.
    pub const fn constant(re: f64) -> Self {
        HyperDual {
            re,
            eps1: [0.0; M],
            eps2: [0.0; N],
            eps1eps2: [[0.0; N]; M],
        }
    }

    /// Variable `i` of the ε₁ lanes at `re`, with the derivatives `eps2` along ε₂ (its rates along the ε₂
    /// directions) and no mixed part.
    pub fn variable(re: f64, i: usize, eps2: [f64; N]) -> Self {
        HyperDual {
            re,
            eps1: unit(i),
            eps2,
            eps1eps2: [[0.0; N]; M],
        }
    }

    /// (value, ∂/∂x_i) as first-order duals along the ε₂ lanes: the splitting of the factored form
    /// (module documentation of the navigator).
    pub fn split(&self) -> (Dual<N>, [Dual<N>; M]) {
        (
            Dual {
                re: self.re,
                eps: self.eps2,
            },
            array::from_fn(|i| Dual {
                re: self.eps1[i],
                eps: self.eps1eps2[i],
            }),
        )
    }
}

impl<const N: usize> From<f64> for Dual<N> {
    fn from(re: f64) -> Self {
        Dual::constant(re)
    }
}

impl<const M: usize, const N: usize> From<f64> for HyperDual<M, N> {
    fn from(re: f64) -> Self {
        HyperDual::constant(re)
    }
}

impl<const N: usize> Scalar for Dual<N> {
    const NDERIV: usize = 1;

    #[inline(always)]
    fn re(&self) -> f64 {
        self.re
    }

    /// f(x) = f₀ + f₁·(x − x₀).
    #[inline(always)]
    fn chain(self, f0: f64, f1: f64, _f2: f64) -> Self {
        Dual {
            re: f0,
            eps: scale(f1, &self.eps),
        }
    }
}

impl<const M: usize, const N: usize> Scalar for HyperDual<M, N> {
    const NDERIV: usize = 2;

    #[inline(always)]
    fn re(&self) -> f64 {
        self.re
    }

    /// f(x) = f₀ + f₁·(x − x₀) + ½f₂·(x − x₀)², whose ε₁ε₂ part is f₁·x₁₂ + f₂·x₁x₂.
    #[inline(always)]
    fn chain(self, f0: f64, f1: f64, f2: f64) -> Self {
        HyperDual {
            re: f0,
            eps1: scale(f1, &self.eps1),
            eps2: scale(f1, &self.eps2),
            eps1eps2: array::from_fn(|i| {
                let a = f2 * self.eps1[i];
                combine(f1, &self.eps1eps2[i], a, &self.eps2)
            }),
        }
    }
}

/// The operators of a dual type given its lane-wise +, − and (scalar) ·, its product and its quotient: the
/// assigning forms and those with an `f64` on the right follow.
macro_rules! operators {
    ([$($generics:tt)*] $t:ty) => {
        impl<$($generics)*> Neg for $t {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                self * -1.0
            }
        }
        impl<$($generics)*> Add<f64> for $t {
            type Output = Self;
            #[inline(always)]
            fn add(mut self, b: f64) -> Self {
                self.re += b;
                self
            }
        }
        impl<$($generics)*> Sub<f64> for $t {
            type Output = Self;
            #[inline(always)]
            fn sub(mut self, b: f64) -> Self {
                self.re -= b;
                self
            }
        }
        impl<$($generics)*> Div<f64> for $t {
            type Output = Self;
            /// The value a/b, the derivatives times 1/b.
            #[inline(always)]
            fn div(self, b: f64) -> Self {
                let re = self.re / b;
                let mut q = self * (1.0 / b);
                q.re = re;
                q
            }
        }
        impl<$($generics)*> AddAssign for $t {
            #[inline(always)]
            fn add_assign(&mut self, b: Self) {
                *self = *self + b;
            }
        }
        impl<$($generics)*> SubAssign for $t {
            #[inline(always)]
            fn sub_assign(&mut self, b: Self) {
                *self = *self - b;
            }
        }
        impl<$($generics)*> MulAssign for $t {
            #[inline(always)]
            fn mul_assign(&mut self, b: Self) {
                *self = *self * b;
            }
        }
        impl<$($generics)*> DivAssign for $t {
            #[inline(always)]
            fn div_assign(&mut self, b: Self) {
                *self = *self / b;
            }
        }
    };
}

operators!([const N: usize] Dual<N>);
operators!([const M: usize, const N: usize] HyperDual<M, N>);

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        Dual {
            re: self.re + b.re,
            eps: combine(1.0, &self.eps, 1.0, &b.eps),
        }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        Dual {
            re: self.re - b.re,
            eps: combine(1.0, &self.eps, -1.0, &b.eps),
        }
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, b: f64) -> Self {
        Dual {
            re: self.re * b,
            eps: scale(b, &self.eps),
        }
    }
}

#[allow(
    clippy::suspicious_arithmetic_impl,
    reason = "the derivatives of a product or quotient are sums"
)]
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    /// (ab)′ = a′b + ab′.
    #[inline(always)]
    fn mul(self, b: Self) -> Self {
        Dual {
            re: self.re * b.re,
            eps: combine(b.re, &self.eps, self.re, &b.eps),
        }
    }
}

#[allow(
    clippy::suspicious_arithmetic_impl,
    reason = "the derivatives of a product or quotient are sums"
)]
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    /// q = a/b, q′ = (a′ − q·b′)/b.
    #[inline(always)]
    fn div(self, b: Self) -> Self {
        let re = self.re / b.re;
        let inverse = 1.0 / b.re;
        Dual {
            re,
            eps: combine(inverse, &self.eps, -re * inverse, &b.eps),
        }
    }
}

impl<const M: usize, const N: usize> Add for HyperDual<M, N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        HyperDual {
            re: self.re + b.re,
            eps1: combine(1.0, &self.eps1, 1.0, &b.eps1),
            eps2: combine(1.0, &self.eps2, 1.0, &b.eps2),
            eps1eps2: array::from_fn(|i| combine(1.0, &self.eps1eps2[i], 1.0, &b.eps1eps2[i])),
        }
    }
}

impl<const M: usize, const N: usize> Sub for HyperDual<M, N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        HyperDual {
            re: self.re - b.re,
            eps1: combine(1.0, &self.eps1, -1.0, &b.eps1),
            eps2: combine(1.0, &self.eps2, -1.0, &b.eps2),
            eps1eps2: array::from_fn(|i| combine(1.0, &self.eps1eps2[i], -1.0, &b.eps1eps2[i])),
        }
    }
}

impl<const M: usize, const N: usize> Mul<f64> for HyperDual<M, N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, b: f64) -> Self {
        HyperDual {
            re: self.re * b,
            eps1: scale(b, &self.eps1),
            eps2: scale(b, &self.eps2),
            eps1eps2: self.eps1eps2.map(|row| scale(b, &row)),
        }
    }
}

#[allow(
    clippy::suspicious_arithmetic_impl,
    reason = "the derivatives of a product or quotient are sums"
)]
impl<const M: usize, const N: usize> Mul for HyperDual<M, N> {
    type Output = Self;
    /// (ab)₁₂ = a₁₂b + ab₁₂ + a₁b₂ + b₁a₂.
    #[inline(always)]
    fn mul(self, b: Self) -> Self {
        let a = self;
        HyperDual {
            re: a.re * b.re,
            eps1: combine(b.re, &a.eps1, a.re, &b.eps1),
            eps2: combine(b.re, &a.eps2, a.re, &b.eps2),
            eps1eps2: array::from_fn(|i| {
                array::from_fn(|j| {
                    b.re * a.eps1eps2[i][j]
                        + a.re * b.eps1eps2[i][j]
                        + a.eps1[i] * b.eps2[j]
                        + b.eps1[i] * a.eps2[j]
                })
            }),
        }
    }
}

#[allow(
    clippy::suspicious_arithmetic_impl,
    reason = "the derivatives of a product or quotient are sums"
)]
impl<const M: usize, const N: usize> Div for HyperDual<M, N> {
    type Output = Self;
    /// q = a/b from a = q·b: q₁ = (a₁ − q·b₁)/b, q₂ = (a₂ − q·b₂)/b, q₁₂ = (a₁₂ − q₁b₂ − b₁q₂ − q·b₁₂)/b.
    #[inline(always)]
    fn div(self, b: Self) -> Self {
        let a = self;
        let re = a.re / b.re;
        let inverse = 1.0 / b.re;
        let eps1 = combine(inverse, &a.eps1, -re * inverse, &b.eps1);
        let eps2 = combine(inverse, &a.eps2, -re * inverse, &b.eps2);
        HyperDual {
            re,
            eps1,
            eps2,
            eps1eps2: array::from_fn(|i| {
                array::from_fn(|j| {
                    (a.eps1eps2[i][j]
                        - eps1[i] * b.eps2[j]
                        - b.eps1[i] * eps2[j]
                        - re * b.eps1eps2[i][j])
                        * inverse
                })
            }),
        }
    }
}

#[cfg(test)]
mod tests;
