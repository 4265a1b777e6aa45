//! CasADi's scalar operations: their names on a tape, their arity, their value, and the Rust that computes it.
//!
//! Each operation's value ([`Op::eval`]) and its Rust ([`Op::rust`]) sit side by side so that one can be read
//! against the other and against CasADi's definition (`casadi/core/calculus.hpp`, the `fcn` of each
//! `UnaryOperation`/`BinaryOperation`, as shipped with CasADi 3.8.2). The points where C and Rust differ:
//!
//! - `sign(x)` is `x < 0 ? -1 : x > 0 ? 1 : x`: 0 at ±0 (keeping the zero's sign) and NaN at NaN, unlike
//!   `f64::signum`, which gives ±1 at ±0.
//! - Comparisons and logic give 1.0 or 0.0; a value is "true" when it is not zero, so NaN is true (`!NaN` is 0).
//! - `if_else_zero(c, x)` is `c == 0 ? 0 : x`: when `c == 0` the result is 0 even if `x` is NaN or infinite.
//! - `fmin`/`fmax` return the other argument when one is NaN, as C does; so do `f64::min`/`f64::max`.
//! - `fmod` is Rust's `%` on `f64`, which is C's `fmod` (exact, with the sign of the dividend).
//! - `atan2(x, y)` takes CasADi's argument order, which is C's: `atan2(y_coordinate, x_coordinate)`.
//! - `erf` has no stable `f64` method, so the generated code takes it from `libm` with or without `std`.
//!
//! [`Op::eval`] uses `libm` for every transcendental function, not the host's C library, so that constant
//! folding, and hence the rendered code, is the same on every machine.

/// Defines [`Op`] and its name and arity tables from one list, so that the three cannot drift apart.
macro_rules! ops {
    ($($variant:ident = $name:literal, $arity:literal;)*) => {
        /// A scalar operation of a CasADi `SX` tape (`OP_INPUT`, `OP_OUTPUT` and `OP_CONST` are not operations
        /// but the tape's data movement, see [`crate::tape::Instr`]).
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Op {
            $(
                #[doc = concat!("`", $name, "`")]
                $variant,
            )*
        }

        impl Op {
            /// Every operation the renderer supports.
            pub const ALL: &[Op] = &[$(Op::$variant,)*];

            /// CasADi's name of the operation, as written on a tape (`"OP_MUL"`).
            #[must_use]
            pub fn name(self) -> &'static str {
                match self { $(Op::$variant => $name,)* }
            }

            /// The number of operands: 1 or 2.
            #[must_use]
            pub fn arity(self) -> usize {
                match self { $(Op::$variant => $arity,)* }
            }

            /// The operation of a tape's op name, or `None` for a name the renderer does not know.
            #[must_use]
            pub fn from_name(name: &str) -> Option<Op> {
                match name { $($name => Some(Op::$variant),)* _ => None }
            }
        }
    };
}

ops! {
    Assign = "OP_ASSIGN", 1;
    Add = "OP_ADD", 2;
    Sub = "OP_SUB", 2;
    Mul = "OP_MUL", 2;
    Div = "OP_DIV", 2;
    Neg = "OP_NEG", 1;
    Exp = "OP_EXP", 1;
    Log = "OP_LOG", 1;
    Pow = "OP_POW", 2;
    ConstPow = "OP_CONSTPOW", 2;
    Sqrt = "OP_SQRT", 1;
    Sq = "OP_SQ", 1;
    Twice = "OP_TWICE", 1;
    Sin = "OP_SIN", 1;
    Cos = "OP_COS", 1;
    Tan = "OP_TAN", 1;
    Asin = "OP_ASIN", 1;
    Acos = "OP_ACOS", 1;
    Atan = "OP_ATAN", 1;
    Lt = "OP_LT", 2;
    Le = "OP_LE", 2;
    Eq = "OP_EQ", 2;
    Ne = "OP_NE", 2;
    Not = "OP_NOT", 1;
    And = "OP_AND", 2;
    Or = "OP_OR", 2;
    Floor = "OP_FLOOR", 1;
    Ceil = "OP_CEIL", 1;
    Fmod = "OP_FMOD", 2;
    Fabs = "OP_FABS", 1;
    Sign = "OP_SIGN", 1;
    Copysign = "OP_COPYSIGN", 2;
    IfElseZero = "OP_IF_ELSE_ZERO", 2;
    Erf = "OP_ERF", 1;
    Fmin = "OP_FMIN", 2;
    Fmax = "OP_FMAX", 2;
    Inv = "OP_INV", 1;
    Sinh = "OP_SINH", 1;
    Cosh = "OP_COSH", 1;
    Tanh = "OP_TANH", 1;
    Asinh = "OP_ASINH", 1;
    Acosh = "OP_ACOSH", 1;
    Atanh = "OP_ATANH", 1;
    Atan2 = "OP_ATAN2", 2;
    Hypot = "OP_HYPOT", 2;
    Log1p = "OP_LOG1P", 1;
    Expm1 = "OP_EXPM1", 1;
}

