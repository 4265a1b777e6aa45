//! surfnav-core: what a real-time loop links. The switched integrator-backstepping controller of surfnav on
//! a robot's generated functions ([`control`]) and the surface it works on ([`surface`]): `no_std`, no
//! allocator, on `surfnav-generated`, nalgebra and libm alone.
//!
//! Layers, ground first: [`surface`] (the ellipsoid, its belt zone, the signed distance) → [`control`]. The
//! crate knows nothing of files, scenarios, plants or reports: those are the std crate `surfnav`'s, which
//! re-exports both modules. The `std` feature only picks the platform's math functions (the same formulas;
//! the last bits may differ from libm's) and implements `std::error::Error`. docs/embedding.md says what a
//! user's loop relies on.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod control;
pub mod surface;
