//! surfnav: navigation functions, belt-zone vector fields and switched integrator-backstepping controllers
//! that make a manipulator press on a curved surface with a chosen force while moving across it.
//!
//! The layers, from what a real-time loop links to what a person runs:
//! - control core ([`control`], [`surface`]): the switched controller on the generated functions; builds
//!   without `std` and without an allocator (`--no-default-features`);
//! - the robot the std layers run (`robots`: the PUMA-560's glue, the one place that names it);
//! - reference model (`arm`, `kinematics`, `dynamics`, `navigation`, `robot`, `model`, `ik`): the
//!   hand-written nalgebra version the generated code is checked against;
//! - simulation (`plant`, `monitor`, `simulation`): the arm in contact with the surface, and its collisions;
//! - scenario (`scenario`, `validate`): the TOML files, checked and expressed in the base frame;
//! - I/O (`log`, `report`, `sweep`): what a run writes, and many runs.
//!
//! `docs/design.md` describes the pipeline, the layers, the parameter vector and the numerical choices.
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]

pub mod control;
pub mod surface;

#[cfg(feature = "std")]
pub mod arm;
#[cfg(feature = "std")]
pub mod dynamics;
#[cfg(feature = "std")]
pub mod ik;
#[cfg(feature = "std")]
pub mod kinematics;
#[cfg(feature = "std")]
pub mod log;
#[cfg(feature = "std")]
pub mod model;
#[cfg(feature = "std")]
pub mod monitor;
#[cfg(feature = "std")]
pub mod navigation;
#[cfg(feature = "std")]
pub mod plant;
#[cfg(feature = "std")]
pub mod report;
#[cfg(feature = "std")]
pub mod robot;
#[cfg(feature = "std")]
pub mod robots;
#[cfg(feature = "std")]
pub mod scenario;
#[cfg(feature = "std")]
pub mod simulation;
#[cfg(feature = "std")]
pub mod sweep;
#[cfg(feature = "std")]
pub mod validate;