/// C's `bool` → `double` conversion.
fn truth(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// CasADi's `sign`: -1, 1, or `x` itself at ±0 and NaN.
#[must_use]
pub fn sign(x: f64) -> f64 {
    if x < 0.0 {
        -1.0
    } else if x > 0.0 {
        1.0
    } else {
        x
    }
}

/// Wraps a negative literal in parentheses, so that an operand can stand beside any binary operator.
fn paren(operand: &str) -> String {
    if operand.starts_with('-') {
        format!("({operand})")
    } else {
        operand.to_owned()
    }
}

impl Op {
    /// The value of the operation at `x` (and `y` for a binary one; a unary one ignores `y`), with the
    /// semantics of CasADi's `casadi_math<double>::fun`.
    #[must_use]
    pub fn eval(self, x: f64, y: f64) -> f64 {
        match self {
            Op::Assign => x,
            Op::Add => x + y,
            Op::Sub => x - y,
            Op::Mul => x * y,
            Op::Div => x / y,
            Op::Neg => -x,
            Op::Exp => libm::exp(x),
            Op::Log => libm::log(x),
            Op::Pow | Op::ConstPow => libm::pow(x, y),
            Op::Sqrt => libm::sqrt(x),
            Op::Sq => x * x,
            Op::Twice => 2.0 * x,
            Op::Sin => libm::sin(x),
            Op::Cos => libm::cos(x),
            Op::Tan => libm::tan(x),
            Op::Asin => libm::asin(x),
            Op::Acos => libm::acos(x),
            Op::Atan => libm::atan(x),
            Op::Lt => truth(x < y),
            Op::Le => truth(x <= y),
            Op::Eq => truth(x == y),
            Op::Ne => truth(x != y),
            Op::Not => truth(x == 0.0),
            Op::And => truth(x != 0.0 && y != 0.0),
            Op::Or => truth(x != 0.0 || y != 0.0),
            Op::Floor => libm::floor(x),
            Op::Ceil => libm::ceil(x),
            Op::Fmod => x % y,
            Op::Fabs => x.abs(),
            Op::Sign => sign(x),
            Op::Copysign => x.copysign(y),
            Op::IfElseZero => {
                if x == 0.0 {
                    0.0
                } else {
                    y
                }
            }
            Op::Erf => libm::erf(x),
            Op::Fmin => x.min(y),
            Op::Fmax => x.max(y),
            Op::Inv => 1.0 / x,
            Op::Sinh => libm::sinh(x),
            Op::Cosh => libm::cosh(x),
            Op::Tanh => libm::tanh(x),
            Op::Asinh => libm::asinh(x),
            Op::Acosh => libm::acosh(x),
            Op::Atanh => libm::atanh(x),
            Op::Atan2 => libm::atan2(x, y),
            Op::Hypot => libm::hypot(x, y),
            Op::Log1p => libm::log1p(x),
            Op::Expm1 => libm::expm1(x),
        }
    }

    /// The function of the generated crate's `math` module that computes this operation, if it takes one.
    #[must_use]
    pub fn math_fn(self) -> Option<MathFn> {
        Some(match self {
            Op::Exp => MathFn::Exp,
            Op::Log => MathFn::Log,
            Op::Pow | Op::ConstPow => MathFn::Pow,
            Op::Sqrt => MathFn::Sqrt,
            Op::Sin => MathFn::Sin,
            Op::Cos => MathFn::Cos,
            Op::Tan => MathFn::Tan,
            Op::Asin => MathFn::Asin,
            Op::Acos => MathFn::Acos,
            Op::Atan => MathFn::Atan,
            Op::Floor => MathFn::Floor,
            Op::Ceil => MathFn::Ceil,
            Op::Fabs => MathFn::Fabs,
            Op::Sign => MathFn::Sign,
            Op::Copysign => MathFn::Copysign,
            Op::Erf => MathFn::Erf,
            Op::Fmin => MathFn::Fmin,
            Op::Fmax => MathFn::Fmax,
            Op::Sinh => MathFn::Sinh,
            Op::Cosh => MathFn::Cosh,
            Op::Tanh => MathFn::Tanh,
            Op::Asinh => MathFn::Asinh,
            Op::Acosh => MathFn::Acosh,
            Op::Atanh => MathFn::Atanh,
            Op::Atan2 => MathFn::Atan2,
            Op::Hypot => MathFn::Hypot,
            Op::Log1p => MathFn::Log1p,
            Op::Expm1 => MathFn::Expm1,
            Op::Assign
            | Op::Add
            | Op::Sub
            | Op::Mul
            | Op::Div
            | Op::Neg
            | Op::Sq
            | Op::Twice
            | Op::Lt
            | Op::Le
            | Op::Eq
            | Op::Ne
            | Op::Not
            | Op::And
            | Op::Or
            | Op::Fmod
            | Op::IfElseZero
            | Op::Inv => return None,
        })
    }

    /// The Rust expression of the operation on operands `x` and `y` (Rust expressions themselves: a
    /// variable, an indexed input or a literal; `y` is ignored by a unary operation).
    #[must_use]
    pub fn rust(self, x: &str, y: &str) -> String {
        if let Some(f) = self.math_fn() {
            return match self.arity() {
                1 => format!("math::{}({x})", f.name()),
                _ => format!("math::{}({x}, {y})", f.name()),
            };
        }
        let (x, y) = (paren(x), paren(y));
        match self {
            Op::Assign => x,
            Op::Add => format!("{x} + {y}"),
            Op::Sub => format!("{x} - {y}"),
            Op::Mul => format!("{x} * {y}"),
            Op::Div => format!("{x} / {y}"),
            Op::Neg => format!("-{x}"),
            Op::Sq => format!("{x} * {x}"),
            Op::Twice => format!("2.0 * {x}"),
            Op::Inv => format!("1.0 / {x}"),
            Op::Fmod => format!("{x} % {y}"),
            Op::Lt => format!("if {x} < {y} {{ 1.0 }} else {{ 0.0 }}"),
            Op::Le => format!("if {x} <= {y} {{ 1.0 }} else {{ 0.0 }}"),
            Op::Eq => format!("if {x} == {y} {{ 1.0 }} else {{ 0.0 }}"),
            // `==` first: clippy::if_not_else would flag `if x != y`.
            Op::Ne => format!("if {x} == {y} {{ 0.0 }} else {{ 1.0 }}"),
            Op::Not => format!("if {x} == 0.0 {{ 1.0 }} else {{ 0.0 }}"),
            Op::And => format!("if {x} != 0.0 && {y} != 0.0 {{ 1.0 }} else {{ 0.0 }}"),
            Op::Or => format!("if {x} != 0.0 || {y} != 0.0 {{ 1.0 }} else {{ 0.0 }}"),
            Op::IfElseZero => format!("if {x} == 0.0 {{ 0.0 }} else {{ {y} }}"),
            // Every other operation is a `math` call, returned above.
            _ => unreachable!("{} has a math function", self.name()),
        }
    }
}

/// A function of the generated crate's `math` module: a thin wrapper that calls the inherent `f64` method
/// with the `std` feature and `libm` without it.
///
/// The variants are in alphabetical order, which is the order in which `math.rs` lists them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum MathFn {
    Acos,
    Acosh,
    Asin,
    Asinh,
    Atan,
    Atan2,
    Atanh,
    Ceil,
    Copysign,
    Cos,
    Cosh,
    Erf,
    Exp,
    Expm1,
    Fabs,
    Floor,
    Fmax,
    Fmin,
    Hypot,
    Log,
    Log1p,
    Pow,
    Sign,
    Sin,
    SinCos,
    Sinh,
    Sqrt,
    Tan,
    Tanh,
}

