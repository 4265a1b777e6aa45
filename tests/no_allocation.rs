//! `Controller::step` allocates nothing (a real-time control step must not touch the heap): a counting global
//! allocator around every call of closed-loop runs of the shipped scenarios, ≥ 10⁴ steps in each mode.
//!
//! This file is its own test binary with one test, so no other test allocates while it counts.

// The one place the project needs `unsafe`: a `GlobalAlloc` impl is an unsafe trait. It only forwards to the
// system allocator and counts; the library crates keep `#![forbid(unsafe_code)]`.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use nalgebra::SVector;
use surfnav::plant::GeneratedArm;
use surfnav::plant::{Plant, PlantConfig};
use surfnav::robot::generated::{Generated, Measurement};
use surfnav::scenario::Scenario;
use surfnav::simulation::log::LoggedMode;

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: every method forwards to `System` with the caller's arguments unchanged; counting has no effect on
// the memory returned.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller upholds `GlobalAlloc::alloc`'s contract, which `System` has too.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout` (every allocation goes through `alloc`).
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as for `dealloc` and `alloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn controller_step_allocates_nothing_in_any_mode() {
    // The counter sees an allocation (else the assertion below could not fail).
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    drop(std::hint::black_box(Box::new([0_u8; 64])));
    assert!(
        ALLOCATIONS.load(Ordering::Relaxed) > before,
        "the counting allocator is not in use"
    );
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios");
    let mut steps = [0_u64; 4];
    let mut allocations = [0_u64; 4];
    // Rounds until modes Φ and B have 10⁴ steps each (B converges in about a second on each scenario),
    // at most eight.
    for _ in 0..8 {
        if steps[0] >= 10_000 && steps[1] >= 10_000 {
            break;
        }
        for name in ["paper", "other_target", "moved_obstacles", "stiff_surface"] {
            let scenario = Scenario::load(format!("{dir}/{name}.toml")).expect("scenario");
            let dt = 1.0 / scenario.control.rate_hz;
            let config = PlantConfig {
                substeps: scenario.control.substeps,
                surface: Some(scenario.surface),
                contact_damping: 0.0,
                contact_friction: 0.0,
            };
            let mut plant =
                Plant::new(GeneratedArm::new(), scenario.q0.q, SVector::zeros(), config)
                    .expect("plant");
            let mut controller = scenario.controller(Generated::default());
            let mut wrench = plant.measured_wrench();
            let horizon = scenario.horizon();
            while plant.t() < horizon {
                let m = Measurement {
                    t: plant.t(),
                    q: *plant.q(),
                    qd: *plant.qd(),
                    wrench,
                };
                let before = ALLOCATIONS.load(Ordering::Relaxed);
                let tau = controller.step(&m);
                let after = ALLOCATIONS.load(Ordering::Relaxed);
                let k = match controller.status().mode {
                    LoggedMode::Approach => 0,
                    LoggedMode::Surface => 1,
                    LoggedMode::Tracking => 2,
                    LoggedMode::Fault => 3,
                };
                steps[k] += 1;
                allocations[k] += after - before;
                wrench = plant.step(&tau.0, dt).expect("plant step");
            }
        }
    }
    println!("steps per mode (Φ, B, tracking, fault): {steps:?}; allocations: {allocations:?}");
    for (k, mode) in ["approach", "surface", "tracking"].iter().enumerate() {
        assert!(
            steps[k] >= 10_000,
            "only {} control steps in mode {mode}",
            steps[k]
        );
    }
    assert_eq!(
        allocations, [0; 4],
        "Controller::step allocated (per mode Φ, B, tracking, fault)"
    );
}
