//! surfnav: navigation functions, belt-zone vector fields and switched integrator-backstepping controllers
//! that make a manipulator press on a curved surface with a chosen force while moving across it.
#![forbid(unsafe_code)]
pub mod arm;
pub mod dynamics;
pub mod kinematics;
pub mod robot;
pub mod validate;
pub mod model;
pub mod surface;
pub mod plant;
pub mod monitor;
pub mod navigation;
pub mod log;
pub mod report;
pub mod ik;
pub mod scenario;
pub mod controller;
pub mod simulation;
pub mod sweep;