/// The body of `tanh` ([`MathFn::Tanh`]): above |x| = 0.55 the result is above ½, so 1 − 2/(e^{2|x|} + 1)
/// loses nothing to the subtraction; beyond 19.1, tanh rounds to ±1; NaN falls through to expm1.
const TANH_STD: &str = "let a = x.abs();\n    \
    let t = if a > 19.1 {\n        1.0\n    } else if a > 0.55 {\n        \
    1.0 - 2.0 / ((2.0 * a).exp() + 1.0)\n    } else {\n        \
    let e = (2.0 * a).exp_m1();\n        e / (e + 2.0)\n    };\n    t.copysign(x)";

/// [`TANH_STD`] on `libm`.
const TANH_LIBM: &str = "let a = libm::fabs(x);\n    \
    let t = if a > 19.1 {\n        1.0\n    } else if a > 0.55 {\n        \
    1.0 - 2.0 / (libm::exp(2.0 * a) + 1.0)\n    } else {\n        \
    let e = libm::expm1(2.0 * a);\n        e / (e + 2.0)\n    };\n    libm::copysign(t, x)";

/// How a [`MathFn`] is computed.
#[derive(Clone, Copy, Debug)]
pub enum MathImpl {
    /// One body for both configurations: a `core` method, or `libm` where `std` has no stable method.
    Always(&'static str),
    /// The inherent `f64` method with `std`, `libm` without it.
    Dispatch {
        std: &'static str,
        libm: &'static str,
    },
}

impl MathFn {
    /// The function's name in `math.rs` (the C name, `sin_cos` for the fused pair).
    #[must_use]
    pub fn name(self) -> &'static str {
        self.spec().0
    }

