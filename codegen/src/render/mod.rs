//! Turning optimised programs into the files of the crate `surfnav-generated`.
//!
//! The Rust side prepares every line of code and documentation (statements, signatures, doc comments); the
//! askama templates in `codegen/templates/` only lay them out. Each template names itself in the banner it
//! writes, so that the banner always names the template that made the file. The banner names the tape as
//! `codegen/tapes/<file>`, its committed place, whatever `--tapes` was, so that the output does not depend
//! on where the renderer read it from.
//!
//! Parts, ground first: [`text`] (literals, doc comments, names) → the function files ([`function`]), the
//! parameter layout ([`params`]) → the robot-generic files ([`robot`]) → the crate's own files
//! ([`crate_files`]: `lib.rs`, `math.rs`, `Cargo.toml`).

pub mod crate_files;
pub mod function;
pub mod params;
pub mod robot;
pub mod text;

pub use crate_files::{cargo_file, lib_file, math_file};
pub use function::{Function, function_file, golden_file};
pub use params::params_file;
pub use text::{escape_brackets, literal, output_struct_name};
