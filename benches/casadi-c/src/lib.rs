//! # surfnav-casadi-c
//!
//! CasADi's own C code of the functions surfnav generates (`codegen/casadi_c/*.c`, written by `make codegen`
//! from the same CasADi `SX` functions as the tapes), compiled with `-O3` by `build.rs`, behind safe wrappers
//! with the signatures and output types of the generated Rust functions in `surfnav-generated`: the peer the
//! generated Rust is benchmarked against (`cargo bench --features casadi-c --bench dynamics`).
//!
//! One wrapper per C function ([`Puma560DynamicsSet`] for `puma560_dynamics_set`, ...). Making one checks the
//! C code against what the wrapper assumes (the number, names and dense shapes of its inputs and outputs, the
//! sizes of `casadi_int` and `casadi_real`) and sizes the work arrays once, from `<name>_work`; a call then
//! allocates nothing:
//!
//! ```
//! use surfnav_casadi_c::Puma560Gravity;
//!
//! let q = [0.0, 0.785398, -3.141593, 0.0, 0.785398, 0.0];
//! let mut gravity = Puma560Gravity::new().expect("the C code has the generated function's signature");
//! let g = gravity.call(&q).expect("CasADi's C code fails only on a failed evaluation");
//! // The same expression graph as the generated Rust: they differ by rounding only.
//! for (c, rust) in g.iter().zip(surfnav_generated::puma560_gravity(&q)) {
//!     assert!((c - rust).abs() <= 1e-12 * rust.abs().max(1.0));
//! }
//! ```
//!
//! This crate is built only for benchmarks, so that everything else builds without a C compiler. All its
//! `unsafe` is in one module, `src/ffi.rs`: the declarations of the C symbols and the calls into them.

mod ffi;
mod wrappers;

pub use ffi::{CasadiError, CasadiFunction, Direction, Port};
pub use wrappers::*;