    /// The number of `f64` arguments: `x`, or `x` and `y`.
    #[must_use]
    pub fn arity(self) -> usize {
        self.spec().1
    }

    /// A one-line doc comment for the wrapper.
    #[must_use]
    pub fn doc(self) -> &'static str {
        self.spec().2
    }

    /// The wrapper's body, in terms of its arguments `x` and `y`.
    #[must_use]
    pub fn body(self) -> MathImpl {
        self.spec().3
    }

    /// Whether the wrapper is `#[inline(always)]`: all but `tanh`, whose branches, inlined into the largest
    /// generated functions, made rustc 1.95 overflow its stack (it is `#[inline(never)]`).
    #[must_use]
    pub fn inlined(self) -> bool {
        self != MathFn::Tanh
    }

    /// The wrapper's return type.
    #[must_use]
    pub fn ret(self) -> &'static str {
        if self == MathFn::SinCos {
            "(f64, f64)"
        } else {
            "f64"
        }
    }

    fn spec(self) -> (&'static str, usize, &'static str, MathImpl) {
        use MathImpl::{Always, Dispatch};
        match self {
            MathFn::Acos => (
                "acos",
                1,
                "Arc cosine.",
                Dispatch {
                    std: "x.acos()",
                    libm: "libm::acos(x)",
                },
            ),
            MathFn::Acosh => (
                "acosh",
                1,
                "Inverse hyperbolic cosine.",
                Dispatch {
                    std: "x.acosh()",
                    libm: "libm::acosh(x)",
                },
            ),
            MathFn::Asin => (
                "asin",
                1,
                "Arc sine.",
                Dispatch {
                    std: "x.asin()",
                    libm: "libm::asin(x)",
                },
            ),
            MathFn::Asinh => (
                "asinh",
                1,
                "Inverse hyperbolic sine.",
                Dispatch {
                    std: "x.asinh()",
                    libm: "libm::asinh(x)",
                },
            ),
            MathFn::Atan => (
                "atan",
                1,
                "Arc tangent.",
                Dispatch {
                    std: "x.atan()",
                    libm: "libm::atan(x)",
                },
            ),
            MathFn::Atan2 => (
                "atan2",
                2,
                "Four-quadrant arc tangent of `x / y`, in C's argument order (`x` is the ordinate).",
                Dispatch {
                    std: "x.atan2(y)",
                    libm: "libm::atan2(x, y)",
                },
            ),
            MathFn::Atanh => (
                "atanh",
                1,
                "Inverse hyperbolic tangent.",
                Dispatch {
                    std: "x.atanh()",
                    libm: "libm::atanh(x)",
                },
            ),
            MathFn::Ceil => (
                "ceil",
                1,
                "Smallest integer not below `x`.",
                Dispatch {
                    std: "x.ceil()",
                    libm: "libm::ceil(x)",
                },
            ),
            MathFn::Copysign => (
                "copysign",
                2,
                "The magnitude of `x` with the sign of `y` (a `core` method, exact).",
                Always("x.copysign(y)"),
            ),
            MathFn::Cos => (
                "cos",
                1,
                "Cosine (libm's, with or without `std`: see `sin_cos`).",
                Always("libm::cos(x)"),
            ),
            MathFn::Cosh => (
                "cosh",
                1,
                "Hyperbolic cosine.",
                Dispatch {
                    std: "x.cosh()",
                    libm: "libm::cosh(x)",
                },
            ),
            MathFn::Erf => (
                "erf",
                1,
                "Error function: `libm` in both configurations, since `f64::erf` is not stable.",
                Always("libm::erf(x)"),
            ),
            MathFn::Exp => (
                "exp",
                1,
                "Natural exponential.",
                Dispatch {
                    std: "x.exp()",
                    libm: "libm::exp(x)",
                },
            ),
            MathFn::Expm1 => (
                "expm1",
                1,
                "`exp(x) - 1`, accurate near 0.",
                Dispatch {
                    std: "x.exp_m1()",
                    libm: "libm::expm1(x)",
                },
            ),
            MathFn::Fabs => (
                "fabs",
                1,
                "Absolute value (a `core` method, exact).",
                Always("x.abs()"),
            ),
            MathFn::Floor => (
                "floor",
                1,
                "Largest integer not above `x`.",
                Dispatch {
                    std: "x.floor()",
                    libm: "libm::floor(x)",
                },
            ),
            MathFn::Fmax => (
                "fmax",
                2,
                "C's `fmax`: the larger argument, or the other one when one is NaN (a `core` method).",
                Always("x.max(y)"),
            ),
            MathFn::Fmin => (
                "fmin",
                2,
                "C's `fmin`: the smaller argument, or the other one when one is NaN (a `core` method).",
                Always("x.min(y)"),
            ),
            MathFn::Hypot => (
                "hypot",
                2,
                "`sqrt(x² + y²)` without undue overflow or underflow.",
                Dispatch {
                    std: "x.hypot(y)",
                    libm: "libm::hypot(x, y)",
                },
            ),
            MathFn::Log => (
                "log",
                1,
                "Natural logarithm.",
                Dispatch {
                    std: "x.ln()",
                    libm: "libm::log(x)",
                },
            ),
            MathFn::Log1p => (
                "log1p",
                1,
                "`ln(1 + x)`, accurate near 0.",
                Dispatch {
                    std: "x.ln_1p()",
                    libm: "libm::log1p(x)",
                },
            ),
            MathFn::Pow => (
                "pow",
                2,
                "`x` to the power `y`.",
                Dispatch {
                    std: "x.powf(y)",
                    libm: "libm::pow(x, y)",
                },
            ),
            MathFn::Sign => (
                "sign",
                1,
                "CasADi's `sign`: -1 or 1, and `x` itself at ±0 and NaN (unlike `f64::signum`, which gives ±1 at ±0).",
                Always(
                    "if x < 0.0 {\n        -1.0\n    } else if x > 0.0 {\n        1.0\n    } else {\n        x\n    }",
                ),
            ),
            MathFn::Sin => (
                "sin",
                1,
                "Sine (libm's, with or without `std`: see `sin_cos`).",
                Always("libm::sin(x)"),
            ),
            MathFn::SinCos => (
                "sin_cos",
                1,
                "Sine and cosine of one angle in one call, each equal to what `sin` and `cos` give: libm's \
                 (musl's), with or without `std`. Pure Rust, faster than the C library's `sincos` (measured \
                 when it was chosen), within 1 ulp of it, and the same bits in every build.",
                Always("libm::sincos(x)"),
            ),
            MathFn::Sinh => (
                "sinh",
                1,
                "Hyperbolic sine.",
                Dispatch {
                    std: "x.sinh()",
                    libm: "libm::sinh(x)",
                },
            ),
            MathFn::Sqrt => (
                "sqrt",
                1,
                "Square root (correctly rounded).",
                Dispatch {
                    std: "x.sqrt()",
                    libm: "libm::sqrt(x)",
                },
            ),
            MathFn::Tan => (
                "tan",
                1,
                "Tangent.",
                Dispatch {
                    std: "x.tan()",
                    libm: "libm::tan(x)",
                },
            ),
            MathFn::Tanh => (
                "tanh",
                1,
                "Hyperbolic tangent, ±(1 − 2/(e^{2|x|} + 1)) above |x| = 0.55 (one `exp`; libm's `tanh` \
                 calls `expm1` everywhere), libm's e/(e + 2), e = expm1(2|x|), below: within 3 ulp of libm.",
                Dispatch {
                    std: TANH_STD,
                    libm: TANH_LIBM,
                },
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for &op in Op::ALL {
            assert_eq!(Op::from_name(op.name()), Some(op));
        }
        assert_eq!(Op::from_name("OP_MTIMES"), None);
        assert_eq!(Op::from_name("OP_CONST"), None);
    }

    #[test]
    fn casadi_semantics_at_the_edges() {
        assert_eq!(Op::Sign.eval(0.0, 0.0).to_bits(), 0.0_f64.to_bits());
        assert_eq!(Op::Sign.eval(-0.0, 0.0).to_bits(), (-0.0_f64).to_bits());
        assert!(Op::Sign.eval(f64::NAN, 0.0).is_nan());
        assert_eq!(Op::Sign.eval(-3.0, 0.0), -1.0);
        assert_eq!(Op::IfElseZero.eval(0.0, f64::NAN), 0.0);
        assert_eq!(Op::IfElseZero.eval(0.0, f64::INFINITY), 0.0);
        assert!(Op::IfElseZero.eval(f64::NAN, f64::NAN).is_nan());
        assert_eq!(Op::Not.eval(f64::NAN, 0.0), 0.0);
        assert_eq!(Op::And.eval(f64::NAN, 2.0), 1.0);
        assert_eq!(Op::Lt.eval(f64::NAN, 1.0), 0.0);
        assert_eq!(Op::Fmin.eval(f64::NAN, 1.0), 1.0);
        assert_eq!(Op::Fmax.eval(2.0, f64::NAN), 2.0);
        assert_eq!(Op::Fmod.eval(-7.0, 3.0), -1.0);
        assert_eq!(Op::Atan2.eval(1.0, 0.0), core::f64::consts::FRAC_PI_2);
        assert_eq!(Op::Copysign.eval(2.0, -0.0), -2.0);
    }

    /// `math::sin_cos` without `std` is `libm::sincos`, documented to equal separate `sin` and `cos` calls.
    #[test]
    fn libm_sincos_equals_sin_and_cos() {
        for i in -20_000..20_000 {
            let x = f64::from(i) * 0.0123 + f64::from(i).powi(3) * 1e-9;
            let (s, c) = libm::sincos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (libm::sin(x).to_bits(), libm::cos(x).to_bits()),
                "{x}"
            );
        }
        for x in [0.0, -0.0, 1e-310, 1e300, f64::MAX, f64::INFINITY] {
            let (s, c) = libm::sincos(x);
            assert!(s.to_bits() == libm::sin(x).to_bits() || s.is_nan(), "{x}");
            assert!(c.to_bits() == libm::cos(x).to_bits() || c.is_nan(), "{x}");
        }
    }

    #[test]
    fn every_op_renders_to_rust() {
        for &op in Op::ALL {
            let code = op.rust("v0", "-1.5");
            assert!(code.contains("v0"), "{}: {code}", op.name());
            if op.arity() == 2 {
                assert!(code.contains("-1.5"), "{}: {code}", op.name());
            }
        }
        assert_eq!(Op::Sub.rust("v0", "-1.5"), "v0 - (-1.5)");
        assert_eq!(Op::Pow.rust("v0", "-1.5"), "math::pow(v0, -1.5)");
    }
}
