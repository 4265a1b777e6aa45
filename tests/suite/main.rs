//! The integration tests of crate surfnav, as one test binary: each file is a module (a former
//! `tests/NAME.rs`), so the library's generic code is compiled and linked once for all of them instead of
//! once per file. `tests/no_allocation.rs` stays its own binary (its counting allocator must see no other
//! test), and `tests/architecture.rs` too (it reads sources only). Run one file's tests with
//! `cargo test --profile test-opt --test suite NAME::`.

mod common;
mod support {
    pub(crate) mod cdp;
    pub(crate) mod cli;
    pub(crate) mod real_loop_set;
    pub(crate) mod stiffness;
}

mod cli_model;
mod cli_place;
mod cli_replay;
mod cli_run;
mod cli_sweep;
mod cli_sweep_shards;
mod cluster_slurm;
mod codegen_errors;
mod controller_config;
mod controller_functions;
mod convergence;
mod external_loop;
mod faults;
mod force_feedback;
mod general_joints;
mod generated_math;
mod generated_ur5;
mod generated_vs_handwritten;
mod handwritten_reference;
mod navigation_fault;
mod navigation_generated;
mod navigation_handwritten;
mod navigation_ur3_ur10;
mod navigation_ur5;
mod noise_model_error;
mod paper_scenario;
mod plant;
mod properties;
mod real_loop;
mod replay_browser;
mod report;
mod robot_dispatch;
mod robot_traits;
mod scenario_validation;
mod singularities;
mod start_joints;
mod surface_geometry;
mod urdf_import;
