//! surfnav: navigation functions, belt-zone vector fields and switched integrator-backstepping controllers
//! that make a manipulator press on a curved surface with a chosen force while moving across it.
//!
//! This crate is everything around the control core: files, the reference model, the simulator, the
//! report and the sweep. Its layers, ground first; a layer uses only the layers below it
//! (`tests/architecture.rs` keeps that true; docs/design.md draws them):
//! - [`control`], [`surface`]: the control core, the `no_std` crate `surfnav-core`, re-exported;
//! - [`validate`], [`autodiff`]: the checks every file surfnav reads shares; forward-mode dual numbers;
//! - [`robot`]: the robot file, the hand-written kinematics, dynamics and inverse kinematics, and the
//!   registry of generated robots;
//! - [`navigation`]: the hand-written navigation functions, the reference the generated ones must equal;
//! - [`plant`]: the simulated arm in contact with the surface, and the collision monitor that watches it;
//! - [`scenario`]: the scenario files, checked and expressed in the robot's base frame;
//! - [`simulation`]: a closed-loop run and its log;
//! - [`sweep`]: many runs from drawn starts;
//! - [`report`]: what a run or a sweep writes to disk.
#![forbid(unsafe_code)]

pub use surfnav_core::{control, surface};

pub mod validate;

pub mod autodiff;

pub mod robot;

pub mod navigation;

pub mod plant;

pub mod scenario;

pub mod simulation;

pub mod sweep;

pub mod report;
